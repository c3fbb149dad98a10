/* traj_path.h — private: the geometric paths of cdpr/trajectory.h, parameterised by arc length.
 *
 * A path maps arc length s (m) to a position p(s), its unit tangent dp/ds and its curvature
 * vector d2p/ds2. The closed curves (ellipse, lemniscate) are tabulated once at build time
 * (curve parameter as a function of horizontal arc length); the polyline is a list of straight
 * pieces and circular blends, which are arc-length parameterised exactly.
 */
#ifndef CDPR_PLAN_TRAJ_PATH_H
#define CDPR_PLAN_TRAJ_PATH_H

#include <stddef.h>

#include "cdpr/math.h"
#include "cdpr/trajectory.h"

/** Position and its first two derivatives with respect to arc length. */
typedef struct traj_local {
    cdpr_vec3 p;  /**< m */
    cdpr_vec3 d1; /**< dp/ds, unit */
    cdpr_vec3 d2; /**< d2p/ds2, 1/m (curvature vector) */
} traj_local;

/** A closed curve (ellipse or lemniscate), optionally with a vertical sine. */
typedef struct traj_closed {
    int lemniscate;        /**< 0 ellipse, 1 lemniscate */
    double ax, ay;         /**< m, amplitudes of the x and y formulas */
    cdpr_vec3 center;      /**< m */
    double u0;             /**< rad, curve parameter at the start */
    int laps;              /**< laps */
    double lap_len;        /**< m, horizontal length of one lap */
    double inv_lap_len;    /**< 1/m */
    double planar_len;     /**< m, horizontal length of all laps */
    double length;         /**< m, 3D length of the path */
    size_t n_iv;           /**< intervals of the u(sigma) table (one lap) */
    double *knot;          /**< n_iv + 1 horizontal arc lengths, m */
    double *coef;          /**< per interval: sigma start, 1/length, 6 quintic coefficients of u in t in [0, 1] */
    size_t n_bucket;       /**< uniform buckets over [0, lap_len] */
    double bucket_inv_w;   /**< 1/m, n_bucket / lap_len */
    unsigned *bucket;      /**< n_bucket + 1 intervals holding the bucket boundaries */
    int has_z;             /**< vertical sine present */
    double z_amp;          /**< m, its amplitude */
    double z_omega;        /**< rad/m, 2 pi / length */
    double z_k2;           /**< (z_amp z_omega)^2 */
    size_t n_z;            /**< intervals of the sigma(s) table (uniform in s) */
    double z_inv_h;        /**< 1/m, n_z / length */
    double *z_coef;        /**< 6 n_z quintic coefficients of sigma */
} traj_closed;

/** One piece of a polyline: a straight segment or a circular arc. */
typedef struct traj_piece {
    int arc;       /**< 0 line, 1 arc */
    double len;    /**< m */
    double radius; /**< m, arcs */
    cdpr_vec3 p0;  /**< m, line start / arc centre */
    cdpr_vec3 e1;  /**< line direction / arc: unit vector from the centre to the arc's start */
    cdpr_vec3 e2;  /**< arc: unit tangent at the arc's start */
} traj_piece;

/** A blended polyline. */
typedef struct traj_poly {
    size_t n;           /**< pieces */
    double *s0;         /**< n start arc lengths, m */
    traj_piece *piece;  /**< n pieces */
    double length;      /**< m */
} traj_poly;

/** Horizontal length (m) of one lap of an ellipse or lemniscate def (no allocation). */
double traj_closed_lap_length(const cdpr_trajectory_def *def);
/** Largest |z_amplitude| (m) a closed path of horizontal length planar_len (m) accepts. */
double traj_z_amplitude_limit(double planar_len);
/** Builds the tables of a validated closed-curve def; returns CDPR_OK or CDPR_ERR_NOMEM. */
cdpr_status traj_closed_build(const cdpr_trajectory_def *def, traj_closed *out);
/** Frees the tables. */
void traj_closed_free(traj_closed *c);
/** Evaluates a closed path at arc length s in [0, length]. */
void traj_closed_eval(const traj_closed *c, double s, traj_local *out);

/** Builds the pieces of a validated polyline def; returns CDPR_OK or CDPR_ERR_NOMEM. */
cdpr_status traj_poly_build(const cdpr_trajectory_def *def, traj_poly *out);
/** Frees the pieces. */
void traj_poly_free(traj_poly *p);
/** Evaluates a polyline at arc length s in [0, length]. */
void traj_poly_eval(const traj_poly *p, double s, traj_local *out);

#endif

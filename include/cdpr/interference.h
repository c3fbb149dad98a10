/* cdpr/interference.h — how close the cables come to each other and to the platform.
 *
 * A cable is the straight segment from its distal anchor (R b_i + r, world) to its proximal anchor (the
 * undeformed a_i, or a_i plus the tower's deflection when given). A sagging cable (sag irvine) given its shape
 * (cdpr_cable_shape: rest length and catenary state, cdpr/catenary.h) is instead the curve it hangs in: the
 * catenary of cdpr_catenary_point in the vertical plane of its chord, from the distal anchor, its far end
 * mapped onto the proximal anchor by a horizontal scale and a vertical shear proportional to the horizontal
 * reach (both the identity when the shape was solved over this chord; they absorb the difference when the
 * towers' deflection moved the anchor). Distances to and between curves: the curves sampled at
 * CDPR_INTERFERENCE_SEGMENTS equal steps of rest length, the closest pairs of those polylines' segments (every
 * pair within the polylines' bound on their distance from the curves) refined by Gauss-Newton on the curves'
 * parameters, kept within the ropes' ends; a pair whose chords are farther apart than the sum of the two
 * ropes' sags (cdpr_catenary_sag: a catenary lies below its chord, within its sag of it) plus the contact
 * distance and the smallest distance so far is not refined. Measures at a pose:
 *   cable-cable: the smallest distance between two cable axes, over every pair that does not share an
 *                anchor point; a pair is in contact when the distance is below the sum of the cables'
 *                radii (sqrt(S / pi)) plus the clearance asked for.
 *   cable-platform: the platform is the convex hull of a set of points in its frame (default: the distal
 *                anchors). Cable i's clearance is its distance to the hull of those points with its own
 *                anchor removed, so that touching the platform at the anchor does not count; 0 when the
 *                cable passes through the platform. Contact: clearance below the cable's radius plus the
 *                clearance asked for.
 *   For a sagging cable the clearance is the smallest distance of those points from its curve, and the part
 *   inside the hull that of its polyline (the curve within the polyline's bound, ~(w/H)(l0/N)^2/8).
 * Along a trajectory the smallest values are kept with the time and pose where they occur. Nothing
 * allocates after create; one interference object serves any number of threads (evaluation is const).
 * A rope over a pulley is checked along its straight free segment (from the pulley's exit point), sagging or not.
 */
#ifndef CDPR_INTERFERENCE_H
#define CDPR_INTERFERENCE_H

#include <stddef.h>

#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/model.h"
#include "cdpr/plant.h"
#include "cdpr/status.h"
#include "cdpr/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Equal steps of rest length at which a sagging cable's curve is sampled before the closest points are refined. */
#define CDPR_INTERFERENCE_SEGMENTS 16

/** The shape of one sagging cable for the interference check (a straight cable's entry is ignored). */
typedef struct cdpr_cable_shape {
    double l0;                  /**< m, rest length */
    cdpr_catenary_solution x;   /**< H, V (N) and stretch (m) of the rope hanging there (cdpr/catenary.h) */
    int valid;                  /**< 1 when l0 and x are set; 0: unknown, the cable is checked as its chord */
} cdpr_cable_shape;

/** The precomputed geometry: pairs to check, the platform's hull without each cable's anchor. */
typedef struct cdpr_interference cdpr_interference;

/** Builds it. body: n_body points (m, platform frame) whose convex hull is the platform; NULL or 0 =
 *  the distal anchors. clearance: m, extra distance asked between cables and from the platform (>= 0).
 *  CDPR_ERR_INPUT (message in err) for more than 64 cables or 64 points or a negative clearance. */
CDPR_API cdpr_status cdpr_interference_create(const cdpr_model *model, const cdpr_vec3 *body, int n_body,
                                              double clearance, cdpr_interference **out, char *err, size_t err_size);
/** Frees it (NULL is fine). */
CDPR_API void cdpr_interference_destroy(cdpr_interference *itf);
/** m, the radius of cable i (0-based) that the contact rule uses (from its cross-section area). */
CDPR_API double cdpr_interference_cable_radius(const cdpr_interference *itf, int i);

/** Interference at one pose. */
typedef struct cdpr_interference_result {
    double cable_cable;        /**< m, smallest distance between two cable axes (+inf with no pair) */
    int pair[2];               /**< 0-based cables of that pair (-1 when none) */
    cdpr_vec3 where;           /**< m, world point midway between their closest points */
    double cable_platform;     /**< m, smallest clearance of a cable from the platform (+inf with no body) */
    int platform_cable;        /**< 0-based cable of that clearance (-1 when none) */
    int contacts;              /**< cable pairs and cable-platform pairs in contact (see the header comment) */
    int chords;                /**< sagging cables checked as their straight chords: no shape given (or none
                                    valid), or over a pulley; 0 when every sagging cable hung in its catenary */
} cdpr_interference_result;

/** Evaluates the measures at pose. anchor_disp: n entries of proximal anchor displacement (m, world;
 *  e.g. cdpr_plant_work.anchor_disp) or NULL for undeformed anchors. */
CDPR_API void cdpr_interference_eval(const cdpr_interference *itf, cdpr_pose pose, const cdpr_vec3 *anchor_disp,
                                     cdpr_interference_result *res);

/** The same with the sagging cables hanging in their shapes: shapes has n_cables entries (NULL: every cable as
 *  its chord, which is cdpr_interference_eval). Allocates nothing. */
CDPR_API void cdpr_interference_eval_shapes(const cdpr_interference *itf, cdpr_pose pose, const cdpr_vec3 *anchor_disp,
                                            const cdpr_cable_shape *shapes, cdpr_interference_result *res);

/** The shapes of the sagging cables carrying the tensions T (N, at the platform ends; n_cables entries) at pose
 *  with rigid towers: each one's rest length for its tension and its catenary there (cdpr_sag_cable_pull).
 *  Returns the number of sagging cables left without a shape (no rest length gives their tension). */
CDPR_API int cdpr_cable_shapes_for_tensions(const cdpr_model *model, cdpr_pose pose, const double *T,
                                            cdpr_cable_shape *shapes);

/** The shapes of the sagging cables after the plant's last evaluation in work (cdpr_plant_forces): each one's rest
 *  length and catenary as the plant solved them (its warm start), the towers' bending included. Returns the number
 *  of sagging cables left without a shape (slack beyond their length, or a solve that failed). */
CDPR_API int cdpr_cable_shapes_from_plant(const cdpr_model *model, const cdpr_plant_work *work, cdpr_cable_shape *shapes);

/** The worst values seen over a sequence of poses (a trajectory, a run's rows, a workspace). */
typedef struct cdpr_interference_track {
    long samples;               /**< poses added */
    double cable_cable;         /**< m, smallest cable-cable distance (+inf before any pair) */
    double t_cable_cable;       /**< s, when */
    cdpr_pose pose_cable_cable; /**< where the platform was */
    int pair[2];                /**< which cables */
    double cable_platform;      /**< m, smallest cable-platform clearance */
    double t_cable_platform;    /**< s, when */
    cdpr_pose pose_cable_platform; /**< where the platform was */
    int platform_cable;         /**< which cable */
    long contact_samples;       /**< poses with at least one contact */
    double first_contact_t;     /**< s, the first such pose (NAN when none) */
} cdpr_interference_track;

/** Starts an empty track. */
CDPR_API void cdpr_interference_track_init(cdpr_interference_track *tr);
/** Adds the result at time t and pose. */
CDPR_API void cdpr_interference_track_add(cdpr_interference_track *tr, double t, cdpr_pose pose,
                                          const cdpr_interference_result *res);
/** Walks the trajectory's target poses from t0 to t1 (s) every dt (s; the end included), undeformed
 *  anchors, into tr (initialised by the caller). Returns the number of poses evaluated (at most
 *  10,000,000: a longer walk is refused with -1). */
CDPR_API long cdpr_interference_along(const cdpr_interference *itf, const cdpr_trajectory *traj, double t0,
                                      double t1, double dt, cdpr_interference_track *tr);

/** The smallest distance (m) between the segments [p0, p1] and [q0, q1]; s and t (may be NULL) receive
 *  the parameters of the closest points (p0 + s (p1 - p0), q0 + t (q1 - q0)). */
CDPR_API double cdpr_segment_distance(cdpr_vec3 p0, cdpr_vec3 p1, cdpr_vec3 q0, cdpr_vec3 q1, double *s, double *t);

#ifdef __cplusplus
}
#endif
#endif

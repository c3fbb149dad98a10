/* cdpr/trajectory.h — target poses of the platform as smooth functions of time.
 *
 * A trajectory is a geometric path (hold, blended polyline, ellipse, lemniscate; planar or 3D)
 * traversed with a smooth speed profile: the speed rises and falls with continuous acceleration
 * (no jerk steps), capped by max_speed and max_accel. Orientation is constant (the paper's target
 * angles are zero). Positions in m, world frame; angles in rad (Tait-Bryan, cdpr/math.h).
 */
#ifndef CDPR_TRAJECTORY_H
#define CDPR_TRAJECTORY_H

#include <stddef.h>

#include "cdpr/export.h"
#include "cdpr/math.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Kinds of path. */
typedef enum cdpr_traj_kind {
    CDPR_TRAJ_HOLD = 0,       /**< stay at `center` */
    CDPR_TRAJ_POLYLINE = 1,   /**< through `waypoints`, corners blended with `blend_radius` */
    CDPR_TRAJ_ELLIPSE = 2,    /**< ellipse of semi-axes radius_x, radius_y about `center` */
    CDPR_TRAJ_LEMNISCATE = 3  /**< figure-eight (Bernoulli) of half-width radius_x, half-height radius_y */
} cdpr_traj_kind;

/** Most waypoints a polyline may have. */
#define CDPR_TRAJ_MAX_WAYPOINTS 1024
/** radius_y / radius_x of a true lemniscate of Bernoulli, 1 / (2 sqrt 2); other ratios stretch it in y. */
#define CDPR_TRAJ_BERNOULLI_ASPECT 0.35355339059327376220

/** What defines a trajectory. */
typedef struct cdpr_trajectory_def {
    cdpr_traj_kind kind;     /**< path kind */
    cdpr_vec3 center;        /**< m, hold point / centre of ellipse and lemniscate; paper (0, 0, 4) */
    double rpy[3];           /**< rad, constant target orientation (roll, pitch, yaw); paper zero */
    double radius_x;         /**< m, semi-axis / half-width along x; typical 4 */
    double radius_y;         /**< m, semi-axis / half-height along y; typical 3 */
    double z_amplitude;      /**< m, 3D paths: vertical excursion z = center.z + z_amplitude sin(2 pi s / S); 0 = planar */
    double phase;            /**< rad, where on a closed curve the path starts */
    int laps;                /**< closed curves: number of laps, >= 1 */
    int n_waypoints;         /**< polyline: number of waypoints (>= 2) */
    const cdpr_vec3 *waypoints; /**< polyline: the waypoints, m; owned by the caller */
    double blend_radius;     /**< m, polyline: radius of the circular blends at interior corners */
    double max_speed;        /**< m/s, speed cap; paper 0.15 */
    double max_accel;        /**< m/s^2, acceleration cap; typical 0.05 */
    double hold_start;       /**< s, time at rest at the start before moving */
    double hold_end;         /**< s, time at rest at the end after arriving */
} cdpr_trajectory_def;

/** One evaluated target: pose, its first and second derivatives. */
typedef struct cdpr_traj_sample {
    cdpr_vec3 p;         /**< m, target position of the platform origin */
    cdpr_vec3 v;         /**< m/s, its velocity */
    cdpr_vec3 a;         /**< m/s^2, its acceleration */
    double rpy[3];       /**< rad, target roll, pitch, yaw */
    double rpy_rate[3];  /**< rad/s, their rates */
    double s;            /**< m, arc length travelled */
    double speed;        /**< m/s, path speed */
} cdpr_traj_sample;

/** A built trajectory (opaque; owns its tables). */
typedef struct cdpr_trajectory cdpr_trajectory;

/** Defaults: hold at (0, 0, 4), max_speed 0.15 m/s, max_accel 0.05 m/s^2, one lap. */
CDPR_API cdpr_trajectory_def cdpr_default_trajectory_def(void);
/** The name of a kind ("hold", "polyline", "ellipse", "lemniscate"). */
CDPR_API const char *cdpr_traj_kind_name(cdpr_traj_kind kind);
/** Parses a kind name; returns 0 on success, -1 if unknown. */
CDPR_API int cdpr_traj_kind_from_name(const char *name, cdpr_traj_kind *out);

/** Checks a definition; reports each problem through fn (path under prefix, e.g.
 *  "trajectory.max_speed") and returns their number. fn may be NULL. */
CDPR_API int cdpr_trajectory_validate(const cdpr_trajectory_def *def, const char *prefix,
                                      void (*fn)(void *user, const char *path, const char *message), void *user);
/** Builds a trajectory (allocates its tables). Returns CDPR_ERR_INPUT with a message in err on a bad def. */
CDPR_API cdpr_status cdpr_trajectory_create(const cdpr_trajectory_def *def, cdpr_trajectory **out, char *err,
                                            size_t err_size);
/** Frees a trajectory (NULL is fine). */
CDPR_API void cdpr_trajectory_destroy(cdpr_trajectory *traj);
/** Evaluates the target at time t (s); t is clamped to [0, duration]. Allocates nothing. */
CDPR_API void cdpr_trajectory_eval(const cdpr_trajectory *traj, double t, cdpr_traj_sample *out);
/** Total duration (s): holds plus motion. */
CDPR_API double cdpr_trajectory_duration(const cdpr_trajectory *traj);
/** Path length (m). */
CDPR_API double cdpr_trajectory_length(const cdpr_trajectory *traj);

#ifdef __cplusplus
}
#endif
#endif

/* cdpr/workspace.h — the wrench-feasible workspace and its companions, pose by pose.
 *
 * For each target pose (a grid over a box at one orientation) up to four classes are evaluated:
 *   rigid      the geometry with rigid towers: a tension distribution within [f_min, f_max] holds the
 *              platform's weight plus the external wrench (and every wrench of the required box) —
 *              cdpr/distribution.h; with the capacity margin (N) and the tension margin of the method.
 *              Sagging cables (sag irvine) pull along their catenaries' end tangents: the distribution is
 *              cdpr_distribution_solve's, iterated on the pulls linearised at the last tensions. A pose is in the
 *              class when that iteration settled (the wrench held through the catenaries themselves) with the
 *              tensions within their bounds. It is out when its first solve, on the pulls linearised at the
 *              straight cables' distribution, finds no distribution within the bounds (an approximation, not a
 *              proof for the catenaries). Any other pose where it did not settle (it ran out of solves, or a later
 *              linearisation had no distribution, or it could not start) is left out of the class and flagged
 *              CDPR_WS_SAG_UNSETTLED: neither held nor shown not to be. The tension margin is that of the last
 *              tensions, the capacity margin and the limiting cable those of the linearised pulls there.
 *   compliant  the robot as it is: the open-loop rest lengths for the target (a callback: the scenario's
 *              rest-length rule), then the static equilibrium with bending towers (cdpr/statics.h): the
 *              pose really reached, its error, its tensions; feasible when the equilibrium exists and every
 *              tension is within its bounds.
 *   estimator  where the estimator of III.C can be used at the reached pose: every lower cable it needs
 *              carries at least taut_tension, its estimate is valid, and its conditioning — the root sum
 *              of squares of d(ez)/d(f_i) over the lower load cells, m of height per N of force error — is
 *              at most max_sensitivity. Sensors are ideal and the towers' shift is the true one.
 *   interference  no cable touches another or the platform (cdpr/interference.h) at the reached pose
 *              (the target when the compliant class is off); sagging cables hang in their catenaries, as the
 *              plant solved them at the reached pose, or for the rigid class's tensions at the target.
 * Evaluation is spread over threads (all cores by default); each pose's result depends only on the pose,
 * so the output is the same for any number of threads. The model must outlive the workspace.
 *
 * Volume and surface: cdpr_ws_meter accumulates a classification layer by layer (a field, positive
 * inside): the volume is the count of grid points inside times step^3; the surface comes from Crofton's
 * formula on the lattice (the boundary crossings along the 13 neighbour directions, weighted by the share
 * of the sphere each stands for), which converges to the region's area as the step shrinks, within a few
 * per cent at any orientation of the boundary. Only the part inside the box is measured.
 */
#ifndef CDPR_WORKSPACE_H
#define CDPR_WORKSPACE_H

#include <stddef.h>

#include "cdpr/distribution.h"
#include "cdpr/estimator.h"
#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/model.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The open-loop rest lengths (m, n entries) for a target pose; returns 0, or nonzero when there are none
 *  (the cables cannot hold the platform there). Called from several threads at once. */
typedef int (*cdpr_rest_length_fn)(void *user, cdpr_pose target, double *l0);

/** What to evaluate. */
typedef struct cdpr_workspace_def {
    cdpr_distribution_def distribution; /**< bounds, method, moment scale, required wrench box */
    double ext_wrench[6];               /**< N, N*m about the platform origin (world): added to the weight */
    cdpr_rest_length_fn rest_lengths;   /**< the compliant class needs it; NULL = rigid class only */
    void *rest_user;                    /**< passed to rest_lengths */
    int estimator;                      /**< 1 = the estimator's class (needs the compliant class) */
    const cdpr_estimator_def *estimator_def; /**< NULL = cdpr_default_estimator_def() */
    double taut_tension;                /**< N, least tension of the estimator's lower cables; default 100 */
    double max_sensitivity;             /**< m/N, conditioning threshold; default 1e-3 (1 mm per N) */
    int interference;                   /**< 1 = the interference class */
    double clearance;                   /**< m, extra clearance of the interference class; default 0 */
    int threads;                        /**< 0 = every online core */
} cdpr_workspace_def;

/** Defaults: rigid class only (set rest_lengths for the others), 100 N, 1 mm/N, all cores. */
CDPR_API cdpr_workspace_def cdpr_default_workspace_def(void);

/** Bits of cdpr_ws_point.flags. */
enum cdpr_ws_flag {
    CDPR_WS_FEASIBLE = 1u << 0,          /**< rigid class: wrench-feasible */
    CDPR_WS_COMPLIANT = 1u << 1,         /**< compliant class: held within the bounds */
    CDPR_WS_ESTIMATOR = 1u << 2,         /**< estimator class: usable */
    CDPR_WS_CLEAR = 1u << 3,             /**< interference class: no contact */
    CDPR_WS_SAG_UNSETTLED = 1u << 4,     /**< rigid class with sagging cables: the iteration on the linearised pulls
                                              did not settle and its first solve had a distribution (or it could
                                              not start), so the pose is not classified (not FEASIBLE) */
    CDPR_WS_COMPLIANT_DONE = 1u << 8,    /**< the compliant class was evaluated */
    CDPR_WS_ESTIMATOR_DONE = 1u << 9,    /**< the estimator class was evaluated */
    CDPR_WS_CLEAR_DONE = 1u << 10        /**< the interference class was evaluated */
};

/** The results at one target pose (NAN where a class was not evaluated). */
typedef struct cdpr_ws_point {
    cdpr_pose target;          /**< the grid pose */
    unsigned flags;            /**< cdpr_ws_flag bits */
    double capacity_margin;    /**< N (moments scaled by the distribution's rho) */
    double tension_margin;     /**< N, min over cables of the distance of the method's tensions to their bounds */
    int limiting_cable;        /**< 0-based cable of that margin, or the blocking one (-1 none) */
    int limiting_bound;        /**< -1 lower, +1 upper */
    double error[6];           /**< compliant: reached minus target: x, y, z (m), roll, pitch, yaw (rad) */
    double compliant_margin;   /**< N, min over cables of the tensions' distance to their bounds at the reached pose */
    int compliant_cable;       /**< the cable of that margin */
    double tower_deflection;   /**< m, largest tower-top deflection there */
    double lower_tension;      /**< N, least tension among the estimator's lower cables */
    double sensitivity;        /**< m/N, the estimator's conditioning */
    double estimator_error;    /**< m, its ez minus the true ez */
    unsigned estimator_flags;  /**< cdpr_est_flag bits of the estimate */
    double cable_cable;        /**< m, smallest cable-cable distance */
    double cable_platform;     /**< m, smallest cable-platform clearance */
    int contacts;              /**< contacts (cdpr/interference.h) */
    int sag_iterations;        /**< rigid class: solves on the linearised pulls of sagging cables (0 without sag) */
    int sag_settled;           /**< rigid class: 1 without sagging cables or when their iteration settled
                                    (cdpr_td_result.sag_settled), 0 when not (see CDPR_WS_SAG_UNSETTLED) */
    int sag_chords;            /**< interference class: sagging cables checked along their chords for want of a
                                    shape (cdpr_interference_result.chords; 0 without sag) */
} cdpr_ws_point;

/** A workspace evaluator (opaque). */
typedef struct cdpr_workspace cdpr_workspace;

/** Builds it. CDPR_ERR_INPUT with "field: what" in err for an unusable def (bad bounds, an estimator
 *  class without the compliant class, a negative threshold). When the robot cannot carry the estimator
 *  (fewer than 3 lower cables, more than 32 cables) the estimator class is left out: see
 *  cdpr_workspace_estimator_note. */
CDPR_API cdpr_status cdpr_workspace_create(const cdpr_model *model, const cdpr_workspace_def *def,
                                           cdpr_workspace **out, char *err, size_t err_size);
/** Frees it (NULL is fine). */
CDPR_API void cdpr_workspace_destroy(cdpr_workspace *ws);
/** "" when the estimator class is evaluated as asked, otherwise why not. */
CDPR_API const char *cdpr_workspace_estimator_note(const cdpr_workspace *ws);
/** The number of threads it uses. */
CDPR_API int cdpr_workspace_threads(const cdpr_workspace *ws);

/** Evaluates n target poses into out (n entries), on the workspace's threads. Returns 0, or -1 when the
 *  threads could not be started (the poses are then evaluated on the calling thread). */
CDPR_API int cdpr_workspace_eval(cdpr_workspace *ws, const cdpr_pose *targets, long n, cdpr_ws_point *out);

/** The default box of a robot: x and y over the proximal anchors' extent, z from 0 to the highest anchor. */
CDPR_API void cdpr_workspace_default_box(const cdpr_model *model, cdpr_vec3 *lo, cdpr_vec3 *hi);

/** Volume and surface of a region given by a field on a grid, accumulated layer by layer (opaque). */
typedef struct cdpr_ws_meter cdpr_ws_meter;

/** Measures of a region. */
typedef struct cdpr_ws_measure {
    long count;          /**< grid points inside (field > 0) */
    double volume_voxel; /**< m^3, count x step^3 */
    double surface;      /**< m^2, Crofton's estimate of the boundary's area inside the box */
    int touches_box;     /**< 1 when a point on the box's boundary is inside (the region is cut by the box) */
} cdpr_ws_measure;

/** A meter for layers of nx x ny points (index ix + nx iy) spaced step (m). NULL when out of memory. */
CDPR_API cdpr_ws_meter *cdpr_ws_meter_create(int nx, int ny, int nz, double step);
/** Adds the next layer (z ascending) of field values (> 0 inside). */
CDPR_API void cdpr_ws_meter_add(cdpr_ws_meter *mt, const double *field);
/** The measures of the layers added so far. */
CDPR_API cdpr_ws_measure cdpr_ws_meter_result(const cdpr_ws_meter *mt);
/** Frees it (NULL is fine). */
CDPR_API void cdpr_ws_meter_destroy(cdpr_ws_meter *mt);

#ifdef __cplusplus
}
#endif
#endif

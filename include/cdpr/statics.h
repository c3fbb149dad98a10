/* cdpr/statics.h — elasto-static problems: equilibrium under given rest lengths (forward
 * kinematics with elastic cables and bending towers), tension distribution and the rest lengths
 * that realise it (pre-tensioned inverse kinematics). */
#ifndef CDPR_STATICS_H
#define CDPR_STATICS_H

#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/model.h"
#include "cdpr/plant.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Net wrench on the platform at rest in pose, in N and N*m about the centre of mass (world):
 *  res[0..2] force, res[3..5] moment; cables (with the towers solved), gravity, external load. */
CDPR_API int cdpr_static_residual(const cdpr_model *model, cdpr_plant_work *work, const double *rest_length,
                                  cdpr_vec3 ext_force, cdpr_vec3 ext_moment, cdpr_pose pose, double res[6]);

/** Finds the pose at which the platform rests under the rest lengths and external load (damped Newton
 *  from guess, finite-difference Jacobian). On success stores the pose and the final residual norm
 *  relative to the weight; returns CDPR_ERR_STATICS when it does not converge. */
CDPR_API cdpr_status cdpr_static_equilibrium(const cdpr_model *model, cdpr_plant_work *work, const double *rest_length,
                                             cdpr_vec3 ext_force, cdpr_vec3 ext_moment, cdpr_pose guess,
                                             cdpr_pose *out, double *relative_residual);

/** Static stiffness at pose: K[6*i + j] = -d res_i / d x_j (N/m, N, N*m/rad), x = centre-of-mass
 *  displacement (world) and a small world rotation vector, by central differences of
 *  cdpr_static_residual. Returns 0, or 1 when a value is not finite. */
CDPR_API int cdpr_static_stiffness(const cdpr_model *model, cdpr_plant_work *work, const double *rest_length,
                                   cdpr_pose pose, double K[36]);

/** The yaw stiffness (N*m/rad) at pose with the other five coordinates free to settle (static
 *  condensation of K: k = K_yy - K_yr K_rr^-1 K_ry). */
CDPR_API double cdpr_condensed_yaw_stiffness(const double K[36]);

/** Tension distribution at pose for rigid towers: the tensions closest to T_ref (least squares) within
 *  [max(f_min, 1 N), f_max] whose wrench holds the platform's weight (the CLOSEST method of
 *  cdpr/distribution.h); T has n_cables entries. Sagging cables pull along their catenaries' end tangents for
 *  the tensions found (cdpr_distribution_solve; above CDPR_TD_MAX_CABLES cables the active-set pass on the floors,
 *  repeated alike on the linearised pulls). Returns 0, -2 when no such tensions exist (the cables
 *  cannot hold the platform there; T then shows why: the closest tensions without the ceilings, with a
 *  cable above its f_max, or failing that with cables held at their floors), -1 when out of memory. */
CDPR_API int cdpr_tension_distribution(const cdpr_model *model, cdpr_pose pose, const double *T_ref, double *T);

/** cdpr_tension_distribution prepared for many poses with the same T_ref (copied): allocates here, nothing
 *  when solving. NULL when out of memory or for more than CDPR_TD_MAX_CABLES cables; free with
 *  cdpr_tension_solver_destroy. */
typedef struct cdpr_tension_solver cdpr_tension_solver;
CDPR_API cdpr_tension_solver *cdpr_tension_solver_create(const cdpr_model *model, const double *T_ref);
/** The tensions of cdpr_tension_distribution at pose (the same numbers): 0, or -2 when none exist (T is then
 *  not the attempt that shows why). */
CDPR_API int cdpr_tension_solver_solve(cdpr_tension_solver *solver, cdpr_pose pose, double *T);
/** Frees a solver (NULL is fine). */
CDPR_API void cdpr_tension_solver_destroy(cdpr_tension_solver *solver);

/** Rest lengths at which the cables carry tensions T (at the platform end) at pose when the towers are rigid:
 *  eq. 3-4 inverted for a straight cable, the catenary's (cdpr_catenary_rest_length) for a sagging one (NAN
 *  where no rest length gives T). */
CDPR_API void cdpr_rest_lengths_for_tensions(const cdpr_model *model, cdpr_pose pose, const double *T, double *l0);

/** The lengths (m) of the cables as they hang at pose carrying T with rigid towers: the chord |l_i| of a
 *  straight cable, the stretched arc length l0 + stretch of a sagging one (the `rigid` rest lengths with sag). */
CDPR_API void cdpr_hanging_lengths_for_tensions(const cdpr_model *model, cdpr_pose pose, const double *T, double *len);

/** 1 when a cable of the model sags (sag: irvine): its pull is then along its catenary's end tangent, and the
 *  tension distribution above is solved with those tangents. */
CDPR_API int cdpr_cables_sag(const cdpr_model *model);

#ifdef __cplusplus
}
#endif
#endif

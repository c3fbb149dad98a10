/* cdpr/fk.h — forward kinematics: the pose for given cable lengths.
 *
 * Rigid (geometric): the pose whose cable lengths |l_i| = |a_i - R b_i - r| (eq. 1, undeformed proximal
 * anchors) equal the given lengths L_i, for n >= 6 cables (fully constrained or redundant), by
 * Levenberg-Marquardt least squares on e_i = |l_i| - L_i. The Jacobian is exact: de_i = -W_i . (dr, dphi)
 * with W_i the column i of the structure matrix (cdpr/kinematics.h) and dphi a small world rotation.
 * Initial estimate (when none is given): the bounding-box method — with the rotation at zero, r lies in
 * the sphere of radius L_i around a_i - b_i, hence in the intersection of the spheres' boxes; its centre
 * starts the iteration. Local uniqueness: the smallest singular value of W (the length Jacobian) at the
 * solution; other solutions near the estimate are searched from the centres of the box's eight octants.
 *
 * Elasto-static: the pose at which the platform rests under gravity (and an external load) for given
 * REST lengths, with elastic cables (eq. 3-4) and bending towers (eq. 7) solved together: the static
 * equilibrium of cdpr/statics.h, started from the rigid solution for the rest lengths (n >= 6) or from the
 * bottom of the bounding box (fewer cables: the platform hangs).
 */
#ifndef CDPR_FK_H
#define CDPR_FK_H

#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/model.h"
#include "cdpr/plant.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Results of the rigid forward kinematics. */
typedef struct cdpr_fk_result {
    cdpr_pose pose;          /**< the solution */
    cdpr_pose estimate;      /**< the initial estimate used */
    double residual_rms;     /**< m, RMS of |l_i| - L_i at the solution */
    double residual_max;     /**< m, max | |l_i| - L_i | */
    int iterations;          /**< Levenberg-Marquardt iterations of the accepted solve */
    int converged;           /**< 1 when residual_max <= 1e-9 m (lengths consistent with a pose) */
    int rank;                /**< numerical rank of W at the solution (6 = locally unique) */
    double sigma_min;        /**< smallest singular value of W (unit force and moment rows in m) */
    double sigma_max;        /**< largest singular value of W */
    int locally_unique;      /**< 1 when rank = 6: no other pose with these lengths in a neighbourhood */
    int other_solutions;     /**< distinct consistent poses found from the octant starts besides this one */
    cdpr_pose other;         /**< the nearest such other pose (valid when other_solutions > 0) */
    cdpr_vec3 box_lo, box_hi; /**< m, the bounding box of the platform origin */
    int ambiguous;           /**< 1 when another pose was found and the start (guess or estimate) is about as near
                                  it as the pose: their distances (m + rad) from the start differ by less than a
                                  tenth of the distance between them; the lengths do not pick one (a mirror pair
                                  of a symmetric layout), a guess near the intended pose does */
} cdpr_fk_result;

/** The pose whose geometric cable lengths are lengths[0..n-1] (m). guess may be NULL (bounding box).
 *  search_others = 1 also runs the octant starts (nine solves instead of one); of two poses with the lengths
 *  the one nearer the start (guess, or the estimate) is pose, the other other. Returns CDPR_OK when
 *  converged, CDPR_ERR_STATICS when the lengths are inconsistent (the least-squares pose is still
 *  written, with its residual), CDPR_ERR_INPUT when n < 6 or a length is not positive and finite. */
CDPR_API cdpr_status cdpr_fk_rigid(const cdpr_model *model, const double *lengths, const cdpr_pose *guess,
                                   int search_others, cdpr_fk_result *res);

/** Results of the elasto-static forward kinematics. */
typedef struct cdpr_fk_elastic_result {
    cdpr_pose pose;           /**< the equilibrium pose */
    cdpr_pose estimate;       /**< the starting pose */
    double relative_residual; /**< net wrench at the pose over the weight */
    int stable;               /**< 1 when the symmetric part of the 6 x 6 stiffness there is positive definite */
    double min_stiffness_eigenvalue; /**< smallest eigenvalue of the symmetric part of the stiffness (N/m, N*m/rad mixed) */
} cdpr_fk_elastic_result;

/** The equilibrium pose for rest lengths (m, n entries) under gravity and an external force and moment
 *  (N, N*m about the centre of mass, world) with the towers' bending: cdpr_static_equilibrium from
 *  guess (NULL: the start described in the header comment). work: the plant's scratch (one per thread).
 *  tension (n entries, may be NULL) receives the tensions at the equilibrium. Returns CDPR_OK, or
 *  CDPR_ERR_STATICS when no equilibrium was found (the last pose and residual are written), or
 *  CDPR_ERR_INPUT for a rest length that is not positive and finite. */
CDPR_API cdpr_status cdpr_fk_elastic(const cdpr_model *model, cdpr_plant_work *work, const double *rest_lengths,
                                     cdpr_vec3 ext_force, cdpr_vec3 ext_moment, const cdpr_pose *guess,
                                     double *tension, cdpr_fk_elastic_result *res);

/** The bounding box of the platform origin for cable lengths (m) with the rotation at zero (the
 *  intersection of the boxes of the spheres |a_i - b_i - r| = L_i). Returns 0, or -1 when it is empty. */
CDPR_API int cdpr_fk_bounding_box(const cdpr_model *model, const double *lengths, cdpr_vec3 *lo, cdpr_vec3 *hi);

#ifdef __cplusplus
}
#endif
#endif

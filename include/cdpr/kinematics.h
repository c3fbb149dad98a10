/* cdpr/kinematics.h — cable vectors (eq. 1) and the structure matrix J^T (eq. 2).
 *
 *   l_i = a_i - R b_i - r                                             (eq. 1)
 *   J^T column i = [ u_i ; (R b_i) x u_i ],  u_i = l_i / |l_i|         (eq. 2)
 * r is the platform origin, R its rotation, a_i the undeformed proximal anchor, b_i the distal
 * anchor in the platform frame. Moments in J^T are taken about the platform origin, in world axes.
 * A cable of tension f_i pulls the platform with the wrench f_i * (column i of J^T).
 */
#ifndef CDPR_KINEMATICS_H
#define CDPR_KINEMATICS_H

#include "cdpr/export.h"
#include "cdpr/math.h"
#include "cdpr/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A platform pose: origin position (m, world) and Tait-Bryan angles (rad). */
typedef struct cdpr_pose {
    cdpr_vec3 p;   /**< m, platform origin in the world frame */
    double rpy[3]; /**< rad, roll, pitch, yaw */
} cdpr_pose;

/** Eq. 1 for one cable: l = a - R b - r, from the distal anchor b (platform frame) of a platform at
 *  position r with rotation R to the proximal anchor a (world). */
static inline cdpr_vec3 cdpr_cable_vector(cdpr_vec3 a, cdpr_vec3 b, cdpr_mat3 R, cdpr_vec3 r)
{
    return cdpr_v3_sub(cdpr_v3_sub(a, cdpr_m3_mul_v(R, b)), r);
}

/** Cable vectors l_i (eq. 1) and lengths |l_i| at a pose; l and length have n_cables entries (either may be NULL). */
CDPR_API void cdpr_cable_vectors(const cdpr_model *model, cdpr_pose pose, cdpr_vec3 *l, double *length);

/** J^T (eq. 2) at a pose, stored column by column: JT[6*i + k], k = 0..2 force, 3..5 moment about the
 *  platform origin (world axes). JT has 6*n_cables entries. */
CDPR_API void cdpr_structure_matrix(const cdpr_model *model, cdpr_pose pose, double *JT);

#ifdef __cplusplus
}
#endif
#endif

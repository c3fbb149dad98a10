/* kinematics.c — eq. 1 and eq. 2 of the paper. */
#include "cdpr/kinematics.h"

void cdpr_cable_vectors(const cdpr_model *model, cdpr_pose pose, cdpr_vec3 *l, double *length)
{
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    for (int i = 0; i < model->n_cables; ++i) {
        const cdpr_cable *c = &model->cables[i];
        cdpr_vec3 li = cdpr_cable_vector(c->proximal, c->def.distal, R, pose.p);
        if (l) l[i] = li;
        if (length) length[i] = cdpr_v3_norm(li);
    }
}

void cdpr_structure_matrix(const cdpr_model *model, cdpr_pose pose, double *JT)
{
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    for (int i = 0; i < model->n_cables; ++i) {
        const cdpr_cable *c = &model->cables[i];
        cdpr_vec3 rb = cdpr_m3_mul_v(R, c->def.distal);
        cdpr_vec3 li = cdpr_v3_sub(cdpr_v3_sub(c->proximal, rb), pose.p);
        cdpr_vec3 u = cdpr_v3_scale(li, 1.0 / cdpr_v3_norm(li));
        cdpr_vec3 m = cdpr_v3_cross(rb, u);
        double *col = JT + 6 * i;
        col[0] = u.x; col[1] = u.y; col[2] = u.z;
        col[3] = m.x; col[4] = m.y; col[5] = m.z;
    }
}

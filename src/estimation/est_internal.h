/* est_internal.h — private pieces of the estimator shared by its .c files. */
#ifndef CDPR_EST_INTERNAL_H
#define CDPR_EST_INTERNAL_H

#include "cdpr/estimator.h"
#include "cdpr/math.h"

/** Squared height over `base` of the triangle (base, p, q); negative when it cannot close. */
double est_triangle_height_sq(double base, double p, double q);

/** Result of the least-squares fit of the lower lengths. */
typedef struct est_lsq_result {
    cdpr_vec3 p;    /* m, platform offset actual - target (fold mode: z from t and the chosen side) */
    double t;       /* m^2, fold mode: squared drop (W - p.z)^2 before clamping; 3D mode: (W - p.z)^2 */
    double rms;     /* m, rms length residual at the solution */
    int iterations; /* Gauss-Newton iterations */
    int converged;  /* 1 when the step fell below the tolerance */
} est_lsq_result;

/** Gauss-Newton fit of the offset p (zero rotation) to the n lengths L[k] = |v[k] - p|, v[k] being the
 *  vector from the k-th distal anchor at the target to its proximal anchor. fold = 1 when every v[k].z
 *  equals wbar (mirror symmetry about the proximal plane): the unknowns are then (p.x, p.y, t = (wbar -
 *  p.z)^2), regular at the fold; fold = 0: (p.x, p.y, p.z). side = +1 / -1 picks the branch below /
 *  above the proximal plane for the start (and, in fold mode, for p.z). */
void est_lsq_solve(int n, const cdpr_vec3 *v, const double *L, int fold, double wbar, int side, int max_iterations,
                   double step_tol, est_lsq_result *res);

/* The z row of R(rpy) minus that of the identity, (-sin p, cos p sin r, cos p cos r - 1) (frustum.c; yaw drops
 *  out): (R b)_z - b_z = row . b, the height error of a distal anchor b (cdpr_distal_height_error), for any
 *  number of anchors from one evaluation of the sines. */
void est_distal_height_row(const double rpy[3], double row[3]);
static inline double est_distal_height_dot(const double row[3], cdpr_vec3 b)
{
    return row[0] * b.x + row[1] * b.y + row[2] * b.z;
}

#endif

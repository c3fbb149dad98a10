/* tower.h — how a tower's bending becomes cable elongation (section III.B, eq. 7 superposed), the one
 * copy used by the plant's tower-cable solve and by the estimator's prediction of the anchor shifts
 * (private to the library; inline because the plant's right-hand side runs it for every tower).
 *
 * A tower's k cables pull its anchors horizontally: cable b with tension T_b along its horizontal pull
 * h_b (the horizontal part of -u_b, u_b the unit vector from the distal to the proximal anchor). The
 * anchor of cable a then moves by d_a = sum_b C_ab T_b h_b (C: the cantilever influence coefficients,
 * cdpr_cantilever_influence), and cable a sees the elongation e_a = d_a . q_a, where q_a is
 *   - the unit horizontal direction of h_a for the paper's rule (CDPR_TOWER_PAPER), or
 *   - h_a itself, the projection of the displacement on the cable (CDPR_TOWER_PROJECTED, and
 *     CDPR_TOWER_RECIPROCAL, whose stretch L + u . d - l0 is the same; it differs from PROJECTED in the
 *     force on the platform, docs/model.md).
 * So e = G T with G_ab = C_ab (h_b . q_a): G is the elongation cable a sees per N of cable b's tension
 * on the same tower. For PROJECTED and RECIPROCAL it is symmetric positive semi-definite; for PAPER it
 * is diag(1 / |h_a|) times that matrix.
 */
#ifndef CDPR_CORE_TOWER_H
#define CDPR_CORE_TOWER_H

#include <math.h>

#include "cdpr/model.h"

/* The direction q of the rule for a cable whose horizontal pull on the tower is (hx, hy). */
static inline void cdpr_tower_coupling_direction(cdpr_tower_coupling rule, double hx, double hy, double *qx,
                                                 double *qy)
{
    if (rule == CDPR_TOWER_PAPER) {
        double hn2 = hx * hx + hy * hy, inv = hn2 > 0.0 ? 1.0 / sqrt(hn2) : 0.0;
        hx *= inv;
        hy *= inv;
    }
    *qx = hx;
    *qy = hy;
}

/* Row a of G for a tower of k cables: G_ab = C_ab (h_b . q_a), C row a of the tower's influence
 * coefficients (CDPR_MAX_CABLES_PER_TOWER apart), h the cables' horizontal pulls. */
static inline void cdpr_tower_coupling_row(cdpr_tower_coupling rule, int k, const double *C_row, const double *hx,
                                           const double *hy, int a, double *G_row)
{
    double qx, qy;
    cdpr_tower_coupling_direction(rule, hx[a], hy[a], &qx, &qy);
    for (int b = 0; b < k; ++b) G_row[b] = C_row[b] * (hx[b] * qx + hy[b] * qy);
}

#endif

/* frustum.c — the closed-form pieces of the estimator: eq. 8-10 (frustum height), eq. 13 (smoothed
 * sign), eq. 16-17 (distal anchor height error) and l* (the cable law of eq. 3-4 inverted). */
#include "cdpr/estimator.h"

#include <math.h>

#include "estimation/est_internal.h"

/* The squared height over the side `base` of the triangle of sides base, p, q: 4 A^2 / base^2 with
 * the area A by Kahan's ordering of Heron's formula, accurate for needle-like triangles (eq. 10's
 * triangle is one: h1 + h2 is barely longer than c - b when the drop is small). Negative when the
 * three sides cannot close. */
double est_triangle_height_sq(double base, double p, double q)
{
    double s[3] = {fabs(base), fabs(p), fabs(q)};
    /* sort descending: s[0] >= s[1] >= s[2] */
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2 - i; ++j)
            if (s[j] < s[j + 1]) {
                double t = s[j];
                s[j] = s[j + 1];
                s[j + 1] = t;
            }
    double a = s[0], b = s[1], c = s[2];
    double prod = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c)); /* = 16 A^2 */
    return prod / (4.0 * base * base);
}

/* sqrt of a squared height, clamping a negative value to zero and flagging it. */
static double clamped_sqrt(double x, double inconsistency_max, unsigned *flags)
{
    if (x >= 0.0) return sqrt(x);
    if (flags) {
        *flags |= CDPR_EST_FLAG_CLAMPED;
        if (-x > inconsistency_max * inconsistency_max) *flags |= CDPR_EST_FLAG_INCONSISTENT;
    }
    return 0.0;
}

double cdpr_frustum_height(const double l[4], double d, double a, double c, double b, double inconsistency_max,
                           double *h1, double *h2, unsigned *flags)
{
    double D = fabs(d - a), C = fabs(c - b);
    if (!(D > 0.0) || !(C > 0.0)) {
        if (flags) *flags |= CDPR_EST_FLAG_INCONSISTENT;
        if (h1) *h1 = 0.0;
        if (h2) *h2 = 0.0;
        return 0.0;
    }
    /* eq. 8: face with the lateral edges l*_1, l*_4; eq. 9: the opposite face, l*_2, l*_3.
     * Sliding one leg of the trapezoid along its parallel sides turns it into the triangle
     * (|d - a|, l*_1, l*_4) of the same height. */
    double g1 = clamped_sqrt(est_triangle_height_sq(D, l[0], l[3]), inconsistency_max, flags);
    double g2 = clamped_sqrt(est_triangle_height_sq(D, l[1], l[2]), inconsistency_max, flags);
    /* eq. 10: the section normal to the edges d, a is the trapezoid (c, b, h1, h2). */
    double h = clamped_sqrt(est_triangle_height_sq(C, g1, g2), inconsistency_max, flags);
    if (h1) *h1 = g1;
    if (h2) *h2 = g2;
    return h;
}

double cdpr_smooth_sign(double alpha, double k, double c)
{
    /* 2 / (1 + exp(-x)) - 1 = tanh(x / 2), which never overflows. */
    return tanh(0.5 * k * (alpha - c));
}

void est_distal_height_row(const double rpy[3], double row[3])
{
    /* z row of R = Rz(yaw) Ry(pitch) Rx(roll): (-sin p, cos p sin r, cos p cos r); yaw drops out.
     * (R b)_z - b_z is written so that no 1 - cos(.) difference is formed: cos p cos r - 1 =
     * -(2 sin^2(p/2) + 2 sin^2(r/2) - 4 sin^2(p/2) sin^2(r/2)). */
    double r = rpy[0], p = rpy[1];
    double sp2 = sin(0.5 * p), sr2 = sin(0.5 * r);
    row[0] = -sin(p);
    row[1] = cos(p) * sin(r);
    row[2] = -(2.0 * sp2 * sp2 + 2.0 * sr2 * sr2 - 4.0 * sp2 * sp2 * sr2 * sr2);
}

double cdpr_distal_height_error(const double rpy[3], cdpr_vec3 b)
{
    double row[3];
    est_distal_height_row(rpy, row);
    return est_distal_height_dot(row, b);
}

double cdpr_lower_segment_length(const cdpr_cable_law *law, double l0, double f, double shift)
{
    double dl = f > 0.0 ? cdpr_cable_stretch_for_force(law, l0, f) : 0.0;
    return l0 + dl + shift;
}

/* catenary_kernel.h — the formulas of Irvine's elastic catenary (cdpr/catenary.h), private to the library and
 * inline: the one copy behind the public functions of core/catenary.c and the plant's joint solve of a tower's
 * sagging cables (plant/plant_sag.c), which runs them for every cable in every right-hand side and gains from
 * having them inlined. The public functions are the documented ones; these have their contracts. */
#ifndef CDPR_CORE_CATENARY_KERNEL_H
#define CDPR_CORE_CATENARY_KERNEL_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "cdpr/catenary.h"

#define CATK_INLINE static inline __attribute__((always_inline))

/* The rope from A over the rest length len, with pulls (H, V) at A: the end tensions, the horizontal and
 * vertical reach of the inextensible part, x_c = (H / w)(asinh(V_B / H) - asinh(V / H)) and
 * z_c = (T_B - T_A) / w, and their derivatives. Written without cancellation for any w >= 0:
 *   T_B - T_A = w len (V + V_B) / (T_A + T_B), so z_c = len (V + V_B) / (T_A + T_B);
 *   asinh(V_B / H) - asinh(V / H) = log(phi_B / phi_A), phi = V + T (= H^2 / (T - V)), and
 *   phi_B - phi_A = w len (1 + (V + V_B) / (T_A + T_B)), so x_c = H len m / phi_A * log1p(q) / q with
 *   q = w len m / phi_A (mirrored through psi = T - V when V + V_B < 0). */
typedef struct segment {
    double TA, TB;  /* N, tensions at the two ends */
    double xc, zc;  /* m, reach of the inextensible rope */
    double xc_H;    /* m/N, x_c / H */
    double mean;    /* N, mean tension over the rest length */
    double sigma;   /* m/N, (V_B / T_B - V / T_A) / w: d z_c / dV */
    double xi;      /* m/N, d x_c / dV = d z_c / dH */
    double iTB;     /* 1/N, 1 / T_B */
} segment;

/* log1p(q) / q for q >= 0: below 0.02 by its series (ten terms: the first left out is below 1e-17), which
 * is also the taut cable's range (q ~ w l0 / T) and costs no division. */
static inline double log1p_over(double q)
{
    if (q < 0.02)
        return 1.0 + q * (-1.0 / 2 + q * (1.0 / 3 + q * (-1.0 / 4 + q * (1.0 / 5 + q * (-1.0 / 6 + q * (1.0 / 7 + q * (-1.0 / 8 + q * (1.0 / 9 + q * (-1.0 / 10)))))))));
    return log1p(q) / q;
}

CATK_INLINE void rope_segment(double w, double len, double H, double V, segment *g)
{
    double VB = V + w * len, H2 = H * H;
    double TA = sqrt(H2 + V * V), TB = sqrt(H2 + VB * VB);
    double Ssum = V + VB, ratio = Ssum / (TA + TB);
    double m, inv_phi;
    if (Ssum >= 0.0) {
        m = 1.0 + ratio;
        inv_phi = V >= 0.0 ? 1.0 / (V + TA) : (TA - V) / H2;
    } else {
        m = 1.0 - ratio;
        inv_phi = VB <= 0.0 ? 1.0 / (TB - VB) : (TB + VB) / H2;
    }
    double a = len * m * inv_phi, lq = log1p_over(w * a);
    double iTATB = 1.0 / (TA * TB), iTA = TB * iTATB;
    g->TA = TA;
    g->TB = TB;
    g->iTB = TA * iTATB;
    g->zc = len * ratio;
    g->xc_H = a * lq;
    g->xc = H * g->xc_H;
    /* mean tension: (1 / (2 w len)) [V T + H^2 asinh(V / H)] from A to B, without cancellation */
    g->mean = 0.5 * (TB + V * ratio + H2 * m * inv_phi * lq);
    if (w * len == 0.0)
        g->sigma = len * H2 * iTA * iTA * iTA;
    else if (V * VB > 0.0) /* same sign: V_B T_A - V T_B = H^2 w len (V + V_B) / (V_B T_A + V T_B) */
        g->sigma = len * H2 * Ssum * iTATB / (VB * TA + V * TB);
    else /* opposite signs: the two terms add */
        g->sigma = (VB * g->iTB - V * iTA) / w;
    g->xi = -H * len * ratio * iTATB;
}

/* The law of eq. 3 x eq. 4 at stretch dl and rate: its value and slope d f / d(dl). Where the cable is taut
 * (activation 1 and Voigt force above the positive part's knee, both to double precision) the law is the
 * linear Voigt rod, evaluated here without the exponentials; elsewhere the law of cdpr/cable.h itself. */
CATK_INLINE double law_force(const cdpr_cable_law *law, double l0, double dl, double rate, double *slope)
{
    double k, c;
    cdpr_cable_voigt_coefficients(law, l0, &k, &c);
    double fv = k * dl + c * rate;
    if (cdpr_cable_fully_active(law, dl) && fv * law->act_b > -CDPR_ACTIVATION_SATURATED * k) {
        *slope = k;
        return fv;
    }
    return cdpr_cable_force_and_slope(law, l0, dl, rate, slope);
}

/* cdpr_catenary_stretch_rate for the chord (span, rise) of length C. */
CATK_INLINE double catk_stretch_rate_chord(double span, double rise, double C, const double rates[3],
                                           const cdpr_catenary_memory *mem)
{
    if (!rates) return 0.0;
    double rate = (C > 0.0 ? (span * rates[0] + rise * rates[1]) / C : 0.0) - rates[2];
    if (mem && mem->valid) { /* the sag's share, from the remembered sensitivity against the straight cable's */
        double Cm = sqrt(mem->p[0] * mem->p[0] + mem->p[1] * mem->p[1]);
        if (Cm > 0.0)
            rate += (mem->S[2][0] - mem->p[0] / Cm) * rates[0] + (mem->S[2][1] - mem->p[1] / Cm) * rates[1] +
                    (mem->S[2][2] + 1.0) * rates[2];
    }
    return rate;
}

CATK_INLINE double catk_stretch_rate(double span, double rise, const double rates[3], const cdpr_catenary_memory *mem)
{
    return catk_stretch_rate_chord(span, rise, sqrt(span * span + rise * rise), rates, mem);
}

CATK_INLINE void catk_linearize(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                             const cdpr_catenary_solution *x, cdpr_catenary_lin *out)
{
    segment g;
    double H = x->H, V = x->V, dl = x->stretch;
    rope_segment(w, l0, H, V, &g);
    double Tm = g.mean, iTm = 1.0 / Tm, lam = dl * iTm, Vm = V + 0.5 * w * l0, il0 = 1.0 / l0;
    /* d Tm / d(H, V, l0) = (x_c, z_c, T_B - Tm) / l0 */
    double dTH = g.xc * il0, dTV = g.zc * il0, dTl = (g.TB - Tm) * il0;
    double fp, f = law_force(law, l0, dl, x->stretch_rate, &fp);
    /* The Jacobian of (r_x, r_z, r_law) on (H, V, stretch); d lam / d(H, V, l0) = -lam dTm / Tm, so with
     * b = (H, Vm) / Tm the geometric rows carry -lam b dTm. The law's row stays in N here: the inverse of the
     * matrix with that row in metres (divided by k = ES / l0, the scale of cdpr_catenary_lin) has the same
     * first two columns and its third multiplied by k, which is what dxdf and the step take. */
    double a02 = H * iTm, a12 = Vm * iTm, la02 = lam * a02, la12 = lam * a12;
    double a00 = lam - la02 * dTH + g.xc_H - g.sigma, a01 = g.xi - la02 * dTV;
    double a10 = g.xi - la12 * dTH, a11 = lam - la12 * dTV + g.sigma;
    /* third row: (-dTH, -dTV, fp) */
    double r0 = lam * H + g.xc - span, r1 = lam * Vm + g.zc - rise, r2 = f - Tm;
    out->tension_a = g.TA;
    out->tension_b = g.TB;
    out->mean_tension = Tm;
    out->r[0] = r0;
    out->r[1] = r1;
    out->r[2] = r2;
    out->stretch_rate = x->stretch_rate;
    /* the inverse by cofactors; singular when the determinant is below 1e-14 of the size of its terms */
    double c00 = a11 * fp + a12 * dTV, c01 = -(a12 * dTH + a10 * fp), c02 = a11 * dTH - a10 * dTV;
    double det = a00 * c00 + a01 * c01 + a02 * c02;
    double size = fabs(a00 * c00) + fabs(a01 * c01) + fabs(a02 * c02);
    out->singular = !(fabs(det) > 1e-14 * size);
    if (out->singular) {
        for (int i = 0; i < 3; ++i) {
            out->step[i] = 0.0;
            out->dxdf[i] = 0.0;
            for (int j = 0; j < 3; ++j) out->S[i][j] = 0.0;
        }
        return;
    }
    double id = 1.0 / det;
    double x00 = c00 * id, x10 = c01 * id, x20 = c02 * id;
    double x01 = -(a02 * dTV + a01 * fp) * id, x11 = (a00 * fp + a02 * dTH) * id, x21 = (a00 * dTV - a01 * dTH) * id;
    double x02 = (a01 * a12 - a02 * a11) * id, x12 = (a02 * a10 - a00 * a12) * id, x22 = (a00 * a11 - a01 * a10) * id;
    /* d r / d l0 (d f / d l0 taken as -f / l0, exact where taut): (P0, P1, -Pf); d r / d span = -e0, d r / d rise = -e1 */
    double P0 = H * g.iTB - la02 * dTl, P1 = (V + w * l0) * g.iTB + lam * 0.5 * w - la12 * dTl, Pf = f * il0 + dTl;
    out->S[0][0] = x00;
    out->S[0][1] = x01;
    out->S[0][2] = x02 * Pf - x00 * P0 - x01 * P1;
    out->S[1][0] = x10;
    out->S[1][1] = x11;
    out->S[1][2] = x12 * Pf - x10 * P0 - x11 * P1;
    out->S[2][0] = x20;
    out->S[2][1] = x21;
    out->S[2][2] = x22 * Pf - x20 * P0 - x21 * P1;
    out->dxdf[0] = -x02;
    out->dxdf[1] = -x12;
    out->dxdf[2] = -x22;
    out->step[0] = -(x00 * r0 + x01 * r1 + x02 * r2);
    out->step[1] = -(x10 * r0 + x11 * r1 + x12 * r2);
    out->step[2] = -(x20 * r0 + x21 * r1 + x22 * r2);
}

/* cdpr_catenary_predict for the chord length C = |(p[0], p[1])|. */
CATK_INLINE cdpr_catenary_solution catk_predict_chord(const cdpr_cable_law *law, double w, const double p[3], double C,
                                                   const double rates[3], const cdpr_catenary_memory *mem)
{
    if (!mem || !mem->valid) {
        cdpr_catenary_solution g = cdpr_catenary_guess(law, w, p[2], p[0], p[1]);
        g.stretch_rate = catk_stretch_rate_chord(p[0], p[1], C, rates, NULL);
        return g;
    }
    cdpr_catenary_solution x = mem->x;
    double d[3] = {p[0] - mem->p[0], p[1] - mem->p[1], p[2] - mem->p[2]};
    double rate = catk_stretch_rate_chord(p[0], p[1], C, rates, mem);
    double k, c;
    cdpr_cable_voigt_coefficients(law, p[2], &k, &c);
    double df = c * (rate - mem->x.stretch_rate); /* the Voigt force's change where the law is linear */
    x.H += mem->S[0][0] * d[0] + mem->S[0][1] * d[1] + mem->S[0][2] * d[2] + mem->dxdf[0] * df;
    x.V += mem->S[1][0] * d[0] + mem->S[1][1] * d[1] + mem->S[1][2] * d[2] + mem->dxdf[1] * df;
    x.stretch += mem->S[2][0] * d[0] + mem->S[2][1] * d[1] + mem->S[2][2] * d[2] + mem->dxdf[2] * df;
    x.stretch_rate = rate;
    if (!(x.H >= 0.5 * mem->x.H)) x.H = 0.5 * mem->x.H;
    if (!isfinite(x.V) || !isfinite(x.stretch)) x = mem->x;
    return x;
}

CATK_INLINE cdpr_catenary_solution catk_predict(const cdpr_cable_law *law, double w, const double p[3],
                                             const double rates[3], const cdpr_catenary_memory *mem)
{
    return catk_predict_chord(law, w, p, sqrt(p[0] * p[0] + p[1] * p[1]), rates, mem);
}

CATK_INLINE int catk_step_converged(const cdpr_cable_law *law, double l0, const cdpr_catenary_solution *x,
                                 const double step[3], double tension_scale)
{
    double tol = 1e-6 * tension_scale;
    /* the stretch's tolerance: the same fraction of the stretch, or of the stretch the tension scale makes */
    double tol_dl = 1e-6 * (fabs(x->stretch) + tension_scale * l0 / law->ES) + 1e-15;
    return fabs(step[0]) <= tol && fabs(step[1]) <= tol && fabs(step[2]) <= tol_dl;
}

CATK_INLINE int catk_apply(const cdpr_cable_law *law, double l0, cdpr_catenary_solution *x, const double step[3],
                        double tension_scale)
{
    double t = 1.0;
    if (step[0] < 0.0 && x->H + step[0] < 0.1 * x->H) t = 0.9 * x->H / -step[0];
    double dmax = 8.0 / law->act_b + fabs(x->stretch);
    if (fabs(step[2]) * t > dmax) t = dmax / fabs(step[2]);
    int converged = catk_step_converged(law, l0, x, step, tension_scale);
    x->H += t * step[0];
    x->V += t * step[1];
    x->stretch += t * step[2];
    return converged;
}

/* The memory of a solution x for parameters p from its last linearisation lin (the sensitivity block S, dxdf
 * copied as one: the two structures keep it contiguous). */
_Static_assert(offsetof(cdpr_catenary_lin, dxdf) == offsetof(cdpr_catenary_lin, S) + sizeof(double[3][3]),
               "cdpr_catenary_lin: S and dxdf contiguous");
_Static_assert(offsetof(cdpr_catenary_memory, dxdf) == offsetof(cdpr_catenary_memory, S) + sizeof(double[3][3]),
               "cdpr_catenary_memory: S and dxdf contiguous");
CATK_INLINE void catk_remember(cdpr_catenary_memory *mem, const cdpr_catenary_solution *x, const double p[3],
                               const cdpr_catenary_lin *lin)
{
    mem->x = *x;
    mem->p[0] = p[0];
    mem->p[1] = p[1];
    mem->p[2] = p[2];
    memcpy(mem->S, lin->S, sizeof(double[3][3]) + sizeof(double[3]));
    mem->valid = 1;
}

#endif

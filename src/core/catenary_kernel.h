/* catenary_kernel.h — the formulas of Irvine's elastic catenary (cdpr/catenary.h), private to the library and
 * inline: the one copy behind the public functions of core/catenary.c and the plant's joint solve of a tower's
 * sagging cables (plant/plant_sag.c), which runs them for every cable in every right-hand side and gains from
 * having them inlined. The public functions are the documented ones; these have their contracts. */
#ifndef CDPR_CORE_CATENARY_KERNEL_H
#define CDPR_CORE_CATENARY_KERNEL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "cdpr/catenary.h"

#define CATK_INLINE static inline __attribute__((always_inline))

/* Two cables at a time: the formulas below run on pairs of doubles, one cable per lane (GCC's vector
 * extension, which clang shares: element-wise IEEE arithmetic, so each lane rounds exactly as the same
 * scalar code would). The plant predicts, linearises and steps a tower's two cables in one pass; the
 * one-cable functions run the same code with the cable in both lanes and read lane 0. Branches become lane
 * selections. */
typedef double catk_v __attribute__((vector_size(16)));
typedef long long catk_m __attribute__((vector_size(16))); /* a lane's condition: all ones or all zeros */

CATK_INLINE catk_v catk_pair(double a, double b) { return (catk_v){a, b}; }
CATK_INLINE catk_v catk_both(double a) { return (catk_v){a, a}; }
CATK_INLINE catk_v catk_sel(catk_m m, catk_v a, catk_v b) { return (catk_v)(((catk_m)a & m) | ((catk_m)b & ~m)); }
CATK_INLINE catk_v catk_abs(catk_v a) { return (catk_v)((catk_m)a & (catk_m){INT64_MAX, INT64_MAX}); }
CATK_INLINE catk_v catk_sqrt(catk_v a)
{
#ifdef __SSE2__
    return _mm_sqrt_pd(a);
#else
    return (catk_v){sqrt(a[0]), sqrt(a[1])};
#endif
}
CATK_INLINE int catk_any(catk_m m) { return (m[0] | m[1]) != 0; }

/* The rope from A over the rest length len, with pulls (H, V) at A: the end tensions, the horizontal and
 * vertical reach of the inextensible part, x_c = (H / w)(asinh(V_B / H) - asinh(V / H)) and
 * z_c = (T_B - T_A) / w, and their derivatives. Written without cancellation for any w >= 0:
 *   T_B - T_A = w len (V + V_B) / (T_A + T_B), so z_c = len (V + V_B) / (T_A + T_B);
 *   asinh(V_B / H) - asinh(V / H) = log(phi_B / phi_A), phi = V + T (= H^2 / (T - V)), and
 *   phi_B - phi_A = w len (1 + (V + V_B) / (T_A + T_B)), so x_c = H len m / phi_A * log1p(q) / q with
 *   q = w len m / phi_A (mirrored through psi = T - V when V + V_B < 0: V -> -V_B, T_A -> T_B). */
typedef struct segment {
    catk_v TA, TB;  /* N, tensions at the two ends */
    catk_v xc, zc;  /* m, reach of the inextensible rope */
    catk_v xc_H;    /* m/N, x_c / H */
    catk_v mean;    /* N, mean tension over the rest length */
    catk_v sigma;   /* m/N, (V_B / T_B - V / T_A) / w: d z_c / dV */
    catk_v xi;      /* m/N, d x_c / dV = d z_c / dH */
    catk_v iTB;     /* 1/N, 1 / T_B */
} segment;

/* log1p(q) / q for q >= 0: below 0.02 by its series (ten terms: the first left out is below 1e-17), which
 * is also the taut cable's range (q ~ w l0 / T) and costs no division; above, log1p lane by lane. */
CATK_INLINE catk_v log1p_over(catk_v q)
{
    catk_v s = 1.0 + q * (-1.0 / 2 + q * (1.0 / 3 + q * (-1.0 / 4 + q * (1.0 / 5 + q * (-1.0 / 6 + q * (1.0 / 7 + q * (-1.0 / 8 + q * (1.0 / 9 + q * (-1.0 / 10)))))))));
    catk_m big = ~(q < 0.02); /* (NaN too) */
    if (catk_any(big))
        for (int i = 0; i < 2; ++i)
            if (big[i]) s[i] = log1p(q[i]) / q[i];
    return s;
}

CATK_INLINE void rope_segment(catk_v w, catk_v len, catk_v H, catk_v V, segment *g)
{
    catk_v VB = V + w * len, H2 = H * H;
    catk_v TA = catk_sqrt(H2 + V * V), TB = catk_sqrt(H2 + VB * VB);
    catk_v Ssum = V + VB, ratio = Ssum / (TA + TB);
    catk_m up = Ssum >= 0.0;
    catk_v Vs = catk_sel(up, V, -VB), Ts = catk_sel(up, TA, TB), m = 1.0 + catk_abs(ratio);
    /* 1 / phi: 1 / (V + T) when V >= 0, else (T - V) / H^2 (mirrored) */
    catk_m vpos = Vs >= 0.0;
    catk_v inv_phi = catk_sel(vpos, catk_both(1.0), Ts - Vs) / catk_sel(vpos, Vs + Ts, H2);
    catk_v a = len * m * inv_phi, lq = log1p_over(w * a);
    catk_v iTATB = 1.0 / (TA * TB), iTA = TB * iTATB;
    g->TA = TA;
    g->TB = TB;
    g->iTB = TA * iTATB;
    g->zc = len * ratio;
    g->xc_H = a * lq;
    g->xc = H * g->xc_H;
    /* mean tension: (1 / (2 w len)) [V T + H^2 asinh(V / H)] from A to B, without cancellation */
    g->mean = 0.5 * (TB + V * ratio + H2 * m * inv_phi * lq);
    /* weightless: len H^2 / T_A^3; V and V_B of the same sign: V_B T_A - V T_B = H^2 w len (V + V_B) /
     * (V_B T_A + V T_B); of opposite signs the two terms add */
    catk_m none = w * len == 0.0, same = V * VB > 0.0;
    catk_v num = catk_sel(none, len * H2 * iTA * iTA * iTA, catk_sel(same, len * H2 * Ssum * iTATB, VB * g->iTB - V * iTA));
    catk_v den = catk_sel(none, catk_both(1.0), catk_sel(same, VB * TA + V * TB, w));
    g->sigma = num / den;
    g->xi = -H * len * ratio * iTATB;
}

/* The law of eq. 3 x eq. 4 at stretch dl and rate: its value and slope d f / d(dl), with k = E S / l0 and
 * c = eta S / l0 (cdpr_cable_voigt_coefficients). Where the cable is taut (cdpr_cable_taut) the law is the
 * linear Voigt rod, evaluated here without the exponentials; elsewhere (the lanes *knee marks) the law of
 * cdpr/cable.h itself. */
CATK_INLINE catk_v law_force(const cdpr_cable_law *const law[2], catk_v l0, catk_v k, catk_v c, catk_v dl, catk_v rate,
                             catk_v *slope, int knee[2])
{
    catk_v fv = k * dl + c * rate;
    *slope = k;
    for (int i = 0; i < 2; ++i) {
        knee[i] = !cdpr_cable_taut(law[i], k[i], dl[i], fv[i]);
        if (knee[i]) {
            double fp;
            fv[i] = cdpr_cable_force_and_slope(law[i], l0[i], dl[i], rate[i], &fp);
            (*slope)[i] = fp;
        }
    }
    return fv;
}

/* cdpr_catenary_stretch_rate for the chord (span, rise) of length C: the stretch's sensitivity (a row of S)
 * times the rates, from the memory's; the straight chord's dC/dt - dl0/dt without one. */
CATK_INLINE double catk_stretch_rate_chord(double span, double rise, double C, const double rates[3],
                                           const cdpr_catenary_memory *mem)
{
    if (!rates) return 0.0;
    if (mem && mem->valid) return mem->S[2][0] * rates[0] + mem->S[2][1] * rates[1] + mem->S[2][2] * rates[2];
    return (C > 0.0 ? (span * rates[0] + rise * rates[1]) / C : 0.0) - rates[2];
}

CATK_INLINE double catk_stretch_rate(double span, double rise, const double rates[3], const cdpr_catenary_memory *mem)
{
    return catk_stretch_rate_chord(span, rise, sqrt(span * span + rise * rise), rates, mem);
}

/* cdpr_catenary_lin for two cables, one per lane. */
typedef struct catk_lin2 {
    catk_v r[3], step[3], S[3][3], dxdf[3];
    catk_v TA, TB, Tm;
    catk_v rate; /* the stretch rate of the law's residual and the step */
    catk_m singular;
} catk_lin2;

/* The two cables' states and parameters, one per lane; with rates, the stretch rate is the one the
 * linearisation's own sensitivity gives (catk_linearize2). */
typedef struct catk_pair_state {
    catk_v w, l0, span, rise;        /* N/m, m */
    catk_v H, V, stretch, rate;      /* the states (cdpr_catenary_solution) */
    catk_v ES, etaS;                 /* the laws' E S and eta S */
    int with_rates;                  /* 1: rates holds d(span, rise, l0)/dt */
    catk_v rates[3];
} catk_pair_state;

CATK_INLINE void catk_linearize2(const cdpr_cable_law *const law[2], const catk_pair_state *st, catk_lin2 *out)
{
    segment g;
    catk_v w = st->w, l0 = st->l0, H = st->H, V = st->V, dl = st->stretch;
    rope_segment(w, l0, H, V, &g);
    catk_v Tm = g.mean, iTm = 1.0 / Tm, lam = dl * iTm, Vm = V + 0.5 * w * l0, il0 = 1.0 / l0;
    /* d Tm / d(H, V, l0) = (x_c, z_c, T_B - Tm) / l0 */
    catk_v dTH = g.xc * il0, dTV = g.zc * il0, dTl = (g.TB - Tm) * il0;
    catk_v fp, cv = st->etaS * il0;
    int knee[2];
    catk_v f = law_force(law, l0, st->ES * il0, cv, dl, st->rate, &fp, knee);
    /* The Jacobian of (r_x, r_z, r_law) on (H, V, stretch); d lam / d(H, V, l0) = -lam dTm / Tm, so with
     * b = (H, Vm) / Tm the geometric rows carry -lam b dTm. The law's row stays in N here: the inverse of the
     * matrix with that row in metres (divided by k = ES / l0, the scale of cdpr_catenary_lin) has the same
     * first two columns and its third multiplied by k, which is what dxdf and the step take. */
    catk_v a02 = H * iTm, a12 = Vm * iTm, la02 = lam * a02, la12 = lam * a12;
    catk_v a00 = lam - la02 * dTH + g.xc_H - g.sigma, a01 = g.xi - la02 * dTV;
    catk_v a10 = g.xi - la12 * dTH, a11 = lam - la12 * dTV + g.sigma;
    /* third row: (-dTH, -dTV, fp) */
    catk_v r0 = lam * H + g.xc - st->span, r1 = lam * Vm + g.zc - st->rise;
    out->TA = g.TA;
    out->TB = g.TB;
    out->Tm = Tm;
    out->r[0] = r0;
    out->r[1] = r1;
    /* the inverse by cofactors; singular when the determinant is below 1e-14 of the size of its terms */
    catk_v c00 = a11 * fp + a12 * dTV, c01 = -(a12 * dTH + a10 * fp), c02 = a11 * dTH - a10 * dTV;
    catk_v det = a00 * c00 + a01 * c01 + a02 * c02;
    catk_v size = catk_abs(a00 * c00) + catk_abs(a01 * c01) + catk_abs(a02 * c02);
    catk_m regular = catk_abs(det) > 1e-14 * size;
    out->singular = ~regular;
    catk_v id = 1.0 / det;
    catk_v x00 = c00 * id, x10 = c01 * id, x20 = c02 * id;
    catk_v x01 = -(a02 * dTV + a01 * fp) * id, x11 = (a00 * fp + a02 * dTH) * id, x21 = (a00 * dTV - a01 * dTH) * id;
    catk_v x02 = (a01 * a12 - a02 * a11) * id, x12 = (a02 * a10 - a00 * a12) * id, x22 = (a00 * a11 - a01 * a10) * id;
    /* d r / d l0 (d f / d l0 taken as -f / l0, exact where taut): (P0, P1, -Pf); d r / d span = -e0, d r / d rise = -e1 */
    catk_v P0 = H * g.iTB - la02 * dTl, P1 = (V + w * l0) * g.iTB + lam * 0.5 * w - la12 * dTl, Pf = f * il0 + dTl;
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
    /* With rates: the stretch rate of the Voigt term is this linearisation's d(stretch)/dp . rates (the
     * straight cable's dC/dt - dl0/dt as w -> 0), not the state's; the law's value moves by c times the
     * difference where it is linear, by the law itself in the knee. */
    catk_v rate = st->rate;
    if (st->with_rates) {
        rate = out->S[2][0] * st->rates[0] + out->S[2][1] * st->rates[1] + out->S[2][2] * st->rates[2];
        catk_v df = cv * (rate - st->rate);
        for (int i = 0; i < 2; ++i)
            if (knee[i]) df[i] = cdpr_cable_force(law[i], l0[i], dl[i], rate[i]) - f[i];
        f += df;
    }
    out->rate = rate;
    catk_v r2 = f - Tm;
    out->r[2] = r2;
    out->step[0] = -(x00 * r0 + x01 * r1 + x02 * r2);
    out->step[1] = -(x10 * r0 + x11 * r1 + x12 * r2);
    out->step[2] = -(x20 * r0 + x21 * r1 + x22 * r2);
    if (catk_any(out->singular)) { /* step, S and dxdf zero in a singular lane */
        catk_v *v = &out->step[0];
        for (int j = 0; j < 3; ++j) v[j] = (catk_v)((catk_m)v[j] & regular);
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) out->S[j][i] = (catk_v)((catk_m)out->S[j][i] & regular);
        for (int j = 0; j < 3; ++j) out->dxdf[j] = (catk_v)((catk_m)out->dxdf[j] & regular);
    }
}

/* Lane i of a pair's linearisation as one cable's. */
CATK_INLINE void catk_lin2_lane(const catk_lin2 *l, int i, cdpr_catenary_lin *out)
{
    for (int j = 0; j < 3; ++j) {
        out->r[j] = l->r[j][i];
        out->step[j] = l->step[j][i];
        out->dxdf[j] = l->dxdf[j][i];
        for (int k = 0; k < 3; ++k) out->S[j][k] = l->S[j][k][i];
    }
    out->stretch_rate = l->rate[i];
    out->tension_a = l->TA[i];
    out->tension_b = l->TB[i];
    out->mean_tension = l->Tm[i];
    out->singular = l->singular[i] != 0;
}

/* One cable in both lanes (rates NULL: the state's stretch rate). */
CATK_INLINE void catk_pair_one(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                               const cdpr_catenary_solution *x, const double rates[3], catk_pair_state *st)
{
    st->with_rates = rates != NULL;
    for (int j = 0; j < 3; ++j) st->rates[j] = catk_both(rates ? rates[j] : 0.0);
    st->w = catk_both(w);
    st->l0 = catk_both(l0);
    st->span = catk_both(span);
    st->rise = catk_both(rise);
    st->H = catk_both(x->H);
    st->V = catk_both(x->V);
    st->stretch = catk_both(x->stretch);
    st->rate = catk_both(x->stretch_rate);
    st->ES = catk_both(law->ES);
    st->etaS = catk_both(law->etaS);
}

/* rates NULL: at the state's stretch rate (cdpr_catenary_linearize); else at the one its sensitivity gives. */
CATK_INLINE void catk_linearize(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                                const cdpr_catenary_solution *x, const double rates[3], cdpr_catenary_lin *out)
{
    const cdpr_cable_law *const laws[2] = {law, law};
    catk_pair_state st;
    catk_lin2 l;
    catk_pair_one(law, w, l0, span, rise, x, rates, &st);
    catk_linearize2(laws, &st, &l);
    catk_lin2_lane(&l, 0, out);
}

/* The prediction from two valid memories, one cable per lane (the warm half of catk_predict_chord): each
 * remembered solution moved along its sensitivity to the new parameters p and to the Voigt force's change
 * c (rate - remembered rate), rate the remembered sensitivity's (catk_stretch_rate_chord), with k and c of
 * cdpr_cable_voigt_coefficients. rates may be NULL for both (at rest). */
CATK_INLINE void catk_predict2(const cdpr_cable_law *const law[2], const double *const p[2],
                               const double *const rates[2], const cdpr_catenary_memory *const mem[2],
                               cdpr_catenary_solution *const out[2])
{
    const cdpr_catenary_memory *m0 = mem[0], *m1 = mem[1];
    catk_v d[3], S[3][3], dxdf[3], x[3], rate = catk_both(0.0);
    for (int j = 0; j < 3; ++j) {
        d[j] = catk_pair(p[0][j], p[1][j]) - catk_pair(m0->p[j], m1->p[j]);
        dxdf[j] = catk_pair(m0->dxdf[j], m1->dxdf[j]);
        for (int i = 0; i < 3; ++i) S[j][i] = catk_pair(m0->S[j][i], m1->S[j][i]);
    }
    if (rates[0]) {
        catk_v r0 = catk_pair(rates[0][0], rates[1][0]), r1 = catk_pair(rates[0][1], rates[1][1]);
        catk_v r2 = catk_pair(rates[0][2], rates[1][2]);
        rate = S[2][0] * r0 + S[2][1] * r1 + S[2][2] * r2;
    }
    catk_v c = catk_pair(law[0]->etaS, law[1]->etaS) * (1.0 / catk_pair(p[0][2], p[1][2]));
    catk_v H0 = catk_pair(m0->x.H, m1->x.H);
    catk_v df = c * (rate - catk_pair(m0->x.stretch_rate, m1->x.stretch_rate)); /* where the law is linear */
    x[0] = H0;
    x[1] = catk_pair(m0->x.V, m1->x.V);
    x[2] = catk_pair(m0->x.stretch, m1->x.stretch);
    for (int j = 0; j < 3; ++j) x[j] += S[j][0] * d[0] + S[j][1] * d[1] + S[j][2] * d[2] + dxdf[j] * df;
    catk_v Hmin = 0.5 * H0;
    x[0] = catk_sel(x[0] >= Hmin, x[0], Hmin);
    catk_m finite = (x[1] - x[1] == 0.0) & (x[2] - x[2] == 0.0);
    for (int i = 0; i < 2; ++i) {
        if (!finite[i]) {
            *out[i] = mem[i]->x;
            continue;
        }
        out[i]->H = x[0][i];
        out[i]->V = x[1][i];
        out[i]->stretch = x[2][i];
        out[i]->stretch_rate = rate[i];
    }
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
    cdpr_catenary_solution x;
    cdpr_catenary_solution *const out[2] = {&x, &x};
    const cdpr_cable_law *const laws[2] = {law, law};
    const double *const ps[2] = {p, p}, *const rs[2] = {rates, rates};
    const cdpr_catenary_memory *const mems[2] = {mem, mem};
    catk_predict2(laws, ps, rs, mems, out);
    return x;
}

CATK_INLINE cdpr_catenary_solution catk_predict(const cdpr_cable_law *law, double w, const double p[3],
                                             const double rates[3], const cdpr_catenary_memory *mem)
{
    return catk_predict_chord(law, w, p, sqrt(p[0] * p[0] + p[1] * p[1]), rates, mem);
}

/* The lanes where a step from the stretch, with the tension scale (N), is below the convergence tolerance:
 * 1e-6 of the scale on H and V; on the stretch the same fraction of the stretch, or of the stretch the tension
 * scale makes (scale l0 / ES). */
CATK_INLINE catk_m catk_converged2(catk_v l0, catk_v ES, catk_v stretch, const catk_v step[3], catk_v scale)
{
    catk_v tol = 1e-6 * scale, tol_dl = 1e-6 * (catk_abs(stretch) + scale * l0 / ES) + 1e-15;
    return (catk_abs(step[0]) <= tol) & (catk_abs(step[1]) <= tol) & (catk_abs(step[2]) <= tol_dl);
}

/* The fraction of a step cdpr_catenary_apply takes: shortened so that H keeps a tenth of itself and the
 * stretch moves by at most 8 activation widths (8 / b) more than it is. */
CATK_INLINE catk_v catk_step_fraction(catk_v act_b, catk_v H, catk_v stretch, const catk_v step[3])
{
    catk_v t = catk_sel((step[0] < 0.0) & (H + step[0] < 0.1 * H), 0.9 * H / -step[0], catk_both(1.0));
    catk_v dmax = 8.0 / act_b + catk_abs(stretch), s2 = catk_abs(step[2]);
    return catk_sel(s2 * t > dmax, dmax / s2, t);
}

CATK_INLINE int catk_step_converged(const cdpr_cable_law *law, double l0, const cdpr_catenary_solution *x,
                                 const double step[3], double tension_scale)
{
    catk_v st[3] = {catk_both(step[0]), catk_both(step[1]), catk_both(step[2])};
    return catk_converged2(catk_both(l0), catk_both(law->ES), catk_both(x->stretch), st, catk_both(tension_scale))[0] != 0;
}

CATK_INLINE int catk_apply(const cdpr_cable_law *law, double l0, cdpr_catenary_solution *x, const double step[3],
                        double tension_scale)
{
    catk_v st[3] = {catk_both(step[0]), catk_both(step[1]), catk_both(step[2])};
    double t = catk_step_fraction(catk_both(law->act_b), catk_both(x->H), catk_both(x->stretch), st)[0];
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

/* The same from lane i of a pair's linearisation. */
CATK_INLINE void catk_remember_lane(cdpr_catenary_memory *mem, const cdpr_catenary_solution *x, const double p[3],
                                    const catk_lin2 *l, int i)
{
    mem->x = *x;
    mem->p[0] = p[0];
    mem->p[1] = p[1];
    mem->p[2] = p[2];
    for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) mem->S[j][k] = l->S[j][k][i];
        mem->dxdf[j] = l->dxdf[j][i];
    }
    mem->valid = 1;
}

#endif

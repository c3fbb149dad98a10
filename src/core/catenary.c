/* catenary.c — Irvine's elastic catenary with the cable law of eq. 3 x eq. 4 (cdpr/catenary.h). */
#include "cdpr/catenary.h"

#include <math.h>
#include <stddef.h>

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
static double log1p_over(double q)
{
    if (q < 0.02)
        return 1.0 + q * (-1.0 / 2 + q * (1.0 / 3 + q * (-1.0 / 4 + q * (1.0 / 5 + q * (-1.0 / 6 + q * (1.0 / 7 + q * (-1.0 / 8 + q * (1.0 / 9 + q * (-1.0 / 10)))))))));
    return log1p(q) / q;
}

static void rope_segment(double w, double len, double H, double V, segment *g)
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
static double law_force(const cdpr_cable_law *law, double l0, double dl, double rate, double *slope)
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

/* The inverse of a 3 x 3 matrix by its cofactors; -1 when it is singular to double precision (the
 * determinant below 1e-14 of the size of its terms). */
static int inverse3(double A[3][3], double X[3][3])
{
    double c00 = A[1][1] * A[2][2] - A[1][2] * A[2][1];
    double c01 = A[1][2] * A[2][0] - A[1][0] * A[2][2];
    double c02 = A[1][0] * A[2][1] - A[1][1] * A[2][0];
    double det = A[0][0] * c00 + A[0][1] * c01 + A[0][2] * c02;
    double size = fabs(A[0][0] * c00) + fabs(A[0][1] * c01) + fabs(A[0][2] * c02);
    if (!(fabs(det) > 1e-14 * size)) return -1;
    double id = 1.0 / det;
    X[0][0] = c00 * id;
    X[1][0] = c01 * id;
    X[2][0] = c02 * id;
    X[0][1] = (A[0][2] * A[2][1] - A[0][1] * A[2][2]) * id;
    X[1][1] = (A[0][0] * A[2][2] - A[0][2] * A[2][0]) * id;
    X[2][1] = (A[0][1] * A[2][0] - A[0][0] * A[2][1]) * id;
    X[0][2] = (A[0][1] * A[1][2] - A[0][2] * A[1][1]) * id;
    X[1][2] = (A[0][2] * A[1][0] - A[0][0] * A[1][2]) * id;
    X[2][2] = (A[0][0] * A[1][1] - A[0][1] * A[1][0]) * id;
    return 0;
}

double cdpr_catenary_stretch_rate(double span, double rise, const double rates[3], const cdpr_catenary_memory *mem)
{
    if (!rates) return 0.0;
    double C = sqrt(span * span + rise * rise);
    double rate = (C > 0.0 ? (span * rates[0] + rise * rates[1]) / C : 0.0) - rates[2];
    if (mem && mem->valid) { /* the sag's share, from the remembered sensitivity against the straight cable's */
        double Cm = sqrt(mem->p[0] * mem->p[0] + mem->p[1] * mem->p[1]);
        if (Cm > 0.0)
            rate += (mem->S[2][0] - mem->p[0] / Cm) * rates[0] + (mem->S[2][1] - mem->p[1] / Cm) * rates[1] +
                    (mem->S[2][2] + 1.0) * rates[2];
    }
    return rate;
}

void cdpr_catenary_linearize(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                             const cdpr_catenary_solution *x, cdpr_catenary_lin *out)
{
    segment g;
    double H = x->H, V = x->V, dl = x->stretch;
    rope_segment(w, l0, H, V, &g);
    double Tm = g.mean, iTm = 1.0 / Tm, lam = dl * iTm, Vm = V + 0.5 * w * l0, il0 = 1.0 / l0;
    /* d Tm / d(H, V, l0) = (x_c, z_c, T_B - Tm) / l0 */
    double dTH = g.xc * il0, dTV = g.zc * il0, dTl = (g.TB - Tm) * il0;
    double lamH = -lam * iTm * dTH, lamV = -lam * iTm * dTV, laml = -lam * iTm * dTl;
    double inv_k = l0 / law->ES; /* the law's row in metres, like the two geometric rows */
    double fp, f = law_force(law, l0, dl, x->stretch_rate, &fp);
    double J[3][3] = {
        {lam + H * lamH + g.xc_H - g.sigma, H * lamV + g.xi, H * iTm},
        {Vm * lamH + g.xi, lam + Vm * lamV + g.sigma, Vm * iTm},
        {-dTH * inv_k, -dTV * inv_k, fp * inv_k},
    };
    out->tension_a = g.TA;
    out->tension_b = g.TB;
    out->mean_tension = Tm;
    out->r[0] = lam * H + g.xc - span;
    out->r[1] = lam * Vm + g.zc - rise;
    out->r[2] = f - Tm;
    /* d r / d l0 (d f / d l0 taken as -f / l0, exact where taut); d r / d span = -e0, d r / d rise = -e1 */
    double P2[3] = {H * laml + H * g.iTB, Vm * laml + lam * 0.5 * w + (V + w * l0) * g.iTB, (-f * il0 - dTl) * inv_k};
    double X[3][3];
    out->singular = inverse3(J, X) != 0;
    if (out->singular) {
        for (int i = 0; i < 3; ++i) {
            out->step[i] = 0.0;
            out->dxdf[i] = 0.0;
            for (int j = 0; j < 3; ++j) out->S[i][j] = 0.0;
        }
        out->stretch_rate = x->stretch_rate;
        return;
    }
    for (int i = 0; i < 3; ++i) {
        out->S[i][0] = X[i][0];
        out->S[i][1] = X[i][1];
        out->S[i][2] = -(X[i][0] * P2[0] + X[i][1] * P2[1] + X[i][2] * P2[2]);
        out->dxdf[i] = -inv_k * X[i][2];
    }
    out->stretch_rate = x->stretch_rate;
    double r2 = out->r[2] * inv_k;
    for (int i = 0; i < 3; ++i) out->step[i] = -(X[i][0] * out->r[0] + X[i][1] * out->r[1] + X[i][2] * r2);
}

cdpr_catenary_solution cdpr_catenary_guess(const cdpr_cable_law *law, double w, double l0, double span, double rise)
{
    cdpr_catenary_solution x = {0.0, 0.0, 0.0, 0.0};
    double C = sqrt(span * span + rise * rise);
    double k, c;
    cdpr_cable_voigt_coefficients(law, l0, &k, &c);
    (void)c;
    double T = k * (C - l0);
    if (C > 0.0 && T > w * l0) { /* taut: the straight cable, its weight shared by the ends */
        x.H = T * span / C;
        x.V = T * rise / C - 0.5 * w * l0;
        x.stretch = C - l0;
    } else if (span > 0.0 && w > 0.0) { /* slack: the parabola of a rope of length l0 over the span */
        double ratio = (l0 * l0 - rise * rise) / (span * span);
        double lam0 = ratio > 1.0 ? sqrt(3.0 * (ratio - 1.0)) : 0.2;
        x.H = w * span / (2.0 * lam0);
        x.V = x.H * rise / span - 0.5 * w * l0;
        x.stretch = sqrt(x.H * x.H + x.V * x.V) / k;
    } else { /* vertical, or weightless and slack: a small pull along the chord */
        double t = (w * l0 > 0.0 ? w * l0 : 1e-9 * k * l0);
        x.H = span > 0.0 ? t * span / (C > 0.0 ? C : 1.0) : 1e-9 * t;
        x.V = rise >= 0.0 ? t * 0.5 : -t * 0.5;
        x.stretch = t / k;
    }
    if (!(x.H > 0.0)) x.H = 1e-12 * (fabs(x.V) + w * l0) + 1e-300;
    return x;
}

cdpr_catenary_solution cdpr_catenary_predict(const cdpr_cable_law *law, double w, const double p[3],
                                             const double rates[3], const cdpr_catenary_memory *mem)
{
    if (!mem || !mem->valid) {
        cdpr_catenary_solution g = cdpr_catenary_guess(law, w, p[2], p[0], p[1]);
        g.stretch_rate = cdpr_catenary_stretch_rate(p[0], p[1], rates, NULL);
        return g;
    }
    cdpr_catenary_solution x = mem->x;
    double d[3] = {p[0] - mem->p[0], p[1] - mem->p[1], p[2] - mem->p[2]};
    double rate = cdpr_catenary_stretch_rate(p[0], p[1], rates, mem);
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

int cdpr_catenary_step_converged(const cdpr_cable_law *law, double l0, const cdpr_catenary_solution *x,
                                 const double step[3], double tension_scale)
{
    double tol = 1e-6 * tension_scale;
    /* the stretch's tolerance: the same fraction of the stretch, or of the stretch the tension scale makes */
    double tol_dl = 1e-6 * (fabs(x->stretch) + tension_scale * l0 / law->ES) + 1e-15;
    return fabs(step[0]) <= tol && fabs(step[1]) <= tol && fabs(step[2]) <= tol_dl;
}

int cdpr_catenary_apply(const cdpr_cable_law *law, double l0, cdpr_catenary_solution *x, const double step[3],
                        double tension_scale)
{
    double t = 1.0;
    if (step[0] < 0.0 && x->H + step[0] < 0.1 * x->H) t = 0.9 * x->H / -step[0];
    double dmax = 8.0 / law->act_b + fabs(x->stretch);
    if (fabs(step[2]) * t > dmax) t = dmax / fabs(step[2]);
    int converged = cdpr_catenary_step_converged(law, l0, x, step, tension_scale);
    x->H += t * step[0];
    x->V += t * step[1];
    x->stretch += t * step[2];
    return converged;
}

static double merit(const cdpr_cable_law *law, double l0, const cdpr_catenary_lin *lin)
{
    double k, c;
    cdpr_cable_voigt_coefficients(law, l0, &k, &c);
    (void)c;
    double r2 = lin->r[2] / k;
    return lin->r[0] * lin->r[0] + lin->r[1] * lin->r[1] + r2 * r2;
}

/* Damped Newton from x: the step shortened by cdpr_catenary_apply, and halved while it does not lower the
 * residual when it is large (a cold start far from the solution). The stretch rate is x's, held. */
static int newton(const cdpr_cable_law *law, double w, double l0, double span, double rise, cdpr_catenary_solution *x,
                  cdpr_catenary_lin *lin)
{
    for (int it = 1; it <= 80; ++it) {
        cdpr_catenary_linearize(law, w, l0, span, rise, x, lin);
        if (lin->singular || !isfinite(lin->r[0] + lin->r[1] + lin->r[2])) return -1;
        double scale = lin->tension_a + lin->tension_b;
        /* large: above 1e-3 of the tensions, or of the stretch (the law's knee can make Newton cycle in it) */
        int big = fabs(lin->step[0]) + fabs(lin->step[1]) > 1e-3 * scale ||
                  fabs(lin->step[2]) > 1e-3 * (fabs(x->stretch) + scale * l0 / law->ES);
        if (!big) {
            if (cdpr_catenary_apply(law, l0, x, lin->step, scale)) return it;
            continue;
        }
        double m0 = merit(law, l0, lin), frac = 1.0;
        cdpr_catenary_solution trial = *x;
        cdpr_catenary_lin tl;
        for (int half = 0; half < 30; ++half) {
            trial = *x;
            double st[3] = {frac * lin->step[0], frac * lin->step[1], frac * lin->step[2]};
            cdpr_catenary_apply(law, l0, &trial, st, scale);
            cdpr_catenary_linearize(law, w, l0, span, rise, &trial, &tl);
            if (isfinite(tl.r[0] + tl.r[1] + tl.r[2]) && merit(law, l0, &tl) < m0) break;
            frac *= 0.5;
        }
        *x = trial;
    }
    return -1;
}

int cdpr_catenary_solve(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                        const double rates[3], cdpr_catenary_memory *mem, cdpr_catenary_solution *out,
                        cdpr_catenary_lin *lin)
{
    double p[3] = {span, rise, l0};
    cdpr_catenary_lin scratch;
    if (!lin) lin = &scratch;
    cdpr_catenary_solution x = cdpr_catenary_predict(law, w, p, rates, mem);
    int it = newton(law, w, l0, span, rise, &x, lin);
    if (it < 0 && mem && mem->valid) { /* from memory it failed: once more cold */
        double rate = x.stretch_rate;
        x = cdpr_catenary_guess(law, w, l0, span, rise);
        x.stretch_rate = rate;
        it = newton(law, w, l0, span, rise, &x, lin);
    }
    if (it < 0) {
        cdpr_catenary_solution zero = {0.0, 0.0, 0.0, 0.0};
        if (out) *out = zero;
        if (mem) mem->valid = 0;
        return -1;
    }
    if (mem) {
        mem->x = x;
        for (int i = 0; i < 3; ++i) {
            mem->p[i] = p[i];
            mem->dxdf[i] = lin->dxdf[i];
            for (int j = 0; j < 3; ++j) mem->S[i][j] = lin->S[i][j];
        }
        mem->valid = 1;
    }
    if (out) *out = x;
    return it;
}

void cdpr_catenary_point(double w, double l0, const cdpr_catenary_solution *x, double s, double *px, double *pz)
{
    segment whole, part;
    rope_segment(w, l0, x->H, x->V, &whole);
    rope_segment(w, s, x->H, x->V, &part);
    /* the stretch is shared in proportion to the tension: dl / (l0 Tm) per N and m of rope */
    double lam = x->stretch / (l0 * whole.mean);
    *px = part.xc + lam * x->H * s;
    *pz = part.zc + lam * (x->V * s + 0.5 * w * s * s);
}

double cdpr_catenary_rest_length(const cdpr_cable_law *law, double w, double span, double rise, double T,
                                 cdpr_catenary_solution *out, double dHV[2])
{
    double C = sqrt(span * span + rise * rise);
    double l0 = cdpr_cable_rest_length_for_force(law, C, T);
    cdpr_catenary_memory mem = {{0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {{0.0}}, {0.0}, 0};
    cdpr_catenary_solution x = {0.0, 0.0, 0.0, 0.0};
    cdpr_catenary_lin lin;
    double last = HUGE_VAL;
    for (int it = 0; it < 60; ++it) {
        if (!(l0 > 0.0) || cdpr_catenary_solve(law, w, l0, span, rise, NULL, &mem, &x, &lin) < 0) break;
        double TA = sqrt(x.H * x.H + x.V * x.V), f = TA - T;
        /* d T_A / d l0 from the solution's sensitivity (column l0 of S) */
        double slope = (x.H * lin.S[0][2] + x.V * lin.S[1][2]) / TA;
        if (!(slope < 0.0)) break; /* a longer rope always pulls less; anything else is no solution */
        double step = -f / slope;
        /* a step of more than half the rest length is cut to half of it */
        if (l0 + step < 0.5 * l0) step = -0.5 * l0;
        if (step > 0.5 * l0) step = 0.5 * l0;
        if (fabs(f) <= 1e-14 * T || fabs(step) <= 1e-15 * l0 || (fabs(step) >= last && fabs(f) <= 1e-12 * T)) {
            if (out) *out = x;
            if (dHV) { /* at the solution itself (lin is the linearisation before the solve's last step) */
                cdpr_catenary_linearize(law, w, l0, span, rise, &x, &lin);
                dHV[0] = lin.S[0][2];
                dHV[1] = lin.S[1][2];
            }
            return l0;
        }
        last = fabs(step);
        l0 += step;
    }
    if (out) *out = (cdpr_catenary_solution){0.0, 0.0, 0.0, 0.0};
    return (double)NAN;
}

void cdpr_catenary_chord(const cdpr_cable_law *law, double w, double l0, double H, double V, double *span, double *rise)
{
    segment g;
    rope_segment(w, l0, H, V, &g);
    double lam = cdpr_cable_stretch_for_force(law, l0, g.mean) / g.mean; /* the stretch per N of mean tension */
    *span = lam * H + g.xc;
    *rise = lam * (V + 0.5 * w * l0) + g.zc;
}

/* The rise angle of the chord (rad) of the rope pulled at A with T along phi. */
static double chord_angle(const cdpr_cable_law *law, double w, double l0, double T, double phi, double *C)
{
    double span, rise;
    cdpr_catenary_chord(law, w, l0, T * cos(phi), T * sin(phi), &span, &rise);
    *C = sqrt(span * span + rise * rise);
    return atan2(rise, span);
}

int cdpr_catenary_chord_for_tension(const cdpr_cable_law *law, double w, double l0, double T, double theta, double *C,
                                    double *phi)
{
    double straight = l0 + cdpr_cable_stretch_for_force(law, l0, T);
    *C = straight;
    *phi = theta;
    if (!(T > 0.0) || !(fabs(theta) < 1.5)) return -1;
    /* start: the chord's pull less half the rope's weight at A */
    double p0 = atan2(T * sin(theta) - 0.5 * w * l0, T * cos(theta)), c0, c1;
    double g0 = chord_angle(law, w, l0, T, p0, &c0) - theta;
    double p1 = p0 - g0, g1 = chord_angle(law, w, l0, T, p1, &c1) - theta;
    for (int it = 0; it < 40; ++it) {
        if (!isfinite(g1) || !(fabs(p1) < 1.5)) return -1;
        if (fabs(g1) <= 1e-15 || g1 == g0) {
            *C = c1;
            *phi = p1;
            return 0;
        }
        double p2 = p1 - g1 * (p1 - p0) / (g1 - g0);
        p0 = p1;
        g0 = g1;
        p1 = p2;
        g1 = chord_angle(law, w, l0, T, p1, &c1) - theta;
    }
    return -1;
}

double cdpr_catenary_sag(double w, double l0, const cdpr_catenary_solution *x, double span, double rise)
{
    if (!(span > 0.0) || !(w > 0.0) || !(x->H > 0.0)) return 0.0;
    double slope = rise / span;
    /* dz/dx = (V + w s) / H along the rope (the stretch follows the tension's direction): parallel to the chord at s */
    double s = (x->H * slope - x->V) / w;
    s = fmin(fmax(s, 0.0), l0);
    double px, pz;
    cdpr_catenary_point(w, l0, x, s, &px, &pz);
    return fmax(slope * px - pz, 0.0);
}

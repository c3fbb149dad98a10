/* catenary.c — Irvine's elastic catenary with the cable law of eq. 3 x eq. 4 (cdpr/catenary.h). */
#include "cdpr/catenary.h"

#include <math.h>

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
} segment;

static void rope_segment(double w, double len, double H, double V, segment *g)
{
    double VB = V + w * len;
    double TA = sqrt(H * H + V * V), TB = sqrt(H * H + VB * VB);
    double Ssum = V + VB, Tsum = TA + TB;
    double m, inv_phi;
    if (Ssum >= 0.0) {
        m = 1.0 + Ssum / Tsum;
        inv_phi = V >= 0.0 ? 1.0 / (V + TA) : (TA - V) / (H * H);
    } else {
        m = 1.0 - Ssum / Tsum;
        inv_phi = VB <= 0.0 ? 1.0 / (TB - VB) : (TB + VB) / (H * H);
    }
    double q = w * len * m * inv_phi;
    double lq = q > 0.0 ? log1p(q) / q : 1.0;
    g->TA = TA;
    g->TB = TB;
    g->zc = len * Ssum / Tsum;
    g->xc_H = len * m * inv_phi * lq;
    g->xc = H * g->xc_H;
    /* mean tension: (1 / (2 w len)) [V T + H^2 asinh(V / H)] from A to B, without cancellation */
    g->mean = 0.5 * (TB + V * Ssum / Tsum + (len > 0.0 ? H * g->xc / len : 0.0));
    if (w * len == 0.0)
        g->sigma = len * H * H / (TA * TA * TA);
    else if (V * VB > 0.0) /* same sign: V_B T_A - V T_B = H^2 w len (V + V_B) / (V_B T_A + V T_B) */
        g->sigma = len * H * H * Ssum / (TA * TB * (VB * TA + V * TB));
    else /* opposite signs: the two terms add */
        g->sigma = (VB / TB - V / TA) / w;
    g->xi = -H * len * Ssum / (Tsum * TA * TB);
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

/* Gaussian elimination with partial pivoting on a 3 x 3 system with nrhs right-hand sides (columns of B). */
static int solve3(double A[3][3], double B[3][5], int nrhs)
{
    for (int col = 0; col < 3; ++col) {
        int piv = col;
        for (int r = col + 1; r < 3; ++r)
            if (fabs(A[r][col]) > fabs(A[piv][col])) piv = r;
        if (!(fabs(A[piv][col]) > 0.0)) return -1;
        if (piv != col) {
            for (int c = 0; c < 3; ++c) { double t = A[col][c]; A[col][c] = A[piv][c]; A[piv][c] = t; }
            for (int c = 0; c < nrhs; ++c) { double t = B[col][c]; B[col][c] = B[piv][c]; B[piv][c] = t; }
        }
        for (int r = col + 1; r < 3; ++r) {
            double f = A[r][col] / A[col][col];
            for (int c = col; c < 3; ++c) A[r][c] -= f * A[col][c];
            for (int c = 0; c < nrhs; ++c) B[r][c] -= f * B[col][c];
        }
    }
    for (int col = 2; col >= 0; --col)
        for (int c = 0; c < nrhs; ++c) {
            double s = B[col][c];
            for (int k = col + 1; k < 3; ++k) s -= A[col][k] * B[k][c];
            B[col][c] = s / A[col][col];
        }
    /* a pivot tiny against the matrix's entries: singular to double precision */
    return isfinite(B[0][0] + B[1][0] + B[2][0]) ? 0 : -1;
}

void cdpr_catenary_linearize(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                             const double rates[3], const cdpr_catenary_solution *x, cdpr_catenary_lin *out)
{
    segment g;
    double H = x->H, V = x->V, dl = x->stretch;
    rope_segment(w, l0, H, V, &g);
    double Tm = g.mean, lam = dl / Tm, Vm = V + 0.5 * w * l0;
    /* d Tm / d(H, V, l0) = (x_c, z_c, T_B - Tm) / l0 */
    double dTH = g.xc / l0, dTV = g.zc / l0, dTl = (g.TB - Tm) / l0;
    double lamH = -lam / Tm * dTH, lamV = -lam / Tm * dTV, laml = -lam / Tm * dTl;
    double k, c;
    cdpr_cable_voigt_coefficients(law, l0, &k, &c);
    (void)c;
    double fp, f = law_force(law, l0, dl, x->stretch_rate, &fp);
    double inv_k = 1.0 / k; /* the law's row in metres, like the two geometric rows */
    double J[3][3] = {
        {lam + H * lamH + g.xc_H - g.sigma, H * lamV + g.xi, H / Tm},
        {Vm * lamH + g.xi, lam + Vm * lamV + g.sigma, Vm / Tm},
        {-dTH * inv_k, -dTV * inv_k, fp * inv_k},
    };
    out->tension_a = g.TA;
    out->tension_b = g.TB;
    out->mean_tension = Tm;
    out->r[0] = lam * H + g.xc - span;
    out->r[1] = lam * Vm + g.zc - rise;
    out->r[2] = f - Tm;
    /* right-hand sides: d r / d(span, rise, l0) (d f / d l0 taken as -f / l0, exact where taut), the residual at
     * the rate of x, and the unit vector of the law's row (for the residual at the solution's own rate) */
    double B[3][5] = {
        {-1.0, 0.0, H * laml + H / g.TB, out->r[0], 0.0},
        {0.0, -1.0, Vm * laml + lam * 0.5 * w + (V + w * l0) / g.TB, out->r[1], 0.0},
        {0.0, 0.0, (-f / l0 - dTl) * inv_k, out->r[2] * inv_k, 1.0},
    };
    out->singular = solve3(J, B, 5) != 0;
    if (out->singular) {
        for (int i = 0; i < 3; ++i) {
            out->step[i] = 0.0;
            for (int j = 0; j < 3; ++j) out->S[i][j] = 0.0;
        }
        out->stretch_rate = x->stretch_rate;
        return;
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out->S[i][j] = -B[i][j];
    double rate = rates ? out->S[2][0] * rates[0] + out->S[2][1] * rates[1] + out->S[2][2] * rates[2] : 0.0;
    out->stretch_rate = rate;
    double df = 0.0;
    if (rate != x->stretch_rate) {
        double f_new = law_force(law, l0, dl, rate, &fp);
        df = f_new - f;
        out->r[2] = f_new - Tm;
    }
    for (int i = 0; i < 3; ++i) out->step[i] = -(B[i][3] + df * inv_k * B[i][4]);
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
                                             const cdpr_catenary_memory *mem)
{
    if (!mem || !mem->valid) return cdpr_catenary_guess(law, w, p[2], p[0], p[1]);
    cdpr_catenary_solution x = mem->x;
    double d[3] = {p[0] - mem->p[0], p[1] - mem->p[1], p[2] - mem->p[2]};
    x.H += mem->S[0][0] * d[0] + mem->S[0][1] * d[1] + mem->S[0][2] * d[2];
    x.V += mem->S[1][0] * d[0] + mem->S[1][1] * d[1] + mem->S[1][2] * d[2];
    x.stretch += mem->S[2][0] * d[0] + mem->S[2][1] * d[1] + mem->S[2][2] * d[2];
    if (!(x.H >= 0.5 * mem->x.H)) x.H = 0.5 * mem->x.H;
    if (!isfinite(x.V) || !isfinite(x.stretch)) x = mem->x;
    return x;
}

int cdpr_catenary_apply(const cdpr_cable_law *law, cdpr_catenary_solution *x, const double step[3], double tension_scale)
{
    double t = 1.0;
    if (step[0] < 0.0 && x->H + step[0] < 0.1 * x->H) t = 0.9 * x->H / -step[0];
    double dmax = 8.0 / law->act_b + fabs(x->stretch);
    if (fabs(step[2]) * t > dmax) t = dmax / fabs(step[2]);
    double tol = 1e-10 * tension_scale;
    int converged = fabs(step[0]) <= tol && fabs(step[1]) <= tol &&
                    fabs(step[2]) <= 1e-10 * fabs(x->stretch) + 1e-15;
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
 * residual when it is large (a cold start far from the solution). */
static int newton(const cdpr_cable_law *law, double w, double l0, double span, double rise, const double rates[3],
                  cdpr_catenary_solution *x, cdpr_catenary_lin *lin)
{
    for (int it = 1; it <= 80; ++it) {
        cdpr_catenary_linearize(law, w, l0, span, rise, rates, x, lin);
        if (lin->singular || !isfinite(lin->r[0] + lin->r[1] + lin->r[2])) return -1;
        x->stretch_rate = lin->stretch_rate;
        double scale = lin->tension_a + lin->tension_b;
        int big = fabs(lin->step[0]) + fabs(lin->step[1]) > 1e-3 * scale;
        if (!big) {
            if (cdpr_catenary_apply(law, x, lin->step, scale)) return it;
            continue;
        }
        double m0 = merit(law, l0, lin), frac = 1.0;
        cdpr_catenary_solution trial = *x;
        cdpr_catenary_lin tl;
        for (int half = 0; half < 30; ++half) {
            trial = *x;
            double st[3] = {frac * lin->step[0], frac * lin->step[1], frac * lin->step[2]};
            cdpr_catenary_apply(law, &trial, st, scale);
            cdpr_catenary_linearize(law, w, l0, span, rise, rates, &trial, &tl);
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
    cdpr_catenary_solution x = cdpr_catenary_predict(law, w, p, mem);
    int it = newton(law, w, l0, span, rise, rates, &x, lin);
    if (it < 0 && mem && mem->valid) { /* from memory it failed: once more cold */
        x = cdpr_catenary_guess(law, w, l0, span, rise);
        it = newton(law, w, l0, span, rise, rates, &x, lin);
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

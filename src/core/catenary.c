/* catenary.c — Irvine's elastic catenary with the cable law of eq. 3 x eq. 4 (cdpr/catenary.h). */
#include "cdpr/catenary.h"

#include <math.h>
#include <stddef.h>

#include "core/catenary_kernel.h"

double cdpr_catenary_stretch_rate(double span, double rise, const double rates[3], const cdpr_catenary_memory *mem)
{
    return catk_stretch_rate(span, rise, rates, mem);
}

void cdpr_catenary_linearize(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                             const cdpr_catenary_solution *x, cdpr_catenary_lin *out)
{
    catk_linearize(law, w, l0, span, rise, x, NULL, out);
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
    return catk_predict(law, w, p, rates, mem);
}

int cdpr_catenary_step_converged(const cdpr_cable_law *law, double l0, const cdpr_catenary_solution *x,
                                 const double step[3], double tension_scale)
{
    return catk_step_converged(law, l0, x, step, tension_scale);
}

int cdpr_catenary_apply(const cdpr_cable_law *law, double l0, cdpr_catenary_solution *x, const double step[3],
                        double tension_scale)
{
    return catk_apply(law, l0, x, step, tension_scale);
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
 * residual when it is large (a cold start far from the solution). The stretch rate is x's, held, without
 * rates; with them, each linearisation's (catk_linearize). */
static int newton(const cdpr_cable_law *law, double w, double l0, double span, double rise, const double rates[3],
                  cdpr_catenary_solution *x, cdpr_catenary_lin *lin)
{
    for (int it = 1; it <= 80; ++it) {
        catk_linearize(law, w, l0, span, rise, x, rates, lin);
        x->stretch_rate = lin->stretch_rate;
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
            catk_linearize(law, w, l0, span, rise, &trial, rates, &tl);
            trial.stretch_rate = tl.stretch_rate;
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
    int it = newton(law, w, l0, span, rise, rates, &x, lin);
    if (it < 0 && mem && mem->valid) { /* from memory it failed: once more cold */
        double rate = x.stretch_rate;
        x = cdpr_catenary_guess(law, w, l0, span, rise);
        x.stretch_rate = rate;
        it = newton(law, w, l0, span, rise, rates, &x, lin);
    }
    if (it < 0) {
        cdpr_catenary_solution zero = {0.0, 0.0, 0.0, 0.0};
        if (out) *out = zero;
        if (mem) mem->valid = 0;
        return -1;
    }
    if (mem) catk_remember(mem, &x, p, lin);
    if (out) *out = x;
    return it;
}

void cdpr_catenary_point(double w, double l0, const cdpr_catenary_solution *x, double s, double *px, double *pz)
{
    segment g; /* lane 0 the whole rope, lane 1 its first s */
    rope_segment(catk_both(w), catk_pair(l0, s), catk_both(x->H), catk_both(x->V), &g);
    /* the stretch is shared in proportion to the tension: dl / (l0 Tm) per N and m of rope */
    double lam = x->stretch / (l0 * g.mean[0]);
    *px = g.xc[1] + lam * x->H * s;
    *pz = g.zc[1] + lam * (x->V * s + 0.5 * w * s * s);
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
    rope_segment(catk_both(w), catk_both(l0), catk_both(H), catk_both(V), &g);
    double Tm = g.mean[0], lam = cdpr_cable_stretch_for_force(law, l0, Tm) / Tm; /* the stretch per N of mean tension */
    *span = lam * H + g.xc[0];
    *rise = lam * (V + 0.5 * w * l0) + g.zc[0];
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

/* dopri.c — a lean embedded Runge-Kutta integrator for the sampled-data hot path, with two pairs: the
 * Dormand-Prince 5(4) tableau (the one of MATLAB's ode45 and ARKODE's ARKODE_DORMAND_PRINCE_7_4_5; method
 * "dp45") and the classical fourth-order Runge-Kutta method with a third-order first-same-as-last error
 * estimate (method "rk43").
 *
 * Why it exists: a run sampled at 1 kHz restarts the method at every sample; ARKODE's per-step and
 * per-restart overhead then costs more than the right-hand side itself (bench/results/core.txt).
 * This integrator restarts by re-evaluating one stage and keeps its step size across restarts.
 * Why two pairs: where every 1 ms sample ends the step, the step is held 17 times below what accuracy allows,
 * and RK4(3) takes it with five evaluations (the restart's, three stages, the last) instead of seven
 * (docs/model.md: what it changes in the paper runs).
 * Error control: weighted RMS norm with weights 1 / (rtol |y| + atol), as ARKODE; step factor
 * 0.9 err^(-1/(q+1)) clamped to [0.2, 5], q = 4 or 3 the order of the embedded estimate. Dense output: cubic
 * Hermite from y and f at both ends (FSAL).
 * ARKODE stays the reference (method "arkode-dp45") and the home of the implicit methods.
 */
#include "sim/dopri.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Dormand & Prince (1980) RK5(4)7M */
static const double C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9;
static const double A21 = 1.0 / 5;
static const double A31 = 3.0 / 40, A32 = 9.0 / 40;
static const double A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9;
static const double A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561, A54 = -212.0 / 729;
static const double A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247, A64 = 49.0 / 176, A65 = -5103.0 / 18656;
static const double B1 = 35.0 / 384, B3 = 500.0 / 1113, B4 = 125.0 / 192, B5 = -2187.0 / 6784, B6 = 11.0 / 84;
/* b - b_hat (5th minus 4th order weights) */
static const double E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920, E5 = -17253.0 / 339200, E6 = 22.0 / 525,
                    E7 = -1.0 / 40;

/* The classical Runge-Kutta method of order 4 (c = 0, 1/2, 1/2, 1) with a fifth, first-same-as-last stage
 * k5 = f(t + h, y_new) and the third-order embedding b_hat = (1/6, 1/3, 1/3, 0, 1/6) it allows (it meets the four
 * conditions of order 3 and fails two of order 4), so the error estimate is y_new - y_hat = h/6 (k4 - k5). */
static const double R_A = 1.0 / 2, R_B1 = 1.0 / 6, R_B2 = 1.0 / 3, R_E = 1.0 / 6;

struct cdpr_dopri {
    int n;
    cdpr_erk_tableau tableau;
    double rtol, atol, hmax, h;
    double t;
    double *y, *f;            /* state and derivative at t (f valid when have_f) */
    double *k2, *k3, *k4, *k5, *k6, *k7, *ytmp, *ynew;
    double t_prev, *y_prev, *f_prev; /* the last accepted step, for interpolation */
    int have_f, have_prev;
    cdpr_rhs_fn fn;
    void *user;
    long steps, rhs, rejected;
};

cdpr_dopri *cdpr_dopri_create(cdpr_erk_tableau tableau, int n, double t0, const double *y0, double rtol, double atol,
                              double h0, double hmax, cdpr_rhs_fn f, void *user)
{
    cdpr_dopri *d = calloc(1, sizeof *d);
    if (!d) return NULL;
    double *mem = calloc((size_t)n * 13, sizeof(double));
    if (!mem) {
        free(d);
        return NULL;
    }
    d->n = n;
    d->tableau = tableau;
    d->y = mem;
    d->f = mem + n;
    d->k2 = mem + 2 * n;
    d->k3 = mem + 3 * n;
    d->k4 = mem + 4 * n;
    d->k5 = mem + 5 * n;
    d->k6 = mem + 6 * n;
    d->k7 = mem + 7 * n;
    d->ytmp = mem + 8 * n;
    d->ynew = mem + 9 * n;
    d->y_prev = mem + 10 * n;
    d->f_prev = mem + 11 * n;
    d->rtol = rtol;
    d->atol = atol;
    d->hmax = hmax > 0 ? hmax : (double)INFINITY;
    d->h = h0 > 0 ? h0 : 1e-4;
    d->fn = f;
    d->user = user;
    d->t = t0;
    memcpy(d->y, y0, sizeof(double) * (size_t)n);
    return d;
}

void cdpr_dopri_destroy(cdpr_dopri *d)
{
    if (!d) return;
    free(d->y);
    free(d);
}

static int eval(cdpr_dopri *d, double t, const double *y, double *out)
{
    d->rhs++;
    return d->fn(t, y, out, d->user);
}

/* The weighted RMS norm of the error estimate e (ARKODE's: weights 1 / (rtol max(|y|, |ynew|) + atol)), or -1
 * when it is not finite. */
static double error_norm(const cdpr_dopri *d, const double *e)
{
    double sum = 0.0;
    for (int i = 0; i < d->n; ++i) {
        double w = d->rtol * fmax(fabs(d->y[i]), fabs(d->ynew[i])) + d->atol;
        sum += (e[i] / w) * (e[i] / w);
    }
    double err = sqrt(sum / d->n);
    return isfinite(err) ? err : -1.0;
}

/* One RK4(3) trial step of size h from (t, y, f); the result in ynew, k7 = f(t + h, ynew) (its first-same-as-last
 * stage). Four evaluations a step (five after a restart) against Dormand-Prince's six (seven). Returns the error
 * norm, or a negative value when the right-hand side failed. */
static double trial_rk4(cdpr_dopri *d, double h)
{
    int n = d->n, rc = 0;
    const double *y = d->y, *k1 = d->f;
    double *yt = d->ytmp;
    for (int i = 0; i < n; ++i) yt[i] = y[i] + R_A * h * k1[i];
    rc |= eval(d, d->t + R_A * h, yt, d->k2);
    for (int i = 0; i < n; ++i) yt[i] = y[i] + R_A * h * d->k2[i];
    rc |= eval(d, d->t + R_A * h, yt, d->k3);
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * d->k3[i];
    rc |= eval(d, d->t + h, yt, d->k4);
    for (int i = 0; i < n; ++i) d->ynew[i] = y[i] + h * (R_B1 * (k1[i] + d->k4[i]) + R_B2 * (d->k2[i] + d->k3[i]));
    rc |= eval(d, d->t + h, d->ynew, d->k7);
    if (rc != 0) return -1.0;
    double *e = d->ytmp;
    for (int i = 0; i < n; ++i) e[i] = R_E * h * (d->k4[i] - d->k7[i]);
    return error_norm(d, e);
}

/* One trial step of size h from (t, y, f); the result in ynew, k7 = f(t + h, ynew). Returns the error
 * norm (> 1 rejects), or a negative value when the right-hand side failed (retry smaller). */
static double trial(cdpr_dopri *d, double h)
{
    if (d->tableau == CDPR_ERK_RK43) return trial_rk4(d, h);
    int n = d->n, rc = 0;
    const double *y = d->y, *k1 = d->f;
    double *yt = d->ytmp;
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * A21 * k1[i];
    rc |= eval(d, d->t + C2 * h, yt, d->k2);
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (A31 * k1[i] + A32 * d->k2[i]);
    rc |= eval(d, d->t + C3 * h, yt, d->k3);
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (A41 * k1[i] + A42 * d->k2[i] + A43 * d->k3[i]);
    rc |= eval(d, d->t + C4 * h, yt, d->k4);
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (A51 * k1[i] + A52 * d->k2[i] + A53 * d->k3[i] + A54 * d->k4[i]);
    rc |= eval(d, d->t + C5 * h, yt, d->k5);
    for (int i = 0; i < n; ++i)
        yt[i] = y[i] + h * (A61 * k1[i] + A62 * d->k2[i] + A63 * d->k3[i] + A64 * d->k4[i] + A65 * d->k5[i]);
    rc |= eval(d, d->t + h, yt, d->k6);
    for (int i = 0; i < n; ++i)
        d->ynew[i] = y[i] + h * (B1 * k1[i] + B3 * d->k3[i] + B4 * d->k4[i] + B5 * d->k5[i] + B6 * d->k6[i]);
    rc |= eval(d, d->t + h, d->ynew, d->k7);
    if (rc != 0) return -1.0;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        double e = h * (E1 * k1[i] + E3 * d->k3[i] + E4 * d->k4[i] + E5 * d->k5[i] + E6 * d->k6[i] + E7 * d->k7[i]);
        double w = d->rtol * fmax(fabs(y[i]), fabs(d->ynew[i])) + d->atol;
        sum += (e / w) * (e / w);
    }
    double err = sqrt(sum / n);
    return isfinite(err) ? err : -1.0;
}

/* One accepted step toward t_limit (never beyond). Returns 0, or -1 when the step size underflows. */
static int step(cdpr_dopri *d, double t_limit)
{
    if (!d->have_f) {
        if (eval(d, d->t, d->y, d->f) != 0) return -1;
        d->have_f = 1;
    }
    for (int attempt = 0; attempt < 200; ++attempt) {
        double h = fmin(d->h, d->hmax);
        int clipped = 0;
        if (d->t + h >= t_limit - 1e-12 * fabs(t_limit)) {
            h = t_limit - d->t;
            clipped = 1;
        }
        if (!(h > 1e-14 * fmax(1.0, fabs(d->t)))) return -1;
        double err = trial(d, h);
        if (err < 0.0) { /* the right-hand side could not be evaluated: shrink */
            d->h = 0.25 * h;
            d->rejected++;
            continue;
        }
        /* 0.9 err^(-1/(q+1)), q the order of the embedded solution that estimates the error */
        double fac = err > 0.0 ? 0.9 * pow(err, d->tableau == CDPR_ERK_RK43 ? -0.25 : -0.2) : 5.0;
        fac = fmin(5.0, fmax(0.2, fac));
        if (err <= 1.0) {
            d->t_prev = d->t;
            memcpy(d->y_prev, d->y, sizeof(double) * (size_t)d->n);
            memcpy(d->f_prev, d->f, sizeof(double) * (size_t)d->n);
            d->have_prev = 1;
            d->t = clipped ? t_limit : d->t + h;
            memcpy(d->y, d->ynew, sizeof(double) * (size_t)d->n);
            memcpy(d->f, d->k7, sizeof(double) * (size_t)d->n); /* first same as last */
            d->steps++;
            /* a step cut short to land on t_limit says nothing about the next step's size */
            if (!clipped || fac < 1.0) d->h = h * fac;
            return 0;
        }
        d->rejected++;
        d->h = h * fac;
    }
    return -1;
}

int cdpr_dopri_advance_to(cdpr_dopri *d, double tout, double *y)
{
    while (d->t < tout) {
        if (step(d, tout) != 0) return -1;
    }
    memcpy(y, d->y, sizeof(double) * (size_t)d->n);
    return 0;
}

int cdpr_dopri_interpolate_to(cdpr_dopri *d, double tout, double *y)
{
    while (d->t < tout) {
        if (step(d, (double)INFINITY) != 0) return -1;
    }
    if (tout == d->t || !d->have_prev || tout <= d->t_prev) {
        memcpy(y, d->y, sizeof(double) * (size_t)d->n);
        return 0;
    }
    /* cubic Hermite between (t_prev, y_prev, f_prev) and (t, y, f) */
    double h = d->t - d->t_prev, s = (tout - d->t_prev) / h, s2 = s * s, s3 = s2 * s;
    double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    for (int i = 0; i < d->n; ++i)
        y[i] = h00 * d->y_prev[i] + h10 * h * d->f_prev[i] + h01 * d->y[i] + h11 * h * d->f[i];
    return 0;
}

int cdpr_dopri_reset(cdpr_dopri *d, double t, const double *y)
{
    d->t = t;
    memcpy(d->y, y, sizeof(double) * (size_t)d->n);
    d->have_f = 0;
    d->have_prev = 0;
    return 0;
}

void cdpr_dopri_stats(const cdpr_dopri *d, long *steps, long *rhs, long *rejected)
{
    if (steps) *steps = d->steps;
    if (rhs) *rhs = d->rhs;
    if (rejected) *rejected = d->rejected;
}

/* The scalars of the state, then y, f, y_prev, f_prev (n doubles each). */
typedef struct dopri_scalars {
    double h, t, t_prev;
    int have_f, have_prev;
    long steps, rhs, rejected;
} dopri_scalars;

size_t cdpr_dopri_state_size(const cdpr_dopri *d) { return sizeof(dopri_scalars) + 4 * sizeof(double) * (size_t)d->n; }

void cdpr_dopri_save(const cdpr_dopri *d, void *buf)
{
    dopri_scalars sc = {d->h, d->t, d->t_prev, d->have_f, d->have_prev, d->steps, d->rhs, d->rejected};
    unsigned char *p = buf;
    size_t v = sizeof(double) * (size_t)d->n;
    memcpy(p, &sc, sizeof sc);
    p += sizeof sc;
    memcpy(p, d->y, v);
    memcpy(p + v, d->f, v);
    memcpy(p + 2 * v, d->y_prev, v);
    memcpy(p + 3 * v, d->f_prev, v);
}

void cdpr_dopri_restore(cdpr_dopri *d, const void *buf)
{
    dopri_scalars sc;
    const unsigned char *p = buf;
    size_t v = sizeof(double) * (size_t)d->n;
    memcpy(&sc, p, sizeof sc);
    p += sizeof sc;
    d->h = sc.h;
    d->t = sc.t;
    d->t_prev = sc.t_prev;
    d->have_f = sc.have_f;
    d->have_prev = sc.have_prev;
    d->steps = sc.steps;
    d->rhs = sc.rhs;
    d->rejected = sc.rejected;
    memcpy(d->y, p, v);
    memcpy(d->f, p + v, v);
    memcpy(d->y_prev, p + 2 * v, v);
    memcpy(d->f_prev, p + 3 * v, v);
}

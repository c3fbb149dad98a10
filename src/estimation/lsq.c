/* lsq.c — the n-cable generalisation of eq. 8-10: Gauss-Newton least squares of the platform
 * offset (rotation held at zero) on the lower segment lengths l*. Fixed-size arrays, no allocation.
 *
 * Model: the k-th distal anchor sits at target + b_k + p, so its distance to the proximal anchor
 * a_k is |v_k - p| with v_k = a_k - target - b_k. When every v_k has the same height W (the lower
 * proximal anchors in one horizontal plane and the distal anchors at one height: the paper's
 * layout), the lengths depend on p.z only through t = (W - p.z)^2 — the mirror ambiguity that the
 * levels resolve (eq. 11-15). The fit then uses (p.x, p.y, t) as unknowns: the lengths are smooth in
 * t, also at t = 0 where dL/dp.z vanishes, and a negative t flags lengths too short to close.
 */
#include <math.h>
#include <string.h>

#include "estimation/est_internal.h"

#define NMAX CDPR_EST_MAX_LOWER

/* min |A x - y| for an n x 3 matrix A (n >= 3) by Householder QR. A pivot below 1e-13 of the
 * largest one marks a direction the data do not determine: its unknown is set to 0 (minimum-change
 * step). A and y are overwritten. */
static void qr_solve3(int n, double A[NMAX][3], double y[NMAX], double x[3])
{
    double rdiag[3];
    for (int k = 0; k < 3; ++k) {
        double scale = 0.0;
        for (int i = k; i < n; ++i) scale = fmax(scale, fabs(A[i][k]));
        if (scale == 0.0) {
            rdiag[k] = 0.0;
            continue;
        }
        double ss = 0.0;
        for (int i = k; i < n; ++i) ss += (A[i][k] / scale) * (A[i][k] / scale);
        double norm = scale * sqrt(ss);
        double alpha = A[k][k] > 0.0 ? -norm : norm;
        A[k][k] -= alpha; /* the Householder vector v lives in column k, rows k..n-1 */
        double vv = 0.0;
        for (int i = k; i < n; ++i) vv += A[i][k] * A[i][k];
        for (int j = k + 1; j < 3; ++j) {
            double s = 0.0;
            for (int i = k; i < n; ++i) s += A[i][k] * A[i][j];
            s *= 2.0 / vv;
            for (int i = k; i < n; ++i) A[i][j] -= s * A[i][k];
        }
        double s = 0.0;
        for (int i = k; i < n; ++i) s += A[i][k] * y[i];
        s *= 2.0 / vv;
        for (int i = k; i < n; ++i) y[i] -= s * A[i][k];
        rdiag[k] = alpha;
    }
    double rmax = fmax(fabs(rdiag[0]), fmax(fabs(rdiag[1]), fabs(rdiag[2])));
    for (int k = 2; k >= 0; --k) {
        if (!(fabs(rdiag[k]) > 1e-13 * rmax)) {
            x[k] = 0.0;
            continue;
        }
        double s = y[k];
        for (int j = k + 1; j < 3; ++j) s -= A[k][j] * x[j];
        x[k] = s / rdiag[k];
    }
}

/* Residuals r_k = model length - L_k and their Jacobian J at the unknowns u; returns sum r^2.
 * fold: u = (p.x, p.y, tau) with t = 2 lref tau (tau in m keeps the columns alike); else u = p. */
static double residuals(int n, const cdpr_vec3 *v, const double *L, int fold, double lref, const double u[3],
                        double r[NMAX], double J[NMAX][3])
{
    double cost = 0.0;
    for (int k = 0; k < n; ++k) {
        double dx = v[k].x - u[0], dy = v[k].y - u[1], s;
        if (fold) {
            double arg = dx * dx + dy * dy + 2.0 * lref * u[2];
            s = sqrt(arg > 1e-30 ? arg : 1e-30);
            if (J) {
                J[k][0] = -dx / s;
                J[k][1] = -dy / s;
                J[k][2] = lref / s;
            }
        } else {
            double dz = v[k].z - u[2];
            s = sqrt(dx * dx + dy * dy + dz * dz);
            if (J) {
                J[k][0] = -dx / s;
                J[k][1] = -dy / s;
                J[k][2] = -dz / s;
            }
        }
        r[k] = s - L[k];
        cost += r[k] * r[k];
    }
    return cost;
}

/* The start: L_k^2 - |v_k|^2 = -2 v_k.x p.x - 2 v_k.y p.y + c is linear in (p.x, p.y, c) when every
 * v_k.z equals wbar (c = |p|^2 - 2 wbar p.z), exact in fold mode; then t = wbar^2 + c - p.x^2 - p.y^2. */
static void initial_guess(int n, const cdpr_vec3 *v, const double *L, double wbar, double *px, double *py, double *t)
{
    double A[NMAX][3], y[NMAX], x[3];
    for (int k = 0; k < n; ++k) {
        double nv = cdpr_v3_norm(v[k]);
        A[k][0] = -2.0 * v[k].x;
        A[k][1] = -2.0 * v[k].y;
        A[k][2] = 1.0;
        y[k] = (L[k] - nv) * (L[k] + nv);
    }
    qr_solve3(n, A, y, x);
    *px = x[0];
    *py = x[1];
    *t = wbar * wbar + x[2] - x[0] * x[0] - x[1] * x[1];
}

void est_lsq_solve(int n, const cdpr_vec3 *v, const double *L, int fold, double wbar, int side, int max_iterations,
                   double step_tol, est_lsq_result *res)
{
    double lref = 0.0;
    for (int k = 0; k < n; ++k) lref += L[k];
    lref = lref / n > 1e-3 ? lref / n : 1e-3;

    double px, py, t0;
    initial_guess(n, v, L, wbar, &px, &py, &t0);
    double u[3] = {px, py, 0.0};
    if (fold)
        u[2] = t0 / (2.0 * lref);
    else
        u[2] = wbar - (double)side * sqrt(t0 > 1e-8 ? t0 : 1e-8);

    double r[NMAX], J[NMAX][3], A[NMAX][3], y[NMAX], rt[NMAX];
    double cost = residuals(n, v, L, fold, lref, u, r, J);
    int it = 0, converged = 0;
    while (it < max_iterations) {
        for (int k = 0; k < n; ++k) {
            memcpy(A[k], J[k], sizeof A[k]);
            y[k] = -r[k];
        }
        double du[3];
        qr_solve3(n, A, y, du);
        double step = sqrt(du[0] * du[0] + du[1] * du[1] + du[2] * du[2]);
        ++it;
        if (step <= step_tol) {
            for (int j = 0; j < 3; ++j) u[j] += du[j];
            cost = residuals(n, v, L, fold, lref, u, r, J);
            converged = 1;
            break;
        }
        /* backtracking: halve the step until the cost does not grow */
        double lam = 1.0, trial[3], ctrial = cost;
        int accepted = 0;
        for (int ls = 0; ls < 40; ++ls) {
            for (int j = 0; j < 3; ++j) trial[j] = u[j] + lam * du[j];
            ctrial = residuals(n, v, L, fold, lref, trial, rt, NULL);
            if (ctrial <= cost) {
                accepted = 1;
                break;
            }
            lam *= 0.5;
        }
        if (!accepted) {
            /* no descent left: the step is at round-off level when the fit has converged */
            converged = step <= 1e3 * step_tol;
            break;
        }
        memcpy(u, trial, sizeof u);
        cost = residuals(n, v, L, fold, lref, u, r, J);
        if (lam * step <= step_tol) {
            converged = 1;
            break;
        }
    }
    res->iterations = it;
    res->converged = converged;
    res->rms = sqrt(cost / n);
    res->p.x = u[0];
    res->p.y = u[1];
    if (fold) {
        res->t = 2.0 * lref * u[2];
        res->p.z = wbar - (double)side * sqrt(res->t > 0.0 ? res->t : 0.0);
    } else {
        res->p.z = u[2];
        res->t = (wbar - u[2]) * (wbar - u[2]);
    }
}

/* linalg.h — the library's one dense linear solver (private): Gaussian elimination with partial
 * pivoting, the 2x2 case in closed form. Inline, because the plant's tower solve calls it for every
 * tower at every right-hand-side evaluation.
 *
 * One singularity rule, relative to the size of the entries: the system is singular when a pivot is at
 * most CDPR_SINGULAR_TOL times the largest |A_ij|; for 2x2, when |det| is at most CDPR_SINGULAR_TOL
 * times |a00 a11| + |a01 a10| (the same test on the size of the determinant's terms, without a scan). */
#ifndef CDPR_LINALG_H
#define CDPR_LINALG_H

#include <math.h>

#define CDPR_SINGULAR_TOL 1e-14

/* Solves A x = b in place (A destroyed, b becomes x) for an n x n row-major A whose rows are lda
 * doubles apart. Returns 0, or -1 when A is singular by the rule above (A and b then unspecified). */
static inline int cdpr_dense_solve_strided(int n, double *A, int lda, double *b)
{
    if (n == 1) {
        if (!(fabs(A[0]) > 0.0)) return -1;
        b[0] /= A[0];
        return 0;
    }
    if (n == 2) { /* Cramer's rule: the common tower of an upper and a lower cable */
        double a00 = A[0], a01 = A[1], a10 = A[lda], a11 = A[lda + 1];
        double det = a00 * a11 - a01 * a10;
        if (!(fabs(det) > CDPR_SINGULAR_TOL * (fabs(a00 * a11) + fabs(a01 * a10)))) return -1;
        double x0 = (b[0] * a11 - a01 * b[1]) / det;
        double x1 = (a00 * b[1] - a10 * b[0]) / det;
        b[0] = x0;
        b[1] = x1;
        return 0;
    }
    double scale = 0.0;
    for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) {
            double a = fabs(A[r * lda + c]);
            if (a > scale) scale = a;
        }
    if (!(scale > 0.0)) return -1;
    const double tol = CDPR_SINGULAR_TOL * scale;
    for (int col = 0; col < n; ++col) {
        int piv = col;
        for (int r = col + 1; r < n; ++r)
            if (fabs(A[r * lda + col]) > fabs(A[piv * lda + col])) piv = r;
        if (!(fabs(A[piv * lda + col]) > tol)) return -1;
        if (piv != col) {
            for (int c = 0; c < n; ++c) {
                double t = A[col * lda + c];
                A[col * lda + c] = A[piv * lda + c];
                A[piv * lda + c] = t;
            }
            double t = b[col];
            b[col] = b[piv];
            b[piv] = t;
        }
        for (int r = col + 1; r < n; ++r) {
            double f = A[r * lda + col] / A[col * lda + col];
            for (int c = col; c < n; ++c) A[r * lda + c] -= f * A[col * lda + c];
            b[r] -= f * b[col];
        }
    }
    for (int r = n - 1; r >= 0; --r) {
        double s = b[r];
        for (int c = r + 1; c < n; ++c) s -= A[r * lda + c] * b[c];
        b[r] = s / A[r * lda + r];
    }
    return 0;
}

/* The same for a contiguous n x n A (lda = n). */
int cdpr_dense_solve(int n, double *A, double *b);

#endif

/* linalg.c — Gaussian elimination with partial pivoting for the small systems of the statics. */
#include "core/linalg.h"

#include <math.h>

int cdpr_dense_solve(int n, double *A, double *b)
{
    double scale = 0.0;
    for (int i = 0; i < n * n; ++i) scale = fmax(scale, fabs(A[i]));
    if (!(scale > 0.0)) return -1;
    for (int col = 0; col < n; ++col) {
        int piv = col;
        for (int r = col + 1; r < n; ++r)
            if (fabs(A[r * n + col]) > fabs(A[piv * n + col])) piv = r;
        if (!(fabs(A[piv * n + col]) > 1e-14 * scale)) return -1;
        if (piv != col) {
            for (int c = 0; c < n; ++c) {
                double t = A[col * n + c];
                A[col * n + c] = A[piv * n + c];
                A[piv * n + c] = t;
            }
            double t = b[col];
            b[col] = b[piv];
            b[piv] = t;
        }
        for (int r = col + 1; r < n; ++r) {
            double f = A[r * n + col] / A[col * n + col];
            for (int c = col; c < n; ++c) A[r * n + c] -= f * A[col * n + c];
            b[r] -= f * b[col];
        }
    }
    for (int r = n - 1; r >= 0; --r) {
        double s = b[r];
        for (int c = r + 1; c < n; ++c) s -= A[r * n + c] * b[c];
        b[r] = s / A[r * n + r];
    }
    return 0;
}

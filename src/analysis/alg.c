/* alg.c — the analyses' dense linear algebra (alg.h). */
#include "analysis/alg.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

int cda_psd_factor(int n, const double *H, double *L, int *perm, double rtol)
{
    memcpy(L, H, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < n; ++i) perm[i] = i;
    double dmax = 0.0;
    for (int i = 0; i < n; ++i) dmax = fmax(dmax, L[i * n + i]);
    int rank = 0;
    if (!(dmax > 0.0)) return 0;
    for (int k = 0; k < n; ++k) {
        int j = k;
        for (int i = k + 1; i < n; ++i)
            if (L[i * n + i] > L[j * n + j]) j = i;
        if (!(L[j * n + j] > rtol * dmax)) break;
        if (j != k) { /* symmetric swap of rows and columns k, j */
            for (int c = 0; c < n; ++c) { double t = L[k * n + c]; L[k * n + c] = L[j * n + c]; L[j * n + c] = t; }
            for (int c = 0; c < n; ++c) { double t = L[c * n + k]; L[c * n + k] = L[c * n + j]; L[c * n + j] = t; }
            int t = perm[k]; perm[k] = perm[j]; perm[j] = t;
        }
        double d = sqrt(L[k * n + k]);
        L[k * n + k] = d;
        for (int i = k + 1; i < n; ++i) L[i * n + k] /= d;
        for (int i = k + 1; i < n; ++i)
            for (int c = k + 1; c <= i; ++c) {
                L[i * n + c] -= L[i * n + k] * L[c * n + k];
                L[c * n + i] = L[i * n + c];
            }
        rank = k + 1;
    }
    return rank;
}

void cda_psd_apply(int n, const double *L, const int *perm, int rank, const double *r, double *x)
{
    double y[CDA_MAX];
    /* L11 L11^T z = (P r)_1, the rest of x zero */
    for (int i = 0; i < rank; ++i) {
        double s = r[perm[i]];
        for (int c = 0; c < i; ++c) s -= L[i * n + c] * y[c];
        y[i] = s / L[i * n + i];
    }
    for (int i = rank - 1; i >= 0; --i) {
        double s = y[i];
        for (int c = i + 1; c < rank; ++c) s -= L[c * n + i] * y[c];
        y[i] = s / L[i * n + i];
    }
    for (int i = 0; i < n; ++i) x[i] = 0.0;
    for (int i = 0; i < rank; ++i) x[perm[i]] = y[i];
}

int cda_psd_solve(int n, const double *H, const double *r, double *x, double rtol)
{
    double L[CDA_MAX * CDA_MAX];
    int perm[CDA_MAX];
    int rank = cda_psd_factor(n, H, L, perm, rtol);
    cda_psd_apply(n, L, perm, rank, r, x);
    return rank;
}

int cda_sym_eigen(int n, double *A, double *w, double *V)
{
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) V[i * n + j] = i == j ? 1.0 : 0.0;
    int sweep = 0;
    for (; sweep < 100; ++sweep) {
        double off = 0.0, diag = 0.0;
        for (int p = 0; p < n; ++p) {
            diag += A[p * n + p] * A[p * n + p];
            for (int q = p + 1; q < n; ++q) off += A[p * n + q] * A[p * n + q];
        }
        if (!(off > 1e-32 * diag)) break;
        for (int p = 0; p < n; ++p)
            for (int q = p + 1; q < n; ++q) {
                double apq = A[p * n + q];
                if (apq == 0.0) continue;
                /* the rotation J = [c s; -s c] in the (p, q) plane that zeroes A_pq in J^T A J */
                double tau = (A[q * n + q] - A[p * n + p]) / (2.0 * apq);
                double t = (tau >= 0.0 ? 1.0 : -1.0) / (fabs(tau) + sqrt(1.0 + tau * tau));
                double c = 1.0 / sqrt(1.0 + t * t), s = t * c;
                for (int k = 0; k < n; ++k) { /* columns: A J */
                    double akp = A[k * n + p], akq = A[k * n + q];
                    A[k * n + p] = c * akp - s * akq;
                    A[k * n + q] = s * akp + c * akq;
                }
                for (int k = 0; k < n; ++k) { /* rows: J^T (A J) */
                    double apk = A[p * n + k], aqk = A[q * n + k];
                    A[p * n + k] = c * apk - s * aqk;
                    A[q * n + k] = s * apk + c * aqk;
                }
                A[p * n + q] = A[q * n + p] = 0.0;
                for (int k = 0; k < n; ++k) {
                    double vkp = V[k * n + p], vkq = V[k * n + q];
                    V[k * n + p] = c * vkp - s * vkq;
                    V[k * n + q] = s * vkp + c * vkq;
                }
            }
    }
    for (int i = 0; i < n; ++i) w[i] = A[i * n + i];
    /* ascending, vectors along (selection sort: n is small) */
    for (int i = 0; i < n; ++i) {
        int k = i;
        for (int j = i + 1; j < n; ++j)
            if (w[j] < w[k]) k = j;
        if (k == i) continue;
        double t = w[i]; w[i] = w[k]; w[k] = t;
        for (int r = 0; r < n; ++r) { t = V[r * n + i]; V[r * n + i] = V[r * n + k]; V[r * n + k] = t; }
    }
    return sweep;
}

int cda_qr_full(int rows, int cols, double *A, double *Q, double rtol)
{
    for (int i = 0; i < rows; ++i)
        for (int j = 0; j < rows; ++j) Q[i * rows + j] = i == j ? 1.0 : 0.0;
    int steps = rows < cols ? rows : cols, rank = 0;
    double r00 = 0.0, v[CDA_MAX];
    for (int k = 0; k < steps; ++k) {
        /* pivot: the remaining column of largest norm over rows k.. */
        int piv = k;
        double best = -1.0;
        for (int j = k; j < cols; ++j) {
            double s = 0.0;
            for (int i = k; i < rows; ++i) s += A[i * cols + j] * A[i * cols + j];
            if (s > best) { best = s; piv = j; }
        }
        if (piv != k)
            for (int i = 0; i < rows; ++i) { double t = A[i * cols + k]; A[i * cols + k] = A[i * cols + piv]; A[i * cols + piv] = t; }
        double norm = sqrt(best);
        if (k == 0) r00 = norm;
        if (!(norm > rtol * r00) || norm == 0.0) break;
        rank = k + 1;
        /* Householder reflector H = I - beta v v^T with H x = alpha e1 */
        double x0 = A[k * cols + k], alpha = x0 > 0.0 ? -norm : norm;
        for (int i = k; i < rows; ++i) v[i] = A[i * cols + k];
        v[k] -= alpha;
        double vv = 0.0;
        for (int i = k; i < rows; ++i) vv += v[i] * v[i];
        if (!(vv > 0.0)) continue;
        double beta = 2.0 / vv;
        for (int j = k; j < cols; ++j) {
            double s = 0.0;
            for (int i = k; i < rows; ++i) s += v[i] * A[i * cols + j];
            s *= beta;
            for (int i = k; i < rows; ++i) A[i * cols + j] -= s * v[i];
        }
        for (int i = 0; i < rows; ++i) { /* Q <- Q H */
            double s = 0.0;
            for (int j = k; j < rows; ++j) s += Q[i * rows + j] * v[j];
            s *= beta;
            for (int j = k; j < rows; ++j) Q[i * rows + j] -= s * v[j];
        }
    }
    return rank;
}

/* ---- non-symmetric eigenproblem ---- */

/* Reduces A to upper Hessenberg form by Householder similarity transforms (in place). */
static void hessenberg(int n, double *A)
{
    double v[CDA_MAX];
    for (int k = 0; k + 2 < n; ++k) {
        double norm = 0.0;
        for (int i = k + 1; i < n; ++i) norm += A[i * n + k] * A[i * n + k];
        norm = sqrt(norm);
        if (norm == 0.0) continue;
        double x0 = A[(k + 1) * n + k], alpha = x0 > 0.0 ? -norm : norm;
        for (int i = k + 1; i < n; ++i) v[i] = A[i * n + k];
        v[k + 1] -= alpha;
        double vv = 0.0;
        for (int i = k + 1; i < n; ++i) vv += v[i] * v[i];
        if (!(vv > 0.0)) continue;
        double beta = 2.0 / vv;
        for (int j = 0; j < n; ++j) { /* H A */
            double s = 0.0;
            for (int i = k + 1; i < n; ++i) s += v[i] * A[i * n + j];
            s *= beta;
            for (int i = k + 1; i < n; ++i) A[i * n + j] -= s * v[i];
        }
        for (int i = 0; i < n; ++i) { /* (H A) H */
            double s = 0.0;
            for (int j = k + 1; j < n; ++j) s += A[i * n + j] * v[j];
            s *= beta;
            for (int j = k + 1; j < n; ++j) A[i * n + j] -= s * v[j];
        }
        for (int i = k + 2; i < n; ++i) A[i * n + k] = 0.0;
    }
}

/* The eigenvalue of the 2x2 [a b; c d] closer to d (Wilkinson's shift). */
static double complex wilkinson(double complex a, double complex b, double complex c, double complex d)
{
    double complex tr = a + d, det = a * d - b * c;
    double complex disc = csqrt(tr * tr / 4.0 - det);
    double complex l1 = tr / 2.0 + disc, l2 = tr / 2.0 - disc;
    return cabs(l1 - d) < cabs(l2 - d) ? l1 : l2;
}

int cda_eigenvalues(int n, double *A, double *wr, double *wi)
{
    if (n < 1 || n > CDA_MAX) return -1;
    hessenberg(n, A);
    /* single-shift QR on the complex Hessenberg matrix: simpler than the real double-shift step and as
     * fast at these sizes; complex eigenvalues of the real matrix come out as conjugate pairs */
    static const int lim = 60;
    double complex H[CDA_MAX * CDA_MAX];
    for (int i = 0; i < n * n; ++i) H[i] = A[i];
    double norm = 0.0;
    for (int i = 0; i < n * n; ++i) norm = fmax(norm, cabs(H[i]));
    int hi = n - 1, its = 0;
    while (hi >= 0) {
        /* the lowest lo such that H[lo..hi] is unreduced */
        int lo = hi;
        while (lo > 0) {
            double s = cabs(H[lo * n + lo]) + cabs(H[(lo - 1) * n + lo - 1]);
            if (s == 0.0) s = norm;
            if (cabs(H[lo * n + lo - 1]) <= DBL_EPSILON * s) {
                H[lo * n + lo - 1] = 0.0;
                break;
            }
            --lo;
        }
        if (lo == hi) { /* one eigenvalue deflated */
            wr[hi] = creal(H[hi * n + hi]);
            wi[hi] = cimag(H[hi * n + hi]);
            --hi;
            its = 0;
            continue;
        }
        if (lo == hi - 1) {
            /* a 2 x 2 block: its two eigenvalues in closed form (a repeated eigenvalue, as the x and y modes of
             * a symmetric robot have, makes the iteration converge only linearly there) */
            double complex a = H[lo * n + lo], b = H[lo * n + hi], c = H[hi * n + lo], d = H[hi * n + hi];
            double complex tr = a + d, det = a * d - b * c, disc = csqrt(tr * tr / 4.0 - det);
            double complex l1 = tr / 2.0 + disc, l2 = tr / 2.0 - disc;
            wr[lo] = creal(l1);
            wi[lo] = cimag(l1);
            wr[hi] = creal(l2);
            wi[hi] = cimag(l2);
            hi -= 2;
            its = 0;
            continue;
        }
        if (++its > lim * 3) return -1;
        double complex mu;
        if (its % lim == 11 || its % lim == 21) /* exceptional shift against cycling */
            mu = H[hi * n + hi] + 0.75 * cabs(H[hi * n + hi - 1]);
        else
            mu = wilkinson(H[(hi - 1) * n + hi - 1], H[(hi - 1) * n + hi], H[hi * n + hi - 1], H[hi * n + hi]);
        /* H - mu I = Q R by Givens rotations on the window, then H = R Q + mu I */
        double complex cs[CDA_MAX], sn[CDA_MAX];
        for (int k = lo; k <= hi; ++k) H[k * n + k] -= mu;
        for (int k = lo; k < hi; ++k) {
            double complex a = H[k * n + k], b = H[(k + 1) * n + k];
            double r = hypot(cabs(a), cabs(b));
            double complex c, s;
            if (r == 0.0) { c = 1.0; s = 0.0; }
            else { c = a / r; s = b / r; }
            cs[k] = c;
            sn[k] = s;
            /* rows k, k+1: [conj(c) conj(s); -s c] */
            for (int j = k; j < n; ++j) {
                double complex x = H[k * n + j], y = H[(k + 1) * n + j];
                H[k * n + j] = conj(c) * x + conj(s) * y;
                H[(k + 1) * n + j] = -s * x + c * y;
            }
        }
        for (int k = lo; k < hi; ++k) { /* columns k, k+1: times the adjoint rotation */
            double complex c = cs[k], s = sn[k];
            int top = k + 2 < hi ? k + 2 : hi;
            for (int i = 0; i <= top; ++i) {
                double complex x = H[i * n + k], y = H[i * n + k + 1];
                H[i * n + k] = x * c + y * s;
                H[i * n + k + 1] = -x * conj(s) + y * conj(c);
            }
        }
        for (int k = lo; k <= hi; ++k) H[k * n + k] += mu;
    }
    /* clean the pairs: a real matrix has exactly conjugate complex eigenvalues */
    for (int i = 0; i < n; ++i)
        if (fabs(wi[i]) <= 1e-13 * hypot(wr[i], wi[i])) wi[i] = 0.0;
    return 0;
}

/* Solves the complex n x n system M x = b in place by Gaussian elimination with partial pivoting. */
static int complex_solve(int n, double complex *M, double complex *b)
{
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (cabs(M[r * n + c]) > cabs(M[p * n + c])) p = r;
        if (cabs(M[p * n + c]) == 0.0) return -1;
        if (p != c) {
            for (int k = 0; k < n; ++k) { double complex t = M[c * n + k]; M[c * n + k] = M[p * n + k]; M[p * n + k] = t; }
            double complex t = b[c]; b[c] = b[p]; b[p] = t;
        }
        for (int r = c + 1; r < n; ++r) {
            double complex f = M[r * n + c] / M[c * n + c];
            for (int k = c; k < n; ++k) M[r * n + k] -= f * M[c * n + k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; --r) {
        double complex s = b[r];
        for (int k = r + 1; k < n; ++k) s -= M[r * n + k] * b[k];
        b[r] = s / M[r * n + r];
    }
    return 0;
}

int cda_eigenvector(int n, const double *A, double lr, double li, const double *start, double *xr, double *xi)
{
    if (n < 1 || n > CDA_MAX) return -1;
    double norm = 0.0;
    for (int i = 0; i < n * n; ++i) norm = fmax(norm, fabs(A[i]));
    /* shift a little off the eigenvalue so that the system is regular but nearly singular */
    double complex lam = CMPLX(lr, li);
    double complex shift = lam + 1e-10 * (norm > 0.0 ? norm : 1.0) * CMPLX(1.0, 1.0);
    double complex M[CDA_MAX * CDA_MAX], x[CDA_MAX];
    for (int i = 0; i < n; ++i) x[i] = start ? start[i] : 1.0 + 0.1 * i; /* a start along every vector */
    for (int it = 0; it < 3; ++it) {
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) M[i * n + j] = A[i * n + j] - (i == j ? shift : 0.0);
        if (complex_solve(n, M, x) != 0) return -1;
        double big = 0.0;
        int k = 0;
        for (int i = 0; i < n; ++i)
            if (cabs(x[i]) > big) { big = cabs(x[i]); k = i; }
        if (!(big > 0.0) || !isfinite(big)) return -1;
        double complex scale = x[k];
        for (int i = 0; i < n; ++i) x[i] /= scale;
    }
    for (int i = 0; i < n; ++i) {
        xr[i] = creal(x[i]);
        xi[i] = cimag(x[i]);
    }
    return 0;
}

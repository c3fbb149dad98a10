/* alg.h — dense linear algebra the design analyses need beyond src/core/linalg.h (private).
 *
 * NOTE for the consolidation of src/core/linalg: these live here because the core's one solver is
 * Gaussian elimination for square regular systems; the analyses also need a semidefinite solve (the
 * structure matrix is rank deficient at symmetric poses), an orthonormal null-space basis, the
 * symmetric eigenproblem (singular values, conditioning) and the eigenvalues and eigenvectors of a
 * real non-symmetric matrix (the state matrix of the linearised plant: the `paper` tower coupling makes
 * the stiffness non-symmetric, so the symmetric generalised problem K v = w^2 M v does not apply). All
 * are written by hand because the core library links only libm: no LAPACK. Sizes are small (<= 64).
 * Matrices are row-major: A[i*n + j]. Nothing allocates.
 */
#ifndef CDPR_ANALYSIS_ALG_H
#define CDPR_ANALYSIS_ALG_H

#include <complex.h>

/* C11's CMPLX: glibc defines it only for GCC >= 4.7, so clang (which reports GCC 4.2; the fuzzing build)
 * gets it here from the same builtin. */
#if !defined(CMPLX) && defined(__clang__)
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

/* Most rows/columns of the matrices below (state matrices of 7 degrees of freedom are 14 x 14; cables
 * up to 64). */
#define CDA_MAX 64

/* Solves H x = r for a symmetric positive semidefinite n x n H (n <= 6 typical, <= CDA_MAX) by Cholesky
 * with diagonal pivoting: pivots below rtol * (largest diagonal) end the factorisation, the remaining
 * coordinates of x are set to 0. For r in the range of H this gives a solution (any two solutions differ
 * by a null vector of H). H and r are not modified; returns the rank found. */
int cda_psd_solve(int n, const double *H, const double *r, double *x, double rtol);

/* The same in two parts: the factorisation of H (L: n x n, perm: n; returns the rank) and its use on a
 * right-hand side; one factorisation serves any number of right-hand sides. */
int cda_psd_factor(int n, const double *H, double *L, int *perm, double rtol);
void cda_psd_apply(int n, const double *L, const int *perm, int rank, const double *r, double *x);

/* Eigen-decomposition of a symmetric n x n A by cyclic Jacobi rotations: eigenvalues ascending in w,
 * eigenvectors in the columns of V (V[i*n + k] = component i of vector k). A is destroyed. Returns the
 * number of sweeps (<= 100). */
int cda_sym_eigen(int n, double *A, double *w, double *V);

/* Householder QR with column pivoting of the rows x cols matrix A (row-major, destroyed): A P = Q R.
 * Writes the full orthogonal Q (rows x rows) and returns the numerical rank (|R_kk| > rtol * |R_00|).
 * The columns rank..rows-1 of Q span the orthogonal complement of the range of A. */
int cda_qr_full(int rows, int cols, double *A, double *Q, double rtol);

/* Eigenvalues of a real n x n matrix A (destroyed): Hessenberg reduction then the shifted (Francis
 * double-shift) QR iteration. wr, wi get the real and imaginary parts (complex pairs adjacent, positive
 * imaginary part first). Returns 0, or -1 when the iteration did not converge. */
int cda_eigenvalues(int n, double *A, double *wr, double *wi);

/* An eigenvector (xr + i xi) of the real n x n A for its eigenvalue (lr + i li), by inverse iteration
 * on (A - lambda I) in complex arithmetic from the start vector `start` (n entries; NULL = a fixed one);
 * normalised so that its largest component is real and 1. Returns 0, or -1 when it fails. */
int cda_eigenvector(int n, const double *A, double lr, double li, const double *start, double *xr, double *xi);

#endif

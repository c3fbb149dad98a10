/* linalg.h — small dense linear algebra shared inside the library (private). */
#ifndef CDPR_LINALG_H
#define CDPR_LINALG_H

/* Solves A x = b for an n x n row-major A in place (A destroyed, b becomes x), partial pivoting.
 * Returns 0, or -1 when A is singular to working precision. */
int cdpr_dense_solve(int n, double *A, double *b);

#endif

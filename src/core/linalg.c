/* linalg.c — the out-of-line entry of the dense solver (linalg.h). */
#include "core/linalg.h"

int cdpr_dense_solve(int n, double *A, double *b) { return cdpr_dense_solve_strided(n, A, n, b); }

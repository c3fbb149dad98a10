/* dopri.h — built-in explicit embedded Runge-Kutta integrator: Dormand-Prince 5(4) or the classical RK4 with a
 * third-order first-same-as-last error estimate
 * (private; see dopri.c). */
#ifndef CDPR_DOPRI_H
#define CDPR_DOPRI_H

#include "sim/integrator.h"

typedef struct cdpr_dopri cdpr_dopri;

/* The embedded pair: Dormand-Prince 5(4) (seven stages) or RK4(3) (five); both first same as last. */
typedef enum cdpr_erk_tableau { CDPR_ERK_DP54 = 0, CDPR_ERK_RK43 = 1 } cdpr_erk_tableau;

cdpr_dopri *cdpr_dopri_create(cdpr_erk_tableau tableau, int n, double t0, const double *y0, double rtol, double atol,
                              double h0, double hmax, cdpr_rhs_fn f, void *user);
void cdpr_dopri_destroy(cdpr_dopri *d);
/* Steps exactly to tout (never beyond); 0 or -1 on failure. */
int cdpr_dopri_advance_to(cdpr_dopri *d, double tout, double *y);
/* Steps past tout as the error control likes and interpolates y(tout); 0 or -1. */
int cdpr_dopri_interpolate_to(cdpr_dopri *d, double tout, double *y);
/* Restarts at (t, y) after an input change; keeps the step size. */
int cdpr_dopri_reset(cdpr_dopri *d, double t, const double *y);
void cdpr_dopri_stats(const cdpr_dopri *d, long *steps, long *rhs, long *rejected);
/* Bytes of the integrator's evolving state (time, step size, the last step's values and derivatives,
 * counters), and copies of it: restoring gives the same next steps bit for bit. */
size_t cdpr_dopri_state_size(const cdpr_dopri *d);
void cdpr_dopri_save(const cdpr_dopri *d, void *buf);
void cdpr_dopri_restore(cdpr_dopri *d, const void *buf);

#endif

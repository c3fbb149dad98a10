/* integrator.h — the one narrow wrapper around SUNDIALS (private). Only integrator.c includes
 * SUNDIALS headers; version differences are handled there. */
#ifndef CDPR_INTEGRATOR_H
#define CDPR_INTEGRATOR_H

#include "cdpr/sim.h"

/* Right-hand side: 0 ok, > 0 recoverable (retry a smaller step), < 0 fatal. */
typedef int (*cdpr_rhs_fn)(double t, const double *y, double *ydot, void *user);

typedef struct cdpr_integrator cdpr_integrator;

typedef struct cdpr_integrator_opts {
    cdpr_method method;
    double rtol, atol, initial_step, max_step;
} cdpr_integrator_opts;

/* Creates an integrator for n states starting at (t0, y0). Returns NULL on failure (message in err). */
cdpr_integrator *cdpr_integrator_create(const cdpr_integrator_opts *opts, int n, double t0, const double *y0,
                                        cdpr_rhs_fn f, void *user, char *err, size_t err_size);
void cdpr_integrator_destroy(cdpr_integrator *it);
/* Advances to exactly tout (the integrator never steps past it) and stores y(tout).
 * Returns 0, or a negative SUNDIALS flag on failure. */
int cdpr_integrator_advance_to(cdpr_integrator *it, double tout, double *y);
/* Advances with free steps and interpolates y at tout (may step past tout). */
int cdpr_integrator_interpolate_to(cdpr_integrator *it, double tout, double *y);
/* Restarts at (t, y) after an input discontinuity (the method's history is discarded). */
int cdpr_integrator_reset(cdpr_integrator *it, double t, const double *y);
/* Counters since creation. */
void cdpr_integrator_stats(const cdpr_integrator *it, long *steps, long *rhs_evals, long *error_test_fails);
/* Bytes of the integrator's state saved by cdpr_integrator_save. */
size_t cdpr_integrator_state_size(const cdpr_integrator *it);
/* Saves the integrator's state. The built-in method saves everything (a restore continues bit for bit);
 * the SUNDIALS methods save their counters, and a restore restarts them at (t, y) (the history of a
 * multistep or the step-size controller's memory is not recoverable through their API). */
void cdpr_integrator_save(const cdpr_integrator *it, void *buf);
/* Restores a saved state; (t, y) is the state of the run at the save. Returns 0 or a negative flag. */
int cdpr_integrator_restore(cdpr_integrator *it, const void *buf, double t, const double *y);
/* Human-readable message for a failure flag. */
const char *cdpr_integrator_flag_name(const cdpr_integrator *it, int flag);

#endif

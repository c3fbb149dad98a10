/* integrator.c — SUNDIALS ARKODE (ERKStep Dormand-Prince, ARKStep SDIRK) and CVODE (BDF) behind
 * one small interface. The only file of cdpr that includes SUNDIALS. */
#include "sim/integrator.h"

#include "sim/dopri.h"

#include "cdpr/version.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#if SUNDIALS_VERSION_MAJOR >= 7
#define CDPR_SUNCTX_CREATE(ctx) SUNContext_Create(SUN_COMM_NULL, (ctx))
#else
#define CDPR_SUNCTX_CREATE(ctx) SUNContext_Create(NULL, (ctx))
#endif

struct cdpr_integrator {
    cdpr_method method;
    int n;
    SUNContext ctx;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
    void *mem;
    cdpr_dopri *dp; /* the built-in Dormand-Prince (method dp45) */
    cdpr_rhs_fn f;
    void *user;
    long base_steps, base_rhs, base_fails; /* SUNDIALS counters of the runs before the last re-init */
    int lin_stale; /* CVODE after a re-init: its linear solver's counters still hold the banked values until the
                      next solve re-initialises them */
    char flag_name[64];
};

static void sundials_counters(const cdpr_integrator *it, long *steps, long *rhs_evals, long *fails);

static int rhs_adapter(realtype t, N_Vector y, N_Vector ydot, void *user_data)
{
    cdpr_integrator *it = user_data;
    return it->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), it->user);
}

static int setup_erk(cdpr_integrator *it, const cdpr_integrator_opts *o, double t0)
{
    it->mem = ERKStepCreate(rhs_adapter, t0, it->y, it->ctx);
    if (!it->mem) return -1;
    int f = ERKStepSetTableNum(it->mem, ARKODE_DORMAND_PRINCE_7_4_5);
    f |= ERKStepSStolerances(it->mem, o->rtol, o->atol);
    f |= ERKStepSetUserData(it->mem, it);
    f |= ERKStepSetMaxNumSteps(it->mem, 100000000L);
    f |= ERKStepSetInterpolantDegree(it->mem, 3); /* avoids one extra RHS call per output */
    f |= ERKStepSetInitStep(it->mem, o->initial_step > 0 ? o->initial_step : 1e-4);
    if (o->max_step > 0) f |= ERKStepSetMaxStep(it->mem, o->max_step);
    return f;
}

static int setup_dirk(cdpr_integrator *it, const cdpr_integrator_opts *o, double t0)
{
    it->mem = ARKStepCreate(NULL, rhs_adapter, t0, it->y, it->ctx);
    if (!it->mem) return -1;
    it->A = SUNDenseMatrix(it->n, it->n, it->ctx);
    it->LS = SUNLinSol_Dense(it->y, it->A, it->ctx);
    if (!it->A || !it->LS) return -1;
    int f = ARKStepSetLinearSolver(it->mem, it->LS, it->A);
    f |= ARKStepSStolerances(it->mem, o->rtol, o->atol);
    f |= ARKStepSetUserData(it->mem, it);
    f |= ARKStepSetMaxNumSteps(it->mem, 100000000L);
    f |= ARKStepSetInterpolantDegree(it->mem, 3);
    f |= ARKStepSetInitStep(it->mem, o->initial_step > 0 ? o->initial_step : 1e-4);
    if (o->max_step > 0) f |= ARKStepSetMaxStep(it->mem, o->max_step);
    return f;
}

static int setup_bdf(cdpr_integrator *it, const cdpr_integrator_opts *o, double t0)
{
    it->mem = CVodeCreate(CV_BDF, it->ctx);
    if (!it->mem) return -1;
    int f = CVodeInit(it->mem, rhs_adapter, t0, it->y);
    it->A = SUNDenseMatrix(it->n, it->n, it->ctx);
    it->LS = SUNLinSol_Dense(it->y, it->A, it->ctx);
    if (!it->A || !it->LS) return -1;
    f |= CVodeSetLinearSolver(it->mem, it->LS, it->A);
    f |= CVodeSStolerances(it->mem, o->rtol, o->atol);
    f |= CVodeSetUserData(it->mem, it);
    f |= CVodeSetMaxNumSteps(it->mem, 100000000L);
    f |= CVodeSetInitStep(it->mem, o->initial_step > 0 ? o->initial_step : 1e-4);
    if (o->max_step > 0) f |= CVodeSetMaxStep(it->mem, o->max_step);
    return f;
}

cdpr_integrator *cdpr_integrator_create(const cdpr_integrator_opts *o, int n, double t0, const double *y0,
                                        cdpr_rhs_fn f, void *user, char *err, size_t err_size)
{
    cdpr_integrator *it = calloc(1, sizeof *it);
    if (!it) return NULL;
    it->method = o->method;
    it->n = n;
    it->f = f;
    it->user = user;
    if (CDPR_SUNCTX_CREATE(&it->ctx) != 0) {
        snprintf(err, err_size, "SUNContext_Create failed");
        free(it);
        return NULL;
    }
    it->y = N_VNew_Serial(n, it->ctx);
    if (!it->y) {
        snprintf(err, err_size, "cannot allocate the state vector");
        cdpr_integrator_destroy(it);
        return NULL;
    }
    memcpy(N_VGetArrayPointer(it->y), y0, sizeof(double) * (size_t)n);
    int flag = -1;
    switch (o->method) {
    case CDPR_METHOD_DP45:
    case CDPR_METHOD_RK43:
        it->dp = cdpr_dopri_create(o->method == CDPR_METHOD_RK43 ? CDPR_ERK_RK43 : CDPR_ERK_DP54, n, t0, y0, o->rtol,
                                   o->atol, o->initial_step, o->max_step, f, user);
        flag = it->dp ? 0 : -1;
        break;
    case CDPR_METHOD_ARK_DP45: flag = setup_erk(it, o, t0); break;
    case CDPR_METHOD_AUTO: break; /* resolved by the caller */
    case CDPR_METHOD_DIRK: flag = setup_dirk(it, o, t0); break;
    case CDPR_METHOD_BDF: flag = setup_bdf(it, o, t0); break;
    }
    if (flag != 0) {
        snprintf(err, err_size, "setting up the %s integrator failed (flag %d)", cdpr_method_name(o->method), flag);
        cdpr_integrator_destroy(it);
        return NULL;
    }
    return it;
}

void cdpr_integrator_destroy(cdpr_integrator *it)
{
    if (!it) return;
    cdpr_dopri_destroy(it->dp);
    if (it->mem) {
        if (it->method == CDPR_METHOD_ARK_DP45) ERKStepFree(&it->mem);
        else if (it->method == CDPR_METHOD_DIRK) ARKStepFree(&it->mem);
        else CVodeFree(&it->mem);
    }
    if (it->LS) SUNLinSolFree(it->LS);
    if (it->A) SUNMatDestroy(it->A);
    if (it->y) N_VDestroy(it->y);
    if (it->ctx) SUNContext_Free(&it->ctx);
    free(it);
}

static int evolve(cdpr_integrator *it, double tout, double *y, int stop)
{
    realtype tret = 0;
    int flag;
    if (it->dp) return stop ? cdpr_dopri_advance_to(it->dp, tout, y) : cdpr_dopri_interpolate_to(it->dp, tout, y);
    switch (it->method) {
    case CDPR_METHOD_ARK_DP45:
        if (stop) ERKStepSetStopTime(it->mem, tout);
        flag = ERKStepEvolve(it->mem, tout, it->y, &tret, ARK_NORMAL);
        break;
    case CDPR_METHOD_DIRK:
        if (stop) ARKStepSetStopTime(it->mem, tout);
        flag = ARKStepEvolve(it->mem, tout, it->y, &tret, ARK_NORMAL);
        break;
    default:
        if (stop) CVodeSetStopTime(it->mem, tout);
        flag = CVode(it->mem, tout, it->y, &tret, CV_NORMAL);
        it->lin_stale = 0; /* the first solve after a re-init zeroes the linear solver's counters */
        break;
    }
    if (flag < 0) return flag;
    memcpy(y, N_VGetArrayPointer(it->y), sizeof(double) * (size_t)it->n);
    return 0;
}

int cdpr_integrator_advance_to(cdpr_integrator *it, double tout, double *y) { return evolve(it, tout, y, 1); }

int cdpr_integrator_interpolate_to(cdpr_integrator *it, double tout, double *y) { return evolve(it, tout, y, 0); }

int cdpr_integrator_reset(cdpr_integrator *it, double t, const double *y)
{
    if (it->dp) return cdpr_dopri_reset(it->dp, t, y);
    /* CVodeReInit zeroes CVODE's counters at once and its linear solver's (the finite-difference Jacobian's
     * evaluations) at the next solve (ARKODE's reset keeps them all): bank them first */
    if (it->method == CDPR_METHOD_BDF) {
        long s, nf, etf;
        sundials_counters(it, &s, &nf, &etf);
        it->base_steps += s;
        it->base_rhs += nf;
        it->base_fails += etf;
        it->lin_stale = 1;
    }
    memcpy(N_VGetArrayPointer(it->y), y, sizeof(double) * (size_t)it->n);
    switch (it->method) {
    case CDPR_METHOD_ARK_DP45: return ERKStepReset(it->mem, t, it->y);
    case CDPR_METHOD_DIRK: return ARKStepReset(it->mem, t, it->y);
    default: return CVodeReInit(it->mem, t, it->y);
    }
}

/* The method's own counters since its last (re)initialisation; right-hand sides include those of the
 * finite-difference Jacobians of the implicit methods. */
static void sundials_counters(const cdpr_integrator *it, long *steps, long *rhs_evals, long *fails)
{
    long s = 0, nf = 0, nfi = 0, nfls = 0, etf = 0;
    switch (it->method) {
    case CDPR_METHOD_ARK_DP45:
        ERKStepGetNumSteps(it->mem, &s);
        ERKStepGetNumRhsEvals(it->mem, &nf);
        ERKStepGetNumErrTestFails(it->mem, &etf);
        break;
    case CDPR_METHOD_DIRK:
        ARKStepGetNumSteps(it->mem, &s);
        ARKStepGetNumRhsEvals(it->mem, &nf, &nfi);
        ARKStepGetNumLinRhsEvals(it->mem, &nfls);
        nf += nfi + nfls;
        ARKStepGetNumErrTestFails(it->mem, &etf);
        break;
    default:
        CVodeGetNumSteps(it->mem, &s);
        CVodeGetNumRhsEvals(it->mem, &nf);
        CVodeGetNumLinRhsEvals(it->mem, &nfls);
        if (!it->lin_stale) nf += nfls; /* stale ones are banked already */
        CVodeGetNumErrTestFails(it->mem, &etf);
        break;
    }
    *steps = s;
    *rhs_evals = nf;
    *fails = etf;
}

void cdpr_integrator_stats(const cdpr_integrator *it, long *steps, long *rhs_evals, long *error_test_fails)
{
    if (it->dp) {
        cdpr_dopri_stats(it->dp, steps, rhs_evals, error_test_fails);
        return;
    }
    long s, nf, etf;
    sundials_counters(it, &s, &nf, &etf);
    if (steps) *steps = it->base_steps + s;
    if (rhs_evals) *rhs_evals = it->base_rhs + nf;
    if (error_test_fails) *error_test_fails = it->base_fails + etf;
}

const char *cdpr_integrator_flag_name(const cdpr_integrator *it, int flag)
{
    /* SUNDIALS returns names in memory the caller frees; keep a copy in the integrator */
    char *name = NULL;
    if (it->dp) return "step size too small or right-hand side failing";
    if (it->method == CDPR_METHOD_BDF) name = CVodeGetReturnFlagName(flag);
    else name = ARKStepGetReturnFlagName(flag);
    cdpr_integrator *mut = (cdpr_integrator *)it;
    snprintf(mut->flag_name, sizeof mut->flag_name, "%s", name ? name : "unknown flag");
    free(name);
    return mut->flag_name;
}

int cdpr_sundials_version(char *buf, size_t n)
{
    char run[64];
    if (SUNDIALSGetVersion(run, (int)sizeof run) != 0) snprintf(run, sizeof run, "unknown");
    return snprintf(buf, n, "%s (headers %s)", run, SUNDIALS_VERSION);
}

size_t cdpr_integrator_state_size(const cdpr_integrator *it)
{
    return it->dp ? cdpr_dopri_state_size(it->dp) : 3 * sizeof(long);
}

void cdpr_integrator_save(const cdpr_integrator *it, void *buf)
{
    if (it->dp) {
        cdpr_dopri_save(it->dp, buf);
        return;
    }
    long c[3];
    cdpr_integrator_stats(it, &c[0], &c[1], &c[2]);
    memcpy(buf, c, sizeof c);
}

int cdpr_integrator_restore(cdpr_integrator *it, const void *buf, double t, const double *y)
{
    if (it->dp) {
        cdpr_dopri_restore(it->dp, buf);
        return 0;
    }
    long c[3];
    memcpy(c, buf, sizeof c);
    int flag = cdpr_integrator_reset(it, t, y);
    long s, nf, etf;
    sundials_counters(it, &s, &nf, &etf); /* the totals continue from the saved ones */
    it->base_steps = c[0] - s;
    it->base_rhs = c[1] - nf;
    it->base_fails = c[2] - etf;
    return flag;
}

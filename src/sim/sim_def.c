/* sim_def.c — defaults, names and validation of the simulation and output settings. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cdpr/sim.h"

cdpr_sim_def cdpr_default_sim_def(void)
{
    cdpr_sim_def d;
    memset(&d, 0, sizeof d);
    d.method = CDPR_METHOD_AUTO;
    d.rtol = 1e-6;
    d.atol = 1e-6;
    d.sample_rate = 1000.0;
    d.rest_mode = CDPR_REST_PRETENSION;
    d.pretension_upper = 2000.0;
    d.pretension_lower = 2000.0;
    d.pretension_other = 1000.0;
    d.rest_table_rate = 50.0;
    return d;
}

cdpr_output_def cdpr_default_output_def(void)
{
    cdpr_output_def o = {.rate = 100.0, .precision = 10, .every = 1};
    return o;
}

static const char *const method_names[] = {"dp45", "dirk", "bdf", "arkode-dp45", "rk43", "auto"};
static const char *const rest_names[] = {"rigid", "pretension"};

const char *cdpr_method_name(cdpr_method m)
{
    return (m >= 0 && m <= CDPR_METHOD_AUTO) ? method_names[m] : "?";
}

int cdpr_method_from_name(const char *name, cdpr_method *out)
{
    for (int i = 0; i <= CDPR_METHOD_AUTO; ++i)
        if (strcmp(name, method_names[i]) == 0) { *out = (cdpr_method)i; return 0; }
    return -1;
}

const char *cdpr_rest_mode_name(cdpr_rest_mode m)
{
    return (m >= 0 && m <= CDPR_REST_PRETENSION) ? rest_names[m] : "?";
}

int cdpr_rest_mode_from_name(const char *name, cdpr_rest_mode *out)
{
    for (int i = 0; i <= CDPR_REST_PRETENSION; ++i)
        if (strcmp(name, rest_names[i]) == 0) { *out = (cdpr_rest_mode)i; return 0; }
    return -1;
}

static int check(cdpr_issue_fn fn, void *user, const char *prefix, const char *field, int ok, const char *msg)
{
    if (ok) return 0;
    if (fn) {
        char path[128];
        snprintf(path, sizeof path, "%s%s%s", prefix ? prefix : "", prefix && prefix[0] ? "." : "", field);
        fn(user, path, msg);
    }
    return 1;
}

int cdpr_sim_def_validate(const cdpr_sim_def *d, const char *prefix, cdpr_issue_fn fn, void *user)
{
    int n = 0;
    n += check(fn, user, prefix, "duration", d->duration >= 0.0 && isfinite(d->duration) && d->duration <= 1e7,
               "must be zero (the trajectory's duration) or a positive time in s, at most 1e7");
    /* tolerances tighter than these are below what double precision delivers over a run: the step size
     * collapses and the run stalls or fails; steps below these floors make a run of seconds take hours */
    n += check(fn, user, prefix, "rtol", d->rtol >= 1e-12 && d->rtol < 1.0, "must lie in [1e-12, 1)");
    n += check(fn, user, prefix, "atol", d->atol >= 1e-12 && isfinite(d->atol), "must be at least 1e-12 (state units)");
    n += check(fn, user, prefix, "max_step", d->max_step == 0.0 || (d->max_step >= 1e-6 && isfinite(d->max_step)),
               "must be zero (no limit) or at least 1e-6 s");
    n += check(fn, user, prefix, "initial_step", d->initial_step == 0.0 || (d->initial_step >= 1e-9 && isfinite(d->initial_step)),
               "must be zero (automatic) or at least 1e-9 s");
    n += check(fn, user, prefix, "sample_rate", d->sample_rate > 0.0 && d->sample_rate <= 1e6, "must be a positive rate in Hz, at most 1e6");
    n += check(fn, user, prefix, "pretension.upper", d->pretension_upper >= 0.0 && isfinite(d->pretension_upper), "must be zero or positive, in N");
    n += check(fn, user, prefix, "pretension.lower", d->pretension_lower >= 0.0 && isfinite(d->pretension_lower), "must be zero or positive, in N");
    n += check(fn, user, prefix, "pretension.other", d->pretension_other >= 0.0 && isfinite(d->pretension_other), "must be zero or positive, in N");
    n += check(fn, user, prefix, "rest_table_rate", d->rest_table_rate > 0.0 && d->rest_table_rate <= 1e3, "must be a positive rate in Hz, at most 1000 (the rest lengths change slowly)");
    int pose_ok = 1;
    for (int k = 0; k < 6; ++k) pose_ok = pose_ok && isfinite(d->initial_pose[k]) && isfinite(d->initial_twist[k]);
    n += check(fn, user, prefix, "initial_state", pose_ok, "pose and twist must be finite");
    return n;
}

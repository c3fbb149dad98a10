/* schema_control.c — the `control` section: the estimator of III.C, the two PID processes of III.D and
 * the winches (cdpr/estimator.h, cdpr/control.h). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "io/schema.h"

static const schema_enum_value aw_values[] = {{"none", CDPR_AW_NONE}, {"clamp", CDPR_AW_CLAMP}, {"backcalc", CDPR_AW_BACKCALC}};
static const schema_enum aw_enum = {aw_values, 3};
static const schema_enum_value method_values[] = {{"auto", CDPR_EST_AUTO}, {"frustum", CDPR_EST_FRUSTUM}, {"lsq", CDPR_EST_LSQ}};
static const schema_enum method_enum = {method_values, 3};
static const schema_enum_value kind_values[] = {{"paper", CDPR_EST_KIND_PAPER}, {"cables", CDPR_EST_KIND_CABLES}};
static const schema_enum kind_enum = {kind_values, 2};

#define PID(field, t, u, what) {.key = #field, .type = t, .offset = offsetof(cdpr_pid_def, field), .unit = u, .doc = what}
static const schema_field pid_fields[] = {
    PID(kp, ST_DOUBLE, "m/m", "proportional gain"),
    PID(ki, ST_DOUBLE, "1/s", "integral gain"),
    PID(kd, ST_DOUBLE, "s", "derivative gain (on the measurement)"),
    PID(d_filter_tau, ST_DOUBLE, "s", "time constant of the derivative's first-order filter"),
    PID(out_min, ST_DOUBLE, "m", "lower output limit (out_min = out_max = 0: none)"),
    PID(out_max, ST_DOUBLE, "m", "upper output limit"),
    PID(rate_max, ST_DOUBLE, "m/s", "largest output change per second (0 = none)"),
    {.key = "antiwindup", .type = ST_ENUM, .offset = offsetof(cdpr_pid_def, antiwindup), .unit = "",
     .doc = "none, clamp (conditional integration) or backcalc (back-calculation)", .aux = &aw_enum},
    PID(tracking_time, ST_DOUBLE, "s", "back-calculation time constant (0 = automatic)"),
};
static const schema_table pid_table = {pid_fields, 9, NULL, NULL};

#define EST(field, t, u, what) {.key = #field, .type = t, .offset = offsetof(cdpr_estimator_def, field), .unit = u, .doc = what}
static const schema_field est_fields[] = {
    {.key = "kind", .type = ST_ENUM, .offset = offsetof(cdpr_estimator_def, kind), .unit = "",
     .doc = "paper (III.C: the lower cables' drop, eq. 8-15) or cables (the position fitted to every cable's length, "
            "the attitude from the IMU; docs/estimation.md)", .aux = &kind_enum},
    {.key = "method", .type = ST_ENUM, .offset = offsetof(cdpr_estimator_def, method), .unit = "",
     .doc = "auto (eq. 8-10 for four lower cables in a frustum, else least squares), frustum or lsq", .aux = &method_enum},
    EST(sign_k, ST_DOUBLE, "1/rad", "k of the smoothed sign, eq. 13"),
    EST(sign_c, ST_DOUBLE, "rad", "c of the smoothed sign, eq. 13"),
    EST(tilt_max, ST_DOUBLE, "rad", "largest measured roll/pitch for a valid estimate"),
    EST(coplanar_tol, ST_DOUBLE, "m", "how far the lower cables may be from one horizontal plane at the target"),
    EST(inconsistency_max, ST_DOUBLE, "m", "largest clamped square root before the lengths count as inconsistent"),
    EST(max_iterations, ST_INT, "", "least-squares Gauss-Newton iterations"),
    EST(step_tol, ST_DOUBLE, "m", "least-squares convergence: step norm"),
    EST(sag_correction, ST_BOOL, "", "true: a sagging cable (sag: irvine) enters as its catenary: l* its chord for the "
                                     "measured tension, its level's angle turned from the end tangent to the chord "
                                     "(docs/estimation.md); false: the paper's straight cable"),
};
static const schema_table est_table = {est_fields, 10, NULL, NULL};

static const schema_field winch_fields[] = {
    {.key = "tau", .type = ST_DOUBLE, .offset = offsetof(cdpr_winch_def, tau), .unit = "s",
     .doc = "time constant of the winch's first-order lag (0 = ideal)"},
    {.key = "speed_max", .type = ST_DOUBLE, .offset = offsetof(cdpr_winch_def, speed_max), .unit = "m/s",
     .doc = "rope speed limit (0 = none)"},
};
static const schema_table winch_table = {winch_fields, 2, NULL, NULL};

#define CS(field) offsetof(cdpr_control_section, field)
static const schema_field control_fields[] = {
    {.key = "enabled", .type = ST_BOOL, .offset = CS(enabled), .unit = "",
     .doc = "true: closed loop; false: the estimator only observes (default true when the section is present)"},
    {.key = "observe", .type = ST_BOOL, .offset = CS(observe), .unit = "",
     .doc = "in open loop, run the estimator at the output rate so that ez_est is recorded (false: faster runs)"},
    {.key = "synchronized", .type = ST_BOOL, .offset = CS(controller.sync_enabled), .unit = "",
     .doc = "run process (a): synchronized lifting of all upper cables on the estimated vertical error"},
    {.key = "separate", .type = ST_BOOL, .offset = CS(controller.separate_enabled), .unit = "",
     .doc = "run process (b): separate lifting of each upper cable on its anchor's height error (eq. 17)"},
    {.key = "separate_zero_mean", .type = ST_BOOL, .offset = CS(controller.separate_zero_mean), .unit = "",
     .doc = "feed process (b) the anchor errors minus their mean, so that it only tilts"},
    {.key = "hold_when_invalid", .type = ST_BOOL, .offset = CS(controller.hold_when_invalid), .unit = "",
     .doc = "hold both processes while the estimate is flagged invalid"},
    {.key = "vertical_pid", .type = ST_MAP, .offset = CS(controller.sync), .unit = "", .doc = "gains of process (a)", .aux = &pid_table},
    {.key = "attitude_pid", .type = ST_MAP, .offset = CS(controller.separate), .unit = "", .doc = "gains of process (b)", .aux = &pid_table},
    {.key = "estimator", .type = ST_MAP, .offset = CS(estimator), .unit = "", .doc = "the error estimator (eq. 8-17)", .aux = &est_table},
    {.key = "winch", .type = ST_MAP, .offset = CS(winch), .unit = "", .doc = "winch model of each upper cable", .aux = &winch_table},
};
static const schema_table control_table = {control_fields, 10, NULL, NULL};

static void control_defaults(cdpr_scenario *sc)
{
    memset(&sc->control, 0, sizeof sc->control);
    sc->control.enabled = 0;
    sc->control.observe = 1;
    sc->control.estimator = cdpr_default_estimator_def();
    sc->control.controller = cdpr_default_controller_def();
    sc->control.winch = cdpr_default_winch_def();
}

static int check(cdpr_issue_fn fn, void *user, int ok, const char *path, const char *msg)
{
    if (ok) return 0;
    if (fn) fn(user, path, msg);
    return 1;
}

static int pid_validate(const cdpr_pid_def *p, const char *prefix, cdpr_issue_fn fn, void *user)
{
    char path[96];
    int n = 0;
#define P(f) (snprintf(path, sizeof path, "%s.%s", prefix, f), path)
    n += check(fn, user, p->kp >= 0 && isfinite(p->kp), P("kp"), "must be zero or positive");
    n += check(fn, user, p->ki >= 0 && isfinite(p->ki), P("ki"), "must be zero or positive");
    n += check(fn, user, p->kd >= 0 && isfinite(p->kd), P("kd"), "must be zero or positive");
    n += check(fn, user, p->d_filter_tau >= 0 && isfinite(p->d_filter_tau), P("d_filter_tau"), "must be zero or positive, in s");
    n += check(fn, user, p->out_min <= p->out_max && isfinite(p->out_min) && isfinite(p->out_max), P("out_max"),
               "must be at least out_min");
    n += check(fn, user, p->rate_max >= 0 && isfinite(p->rate_max), P("rate_max"), "must be zero (none) or positive, in m/s");
    n += check(fn, user, p->tracking_time >= 0 && isfinite(p->tracking_time), P("tracking_time"), "must be zero (automatic) or positive");
#undef P
    return n;
}

static int control_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    const cdpr_control_section *c = &sc->control;
    int n = pid_validate(&c->controller.sync, "control.vertical_pid", fn, user);
    n += pid_validate(&c->controller.separate, "control.attitude_pid", fn, user);
    const cdpr_estimator_def *e = &c->estimator;
    n += check(fn, user, e->sign_k > 0 && isfinite(e->sign_k), "control.estimator.sign_k", "must be positive, in 1/rad");
    n += check(fn, user, isfinite(e->sign_c), "control.estimator.sign_c", "must be finite");
    n += check(fn, user, e->tilt_max > 0 && e->tilt_max < 1.6, "control.estimator.tilt_max", "must lie in (0, pi/2) rad");
    n += check(fn, user, e->coplanar_tol > 0 && isfinite(e->coplanar_tol), "control.estimator.coplanar_tol", "must be positive, in m");
    n += check(fn, user, e->inconsistency_max > 0 && isfinite(e->inconsistency_max), "control.estimator.inconsistency_max", "must be positive, in m");
    n += check(fn, user, e->max_iterations >= 1 && e->max_iterations <= 1000, "control.estimator.max_iterations", "must be between 1 and 1000");
    n += check(fn, user, e->step_tol > 0 && isfinite(e->step_tol), "control.estimator.step_tol", "must be positive, in m");
    n += check(fn, user, c->winch.tau >= 0 && isfinite(c->winch.tau), "control.winch.tau", "must be zero (ideal) or positive, in s");
    n += check(fn, user, c->winch.speed_max >= 0 && isfinite(c->winch.speed_max), "control.winch.speed_max", "must be zero (none) or positive, in m/s");
    return n;
}

const schema_section schema_section_control = {
    .name = "control",
    .doc = "Error estimation (III.C) and compensation by two simultaneous PID processes on the upper cables (III.D).",
    .table = &control_table,
    .offset = offsetof(cdpr_scenario, control),
    .enabled_offset = offsetof(cdpr_control_section, enabled),
    .defaults = control_defaults,
    .validate = control_validate,
};

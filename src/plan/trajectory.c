/* trajectory.c — trajectory definitions, their validation, the speed profile and evaluation.
 *
 * The target follows a geometric path p(s) (plan/traj_path.c) at arc length s(t) given by a
 * smooth rest-to-rest speed profile. Its derivatives follow from the chain rule:
 *   v = p'(s) sdot,   a = p''(s) sdot^2 + p'(s) sddot,
 * with p' the unit tangent and p'' the curvature vector, both analytic. The paper's run moves the
 * platform "on planar curvilinear trajectory at height 4 m" with an "upper limit for smoothly
 * changing speed of motion" of 0.15 m/s (Sec. IV); the targets feed the controller of Sec. III-D.
 *
 * Profile. Acceleration is a sin^2 pulse on [0, Ta], cruise at V, and the mirror image:
 *   sddot = A sin^2(pi tau / Ta),  sdot = A (tau/2 - Ta sin(2 pi tau / Ta) / (4 pi)),
 *   s = A (tau^2/4 - Ta^2 sin^2(pi tau / Ta) / (4 pi^2)),  Ta = 2 V / A,
 * so acceleration and jerk are continuous and zero at rest, the peak acceleration is A and the
 * distance to reach V is V^2 / A. A path shorter than 2 V^2 / A peaks at V = sqrt(A L / 2).
 */
#include "cdpr/trajectory.h"

#include "core/issues.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan/traj_path.h"

#define PI CDPR_PI

struct cdpr_trajectory {
    cdpr_trajectory_def def; /* a copy; waypoints is NULL (the caller owns them) */
    double length;           /* m */
    double duration;         /* s */
    double t_motion;         /* s, from leaving to arriving */
    double v_peak;           /* m/s */
    double a_peak;           /* m/s^2 */
    double t_acc;            /* s, length of the acceleration (and deceleration) phase */
    double t_cruise;         /* s */
    double s_acc;            /* m, distance covered while accelerating */
    traj_closed closed;
    traj_poly poly;
};

cdpr_trajectory_def cdpr_default_trajectory_def(void)
{
    cdpr_trajectory_def d;
    memset(&d, 0, sizeof d);
    d.kind = CDPR_TRAJ_HOLD;
    d.center = cdpr_v3(0.0, 0.0, 4.0);
    d.radius_x = 4.0;
    d.radius_y = 3.0;
    d.laps = 1;
    d.blend_radius = 0.5;
    d.max_speed = 0.15;
    d.max_accel = 0.05;
    return d;
}

static const char *const KIND_NAMES[] = {"hold", "polyline", "ellipse", "lemniscate"};
#define N_KINDS ((int)(sizeof KIND_NAMES / sizeof KIND_NAMES[0]))

const char *cdpr_traj_kind_name(cdpr_traj_kind kind)
{
    int k = (int)kind;
    return k >= 0 && k < N_KINDS ? KIND_NAMES[k] : "unknown";
}

int cdpr_traj_kind_from_name(const char *name, cdpr_traj_kind *out)
{
    for (int k = 0; name && k < N_KINDS; ++k)
        if (strcmp(name, KIND_NAMES[k]) == 0) {
            *out = (cdpr_traj_kind)k;
            return 0;
        }
    return -1;
}

/* ---- validation ---- */


static int finite3(cdpr_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static int positive(double x) { return x > 0.0 && isfinite(x); }

static void check_positive(cdpr_issue_sink *s, const char *field, double x, const char *unit)
{
    if (!positive(x)) cdpr_issue_report(s, field, "must be positive and finite, in %s (got %g)", unit, x);
}

static void validate_common(const cdpr_trajectory_def *d, cdpr_issue_sink *s)
{
    if (!finite3(d->center)) cdpr_issue_report(s, "center", "must be finite, in m");
    if (!isfinite(d->rpy[0]) || !isfinite(d->rpy[1]) || !isfinite(d->rpy[2])) cdpr_issue_report(s, "rpy", "must be finite, in rad");
    if (!(d->hold_start >= 0.0) || !isfinite(d->hold_start))
        cdpr_issue_report(s, "hold_start", "must be zero or positive, in s (got %g)", d->hold_start);
    if (!(d->hold_end >= 0.0) || !isfinite(d->hold_end))
        cdpr_issue_report(s, "hold_end", "must be zero or positive, in s (got %g)", d->hold_end);
    if (d->kind == CDPR_TRAJ_HOLD) return;
    check_positive(s, "max_speed", d->max_speed, "m/s");
    check_positive(s, "max_accel", d->max_accel, "m/s^2");
}

/* A closed path thinner than this fraction of its width is a line traversed to and fro: its arc-length table
 * (u of sigma, plan/traj_path.c) would need ever more intervals near the turning points. */
#define TRAJ_MIN_ASPECT 1e-6

static void validate_closed(const cdpr_trajectory_def *d, cdpr_issue_sink *s)
{
    check_positive(s, "radius_x", d->radius_x, "m");
    check_positive(s, "radius_y", d->radius_y, "m");
    if (positive(d->radius_x) && positive(d->radius_y)) {
        int x_thin = d->radius_x < d->radius_y;
        double thin = x_thin ? d->radius_x : d->radius_y, wide = x_thin ? d->radius_y : d->radius_x;
        if (thin < TRAJ_MIN_ASPECT * wide)
            cdpr_issue_report(s, x_thin ? "radius_x" : "radius_y",
                              "%g m is less than %g of %s (%g m): the closed path degenerates into a line (use a polyline)",
                              thin, TRAJ_MIN_ASPECT, x_thin ? "radius_y" : "radius_x", wide);
    }
    if (!isfinite(d->phase)) cdpr_issue_report(s, "phase", "must be finite, in rad");
    if (d->laps < 1 || d->laps > 1000000) cdpr_issue_report(s, "laps", "must be between 1 and 1000000 (got %d)", d->laps);
    if (!isfinite(d->z_amplitude)) {
        cdpr_issue_report(s, "z_amplitude", "must be finite, in m");
    } else if (d->z_amplitude != 0.0 && positive(d->radius_x) && positive(d->radius_y) && d->laps >= 1 &&
               d->laps <= 1000000 && isfinite(d->phase)) {
        double planar = traj_closed_lap_length(d) * d->laps, lim = traj_z_amplitude_limit(planar);
        if (fabs(d->z_amplitude) > lim)
            cdpr_issue_report(s, "z_amplitude",
                   "%g m is too large for a path of horizontal length %g m: at most %g m "
                   "(the path would climb steeper than 64 degrees)",
                   d->z_amplitude, planar, lim);
    }
}

static void validate_polyline(const cdpr_trajectory_def *d, cdpr_issue_sink *s)
{
    char f[64];
    check_positive(s, "blend_radius", d->blend_radius, "m");
    if (d->z_amplitude != 0.0)
        cdpr_issue_report(s, "z_amplitude", "applies to ellipse and lemniscate only (polyline waypoints are 3D)");
    if (d->n_waypoints < 2 || d->n_waypoints > CDPR_TRAJ_MAX_WAYPOINTS) {
        cdpr_issue_report(s, "waypoints", "a polyline needs 2 to %d waypoints (got %d)", CDPR_TRAJ_MAX_WAYPOINTS, d->n_waypoints);
        return;
    }
    if (!d->waypoints) {
        cdpr_issue_report(s, "waypoints", "missing (NULL) although n_waypoints is %d", d->n_waypoints);
        return;
    }
    const cdpr_vec3 *W = d->waypoints;
    for (int i = 0; i < d->n_waypoints; ++i) {
        snprintf(f, sizeof f, "waypoints[%d]", i + 1); /* user-facing indices are 1-based */
        if (!finite3(W[i])) {
            cdpr_issue_report(s, f, "must be finite, in m");
            continue;
        }
        if (i == 0 || !finite3(W[i - 1])) continue;
        cdpr_vec3 a = cdpr_v3_sub(W[i], W[i - 1]);
        if (cdpr_v3_norm(a) <= 1e-9) {
            cdpr_issue_report(s, f, "repeats waypoints[%d] (segments must be longer than 1e-9 m)", i);
            continue;
        }
        if (i < 2 || !finite3(W[i - 2])) continue;
        cdpr_vec3 b = cdpr_v3_sub(W[i - 1], W[i - 2]);
        double nb = cdpr_v3_norm(b);
        if (nb > 1e-9 && cdpr_v3_dot(a, b) < 0.0 &&
            atan2(cdpr_v3_norm(cdpr_v3_cross(a, b)), cdpr_v3_dot(a, b)) > PI - 1e-6) {
            snprintf(f, sizeof f, "waypoints[%d]", i);
            cdpr_issue_report(s, f, "the path turns back on itself here (a 180-degree turn cannot be blended)");
        }
    }
}

int cdpr_trajectory_validate(const cdpr_trajectory_def *def, const char *prefix,
                             void (*fn)(void *user, const char *path, const char *message), void *user)
{
    cdpr_issue_sink s = {fn, user, prefix, 0};
    validate_common(def, &s);
    switch (def->kind) {
    case CDPR_TRAJ_HOLD:
        break;
    case CDPR_TRAJ_POLYLINE:
        validate_polyline(def, &s);
        break;
    case CDPR_TRAJ_ELLIPSE:
    case CDPR_TRAJ_LEMNISCATE:
        validate_closed(def, &s);
        break;
    default:
        cdpr_issue_report(&s, "kind", "unknown path kind %d (hold, polyline, ellipse or lemniscate)", (int)def->kind);
    }
    return s.count;
}

/* ---- building ---- */


/* Rest-to-rest profile over the length L (see the file comment). */
static void plan_profile(cdpr_trajectory *tr)
{
    double L = tr->length, V = tr->def.max_speed, A = tr->def.max_accel;
    if (L <= 0.0) return;
    if (L < 2.0 * V * V / A) V = sqrt(0.5 * A * L);
    tr->v_peak = V;
    tr->a_peak = A;
    tr->t_acc = 2.0 * V / A;
    tr->s_acc = V * V / A;
    tr->t_cruise = fmax(0.0, (L - 2.0 * tr->s_acc) / V);
    tr->t_motion = 2.0 * tr->t_acc + tr->t_cruise;
}

cdpr_status cdpr_trajectory_create(const cdpr_trajectory_def *def, cdpr_trajectory **out, char *err, size_t err_size)
{
    *out = NULL;
    if (err && err_size) err[0] = '\0';
    cdpr_issue_first fi = {err, err_size, 0};
    if (cdpr_trajectory_validate(def, "trajectory", cdpr_issue_keep_first, &fi) > 0) return CDPR_ERR_INPUT;
    cdpr_trajectory *tr = calloc(1, sizeof *tr);
    if (!tr) return CDPR_ERR_NOMEM;
    tr->def = *def;
    cdpr_status st = CDPR_OK;
    if (def->kind == CDPR_TRAJ_POLYLINE) {
        st = traj_poly_build(def, &tr->poly);
        tr->length = tr->poly.length;
    } else if (def->kind != CDPR_TRAJ_HOLD) {
        st = traj_closed_build(def, &tr->closed);
        tr->length = tr->closed.length;
    }
    tr->def.waypoints = NULL;
    if (st != CDPR_OK) {
        cdpr_trajectory_destroy(tr);
        if (err && err_size) snprintf(err, err_size, "trajectory: %s", cdpr_status_string(st));
        return st;
    }
    plan_profile(tr);
    tr->duration = def->hold_start + tr->t_motion + def->hold_end;
    *out = tr;
    return CDPR_OK;
}

void cdpr_trajectory_destroy(cdpr_trajectory *traj)
{
    if (!traj) return;
    traj_closed_free(&traj->closed);
    traj_poly_free(&traj->poly);
    free(traj);
}

double cdpr_trajectory_duration(const cdpr_trajectory *traj) { return traj->duration; }

double cdpr_trajectory_length(const cdpr_trajectory *traj) { return traj->length; }

/* ---- evaluation ---- */

/* The acceleration phase at time tau in [0, t_acc] after leaving. */
static void accel_phase(const cdpr_trajectory *tr, double tau, double *s, double *v, double *a)
{
    double w = PI / tr->t_acc, sn = sin(w * tau), cs = cos(w * tau), A = tr->a_peak;
    *a = A * sn * sn;
    *v = A * (0.5 * tau - sn * cs / (2.0 * w));
    *s = A * (0.25 * tau * tau - sn * sn / (4.0 * w * w));
}

/* Arc length (m), speed (m/s) and tangential acceleration (m/s^2) at time tau after leaving. */
static void profile_at(const cdpr_trajectory *tr, double tau, double *s, double *v, double *a)
{
    if (!(tau > 0.0)) {
        *s = *v = *a = 0.0;
    } else if (tau >= tr->t_motion) {
        *s = tr->length, *v = *a = 0.0;
    } else if (tau < tr->t_acc) {
        accel_phase(tr, tau, s, v, a);
    } else if (tau <= tr->t_acc + tr->t_cruise) {
        *s = tr->s_acc + tr->v_peak * (tau - tr->t_acc), *v = tr->v_peak, *a = 0.0;
    } else {
        accel_phase(tr, tr->t_motion - tau, s, v, a);
        *s = tr->length - *s, *a = -*a;
    }
}

void cdpr_trajectory_eval(const cdpr_trajectory *traj, double t, cdpr_traj_sample *out)
{
    double s, sd, sdd;
    profile_at(traj, t - traj->def.hold_start, &s, &sd, &sdd);
    traj_local g;
    switch (traj->def.kind) {
    case CDPR_TRAJ_POLYLINE:
        traj_poly_eval(&traj->poly, s, &g);
        break;
    case CDPR_TRAJ_ELLIPSE:
    case CDPR_TRAJ_LEMNISCATE:
        traj_closed_eval(&traj->closed, s, &g);
        break;
    default:
        g.p = traj->def.center;
        g.d1 = g.d2 = cdpr_v3(0.0, 0.0, 0.0);
    }
    out->p = g.p;
    out->v = cdpr_v3_scale(g.d1, sd);
    out->a = cdpr_v3_axpy(cdpr_v3_scale(g.d2, sd * sd), sdd, g.d1);
    for (int i = 0; i < 3; ++i) {
        out->rpy[i] = traj->def.rpy[i];
        out->rpy_rate[i] = 0.0;
    }
    out->s = s;
    out->speed = sd;
}

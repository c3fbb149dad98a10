/* monitor.c — the engine's own checks: what a run must say about itself beside its numbers.
 *
 * At each output row, from the plant at the state: slack, pushing and overloaded cables, the platform
 * below the ground, outside the towers' footprint or above the highest anchor, values that are not
 * finite, tower solves that did not converge. When the last row is recorded: compensation that never
 * acted, a tolerance the sample period left without effect. At set-up: a relative tolerance that the
 * absolute one masks. Each is a warning (cdpr_sim_warn's store; docs/summary.md lists the codes).
 */
#include "sim/sim_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cdpr/cable.h"

/* n occurrences at time t covering period s. */
static void warn_n(cdpr_sim *s, double t, double period, long n, const char *code, int cable, int tower, double value,
                   const char *fmt, ...) __attribute__((format(printf, 9, 10)));
static void warn_n(cdpr_sim *s, double t, double period, long n, const char *code, int cable, int tower, double value,
                   const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cdpr_sim_warn_v(s, t, period, n, code, cable, tower, value, fmt, ap);
    va_end(ap);
}

/* A report at time t covering period s. */
static void warn_at(cdpr_sim *s, double t, double period, const char *code, int cable, int tower, double value,
                    const char *fmt, ...) __attribute__((format(printf, 8, 9)));
static void warn_at(cdpr_sim *s, double t, double period, const char *code, int cable, int tower, double value,
                    const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cdpr_sim_warn_v(s, t, period, 1, code, cable, tower, value, fmt, ap);
    va_end(ap);
}

/* A condition of the whole run, from t = 0 to t1. */
static void warn_run(cdpr_sim *s, double t1, const char *code, double value, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static void warn_run(cdpr_sim *s, double t1, const char *code, double value, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cdpr_sim_warn_v(s, 0.0, t1, 1, code, 0, 0, value, fmt, ap);
    va_end(ap);
    for (int k = 0; k < s->run.n_warnings; ++k)
        if (!strcmp(s->run.warnings[k].code, code)) s->run.warnings[k].last_t = t1;
}

/* m, how far (x, y) lies outside the footprint: the largest distance beyond one of the hull's edges. */
static double outside_distance(const cdpr_sim *s, double x, double y)
{
    const cdpr_model *m = s->model;
    double d = 0.0;
    for (int h = 0; h < s->n_hull; ++h) {
        cdpr_vec3 o = m->towers[s->hull[h]].def.base, a = m->towers[s->hull[(h + 1) % s->n_hull]].def.base;
        double ex = a.x - o.x, ey = a.y - o.y, len = sqrt(ex * ex + ey * ey);
        if (len > 0.0) d = fmax(d, -(ex * (y - o.y) - ey * (x - o.x)) / len);
    }
    return d;
}

void cdpr_sim_check_row(cdpr_sim *s, double t, const double *row)
{
    const cdpr_model *m = s->model;
    const cdpr_plant_work *w = s->data;
    const double *y = s->run.y;
    double period = 1.0 / s->out.rate;
    for (int i = 0; i < m->n_cables; ++i) {
        const cdpr_cable *c = &m->cables[i];
        double T = w->tension[i], lo = c->def.f_min, hi = c->def.f_max;
        double act = cdpr_activation(c->law.act_a, c->law.act_b, w->stretch[i]);
        if (act < 0.5 || (lo > 0.0 && T < lo))
            warn_at(s, t, period, "cable_slack", i + 1, 0, T - lo < -1e-9 ? T - lo : 0.0,
                    "cable %d (%s) slack: activation (eq. 3) below 0.5 or tension below its force_min %.4g N", i + 1,
                    c->def.role == CDPR_ROLE_UPPER ? "upper" : c->def.role == CDPR_ROLE_LOWER ? "lower" : "other", lo);
        if (T < 0.0)
            warn_at(s, t, period, "cable_negative_tension", i + 1, 0, T,
                    "cable %d pushes: its tension is below 0 N, which a tension-only cable cannot carry", i + 1);
        if (hi > 0.0 && T > hi)
            warn_at(s, t, period, "cable_over_max", i + 1, 0, T, "cable %d carries more than its force_max %.4g N", i + 1,
                    hi);
    }
    double zlow = HUGE_VAL;
    for (int i = 0; i < m->n_cables; ++i) zlow = fmin(zlow, y[2] + w->arm[i].z);
    if (m->n_cables > 0 && zlow < 0.0)
        warn_at(s, t, period, "platform_below_ground", 0, 0, zlow,
                "a platform anchor is below the ground (z < 0): the run does not model the ground");
    cdpr_pose p = cdpr_plant_pose(m, y);
    if (!cdpr_sim_inside_footprint(s, p.p.x, p.p.y))
        warn_at(s, t, period, "platform_outside_footprint", 0, 0, outside_distance(s, p.p.x, p.p.y),
                "the platform is outside the towers' footprint (their feet's convex hull in plan), at (%.3f, %.3f, "
                "%.3f) m first", p.p.x, p.p.y, p.p.z);
    if (m->n_cables > 0 && p.p.z > s->anchor_top)
        warn_at(s, t, period, "platform_above_anchors", 0, 0, p.p.z - s->anchor_top,
                "the platform is above its highest proximal anchor (z %.3f m > %.3f m): no cable holds it from above",
                p.p.z, s->anchor_top);
    for (int k = 0; k < s->n_cols; ++k)
        if (!isfinite(row[k])) {
            warn_at(s, t, period, "nonfinite_output", 0, 0, (double)NAN,
                    "an output value is not finite (column %s first): the time series holds inf or nan", s->names[k]);
            break;
        }
    long failures = (long)s->work->tower_failures + (long)s->data->tower_failures;
    if (failures > s->run.tower_failures_seen) { /* counted in evaluations, not rows */
        long n = failures - s->run.tower_failures_seen;
        s->run.tower_failures_seen = failures;
        warn_n(s, t, period, n, "tower_solve_failed", 0, 0, (double)NAN,
               "the tower solve (eq. 7 with the cables) did not converge: those evaluations used the last iterate");
    }
}

void cdpr_sim_check_end(cdpr_sim *s)
{
    if (s->run.finished) return;
    s->run.finished = 1;
    double T = s->run.t;
    if (s->closes_loop && !(s->run.correction_max > 0.0))
        warn_run(s, T, "compensation_never_acted", (double)NAN,
                "the compensation never acted: every rest-length correction stayed 0 over the whole run");
    cdpr_sim_def d0 = cdpr_default_sim_def();
    cdpr_sim_stats st = cdpr_sim_get_stats(s);
    if (s->sampled && st.samples > 0 && st.steps <= st.samples + 2 && st.error_test_fails == 0 &&
        (s->def.rtol < d0.rtol || s->def.atol < d0.atol))
        warn_run(s, T, "tolerance_no_effect", s->def.rtol,
                "rtol %.3g and atol %.3g had no effect: each of the %ld sample intervals (%.3g ms) was crossed in one "
                "step, never rejected, so the sample period chose every step and a looser tolerance gives the same "
                "run", s->def.rtol, s->def.atol, st.samples, 1e3 / s->def.sample_rate);
}

void cdpr_sim_check_setup(cdpr_sim *s)
{
    /* the error weight of a position is atol + rtol |p|: rtol matters only where rtol |p| is not far below atol */
    double pmax = 0.0;
    for (int k = 0; k < s->table.n_nodes; ++k) {
        cdpr_traj_sample ts;
        cdpr_trajectory_eval(s->traj, k * s->table.dt, &ts);
        pmax = fmax(pmax, fmax(fabs(ts.p.x), fmax(fabs(ts.p.y), fabs(ts.p.z))));
    }
    double rtol = s->def.rtol, atol = s->def.atol;
    if (rtol * pmax < 0.1 * atol)
        warn_at(s, 0.0, 0.0, "tolerance_masked", 0, 0, rtol,
                "rtol %.3g has no effect: the target stays within %.3g m of the origin, so rtol's share of the allowed "
                "error (%.3g m) is under a tenth of atol's %.3g: atol alone sets the accuracy", rtol, pmax, rtol * pmax,
                atol);
}

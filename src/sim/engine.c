/* engine.c — the loop of a simulation and the calls that drive it.
 *
 * Advancing to a time is a short list of phases:
 *   for each sample instant up to it (sampled runs):  integrate -> sample (held inputs; blocks in
 *                                                     stage order) -> restart if an input jumped
 *   integrate to the time.
 * An output row adds: the plant at the state -> (observing blocks sample, when none closes the loop)
 * -> record (the engine's columns, then each block's).
 * The engine only integrates, dispatches and records: what a sample does is the blocks' business.
 */
#include "sim/sim_internal.h"

#include "core/issues.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* ---- failures ---- */

/* The first non-finite entry of the state, by name, or NULL when all are finite. */
static const char *nonfinite_entry(const double *y)
{
    static const char *const names[CDPR_NY] = {
        "centre-of-mass x", "centre-of-mass y", "centre-of-mass z", "attitude quaternion w", "attitude quaternion x",
        "attitude quaternion y", "attitude quaternion z", "velocity x", "velocity y", "velocity z",
        "angular velocity x", "angular velocity y", "angular velocity z", "damper angle", "damper rate"};
    for (int k = 0; k < CDPR_NY; ++k)
        if (!isfinite(y[k])) return names[k];
    return NULL;
}

static cdpr_status fail(cdpr_sim *s, cdpr_status st, const char *what)
{
    snprintf(s->err, sizeof s->err, "t = %.6f s: %s", s->run.t, what);
    s->run.failed = 1;
    return st;
}

/* ---- phases ---- */

/* Integrates to t: exactly (never stepping past) in a sampled run, else with free steps and dense output. */
static cdpr_status integrate_to(cdpr_sim *s, double t)
{
    if (t <= s->run.t) return CDPR_OK;
    double *y = s->run.y;
    int flag = s->sampled ? cdpr_integrator_advance_to(s->integ, t, y) : cdpr_integrator_interpolate_to(s->integ, t, y);
    if (flag < 0) {
        char msg[160];
        snprintf(msg, sizeof msg, "the integrator failed (%s) before t = %.6f s", cdpr_integrator_flag_name(s->integ, flag), t);
        return fail(s, CDPR_ERR_SOLVER, msg);
    }
    s->run.t = t;
    const char *bad = nonfinite_entry(y);
    if (bad) {
        char msg[128];
        snprintf(msg, sizeof msg, "the platform's %s is not finite", bad);
        return fail(s, CDPR_ERR_NONFINITE, msg);
    }
    return CDPR_OK;
}

static void dispatch_samples(cdpr_sim *s)
{
    cdpr_sim_forget_stage(s); /* the blocks may set inputs */
    s->warn_period = s->sample_dt;
    for (int k = 0; k < s->n_blocks; ++k) {
        const cdpr_block *b = &s->blocks[s->sample_order[k]];
        if (b->ops->sample) b->ops->sample(b->self, s, s->run.t);
    }
}

void cdpr_sim_sample_now(cdpr_sim *s)
{
    cdpr_sim_evaluate_data(s);
    dispatch_samples(s);
}

/* One sample instant of a sampled run: hold the open-loop rest lengths, let the blocks sample when one
 * closes the loop, restart the integrator if an input jumped. */
static cdpr_status sample_phase(cdpr_sim *s)
{
    int n = s->model->n_cables, changed = 0;
    if (s->def.sampled_inputs) {
        cdpr_rest_table_eval(&s->table, s->run.t, s->l0_data, NULL);
        for (int i = 0; i < n; ++i) {
            if (s->l0_data[i] != s->held_l0[i]) changed = 1;
            s->held_l0[i] = s->l0_data[i];
        }
        if (changed) cdpr_sim_forget_stage(s);
    }
    if (s->closes_loop) {
        /* advance() adopted any caller's corrections before the first sample and every sample leaves
         * correction_in_force equal to the corrections, so it holds those before this sample */
        cdpr_sim_sample_now(s);
        for (int i = 0; i < n; ++i) {
            changed |= s->correction_in_force[i] != s->sig.correction[i];
            if (fabs(s->sig.correction[i]) > s->run.correction_max) s->run.correction_max = fabs(s->sig.correction[i]);
        }
    }
    s->run.stats.samples++;
    if (changed) {
        if (cdpr_integrator_reset(s->integ, s->run.t, s->run.y) != 0) return fail(s, CDPR_ERR_SOLVER, "integrator restart failed");
        s->run.stats.resets++;
    }
    memcpy(s->correction_in_force, s->sig.correction, sizeof(double) * (size_t)n);
    return CDPR_OK;
}

/* Corrections written outside a sample (by the caller through cdpr_sim_signals between two calls, or by a
 * block's start) are an input jump like a controller's: the integrator's carried stage, and with free steps
 * the step it took past the current time, were computed with the old ones, so it restarts at the current
 * state. */
static cdpr_status adopt_corrections(cdpr_sim *s)
{
    int n = s->model->n_cables, changed = 0;
    for (int i = 0; i < n; ++i) changed |= s->correction_in_force[i] != s->sig.correction[i];
    if (!changed) return CDPR_OK;
    memcpy(s->correction_in_force, s->sig.correction, sizeof(double) * (size_t)n);
    if (cdpr_integrator_reset(s->integ, s->run.t, s->run.y) != 0) return fail(s, CDPR_ERR_SOLVER, "integrator restart failed");
    s->run.stats.resets++;
    return CDPR_OK;
}

/* The instants of a run come from integer counters: sample k at k / f_s, row r at r / f_out, each one
 * correctly rounded division of the exact quotient. Two instants that are the same rational number are
 * therefore the same double (sample 16,384,000 at 1 kHz and row 1,638,400 at 100 Hz are both 16384.0), and
 * rounding is monotone, so comparing the doubles orders the instants exactly: no tolerance, no gap of an ulp
 * between a row and the sample that falls on it at any time of a run. (k * (1 / f_s) was not: it landed one
 * ulp after the row from t = 16,384 s on, where an ulp exceeds any fixed absorption, and the integrator was
 * asked for a step of one ulp.) */
static double sample_time(const cdpr_sim *s, long k) { return (double)k / s->def.sample_rate; }

static double row_time(const cdpr_sim *s, long r) { return (double)r / s->out.rate; }

static cdpr_status advance(cdpr_sim *s, double t_target)
{
    if (s->run.failed) return CDPR_ERR_SOLVER;
    cdpr_sim_forget_stage(s); /* the caller may have set inputs since the last call */
    cdpr_status st0 = adopt_corrections(s);
    if (st0 != CDPR_OK) return st0;
    if (!s->sampled) return integrate_to(s, t_target);
    for (;;) {
        double ts = sample_time(s, s->run.sample_index);
        if (ts > t_target) break; /* a sample at the target itself comes first */
        cdpr_status st = integrate_to(s, ts);
        if (st == CDPR_OK) st = sample_phase(s);
        if (st != CDPR_OK) return st;
        s->run.sample_index++;
    }
    return integrate_to(s, t_target);
}

/* The row at time t: the engine's columns, then each block's. s->data holds the plant at the state. */
static void record(cdpr_sim *s, double t, double *row)
{
    const cdpr_model *m = s->model;
    const cdpr_plant_work *w = s->data;
    cdpr_pose p = cdpr_plant_pose(m, s->run.y);
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(s->traj, t, &ts);
    int c = 0;
    row[c++] = t;
    row[c++] = p.p.x; row[c++] = p.p.y; row[c++] = p.p.z;
    row[c++] = p.rpy[0]; row[c++] = p.rpy[1]; row[c++] = p.rpy[2];
    row[c++] = ts.p.x; row[c++] = ts.p.y; row[c++] = ts.p.z;
    row[c++] = ts.rpy[0]; row[c++] = ts.rpy[1]; row[c++] = ts.rpy[2];
    row[c++] = p.p.x - ts.p.x; row[c++] = p.p.y - ts.p.y; row[c++] = p.p.z - ts.p.z;
    for (int k = 0; k < 3; ++k) row[c++] = cdpr_wrap_angle(p.rpy[k] - ts.rpy[k]);
    for (int i = 0; i < m->n_cables; ++i) {
        row[c++] = s->l0_data[i];
        row[c++] = s->l0_data[i] + w->stretch[i];
        row[c++] = w->tension[i];
    }
    for (int j = 0; j < m->n_towers; ++j) row[c++] = cdpr_v3_norm(w->tower_tip[j]);
    for (int b = 0; b < s->n_blocks; ++b) {
        const cdpr_block *bl = &s->blocks[b];
        if (bl->ops->record) bl->ops->record(bl->self, s, t, row + s->block_cols[b]);
    }
}

/* The first row not before the current time (rows the caller stepped past are skipped). */
static void skip_passed_rows(cdpr_sim *s)
{
    while (s->run.row_index < s->n_rows && row_time(s, s->run.row_index) < s->run.t) s->run.row_index++;
}

/* ---- the calls that drive a run ---- */

cdpr_status cdpr_sim_next_row(cdpr_sim *s, double *row)
{
    if (s->run.failed) return CDPR_ERR_SOLVER;
    skip_passed_rows(s);
    if (s->run.row_index >= s->n_rows) return CDPR_ERR_RANGE;
    double t = row_time(s, s->run.row_index);
    cdpr_status st = advance(s, t);
    if (st != CDPR_OK) return st;
    /* the inputs at the row's time */
    cdpr_sim_evaluate_data_at(s, t);
    if (!s->closes_loop) dispatch_samples(s); /* the blocks observe once per row */
    record(s, t, row);
    cdpr_sim_check_row(s, t, row);
    s->run.row_index++;
    if (s->run.row_index == s->n_rows) cdpr_sim_check_end(s);
    return CDPR_OK;
}

cdpr_status cdpr_sim_advance_to(cdpr_sim *s, double t)
{
    if (s->run.failed) return CDPR_ERR_SOLVER;
    if (!(t >= s->run.t) || !(t <= s->duration)) return CDPR_ERR_RANGE;
    cdpr_status st = advance(s, t);
    if (st != CDPR_OK) return st;
    cdpr_sim_evaluate_data(s);
    skip_passed_rows(s);
    return CDPR_OK;
}

cdpr_status cdpr_sim_step(cdpr_sim *s)
{
    if (s->run.failed) return CDPR_ERR_SOLVER;
    double t;
    if (s->sampled) {
        t = sample_time(s, s->run.sample_index);
    } else { /* the next instant of the sample grid after now, found by exact comparisons of grid instants */
        long k = (long)floor(s->run.t * s->def.sample_rate);
        if (k < 0) k = 0;
        while (k > 0 && sample_time(s, k - 1) > s->run.t) k--;
        while (sample_time(s, k) <= s->run.t) k++;
        t = sample_time(s, k);
    }
    if (t > s->duration) {
        if (s->run.t >= s->duration) return CDPR_ERR_RANGE;
        t = s->duration;
    }
    return cdpr_sim_advance_to(s, t);
}

cdpr_status cdpr_sim_set_state(cdpr_sim *s, const double *y)
{
    for (int k = 0; k < CDPR_NY; ++k)
        if (!isfinite(y[k])) return CDPR_ERR_INPUT;
    memcpy(s->run.y, y, sizeof s->run.y);
    cdpr_sim_forget_stage(s);
    memcpy(s->correction_in_force, s->sig.correction, sizeof(double) * (size_t)s->model->n_cables);
    if (cdpr_integrator_reset(s->integ, s->run.t, s->run.y) != 0) return fail(s, CDPR_ERR_SOLVER, "integrator restart failed");
    s->run.stats.resets++;
    s->run.failed = 0;
    cdpr_sim_evaluate_data(s);
    return CDPR_OK;
}

/* ---- reading a run ---- */

int cdpr_sim_columns(const cdpr_sim *s, const char *const **names)
{
    if (names) *names = s->names;
    return s->n_cols;
}

long cdpr_sim_row_count(const cdpr_sim *s) { return s->n_rows; }
double cdpr_sim_duration(const cdpr_sim *s) { return s->duration; }
double cdpr_sim_time(const cdpr_sim *s) { return s->run.t; }
const char *cdpr_sim_error(const cdpr_sim *s) { return s->err; }
const double *cdpr_sim_state(const cdpr_sim *s) { return s->run.y; }
cdpr_pose cdpr_sim_pose(const cdpr_sim *s) { return cdpr_plant_pose(s->model, s->run.y); }
const double *cdpr_sim_rest_lengths(const cdpr_sim *s) { return s->l0_data; }
const cdpr_plant_work *cdpr_sim_plant(const cdpr_sim *s) { return s->data; }
cdpr_signals *cdpr_sim_signals(cdpr_sim *s) { return &s->sig; }
const cdpr_signals *cdpr_sim_signals_const(const cdpr_sim *s) { return &s->sig; }
const cdpr_model *cdpr_sim_model(const cdpr_sim *s) { return s->model; }
const cdpr_model *cdpr_sim_nominal_model(const cdpr_sim *s) { return s->nominal; }
const cdpr_trajectory *cdpr_sim_trajectory(const cdpr_sim *s) { return s->traj; }
const cdpr_sim_def *cdpr_sim_get_def(const cdpr_sim *s) { return &s->def; }
const cdpr_output_def *cdpr_sim_get_output_def(const cdpr_sim *s) { return &s->out; }
double cdpr_sim_sample_period(const cdpr_sim *s) { return s->sample_dt; }
int cdpr_sim_closes_loop(const cdpr_sim *s) { return s->closes_loop; }
cdpr_method cdpr_sim_method(const cdpr_sim *s) { return s->method; }
double cdpr_sim_estimator_sensitivity(const cdpr_sim *s) { return s->sig.sensitivity; }

int cdpr_sim_block_count(const cdpr_sim *s) { return s->n_blocks; }

const cdpr_block *cdpr_sim_block(const cdpr_sim *s, int k) { return k >= 0 && k < s->n_blocks ? &s->blocks[k] : NULL; }

int cdpr_sim_block_column(const cdpr_sim *s, int k) { return k >= 0 && k < s->n_blocks ? s->block_cols[k] : -1; }

void cdpr_sim_external_load(const cdpr_sim *s, double t, const double *y, cdpr_plant_inputs *in)
{
    memset(in, 0, sizeof *in);
    for (int k = 0; k < s->n_loads; ++k) {
        const cdpr_block *b = &s->blocks[s->loads[k]];
        b->ops->load(b->self, s, t, y, in);
    }
}

cdpr_sim_stats cdpr_sim_get_stats(const cdpr_sim *s)
{
    cdpr_sim_stats st = s->run.stats;
    st.t = s->run.t;
    cdpr_integrator_stats(s->integ, &st.steps, &st.rhs_evals, &st.error_test_fails);
    st.tower_failures = s->work->tower_failures + s->data->tower_failures;
    return st;
}

void cdpr_sim_commanded_rest_lengths(const cdpr_sim *s, double t, double *l0, double *l0_rate)
{
    cdpr_rest_table_eval(&s->table, t, l0, l0_rate);
}

/* ---- warnings ---- */

void cdpr_warning_list_add(cdpr_warning *list, int *n, int max, long *dropped, double t, double period, long count,
                           const char *code, int cable, int tower, double value, const char *fmt, va_list ap)
{
    for (int k = 0; k < *n; ++k) {
        cdpr_warning *w = &list[k];
        if (w->cable == cable && w->tower == tower && strncmp(w->code, code, sizeof w->code - 1) == 0) {
            w->count += count;
            w->duration += period;
            if (t > w->last_t) w->last_t = t;
            if (t < w->first_t) w->first_t = t;
            if (isfinite(value) && !(fabs(w->extreme) >= fabs(value))) w->extreme = value;
            return;
        }
    }
    if (*n >= max) {
        ++*dropped;
        return;
    }
    cdpr_warning *w = &list[(*n)++];
    snprintf(w->code, sizeof w->code, "%s", code);
    w->cable = cable;
    w->tower = tower;
    w->first_t = w->last_t = t;
    w->count = count;
    w->duration = period;
    w->extreme = isfinite(value) ? value : (double)NAN;
    cdpr_format_message_v(w->message, sizeof w->message, fmt, ap);
}

void cdpr_sim_warn_v(cdpr_sim *s, double t, double period, long count, const char *code, int cable, int tower,
                     double value, const char *fmt, va_list ap)
{
    sim_run *r = &s->run;
    cdpr_warning_list_add(r->warnings, &r->n_warnings, CDPR_SIM_MAX_WARNINGS, &r->warnings_dropped, t, period, count,
                          code, cable, tower, value, fmt, ap);
}

void cdpr_sim_warn(cdpr_sim *s, const char *code, int cable, int tower, double value, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cdpr_sim_warn_v(s, s->run.t, s->warn_period, 1, code, cable, tower, value, fmt, ap);
    va_end(ap);
}

int cdpr_sim_warning_count(const cdpr_sim *s) { return s->run.n_warnings; }

const cdpr_warning *cdpr_sim_warning(const cdpr_sim *s, int k)
{
    return k >= 0 && k < s->run.n_warnings ? &s->run.warnings[k] : NULL;
}

long cdpr_sim_warnings_dropped(const cdpr_sim *s) { return s->run.warnings_dropped; }

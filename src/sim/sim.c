/* sim.c — the simulation engine: set-up, the sampled-data loop, and output rows.
 *
 * One output interval is a short list of phases:
 *   for each sample instant up to the output time:  integrate -> sample (sense, estimate, control)
 *   integrate to the output time -> record
 * The right-hand side evaluates the commanded inputs at t and calls the plant.
 */
#include "sim/sim_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/statics.h"
#include "sim/sim_loop.h"

/* ---- inputs in force at time t (called from the right-hand side: no allocation) ---- */

void cdpr_sim_inputs_at(cdpr_sim *s, double t, cdpr_plant_inputs *in)
{
    int n = s->model->n_cables;
    if (s->def.sampled_inputs) {
        for (int i = 0; i < n; ++i) {
            s->l0_now[i] = s->held_l0[i] + s->correction[i];
            s->l0_rate_now[i] = 0.0;
        }
    } else {
        cdpr_rest_table_eval(&s->table, t, s->l0_now, s->l0_rate_now);
        for (int i = 0; i < n; ++i) s->l0_now[i] += s->correction[i];
    }
    in->rest_length = s->l0_now;
    in->rest_length_rate = s->l0_rate_now;
    in->force = cdpr_v3(0, 0, 0);
    in->moment = cdpr_v3(0, 0, 0);
    in->wind_velocity = cdpr_v3(0, 0, 0);
    in->cable_drag = 0.0;
    in->air_density = 0.0;
}

/* The wind's wrench at t, its moment moved from the platform origin to the centre of mass. */
static void wind_load(const cdpr_sim *s, double t, const double *y, cdpr_plant_inputs *in)
{
    if (!s->wind) return;
    cdpr_vec3 F, M;
    cdpr_wind_eval(s->wind, t, &F, &M);
    in->force = cdpr_v3_add(in->force, F);
    in->moment = cdpr_v3_add(in->moment, cdpr_plant_moment_about_com(s->model, y, F, M));
    const cdpr_wind_def *wd = cdpr_wind_get_def(s->wind);
    if (wd->cable_drag_coefficient > 0.0) {
        in->wind_velocity = cdpr_wind_velocity(s->wind, t);
        in->cable_drag = wd->cable_drag_coefficient;
        in->air_density = wd->air_density;
    }
}

static int sim_rhs(double t, const double *y, double *ydot, void *user)
{
    cdpr_sim *s = user;
    cdpr_plant_inputs in;
    cdpr_sim_inputs_at(s, t, &in);
    wind_load(s, t, y, &in);
    return cdpr_plant_rhs(s->model, s->work, &in, y, ydot);
}

/* ---- set-up ---- */

static void issue(cdpr_issue_fn fn, void *user, const char *path, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static void issue(cdpr_issue_fn fn, void *user, const char *path, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (fn) fn(user, path, msg);
}

static int build_columns(cdpr_sim *s)
{
    static const char *const base[] = {"t", "x", "y", "z", "roll", "pitch", "yaw", "x_ref", "y_ref", "z_ref",
                                       "roll_ref", "pitch_ref", "yaw_ref", "ex", "ey", "ez", "eroll", "epitch", "eyaw"};
    int nb = (int)(sizeof base / sizeof base[0]);
    int n = s->model->n_cables, nt = s->model->n_towers;
    int n_loop = cdpr_sim_loop_columns(s, NULL, 0);
    s->n_cols = nb + 3 * n + nt + n_loop;
    s->names = calloc((size_t)s->n_cols, sizeof *s->names);
    s->names_buf = calloc((size_t)s->n_cols, 32);
    if (!s->names || !s->names_buf) return -1;
    int c = 0;
    for (int k = 0; k < nb; ++k) s->names[c++] = base[k];
    for (int i = 0; i < n; ++i) {
        static const char *const what[] = {"rest_length", "length", "tension"};
        for (int k = 0; k < 3; ++k) {
            char *p = s->names_buf + 32 * c;
            snprintf(p, 32, "cable%d_%s", i + 1, what[k]);
            s->names[c++] = p;
        }
    }
    for (int j = 0; j < nt; ++j) {
        char *p = s->names_buf + 32 * c;
        snprintf(p, 32, "tower%d_deflection", j + 1);
        s->names[c++] = p;
    }
    cdpr_sim_loop_columns(s, s->names_buf, c);
    for (int k = 0; k < n_loop; ++k, ++c) s->names[c] = s->names_buf + 32 * c;
    return 0;
}

static int check_footprint(const cdpr_sim *s, cdpr_issue_fn fn, void *user)
{
    const cdpr_model *m = s->model;
    if (m->n_towers < 3) return 0;
    /* convex hull of the tower feet (gift wrapping), then a point-in-polygon test at each table node */
    int nt = m->n_towers, *hull = malloc(sizeof(int) * (size_t)(nt + 1)), nh = 0;
    if (!hull) return 1;
    int start = 0;
    for (int j = 1; j < nt; ++j) {
        cdpr_vec3 a = m->towers[j].def.base, b = m->towers[start].def.base;
        if (a.x < b.x || (a.x == b.x && a.y < b.y)) start = j;
    }
    int cur = start;
    do {
        hull[nh++] = cur;
        int next = (cur + 1) % nt;
        for (int j = 0; j < nt; ++j) {
            cdpr_vec3 o = m->towers[cur].def.base, a = m->towers[next].def.base, b = m->towers[j].def.base;
            double cr = (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
            if (cr < 0) next = j;
        }
        cur = next;
    } while (cur != start && nh <= nt);
    int bad = 0;
    for (int k = 0; k < s->table.n_nodes && !bad; ++k) {
        double t = k * s->table.dt;
        cdpr_traj_sample ts;
        cdpr_trajectory_eval(s->traj, t, &ts);
        for (int h = 0; h < nh; ++h) {
            cdpr_vec3 o = m->towers[hull[h]].def.base, a = m->towers[hull[(h + 1) % nh]].def.base;
            double cr = (a.x - o.x) * (ts.p.y - o.y) - (a.y - o.y) * (ts.p.x - o.x);
            if (cr <= 0) {
                issue(fn, user, "trajectory", "the target (%.3f, %.3f, %.3f) m at t = %.3f s lies outside the towers' footprint",
                      ts.p.x, ts.p.y, ts.p.z, t);
                bad = 1;
                break;
            }
        }
    }
    free(hull);
    return bad;
}

static int initial_state(cdpr_sim *s, cdpr_issue_fn fn, void *user)
{
    const cdpr_model *m = s->model;
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(s->traj, 0.0, &ts);
    if (s->def.initial_state_given) {
        const double *p = s->def.initial_pose, *v = s->def.initial_twist;
        cdpr_pose pose = {cdpr_v3(p[0], p[1], p[2]), {p[3], p[4], p[5]}};
        cdpr_plant_state_from_pose(m, pose, cdpr_v3(v[0], v[1], v[2]), cdpr_v3(v[3], v[4], v[5]), s->y);
        return 0;
    }
    cdpr_plant_inputs in;
    cdpr_sim_inputs_at(s, 0.0, &in);
    cdpr_pose guess = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}}, eq;
    /* the wind's wrench at t = 0 is part of the starting equilibrium (evaluated at the target attitude) */
    double yt[CDPR_NY];
    cdpr_plant_state_from_pose(m, guess, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), yt);
    wind_load(s, 0.0, yt, &in);
    double res = 0.0;
    cdpr_status st = cdpr_static_equilibrium(m, s->work, in.rest_length, in.force, in.moment, guess, &eq, &res);
    s->stats.init_residual = res;
    double off = cdpr_v3_norm(cdpr_v3_sub(eq.p, ts.p));
    if (st != CDPR_OK || off > 1.0) {
        issue(fn, user, "simulation.rest_lengths",
              "the cables cannot hold the platform at the start: no static equilibrium near the target "
              "(residual %.3g of the weight, %.3f m away)", res, off);
        return 1;
    }
    cdpr_plant_state_from_pose(m, eq, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), s->y);
    /* tension limits at the start */
    cdpr_plant_forces(m, s->work, &in, s->y);
    int bad = 0;
    for (int i = 0; i < m->n_cables; ++i) {
        double fmax = m->cables[i].def.f_max;
        if (fmax > 0 && s->work->tension[i] > fmax) {
            char path[64];
            snprintf(path, sizeof path, "robot.cables[%d].force_max", i + 1);
            issue(fn, user, path, "cable %d carries %.1f N at the start, above its limit %.1f N", i + 1, s->work->tension[i], fmax);
            bad = 1;
        }
    }
    return bad;
}

cdpr_status cdpr_sim_create(const cdpr_model *model, const cdpr_trajectory *traj, const cdpr_sim_def *def,
                            const cdpr_output_def *out, cdpr_sim **sim_out, cdpr_issue_fn fn, void *user)
{
    return cdpr_sim_create_with(model, traj, def, out, NULL, sim_out, fn, user);
}

static int create_wind(cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_issue_fn fn, void *user)
{
    if (!mods || !mods->wind || !mods->wind->enabled) return 0;
    cdpr_wind_def wd = *mods->wind;
    if (wd.duration < s->duration + 1.0) wd.duration = s->duration + 1.0; /* no repetition within the run */
    char err[256] = "";
    if (cdpr_wind_create(&wd, &s->wind, err, sizeof err) != CDPR_OK) return cdpr_sim_module_error(fn, user, "wind", err);
    return 0;
}

cdpr_status cdpr_sim_create_with(const cdpr_model *model, const cdpr_trajectory *traj, const cdpr_sim_def *def,
                                 const cdpr_output_def *out, const cdpr_sim_modules *mods, cdpr_sim **sim_out,
                                 cdpr_issue_fn fn, void *user)
{
    *sim_out = NULL;
    if (cdpr_sim_def_validate(def, "simulation", fn, user) > 0) return CDPR_ERR_INPUT;
    if (!(out->rate > 0.0) || !(out->rate <= 1e6)) {
        issue(fn, user, "output.rate", "must be a positive rate in Hz, at most 1e6");
        return CDPR_ERR_INPUT;
    }
    cdpr_sim *s = calloc(1, sizeof *s);
    if (!s) return CDPR_ERR_NOMEM;
    s->model = model;
    s->traj = traj;
    s->def = *def;
    s->out = *out;
    s->duration = def->duration > 0.0 ? def->duration : cdpr_trajectory_duration(traj);
    int n = model->n_cables;
    s->correction = calloc((size_t)n, sizeof(double));
    s->held_l0 = calloc((size_t)n, sizeof(double));
    s->l0_now = calloc((size_t)n, sizeof(double));
    s->l0_rate_now = calloc((size_t)n, sizeof(double));
    s->work = cdpr_plant_work_create(model);
    if (!s->correction || !s->held_l0 || !s->l0_now || !s->l0_rate_now || !s->work || build_columns(s) != 0) {
        cdpr_sim_destroy(s);
        return CDPR_ERR_NOMEM;
    }
    cdpr_status st = cdpr_rest_table_build(&s->table, model, traj, def, s->duration, fn, user);
    if (st != CDPR_OK || check_footprint(s, fn, user)) {
        cdpr_sim_destroy(s);
        return st == CDPR_ERR_NOMEM ? st : CDPR_ERR_INPUT;
    }
    cdpr_rest_table_eval(&s->table, 0.0, s->held_l0, s->l0_rate_now);
    if (create_wind(s, mods, fn, user) || initial_state(s, fn, user) || cdpr_sim_loop_create(s, mods, fn, user)) {
        cdpr_sim_destroy(s);
        return CDPR_ERR_INPUT;
    }
    /* the first sample is at t = 0: the controller acts from the start */
    if (s->loop && s->loop->control) cdpr_sim_loop_sample(s, 0.0, 0);
    cdpr_integrator_opts o = {def->method, def->rtol, def->atol, def->initial_step, def->max_step};
    char err[256] = "";
    s->integ = cdpr_integrator_create(&o, CDPR_NY, 0.0, s->y, sim_rhs, s, err, sizeof err);
    if (!s->integ) {
        issue(fn, user, "simulation.method", "%s", err);
        cdpr_sim_destroy(s);
        return CDPR_ERR_SOLVER;
    }
    s->n_rows = (long)floor(s->duration * out->rate + 1e-9) + 1;
    s->sampled = def->sampled_inputs || (s->loop && s->loop->control);
    s->sample_index = 1;
    *sim_out = s;
    return CDPR_OK;
}

void cdpr_sim_destroy(cdpr_sim *s)
{
    if (!s) return;
    cdpr_integrator_destroy(s->integ);
    cdpr_wind_destroy(s->wind);
    free(s->loop);
    cdpr_rest_table_free(&s->table);
    cdpr_plant_work_destroy(s->work);
    free(s->correction);
    free(s->held_l0);
    free(s->l0_now);
    free(s->l0_rate_now);
    free(s->names);
    free(s->names_buf);
    free(s);
}

/* ---- the loop ---- */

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
    snprintf(s->err, sizeof s->err, "t = %.6f s: %s", s->t, what);
    return st;
}

static cdpr_status integrate_to(cdpr_sim *s, double t, int exact)
{
    if (t <= s->t) return CDPR_OK;
    int flag = exact ? cdpr_integrator_advance_to(s->integ, t, s->y) : cdpr_integrator_interpolate_to(s->integ, t, s->y);
    if (flag < 0) {
        char msg[160];
        snprintf(msg, sizeof msg, "the integrator failed (%s) before t = %.6f s", cdpr_integrator_flag_name(s->integ, flag), t);
        return fail(s, CDPR_ERR_SOLVER, msg);
    }
    s->t = t;
    const char *bad = nonfinite_entry(s->y);
    if (bad) {
        char msg[128];
        snprintf(msg, sizeof msg, "the platform's %s is not finite", bad);
        return fail(s, CDPR_ERR_NONFINITE, msg);
    }
    return CDPR_OK;
}

/* sense -> estimate -> control at a sample instant; restarts the integrator if an input jumped */
static cdpr_status sample_phase(cdpr_sim *s, double t)
{
    int n = s->model->n_cables, changed = 0;
    if (s->def.sampled_inputs) {
        cdpr_rest_table_eval(&s->table, t, s->l0_now, NULL);
        for (int i = 0; i < n; ++i) {
            if (s->l0_now[i] != s->held_l0[i]) changed = 1;
            s->held_l0[i] = s->l0_now[i];
        }
    }
    if (s->loop && s->loop->control) {
        int n_c = s->model->n_cables;
        double before[CDPR_CTRL_MAX_CABLES];
        memcpy(before, s->correction, sizeof(double) * (size_t)n_c);
        cdpr_sim_loop_sample(s, t, 0);
        for (int i = 0; i < n_c; ++i) changed |= before[i] != s->correction[i];
    }
    s->stats.samples++;
    if (changed) {
        if (cdpr_integrator_reset(s->integ, t, s->y) != 0) return fail(s, CDPR_ERR_SOLVER, "integrator restart failed");
        s->stats.resets++;
    }
    return CDPR_OK;
}

static cdpr_status advance(cdpr_sim *s, double t_target)
{
    if (!s->sampled) return integrate_to(s, t_target, 0);
    double dt = 1.0 / s->def.sample_rate;
    for (;;) {
        double ts = (double)s->sample_index * dt;
        if (ts > t_target + 1e-9 * dt) break;
        cdpr_status st = integrate_to(s, ts, 1);
        if (st != CDPR_OK) return st;
        st = sample_phase(s, ts);
        if (st != CDPR_OK) return st;
        s->sample_index++;
    }
    return integrate_to(s, t_target, 1);
}

static void record(cdpr_sim *s, double t, double *row)
{
    const cdpr_model *m = s->model;
    cdpr_plant_inputs in;
    cdpr_sim_inputs_at(s, t, &in);
    cdpr_plant_forces(m, s->work, &in, s->y);
    cdpr_pose p = cdpr_plant_pose(m, s->y);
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
        row[c++] = in.rest_length[i];
        row[c++] = in.rest_length[i] + s->work->stretch[i];
        row[c++] = s->work->tension[i];
    }
    for (int j = 0; j < m->n_towers; ++j) row[c++] = cdpr_v3_norm(s->work->tower_tip[j]);
    cdpr_sim_loop_record(s, t, row + c);
    s->stats.tower_failures = s->work->tower_failures;
}

cdpr_status cdpr_sim_next_row(cdpr_sim *s, double *row)
{
    if (s->row_index >= s->n_rows) return CDPR_ERR_RANGE;
    double t = (double)s->row_index / s->out.rate;
    if (s->row_index > 0) {
        cdpr_status st = advance(s, t);
        if (st != CDPR_OK) return st;
    }
    record(s, t, row);
    s->row_index++;
    return CDPR_OK;
}

int cdpr_sim_columns(const cdpr_sim *s, const char *const **names)
{
    if (names) *names = s->names;
    return s->n_cols;
}

long cdpr_sim_row_count(const cdpr_sim *s) { return s->n_rows; }
double cdpr_sim_estimator_sensitivity(const cdpr_sim *s) { return s->loop ? s->loop->sensitivity : (double)NAN; }
double cdpr_sim_duration(const cdpr_sim *s) { return s->duration; }
const char *cdpr_sim_error(const cdpr_sim *s) { return s->err; }
const double *cdpr_sim_state(const cdpr_sim *s) { return s->y; }
const double *cdpr_sim_rest_lengths(const cdpr_sim *s) { return s->l0_now; }

cdpr_sim_stats cdpr_sim_get_stats(const cdpr_sim *s)
{
    cdpr_sim_stats st = s->stats;
    st.t = s->t;
    cdpr_integrator_stats(s->integ, &st.steps, &st.rhs_evals, &st.error_test_fails);
    return st;
}

void cdpr_sim_commanded_rest_lengths(const cdpr_sim *s, double t, double *l0, double *l0_rate)
{
    cdpr_rest_table_eval(&s->table, t, l0, l0_rate);
}

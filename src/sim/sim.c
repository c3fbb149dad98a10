/* sim.c — setting a simulation up: the rest-length table, the blocks, the columns, the initial
 * equilibrium, the integrator, and the snapshot cdpr_sim_reset returns to. The loop is in engine.c,
 * the state's layout in state.c, the built-in blocks in sim_blocks.c. */
#include "sim/sim_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/statics.h"
#include "core/issues.h"

/* ---- inputs in force (called from the right-hand side: no allocation) ---- */

void cdpr_sim_fill_inputs(const cdpr_sim *s, double t, const double *y, double *l0, double *l0_rate,
                          cdpr_plant_inputs *in)
{
    int n = s->model->n_cables;
    const double *corr = s->sig.correction;
    if (s->def.sampled_inputs) {
        for (int i = 0; i < n; ++i) {
            l0[i] = s->held_l0[i] + corr[i];
            l0_rate[i] = 0.0;
        }
    } else {
        cdpr_rest_table_eval(&s->table, t, l0, l0_rate);
        for (int i = 0; i < n; ++i) l0[i] += corr[i];
    }
    in->rest_length = l0;
    in->rest_length_rate = l0_rate;
    in->force = in->moment = in->wind_velocity = cdpr_v3(0, 0, 0);
    in->cable_drag = in->air_density = 0.0;
    for (int k = 0; k < s->n_loads; ++k) {
        const cdpr_block *b = &s->blocks[s->loads[k]];
        b->ops->load(b->self, s, t, y, in);
    }
}

#define SWAP(type, a, b) do { type tmp_ = (a); (a) = (b); (b) = tmp_; } while (0)

void cdpr_sim_evaluate_data_at(cdpr_sim *s, double t)
{
    if (s->stage_valid && t == s->stage_t && memcmp(s->stage_y, s->run.y, sizeof s->stage_y) == 0) {
        /* the integrator's last stage (in a sampled run, the first-same-as-last stage at the sample instant)
         * is this evaluation: trade the work areas instead of repeating it */
        SWAP(cdpr_plant_work *, s->work, s->data);
        SWAP(double *, s->l0_rhs, s->l0_data);
        SWAP(double *, s->l0_rate_rhs, s->l0_rate_data);
        s->stage_valid = 0;
        return;
    }
    cdpr_plant_inputs in;
    cdpr_sim_fill_inputs(s, t, s->run.y, s->l0_data, s->l0_rate_data, &in);
    cdpr_plant_forces(s->model, s->data, &in, s->run.y);
}

void cdpr_sim_evaluate_data(cdpr_sim *s) { cdpr_sim_evaluate_data_at(s, s->run.t); }

static int sim_rhs(double t, const double *y, double *ydot, void *user)
{
    cdpr_sim *s = user;
    cdpr_plant_inputs in;
    cdpr_sim_fill_inputs(s, t, y, s->l0_rhs, s->l0_rate_rhs, &in);
    int rc = cdpr_plant_rhs(s->model, s->work, &in, y, ydot);
    s->stage_valid = rc == 0 && s->stage_reuse;
    if (s->stage_valid) {
        s->stage_t = t;
        memcpy(s->stage_y, y, sizeof s->stage_y);
    }
    return rc;
}

/* ---- set-up checks ---- */

/* The convex hull of the tower feet in plan (gift wrapping), counter-clockwise, into s->hull. */
static int build_hull(cdpr_sim *s)
{
    const cdpr_model *m = s->model;
    for (int i = 0; i < m->n_cables; ++i)
        if (i == 0 || m->cables[i].proximal.z > s->anchor_top) s->anchor_top = m->cables[i].proximal.z;
    if (m->n_towers < 3) return 0;
    int nt = m->n_towers, nh = 0;
    s->hull = malloc(sizeof(int) * (size_t)(nt + 1));
    if (!s->hull) return -1;
    int start = 0;
    for (int j = 1; j < nt; ++j) {
        cdpr_vec3 a = m->towers[j].def.base, b = m->towers[start].def.base;
        if (a.x < b.x || (a.x == b.x && a.y < b.y)) start = j;
    }
    int cur = start;
    do {
        s->hull[nh++] = cur;
        int next = (cur + 1) % nt;
        for (int j = 0; j < nt; ++j) {
            cdpr_vec3 o = m->towers[cur].def.base, a = m->towers[next].def.base, b = m->towers[j].def.base;
            double cr = (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
            if (cr < 0) next = j;
        }
        cur = next;
    } while (cur != start && nh <= nt);
    s->n_hull = nh;
    return 0;
}

int cdpr_sim_inside_footprint(const cdpr_sim *s, double x, double y)
{
    if (s->model->n_towers < 3) return 1;
    const cdpr_model *m = s->model;
    for (int h = 0; h < s->n_hull; ++h) {
        cdpr_vec3 o = m->towers[s->hull[h]].def.base, a = m->towers[s->hull[(h + 1) % s->n_hull]].def.base;
        double cr = (a.x - o.x) * (y - o.y) - (a.y - o.y) * (x - o.x);
        if (!(cr > 0)) return 0;
    }
    return 1;
}

static int check_footprint(const cdpr_sim *s, cdpr_issue_sink *sink)
{
    for (long k = 0; k < s->table.n_nodes; ++k) {
        double t = (double)k * s->table.dt;
        cdpr_traj_sample ts;
        cdpr_trajectory_eval(s->traj, t, &ts);
        if (!cdpr_sim_inside_footprint(s, ts.p.x, ts.p.y)) {
            cdpr_issue_report(sink, "trajectory",
                              "the target (%.3f, %.3f, %.3f) m at t = %.3f s lies outside the towers' footprint",
                              ts.p.x, ts.p.y, ts.p.z, t);
            return 1;
        }
    }
    return 0;
}

/* Static equilibrium under the rest lengths at t = 0 (every block's load included, at the target
 * attitude), or the given initial state; the tension limits at the start. */
static int initial_state(cdpr_sim *s, cdpr_issue_sink *sink)
{
    const cdpr_model *m = s->model;
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(s->traj, 0.0, &ts);
    double *y = s->run.y;
    if (s->def.initial_state_given) {
        const double *p = s->def.initial_pose, *v = s->def.initial_twist;
        cdpr_pose pose = {cdpr_v3(p[0], p[1], p[2]), {p[3], p[4], p[5]}};
        cdpr_plant_state_from_pose(m, pose, cdpr_v3(v[0], v[1], v[2]), cdpr_v3(v[3], v[4], v[5]), y);
        return 0;
    }
    cdpr_pose guess = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}}, eq;
    double yt[CDPR_NY];
    cdpr_plant_state_from_pose(m, guess, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), yt);
    cdpr_plant_inputs in;
    cdpr_sim_fill_inputs(s, 0.0, yt, s->l0_data, s->l0_rate_data, &in);
    for (int i = 0; i < m->n_cables; ++i)
        if (!(in.rest_length[i] > 0.0 && in.rest_length[i] < HUGE_VAL)) {
            /* eq. 4 has no law there (k = E S / l0); e.g. a cable so soft that no stretch carries its
             * pre-tension */
            cdpr_issue_report(sink, "simulation.rest_lengths",
                              "the cables cannot hold the platform at the start: cable %d's rest length there is not a "
                              "positive length", i + 1);
            return 1;
        }
    double res = 0.0;
    cdpr_status st = cdpr_static_equilibrium(m, s->data, in.rest_length, in.force, in.moment, guess, &eq, &res);
    s->run.stats.init_residual = res;
    double off = cdpr_v3_norm(cdpr_v3_sub(eq.p, ts.p));
    if (st != CDPR_OK || off > 1.0) {
        cdpr_issue_report(sink, "simulation.rest_lengths",
                          "the cables cannot hold the platform at the start: no static equilibrium near the target "
                          "(residual %.3g of the weight, %.3f m away)", res, off);
        return 1;
    }
    cdpr_plant_state_from_pose(m, eq, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_forces(m, s->data, &in, y);
    int bad = 0;
    for (int i = 0; i < m->n_cables; ++i) {
        double fmax = m->cables[i].def.f_max;
        if (fmax > 0 && s->data->tension[i] > fmax) {
            char path[64];
            snprintf(path, sizeof path, "robot.cables[%d].force_max", i + 1);
            cdpr_issue_report(sink, path, "cable %d carries %.1f N at the start, above its limit %.1f N", i + 1,
                              s->data->tension[i], fmax);
            bad = 1;
        }
    }
    return bad;
}

/* ---- columns: the engine's, then each block's in the order given ---- */

static int build_columns(cdpr_sim *s)
{
    static const char *const base[] = {"t", "x", "y", "z", "roll", "pitch", "yaw", "x_ref", "y_ref", "z_ref",
                                       "roll_ref", "pitch_ref", "yaw_ref", "ex", "ey", "ez", "eroll", "epitch", "eyaw"};
    static const char *const per_cable[] = {"rest_length", "length", "tension"};
    int nb = (int)(sizeof base / sizeof base[0]), n = s->model->n_cables, nt = s->model->n_towers;
    int total = nb + 3 * n + nt;
    s->block_cols = calloc((size_t)(s->n_blocks > 0 ? s->n_blocks : 1), sizeof *s->block_cols);
    if (!s->block_cols) return -1;
    for (int b = 0; b < s->n_blocks; ++b) {
        s->block_cols[b] = total;
        const cdpr_block *bl = &s->blocks[b];
        if (bl->ops->columns) total += bl->ops->columns(bl->self, s, NULL);
    }
    s->n_cols = total;
    s->names = calloc((size_t)total, sizeof *s->names);
    s->names_buf = calloc((size_t)total, sizeof *s->names_buf);
    if (!s->names || !s->names_buf) return -1;
    int c = 0;
    for (int k = 0; k < nb; ++k) snprintf(s->names_buf[c++], CDPR_COLUMN_NAME_MAX, "%s", base[k]);
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) snprintf(s->names_buf[c++], CDPR_COLUMN_NAME_MAX, "cable%d_%s", i + 1, per_cable[k]);
    for (int j = 0; j < nt; ++j) snprintf(s->names_buf[c++], CDPR_COLUMN_NAME_MAX, "tower%d_deflection", j + 1);
    for (int b = 0; b < s->n_blocks; ++b) {
        const cdpr_block *bl = &s->blocks[b];
        if (bl->ops->columns) bl->ops->columns(bl->self, s, s->names_buf + s->block_cols[b]);
    }
    for (int k = 0; k < total; ++k) s->names[k] = s->names_buf[k];
    return 0;
}

/* ---- blocks ---- */

static int user_closes_loop(const cdpr_sim_modules *mods)
{
    if (!mods) return 0;
    for (int b = 0; b < mods->n_blocks; ++b)
        if (mods->blocks[b].ops && mods->blocks[b].ops->closes_loop) return 1;
    return 0;
}

/* Built-in blocks, then the user's; a stable sort by stage gives the order of a sample. */
static int create_blocks(cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_issue_sink *sink)
{
    enum { BUILTIN_MAX = 8 };
    int n_user = mods ? mods->n_blocks : 0;
    for (int b = 0; b < n_user; ++b)
        if (!mods->blocks[b].ops) {
            cdpr_issue_report(sink, "blocks", "block %d has no operations", b + 1);
            return 1;
        }
    s->blocks = calloc((size_t)(BUILTIN_MAX + n_user), sizeof *s->blocks);
    if (!s->blocks) return 1;
    int nb = cdpr_sim_builtin_blocks(s, mods, s->blocks, BUILTIN_MAX, sink->fn, sink->user);
    if (nb < 0) return 1;
    s->n_blocks = nb;
    for (int b = 0; b < n_user; ++b) s->blocks[s->n_blocks++] = mods->blocks[b];
    s->sample_order = calloc((size_t)(s->n_blocks > 0 ? s->n_blocks : 1), sizeof *s->sample_order);
    s->loads = calloc((size_t)(s->n_blocks > 0 ? s->n_blocks : 1), sizeof *s->loads);
    if (!s->sample_order || !s->loads) return 1;
    for (int b = 0; b < s->n_blocks; ++b)
        if (s->blocks[b].ops->load) s->loads[s->n_loads++] = b;
    int k = 0;
    for (int stage = CDPR_STAGE_SENSE; stage <= CDPR_STAGE_OBSERVE; ++stage)
        for (int b = 0; b < s->n_blocks; ++b)
            if ((int)s->blocks[b].ops->stage == stage) s->sample_order[k++] = b;
    for (int b = 0; b < s->n_blocks; ++b) /* a stage out of range runs last */
        if ((int)s->blocks[b].ops->stage < CDPR_STAGE_SENSE || (int)s->blocks[b].ops->stage > CDPR_STAGE_OBSERVE)
            s->sample_order[k++] = b;
    return 0;
}

static int start_blocks(cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_issue_sink *sink)
{
    int n_user = mods ? mods->n_blocks : 0;
    for (int b = s->n_blocks - n_user; b < s->n_blocks; ++b) {
        const cdpr_block *bl = &s->blocks[b];
        if (bl->ops->start && bl->ops->start(bl->self, s, s->sample_dt) != 0) {
            cdpr_issue_report(sink, "blocks", "block '%s' could not start", bl->ops->name ? bl->ops->name : "?");
            return 1;
        }
    }
    return 0;
}

/* ---- create / destroy ---- */

/* Rows at r / rate for r = 0, 1, ... while r / rate <= duration (the engine's instants: exact comparisons of
 * correctly rounded quotients, so a duration of 265 at 100 Hz has its row at exactly 265). */
static long row_count(double duration, double rate)
{
    long r = (long)floor(duration * rate);
    if (r < 0) r = 0;
    while (r > 0 && (double)r / rate > duration) r--;
    while ((double)(r + 1) / rate <= duration) r++;
    return r + 1;
}

cdpr_status cdpr_sim_create(const cdpr_model *model, const cdpr_trajectory *traj, const cdpr_sim_def *def,
                            const cdpr_output_def *out, cdpr_sim **sim_out, cdpr_issue_fn fn, void *user)
{
    return cdpr_sim_create_with(model, traj, def, out, NULL, sim_out, fn, user);
}

static cdpr_status allocate(cdpr_sim *s)
{
    size_t n = (size_t)s->model->n_cables;
    s->sig.correction = calloc(n, sizeof(double));
    s->held_l0 = calloc(n, sizeof(double));
    s->l0_rhs = calloc(n, sizeof(double));
    s->l0_rate_rhs = calloc(n, sizeof(double));
    s->l0_data = calloc(n, sizeof(double));
    s->l0_rate_data = calloc(n, sizeof(double));
    s->correction_in_force = calloc(n, sizeof(double));
    s->work = cdpr_plant_work_create(s->model);
    s->data = cdpr_plant_work_create(s->model);
    if (!s->sig.correction || !s->held_l0 || !s->l0_rhs || !s->l0_rate_rhs || !s->l0_data || !s->l0_rate_data || !s->correction_in_force ||
        !s->work || !s->data)
        return CDPR_ERR_NOMEM;
    s->sig.n_cables = s->model->n_cables;
    s->stage_reuse = s->model->n_sag == 0;
    s->sig.sensitivity = (double)NAN;
    return CDPR_OK;
}

cdpr_status cdpr_sim_create_with(const cdpr_model *model, const cdpr_trajectory *traj, const cdpr_sim_def *def,
                                 const cdpr_output_def *out, const cdpr_sim_modules *mods, cdpr_sim **sim_out,
                                 cdpr_issue_fn fn, void *user)
{
    *sim_out = NULL;
    cdpr_issue_sink sink = {fn, user, "", 0};
    if (cdpr_sim_def_validate(def, "simulation", fn, user) > 0) return CDPR_ERR_INPUT;
    if (!(out->rate > 0.0) || !(out->rate <= 1e6)) {
        cdpr_issue_report(&sink, "output.rate", "must be a positive rate in Hz, at most 1e6");
        return CDPR_ERR_INPUT;
    }
    const cdpr_model *nominal = mods && mods->nominal ? mods->nominal : model;
    if (nominal->n_cables != model->n_cables || nominal->n_towers != model->n_towers) {
        cdpr_issue_report(&sink, "model_error", "the nominal model must have the plant's cables and towers");
        return CDPR_ERR_INPUT;
    }
    for (int i = 0; i < model->n_cables; ++i)
        if (nominal->cables[i].def.role != model->cables[i].def.role || nominal->cables[i].def.tower != model->cables[i].def.tower) {
            cdpr_issue_report(&sink, "model_error", "cable %d has another role or tower in the nominal model", i + 1);
            return CDPR_ERR_INPUT;
        }
    cdpr_sim *s = calloc(1, sizeof *s);
    if (!s) return CDPR_ERR_NOMEM;
    s->model = model;
    s->nominal = nominal;
    s->traj = traj;
    s->def = *def;
    s->out = *out;
    s->duration = def->duration > 0.0 ? def->duration : cdpr_trajectory_duration(traj);
    cdpr_status st = allocate(s);
    if (st != CDPR_OK) {
        cdpr_sim_destroy(s);
        return st;
    }
    if (build_hull(s) != 0) {
        cdpr_sim_destroy(s);
        return CDPR_ERR_NOMEM;
    }
    st = cdpr_rest_table_build(&s->table, nominal, traj, def, s->duration, fn, user);
    if (st != CDPR_OK || check_footprint(s, &sink)) {
        cdpr_sim_destroy(s);
        return st == CDPR_ERR_NOMEM ? st : CDPR_ERR_INPUT;
    }
    cdpr_rest_table_eval(&s->table, 0.0, s->held_l0, s->l0_rate_data);
    /* the blocks' period: the sample rate when a block closes the loop, else they observe at each row */
    s->closes_loop = (mods && mods->control_enabled) || user_closes_loop(mods);
    s->sampled = def->sampled_inputs || s->closes_loop;
    s->sample_dt = s->closes_loop ? 1.0 / def->sample_rate : 1.0 / out->rate;
    if (create_blocks(s, mods, &sink) || build_columns(s) != 0 || start_blocks(s, mods, &sink) ||
        initial_state(s, &sink)) {
        cdpr_sim_destroy(s);
        return CDPR_ERR_INPUT;
    }
    s->n_rows = row_count(s->duration, out->rate);
    /* the first sample is at t = 0: the controller acts from the start */
    if (s->closes_loop) cdpr_sim_sample_now(s);
    s->run.sample_index = 1;
    /* auto: a step that ends at every sample of 100 Hz or more is held below what accuracy allows (1 ms against
     * ~17 ms for the paper robot), so the pair with the fewest evaluations a step wins (docs/model.md) */
    int capped = s->sampled && def->sample_rate >= 100.0;
    s->method = def->method != CDPR_METHOD_AUTO ? def->method : capped ? CDPR_METHOD_RK43 : CDPR_METHOD_DP45;
    cdpr_integrator_opts o = {s->method, def->rtol, def->atol, def->initial_step, def->max_step};
    char err[256] = "";
    s->integ = cdpr_integrator_create(&o, CDPR_NY, 0.0, s->run.y, sim_rhs, s, err, sizeof err);
    if (!s->integ) {
        cdpr_issue_report(&sink, "simulation.method", "%s", err);
        cdpr_sim_destroy(s);
        return CDPR_ERR_SOLVER;
    }
    cdpr_sim_check_setup(s);
    s->state_bytes = cdpr_sim_compute_state_size(s);
    s->initial = malloc(s->state_bytes);
    if (!s->initial || cdpr_sim_save(s, s->initial, s->state_bytes) != CDPR_OK) {
        cdpr_sim_destroy(s);
        return CDPR_ERR_NOMEM;
    }
    *sim_out = s;
    return CDPR_OK;
}

void cdpr_sim_destroy(cdpr_sim *s)
{
    if (!s) return;
    cdpr_integrator_destroy(s->integ);
    for (int b = 0; b < s->n_blocks; ++b)
        if (s->blocks[b].ops->destroy) s->blocks[b].ops->destroy(s->blocks[b].self);
    free(s->blocks);
    free(s->block_cols);
    free(s->sample_order);
    free(s->loads);
    cdpr_rest_table_free(&s->table);
    cdpr_plant_work_destroy(s->work);
    cdpr_plant_work_destroy(s->data);
    free(s->sig.correction);
    free(s->held_l0);
    free(s->l0_rhs);
    free(s->l0_rate_rhs);
    free(s->l0_data);
    free(s->l0_rate_data);
    free(s->correction_in_force);
    free(s->names);
    free(s->names_buf);
    free(s->hull);
    free(s->initial);
    free(s);
}

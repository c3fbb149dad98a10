/* sim_blocks.c — the built-in blocks (cdpr/block.h): the paper's measuring chain, estimator, filter
 * blocks and compensation (III.C-E), the wind (III.E) and the display of the torsional motion (Fig. 9).
 *
 * Each wraps one embeddable module (cdpr/sensors.h, estimator.h, filter.h, control.h, wind.h) and only
 * hands it what real hardware would: measured tensions, rise angles and attitude, the commanded rest
 * lengths and the target. They use the interface a user's block uses; their order here is the order
 * of their columns: estimator (ez_est, dzb<i>), controller (cable<i>_correction), wind, torsion.
 */
#include "sim/sim_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/filter.h"
#include "cdpr/kinematics.h"
#include "cdpr/wind.h"

int cdpr_sim_module_error(cdpr_issue_fn fn, void *user, const char *section, const char *err)
{
    char path[96];
    const char *colon = strstr(err, ": ");
    if (colon && colon - err < 64) {
        snprintf(path, sizeof path, "%s.%.*s", section, (int)(colon - err), err);
        if (fn) fn(user, path, colon + 2);
        return 1;
    }
    if (fn) fn(user, section, err);
    return 1;
}

/* The controller's messages name its own fields (controller.sync, ...): report them at the scenario's keys. */
static int controller_error(cdpr_issue_fn fn, void *user, const char *err)
{
    static const struct { const char *field, *key; } keys[] = {
        {"controller.sync: ", "control.vertical_pid"},   {"controller.separate: ", "control.attitude_pid"},
        {"controller.dt: ", "simulation.sample_rate"},   {"controller.upper: ", "robot.cables"},
        {"controller.n_cables: ", "robot.cables"},
    };
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; ++k) {
        size_t n = strlen(keys[k].field);
        if (strncmp(err, keys[k].field, n) == 0) {
            if (fn) fn(user, keys[k].key, err + n);
            return 1;
        }
    }
    return cdpr_sim_module_error(fn, user, "control", err);
}

static int upper_cables(const cdpr_model *m, int *upper)
{
    int n = 0;
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.role == CDPR_ROLE_UPPER) upper[n++] = i;
    return n;
}

/* ---- sensors (SENSE): the load cells, levels and attitude sensor of III.C ---- */

typedef struct sensors_block {
    cdpr_sensors s;
    double rise[CDPR_SENSORS_MAX_CABLES]; /* scratch: true rise angles */
} sensors_block;

static void sensors_sample(void *self, cdpr_sim *sim, double t)
{
    (void)t;
    sensors_block *b = self;
    const cdpr_plant_work *w = cdpr_sim_plant(sim);
    const cdpr_model *m = cdpr_sim_model(sim);
    /* a level sees its cable between the distal anchor and the deflected proximal anchor; a sagging cable's, the
     * rope's own direction where it sits, at the platform: the catenary's end tangent */
    for (int i = 0; i < m->n_cables; ++i) b->rise[i] = cdpr_rise_angle(cdpr_plant_level_direction(m, w, i));
    cdpr_pose p = cdpr_sim_pose(sim);
    cdpr_sensor_truth truth = {w->tension, b->rise, {p.rpy[0], p.rpy[1], p.rpy[2]}};
    cdpr_signals *sig = cdpr_sim_signals(sim);
    cdpr_sensors_step(&b->s, &truth, &sig->readings);
    sig->has_readings = 1;
}

static size_t sensors_state_size(const void *self) { (void)self; return sizeof(cdpr_sensors); }
static void *sensors_state(void *self) { return &((sensors_block *)self)->s; }

/* With output.measurements: what the sensors read at the last sample (the estimator's inputs). */
static int sensors_columns(const void *self, const cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX])
{
    (void)self;
    int n = cdpr_sim_model(sim)->n_cables;
    if (!cdpr_sim_get_output_def(sim)->measurements) return 0;
    if (names) {
        for (int i = 0; i < n; ++i) snprintf(names[i], CDPR_COLUMN_NAME_MAX, "meas_tension%d", i + 1);
        for (int i = 0; i < n; ++i) snprintf(names[n + i], CDPR_COLUMN_NAME_MAX, "meas_rise%d", i + 1);
        snprintf(names[2 * n], CDPR_COLUMN_NAME_MAX, "meas_roll");
        snprintf(names[2 * n + 1], CDPR_COLUMN_NAME_MAX, "meas_pitch");
        snprintf(names[2 * n + 2], CDPR_COLUMN_NAME_MAX, "meas_yaw");
    }
    return 2 * n + 3;
}

static void sensors_record(void *self, const cdpr_sim *sim, double t, double *row)
{
    (void)self;
    (void)t;
    int n = cdpr_sim_model(sim)->n_cables;
    if (!cdpr_sim_get_output_def(sim)->measurements) return;
    const cdpr_sensor_readings *rd = &cdpr_sim_signals_const(sim)->readings;
    for (int i = 0; i < n; ++i) {
        row[i] = rd->tension[i];
        row[n + i] = rd->rise[i];
    }
    for (int k = 0; k < 3; ++k) row[2 * n + k] = rd->rpy[k];
}

static const cdpr_block_ops sensors_ops = {
    .name = "sensors", .stage = CDPR_STAGE_SENSE, .sample = sensors_sample, .columns = sensors_columns,
    .record = sensors_record, .state_size = sensors_state_size, .state = sensors_state, .destroy = free};

static void zero_channel(cdpr_channel_def *c) { c->sigma = c->bias = c->bias_sigma = c->bias_walk = c->resolution = 0.0; }

/* ---- estimator (ESTIMATE): eq. 8-17 with the input model of cdpr_estimator_estimate ---- */

typedef struct estimator_block {
    int active;         /* 0: the robot has no usable estimator; the columns stay 0 */
    cdpr_estimator est;
    double shift[CDPR_EST_MAX_CABLES]; /* scratch: the shifts of the last estimate */
    int n_upper;
    int upper[];        /* the upper cables (dzb<i> columns), any number */
} estimator_block;

/* Why an estimate is invalid: one warning per failed assumption (estimator_invalid_<flag>). */
static void warn_invalid(cdpr_sim *sim, const cdpr_est_output *e, unsigned mask)
{
    unsigned f = e->flags & mask;
    if (f & CDPR_EST_FLAG_TILT)
        cdpr_sim_warn(sim, "estimator_invalid_tilt", 0, 0, e->tilt,
                      "the estimate is invalid: the measured tilt is above control.estimator.tilt_max");
    if (f & CDPR_EST_FLAG_NONCOPLANAR)
        cdpr_sim_warn(sim, "estimator_invalid_noncoplanar", 0, 0, (double)NAN,
                      "the estimate is invalid: the lower cables are not in one horizontal plane at the target "
                      "(eq. 8-10 assume they are; control.estimator.coplanar_tol)");
    if (f & CDPR_EST_FLAG_INCONSISTENT)
        cdpr_sim_warn(sim, "estimator_invalid_inconsistent", 0, 0, (double)NAN,
                      "the estimate is invalid: the measured lower-cable lengths cannot close into a frustum "
                      "(control.estimator.inconsistency_max)");
    if (f & CDPR_EST_FLAG_SLACK)
        cdpr_sim_warn(sim, "estimator_invalid_slack", 0, 0, (double)NAN,
                      "the estimate is invalid: a lower cable's measured tension is 0 or below (slack), so its length "
                      "is unknown");
    if (f & CDPR_EST_FLAG_NO_CONVERGENCE)
        cdpr_sim_warn(sim, "estimator_invalid_no_convergence", 0, 0, e->residual_rms,
                      "the estimate is invalid: the least-squares height did not converge (ill-conditioned lower "
                      "cables; value: residual, m)");
    if (f & CDPR_EST_FLAG_NONFINITE)
        cdpr_sim_warn(sim, "estimator_invalid_nonfinite", 0, 0, (double)NAN,
                      "the estimate is invalid: an input of the estimator was not finite");
}

static void estimator_sample(void *self, cdpr_sim *sim, double t)
{
    estimator_block *b = self;
    cdpr_signals *sig = cdpr_sim_signals(sim);
    if (!b->active || !sig->has_readings) return;
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(cdpr_sim_trajectory(sim), t, &ts);
    const cdpr_sensor_readings *rd = &sig->readings;
    cdpr_est_measurement meas = {rd->tension, cdpr_sim_rest_lengths(sim), rd->rise, {rd->rpy[0], rd->rpy[1], rd->rpy[2]},
                                 ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    cdpr_estimator_estimate(&b->est, &meas, &sig->estimate, b->shift);
    sig->has_estimate = 1;
    if (!sig->estimate.valid) warn_invalid(sim, &sig->estimate, b->est.def.invalid_mask);
    if (!isfinite(sig->sensitivity)) {
        cdpr_est_input ei = {rd->tension, meas.rest_length, rd->rise, b->shift, {rd->rpy[0], rd->rpy[1], rd->rpy[2]}, ts.p};
        sig->sensitivity = cdpr_estimator_sensitivity(&b->est, &ei, 1.0, NULL);
    }
}

static int estimator_columns(const void *self, const cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX])
{
    const estimator_block *b = self;
    (void)sim;
    if (names) {
        snprintf(names[0], CDPR_COLUMN_NAME_MAX, "ez_est");
        for (int k = 0; k < b->n_upper; ++k) snprintf(names[1 + k], CDPR_COLUMN_NAME_MAX, "dzb%d", b->upper[k] + 1);
    }
    return 1 + b->n_upper;
}

static void estimator_record(void *self, const cdpr_sim *sim, double t, double *row)
{
    (void)t;
    const estimator_block *b = self;
    const cdpr_signals *sig = cdpr_sim_signals_const(sim);
    int on = b->active && sig->has_estimate;
    row[0] = on ? sig->estimate.ez : 0.0;
    for (int k = 0; k < b->n_upper; ++k) row[1 + k] = on ? sig->estimate.dz_b[b->upper[k]] : 0.0;
}

static const cdpr_block_ops estimator_ops = {
    .name = "estimator", .stage = CDPR_STAGE_ESTIMATE, .sample = estimator_sample, .columns = estimator_columns,
    .record = estimator_record, .destroy = free};

/* ---- filter blocks (FILTER): the two-channel low-pass blocks of III.E ---- */

typedef struct filter_block {
    cdpr_filter fz;                      /* on ez before process (a) */
    cdpr_filter fb[CDPR_CTRL_MAX_UPPER]; /* on each dz_b before process (b) */
    int n_upper, upper[CDPR_CTRL_MAX_UPPER];
} filter_block;

static void filter_sample(void *self, cdpr_sim *sim, double t)
{
    (void)t;
    filter_block *b = self;
    cdpr_signals *sig = cdpr_sim_signals(sim);
    sig->ez = cdpr_filter_step(&b->fz, sig->estimate.ez);
    for (int k = 0; k < b->n_upper; ++k) {
        int i = b->upper[k];
        sig->dz_b[i] = cdpr_filter_step(&b->fb[k], sig->estimate.dz_b[i]);
    }
    sig->valid = sig->estimate.valid;
}

static size_t filter_state_size(const void *self) { (void)self; return sizeof(filter_block); }
static void *filter_state(void *self) { return self; }

static const cdpr_block_ops filter_ops = {
    .name = "filter", .stage = CDPR_STAGE_FILTER, .sample = filter_sample,
    .state_size = filter_state_size, .state = filter_state, .destroy = free};

/* ---- compensation (CONTROL): the two PID processes of III.D and the winches ---- */

typedef struct controller_block {
    cdpr_controller ctrl;
    cdpr_winch winch[CDPR_CTRL_MAX_UPPER];
    int n_upper, upper[CDPR_CTRL_MAX_UPPER];
} controller_block;

static void controller_sample(void *self, cdpr_sim *sim, double t)
{
    (void)t;
    controller_block *b = self;
    cdpr_signals *sig = cdpr_sim_signals(sim);
    cdpr_ctrl_input ci = {sig->ez, sig->dz_b, sig->valid};
    cdpr_ctrl_output co;
    cdpr_controller_step(&b->ctrl, &ci, &co);
    for (int k = 0; k < b->n_upper; ++k) {
        int i = b->upper[k];
        sig->correction[i] = cdpr_winch_step(&b->winch[k], co.correction[i]);
        double vmax = b->winch[k].def.speed_max;
        if (vmax > 0.0 && fabs(b->winch[k].speed) >= vmax * (1.0 - 1e-9))
            cdpr_sim_warn(sim, "winch_speed_limit", i + 1, 0, b->winch[k].speed,
                          "the winch of cable %d ran at its speed limit control.winch.speed_max %.3g m/s", i + 1, vmax);
    }
    if (co.held) {
        cdpr_sim_warn(sim, "compensation_held", 0, 0, (double)NAN,
                      "the compensation held its outputs because the estimate was invalid");
        return;
    }
    if (b->ctrl.def.sync_enabled && b->ctrl.sync.saturated)
        cdpr_sim_warn(sim, "compensation_saturated", 0, 0, co.lift_sync,
                      "process (a), the synchronized lift, was at its output or rate limit (control.vertical_pid)");
    for (int k = 0; b->ctrl.def.separate_enabled && k < b->n_upper; ++k)
        if (b->ctrl.separate[k].saturated)
            cdpr_sim_warn(sim, "compensation_saturated", b->upper[k] + 1, 0, co.lift_separate[b->upper[k]],
                          "process (b) of cable %d, its separate lift, was at its output or rate limit (control.attitude_pid)",
                          b->upper[k] + 1);
}

static int controller_columns(const void *self, const cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX])
{
    const controller_block *b = self;
    (void)sim;
    if (names)
        for (int k = 0; k < b->n_upper; ++k) snprintf(names[k], CDPR_COLUMN_NAME_MAX, "cable%d_correction", b->upper[k] + 1);
    return b->n_upper;
}

static void controller_record(void *self, const cdpr_sim *sim, double t, double *row)
{
    (void)t;
    const controller_block *b = self;
    const cdpr_signals *sig = cdpr_sim_signals_const(sim);
    for (int k = 0; k < b->n_upper; ++k) row[k] = sig->correction[b->upper[k]];
}

static size_t controller_state_size(const void *self) { (void)self; return sizeof(controller_block); }
static void *controller_state(void *self) { return self; }

static const cdpr_block_ops controller_ops = {
    .name = "controller", .stage = CDPR_STAGE_CONTROL, .closes_loop = 1, .sample = controller_sample,
    .columns = controller_columns, .record = controller_record, .state_size = controller_state_size,
    .state = controller_state, .destroy = free};
/* in open loop the corrections are still reported (zero), for any number of upper cables */
typedef struct corrections_block {
    int n_upper;
    int upper[];
} corrections_block;

static int corrections_columns(const void *self, const cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX])
{
    const corrections_block *b = self;
    (void)sim;
    if (names)
        for (int k = 0; k < b->n_upper; ++k) snprintf(names[k], CDPR_COLUMN_NAME_MAX, "cable%d_correction", b->upper[k] + 1);
    return b->n_upper;
}

static void corrections_record(void *self, const cdpr_sim *sim, double t, double *row)
{
    (void)t;
    const corrections_block *b = self;
    const cdpr_signals *sig = cdpr_sim_signals_const(sim);
    for (int k = 0; k < b->n_upper; ++k) row[k] = sig->correction[b->upper[k]];
}

static const cdpr_block_ops corrections_ops = {
    .name = "corrections", .stage = CDPR_STAGE_OBSERVE, .columns = corrections_columns, .record = corrections_record,
    .destroy = free};

/* ---- wind (a continuous load): pulsations on the platform and drag on the cables (III.E) ---- */

/* The wind at the last instant asked: a step's stages come back to the same instants (RK4's two midpoints,
 * its end and the next step's start). A cache of a function of t alone, so not part of the run state. */
typedef struct wind_memo {
    double t; /* NAN: none */
    cdpr_vec3 force, moment, velocity;
} wind_memo;

typedef struct wind_block {
    cdpr_wind *wind; /* NULL: no wind, the columns stay 0 */
    wind_memo *memo;
} wind_block;

static void wind_load(const void *self, const cdpr_sim *sim, double t, const double *y, cdpr_plant_inputs *in)
{
    const wind_block *b = self;
    if (!b->wind) return;
    const cdpr_wind_def *wd = cdpr_wind_get_def(b->wind);
    wind_memo *mo = b->memo;
    if (t != mo->t) {
        cdpr_wind_eval(b->wind, t, &mo->force, &mo->moment);
        if (wd->cable_drag_coefficient > 0.0) mo->velocity = cdpr_wind_velocity(b->wind, t);
        mo->t = t;
    }
    cdpr_vec3 F = mo->force, M = mo->moment;
    in->force = cdpr_v3_add(in->force, F);
    in->moment = cdpr_v3_add(in->moment, cdpr_plant_moment_about_com(cdpr_sim_model(sim), y, F, M));
    if (wd->cable_drag_coefficient > 0.0) {
        in->wind_velocity = mo->velocity;
        in->cable_drag = wd->cable_drag_coefficient;
        in->air_density = wd->air_density;
    }
}

static const char *const wind_names[] = {"wind_fx", "wind_fy", "wind_fz", "wind_mz"};

static int wind_columns(const void *self, const cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX])
{
    (void)self;
    (void)sim;
    if (names)
        for (int k = 0; k < 4; ++k) snprintf(names[k], CDPR_COLUMN_NAME_MAX, "%s", wind_names[k]);
    return 4;
}

static void wind_record(void *self, const cdpr_sim *sim, double t, double *row)
{
    (void)sim;
    const wind_block *b = self;
    cdpr_vec3 F = cdpr_v3(0, 0, 0), M = cdpr_v3(0, 0, 0);
    if (b->wind) cdpr_wind_eval(b->wind, t, &F, &M);
    row[0] = F.x;
    row[1] = F.y;
    row[2] = F.z;
    row[3] = M.z;
}

static void wind_destroy(void *self)
{
    wind_block *b = self;
    if (b) {
        cdpr_wind_destroy(b->wind);
        free(b->memo);
    }
    free(b);
}

static const cdpr_block_ops wind_ops = {
    .name = "wind", .stage = CDPR_STAGE_OBSERVE, .load = wind_load, .columns = wind_columns,
    .record = wind_record, .destroy = wind_destroy};

/* ---- the torsional motion of Fig. 9: damper angle and rate, yaw moments M, M_f and M_d ---- */

typedef struct torsion_block {
    cdpr_lowpass m_filter; /* M_f: M through a 2nd-order 0.5 Hz Butterworth at the output rate (display only) */
    int m_started;         /* the filter was reset to the first M */
} torsion_block;

static const char *const torsion_names[] = {"damper_angle", "damper_rate", "yaw_torque", "yaw_torque_filtered",
                                            "damper_torque"};

static int torsion_columns(const void *self, const cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX])
{
    (void)self;
    (void)sim;
    if (names)
        for (int k = 0; k < 5; ++k) snprintf(names[k], CDPR_COLUMN_NAME_MAX, "%s", torsion_names[k]);
    return 5;
}

static void torsion_record(void *self, const cdpr_sim *sim, double t, double *row)
{
    torsion_block *b = self;
    const cdpr_model *m = cdpr_sim_model(sim);
    const double *y = cdpr_sim_state(sim);
    cdpr_pose p = cdpr_sim_pose(sim);
    row[0] = m->damper.enabled ? p.rpy[2] + y[CDPR_Y_DAMPER_ANGLE] : 0.0;
    row[1] = m->damper.enabled ? y[CDPR_Y_DAMPER_RATE] : 0.0;
    /* M: the yaw moment of the cables and of every block's load about the centre of mass */
    cdpr_plant_inputs in;
    cdpr_sim_external_load(sim, t, y, &in);
    double Mz = cdpr_sim_plant(sim)->moment.z + in.moment.z;
    if (!b->m_started) {
        cdpr_lowpass_reset(&b->m_filter, Mz);
        b->m_started = 1;
    }
    row[2] = Mz;
    row[3] = cdpr_lowpass_step(&b->m_filter, Mz);
    row[4] = cdpr_plant_damper_torque(m, y);
}

static size_t torsion_state_size(const void *self) { (void)self; return sizeof(torsion_block); }
static void *torsion_state(void *self) { return self; }

static const cdpr_block_ops torsion_ops = {
    .name = "torsion", .stage = CDPR_STAGE_OBSERVE, .columns = torsion_columns, .record = torsion_record,
    .state_size = torsion_state_size, .state = torsion_state, .destroy = free};

/* ---- building them from the modules ---- */

static int add(cdpr_block *blocks, int *n, int capacity, const cdpr_block_ops *ops, void *self)
{
    if (!self || *n >= capacity) {
        if (ops->destroy && self) ops->destroy(self);
        return -1;
    }
    blocks[*n].ops = ops;
    blocks[*n].self = self;
    ++*n;
    return 0;
}

/* The measuring chain, the estimator and (closed loop) the filters and controller. Returns 0, 1 when there
 * is nothing to observe, -1 after reporting. */
static int loop_blocks(const cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_block *blocks, int *n, int cap,
                       cdpr_issue_fn fn, void *user)
{
    const cdpr_model *m = s->nominal; /* the estimator and the controller know the robot as designed */
    int control = mods && mods->control_enabled;
    estimator_block *eb = calloc(1, sizeof *eb + sizeof(int) * (size_t)m->n_cables);
    if (!eb) return -1;
    eb->n_upper = upper_cables(m, eb->upper);
    int observe = control || !(mods && mods->no_observer);
    if (observe && m->n_cables <= CDPR_SENSORS_MAX_CABLES && cdpr_model_count_role(m, CDPR_ROLE_LOWER) >= 3) {
        cdpr_estimator_def ed = (mods && mods->estimator) ? *mods->estimator : cdpr_default_estimator_def();
        ed.model = m;
        char err[256] = "";
        if (cdpr_estimator_init(&eb->est, &ed, err, sizeof err) == CDPR_OK) eb->active = 1;
        else if (control) {
            free(eb);
            return -cdpr_sim_module_error(fn, user, "control", err); /* its messages name estimator.<field> */
        }
    } else if (control) {
        free(eb);
        if (fn) fn(user, "control.enabled", "closed loop needs at least 3 lower cables for the estimator and at most 32 cables");
        return -1;
    }
    int active = eb->active;
    if (add(blocks, n, cap, &estimator_ops, eb) != 0) return -1;
    if (!active) return 1;
    sensors_block *sb = calloc(1, sizeof *sb);
    if (!sb) return -1;
    cdpr_sensors_def sd = (mods && mods->sensors) ? *mods->sensors : cdpr_default_sensors_def();
    sd.n_cables = m->n_cables;
    sd.dt = s->sample_dt;
    if (mods && mods->sensors_ideal) {
        zero_channel(&sd.force);
        zero_channel(&sd.level);
        zero_channel(&sd.imu);
    }
    if (cdpr_sensors_init(&sb->s, &sd) != CDPR_OK) {
        free(sb);
        if (fn) fn(user, "sensors", "invalid sensor settings");
        return -1;
    }
    if (add(blocks, n, cap, &sensors_ops, sb) != 0) return -1;
    if (!control) return 0;
    char err[256] = "";
    double dt = 1.0 / s->def.sample_rate;
    filter_block *fb = calloc(1, sizeof *fb);
    controller_block *cb = calloc(1, sizeof *cb);
    if (!fb || !cb) {
        free(fb);
        free(cb);
        return -1;
    }
    cdpr_controller_def cd = (mods && mods->controller) ? *mods->controller : cdpr_default_controller_def();
    cd.model = m;
    cd.n_cables = 0;
    cd.dt = dt;
    cd.sync.dt = cd.separate.dt = dt;
    int bad = cdpr_controller_init(&cb->ctrl, &cd, err, sizeof err) != CDPR_OK ? controller_error(fn, user, err) : 0;
    cb->n_upper = fb->n_upper = cb->ctrl.n_upper;
    memcpy(cb->upper, cb->ctrl.upper, sizeof cb->upper);
    memcpy(fb->upper, cb->ctrl.upper, sizeof fb->upper);
    cdpr_winch_def wd = (mods && mods->winch) ? *mods->winch : cdpr_default_winch_def();
    wd.dt = dt;
    for (int k = 0; k < cb->n_upper && !bad; ++k)
        if (cdpr_winch_init(&cb->winch[k], &wd, 0.0) != CDPR_OK) {
            if (fn) fn(user, "control.winch", "invalid winch settings");
            bad = 1;
        }
    cdpr_filter_def pass = cdpr_filter_default_def();
    pass.enabled = 0;
    const cdpr_filter_def *fz = (mods && mods->filter_vertical) ? mods->filter_vertical : &pass;
    const cdpr_filter_def *fa = (mods && mods->filter_attitude) ? mods->filter_attitude : &pass;
    if (!bad && cdpr_filter_init(&fb->fz, fz, s->def.sample_rate, err, sizeof err) != CDPR_OK)
        bad = cdpr_sim_module_error(fn, user, "filter.vertical", err);
    for (int k = 0; k < fb->n_upper && !bad; ++k)
        if (cdpr_filter_init(&fb->fb[k], fa, s->def.sample_rate, err, sizeof err) != CDPR_OK)
            bad = cdpr_sim_module_error(fn, user, "filter.attitude", err);
    if (bad) {
        free(fb);
        free(cb);
        return -1;
    }
    if (add(blocks, n, cap, &filter_ops, fb) != 0) {
        free(cb);
        return -1;
    }
    return add(blocks, n, cap, &controller_ops, cb);
}

/* Every built-in block into blocks, counted in *n as they are made. Returns 0, or -1 (after reporting) with the
 * blocks made so far left in blocks[0 .. *n). */
static int builtin_blocks(const cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_block *blocks, int capacity, int *np,
                          cdpr_issue_fn fn, void *user)
{
    int n = 0, rc = loop_blocks(s, mods, blocks, &n, capacity, fn, user);
    *np = n;
    if (rc < 0) return -1;
    if (!(mods && mods->control_enabled)) { /* the corrections' columns stay, at zero */
        corrections_block *cb = calloc(1, sizeof *cb + sizeof(int) * (size_t)s->model->n_cables);
        if (cb) cb->n_upper = upper_cables(s->model, cb->upper);
        if (add(blocks, np, capacity, &corrections_ops, cb) != 0) return -1;
    }
    wind_block *wb = calloc(1, sizeof *wb);
    if (!wb) return -1;
    wb->memo = calloc(1, sizeof *wb->memo);
    if (!wb->memo) {
        free(wb);
        return -1;
    }
    wb->memo->t = (double)NAN;
    if (mods && mods->wind && mods->wind->enabled) {
        cdpr_wind_def wd = *mods->wind;
        wd.span = s->duration + 1.0; /* no repetition within the run (streamed beyond one table) */
        char err[256] = "";
        if (cdpr_wind_create(&wd, &wb->wind, err, sizeof err) != CDPR_OK) {
            wind_destroy(wb);
            return -cdpr_sim_module_error(fn, user, "wind", err);
        }
    }
    if (add(blocks, np, capacity, &wind_ops, wb) != 0) return -1;
    torsion_block *tb = calloc(1, sizeof *tb);
    if (!tb) return -1;
    double fc = fmin(0.5, 0.2 * s->out.rate);
    cdpr_lowpass_init(&tb->m_filter, 2, fc, s->out.rate);
    if (add(blocks, np, capacity, &torsion_ops, tb) != 0) return -1;
    return 0;
}

int cdpr_sim_builtin_blocks(const cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_block *blocks, int capacity,
                            cdpr_issue_fn fn, void *user)
{
    int n = 0;
    if (builtin_blocks(s, mods, blocks, capacity, &n, fn, user) == 0) return n;
    for (int b = 0; b < n; ++b) /* a failed set-up leaves nothing behind */
        if (blocks[b].ops->destroy) blocks[b].ops->destroy(blocks[b].self);
    memset(blocks, 0, sizeof *blocks * (size_t)n);
    return -1;
}

/* sim_loop.c — the sampled-data loop: sense -> estimate -> filter -> control -> winch (III.C-E).
 *
 * The estimator, filters and controllers are the embeddable modules (cdpr/estimator.h, filter.h,
 * control.h); this file only hands them what real hardware would: measured tensions, rise angles and
 * attitude, the commanded rest lengths and the nominal geometry at the target pose.
 */
#include "sim/sim_loop.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/kinematics.h"
#include "sim/sim_internal.h"

static void zero_channel(cdpr_channel_def *c)
{
    c->sigma = c->bias = c->bias_sigma = c->bias_walk = c->resolution = 0.0;
}

static int fail_issue(cdpr_issue_fn fn, void *user, const char *path, const char *msg)
{
    if (fn) fn(user, path, msg);
    return 1;
}

int cdpr_sim_module_error(cdpr_issue_fn fn, void *user, const char *section, const char *err)
{
    char path[96];
    const char *colon = strstr(err, ": ");
    if (colon && colon - err < 64) {
        snprintf(path, sizeof path, "%s.%.*s", section, (int)(colon - err), err);
        return fail_issue(fn, user, path, colon + 2);
    }
    return fail_issue(fn, user, section, err);
}

int cdpr_sim_loop_create(cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_issue_fn fn, void *user)
{
    const cdpr_model *m = s->model;
    int control = mods && mods->control_enabled;
    if (!control && mods && mods->no_observer) return 0; /* nothing to observe: the loop's columns stay zero */
    if (m->n_cables > CDPR_SENSORS_MAX_CABLES || cdpr_model_count_role(m, CDPR_ROLE_LOWER) < 3) {
        if (control)
            return fail_issue(fn, user, "control.enabled",
                              "closed loop needs at least 3 lower cables for the estimator and at most 32 cables");
        return 0; /* nothing to observe: the loop's columns stay zero */
    }
    cdpr_sim_loop *L = calloc(1, sizeof *L);
    if (!L) return fail_issue(fn, user, "control", "out of memory");
    s->loop = L;
    L->control = control;
    L->ideal = mods ? mods->sensors_ideal : 0;
    double rate = control ? s->def.sample_rate : s->out.rate;
    char err[256] = "";

    cdpr_sensors_def sd = (mods && mods->sensors) ? *mods->sensors : cdpr_default_sensors_def();
    sd.n_cables = m->n_cables;
    sd.dt = 1.0 / rate;
    if (L->ideal) {
        zero_channel(&sd.force);
        zero_channel(&sd.level);
        zero_channel(&sd.imu);
    }
    if (cdpr_sensors_init(&L->sensors, &sd) != CDPR_OK) return fail_issue(fn, user, "sensors", "invalid sensor settings");

    cdpr_estimator_def ed = (mods && mods->estimator) ? *mods->estimator : cdpr_default_estimator_def();
    ed.model = m;
    if (cdpr_estimator_init(&L->est, &ed, err, sizeof err) != CDPR_OK) {
        if (control) return cdpr_sim_module_error(fn, user, "control.estimator", err);
        free(L);
        s->loop = NULL;
        return 0;
    }

    cdpr_controller_def cd = (mods && mods->controller) ? *mods->controller : cdpr_default_controller_def();
    cd.model = m;
    cd.n_cables = 0;
    cd.dt = 1.0 / s->def.sample_rate;
    cd.sync.dt = cd.separate.dt = cd.dt;
    if (cdpr_controller_init(&L->ctrl, &cd, err, sizeof err) != CDPR_OK) return cdpr_sim_module_error(fn, user, "control", err);
    L->n_upper = L->ctrl.n_upper;
    memcpy(L->upper, L->ctrl.upper, sizeof L->upper);

    cdpr_winch_def wd = (mods && mods->winch) ? *mods->winch : cdpr_default_winch_def();
    wd.dt = cd.dt;
    for (int k = 0; k < L->n_upper; ++k)
        if (cdpr_winch_init(&L->winch[k], &wd, 0.0) != CDPR_OK) return fail_issue(fn, user, "control.winch", "invalid winch settings");

    cdpr_filter_def pass = cdpr_filter_default_def();
    pass.enabled = 0;
    const cdpr_filter_def *fz = (mods && mods->filter_vertical) ? mods->filter_vertical : &pass;
    const cdpr_filter_def *fa = (mods && mods->filter_attitude) ? mods->filter_attitude : &pass;
    if (cdpr_filter_init(&L->fz, fz, s->def.sample_rate, err, sizeof err) != CDPR_OK)
        return cdpr_sim_module_error(fn, user, "filter.vertical", err);
    for (int k = 0; k < L->n_upper; ++k)
        if (cdpr_filter_init(&L->fb[k], fa, s->def.sample_rate, err, sizeof err) != CDPR_OK)
            return cdpr_sim_module_error(fn, user, "filter.attitude", err);
    /* M_f of Fig. 9: M seen through a 2nd-order 0.5 Hz Butterworth at the output rate (display only) */
    double fc = fmin(0.5, 0.2 * s->out.rate);
    cdpr_lowpass_init(&L->m_filter, 2, fc, s->out.rate);
    L->sensitivity = (double)NAN;
    return 0;
}

/* Cable i's vector from the distal anchor to its deflected proximal anchor (what a level sees). */
static cdpr_vec3 deformed_vector(const cdpr_sim *s, int i) { return cdpr_plant_deformed_cable_vector(s->work, i); }

/* The anchor shift of each lower cable predicted from the measured tensions on its tower, with the
 * nominal cable directions at the target pose (what a controller can compute: eq. 7 superposed). */
static void predicted_shifts(cdpr_sim *s, cdpr_pose target, const double *tension)
{
    const cdpr_model *m = s->model;
    cdpr_sim_loop *L = s->loop;
    cdpr_vec3 l[CDPR_SENSORS_MAX_CABLES];
    cdpr_cable_vectors(m, target, l, NULL);
    memset(L->shift, 0, sizeof L->shift);
    for (int t = 0; t < m->n_towers; ++t) {
        const cdpr_tower *tw = &m->towers[t];
        if (!isfinite(tw->EI)) continue;
        for (int a = 0; a < tw->n_cables; ++a) {
            int i = tw->cables[a];
            if (m->cables[i].def.role != CDPR_ROLE_LOWER) continue;
            double qx = -l[i].x, qy = -l[i].y, qn = sqrt(qx * qx + qy * qy);
            double Li = cdpr_v3_norm(l[i]);
            if (m->tower_coupling == CDPR_TOWER_PAPER) { qx = qn > 0 ? qx / qn : 0; qy = qn > 0 ? qy / qn : 0; }
            else { qx /= Li; qy /= Li; }
            double e = 0.0;
            for (int b = 0; b < tw->n_cables; ++b) {
                int j = tw->cables[b];
                double Lj = cdpr_v3_norm(l[j]);
                double hx = -l[j].x / Lj, hy = -l[j].y / Lj;
                e += tw->influence[a * CDPR_MAX_CABLES_PER_TOWER + b] * tension[j] * (hx * qx + hy * qy);
            }
            L->shift[i] = e;
        }
    }
}

void cdpr_sim_loop_sample(cdpr_sim *s, double t, int forces_fresh)
{
    cdpr_sim_loop *L = s->loop;
    if (!L) return;
    const cdpr_model *m = s->model;
    /* sense: the true state through the sensor models */
    cdpr_plant_inputs in;
    cdpr_sim_inputs_at(s, t, &in);
    if (!forces_fresh) cdpr_plant_forces(m, s->work, &in, s->y);
    for (int i = 0; i < m->n_cables; ++i) L->rise[i] = cdpr_rise_angle(deformed_vector(s, i));
    cdpr_pose p = cdpr_plant_pose(m, s->y);
    cdpr_sensor_truth truth = {s->work->tension, L->rise, {p.rpy[0], p.rpy[1], p.rpy[2]}};
    cdpr_sensor_readings rd;
    cdpr_sensors_step(&L->sensors, &truth, &rd);
    /* estimate (eq. 8-17) */
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(s->traj, t, &ts);
    cdpr_pose target = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    predicted_shifts(s, target, rd.tension);
    cdpr_est_input ei = {rd.tension, in.rest_length, rd.rise, L->shift, {rd.rpy[0], rd.rpy[1], rd.rpy[2]}, ts.p};
    cdpr_estimator_step(&L->est, &ei, &L->out);
    /* one refinement: the cable directions that set the towers' deflection are those of the estimated
     * pose, not of the target (dh/dl* ~ L/h turns a 0.3 um shift error into 0.3 mm of height) */
    if (L->out.valid) {
        cdpr_pose est_pose = target;
        est_pose.p.z += L->out.ez;
        predicted_shifts(s, est_pose, rd.tension);
        cdpr_estimator_step(&L->est, &ei, &L->out);
    }
    if (!isfinite(L->sensitivity)) L->sensitivity = cdpr_estimator_sensitivity(&L->est, &ei, 1.0, NULL);
    if (!L->control) return;
    /* filter (III.E) and control (III.D), then the winches */
    L->ez_filtered = cdpr_filter_step(&L->fz, L->out.ez);
    for (int k = 0; k < L->n_upper; ++k) {
        int i = L->upper[k];
        L->dzb_filtered[i] = cdpr_filter_step(&L->fb[k], L->out.dz_b[i]);
    }
    cdpr_ctrl_input ci = {L->ez_filtered, L->dzb_filtered, L->out.valid};
    cdpr_ctrl_output co;
    cdpr_controller_step(&L->ctrl, &ci, &co);
    for (int k = 0; k < L->n_upper; ++k) {
        int i = L->upper[k];
        s->correction[i] = cdpr_winch_step(&L->winch[k], co.correction[i]);
    }
}

int cdpr_sim_loop_columns(const cdpr_sim *s, char *names, int first)
{
    const cdpr_model *m = s->model;
    static const char *const tail[] = {"wind_fx", "wind_fy", "wind_fz", "wind_mz", "damper_angle", "damper_rate",
                                       "yaw_torque", "yaw_torque_filtered", "damper_torque"};
    int c = 0;
#define NAME(...) (names ? (snprintf(names + 32 * (first + c), 32, __VA_ARGS__), c++) : c++)
    NAME("ez_est");
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.role == CDPR_ROLE_UPPER) NAME("dzb%d", i + 1);
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.role == CDPR_ROLE_UPPER) NAME("cable%d_correction", i + 1);
    for (size_t k = 0; k < sizeof tail / sizeof tail[0]; ++k) NAME("%s", tail[k]);
#undef NAME
    return c;
}

void cdpr_sim_loop_record(cdpr_sim *s, double t, double *row)
{
    const cdpr_model *m = s->model;
    cdpr_sim_loop *L = s->loop;
    if (L && !L->control) cdpr_sim_loop_sample(s, t, 1); /* observe at the output rate; record() just evaluated the plant */
    int c = 0;
    row[c++] = L ? L->out.ez : 0.0;
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.role == CDPR_ROLE_UPPER) row[c++] = L ? L->out.dz_b[i] : 0.0;
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.role == CDPR_ROLE_UPPER) row[c++] = s->correction[i];
    /* wind and the torsional motion (Fig. 9) */
    cdpr_vec3 F = cdpr_v3(0, 0, 0), M = cdpr_v3(0, 0, 0);
    if (s->wind) cdpr_wind_eval(s->wind, t, &F, &M);
    row[c++] = F.x;
    row[c++] = F.y;
    row[c++] = F.z;
    row[c++] = M.z;
    cdpr_pose p = cdpr_plant_pose(m, s->y);
    const double *y = s->y;
    row[c++] = m->damper.enabled ? p.rpy[2] + y[CDPR_Y_DAMPER_ANGLE] : 0.0;
    row[c++] = m->damper.enabled ? y[CDPR_Y_DAMPER_RATE] : 0.0;
    /* M: yaw moment of cables and wind about the centre of mass (the plant was evaluated for this row) */
    double Mz = s->work->moment.z + M.z + cdpr_plant_moment_about_com(m, y, F, cdpr_v3(0, 0, 0)).z;
    if (L && !L->m_started) {
        cdpr_lowpass_reset(&L->m_filter, Mz);
        L->m_started = 1;
    }
    double Mf = L ? cdpr_lowpass_step(&L->m_filter, Mz) : Mz;
    row[c++] = Mz;
    row[c++] = Mf;
    row[c++] = cdpr_plant_damper_torque(m, y);
}

/* controller.c — the two simultaneous compensation processes of section III.D: synchronized lifting
 * of all upper cables on ez, and separate lifting of each upper cable on its dz_b (eq. 17). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cdpr/control.h"

cdpr_controller_def cdpr_default_controller_def(void)
{
    cdpr_controller_def d;
    memset(&d, 0, sizeof d);
    d.dt = 1e-3;
    d.sync_enabled = 1;
    d.separate_enabled = 1;
    d.separate_zero_mean = 1;
    d.hold_when_invalid = 1;
    d.sync = cdpr_default_pid_def();
    d.sync.kp = 0.01;
    d.sync.ki = 0.5;
    d.sync.kd = 0.0;
    d.sync.d_filter_tau = 0.02;
    d.sync.out_min = -0.2;
    d.sync.out_max = 0.2;
    d.sync.rate_max = 0.05;
    d.separate = cdpr_default_pid_def();
    d.separate.kp = 0.01;
    d.separate.ki = 1.0;
    d.separate.kd = 0.0;
    d.separate.d_filter_tau = 0.01;
    d.separate.out_min = -0.05;
    d.separate.out_max = 0.05;
    d.separate.rate_max = 0.02;
    return d;
}

static cdpr_status fail(char *err, size_t size, const char *msg)
{
    if (err && size) snprintf(err, size, "%s", msg);
    return CDPR_ERR_INPUT;
}

cdpr_status cdpr_controller_init(cdpr_controller *c, const cdpr_controller_def *def, char *err, size_t err_size)
{
    if (!c || !def) return fail(err, err_size, "controller: NULL argument");
    const cdpr_model *m = def->model;
    int n_cables = def->n_cables > 0 ? def->n_cables : (m ? m->n_cables : 0);
    if (n_cables < 1 || n_cables > CDPR_CTRL_MAX_CABLES)
        return fail(err, err_size, "controller.n_cables: 1 to 32 cables (or give the model)");
    if (m && m->n_cables != n_cables) return fail(err, err_size, "controller.n_cables: differs from the model");
    if (!(def->dt > 0.0) || !isfinite(def->dt)) return fail(err, err_size, "controller.dt: must be > 0");
    memset(c, 0, sizeof *c);
    c->def = *def;
    c->def.model = NULL;
    c->n_cables = n_cables;
    if (def->n_upper > 0) {
        if (def->n_upper > CDPR_CTRL_MAX_UPPER) return fail(err, err_size, "controller.upper: at most 16 cables");
        for (int k = 0; k < def->n_upper; ++k) {
            if (def->upper[k] < 0 || def->upper[k] >= n_cables)
                return fail(err, err_size, "controller.upper: cable index out of range");
            for (int j = 0; j < k; ++j)
                if (def->upper[j] == def->upper[k]) return fail(err, err_size, "controller.upper: repeated cable");
            c->upper[k] = def->upper[k];
        }
        c->n_upper = def->n_upper;
    } else {
        if (!m) return fail(err, err_size, "controller.upper: give the upper cables or the model");
        for (int i = 0; i < m->n_cables; ++i)
            if (m->cables[i].def.role == CDPR_ROLE_UPPER) {
                if (c->n_upper == CDPR_CTRL_MAX_UPPER) return fail(err, err_size, "controller.upper: at most 16 cables");
                c->upper[c->n_upper++] = i;
            }
    }
    if (c->n_upper < 1) return fail(err, err_size, "controller.upper: no upper cable to drive");
    cdpr_pid_def ps = def->sync, pp = def->separate;
    ps.dt = pp.dt = def->dt;
    c->def.sync = ps;
    c->def.separate = pp;
    if (cdpr_pid_init(&c->sync, &ps) != CDPR_OK) return fail(err, err_size, "controller.sync: invalid PID definition");
    for (int k = 0; k < c->n_upper; ++k)
        if (cdpr_pid_init(&c->separate[k], &pp) != CDPR_OK)
            return fail(err, err_size, "controller.separate: invalid PID definition");
    return CDPR_OK;
}

void cdpr_controller_reset(cdpr_controller *c)
{
    cdpr_pid_reset(&c->sync);
    for (int k = 0; k < c->n_upper; ++k) cdpr_pid_reset(&c->separate[k]);
}

/* The height errors fed to process (b): dz_b, minus their mean when (b) should only tilt. */
static void separate_errors(const cdpr_controller *c, const cdpr_ctrl_input *in, double *y)
{
    double mean = 0.0;
    for (int k = 0; k < c->n_upper; ++k) {
        y[k] = in->dz_b ? in->dz_b[c->upper[k]] : 0.0;
        mean += y[k];
    }
    mean /= c->n_upper;
    if (c->def.separate_zero_mean)
        for (int k = 0; k < c->n_upper; ++k) y[k] -= mean;
}

static int input_usable(const cdpr_controller *c, const cdpr_ctrl_input *in)
{
    if (!isfinite(in->ez)) return 0;
    if (in->dz_b)
        for (int k = 0; k < c->n_upper; ++k)
            if (!isfinite(in->dz_b[c->upper[k]])) return 0;
    return in->valid || !c->def.hold_when_invalid;
}

void cdpr_controller_step(cdpr_controller *c, const cdpr_ctrl_input *in, cdpr_ctrl_output *out)
{
    memset(out, 0, sizeof *out);
    double lift[CDPR_CTRL_MAX_UPPER];
    if (!input_usable(c, in)) {
        out->held = 1;
        out->lift_sync = c->def.sync_enabled ? cdpr_pid_hold(&c->sync) : 0.0;
        for (int k = 0; k < c->n_upper; ++k) lift[k] = c->def.separate_enabled ? cdpr_pid_hold(&c->separate[k]) : 0.0;
    } else {
        /* (a) synchronized lifting: lift = PID(0 - ez) */
        out->lift_sync = c->def.sync_enabled ? cdpr_pid_step(&c->sync, 0.0, in->ez) : 0.0;
        /* (b) separate lifting: lift_k = PID(0 - dz_b,k) */
        double y[CDPR_CTRL_MAX_UPPER];
        separate_errors(c, in, y);
        for (int k = 0; k < c->n_upper; ++k)
            lift[k] = c->def.separate_enabled ? cdpr_pid_step(&c->separate[k], 0.0, y[k]) : 0.0;
    }
    for (int k = 0; k < c->n_upper; ++k) {
        int i = c->upper[k];
        out->lift_separate[i] = lift[k];
        out->correction[i] = -(out->lift_sync + lift[k]);
    }
}

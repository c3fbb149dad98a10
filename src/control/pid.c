/* pid.c — discrete PID with derivative on the measurement, derivative filter, output and rate
 * limits and anti-windup (section III.D's "PID regulation"); and the winch model. No allocation. */
#include <math.h>
#include <string.h>

#include "cdpr/control.h"

cdpr_pid_def cdpr_default_pid_def(void)
{
    cdpr_pid_def d;
    memset(&d, 0, sizeof d);
    d.dt = 1e-3;
    d.kp = 1.0;
    d.d_filter_tau = 0.01;
    d.antiwindup = CDPR_AW_BACKCALC;
    return d;
}

static double auto_tracking_time(const cdpr_pid_def *d)
{
    if (d->tracking_time > 0.0) return d->tracking_time > d->dt ? d->tracking_time : d->dt;
    double tt = d->dt;
    if (d->kp != 0.0 && d->ki != 0.0) {
        double ti = fabs(d->kp / d->ki);
        tt = d->kd != 0.0 ? sqrt(ti * fabs(d->kd / d->kp)) : ti;
    }
    return tt > d->dt ? tt : d->dt;
}

cdpr_status cdpr_pid_init(cdpr_pid *pid, const cdpr_pid_def *def)
{
    if (!pid || !def) return CDPR_ERR_INPUT;
    if (!(def->dt > 0.0) || !isfinite(def->dt) || !isfinite(def->kp) || !isfinite(def->ki) || !isfinite(def->kd))
        return CDPR_ERR_INPUT;
    if (!(def->d_filter_tau >= 0.0) || !isfinite(def->d_filter_tau)) return CDPR_ERR_INPUT;
    if (!isfinite(def->out_min) || !isfinite(def->out_max) || def->out_min > def->out_max) return CDPR_ERR_INPUT;
    if (!(def->rate_max >= 0.0) || !isfinite(def->rate_max)) return CDPR_ERR_INPUT;
    if (!(def->tracking_time >= 0.0) || !isfinite(def->tracking_time)) return CDPR_ERR_INPUT;
    if (def->antiwindup != CDPR_AW_NONE && def->antiwindup != CDPR_AW_CLAMP && def->antiwindup != CDPR_AW_BACKCALC)
        return CDPR_ERR_INPUT;
    memset(pid, 0, sizeof *pid);
    pid->def = *def;
    pid->tt = auto_tracking_time(def);
    cdpr_pid_reset(pid);
    return CDPR_OK;
}

void cdpr_pid_reset(cdpr_pid *pid)
{
    pid->integral = 0.0;
    pid->deriv = 0.0;
    pid->y_prev = 0.0;
    pid->u_prev = 0.0;
    pid->v_prev = 0.0;
    pid->fresh = 1;
    pid->saturated = 0;
}

static double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* I_{k+1} from I_k, the error e_k and the unsaturated / saturated outputs v_k / u_k. */
static void integrate(cdpr_pid *pid, double e, double u, double v)
{
    const cdpr_pid_def *d = &pid->def;
    double di = d->ki * d->dt * e;
    switch (d->antiwindup) {
    case CDPR_AW_CLAMP:
        /* integrate unless saturated and the increment would push further into the limit */
        if (!pid->saturated || (v > u && di < 0.0) || (v < u && di > 0.0)) pid->integral += di;
        break;
    case CDPR_AW_BACKCALC:
        pid->integral += di + d->dt / pid->tt * (u - v);
        break;
    case CDPR_AW_NONE:
    default:
        pid->integral += di;
        break;
    }
}

double cdpr_pid_step(cdpr_pid *pid, double r, double y)
{
    const cdpr_pid_def *d = &pid->def;
    double h = d->dt, e = r - y;
    if (pid->fresh) { /* no derivative kick on the first sample */
        pid->y_prev = y;
        pid->fresh = 0;
    }
    double tf = d->d_filter_tau;
    pid->deriv = (tf * pid->deriv - d->kd * (y - pid->y_prev)) / (tf + h);
    double v = d->kp * e + pid->integral + pid->deriv;
    double u = v;
    if (d->out_min != 0.0 || d->out_max != 0.0) u = clamp(u, d->out_min, d->out_max);
    if (d->rate_max > 0.0) u = clamp(u, pid->u_prev - d->rate_max * h, pid->u_prev + d->rate_max * h);
    pid->saturated = u != v;
    if (d->ki != 0.0) integrate(pid, e, u, v);
    pid->y_prev = y;
    pid->u_prev = u;
    pid->v_prev = v;
    return u;
}

double cdpr_pid_hold(cdpr_pid *pid)
{
    pid->fresh = 1;
    return pid->u_prev;
}

/* winch.c — a winch paying out rope: first-order lag toward its command, rope speed limit. */
#include <math.h>
#include <string.h>

#include "cdpr/control.h"

cdpr_winch_def cdpr_default_winch_def(void)
{
    cdpr_winch_def d;
    memset(&d, 0, sizeof d);
    d.dt = 1e-3;
    d.tau = 0.05;
    d.speed_max = 0.5;
    return d;
}

cdpr_status cdpr_winch_init(cdpr_winch *w, const cdpr_winch_def *def, double position)
{
    if (!w || !def) return CDPR_ERR_INPUT;
    if (!(def->dt > 0.0) || !isfinite(def->dt) || !(def->tau >= 0.0) || !isfinite(def->tau) ||
        !(def->speed_max >= 0.0) || !isfinite(def->speed_max) || !isfinite(position))
        return CDPR_ERR_INPUT;
    w->def = *def;
    w->position = position;
    w->speed = 0.0;
    return CDPR_OK;
}

double cdpr_winch_step(cdpr_winch *w, double command)
{
    const cdpr_winch_def *d = &w->def;
    double x = w->position;
    /* exact response of x' = (c - x) / tau over one sample of constant command c */
    double next = d->tau > 0.0 ? x + (command - x) * -expm1(-d->dt / d->tau) : command;
    if (d->speed_max > 0.0) {
        double lim = d->speed_max * d->dt;
        if (next > x + lim) next = x + lim;
        if (next < x - lim) next = x - lim;
    }
    double dx = next - x;
    w->position = next;
    w->speed = dx / d->dt;
    return w->position;
}

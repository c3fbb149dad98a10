/* sensors.c — load cells, electronic levels and the attitude sensor (section III.C): noise, bias,
 * quantisation, clipping and sample-and-hold. Fixed-size state, no allocation. */
#include "cdpr/sensors.h"

#include <math.h>
#include <string.h>

#define DEG CDPR_DEG

cdpr_sensors_def cdpr_default_sensors_def(void)
{
    cdpr_sensors_def d;
    memset(&d, 0, sizeof d);
    d.n_cables = 0;
    d.dt = 1e-3;
    d.seed = 1;
    /* A 10 kN load cell of accuracy class 0.05 % of full scale: sigma 5 N. */
    d.force.sigma = 5.0;
    d.force.resolution = 0.1;
    d.force.range = 10e3;
    /* A two-axis electronic level (MEMS inclinometer): 0.01 deg noise, 0.001 deg resolution. */
    d.level.sigma = 0.01 * DEG;
    d.level.resolution = 0.001 * DEG;
    d.level.range = 90.0 * DEG;
    /* A navigation-grade attitude output: 0.01 deg noise, 0.001 deg resolution. */
    d.imu.sigma = 0.01 * DEG;
    d.imu.resolution = 0.001 * DEG;
    for (int i = 0; i < CDPR_SENSORS_MAX_CABLES; ++i) {
        d.has_force[i] = 1;
        d.has_level[i] = 1;
    }
    return d;
}

static int channel_ok(const cdpr_channel_def *c)
{
    return isfinite(c->sigma) && c->sigma >= 0.0 && isfinite(c->bias) && isfinite(c->bias_sigma) &&
           c->bias_sigma >= 0.0 && isfinite(c->bias_walk) && c->bias_walk >= 0.0 && isfinite(c->resolution) &&
           c->resolution >= 0.0 && isfinite(c->range) && c->range >= 0.0 && isfinite(c->rate) && c->rate >= 0.0;
}

static void channel_init(cdpr_channel_state *st, const cdpr_channel_def *c, cdpr_rng *rng)
{
    st->held = 0.0;
    st->bias = c->bias + (c->bias_sigma > 0.0 ? c->bias_sigma * cdpr_rng_normal(rng) : 0.0);
}

cdpr_status cdpr_sensors_init(cdpr_sensors *s, const cdpr_sensors_def *def)
{
    if (!s || !def) return CDPR_ERR_INPUT;
    if (def->n_cables < 0 || def->n_cables > CDPR_SENSORS_MAX_CABLES) return CDPR_ERR_INPUT;
    if (!(def->dt > 0.0) || !isfinite(def->dt)) return CDPR_ERR_INPUT;
    if (!channel_ok(&def->force) || !channel_ok(&def->level) || !channel_ok(&def->imu)) return CDPR_ERR_INPUT;
    memset(s, 0, sizeof *s);
    s->def = *def;
    cdpr_rng_seed(&s->rng_force, def->seed, 1);
    cdpr_rng_seed(&s->rng_level, def->seed, 2);
    cdpr_rng_seed(&s->rng_imu, def->seed, 3);
    for (int i = 0; i < def->n_cables; ++i) {
        if (def->has_force[i]) channel_init(&s->force[i], &def->force, &s->rng_force);
        if (def->has_level[i]) channel_init(&s->level[i], &def->level, &s->rng_level);
    }
    for (int k = 0; k < 3; ++k) channel_init(&s->imu[k], &def->imu, &s->rng_imu);
    s->step_count = 0;
    return CDPR_OK;
}

/* 1 when a channel of this rate samples at control step k (time k dt): at k = 0 and whenever
 * the count of its sampling instants floor(t * rate) increases. With whole-number rates (the usual
 * case: 1 / dt and rate both integers in Hz) the count is floor(k R / F) in integers, exact at any k
 * (as the engine's sample instants k / f_s are); otherwise in floating point with a tolerance that holds
 * while k dt rate stays below ~1e6. */
static int sample_due(const cdpr_channel_def *c, double dt, long long k)
{
    if (c->rate <= 0.0 || c->rate * dt >= 1.0 || k == 0) return 1;
    double fs = 1.0 / dt, F = nearbyint(fs), R = nearbyint(c->rate);
    if (R == c->rate && fabs(fs - F) <= 1e-12 * F && F <= 1e12 && R >= 1.0 && (double)k < 9e18 / R) {
        long long Fi = (long long)F, Ri = (long long)R;
        return (k * Ri) / Fi > ((k - 1) * Ri) / Fi;
    }
    const double eps = 1e-9; /* keeps exact multiples (t * rate = n) from rounding down */
    double now = floor((double)k * dt * c->rate + eps);
    double before = floor((double)(k - 1) * dt * c->rate + eps);
    return now > before;
}

/* One measurement of the true value x through the channel. */
static double measure(cdpr_channel_state *st, const cdpr_channel_def *c, double period, double x, cdpr_rng *rng)
{
    if (c->bias_walk > 0.0) st->bias += c->bias_walk * sqrt(period) * cdpr_rng_normal(rng);
    double v = x + st->bias;
    if (c->sigma > 0.0) v += c->sigma * cdpr_rng_normal(rng);
    if (c->range > 0.0) v = v > c->range ? c->range : (v < -c->range ? -c->range : v);
    if (c->resolution > 0.0) v = c->resolution * nearbyint(v / c->resolution);
    return v;
}

static double sample_period(const cdpr_channel_def *c, double dt)
{
    return (c->rate <= 0.0 || c->rate * dt >= 1.0) ? dt : 1.0 / c->rate;
}

void cdpr_sensors_step(cdpr_sensors *s, const cdpr_sensor_truth *truth, cdpr_sensor_readings *out)
{
    const cdpr_sensors_def *d = &s->def;
    long long k = s->step_count;
    out->fresh_force = sample_due(&d->force, d->dt, k);
    out->fresh_level = sample_due(&d->level, d->dt, k);
    out->fresh_imu = sample_due(&d->imu, d->dt, k);
    double pf = sample_period(&d->force, d->dt), pl = sample_period(&d->level, d->dt);
    double pi = sample_period(&d->imu, d->dt);
    for (int i = 0; i < d->n_cables; ++i) {
        if (d->has_force[i] && out->fresh_force)
            s->force[i].held = measure(&s->force[i], &d->force, pf, truth->tension[i], &s->rng_force);
        if (d->has_level[i] && out->fresh_level)
            s->level[i].held = measure(&s->level[i], &d->level, pl, truth->rise[i], &s->rng_level);
        out->tension[i] = d->has_force[i] ? s->force[i].held : 0.0;
        out->rise[i] = d->has_level[i] ? s->level[i].held : 0.0;
    }
    for (int i = d->n_cables; i < CDPR_SENSORS_MAX_CABLES; ++i) out->tension[i] = out->rise[i] = 0.0;
    for (int j = 0; j < 3; ++j) {
        if (out->fresh_imu) s->imu[j].held = measure(&s->imu[j], &d->imu, pi, truth->rpy[j], &s->rng_imu);
        out->rpy[j] = s->imu[j].held;
    }
    s->step_count = k + 1;
}

double cdpr_rise_angle(cdpr_vec3 l) { return atan2(l.z, hypot(l.x, l.y)); }

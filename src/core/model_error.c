/* model_error.c — the robot as built from the robot as designed and its errors (cdpr/model_error.h). */
#include "cdpr/model_error.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cdpr/random.h"
#include "core/issues.h"

/* The smallest factor a draw may leave (1 + relative error): below it the draw is not an error but another robot. */
#define MODEL_ERROR_MIN_FACTOR 0.1

cdpr_model_error_def cdpr_default_model_error_def(void)
{
    cdpr_model_error_def d;
    memset(&d, 0, sizeof d);
    return d;
}

int cdpr_model_error_is_zero(const cdpr_model_error_def *d)
{
    return d->tower_compliance == 0.0 && d->tower_compliance_sigma == 0.0 && d->cable_modulus == 0.0 &&
           d->cable_modulus_sigma == 0.0 && d->lower_anchor_height == 0.0 && d->lower_anchor_height_sigma == 0.0 &&
           d->platform_mass == 0.0 && d->platform_mass_sigma == 0.0;
}

static int check(cdpr_issue_fn fn, void *user, const char *prefix, const char *key, double v, double lo, double hi,
                 const char *what)
{
    if (v >= lo && v <= hi) return 0;
    char path[128], msg[200];
    snprintf(path, sizeof path, "%s%s%s", prefix ? prefix : "", prefix && *prefix ? "." : "", key);
    cdpr_format_message(msg, sizeof msg, "%s, between %g and %g (got %g)", what, lo, hi, v);
    if (fn) fn(user, path, msg);
    return 1;
}

int cdpr_model_error_validate(const cdpr_model_error_def *d, const char *prefix, cdpr_issue_fn fn, void *user)
{
    const char *rel = "must be a relative error", *sig = "must be a relative standard deviation";
    int n = 0;
    n += check(fn, user, prefix, "tower_compliance", d->tower_compliance, -0.5, 1.0, rel);
    n += check(fn, user, prefix, "tower_compliance_sigma", d->tower_compliance_sigma, 0.0, 0.1, sig);
    n += check(fn, user, prefix, "cable_modulus", d->cable_modulus, -0.5, 1.0, rel);
    n += check(fn, user, prefix, "cable_modulus_sigma", d->cable_modulus_sigma, 0.0, 0.1, sig);
    n += check(fn, user, prefix, "lower_anchor_height", d->lower_anchor_height, -1.0, 1.0, "must be a height in m");
    n += check(fn, user, prefix, "lower_anchor_height_sigma", d->lower_anchor_height_sigma, 0.0, 0.1,
               "must be a standard deviation in m");
    n += check(fn, user, prefix, "platform_mass", d->platform_mass, -0.5, 1.0, rel);
    n += check(fn, user, prefix, "platform_mass_sigma", d->platform_mass_sigma, 0.0, 0.1, sig);
    return n;
}

static cdpr_status fail(char *err, size_t size, const char *key, int index, double factor)
{
    if (err && size)
        snprintf(err, size, "%s: the draw for entry %d gives a factor of %.3g, below %g: the sigma is too large for its mean",
                 key, index + 1, factor, MODEL_ERROR_MIN_FACTOR);
    return CDPR_ERR_INPUT;
}

cdpr_status cdpr_model_error_apply(const cdpr_robot_def *nominal, const cdpr_model_error_def *d, cdpr_robot_def *out,
                                   cdpr_tower_def *towers, cdpr_cable_def *cables, char *err, size_t err_size)
{
    *out = *nominal;
    cdpr_rng rt, rc, ra, rp;
    cdpr_rng_seed(&rt, d->seed, 1);
    cdpr_rng_seed(&rc, d->seed, 2);
    cdpr_rng_seed(&ra, d->seed, 3);
    cdpr_rng_seed(&rp, d->seed, 4);
    for (int j = 0; j < nominal->n_towers; ++j) {
        towers[j] = nominal->towers[j];
        double c = d->tower_compliance + d->tower_compliance_sigma * cdpr_rng_normal(&rt);
        if (!(1.0 + c >= MODEL_ERROR_MIN_FACTOR)) return fail(err, err_size, "tower_compliance_sigma", j, 1.0 + c);
        if (c != 0.0) towers[j].E = nominal->towers[j].E / (1.0 + c); /* compliance 1/(E I) times 1 + c */
    }
    for (int i = 0; i < nominal->n_cables; ++i) {
        cables[i] = nominal->cables[i];
        double e = d->cable_modulus + d->cable_modulus_sigma * cdpr_rng_normal(&rc);
        double dz = d->lower_anchor_height + d->lower_anchor_height_sigma * cdpr_rng_normal(&ra);
        if (!(1.0 + e >= MODEL_ERROR_MIN_FACTOR)) return fail(err, err_size, "cable_modulus_sigma", i, 1.0 + e);
        if (e != 0.0) cables[i].E = nominal->cables[i].E * (1.0 + e);
        if (cables[i].role != CDPR_ROLE_LOWER || dz == 0.0) continue;
        if (cables[i].tower >= 0) cables[i].height += dz;
        else cables[i].point.z += dz;
    }
    double m = d->platform_mass + d->platform_mass_sigma * cdpr_rng_normal(&rp);
    if (!(1.0 + m >= MODEL_ERROR_MIN_FACTOR)) return fail(err, err_size, "platform_mass_sigma", 0, 1.0 + m);
    if (m != 0.0) {
        out->platform.mass = nominal->platform.mass * (1.0 + m);
        for (int k = 0; k < 9; ++k) out->platform.inertia.m[k] = nominal->platform.inertia.m[k] * (1.0 + m);
    }
    out->towers = towers;
    out->cables = cables;
    return CDPR_OK;
}

/* schema_sensors.c — the `sensors` section: load cells, electronic levels and IMU (cdpr/sensors.h). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include "io/schema.h"

#define CH(field, unit_, what)                                                                                     \
    {.key = #field, .type = ST_DOUBLE, .offset = offsetof(cdpr_channel_def, field), .unit = unit_, .doc = what}
#define CHANNEL_FIELDS(u)                                                                                          \
    CH(sigma, u, "standard deviation of the white measurement noise"), CH(bias, u, "fixed bias of every reading"), \
        CH(bias_sigma, u, "std of a per-sensor calibration offset drawn once"),                                    \
        CH(bias_walk, u "/sqrt(s)", "random-walk drift of the bias"),                                             \
        CH(resolution, u, "quantisation step (0 = none)"), CH(range, u, "readings clip to +-range (0 = none)"),   \
        CH(rate, "Hz", "sampling rate (0 = every control sample; slower ones hold their value)")

static const schema_field force_fields[] = {CHANNEL_FIELDS("N")};
static const schema_field angle_fields[] = {CHANNEL_FIELDS("rad")};
static const schema_table force_table = {force_fields, 7, NULL, NULL};
static const schema_table angle_table = {angle_fields, 7, NULL, NULL};

static const schema_field sensors_fields[] = {
    {.key = "ideal", .type = ST_BOOL, .offset = offsetof(cdpr_sensors_section, ideal), .unit = "",
     .doc = "true: noise-free, bias-free, unquantised readings"},
    {.key = "seed", .type = ST_SEED, .offset = offsetof(cdpr_sensors_section, def.seed), .unit = "",
     .doc = "seed of the noise streams (same seed, same readings)"},
    {.key = "force", .type = ST_MAP, .offset = offsetof(cdpr_sensors_section, def.force), .unit = "",
     .doc = "load cell on every cable", .aux = &force_table},
    {.key = "level", .type = ST_MAP, .offset = offsetof(cdpr_sensors_section, def.level), .unit = "",
     .doc = "electronic level at every cable's platform end (rise angle)", .aux = &angle_table},
    {.key = "imu", .type = ST_MAP, .offset = offsetof(cdpr_sensors_section, def.imu), .unit = "",
     .doc = "gyroscope / IMU: roll, pitch, yaw", .aux = &angle_table},
};
static const schema_table sensors_table = {sensors_fields, 5, NULL, NULL};

static void sensors_defaults(cdpr_scenario *sc)
{
    sc->sensors.ideal = 0;
    sc->sensors.def = cdpr_default_sensors_def();
}

/* Each field of a channel at its own key. */
static int channel_validate(const cdpr_channel_def *c, const char *prefix, const char *unit, cdpr_issue_fn fn, void *user)
{
    const struct { const char *key; double v; const char *what; } f[] = {
        {"sigma", c->sigma, "must be zero (no noise) or a positive standard deviation"},
        {"bias_sigma", c->bias_sigma, "must be zero or a positive standard deviation"},
        {"bias_walk", c->bias_walk, "must be zero (no drift) or a positive rate of drift"},
        {"resolution", c->resolution, "must be zero (not quantised) or a positive step"},
        {"range", c->range, "must be zero (no clipping) or a positive range"},
        {"rate", c->rate, "must be zero (every control sample) or a positive rate in Hz"}};
    int n = 0;
    char path[96], msg[160];
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k) {
        if (f[k].v >= 0.0 && isfinite(f[k].v)) continue;
        n++;
        snprintf(path, sizeof path, "%s.%s", prefix, f[k].key);
        if (k == 5) snprintf(msg, sizeof msg, "%s (got %g)", f[k].what, f[k].v);
        else snprintf(msg, sizeof msg, "%s, in %s%s (got %g)", f[k].what, unit, k == 2 ? "/sqrt(s)" : "", f[k].v);
        if (fn) fn(user, path, msg);
    }
    return n;
}

static int sensors_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    return channel_validate(&sc->sensors.def.force, "sensors.force", "N", fn, user) +
           channel_validate(&sc->sensors.def.level, "sensors.level", "rad", fn, user) +
           channel_validate(&sc->sensors.def.imu, "sensors.imu", "rad", fn, user);
}

const schema_section schema_section_sensors = {
    .name = "sensors",
    .doc = "The measuring chain of section III.C: load cells, electronic levels, IMU.",
    .table = &sensors_table,
    .offset = offsetof(cdpr_scenario, sensors),
    .enabled_offset = -1,
    .defaults = sensors_defaults,
    .validate = sensors_validate,
};

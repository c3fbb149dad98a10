/* schema_wind.c — the `wind` section: wind pulsations on the platform (III.E, cdpr/wind.h). */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "io/schema.h"

static const schema_enum_value spectrum_values[] = {
    {"white", CDPR_WIND_WHITE}, {"davenport", CDPR_WIND_DAVENPORT}, {"kaimal", CDPR_WIND_KAIMAL}};
static const schema_enum spectrum_enum = {spectrum_values, 3};

#define W(field, t, u, what) {.key = #field, .type = t, .offset = offsetof(cdpr_wind_def, field), .unit = u, .doc = what}
static const schema_field wind_fields[] = {
    W(enabled, ST_BOOL, "", "false: no wind (default true when the section is present)"),
    W(seed, ST_SEED, "", "seed of the gusts' random phases: same seed, same wind"),
    {.key = "spectrum", .type = ST_ENUM, .offset = offsetof(cdpr_wind_def, spectrum), .unit = "",
     .doc = "white (the paper: band-limited white noise), davenport or kaimal", .aux = &spectrum_enum},
    W(mean_speed, ST_DOUBLE, "m/s", "mean wind speed U at the platform"),
    W(direction, ST_DOUBLE, "rad", "horizontal direction the wind blows toward, from +x toward +y"),
    W(turbulence_intensity, ST_DOUBLE, "", "sigma_u / U"),
    W(drag_area, ST_DOUBLE, "m^2", "platform area projected normal to the wind"),
    W(drag_coefficient, ST_DOUBLE, "", "platform drag coefficient"),
    W(air_density, ST_DOUBLE, "kg/m^3", "air density"),
    W(force_psd, ST_DOUBLE, "N^2/Hz", "one-sided PSD of a white force pulsation given directly (0 = the physical model)"),
    W(cutoff_hz, ST_DOUBLE, "Hz", "band limit of the gusts"),
    W(length_scale, ST_DOUBLE, "m", "integral length of the Davenport/Kaimal spectra (0 = the spectrum's default)"),
    W(duration, ST_DOUBLE, "s", "shortest period of the synthesised record (raised to the run's length)"),
    W(eccentricity, ST_DOUBLE, "m", "centre of pressure beside the reference point: yaw moment e F"),
    W(pressure_height, ST_DOUBLE, "m", "centre of pressure above the reference point: roll/pitch moment h F"),
    W(linearized, ST_BOOL, "", "true: F = F_mean + rho C_d A U u; false: quadratic drag"),
    W(cable_drag_coefficient, ST_DOUBLE, "", "drag coefficient of the cables (beyond the paper: half of each cable's wind drag acts on the platform); 0 = none"),
};
static const schema_table wind_table = {wind_fields, 17, NULL, NULL};

static void wind_defaults(cdpr_scenario *sc) { sc->wind = cdpr_wind_default_def(); }

static int wind_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    char err[256] = "";
    if (!(sc->wind.cable_drag_coefficient >= 0.0 && sc->wind.cable_drag_coefficient < 100.0)) {
        if (fn) fn(user, "wind.cable_drag_coefficient", "must be zero (no cable drag) or a positive drag coefficient");
        return 1;
    }
    if (cdpr_wind_validate(&sc->wind, err, sizeof err) == CDPR_OK) return 0;
    if (fn) {
        char path[96] = "wind";
        const char *colon = strstr(err, ": ");
        if (colon && colon - err < 60) snprintf(path, sizeof path, "wind.%.*s", (int)(colon - err), err);
        fn(user, path, colon ? colon + 2 : err);
    }
    return 1;
}

const schema_section schema_section_wind = {
    .name = "wind",
    .doc = "Wind pulsations acting on the platform (section III.E).",
    .table = &wind_table,
    .offset = offsetof(cdpr_scenario, wind),
    .enabled_offset = offsetof(cdpr_wind_def, enabled),
    .defaults = wind_defaults,
    .validate = wind_validate,
};

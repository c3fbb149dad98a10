/* schema_model_error.c — the `model_error` section: how the robot as built differs from the robot the
 * estimator, the controllers and the planner believe (cdpr/model_error.h). All zero by default: the robot
 * of the file is the plant's and the blocks' model. */
#include <stddef.h>

#include "io/schema.h"

#define ME(field, t, u, what) {.key = #field, .type = t, .offset = offsetof(cdpr_model_error_def, field), .unit = u, .doc = what}
static const schema_field model_error_fields[] = {
    ME(tower_compliance, ST_DOUBLE, "", "relative: 0.05 = the real towers are 5 % more compliant than the file's (E I / 1.05)"),
    ME(tower_compliance_sigma, ST_DOUBLE, "", "standard deviation of each tower's own random compliance error"),
    ME(cable_modulus, ST_DOUBLE, "", "relative: 0.1 = every real cable's E is 10 % above the file's"),
    ME(cable_modulus_sigma, ST_DOUBLE, "", "standard deviation of each cable's own random modulus error"),
    ME(lower_anchor_height, ST_DOUBLE, "m", "added to the height of every lower cable's proximal anchor"),
    ME(lower_anchor_height_sigma, ST_DOUBLE, "m", "standard deviation of each lower anchor's own random height error"),
    ME(platform_mass, ST_DOUBLE, "", "relative: 0.02 = the real platform is 2 % heavier (its inertia too)"),
    ME(platform_mass_sigma, ST_DOUBLE, "", "standard deviation of the platform's random mass error"),
    ME(seed, ST_SEED, "", "seed of the random draws (normal, one per tower, cable, lower anchor and platform)"),
};
static const schema_table model_error_table = {model_error_fields, 9, NULL, NULL};

static void model_error_defaults(cdpr_scenario *sc) { sc->model_error = cdpr_default_model_error_def(); }

static int model_error_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    return cdpr_model_error_validate(&sc->model_error, "model_error", fn, user);
}

const schema_section schema_section_model_error = {
    .name = "model_error",
    .doc = "The robot as built against the robot of the file, which the estimator, the controllers and the rest "
           "lengths are computed from; all zero = no error.",
    .table = &model_error_table,
    .offset = offsetof(cdpr_scenario, model_error),
    .enabled_offset = -1,
    .defaults = model_error_defaults,
    .validate = model_error_validate,
};

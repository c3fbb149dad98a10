/* schema_simulation.c — the `simulation` section: numerical and timing settings (cdpr/sim.h). */
#include <assert.h>
#include <stddef.h>

#include "io/schema.h"

static_assert(sizeof(cdpr_method) == sizeof(int), "enums are bound as int");
static_assert(sizeof(cdpr_rest_mode) == sizeof(int), "enums are bound as int");

static const schema_enum_value method_values[] = {
    {"dp45", CDPR_METHOD_DP45}, {"dirk", CDPR_METHOD_DIRK}, {"bdf", CDPR_METHOD_BDF}, {"arkode-dp45", CDPR_METHOD_ARK_DP45},
    {"rk43", CDPR_METHOD_RK43}, {"auto", CDPR_METHOD_AUTO}};
static const schema_enum method_enum = {method_values, 6};
static const schema_enum_value rest_values[] = {{"rigid", CDPR_REST_RIGID}, {"pretension", CDPR_REST_PRETENSION}};
static const schema_enum rest_enum = {rest_values, 2};

static const schema_field pretension_fields[] = {
    {.key = "upper", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, pretension_upper), .unit = "N",
     .doc = "reference tension of the upper cables in the tension distribution"},
    {.key = "lower", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, pretension_lower), .unit = "N",
     .doc = "reference tension of the lower cables"},
    {.key = "other", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, pretension_other), .unit = "N",
     .doc = "reference tension of the other cables"},
};
static const schema_table pretension_table = {pretension_fields, 3, NULL, NULL};

static void initial_state_after(io_binder *b, const ynode *map, const char *path, void *base)
{
    (void)b;
    (void)map;
    (void)path;
    ((cdpr_sim_def *)base)->initial_state_given = 1;
}

static int initial_state_given(const void *base) { return ((const cdpr_sim_def *)base)->initial_state_given; }

static const schema_field initial_state_fields[] = {
    {.key = "pose", .type = ST_VEC, .offset = offsetof(cdpr_sim_def, initial_pose), .n = 6, .flags = SF_REQUIRED,
     .unit = "m, rad", .type_doc = "[x, y, z, roll, pitch, yaw]", .doc = "[x, y, z, roll, pitch, yaw] of the platform origin"},
    {.key = "twist", .type = ST_VEC, .offset = offsetof(cdpr_sim_def, initial_twist), .n = 6, .unit = "m/s, rad/s",
     .type_doc = "[vx, vy, vz, wx, wy, wz]",
     .doc = "[vx, vy, vz] (world) and [wx, wy, wz] (platform frame)"},
};
static const schema_table initial_state_table = {initial_state_fields, 2, initial_state_after, initial_state_given};

static const schema_field simulation_fields[] = {
    {.key = "duration", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, duration), .unit = "s",
     .doc = "simulated time; 0 = the trajectory's duration"},
    {.key = "method", .type = ST_ENUM, .offset = offsetof(cdpr_sim_def, method), .unit = "",
     .doc = "integrator: auto (rk43 when every sample of 100 Hz or more stops the integrator, dp45 otherwise), dp45 (explicit Dormand-Prince 5(4), ode45's tableau, built in), rk43 (explicit classical Runge-Kutta 4 with a third-order error estimate, built in), arkode-dp45 (dp45 through ARKODE), dirk (ARKODE SDIRK) or bdf (CVODE)", .aux = &method_enum},
    {.key = "rtol", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, rtol), .unit = "1", .doc = "relative tolerance"},
    {.key = "atol", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, atol), .unit = "state units",
     .doc = "absolute tolerance"},
    {.key = "max_step", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, max_step), .unit = "s",
     .doc = "largest step; 0 = no limit"},
    {.key = "initial_step", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, initial_step), .unit = "s",
     .doc = "first step; 0 = automatic (1e-4)"},
    {.key = "sample_rate", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, sample_rate), .unit = "Hz",
     .doc = "rate of the sampled-data inputs (controller, sensors)"},
    {.key = "sampled_inputs", .type = ST_BOOL, .offset = offsetof(cdpr_sim_def, sampled_inputs), .unit = "",
     .doc = "true: hold the open-loop rest lengths constant between samples too"},
    {.key = "rest_lengths", .type = ST_ENUM, .offset = offsetof(cdpr_sim_def, rest_mode), .unit = "",
     .doc = "open-loop rest lengths: rigid inverse kinematics (eq. 1) or a pretensioned distribution; with sagging "
            "cables both use the catenary (`rigid`: a sagging cable's hanging length under the pretension "
            "distribution; docs/model.md)",
     .aux = &rest_enum},
    {.key = "pretension", .type = ST_MAP, .offset = 0, .unit = "N", .doc = "reference tensions by cable role",
     .aux = &pretension_table},
    {.key = "rest_table_rate", .type = ST_DOUBLE, .offset = offsetof(cdpr_sim_def, rest_table_rate), .unit = "Hz",
     .doc = "sampling of the precomputed rest-length table"},
    {.key = "initial_state", .type = ST_MAP, .offset = 0, .unit = "",
     .doc = "start from this state instead of the static equilibrium (absent: equilibrium)", .aux = &initial_state_table},
};
static const schema_table simulation_table = {simulation_fields, 12, NULL, NULL};

static void simulation_defaults(cdpr_scenario *sc) { sc->simulation = cdpr_default_sim_def(); }

static int simulation_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    return cdpr_sim_def_validate(&sc->simulation, "simulation", fn, user);
}

const schema_section schema_section_simulation = {
    .name = "simulation",
    .doc = "Numerical and timing settings of the run.",
    .table = &simulation_table,
    .offset = offsetof(cdpr_scenario, simulation),
    .enabled_offset = -1,
    .defaults = simulation_defaults,
    .validate = simulation_validate,
};

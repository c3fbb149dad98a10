/* schema_damper.c — the `damper` section: the passive torsional dynamic damper of eq. 18.
 *
 * It lands in robot.damper (so the robot's validation reports it as "robot.damper.*", which the
 * loader maps back to "damper.*"). A damper section switches the damper on unless it says
 * `enabled: false`.
 */
#include <stddef.h>

#include "io/schema.h"

static const schema_field damper_fields[] = {
    {.key = "enabled", .type = ST_BOOL, .offset = offsetof(cdpr_damper_def, enabled), .unit = "",
     .doc = "false: no damper; default true when the section is present, false when it is absent"},
    {.key = "inertia", .type = ST_DOUBLE, .offset = offsetof(cdpr_damper_def, inertia), .unit = "kg*m^2",
     .doc = "J_d about the common vertical axis (eq. 18; paper 4)"},
    {.key = "mass", .type = ST_DOUBLE, .offset = offsetof(cdpr_damper_def, mass), .unit = "kg",
     .doc = "m_d, added to the platform's mass (paper 50)"},
    {.key = "stiffness", .type = ST_DOUBLE, .offset = offsetof(cdpr_damper_def, stiffness), .unit = "N*m/rad",
     .doc = "torsion spring c_d (eq. 18; paper 3.0728)"},
    {.key = "damping", .type = ST_DOUBLE, .offset = offsetof(cdpr_damper_def, damping), .unit = "N*m*s/rad",
     .doc = "angular damping b_d (eq. 18; paper 0.6171)"},
    {.key = "transverse_inertia", .type = ST_DOUBLE, .offset = offsetof(cdpr_damper_def, transverse_inertia),
     .unit = "kg*m^2", .doc = "about the horizontal axes through the centre of mass, added to the platform's"},
};
static const schema_table damper_table = {damper_fields, 6, NULL, NULL};

static void damper_defaults(cdpr_scenario *sc) { sc->robot.damper = cdpr_default_damper_def(); }

const schema_section schema_section_damper = {
    .name = "damper",
    .struct_path = "robot.damper",
    .doc = "The torsional dynamic damper of section III.F (eq. 18), co-axial with the platform's z axis.",
    .table = &damper_table,
    .offset = offsetof(cdpr_scenario, robot.damper),
    .enabled_offset = offsetof(cdpr_damper_def, enabled),
    .defaults = damper_defaults,
};

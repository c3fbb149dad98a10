/* schema_trajectory.c — the `trajectory` section: the target path of the platform (cdpr/trajectory.h). */
#include <assert.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "io/schema.h"

static_assert(sizeof(cdpr_traj_kind) == sizeof(int), "enums are bound as int");

static const schema_enum_value kind_values[] = {{"hold", CDPR_TRAJ_HOLD},
                                                {"polyline", CDPR_TRAJ_POLYLINE},
                                                {"ellipse", CDPR_TRAJ_ELLIPSE},
                                                {"lemniscate", CDPR_TRAJ_LEMNISCATE}};
static const schema_enum kind_enum = {kind_values, 4};

static void bind_waypoints(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    cdpr_trajectory_def *t = base;
    cdpr_scenario *sc = b->sc;
    (void)f;
    if (io_expect_seq(b, node, path, "a list of points [x, y, z]") != 0) return;
    if (node->n > CDPR_TRAJ_MAX_WAYPOINTS) {
        io_error(b, node, path, "%d waypoints: at most %d are allowed", node->n, CDPR_TRAJ_MAX_WAYPOINTS);
        return;
    }
    t->n_waypoints = 0;
    t->waypoints = NULL;
    if (node->n == 0) return;
    sc->waypoints = calloc((size_t)node->n, sizeof *sc->waypoints);
    if (!sc->waypoints) { b->nomem = 1; return; }
    for (int i = 0; i < node->n; ++i) {
        char p[IO_PATH_MAX];
        double v[3] = {0, 0, 0};
        io_path_index(p, path, i + 1);
        io_mark_at(b, p, node->vals[i]);
        if (io_get_vec(b, node->vals[i], p, 3, v) != 0) continue;
        int bad = 0;
        for (int k = 0; k < 3; ++k) {
            char q[IO_PATH_MAX];
            io_path_index(q, p, k + 1);
            bad |= io_check_range(b, node->vals[i]->vals[k], q, "m", v[k]) != 0;
        }
        if (!bad) sc->waypoints[i] = cdpr_v3(v[0], v[1], v[2]);
    }
    t->waypoints = sc->waypoints;
    t->n_waypoints = node->n;
}

static void write_waypoints(io_writer *w, const schema_field *f, const void *base)
{
    const cdpr_trajectory_def *t = base;
    if (t->n_waypoints <= 0) return;
    io_w_key(w, f->key);
    fputc('\n', w->f);
    for (int i = 0; i < t->n_waypoints; ++i) {
        const cdpr_vec3 *p = &t->waypoints[i];
        double v[3] = {p->x, p->y, p->z};
        fprintf(w->f, "%*s- ", w->indent + 2, "");
        io_w_vec(w->f, v, 3);
        fputc('\n', w->f);
    }
}

static int n_waypoints(const void *base) { return ((const cdpr_trajectory_def *)base)->n_waypoints; }
static const void *waypoint_at(const void *base, int i) { return &((const cdpr_trajectory_def *)base)->waypoints[i]; }

static const schema_custom waypoints_custom = {.type_doc = "list of [x, y, z]", .bind = bind_waypoints,
                                               .write = write_waypoints, .default_doc = "[] (none)", .list = 1,
                                               .key_n = 3, .n_items = n_waypoints, .item_at = waypoint_at};

static const schema_field trajectory_fields[] = {
    {.key = "kind", .type = ST_ENUM, .offset = offsetof(cdpr_trajectory_def, kind), .unit = "",
     .doc = "path: stay at center, a blended polyline through waypoints, an ellipse or a figure-eight", .aux = &kind_enum},
    {.key = "center", .type = ST_VEC, .offset = offsetof(cdpr_trajectory_def, center), .n = 3, .unit = "m",
     .doc = "hold point; centre of the ellipse and the lemniscate"},
    {.key = "orientation", .type = ST_VEC, .offset = offsetof(cdpr_trajectory_def, rpy), .n = 3, .unit = "rad",
     .type_doc = "[roll, pitch, yaw]",
     .doc = "constant target [roll, pitch, yaw] (Tait-Bryan z-y'-x''); III.C needs zero"},
    {.key = "radius_x", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, radius_x), .unit = "m",
     .doc = "semi-axis (ellipse) or half-width (lemniscate) along x"},
    {.key = "radius_y", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, radius_y), .unit = "m",
     .doc = "semi-axis (ellipse) or half-height (lemniscate) along y"},
    {.key = "z_amplitude", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, z_amplitude), .unit = "m",
     .doc = "vertical excursion of a 3D closed path; 0 = planar"},
    {.key = "phase", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, phase), .unit = "rad",
     .doc = "where on a closed path the motion starts"},
    {.key = "laps", .type = ST_INT, .offset = offsetof(cdpr_trajectory_def, laps), .unit = "",
     .doc = "closed paths: number of laps"},
    {.key = "waypoints", .type = ST_CUSTOM, .unit = "m", .doc = "polyline: the points visited, world frame",
     .aux = &waypoints_custom},
    {.key = "blend_radius", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, blend_radius), .unit = "m",
     .doc = "polyline: radius of the arcs that round the interior corners"},
    {.key = "max_speed", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, max_speed), .unit = "m/s",
     .doc = "speed cap of the smooth speed profile (paper: 0.15)"},
    {.key = "max_accel", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, max_accel), .unit = "m/s^2",
     .doc = "acceleration cap of the speed profile"},
    {.key = "hold_start", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, hold_start), .unit = "s",
     .doc = "time at rest before moving"},
    {.key = "hold_end", .type = ST_DOUBLE, .offset = offsetof(cdpr_trajectory_def, hold_end), .unit = "s",
     .doc = "time at rest after arriving"},
};
static const schema_table trajectory_table = {trajectory_fields, 14, NULL, NULL};

static void trajectory_defaults(cdpr_scenario *sc) { sc->trajectory = cdpr_default_trajectory_def(); }

static int trajectory_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    return cdpr_trajectory_validate(&sc->trajectory, "trajectory", fn, user);
}

/* cdpr_trajectory_validate names the orientation by its struct field */
static const char *const trajectory_aliases[] = {"rpy", "orientation", NULL};

const schema_section schema_section_trajectory = {
    .name = "trajectory",
    .path_aliases = trajectory_aliases,
    .doc = "The target motion of the platform (section IV: a planar curve at 4 m, at most 0.15 m/s).",
    .table = &trajectory_table,
    .offset = offsetof(cdpr_scenario, trajectory),
    .enabled_offset = -1,
    .defaults = trajectory_defaults,
    .validate = trajectory_validate,
};

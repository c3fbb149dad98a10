/* schema_robot.c — the `robot` section: towers (eq. 7), platform, cable defaults and cables (eq. 3-4).
 *
 * Input alternatives are resolved while binding, so that the bound struct and the written file
 * hold one form only: a tower's tube (outer_diameter, wall) becomes its second moment I after
 * validation, a platform shape becomes its inertia tensor, a cable diameter becomes its area,
 * and cable_defaults are copied into every cable before the cable's own keys.
 */
#include <assert.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/schema.h"

/** Most towers and cables a file may list. */
#define IO_MAX_TOWERS 4096
#define IO_MAX_CABLES 4096

static_assert(sizeof(cdpr_cable_role) == sizeof(int), "enums are bound as int");
static_assert(sizeof(cdpr_tower_coupling) == sizeof(int), "enums are bound as int");
static_assert(sizeof(cdpr_vec3) == 3 * sizeof(double), "vectors are bound as 3 doubles");
static_assert(sizeof(cdpr_mat3) == 9 * sizeof(double), "matrices are bound as 9 doubles");

/* Scratch of the robot section while it binds. */
typedef struct robot_state {
    cdpr_cable_def tmpl;    /* cable_defaults applied over cdpr_default_cable_def */
    int have_tmpl;
    const ynode *defaults;  /* the cable_defaults mapping, for the marks of inherited keys */
} robot_state;

static int has_key(const ynode *map, const char *key) { return ymap_get(map, key) != NULL; }

/* Of two keys given together that exclude each other, the one to report: the one given by the later override
 * (the file's own keys come first), the second on a tie. */
static const char *later_key(const ynode *map, const char *a, const char *b)
{
    const ynode *na = ymap_get(map, a), *nb = ymap_get(map, b);
    return na && nb && na->origin > nb->origin ? a : b;
}

static cdpr_scenario *scenario_of(io_binder *b) { return b->sc; }

/* ---- enumerations ---- */

static const schema_enum_value coupling_values[] = {
    {"reciprocal", CDPR_TOWER_RECIPROCAL}, {"paper", CDPR_TOWER_PAPER}, {"projected", CDPR_TOWER_PROJECTED}};
static const schema_enum coupling_enum = {coupling_values, 3};
static const schema_enum_value role_values[] = {{"upper", CDPR_ROLE_UPPER}, {"lower", CDPR_ROLE_LOWER}, {"other", CDPR_ROLE_OTHER}};
static const schema_enum role_enum = {role_values, 3};
static const schema_enum_value sag_values[] = {{"none", CDPR_SAG_NONE}, {"irvine", CDPR_SAG_IRVINE}};
static const schema_enum sag_enum = {sag_values, 2};

/* ---- damping ---- */

static const schema_field damping_fields[] = {
    {.key = "linear", .type = ST_DOUBLE, .offset = offsetof(cdpr_robot_def, damping_linear), .unit = "N*s/m",
     .doc = "media damping of the translation (D of eq. 5)"},
    {.key = "angular", .type = ST_DOUBLE, .offset = offsetof(cdpr_robot_def, damping_angular), .unit = "N*m*s/rad",
     .doc = "media damping of the rotation (D of eq. 5)"},
};
static const schema_table damping_table = {damping_fields, 2, NULL, NULL};

/* ---- towers ---- */

static int tower_not_rigid(const void *base) { return !((const cdpr_tower_def *)base)->rigid; }
static int tower_rigid(const void *base) { return ((const cdpr_tower_def *)base)->rigid; }

static void tower_after(io_binder *b, const ynode *map, const char *path, void *base)
{
    cdpr_tower_def *t = base;
    int has_I = has_key(map, "I"), has_od = has_key(map, "outer_diameter"), has_wall = has_key(map, "wall");
    char p[IO_PATH_MAX];
    if (t->rigid && (has_I || has_od || has_wall)) {
        io_path_key(p, path, has_I ? "I" : (has_od ? "outer_diameter" : "wall"));
        io_error(b, ymap_get(map, has_I ? "I" : (has_od ? "outer_diameter" : "wall")), p,
                 "a rigid tower takes no I, outer_diameter or wall");
        return;
    }
    if (has_I && (has_od || has_wall)) {
        const char *key = later_key(map, has_od ? "outer_diameter" : "wall", "I");
        io_path_key(p, path, key);
        io_error(b, ymap_get(map, key), p, "give either I or outer_diameter + wall, not both");
        return;
    }
    if (has_od != has_wall) {
        io_path_key(p, path, has_od ? "wall" : "outer_diameter");
        io_error(b, map, p, "missing required key '%s' (a tube needs outer_diameter and wall)", has_od ? "wall" : "outer_diameter");
        return;
    }
    if (!t->rigid && !has_I && !has_od) {
        io_path_key(p, path, "I");
        io_error(b, map, p, "missing the tower's cross-section: give I, outer_diameter + wall, or rigid: true");
        return;
    }
    if (has_I) t->outer_diameter = t->wall = 0.0;
    if (has_od) t->I = 0.0;
}

static const schema_field tower_fields[] = {
    {.key = "base", .type = ST_VEC, .offset = offsetof(cdpr_tower_def, base), .n = 3, .flags = SF_REQUIRED, .unit = "m",
     .doc = "world position of the clamped foot"},
    {.key = "height", .type = ST_DOUBLE, .offset = offsetof(cdpr_tower_def, height), .unit = "m",
     .doc = "free length L of the cantilever (eq. 7)"},
    {.key = "E", .type = ST_DOUBLE, .offset = offsetof(cdpr_tower_def, E), .unit = "Pa", .doc = "Young's modulus of the tower"},
    {.key = "I", .type = ST_DOUBLE, .offset = offsetof(cdpr_tower_def, I), .unit = "m^4", .write_if = tower_not_rigid,
     .default_doc = "one of I, outer_diameter + wall, rigid",
     .doc = "second moment of area I_A (eq. 7)"},
    {.key = "outer_diameter", .type = ST_DOUBLE, .offset = offsetof(cdpr_tower_def, outer_diameter), .flags = SF_NOWRITE,
     .unit = "m", .default_doc = "one of I, outer_diameter + wall, rigid",
     .doc = "circular tube: outer diameter (I = pi/64 (D^4 - d^4) is computed from the tube)"},
    {.key = "wall", .type = ST_DOUBLE, .offset = offsetof(cdpr_tower_def, wall), .flags = SF_NOWRITE, .unit = "m",
     .default_doc = "with outer_diameter", .doc = "circular tube: wall thickness"},
    {.key = "rigid", .type = ST_BOOL, .offset = offsetof(cdpr_tower_def, rigid), .write_if = tower_rigid,
     .default_doc = "false", .doc = "true: the tower does not bend (reference case)"},
};
static const schema_table tower_table = {tower_fields, 7, tower_after, NULL};

static void default_tower(void *item) { *(cdpr_tower_def *)item = cdpr_default_tower_def(); }

static void bind_towers(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    cdpr_robot_def *r = base;
    cdpr_scenario *sc = scenario_of(b);
    (void)f;
    if (io_expect_seq(b, node, path, "a list of towers (mappings)") != 0) return;
    if (node->n > IO_MAX_TOWERS) {
        io_error(b, node, path, "%d towers: at most %d are allowed", node->n, IO_MAX_TOWERS);
        return;
    }
    if (node->n == 0) return;
    sc->towers = calloc((size_t)node->n, sizeof *sc->towers);
    if (!sc->towers) { b->nomem = 1; return; }
    for (int j = 0; j < node->n; ++j) {
        char p[IO_PATH_MAX];
        io_path_index(p, path, j + 1);
        sc->towers[j] = cdpr_default_tower_def();
        io_mark_at(b, p, node->vals[j]);
        io_bind_table(b, node->vals[j], p, &tower_table, &sc->towers[j]);
    }
    r->towers = sc->towers;
    r->n_towers = node->n;
}

static void write_towers(io_writer *w, const schema_field *f, const void *base)
{
    const cdpr_robot_def *r = base;
    io_w_key(w, f->key);
    if (r->n_towers == 0) {
        fputs(" []\n", w->f);
        return;
    }
    fputc('\n', w->f);
    w->indent += 4;
    for (int j = 0; j < r->n_towers; ++j) {
        w->dash = 1;
        io_write_table(w, &tower_table, &r->towers[j]);
    }
    w->indent -= 4;
}

static int n_towers(const void *base) { return ((const cdpr_robot_def *)base)->n_towers; }
static const void *tower_at(const void *base, int i) { return &((const cdpr_robot_def *)base)->towers[i]; }

static const schema_custom towers_custom = {.type_doc = "list of mappings", .bind = bind_towers, .write = write_towers,
                                            .item_table = &tower_table, .list = 1, .item_size = sizeof(cdpr_tower_def),
                                            .item_default = default_tower, .default_doc = "[] (none)",
                                            .n_items = n_towers, .item_at = tower_at};

/* ---- platform ---- */

/* Scratch of a shape mapping. */
typedef struct shape_def {
    int type;
    double radius, height;
    double size[3];
} shape_def;

enum { SHAPE_CYLINDER = 0, SHAPE_BOX = 1 };
static const schema_enum_value shape_values[] = {{"cylinder", SHAPE_CYLINDER}, {"box", SHAPE_BOX}};
static const schema_enum shape_enum = {shape_values, 2};

static const schema_field cylinder_fields[] = {
    {.key = "type", .type = ST_ENUM, .offset = offsetof(shape_def, type), .flags = SF_REQUIRED, .unit = "",
     .doc = "solid shape", .aux = &shape_enum},
    {.key = "radius", .type = ST_DOUBLE, .offset = offsetof(shape_def, radius), .flags = SF_REQUIRED, .unit = "m",
     .doc = "cylinder radius (axis z)"},
    {.key = "height", .type = ST_DOUBLE, .offset = offsetof(shape_def, height), .flags = SF_REQUIRED, .unit = "m",
     .doc = "cylinder height"},
};
static const schema_table cylinder_table = {cylinder_fields, 3, NULL, NULL};
static const schema_field box_fields[] = {
    {.key = "type", .type = ST_ENUM, .offset = offsetof(shape_def, type), .flags = SF_REQUIRED, .unit = "",
     .doc = "solid shape", .aux = &shape_enum},
    {.key = "size", .type = ST_VEC, .offset = offsetof(shape_def, size), .n = 3, .flags = SF_REQUIRED, .unit = "m",
     .doc = "box sides along x, y, z"},
};
static const schema_table box_table = {box_fields, 2, NULL, NULL};

static void bind_shape(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    cdpr_platform_def *pl = base;
    char p[IO_PATH_MAX], parent[IO_PATH_MAX];
    (void)f;
    if (node->kind != YNODE_MAP) {
        io_error(b, node, path, "expected a mapping {type: cylinder, radius, height} or {type: box, size}; got %s",
                 ynode_kind_phrase(node));
        return;
    }
    shape_def s;
    memset(&s, 0, sizeof s);
    s.type = -1;
    const ynode *type = ymap_get(node, "type");
    io_path_key(p, path, "type");
    if (!type) {
        io_error(b, node, p, "missing required key 'type' (cylinder or box)");
        return;
    }
    if (io_get_enum(b, type, p, &shape_enum, &s.type) != 0) return;
    io_bind_table(b, node, path, s.type == SHAPE_CYLINDER ? &cylinder_table : &box_table, &s);
    int ok = 1;
    if (s.type == SHAPE_CYLINDER) {
        const char *keys[2] = {"radius", "height"};
        double vals[2] = {s.radius, s.height};
        for (int k = 0; k < 2; ++k)
            if (has_key(node, keys[k]) && !(vals[k] > 0.0)) {
                io_path_key(p, path, keys[k]);
                io_error(b, ymap_get(node, keys[k]), p, "must be positive, in m (got %g)", vals[k]);
                ok = 0;
            }
        ok = ok && has_key(node, "radius") && has_key(node, "height");
        if (ok && pl->mass > 0.0) pl->inertia = cdpr_cylinder_inertia(pl->mass, s.radius, s.height);
    } else {
        for (int k = 0; k < 3; ++k) ok = ok && s.size[k] > 0.0;
        if (has_key(node, "size") && !ok) {
            io_path_key(p, path, "size");
            io_error(b, ymap_get(node, "size"), p, "box sides must be positive, in m");
        }
        if (ok && pl->mass > 0.0) pl->inertia = cdpr_box_inertia(pl->mass, s.size[0], s.size[1], s.size[2]);
    }
    /* (a non-positive mass is reported by the validation; the default tensor stays meanwhile)
     * problems with the resulting tensor are reported at the shape */
    snprintf(parent, sizeof parent, "%s", path);
    io_path_parent(parent);
    io_path_key(p, parent, "inertia");
    io_mark_at(b, p, node);
}

static void bind_inertia(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    cdpr_platform_def *pl = base;
    const char *what = "[Ixx, Iyy, Izz] (principal) or a 3x3 nested list [[Ixx, Ixy, Ixz], [...], [...]]";
    if (io_expect_seq(b, node, path, what) != 0) return;
    int nested = node->n == 3, flat = node->n == 3;
    for (int i = 0; i < node->n; ++i) {
        nested = nested && node->vals[i]->kind == YNODE_SEQ;
        flat = flat && node->vals[i]->kind == YNODE_SCALAR;
    }
    double J[9] = {0};
    int bad = 0;
    char p[IO_PATH_MAX];
    if (flat) {
        for (int i = 0; i < 3; ++i) {
            io_path_index(p, path, i + 1);
            bad |= io_get_double(b, node->vals[i], p, &J[4 * i]) != 0 ||
                   io_check_range(b, node->vals[i], p, f->unit, J[4 * i]) != 0;
        }
    } else if (nested) {
        for (int i = 0; i < 3; ++i) {
            io_path_index(p, path, i + 1);
            int row_bad = io_get_vec(b, node->vals[i], p, 3, &J[3 * i]) != 0;
            for (int k = 0; k < 3 && !row_bad; ++k) {
                char q[IO_PATH_MAX];
                io_path_index(q, p, k + 1);
                row_bad |= io_check_range(b, node->vals[i]->vals[k], q, f->unit, J[3 * i + k]) != 0;
            }
            bad |= row_bad;
        }
    } else {
        io_error(b, node, path, "expected %s", what);
        return;
    }
    if (!bad) memcpy(pl->inertia.m, J, sizeof J);
}

static void write_inertia(io_writer *w, const schema_field *f, const void *base)
{
    const cdpr_platform_def *pl = base;
    io_w_key(w, f->key);
    fputs(" [", w->f);
    for (int i = 0; i < 3; ++i) {
        if (i) fputs(", ", w->f);
        io_w_vec(w->f, &pl->inertia.m[3 * i], 3);
    }
    fputs("]\n", w->f);
}

static const schema_custom inertia_custom = {.type_doc = "3x3 nested list, or [Ixx, Iyy, Izz]", .bind = bind_inertia,
                                             .write = write_inertia, .default_doc = "one of inertia, shape",
                                             .key_type = CDPR_KEY_MATRIX, .key_n = 9};
static const schema_table *const shape_tables[] = {&cylinder_table, &box_table, NULL};
static const schema_custom shape_custom = {.type_doc = "{type: cylinder, radius, height} or {type: box, size: [sx, sy, sz]}",
                                           .bind = bind_shape, .default_doc = "one of inertia, shape",
                                           .alt_tables = shape_tables};

static void platform_after(io_binder *b, const ynode *map, const char *path, void *base)
{
    char p[IO_PATH_MAX];
    (void)base;
    int has_inertia = has_key(map, "inertia"), has_shape = has_key(map, "shape");
    if (has_inertia && has_shape) {
        const char *key = later_key(map, "inertia", "shape");
        io_path_key(p, path, key);
        io_error(b, ymap_get(map, key), p, "give either inertia or shape, not both");
    } else if (!has_inertia && !has_shape) {
        io_path_key(p, path, "inertia");
        io_error(b, map, p, "missing the platform's inertia: give inertia or shape");
    }
}

static const schema_field platform_fields[] = {
    {.key = "mass", .type = ST_DOUBLE, .offset = offsetof(cdpr_platform_def, mass), .flags = SF_REQUIRED, .unit = "kg",
     .doc = "platform mass m (without the damper)"},
    {.key = "com", .type = ST_VEC, .offset = offsetof(cdpr_platform_def, com), .n = 3, .unit = "m",
     .doc = "centre of mass in the platform frame"},
    {.key = "inertia", .type = ST_CUSTOM, .offset = offsetof(cdpr_platform_def, inertia), .unit = "kg*m^2",
     .doc = "inertia tensor about the centre of mass, platform axes", .aux = &inertia_custom},
    {.key = "shape", .type = ST_CUSTOM, .flags = SF_NOWRITE, .unit = "m",
     .doc = "solid body whose inertia (for the given mass) is used instead of inertia", .aux = &shape_custom},
};
static const schema_table platform_table = {platform_fields, 4, platform_after, NULL};

/* ---- cables ---- */

static void bind_diameter(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    cdpr_cable_def *c = base;
    double d;
    (void)f;
    if (io_get_double(b, node, path, &d) != 0 || io_check_range(b, node, path, "m", d) != 0) return;
    if (!(d > 0.0)) {
        io_error(b, node, path, "must be positive, in m (got %g)", d);
        return;
    }
    c->area = 0.25 * CDPR_PI * d * d;
    if (!(c->area > 0.0)) {
        io_error(b, node, path, "%g m is too thin: the cross-section pi d^2 / 4 is 0 in double precision", d);
        return;
    }
    char parent[IO_PATH_MAX], p[IO_PATH_MAX];
    snprintf(parent, sizeof parent, "%s", path);
    io_path_parent(parent);
    io_path_key(p, parent, "area");
    io_mark_at(b, p, node);
}

static const schema_custom diameter_custom = {.type_doc = "number", .bind = bind_diameter, .default_doc = "(area's default)",
                                              .key_type = CDPR_KEY_NUMBER};

static void both_diameter_area(io_binder *b, const ynode *map, const char *path)
{
    if (has_key(map, "diameter") && has_key(map, "area")) {
        char p[IO_PATH_MAX];
        const char *key = later_key(map, "diameter", "area");
        io_path_key(p, path, key);
        io_error(b, ymap_get(map, key), p, "give either diameter or area, not both");
    }
}

/* The keys shared by cable_defaults and every cable. */
#define CABLE_PROPERTY_FIELDS                                                                                            \
    {.key = "E", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, E), .unit = "Pa",                                 \
     .doc = "Young's modulus of the cable (eq. 4)"},                                                                     \
    {.key = "eta", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, eta), .unit = "Pa*s",                           \
     .doc = "dynamic viscosity of the cable material (eq. 4)"},                                                          \
    {.key = "diameter", .type = ST_CUSTOM, .offset = offsetof(cdpr_cable_def, area), .flags = SF_NOWRITE, .unit = "m",   \
     .doc = "rope diameter: sets area = pi d^2 / 4", .aux = &diameter_custom},                                           \
    {.key = "area", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, area), .unit = "m^2",                          \
     .doc = "cross-section S (eq. 4); give diameter or area"},                                                           \
    {.key = "activation_a", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, act_a), .unit = "1",                   \
     .doc = "activation offset a of eq. 3"},                                                                             \
    {.key = "activation_b", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, act_b), .unit = "1/m",                 \
     .doc = "activation slope b of eq. 3"},                                                                              \
    {.key = "force_min", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, f_min), .unit = "N",                      \
     .doc = "lowest admissible tension (checks only)"},                                                                  \
    {.key = "force_max", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, f_max), .unit = "N",                      \
     .doc = "highest admissible tension (checks only); 0 = none"},                                                       \
    {.key = "sag", .type = ST_ENUM, .offset = offsetof(cdpr_cable_def, sag), .unit = "",                                 \
     .doc = "none: massless straight cable (the paper); irvine: hangs under its weight, Irvine's elastic catenary",      \
     .aux = &sag_enum},                                                                                                  \
    {.key = "density", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, density), .unit = "kg/m^3",                 \
     .doc = "rope density: weight per length density * area * g (with sag irvine)"}

static void cable_defaults_after(io_binder *b, const ynode *map, const char *path, void *base)
{
    (void)base;
    both_diameter_area(b, map, path);
}

static void default_cable(void *item) { *(cdpr_cable_def *)item = cdpr_default_cable_def(); }

static const schema_field cable_default_fields[] = {CABLE_PROPERTY_FIELDS};
static const schema_table cable_defaults_table = {cable_default_fields, 10, cable_defaults_after, NULL};

static void bind_cable_defaults(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    robot_state *st = b->state;
    (void)base;
    (void)f;
    st->tmpl = cdpr_default_cable_def();
    st->have_tmpl = 1;
    io_bind_table(b, node, path, &cable_defaults_table, &st->tmpl);
    if (node->kind == YNODE_MAP) st->defaults = node;
}

static const schema_custom cable_defaults_custom = {.type_doc = "mapping", .bind = bind_cable_defaults,
                                                    .item_table = &cable_defaults_table,
                                                    .item_size = sizeof(cdpr_cable_def),
                                                    .item_default = default_cable};

static int cable_index(const cdpr_scenario *sc, const void *base) { return (int)((const cdpr_cable_def *)base - sc->cables); }

static int valid_name(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > 32) return 0;
    for (; *s; ++s)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') || *s == '_' || *s == '-'))
            return 0;
    return 1;
}

static void bind_name(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    (void)f;
    if (node->kind != YNODE_SCALAR || ynode_is_null(node)) {
        io_error(b, node, path, "expected a name, got %s", ynode_kind_phrase(node));
        return;
    }
    if (!valid_name(node->text)) {
        io_error(b, node, path, "'%s': a name has 1 to 32 letters, digits, '_' or '-'", node->text);
        return;
    }
    struct cdpr_scenario_marks *m = b->marks;
    int i = cable_index(b->sc, base);
    if (i < 0 || i >= m->n_cable_names) return;
    free(m->cable_names[i]);
    m->cable_names[i] = malloc(node->len + 1);
    if (!m->cable_names[i]) { b->nomem = 1; return; }
    memcpy(m->cable_names[i], node->text, node->len + 1);
}

static void write_name(io_writer *w, const schema_field *f, const void *base)
{
    const char *name = cdpr_scenario_cable_name(w->sc, cable_index(w->sc, base));
    if (!name) return;
    io_w_key(w, f->key);
    fprintf(w->f, " %s\n", name);
}

static void bind_tower_index(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    cdpr_cable_def *c = base;
    int k;
    (void)f;
    if (io_get_int(b, node, path, &k) != 0) return;
    if (k < 1) {
        io_error(b, node, path, "tower %d: towers are numbered from 1", k);
        return;
    }
    c->tower = k - 1;
}

static void write_tower_index(io_writer *w, const schema_field *f, const void *base)
{
    const cdpr_cable_def *c = base;
    io_w_key(w, f->key);
    fprintf(w->f, " %d\n", c->tower + 1);
}

static int on_tower(const void *base) { return ((const cdpr_cable_def *)base)->tower >= 0; }
static int on_point(const void *base) { return ((const cdpr_cable_def *)base)->tower < 0; }

static const schema_custom name_custom = {.type_doc = "name", .bind = bind_name, .write = write_name, .default_doc = "none",
                                          .key_type = CDPR_KEY_NAME};
static const schema_custom tower_index_custom = {.type_doc = "integer (1-based)", .bind = bind_tower_index,
                                                 .write = write_tower_index, .default_doc = "one of tower, point",
                                                 .key_type = CDPR_KEY_INTEGER};

static void cable_after(io_binder *b, const ynode *map, const char *path, void *base)
{
    char p[IO_PATH_MAX];
    (void)base;
    both_diameter_area(b, map, path);
    int has_tower = has_key(map, "tower"), has_height = has_key(map, "height"), has_point = has_key(map, "point");
    if (has_tower && has_point) {
        const char *key = later_key(map, "tower", "point"); /* the one an override added, if any */
        io_path_key(p, path, key);
        io_error(b, ymap_get(map, key), p, "give either tower + height or point, not both");
    } else if (has_tower && !has_height) {
        io_path_key(p, path, "height");
        io_error(b, map, p, "missing required key 'height' (the anchor's height above the tower's base)");
    } else if (has_height && !has_tower) {
        io_path_key(p, path, "height");
        io_error(b, ymap_get(map, "height"), p,
                 has_point ? "is the anchor's height on a tower, and this cable's anchor is a point: give tower instead of point"
                           : "is the anchor's height on a tower: give tower too");
    } else if (!has_tower && !has_point) {
        io_path_key(p, path, "tower");
        io_error(b, map, p, "missing the proximal anchor: give tower + height, or point");
    }
}

/* A cable's optional swivel pulley: present = enabled (written back only then). */
static void pulley_after(io_binder *b, const ynode *map, const char *path, void *base)
{
    (void)b;
    (void)map;
    (void)path;
    ((cdpr_pulley_def *)base)->enabled = 1;
}

static int pulley_given(const void *base) { return ((const cdpr_pulley_def *)base)->enabled; }

static const schema_field pulley_fields[] = {
    {.key = "radius", .type = ST_DOUBLE, .offset = offsetof(cdpr_pulley_def, radius), .flags = SF_REQUIRED, .unit = "m",
     .doc = "radius of the rope's centre line on the pulley"},
    {.key = "axis", .type = ST_VEC, .offset = offsetof(cdpr_pulley_def, axis), .n = 3, .unit = "1",
     .doc = "swivel axis through the anchor, along the rope as it arrives from the winch (default: up the tower)"},
    {.key = "winch", .type = ST_VEC, .offset = offsetof(cdpr_pulley_def, winch), .n = 3, .flags = SF_REQUIRED, .unit = "m",
     .doc = "world point where the rope leaves the winch; the run winch -> pulley -> platform stretches"},
};
static const schema_table pulley_table = {pulley_fields, 3, pulley_after, pulley_given};

static const schema_field cable_fields[] = {
    {.key = "name", .type = ST_CUSTOM, .unit = "", .doc = "optional label (letters, digits, '_', '-')", .aux = &name_custom},
    {.key = "role", .type = ST_ENUM, .offset = offsetof(cdpr_cable_def, role), .unit = "",
     .doc = "lower cables feed the estimator (III.C), upper cables the compensation (III.D)", .aux = &role_enum},
    {.key = "tower", .type = ST_CUSTOM, .offset = offsetof(cdpr_cable_def, tower), .unit = "", .write_if = on_tower,
     .doc = "tower holding the proximal anchor, 1 = the first tower listed", .aux = &tower_index_custom},
    {.key = "height", .type = ST_DOUBLE, .offset = offsetof(cdpr_cable_def, height), .unit = "m", .write_if = on_tower,
     .default_doc = "required with tower", .doc = "height of the proximal anchor above the tower's base"},
    {.key = "point", .type = ST_VEC, .offset = offsetof(cdpr_cable_def, point), .n = 3, .unit = "m", .write_if = on_point,
     .default_doc = "one of tower, point", .doc = "fixed proximal anchor a_i in the world frame (instead of tower + height)"},
    {.key = "distal", .type = ST_VEC, .offset = offsetof(cdpr_cable_def, distal), .n = 3, .flags = SF_REQUIRED, .unit = "m",
     .doc = "distal anchor b_i in the platform frame (eq. 1)"},
    {.key = "pulley", .type = ST_MAP, .offset = offsetof(cdpr_cable_def, pulley), .unit = "",
     .doc = "the proximal anchor is a swivel pulley's entry point, the rope running on to a winch (absent: a point "
            "anchor; docs/model.md, Pulleys)", .aux = &pulley_table},
    CABLE_PROPERTY_FIELDS,
};
static const schema_table cable_table = {cable_fields, 17, cable_after, NULL};

/* A cable's keys that come from cable_defaults are marked at the default, and their problems are reported at
 * robot.cable_defaults.<key> (once, not once per cable). */
static void inherit_marks(io_binder *b, const ynode *defaults, const char *cable_path)
{
    if (!defaults) return;
    for (int k = 0; k < defaults->n; ++k) {
        const ynode *key = defaults->keys[k], *v = defaults->vals[k];
        if (!key || !key->text) continue;
        char p[IO_PATH_MAX], alias[IO_PATH_MAX];
        io_path_key(p, cable_path, strcmp(key->text, "diameter") == 0 ? "area" : key->text);
        io_path_key(alias, "robot.cable_defaults", key->text);
        if (io_marks_add_alias(b->marks, p, alias, v->origin, v->line, v->col) != 0) b->nomem = 1;
    }
}

static void bind_cables(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    cdpr_robot_def *r = base;
    cdpr_scenario *sc = scenario_of(b);
    robot_state *st = b->state;
    (void)f;
    if (io_expect_seq(b, node, path, "a list of cables (mappings)") != 0) return;
    if (node->n == 0) {
        io_error(b, node, path, "a robot needs at least one cable");
        return;
    }
    if (node->n > IO_MAX_CABLES) {
        io_error(b, node, path, "%d cables: at most %d are allowed", node->n, IO_MAX_CABLES);
        return;
    }
    sc->cables = calloc((size_t)node->n, sizeof *sc->cables);
    b->marks->cable_names = calloc((size_t)node->n, sizeof *b->marks->cable_names);
    if (!sc->cables || !b->marks->cable_names) { b->nomem = 1; return; }
    b->marks->n_cable_names = node->n;
    cdpr_cable_def tmpl = st->have_tmpl ? st->tmpl : cdpr_default_cable_def();
    for (int i = 0; i < node->n; ++i) {
        char p[IO_PATH_MAX];
        io_path_index(p, path, i + 1);
        sc->cables[i] = tmpl;
        io_mark_at(b, p, node->vals[i]);
        inherit_marks(b, st->defaults, p);
        io_bind_table(b, node->vals[i], p, &cable_table, &sc->cables[i]);
    }
    r->cables = sc->cables;
    r->n_cables = node->n;
    for (int i = 0; i < node->n; ++i)
        for (int k = 0; k < i; ++k) {
            const char *a = b->marks->cable_names[i], *c = b->marks->cable_names[k];
            if (a && c && strcmp(a, c) == 0) {
                char p[IO_PATH_MAX], q[IO_PATH_MAX];
                io_path_index(q, path, i + 1);
                io_path_key(p, q, "name");
                io_error(b, ymap_get(node->vals[i], "name"), p, "name '%s' is already used by cable %d", a, k + 1);
                break;
            }
        }
}

static void write_cables(io_writer *w, const schema_field *f, const void *base)
{
    const cdpr_robot_def *r = base;
    io_w_key(w, f->key);
    fputc('\n', w->f);
    w->indent += 4;
    for (int i = 0; i < r->n_cables; ++i) {
        w->dash = 1;
        io_write_table(w, &cable_table, &r->cables[i]);
    }
    w->indent -= 4;
}

static int n_cables(const void *base) { return ((const cdpr_robot_def *)base)->n_cables; }
static const void *cable_at(const void *base, int i) { return &((const cdpr_robot_def *)base)->cables[i]; }

static const schema_custom cables_custom = {.type_doc = "list of mappings", .bind = bind_cables, .write = write_cables,
                                            .item_table = &cable_table, .list = 1, .item_size = sizeof(cdpr_cable_def),
                                            .item_default = default_cable, .n_items = n_cables, .item_at = cable_at};

/* ---- the section ---- */

static const schema_field robot_fields[] = {
    {.key = "gravity", .type = ST_VEC, .offset = offsetof(cdpr_robot_def, gravity), .n = 3, .unit = "m/s^2",
     .doc = "gravitational acceleration, world frame"},
    {.key = "damping", .type = ST_MAP, .offset = 0, .unit = "", .doc = "media damping D of eq. 5", .aux = &damping_table},
    {.key = "tower_coupling", .type = ST_ENUM, .offset = offsetof(cdpr_robot_def, tower_coupling), .unit = "",
     .doc = "how tower bending enters the cables: reciprocal (from one energy: symmetric stiffness, energy conserved), "
            "paper (III.B: elongation = deflection along the cable's horizontal direction; examples/paper.yaml), "
            "or projected (the reciprocal stretch, the force along the undeformed cable); docs/model.md",
     .aux = &coupling_enum},
    {.key = "towers", .type = ST_CUSTOM, .unit = "", .doc = "the towers, numbered from 1 in this order", .aux = &towers_custom},
    {.key = "platform", .type = ST_MAP, .offset = offsetof(cdpr_robot_def, platform), .flags = SF_REQUIRED, .unit = "",
     .doc = "the rigid platform", .aux = &platform_table},
    {.key = "cable_defaults", .type = ST_CUSTOM, .flags = SF_NOWRITE, .unit = "",
     .doc = "cable properties applied to every cable before its own keys", .aux = &cable_defaults_custom},
    {.key = "cables", .type = ST_CUSTOM, .flags = SF_REQUIRED, .unit = "",
     .doc = "the cables, numbered from 1 in this order (cable1 ... in the CSV)", .aux = &cables_custom},
};
static const schema_table robot_table = {robot_fields, 7, NULL, NULL};

static void robot_defaults(cdpr_scenario *sc) { sc->robot = cdpr_default_robot_def(); }

/* What the model's own validation leaves open and a scenario cannot mean: a cable that is taut only when stretched
 * (or compressed) by more than a metre is no tension-only cable (eq. 3 switches at a stretch of a/b; the paper's
 * robot: 25 um). The value further from the usual is named. */
static int activation_validate(const cdpr_robot_def *r, cdpr_issue_fn fn, void *user)
{
    int n = 0;
    for (int i = 0; i < r->n_cables; ++i) {
        const cdpr_cable_def *c = &r->cables[i];
        if (!(c->act_b > 0.0) || !isfinite(c->act_b) || !isfinite(c->act_a)) continue; /* reported by the model */
        double at = c->act_a / c->act_b;
        if (fabs(at) <= 1.0) continue;
        double off_a = fabs(c->act_a) > 100.0 ? log10(fabs(c->act_a) / 100.0) : 0.0;
        double off_b = c->act_b < 100.0 ? log10(100.0 / c->act_b) : 0.0;
        char path[IO_PATH_MAX], msg[256];
        snprintf(path, sizeof path, "robot.cables[%d].%s", i + 1, off_b > off_a ? "activation_b" : "activation_a");
        char stretch[48];
        if (isfinite(at)) snprintf(stretch, sizeof stretch, "%.3g m", at);
        else snprintf(stretch, sizeof stretch, "%s1e308 m", at > 0 ? "more than " : "less than -");
        snprintf(msg, sizeof msg,
                 "the cable would become taut at a stretch of activation_a / activation_b = %s (eq. 3): it must be "
                 "within 1 m of its rest length (the paper's robot: 25 um)", stretch);
        if (fn) fn(user, path, msg);
        n++;
    }
    return n;
}

/* A bending tower's stiffness E I (eq. 7) must be a positive number, not one that underflows to zero. */
static int bending_validate(const cdpr_robot_def *r, cdpr_issue_fn fn, void *user)
{
    int n = 0;
    for (int j = 0; j < r->n_towers; ++j) {
        const cdpr_tower_def *t = &r->towers[j];
        double I = t->I > 0.0 ? t->I : cdpr_tube_second_moment(t->outer_diameter, t->wall);
        if (t->rigid || !(t->E > 0.0) || !(I > 0.0) || t->E * I > 0.0) continue; /* the others are the model's to report */
        char path[IO_PATH_MAX];
        snprintf(path, sizeof path, "robot.towers[%d].E", j + 1);
        if (fn) fn(user, path, "the bending stiffness E I of eq. 7 is 0 in double precision: the tower would not resist bending");
        n++;
    }
    return n;
}

static int robot_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    return cdpr_robot_validate(&sc->robot, "robot", fn, user) + activation_validate(&sc->robot, fn, user) +
           bending_validate(&sc->robot, fn, user);
}

/* One form per tower in the bound struct: I (from the tube if needed), no tube; nothing for a rigid one. */
static void robot_finish(cdpr_scenario *sc)
{
    for (int j = 0; j < sc->robot.n_towers; ++j) {
        cdpr_tower_def *t = &sc->towers[j];
        if (t->rigid) t->I = 0.0;
        else if (t->I == 0.0) t->I = cdpr_tube_second_moment(t->outer_diameter, t->wall);
        t->outer_diameter = t->wall = 0.0;
    }
}

const schema_section schema_section_robot = {
    .name = "robot",
    .doc = "The robot: towers, platform and cables (section III). A file without `robot:` whose top level holds "
           "these keys is a robot file.",
    .table = &robot_table,
    .offset = offsetof(cdpr_scenario, robot),
    .required = 1,
    .enabled_offset = -1,
    .state_size = sizeof(robot_state),
    .defaults = robot_defaults,
    .validate = robot_validate,
    .finish = robot_finish,
};

/* scenario.c — loading a scenario: parse, robot-file wrapping, overrides, binding, validation.
 *
 * The steps of a load, each a function below:
 *   1. parse the text into a tree (yaml_tree.c); syntax errors stop here;
 *   2. a robot file (robot keys at the top, no `robot:`) is wrapped into {robot: ...};
 *   3. the --set overrides are grafted into the tree (override.c);
 *   4. every section is bound through its schema table (schema_bind.c), recording source marks;
 *   5. the bound structs are validated by their modules (cdpr_robot_validate, ...), and each
 *      reported path is mapped back to a line and column through the marks;
 *   6. everything collected is reported, sorted by position; a clean scenario is normalised.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/override.h"
#include "io/read_file.h"
#include "io/schema.h"

extern const char cdpr_embedded_paper_yaml[];

#define SCHEMA_ENTRY(name) &schema_section_##name,
const schema_section *const schema_sections[] = {CDPR_SCHEMA_SECTIONS(SCHEMA_ENTRY) NULL};
#undef SCHEMA_ENTRY

const char *cdpr_paper_scenario_yaml(void) { return cdpr_embedded_paper_yaml; }

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p) memcpy(p, s, n);
    return p;
}

static int is_section_name(const char *key)
{
    for (int s = 0; schema_sections[s]; ++s)
        if (strcmp(schema_sections[s]->name, key) == 0) return 1;
    return 0;
}

static int is_robot_key(const char *key)
{
    const schema_table *t = schema_section_robot.table;
    for (int i = 0; i < t->n_fields; ++i)
        if (strcmp(t->fields[i].key, key) == 0) return 1;
    return 0;
}

/* Step 2: {towers, cables, ..., trajectory: ...} -> {robot: {towers, cables, ...}, trajectory: ...}. */
static ynode *wrap_robot_file(ynode *root, io_diags *d)
{
    if (ymap_index(root, "robot") >= 0) return root;
    int robot_keys = 0;
    for (int i = 0; i < root->n; ++i)
        robot_keys += root->keys[i] && root->keys[i]->text && is_robot_key(root->keys[i]->text);
    if (robot_keys == 0) return root;
    ynode *wrapper = ynode_new(YNODE_MAP, root->origin, root->line, root->col);
    ynode *robot = ynode_new(YNODE_MAP, root->origin, root->line, root->col);
    ynode *key = ynode_new_scalar("robot", 5, 1, root->origin, root->line, root->col);
    if (!wrapper || !robot || !key || ynode_append(wrapper, key, robot) != 0) {
        ynode_free(wrapper);
        ynode_free(robot);
        ynode_free(key);
        d->nomem = 1;
        return root;
    }
    for (int i = 0; i < root->n; ++i) {
        ynode *k = root->keys[i];
        int section = k && k->text && is_section_name(k->text);
        if (ynode_append(section ? wrapper : robot, k, root->vals[i]) != 0) {
            d->nomem = 1; /* the entry is dropped; the load fails with "out of memory" */
            ynode_free(k);
            ynode_free(root->vals[i]);
        }
    }
    free(root->keys);
    free(root->vals);
    free(root);
    return wrapper;
}

/* Step 3. */
static void apply_overrides(io_override *ovs, int n, ynode *root, io_diags *d)
{
    for (int i = 0; i < n; ++i)
        if (ovs[i].ok) io_override_apply(&ovs[i], root, d);
}

/* Step 4. */
static void bind_sections(io_binder *b, const ynode *root)
{
    cdpr_scenario *sc = b->sc;
    const char *names[32];
    int n = 0;
    for (int s = 0; schema_sections[s] && n < 31; ++s) names[n++] = schema_sections[s]->name;
    names[n] = NULL;
    io_check_keys(b, root, "", names);
    for (int s = 0; schema_sections[s]; ++s)
        if (schema_sections[s]->defaults) schema_sections[s]->defaults(sc);
    for (int s = 0; schema_sections[s]; ++s) {
        const schema_section *sec = schema_sections[s];
        char *base = (char *)sc + sec->offset;
        const ynode *node = ymap_get(root, sec->name);
        if (!node) {
            if (sec->required) io_error(b, root, sec->name, "missing required section '%s'", sec->name);
            continue;
        }
        io_mark_at(b, sec->name, node);
        if (sec->enabled_offset >= 0 && node->kind == YNODE_MAP) {
            int one = 1;
            memcpy(base + sec->enabled_offset, &one, sizeof one);
        }
        b->state = sec->state_size ? calloc(1, sec->state_size) : NULL;
        if (sec->state_size && !b->state) {
            b->nomem = 1;
            continue;
        }
        io_bind_table(b, node, sec->name, sec->table, base);
        free(b->state);
        b->state = NULL;
    }
}

static int starts_segment(const char *path, const char *prefix, size_t n)
{
    return strncmp(path, prefix, n) == 0 && (path[n] == '\0' || path[n] == '.' || path[n] == '[');
}

/* A field the section's validation names differently: "trajectory.rpy" -> "trajectory.orientation". */
static void apply_alias(const schema_section *sec, char *path)
{
    size_t n = strlen(sec->name);
    if (!sec->path_aliases || !starts_segment(path, sec->name, n) || path[n] != '.') return;
    for (int a = 0; sec->path_aliases[a] && sec->path_aliases[a + 1]; a += 2) {
        const char *from = sec->path_aliases[a], *to = sec->path_aliases[a + 1];
        size_t m = strlen(from);
        if (starts_segment(path + n + 1, from, m)) {
            char rest[IO_PATH_MAX];
            snprintf(rest, sizeof rest, "%s", path + n + 1 + m);
            snprintf(path + n + 1, IO_PATH_MAX - n - 1, "%s%s", to, rest);
            return;
        }
    }
}

/* The path a section's validation uses ("robot.damper.mass") -> the path in the file ("damper.mass"). */
static void file_path(const char *path, char *out)
{
    snprintf(out, IO_PATH_MAX, "%s", path);
    for (int s = 0; schema_sections[s]; ++s) {
        const char *sp = schema_sections[s]->struct_path;
        size_t n = sp ? strlen(sp) : 0;
        if (n && starts_segment(path, sp, n)) {
            snprintf(out, IO_PATH_MAX, "%s%s", schema_sections[s]->name, path + n);
            break;
        }
    }
    for (int s = 0; schema_sections[s]; ++s) apply_alias(schema_sections[s], out);
}

/* Step 5: one validation issue -> one diagnostic at the field's (or its nearest parent's) position. */
static void on_issue(void *user, const char *path, const char *message)
{
    io_binder *b = user;
    char p[IO_PATH_MAX], q[IO_PATH_MAX];
    file_path(path, q);
    io_marks_user_path(b->marks, q, p); /* robot.cables[3].E inherited from robot.cable_defaults.E */
    for (int i = 0; i < b->n_err; ++i)
        if (io_path_related(p, b->err_paths[i])) return; /* a consequence of a problem already reported */
    for (int i = 0; i < b->diags->n; ++i)
        if (strcmp(b->diags->items[i].path, p) == 0) return; /* one problem per key (every cable has the default) */
    const io_mark *m = NULL;
    io_marks_find(b->marks, q, &m);
    if (m) io_diag_add(b->diags, m->origin, m->line, m->col, p, "%s", message);
    else io_diag_add(b->diags, IO_ORIGIN_NONE, 0, 0, p, "%s", message);
}

static void validate_sections(io_binder *b)
{
    for (int s = 0; schema_sections[s]; ++s)
        if (schema_sections[s]->validate) schema_sections[s]->validate(b->sc, on_issue, b);
}

static void finish_sections(cdpr_scenario *sc)
{
    for (int s = 0; schema_sections[s]; ++s)
        if (schema_sections[s]->finish) schema_sections[s]->finish(sc);
}

/* Step 1 and the checks of the document as a whole; returns the root mapping or NULL. */
static ynode *parse_document(const char *text, size_t length, io_diags *d)
{
    ytree_place place = {IO_ORIGIN_FILE, 0, 0};
    ynode *root = NULL;
    if (ytree_parse(text, length, &place, d, &root) != 0) return NULL;
    if (!root || ynode_is_null(root)) {
        io_diag_add(d, IO_ORIGIN_FILE, root ? root->line : 1, root ? root->col : 1, "",
                    "empty document: expected a mapping of sections (robot, trajectory, simulation, output, damper) "
                    "or the keys of a robot");
        ynode_free(root);
        return NULL;
    }
    if (root->kind != YNODE_MAP) {
        io_diag_add(d, root->origin, root->line, root->col, "",
                    "expected a mapping of sections (robot, trajectory, simulation, output, damper), got %s",
                    ynode_kind_phrase(root));
        ynode_free(root);
        return NULL;
    }
    return root;
}

static void binder_free(io_binder *b)
{
    for (int i = 0; i < b->n_err; ++i) free(b->err_paths[i]);
    free(b->err_paths);
    free(b->state);
}

cdpr_status cdpr_scenario_load_string(const char *name, const char *text, size_t length, const char *const *overrides,
                                      int n_overrides, cdpr_scenario *out, cdpr_diag_fn diag, void *user)
{
    memset(out, 0, sizeof *out);
    if (length > ((size_t)16 << 20)) {
        if (diag) diag(user, name ? name : "<string>", 0, 0, "", "the text is too large: scenarios are at most 16 MiB");
        return CDPR_ERR_INPUT;
    }
    io_diags d;
    memset(&d, 0, sizeof d);
    out->source = dup_string(name ? name : "<string>");
    out->marks = calloc(1, sizeof *out->marks);
    io_override *ovs = n_overrides > 0 ? calloc((size_t)n_overrides, sizeof *ovs) : NULL;
    if (!out->source || !out->marks || (n_overrides > 0 && !ovs)) {
        free(ovs);
        cdpr_scenario_free(out);
        return CDPR_ERR_NOMEM;
    }
    ynode *root = text ? parse_document(text, length, &d) : NULL;
    for (int i = 0; i < n_overrides; ++i) io_override_parse(overrides[i], i + 1, &ovs[i], &d);

    io_binder b;
    memset(&b, 0, sizeof b);
    b.sc = out;
    b.diags = &d;
    b.marks = out->marks;
    if (root) {
        root = wrap_robot_file(root, &d);
        apply_overrides(ovs, n_overrides, root, &d);
        bind_sections(&b, root);
        validate_sections(&b);
    }
    ynode_free(root);
    for (int i = 0; i < n_overrides; ++i) io_override_free(&ovs[i]);
    free(ovs);

    int nomem = d.nomem || b.nomem;
    int failed = d.n > 0 || nomem || !text;
    io_diag_emit(&d, out->source, diag, user);
    io_diag_free(&d);
    binder_free(&b);
    if (failed) {
        cdpr_scenario_free(out);
        return nomem ? CDPR_ERR_NOMEM : CDPR_ERR_INPUT;
    }
    finish_sections(out);
    return CDPR_OK;
}

cdpr_status cdpr_scenario_load_file(const char *path, const char *const *overrides, int n_overrides, cdpr_scenario *out,
                                    cdpr_diag_fn diag, void *user)
{
    memset(out, 0, sizeof *out);
    /* a scenario is a few kB; refuse anything past 16 MiB before parsing it (also endless inputs) */
    size_t len = 0;
    cdpr_status why = CDPR_OK;
    char msg[256];
    char *buf = io_read_file(path, (size_t)16 << 20, &len, &why, msg, sizeof msg);
    if (!buf) {
        if (why == CDPR_ERR_INPUT) snprintf(msg, sizeof msg, "the file is too large: scenario files are at most 16 MiB");
        if (diag && why != CDPR_ERR_NOMEM) diag(user, path, 0, 0, "", msg);
        return why;
    }
    cdpr_status st = cdpr_scenario_load_string(path, buf, len, overrides, n_overrides, out, diag, user);
    free(buf);
    return st;
}

int cdpr_scenario_locate_in(const cdpr_scenario *sc, const char *path, const char **file, int *line, int *col)
{
    char p[IO_PATH_MAX];
    const io_mark *m = NULL;
    file_path(path, p);
    int found = sc ? io_marks_find(sc->marks, p, &m) : -1;
    if (file) *file = m && m->origin >= 1 ? "--set" : (sc && sc->source ? sc->source : "");
    if (line) *line = m ? m->line : 0;
    if (col) *col = m ? m->col : 0;
    return found == 1;
}

int cdpr_scenario_locate(const cdpr_scenario *sc, const char *path, int *line, int *col)
{
    return cdpr_scenario_locate_in(sc, path, NULL, line, col);
}

const char *cdpr_scenario_cable_name(const cdpr_scenario *sc, int i)
{
    if (!sc || !sc->marks || i < 0 || i >= sc->marks->n_cable_names) return NULL;
    return sc->marks->cable_names[i];
}

void cdpr_scenario_write_schema(FILE *out) { io_write_reference(out); }

void cdpr_scenario_free(cdpr_scenario *sc)
{
    if (!sc) return;
    free(sc->source);
    free(sc->towers);
    free(sc->cables);
    free(sc->waypoints);
    if (sc->marks) {
        io_marks_free(sc->marks);
        free(sc->marks);
    }
    memset(sc, 0, sizeof *sc);
}

/* schema_bind.c — the strict binder: YAML nodes -> C structs through the schema tables.
 *
 * Numbers must be plain decimal scalars fully consumed by strtod and finite; integers are
 * digits only; booleans are true/false; enumerations are one of their names; lists have exact
 * lengths; mappings have only known keys, each once. Every problem is reported, none stops the
 * binding of the other fields.
 */
#include <errno.h>
#include <stdint.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/issues.h"
#include "io/schema.h"

void io_path_key(char *out, const char *parent, const char *key)
{
    snprintf(out, IO_PATH_MAX, "%s%s%s", parent, parent[0] ? "." : "", key);
}

void io_path_index(char *out, const char *parent, int index) { snprintf(out, IO_PATH_MAX, "%s[%d]", parent, index); }

static void remember_error_path(io_binder *b, const char *path)
{
    if (b->n_err == b->cap_err) {
        int cap = b->cap_err ? 2 * b->cap_err : 16;
        char **p = realloc(b->err_paths, (size_t)cap * sizeof *p);
        if (!p) { b->nomem = 1; return; }
        b->err_paths = p;
        b->cap_err = cap;
    }
    size_t n = strlen(path) + 1;
    char *copy = malloc(n);
    if (!copy) { b->nomem = 1; return; }
    memcpy(copy, path, n);
    b->err_paths[b->n_err++] = copy;
}

void io_error(io_binder *b, const ynode *at, const char *path, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    cdpr_format_message_v(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (at)
        io_diag_add(b->diags, at->origin, at->line, at->col, path, "%s", msg);
    else
        io_diag_add(b->diags, IO_ORIGIN_NONE, 0, 0, path, "%s", msg);
    remember_error_path(b, path);
}

void io_mark_at(io_binder *b, const char *path, const ynode *at)
{
    if (io_marks_add(b->marks, path, at->origin, at->line, at->col) != 0) b->nomem = 1;
}

/* ---- scalars ---- */

static int is_yaml_special_float(const char *s)
{
    if (*s == '+' || *s == '-') s++;
    const char *const names[] = {".inf", ".Inf", ".INF", ".nan", ".NaN", ".NAN", "inf", "nan", "infinity", "Infinity"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i)
        if (strcmp(s, names[i]) == 0) return 1;
    return 0;
}

/* Only digits, one sign per mantissa/exponent, '.', 'e', 'E' may appear in a number. */
static int decimal_chars_only(const char *s)
{
    for (; *s; ++s)
        if (!((*s >= '0' && *s <= '9') || *s == '.' || *s == 'e' || *s == 'E' || *s == '+' || *s == '-')) return 0;
    return 1;
}

static int expect_plain_scalar(io_binder *b, const ynode *n, const char *path, const char *what)
{
    if (n->kind != YNODE_SCALAR) {
        io_error(b, n, path, "expected %s, got %s", what, ynode_kind_phrase(n));
        return -1;
    }
    if (!n->plain) {
        io_error(b, n, path, "expected %s, got the quoted string \"%s\" (write it without quotes)", what, n->text);
        return -1;
    }
    if (n->len == 0 || ynode_is_null(n)) {
        io_error(b, n, path, "expected %s, got an empty value", what);
        return -1;
    }
    return 0;
}

int io_get_double(io_binder *b, const ynode *n, const char *path, double *out)
{
    if (n->poisoned) return -1;
    if (expect_plain_scalar(b, n, path, "a number") != 0) return -1;
    const char *s = n->text;
    if (is_yaml_special_float(s)) {
        io_error(b, n, path, "'%s' is not allowed: values must be finite numbers", s);
        return -1;
    }
    const char *digits = (*s == '+' || *s == '-') ? s + 1 : s;
    if (digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
        io_error(b, n, path, "'%s': hexadecimal numbers are not allowed, write a decimal number", s);
        return -1;
    }
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s) {
        io_error(b, n, path, "'%s' is not a number", s);
        return -1;
    }
    if (*end != '\0') {
        io_error(b, n, path, "'%s' is not a number: unexpected '%s' after '%.*s' (values are plain SI numbers, no units)", s,
                 end, (int)(end - s), s);
        return -1;
    }
    if (!decimal_chars_only(s) || !isfinite(v)) {
        io_error(b, n, path, "'%s' is not a finite decimal number", s);
        return -1;
    }
    *out = v;
    return 0;
}

int io_get_int(io_binder *b, const ynode *n, const char *path, int *out)
{
    if (n->poisoned) return -1;
    if (expect_plain_scalar(b, n, path, "an integer") != 0) return -1;
    const char *s = n->text, *p = s;
    if (*p == '+' || *p == '-') p++;
    int ok = *p != '\0';
    for (const char *q = p; *q; ++q) ok = ok && *q >= '0' && *q <= '9';
    if (!ok) {
        io_error(b, n, path, "expected an integer, got '%s'", s);
        return -1;
    }
    errno = 0;
    long v = strtol(s, NULL, 10);
    if (errno == ERANGE || v > INT_MAX || v < INT_MIN) {
        io_error(b, n, path, "'%s' is out of the range of an integer", s);
        return -1;
    }
    *out = (int)v;
    return 0;
}

int io_get_bool(io_binder *b, const ynode *n, const char *path, int *out)
{
    if (n->poisoned) return -1;
    if (expect_plain_scalar(b, n, path, "true or false") != 0) return -1;
    if (strcmp(n->text, "true") == 0) *out = 1;
    else if (strcmp(n->text, "false") == 0) *out = 0;
    else {
        io_error(b, n, path, "expected true or false, got '%s'", n->text);
        return -1;
    }
    return 0;
}

int io_expect_seq(io_binder *b, const ynode *n, const char *path, const char *what)
{
    if (n->poisoned) return -1;
    if (n->kind != YNODE_SEQ) {
        io_error(b, n, path, "expected %s, got %s", what, ynode_kind_phrase(n));
        return -1;
    }
    return 0;
}

int io_get_vec(io_binder *b, const ynode *n, const char *path, int count, double *out)
{
    char what[64];
    if (count == 3) snprintf(what, sizeof what, "a list of 3 numbers [x, y, z]");
    else snprintf(what, sizeof what, "a list of %d numbers", count);
    if (io_expect_seq(b, n, path, what) != 0) return -1;
    if (n->n != count) {
        io_error(b, n, path, "expected %s, got %d number%s", what, n->n, n->n == 1 ? "" : "s");
        return -1;
    }
    int bad = 0;
    for (int k = 0; k < count; ++k) {
        char p[IO_PATH_MAX];
        io_path_index(p, path, k + 1);
        bad |= io_get_double(b, n->vals[k], p, &out[k]) != 0;
    }
    return bad ? -1 : 0;
}

static void enum_list(const schema_enum *e, char *out, size_t size)
{
    size_t len = 0;
    out[0] = '\0';
    for (int i = 0; i < e->n && len < size; ++i)
        len += (size_t)snprintf(out + len, size - len, "%s%s", i ? ", " : "", e->values[i].name);
}

int io_get_enum(io_binder *b, const ynode *n, const char *path, const schema_enum *e, int *out)
{
    if (n->poisoned) return -1;
    char names[256];
    enum_list(e, names, sizeof names);
    if (n->kind != YNODE_SCALAR || ynode_is_null(n)) {
        io_error(b, n, path, "expected one of: %s; got %s", names, ynode_kind_phrase(n));
        return -1;
    }
    for (int i = 0; i < e->n; ++i)
        if (strcmp(n->text, e->values[i].name) == 0) {
            *out = e->values[i].value;
            return 0;
        }
    io_error(b, n, path, "unknown value '%s' (allowed: %s)", n->text, names);
    return -1;
}

const char *io_enum_name(const schema_enum *e, int value)
{
    for (int i = 0; i < e->n; ++i)
        if (e->values[i].value == value) return e->values[i].name;
    return "?";
}

/* ---- mappings ---- */

/* Levenshtein distance of two short strings (capped at 99 for long ones). */
static int edit_distance(const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b);
    if (na > 40 || nb > 40) return 99;
    int row[41];
    for (size_t j = 0; j <= nb; ++j) row[j] = (int)j;
    for (size_t i = 1; i <= na; ++i) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= nb; ++j) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[nb];
}

void io_check_keys(io_binder *b, const ynode *map, const char *path, const char *const *allowed)
{
    char list[512];
    size_t len = 0;
    list[0] = '\0';
    for (int i = 0; allowed[i] && len < sizeof list; ++i)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", allowed[i]);
    for (int i = 0; i < map->n; ++i) {
        const ynode *k = map->keys[i];
        if (!k || k->poisoned || !k->text) continue;
        char p[IO_PATH_MAX];
        io_path_key(p, path, k->text);
        int first = ymap_index(map, k->text);
        if (first != i) {
            const ynode *f = map->keys[first];
            io_error(b, k, p, "duplicate key '%s' (first given at line %d, column %d)", k->text, f->line, f->col);
            continue;
        }
        int known = 0, best = 99;
        const char *suggestion = NULL;
        for (int j = 0; allowed[j]; ++j) {
            if (strcmp(allowed[j], k->text) == 0) { known = 1; break; }
            int dist = edit_distance(allowed[j], k->text);
            if (dist < best) { best = dist; suggestion = allowed[j]; }
        }
        if (known) continue;
        if (suggestion && best <= 2 && best < (int)strlen(k->text))
            io_error(b, k, p, "unknown key '%s' (did you mean '%s'?); allowed keys: %s", k->text, suggestion, list);
        else
            io_error(b, k, p, "unknown key '%s'; allowed keys: %s", k->text, list);
    }
}

#define IO_MAX_TABLE_KEYS 64

static void table_keys(const schema_table *t, const char **keys)
{
    int n = t->n_fields < IO_MAX_TABLE_KEYS ? t->n_fields : IO_MAX_TABLE_KEYS;
    for (int i = 0; i < n; ++i) keys[i] = t->fields[i].key;
    keys[n] = NULL;
}

void io_bind_table(io_binder *b, const ynode *map, const char *path, const schema_table *t, void *base)
{
    if (map->poisoned) return;
    const char *keys[IO_MAX_TABLE_KEYS + 1];
    table_keys(t, keys);
    if (map->kind != YNODE_MAP) {
        char list[512];
        size_t len = 0;
        list[0] = '\0';
        for (int i = 0; keys[i] && len < sizeof list; ++i)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", keys[i]);
        io_error(b, map, path, "expected a mapping with keys %s; got %s", list, ynode_kind_phrase(map));
        return;
    }
    io_check_keys(b, map, path, keys);
    for (int i = 0; i < t->n_fields; ++i) {
        const schema_field *f = &t->fields[i];
        char p[IO_PATH_MAX];
        io_path_key(p, path, f->key);
        const ynode *v = ymap_get(map, f->key);
        if (!v) {
            if (f->flags & SF_REQUIRED) io_error(b, map, p, "missing required key '%s'", f->key);
            continue;
        }
        io_mark_at(b, p, v);
        io_bind_field(b, v, p, f, base);
    }
    if (t->after) t->after(b, map, path, base);
}

int io_check_range(io_binder *b, const ynode *n, const char *path, const char *unit, double v)
{
    if (!unit) return 0;
    if (strcmp(unit, "m") == 0 && !(fabs(v) <= CDPR_SCENARIO_MAX_LENGTH)) {
        io_error(b, n, path, "%g m is out of range: lengths and coordinates are at most %g m (100 km) in magnitude", v,
                 CDPR_SCENARIO_MAX_LENGTH);
        return -1;
    }
    if (strcmp(unit, "s") == 0 && !(fabs(v) <= CDPR_SCENARIO_MAX_TIME)) {
        io_error(b, n, path, "%g s is out of range: times are at most %g s (116 days)", v, CDPR_SCENARIO_MAX_TIME);
        return -1;
    }
    if (strcmp(unit, "kg") == 0 && !(fabs(v) <= CDPR_SCENARIO_MAX_MASS)) {
        io_error(b, n, path, "%g kg is out of range: masses are at most %g kg", v, CDPR_SCENARIO_MAX_MASS);
        return -1;
    }
    if (strcmp(unit, "kg*m^2") == 0 && !(fabs(v) <= CDPR_SCENARIO_MAX_INERTIA)) {
        io_error(b, n, path, "%g kg*m^2 is out of range: moments of inertia are at most %g kg*m^2", v, CDPR_SCENARIO_MAX_INERTIA);
        return -1;
    }
    return 0;
}

void io_bind_field(io_binder *b, const ynode *node, const char *path, const schema_field *f, void *base)
{
    char *target = (char *)base + f->offset;
    if (node->poisoned) return;
    switch (f->type) {
    case ST_DOUBLE: {
        double v;
        if (io_get_double(b, node, path, &v) == 0 && io_check_range(b, node, path, f->unit, v) == 0)
            memcpy(target, &v, sizeof v);
        break;
    }
    case ST_SEED: {
        if (node->poisoned || expect_plain_scalar(b, node, path, "an unsigned integer") != 0) break;
        const char *t = node->text;
        int ok = *t != '\0';
        for (const char *q = t; *q; ++q) ok = ok && *q >= '0' && *q <= '9';
        errno = 0;
        unsigned long long v = ok ? strtoull(t, NULL, 10) : 0;
        if (!ok || errno == ERANGE) {
            io_error(b, node, path, "expected an unsigned integer below 2^64, got '%s'", t);
            break;
        }
        uint64_t u = (uint64_t)v;
        memcpy(target, &u, sizeof u);
        break;
    }
    case ST_INT:
    case ST_BOOL:
    case ST_ENUM: {
        int v;
        int rc = f->type == ST_INT    ? io_get_int(b, node, path, &v)
                 : f->type == ST_BOOL ? io_get_bool(b, node, path, &v)
                                      : io_get_enum(b, node, path, (const schema_enum *)f->aux, &v);
        if (rc == 0) memcpy(target, &v, sizeof v);
        break;
    }
    case ST_VEC: {
        double v[16];
        if (f->n <= 16 && io_get_vec(b, node, path, f->n, v) == 0) {
            int bad = 0;
            for (int k = 0; k < f->n; ++k) {
                char p[IO_PATH_MAX];
                io_path_index(p, path, k + 1);
                bad |= io_check_range(b, node->vals[k], p, f->unit, v[k]) != 0;
            }
            if (!bad) memcpy(target, v, (size_t)f->n * sizeof v[0]);
        }
        break;
    }
    case ST_MAP: io_bind_table(b, node, path, (const schema_table *)f->aux, target); break;
    case ST_CUSTOM: {
        const schema_custom *c = f->aux;
        if (c->bind) c->bind(b, node, path, base, f);
        break;
    }
    }
}

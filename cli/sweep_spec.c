/* sweep_spec.c — the study file of `cdpr sweep`: read strictly (cdpr_yaml_read), checked key by key, and
 * expanded into runs: run index -> the overrides that make its scenario (docs/sweep.md). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cdpr/random.h"
#include "sweep.h"

enum { STUDY_FILE_LIMIT = 16 << 20 };
/* Most runs in one study: past this the table and the records would not fit one folder sensibly. */
#define SWEEP_MAX_RUNS 10000000L
#define FNV0 14695981039346656037ull

/* ---- a growable string ---- */
typedef struct sbuf {
    char *p;
    size_t n, cap;
    int nomem;
} sbuf;

static void sb_add(sbuf *b, const char *s, size_t n)
{
    if (b->nomem) return;
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 64;
        while (cap < b->n + n + 1) cap *= 2;
        char *q = realloc(b->p, cap);
        if (!q) {
            b->nomem = 1;
            return;
        }
        b->p = q;
        b->cap = cap;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = '\0';
}
static void sb_puts(sbuf *b, const char *s) { sb_add(b, s, strlen(s)); }

/* A plain scalar that can stand inside a flow collection as it is. */
static int flow_safe(const char *t)
{
    if (!t[0] || strchr("-?!&*|>'\"%@`", t[0])) return 0;
    for (const char *q = t; *q; ++q)
        if (strchr(",[]{}:#", *q) || (unsigned char)*q < 0x20) return 0;
    return t[strlen(t) - 1] != ' ';
}

static void sb_quoted(sbuf *b, const char *t)
{
    sb_puts(b, "\"");
    for (const unsigned char *q = (const unsigned char *)t; *q; ++q) {
        char esc[8];
        if (*q == '"' || *q == '\\') {
            esc[0] = '\\';
            esc[1] = (char)*q;
            sb_add(b, esc, 2);
        } else if (*q < 0x20) {
            snprintf(esc, sizeof esc, "\\x%02x", *q);
            sb_puts(b, esc);
        } else {
            sb_add(b, (const char *)q, 1);
        }
    }
    sb_puts(b, "\"");
}

/* Writes node n as one-line YAML flow text that the loader reads back to the same node. */
static void sb_flow(sbuf *b, const cdpr_yaml_node *n, int top)
{
    switch (n->kind) {
    case CDPR_YAML_SCALAR:
        if (n->plain && (top || flow_safe(n->text)))
            sb_puts(b, n->text);
        else
            sb_quoted(b, n->text);
        break;
    case CDPR_YAML_LIST:
        sb_puts(b, "[");
        for (int i = 0; i < n->n; ++i) {
            if (i) sb_puts(b, ", ");
            sb_flow(b, &n->vals[i], 0);
        }
        sb_puts(b, "]");
        break;
    case CDPR_YAML_MAP:
        sb_puts(b, "{");
        for (int i = 0; i < n->n; ++i) {
            if (i) sb_puts(b, ", ");
            sb_flow(b, &n->keys[i], 0);
            sb_puts(b, ": ");
            sb_flow(b, &n->vals[i], 0);
        }
        sb_puts(b, "}");
        break;
    }
}

/* ---- reading values ---- */

typedef struct parser {
    sweep_spec *spec;
    sweep_diag *d;
    int nomem;
} parser;

#define BAD(P, N, KEY, ...) sweep_report((P)->d, (P)->spec->file, (N)->line, (N)->col, (KEY), __VA_ARGS__)

static const char *kind_phrase(const cdpr_yaml_node *n)
{
    return n->kind == CDPR_YAML_MAP ? "a mapping" : n->kind == CDPR_YAML_LIST ? "a list" : "a scalar";
}

static int is_scalar(const cdpr_yaml_node *n) { return n->kind == CDPR_YAML_SCALAR; }

static int get_double(parser *p, const cdpr_yaml_node *n, const char *key, double *out)
{
    if (!is_scalar(n) || !n->plain) {
        BAD(p, n, key, "expected a number, got %s", is_scalar(n) ? "a quoted string" : kind_phrase(n));
        return -1;
    }
    char *end;
    errno = 0;
    double v = strtod(n->text, &end);
    if (end == n->text || *end || errno == ERANGE || !isfinite(v)) {
        BAD(p, n, key, "expected a finite number, got '%s'", n->text);
        return -1;
    }
    *out = v;
    return 0;
}

static int get_long(parser *p, const cdpr_yaml_node *n, const char *key, long min, long max, long *out)
{
    int ok = is_scalar(n) && n->plain && n->text[0];
    for (const char *q = ok ? n->text : ""; *q; ++q) ok = ok && *q >= '0' && *q <= '9';
    errno = 0;
    long v = ok ? strtol(n->text, NULL, 10) : 0;
    if (!ok || errno == ERANGE || v < min || v > max) {
        BAD(p, n, key, "expected a whole number from %ld to %ld, got %s%s%s", min, max, is_scalar(n) ? "'" : "",
            is_scalar(n) ? n->text : kind_phrase(n), is_scalar(n) ? "'" : "");
        return -1;
    }
    *out = v;
    return 0;
}

static int get_u64(parser *p, const cdpr_yaml_node *n, const char *key, uint64_t *out)
{
    int ok = is_scalar(n) && n->plain && n->text[0];
    for (const char *q = ok ? n->text : ""; *q; ++q) ok = ok && *q >= '0' && *q <= '9';
    errno = 0;
    unsigned long long v = ok ? strtoull(n->text, NULL, 10) : 0;
    if (!ok || errno == ERANGE) {
        BAD(p, n, key, "expected an unsigned integer below 2^64, got %s", is_scalar(n) ? n->text : kind_phrase(n));
        return -1;
    }
    *out = (uint64_t)v;
    return 0;
}

/* A dotted key (vary, set, seeds): a non-empty scalar. */
static int get_key(parser *p, const cdpr_yaml_node *n, const char *where, const char **out)
{
    if (!is_scalar(n) || !n->text[0]) {
        BAD(p, n, where, "expected a dotted key such as wind.seed, got %s", is_scalar(n) ? "an empty key" : kind_phrase(n));
        return -1;
    }
    *out = n->text;
    return 0;
}

/* Reports duplicate keys of a mapping; returns their number. */
static int check_duplicates(parser *p, const cdpr_yaml_node *map, const char *where)
{
    int bad = 0;
    for (int i = 0; i < map->n; ++i)
        for (int j = 0; j < i; ++j)
            if (is_scalar(&map->keys[i]) && is_scalar(&map->keys[j]) && !strcmp(map->keys[i].text, map->keys[j].text)) {
                BAD(p, &map->keys[i], where, "duplicate key '%s' (first given at line %d, column %d)", map->keys[i].text,
                    map->keys[j].line, map->keys[j].col);
                bad++;
                break;
            }
    return bad;
}

static int check_known(parser *p, const cdpr_yaml_node *map, const char *where, const char *const *known, int n_known,
                       const char *expected)
{
    int bad = 0;
    for (int i = 0; i < map->n; ++i) {
        int ok = 0;
        for (int k = 0; k < n_known && is_scalar(&map->keys[i]); ++k) ok = ok || !strcmp(map->keys[i].text, known[k]);
        if (!ok) {
            BAD(p, &map->keys[i], where, "unknown key '%s' (expected %s)", is_scalar(&map->keys[i]) ? map->keys[i].text : "?",
                expected);
            bad++;
        }
    }
    return bad;
}

static char *flow_text(parser *p, const cdpr_yaml_node *n)
{
    sbuf b = {0};
    sb_flow(&b, n, 1);
    if (b.nomem || !b.p) {
        free(b.p);
        p->nomem = 1;
        return NULL;
    }
    return b.p;
}

/* A number the study generates, as the run will use it: rounded to 15 significant digits, then written
 * in the fewest digits (so 0.1 + 2 * 0.1 is 0.3, and the table shows exactly what the run used). */
static double round15(double v)
{
    char buf[CDPR_FORMAT_MAX];
    if (cdpr_format_double(buf, v, 15) < 0) return v;
    return strtod(buf, NULL);
}

static char *number_text(double v)
{
    char buf[48];
    sweep_format_number(v, buf, sizeof buf);
    return sweep_strdup(buf);
}

/* ---- sections ---- */

static int parse_sets(parser *p, const cdpr_yaml_node *map, const char *where, sweep_set **out, int *n_out)
{
    if (map->kind != CDPR_YAML_MAP) {
        BAD(p, map, where, "expected a mapping of dotted keys to values, e.g. {simulation.duration: 20}, got %s",
            kind_phrase(map));
        return -1;
    }
    int bad = check_duplicates(p, map, where);
    *out = calloc((size_t)(map->n ? map->n : 1), sizeof **out);
    if (!*out) return p->nomem = 1, -1;
    int n = 0;
    for (int i = 0; i < map->n; ++i) {
        const char *key;
        if (get_key(p, &map->keys[i], where, &key) != 0) { bad++; continue; }
        sweep_set *s = &(*out)[n++];
        s->key = sweep_strdup(key);
        s->key_line = map->keys[i].line;
        s->key_col = map->keys[i].col;
        s->value.text = flow_text(p, &map->vals[i]);
        s->value.line = map->vals[i].line;
        s->value.col = map->vals[i].col;
        if (!s->key || !s->value.text) p->nomem = 1;
    }
    *n_out = n;
    return bad || p->nomem ? -1 : 0;
}

static int parse_cases(parser *p, const cdpr_yaml_node *list)
{
    sweep_spec *sp = p->spec;
    if (list->kind != CDPR_YAML_LIST || list->n == 0) {
        BAD(p, list, "cases", "expected a non-empty list of {name: ..., set: {key: value, ...}}, got %s",
            list->kind == CDPR_YAML_LIST ? "an empty list" : kind_phrase(list));
        return -1;
    }
    sp->cases = calloc((size_t)list->n, sizeof *sp->cases);
    if (!sp->cases) return p->nomem = 1, -1;
    int bad = 0;
    static const char *const known[] = {"name", "set"};
    for (int i = 0; i < list->n; ++i) {
        const cdpr_yaml_node *c = &list->vals[i];
        char where[64];
        snprintf(where, sizeof where, "cases[%d]", i + 1);
        if (c->kind != CDPR_YAML_MAP) {
            BAD(p, c, where, "expected {name: ..., set: {key: value, ...}}, got %s", kind_phrase(c));
            bad++;
            continue;
        }
        bad += check_duplicates(p, c, where) + check_known(p, c, where, known, 2, "name or set");
        const cdpr_yaml_node *name = NULL, *set = NULL;
        for (int k = 0; k < c->n; ++k) {
            if (!is_scalar(&c->keys[k])) continue;
            if (!strcmp(c->keys[k].text, "name")) name = &c->vals[k];
            if (!strcmp(c->keys[k].text, "set")) set = &c->vals[k];
        }
        sweep_case *cs = &sp->cases[sp->n_cases++];
        cs->line = c->line;
        cs->col = c->col;
        if (!name || !is_scalar(name) || !name->text[0]) {
            BAD(p, name ? name : c, where, "every case needs a name (a non-empty text: its value in the column case)");
            bad++;
        } else {
            cs->name = sweep_strdup(name->text);
            for (int j = 0; j < i && cs->name; ++j)
                if (sp->cases[j].name && !strcmp(sp->cases[j].name, cs->name)) {
                    BAD(p, name, where, "case name '%s' given twice (first at line %d)", cs->name, sp->cases[j].line);
                    bad++;
                }
        }
        if (set) {
            char w2[80];
            snprintf(w2, sizeof w2, "%s.set", where);
            if (parse_sets(p, set, w2, &cs->sets, &cs->n_sets) != 0) bad++;
        }
    }
    return bad || p->nomem ? -1 : 0;
}

/* vary: KEY: {from: a, to: b, step: s | count: n [, scale: linear | log]} */
static int parse_range(parser *p, const cdpr_yaml_node *m, const char *where, sweep_key *k)
{
    static const char *const known[] = {"from", "to", "step", "count", "scale"};
    int bad = check_duplicates(p, m, where) + check_known(p, m, where, known, 5, "from, to, step, count or scale");
    const cdpr_yaml_node *from = NULL, *to = NULL, *step = NULL, *count = NULL, *scale = NULL;
    for (int i = 0; i < m->n; ++i) {
        if (!is_scalar(&m->keys[i])) continue;
        const char *t = m->keys[i].text;
        const cdpr_yaml_node *v = &m->vals[i];
        if (!strcmp(t, "from")) from = v;
        else if (!strcmp(t, "to")) to = v;
        else if (!strcmp(t, "step")) step = v;
        else if (!strcmp(t, "count")) count = v;
        else if (!strcmp(t, "scale")) scale = v;
    }
    if (bad) return -1;
    if (!to || (!step == !count)) {
        BAD(p, m, where, "a range needs from, to and exactly one of step or count");
        return -1;
    }
    double a, b, s = 0;
    long n = 0;
    int log_scale = 0;
    if (get_double(p, from, where, &a) || get_double(p, to, where, &b)) return -1;
    if (scale) {
        if (!is_scalar(scale) || (strcmp(scale->text, "linear") && strcmp(scale->text, "log"))) {
            BAD(p, scale, where, "scale: expected linear or log");
            return -1;
        }
        log_scale = !strcmp(scale->text, "log");
    }
    if (step) {
        if (get_double(p, step, where, &s)) return -1;
        if (log_scale) {
            BAD(p, scale, where, "scale: log goes with count (a number of values), not with step");
            return -1;
        }
        if (s == 0 || (b - a) * s < 0) {
            BAD(p, step, where, "step %g never goes from %g to %g", s, a, b);
            return -1;
        }
        double q = (b - a) / s;
        if (!(q < 1e6)) {
            BAD(p, step, where, "the range has more than a million values");
            return -1;
        }
        n = (long)floor(q + 1e-9) + 1;
    } else {
        if (get_long(p, count, where, 1, 1000000, &n)) return -1;
        if (n == 1 && a != b) {
            BAD(p, count, where, "count 1 gives one value: from and to must then be equal");
            return -1;
        }
    }
    if (log_scale && (a <= 0 || b <= 0)) {
        BAD(p, from, where, "a log scale needs positive from and to");
        return -1;
    }
    k->values = calloc((size_t)n, sizeof *k->values);
    if (!k->values) return p->nomem = 1, -1;
    for (long i = 0; i < n; ++i) {
        double v;
        if (step)
            v = a + (double)i * s;
        else if (n == 1)
            v = a;
        else if (log_scale)
            v = exp(log(a) + (double)i * (log(b) - log(a)) / (double)(n - 1));
        else
            v = a + (double)i * (b - a) / (double)(n - 1);
        if (!step && i == n - 1) v = b; /* the end as written */
        k->values[i].text = number_text(round15(v));
        k->values[i].line = m->line;
        k->values[i].col = m->col;
        if (!k->values[i].text) return p->nomem = 1, -1;
    }
    k->n_values = (int)n;
    return 0;
}

/* vary: KEY: {uniform: [a, b]} | {normal: [mean, sd]} | {log_uniform: [a, b]} */
static int parse_draw(parser *p, const cdpr_yaml_node *m, const char *where, sweep_key *k)
{
    static const char *const names[] = {"uniform", "normal", "log_uniform"};
    if (m->n != 1 || !is_scalar(&m->keys[0])) {
        BAD(p, m, where, "a random draw is one of {uniform: [a, b]}, {normal: [mean, sd]}, {log_uniform: [a, b]}");
        return -1;
    }
    int dist = -1;
    for (int i = 0; i < 3; ++i)
        if (!strcmp(m->keys[0].text, names[i])) dist = i;
    const cdpr_yaml_node *v = &m->vals[0];
    if (v->kind != CDPR_YAML_LIST || v->n != 2) {
        BAD(p, v, where, "%s: expected a list of two numbers", names[dist]);
        return -1;
    }
    double a, b;
    if (get_double(p, &v->vals[0], where, &a) || get_double(p, &v->vals[1], where, &b)) return -1;
    if (dist == SWEEP_NORMAL && !(b > 0)) {
        BAD(p, &v->vals[1], where, "normal: the standard deviation must be positive, got %g", b);
        return -1;
    }
    if (dist != SWEEP_NORMAL && !(a < b)) {
        BAD(p, v, where, "%s: expected [low, high] with low < high, got [%g, %g]", names[dist], a, b);
        return -1;
    }
    if (dist == SWEEP_LOG_UNIFORM && !(a > 0)) {
        BAD(p, &v->vals[0], where, "log_uniform: the bounds must be positive, got %g", a);
        return -1;
    }
    k->kind = SWEEP_DRAW;
    k->dist = dist;
    k->a = a;
    k->b = b;
    return 0;
}

static int is_draw(const cdpr_yaml_node *m)
{
    if (m->kind != CDPR_YAML_MAP || m->n < 1 || !is_scalar(&m->keys[0])) return 0;
    const char *t = m->keys[0].text;
    return !strcmp(t, "uniform") || !strcmp(t, "normal") || !strcmp(t, "log_uniform");
}

static sweep_key *add_key(parser *p, const cdpr_yaml_node *keynode, const char *path)
{
    sweep_spec *sp = p->spec;
    sweep_key *k = &sp->keys[sp->n_keys++];
    memset(k, 0, sizeof *k);
    k->path = sweep_strdup(path);
    k->line = keynode->line;
    k->col = keynode->col;
    k->spec_line = keynode->line;
    k->spec_col = keynode->col;
    if (!k->path) p->nomem = 1;
    return k;
}

static int parse_vary(parser *p, const cdpr_yaml_node *map)
{
    if (map->kind != CDPR_YAML_MAP || map->n == 0) {
        BAD(p, map, "vary", "expected a mapping of dotted keys to lists, ranges or random draws, got %s",
            map->kind == CDPR_YAML_MAP ? "an empty mapping" : kind_phrase(map));
        return -1;
    }
    int bad = check_duplicates(p, map, "vary");
    for (int i = 0; i < map->n; ++i) {
        const char *path;
        if (get_key(p, &map->keys[i], "vary", &path) != 0) { bad++; continue; }
        char where[300];
        snprintf(where, sizeof where, "vary.%s", path);
        const cdpr_yaml_node *v = &map->vals[i];
        sweep_key *k = add_key(p, &map->keys[i], path);
        k->spec_line = v->line;
        k->spec_col = v->col;
        if (v->kind == CDPR_YAML_LIST) {
            if (v->n == 0) {
                BAD(p, v, where, "an empty list of values gives no run");
                bad++;
                continue;
            }
            k->kind = SWEEP_LIST;
            k->values = calloc((size_t)v->n, sizeof *k->values);
            if (!k->values) return p->nomem = 1, -1;
            for (int j = 0; j < v->n; ++j) {
                k->values[j].text = flow_text(p, &v->vals[j]);
                k->values[j].line = v->vals[j].line;
                k->values[j].col = v->vals[j].col;
            }
            k->n_values = v->n;
        } else if (is_draw(v)) {
            if (parse_draw(p, v, where, k) != 0) bad++;
            else k->draw_index = p->spec->n_draw_keys++;
        } else if (v->kind == CDPR_YAML_MAP) {
            k->kind = SWEEP_LIST;
            if (parse_range(p, v, where, k) != 0) bad++;
        } else {
            BAD(p, v, where, "expected a list of values [a, b, ...], a range {from, to, step | count} or a random "
                             "draw {uniform | normal | log_uniform: [a, b]}; a value that does not vary goes under set:");
            bad++;
        }
    }
    return bad || p->nomem ? -1 : 0;
}

static int parse_replicates(parser *p, const cdpr_yaml_node *m)
{
    sweep_spec *sp = p->spec;
    static const char *const known[] = {"count", "seeds", "paired"};
    if (m->kind != CDPR_YAML_MAP) {
        BAD(p, m, "replicates", "expected {count: N, seeds: [wind.seed, ...], paired: true}, got %s", kind_phrase(m));
        return -1;
    }
    int bad = check_duplicates(p, m, "replicates") + check_known(p, m, "replicates", known, 3, "count, seeds or paired");
    const cdpr_yaml_node *count = NULL, *seeds = NULL, *paired = NULL;
    for (int i = 0; i < m->n; ++i) {
        if (!is_scalar(&m->keys[i])) continue;
        if (!strcmp(m->keys[i].text, "count")) count = &m->vals[i];
        if (!strcmp(m->keys[i].text, "seeds")) seeds = &m->vals[i];
        if (!strcmp(m->keys[i].text, "paired")) paired = &m->vals[i];
    }
    if (bad) return -1;
    if (!count || !seeds) {
        BAD(p, m, "replicates", "needs count (how many) and seeds (the keys that take a new seed in each replicate)");
        return -1;
    }
    if (get_long(p, count, "replicates.count", 1, SWEEP_MAX_RUNS, &sp->replicates)) return -1;
    sp->paired = 1;
    if (paired) {
        if (!is_scalar(paired) || (strcmp(paired->text, "true") && strcmp(paired->text, "false"))) {
            BAD(p, paired, "replicates.paired", "expected true or false");
            return -1;
        }
        sp->paired = !strcmp(paired->text, "true");
    }
    if (seeds->kind != CDPR_YAML_LIST || seeds->n == 0) {
        BAD(p, seeds, "replicates.seeds", "expected a non-empty list of seed keys, e.g. [wind.seed, sensors.seed]");
        return -1;
    }
    for (int i = 0; i < seeds->n; ++i) {
        const char *path;
        if (get_key(p, &seeds->vals[i], "replicates.seeds", &path) != 0) { bad++; continue; }
        sweep_key *k = add_key(p, &seeds->vals[i], path);
        k->kind = SWEEP_SEED;
    }
    return bad || p->nomem ? -1 : 0;
}

/* A key given twice (set and vary, a case and vary, ...) is refused: which value would win is not obvious. */
static int check_conflicts(parser *p)
{
    sweep_spec *sp = p->spec;
    int bad = 0;
    for (int i = 0; i < sp->n_keys; ++i) {
        const sweep_key *k = &sp->keys[i];
        for (int j = 0; j < i; ++j)
            if (!strcmp(sp->keys[j].path, k->path)) {
                sweep_report(p->d, sp->file, k->line, k->col, k->path, "varied twice (first at line %d)", sp->keys[j].line);
                bad++;
            }
        for (int j = 0; j < sp->n_sets; ++j)
            if (!strcmp(sp->sets[j].key, k->path)) {
                sweep_report(p->d, sp->file, k->line, k->col, k->path, "varied here and fixed by set (line %d)",
                             sp->sets[j].key_line);
                bad++;
            }
        for (int c = 0; c < sp->n_cases; ++c)
            for (int j = 0; j < sp->cases[c].n_sets; ++j)
                if (!strcmp(sp->cases[c].sets[j].key, k->path)) {
                    sweep_report(p->d, sp->file, k->line, k->col, k->path, "varied here and set by case '%s' (line %d)",
                                 sp->cases[c].name ? sp->cases[c].name : "?", sp->cases[c].sets[j].key_line);
                    bad++;
                }
    }
    for (int c = 0; c < sp->n_cases; ++c)
        for (int j = 0; j < sp->cases[c].n_sets; ++j)
            for (int s = 0; s < sp->n_sets; ++s)
                if (!strcmp(sp->cases[c].sets[j].key, sp->sets[s].key)) {
                    const sweep_set *cs = &sp->cases[c].sets[j];
                    sweep_report(p->d, sp->file, cs->key_line, cs->key_col, cs->key, "set by this case and by set (line %d)",
                                 sp->sets[s].key_line);
                    bad++;
                }
    return bad ? -1 : 0;
}

/* ---- random draws ---- */

/* The standard normal quantile: Acklam's rational approximation (relative error < 1.2e-9) refined by two
 * Halley steps on erfc, which bring it to double precision. */
static double normal_quantile(double u)
{
    static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                               1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                               6.680131188771972e+01, -1.328068155288572e+01};
    static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                               -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
    static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                               3.754408661907416e+00};
    const double lo = 0.02425;
    double x;
    if (u < lo || u > 1 - lo) {
        double q = sqrt(-2 * log(u < lo ? u : 1 - u));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
        if (u > 1 - lo) x = -x;
    } else {
        double q = u - 0.5, r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
    }
    const double sqrt2 = 1.4142135623730951, sqrt2pi = 2.5066282746310002;
    for (int it = 0; it < 2; ++it) {
        double e = 0.5 * erfc(-x / sqrt2) - u;
        double h = e * sqrt2pi * exp(0.5 * x * x);
        x = x - h / (1 + 0.5 * x * h);
    }
    return x;
}

static double draw_value(const sweep_key *k, double u)
{
    switch (k->dist) {
    case SWEEP_NORMAL: return k->a + k->b * normal_quantile(u);
    case SWEEP_LOG_UNIFORM: return exp(log(k->a) + u * (log(k->b) - log(k->a)));
    default: return k->a + u * (k->b - k->a);
    }
}

/* The draws table: for each drawn key its own stream (seeded by the study seed and the key's name, so that
 * adding a key changes no other key's draws); Latin hypercube: a random permutation of the N strata, one
 * uniform point in each. u is kept inside (0, 1) so that the normal quantile stays finite. */
static int make_draws(parser *p)
{
    sweep_spec *sp = p->spec;
    long n = sp->samples;
    if (sp->n_draw_keys == 0) return 0;
    sp->draws = calloc((size_t)n * (size_t)sp->n_draw_keys, sizeof *sp->draws);
    long *perm = sp->sampling == SWEEP_LATIN ? malloc(sizeof *perm * (size_t)n) : NULL;
    if (!sp->draws || (sp->sampling == SWEEP_LATIN && !perm)) {
        free(perm);
        return p->nomem = 1, -1;
    }
    for (int i = 0; i < sp->n_keys; ++i) {
        const sweep_key *k = &sp->keys[i];
        if (k->kind != SWEEP_DRAW) continue;
        cdpr_rng rng;
        cdpr_rng_seed(&rng, sp->seed, sweep_hash(k->path, strlen(k->path), FNV0));
        if (perm) {
            for (long s = 0; s < n; ++s) perm[s] = s;
            for (long s = n - 1; s > 0; --s) {
                long j = (long)(cdpr_rng_uniform(&rng) * (double)(s + 1));
                if (j > s) j = s;
                long t = perm[s];
                perm[s] = perm[j];
                perm[j] = t;
            }
        }
        for (long s = 0; s < n; ++s) {
            double u = cdpr_rng_uniform(&rng);
            if (perm) u = ((double)perm[s] + u) / (double)n;
            if (u <= 0) u = 0x1p-54;
            if (u >= 1) u = 1 - 0x1p-54;
            sp->draws[s * sp->n_draw_keys + k->draw_index] = round15(draw_value(k, u));
        }
    }
    free(perm);
    return 0;
}

/* ---- the whole file ---- */

static const char *const root_keys[] = {"scenario", "set", "cases", "vary", "seed", "samples", "sampling",
                                        "replicates", "per_run", "per_run_first"};

/* The base scenario: relative to the study file's folder, else to the working directory. */
static int resolve_scenario(parser *p, const cdpr_yaml_node *n)
{
    sweep_spec *sp = p->spec;
    if (!is_scalar(n) || !n->text[0]) {
        BAD(p, n, "scenario", "expected the path of a scenario file");
        return -1;
    }
    char cand[2][4096];
    int nc = 0;
    if (n->text[0] == '/') {
        snprintf(cand[nc++], sizeof cand[0], "%s", n->text);
    } else {
        const char *slash = strrchr(sp->file, '/');
        if (slash) snprintf(cand[nc++], sizeof cand[0], "%.*s/%s", (int)(slash - sp->file), sp->file, n->text);
        snprintf(cand[nc++], sizeof cand[0], "%s", n->text);
    }
    int pick = -1;
    for (int i = 0; i < nc && pick < 0; ++i)
        if (access(cand[i], R_OK) == 0) pick = i;
    if (pick < 0) {
        BAD(p, n, "scenario", "cannot read '%s'%s%s%s", cand[0], nc > 1 ? " nor '" : "", nc > 1 ? cand[1] : "",
            nc > 1 ? "' (a relative path is taken from the study file's folder, then from the working directory)" : "");
        return -1;
    }
    char err[256];
    sp->scenario = sweep_strdup(cand[pick]);
    if (!sp->scenario) return p->nomem = 1, -1;
    sp->scenario_text = sweep_read_file(sp->scenario, STUDY_FILE_LIMIT, &sp->scenario_len, err, sizeof err);
    if (!sp->scenario_text) {
        BAD(p, n, "scenario", "%s: %s", sp->scenario, err);
        return -1;
    }
    sp->scenario_name = sp->scenario;
    return 0;
}

static void spec_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    sweep_report(user, file, line, col, path, "%s", message);
}

static uint64_t hash_str(uint64_t h, const char *s) { return sweep_hash(s, strlen(s) + 1, h); }

/* What the runs are made of: two study files with the same fingerprint define the same runs. */
static uint64_t fingerprint(const sweep_spec *sp)
{
    uint64_t h = sweep_hash(sp->scenario_text, sp->scenario_len, FNV0);
    char num[64];
    for (int i = 0; i < sp->n_sets; ++i) h = hash_str(hash_str(h, sp->sets[i].key), sp->sets[i].value.text);
    for (int c = 0; c < sp->n_cases; ++c) {
        h = hash_str(h, sp->cases[c].name);
        for (int i = 0; i < sp->cases[c].n_sets; ++i)
            h = hash_str(hash_str(h, sp->cases[c].sets[i].key), sp->cases[c].sets[i].value.text);
    }
    for (int i = 0; i < sp->n_keys; ++i) {
        const sweep_key *k = &sp->keys[i];
        snprintf(num, sizeof num, "%d", k->kind);
        h = hash_str(hash_str(h, k->path), num);
        for (int j = 0; j < k->n_values; ++j) h = hash_str(h, k->values[j].text);
    }
    for (long i = 0; i < sp->samples * sp->n_draw_keys; ++i) h = sweep_hash(&sp->draws[i], sizeof(double), h);
    snprintf(num, sizeof num, "%ld %ld %d %llu", sp->samples, sp->replicates, sp->paired, (unsigned long long)sp->seed);
    return hash_str(h, num);
}

static int parse_root(parser *p, const cdpr_yaml_node *root)
{
    sweep_spec *sp = p->spec;
    if (root->kind != CDPR_YAML_MAP) {
        BAD(p, root, "", "expected a mapping with vary: (and scenario:, set:, cases:, replicates:, ...), got %s",
            kind_phrase(root));
        return -1;
    }
    int bad = check_duplicates(p, root, "") +
              check_known(p, root, "", root_keys, (int)(sizeof root_keys / sizeof root_keys[0]),
                          "scenario, set, cases, vary, seed, samples, sampling, replicates, per_run or per_run_first");
    const cdpr_yaml_node *get[10] = {0};
    for (int i = 0; i < root->n; ++i)
        for (int k = 0; k < 10; ++k)
            if (is_scalar(&root->keys[i]) && !strcmp(root->keys[i].text, root_keys[k]) && !get[k]) get[k] = &root->vals[i];
    sp->seed = 1;
    sp->keep_first = -1;
    const cdpr_yaml_node *n_samples = get[5], *n_sampling = get[6];
    if (get[0] && resolve_scenario(p, get[0]) != 0) bad++;
    if (get[1] && parse_sets(p, get[1], "set", &sp->sets, &sp->n_sets) != 0) bad++;
    if (get[2] && parse_cases(p, get[2]) != 0) bad++;
    int n_vary = get[3] && get[3]->kind == CDPR_YAML_MAP ? get[3]->n : 0;
    int n_seeds = 0;
    const cdpr_yaml_node *reps = get[7];
    if (reps && reps->kind == CDPR_YAML_MAP)
        for (int i = 0; i < reps->n; ++i)
            if (is_scalar(&reps->keys[i]) && !strcmp(reps->keys[i].text, "seeds") && reps->vals[i].kind == CDPR_YAML_LIST)
                n_seeds = reps->vals[i].n;
    sp->keys = calloc((size_t)(n_vary + n_seeds + 1), sizeof *sp->keys);
    if (!sp->keys) return p->nomem = 1, -1;
    if (get[3] && parse_vary(p, get[3]) != 0) bad++;
    if (get[4] && get_u64(p, get[4], "seed", &sp->seed) != 0) bad++;
    if (reps && parse_replicates(p, reps) != 0) bad++;
    if (!get[3] && !get[2] && !reps) {
        BAD(p, root, "", "a study needs something to vary: vary:, cases: or replicates:");
        bad++;
    }
    if (n_sampling) {
        if (!is_scalar(n_sampling) || (strcmp(n_sampling->text, "random") && strcmp(n_sampling->text, "latin"))) {
            BAD(p, n_sampling, "sampling", "expected random or latin (Latin hypercube)");
            bad++;
        } else {
            sp->sampling = !strcmp(n_sampling->text, "latin") ? SWEEP_LATIN : SWEEP_RANDOM;
        }
    }
    if (n_samples && get_long(p, n_samples, "samples", 1, SWEEP_MAX_RUNS, &sp->samples) != 0) bad++;
    if (!bad && sp->n_draw_keys > 0 && !n_samples) {
        BAD(p, get[3], "samples", "vary draws values at random: say how many with samples: N");
        bad++;
    }
    if (!bad && sp->n_draw_keys == 0 && (n_samples || n_sampling)) {
        BAD(p, n_samples ? n_samples : n_sampling, n_samples ? "samples" : "sampling",
            "no key of vary is drawn at random ({uniform | normal | log_uniform: [a, b]})");
        bad++;
    }
    if (get[8]) {
        const cdpr_yaml_node *k = get[8];
        if (!is_scalar(k) || (strcmp(k->text, "none") && strcmp(k->text, "summary") && strcmp(k->text, "full"))) {
            BAD(p, k, "per_run", "expected none (the record only), summary (summary.json, resolved.yaml) or full "
                                 "(also the time series)");
            bad++;
        } else {
            sp->keep = !strcmp(k->text, "full") ? SWEEP_KEEP_FULL : !strcmp(k->text, "summary") ? SWEEP_KEEP_SUMMARY : SWEEP_KEEP_NONE;
        }
    }
    if (get[9] && get_long(p, get[9], "per_run_first", 0, SWEEP_MAX_RUNS, &sp->keep_first) != 0) bad++;
    if (bad || p->nomem) return -1;
    if (check_conflicts(p) != 0) return -1;

    /* the size: cases x list keys x samples x replicates, each at least 1 */
    double runs = sp->n_cases > 0 ? sp->n_cases : 1;
    for (int i = 0; i < sp->n_keys; ++i)
        if (sp->keys[i].kind == SWEEP_LIST) runs *= sp->keys[i].n_values;
    double cells = runs;
    runs *= sp->samples > 0 ? (double)sp->samples : 1.0;
    runs *= sp->replicates > 0 ? (double)sp->replicates : 1.0;
    if (runs > (double)SWEEP_MAX_RUNS) {
        BAD(p, root, "", "the study has %.0f runs, more than %ld: split it into several studies", runs, SWEEP_MAX_RUNS);
        return -1;
    }
    sp->n_runs = (long)runs;
    sp->n_cells = (long)cells;
    if (make_draws(p) != 0) return -1;
    return 0;
}

int sweep_spec_load(const char *file, sweep_spec *spec, sweep_diag *d)
{
    memset(spec, 0, sizeof *spec);
    d->spec = spec;
    char err[256];
    spec->file = sweep_strdup(file);
    spec->text = sweep_read_file(file, STUDY_FILE_LIMIT, &spec->text_len, err, sizeof err);
    if (!spec->text) {
        sweep_report(d, file, 0, 0, "", "%s", err);
        return CLI_BAD_INPUT;
    }
    cdpr_yaml_node *root = NULL;
    if (cdpr_yaml_read(file, spec->text, spec->text_len, &root, spec_diag, d) != CDPR_OK) {
        if (d->count == 0) sweep_report(d, file, 0, 0, "", "out of memory");
        return CLI_BAD_INPUT;
    }
    if (!root) {
        sweep_report(d, file, 1, 1, "", "empty study: expected at least vary: (and scenario:, set:, ...)");
        return CLI_BAD_INPUT;
    }
    parser p = {spec, d, 0};
    int rc = parse_root(&p, root);
    cdpr_yaml_free(root);
    if (rc == 0 && !spec->scenario) {
        const char *t = cdpr_paper_scenario_yaml();
        spec->scenario_len = strlen(t);
        spec->scenario_text = malloc(spec->scenario_len + 1);
        if (spec->scenario_text) memcpy(spec->scenario_text, t, spec->scenario_len + 1);
        else p.nomem = 1;
        spec->scenario_name = "<embedded paper scenario>";
    }
    if (p.nomem) sweep_report(d, file, 0, 0, "", "out of memory");
    if (rc != 0 || p.nomem) return CLI_BAD_INPUT;
    spec->fingerprint = fingerprint(spec);
    return CLI_OK;
}

static void free_sets(sweep_set *s, int n)
{
    for (int i = 0; i < n; ++i) {
        free(s[i].key);
        free(s[i].value.text);
    }
    free(s);
}

void sweep_spec_free(sweep_spec *spec)
{
    free(spec->file);
    free(spec->text);
    free(spec->scenario);
    free(spec->scenario_text);
    free_sets(spec->sets, spec->n_sets);
    for (int c = 0; c < spec->n_cases; ++c) {
        free(spec->cases[c].name);
        free_sets(spec->cases[c].sets, spec->cases[c].n_sets);
    }
    free(spec->cases);
    for (int i = 0; i < spec->n_keys; ++i) {
        for (int j = 0; j < spec->keys[i].n_values; ++j) free(spec->keys[i].values[j].text);
        free(spec->keys[i].values);
        free(spec->keys[i].path);
    }
    free(spec->keys);
    free(spec->draws);
    memset(spec, 0, sizeof *spec);
}

/* ---- runs ---- */

int sweep_columns(const sweep_spec *spec, const char **names, int max)
{
    int n = 0;
    if (spec->n_cases > 0 && n < max) names[n++] = "case";
    for (int i = 0; i < spec->n_keys && n < max; ++i) names[n++] = spec->keys[i].path;
    return n;
}

/* The seed of a replicate: from the study seed, the key's name and the replicate (paired) or run index;
 * 48 bits, so that it reads well in the table. */
static uint64_t replicate_seed(const sweep_spec *spec, const sweep_key *k, long which)
{
    uint64_t h = sweep_mix(spec->seed);
    h = sweep_mix(h ^ sweep_hash(k->path, strlen(k->path), FNV0));
    h = sweep_mix(h ^ (uint64_t)which);
    return h >> 16;
}

static int push(sweep_run_def *def, const char *key, const char *value, int line, int col, int vline, int vcol)
{
    size_t n = strlen(key) + strlen(value) + 2;
    char *t = malloc(n);
    if (!t) return -1;
    snprintf(t, n, "%s=%s", key, value);
    int i = def->n++;
    def->texts[i] = t;
    def->keys[i] = key;
    def->line[i] = line;
    def->col[i] = col;
    def->vline[i] = vline;
    def->vcol[i] = vcol;
    return i;
}

int sweep_run_def_make(const sweep_spec *spec, long index, sweep_run_def *def)
{
    memset(def, 0, sizeof *def);
    def->index = index;
    int cap = spec->n_sets + spec->n_keys;
    for (int c = 0; c < spec->n_cases; ++c)
        if (spec->cases[c].n_sets > cap - spec->n_sets - spec->n_keys) cap = spec->n_sets + spec->n_keys + spec->cases[c].n_sets;
    cap += 1;
    def->texts = calloc((size_t)cap, sizeof *def->texts);
    def->keys = calloc((size_t)cap, sizeof *def->keys);
    def->line = calloc((size_t)cap, sizeof *def->line);
    def->col = calloc((size_t)cap, sizeof *def->col);
    def->vline = calloc((size_t)cap, sizeof *def->vline);
    def->vcol = calloc((size_t)cap, sizeof *def->vcol);
    def->cells = calloc((size_t)(spec->n_keys + 2), sizeof *def->cells);
    if (!def->texts || !def->keys || !def->line || !def->col || !def->vline || !def->vcol || !def->cells) goto nomem;
    /* index -> (case, list keys..., sample, replicate), the last fastest */
    long rest = index;
    long R = spec->replicates > 0 ? spec->replicates : 1, S = spec->samples > 0 ? spec->samples : 1;
    long rep = rest % R;
    rest /= R;
    long smp = rest % S;
    rest /= S;
    def->cell = rest;
    int *pick = calloc((size_t)(spec->n_keys + 1), sizeof *pick);
    if (!pick) goto nomem;
    for (int i = spec->n_keys - 1; i >= 0; --i)
        if (spec->keys[i].kind == SWEEP_LIST) {
            pick[i] = (int)(rest % spec->keys[i].n_values);
            rest /= spec->keys[i].n_values;
        }
    long cs = rest;
    for (int i = 0; i < spec->n_sets; ++i) {
        const sweep_set *s = &spec->sets[i];
        if (push(def, s->key, s->value.text, s->key_line, s->key_col, s->value.line, s->value.col) < 0) goto nomem_pick;
    }
    if (spec->n_cases > 0) {
        const sweep_case *c = &spec->cases[cs];
        def->cells[def->n_cells++] = c->name;
        for (int i = 0; i < c->n_sets; ++i) {
            const sweep_set *s = &c->sets[i];
            if (push(def, s->key, s->value.text, s->key_line, s->key_col, s->value.line, s->value.col) < 0) goto nomem_pick;
        }
    }
    for (int i = 0; i < spec->n_keys; ++i) {
        const sweep_key *k = &spec->keys[i];
        char buf[48];
        const char *v = buf;
        int vl = k->spec_line, vc = k->spec_col;
        if (k->kind == SWEEP_LIST) {
            v = k->values[pick[i]].text;
            vl = k->values[pick[i]].line;
            vc = k->values[pick[i]].col;
        } else if (k->kind == SWEEP_DRAW) {
            sweep_format_number(spec->draws[smp * spec->n_draw_keys + k->draw_index], buf, sizeof buf);
        } else {
            snprintf(buf, sizeof buf, "%llu", (unsigned long long)replicate_seed(spec, k, spec->paired ? rep : index));
        }
        int j = push(def, k->path, v, k->line, k->col, vl, vc);
        if (j < 0) goto nomem_pick;
        def->cells[def->n_cells++] = def->texts[j] + strlen(k->path) + 1;
    }
    free(pick);
    return 0;
nomem_pick:
    free(pick);
nomem:
    sweep_run_def_free(def);
    return -1;
}

void sweep_run_def_free(sweep_run_def *def)
{
    for (int i = 0; def->texts && i < def->n; ++i) free(def->texts[i]);
    free(def->texts);
    free((void *)def->keys);
    free(def->line);
    free(def->col);
    free(def->vline);
    free(def->vcol);
    free(def->cells);
    memset(def, 0, sizeof *def);
}

/* ---- checking every run's scenario before the first is run ---- */

typedef struct check_ctx {
    sweep_diag *d;
    const sweep_spec *spec;
    const sweep_run_def *def;
    uint64_t *seen;
    int n_seen, cap;
    int problems; /* of this run */
} check_ctx;

/* Reports a problem once, however many runs share it, at its place in the study file when an override
 * carries it (file "--set", line = the override's number). */
static void check_report(check_ctx *c, const char *file, int line, int col, const char *path, const char *message)
{
    c->problems++;
    if (file && !strcmp(file, "--set") && line >= 1 && line <= c->def->n) {
        int k = line - 1;
        int in_value = col > (int)strlen(c->def->keys[k]) + 1;
        file = c->spec->file;
        line = in_value ? c->def->vline[k] : c->def->line[k];
        col = in_value ? c->def->vcol[k] : c->def->col[k];
    }
    uint64_t h = hash_str(hash_str(hash_str(FNV0, file ? file : ""), path ? path : ""), message);
    h = sweep_hash(&line, sizeof line, sweep_hash(&col, sizeof col, h));
    for (int i = 0; i < c->n_seen; ++i)
        if (c->seen[i] == h) {
            c->d->count++;
            return;
        }
    if (c->n_seen == c->cap) {
        int cap = c->cap ? 2 * c->cap : 16;
        uint64_t *s = realloc(c->seen, sizeof *s * (size_t)cap);
        if (!s) return;
        c->seen = s;
        c->cap = cap;
    }
    c->seen[c->n_seen++] = h;
    sweep_report(c->d, file ? file : "?", line, col, path, "%s (run %ld)", message, c->def->index);
}

static void check_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    check_report(user, file, line, col, path, message);
}

int sweep_check_runs(const sweep_spec *spec, sweep_diag *d)
{
    check_ctx c = {d, spec, NULL, NULL, 0, 0, 0};
    long bad_runs = 0;
    int before = d->count;
    for (long i = 0; i < spec->n_runs; ++i) {
        sweep_run_def def;
        if (sweep_run_def_make(spec, i, &def) != 0) {
            sweep_report(d, spec->file, 0, 0, "", "out of memory");
            break;
        }
        c.def = &def;
        c.problems = 0;
        cdpr_scenario sc;
        cdpr_status st = cdpr_scenario_load_string(spec->scenario_name, spec->scenario_text, spec->scenario_len,
                                                   (const char *const *)def.texts, def.n, &sc, check_diag, &c);
        if (st == CDPR_OK) {
            cdpr_scenario_world w;
            if (cdpr_scenario_setup(&sc, 0, &w, check_diag, &c) == CDPR_OK) cdpr_scenario_world_free(&w);
            cdpr_scenario_free(&sc);
        } else if (c.problems == 0) {
            check_report(&c, spec->scenario_name, 0, 0, "", cdpr_status_string(st));
        }
        if (c.problems) bad_runs++;
        sweep_run_def_free(&def);
        /* one problem shared by every run is found in the first: no need to load thousands more */
        if (bad_runs > 0 && c.n_seen >= SWEEP_MAX_SHOWN) break;
    }
    free(c.seen);
    if (d->count > before && !d->quiet) {
        if (d->shown >= SWEEP_MAX_SHOWN) fprintf(stderr, "%s: (more problems not shown)\n", spec->file);
        fprintf(stderr, "%s: %ld of the %ld runs cannot be made; nothing was run\n", spec->file, bad_runs, spec->n_runs);
    }
    return d->count > before ? CLI_BAD_INPUT : CLI_OK;
}

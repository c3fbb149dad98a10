/* io_diag.c — collected diagnostics, source marks and field-path helpers of the scenario loader. */
#include "core/issues.h"
#include "io/io_diag.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p) memcpy(p, s, n);
    return p;
}

void io_diag_add(io_diags *d, int origin, int line, int col, const char *path, const char *fmt, ...)
{
    if (d->n == d->cap) {
        int cap = d->cap ? 2 * d->cap : 16;
        io_diag *items = realloc(d->items, (size_t)cap * sizeof *items);
        if (!items) { d->nomem = 1; return; }
        d->items = items;
        d->cap = cap;
    }
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    cdpr_format_message_v(msg, sizeof msg, fmt, ap);
    va_end(ap);
    io_diag *g = &d->items[d->n];
    g->origin = origin;
    g->line = origin == IO_ORIGIN_NONE ? 0 : line;
    g->col = origin == IO_ORIGIN_NONE ? 0 : col;
    g->seq = d->n;
    g->path = dup_string(path ? path : "");
    g->msg = dup_string(msg);
    if (!g->path || !g->msg) {
        free(g->path);
        free(g->msg);
        d->nomem = 1;
        return;
    }
    d->n++;
}

/* The file's problems first (by line, column), then each override's, then those without a position. */
static int diag_order(const void *pa, const void *pb)
{
    const io_diag *a = pa, *b = pb;
    unsigned oa = (unsigned)a->origin, ob = (unsigned)b->origin; /* IO_ORIGIN_NONE sorts last */
    if (oa != ob) return oa < ob ? -1 : 1;
    if (a->line != b->line) return a->line < b->line ? -1 : 1;
    if (a->col != b->col) return a->col < b->col ? -1 : 1;
    return a->seq < b->seq ? -1 : (a->seq > b->seq);
}

void io_diag_emit(io_diags *d, const char *file, cdpr_diag_fn fn, void *user)
{
    if (d->n > 1) qsort(d->items, (size_t)d->n, sizeof *d->items, diag_order);
    if (!fn) return;
    for (int i = 0; i < d->n; ++i) {
        const io_diag *g = &d->items[i];
        fn(user, g->origin >= 1 ? "--set" : file, g->line, g->col, g->path, g->msg);
    }
    if (d->nomem) fn(user, file, 0, 0, "", "out of memory: some messages were lost");
}

void io_diag_free(io_diags *d)
{
    for (int i = 0; i < d->n; ++i) {
        free(d->items[i].path);
        free(d->items[i].msg);
    }
    free(d->items);
    memset(d, 0, sizeof *d);
}

int io_marks_add(struct cdpr_scenario_marks *m, const char *path, int origin, int line, int col)
{
    if (m->n == m->cap) {
        int cap = m->cap ? 2 * m->cap : 64;
        io_mark *items = realloc(m->items, (size_t)cap * sizeof *items);
        if (!items) return -1;
        m->items = items;
        m->cap = cap;
    }
    char *p = dup_string(path);
    if (!p) return -1;
    m->items[m->n++] = (io_mark){p, origin, line, col, NULL};
    return 0;
}

int io_marks_add_alias(struct cdpr_scenario_marks *m, const char *path, const char *alias, int origin, int line, int col)
{
    if (io_marks_add(m, path, origin, line, col) != 0) return -1;
    m->items[m->n - 1].alias = dup_string(alias);
    return m->items[m->n - 1].alias ? 0 : -1;
}

static const io_mark *find_exact(const struct cdpr_scenario_marks *m, const char *path)
{
    for (int i = m->n - 1; i >= 0; --i)
        if (strcmp(m->items[i].path, path) == 0) return &m->items[i];
    return NULL;
}

void io_marks_user_path(const struct cdpr_scenario_marks *m, const char *path, char *out)
{
    const io_mark *k = m ? find_exact(m, path) : NULL;
    snprintf(out, IO_PATH_MAX, "%s", k && k->alias ? k->alias : path);
}

int io_marks_find(const struct cdpr_scenario_marks *m, const char *path, const io_mark **out)
{
    *out = NULL;
    if (!m) return -1;
    char p[IO_PATH_MAX];
    snprintf(p, sizeof p, "%s", path);
    if ((*out = find_exact(m, p)) != NULL) return 1;
    while (io_path_parent(p))
        if ((*out = find_exact(m, p)) != NULL) return 0;
    return -1;
}

void io_marks_free(struct cdpr_scenario_marks *m)
{
    if (!m) return;
    for (int i = 0; i < m->n; ++i) {
        free(m->items[i].path);
        free(m->items[i].alias);
    }
    free(m->items);
    for (int i = 0; i < m->n_cable_names; ++i) free(m->cable_names[i]);
    free(m->cable_names);
    memset(m, 0, sizeof *m);
}

int io_path_parent(char *path)
{
    size_t n = strlen(path);
    if (n == 0) return 0;
    if (path[n - 1] == ']') {
        char *open = strrchr(path, '[');
        if (!open) return 0;
        *open = '\0';
        return 1;
    }
    char *dot = strrchr(path, '.');
    char *open = strrchr(path, '[');
    char *cut = dot;
    if (open && (!cut || open > cut)) cut = open;
    if (!cut) return 0;
    *cut = '\0';
    return 1;
}

static int under(const char *a, const char *b)
{
    size_t n = strlen(b);
    return strncmp(a, b, n) == 0 && (a[n] == '\0' || a[n] == '.' || a[n] == '[');
}

int io_path_related(const char *a, const char *b) { return under(a, b) || under(b, a); }

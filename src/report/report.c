/* report.c — CSV rows and summary statistics. */
#include "cdpr/report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report/fmt.h"

_Static_assert(CDPR_FORMAT_MAX >= FMT_MAX, "CDPR_FORMAT_MAX is the formatter's buffer size");

int cdpr_format_double(char *buf, double v, int precision)
{
    if (precision < 1 || precision > 17) {
        buf[0] = 0;
        return -1;
    }
    return cdpr_fmt_g(buf, v, precision, NULL);
}

int cdpr_csv_write_header(FILE *f, int n, const char *const *names)
{
    for (int i = 0; i < n; ++i) fprintf(f, "%s%s", i ? "," : "", names[i]);
    return fputc('\n', f) == EOF ? -1 : 0;
}

int cdpr_csv_write_row(FILE *f, int n, const double *row, int precision)
{
    if (precision < 1 || precision > 17) return -1;
    char buf[4096];
    size_t len = 0;
    for (int i = 0; i < n; ++i) {
        if (len + FMT_MAX + 2 > sizeof buf) {
            if (fwrite(buf, 1, len, f) != len) return -1;
            len = 0;
        }
        double v = row[i] == 0.0 ? 0.0 : row[i]; /* no "-0" */
        if (i) buf[len++] = ',';
        len += (size_t)cdpr_fmt_g(buf + len, v, precision, NULL);
    }
    buf[len++] = '\n';
    return fwrite(buf, 1, len, f) == len ? 0 : -1;
}

typedef struct tracked {
    char label[48];
    int a, b; /* column indices; b < 0 for a plain column */
    double sum2, maxabs;
} tracked;

struct cdpr_summary {
    int n;
    const char *const *names;
    double *min, *max;
    tracked *tr;
    int n_tr, cap_tr;
    long rows;
};

static int find(const cdpr_summary *s, const char *name)
{
    for (int i = 0; i < s->n; ++i)
        if (strcmp(s->names[i], name) == 0) return i;
    return -1;
}

static int add_tracked(cdpr_summary *s, const char *label, int a, int b)
{
    if (a < 0) return -1;
    if (s->n_tr == s->cap_tr) {
        int cap = s->cap_tr ? 2 * s->cap_tr : 16;
        tracked *t = realloc(s->tr, sizeof *t * (size_t)cap);
        if (!t) return -1;
        s->tr = t;
        s->cap_tr = cap;
    }
    tracked *t = &s->tr[s->n_tr++];
    memset(t, 0, sizeof *t);
    snprintf(t->label, sizeof t->label, "%s", label);
    t->a = a;
    t->b = b;
    return 0;
}

cdpr_summary *cdpr_summary_create(int n, const char *const *names)
{
    cdpr_summary *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->n = n;
    s->names = names;
    s->min = malloc(sizeof(double) * (size_t)n);
    s->max = malloc(sizeof(double) * (size_t)n);
    if (!s->min || !s->max) {
        cdpr_summary_destroy(s);
        return NULL;
    }
    for (int i = 0; i < n; ++i) {
        s->min[i] = HUGE_VAL;
        s->max[i] = -HUGE_VAL;
    }
    static const char *const err[] = {"ex", "ey", "ez", "eroll", "epitch", "eyaw"};
    for (int k = 0; k < 6; ++k) {
        int c = find(s, err[k]);
        if (c >= 0) add_tracked(s, err[k], c, -1);
    }
    return s;
}

int cdpr_summary_track_difference(cdpr_summary *s, const char *label, const char *a, const char *b)
{
    int ia = find(s, a), ib = find(s, b);
    if (ia < 0 || ib < 0) return -1;
    return add_tracked(s, label, ia, ib);
}

int cdpr_summary_track(cdpr_summary *s, const char *column) { return add_tracked(s, column, find(s, column), -1); }

void cdpr_summary_add(cdpr_summary *s, const double *row)
{
    for (int i = 0; i < s->n; ++i) {
        if (row[i] < s->min[i]) s->min[i] = row[i];
        if (row[i] > s->max[i]) s->max[i] = row[i];
    }
    for (int k = 0; k < s->n_tr; ++k) {
        tracked *t = &s->tr[k];
        double v = row[t->a] - (t->b >= 0 ? row[t->b] : 0.0);
        t->sum2 += v * v;
        if (fabs(v) > t->maxabs) t->maxabs = fabs(v);
    }
    s->rows++;
}

static const tracked *find_tracked(const cdpr_summary *s, const char *name)
{
    for (int k = 0; k < s->n_tr; ++k)
        if (strcmp(s->tr[k].label, name) == 0) return &s->tr[k];
    return NULL;
}

double cdpr_summary_rms(const cdpr_summary *s, const char *name)
{
    const tracked *t = find_tracked(s, name);
    return (t && s->rows) ? sqrt(t->sum2 / (double)s->rows) : (double)NAN;
}

double cdpr_summary_max_abs(const cdpr_summary *s, const char *name)
{
    const tracked *t = find_tracked(s, name);
    return t ? t->maxabs : (double)NAN;
}

int cdpr_summary_range(const cdpr_summary *s, const char *column, double *min, double *max)
{
    int c = find(s, column);
    if (c < 0) return -1;
    if (min) *min = s->min[c];
    if (max) *max = s->max[c];
    return 0;
}

long cdpr_summary_rows(const cdpr_summary *s) { return s->rows; }

void cdpr_summary_destroy(cdpr_summary *s)
{
    if (!s) return;
    free(s->min);
    free(s->max);
    free(s->tr);
    free(s);
}

static void json_string(FILE *f, const char *v)
{
    fputc('"', f);
    for (const char *p = v ? v : ""; *p; ++p) {
        unsigned char c = (unsigned char)*p;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

static void json_number(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.10g", v == 0.0 ? 0.0 : v);
    else fputs("null", f);
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

/* One JSON member per column named <name><suffix>: {"min": .., "max": ..}, or the largest |value|. */
static void write_columns(FILE *f, const cdpr_summary *s, const char *suffix, int max_abs_only)
{
    int first = 1;
    for (int i = 0; i < s->n; ++i) {
        if (!ends_with(s->names[i], suffix)) continue;
        fprintf(f, "%s\n    ", first ? "" : ",");
        first = 0;
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)(strlen(s->names[i]) - strlen(suffix)), s->names[i]);
        json_string(f, name);
        if (max_abs_only) {
            fputs(": ", f);
            json_number(f, fmax(fabs(s->min[i]), fabs(s->max[i])));
        } else {
            fputs(": {\"min\": ", f);
            json_number(f, s->min[i]);
            fputs(", \"max\": ", f);
            json_number(f, s->max[i]);
            fputc('}', f);
        }
    }
}

int cdpr_summary_write_json(const cdpr_summary *s, const cdpr_run_info *info, FILE *f)
{
    fputs("{\n  \"scenario\": ", f);
    json_string(f, info->scenario);
    fputs(",\n  \"status\": ", f);
    json_string(f, info->status);
    fputs(",\n  \"message\": ", f);
    json_string(f, info->message);
    fputs(",\n  \"duration\": ", f);
    json_number(f, info->duration);
    fputs(",\n  \"simulated_time\": ", f);
    json_number(f, info->stats.t);
    fprintf(f, ",\n  \"rows\": %ld,\n  \"errors\": {", s->rows);
    for (int k = 0; k < s->n_tr; ++k) {
        fprintf(f, "%s\n    ", k ? "," : "");
        json_string(f, s->tr[k].label);
        fputs(": {\"rms\": ", f);
        json_number(f, cdpr_summary_rms(s, s->tr[k].label));
        fputs(", \"max_abs\": ", f);
        json_number(f, s->tr[k].maxabs);
        fputc('}', f);
    }
    fputs("\n  },\n  \"tensions\": {", f);
    write_columns(f, s, "_tension", 0);
    fputs("\n  },\n  \"tower_deflection_max\": {", f);
    write_columns(f, s, "_deflection", 1);
    fputs("\n  },\n  \"solver\": {\"method\": ", f);
    json_string(f, info->method);
    fprintf(f, ", \"steps\": %ld, \"rhs_evals\": %ld, \"rejected_steps\": %ld, \"restarts\": %ld, \"samples\": %ld, "
               "\"tower_solve_failures\": %ld, \"initial_residual\": ",
            info->stats.steps, info->stats.rhs_evals, info->stats.error_test_fails, info->stats.resets, info->stats.samples,
            info->stats.tower_failures);
    json_number(f, info->stats.init_residual);
    fputs("}", f);
    for (int k = 0; k < info->n_extra; ++k) {
        fputs(",\n  ", f);
        json_string(f, info->extra_names[k]);
        fputs(": ", f);
        json_number(f, info->extra_values[k]);
    }
    fputs(",\n  \"timing\": {\"wall_time_s\": ", f);
    json_number(f, info->wall_time);
    fputs(", \"real_time_factor\": ", f);
    json_number(f, info->wall_time > 0 ? info->stats.t / info->wall_time : (double)NAN);
    fputs("}\n}\n", f);
    return ferror(f) ? -1 : 0;
}

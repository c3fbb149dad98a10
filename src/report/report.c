/* report.c — CSV rows and summary statistics. */
#include "cdpr/report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report/fmt.h"
#include "report/json.h"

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
    int invalid; /* 1: not meaningful, written null */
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
    return (t && s->rows && !t->invalid) ? sqrt(t->sum2 / (double)s->rows) : (double)NAN;
}

double cdpr_summary_max_abs(const cdpr_summary *s, const char *name)
{
    const tracked *t = find_tracked(s, name);
    return t && !t->invalid ? t->maxabs : (double)NAN;
}

int cdpr_summary_invalidate(cdpr_summary *s, const char *name)
{
    tracked *t = (tracked *)find_tracked(s, name);
    if (!t) return -1;
    t->invalid = 1;
    return 0;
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

/* ---- summary.json, through the project's JSON writer ---- */

/* A number as summary.json has always written it: 10 significant digits, -0 as 0, non-finite as null. */
static void json_num(cdpr_json *j, const char *key, double v)
{
    cdpr_json_key(j, key);
    cdpr_json_number_digits(j, v, 10);
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

/* One member per column named <name><suffix>: {"min": .., "max": ..}, or the largest |value|. */
static void write_columns(cdpr_json *j, const cdpr_summary *s, const char *suffix, int max_abs_only)
{
    for (int i = 0; i < s->n; ++i) {
        if (!ends_with(s->names[i], suffix)) continue;
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)(strlen(s->names[i]) - strlen(suffix)), s->names[i]);
        if (max_abs_only) {
            json_num(j, name, fmax(fabs(s->min[i]), fabs(s->max[i])));
            continue;
        }
        cdpr_json_key(j, name);
        cdpr_json_begin_inline_object(j);
        json_num(j, "min", s->min[i]);
        json_num(j, "max", s->max[i]);
        cdpr_json_end_object(j);
    }
}

int cdpr_summary_write_json(const cdpr_summary *s, const cdpr_run_info *info, FILE *f)
{
    cdpr_json j;
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_object(&j);
    cdpr_json_key_string(&j, "scenario", info->scenario ? info->scenario : "");
    cdpr_json_key_string(&j, "status", info->status ? info->status : "");
    cdpr_json_key_string(&j, "message", info->message ? info->message : "");
    cdpr_json_key(&j, "warnings");
    cdpr_json_begin_array(&j);
    for (int k = 0; k < info->n_warnings; ++k) {
        const cdpr_warning *w = &info->warnings[k];
        cdpr_json_begin_inline_object(&j);
        cdpr_json_key_string(&j, "code", w->code);
        cdpr_json_key_int(&j, "cable", w->cable);
        cdpr_json_key_int(&j, "tower", w->tower);
        json_num(&j, "first_t", w->first_t);
        json_num(&j, "last_t", w->last_t);
        cdpr_json_key_int(&j, "count", w->count);
        /* each report counts its whole period: the first and last may reach past the run's ends */
        double T = info->stats.t, d = T > 0 ? fmin(w->duration, T) : w->duration;
        json_num(&j, "duration", d);
        json_num(&j, "fraction", T > 0 ? d / T : (double)NAN);
        json_num(&j, "extreme", w->extreme);
        cdpr_json_key_string(&j, "message", w->message);
        cdpr_json_end_object(&j);
    }
    cdpr_json_end_array(&j);
    cdpr_json_key_int(&j, "warnings_dropped", info->warnings_dropped);
    json_num(&j, "duration", info->duration);
    json_num(&j, "simulated_time", info->stats.t);
    cdpr_json_key_int(&j, "rows", s->rows);
    cdpr_json_key(&j, "errors");
    cdpr_json_begin_object(&j);
    for (int k = 0; k < s->n_tr; ++k) {
        cdpr_json_key(&j, s->tr[k].label);
        cdpr_json_begin_inline_object(&j);
        json_num(&j, "rms", cdpr_summary_rms(s, s->tr[k].label));
        json_num(&j, "max_abs", cdpr_summary_max_abs(s, s->tr[k].label));
        cdpr_json_end_object(&j);
    }
    cdpr_json_end_object(&j);
    cdpr_json_key(&j, "tensions");
    cdpr_json_begin_object(&j);
    write_columns(&j, s, "_tension", 0);
    cdpr_json_end_object(&j);
    cdpr_json_key(&j, "tower_deflection_max");
    cdpr_json_begin_object(&j);
    write_columns(&j, s, "_deflection", 1);
    cdpr_json_end_object(&j);
    cdpr_json_key(&j, "solver");
    cdpr_json_begin_inline_object(&j);
    cdpr_json_key_string(&j, "method", info->method ? info->method : "");
    cdpr_json_key_int(&j, "steps", info->stats.steps);
    cdpr_json_key_int(&j, "rhs_evals", info->stats.rhs_evals);
    cdpr_json_key_int(&j, "rejected_steps", info->stats.error_test_fails);
    cdpr_json_key_int(&j, "restarts", info->stats.resets);
    cdpr_json_key_int(&j, "samples", info->stats.samples);
    cdpr_json_key_int(&j, "tower_solve_failures", info->stats.tower_failures);
    json_num(&j, "initial_residual", info->stats.init_residual);
    cdpr_json_end_object(&j);
    for (int k = 0; k < info->n_extra; ++k) json_num(&j, info->extra_names[k], info->extra_values[k]);
    cdpr_json_key(&j, "timing");
    cdpr_json_begin_inline_object(&j);
    json_num(&j, "wall_time_s", info->wall_time);
    json_num(&j, "real_time_factor", info->wall_time > 0 ? info->stats.t / info->wall_time : (double)NAN);
    cdpr_json_end_object(&j);
    cdpr_json_end_object(&j);
    return cdpr_json_finish(&j);
}

/* ---- a warning as a line ---- */

int cdpr_warning_format(const cdpr_warning *w, double run_time, char *buf, size_t size)
{
    char share[48] = "", extreme[48] = "";
    double d = run_time > 0 ? fmin(w->duration, run_time) : w->duration;
    if (run_time > 0 && d > 0) snprintf(share, sizeof share, ", %.3g%% of the run", 100.0 * d / run_time);
    if (isfinite(w->extreme)) snprintf(extreme, sizeof extreme, "; extreme %.4g", w->extreme);
    return snprintf(buf, size, "%s: %s (%.4g s%s, %ld time%s from t = %.4g s to %.4g s%s)", w->code, w->message, d, share,
                    w->count, w->count == 1 ? "" : "s", w->first_t, w->last_t, extreme);
}

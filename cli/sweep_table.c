/* sweep_table.c — DIR/runs.csv (one row per run, no timing: the same bytes whatever the threads or ranks)
 * and DIR/study.json (statistics of every metric over the study and per cell of its grid; the timing),
 * both built from the records of every run, in run order. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "report/json.h"
#include "sweep.h"

/* The metric columns: each class in the order of first appearance over the runs. */
typedef struct columns {
    char **names;
    unsigned char *klass;
    int n, cap;
} columns;

static int columns_add(columns *c, const char *name, int klass)
{
    for (int i = 0; i < c->n; ++i)
        if (!strcmp(c->names[i], name)) return 0;
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 32;
        char **nn = realloc(c->names, sizeof *nn * (size_t)cap);
        if (!nn) return -1;
        c->names = nn;
        unsigned char *kk = realloc(c->klass, (size_t)cap);
        if (!kk) return -1;
        c->klass = kk;
        c->cap = cap;
    }
    c->names[c->n] = sweep_strdup(name);
    c->klass[c->n] = (unsigned char)klass;
    return c->names[c->n++] ? 0 : -1;
}

static double record_value(const sweep_record *r, const char *name)
{
    for (int i = 0; i < r->n; ++i)
        if (!strcmp(r->names[i], name)) return r->values[i];
    return NAN;
}

/* ---- statistics ---- */

typedef struct stats {
    long n;
    double mean, std, min, p05, p25, median, p75, p95, max;
} stats;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Quantile p of sorted x[0..n) by linear interpolation between order statistics (numpy's default). */
static double quantile(const double *x, long n, double p)
{
    double h = (double)(n - 1) * p;
    long lo = (long)floor(h);
    if (lo >= n - 1) return x[n - 1];
    return x[lo] + (h - (double)lo) * (x[lo + 1] - x[lo]);
}

/* Statistics of x[0..n) (sorted in place); mean and standard deviation (n - 1) by Welford's recurrence. */
static stats compute_stats(double *x, long n)
{
    stats s = {n, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    if (n == 0) return s;
    double mean = 0, m2 = 0;
    for (long i = 0; i < n; ++i) {
        double d = x[i] - mean;
        mean += d / (double)(i + 1);
        m2 += d * (x[i] - mean);
    }
    s.mean = mean;
    s.std = n > 1 ? sqrt(m2 / (double)(n - 1)) : (double)NAN;
    qsort(x, (size_t)n, sizeof *x, cmp_double);
    s.min = x[0];
    s.max = x[n - 1];
    s.p05 = quantile(x, n, 0.05);
    s.p25 = quantile(x, n, 0.25);
    s.median = quantile(x, n, 0.5);
    s.p75 = quantile(x, n, 0.75);
    s.p95 = quantile(x, n, 0.95);
    return s;
}

static void json_stats(cdpr_json *j, const char *key, stats s)
{
    cdpr_json_key(j, key);
    cdpr_json_begin_inline_object(j);
    cdpr_json_key_int(j, "n", s.n);
    cdpr_json_key_number(j, "mean", s.mean);
    cdpr_json_key_number(j, "std", s.std);
    cdpr_json_key_number(j, "min", s.min);
    cdpr_json_key_number(j, "p05", s.p05);
    cdpr_json_key_number(j, "p25", s.p25);
    cdpr_json_key_number(j, "median", s.median);
    cdpr_json_key_number(j, "p75", s.p75);
    cdpr_json_key_number(j, "p95", s.p95);
    cdpr_json_key_number(j, "max", s.max);
    cdpr_json_end_object(j);
}

/* ---- the results ---- */

typedef struct results {
    const sweep_spec *spec;
    sweep_record *rec;
    columns cols;
    const sweep_timing *timing;
    double *buf; /* n_runs scratch values */
} results;

static int write_csv(FILE *f, const void *ctx)
{
    const results *r = ctx;
    const sweep_spec *spec = r->spec;
    const char *names[512];
    int nc = sweep_columns(spec, names, 512);
    fputs("run", f);
    for (int i = 0; i < nc; ++i) {
        fputc(',', f);
        sweep_csv_cell(f, names[i]);
    }
    fputs(",status", f);
    for (int i = 0; i < r->cols.n; ++i) {
        fputc(',', f);
        sweep_csv_cell(f, r->cols.names[i]);
    }
    fputs(",message\n", f);
    for (long i = 0; i < spec->n_runs; ++i) {
        sweep_run_def def;
        if (sweep_run_def_make(spec, i, &def) != 0) return -1;
        fprintf(f, "%ld", i);
        for (int k = 0; k < def.n_cells; ++k) {
            fputc(',', f);
            sweep_csv_cell(f, def.cells[k]);
        }
        sweep_run_def_free(&def);
        fprintf(f, ",%s", sweep_status_name(r->rec[i].status));
        for (int k = 0; k < r->cols.n; ++k) {
            char num[48];
            sweep_format_number(record_value(&r->rec[i], r->cols.names[k]), num, sizeof num);
            fputc(',', f);
            fputs(num, f);
        }
        fputc(',', f);
        sweep_csv_cell(f, r->rec[i].message);
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}

/* Statistics of one metric (or a timing figure when name is NULL and which selects it) over the complete
 * runs from first, step apart, count of them. */
static stats metric_stats(const results *r, const char *name, int which, long first, long count)
{
    long n = 0;
    for (long k = 0; k < count; ++k) {
        const sweep_record *rec = &r->rec[first + k];
        if (rec->status != SWEEP_COMPLETE) continue;
        double v = name ? record_value(rec, name)
                        : which == 0 ? rec->wall_time
                        : which == 1 ? rec->cpu_time
                                     : (rec->wall_time > 0 ? rec->sim_time / rec->wall_time : (double)NAN);
        if (isfinite(v)) r->buf[n++] = v;
    }
    return compute_stats(r->buf, n);
}

static void json_status_counts(cdpr_json *j, const results *r, long first, long count)
{
    long c[SWEEP_N_STATUS] = {0};
    for (long k = 0; k < count; ++k) c[r->rec[first + k].status]++;
    cdpr_json_key(j, "status");
    cdpr_json_begin_inline_object(j);
    for (int s = 0; s < SWEEP_N_STATUS; ++s) cdpr_json_key_int(j, sweep_status_name(s), c[s]);
    cdpr_json_end_object(j);
}

static void json_metrics(cdpr_json *j, const results *r, long first, long count)
{
    cdpr_json_key(j, "metrics");
    cdpr_json_begin_object(j);
    for (int k = 0; k < r->cols.n; ++k) json_stats(j, r->cols.names[k], metric_stats(r, r->cols.names[k], 0, first, count));
    cdpr_json_end_object(j);
}

static int write_json(FILE *f, const void *ctx)
{
    const results *r = ctx;
    const sweep_spec *spec = r->spec;
    cdpr_json j;
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_object(&j);
    cdpr_json_key_string(&j, "study", spec->file);
    cdpr_json_key_string(&j, "scenario", spec->scenario_name);
    char fp[32];
    snprintf(fp, sizeof fp, "%016llx", (unsigned long long)spec->fingerprint);
    cdpr_json_key_string(&j, "fingerprint", fp);
    cdpr_json_key_int(&j, "runs", spec->n_runs);
    cdpr_json_key_int(&j, "cells", spec->n_cells);
    cdpr_json_key_int(&j, "runs_per_cell", spec->n_runs / spec->n_cells);
    const char *names[512];
    int nc = sweep_columns(spec, names, 512);
    cdpr_json_key(&j, "columns");
    cdpr_json_begin_array(&j);
    for (int i = 0; i < nc; ++i) cdpr_json_string(&j, names[i]);
    cdpr_json_end_array(&j);
    json_status_counts(&j, r, 0, spec->n_runs);
    json_metrics(&j, r, 0, spec->n_runs);
    /* the cells of the grid: the groups over which samples and replicates vary */
    long per = spec->n_runs / spec->n_cells;
    if (per > 1) {
        cdpr_json_key(&j, "groups");
        cdpr_json_begin_array(&j);
        for (long c = 0; c < spec->n_cells; ++c) {
            sweep_run_def def;
            if (sweep_run_def_make(spec, c * per, &def) != 0) return -1;
            cdpr_json_begin_object(&j);
            cdpr_json_key_int(&j, "cell", c);
            cdpr_json_key_int(&j, "first_run", c * per);
            cdpr_json_key(&j, "values");
            cdpr_json_begin_inline_object(&j);
            int col = 0;
            if (spec->n_cases > 0) cdpr_json_key_string(&j, "case", def.cells[col++]);
            for (int k = 0; k < spec->n_keys; ++k, ++col)
                if (spec->keys[k].kind == SWEEP_LIST) cdpr_json_key_string(&j, spec->keys[k].path, def.cells[col]);
            cdpr_json_end_object(&j);
            sweep_run_def_free(&def);
            json_status_counts(&j, r, c * per, per);
            json_metrics(&j, r, c * per, per);
            cdpr_json_end_object(&j);
        }
        cdpr_json_end_array(&j);
    }
    /* timing: the one part that changes from one execution to the next */
    const sweep_timing *t = r->timing;
    cdpr_json_key(&j, "timing");
    cdpr_json_begin_object(&j);
    cdpr_json_key_number(&j, "wall_time_s", t->wall_time);
    cdpr_json_key_number(&j, "cpu_time_s", t->cpu_time);
    cdpr_json_key_int(&j, "ranks", t->ranks);
    cdpr_json_key_int(&j, "workers", t->workers);
    cdpr_json_key_int(&j, "runs_computed", t->computed);
    cdpr_json_key_number(&j, "runs_per_minute", t->computed > 0 && t->wall_time > 0 ? 60.0 * (double)t->computed / t->wall_time : (double)NAN);
    double wall = 0, cpu = 0;
    for (long i = 0; i < spec->n_runs; ++i) {
        if (isfinite(r->rec[i].wall_time)) wall += r->rec[i].wall_time;
        if (isfinite(r->rec[i].cpu_time)) cpu += r->rec[i].cpu_time;
    }
    cdpr_json_key_number(&j, "runs_wall_time_s", wall);
    cdpr_json_key_number(&j, "runs_cpu_time_s", cpu);
    json_stats(&j, "run_wall_time_s", metric_stats(r, NULL, 0, 0, spec->n_runs));
    json_stats(&j, "run_cpu_time_s", metric_stats(r, NULL, 1, 0, spec->n_runs));
    json_stats(&j, "real_time_factor", metric_stats(r, NULL, 2, 0, spec->n_runs));
    cdpr_json_end_object(&j);
    cdpr_json_end_object(&j);
    return cdpr_json_finish(&j);
}

int sweep_write_results(const sweep_spec *spec, const char *dir, const sweep_timing *timing)
{
    results r;
    memset(&r, 0, sizeof r);
    r.spec = spec;
    r.timing = timing;
    r.rec = calloc((size_t)spec->n_runs, sizeof *r.rec);
    r.buf = malloc(sizeof *r.buf * (size_t)spec->n_runs);
    int rc = r.rec && r.buf ? CLI_OK : CLI_FAILED;
    long loaded = 0;
    for (long i = 0; rc == CLI_OK && i < spec->n_runs; ++i, ++loaded) {
        char path[4096], err[160];
        size_t len;
        sweep_path(spec, dir, i, "json", path, sizeof path);
        char *text = sweep_read_file(path, 1 << 20, &len, err, sizeof err);
        if (!text || sweep_record_parse(spec, i, text, len, &r.rec[i], err, sizeof err) != 0) {
            fprintf(stderr, "%s: %s\n", path, err);
            rc = CLI_FAILED;
            free(text);
            break;
        }
        free(text);
        for (int k = 0; k < r.rec[i].n; ++k)
            if (columns_add(&r.cols, r.rec[i].names[k], r.rec[i].klass[k]) != 0) rc = CLI_FAILED;
    }
    if (rc == CLI_OK) {
        /* the classes in order: errors, warnings, the others (stable within each class) */
        columns sorted = {0};
        for (int c = 0; c < 3 && rc == CLI_OK; ++c)
            for (int k = 0; k < r.cols.n; ++k)
                if (r.cols.klass[k] == c && columns_add(&sorted, r.cols.names[k], c) != 0) rc = CLI_FAILED;
        for (int k = 0; k < r.cols.n; ++k) free(r.cols.names[k]);
        free(r.cols.names);
        free(r.cols.klass);
        r.cols = sorted;
    }
    if (rc == CLI_OK && (cli_write_file_atomic(dir, "runs.csv", write_csv, &r) != 0 ||
                         cli_write_file_atomic(dir, "study.json", write_json, &r) != 0)) {
        fprintf(stderr, "%s: cannot write runs.csv and study.json: %s\n", dir, strerror(errno));
        rc = CLI_FAILED;
    }
    for (long i = 0; i < loaded && r.rec; ++i) sweep_record_free(&r.rec[i]);
    for (int k = 0; k < r.cols.n; ++k) free(r.cols.names[k]);
    free(r.cols.names);
    free(r.cols.klass);
    free(r.rec);
    free(r.buf);
    return rc;
}

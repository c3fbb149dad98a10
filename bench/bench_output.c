/* bench_output.c — what writing the results costs beside the physics (public headers only).
 *
 * 1. The rows of the paper run in open loop (265 s at 100 Hz, 65 columns) are simulated once and kept
 *    in memory; then each writer is timed on them, best of the repeats in process CPU time: the CSV
 *    as printf("%.10g") writes it (the writer cdpr had before), the CSV through cdpr_series (the same
 *    bytes, checked), 17 digits, a column subset, every 10th row, .npy, and the summary statistics.
 * 2. The ratio process / simulation: the CPU time of the whole `cdpr run` process (spawned, its CPU
 *    time from getrusage) over the CPU time of the same simulation in this process (scenario loaded,
 *    model, trajectory and simulation created, every row computed, nothing written), best of the
 *    repeats, interleaved; for the open-loop paper run (CSV and .npy) and the compensated one.
 * Usage: bench_output [repeats] [path to cdpr]  (default 5, and ../cdpr beside this program) */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <limits.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cdpr/report.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"

extern char **environ;

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void diag(void *u, const char *file, int line, int col, const char *path, const char *msg)
{
    (void)u;
    fprintf(stderr, "%s:%d:%d: %s: %s\n", file, line, col, path, msg);
}

static void issue(void *u, const char *path, const char *msg)
{
    (void)u;
    fprintf(stderr, "%s: %s\n", path, msg);
}

/* The paper's runs as `cdpr paper` makes them (cli/cmd_paper.c). */
static const char *const open_loop[] = {"control.enabled=false", "sensors.ideal=true", "wind.enabled=false",
                                        "damper.enabled=false"};
static const char *const closed_loop[] = {"control.enabled=true", "sensors.ideal=true", "wind.enabled=false",
                                          "damper.enabled=false"};
static const char *const open_loop_npy[] = {"control.enabled=false", "sensors.ideal=true", "wind.enabled=false",
                                            "damper.enabled=false", "output.format=npy"};
enum { N_SETS = 4 };

typedef struct table {
    int n_cols;
    long n_rows;
    char **names;
    double *rows; /* n_rows x n_cols */
} table;

/* Simulates a run in this process: load, create, every row; keeps the rows when keep is given.
 * Returns the CPU time, or -1. */
static double simulate(const char *const *sets, table *keep)
{
    double c0 = cpu_now();
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    if (cdpr_scenario_load_string("paper", text, strlen(text), sets, N_SETS, &sc, diag, NULL) != CDPR_OK) return -1;
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    cdpr_sim *s = NULL;
    char err[256];
    if (cdpr_model_create(&sc.robot, &m, err, sizeof err) != CDPR_OK ||
        cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err) != CDPR_OK)
        return -1;
    cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
    if (cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, issue, NULL) != CDPR_OK) return -1;
    const char *const *names;
    int nc = cdpr_sim_columns(s, &names);
    long nr = cdpr_sim_row_count(s);
    double *rows = malloc(sizeof(double) * (size_t)nc * (size_t)(keep ? nr : 1));
    long k = 0;
    cdpr_status st;
    while ((st = cdpr_sim_next_row(s, rows + (keep ? (size_t)k * (size_t)nc : 0))) == CDPR_OK) ++k;
    double cpu = cpu_now() - c0;
    if (st != CDPR_ERR_RANGE) cpu = -1;
    if (keep) {
        keep->n_cols = nc;
        keep->n_rows = k;
        keep->rows = rows;
        keep->names = malloc(sizeof(char *) * (size_t)nc);
        for (int i = 0; i < nc; ++i) {
            keep->names[i] = malloc(strlen(names[i]) + 1);
            strcpy(keep->names[i], names[i]);
        }
    } else {
        free(rows);
    }
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return cpu;
}

/* ---- writers on the kept rows ---- */

typedef struct writer_fig {
    double cpu;   /* s, best */
    long bytes;   /* file size */
    long numbers; /* numbers written */
    long rows;    /* rows written */
} writer_fig;

static long file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fclose(f);
    return n;
}

/* The writer cdpr had before: fprintf("%.10g") per number into a stdio stream. */
static double write_printf(const table *t, const char *path)
{
    double c0 = cpu_now();
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    cdpr_csv_write_header(f, t->n_cols, (const char *const *)t->names);
    for (long r = 0; r < t->n_rows; ++r) {
        const double *row = t->rows + (size_t)r * (size_t)t->n_cols;
        for (int i = 0; i < t->n_cols; ++i) fprintf(f, "%s%.10g", i ? "," : "", row[i] == 0.0 ? 0.0 : row[i]);
        fputc('\n', f);
    }
    fclose(f);
    return cpu_now() - c0;
}

static double write_series(const table *t, const char *path, const cdpr_output_def *od, long *rows)
{
    double c0 = cpu_now();
    cdpr_series *w = NULL;
    if (cdpr_series_open(path, od, t->n_cols, (const char *const *)t->names, &w) != CDPR_OK) return -1;
    for (long r = 0; r < t->n_rows; ++r) cdpr_series_write(w, t->rows + (size_t)r * (size_t)t->n_cols);
    *rows = cdpr_series_rows(w);
    if (cdpr_series_close(w) != 0) return -1;
    return cpu_now() - c0;
}

static double summarize(const table *t)
{
    double c0 = cpu_now();
    cdpr_summary *s = cdpr_summary_create(t->n_cols, (const char *const *)t->names);
    cdpr_summary_track_difference(s, "ez_est_error", "ez_est", "ez");
    for (long r = 0; r < t->n_rows; ++r) cdpr_summary_add(s, t->rows + (size_t)r * (size_t)t->n_cols);
    double cpu = cpu_now() - c0;
    cdpr_summary_destroy(s);
    return cpu;
}

static int same_file(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    while (same) {
        int ca = fgetc(fa), cb = fgetc(fb);
        if (ca != cb) same = 0;
        if (ca == EOF || cb == EOF) break;
    }
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return same;
}

/* ---- the whole process ---- */

/* Runs `cdpr run` with the sets into dir; returns its CPU time (user + system) and sets *wall. */
static double run_process(const char *cdpr, const char *const *sets, int n_sets, const char *dir, double *wall)
{
    char *argv[32];
    int a = 0;
    argv[a++] = (char *)cdpr;
    argv[a++] = "run";
    for (int k = 0; k < n_sets; ++k) {
        argv[a++] = "--set";
        argv[a++] = (char *)sets[k];
    }
    argv[a++] = "-o";
    argv[a++] = (char *)dir;
    argv[a++] = "--quiet";
    argv[a] = NULL;
    struct rusage before, after;
    getrusage(RUSAGE_CHILDREN, &before);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    pid_t pid;
    double w0 = wall_now();
    int rc = posix_spawn(&pid, cdpr, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        fprintf(stderr, "bench_output: cannot run %s: %s\n", cdpr, strerror(rc));
        return -1;
    }
    int status;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench_output: %s run failed\n", cdpr);
        return -1;
    }
    *wall = wall_now() - w0;
    getrusage(RUSAGE_CHILDREN, &after);
    double u = (double)(after.ru_utime.tv_sec - before.ru_utime.tv_sec) + 1e-6 * (double)(after.ru_utime.tv_usec - before.ru_utime.tv_usec);
    double s = (double)(after.ru_stime.tv_sec - before.ru_stime.tv_sec) + 1e-6 * (double)(after.ru_stime.tv_usec - before.ru_stime.tv_usec);
    return u + s;
}

static double min_pos(double a, double b) { return a < 0 ? b : b < 0 ? a : a < b ? a : b; }

int main(int argc, char **argv)
{
    int repeats = argc > 1 ? atoi(argv[1]) : 5;
    if (repeats < 1) repeats = 1;
    char cdpr[PATH_MAX];
    if (argc > 2) {
        snprintf(cdpr, sizeof cdpr, "%s", argv[2]);
    } else {
        char self[PATH_MAX];
        ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
        if (n <= 0) return 1;
        self[n] = 0;
        snprintf(cdpr, sizeof cdpr, "%s/../cdpr", dirname(self));
    }
    char tmp[] = "/tmp/bench_output_XXXXXX";
    if (!mkdtemp(tmp)) return 1;
    char p_printf[PATH_MAX], p_csv[PATH_MAX], p_other[PATH_MAX], d_run[PATH_MAX];
    snprintf(p_printf, sizeof p_printf, "%s/printf.csv", tmp);
    snprintf(p_csv, sizeof p_csv, "%s/series.csv", tmp);
    snprintf(p_other, sizeof p_other, "%s/other", tmp);
    snprintf(d_run, sizeof d_run, "%s/run", tmp);

    /* 1. writers on the open-loop paper run's rows */
    table t;
    if (simulate(open_loop, &t) < 0) return 1;
    enum { W_PRINTF, W_CSV, W_CSV17, W_ERRORS, W_EVERY10, W_NPY, W_SUMMARY, N_W };
    static const char *const wname[N_W] = {"csv_printf", "csv", "csv_p17", "csv_errors", "csv_every10", "npy", "summary"};
    static const char *const wdoc[N_W] = {
        "fprintf(\"%.10g\") per number: the writer cdpr had before",
        "cdpr_series, precision 10: the default timeseries.csv (same bytes as csv_printf)",
        "precision 17: every double reads back exactly",
        "columns: errors (t + 6 of 65 columns)",
        "every: 10 (one row in ten written)",
        "timeseries.npy, exact float64 records",
        "summary statistics (cdpr_summary_add, every row, every column)"};
    writer_fig fig[N_W];
    memset(fig, 0, sizeof fig);
    for (int k = 0; k < N_W; ++k) fig[k].cpu = -1;
    cdpr_output_def od[N_W];
    for (int k = 0; k < N_W; ++k) od[k] = cdpr_default_output_def();
    od[W_CSV17].precision = 17;
    od[W_ERRORS].columns = CDPR_COLUMNS_ERRORS;
    od[W_EVERY10].every = 10;
    od[W_NPY].format = CDPR_SERIES_NPY;
    for (int r = 0; r < repeats; ++r) {
        for (int k = 0; k < N_W; ++k) {
            double c;
            long rows = t.n_rows;
            const char *path = k == W_CSV ? p_csv : p_other;
            if (k == W_PRINTF) c = write_printf(&t, p_printf), path = p_printf;
            else if (k == W_SUMMARY) c = summarize(&t), path = NULL;
            else c = write_series(&t, path, &od[k], &rows);
            if (c < 0) {
                fprintf(stderr, "bench_output: writer %s failed\n", wname[k]);
                return 1;
            }
            fig[k].cpu = min_pos(fig[k].cpu, c);
            fig[k].bytes = path ? file_size(path) : 0;
            fig[k].rows = rows;
            int cols = k == W_ERRORS ? 7 : t.n_cols;
            fig[k].numbers = rows * cols;
        }
    }
    int identical = same_file(p_printf, p_csv);
    printf("rows of the open-loop paper run: %ld x %d columns; best of %d, process CPU time\n", t.n_rows, t.n_cols, repeats);
    printf("%-12s %9s %9s %9s %9s   %s\n", "writer", "ns/row", "ns/number", "MB", "ms", "what");
    for (int k = 0; k < N_W; ++k)
        printf("%-12s %9.0f %9.1f %9.2f %9.1f   %s\n", wname[k], 1e9 * fig[k].cpu / (double)t.n_rows,
               fig[k].numbers ? 1e9 * fig[k].cpu / (double)fig[k].numbers : 0.0, 1e-6 * (double)fig[k].bytes, 1e3 * fig[k].cpu,
               wdoc[k]);
    printf("csv_speedup  %.1fx   (csv_printf / csv; the files are %s)\n", fig[W_PRINTF].cpu / fig[W_CSV].cpu,
           identical ? "byte-identical" : "DIFFERENT");
    printf("(ns/row is per row of the run: decimated and column-subset writers are charged to all %ld rows)\n\n", t.n_rows);

    /* 2. process / simulation */
    enum { N_CASES = 3 };
    const char *const *cases[N_CASES] = {open_loop, open_loop_npy, closed_loop};
    const int case_sets[N_CASES] = {N_SETS, N_SETS + 1, N_SETS};
    const char *case_name[N_CASES] = {"open_loop", "open_npy", "closed_loop"};
    const char *case_doc[N_CASES] = {"the paper's no-compensation run; target <= 1.5", "the same with output.format=npy",
                                     "the paper's compensated run (1 kHz loop)"};
    double sim_cpu[N_CASES], proc_cpu[N_CASES], proc_wall[N_CASES];
    for (int c = 0; c < N_CASES; ++c) sim_cpu[c] = proc_cpu[c] = proc_wall[c] = -1;
    for (int r = 0; r < repeats; ++r)
        for (int c = 0; c < N_CASES; ++c) {
            double w = 0;
            double s = simulate(cases[c], NULL); /* output settings do not change the simulation */
            double p = run_process(cdpr, cases[c], case_sets[c], d_run, &w);
            if (s < 0 || p < 0) return 1;
            sim_cpu[c] = min_pos(sim_cpu[c], s);
            proc_cpu[c] = min_pos(proc_cpu[c], p);
            proc_wall[c] = min_pos(proc_wall[c], w);
        }
    printf("whole `cdpr run` process (time series at 100 Hz, summary.json, resolved.yaml) over the simulation\n");
    printf("alone (load + create + every row, nothing written), CPU time, best of %d interleaved:\n", repeats);
    for (int c = 0; c < N_CASES; ++c)
        printf("%-12s process %.3f s, simulation %.3f s, ratio %.2f   (%s; process wall %.3f s)\n", case_name[c],
               proc_cpu[c], sim_cpu[c], proc_cpu[c] / sim_cpu[c], case_doc[c], proc_wall[c]);

    for (int i = 0; i < t.n_cols; ++i) free(t.names[i]);
    free(t.names);
    free(t.rows);
    remove(p_printf);
    remove(p_csv);
    remove(p_other);
    static const char *const run_files[] = {"timeseries.csv", "timeseries.npy", "summary.json", "resolved.yaml",
                                            ".cdpr-output"};
    for (size_t k = 0; k < sizeof run_files / sizeof run_files[0]; ++k) {
        char p[PATH_MAX + 32];
        snprintf(p, sizeof p, "%s/%s", d_run, run_files[k]);
        remove(p);
    }
    rmdir(d_run);
    rmdir(tmp);
    return 0;
}

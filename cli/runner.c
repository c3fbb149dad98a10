/* runner.c — runs one scenario into a directory: timeseries.csv (or .npy, or none), summary.json,
 * resolved.yaml. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static int write_resolved(FILE *f, const void *ctx) { return cdpr_scenario_write_yaml(ctx, f) == CDPR_OK ? 0 : -1; }

typedef struct summary_ctx {
    const cdpr_summary *s;
    const cdpr_run_info *info;
} summary_ctx;

static int write_summary(FILE *f, const void *ctx)
{
    const summary_ctx *c = ctx;
    return cdpr_summary_write_json(c->s, c->info, f);
}

static void progress(const char *label, double t, double T, int done)
{
    int width = 30, fill = T > 0 ? (int)(width * t / T + 0.5) : width;
    if (fill > width) fill = width;
    fprintf(stderr, "\r%-28.28s [", label ? label : "run");
    for (int k = 0; k < width; ++k) fputc(k < fill ? '#' : ' ', stderr);
    fprintf(stderr, "] %3.0f%%  t = %.1f / %.1f s%s", T > 0 ? 100.0 * t / T : 100.0, t, T, done ? "\n" : "");
    fflush(stderr);
}

/* Quiet runs: the first problem as "path: message" in the result, and their number. */
typedef struct capture {
    cli_run_result *res;
    int count;
} capture;

static void capture_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    capture *c = user;
    if (c->count++ == 0)
        snprintf(c->res->message, sizeof c->res->message, "%s%s%s", path ? path : "", path && path[0] ? ": " : "",
                 message);
}

/* The text of summary.json in memory (quiet runs), or NULL when out of memory. */
static char *summary_text(const summary_ctx *ctx)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return NULL;
    int rc = write_summary(f, ctx);
    if (fclose(f) != 0 || rc != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

static char **copy_names(int n, const char *const *names)
{
    char **c = calloc((size_t)n + 1, sizeof *c);
    if (!c) return NULL;
    for (int i = 0; i < n; ++i) {
        size_t len = strlen(names[i]) + 1;
        c[i] = malloc(len);
        if (c[i]) memcpy(c[i], names[i], len);
    }
    return c;
}

void cli_run_result_free(cli_run_result *res)
{
    cdpr_summary_destroy(res->summary);
    free(res->warnings);
    res->warnings = NULL;
    res->n_warnings = 0;
    if (res->names) {
        for (int i = 0; i < res->n_cols; ++i) free((char *)res->names[i]);
        free((void *)res->names);
    }
    free(res->summary_json);
    res->summary = NULL;
    res->names = NULL;
    res->summary_json = NULL;
}

int cli_run_scenario(const cdpr_scenario *sc, const cli_run_opts *opts, cli_run_result *res)
{
    memset(res, 0, sizeof *res);
    const int quiet = opts->quiet;
    cli_world w;
    cdpr_sim *sim = NULL;
    cdpr_status st;
    cdpr_scenario_world own = {0}; /* quiet runs set up here: every check of cdpr_scenario_setup, problems captured */
    const cdpr_scenario_world *world = opts->world;
    if (quiet && !world) {
        capture cap = {res, 0};
        st = cdpr_scenario_setup(sc, 1, &own, capture_diag, &cap);
        if (st != CDPR_OK) {
            if (cap.count == 0)
                snprintf(res->message, sizeof res->message, "the simulation could not be set up: %s", cdpr_status_string(st));
            return res->exit_code = (st == CDPR_ERR_INPUT ? CLI_BAD_INPUT : CLI_FAILED);
        }
        world = &own;
    }
    if (world) { /* set up by the caller (which frees it) or just above */
        memset(&w, 0, sizeof w);
        sim = world->sim;
    } else {
        if (cli_build_world(sc, &w) != CLI_OK) return res->exit_code = CLI_BAD_INPUT;
        cli_diag d = {0, sc};
        cdpr_sim_modules mods = cdpr_scenario_modules(sc);
        mods.nominal = w.nominal;
        st = cdpr_sim_create_with(w.model, w.traj, &sc->simulation, &sc->output, &mods, &sim, cli_print_issue, &d);
        if (st != CDPR_OK) {
            if (d.count == 0) fprintf(stderr, "%s: the simulation could not be set up: %s\n", sc->source, cdpr_status_string(st));
            cli_free_world(&w);
            return res->exit_code = (st == CDPR_ERR_INPUT ? CLI_BAD_INPUT : CLI_FAILED);
        }
    }
    /* the pre-flight check, when the caller has not run it */
    cdpr_warning own_pre[CLI_PREFLIGHT_MAX];
    int n_pre = opts->n_pre;
    const cdpr_warning *pre = opts->pre;
    if (!pre && opts->preflight) {
        /* a quiet run (a study's) keeps the findings for its summary and record, nothing to stderr */
        int found = cli_preflight(sim, quiet ? NULL : (opts->label ? opts->label : sc->source), opts->strict, own_pre,
                                  &n_pre);
        pre = own_pre;
        if (found > 0 && opts->strict) {
            if (!quiet)
                fprintf(stderr, "%s: not run: --strict and the pre-flight check found %d problem%s\n",
                        opts->label ? opts->label : sc->source, found, found == 1 ? "" : "s");
            if (!opts->world) cdpr_sim_destroy(sim);
            cli_free_world(&w);
            snprintf(res->message, sizeof res->message, "--strict: the pre-flight check found %d problem%s", found,
                     found == 1 ? "" : "s");
            return res->exit_code = CLI_STRICT;
        }
    }
    const char *const *names;
    int nc = cdpr_sim_columns(sim, &names);
    res->names = (const char *const *)copy_names(nc, names);
    res->n_cols = nc;
    res->summary = cdpr_summary_create(nc, res->names);
    double *row = malloc(sizeof(double) * (size_t)nc);
    /* the time series goes to timeseries.<ext>.partial, renamed when the run ends well */
    const char *ext = cdpr_series_format_extension((cdpr_series_format)sc->output.format);
    char ts_tmp[4096] = "", ts_fin[4096] = "";
    cdpr_series *ts = NULL;
    cdpr_status ts_st = CDPR_OK;
    if (ext && opts->dir) {
        snprintf(ts_tmp, sizeof ts_tmp, "%s/timeseries.%s.partial", opts->dir, ext);
        snprintf(ts_fin, sizeof ts_fin, "%s/timeseries.%s", opts->dir, ext);
        snprintf(res->series, sizeof res->series, "timeseries.%s", ext);
        if (res->names) ts_st = cdpr_series_open(ts_tmp, &sc->output, nc, res->names, &ts);
    }
    if (!row || !res->summary || !res->names || ts_st != CDPR_OK) {
        if (quiet)
            snprintf(res->message, sizeof res->message, "cannot write the results: %s",
                     ts_st == CDPR_ERR_IO ? strerror(errno) : "out of memory");
        else
            fprintf(stderr, "%s: cannot write the results: %s\n", opts->dir,
                    ts_st == CDPR_ERR_IO ? strerror(errno) : "out of memory");
        cdpr_series_close(ts);
        if (ts_tmp[0]) remove(ts_tmp);
        free(row);
        if (!world) cdpr_sim_destroy(sim);
        cdpr_scenario_world_free(&own);
        cli_free_world(&w);
        return res->exit_code = CLI_FAILED;
    }
    cdpr_summary_track_difference(res->summary, "ez_est_error", "ez_est", "ez");
    /* From here on a signal only asks the loop below to stop, so that the rows computed so far are
     * written and marked "interrupted". Before (loading, the rest-length table, the equilibrium: seconds
     * for a long run) nothing has been computed that could be kept, and the library cannot be asked to
     * stop, so `cdpr run` leaves SIGINT/SIGTERM their default action there: the process ends at once
     * (cdpr paper installs the handlers before its first run, to finish results.md). */
    if (!quiet) cli_install_signal_handlers();
    double t0 = cli_now(), last_draw = -1.0, T = cdpr_sim_duration(sim);
    const char *status = "complete";
    res->exit_code = CLI_OK;
    for (;;) {
        int sig = quiet ? (opts->stop ? atomic_load(opts->stop) : 0) : (int)cli_stop_signal;
        if (sig) {
            status = "interrupted";
            res->exit_code = cli_exit_for_signal(sig);
            snprintf(res->message, sizeof res->message, "stopped by signal %d at t = %.3f s", sig,
                     cdpr_sim_get_stats(sim).t);
            break;
        }
        st = cdpr_sim_next_row(sim, row);
        if (st == CDPR_ERR_RANGE) break;
        if (st != CDPR_OK) {
            status = "failed";
            res->exit_code = CLI_FAILED;
            snprintf(res->message, sizeof res->message, "%s", cdpr_sim_error(sim));
            break;
        }
        cdpr_summary_add(res->summary, row); /* every row, whatever is written */
        if (ts && cdpr_series_write(ts, row) != 0) {
            status = "failed";
            res->exit_code = CLI_FAILED;
            snprintf(res->message, sizeof res->message, "writing the time series failed");
            break;
        }
        if (opts->progress) {
            double now = cli_now();
            if (now - last_draw > 0.1) {
                progress(opts->label, row[0], T, 0);
                last_draw = now;
            }
        }
    }
    res->wall_time = cli_now() - t0;
    res->stats = cdpr_sim_get_stats(sim);
    if (opts->progress) progress(opts->label, res->stats.t, T, 1);
    /* the warnings: the pre-flight's, then the simulation's */
    if (!cdpr_sim_signals_const(sim)->has_estimate) cdpr_summary_invalidate(res->summary, "ez_est_error");
    int nsw = cdpr_sim_warning_count(sim);
    res->warnings = malloc(sizeof *res->warnings * (size_t)(n_pre + nsw + 1));
    if (res->warnings) {
        for (int k = 0; k < n_pre; ++k) res->warnings[res->n_warnings++] = pre[k];
        for (int k = 0; k < nsw; ++k) res->warnings[res->n_warnings++] = *cdpr_sim_warning(sim, k);
    }
    res->warnings_dropped = cdpr_sim_warnings_dropped(sim);
    int n_warn = res->n_warnings + (res->warnings_dropped > 0);
    if (res->exit_code == CLI_OK && n_warn > 0) status = "complete_with_warnings";
    if (res->exit_code == CLI_OK && n_warn > 0 && opts->strict) {
        status = "failed";
        res->exit_code = CLI_STRICT;
        snprintf(res->message, sizeof res->message, "--strict: the run has %ld warning%s", res->n_warnings + res->warnings_dropped,
                 res->n_warnings + res->warnings_dropped == 1 ? "" : "s");
    }
    int io_fail = cdpr_series_close(ts) != 0;
    if (res->exit_code != CLI_FAILED && ts_tmp[0] && !io_fail && rename(ts_tmp, ts_fin) != 0) io_fail = 1;
    if (res->exit_code == CLI_STRICT && opts->dir) {
        char p[4096];
        snprintf(p, sizeof p, "%s/error.txt", opts->dir);
        FILE *e = fopen(p, "w");
        if (e) {
            fprintf(e, "%s\n", res->message);
            fclose(e);
        }
    }
    if (res->exit_code == CLI_FAILED && !opts->dir) {
        /* a study's run without files: the message says it all */
    } else if (res->exit_code == CLI_FAILED) {
        /* keep the rows for debugging under a name that does not look finished, and say why */
        if (!quiet) fprintf(stderr, "%s: the run failed: %s\n", sc->source, res->message);
        char p[4096];
        snprintf(p, sizeof p, "%s/error.txt", opts->dir);
        FILE *e = fopen(p, "w");
        if (e) {
            fprintf(e, "%s\n", res->message);
            fclose(e);
        }
    } else {
        if (io_fail) {
            if (quiet)
                snprintf(res->message, sizeof res->message, "%s: cannot finish writing the results", opts->dir);
            else
                fprintf(stderr, "%s: cannot finish writing the results\n", opts->dir);
            res->exit_code = CLI_FAILED;
        }
        cdpr_run_info info;
        memset(&info, 0, sizeof info);
        info.scenario = sc->source;
        info.status = status;
        info.message = res->message;
        info.duration = T;
        info.stats = res->stats;
        info.method = cdpr_method_name(cdpr_sim_method(sim));
        info.wall_time = res->wall_time;
        const char *extra_names[] = {"estimator_sensitivity_mm_per_N"};
        double extra_values[] = {1e3 * cdpr_sim_estimator_sensitivity(sim)};
        info.n_extra = 1;
        info.extra_names = extra_names;
        info.extra_values = extra_values;
        info.n_warnings = res->n_warnings;
        info.warnings = res->warnings;
        info.warnings_dropped = res->warnings_dropped;
        summary_ctx ctx = {res->summary, &info};
        if (opts->dir && (cli_write_file_atomic(opts->dir, "resolved.yaml", write_resolved, sc) != 0 ||
                          cli_write_file_atomic(opts->dir, "summary.json", write_summary, &ctx) != 0)) {
            if (quiet)
                snprintf(res->message, sizeof res->message, "%s: cannot write the summary", opts->dir);
            else
                fprintf(stderr, "%s: cannot write the summary\n", opts->dir);
            res->exit_code = CLI_FAILED;
        }
        if (quiet && res->exit_code != CLI_FAILED && !(res->summary_json = summary_text(&ctx))) {
            snprintf(res->message, sizeof res->message, "out of memory writing the summary");
            res->exit_code = CLI_FAILED;
        }
    }
    /* the simulation's warnings (the pre-flight's were printed before it) */
    if (!quiet && (res->n_warnings > n_pre || res->warnings_dropped))
        cli_print_warnings(stderr, opts->label ? opts->label : sc->source, res->n_warnings - n_pre, res->warnings + n_pre,
                           res->warnings_dropped, res->stats.t);
    if (res->exit_code == CLI_STRICT && !quiet) fprintf(stderr, "%s: the run failed: %s\n", sc->source, res->message);
    free(row);
    if (!world) cdpr_sim_destroy(sim);
    cdpr_scenario_world_free(&own);
    cli_free_world(&w);
    return res->exit_code;
}

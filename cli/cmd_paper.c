/* cmd_paper.c — `cdpr paper [SCENARIO.yaml] [-o DIR] [--only NAME] [--set KEY=VALUE] [--force] [--quiet]`
 *
 * Runs the scenarios behind the paper's figures 1-11 (each one the paper scenario plus a few
 * overrides, table `paper_runs` below), draws the figures with gnuplot and writes DIR/results.md.
 * The runs go to DIR/runs/<name>/ (timeseries.csv, summary.json, resolved.yaml, plots/).
 *
 * The work is shared by -j threads (default: one per core): the runs first, each on a thread of
 * its own (the library holds no global state), then the gnuplot scripts, one gnuplot process per
 * thread, as soon as their data exist (a run's plots once it ends, the paper's figures once every
 * run has). What is written does not depend on the number of threads; only DIR/timing.md, which
 * says how long everything took, does.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cdpr/estimator.h"
#include "cdpr/kinematics.h"
#include "cli.h"
#include "plot.h"
#include "view.h"

/* ==== The runs behind the figures: the one place to change what each run is. ====
 * Each run is the base scenario plus these overrides (the `--set` syntax), applied in order,
 * then the user's own --set values. A run whose overrides the loader rejects is reported as
 * skipped in results.md, with the loader's message. */
enum { PAPER_MAX_SETS = 8 };

typedef struct paper_run_def {
    const char *name;  /* directory under DIR/runs, and the name --only takes */
    const char *label; /* legend entry in the figures */
    const char *color; /* its colour in the figures */
    const char *what;  /* one line for results.md */
    const char *sets[PAPER_MAX_SETS];
} paper_run_def;

static const paper_run_def paper_runs[] = {
    {"open_loop", "open loop", "#D55E00",
     "no compensation, no wind, no damper (the baseline of III.A-B); ideal sensors feed only the estimate",
     {"control.enabled=false", "sensors.ideal=true", "wind.enabled=false", "damper.enabled=false"}},
    {"compensated", "compensated", "#0072B2", "PID compensation from the lower-cable estimator (III.C-D), ideal sensors",
     {"control.enabled=true", "sensors.ideal=true", "wind.enabled=false", "damper.enabled=false"}},
    {"wind_open_loop", "open loop (wind)", "#D55E00", "wind pulsations (III.E), no compensation; ideal sensors",
     {"control.enabled=false", "sensors.ideal=true", "wind.enabled=true", "damper.enabled=false"}},
    {"wind_unfiltered", "unfiltered (wind)", "#CC79A7", "wind; compensation on the raw error signals",
     {"control.enabled=true", "sensors.ideal=true", "wind.enabled=true", "filter.enabled=false", "damper.enabled=false"}},
    {"wind_filtered", "filtered (wind)", "#0072B2", "wind; compensation through the two-channel filter (III.E)",
     {"control.enabled=true", "sensors.ideal=true", "wind.enabled=true", "filter.enabled=true", "damper.enabled=false"}},
    {"damper", "damper (wind)", "#009E73", "as wind_filtered, plus the torsional dynamic damper (III.F)",
     {"control.enabled=true", "sensors.ideal=true", "wind.enabled=true", "filter.enabled=true", "damper.enabled=true"}},
    {"final", "final", "#000000", "as damper, with the default (noisy) sensors (IV)",
     {"control.enabled=true", "sensors.ideal=false", "wind.enabled=true", "filter.enabled=true", "damper.enabled=true"}},
};
enum { N_RUNS = (int)(sizeof paper_runs / sizeof paper_runs[0]) };

/* ==== The figures: which paper figure, drawn how, from which runs. ==== */
typedef enum fig_kind {
    FK_ROBOT,       /* 3-D view of the model */
    FK_FRUSTUM,     /* the lower cables' geometry of eq. 8-10 */
    FK_ESTIMATE,    /* estimated vs true vertical error */
    FK_POSITION,    /* ex, ey, ez: a panel each, a colour per run */
    FK_ORIENTATION, /* eroll, epitch, eyaw: a panel each, a colour per run */
    FK_ERRORS,      /* one run: position errors and orientation errors */
    FK_YAW,         /* one run: yaw angles and moments of platform and damper */
    FK_LOADS        /* one run: cable tensions and tower deflections */
} fig_kind;

typedef struct paper_fig_def {
    const char *name;  /* file stem in DIR */
    const char *paper; /* the paper's figure and section */
    const char *title;
    fig_kind kind;
    const char *runs[3]; /* the runs it draws (FK_FRUSTUM: where the real drop is read) */
} paper_fig_def;

static const paper_fig_def paper_figs[] = {
    {"fig01", "Fig. 1, I", "The robot: towers, cables, platform and trajectory", FK_ROBOT, {NULL}},
    {"fig02", "Fig. 2, III.C", "Geometry of the lower cables (eq. 8–10)", FK_FRUSTUM, {"open_loop"}},
    {"fig03", "Fig. 3, III.C", "Estimation of the vertical position error: estimate Δh vs true e_z", FK_ESTIMATE,
     {"compensated", "open_loop"}},
    {"fig04", "Fig. 4, III.D", "Position errors without and with compensation", FK_POSITION, {"open_loop", "compensated"}},
    {"fig05", "Fig. 5, III.D", "Orientation errors without and with compensation", FK_ORIENTATION,
     {"open_loop", "compensated"}},
    {"fig06", "Fig. 6, III.E", "Position errors with wind: open loop, compensation unfiltered and filtered", FK_POSITION,
     {"wind_open_loop", "wind_unfiltered", "wind_filtered"}},
    {"fig07", "Fig. 7, III.E", "Orientation errors with wind: open loop, compensation unfiltered and filtered", FK_ORIENTATION,
     {"wind_open_loop", "wind_unfiltered", "wind_filtered"}},
    {"fig08", "Fig. 8, III.F", "Position and orientation errors with the damper", FK_ERRORS, {"damper"}},
    {"fig09", "Fig. 9, III.F", "Angles of rotation and moments of platform and damper", FK_YAW, {"damper"}},
    {"fig10", "Fig. 10, IV", "Position and orientation errors, final configuration", FK_ERRORS, {"final"}},
    {"fig11", "Fig. 11, IV", "Cable tensions and tower deflections, final configuration", FK_LOADS, {"final"}},
};
enum { N_FIGS = (int)(sizeof paper_figs / sizeof paper_figs[0]) };

/* Most threads -j takes (more than the runs and gnuplot jobs at once would only wait). */
enum { PAPER_MAX_JOBS = 64 };

/* ==== State of one invocation ==== */

typedef enum run_status { RUN_NOT_SELECTED, RUN_PENDING, RUN_SKIPPED, RUN_COMPLETE, RUN_FAILED, RUN_INTERRUPTED } run_status;

typedef struct run_state {
    run_status status;
    char reason[400];   /* why skipped / failed */
    cli_run_result res; /* statistics (res.summary) when it ran */
    int ran;
    int replay;         /* 1: runs/<name>/replay.html written (the final configuration), -1: it failed */
    double plot_time;   /* s, gnuplot's wall time for its plots/ */
    int plot_failures;  /* figures of its plots/ that failed */
    plot_csv csv;       /* the scanned time series, for the figures */
    int have_csv;
    char data[160];     /* its CSV relative to DIR */
    char kept[160];     /* the rows the figures draw (plots/data.csv) relative to DIR, "" if none */
    int stop_sig;       /* the signal that stopped it */
    int prepared;       /* 1: its plots' scripts are written, their jobs in `plots` */
    plot_run_report rep;
    plot_batch *plots;  /* its plots' gnuplot jobs */
} run_state;

typedef enum fig_status { FIG_NOT_DRAWN, FIG_DRAWN, FIG_SKIPPED, FIG_FAILED, FIG_SCRIPT_ONLY } fig_status;

typedef struct fig_state {
    fig_status status;
    char note[300];
} fig_state;

typedef struct paper_ctx {
    const char *dir;
    const char *scenario;          /* NULL: the embedded paper scenario */
    const char **user_sets;
    int n_user_sets;
    int force, quiet, tty, formats;
    int jobs;                      /* threads (-j) */
    int no_run_plots;              /* 1: no DIR/runs/<name>/plots (the paper's figures only) */
    run_state runs[N_RUNS];
    fig_state figs[N_FIGS];
    int n_selected;
    int stop_sig;                  /* the signal that stopped us, 0 if none */
    int gnuplot_missing;
    double t0, t_figs;             /* s; t_figs: gnuplot's wall time for the figures */
    double t_wall, cpu, cpu_gnuplot; /* s: the whole command (written to timing.md) */
    cdpr_scenario base;            /* the base scenario with the user's --set (figures 1-2) */
    cli_world world;
} paper_ctx;

static int find_run(const char *name)
{
    for (int k = 0; k < N_RUNS; ++k)
        if (!strcmp(paper_runs[k].name, name)) return k;
    return -1;
}

/* ==== Loading a run's scenario, keeping the loader's first message ==== */

typedef struct capture {
    int count;
    char first[360];
} capture;

static void capture_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    capture *c = user;
    if (c->count++ > 0) return;
    if (line > 0)
        snprintf(c->first, sizeof c->first, "%.60s:%d:%d: %.80s%s%.200s", file, line, col, path ? path : "",
                 path && path[0] ? ": " : "", message);
    else
        snprintf(c->first, sizeof c->first, "%.60s: %.80s%s%.200s", file, path ? path : "", path && path[0] ? ": " : "",
                 message);
}

/* Same as cli_load_scenario, but the first problem is kept for results.md instead of printed. */
static int load_run_scenario(const paper_ctx *ctx, const char *const *sets, int n, cdpr_scenario *sc, capture *cap)
{
    cdpr_status st;
    memset(cap, 0, sizeof *cap);
    if (ctx->scenario) {
        st = cdpr_scenario_load_file(ctx->scenario, sets, n, sc, capture_diag, cap);
    } else {
        const char *text = cdpr_paper_scenario_yaml();
        st = cdpr_scenario_load_string("<embedded paper scenario>", text, strlen(text), sets, n, sc, capture_diag, cap);
    }
    if (st != CDPR_OK && cap->count == 0) snprintf(cap->first, sizeof cap->first, "%s", cdpr_status_string(st));
    return st == CDPR_OK ? 0 : -1;
}

/* ==== One run ==== */

/* Copies text into dst (size n), cut if needed. */
static void copy_text(char *dst, size_t n, const char *src)
{
    size_t k = 0;
    for (; k + 1 < n && src[k]; ++k) dst[k] = src[k];
    if (n) dst[k] = 0;
}

static int run_sets(const paper_ctx *ctx, int k, const char **sets)
{
    int n = 0;
    for (int i = 0; i < PAPER_MAX_SETS && paper_runs[k].sets[i]; ++i) sets[n++] = paper_runs[k].sets[i];
    for (int i = 0; i < ctx->n_user_sets; ++i) sets[n++] = ctx->user_sets[i];
    return n;
}

static void run_dir(const paper_ctx *ctx, int k, char *buf, size_t n)
{
    snprintf(buf, n, "%s/runs/%s", ctx->dir, paper_runs[k].name);
}

/* Scans the run's time series (the partial one of a failed run) for the figures. */
static void scan_run_csv(paper_ctx *ctx, int k)
{
    run_state *r = &ctx->runs[k];
    char path[4096], err[600];
    const char *file = r->status == RUN_FAILED ? "timeseries.csv.partial" : "timeseries.csv";
    snprintf(path, sizeof path, "%s/runs/%s/%s", ctx->dir, paper_runs[k].name, file);
    snprintf(r->data, sizeof r->data, "runs/%s/%s", paper_runs[k].name, file);
    r->have_csv = plot_csv_scan(path, &r->csv, err, sizeof err) == 0;
    if (!r->have_csv && r->status == RUN_COMPLETE) fprintf(stderr, "cdpr paper: %s\n", err);
}

/* Writes the run's plots/: the rows the figures draw (data.csv) and, unless --no-run-plots, its
 * figures' scripts, whose gnuplot jobs go to r->plots. */
static void prepare_run_plots(paper_ctx *ctx, int k)
{
    run_state *r = &ctx->runs[k];
    if (!r->have_csv || cli_stop_signal) return;
    char dir[4096], plots[4096], src[4096];
    const char *csv_name = strrchr(r->data, '/') + 1;
    run_dir(ctx, k, dir, sizeof dir);
    if (!ctx->no_run_plots) {
        if (plot_run_prepare(dir, &r->csv, csv_name, PLOT_PNG, &r->rep, r->plots) != 0) {
            fprintf(stderr, "cdpr paper: %s: plots: %s\n", paper_runs[k].name, r->rep.message);
            r->plot_failures = 1;
        } else {
            r->prepared = 1;
        }
    } else if (plot_every(&r->csv) > 1) {
        snprintf(plots, sizeof plots, "%.4000s/plots", dir);
        snprintf(src, sizeof src, "%.3900s/%.150s", dir, csv_name);
        if ((mkdir(plots, 0777) != 0 && errno != EEXIST) || plot_csv_write_kept(&r->csv, src, plots, PLOT_KEPT_NAME) != 0)
            return; /* the figures read the whole time series then */
    }
    if (plot_every(&r->csv) > 1) {
        snprintf(src, sizeof src, "%.4000s/plots/%s", dir, PLOT_KEPT_NAME);
        if (access(src, F_OK) == 0) snprintf(r->kept, sizeof r->kept, "runs/%s/plots/%s", paper_runs[k].name, PLOT_KEPT_NAME);
    }
}

/* The outcome of the run's plots, once their jobs have run. */
static void collect_run_plots(paper_ctx *ctx, int k)
{
    run_state *r = &ctx->runs[k];
    if (!r->prepared) return;
    for (int j = 0; j < r->plots->n; ++j) r->plot_time += r->plots->job[j].seconds;
    if (plot_run_collect(&r->rep, r->plots) == 0) return;
    if (r->rep.status == PLOT_RUN_NO_GNUPLOT) {
        ctx->gnuplot_missing = 1;
        return;
    }
    for (int j = 0; !cli_stop_signal && j < r->rep.failed && j < PLOT_STD_MAX; ++j)
        fprintf(stderr, "cdpr paper: %s: plot %s\n", paper_runs[k].name, r->rep.fail_notes[j]);
    r->plot_failures = r->rep.failed;
}

/* One line on stderr (written at once: the runs end on several threads). */
static void report_run(const paper_ctx *ctx, int k, int index)
{
    const run_state *r = &ctx->runs[k];
    if (ctx->quiet) return;
    char line[600];
    int n = snprintf(line, sizeof line, "cdpr paper: [%d/%d] %s: ", index, ctx->n_selected, paper_runs[k].name);
    if (n < 0 || n >= (int)sizeof line) n = 0;
    if (r->status == RUN_COMPLETE)
        snprintf(line + n, sizeof line - (size_t)n, "%.1f s simulated in %.2f s (%.0fx real time)\n", r->res.stats.t,
                 r->res.wall_time, r->res.wall_time > 0 ? r->res.stats.t / r->res.wall_time : 0.0);
    else
        snprintf(line + n, sizeof line - (size_t)n, "%s: %.400s\n",
                 r->status == RUN_SKIPPED ? "skipped" : r->status == RUN_FAILED ? "failed" : "interrupted", r->reason);
    fputs(line, stderr);
}

/* Simulates run k (index: its place in the order the runs end, for the progress line). */
static void do_run(paper_ctx *ctx, int k, int index)
{
    run_state *r = &ctx->runs[k];
    const char **sets = calloc((size_t)(PAPER_MAX_SETS + ctx->n_user_sets + 1), sizeof *sets);
    cdpr_scenario sc;
    capture cap;
    if (!sets) {
        r->status = RUN_FAILED;
        snprintf(r->reason, sizeof r->reason, "out of memory");
        return;
    }
    int n = run_sets(ctx, k, sets);
    int loaded = load_run_scenario(ctx, sets, n, &sc, &cap) == 0;
    free(sets);
    if (!loaded) {
        r->status = RUN_SKIPPED;
        snprintf(r->reason, sizeof r->reason, "the scenario loader rejected its overrides: %.350s", cap.first);
        report_run(ctx, k, index);
        return;
    }
    char dir[4096], runs[4096], label[64];
    snprintf(runs, sizeof runs, "%s/runs", ctx->dir);
    run_dir(ctx, k, dir, sizeof dir);
    if (mkdir(runs, 0777) != 0 && errno != EEXIST) {
        r->status = RUN_FAILED;
        snprintf(r->reason, sizeof r->reason, "cannot create %.300s: %.60s", runs, strerror(errno));
    } else if (cli_prepare_output_dir(dir, ctx->force) != CLI_OK) {
        r->status = RUN_FAILED;
        snprintf(r->reason, sizeof r->reason, "cannot use the directory %.300s (see the message above)", dir);
    } else {
        snprintf(label, sizeof label, "[%d/%d] %s", index, ctx->n_selected, paper_runs[k].name);
        cli_run_opts opts = {.dir = dir, .label = label, .progress = ctx->tty && !ctx->quiet && ctx->jobs == 1, .preflight = 1}; /* bars would mix */
        int rc = cli_run_scenario(&sc, &opts, &r->res);
        r->ran = 1;
        if (rc == CLI_OK) {
            r->status = RUN_COMPLETE;
        } else if (rc == CLI_SIGINT || rc == CLI_SIGTERM) {
            r->status = RUN_INTERRUPTED;
            r->stop_sig = cli_stop_signal ? (int)cli_stop_signal : (rc == CLI_SIGTERM ? SIGTERM : SIGINT);
            copy_text(r->reason, sizeof r->reason, r->res.message);
        } else {
            r->status = RUN_FAILED;
            copy_text(r->reason, sizeof r->reason,
                      r->res.message[0] ? r->res.message : "the simulation could not be set up (see the messages above)");
        }
    }
    cdpr_scenario_free(&sc);
    if (r->status == RUN_COMPLETE || r->status == RUN_FAILED) scan_run_csv(ctx, k);
    if (r->status == RUN_COMPLETE || r->status == RUN_FAILED) prepare_run_plots(ctx, k); /* a failed run: as far as it went */
    if (r->status == RUN_COMPLETE && !strcmp(paper_runs[k].name, "final")) { /* its 3D replay (docs/viewer.md) */
        view_options vo = view_default_options();
        view_report vr;
        r->replay = view_write_replay(dir, &vo, "cdpr paper", &vr) == CLI_OK ? 1 : -1;
    }
    report_run(ctx, k, index);
}

/* ==== Figures 1 and 2: geometry from the model ==== */

typedef struct dat_writer {
    FILE *f;
    int blocks; /* data blocks written (gnuplot `index` numbers) */
    int open;   /* points written in the current block */
} dat_writer;

static void dat_point(dat_writer *w, cdpr_vec3 p)
{
    fprintf(w->f, "%.9g %.9g %.9g\n", p.x, p.y, p.z);
    w->open++;
}

/* A segment as one row "x y z dx dy dz" (drawn `with vectors nohead`: no surface mesh between rows). */
static void dat_segment(dat_writer *w, cdpr_vec3 a, cdpr_vec3 b)
{
    fprintf(w->f, "%.9g %.9g %.9g %.9g %.9g %.9g\n", a.x, a.y, a.z, b.x - a.x, b.y - a.y, b.z - a.z);
    w->open++;
}

/* Ends the current block; returns its index, or -1 if it was empty. */
static int dat_end_block(dat_writer *w)
{
    if (w->open == 0) return -1;
    fputs("\n\n", w->f);
    w->open = 0;
    return w->blocks++;
}

static cdpr_pose start_pose(const cli_world *w)
{
    cdpr_traj_sample s;
    cdpr_trajectory_eval(w->traj, 0.0, &s);
    cdpr_pose pose;
    pose.p = s.p;
    for (int k = 0; k < 3; ++k) pose.rpy[k] = s.rpy[k];
    return pose;
}

/* Sorts points by angle about their centroid in the xy plane (a closed polygon through them). */
static void sort_around(cdpr_vec3 *p, int n)
{
    cdpr_vec3 c = cdpr_v3(0, 0, 0);
    for (int i = 0; i < n; ++i) c = cdpr_v3_add(c, cdpr_v3_scale(p[i], 1.0 / n));
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && atan2(p[j].y - c.y, p[j].x - c.x) < atan2(p[j - 1].y - c.y, p[j - 1].x - c.x); --j) {
            cdpr_vec3 t = p[j];
            p[j] = p[j - 1];
            p[j - 1] = t;
        }
}

/* A closed polygon as segments. */
static void dat_polygon(dat_writer *w, cdpr_vec3 *p, int n)
{
    if (n == 2) dat_segment(w, p[0], p[1]);
    for (int i = 0; n > 2 && i < n; ++i) dat_segment(w, p[i], p[(i + 1) % n]);
}

/* The platform's outline: its distal anchors grouped by height (platform frame), each group a
 * polygon, and an edge between anchors of two groups above one another. */
static void dat_platform(dat_writer *w, const cdpr_model *m, cdpr_pose pose)
{
    int n = m->n_cables;
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_vec3 *world = malloc(sizeof *world * (size_t)(2 * n + 1));
    int *done = calloc((size_t)n + 1, sizeof *done);
    if (!world || !done) goto out;
    for (int i = 0; i < n; ++i) {
        if (done[i]) continue;
        int g = 0;
        for (int j = i; j < n; ++j) {
            if (done[j] || fabs(m->cables[j].def.distal.z - m->cables[i].def.distal.z) > 1e-6) continue;
            done[j] = 1;
            world[g++] = cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, m->cables[j].def.distal));
        }
        sort_around(world, g);
        dat_polygon(w, world, g);
    }
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            cdpr_vec3 a = m->cables[i].def.distal, b = m->cables[j].def.distal;
            if (fabs(a.x - b.x) < 1e-6 && fabs(a.y - b.y) < 1e-6 && fabs(a.z - b.z) > 1e-6)
                dat_segment(w, cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, a)), cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, b)));
        }
out:
    free(world);
    free(done);
}

typedef struct robot_blocks {
    int towers, ground, upper, lower, other, platform, path;
    int stub_upper, stub_lower, stub_other, anchors; /* the inset: the platform and where its cables leave */
    cdpr_vec3 lo, hi;      /* m, bounding box of towers, anchors and trajectory */
    cdpr_vec3 centre;      /* m, the platform's origin at the start */
    double radius;         /* m, farthest distal anchor from the platform's origin */
} robot_blocks;

typedef struct robot_ctx {
    const cli_world *w;
    robot_blocks *b;
} robot_ctx;

static void grow_box(robot_blocks *b, cdpr_vec3 p)
{
    b->lo = cdpr_v3(fmin(b->lo.x, p.x), fmin(b->lo.y, p.y), fmin(b->lo.z, p.z));
    b->hi = cdpr_v3(fmax(b->hi.x, p.x), fmax(b->hi.y, p.y), fmax(b->hi.z, p.z));
}

static int write_robot_dat(FILE *f, const void *vctx)
{
    const robot_ctx *rc = vctx;
    const cdpr_model *m = rc->w->model;
    robot_blocks *b = rc->b;
    dat_writer w = {f, 0, 0};
    cdpr_pose pose = start_pose(rc->w);
    int n = m->n_cables;
    cdpr_vec3 *l = malloc(sizeof *l * (size_t)(n + 1)), *feet = malloc(sizeof *feet * (size_t)(m->n_towers + 1));
    if (!l || !feet) {
        free(l);
        free(feet);
        return -1;
    }
    b->lo = b->hi = pose.p;
    b->centre = pose.p;
    b->radius = 0;
    fputs("# x y z (m), world frame; blocks: towers, ground, upper/lower/other cables, platform, trajectory,\n"
          "# then for the inset: upper/lower/other cable stubs, distal anchors\n",
          f);
    for (int j = 0; j < m->n_towers; ++j) {
        cdpr_vec3 base = m->towers[j].def.base, top = cdpr_v3_add(base, cdpr_v3(0, 0, m->towers[j].def.height));
        dat_segment(&w, base, top);
        grow_box(b, base);
        grow_box(b, top);
        feet[j] = base;
    }
    b->towers = dat_end_block(&w);
    sort_around(feet, m->n_towers);
    dat_polygon(&w, feet, m->n_towers);
    b->ground = dat_end_block(&w);
    cdpr_cable_vectors(m, pose, l, NULL);
    static const cdpr_cable_role roles[3] = {CDPR_ROLE_UPPER, CDPR_ROLE_LOWER, CDPR_ROLE_OTHER};
    int *slot[3] = {&b->upper, &b->lower, &b->other}, *stub[3] = {&b->stub_upper, &b->stub_lower, &b->stub_other};
    for (int r = 0; r < 3; ++r) {
        for (int i = 0; i < n; ++i)
            if (m->cables[i].def.role == roles[r]) {
                dat_segment(&w, m->cables[i].proximal, cdpr_v3_sub(m->cables[i].proximal, l[i]));
                grow_box(b, m->cables[i].proximal);
            }
        *slot[r] = dat_end_block(&w);
    }
    dat_platform(&w, m, pose);
    b->platform = dat_end_block(&w);
    double T = cdpr_trajectory_duration(rc->w->traj);
    for (int k = 0; k <= 600; ++k) {
        cdpr_traj_sample s;
        cdpr_trajectory_eval(rc->w->traj, T * k / 600.0, &s);
        dat_point(&w, s.p);
        grow_box(b, s.p);
    }
    b->path = dat_end_block(&w);
    /* the inset: each cable from its distal anchor toward its proximal one, as long as the platform is wide */
    for (int i = 0; i < n; ++i) {
        cdpr_vec3 d = cdpr_v3_sub(cdpr_v3_sub(m->cables[i].proximal, l[i]), pose.p);
        b->radius = fmax(b->radius, cdpr_v3_norm(d));
    }
    if (!(b->radius > 0)) b->radius = 0.5;
    for (int r = 0; r < 3; ++r) {
        for (int i = 0; i < n; ++i) {
            if (m->cables[i].def.role != roles[r]) continue;
            cdpr_vec3 a = cdpr_v3_sub(m->cables[i].proximal, l[i]);
            double len = cdpr_v3_norm(l[i]);
            if (len > 0) dat_segment(&w, a, cdpr_v3_add(a, cdpr_v3_scale(l[i], 1.2 * b->radius / len)));
        }
        *stub[r] = dat_end_block(&w);
    }
    for (int i = 0; i < n; ++i) dat_point(&w, cdpr_v3_sub(m->cables[i].proximal, l[i]));
    b->anchors = dat_end_block(&w);
    free(l);
    free(feet);
    return ferror(f) ? -1 : 0;
}

#define SEGMENTS "using 1:2:3:4:5:6 with vectors nohead"

/* One splot clause of a .dat block (nothing when the block is empty). */
static void splot_clause(FILE *f, int *first, const char *dat, int index, const char *style, const char *title)
{
    if (index < 0) return;
    fputs(*first ? "  splot " : ", \\\n        ", f);
    *first = 0;
    plot_quote(f, dat);
    fprintf(f, " index %d %s ", index, style);
    if (title) {
        fputs("title ", f);
        plot_quote(f, title);
    } else {
        fputs("notitle", f);
    }
}

typedef struct robot_script_ctx {
    const paper_fig_def *def;
    const cli_world *w;
    const robot_blocks *b;
    int formats;
} robot_script_ctx;

/* The smallest of 1, 2, 5 x 10^k at least x. */
static double nice_step(double x)
{
    double p = pow(10.0, floor(log10(x)));
    return x <= p ? p : x <= 2 * p ? 2 * p : x <= 5 * p ? 5 * p : 10 * p;
}

/* `set Xrange` and explicit tics for an axis of the 3-D view, the range padded by 10 %; the tic
 * label at the end `corner` (-1 low, +1 high, 0 none) is left out when it would sit on the corner
 * that the x and y axes share (their labels collided there). */
static void axis_3d(FILE *f, char axis, double lo, double hi, int corner)
{
    double span = hi - lo > 1e-9 ? hi - lo : 1.0, pad = 0.1 * span;
    double a = lo - pad, b = hi + pad, step = nice_step((b - a) / 7);
    fprintf(f, "  set %crange [%.6g:%.6g]\n  set %ctics (", axis, a, b, axis);
    int first = 1;
    for (double v = ceil(a / step) * step; v <= b + 1e-9 * step; v += step) {
        if ((corner > 0 && b - v < 0.5 * step) || (corner < 0 && v - a < 0.5 * step)) continue;
        fprintf(f, "%s%.6g", first ? "" : ", ", fabs(v) < 1e-9 * step ? 0.0 : v);
        first = 0;
    }
    fputs(")\n", f);
}

static int write_robot_script(FILE *f, const void *vctx)
{
    const robot_script_ctx *c = vctx;
    const cdpr_model *m = c->w->model;
    const robot_blocks *b = c->b;
    char dat[64], title[300];
    snprintf(dat, sizeof dat, "%s.dat", c->def->name);
    fprintf(f, "# %s (%s): %s\n", c->def->name, c->def->paper, c->def->title);
    plot_script_begin(f, c->def->name, "cdpr paper", c->formats, PLOT_WIDTH, PLOT_HEIGHT_1 + 60);
    snprintf(title, sizeof title, "%s — %s\\n{/*0.85 %d towers, %d cables; platform at the start of the trajectory}",
             c->def->paper, c->def->title, m->n_towers, m->n_cables);
    fputs("  set multiplot\n  set title \"", f);
    fputs(title, f);
    fputs("\" font ',12'\n"
          "  set origin 0,0\n  set size 0.8,1\n"
          "  set view 60, 30, 1.1\n"
          "  set view equal xyz\n"
          "  set xyplane at 0\n"
          "  set xlabel 'x (m)'\n  set ylabel 'y (m)'\n  set zlabel 'z (m)' rotate parallel\n"
          "  set grid\n"
          "  set key at screen 0.99,0.9 right top\n",
          f);
    /* x runs to the front corner, y from it: their labels would meet there */
    axis_3d(f, 'x', b->lo.x, b->hi.x, +1);
    axis_3d(f, 'y', b->lo.y, b->hi.y, -1);
    fprintf(f, "  set zrange [0:%.6g]\n  set ztics auto\n", fmax(b->hi.z, 1e-3) * 1.08);
    int labels = m->n_towers <= 16;
    for (int j = 0; labels && j < m->n_towers; ++j) {
        cdpr_vec3 top = cdpr_v3_add(m->towers[j].def.base, cdpr_v3(0, 0, m->towers[j].def.height));
        fprintf(f, "  set label %d 'tower%d' at %.6g,%.6g,%.6g offset 0.5,0.8 font ',9'\n", j + 1, j + 1, top.x, top.y,
                top.z);
    }
    int first = 1;
    splot_clause(f, &first, dat, b->towers, SEGMENTS " lw 6 lc rgb '#606060'", "towers");
    splot_clause(f, &first, dat, b->ground, SEGMENTS " lw 1 dt 3 lc rgb '#A0A0A0'", "footprint");
    splot_clause(f, &first, dat, b->upper, SEGMENTS " lw 1.5 lc rgb '#0072B2'", "upper cables");
    splot_clause(f, &first, dat, b->lower, SEGMENTS " lw 1.5 lc rgb '#D55E00'", "lower cables");
    splot_clause(f, &first, dat, b->other, SEGMENTS " lw 1.5 lc rgb '#009E73'", "other cables");
    splot_clause(f, &first, dat, b->platform, SEGMENTS " lw 3 lc rgb '#000000'", "platform (enlarged at right)");
    splot_clause(f, &first, dat, b->path, "using 1:2:3 with lines lw 2 lc rgb '#CC79A7'", "trajectory");
    fputc('\n', f);
    for (int j = 0; labels && j < m->n_towers; ++j) fprintf(f, "  unset label %d\n", j + 1);
    /* the inset: the platform at its own scale, with the first stretch of every cable */
    double R = 1.3 * b->radius;
    fputs("  unset title\n  unset key\n  unset grid\n  set origin 0.69,0.02\n  set size 0.31,0.5\n"
          "  set border 0\n  unset xtics\n  unset ytics\n  unset ztics\n  unset xlabel\n  unset ylabel\n  unset zlabel\n",
          f);
    fprintf(f, "  set xrange [%.6g:%.6g]\n  set yrange [%.6g:%.6g]\n  set zrange [%.6g:%.6g]\n", b->centre.x - R,
            b->centre.x + R, b->centre.y - R, b->centre.y + R, b->centre.z - R, b->centre.z + R);
    fputs("  set label 1 'the platform (outline of its anchors)' at screen 0.845,0.5 center font ',9'\n", f);
    first = 1;
    splot_clause(f, &first, dat, b->stub_upper, SEGMENTS " lw 1.5 lc rgb '#0072B2'", NULL);
    splot_clause(f, &first, dat, b->stub_lower, SEGMENTS " lw 1.5 lc rgb '#D55E00'", NULL);
    splot_clause(f, &first, dat, b->stub_other, SEGMENTS " lw 1.5 lc rgb '#009E73'", NULL);
    splot_clause(f, &first, dat, b->platform, SEGMENTS " lw 2.5 lc rgb '#000000'", NULL);
    splot_clause(f, &first, dat, b->anchors, "using 1:2:3 with points pt 7 ps 0.6 lc rgb '#000000'", NULL);
    fputs("\n  unset label 1\n  unset multiplot\n", f);
    plot_script_end(f);
    return ferror(f) ? -1 : 0;
}

/* --- figure 2 for n != 4 lower cables: no frustum; the estimator fits the drop by least squares --- */

typedef struct lower_fan {
    int n;
    cdpr_vec3 *prox, *dist; /* proximal anchors (sorted around); distal anchors at the target, lowered */
    double drop, real_drop; /* m, drawn; |ez| at the start of open_loop (NAN if unknown) */
} lower_fan;

static void free_fan(lower_fan *fan)
{
    free(fan->prox);
    free(fan->dist);
    memset(fan, 0, sizeof *fan);
}

static double open_loop_drop(const paper_ctx *ctx)
{
    int k = find_run("open_loop");
    if (k < 0 || !ctx->runs[k].have_csv) return (double)NAN;
    int col = plot_csv_find(&ctx->runs[k].csv, "ez");
    return col >= 0 ? fabs(ctx->runs[k].csv.first[col]) : (double)NAN;
}

static int build_fan(const paper_ctx *ctx, lower_fan *fan, char *why, size_t why_size)
{
    const cdpr_model *m = ctx->world.model;
    memset(fan, 0, sizeof *fan);
    for (int i = 0; i < m->n_cables; ++i) fan->n += m->cables[i].def.role == CDPR_ROLE_LOWER;
    if (fan->n < 3) {
        snprintf(why, why_size, "the estimator needs three or more lower cables; the model has %d", fan->n);
        return -1;
    }
    cdpr_vec3 *l = malloc(sizeof *l * (size_t)m->n_cables);
    fan->prox = malloc(sizeof *fan->prox * (size_t)fan->n);
    fan->dist = malloc(sizeof *fan->dist * (size_t)fan->n);
    if (!l || !fan->prox || !fan->dist) {
        free(l);
        free_fan(fan);
        snprintf(why, why_size, "out of memory");
        return -1;
    }
    cdpr_cable_vectors(m, start_pose(&ctx->world), l, NULL);
    /* pairs (proximal, distal) sorted around by the proximal anchor's azimuth, distal carried along */
    cdpr_vec3 c = cdpr_v3(0, 0, 0);
    int k = 0;
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.role == CDPR_ROLE_LOWER) {
            fan->prox[k] = m->cables[i].proximal;
            fan->dist[k++] = cdpr_v3_sub(m->cables[i].proximal, l[i]);
            c = cdpr_v3_add(c, cdpr_v3_scale(m->cables[i].proximal, 1.0 / fan->n));
        }
    free(l);
    double r = 0;
    for (int i = 1; i < fan->n; ++i)
        for (int j = i; j > 0 && atan2(fan->prox[j].y - c.y, fan->prox[j].x - c.x) <
                                     atan2(fan->prox[j - 1].y - c.y, fan->prox[j - 1].x - c.x);
             --j) {
            cdpr_vec3 t = fan->prox[j], u = fan->dist[j];
            fan->prox[j] = fan->prox[j - 1], fan->dist[j] = fan->dist[j - 1];
            fan->prox[j - 1] = t, fan->dist[j - 1] = u;
        }
    for (int i = 0; i < fan->n; ++i) r += hypot(fan->prox[i].x - c.x, fan->prox[i].y - c.y) / fan->n;
    /* exaggerated so that the drop can be seen, as in the four-cable figure */
    fan->drop = 0.15 * (r > 0 ? r : 1.0);
    for (int i = 0; i < fan->n; ++i) fan->dist[i].z -= fan->drop;
    fan->real_drop = open_loop_drop(ctx);
    return 0;
}

static int write_fan_dat(FILE *f, const void *vctx)
{
    const lower_fan *fan = vctx;
    dat_writer w = {f, 0, 0};
    fputs("# x y z (m); blocks: proximal polygon, distal polygon (lowered), lower cables, h\n", f);
    dat_polygon(&w, fan->prox, fan->n);
    dat_end_block(&w);
    cdpr_vec3 *d = malloc(sizeof *d * (size_t)fan->n);
    if (!d) return -1;
    memcpy(d, fan->dist, sizeof *d * (size_t)fan->n);
    sort_around(d, fan->n);
    dat_polygon(&w, d, fan->n);
    free(d);
    dat_end_block(&w);
    for (int i = 0; i < fan->n; ++i) dat_segment(&w, fan->prox[i], fan->dist[i]);
    dat_end_block(&w);
    cdpr_vec3 top = cdpr_v3(0, 0, 0), bottom = cdpr_v3(0, 0, 0);
    for (int i = 0; i < fan->n; ++i) {
        top = cdpr_v3_add(top, cdpr_v3_scale(fan->prox[i], 1.0 / fan->n));
        bottom = cdpr_v3_add(bottom, cdpr_v3_scale(fan->dist[i], 1.0 / fan->n));
    }
    dat_segment(&w, top, cdpr_v3(top.x, top.y, top.z - fan->drop));
    dat_end_block(&w);
    return ferror(f) ? -1 : 0;
}

typedef struct fan_script_ctx {
    const paper_fig_def *def;
    const lower_fan *fan;
    int formats;
} fan_script_ctx;

static int write_fan_script(FILE *f, const void *vctx)
{
    const fan_script_ctx *c = vctx;
    const lower_fan *fan = c->fan;
    char real[120];
    fprintf(f, "# %s (%s): %s\n", c->def->name, c->def->paper, c->def->title);
    plot_script_begin(f, c->def->name, "cdpr paper", c->formats, PLOT_WIDTH, PLOT_HEIGHT_1 + 60);
    if (isfinite(fan->real_drop) && fan->real_drop > 0)
        snprintf(real, sizeof real, "%.0f× the real %.3g mm of run open\\\\_loop", fan->drop / fan->real_drop,
                 1e3 * fan->real_drop);
    else
        snprintf(real, sizeof real, "the real drop: see run open\\\\_loop");
    fprintf(f,
            "  set title \"%s — %s\\n{/*0.85 %d lower cables: no frustum (eq. 8–10 are for four); the estimator fits h by "
            "least squares}\\n{/*0.85 at the target pose; drop drawn %.2f m, %s}\" font ',12'\n",
            c->def->paper, c->def->title, fan->n, fan->drop, real);
    fputs("  set datafile separator whitespace\n"
          "  set view 56, 22, 1.1\n"
          "  set view equal xy\n"
          "  unset xtics\n  unset ytics\n  unset ztics\n  unset border\n"
          "  set key outside right top samplen 2\n",
          f);
    double ztop = fan->prox[0].z, zbot = fan->dist[0].z;
    for (int i = 0; i < fan->n; ++i) ztop = fmax(ztop, fan->prox[i].z), zbot = fmin(zbot, fan->dist[i].z);
    fprintf(f, "  set zrange [%.6g:%.6g]\n", zbot - 0.2 * fan->drop, ztop + 0.2 * fan->drop);
    for (int i = 0; fan->n <= 12 && i < fan->n; ++i)
        fprintf(f, "  set label %d \"l^*_{%d}\" at %.6g,%.6g,%.6g center offset 0,0.8 font ',10' textcolor rgb '#0072B2'\n",
                10 + i, i + 1, 0.5 * (fan->prox[i].x + fan->dist[i].x), 0.5 * (fan->prox[i].y + fan->dist[i].y),
                0.5 * (fan->prox[i].z + fan->dist[i].z));
    fprintf(f, "  splot '%s.dat' index 0 " SEGMENTS " lw 2 lc rgb '#606060' title 'proximal anchors (towers)', \\\n"
               "        '' index 1 " SEGMENTS " lw 2 lc rgb '#D55E00' title 'distal anchors (platform), lowered', \\\n"
               "        '' index 2 " SEGMENTS " lw 1.5 lc rgb '#0072B2' title 'lower cables l^*_i', \\\n"
               "        '' index 3 " SEGMENTS " lw 2.5 lc rgb '#000000' title 'drop h'\n",
            c->def->name);
    fputs("  unset label\n", f);
    plot_script_end(f);
    return ferror(f) ? -1 : 0;
}

/* --- figure 2 --- */

typedef struct frustum {
    cdpr_vec3 prox[4], dist[4]; /* proximal anchors; distal anchors at the target, lowered by the drop */
    double d, a, c, b;          /* m, eq. 8-10: proximal/distal sides (1-4 and 1-2) */
    double drop;                /* m, drawn */
    double real_drop;           /* m, |ez| at the start of the open-loop run, NAN if unknown */
    double l[4], h1, h2, h;     /* lengths drawn and eq. 8-10 evaluated on them */
    int idx[4];                 /* cable indices */
} frustum;

static int build_frustum(const paper_ctx *ctx, frustum *fr, char *why, size_t why_size)
{
    const cdpr_model *m = ctx->world.model;
    int n = 0;
    memset(fr, 0, sizeof *fr);
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.role == CDPR_ROLE_LOWER) {
            if (n < 4) fr->idx[n] = i;
            ++n;
        }
    if (n != 4) {
        snprintf(why, why_size, "eq. 8-10 need four lower cables; the model has %d", n);
        return -1;
    }
    cdpr_pose pose = start_pose(&ctx->world);
    cdpr_vec3 *l = malloc(sizeof *l * (size_t)m->n_cables);
    if (!l) {
        snprintf(why, why_size, "out of memory");
        return -1;
    }
    cdpr_cable_vectors(m, pose, l, NULL);
    for (int k = 0; k < 4; ++k) {
        int i = fr->idx[k];
        fr->prox[k] = m->cables[i].proximal;
        fr->dist[k] = cdpr_v3_sub(m->cables[i].proximal, l[i]);
    }
    free(l);
    fr->d = cdpr_v3_norm(cdpr_v3_sub(fr->prox[0], fr->prox[3]));
    fr->a = cdpr_v3_norm(cdpr_v3_sub(fr->dist[0], fr->dist[3]));
    fr->c = cdpr_v3_norm(cdpr_v3_sub(fr->prox[0], fr->prox[1]));
    fr->b = cdpr_v3_norm(cdpr_v3_sub(fr->dist[0], fr->dist[1]));
    /* exaggerated so that the pyramid can be seen: 15 % of the smaller side */
    fr->drop = 0.15 * (fr->c < fr->d ? fr->c : fr->d);
    for (int k = 0; k < 4; ++k) {
        fr->dist[k].z -= fr->drop;
        fr->l[k] = cdpr_v3_norm(cdpr_v3_sub(fr->prox[k], fr->dist[k]));
    }
    unsigned flags = 0;
    fr->h = cdpr_frustum_height(fr->l, fr->d, fr->a, fr->c, fr->b, 1e-3, &fr->h1, &fr->h2, &flags);
    fr->real_drop = open_loop_drop(ctx);
    return 0;
}

static cdpr_vec3 mid(cdpr_vec3 a, cdpr_vec3 b) { return cdpr_v3_scale(cdpr_v3_add(a, b), 0.5); }

static int write_frustum_dat(FILE *f, const void *vctx)
{
    const frustum *fr = vctx;
    dat_writer w = {f, 0, 0};
    cdpr_vec3 P[4], D[4];
    for (int k = 0; k < 4; ++k) P[k] = fr->prox[k], D[k] = fr->dist[k];
    fputs("# x y z (m); blocks: proximal square, distal square (lowered), lower cables, h1 and h2, section (c, b), h\n", f);
    dat_polygon(&w, P, 4);
    dat_end_block(&w);
    dat_polygon(&w, D, 4);
    dat_end_block(&w);
    for (int k = 0; k < 4; ++k) dat_segment(&w, P[k], D[k]);
    dat_end_block(&w);
    cdpr_vec3 M14 = mid(P[0], P[3]), m14 = mid(D[0], D[3]), M23 = mid(P[1], P[2]), m23 = mid(D[1], D[2]);
    dat_segment(&w, M14, m14);
    dat_segment(&w, M23, m23);
    dat_end_block(&w);
    dat_segment(&w, M14, M23);
    dat_segment(&w, m14, m23);
    dat_end_block(&w);
    cdpr_vec3 top = mid(M14, M23), bottom = mid(m14, m23);
    dat_segment(&w, top, cdpr_v3(top.x, top.y, bottom.z));
    dat_end_block(&w);
    return ferror(f) ? -1 : 0;
}

typedef struct frustum_script_ctx {
    const paper_fig_def *def;
    const frustum *fr;
    int formats;
} frustum_script_ctx;

static void label3(FILE *f, int tag, const char *text, cdpr_vec3 p, const char *extra)
{
    fprintf(f, "  set label %d \"%s\" at %.6g,%.6g,%.6g %s\n", tag, text, p.x, p.y, p.z, extra);
}

static int write_frustum_script(FILE *f, const void *vctx)
{
    const frustum_script_ctx *c = vctx;
    const frustum *fr = c->fr;
    char text[200], real[120];
    fprintf(f, "# %s (%s): %s\n", c->def->name, c->def->paper, c->def->title);
    plot_script_begin(f, c->def->name, "cdpr paper", c->formats, PLOT_WIDTH, PLOT_HEIGHT_1 + 60);
    if (isfinite(fr->real_drop))
        snprintf(real, sizeof real, "%.0f× the real %.3g mm of run open\\\\_loop", fr->drop / fr->real_drop,
                 1e3 * fr->real_drop);
    else
        snprintf(real, sizeof real, "the real drop is a few mm: see run open\\\\_loop");
    fprintf(f, "  set title \"%s — %s\\n{/*0.85 at the target pose; drop drawn %.2f m, %s}\" font ',12'\n", c->def->paper,
            c->def->title, fr->drop, real);
    fputs("  set datafile separator whitespace\n"
          "  set view 56, 22, 1.1\n"
          "  set view equal xy\n"
          "  unset xtics\n  unset ytics\n  unset ztics\n  unset border\n"
          "  set key outside right top samplen 2\n",
          f);
    fprintf(f, "  set zrange [%.6g:%.6g]\n", fr->dist[0].z - 0.2 * fr->drop, fr->prox[0].z + 0.2 * fr->drop);
    cdpr_vec3 M14 = mid(fr->prox[0], fr->prox[3]);
    cdpr_vec3 m14 = mid(fr->dist[0], fr->dist[3]), m12 = mid(fr->dist[0], fr->dist[1]);
    cdpr_vec3 m23 = mid(fr->dist[1], fr->dist[2]), M23 = mid(fr->prox[1], fr->prox[2]);
    cdpr_vec3 top = mid(M14, M23);
    snprintf(text, sizeof text, "d = %.2f m", fr->d);
    label3(f, 1, text, M14, "right offset -0.8,0 font ',10'");
    snprintf(text, sizeof text, "c = %.2f m", fr->c);
    label3(f, 2, text, mid(fr->prox[3], fr->prox[2]), "center offset 0,0.9 font ',10'");
    for (int k = 0; k < 4; ++k) {
        snprintf(text, sizeof text, "%d", k + 1);
        label3(f, 10 + k, text, fr->prox[k], "center offset 0,0.9 font ',10' point pt 7 ps 0.8");
        snprintf(text, sizeof text, "l^*_%d", k + 1);
        label3(f, 20 + k, text, mid(fr->prox[k], fr->dist[k]), "center offset 0,0.8 font ',10' textcolor rgb '#0072B2'");
    }
    /* a and b: the distal square is small at this scale, so their labels point at it from aside */
    cdpr_vec3 la = cdpr_v3(m14.x - 0.22 * fr->c, m14.y + 0.10 * fr->d, m14.z);
    cdpr_vec3 lb = cdpr_v3(m12.x + 0.06 * fr->c, m12.y - 0.25 * fr->d, m12.z);
    snprintf(text, sizeof text, "a = %.3f m", fr->a);
    label3(f, 3, text, la, "right font ',10' textcolor rgb '#D55E00'");
    snprintf(text, sizeof text, "b = %.3f m", fr->b);
    label3(f, 4, text, lb, "left font ',10' textcolor rgb '#D55E00'");
    fprintf(f, "  set arrow 1 from %.6g,%.6g,%.6g to %.6g,%.6g,%.6g lw 1 lc rgb '#D55E00'\n", la.x, la.y, la.z, m14.x, m14.y,
            m14.z);
    fprintf(f, "  set arrow 2 from %.6g,%.6g,%.6g to %.6g,%.6g,%.6g lw 1 lc rgb '#D55E00'\n", lb.x, lb.y, lb.z, m12.x, m12.y,
            m12.z);
    label3(f, 5, "h_1", mid(M14, m14), "right offset -0.6,0 font ',10' textcolor rgb '#009E73'");
    label3(f, 6, "h_2", mid(M23, m23), "left offset 0.8,-0.3 font ',10' textcolor rgb '#009E73'");
    label3(f, 7, "h", cdpr_v3(top.x, top.y, top.z - 0.5 * fr->drop), "left offset 0.8,0 font ',11'");
    snprintf(text, sizeof text,
             "eq. 8–10 on the drawn lengths: h_1 = %.3f m, h_2 = %.3f m, h = %.4f m (drop drawn: %.4f m)", fr->h1, fr->h2,
             fr->h, fr->drop);
    fprintf(f, "  set label 8 \"%s\" at screen 0.02,0.03 left font ',9'\n", text);
    fprintf(f, "  splot '%s.dat' index 0 " SEGMENTS " lw 2 lc rgb '#606060' title 'proximal (towers)', \\\n"
               "        '' index 1 " SEGMENTS " lw 2 lc rgb '#D55E00' title 'distal (platform), lowered', \\\n"
               "        '' index 2 " SEGMENTS " lw 1.5 lc rgb '#0072B2' title 'lower cables l^*_i', \\\n"
               "        '' index 3 " SEGMENTS " lw 1.5 dt 2 lc rgb '#009E73' title 'h_1, h_2 (eq. 8, 9)', \\\n"
               "        '' index 4 " SEGMENTS " lw 1 dt 3 lc rgb '#999999' title 'section c, b, h_1, h_2', \\\n"
               "        '' index 5 " SEGMENTS " lw 2.5 lc rgb '#000000' title 'h (eq. 10)'\n",
            c->def->name);
    fputs("  unset label\n  unset arrow\n", f);
    plot_script_end(f);
    return ferror(f) ? -1 : 0;
}

/* ==== Figures 3-11: time series of the runs ==== */

/* The runs of a figure that have data: their indices into paper_runs; returns their number, and the
 * names of those missing in `missing`. */
static int available_runs(const paper_ctx *ctx, const paper_fig_def *def, int *idx, char *missing, size_t missing_size)
{
    int n = 0;
    missing[0] = 0;
    for (int i = 0; i < 3 && def->runs[i]; ++i) {
        int k = find_run(def->runs[i]);
        if (k >= 0 && ctx->runs[k].have_csv) {
            idx[n++] = k;
        } else {
            size_t len = strlen(missing);
            snprintf(missing + len, missing_size - len, "%s%s", len ? ", " : "", def->runs[i]);
        }
    }
    return n;
}

static void run_legend(const paper_ctx *ctx, int k, char *buf, size_t n)
{
    const run_state *r = &ctx->runs[k];
    if (r->status == RUN_FAILED)
        snprintf(buf, n, "%s (failed at t = %.1f s)", paper_runs[k].label, r->csv.t_last);
    else
        snprintf(buf, n, "%s", paper_runs[k].label);
}

static double stat_of(const run_state *r, const char *name, int max);

/* Figures with a panel per component and a curve per run: two smooth runs overplotted (4-5), or
 * three noisy runs side by side, a column each, with one y range per component and each panel's
 * RMS value (6-7): overplotted, the last run would hide the others. */
static void build_components(const paper_ctx *ctx, plot_figure *fig, const int *idx, int n, int first)
{
    int grid = n > 2;
    if (grid) fig->width = 1100;
    for (int c = 0; c < 3; ++c) {
        const plot_component *pc = plot_error_component(first + c);
        char ylabel[64];
        snprintf(ylabel, sizeof ylabel, "%s (%s)", pc->label, pc->unit);
        plot_panel *p = grid ? NULL : plot_add_panel(fig, "", ylabel);
        if (p) p->key = c == 0;
        for (int i = 0; i < n; ++i) {
            const run_state *r = &ctx->runs[idx[i]];
            char legend[128];
            run_legend(ctx, idx[i], legend, sizeof legend);
            if (grid) {
                p = plot_add_panel_at(fig, c, (double)i / n, (double)(i + 1) / n, c == 0 ? legend : "", i == 0 ? ylabel : "");
                if (!p) continue;
                p->key = 0;
                double rms = pc->scale * stat_of(r, pc->column, 0);
                if (isfinite(rms)) snprintf(p->note, sizeof p->note, "RMS %.3g %s", rms, pc->unit);
            }
            plot_curve *cv =
                plot_add_curve(fig, p, &r->csv, r->data, "t", pc->column, pc->scale, legend, paper_runs[idx[i]].color);
            if (cv) cv->literal = 1;
            if (cv && grid) cv->width = 1.0;
        }
        if (grid) plot_share_y(fig, c);
    }
}

/* Fills fig for a time-series figure; returns NULL or why it cannot be drawn. */
static const char *build_series_figure(const paper_ctx *ctx, const paper_fig_def *def, plot_figure *fig, const int *idx,
                                       int n)
{
    char title[200];
    snprintf(title, sizeof title, "%s — %s", def->paper, def->title);
    plot_figure_init(fig, def->name, title);
    const run_state *r0 = &ctx->runs[idx[0]];
    const char *d0 = r0->data;
    char sub[160];
    int split = 1;
    switch (def->kind) {
    case FK_ESTIMATE: {
        int drawn = 0;
        for (int i = 0; i < n; ++i) {
            const run_state *r = &ctx->runs[idx[i]];
            if (!plot_csv_has(&r->csv, "ez_est")) continue;
            snprintf(sub, sizeof sub, "run %s", paper_runs[idx[i]].name);
            plot_add_estimate_curves(fig, plot_add_panel(fig, sub, "vertical error (mm)"), &r->csv, r->data);
            ++drawn;
        }
        if (!drawn) return "its runs have no estimate (column ez_est missing or all zero)";
        break;
    }
    case FK_POSITION: build_components(ctx, fig, idx, n, 0); split = n <= 2; break;
    case FK_ORIENTATION: build_components(ctx, fig, idx, n, 3); split = n <= 2; break;
    case FK_ERRORS:
        plot_add_error_curves(fig, plot_add_panel(fig, "position errors", "error (mm)"), &r0->csv, d0, 0, 3);
        plot_add_error_curves(fig, plot_add_panel(fig, "roll and pitch errors", "error (°)"), &r0->csv, d0, 3, 2);
        plot_add_error_curves(fig, plot_add_panel(fig, "yaw error (about the vertical axis)", "error (°)"), &r0->csv, d0, 5,
                              1);
        break;
    case FK_YAW:
        if (!plot_has_damper(&r0->csv))
            return "the run has no damper data (columns damper_angle, damper_torque missing or all zero)";
        plot_add_yaw_angle_curves(fig, plot_add_panel(fig, "angles of rotation about the vertical axis", "angle (°)"), &r0->csv,
                                  d0);
        plot_add_yaw_moment_curves(fig, plot_add_panel(fig, "moments about the vertical axis", "moment (N·m)"), &r0->csv, d0);
        /* 5 s around the platform's largest swing: the damper's phase against the platform's */
        if (fig->n_panels > 0 && fig->panels[0].n_curves > 0)
            plot_add_detail(fig, &fig->panels[0].curves[fig->panels[0].n_curves - 1], 5.0);
        split = 0;
        break;
    case FK_LOADS: {
        plot_cables cables;
        char dir[4096];
        run_dir(ctx, idx[0], dir, sizeof dir);
        if (plot_read_cables(dir, &r0->csv, &cables) != 0) return "out of memory";
        int single = cables.n <= PLOT_MAX_SINGLE && cables.n_towers <= PLOT_MAX_SINGLE_TOWERS;
        plot_add_tension_curves(fig,
                                plot_add_panel(fig,
                                               single ? "cable tensions (colour: tower; upper cables solid, lower dashed)"
                                                      : "cable tensions: the range of each role and its two extreme cables",
                                               "tension (N)"),
                                &r0->csv, d0, &cables, -1);
        plot_cables_free(&cables);
        plot_add_deflection_curves(fig, plot_add_panel(fig, "tower deflections (free end)", "deflection (mm)"), &r0->csv, d0);
        break;
    }
    default: return "not a time-series figure";
    }
    if (plot_drop_empty_panels(fig) == 0) return "none of its columns are in the run's time series";
    if (fig->overflow) return NULL; /* reported as a failure by the caller */
    if (n == 1 && (def->kind == FK_ERRORS || def->kind == FK_LOADS || def->kind == FK_YAW))
        snprintf(fig->title, sizeof fig->title, "%s — %s (run %s)", def->paper, def->title, paper_runs[idx[0]].name);
    if (split) plot_split_transient(fig);
    return NULL;
}

/* ==== Drawing ==== */

static void write_failed(fig_state *fs, const char *name)
{
    fs->status = FIG_FAILED;
    snprintf(fs->note, sizeof fs->note, "cannot write %s", name);
}

/* Writes the .dat and .gp of figure 1 or 2; returns 0 when the script is ready to draw. */
static int write_model_figure(paper_ctx *ctx, int f)
{
    const paper_fig_def *def = &paper_figs[f];
    fig_state *fs = &ctx->figs[f];
    char dat[64], gp[64];
    snprintf(dat, sizeof dat, "%s.dat", def->name);
    snprintf(gp, sizeof gp, "%s.gp", def->name);
    if (def->kind == FK_ROBOT) {
        robot_blocks b;
        robot_ctx rc = {&ctx->world, &b};
        robot_script_ctx sc = {def, &ctx->world, &b, ctx->formats};
        if (cli_write_file_atomic(ctx->dir, dat, write_robot_dat, &rc) != 0) {
            write_failed(fs, dat);
            return -1;
        }
        if (cli_write_file_atomic(ctx->dir, gp, write_robot_script, &sc) != 0) {
            write_failed(fs, gp);
            return -1;
        }
        return 0;
    }
    frustum fr;
    char why[200];
    int n_lower = 0;
    for (int i = 0; i < ctx->world.model->n_cables; ++i) n_lower += ctx->world.model->cables[i].def.role == CDPR_ROLE_LOWER;
    if (n_lower != 4) {
        lower_fan fan;
        if (build_fan(ctx, &fan, why, sizeof why) != 0) {
            fs->status = FIG_SKIPPED;
            snprintf(fs->note, sizeof fs->note, "%s", why);
            return -1;
        }
        fan_script_ctx fc = {def, &fan, ctx->formats};
        int rc = -1;
        if (cli_write_file_atomic(ctx->dir, dat, write_fan_dat, &fan) != 0) write_failed(fs, dat);
        else if (cli_write_file_atomic(ctx->dir, gp, write_fan_script, &fc) != 0) write_failed(fs, gp);
        else rc = 0;
        if (rc == 0)
            snprintf(fs->note, sizeof fs->note, "%d lower cables (no frustum: least squares); drop drawn %.2f m", fan.n,
                     fan.drop);
        free_fan(&fan);
        return rc;
    }
    if (build_frustum(ctx, &fr, why, sizeof why) != 0) {
        fs->status = FIG_SKIPPED;
        snprintf(fs->note, sizeof fs->note, "%s", why);
        return -1;
    }
    frustum_script_ctx sc = {def, &fr, ctx->formats};
    if (cli_write_file_atomic(ctx->dir, dat, write_frustum_dat, &fr) != 0) {
        write_failed(fs, dat);
        return -1;
    }
    if (cli_write_file_atomic(ctx->dir, gp, write_frustum_script, &sc) != 0) {
        write_failed(fs, gp);
        return -1;
    }
    snprintf(fs->note, sizeof fs->note, "drop drawn %.2f m; eq. 10 on the drawn lengths gives h = %.4f m", fr.drop, fr.h);
    return 0;
}

/* Writes the .gp of a time-series figure; returns 0 when it is ready to draw. */
static int write_series_figure(paper_ctx *ctx, int f)
{
    const paper_fig_def *def = &paper_figs[f];
    fig_state *fs = &ctx->figs[f];
    int idx[3];
    char missing[200];
    int n = available_runs(ctx, def, idx, missing, sizeof missing);
    if (n == 0) {
        fs->status = FIG_SKIPPED;
        snprintf(fs->note, sizeof fs->note, "no data: run %s not made (see the runs table)", missing);
        return -1;
    }
    plot_figure *fig = malloc(sizeof *fig);
    if (!fig) {
        write_failed(fs, "the figure (out of memory)");
        return -1;
    }
    int rc = -1;
    const char *why = build_series_figure(ctx, def, fig, idx, n);
    for (int i = 0; i < n; ++i) /* the rows drawn, from the runs' data.csv */
        if (ctx->runs[idx[i]].kept[0])
            plot_figure_read_thinned(fig, ctx->runs[idx[i]].data, ctx->runs[idx[i]].kept, plot_every(&ctx->runs[idx[i]].csv));
    if (why) {
        fs->status = FIG_SKIPPED;
        snprintf(fs->note, sizeof fs->note, "%s", why);
    } else if (fig->overflow) {
        fs->status = FIG_FAILED;
        snprintf(fs->note, sizeof fs->note, "more panels or curves than a figure holds");
    } else if (plot_write_figure_script(ctx->dir, fig, ctx->formats, "cdpr paper") != 0) {
        write_failed(fs, "the script");
    } else {
        rc = 0;
        if (missing[0]) snprintf(fs->note, sizeof fs->note, "drawn without %s (not made)", missing);
    }
    plot_figure_free(fig);
    free(fig);
    return rc;
}

/* Writes every figure's script and adds the ones to draw to batch (which[j]: the figure of job j).
 * A figure that cannot be drawn does not stop the others. */
static void prepare_figures(paper_ctx *ctx, plot_batch *batch, int *which)
{
    batch->n = 0;
    for (int f = 0; f < N_FIGS && !cli_stop_signal; ++f) {
        int ready = paper_figs[f].kind == FK_ROBOT || paper_figs[f].kind == FK_FRUSTUM ? write_model_figure(ctx, f) == 0
                                                                                      : write_series_figure(ctx, f) == 0;
        if (!ready) continue;
        which[batch->n] = f;
        plot_batch_add(batch, ctx->dir, paper_figs[f].name, ctx->formats);
    }
}

/* The figures' outcomes, once their jobs have run. */
static void collect_figures(paper_ctx *ctx, const plot_batch *batch, const int *which)
{
    for (int j = 0; j < batch->n; ++j) {
        fig_state *fs = &ctx->figs[which[j]];
        if (cli_stop_signal) break;
        ctx->t_figs += batch->job[j].seconds;
        if (batch->job[j].status == PLOT_RUN_OK) {
            fs->status = FIG_DRAWN;
        } else if (batch->job[j].status == PLOT_RUN_NO_GNUPLOT) {
            ctx->gnuplot_missing = 1;
            fs->status = FIG_SCRIPT_ONLY;
            snprintf(fs->note, sizeof fs->note, "script written; gnuplot is not installed");
        } else {
            fs->status = FIG_FAILED;
            snprintf(fs->note, sizeof fs->note, "%.295s", batch->job[j].msg);
        }
    }
}

/* ==== Every core: the runs, then the gnuplot jobs as their data come ==== */

typedef struct paper_sched {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    paper_ctx *ctx;
    int order[N_RUNS], n_order, next_run, runs_done;
    plot_batch *figures; /* the figures' jobs, queued once every run has ended */
    int which[PLOT_BATCH_MAX];
    int figures_queued;
    struct { plot_batch *b; int j, n; } queue[(N_RUNS + 1) * PLOT_BATCH_MAX]; /* jobs j..j+n-1 of b, together */
    int q_n, q_next, no_gnuplot;
} paper_sched;

/* Queues the jobs of b as `groups` gnuplot processes of consecutive jobs (a gnuplot drawing several
 * scripts spares a start per script: a third of a run's plots' time). */
static void queue_batch(paper_sched *s, plot_batch *b, int groups)
{
    if (groups > b->n) groups = b->n;
    for (int g = 0, j = 0; g < groups; ++g) {
        int n = (b->n - j) / (groups - g);
        s->queue[s->q_n].b = b;
        s->queue[s->q_n].j = j;
        s->queue[s->q_n++].n = n;
        j += n;
    }
}

/* A worker: takes the next run while there is one, else the next gnuplot job; ends when no work is
 * left or a signal came (the runs under way stop on their own, a gnuplot under way is waited for). */
static void *paper_worker(void *vs)
{
    paper_sched *s = vs;
    paper_ctx *ctx = s->ctx;
    pthread_mutex_lock(&s->mu);
    for (;;) {
        if (cli_stop_signal) break;
        if (s->next_run < s->n_order) {
            int k = s->order[s->next_run++], index = s->next_run;
            pthread_mutex_unlock(&s->mu);
            do_run(ctx, k, index);
            pthread_mutex_lock(&s->mu);
            if (ctx->runs[k].prepared) queue_batch(s, ctx->runs[k].plots, 1);
            if (++s->runs_done == s->n_order && !cli_stop_signal) {
                /* every run has ended: the figures (a few ms of scripts) go after the runs' plots */
                pthread_mutex_unlock(&s->mu);
                prepare_figures(ctx, s->figures, s->which);
                pthread_mutex_lock(&s->mu);
                queue_batch(s, s->figures, ctx->jobs); /* the last work: on every thread */
                s->figures_queued = 1;
            }
            pthread_cond_broadcast(&s->cv);
            continue;
        }
        if (s->q_next < s->q_n) {
            plot_job *job = &s->queue[s->q_next].b->job[s->queue[s->q_next].j];
            int n = s->queue[s->q_next++].n, skip = s->no_gnuplot;
            pthread_mutex_unlock(&s->mu);
            for (int i = 0; skip && i < n; ++i) {
                job[i].status = PLOT_RUN_NO_GNUPLOT;
                snprintf(job[i].msg, sizeof job[i].msg, "gnuplot is not installed");
            }
            if (!skip) plot_jobs_run_together(job, n);
            pthread_mutex_lock(&s->mu);
            if (job->status == PLOT_RUN_NO_GNUPLOT) s->no_gnuplot = 1;
            continue;
        }
        if (s->figures_queued) break; /* every job is taken: nothing more will come */
        pthread_cond_wait(&s->cv, &s->mu);
    }
    pthread_cond_broadcast(&s->cv); /* the others may be waiting for work that a signal cancelled */
    pthread_mutex_unlock(&s->mu);
    return NULL;
}

/* Makes the selected runs, their plots and the figures on ctx->jobs threads; returns -1 out of
 * memory (nothing made). */
static int make_everything(paper_ctx *ctx)
{
    paper_sched *s = calloc(1, sizeof *s);
    if (!s || !(s->figures = malloc(sizeof *s->figures))) {
        free(s);
        return -1;
    }
    s->ctx = ctx;
    for (int k = 0; k < N_RUNS; ++k) {
        if (ctx->runs[k].status != RUN_PENDING) continue;
        if (!(ctx->runs[k].plots = malloc(sizeof *ctx->runs[k].plots))) {
            free(s->figures);
            free(s);
            return -1;
        }
        ctx->runs[k].plots->n = 0;
        s->order[s->n_order++] = k;
    }
    s->figures->n = 0;
    pthread_mutex_init(&s->mu, NULL);
    pthread_cond_init(&s->cv, NULL);
    int n = ctx->jobs < 1 ? 1 : ctx->jobs;
    if (s->n_order == 0) { /* no run selected (only figures 1-2) */
        prepare_figures(ctx, s->figures, s->which);
        queue_batch(s, s->figures, ctx->jobs);
        s->figures_queued = 1;
    }
    pthread_t *tid = calloc((size_t)n, sizeof *tid);
    int started = 0;
    for (int t = 1; tid && t < n; ++t) started += pthread_create(&tid[started + 1], NULL, paper_worker, s) == 0 ? 1 : 0;
    paper_worker(s); /* this thread works too */
    for (int t = 1; t <= started; ++t) pthread_join(tid[t], NULL);
    free(tid);
    pthread_cond_destroy(&s->cv);
    pthread_mutex_destroy(&s->mu);
    for (int k = 0; k < N_RUNS; ++k) {
        if (ctx->runs[k].stop_sig && !ctx->stop_sig) ctx->stop_sig = ctx->runs[k].stop_sig;
        if (!ctx->stop_sig) collect_run_plots(ctx, k);
    }
    if (cli_stop_signal && !ctx->stop_sig) ctx->stop_sig = (int)cli_stop_signal;
    if (!ctx->stop_sig && s->figures_queued) collect_figures(ctx, s->figures, s->which);
    free(s->figures);
    free(s);
    return 0;
}

/* ==== results.md ==== */

static void md_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, " %.4g |", v);
    else fputs(" – |", f);
}

static double stat_of(const run_state *r, const char *name, int max)
{
    if (!r->ran || !r->res.summary || r->status != RUN_COMPLETE) return (double)NAN;
    return max ? cdpr_summary_max_abs(r->res.summary, name) : cdpr_summary_rms(r->res.summary, name);
}

static const char *status_word(run_status s)
{
    static const char *const w[] = {"not selected", "not made", "skipped", "complete", "failed", "interrupted"};
    return w[s];
}

static void md_error_table(FILE *f, const paper_ctx *ctx, int max)
{
    fprintf(f, "| run | %s e_x (mm) | e_y (mm) | e_z (mm) | e_roll (deg) | e_pitch (deg) | e_yaw (deg) | "
               "estimator ez_est − ez (mm) | %s |\n",
            max ? "max abs:" : "RMS:", max ? "tension min … max (N) | max tower deflection (mm)" : "status");
    fputs(max ? "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n" : "|---|---:|---:|---:|---:|---:|---:|---:|---|\n", f);
    for (int k = 0; k < N_RUNS; ++k) {
        const run_state *r = &ctx->runs[k];
        if (r->status == RUN_NOT_SELECTED) continue;
        fprintf(f, "| %s |", paper_runs[k].name);
        for (int c = 0; c < 6; ++c) {
            const plot_component *pc = plot_error_component(c);
            md_num(f, pc->scale * stat_of(r, pc->column, max));
        }
        md_num(f, 1e3 * stat_of(r, "ez_est_error", max));
        int done = r->status == RUN_COMPLETE && r->res.summary;
        if (!max) {
            long nw = r->ran ? r->res.n_warnings + r->res.warnings_dropped : 0;
            if (nw > 0) fprintf(f, " %s, %ld warning%s |\n", status_word(r->status), nw, nw == 1 ? "" : "s");
            else fprintf(f, " %s |\n", status_word(r->status));
            continue;
        }
        double tmin = HUGE_VAL, tmax = -HUGE_VAL, dmax = -HUGE_VAL;
        for (int i = 0; done && i < r->res.n_cols; ++i) {
            const char *nm = r->res.names[i];
            double lo, hi;
            size_t len = strlen(nm);
            if (cdpr_summary_range(r->res.summary, nm, &lo, &hi) != 0) continue;
            if (len > 8 && !strcmp(nm + len - 8, "_tension")) tmin = fmin(tmin, lo), tmax = fmax(tmax, hi);
            if (len > 11 && !strcmp(nm + len - 11, "_deflection")) dmax = fmax(dmax, fmax(fabs(lo), fabs(hi)));
        }
        if (isfinite(tmin)) fprintf(f, " %.4g … %.4g |", tmin, tmax);
        else fputs(" – |", f);
        md_num(f, 1e3 * dmax);
        fputc('\n', f);
    }
}

static void md_ratio_row(FILE *f, const paper_ctx *ctx, const char *what, const char *num, const char *den)
{
    const run_state *a = &ctx->runs[find_run(num)], *b = &ctx->runs[find_run(den)];
    fprintf(f, "| %s | %s / %s |", what, num, den);
    for (int c = 0; c < 6; ++c) {
        const char *col = plot_error_component(c)->column;
        md_num(f, stat_of(a, col, 0) / stat_of(b, col, 0));
    }
    fputc('\n', f);
}

static void md_effects(FILE *f, const paper_ctx *ctx)
{
    fputs("\n## Effects (ratios of RMS errors; > 1 means the second run is better)\n\n"
          "| effect | ratio | e_x | e_y | e_z | e_roll | e_pitch | e_yaw |\n|---|---|---:|---:|---:|---:|---:|---:|\n",
          f);
    md_ratio_row(f, ctx, "compensation (III.D)", "open_loop", "compensated");
    md_ratio_row(f, ctx, "compensation under wind (III.E)", "wind_open_loop", "wind_filtered");
    md_ratio_row(f, ctx, "filter under wind (III.E)", "wind_unfiltered", "wind_filtered");
    md_ratio_row(f, ctx, "damper (III.F)", "wind_filtered", "damper");
    const run_state *w = &ctx->runs[find_run("wind_filtered")], *d = &ctx->runs[find_run("damper")];
    double yw = stat_of(w, "eyaw", 0), yd = stat_of(d, "eyaw", 0);
    fputs("\nDamper: RMS yaw error", f);
    if (isfinite(yw) && isfinite(yd))
        fprintf(f, " without it (wind_filtered) %.4g deg, with it (damper) %.4g deg; without / with = %.3g "
                   "(> 1: the damper reduces the torsional error).\n",
                yw * plot_error_component(5)->scale, yd * plot_error_component(5)->scale, yw / yd);
    else
        fputs(": needs the runs wind_filtered and damper (not both made).\n", f);
}

static void md_runs(FILE *f, const paper_ctx *ctx)
{
    fputs("\n## Runs\n\nEach run is the base scenario plus these overrides (then the --set values given to `cdpr paper`).\n\n"
          "| run | what | overrides | simulated (s) | notes |\n|---|---|---|---:|---|\n",
          f);
    for (int k = 0; k < N_RUNS; ++k) {
        const run_state *r = &ctx->runs[k];
        fprintf(f, "| %s | %s | ", paper_runs[k].name, paper_runs[k].what);
        for (int i = 0; i < PAPER_MAX_SETS && paper_runs[k].sets[i]; ++i) fprintf(f, "%s`%s`", i ? " " : "", paper_runs[k].sets[i]);
        fputs(" |", f);
        if (r->ran) md_num(f, r->res.stats.t);
        else fputs(" – |", f);
        fprintf(f, " %s%s%s |\n", status_word(r->status), r->reason[0] ? ": " : "", r->reason);
    }
    if (ctx->n_user_sets > 0) {
        fputs("\n--set applied to every run:", f);
        for (int i = 0; i < ctx->n_user_sets; ++i) fprintf(f, " `%s`", ctx->user_sets[i]);
        fputc('\n', f);
    }
}

/* Every run's warnings (summary.json has the same with every number). */
static void md_warnings(FILE *f, const paper_ctx *ctx)
{
    int any = 0;
    for (int k = 0; k < N_RUNS; ++k) any |= ctx->runs[k].ran && (ctx->runs[k].res.n_warnings || ctx->runs[k].res.warnings_dropped);
    fputs("\n## Warnings\n\n", f);
    if (!any) {
        fputs("No run has a warning.\n", f);
        return;
    }
    fputs("What each run reports about itself (docs/summary.md explains the codes; runs/<name>/summary.json has them "
          "too). A run without a line here has none.\n\n"
          "| run | code | what | for (s) | share | count | first … last (s) | extreme |\n"
          "|---|---|---|---:|---:|---:|---|---:|\n", f);
    for (int k = 0; k < N_RUNS; ++k) {
        const run_state *r = &ctx->runs[k];
        if (!r->ran) continue;
        double T = r->res.stats.t;
        for (int i = 0; i < r->res.n_warnings; ++i) {
            const cdpr_warning *w = &r->res.warnings[i];
            double d = T > 0 ? fmin(w->duration, T) : w->duration;
            fprintf(f, "| %s | %s | %s | %.4g | %.3g%% | %ld | %.4g … %.4g |", paper_runs[k].name, w->code, w->message, d,
                    T > 0 ? 100.0 * d / T : 0.0, w->count, w->first_t, w->last_t);
            if (isfinite(w->extreme)) fprintf(f, " %.4g |\n", w->extreme);
            else fputs(" – |\n", f);
        }
        if (r->res.warnings_dropped)
            fprintf(f, "| %s | – | %ld more distinct warnings, counted but not kept | | | | | |\n", paper_runs[k].name,
                    r->res.warnings_dropped);
    }
}

static void md_figures(FILE *f, const paper_ctx *ctx)
{
    static const char *const word[] = {"not drawn", "drawn", "skipped", "failed", "script only"};
    fputs("\n## Figures\n\n| file | paper | content | runs | status |\n|---|---|---|---|---|\n", f);
    for (int k = 0; k < N_FIGS; ++k) {
        const paper_fig_def *d = &paper_figs[k];
        const fig_state *s = &ctx->figs[k];
        fprintf(f, "| [%s.png](%s.png) | %s | %s | ", d->name, d->name, d->paper, d->title);
        if (d->kind == FK_ROBOT || d->kind == FK_FRUSTUM) fputs("model", f);
        for (int i = 0; i < 3 && d->runs[i] && d->kind != FK_ROBOT; ++i)
            fprintf(f, "%s%s", d->kind == FK_FRUSTUM ? " (drop: " : i ? ", " : "", d->runs[i]);
        fprintf(f, "%s | %s%s%s |\n", d->kind == FK_FRUSTUM ? ")" : "", word[s->status], s->note[0] ? ": " : "", s->note);
    }
}

static int write_results(FILE *f, const void *vctx)
{
    const paper_ctx *ctx = vctx;
    fprintf(f, "# Results of `cdpr paper`\n\nScenario: %s. Output: runs/<name>/ (timeseries.csv, summary.json, "
               "resolved.yaml, plots/), fig01–fig11 (.png, .svg, .gp).\n\n",
            ctx->scenario ? ctx->scenario : "the embedded paper scenario (examples/paper.yaml)");
    const run_state *fin = &ctx->runs[find_run("final")];
    if (fin->replay)
        fputs(fin->replay > 0 ? "3D replay of the final configuration: [runs/final/replay.html](runs/final/replay.html) "
                                "(one file, opens offline in a browser; docs/viewer.md).\n\n"
                              : "3D replay of the final configuration: **failed** (the message was printed).\n\n",
              f);
    if (ctx->stop_sig)
        fprintf(f, "**INTERRUPTED** by signal %d: the runs and figures below stop where it came; this is not a "
                   "complete reproduction.\n\n",
                ctx->stop_sig);
    fputs("## Errors of each run (RMS over the whole run)\n\n", f);
    md_error_table(f, ctx, 0);
    fputs("\n## Largest values of each run\n\n", f);
    md_error_table(f, ctx, 1);
    md_effects(f, ctx);
    md_runs(f, ctx);
    md_warnings(f, ctx);
    md_figures(f, ctx);
    fputs("\nHow long each part took: [timing.md](timing.md) (this file holds no timing: it is the same whatever the "
          "machine and the number of threads, -j).\n",
          f);
    return ferror(f) ? -1 : 0;
}

/* s of processor time (user + system) of this process (every thread), or of its waited-for
 * children (the gnuplot processes) */
static double cpu_seconds(int who)
{
    struct rusage u;
    if (getrusage(who, &u) != 0) return (double)NAN;
    return (double)u.ru_utime.tv_sec + 1e-6 * (double)u.ru_utime.tv_usec + (double)u.ru_stime.tv_sec +
           1e-6 * (double)u.ru_stime.tv_usec;
}

static int write_timing(FILE *f, const void *vctx)
{
    const paper_ctx *ctx = vctx;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    fprintf(f, "# Timing of `cdpr paper`\n\n%d thread(s) (-j) on %ld core(s). Wall time %.1f s in all; processor "
               "time %.1f s: %.1f s cdpr, %.1f s its gnuplot processes. Other jobs on the machine lengthen the wall "
               "time, hardly the processor time.\n\n",
            ctx->jobs, cores, ctx->t_wall, ctx->cpu + ctx->cpu_gnuplot, ctx->cpu, ctx->cpu_gnuplot);
    fputs("| run | simulated (s) | simulation wall (s) | real-time factor | its plots: gnuplot wall (s) |\n"
          "|---|---:|---:|---:|---:|\n",
          f);
    for (int k = 0; k < N_RUNS; ++k) {
        const run_state *r = &ctx->runs[k];
        if (!r->ran) continue;
        fprintf(f, "| %s |", paper_runs[k].name);
        md_num(f, r->res.stats.t);
        md_num(f, r->res.wall_time);
        md_num(f, r->res.wall_time > 0 ? r->res.stats.t / r->res.wall_time : (double)NAN);
        if (ctx->no_run_plots) fputs(" – |", f);
        else md_num(f, r->plot_time);
        fputc('\n', f);
    }
    fprintf(f, "\nFigures 1–11: %.1f s of gnuplot wall time (summed over the figures).\n", ctx->t_figs);
    return ferror(f) ? -1 : 0;
}

/* ==== The command ==== */

static void usage(FILE *f)
{
    fputs("usage: cdpr paper [SCENARIO.yaml] [-o DIR] [--only RUN ...] [--set KEY=VALUE ...] [--no-run-plots] [-j N]\n"
          "                  [--force] [--quiet]\n"
          "\n"
          "Reproduces the paper's figures 1-11: runs the scenarios behind them on the paper scenario\n"
          "(embedded; or SCENARIO.yaml), each into DIR/runs/RUN/, draws DIR/fig01.png ... fig11.png (and .svg,\n"
          "with the gnuplot script .gp beside each) and writes DIR/results.md (errors, ratios, timings), and the\n"
          "final configuration's 3D replay DIR/runs/final/replay.html (as `cdpr view`), and DIR/timing.md (how long\n"
          "each part took).\n"
          "\n"
          "  -o DIR            output directory (default: out/paper)\n"
          "  --only RUN        make only this run (repeatable, or comma-separated); figures 1-2 are always drawn\n"
          "  --set KEY=VALUE   override applied to every run, after the run's own, e.g. --set simulation.duration=20\n"
          "  --force           write into a non-empty directory that holds no previous cdpr output\n"
          "  --no-run-plots    skip each run's own plots (DIR/runs/RUN/plots; `cdpr plot DIR/runs/RUN` draws them\n"
          "                    later): the paper's figures and results.md only (11 gnuplot scripts, not 53)\n"
          "  -j N, --jobs=N    threads for the runs and the gnuplot jobs (default: one per core); the files written\n"
          "                    are the same bytes whatever N, timing.md apart\n"
          "  --quiet           no progress\n"
          "runs:",
          f);
    for (int k = 0; k < N_RUNS; ++k) fprintf(f, " %s", paper_runs[k].name);
    fputs("\nExit status: 0 all made, 1 something was skipped or failed (see results.md), 2 bad input,\n"
          "130/143 interrupted (results.md marks it).\n",
          f);
}

static int select_runs(paper_ctx *ctx, char *list)
{
    for (char *tok = strtok(list, ","); tok; tok = strtok(NULL, ",")) {
        int k = find_run(tok);
        if (k < 0) {
            fprintf(stderr, "cdpr paper: --only: no run named '%s'\n", tok);
            return -1;
        }
        ctx->runs[k].status = RUN_PENDING;
    }
    return 0;
}

static int parse_args(paper_ctx *ctx, int argc, char **argv, int *only)
{
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); return 1; }
        else if (!strcmp(a, "-o") && i + 1 < argc) ctx->dir = argv[++i];
        else if (!strcmp(a, "--set") && i + 1 < argc) ctx->user_sets[ctx->n_user_sets++] = argv[++i];
        else if (!strncmp(a, "--set=", 6)) ctx->user_sets[ctx->n_user_sets++] = a + 6;
        else if ((!strcmp(a, "--only") && i + 1 < argc) || !strncmp(a, "--only=", 7)) {
            char buf[512];
            snprintf(buf, sizeof buf, "%s", a[6] == '=' ? a + 7 : argv[++i]);
            if (select_runs(ctx, buf) != 0) return -1;
            *only = 1;
        }
        else if (!strcmp(a, "--force")) ctx->force = 1;
        else if (!strcmp(a, "--quiet")) ctx->quiet = 1;
        else if (!strcmp(a, "--no-run-plots")) ctx->no_run_plots = 1;
        else if ((!strcmp(a, "-j") && i + 1 < argc) || !strncmp(a, "-j", 2) || !strncmp(a, "--jobs=", 7)) {
            const char *v = !strcmp(a, "-j") ? argv[++i] : a[1] == 'j' ? a + 2 : a + 7;
            char *end;
            long j = strtol(v, &end, 10);
            if (end == v || *end || j < 1 || j > PAPER_MAX_JOBS) {
                fprintf(stderr, "cdpr paper: -j: '%s' is not a number of threads from 1 to %d\n", v, PAPER_MAX_JOBS);
                return -1;
            }
            ctx->jobs = (int)j;
        }
        else if (a[0] == '-') { fprintf(stderr, "cdpr paper: unknown or incomplete option '%s'\n", a); usage(stderr); return -1; }
        else if (!ctx->scenario) ctx->scenario = a;
        else { fprintf(stderr, "cdpr paper: more than one scenario file given ('%s')\n", a); return -1; }
    }
    return 0;
}

/* Removes what a previous `cdpr paper` wrote at the top of DIR (figures, results.md). */
static void clear_previous(const paper_ctx *ctx)
{
    char p[4096];
    for (int f = 0; f < N_FIGS; ++f) plot_remove_figure_files(ctx->dir, paper_figs[f].name);
    snprintf(p, sizeof p, "%s/results.md", ctx->dir);
    unlink(p);
    snprintf(p, sizeof p, "%s/timing.md", ctx->dir);
    unlink(p);
}

static void print_where(const paper_ctx *ctx)
{
    int drawn = 0;
    for (int f = 0; f < N_FIGS; ++f) drawn += ctx->figs[f].status == FIG_DRAWN;
    printf("results: %s/results.md\n", ctx->dir);
    printf("figures: %d of %d drawn: %s/fig*.png%s (gnuplot scripts %s/fig*.gp)\n", drawn, N_FIGS, ctx->dir,
           ctx->formats & PLOT_SVG ? " and .svg" : "", ctx->dir);
    printf("runs:    %s/runs/<name>/ (timeseries.csv, summary.json, resolved.yaml, plots/)\n", ctx->dir);
    if (ctx->runs[find_run("final")].replay > 0) printf("replay:  %s/runs/final/replay.html\n", ctx->dir);
}

static int finish(paper_ctx *ctx)
{
    if (cli_write_file_atomic(ctx->dir, "results.md", write_results, ctx) != 0) {
        fprintf(stderr, "cdpr paper: cannot write %s/results.md\n", ctx->dir);
        return CLI_FAILED;
    }
    ctx->t_wall = cli_now() - ctx->t0;
    ctx->cpu = cpu_seconds(RUSAGE_SELF);
    ctx->cpu_gnuplot = cpu_seconds(RUSAGE_CHILDREN);
    if (cli_write_file_atomic(ctx->dir, "timing.md", write_timing, ctx) != 0)
        fprintf(stderr, "cdpr paper: cannot write %s/timing.md\n", ctx->dir);
    if (ctx->gnuplot_missing) plot_report_no_gnuplot("cdpr paper", ctx->dir);
    print_where(ctx);
    if (ctx->stop_sig) return cli_exit_for_signal(ctx->stop_sig);
    int ok = !ctx->gnuplot_missing && ctx->runs[find_run("final")].replay >= 0;
    for (int k = 0; k < N_RUNS; ++k) ok &= ctx->runs[k].status == RUN_NOT_SELECTED || ctx->runs[k].status == RUN_COMPLETE;
    for (int f = 0; f < N_FIGS; ++f) {
        int needed = paper_figs[f].kind == FK_ROBOT || paper_figs[f].kind == FK_FRUSTUM;
        for (int i = 0; i < 3 && paper_figs[f].runs[i] && !needed; ++i)
            needed = ctx->runs[find_run(paper_figs[f].runs[i])].status != RUN_NOT_SELECTED;
        if (needed && ctx->figs[f].status != FIG_DRAWN) {
            ok = 0;
            if (ctx->figs[f].status == FIG_FAILED || ctx->figs[f].status == FIG_SKIPPED)
                fprintf(stderr, "cdpr paper: %s %s: %s\n", paper_figs[f].name,
                        ctx->figs[f].status == FIG_FAILED ? "failed" : "not drawn", ctx->figs[f].note);
        }
    }
    int n_failed = 0, n_plot_failed = 0;
    for (int f = 0; f < N_FIGS; ++f) n_failed += ctx->figs[f].status == FIG_FAILED;
    for (int k = 0; k < N_RUNS; ++k) n_plot_failed += ctx->runs[k].plot_failures;
    if (n_failed || n_plot_failed) {
        ok = 0;
        fprintf(stderr, "cdpr paper: %d figure(s) failed", n_failed);
        for (int f = 0, i = 0; f < N_FIGS; ++f)
            if (ctx->figs[f].status == FIG_FAILED) fprintf(stderr, "%s%s", i++ ? ", " : ": ", paper_figs[f].name);
        if (n_plot_failed) fprintf(stderr, "; %d per-run plot(s) failed (named above)", n_plot_failed);
        fputs("; the others were drawn (results.md lists each)\n", stderr);
    }
    return ok ? CLI_OK : CLI_FAILED;
}

static void free_ctx(paper_ctx *ctx)
{
    for (int k = 0; k < N_RUNS; ++k) {
        if (ctx->runs[k].ran) cli_run_result_free(&ctx->runs[k].res);
        if (ctx->runs[k].have_csv) plot_csv_free(&ctx->runs[k].csv);
        free(ctx->runs[k].plots);
    }
    cli_free_world(&ctx->world);
    cdpr_scenario_free(&ctx->base);
    free((void *)ctx->user_sets);
}

int cmd_paper(int argc, char **argv)
{
    paper_ctx *ctx = calloc(1, sizeof *ctx);
    if (!ctx) return CLI_FAILED;
    ctx->dir = "out/paper";
    ctx->formats = PLOT_PNG | PLOT_SVG;
    ctx->t0 = cli_now();
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    ctx->jobs = cores < 1 ? 1 : cores > PAPER_MAX_JOBS ? PAPER_MAX_JOBS : (int)cores;
    ctx->user_sets = calloc((size_t)argc + 1, sizeof *ctx->user_sets);
    int only = 0, rc = ctx->user_sets ? parse_args(ctx, argc, argv, &only) : -1;
    if (rc != 0) {
        free((void *)ctx->user_sets);
        free(ctx);
        return rc > 0 ? CLI_OK : CLI_BAD_INPUT;
    }
    for (int k = 0; k < N_RUNS; ++k)
        if (!only) ctx->runs[k].status = RUN_PENDING;
    for (int k = 0; k < N_RUNS; ++k) ctx->n_selected += ctx->runs[k].status == RUN_PENDING;
    ctx->tty = cli_stderr_is_tty();
    /* the base scenario (with the user's --set) must load: it gives figures 1-2 and catches typos once */
    rc = cli_load_scenario(ctx->scenario, ctx->user_sets, ctx->n_user_sets, &ctx->base);
    if (rc == CLI_OK) rc = cli_build_world(&ctx->base, &ctx->world);
    if (rc == CLI_OK) rc = cli_prepare_output_dir(ctx->dir, ctx->force);
    if (rc != CLI_OK) {
        free_ctx(ctx);
        free(ctx);
        return rc;
    }
    clear_previous(ctx);
    cli_install_signal_handlers();
    if (make_everything(ctx) != 0) {
        fprintf(stderr, "cdpr paper: out of memory\n");
        free_ctx(ctx);
        free(ctx);
        return CLI_FAILED;
    }
    rc = finish(ctx);
    free_ctx(ctx);
    free(ctx);
    return rc;
}

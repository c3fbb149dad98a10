/* ffi.c — the library for foreign-function callers (cdpr/ffi.h): scenarios and simulations behind opaque
 * handles, the caller's blocks as one callback, rows into the caller's arrays, summary.json as text. */
#define _POSIX_C_SOURCE 200809L
#include "cdpr/ffi.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cdpr/distribution.h"
#include "cdpr/fk.h"
#include "cdpr/modes.h"
#include "cdpr/report.h"
#include "cdpr/workspace.h"

_Static_assert(sizeof(cdpr_vec3) == 3 * sizeof(double), "a view of cdpr_vec3 arrays needs them unpadded");

struct cdpr_ffi_scenario {
    cdpr_scenario sc;
    cdpr_scenario_world world; /* model and trajectory, no simulation */
};

/* ---- messages: every diagnostic as one line of text ---- */

typedef struct text {
    char *buf;
    size_t len, cap;
} text;

static void text_add(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void text_add(text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    if (t->len + (size_t)n + 1 > t->cap) {
        size_t cap = t->cap ? t->cap : 256;
        while (cap < t->len + (size_t)n + 1) cap *= 2;
        char *b = realloc(t->buf, cap);
        if (!b) return;
        t->buf = b;
        t->cap = cap;
    }
    va_start(ap, fmt);
    vsnprintf(t->buf + t->len, t->cap - t->len, fmt, ap);
    va_end(ap);
    t->len += (size_t)n;
}

/* The command's format (cli_print_diag): FILE:LINE:COL: path: message, the position left out when unknown. */
static void collect_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    text *t = user;
    const char *sep = path && path[0] ? ": " : "";
    if (line > 0) text_add(t, "%s:%d:%d: %s%s%s\n", file, line, col, path ? path : "", sep, message);
    else text_add(t, "%s: %s%s%s\n", file, path ? path : "", sep, message);
}

static void hand_over(text *t, char **messages)
{
    if (messages) *messages = t->buf;
    else free(t->buf);
    t->buf = NULL;
}

void cdpr_ffi_free(void *p) { free(p); }

/* ---- scenarios ---- */

cdpr_ffi_scenario *cdpr_ffi_load(const char *file, const char *src, const char *name, const char *const *sets,
                                 int n_sets, char **messages)
{
    text t = {NULL, 0, 0};
    if (messages) *messages = NULL;
    cdpr_ffi_scenario *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    cdpr_status st;
    if (file) st = cdpr_scenario_load_file(file, sets, n_sets, &s->sc, collect_diag, &t);
    else {
        if (!src) src = cdpr_paper_scenario_yaml(), name = "<embedded paper scenario>";
        st = cdpr_scenario_load_string(name ? name : "<string>", src, strlen(src), sets, n_sets, &s->sc, collect_diag, &t);
    }
    if (st == CDPR_ERR_IO && t.len == 0) text_add(&t, "%s: cannot read the file: %s\n", file, strerror(errno));
    if (st == CDPR_OK) {
        st = cdpr_scenario_setup(&s->sc, 0, &s->world, collect_diag, &t);
        if (st != CDPR_OK) cdpr_scenario_free(&s->sc);
    }
    if (st != CDPR_OK) {
        if (t.len == 0) text_add(&t, "%s: %s\n", file ? file : (name ? name : "<string>"), cdpr_status_string(st));
        hand_over(&t, messages);
        free(s);
        return NULL;
    }
    free(t.buf);
    return s;
}

void cdpr_ffi_scenario_free(cdpr_ffi_scenario *s)
{
    if (!s) return;
    cdpr_scenario_world_free(&s->world);
    cdpr_scenario_free(&s->sc);
    free(s);
}

const cdpr_model *cdpr_ffi_model(const cdpr_ffi_scenario *s) { return s->world.model; }
const char *cdpr_ffi_source(const cdpr_ffi_scenario *s) { return s->sc.source; }
int cdpr_ffi_n_cables(const cdpr_ffi_scenario *s) { return s->world.model->n_cables; }
int cdpr_ffi_n_towers(const cdpr_ffi_scenario *s) { return s->world.model->n_towers; }
int cdpr_ffi_cable_role(const cdpr_ffi_scenario *s, int i) { return (int)s->world.model->cables[i].def.role; }
const char *cdpr_ffi_cable_name(const cdpr_ffi_scenario *s, int i) { return cdpr_scenario_cable_name(&s->sc, i); }
const cdpr_sim_def *cdpr_ffi_sim_def(const cdpr_ffi_scenario *s) { return &s->sc.simulation; }

void cdpr_ffi_cable_anchors(const cdpr_ffi_scenario *s, int i, double proximal[3], double distal[3])
{
    const cdpr_cable *c = &s->world.model->cables[i];
    proximal[0] = c->proximal.x, proximal[1] = c->proximal.y, proximal[2] = c->proximal.z;
    distal[0] = c->def.distal.x, distal[1] = c->def.distal.y, distal[2] = c->def.distal.z;
}

char *cdpr_ffi_resolved_yaml(const cdpr_ffi_scenario *s)
{
    char *buf = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&buf, &size);
    if (!f) return NULL;
    int bad = cdpr_scenario_write_yaml(&s->sc, f) != CDPR_OK;
    if (fclose(f) != 0 || bad) {
        free(buf);
        return NULL;
    }
    return buf;
}

double cdpr_ffi_duration(const cdpr_ffi_scenario *s)
{
    return s->sc.simulation.duration > 0.0 ? s->sc.simulation.duration : cdpr_trajectory_duration(s->world.traj);
}

static cdpr_pose pose_of(const double p[6])
{
    cdpr_pose q = {cdpr_v3(p[0], p[1], p[2]), {p[3], p[4], p[5]}};
    return q;
}

static void pose_out(cdpr_pose q, double p[6])
{
    p[0] = q.p.x, p[1] = q.p.y, p[2] = q.p.z, p[3] = q.rpy[0], p[4] = q.rpy[1], p[5] = q.rpy[2];
}

void cdpr_ffi_target(const cdpr_ffi_scenario *s, double t, double pose[6])
{
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(s->world.traj, t, &ts);
    cdpr_pose q = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    pose_out(q, pose);
}

int cdpr_ffi_rest_lengths(const cdpr_ffi_scenario *s, const double pose[6], double *l0)
{
    return cdpr_rest_lengths_for_pose(s->world.model, &s->sc.simulation, pose_of(pose), l0);
}

int cdpr_ffi_rest_length_rule(void *user, cdpr_pose target, double *l0)
{
    const cdpr_ffi_scenario *s = user;
    return cdpr_rest_lengths_for_pose(s->world.model, &s->sc.simulation, target, l0);
}

/* ---- the caller's blocks: one callback, state and column values in plain arrays ---- */

typedef struct ffi_block {
    cdpr_block_ops ops;   /* this block's table (its stage and closes_loop are the caller's) */
    cdpr_ffi_block_fn fn;
    void *user;
    int index;            /* the caller's number for it */
    int *stop;            /* set when the callback asks to stop: the simulation's flag */
    double *stop_t;       /* and the time it did */
    int n_state, n_columns;
    double *state;        /* n_state doubles, saved and restored by the engine */
    double *values;       /* n_columns doubles, recorded */
    char (*names)[CDPR_COLUMN_NAME_MAX];
} ffi_block;

static int block_start(void *self, const cdpr_sim *sim, double dt)
{
    (void)dt;
    ffi_block *b = self;
    return b->fn(b->user, b->index, CDPR_FFI_START, 0.0, (cdpr_sim *)sim, b->state, b->values);
}

static void block_sample(void *self, cdpr_sim *sim, double t)
{
    ffi_block *b = self;
    if (*b->stop) return; /* a run the caller asked to stop does nothing more in its blocks */
    if (b->fn(b->user, b->index, CDPR_FFI_SAMPLE, t, sim, b->state, b->values) != 0) {
        *b->stop = b->index + 1;
        *b->stop_t = t;
    }
}

static int block_columns(const void *self, const cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX])
{
    (void)sim;
    const ffi_block *b = self;
    if (names) memcpy(names, b->names, sizeof *names * (size_t)b->n_columns);
    return b->n_columns;
}

static void block_record(void *self, const cdpr_sim *sim, double t, double *row)
{
    (void)sim, (void)t;
    const ffi_block *b = self;
    memcpy(row, b->values, sizeof(double) * (size_t)b->n_columns);
}

static size_t block_state_size(const void *self)
{
    const ffi_block *b = self;
    return sizeof(double) * (size_t)(b->n_state + b->n_columns);
}
static void *block_state(void *self) { return ((ffi_block *)self)->state; }

static void block_destroy(void *self)
{
    ffi_block *b = self;
    if (!b) return;
    free(b->state); /* the values too */
    free(b->names);
    free(b);
}

/* ---- simulations ---- */

struct cdpr_ffi_sim {
    const cdpr_ffi_scenario *scenario;
    cdpr_scenario_world world;
    cdpr_summary *summary;
    double *row;
    int n_cols;
    int status;           /* 0 running, 1 complete, -1 failed */
    char message[512];
    int stop;             /* a caller's block asked to stop (its number + 1) */
    double stop_t;
    double wall_time;     /* s, spent computing rows */
    int n_blocks;
    ffi_block **blocks;   /* the caller's blocks (owned by the engine) */
    int n_pre;            /* the pre-flight check's findings (cdpr_sim_preflight), as `cdpr run` has them */
    long pre_dropped;
    cdpr_warning pre[CDPR_SIM_MAX_WARNINGS];
};

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The statistics `cdpr run` keeps (cli/runner.c): every error column, and the estimator's error. */
static int start_summary(cdpr_ffi_sim *s)
{
    const char *const *names;
    cdpr_summary_destroy(s->summary);
    s->n_cols = cdpr_sim_columns(s->world.sim, &names);
    s->summary = cdpr_summary_create(s->n_cols, names);
    if (!s->summary) return -1;
    cdpr_summary_track_difference(s->summary, "ez_est_error", "ez_est", "ez");
    s->status = 0;
    s->message[0] = 0;
    s->stop = 0;
    s->wall_time = 0.0;
    return 0;
}

static ffi_block *make_block(cdpr_ffi_sim *s, int k, const int *spec, const char *const *names, int *name_at,
                             cdpr_ffi_block_fn fn, void *user)
{
    ffi_block *b = calloc(1, sizeof *b);
    if (!b) return NULL;
    b->ops.name = "caller's block";
    b->ops.stage = (cdpr_block_stage)spec[0];
    b->ops.closes_loop = spec[1] != 0;
    b->ops.start = block_start;
    b->ops.sample = block_sample;
    b->ops.columns = block_columns;
    b->ops.record = block_record;
    b->ops.state_size = block_state_size;
    b->ops.state = block_state;
    b->ops.destroy = block_destroy;
    b->fn = fn;
    b->user = user;
    b->index = k;
    b->stop = &s->stop;
    b->stop_t = &s->stop_t;
    b->n_state = spec[2] > 0 ? spec[2] : 0;
    b->n_columns = spec[3] > 0 ? spec[3] : 0;
    /* the state and then the column values in one region: both are saved and restored with the run, so that the
     * row after a restore records the values of the restored sample */
    b->state = calloc((size_t)(b->n_state + b->n_columns) + 1, sizeof(double));
    b->values = b->state ? b->state + b->n_state : NULL;
    b->names = calloc((size_t)b->n_columns + 1, sizeof *b->names);
    if (!b->state || !b->names) {
        block_destroy(b);
        return NULL;
    }
    for (int c = 0; c < b->n_columns; ++c) snprintf(b->names[c], sizeof b->names[c], "%s", names[(*name_at)++]);
    return b;
}

cdpr_ffi_sim *cdpr_ffi_sim_create(const cdpr_ffi_scenario *sc, int n_blocks, const int *spec,
                                  const char *const *column_names, cdpr_ffi_block_fn fn, void *user, char **messages)
{
    text t = {NULL, 0, 0};
    if (messages) *messages = NULL;
    cdpr_ffi_sim *s = calloc(1, sizeof *s);
    cdpr_block *blocks = calloc((size_t)n_blocks + 1, sizeof *blocks);
    if (s) s->blocks = calloc((size_t)n_blocks + 1, sizeof *s->blocks);
    int ok = s && blocks && s->blocks, name_at = 0;
    for (int k = 0; ok && k < n_blocks; ++k) {
        for (int c = 0; c < spec[4 * k + 3]; ++c) {
            const char *nm = column_names[name_at + c];
            if (!nm || !nm[0] || strlen(nm) >= CDPR_COLUMN_NAME_MAX || strchr(nm, ',')) {
                text_add(&t, "block %d: column name '%s': 1 to %d characters, no comma\n", k + 1, nm ? nm : "",
                         CDPR_COLUMN_NAME_MAX - 1);
                ok = 0;
            }
        }
        if (spec[4 * k] < CDPR_STAGE_SENSE || spec[4 * k] > CDPR_STAGE_OBSERVE) {
            text_add(&t, "block %d: unknown stage %d\n", k + 1, spec[4 * k]);
            ok = 0;
        }
        if (!ok) break;
        s->blocks[k] = make_block(s, k, spec + 4 * k, column_names, &name_at, fn, user);
        if (!s->blocks[k]) ok = 0;
        else blocks[k] = (cdpr_block){&s->blocks[k]->ops, s->blocks[k]};
    }
    if (!ok) {
        for (int k = 0; s && s->blocks && k < n_blocks; ++k) block_destroy(s->blocks[k]);
        if (t.len == 0) text_add(&t, "out of memory\n");
        hand_over(&t, messages);
        free(blocks);
        if (s) free(s->blocks);
        free(s);
        return NULL;
    }
    s->scenario = sc;
    s->n_blocks = n_blocks;
    cdpr_status st = cdpr_scenario_setup_with(&sc->sc, 1, n_blocks, blocks, &s->world, collect_diag, &t);
    free(blocks);
    if (st == CDPR_OK) {
        s->row = malloc(sizeof(double) * (size_t)cdpr_sim_columns(s->world.sim, NULL) + 1);
        int n = s->row ? cdpr_sim_preflight(s->world.sim, s->pre, CDPR_SIM_MAX_WARNINGS, &s->pre_dropped) : -1;
        s->n_pre = n > 0 ? n : 0;
        if (!s->row || n < 0 || start_summary(s) != 0) {
            text_add(&t, "out of memory\n");
            st = CDPR_ERR_NOMEM;
        }
    }
    if (st != CDPR_OK) {
        if (t.len == 0) text_add(&t, "%s: %s\n", sc->sc.source, cdpr_status_string(st));
        hand_over(&t, messages);
        cdpr_ffi_sim_free(s);
        return NULL;
    }
    free(t.buf);
    return s;
}

void cdpr_ffi_sim_free(cdpr_ffi_sim *s)
{
    if (!s) return;
    cdpr_summary_destroy(s->summary);
    cdpr_scenario_world_free(&s->world); /* destroys the caller's blocks too */
    free(s->blocks);
    free(s->row);
    free(s);
}

cdpr_sim *cdpr_ffi_sim_engine(cdpr_ffi_sim *s) { return s->world.sim; }
int cdpr_ffi_sim_n_columns(const cdpr_ffi_sim *s) { return s->n_cols; }

const char *cdpr_ffi_sim_column(const cdpr_ffi_sim *s, int k)
{
    const char *const *names;
    int n = cdpr_sim_columns(s->world.sim, &names);
    return k >= 0 && k < n ? names[k] : NULL;
}

long cdpr_ffi_sim_rows(cdpr_ffi_sim *s, double *out, long ld, long first, long max)
{
    long r = 0;
    double t0 = now();
    while (s->status == 0 && r < max) {
        cdpr_status st = cdpr_sim_next_row(s->world.sim, s->row);
        if (st == CDPR_ERR_RANGE) {
            s->status = 1;
            break;
        }
        if (st != CDPR_OK) {
            s->status = -1;
            snprintf(s->message, sizeof s->message, "%s", cdpr_sim_error(s->world.sim));
            break;
        }
        if (s->stop) {
            s->status = -1;
            snprintf(s->message, sizeof s->message, "t = %.6g s: block %d stopped the run", s->stop_t, s->stop);
            break;
        }
        cdpr_summary_add(s->summary, s->row);
        if (out)
            for (int c = 0; c < s->n_cols; ++c) out[(long)c * ld + first + r] = s->row[c];
        ++r;
    }
    s->wall_time += now() - t0;
    return r;
}

int cdpr_ffi_sim_status(const cdpr_ffi_sim *s) { return s->status; }
const char *cdpr_ffi_sim_message(const cdpr_ffi_sim *s) { return s->message; }

char *cdpr_ffi_sim_summary_json(const cdpr_ffi_sim *s)
{
    cdpr_run_info info;
    memset(&info, 0, sizeof info);
    info.scenario = s->scenario->sc.source;
    info.status = s->status == 1 ? "complete" : (s->status < 0 ? "failed" : "interrupted");
    /* the run's warnings, as `cdpr run` writes them (cli/runner.c; docs/summary.md) */
    int nw = cdpr_sim_warning_count(s->world.sim);
    cdpr_warning *warnings = malloc(sizeof *warnings * (size_t)(s->n_pre + nw + 1));
    if (!warnings) return NULL;
    for (int k = 0; k < s->n_pre; ++k) warnings[k] = s->pre[k];
    for (int k = 0; k < nw; ++k) warnings[s->n_pre + k] = *cdpr_sim_warning(s->world.sim, k);
    nw += s->n_pre;
    info.n_warnings = nw;
    info.warnings = warnings;
    info.warnings_dropped = cdpr_sim_warnings_dropped(s->world.sim) + s->pre_dropped;
    if (s->status == 1 && (nw > 0 || info.warnings_dropped > 0)) info.status = "complete_with_warnings";
    if (!cdpr_sim_signals_const(s->world.sim)->has_estimate) cdpr_summary_invalidate(s->summary, "ez_est_error");
    info.message = s->message;
    info.duration = cdpr_sim_duration(s->world.sim);
    info.stats = cdpr_sim_get_stats(s->world.sim);
    info.method = cdpr_method_name(cdpr_sim_method(s->world.sim));
    info.wall_time = s->wall_time;
    const char *extra_names[] = {"estimator_sensitivity_mm_per_N"};
    double extra_values[] = {1e3 * cdpr_sim_estimator_sensitivity(s->world.sim)};
    info.n_extra = 1;
    info.extra_names = extra_names;
    info.extra_values = extra_values;
    char *buf = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&buf, &size);
    if (!f) {
        free(warnings);
        return NULL;
    }
    int bad = cdpr_summary_write_json(s->summary, &info, f) != 0;
    free(warnings);
    if (fclose(f) != 0 || bad) {
        free(buf);
        return NULL;
    }
    return buf;
}

cdpr_status cdpr_ffi_sim_reset(cdpr_ffi_sim *s)
{
    cdpr_status st = cdpr_sim_reset(s->world.sim);
    if (st == CDPR_OK && start_summary(s) != 0) st = CDPR_ERR_NOMEM;
    return st;
}

cdpr_status cdpr_ffi_sim_restore(cdpr_ffi_sim *s, const void *buf, size_t size)
{
    cdpr_status st = cdpr_sim_restore(s->world.sim, buf, size);
    if (st == CDPR_OK && start_summary(s) != 0) st = CDPR_ERR_NOMEM;
    return st;
}

double *cdpr_ffi_view(cdpr_sim *sim, const char *name, int *n)
{
    const cdpr_plant_work *w = cdpr_sim_plant(sim);
    cdpr_signals *sig = cdpr_sim_signals(sim);
    int nc = cdpr_sim_model(sim)->n_cables, nt = cdpr_sim_model(sim)->n_towers;
    struct {
        const char *name;
        const double *p;
        int n;
    } views[] = {
        {"state", cdpr_sim_state(sim), CDPR_NY},
        {"tension", w->tension, nc},
        {"length", w->length, nc},
        {"length_rate", w->length_rate, nc},
        {"stretch", w->stretch, nc},
        {"elongation", w->elongation, nc},
        {"tower_tip", (const double *)w->tower_tip, 3 * nt},
        {"rest_length", cdpr_sim_rest_lengths(sim), nc},
        {"correction", sig->correction, nc},
        {"ez", &sig->ez, 1},
        {"dz_b", sig->dz_b, nc},
        {"estimate.ez", &sig->estimate.ez, 1},
        {"estimate.dz_b", sig->estimate.dz_b, nc},
        {"estimate.lstar", sig->estimate.lstar, nc},
        {"readings.tension", sig->readings.tension, nc},
        {"readings.rise", sig->readings.rise, nc},
        {"readings.rpy", sig->readings.rpy, 3},
    };
    for (size_t k = 0; k < sizeof views / sizeof views[0]; ++k)
        if (strcmp(name, views[k].name) == 0) {
            if (n) *n = views[k].n;
            return (double *)views[k].p; /* read-only except "correction": the binding marks them so */
        }
    if (n) *n = 0;
    return NULL;
}

int *cdpr_ffi_int_view(cdpr_sim *sim, const char *name)
{
    cdpr_signals *sig = cdpr_sim_signals(sim);
    if (strcmp(name, "valid") == 0) return &sig->valid;
    if (strcmp(name, "has_estimate") == 0) return &sig->has_estimate;
    if (strcmp(name, "has_readings") == 0) return &sig->has_readings;
    if (strcmp(name, "estimate.valid") == 0) return &sig->estimate.valid;
    return NULL;
}

void cdpr_ffi_sim_pose(const cdpr_ffi_sim *s, double pose[6]) { pose_out(cdpr_sim_pose(s->world.sim), pose); }

void cdpr_ffi_sim_stats(const cdpr_ffi_sim *s, double out[8])
{
    cdpr_sim_stats st = cdpr_sim_get_stats(s->world.sim);
    double v[8] = {st.t, (double)st.steps, (double)st.rhs_evals, (double)st.error_test_fails, (double)st.resets,
                   (double)st.samples, (double)st.tower_failures, st.init_residual};
    memcpy(out, v, sizeof v);
}

double *cdpr_ffi_block_state(cdpr_ffi_sim *s, int k) { return k >= 0 && k < s->n_blocks ? s->blocks[k]->state : NULL; }
double *cdpr_ffi_block_values(cdpr_ffi_sim *s, int k) { return k >= 0 && k < s->n_blocks ? s->blocks[k]->values : NULL; }

size_t cdpr_ffi_sizeof(const char *type)
{
    struct {
        const char *name;
        size_t size;
    } types[] = {
        {"cdpr_vec3", sizeof(cdpr_vec3)},
        {"cdpr_pose", sizeof(cdpr_pose)},
        {"cdpr_fk_result", sizeof(cdpr_fk_result)},
        {"cdpr_fk_elastic_result", sizeof(cdpr_fk_elastic_result)},
        {"cdpr_td_result", sizeof(cdpr_td_result)},
        {"cdpr_distribution_def", sizeof(cdpr_distribution_def)},
        {"cdpr_linearisation", sizeof(cdpr_linearisation)},
        {"cdpr_linearise_def", sizeof(cdpr_linearise_def)},
        {"cdpr_mode", sizeof(cdpr_mode)},
        {"cdpr_warning", sizeof(cdpr_warning)},
        {"cdpr_ws_point", sizeof(cdpr_ws_point)},
        {"cdpr_workspace_def", sizeof(cdpr_workspace_def)},
    };
    for (size_t k = 0; k < sizeof types / sizeof types[0]; ++k)
        if (strcmp(type, types[k].name) == 0) return types[k].size;
    return 0;
}

/* test_engine.c — the engine as a library user drives it: the run state saved, restored, forked and
 * reset; the step a caller drives; the plant at the current state; blocks of the caller's own in the
 * loop, in stage order; no allocation inside a step.
 *
 * The scenario is the paper's final configuration (closed loop at 1 kHz, wind pulsations, realistic
 * sensor noise, the damper), 6 s at 50 rows per second: every random stream and every block's memory
 * is exercised, so a restore that forgot anything shows up as a different byte.
 */
#include <stdlib.h>
#include <string.h>

#include "cdpr/block.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr_test.h"

/* ---- allocation counter: this program's malloc family forwards to glibc's and counts ---- */
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define COUNT_ALLOCATIONS 1
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
static long allocations;
void *malloc(size_t n);
void *calloc(size_t n, size_t m);
void *realloc(void *p, size_t n);
void *malloc(size_t n) { ++allocations; return __libc_malloc(n); }
void *calloc(size_t n, size_t m) { ++allocations; return __libc_calloc(n, m); }
void *realloc(void *p, size_t n) { ++allocations; return __libc_realloc(p, n); }
#endif

static void diag(void *u, const char *file, int line, int col, const char *path, const char *msg)
{
    (void)u;
    print_error("%s:%d:%d: %s: %s\n", file, line, col, path, msg);
}

static void issue(void *u, const char *path, const char *msg)
{
    (void)u;
    print_error("%s: %s\n", path, msg);
}

typedef struct world {
    cdpr_scenario sc;
    cdpr_model *model;
    cdpr_trajectory *traj;
} world;

static void world_load(world *w, const char *const *extra, int n_extra)
{
    const char *sets[16] = {"simulation.duration=6", "output.rate=50"};
    int n = 2;
    for (int k = 0; k < n_extra; ++k) sets[n++] = extra[k];
    const char *yaml = cdpr_paper_scenario_yaml();
    assert_int_equal(cdpr_scenario_load_string("paper", yaml, strlen(yaml), sets, n, &w->sc, diag, NULL), CDPR_OK);
    char err[256];
    assert_int_equal(cdpr_model_create(&w->sc.robot, &w->model, err, sizeof err), CDPR_OK);
    assert_int_equal(cdpr_trajectory_create(&w->sc.trajectory, &w->traj, err, sizeof err), CDPR_OK);
}

static void world_free(world *w)
{
    cdpr_trajectory_destroy(w->traj);
    cdpr_model_destroy(w->model);
    cdpr_scenario_free(&w->sc);
}

static cdpr_sim *make_sim(world *w, const cdpr_block *blocks, int n_blocks)
{
    cdpr_sim_modules mods = cdpr_scenario_modules(&w->sc);
    mods.blocks = blocks;
    mods.n_blocks = n_blocks;
    cdpr_sim *s = NULL;
    assert_int_equal(cdpr_sim_create_with(w->model, w->traj, &w->sc.simulation, &w->sc.output, &mods, &s, issue, NULL),
                     CDPR_OK);
    return s;
}

/* Every row of a run from its current row on, into rows (row-major); returns their number. */
static long run_rows(cdpr_sim *s, double *rows, int nc)
{
    long k = 0;
    cdpr_status st;
    while ((st = cdpr_sim_next_row(s, rows + k * nc)) == CDPR_OK) ++k;
    assert_int_equal(st, CDPR_ERR_RANGE);
    return k;
}

/* ---- save, restore, fork, reset ---- */

static void test_save_restore_continues_bit_for_bit(void **state)
{
    (void)state;
    world w;
    world_load(&w, NULL, 0);
    cdpr_sim *a = make_sim(&w, NULL, 0);
    int nc = cdpr_sim_columns(a, NULL);
    long nr = cdpr_sim_row_count(a);
    double *ref = malloc(sizeof(double) * (size_t)(nr * nc)), *got = malloc(sizeof(double) * (size_t)(nr * nc));
    assert_int_equal(run_rows(a, ref, nc), nr);

    /* b runs half-way, saves; then runs on; c, built apart, restores b's save and runs the rest */
    cdpr_sim *b = make_sim(&w, NULL, 0);
    long half = nr / 2;
    for (long k = 0; k < half; ++k) assert_int_equal(cdpr_sim_next_row(b, got + k * nc), CDPR_OK);
    size_t size = cdpr_sim_state_size(b);
    assert_true(size > 0);
    unsigned char *buf = malloc(size);
    assert_int_equal(cdpr_sim_save(b, buf, size), CDPR_OK);
    assert_int_equal(cdpr_sim_save(b, buf, size - 1), CDPR_ERR_RANGE);
    assert_int_equal(run_rows(b, got + half * nc, nc), nr - half);
    assert_memory_equal(got, ref, sizeof(double) * (size_t)(nr * nc));
    cdpr_sim *c = make_sim(&w, NULL, 0);
    assert_int_equal(cdpr_sim_restore(c, buf, size), CDPR_OK);
    memset(got, 0, sizeof(double) * (size_t)(nr * nc));
    assert_int_equal(run_rows(c, got + half * nc, nc), nr - half);
    assert_memory_equal(got + half * nc, ref + half * nc, sizeof(double) * (size_t)((nr - half) * nc));
    /* the counters continue too */
    cdpr_sim_stats sa = cdpr_sim_get_stats(a), sc = cdpr_sim_get_stats(c);
    assert_int_equal(sa.steps, sc.steps);
    assert_int_equal(sa.rhs_evals, sc.rhs_evals);
    assert_int_equal(sa.samples, sc.samples);
    assert_int_equal(sa.resets, sc.resets);

    /* reset: the finished run goes back to its start and runs the same bytes again */
    assert_int_equal(cdpr_sim_reset(a), CDPR_OK);
    assert_near(cdpr_sim_time(a), 0.0, 0.0);
    assert_int_equal(run_rows(a, got, nc), nr);
    assert_memory_equal(got, ref, sizeof(double) * (size_t)(nr * nc));
    /* a buffer from another kind of simulation is refused */
    world w2;
    world_load(&w2, (const char *const[]){"control.enabled=false"}, 1);
    cdpr_sim *d = make_sim(&w2, NULL, 0);
    assert_int_equal(cdpr_sim_restore(d, buf, size), CDPR_ERR_INPUT);
    buf[0] ^= 1;
    assert_int_equal(cdpr_sim_restore(c, buf, size), CDPR_ERR_INPUT);
    print_message("state %zu bytes; restored half-way and reset runs equal the uninterrupted %ld rows x %d columns bit for bit\n",
                  size, nr, nc);
    cdpr_sim_destroy(a);
    cdpr_sim_destroy(b);
    cdpr_sim_destroy(c);
    cdpr_sim_destroy(d);
    world_free(&w2);
    free(buf);
    free(ref);
    free(got);
    world_free(&w);
}

/* ---- the step a caller drives ---- */

static void test_step_and_plant(void **state)
{
    (void)state;
    world w;
    world_load(&w, NULL, 0);
    cdpr_sim *s = make_sim(&w, NULL, 0);
    double fs = w.sc.simulation.sample_rate;
    for (int k = 1; k <= 250; ++k) {
        assert_int_equal(cdpr_sim_step(s), CDPR_OK);
        assert_near(cdpr_sim_time(s), k / fs, 1e-12);
    }
    /* the plant at the current state without recomputation: equal to a fresh evaluation */
    const cdpr_model *m = cdpr_sim_model(s);
    cdpr_plant_work *w2 = cdpr_plant_work_create(m);
    cdpr_plant_inputs in;
    cdpr_sim_external_load(s, cdpr_sim_time(s), cdpr_sim_state(s), &in);
    in.rest_length = cdpr_sim_rest_lengths(s);
    in.rest_length_rate = NULL;
    assert_int_equal(cdpr_plant_forces(m, w2, &in, cdpr_sim_state(s)), 0);
    const cdpr_plant_work *p = cdpr_sim_plant(s);
    for (int i = 0; i < m->n_cables; ++i) assert_near(p->tension[i], w2->tension[i], 1e-6 * fabs(w2->tension[i]) + 1e-9);
    assert_true(p->tension[0] > 100.0);
    /* rows continue from there: the next row is the first one not before the current time (0.26 s) */
    int nc = cdpr_sim_columns(s, NULL);
    double *row = malloc(sizeof(double) * (size_t)nc);
    assert_int_equal(cdpr_sim_next_row(s, row), CDPR_OK);
    assert_near(row[0], 0.26, 1e-12);
    /* advance_to lands on a time; out of range is refused */
    assert_int_equal(cdpr_sim_advance_to(s, 1.2345), CDPR_OK);
    assert_near(cdpr_sim_time(s), 1.2345, 0.0);
    assert_int_equal(cdpr_sim_advance_to(s, 1.0), CDPR_ERR_RANGE);
    assert_int_equal(cdpr_sim_advance_to(s, 7.0), CDPR_ERR_RANGE);
    /* a disturbance written into the state: a 2 mm lift shows in the next row */
    double y[CDPR_NY];
    memcpy(y, cdpr_sim_state(s), sizeof y);
    double z_before = cdpr_sim_pose(s).p.z;
    y[2] += 0.002;
    assert_int_equal(cdpr_sim_set_state(s, y), CDPR_OK);
    assert_near(cdpr_sim_pose(s).p.z - z_before, 0.002, 1e-12);
    y[0] = NAN;
    assert_int_equal(cdpr_sim_set_state(s, y), CDPR_ERR_INPUT);
    cdpr_plant_work_destroy(w2);
    free(row);
    cdpr_sim_destroy(s);
    world_free(&w);
}

/* A caller that writes the corrections between two calls changes an input as a controller would: the
 * integrator restarts there (its carried stage and, with free steps, the step it took past the current time
 * were computed with the old ones). Reference: the same change followed by an explicit restart
 * (cdpr_sim_set_state with the current state). */
static void run_with_correction(world *w, int explicit_restart, double dl, double *y_end, cdpr_sim_stats *st)
{
    cdpr_sim *s = make_sim(w, NULL, 0);
    assert_int_equal(cdpr_sim_advance_to(s, 1.0), CDPR_OK);
    cdpr_sim_signals(s)->correction[0] += dl;
    if (explicit_restart) {
        double y[CDPR_NY];
        memcpy(y, cdpr_sim_state(s), sizeof y);
        assert_int_equal(cdpr_sim_set_state(s, y), CDPR_OK);
    }
    assert_int_equal(cdpr_sim_advance_to(s, 3.0), CDPR_OK);
    memcpy(y_end, cdpr_sim_state(s), sizeof(double) * CDPR_NY);
    *st = cdpr_sim_get_stats(s);
    cdpr_sim_destroy(s);
}

static void test_caller_corrections_restart(void **state)
{
    (void)state;
    const char *const sets[][2] = {{"control.enabled=false", "simulation.method=dp45"},
                                   {"control.enabled=false", "simulation.method=rk43"}};
    for (int c = 0; c < 2; ++c) {
        world w;
        world_load(&w, sets[c], 2);
        double ya[CDPR_NY], yb[CDPR_NY], y0[CDPR_NY];
        cdpr_sim_stats sa, sb, s0;
        run_with_correction(&w, 1, 0.005, ya, &sa);
        run_with_correction(&w, 0, 0.005, yb, &sb);
        run_with_correction(&w, 0, 0.0, y0, &s0);
        assert_memory_equal(ya, yb, sizeof ya);
        assert_int_equal(sa.resets, sb.resets);       /* one restart, not two */
        assert_int_equal(sb.resets, s0.resets + 1);
        /* and the correction acts: cable 1 (upper) 5 mm longer lets the platform down */
        assert_true(y0[2] - yb[2] > 1e-4);
        print_message("%s: a correction set between calls restarts the integrator (%ld restarts; z %.3f mm lower)\n",
                      sets[c][1], sb.resets, 1e3 * (y0[2] - yb[2]));
        world_free(&w);
    }
}

/* ---- blocks of the caller's own ---- */

typedef struct probe {
    int order[8];      /* stage of each sample call seen, for the first samples */
    int n_calls;
    long samples;
    double last_ez;    /* the estimate the probe saw at its last sample */
    int *log;          /* shared call log: the order across probes */
    int *n_log;
    int id;
} probe;

static void probe_sample(void *self, cdpr_sim *sim, double t)
{
    (void)t;
    probe *p = self;
    p->samples++;
    if (*p->n_log < 64) p->log[(*p->n_log)++] = p->id;
    p->last_ez = cdpr_sim_signals(sim)->estimate.ez;
}

static int probe_columns(const void *self, const cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX])
{
    (void)sim;
    const probe *p = self;
    if (names) snprintf(names[0], CDPR_COLUMN_NAME_MAX, "probe%d_ez", p->id);
    return 1;
}

static void probe_record(void *self, const cdpr_sim *sim, double t, double *row)
{
    (void)sim;
    (void)t;
    row[0] = ((probe *)self)->last_ez;
}

static size_t probe_state_size(const void *self) { (void)self; return sizeof(long); }
static void *probe_state(void *self) { return &((probe *)self)->samples; }

static const cdpr_block_ops probe_observe = {.name = "probe", .stage = CDPR_STAGE_OBSERVE, .sample = probe_sample,
                                             .columns = probe_columns, .record = probe_record,
                                             .state_size = probe_state_size, .state = probe_state};
static const cdpr_block_ops probe_sense = {.name = "early probe", .stage = CDPR_STAGE_SENSE, .sample = probe_sample,
                                           .columns = probe_columns, .record = probe_record};

/* The built-in estimator's output reaches a caller's OBSERVE block in the same sample (ez_est column ==
 * probe column), while a SENSE block registered after it is still called before it (stage order). */
static void test_user_blocks_in_stage_order(void **state)
{
    (void)state;
    world w;
    world_load(&w, NULL, 0);
    int log[64], n_log = 0;
    probe late = {.id = 1, .log = log, .n_log = &n_log}, early = {.id = 2, .log = log, .n_log = &n_log};
    cdpr_block blocks[2] = {{&probe_observe, &late}, {&probe_sense, &early}};
    cdpr_sim *s = make_sim(&w, blocks, 2);
    const char *const *names;
    int nc = cdpr_sim_columns(s, &names);
    assert_string_equal(names[nc - 2], "probe1_ez");
    assert_string_equal(names[nc - 1], "probe2_ez");
    int c_est = -1;
    for (int k = 0; k < nc; ++k)
        if (strcmp(names[k], "ez_est") == 0) c_est = k;
    assert_true(c_est > 0);
    double *row = malloc(sizeof(double) * (size_t)nc);
    double worst = 0.0, moved = 0.0;
    while (cdpr_sim_next_row(s, row) == CDPR_OK) {
        worst = fmax(worst, fabs(row[nc - 2] - row[c_est]));
        moved = fmax(moved, fabs(row[c_est]));
    }
    assert_true(moved > 1e-4);
    assert_near(worst, 0.0, 0.0);
    /* early (SENSE) then late (OBSERVE) at every sample, although given in the other order */
    assert_true(n_log >= 8);
    for (int k = 0; k < n_log; ++k) assert_int_equal(log[k], k % 2 == 0 ? 2 : 1);
    /* sampled at the sample rate: the loop is closed by the built-in controller */
    assert_int_equal(late.samples, cdpr_sim_get_stats(s).samples + 1);
    print_message("caller's blocks: %ld samples each, OBSERVE block saw the estimate of its own sample (max diff %.3g m)\n",
                  late.samples, worst);
    free(row);
    cdpr_sim_destroy(s);
    world_free(&w);
}

/* ---- warnings ---- */

static void warner_sample(void *self, cdpr_sim *sim, double t)
{
    (void)self;
    if (t >= 1.0) cdpr_sim_warn(sim, "test_late", 2, 0, t, "sampled after %.1f s", 1.0);
    if (t >= 2.0 && t < 2.5) cdpr_sim_warn(sim, "test_window", 0, 3, -t, "inside the window");
}

static const cdpr_block_ops warner_ops = {.name = "warner", .stage = CDPR_STAGE_OBSERVE, .sample = warner_sample};

/* Identical reports become one entry with its count, first and last time and the most extreme value;
 * warnings are part of the saved state. */
static void test_warnings_collected(void **state)
{
    (void)state;
    world w;
    world_load(&w, NULL, 0);
    cdpr_block b = {&warner_ops, NULL};
    cdpr_sim *s = make_sim(&w, &b, 1);
    assert_int_equal(cdpr_sim_advance_to(s, 3.0), CDPR_OK);
    assert_int_equal(cdpr_sim_warning_count(s), 2);
    const cdpr_warning *a = cdpr_sim_warning(s, 0), *c = cdpr_sim_warning(s, 1);
    assert_string_equal(a->code, "test_late");
    assert_int_equal(a->cable, 2);
    assert_int_equal(a->count, 2001); /* samples at 1.000, 1.001, ..., 3.000 s */
    assert_near(a->first_t, 1.0, 1e-12);
    assert_near(a->last_t, 3.0, 1e-12);
    assert_near(a->extreme, 3.0, 1e-12);
    assert_string_equal(a->message, "sampled after 1.0 s");
    assert_int_equal(c->tower, 3);
    assert_int_equal(c->count, 500);
    assert_near(c->extreme, -2.499, 1e-9);
    assert_null(cdpr_sim_warning(s, 2));
    size_t size = cdpr_sim_state_size(s);
    unsigned char *buf = malloc(size);
    assert_int_equal(cdpr_sim_save(s, buf, size), CDPR_OK);
    assert_int_equal(cdpr_sim_reset(s), CDPR_OK);
    assert_int_equal(cdpr_sim_warning_count(s), 0);
    assert_int_equal(cdpr_sim_restore(s, buf, size), CDPR_OK);
    assert_int_equal(cdpr_sim_warning(s, 0)->count, 2001);
    free(buf);
    cdpr_sim_destroy(s);
    world_free(&w);
}

/* ---- a nominal model apart from the plant's ---- */

/* The blocks may believe another robot than the plant integrates (model error): with the nominal model
 * equal to the plant's the run is unchanged to the bit; with towers believed 5 % stiffer the estimate
 * changes and nothing else of the open-loop plant does. */
static void test_nominal_model(void **state)
{
    (void)state;
    const char *open[] = {"control.enabled=false", "wind.enabled=false"};
    world w;
    world_load(&w, open, 2);
    cdpr_sim *ref = make_sim(&w, NULL, 0);
    int nc = cdpr_sim_columns(ref, NULL);
    long nr = cdpr_sim_row_count(ref);
    double *a = malloc(sizeof(double) * (size_t)(nr * nc)), *b = malloc(sizeof(double) * (size_t)(nr * nc));
    run_rows(ref, a, nc);
    /* the same robot, built again, as the nominal model */
    cdpr_model *same = NULL, *stiffer = NULL;
    char err[256];
    assert_int_equal(cdpr_model_create(&w.sc.robot, &same, err, sizeof err), CDPR_OK);
    cdpr_sim_modules mods = cdpr_scenario_modules(&w.sc);
    mods.nominal = same;
    cdpr_sim *s = NULL;
    assert_int_equal(cdpr_sim_create_with(w.model, w.traj, &w.sc.simulation, &w.sc.output, &mods, &s, issue, NULL), CDPR_OK);
    run_rows(s, b, nc);
    assert_memory_equal(a, b, sizeof(double) * (size_t)(nr * nc));
    cdpr_sim_destroy(s);
    /* towers believed 5 % stiffer: ez_est moves, the plant's columns do not */
    cdpr_robot_def def = w.sc.robot;
    cdpr_tower_def towers[16];
    for (int j = 0; j < def.n_towers; ++j) {
        towers[j] = def.towers[j];
        towers[j].E *= 1.05;
    }
    def.towers = towers;
    assert_int_equal(cdpr_model_create(&def, &stiffer, err, sizeof err), CDPR_OK);
    mods.nominal = stiffer;
    assert_int_equal(cdpr_sim_create_with(w.model, w.traj, &w.sc.simulation, &w.sc.output, &mods, &s, issue, NULL), CDPR_OK);
    run_rows(s, b, nc);
    const char *const *names;
    cdpr_sim_columns(s, &names);
    double d_est = 0.0, d_z = 0.0;
    for (int c = 0; c < nc; ++c)
        for (long k = 0; k < nr; ++k) {
            double d = fabs(a[k * nc + c] - b[k * nc + c]);
            if (strcmp(names[c], "ez_est") == 0) d_est = fmax(d_est, d);
            else if (strcmp(names[c], "z") == 0) d_z = fmax(d_z, d);
        }
    assert_true(d_est > 1e-4); /* dh/dl* ~ 1300: a 5 % compliance error is millimetres of estimate */
    assert_near(d_z, 0.0, 0.0);
    print_message("nominal model: towers believed 5 %% stiffer move ez_est by up to %.3g m, the plant not at all\n", d_est);
    cdpr_sim_destroy(s);
    cdpr_sim_destroy(ref);
    cdpr_model_destroy(same);
    cdpr_model_destroy(stiffer);
    free(a);
    free(b);
    world_free(&w);
}

/* ---- no allocation inside a step ---- */

static void test_no_allocation_in_steps(void **state)
{
    (void)state;
#ifdef COUNT_ALLOCATIONS
    world w;
    world_load(&w, NULL, 0);
    long at_start = allocations;
    cdpr_sim *s = make_sim(&w, NULL, 0);
    assert_true(allocations > at_start); /* the counter sees the library's allocations */
    int nc = cdpr_sim_columns(s, NULL);
    double *row = malloc(sizeof(double) * (size_t)nc);
    size_t size = cdpr_sim_state_size(s);
    unsigned char *buf = malloc(size);
    long before = allocations;
    for (int k = 0; k < 100; ++k) assert_int_equal(cdpr_sim_next_row(s, row), CDPR_OK);
    for (int k = 0; k < 100; ++k) assert_int_equal(cdpr_sim_step(s), CDPR_OK);
    assert_int_equal(cdpr_sim_save(s, buf, size), CDPR_OK);
    assert_int_equal(cdpr_sim_restore(s, buf, size), CDPR_OK);
    assert_int_equal(cdpr_sim_reset(s), CDPR_OK);
    long during = allocations - before;
    print_message("allocations during 100 rows, 100 steps, a save, a restore and a reset: %ld\n", during);
    assert_int_equal(during, 0);
    free(buf);
    free(row);
    cdpr_sim_destroy(s);
    world_free(&w);
#else
    print_message("skipped under a sanitizer (it owns the allocator)\n");
#endif
}

/* A library caller's invalid controller is reported at the scenario's key, not at the controller's own name
 * (control.controller.sync is no key). */
typedef struct seen_paths {
    char path[4][96];
    int n;
} seen_paths;

static void record_path(void *u, const char *path, const char *msg)
{
    (void)msg;
    seen_paths *p = u;
    if (p->n < 4) snprintf(p->path[p->n++], sizeof p->path[0], "%s", path);
}

static void test_controller_error_paths(void **state)
{
    (void)state;
    world w;
    world_load(&w, NULL, 0);
    cdpr_sim_modules mods = cdpr_scenario_modules(&w.sc);
    cdpr_controller_def cd = *mods.controller;
    cd.sync.out_min = 1.0; /* above out_max: no PID */
    cd.sync.out_max = 0.0;
    mods.controller = &cd;
    cdpr_sim *s = NULL;
    seen_paths seen = {0};
    assert_int_not_equal(cdpr_sim_create_with(w.model, w.traj, &w.sc.simulation, &w.sc.output, &mods, &s, record_path, &seen),
                         CDPR_OK);
    assert_null(s);
    assert_int_equal(seen.n, 1);
    assert_string_equal(seen.path[0], "control.vertical_pid");
    cd = *cdpr_scenario_modules(&w.sc).controller;
    cd.separate.d_filter_tau = -1.0;
    seen.n = 0;
    assert_int_not_equal(cdpr_sim_create_with(w.model, w.traj, &w.sc.simulation, &w.sc.output, &mods, &s, record_path, &seen),
                         CDPR_OK);
    assert_int_equal(seen.n, 1);
    assert_string_equal(seen.path[0], "control.attitude_pid");
    world_free(&w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_save_restore_continues_bit_for_bit),
        cmocka_unit_test(test_step_and_plant),
        cmocka_unit_test(test_caller_corrections_restart),
        cmocka_unit_test(test_user_blocks_in_stage_order),
        cmocka_unit_test(test_warnings_collected),
        cmocka_unit_test(test_nominal_model),
        cmocka_unit_test(test_no_allocation_in_steps),
        cmocka_unit_test(test_controller_error_paths),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

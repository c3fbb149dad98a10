/* bench_sag.c — cost of the sagging cable (issue 14, item 1: "cost <= 3x today's right-hand side with sag on").
 * A program, not a test: it prints figures. Usage: bench_sag [repeats]; `bench_sag rhs N none|irvine` only
 * evaluates N right-hand sides at the start state (moving it by 1 nm each time), for callgrind:
 * instructions per evaluation = (total at 2N - total at N) / N; `bench_sag run SECONDS none|irvine` runs the open
 * loop's first SECONDS (physics only), for callgrind with --toggle-collect=cdpr_plant_rhs.
 *
 * The paper robot's right-hand side with sag none against sag irvine (12 mm Dyneema, 975 kg/m^3):
 *   - at one state (the start), evaluated again and again (the warm start is then the solution);
 *   - along the paper's open-loop run: the states, rest lengths and rest-length rates of every output row
 *     (100 Hz, 26,532 rows, recorded from a sag irvine run) evaluated in order, so that each catenary starts
 *     from the previous row's solution, 10 ms away (the integrator's stages are 2-3 ms apart: harder here);
 *   - the whole open-loop run (physics only, control.observe=false), both ways. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cdpr/plant.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"

static double now(void)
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

typedef struct setup {
    cdpr_scenario sc;
    cdpr_model *m;
    cdpr_trajectory *tr;
} setup;

static int load(int sag, setup *st)
{
    const char *sets[] = {"control.enabled=false", "wind.enabled=false", "damper.enabled=false", "filter.enabled=false",
                          "control.observe=false", "simulation.sampled_inputs=false",
                          sag ? "robot.cable_defaults.sag=irvine" : "robot.cable_defaults.sag=none"};
    const char *text = cdpr_paper_scenario_yaml();
    char err[256];
    if (cdpr_scenario_load_string("paper", text, strlen(text), sets, 7, &st->sc, diag, NULL) != CDPR_OK) return -1;
    if (cdpr_model_create(&st->sc.robot, &st->m, err, sizeof err) != CDPR_OK) return -1;
    if (cdpr_trajectory_create(&st->sc.trajectory, &st->tr, err, sizeof err) != CDPR_OK) return -1;
    return 0;
}

static void unload(setup *st)
{
    cdpr_trajectory_destroy(st->tr);
    cdpr_model_destroy(st->m);
    cdpr_scenario_free(&st->sc);
}

/* The whole run; records each row's state and rest lengths when rec is not NULL. Returns the wall time. */
static double run(setup *st, double *rec_y, double *rec_l0, double *rec_l0d, long *n_rec, long *rhs)
{
    cdpr_sim *s = NULL;
    cdpr_sim_modules mods = cdpr_scenario_modules(&st->sc);
    if (cdpr_sim_create_with(st->m, st->tr, &st->sc.simulation, &st->sc.output, &mods, &s, issue, NULL) != CDPR_OK)
        return -1.0;
    int nc = cdpr_sim_columns(s, NULL), n = st->m->n_cables;
    double *row = malloc(sizeof(double) * (size_t)nc), *prev = malloc(sizeof(double) * (size_t)n);
    memcpy(prev, cdpr_sim_rest_lengths(s), sizeof(double) * (size_t)n);
    long k = 0;
    double t0 = now(), dt = 1.0 / st->sc.output.rate;
    while (cdpr_sim_next_row(s, row) == CDPR_OK) {
        if (rec_y) {
            const double *l0 = cdpr_sim_rest_lengths(s);
            memcpy(rec_y + k * CDPR_NY, cdpr_sim_state(s), sizeof(double) * CDPR_NY);
            memcpy(rec_l0 + k * n, l0, sizeof(double) * (size_t)n);
            for (int i = 0; i < n; ++i) rec_l0d[k * n + i] = (l0[i] - prev[i]) / dt;
            memcpy(prev, l0, sizeof(double) * (size_t)n);
        }
        ++k;
    }
    double wall = now() - t0;
    if (n_rec) *n_rec = k;
    if (rhs) *rhs = cdpr_sim_get_stats(s).rhs_evals;
    free(row);
    free(prev);
    cdpr_sim_destroy(s);
    return wall;
}

/* Mean cost (s) of one evaluation over the recorded rows, in order; *iters: Newton iterations per evaluation. */
static double along(const setup *st, const double *ys, const double *l0, const double *l0d, long n_rec, double *iters,
                    int *failures)
{
    cdpr_plant_work *w = cdpr_plant_work_create(st->m);
    int n = st->m->n_cables;
    double yd[CDPR_NY], acc = 0.0;
    long it = 0;
    double t0 = now();
    for (long k = 0; k < n_rec; ++k) {
        cdpr_plant_inputs in = {l0 + k * n, l0d + k * n, {0, 0, 0}, {0, 0, 0}};
        cdpr_plant_rhs(st->m, w, &in, ys + k * CDPR_NY, yd);
        acc += yd[9];
        it += w->tower_iterations;
    }
    double per = (now() - t0) / (double)n_rec;
    *iters = (double)it / (double)n_rec;
    *failures = w->sag_failures + w->tower_failures;
    cdpr_plant_work_destroy(w);
    return acc == acc ? per : -1.0;
}

static int fixed_iterations;

static double fixed(const setup *st, const double *y, const double *l0, long N)
{
    cdpr_plant_work *w = cdpr_plant_work_create(st->m);
    cdpr_plant_inputs in = {l0, NULL, {0, 0, 0}, {0, 0, 0}};
    double yd[CDPR_NY], acc = 0.0, yy[CDPR_NY];
    memcpy(yy, y, sizeof yy);
    yy[7] = 0.1; /* moving, so the viscous terms are exercised */
    double t0 = now();
    for (long k = 0; k < N; ++k) {
        cdpr_plant_rhs(st->m, w, &in, yy, yd);
        acc += yd[9];
    }
    double per = (now() - t0) / (double)N;
    fixed_iterations = w->tower_iterations;
    cdpr_plant_work_destroy(w);
    return acc == acc ? per : -1.0;
}

static int rhs_only(long N, int sag)
{
    setup st;
    if (load(sag, &st) != 0) return 1;
    cdpr_sim *s = NULL;
    if (cdpr_sim_create(st.m, st.tr, &st.sc.simulation, &st.sc.output, &s, issue, NULL) != CDPR_OK) return 1;
    double y[CDPR_NY], yd[CDPR_NY], acc = 0.0;
    memcpy(y, cdpr_sim_state(s), sizeof y);
    y[7] = 0.1;
    cdpr_plant_work *w = cdpr_plant_work_create(st.m);
    cdpr_plant_inputs in = {cdpr_sim_rest_lengths(s), NULL, {0, 0, 0}, {0, 0, 0}};
    for (long k = 0; k < N; ++k) {
        y[0] += 1e-9;
        cdpr_plant_rhs(st.m, w, &in, y, yd);
        acc += yd[9];
    }
    printf("%ld evaluations, checksum %.6g, failures %d\n", N, acc, w->sag_failures);
    cdpr_plant_work_destroy(w);
    cdpr_sim_destroy(s);
    unload(&st);
    return 0;
}

/* The open loop's first `seconds` (physics only), for callgrind with --toggle-collect=cdpr_plant_rhs: the
 * instructions of an evaluation as the integrator makes them (stages 2-3 ms apart, rejected steps included). */
static int run_only(double seconds, int sag)
{
    setup st;
    if (load(sag, &st) != 0) return 1;
    st.sc.simulation.duration = seconds;
    cdpr_sim *s = NULL;
    cdpr_sim_modules mods = cdpr_scenario_modules(&st.sc);
    if (cdpr_sim_create_with(st.m, st.tr, &st.sc.simulation, &st.sc.output, &mods, &s, issue, NULL) != CDPR_OK) return 1;
    double *row = malloc(sizeof(double) * (size_t)cdpr_sim_columns(s, NULL));
    const cdpr_plant_work *w = cdpr_sim_plant(s);
    long it0 = w->tower_iterations_total, ev0 = cdpr_sim_get_stats(s).rhs_evals;
    while (cdpr_sim_next_row(s, row) == CDPR_OK) {
    }
    long ev = cdpr_sim_get_stats(s).rhs_evals - ev0;
    printf("%.0f s: %ld evaluations, Newton iterations per evaluation %.3f, failures %d\n", seconds, ev,
           (double)(w->tower_iterations_total - it0) / (double)ev, w->sag_failures);
    free(row);
    cdpr_sim_destroy(s);
    unload(&st);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 3 && strcmp(argv[1], "rhs") == 0) return rhs_only(atol(argv[2]), strcmp(argv[3], "irvine") == 0);
    if (argc > 3 && strcmp(argv[1], "run") == 0) return run_only(atof(argv[2]), strcmp(argv[3], "irvine") == 0);
    int repeats = argc > 1 ? atoi(argv[1]) : 3;
    if (repeats < 1) repeats = 1;
    setup none, sag;
    if (load(0, &none) != 0 || load(1, &sag) != 0) return 1;
    long cap = 40000, n_rec = 0, rhs_none = 0, rhs_sag = 0;
    int n = sag.m->n_cables;
    double *ys = malloc(sizeof(double) * CDPR_NY * (size_t)cap), *l0 = malloc(sizeof(double) * (size_t)(n * cap)),
           *l0d = malloc(sizeof(double) * (size_t)(n * cap));
    double run_sag = run(&sag, ys, l0, l0d, &n_rec, &rhs_sag), run_none = run(&none, NULL, NULL, NULL, NULL, &rhs_none);
    double fix_none = 1e9, fix_sag = 1e9, al_none = 1e9, al_sag = 1e9, it_none = 0, it_sag = 0;
    int f_none = 0, f_sag = 0;
    for (int r = 0; r < repeats; ++r) {
        double t;
        if ((t = fixed(&none, ys, l0, 1000000)) < fix_none) fix_none = t;
        if ((t = fixed(&sag, ys, l0, 1000000)) < fix_sag) fix_sag = t;
        if ((t = along(&none, ys, l0, l0d, n_rec, &it_none, &f_none)) < al_none) al_none = t;
        if ((t = along(&sag, ys, l0, l0d, n_rec, &it_sag, &f_sag)) < al_sag) al_sag = t;
        if (r > 0) {
            if ((t = run(&sag, NULL, NULL, NULL, NULL, NULL)) < run_sag) run_sag = t;
            if ((t = run(&none, NULL, NULL, NULL, NULL, NULL)) < run_none) run_none = t;
        }
    }
    printf("best of %d interleaved repeats; machine: bench/results/README.md\n", repeats);
    printf("rhs_fixed_state_us     none %.3f   irvine %.3f   ratio %.2f   (one state evaluated 1e6 times; %d iterations)\n", 1e6 * fix_none,
           1e6 * fix_sag, fix_sag / fix_none, fixed_iterations);
    printf("rhs_along_run_us       none %.3f   irvine %.3f   ratio %.2f   (%ld rows of the open-loop run in order; "
           "Newton iterations per evaluation %.2f / %.2f; failures %d / %d)\n",
           1e6 * al_none, 1e6 * al_sag, al_sag / al_none, n_rec, it_none, it_sag, f_none, f_sag);
    printf("open_loop_physics_s    none %.3f   irvine %.3f   ratio %.2f   (the paper's 265 s open loop, %ld / %ld rhs)\n",
           run_none, run_sag, run_sag / run_none, rhs_none, rhs_sag);
    free(ys);
    free(l0);
    free(l0d);
    unload(&none);
    unload(&sag);
    return 0;
}

/* bench_core.c — cost of one right-hand-side evaluation of the paper robot, and the real-time factor of
 * the paper's trajectory open-loop and with inputs sampled at 1 kHz (issue: core, item 11).
 * A program, not a test: it prints figures. Usage: bench_core [repeats]
 * Run `valgrind --tool=callgrind bench_core 1` for instruction counts that do not depend on the load;
 * `bench_core closed 60` or `bench_core full 60` runs only the closed loop (bare, or the final configuration)
 * over 60 s, for callgrind's instructions per sample. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cdpr/plant.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr/control.h"
#include "cdpr/estimator.h"
#include "cdpr/filter.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* s of processor time of this thread: what a run cost, whatever else the shared machine ran meanwhile */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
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

typedef struct run_fig {
    double wall, cpu, sim_t;
    long steps, rhs;
} run_fig;

static int run(const char *const *sets, int n_sets, run_fig *fig, double *state_mid, double *l0_mid)
{
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    if (cdpr_scenario_load_string("paper", text, strlen(text), sets, n_sets, &sc, diag, NULL) != CDPR_OK) return -1;
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    cdpr_sim *s = NULL;
    if (cdpr_model_create(&sc.robot, &m, err, sizeof err) != CDPR_OK ||
        cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err) != CDPR_OK ||
        0)
        return -1;
    cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
    if (cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, issue, NULL) != CDPR_OK) return -1;
    int nc = cdpr_sim_columns(s, NULL);
    double *row = malloc(sizeof(double) * (size_t)nc);
    double t0 = now(), c0 = cpu_now();
    long k = 0, half = cdpr_sim_row_count(s) / 2;
    while (cdpr_sim_next_row(s, row) == CDPR_OK) {
        if (++k == half && state_mid) {
            memcpy(state_mid, cdpr_sim_state(s), sizeof(double) * CDPR_NY);
            memcpy(l0_mid, cdpr_sim_rest_lengths(s), sizeof(double) * (size_t)m->n_cables);
        }
    }
    fig->wall = now() - t0;
    fig->cpu = cpu_now() - c0;
    cdpr_sim_stats st = cdpr_sim_get_stats(s);
    fig->sim_t = st.t;
    fig->steps = st.steps;
    fig->rhs = st.rhs_evals;
    free(row);
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return 0;
}

/* One estimator + filter + controller step (what a robot controller runs per sample), timed on the
 * measurements of a real closed-loop sample 10 s into the paper run. The chain is built from the
 * scenario's definitions through the public API, as a robot controller would build it. Returns the
 * cost of one step (estimator on given shifts) and, in *full, of the whole input model
 * (cdpr_estimator_estimate: shift prediction, estimate, refinement) plus filters and controller. */
static double loop_step_cost(int repeats, double *full)
{
    const char *sets[] = {"simulation.duration=10"};
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    if (cdpr_scenario_load_string("paper", text, strlen(text), sets, 1, &sc, diag, NULL) != CDPR_OK) return -1;
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    cdpr_sim *s = NULL;
    cdpr_model_create(&sc.robot, &m, err, sizeof err);
    cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err);
    cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
    if (cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, issue, NULL) != CDPR_OK) return -1;
    double *row = malloc(sizeof(double) * (size_t)cdpr_sim_columns(s, NULL));
    while (cdpr_sim_next_row(s, row) == CDPR_OK) {
    }
    /* the last sample's measurements, and the embeddable chain built from the scenario */
    const cdpr_signals *sig = cdpr_sim_signals_const(s);
    cdpr_sensor_readings rd = sig->readings;
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(tr, cdpr_sim_time(s), &ts);
    cdpr_estimator_def ed = sc.control.estimator;
    ed.model = m;
    cdpr_estimator est;
    cdpr_filter fz, fb[CDPR_CTRL_MAX_UPPER];
    cdpr_controller_def cd = sc.control.controller;
    cd.model = m;
    cd.dt = cd.sync.dt = cd.separate.dt = 1.0 / sc.simulation.sample_rate;
    cdpr_controller ctrl;
    if (cdpr_estimator_init(&est, &ed, err, sizeof err) != CDPR_OK ||
        cdpr_filter_init(&fz, &sc.filter.vertical, sc.simulation.sample_rate, err, sizeof err) != CDPR_OK ||
        cdpr_controller_init(&ctrl, &cd, err, sizeof err) != CDPR_OK)
        return -1;
    for (int u = 0; u < ctrl.n_upper; ++u) cdpr_filter_init(&fb[u], &sc.filter.attitude, sc.simulation.sample_rate, err, sizeof err);
    double shift[CDPR_EST_MAX_CABLES];
    cdpr_est_measurement meas = {rd.tension, cdpr_sim_rest_lengths(s), rd.rise, {rd.rpy[0], rd.rpy[1], rd.rpy[2]}, ts.p,
                                 {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    cdpr_est_output eo;
    cdpr_estimator_estimate(&est, &meas, &eo, shift);
    cdpr_est_input ei = {rd.tension, meas.rest_length, rd.rise, shift, {rd.rpy[0], rd.rpy[1], rd.rpy[2]}, ts.p};
    cdpr_ctrl_output co;
    double best = 1e9, best_full = 1e9, acc = 0.0;
    long N = 200000;
    for (int r = 0; r < repeats; ++r)
        for (int variant = 0; variant < 2; ++variant) {
            double t0 = now();
            for (long k = 0; k < N; ++k) {
                if (variant == 0) cdpr_estimator_step(&est, &ei, &eo);
                else cdpr_estimator_estimate(&est, &meas, &eo, NULL);
                double ez = cdpr_filter_step(&fz, eo.ez);
                double dzf[CDPR_CTRL_MAX_CABLES] = {0};
                for (int u = 0; u < ctrl.n_upper; ++u) dzf[ctrl.upper[u]] = cdpr_filter_step(&fb[u], eo.dz_b[ctrl.upper[u]]);
                cdpr_ctrl_input ci = {ez, dzf, eo.valid};
                cdpr_controller_step(&ctrl, &ci, &co);
                acc += co.correction[0];
            }
            double per = (now() - t0) / (double)N;
            if (variant == 0 && per < best) best = per;
            if (variant == 1 && per < best_full) best_full = per;
        }
    if (acc == 12345.678) printf("%g", acc); /* keep the loop */
    *full = best_full;
    free(row);
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return best;
}

/* `bench_core rhs N [FILE]`: only N right-hand-side evaluations at the start of the paper run (or of the scenario
 * FILE, e.g. examples/pulleys.yaml), for `valgrind --tool=callgrind bench_core rhs 100000` (instructions per
 * evaluation = total / N). */
static int rhs_only(long N, const char *file)
{
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    if (file ? cdpr_scenario_load_file(file, NULL, 0, &sc, diag, NULL) != CDPR_OK
             : cdpr_scenario_load_string("paper", text, strlen(text), NULL, 0, &sc, diag, NULL) != CDPR_OK)
        return 1;
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    cdpr_sim *s = NULL;
    cdpr_model_create(&sc.robot, &m, err, sizeof err);
    cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err);
    if (cdpr_sim_create(m, tr, &sc.simulation, &sc.output, &s, issue, NULL) != CDPR_OK) return 1;
    double y[CDPR_NY], yd[CDPR_NY], acc = 0.0;
    memcpy(y, cdpr_sim_state(s), sizeof y);
    y[7] = 0.1; /* moving, so the viscous terms are exercised */
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_plant_inputs in = {cdpr_sim_rest_lengths(s), NULL, {0, 0, 0}, {0, 0, 0}};
    double t0 = now();
    for (long k = 0; k < N; ++k) {
        cdpr_plant_rhs(m, w, &in, y, yd);
        acc += yd[9];
    }
    printf("rhs_eval_us %.3f over %ld evaluations (checksum %.6g)\n", 1e6 * (now() - t0) / (double)N, N, acc);
    cdpr_plant_work_destroy(w);
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return 0;
}

/* `bench_core closed|full [duration]`: one closed-loop run (bare, or with wind and damper), for callgrind. */
static int one_run(const char *which, const char *duration)
{
    char dur[64];
    snprintf(dur, sizeof dur, "simulation.duration=%s", duration ? duration : "0");
    const char *bare[] = {"control.enabled=true", "wind.enabled=false", "damper.enabled=false", "filter.enabled=true", dur};
    const char *full[] = {"control.enabled=true", "wind.enabled=true", "damper.enabled=true", "filter.enabled=true", dur};
    run_fig f;
    if (run(strcmp(which, "full") == 0 ? full : bare, duration ? 5 : 4, &f, NULL, NULL) != 0) return 1;
    printf("%s: %.1f s simulated in %.3f s (rtf %.0f), %ld steps, %ld rhs\n", which, f.sim_t, f.wall, f.sim_t / f.wall,
           f.steps, f.rhs);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 2 && strcmp(argv[1], "rhs") == 0) return rhs_only(atol(argv[2]), argc > 3 ? argv[3] : NULL);
    if (argc > 1 && (strcmp(argv[1], "closed") == 0 || strcmp(argv[1], "full") == 0))
        return one_run(argv[1], argc > 2 ? argv[2] : NULL);
    int repeats = argc > 1 ? atoi(argv[1]) : 3;
    if (repeats < 1) repeats = 1;
    const char *open_loop[] = {"control.enabled=false", "wind.enabled=false", "damper.enabled=false",
                               "filter.enabled=false", "simulation.sampled_inputs=false"};
    const char *physics[] = {"control.enabled=false", "wind.enabled=false", "damper.enabled=false",
                             "filter.enabled=false", "control.observe=false"};
    const char *sampled[] = {"control.enabled=false", "wind.enabled=false", "damper.enabled=false",
                             "filter.enabled=false", "simulation.sampled_inputs=true"};
    const char *closed_bare[] = {"control.enabled=true", "wind.enabled=false", "damper.enabled=false", "filter.enabled=true"};
    const char *closed_full[] = {"control.enabled=true", "wind.enabled=true", "damper.enabled=true", "filter.enabled=true"};
    double y[CDPR_NY], l0[64];
    run_fig a, b, c, d, e;
    if (run(physics, 5, &e, NULL, NULL) != 0 || run(open_loop, 5, &a, y, l0) != 0 || run(sampled, 5, &b, NULL, NULL) != 0 || run(closed_bare, 4, &c, NULL, NULL) != 0 ||
        run(closed_full, 4, &d, NULL, NULL) != 0)
        return 1;
    /* interleaved repeats, best of each: the machine is shared and noisy */
    for (int r = 1; r < repeats; ++r) {
        run_fig t;
        run(open_loop, 5, &t, NULL, NULL);
        if (t.wall < a.wall) a.wall = t.wall;
        if (t.cpu < a.cpu) a.cpu = t.cpu;
        run(physics, 5, &t, NULL, NULL);
        if (t.wall < e.wall) e.wall = t.wall;
        if (t.cpu < e.cpu) e.cpu = t.cpu;
        run(sampled, 5, &t, NULL, NULL);
        if (t.wall < b.wall) b.wall = t.wall;
        if (t.cpu < b.cpu) b.cpu = t.cpu;
        run(closed_bare, 4, &t, NULL, NULL);
        if (t.wall < c.wall) c.wall = t.wall;
        if (t.cpu < c.cpu) c.cpu = t.cpu;
        run(closed_full, 4, &t, NULL, NULL);
        if (t.wall < d.wall) d.wall = t.wall;
        if (t.cpu < d.cpu) d.cpu = t.cpu;
    }

    /* one right-hand-side evaluation at the state halfway through the open-loop run */
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    cdpr_scenario_load_string("paper", text, strlen(text), NULL, 0, &sc, diag, NULL);
    cdpr_model *m = NULL;
    char err[256];
    cdpr_model_create(&sc.robot, &m, err, sizeof err);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_plant_inputs in = {l0, NULL, {0, 0, 0}, {0, 0, 0}};
    double yd[CDPR_NY], acc = 0.0, best_rhs = 1e9;
    long N = 2000000;
    for (int r = 0; r < repeats; ++r) {
        double t0 = now();
        for (long k = 0; k < N; ++k) {
            cdpr_plant_rhs(m, w, &in, y, yd);
            acc += yd[9];
        }
        double per = (now() - t0) / (double)N;
        if (per < best_rhs) best_rhs = per;
    }
    double full_s = 0.0, loop_us = 1e6 * loop_step_cost(repeats, &full_s);
    printf("best of %d interleaved repeats; machine: bench/results/README.md\n", repeats);
    printf("rhs_eval_us            %.3f   (8 cables, 4 flexible towers, %d tower Newton iterations; target <= 0.3)\n", 1e6 * best_rhs,
           w->tower_iterations);
    printf("open_loop_rtf          %.0f   (%.1f s simulated in %.3f s, %ld steps, %ld rhs; target >= 5000)\n",
           a.sim_t / a.wall, a.sim_t, a.wall, a.steps, a.rhs);
 printf("open_loop_physics_rtf  %.0f   (the same without the estimator observing at 100 Hz: control.observe=false)\n",
           e.sim_t / e.wall);
    printf("sampled_1khz_rtf       %.0f   (%.1f s simulated in %.3f s, %ld steps, %ld rhs; target >= 300)\n",
           b.sim_t / b.wall, b.sim_t, b.wall, b.steps, b.rhs);
    printf("rhs_share_open_loop    %.2f   (fraction of the open-loop wall time spent in the right-hand side)\n",
           (double)a.rhs * best_rhs / a.wall);
    printf("rhs_share_sampled      %.2f   (the same, inputs sampled at 1 kHz)\n", (double)b.rhs * best_rhs / b.wall);
    printf("closed_loop_rtf        %.0f   (estimator + filter blocks + controller at 1 kHz, no wind, no damper: %.3f s, %ld steps, "
           "%ld rhs; target >= 300)\n", c.sim_t / c.wall, c.wall, c.steps, c.rhs);
    printf("full_config_rtf        %.0f   (plus wind pulsations and the damper: %.3f s; target >= 300)\n", d.sim_t / d.wall, d.wall);
    printf("cpu_rtf                %.0f / %.0f / %.0f   (sampled, closed loop, full configuration by this thread's processor "
           "time, best of the repeats: the figures above without the time the shared machine gave others)\n",
           b.sim_t / b.cpu, c.sim_t / c.cpu, d.sim_t / d.cpu);
    printf("wind_damper_overhead   %+.1f %%   (full / closed loop - 1; target <= +20 %% with the filter's cost below)\n", 100.0 * (d.wall / c.wall - 1.0));
    printf("estimator_controller_step_us %.3f   (estimator + filter blocks + both PID processes, one sample; target <= 1)\n", loop_us);
    printf("estimate_controller_step_us  %.3f   (the same with the whole input model: shift prediction, estimate, refinement)\n",
           1e6 * full_s);
    if (acc == 12345.678) printf("%g\n", acc);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return 0;
}

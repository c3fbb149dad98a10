/* bench_core.c — cost of one right-hand-side evaluation of the paper robot, and the real-time factor of
 * the paper's trajectory open-loop and with inputs sampled at 1 kHz (issue: core, item 11).
 * A program, not a test: it prints figures. Usage: bench_core [repeats]
 * Run `valgrind --tool=callgrind bench_core 1` for instruction counts that do not depend on the load. */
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

typedef struct run_fig {
    double wall, sim_t;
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
        cdpr_sim_create(m, tr, &sc.simulation, &sc.output, &s, issue, NULL) != CDPR_OK)
        return -1;
    int nc = cdpr_sim_columns(s, NULL);
    double *row = malloc(sizeof(double) * (size_t)nc);
    double t0 = now();
    long k = 0, half = cdpr_sim_row_count(s) / 2;
    while (cdpr_sim_next_row(s, row) == CDPR_OK) {
        if (++k == half && state_mid) {
            memcpy(state_mid, cdpr_sim_state(s), sizeof(double) * CDPR_NY);
            memcpy(l0_mid, cdpr_sim_rest_lengths(s), sizeof(double) * (size_t)m->n_cables);
        }
    }
    fig->wall = now() - t0;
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

int main(int argc, char **argv)
{
    int repeats = argc > 1 ? atoi(argv[1]) : 3;
    if (repeats < 1) repeats = 1;
    const char *open_loop[] = {"control.enabled=false", "wind.enabled=false", "damper.enabled=false",
                               "simulation.sampled_inputs=false"};
    const char *sampled[] = {"control.enabled=false", "wind.enabled=false", "damper.enabled=false",
                             "simulation.sampled_inputs=true", "simulation.sample_rate=1000"};
    /* older scenarios may lack the control/wind sections: fall back to the core keys */
    int n_skip = 0;
    double y[CDPR_NY], l0[64];
    run_fig a, b;
    if (run(open_loop, 4, &a, y, l0) != 0) {
        n_skip = 3;
        if (run(open_loop + 3, 1, &a, y, l0) != 0) return 1;
    }
    double best_a = a.wall, best_b;
    for (int r = 1; r < repeats; ++r) {
        run_fig t;
        run(open_loop + n_skip, 4 - n_skip, &t, NULL, NULL);
        if (t.wall < best_a) best_a = t.wall;
    }
    if (run(sampled + n_skip, 5 - n_skip, &b, NULL, NULL) != 0) return 1;
    best_b = b.wall;
    for (int r = 1; r < repeats; ++r) {
        run_fig t;
        run(sampled + n_skip, 5 - n_skip, &t, NULL, NULL);
        if (t.wall < best_b) best_b = t.wall;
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
    fprintf(stderr, "tower iterations per evaluation at the benchmark state: %d\n", w->tower_iterations);
    printf("machine: see bench/results/README.md; best of %d repeats\n", repeats);
    printf("rhs_eval_us            %.3f   (8 cables, 4 flexible towers; target <= 0.3)  [checksum %.6g]\n", 1e6 * best_rhs, acc);
    printf("open_loop_rtf          %.0f   (%.1f s simulated in %.3f s, %ld steps, %ld rhs; target >= 5000)\n",
           a.sim_t / best_a, a.sim_t, best_a, a.steps, a.rhs);
    printf("sampled_1khz_rtf       %.0f   (%.1f s simulated in %.3f s, %ld steps, %ld rhs; target >= 300)\n",
           b.sim_t / best_b, b.sim_t, best_b, b.steps, b.rhs);
    printf("rhs_share_open_loop    %.2f   (fraction of the open-loop wall time spent in the right-hand side)\n",
           (double)a.rhs * best_rhs / best_a);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return 0;
}

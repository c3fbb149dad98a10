/* bench_analysis.c — speed of the design analyses: rigid workspace poses per second per core for 8 cables
 * (target >= 100,000), the same on every core with threads, the rigid class with sagging ropes against straight
 * ones, and the cost of the other classes, of the forward kinematics and of one linearisation.
 * A program, not a test: it prints figures. Usage:
 *   bench_analysis            the figures (best of 5; CPU time of the evaluating thread for "per core")
 *   bench_analysis rigid N    N rigid poses of the paper robot on one thread, for
 *                             `valgrind --tool=callgrind bench_analysis rigid N` (instructions per pose:
 *                             difference of two N over the difference of the N) */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cdpr/fk.h"
#include "cdpr/modes.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr/workspace.h"

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double process_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void diag(void *u, const char *file, int line, int col, const char *path, const char *msg)
{
    (void)u;
    fprintf(stderr, "%s:%d:%d: %s: %s\n", file, line, col, path, msg);
}

/* the paper robot, and a variant whose eight cables each hang on their own tower of a regular octagon (the
 * rank-6 case: the capacity margin's full six dimensions) */
static cdpr_model *paper_model(cdpr_scenario *sc)
{
    const char *text = cdpr_paper_scenario_yaml();
    if (cdpr_scenario_load_string("paper", text, strlen(text), NULL, 0, sc, diag, NULL) != CDPR_OK) return NULL;
    cdpr_model *m = NULL;
    char err[256];
    if (cdpr_model_create(&sc->robot, &m, err, sizeof err) != CDPR_OK) return NULL;
    return m;
}

static cdpr_model *octagon_model(void)
{
    cdpr_tower_def t[8];
    cdpr_cable_def c[8];
    for (int j = 0; j < 8; ++j) {
        double a = j * 3.14159265358979323846 / 4.0, b = a + ((j % 2 == 0) ? 0.26 : -0.26);
        t[j] = cdpr_default_tower_def();
        t[j].base = cdpr_v3(10.0 * cos(a), 10.0 * sin(a), 0.0);
        t[j].height = 14.0;
        c[j] = cdpr_default_cable_def();
        c[j].tower = j;
        c[j].height = (j % 2 == 0) ? 14.0 : 3.0;
        c[j].distal = cdpr_v3(0.42 * cos(b), 0.42 * sin(b), (j % 2 == 0) ? -0.2 : 0.2);
        c[j].f_min = 10.0;
        c[j].f_max = 15000.0;
    }
    cdpr_robot_def d = cdpr_default_robot_def();
    d.n_towers = 8;
    d.towers = t;
    d.n_cables = 8;
    d.cables = c;
    d.platform.mass = 150.0;
    d.platform.inertia = cdpr_box_inertia(150.0, 0.6, 0.6, 0.4);
    cdpr_model *m = NULL;
    char err[256];
    return cdpr_model_create(&d, &m, err, sizeof err) == CDPR_OK ? m : NULL;
}

/* a grid over the default box at 0.5 m: poses of every kind (inside, outside, near the edges) */
static cdpr_pose *grid(const cdpr_model *m, long *n)
{
    cdpr_vec3 lo, hi;
    cdpr_workspace_default_box(m, &lo, &hi);
    int nx = (int)floor((hi.x - lo.x) / 0.5) + 1, ny = (int)floor((hi.y - lo.y) / 0.5) + 1,
        nz = (int)floor((hi.z - lo.z) / 0.5) + 1;
    *n = (long)nx * ny * nz;
    cdpr_pose *p = malloc(sizeof *p * (size_t)*n);
    long k = 0;
    for (int iz = 0; iz < nz; ++iz)
        for (int iy = 0; iy < ny; ++iy)
            for (int ix = 0; ix < nx; ++ix)
                p[k++] = (cdpr_pose){cdpr_v3(lo.x + 0.5 * ix, lo.y + 0.5 * iy, lo.z + 0.5 * iz), {0, 0, 0}};
    return p;
}

/* rigid poses per CPU-second on one thread (best of 5), and per wall-second on every core */
static void rigid_rates(const char *label, const cdpr_model *m)
{
    long n;
    cdpr_pose *P = grid(m, &n);
    cdpr_ws_point *o = malloc(sizeof *o * (size_t)n);
    double best1 = HUGE_VAL, bestw = HUGE_VAL, bestall = HUGE_VAL, busy = 0.0, cpu_all = 0.0;
    int threads = 0;
    long feasible = 0;
    for (int rep = 0; rep < 5; ++rep) {
        cdpr_workspace_def def = cdpr_default_workspace_def();
        def.threads = 1;
        cdpr_workspace *ws = NULL;
        char err[200];
        if (cdpr_workspace_create(m, &def, &ws, err, sizeof err) != CDPR_OK) { fprintf(stderr, "%s\n", err); exit(1); }
        double c0 = cpu(), w0 = wall();
        cdpr_workspace_eval(ws, P, n, o);
        double c1 = cpu(), w1 = wall();
        best1 = fmin(best1, c1 - c0);
        bestw = fmin(bestw, w1 - w0);
        cdpr_workspace_destroy(ws);
        def.threads = 0;
        cdpr_workspace_create(m, &def, &ws, err, sizeof err);
        threads = cdpr_workspace_threads(ws);
        w0 = wall();
        double p0 = process_cpu();
        cdpr_workspace_eval(ws, P, n, o);
        double p1 = process_cpu();
        w1 = wall();
        if (w1 - w0 < bestall) {
            busy = (p1 - p0) / (w1 - w0);
            cpu_all = p1 - p0;
        }
        bestall = fmin(bestall, w1 - w0);
        cdpr_workspace_destroy(ws);
    }
    for (long k = 0; k < n; ++k) feasible += (o[k].flags & CDPR_WS_FEASIBLE) != 0;
    printf("rigid_poses_per_core_s  %-8s %9.0f   (%ld poses, %ld feasible, 1 thread: %.3f s CPU, %.3f s wall; target >= 100000)\n",
           label, n / best1, n, feasible, best1, bestw);
    printf("rigid_poses_all_cores_s %-8s %9.0f   (%d threads, %.3f s wall; %.2fx the one-thread wall time; the threads got "
           "%.2f cores of %d (process CPU / wall) and did %.0f poses per CPU-second between them)\n",
           label, n / bestall, threads, bestall, bestw / bestall, busy, threads, n / cpu_all);
    free(P);
    free(o);
}

/* The rigid class with sagging cables (every rope of the paper robot `sag: irvine`, Dyneema 975 kg/m^3) against the same
 * poses with straight ropes: CPU time on one thread (best of 3) over a 1 m grid of the default box, and how the
 * sagging cables' iterations ended. */
static void sag_ratio(const cdpr_scenario *sc)
{
    cdpr_robot_def d = sc->robot;
    cdpr_cable_def c[64];
    int nc = d.n_cables < 64 ? d.n_cables : 64;
    for (int i = 0; i < nc; ++i) {
        c[i] = d.cables[i];
        c[i].sag = CDPR_SAG_IRVINE;
        c[i].density = 975.0;
    }
    d.cables = c;
    d.n_cables = nc;
    cdpr_model *ms = NULL, *m0 = NULL;
    char err[256];
    if (cdpr_model_create(&d, &ms, err, sizeof err) != CDPR_OK || cdpr_model_create(&sc->robot, &m0, err, sizeof err) != CDPR_OK) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    cdpr_vec3 lo, hi;
    cdpr_workspace_default_box(m0, &lo, &hi);
    int nx = (int)floor(hi.x - lo.x) + 1, ny = (int)floor(hi.y - lo.y) + 1, nz = (int)floor(hi.z - lo.z) + 1;
    long n = (long)nx * ny * nz, k = 0;
    cdpr_pose *P = malloc(sizeof *P * (size_t)n);
    for (int iz = 0; iz < nz; ++iz)
        for (int iy = 0; iy < ny; ++iy)
            for (int ix = 0; ix < nx; ++ix) P[k++] = (cdpr_pose){cdpr_v3(lo.x + ix, lo.y + iy, lo.z + iz), {0, 0, 0}};
    cdpr_ws_point *o = malloc(sizeof *o * (size_t)n);
    double best[2] = {HUGE_VAL, HUGE_VAL};
    long feasible[2] = {0, 0}, unsettled = 0, iters = 0, iter_max = 0;
    for (int which = 0; which < 2; ++which)
        for (int rep = 0; rep < 3; ++rep) {
            cdpr_workspace_def def = cdpr_default_workspace_def();
            def.threads = 1;
            cdpr_workspace *ws = NULL;
            cdpr_workspace_create(which ? ms : m0, &def, &ws, err, sizeof err);
            double c0 = cpu();
            cdpr_workspace_eval(ws, P, n, o);
            best[which] = fmin(best[which], cpu() - c0);
            cdpr_workspace_destroy(ws);
        }
    for (int which = 0; which < 2; ++which) { /* the counts, from one more pass each */
        cdpr_workspace_def def = cdpr_default_workspace_def();
        def.threads = 1;
        cdpr_workspace *ws = NULL;
        cdpr_workspace_create(which ? ms : m0, &def, &ws, err, sizeof err);
        cdpr_workspace_eval(ws, P, n, o);
        for (long q = 0; q < n; ++q) {
            feasible[which] += (o[q].flags & CDPR_WS_FEASIBLE) != 0;
            if (which) {
                unsettled += (o[q].flags & CDPR_WS_SAG_UNSETTLED) != 0;
                iters += o[q].sag_iterations;
                if (o[q].sag_iterations > iter_max) iter_max = o[q].sag_iterations;
            }
        }
        cdpr_workspace_destroy(ws);
    }
    printf("rigid_sag_poses_per_core_s paper %6.0f   (%ld poses, 1 m grid, every rope sagging, 975 kg/m^3: %.3f s CPU against "
           "%.3f s straight, %.1fx; %ld feasible against %ld straight, %ld unsettled; %.2f solves on the linearised "
           "pulls per pose, %ld at most)\n",
           n / best[1], n, best[1], best[0], best[1] / best[0], feasible[1], feasible[0], unsettled, (double)iters / n,
           iter_max);
    free(P);
    free(o);
    cdpr_model_destroy(ms);
    cdpr_model_destroy(m0);
}

typedef struct rest_ctx {
    const cdpr_model *m;
    const cdpr_sim_def *sim;
} rest_ctx;

static int rest_rule(void *user, cdpr_pose target, double *l0)
{
    const rest_ctx *c = user;
    return cdpr_rest_lengths_for_pose(c->m, c->sim, target, l0);
}

static void other_figures(const cdpr_model *m, const cdpr_scenario *sc)
{
    /* the compliant and estimator classes: 400 poses across the middle of the paper workspace */
    long n = 400;
    cdpr_pose *P = malloc(sizeof *P * (size_t)n);
    for (long k = 0; k < n; ++k) P[k] = (cdpr_pose){cdpr_v3(-6.0 + 0.03 * k, 5.0 - 0.025 * k, 4.0 + 0.01 * (k % 50)), {0, 0, 0}};
    cdpr_ws_point *o = malloc(sizeof *o * (size_t)n);
    rest_ctx rc = {m, &sc->simulation};
    double best = HUGE_VAL;
    for (int rep = 0; rep < 3; ++rep) {
        cdpr_workspace_def def = cdpr_default_workspace_def();
        def.threads = 1;
        def.rest_lengths = rest_rule;
        def.rest_user = &rc;
        def.estimator = 1;
        def.estimator_def = &sc->control.estimator;
        def.interference = 1;
        cdpr_workspace *ws = NULL;
        char err[200];
        cdpr_workspace_create(m, &def, &ws, err, sizeof err);
        double c0 = cpu();
        cdpr_workspace_eval(ws, P, n, o);
        best = fmin(best, cpu() - c0);
        cdpr_workspace_destroy(ws);
    }
    printf("all_classes_pose_us     %9.1f   (rigid + compliant towers + estimator + interference, one pose, CPU)\n",
           1e6 * best / n);
    /* forward kinematics: rigid from the bounding box, elasto-static from the rigid solution */
    double L[8], l0[8];
    cdpr_pose p = {cdpr_v3(2.0, -1.5, 5.0), {0.02, -0.03, 0.05}};
    cdpr_cable_vectors(m, p, NULL, L);
    cdpr_fk_result fr;
    double c0 = cpu();
    int reps = 200;
    for (int k = 0; k < reps; ++k) cdpr_fk_rigid(m, L, NULL, 0, &fr);
    printf("fk_rigid_us             %9.1f   (%d iterations, residual %.1e m)\n", 1e6 * (cpu() - c0) / reps, fr.iterations,
           fr.residual_max);
    cdpr_pose t = {cdpr_v3(0, 0, 4.0), {0, 0, 0}};
    cdpr_rest_lengths_for_pose(m, &sc->simulation, t, l0);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_fk_elastic_result er;
    c0 = cpu();
    for (int k = 0; k < 20; ++k) cdpr_fk_elastic(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), NULL, NULL, &er);
    printf("fk_elastic_us           %9.1f   (the static equilibrium with bending towers, residual %.1e of the weight)\n",
           1e6 * (cpu() - c0) / 20, er.relative_residual);
    cdpr_linearisation lin;
    c0 = cpu();
    for (int k = 0; k < 20; ++k) cdpr_linearise(m, w, l0, t, NULL, &lin);
    printf("linearise_us            %9.1f   (equilibrium, K and C by finite differences, 14 x 14 eigenproblem, shapes)\n",
           1e6 * (cpu() - c0) / 20);
    cdpr_plant_work_destroy(w);
    free(P);
    free(o);
}

int main(int argc, char **argv)
{
    cdpr_scenario sc;
    cdpr_model *m = paper_model(&sc);
    if (!m) return 1;
    if (argc >= 3 && !strcmp(argv[1], "rigid")) {
        long n = atol(argv[2]);
        cdpr_workspace_def def = cdpr_default_workspace_def();
        def.threads = 1;
        cdpr_workspace *ws = NULL;
        char err[200];
        cdpr_workspace_create(m, &def, &ws, err, sizeof err);
        long ng;
        cdpr_pose *G = grid(m, &ng);
        cdpr_pose *P = malloc(sizeof *P * (size_t)n);
        for (long k = 0; k < n; ++k) P[k] = G[k % ng];
        cdpr_ws_point *o = malloc(sizeof *o * (size_t)n);
        cdpr_workspace_eval(ws, P, n, o);
        printf("%ld rigid poses\n", n);
        free(G);
        free(P);
        free(o);
        cdpr_workspace_destroy(ws);
        cdpr_model_destroy(m);
        cdpr_scenario_free(&sc);
        return 0;
    }
    cdpr_model *oct = octagon_model();
    rigid_rates("paper", m);
    if (oct) rigid_rates("octagon", oct);
    sag_ratio(&sc);
    other_figures(m, &sc);
    cdpr_model_destroy(oct);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return 0;
}

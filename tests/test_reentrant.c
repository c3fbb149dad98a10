/* test_reentrant.c — the library on several threads at once (what `cdpr sweep -j N` relies on): loading,
 * setting up and running the paper's final configuration (wind, filters, damper, noisy sensors, closed loop)
 * on four threads gives, row for row and bit for bit, what the same runs give one after the other; two
 * simulations on threads may share one model and one trajectory. CI also runs this program under
 * ThreadSanitizer (.ci/run), which reports any unsynchronised access to shared memory. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/report.h"
#include "cdpr/scenario.h"
#include "cdpr_test.h"

enum { N_JOBS = 4 };

typedef struct job {
    char seeds[2][64];              /* wind.seed=..., sensors.seed=... */
    const cdpr_scenario_world *shared; /* run on this model and trajectory (NULL: set up its own) */
    uint64_t hash;                  /* of every row's bytes and of the CSV text of every row */
    long rows;
    double ez_rms;
    int status;
} job;

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

static void *run_job(void *arg)
{
    job *j = arg;
    const char *sets[] = {"simulation.duration=2", "wind.duration=2", j->seeds[0], j->seeds[1]};
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    j->status = -1;
    if (cdpr_scenario_load_string("paper", text, strlen(text), sets, 4, &sc, NULL, NULL) != CDPR_OK) return NULL;
    cdpr_scenario_world w = {0};
    cdpr_sim *sim = NULL;
    if (j->shared) {
        cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
        if (cdpr_sim_create_with(j->shared->model, j->shared->traj, &sc.simulation, &sc.output, &mods, &sim, NULL,
                                 NULL) != CDPR_OK)
            sim = NULL;
    } else if (cdpr_scenario_setup(&sc, 1, &w, NULL, NULL) == CDPR_OK) {
        sim = w.sim;
    }
    if (sim) {
        const char *const *names;
        int n = cdpr_sim_columns(sim, &names);
        double *row = malloc(sizeof *row * (size_t)n);
        cdpr_summary *s = cdpr_summary_create(n, names);
        uint64_t h = 14695981039346656037ull;
        cdpr_status st;
        while (row && s && (st = cdpr_sim_next_row(sim, row)) == CDPR_OK) {
            h = fnv(h, row, sizeof *row * (size_t)n);
            for (int k = 0; k < n; ++k) {
                char buf[CDPR_FORMAT_MAX];
                int len = cdpr_format_double(buf, row[k], 10);
                h = fnv(h, buf, (size_t)len);
            }
            cdpr_summary_add(s, row);
            j->rows++;
        }
        j->status = row && s && st == CDPR_ERR_RANGE ? 0 : -2;
        j->hash = h;
        j->ez_rms = s ? cdpr_summary_rms(s, "ez") : (double)NAN;
        cdpr_summary_destroy(s);
        free(row);
        if (j->shared) cdpr_sim_destroy(sim);
    }
    cdpr_scenario_world_free(&w);
    cdpr_scenario_free(&sc);
    return NULL;
}

static void make_jobs(job *jobs, int n, const cdpr_scenario_world *shared)
{
    memset(jobs, 0, sizeof *jobs * (size_t)n);
    for (int i = 0; i < n; ++i) {
        snprintf(jobs[i].seeds[0], sizeof jobs[i].seeds[0], "wind.seed=%d", 11 + i);
        snprintf(jobs[i].seeds[1], sizeof jobs[i].seeds[1], "sensors.seed=%d", 101 + i);
        jobs[i].shared = shared;
    }
}

static void run_threads(job *jobs, int n)
{
    pthread_t t[N_JOBS];
    for (int i = 0; i < n; ++i) assert_int_equal(pthread_create(&t[i], NULL, run_job, &jobs[i]), 0);
    for (int i = 0; i < n; ++i) pthread_join(t[i], NULL);
}

/* Four runs on four threads at once equal the same four runs one after the other, and differ from each other
 * (other seeds: the comparison is not between empty runs). */
static void test_threads_equal_sequential(void **state)
{
    (void)state;
    job seq[N_JOBS], par[N_JOBS];
    make_jobs(seq, N_JOBS, NULL);
    make_jobs(par, N_JOBS, NULL);
    for (int i = 0; i < N_JOBS; ++i) run_job(&seq[i]);
    run_threads(par, N_JOBS);
    for (int i = 0; i < N_JOBS; ++i) {
        assert_int_equal(seq[i].status, 0);
        assert_int_equal(par[i].status, 0);
        assert_int_equal(seq[i].rows, 201); /* 2 s at 100 Hz, t = 0 included */
        assert_int_equal(par[i].rows, seq[i].rows);
        assert_true(par[i].hash == seq[i].hash);
        assert_true(par[i].ez_rms == seq[i].ez_rms);
        for (int k = 0; k < i; ++k) assert_true(seq[i].hash != seq[k].hash);
    }
}

/* Simulations on threads may share one (immutable) model and trajectory: the same rows as their own. */
static void test_shared_model(void **state)
{
    (void)state;
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    assert_int_equal(cdpr_scenario_load_string("paper", text, strlen(text), NULL, 0, &sc, NULL, NULL), CDPR_OK);
    cdpr_scenario_world w;
    assert_int_equal(cdpr_scenario_setup(&sc, 0, &w, NULL, NULL), CDPR_OK);
    job own[2], shared[2];
    make_jobs(own, 2, NULL);
    make_jobs(shared, 2, &w);
    run_threads(shared, 2);
    for (int i = 0; i < 2; ++i) {
        run_job(&own[i]);
        assert_int_equal(shared[i].status, 0);
        assert_int_equal(own[i].status, 0);
        assert_true(shared[i].hash == own[i].hash);
    }
    cdpr_scenario_world_free(&w);
    cdpr_scenario_free(&sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_threads_equal_sequential),
        cmocka_unit_test(test_shared_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_integrators.c — every integration method the engine offers reaches the same answer.
 *
 * The paper robot (the embedded scenario, open loop, no wind) settles for 2 s and starts along its
 * figure-eight; over the first 10 s the platform's position and attitude are compared at every output
 * row with a reference computed by the built-in Dormand-Prince at a tolerance 1e4 times tighter. Each
 * method (arkode-dp45: ARKODE's ERK with the same tableau; rk43: the built-in RK4 with its third-order estimate;
 * dirk: ARKODE's SDIRK; bdf: CVODE) at
 * rtol = atol = 1e-7 must agree within 1e-6 m and 1e-6 rad: ten times its tolerance, a bound on the
 * global error of an adaptive method over a few periods of a damped problem. The same run with
 * sampled inputs (the method restarts at every 1 ms sample) is checked too.
 */
#include <stdlib.h>
#include <string.h>

#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr_test.h"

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

/* Runs the paper robot open loop with the given method and tolerance; returns the rows (pose columns 1..6). */
static double *run(const char *method, double tol, int sampled, long *n_rows, int *n_cols)
{
    char m_set[64], r_set[64], a_set[64], s_set[64];
    snprintf(m_set, sizeof m_set, "simulation.method=%s", method);
    snprintf(r_set, sizeof r_set, "simulation.rtol=%g", tol);
    snprintf(a_set, sizeof a_set, "simulation.atol=%g", tol);
    snprintf(s_set, sizeof s_set, "simulation.sampled_inputs=%s", sampled ? "true" : "false");
    const char *sets[] = {m_set, r_set, a_set, s_set, "simulation.duration=10", "output.rate=25",
                          "control.enabled=false", "wind.enabled=false", "damper.enabled=false"};
    cdpr_scenario sc;
    const char *yaml = cdpr_paper_scenario_yaml();
    assert_int_equal(cdpr_scenario_load_string("paper", yaml, strlen(yaml), sets, 9, &sc, diag, NULL), CDPR_OK);
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    assert_int_equal(cdpr_model_create(&sc.robot, &m, err, sizeof err), CDPR_OK);
    assert_int_equal(cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err), CDPR_OK);
    cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
    cdpr_sim *s = NULL;
    assert_int_equal(cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, issue, NULL), CDPR_OK);
    *n_cols = cdpr_sim_columns(s, NULL);
    *n_rows = cdpr_sim_row_count(s);
    double *rows = malloc(sizeof(double) * (size_t)(*n_rows * *n_cols));
    assert_non_null(rows);
    for (long k = 0; k < *n_rows; ++k) assert_int_equal(cdpr_sim_next_row(s, rows + k * *n_cols), CDPR_OK);
    cdpr_sim_stats st = cdpr_sim_get_stats(s);
    /* the counters add up over every restart and count every evaluation (Jacobians included) */
    assert_true(st.steps > 0 && st.rhs_evals >= st.steps);
    print_message("%-12s rtol %-6g %s: %ld steps, %ld right-hand sides\n", method, tol, sampled ? "sampled" : "smooth ",
                  st.steps, st.rhs_evals);
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return rows;
}

static void compare(const char *method, int sampled)
{
    long nr, nr_ref;
    int nc, nc_ref;
    double *ref = run("dp45", 1e-11, sampled, &nr_ref, &nc_ref);
    double *got = run(method, 1e-7, sampled, &nr, &nc);
    assert_int_equal(nr, nr_ref);
    assert_int_equal(nc, nc_ref);
    double worst_p = 0.0, worst_a = 0.0, moved = 0.0;
    for (long k = 0; k < nr; ++k) {
        for (int c = 1; c <= 3; ++c) worst_p = fmax(worst_p, fabs(got[k * nc + c] - ref[k * nc + c]));
        for (int c = 4; c <= 6; ++c) worst_a = fmax(worst_a, fabs(got[k * nc + c] - ref[k * nc + c]));
        moved = fmax(moved, hypot(ref[k * nc + 1] - ref[1], ref[k * nc + 2] - ref[2]));
    }
    print_message("%-12s %s: max |position - reference| %.3g m, |attitude - reference| %.3g rad (the platform moves %.3f m)\n",
                  method, sampled ? "sampled" : "smooth ", worst_p, worst_a, moved);
    assert_true(moved > 0.1); /* the comparison is over a real motion */
    assert_true(worst_p < 1e-6);
    assert_true(worst_a < 1e-6);
    free(ref);
    free(got);
}

static void test_dp45(void **state) { (void)state; compare("dp45", 0); }
static void test_arkode_dp45(void **state) { (void)state; compare("arkode-dp45", 0); }
static void test_dirk(void **state) { (void)state; compare("dirk", 0); }
static void test_bdf(void **state) { (void)state; compare("bdf", 0); }
static void test_dp45_sampled(void **state) { (void)state; compare("dp45", 1); }
static void test_arkode_dp45_sampled(void **state) { (void)state; compare("arkode-dp45", 1); }
static void test_dirk_sampled(void **state) { (void)state; compare("dirk", 1); }
static void test_bdf_sampled(void **state) { (void)state; compare("bdf", 1); }
static void test_rk43(void **state) { (void)state; compare("rk43", 0); }
static void test_rk43_sampled(void **state) { (void)state; compare("rk43", 1); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dp45),         cmocka_unit_test(test_arkode_dp45),         cmocka_unit_test(test_dirk),
        cmocka_unit_test(test_bdf),          cmocka_unit_test(test_dp45_sampled),        cmocka_unit_test(test_arkode_dp45_sampled),
        cmocka_unit_test(test_rk43),         cmocka_unit_test(test_rk43_sampled),
        cmocka_unit_test(test_dirk_sampled), cmocka_unit_test(test_bdf_sampled),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

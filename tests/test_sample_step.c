/* test_sample_step.c — what the engine saves per 1 kHz sample is exact, and the integrators' counters are true.
 *
 * 1. The plant at a sample instant is taken from the integrator's last stage (the first-same-as-last
 *    evaluation at the sample) instead of being evaluated again: the run with that reuse switched off
 *    (sim_internal.h's stage_reuse) gives the same bytes in every row of the final configuration (wind,
 *    noisy sensors, damper, closed loop), and a counting load block sees exactly one evaluation less per
 *    sample.
 * 2. Counters: every method's right-hand-side count equals the calls a counting right-hand side saw
 *    (SUNDIALS' finite-difference Jacobians included), summed over restarts at every sample; for the
 *    built-in methods also a hand count: one evaluation per restart plus six (dp45) or four (rk43) per
 *    attempted step.
 * 3. The cheaper method of the 1 ms steps (rk43: classical RK4, third-order first-same-as-last estimate) has
 *    the order it claims: on a linear system with a closed-form solution, halving a fixed step divides the
 *    error by 2^4 (Dormand-Prince's by 2^5); `auto` picks it exactly when every sample (100 Hz or more) stops
 *    the integrator;
 *    and the closed loop it integrates stays within the tolerance (1e-6 m, 1e-6 rad) of Dormand-Prince's.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/block.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr_test.h"
#include "sim/dopri.h"
#include "sim/integrator.h"
#include "sim/sim_internal.h"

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

/* A block with a zero load that counts its calls: one per evaluation of the plant's inputs. */
typedef struct counter_block {
    long *calls;
} counter_block;

static void counter_load(const void *self, const cdpr_sim *sim, double t, const double *y, cdpr_plant_inputs *in)
{
    (void)sim, (void)t, (void)y, (void)in;
    const counter_block *b = self;
    ++*b->calls;
}

static const cdpr_block_ops counter_ops = {.name = "counter", .stage = CDPR_STAGE_OBSERVE, .load = counter_load};

typedef struct run_result {
    double *rows;
    long n_rows, load_calls, samples, rhs;
    int n_cols;
} run_result;

static run_result run_final(int reuse, const char *method)
{
    char m_set[64];
    snprintf(m_set, sizeof m_set, "simulation.method=%s", method);
    const char *sets[] = {"simulation.duration=3", "output.rate=100", m_set};
    cdpr_scenario sc;
    const char *yaml = cdpr_paper_scenario_yaml();
    assert_int_equal(cdpr_scenario_load_string("paper", yaml, strlen(yaml), sets, 3, &sc, diag, NULL), CDPR_OK);
    assert_true(sc.control.enabled && sc.wind.enabled && sc.robot.damper.enabled && !sc.sensors.ideal);
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    assert_int_equal(cdpr_model_create(&sc.robot, &m, err, sizeof err), CDPR_OK);
    assert_int_equal(cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err), CDPR_OK);
    run_result r = {0};
    counter_block cb = {&r.load_calls};
    cdpr_block blocks[1] = {{&counter_ops, &cb}};
    cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
    mods.blocks = blocks;
    mods.n_blocks = 1;
    cdpr_sim *s = NULL;
    assert_int_equal(cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, issue, NULL), CDPR_OK);
    assert_int_equal(s->stage_reuse, 1); /* the paper robot has no sagging cable */
    s->stage_reuse = reuse;
    r.load_calls = 0;
    r.n_cols = cdpr_sim_columns(s, NULL);
    r.n_rows = cdpr_sim_row_count(s);
    r.rows = malloc(sizeof(double) * (size_t)(r.n_rows * r.n_cols));
    assert_non_null(r.rows);
    for (long k = 0; k < r.n_rows; ++k) assert_int_equal(cdpr_sim_next_row(s, r.rows + k * r.n_cols), CDPR_OK);
    cdpr_sim_stats st = cdpr_sim_get_stats(s);
    r.samples = st.samples;
    r.rhs = st.rhs_evals;
    /* the plant counts its own right-hand sides: the integrator's counter must agree */
    assert_int_equal(st.rhs_evals, s->work->evaluations + s->data->evaluations);
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return r;
}

static void check_reuse(const char *method)
{
    run_result a = run_final(1, method), b = run_final(0, method);
    assert_int_equal(a.n_rows, b.n_rows);
    assert_int_equal(a.n_cols, b.n_cols);
    assert_int_equal(a.rhs, b.rhs);
    assert_int_equal(a.samples, b.samples);
    assert_true(a.samples >= 2999); /* 1 kHz over 3 s */
    long differ = 0;
    for (long k = 0; k < a.n_rows * a.n_cols; ++k) differ += memcmp(&a.rows[k], &b.rows[k], sizeof(double)) != 0;
    print_message("%s: %ld samples, %ld right-hand sides; input evaluations %ld with the last stage reused, %ld without; "
                  "%ld of %ld cells differ\n",
                  method, a.samples, a.rhs, a.load_calls, b.load_calls, differ, a.n_rows * a.n_cols);
    assert_int_equal(differ, 0);
    /* the built-in methods end every sample interval on their first-same-as-last stage at the sample instant,
     * so every sample's plant comes from it; a SUNDIALS method's last evaluation is not at the final
     * state, so nothing is reused and nothing changes */
    if (strcmp(method, "dp45") == 0 || strcmp(method, "rk43") == 0) assert_int_equal(b.load_calls - a.load_calls, a.samples);
    else assert_true(b.load_calls - a.load_calls >= 0);
    free(a.rows);
    free(b.rows);
}

static void test_stage_reuse_dp45(void **state) { (void)state; check_reuse("dp45"); }
static void test_stage_reuse_bdf(void **state) { (void)state; check_reuse("bdf"); }
static void test_stage_reuse_rk43(void **state) { (void)state; check_reuse("rk43"); }

/* ---- counters on a small case: y' = -y + u, u piecewise constant, restarted at every sample ---- */

typedef struct small_ode {
    long calls;
    double u;
} small_ode;

static int small_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    small_ode *o = user;
    o->calls++;
    ydot[0] = -y[0] + o->u;
    ydot[1] = y[0] - 2.0 * y[1];
    return 0;
}

static void check_counters(cdpr_method method)
{
    small_ode o = {0, 1.0};
    double y[2] = {0.0, 0.0};
    cdpr_integrator_opts opts = {method, 1e-6, 1e-8, 0.0, 0.0};
    char err[256];
    cdpr_integrator *it = cdpr_integrator_create(&opts, 2, 0.0, y, small_rhs, &o, err, sizeof err);
    assert_non_null(it);
    const int samples = 40;
    const double dt = 0.05;
    for (int k = 1; k <= samples; ++k) {
        assert_int_equal(cdpr_integrator_advance_to(it, k * dt, y), 0);
        o.u = (k % 2) ? -1.0 : 2.0; /* a jump: restart */
        assert_int_equal(cdpr_integrator_reset(it, k * dt, y), 0);
    }
    long steps, rhs, fails;
    cdpr_integrator_stats(it, &steps, &rhs, &fails);
    print_message("%s: %ld steps, %ld rejected, %ld right-hand sides counted, %ld called\n", cdpr_method_name(method),
                  steps, fails, rhs, o.calls);
    assert_true(steps >= samples);
    assert_int_equal(rhs, o.calls);
    /* one derivative per restart (and at the start), then six or four per attempted step */
    if (method == CDPR_METHOD_DP45) assert_int_equal(rhs, samples + 6 * (steps + fails));
    if (method == CDPR_METHOD_RK43) assert_int_equal(rhs, samples + 4 * (steps + fails));
    cdpr_integrator_destroy(it);
}

static void test_counters_dp45(void **state) { (void)state; check_counters(CDPR_METHOD_DP45); }
static void test_counters_arkode(void **state) { (void)state; check_counters(CDPR_METHOD_ARK_DP45); }
static void test_counters_dirk(void **state) { (void)state; check_counters(CDPR_METHOD_DIRK); }
static void test_counters_bdf(void **state) { (void)state; check_counters(CDPR_METHOD_BDF); }
static void test_counters_rk43(void **state) { (void)state; check_counters(CDPR_METHOD_RK43); }

/* ---- the order of each built-in pair: fixed steps on the small system, u = 1, from rest ---- */

/* |y(1) - exact| with steps of h (the tolerance so loose that no step is refused or shortened). */
static double fixed_step_error(cdpr_erk_tableau tab, double h)
{
    small_ode o = {0, 1.0};
    double y[2] = {0.0, 0.0};
    cdpr_dopri *d = cdpr_dopri_create(tab, 2, 0.0, y, 1.0, 1.0, h, h, small_rhs, &o);
    assert_non_null(d);
    assert_int_equal(cdpr_dopri_advance_to(d, 1.0, y), 0);
    long steps, rhs, rejected;
    cdpr_dopri_stats(d, &steps, &rhs, &rejected);
    assert_int_equal(rejected, 0);
    assert_true(labs(steps - lround(1.0 / h)) <= 1);
    cdpr_dopri_destroy(d);
    /* y0' = 1 - y0, y1' = y0 - 2 y1: y0 = 1 - e^-t, y1 = 1/2 - e^-t + e^-2t / 2 */
    double e1 = exp(-1.0), y0 = 1.0 - e1, y1 = 0.5 - e1 + 0.5 * exp(-2.0);
    return fmax(fabs(y[0] - y0), fabs(y[1] - y1));
}

static void check_order(cdpr_erk_tableau tab, int order)
{
    double e1 = fixed_step_error(tab, 0.1), e2 = fixed_step_error(tab, 0.05), e3 = fixed_step_error(tab, 0.025);
    double p1 = log2(e1 / e2), p2 = log2(e2 / e3);
    print_message("order %d pair: errors %.3g, %.3g, %.3g at h = 0.1, 0.05, 0.025: observed orders %.2f, %.2f\n", order, e1,
                  e2, e3, p1, p2);
    assert_true(fabs(p1 - order) < 0.3);
    assert_true(fabs(p2 - order) < 0.3);
}

static void test_order_rk43(void **state) { (void)state; check_order(CDPR_ERK_RK43, 4); }
static void test_order_dp54(void **state) { (void)state; check_order(CDPR_ERK_DP54, 5); }

/* ---- auto, and the closed loop with rk43 against dp45 ---- */

static cdpr_sim *make_sim(const char *const *extra, int n_extra, cdpr_scenario *sc, cdpr_model **m, cdpr_trajectory **tr)
{
    const char *sets[8] = {"simulation.duration=20", "output.rate=50"};
    int n = 2;
    for (int k = 0; k < n_extra; ++k) sets[n++] = extra[k];
    const char *yaml = cdpr_paper_scenario_yaml();
    assert_int_equal(cdpr_scenario_load_string("paper", yaml, strlen(yaml), sets, n, sc, diag, NULL), CDPR_OK);
    char err[256];
    assert_int_equal(cdpr_model_create(&sc->robot, m, err, sizeof err), CDPR_OK);
    assert_int_equal(cdpr_trajectory_create(&sc->trajectory, tr, err, sizeof err), CDPR_OK);
    cdpr_sim_modules mods = cdpr_scenario_modules(sc);
    cdpr_sim *s = NULL;
    assert_int_equal(cdpr_sim_create_with(*m, *tr, &sc->simulation, &sc->output, &mods, &s, issue, NULL), CDPR_OK);
    return s;
}

static void free_sim(cdpr_sim *s, cdpr_scenario *sc, cdpr_model *m, cdpr_trajectory *tr)
{
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(sc);
}

static cdpr_method auto_method(const char *const *extra, int n_extra)
{
    cdpr_scenario sc;
    cdpr_model *m;
    cdpr_trajectory *tr;
    cdpr_sim *s = make_sim(extra, n_extra, &sc, &m, &tr);
    assert_int_equal(sc.simulation.method, CDPR_METHOD_AUTO); /* the embedded scenario's and the default */
    cdpr_method got = cdpr_sim_method(s);
    free_sim(s, &sc, m, tr);
    return got;
}

static void test_auto(void **state)
{
    (void)state;
    assert_int_equal(cdpr_default_sim_def().method, CDPR_METHOD_AUTO);
    const char *closed[] = {"control.enabled=true"};
    const char *open[] = {"control.enabled=false", "simulation.sampled_inputs=false"};
    const char *held[] = {"control.enabled=false", "simulation.sampled_inputs=true"};
    assert_int_equal(auto_method(closed, 1), CDPR_METHOD_RK43);
    assert_int_equal(auto_method(open, 2), CDPR_METHOD_DP45);
    assert_int_equal(auto_method(held, 2), CDPR_METHOD_RK43);
    const char *slow[] = {"control.enabled=true", "simulation.sample_rate=50"};
    assert_int_equal(auto_method(slow, 2), CDPR_METHOD_DP45); /* samples too far apart to cap the step */
    assert_string_equal(cdpr_method_name(CDPR_METHOD_RK43), "rk43");
    cdpr_method m;
    assert_int_equal(cdpr_method_from_name("auto", &m), 0);
    assert_int_equal(m, CDPR_METHOD_AUTO);
}

static double *closed_rows(const char *method, long *n_rows, int *n_cols, long *rhs)
{
    char m_set[64];
    snprintf(m_set, sizeof m_set, "simulation.method=%s", method);
    const char *extra[] = {m_set, "sensors.ideal=true", "control.enabled=true", "wind.enabled=true", "damper.enabled=true"};
    cdpr_scenario sc;
    cdpr_model *m;
    cdpr_trajectory *tr;
    cdpr_sim *s = make_sim(extra, 5, &sc, &m, &tr);
    *n_cols = cdpr_sim_columns(s, NULL);
    *n_rows = cdpr_sim_row_count(s);
    double *rows = malloc(sizeof(double) * (size_t)(*n_rows * *n_cols));
    assert_non_null(rows);
    for (long k = 0; k < *n_rows; ++k) assert_int_equal(cdpr_sim_next_row(s, rows + k * *n_cols), CDPR_OK);
    *rhs = cdpr_sim_get_stats(s).rhs_evals;
    free_sim(s, &sc, m, tr);
    return rows;
}

static void test_closed_loop_rk43_against_dp45(void **state)
{
    (void)state;
    long na, nb, ra, rb;
    int ca, cb;
    double *a = closed_rows("dp45", &na, &ca, &ra), *b = closed_rows("rk43", &nb, &cb, &rb);
    assert_int_equal(na, nb);
    assert_int_equal(ca, cb);
    double dp = 0.0, da = 0.0;
    for (long k = 0; k < na; ++k) {
        for (int c = 1; c <= 3; ++c) dp = fmax(dp, fabs(a[k * ca + c] - b[k * ca + c]));
        for (int c = 4; c <= 6; ++c) da = fmax(da, fabs(a[k * ca + c] - b[k * ca + c]));
    }
    print_message("closed loop with wind and damper, 20 s: rk43 (%ld evaluations) against dp45 (%ld): max |position "
                  "difference| %.3g m, |attitude difference| %.3g rad\n", rb, ra, dp, da);
    assert_true(7 * rb < 5 * ra + 10 * 1000); /* five evaluations a sample against seven */
    assert_true(dp < 1e-6 && da < 1e-6);
    free(a);
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stage_reuse_dp45), cmocka_unit_test(test_stage_reuse_bdf),
        cmocka_unit_test(test_stage_reuse_rk43),
        cmocka_unit_test(test_counters_dp45),    cmocka_unit_test(test_counters_arkode),
        cmocka_unit_test(test_counters_dirk),    cmocka_unit_test(test_counters_bdf),
        cmocka_unit_test(test_counters_rk43),    cmocka_unit_test(test_order_rk43),
        cmocka_unit_test(test_order_dp54),       cmocka_unit_test(test_auto),
        cmocka_unit_test(test_closed_loop_rk43_against_dp45),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

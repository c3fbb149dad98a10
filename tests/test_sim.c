/* test_sim.c — the simulation engine on the square test robot holding (0, 0, 4).
 *
 *  - released slightly off its static equilibrium, the damped robot (cable viscosity of eq. 4 and
 *    media damping of eq. 5) comes to rest there: the static residual (cdpr_static_residual) of the
 *    final state is below 1e-6 of the weight and its pose matches cdpr_static_equilibrium's to 1e-6 m;
 *  - the same run twice gives byte-identical rows;
 *  - for a hold the inputs are constant, so holding them between samples (sampled_inputs) changes
 *    nothing: the rest-length columns are identical and the motion agrees to the integration accuracy.
 */
#include <stdlib.h>
#include <string.h>

#include "cdpr/plant.h"
#include "cdpr/sim.h"
#include "cdpr/statics.h"
#include "cdpr/trajectory.h"
#include "cdpr_test.h"
#include "test_robots.h"

typedef struct fixture {
    test_robot robot;
    cdpr_model *model;
    cdpr_trajectory *traj;
    cdpr_pose eq; /* the static equilibrium the default start finds */
    /* the run with continuous inputs, made once and shared by the tests */
    double *rows, y_end[CDPR_NY], l0_end[8];
    long n_rows;
    int n_cols, rest_cols[8];
} fixture;

static void print_issue(void *user, const char *path, const char *message)
{
    (void)user;
    print_error("%s: %s\n", path, message);
}

static cdpr_sim_def base_def(void)
{
    cdpr_sim_def sd = cdpr_default_sim_def();
    sd.duration = 20.0;
    sd.rtol = 1e-8;
    sd.atol = 1e-10;
    sd.rest_mode = CDPR_REST_PRETENSION;
    sd.pretension_upper = 2000.0;
    sd.pretension_lower = 2000.0;
    return sd;
}

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    test_square_robot(&f->robot, 0); /* flexible towers */
    /* Media damping (eq. 5's D). The cables' viscosity alone leaves two modes nearly undamped at this
     * pose: a sway-rocking mode (x with pitch, y with roll) during which the cable lengths barely
     * change, and, with the towers in series with the cables, the vertical mode (zeta ~ 1 %). */
    f->robot.def.damping_linear = 1000.0;  /* N s/m */
    f->robot.def.damping_angular = 200.0;  /* N m s/rad */
    f->model = test_build(&f->robot);
    cdpr_trajectory_def td = cdpr_default_trajectory_def();
    td.kind = CDPR_TRAJ_HOLD;
    td.center = cdpr_v3(0, 0, 4);
    char err[256] = "";
    assert_int_equal(cdpr_trajectory_create(&td, &f->traj, err, sizeof err), CDPR_OK);
    /* the engine's own start: static equilibrium under the commanded rest lengths */
    cdpr_sim_def sd = base_def();
    cdpr_output_def od = cdpr_default_output_def();
    cdpr_sim *sim = NULL;
    assert_int_equal(cdpr_sim_create(f->model, f->traj, &sd, &od, &sim, print_issue, NULL), CDPR_OK);
    f->eq = cdpr_plant_pose(f->model, cdpr_sim_state(sim));
    cdpr_sim_destroy(sim);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    free(f->rows);
    cdpr_trajectory_destroy(f->traj);
    cdpr_model_destroy(f->model);
    free(f);
    return 0;
}

/* Runs a simulation released from the equilibrium displaced by (1, -0.5, 0.8) mm and
 * (0.5, -0.3, 1) mrad; returns all rows (rows x cols, caller frees) and the final state. */
static double *run(const fixture *f, int sampled, long *n_rows, int *n_cols, double *y_end, double *l0_end,
                   int *rest_cols)
{
    cdpr_sim_def sd = base_def();
    sd.sampled_inputs = sampled;
    sd.initial_state_given = 1;
    const double d[6] = {1e-3, -5e-4, 8e-4, 5e-4, -3e-4, 1e-3};
    sd.initial_pose[0] = f->eq.p.x + d[0];
    sd.initial_pose[1] = f->eq.p.y + d[1];
    sd.initial_pose[2] = f->eq.p.z + d[2];
    for (int k = 0; k < 3; ++k) sd.initial_pose[3 + k] = f->eq.rpy[k] + d[3 + k];
    cdpr_output_def od = cdpr_default_output_def();
    cdpr_sim *sim = NULL;
    assert_int_equal(cdpr_sim_create(f->model, f->traj, &sd, &od, &sim, print_issue, NULL), CDPR_OK);
    long nr = cdpr_sim_row_count(sim);
    const char *const *names;
    int nc = cdpr_sim_columns(sim, &names);
    if (rest_cols) {
        int n = 0;
        for (int c = 0; c < nc; ++c) {
            size_t len = strlen(names[c]);
            if (len > 12 && strcmp(names[c] + len - 12, "_rest_length") == 0 && n < 8) rest_cols[n++] = c;
        }
        assert_int_equal(n, 8);
        assert_string_equal(names[1], "x");
        assert_string_equal(names[6], "yaw");
    }
    double *rows = calloc((size_t)(nr * nc), sizeof(double));
    for (long k = 0; k < nr; ++k) {
        cdpr_status st = cdpr_sim_next_row(sim, rows + k * nc);
        if (st != CDPR_OK) print_error("row %ld: %s\n", k, cdpr_sim_error(sim));
        assert_int_equal(st, CDPR_OK);
    }
    assert_int_equal(cdpr_sim_next_row(sim, rows), CDPR_ERR_RANGE);
    memcpy(y_end, cdpr_sim_state(sim), sizeof(double) * CDPR_NY);
    memcpy(l0_end, cdpr_sim_rest_lengths(sim), sizeof(double) * (size_t)f->model->n_cables);
    cdpr_sim_stats stats = cdpr_sim_get_stats(sim);
    print_message("run (sampled_inputs %d): %ld rows, %ld steps, %ld rhs, %ld resets, %ld samples\n", sampled, nr,
                  stats.steps, stats.rhs_evals, stats.resets, stats.samples);
    cdpr_sim_destroy(sim);
    *n_rows = nr;
    *n_cols = nc;
    return rows;
}

/* The shared continuous-input run. */
static void continuous_run(fixture *f)
{
    if (!f->rows) f->rows = run(f, 0, &f->n_rows, &f->n_cols, f->y_end, f->l0_end, f->rest_cols);
}

static void test_hold_comes_to_rest_in_equilibrium(void **state)
{
    fixture *f = *state;
    const cdpr_model *m = f->model;
    continuous_run(f);
    int nc = f->n_cols;
    const double *rows = f->rows, *y = f->y_end, *l0 = f->l0_end;
    /* it did move: the first second swings by about the initial displacement */
    double swing = 0.0;
    for (long k = 0; k < 100; ++k) swing = fmax(swing, fabs(rows[k * nc + 3] - f->eq.p.z));
    assert_true(swing > 5e-4);
    /* at rest */
    double v = cdpr_v3_norm(cdpr_v3(y[7], y[8], y[9])), om = cdpr_v3_norm(cdpr_v3(y[10], y[11], y[12]));
    /* in equilibrium: the net wrench at the final pose, at rest, under the rest lengths in force */
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose p_end = cdpr_plant_pose(m, y), eq;
    double res[6], weight = 350.0 * 9.81, r = 0.0;
    assert_int_equal(cdpr_static_residual(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), p_end, res), 0);
    for (int k = 0; k < 6; ++k) r = fmax(r, fabs(res[k]) / weight);
    /* and where the static solver puts it */
    cdpr_pose guess = {cdpr_v3(0, 0, 4), {0, 0, 0}};
    double rel;
    assert_int_equal(cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), guess, &eq, &rel), CDPR_OK);
    double dp = cdpr_v3_norm(cdpr_v3_sub(p_end.p, eq.p));
    double da = fmax(fabs(p_end.rpy[0] - eq.rpy[0]), fmax(fabs(p_end.rpy[1] - eq.rpy[1]), fabs(p_end.rpy[2] - eq.rpy[2])));
    print_message("after 20 s: |v| = %.2g m/s, |w| = %.2g rad/s, residual %.2g of the weight, %.2g m and %.2g rad from "
                  "the static equilibrium (sag %.3f mm), initial swing %.3g m\n", v, om, r, dp, da, 1e3 * (4.0 - eq.p.z),
                  swing);
    assert_true(r < 1e-6);
    assert_true(dp < 1e-6);
    assert_true(da < 1e-6);
    assert_true(v < 1e-6 && om < 1e-6);
    cdpr_plant_work_destroy(w);
}

static void test_same_run_twice_identical(void **state)
{
    fixture *f = *state;
    continuous_run(f);
    long n2;
    int c2;
    double y2[CDPR_NY], l2[8];
    double *b = run(f, 0, &n2, &c2, y2, l2, NULL);
    int same = n2 == f->n_rows && c2 == f->n_cols &&
               memcmp(f->rows, b, sizeof(double) * (size_t)(n2 * c2)) == 0 && memcmp(f->y_end, y2, sizeof y2) == 0;
    free(b);
    assert_true(same);
}

static void test_sampled_inputs_change_nothing_on_hold(void **state)
{
    fixture *f = *state;
    continuous_run(f);
    long n1 = f->n_rows, n2;
    int c1 = f->n_cols, c2;
    const int *rc = f->rest_cols;
    const double *a = f->rows, *y1 = f->y_end, *l1 = f->l0_end;
    double y2[CDPR_NY], l2[8];
    double *b = run(f, 1, &n2, &c2, y2, l2, NULL);
    assert_int_equal(n1, n2);
    assert_int_equal(c1, c2);
    /* the inputs: identical in every row */
    int same_inputs = 1;
    for (long k = 0; k < n1; ++k)
        for (int i = 0; i < 8; ++i) same_inputs = same_inputs && a[k * c1 + rc[i]] == b[k * c1 + rc[i]];
    assert_true(same_inputs);
    assert_int_equal(memcmp(l1, l2, sizeof l2), 0);
    /* the motion: the two runs step differently (sampled stops at every 1 ms sample), so they agree
     * to the integration accuracy (rtol 1e-8), far below the 1 mm swing */
    double dpos = 0.0, dang = 0.0;
    for (long k = 0; k < n1; ++k) {
        for (int c = 1; c <= 3; ++c) dpos = fmax(dpos, fabs(a[k * c1 + c] - b[k * c1 + c]));
        for (int c = 4; c <= 6; ++c) dang = fmax(dang, fabs(a[k * c1 + c] - b[k * c1 + c]));
    }
    /* both end at rest at the same equilibrium: centre of mass and attitude agree, and the leftover
     * velocities are at the integrator's noise floor (atol 1e-10) */
    double dend = 0.0, vmax = 0.0;
    for (int k = 0; k < 7; ++k) dend = fmax(dend, fabs(y1[k] - y2[k]));
    for (int k = 7; k < 13; ++k) vmax = fmax(vmax, fmax(fabs(y1[k]), fabs(y2[k])));
    print_message("sampled vs continuous inputs: rest lengths identical; largest pose difference %.2g m, %.2g rad; "
                  "final positions/attitudes differ by %.2g, largest final velocity %.2g\n", dpos, dang, dend, vmax);
    assert_true(dpos < 1e-8);
    assert_true(dang < 1e-8);
    assert_true(dend < 1e-9);
    free(b);
    assert_true(vmax < 1e-8);
}

/* On a hold the commanded rest lengths are one constant: the table must give exactly the same
 * numbers at every instant, so a sampled-input run never sees an input change (no integrator restart). */
static void test_hold_inputs_are_constant(void **state)
{
    fixture *f = *state;
    cdpr_sim_def sd = base_def();
    sd.duration = 2.0;
    sd.sampled_inputs = 1;
    cdpr_output_def od = cdpr_default_output_def();
    cdpr_sim *sim = NULL;
    assert_int_equal(cdpr_sim_create(f->model, f->traj, &sd, &od, &sim, print_issue, NULL), CDPR_OK);
    double l00[8], l0[8], rate[8], worst = 0.0, worst_rate = 0.0;
    cdpr_sim_commanded_rest_lengths(sim, 0.0, l00, NULL);
    int differing = 0;
    for (int k = 0; k <= 2000; ++k) {
        cdpr_sim_commanded_rest_lengths(sim, 1e-3 * k, l0, rate);
        int d = 0;
        for (int i = 0; i < 8; ++i) {
            worst = fmax(worst, fabs(l0[i] - l00[i]));
            worst_rate = fmax(worst_rate, fabs(rate[i]));
            d |= l0[i] != l00[i];
        }
        differing += d;
    }
    int nc = cdpr_sim_columns(sim, NULL);
    double *row = malloc(sizeof(double) * (size_t)nc);
    while (cdpr_sim_next_row(sim, row) == CDPR_OK) {
    }
    cdpr_sim_stats st = cdpr_sim_get_stats(sim);
    print_message("hold: commanded rest lengths differ from t = 0 at %d of 2001 instants (by up to %.2g m), rate up to "
                  "%.2g m/s; sampled run: %ld restarts in %ld samples\n", differing, worst, worst_rate, st.resets,
                  st.samples);
    free(row);
    cdpr_sim_destroy(sim);
    assert_int_equal(differing, 0);
    assert_true(worst_rate == 0.0);
    assert_int_equal(st.resets, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hold_comes_to_rest_in_equilibrium),
        cmocka_unit_test(test_same_run_twice_identical),
        cmocka_unit_test(test_sampled_inputs_change_nothing_on_hold),
        cmocka_unit_test(test_hold_inputs_are_constant),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}

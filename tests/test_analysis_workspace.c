/* test_analysis_workspace.c — the workspace against regions known in closed form:
 *  - the volume and surface meter on a sphere: 4/3 pi R^3 and 4 pi R^2;
 *  - a point mass on four cables to the corners of a regular tetrahedron, without gravity, tensions in
 *    [1, 1e6] N: it can be held (at zero wrench) exactly inside the tetrahedron, volume (8/3) s^3 and
 *    surface 8 sqrt(3) s^2 for the corners (+-s, +-s, +-s) with an even number of minus signs;
 *  - the same results on one thread and on several, and the capacity margin's sign agreeing with the
 *    wrench-feasible class on the square test robot. */
#include <stdlib.h>
#include <string.h>

#include "cdpr/workspace.h"
#include "test_analysis_robots.h"

static void test_meter_sphere(void **state)
{
    (void)state;
    const double R = 1.0;
    for (int pass = 0; pass < 2; ++pass) {
        double h = pass ? 0.05 : 0.1;
        int n = (int)floor(3.0 / h + 1e-9) + 1; /* the box [-1.5, 1.5]^3 */
        cdpr_ws_meter *mt = cdpr_ws_meter_create(n, n, n, h);
        assert_non_null(mt);
        double *layer = malloc(sizeof(double) * (size_t)(n * n));
        for (int iz = 0; iz < n; ++iz) {
            for (int iy = 0; iy < n; ++iy)
                for (int ix = 0; ix < n; ++ix) {
                    double x = -1.5 + ix * h, y = -1.5 + iy * h, z = -1.5 + iz * h;
                    layer[ix + n * iy] = R - sqrt(x * x + y * y + z * z);
                }
            cdpr_ws_meter_add(mt, layer);
        }
        cdpr_ws_measure ms = cdpr_ws_meter_result(mt);
        double V = 4.0 / 3.0 * TEST_PI, S = 4.0 * TEST_PI;
        print_message("sphere, h %.2f: volume %.5f (exact %.5f), surface %.5f (exact %.5f)\n", h, ms.volume_voxel, V,
                      ms.surface, S);
        assert_near(ms.volume_voxel, V, 4.0 * h / R * V);
        assert_near(ms.surface, S, 0.015 * S); /* on average over orientations: within 1 % */
        assert_false(ms.touches_box);
        free(layer);
        cdpr_ws_meter_destroy(mt);
    }
}

static void tetrahedron(test_robot *r, double s)
{
    cdpr_vec3 a[4] = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
    test_point_mass_robot(r, 4, a, 1.0, 1e6, cdpr_v3(0, 0, 0));
}

static void measure_tetra(double s, double h, cdpr_ws_measure *rigid, int threads)
{
    test_robot r;
    tetrahedron(&r, s);
    cdpr_model *m = test_build(&r);
    cdpr_workspace_def def = cdpr_default_workspace_def();
    def.threads = threads;
    def.distribution.method = CDPR_TD_MIN_NORM;
    cdpr_workspace *ws = NULL;
    char err[200];
    assert_int_equal(cdpr_workspace_create(m, &def, &ws, err, sizeof err), CDPR_OK);
    double lo = -1.2 * s;
    int n = (int)floor(2.4 * s / h + 1e-9) + 1;
    cdpr_ws_meter *mt = cdpr_ws_meter_create(n, n, n, h);
    cdpr_pose *P = malloc(sizeof *P * (size_t)(n * n));
    cdpr_ws_point *o = malloc(sizeof *o * (size_t)(n * n));
    double *field = malloc(sizeof(double) * (size_t)(n * n));
    long inside = 0;
    for (int iz = 0; iz < n; ++iz) {
        for (int iy = 0; iy < n; ++iy)
            for (int ix = 0; ix < n; ++ix)
                P[ix + n * iy] = (cdpr_pose){cdpr_v3(lo + (ix + 0.37) * h, lo + (iy + 0.21) * h, lo + (iz + 0.53) * h), {0, 0, 0}};
        assert_int_equal(cdpr_workspace_eval(ws, P, (long)n * n, o), 0);
        for (long k = 0; k < (long)n * n; ++k) {
            int feas = (o[k].flags & CDPR_WS_FEASIBLE) != 0;
            inside += feas;
            /* the class by its definition: inside the tetrahedron (the four face planes) */
            cdpr_vec3 p = P[k].p;
            int in_tetra = (-p.x - p.y - p.z <= s) && (-p.x + p.y + p.z <= s) && (p.x - p.y + p.z <= s) && (p.x + p.y - p.z <= s);
            double face = fmin(fmin(s + p.x + p.y + p.z, s + p.x - p.y - p.z), fmin(s - p.x + p.y - p.z, s - p.x - p.y + p.z));
            if (fabs(face) > 1e-4 * s) assert_int_equal(feas, in_tetra);
            field[k] = feas ? 1.0 : -1.0; /* the indicator, as cdpr workspace measures every class */
        }
        cdpr_ws_meter_add(mt, field);
    }
    *rigid = cdpr_ws_meter_result(mt);
    assert_int_equal(rigid->count, inside);
    free(P);
    free(o);
    free(field);
    cdpr_ws_meter_destroy(mt);
    cdpr_workspace_destroy(ws);
    cdpr_model_destroy(m);
}

static void test_tetrahedron_volume(void **state)
{
    (void)state;
    const double s = 1.0, V = 8.0 / 3.0 * s * s * s, S = 8.0 * sqrt(3.0) * s * s;
    cdpr_ws_measure a, b;
    measure_tetra(s, 0.1, &a, 0);
    measure_tetra(s, 0.05, &b, 0);
    print_message("tetrahedron: voxel volume %.5f / %.5f, surface %.5f / %.5f (h = 0.1 / 0.05); exact %.5f, %.5f\n",
                  a.volume_voxel, b.volume_voxel, a.surface, b.surface, V, S);
    /* the count of grid points inside: errors of order S h / 2 that partly cancel */
    assert_near(b.volume_voxel, V, 0.05 * V);
    assert_true(fabs(b.volume_voxel - V) < fabs(a.volume_voxel - V));
    /* Crofton's estimate on plane faces normal to the lattice's body diagonals, its worst orientation:
     * 5.6 % low (docs/analyses.md) */
    assert_near(b.surface, S, 0.07 * S);
    assert_true(b.surface < S);
    assert_false(b.touches_box);
}

/* the evaluation does not depend on the number of threads, to the bit */
static void test_threads_same_bytes(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 0);
    for (int i = 0; i < 8; ++i) r.cables[i].f_max = 20000.0;
    cdpr_model *m = test_build(&r);
    long n = 600;
    cdpr_pose *P = malloc(sizeof *P * (size_t)n);
    for (long k = 0; k < n; ++k)
        P[k] = (cdpr_pose){cdpr_v3(-9.0 + 0.03 * k, 7.0 - 0.02 * k, 1.0 + 0.02 * k), {0, 0, 0}};
    cdpr_ws_point *o1 = calloc((size_t)n, sizeof *o1), *o3 = calloc((size_t)n, sizeof *o3);
    for (int t = 0; t < 2; ++t) {
        cdpr_workspace_def def = cdpr_default_workspace_def();
        def.threads = t ? 3 : 1;
        def.interference = 1;
        cdpr_workspace *ws = NULL;
        char err[200];
        assert_int_equal(cdpr_workspace_create(m, &def, &ws, err, sizeof err), CDPR_OK);
        assert_int_equal(cdpr_workspace_threads(ws), t ? 3 : 1);
        assert_int_equal(cdpr_workspace_eval(ws, P, n, t ? o3 : o1), 0);
        cdpr_workspace_destroy(ws);
    }
    long feasible = 0;
    for (long k = 0; k < n; ++k) {
        assert_memory_equal(&o1[k].capacity_margin, &o3[k].capacity_margin, sizeof(double));
        assert_int_equal(o1[k].flags, o3[k].flags);
        assert_memory_equal(&o1[k].cable_cable, &o3[k].cable_cable, sizeof(double));
        int feas = (o1[k].flags & CDPR_WS_FEASIBLE) != 0;
        feasible += feas;
        /* the capacity margin is positive exactly where a distribution exists (away from the boundary) */
        if (fabs(o1[k].capacity_margin) > 1e-6) assert_int_equal(feas, o1[k].capacity_margin > 0.0);
    }
    assert_true(feasible > 50 && feasible < n - 50);
    free(P);
    free(o1);
    free(o3);
    cdpr_model_destroy(m);
}

static int never(void *user, cdpr_pose target, double *l0)
{
    (void)user;
    (void)target;
    (void)l0;
    return -1;
}

static void test_bad_definitions(void **state)
{
    (void)state;
    test_robot r;
    test_small_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_workspace_def def = cdpr_default_workspace_def();
    cdpr_workspace *ws = NULL;
    char err[300];
    def.estimator = 1; /* without the compliant class */
    assert_int_equal(cdpr_workspace_create(m, &def, &ws, err, sizeof err), CDPR_ERR_INPUT);
    assert_non_null(strstr(err, "estimator"));
    def.rest_lengths = never;
    def.taut_tension = -1.0;
    assert_int_equal(cdpr_workspace_create(m, &def, &ws, err, sizeof err), CDPR_ERR_INPUT);
    def.taut_tension = 100.0;
    def.distribution.method = CDPR_TD_MIN_NORM;
    /* three cables, none lower: the estimator's class is left out, and said why */
    assert_int_equal(cdpr_workspace_create(m, &def, &ws, err, sizeof err), CDPR_OK);
    assert_true(strlen(cdpr_workspace_estimator_note(ws)) > 0);
    cdpr_pose p = {cdpr_v3(0, 0, 1.5), {0, 0, 0}};
    cdpr_ws_point o;
    cdpr_workspace_eval(ws, &p, 1, &o);
    assert_true(o.flags & CDPR_WS_COMPLIANT_DONE);
    assert_false(o.flags & CDPR_WS_COMPLIANT); /* no rest lengths: not held */
    assert_false(o.flags & CDPR_WS_ESTIMATOR_DONE);
    cdpr_workspace_destroy(ws);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_meter_sphere),
        cmocka_unit_test(test_tetrahedron_volume),
        cmocka_unit_test(test_threads_same_bytes),
        cmocka_unit_test(test_bad_definitions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_analysis_distribution.c — tension distributions against exact values and brute force:
 * the closed form's (f_min + f_max)/2 at a symmetric pose, J^T f + w = 0 to 1e-10 for every method,
 * the minimum norm and the barycentre against a fine search of the feasible polygon, infeasibility and
 * its blocking cable, and capacity margins known by hand. */
#include <stdlib.h>
#include <string.h>

#include "cdpr/distribution.h"
#include "cdpr/random.h"
#include "test_analysis_robots.h"

static cdpr_distribution *make(const cdpr_model *m, cdpr_td_method method, const double *ref)
{
    cdpr_distribution_def dd = cdpr_default_distribution_def();
    dd.method = method;
    dd.reference = ref;
    cdpr_distribution *d = NULL;
    char err[200] = "";
    cdpr_status st = cdpr_distribution_create(m, &dd, &d, err, sizeof err);
    if (st != CDPR_OK) print_error("%s\n", err);
    assert_int_equal(st, CDPR_OK);
    return d;
}

/* max |J^T f + w| computed here from the structure matrix */
static double residual(const cdpr_model *m, cdpr_pose p, const double *f, const double w[6])
{
    double W[6 * 64], r[6];
    cdpr_structure_matrix(m, p, W);
    for (int k = 0; k < 6; ++k) r[k] = w[k];
    for (int i = 0; i < m->n_cables; ++i)
        for (int k = 0; k < 6; ++k) r[k] += W[6 * i + k] * f[i];
    double big = 0.0;
    for (int k = 0; k < 6; ++k) big = fmax(big, fabs(r[k]));
    return big;
}

/* Without gravity and external wrench, at a pose where the robot is symmetric, W f_m = 0 for the
 * middle of the bounds, so the closed form returns exactly (f_min + f_max) / 2. */
static void test_closed_form_symmetric(void **state)
{
    (void)state;
    test_robot r;
    test_octagon_robot(&r, 1);
    r.def.gravity = cdpr_v3(0, 0, 0);
    /* make the octagon symmetric in height: all cables from 8.5 m to distal anchors at z = 0, radial */
    for (int j = 0; j < 8; ++j) {
        double a = j * TEST_PI / 4.0;
        r.cables[j].height = 8.5;
        r.cables[j].distal = cdpr_v3(0.4 * cos(a), 0.4 * sin(a), 0.0);
    }
    cdpr_model *m = test_build(&r);
    cdpr_distribution *d = make(m, CDPR_TD_CLOSED_FORM, NULL);
    cdpr_pose p = {cdpr_v3(0, 0, 8.5), {0, 0, 0}};
    double w[6] = {0}, f[8];
    cdpr_td_result res;
    cdpr_distribution_solve(d, p, w, 0, f, &res);
    assert_int_equal(res.status, CDPR_TD_OK);
    for (int i = 0; i < 8; ++i) assert_near(f[i], 0.5 * (10.0 + 15000.0), 1e-9);
    cdpr_distribution_destroy(d);
    cdpr_model_destroy(m);
    /* a point mass at the centre of a cube of eight anchors, without gravity: the same */
    cdpr_vec3 a[8];
    for (int k = 0; k < 8; ++k) a[k] = cdpr_v3((k & 1) ? 3 : -3, (k & 2) ? 3 : -3, (k & 4) ? 3 : -3);
    test_robot pm;
    test_point_mass_robot(&pm, 8, a, 100.0, 5000.0, cdpr_v3(0, 0, 0));
    m = test_build(&pm);
    d = make(m, CDPR_TD_CLOSED_FORM, NULL);
    cdpr_pose c = {cdpr_v3(0, 0, 0), {0, 0, 0}};
    cdpr_distribution_solve(d, c, w, 0, f, &res);
    assert_int_equal(res.status, CDPR_TD_OK);
    for (int i = 0; i < 8; ++i) assert_near(f[i], 2550.0, 1e-9);
    cdpr_distribution_destroy(d);
    cdpr_model_destroy(m);
}

/* Every method: J^T f + w = 0 to 1e-10 N where it succeeds, bounds kept, and existence agreeing with the
 * QP; random poses and external wrenches on three robots. */
static void check_methods(cdpr_model *m, double half, double z0, double z1, unsigned seed)
{
    int n = m->n_cables;
    double ref[64];
    for (int i = 0; i < n; ++i) ref[i] = 1500.0;
    cdpr_distribution *d[5];
    for (int k = 0; k < 5; ++k) d[k] = make(m, (cdpr_td_method)k, ref);
    cdpr_rng g;
    cdpr_rng_seed(&g, seed, 9);
    int solved[5] = {0};
    for (int t = 0; t < 200; ++t) {
        cdpr_pose p = {cdpr_v3(half * (2 * cdpr_rng_uniform(&g) - 1), half * (2 * cdpr_rng_uniform(&g) - 1),
                               z0 + (z1 - z0) * cdpr_rng_uniform(&g)),
                       {0.05 * (2 * cdpr_rng_uniform(&g) - 1), 0.05 * (2 * cdpr_rng_uniform(&g) - 1),
                        0.05 * (2 * cdpr_rng_uniform(&g) - 1)}};
        double w[6];
        cdpr_gravity_wrench(m, p, w);
        for (int k = 0; k < 3; ++k) w[k] += 200.0 * (2 * cdpr_rng_uniform(&g) - 1);
        int exists = -1;
        for (int k = 0; k < 5; ++k) {
            double f[64];
            cdpr_td_result res;
            cdpr_distribution_solve(d[k], p, w, 1, f, &res);
            if (exists < 0) exists = res.exists;
            assert_int_equal(res.exists, exists); /* one answer to "does a distribution exist" */
            if (res.status != CDPR_TD_OK) continue;
            solved[k]++;
            assert_true(residual(m, p, f, w) <= 1e-10);
            for (int i = 0; i < n; ++i) {
                double lo, hi;
                cdpr_distribution_bounds(d[k], i, &lo, &hi);
                assert_true(f[i] >= lo - 1e-9 && f[i] <= hi + 1e-9);
            }
            /* the capacity margin agrees with existence away from the boundary */
            if (fabs(res.capacity_margin) > 1e-6) assert_int_equal(res.capacity_margin > 0.0, 1);
        }
        if (!exists) {
            double f[64];
            cdpr_td_result res;
            cdpr_distribution_solve(d[2], p, w, 1, f, &res);
            assert_true(res.capacity_margin <= 1e-6);
        }
    }
    for (int k = 0; k < 5; ++k)
        if (k != CDPR_TD_BARYCENTRE) assert_true(solved[k] > 0);
    for (int k = 0; k < 5; ++k) cdpr_distribution_destroy(d[k]);
}

static void test_every_method_balances(void **state)
{
    (void)state;
    test_robot a, b, c;
    test_square_robot(&a, 1);
    for (int i = 0; i < 8; ++i) a.cables[i].f_max = 20000.0;
    test_hexagon_robot(&b, 1);
    test_octagon_robot(&c, 1);
    cdpr_model *ma = test_build(&a), *mb = test_build(&b), *mc = test_build(&c);
    check_methods(ma, 8.0, 1.0, 13.0, 1);
    check_methods(mb, 7.0, 1.0, 10.0, 2);
    check_methods(mc, 6.0, 2.0, 11.0, 3);
    cdpr_model_destroy(ma);
    cdpr_model_destroy(mb);
    cdpr_model_destroy(mc);
}

/* The octagon robot: n = 8, rank 6, so the distributions are f = f_p + N a over a polygon in a (N: an
 * orthonormal basis of the null space, built here by Gram-Schmidt on the complement). A fine search of a
 * gives the minimum norm and the centroid independently of the library's QP and clipping. */
typedef struct polygon_search {
    double fp[8], N[8][2];
    double lo[8], hi[8];
} polygon_search;

static int null_space(const double *W, double N[8][2])
{
    /* project e_k on the complement of the rows of W (6 x 8) and orthonormalise two of them */
    double rows[6][8], basis[8][8];
    int nb = 0;
    for (int k = 0; k < 6; ++k)
        for (int i = 0; i < 8; ++i) rows[k][i] = W[6 * i + k];
    /* Gram-Schmidt of the rows */
    double q[6][8];
    int nq = 0;
    for (int k = 0; k < 6; ++k) {
        double v[8];
        memcpy(v, rows[k], sizeof v);
        for (int j = 0; j < nq; ++j) {
            double dot = 0.0;
            for (int i = 0; i < 8; ++i) dot += q[j][i] * v[i];
            for (int i = 0; i < 8; ++i) v[i] -= dot * q[j][i];
        }
        double nn = 0.0;
        for (int i = 0; i < 8; ++i) nn += v[i] * v[i];
        nn = sqrt(nn);
        if (nn < 1e-9) return -1;
        for (int i = 0; i < 8; ++i) q[nq][i] = v[i] / nn;
        nq++;
    }
    for (int e = 0; e < 8 && nb < 2; ++e) {
        double v[8] = {0};
        v[e] = 1.0;
        for (int j = 0; j < nq; ++j) {
            double dot = q[j][e];
            for (int i = 0; i < 8; ++i) v[i] -= dot * q[j][i];
        }
        for (int j = 0; j < nb; ++j) {
            double dot = 0.0;
            for (int i = 0; i < 8; ++i) dot += basis[j][i] * v[i];
            for (int i = 0; i < 8; ++i) v[i] -= dot * basis[j][i];
        }
        double nn = 0.0;
        for (int i = 0; i < 8; ++i) nn += v[i] * v[i];
        nn = sqrt(nn);
        if (nn < 1e-6) continue;
        for (int i = 0; i < 8; ++i) basis[nb][i] = v[i] / nn;
        nb++;
    }
    for (int i = 0; i < 8; ++i) {
        N[i][0] = basis[0][i];
        N[i][1] = basis[1][i];
    }
    return nb == 2 ? 0 : -1;
}

static void test_min_norm_and_barycentre_by_search(void **state)
{
    (void)state;
    test_robot r;
    test_octagon_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_distribution *dmin = make(m, CDPR_TD_MIN_NORM, NULL), *dbar = make(m, CDPR_TD_BARYCENTRE, NULL);
    cdpr_pose poses[3] = {{cdpr_v3(0.5, -1.0, 6.0), {0, 0, 0}}, {cdpr_v3(-2.0, 1.5, 7.0), {0.05, 0, 0.05}},
                          {cdpr_v3(2.0, 2.0, 4.0), {0, -0.05, 0}}};
    for (int k = 0; k < 3; ++k) {
        cdpr_pose p = poses[k];
        double w[6], fm[8], fb[8], W[48];
        cdpr_gravity_wrench(m, p, w);
        cdpr_td_result rm, rb;
        cdpr_distribution_solve(dmin, p, w, 0, fm, &rm);
        cdpr_distribution_solve(dbar, p, w, 0, fb, &rb);
        assert_int_equal(rm.status, CDPR_TD_OK);
        assert_int_equal(rb.status, CDPR_TD_OK);
        assert_int_equal(rb.rank, 6);
        /* the feasible polygon, searched on a fine grid around the minimum-norm point */
        cdpr_structure_matrix(m, p, W);
        double N[8][2];
        assert_int_equal(null_space(W, N), 0);
        double best = HUGE_VAL, sx = 0.0, sy = 0.0, sa = 0.0;
        const int G = 1200;
        double span = 16000.0, h = 2.0 * span / G;
        double bestf[8] = {0};
        for (int ia = 0; ia <= G; ++ia)
            for (int ib = 0; ib <= G; ++ib) {
                double a1 = -span + ia * h, a2 = -span + ib * h, f[8], ss = 0.0;
                int ok = 1;
                for (int i = 0; i < 8 && ok; ++i) {
                    f[i] = fb[i] + N[i][0] * a1 + N[i][1] * a2; /* around the barycentre: every point balances */
                    ok = f[i] >= 10.0 && f[i] <= 15000.0;
                    ss += f[i] * f[i];
                }
                if (!ok) continue;
                sx += a1;
                sy += a2;
                sa += 1.0;
                if (ss < best) {
                    best = ss;
                    memcpy(bestf, f, sizeof f);
                }
            }
        assert_true(sa > 100.0);
        /* min norm: the library's is at most the search's, and within a grid cell of it */
        double nm = 0.0;
        for (int i = 0; i < 8; ++i) nm += fm[i] * fm[i];
        assert_true(sqrt(nm) <= sqrt(best) + 1e-6);
        for (int i = 0; i < 8; ++i) assert_near(fm[i], bestf[i], 2.0 * h);
        /* barycentre: the centroid of the grid points is the origin of a (the library's point) */
        assert_near(sx / sa, 0.0, 2.0 * h);
        assert_near(sy / sa, 0.0, 2.0 * h);
    }
    cdpr_distribution_destroy(dmin);
    cdpr_distribution_destroy(dbar);
    cdpr_model_destroy(m);
}

/* Outside the towers no distribution exists; the QP proves it (every method agrees) and names a cable
 * that would have to push. */
static void test_infeasible(void **state)
{
    (void)state;
    test_robot r;
    test_octagon_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    for (int k = 0; k < 5; ++k) {
        cdpr_distribution *d = make(m, (cdpr_td_method)k, NULL);
        for (int with_margin = 0; with_margin <= 1; ++with_margin) {
            cdpr_pose p = {cdpr_v3(14.0, 0.0, 5.0), {0, 0, 0}};
            double w[6], f[8];
            cdpr_gravity_wrench(m, p, w);
            cdpr_td_result res;
            cdpr_distribution_solve(d, p, w, with_margin, f, &res);
            assert_int_equal(res.exists, 0);
            if (k != CDPR_TD_BARYCENTRE) assert_int_equal(res.status, CDPR_TD_INFEASIBLE);
            assert_true(res.limiting_cable >= 0 && res.limiting_cable < 8);
            if (with_margin) assert_true(res.capacity_margin < 0.0);
        }
        cdpr_distribution_destroy(d);
    }
    cdpr_model_destroy(m);
}

/* Capacity margins by hand. A point mass on four cables along +-x and +-z, bounds [0, F]: the wrench
 * set is the square [-F, F]^2 in (fx, fz); the weight needs fz = m g, so the margin is F - m g. With six
 * cables along the three axes the set is a cube: the same margin; with a required box of half-width h
 * in fx, the margin drops by h; and the moments (out of the range: a point mass has none) are not asked. */
static void test_capacity_margin_by_hand(void **state)
{
    (void)state;
    const double F = 1000.0, mg = 10.0 * 9.81;
    cdpr_vec3 a4[4] = {{2, 0, 0}, {-2, 0, 0}, {0, 0, 2}, {0, 0, -2}};
    cdpr_vec3 a6[6] = {{2, 0, 0}, {-2, 0, 0}, {0, 2, 0}, {0, -2, 0}, {0, 0, 2}, {0, 0, -2}};
    char err[200];
    for (int variant = 0; variant < 2; ++variant) {
        test_robot r;
        test_point_mass_robot(&r, variant ? 6 : 4, variant ? a6 : a4, 0.0, F, cdpr_v3(0, 0, -9.81));
        cdpr_model *m = test_build(&r);
        cdpr_distribution *d = make(m, CDPR_TD_MIN_NORM, NULL);
        cdpr_pose p = {cdpr_v3(0, 0, 0), {0, 0, 0}};
        double w[6], f[6];
        cdpr_gravity_wrench(m, p, w);
        cdpr_td_result res;
        cdpr_distribution_solve(d, p, w, 1, f, &res);
        assert_int_equal(res.status, CDPR_TD_OK);
        assert_int_equal(res.rank, variant ? 3 : 2);
        assert_near(res.capacity_margin, F - mg, 1e-9 * F);
        /* min norm by hand: the upper cable carries m g, the rest nothing */
        assert_near(f[variant ? 4 : 2], mg, 1e-9);
        cdpr_distribution_destroy(d);
        /* a required box of +-150 N in x */
        cdpr_distribution_def dd = cdpr_default_distribution_def();
        dd.wrench_box[0] = 150.0;
        assert_int_equal(cdpr_distribution_create(m, &dd, &d, err, sizeof err), CDPR_OK);
        cdpr_distribution_solve(d, p, w, 1, f, &res);
        assert_near(res.capacity_margin, fmin(F - 150.0, F - mg), 1e-9 * F); /* the x facets now limit: F - 150 */
        cdpr_distribution_destroy(d);
        /* a required moment cannot be produced at all: the margin is minus its size */
        dd.wrench_box[0] = 0.0;
        assert_int_equal(cdpr_distribution_create(m, &dd, &d, err, sizeof err), CDPR_OK);
        double wm[6] = {w[0], w[1], w[2], 0.0, 0.0, 5.0};
        cdpr_distribution_solve(d, p, wm, 1, f, &res);
        assert_int_equal(res.exists, 0);
        assert_near(res.capacity_margin, -5.0 / cdpr_distribution_moment_scale(d), 1e-9);
        cdpr_distribution_destroy(d);
        cdpr_model_destroy(m);
    }
}

static void test_bad_definitions(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1); /* force_max 0: no upper bound */
    cdpr_model *m = test_build(&r);
    cdpr_distribution_def dd = cdpr_default_distribution_def();
    cdpr_distribution *d = NULL;
    char err[200];
    assert_int_equal(cdpr_distribution_create(m, &dd, &d, err, sizeof err), CDPR_ERR_INPUT); /* closed forms need f_max */
    assert_non_null(strstr(err, "force_max"));
    dd.method = CDPR_TD_MIN_NORM;
    assert_int_equal(cdpr_distribution_create(m, &dd, &d, err, sizeof err), CDPR_OK);
    cdpr_distribution_destroy(d);
    double lo[8] = {5, 5, 5, 5, 5, 5, 5, -1};
    dd.f_min = lo;
    assert_int_equal(cdpr_distribution_create(m, &dd, &d, err, sizeof err), CDPR_ERR_INPUT);
    assert_non_null(strstr(err, "robot.cables[8]"));
    cdpr_td_method mm;
    assert_int_equal(cdpr_td_method_from_name("barycentre", &mm), 0);
    assert_int_equal(mm, CDPR_TD_BARYCENTRE);
    assert_int_equal(cdpr_td_method_from_name("lp", &mm), -1);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_form_symmetric),
        cmocka_unit_test(test_every_method_balances),
        cmocka_unit_test(test_min_norm_and_barycentre_by_search),
        cmocka_unit_test(test_infeasible),
        cmocka_unit_test(test_capacity_margin_by_hand),
        cmocka_unit_test(test_bad_definitions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

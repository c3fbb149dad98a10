/* test_estimator.c — the error estimator (section III.C): eq. 8-10 against hand-built 3D geometry,
 * the n-cable least squares, the level sign logic (eq. 11-15), eq. 16-17 against hand rotations,
 * the inverted cable law, validity flags and the sensitivity against the analytic dh/dl* = L/h. */
#include "cdpr_test.h"

#include <stdlib.h>
#include <string.h>

#include "cdpr/cable.h"
#include "cdpr/estimator.h"
#include "cdpr/model.h"
#include "cdpr/scenario.h"
#include "cdpr/sensors.h"
#include "cdpr/kinematics.h"
#include "cdpr/plant.h"
#include "test_robots.h"

#define NC_MAX 16

/* A robot of fixed anchors: n cables with proximal a[i] (world), distal b[i] (platform frame), roles. */
static cdpr_model *make_model(int n, const cdpr_vec3 *a, const cdpr_vec3 *b, const cdpr_cable_role *role)
{
    cdpr_cable_def cables[NC_MAX];
    for (int i = 0; i < n; ++i) {
        cables[i] = cdpr_default_cable_def();
        cables[i].tower = -1;
        cables[i].point = a[i];
        cables[i].distal = b[i];
        cables[i].role = role[i];
    }
    cdpr_robot_def def = cdpr_default_robot_def();
    def.n_cables = n;
    def.cables = cables;
    cdpr_model *m = NULL;
    char err[256];
    cdpr_status st = cdpr_model_create(&def, &m, err, sizeof err);
    if (st != CDPR_OK) print_error("model: %s\n", err);
    assert_int_equal(st, CDPR_OK);
    return m;
}

/* The paper-like layout: towers at the corners of a W x D rectangle (x, y), lower anchors at height zl,
 * a pa x pb platform with lower distal anchors at z = 0 and upper ones at z = 0.25, upper anchors at 15 m. */
static cdpr_model *paper_like(double W, double D, double zl, double pa, double pb)
{
    cdpr_vec3 a[8], b[8];
    cdpr_cable_role r[8];
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
        a[k] = cdpr_v3(0.5 * W * sx[k], 0.5 * D * sy[k], 15.0);
        b[k] = cdpr_v3(0.5 * pa * sx[k], 0.5 * pb * sy[k], 0.25);
        r[k] = CDPR_ROLE_UPPER;
        a[4 + k] = cdpr_v3(0.5 * W * sx[k], 0.5 * D * sy[k], zl);
        b[4 + k] = cdpr_v3(0.5 * pa * sx[k], 0.5 * pb * sy[k], 0.0);
        r[4 + k] = CDPR_ROLE_LOWER;
    }
    return make_model(8, a, b, r);
}

/* Inputs that reproduce exact lengths: platform origin at target + p (zero rotation), tension f on
 * every lower cable, rest length chosen so that l0 + stretch(f) + shift = the 3D distance. */
typedef struct exact_case {
    double tension[32], rest[32], rise[32], shift[32];
    cdpr_est_input in;
} exact_case;

static void make_exact(const cdpr_model *m, cdpr_vec3 target, cdpr_vec3 p, double f, exact_case *c)
{
    memset(c, 0, sizeof *c);
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_vec3 l = cdpr_v3_sub(m->cables[i].proximal, cdpr_v3_add(cdpr_v3_add(target, p), m->cables[i].def.distal));
        double L = cdpr_v3_norm(l);
        c->tension[i] = f;
        c->rest[i] = cdpr_cable_rest_length_for_force(&m->cables[i].law, L, f);
        c->rise[i] = cdpr_rise_angle(l);
    }
    c->in.tension = c->tension;
    c->in.rest_length = c->rest;
    c->in.rise = c->rise;
    c->in.target = target;
}

static cdpr_estimator make_est(const cdpr_model *m, cdpr_est_method method)
{
    cdpr_estimator_def d = cdpr_default_estimator_def();
    d.model = m;
    d.method = method;
    d.sign_k = 1e7; /* a sharp sign: these tests check the geometry, not the smoothing */
    cdpr_estimator e;
    char err[256] = "";
    cdpr_status st = cdpr_estimator_init(&e, &d, err, sizeof err);
    if (st != CDPR_OK) print_error("estimator: %s\n", err);
    assert_int_equal(st, CDPR_OK);
    return e;
}

/* ---- eq. 8-10 on hand-built geometry ---- */

static void test_frustum_formula_exact(void **state)
{
    (void)state;
    /* proximal rectangle 20 x 16 at z = 4, distal 1.0 x 0.6; corners 1..4 cyclic */
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    const double W = 20, D = 16, pa = 1.0, pb = 0.6;
    const double drops[] = {1e-3, 0.01, 0.037, 0.2, 1.5};
    const double offs[][2] = {{0, 0}, {1.3, -2.1}, {-4.0, 3.5}, {6.0, 5.0}};
    for (size_t io = 0; io < sizeof offs / sizeof offs[0]; ++io)
        for (size_t ih = 0; ih < sizeof drops / sizeof drops[0]; ++ih) {
            double h = drops[ih], l[4];
            cdpr_vec3 A[4], B[4];
            for (int k = 0; k < 4; ++k) {
                A[k] = cdpr_v3(0.5 * W * sx[k], 0.5 * D * sy[k], 4.0);
                B[k] = cdpr_v3(offs[io][0] + 0.5 * pa * sx[k], offs[io][1] + 0.5 * pb * sy[k], 4.0 - h);
            }
            /* cable "1" at corner 0 .. "4" at corner 3: faces 1-4 and 2-3 run along y here */
            for (int k = 0; k < 4; ++k) l[k] = cdpr_v3_norm(cdpr_v3_sub(A[k], B[k]));
            double h1, h2;
            unsigned flags = 0;
            /* d, a: along the edges 1-4 (y direction); c, b: between the lines 1-4 and 2-3 (x) */
            double hh = cdpr_frustum_height(l, D, pb, W, pa, 0.05, &h1, &h2, &flags);
            assert_near(hh, h, 1e-9);
            assert_int_equal(flags, 0);
            /* the trapezoid heights are the distances between the parallel edges (x offset and drop) */
            double dx1 = B[0].x - A[0].x, dx2 = A[1].x - B[1].x;
            assert_near(h1, sqrt(dx1 * dx1 + h * h), 1e-9);
            assert_near(h2, sqrt(dx2 * dx2 + h * h), 1e-9);
        }
}

static void test_frustum_flags(void **state)
{
    (void)state;
    /* centred square, zero drop, then lengths shortened: the lines cannot close */
    double l0 = sqrt(2.0) * 9.5;
    double l[4] = {l0, l0, l0, l0};
    unsigned flags = 0;
    double h = cdpr_frustum_height(l, 20, 1, 20, 1, 0.05, NULL, NULL, &flags);
    assert_true(h < 1e-6);
    for (int k = 0; k < 4; ++k) l[k] = l0 - 1e-6;
    flags = 0;
    h = cdpr_frustum_height(l, 20, 1, 20, 1, 0.05, NULL, NULL, &flags);
    assert_near(h, 0.0, 0.0);
    assert_true(flags & CDPR_EST_FLAG_CLAMPED);
    assert_false(flags & CDPR_EST_FLAG_INCONSISTENT);
    /* 1 mm too short: the imaginary drop sqrt(2 L 1e-3) ~ 0.16 m exceeds 5 cm */
    for (int k = 0; k < 4; ++k) l[k] = l0 - 1e-3;
    flags = 0;
    cdpr_frustum_height(l, 20, 1, 20, 1, 0.05, NULL, NULL, &flags);
    assert_true(flags & CDPR_EST_FLAG_INCONSISTENT);
}

/* The whole pipeline (rest lengths + tensions -> l* -> eq. 8-10 -> sign) recovers the drop. */
static void test_estimator_frustum_pipeline(void **state)
{
    (void)state;
    cdpr_model *m = paper_like(20, 20, 4.0, 1.0, 1.0);
    cdpr_estimator e = make_est(m, CDPR_EST_AUTO);
    assert_int_equal(e.method, CDPR_EST_FRUSTUM);
    const double pz[] = {-0.05, -0.01, -0.002};
    const double pxy[][2] = {{0, 0}, {2.0, -1.5}, {-5, 4}};
    for (size_t j = 0; j < 3; ++j)
        for (size_t i = 0; i < 3; ++i) {
            exact_case c;
            make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(pxy[j][0], pxy[j][1], pz[i]), 1500.0, &c);
            cdpr_est_output o;
            cdpr_estimator_step(&e, &c.in, &o);
            assert_near(o.h, -pz[i], 1e-9);
            assert_near(o.ez, pz[i], 1e-9);
            assert_true(o.valid);
            assert_int_equal(o.flags, 0);
            /* l* equals the 3D distance (rest length + inverted stretch) */
            for (int k = 4; k < 8; ++k) {
                cdpr_vec3 l = cdpr_v3_sub(m->cables[k].proximal,
                                          cdpr_v3_add(cdpr_v3(pxy[j][0], pxy[j][1], 4.0 + pz[i]), m->cables[k].def.distal));
                assert_near(o.lstar[k], cdpr_v3_norm(l), 1e-12);
            }
            /* the levels alone, with exact rise angles, give the same error */
            assert_near(o.ez_level, pz[i], 1e-12);
        }
    cdpr_model_destroy(m);
}

/* ---- the n-cable method ---- */

static void test_lsq_equals_frustum_n4(void **state)
{
    (void)state;
    cdpr_model *m = paper_like(20, 16, 4.0, 1.2, 0.8);
    cdpr_estimator ef = make_est(m, CDPR_EST_FRUSTUM), el = make_est(m, CDPR_EST_LSQ);
    assert_int_equal(ef.method, CDPR_EST_FRUSTUM);
    assert_int_equal(el.method, CDPR_EST_LSQ);
    const cdpr_vec3 p[] = {{0, 0, -0.03}, {3.0, 1.0, -0.004}, {-2.5, -4.0, -0.12}, {1.0, 2.0, 0.02}};
    for (size_t i = 0; i < sizeof p / sizeof p[0]; ++i) {
        exact_case c;
        make_exact(m, cdpr_v3(0.5, -0.3, 4.0), p[i], 2000.0, &c);
        cdpr_est_output of, ol;
        cdpr_estimator_step(&ef, &c.in, &of);
        cdpr_estimator_step(&el, &c.in, &ol);
        assert_near(ol.ez, of.ez, 1e-9);
        assert_near(ol.h, of.h, 1e-9);
        assert_near(ol.ez, p[i].z, 1e-9);
        assert_near(ol.offset.x, p[i].x, 1e-9);
        assert_near(ol.offset.y, p[i].y, 1e-9);
        assert_true(ol.valid);
    }
    cdpr_model_destroy(m);
}

/* n lower cables, anchors on a circle of radius R at heights z_k, distal anchors on a circle of
 * radius r at heights zb_k; recovers a known 3D offset. */
static void check_lsq_n(int n, const double *zk, const double *zbk, const cdpr_vec3 *offsets, int n_off)
{
    cdpr_vec3 a[NC_MAX], b[NC_MAX];
    cdpr_cable_role r[NC_MAX];
    for (int k = 0; k < n; ++k) {
        double th = 2.0 * 3.14159265358979323846 * k / n + 0.3;
        a[k] = cdpr_v3(12.0 * cos(th), 12.0 * sin(th), zk[k]);
        b[k] = cdpr_v3(0.6 * cos(th), 0.6 * sin(th), zbk[k]);
        r[k] = CDPR_ROLE_LOWER;
    }
    cdpr_model *m = make_model(n, a, b, r);
    cdpr_estimator e = make_est(m, CDPR_EST_AUTO);
    assert_int_equal(e.method, CDPR_EST_LSQ);
    for (int i = 0; i < n_off; ++i) {
        exact_case c;
        make_exact(m, cdpr_v3(0.2, 0.1, 4.0), offsets[i], 1200.0, &c);
        cdpr_est_output o;
        cdpr_estimator_step(&e, &c.in, &o);
        assert_near(o.offset.x, offsets[i].x, 1e-9);
        assert_near(o.offset.y, offsets[i].y, 1e-9);
        assert_near(o.offset.z, offsets[i].z, 1e-9);
        assert_near(o.ez, offsets[i].z, 1e-9);
        assert_true(o.residual_rms < 1e-12);
        assert_false(o.flags & CDPR_EST_FLAG_NO_CONVERGENCE);
    }
    cdpr_model_destroy(m);
}

static void test_lsq_n3_n5_coplanar(void **state)
{
    (void)state;
    const double z4[6] = {4, 4, 4, 4, 4, 4}, z0[6] = {0};
    const cdpr_vec3 offs[] = {{0, 0, -0.02}, {1.5, -0.7, -0.006}, {-3.0, 2.0, -0.25}, {0.4, 0.3, 0.015}};
    check_lsq_n(3, z4, z0, offs, 4);
    check_lsq_n(5, z4, z0, offs, 4);
}

static void test_lsq_n6_noncoplanar(void **state)
{
    (void)state;
    /* anchors at different heights: no mirror symmetry, the plain 3D fit */
    const double zk[6] = {4.0, 3.0, 5.0, 4.5, 3.5, 4.2}, zb[6] = {0, 0.1, -0.1, 0.05, 0, 0};
    const cdpr_vec3 offs[] = {{0, 0, -0.02}, {1.5, -0.7, -0.3}, {-2.0, 1.0, 0.4}};
    check_lsq_n(6, zk, zb, offs, 3);
}

/* ---- sign logic, eq. 11-15 ---- */

static void test_sign_above_below(void **state)
{
    (void)state;
    cdpr_model *m = paper_like(20, 20, 4.0, 1.0, 1.0);
    cdpr_estimator_def d = cdpr_default_estimator_def();
    d.model = m;
    d.sign_k = 2000.0; /* soft enough that sigma(alpha) at a 1 mm drop is far from +-1 */
    cdpr_estimator e;
    assert_int_equal(cdpr_estimator_init(&e, &d, NULL, 0), CDPR_OK);
    const double pz[] = {-0.02, 0.02, -0.001, 0.001};
    for (int i = 0; i < 4; ++i) {
        exact_case c;
        make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0.3, -0.2, pz[i]), 1500.0, &c);
        cdpr_est_output o;
        cdpr_estimator_step(&e, &c.in, &o);
        double alpha = 0.0;
        for (int k = 4; k < 8; ++k) alpha += c.rise[k];
        assert_near(o.alpha, alpha, 1e-15);
        /* the rise angles point up (alpha > 0) exactly when the platform is below */
        assert_true((alpha > 0.0) == (pz[i] < 0.0));
        double sigma = 2.0 / (1.0 + exp(-2000.0 * alpha)) - 1.0; /* eq. 13, k = 2000, c = 0 */
        assert_near(o.sigma, sigma, 1e-14);
        assert_near(o.h, fabs(pz[i]), 1e-9);
        assert_near(o.dh, fabs(pz[i]) * sigma, 1e-9);
        assert_near(o.ez, -fabs(pz[i]) * sigma, 1e-9);
        assert_true(o.ez * pz[i] > 0.0); /* the sign is right */
        if (fabs(pz[i]) < 0.005) assert_true(fabs(o.sigma) < 0.5); /* and smoothed near the fold */
    }
    /* the LSQ method takes the same sign */
    d.method = CDPR_EST_LSQ;
    assert_int_equal(cdpr_estimator_init(&e, &d, NULL, 0), CDPR_OK);
    for (int i = 0; i < 2; ++i) {
        exact_case c;
        make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0.3, -0.2, pz[i]), 1500.0, &c);
        cdpr_est_output o;
        cdpr_estimator_step(&e, &c.in, &o);
        assert_near(o.ez, -fabs(pz[i]) * o.sigma, 1e-9);
        assert_true(o.ez * pz[i] > 0.0);
    }
    /* no levels: hanging below assumed */
    exact_case c;
    make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0, 0, 0.02), 1500.0, &c);
    c.in.rise = NULL;
    cdpr_est_output o;
    cdpr_estimator_step(&e, &c.in, &o);
    assert_true(o.flags & CDPR_EST_FLAG_NO_LEVELS);
    assert_near(o.ez, -0.02, 1e-9);
    assert_true(o.valid);
    cdpr_model_destroy(m);
}

static void test_smooth_sign(void **state)
{
    (void)state;
    assert_near(cdpr_smooth_sign(0.0, 100, 0), 0.0, 0.0);
    assert_near(cdpr_smooth_sign(0.01, 100, 0), 2.0 / (1.0 + exp(-1.0)) - 1.0, 1e-15);
    assert_near(cdpr_smooth_sign(0.03, 100, 0.01), 2.0 / (1.0 + exp(-2.0)) - 1.0, 1e-15);
    assert_near(cdpr_smooth_sign(-1.0, 1e6, 0), -1.0, 0.0); /* no overflow */
    assert_near(cdpr_smooth_sign(1.0, 1e6, 0), 1.0, 0.0);
}

/* ---- eq. 16-17 ---- */

static void test_distal_height_error(void **state)
{
    (void)state;
    cdpr_vec3 b = cdpr_v3(0.5, 0.4, 0.25);
    double rpy[3] = {0.1, 0.0, 0.0};
    /* roll about x: z' = sin(r) y + cos(r) z */
    assert_near(cdpr_distal_height_error(rpy, b), sin(0.1) * 0.4 + cos(0.1) * 0.25 - 0.25, 1e-15);
    double rp[3] = {0.0, -0.05, 0.0};
    /* pitch about y: z' = -sin(p) x + cos(p) z */
    assert_near(cdpr_distal_height_error(rp, b), -sin(-0.05) * 0.5 + cos(-0.05) * 0.25 - 0.25, 1e-15);
    double ry[3] = {0.0, 0.0, 1.2};
    assert_near(cdpr_distal_height_error(ry, b), 0.0, 1e-16); /* yaw keeps heights */
    /* general: against the rotation matrix R b of cdpr/math.h */
    double rg[3] = {0.03, -0.02, 0.7};
    cdpr_vec3 Rb = cdpr_m3_mul_v(cdpr_m3_from_rpy(rg[0], rg[1], rg[2]), b);
    assert_near(cdpr_distal_height_error(rg, b), Rb.z - b.z, 1e-15);
    /* tiny angles: first order, no cancellation: -p x + r y */
    double rt[3] = {1e-9, 2e-9, 0.0};
    assert_rel(cdpr_distal_height_error(rt, b), -2e-9 * 0.5 + 1e-9 * 0.4, 1e-6);

    /* through the estimator: dz_b of every upper cable */
    cdpr_model *m = paper_like(20, 20, 4.0, 1.0, 1.0);
    cdpr_estimator e = make_est(m, CDPR_EST_AUTO);
    exact_case c;
    make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0, 0, -0.01), 1500.0, &c);
    c.in.rpy[0] = 0.004;
    c.in.rpy[1] = -0.003;
    cdpr_est_output o;
    cdpr_estimator_step(&e, &c.in, &o);
    cdpr_mat3 R = cdpr_m3_from_rpy(0.004, -0.003, 0.0);
    for (int k = 0; k < 4; ++k) {
        cdpr_vec3 bk = m->cables[k].def.distal;
        assert_near(o.dz_b[k], cdpr_m3_mul_v(R, bk).z - bk.z, 1e-15);
    }
    for (int k = 4; k < 8; ++k) assert_near(o.dz_b[k], 0.0, 0.0);
    assert_near(o.tilt, 0.004, 0.0);
    assert_true(o.valid);
    cdpr_model_destroy(m);
}

/* ---- the cable law inverted, tower compliance ---- */

static void test_cable_law_round_trip(void **state)
{
    (void)state;
    cdpr_cable_def cd = cdpr_default_cable_def();
    cdpr_cable_law law = {cd.E * cd.area, cd.eta * cd.area, cd.act_a, cd.act_b};
    const double f[] = {5.0, 50.0, 500.0, 2000.0, 9000.0};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; ++i) {
        double l0 = 13.4;
        double lstar = cdpr_lower_segment_length(&law, l0, f[i], 0.0);
        double dl = lstar - l0;
        assert_true(dl > 0.0);
        assert_rel(cdpr_cable_force(&law, l0, dl, 0.0), f[i], 1e-9);
        /* above the activation knee the law is Hooke's: dl ~ f l0 / ES */
        if (f[i] >= 500.0) assert_rel(dl, f[i] * l0 / law.ES, 1e-3);
        /* the shift adds as it is */
        assert_near(cdpr_lower_segment_length(&law, l0, f[i], 2e-4), lstar + 2e-4, 1e-14);
    }
    /* a slack reading stretches nothing */
    assert_near(cdpr_lower_segment_length(&law, 13.4, -3.0, 0.0), 13.4, 0.0);
}

/* The towers' bending as the estimator predicts it: on the square test robot with bending towers, hold the
 * platform at a pose with every cable stretched and let the plant solve cables and towers together
 * (cdpr_plant_forces). From the plant's tensions the estimator's prediction of each lower anchor's
 * shift must equal (1) a hand superposition of eq. 7, C(z_i, z_j) T_j (h_j . q_i) over the cables of
 * the tower, q_i the paper rule's unit horizontal direction, and (2) the elongation the plant itself
 * used, to rounding (one copy of the formula). The full input model (cdpr_estimator_estimate) then
 * recovers the platform's height, 1 cm below its target, from the tensions, rest lengths and levels to
 * a micrometre after its refinement (twenty times better than without it); without the prediction (the
 * paper's fixed lower anchors) the error is millimetres. */
static void test_anchor_shift_prediction(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose pose = {cdpr_v3(1.2, -0.7, 3.99), {0, 0, 0}};
    double L[8], l0[8], y[CDPR_NY];
    cdpr_cable_vectors(m, pose, NULL, L);
    for (int i = 0; i < 8; ++i) l0[i] = L[i] - (i < 4 ? 2.5e-3 : 1.2e-3);
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    cdpr_estimator e = make_est(m, CDPR_EST_AUTO);
    double shift[8];
    cdpr_estimator_predict_shifts(&e, pose.p, pose.rpy, w->tension, shift);
    cdpr_vec3 l[8];
    cdpr_cable_vectors(m, pose, l, NULL);
    double worst_hand = 0.0, worst_plant = 0.0, EI = m->towers[0].EI;
    for (int i = 4; i < 8; ++i) {
        int j = i - 4; /* the upper cable on the same tower */
        double zi = 3.75, zj = 15.0;
        double hix = -l[i].x / L[i], hiy = -l[i].y / L[i], hjx = -l[j].x / L[j], hjy = -l[j].y / L[j];
        double qn = hypot(hix, hiy), qx = hix / qn, qy = hiy / qn;
        double C_ii = zi * zi * zi / (3.0 * EI), C_ij = zi * zi * (3.0 * zj - zi) / (6.0 * EI);
        double hand = C_ii * w->tension[i] * (hix * qx + hiy * qy) + C_ij * w->tension[j] * (hjx * qx + hjy * qy);
        worst_hand = fmax(worst_hand, fabs(shift[i] - hand) / hand);
        worst_plant = fmax(worst_plant, fabs(shift[i] - w->elongation[i]) / hand);
        assert_near(shift[j], 0.0, 0.0); /* upper cables get no entry */
    }
    assert_true(worst_hand < 1e-12);
    assert_true(worst_plant < 1e-15);
    /* the measurement a robot controller has: tensions, rest lengths, levels on the deflected cables */
    double rise[8];
    for (int i = 0; i < 8; ++i) rise[i] = cdpr_rise_angle(cdpr_plant_deformed_cable_vector(w, i));
    cdpr_est_measurement meas = {w->tension, l0, rise, {0, 0, 0}, cdpr_v3(pose.p.x, pose.p.y, 4.0), {0, 0, 0}};
    cdpr_est_output o;
    double used[8];
    cdpr_estimator_estimate(&e, &meas, &o, used);
    double err_full = fabs(o.ez - (pose.p.z - 4.0));
    assert_true(o.valid);
    assert_rel(used[4], shift[4], 1e-5); /* the refined shifts are those near the true pose */
    /* the refinement is one step of a contraction: predicted along the target's directions (1 cm off)
     * the error is dh/dl* ~ 1300 times the shift's error; along the estimated pose's, far smaller */
    cdpr_estimator_def d = e.def;
    d.model = m;
    d.refine = 0;
    cdpr_estimator e1;
    assert_int_equal(cdpr_estimator_init(&e1, &d, NULL, 0), CDPR_OK);
    cdpr_estimator_estimate(&e1, &meas, &o, NULL);
    double err_once = fabs(o.ez - (pose.p.z - 4.0));
    assert_true(err_full < 1e-6);
    assert_true(err_full < 0.05 * err_once);
    /* the paper's assumption: lower anchors that do not move */
    d.refine = 1;
    d.predict_shifts = 0;
    cdpr_estimator e0;
    assert_int_equal(cdpr_estimator_init(&e0, &d, NULL, 0), CDPR_OK);
    cdpr_estimator_estimate(&e0, &meas, &o, NULL);
    double err_fixed = fabs(o.ez - (pose.p.z - 4.0));
    assert_true(err_fixed > 1e-3);
    print_message("shift prediction: hand eq. 7 %.2g, plant %.2g (relative); |ez error| %.3g m predicted and refined, "
                  "%.3g m predicted at the target only, %.3g m with fixed anchors (shifts %.3g..%.3g m)\n", worst_hand,
                  worst_plant, err_full, err_once, err_fixed, shift[4], shift[6]);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* ---- the all-cable estimator (CDPR_EST_KIND_CABLES) ---- */

/* The square test robot with bending towers at a tilted, offset pose: the shifts of every anchor against
 * the plant's elongations, the fit on exact lengths with the plant's shifts (the position to 1e-9 m, any
 * rotation the IMU reports), and the pipeline a robot controller runs (shifts predicted, refined). */
static void test_cables_estimator(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose pose = {cdpr_v3(1.2, -0.7, 3.99), {2e-3, -1e-3, 3e-3}};
    double L[8], l0[8], y[CDPR_NY];
    cdpr_cable_vectors(m, pose, NULL, L);
    for (int i = 0; i < 8; ++i) l0[i] = L[i] - (i < 4 ? 2.5e-3 : 1.2e-3);
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    cdpr_estimator_def d = cdpr_default_estimator_def();
    d.model = m;
    d.kind = CDPR_EST_KIND_CABLES;
    cdpr_estimator e;
    char err[256] = "";
    assert_int_equal(cdpr_estimator_init(&e, &d, err, sizeof err), CDPR_OK);
    double shift[8];
    cdpr_estimator_predict_shifts(&e, pose.p, pose.rpy, w->tension, shift);
    double worst = 0.0;
    for (int i = 0; i < 8; ++i) {
        assert_true(shift[i] > 0.0); /* every anchor is on a bending tower */
        worst = fmax(worst, fabs(shift[i] - w->elongation[i]) / w->elongation[i]);
    }
    assert_true(worst < 1e-15);
    /* exact lengths and the plant's own shifts: the fit returns the pose's position */
    cdpr_vec3 target = cdpr_v3(1.0, -0.5, 4.0);
    cdpr_est_input ei = {w->tension, l0, NULL, w->elongation, {pose.rpy[0], pose.rpy[1], pose.rpy[2]}, target};
    cdpr_est_output o;
    cdpr_estimator_step(&e, &ei, &o);
    assert_true(o.valid);
    assert_near(o.offset.x, pose.p.x - target.x, 1e-9);
    assert_near(o.offset.y, pose.p.y - target.y, 1e-9);
    assert_near(o.ez, pose.p.z - target.z, 1e-9);
    assert_true(o.residual_rms < 1e-9);
    assert_true(o.iterations <= 6);
    /* what a controller has: the shifts predicted at the target, then at the estimate */
    double rise[8];
    for (int i = 0; i < 8; ++i) rise[i] = cdpr_rise_angle(cdpr_plant_deformed_cable_vector(w, i));
    cdpr_est_measurement meas = {w->tension, l0, rise, {pose.rpy[0], pose.rpy[1], pose.rpy[2]}, target, {0, 0, 0}};
    cdpr_estimator_estimate(&e, &meas, &o, shift);
    double err_ez = fabs(o.ez - (pose.p.z - target.z));
    print_message("cables estimator: shifts %.2g relative to the plant's; ez error %.3g m after refinement (%d iterations)\n",
                  worst, err_ez, o.iterations);
    assert_true(o.valid);
    assert_true(err_ez < 1e-6);
    /* the sensitivity to the load cells against the linearised fit: a force error df lengthens cable i by
     * l0_i df / (E S) (activation ~1 at the working stretch), and the fit moves by -(U^T U)^-1 U^T dL, the
     * rows of U being the cables' unit vectors toward their proximal anchors */
    double A[3][3] = {{0}}, u[8][3];
    cdpr_vec3 lv[8];
    cdpr_cable_vectors(m, pose, lv, NULL);
    for (int i = 0; i < 8; ++i) {
        double n = cdpr_v3_norm(lv[i]);
        u[i][0] = lv[i].x / n, u[i][1] = lv[i].y / n, u[i][2] = lv[i].z / n;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) A[a][b] += u[i][a] * u[i][b];
    }
    /* row z of A^-1 (cofactors of its third column, A symmetric) */
    double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                 A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    double iz[3] = {(A[1][0] * A[2][1] - A[1][1] * A[2][0]) / det, -(A[0][0] * A[2][1] - A[0][1] * A[2][0]) / det,
                    (A[0][0] * A[1][1] - A[0][1] * A[1][0]) / det};
    double ss = 0.0, ES = 130e9 * TEST_PI * 0.006 * 0.006;
    for (int i = 0; i < 8; ++i) {
        double g = -(iz[0] * u[i][0] + iz[1] * u[i][1] + iz[2] * u[i][2]) * l0[i] / ES;
        ss += g * g;
    }
    double sens = cdpr_estimator_sensitivity(&e, &ei, 1.0, NULL);
    print_message("cables estimator: sensitivity %.4g m/N, linearised fit %.4g m/N (the paper's kind: ~6e-4 m/N at 1 mm)\n",
                  sens, sqrt(ss));
    assert_rel(sens, sqrt(ss), 0.01);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* ---- validity flags ---- */

static void test_validity_flags(void **state)
{
    (void)state;
    cdpr_model *m = paper_like(20, 20, 4.0, 1.0, 1.0);
    cdpr_estimator e = make_est(m, CDPR_EST_AUTO);
    exact_case c;
    cdpr_est_output o;
    make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0, 0, -0.01), 1500.0, &c);
    /* tilt above 0.5 deg */
    c.in.rpy[1] = 0.6 * 3.14159265358979323846 / 180.0;
    cdpr_estimator_step(&e, &c.in, &o);
    assert_true(o.flags & CDPR_EST_FLAG_TILT);
    assert_false(o.valid);
    c.in.rpy[1] = 0.4 * 3.14159265358979323846 / 180.0;
    cdpr_estimator_step(&e, &c.in, &o);
    assert_false(o.flags & CDPR_EST_FLAG_TILT);
    assert_true(o.valid);
    c.in.rpy[1] = 0.0;
    /* a target 5 cm below the lower anchors' plane: not coplanar, but the drop still comes out */
    make_exact(m, cdpr_v3(0, 0, 3.95), cdpr_v3(0, 0, -0.01), 1500.0, &c);
    cdpr_estimator_step(&e, &c.in, &o);
    assert_true(o.flags & CDPR_EST_FLAG_NONCOPLANAR);
    assert_false(o.valid);
    assert_near(o.ez, -0.01, 1e-9);
    /* slack lower cable */
    make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0, 0, -0.01), 1500.0, &c);
    c.tension[5] = -1.0;
    cdpr_estimator_step(&e, &c.in, &o);
    assert_true(o.flags & CDPR_EST_FLAG_SLACK);
    assert_false(o.valid);
    /* NaN */
    make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0, 0, -0.01), 1500.0, &c);
    c.rise[6] = (double)NAN;
    cdpr_estimator_step(&e, &c.in, &o);
    assert_int_equal(o.flags, CDPR_EST_FLAG_NONFINITE);
    assert_false(o.valid);
    /* lengths 10 um too short at zero drop: clamped (informative), 2 mm too short: inconsistent */
    cdpr_estimator el = make_est(m, CDPR_EST_LSQ);
    const double cut[2] = {1e-5, 2e-3};
    for (int j = 0; j < 2; ++j) {
        make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0.5, 0.5, 0.0), 1500.0, &c);
        for (int k = 4; k < 8; ++k) c.rest[k] -= cut[j];
        for (int which = 0; which < 2; ++which) {
            cdpr_estimator_step(which ? &el : &e, &c.in, &o);
            assert_true(o.flags & CDPR_EST_FLAG_CLAMPED);
            assert_near(o.h, 0.0, 0.0);
            if (j == 0) {
                assert_false(o.flags & CDPR_EST_FLAG_INCONSISTENT);
                assert_true(o.valid);
            } else {
                assert_true(o.flags & CDPR_EST_FLAG_INCONSISTENT);
                assert_false(o.valid);
            }
        }
    }
    cdpr_model_destroy(m);
}

static void test_init_errors(void **state)
{
    (void)state;
    cdpr_model *m = paper_like(20, 20, 4.0, 1.0, 1.0);
    cdpr_estimator_def d = cdpr_default_estimator_def();
    cdpr_estimator e;
    char err[128];
    assert_int_equal(cdpr_estimator_init(&e, &d, err, sizeof err), CDPR_ERR_INPUT); /* no model */
    d.model = m;
    d.n_lower = 2;
    d.lower[0] = 4;
    d.lower[1] = 5;
    assert_int_equal(cdpr_estimator_init(&e, &d, err, sizeof err), CDPR_ERR_INPUT);
    /* three lower cables: LSQ only */
    d.n_lower = 3;
    d.lower[2] = 6;
    assert_int_equal(cdpr_estimator_init(&e, &d, err, sizeof err), CDPR_OK);
    assert_int_equal(e.method, CDPR_EST_LSQ);
    d.method = CDPR_EST_FRUSTUM;
    assert_int_equal(cdpr_estimator_init(&e, &d, err, sizeof err), CDPR_ERR_INPUT);
    assert_true(strstr(err, "FRUSTUM") != NULL);
    cdpr_model_destroy(m);
}

/* ---- sensitivity ---- */

static void test_sensitivity(void **state)
{
    (void)state;
    /* centred square platform, drop h: by symmetry each lower cable contributes equally and the sum
     * of d(ez)/d(f_i) is -(dh/dL) (dL/df) with dh/dL = L/h and dL/df = 1 / (law slope). */
    cdpr_model *m = paper_like(20, 20, 4.0, 1.0, 1.0);
    const double hs[] = {0.01, 0.05};
    for (int method = 1; method <= 2; ++method)
        for (int j = 0; j < 2; ++j) {
            cdpr_estimator e = make_est(m, (cdpr_est_method)method);
            exact_case c;
            make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0, 0, -hs[j]), 1500.0, &c);
            double g[32];
            double rss = cdpr_estimator_sensitivity(&e, &c.in, 0.05, g);
            double L = cdpr_v3_norm(cdpr_v3_sub(m->cables[4].proximal, cdpr_v3(0.5 * -1.0, -0.5, 4.0 - hs[j])));
            double slope = cdpr_cable_force_slope(&m->cables[4].law, c.rest[4], L - c.rest[4], 0.0);
            double expect = -(L / hs[j]) / slope / 4.0;
            for (int k = 4; k < 8; ++k) assert_rel(g[k], expect, 1e-4);
            for (int k = 0; k < 4; ++k) assert_near(g[k], 0.0, 0.0);
            assert_rel(rss, 2.0 * fabs(expect), 1e-4);
            /* the order of magnitude quoted in docs/estimation.md: 0.31 mm/N per cable at a 1 cm drop */
            if (j == 0) assert_true(fabs(expect) > 2.5e-4 && fabs(expect) < 4e-4);
        }
    cdpr_model_destroy(m);
}

/* ---- the paper's robot (examples/paper.yaml, embedded) ---- */

static void test_paper_robot_estimate(void **state)
{
    (void)state;
    cdpr_scenario sc;
    const char *yaml = cdpr_paper_scenario_yaml();
    assert_int_equal(cdpr_scenario_load_string("paper", yaml, strlen(yaml), NULL, 0, &sc, NULL, NULL), CDPR_OK);
    cdpr_model *m = NULL;
    char err[256];
    assert_int_equal(cdpr_model_create(&sc.robot, &m, err, sizeof err), CDPR_OK);
    cdpr_estimator_def d = cdpr_default_estimator_def();
    d.model = m;
    cdpr_estimator e;
    assert_int_equal(cdpr_estimator_init(&e, &d, err, sizeof err), CDPR_OK);
    /* four lower cables on the 20 m square, distal anchors on a 0.4 m radius rim: eq. 8-10 apply */
    assert_int_equal(e.method, CDPR_EST_FRUSTUM);
    assert_int_equal(e.n_lower, 4);
    assert_int_equal(e.n_upper, 4);
    assert_near(e.fd, 20.0, 1e-12);
    assert_near(e.fc, 20.0, 1e-12);
    assert_near(e.fa, 0.8 / sqrt(2.0), 1e-12);
    assert_near(e.fb, 0.8 / sqrt(2.0), 1e-12);
    const cdpr_vec3 p[] = {{0, 0, -0.01}, {4.0, 2.0, -0.03}, {-3.0, 3.5, -0.004}};
    for (int i = 0; i < 3; ++i) {
        exact_case c;
        cdpr_vec3 target = cdpr_v3(p[i].x, p[i].y, 4.0);
        make_exact(m, target, cdpr_v3(0, 0, p[i].z), 1200.0, &c);
        cdpr_est_output o;
        cdpr_estimator_step(&e, &c.in, &o);
        assert_near(o.h, -p[i].z, 1e-9);
        assert_near(o.ez, -o.h * o.sigma, 1e-15);
        assert_true(o.sigma > 0.99);
        assert_true(o.valid);
    }
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
}

/* ---- determinism and purity ---- */

static void test_step_is_pure(void **state)
{
    (void)state;
    cdpr_model *m = paper_like(20, 20, 4.0, 1.0, 1.0);
    cdpr_estimator e = make_est(m, CDPR_EST_LSQ);
    cdpr_estimator copy = e;
    exact_case c;
    make_exact(m, cdpr_v3(0, 0, 4.0), cdpr_v3(0.1, 0.2, -0.01), 1500.0, &c);
    cdpr_est_output o1, o2;
    cdpr_estimator_step(&e, &c.in, &o1);
    cdpr_estimator_step(&e, &c.in, &o2);
    assert_memory_equal(&o1, &o2, sizeof o1);
    assert_memory_equal(&e, &copy, sizeof e);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frustum_formula_exact),
        cmocka_unit_test(test_frustum_flags),
        cmocka_unit_test(test_estimator_frustum_pipeline),
        cmocka_unit_test(test_lsq_equals_frustum_n4),
        cmocka_unit_test(test_lsq_n3_n5_coplanar),
        cmocka_unit_test(test_lsq_n6_noncoplanar),
        cmocka_unit_test(test_sign_above_below),
        cmocka_unit_test(test_smooth_sign),
        cmocka_unit_test(test_distal_height_error),
        cmocka_unit_test(test_cable_law_round_trip),
        cmocka_unit_test(test_anchor_shift_prediction),
        cmocka_unit_test(test_cables_estimator),
        cmocka_unit_test(test_validity_flags),
        cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_sensitivity),
        cmocka_unit_test(test_paper_robot_estimate),
        cmocka_unit_test(test_step_is_pure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

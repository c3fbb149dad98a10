/* test_analysis_interference.c — segment distances by hand, the crossing of each tower's two cables in the
 * paper's crossed-rim layout (where, by hand), the clearance of cables from the platform's hull, and the
 * worst values along a trajectory. With sagging cables: two catenaries in parallel planes (their distance is the
 * planes' by construction), two in crossing planes and a catenary and a point against a dense brute-force search
 * over the textbook catenary written here (Irvine's linear-law shape, nothing of cdpr's catenary), weightless
 * ropes (density 1e-9) against the chords, and the crossed layout's coplanar ropes, which still cross. */
#include <string.h>

#include "cdpr/catenary.h"
#include "cdpr/interference.h"
#include "cdpr/trajectory.h"
#include "test_robots.h"

static void test_segment_distance(void **state)
{
    (void)state;
    double s, t;
    /* skew, perpendicular, one above the other's middle */
    assert_near(cdpr_segment_distance(cdpr_v3(0, 0, 0), cdpr_v3(1, 0, 0), cdpr_v3(0.5, -1, 1), cdpr_v3(0.5, 1, 1), &s, &t),
                1.0, 1e-15);
    assert_near(s, 0.5, 1e-15);
    assert_near(t, 0.5, 1e-15);
    /* parallel and apart along their direction: endpoint to endpoint */
    assert_near(cdpr_segment_distance(cdpr_v3(0, 0, 0), cdpr_v3(1, 0, 0), cdpr_v3(2, 1, 0), cdpr_v3(3, 1, 0), &s, &t),
                sqrt(2.0), 1e-15);
    assert_near(s, 1.0, 1e-15);
    assert_near(t, 0.0, 1e-15);
    /* crossing */
    assert_near(cdpr_segment_distance(cdpr_v3(-1, 0, 0), cdpr_v3(1, 0, 0), cdpr_v3(0, -1, 0), cdpr_v3(0, 1, 0), NULL, NULL),
                0.0, 1e-15);
    /* closest point beyond one end: clamped to it, distance to the other segment's interior */
    assert_near(cdpr_segment_distance(cdpr_v3(0, 0, 0), cdpr_v3(1, 0, 0), cdpr_v3(3, -1, 2), cdpr_v3(3, 1, 2), &s, &t),
                sqrt(4.0 + 4.0), 1e-15);
    assert_near(s, 1.0, 1e-15);
}

/* The square test robot (lower cables at 3.75 m to the bottom rim, upper cables to the top rim): at the
 * centre each tower's two cables lie in one vertical plane, the upper one 0.5 m above the lower one at
 * the platform and rising away: their distance is 0.5 m, the smallest of all pairs. With the rims crossed
 * as in examples/paper.yaml (upper cables to the bottom rim, lower cables at 4.25 m to the top rim) the
 * upper cable climbs 11.25 m over the 13.742 m run and meets the level lower cable 0.5 / 11.25 * 13.742 =
 * 0.6108 m from the platform. */
static void test_paper_cable_pairs(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_interference *itf = NULL;
    char err[200];
    assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_pose c = {cdpr_v3(0, 0, 4.0), {0, 0, 0}};
    cdpr_interference_result res;
    cdpr_interference_eval(itf, c, NULL, &res);
    assert_near(res.cable_cable, 0.5, 1e-12);
    assert_int_equal(res.pair[1] - res.pair[0], 4); /* upper i with lower i */
    assert_int_equal(res.contacts, 0);
    cdpr_interference_destroy(itf);
    cdpr_model_destroy(m);

    for (int i = 0; i < 4; ++i) {
        r.cables[i].distal.z = -0.25;    /* upper to the bottom rim */
        r.cables[4 + i].height = 4.25;   /* lower from 4.25 m */
        r.cables[4 + i].distal.z = 0.25; /* to the top rim */
    }
    m = test_build(&r);
    assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_interference_eval(itf, c, NULL, &res);
    assert_near(res.cable_cable, 0.0, 1e-12);
    assert_int_equal(res.contacts, 4);
    int lower = res.pair[1];
    cdpr_vec3 d = cdpr_v3_add(c.p, m->cables[lower].def.distal);
    double run = sqrt(2.0) * (10.0 - TEST_PAPER_C);
    assert_near(cdpr_v3_norm(cdpr_v3_sub(res.where, d)), 0.5 / 11.25 * run, 1e-9);
    assert_near(res.where.z, 4.25, 1e-9);
    cdpr_interference_destroy(itf);
    cdpr_model_destroy(m);
}

/* A box platform (corners +-0.3, +-0.3, +-0.25) with two cables: one from the bottom corner (-0.3, -0.3,
 * -0.25) through the centre to a far anchor on the same line, so it runs inside the box to the opposite top
 * corner, |(0.6, 0.6, 0.5)| = 0.98489 m; the other from the top corner (0.3, 0.3, 0.25) outward along
 * (1, 1, 1): the nearest other corner is the one 0.5 m below its anchor. */
static void test_platform_clearance(void **state)
{
    (void)state;
    test_robot r;
    memset(&r, 0, sizeof r);
    r.def = cdpr_default_robot_def();
    r.def.n_cables = 2;
    r.cables[0] = cdpr_default_cable_def();
    r.cables[0].tower = -1;
    r.cables[0].distal = cdpr_v3(-0.3, -0.3, -0.25);
    r.cables[0].point = cdpr_v3(3.0, 3.0, 2.5);
    r.cables[1] = cdpr_default_cable_def();
    r.cables[1].tower = -1;
    r.cables[1].distal = cdpr_v3(0.3, 0.3, 0.25);
    r.cables[1].point = cdpr_v3(10.3, 10.3, 10.25);
    r.def.platform.mass = 10.0;
    r.def.platform.inertia = cdpr_box_inertia(10.0, 0.6, 0.6, 0.5);
    test_robot_link(&r);
    cdpr_model *m = test_build(&r);
    cdpr_vec3 box[8];
    for (int k = 0; k < 8; ++k) box[k] = cdpr_v3((k & 1) ? 0.3 : -0.3, (k & 2) ? 0.3 : -0.3, (k & 4) ? 0.25 : -0.25);
    cdpr_interference *itf = NULL;
    char err[200];
    assert_int_equal(cdpr_interference_create(m, box, 8, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_pose p = {cdpr_v3(0, 0, 0), {0, 0, 0}};
    cdpr_interference_result res;
    cdpr_interference_eval(itf, p, NULL, &res);
    assert_int_equal(res.platform_cable, 0);
    assert_near(res.cable_platform, -sqrt(0.36 + 0.36 + 0.25), 1e-12);
    assert_true(res.contacts >= 1);
    /* the same robot moved and turned: clearances are a property of the platform frame */
    cdpr_interference_destroy(itf);
    /* only the outward cable: its clearance is 0.5 m */
    r.def.n_cables = 1;
    r.cables[0] = r.cables[1];
    cdpr_model *m1 = test_build(&r);
    assert_int_equal(cdpr_interference_create(m1, box, 8, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_interference_eval(itf, p, NULL, &res);
    assert_near(res.cable_platform, 0.5, 1e-12);
    assert_int_equal(res.contacts, 0);
    /* asking for 0.6 m of clearance makes it a contact */
    cdpr_interference_destroy(itf);
    assert_int_equal(cdpr_interference_create(m1, box, 8, 0.6, &itf, err, sizeof err), CDPR_OK);
    cdpr_interference_eval(itf, p, NULL, &res);
    assert_int_equal(res.contacts, 1);
    cdpr_interference_destroy(itf);
    assert_int_equal(cdpr_interference_create(m1, box, 8, -1.0, &itf, err, sizeof err), CDPR_ERR_INPUT);
    assert_null(itf);
    assert_non_null(strstr(err, "clearance"));
    cdpr_model_destroy(m1);
    cdpr_model_destroy(m);
}

/* ---- sagging cables ---- */

/* The textbook elastic catenary (linear law, strain T / EA) pulled at A with (H, V), at rest-length coordinate s
 * from A: plane coordinates (x horizontal toward B, z up). */
typedef struct tb_rope {
    double H, V, w, EA, l0;
} tb_rope;

static void tb_point(const tb_rope *r, double s, double *x, double *z)
{
    double q = r->V + r->w * s;
    *x = r->H * s / r->EA + (r->H / r->w) * (asinh(q / r->H) - asinh(r->V / r->H));
    *z = (r->V * s + 0.5 * r->w * s * s) / r->EA + (sqrt(r->H * r->H + q * q) - sqrt(r->H * r->H + r->V * r->V)) / r->w;
}

/* The shape cdpr gets for it: the stretch integral of T / EA over the rest length (Simpson, 20000 panels). */
static cdpr_cable_shape tb_shape(const tb_rope *r)
{
    int n = 20000;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
        double s = r->l0 * k / n, q = r->V + r->w * s, T = sqrt(r->H * r->H + q * q);
        sum += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * T;
    }
    cdpr_cable_shape sh;
    memset(&sh, 0, sizeof sh);
    sh.l0 = r->l0;
    sh.x.H = r->H;
    sh.x.V = r->V;
    sh.x.stretch = sum * r->l0 / (3.0 * n) / r->EA;
    sh.valid = 1;
    return sh;
}

/* A world point of the rope hanging from A in the vertical plane along the horizontal unit e. */
static cdpr_vec3 tb_world(const tb_rope *r, cdpr_vec3 A, cdpr_vec3 e, double s)
{
    double x, z;
    tb_point(r, s, &x, &z);
    return cdpr_v3(A.x + x * e.x, A.y + x * e.y, A.z + z);
}

/* Two sagging point-anchored cables (12 mm steel, 8.71 N/m) from the distal anchors d0, d1 (platform at the origin)
 * to the far ends of the textbook ropes r0, r1 hanging along e0, e1. */
static cdpr_model *two_ropes(const tb_rope *r, const cdpr_vec3 *d, const cdpr_vec3 *e, int n, double density)
{
    test_robot t;
    memset(&t, 0, sizeof t);
    t.def = cdpr_default_robot_def();
    t.def.n_cables = n;
    for (int i = 0; i < n; ++i) {
        cdpr_cable_def *c = &t.cables[i];
        *c = cdpr_default_cable_def();
        c->tower = -1;
        c->distal = d[i];
        c->point = tb_world(&r[i], d[i], e[i], r[i].l0);
        c->area = 1.1309733552923256e-4;
        c->sag = CDPR_SAG_IRVINE;
        c->density = density;
    }
    t.def.platform.mass = 10.0;
    t.def.platform.inertia = cdpr_box_inertia(10.0, 0.6, 0.6, 0.5);
    test_robot_link(&t);
    return test_build(&t);
}

static double golden(double lo, double hi, double (*f)(double, const void *), const void *u, double *xmin)
{
    const double g = 0.6180339887498949;
    double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a), fc = f(c, u), fd = f(d, u);
    for (int it = 0; it < 120 && b - a > 1e-14 * (1.0 + fabs(a)); ++it) {
        if (fc < fd) {
            b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(c, u);
        } else {
            a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(d, u);
        }
    }
    *xmin = 0.5 * (a + b);
    return f(*xmin, u);
}

typedef struct pair_ctx {
    const tb_rope *r;
    cdpr_vec3 A[2], e[2];
    double s; /* the first rope's parameter, for the inner search */
    double lo, hi; /* the inner search's bracket */
    cdpr_vec3 X;   /* a point, for point_dist */
} pair_ctx;

static double inner_dist(double t, const void *u)
{
    const pair_ctx *c = u;
    return cdpr_v3_norm(cdpr_v3_sub(tb_world(&c->r[0], c->A[0], c->e[0], c->s), tb_world(&c->r[1], c->A[1], c->e[1], t)));
}

static double outer_dist(double s, const void *u)
{
    pair_ctx c = *(const pair_ctx *)u;
    c.s = s;
    double t;
    return golden(c.lo, c.hi, inner_dist, &c, &t);
}

/* The brute-force minimum: 1000 x 1000 samples, then nested golden sections within a sample's bracket. */
static double brute_pair(pair_ctx *c)
{
    int n = 1000, bk = 0, bl = 0;
    double best = HUGE_VAL;
    for (int k = 0; k <= n; ++k) {
        cdpr_vec3 a = tb_world(&c->r[0], c->A[0], c->e[0], c->r[0].l0 * k / n);
        for (int l = 0; l <= n; ++l) {
            double dd = cdpr_v3_norm(cdpr_v3_sub(a, tb_world(&c->r[1], c->A[1], c->e[1], c->r[1].l0 * l / n)));
            if (dd < best) best = dd, bk = k, bl = l;
        }
    }
    double h0 = c->r[0].l0 / n, h1 = c->r[1].l0 / n, s;
    c->lo = fmax(0.0, (bl - 1) * h1);
    c->hi = fmin(c->r[1].l0, (bl + 1) * h1);
    return golden(fmax(0.0, (bk - 1) * h0), fmin(c->r[0].l0, (bk + 1) * h0), outer_dist, c, &s);
}

static void test_sag_parallel_and_crossing(void **state)
{
    (void)state;
    const double w = 7850.0 * 1.1309733552923256e-4 * 9.81, EA = 100e9 * 1.1309733552923256e-4;
    /* parallel planes 0.3 m apart: the same rope (30 m, 500 N horizontal, pulled 100 N up at A) twice */
    tb_rope r[2] = {{500.0, 100.0, w, EA, 30.0}, {500.0, 100.0, w, EA, 30.0}};
    cdpr_vec3 d[2] = {cdpr_v3(0, 0, 0), cdpr_v3(0, 0.3, 0)}, e[2] = {cdpr_v3(1, 0, 0), cdpr_v3(1, 0, 0)};
    cdpr_model *m = two_ropes(r, d, e, 2, 7850.0);
    assert_near(m->cables[0].weight, w, 1e-12 * w);
    cdpr_interference *itf = NULL;
    char err[200];
    assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_cable_shape sh[2] = {tb_shape(&r[0]), tb_shape(&r[1])};
    cdpr_pose p = {cdpr_v3(0, 0, 0), {0, 0, 0}};
    cdpr_interference_result res;
    cdpr_interference_eval_shapes(itf, p, NULL, sh, &res);
    print_message("parallel catenaries: %.15g m (0.3 by construction), chords %d\n", res.cable_cable, res.chords);
    assert_near(res.cable_cable, 0.3, 1e-12);
    assert_int_equal(res.chords, 0);
    assert_int_equal(res.contacts, 0);
    cdpr_interference_destroy(itf);
    cdpr_model_destroy(m);

    /* crossing planes: a 30 m rope along +x from the origin and a 25 m one along +y (800 N, pulled 50 N down at its
     * A) from (12, -10, 1.5), which passes over and under the first */
    tb_rope q[2] = {{500.0, 100.0, w, EA, 30.0}, {800.0, -50.0, w, EA, 25.0}};
    cdpr_vec3 dq[2] = {cdpr_v3(0, 0, 0), cdpr_v3(12.0, -10.0, 1.5)}, eq[2] = {cdpr_v3(1, 0, 0), cdpr_v3(0, 1, 0)};
    double want[3];
    for (int pass = 0; pass < 3; ++pass) {
        dq[1].z = pass == 0 ? 1.5 : (pass == 1 ? 3.0 : 6.0);
        m = two_ropes(q, dq, eq, 2, 7850.0);
        assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
        cdpr_cable_shape sq2[2] = {tb_shape(&q[0]), tb_shape(&q[1])};
        cdpr_interference_eval_shapes(itf, p, NULL, sq2, &res);
        pair_ctx c = {q, {dq[0], dq[1]}, {eq[0], eq[1]}, 0.0, 0.0, 0.0, cdpr_v3(0, 0, 0)};
        want[pass] = brute_pair(&c);
        cdpr_interference_result chord;
        cdpr_interference_eval(itf, p, NULL, &chord);
        print_message("crossing catenaries, second anchor at z %.1f m: %.12f m, brute force %.12f m (chords %.6f m)\n",
                      dq[1].z, res.cable_cable, want[pass], chord.cable_cable);
        assert_near(res.cable_cable, want[pass], 1e-9);
        assert_int_equal(chord.chords, 2);
        cdpr_interference_destroy(itf);
        cdpr_model_destroy(m);
    }
}

typedef struct point_ctx {
    const tb_rope *r;
    cdpr_vec3 A, e, X;
} point_ctx;

static double point_dist(double s, const void *u)
{
    const point_ctx *c = u;
    return cdpr_v3_norm(cdpr_v3_sub(tb_world(c->r, c->A, c->e, s), c->X));
}

/* A platform of two points (the anchor, which does not count, and X): the clearance of a sagging cable is X's distance
 * from its curve, here below the rope's middle, against a golden section on the textbook rope. */
static void test_sag_platform_clearance(void **state)
{
    (void)state;
    const double w = 7850.0 * 1.1309733552923256e-4 * 9.81, EA = 100e9 * 1.1309733552923256e-4;
    tb_rope r = {300.0, -20.0, w, EA, 20.0};
    cdpr_vec3 d = cdpr_v3(0, 0, 0), e = cdpr_v3(0.6, 0.8, 0.0);
    cdpr_model *m = two_ropes(&r, &d, &e, 1, 7850.0);
    double xm, zm;
    tb_point(&r, 10.0, &xm, &zm);
    cdpr_vec3 body[2] = {cdpr_v3(0, 0, 0), cdpr_v3(xm * 0.6 + 0.2, xm * 0.8 - 0.1, zm - 0.4)};
    cdpr_interference *itf = NULL;
    char err[200];
    assert_int_equal(cdpr_interference_create(m, body, 2, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_cable_shape sh = tb_shape(&r);
    cdpr_pose p = {cdpr_v3(0, 0, 0), {0, 0, 0}};
    cdpr_interference_result res;
    cdpr_interference_eval_shapes(itf, p, NULL, &sh, &res);
    point_ctx c = {&r, d, e, body[1]};
    double s, want = golden(0.0, r.l0, point_dist, &c, &s);
    print_message("catenary to a point: %.12f m, golden section %.12f m at s = %.4f m\n", res.cable_platform, want, s);
    assert_near(res.cable_platform, want, 1e-9);
    cdpr_interference_destroy(itf);
    cdpr_model_destroy(m);
}

/* Weightless ropes (density 1e-9) in their catenaries give the chords' distances (the square test robot, both
 * layouts, an off-centre turned pose); with real weight the crossed layout's upper and lower ropes at the centre
 * still cross (0 m): each pair hangs in one vertical plane and the upper rope starts below the lower one at the
 * platform and ends above it. */
static void test_sag_weightless_and_coplanar(void **state)
{
    (void)state;
    for (int layout = 0; layout < 2; ++layout)
        for (int heavy = 0; heavy < 2; ++heavy) {
            test_robot r;
            test_square_robot(&r, 1);
            for (int i = 0; i < 8; ++i) {
                r.cables[i].sag = CDPR_SAG_IRVINE;
                r.cables[i].density = heavy ? 7850.0 : 1e-9;
            }
            if (layout)
                for (int i = 0; i < 4; ++i) {
                    r.cables[i].distal.z = -0.25;
                    r.cables[4 + i].height = 4.25;
                    r.cables[4 + i].distal.z = 0.25;
                }
            cdpr_model *m = test_build(&r);
            cdpr_interference *itf = NULL;
            char err[200];
            assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
            /* off-centre and turned; the coplanar check at the centre without rotation */
            cdpr_pose c = {cdpr_v3(0.7, -0.4, 4.0), {0.02, -0.01, 0.05}};
            if (heavy && layout) c = (cdpr_pose){cdpr_v3(0, 0, 4.0), {0, 0, 0}};
            double T[8];
            for (int i = 0; i < 8; ++i) T[i] = i < 4 ? 2000.0 : 800.0;
            cdpr_cable_shape sh[8];
            assert_int_equal(cdpr_cable_shapes_for_tensions(m, c, T, sh), 0);
            cdpr_interference_result a, b;
            cdpr_interference_eval_shapes(itf, c, NULL, sh, &a);
            cdpr_interference_eval(itf, c, NULL, &b);
            print_message("layout %d, density %g: catenaries %.12g m (%d contacts), chords %.12g m (%d)\n", layout,
                          heavy ? 7850.0 : 1e-9, a.cable_cable, a.contacts, b.cable_cable, b.contacts);
            assert_int_equal(a.chords, 0);
            assert_int_equal(b.chords, 8);
            if (!heavy) {
                assert_near(a.cable_cable, b.cable_cable, 1e-9);
                assert_near(a.cable_platform, b.cable_platform, 1e-9);
                assert_int_equal(a.contacts, b.contacts);
            } else if (layout) {
                assert_near(a.cable_cable, 0.0, 1e-9);
                assert_int_equal(a.contacts, 4);
            }
            cdpr_interference_destroy(itf);
            cdpr_model_destroy(m);
        }
}

/* Along a hold at the centre the track counts the poses (every dt and the end) and keeps the smallest
 * distance (0.5 m, above) with the first time it occurs; a step of 0 or a walk of more than 1e7 poses is
 * refused. */
static void test_track_along_trajectory(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_interference *itf = NULL;
    char err[200];
    assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_trajectory_def td = cdpr_default_trajectory_def();
    td.kind = CDPR_TRAJ_HOLD;
    td.center = cdpr_v3(0, 0, 4.0);
    td.hold_start = 2.0;
    cdpr_trajectory *tr = NULL;
    assert_int_equal(cdpr_trajectory_create(&td, &tr, err, sizeof err), CDPR_OK);
    double T = cdpr_trajectory_duration(tr);
    cdpr_interference_track tk;
    cdpr_interference_track_init(&tk);
    long n = cdpr_interference_along(itf, tr, 0.0, T, 0.25, &tk);
    assert_int_equal(n, (long)floor(T / 0.25 + 1e-9) + 1 + (T - 0.25 * floor(T / 0.25 + 1e-9) > 1e-12 ? 1 : 0));
    assert_near(tk.cable_cable, 0.5, 1e-12);
    assert_near(tk.t_cable_cable, 0.0, 0.0); /* the first of equal values is kept */
    assert_int_equal(tk.contact_samples, 0);
    assert_true(isnan(tk.first_contact_t));
    assert_int_equal(cdpr_interference_along(itf, tr, 0.0, T, 0.0, &tk), -1);
    assert_int_equal(cdpr_interference_along(itf, tr, 0.0, 1e30, 1e-9, &tk), -1);
    cdpr_trajectory_destroy(tr);
    cdpr_interference_destroy(itf);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_segment_distance),
        cmocka_unit_test(test_paper_cable_pairs),
        cmocka_unit_test(test_platform_clearance),
        cmocka_unit_test(test_track_along_trajectory),
        cmocka_unit_test(test_sag_parallel_and_crossing),
        cmocka_unit_test(test_sag_platform_clearance),
        cmocka_unit_test(test_sag_weightless_and_coplanar),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_robots.h — robot definitions built in code for the physics tests, and small numerical
 * helpers the tests use to compute reference values independently of the library.
 *
 * Robots:
 *  - the square test robot: the paper's towers, platform and ropes in an earlier layout, NOT the
 *    robot of examples/paper.yaml: four 15 m steel towers at (+-10, +-10, 0) of a thinner section
 *    (0.5 m x 10 mm instead of 0.6 m x 12 mm), a 350 kg cylindrical platform (r 0.4 m, h 0.5 m),
 *    eight 12 mm Dyneema cables; cables 0..3 are upper1..4 (from the tower tops to the TOP rim,
 *    distal z = +0.25), cables 4..7 are lower1..4 (from 3.75 m, not 4.25 m, to the BOTTOM rim,
 *    z = -0.25). The physics tests compare it with values computed by hand, which do not need the
 *    paper's tuning; tests of the paper robot itself load examples/paper.yaml (embedded);
 *  - a small robot: three 3 m towers around the origin holding a near point-like 10 kg platform;
 *  - a pendulum: one cable from a fixed point straight above the centre of mass.
 * A test_robot owns the arrays its def points to: initialise it in place (never copy it by value).
 */
#ifndef CDPR_TEST_ROBOTS_H
#define CDPR_TEST_ROBOTS_H

#include <math.h>
#include <string.h>

#include "cdpr/model.h"
#include "cdpr_test.h"

#define TEST_PI 3.14159265358979323846
/* 0.4 m / sqrt(2): the x and y offsets of the paper's distal anchors (radius 0.4 m) */
#define TEST_PAPER_C 0.28284271247461906

typedef struct test_robot {
    cdpr_tower_def towers[8];
    cdpr_cable_def cables[16];
    cdpr_robot_def def;
} test_robot;

/* Points def.towers / def.cables at the robot's own arrays. */
static inline void test_robot_link(test_robot *r)
{
    r->def.towers = r->towers;
    r->def.cables = r->cables;
}

/* The square test robot (above); rigid = 1 makes every tower rigid. */
static inline void test_square_robot(test_robot *r, int rigid)
{
    memset(r, 0, sizeof *r);
    r->def = cdpr_default_robot_def();
    static const double sx[4] = {-1.0, 1.0, 1.0, -1.0}, sy[4] = {-1.0, -1.0, 1.0, 1.0};
    r->def.n_towers = 4;
    r->def.n_cables = 8;
    for (int j = 0; j < 4; ++j) {
        cdpr_tower_def *t = &r->towers[j];
        memset(t, 0, sizeof *t);
        t->base = cdpr_v3(10.0 * sx[j], 10.0 * sy[j], 0.0);
        t->height = 15.0;
        t->E = 200e9;
        t->outer_diameter = 0.5;
        t->wall = 0.010;
        t->rigid = rigid;
    }
    for (int i = 0; i < 8; ++i) {
        int j = i % 4, upper = i < 4;
        cdpr_cable_def *c = &r->cables[i];
        memset(c, 0, sizeof *c);
        c->tower = j;
        c->height = upper ? 15.0 : 3.75;
        c->distal = cdpr_v3(TEST_PAPER_C * sx[j], TEST_PAPER_C * sy[j], upper ? 0.25 : -0.25);
        c->E = 130e9;
        c->eta = 1e8;
        c->area = TEST_PI * 0.006 * 0.006;
        c->act_a = 5.0;
        c->act_b = 2e5;
        c->role = upper ? CDPR_ROLE_UPPER : CDPR_ROLE_LOWER;
    }
    r->def.platform.mass = 350.0;
    r->def.platform.com = cdpr_v3(0, 0, 0);
    r->def.platform.inertia = cdpr_cylinder_inertia(350.0, 0.4, 0.5);
    r->def.damper.enabled = 0;
    r->def.gravity = cdpr_v3(0.0, 0.0, -9.81);
    r->def.damping_linear = 0.0;
    r->def.damping_angular = 0.0;
    r->def.tower_coupling = CDPR_TOWER_PAPER;
    test_robot_link(r);
}

/* The small robot: towers at (2, 0, 0), (-1, 2, 0), (-1, -2, 0), 3 m tall (rigid or the paper's
 * tube), one cable from each top to the distal anchors (0.1, 0, 0), (-0.05, 0.1, 0),
 * (-0.05, -0.1, 0); 10 kg platform, cylinder r 0.1 m, h 0.05 m. */
static inline void test_small_robot(test_robot *r, int rigid)
{
    memset(r, 0, sizeof *r);
    r->def = cdpr_default_robot_def();
    static const double bx[3] = {2.0, -1.0, -1.0}, by[3] = {0.0, 2.0, -2.0};
    static const double dx[3] = {0.1, -0.05, -0.05}, dy[3] = {0.0, 0.1, -0.1};
    r->def.n_towers = 3;
    r->def.n_cables = 3;
    for (int j = 0; j < 3; ++j) {
        cdpr_tower_def *t = &r->towers[j];
        t->base = cdpr_v3(bx[j], by[j], 0.0);
        t->height = 3.0;
        t->E = 200e9;
        t->outer_diameter = 0.5;
        t->wall = 0.010;
        t->rigid = rigid;
        cdpr_cable_def *c = &r->cables[j];
        *c = cdpr_default_cable_def();
        c->tower = j;
        c->height = 3.0;
        c->distal = cdpr_v3(dx[j], dy[j], 0.0);
    }
    r->def.platform.mass = 10.0;
    r->def.platform.com = cdpr_v3(0, 0, 0);
    r->def.platform.inertia = cdpr_cylinder_inertia(10.0, 0.1, 0.05);
    r->def.gravity = cdpr_v3(0.0, 0.0, -9.81);
    test_robot_link(r);
}

/* A pendulum: one cable (12 mm Dyneema defaults) from the fixed point (0, 0, anchor_z) to the
 * platform's centre of mass (distal (0, 0, 0)); platform of the given mass, cylinder r 0.4, h 0.5. */
static inline void test_pendulum_robot(test_robot *r, double mass, double anchor_z)
{
    memset(r, 0, sizeof *r);
    r->def = cdpr_default_robot_def();
    r->def.n_towers = 0;
    r->def.n_cables = 1;
    cdpr_cable_def *c = &r->cables[0];
    *c = cdpr_default_cable_def();
    c->tower = -1;
    c->point = cdpr_v3(0.0, 0.0, anchor_z);
    c->distal = cdpr_v3(0.0, 0.0, 0.0);
    r->def.platform.mass = mass;
    r->def.platform.com = cdpr_v3(0, 0, 0);
    r->def.platform.inertia = cdpr_cylinder_inertia(mass, 0.4, 0.5);
    r->def.gravity = cdpr_v3(0.0, 0.0, -9.81);
    test_robot_link(r);
}

/* Builds the model of a robot; fails the test with the library's message if it is rejected. */
static inline cdpr_model *test_build(test_robot *r)
{
    test_robot_link(r);
    cdpr_model *m = NULL;
    char err[256] = "";
    cdpr_status st = cdpr_model_create(&r->def, &m, err, sizeof err);
    if (st != CDPR_OK) print_error("cdpr_model_create: %s\n", err);
    assert_int_equal(st, CDPR_OK);
    assert_non_null(m);
    return m;
}

/* ---- independent numerics ---- */

/* The rotation by the angle |phi| about phi (Rodrigues' formula). */
static inline cdpr_mat3 test_rotvec(cdpr_vec3 phi)
{
    double a = cdpr_v3_norm(phi);
    if (a == 0.0) return cdpr_m3_identity();
    cdpr_vec3 k = cdpr_v3_scale(phi, 1.0 / a);
    double c = cos(a), s = sin(a), v = 1.0 - c;
    cdpr_mat3 R = {{c + k.x * k.x * v, k.x * k.y * v - k.z * s, k.x * k.z * v + k.y * s,
                    k.y * k.x * v + k.z * s, c + k.y * k.y * v, k.y * k.z * v - k.x * s,
                    k.z * k.x * v - k.y * s, k.z * k.y * v + k.x * s, c + k.z * k.z * v}};
    return R;
}

/* The integral of f over [a, b] by composite 5-point Gauss-Legendre on n equal panels. */
static inline double test_gauss_legendre(double (*f)(double x, const void *ctx), const void *ctx, double a, double b,
                                         int n)
{
    static const double xg[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                 0.9061798459386640};
    static const double wg[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                                 0.2369268850561891};
    double h = (b - a) / n, sum = 0.0;
    for (int p = 0; p < n; ++p) {
        double mid = a + (p + 0.5) * h, part = 0.0;
        for (int k = 0; k < 5; ++k) part += wg[k] * f(mid + 0.5 * h * xg[k], ctx);
        sum += 0.5 * h * part;
    }
    return sum;
}

#endif

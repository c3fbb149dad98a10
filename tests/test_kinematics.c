/* test_kinematics.c — cable vectors (eq. 1) and the structure matrix J^T (eq. 2).
 *
 * Reference values: hand arithmetic (written in the comments) for the small robot and the paper
 * robot at a few poses; central finite differences of the cable lengths at random poses (the force
 * column of J^T is minus the gradient of |l_i| w.r.t. the platform position, the moment column minus
 * its gradient w.r.t. a small world rotation vector about the platform origin); and the plant's
 * resultant wrench against J^T f.
 */
#include <float.h>
#include <stdlib.h>

#include "cdpr/kinematics.h"
#include "cdpr/plant.h"
#include "cdpr/random.h"
#include "cdpr_test.h"
#include "test_robots.h"

/* One expected cable: vector l, length |l|, moment column (R b) x l / |l|. */
typedef struct expect_cable {
    double l[3], len, m[3];
} expect_cable;

static void check_pose(const cdpr_model *m, cdpr_pose pose, const expect_cable *ex)
{
    int n = m->n_cables;
    cdpr_vec3 l[16];
    double len[16], JT[6 * 16];
    cdpr_cable_vectors(m, pose, l, len);
    cdpr_structure_matrix(m, pose, JT);
    for (int i = 0; i < n; ++i) {
        assert_near(l[i].x, ex[i].l[0], 1e-13);
        assert_near(l[i].y, ex[i].l[1], 1e-13);
        assert_near(l[i].z, ex[i].l[2], 1e-13);
        assert_near(len[i], ex[i].len, 1e-13);
        for (int k = 0; k < 3; ++k) assert_near(JT[6 * i + k], ex[i].l[k] / ex[i].len, 1e-14);
        for (int k = 0; k < 3; ++k) assert_near(JT[6 * i + 3 + k], ex[i].m[k], 1e-14);
    }
    /* either output may be NULL */
    double len2[16];
    cdpr_cable_vectors(m, pose, NULL, len2);
    for (int i = 0; i < n; ++i) assert_near(len2[i], len[i], 0.0);
}

static void test_small_robot_hand(void **state)
{
    (void)state;
    test_robot r;
    test_small_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    /* Pose A: origin (0, 0, 1), no rotation; a_i = tower top (x, y, 3), b_i distal.
     *  l1 = (2 - 0.1, 0, 3 - 1) = (1.9, 0, 2),           |l1| = sqrt(3.61 + 4) = sqrt(7.61)
     *  l2 = (-1 + 0.05, 2 - 0.1, 2) = (-0.95, 1.9, 2),   |l2| = sqrt(0.9025 + 3.61 + 4) = sqrt(8.5125)
     *  l3 = (-0.95, -1.9, 2),                            |l3| = |l2|
     *  b1 x l1 = (0.1, 0, 0) x (1.9, 0, 2) = (0, -0.2, 0)
     *  b2 x l2 = (-0.05, 0.1, 0) x (-0.95, 1.9, 2) = (0.2, 0.1, -0.095 + 0.095) = (0.2, 0.1, 0)
     *  b3 x l3 = (-0.05, -0.1, 0) x (-0.95, -1.9, 2) = (-0.2, 0.1, 0) */
    const double n1 = 2.7586228448267445, n2 = 2.9176188921790316;
    expect_cable A[3] = {{{1.9, 0, 2}, n1, {0, -0.2 / n1, 0}},
                         {{-0.95, 1.9, 2}, n2, {0.2 / n2, 0.1 / n2, 0}},
                         {{-0.95, -1.9, 2}, n2, {-0.2 / n2, 0.1 / n2, 0}}};
    cdpr_pose pa = {cdpr_v3(0, 0, 1), {0, 0, 0}};
    check_pose(m, pa, A);
    /* Pose B: origin (0.2, -0.1, 0.5), yaw pi/2, so R b = (-b_y, b_x, b_z):
     *  R b1 = (0, 0.1, 0), R b2 = (-0.1, -0.05, 0), R b3 = (0.1, -0.05, 0)
     *  l1 = (2 - 0 - 0.2, 0 - 0.1 + 0.1, 3 - 0.5) = (1.8, 0, 2.5)
     *  l2 = (-1 + 0.1 - 0.2, 2 + 0.05 + 0.1, 2.5) = (-1.1, 2.15, 2.5)
     *  l3 = (-1 - 0.1 - 0.2, -2 + 0.05 + 0.1, 2.5) = (-1.3, -1.85, 2.5)
     *  |l1| = sqrt(3.24 + 6.25), |l2| = sqrt(1.21 + 4.6225 + 6.25), |l3| = sqrt(1.69 + 3.4225 + 6.25)
     *  Rb1 x l1 = (0.1 * 2.5, 0, -0.1 * 1.8) = (0.25, 0, -0.18)
     *  Rb2 x l2 = (-0.05 * 2.5, 0.1 * 2.5, -0.1 * 2.15 - 0.05 * 1.1) = (-0.125, 0.25, -0.27)
     *  Rb3 x l3 = (-0.05 * 2.5, -0.1 * 2.5, 0.1 * -1.85 - 0.05 * 1.3) = (-0.125, -0.25, -0.25) */
    const double q1 = 3.0805843601498726, q2 = 3.4759890678769403, q3 = 3.370830758136635;
    expect_cable B[3] = {{{1.8, 0, 2.5}, q1, {0.25 / q1, 0, -0.18 / q1}},
                         {{-1.1, 2.15, 2.5}, q2, {-0.125 / q2, 0.25 / q2, -0.27 / q2}},
                         {{-1.3, -1.85, 2.5}, q3, {-0.125 / q3, -0.25 / q3, -0.25 / q3}}};
    cdpr_pose pb = {cdpr_v3(0.2, -0.1, 0.5), {0, 0, TEST_PI / 2}};
    check_pose(m, pb, B);
    cdpr_model_destroy(m);
}

static void test_square_robot_hand(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    /* At (0, 0, 4), no rotation; c = 0.4 / sqrt 2 = 0.28284271247461906, 10 - c = 9.717157287525382.
     *  upper_j: a = (+-10, +-10, 15), b = (+-c, +-c, 0.25): l = (+-(10 - c), +-(10 - c), 15 - 4 - 0.25 = 10.75)
     *           |l| = sqrt(2 (10 - c)^2 + 10.75^2) = 17.447314736113842
     *           b x l for tower 1 (-,-): x = -c 10.75 - 0.25 (c - 10) = 2.5 - 11 c = -0.6112698372208092,
     *           y = -(2.5 - 11 c), z = 0; divided by |l|: -+0.03503518142855269
     *  lower_j: a = (+-10, +-10, 3.75), b = (+-c, +-c, -0.25): l = (+-(10 - c), +-(10 - c), 3.75 - 4 + 0.25 = 0)
     *           |l| = sqrt 2 (10 - c) = 10 sqrt 2 - 0.4 = 13.74213562373095
     *           b x l for tower 1: x = 0.25 (c - 10), y = -0.25 (c - 10), z = 0; /|l| = -+0.25 / sqrt 2 */
    const double d = 9.717157287525382, nu = 17.447314736113842, nl = 13.74213562373095;
    const double mu = 0.03503518142855269, ml = 0.1767766952966369;
    expect_cable P[8] = {
        {{-d, -d, 10.75}, nu, {-mu, mu, 0}}, {{d, -d, 10.75}, nu, {-mu, -mu, 0}},
        {{d, d, 10.75}, nu, {mu, -mu, 0}},   {{-d, d, 10.75}, nu, {mu, mu, 0}},
        {{-d, -d, 0}, nl, {-ml, ml, 0}},     {{d, -d, 0}, nl, {-ml, -ml, 0}},
        {{d, d, 0}, nl, {ml, -ml, 0}},       {{-d, d, 0}, nl, {ml, ml, 0}},
    };
    cdpr_pose p0 = {cdpr_v3(0, 0, 4), {0, 0, 0}};
    check_pose(m, p0, P);
    /* At (1, -2, 6): l = a - b - (1, -2, 6); for upper1 (-10 + c - 1, -10 + c + 2, 15 - 0.25 - 6)
     * = (-10.717157287525382, -7.717157287525382, 8.75); lower z = 3.75 + 0.25 - 6 = -2.
     * Lengths and moment columns b x l / |l| evaluated by a separate Python script (plain floats). */
    const double e = 10.717157287525382, f = 7.7171572875253815, g = 8.717157287525382, h = 11.717157287525382;
    expect_cable Q[8] = {
        {{-e, -f, 8.75}, 15.84217399620281, {-0.034438733749695055, -0.01290325354193339, -0.05356134439801255}},
        {{g, -f, 8.75}, 14.56385415251962, {-0.037461540506925656, -0.020295754762171492, 0.019420869607217672}},
        {{g, h, 8.75}, 17.024779178481758, {-0.026691423305083506, -0.017362011522896653, 0.049840772002279043}},
        {{-e, h, 8.75}, 18.130409130137345, {-0.025063724953292676, -0.011274736618526626, -0.015600459451544452}},
        {{-e, -f, -2}, 13.357094628921534, {-0.10208836089096467, 0.15823829625011515, -0.06352640008902657}},
        {{g, -f, -2}, 11.812846726164823, {-0.11543397866255199, -0.13659737862830817, 0.02394365380599897}},
        {{g, h, -2}, 14.74044117643926, {0.16034824661218625, -0.10946781562489799, 0.05756463644928908}},
        {{-e, h, -2}, 16.004662921354125, {0.14768220415179648, 0.13206175645924062, -0.017672519181721635}},
    };
    cdpr_pose p1 = {cdpr_v3(1, -2, 6), {0, 0, 0}};
    check_pose(m, p1, Q);
    cdpr_model_destroy(m);
}

/* Lengths at the pose whose position is p + dp and whose rotation is Rot(phi) R(pose). */
static void lengths_perturbed(const cdpr_model *m, cdpr_pose pose, cdpr_vec3 dp, cdpr_vec3 phi, double *len)
{
    cdpr_mat3 R = cdpr_m3_mul(test_rotvec(phi), cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]));
    cdpr_pose q;
    q.p = cdpr_v3_add(pose.p, dp);
    cdpr_m3_to_rpy(R, q.rpy);
    cdpr_cable_vectors(m, q, NULL, len);
}

/* Largest |J^T - (minus the central-difference gradient of the lengths)| at pose. */
static double fd_error(const cdpr_model *m, cdpr_pose pose)
{
    int n = m->n_cables;
    double JT[6 * 16], lp[16], lm[16], worst = 0.0;
    const double h = 1e-5;
    cdpr_structure_matrix(m, pose, JT);
    for (int k = 0; k < 6; ++k) {
        double e[3] = {0, 0, 0};
        e[k % 3] = h;
        cdpr_vec3 dv = cdpr_v3(e[0], e[1], e[2]), zero = cdpr_v3(0, 0, 0);
        lengths_perturbed(m, pose, k < 3 ? dv : zero, k < 3 ? zero : dv, lp);
        lengths_perturbed(m, pose, k < 3 ? cdpr_v3_scale(dv, -1) : zero, k < 3 ? zero : cdpr_v3_scale(dv, -1), lm);
        for (int i = 0; i < n; ++i) {
            double grad = (lp[i] - lm[i]) / (2 * h);
            double err = fabs(JT[6 * i + k] + grad);
            if (err > worst) worst = err;
        }
    }
    return worst;
}

static void test_structure_matrix_finite_difference(void **state)
{
    (void)state;
    cdpr_rng rng;
    cdpr_rng_seed(&rng, 20240611, 1);
    test_robot rp, rs;
    test_square_robot(&rp, 1);
    test_small_robot(&rs, 1);
    cdpr_model *mp = test_build(&rp), *ms = test_build(&rs);
    double worst = 0.0;
    for (int trial = 0; trial < 40; ++trial) {
        int paper = trial % 2 == 0;
        double span = paper ? 6.0 : 0.5, zc = paper ? 5.0 : 1.5;
        cdpr_pose pose;
        pose.p = cdpr_v3(span * (2 * cdpr_rng_uniform(&rng) - 1), span * (2 * cdpr_rng_uniform(&rng) - 1),
                         zc + span * 0.5 * (2 * cdpr_rng_uniform(&rng) - 1));
        for (int k = 0; k < 3; ++k) pose.rpy[k] = 0.4 * (2 * cdpr_rng_uniform(&rng) - 1);
        double e = fd_error(paper ? mp : ms, pose);
        if (e > worst) worst = e;
    }
    print_message("J^T vs central difference of |l_i|: worst error %.3g\n", worst);
    assert_true(worst < 1e-7);
    cdpr_model_destroy(mp);
    cdpr_model_destroy(ms);
}

/* The plant's resultant wrench about the centre of mass equals J^T f, moved from the platform
 * origin to the centre of mass (eq. 2, 5), for rigid towers at a tilted pose. */
static void test_plant_wrench_is_JT_f(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    r.def.platform.com = cdpr_v3(0.03, -0.02, 0.05);
    cdpr_model *m = test_build(&r);
    cdpr_pose pose = {cdpr_v3(0.7, -1.1, 4.5), {0.05, -0.08, 0.3}};
    double len[8], l0[8], JT[48];
    cdpr_cable_vectors(m, pose, NULL, len);
    for (int i = 0; i < 8; ++i) l0[i] = len[i] - 1e-3 * (1 + 0.1 * i); /* all taut */
    cdpr_structure_matrix(m, pose, JT);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    cdpr_vec3 F = cdpr_v3(0, 0, 0), Mo = cdpr_v3(0, 0, 0);
    double scale = 0.0;
    for (int i = 0; i < 8; ++i) {
        /* rigid towers: tension is the cable law at stretch |l_i| - l0 */
        double T = cdpr_cable_force(&m->cables[i].law, l0[i], len[i] - l0[i], 0.0);
        /* the plant builds |l_i| from the centre of mass, this test from the origin: the two lengths
         * differ by rounding (a few ulp of 17 m), which the stiffness ES / l0 turns into tension */
        assert_near(w->tension[i], T, m->cables[i].law.ES / l0[i] * 8.0 * DBL_EPSILON * len[i]);
        F = cdpr_v3_add(F, cdpr_v3_scale(cdpr_v3(JT[6 * i], JT[6 * i + 1], JT[6 * i + 2]), T));
        Mo = cdpr_v3_add(Mo, cdpr_v3_scale(cdpr_v3(JT[6 * i + 3], JT[6 * i + 4], JT[6 * i + 5]), T));
        scale += T;
    }
    /* moment about the centre of mass c = r + R com: M_c = M_o - (R com) x F */
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_vec3 Mc = cdpr_v3_sub(Mo, cdpr_v3_cross(cdpr_m3_mul_v(R, r.def.platform.com), F));
    double err = fmax(cdpr_v3_norm(cdpr_v3_sub(w->force, F)), cdpr_v3_norm(cdpr_v3_sub(w->moment, Mc)));
    print_message("plant wrench vs J^T f: %.3g N (sum of tensions %.1f N)\n", err, scale);
    assert_true(err < 1e-12 * scale);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_robot_hand),
        cmocka_unit_test(test_square_robot_hand),
        cmocka_unit_test(test_structure_matrix_finite_difference),
        cmocka_unit_test(test_plant_wrench_is_JT_f),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

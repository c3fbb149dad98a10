/* test_statics.c — tension distribution, pre-tensioned rest lengths and static equilibrium on the
 * square test robot.
 *
 * References: the symmetric closed form of the distribution at (0, 0, 4); the wrench balance
 * W T = -m g summed by hand from the geometry; the linear cable law inverted by hand; the target
 * pose for rigid towers (the distribution was built to hold the platform there); symmetry and the
 * hand-summed residual for flexible towers.
 */
#include "cdpr/plant.h"
#include "cdpr/statics.h"
#include "cdpr_test.h"
#include "test_robots.h"

static const double T_REF[8] = {2000, 2000, 2000, 2000, 1000, 1000, 1000, 1000};

/* Net force and moment about the centre of mass of tensions T at pose plus gravity, summed by the
 * test from the anchor geometry (a_i undeformed, b_i from the definition). */
static void hand_wrench(const test_robot *r, cdpr_pose pose, const double *T, cdpr_vec3 *F, cdpr_vec3 *M)
{
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_vec3 c = cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, r->def.platform.com));
    *F = cdpr_v3_scale(r->def.gravity, r->def.platform.mass);
    *M = cdpr_v3(0, 0, 0);
    for (int i = 0; i < r->def.n_cables; ++i) {
        const cdpr_cable_def *cd = &r->cables[i];
        cdpr_vec3 base = r->towers[cd->tower].base;
        cdpr_vec3 a = cdpr_v3(base.x, base.y, base.z + cd->height);
        cdpr_vec3 arm = cdpr_m3_mul_v(R, cdpr_v3_sub(cd->distal, r->def.platform.com));
        cdpr_vec3 l = cdpr_v3_sub(a, cdpr_v3_add(c, arm));
        cdpr_vec3 f = cdpr_v3_scale(l, T[i] / cdpr_v3_norm(l));
        *F = cdpr_v3_add(*F, f);
        *M = cdpr_v3_add(*M, cdpr_v3_cross(arm, f));
    }
}

static void test_distribution_closed_form(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_pose pose = {cdpr_v3(0, 0, 4), {0, 0, 0}};
    double T[8];
    assert_int_equal(cdpr_tension_distribution(m, pose, T_REF, T), 0);
    /* At (0, 0, 4) the lower cables are horizontal (u_z = 0) and the reference tensions already
     * balance every component except the vertical force; by the 4-fold symmetry the least-squares
     * correction is T_i = T_ref,i + lambda u_z,i, so the lower tensions stay 1000 N and
     * 4 T_u u_z = m g: T_u = m g |l_u| / (4 * 10.75) = 350 * 9.81 * 17.447314736113842 / 43 N. */
    double Tu = 350.0 * 9.81 * 17.447314736113842 / 43.0, worst = 0.0;
    for (int i = 0; i < 4; ++i) worst = fmax(worst, fabs(T[i] - Tu) / Tu);
    for (int i = 4; i < 8; ++i) worst = fmax(worst, fabs(T[i] - 1000.0) / 1000.0);
    print_message("distribution at (0, 0, 4): T_upper = %.9f N (hand %.9f), worst relative error %.2g\n", T[0], Tu, worst);
    assert_true(worst < 1e-9);
    cdpr_model_destroy(m);
}

static void test_distribution_balances_weight(void **state)
{
    (void)state;
    /* level poses (the paper's targets) and, for the centred platform, two tilted ones */
    const cdpr_pose poses[6] = {{cdpr_v3(0, 0, 4), {0, 0, 0}},
                                {cdpr_v3(1.0, -2.0, 6.0), {0, 0, 0}},
                                {cdpr_v3(-3.0, 2.5, 5.0), {0, 0, 0}},
                                {cdpr_v3(0.1, 0.05, 4.0), {0, 0, 0}},
                                {cdpr_v3(0, 0, 4.0), {0.03, 0, 0}},
                                {cdpr_v3(0, 0, 5.0), {0, -0.02, 0}}};
    const cdpr_vec3 coms[2] = {{0, 0, 0}, {0.02, 0.01, -0.05}};
    double worst = 0.0;
    for (int c = 0; c < 2; ++c) {
        test_robot r;
        test_square_robot(&r, 1);
        r.def.platform.com = coms[c];
        cdpr_model *m = test_build(&r);
        double weight = 350.0 * 9.81;
        for (int k = 0; k < (c == 0 ? 6 : 4); ++k) {
            double T[8];
            assert_int_equal(cdpr_tension_distribution(m, poses[k], T_REF, T), 0);
            for (int i = 0; i < 8; ++i) assert_true(T[i] > 0.0);
            cdpr_vec3 F, M;
            hand_wrench(&r, poses[k], T, &F, &M);
            double e = fmax(cdpr_v3_norm(F), cdpr_v3_norm(M)) / weight;
            if (e > worst) worst = e;
        }
        cdpr_model_destroy(m);
    }
    print_message("distribution: hand-summed residual wrench, worst %.2g of the weight\n", worst);
    assert_true(worst < 1e-9);
    /* a yawed platform cannot be held without an external moment: at the centre every cable's yaw
     * moment has the restoring sign, so no positive tensions cancel it */
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_pose yawed = {cdpr_v3(0, 0, 4), {0, 0, 0.01}};
    double T[8];
    assert_int_equal(cdpr_tension_distribution(m, yawed, T_REF, T), -2);
    cdpr_model_destroy(m);
}

static void test_rest_lengths_for_tensions(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_pose pose = {cdpr_v3(1.0, -2.0, 6.0), {0, 0, 0}};
    double T[8], l0[8], len[8];
    assert_int_equal(cdpr_tension_distribution(m, pose, T_REF, T), 0);
    cdpr_rest_lengths_for_tensions(m, pose, T, l0);
    cdpr_cable_vectors(m, pose, NULL, len);
    /* hundreds of newtons stretch a cable by ~1 mm, b dl ~ 200: the activation is 1 in double
     * precision and ES (L - l0) / l0 = T gives l0 = L ES / (ES + T) */
    double worst = 0.0;
    for (int i = 0; i < 8; ++i) {
        double ES = m->cables[i].law.ES;
        worst = fmax(worst, fabs(l0[i] - len[i] * ES / (ES + T[i])) / len[i]);
    }
    print_message("rest lengths for tensions vs L ES / (ES + T): worst %.2g (relative)\n", worst);
    assert_true(worst < 1e-15);
    cdpr_model_destroy(m);
}

/* Rest lengths that hold the square test robot at (0, 0, 4) if the towers were rigid. */
static void pretensioned_rest_lengths(const cdpr_model *m, double *l0)
{
    cdpr_pose target = {cdpr_v3(0, 0, 4), {0, 0, 0}};
    double T[8];
    assert_int_equal(cdpr_tension_distribution(m, target, T_REF, T), 0);
    cdpr_rest_lengths_for_tensions(m, target, T, l0);
}

static void test_equilibrium_rigid_towers(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double l0[8];
    pretensioned_rest_lengths(m, l0);
    cdpr_pose guess = {cdpr_v3(0.05, -0.03, 4.1), {0.02, -0.01, 0.03}}, eq;
    double rel = -1.0;
    cdpr_status st = cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), guess, &eq, &rel);
    assert_int_equal(st, CDPR_OK);
    double ep = cdpr_v3_norm(cdpr_v3_sub(eq.p, cdpr_v3(0, 0, 4)));
    double ea = fmax(fabs(eq.rpy[0]), fmax(fabs(eq.rpy[1]), fabs(eq.rpy[2])));
    double res[6];
    cdpr_static_residual(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), eq, res);
    double rr = 0.0;
    for (int k = 0; k < 6; ++k) rr = fmax(rr, fabs(res[k]) / (350.0 * 9.81));
    print_message("rigid towers: equilibrium off the target by %.2g m, %.2g rad; residual %.2g (reported %.2g) of the "
                  "weight\n", ep, ea, rr, rel);
    assert_true(ep < 1e-9);
    assert_true(ea < 1e-9);
    assert_true(rr < 1e-9);
    assert_true(rel >= 0.0 && rel < 1e-9);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

static void test_equilibrium_flexible_towers_sags(void **state)
{
    (void)state;
    test_robot r, rr;
    test_square_robot(&r, 0);
    test_square_robot(&rr, 1);
    cdpr_model *m = test_build(&r), *mr = test_build(&rr);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double l0[8];
    pretensioned_rest_lengths(mr, l0); /* built for rigid towers */
    cdpr_pose guess = {cdpr_v3(0, 0, 4), {0, 0, 0}}, eq;
    double rel = -1.0;
    cdpr_status st = cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), guess, &eq, &rel);
    assert_int_equal(st, CDPR_OK);
    double sag = 4.0 - eq.p.z;
    /* the towers bend toward the platform, the cables lose stretch, the platform sinks; by symmetry
     * it sinks straight down without turning */
    assert_true(sag > 1e-4);
    assert_true(fabs(eq.p.x) < 1e-9 && fabs(eq.p.y) < 1e-9);
    for (int k = 0; k < 3; ++k) assert_true(fabs(eq.rpy[k]) < 1e-9);
    /* residual: the library's, and summed by hand from the solved tensions */
    double res[6];
    cdpr_static_residual(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), eq, res);
    double weight = 350.0 * 9.81, r_lib = 0.0;
    for (int k = 0; k < 6; ++k) r_lib = fmax(r_lib, fabs(res[k]) / weight);
    cdpr_vec3 F, M;
    hand_wrench(&r, eq, w->tension, &F, &M);
    double r_hand = fmax(cdpr_v3_norm(F), cdpr_v3_norm(M)) / weight;
    /* all four towers bend alike */
    double tip = cdpr_v3_norm(w->tower_tip[0]), spread = 0.0;
    for (int j = 1; j < 4; ++j) spread = fmax(spread, fabs(cdpr_v3_norm(w->tower_tip[j]) - tip));
    print_message("flexible towers: sag %.6f mm, tower tip %.4f mm (spread %.2g m); residual %.2g (hand %.2g, "
                  "reported %.2g) of the weight\n", 1e3 * sag, 1e3 * tip, spread, r_lib, r_hand, rel);
    assert_true(r_lib < 1e-9);
    assert_true(r_hand < 1e-9);
    assert_true(rel < 1e-9);
    assert_true(tip > 0.0 && spread < 1e-12);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
    cdpr_model_destroy(mr);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_distribution_closed_form),
        cmocka_unit_test(test_distribution_balances_weight),
        cmocka_unit_test(test_rest_lengths_for_tensions),
        cmocka_unit_test(test_equilibrium_rigid_towers),
        cmocka_unit_test(test_equilibrium_flexible_towers_sags),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_tower.c — towers as cantilever beams (eq. 7) solved together with their cables.
 *
 * The platform is held fixed (cdpr_plant_forces at a given state) and the reported tensions,
 * tower deflections and cable elongations are checked against hand formulas: the tip deflection
 * L^3 F_h / (3 E I) of eq. 7, the cantilever influence coefficients for several loads
 * (superposition), the two elongation rules (paper: the anchor's horizontal deflection; projected:
 * its component along the cable), the closed-form solution of the linear (fully active) case and
 * the consistency of the solve (tension = cable law at stretch L - l0 - e).
 */
#include <stdlib.h>
#include <string.h>

#include "cdpr/plant.h"
#include "cdpr_test.h"
#include "test_robots.h"

/* E I of the paper's tube, 0.5 m x 10 mm steel: I = pi / 64 (0.5^4 - 0.48^4). */
static double paper_EI(void)
{
    double D = 0.5, d = 0.48;
    return 200e9 * TEST_PI / 64.0 * (D * D * D * D - d * d * d * d);
}

/* Deflection at height z of a cantilever (clamped at 0) under a unit horizontal load at height a:
 * z <= a: z^2 (3 a - z) / (6 E I); z >= a: a^2 (3 z - a) / (6 E I). */
static double influence(double EI, double z, double a)
{
    return z <= a ? z * z * (3 * a - z) / (6 * EI) : a * a * (3 * z - a) / (6 * EI);
}

/* One flexible tower at the origin of the given height, no cables yet. */
static void one_tower_robot(test_robot *r, double height, cdpr_tower_coupling coupling)
{
    memset(r, 0, sizeof *r);
    r->def = cdpr_default_robot_def();
    r->def.n_towers = 1;
    r->towers[0] = cdpr_default_tower_def();
    r->towers[0].base = cdpr_v3(0, 0, 0);
    r->towers[0].height = height;
    r->towers[0].E = 200e9;
    r->towers[0].outer_diameter = 0.5;
    r->towers[0].wall = 0.010;
    r->def.tower_coupling = coupling;
    r->def.platform.mass = 100.0;
    r->def.platform.inertia = cdpr_cylinder_inertia(100.0, 0.4, 0.5);
    test_robot_link(r);
}

static void add_cable(test_robot *r, double height, cdpr_vec3 distal)
{
    cdpr_cable_def *c = &r->cables[r->def.n_cables++];
    *c = cdpr_default_cable_def();
    c->tower = 0;
    c->height = height;
    c->distal = distal;
}

static void single_cable_case(cdpr_tower_coupling coupling)
{
    /* tower 10 m; cable from the top (0, 0, 10) to the platform centre at (6, 0, 2):
     * l = (-6, 0, 8), |l| = 10, u = (-0.6, 0, 0.8); its pull on the tower, -u, has the horizontal
     * part 0.6 along +x. Rest length 9.99 m: 10 mm of geometric stretch. */
    test_robot r;
    one_tower_robot(&r, 10.0, coupling);
    add_cable(&r, 10.0, cdpr_v3(0, 0, 0));
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY], l0[1] = {9.99};
    cdpr_pose pose = {cdpr_v3(6, 0, 2), {0, 0, 0}};
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);

    double EI = paper_EI(), T = w->tension[0], Fh = 0.6 * T;
    double tip = 1000.0 * Fh / (3.0 * EI); /* eq. 7: L^3 F / (3 E I), L = 10 */
    double err_tip = fabs(w->tower_tip[0].x - tip) / tip;
    assert_true(err_tip < 1e-9);
    assert_near(w->tower_tip[0].y, 0.0, 1e-15);
    assert_near(w->tower_tip[0].z, 0.0, 0.0);
    /* the cable hangs at the top: its anchor moves by the tip deflection */
    assert_true(fabs(w->anchor_disp[0].x - tip) / tip < 1e-9);
    /* elongation: the paper takes the horizontal deflection itself, the projected rule its
     * component along the pull direction (-u) = 0.6 of it */
    double e_expect = coupling == CDPR_TOWER_PAPER ? tip : 0.6 * tip;
    double err_e = fabs(w->elongation[0] - e_expect) / e_expect;
    assert_true(err_e < 1e-9);
    /* the solve is consistent: T = law(L - l0 - e) */
    const cdpr_cable_law *law = &m->cables[0].law;
    double stretch = 10.0 - 9.99 - w->elongation[0];
    assert_near(w->stretch[0], stretch, 1e-15);
    double err_c = fabs(T - cdpr_cable_force(law, 9.99, stretch, 0.0));
    assert_true(err_c < 1e-9);
    /* closed form: the stretch is millimetres (b dl ~ 500), so the activation is 1 in double
     * precision and T = k (g - e) with e = c T: T = k g / (1 + k c), k = ES / l0,
     * c = (L^3 / 3EI) * 0.6 * (1 for the paper rule, 0.6 projected) */
    double k = law->ES / 9.99, c = 1000.0 / (3.0 * EI) * 0.6 * (coupling == CDPR_TOWER_PAPER ? 1.0 : 0.6);
    double T_hand = k * 0.01 / (1.0 + k * c);
    double err_T = fabs(T - T_hand) / T_hand;
    assert_true(err_T < 1e-9);
    print_message("%s coupling: T = %.6f N, tip %.6e m; errors: tip %.2g, elongation %.2g (relative), "
                  "consistency %.2g N, closed form %.2g (relative)\n",
                  coupling == CDPR_TOWER_PAPER ? "paper" : "projected", T, tip, err_tip, err_e, err_c, err_T);

    /* moving platform: the damper of eq. 4 sees the length rate (-u . v) */
    cdpr_vec3 v = cdpr_v3(0.01, 0.02, -0.03);
    cdpr_plant_state_from_pose(m, pose, v, cdpr_v3(0, 0, 0), y);
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    double rate = -(-0.6 * v.x + 0.8 * v.z);
    assert_near(w->length_rate[0], rate, 1e-16);
    stretch = 10.0 - 9.99 - w->elongation[0];
    double err_m = fabs(w->tension[0] - cdpr_cable_force(law, 9.99, stretch, rate));
    assert_true(err_m < 1e-9);
    tip = 1000.0 * 0.6 * w->tension[0] / (3.0 * EI);
    assert_true(fabs(w->tower_tip[0].x - tip) / tip < 1e-9);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

static void test_single_cable_paper(void **state)
{
    (void)state;
    single_cable_case(CDPR_TOWER_PAPER);
}

static void test_single_cable_projected(void **state)
{
    (void)state;
    single_cable_case(CDPR_TOWER_PROJECTED);
}

/* The solve must stay consistent where the activation is close to, but not exactly, 1: final
 * stretches of 25/b .. 45/b (a - b dl from -20 to -40, 1 - s from 2e-9 to 4e-18). Single cable
 * at the top of a 10 m tower to (6, 0, 2) as above; geometric stretch g = dl_target (1 + k c). */
static void test_consistent_near_full_activation(void **state)
{
    (void)state;
    test_robot r;
    one_tower_robot(&r, 10.0, CDPR_TOWER_PAPER);
    add_cable(&r, 10.0, cdpr_v3(0, 0, 0));
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    const cdpr_cable_law *law = &m->cables[0].law;
    double y[CDPR_NY];
    cdpr_pose pose = {cdpr_v3(6, 0, 2), {0, 0, 0}};
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    double kc = law->ES / 10.0 * 1000.0 / (3.0 * paper_EI()) * 0.6, worst = 0.0, worst_bdl = 0.0;
    for (int s = 0; s <= 40; ++s) {
        double bdl = 25.0 + 0.5 * s;
        double l0[1] = {10.0 - bdl / law->act_b * (1.0 + kc)};
        cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
        assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
        double err = fabs(w->tension[0] - cdpr_cable_force(law, l0[0], 10.0 - l0[0] - w->elongation[0], 0.0));
        if (err > worst) {
            worst = err;
            worst_bdl = law->act_b * w->stretch[0];
        }
    }
    print_message("near full activation: worst |T - law(L - l0 - e)| = %.3g N at b*dl = %.2f\n", worst, worst_bdl);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
    assert_true(worst < 1e-9);
}

/* Two cables on one 12 m tower: A at 10 m to the platform point (3, 3, 2), B at 6 m to (0, 3, 2).
 * l_A = (-3, -3, 8), l_B = (0, -3, 4) (|l_B| = 5, u_B = (0, -0.6, 0.8)). Pull directions on the
 * tower (horizontal parts): h_A = (3, 3) / sqrt 82, h_B = (0, 0.6). Superposition of cantilever
 * loads: d_A = C(10,10) T_A h_A + C(10,6) T_B h_B, d_B = C(6,10) T_A h_A + C(6,6) T_B h_B,
 * tip = C(12,10) T_A h_A + C(12,6) T_B h_B. */
static void two_cable_case(cdpr_tower_coupling coupling)
{
    test_robot r;
    one_tower_robot(&r, 12.0, coupling);
    add_cable(&r, 10.0, cdpr_v3(0, 0, 0));
    add_cable(&r, 6.0, cdpr_v3(-3, 0, 0));
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    const double LA = sqrt(82.0), LB = 5.0;
    double y[CDPR_NY], l0[2] = {LA - 0.008, LB - 0.004};
    cdpr_pose pose = {cdpr_v3(3, 3, 2), {0, 0, 0}};
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);

    double EI = paper_EI(), TA = w->tension[0], TB = w->tension[1];
    double hAx = 3.0 / LA, hAy = 3.0 / LA, hBx = 0.0, hBy = 0.6;
    double dAx = influence(EI, 10, 10) * TA * hAx + influence(EI, 10, 6) * TB * hBx;
    double dAy = influence(EI, 10, 10) * TA * hAy + influence(EI, 10, 6) * TB * hBy;
    double dBx = influence(EI, 6, 10) * TA * hAx + influence(EI, 6, 6) * TB * hBx;
    double dBy = influence(EI, 6, 10) * TA * hAy + influence(EI, 6, 6) * TB * hBy;
    double tx = influence(EI, 12, 10) * TA * hAx + influence(EI, 12, 6) * TB * hBx;
    double ty = influence(EI, 12, 10) * TA * hAy + influence(EI, 12, 6) * TB * hBy;
    double scale = hypot(tx, ty), err_d = 0.0;
    err_d = fmax(err_d, fabs(w->anchor_disp[0].x - dAx) / scale);
    err_d = fmax(err_d, fabs(w->anchor_disp[0].y - dAy) / scale);
    err_d = fmax(err_d, fabs(w->anchor_disp[1].x - dBx) / scale);
    err_d = fmax(err_d, fabs(w->anchor_disp[1].y - dBy) / scale);
    double err_tip = fmax(fabs(w->tower_tip[0].x - tx), fabs(w->tower_tip[0].y - ty)) / scale;
    assert_true(err_d < 1e-9);
    assert_true(err_tip < 1e-9);
    /* elongations: paper rule d . h_hat (unit horizontal pull), projected rule d . (-u) */
    double qA = coupling == CDPR_TOWER_PAPER ? 1.0 : 3.0 * sqrt(2.0) / LA; /* |h_A| = sqrt(18) / sqrt(82) */
    double qB = coupling == CDPR_TOWER_PAPER ? 1.0 : 0.6;
    double eA = qA * (dAx * hAx + dAy * hAy) / hypot(hAx, hAy), eB = qB * (dBx * hBx + dBy * hBy) / hypot(hBx, hBy);
    double err_e = fmax(fabs(w->elongation[0] - eA) / fabs(eA), fabs(w->elongation[1] - eB) / fabs(eB));
    assert_true(err_e < 1e-9);
    /* consistency of the solve */
    double err_c = 0.0;
    for (int i = 0; i < 2; ++i) {
        double L = i == 0 ? LA : LB;
        double f = cdpr_cable_force(&m->cables[i].law, l0[i], L - l0[i] - w->elongation[i], 0.0);
        err_c = fmax(err_c, fabs(w->tension[i] - f));
    }
    assert_true(err_c < 1e-9);
    /* closed form (activation 1): (I + K G) T = K g with G_ab = C(z_a, z_b) (h_b . q_a) */
    double kA = m->cables[0].law.ES / l0[0], kB = m->cables[1].law.ES / l0[1];
    double qAx = qA * hAx / hypot(hAx, hAy), qAy = qA * hAy / hypot(hAx, hAy), qBx = 0.0, qBy = qB;
    double G11 = influence(EI, 10, 10) * (hAx * qAx + hAy * qAy), G12 = influence(EI, 10, 6) * (hBx * qAx + hBy * qAy);
    double G21 = influence(EI, 6, 10) * (hAx * qBx + hAy * qBy), G22 = influence(EI, 6, 6) * (hBx * qBx + hBy * qBy);
    double a11 = 1 + kA * G11, a12 = kA * G12, a21 = kB * G21, a22 = 1 + kB * G22;
    double b1 = kA * 0.008, b2 = kB * 0.004, det = a11 * a22 - a12 * a21;
    double TA_hand = (b1 * a22 - a12 * b2) / det, TB_hand = (a11 * b2 - a21 * b1) / det;
    double err_T = fmax(fabs(TA - TA_hand) / TA_hand, fabs(TB - TB_hand) / TB_hand);
    assert_true(err_T < 1e-9);
    print_message("%s coupling, two cables: T = (%.4f, %.4f) N, tip (%.4e, %.4e) m; errors: anchors %.2g, tip %.2g, "
                  "elongations %.2g (relative), consistency %.2g N, closed form %.2g (relative)\n",
                  coupling == CDPR_TOWER_PAPER ? "paper" : "projected", TA, TB, tx, ty, err_d, err_tip, err_e, err_c,
                  err_T);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

static void test_two_cables_paper(void **state)
{
    (void)state;
    two_cable_case(CDPR_TOWER_PAPER);
}

static void test_two_cables_projected(void **state)
{
    (void)state;
    two_cable_case(CDPR_TOWER_PROJECTED);
}

/* The square test robot at (0, 0, 4): each tower carries upper_j (top, 15 m) and lower_j (3.75 m).
 * tip_j = C(15, 15) T_u h_u + C(15, 3.75) T_l h_l, both pulls along the tower's diagonal. */
/* 3x3 determinant of rows (a, b, c). */
static double det3(const double a[3], const double b[3], const double c[3])
{
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
}

/* Three cables on one 12 m tower (the general branch of the tower solve, k = 3): anchors at 11, 7 and
 * 3 m to the platform points (4, 3, 2), (0, 5, 2) and (-3, 4, 2) (distal anchors of a platform whose
 * origin is at (0, 0, 2)), so that the three cables pull the tower in three directions. Fully active: the hand
 * solve of (I + K G) T = K g by Cramer's rule with G_ab = C(z_a, z_b) (h_b . q_a). Then a rest
 * length near slack sends the solve through Newton on the full law: T = law(L - l0 - e) must hold. */
static void three_cable_case(cdpr_tower_coupling coupling)
{
    test_robot r;
    one_tower_robot(&r, 12.0, coupling);
    const double z[3] = {11.0, 7.0, 3.0};
    const cdpr_vec3 P[3] = {cdpr_v3(4, 3, 2), cdpr_v3(0, 5, 2), cdpr_v3(-3, 4, 2)};
    for (int a = 0; a < 3; ++a) add_cable(&r, z[a], cdpr_v3_sub(P[a], cdpr_v3(0, 0, 2)));
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double L[3], hx[3], hy[3], qx[3], qy[3], l0[3];
    for (int a = 0; a < 3; ++a) {
        cdpr_vec3 l = cdpr_v3_sub(cdpr_v3(0, 0, z[a]), P[a]);
        L[a] = cdpr_v3_norm(l);
        hx[a] = -l.x / L[a];
        hy[a] = -l.y / L[a];
        double hn = hypot(hx[a], hy[a]);
        qx[a] = coupling == CDPR_TOWER_PAPER ? hx[a] / hn : hx[a];
        qy[a] = coupling == CDPR_TOWER_PAPER ? hy[a] / hn : hy[a];
        l0[a] = L[a] - 0.004;
    }
    double y[CDPR_NY];
    cdpr_pose pose = {cdpr_v3(0, 0, 2), {0, 0, 0}};
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    double EI = paper_EI(), A[3][3], bv[3];
    for (int a = 0; a < 3; ++a) {
        double k = m->cables[a].law.ES / l0[a];
        for (int b = 0; b < 3; ++b)
            A[a][b] = (a == b) + k * influence(EI, z[a], z[b]) * (hx[b] * qx[a] + hy[b] * qy[a]);
        bv[a] = k * (L[a] - l0[a]);
    }
    double D = det3(A[0], A[1], A[2]), err_T = 0.0;
    for (int c = 0; c < 3; ++c) {
        double M[3][3];
        memcpy(M, A, sizeof M);
        for (int a = 0; a < 3; ++a) M[a][c] = bv[a];
        double Tc = det3(M[0], M[1], M[2]) / D;
        err_T = fmax(err_T, fabs(w->tension[c] - Tc) / Tc);
        assert_true(cdpr_cable_fully_active(&m->cables[c].law, w->stretch[c])); /* the linear law holds */
    }
    assert_true(err_T < 1e-9);
    /* near slack on the middle cable: scan its geometric stretch up to the first one whose activation
     * lies in (0.2, 0.8), where the law is far from linear */
    double s1 = 0.0;
    for (int step = 1; step <= 4000 && !(s1 > 0.2 && s1 < 0.8); ++step) {
        l0[1] = L[1] - 1e-6 * step;
        assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
        s1 = cdpr_activation(m->cables[1].law.act_a, m->cables[1].law.act_b, w->stretch[1]);
    }
    double err_c = 0.0;
    for (int a = 0; a < 3; ++a) {
        double f = cdpr_cable_force(&m->cables[a].law, l0[a], L[a] - l0[a] - w->elongation[a], 0.0);
        err_c = fmax(err_c, fabs(w->tension[a] - f));
    }
    assert_true(s1 > 0.2 && s1 < 0.8); /* the law is not linear there: the Newton branch ran */
    assert_true(err_c < 1e-6);
    assert_int_equal(w->tower_failures, 0);
    print_message("%s coupling, three cables: T = (%.3f, %.3f, %.3f) N; hand 3x3 solve %.2g (relative); near slack "
                  "(activation %.3f) consistency %.2g N\n", coupling == CDPR_TOWER_PAPER ? "paper" : "projected",
                  w->tension[0], w->tension[1], w->tension[2], err_T, s1, err_c);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

static void test_three_cables_paper(void **state)
{
    (void)state;
    three_cable_case(CDPR_TOWER_PAPER);
}

static void test_three_cables_projected(void **state)
{
    (void)state;
    three_cable_case(CDPR_TOWER_PROJECTED);
}

/* A cable released quickly on a bending tower (the issue that made cables push): the paper's upper cable
 * (15 m tube of 0.6 m x 12 mm, anchor at the top, 17.45 m to the platform, 13.74 m of it horizontal) whose
 * geometric length is 0.05 mm short of its rest length while it shortens at 0.2 m/s. Eq. 3 x eq. 4 taken
 * literally, f = (k dl + c rate) s(dl), gives the tower equation T = f(g - G T) three roots, two of them
 * compressive (the compression bends the tower back and keeps the cable "stretched"); the law of
 * cdpr/cable.h is positive and increasing in dl, so T - f(g - G T) is strictly increasing and has one
 * root, which the solve must find: checked against bisection on that scalar function. */
static void fast_release_case(cdpr_tower_coupling coupling)
{
    test_robot r;
    one_tower_robot(&r, 15.0, coupling);
    r.towers[0].outer_diameter = 0.6;
    r.towers[0].wall = 0.012;
    add_cable(&r, 15.0, cdpr_v3(0, 0, 0));
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    const double hx = 13.742135623730951, L = 17.447314736113842, dz = sqrt(L * L - hx * hx);
    const double g = -5e-5, rate = -0.2, l0v = L - g;
    double y[CDPR_NY], l0[1] = {l0v};
    cdpr_pose pose = {cdpr_v3(hx, 0, 15.0 - dz), {0, 0, 0}};
    cdpr_vec3 u = cdpr_v3(-hx / L, 0, dz / L); /* distal -> proximal; the length rate is -u . v */
    cdpr_plant_state_from_pose(m, pose, cdpr_v3_scale(u, -rate), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    assert_near(w->length[0], L, 1e-12);
    assert_near(w->length_rate[0], rate, 1e-15);
    /* G of the rule: e = C(15, 15) T (h . q), h = hx / L, q = h / |h| (paper) or h (projected) */
    double D = 0.6, d = 0.576, EI = 200e9 * TEST_PI / 64.0 * (D * D * D * D - d * d * d * d);
    double h = hx / L, G = influence(EI, 15, 15) * (coupling == CDPR_TOWER_PAPER ? h : h * h);
    const cdpr_cable_law *law = &m->cables[0].law;
    double k = law->ES / l0v, c = law->etaS / l0v;
    /* the literal eq. 3 x eq. 4: count sign changes of T - f_lit(g - G T) over -100 .. 100 N */
    int roots_lit = 0, roots_new = 0;
    double prev_lit = 0.0, prev_new = 0.0;
    for (int i = 0; i <= 200000; ++i) {
        double T = -100.0 + 1e-3 * i, s = g - G * T;
        double lit = T - (k * s + c * rate) / (1.0 + exp(law->act_a - law->act_b * s));
        double nw = T - cdpr_cable_force(law, l0v, s, rate);
        if (i > 0 && (lit > 0.0) != (prev_lit > 0.0)) ++roots_lit;
        if (i > 0 && (nw > 0.0) != (prev_new > 0.0)) ++roots_new;
        prev_lit = lit;
        prev_new = nw;
    }
    /* the unique root by bisection: R(T) = T - f(g - G T) is increasing, R(0) < 0 < R(f(g)) ... */
    double lo = 0.0, hi = 1.0;
    while (hi - cdpr_cable_force(law, l0v, g - G * hi, rate) <= 0.0) hi *= 2.0;
    for (int it = 0; it < 200; ++it) {
        double mid = 0.5 * (lo + hi);
        if (mid - cdpr_cable_force(law, l0v, g - G * mid, rate) > 0.0) hi = mid; else lo = mid;
    }
    double T = w->tension[0], err = fabs(T - 0.5 * (lo + hi));
    print_message("%s coupling, fast release: eq. 3 x eq. 4 literally has %d roots in -100..100 N, the law %d; "
                  "T = %.6g N (bisection %.6g N), elongation %.3g m, failures %d\n",
                  coupling == CDPR_TOWER_PAPER ? "paper" : "projected", roots_lit, roots_new, T, 0.5 * (lo + hi),
                  w->elongation[0], w->tower_failures);
    assert_true(roots_lit >= 3);
    assert_int_equal(roots_new, 1);
    assert_true(T > 0.0);
    assert_true(err <= 1e-9 + 1e-10 * T);
    assert_int_equal(w->tower_failures, 0);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

static void test_fast_release_paper(void **state)
{
    (void)state;
    fast_release_case(CDPR_TOWER_PAPER);
}

static void test_fast_release_projected(void **state)
{
    (void)state;
    fast_release_case(CDPR_TOWER_PROJECTED);
}

/* The square test robot (the paper's towers) over a grid of platform velocities and rest-length
 * offsets that slacken its cables quickly (up to 2 m/s, +-3 mm): every tension is positive,
 * consistent with the law at its stretch, and no solve fails. */
static void test_square_robot_slackening_grid(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose pose = {cdpr_v3(0.3, -0.2, 4), {0.01, -0.02, 0.03}};
    double len[8], l0[8], y[CDPR_NY], worst_c = 0.0, tmin = HUGE_VAL;
    cdpr_cable_vectors(m, pose, NULL, len);
    int n = 0;
    for (int a = -3; a <= 3; ++a)
        for (int b = -3; b <= 3; ++b)
            for (int vz = -4; vz <= 4; ++vz) {
                for (int i = 0; i < 8; ++i) l0[i] = len[i] - (i < 4 ? 1e-3 * a : 1e-3 * b);
                cdpr_vec3 v = cdpr_v3(0.1 * vz, -0.05 * vz, 0.5 * vz);
                cdpr_plant_state_from_pose(m, pose, v, cdpr_v3(0.1 * vz, 0.05 * vz, -0.2 * vz), y);
                cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
                assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
                for (int i = 0; i < 8; ++i) {
                    double f = cdpr_cable_force(&m->cables[i].law, l0[i], w->stretch[i], w->length_rate[i]);
                    worst_c = fmax(worst_c, fabs(w->tension[i] - f));
                    tmin = fmin(tmin, w->tension[i]);
                    assert_near(w->stretch[i], len[i] - l0[i] - w->elongation[i], 1e-13);
                }
                ++n;
            }
    print_message("square test robot, %d slackening states: min tension %.3g N, worst |T - law| %.2g N, %d failures, "
                  "%ld Newton iterations\n", n, tmin, worst_c, w->tower_failures, w->tower_iterations_total);
    assert_true(tmin >= 0.0);
    assert_true(worst_c < 1e-6);
    assert_int_equal(w->tower_failures, 0);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* More than CDPR_MAX_CABLES_PER_TOWER cables on a tower whose index is large (4,500 of 5,000) is
 * refused by the validator and by cdpr_model_create, which never writes past a tower's fixed arrays
 * (the suite runs under AddressSanitizer in CI). */
static void test_too_many_cables_on_a_far_tower(void **state)
{
    (void)state;
    enum { NT = 5000, NC = CDPR_MAX_CABLES_PER_TOWER + 4 };
    cdpr_tower_def *towers = calloc(NT, sizeof *towers);
    cdpr_cable_def cables[NC];
    assert_non_null(towers);
    for (int j = 0; j < NT; ++j) {
        towers[j] = cdpr_default_tower_def();
        towers[j].base = cdpr_v3(cos(0.001 * j) * 20.0, sin(0.001 * j) * 20.0, 0.0);
    }
    for (int i = 0; i < NC; ++i) {
        cables[i] = cdpr_default_cable_def();
        cables[i].tower = 4500;
        cables[i].height = 15.0 * (i + 1) / NC;
        cables[i].distal = cdpr_v3(0.01 * i, 0.0, 0.0);
    }
    cdpr_robot_def def = cdpr_default_robot_def();
    def.n_towers = NT;
    def.towers = towers;
    def.n_cables = NC;
    def.cables = cables;
    assert_int_equal(cdpr_robot_validate(&def, "robot", NULL, NULL), 1); /* one problem: cable 17 */
    cdpr_model *m = NULL;
    char err[256] = "";
    assert_int_equal(cdpr_model_create(&def, &m, err, sizeof err), CDPR_ERR_INPUT);
    assert_null(m);
    assert_non_null(strstr(err, "robot.cables[17].tower"));
    print_message("%s\n", err);
    free(towers);
}

static void test_square_robot_towers(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose pose = {cdpr_v3(0, 0, 4), {0, 0, 0}};
    double len[8], l0[8], y[CDPR_NY];
    cdpr_cable_vectors(m, pose, NULL, len);
    for (int i = 0; i < 8; ++i) l0[i] = len[i] - (i < 4 ? 2e-3 : 1e-3);
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    /* horizontal part of the upper pull: |(10 - c, 10 - c)| / |l_u| = 13.742135623730951 / 17.447314736113842;
     * the lower cables are horizontal */
    double EI = paper_EI(), hu = 13.74213562373095 / 17.447314736113842, worst = 0.0, worst_c = 0.0;
    for (int j = 0; j < 4; ++j) {
        double Tu = w->tension[j], Tl = w->tension[4 + j];
        double tip = influence(EI, 15, 15) * Tu * hu + influence(EI, 15, 3.75) * Tl;
        worst = fmax(worst, fabs(cdpr_v3_norm(w->tower_tip[j]) - tip) / tip);
        /* the tip moves toward the platform, along the diagonal: -base / |base| */
        cdpr_vec3 dir = cdpr_v3_scale(r.towers[j].base, -1.0 / cdpr_v3_norm(r.towers[j].base));
        worst = fmax(worst, cdpr_v3_norm(cdpr_v3_sub(w->tower_tip[j], cdpr_v3_scale(dir, tip))) / tip);
        /* paper rule: each cable's elongation is its anchor's deflection */
        double du = influence(EI, 15, 15) * Tu * hu + influence(EI, 15, 3.75) * Tl;
        double dl = influence(EI, 3.75, 15) * Tu * hu + influence(EI, 3.75, 3.75) * Tl;
        worst = fmax(worst, fabs(w->elongation[j] - du) / du);
        worst = fmax(worst, fabs(w->elongation[4 + j] - dl) / dl);
        for (int i = j; i < 8; i += 4)
            worst_c = fmax(worst_c, fabs(w->tension[i] - cdpr_cable_force(&m->cables[i].law, l0[i],
                                                                           len[i] - l0[i] - w->elongation[i], 0.0)));
    }
    print_message("square test robot: tip %.4e m, upper/lower tension %.3f / %.3f N; worst relative error %.2g, "
                  "consistency %.2g N\n", cdpr_v3_norm(w->tower_tip[0]), w->tension[0], w->tension[4], worst, worst_c);
    assert_true(worst < 1e-9);
    assert_true(worst_c < 1e-9);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_cable_paper),
        cmocka_unit_test(test_single_cable_projected),
        cmocka_unit_test(test_consistent_near_full_activation),
        cmocka_unit_test(test_two_cables_paper),
        cmocka_unit_test(test_two_cables_projected),
        cmocka_unit_test(test_square_robot_towers),
        cmocka_unit_test(test_three_cables_paper),
        cmocka_unit_test(test_three_cables_projected),
        cmocka_unit_test(test_fast_release_paper),
        cmocka_unit_test(test_fast_release_projected),
        cmocka_unit_test(test_square_robot_slackening_grid),
        cmocka_unit_test(test_too_many_cables_on_a_far_tower),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

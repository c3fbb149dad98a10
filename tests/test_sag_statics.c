/* test_sag_statics.c — statics, inverse kinematics and the estimator with sagging cables (issue 14, items 2 and
 * 4), against values
 * computed independently: the catenary solved forward from the rest length found (the tension asked for), the
 * straight cable's rest length (w -> 0), finite differences of the catenary, Ernst's equivalent modulus of a
 * sagging cable, the platform's net wrench recomputed from the tensions and end tangents, the chord shortening
 * of the parabola w^2 l^3 / 24 H^2, and the translational stiffness assembled by hand from each catenary's
 * implicit sensitivity; the chord for a tension against the forward solve; the sag-aware estimator against the
 * platform's true height. */
#include <string.h>

#include "cdpr/catenary.h"
#include "cdpr/distribution.h"
#include "cdpr/estimator.h"
#include "cdpr/fk.h"
#include "cdpr/plant.h"
#include "cdpr/sim.h"
#include "cdpr/statics.h"
#include "cdpr_test.h"
#include "test_robots.h"

static const double AREA = TEST_PI * 0.006 * 0.006; /* 12 mm rope */

static cdpr_cable_law rope_law(void)
{
    cdpr_cable_law law = {130e9 * AREA, 1e8 * AREA, 5.0, 2e5};
    return law;
}

static double rope_weight(double density) { return cdpr_catenary_weight(density, AREA, 9.81); }

static double end_tension(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                          cdpr_catenary_solution *out)
{
    cdpr_catenary_solution x;
    assert_true(cdpr_catenary_solve(law, w, l0, span, rise, NULL, NULL, &x, NULL) > 0);
    if (out) *out = x;
    return sqrt(x.H * x.H + x.V * x.V);
}

/* The rest length for a tension: solved forward (cold), the catenary pulls with that tension to 1e-12; its
 * d(H, V)/d l0 equals central differences of the forward solve; w -> 0 gives eq. 3-4 inverted. */
static void test_rest_length_for_a_tension(void **state)
{
    (void)state;
    cdpr_cable_law law = rope_law();
    double w = rope_weight(975.0);
    const double geo[][2] = {{14.0, 8.0}, {19.5, 0.0}, {10.0, -3.0}, {0.5, 12.0}, {60.0, -2.0}};
    const double tension[] = {3000.0, 500.0, 60.0};
    for (int g = 0; g < 5; ++g)
        for (int k = 0; k < 3; ++k) {
            double span = geo[g][0], rise = geo[g][1], T = tension[k], dHV[2];
            cdpr_catenary_solution x;
            double l0 = cdpr_catenary_rest_length(&law, w, span, rise, T, &x, dHV);
            if (!(l0 > 0.0)) print_error("no rest length: span %g rise %g T %g\n", span, rise, T);
            assert_true(l0 > 0.0);
            cdpr_catenary_solution y;
            /* a forward solve stops within ~1e-12 of its tensions (cdpr_catenary_apply), 5e-11 at 60 N where the
             * law's activation is not yet saturated (measured) */
            assert_rel(end_tension(&law, w, l0, span, rise, &y), T, 1e-10);
            assert_rel(y.H, x.H, 1e-11);
            /* a step well below the stretch (the scale on which H(l0) curves): 1e-8 l0 */
            double h = 1e-8 * l0, Hp, Hm, Vp, Vm;
            cdpr_catenary_solution s;
            end_tension(&law, w, l0 + h, span, rise, &s);
            Hp = s.H, Vp = s.V;
            end_tension(&law, w, l0 - h, span, rise, &s);
            Hm = s.H, Vm = s.V;
            double scale = fabs((Hp - Hm) / (2 * h)) + fabs((Vp - Vm) / (2 * h));
            assert_near(dHV[0], (Hp - Hm) / (2 * h), 1e-6 * scale);
            assert_near(dHV[1], (Vp - Vm) / (2 * h), 1e-6 * scale);
        }
    /* weightless: the straight cable's rest length for the force */
    double w0 = rope_weight(1e-9);
    for (int g = 0; g < 4; ++g) {
        double span = geo[g][0], rise = geo[g][1], C = sqrt(span * span + rise * rise);
        double l0 = cdpr_catenary_rest_length(&law, w0, span, rise, 2000.0, NULL, NULL);
        assert_rel(l0, cdpr_cable_rest_length_for_force(&law, C, 2000.0), 1e-13);
    }
    /* no rope over a 20 m level span pulls with 10 N: its ends carry half its weight (> 10 N) at least */
    assert_true(isnan(cdpr_catenary_rest_length(&law, w, 20.0, 0.0, 10.0, NULL, NULL)));
}

/* Ernst's equivalent modulus: a taut, nearly level rope of chord L and tension T has the axial stiffness
 * (E S / L) / (1 + (w L)^2 E S / (12 T^3)), the sag's contribution the second term (first order in the sag
 * ratio w L / T; here w L / T ~ 0.03, so its error is ~1e-3). The catenary's, by a central difference of the
 * chord at fixed rest length, and by its sensitivity d H / d span, agree with it; the straight cable's would
 * be E S / L, 2.7 times stiffer. */
static void test_sag_axial_stiffness_is_ernsts(void **state)
{
    (void)state;
    cdpr_cable_law law = rope_law();
    double w = rope_weight(975.0), L = 20.0, T = 700.0;
    double l0 = cdpr_catenary_rest_length(&law, w, L, 0.0, T, NULL, NULL);
    double h = 1e-6;
    cdpr_catenary_solution xp, xm, x;
    end_tension(&law, w, l0, L + h, 0.0, &xp);
    end_tension(&law, w, l0, L - h, 0.0, &xm);
    double k_fd = (xp.H - xm.H) / (2 * h);
    cdpr_catenary_lin lin;
    assert_true(cdpr_catenary_solve(&law, w, l0, L, 0.0, NULL, NULL, &x, &lin) > 0);
    double k_ernst = (law.ES / L) / (1.0 + (w * L) * (w * L) * law.ES / (12.0 * x.H * x.H * x.H));
    print_message("axial stiffness: catenary %.6g N/m (sensitivity %.6g), Ernst %.6g, straight %.6g\n", k_fd,
                  lin.S[0][0], k_ernst, law.ES / L);
    assert_rel(k_fd, k_ernst, 1e-3);
    assert_rel(lin.S[0][0], k_fd, 1e-5);
    assert_true(law.ES / L > 2.5 * k_fd);
}

/* ---- the robot ---- */

static void square_sag(test_robot *r, double density)
{
    test_square_robot(r, 1);
    for (int i = 0; i < 8; ++i) {
        r->cables[i].sag = CDPR_SAG_IRVINE;
        r->cables[i].density = density;
    }
}

static const double T_REF[8] = {2000, 2000, 2000, 2000, 600, 600, 600, 600};

/* The net wrench (N, N*m about the centre of mass) on the platform at pose under rest lengths l0, from the
 * plant's tensions and end tangents of a fresh work (cold catenary starts), over the weight. */
static double net_over_weight(const cdpr_model *m, const double *l0, cdpr_pose pose, double *T)
{
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY];
    cdpr_plant_inputs in = {l0, NULL, {0, 0, 0}, {0, 0, 0}};
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    cdpr_vec3 F = cdpr_v3_scale(m->gravity, m->mass), M = cdpr_v3(0, 0, 0);
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_vec3 f = cdpr_v3_scale(w->tangent[i], w->tension[i]);
        F = cdpr_v3_add(F, f);
        M = cdpr_v3_add(M, cdpr_v3_cross(w->arm[i], f));
        if (T) T[i] = w->tension[i];
    }
    assert_int_equal(w->sag_failures, 0);
    cdpr_plant_work_destroy(w);
    return fmax(cdpr_v3_norm(F), cdpr_v3_norm(M)) / (m->mass * 9.81);
}

/* Pre-tensioned rest lengths with sag (rigid towers): at the target the platform is in equilibrium to 1e-9 of
 * its weight and the cables carry the distribution's tensions; the straight cables' rest lengths leave it
 * off balance by a few per cent of its weight; the static equilibrium and the elasto-static forward
 * kinematics from those rest lengths find the target. */
static void test_pretension_rest_lengths_hold_the_target(void **state)
{
    (void)state;
    test_robot r, s;
    square_sag(&r, 975.0);
    test_square_robot(&s, 1);
    cdpr_model *m = test_build(&r), *ms = test_build(&s);
    const cdpr_pose targets[] = {{{0.0, 0.0, 4.0}, {0, 0, 0}}, {{1.5, -0.8, 5.0}, {0.0, 0.0, 0.0}},
                                 {{-2.0, 1.0, 4.5}, {0, 0, 0}}};
    for (int k = 0; k < 3; ++k) {
        cdpr_pose target = targets[k];
        double T[8], l0[8], Tp[8], Ts[8], l0s[8];
        assert_int_equal(cdpr_tension_distribution(m, target, T_REF, T), 0);
        cdpr_rest_lengths_for_tensions(m, target, T, l0);
        double res = net_over_weight(m, l0, target, Tp);
        print_message("target %d: net wrench / weight %.3g\n", k, res);
        assert_true(res < 1e-9);
        for (int i = 0; i < 8; ++i) assert_rel(Tp[i], T[i], 1e-9);
        /* the straight cables' rest lengths on the sagging robot */
        assert_int_equal(cdpr_tension_distribution(ms, target, T_REF, Ts), 0);
        cdpr_rest_lengths_for_tensions(ms, target, Ts, l0s);
        double off = net_over_weight(m, l0s, target, NULL);
        print_message("          with the straight rest lengths: %.3g\n", off);
        assert_true(off > 1e-2);
        /* from a guess 5 cm off, the equilibrium is the target */
        cdpr_plant_work *w = cdpr_plant_work_create(m);
        cdpr_pose guess = target, eq;
        guess.p.z -= 0.05;
        guess.p.x += 0.03;
        double rr;
        assert_int_equal(cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), guess, &eq, &rr), CDPR_OK);
        assert_near(cdpr_v3_norm(cdpr_v3_sub(eq.p, target.p)), 0.0, 1e-9);
        for (int a = 0; a < 3; ++a) assert_near(eq.rpy[a], target.rpy[a], 1e-9);
        cdpr_fk_elastic_result fr;
        double Tf[8];
        assert_int_equal(cdpr_fk_elastic(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), NULL, Tf, &fr), CDPR_OK);
        assert_near(cdpr_v3_norm(cdpr_v3_sub(fr.pose.p, target.p)), 0.0, 1e-9);
        assert_true(fr.relative_residual < 1e-9);
        assert_true(fr.stable);
        for (int i = 0; i < 8; ++i) assert_rel(Tf[i], T[i], 1e-7);
        cdpr_plant_work_destroy(w);
    }
    cdpr_model_destroy(m);
    cdpr_model_destroy(ms);
}

/* Rigid mode with sag: a straight cable's rest length is its chord; a sagging one's is its hanging arc
 * length under the pre-tension distribution, longer than the chord by the catenary's arc excess (for the
 * nearly level lower cables ~ w^2 l^3 / 24 H^2, the parabola's) plus its stretch; weightless, the chord. */
static void test_rigid_rest_lengths_with_sag(void **state)
{
    (void)state;
    test_robot r, z;
    square_sag(&r, 975.0);
    square_sag(&z, 1e-9);
    for (int i = 0; i < 4; ++i) r.cables[i].sag = CDPR_SAG_NONE; /* upper cables straight, lower ones sag */
    cdpr_model *m = test_build(&r), *mz = test_build(&z);
    cdpr_sim_def def = cdpr_default_sim_def();
    def.rest_mode = CDPR_REST_RIGID;
    def.pretension_upper = 2000.0;
    def.pretension_lower = 600.0;
    cdpr_pose target = {{0.0, 0.0, 4.0}, {0, 0, 0}};
    double l0[8], chord[8], T[8], lz[8];
    assert_int_equal(cdpr_rest_lengths_for_pose(m, &def, target, l0), 0);
    cdpr_cable_vectors(m, target, NULL, chord);
    assert_int_equal(cdpr_tension_distribution(m, target, T_REF, T), 0);
    for (int i = 0; i < 4; ++i) assert_true(l0[i] == chord[i]);
    for (int i = 4; i < 8; ++i) {
        cdpr_catenary_solution x;
        cdpr_vec3 v[8];
        cdpr_cable_vectors(m, target, v, NULL);
        double span = sqrt(v[i].x * v[i].x + v[i].y * v[i].y);
        double l0i = cdpr_catenary_rest_length(&m->cables[i].law, m->cables[i].weight, span, v[i].z, T[i], &x, NULL);
        assert_rel(l0[i], l0i + x.stretch, 1e-15);
        double w = m->cables[i].weight, excess = w * w * span * span * span / (24.0 * x.H * x.H);
        print_message("lower cable %d: hanging length - chord %.6g mm, parabola %.6g mm\n", i + 1,
                      1e3 * (l0[i] - chord[i]), 1e3 * excess);
        assert_rel(l0[i] - chord[i], excess, 2e-2); /* the chord rises 0.25 m over 13.8 m: not quite level */
    }
    assert_int_equal(cdpr_rest_lengths_for_pose(mz, &def, target, lz), 0);
    for (int i = 0; i < 8; ++i) assert_rel(lz[i], chord[i], 1e-12);
    cdpr_model_destroy(m);
    cdpr_model_destroy(mz);
}

/* The translational stiffness with sag (rigid towers) equals the sum of the cables' end stiffnesses assembled
 * from each catenary's implicit sensitivity d(H, V)/d(span, rise): f_i = H e_h + V e_z with e_h the chord's
 * horizontal direction; a platform displacement dx shortens the chord (d span = -e_h . dx, d rise = -dz) and
 * turns e_h by -(I - e_h e_h^T) dx_h / span. */
static void test_stiffness_with_sag(void **state)
{
    (void)state;
    test_robot r;
    square_sag(&r, 975.0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose target = {{1.0, -0.5, 4.5}, {0, 0, 0}};
    double T[8], l0[8], K[36], Kh[9] = {0};
    assert_int_equal(cdpr_tension_distribution(m, target, T_REF, T), 0);
    cdpr_rest_lengths_for_tensions(m, target, T, l0);
    assert_int_equal(cdpr_static_stiffness(m, w, l0, target, K), 0);
    cdpr_vec3 v[8];
    cdpr_cable_vectors(m, target, v, NULL);
    for (int i = 0; i < 8; ++i) {
        double span = sqrt(v[i].x * v[i].x + v[i].y * v[i].y), ex = v[i].x / span, ey = v[i].y / span;
        cdpr_catenary_solution x;
        cdpr_catenary_lin lin;
        assert_true(cdpr_catenary_solve(&m->cables[i].law, m->cables[i].weight, l0[i], span, v[i].z, NULL, NULL, &x,
                                        &lin) > 0);
        double e[3] = {ex, ey, 0.0};
        for (int j = 0; j < 3; ++j) { /* a unit displacement along axis j */
            double dspan = -e[j], drise = j == 2 ? -1.0 : 0.0;
            double dH = lin.S[0][0] * dspan + lin.S[0][1] * drise, dV = lin.S[1][0] * dspan + lin.S[1][1] * drise;
            double dj[3] = {j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, 0.0};
            double de[2] = {-(dj[0] - ex * (ex * dj[0] + ey * dj[1])) / span, -(dj[1] - ey * (ex * dj[0] + ey * dj[1])) / span};
            double df[3] = {dH * ex + x.H * de[0], dH * ey + x.H * de[1], dV};
            for (int a = 0; a < 3; ++a) Kh[3 * a + j] -= df[a];
        }
    }
    double big = 0.0;
    for (int a = 0; a < 9; ++a) big = fmax(big, fabs(Kh[a]));
    for (int a = 0; a < 3; ++a)
        for (int j = 0; j < 3; ++j) assert_near(K[6 * a + j], Kh[3 * a + j], 1e-6 * big);
    print_message("k_zz with sag %.6g N/m (by hand %.6g)\n", K[14], Kh[8]);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* The chord of a rope pulled with (H, V) is the chord it was solved for (the forward map of the catenary's
 * equations); the chord for a tension at a chord angle returns the solved rope's chord length and end tangent. */
static void test_chord_for_a_tension(void **state)
{
    (void)state;
    cdpr_cable_law law = rope_law();
    double w = rope_weight(975.0);
    const double geo[][3] = {{14.0, 8.0, 2e-3}, {19.5, 0.0, 5e-4}, {10.0, -3.0, 1e-3}, {17.9, 0.3, 3e-4}, {60.0, -2.0, 0.05}};
    for (int g = 0; g < 5; ++g) {
        double span = geo[g][0], rise = geo[g][1], C = hypot(span, rise), l0 = C - geo[g][2], sp, ri, Cc, phi;
        cdpr_catenary_solution x;
        double T = end_tension(&law, w, l0, span, rise, &x);
        cdpr_catenary_chord(&law, w, l0, x.H, x.V, &sp, &ri);
        /* the solve's own tolerance: ~1e-12 of the tensions, times the chord's compliance */
        assert_near(sp, span, 1e-10 * C);
        assert_near(ri, rise, 1e-10 * C);
        assert_int_equal(cdpr_catenary_chord_for_tension(&law, w, l0, T, atan2(rise, span), &Cc, &phi), 0);
        assert_near(Cc, C, 1e-10 * C);
        assert_near(phi, atan2(x.V, x.H), 1e-10);
    }
}

/* The paper's estimator on sagging cables (rigid towers, then bending towers): the platform 8 mm below its target,
 * the rest lengths of the target's pre-tension distribution; the measurement is the plant's tensions at the
 * platform, the rest lengths and the levels on the ropes at the platform (their end tangents, as the simulation's
 * levels read them). The straight cables' l0 + stretch miss the sag's arc excess and the levels read the tangent,
 * so the height comes out 0.1 m off; with sag_correction it is the true height to 1e-7 m (rigid towers) and
 * 3e-6 m (bending towers). */
static void test_sag_aware_estimator(void **state)
{
    (void)state;
    for (int rigid = 1; rigid >= 0; --rigid) {
        test_robot r;
        square_sag(&r, 975.0);
        for (int t = 0; t < 4; ++t) r.towers[t].rigid = rigid;
        cdpr_model *m = test_build(&r);
        cdpr_pose target = {{0.8, -0.4, 4.0}, {0, 0, 0}}, pose = target;
        pose.p.z -= 8e-3;
        double T[8], l0[8], y[CDPR_NY], rise[8];
        assert_int_equal(cdpr_tension_distribution(m, target, T_REF, T), 0);
        cdpr_rest_lengths_for_tensions(m, target, T, l0);
        cdpr_plant_work *w = cdpr_plant_work_create(m);
        cdpr_plant_inputs in = {l0, NULL, {0, 0, 0}, {0, 0, 0}};
        cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
        assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
        for (int i = 0; i < 8; ++i) rise[i] = cdpr_rise_angle(w->tangent[i]);
        cdpr_est_measurement meas = {w->tension, l0, rise, {0, 0, 0}, target.p, {0, 0, 0}};
        double err[2];
        for (int c = 0; c < 2; ++c) {
            cdpr_estimator_def d = cdpr_default_estimator_def();
            d.model = m;
            d.sag_correction = c;
            cdpr_estimator e;
            assert_int_equal(cdpr_estimator_init(&e, &d, NULL, 0), CDPR_OK);
            cdpr_est_output o;
            cdpr_estimator_estimate(&e, &meas, &o, NULL);
            err[c] = fabs(o.ez - (pose.p.z - target.p.z));
        }
        print_message("%s towers: estimator error %.3g m straight, %.3g m with sag_correction\n",
                      rigid ? "rigid" : "bending", err[0], err[1]);
        assert_true(err[0] > 5e-3);
        /* rigid: the chord to rounding (measured 4.4e-8 m, dh/dl* ~ 1700 times the l* error); bending: the
         * shifts predicted along the first estimate's directions, one step of a contraction as for straight
         * cables (test_estimator.c), from a first estimate further off (measured 1.9e-6 m) */
        assert_true(err[1] < (rigid ? 1e-7 : 3e-6));
        cdpr_plant_work_destroy(w);
        cdpr_model_destroy(m);
    }
}


/* ---- the tension distribution with sag, every method ---- */

/* x = A^-1 b for a small dense system (Gaussian elimination with partial pivoting), the test's own. */
static void solve_dense(int n, double *A, double *b)
{
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (fabs(A[r * n + c]) > fabs(A[p * n + c])) p = r;
        for (int k = 0; k < n; ++k) {
            double t = A[c * n + k];
            A[c * n + k] = A[p * n + k];
            A[p * n + k] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < n; ++r) {
            double f = A[r * n + c] / A[c * n + c];
            for (int k = c; k < n; ++k) A[r * n + k] -= f * A[c * n + k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; --r) {
        for (int k = r + 1; k < n; ++k) b[r] -= A[r * n + k] * b[k];
        b[r] /= A[r * n + r];
    }
}

/* The part of v (n entries) outside the row space of the 6 x n matrix G (columns of 6): |v - G^T y| with
 * G G^T y = G v, over |v|. */
static double off_row_space(int n, const double *G, const double *v)
{
    double A[36] = {0}, y[6] = {0}, vn = 0.0, rn = 0.0;
    for (int a = 0; a < 6; ++a) {
        for (int b = 0; b < 6; ++b)
            for (int i = 0; i < n; ++i) A[6 * a + b] += G[6 * i + a] * G[6 * i + b];
        for (int i = 0; i < n; ++i) y[a] += G[6 * i + a] * v[i];
    }
    solve_dense(6, A, y);
    for (int i = 0; i < n; ++i) {
        double r = v[i];
        for (int a = 0; a < 6; ++a) r -= G[6 * i + a] * y[a];
        rn += r * r;
        vn += v[i] * v[i];
    }
    return sqrt(rn / vn);
}

/* Every method with sagging cables (rigid towers, bounds [100, 20000] N) at poses off the centre (rank 6): the
 * tensions hold the weight through the catenaries to 1e-9 of it, checked by the plant's own forward catenaries
 * from the rest lengths for those tensions; G of cdpr_pull_matrix is the central difference of W(T) T; the
 * optimality of the methods that minimise a distance (min-norm |T|, closest |T - T_ref|, closed-form |T - T_mid|):
 * on the cables off their bounds, T - T_target lies in the row space of their linearised pulls G (the Lagrange condition of the
 * problem on the catenaries), while the straight cables' distribution does not; weightless ropes
 * (density 1e-9) give the straight robot's tensions and rest lengths to 1e-7. */
static void test_every_method_with_sag(void **state)
{
    (void)state;
    test_robot r, z, s;
    square_sag(&r, 975.0);
    square_sag(&z, 1e-9);
    test_square_robot(&s, 1);
    cdpr_model *m = test_build(&r), *mz = test_build(&z), *ms = test_build(&s);
    double lo[8], hi[8], mid[8];
    for (int i = 0; i < 8; ++i) {
        lo[i] = 100.0;
        hi[i] = 20000.0;
        mid[i] = 10050.0;
    }
    const cdpr_pose poses[] = {{{1.5, -0.8, 5.0}, {0.01, 0.02, 0}}, {{2.0, 1.0, 5.5}, {-0.02, -0.05, 0}}};
    const cdpr_td_method methods[] = {CDPR_TD_CLOSED_FORM, CDPR_TD_IMPROVED_CLOSED_FORM, CDPR_TD_MIN_NORM,
                                      CDPR_TD_CLOSEST, CDPR_TD_BARYCENTRE};
    double weight = m->mass * 9.81;
    for (int q = 0; q < 5; ++q) {
        cdpr_distribution_def dd = cdpr_default_distribution_def();
        dd.method = methods[q];
        dd.f_min = lo;
        dd.f_max = hi;
        dd.reference = T_REF;
        cdpr_distribution *d, *dz, *ds;
        char err[200];
        int checked = 0;
        assert_int_equal(cdpr_distribution_create(m, &dd, &d, err, sizeof err), CDPR_OK);
        assert_int_equal(cdpr_distribution_create(mz, &dd, &dz, err, sizeof err), CDPR_OK);
        assert_int_equal(cdpr_distribution_create(ms, &dd, &ds, err, sizeof err), CDPR_OK);
        for (int k = 0; k < 2; ++k) {
            cdpr_pose pose = poses[k];
            double w[6], T[8], Tz[8], Ts[8], l0[8], lz[8], ls[8], Tp[8];
            cdpr_gravity_wrench(m, pose, w);
            cdpr_td_result res, rz, rs;
            cdpr_distribution_solve(d, pose, w, 1, T, &res);
            cdpr_distribution_solve(dz, pose, w, 1, Tz, &rz);
            cdpr_distribution_solve(ds, pose, w, 1, Ts, &rs);
            print_message("%-20s pose %d: status %d, %d solves, residual / weight %.3g, rank %d, capacity %.6g N "
                          "(straight %.6g)\n", cdpr_td_method_name(methods[q]), k, (int)res.status, res.sag_iterations,
                          res.residual / weight, res.rank, res.capacity_margin, rs.capacity_margin);
            assert_int_equal(res.status, CDPR_TD_OK);
            assert_int_equal(res.sag_settled, 1);
            assert_true(res.sag_iterations >= 2);
            assert_true(res.residual < 1e-9 * weight);
            assert_int_equal(rs.sag_iterations, 0);
            /* the plant's forces from the rest lengths for these tensions */
            cdpr_rest_lengths_for_tensions(m, pose, T, l0);
            double net = net_over_weight(m, l0, pose, Tp);
            assert_true(net < 1e-9);
            for (int i = 0; i < 8; ++i) assert_rel(Tp[i], T[i], 1e-9);
            /* G against central differences of W(T) T, one cable at a time */
            double W[48], G[48], Wp[48], Wm[48];
            assert_int_equal(cdpr_pull_matrix(m, pose, T, W, G), 0);
            for (int i = 0; i < 8; ++i) {
                double Tpp[8], Tmm[8], h = 1e-4 * T[i];
                memcpy(Tpp, T, sizeof Tpp);
                memcpy(Tmm, T, sizeof Tmm);
                Tpp[i] += h;
                Tmm[i] -= h;
                assert_int_equal(cdpr_pull_matrix(m, pose, Tpp, Wp, NULL), 0);
                assert_int_equal(cdpr_pull_matrix(m, pose, Tmm, Wm, NULL), 0);
                for (int c = 0; c < 6; ++c)
                    assert_near((Wp[6 * i + c] * Tpp[i] - Wm[6 * i + c] * Tmm[i]) / (2 * h), G[6 * i + c], 1e-6);
            }
            /* the Lagrange condition of the distance-minimising methods (no bound active at these poses) */
            const double *target = methods[q] == CDPR_TD_MIN_NORM ? NULL : methods[q] == CDPR_TD_CLOSEST ? T_REF : mid;
            if (methods[q] != CDPR_TD_IMPROVED_CLOSED_FORM && methods[q] != CDPR_TD_BARYCENTRE) {
                double v[8], vs[8], GF[48];
                int nf = 0;
                for (int i = 0; i < 8; ++i) { /* the cables off their bounds */
                    if (!(T[i] > lo[i] + 1e-6 && T[i] < hi[i] - 1e-6)) continue;
                    v[nf] = T[i] - (target ? target[i] : 0.0);
                    vs[nf] = Ts[i] - (target ? target[i] : 0.0);
                    memcpy(GF + 6 * nf, G + 6 * i, sizeof(double) * 6);
                    ++nf;
                }
                if (nf >= 7) { /* with six free cables any T is a Lagrange point */
                    double off = off_row_space(nf, GF, v), off_straight = off_row_space(nf, GF, vs);
                    print_message("    T - target off the rows of G (%d free cables): %.3g (the straight "
                                  "distribution's %.3g)\n", nf, off, off_straight);
                    assert_true(off < 1e-9);
                    assert_true(off_straight > 1e-5); /* measured 7e-5 .. */
                    ++checked;
                }
            }
            /* weightless ropes: the straight robot */
            assert_int_equal(rz.status, CDPR_TD_OK);
            assert_int_equal(rz.sag_settled, 1);
            cdpr_rest_lengths_for_tensions(mz, pose, Tz, lz);
            cdpr_rest_lengths_for_tensions(ms, pose, Ts, ls);
            for (int i = 0; i < 8; ++i) {
                assert_rel(Tz[i], Ts[i], 1e-7);
                assert_rel(lz[i], ls[i], 1e-7);
            }
            assert_rel(rz.capacity_margin, rs.capacity_margin, 1e-7);
        }
        if (methods[q] != CDPR_TD_IMPROVED_CLOSED_FORM && methods[q] != CDPR_TD_BARYCENTRE) assert_true(checked >= 1);
        cdpr_distribution_destroy(d);
        cdpr_distribution_destroy(dz);
        cdpr_distribution_destroy(ds);
    }
    cdpr_model_destroy(m);
    cdpr_model_destroy(mz);
    cdpr_model_destroy(ms);
}

/* The 72-cable robot of test_many_sagging_cables: nine copies of each rope of the square robot (rigid towers) from
 * its proximal anchor (a fixed point) to its distal anchor moved by up to 4 cm (copies may not coincide), each
 * with a ninth of the section and the reference tension of the rope (T_REF); sag irvine at density (0: sag
 * none). */
enum { COPIES = 9, MANY = 8 * COPIES };
static cdpr_model *many_robot(double density, double *ref)
{
    test_robot r;
    square_sag(&r, density > 0.0 ? density : 975.0);
    cdpr_model *m = test_build(&r);
    static cdpr_cable_def cables[MANY];
    cdpr_robot_def def = r.def;
    for (int c = 0; c < COPIES; ++c)
        for (int i = 0; i < 8; ++i) {
            cdpr_cable_def *k = &cables[8 * c + i];
            *k = r.cables[i];
            k->tower = -1;
            k->point = m->cables[i].proximal;
            k->distal.x += 0.01 * (c % 3 - 1) * 2.0;
            k->distal.y += 0.01 * (c / 3 - 1) * 2.0;
            k->area = r.cables[i].area / COPIES;
            if (!(density > 0.0)) k->sag = CDPR_SAG_NONE;
            ref[8 * c + i] = T_REF[i];
        }
    cdpr_model_destroy(m);
    def.cables = cables;
    def.n_cables = MANY;
    def.n_towers = 0;
    def.towers = NULL;
    cdpr_model *mm = NULL;
    char err[256] = "";
    if (cdpr_model_create(&def, &mm, err, sizeof err) != CDPR_OK) print_error("%s\n", err);
    assert_non_null(mm);
    return mm;
}

/* More cables than the distribution module takes (the active-set pass of cdpr_tension_distribution), with sag: the
 * weight is held to 1e-9 of it by the plant's forward catenaries from the rest lengths for the tensions; no floor
 * is active and T - T_ref lies in the row space of the linearised pulls (the Lagrange condition of the closest
 * tensions on the catenaries); weightless ropes give the straight robot's tensions and rest lengths to 1e-7. */
static void test_many_sagging_cables(void **state)
{
    (void)state;
    static double ref[MANY], W[6 * MANY], G[6 * MANY];
    cdpr_model *m = many_robot(975.0, ref), *mz = many_robot(1e-9, ref), *ms = many_robot(0.0, ref);
    const cdpr_pose poses[] = {{{1.5, -0.8, 5.0}, {0.01, 0.02, 0}}, {{2.0, 1.0, 5.5}, {-0.02, -0.05, 0}}};
    for (int k = 0; k < 2; ++k) {
        double T[MANY], l0[MANY], Tz[MANY], lz[MANY], Ts[MANY], ls[MANY], v[MANY];
        assert_int_equal(cdpr_tension_distribution(m, poses[k], ref, T), 0);
        cdpr_rest_lengths_for_tensions(m, poses[k], T, l0);
        double net = net_over_weight(m, l0, poses[k], NULL);
        assert_int_equal(cdpr_pull_matrix(m, poses[k], T, W, G), 0);
        for (int j = 0; j < MANY; ++j) {
            assert_true(T[j] > 1.0);
            v[j] = T[j] - ref[j];
        }
        double off = off_row_space(MANY, G, v);
        print_message("pose %d, %d cables: net wrench / weight %.3g, T - T_ref off the rows of G %.3g\n", k, MANY, net,
                      off);
        assert_true(net < 1e-9);
        assert_true(off < 1e-9);
        assert_int_equal(cdpr_tension_distribution(mz, poses[k], ref, Tz), 0);
        assert_int_equal(cdpr_tension_distribution(ms, poses[k], ref, Ts), 0);
        cdpr_rest_lengths_for_tensions(mz, poses[k], Tz, lz);
        cdpr_rest_lengths_for_tensions(ms, poses[k], Ts, ls);
        for (int j = 0; j < MANY; ++j) {
            assert_rel(Tz[j], Ts[j], 1e-7);
            assert_rel(lz[j], ls[j], 1e-7);
        }
    }
    cdpr_model_destroy(m);
    cdpr_model_destroy(mz);
    cdpr_model_destroy(ms);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_length_for_a_tension),
        cmocka_unit_test(test_sag_axial_stiffness_is_ernsts),
        cmocka_unit_test(test_pretension_rest_lengths_hold_the_target),
        cmocka_unit_test(test_rigid_rest_lengths_with_sag),
        cmocka_unit_test(test_stiffness_with_sag),
        cmocka_unit_test(test_chord_for_a_tension),
        cmocka_unit_test(test_every_method_with_sag),
        cmocka_unit_test(test_many_sagging_cables),
        cmocka_unit_test(test_sag_aware_estimator),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_pulley.c — swivel pulleys at the proximal anchors and the winch run (docs/model.md, "Pulleys").
 *
 * Reference values: a pulley geometry worked by hand (a 3-4-5 triangle in the pulley's plane, written out in the
 * comments, and the same turned about the swivel axis); central finite differences of the whole run's length in the
 * pose (J^T must be minus its gradient) on a robot whose eight cables all run over pulleys, four of them on tilted
 * axes to winches off the axis; the plant's tension (the cable law on the whole run's stretch), its wrench (J^T f)
 * and the tower's deflection (the cantilever formula under the pulley's resultant, by hand); the reciprocal force on
 * the platform against minus the finite-difference gradient of the first-order stretch; the stiffness's symmetry;
 * the pre-tensioned rest lengths' round trip; and the point-anchor robot unchanged. The estimator over pulleys: the
 * exit point and its swing with the platform by hand; the length model it uses (the free segment from the exit point
 * at an estimated pose, plus the winch segment and the wrap there) against the run's exact length, off by the
 * second-order term kappa dn^2 / (2 L_f) that docs/estimation.md states; exact recovery of a known pose.
 */
#include <float.h>
#include <stdlib.h>

#include "cdpr/estimator.h"
#include "cdpr/kinematics.h"
#include "cdpr/plant.h"
#include "cdpr/random.h"
#include "cdpr/statics.h"
#include "cdpr_test.h"
#include "test_robots.h"

/* One pulley cable from the entry point (0, 0, 10), axis +z, radius 0.5 m, to a winch at the origin. */
static void one_pulley_robot(test_robot *r, cdpr_vec3 distal_anchor)
{
    test_pendulum_robot(r, 100.0, 10.0);
    cdpr_cable_def *c = &r->cables[0];
    c->distal = distal_anchor;
    c->pulley.enabled = 1;
    c->pulley.radius = 0.5;
    c->pulley.axis = cdpr_v3(0, 0, 2); /* any length */
    c->pulley.winch = cdpr_v3(0, 0, 0);
}

/* By hand: the distal anchor P at (3.5, 0, 6) from the entry point A = (0, 0, 10): in the pulley's plane (x radial,
 * z axial) the centre is C = (0.5, 0, 10), P - C = (3, -4), D = 5, so the free segment is sqrt(25 - 0.25) =
 * sqrt(24.75). The rope leaves at the angle phi = psi + alpha about C, psi = atan2(-4, 3), cos alpha = r / D = 0.1:
 * cos phi = 0.1 * 0.6 + sqrt(0.99) * 0.8, sin phi = sqrt(0.99) * 0.6 - 0.1 * 0.8; it wraps pi - phi from the entry
 * (angle pi) = pi - acos(0.1) + atan(4/3). The winch segment is 10 m straight down; the whole run
 * 10 + 0.5 wrap + sqrt(24.75). */
static void check_hand(const cdpr_pulley_run *run, double turn)
{
    double s99 = sqrt(0.99), cphi = 0.06 + 0.8 * s99, sphi = 0.6 * s99 - 0.08;
    double wrap = TEST_PI - acos(0.1) + atan(4.0 / 3.0), Lf = sqrt(24.75);
    double ct = cos(turn), st = sin(turn);
    /* the radial direction of the plane is (cos turn, sin turn, 0) */
    double ex = 0.5 + 0.5 * cphi, ez = 10.0 + 0.5 * sphi;
    assert_near(run->free_length, Lf, 1e-13);
    assert_near(run->wrap, wrap, 1e-14);
    assert_near(run->winch_length, 10.0, 1e-14);
    assert_near(run->length, 10.0 + 0.5 * wrap + Lf, 1e-13);
    assert_near(run->exit.x, ex * ct, 1e-14);
    assert_near(run->exit.y, ex * st, 1e-14);
    assert_near(run->exit.z, ez, 1e-14);
    assert_near(run->centre.x, 0.5 * ct, 1e-15);
    assert_near(run->centre.y, 0.5 * st, 1e-15);
    assert_near(run->centre.z, 10.0, 1e-15);
    /* u from P = (3.5 ct, 3.5 st, 6) to the exit point; n = z x radial = (-st, ct, 0) */
    assert_near(run->unit.x, (ex - 3.5) * ct / Lf, 1e-14);
    assert_near(run->unit.y, (ex - 3.5) * st / Lf, 1e-14);
    assert_near(run->unit.z, (ez - 6.0) / Lf, 1e-14);
    assert_near(run->normal.x, -st, 1e-15);
    assert_near(run->normal.y, ct, 1e-15);
    assert_near(run->normal.z, 0.0, 1e-15);
    assert_near(run->kappa, 0.5 * (1.0 + cphi) / 3.5, 1e-15);
    assert_near(run->winch_dir.z, -1.0, 0.0);
    /* the free segment is tangent to the circle at the exit point */
    cdpr_vec3 radius = cdpr_v3_sub(run->exit, run->centre);
    assert_near(cdpr_v3_dot(radius, run->unit), 0.0, 1e-14);
    assert_near(cdpr_v3_norm(radius), 0.5, 1e-15);
}

static void test_hand_geometry(void **state)
{
    (void)state;
    for (int k = 0; k < 3; ++k) {
        double turn = (double)k * TEST_PI / 6.0; /* 0, 30, 60 degrees about the swivel axis */
        test_robot r;
        one_pulley_robot(&r, cdpr_v3(0, 0, 0));
        cdpr_model *m = test_build(&r);
        assert_int_equal(m->n_pulleys, 1);
        cdpr_vec3 P = cdpr_v3(3.5 * cos(turn), 3.5 * sin(turn), 6.0);
        cdpr_pulley_run run = cdpr_pulley_geometry(&m->cables[0], m->cables[0].proximal, P);
        check_hand(&run, turn);
        assert_near(cdpr_pulley_swivel(&m->cables[0], m->cables[0].proximal, P), turn, 1e-14);
        /* through the kinematics: the length is the whole run, l the free segment */
        cdpr_pose pose = {P, {0, 0, 0}};
        cdpr_vec3 l;
        double len, JT[6];
        cdpr_cable_vectors(m, pose, &l, &len);
        cdpr_structure_matrix(m, pose, JT);
        assert_near(len, run.length, 0.0);
        assert_near(cdpr_v3_norm(cdpr_v3_sub(cdpr_v3_add(P, l), run.exit)), 0.0, 1e-14);
        assert_near(JT[0], run.unit.x, 0.0);
        assert_near(JT[2], run.unit.z, 0.0);
        cdpr_model_destroy(m);
    }
}

/* The square robot with every cable over a pulley: the upper ones up the towers' vertical to winches at their feet,
 * the lower ones to winches on the ground beside the towers (off their axes), on axes tilted by different amounts
 * with different radii when `tilted` (no longer symmetric: no tension distribution holds it at the centre), else
 * on vertical axes of one radius. */
static void pulley_square_robot(test_robot *r, int rigid, cdpr_tower_coupling coupling, int tilted)
{
    test_square_robot(r, rigid);
    r->def.tower_coupling = coupling;
    for (int i = 0; i < 8; ++i) {
        cdpr_cable_def *c = &r->cables[i];
        cdpr_vec3 base = r->towers[c->tower].base;
        c->pulley.enabled = 1;
        if (i < 4) {
            c->pulley.radius = 0.25;
            c->pulley.axis = cdpr_v3(0, 0, 1);
            c->pulley.winch = base;
        } else {
            c->pulley.radius = tilted ? 0.15 + 0.02 * i : 0.2;
            c->pulley.axis = tilted ? cdpr_v3(0.2 * (i - 5), -0.1, 1.0) : cdpr_v3(0, 0, 1);
            c->pulley.winch = cdpr_v3(base.x + 0.8, base.y - 0.5, 0.0);
        }
    }
}

static void lengths_perturbed(const cdpr_model *m, cdpr_pose pose, cdpr_vec3 dp, cdpr_vec3 phi, double *len)
{
    cdpr_mat3 R = cdpr_m3_mul(test_rotvec(phi), cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]));
    cdpr_pose q;
    q.p = cdpr_v3_add(pose.p, dp);
    cdpr_m3_to_rpy(R, q.rpy);
    cdpr_cable_vectors(m, q, NULL, len);
}

static void test_structure_matrix_is_gradient(void **state)
{
    (void)state;
    test_robot r;
    pulley_square_robot(&r, 1, CDPR_TOWER_RECIPROCAL, 1);
    cdpr_model *m = test_build(&r);
    cdpr_rng rng;
    cdpr_rng_seed(&rng, 20261223, 1);
    double worst = 0.0;
    const double h = 1e-5;
    for (int trial = 0; trial < 40; ++trial) {
        cdpr_pose pose;
        pose.p = cdpr_v3(6.0 * (2 * cdpr_rng_uniform(&rng) - 1), 6.0 * (2 * cdpr_rng_uniform(&rng) - 1),
                         5.0 + 3.0 * (2 * cdpr_rng_uniform(&rng) - 1));
        for (int k = 0; k < 3; ++k) pose.rpy[k] = 0.4 * (2 * cdpr_rng_uniform(&rng) - 1);
        double JT[48], lp[8], lm[8];
        cdpr_structure_matrix(m, pose, JT);
        /* the wrap is never negative (docs/model.md): the swivel keeps the anchor on the centre's side of the axis */
        cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
        for (int i = 0; i < 8; ++i) {
            cdpr_vec3 P = cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, m->cables[i].def.distal));
            cdpr_pulley_run run = cdpr_pulley_geometry(&m->cables[i], m->cables[i].proximal, P);
            assert_true(run.wrap >= 0.0 && run.wrap < 1.5 * TEST_PI);
        }
        for (int k = 0; k < 6; ++k) {
            double e[3] = {0, 0, 0};
            e[k % 3] = h;
            cdpr_vec3 dv = cdpr_v3(e[0], e[1], e[2]), mv = cdpr_v3_scale(dv, -1.0), zero = cdpr_v3(0, 0, 0);
            lengths_perturbed(m, pose, k < 3 ? dv : zero, k < 3 ? zero : dv, lp);
            lengths_perturbed(m, pose, k < 3 ? mv : zero, k < 3 ? zero : mv, lm);
            for (int i = 0; i < 8; ++i) worst = fmax(worst, fabs(JT[6 * i + k] + (lp[i] - lm[i]) / (2 * h)));
        }
    }
    print_message("pulleys: J^T vs central difference of the whole run's length: worst error %.3g\n", worst);
    assert_true(worst < 1e-7);
    cdpr_model_destroy(m);
}

/* Rigid towers: each tension is the cable law at the whole run's stretch, and the wrench is J^T f. */
static void test_plant_rigid(void **state)
{
    (void)state;
    test_robot r;
    pulley_square_robot(&r, 1, CDPR_TOWER_RECIPROCAL, 1);
    r.def.platform.com = cdpr_v3(0.03, -0.02, 0.05);
    cdpr_model *m = test_build(&r);
    cdpr_pose pose = {cdpr_v3(0.7, -1.1, 4.5), {0.05, -0.08, 0.3}};
    double len[8], l0[8], JT[48];
    cdpr_cable_vectors(m, pose, NULL, len);
    for (int i = 0; i < 8; ++i) l0[i] = len[i] - 1e-3 * (1 + 0.1 * i);
    cdpr_structure_matrix(m, pose, JT);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    cdpr_vec3 F = cdpr_v3(0, 0, 0), Mo = cdpr_v3(0, 0, 0);
    double scale = 0.0;
    for (int i = 0; i < 8; ++i) {
        double T = cdpr_cable_force(&m->cables[i].law, l0[i], len[i] - l0[i], 0.0);
        assert_near(w->length[i], len[i], 1e-12);
        assert_near(w->tension[i], T, m->cables[i].law.ES / l0[i] * 1e-12);
        F = cdpr_v3_add(F, cdpr_v3_scale(cdpr_v3(JT[6 * i], JT[6 * i + 1], JT[6 * i + 2]), T));
        Mo = cdpr_v3_add(Mo, cdpr_v3_scale(cdpr_v3(JT[6 * i + 3], JT[6 * i + 4], JT[6 * i + 5]), T));
        scale += T;
    }
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_vec3 Mc = cdpr_v3_sub(Mo, cdpr_v3_cross(cdpr_m3_mul_v(R, r.def.platform.com), F));
    double err = fmax(cdpr_v3_norm(cdpr_v3_sub(w->force, F)), cdpr_v3_norm(cdpr_v3_sub(w->moment, Mc)));
    print_message("pulleys: plant wrench vs J^T f: %.3g N (sum of tensions %.1f N)\n", err, scale);
    assert_true(err < 1e-9 * scale);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* One pulley cable on a bending tower: the tower carries the pulley's resultant T (winch_dir - u) at the pulley's
 * height, so its anchor deflects by C(z, z) T (winch_dir - u)_xy; the cable's stretch is the whole run's minus the
 * rest length minus e = d . (winch_dir - u) (reciprocal), and the tension is the law at that stretch. */
static void test_tower_load(void **state)
{
    (void)state;
    test_robot r;
    one_pulley_robot(&r, cdpr_v3(0, 0, 0));
    r.def.n_towers = 1;
    r.towers[0] = cdpr_default_tower_def();
    r.towers[0].base = cdpr_v3(0, 0, 0);
    r.cables[0].tower = 0;
    r.cables[0].height = 10.0;
    r.cables[0].pulley.winch = cdpr_v3(0.3, -0.2, 0.0); /* a little off the axis: its segment pulls sideways */
    cdpr_model *m = test_build(&r);
    cdpr_vec3 P = cdpr_v3(4.0, 1.0, 5.0);
    cdpr_pulley_run run = cdpr_pulley_geometry(&m->cables[0], m->cables[0].proximal, P);
    double l0 = run.length - 0.01;
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, (cdpr_pose){P, {0, 0, 0}}, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {&l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    double T = w->tension[0];
    /* by hand: the cantilever's own deflection under the load at the tip-side height z = 10 of a 15 m tube */
    double EI = m->towers[0].EI, C = 10.0 * 10.0 * (3.0 * 10.0 - 10.0) / (6.0 * EI);
    cdpr_vec3 pull = cdpr_v3_sub(run.winch_dir, run.unit);
    double dx = C * T * pull.x, dy = C * T * pull.y, e = dx * pull.x + dy * pull.y;
    assert_near(w->anchor_disp[0].x, dx, 1e-12 * fabs(dx) + 1e-18);
    assert_near(w->anchor_disp[0].y, dy, 1e-12 * fabs(dy) + 1e-18);
    assert_near(w->elongation[0], e, 1e-12 * fabs(e));
    assert_near(T, cdpr_cable_force(&m->cables[0].law, l0, run.length - l0 - e, 0.0), 1e-7);
    /* the free end under that load: tip deflection C(15, 10) T pull_xy */
    double Ct = 10.0 * 10.0 * (3.0 * 15.0 - 10.0) / (6.0 * EI);
    assert_near(w->tower_tip[0].x, Ct * T * pull.x, 1e-12 * fabs(Ct * T * pull.x));
    print_message("pulley on a bending tower: T %.2f N, anchor deflection (%.3f, %.3f) mm, elongation %.4f mm\n", T,
                  1e3 * dx, 1e3 * dy, 1e3 * e);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* First-order stretch of the run for the anchor displaced by d, as the reciprocal rule writes it. */
static double stretch_first_order(const cdpr_cable *c, cdpr_vec3 P, cdpr_vec3 d)
{
    cdpr_pulley_run run = cdpr_pulley_geometry(c, c->proximal, P);
    return run.length - cdpr_v3_dot(cdpr_pulley_pull(&run), d);
}

/* The reciprocal rule's force on the platform is T times minus the gradient (in the distal anchor) of the run's
 * first-order stretch L - (winch_dir - u) . d at the solved d: central differences of that stretch. Also the exact
 * length to the displaced pulley agrees with it to second order in d. */
static void test_reciprocal_force_is_gradient(void **state)
{
    (void)state;
    test_robot r;
    one_pulley_robot(&r, cdpr_v3(0, 0, 0));
    r.def.n_towers = 1;
    r.towers[0] = cdpr_default_tower_def();
    r.towers[0].outer_diameter = 0.3; /* soft: a large deflection makes the correction term visible */
    r.towers[0].wall = 0.004;
    r.cables[0].tower = 0;
    r.cables[0].height = 10.0;
    r.cables[0].pulley.winch = cdpr_v3(0.3, -0.2, 0.0);
    cdpr_model *m = test_build(&r);
    const cdpr_cable *c = &m->cables[0];
    cdpr_vec3 P = cdpr_v3(4.0, 1.0, 5.0);
    double l0 = cdpr_pulley_geometry(c, c->proximal, P).length - 0.02;
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, (cdpr_pose){P, {0, 0, 0}}, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {&l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    double T = w->tension[0];
    cdpr_vec3 d = w->anchor_disp[0];
    const double h = 1e-4;
    double g[3];
    for (int k = 0; k < 3; ++k) {
        double e[3] = {0, 0, 0};
        e[k] = h;
        cdpr_vec3 dv = cdpr_v3(e[0], e[1], e[2]);
        g[k] = (stretch_first_order(c, cdpr_v3_add(P, dv), d) - stretch_first_order(c, cdpr_v3_sub(P, dv), d)) / (2 * h);
    }
    cdpr_vec3 f_fd = cdpr_v3(-T * g[0], -T * g[1], -T * g[2]);
    cdpr_pulley_run run = cdpr_pulley_geometry(c, c->proximal, P);
    double corr = cdpr_v3_norm(cdpr_v3_sub(w->force, cdpr_v3_scale(run.unit, T)));
    double err = cdpr_v3_norm(cdpr_v3_sub(w->force, f_fd));
    print_message("reciprocal force over a pulley: |d| %.2f mm, correction %.4g N, vs finite difference %.3g N\n",
                  1e3 * cdpr_v3_norm(d), corr, err);
    assert_true(corr > 1e-3);     /* the correction is there and measurable */
    assert_true(err < 1e-6 * corr + 1e-9 * T);
    /* the exact run to the displaced pulley (entry moved by d) against the first-order stretch: O(|d|^2 / L) */
    cdpr_pulley_run moved = cdpr_pulley_geometry(c, cdpr_v3_add(c->proximal, d), P);
    double exact = moved.length; /* the winch stays on the ground */
    double dd = cdpr_v3_dot(d, d);
    assert_true(fabs(exact - stretch_first_order(c, P, d)) < 2.0 * dd / run.free_length + 1e-12);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* Under the reciprocal coupling the stiffness of a robot on pulleys and bending towers is symmetric (its forces are
 * the gradient of one energy); the paper's rule is not. */
static void test_stiffness_symmetric(void **state)
{
    (void)state;
    double asym[2];
    for (int k = 0; k < 2; ++k) {
        test_robot r;
        pulley_square_robot(&r, 0, k == 0 ? CDPR_TOWER_RECIPROCAL : CDPR_TOWER_PAPER, 0);
        cdpr_model *m = test_build(&r);
        cdpr_pose pose = {cdpr_v3(0.4, -0.3, 4.0), {0, 0, 0}};
        double T_ref[8], T[8], l0[8], K[36];
        for (int i = 0; i < 8; ++i) T_ref[i] = 2000.0;
        assert_int_equal(cdpr_tension_distribution(m, pose, T_ref, T), 0);
        cdpr_rest_lengths_for_tensions(m, pose, T, l0);
        cdpr_plant_work *w = cdpr_plant_work_create(m);
        cdpr_pose eq;
        double res;
        assert_int_equal(cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), pose, &eq, &res), CDPR_OK);
        cdpr_static_stiffness(m, w, l0, eq, K);
        double kmax = 0.0, a = 0.0;
        for (int i = 0; i < 36; ++i) kmax = fmax(kmax, fabs(K[i]));
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j) a = fmax(a, fabs(K[6 * i + j] - K[6 * j + i]));
        asym[k] = a / kmax;
        cdpr_plant_work_destroy(w);
        cdpr_model_destroy(m);
    }
    print_message("pulleys on bending towers: stiffness asymmetry %.3g (reciprocal), %.3g (paper)\n", asym[0], asym[1]);
    assert_true(asym[0] < 5e-8); /* rounding of the differences; without the exit point's swing 2.3e-7 */
    assert_true(asym[1] > 100.0 * asym[0]);
}

/* The pre-tensioned rest lengths of pulley cables: at the pose with rigid towers the plant gives the tensions back. */
static void test_rest_lengths_round_trip(void **state)
{
    (void)state;
    test_robot r;
    pulley_square_robot(&r, 1, CDPR_TOWER_RECIPROCAL, 0);
    cdpr_model *m = test_build(&r);
    cdpr_pose pose = {cdpr_v3(-0.5, 0.4, 4.2), {0, 0, 0}};
    double T_ref[8], T[8], l0[8], res[6];
    for (int i = 0; i < 8; ++i) T_ref[i] = 1500.0;
    assert_int_equal(cdpr_tension_distribution(m, pose, T_ref, T), 0);
    cdpr_rest_lengths_for_tensions(m, pose, T, l0);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    assert_int_equal(cdpr_static_residual(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), pose, res), 0);
    for (int i = 0; i < 8; ++i) assert_near(w->tension[i], T[i], 1e-6);
    double rn = 0.0;
    for (int k = 0; k < 6; ++k) rn = fmax(rn, fabs(res[k]));
    print_message("pulleys: pre-tensioned rest lengths hold the platform, residual %.3g N\n", rn);
    assert_true(rn < 1e-6 * m->mass * 9.81);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}


/* By hand, the level case: entry A = (0, 0, 10), axis +z, r = 0.5, the distal anchor P = (5.5, 0, 10) level with A:
 * s = rho - r = 5, h = 0, so cos phi = r / s = 0.1, sin phi = sqrt(0.99): the exit point is E = (r + r cos phi, 0,
 * 10 + r sin phi) = (0.55, 0, 10 + 0.5 sqrt(0.99)). P moved by d along y (normal to the pulley's plane) turns the plane
 * by atan(d / 5.5) about the axis: E keeps its distance from the axis to first order, so it moves along y by
 * 0.55 d / 5.5 = kappa d, kappa = r (1 + cos phi) / rho = 0.1. */
static void test_exit_point_shift_by_hand(void **state)
{
    (void)state;
    test_robot r;
    one_pulley_robot(&r, cdpr_v3(0, 0, 0));
    cdpr_model *m = test_build(&r);
    const cdpr_cable *c = &m->cables[0];
    cdpr_pulley_run run = cdpr_pulley_geometry(c, c->proximal, cdpr_v3(5.5, 0, 10));
    assert_near(run.exit.x, 0.55, 1e-15);
    assert_near(run.exit.y, 0.0, 1e-15);
    assert_near(run.exit.z, 10.0 + 0.5 * sqrt(0.99), 1e-14);
    assert_near(run.kappa, 0.1, 1e-15);
    double d = 1e-4;
    cdpr_vec3 ep = cdpr_pulley_geometry(c, c->proximal, cdpr_v3(5.5, d, 10)).exit;
    cdpr_vec3 em = cdpr_pulley_geometry(c, c->proximal, cdpr_v3(5.5, -d, 10)).exit;
    assert_near((ep.y - em.y) / (2 * d), 0.1, 1e-9);
    assert_near((ep.x - em.x) / (2 * d), 0.0, 1e-12);
    /* moved by d up, in the plane: E slides along the circle, by r dphi with dphi = d / s to first order (psi =
     * atan2(h, s) turns, alpha = acos(r / D) not: D is stationary at h = 0) */
    ep = cdpr_pulley_geometry(c, c->proximal, cdpr_v3(5.5, 0, 10 + d)).exit;
    em = cdpr_pulley_geometry(c, c->proximal, cdpr_v3(5.5, 0, 10 - d)).exit;
    double cphi = 0.1, sphi = sqrt(0.99);
    assert_near((ep.x - em.x) / (2 * d), 0.5 * (-sphi) / 5.0, 1e-9);
    assert_near((ep.z - em.z) / (2 * d), 0.5 * cphi / 5.0, 1e-9);
    cdpr_model_destroy(m);
}

/* Rest lengths for which the square pulley robot at pose `truth` carries the tensions f (rigid towers): l0 with
 * l0 + stretch(f; l0) = the whole run at the truth (the law's stiffness depends on l0: a few fixed-point steps). */
static void rest_lengths_at(const cdpr_model *m, cdpr_pose truth, const double *f, double *l0)
{
    double len[8];
    cdpr_cable_vectors(m, truth, NULL, len);
    for (int i = 0; i < m->n_cables; ++i) {
        l0[i] = len[i];
        for (int k = 0; k < 20; ++k) l0[i] = len[i] - cdpr_cable_stretch_for_force(&m->cables[i].law, l0[i], f[i]);
        assert_near(cdpr_lower_segment_length(&m->cables[i].law, l0[i], f[i], 0.0), len[i], 1e-12);
    }
}

/* The estimator's length model over a pulley, taken at the target P^ (refine off): the free segment from the exit
 * point E(P^) plus the winch segment and the wrap at P^. Against the exact run at the true pose it is longer by
 * kappa dn^2 / (2 L_f) (dn the true anchor's offset from P^ normal to the pulley's plane), to relative order dn / L_f:
 * off the plane the run grows only through the anchor's distance from the swivel axis, the fixed exit point's
 * segment through its own length, shorter by about r (1 + cos phi).
 * Here every lower cable sees an offset of 0.1 m, about half of it normal to its plane. */
static void test_estimator_length_model(void **state)
{
    (void)state;
    test_robot r;
    pulley_square_robot(&r, 1, CDPR_TOWER_PAPER, 0);
    cdpr_model *m = test_build(&r);
    cdpr_vec3 target = cdpr_v3(0.5, -0.3, 4.0), delta = cdpr_v3(0.06, -0.08, -0.01);
    cdpr_pose truth = {cdpr_v3_add(target, delta), {0, 0, 0}};
    double f[8], l0[8];
    for (int i = 0; i < 8; ++i) f[i] = 900.0 + 60.0 * i;
    rest_lengths_at(m, truth, f, l0);
    cdpr_estimator_def d = cdpr_default_estimator_def();
    d.model = m;
    d.refine = 0;
    d.coplanar_tol = 1.0; /* the lower ropes leave 0.2 m above the rim */
    cdpr_estimator est;
    char err[256];
    assert_int_equal(cdpr_estimator_init(&est, &d, err, sizeof err), CDPR_OK);
    cdpr_est_measurement in = {f, l0, NULL, {0, 0, 0}, target, {0, 0, 0}};
    cdpr_est_output out;
    cdpr_estimator_estimate(&est, &in, &out, NULL);
    assert_int_equal(out.method, CDPR_EST_LSQ);
    for (int i = 4; i < 8; ++i) {
        const cdpr_cable *c = &m->cables[i];
        cdpr_vec3 Pt = cdpr_v3_add(truth.p, c->def.distal), Ph = cdpr_v3_add(target, c->def.distal);
        cdpr_pulley_run at = cdpr_pulley_geometry(c, c->proximal, Ph);
        double dn = cdpr_v3_dot(cdpr_v3_sub(Pt, Ph), at.normal);
        double model_error = out.lstar[i] - cdpr_v3_norm(cdpr_v3_sub(at.exit, Pt));
        double predicted = 0.5 * at.kappa * dn * dn / at.free_length;
        print_message("pulleys: cable %d: length model off by %.4g m, kappa dn^2 / 2 L_f = %.4g m (dn %.3f m)\n", i + 1,
                      model_error, predicted, dn);
        assert_true(predicted > 1e-7);
        assert_near(model_error, -predicted, 0.02 * predicted); /* the model is the longer */
    }
    cdpr_model_destroy(m);
}

/* A known pose recovered over pulleys (rigid towers, consistent data): both kinds take the exit points again at their
 * first estimate (the paper's kind at its least-squares offset), whose error is second order in the offset (above),
 * so that the refined estimate is exact to rounding. */
static void test_estimator_recovers_pose(void **state)
{
    (void)state;
    for (int tilted = 0; tilted < 2; ++tilted) {
        test_robot r;
        pulley_square_robot(&r, 1, CDPR_TOWER_PAPER, tilted);
        cdpr_model *m = test_build(&r);
        cdpr_vec3 target = cdpr_v3(0.5, -0.3, 4.0);
        cdpr_vec3 deltas[2] = {cdpr_v3(0.004, -0.003, -0.008), cdpr_v3(0.0, 0.0, -0.008)};
        for (int k = 0; k < 2; ++k) {
            cdpr_pose truth = {cdpr_v3_add(target, deltas[k]), {0, 0, 0}};
            double f[8], l0[8];
            for (int i = 0; i < 8; ++i) f[i] = 900.0 + 60.0 * i;
            rest_lengths_at(m, truth, f, l0);
            for (int kind = 0; kind < 2; ++kind) {
                cdpr_estimator_def d = cdpr_default_estimator_def();
                d.model = m;
                d.kind = kind ? CDPR_EST_KIND_CABLES : CDPR_EST_KIND_PAPER;
                d.coplanar_tol = 1.0;
                cdpr_estimator est;
                char err[256];
                assert_int_equal(cdpr_estimator_init(&est, &d, err, sizeof err), CDPR_OK);
                cdpr_est_measurement in = {f, l0, NULL, {0, 0, 0}, target, {0, 0, 0}};
                cdpr_est_output out, first;
                cdpr_estimator_estimate(&est, &in, &out, NULL);
                est.def.refine = 0;
                cdpr_estimator_estimate(&est, &in, &first, NULL);
                double e1 = fabs(first.ez - deltas[k].z), e = fabs(out.ez - deltas[k].z);
                print_message("pulleys: %s axes, offset %d, %s kind: ez off by %.3g m (first pass %.3g m)\n",
                              tilted ? "tilted" : "vertical", k + 1, kind ? "cables" : "paper", e, e1);
                assert_true(out.valid);
                assert_true(e1 > 1e-12 || k == 1); /* the first pass is off, the vertical offset barely (in-plane) */
                assert_near(out.offset.x, deltas[k].x, 1e-10);
                assert_near(out.offset.y, deltas[k].y, 1e-10);
                assert_near(out.offset.z, deltas[k].z, 1e-10);
            }
        }
        cdpr_model_destroy(m);
    }
}

/* A target that puts a platform anchor on a pulley's swivel axis leaves its rope no exit point (the geometry is not
 * finite there): the estimate is flagged NONFINITE and invalid, with zero outputs, for both kinds. */
static void test_estimator_anchor_on_axis(void **state)
{
    (void)state;
    test_robot r;
    pulley_square_robot(&r, 1, CDPR_TOWER_PAPER, 0);
    cdpr_model *m = test_build(&r);
    const cdpr_cable *c = &m->cables[4]; /* lower, on tower 1's vertical axis through its base */
    cdpr_vec3 target = cdpr_v3(c->proximal.x - c->def.distal.x, c->proximal.y - c->def.distal.y, 3.0);
    double f[8], l0[8];
    for (int i = 0; i < 8; ++i) {
        f[i] = 1000.0;
        l0[i] = 20.0;
    }
    for (int kind = 0; kind < 2; ++kind) {
        cdpr_estimator_def d = cdpr_default_estimator_def();
        d.model = m;
        d.kind = kind ? CDPR_EST_KIND_CABLES : CDPR_EST_KIND_PAPER;
        cdpr_estimator est;
        char err[256];
        assert_int_equal(cdpr_estimator_init(&est, &d, err, sizeof err), CDPR_OK);
        cdpr_est_measurement in = {f, l0, NULL, {0, 0, 0}, target, {0, 0, 0}};
        cdpr_est_output out;
        cdpr_estimator_estimate(&est, &in, &out, NULL);
        assert_true(out.flags & CDPR_EST_FLAG_NONFINITE);
        assert_false(out.valid);
        assert_near(out.ez, 0.0, 0.0);
    }
    cdpr_model_destroy(m);
}

static int issues;
static void count_issue(void *user, const char *path, const char *message)
{
    (void)user;
    print_message("  %s: %s\n", path, message);
    issues++;
}

static void test_validation(void **state)
{
    (void)state;
    test_robot r;
    one_pulley_robot(&r, cdpr_v3(0, 0, 0));
    r.cables[0].pulley.radius = 0.0;
    r.cables[0].pulley.axis = cdpr_v3(0, 0, 0);
    r.cables[0].pulley.winch = cdpr_v3(0, 0, 10); /* the entry point */
    test_robot_link(&r);
    issues = 0;
    assert_int_equal(cdpr_robot_validate(&r.def, "robot", count_issue, NULL), 3);
    /* a sagging rope over a pulley needs a vertical swivel axis (its catenary's plane is the pulley's) */
    one_pulley_robot(&r, cdpr_v3(0, 0, 0));
    r.cables[0].sag = CDPR_SAG_IRVINE;
    r.cables[0].density = 975.0;
    test_robot_link(&r);
    assert_int_equal(cdpr_robot_validate(&r.def, "robot", count_issue, NULL), 0);
    r.cables[0].pulley.axis = cdpr_v3(0.1, 0, 1);
    assert_int_equal(cdpr_robot_validate(&r.def, "robot", count_issue, NULL), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_geometry),
        cmocka_unit_test(test_structure_matrix_is_gradient),
        cmocka_unit_test(test_plant_rigid),
        cmocka_unit_test(test_tower_load),
        cmocka_unit_test(test_reciprocal_force_is_gradient),
        cmocka_unit_test(test_stiffness_symmetric),
        cmocka_unit_test(test_rest_lengths_round_trip),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_exit_point_shift_by_hand),
        cmocka_unit_test(test_estimator_length_model),
        cmocka_unit_test(test_estimator_recovers_pose),
        cmocka_unit_test(test_estimator_anchor_on_axis),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_pulley_sag.c — sagging ropes over swivel pulleys (docs/model.md, "Sagging cables over pulleys").
 *
 * Reference values, none from the code under test: the straight pulley rope of cdpr_pulley_geometry (density 1e-9
 * must reproduce it); the point-anchored sagging rope of the catenary kernel with the winch segment's rest length
 * split off by hand (the limit r -> 0, approached linearly in r); the exit point's tangency checked from the solved
 * positions (radius, tangent, sense of the wrap); the platform's force and the pulley's resultant against central
 * differences of the rope's energy (elastic energy of catenary and winch segment written out, gravity by Simpson's
 * rule along the catenary's points) in the platform's and the pulley's position. */
#include <float.h>
#include <stdlib.h>

#include "cdpr/estimator.h"
#include "cdpr/kinematics.h"
#include "cdpr/sensors.h"
#include "cdpr/plant.h"
#include "cdpr/statics.h"
#include "cdpr_test.h"
#include "test_robots.h"

/* The square robot, every cable over a pulley on the tower's vertical to a winch at the tower's foot (on the axis),
 * sag irvine with `density` (kg/m^3; 0 = straight, sag none). */
static void pulley_sag_robot(test_robot *r, int rigid, double density, double radius)
{
    test_square_robot(r, rigid);
    for (int j = 0; j < 4; ++j) { /* examples/pulleys.yaml's towers: every rope stays taut as they bend */
        r->towers[j].outer_diameter = 0.6;
        r->towers[j].wall = 0.012;
    }
    r->def.tower_coupling = CDPR_TOWER_PAPER; /* the sagging towers' rule: the force along the end tangent (docs/model.md) */
    for (int i = 0; i < 8; ++i) {
        cdpr_cable_def *c = &r->cables[i];
        cdpr_vec3 base = r->towers[c->tower].base;
        c->pulley.enabled = 1;
        c->pulley.radius = radius;
        c->pulley.axis = cdpr_v3(0, 0, 1);
        c->pulley.winch = base;
        if (density > 0.0) {
            c->sag = CDPR_SAG_IRVINE;
            c->density = density;
        }
    }
}

static void forces_at(cdpr_model *m, cdpr_pose pose, const double *l0, double *T, cdpr_vec3 *F, cdpr_vec3 *M)
{
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    for (int i = 0; i < m->n_cables; ++i) T[i] = w->tension[i];
    *F = w->force;
    *M = w->moment;
    print_message("  failures %d iterations %d\n", w->sag_failures, w->tower_iterations);
    cdpr_plant_work_destroy(w);
}

static void test_weightless_is_straight(void **state)
{
    (void)state;
    cdpr_pose poses[2] = {{cdpr_v3(0, 0, 4), {0, 0, 0}}, {cdpr_v3(2.226, 3.963, 4), {0.02, -0.01, 0.1}}};
    for (int rigid = 1; rigid >= 0; --rigid)
        for (int k = 0; k < 2; ++k) {
            test_robot rs, rw;
            pulley_sag_robot(&rs, rigid, 0.0, 0.15);
            pulley_sag_robot(&rw, rigid, 1e-9, 0.15);
            cdpr_model *ms = test_build(&rs), *mw = test_build(&rw);
            double len[8], l0[8], Ts[8], Tw[8];
            cdpr_cable_vectors(ms, poses[k], NULL, len);
            for (int i = 0; i < 8; ++i) l0[i] = len[i] - 2e-3 * (1 + 0.1 * i);
            cdpr_vec3 Fs, Ms, Fw, Mw;
            forces_at(ms, poses[k], l0, Ts, &Fs, &Ms);
            forces_at(mw, poses[k], l0, Tw, &Fw, &Mw);
            double err = 0.0, scale = 0.0;
            for (int i = 0; i < 8; ++i) {
                err = fmax(err, fabs(Tw[i] - Ts[i]));
                scale = fmax(scale, Ts[i]);
            }
            double ferr = cdpr_v3_norm(cdpr_v3_sub(Fw, Fs));
            print_message("rigid %d pose %d: tensions %.3g of %.1f N, force %.3g N\n", rigid, k, err, scale, ferr);
            assert_true(err < 1e-7 * scale);
            assert_true(ferr < 1e-7 * scale);
            cdpr_model_destroy(ms);
            cdpr_model_destroy(mw);
        }
}


/* One sagging rope over a pulley of radius r entered at (0, 0, 10) on a vertical axis from a winch at the origin, to
 * the platform point P (the platform's origin); a linear, undamped law (eta 0, the activation saturated). */
static void one_rope(test_robot *rb, double r, cdpr_vec3 entry)
{
    test_pendulum_robot(rb, 100.0, 10.0);
    cdpr_cable_def *c = &rb->cables[0];
    c->point = entry;
    c->E = 130e9;
    c->area = TEST_PI * 0.006 * 0.006;
    c->eta = 0.0;
    c->act_a = 5.0;
    c->act_b = 2e5;
    c->sag = CDPR_SAG_IRVINE;
    c->density = 975.0;
    if (r > 0.0) {
        c->pulley.enabled = 1;
        c->pulley.radius = r;
        c->pulley.axis = cdpr_v3(0, 0, 1);
        c->pulley.winch = cdpr_v3(0, 0, 0);
    }
}

typedef struct rope_state {
    double T, H, V, l0c;         /* platform-end tension, catenary's H, V at P, its rest length */
    cdpr_vec3 F, pull, exit, tangent;
    int failures;
} rope_state;

static rope_state solve_rope(test_robot *rb, cdpr_vec3 P, double l0)
{
    cdpr_model *m = test_build(rb);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, (cdpr_pose){P, {0, 0, 0}}, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {&l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    rope_state s;
    s.T = w->tension[0];
    s.H = w->sag_memory[0].x.H;
    s.V = w->sag_memory[0].x.V;
    s.l0c = w->sag_memory[0].p[2];
    s.F = w->force;
    s.pull = cdpr_v3_scale(w->pull[0], w->tension[0]);
    s.exit = cdpr_v3_add(P, cdpr_v3_scale(w->unit[0], w->free_length[0]));
    s.tangent = w->tangent[0];
    s.failures = w->sag_failures;
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
    return s;
}

/* The rope's potential energy at its solved state: the catenary's elastic energy int T^2 / (2 ES) ds, written out
 * for T(s)^2 = H^2 + (V + w s)^2, its weight's potential w int z ds by Simpson's rule over its points, and the winch
 * segment's and wrap's elastic energy: rest length (run - chord) / (1 + T_B / ES) at T_B. */
static double rope_energy(test_robot *rb, cdpr_vec3 P, double l0, const rope_state *s)
{
    cdpr_model *m = test_build(rb);
    const cdpr_cable *c = &m->cables[0];
    double ES = c->law.ES, w = c->weight, L = s->l0c, H = s->H, V = s->V, VB = V + w * L;
    double el = (H * H * L + (VB * VB * VB - V * V * V) / (3.0 * w)) / (2.0 * ES);
    cdpr_catenary_solution x = {H, V, 0.0, 0.0};
    /* the stretch the law gives the catenary: mean tension over the rest length, linear law */
    double mean = 0.0;
    int n = 4000;
    for (int k = 0; k <= n; ++k) {
        double sk = L * k / n, wk = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        mean += wk * sqrt(H * H + (V + w * sk) * (V + w * sk));
    }
    mean *= L / (3.0 * n) / L;
    x.stretch = mean * L / ES;
    double grav = 0.0;
    for (int k = 0; k <= n; ++k) {
        double sk = L * k / n, wk = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0), px, pz;
        cdpr_catenary_point(w, L, &x, sk, &px, &pz);
        grav += wk * w * (P.z + pz);
    }
    grav *= L / (3.0 * n);
    double TB = sqrt(H * H + VB * VB), winch = 0.0;
    if (c->has_pulley) {
        /* the rope from E back over the rim and down the straight segment to the winch, with its weight: on the
         * frictionless path T(z) = T_B - w (z_E - z), strain T / ES, rest length da / (1 + T / ES); its elastic energy
         * T^2 / (2 ES) and potential w z per rest length, by Simpson's rule along the arc a */
        cdpr_vec3 A = c->proximal, W = c->def.pulley.winch;
        double r = c->def.pulley.radius;
        cdpr_vec3 er = cdpr_v3(P.x - A.x, P.y - A.y, 0.0);
        er = cdpr_v3_scale(er, 1.0 / cdpr_v3_norm(er));
        cdpr_vec3 Cc = cdpr_v3_axpy(A, r, er), EC = cdpr_v3_sub(s->exit, Cc);
        double phi = atan2(EC.z, cdpr_v3_dot(EC, er)), Lw = cdpr_v3_norm(cdpr_v3_sub(A, W)), zE = s->exit.z;
        double rest = 0.0;
        for (int part = 0; part < 2; ++part) {
            double len = part == 0 ? r * (TEST_PI - phi) : Lw;
            for (int k = 0; k <= n; ++k) {
                double a = len * k / n, wk = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
                double z = part == 0 ? Cc.z + r * sin(phi + a / r) : A.z + (W.z - A.z) * a / Lw;
                double T = TB - w * (zE - z), ds = wk * len / (3.0 * n) / (1.0 + T / ES);
                rest += ds;
                winch += ds * (T * T / (2.0 * ES) + w * z);
            }
        }
        /* the model's split of the pay-out: the catenary's rest length plus this path's */
        print_message("  rest lengths: catenary %.9f m + winch and wrap %.9f m = %.9f m (pay-out %.9f m)\n", L, rest,
                      L + rest, l0);
        assert_near(L + rest, l0, 1e-10 * l0);
    }
    cdpr_model_destroy(m);
    return el + grav + winch;
}

/* r -> 0: the point-anchored sagging rope from the entry point with the winch segment's rest length split off by hand
 * (10 m at the strain T / ES of its tension, T_B less its weight below the pulley, iterated here), approached linearly in r; the exit point on the rim, the rope tangent
 * to it there and leaving in the wrap's sense. */
static void test_small_radius_and_tangency(void **state)
{
    (void)state;
    cdpr_vec3 entry = cdpr_v3(0, 0, 10), P = cdpr_v3(8.0, 1.0, 4.0);
    test_robot rb;
    one_rope(&rb, 0.0, entry);
    cdpr_model *m0 = test_build(&rb);
    const cdpr_cable *c0 = &m0->cables[0];
    double chord0 = cdpr_v3_norm(cdpr_v3_sub(entry, P));
    double l0 = 10.0 + chord0 - 4e-3; /* the winch's pay-out for the r = 0 run */
    /* reference: the catenary over the chord P -> entry with rest length l0 - 10 / (1 + T_B / ES) */
    double span = hypot(entry.x - P.x, entry.y - P.y), rise = entry.z - P.z, eps = 0.0;
    cdpr_catenary_solution x = {0};
    for (int it = 0; it < 200; ++it) {
        /* the vertical 10 m carries T_B - w (10 - z) at the strain T / ES: rest length int dz / (1 + T / ES), to first
         * order 10 / (1 + eps) + (w / ES) int_0^10 (10 - z) dz / (1 + eps)^2, the integral 50 m^2 */
        double l0c = l0 - 10.0 / (1.0 + eps) - c0->weight / c0->law.ES * 50.0 / ((1.0 + eps) * (1.0 + eps));
        assert_true(cdpr_catenary_solve(&c0->law, c0->weight, l0c, span, rise, NULL, NULL, &x, NULL) >= 0);
        double VB = x.V + c0->weight * l0c, next = sqrt(x.H * x.H + VB * VB) / c0->law.ES;
        if (fabs(next - eps) < 1e-16) break;
        eps = 0.5 * (eps + next);
    }
    double Tref = hypot(x.H, x.V);
    print_message("point anchor: T %.6f N, H %.6f N, V %.6f N\n", Tref, x.H, x.V);
    double errs[3], radii[3] = {0.1, 0.01, 0.001};
    for (int k = 0; k < 3; ++k) {
        double r = radii[k];
        test_robot rp;
        one_rope(&rp, r, entry);
        /* the pay-out changed by the straight run's change over the rim (cdpr_pulley_geometry), which is O(r) */
        cdpr_model *mp = test_build(&rp);
        double run = cdpr_pulley_geometry(&mp->cables[0], entry, P).length;
        cdpr_model_destroy(mp);
        rope_state s = solve_rope(&rp, P, l0 + (run - 10.0 - chord0));
        assert_int_equal(s.failures, 0);
        errs[k] = fmax(fabs(s.H - x.H), fabs(s.V - x.V));
        print_message("r %.3f m: T %.6f N, |(H, V) - point anchor's| %.4g N\n", r, s.T, errs[k]);
        /* tangency, from the positions: centre C = entry + r e_r (e_r horizontal toward P) */
        cdpr_vec3 er = cdpr_v3(P.x - entry.x, P.y - entry.y, 0.0);
        er = cdpr_v3_scale(er, 1.0 / cdpr_v3_norm(er));
        cdpr_vec3 C = cdpr_v3_axpy(entry, r, er), EC = cdpr_v3_sub(s.exit, C);
        double VB = s.V + rp.cables[0].density * rp.cables[0].area * 9.81 * s.l0c, TB = hypot(s.H, VB);
        cdpr_vec3 eh = cdpr_v3(-er.x, -er.y, 0.0); /* the chord's horizontal direction, toward the axis */
        cdpr_vec3 tB = cdpr_v3_scale(cdpr_v3_add(cdpr_v3_scale(eh, s.H), cdpr_v3(0, 0, VB)), 1.0 / TB);
        cdpr_vec3 n = cdpr_v3_cross(cdpr_v3(0, 0, 1), er);
        assert_near(cdpr_v3_norm(EC), r, 1e-12);
        assert_near(cdpr_v3_dot(EC, n), 0.0, 1e-12);
        assert_near(cdpr_v3_dot(EC, tB), 0.0, 1e-10 * r);
        assert_true(cdpr_v3_dot(cdpr_v3_cross(EC, cdpr_v3_scale(tB, -1.0)), n) > 0.0); /* the wrap's sense */
        print_message("  exit: |E - C| - r %.2g m, (E - C) . t_B / r %.2g\n", cdpr_v3_norm(EC) - r,
                      cdpr_v3_dot(EC, tB) / r);
    }
    /* linear in r: the error per metre of radius stays bounded and the smallest radius is nearest */
    assert_true(errs[2] < errs[1] && errs[1] < errs[0]);
    assert_true(errs[2] / radii[2] < 2.0 * errs[0] / radii[0]);
    cdpr_model_destroy(m0);
}

/* The forces are the gradient of the rope's energy: on the platform -dE/dP, on the pulley -dE/d(entry) (the whole
 * pulley moved, the winch fixed), by central differences. */
static void test_forces_are_energy_gradient(void **state)
{
    (void)state;
    cdpr_vec3 entry = cdpr_v3(0, 0, 10), P = cdpr_v3(8.0, 1.0, 4.0);
    test_robot rb;
    one_rope(&rb, 0.15, entry);
    cdpr_model *m = test_build(&rb);
    double l0 = cdpr_pulley_geometry(&m->cables[0], entry, P).length - 4e-3;
    cdpr_model_destroy(m);
    rope_state s = solve_rope(&rb, P, l0);
    assert_int_equal(s.failures, 0);
    double h = 1e-4, worst_p = 0.0, worst_a = 0.0;
    for (int k = 0; k < 3; ++k) {
        double e[3] = {0, 0, 0};
        e[k] = h;
        cdpr_vec3 d = cdpr_v3(e[0], e[1], e[2]);
        cdpr_vec3 Pp = cdpr_v3_add(P, d), Pm = cdpr_v3_sub(P, d);
        rope_state sp = solve_rope(&rb, Pp, l0), sm = solve_rope(&rb, Pm, l0);
        double g = (rope_energy(&rb, Pp, l0, &sp) - rope_energy(&rb, Pm, l0, &sm)) / (2.0 * h);
        double f = k == 0 ? s.F.x : k == 1 ? s.F.y : s.F.z;
        worst_p = fmax(worst_p, fabs(f + g));
        /* the pulley (its entry point) moved; the winch stays */
        test_robot ra, rm;
        one_rope(&ra, 0.15, cdpr_v3_add(entry, d));
        one_rope(&rm, 0.15, cdpr_v3_sub(entry, d));
        rope_state ap = solve_rope(&ra, P, l0), am = solve_rope(&rm, P, l0);
        double ga = (rope_energy(&ra, P, l0, &ap) - rope_energy(&rm, P, l0, &am)) / (2.0 * h);
        double fa = k == 0 ? s.pull.x : k == 1 ? s.pull.y : s.pull.z;
        worst_a = fmax(worst_a, fabs(fa + ga));
        print_message("axis %d: platform force %.6f N, -dE/dP %.6f N; pulley %.6f N, -dE/dA %.6f N\n", k, f, -g, fa, -ga);
    }
    print_message("forces against the energy's gradient: platform %.3g N, pulley %.3g N (tension %.1f N)\n", worst_p,
                  worst_a, s.T);
    /* the pulley's: the winch segment's rest length is first order in w / ES (cdpr_pulley_fixed_rest), which leaves
     * ~w L_w (T / ES) = 2e-3 N in the pulley's vertical force (the platform's does not see it) */
    assert_true(worst_p < 1e-6 * s.T);
    assert_true(worst_a < 1e-5 * s.T);
}

/* The net wrench on the platform at pose through the plant (rigid towers) over its weight; tensions into T. */
static double net_over_weight(const cdpr_model *m, const double *l0, cdpr_pose pose, double *T)
{
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    assert_int_equal(w->sag_failures, 0);
    cdpr_vec3 F = cdpr_v3_add(w->force, cdpr_v3_scale(m->gravity, m->mass)), M = w->moment;
    if (T)
        for (int i = 0; i < m->n_cables; ++i) T[i] = w->tension[i];
    cdpr_plant_work_destroy(w);
    return fmax(cdpr_v3_norm(F), cdpr_v3_norm(M)) / (m->mass * 9.81);
}

/* Inverse kinematics with sag over pulleys (rigid towers): the pretension rest lengths hold the platform at the
 * target to 1e-9 of its weight with the distribution's tensions, the straight pulley cables' rest lengths do not;
 * the static equilibrium from a guess 5 cm off is the target; weightless (1e-9), the straight pulley cables' rest
 * lengths to 1e-7; the rigid mode's rest lengths are the runs hanging: the pretension rest length plus the whole
 * run's stretch the plant reports there. */
static void test_rest_lengths_hold_the_target(void **state)
{
    (void)state;
    static const double T_REF[8] = {2000, 2000, 2000, 2000, 600, 600, 600, 600};
    test_robot r, s, z;
    pulley_sag_robot(&r, 1, 975.0, 0.15);
    pulley_sag_robot(&s, 1, 0.0, 0.15);
    pulley_sag_robot(&z, 1, 1e-9, 0.15);
    cdpr_model *m = test_build(&r), *ms = test_build(&s), *mz = test_build(&z);
    const cdpr_pose targets[] = {{{0.0, 0.0, 4.0}, {0, 0, 0}}, {{1.5, -0.8, 5.0}, {0.0, 0.0, 0.0}},
                                 {{-2.0, 1.0, 4.5}, {0, 0, 0}}};
    for (int k = 0; k < 3; ++k) {
        cdpr_pose target = targets[k];
        double T[8], l0[8], Tp[8], Ts[8], l0s[8], Tz[8], l0z[8];
        assert_int_equal(cdpr_tension_distribution(m, target, T_REF, T), 0);
        cdpr_rest_lengths_for_tensions(m, target, T, l0);
        double res = net_over_weight(m, l0, target, Tp);
        assert_int_equal(cdpr_tension_distribution(ms, target, T_REF, Ts), 0);
        cdpr_rest_lengths_for_tensions(ms, target, Ts, l0s);
        double off = net_over_weight(m, l0s, target, NULL);
        print_message("target %d: net wrench / weight %.3g (straight pulley rest lengths: %.3g)\n", k, res, off);
        assert_true(res < 1e-9);
        assert_true(off > 1e-3);
        for (int i = 0; i < 8; ++i) assert_rel(Tp[i], T[i], 1e-9);
        assert_int_equal(cdpr_tension_distribution(mz, target, T_REF, Tz), 0);
        cdpr_rest_lengths_for_tensions(mz, target, Tz, l0z);
        double dl = 0.0;
        for (int i = 0; i < 8; ++i) dl = fmax(dl, fabs(l0z[i] - l0s[i]) / l0s[i]);
        print_message("          weightless: rest lengths within %.3g of the straight pulley cables'\n", dl);
        assert_true(dl < 1e-7);
        cdpr_plant_work *w = cdpr_plant_work_create(m);
        cdpr_pose guess = target, eq;
        guess.p.z -= 0.05;
        guess.p.x += 0.03;
        double rr;
        assert_int_equal(cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), guess, &eq, &rr), CDPR_OK);
        print_message("          static equilibrium %.3g m from the target\n", cdpr_v3_norm(cdpr_v3_sub(eq.p, target.p)));
        assert_near(cdpr_v3_norm(cdpr_v3_sub(eq.p, target.p)), 0.0, 1e-9);
        for (int a = 0; a < 3; ++a) assert_near(eq.rpy[a], target.rpy[a], 1e-9);
        /* rigid: the hanging run, l0 + the whole run's stretch at the target */
        double hang[8], y[CDPR_NY];
        cdpr_hanging_lengths_for_tensions(m, target, T, hang);
        cdpr_plant_state_from_pose(m, target, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
        cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
        assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
        for (int i = 0; i < 8; ++i) assert_near(hang[i], l0[i] + w->stretch[i], 1e-9);
        cdpr_plant_work_destroy(w);
    }
    cdpr_model_destroy(m);
    cdpr_model_destroy(ms);
    cdpr_model_destroy(mz);
}

/* The paper's estimator on sagging ropes over pulleys: the platform 8 mm below its target, the rest lengths of the
 * target's pre-tension distribution, the measurement the plant's tensions, the rest lengths and the levels on the
 * ropes at the platform (their end tangents). Without sag_correction the straight ropes' geometry is far off; with
 * it the free segments are the catenaries to their tangent exit points and the height is the true one. */
static void test_sag_aware_estimator(void **state)
{
    (void)state;
    static const double T_REF[8] = {2000, 2000, 2000, 2000, 600, 600, 600, 600};
    for (int rigid = 1; rigid >= 0; --rigid) {
        test_robot r;
        pulley_sag_robot(&r, rigid, 975.0, 0.15);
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
        double err[2], exact = 0.0;
        for (int c = 0; c < 2; ++c) {
            cdpr_estimator_def d = cdpr_default_estimator_def();
            d.model = m;
            d.sag_correction = c;
            cdpr_estimator e;
            char msg[256] = "";
            assert_int_equal(cdpr_estimator_init(&e, &d, msg, sizeof msg), CDPR_OK);
            cdpr_est_output o;
            cdpr_estimator_estimate(&e, &meas, &o, NULL);
            err[c] = fabs(o.ez - (pose.p.z - target.p.z));
            print_message("  sag_correction %d: ez %.9f m (true %.9f m)\n", c, o.ez, pose.p.z - target.p.z);
            if (c == 1 && rigid) { /* the exit points and chords taken at the true pose: the model is the plant's */
                cdpr_est_input ei = {w->tension, l0, rise, NULL, {0, 0, 0}, target.p, &pose.p};
                cdpr_estimator_step(&e, &ei, &o);
                exact = fabs(o.ez - (pose.p.z - target.p.z));
            }
        }
        print_message("%s towers: estimator error %.3g m straight, %.3g m with sag_correction (%.3g m with the geometry "
                      "at the true pose)\n", rigid ? "rigid" : "bending", err[0], err[1], exact);
        assert_true(err[0] > 5e-3);
        /* a sagging rope's exit point moves with the platform at first order (the chord is not the rim's tangent:
         * they differ by the sag's ~0.01 rad), so the one refinement at the first estimate leaves ~1e-6 m; at the
         * true pose the model is exact (measured 2e-14 m); on bending towers the shifts are predicted along the first
         * estimate as for point anchors (1.9e-6 m there, tests/test_sag_statics.c), here 6e-6 m */
        assert_true(exact < 1e-12);
        assert_true(err[1] < (rigid ? 3e-6 : 1e-5));
        cdpr_plant_work_destroy(w);
        cdpr_model_destroy(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_weightless_is_straight),
        cmocka_unit_test(test_small_radius_and_tangency),
        cmocka_unit_test(test_forces_are_energy_gradient),
        cmocka_unit_test(test_rest_lengths_hold_the_target),
        cmocka_unit_test(test_sag_aware_estimator),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

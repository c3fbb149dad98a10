/* test_catenary.c — the sagging cable (Irvine's elastic catenary, cdpr/catenary.h) and the plant with it,
 * against values computed independently: the straight cable of eq. 3-4 (w -> 0), the rope's shape integrated
 * numerically from its tensions (RK4 of dx/ds, dz/ds), the classical inextensible catenary (by bisection),
 * the parabola's sag w l^2 / 8H, a vertical hanging rod by hand, the rope's potential energy differentiated
 * by finite differences, the cantilever formula for the towers, and Newton's equilibrium of the platform. */
#include <string.h>

#include "cdpr/catenary.h"
#include "cdpr/plant.h"
#include "cdpr/statics.h"
#include "cdpr_test.h"
#include "test_robots.h"

static const double AREA = TEST_PI * 0.006 * 0.006; /* 12 mm rope */

static cdpr_cable_law rope_law(double eta)
{
    cdpr_cable_law law = {130e9 * AREA, eta * AREA, 5.0, 2e5};
    return law;
}

static double rope_weight(double density) { return cdpr_catenary_weight(density, AREA, 9.81); }

static cdpr_catenary_solution solve(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                                    const double rates[3], cdpr_catenary_lin *lin)
{
    cdpr_catenary_solution x;
    int it = cdpr_catenary_solve(law, w, l0, span, rise, rates, NULL, &x, lin);
    if (it < 0) print_error("no convergence: l0 %g span %g rise %g\n", l0, span, rise);
    assert_true(it > 0);
    return x;
}

/* w -> 0 (density 1e-9): the straight cable of eq. 3-4, at rest and moving, taut and near the knee. */
static void test_weightless_limit_is_the_straight_cable(void **state)
{
    (void)state;
    cdpr_cable_law law = rope_law(1e8);
    double w = rope_weight(1e-9);
    const double geo[][2] = {{14.0, 8.0}, {19.5, 0.0}, {10.0, -3.0}, {0.5, 12.0}, {3.0, -0.01}};
    const double stretch[] = {2e-3, 5e-4, 4e-5, 2.5e-5};
    const double rates[][3] = {{0.0, 0.0, 0.0}, {0.03, -0.02, 0.01}};
    for (int g = 0; g < 5; ++g)
        for (int s = 0; s < 4; ++s)
            for (int r = 0; r < 2; ++r) {
                double span = geo[g][0], rise = geo[g][1], C = sqrt(span * span + rise * rise), l0 = C - stretch[s];
                /* the straight cable: stretch C - l0, its rate dC/dt - dl0/dt */
                double Cdot = (span * rates[r][0] + rise * rates[r][1]) / C;
                double f = cdpr_cable_force(&law, l0, C - l0, Cdot - rates[r][2]);
                cdpr_catenary_lin lin;
                cdpr_catenary_solution x = solve(&law, w, l0, span, rise, rates[r], &lin);
                double T = sqrt(x.H * x.H + x.V * x.V);
                assert_rel(T, f, 1e-9);
                assert_near(x.H / T, span / C, 1e-12); /* along the chord */
                assert_near(x.stretch, C - l0, 1e-12 * C);
                assert_near(x.stretch_rate, Cdot - rates[r][2], 1e-9 * fabs(Cdot - rates[r][2]) + 1e-15);
            }
}

/* The rope's shape, integrated by RK4 from its tensions (T(s) = (H, V + w s), strain T(s) dl / (l0 Tm)),
 * ends at the anchor; the horizontal tension seen along the shape (T times dx/dp, p the stretched arc
 * length) is H everywhere; the vertical pull at the anchor is V + w l0, the rope's weight more than at A. */
static void test_shape_closes_and_tensions_balance(void **state)
{
    (void)state;
    cdpr_cable_law law = rope_law(0.0);
    const double cases[][4] = {/* density, span, rise, l0 - chord */
                               {975.0, 14.0, 8.0, -2e-3},  {975.0, 19.8, 0.0, -1e-3},  {975.0, 10.0, -2.0, 0.3},
                               {9750.0, 30.0, 10.0, -5e-3}, {975.0, 14.0, 8.0, 2.0},    {975.0, 2.0, 15.0, 0.5}};
    for (int k = 0; k < 6; ++k) {
        double w = rope_weight(cases[k][0]), span = cases[k][1], rise = cases[k][2];
        double l0 = sqrt(span * span + rise * rise) + cases[k][3];
        cdpr_catenary_lin lin;
        cdpr_catenary_solution x = solve(&law, w, l0, span, rise, NULL, &lin);
        /* mean tension by Simpson, stretch per N */
        int N = 4000;
        double hs = l0 / N, sum = 0.0;
        for (int i = 0; i <= N; ++i) {
            double V = x.V + w * i * hs;
            sum += (i == 0 || i == N ? 1.0 : (i % 2 ? 4.0 : 2.0)) * sqrt(x.H * x.H + V * V);
        }
        double Tm = sum * hs / 3.0 / l0;
        assert_rel(cdpr_cable_force(&law, l0, x.stretch, 0.0), Tm, 1e-9); /* the law: mean tension = f(dl) */
        double px = 0.0, pz = 0.0, eps_per_T = x.stretch / (l0 * Tm);
        for (int i = 0; i < N; ++i) {
            double s3[3] = {i * hs, (i + 0.5) * hs, (i + 1) * hs}, fx[3], fz[3];
            for (int j = 0; j < 3; ++j) {
                double V = x.V + w * s3[j], T = sqrt(x.H * x.H + V * V), e = T * eps_per_T;
                fx[j] = x.H / T * (1.0 + e);
                fz[j] = V / T * (1.0 + e);
            }
            px += hs / 6.0 * (fx[0] + 4.0 * fx[1] + fx[2]);
            pz += hs / 6.0 * (fz[0] + 4.0 * fz[1] + fz[2]);
        }
        assert_near(px, span, 1e-9 * l0);
        assert_near(pz, rise, 1e-9 * l0);
        /* along the shape given by cdpr_catenary_point: horizontal tension T dx/dp = H, and V at B */
        for (int j = 1; j < 10; ++j) {
            double s = l0 * j / 10.0, h = 1e-4 * l0, xa, za, xb, zb;
            cdpr_catenary_point(w, l0, &x, s - h, &xa, &za);
            cdpr_catenary_point(w, l0, &x, s + h, &xb, &zb);
            double dp = sqrt((xb - xa) * (xb - xa) + (zb - za) * (zb - za));
            double V = x.V + w * s, T = sqrt(x.H * x.H + V * V);
            assert_rel(T * (xb - xa) / dp, x.H, 1e-6);
            assert_near(T * (zb - za) / dp, V, 1e-6 * T);
        }
        double xa, za, xb, zb, h = 1e-5 * l0;
        cdpr_catenary_point(w, l0, &x, l0 - h, &xa, &za);
        cdpr_catenary_point(w, l0, &x, l0, &xb, &zb);
        assert_near(xb, span, 1e-9 * l0);
        assert_near(zb, rise, 1e-9 * l0);
        double TB = lin.tension_b, dp = sqrt((xb - xa) * (xb - xa) + (zb - za) * (zb - za));
        double VB_shape = TB * (zb - za) / dp; /* the vertical pull at the anchor, from the end tangent */
        assert_near(VB_shape - x.V, w * l0, 1e-4 * TB);
    }
}

/* The inextensible limit: a level span l with a rope of length L0 hangs with L0 = (2H/w) sinh(w l / 2H)
 * and sags by (H/w)(cosh(w l / 2H) - 1) at mid-span (H from this equation by bisection). Inextensible
 * means every stretch the law gives at these tensions is far below 1e-8 l: E S large, and the law's
 * transition into slack sharp too. The tension-only law carries T at a stretch of about
 * -(ln(eps ln 2 / T) - a) / b below its knee (eps = k / b): with E S = 1e20 and b = 2e5 that is -0.1 mm,
 * so b = 1e12 here (the offset of order 1e-11 m). */
static void test_inextensible_limit(void **state)
{
    (void)state;
    cdpr_cable_law law = {1e20, 0.0, 5.0, 1e12};
    double w = rope_weight(975.0);
    const double l = 20.0, L0s[] = {20.01, 20.5, 25.0, 40.0};
    for (int k = 0; k < 4; ++k) {
        double L0 = L0s[k], lo = 1e-6, hi = 1e9;
        for (int it = 0; it < 200; ++it) { /* L(H) = (2H/w) sinh(w l / 2H) decreases in H */
            double H = sqrt(lo * hi), L = 2.0 * H / w * sinh(w * l / (2.0 * H));
            if (L > L0) lo = H; else hi = H;
        }
        double H = sqrt(lo * hi), sag = H / w * (cosh(w * l / (2.0 * H)) - 1.0);
        cdpr_catenary_solution x = solve(&law, w, L0, l, 0.0, NULL, NULL);
        assert_rel(x.H, H, 1e-8);
        assert_rel(x.V, -0.5 * w * L0, 1e-9); /* symmetric: each end carries half the weight */
        double px, pz;
        cdpr_catenary_point(w, L0, &x, 0.5 * L0, &px, &pz);
        assert_near(px, 0.5 * l, 1e-9 * l);
        assert_rel(-pz, sag, 1e-8);
    }
}

/* The taut rope: the mid-span sag of a level span is the parabola's w' l^2 / (8 H), with w' = w (1 - T / E S)
 * the weight per stretched length (the terms left out are of relative order (sag / l)^2, ~5e-6 here), and
 * the stretched rope exceeds the chord by the sag's w^2 l^3 / (24 H^2). */
static void test_small_sag_parabola(void **state)
{
    (void)state;
    cdpr_cable_law law = rope_law(0.0);
    double w = rope_weight(975.0), l = 18.0;
    const double stretch[] = {1e-3, 2e-3, 4e-3};
    for (int k = 0; k < 3; ++k) {
        cdpr_catenary_solution x = solve(&law, w, l - stretch[k], l, 0.0, NULL, NULL);
        double px, pz;
        cdpr_catenary_point(w, l - stretch[k], &x, 0.5 * (l - stretch[k]), &px, &pz);
        double sag = w * (1.0 - x.H / law.ES) * l * l / (8.0 * x.H);
        assert_true(sag > 0.01 && sag < 0.1);
        assert_rel(-pz, sag, 2e-5);
        /* the stretched length exceeds the chord by the sag's shortening */
        double shortening = w * w * l * l * l / (24.0 * x.H * x.H);
        assert_rel((l - stretch[k]) + x.stretch - l, shortening, 1e-3);
    }
}

/* A vertical rope hanging from its anchor h = 10 m above the platform end: it stretches under the load at
 * A and half its own weight, V_A = E S (h - l0) / l0 - w l0 / 2, H = 0; and a rope hanging below the
 * platform (anchor under it): the platform carries the rope's weight, V_A = -(E S (h - l0) / l0 + w l0 / 2). */
static void test_vertical_rope(void **state)
{
    (void)state;
    cdpr_cable_law law = rope_law(0.0);
    double w = rope_weight(975.0), l0 = 9.999, k = law.ES / l0;
    cdpr_catenary_solution x = solve(&law, w, l0, 0.0, 10.0, NULL, NULL);
    assert_near(x.H, 0.0, 1e-6);
    assert_rel(x.V, k * (10.0 - l0) - 0.5 * w * l0, 1e-12);
    x = solve(&law, w, l0, 0.0, -10.0, NULL, NULL);
    assert_near(x.H, 0.0, 1e-6);
    assert_rel(x.V, -(k * (10.0 - l0) + 0.5 * w * l0), 1e-12);
}

/* Energy: for the linear law (an activation so sharp, 1e9 1/m, that it is 1 at these stretches) the rope's
 * elastic + gravitational energy, U = int T^2 / (2 E S) ds + w int z ds
 * (closed form and Simpson over the shape), is stationary, and its gradient with respect to the platform
 * end is minus the pull on it: -dU/dA = (H, V), checked by central differences. */
static double rope_energy(const cdpr_cable_law *law, double w, double l0, double span, double rise)
{
    cdpr_catenary_solution x = solve(law, w, l0, span, rise, NULL, NULL);
    double VA = x.V, VB = x.V + w * l0;
    double elastic = (x.H * x.H * l0 + l0 * (VA * VA + VA * VB + VB * VB) / 3.0) / (2.0 * law->ES);
    int N = 2000;
    double hs = l0 / N, sum = 0.0;
    for (int i = 0; i <= N; ++i) {
        double px, pz;
        cdpr_catenary_point(w, l0, &x, i * hs, &px, &pz);
        sum += (i == 0 || i == N ? 1.0 : (i % 2 ? 4.0 : 2.0)) * pz;
    }
    return elastic + w * sum * hs / 3.0;
}

static void test_forces_are_the_energy_gradient(void **state)
{
    (void)state;
    cdpr_cable_law law = rope_law(0.0);
    law.act_b = 1e9;
    const double cases[][4] = {{975.0, 14.0, 8.0, -1.5e-3}, {975.0, 19.0, -1.0, -5e-4}, {975.0, 12.0, 3.0, 0.2}};
    for (int k = 0; k < 3; ++k) {
        double w = rope_weight(cases[k][0]), span = cases[k][1], rise = cases[k][2];
        double l0 = sqrt(span * span + rise * rise) + cases[k][3], h = 1e-5;
        cdpr_catenary_solution x = solve(&law, w, l0, span, rise, NULL, NULL);
        /* moving A by +dx shortens the span; moving A up by dz lowers the rise (and the rope's height) */
        double dUdx = (rope_energy(&law, w, l0, span - h, rise) - rope_energy(&law, w, l0, span + h, rise)) / (2.0 * h);
        double Up = rope_energy(&law, w, l0, span, rise - h) + w * l0 * h;
        double Um = rope_energy(&law, w, l0, span, rise + h) - w * l0 * h;
        double dUdz = (Up - Um) / (2.0 * h);
        double T = sqrt(x.H * x.H + x.V * x.V);
        assert_near(-dUdx, x.H, 1e-5 * T);
        assert_near(-dUdz, x.V, 1e-5 * T);
    }
}

/* ---- the plant ---- */

static void square_sag(test_robot *r, double density, int rigid)
{
    test_square_robot(r, rigid);
    for (int i = 0; i < 8; ++i) {
        r->cables[i].sag = CDPR_SAG_IRVINE;
        r->cables[i].density = density;
    }
}

/* Rest lengths 2 mm (upper) and 1 mm (lower) short of the chords at pose p. */
static void rest_lengths_at(const cdpr_model *m, cdpr_pose p, double *l0)
{
    cdpr_mat3 R = cdpr_m3_from_rpy(p.rpy[0], p.rpy[1], p.rpy[2]);
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_vec3 b = cdpr_v3_add(p.p, cdpr_m3_mul_v(R, m->cables[i].def.distal));
        l0[i] = cdpr_v3_norm(cdpr_v3_sub(m->cables[i].proximal, b)) - (i < 4 ? 2e-3 : 1e-3);
    }
}

/* Density 1e-9 reproduces the straight cable through the whole plant (bending towers, a moving platform):
 * tensions, tower deflections, force and moment to 1e-9. */
static void test_plant_weightless_limit(void **state)
{
    (void)state;
    test_robot a, b;
    test_square_robot(&a, 0);
    square_sag(&b, 1e-9, 0);
    cdpr_model *ma = test_build(&a), *mb = test_build(&b);
    cdpr_plant_work *wa = cdpr_plant_work_create(ma), *wb = cdpr_plant_work_create(mb);
    cdpr_pose p = {{0.3, -0.2, 4.0}, {0.0, 0.0, 0.0}};
    double l0[8], l0d[8] = {0.01, -0.02, 0.0, 0.005, 0.0, 0.0, 0.01, -0.01};
    rest_lengths_at(ma, p, l0);
    cdpr_plant_inputs in = {l0, l0d, {0, 0, 0}, {0, 0, 0}};
    double y[CDPR_NY], ya[CDPR_NY], yb[CDPR_NY];
    for (int k = 0; k < 3; ++k) {
        cdpr_pose q = p;
        q.p.z += 1e-4 * k;
        q.rpy[2] = 1e-4 * k;
        cdpr_plant_state_from_pose(ma, q, cdpr_v3(0.05, -0.1, 0.02 * k), cdpr_v3(0.0, 0.01, 0.02), y);
        assert_int_equal(cdpr_plant_rhs(ma, wa, &in, y, ya), 0);
        assert_int_equal(cdpr_plant_rhs(mb, wb, &in, y, yb), 0);
        for (int i = 0; i < 8; ++i) assert_rel(wb->tension[i], wa->tension[i], 1e-9);
        for (int t = 0; t < 4; ++t) {
            assert_rel(cdpr_v3_norm(wb->tower_tip[t]), cdpr_v3_norm(wa->tower_tip[t]), 1e-9);
            assert_true(cdpr_v3_norm(wa->tower_tip[t]) > 1e-3);
        }
        assert_near(cdpr_v3_norm(cdpr_v3_sub(wb->force, wa->force)), 0.0, 1e-9 * cdpr_v3_norm(wa->force));
        assert_near(cdpr_v3_norm(cdpr_v3_sub(wb->moment, wa->moment)), 0.0, 1e-9 * cdpr_v3_norm(wa->force));
        for (int j = 7; j < 13; ++j) assert_near(yb[j], ya[j], 1e-9 * 9.81);
    }
    assert_int_equal(wb->sag_failures, 0);
    cdpr_plant_work_destroy(wa);
    cdpr_plant_work_destroy(wb);
    cdpr_model_destroy(ma);
    cdpr_model_destroy(mb);
}

/* With the rope's weight: each tower carries the catenaries' horizontal tensions H (the platform-end
 * tension times the horizontal part of the end tangent: H is the same at both ends), so its free end
 * deflects by the cantilever formula with those loads; the platform is pulled along the end tangents. */
static void test_plant_towers_carry_the_horizontal_tension(void **state)
{
    (void)state;
    test_robot r;
    square_sag(&r, 975.0, 0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose p = {{0.5, 0.2, 4.0}, {0.0, 0.0, 0.0}};
    double l0[8], y[CDPR_NY];
    rest_lengths_at(m, p, l0);
    cdpr_plant_inputs in = {l0, NULL, {0, 0, 0}, {0, 0, 0}};
    cdpr_plant_state_from_pose(m, p, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
    cdpr_vec3 F = cdpr_v3(0, 0, 0);
    for (int t = 0; t < 4; ++t) {
        const cdpr_tower *tw = &m->towers[t];
        double tipx = 0.0, tipy = 0.0;
        for (int a = 0; a < tw->n_cables; ++a) {
            int i = tw->cables[a];
            cdpr_vec3 tg = w->tangent[i], u = w->unit[i];
            double H = w->tension[i] * sqrt(tg.x * tg.x + tg.y * tg.y);
            double hn = sqrt(u.x * u.x + u.y * u.y);
            double c = cdpr_cantilever_influence(tw->EI, tw->def.height, m->cables[i].def.height);
            tipx -= c * H * u.x / hn;
            tipy -= c * H * u.y / hn;
            /* the end tangent lies in the chord's vertical plane, below the chord (the rope sags) */
            assert_near(tg.x * u.y - tg.y * u.x, 0.0, 1e-12);
            assert_true(tg.z < u.z);
        }
        assert_rel(w->tower_tip[t].x, tipx, 1e-12);
        assert_rel(w->tower_tip[t].y, tipy, 1e-12);
    }
    for (int i = 0; i < 8; ++i) F = cdpr_v3_axpy(F, w->tension[i], w->tangent[i]);
    assert_near(cdpr_v3_norm(cdpr_v3_sub(F, w->force)), 0.0, 1e-9 * cdpr_v3_norm(F));
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* Static equilibrium with sag on: the residual of the net force and moment (recomputed here from the
 * tensions and end tangents) is below 1e-9 of the weight. */
static void test_static_equilibrium_with_sag(void **state)
{
    (void)state;
    test_robot r;
    square_sag(&r, 975.0, 0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose target = {{0.5, -0.3, 4.0}, {0.0, 0.0, 0.0}}, eq;
    double l0[8], res = 1.0, y[CDPR_NY];
    rest_lengths_at(m, target, l0);
    assert_int_equal(cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), target, &eq, &res), CDPR_OK);
    assert_true(res < 1e-9);
    cdpr_plant_inputs in = {l0, NULL, {0, 0, 0}, {0, 0, 0}};
    cdpr_plant_state_from_pose(m, eq, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_work *w2 = cdpr_plant_work_create(m); /* a fresh work: cold starts */
    assert_int_equal(cdpr_plant_forces(m, w2, &in, y), 0);
    double weight = m->mass * 9.81;
    cdpr_vec3 F = cdpr_v3_scale(m->gravity, m->mass), M = cdpr_v3(0, 0, 0);
    for (int i = 0; i < 8; ++i) {
        cdpr_vec3 f = cdpr_v3_scale(w2->tangent[i], w2->tension[i]);
        F = cdpr_v3_add(F, f);
        M = cdpr_v3_add(M, cdpr_v3_cross(w2->arm[i], f));
    }
    assert_true(cdpr_v3_norm(F) < 1e-9 * weight);
    assert_true(cdpr_v3_norm(M) < 1e-9 * weight * 1.0);
    /* the rope's weight lowers the platform against the straight cables' equilibrium */
    test_robot s;
    test_square_robot(&s, 0);
    cdpr_model *ms = test_build(&s);
    cdpr_plant_work *ws = cdpr_plant_work_create(ms);
    cdpr_pose eqs;
    assert_int_equal(cdpr_static_equilibrium(ms, ws, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), target, &eqs, &res), CDPR_OK);
    assert_true(eq.p.z < eqs.p.z);
    cdpr_plant_work_destroy(ws);
    cdpr_model_destroy(ms);
    cdpr_plant_work_destroy(w2);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* Taut to very slack without a failure: one cable of a rigid-tower robot paid out from 1 mm short of its
 * chord to 30 % longer than it, evaluated in order (warm starts) and each cold; the two agree. (Its tension
 * is not monotonic: far into slack the platform end carries half the weight of a rope that grows.) */
static void test_taut_to_slack(void **state)
{
    (void)state;
    test_robot r;
    square_sag(&r, 975.0, 1);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *warm = cdpr_plant_work_create(m);
    cdpr_pose p = {{0.0, 0.0, 4.0}, {0.0, 0.0, 0.0}};
    double l0[8], y[CDPR_NY], base;
    rest_lengths_at(m, p, l0);
    base = l0[5];
    cdpr_plant_inputs in = {l0, NULL, {0, 0, 0}, {0, 0, 0}};
    cdpr_plant_state_from_pose(m, p, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    double prev = 0.0;
    for (int k = 0; k <= 300; ++k) {
        l0[5] = base * (1.0 + 0.001 * k);
        cdpr_plant_forces(m, warm, &in, y);
        cdpr_plant_work *cold = cdpr_plant_work_create(m);
        cdpr_plant_forces(m, cold, &in, y);
        assert_rel(warm->tension[5], cold->tension[5], 1e-9);
        assert_true(warm->tension[5] > 0.0);
        prev = warm->tension[5];
        cdpr_plant_work_destroy(cold);
    }
    assert_int_equal(warm->sag_failures, 0);
    /* 30 % slack: the rope hangs, its tension of the order of its weight */
    assert_true(prev < 2.0 * m->cables[5].weight * l0[5]);
    cdpr_plant_work_destroy(warm);
    cdpr_model_destroy(m);
}

/* The right-hand side with sag depends on the evaluation before it only weakly: the Voigt term's stretch
 * rate comes from the sensitivity of the evaluation's own linearisation, so a state of the moving platform
 * reached from a previous evaluation 1 mm away gives the tensions of the same state evaluated over and over
 * (its fixed point) to 1e-6 relative. Measured 1.4e-7 (1e-7 from 1e-5 m away: what is left does not shrink
 * with the distance, docs/model.md); with the previous evaluation's remembered sensitivity, as before,
 * 8e-2 (9e-4 from 1e-5 m away). */
static void test_plant_sag_rhs_is_a_function_of_the_state(void **state)
{
    (void)state;
    test_robot r;
    square_sag(&r, 975.0, 0);
    cdpr_model *m = test_build(&r);
    cdpr_pose p = {{0.3, -0.2, 4.0}, {0.0, 0.0, 0.0}};
    double l0[8], l0d[8] = {0.01, -0.02, 0.0, 0.005, 0.0, 0.0, 0.01, -0.01};
    rest_lengths_at(m, p, l0);
    cdpr_plant_inputs in = {l0, l0d, {0, 0, 0}, {0, 0, 0}};
    double y[CDPR_NY], y2[CDPR_NY], yd[CDPR_NY], T[8];
    cdpr_plant_state_from_pose(m, p, cdpr_v3(0.3, -0.2, 0.1), cdpr_v3(0.0, 0.01, 0.02), y);
    cdpr_plant_work *fixed = cdpr_plant_work_create(m), *moved = cdpr_plant_work_create(m);
    for (int k = 0; k < 20; ++k) assert_int_equal(cdpr_plant_rhs(m, fixed, &in, y, yd), 0);
    for (int i = 0; i < 8; ++i) T[i] = fixed->tension[i];
    assert_int_equal(cdpr_plant_rhs(m, fixed, &in, y, yd), 0); /* the fixed point: the same again */
    for (int i = 0; i < 8; ++i) assert_rel(fixed->tension[i], T[i], 1e-11);
    for (int k = 0; k < 20; ++k) assert_int_equal(cdpr_plant_rhs(m, moved, &in, y, yd), 0);
    memcpy(y2, y, sizeof y);
    y2[0] += 1e-3;
    y2[2] -= 1e-3;
    assert_int_equal(cdpr_plant_rhs(m, moved, &in, y2, yd), 0);
    assert_int_equal(cdpr_plant_rhs(m, moved, &in, y, yd), 0);
    for (int i = 0; i < 8; ++i) assert_rel(moved->tension[i], T[i], 1e-6);
    assert_int_equal(moved->sag_failures, 0);
    cdpr_plant_work_destroy(fixed);
    cdpr_plant_work_destroy(moved);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_weightless_limit_is_the_straight_cable),
        cmocka_unit_test(test_shape_closes_and_tensions_balance),
        cmocka_unit_test(test_inextensible_limit),
        cmocka_unit_test(test_small_sag_parabola),
        cmocka_unit_test(test_vertical_rope),
        cmocka_unit_test(test_forces_are_the_energy_gradient),
        cmocka_unit_test(test_plant_weightless_limit),
        cmocka_unit_test(test_plant_towers_carry_the_horizontal_tension),
        cmocka_unit_test(test_static_equilibrium_with_sag),
        cmocka_unit_test(test_taut_to_slack),
        cmocka_unit_test(test_plant_sag_rhs_is_a_function_of_the_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_dynamics.c — the equations of motion (eq. 5-6 with gyroscopic terms, eq. 18 damper).
 *
 *  (a) energy: the square test robot without any dissipation (eta = 0, no media damping, rigid towers,
 *      no damper) keeps kinetic + gravity + cable potential energy to 1e-6 of the oscillation's
 *      energy; driven by cdpr_sim (DP45, hold trajectory, displaced initial state, rtol 1e-10 /
 *      atol 1e-12) for 10 s with the paper's cables and for 100 s with 100x softer ones; the cable
 *      potential is the integral of cdpr_cable_force over the stretch (Gauss-Legendre in the test);
 *  (b) a mass on one vertical cable: frequency sqrt(k/m) and damping ratio c / (2 sqrt(k m)), k = ES/l0,
 *      c = eta S / l0, fitted from zero crossings and the logarithmic decrement;
 *  (c) the damper of eq. 18 on a spinning platform: axial angular momentum J w_z + J_d W_d is kept
 *      while the damper spins up to the common rate J w0 / (J + J_d), and the relative angle follows
 *      the analytic damped oscillation;
 *  (d) a torque-free asymmetric body: the world angular momentum R J w stays constant.
 * (b)-(d) integrate cdpr_plant_rhs with the test's own classical RK4 at a fixed step.
 */
#include <stdlib.h>

#include "cdpr/plant.h"
#include "cdpr/sim.h"
#include "cdpr/statics.h"
#include "cdpr/trajectory.h"
#include "cdpr_test.h"
#include "test_robots.h"

/* ---- the test's own integrator: classical RK4 on cdpr_plant_rhs ---- */

static void rk4_step(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, double *y, double h)
{
    double k1[CDPR_NY], k2[CDPR_NY], k3[CDPR_NY], k4[CDPR_NY], t[CDPR_NY];
    assert_int_equal(cdpr_plant_rhs(m, w, in, y, k1), 0);
    for (int i = 0; i < CDPR_NY; ++i) t[i] = y[i] + 0.5 * h * k1[i];
    assert_int_equal(cdpr_plant_rhs(m, w, in, t, k2), 0);
    for (int i = 0; i < CDPR_NY; ++i) t[i] = y[i] + 0.5 * h * k2[i];
    assert_int_equal(cdpr_plant_rhs(m, w, in, t, k3), 0);
    for (int i = 0; i < CDPR_NY; ++i) t[i] = y[i] + h * k3[i];
    assert_int_equal(cdpr_plant_rhs(m, w, in, t, k4), 0);
    for (int i = 0; i < CDPR_NY; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

static cdpr_mat3 state_rotation(const double *y)
{
    return cdpr_q_to_m3(cdpr_q_normalize((cdpr_quat){y[3], y[4], y[5], y[6]}));
}

/* ---- (a) energy ---- */

typedef struct law_ctx {
    const cdpr_cable_law *law;
    double l0;
} law_ctx;

static double static_force(double dl, const void *ctx)
{
    const law_ctx *c = ctx;
    return cdpr_cable_force(c->law, c->l0, dl, 0.0);
}

/* Energy of state y relative to a reference state y0 (same rest lengths): kinetic, gravity and the
 * work stored in each cable between its stretches at y0 and y (rigid towers: stretch = |l_i| - l0). */
static double energy_change(const cdpr_model *m, const double *l0, const double *y0, const double *y)
{
    double dE = cdpr_plant_kinetic_energy(m, y) - cdpr_plant_kinetic_energy(m, y0);
    dE -= m->mass * (m->gravity.x * (y[0] - y0[0]) + m->gravity.y * (y[1] - y0[1]) + m->gravity.z * (y[2] - y0[2]));
    cdpr_mat3 R = state_rotation(y), R0 = state_rotation(y0);
    for (int i = 0; i < m->n_cables; ++i) {
        const cdpr_cable *c = &m->cables[i];
        cdpr_vec3 p = cdpr_v3_add(cdpr_v3(y[0], y[1], y[2]), cdpr_m3_mul_v(R, c->distal_c));
        cdpr_vec3 p0 = cdpr_v3_add(cdpr_v3(y0[0], y0[1], y0[2]), cdpr_m3_mul_v(R0, c->distal_c));
        double dl = cdpr_v3_norm(cdpr_v3_sub(c->proximal, p)) - l0[i];
        double dl0 = cdpr_v3_norm(cdpr_v3_sub(c->proximal, p0)) - l0[i];
        law_ctx ctx = {&c->law, l0[i]};
        dE += test_gauss_legendre(static_force, &ctx, dl0, dl, 4);
    }
    return dE;
}

static cdpr_trajectory *hold_at(cdpr_vec3 center)
{
    cdpr_trajectory_def td = cdpr_default_trajectory_def();
    td.kind = CDPR_TRAJ_HOLD;
    td.center = center;
    cdpr_trajectory *traj = NULL;
    char err[256] = "";
    cdpr_status st = cdpr_trajectory_create(&td, &traj, err, sizeof err);
    if (st != CDPR_OK) print_error("cdpr_trajectory_create: %s\n", err);
    assert_int_equal(st, CDPR_OK);
    return traj;
}

static void print_issue(void *user, const char *path, const char *message)
{
    (void)user;
    print_error("%s: %s\n", path, message);
}

/* One energy run: the square test robot with its cables' E scaled by E_scale, released from the target
 * pose displaced by disp times (0.5, -0.3, 0.8) mm and (0.2, -0.1, 0.3) mrad, for duration s. */
static void energy_run(double E_scale, double disp, double duration)
{
    test_robot r;
    test_square_robot(&r, 1);
    for (int i = 0; i < 8; ++i) {
        r.cables[i].eta = 0.0;
        r.cables[i].E *= E_scale;
    }
    cdpr_model *m = test_build(&r);
    cdpr_trajectory *traj = hold_at(cdpr_v3(0, 0, 4));
    cdpr_sim_def sd = cdpr_default_sim_def();
    sd.duration = duration;
    sd.rtol = 1e-10;
    sd.atol = 1e-12;
    sd.rest_mode = CDPR_REST_PRETENSION;
    sd.pretension_upper = 2000.0;
    sd.pretension_lower = 1000.0;
    sd.sampled_inputs = 0;
    sd.initial_state_given = 1;
    const double pose0[6] = {5e-4, -3e-4, 8e-4, 2e-4, -1e-4, 3e-4};
    for (int k = 0; k < 6; ++k) sd.initial_pose[k] = disp * pose0[k];
    sd.initial_pose[2] += 4.0;
    cdpr_output_def od = cdpr_default_output_def();
    od.rate = 10.0;
    cdpr_sim *sim = NULL;
    assert_int_equal(cdpr_sim_create(m, traj, &sd, &od, &sim, print_issue, NULL), CDPR_OK);
    double l0[8], y0[CDPR_NY];
    cdpr_sim_commanded_rest_lengths(sim, 0.0, l0, NULL);
    memcpy(y0, cdpr_sim_state(sim), sizeof y0);
    /* the oscillation's energy: the initial state above the static equilibrium of these rest lengths */
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose target = {cdpr_v3(0, 0, 4), {0, 0, 0}}, eq;
    double rel;
    assert_int_equal(cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), target, &eq, &rel), CDPR_OK);
    double yeq[CDPR_NY];
    cdpr_plant_state_from_pose(m, eq, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), yeq);
    double E_osc = -energy_change(m, l0, y0, yeq);
    assert_true(E_osc > 0.0);
    int nc = cdpr_sim_columns(sim, NULL);
    double *row = malloc(sizeof(double) * (size_t)nc);
    double worst = 0.0, l0_drift = 0.0, ke_max = 0.0;
    while (cdpr_sim_next_row(sim, row) == CDPR_OK) {
        const double *y = cdpr_sim_state(sim);
        double dE = energy_change(m, l0, y0, y);
        worst = fmax(worst, fabs(dE));
        ke_max = fmax(ke_max, cdpr_plant_kinetic_energy(m, y));
        double l0t[8];
        cdpr_sim_commanded_rest_lengths(sim, row[0], l0t, NULL);
        for (int i = 0; i < 8; ++i) l0_drift = fmax(l0_drift, fabs(l0t[i] - l0[i]));
    }
    cdpr_sim_stats st = cdpr_sim_get_stats(sim);
    print_message("E x %g, energy over %.0f s: oscillation energy %.4g J (peak kinetic %.4g J), worst |dE| = %.3g J = %.3g of it; "
                  "%ld steps, %ld rhs; rest-length drift %.2g m\n",
                  E_scale, st.t, E_osc, ke_max, worst, worst / E_osc, st.steps, st.rhs_evals, l0_drift);
    assert_true(st.t > duration - 1e-6);
    assert_true(ke_max > 0.5 * E_osc); /* it did oscillate */
    assert_true(worst < 1e-6 * E_osc);
    free(row);
    cdpr_plant_work_destroy(w);
    cdpr_sim_destroy(sim);
    cdpr_trajectory_destroy(traj);
    cdpr_model_destroy(m);
}

/* The square test robot itself: its fastest mode is ~15 Hz, so 10 s are ~150 periods (100 s would cost
 * 2 million right-hand sides, too slow for a unit test under sanitizers). */
static void test_energy_conserved_paper(void **state)
{
    (void)state;
    energy_run(1.0, 1.0, 10.0);
}

/* The same geometry with 100 times softer cables (modes ~1.5 Hz): 100 s, ~150 periods, 10x the
 * displacement (stretches of 0.1 m, geometric nonlinearity ten times stronger). */
static void test_energy_conserved_soft_100s(void **state)
{
    (void)state;
    energy_run(0.01, 10.0, 100.0);
}

/* ---- (b) free vertical vibration on one cable ---- */

static void test_vertical_vibration(void **state)
{
    (void)state;
    /* 100 kg under a 5 m cable hung from (0, 0, 10); act_b = 1e9 makes the activation exactly 1 at the
     * working stretch (b dl ~ 3e5), so the law is linear: m x'' = -k x - c x', k = ES / l0, c = eta S / l0 */
    const double mass = 100.0, l0v = 5.0;
    test_robot r;
    test_pendulum_robot(&r, mass, 10.0);
    r.cables[0].act_b = 1e9;
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double S = TEST_PI * 0.006 * 0.006, k = 130e9 * S / l0v, c = 1e8 * S / l0v;
    double w0 = sqrt(k / mass), zeta = c / (2.0 * sqrt(k * mass)), wd = w0 * sqrt(1.0 - zeta * zeta);
    /* equilibrium: k dl = m g, z_eq = 10 - l0 - m g / k */
    double z_eq = 10.0 - l0v - mass * 9.81 / k;
    double l0[1] = {l0v}, y[CDPR_NY];
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    cdpr_pose pose = {cdpr_v3(0, 0, z_eq + 5e-5), {0, 0, 0}};
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    const double h = 2e-5, Td = 2.0 * TEST_PI / wd; /* ~1800 steps per period */
    int n_steps = (int)(10.0 * Td / h);
    double cross[32], peaks[32];
    int nc = 0, np = 0;
    double x_prev = y[2] - z_eq, v_prev = y[9];
    for (int s = 1; s <= n_steps; ++s) {
        rk4_step(m, w, &in, y, h);
        double x = y[2] - z_eq, v = y[9];
        /* zero crossing of x: linear interpolation (x'' ~ 0 there) */
        if ((x_prev < 0.0) != (x < 0.0) && nc < 32) cross[nc++] = h * (s - 1 + x_prev / (x_prev - x));
        /* extremum where v changes sign: with a = (v - v_prev) / h, x* = x_prev - v_prev^2 / (2 a) */
        if ((v_prev < 0.0) != (v < 0.0) && s > 1 && np < 32) {
            double a = (v - v_prev) / h;
            peaks[np++] = fabs(x_prev - v_prev * v_prev / (2.0 * a));
        }
        x_prev = x;
        v_prev = v;
    }
    assert_true(nc >= 19 && np >= 19);
    /* zero crossings are Td / 2 apart; successive same-side peaks shrink by exp(zeta w0 Td) */
    double Td_fit = 2.0 * (cross[nc - 1] - cross[0]) / (nc - 1);
    int nper = (np - 1) / 2;
    double delta = log(peaks[0] / peaks[2 * nper]) / nper;
    double zeta_fit = delta / sqrt(4.0 * TEST_PI * TEST_PI + delta * delta);
    double w0_fit = 2.0 * TEST_PI / Td_fit / sqrt(1.0 - zeta_fit * zeta_fit);
    double e_w = fabs(w0_fit - w0) / w0, e_z = fabs(zeta_fit - zeta) / zeta;
    print_message("vertical vibration: w0 = %.6f rad/s (fit %.6f, error %.2g), zeta = %.6f (fit %.6f, error %.2g)\n", w0,
                  w0_fit, e_w, zeta, zeta_fit, e_z);
    assert_true(e_w < 1e-5);
    assert_true(e_z < 1e-5);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* ---- (c) the torsional damper (eq. 18) ---- */

static void test_damper_spin_up(void **state)
{
    (void)state;
    /* 350 kg platform (J_zz = m r^2 / 2 = 28) hanging at rest on one vertical cable through its axis (the
     * cable carries the weight but no yaw moment); the paper's damper: J_d = 4, m_d = 50, c_d = 3.0728,
     * b_d = 0.6171. The platform spins at w0 = 1 rad/s, the damper starts at rest. */
    const double J = 28.0, Jd = 4.0, cd = 3.0728, bd = 0.6171, w0 = 1.0;
    test_robot r;
    test_pendulum_robot(&r, 350.0, 10.0);
    r.cables[0].act_b = 1e9;
    r.def.damper = cdpr_default_damper_def();
    r.def.damper.enabled = 1;
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double S = TEST_PI * 0.006 * 0.006, l0v = 5.0, k = 130e9 * S / l0v;
    double z_eq = 10.0 - l0v - 400.0 * 9.81 / k; /* platform + damper mass */
    double l0[1] = {l0v}, y[CDPR_NY];
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    cdpr_pose pose = {cdpr_v3(0, 0, z_eq), {0, 0, 0}};
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, w0), y);
    y[CDPR_Y_DAMPER_ANGLE] = 0.0;
    y[CDPR_Y_DAMPER_RATE] = 0.0;
    /* relative angle th = phi_d - phi: J_rel th'' + b_d th' + c_d th = 0, J_rel = J J_d / (J + J_d),
     * th(0) = 0, th'(0) = -w0  =>  th = -(w0 / wd) exp(-zeta wn t) sin(wd t); with H = J w0 conserved,
     * w_z = (H - J_d th') / (J + J_d), W_d = (H + J th') / (J + J_d) */
    double H0 = J * w0, Jr = J * Jd / (J + Jd), wn = sqrt(cd / Jr), zeta = bd / (2.0 * sqrt(cd * Jr));
    double wd = wn * sqrt(1.0 - zeta * zeta), common = H0 / (J + Jd);
    const double h = 4e-3;      /* the stiff vertical cable mode (86 rad/s) is at rest; h w = 0.34 keeps RK4 stable */
    const int n_steps = 50000;  /* 200 s: exp(-zeta wn 200) = 2e-8 */
    double worst_H = 0.0, worst_th = 0.0, worst_rate = 0.0;
    for (int s = 1; s <= n_steps; ++s) {
        rk4_step(m, w, &in, y, h);
        double t = s * h, wz = y[CDPR_Y_OMEGA + 2], Wd = y[CDPR_Y_DAMPER_RATE];
        worst_H = fmax(worst_H, fabs(J * wz + Jd * Wd - H0) / H0);
        double env = exp(-zeta * wn * t), th = -(w0 / wd) * env * sin(wd * t);
        double thd = -(w0 / wd) * env * (wd * cos(wd * t) - zeta * wn * sin(wd * t));
        worst_th = fmax(worst_th, fabs(y[CDPR_Y_DAMPER_ANGLE] - th));
        worst_rate = fmax(worst_rate, fmax(fabs(wz - (H0 - Jd * thd) / (J + Jd)), fabs(Wd - (H0 + J * thd) / (J + Jd))));
    }
    double wz = y[CDPR_Y_OMEGA + 2], Wd = y[CDPR_Y_DAMPER_RATE];
    print_message("damper: |dH|/H = %.2g; vs analytic: angle %.2g rad, rates %.2g rad/s; after 200 s w_z = %.9f, W_d = %.9f "
                  "(common rate %.9f); tilt rates %.2g\n", worst_H, worst_th, worst_rate, wz, Wd, common,
                  hypot(y[CDPR_Y_OMEGA], y[CDPR_Y_OMEGA + 1]));
    assert_true(worst_H < 1e-9);
    assert_true(worst_th < 1e-9);
    assert_true(worst_rate < 1e-9);
    assert_true(fabs(wz - common) < 1e-6 * common && fabs(Wd - common) < 1e-6 * common);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* ---- (d) the gyroscopic term: a torque-free asymmetric body ---- */

static void test_torque_free_body(void **state)
{
    (void)state;
    /* no gravity, the single cable 1 m too long (slack: it pulls exactly nothing); inertia with three
     * different principal moments (20, 35, 50 kg m^2) on axes turned by rpy (0.3, -0.2, 0.5) */
    test_robot r;
    test_pendulum_robot(&r, 350.0, 10.0);
    r.def.gravity = cdpr_v3(0, 0, 0);
    cdpr_mat3 Q = cdpr_m3_from_rpy(0.3, -0.2, 0.5), D = {{20, 0, 0, 0, 35, 0, 0, 0, 50}};
    cdpr_mat3 Jb = cdpr_m3_mul(cdpr_m3_mul(Q, D), cdpr_m3_transpose(Q));
    Jb.m[1] = Jb.m[3] = 0.5 * (Jb.m[1] + Jb.m[3]);
    Jb.m[2] = Jb.m[6] = 0.5 * (Jb.m[2] + Jb.m[6]);
    Jb.m[5] = Jb.m[7] = 0.5 * (Jb.m[5] + Jb.m[7]);
    r.def.platform.inertia = Jb;
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double l0[1] = {11.0}, y[CDPR_NY];
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    cdpr_pose pose = {cdpr_v3(0.2, -0.1, 0.0), {0.1, 0.2, -0.3}};
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0.4, 1.2, -0.3), y);
    cdpr_vec3 L0 = cdpr_m3_mul_v(state_rotation(y), cdpr_m3_mul_v(Jb, cdpr_v3(y[10], y[11], y[12])));
    double E0 = cdpr_plant_kinetic_energy(m, y), worst_L = 0.0, worst_E = 0.0, w_min = 1e9, w_max = 0.0;
    const double h = 1e-3;
    for (int s = 1; s <= 20000; ++s) {
        rk4_step(m, w, &in, y, h);
        cdpr_vec3 om = cdpr_v3(y[10], y[11], y[12]);
        cdpr_vec3 L = cdpr_m3_mul_v(state_rotation(y), cdpr_m3_mul_v(Jb, om));
        worst_L = fmax(worst_L, cdpr_v3_norm(cdpr_v3_sub(L, L0)) / cdpr_v3_norm(L0));
        worst_E = fmax(worst_E, fabs(cdpr_plant_kinetic_energy(m, y) - E0) / E0);
        w_min = fmin(w_min, om.y);
        w_max = fmax(w_max, om.y);
    }
    print_message("torque-free body over 20 s: |L - L0| / |L0| = %.2g, |dE| / E = %.2g; body w_y ranged over [%.3f, %.3f] "
                  "rad/s; slack tension %.2g N\n", worst_L, worst_E, w_min, w_max, w->tension[0]);
    assert_true(w_max - w_min > 0.1); /* the body rate really changes: the gyroscopic term is at work */
    assert_true(worst_L < 1e-8);
    assert_true(worst_E < 1e-8);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_conserved_paper),
        cmocka_unit_test(test_energy_conserved_soft_100s),
        cmocka_unit_test(test_vertical_vibration),
        cmocka_unit_test(test_damper_spin_up),
        cmocka_unit_test(test_torque_free_body),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_loop.c — the assembled system: yaw stiffness against its analytic value, the damper of eq. 18
 * inside the 6-DOF plant against the closed form, and the closed loop of III.C-D on the square test robot. */
#include <stdlib.h>
#include <string.h>

#include "cdpr/damper.h"
#include "cdpr/plant.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr/statics.h"
#include "test_robots.h"

static void print_issue(void *u, const char *path, const char *msg)
{
    (void)u;
    print_message("issue: %s: %s\n", path, msg);
}

/* The square test robot with rigid towers, pre-tensioned at (0, 0, 4): tensions, rest lengths, equilibrium. */
typedef struct held {
    test_robot r;
    cdpr_model *m;
    cdpr_plant_work *w;
    double l0[8];
    cdpr_pose eq;
} held;

static void hold_paper(held *h, int damper)
{
    test_square_robot(&h->r, 1);
    if (damper) {
        h->r.def.damper = cdpr_default_damper_def();
        h->r.def.damper.enabled = 1;
    }
    h->m = test_build(&h->r);
    h->w = cdpr_plant_work_create(h->m);
    cdpr_pose target = {cdpr_v3(0, 0, 4), {0, 0, 0}};
    double Tref[8] = {2000, 2000, 2000, 2000, 1000, 1000, 1000, 1000}, T[8];
    assert_int_equal(cdpr_tension_distribution(h->m, target, Tref, T), 0);
    cdpr_rest_lengths_for_tensions(h->m, target, T, h->l0);
    assert_int_equal(cdpr_static_equilibrium(h->m, h->w, h->l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), target, &h->eq, NULL), CDPR_OK);
}

static void free_held(held *h)
{
    cdpr_plant_work_destroy(h->w);
    cdpr_model_destroy(h->m);
}

/* Yaw stiffness with the other coordinates held, from the cable tensions and geometry by hand:
 * rotating the platform by dpsi about z moves distal anchor d_i by t_i dpsi (t_i = e_z x d_i), so the
 * cable direction turns by du_i = -(I - u u^T) t_i dpsi / L_i and the moment (d_i x T_i u_i)_z changes by
 * T_i ((t_i x u_i) + d_i x du_i)_z dpsi (the tension change multiplies (d_i x u_i)_z = 0 here: every
 * cable is radial in plan at the centre). */
static void test_yaw_stiffness_analytic(void **state)
{
    (void)state;
    held h;
    hold_paper(&h, 0);
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(h.m, h.eq, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {h.l0, NULL, {0, 0, 0}, {0, 0, 0}};
    cdpr_plant_forces(h.m, h.w, &in, y);
    double k_hand = 0.0;
    cdpr_mat3 R = cdpr_m3_from_rpy(h.eq.rpy[0], h.eq.rpy[1], h.eq.rpy[2]);
    for (int i = 0; i < 8; ++i) {
        cdpr_vec3 d = cdpr_m3_mul_v(R, h.m->cables[i].distal_c), u = h.w->unit[i];
        double L = h.w->length[i], T = h.w->tension[i];
        cdpr_vec3 t = cdpr_v3_cross(cdpr_v3(0, 0, 1), d);
        cdpr_vec3 du = cdpr_v3_scale(cdpr_v3_sub(t, cdpr_v3_scale(u, cdpr_v3_dot(u, t))), -1.0 / L);
        k_hand -= T * (cdpr_v3_cross(t, u).z + cdpr_v3_cross(d, du).z);
    }
    double K[36];
    assert_int_equal(cdpr_static_stiffness(h.m, h.w, h.l0, h.eq, K), 0);
    double k_cond = cdpr_condensed_yaw_stiffness(K);
    print_message("yaw stiffness: by hand %.6g, finite differences %.6g, condensed %.6g N*m/rad\n", k_hand, K[35], k_cond);
    assert_true(k_hand > 0.0);
    assert_rel(K[35], k_hand, 1e-5);
    /* by symmetry yaw does not couple to the other coordinates at the centre */
    assert_rel(k_cond, k_hand, 1e-4);
    free_held(&h);
}

/* Steady-state yaw response to a harmonic torque M0 sin(w t) about z, platform + damper in the full
 * 6-DOF plant (RK4), against the closed-form solution of eq. 18 with c = the yaw stiffness. */
static void rk4(const cdpr_model *m, cdpr_plant_work *w, cdpr_plant_inputs *in, double M0, double om, double t, double h, double *y)
{
    double k1[CDPR_NY], k2[CDPR_NY], k3[CDPR_NY], k4[CDPR_NY], yt[CDPR_NY];
    in->moment = cdpr_v3(0, 0, M0 * sin(om * t));
    cdpr_plant_rhs(m, w, in, y, k1);
    for (int i = 0; i < CDPR_NY; ++i) yt[i] = y[i] + 0.5 * h * k1[i];
    in->moment = cdpr_v3(0, 0, M0 * sin(om * (t + 0.5 * h)));
    cdpr_plant_rhs(m, w, in, yt, k2);
    for (int i = 0; i < CDPR_NY; ++i) yt[i] = y[i] + 0.5 * h * k2[i];
    cdpr_plant_rhs(m, w, in, yt, k3);
    for (int i = 0; i < CDPR_NY; ++i) yt[i] = y[i] + h * k3[i];
    in->moment = cdpr_v3(0, 0, M0 * sin(om * (t + h)));
    cdpr_plant_rhs(m, w, in, yt, k4);
    for (int i = 0; i < CDPR_NY; ++i) y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

static void test_damper_harmonic_in_plant(void **state)
{
    (void)state;
    held h;
    hold_paper(&h, 1);
    double K[36];
    cdpr_static_stiffness(h.m, h.w, h.l0, h.eq, K);
    double c = cdpr_condensed_yaw_stiffness(K), J = h.m->inertia.m[8];
    /* a damper tuned near the platform's yaw mode, driven a little below it */
    cdpr_model *m = h.m;
    double wp = sqrt(c / J);
    cdpr_den_hartog dh = cdpr_den_hartog_tuning(J, m->damper.inertia, wp);
    m->damper.stiffness = dh.c_d; /* the test owns this model: tune its damper in place */
    m->damper.damping = dh.b_d;
    double om = 0.9 * wp, M0 = 1.0, dt = 2e-4;
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, h.eq, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {h.l0, NULL, {0, 0, 0}, {0, 0, 0}};
    double period = 2 * TEST_PI / om, t = 0.0, t_fit = 40 * period, t_end = t_fit + 10 * period;
    double ss = 0, sc = 0, n = 0, sd = 0, cd = 0;
    while (t < t_end - 0.5 * dt) {
        rk4(m, h.w, &in, M0, om, t, dt, y);
        t += dt;
        if (t > t_fit) {
            cdpr_pose p = cdpr_plant_pose(m, y);
            double phi = p.rpy[2], phid = phi + y[CDPR_Y_DAMPER_ANGLE];
            ss += phi * sin(om * t);
            sc += phi * cos(om * t);
            sd += phid * sin(om * t);
            cd += phid * cos(om * t);
            n += 1;
        }
    }
    /* phi ~ A sin + B cos over whole periods: A = 2 <phi sin>, B = 2 <phi cos> */
    double A = 2 * ss / n, B = 2 * sc / n, Ad = 2 * sd / n, Bd = 2 * cd / n;
    cdpr_torsion_system sys = {J, 0.0, c, m->damper.inertia, m->damper.damping, m->damper.stiffness};
    cdpr_complex zp, zd;
    assert_int_equal(cdpr_damper_steady_response(&sys, M0, om, &zp, &zd), CDPR_OK);
    /* M0 e^{i w t} -> Im part for a sine drive: phi = Im(z e^{i w t}) = Re(z) sin + Im(z) cos */
    double amp = hypot(A, B), amp_cf = hypot(zp.re, zp.im), ampd = hypot(Ad, Bd), ampd_cf = hypot(zd.re, zd.im);
    print_message("yaw under %.3g N*m at %.4f rad/s (w_p %.4f): platform %.6g rad (closed form %.6g), damper %.6g rad (%.6g)\n",
                  M0, om, wp, amp, amp_cf, ampd, ampd_cf);
    assert_rel(amp, amp_cf, 5e-3);
    assert_rel(ampd, ampd_cf, 5e-3);
    assert_near(A, zp.re, 5e-3 * amp_cf);
    assert_near(B, zp.im, 5e-3 * amp_cf);
    free_held(&h);
}

/* The closed loop on the paper scenario, holding the target: the vertical sag the towers cause
 * (about 11 mm) is estimated from the lower cables and removed by the upper cables. */
static void test_closed_loop_hold_converges(void **state)
{
    (void)state;
    const char *sets[] = {"trajectory.kind=hold", "simulation.duration=30", "wind.enabled=false", "damper.enabled=false",
                          "filter.enabled=false", "sensors.ideal=true", "control.enabled=true"};
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    assert_int_equal(cdpr_scenario_load_string("paper", text, strlen(text), sets, 7, &sc, NULL, NULL), CDPR_OK);
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    assert_int_equal(cdpr_model_create(&sc.robot, &m, err, sizeof err), CDPR_OK);
    assert_int_equal(cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err), CDPR_OK);
    cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
    cdpr_sim *s = NULL;
    assert_int_equal(cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, print_issue, NULL), CDPR_OK);
    const char *const *names;
    int nc = cdpr_sim_columns(s, &names), iez = -1, iest = -1, iroll = -1;
    for (int k = 0; k < nc; ++k) {
        if (!strcmp(names[k], "ez")) iez = k;
        if (!strcmp(names[k], "ez_est")) iest = k;
        if (!strcmp(names[k], "eroll")) iroll = k;
    }
    assert_true(iez >= 0 && iest >= 0 && iroll >= 0);
    double *row = malloc(sizeof(double) * (size_t)nc), ez0 = 0, ez_end = 0, est0 = 0, worst_tail = 0, tmin = 1e9;
    long k = 0;
    while (cdpr_sim_next_row(s, row) == CDPR_OK) {
        if (k == 0) { ez0 = row[iez]; est0 = row[iest]; }
        if (row[0] >= 25.0) worst_tail = fmax(worst_tail, fabs(row[iez]));
        for (int c = 0; c < nc; ++c)
            if (strstr(names[c], "_tension")) tmin = fmin(tmin, row[c]);
        ez_end = row[iez];
        k++;
    }
    print_message("closed-loop hold: ez %.4g mm at t = 0 (estimated %.4g mm), %.4g mm at 30 s, worst %.4g mm after 25 s, "
                  "lowest tension %.1f N\n", 1e3 * ez0, 1e3 * est0, 1e3 * ez_end, 1e3 * worst_tail, tmin);
    assert_true(ez0 < -5e-3);                       /* the towers make it sag */
    assert_near(est0, ez0, 1e-3);                   /* ideal sensors: the estimate sees the sag */
    assert_true(worst_tail < 0.02 * fabs(ez0));     /* and the loop removes it */
    assert_true(tmin > 100.0);                      /* every cable stays taut */
    free(row);
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_yaw_stiffness_analytic),
        cmocka_unit_test(test_damper_harmonic_in_plant),
        cmocka_unit_test(test_closed_loop_hold_converges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_control.c — the PID (against analytic discrete responses), its limits and anti-windup, the
 * winch model, the compensation controller's sign conventions, and a closed loop on a spring-mass
 * platform hanging from four upper cables. */
#include "cdpr_test.h"

#include <string.h>

#include "cdpr/control.h"
#include "cdpr/estimator.h"

/* after the cdpr headers: complex.h defines a macro I (model.h has a field of that name) */
#include <complex.h>
#undef I

static cdpr_pid make_pid(double kp, double ki, double kd, double tf)
{
    cdpr_pid_def d = cdpr_default_pid_def();
    d.kp = kp;
    d.ki = ki;
    d.kd = kd;
    d.d_filter_tau = tf;
    d.antiwindup = CDPR_AW_NONE;
    cdpr_pid p;
    assert_int_equal(cdpr_pid_init(&p, &d), CDPR_OK);
    return p;
}

/* P control of the first-order plant y' = (K u - y) / T, discretised exactly (zero-order hold):
 * y_{k+1} = a y_k + (1 - a) K u_k, a = exp(-h/T). Closed loop: y_k = y_ss (1 - lambda^k),
 * lambda = a - (1 - a) K kp, y_ss = K kp r / (1 + K kp). */
static void test_p_step_analytic(void **state)
{
    (void)state;
    const double h = 1e-3, T = 0.05, K = 2.0, kp = 3.0, r = 0.7;
    double a = exp(-h / T), lambda = a - (1.0 - a) * K * kp, yss = K * kp * r / (1.0 + K * kp);
    cdpr_pid p = make_pid(kp, 0.0, 0.0, 0.0);
    double y = 0.0;
    for (int k = 0; k < 300; ++k) {
        assert_near(y, yss * (1.0 - pow(lambda, k)), 1e-13);
        double u = cdpr_pid_step(&p, r, y);
        assert_near(u, kp * (r - y), 1e-15);
        y = a * y + (1.0 - a) * K * u;
    }
}

/* PI on the same plant: x = (y, I) evolves as x_{k+1} = A x_k + B r with A = [[a - b kp, b],
 * [-ki h, 1]], b = (1 - a) K; fixed point y = r, I = r (1 - a) / b; A^k by Cayley-Hamilton with the
 * (possibly complex) eigenvalues. */
static void check_pi(double kp, double ki)
{
    const double h = 1e-3, T = 0.05, K = 2.0, r = 0.7;
    double a = exp(-h / T), b = (1.0 - a) * K;
    double A[2][2] = {{a - b * kp, b}, {-ki * h, 1.0}};
    double tr = A[0][0] + A[1][1], det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    double complex disc = csqrt((double complex)(tr * tr - 4.0 * det));
    double complex l1 = 0.5 * (tr + disc), l2 = 0.5 * (tr - disc);
    double x0[2] = {0.0 - r, 0.0 - r * (1.0 - a) / b}; /* x_0 - x* */
    cdpr_pid p = make_pid(kp, ki, 0.0, 0.0);
    double y = 0.0;
    for (int k = 0; k < 2000; ++k) {
        double complex p1 = cpow(l1, k), p2 = cpow(l2, k);
        /* A^k = (p1 (A - l2 I) - p2 (A - l1 I)) / (l1 - l2); first row applied to x0 */
        double complex row0 = (p1 * ((A[0][0] - l2) * x0[0] + A[0][1] * x0[1]) -
                               p2 * ((A[0][0] - l1) * x0[0] + A[0][1] * x0[1])) / (l1 - l2);
        assert_near(y, r + creal(row0), 1e-12);
        double u = cdpr_pid_step(&p, r, y);
        y = a * y + b * u;
    }
    assert_near(y, r, 1e-3); /* the integral removes the offset */
}

static void test_pi_step_analytic(void **state)
{
    (void)state;
    check_pi(1.0, 20.0);  /* real eigenvalues */
    check_pi(0.5, 400.0); /* complex pair: an oscillatory step response */
}

/* Derivative on the measurement, first-order filter (backward Euler): for a ramp y_k = s h k the
 * D term is -kd s (1 - q^k), q = Tf / (Tf + h); with Tf = 0 it is the raw difference. */
static void test_derivative_filter(void **state)
{
    (void)state;
    const double h = 1e-3, kd = 0.3, tf = 0.02, s = 2.0, q = tf / (tf + h);
    cdpr_pid p = make_pid(0.0, 0.0, kd, tf);
    for (int k = 0; k < 500; ++k) {
        double u = cdpr_pid_step(&p, 0.0, s * h * k);
        assert_near(u, -kd * s * (1.0 - pow(q, k)), 1e-12);
    }
    cdpr_pid raw = make_pid(0.0, 0.0, kd, 0.0);
    double yprev = 0.0;
    for (int k = 0; k < 50; ++k) {
        double y = sin(0.1 * k);
        double u = cdpr_pid_step(&raw, 0.0, y);
        assert_near(u, k == 0 ? 0.0 : -kd * (y - yprev) / h, 1e-12);
        yprev = y;
    }
    /* a setpoint step does not kick the derivative: only kp * step appears */
    cdpr_pid pd = make_pid(0.7, 0.0, 5.0, 0.01);
    cdpr_pid_step(&pd, 0.0, 0.2);
    double u = cdpr_pid_step(&pd, 1.0, 0.2);
    assert_near(u, 0.7 * (1.0 - 0.2), 1e-15);
}

static void test_limits(void **state)
{
    (void)state;
    cdpr_pid_def d = cdpr_default_pid_def();
    d.kp = 10.0;
    d.out_min = -0.3;
    d.out_max = 0.5;
    d.rate_max = 20.0; /* 0.02 per 1 ms sample */
    cdpr_pid p;
    assert_int_equal(cdpr_pid_init(&p, &d), CDPR_OK);
    double uprev = 0.0;
    int hit_max = 0, hit_min = 0;
    for (int k = 0; k < 400; ++k) {
        double r = (k / 100) % 2 ? -1.0 : 1.0;
        double u = cdpr_pid_step(&p, r, 0.0);
        assert_true(u <= 0.5 && u >= -0.3);
        assert_true(fabs(u - uprev) <= 0.02 + 1e-15);
        hit_max += u == 0.5;
        hit_min += u == -0.3;
        uprev = u;
    }
    assert_true(hit_max > 50 && hit_min > 50);
    /* the ramp is exactly the rate limit: 0.02, 0.04, ... */
    cdpr_pid_reset(&p);
    assert_near(cdpr_pid_step(&p, 1.0, 0.0), 0.02, 1e-15);
    assert_near(cdpr_pid_step(&p, 1.0, 0.0), 0.04, 1e-15);
    assert_true(p.saturated);
    /* bad defs */
    d.out_min = 1.0;
    d.out_max = 0.0;
    assert_int_equal(cdpr_pid_init(&p, &d), CDPR_ERR_INPUT);
    d = cdpr_default_pid_def();
    d.dt = 0.0;
    assert_int_equal(cdpr_pid_init(&p, &d), CDPR_ERR_INPUT);
}

/* PI on y' = (u - y) / T with |u| <= 1 and an unreachable setpoint 2 for 5 s, then 0. Returns the
 * largest |I| seen and the time (s) the output needs to leave saturation after the setpoint drops. */
static void windup_run(cdpr_antiwindup aw, double *imax, double *recover)
{
    const double h = 1e-3, T = 0.1;
    cdpr_pid_def d = cdpr_default_pid_def();
    d.kp = 0.5;
    d.ki = 5.0;
    d.out_min = -1.0;
    d.out_max = 1.0;
    d.antiwindup = aw;
    cdpr_pid p;
    assert_int_equal(cdpr_pid_init(&p, &d), CDPR_OK);
    double y = 0.0, a = exp(-h / T);
    *imax = 0.0;
    *recover = -1.0;
    for (int k = 0; k < 20000; ++k) {
        double r = k < 5000 ? 2.0 : 0.0;
        double u = cdpr_pid_step(&p, r, y);
        *imax = fmax(*imax, fabs(p.integral));
        if (k >= 5000 && *recover < 0.0 && u < 1.0) *recover = (k - 5000) * h;
        y = a * y + (1.0 - a) * u;
    }
}

static void test_antiwindup(void **state)
{
    (void)state;
    double imax, rec;
    windup_run(CDPR_AW_NONE, &imax, &rec);
    assert_true(imax > 20.0); /* ki (r - y) t = 5 * 1 * 5 s = 25 */
    assert_true(rec > 2.0);
    windup_run(CDPR_AW_BACKCALC, &imax, &rec);
    assert_true(imax < 1.5);  /* tracks u_max - kp e */
    assert_true(rec >= 0.0 && rec < 0.01);
    windup_run(CDPR_AW_CLAMP, &imax, &rec);
    assert_true(imax < 1.5);
    assert_true(rec >= 0.0 && rec < 0.01);
}

static void test_hold(void **state)
{
    (void)state;
    cdpr_pid p = make_pid(0.1, 2.0, 0.05, 0.01);
    for (int k = 0; k < 10; ++k) cdpr_pid_step(&p, 1.0, 0.0);
    double i0 = p.integral, u0 = p.u_prev;
    assert_near(cdpr_pid_hold(&p), u0, 0.0);
    assert_near(p.integral, i0, 0.0);
    /* after a hold the measurement may have jumped: no derivative kick */
    double u = cdpr_pid_step(&p, 1.0, 0.5);
    assert_near(p.deriv, 0.0, 0.0); /* without the restart: -kd 0.5 / (Tf + h) = -2.3 */
    assert_near(u, 0.1 * 0.5 + i0, 1e-15);
}

/* ---- winch ---- */

static void test_winch(void **state)
{
    (void)state;
    cdpr_winch_def d = cdpr_default_winch_def();
    cdpr_winch w;
    d.tau = 0.0;
    d.speed_max = 0.0;
    assert_int_equal(cdpr_winch_init(&w, &d, 0.1), CDPR_OK);
    assert_near(cdpr_winch_step(&w, -0.25), -0.25, 0.0); /* ideal */
    /* first-order lag: x_k = c (1 - exp(-k h / tau)) */
    d.tau = 0.05;
    assert_int_equal(cdpr_winch_init(&w, &d, 0.0), CDPR_OK);
    for (int k = 1; k <= 300; ++k) assert_near(cdpr_winch_step(&w, 0.01), 0.01 * (1.0 - exp(-k * 1e-3 / 0.05)), 1e-15);
    /* speed limit: a 1 m step at 0.5 m/s moves 0.5 mm per sample while the lag asks for more */
    d.speed_max = 0.5;
    assert_int_equal(cdpr_winch_init(&w, &d, 0.0), CDPR_OK);
    for (int k = 1; k <= 100; ++k) {
        double x = cdpr_winch_step(&w, 1.0);
        assert_near(x, 0.5e-3 * k, 1e-14);
        assert_near(w.speed, 0.5, 1e-9);
    }
    d.tau = -1.0;
    assert_int_equal(cdpr_winch_init(&w, &d, 0.0), CDPR_ERR_INPUT);
}

/* ---- the compensation controller ---- */

static cdpr_controller make_ctrl(cdpr_controller_def d)
{
    cdpr_controller c;
    char err[128] = "";
    cdpr_status st = cdpr_controller_init(&c, &d, err, sizeof err);
    if (st != CDPR_OK) print_error("controller: %s\n", err);
    assert_int_equal(st, CDPR_OK);
    return c;
}

static cdpr_controller_def eight_cables(void)
{
    cdpr_controller_def d = cdpr_default_controller_def();
    d.n_cables = 8;
    d.n_upper = 4;
    for (int k = 0; k < 4; ++k) d.upper[k] = k;
    return d;
}

static void test_controller_signs(void **state)
{
    (void)state;
    cdpr_controller_def d = eight_cables();
    d.sync.rate_max = d.separate.rate_max = 0.0;
    d.sync.out_min = d.sync.out_max = d.separate.out_min = d.separate.out_max = 0.0;
    cdpr_controller c = make_ctrl(d);
    double dz[8] = {0};
    cdpr_ctrl_input in = {-0.01, dz, 1}; /* 1 cm below target */
    cdpr_ctrl_output o;
    cdpr_controller_step(&c, &in, &o);
    /* lift = kp * 0.01 (the integral enters from the next sample): reel in = negative correction */
    assert_near(o.lift_sync, 0.01 * 0.01, 1e-15);
    for (int k = 0; k < 4; ++k) assert_near(o.correction[k], -1e-4, 1e-15);
    for (int k = 4; k < 8; ++k) assert_near(o.correction[k], 0.0, 0.0);
    cdpr_controller_step(&c, &in, &o);
    assert_near(o.lift_sync, 0.01 * 0.01 + 0.5 * 1e-3 * 0.01, 1e-15);

    /* anchor 0 high, anchor 2 low (a tilt): pay out 0, reel in 2 */
    cdpr_controller_reset(&c);
    in.ez = 0.0;
    dz[0] = 2e-3;
    dz[2] = -2e-3;
    cdpr_controller_step(&c, &in, &o);
    assert_near(o.correction[0], 0.01 * 2e-3, 1e-15);
    assert_near(o.correction[2], -0.01 * 2e-3, 1e-15);
    assert_near(o.correction[1], 0.0, 1e-18);

    /* a common dz_b is the height's business: zero-mean removes it from process (b) */
    cdpr_controller_reset(&c);
    for (int k = 0; k < 4; ++k) dz[k] = 1e-3;
    cdpr_controller_step(&c, &in, &o);
    for (int k = 0; k < 4; ++k) assert_near(o.correction[k], 0.0, 1e-18);
    d.separate_zero_mean = 0;
    c = make_ctrl(d);
    cdpr_controller_step(&c, &in, &o);
    for (int k = 0; k < 4; ++k) assert_near(o.correction[k], 0.01 * 1e-3, 1e-15);

    /* invalid estimate: everything held */
    c = make_ctrl(d);
    in.ez = -0.01;
    for (int k = 0; k < 5; ++k) cdpr_controller_step(&c, &in, &o);
    cdpr_ctrl_output held;
    in.valid = 0;
    in.ez = 5.0;
    cdpr_controller_step(&c, &in, &held);
    assert_true(held.held);
    assert_memory_equal(held.correction, o.correction, sizeof o.correction);
    in.ez = (double)NAN;
    in.valid = 1;
    cdpr_controller_step(&c, &in, &held);
    assert_true(held.held);

    /* process (a) off */
    d.sync_enabled = 0;
    c = make_ctrl(d);
    in.ez = -0.01;
    for (int k = 0; k < 4; ++k) dz[k] = 0.0;
    cdpr_controller_step(&c, &in, &o);
    assert_near(o.lift_sync, 0.0, 0.0);
    for (int k = 0; k < 4; ++k) assert_near(o.correction[k], 0.0, 0.0);
}

static void test_controller_init_errors(void **state)
{
    (void)state;
    cdpr_controller c;
    cdpr_controller_def d = cdpr_default_controller_def();
    char err[128];
    assert_int_equal(cdpr_controller_init(&c, &d, err, sizeof err), CDPR_ERR_INPUT); /* no cables */
    d = eight_cables();
    d.upper[1] = 0;
    assert_int_equal(cdpr_controller_init(&c, &d, err, sizeof err), CDPR_ERR_INPUT);
    d = eight_cables();
    d.sync.kp = (double)NAN;
    assert_int_equal(cdpr_controller_init(&c, &d, err, sizeof err), CDPR_ERR_INPUT);
}

/* A closed loop: a rigid 350 kg platform hanging from four vertical upper cables at (+-0.5, +-0.5)
 * (stiffness 2.5e5 N/m each: vertical stiffness 1e6 N/m, first mode 8.5 Hz, 3 % damping), small
 * roll and pitch, an extra 2 kN load off-centre; winches (default lag and speed) between the
 * controller and the cables; measurements ez = z and dz_b from eq. 16-17. With the default gains
 * the height and the anchor heights converge to the target. */
static void test_closed_loop(void **state)
{
    (void)state;
    const double m = 350.0, J = 21.0, k = 2.5e5, c = 280.0, g = 9.81;
    const double bx[4] = {-0.5, 0.5, 0.5, -0.5}, by[4] = {-0.5, -0.5, 0.5, 0.5};
    const double Fd = -2000.0, dx = 0.1, dy = 0.2; /* load and where it acts */
    cdpr_controller_def cd = cdpr_default_controller_def();
    cd.n_cables = 4;
    cd.n_upper = 4;
    for (int i = 0; i < 4; ++i) cd.upper[i] = i;
    cdpr_controller ctl = make_ctrl(cd);
    cdpr_winch w[4];
    cdpr_winch_def wd = cdpr_default_winch_def();
    for (int i = 0; i < 4; ++i) assert_int_equal(cdpr_winch_init(&w[i], &wd, 0.0), CDPR_OK);
    /* start at rest at the uncontrolled equilibrium */
    double z = Fd / (4.0 * k), phi = dy * Fd / (4.0 * k * 0.25), th = -dx * Fd / (4.0 * k * 0.25);
    double vz = 0, wphi = 0, wth = 0, delta[4] = {0};
    double dz[4], ez0 = z, dzb0 = 0.0, zmax = 0.0, z2 = 0.0;
    const int sub = 10;
    const double h = 1e-3 / sub;
    for (int step = 0; step < 30000; ++step) {
        double rpy[3] = {phi, th, 0.0};
        for (int i = 0; i < 4; ++i) dz[i] = cdpr_distal_height_error(rpy, cdpr_v3(bx[i], by[i], 0.25));
        if (step == 0) dzb0 = fabs(dz[2]);
        cdpr_ctrl_input in = {z, dz, 1};
        cdpr_ctrl_output out;
        cdpr_controller_step(&ctl, &in, &out);
        for (int i = 0; i < 4; ++i) delta[i] = cdpr_winch_step(&w[i], out.correction[i]);
        for (int s = 0; s < sub; ++s) {
            double Fz = Fd - m * g, Mx = dy * Fd, My = -dx * Fd;
            for (int i = 0; i < 4; ++i) {
                double zi = z + by[i] * phi - bx[i] * th, vi = vz + by[i] * wphi - bx[i] * wth;
                double F = m * g / 4.0 + k * (-zi - delta[i]) - c * vi;
                Fz += F;
                Mx += by[i] * F;
                My += -bx[i] * F;
            }
            vz += h * Fz / m;
            wphi += h * Mx / J;
            wth += h * My / J; /* My = sum of F dz_i/dth, dz_i/dth = -x_i */
            z += h * vz;
            phi += h * wphi;
            th += h * wth;
        }
        zmax = fmax(zmax, fabs(z));
        if (step == 1999) z2 = z;
    }
    assert_true(fabs(ez0) > 1.9e-3 && dzb0 > 5e-4); /* there was something to compensate */
    assert_true(zmax <= fabs(ez0) * (1.0 + 1e-9)); /* monotone: never worse than at the start */
    /* integral-dominant: |z| decays like exp(-G0 ki t) = exp(-0.5 t), G0 = 1 here */
    assert_true(z2 / ez0 > 0.30 && z2 / ez0 < 0.45);
    assert_true(fabs(z) < 1e-7);
    double rpy[3] = {phi, th, 0.0};
    for (int i = 0; i < 4; ++i) assert_true(fabs(cdpr_distal_height_error(rpy, cdpr_v3(bx[i], by[i], 0.25))) < 1e-7);
    /* the corrections hold the extra load: all four reel in, the loaded corner most */
    for (int i = 0; i < 4; ++i) assert_true(delta[i] < 0.0);
    assert_near(delta[0] + delta[1] + delta[2] + delta[3], Fd / k, 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p_step_analytic),
        cmocka_unit_test(test_pi_step_analytic),
        cmocka_unit_test(test_derivative_filter),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_antiwindup),
        cmocka_unit_test(test_hold),
        cmocka_unit_test(test_winch),
        cmocka_unit_test(test_controller_signs),
        cmocka_unit_test(test_controller_init_errors),
        cmocka_unit_test(test_closed_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

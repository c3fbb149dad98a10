/* test_damper.c — eq. 18's closed form against a direct RK4 integration, Den Hartog's tuning against
 * textbook numbers and the fixed-point theory, the paper's damper values. */
#include "cdpr_test.h"

#include "cdpr/damper.h"

#define PI 3.14159265358979323846

/* ---- eq. 18 integrated directly, forced by M0 cos(w t) ---- */

typedef struct ode_ctx {
    cdpr_torsion_system s;
    double M0, w;
} ode_ctx;

/* y = (phi, phi', phi_d, phi_d') */
static void rhs(const ode_ctx *c, double t, const double y[4], double dy[4])
{
    const cdpr_torsion_system *s = &c->s;
    double rel = y[0] - y[2], rel_rate = y[1] - y[3];
    dy[0] = y[1];
    dy[1] = (c->M0 * cos(c->w * t) - s->b * y[1] - s->b_d * rel_rate - s->c * y[0] - s->c_d * rel) / s->J;
    dy[2] = y[3];
    dy[3] = (s->b_d * rel_rate + s->c_d * rel) / s->J_d;
}

static void rk4(const ode_ctx *c, double t, double h, double y[4])
{
    double k1[4], k2[4], k3[4], k4[4], tmp[4];
    rhs(c, t, y, k1);
    for (int i = 0; i < 4; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
    rhs(c, t + 0.5 * h, tmp, k2);
    for (int i = 0; i < 4; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
    rhs(c, t + 0.5 * h, tmp, k3);
    for (int i = 0; i < 4; ++i) tmp[i] = y[i] + h * k3[i];
    rhs(c, t + h, tmp, k4);
    for (int i = 0; i < 4; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* Runs from rest for n_settle periods, then fits x(t) = A cos(w t) + B sin(w t) over n_fit whole periods
 * for phi and phi_d; the complex amplitude of Re(z e^{iwt}) is z = A - i B. */
static void simulate(const ode_ctx *c, int n_settle, int n_fit, cdpr_complex *phi, cdpr_complex *phi_d)
{
    const int per = 2000;
    double T = 2.0 * PI / c->w, h = T / per, y[4] = {0, 0, 0, 0};
    long step = 0;
    for (; step < (long)n_settle * per; ++step) rk4(c, (double)step * h, h, y);
    double a0 = 0, b0 = 0, a2 = 0, b2 = 0;
    long n = (long)n_fit * per;
    for (long i = 0; i < n; ++i, ++step) {
        double t = (double)step * h;
        a0 += y[0] * cos(c->w * t);
        b0 += y[0] * sin(c->w * t);
        a2 += y[2] * cos(c->w * t);
        b2 += y[2] * sin(c->w * t);
        rk4(c, t, h, y);
    }
    phi->re = 2.0 * a0 / (double)n;
    phi->im = -2.0 * b0 / (double)n;
    phi_d->re = 2.0 * a2 / (double)n;
    phi_d->im = -2.0 * b2 / (double)n;
}

static cdpr_torsion_system paper_system(void)
{
    /* the paper's damper; c chosen so that omega_p = sqrt(c/J) = 1 rad/s (what c_d implies) */
    cdpr_torsion_system s = {28.0, 0.0, 28.0, 4.0, 0.6171, 3.0728};
    return s;
}

static void check_against_rk4(const cdpr_torsion_system *s, double w)
{
    ode_ctx c = {*s, 2.5, w};
    cdpr_complex p, q, ps, qs;
    assert_int_equal(cdpr_damper_steady_response(s, c.M0, w, &p, &q), CDPR_OK);
    /* the free modes of the paper system decay at 0.036 and 0.052 1/s (roots of the characteristic
     * quartic, computed separately): 600 periods (> 2900 s) leave less than 1e-40 of the transient.
     * The match is in fact ~1e-9 (RK4 with 2000 steps per period); 1e-4 is the brief's bound. */
    simulate(&c, 600, 20, &ps, &qs);
    double np = hypot(p.re, p.im), nq = hypot(q.re, q.im);
    assert_near(ps.re, p.re, 1e-4 * np);
    assert_near(ps.im, p.im, 1e-4 * np);
    assert_near(qs.re, q.re, 1e-4 * nq);
    assert_near(qs.im, q.im, 1e-4 * nq);
}

static void test_closed_form_matches_integration(void **state)
{
    (void)state;
    cdpr_torsion_system s = paper_system();
    check_against_rk4(&s, 0.5);
    check_against_rk4(&s, 0.85);
    check_against_rk4(&s, 1.0);
    check_against_rk4(&s, 1.3);
    s.b = 1.5; /* with the platform's own damping too */
    s.c = 40.0;
    check_against_rk4(&s, 1.1);
}

static void test_static_limit_and_singular(void **state)
{
    (void)state;
    cdpr_torsion_system s = paper_system();
    cdpr_complex p, q;
    /* omega = 0: phi = phi_d = M0 / c (the damper spring carries no moment) */
    assert_int_equal(cdpr_damper_steady_response(&s, 7.0, 0.0, &p, &q), CDPR_OK);
    assert_near(p.re, 7.0 / 28.0, 1e-15);
    assert_near(q.re, 7.0 / 28.0, 1e-15);
    assert_near(p.im, 0.0, 1e-15);
    /* no damper, undamped, forced exactly at sqrt(c/J) = 2: singular */
    cdpr_torsion_system u = {1.0, 0.0, 4.0, 1.0, 0.0, 0.0};
    assert_int_equal(cdpr_damper_steady_response(&u, 1.0, 2.0, &p, &q), CDPR_ERR_RANGE);
    /* the same single-degree-of-freedom system off resonance: M0 / (c - w^2 J) */
    assert_int_equal(cdpr_damper_steady_response(&u, 1.0, 1.0, &p, NULL), CDPR_OK);
    assert_near(p.re, 1.0 / 3.0, 1e-15);
}

static void test_den_hartog_textbook_numbers(void **state)
{
    (void)state;
    /* mu = 0.2: f = 1/1.2 = 5/6, zeta^2 = 0.6 / (8 * 1.728) = 25/576, zeta = 5/24 (hand calculation) */
    cdpr_den_hartog t = cdpr_den_hartog_tuning(10.0, 2.0, 3.0);
    assert_near(t.mass_ratio, 0.2, 1e-15);
    assert_near(t.freq_ratio, 5.0 / 6.0, 1e-15);
    assert_near(t.damping_ratio, 5.0 / 24.0, 1e-15);
    assert_near(t.omega_d, 2.5, 1e-14);
    assert_near(t.c_d, 2.0 * 6.25, 1e-13);            /* J_d omega_d^2 */
    assert_near(t.b_d, 2.0 * (5.0 / 24.0) * 2.0 * 3.0, 1e-14); /* 2 zeta J_d omega_p = 2.5 */
    assert_near(t.peak, sqrt(11.0), 1e-14);
    assert_near(cdpr_damper_damping_ratio(2.0, t.b_d, 3.0), 5.0 / 24.0, 1e-15);
    assert_near(cdpr_yaw_natural_frequency(28.0 * 2.25, 28.0), 1.5, 1e-15);
    assert_near(cdpr_yaw_natural_frequency(-1.0, 28.0), 0.0, 0.0);
}

/* |phi| c / M0 of the tuned system at g = omega / omega_p (omega_p = 1, J = 1, c = 1). */
static double amplification(double mu, double f, double zeta, double g)
{
    cdpr_torsion_system s = {1.0, 0.0, 1.0, mu, 2.0 * zeta * mu, mu * f * f};
    cdpr_complex p;
    assert_int_equal(cdpr_damper_steady_response(&s, 1.0, g, &p, NULL), CDPR_OK);
    return hypot(p.re, p.im);
}

/* Den Hartog's fixed points: roots of g^4 - 2 g^2 (1 + f^2 + mu f^2) / (2 + mu) + 2 f^2 / (2 + mu) = 0. */
static void fixed_points(double mu, double f, double *gP, double *gQ)
{
    double A = (1.0 + f * f + mu * f * f) / (2.0 + mu), B = 2.0 * f * f / (2.0 + mu);
    *gP = sqrt(A - sqrt(A * A - B));
    *gQ = sqrt(A + sqrt(A * A - B));
}

static void test_fixed_points_equal_height(void **state)
{
    (void)state;
    const double mus[] = {0.05, 1.0 / 7.0, 0.2, 0.5};
    for (int i = 0; i < 4; ++i) {
        double mu = mus[i];
        cdpr_den_hartog t = cdpr_den_hartog_tuning(1.0, mu, 1.0);
        double gP, gQ;
        fixed_points(mu, t.freq_ratio, &gP, &gQ);
        /* with f = 1/(1+mu) both points lie at sqrt(1 + 2/mu) whatever the damping */
        const double scale[] = {0.1, 0.5, 1.0, 3.0, 20.0};
        for (int k = 0; k < 5; ++k) {
            double z = scale[k] * t.damping_ratio;
            assert_near(amplification(mu, t.freq_ratio, z, gP), sqrt(1.0 + 2.0 / mu), 1e-9);
            assert_near(amplification(mu, t.freq_ratio, z, gQ), sqrt(1.0 + 2.0 / mu), 1e-9);
        }
    }
}

static void test_optimal_damping_flattens_the_peaks(void **state)
{
    (void)state;
    double mu = 0.2;
    cdpr_den_hartog t = cdpr_den_hartog_tuning(1.0, mu, 1.0);
    double f = t.freq_ratio, gP, gQ;
    fixed_points(mu, f, &gP, &gQ);
    /* Den Hartog: zero slope at P for zeta_P^2 = mu (3 - sqrt(mu/(mu+2))) / (8 (1+mu)^3), at Q with +;
     * his optimum is their mean. Slopes by central differences of the closed form. */
    double r = sqrt(mu / (mu + 2.0)), den = 8.0 * pow(1.0 + mu, 3.0);
    double zP = sqrt(mu * (3.0 - r) / den), zQ = sqrt(mu * (3.0 + r) / den), h = 1e-5;
    double sP = (amplification(mu, f, zP, gP + h) - amplification(mu, f, zP, gP - h)) / (2.0 * h);
    double sQ = (amplification(mu, f, zQ, gQ + h) - amplification(mu, f, zQ, gQ - h)) / (2.0 * h);
    assert_near(sP, 0.0, 1e-6);
    assert_near(sQ, 0.0, 1e-6);
    assert_near(t.damping_ratio * t.damping_ratio, 0.5 * (zP * zP + zQ * zQ), 1e-15);

    /* Sweep: with the optimum the two maxima sit just above the fixed-point height (never below it),
     * here within 0.5 %; zeta referred to the damper's frequency instead (b_d = 2 zeta J_d f omega_p)
     * raises the higher peak by more than 5 %. */
    double peak_opt = 0.0, peak_mixed = 0.0, H = sqrt(1.0 + 2.0 / mu);
    for (int i = 0; i <= 20000; ++i) {
        double g = 0.5 + 1e-4 * i;
        double a = amplification(mu, f, t.damping_ratio, g), b = amplification(mu, f, f * t.damping_ratio, g);
        peak_opt = a > peak_opt ? a : peak_opt;
        peak_mixed = b > peak_mixed ? b : peak_mixed;
    }
    assert_true(peak_opt >= H - 1e-12);
    assert_true(peak_opt <= 1.005 * H);
    assert_true(peak_mixed >= 1.05 * H);
}

static void test_paper_values(void **state)
{
    (void)state;
    /* J = 28, J_d = 4, c_d = 3.0728: omega_p = sqrt(3.0728/4) * 8/7 */
    double wp = cdpr_den_hartog_platform_frequency(28.0, 4.0, 3.0728);
    assert_near(wp, 1.0, 2e-3);
    assert_near(wp, 1.0016802210816196, 1e-14); /* hand (calculator) value */
    cdpr_den_hartog t = cdpr_den_hartog_tuning(28.0, 4.0, wp);
    assert_near(t.c_d, 3.0728, 1e-12); /* round trip */
    /* zeta = sqrt(3 (1/7) / (8 (8/7)^3)) = 0.189443; b_d = 2 zeta 4 omega_p = 1.51809: the paper's
     * b_d = 0.6171 is 0.41 of Den Hartog's optimum */
    assert_near(t.damping_ratio, 0.18944305707784598, 1e-14);
    assert_near(t.b_d, 1.5180909063689172, 1e-12);
    assert_near(cdpr_damper_damping_ratio(4.0, 0.6171, wp), 0.0770, 1e-4);
}

static void test_damper_moment(void **state)
{
    (void)state;
    /* c_d (phi_d - phi) + b_d (phi_d' - phi') = 2 (0.4 - 0.1) + 3 (-0.1 - 0.2) = -0.3 */
    assert_near(cdpr_damper_moment(2.0, 3.0, 0.1, 0.2, 0.4, -0.1), -0.3, 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_form_matches_integration),
        cmocka_unit_test(test_static_limit_and_singular),
        cmocka_unit_test(test_den_hartog_textbook_numbers),
        cmocka_unit_test(test_fixed_points_equal_height),
        cmocka_unit_test(test_optimal_damping_flattens_the_peaks),
        cmocka_unit_test(test_paper_values),
        cmocka_unit_test(test_damper_moment),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_cable.c — the cable law: activation (eq. 3) times the smooth positive part of the Voigt rod
 * (eq. 4), its slope and its inverse. References: hand values, limits of the logistic function, the
 * paper's eq. 3 x eq. 4 written out where the cable is taut, finite differences, round trips; the law
 * never pushes and never decreases with the stretch, at any rate. */
#include <float.h>
#include <stdlib.h>

#include "cdpr/cable.h"
#include "cdpr_test.h"
#include "test_robots.h"

/* The paper's 12 mm Dyneema: ES = 130e9 * pi * 0.006^2, etaS = 1e8 * pi * 0.006^2, a = 5, b = 2e5. */
static cdpr_cable_law paper_law(void)
{
    double S = TEST_PI * 0.006 * 0.006;
    cdpr_cable_law law = {130e9 * S, 1e8 * S, 5.0, 2e5};
    return law;
}

static void test_hand_value(void **state)
{
    (void)state;
    /* ES = 1e6 N, etaS = 1e3 N*s, l0 = 2 m, dl = 1e-4 m, rate = 0.01 m/s: k = 5e5 N/m, eps = k / b = 2.5 N,
     * f_v = (1e6 * 1e-4 + 1e3 * 0.01) / 2 = 55 N; s = 1 / (1 + exp(5 - 2e5 * 1e-4)) = 1 / (1 + e^-15);
     * P = 55 + 2.5 ln(1 + e^-22); f = s P = 54.999983176074886 N (30 digits by mpmath) */
    cdpr_cable_law law = {1e6, 1e3, 5.0, 2e5};
    assert_near(cdpr_cable_force(&law, 2.0, 1e-4, 0.01), 54.999983176074886, 1e-12);
    /* at zero stretch and rate: s(0) eps ln 2 = 0.011597826870190179 N, pulling; with a rate of 1 m/s the
     * damper pulls s(0) * etaS rate / l0 (f_v / eps = 200: P = f_v exactly) */
    assert_near(cdpr_cable_force(&law, 2.0, 0.0, 0.0), 0.011597826870190179, 1e-17);
    assert_near(cdpr_cable_force(&law, 2.0, 0.0, 1.0), 500.0 * 0.0066928509242848554, 1e-13);
}

/* Where the paper's cable is taut (activation 1 and f_v > 36.8 eps) the law is eq. 3 x eq. 4 written
 * out, (E S dl + eta S dl_rate) / l0 / (1 + exp(a - b dl)), to rounding; below, it departs from it by
 * s eps ln(1 + exp(-f_v / eps)) < s eps exp(-f_v / eps), and by less than 1e-6 N above f_v = 20 eps. */
static void test_reduces_to_eq3_eq4_when_taut(void **state)
{
    (void)state;
    cdpr_cable_law law = paper_law();
    const double l0 = 13.7, k = law.ES / l0, eps = k / law.act_b;
    double worst_taut = 0.0, worst_tail = 0.0;
    int n_taut = 0;
    for (int i = 0; i <= 400; ++i) {
        double dl = 1e-7 * i * i / 4.0; /* 0 .. 4 mm, dense near 0 */
        for (int j = -20; j <= 20; ++j) {
            double rate = 0.05 * j / 20.0;
            double fv = (law.ES * dl + law.etaS * rate) / l0;
            double paper = fv / (1.0 + exp(law.act_a - law.act_b * dl));
            double f = cdpr_cable_force(&law, l0, dl, rate);
            if (law.act_a - law.act_b * dl < -36.8 && fv > 36.8 * eps) {
                ++n_taut;
                worst_taut = fmax(worst_taut, fabs(f - paper) / paper);
            } else if (fv > 20.0 * eps) {
                worst_tail = fmax(worst_tail, fabs(f - paper));
            }
        }
    }
    print_message("paper cable (eps = %.3f N): taut points %d, worst |f - eq.3 x eq.4| / f = %.3g; with f_v > 20 eps "
                  "elsewhere, worst |f - eq.3 x eq.4| = %.3g N\n", eps, n_taut, worst_taut, worst_tail);
    assert_true(n_taut > 1000);
    assert_true(worst_taut <= 4.0 * DBL_EPSILON);
    assert_true(worst_tail < 1e-6 * 20.0 * eps);
}

/* The cable never pushes, and its force never falls as the stretch grows, at any stretch rate: the
 * two properties that make the tower equation's root unique (docs/model.md). A fast release (f_v of
 * eq. 4 far below zero while the stretch is still positive) carries a small positive force. */
static void test_never_pushes_and_monotone(void **state)
{
    (void)state;
    cdpr_cable_law law = paper_law();
    const double l0 = 13.7, k = law.ES / l0;
    double fmin = HUGE_VAL, slope_min = HUGE_VAL;
    int decreasing = 0;
    for (int j = -40; j <= 40; ++j) {
        double rate = j == 0 ? 0.0 : copysign(pow(10.0, abs(j) / 8.0 - 4.0), (double)j); /* +-1e-4 .. +-10 m/s */
        double prev = -1.0;
        for (int i = -600; i <= 600; ++i) {
            double dl = 1e-6 * i;
            double slope, f = cdpr_cable_force_and_slope(&law, l0, dl, rate, &slope);
            assert_true(isfinite(f) && isfinite(slope));
            fmin = fmin < f ? fmin : f;
            slope_min = slope_min < slope ? slope_min : slope;
            if (f < prev) ++decreasing;
            prev = f;
        }
    }
    /* the example: 0.1 mm of stretch released at 1 m/s, f_v = k 1e-4 - c 1 = -718 N */
    double fv = k * 1e-4 - law.etaS / l0 * 1.0, f = cdpr_cable_force(&law, l0, 1e-4, -1.0);
    print_message("min force %.3g N, min slope %.3g N/m, decreasing steps %d; released at 1 m/s: f_v = %.1f N, f = %.3g N\n",
                  fmin, slope_min, decreasing, fv, f);
    assert_true(fmin >= 0.0);
    assert_true(slope_min >= 0.0);
    assert_int_equal(decreasing, 0);
    assert_true(fv < -700.0 && f > 0.0 && f < 1e-3);
}

static void test_activation_limits(void **state)
{
    (void)state;
    const double a = 5.0, b = 2e5;
    /* s(0) = 1 / (1 + e^5) */
    assert_near(cdpr_activation(a, b, 0.0), 0.0066928509242848554, 1e-17);
    /* half activation at dl = a / b */
    assert_near(cdpr_activation(a, b, a / b), 0.5, 1e-15);
    /* logistic symmetry s(a/b + d) + s(a/b - d) = 1 */
    for (int k = 1; k <= 10; ++k) {
        double d = 3e-6 * k;
        /* each term is rounded once: the sum may be 1 ulp (2.2e-16) off */
        assert_near(cdpr_activation(a, b, a / b + d) + cdpr_activation(a, b, a / b - d), 1.0, 2.5e-16);
    }
    /* eq. 3's limits: a taut cable is fully active, a compressed one carries nothing; no overflow */
    const double big[] = {1e-3, 1.0, 1e10, 1e300, (double)INFINITY};
    for (int k = 0; k < 5; ++k) {
        assert_near(cdpr_activation(a, b, big[k]), 1.0, 0.0);
        double s = cdpr_activation(a, b, -big[k]);
        assert_true(s >= 0.0 && s < 1e-80);
    }
    /* monotonic increasing through the knee */
    double prev = -1.0;
    for (int k = -200; k <= 200; ++k) {
        double s = cdpr_activation(a, b, a / b + 1e-7 * k);
        assert_true(s > prev);
        prev = s;
    }
}

static void test_slack_cable_carries_nothing(void **state)
{
    (void)state;
    cdpr_cable_law law = paper_law();
    /* -1 mm of stretch on a 10 m cable: s = 1 / (1 + e^205) ~ 1e-89 */
    const double rates[] = {0.0, 1.0, -1.0, 10.0};
    double worst = 0.0;
    for (int k = 0; k < 4; ++k) {
        double f = cdpr_cable_force(&law, 10.0, -1e-3, rates[k]);
        if (fabs(f) > worst) worst = fabs(f);
        assert_true(isfinite(f) && f >= 0.0);
    }
    print_message("slack cable (-1 mm): largest |f| = %.3g N\n", worst);
    assert_true(worst < 1e-3);
    /* and its slope vanishes too */
    assert_true(fabs(cdpr_cable_force_slope(&law, 10.0, -1e-3, 0.0)) < 1e-3);
    /* at rest a slack cable carries at most f(0, 0) = s(0) eps ln 2 (eps = ES / (l0 b)), the law being
     * increasing: 25 mN for the paper's 12 mm rope on 10 m */
    double bound = 1.0 / (1.0 + exp(law.act_a)) * law.ES / (10.0 * law.act_b) * log(2.0);
    for (int i = 0; i <= 100; ++i) assert_true(cdpr_cable_force(&law, 10.0, -1e-6 * i, 0.0) <= bound * (1 + 1e-15));
    assert_near(cdpr_cable_force(&law, 10.0, 0.0, 0.0), bound, 1e-15 * bound);
}

static void test_slope_finite_difference(void **state)
{
    (void)state;
    cdpr_cable_law law = paper_law();
    const double dls[] = {-2e-5, 0.0, 1e-5, 2.5e-5, 4e-5, 1e-4, 1e-3, 1e-2};
    const double rates[] = {0.0, 0.05, -0.02, -1.0, -0.1, 1.0};
    const double l0 = 12.0, h = 1e-9;
    double worst = 0.0;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 6; ++j) {
            double fd = (cdpr_cable_force(&law, l0, dls[i] + h, rates[j]) - cdpr_cable_force(&law, l0, dls[i] - h, rates[j])) /
                        (2 * h);
            double k = cdpr_cable_force_slope(&law, l0, dls[i], rates[j]);
            double rel = fabs(k - fd) / fmax(fabs(fd), 1e-3 * law.ES / l0);
            if (rel > worst) worst = rel;
        }
    print_message("slope vs central difference: worst relative error %.3g\n", worst);
    assert_true(worst < 1e-6);
}

static void test_inverse_round_trips(void **state)
{
    (void)state;
    cdpr_cable_law law = paper_law();
    const double forces[] = {0.01, 0.5, 10.0, 300.0, 1393.0, 2e4, 3e5};
    const double L = 17.447314736113842, ulp_L = L * DBL_EPSILON;
    double worst_s = 0.0, worst_r = 0.0, worst_d = 0.0, worst_lin = 0.0;
    for (int k = 0; k < 7; ++k) {
        double f = forces[k];
        /* stretch for a force, then the force at that stretch */
        double dl = cdpr_cable_stretch_for_force(&law, 13.7, f);
        double back = cdpr_cable_force(&law, 13.7, dl, 0.0);
        worst_s = fmax(worst_s, fabs(back - f) / f);
        assert_true(fabs(back - f) <= 1e-12 * f);
        /* rest length for a force at length L, then the force at stretch L - l0. The stretch L - l0 is
         * a difference of two numbers near 17.4 m, so it is known only to ~1 ulp of L (3.6e-15 m):
         * the round trip is asked to be exact to 1e-12 plus what the last bit of l0 can change */
        double l0 = cdpr_cable_rest_length_for_force(&law, L, f);
        double back2 = cdpr_cable_force(&law, l0, L - l0, 0.0);
        double slope = cdpr_cable_force_slope(&law, l0, L - l0, 0.0);
        worst_r = fmax(worst_r, fabs(back2 - f) / f);
        assert_true(fabs(back2 - f) <= 1e-12 * f + 2.0 * slope * ulp_L);
        double dl2 = cdpr_cable_stretch_for_force(&law, l0, f);
        worst_d = fmax(worst_d, fabs((L - l0) - dl2) / ulp_L);
        assert_true(fabs((L - l0) - dl2) <= 1e-12 * dl2 + 2.0 * ulp_L);
        /* well above the knee the activation is 1 in double precision and the law is linear:
         * f = ES (L - l0) / l0  =>  l0 = L ES / (ES + f) */
        if (f >= 300.0) worst_lin = fmax(worst_lin, fabs(l0 - L * law.ES / (law.ES + f)) / L);
    }
    print_message("stretch_for_force force round trip %.3g (relative); rest_length_for_force: force round trip %.3g "
                  "(relative), stretch %.3g ulp(L); linear-law l0 %.3g (relative)\n", worst_s, worst_r, worst_d, worst_lin);
    assert_true(worst_lin < 1e-15);
}

/* A cable with no elastic stiffness left (E S underflowed to 0, e.g. E = 4.9e-324 from a key walk): the
 * positive part is its limit max(0, f_v), finite, and no finite static stretch carries a tension. */
static void test_no_stiffness_is_finite(void **state)
{
    (void)state;
    cdpr_cable_law law = {0.0, 1e4, 5.0, 2e5};
    double l0 = 10.0, c = 1e4 / l0, s = cdpr_activation(5.0, 2e5, 1e-3);
    double up = cdpr_cable_force(&law, l0, 1e-3, 0.1), down = cdpr_cable_force(&law, l0, 1e-3, -0.1);
    double slope = cdpr_cable_force_slope(&law, l0, 1e-3, 0.1);
    /* f = s max(0, c rate); df/d(dl) = b s (1 - s) P with k = 0 */
    assert_true(fabs(up - s * c * 0.1) <= 1e-15 * up);
    assert_true(down == 0.0);
    assert_true(fabs(slope - 2e5 * s * (1.0 - s) * c * 0.1) <= 1e-12 * slope);
    assert_true(cdpr_cable_stretch_for_force(&law, l0, 100.0) == HUGE_VAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_value),
        cmocka_unit_test(test_reduces_to_eq3_eq4_when_taut),
        cmocka_unit_test(test_never_pushes_and_monotone),
        cmocka_unit_test(test_activation_limits),
        cmocka_unit_test(test_slack_cable_carries_nothing),
        cmocka_unit_test(test_slope_finite_difference),
        cmocka_unit_test(test_inverse_round_trips),
        cmocka_unit_test(test_no_stiffness_is_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_filter.c — Butterworth low-pass and the two-channel block: measured sinusoid gain and phase
 * against the analytic digital response, the continuous prototype, DC gain, reset, validation. */
#include "cdpr_test.h"

#include <string.h>

#include "cdpr/filter.h"

#define PI 3.14159265358979323846

static double wrap(double a)
{
    while (a > PI) a -= 2.0 * PI;
    while (a <= -PI) a += 2.0 * PI;
    return a;
}

/* Feeds sin(2 pi f n / fs) to a filter stepped by step(ctx, x), waits n_settle samples, then fits
 * y = A sin + B cos over n_fit samples by least squares (2x2 normal equations): gain = |A + iB|,
 * phase = atan2(B, A) (y = gain sin(w n + phase)). */
typedef double (*step_fn)(void *ctx, double x);

static void measure(step_fn step, void *ctx, double fs, double f, int n_settle, int n_fit, double *gain,
                    double *phase)
{
    double w = 2.0 * PI * f / fs;
    for (int n = 0; n < n_settle; ++n) step(ctx, sin(w * n));
    double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
    for (int n = n_settle; n < n_settle + n_fit; ++n) {
        double s = sin(w * n), c = cos(w * n), y = step(ctx, s);
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += y * s;
        yc += y * c;
    }
    double det = ss * cc - sc * sc;
    double A = (ys * cc - yc * sc) / det, B = (yc * ss - ys * sc) / det;
    *gain = hypot(A, B);
    *phase = atan2(B, A);
}

static double step_lowpass(void *ctx, double x) { return cdpr_lowpass_step(ctx, x); }
static double step_block(void *ctx, double x) { return cdpr_filter_step(ctx, x); }

static void test_sinusoids_match_digital_response(void **state)
{
    (void)state;
    const int orders[] = {1, 2, 3, 4, 5, 8};
    const double freqs[] = {0.5, 2.0, 5.0, 8.0, 15.0, 30.0, 45.0};
    const double fs = 100.0, fc = 5.0;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 7; ++j) {
            cdpr_lowpass lp;
            assert_int_equal(cdpr_lowpass_init(&lp, orders[i], fc, fs), CDPR_OK);
            double g, ph;
            /* slowest pole decays like exp(-2 pi 5 sin(pi/16) t) = exp(-6.1 t): 20 s settle -> 1e-53 */
            measure(step_lowpass, &lp, fs, freqs[j], 2000, 3000, &g, &ph);
            cdpr_freq_response h = cdpr_lowpass_response(&lp, freqs[j]);
            assert_near(g, h.mag, 1e-9 * h.mag + 1e-13);
            if (h.mag > 1e-6) assert_near(wrap(ph - h.phase), 0.0, 1e-8);
        }
    }
}

static void test_cutoff_is_exact_and_phase_unwrapped(void **state)
{
    (void)state;
    for (int n = 1; n <= CDPR_LOWPASS_MAX_ORDER; ++n) {
        cdpr_lowpass lp;
        assert_int_equal(cdpr_lowpass_init(&lp, n, 7.0, 50.0), CDPR_OK);
        /* pre-warping puts the -3 dB point exactly at f_c, and the phase there is -n pi / 4
         * (the analog Butterworth's at its cut-off) */
        cdpr_freq_response h = cdpr_lowpass_response(&lp, 7.0);
        assert_near(h.mag, sqrt(0.5), 1e-13);
        assert_near(h.phase, -n * PI / 4.0, 1e-12);
        assert_near(cdpr_lowpass_response(&lp, 0.0).mag, 1.0, 1e-14);
        /* near Nyquist the unwrapped phase approaches -n pi / 2 */
        assert_near(cdpr_lowpass_response(&lp, 24.999).phase, -n * PI / 2.0, 1e-2);
        /* and decreases monotonically (no 2 pi jumps) */
        double prev = 0.0;
        for (int k = 1; k < 2500; ++k) {
            double p = cdpr_lowpass_response(&lp, 0.01 * k).phase;
            assert_true(p < prev);
            prev = p;
        }
    }
}

static void test_against_continuous_butterworth(void **state)
{
    (void)state;
    /* The bilinear map s = 2 fs (1 - z^-1)/(1 + z^-1) sends the digital frequency f to the analog
     * frequency (fs/pi) tan(pi f/fs), so with the pre-warped cut-off the digital filter at f equals the
     * prototype at f_w = f_c tan(pi f/fs) / tan(pi f_c/fs) exactly (tight check), and differs from the
     * prototype at f by the relative frequency error d = f_w/f - 1 ~ (pi^2/3)((f/fs)^2 - (f_c/fs)^2).
     * With x = (f/f_c)^(2n), |r dH/dr| = n x / (1+x)^(3/2) <= 0.385 n, hence the loose bound
     * |H_d(f)| - |H_a(f)| <= 0.385 n |d| / (1 - |d|). */
    const double fs = 1000.0, fc = 10.0;
    for (int n = 1; n <= 8; ++n) {
        cdpr_lowpass lp;
        assert_int_equal(cdpr_lowpass_init(&lp, n, fc, fs), CDPR_OK);
        for (double f = 0.5; f <= 50.0; f += 0.5) {
            cdpr_freq_response hd = cdpr_lowpass_response(&lp, f);
            double fw = fc * tan(PI * f / fs) / tan(PI * fc / fs);
            cdpr_freq_response hw = cdpr_butterworth_analog_response(n, fc, fw);
            assert_near(hd.mag, hw.mag, 1e-12);
            assert_near(hd.phase, hw.phase, 1e-11);
            cdpr_freq_response ha = cdpr_butterworth_analog_response(n, fc, f);
            /* the prototype's magnitude, written out */
            assert_near(ha.mag, 1.0 / sqrt(1.0 + pow(f / fc, 2.0 * n)), 1e-14);
            double d = fabs(fw / f - 1.0);
            assert_true(d < 0.01); /* f/fs <= 0.05 keeps the warp small */
            /* + the rounding floor of the tight check above (d = 0 at f = f_c) */
            assert_near(hd.mag, ha.mag, 0.385 * n * d / (1.0 - d) + 1e-12);
        }
    }
    /* first-order prototype phase, written out: -atan(f/fc) */
    assert_near(cdpr_butterworth_analog_response(1, 2.0, 3.0).phase, -atan(1.5), 1e-15);
    /* second-order prototype at f = fc: 1 / (j sqrt 2): phase -pi/2 */
    assert_near(cdpr_butterworth_analog_response(2, 2.0, 2.0).phase, -PI / 2.0, 1e-15);
}

static cdpr_filter_def block_def(void)
{
    cdpr_filter_def d = cdpr_filter_default_def();
    d.enabled = 1;
    d.ch[0].order = 2;
    d.ch[0].cutoff_hz = 1.0;
    d.ch[1].order = 5;
    d.ch[1].cutoff_hz = 6.0;
    d.weight[0] = 0.3;
    d.weight[1] = 0.9;
    return d;
}

static void test_block_dc_gain_and_response(void **state)
{
    (void)state;
    cdpr_filter_def d = block_def();
    cdpr_filter f;
    char err[128];
    assert_int_equal(cdpr_filter_init(&f, &d, 50.0, err, sizeof err), CDPR_OK);
    /* a step of 2 from rest settles at (w1 + w2) 2 = 2.4 */
    double y = 0.0;
    for (int n = 0; n < 2000; ++n) y = cdpr_filter_step(&f, 2.0);
    assert_near(y, 2.4, 1e-12);
    assert_near(cdpr_filter_response(&f, 0.0).mag, 1.2, 1e-14);
    assert_near(cdpr_filter_analog_response(&d, 0.0).mag, 1.2, 1e-14);
    /* sinusoids through the block against w1 H1 + w2 H2 */
    const double freqs[] = {0.3, 1.0, 2.5, 6.0, 12.0};
    for (int j = 0; j < 5; ++j) {
        cdpr_filter_reset(&f, 0.0);
        double g, ph;
        measure(step_block, &f, 50.0, freqs[j], 2000, 3000, &g, &ph);
        cdpr_lowpass l0, l1;
        cdpr_lowpass_init(&l0, 2, 1.0, 50.0);
        cdpr_lowpass_init(&l1, 5, 6.0, 50.0);
        cdpr_freq_response h0 = cdpr_lowpass_response(&l0, freqs[j]), h1 = cdpr_lowpass_response(&l1, freqs[j]);
        double re = 0.3 * h0.re + 0.9 * h1.re, im = 0.3 * h0.im + 0.9 * h1.im;
        cdpr_freq_response h = cdpr_filter_response(&f, freqs[j]);
        assert_near(h.mag, hypot(re, im), 1e-14);
        assert_near(g, h.mag, 1e-9 * h.mag);
        assert_near(wrap(ph - h.phase), 0.0, 1e-8);
    }
}

static void test_reset_is_steady(void **state)
{
    (void)state;
    cdpr_filter_def d = block_def();
    cdpr_filter f;
    assert_int_equal(cdpr_filter_init(&f, &d, 200.0, NULL, 0), CDPR_OK);
    cdpr_filter_reset(&f, -3.5);
    for (int n = 0; n < 500; ++n) assert_near(cdpr_filter_step(&f, -3.5), 1.2 * -3.5, 1e-12);
    for (int order = 1; order <= 8; ++order) {
        cdpr_lowpass lp;
        cdpr_lowpass_init(&lp, order, 0.01, 1000.0); /* very narrow: a reset matters most here */
        cdpr_lowpass_reset(&lp, 7.0);
        for (int n = 0; n < 100; ++n) assert_near(cdpr_lowpass_step(&lp, 7.0), 7.0, 1e-11);
    }
}

static void test_disabled_and_validation(void **state)
{
    (void)state;
    cdpr_filter_def d = cdpr_filter_default_def();
    cdpr_filter f;
    char err[160];
    assert_int_equal(d.enabled, 0);
    assert_int_equal(cdpr_filter_init(&f, &d, 10.0, err, sizeof err), CDPR_OK);
    assert_near(cdpr_filter_step(&f, 4.25), 4.25, 0.0); /* pass-through */
    assert_near(cdpr_filter_response(&f, 1.0).mag, 1.0, 0.0);

    d = block_def();
    d.ch[1].cutoff_hz = 25.0; /* Nyquist at 50 Hz sampling */
    assert_int_equal(cdpr_filter_init(&f, &d, 50.0, err, sizeof err), CDPR_ERR_INPUT);
    assert_non_null(strstr(err, "channel2.cutoff"));
    d = block_def();
    d.ch[0].order = 9;
    assert_int_equal(cdpr_filter_validate(&d, 50.0, err, sizeof err), CDPR_ERR_INPUT);
    assert_non_null(strstr(err, "channel1.order"));
    d = block_def();
    d.weight[1] = (double)NAN;
    assert_int_equal(cdpr_filter_validate(&d, 50.0, err, sizeof err), CDPR_ERR_INPUT);
    assert_non_null(strstr(err, "weights[2]"));
    assert_int_equal(cdpr_filter_validate(&d, 0.0, err, sizeof err), CDPR_ERR_INPUT);
    cdpr_lowpass lp;
    assert_int_equal(cdpr_lowpass_init(&lp, 0, 1.0, 10.0), CDPR_ERR_INPUT);
    assert_int_equal(cdpr_lowpass_init(&lp, 2, 5.0, 10.0), CDPR_ERR_INPUT);
    assert_int_equal(cdpr_lowpass_init(&lp, 2, -1.0, 10.0), CDPR_ERR_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sinusoids_match_digital_response),
        cmocka_unit_test(test_cutoff_is_exact_and_phase_unwrapped),
        cmocka_unit_test(test_against_continuous_butterworth),
        cmocka_unit_test(test_block_dc_gain_and_response),
        cmocka_unit_test(test_reset_is_steady),
        cmocka_unit_test(test_disabled_and_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

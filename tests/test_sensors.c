/* test_sensors.c — load cells, levels and attitude sensor: noise statistics with a seed,
 * reproducibility, bias, calibration offsets, drift, quantisation, clipping, sample-and-hold. */
#include "cdpr_test.h"

#include <string.h>

#include "cdpr/sensors.h"

#define DEG (3.14159265358979323846 / 180.0)

typedef struct truth_buf {
    double tension[CDPR_SENSORS_MAX_CABLES], rise[CDPR_SENSORS_MAX_CABLES];
    cdpr_sensor_truth t;
} truth_buf;

static void fill_truth(truth_buf *b, int n, double f, double a, double roll, double pitch, double yaw)
{
    for (int i = 0; i < n; ++i) {
        b->tension[i] = f + 10.0 * i;
        b->rise[i] = a + 1e-4 * i;
    }
    b->t.tension = b->tension;
    b->t.rise = b->rise;
    b->t.rpy[0] = roll;
    b->t.rpy[1] = pitch;
    b->t.rpy[2] = yaw;
}

static cdpr_sensors_def quiet_def(int n)
{
    cdpr_sensors_def d = cdpr_default_sensors_def();
    d.n_cables = n;
    d.force.resolution = d.level.resolution = d.imu.resolution = 0.0;
    d.force.range = d.level.range = 0.0;
    return d;
}

static void test_defaults(void **state)
{
    (void)state;
    cdpr_sensors_def d = cdpr_default_sensors_def();
    assert_near(d.force.sigma, 5.0, 0.0);           /* 0.05 % of 10 kN */
    assert_near(d.force.range, 10e3, 0.0);
    assert_near(d.level.sigma, 0.01 * DEG, 1e-18);   /* 0.01 deg */
    assert_near(d.imu.sigma, 0.01 * DEG, 1e-18);
    assert_near(d.dt, 1e-3, 0.0);
    cdpr_sensors s;
    d.n_cables = 33;
    assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_ERR_INPUT);
    d.n_cables = 4;
    d.force.sigma = -1.0;
    assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_ERR_INPUT);
}

/* Sample mean and variance of the noise against the def: mean within 4 standard errors,
 * variance within 4 standard errors of a normal variance (sqrt(2/N) relative). */
static void test_noise_statistics(void **state)
{
    (void)state;
    const int n = 4, N = 50000;
    cdpr_sensors_def d = quiet_def(n);
    d.force.bias = 2.0;
    cdpr_sensors s;
    assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_OK);
    truth_buf tb;
    fill_truth(&tb, n, 3000.0, 0.002, 0.01, -0.02, 0.5);
    double sf[4] = {0}, sf2[4] = {0}, sl = 0, sl2 = 0, si = 0, si2 = 0;
    cdpr_sensor_readings r;
    for (int k = 0; k < N; ++k) {
        cdpr_sensors_step(&s, &tb.t, &r);
        for (int i = 0; i < n; ++i) {
            double e = r.tension[i] - tb.tension[i];
            sf[i] += e;
            sf2[i] += e * e;
        }
        double el = r.rise[2] - tb.rise[2], ei = r.rpy[1] - tb.t.rpy[1];
        sl += el;
        sl2 += el * el;
        si += ei;
        si2 += ei * ei;
    }
    for (int i = 0; i < n; ++i) {
        double mean = sf[i] / N, var = sf2[i] / N - mean * mean;
        assert_near(mean, 2.0, 4.0 * 5.0 / sqrt((double)N));
        assert_rel(var, 25.0, 4.0 * sqrt(2.0 / N));
    }
    double sig = 0.01 * DEG;
    double ml = sl / N, vl = sl2 / N - ml * ml, mi = si / N, vi = si2 / N - mi * mi;
    assert_near(ml, 0.0, 4.0 * sig / sqrt((double)N));
    assert_rel(vl, sig * sig, 4.0 * sqrt(2.0 / N));
    assert_near(mi, 0.0, 4.0 * sig / sqrt((double)N));
    assert_rel(vi, sig * sig, 4.0 * sqrt(2.0 / N));
}

static void test_reproducible(void **state)
{
    (void)state;
    cdpr_sensors_def d = cdpr_default_sensors_def();
    d.n_cables = 8;
    d.seed = 1234;
    cdpr_sensors a, b, c;
    assert_int_equal(cdpr_sensors_init(&a, &d), CDPR_OK);
    assert_int_equal(cdpr_sensors_init(&b, &d), CDPR_OK);
    d.seed = 1235;
    assert_int_equal(cdpr_sensors_init(&c, &d), CDPR_OK);
    truth_buf tb;
    fill_truth(&tb, 8, 1500.0, 0.001, 0.0, 0.0, 0.0);
    int differ = 0;
    for (int k = 0; k < 200; ++k) {
        cdpr_sensor_readings ra, rb, rc;
        memset(&ra, 0, sizeof ra); /* compare padding too */
        memset(&rb, 0, sizeof rb);
        cdpr_sensors_step(&a, &tb.t, &ra);
        cdpr_sensors_step(&b, &tb.t, &rb);
        cdpr_sensors_step(&c, &tb.t, &rc);
        assert_memory_equal(&ra, &rb, sizeof ra);
        differ += memcmp(ra.tension, rc.tension, sizeof ra.tension) != 0;
    }
    assert_int_equal(differ, 200);
}

static void test_quantisation_and_range(void **state)
{
    (void)state;
    cdpr_sensors_def d = cdpr_default_sensors_def();
    d.n_cables = 2;
    d.force.sigma = d.level.sigma = d.imu.sigma = 0.0;
    d.force.resolution = 0.5;
    cdpr_sensors s;
    assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_OK);
    double ten[2] = {1234.26, 12e3}, rise[2] = {0.00123456, -2.0};
    cdpr_sensor_truth t = {ten, rise, {0.1234567, 0.0, -0.00001}};
    cdpr_sensor_readings r;
    cdpr_sensors_step(&s, &t, &r);
    assert_near(r.tension[0], 1234.5, 0.0);
    assert_near(r.tension[1], 10e3, 0.0); /* clipped at the 10 kN range */
    double q = 0.001 * DEG;
    assert_near(r.rise[0], q * nearbyint(0.00123456 / q), 1e-18);
    assert_true(fabs(r.rise[0] - 0.00123456) <= 0.5 * q);
    assert_near(r.rise[1], -90.0 * DEG, 1e-15); /* clipped, then quantised */
    assert_near(r.rpy[0], q * nearbyint(0.1234567 / q), 1e-16);
    assert_near(r.rpy[2], q * nearbyint(-0.00001 / q), 1e-18);
    /* with noise, every reading stays on the grid */
    d.force.sigma = 5.0;
    assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_OK);
    for (int k = 0; k < 100; ++k) {
        cdpr_sensors_step(&s, &t, &r);
        assert_near(r.tension[0] / 0.5, nearbyint(r.tension[0] / 0.5), 1e-9);
    }
}

static void test_sample_and_hold(void **state)
{
    (void)state;
    cdpr_sensors_def d = quiet_def(3);
    d.force.rate = 100.0; /* every 10th control sample */
    d.level.rate = 250.0; /* every 4th */
    d.imu.rate = 0.0;     /* every sample */
    cdpr_sensors s;
    assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_OK);
    truth_buf tb;
    cdpr_sensor_readings r, prev;
    memset(&prev, 0, sizeof prev);
    int n_force = 0, n_level = 0;
    for (int k = 0; k < 1000; ++k) {
        fill_truth(&tb, 3, 1000.0 + k, 0.001 * k, 0.0, 0.0, 0.0);
        cdpr_sensors_step(&s, &tb.t, &r);
        assert_int_equal(r.fresh_force, k % 10 == 0);
        assert_int_equal(r.fresh_level, k % 4 == 0);
        assert_int_equal(r.fresh_imu, 1);
        n_force += r.fresh_force;
        n_level += r.fresh_level;
        if (!r.fresh_force) assert_memory_equal(r.tension, prev.tension, 3 * sizeof(double));
        if (!r.fresh_level) assert_memory_equal(r.rise, prev.rise, 3 * sizeof(double));
        /* a fresh sample measures the current truth (noise 5 N: within 30 N) */
        if (r.fresh_force) assert_near(r.tension[0], 1000.0 + k, 30.0);
        prev = r;
    }
    assert_int_equal(n_force, 100);
    assert_int_equal(n_level, 250);
}

static void test_masks(void **state)
{
    (void)state;
    cdpr_sensors_def d = cdpr_default_sensors_def();
    d.n_cables = 4;
    d.has_force[1] = 0;
    d.has_level[3] = 0;
    cdpr_sensors s;
    assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_OK);
    truth_buf tb;
    fill_truth(&tb, 4, 2000.0, 0.01, 0.0, 0.0, 0.0);
    cdpr_sensor_readings r;
    cdpr_sensors_step(&s, &tb.t, &r);
    assert_near(r.tension[1], 0.0, 0.0);
    assert_near(r.rise[3], 0.0, 0.0);
    assert_near(r.tension[0], tb.tension[0], 30.0);
    assert_near(r.rise[0], tb.rise[0], 0.1 * DEG);
    for (int i = 4; i < CDPR_SENSORS_MAX_CABLES; ++i) assert_near(r.tension[i], 0.0, 0.0);
}

/* Per-sensor calibration offsets: constant in time, spread bias_sigma across sensors; and the
 * random walk: variance walk^2 t. */
static void test_bias_offsets_and_walk(void **state)
{
    (void)state;
    const int n = 32;
    cdpr_sensors_def d = quiet_def(n);
    d.force.sigma = 0.0;
    d.force.bias_sigma = 3.0;
    double s1 = 0, s2 = 0;
    int count = 0;
    for (int seed = 1; seed <= 40; ++seed) {
        d.seed = (uint64_t)seed;
        cdpr_sensors s;
        assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_OK);
        truth_buf tb;
        fill_truth(&tb, n, 1000.0, 0.0, 0.0, 0.0, 0.0);
        cdpr_sensor_readings r0, r1;
        cdpr_sensors_step(&s, &tb.t, &r0);
        for (int k = 0; k < 10; ++k) cdpr_sensors_step(&s, &tb.t, &r1);
        for (int i = 0; i < n; ++i) {
            double off = r0.tension[i] - tb.tension[i];
            assert_near(r1.tension[i] - tb.tension[i], off, 1e-12); /* no noise, no walk: constant */
            s1 += off;
            s2 += off * off;
            ++count;
        }
    }
    double mean = s1 / count, var = s2 / count - mean * mean;
    assert_near(mean, 0.0, 4.0 * 3.0 / sqrt((double)count));
    assert_rel(var, 9.0, 4.0 * sqrt(2.0 / count));

    /* walk 0.5 N/sqrt(s) over 1 s of 1 kHz samples: variance 0.25 N^2 */
    d = quiet_def(n);
    d.force.sigma = 0.0;
    d.force.bias_walk = 0.5;
    s1 = s2 = 0;
    count = 0;
    for (int seed = 1; seed <= 40; ++seed) {
        d.seed = (uint64_t)seed;
        cdpr_sensors s;
        assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_OK);
        truth_buf tb;
        fill_truth(&tb, n, 1000.0, 0.0, 0.0, 0.0, 0.0);
        cdpr_sensor_readings r;
        for (int k = 0; k < 1000; ++k) cdpr_sensors_step(&s, &tb.t, &r);
        for (int i = 0; i < n; ++i) {
            double b = r.tension[i] - tb.tension[i];
            s1 += b;
            s2 += b * b;
            ++count;
        }
    }
    mean = s1 / count;
    var = s2 / count - mean * mean;
    assert_near(mean, 0.0, 4.0 * 0.5 / sqrt((double)count));
    assert_rel(var, 0.25, 4.0 * sqrt(2.0 / count));
}
/* Far into a run the sampling pattern is the same: control sample k is fresh for a 100 Hz channel at 1 kHz
 * exactly when k is a multiple of 10, also from k = 1e10 on (the longest run allowed, 1e7 s at 1 kHz),
 * where a floor of k dt rate with a fixed tolerance of 1e-9 lands on the wrong side of a multiple. */
static void test_sample_pattern_far_into_a_run(void **state)
{
    (void)state;
    cdpr_sensors_def d = quiet_def(2);
    d.dt = 1e-3;
    d.force.rate = 100.0;
    d.level.rate = 250.0;
    d.imu.rate = 400.0; /* 2.5 samples per 1/100 s: fresh where floor(0.4 k) steps */
    truth_buf tb;
    fill_truth(&tb, 2, 1000.0, 0.001, 0.0, 0.0, 0.0);
    const long long starts[] = {1000, 16384000LL, 10000000007LL, 300000000007LL, 3000000000000007LL};
    for (size_t j = 0; j < sizeof starts / sizeof starts[0]; ++j) {
        cdpr_sensors s;
        assert_int_equal(cdpr_sensors_init(&s, &d), CDPR_OK);
        for (long long k = starts[j]; k < starts[j] + 200; ++k) {
            s.step_count = k;
            cdpr_sensor_readings r;
            cdpr_sensors_step(&s, &tb.t, &r);
            assert_int_equal(r.fresh_force, k % 10 == 0);
            assert_int_equal(r.fresh_level, k % 4 == 0);
            /* floor(0.4 k) > floor(0.4 (k - 1)) by integers: (2k) / 5 > (2k - 2) / 5 */
            assert_int_equal(r.fresh_imu, (2 * k) / 5 > (2 * k - 2) / 5);
        }
    }
}

static void test_rise_angle(void **state)
{
    (void)state;
    /* proximal 1 m higher over 10 m horizontally: atan(0.1), positive */
    assert_near(cdpr_rise_angle(cdpr_v3(6.0, -8.0, 1.0)), atan(0.1), 1e-15);
    assert_near(cdpr_rise_angle(cdpr_v3(6.0, -8.0, -1.0)), -atan(0.1), 1e-15);
    assert_near(cdpr_rise_angle(cdpr_v3(0.0, 0.0, 2.0)), 0.5 * 3.14159265358979323846, 1e-15);
    assert_near(cdpr_rise_angle(cdpr_v3(3.0, 4.0, 0.0)), 0.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_noise_statistics),
        cmocka_unit_test(test_reproducible),
        cmocka_unit_test(test_quantisation_and_range),
        cmocka_unit_test(test_sample_and_hold),
        cmocka_unit_test(test_masks),
        cmocka_unit_test(test_bias_offsets_and_walk),
        cmocka_unit_test(test_sample_pattern_far_into_a_run),
        cmocka_unit_test(test_rise_angle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

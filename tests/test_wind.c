/* test_wind.c — wind pulsations: variance against the PSD integral, a flat band-limited spectrum by
 * Welch's method, Davenport and Kaimal spectra against their textbook formulas, reproducibility,
 * query-order independence, C1 smoothness, drag forms, moments and cable drag. */
#include "cdpr_test.h"

#include <stdlib.h>
#include <string.h>

#include "cdpr/cable.h"
#include "cdpr/wind.h"

#define PI 3.14159265358979323846

/* ---- a small radix-2 forward FFT (X_k = sum x_n e^{-2 pi i k n / n}) written for the test ---- */
static void fft(double *re, double *im, long n)
{
    for (long i = 1, j = 0; i < n; ++i) {
        long bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) {
            double t = re[i]; re[i] = re[j]; re[j] = t;
            t = im[i]; im[i] = im[j]; im[j] = t;
        }
    }
    for (long len = 2; len <= n; len <<= 1) {
        double ang = -2.0 * PI / (double)len;
        for (long i = 0; i < n; i += len) {
            for (long k = 0; k < len / 2; ++k) {
                double wr = cos(ang * (double)k), wi = sin(ang * (double)k);
                long a = i + k, b = i + k + len / 2;
                double xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
                re[b] = re[a] - xr; im[b] = im[a] - xi;
                re[a] += xr; im[a] += xi;
            }
        }
    }
}

static cdpr_wind *make(const cdpr_wind_def *d)
{
    cdpr_wind *w = NULL;
    char err[200];
    cdpr_status st = cdpr_wind_create(d, &w, err, sizeof err);
    if (st != CDPR_OK) print_error("cdpr_wind_create: %s\n", err);
    assert_int_equal(st, CDPR_OK);
    assert_non_null(w);
    return w;
}

static cdpr_wind_def white_force_def(double s0, double fc, double duration)
{
    cdpr_wind_def d = cdpr_wind_default_def();
    d.enabled = 1;
    d.seed = 42;
    d.force_psd = s0;
    d.cutoff_hz = fc;
    d.duration = duration;
    return d;
}

/* Along-wind force (N) at t. */
static double force_along(const cdpr_wind *w, double t)
{
    cdpr_vec3 F;
    cdpr_wind_eval(w, t, &F, NULL);
    const cdpr_wind_def *d = cdpr_wind_get_def(w);
    return F.x * cos(d->direction) + F.y * sin(d->direction);
}

/* Samples t_m = (m + 0.37) T / M over one period: off the table nodes, so the interpolation is exercised.
 * For M > 2 K (K the highest harmonic) the discrete sums of products of the harmonics are exactly
 * orthogonal, so the sample mean square equals the continuous one. */
static double sample_time(const cdpr_wind *w, long m, long M) { return ((double)m + 0.37) * cdpr_wind_period(w) / (double)M; }

static void test_variance_equals_psd_integral(void **state)
{
    (void)state;
    /* force-PSD mode: S0 = 50 N^2/Hz flat to 2 Hz: variance S0 f_c = 100 N^2 */
    cdpr_wind_def d = white_force_def(50.0, 2.0, 600.0);
    cdpr_wind *w = make(&d);
    assert_near(cdpr_wind_period(w), 819.2, 1e-9); /* 600 s x 40 points/s -> 2^15 points */
    assert_near(cdpr_wind_grid_step(w), 0.025, 1e-15);
    assert_near(cdpr_wind_gust_variance(w), 100.0, 1e-10);
    const long M = 1L << 13;
    double fmean = 0.5 * 1.225 * 1.2 * 1.0 * 25.0, sum = 0.0, sum2 = 0.0;
    for (long m = 0; m < M; ++m) {
        double g = force_along(w, sample_time(w, m, M)) - fmean;
        sum += g;
        sum2 += g * g;
    }
    /* the cubic Hermite table reproduces a sinusoid at f_c (20 points per period) to
     * (pi/10)^4 / 384 = 2.5e-5 of its amplitude, so the variance to ~5e-5 */
    assert_near(sum / (double)M, 0.0, 1e-3);
    assert_near(sum2 / (double)M, 100.0, 1e-4 * 100.0);
    cdpr_wind_destroy(w);

    /* physical, linearised: var F = (rho C_d A U)^2 (I_u U)^2 */
    d = cdpr_wind_default_def();
    d.enabled = 1;
    d.linearized = 1;
    d.mean_speed = 8.0;
    d.turbulence_intensity = 0.2;
    d.drag_area = 2.0;
    d.cutoff_hz = 1.5;
    d.duration = 500.0;
    w = make(&d);
    double k = 1.225 * 1.2 * 2.0 * 8.0, su2 = 1.6 * 1.6;
    assert_near(cdpr_wind_gust_variance(w), su2, 1e-12);
    assert_near(cdpr_wind_force_psd(&d, 0.7), k * k * su2 / 1.5, 1e-9);
    assert_near(cdpr_wind_force_psd(&d, 1.6), 0.0, 0.0);
    double fm = 0.5 * 1.225 * 1.2 * 2.0 * 64.0, s2 = 0.0, v2 = 0.0;
    for (long m = 0; m < M; ++m) {
        double t = sample_time(w, m, M), g = force_along(w, t) - fm;
        double u = cdpr_wind_velocity(w, t).x - 8.0;
        s2 += g * g;
        v2 += u * u;
    }
    assert_near(s2 / (double)M, k * k * su2, 1e-4 * k * k * su2);
    assert_near(v2 / (double)M, su2, 1e-4 * su2);
    cdpr_wind_destroy(w);
}

static void test_white_spectrum_flat_and_band_limited(void **state)
{
    (void)state;
    /* Welch: Hann segments of 1024 samples at 6.4 Hz (not a divisor of the 40 Hz table rate), 50 % overlap. */
    const double s0 = 3.0, fc = 2.0, fs = 6.4;
    cdpr_wind_def d = white_force_def(s0, fc, 20000.0);
    cdpr_wind *w = make(&d);
    double fmean = 0.5 * 1.225 * 1.2 * 25.0;
    long n = (long)floor(cdpr_wind_period(w) * fs);
    double *x = malloc(sizeof(double) * (size_t)n);
    for (long i = 0; i < n; ++i) x[i] = force_along(w, (double)i / fs) - fmean;
    enum { L = 1024 };
    static double re[L], im[L], win[L], psd[L / 2];
    double u = 0.0;
    for (int i = 0; i < L; ++i) {
        win[i] = 0.5 * (1.0 - cos(2.0 * PI * i / L));
        u += win[i] * win[i];
    }
    memset(psd, 0, sizeof psd);
    int segs = 0;
    for (long s = 0; s + L <= n; s += L / 2, ++segs) {
        for (int i = 0; i < L; ++i) {
            re[i] = x[s + i] * win[i];
            im[i] = 0.0;
        }
        fft(re, im, L);
        for (int k = 1; k < L / 2; ++k) psd[k] += 2.0 * (re[k] * re[k] + im[k] * im[k]) / (fs * u);
    }
    assert_true(segs > 300);
    double df = fs / L;
    /* 8 bands across (0.1 f_c, 0.9 f_c), 32 bins each: for a Gaussian process the band mean of ~300
     * averaged Hann periodograms has a relative standard error near 1.3 %, so 6 % is 4.5 of them (the
     * fixed-amplitude synthesis scatters less: 0.1 to 0.5 % with this seed) */
    for (int b = 0; b < 8; ++b) {
        double mean = 0.0;
        int cnt = 0;
        for (int k = 1; k < L / 2; ++k) {
            double f = k * df;
            if (f >= fc * (0.1 + 0.1 * b) && f < fc * (0.2 + 0.1 * b)) {
                mean += psd[k] / segs;
                ++cnt;
            }
        }
        assert_true(cnt >= 30);
        assert_near(mean / cnt, s0, 0.06 * s0);
    }
    /* above 1.25 f_c nothing but window leakage (< -110 dB) and the table's interpolation images
     * (amplitude < 2.5e-5 of a component's, so < 1e-9 in power) */
    double stop = 0.0;
    int cnt = 0;
    for (int k = 1; k < L / 2; ++k)
        if (k * df > 1.25 * fc) {
            stop += psd[k] / segs;
            ++cnt;
        }
    assert_true(cnt > 50);
    assert_true(stop / cnt < 1e-6 * s0);
    free(x);
    cdpr_wind_destroy(w);
}

/* Textbook forms, written independently of the library's normalisation:
 * Davenport: f S / (kappa U^2) = 4 x^2 / (1 + x^2)^(4/3), x = 1200 f / U, whose integral is 6 kappa U^2;
 * Kaimal (IEC 61400-1): S = sigma^2 (4 L/U) / (1 + 6 f L/U)^(5/3), L = 8.1 x 42 m. */
static double davenport(double sigma, double U, double f)
{
    double kappa = sigma * sigma / (6.0 * U * U), x = 1200.0 * f / U;
    return kappa * U * U * 4.0 * x * x / pow(1.0 + x * x, 4.0 / 3.0) / f;
}
static double kaimal(double sigma, double U, double f)
{
    double L = 8.1 * 42.0;
    return sigma * sigma * 4.0 * L / U / pow(1.0 + 6.0 * f * L / U, 5.0 / 3.0);
}

/* Composite Simpson of a spectrum over [a, b] on n (even) intervals in log f (a > 0). */
static double integrate(double (*S)(double, double, double), double sigma, double U, double a, double b)
{
    const int n = 4000;
    double la = log(a), h = (log(b) - la) / n, sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        double f = exp(la + h * i), wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += wgt * S(sigma, U, f) * f; /* df = f d(log f) */
    }
    return sum * h / 3.0;
}

static void check_spectrum(cdpr_wind_spectrum kind, double (*S)(double, double, double))
{
    const double U = 10.0, Iu = 0.15, sigma = 1.5, fc = 1.0;
    cdpr_wind_def d = cdpr_wind_default_def();
    d.enabled = 1;
    d.spectrum = kind;
    d.mean_speed = U;
    d.turbulence_intensity = Iu;
    d.cutoff_hz = fc;
    d.duration = 2000.0;
    d.linearized = 1;
    d.seed = 5;
    /* the library's PSD against the textbook formula */
    for (double f = 1e-4; f <= fc; f *= 1.7) assert_near(cdpr_wind_velocity_psd(&d, f), S(sigma, U, f), 1e-12 * S(sigma, U, f));
    assert_near(cdpr_wind_velocity_psd(&d, 1.01 * fc), 0.0, 0.0);
    /* the untruncated integral is sigma^2 (checks the normalisation), the truncated one the variance */
    assert_near(integrate(S, sigma, U, 1e-9, 1e7), sigma * sigma, 1e-5 * sigma * sigma);
    cdpr_wind *w = make(&d);
    double var = integrate(S, sigma, U, 1e-9, fc);
    assert_near(cdpr_wind_gust_variance(w), var, 1e-6 * var);

    /* One exact period, M = 2^14 points (shifted off the nodes): the DFT line k carries exactly
     * harmonic k, so |X_k|^2 2 / M^2 is its variance; compare band sums with the textbook integral
     * over the band's bin edges ((k - 1/2) df; bin 1 also holds (0, df/2]). */
    const long M = 1L << 14;
    double *re = malloc(sizeof(double) * (size_t)M), *im = malloc(sizeof(double) * (size_t)M);
    for (long m = 0; m < M; ++m) {
        re[m] = cdpr_wind_gust(w, sample_time(w, m, M));
        im[m] = 0.0;
    }
    fft(re, im, M);
    double df = 1.0 / cdpr_wind_period(w);
    const long edges[] = {1, 4, 16, 64, 256, 1024, 3278};
    for (int b = 0; b < 6; ++b) {
        double e = 0.0;
        for (long k = edges[b]; k < edges[b + 1]; ++k) e += 2.0 * (re[k] * re[k] + im[k] * im[k]) / ((double)M * M);
        double lo = b == 0 ? 1e-9 : ((double)edges[b] - 0.5) * df, hi = ((double)edges[b + 1] - 0.5) * df;
        if (hi > fc) hi = fc;
        double expect = integrate(S, sigma, U, lo, hi);
        assert_near(e, expect, 1e-4 * expect);
    }
    /* nothing above the cut-off (line 3277 is the last, it holds (3276.5 df, f_c]) */
    double above = 0.0;
    for (long k = 3278; k < M / 2; ++k) above += 2.0 * (re[k] * re[k] + im[k] * im[k]) / ((double)M * M);
    assert_true(above < 1e-12 * var);
    free(re);
    free(im);
    cdpr_wind_destroy(w);
}

static void test_davenport_and_kaimal(void **state)
{
    (void)state;
    check_spectrum(CDPR_WIND_DAVENPORT, davenport);
    check_spectrum(CDPR_WIND_KAIMAL, kaimal);
}

static void test_seed_reproducible_and_query_independent(void **state)
{
    (void)state;
    cdpr_wind_def d = white_force_def(10.0, 2.0, 300.0);
    d.seed = 7;
    cdpr_wind *a = make(&d), *b = make(&d);
    d.seed = 8;
    cdpr_wind *c = make(&d);
    /* a: one isolated query first; b: a dense sweep, then the same instant, then reversed order */
    const double t0 = 123.456789;
    cdpr_vec3 fa, ma, fb, mb;
    cdpr_wind_eval(a, t0, &fa, &ma);
    double acc = 0.0;
    for (int i = 0; i < 200000; ++i) acc += cdpr_wind_gust(b, 1e-3 * i);
    cdpr_wind_eval(b, t0, &fb, &mb);
    assert_true(memcmp(&fa, &fb, sizeof fa) == 0);
    assert_true(memcmp(&ma, &mb, sizeof ma) == 0);
    for (int i = 3000; i >= 0; --i) {
        double t = 0.0973 * i;
        double ga = cdpr_wind_gust(a, t), gb = cdpr_wind_gust(b, t);
        assert_true(memcmp(&ga, &gb, sizeof ga) == 0);
    }
    (void)acc;
    /* another seed: a different record, nearly uncorrelated (expected |r| ~ 1/sqrt(2 K) = 0.02) */
    const long M = 1L << 13;
    double sab = 0.0, saa = 0.0, scc = 0.0;
    for (long m = 0; m < M; ++m) {
        double t = sample_time(a, m, M), ga = cdpr_wind_gust(a, t), gc = cdpr_wind_gust(c, t);
        sab += ga * gc;
        saa += ga * ga;
        scc += gc * gc;
    }
    assert_true(fabs(sab) / sqrt(saa * scc) < 0.1);
    assert_near(saa / (double)M, scc / (double)M, 1e-4 * saa / (double)M); /* same variance */
    /* the record repeats with its period, also for negative times */
    double T = cdpr_wind_period(a);
    assert_near(cdpr_wind_gust(a, 17.3 + T), cdpr_wind_gust(a, 17.3), 1e-9);
    assert_near(cdpr_wind_gust(a, 17.3 - T), cdpr_wind_gust(a, 17.3), 1e-9);
    cdpr_wind_destroy(a);
    cdpr_wind_destroy(b);
    cdpr_wind_destroy(c);
}

static void test_interpolation_is_c1(void **state)
{
    (void)state;
    cdpr_wind_def d = white_force_def(10.0, 2.0, 200.0);
    cdpr_wind *w = make(&d);
    double dt = cdpr_wind_grid_step(w), sigma = sqrt(cdpr_wind_gust_variance(w)), h = 1e-6;
    double scale = sigma * 2.0 * PI * 2.0; /* typical slope sigma * 2 pi f_c */
    for (int i = 1; i < 2000; i += 37) {
        double t = i * dt;
        double left = (cdpr_wind_gust(w, t) - cdpr_wind_gust(w, t - h)) / h;
        double right = (cdpr_wind_gust(w, t + h) - cdpr_wind_gust(w, t)) / h;
        /* continuous slope: the difference is O(h g'') ~ h sigma (2 pi f_c)^2 ~ 1e-4 scale, whereas
         * linear interpolation would jump by ~ scale (pi/10) */
        assert_near(left, right, 1e-3 * scale);
    }
    cdpr_wind_destroy(w);
}

static void test_quadratic_drag_direction_and_moment(void **state)
{
    (void)state;
    cdpr_wind_def d = cdpr_wind_default_def();
    d.enabled = 1;
    d.mean_speed = 8.0;
    d.turbulence_intensity = 0.1;
    d.direction = 0.7;
    d.eccentricity = 0.3;
    d.pressure_height = 0.5;
    d.drag_area = 1.5;
    d.duration = 400.0;
    cdpr_wind *w = make(&d);
    double c = 0.5 * 1.225 * 1.2 * 1.5;
    cdpr_vec3 dir = cdpr_v3(cos(0.7), sin(0.7), 0.0), z = cdpr_v3(0, 0, 1);
    const long M = 1L << 13;
    double mean = 0.0, vmin = 1e9;
    for (long m = 0; m < M; ++m) {
        double t = sample_time(w, m, M);
        cdpr_vec3 F, Mo, V = cdpr_wind_velocity(w, t);
        cdpr_wind_eval(w, t, &F, &Mo);
        double v = cdpr_v3_dot(V, dir);
        vmin = v < vmin ? v : vmin;
        /* velocity along the wind; force = 1/2 rho C_d A |V| V */
        assert_near(cdpr_v3_norm(cdpr_v3_sub(V, cdpr_v3_scale(dir, v))), 0.0, 1e-12);
        cdpr_vec3 Fq = cdpr_v3_scale(V, c * cdpr_v3_norm(V));
        assert_near(cdpr_v3_norm(cdpr_v3_sub(F, Fq)), 0.0, 1e-10);
        /* moment of F applied at r = h z + e (d x z) */
        cdpr_vec3 r = cdpr_v3_add(cdpr_v3_scale(z, 0.5), cdpr_v3_scale(cdpr_v3_cross(dir, z), 0.3));
        assert_near(cdpr_v3_norm(cdpr_v3_sub(Mo, cdpr_v3_cross(r, F))), 0.0, 1e-10);
        assert_near(Mo.z, 0.3 * cdpr_v3_norm(F), 1e-10);
        mean += cdpr_v3_dot(F, dir);
    }
    /* U + u stays positive, so the mean drag is 1/2 rho C_d A (U^2 + sigma_u^2) with sigma_u = 0.8 */
    assert_true(vmin > 0.0);
    assert_near(mean / (double)M, c * (64.0 + 0.64), 1e-4 * c * 0.64);
    cdpr_wind_destroy(w);
}

static void test_force_mode_velocity_and_disabled(void **state)
{
    (void)state;
    cdpr_wind_def d = white_force_def(20.0, 1.0, 100.0);
    d.mean_speed = 4.0;
    cdpr_wind *w = make(&d);
    double k = 1.225 * 1.2 * 1.0 * 4.0, fmean = 0.5 * 1.225 * 1.2 * 16.0;
    for (int i = 0; i < 50; ++i) {
        double t = 1.37 * i;
        double u = cdpr_wind_velocity(w, t).x - 4.0;
        assert_near(u, (force_along(w, t) - fmean) / k, 1e-12);
    }
    assert_near(cdpr_wind_velocity_psd(&d, 0.5), 20.0 / (k * k), 1e-12);
    assert_near(cdpr_wind_force_psd(&d, 0.5), 20.0, 0.0);
    cdpr_wind_destroy(w);

    d.enabled = 0;
    w = make(&d);
    cdpr_vec3 F = {1, 1, 1}, M = {1, 1, 1};
    cdpr_wind_eval(w, 3.0, &F, &M);
    assert_near(cdpr_v3_norm(F) + cdpr_v3_norm(M) + cdpr_v3_norm(cdpr_wind_velocity(w, 3.0)), 0.0, 0.0);
    cdpr_wind_destroy(w);
}

static void expect_invalid(cdpr_wind_def d, const char *field)
{
    char err[200];
    cdpr_wind *w = (cdpr_wind *)&d; /* must be overwritten with NULL */
    assert_int_equal(cdpr_wind_create(&d, &w, err, sizeof err), CDPR_ERR_INPUT);
    assert_null(w);
    if (!strstr(err, field)) print_error("message '%s' lacks '%s'\n", err, field);
    assert_non_null(strstr(err, field));
}

static void test_validation(void **state)
{
    (void)state;
    cdpr_wind_def d = cdpr_wind_default_def();
    d.enabled = 1;
    cdpr_wind_def e = d;
    e.cutoff_hz = 0.0;
    expect_invalid(e, "cutoff_hz");
    e = d;
    e.duration = -1.0;
    expect_invalid(e, "duration");
    e = d;
    e.duration = 1e9;
    expect_invalid(e, "duration");
    e = d;
    e.air_density = (double)NAN;
    expect_invalid(e, "air_density");
    e = d;
    e.spectrum = CDPR_WIND_DAVENPORT;
    e.force_psd = 1.0;
    expect_invalid(e, "force_psd");
    e = d;
    e.spectrum = CDPR_WIND_KAIMAL;
    e.mean_speed = 0.0;
    expect_invalid(e, "mean_speed");
    e = d;
    e.spectrum = (cdpr_wind_spectrum)7;
    expect_invalid(e, "spectrum");
    char err[100];
    assert_int_equal(cdpr_wind_validate(&d, err, sizeof err), CDPR_OK);
}

static void test_cable_drag(void **state)
{
    (void)state;
    const double rho = 1.2, cd = 1.1, D = 0.012, q = 0.5 * rho * cd * D;
    cdpr_vec3 v = cdpr_v3(10.0, 0.0, 0.0);
    /* vertical 5 m cable across a 10 m/s wind: q |v| v L along x */
    cdpr_vec3 F = cdpr_cable_drag(rho, cd, D, v, cdpr_v3(0.0, 0.0, 5.0));
    assert_near(F.x, q * 100.0 * 5.0, 1e-12);
    assert_near(fabs(F.y) + fabs(F.z), 0.0, 1e-15);
    /* cable along the wind: no drag */
    F = cdpr_cable_drag(rho, cd, D, v, cdpr_v3(-3.0, 0.0, 0.0));
    assert_near(cdpr_v3_norm(F), 0.0, 1e-12);
    /* 45 deg in the x-z plane, length 4 sqrt 2: v_n = (5, 0, -5), |v_n| = 5 sqrt 2 */
    F = cdpr_cable_drag(rho, cd, D, v, cdpr_v3(4.0, 0.0, 4.0));
    double s = q * 5.0 * sqrt(2.0) * 4.0 * sqrt(2.0);
    assert_near(F.x, 5.0 * s, 1e-12);
    assert_near(F.z, -5.0 * s, 1e-12);
    assert_near(F.y, 0.0, 1e-15);
    /* zero-length cable */
    F = cdpr_cable_drag(rho, cd, D, v, cdpr_v3(0.0, 0.0, 0.0));
    assert_near(cdpr_v3_norm(F), 0.0, 0.0);
}

/* A span past one table streams the record: it never repeats, every value depends on t alone (queries
 * backwards give the same bytes as forwards, across the segments' fades), the variance stays that of one
 * record (cos^2 + sin^2 = 1), and the fades are continuous. */
static void test_streamed_record(void **state)
{
    (void)state;
    const double s0 = 3.0, fc = 2.0;
    cdpr_wind_def d = white_force_def(s0, fc, 600.0);
    d.span = 6000.0; /* 240,000 points: past CDPR_WIND_STREAM_POINTS */
    cdpr_wind *w = make(&d);
    assert_true(cdpr_wind_period(w) == HUGE_VAL);
    const double var = cdpr_wind_gust_variance(w);
    assert_near(var, s0 * fc, 1e-9 * s0 * fc); /* white force PSD s0 up to fc */
    const long n = 60000; /* every 0.1 s over 6000 s */
    double *fw = malloc(sizeof(double) * (size_t)n);
    double sum = 0.0, sum2 = 0.0;
    for (long i = 0; i < n; ++i) {
        fw[i] = cdpr_wind_gust(w, 0.1 * (double)i + 0.013);
        sum += fw[i];
        sum2 += fw[i] * fw[i];
    }
    for (long i = n - 1; i >= 0; --i) assert_true(cdpr_wind_gust(w, 0.1 * (double)i + 0.013) == fw[i]);
    /* about 2 fc T = 24,000 independent values: the variance's relative standard error is ~1 %, 5 % is 5 of them */
    double mean = sum / (double)n, v = sum2 / (double)n - mean * mean;
    assert_near(v, var, 0.05 * var);
    /* the first fade ends at half a segment's period (409.6 s at 2 Hz): no jump there */
    double S = 0.5 * (double)CDPR_WIND_STREAM_POINTS / (CDPR_WIND_GRID_PER_CUTOFF * fc), e = 1e-7;
    double jump = fabs(cdpr_wind_gust(w, S + e) - cdpr_wind_gust(w, S - e));
    assert_true(jump < 1e-3 * sqrt(var));
    free(fw);
    cdpr_wind_destroy(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_variance_equals_psd_integral),
        cmocka_unit_test(test_white_spectrum_flat_and_band_limited),
        cmocka_unit_test(test_davenport_and_kaimal),
        cmocka_unit_test(test_seed_reproducible_and_query_independent),
        cmocka_unit_test(test_interpolation_is_c1),
        cmocka_unit_test(test_quadratic_drag_direction_and_moment),
        cmocka_unit_test(test_force_mode_velocity_and_disabled),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_cable_drag),
        cmocka_unit_test(test_streamed_record),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

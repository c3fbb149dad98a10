/* test_trajectory.c — paths, arc-length parameterisation, speed profile and validation of
 * cdpr/trajectory.h, each checked against a hand calculation, a closed-form length, or a finite
 * difference of the evaluated positions. */
#include "cdpr_test.h"

#include <stdlib.h>
#include <string.h>

#include "cdpr/trajectory.h"

#define PI 3.14159265358979323846

static cdpr_trajectory *make(const cdpr_trajectory_def *d)
{
    cdpr_trajectory *tr = NULL;
    char err[256];
    cdpr_status st = cdpr_trajectory_create(d, &tr, err, sizeof err);
    if (st != CDPR_OK) print_error("create failed: %s\n", err);
    assert_int_equal(st, CDPR_OK);
    assert_non_null(tr);
    return tr;
}

static cdpr_traj_sample at(const cdpr_trajectory *tr, double t)
{
    cdpr_traj_sample s;
    cdpr_trajectory_eval(tr, t, &s);
    return s;
}

static double dist(cdpr_vec3 a, cdpr_vec3 b) { return cdpr_v3_norm(cdpr_v3_sub(a, b)); }

static void assert_vec_near(cdpr_vec3 a, cdpr_vec3 b, double tol)
{
    assert_near(a.x, b.x, tol);
    assert_near(a.y, b.y, tol);
    assert_near(a.z, b.z, tol);
}

/* Motion time of the rest-to-rest profile by hand: L / V + 2 V / A when V is reached
 * (accelerating takes 2 V / A and covers V^2 / A), else 4 V' / A with V' = sqrt(A L / 2). */
static double motion_time(double L, double V, double A)
{
    if (L >= 2.0 * V * V / A) return L / V + 2.0 * V / A;
    return 4.0 * sqrt(0.5 * A * L) / A;
}

/* During the cruise, s = V^2/A + V (t - hold - 2V/A): the time at which arc length s is reached. */
static double cruise_time(double s, double hold, double V, double A) { return hold + 2.0 * V / A + (s - V * V / A) / V; }

/* The lemniscate constant varpi = Gamma(1/4)^2 / (2 sqrt(2 pi)); Bernoulli's curve of half-width a
 * has length 2 varpi a. */
static double varpi(void) { return tgamma(0.25) * tgamma(0.25) / (2.0 * sqrt(2.0 * PI)); }

static cdpr_trajectory_def closed_def(cdpr_traj_kind kind, double rx, double ry)
{
    cdpr_trajectory_def d = cdpr_default_trajectory_def();
    d.kind = kind;
    d.radius_x = rx;
    d.radius_y = ry;
    return d;
}

/* ---- names and defaults ---- */

static void test_kind_names(void **state)
{
    (void)state;
    const char *names[] = {"hold", "polyline", "ellipse", "lemniscate"};
    for (int k = 0; k < 4; ++k) {
        cdpr_traj_kind out = CDPR_TRAJ_HOLD;
        assert_string_equal(cdpr_traj_kind_name((cdpr_traj_kind)k), names[k]);
        assert_int_equal(cdpr_traj_kind_from_name(names[k], &out), 0);
        assert_int_equal((int)out, k);
    }
    cdpr_traj_kind out = CDPR_TRAJ_ELLIPSE;
    assert_int_equal(cdpr_traj_kind_from_name("circle", &out), -1);
    assert_int_equal(cdpr_traj_kind_from_name(NULL, &out), -1);
    assert_int_equal((int)out, CDPR_TRAJ_ELLIPSE);
    assert_string_equal(cdpr_traj_kind_name((cdpr_traj_kind)9), "unknown");
}

static void test_hold(void **state)
{
    (void)state;
    cdpr_trajectory_def d = cdpr_default_trajectory_def();
    assert_int_equal(cdpr_trajectory_validate(&d, "trajectory", NULL, NULL), 0);
    d.hold_start = 2.0;
    d.hold_end = 3.0;
    d.rpy[2] = 0.1;
    cdpr_trajectory *tr = make(&d);
    assert_near(cdpr_trajectory_duration(tr), 5.0, 0.0);
    assert_near(cdpr_trajectory_length(tr), 0.0, 0.0);
    double ts[] = {-1.0, 0.0, 2.5, 5.0, 9.0};
    for (int i = 0; i < 5; ++i) {
        cdpr_traj_sample s = at(tr, ts[i]);
        assert_vec_near(s.p, cdpr_v3(0.0, 0.0, 4.0), 0.0);
        assert_vec_near(s.v, cdpr_v3(0.0, 0.0, 0.0), 0.0);
        assert_vec_near(s.a, cdpr_v3(0.0, 0.0, 0.0), 0.0);
        assert_near(s.rpy[2], 0.1, 0.0);
        assert_near(s.rpy_rate[2], 0.0, 0.0);
    }
    cdpr_trajectory_destroy(tr);
    cdpr_trajectory_destroy(NULL);
}

/* ---- lengths against closed forms ---- */

static void test_circle(void **state)
{
    (void)state;
    cdpr_trajectory_def d = closed_def(CDPR_TRAJ_ELLIPSE, 2.0, 2.0);
    d.laps = 3;
    d.hold_start = 1.5;
    d.hold_end = 2.0;
    d.phase = 0.5;
    cdpr_trajectory *tr = make(&d);
    double L = 3.0 * 2.0 * PI * 2.0, V = 0.15, A = 0.05;
    assert_rel(cdpr_trajectory_length(tr), L, 1e-13);
    assert_rel(cdpr_trajectory_duration(tr), 1.5 + motion_time(L, V, A) + 2.0, 1e-14);
    /* starts at centre + r (cos phase, sin phase) and ends there */
    cdpr_vec3 p0 = cdpr_v3(2.0 * cos(0.5), 2.0 * sin(0.5), 4.0);
    assert_vec_near(at(tr, 0.0).p, p0, 1e-12);
    assert_vec_near(at(tr, cdpr_trajectory_duration(tr)).p, p0, 1e-11);
    /* cruise: s = V^2/A + V (t - hold - 2V/A); the angle advanced is s / r; |a| = V^2 / r inwards */
    for (int k = 0; k < 7; ++k) {
        double s = 1.0 + 5.0 * k;
        cdpr_traj_sample x = at(tr, cruise_time(s, 1.5, V, A));
        assert_near(x.s, s, 1e-12);
        assert_near(x.speed, V, 1e-15);
        double ang = 0.5 + s / 2.0;
        assert_vec_near(x.p, cdpr_v3(2.0 * cos(ang), 2.0 * sin(ang), 4.0), 1e-11);
        assert_vec_near(x.v, cdpr_v3(-V * sin(ang), V * cos(ang), 0.0), 1e-12);
        assert_vec_near(x.a, cdpr_v3(-V * V / 2.0 * cos(ang), -V * V / 2.0 * sin(ang), 0.0), 1e-12);
    }
    cdpr_trajectory_destroy(tr);
}

/* Ellipse perimeter by the Gauss-Kummer series pi (a + b) sum C(1/2, n)^2 h^n, h = ((a-b)/(a+b))^2. */
static double ellipse_series(double a, double b)
{
    double h = (a - b) * (a - b) / ((a + b) * (a + b)), c = 1.0, hn = 1.0, sum = 1.0;
    for (int n = 1; n < 400; ++n) {
        c *= (0.5 - (n - 1)) / n; /* binomial(1/2, n) */
        hn *= h;
        sum += c * c * hn;
    }
    return PI * (a + b) * sum;
}

static void test_ellipse_length(void **state)
{
    (void)state;
    /* Ramanujan's second approximation: error ~ 3 h^5 / 2^17 relative, 8e-14 for 4:3 (h = 1/49) */
    double a = 4.0, b = 3.0, h = (a - b) * (a - b) / ((a + b) * (a + b));
    double ramanujan = PI * (a + b) * (1.0 + 3.0 * h / (10.0 + sqrt(4.0 - 3.0 * h)));
    cdpr_trajectory_def d = closed_def(CDPR_TRAJ_ELLIPSE, a, b);
    cdpr_trajectory *tr = make(&d);
    assert_rel(cdpr_trajectory_length(tr), ramanujan, 5e-13);
    assert_rel(cdpr_trajectory_length(tr), ellipse_series(a, b), 1e-13);
    cdpr_trajectory_destroy(tr);
    /* a slender one (10:1, tight ends of radius 0.1 m) against the series */
    d = closed_def(CDPR_TRAJ_ELLIPSE, 5.0, 0.5);
    d.phase = 1.0;
    d.laps = 2;
    tr = make(&d);
    assert_rel(cdpr_trajectory_length(tr), 2.0 * ellipse_series(5.0, 0.5), 1e-13);
    cdpr_trajectory_destroy(tr);
}

static void test_lemniscate_length(void **state)
{
    (void)state;
    double a = 4.0;
    cdpr_trajectory_def d = closed_def(CDPR_TRAJ_LEMNISCATE, a, a * CDPR_TRAJ_BERNOULLI_ASPECT);
    d.laps = 2;
    cdpr_trajectory *tr = make(&d);
    double L = cdpr_trajectory_length(tr);
    assert_rel(L, 2.0 * 2.0 * varpi() * a, 1e-13);
    assert_rel(L, 2.0 * 5.2441151086 * a, 1e-10);
    cdpr_trajectory_destroy(tr);
}

/* The paper's run: planar figure-eight at z = 4 m about (0, 0, 4), half-width 4 m, 0.15 m/s. */
static void test_paper_lemniscate(void **state)
{
    (void)state;
    double a = 4.0, b = a * CDPR_TRAJ_BERNOULLI_ASPECT, V = 0.15, A = 0.05;
    cdpr_trajectory_def d = closed_def(CDPR_TRAJ_LEMNISCATE, a, b);
    d.hold_start = 5.0;
    cdpr_trajectory *tr = make(&d);
    double L = 2.0 * varpi() * a;
    assert_rel(cdpr_trajectory_duration(tr), 5.0 + motion_time(L, V, A), 1e-13);
    assert_vec_near(at(tr, 0.0).p, cdpr_v3(0.0, 0.0, 4.0), 1e-15);
    assert_vec_near(at(tr, 3.0).p, cdpr_v3(0.0, 0.0, 4.0), 1e-15);
    /* by symmetry: the tip of the first lobe (a, 0) at L/4, the crossing at L/2, the other tip at 3L/4 */
    assert_vec_near(at(tr, cruise_time(0.25 * L, 5.0, V, A)).p, cdpr_v3(a, 0.0, 4.0), 1e-11);
    assert_vec_near(at(tr, cruise_time(0.50 * L, 5.0, V, A)).p, cdpr_v3(0.0, 0.0, 4.0), 1e-11);
    assert_vec_near(at(tr, cruise_time(0.75 * L, 5.0, V, A)).p, cdpr_v3(-a, 0.0, 4.0), 1e-11);
    /* every sample lies on r^2 = a^2 cos(2 phi), i.e. (x^2 + y^2)^2 = a^2 (x^2 - y^2), at z = 4; |y| <= b */
    double ymax = 0.0;
    for (int i = 0; i <= 20000; ++i) {
        cdpr_traj_sample s = at(tr, cdpr_trajectory_duration(tr) * i / 20000.0);
        double x = s.p.x, y = s.p.y, r2 = x * x + y * y;
        assert_near(r2 * r2, a * a * (x * x - y * y), 1e-10);
        assert_near(s.p.z, 4.0, 0.0);
        ymax = fmax(ymax, fabs(y));
        assert_true(s.speed <= V * (1.0 + 1e-14));
    }
    assert_true(ymax <= b + 1e-12 && ymax > b - 1e-6);
    cdpr_trajectory_destroy(tr);
}

static void test_lemniscate_stretched(void **state)
{
    (void)state;
    /* half-width 4 m, half-height 3 m: |x| reaches 4, |y| reaches 3 */
    cdpr_trajectory_def d = closed_def(CDPR_TRAJ_LEMNISCATE, 4.0, 3.0);
    d.center = cdpr_v3(1.0, -2.0, 5.0);
    cdpr_trajectory *tr = make(&d);
    double xmax = 0.0, ymax = 0.0, T = cdpr_trajectory_duration(tr);
    for (int i = 0; i <= 40000; ++i) {
        cdpr_traj_sample s = at(tr, T * i / 40000.0);
        xmax = fmax(xmax, fabs(s.p.x - 1.0));
        ymax = fmax(ymax, fabs(s.p.y + 2.0));
    }
    assert_true(xmax <= 4.0 + 1e-12 && xmax > 4.0 - 1e-6);
    assert_true(ymax <= 3.0 + 1e-12 && ymax > 3.0 - 1e-6);
    assert_vec_near(at(tr, 0.0).p, d.center, 1e-15);
    assert_vec_near(at(tr, T).p, d.center, 1e-11);
    cdpr_vec3 zero = cdpr_v3(0.0, 0.0, 0.0);
    assert_vec_near(at(tr, 0.0).v, zero, 0.0);
    assert_vec_near(at(tr, 0.0).a, zero, 0.0);
    assert_vec_near(at(tr, T).v, zero, 0.0);
    assert_vec_near(at(tr, T).a, zero, 0.0);
    cdpr_trajectory_destroy(tr);
}

/* ---- 3D closed curve ---- */

/* An ellipse rx x ry with a vertical sine of amplitude A over `laps` laps. */
static void check_vertical_sine(double rx, double ry, double A, int laps)
{
    cdpr_trajectory_def d = closed_def(CDPR_TRAJ_ELLIPSE, rx, ry);
    d.z_amplitude = A;
    d.laps = laps;
    cdpr_trajectory *tr = make(&d);
    double S = cdpr_trajectory_length(tr), T = cdpr_trajectory_duration(tr);
    double Sigma = laps * ellipse_series(rx, ry);
    /* independent lengths from chords of dense samples, Richardson-extrapolated (error O(N^-2)) */
    double L3[2], L2[2];
    for (int r = 0; r < 2; ++r) {
        int N = 20000 << r;
        cdpr_traj_sample prev = at(tr, 0.0);
        L3[r] = L2[r] = 0.0;
        for (int i = 1; i <= N; ++i) {
            cdpr_traj_sample s = at(tr, T * i / N);
            cdpr_vec3 dp = cdpr_v3_sub(s.p, prev.p);
            L3[r] += cdpr_v3_norm(dp);
            L2[r] += hypot(dp.x, dp.y);
            /* z = cz + A sin(2 pi s / S), s the travelled 3D length */
            assert_near(s.p.z, 4.0 + A * sin(2.0 * PI * s.s / S), 1e-12);
            /* the speed along the 3D path is the profile's */
            assert_near(cdpr_v3_norm(s.v), s.speed, 1e-14);
            prev = s;
        }
    }
    assert_rel((4.0 * L3[1] - L3[0]) / 3.0, S, 1e-10);
    assert_rel((4.0 * L2[1] - L2[0]) / 3.0, Sigma, 1e-10);
    /* S solves S mean(sqrt(1 - k^2 cos^2)) = Sigma with k = 2 pi A / S; the mean is 2 E(k) / pi,
     * summed here from its power series sum c_n^2 k^2n / (1 - 2n), c_n = (2n-1)!! / (2n)!! */
    double lo = fmax(Sigma, 2.0 * PI * fabs(A)), hi = Sigma + 4.0 * fabs(A); /* bisection bracket */
    for (int it = 0; it < 200; ++it) {
        double Sm = 0.5 * (lo + hi), k2 = pow(2.0 * PI * A / Sm, 2.0), c = 1.0, kn = 1.0, mean = 1.0;
        for (int n = 1; n < 400; ++n) {
            c *= (2.0 * n - 1.0) / (2.0 * n);
            kn *= k2;
            mean += c * c * kn / (1.0 - 2.0 * n);
        }
        if (Sm * mean < Sigma)
            lo = Sm;
        else
            hi = Sm;
    }
    double Sref = 0.5 * (lo + hi);
    assert_rel(S, Sref, 1e-13);
    cdpr_trajectory_destroy(tr);
}

static void test_vertical_sine(void **state)
{
    (void)state;
    check_vertical_sine(2.0, 1.5, 0.4, 2);
    /* 4.2 m on a 22.1 m ellipse: S = 29.48 m, k = 0.895, climbing at up to 63.5 degrees (limit 64) */
    check_vertical_sine(4.0, 3.0, 4.2, 1);
    check_vertical_sine(4.0, 3.0, -1.0, 1);
}

/* ---- polylines ---- */

static void test_polyline_square(void **state)
{
    (void)state;
    /* 4 m, 3 m, 4 m with two 90-degree corners blended at R = 0.5 m:
     * length = 11 - 4 R + 2 (pi/2) R; each blend cuts R from both of its segments */
    cdpr_vec3 W[] = {{0, 0, 4}, {4, 0, 4}, {4, 3, 4}, {0, 3, 4}};
    double R = 0.5, V = 0.15, A = 0.05;
    cdpr_trajectory_def d = cdpr_default_trajectory_def();
    d.kind = CDPR_TRAJ_POLYLINE;
    d.waypoints = W;
    d.n_waypoints = 4;
    d.blend_radius = R;
    d.hold_end = 1.0;
    cdpr_trajectory *tr = make(&d);
    double L = 11.0 - 4.0 * R + PI * R;
    assert_rel(cdpr_trajectory_length(tr), L, 1e-14);
    double T = cdpr_trajectory_duration(tr);
    assert_rel(T, motion_time(L, V, A) + 1.0, 1e-14);
    assert_vec_near(at(tr, 0.0).p, W[0], 0.0);
    assert_vec_near(at(tr, T).p, W[3], 1e-12);
    assert_vec_near(at(tr, T - 0.5).p, W[3], 1e-12);
    /* the arc's midpoint is R (sqrt 2 - 1) from the corner; it is at s = 4 - R + pi R / 4 */
    cdpr_traj_sample mid = at(tr, cruise_time(4.0 - R + 0.25 * PI * R, 0.0, V, A));
    assert_near(dist(mid.p, W[1]), R * (sqrt(2.0) - 1.0), 1e-12);
    assert_vec_near(mid.p, cdpr_v3(4.0 - R + R / sqrt(2.0), R - R / sqrt(2.0), 4.0), 1e-12);
    /* every point is on a segment or within R of a corner */
    for (int i = 0; i <= 20000; ++i) {
        cdpr_vec3 p = at(tr, T * i / 20000.0).p;
        double on_seg = fmin(fmin(fabs(p.y), fabs(p.x - 4.0)), fabs(p.y - 3.0));
        double near_corner = fmin(dist(p, W[1]), dist(p, W[2]));
        assert_near(p.z, 4.0, 0.0);
        assert_true(on_seg <= 1e-12 || near_corner <= R + 1e-12);
    }
    /* circular blends are tangent- but not curvature-continuous: entering the arc at cruise
     * speed, the acceleration jumps from 0 to V^2 / R towards the arc's centre (4 - R, R) */
    double tj = cruise_time(4.0 - R, 0.0, V, A);
    cdpr_traj_sample before = at(tr, tj - 1e-9), after = at(tr, tj + 1e-9);
    assert_near(cdpr_v3_norm(before.a), 0.0, 1e-15);
    assert_vec_near(after.a, cdpr_v3(0.0, V * V / R, 0.0), 1e-9);
    assert_vec_near(after.v, before.v, 1e-9);
    cdpr_trajectory_destroy(tr);
}

static void test_polyline_shrink_and_sharp(void **state)
{
    (void)state;
    /* middle segment 0.4 m: each corner may take 0.2 m of it, so R shrinks from 0.5 to 0.2 */
    cdpr_vec3 W[] = {{0, 0, 0}, {1, 0, 0}, {1, 0.4, 0}, {2, 0.4, 0}};
    cdpr_trajectory_def d = cdpr_default_trajectory_def();
    d.kind = CDPR_TRAJ_POLYLINE;
    d.waypoints = W;
    d.n_waypoints = 4;
    d.blend_radius = 0.5;
    cdpr_trajectory *tr = make(&d);
    assert_rel(cdpr_trajectory_length(tr), 2.4 - 4.0 * 0.2 + PI * 0.2, 1e-14);
    cdpr_trajectory_destroy(tr);

    /* a 120-degree turn: the tangent points stay R from the corner, so the arc radius is
     * R / tan(60 deg) and its length (R / sqrt 3)(2 pi / 3) */
    cdpr_vec3 W2[] = {{0, 0, 1}, {2, 0, 1}, {1, sqrt(3.0), 1}};
    d.waypoints = W2;
    d.n_waypoints = 3;
    d.blend_radius = 0.3;
    tr = make(&d);
    double r = 0.3 / sqrt(3.0);
    assert_rel(cdpr_trajectory_length(tr), 4.0 - 2.0 * 0.3 + r * 2.0 * PI / 3.0, 1e-14);
    double T = cdpr_trajectory_duration(tr);
    for (int i = 0; i <= 5000; ++i) {
        cdpr_vec3 p = at(tr, T * i / 5000.0).p;
        /* distance to the line through W2[1], W2[2]: |cross| / |dir| */
        cdpr_vec3 q = cdpr_v3_sub(p, W2[1]), e = cdpr_v3(-0.5, 0.5 * sqrt(3.0), 0.0);
        double on_seg = fmin(fabs(p.y), cdpr_v3_norm(cdpr_v3_cross(q, e)));
        assert_true(on_seg <= 1e-12 || dist(p, W2[1]) <= 0.3 + 1e-12);
    }
    assert_vec_near(at(tr, T).p, W2[2], 1e-12);
    cdpr_trajectory_destroy(tr);

    /* a corner in a vertical plane, 90 degrees: length 2 + sqrt 2 - 2 R + pi R / 2 */
    cdpr_vec3 W3[] = {{0, 0, 4}, {2, 0, 4}, {2, 1, 5}};
    d.waypoints = W3;
    d.blend_radius = 0.25;
    tr = make(&d);
    assert_rel(cdpr_trajectory_length(tr), 2.0 + sqrt(2.0) - 0.5 + 0.125 * PI, 1e-14);
    cdpr_trajectory_destroy(tr);
}

/* ---- profile ---- */

/* Dense sampling: |v| never above V, tangential acceleration never above A, both reached. */
static void check_limits(const cdpr_trajectory *tr, double V, double A, double v_peak)
{
    double T = cdpr_trajectory_duration(tr), vmax = 0.0, atmax = 0.0;
    for (int i = 0; i <= 100000; ++i) {
        cdpr_traj_sample s = at(tr, T * i / 100000.0);
        double sp = cdpr_v3_norm(s.v);
        assert_near(sp, s.speed, 1e-14);
        assert_true(sp <= V * (1.0 + 1e-14));
        double at_ = sp > 0.0 ? cdpr_v3_dot(s.a, s.v) / sp : 0.0;
        assert_true(fabs(at_) <= A * (1.0 + 1e-12));
        vmax = fmax(vmax, sp);
        atmax = fmax(atmax, fabs(at_));
    }
    assert_near(vmax, v_peak, 1e-9 * v_peak);
    assert_near(atmax, A, 1e-6 * A);
}

static void test_profile_limits(void **state)
{
    (void)state;
    cdpr_trajectory_def d = closed_def(CDPR_TRAJ_LEMNISCATE, 4.0, 3.0);
    d.max_speed = 0.2;
    d.max_accel = 0.08;
    cdpr_trajectory *tr = make(&d);
    check_limits(tr, 0.2, 0.08, 0.2);
    cdpr_trajectory_destroy(tr);

    /* a 0.2 m line is shorter than 2 V^2 / A = 0.9 m: the speed peaks at sqrt(A L / 2) at the middle */
    cdpr_vec3 W[] = {{0, 0, 4}, {0.2, 0, 4}};
    d = cdpr_default_trajectory_def();
    d.kind = CDPR_TRAJ_POLYLINE;
    d.waypoints = W;
    d.n_waypoints = 2;
    d.hold_start = 1.0;
    tr = make(&d);
    double Vp = sqrt(0.5 * 0.05 * 0.2);
    assert_rel(cdpr_trajectory_duration(tr), 1.0 + 4.0 * Vp / 0.05, 1e-14);
    cdpr_traj_sample m = at(tr, 1.0 + 2.0 * Vp / 0.05);
    assert_near(m.speed, Vp, 1e-15);
    assert_near(m.s, 0.1, 1e-15);
    assert_vec_near(m.a, cdpr_v3(0.0, 0.0, 0.0), 1e-15);
    check_limits(tr, 0.15, 0.05, Vp);
    cdpr_trajectory_destroy(tr);
}

/* Accelerating from rest: sddot = A sin^2(pi t / Ta), Ta = 2 V / A, by hand at t = Ta / 4 and Ta / 2. */
static void test_profile_formula(void **state)
{
    (void)state;
    cdpr_vec3 W[] = {{0, 0, 0}, {10, 0, 0}};
    cdpr_trajectory_def d = cdpr_default_trajectory_def();
    d.kind = CDPR_TRAJ_POLYLINE;
    d.waypoints = W;
    d.n_waypoints = 2;
    cdpr_trajectory *tr = make(&d);
    double V = 0.15, A = 0.05, Ta = 2.0 * V / A; /* 6 s */
    cdpr_traj_sample q = at(tr, 0.25 * Ta), h = at(tr, 0.5 * Ta), e = at(tr, Ta);
    assert_near(q.a.x, 0.5 * A, 1e-15);
    assert_near(q.speed, A * (Ta / 8.0 - Ta / (4.0 * PI)), 1e-15);
    assert_near(q.s, A * (Ta * Ta / 64.0 - Ta * Ta / (8.0 * PI * PI)), 1e-15);
    assert_near(h.a.x, A, 1e-15);
    assert_near(h.speed, 0.5 * V, 1e-15);
    assert_near(e.speed, V, 1e-15);
    assert_near(e.s, V * V / A, 1e-14);
    cdpr_traj_sample z = at(tr, 0.0), f = at(tr, cdpr_trajectory_duration(tr));
    assert_vec_near(z.v, cdpr_v3(0, 0, 0), 0.0);
    assert_vec_near(z.a, cdpr_v3(0, 0, 0), 0.0);
    assert_vec_near(f.v, cdpr_v3(0, 0, 0), 0.0);
    assert_vec_near(f.a, cdpr_v3(0, 0, 0), 0.0);
    assert_vec_near(f.p, W[1], 0.0);
    cdpr_trajectory_destroy(tr);
}

/* ---- derivatives against finite differences, continuity ---- */

/* Fourth-order central difference (-f(t+2h) + 8 f(t+h) - 8 f(t-h) + f(t-2h)) / 12h of p (which = 0)
 * or v (which = 1). */
static cdpr_vec3 fd4(const cdpr_trajectory *tr, double t, double h, int which)
{
    cdpr_vec3 f[4];
    const double off[4] = {-2.0, -1.0, 1.0, 2.0};
    for (int i = 0; i < 4; ++i) {
        cdpr_traj_sample s = at(tr, t + off[i] * h);
        f[i] = which ? s.v : s.p;
    }
    cdpr_vec3 d = cdpr_v3_axpy(cdpr_v3_sub(f[0], f[3]), 8.0, cdpr_v3_sub(f[2], f[1]));
    return cdpr_v3_scale(d, 1.0 / (12.0 * h));
}

/* v against the difference of p, a against that of v, at n + 1 times in [t0, t1]. With h = 1e-4 s
 * the truncation error is ~1e-12 (and ~1e-11 where the profile's snap steps); rounding ~1e-10. */
static void check_fd(const cdpr_trajectory *tr, double t0, double t1, int n, int check_accel)
{
    const double h = 1e-4;
    for (int i = 0; i <= n; ++i) {
        double t = t0 + (t1 - t0) * i / n;
        cdpr_traj_sample s = at(tr, t);
        assert_vec_near(s.v, fd4(tr, t, h, 0), 1e-9);
        if (check_accel) assert_vec_near(s.a, fd4(tr, t, h, 1), 1e-9);
    }
}

static void test_finite_differences(void **state)
{
    (void)state;
    cdpr_trajectory_def defs[5];
    defs[0] = closed_def(CDPR_TRAJ_ELLIPSE, 4.0, 3.0);
    defs[0].hold_start = 2.0;
    defs[0].phase = -1.0;
    defs[1] = closed_def(CDPR_TRAJ_LEMNISCATE, 4.0, 4.0 * CDPR_TRAJ_BERNOULLI_ASPECT);
    defs[1].max_speed = 0.5;
    defs[1].max_accel = 0.3;
    defs[2] = closed_def(CDPR_TRAJ_ELLIPSE, 1.0, 0.25); /* tight ends: curvature radius 1/16 m */
    defs[2].z_amplitude = 0.3;
    defs[2].max_speed = 0.3;
    defs[3] = closed_def(CDPR_TRAJ_LEMNISCATE, 3.0, 2.0);
    defs[3].z_amplitude = -0.5;
    defs[3].laps = 2;
    defs[4] = closed_def(CDPR_TRAJ_ELLIPSE, 4.0, 3.0); /* climbing at up to 63.5 degrees, near the limit */
    defs[4].z_amplitude = 4.2;
    for (int k = 0; k < 5; ++k) {
        cdpr_trajectory *tr = make(&defs[k]);
        check_fd(tr, 0.0, cdpr_trajectory_duration(tr), 3000, 1);
        cdpr_trajectory_destroy(tr);
    }
    /* polyline: on the straight parts and inside the arc, away from the joints at s = 3.5 and
     * 3.5 + pi/4 where the acceleration jumps by design (see test_polyline_square) */
    cdpr_vec3 W[] = {{0, 0, 4}, {4, 0, 4}, {4, 3, 5}};
    cdpr_trajectory_def d = cdpr_default_trajectory_def();
    d.kind = CDPR_TRAJ_POLYLINE;
    d.waypoints = W;
    d.n_waypoints = 3;
    cdpr_trajectory *tr = make(&d);
    double T = cdpr_trajectory_duration(tr);
    /* the turn from (1, 0, 0) to (0, 3, 1)/sqrt(10) is 90 degrees: arc of radius 0.5 m, length pi/4 */
    double phi = 0.5 * PI, tj0 = cruise_time(3.5, 0.0, 0.15, 0.05), tj1 = cruise_time(3.5 + 0.5 * phi, 0.0, 0.15, 0.05);
    check_fd(tr, 0.0, tj0 - 0.01, 500, 1);
    check_fd(tr, tj0 + 0.01, tj1 - 0.01, 500, 1);
    check_fd(tr, tj1 + 0.01, T, 500, 1);
    cdpr_trajectory_destroy(tr);
}

/* Max |a(t + dt) - a(t)| over the whole motion: ~ (max jerk) dt if a is continuous, but at least
 * the size of any jump. Shrinking dt tenfold must shrink it about tenfold. */
static double max_accel_step(const cdpr_trajectory *tr, double dt)
{
    double T = cdpr_trajectory_duration(tr), worst = 0.0;
    cdpr_vec3 prev = at(tr, 0.0).a;
    for (double t = dt; t <= T; t += dt) {
        cdpr_vec3 a = at(tr, t).a;
        worst = fmax(worst, dist(a, prev));
        prev = a;
    }
    return worst;
}

static void test_acceleration_continuous(void **state)
{
    (void)state;
    cdpr_trajectory_def defs[3];
    defs[0] = closed_def(CDPR_TRAJ_LEMNISCATE, 4.0, 4.0 * CDPR_TRAJ_BERNOULLI_ASPECT);
    defs[1] = closed_def(CDPR_TRAJ_ELLIPSE, 1.0, 0.25);
    defs[1].z_amplitude = 0.3;
    defs[2] = closed_def(CDPR_TRAJ_LEMNISCATE, 3.0, 2.0);
    defs[2].z_amplitude = 0.5;
    defs[2].max_speed = 0.4;
    defs[2].max_accel = 0.2;
    for (int k = 0; k < 3; ++k) {
        cdpr_trajectory *tr = make(&defs[k]);
        double coarse = max_accel_step(tr, 0.01), fine = max_accel_step(tr, 0.001);
        assert_true(coarse > 0.0);
        assert_true(fine < 0.12 * coarse && fine > 0.08 * coarse);
        cdpr_trajectory_destroy(tr);
    }
}

/* ---- validation ---- */

typedef struct issues {
    int n;
    char path[16][96];
} issues;

static void collect(void *user, const char *path, const char *message)
{
    issues *is = user;
    assert_true(strlen(message) > 0);
    if (is->n < 16) snprintf(is->path[is->n], sizeof is->path[0], "%s", path);
    is->n++;
}

static void expect_single(const cdpr_trajectory_def *d, const char *path)
{
    issues is;
    memset(&is, 0, sizeof is);
    int n = cdpr_trajectory_validate(d, "trajectory", collect, &is);
    if (n != 1 || strcmp(is.path[0], path) != 0)
        print_error("expected one issue at %s, got %d (first %s)\n", path, n, n ? is.path[0] : "-");
    assert_int_equal(n, 1);
    assert_string_equal(is.path[0], path);
    cdpr_trajectory *tr = (cdpr_trajectory *)&is; /* must be reset to NULL */
    char err[256];
    assert_int_equal(cdpr_trajectory_create(d, &tr, err, sizeof err), CDPR_ERR_INPUT);
    assert_null(tr);
    assert_true(strncmp(err, path, strlen(path)) == 0 && err[strlen(path)] == ':');
}

static void test_validation(void **state)
{
    (void)state;
    cdpr_vec3 W[] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 0}, {2, 1, 0}};
    cdpr_trajectory_def base = closed_def(CDPR_TRAJ_ELLIPSE, 4.0, 3.0), d;
    assert_int_equal(cdpr_trajectory_validate(&base, "trajectory", NULL, NULL), 0);
    d = base, d.max_speed = 0.0, expect_single(&d, "trajectory.max_speed");
    d = base, d.max_speed = (double)NAN, expect_single(&d, "trajectory.max_speed");
    d = base, d.max_accel = -1.0, expect_single(&d, "trajectory.max_accel");
    d = base, d.max_accel = (double)INFINITY, expect_single(&d, "trajectory.max_accel");
    d = base, d.radius_x = 0.0, expect_single(&d, "trajectory.radius_x");
    d = base, d.radius_y = -2.0, expect_single(&d, "trajectory.radius_y");
    d = base, d.laps = 0, expect_single(&d, "trajectory.laps");
    d = base, d.hold_start = -1.0, expect_single(&d, "trajectory.hold_start");
    d = base, d.hold_end = (double)NAN, expect_single(&d, "trajectory.hold_end");
    d = base, d.center.y = (double)INFINITY, expect_single(&d, "trajectory.center");
    d = base, d.phase = (double)NAN, expect_single(&d, "trajectory.phase");
    d = base, d.kind = (cdpr_traj_kind)7, expect_single(&d, "trajectory.kind");
    /* horizontal length 22.1 m (4:3 ellipse): 10 m of vertical amplitude is far too steep */
    d = base, d.z_amplitude = 10.0, expect_single(&d, "trajectory.z_amplitude");
    /* the limit is 0.9 Sigma / (2 pi 2E(0.9)/pi) = 0.19203 Sigma = 4.2445 m for Sigma = 22.1035 m */
    d = base, d.z_amplitude = 4.2;
    assert_int_equal(cdpr_trajectory_validate(&d, "trajectory", NULL, NULL), 0);
    d = base, d.z_amplitude = -4.3, expect_single(&d, "trajectory.z_amplitude");
    d = closed_def(CDPR_TRAJ_LEMNISCATE, 4.0, 0.0), expect_single(&d, "trajectory.radius_y");

    cdpr_trajectory_def poly = cdpr_default_trajectory_def();
    poly.kind = CDPR_TRAJ_POLYLINE;
    poly.waypoints = W;
    poly.n_waypoints = 3;
    assert_int_equal(cdpr_trajectory_validate(&poly, "trajectory", NULL, NULL), 0);
    d = poly, d.n_waypoints = 1, expect_single(&d, "trajectory.waypoints");
    d = poly, d.n_waypoints = CDPR_TRAJ_MAX_WAYPOINTS + 1, expect_single(&d, "trajectory.waypoints");
    d = poly, d.waypoints = NULL, expect_single(&d, "trajectory.waypoints");
    /* field paths are 1-based, as everywhere a user reads them: W[3] (0-based) repeats W[2] */
    d = poly, d.n_waypoints = 5, expect_single(&d, "trajectory.waypoints[4]"); /* repeats [3] */
    d = poly, d.blend_radius = 0.0, expect_single(&d, "trajectory.blend_radius");
    d = poly, d.z_amplitude = 0.5, expect_single(&d, "trajectory.z_amplitude");
    cdpr_vec3 Wn[] = {{0, 0, 0}, {1, 0, (double)NAN}, {2, 0, 0}};
    d = poly, d.waypoints = Wn, expect_single(&d, "trajectory.waypoints[2]");
    cdpr_vec3 Wr[] = {{0, 0, 0}, {1, 0, 0}, {0.5, 0, 0}}; /* turns back at the second waypoint */
    d = poly, d.waypoints = Wr, expect_single(&d, "trajectory.waypoints[2]");
    /* holds need no speed, and an empty prefix leaves bare field names */
    d = cdpr_default_trajectory_def(), d.max_speed = 0.0;
    assert_int_equal(cdpr_trajectory_validate(&d, "trajectory", NULL, NULL), 0);
    issues is;
    memset(&is, 0, sizeof is);
    d = base, d.max_speed = -1.0, d.radius_x = (double)NAN, d.laps = -3;
    assert_int_equal(cdpr_trajectory_validate(&d, "", collect, &is), 3);
    assert_string_equal(is.path[0], "max_speed");
    assert_string_equal(is.path[1], "radius_x");
    assert_string_equal(is.path[2], "laps");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kind_names),
        cmocka_unit_test(test_hold),
        cmocka_unit_test(test_circle),
        cmocka_unit_test(test_ellipse_length),
        cmocka_unit_test(test_lemniscate_length),
        cmocka_unit_test(test_paper_lemniscate),
        cmocka_unit_test(test_lemniscate_stretched),
        cmocka_unit_test(test_vertical_sine),
        cmocka_unit_test(test_polyline_square),
        cmocka_unit_test(test_polyline_shrink_and_sharp),
        cmocka_unit_test(test_profile_limits),
        cmocka_unit_test(test_profile_formula),
        cmocka_unit_test(test_finite_differences),
        cmocka_unit_test(test_acceleration_continuous),
        cmocka_unit_test(test_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

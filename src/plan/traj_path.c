/* traj_path.c — the geometric paths of a trajectory, parameterised by arc length.
 *
 * Closed curves. A curve c(u) (ellipse or lemniscate, u in rad) has an analytic speed |c'(u)|, so
 * its horizontal arc length sigma(u) is an integral computed by adaptive Gauss-Legendre quadrature.
 * The inverse u(sigma) is tabulated for one lap: at every node we know u, du/dsigma = 1/|c'| and
 * d2u/dsigma2 = -(c'.c'')/|c'|^4 exactly, so each interval carries a quintic Hermite polynomial
 * (C2 across nodes). Intervals are bisected in u until the polynomial matches u and du/dsigma at
 * interior check points to 1e-12 (position) and 1e-10 (relative slope). The unit tangent and the
 * curvature vector are then taken from the analytic c', c'' at the interpolated u, so the speed
 * along the path is exact by construction and the position error is that of u (below 1e-12 m).
 *
 * Vertical sine. z = cz + A sin(w s) with w = 2 pi / S and s the 3D arc length, S the 3D length.
 * A unit-speed 3D path needs dsigma/ds = sqrt(1 - (A w cos w s)^2), so sigma(s) is tabulated on a
 * uniform grid in s (same quintic Hermite scheme) and S solves S mean(sqrt(1 - k^2 cos^2)) = Sigma,
 * k = A w, Sigma the horizontal length; the mean over a period is computed by the trapezoidal rule,
 * which is spectrally accurate for smooth periodic integrands.
 *
 * Polylines. Straight pieces and circular blends are exactly arc-length parameterised.
 */
#include "plan/traj_path.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.283185307179586476925286766559
#define SQRT8 2.8284271247461900976033774484194

/* ---- small numerics ---- */

/* Quintic Hermite on [0, 1]: values f, first derivatives d, second derivatives e at both ends,
 * derivatives with respect to x where x = x0 + h t. c0..c5 are the coefficients in t; df is
 * f1 - f0, passed separately so that a tiny interval keeps its relative precision. */
static void quintic(double f0, double d0, double e0, double df, double d1, double e1, double h, double c[6])
{
    c[0] = f0;
    c[1] = h * d0;
    c[2] = 0.5 * h * h * e0;
    double F = df - c[1] - c[2];
    double D = h * d1 - c[1] - 2.0 * c[2];
    double E = h * h * e1 - 2.0 * c[2];
    c[3] = 10.0 * F - 4.0 * D + 0.5 * E;
    c[4] = -15.0 * F + 7.0 * D - E;
    c[5] = 6.0 * F - 3.0 * D + 0.5 * E;
}

static double horner5(const double c[6], double t)
{
    return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
}

static double horner5_dt(const double c[6], double t)
{
    return c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
}

/* Index i of the interval with x[i] <= v < x[i+1], clamped to [0, n-1]; x has n+1 entries.
 * Branch-free halving, O(log n). */
static size_t find_interval(const double *x, size_t n, double v)
{
    size_t lo = 0, len = n;
    while (len > 1) {
        size_t half = len / 2;
        lo = (x[lo + half] <= v) ? lo + half : lo;
        len -= half;
    }
    return lo;
}

/* 8-point Gauss-Legendre nodes and weights on [-1, 1]. */
static const double GL_X[4] = {0.18343464249564980494, 0.52553240991632898582, 0.79666647741362673959,
                               0.96028985649753623168};
static const double GL_W[4] = {0.36268378337836198297, 0.31370664587788728734, 0.22238103445337447054,
                               0.10122853629037625915};

/* ---- the closed curves ---- */

/* f = N / D with its first two derivatives (quotient rule); iD = 1 / D. */
static void quotient(double N, double N1, double N2, double iD, double D1, double D2, double out[3])
{
    double f = N * iD;
    double f1 = (N1 - f * D1) * iD;
    out[0] = f;
    out[1] = f1;
    out[2] = (N2 - 2.0 * f1 * D1 - f * D2) * iD;
}

/* Planar curve relative to the centre: c(u), c'(u), c''(u).
 * Ellipse:    x = ax cos u, y = ay sin u.
 * Lemniscate: x = ax sin u / (1 + cos^2 u), y = ay sin u cos u / (1 + cos^2 u); with ay = 2 sqrt(2) b
 *             the half-height is b, and ay = ax gives Bernoulli's curve (r^2 = a^2 cos 2 phi).
 *             u = 0 is the crossing point, heading to +x, +y. */
static inline void curve_at(const traj_closed *c, double u, double p[2], double d1[2], double d2[2])
{
    double sn = sin(u), cs = cos(u);
    if (!c->lemniscate) {
        p[0] = c->ax * cs, p[1] = c->ay * sn;
        d1[0] = -c->ax * sn, d1[1] = c->ay * cs;
        d2[0] = -c->ax * cs, d2[1] = -c->ay * sn;
        return;
    }
    double iD = 1.0 / (1.0 + cs * cs), D1 = -2.0 * cs * sn, D2 = -2.0 * (cs * cs - sn * sn);
    double fx[3], fy[3];
    quotient(sn, cs, -sn, iD, D1, D2, fx);
    quotient(sn * cs, cs * cs - sn * sn, -4.0 * sn * cs, iD, D1, D2, fy);
    p[0] = c->ax * fx[0], p[1] = c->ay * fy[0];
    d1[0] = c->ax * fx[1], d1[1] = c->ay * fy[1];
    d2[0] = c->ax * fx[2], d2[1] = c->ay * fy[2];
}

static double curve_speed(const traj_closed *c, double u)
{
    double p[2], d1[2], d2[2];
    curve_at(c, u, p, d1, d2);
    return sqrt(d1[0] * d1[0] + d1[1] * d1[1]);
}

static double gl8_speed(const traj_closed *c, double a, double b)
{
    double m = 0.5 * (a + b), r = 0.5 * (b - a), sum = 0.0;
    for (int i = 0; i < 4; ++i) sum += GL_W[i] * (curve_speed(c, m - r * GL_X[i]) + curve_speed(c, m + r * GL_X[i]));
    return r * sum;
}

/* Adaptive Gauss-Legendre: halves until two estimates agree to rounding level, relative to the
 * piece or, where the speed nearly vanishes, to the curve's size (1e-15 m per rad of u), so that
 * rounding noise at a slow point cannot drive the halving to its depth limit. */
static double arc_adapt(const traj_closed *c, double a, double b, double whole, int depth)
{
    double m = 0.5 * (a + b);
    double left = gl8_speed(c, a, m), right = gl8_speed(c, m, b), both = left + right;
    double tol = 4e-15 * fabs(both) + 1e-15 * fmax(c->ax, c->ay) * (b - a);
    if (depth >= 20 || fabs(both - whole) <= tol) return both;
    return arc_adapt(c, a, m, left, depth + 1) + arc_adapt(c, m, b, right, depth + 1);
}

/* Horizontal arc length between parameters a and b (a <= b), m. */
static double arc_length(const traj_closed *c, double a, double b)
{
    return arc_adapt(c, a, b, gl8_speed(c, a, b), 0);
}

static void closed_shape(const cdpr_trajectory_def *def, traj_closed *c)
{
    c->lemniscate = def->kind == CDPR_TRAJ_LEMNISCATE;
    c->ax = def->radius_x;
    c->ay = c->lemniscate ? SQRT8 * def->radius_y : def->radius_y;
    c->center = def->center;
    c->u0 = remainder(def->phase, TWO_PI); /* the curves are 2 pi periodic; a huge phase keeps its tables finite */
    c->laps = def->laps;
}

double traj_closed_lap_length(const cdpr_trajectory_def *def)
{
    traj_closed c;
    memset(&c, 0, sizeof c);
    closed_shape(def, &c);
    double sum = 0.0;
    for (int i = 0; i < 64; ++i)
        sum += arc_length(&c, c.u0 + TWO_PI * i / 64.0, c.u0 + TWO_PI * (i + 1) / 64.0);
    return sum;
}

/* ---- the u(sigma) table of one lap ---- */

typedef struct node {
    double u, du, ddu, speed; /* rad, rad/m, rad/m^2, m/rad */
    double h;                 /* m, arc length from the previous node (computed directly, not by
                               * differencing cumulative sums, so short intervals keep their precision) */
} node;

typedef struct node_buf {
    node *v;
    size_t n, cap;
} node_buf;

/* Most intervals per lap: a safety net for extreme shapes (the refinement stops there). */
#define TRAJ_MAX_INTERVALS ((size_t)1 << 18)

static node make_node(const traj_closed *c, double u, double h)
{
    double p[2], d1[2], d2[2];
    curve_at(c, u, p, d1, d2);
    double sp = sqrt(d1[0] * d1[0] + d1[1] * d1[1]);
    node n = {u, 1.0 / sp, -(d1[0] * d2[0] + d1[1] * d2[1]) / (sp * sp * sp * sp), sp, h};
    return n;
}

static int push_node(node_buf *b, node n)
{
    if (b->n == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 256;
        node *v = realloc(b->v, cap * sizeof *v);
        if (!v) return 0;
        b->v = v, b->cap = cap;
    }
    b->v[b->n++] = n;
    return 1;
}

/* The quintic of u over [a, b] in t = (sigma - sigma_a) / h, h = b->h. */
static void node_poly(const node *a, const node *b, double c[6])
{
    quintic(a->u, a->du, a->ddu, b->u - a->u, b->du, b->ddu, b->h, c);
}

/* Does the quintic through a and b reproduce u (to tol_pos in position) and du/dsigma (to 1e-10
 * relative) at three interior points? */
static int hermite_ok(const traj_closed *c, const node *a, const node *b, double tol_pos)
{
    double co[6];
    node_poly(a, b, co);
    for (int q = 1; q <= 3; ++q) {
        double u = a->u + 0.25 * q * (b->u - a->u);
        node m = make_node(c, u, arc_length(c, a->u, u));
        double t = m.h / b->h;
        double ui = horner5(co, t), dui = horner5_dt(co, t) / b->h;
        if (fabs(ui - u) * m.speed > tol_pos || fabs(dui * m.speed - 1.0) > 1e-10) return 0;
    }
    return 1;
}

/* Appends the nodes after a up to b, bisecting [a, b] in u where the quintic is not good enough. */
static int refine(const traj_closed *c, node a, node b, int depth, double tol_pos, node_buf *out)
{
    if (depth < 30 && out->n < TRAJ_MAX_INTERVALS && !hermite_ok(c, &a, &b, tol_pos)) {
        double um = 0.5 * (a.u + b.u);
        node m = make_node(c, um, arc_length(c, a.u, um));
        b.h = arc_length(c, um, b.u);
        return refine(c, a, m, depth + 1, tol_pos, out) && refine(c, m, b, depth + 1, tol_pos, out);
    }
    return push_node(out, b);
}

/* Bucket index over sigma: interval lookups start from the bucket's first interval. */
static cdpr_status build_buckets(traj_closed *c)
{
    c->n_bucket = c->n_iv;
    c->bucket_inv_w = (double)c->n_bucket / c->lap_len;
    c->bucket = malloc((c->n_bucket + 1) * sizeof *c->bucket);
    if (!c->bucket) return CDPR_ERR_NOMEM;
    for (size_t j = 0; j <= c->n_bucket; ++j)
        c->bucket[j] = (unsigned)find_interval(c->knot, c->n_iv, c->lap_len * (double)j / (double)c->n_bucket);
    return CDPR_OK;
}

static cdpr_status build_lap_table(traj_closed *c)
{
    enum { N0 = 64 };
    double scale = fmax(fabs(c->ax), fabs(c->ay));
    node_buf buf = {NULL, 0, 0};
    node a = make_node(c, c->u0, 0.0);
    int ok = push_node(&buf, a);
    for (int i = 0; ok && i < N0; ++i) {
        double ub = c->u0 + TWO_PI * (i + 1) / N0;
        node b = make_node(c, ub, arc_length(c, a.u, ub));
        ok = refine(c, a, b, 0, 1e-12 * scale, &buf);
        a = b;
    }
    if (!ok) {
        free(buf.v);
        return CDPR_ERR_NOMEM;
    }
    c->n_iv = buf.n - 1;
    c->knot = malloc(buf.n * sizeof *c->knot);
    c->coef = malloc(8 * c->n_iv * sizeof *c->coef);
    if (!c->knot || !c->coef) {
        free(buf.v);
        return CDPR_ERR_NOMEM;
    }
    double sig = 0.0;
    c->knot[0] = 0.0;
    for (size_t i = 0; i < c->n_iv; ++i) {
        double *k = c->coef + 8 * i;
        k[0] = sig;
        k[1] = 1.0 / buf.v[i + 1].h;
        node_poly(&buf.v[i], &buf.v[i + 1], k + 2);
        sig += buf.v[i + 1].h;
        c->knot[i + 1] = sig;
    }
    c->lap_len = sig;
    c->inv_lap_len = 1.0 / sig;
    free(buf.v);
    return build_buckets(c);
}

/* ---- the vertical sine ---- */

/* Mean of sqrt(1 - k^2 cos^2 x) over a period (trapezoidal rule, exact to rounding for k <= 0.9). */
static double climb_mean(double k)
{
    enum { N = 256 };
    double sum = 0.0;
    for (int j = 0; j < N; ++j) {
        double cs = cos(TWO_PI * j / N);
        sum += sqrt(1.0 - k * k * cs * cs);
    }
    return sum / N;
}

/* Largest k = A w accepted: the path climbs at most asin(0.9) = 64 degrees. */
#define TRAJ_K_MAX 0.9

double traj_z_amplitude_limit(double planar_len)
{
    return planar_len * TRAJ_K_MAX / (TWO_PI * climb_mean(TRAJ_K_MAX));
}

static double sigma_rate(const traj_closed *c, double s)
{
    double cs = cos(c->z_omega * s);
    return sqrt(1.0 - c->z_k2 * cs * cs);
}

static cdpr_status build_z_table(traj_closed *c, double amplitude)
{
    /* S lies between max(Sigma, 2 pi A) (k <= 1 there) and Sigma + 4A (the vertical travel is 4A);
     * S mean(k(S)) - Sigma increases with S */
    double A = fabs(amplitude), lo = fmax(c->planar_len, TWO_PI * A), hi = c->planar_len + 4.0 * A;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        double S = 0.5 * (lo + hi);
        if (S * climb_mean(TWO_PI * A / S) < c->planar_len)
            lo = S;
        else
            hi = S;
    }
    c->length = 0.5 * (lo + hi);
    c->has_z = 1;
    c->z_amp = amplitude;
    c->z_omega = TWO_PI / c->length;
    c->z_k2 = (amplitude * c->z_omega) * (amplitude * c->z_omega);
    c->n_z = 512;
    c->z_inv_h = (double)c->n_z / c->length;
    c->z_coef = malloc(6 * c->n_z * sizeof *c->z_coef);
    if (!c->z_coef) return CDPR_ERR_NOMEM;
    double h = c->length / (double)c->n_z, sig = 0.0;
    for (size_t i = 0; i < c->n_z; ++i) {
        double a = h * (double)i, b = a + h, m = 0.5 * (a + b), r = 0.5 * h, inc = 0.0;
        for (int q = 0; q < 4; ++q) inc += GL_W[q] * (sigma_rate(c, m - r * GL_X[q]) + sigma_rate(c, m + r * GL_X[q]));
        inc *= r;
        double ra = sigma_rate(c, a), rb = sigma_rate(c, b);
        double ea = c->z_k2 * c->z_omega * cos(c->z_omega * a) * sin(c->z_omega * a) / ra;
        double eb = c->z_k2 * c->z_omega * cos(c->z_omega * b) * sin(c->z_omega * b) / rb;
        quintic(sig, ra, ea, inc, rb, eb, h, c->z_coef + 6 * i);
        sig += inc;
    }
    return CDPR_OK;
}

cdpr_status traj_closed_build(const cdpr_trajectory_def *def, traj_closed *out)
{
    memset(out, 0, sizeof *out);
    closed_shape(def, out);
    cdpr_status st = build_lap_table(out);
    if (st != CDPR_OK) return st;
    out->planar_len = out->lap_len * out->laps;
    out->length = out->planar_len;
    if (def->z_amplitude != 0.0) return build_z_table(out, def->z_amplitude);
    return CDPR_OK;
}

void traj_closed_free(traj_closed *c)
{
    free(c->knot);
    free(c->coef);
    free(c->z_coef);
    free(c->bucket);
    c->knot = c->coef = c->z_coef = NULL;
    c->bucket = NULL;
}

/* Horizontal point at horizontal arc length sig: offset from the centre, unit tangent, curvature. */
static void planar_eval(const traj_closed *c, double sig, double p[2], double T[2], double K[2])
{
    int lap = (int)(sig * c->inv_lap_len);
    if (lap > c->laps - 1) lap = c->laps - 1;
    if (lap < 0) lap = 0;
    double sl = sig - lap * c->lap_len, x = sl * c->bucket_inv_w;
    size_t j = x > 0.0 ? (size_t)x : 0;
    if (j >= c->n_bucket) j = c->n_bucket - 1;
    /* the interval lies between those holding the bucket's ends; one more each side absorbs the
     * rounding of j */
    size_t lo = c->bucket[j], hi = c->bucket[j + 1] + 1;
    lo = lo > 0 ? lo - 1 : 0;
    hi = hi < c->n_iv ? hi : c->n_iv - 1;
    const double *k = c->coef + 8 * (lo + find_interval(c->knot + lo, hi - lo + 1, sl));
    double t = (sl - k[0]) * k[1];
    double u = horner5(k + 2, t) + TWO_PI * lap;
    double d1[2], d2[2];
    curve_at(c, u, p, d1, d2);
    /* 1/|c'|: the table's du/dsigma is within 1e-10 of it; two Newton steps for 1/sqrt(q) make
     * it exact to rounding without the latency of a square root and a division */
    double q = d1[0] * d1[0] + d1[1] * d1[1], inv = horner5_dt(k + 2, t) * k[1];
    inv = inv * (1.5 - 0.5 * q * inv * inv);
    inv = inv * (1.5 - 0.5 * q * inv * inv);
    if (!(fabs(q * inv * inv - 1.0) < 1e-14)) inv = 1.0 / sqrt(q); /* far outside the table only */
    T[0] = d1[0] * inv, T[1] = d1[1] * inv;
    double along = d2[0] * T[0] + d2[1] * T[1], inv2 = inv * inv;
    K[0] = (d2[0] - along * T[0]) * inv2;
    K[1] = (d2[1] - along * T[1]) * inv2;
}

void traj_closed_eval(const traj_closed *c, double s, traj_local *out)
{
    double sig = s, r1 = 1.0, r2 = 0.0, z = c->center.z, z1 = 0.0, z2 = 0.0;
    if (c->has_z) {
        double x = s * c->z_inv_h;
        size_t i = x > 0.0 ? (size_t)x : 0;
        if (i >= c->n_z) i = c->n_z - 1;
        sig = horner5(c->z_coef + 6 * i, x - (double)i);
        double w = c->z_omega * s, sn = sin(w), cs = cos(w);
        r1 = sqrt(1.0 - c->z_k2 * cs * cs);
        r2 = c->z_k2 * c->z_omega * cs * sn / r1;
        z += c->z_amp * sn;
        z1 = c->z_amp * c->z_omega * cs;
        z2 = -c->z_amp * c->z_omega * c->z_omega * sn;
    }
    double p[2], T[2], K[2];
    planar_eval(c, sig, p, T, K);
    out->p = cdpr_v3(c->center.x + p[0], c->center.y + p[1], z);
    out->d1 = cdpr_v3(T[0] * r1, T[1] * r1, z1);
    out->d2 = cdpr_v3(K[0] * r1 * r1 + T[0] * r2, K[1] * r1 * r1 + T[1] * r2, z2);
}

/* ---- polylines ---- */

static cdpr_vec3 unit(cdpr_vec3 v) { return cdpr_v3_scale(v, 1.0 / cdpr_v3_norm(v)); }

/* Turning angle (rad) and tangent distance (m) at interior waypoint i: the blend's tangent points
 * lie at most blend_radius from the corner, and take at most half of a segment shared with another
 * corner (all of the first and last segments). */
static void corner_geometry(const cdpr_trajectory_def *def, int i, double *angle, double *tangent)
{
    const cdpr_vec3 *W = def->waypoints;
    cdpr_vec3 a = cdpr_v3_sub(W[i], W[i - 1]), b = cdpr_v3_sub(W[i + 1], W[i]);
    double la = cdpr_v3_norm(a), lb = cdpr_v3_norm(b);
    double phi = atan2(cdpr_v3_norm(cdpr_v3_cross(a, b)), cdpr_v3_dot(a, b));
    *angle = phi;
    if (phi < 1e-12) {
        *tangent = 0.0;
        return;
    }
    double R = def->blend_radius, t = fmin(R * tan(0.5 * phi), R);
    t = fmin(t, i == 1 ? la : 0.5 * la);
    t = fmin(t, i == def->n_waypoints - 2 ? lb : 0.5 * lb);
    *tangent = t;
}

static void add_piece(traj_poly *p, traj_piece pc)
{
    p->s0[p->n] = p->length;
    p->piece[p->n++] = pc;
    p->length += pc.len;
}

static traj_piece arc_piece(const cdpr_trajectory_def *def, int i, double phi, double t)
{
    const cdpr_vec3 *W = def->waypoints;
    cdpr_vec3 din = unit(cdpr_v3_sub(W[i], W[i - 1])), dout = unit(cdpr_v3_sub(W[i + 1], W[i]));
    cdpr_vec3 n = unit(cdpr_v3_axpy(dout, -cdpr_v3_dot(din, dout), din));
    double R = t / tan(0.5 * phi);
    traj_piece pc;
    memset(&pc, 0, sizeof pc);
    pc.arc = 1;
    pc.radius = R;
    pc.len = R * phi;
    cdpr_vec3 start = cdpr_v3_axpy(W[i], -t, din);
    pc.p0 = cdpr_v3_axpy(start, R, n);
    pc.e1 = cdpr_v3_scale(n, -1.0);
    pc.e2 = din;
    return pc;
}

cdpr_status traj_poly_build(const cdpr_trajectory_def *def, traj_poly *out)
{
    memset(out, 0, sizeof *out);
    int n = def->n_waypoints;
    const cdpr_vec3 *W = def->waypoints;
    size_t cap = 2 * (size_t)n;
    out->s0 = malloc(cap * sizeof *out->s0);
    out->piece = malloc(cap * sizeof *out->piece);
    if (!out->s0 || !out->piece) return CDPR_ERR_NOMEM;
    double t_prev = 0.0, phi = 0.0, t_next = 0.0;
    for (int j = 0; j + 1 < n; ++j) {
        cdpr_vec3 seg = cdpr_v3_sub(W[j + 1], W[j]);
        double L = cdpr_v3_norm(seg);
        t_next = 0.0;
        if (j + 2 < n) corner_geometry(def, j + 1, &phi, &t_next);
        double len = L - t_prev - t_next;
        if (len > 1e-12 * L) {
            traj_piece pc;
            memset(&pc, 0, sizeof pc);
            pc.len = len;
            pc.e1 = cdpr_v3_scale(seg, 1.0 / L);
            pc.p0 = cdpr_v3_axpy(W[j], t_prev, pc.e1);
            add_piece(out, pc);
        }
        if (t_next > 0.0) add_piece(out, arc_piece(def, j + 1, phi, t_next));
        t_prev = t_next;
    }
    return CDPR_OK;
}

void traj_poly_free(traj_poly *p)
{
    free(p->s0);
    free(p->piece);
    p->s0 = NULL;
    p->piece = NULL;
}

void traj_poly_eval(const traj_poly *p, double s, traj_local *out)
{
    const traj_piece *pc = &p->piece[find_interval(p->s0, p->n, s)];
    double sl = s - p->s0[pc - p->piece];
    if (!pc->arc) {
        out->p = cdpr_v3_axpy(pc->p0, sl, pc->e1);
        out->d1 = pc->e1;
        out->d2 = cdpr_v3(0.0, 0.0, 0.0);
        return;
    }
    double th = sl / pc->radius, cs = cos(th), sn = sin(th);
    cdpr_vec3 radial = cdpr_v3_axpy(cdpr_v3_scale(pc->e1, cs), sn, pc->e2);
    out->p = cdpr_v3_axpy(pc->p0, pc->radius, radial);
    out->d1 = cdpr_v3_axpy(cdpr_v3_scale(pc->e1, -sn), cs, pc->e2);
    out->d2 = cdpr_v3_scale(radial, -1.0 / pc->radius);
}

/* distribution.c — tension distribution, wrench feasibility and capacity margin (cdpr/distribution.h). */
#include "cdpr/distribution.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/alg.h"

#define NMAX CDPR_TD_MAX_CABLES

struct cdpr_distribution {
    const cdpr_model *model;
    int n;
    cdpr_td_method method;
    double lo[NMAX], hi[NMAX], ref[NMAX], mid[NMAX], half[NMAX];
    double rho;
    double box[6];
    int bounded; /* every cable has a finite upper bound */
    double W[6 * NMAX]; /* scratch: the structure matrix of the last pose */
    /* row masks of the capacity margin's minors: masks[r][k] lists the masks below 2^r with k bits */
    unsigned char masks[7][7][20];
    int n_masks[7][7];
    unsigned char rows[64][6]; /* the set bits of each mask, ascending */
    /* the pivoted Cholesky factor of W W^T for the W being solved (set by the driver) */
    double fL[36];
    int fperm[6], frank, fvalid;
};

static const char *const method_names[] = {"closed-form", "improved-closed-form", "min-norm", "closest", "barycentre"};

const char *cdpr_td_method_name(cdpr_td_method m)
{
    return (unsigned)m < sizeof method_names / sizeof method_names[0] ? method_names[m] : "?";
}

int cdpr_td_method_from_name(const char *name, cdpr_td_method *out)
{
    for (unsigned k = 0; k < sizeof method_names / sizeof method_names[0]; ++k)
        if (!strcmp(name, method_names[k])) {
            *out = (cdpr_td_method)k;
            return 0;
        }
    return -1;
}

cdpr_distribution_def cdpr_default_distribution_def(void)
{
    cdpr_distribution_def d;
    memset(&d, 0, sizeof d);
    d.method = CDPR_TD_IMPROVED_CLOSED_FORM;
    return d;
}

cdpr_status cdpr_distribution_create(const cdpr_model *m, const cdpr_distribution_def *def, cdpr_distribution **out,
                                     char *err, size_t err_size)
{
    *out = NULL;
    int n = m->n_cables;
    if (n > NMAX) {
        snprintf(err, err_size, "robot.cables: the tension distribution handles at most %d cables, not %d", NMAX, n);
        return CDPR_ERR_INPUT;
    }
    if ((unsigned)def->method > CDPR_TD_BARYCENTRE) {
        snprintf(err, err_size, "method: unknown tension distribution method");
        return CDPR_ERR_INPUT;
    }
    cdpr_distribution *d = calloc(1, sizeof *d);
    if (!d) {
        snprintf(err, err_size, "out of memory");
        return CDPR_ERR_NOMEM;
    }
    d->model = m;
    d->n = n;
    d->method = def->method;
    d->bounded = 1;
    for (int i = 0; i < n; ++i) {
        double lo = def->f_min ? def->f_min[i] : m->cables[i].def.f_min;
        double hi = def->f_max ? def->f_max[i] : m->cables[i].def.f_max;
        if (!def->f_max && !(hi > 0.0)) hi = (double)INFINITY; /* force_max 0 = no bound */
        if (!(lo >= 0.0) || !(hi >= lo) || isnan(hi)) {
            snprintf(err, err_size, "robot.cables[%d]: tension bounds [%g, %g] N: need 0 <= f_min <= f_max", i + 1, lo, hi);
            free(d);
            return CDPR_ERR_INPUT;
        }
        d->lo[i] = lo;
        d->hi[i] = hi;
        if (!isfinite(hi)) d->bounded = 0;
        d->mid[i] = isfinite(hi) ? 0.5 * (lo + hi) : lo;
        d->half[i] = isfinite(hi) ? 0.5 * (hi - lo) : (double)INFINITY;
        d->ref[i] = def->reference ? def->reference[i] : 0.0;
    }
    if (!d->bounded && (def->method == CDPR_TD_CLOSED_FORM || def->method == CDPR_TD_IMPROVED_CLOSED_FORM ||
                        def->method == CDPR_TD_BARYCENTRE)) {
        snprintf(err, err_size, "method: %s needs a finite force_max on every cable", cdpr_td_method_name(def->method));
        free(d);
        return CDPR_ERR_INPUT;
    }
    double rho = def->moment_scale;
    if (!(rho > 0.0)) {
        rho = 0.0;
        for (int i = 0; i < n; ++i) rho = fmax(rho, cdpr_v3_norm(m->cables[i].distal_c));
        if (!(rho > 0.0)) rho = 1.0;
    }
    d->rho = rho;
    for (int k = 0; k < 6; ++k) d->box[k] = fabs(def->wrench_box[k]);
    for (int r = 1; r <= 6; ++r)
        for (unsigned mask = 1; mask < (1u << r); ++mask) {
            int k = 0;
            for (unsigned x = mask; x; x &= x - 1) ++k;
            d->masks[r][k][d->n_masks[r][k]++] = (unsigned char)mask;
        }
    for (unsigned mask = 1; mask < 64; ++mask) {
        int p = 0;
        for (int j = 0; j < 6; ++j)
            if (mask & (1u << j)) d->rows[mask][p++] = (unsigned char)j;
    }
    *out = d;
    return CDPR_OK;
}

void cdpr_distribution_destroy(cdpr_distribution *d) { free(d); }

void cdpr_distribution_bounds(const cdpr_distribution *d, int i, double *f_min, double *f_max)
{
    *f_min = d->lo[i];
    *f_max = d->hi[i];
}

double cdpr_distribution_moment_scale(const cdpr_distribution *d) { return d->rho; }

void cdpr_gravity_wrench(const cdpr_model *m, cdpr_pose pose, double w[6])
{
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_vec3 F = cdpr_v3_scale(m->gravity, m->mass);
    cdpr_vec3 M = cdpr_v3_cross(cdpr_m3_mul_v(R, m->platform.com), F);
    w[0] = F.x; w[1] = F.y; w[2] = F.z;
    w[3] = M.x; w[4] = M.y; w[5] = M.z;
}

/* ---- small helpers on W (6 x n, column i at W + 6 i) ---- */

/* Gram matrix of the selected columns: H = sum_{sel} w_i w_i^T. */
static void gram(int n, const double *W, const int *sel, double H[36])
{
    memset(H, 0, sizeof(double) * 36);
    for (int i = 0; i < n; ++i) {
        if (sel && !sel[i]) continue;
        const double *c = W + 6 * i;
        for (int a = 0; a < 6; ++a)
            for (int b = a; b < 6; ++b) H[6 * a + b] += c[a] * c[b];
    }
    for (int a = 0; a < 6; ++a)
        for (int b = 0; b < a; ++b) H[6 * a + b] = H[6 * b + a];
}

/* r = b - W f */
static void wrench_gap(int n, const double *W, const double *f, const double b[6], double r[6])
{
    for (int k = 0; k < 6; ++k) r[k] = b[k];
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 6; ++k) r[k] -= W[6 * i + k] * f[i];
}

static double norm_inf6(const double r[6])
{
    double m = 0.0;
    for (int k = 0; k < 6; ++k) m = fmax(m, fabs(r[k]));
    return m;
}

/* the attainable accuracy of W f: a few roundings of sum |W_ki f_i| */
static double wrench_tol(int n, const double *W, const double *f, const double b[6])
{
    double s = norm_inf6(b);
    for (int k = 0; k < 6; ++k) {
        double a = 0.0;
        for (int i = 0; i < n; ++i) a += fabs(W[6 * i + k] * f[i]);
        s = fmax(s, a);
    }
    return 64.0 * 2.220446049250313e-16 * s + 1e-300;
}

/* Relative pivot tolerance of the Gram matrices: singular values below 3e-7 of the largest count as zero. */
#define GRAM_RTOL 1e-13

/* Minimum-norm correction on the selected columns: f_sel += W_sel^T y with W_sel W_sel^T y = r (two
 * rounds on one factorisation, the second removing the first's rounding). Returns the rank of W_sel. */
static int correct(const cdpr_distribution *d, const double *W, const int *sel, const double b[6], double *f)
{
    int n = d->n;
    double H[36], Lw[36], r[6], y[6];
    int pw[6];
    const double *L = d->fL;
    const int *perm = d->fperm;
    int rank = d->frank;
    if (sel || !d->fvalid) {
        gram(n, W, sel, H);
        rank = cda_psd_factor(6, H, Lw, pw, GRAM_RTOL);
        L = Lw;
        perm = pw;
    }
    for (int round = 0; round < 2; ++round) {
        wrench_gap(n, W, f, b, r);
        cda_psd_apply(6, L, perm, rank, r, y);
        for (int i = 0; i < n; ++i) {
            if (sel && !sel[i]) continue;
            const double *c = W + 6 * i;
            f[i] += c[0] * y[0] + c[1] * y[1] + c[2] * y[2] + c[3] * y[3] + c[4] * y[4] + c[5] * y[5];
        }
    }
    return rank;
}

/* ---- methods ---- */

static int closed_form(const cdpr_distribution *d, const double *W, const double b[6], double *f)
{
    memcpy(f, d->mid, sizeof(double) * (size_t)d->n);
    return correct(d, W, NULL, b, f);
}

/* the largest bound violation among the selected cables (index, or -1 when none exceeds tol) */
static int worst_violation(const cdpr_distribution *d, const double *f, const int *sel, double tol, double *amount)
{
    int worst = -1;
    double big = tol;
    for (int i = 0; i < d->n; ++i) {
        if (sel && !sel[i]) continue;
        double v = fmax(d->lo[i] - f[i], f[i] - d->hi[i]);
        if (v > big) {
            big = v;
            worst = i;
        }
    }
    if (amount) *amount = worst >= 0 ? big : 0.0;
    return worst;
}

static int improved_closed_form(const cdpr_distribution *d, const double *W, const double b[6], int rank, double *f,
                                int *iterations)
{
    int n = d->n, sel[NMAX], free_count = n;
    for (int i = 0; i < n; ++i) sel[i] = 1;
    memcpy(f, d->mid, sizeof(double) * (size_t)n);
    for (int it = 0; it <= n; ++it) {
        *iterations = it + 1;
        for (int i = 0; i < n; ++i)
            if (sel[i]) f[i] = d->mid[i];
        correct(d, W, free_count == n ? NULL : sel, b, f);
        double r[6];
        wrench_gap(n, W, f, b, r);
        if (norm_inf6(r) > 1e3 * wrench_tol(n, W, f, b)) return -1; /* the free cables cannot balance */
        int worst = worst_violation(d, f, sel, 1e-9, NULL);
        if (worst < 0) return 0;
        f[worst] = f[worst] < d->lo[worst] ? d->lo[worst] : d->hi[worst];
        sel[worst] = 0;
        if (--free_count < rank) return -1;
    }
    return -1;
}

/* The QP min 1/2 |f - fr|^2 s.t. W f = b, lo <= f <= hi, by semismooth Newton on its dual
 * d(l) = sum_i [1/2 (f_i - fr_i)^2 - c_i f_i] + l.b with c = W^T l and f_i = clamp(fr_i + c_i). The dual
 * is concave and piecewise quadratic with gradient b - W f(l); once the set of cables strictly inside
 * their bounds stops changing, one Newton step is exact. Returns 0 (solved), 1 (proven infeasible: the
 * last y satisfies y.b > sum_i max(c_i lo_i, c_i hi_i) with c = W^T y, so no f in the bounds has
 * W f = b), 2 (undecided). cert receives the certificate direction (6). */
typedef struct qp_out {
    int iterations;
    double cert[6];
} qp_out;

static void dual_primal(const cdpr_distribution *d, const double *W, const double *fr, const double l[6], double *f,
                        int *sel)
{
    for (int i = 0; i < d->n; ++i) {
        const double *w = W + 6 * i;
        double c = fr[i] + w[0] * l[0] + w[1] * l[1] + w[2] * l[2] + w[3] * l[3] + w[4] * l[4] + w[5] * l[5];
        double v = c < d->lo[i] ? d->lo[i] : (c > d->hi[i] ? d->hi[i] : c);
        f[i] = v;
        if (sel) sel[i] = c > d->lo[i] && c < d->hi[i];
    }
}

static double dual_value(const cdpr_distribution *d, const double *W, const double *fr, const double l[6],
                         const double b[6], double *f)
{
    dual_primal(d, W, fr, l, f, NULL);
    double v = l[0] * b[0] + l[1] * b[1] + l[2] * b[2] + l[3] * b[3] + l[4] * b[4] + l[5] * b[5];
    for (int i = 0; i < d->n; ++i) {
        const double *w = W + 6 * i;
        double c = w[0] * l[0] + w[1] * l[1] + w[2] * l[2] + w[3] * l[3] + w[4] * l[4] + w[5] * l[5];
        double e = f[i] - fr[i];
        v += 0.5 * e * e - c * f[i];
    }
    return v;
}

/* y.b - sum_i max(c_i lo_i, c_i hi_i), c = W^T y: positive proves infeasibility */
static double farkas_gap(const cdpr_distribution *d, const double *W, const double y[6], const double b[6])
{
    double g = 0.0, scale = 0.0;
    for (int k = 0; k < 6; ++k) g += y[k] * b[k];
    scale = fabs(g);
    for (int i = 0; i < d->n; ++i) {
        const double *w = W + 6 * i;
        double c = w[0] * y[0] + w[1] * y[1] + w[2] * y[2] + w[3] * y[3] + w[4] * y[4] + w[5] * y[5];
        double s = c > 0.0 ? c * d->hi[i] : c * d->lo[i];
        if (c == 0.0) s = 0.0;
        g -= s;
        scale += fabs(s);
    }
    /* a margin over rounding so that a certificate is never claimed on noise */
    return g - 1e-9 * scale;
}

static int qp_solve(const cdpr_distribution *d, const double *W, const double b[6], const double *fr, double *f,
                    qp_out *q)
{
    int n = d->n, sel[NMAX];
    double l[6] = {0}, Hall[36], trace = 0.0;
    gram(n, W, NULL, Hall);
    for (int k = 0; k < 6; ++k) trace += Hall[7 * k];
    double mu = 1e-12 * (trace > 0.0 ? trace : 1.0);
    memset(q, 0, sizeof *q);
    double ftry[NMAX];
    for (int it = 0; it < 200; ++it) {
        q->iterations = it + 1;
        dual_primal(d, W, fr, l, f, sel);
        double g[6];
        wrench_gap(n, W, f, b, g);
        double gn = norm_inf6(g), tol = wrench_tol(n, W, f, b);
        if (gn <= tol) return 0;
        if (gn <= 1e-7 * (tol / (64.0 * 2.220446049250313e-16))) {
            /* near the solution the dual's changes are below its rounding and the line search stalls:
             * finish with the exact step on the free cables (f_F += W_F^T y, W_F W_F^T y = gap; two
             * rounds) and keep it when it stays in the bounds */
            memcpy(ftry, f, sizeof(double) * (size_t)n);
            correct(d, W, sel, b, ftry);
            double r[6];
            wrench_gap(n, W, ftry, b, r);
            int inside = 1;
            for (int i = 0; i < n && inside; ++i)
                inside = ftry[i] >= d->lo[i] - 1e-9 * (1.0 + fabs(d->lo[i])) && ftry[i] <= d->hi[i] + 1e-9 * (1.0 + fabs(d->hi[i]));
            if (inside && norm_inf6(r) <= 1e3 * wrench_tol(n, W, ftry, b)) {
                memcpy(f, ftry, sizeof(double) * (size_t)n);
                return 0;
            }
        }
        if (farkas_gap(d, W, l, b) > 0.0) {
            memcpy(q->cert, l, sizeof l);
            return 1;
        }
        /* Newton direction on the free cables (regularised: directions without a free cable move by
         * the gradient, scaled) */
        double H[36], step[6];
        gram(n, W, sel, H);
        for (int k = 0; k < 6; ++k) H[7 * k] += mu;
        if (cda_psd_solve(6, H, g, step, 1e-300) < 6) return 2;
        double slope = 0.0;
        for (int k = 0; k < 6; ++k) slope += g[k] * step[k];
        if (!(slope > 0.0)) return 2;
        double d0 = dual_value(d, W, fr, l, b, ftry), t = 1.0;
        int accepted = 0;
        for (int ls = 0; ls < 60; ++ls, t *= 0.5) {
            double lt[6];
            for (int k = 0; k < 6; ++k) lt[k] = l[k] + t * step[k];
            double dt = dual_value(d, W, fr, lt, b, ftry);
            if (dt >= d0 + 1e-4 * t * slope || (t == 1.0 && !isfinite(d0))) {
                memcpy(l, lt, sizeof l);
                accepted = 1;
                break;
            }
        }
        if (!accepted) {
            /* no ascent left at working precision: either solved to rounding, or an unbounded dual
             * whose certificate is the step itself */
            if (farkas_gap(d, W, step, b) > 0.0) {
                memcpy(q->cert, step, sizeof step);
                return 1;
            }
            dual_primal(d, W, fr, l, f, sel);
            wrench_gap(n, W, f, b, g);
            return norm_inf6(g) <= 1e3 * wrench_tol(n, W, f, b) ? 0 : 2;
        }
        /* an unbounded dual shows as a runaway multiplier along a fixed direction: the step */
        if (farkas_gap(d, W, step, b) > 0.0) {
            memcpy(q->cert, step, sizeof step);
            return 1;
        }
    }
    return 2;
}

/* Polygon clipping for the barycentre: the convex polygon p (k vertices, x/y interleaved) cut by the
 * half-plane a.x <= c; returns the new vertex count. */
static int clip(const double *p, int k, double ax, double ay, double c, double *out)
{
    int m = 0;
    for (int v = 0; v < k; ++v) {
        const double *P = p + 2 * v, *Q = p + 2 * ((v + 1) % k);
        double sp = ax * P[0] + ay * P[1] - c, sq = ax * Q[0] + ay * Q[1] - c;
        if (sp <= 0.0) {
            out[2 * m] = P[0];
            out[2 * m + 1] = P[1];
            ++m;
        }
        if ((sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0)) {
            double t = sp / (sp - sq);
            out[2 * m] = P[0] + t * (Q[0] - P[0]);
            out[2 * m + 1] = P[1] + t * (Q[1] - P[1]);
            ++m;
        }
    }
    return m;
}

/* Returns 0 (centroid found), 1 (empty polygon: no distribution), 4 (not applicable). */
static int barycentre(const cdpr_distribution *d, const double *W, const double b[6], double *f, int *rank_out)
{
    int n = d->n;
    double A[NMAX * 6], Q[NMAX * NMAX];
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 6; ++k) A[6 * i + k] = W[6 * i + k];
    int rank = cda_qr_full(n, 6, A, Q, 1e-10);
    *rank_out = rank;
    if (n - rank != 2) return 4;
    closed_form(d, W, b, f); /* a particular solution: f_p = f_m + W^+ (b - W f_m) */
    double fp[NMAX], Nv[NMAX][2];
    memcpy(fp, f, sizeof(double) * (size_t)n);
    double R = 1.0;
    for (int i = 0; i < n; ++i) {
        Nv[i][0] = Q[i * n + rank];
        Nv[i][1] = Q[i * n + rank + 1];
        R = fmax(R, fabs(d->hi[i]) + fabs(fp[i]));
    }
    R *= 4.0;
    /* the polygon of a = (a1, a2): lo_i <= fp_i + N_i a <= hi_i, from a square that contains it (N has
     * orthonormal columns, so |a| = |f - fp| <= sum of the bounds) */
    double buf[2][2 * (4 + 2 * NMAX + 4)];
    double sq[8] = {-R, -R, R, -R, R, R, -R, R};
    memcpy(buf[0], sq, sizeof sq);
    int k = 4, cur = 0;
    for (int i = 0; i < n && k > 0; ++i) {
        k = clip(buf[cur], k, Nv[i][0], Nv[i][1], d->hi[i] - fp[i], buf[1 - cur]);
        cur = 1 - cur;
        if (k == 0) break;
        k = clip(buf[cur], k, -Nv[i][0], -Nv[i][1], fp[i] - d->lo[i], buf[1 - cur]);
        cur = 1 - cur;
    }
    if (k == 0) return 1;
    /* area-weighted centroid (shoelace); a degenerate polygon (a point or a segment) gives its vertex mean */
    const double *p = buf[cur];
    double area = 0.0, cx = 0.0, cy = 0.0, mx = 0.0, my = 0.0;
    for (int v = 0; v < k; ++v) {
        const double *P = p + 2 * v, *Qv = p + 2 * ((v + 1) % k);
        double cr = P[0] * Qv[1] - Qv[0] * P[1];
        area += cr;
        cx += (P[0] + Qv[0]) * cr;
        cy += (P[1] + Qv[1]) * cr;
        mx += P[0];
        my += P[1];
    }
    double a1, a2;
    if (fabs(area) > 1e-14 * R * R) {
        a1 = cx / (3.0 * area);
        a2 = cy / (3.0 * area);
    } else {
        a1 = mx / k;
        a2 = my / k;
    }
    for (int i = 0; i < n; ++i) f[i] = fp[i] + Nv[i][0] * a1 + Nv[i][1] * a2;
    return 0;
}

/* ---- capacity margin by hyperplane shifting ---- */

/* The facet normals of the zonotope {sum_i g_i f_i} in r dimensions are the normals of the (r-1)-subsets of
 * independent generators. They are enumerated depth first; at depth k the k x k minors of the chosen
 * generators over every k-subset of the r rows are kept (indexed by the row mask), and one more generator
 * extends them by expansion along the new column. At depth r - 1 the minors with one row left out are the
 * components of the generalised cross product, the facet normal. */
typedef struct cm_ctx {
    const cdpr_distribution *d;
    int n, r, m;
    double gp[NMAX][6]; /* generators in the range coordinates */
    double bp[6];       /* the required wrench there */
    double boxc[6][6];  /* boxc[j][k]: component k (original scaled axes) of range axis j */
    double box[6];      /* box half-widths, scaled */
    int has_box;
    double gnorm[NMAX];
    double gprod[7];    /* product of the chosen generators' norms at each depth */
    double minors[7][64];
    int idx[6];
    double margin;
    double worst[6]; /* the facet normal of the smallest margin, oriented outward on its violated side */
} cm_ctx;

static inline __attribute__((always_inline)) void cm_facet_r(cm_ctx *cx, const int r)
{
    const int m = r - 1;
    unsigned full = (1u << r) - 1u;
    double c[6], cn = 0.0;
    for (int j = 0; j < r; ++j) {
        double v = cx->minors[m][full ^ (1u << j)];
        c[j] = ((j + m) & 1) ? -v : v;
        cn += c[j] * c[j];
    }
    cn = sqrt(cn);
    if (!(cn > 1e-10 * cx->gprod[m])) return; /* dependent generators: no facet */
    /* with s_i = c.g_i: the support along +c is A + B, along -c it is -A + B, where A = sum s_i mid_i and
     * B = sum |s_i| half_i; the margins of the required wrench are B - bs -+ (A - c.b), the smaller one
     * B - bs - |A - c.b|; everything scales with |c|, so c is normalised once at the end */
    const cdpr_distribution *d = cx->d;
    double A = 0.0, B = 0.0, hp = 0.0, hm = 0.0;
    int in_s = 0;
    for (int i = 0; i < cx->n; ++i) {
        if (in_s < m && cx->idx[in_s] == i) { /* orthogonal to the facet's own generators */
            ++in_s;
            continue;
        }
        double sc = 0.0;
        for (int j = 0; j < r; ++j) sc += c[j] * cx->gp[i][j];
        if (d->bounded) {
            A += sc * d->mid[i];
            B += fabs(sc) * d->half[i];
        } else if (sc > 0.0) { hp += sc * d->hi[i]; hm -= sc * d->lo[i]; }
        else if (sc < 0.0) { hp += sc * d->lo[i]; hm -= sc * d->hi[i]; }
    }
    double cb = 0.0, bs = 0.0;
    for (int j = 0; j < r; ++j) cb += c[j] * cx->bp[j];
    if (cx->has_box)
        for (int k = 0; k < 6; ++k) {
            double ck = 0.0;
            for (int j = 0; j < r; ++j) ck += cx->boxc[j][k] * c[j];
            bs += fabs(ck) * cx->box[k];
        }
    double v, sgn;
    if (d->bounded) {
        v = B - bs - fabs(A - cb);
        sgn = A - cb < 0.0 ? 1.0 : -1.0; /* +c when c.b exceeds the support A + B along +c */
    } else {
        double a = hp - cb - bs, bb = hm + cb - bs;
        v = a < bb ? a : bb;
        sgn = a < bb ? 1.0 : -1.0;
    }
    v /= cn;
    if (v < cx->margin) {
        cx->margin = v;
        for (int j = 0; j < r; ++j) cx->worst[j] = sgn * c[j] / cn;
    }
}

/* the facet for the rank at hand, with the rank a constant so that the small loops unroll */
static void cm_facet(cm_ctx *cx)
{
    switch (cx->r) {
    case 6: cm_facet_r(cx, 6); break;
    case 5: cm_facet_r(cx, 5); break;
    case 4: cm_facet_r(cx, 4); break;
    case 3: cm_facet_r(cx, 3); break;
    case 2: cm_facet_r(cx, 2); break;
    default: cm_facet_r(cx, 1); break;
    }
}

static void cm_dfs(cm_ctx *cx, int depth, int start)
{
    if (depth >= cx->m || depth >= 5) {
        cm_facet(cx);
        return;
    }
    int r = cx->r;
    const unsigned char *ml = cx->d->masks[r][depth + 1];
    int nm = cx->d->n_masks[r][depth + 1];
    for (int i = start; i <= cx->n - (cx->m - depth); ++i) {
        const double *v = cx->gp[i];
        const double *prev = cx->minors[depth];
        double *next = cx->minors[depth + 1];
        for (int q = 0; q < nm; ++q) {
            unsigned mask = ml[q];
            const unsigned char *rw = cx->d->rows[mask];
            /* expansion along the new (last) column: signs alternate from (-1)^depth at the first row */
            double det = 0.0, sg = (depth & 1) ? -1.0 : 1.0;
            for (int p = 0; p <= depth; ++p, sg = -sg) det += sg * v[rw[p]] * prev[mask ^ (1u << rw[p])];
            next[mask] = det;
        }
        cx->idx[depth] = i;
        cx->gprod[depth + 1] = cx->gprod[depth] * cx->gnorm[i];
        cm_dfs(cx, depth + 1, i + 1);
    }
}

/* For a rank-5 W: an orthogonal Q whose last column spans the null space of G^T (G = D W, D = diag(1, 1,
 * 1, 1/rho, 1/rho, 1/rho)) and whose first five columns span the range of G: the null vector c_W of W W^T
 * from its pivoted Cholesky factor (x' = [-L11^-T L21^T ; 1]), c = D^-1 c_W, then the Householder
 * reflector that maps c to e_6. Returns 0, or -1 when the stored factor is not of rank 5. */
static int null_basis(const cdpr_distribution *d, double Q[36])
{
    if (!d->fvalid || d->frank != 5) return -1;
    const double *L = d->fL;
    double x[6], xp[6];
    xp[5] = 1.0;
    for (int i = 4; i >= 0; --i) {
        double sum = -L[6 * 5 + i];
        for (int c = i + 1; c < 5; ++c) sum -= L[6 * c + i] * xp[c];
        xp[i] = sum / L[6 * i + i];
    }
    for (int i = 0; i < 6; ++i) x[d->fperm[i]] = xp[i];
    for (int k = 3; k < 6; ++k) x[k] *= d->rho;
    double nn = 0.0;
    for (int i = 0; i < 6; ++i) nn += x[i] * x[i];
    nn = sqrt(nn);
    double v[6];
    for (int i = 0; i < 6; ++i) v[i] = x[i] / nn;
    v[5] += v[5] >= 0.0 ? 1.0 : -1.0;
    double vv = 0.0;
    for (int i = 0; i < 6; ++i) vv += v[i] * v[i];
    for (int a2 = 0; a2 < 6; ++a2)
        for (int b2 = 0; b2 < 6; ++b2) Q[6 * a2 + b2] = (a2 == b2 ? 1.0 : 0.0) - 2.0 * v[a2] * v[b2] / vv;
    return 0;
}

/* rank_hint: the rank of W when known (6 skips the range basis), 0 when not. cert (may be NULL) receives
 * the outward normal of the facet with the smallest margin as a wrench-space direction y (so that
 * y . W_i = c . g_i): when the margin is negative it is a Farkas certificate of infeasibility. */
static double capacity_margin(cdpr_distribution *d, const double *W, const double w[6], int rank_hint, int *rank_out,
                              double cert[6])
{
    int n = d->n;
    cm_ctx cx;
    cx.d = d;
    cx.n = n;
    double s = 1.0 / d->rho, G[NMAX][6], b[6];
    cx.has_box = 0;
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 6; ++k) G[i][k] = W[6 * i + k] * (k < 3 ? 1.0 : s);
    for (int k = 0; k < 6; ++k) {
        b[k] = -w[k] * (k < 3 ? 1.0 : s);
        cx.box[k] = d->box[k] * (k < 3 ? 1.0 : s);
        if (cx.box[k] != 0.0) cx.has_box = 1;
    }
    /* the range of W: QR with column pivoting of the 6 x n matrix; its first r columns of Q span it */
    double A[6 * NMAX], Q[36];
    int r = 6;
    if (rank_hint == 6)
        for (int k = 0; k < 36; ++k) Q[k] = (k % 7) == 0 ? 1.0 : 0.0;
    else if (rank_hint == 5 && null_basis(d, Q) == 0)
        r = 5;
    else {
        for (int k = 0; k < 6; ++k)
            for (int i = 0; i < n; ++i) A[k * n + i] = G[i][k];
        r = cda_qr_full(6, n, A, Q, 3e-7);
    }
    if (rank_out) *rank_out = r;
    double bn = 0.0, boxn = 0.0;
    for (int k = 0; k < 6; ++k) {
        bn += b[k] * b[k];
        boxn += cx.box[k];
    }
    if (r == 0) return -(sqrt(bn) + boxn);
    cx.r = r;
    cx.m = r - 1;
    for (int j = 0; j < r; ++j)
        for (int k = 0; k < 6; ++k) cx.boxc[j][k] = Q[6 * k + j];
    for (int j = 0; j < r; ++j) {
        double v = 0.0;
        for (int k = 0; k < 6; ++k) v += Q[6 * k + j] * b[k];
        cx.bp[j] = v;
        for (int i = 0; i < n; ++i) {
            double g = 0.0;
            for (int k = 0; k < 6; ++k) g += Q[6 * k + j] * G[i][k];
            cx.gp[i][j] = g;
        }
    }
    for (int i = 0; i < n; ++i) {
        double g = 0.0;
        for (int j = 0; j < r; ++j) g += cx.gp[i][j] * cx.gp[i][j];
        cx.gnorm[i] = sqrt(g);
    }
    /* the part of the required wrench (and of its box) outside the range cannot be produced at all */
    double out = 0.0;
    if (r < 6) {
        double e = 0.0;
        for (int j = r; j < 6; ++j) {
            double v = 0.0;
            for (int k = 0; k < 6; ++k) v += Q[6 * k + j] * b[k];
            e += v * v;
        }
        out = sqrt(e);
        for (int k = 0; k < 6; ++k) {
            if (cx.box[k] == 0.0) continue;
            double ek = 0.0;
            for (int j = r; j < 6; ++j) ek += Q[6 * k + j] * Q[6 * k + j];
            out += cx.box[k] * sqrt(ek);
        }
        if (out > 1e-9 * (sqrt(bn) + 1.0)) return -out;
    }
    cx.margin = (double)INFINITY;
    cx.minors[0][0] = 1.0;
    cx.gprod[0] = 1.0;
    for (int j = 0; j < 6; ++j) cx.worst[j] = 0.0;
    cm_dfs(&cx, 0, 0);
    if (cert)
        for (int k = 0; k < 6; ++k) {
            double v = 0.0; /* back to the scaled axes (Q), then to W's: y = D c6 */
            for (int j = 0; j < r; ++j) v += Q[6 * k + j] * cx.worst[j];
            cert[k] = v * (k < 3 ? 1.0 : s);
        }
    return cx.margin;
}

double cdpr_capacity_margin(cdpr_distribution *d, const double *W, const double w[6], int *rank_out)
{
    d->fvalid = 0;
    return capacity_margin(d, W, w, 0, rank_out, NULL);
}

/* ---- the driver ---- */

static void finish_margins(const cdpr_distribution *d, const double *f, cdpr_td_result *res)
{
    res->min_margin = (double)INFINITY;
    res->limiting_cable = -1;
    res->limiting_bound = 0;
    for (int i = 0; i < d->n; ++i) {
        double a = f[i] - d->lo[i], b = d->hi[i] - f[i];
        double mm = fmin(a, b);
        if (mm < res->min_margin) {
            res->min_margin = mm;
            res->limiting_cable = i;
            res->limiting_bound = a <= b ? -1 : 1;
        }
    }
}

/* the cable pressed hardest against its bound by the infeasibility certificate y */
static void blocking_cable(const cdpr_distribution *d, const double *W, const double y[6], cdpr_td_result *res)
{
    double best = 0.0;
    res->limiting_cable = -1;
    for (int i = 0; i < d->n; ++i) {
        const double *w = W + 6 * i;
        double c = w[0] * y[0] + w[1] * y[1] + w[2] * y[2] + w[3] * y[3] + w[4] * y[4] + w[5] * y[5];
        if (fabs(c) > best) {
            best = fabs(c);
            res->limiting_cable = i;
            res->limiting_bound = c < 0.0 ? -1 : 1;
        }
    }
}

void cdpr_distribution_solve_matrix(cdpr_distribution *d, const double *W, const double w[6], int want_margin,
                                    double *f, cdpr_td_result *res)
{
    int n = d->n;
    double b[6];
    for (int k = 0; k < 6; ++k) b[k] = -w[k];
    memset(res, 0, sizeof *res);
    res->capacity_margin = (double)NAN;
    res->limiting_cable = -1;
    res->sag_settled = 1;
    /* a wrench or a geometry that is not finite cannot be held: say so rather than iterate on NaN */
    int finite = 1;
    for (int k = 0; k < 6; ++k) finite &= isfinite(w[k]);
    for (int i = 0; i < 6 * n; ++i) finite &= isfinite(W[i]);
    if (!finite) {
        for (int i = 0; i < n; ++i) f[i] = d->mid[i];
        res->status = CDPR_TD_INFEASIBLE;
        res->residual = res->min_margin = (double)INFINITY;
        res->min_margin = -(double)INFINITY;
        if (want_margin) res->capacity_margin = -(double)INFINITY;
        return;
    }
    double H[36];
    gram(n, W, NULL, H);
    res->rank = d->frank = cda_psd_factor(6, H, d->fL, d->fperm, GRAM_RTOL);
    d->fvalid = 1;
    int rc = 0;
    qp_out q;
    memset(&q, 0, sizeof q);
    switch (d->method) {
    case CDPR_TD_CLOSED_FORM:
        closed_form(d, W, b, f);
        res->iterations = 1;
        break;
    case CDPR_TD_IMPROVED_CLOSED_FORM:
        rc = improved_closed_form(d, W, b, res->rank, f, &res->iterations);
        break;
    case CDPR_TD_MIN_NORM:
    case CDPR_TD_CLOSEST: {
        double zeros[NMAX] = {0};
        rc = qp_solve(d, W, b, d->method == CDPR_TD_MIN_NORM ? zeros : d->ref, f, &q);
        res->iterations = q.iterations;
        break;
    }
    case CDPR_TD_BARYCENTRE: {
        int rk = 0;
        rc = barycentre(d, W, b, f, &rk);
        res->iterations = 1;
        if (rc == 4) {
            res->status = CDPR_TD_NOT_APPLICABLE;
            closed_form(d, W, b, f);
        }
        break;
    }
    }
    double r[6];
    wrench_gap(n, W, f, b, r);
    res->residual = norm_inf6(r);
    double tol = 1e3 * wrench_tol(n, W, f, b);
    int within = worst_violation(d, f, NULL, 1e-9 * (1.0 + norm_inf6(b)), NULL) < 0;
    int method_ok = rc == 0 && within && res->residual <= tol && res->status != CDPR_TD_NOT_APPLICABLE;
    double cert[6] = {0};
    double margin_tol = 0.0;
    if (want_margin) {
        res->capacity_margin = capacity_margin(d, W, w, res->rank, NULL, cert);
        for (int i = 0; i < n; ++i) margin_tol += d->bounded ? fabs(d->hi[i]) : fabs(d->lo[i]);
        margin_tol = 1e-9 * (margin_tol + norm_inf6(b));
    }
    int have_cert = 0;
    if (method_ok) {
        res->status = CDPR_TD_OK;
        res->exists = 1;
    } else if (want_margin && res->capacity_margin < -margin_tol && farkas_gap(d, W, cert, b) > 0.0) {
        /* the facet of the most negative margin separates the wrench from every distribution */
        res->exists = 0;
        if (res->status != CDPR_TD_NOT_APPLICABLE) res->status = CDPR_TD_INFEASIBLE;
        memcpy(q.cert, cert, sizeof cert);
        have_cert = 1;
    } else {
        /* does any distribution exist? the QP decides (closest to the middle of the bounds) */
        double ftry[NMAX];
        int qrc = (d->method == CDPR_TD_MIN_NORM || d->method == CDPR_TD_CLOSEST) ? rc
                                                                                    : qp_solve(d, W, b, d->mid, ftry, &q);
        if (qrc == 0) {
            res->exists = 1;
            if (res->status != CDPR_TD_NOT_APPLICABLE) res->status = CDPR_TD_METHOD_FAILED;
        } else {
            res->exists = 0;
            if (res->status != CDPR_TD_NOT_APPLICABLE) res->status = qrc == 1 ? CDPR_TD_INFEASIBLE : CDPR_TD_UNDECIDED;
            have_cert = qrc == 1;
        }
    }
    finish_margins(d, f, res);
    if (!res->exists && have_cert) blocking_cable(d, W, q.cert, res);
}

/* The start of the sagging cables' iterations: the straight distribution's tensions within the bounds, a cable
 * whose rope cannot pull that little (no rest length gives it: the rope's weight asks for more) raised until one
 * does, by doubling from at least 1e-9 of the wrench's scale. 0, or -1 when that fails. */
static int sag_start(const cdpr_distribution *d, cdpr_pose pose, double scale, double *T)
{
    const cdpr_model *m = d->model;
    for (int i = 0; i < d->n; ++i) {
        double t = isfinite(T[i]) ? fmin(fmax(T[i], d->lo[i]), d->hi[i]) : d->mid[i];
        if (m->cables[i].def.sag == CDPR_SAG_IRVINE) {
            if (!(t > 1e-9 * scale)) t = 1e-9 * scale;
            int k = 0;
            while (!isfinite(cdpr_sag_cable_pull(m, pose, i, t, NULL, NULL, NULL)) && k++ < 80) t *= 2.0;
            if (k > 80) return -1;
        }
        T[i] = t;
    }
    return 0;
}

/* |W T + w| (N, N*m), the largest component. */
static double net_gap(int n, const double *W, const double *T, const double w[6])
{
    double r[6], nb[6];
    for (int k = 0; k < 6; ++k) nb[k] = -w[k];
    wrench_gap(n, W, T, nb, r);
    return norm_inf6(r);
}

/* The distribution with sagging cables (cdpr_distribution_solve's comment). A fixed-point iteration T -> T', T'
 * the method's tensions on the pulls linearised at T: where it settles, T' = T and the wrench is held through the
 * catenaries. Its steps are damped (halved, to 1/64, each time the net wrench grows: a rope near its least
 * tension, where the tension hardly changes with the rest length, makes the undamped map overshoot), and halved
 * further while they leave a rope without a rest length for its tension (or at a tension <= 0). Settled when
 * the net wrench is below 1e-12 of the scale and T' - T below 1e-10 of the tensions; the result (feasibility,
 * rank, margins) is then that of one more solve at T with the margin wanted. Allocates nothing. */
static void solve_sag(cdpr_distribution *d, cdpr_pose pose, const double w[6], int want_margin, double *f,
                      cdpr_td_result *res)
{
    const cdpr_model *m = d->model;
    int n = d->n;
    double G[6 * NMAX], b[6], Tn[NMAX], Tt[NMAX], *W = d->W;
    double scale = m->mass * cdpr_v3_norm(m->gravity) + norm_inf6(w);
    if (!(scale > 0.0)) scale = 1.0;
    cdpr_structure_matrix(m, pose, W); /* start: the straight cables' distribution */
    cdpr_distribution_solve_matrix(d, W, w, want_margin, f, res);
    int settled = 0, it = 0, hanging = 0;
    double gap = (double)INFINITY, alpha = 1.0, prev = (double)INFINITY;
    if (sag_start(d, pose, scale, f) == 0 && cdpr_pull_matrix(m, pose, f, W, G) == 0) {
        hanging = 1;
        for (;;) {
            cdpr_pull_linearised_wrench(n, W, G, f, w, b);
            gap = net_gap(n, W, f, w);
            double dist = 0.0, top = 0.0;
            cdpr_distribution_solve_matrix(d, G, b, 0, Tn, res);
            ++it;
            for (int i = 0; i < n; ++i) {
                dist = fmax(dist, fabs(Tn[i] - f[i]));
                top = fmax(top, fabs(f[i]));
            }
            if (res->status == CDPR_TD_INFEASIBLE || res->status == CDPR_TD_UNDECIDED) {
                /* none on the linearised pulls: the QP's attempt, and its gap through the catenaries if they have it */
                if (want_margin) cdpr_distribution_solve_matrix(d, G, b, 1, Tn, res);
                memcpy(f, Tn, sizeof(double) * (size_t)n);
                hanging = cdpr_pull_matrix(m, pose, f, W, G) == 0;
                gap = hanging ? net_gap(n, W, f, w) : (double)INFINITY;
                break;
            }
            if (gap <= 1e-12 * scale && dist <= 1e-10 * top) {
                settled = 1;
                break;
            }
            if (it == 200) break;
            if (gap > prev) alpha = fmax(0.5 * alpha, 1.0 / 64.0);
            prev = gap;
            if (cdpr_pull_damped_step(m, pose, f, Tn, alpha, Tt, W, G) == 30) { /* no step keeps every rope hanging: back to the last tensions */
                hanging = cdpr_pull_matrix(m, pose, f, W, G) == 0;
                break;
            }
            memcpy(f, Tt, sizeof(double) * (size_t)n);
        }
    }
    if (hanging && res->status != CDPR_TD_INFEASIBLE && res->status != CDPR_TD_UNDECIDED) {
        /* the result at the last tensions: the method on their linearised pulls, with the margin wanted */
        cdpr_pull_linearised_wrench(n, W, G, f, w, b);
        cdpr_distribution_solve_matrix(d, G, b, want_margin, Tn, res);
        gap = net_gap(n, W, f, w);
        ++it;
    }
    int exists = res->exists, lc = res->limiting_cable, lb = res->limiting_bound;
    res->residual = gap;
    finish_margins(d, f, res);
    if (!exists) { /* the cable the certificate names */
        res->limiting_cable = lc;
        res->limiting_bound = lb;
    }
    res->sag_iterations = it;
    res->sag_settled = settled;
}

void cdpr_distribution_solve(cdpr_distribution *d, cdpr_pose pose, const double w[6], int want_margin, double *f,
                             cdpr_td_result *res)
{
    if (d->model->n_sag > 0) {
        solve_sag(d, pose, w, want_margin, f, res);
        return;
    }
    cdpr_structure_matrix(d->model, pose, d->W);
    cdpr_distribution_solve_matrix(d, d->W, w, want_margin, f, res);
}

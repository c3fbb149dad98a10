/* fk.c — rigid and elasto-static forward kinematics (cdpr/fk.h). */
#include "cdpr/fk.h"

#include <math.h>
#include <string.h>

#include "analysis/alg.h"
#include "cdpr/statics.h"
#include "core/linalg.h"

#define NMAX CDA_MAX

int cdpr_fk_bounding_box(const cdpr_model *m, const double *L, cdpr_vec3 *lo, cdpr_vec3 *hi)
{
    double l[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, h[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_vec3 c = cdpr_v3_sub(m->cables[i].proximal, m->cables[i].def.distal);
        for (int k = 0; k < 3; ++k) {
            l[k] = fmax(l[k], cdpr_v3_get(c, k) - L[i]);
            h[k] = fmin(h[k], cdpr_v3_get(c, k) + L[i]);
        }
    }
    *lo = cdpr_v3(l[0], l[1], l[2]);
    *hi = cdpr_v3(h[0], h[1], h[2]);
    return (l[0] <= h[0] && l[1] <= h[1] && l[2] <= h[2]) ? 0 : -1;
}

/* the rotation by the small world rotation vector phi, then R */
static cdpr_mat3 rotate(cdpr_mat3 R, const double phi[3])
{
    double a = sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]);
    if (!(a > 0.0)) return R;
    double kx = phi[0] / a, ky = phi[1] / a, kz = phi[2] / a, c = cos(a), s = sin(a), v = 1.0 - c;
    cdpr_mat3 Q = {{c + kx * kx * v, kx * ky * v - kz * s, kx * kz * v + ky * s, ky * kx * v + kz * s, c + ky * ky * v,
                    ky * kz * v - kx * s, kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v}};
    return cdpr_m3_mul(Q, R);
}

static cdpr_pose pose_of(cdpr_vec3 p, cdpr_mat3 R)
{
    cdpr_pose out;
    out.p = p;
    cdpr_m3_to_rpy(R, out.rpy);
    return out;
}

/* residuals e_i = |l_i| - L_i; returns the sum of squares */
static double residuals(const cdpr_model *m, cdpr_pose pose, const double *L, double *e)
{
    double len[NMAX], ss = 0.0;
    cdpr_cable_vectors(m, pose, NULL, len);
    for (int i = 0; i < m->n_cables; ++i) {
        e[i] = len[i] - L[i];
        ss += e[i] * e[i];
    }
    return ss;
}

typedef struct lm_out {
    cdpr_pose pose;
    double ss;
    int iterations;
} lm_out;

/* Levenberg-Marquardt from start: (W W^T + mu D) dx = W e, r += dx_p, R = Rot(dx_phi) R. */
static void solve_lm(const cdpr_model *m, const double *L, cdpr_pose start, lm_out *out)
{
    int n = m->n_cables;
    cdpr_vec3 p = start.p;
    cdpr_mat3 R = cdpr_m3_from_rpy(start.rpy[0], start.rpy[1], start.rpy[2]);
    double e[NMAX], W[6 * NMAX], mu = 1e-3;
    double ss = residuals(m, pose_of(p, R), L, e);
    int it = 0, done = 0;
    for (; it < 200 && ss > 0.0 && !done; ++it) {
        cdpr_pose cur = pose_of(p, R);
        cdpr_structure_matrix(m, cur, W);
        double H[36] = {0}, g[6] = {0};
        for (int i = 0; i < n; ++i) {
            const double *c = W + 6 * i;
            for (int a = 0; a < 6; ++a) {
                g[a] += c[a] * e[i];
                for (int b = 0; b < 6; ++b) H[6 * a + b] += c[a] * c[b];
            }
        }
        double diag = 0.0;
        for (int a = 0; a < 6; ++a) diag = fmax(diag, H[7 * a]);
        int improved = 0;
        for (int tries = 0; tries < 30 && !improved; ++tries) {
            double A[36], dx[6];
            memcpy(A, H, sizeof A);
            memcpy(dx, g, sizeof dx);
            for (int a = 0; a < 6; ++a) A[7 * a] += mu * (H[7 * a] + 1e-12 * diag);
            if (cdpr_dense_solve(6, A, dx) != 0) {
                mu *= 10.0;
                continue;
            }
            /* limit a step to 2 m and 0.5 rad so that a far start does not fly away */
            double sp = sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
            double sr = sqrt(dx[3] * dx[3] + dx[4] * dx[4] + dx[5] * dx[5]);
            double lim = fmin(1.0, fmin(2.0 / fmax(sp, 1e-300), 0.5 / fmax(sr, 1e-300)));
            for (int a = 0; a < 6; ++a) dx[a] *= lim;
            cdpr_vec3 p2 = cdpr_v3_add(p, cdpr_v3(dx[0], dx[1], dx[2]));
            cdpr_mat3 R2 = rotate(R, dx + 3);
            double e2[NMAX];
            double ss2 = residuals(m, pose_of(p2, R2), L, e2);
            if (ss2 < ss) {
                double step2 = sp * sp + sr * sr;
                p = p2;
                R = R2;
                memcpy(e, e2, sizeof(double) * (size_t)n);
                double gain = ss - ss2;
                ss = ss2;
                mu = fmax(mu * 0.2, 1e-15);
                improved = 1;
                /* converged to rounding: the step is at the level of the coordinates' last digits */
                if (step2 < 1e-30 * (1.0 + cdpr_v3_dot(p, p)) || gain < 1e-32) done = 1;
            } else
                mu *= 10.0;
        }
        if (!improved) break;
    }
    out->pose = pose_of(p, R);
    out->ss = ss;
    out->iterations = it;
}

/* Near a singularity of W (the paper robot's layout: at zero rotation no cable has a moment about one
 * vertical line) the lengths depend on the weak coordinate only to second order, so Levenberg-Marquardt can
 * stop in the mirror-image local minimum (e.g. yaw -0.03 for +0.03, residual 1e-6 m). Restart from
 * there along the weakest direction of W, both ways, at growing distances; keep the best. */
static double pose_distance(cdpr_pose a, cdpr_pose b);

static void weak_direction_restarts(const cdpr_model *m, const double *L, cdpr_pose start, lm_out *best)
{
    double W[6 * NMAX], H[36] = {0}, w[6], V[36];
    cdpr_structure_matrix(m, best->pose, W);
    for (int i = 0; i < m->n_cables; ++i)
        for (int a = 0; a < 6; ++a)
            for (int b = 0; b < 6; ++b) H[6 * a + b] += W[6 * i + a] * W[6 * i + b];
    cda_sym_eigen(6, H, w, V);
    cdpr_pose base = best->pose;
    cdpr_mat3 R = cdpr_m3_from_rpy(base.rpy[0], base.rpy[1], base.rpy[2]);
    /* the size of the rotation found: the mirror image sits about twice as far along the weak direction */
    cdpr_mat3 D = R;
    double rot = acos(fmax(-1.0, fmin(1.0, 0.5 * (D.m[0] + D.m[4] + D.m[8] - 1.0))));
    const double dist[] = {2.0, 1.0, 0.5, 4.0};
    for (int k = 0; k < 4; ++k) {
        /* both ways at each distance: when both reach a pose with the lengths (a mirror pair), the one nearer
         * the start */
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double s = sgn * dist[k] * fmax(rot, 0.02);
            double dx[6];
            for (int a = 0; a < 6; ++a) dx[a] = s * V[6 * a + 0];
            cdpr_pose st = pose_of(cdpr_v3_add(base.p, cdpr_v3(dx[0], dx[1], dx[2])), rotate(R, dx + 3));
            lm_out t;
            solve_lm(m, L, st, &t);
            if (t.ss <= 1e-24 && best->ss <= 1e-24) {
                if (pose_distance(t.pose, start) < pose_distance(best->pose, start)) *best = t;
            } else if (t.ss < best->ss)
                *best = t;
        }
        if (best->ss <= 1e-24) return;
    }
}

/* singular values of W (6 x n) from the eigenvalues of W W^T */
static int singular_values(const cdpr_model *m, cdpr_pose pose, double *smin, double *smax)
{
    double W[6 * NMAX], H[36] = {0}, w[6], V[36];
    cdpr_structure_matrix(m, pose, W);
    for (int i = 0; i < m->n_cables; ++i)
        for (int a = 0; a < 6; ++a)
            for (int b = 0; b < 6; ++b) H[6 * a + b] += W[6 * i + a] * W[6 * i + b];
    cda_sym_eigen(6, H, w, V);
    *smax = sqrt(fmax(w[5], 0.0));
    *smin = sqrt(fmax(w[0], 0.0));
    int rank = 0;
    for (int k = 0; k < 6; ++k)
        if (w[k] > 1e-12 * w[5] && w[k] > 0.0) ++rank; /* singular values above 1e-6 of the largest (the
                                                        * eigenvalues of W W^T resolve sigma to ~1e-8) */
    return rank;
}

static double pose_distance(cdpr_pose a, cdpr_pose b)
{
    double d = cdpr_v3_norm(cdpr_v3_sub(a.p, b.p));
    cdpr_mat3 Ra = cdpr_m3_from_rpy(a.rpy[0], a.rpy[1], a.rpy[2]), Rb = cdpr_m3_from_rpy(b.rpy[0], b.rpy[1], b.rpy[2]);
    cdpr_mat3 D = cdpr_m3_mul(cdpr_m3_transpose(Ra), Rb);
    double c = 0.5 * (D.m[0] + D.m[4] + D.m[8] - 1.0);
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    return d + acos(c); /* m + rad: only compared against small thresholds */
}

cdpr_status cdpr_fk_rigid(const cdpr_model *m, const double *L, const cdpr_pose *guess, int search_others,
                          cdpr_fk_result *res)
{
    memset(res, 0, sizeof *res);
    int n = m->n_cables;
    if (n < 6 || n > NMAX) return CDPR_ERR_INPUT;
    for (int i = 0; i < n; ++i)
        if (!(L[i] > 0.0) || !isfinite(L[i])) return CDPR_ERR_INPUT;
    cdpr_vec3 lo, hi;
    int box_ok = cdpr_fk_bounding_box(m, L, &lo, &hi) == 0;
    res->box_lo = lo;
    res->box_hi = hi;
    cdpr_pose start;
    if (guess) start = *guess;
    else {
        start.p = box_ok ? cdpr_v3_scale(cdpr_v3_add(lo, hi), 0.5) : cdpr_v3(0, 0, 0);
        if (!box_ok) /* inconsistent lengths: still start from the middle of the anchors */
            for (int i = 0; i < n; ++i) start.p = cdpr_v3_axpy(start.p, 1.0 / n, m->cables[i].proximal);
        start.rpy[0] = start.rpy[1] = start.rpy[2] = 0.0;
    }
    res->estimate = start;
    lm_out best;
    solve_lm(m, L, start, &best);
    double tol = 1e-9;
    if (best.ss > tol * tol) weak_direction_restarts(m, L, start, &best);
    if (search_others && box_ok) {
        /* the centres of the box's eight octants: other assembly modes near the estimate */
        double best_other = HUGE_VAL;
        lm_out other_lm = best;
        for (int o = 0; o < 8; ++o) {
            cdpr_pose s = start;
            s.p.x = lo.x + (hi.x - lo.x) * ((o & 1) ? 0.75 : 0.25);
            s.p.y = lo.y + (hi.y - lo.y) * ((o & 2) ? 0.75 : 0.25);
            s.p.z = lo.z + (hi.z - lo.z) * ((o & 4) ? 0.75 : 0.25);
            lm_out t;
            solve_lm(m, L, s, &t);
            double emax = sqrt(t.ss); /* >= max |e_i| */
            if (emax > tol * 10.0) continue;
            if (best.ss > (tol * tol)) { /* the first start did not converge: take this one */
                best = t;
                continue;
            }
            double dist = pose_distance(t.pose, best.pose);
            if (dist > 1e-6) {
                /* count distinct ones */
                int dup = res->other_solutions > 0 && pose_distance(t.pose, res->other) < 1e-6;
                if (!dup) {
                    res->other_solutions++;
                    if (dist < best_other) {
                        best_other = dist;
                        res->other = t.pose;
                        other_lm = t;
                    }
                }
            }
        }
        if (res->other_solutions > 0 && best.ss <= tol * tol) {
            /* the pose nearer the start first (the guess, or the estimate); ambiguous when the start is about as
             * near both: their distances from it differ by less than a tenth of the distance between them */
            double d_best = pose_distance(best.pose, start), d_other = pose_distance(other_lm.pose, start);
            res->ambiguous = fabs(d_best - d_other) < 0.1 * pose_distance(best.pose, other_lm.pose);
            if (d_other < d_best) {
                res->other = best.pose;
                best = other_lm;
            }
        }
    }
    res->pose = best.pose;
    res->iterations = best.iterations;
    double e[NMAX];
    residuals(m, best.pose, L, e);
    double ss = 0.0, mx = 0.0;
    for (int i = 0; i < n; ++i) {
        ss += e[i] * e[i];
        mx = fmax(mx, fabs(e[i]));
    }
    res->residual_rms = sqrt(ss / n);
    res->residual_max = mx;
    res->converged = mx <= tol;
    res->rank = singular_values(m, best.pose, &res->sigma_min, &res->sigma_max);
    res->locally_unique = res->rank == 6;
    return res->converged ? CDPR_OK : CDPR_ERR_STATICS;
}

cdpr_status cdpr_fk_elastic(const cdpr_model *m, cdpr_plant_work *w, const double *l0, cdpr_vec3 ext_force,
                            cdpr_vec3 ext_moment, const cdpr_pose *guess, double *tension, cdpr_fk_elastic_result *res)
{
    memset(res, 0, sizeof *res);
    int n = m->n_cables;
    for (int i = 0; i < n; ++i)
        if (!(l0[i] > 0.0) || !isfinite(l0[i])) return CDPR_ERR_INPUT;
    cdpr_pose start;
    if (guess) start = *guess;
    else {
        cdpr_vec3 lo, hi;
        int box_ok = n <= NMAX && cdpr_fk_bounding_box(m, l0, &lo, &hi) == 0;
        start.rpy[0] = start.rpy[1] = start.rpy[2] = 0.0;
        start.p = box_ok ? cdpr_v3_scale(cdpr_v3_add(lo, hi), 0.5) : cdpr_v3(0, 0, 0);
        if (box_ok) {
            cdpr_fk_result rr;
            if (n >= 6 && n <= NMAX) {
                cdpr_fk_rigid(m, l0, NULL, 0, &rr);
                start = rr.pose;
            } else {
                /* fewer cables than coordinates: the platform hangs at the bottom of the box, where the
                 * shortest cable is just taut; 0.1 mm lower it carries load, so Newton sees a stiffness */
                start.p.z = lo.z - 1e-4;
            }
        }
    }
    res->estimate = start;
    double rr = 0.0;
    cdpr_status st = cdpr_static_equilibrium(m, w, l0, ext_force, ext_moment, start, &res->pose, &rr);
    res->relative_residual = rr;
    if (tension) {
        double y[CDPR_NY];
        cdpr_plant_state_from_pose(m, res->pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
        cdpr_plant_inputs in = {l0, NULL, ext_force, ext_moment};
        cdpr_plant_forces(m, w, &in, y);
        memcpy(tension, w->tension, sizeof(double) * (size_t)n);
    }
    double K[36];
    if (cdpr_static_stiffness(m, w, l0, res->pose, K) == 0) {
        double S[36], ev[6], V[36];
        for (int a = 0; a < 6; ++a)
            for (int b = 0; b < 6; ++b) S[6 * a + b] = 0.5 * (K[6 * a + b] + K[6 * b + a]);
        cda_sym_eigen(6, S, ev, V);
        res->min_stiffness_eigenvalue = ev[0];
        res->stable = ev[0] > 0.0;
    } else
        res->min_stiffness_eigenvalue = (double)NAN;
    return st;
}

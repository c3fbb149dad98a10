/* statics.c — static equilibrium, tension distribution, pre-tensioned rest lengths. */
#include "cdpr/statics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/distribution.h"
#include "core/linalg.h"

int cdpr_static_residual(const cdpr_model *m, cdpr_plant_work *w, const double *rest_length, cdpr_vec3 ext_force,
                         cdpr_vec3 ext_moment, cdpr_pose pose, double res[6])
{
    double y[CDPR_NY];
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
    cdpr_plant_inputs in = {rest_length, NULL, ext_force, ext_moment};
    int rc = cdpr_plant_forces(m, w, &in, y);
    cdpr_vec3 F = cdpr_v3_add(cdpr_v3_add(w->force, cdpr_v3_scale(m->gravity, m->mass)), ext_force);
    cdpr_vec3 M = cdpr_v3_add(w->moment, ext_moment);
    res[0] = F.x; res[1] = F.y; res[2] = F.z;
    res[3] = M.x; res[4] = M.y; res[5] = M.z;
    return rc;
}

/* Pose perturbed by a CoM displacement d and a small world rotation vector phi (R' = Rot(phi) R). */
static cdpr_pose perturb(const cdpr_model *m, cdpr_pose p, const double x[6])
{
    cdpr_mat3 R = cdpr_m3_from_rpy(p.rpy[0], p.rpy[1], p.rpy[2]);
    cdpr_vec3 phi = cdpr_v3(x[3], x[4], x[5]);
    double a = cdpr_v3_norm(phi);
    cdpr_mat3 Q = cdpr_m3_identity();
    if (a > 0.0) {
        cdpr_vec3 k = cdpr_v3_scale(phi, 1.0 / a);
        double c = cos(a), s = sin(a), v = 1.0 - c;
        cdpr_mat3 rod = {{c + k.x * k.x * v, k.x * k.y * v - k.z * s, k.x * k.z * v + k.y * s,
                          k.y * k.x * v + k.z * s, c + k.y * k.y * v, k.y * k.z * v - k.x * s,
                          k.z * k.x * v - k.y * s, k.z * k.y * v + k.x * s, c + k.z * k.z * v}};
        Q = rod;
    }
    cdpr_mat3 R2 = cdpr_m3_mul(Q, R);
    /* keep the centre of mass displaced by d: origin' = c + d - R2 com */
    cdpr_vec3 c = cdpr_v3_add(p.p, cdpr_m3_mul_v(R, m->platform.com));
    cdpr_pose out;
    out.p = cdpr_v3_sub(cdpr_v3_add(c, cdpr_v3(x[0], x[1], x[2])), cdpr_m3_mul_v(R2, m->platform.com));
    cdpr_m3_to_rpy(R2, out.rpy);
    return out;
}

static double res_norm(const double r[6], double weight)
{
    double f = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    double t = sqrt(r[3] * r[3] + r[4] * r[4] + r[5] * r[5]); /* N*m, compared per metre */
    return fmax(f, t) / weight;
}

cdpr_status cdpr_static_equilibrium(const cdpr_model *m, cdpr_plant_work *w, const double *rest_length,
                                    cdpr_vec3 ext_force, cdpr_vec3 ext_moment, cdpr_pose guess, cdpr_pose *out,
                                    double *relative_residual)
{
    double weight = m->mass * cdpr_v3_norm(m->gravity);
    if (!(weight > 0.0)) weight = 1.0;
    cdpr_pose p = guess;
    double r[6];
    *out = guess;
    if (relative_residual) *relative_residual = (double)NAN;
    if (cdpr_static_residual(m, w, rest_length, ext_force, ext_moment, p, r) != 0) return CDPR_ERR_STATICS;
    double nr = res_norm(r, weight);
    if (relative_residual) *relative_residual = nr;
    for (int it = 0; it < 100 && nr > 1e-12; ++it) {
        double J[36], dx[6];
        const double h[6] = {1e-7, 1e-7, 1e-7, 1e-8, 1e-8, 1e-8};
        for (int k = 0; k < 6; ++k) {
            double x[6] = {0}, rp[6], rm[6];
            x[k] = h[k];
            cdpr_static_residual(m, w, rest_length, ext_force, ext_moment, perturb(m, p, x), rp);
            x[k] = -h[k];
            cdpr_static_residual(m, w, rest_length, ext_force, ext_moment, perturb(m, p, x), rm);
            for (int i = 0; i < 6; ++i) J[6 * i + k] = (rp[i] - rm[i]) / (2.0 * h[k]);
        }
        for (int i = 0; i < 6; ++i) dx[i] = -r[i];
        /* slack cables leave directions without stiffness (all tensions zero when the rest lengths equal
         * the lengths): shift the diagonal a little (Levenberg-Marquardt) until the system is regular */
        double Jc[36], diag = 1.0;
        for (int i = 0; i < 6; ++i) diag = fmax(diag, fabs(J[7 * i]));
        memcpy(Jc, J, sizeof J);
        double mu = 1e-9 * diag;
        while (cdpr_dense_solve(6, Jc, dx) != 0) {
            if (mu > 1e3 * diag) return CDPR_ERR_STATICS;
            memcpy(Jc, J, sizeof J);
            for (int i = 0; i < 6; ++i) {
                Jc[7 * i] += mu;
                dx[i] = -r[i];
            }
            mu *= 10.0;
        }
        /* limit the step to 0.5 m / 0.2 rad, then backtrack on the residual norm */
        double sn = sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
        double rn = sqrt(dx[3] * dx[3] + dx[4] * dx[4] + dx[5] * dx[5]);
        double lim = fmin(1.0, fmin(0.5 / fmax(sn, 1e-300), 0.2 / fmax(rn, 1e-300)));
        double lam = lim, best = HUGE_VAL;
        cdpr_pose pbest = p;
        for (int ls = 0; ls < 30; ++ls) {
            double x[6], rt[6];
            for (int i = 0; i < 6; ++i) x[i] = lam * dx[i];
            cdpr_pose pt = perturb(m, p, x);
            if (cdpr_static_residual(m, w, rest_length, ext_force, ext_moment, pt, rt) == 0) {
                double nt = res_norm(rt, weight);
                if (nt < best) {
                    best = nt;
                    pbest = pt;
                    memcpy(r, rt, sizeof rt);
                }
                if (nt < nr) break;
            }
            lam *= 0.5;
        }
        if (!(best < nr)) break;
        p = pbest;
        nr = best;
    }
    cdpr_static_residual(m, w, rest_length, ext_force, ext_moment, p, r);
    nr = res_norm(r, weight);
    if (relative_residual) *relative_residual = nr;
    *out = p;
    return nr <= 1e-9 ? CDPR_OK : CDPR_ERR_STATICS;
}

/* Least-squares correction of the free cables: T_F = T_ref,F + W_F^T (W_F W_F^T)^-1 d, with d the
 * wrench still missing. Returns 0, or -1 if the free cables cannot produce d. */
static int min_norm_correction(int n, const double *W, const int *is_free, const double *d_in, double *corr)
{
    double d[6], A[36];
    memcpy(d, d_in, sizeof d);
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j) {
            double a = 0.0;
            for (int i = 0; i < n; ++i)
                if (is_free[i]) a += W[6 * i + k] * W[6 * i + j];
            A[6 * k + j] = a;
        }
    /* W W^T is singular when a wrench direction has no cable lever (the paper's radial layout has no
     * yaw moment at the centre); a tiny Tikhonov shift keeps the solve regular, and directions with no
     * lever contribute nothing because W^T annihilates them. The residual check below decides. */
    double tr = A[0] + A[7] + A[14] + A[21] + A[28] + A[35];
    for (int k = 0; k < 6; ++k) A[7 * k] += 1e-12 * tr;
    if (cdpr_dense_solve(6, A, d) != 0) return -1;
    for (int i = 0; i < n; ++i) {
        double s = 0.0;
        if (is_free[i])
            for (int k = 0; k < 6; ++k) s += W[6 * i + k] * d[k];
        corr[i] = s;
    }
    double big = 0.0, scale = 1.0;
    for (int k = 0; k < 6; ++k) {
        double s = 0.0;
        for (int i = 0; i < n; ++i) s += W[6 * i + k] * corr[i];
        big = fmax(big, fabs(s - d_in[k]));
        scale += fabs(d_in[k]);
    }
    return big > 1e-6 * scale ? -1 : 0;
}

int cdpr_static_stiffness(const cdpr_model *m, cdpr_plant_work *w, const double *rest_length, cdpr_pose pose,
                          double K[36])
{
    const double h[6] = {1e-7, 1e-7, 1e-7, 1e-7, 1e-7, 1e-7};
    int bad = 0;
    for (int k = 0; k < 6; ++k) {
        double x[6] = {0}, rp[6], rm[6];
        x[k] = h[k];
        bad |= cdpr_static_residual(m, w, rest_length, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), perturb(m, pose, x), rp);
        x[k] = -h[k];
        bad |= cdpr_static_residual(m, w, rest_length, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), perturb(m, pose, x), rm);
        for (int i = 0; i < 6; ++i) K[6 * i + k] = -(rp[i] - rm[i]) / (2.0 * h[k]);
    }
    return bad;
}

double cdpr_condensed_yaw_stiffness(const double K[36])
{
    /* k = K55 - K5r Krr^-1 Kr5 over r = 0..4 */
    double A[25], b[5];
    for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 5; ++j) A[5 * i + j] = K[6 * i + j];
        b[i] = K[6 * i + 5];
    }
    if (cdpr_dense_solve(5, A, b) != 0) return K[35];
    double k = K[35];
    for (int i = 0; i < 5; ++i) k -= K[30 + i] * b[i];
    return k;
}

/* The closest tensions to T_ref that produce the wrench -w with the structure matrix W (6 x n, moments about the
 * platform origin), by an active-set pass on the floors lo (a cable that would fall below its floor is fixed there
 * and the others solved again, at most n rounds; no ceilings). 0, -1 when the cables cannot produce it at all,
 * -2 when a cable ends at or below zero. is_free and corr: n entries of scratch. */
static int active_set_floors(const cdpr_model *m, const double *W, const double w[6], const double *T_ref,
                             const double *lo, int *is_free, double *corr, double *T)
{
    int n = m->n_cables, rc = -2;
    for (int i = 0; i < n; ++i) {
        is_free[i] = 1;
        T[i] = T_ref[i];
    }
    for (int round = 0; round <= n; ++round) {
        double d[6];
        for (int k = 0; k < 6; ++k) {
            double s = -w[k];
            for (int i = 0; i < n; ++i) s -= W[6 * i + k] * T[i];
            d[k] = s;
        }
        if (min_norm_correction(n, W, is_free, d, corr) != 0) {
            rc = round == 0 ? -1 : -2;
            break;
        }
        int fixed_now = 0;
        for (int i = 0; i < n; ++i) {
            if (!is_free[i]) continue;
            T[i] += corr[i];
            if (T[i] < lo[i]) {
                is_free[i] = 0;
                fixed_now = 1;
            }
        }
        if (!fixed_now) { /* refined twice on what is still missing (the solve's shift leaves ~1e-10 of it) */
            for (int pass = 0; pass < 2; ++pass) {
                for (int k = 0; k < 6; ++k) {
                    double s = -w[k];
                    for (int i = 0; i < n; ++i) s -= W[6 * i + k] * T[i];
                    d[k] = s;
                }
                if (min_norm_correction(n, W, is_free, d, corr) != 0) break;
                for (int i = 0; i < n; ++i)
                    if (is_free[i]) T[i] += corr[i];
            }
            rc = 0;
            break;
        }
        /* restart the free cables from their references, the fixed ones at their floors */
        for (int i = 0; i < n; ++i) T[i] = is_free[i] ? T_ref[i] : lo[i];
    }
    return rc;
}

/* The largest part (N, N*m) of the net wrench w + W T. */
static double wrench_gap(int n, const double *W, const double *T, const double w[6])
{
    double gap = 0.0;
    for (int k = 0; k < 6; ++k) {
        double s = w[k];
        for (int i = 0; i < n; ++i) s += W[6 * i + k] * T[i];
        gap = fmax(gap, fabs(s));
    }
    return gap;
}

/* The closest tensions to T_ref by an active-set pass on the floors max(f_min, 1 N): for more cables than the
 * distribution module handles (CDPR_TD_MAX_CABLES), and to show why no distribution exists. Sagging cables: the
 * pass repeated on their pulls linearised at the last tensions (cdpr_pull_matrix; the matrix G, the wrench
 * w + (W - G) T), as cdpr_distribution_solve does (its steps damped alike), until the weight is held through the
 * catenaries to 1e-12 of it and the last undamped step was below 1e-9 of the tensions; a step that leaves a rope
 * without a rest length is halved. */
static int tension_distribution_many(const cdpr_model *m, cdpr_pose pose, const double *T_ref, double *T)
{
    int n = m->n_cables;
    double *W = malloc(sizeof(double) * 16 * (size_t)n);
    int *is_free = malloc(sizeof(int) * (size_t)n);
    if (!W || !is_free) {
        free(W);
        free(is_free);
        return -1;
    }
    double *G = W + 6 * n, *corr = W + 12 * n, *lo = W + 13 * n, *Tn = W + 14 * n, *Tt = W + 15 * n;
    double w[6];
    cdpr_gravity_wrench(m, pose, w);
    for (int i = 0; i < n; ++i) lo[i] = fmax(m->cables[i].def.f_min, 1.0);
    cdpr_structure_matrix(m, pose, W);
    int rc = active_set_floors(m, W, w, T_ref, lo, is_free, corr, T);
    if (m->n_sag > 0 && rc == 0) {
        double weight = m->mass * cdpr_v3_norm(m->gravity);
        if (!(weight > 0.0)) weight = 1.0;
        rc = cdpr_pull_matrix(m, pose, T, W, G) == 0 ? -2 : -3;
        double alpha = 1.0, prev = (double)INFINITY; /* damped as cdpr_distribution_solve's iterations are */
        for (int it = 0; it < 200 && rc == -2; ++it) {
            double b[6];
            cdpr_pull_linearised_wrench(n, W, G, T, w, b);
            int r = active_set_floors(m, G, b, T_ref, lo, is_free, corr, Tn); /* the same pass, linearised pulls */
            if (r != 0) {
                rc = r;
                break;
            }
            double step = 0.0, top = 0.0;
            if (cdpr_pull_damped_step(m, pose, T, Tn, alpha, Tt, W, G) == 30) break;
            for (int i = 0; i < n; ++i) {
                step = fmax(step, fabs(Tt[i] - T[i]));
                T[i] = Tt[i];
                top = fmax(top, fabs(T[i]));
            }
            double gap = wrench_gap(n, W, T, w);
            if (gap <= 1e-12 * weight && step <= 1e-9 * alpha * top) rc = 0;
            if (gap > prev) alpha = fmax(0.5 * alpha, 1.0 / 64.0);
            prev = gap;
        }
        if (rc == -3) rc = -2;
    }
    if (rc == 0)
        for (int i = 0; i < n; ++i)
            if (!(T[i] > 0.0) || (m->cables[i].def.f_max > 0 && T[i] > m->cables[i].def.f_max)) rc = -2;
    free(W);
    free(is_free);
    return rc;
}

int cdpr_cables_sag(const cdpr_model *m)
{
    return m->n_sag > 0;
}

/* The closest tensions to T_ref within [lo, hi] (the CLOSEST method of cdpr/distribution.h, which solves sagging
 * cables on their catenaries' pulls) by the prepared object d: 0, or -2 when none exist or the sagging cables'
 * iterations do not settle. Allocates nothing. */
static int closest_by(cdpr_distribution *d, const cdpr_model *m, cdpr_pose pose, double *T)
{
    double w[6];
    cdpr_gravity_wrench(m, pose, w);
    cdpr_td_result res;
    cdpr_distribution_solve(d, pose, w, 0, T, &res);
    return res.status == CDPR_TD_OK && res.sag_settled ? 0 : -2;
}

static cdpr_distribution *closest_create(const cdpr_model *m, const double *T_ref, const double *lo, const double *hi)
{
    cdpr_distribution_def dd = cdpr_default_distribution_def();
    dd.method = CDPR_TD_CLOSEST;
    dd.f_min = lo;
    dd.f_max = hi;
    dd.reference = T_ref;
    cdpr_distribution *d = NULL;
    char err[160];
    return cdpr_distribution_create(m, &dd, &d, err, sizeof err) == CDPR_OK ? d : NULL;
}

/* The closest tensions to T_ref within [lo, hi]; 0, -2 when none exist, -1 when out of memory. */
static int closest_within(const cdpr_model *m, cdpr_pose pose, const double *T_ref, const double *lo, const double *hi,
                          double *T)
{
    cdpr_distribution *d = closest_create(m, T_ref, lo, hi);
    if (!d) return -1;
    int rc = closest_by(d, m, pose, T);
    cdpr_distribution_destroy(d);
    return rc;
}

/* The tension floors max(f_min, 1 N) and ceilings f_max (+inf when unbounded) of the distribution. */
static void tension_bounds(const cdpr_model *m, double *lo, double *hi)
{
    for (int i = 0; i < m->n_cables; ++i) {
        lo[i] = fmax(m->cables[i].def.f_min, 1.0);
        hi[i] = m->cables[i].def.f_max > 0.0 ? m->cables[i].def.f_max : (double)INFINITY;
    }
}

struct cdpr_tension_solver {
    const cdpr_model *model;
    cdpr_distribution *d;
};

cdpr_tension_solver *cdpr_tension_solver_create(const cdpr_model *m, const double *T_ref)
{
    if (m->n_cables > CDPR_TD_MAX_CABLES) return NULL;
    double lo[CDPR_TD_MAX_CABLES], hi[CDPR_TD_MAX_CABLES];
    tension_bounds(m, lo, hi);
    cdpr_tension_solver *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->model = m;
    if (!(s->d = closest_create(m, T_ref, lo, hi))) {
        free(s);
        return NULL;
    }
    return s;
}

int cdpr_tension_solver_solve(cdpr_tension_solver *s, cdpr_pose pose, double *T) { return closest_by(s->d, s->model, pose, T); }

void cdpr_tension_solver_destroy(cdpr_tension_solver *s)
{
    if (!s) return;
    cdpr_distribution_destroy(s->d);
    free(s);
}

int cdpr_tension_distribution(const cdpr_model *m, cdpr_pose pose, const double *T_ref, double *T)
{
    int n = m->n_cables;
    if (n > CDPR_TD_MAX_CABLES) return tension_distribution_many(m, pose, T_ref, T);
    /* the exact QP closest to T_ref with the floors max(f_min, 1 N) and the ceilings f_max, also where J^T is
     * singular or nearly so */
    double lo[CDPR_TD_MAX_CABLES], hi[CDPR_TD_MAX_CABLES], inf[CDPR_TD_MAX_CABLES];
    tension_bounds(m, lo, hi);
    for (int i = 0; i < n; ++i) inf[i] = (double)INFINITY;
    int rc = closest_within(m, pose, T_ref, lo, hi, T);
    if (rc != -2) return rc;
    /* none: leave in T the attempt that shows why (callers name the cable): without the ceilings, a cable
     * above its f_max; failing that, the active-set pass on the floors, with a cable held at its floor */
    if (closest_within(m, pose, T_ref, lo, inf, T) == 0) return -2;
    tension_distribution_many(m, pose, T_ref, T);
    return -2;
}

/* The length of straight cable i with chord li at the pose: |li|, or over a pulley the whole run, winch -> platform. */
static double run_length(const cdpr_model *m, int i, cdpr_pose pose, cdpr_mat3 R, cdpr_vec3 li)
{
    const cdpr_cable *c = &m->cables[i];
    if (!c->has_pulley) return cdpr_v3_norm(li);
    return cdpr_pulley_geometry(c, c->proximal, cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, c->def.distal))).length;
}

void cdpr_rest_lengths_for_tensions(const cdpr_model *m, cdpr_pose pose, const double *T, double *l0)
{
    int n = m->n_cables;
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    for (int i = 0; i < n; ++i) {
        /* the chord of cable i alone */
        cdpr_vec3 li = cdpr_v3_sub(cdpr_v3_sub(m->cables[i].proximal, cdpr_m3_mul_v(R, m->cables[i].def.distal)), pose.p);
        if (m->cables[i].def.sag == CDPR_SAG_IRVINE)
            l0[i] = cdpr_sag_cable_pull(m, pose, i, T[i], NULL, NULL, NULL);
        else
            l0[i] = cdpr_cable_rest_length_for_force(&m->cables[i].law, run_length(m, i, pose, R, li), T[i]);
    }
}

void cdpr_hanging_lengths_for_tensions(const cdpr_model *m, cdpr_pose pose, const double *T, double *len)
{
    int n = m->n_cables;
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    for (int i = 0; i < n; ++i) {
        cdpr_vec3 li = cdpr_v3_sub(cdpr_v3_sub(m->cables[i].proximal, cdpr_m3_mul_v(R, m->cables[i].def.distal)), pose.p);
        if (m->cables[i].def.sag == CDPR_SAG_IRVINE && m->cables[i].has_pulley) {
            /* the whole run hanging: the winch segment and wrap as they lie, the catenary's stretched arc */
            cdpr_catenary_solution x;
            cdpr_pulley_chord ch;
            double l0c;
            cdpr_pulley_sag_rest_length(m, pose, i, T[i], &l0c, &ch, &x, NULL);
            len[i] = ch.fixed_length + l0c + x.stretch;
        } else if (m->cables[i].def.sag == CDPR_SAG_IRVINE) {
            cdpr_catenary_solution x;
            len[i] = cdpr_sag_cable_pull(m, pose, i, T[i], &x, NULL, NULL) + x.stretch;
        } else {
            len[i] = run_length(m, i, pose, R, li);
        }
    }
}

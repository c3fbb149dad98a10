/* plant.c — the right-hand side of the robot's equations of motion (eq. 1-7 and 18). */
#include "cdpr/plant.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/damper.h"
#include "core/linalg.h"
#include "core/tower.h"
#include "plant/plant_sag.h"

cdpr_plant_work *cdpr_plant_work_create(const cdpr_model *model)
{
    size_t n = (size_t)model->n_cables, nt = (size_t)(model->n_towers > 0 ? model->n_towers : 1);
    size_t bytes = sizeof(cdpr_plant_work) + n * sizeof(cdpr_catenary_memory) + 6 * n * sizeof(double) +
                   8 * n * sizeof(cdpr_vec3) + nt * sizeof(cdpr_vec3);
    cdpr_plant_work *w = calloc(1, bytes);
    if (!w) return NULL;
    w->sag_memory = (cdpr_catenary_memory *)(w + 1);
    double *d = (double *)(w->sag_memory + n);
    w->length = d; d += n;
    w->length_rate = d; d += n;
    w->stretch = d; d += n;
    w->tension = d; d += n;
    w->elongation = d; d += n;
    /* without pulleys the free segment is the chord: the same array, nothing to copy in the right-hand side */
    w->free_length = model->n_pulleys > 0 ? d : w->length;
    d += n;
    cdpr_vec3 *v = (cdpr_vec3 *)d;
    w->unit = v; v += n;
    w->pull = v; v += n;
    w->swivel_normal = v; v += n;
    w->anchor_disp = v; v += n;
    w->arm = v; v += n;
    w->tangent = v; v += n;
    w->distal = v; v += n;
    w->distal_velocity = v; v += n;
    w->tower_tip = v;
    return w;
}

void cdpr_plant_work_destroy(cdpr_plant_work *work) { free(work); }

/* ---- phase 1: cable geometry (eq. 1) ---- */

typedef struct body_kin {
    cdpr_vec3 rc, vc, w_world;
    cdpr_mat3 R;
} body_kin;

static body_kin body_from_state(const double *y)
{
    body_kin b;
    b.rc = cdpr_v3(y[0], y[1], y[2]);
    cdpr_quat q = cdpr_q_normalize((cdpr_quat){y[3], y[4], y[5], y[6]});
    b.R = cdpr_q_to_m3(q);
    b.vc = cdpr_v3(y[7], y[8], y[9]);
    b.w_world = cdpr_m3_mul_v(b.R, cdpr_v3(y[10], y[11], y[12]));
    return b;
}

/* A cable over a pulley: the whole run stretches, the free segment pulls the platform (cdpr/kinematics.h). */
static __attribute__((noinline)) void pulley_geometry(const cdpr_cable *c, cdpr_plant_work *w, int i, cdpr_vec3 p,
                                                     cdpr_vec3 vp)
{
    cdpr_pulley_run run = cdpr_pulley_geometry(c, c->proximal, p);
    w->unit[i] = run.unit;
    w->tangent[i] = run.unit;
    w->length[i] = run.length;
    w->free_length[i] = run.free_length;
    w->length_rate[i] = -cdpr_v3_dot(run.unit, vp);
    w->pull[i] = cdpr_pulley_pull(&run);
    w->swivel_normal[i] = cdpr_v3_scale(run.normal, sqrt(run.kappa));
}

static void cable_geometry(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, const body_kin *b)
{
    for (int i = 0; i < m->n_cables; ++i) {
        const cdpr_cable *c = &m->cables[i];
        cdpr_vec3 arm = cdpr_m3_mul_v(b->R, c->distal_c);
        w->arm[i] = arm;
        cdpr_vec3 p = cdpr_v3_add(b->rc, arm);
        cdpr_vec3 vp = cdpr_v3_add(b->vc, cdpr_v3_cross(b->w_world, arm));
        cdpr_vec3 l = cdpr_v3_sub(c->proximal, p);
        double L = cdpr_v3_norm(l);
        cdpr_vec3 u = cdpr_v3_scale(l, 1.0 / L);
        w->unit[i] = u;
        w->tangent[i] = u;
        w->distal[i] = p;
        w->distal_velocity[i] = vp;
        w->length[i] = L;
        w->length_rate[i] = -cdpr_v3_dot(u, vp);
        w->elongation[i] = 0.0;
        w->anchor_disp[i] = cdpr_v3(0, 0, 0);
        (void)in;
    }
    if (m->n_pulleys == 0) return; /* free_length is length, pull is not used */
    for (int i = 0; i < m->n_cables; ++i) {
        const cdpr_cable *c = &m->cables[i];
        if (c->has_pulley) {
            pulley_geometry(c, w, i, cdpr_v3_add(b->rc, w->arm[i]), w->distal_velocity[i]);
        } else {
            cdpr_vec3 u = w->unit[i];
            w->free_length[i] = w->length[i];
            w->pull[i] = cdpr_v3(-u.x, -u.y, -u.z);
        }
    }
}

/* ---- phase 2: tensions, with the towers' bending solved together (eq. 3, 4, 7) ---- */

static double rest_rate(const cdpr_plant_inputs *in, int i) { return in->rest_length_rate ? in->rest_length_rate[i] : 0.0; }

static void free_cable_tension(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int i)
{
    const cdpr_cable *c = &m->cables[i];
    double l0 = in->rest_length[i];
    double dl = w->length[i] - l0;
    w->stretch[i] = dl;
    w->tension[i] = cdpr_cable_force(&c->law, l0, dl, w->length_rate[i] - rest_rate(in, i));
}

/* Residual of one tower's equations at tensions T: r_a = f_a(g_a - (G T)_a) - T_a, and the Newton matrix
 * A = I + diag(df_a/d(dl)) G (row-major, K apart). Returns 0.5 |r|^2. */
static inline __attribute__((always_inline)) double tower_residual(const cdpr_model *m, const cdpr_tower *tw,
                                                                   const cdpr_plant_inputs *in, int k,
                                                                   double G[][CDPR_MAX_CABLES_PER_TOWER],
                                                                   const double *g, const double *grate,
                                                                   const double *T, double *r,
                                                                   double A[][CDPR_MAX_CABLES_PER_TOWER])
{
    double half_sq = 0.0;
    for (int a = 0; a < k; ++a) {
        int i = tw->cables[a];
        double e = 0.0;
        for (int b = 0; b < k; ++b) e += G[a][b] * T[b];
        double fp, f = cdpr_cable_force_and_slope(&m->cables[i].law, in->rest_length[i], g[a] - e, grate[a], &fp);
        r[a] = f - T[a];
        half_sq += 0.5 * r[a] * r[a];
        for (int b = 0; b < k; ++b) A[a][b] = (a == b ? 1.0 : 0.0) + fp * G[a][b];
    }
    return half_sq;
}

/* One tower: unknown tensions T_j of its k cables. Cable m sees the elongation e = G T of its tower's
 * bending (core/tower.h: eq. 7 superposed, the coupling rule), so its stretch is g_m - e_m with g_m the
 * geometric length minus the rest length. The root of T_m = f_m(g_m - e_m(T)) is unique (f_m increasing
 * in the stretch, G = D G_s with D diagonal positive and G_s positive semi-definite: docs/model.md), and
 * the Newton matrix I + diag(f') G is never singular. It starts from the exact solution of the linear
 * (taut) law and, when some cable is not taut there, runs Newton with a backtracking line search on
 * |r|^2 (the Newton step is always a descent direction), which converges from any start. Inlined with a
 * constant k for the common k = 2 (an upper and a lower cable) so that the compiler unrolls its loops. */
static inline __attribute__((always_inline)) void tower_solve_k(const cdpr_model *m, cdpr_plant_work *w,
                                                                const cdpr_plant_inputs *in, int t, int k)
{
    const cdpr_tower *tw = &m->towers[t];
    enum { K = CDPR_MAX_CABLES_PER_TOWER };
    double G[K][K], hx[K], hy[K], g[K], grate[K], T[K], kel[K], cel[K];
    const double *C = tw->influence;
    for (int a = 0; a < k; ++a) {
        int i = tw->cables[a];
        /* the horizontal pull on the tower: -u, or over a pulley its resultant (w->pull, kept only then) */
        hx[a] = m->n_pulleys > 0 ? w->pull[i].x : -w->unit[i].x;
        hy[a] = m->n_pulleys > 0 ? w->pull[i].y : -w->unit[i].y;
        g[a] = w->length[i] - in->rest_length[i];
        grate[a] = w->length_rate[i] - rest_rate(in, i);
        cdpr_cable_voigt_coefficients(&m->cables[i].law, in->rest_length[i], &kel[a], &cel[a]);
    }
    for (int a = 0; a < k; ++a) cdpr_tower_coupling_row(m->tower_coupling, k, C + a * K, hx, hy, a, G[a]);
    /* Exact solution of the linear law f = k dl + c dl_rate: (I + K G) T = K g + c grate. When every
     * cable is taut there (cdpr_cable_taut: the law is exactly linear), this is the answer. */
    int taut = 1;
    {
        double A[K][K];
        for (int a = 0; a < k; ++a) {
            for (int b = 0; b < k; ++b) A[a][b] = (a == b ? 1.0 : 0.0) + kel[a] * G[a][b];
            T[a] = kel[a] * g[a] + cel[a] * grate[a];
        }
        if (cdpr_dense_solve_strided(k, &A[0][0], K, T) != 0)
            for (int a = 0; a < k; ++a) T[a] = 0.0;
        for (int a = 0; a < k && taut; ++a) {
            double e = 0.0;
            for (int b = 0; b < k; ++b) e += G[a][b] * T[b];
            taut = cdpr_cable_taut(&m->cables[tw->cables[a]].law, kel[a], g[a] - e, T[a]);
        }
        if (!taut)
            for (int a = 0; a < k; ++a)
                if (!(T[a] > 0.0)) T[a] = 0.0;
    }
    /* otherwise damped Newton on the full law from there */
    int it = 0, converged = taut;
    if (!converged) {
        double r[K], A[K][K], rn[K], An[K][K], Tn[K], step[K];
        double phi = tower_residual(m, tw, in, k, G, g, grate, T, r, A);
        for (; it < 100 && !converged; ++it) {
            for (int a = 0; a < k; ++a) step[a] = r[a];
            if (cdpr_dense_solve_strided(k, &A[0][0], K, step) != 0) break;
            /* converged when the full Newton update is below 1e-7 N + 1e-10 T: far below any effect, above
             * the rounding of the law (~1e-9 N); the update is then applied whole */
            converged = 1;
            for (int a = 0; a < k; ++a) converged = converged && fabs(step[a]) <= 1e-7 + 1e-10 * fabs(T[a]);
            if (converged) {
                for (int a = 0; a < k; ++a) T[a] += step[a];
                break;
            }
            /* backtracking: Armijo on 0.5 |r|^2, whose slope along the Newton step is -|r|^2 */
            double lambda = 1.0, phin = phi;
            for (int ls = 0; ls < 40; ++ls) {
                for (int a = 0; a < k; ++a) Tn[a] = T[a] + lambda * step[a];
                phin = tower_residual(m, tw, in, k, G, g, grate, Tn, rn, An);
                if (phin <= (1.0 - 1e-4 * lambda) * phi) break;
                lambda *= 0.5;
            }
            phi = phin;
            for (int a = 0; a < k; ++a) {
                T[a] = Tn[a];
                r[a] = rn[a];
                for (int b = 0; b < k; ++b) A[a][b] = An[a][b];
            }
        }
    }
    w->tower_iterations += it;
    if (!converged) w->tower_failures++;
    cdpr_vec3 tip = cdpr_v3(0, 0, 0);
    for (int a = 0; a < k; ++a) {
        int i = tw->cables[a];
        double e = 0.0, dx = 0.0, dy = 0.0;
        for (int b = 0; b < k; ++b) {
            e += G[a][b] * T[b];
            dx += C[a * K + b] * T[b] * hx[b];
            dy += C[a * K + b] * T[b] * hy[b];
        }
        double ct = tw->tip_influence[a];
        tip = cdpr_v3_add(tip, cdpr_v3(ct * T[a] * hx[a], ct * T[a] * hy[a], 0.0));
        w->elongation[i] = e;
        w->anchor_disp[i] = cdpr_v3(dx, dy, 0.0);
        w->stretch[i] = g[a] - e;
        w->tension[i] = T[a];
    }
    w->tower_tip[t] = tip;
}

static void tower_solve(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int t)
{
    const cdpr_tower *tw = &m->towers[t];
    int k = tw->n_cables;
    if (k == 0) return;
    if (!isfinite(tw->EI)) {
        for (int a = 0; a < k; ++a) free_cable_tension(m, w, in, tw->cables[a]);
        w->tower_tip[t] = cdpr_v3(0, 0, 0);
        return;
    }
    if (k == 2) tower_solve_k(m, w, in, t, 2);
    else tower_solve_k(m, w, in, t, k);
}

static void tensions(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in)
{
    w->tower_iterations = 0;
    /* eq. 4 needs a positive rest length (k = E S / l0): a controller that reels a cable in past zero
     * leaves the law undefined, which the evaluation reports as non-finite tensions */
    for (int i = 0; i < m->n_cables; ++i)
        if (!(in->rest_length[i] > 0.0)) {
            for (int j = 0; j < m->n_cables; ++j) w->tension[j] = (double)NAN;
            return;
        }
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.tower < 0) {
            if (m->cables[i].def.sag == CDPR_SAG_IRVINE && m->cables[i].has_pulley) cdpr_plant_pulley_sag_cable(m, w, in, i);
            else if (m->cables[i].def.sag == CDPR_SAG_IRVINE) cdpr_plant_sag_cable(m, w, in, i);
            else free_cable_tension(m, w, in, i);
        }
    for (int t = 0; t < m->n_towers; ++t) {
        if (m->towers[t].has_sag && m->towers[t].has_pulley) cdpr_plant_pulley_sag_tower(m, w, in, t);
        else if (m->towers[t].has_sag) cdpr_plant_sag_tower(m, w, in, t);
        else tower_solve(m, w, in, t);
    }
    w->tower_iterations_total += w->tower_iterations;
}

/* ---- phase 3: the wrench of the cables about the centre of mass (eq. 2, 5) ----
 * Each cable pulls its distal anchor with T along u; under the reciprocal coupling along
 * u + (d - (u . d) u) / L, the force derived from the energy whose stretch is L + u . d - l0 (d the
 * anchor's displacement), so that forces and stiffness are symmetric. Over a pulley L is the free segment's
 * length and the exit point's swing adds -kappa (n . d) n (docs/model.md, "Pulleys"). */

static void wrench(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in)
{
    cdpr_vec3 F = cdpr_v3(0, 0, 0), M = cdpr_v3(0, 0, 0);
    int reciprocal = m->tower_coupling == CDPR_TOWER_RECIPROCAL;
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_vec3 dir = w->tangent[i];
        int tw = m->cables[i].def.tower;
        if (reciprocal && tw >= 0 && !m->towers[tw].has_sag) {
            /* minus the gradient of the stretch L + u . d - l0 in the distal anchor (docs/model.md); a
             * tower with a sagging cable keeps the catenary's end tangents (plant_sag.c) */
            cdpr_vec3 d = w->anchor_disp[i];
            cdpr_vec3 t = cdpr_v3_axpy(d, -cdpr_v3_dot(dir, d), dir);
            if (m->cables[i].has_pulley) { /* the exit point swings with the pulley's plane: -kappa (n . d) n */
                cdpr_vec3 sn = w->swivel_normal[i];
                t = cdpr_v3_axpy(t, -cdpr_v3_dot(sn, d), sn);
            }
            dir = cdpr_v3_axpy(dir, 1.0 / w->free_length[i], t);
        }
        cdpr_vec3 f = cdpr_v3_scale(dir, w->tension[i]);
        if (in->cable_drag > 0.0) { /* wind drag on the straight cable; the platform carries half of it */
            double D = cdpr_cable_diameter(m->cables[i].def.area);
            cdpr_vec3 drag = cdpr_cable_drag(in->air_density, in->cable_drag, D, in->wind_velocity,
                                             cdpr_v3_scale(w->unit[i], w->free_length[i]));
            f = cdpr_v3_axpy(f, 0.5, drag);
        }
        F = cdpr_v3_add(F, f);
        M = cdpr_v3_add(M, cdpr_v3_cross(w->arm[i], f));
    }
    w->force = F;
    w->moment = M;
}

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

int cdpr_plant_forces(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, const double *y)
{
    body_kin b = body_from_state(y);
    cable_geometry(m, w, in, &b);
    tensions(m, w, in);
    wrench(m, w, in);
    return all_finite(w->tension, m->n_cables) ? 0 : 1;
}

/* ---- phase 4: damper coupling (eq. 18) and rigid-body derivatives (eq. 5-6) ---- */

int cdpr_plant_rhs(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, const double *y, double *ydot)
{
    w->evaluations++;
    body_kin b = body_from_state(y);
    cable_geometry(m, w, in, &b);
    tensions(m, w, in);
    wrench(m, w, in);

    /* translation: m a = sum f_i u_i + m g + F_ext - D_t v */
    cdpr_vec3 F = cdpr_v3_add(w->force, cdpr_v3_scale(m->gravity, m->mass));
    F = cdpr_v3_add(F, in->force);
    F = cdpr_v3_axpy(F, -m->damping_linear, b.vc);
    /* rotation, in the platform frame */
    cdpr_vec3 Mw = cdpr_v3_add(w->moment, in->moment);
    Mw = cdpr_v3_axpy(Mw, -m->damping_angular, b.w_world);
    cdpr_vec3 tau = cdpr_m3_tmul_v(b.R, Mw);
    cdpr_vec3 om = cdpr_v3(y[10], y[11], y[12]);
    cdpr_vec3 H = cdpr_m3_mul_v(m->inertia, om);
    double theta_dot = 0.0, Wd_dot = 0.0;
    w->damper_torque = 0.0;
    if (m->damper.enabled) {
        double Wd = y[CDPR_Y_DAMPER_RATE];
        theta_dot = Wd - om.z;
        double Md = cdpr_plant_damper_torque(m, y);
        w->damper_torque = Md;
        tau.z += Md;
        Wd_dot = -Md / m->damper.inertia;
        H.z += m->damper.inertia * Wd;
    }
    cdpr_vec3 wdot = cdpr_m3_mul_v(m->inertia_inv, cdpr_v3_sub(tau, cdpr_v3_cross(om, H)));
    cdpr_quat q = cdpr_q_normalize((cdpr_quat){y[3], y[4], y[5], y[6]});
    cdpr_quat qd = cdpr_q_derivative(q, om);

    ydot[0] = y[7]; ydot[1] = y[8]; ydot[2] = y[9];
    ydot[3] = qd.w; ydot[4] = qd.x; ydot[5] = qd.y; ydot[6] = qd.z;
    ydot[7] = F.x / m->mass; ydot[8] = F.y / m->mass; ydot[9] = F.z / m->mass;
    ydot[10] = wdot.x; ydot[11] = wdot.y; ydot[12] = wdot.z;
    ydot[13] = theta_dot;
    ydot[14] = Wd_dot;
    return all_finite(ydot, CDPR_NY) ? 0 : 1;
}

cdpr_pose cdpr_plant_pose(const cdpr_model *m, const double *y)
{
    cdpr_quat q = cdpr_q_normalize((cdpr_quat){y[3], y[4], y[5], y[6]});
    cdpr_mat3 R = cdpr_q_to_m3(q);
    cdpr_pose p;
    p.p = cdpr_v3_sub(cdpr_v3(y[0], y[1], y[2]), cdpr_m3_mul_v(R, m->platform.com));
    cdpr_m3_to_rpy(R, p.rpy);
    return p;
}

void cdpr_plant_state_from_pose(const cdpr_model *m, cdpr_pose pose, cdpr_vec3 v, cdpr_vec3 w, double *y)
{
    cdpr_quat q = cdpr_q_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_mat3 R = cdpr_q_to_m3(q);
    cdpr_vec3 arm = cdpr_m3_mul_v(R, m->platform.com);
    cdpr_vec3 rc = cdpr_v3_add(pose.p, arm);
    cdpr_vec3 vc = cdpr_v3_add(v, cdpr_v3_cross(cdpr_m3_mul_v(R, w), arm));
    y[0] = rc.x; y[1] = rc.y; y[2] = rc.z;
    y[3] = q.w; y[4] = q.x; y[5] = q.y; y[6] = q.z;
    y[7] = vc.x; y[8] = vc.y; y[9] = vc.z;
    y[10] = w.x; y[11] = w.y; y[12] = w.z;
    y[13] = 0.0;
    y[14] = m->damper.enabled ? w.z : 0.0;
}

double cdpr_plant_kinetic_energy(const cdpr_model *m, const double *y)
{
    cdpr_vec3 v = cdpr_v3(y[7], y[8], y[9]), om = cdpr_v3(y[10], y[11], y[12]);
    double ke = 0.5 * m->mass * cdpr_v3_dot(v, v) + 0.5 * cdpr_v3_dot(om, cdpr_m3_mul_v(m->inertia, om));
    if (m->damper.enabled) ke += 0.5 * m->damper.inertia * y[CDPR_Y_DAMPER_RATE] * y[CDPR_Y_DAMPER_RATE];
    return ke;
}

double cdpr_plant_damper_torque(const cdpr_model *m, const double *y)
{
    if (!m->damper.enabled) return 0.0;
    /* eq. 18's coupling in the damper's angle relative to the platform: phi = 0, phi_d = theta */
    double theta = y[CDPR_Y_DAMPER_ANGLE], theta_dot = y[CDPR_Y_DAMPER_RATE] - y[CDPR_Y_OMEGA + 2];
    return cdpr_damper_moment(m->damper.stiffness, m->damper.damping, 0.0, 0.0, theta, theta_dot);
}

cdpr_vec3 cdpr_plant_moment_about_com(const cdpr_model *m, const double *y, cdpr_vec3 force, cdpr_vec3 moment)
{
    cdpr_quat q = cdpr_q_normalize((cdpr_quat){y[3], y[4], y[5], y[6]});
    cdpr_vec3 origin_from_com = cdpr_v3_scale(cdpr_m3_mul_v(cdpr_q_to_m3(q), m->platform.com), -1.0);
    return cdpr_v3_add(moment, cdpr_v3_cross(origin_from_com, force));
}

cdpr_vec3 cdpr_plant_deformed_cable_vector(const cdpr_plant_work *w, int i)
{
    return cdpr_v3_add(cdpr_v3_scale(w->unit[i], w->free_length[i]), w->anchor_disp[i]);
}

cdpr_vec3 cdpr_plant_level_direction(const cdpr_model *m, const cdpr_plant_work *w, int i)
{
    return m->cables[i].def.sag == CDPR_SAG_IRVINE ? w->tangent[i] : cdpr_plant_deformed_cable_vector(w, i);
}

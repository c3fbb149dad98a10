/* plant_sag.c — tensions of sagging cables: Irvine's catenary per cable (cdpr/catenary.h), solved together
 * with the bending of their tower (eq. 7 superposed, core/tower.h's coupling rule).
 *
 * A cable hangs in the vertical plane of its chord, from the distal anchor A to the undeformed proximal
 * anchor B: span = |chord_xy|, rise = chord_z. Tower bending shortens the chord by its elongation e (the
 * coupling rule's e, as for the straight cable), along the chord: (span, rise) (1 - e / L). The tower carries
 * the catenary's horizontal tension H, the same at both ends, in the cable's horizontal direction. So for
 * the k cables of a tower, e = G' H with G'_ab = C_ab (g_b . q_a), g_b the unit horizontal pull of cable b on
 * the tower and q_a the rule's direction; Newton runs on all their catenary unknowns at once, the tower
 * coupling condensed onto the k horizontal tensions. */
#include "plant/plant_sag.h"

#include <math.h>

#include "core/catenary_kernel.h"
#include "core/linalg.h"
#include "core/tower.h"

enum { K = CDPR_MAX_CABLES_PER_TOWER };

typedef struct sag_cable {
    const cdpr_cable_law *law;     /* the cable's law */
    cdpr_catenary_memory *mem;     /* its warm start (w->sag_memory) */
    double w, l0, span0, rise0, C; /* N/m, m: weight, rest length, undeformed chord */
    double iC;                     /* 1/m, 1 / C */
    double gx, gy;                 /* unit horizontal pull on the tower, -(chord_xy) / span0 (0 if vertical) */
    double rates[3];               /* d(span, rise, l0)/dt */
    double e;                      /* m, elongation of the chord by the tower's bending */
    double p[3];                   /* span, rise, l0 solved */
    cdpr_catenary_solution x;
} sag_cable;

/* The last linearisations of a tower's cables, two to a pair (cable a in lane a & 1 of pair a >> 1). */
typedef struct sag_lins {
    catk_lin2 pair[(K + 1) / 2];
} sag_lins;
#define LIN(L, a) (&(L)->pair[(a) >> 1])
#define LANE(a) ((a) & 1)

/* The chord is w->unit * w->free_length (over a pulley the plant_pulley_sag.c driver sets it to the exit point);
 * l0 is the catenary's rest length and share the fraction of the run's stretch rate it takes (in->rest_length[i] and
 * 1 for a point anchor). */
static inline __attribute__((always_inline)) void sag_setup(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int i, sag_cable *c,
                                                            double l0, double share)
{
    cdpr_vec3 u = w->unit[i];
    double L = w->free_length[i], lx = u.x * L, ly = u.y * L;
    c->law = &m->cables[i].law;
    c->mem = &w->sag_memory[i];
    c->w = m->cables[i].weight;
    c->l0 = l0;
    c->C = L;
    c->iC = 1.0 / L;
    c->span0 = sqrt(lx * lx + ly * ly);
    c->rise0 = u.z * L;
    c->gx = c->span0 > 0.0 ? -lx / c->span0 : 0.0;
    c->gy = c->span0 > 0.0 ? -ly / c->span0 : 0.0;
    cdpr_vec3 ldot = cdpr_v3_scale(w->distal_velocity[i], -1.0); /* the chord's rate */
    c->rates[0] = c->span0 > 0.0 ? (lx * ldot.x + ly * ldot.y) / c->span0 : 0.0;
    c->rates[1] = ldot.z;
    c->rates[2] = in->rest_length_rate ? in->rest_length_rate[i] : 0.0;
    for (int r = 0; r < 3; ++r) c->rates[r] *= share;
    c->e = 0.0;
}

static void sag_params(sag_cable *c)
{
    double f = 1.0 - c->e * c->iC;
    c->p[0] = c->span0 * f;
    c->p[1] = c->rise0 * f;
    c->p[2] = c->l0;
}

/* The solution into the work: the platform-end tension and tangent (the memory is the caller's). */
static int sag_publish(cdpr_plant_work *w, int i, const sag_cable *c, int ok)
{
    double H = c->x.H, V = c->x.V, T = sqrt(H * H + V * V);
    w->elongation[i] = c->e;
    w->stretch[i] = c->x.stretch;
    if (!ok || !(T > 0.0)) { /* slack beyond its length, or no solution: the cable pulls nothing */
        w->tension[i] = 0.0;
        w->sag_memory[i].valid = 0;
        return 0;
    }
    w->tension[i] = T;
    w->tangent[i] = cdpr_v3(-H * c->gx / T, -H * c->gy / T, V / T);
    return 1;
}

void cdpr_plant_sag_cable(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int i)
{
    sag_cable c;
    sag_setup(m, w, in, i, &c, in->rest_length[i], 1.0);
    sag_params(&c);
    /* (the solve keeps the memory) */
    int it = cdpr_catenary_solve(&m->cables[i].law, c.w, c.l0, c.p[0], c.p[1], c.rates, &w->sag_memory[i], &c.x, NULL);
    w->anchor_disp[i] = cdpr_v3(0, 0, 0);
    if (it < 0) {
        w->sag_failures++;
        w->tower_failures++;
    } else {
        w->tower_iterations += it;
    }
    sag_publish(w, i, &c, it >= 0);
}

/* Linearises every cable of the tower at its state, with the elongations of the states' tensions; returns 0,
 * or -1 when a matrix is singular or a residual not finite. */
static inline __attribute__((always_inline)) int sag_tower_linearize(int k, double Gp[K][K], sag_cable *c, sag_lins *L)
{
    for (int a = 0; a < k; ++a) {
        double e = 0.0;
        for (int b = 0; b < k; ++b) e += Gp[a][b] * c[b].x.H;
        c[a].e = e;
        sag_params(&c[a]);
    }
    catk_m bad = {0, 0};
    for (int a = 0; a < k; a += 2) { /* two cables at a time (the last alone in both lanes when k is odd) */
        sag_cable *ca = &c[a], *cb = &c[a + 1 < k ? a + 1 : a];
        const cdpr_cable_law *const laws[2] = {ca->law, cb->law};
        catk_pair_state st = {catk_pair(ca->w, cb->w), catk_pair(ca->l0, cb->l0), catk_pair(ca->p[0], cb->p[0]),
                              catk_pair(ca->p[1], cb->p[1]), catk_pair(ca->x.H, cb->x.H), catk_pair(ca->x.V, cb->x.V),
                              catk_pair(ca->x.stretch, cb->x.stretch), catk_pair(ca->x.stretch_rate, cb->x.stretch_rate),
                              catk_pair(ca->law->ES, cb->law->ES), catk_pair(ca->law->etaS, cb->law->etaS), 1,
                              {catk_pair(ca->rates[0], cb->rates[0]), catk_pair(ca->rates[1], cb->rates[1]),
                               catk_pair(ca->rates[2], cb->rates[2])}};
        catk_lin2 *l = LIN(L, a);
        catk_linearize2(laws, &st, l);
        ca->x.stretch_rate = l->rate[0]; /* the stretch rate of this linearisation's sensitivity */
        cb->x.stretch_rate = l->rate[1];
        catk_v r = l->r[0] + l->r[1] + l->r[2];
        bad |= l->singular | ~(r - r == 0.0); /* singular, or a residual not finite */
    }
    return catk_any(bad) ? -1 : 0;
}

/* The sum of the squared residuals of the last linearisations (m^2, the law's row in metres). */
static inline __attribute__((always_inline)) double sag_tower_merit(int k, const sag_cable *c, const sag_lins *L)
{
    double sum = 0.0;
    for (int a = 0; a < k; ++a) {
        const catk_lin2 *l = LIN(L, a);
        double r0 = l->r[0][LANE(a)], r1 = l->r[1][LANE(a)], r2 = l->r[2][LANE(a)] * c[a].l0 / c[a].law->ES;
        sum += r0 * r0 + r1 * r1 + r2 * r2;
    }
    return sum;
}

/* Joint Newton on the catenaries of one tower from the states in c[]; returns the iterations or -1. A step
 * that is large is halved until it lowers the residual (the law's knee can make plain Newton cycle). Inlined
 * with a constant k for the common k = 2 (an upper and a lower cable), so that its loops unroll. */
static inline __attribute__((always_inline)) int sag_tower_newton_k(const cdpr_model *m, const cdpr_tower *tw, int k,
                                                                    double Gp[K][K], sag_cable *c, sag_lins *L)
{
    int ok = sag_tower_linearize(k, Gp, c, L), np = (k + 1) / 2;
    struct { catk_v span0, rise0, iC, l0, ES, act_b; } P[(K + 1) / 2]; /* the pairs' constants */
    for (int pr = 0; pr < np; ++pr) {
        const sag_cable *ca = &c[2 * pr], *cb = &c[2 * pr + 1 < k ? 2 * pr + 1 : 2 * pr];
        P[pr].span0 = catk_pair(ca->span0, cb->span0);
        P[pr].rise0 = catk_pair(ca->rise0, cb->rise0);
        P[pr].iC = catk_pair(ca->iC, cb->iC);
        P[pr].l0 = catk_pair(ca->l0, cb->l0);
        P[pr].ES = catk_pair(ca->law->ES, cb->law->ES);
        P[pr].act_b = catk_pair(ca->law->act_b, cb->law->act_b);
    }
    for (int it = 1; it <= 60; ++it) {
        if (ok < 0) return -1;
        double A[K][K], dH[K], step[K][3];
        catk_v q[(K + 1) / 2][3], stepv[(K + 1) / 2][3], scalev[(K + 1) / 2];
        for (int pr = 0; pr < np; ++pr) /* J^-1 dr/de: the chord shortened by e moves span and rise by -(span0, rise0) / C */
            for (int r = 0; r < 3; ++r)
                q[pr][r] = (P[pr].span0 * L->pair[pr].S[r][0] + P[pr].rise0 * L->pair[pr].S[r][1]) * P[pr].iC;
        /* condensed onto the horizontal tensions: (I + diag(q_H) G') dH = step_H */
        for (int a = 0; a < k; ++a) {
            for (int b = 0; b < k; ++b) A[a][b] = (a == b ? 1.0 : 0.0) + q[a >> 1][0][LANE(a)] * Gp[a][b];
            dH[a] = LIN(L, a)->step[0][LANE(a)];
        }
        if (cdpr_dense_solve_strided(k, &A[0][0], K, dH) != 0) return -1;
        catk_m converged = {-1, -1};
        for (int pr = 0; pr < np; ++pr) {
            int a = 2 * pr, b = a + 1 < k ? a + 1 : a;
            double dea = 0.0, deb = 0.0;
            for (int j = 0; j < k; ++j) dea += Gp[a][j] * dH[j];
            for (int j = 0; j < k; ++j) deb += Gp[b][j] * dH[j];
            catk_v de = catk_pair(dea, deb);
            for (int r = 0; r < 3; ++r) stepv[pr][r] = L->pair[pr].step[r] - q[pr][r] * de;
            scalev[pr] = L->pair[pr].TA + L->pair[pr].TB;
            converged &= catk_converged2(P[pr].l0, P[pr].ES, catk_pair(c[a].x.stretch, c[b].x.stretch), stepv[pr], scalev[pr]);
        }
        if (converged[0] && converged[1]) { /* the full step; the elongations of the final tensions; no further linearisation */
            for (int pr = 0; pr < np; ++pr) {
                int a = 2 * pr, b = a + 1 < k ? a + 1 : a;
                catk_v H = catk_pair(c[a].x.H, c[b].x.H), V = catk_pair(c[a].x.V, c[b].x.V);
                catk_v dl = catk_pair(c[a].x.stretch, c[b].x.stretch);
                catk_v t = catk_step_fraction(P[pr].act_b, H, dl, stepv[pr]);
                H += t * stepv[pr][0];
                V += t * stepv[pr][1];
                dl += t * stepv[pr][2];
                for (int i = 0; i < 1 + (b != a); ++i) {
                    c[a + i].x.H = H[i];
                    c[a + i].x.V = V[i];
                    c[a + i].x.stretch = dl[i];
                }
            }
            for (int a = 0; a < k; ++a) {
                double e = 0.0;
                for (int b = 0; b < k; ++b) e += Gp[a][b] * c[b].x.H;
                c[a].e = e;
                sag_params(&c[a]); /* the chord the solution is for (the memory's) */
            }
            return it;
        }
        double scale[K];
        for (int a = 0; a < k; ++a) {
            scale[a] = scalev[a >> 1][LANE(a)];
            for (int r = 0; r < 3; ++r) step[a][r] = stepv[a >> 1][r][LANE(a)];
        }
        int big = 0;
        for (int a = 0; a < k; ++a) {
            const cdpr_cable_law *law = c[a].law;
            big = big || fabs(step[a][0]) + fabs(step[a][1]) > 1e-3 * scale[a] ||
                  fabs(step[a][2]) > 1e-3 * (fabs(c[a].x.stretch) + scale[a] * c[a].l0 / law->ES);
        }
        double merit = sag_tower_merit(k, c, L), frac = 1.0;
        cdpr_catenary_solution x0[K];
        for (int a = 0; a < k; ++a) x0[a] = c[a].x;
        for (int half = 0; half < (big ? 30 : 1); ++half, frac *= 0.5) {
            for (int a = 0; a < k; ++a) {
                double st[3] = {frac * step[a][0], frac * step[a][1], frac * step[a][2]};
                c[a].x = x0[a];
                catk_apply(c[a].law, c[a].l0, &c[a].x, st, scale[a]);
            }
            ok = sag_tower_linearize(k, Gp, c, L);
            if (ok == 0 && sag_tower_merit(k, c, L) < merit) break;
        }
    }
    return -1;
}

/* The start: each cable's memory moved to its new chord to first order (catk_predict), at the elongation of
 * the remembered tensions; then made first-order consistent with the tower: the elongations follow the
 * horizontal tensions (e = G' H), so the predicted changes dH are solved again with that coupling through the
 * remembered sensitivities, (I + diag(q_H) G') dH = dH_free with q = d x / d e = S (span0, rise0) / C, and
 * each state moved by -q de (the Newton step's own condensation, applied to the prediction). The coupling is
 * skipped when a memory is empty or the system is singular. */
static inline __attribute__((always_inline)) void sag_tower_predict(int k, double Gp[K][K], sag_cable *c)
{
    for (int a = 0; a < k; ++a) {
        double e = 0.0;
        for (int b = 0; b < k; ++b) {
            const cdpr_catenary_memory *mb = c[b].mem;
            e += Gp[a][b] * (mb->valid ? mb->x.H : 0.0);
        }
        c[a].e = e;
        sag_params(&c[a]);
    }
    for (int a = 0; a < k; a += 2) { /* two at a time where both remember (the last alone when k is odd) */
        int b = a + 1 < k ? a + 1 : a;
        if (c[a].mem->valid && c[b].mem->valid) {
            const cdpr_cable_law *const laws[2] = {c[a].law, c[b].law};
            const double *const ps[2] = {c[a].p, c[b].p}, *const rs[2] = {c[a].rates, c[b].rates};
            const cdpr_catenary_memory *const mems[2] = {c[a].mem, c[b].mem};
            cdpr_catenary_solution *const out[2] = {&c[a].x, &c[b].x};
            catk_predict2(laws, ps, rs, mems, out);
        } else
            for (int j = a; j <= b; ++j) /* |p| = C |1 - e / C| */
                c[j].x = catk_predict_chord(c[j].law, c[j].w, c[j].p, fabs(c[j].C - c[j].e), c[j].rates, c[j].mem);
    }
    double q[K][3], A[K][K], dH[K];
    for (int a = 0; a < k; ++a) {
        const cdpr_catenary_memory *mem = c[a].mem;
        if (!mem->valid) return;
        for (int r = 0; r < 3; ++r) q[a][r] = (c[a].span0 * mem->S[r][0] + c[a].rise0 * mem->S[r][1]) * c[a].iC;
        dH[a] = c[a].x.H - mem->x.H;
    }
    for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) A[a][b] = (a == b ? 1.0 : 0.0) + q[a][0] * Gp[a][b];
    if (cdpr_dense_solve_strided(k, &A[0][0], K, dH) != 0) return;
    double de[K];
    for (int a = 0; a < k; ++a) { /* the elongation of the coupled prediction less the one the free one was made at */
        de[a] = -c[a].e;
        for (int b = 0; b < k; ++b) de[a] += Gp[a][b] * (c[b].mem->x.H + dH[b]);
        if (!(c[a].x.H - q[a][0] * de[a] > 0.0)) return;
    }
    for (int a = 0; a < k; ++a) { /* (the Newton's linearisation sets the elongations from these H) */
        c[a].x.H -= q[a][0] * de[a];
        c[a].x.V -= q[a][1] * de[a];
        c[a].x.stretch -= q[a][2] * de[a];
    }
}

static int sag_tower_newton(const cdpr_model *m, const cdpr_tower *tw, int k, double Gp[K][K], sag_cable *c,
                            sag_lins *L)
{
    return k == 2 ? sag_tower_newton_k(m, tw, 2, Gp, c, L) : sag_tower_newton_k(m, tw, k, Gp, c, L);
}

/* The bending tower t's k cables; inlined with a constant k for the common k = 2 (cdpr_plant_sag_tower). */
static inline __attribute__((always_inline)) void sag_tower_k(const cdpr_model *m, cdpr_plant_work *w,
                                                             const cdpr_plant_inputs *in, int t, int k,
                                                             const cdpr_sag_overlay *ov)
{
    const cdpr_tower *tw = &m->towers[t];
    sag_cable c[K];
    sag_lins L;
    double Gp[K][K];
    const double *Cinf = tw->influence;
    for (int a = 0; a < k; ++a)
        sag_setup(m, w, in, tw->cables[a], &c[a], ov ? ov->rest_length[a] : in->rest_length[tw->cables[a]],
                  ov ? ov->rate_share[a] : 1.0);
    for (int a = 0; a < k; ++a) {
        const cdpr_vec3 u = w->unit[tw->cables[a]];
        double qx, qy;
        cdpr_tower_coupling_direction(m->tower_coupling, -u.x, -u.y, &qx, &qy);
        for (int b = 0; b < k; ++b) Gp[a][b] = Cinf[a * K + b] * (c[b].gx * qx + c[b].gy * qy);
    }
    sag_tower_predict(k, Gp, c);
    int it = sag_tower_newton(m, tw, k, Gp, c, &L);
    if (it < 0) { /* once more from cold guesses on the undeformed chords */
        for (int a = 0; a < k; ++a) {
            c[a].e = 0.0;
            sag_params(&c[a]);
            double rate = c[a].x.stretch_rate;
            c[a].x = cdpr_catenary_guess(c[a].law, c[a].w, c[a].l0, c[a].p[0], c[a].p[1]);
            c[a].x.stretch_rate = rate;
        }
        it = sag_tower_newton(m, tw, k, Gp, c, &L);
    }
    if (it < 0) {
        w->sag_failures++;
        w->tower_failures++;
    } else {
        w->tower_iterations += it;
    }
    cdpr_vec3 tip = cdpr_v3(0, 0, 0);
    for (int a = 0; a < k; ++a) {
        int i = tw->cables[a];
        if (sag_publish(w, i, &c[a], it >= 0)) catk_remember_lane(c[a].mem, &c[a].x, c[a].p, LIN(&L, a), LANE(a));
        double dx = 0.0, dy = 0.0;
        for (int b = 0; b < k; ++b) {
            double Hb = it >= 0 ? c[b].x.H : 0.0;
            dx += Cinf[a * K + b] * Hb * c[b].gx;
            dy += Cinf[a * K + b] * Hb * c[b].gy;
        }
        w->anchor_disp[i] = cdpr_v3(dx, dy, 0.0);
        double Ha = it >= 0 ? c[a].x.H : 0.0;
        tip = cdpr_v3_add(tip, cdpr_v3(tw->tip_influence[a] * Ha * c[a].gx, tw->tip_influence[a] * Ha * c[a].gy, 0.0));
    }
    w->tower_tip[t] = tip;
}

void cdpr_plant_sag_tower(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int t)
{
    cdpr_plant_sag_tower_with(m, w, in, t, NULL);
}

void cdpr_plant_sag_tower_with(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int t,
                               const cdpr_sag_overlay *ov)
{
    const cdpr_tower *tw = &m->towers[t];
    int k = tw->n_cables;
    if (!isfinite(tw->EI)) { /* rigid: each cable alone (a pulley's driver solves its own cables) */
        for (int a = 0; a < k; ++a) cdpr_plant_sag_cable(m, w, in, tw->cables[a]);
        w->tower_tip[t] = cdpr_v3(0, 0, 0);
        return;
    }
    if (k == 2) sag_tower_k(m, w, in, t, 2, ov);
    else sag_tower_k(m, w, in, t, k, ov);
}

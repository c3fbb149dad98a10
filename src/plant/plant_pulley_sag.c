/* plant_pulley_sag.c — a sagging rope over a swivel pulley (docs/model.md, "Sagging cables over pulleys").
 *
 * The rope runs winch -> entry point -> wrap on the rim -> exit point E -> catenary -> distal anchor P. The pulley's
 * plane contains its (vertical) swivel axis and P, so it is the catenary's vertical plane. E is where the catenary's
 * upper end leaves the rim tangentially: at the exit angle phi with sin phi = side H / T_B, cos phi = up V_B / T_B
 * (cdpr_pulley_tangent_angle), a fixed point in phi solved by plain iteration around the catenary's solve (which moves
 * little with phi: E slides along the rope). The frictionless pulley keeps the tension: the winch segment and the
 * wrap carry T_B at the catenary's strain there, so their rest length is fixed_length / (1 + strain) and the catenary
 * gets the rest of the winch's pay-out l0; it takes the share l0c / l0 of the run's stretch rate (its Voigt term).
 * On a bending tower the tower's joint solve (plant_sag.c) runs inside the same iteration with the exit chords and
 * the free segments' rest lengths (cdpr_sag_overlay). Nothing here allocates. */
#include <math.h>

#include "cdpr/kinematics.h"
#include "plant/plant_sag.h"

enum { K = CDPR_MAX_CABLES_PER_TOWER, MAX_SWEEPS = 30 };

/* A settled exit angle moves by less than this (rad; r times it is below 1e-11 m for any real sheave), and the strain
 * at the exit by less than this (its length effect, fixed_length times it, below 1e-12 m). */
#define PHI_TOL 1e-11
#define STRAIN_TOL 1e-14

typedef struct rope {
    double phi, strain;   /* rad, 1: the exit angle and the strain of the winch segment and wrap at E */
    double TB;            /* N, the tension at E the strain is for */
    double l0c, share;    /* m, 1: the catenary's rest length and its share of the stretch rate */
    cdpr_pulley_chord ch; /* the exit chord at phi */
    double last_strain, last_gap; /* the previous strain and its residual (the secant's other point) */
    int have_last;
} rope;

/* The exit angle and strain to start from: the remembered catenary's (its tangent at the upper end), else the straight
 * rope's exit point and no strain. */
static void rope_start(const cdpr_model *m, const cdpr_plant_work *w, int i, rope *r)
{
    const cdpr_cable *c = &m->cables[i];
    const cdpr_catenary_memory *mem = &w->sag_memory[i];
    r->have_last = 0;
    if (mem->valid && mem->x.H > 0.0) {
        double VB = mem->x.V + c->weight * mem->p[2];
        cdpr_pulley_chord probe = {0};
        probe.side = 1.0;
        probe.up = c->swivel_axis.z > 0.0 ? 1.0 : -1.0;
        r->phi = cdpr_pulley_tangent_angle(&probe, mem->x.H, VB);
        if (cdpr_pulley_chord_at(c, c->proximal, w->distal[i], r->phi).side < 0.0) {
            probe.side = -1.0;
            r->phi = cdpr_pulley_tangent_angle(&probe, mem->x.H, VB);
        }
        r->strain = cdpr_pulley_exit_strain(c->weight, mem->p[2], &mem->x);
        r->TB = sqrt(mem->x.H * mem->x.H + VB * VB);
        if (isfinite(r->phi) && isfinite(r->strain)) return;
    }
    r->phi = CDPR_PI - cdpr_pulley_geometry(c, c->proximal, w->distal[i]).wrap;
    r->strain = 0.0;
    r->TB = 0.0;
}

/* The exit chord at r->phi into the work (the chord the catenary solves) and the catenary's rest length; returns 0,
 * or -1 when the winch segment and wrap take the whole pay-out. */
static int rope_chord(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int i, rope *r)
{
    const cdpr_cable *c = &m->cables[i];
    double l0 = in->rest_length[i];
    r->ch = cdpr_pulley_chord_at(c, c->proximal, w->distal[i], r->phi);
    r->l0c = l0 - cdpr_pulley_fixed_rest(&r->ch, c->weight, r->strain, r->TB);
    r->share = r->l0c / l0;
    w->free_length[i] = r->ch.length;
    w->unit[i] = cdpr_v3_scale(r->ch.chord, 1.0 / r->ch.length);
    return r->l0c > 0.0 ? 0 : -1;
}

/* The tangent angle and exit strain of the solution x at r's chord; returns 1 when they equal r's to the tolerances,
 * else moves r toward them and returns 0. The angle is taken as it comes (the map moves little with phi). The strain
 * is not: a larger strain shortens the winch segment's rest length and lengthens the catenary's, which slackens it,
 * by about fixed_length / l0c per unit strain (exactly so for a straight taut rope: strain = C / l0c - 1), so plain
 * iteration would oscillate with that factor (near 1 for the upper ropes, above 1 where the winch segment is the
 * longer part). The first step divides the strain's residual by that slope plus one (Newton's step for the straight
 * taut rope); the next ones are secant steps on the residual (a sagging or slack rope is softer than straight), kept
 * to that slope's sign. */
static int rope_update(const cdpr_cable *c, const cdpr_catenary_solution *x, rope *r)
{
    double VB = x->V + c->weight * r->l0c, phi = cdpr_pulley_tangent_angle(&r->ch, x->H, VB);
    r->TB = sqrt(x->H * x->H + VB * VB);
    double gap = cdpr_pulley_exit_strain(c->weight, r->l0c, x) - r->strain;
    if (fabs(phi - r->phi) <= PHI_TOL && fabs(gap) <= STRAIN_TOL) return 1;
    double slope = -(1.0 + r->ch.fixed_length / r->l0c);
    if (r->have_last && r->strain != r->last_strain) {
        double secant = (gap - r->last_gap) / (r->strain - r->last_strain);
        if (secant < -1e-3 && isfinite(secant)) slope = secant;
    }
    r->have_last = 1;
    r->last_strain = r->strain;
    r->last_gap = gap;
    r->phi = phi;
    r->strain -= gap / slope;
    return 0;
}

/* The run's quantities from the catenary's solution x (tension, tangent, unit and free length already the
 * catenary's): the whole run's length and stretch, the chord's rate, and the pulley's resultant per N of tension. */
static void rope_publish(const cdpr_cable *c, cdpr_plant_work *w, int i, const rope *r, const cdpr_catenary_solution *x)
{
    const cdpr_pulley_chord *ch = &r->ch;
    double extra = ch->fixed_length - cdpr_pulley_fixed_rest(ch, c->weight, r->strain, r->TB); /* their stretch */
    w->length[i] = ch->fixed_length + ch->length;
    w->length_rate[i] = -cdpr_v3_dot(w->unit[i], w->distal_velocity[i]);
    w->stretch[i] = x->stretch + extra;
    double T = w->tension[i];
    if (!(T > 0.0)) {
        w->pull[i] = cdpr_v3(0.0, 0.0, 0.0);
        return;
    }
    double H = x->H, VB = x->V + c->weight * r->l0c, TB = sqrt(H * H + VB * VB);
    /* the catenary pulls the pulley toward the platform with -(H h, V_B); the winch segment toward the winch with its
     * tension at the entry point, T_B less the weight of the rim's height above it; the rope on the rim weighs on it */
    double r_p = c->def.pulley.radius, entry_z = c->proximal.z, wrap = CDPR_PI - r->phi;
    cdpr_vec3 F = cdpr_v3_scale(ch->winch_dir, TB - c->weight * (ch->exit_z - entry_z));
    F = cdpr_v3_axpy(F, -H, ch->horizontal);
    F.z -= VB + c->weight * r_p * wrap;
    w->pull[i] = cdpr_v3_scale(F, 1.0 / T);
}

void cdpr_plant_pulley_sag_cable(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int i)
{
    const cdpr_cable *c = &m->cables[i];
    cdpr_catenary_memory *mem = &w->sag_memory[i];
    cdpr_catenary_solution x = {0.0, 0.0, 0.0, 0.0};
    cdpr_catenary_lin lin;
    rope r;
    rope_start(m, w, i, &r);
    cdpr_vec3 vp = w->distal_velocity[i];
    double l0_rate = in->rest_length_rate ? in->rest_length_rate[i] : 0.0;
    int settled = 0, failed = 0, its = 0;
    for (int sweep = 0; sweep < MAX_SWEEPS && !settled && !failed; ++sweep) {
        if (rope_chord(m, w, in, i, &r) != 0) {
            failed = 1;
            break;
        }
        /* the exit point held: the chord moves with the distal anchor alone */
        double rates[3] = {-r.share * cdpr_v3_dot(r.ch.horizontal, vp), -r.share * vp.z, r.share * l0_rate};
        int it = cdpr_catenary_solve(&c->law, c->weight, r.l0c, r.ch.span, r.ch.rise, rates, mem, &x, &lin);
        if (it < 0) {
            failed = 1;
            break;
        }
        its += it;
        settled = rope_update(c, &x, &r);
    }
    w->anchor_disp[i] = cdpr_v3(0, 0, 0);
    w->elongation[i] = 0.0;
    w->tower_iterations += its;
    double T = sqrt(x.H * x.H + x.V * x.V);
    if (failed || !settled || !(T > 0.0)) {
        w->sag_failures++;
        w->tower_failures++;
        mem->valid = 0;
        w->tension[i] = 0.0;
        w->tangent[i] = w->unit[i];
        x.stretch = 0.0;
    } else {
        w->tension[i] = T;
        w->tangent[i] = cdpr_v3_scale(cdpr_v3(x.H * r.ch.horizontal.x, x.H * r.ch.horizontal.y, x.V), 1.0 / T);
    }
    rope_publish(c, w, i, &r, &x);
}

void cdpr_plant_pulley_sag_tower(const cdpr_model *m, cdpr_plant_work *w, const cdpr_plant_inputs *in, int t)
{
    const cdpr_tower *tw = &m->towers[t];
    int k = tw->n_cables;
    if (!isfinite(tw->EI)) { /* rigid: each cable alone */
        for (int a = 0; a < k; ++a) {
            int i = tw->cables[a];
            if (m->cables[i].has_pulley) cdpr_plant_pulley_sag_cable(m, w, in, i);
            else cdpr_plant_sag_cable(m, w, in, i);
        }
        w->tower_tip[t] = cdpr_v3(0, 0, 0);
        return;
    }
    rope r[K];
    cdpr_sag_overlay ov;
    for (int a = 0; a < k; ++a) {
        int i = tw->cables[a];
        ov.rest_length[a] = in->rest_length[i];
        ov.rate_share[a] = 1.0;
        if (m->cables[i].has_pulley) rope_start(m, w, i, &r[a]);
    }
    /* only the last joint solve's failures count: the earlier ones are steps of this iteration */
    int sag_failures = w->sag_failures, tower_failures = w->tower_failures, settled = 0, failed = 0;
    for (int sweep = 0; sweep < MAX_SWEEPS && !settled && !failed; ++sweep) {
        for (int a = 0; a < k && !failed; ++a) {
            int i = tw->cables[a];
            if (!m->cables[i].has_pulley) continue;
            failed = rope_chord(m, w, in, i, &r[a]) != 0;
            ov.rest_length[a] = r[a].l0c;
            ov.rate_share[a] = r[a].share;
        }
        if (failed) break;
        w->sag_failures = sag_failures;
        w->tower_failures = tower_failures;
        cdpr_plant_sag_tower_with(m, w, in, t, &ov);
        if (w->sag_failures != sag_failures) {
            failed = 1;
            break;
        }
        settled = 1;
        for (int a = 0; a < k; ++a) {
            int i = tw->cables[a];
            if (m->cables[i].has_pulley) settled = rope_update(&m->cables[i], &w->sag_memory[i].x, &r[a]) && settled;
        }
    }
    if (failed || !settled) { /* the ropes over pulleys pull nothing (the joint solve's own failure is counted) */
        if (w->sag_failures == sag_failures) {
            w->sag_failures++;
            w->tower_failures++;
        }
        for (int a = 0; a < k; ++a) {
            int i = tw->cables[a];
            if (!m->cables[i].has_pulley) continue;
            w->tension[i] = 0.0;
            w->sag_memory[i].valid = 0;
        }
    }
    for (int a = 0; a < k; ++a) {
        int i = tw->cables[a];
        if (!m->cables[i].has_pulley) continue;
        cdpr_catenary_solution x = w->sag_memory[i].x;
        if (!(w->tension[i] > 0.0)) x.stretch = w->stretch[i];
        rope_publish(&m->cables[i], w, i, &r[a], &x);
    }
}

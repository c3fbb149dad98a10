/* kinematics.c — eq. 1 and eq. 2 of the paper, and the swivel pulley's run (docs/model.md, "Pulleys"). */
#include "cdpr/kinematics.h"

#include <math.h>

#include "core/catenary_kernel.h"

/* The pulley's plane through the distal anchor: its height h along the swivel axis a above the entry point, its
 * distance rho from the axis, and the unit e_r from the axis toward it (returned). */
static cdpr_vec3 pulley_plane(cdpr_vec3 a, cdpr_vec3 entry, cdpr_vec3 distal, double *h, double *rho)
{
    cdpr_vec3 v = cdpr_v3_sub(distal, entry);
    *h = cdpr_v3_dot(v, a);
    cdpr_vec3 vr = cdpr_v3_axpy(v, -*h, a);
    *rho = cdpr_v3_norm(vr);
    return cdpr_v3_scale(vr, 1.0 / *rho);
}

/* In the pulley's plane, spanned by the radial direction e_r (from the swivel axis toward the distal anchor) and
 * the axis a, the centre sits at C = entry + r e_r and the rope enters at the entry point (angle pi about C) moving
 * along a. Going round, it leaves at the angle phi where the distal anchor, at distance D from C and angle psi,
 * lies along the tangent: phi = psi + alpha, cos alpha = r / D, sin alpha = L_f / D with the free segment
 * L_f = sqrt(D^2 - r^2). The wrap is pi - phi. cos phi and sin phi follow from the sum of the two angles, so only
 * the wrap itself needs the angles (two atan2, no trigonometric call). */
cdpr_pulley_run cdpr_pulley_geometry(const cdpr_cable *c, cdpr_vec3 entry, cdpr_vec3 distal)
{
    cdpr_pulley_run run;
    const cdpr_vec3 a = c->swivel_axis;
    const double r = c->def.pulley.radius;
    double h, rho;
    cdpr_vec3 er = pulley_plane(a, entry, distal, &h, &rho);
    run.normal = cdpr_v3_cross(a, er);
    double s = rho - r, D2 = s * s + h * h;
    run.free_length = sqrt(D2 - r * r);
    double L = run.free_length, cphi = (s * r - h * L) / D2, sphi = (h * r + s * L) / D2;
    run.wrap = CDPR_PI - atan2(h, s) - atan2(L, r);
    run.centre = cdpr_v3_axpy(entry, r, er);
    run.exit = cdpr_v3_axpy(cdpr_v3_axpy(run.centre, r * cphi, er), r * sphi, a);
    run.unit = cdpr_v3_scale(cdpr_v3_sub(run.exit, distal), 1.0 / L);
    run.kappa = r * (1.0 + cphi) / rho;
    cdpr_vec3 wv = cdpr_v3_sub(c->def.pulley.winch, entry);
    run.winch_length = cdpr_v3_norm(wv);
    run.winch_dir = cdpr_v3_scale(wv, 1.0 / run.winch_length);
    run.length = run.winch_length + r * run.wrap + L;
    return run;
}

/* The same plane as cdpr_pulley_geometry's, (e_r, a) about the centre C = entry + r e_r, with the distal anchor at
 * (s, h) from C: the rim point at phi is C + r (cos phi e_r + sin phi a), so the chord from the distal anchor is
 * (r cos phi - s) e_r + (r sin phi - h) a. With the axis vertical, e_r is horizontal and a = up e_z. */
cdpr_pulley_chord cdpr_pulley_chord_at(const cdpr_cable *c, cdpr_vec3 entry, cdpr_vec3 distal, double phi)
{
    cdpr_pulley_chord ch;
    const cdpr_vec3 a = c->swivel_axis;
    const double r = c->def.pulley.radius;
    double h, rho;
    cdpr_vec3 er = pulley_plane(a, entry, distal, &h, &rho);
    double cp = cos(phi), sp = sin(phi), dr = r * cp - (rho - r), da = r * sp - h;
    ch.up = a.z > 0.0 ? 1.0 : -1.0;
    ch.side = dr <= 0.0 ? 1.0 : -1.0;
    ch.horizontal = cdpr_v3_scale(er, -ch.side);
    ch.chord = cdpr_v3_axpy(cdpr_v3_scale(er, dr), da, a);
    ch.exit = cdpr_v3_add(distal, ch.chord);
    ch.span = fabs(dr);
    ch.rise = da * ch.up;
    ch.length = sqrt(dr * dr + da * da);
    cdpr_vec3 wv = cdpr_v3_sub(c->def.pulley.winch, entry);
    double lw = cdpr_v3_norm(wv);
    ch.winch_dir = cdpr_v3_scale(wv, 1.0 / lw);
    ch.fixed_length = lw + r * (CDPR_PI - phi);
    /* the straight segment W -> entry, then the rim from the entry (angle pi, height entry.z) back to phi */
    ch.fixed_height = lw * 0.5 * (c->def.pulley.winch.z + entry.z) + entry.z * r * (CDPR_PI - phi) + ch.up * r * r * (1.0 + cp);
    ch.exit_z = ch.exit.z;
    return ch;
}

double cdpr_pulley_exit_strain(double w, double l0c, const cdpr_catenary_solution *x)
{
    segment g; /* the kernel's pair of ropes, both lanes this one */
    rope_segment(catk_both(w), catk_both(l0c), catk_both(x->H), catk_both(x->V), &g);
    return g.TB[0] * x->stretch / (g.mean[0] * l0c);
}

int cdpr_pulley_sag_chord_for_tension(const cdpr_cable *c, cdpr_vec3 entry, cdpr_vec3 distal, double l0, double T,
                                      cdpr_pulley_chord *chord, double *l0c_out, double *C_out, double *phi_out)
{
    const cdpr_cable_law *law = &c->law;
    double w = c->weight, phi = CDPR_PI - cdpr_pulley_geometry(c, entry, distal).wrap, TB = T;
    for (int it = 0; it < 40; ++it) {
        cdpr_pulley_chord ch = cdpr_pulley_chord_at(c, entry, distal, phi);
        double l0c = l0 - cdpr_pulley_fixed_rest(&ch, w, TB / law->ES, TB), theta = atan2(ch.rise, ch.span), C, pa;
        if (!(l0c > 0.0) || cdpr_catenary_chord_for_tension(law, w, l0c, T, theta, &C, &pa) != 0) return -1;
        double H = T * cos(pa), VB = T * sin(pa) + w * l0c, next = cdpr_pulley_tangent_angle(&ch, H, VB);
        TB = sqrt(H * H + VB * VB);
        if (fabs(next - phi) <= 1e-12) {
            if (chord) *chord = ch;
            if (l0c_out) *l0c_out = l0c;
            if (C_out) *C_out = C;
            if (phi_out) *phi_out = pa;
            return 0;
        }
        phi = next;
    }
    return -1;
}

double cdpr_pulley_sag_rest_length(const cdpr_model *m, cdpr_pose pose, int i, double T, double *l0c_out,
                                   cdpr_pulley_chord *chord, cdpr_catenary_solution *sol, double dHV[2])
{
    const cdpr_cable *c = &m->cables[i];
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_vec3 P = cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, c->def.distal));
    /* from the straight rope's exit point; the map phi -> tangent angle moves little with phi (for a straight rope
     * not at all to first order: the exit point slides along the rope), so plain iteration settles in a few steps */
    double phi = CDPR_PI - cdpr_pulley_geometry(c, c->proximal, P).wrap, l0c = (double)NAN, d[2] = {0.0, 0.0};
    cdpr_catenary_solution x = {0.0, 0.0, 0.0, 0.0};
    cdpr_pulley_chord ch = cdpr_pulley_chord_at(c, c->proximal, P, phi);
    int settled = 0;
    for (int it = 0; it < 50 && !settled; ++it) {
        ch = cdpr_pulley_chord_at(c, c->proximal, P, phi);
        l0c = cdpr_catenary_rest_length(&c->law, c->weight, ch.span, ch.rise, T, &x, d);
        if (!isfinite(l0c)) break;
        double next = cdpr_pulley_tangent_angle(&ch, x.H, x.V + c->weight * l0c);
        settled = fabs(next - phi) <= 1e-13;
        if (!settled) phi = next;
    }
    if (l0c_out) *l0c_out = l0c;
    if (chord) *chord = ch;
    if (sol) *sol = x;
    if (dHV) {
        dHV[0] = d[0];
        dHV[1] = d[1];
    }
    if (!settled || !isfinite(l0c)) return (double)NAN;
    double VB = x.V + c->weight * l0c;
    return l0c + cdpr_pulley_fixed_rest(&ch, c->weight, cdpr_pulley_exit_strain(c->weight, l0c, &x), sqrt(x.H * x.H + VB * VB));
}

double cdpr_pulley_swivel(const cdpr_cable *c, cdpr_vec3 entry, cdpr_vec3 distal)
{
    cdpr_vec3 v = cdpr_v3_sub(distal, entry), side = cdpr_v3_cross(c->swivel_axis, c->swivel_ref);
    return atan2(cdpr_v3_dot(v, side), cdpr_v3_dot(v, c->swivel_ref));
}

void cdpr_cable_vectors(const cdpr_model *model, cdpr_pose pose, cdpr_vec3 *l, double *length)
{
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    for (int i = 0; i < model->n_cables; ++i) {
        const cdpr_cable *c = &model->cables[i];
        if (c->has_pulley) {
            cdpr_pulley_run run = cdpr_pulley_geometry(c, c->proximal, cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, c->def.distal)));
            if (l) l[i] = cdpr_v3_scale(run.unit, run.free_length);
            if (length) length[i] = run.length;
            continue;
        }
        cdpr_vec3 li = cdpr_cable_vector(c->proximal, c->def.distal, R, pose.p);
        if (l) l[i] = li;
        if (length) length[i] = cdpr_v3_norm(li);
    }
}

void cdpr_structure_matrix(const cdpr_model *model, cdpr_pose pose, double *JT)
{
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    for (int i = 0; i < model->n_cables; ++i) {
        const cdpr_cable *c = &model->cables[i];
        cdpr_vec3 rb = cdpr_m3_mul_v(R, c->def.distal);
        cdpr_vec3 u;
        if (c->has_pulley) {
            u = cdpr_pulley_geometry(c, c->proximal, cdpr_v3_add(pose.p, rb)).unit;
        } else {
            cdpr_vec3 li = cdpr_v3_sub(cdpr_v3_sub(c->proximal, rb), pose.p);
            u = cdpr_v3_scale(li, 1.0 / cdpr_v3_norm(li));
        }
        cdpr_vec3 m = cdpr_v3_cross(rb, u);
        double *col = JT + 6 * i;
        col[0] = u.x; col[1] = u.y; col[2] = u.z;
        col[3] = m.x; col[4] = m.y; col[5] = m.z;
    }
}

double cdpr_sag_cable_pull(const cdpr_model *m, cdpr_pose pose, int i, double T, cdpr_catenary_solution *sol,
                           cdpr_vec3 *tangent, cdpr_vec3 *dpull)
{
    const cdpr_cable *c = &m->cables[i];
    cdpr_catenary_solution x;
    double d[2], l0, ex, ey;
    if (c->has_pulley) { /* the free segment's catenary to its exit point, the run's rest length */
        cdpr_pulley_chord ch;
        l0 = cdpr_pulley_sag_rest_length(m, pose, i, T, NULL, &ch, &x, d);
        ex = ch.horizontal.x;
        ey = ch.horizontal.y;
    } else {
        cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
        cdpr_vec3 chord = cdpr_v3_sub(cdpr_v3_sub(c->proximal, cdpr_m3_mul_v(R, c->def.distal)), pose.p);
        double span = sqrt(chord.x * chord.x + chord.y * chord.y);
        l0 = cdpr_catenary_rest_length(&c->law, c->weight, span, chord.z, T, &x, d);
        ex = span > 0.0 ? chord.x / span : 0.0;
        ey = span > 0.0 ? chord.y / span : 0.0;
    }
    if (sol) *sol = x;
    double TA = sqrt(x.H * x.H + x.V * x.V);
    if (tangent) *tangent = TA > 0.0 ? cdpr_v3(x.H * ex / TA, x.H * ey / TA, x.V / TA) : cdpr_v3(0.0, 0.0, 1.0);
    if (dpull) {
        /* along the rest length: d(H, V) / d l0 over d T / d l0 */
        double dT = TA > 0.0 && isfinite(l0) ? (x.H * d[0] + x.V * d[1]) / TA : 0.0;
        *dpull = dT != 0.0 ? cdpr_v3(d[0] * ex / dT, d[0] * ey / dT, d[1] / dT) : cdpr_v3(0.0, 0.0, 0.0);
    }
    return l0;
}

int cdpr_pull_matrix(const cdpr_model *m, cdpr_pose pose, const double *T, double *W, double *G)
{
    cdpr_structure_matrix(m, pose, W);
    if (G)
        for (int k = 0; k < 6 * m->n_cables; ++k) G[k] = W[k];
    if (m->n_sag == 0) return 0;
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    for (int i = 0; i < m->n_cables; ++i) {
        if (m->cables[i].def.sag != CDPR_SAG_IRVINE) continue;
        cdpr_vec3 t, g, rb = cdpr_m3_mul_v(R, m->cables[i].def.distal);
        if (!isfinite(cdpr_sag_cable_pull(m, pose, i, T[i], NULL, &t, &g))) return -1;
        cdpr_vec3 mt = cdpr_v3_cross(rb, t), mg = cdpr_v3_cross(rb, g);
        double ct[6] = {t.x, t.y, t.z, mt.x, mt.y, mt.z}, cg[6] = {g.x, g.y, g.z, mg.x, mg.y, mg.z};
        for (int k = 0; k < 6; ++k) {
            W[6 * i + k] = ct[k];
            if (G) G[6 * i + k] = cg[k];
        }
    }
    return 0;
}

void cdpr_pull_linearised_wrench(int n, const double *W, const double *G, const double *T, const double w[6], double b[6])
{
    for (int k = 0; k < 6; ++k) {
        b[k] = w[k];
        for (int i = 0; i < n; ++i) b[k] += (W[6 * i + k] - G[6 * i + k]) * T[i];
    }
}

int cdpr_pull_damped_step(const cdpr_model *m, cdpr_pose pose, const double *T, const double *Tn, double alpha, double *Tt,
                          double *W, double *G)
{
    int n = m->n_cables, half = 0;
    for (double frac = alpha; half < 30; ++half, frac *= 0.5) {
        int positive = 1;
        for (int i = 0; i < n; ++i) {
            Tt[i] = T[i] + frac * (Tn[i] - T[i]);
            positive = positive && Tt[i] > 0.0;
        }
        if (positive && cdpr_pull_matrix(m, pose, Tt, W, G) == 0) break;
    }
    return half;
}

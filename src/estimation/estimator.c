/* estimator.c — set-up and per-sample step of the error estimator (section III.C, eq. 8-17). */
#include "cdpr/estimator.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cdpr/catenary.h"
#include "cdpr/kinematics.h"
#include "core/tower.h"
#include "estimation/est_internal.h"

#define DEG CDPR_DEG
/* Heights of the lower cables' v_k agree within this (m): exact mirror symmetry (fold mode). */
#define FOLD_TOL 1e-9

cdpr_estimator_def cdpr_default_estimator_def(void)
{
    cdpr_estimator_def d;
    memset(&d, 0, sizeof d);
    d.method = CDPR_EST_AUTO;
    d.sign_k = 1e4;
    d.sign_c = 0.0;
    d.tilt_max = 0.5 * DEG;
    d.coplanar_tol = 0.01;
    d.inconsistency_max = 0.05;
    d.max_iterations = 30;
    d.step_tol = 1e-12;
    d.invalid_mask = CDPR_EST_INVALID_DEFAULT;
    d.predict_shifts = 1;
    d.refine = 1;
    return d;
}

static cdpr_status fail(char *err, size_t size, const char *msg)
{
    if (err && size) snprintf(err, size, "%s", msg);
    return CDPR_ERR_INPUT;
}

/* Picks the cables of a role (when n == 0) or checks the given list. Returns the count or -1. */
static int cable_list(const cdpr_model *m, cdpr_cable_role role, int n_given, const int *given, int max, int *out)
{
    int n = 0;
    if (n_given > 0) {
        if (n_given > max) return -1;
        for (int k = 0; k < n_given; ++k) {
            if (given[k] < 0 || given[k] >= m->n_cables) return -1;
            for (int j = 0; j < k; ++j)
                if (given[j] == given[k]) return -1;
            out[n++] = given[k];
        }
        return n;
    }
    for (int i = 0; i < m->n_cables; ++i)
        if (m->cables[i].def.role == role) {
            if (n == max) return -1;
            out[n++] = i;
        }
    return n;
}

/* Frustum layout of four lower cables: orders them cyclically by the azimuth of their proximal
 * anchors and derives d, a, c, b of eq. 8-10; returns 0 when the layout is not a frustum (anchors
 * not at one height, opposite edges not parallel or not of equal length, d = a or c = b). */
static int frustum_layout(cdpr_estimator *e)
{
    const cdpr_vec3 *A = e->a, *B = e->b;
    double cx = 0.25 * (A[0].x + A[1].x + A[2].x + A[3].x), cy = 0.25 * (A[0].y + A[1].y + A[2].y + A[3].y);
    double az[4];
    int o[4] = {0, 1, 2, 3};
    for (int k = 0; k < 4; ++k) az[k] = atan2(A[k].y - cy, A[k].x - cx);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3 - i; ++j)
            if (az[o[j]] > az[o[j + 1]]) {
                int t = o[j];
                o[j] = o[j + 1];
                o[j + 1] = t;
            }
    double scale = 0.0;
    for (int k = 0; k < 4; ++k) scale = fmax(scale, cdpr_v3_norm(cdpr_v3_sub(A[k], A[(k + 1) % 4])));
    double tol = 1e-9 * (1.0 + scale);
    for (int k = 1; k < 4; ++k)
        if (fabs(A[k].z - A[0].z) > tol || fabs(B[k].z - B[0].z) > tol) return 0;
    /* x along the proximal edge 1 -> 4, y normal to it in the horizontal plane, toward line 2-3 */
    cdpr_vec3 e14 = cdpr_v3_sub(A[o[3]], A[o[0]]), e23 = cdpr_v3_sub(A[o[2]], A[o[1]]);
    double d = hypot(e14.x, e14.y);
    if (!(d > tol)) return 0;
    cdpr_vec3 x = cdpr_v3(e14.x / d, e14.y / d, 0.0), y = cdpr_v3(-x.y, x.x, 0.0);
    cdpr_vec3 b14 = cdpr_v3_sub(B[o[3]], B[o[0]]), b23 = cdpr_v3_sub(B[o[2]], B[o[1]]);
    double a = cdpr_v3_dot(b14, x);
    if (fabs(cdpr_v3_dot(e23, y)) > tol || fabs(cdpr_v3_dot(e23, x) - d) > tol) return 0;
    if (fabs(cdpr_v3_dot(b14, y)) > tol || fabs(cdpr_v3_dot(b23, y)) > tol || fabs(cdpr_v3_dot(b23, x) - a) > tol)
        return 0;
    double c = cdpr_v3_dot(cdpr_v3_sub(A[o[1]], A[o[0]]), y);
    double b = cdpr_v3_dot(cdpr_v3_sub(B[o[1]], B[o[0]]), y);
    if (c < 0.0) { /* keep c > 0: measure y toward the line 2-3 */
        c = -c;
        b = -b;
    }
    if (!(fabs(d - a) > 1e-6 * d) || !(fabs(c - b) > 1e-6 * (c > 0.0 ? c : 1.0))) return 0;
    for (int k = 0; k < 4; ++k) e->order[k] = o[k];
    e->fd = d;
    e->fa = a;
    e->fc = c;
    e->fb = b;
    return 1;
}

/* The tower of cable i: its cables and their influence on cable i's anchor (eq. 7), into n, self, cables, C. */
static void tower_of_cable(const cdpr_model *m, int i, int *n, int *self, int *cables, double *C)
{
    int t = m->cables[i].def.tower;
    *n = 0;
    if (t < 0 || !isfinite(m->towers[t].EI)) return;
    const cdpr_tower *tw = &m->towers[t];
    for (int a = 0; a < tw->n_cables; ++a)
        if (tw->cables[a] == i) *self = a;
    for (int b = 0; b < tw->n_cables; ++b) {
        cables[b] = tw->cables[b];
        C[b] = tw->influence[*self * CDPR_MAX_CABLES_PER_TOWER + b];
    }
    *n = tw->n_cables;
}

/* The tower of lower cable k: its cables and their influence on the lower cable's anchor (eq. 7). */
static void tower_of_lower(cdpr_estimator *e, const cdpr_model *m, int k)
{
    int i = e->lower[k], t = m->cables[i].def.tower;
    e->tw_n[k] = 0;
    if (t < 0 || !isfinite(m->towers[t].EI)) return;
    const cdpr_tower *tw = &m->towers[t];
    for (int a = 0; a < tw->n_cables; ++a)
        if (tw->cables[a] == i) e->tw_self[k] = a;
    for (int b = 0; b < tw->n_cables; ++b) {
        e->tw_cable[k][b] = tw->cables[b];
        e->tw_C[k][b] = tw->influence[e->tw_self[k] * CDPR_MAX_CABLES_PER_TOWER + b];
    }
    e->tw_n[k] = tw->n_cables;
}

cdpr_status cdpr_estimator_init(cdpr_estimator *est, const cdpr_estimator_def *def, char *err, size_t err_size)
{
    if (!est || !def) return fail(err, err_size, "estimator: NULL argument");
    const cdpr_model *m = def->model;
    if (!m) return fail(err, err_size, "estimator.model: a model is required");
    if (m->n_cables > CDPR_EST_MAX_CABLES) return fail(err, err_size, "estimator.model: more than 32 cables");
    if (!(def->sign_k >= 0.0) || !isfinite(def->sign_k) || !isfinite(def->sign_c))
        return fail(err, err_size, "estimator.sign_k/sign_c: must be finite, k >= 0");
    if (!(def->tilt_max > 0.0) || !(def->coplanar_tol >= 0.0) || !(def->inconsistency_max >= 0.0))
        return fail(err, err_size, "estimator: tilt_max must be > 0, tolerances >= 0");
    if (def->max_iterations < 1 || !(def->step_tol > 0.0))
        return fail(err, err_size, "estimator: max_iterations must be >= 1 and step_tol > 0");
    memset(est, 0, sizeof *est);
    est->def = *def;
    est->def.model = NULL;
    est->n_cables = m->n_cables;
    est->n_lower = cable_list(m, CDPR_ROLE_LOWER, def->n_lower, def->lower, CDPR_EST_MAX_LOWER, est->lower);
    if (est->n_lower < 3) return fail(err, err_size, "estimator.lower: need 3 to 16 distinct lower cables");
    est->n_upper = cable_list(m, CDPR_ROLE_UPPER, def->n_upper, def->upper, CDPR_EST_MAX_UPPER, est->upper);
    if (est->n_upper < 0) return fail(err, err_size, "estimator.upper: at most 16 distinct valid cable indices");
    double wmin = HUGE_VAL, wmax = -HUGE_VAL;
    est->coupling = m->tower_coupling;
    if (def->kind != CDPR_EST_KIND_PAPER && def->kind != CDPR_EST_KIND_CABLES)
        return fail(err, err_size, "estimator.kind: paper or cables");
    for (int i = 0; i < m->n_cables; ++i) {
        est->a_all[i] = m->cables[i].proximal;
        est->b_all[i] = m->cables[i].def.distal;
        est->law_all[i] = m->cables[i].law;
        est->weight_all[i] = m->cables[i].def.sag == CDPR_SAG_IRVINE ? m->cables[i].weight : 0.0;
        est->cable_all[i] = m->cables[i];
        est->n_pulleys += m->cables[i].has_pulley;
        tower_of_cable(m, i, &est->all_tw_n[i], &est->all_tw_self[i], est->all_tw_cable[i], est->all_tw_C[i]);
    }
    for (int k = 0; k < est->n_lower; ++k) {
        const cdpr_cable *c = &m->cables[est->lower[k]];
        est->a[k] = c->proximal;
        est->b[k] = c->def.distal;
        est->law[k] = c->law;
        tower_of_lower(est, m, k);
        est->n_lower_pulleys += c->has_pulley;
        double w = est->a[k].z - est->b[k].z;
        wmin = fmin(wmin, w);
        wmax = fmax(wmax, w);
    }
    est->w_spread = wmax - wmin;
    for (int k = 0; k < est->n_upper; ++k) est->bu[k] = m->cables[est->upper[k]].def.distal;
    /* over a pulley the rope leaves from an exit point that moves with the platform: no fixed frustum */
    int frustum = est->n_lower == 4 && est->n_lower_pulleys == 0 && frustum_layout(est);
    if (def->method == CDPR_EST_FRUSTUM && est->n_lower_pulleys > 0)
        return fail(err, err_size, "estimator.method: FRUSTUM needs fixed lower anchors (eq. 8-10); over a pulley the "
                                   "rope's exit point moves with the platform (use lsq or auto)");
    if (def->method == CDPR_EST_FRUSTUM && !frustum)
        return fail(err, err_size, "estimator.method: FRUSTUM needs four lower cables in a frustum layout (eq. 8-10)");
    est->method = def->method == CDPR_EST_LSQ ? CDPR_EST_LSQ : (frustum ? CDPR_EST_FRUSTUM : CDPR_EST_LSQ);
    return CDPR_OK;
}

static int inputs_finite(const cdpr_estimator *e, const cdpr_est_input *in)
{
    if (!isfinite(in->target.x) || !isfinite(in->target.y) || !isfinite(in->target.z)) return 0;
    for (int j = 0; j < 3; ++j)
        if (!isfinite(in->rpy[j])) return 0;
    for (int k = 0; k < e->n_lower; ++k) {
        int i = e->lower[k];
        if (!isfinite(in->tension[i]) || !isfinite(in->rest_length[i])) return 0;
        if (in->rise && !isfinite(in->rise[i])) return 0;
        if (in->anchor_shift && !isfinite(in->anchor_shift[i])) return 0;
    }
    return 1;
}

/* l* of model cable i carrying f (eq. 3-4 inverted, plus the shift of its anchor, eq. 7); with sag_correction, a
 * sagging cable's chord for f with the chord rising as at the target (R, target: attitude and position there),
 * and in *turn the angle (rad) from its end tangent at the platform up to that chord (0 otherwise). */
static inline __attribute__((always_inline)) double cable_lstar(const cdpr_estimator *e, int i, double l0, double f,
                                                               double shift, cdpr_mat3 R, cdpr_vec3 target,
                                                               double *turn)
{
    *turn = 0.0;
    double w = e->weight_all[i];
    if (!e->def.sag_correction || !(w > 0.0) || !(f > 0.0)) return cdpr_lower_segment_length(&e->law_all[i], l0, f, shift);
    cdpr_vec3 v = cdpr_cable_vector(e->a_all[i], e->b_all[i], R, target);
    double theta = atan2(v.z, hypot(v.x, v.y)), C, phi;
    cdpr_catenary_chord_for_tension(&e->law_all[i], w, l0, f, theta, &C, &phi);
    *turn = theta - phi;
    return C + shift;
}

/* Where cable i's straight segment ends on its proximal side when its distal anchor is at `distal` (m, world): its
 * anchor point, or over a swivel pulley the exit point of the run to that distal anchor (cdpr_pulley_geometry, the
 * plant's copy). *fixed (m) receives the rest of the run, which the free segment's length leaves out: the winch
 * segment and the wrap (0 for a point anchor). Taken at an estimate P^ of the distal anchor, the free segment
 * |E(P^) - P| plus that fixed part has the run's value and gradient (-u) at P^: the run is matched to first order,
 * and the length is off by (kappa / 2 L_f) dn^2 for P off P^ by dn normal to the pulley's plane (docs/estimation.md). */
static cdpr_vec3 proximal_end(const cdpr_estimator *e, int i, cdpr_vec3 distal, double *fixed)
{
    if (!e->cable_all[i].has_pulley) {
        *fixed = 0.0;
        return e->a_all[i];
    }
    const cdpr_cable *c = &e->cable_all[i];
    cdpr_pulley_run run = cdpr_pulley_geometry(c, c->proximal, distal);
    *fixed = run.winch_length + c->def.pulley.radius * run.wrap;
    return run.exit;
}

/* With sag_correction, a sagging rope over a pulley carrying f at the platform: its free segment is the catenary
 * from the distal anchor to the exit point E where its upper end leaves the rim tangentially (docs/model.md,
 * "Sagging cables over pulleys"), of rest length l0 less the winch segment's and wrap's at their strain (taken as the
 * linear law's, T_B / ES: the ropes are at rest and taut; cdpr_pulley_sag_chord_for_tension). Returns the chord
 * |E - P| plus the anchor's shift, E in *end and the turn from the platform end's tangent to the chord in *turn; NAN
 * when it does not settle. */
static double sag_pulley_segment(const cdpr_estimator *e, int i, double l0, double f, double shift, cdpr_vec3 distal,
                                 cdpr_vec3 *end, double *turn)
{
    const cdpr_cable *c = &e->cable_all[i];
    cdpr_pulley_chord ch;
    double C, pa;
    if (cdpr_pulley_sag_chord_for_tension(c, c->proximal, distal, l0, f, &ch, NULL, &C, &pa) != 0) {
        *end = c->proximal;
        *turn = 0.0;
        return (double)NAN;
    }
    *end = ch.exit;
    *turn = atan2(ch.rise, ch.span) - pa;
    return C + shift;
}

/* Cable i's straight segment for the estimator: l* (its free segment's over a pulley) and its proximal end (the
 * anchor, or the pulley's exit point for the distal anchor at `distal`), the level's turn in *turn. */
static double cable_segment(const cdpr_estimator *e, int i, double l0, double f, double shift, cdpr_mat3 R,
                            cdpr_vec3 at, cdpr_vec3 distal, cdpr_vec3 *end, double *turn)
{
    if (e->n_pulleys > 0 && e->cable_all[i].has_pulley && e->def.sag_correction && e->weight_all[i] > 0.0 && f > 0.0)
        return sag_pulley_segment(e, i, l0, f, shift, distal, end, turn);
    double fixed, L = cable_lstar(e, i, l0, f, shift, R, at, turn);
    *end = e->a_all[i];
    if (e->n_pulleys > 0 && e->cable_all[i].has_pulley) {
        *end = proximal_end(e, i, distal, &fixed);
        L -= fixed;
    }
    return L;
}

/* Phase 1: l* of every lower cable and, with pulleys, the proximal end A of its straight segment (the anchor, or a
 * pulley's exit point at the geometry's pose; l* is then the free segment's; A untouched without pulleys); rise (n_cables entries) receives the levels'
 * readings turned from the end tangents to the chords (sag_correction; otherwise as read), when in->rise is given.
 * Returns 0 when a pulley's geometry is not finite at that pose (its distal anchor on the swivel axis). */
static int segment_lengths(const cdpr_estimator *e, const cdpr_est_input *in, double *L, cdpr_vec3 *A, double *rise,
                           cdpr_est_output *out)
{
    cdpr_mat3 R = cdpr_m3_identity(); /* the target attitude is zero (III.D) */
    cdpr_vec3 at = in->chord_at ? *in->chord_at : in->target;
    int finite = 1;
    if (in->rise) memcpy(rise, in->rise, sizeof(double) * (size_t)e->n_cables);
    for (int k = 0; k < e->n_lower; ++k) {
        int i = e->lower[k];
        double f = in->tension[i], turn;
        if (!(f > 0.0)) out->flags |= CDPR_EST_FLAG_SLACK;
        double shift = in->anchor_shift ? in->anchor_shift[i] : 0.0;
        cdpr_vec3 end;
        L[k] = cable_segment(e, i, in->rest_length[i], f, shift, R, at, cdpr_v3_add(at, e->b[k]), &end, &turn);
        if (e->n_lower_pulleys > 0) A[k] = e->a[k];
        if (e->n_lower_pulleys > 0 && e->cable_all[i].has_pulley) {
            A[k] = end;
            finite = finite && isfinite(L[k]) && isfinite(A[k].x) && isfinite(A[k].y) && isfinite(A[k].z);
        }
        if (in->rise) rise[i] += turn;
        out->lstar[i] = L[k];
    }
    return finite;
}

/* Phase 2: the signs from the levels (eq. 11-13). */
static void level_sign(const cdpr_estimator *e, const cdpr_est_input *in, cdpr_est_output *out)
{
    if (!in->rise) {
        out->flags |= CDPR_EST_FLAG_NO_LEVELS;
        out->alpha = 0.0;
        out->sigma = 1.0;
        return;
    }
    double alpha = 0.0;
    for (int k = 0; k < e->n_lower; ++k) alpha += in->rise[e->lower[k]];
    out->alpha = alpha;
    out->sigma = cdpr_smooth_sign(alpha, e->def.sign_k, e->def.sign_c);
}

/* Phase 3: h and ez from the lengths, by eq. 8-10 or by least squares, signed by eq. 14-15. */
static void vertical_error(const cdpr_estimator *e, const cdpr_est_input *in, const double *L, const cdpr_vec3 *A,
                           double wbar, cdpr_est_output *out)
{
    out->method = e->method;
    if (e->method == CDPR_EST_FRUSTUM) {
        double l4[4];
        for (int k = 0; k < 4; ++k) l4[k] = L[e->order[k]];
        out->h = cdpr_frustum_height(l4, e->fd, e->fa, e->fc, e->fb, e->def.inconsistency_max, &out->h1, &out->h2,
                                     &out->flags);
        out->dh = out->h * out->sigma;
        out->ez = wbar - out->dh;
        out->offset = cdpr_v3(0.0, 0.0, out->ez);
        return;
    }
    cdpr_vec3 v[CDPR_EST_MAX_LOWER];
    for (int k = 0; k < e->n_lower; ++k) v[k] = cdpr_v3_sub(cdpr_v3_sub(A[k], in->target), e->b[k]);
    double spread = e->w_spread;
    if (e->n_lower_pulleys > 0) { /* the exit points' heights move with the platform */
        double wmin = HUGE_VAL, wmax = -HUGE_VAL;
        for (int k = 0; k < e->n_lower; ++k) {
            wmin = fmin(wmin, A[k].z - e->b[k].z);
            wmax = fmax(wmax, A[k].z - e->b[k].z);
        }
        spread = wmax - wmin;
    }
    int fold = spread <= FOLD_TOL;
    int side = (out->alpha - e->def.sign_c >= 0.0 || !in->rise) ? 1 : -1;
    est_lsq_result r;
    est_lsq_solve(e->n_lower, v, L, fold, wbar, side, e->def.max_iterations, e->def.step_tol, &r);
    out->iterations = r.iterations;
    out->residual_rms = r.rms;
    if (!r.converged) out->flags |= CDPR_EST_FLAG_NO_CONVERGENCE;
    if (fold) {
        if (r.t < 0.0) {
            out->flags |= CDPR_EST_FLAG_CLAMPED;
            if (-r.t > e->def.inconsistency_max * e->def.inconsistency_max) out->flags |= CDPR_EST_FLAG_INCONSISTENT;
        }
        out->h = sqrt(r.t > 0.0 ? r.t : 0.0);
        out->dh = out->h * out->sigma;
    } else {
        /* no mirror symmetry: the geometry fixes the side; the levels only chose the start */
        out->dh = wbar - r.p.z;
        out->h = fabs(out->dh);
    }
    out->ez = wbar - out->dh;
    out->offset = cdpr_v3(r.p.x, r.p.y, out->ez);
    out->offset_xy_valid = 1;
}

static void cables_step(const cdpr_estimator *e, const cdpr_est_input *in, cdpr_est_output *out);

void cdpr_estimator_step(const cdpr_estimator *e, const cdpr_est_input *in, cdpr_est_output *out)
{
    if (e->def.kind == CDPR_EST_KIND_CABLES) {
        cables_step(e, in, out);
        return;
    }
    memset(out, 0, sizeof *out);
    out->method = e->method;
    if (!inputs_finite(e, in)) {
        out->flags = CDPR_EST_FLAG_NONFINITE;
        out->valid = !(out->flags & e->def.invalid_mask);
        return;
    }
    double L[CDPR_EST_MAX_LOWER], W[CDPR_EST_MAX_LOWER], wbar = 0.0, rise[CDPR_EST_MAX_CABLES];
    cdpr_vec3 Abuf[CDPR_EST_MAX_LOWER];
    const cdpr_vec3 *A = e->n_lower_pulleys > 0 ? Abuf : e->a; /* the exit points move, the anchors do not */
    if (!segment_lengths(e, in, L, Abuf, rise, out)) {
        memset(out, 0, sizeof *out);
        out->method = e->method;
        out->flags = CDPR_EST_FLAG_NONFINITE;
        out->valid = !(out->flags & e->def.invalid_mask);
        return;
    }
    cdpr_est_input turned = *in; /* the levels' readings as the chords' angles */
    if (in->rise) turned.rise = rise;
    in = &turned;
    level_sign(e, in, out);
    for (int k = 0; k < e->n_lower; ++k) {
        W[k] = A[k].z - in->target.z - e->b[k].z; /* lower proximal height above the target distal anchor */
        wbar += W[k];
        if (fabs(W[k]) > e->def.coplanar_tol) out->flags |= CDPR_EST_FLAG_NONCOPLANAR;
    }
    wbar /= e->n_lower;
    out->tilt = fmax(fabs(in->rpy[0]), fabs(in->rpy[1]));
    if (out->tilt > e->def.tilt_max) out->flags |= CDPR_EST_FLAG_TILT;
    vertical_error(e, in, L, A, wbar, out);
    if (in->rise) { /* the levels alone: l*_i sin(alpha_i) is the drop of anchor i below its proximal anchor */
        double s = 0.0;
        for (int k = 0; k < e->n_lower; ++k) s += W[k] - L[k] * sin(in->rise[e->lower[k]]);
        out->ez_level = s / e->n_lower;
    }
    double row[3];
    est_distal_height_row(in->rpy, row);
    for (int k = 0; k < e->n_upper; ++k) out->dz_b[e->upper[k]] = est_distal_height_dot(row, e->bu[k]);
    out->valid = !(out->flags & e->def.invalid_mask);
}

double cdpr_estimator_sensitivity(const cdpr_estimator *e, const cdpr_est_input *in, double df, double *dez_df)
{
    if (!(df > 0.0)) df = 1.0;
    double t[CDPR_EST_MAX_CABLES];
    memcpy(t, in->tension, sizeof(double) * (size_t)e->n_cables);
    cdpr_est_input pert = *in;
    pert.tension = t;
    cdpr_est_output op, om;
    if (dez_df)
        for (int i = 0; i < e->n_cables; ++i) dez_df[i] = 0.0;
    double ss = 0.0;
    int all = e->def.kind == CDPR_EST_KIND_CABLES, n = all ? e->n_cables : e->n_lower;
    for (int k = 0; k < n; ++k) {
        int i = all ? k : e->lower[k];
        t[i] = in->tension[i] + df;
        cdpr_estimator_step(e, &pert, &op);
        t[i] = in->tension[i] - df;
        cdpr_estimator_step(e, &pert, &om);
        t[i] = in->tension[i];
        double g = (op.ez - om.ez) / (2.0 * df);
        if (dez_df) dez_df[i] = g;
        ss += g * g;
    }
    return sqrt(ss);
}

/* With sag_correction, a sagging cable loads its tower with its catenary's horizontal tension H = T cos(phi), phi
 * its end tangent's rise at the platform, not with T cos(theta) along its chord (rising at theta): the factor
 * cos(phi) / cos(theta) on its load (1 otherwise). The rope's weight is taken as that of its chord's length (the
 * rest length is within 0.1 % of it; phi moves by that fraction of its 0.005-0.015 rad turn). */
static double sag_load_factor(const cdpr_estimator *e, int j, cdpr_mat3 R, cdpr_vec3 position, const double *tension)
{
    double w = e->weight_all[j], T = tension[j];
    if (!e->def.sag_correction || !(w > 0.0) || !(T > 0.0)) return 1.0;
    cdpr_vec3 l = cdpr_cable_vector(e->a_all[j], e->b_all[j], R, position);
    double span = hypot(l.x, l.y), theta = atan2(l.z, span), C, phi;
    if (cdpr_catenary_chord_for_tension(&e->law_all[j], w, cdpr_v3_norm(l), T, theta, &C, &phi) != 0) return 1.0;
    return cos(phi) / cos(theta);
}

/* The shift of one anchor toward its platform anchor: eq. 7 superposed over the n cables of its tower
 * (influences C, the anchor's own cable at position self), pulling with their tensions along their
 * directions at (R, position), through the model's coupling rule (core/tower.h). */
static double anchor_shift(const cdpr_estimator *e, int n, const int *cables, const double *C, int self, cdpr_mat3 R,
                           cdpr_vec3 position, const double *tension)
{
    enum { K = CDPR_MAX_CABLES_PER_TOWER };
    if (n <= 0 || n > K) return 0.0;
    double hx[K] = {0}, hy[K] = {0}, G[K], sum = 0.0;
    for (int b = 0; b < n; ++b) {
        int j = cables[b];
        const cdpr_cable *c = &e->cable_all[j];
        if (e->n_pulleys > 0 && c->has_pulley) { /* the pulley's resultant of its two segments, as the plant loads it */
            cdpr_pulley_run run =
                cdpr_pulley_geometry(c, c->proximal, cdpr_v3_add(position, cdpr_m3_mul_v(R, e->b_all[j])));
            cdpr_vec3 pull = cdpr_pulley_pull(&run);
            hx[b] = pull.x;
            hy[b] = pull.y;
            continue;
        }
        cdpr_vec3 l = cdpr_cable_vector(e->a_all[j], e->b_all[j], R, position);
        double L = cdpr_v3_norm(l);
        hx[b] = -l.x / L;
        hy[b] = -l.y / L;
    }
    cdpr_tower_coupling_row(e->coupling, n, C, hx, hy, self, G);
    for (int b = 0; b < n; ++b) sum += G[b] * tension[cables[b]] * sag_load_factor(e, cables[b], R, position, tension);
    return sum;
}

void cdpr_estimator_predict_shifts(const cdpr_estimator *e, cdpr_vec3 position, const double rpy[3],
                                   const double *tension, double *shift)
{
    for (int i = 0; i < e->n_cables; ++i) shift[i] = 0.0;
    cdpr_mat3 R = cdpr_m3_from_rpy(rpy[0], rpy[1], rpy[2]);
    enum { K = CDPR_MAX_CABLES_PER_TOWER };
    if (e->def.kind == CDPR_EST_KIND_CABLES) {
        for (int i = 0; i < e->n_cables; ++i)
            shift[i] = anchor_shift(e, e->all_tw_n[i], e->all_tw_cable[i], e->all_tw_C[i], e->all_tw_self[i], R,
                                    position, tension);
        return;
    }
    for (int k = 0; k < e->n_lower; ++k)
        shift[e->lower[k]] = anchor_shift(e, e->tw_n[k], e->tw_cable[k], e->tw_C[k], e->tw_self[k], R, position, tension);
}

void cdpr_estimator_estimate(const cdpr_estimator *e, const cdpr_est_measurement *in, cdpr_est_output *out,
                             double *shift_out)
{
    double shift[CDPR_EST_MAX_CABLES] = {0};
    int predict = e->def.predict_shifts && isfinite(in->target.x) && isfinite(in->target.y) && isfinite(in->target.z);
    if (predict) cdpr_estimator_predict_shifts(e, in->target, in->target_rpy, in->tension, shift);
    cdpr_est_input ei = {in->tension, in->rest_length, in->rise, shift, {in->rpy[0], in->rpy[1], in->rpy[2]}, in->target};
    cdpr_estimator_step(e, &ei, out);
    /* the refinement: the shifts and the pulleys' exit points again at the first estimate */
    int targeted = isfinite(in->target.x) && isfinite(in->target.y) && isfinite(in->target.z);
    if ((predict || (e->n_pulleys > 0 && targeted)) && e->def.refine && out->valid) {
        cdpr_vec3 p = in->target;
        if (e->def.kind == CDPR_EST_KIND_CABLES) p = cdpr_v3_add(p, out->offset);
        else p.z += out->ez;
        if (predict) cdpr_estimator_predict_shifts(e, p, in->target_rpy, in->tension, shift);
        cdpr_vec3 at = p; /* the paper's kind: the exit points swing with the horizontal offset too (LSQ has it) */
        if (e->def.kind == CDPR_EST_KIND_PAPER && e->n_lower_pulleys > 0 && out->offset_xy_valid) {
            at.x += out->offset.x;
            at.y += out->offset.y;
        }
        ei.chord_at = &at;
        cdpr_estimator_step(e, &ei, out);
    }
    if (shift_out) memcpy(shift_out, shift, sizeof(double) * (size_t)e->n_cables);
}

/* ---- CDPR_EST_KIND_CABLES: the position fitted to every cable's length, the attitude from the IMU ---- */

/* Solves the symmetric 3x3 system A x = b by Cramer's rule; 0 when A is singular. */
static int solve3(double A[3][3], const double b[3], double x[3])
{
    double c00 = A[1][1] * A[2][2] - A[1][2] * A[2][1], c01 = A[1][2] * A[2][0] - A[1][0] * A[2][2],
           c02 = A[1][0] * A[2][1] - A[1][1] * A[2][0];
    double det = A[0][0] * c00 + A[0][1] * c01 + A[0][2] * c02;
    if (!(fabs(det) > 0.0) || !isfinite(det)) return 0;
    double M[3][3];
    for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) M[r][k] = k == c ? b[r] : A[r][k];
        x[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
    }
    return 1;
}

/* min over p of sum_i (|v_i - p| - L_i)^2, v_i = a_i - R b_i (R from the measured angles): Gauss-Newton
 * from the target, each step the normal equations of the linearised lengths (the Jacobian row of cable i
 * is -u_i, its unit vector), backtracking when the cost grows. */
static void cables_step(const cdpr_estimator *e, const cdpr_est_input *in, cdpr_est_output *out)
{
    memset(out, 0, sizeof *out);
    out->method = CDPR_EST_LSQ;
    int n = e->n_cables, finite = isfinite(in->target.x) && isfinite(in->target.y) && isfinite(in->target.z);
    for (int j = 0; j < 3; ++j) finite = finite && isfinite(in->rpy[j]);
    for (int i = 0; i < n && finite; ++i)
        finite = isfinite(in->tension[i]) && isfinite(in->rest_length[i]) && (!in->rise || isfinite(in->rise[i])) &&
                 (!in->anchor_shift || isfinite(in->anchor_shift[i]));
    if (!finite) {
        out->flags = CDPR_EST_FLAG_NONFINITE;
        out->valid = !(out->flags & e->def.invalid_mask);
        return;
    }
    double L[CDPR_EST_MAX_CABLES];
    cdpr_vec3 v[CDPR_EST_MAX_CABLES], end[CDPR_EST_MAX_CABLES];
    cdpr_mat3 R = cdpr_m3_from_rpy(in->rpy[0], in->rpy[1], in->rpy[2]);
    cdpr_vec3 at = in->chord_at ? *in->chord_at : in->target;
    for (int i = 0; i < n && finite; ++i) { /* step 1 for every cable; over a pulley its free segment */
        double f = in->tension[i];
        if (!(f > 0.0)) out->flags |= CDPR_EST_FLAG_SLACK;
        double turn;
        cdpr_vec3 rb = cdpr_m3_mul_v(R, e->b_all[i]);
        L[i] = cable_segment(e, i, in->rest_length[i], f, in->anchor_shift ? in->anchor_shift[i] : 0.0, R, at,
                             cdpr_v3_add(at, rb), &end[i], &turn);
        if (e->n_pulleys > 0 && e->cable_all[i].has_pulley)
            finite = isfinite(L[i]) && isfinite(end[i].x) && isfinite(end[i].y) && isfinite(end[i].z);
        v[i] = cdpr_v3_sub(end[i], rb);
    }
    if (!finite) { /* a pulley's geometry at that pose: its distal anchor on the swivel axis */
        memset(out, 0, sizeof *out);
        out->method = CDPR_EST_LSQ;
        out->flags = CDPR_EST_FLAG_NONFINITE;
        out->valid = !(out->flags & e->def.invalid_mask);
        return;
    }
    for (int k = 0; k < e->n_lower; ++k) out->lstar[e->lower[k]] = L[e->lower[k]];
    cdpr_vec3 p = in->target;
    double cost = 0.0;
    for (int i = 0; i < n; ++i) {
        double r = cdpr_v3_norm(cdpr_v3_sub(v[i], p)) - L[i];
        cost += r * r;
    }
    int converged = 0, it = 0;
    while (it < e->def.max_iterations && !converged) {
        ++it;
        double A[3][3] = {{0}}, g[3] = {0}, dp[3];
        for (int i = 0; i < n; ++i) {
            cdpr_vec3 d = cdpr_v3_sub(v[i], p);
            double len = cdpr_v3_norm(d), r = len - L[i];
            double u[3] = {d.x / len, d.y / len, d.z / len}; /* d r / d p = -u */
            for (int a = 0; a < 3; ++a) {
                g[a] += u[a] * r; /* -J^T r */
                for (int b = 0; b < 3; ++b) A[a][b] += u[a] * u[b];
            }
        }
        if (!solve3(A, g, dp)) break;
        double step = 1.0, new_cost = 0.0;
        cdpr_vec3 q = p;
        for (int tries = 0; tries < 30; ++tries, step *= 0.5) {
            q = cdpr_v3(p.x + step * dp[0], p.y + step * dp[1], p.z + step * dp[2]);
            new_cost = 0.0;
            for (int i = 0; i < n; ++i) {
                double r = cdpr_v3_norm(cdpr_v3_sub(v[i], q)) - L[i];
                new_cost += r * r;
            }
            if (new_cost <= cost) break;
        }
        double moved = step * sqrt(dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]);
        if (new_cost <= cost) {
            p = q;
            cost = new_cost;
        }
        converged = moved < e->def.step_tol || new_cost > cost;
    }
    out->iterations = it;
    out->residual_rms = sqrt(cost / n);
    if (!converged) out->flags |= CDPR_EST_FLAG_NO_CONVERGENCE;
    out->offset = cdpr_v3_sub(p, in->target);
    out->offset_xy_valid = 1;
    out->ez = out->offset.z;
    out->dh = -out->ez;
    out->h = fabs(out->ez);
    out->sigma = 1.0;
    out->tilt = fmax(fabs(in->rpy[0]), fabs(in->rpy[1]));
    if (out->tilt > e->def.tilt_max) out->flags |= CDPR_EST_FLAG_TILT;
    if (in->rise) { /* the levels, for information: eq. 11 and the levels-only height of the paper kind */
        double s = 0.0, alpha = 0.0;
        for (int k = 0; k < e->n_lower; ++k) {
            int i = e->lower[k];
            alpha += in->rise[i];
            s += end[i].z - in->target.z - e->b[k].z - L[i] * sin(in->rise[i]);
        }
        out->alpha = alpha;
        out->ez_level = s / e->n_lower;
    } else {
        out->flags |= CDPR_EST_FLAG_NO_LEVELS;
    }
    double row[3];
    est_distal_height_row(in->rpy, row);
    for (int k = 0; k < e->n_upper; ++k) out->dz_b[e->upper[k]] = est_distal_height_dot(row, e->bu[k]);
    out->valid = !(out->flags & e->def.invalid_mask);
}

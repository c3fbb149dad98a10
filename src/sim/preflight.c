/* preflight.c — before any simulated time is spent: can the cables hold the platform along the whole
 * trajectory, with the rest lengths the run will command?
 *
 * At the instants k PREFLIGHT_DT of the run (at most PREFLIGHT_MAX_INSTANTS of them, further apart for a long run)
 * and at its end,
 * the platform's static equilibrium under the commanded open-loop rest lengths (the rest-length table, so
 * the chosen rest-length mode), the towers bending with the cables (eq. 7), gravity only: then each cable's
 * tension against its limits and its activation (eq. 3), the lower cables the estimator needs, the pose
 * against the ground and the anchors, and the cables' interference at the target (sagging cables: at the rest
 * pose, hanging in the plant's catenaries there, cdpr/interference.h). A finding is a warning
 * (preflight_*), counted per instant, with the first time and pose in its message.
 */
#include "sim/sim_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "cdpr/cable.h"
#include "cdpr/interference.h"
#include "cdpr/statics.h"

#define PREFLIGHT_DT 0.1
#define PREFLIGHT_MAX_INSTANTS 20000

typedef struct finder {
    cdpr_warning *out;
    int n, max;
    long dropped;
    double dt;
} finder;

static void find(finder *f, double t, const char *code, int cable, double value, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
static void find(finder *f, double t, const char *code, int cable, double value, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cdpr_warning_list_add(f->out, &f->n, f->max, &f->dropped, t, f->dt, 1, code, cable, 0, value, fmt, ap);
    va_end(ap);
}

static const char *role_name(cdpr_cable_role r)
{
    return r == CDPR_ROLE_UPPER ? "upper" : r == CDPR_ROLE_LOWER ? "lower" : "other";
}

int cdpr_sim_preflight(const cdpr_sim *s, cdpr_warning *out, int max, long *dropped)
{
    const cdpr_model *m = s->model;
    int nc = m->n_cables;
    double T = s->duration;
    /* instants k dt (the multiples of 0.1 s, fewer for a long run) and the duration */
    double dt = T / PREFLIGHT_DT > PREFLIGHT_MAX_INSTANTS ? T / PREFLIGHT_MAX_INSTANTS : PREFLIGHT_DT;
    long n_inst = (long)floor(T / dt + 1e-9);
    int end_extra = T - (double)n_inst * dt > 1e-9 * dt;
    finder f = {out, 0, max, 0, dt};
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double *l0 = calloc((size_t)(2 * nc + 1), sizeof(double)), *rate = l0 ? l0 + nc : NULL;
    cdpr_interference *itf = NULL;
    char err[128];
    if (nc <= 64) cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err); /* more: not checked */
    if (!w || !l0) {
        cdpr_plant_work_destroy(w);
        free(l0);
        cdpr_interference_destroy(itf);
        return -1;
    }
    cdpr_pose guess;
    int have_guess = 0;
    for (long k = 0; k <= n_inst + end_extra; ++k) {
        double t = k > n_inst ? T : (double)k * dt;
        cdpr_traj_sample ts;
        cdpr_trajectory_eval(s->traj, t, &ts);
        cdpr_pose target = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}}, eq;
        if (!have_guess) guess = target;
        cdpr_rest_table_eval(&s->table, t, l0, NULL);
        double res = 0.0;
        cdpr_status st = cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), guess, &eq, &res);
        double off = st == CDPR_OK ? cdpr_v3_norm(cdpr_v3_sub(eq.p, ts.p)) : (double)NAN;
        if (st != CDPR_OK && have_guess) { /* from the target itself, before giving up */
            st = cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), target, &eq, &res);
            off = st == CDPR_OK ? cdpr_v3_norm(cdpr_v3_sub(eq.p, ts.p)) : (double)NAN;
        }
        if (st != CDPR_OK || !(off <= 1.0)) {
            find(&f, t, "preflight_no_equilibrium", 0, off,
                 "at t = %.3f s the cables cannot hold the platform near its target (%.3f, %.3f, %.3f) m: no static "
                 "equilibrium within 1 m", t, ts.p.x, ts.p.y, ts.p.z);
            have_guess = 0;
            continue;
        }
        guess = eq;
        have_guess = 1;
        double y[CDPR_NY];
        cdpr_plant_state_from_pose(m, eq, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
        cdpr_plant_inputs in = {l0, rate, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), 0.0, 0.0};
        cdpr_plant_forces(m, w, &in, y);
        for (int i = 0; i < nc; ++i) {
            const cdpr_cable *c = &m->cables[i];
            double Ti = w->tension[i], lo = c->def.f_min, hi = c->def.f_max;
            int slack = cdpr_activation(c->law.act_a, c->law.act_b, w->stretch[i]) < 0.5 || (lo > 0.0 && Ti < lo);
            if (slack && c->def.role == CDPR_ROLE_LOWER)
                find(&f, t, "preflight_lower_slack", i + 1, (double)NAN,
                     "at t = %.3f s, the platform at rest at (%.3f, %.3f, %.3f) m, lower cable %d is slack (%.3g N): "
                     "the estimator needs it taut", t, eq.p.x, eq.p.y, eq.p.z, i + 1, Ti);
            else if (slack)
                find(&f, t, "preflight_cable_slack", i + 1, (double)NAN,
                     "at t = %.3f s, the platform at rest at (%.3f, %.3f, %.3f) m, %s cable %d is slack (%.3g N, "
                     "force_min %.3g N)", t, eq.p.x, eq.p.y, eq.p.z, role_name(c->def.role), i + 1, Ti, lo);
            if (hi > 0.0 && Ti > hi)
                find(&f, t, "preflight_over_max", i + 1, Ti,
                     "at t = %.3f s, the platform at rest at (%.3f, %.3f, %.3f) m, cable %d carries %.4g N, above its "
                     "force_max %.4g N", t, eq.p.x, eq.p.y, eq.p.z, i + 1, Ti, hi);
        }
        double zlow = HUGE_VAL;
        for (int i = 0; i < nc; ++i) zlow = fmin(zlow, y[2] + w->arm[i].z);
        if (nc > 0 && zlow < 0.0)
            find(&f, t, "preflight_below_ground", 0, zlow,
                 "at t = %.3f s, the platform at rest at (%.3f, %.3f, %.3f) m has an anchor below the ground "
                 "(z %.3f m)", t, eq.p.x, eq.p.y, eq.p.z, zlow);
        if (!cdpr_sim_inside_footprint(s, eq.p.x, eq.p.y))
            find(&f, t, "preflight_outside_footprint", 0, (double)NAN,
                 "at t = %.3f s the platform rests at (%.3f, %.3f, %.3f) m, outside the towers' footprint", t, eq.p.x,
                 eq.p.y, eq.p.z);
        if (nc > 0 && eq.p.z > s->anchor_top)
            find(&f, t, "preflight_above_anchors", 0, eq.p.z - s->anchor_top,
                 "at t = %.3f s the platform rests at (%.3f, %.3f, %.3f) m, above its highest anchor (%.3f m)", t,
                 eq.p.x, eq.p.y, eq.p.z, s->anchor_top);
        if (itf) {
            cdpr_interference_result ir;
            /* straight cables at the target; sagging ones as they hang at the rest (the plant's catenaries there, the
             * towers bent), the curves only known where the cables hold the platform */
            int hang = m->n_sag > 0;
            cdpr_vec3 at = hang ? eq.p : ts.p;
            const char *where = hang ? "at rest at" : "at its target";
            if (hang) {
                cdpr_cable_shape shapes[64];
                cdpr_cable_shapes_from_plant(m, w, shapes);
                cdpr_interference_eval_shapes(itf, eq, w->anchor_disp, shapes, &ir);
            } else {
                cdpr_interference_eval(itf, target, NULL, &ir);
            }
            /* contact: closer than the cables' radii (the platform: one radius), the interference module's rule */
            if (ir.pair[0] >= 0 &&
                ir.cable_cable < cdpr_interference_cable_radius(itf, ir.pair[0]) + cdpr_interference_cable_radius(itf, ir.pair[1]))
                find(&f, t, "preflight_cable_contact", 0, ir.cable_cable,
                     "at t = %.3f s, the platform %s (%.3f, %.3f, %.3f) m, cables %d and %d touch (%d "
                     "contacts%s); the model lets cables pass through each other", t, where, at.x, at.y, at.z,
                     ir.pair[0] + 1, ir.pair[1] + 1, ir.contacts, ir.chords > 0 ? ", a sagging cable taken straight" : "");
            if (ir.platform_cable >= 0 && ir.cable_platform < cdpr_interference_cable_radius(itf, ir.platform_cable))
                find(&f, t, "preflight_platform_contact", ir.platform_cable + 1, ir.cable_platform,
                     "at t = %.3f s, the platform %s (%.3f, %.3f, %.3f) m, cable %d touches or passes "
                     "through the platform (its anchors' hull)", t, where, at.x, at.y, at.z, ir.platform_cable + 1);
        }
    }
    cdpr_plant_work_destroy(w);
    free(l0);
    cdpr_interference_destroy(itf);
    if (dropped) *dropped = f.dropped;
    return f.n;
}

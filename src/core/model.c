/* model.c — robot definitions, their validation, and the immutable model built from them. */
#include "cdpr/model.h"

#include "core/issues.h"

#include <float.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

cdpr_robot_def cdpr_default_robot_def(void)
{
    cdpr_robot_def d;
    memset(&d, 0, sizeof d);
    d.platform.mass = 350.0;
    d.platform.inertia = cdpr_cylinder_inertia(350.0, 0.4, 0.5);
    d.damper = cdpr_default_damper_def();
    d.gravity = cdpr_v3(0.0, 0.0, -9.81);
    d.tower_coupling = CDPR_TOWER_RECIPROCAL;
    return d;
}

cdpr_tower_def cdpr_default_tower_def(void)
{
    cdpr_tower_def t;
    memset(&t, 0, sizeof t);
    t.height = 15.0;
    t.E = 200e9;
    t.outer_diameter = 0.6;
    t.wall = 0.012;
    return t;
}

cdpr_cable_def cdpr_default_cable_def(void)
{
    cdpr_cable_def c;
    memset(&c, 0, sizeof c);
    c.tower = -1;
    c.E = 130e9;
    c.eta = 1e8;
    c.area = CDPR_PI * 0.006 * 0.006;
    c.act_a = 5.0;
    c.act_b = 2e5;
    c.role = CDPR_ROLE_OTHER;
    c.sag = CDPR_SAG_NONE;
    c.density = 975.0;
    c.pulley.axis = cdpr_v3(0.0, 0.0, 1.0);
    return c;
}

cdpr_damper_def cdpr_default_damper_def(void)
{
    cdpr_damper_def d;
    memset(&d, 0, sizeof d);
    d.enabled = 0;
    d.inertia = 4.0;
    d.mass = 50.0;
    d.stiffness = 3.0728;
    d.damping = 0.6171;
    /* a solid 50 kg cylinder of radius 0.4 m (J_d = m r^2 / 2 = 4) and height 0.2 m */
    d.transverse_inertia = 50.0 * (3.0 * 0.16 + 0.04) / 12.0;
    return d;
}

double cdpr_tube_second_moment(double outer_diameter, double wall)
{
    double D = outer_diameter, d = outer_diameter - 2.0 * wall;
    return CDPR_PI / 64.0 * (D * D * D * D - d * d * d * d);
}

cdpr_mat3 cdpr_cylinder_inertia(double mass, double radius, double height)
{
    double t = mass * (3.0 * radius * radius + height * height) / 12.0;
    cdpr_mat3 J = {{t, 0, 0, 0, t, 0, 0, 0, 0.5 * mass * radius * radius}};
    return J;
}

cdpr_mat3 cdpr_box_inertia(double mass, double sx, double sy, double sz)
{
    cdpr_mat3 J = {{mass * (sy * sy + sz * sz) / 12.0, 0, 0, 0, mass * (sx * sx + sz * sz) / 12.0, 0, 0, 0,
                    mass * (sx * sx + sy * sy) / 12.0}};
    return J;
}

/* ---- validation ---- */


static int finite3(cdpr_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

static cdpr_vec3 proximal_of(const cdpr_robot_def *def, const cdpr_cable_def *c)
{
    if (c->tower >= 0 && c->tower < def->n_towers) {
        cdpr_vec3 b = def->towers[c->tower].base;
        return cdpr_v3(b.x, b.y, b.z + c->height);
    }
    return c->point;
}

static void validate_towers(const cdpr_robot_def *def, cdpr_issue_sink *s)
{
    char p[64];
    for (int j = 0; j < def->n_towers; ++j) {
        const cdpr_tower_def *t = &def->towers[j];
        snprintf(p, sizeof p, "towers[%d]", j + 1);
        char f[96];
        if (!finite3(t->base)) { snprintf(f, sizeof f, "%s.base", p); cdpr_issue_report(s, f, "must be finite"); }
        if (!(t->height > 0.0) || !isfinite(t->height)) {
            snprintf(f, sizeof f, "%s.height", p);
            cdpr_issue_report(s, f, "must be a positive length in m (got %g)", t->height);
        }
        if (t->rigid) continue;
        if (!(t->E > 0.0) || !isfinite(t->E)) {
            snprintf(f, sizeof f, "%s.E", p);
            cdpr_issue_report(s, f, "Young's modulus must be positive, in Pa (got %g)", t->E);
        }
        if (t->I != 0.0) {
            if (!(t->I > 0.0) || !isfinite(t->I)) {
                snprintf(f, sizeof f, "%s.I", p);
                cdpr_issue_report(s, f, "second moment of area must be positive, in m^4 (got %g)", t->I);
            }
        } else {
            if (!(t->outer_diameter > 0.0) || !isfinite(t->outer_diameter)) {
                snprintf(f, sizeof f, "%s.outer_diameter", p);
                cdpr_issue_report(s, f, "must be positive, in m (got %g)", t->outer_diameter);
            } else if (!(t->wall > 0.0) || !(2.0 * t->wall <= t->outer_diameter)) {
                snprintf(f, sizeof f, "%s.wall", p);
                cdpr_issue_report(s, f, "must be positive and at most half the outer diameter (got %g)", t->wall);
            }
        }
    }
}

/* A swivel pulley: a positive radius, a swivel axis, a winch away from the entry point; under a sagging rope (or on a
 * tower whose cables sag) a vertical axis, and on such a bending tower the winch on the axis. */
static void validate_pulley(const cdpr_robot_def *def, const cdpr_cable_def *c, int i, cdpr_issue_sink *s)
{
    const cdpr_pulley_def *p = &c->pulley;
    char f[96];
#define PF(name) (snprintf(f, sizeof f, "cables[%d].pulley.%s", i + 1, name), f)
    if (!(p->radius > 0.0) || !isfinite(p->radius))
        cdpr_issue_report(s, PF("radius"), "must be a positive length in m (got %g)", p->radius);
    if (!finite3(p->axis) || !(cdpr_v3_norm(p->axis) > 0.0))
        cdpr_issue_report(s, PF("axis"), "must be a finite, nonzero direction");
    if (!finite3(p->winch)) cdpr_issue_report(s, PF("winch"), "must be finite");
    else if (!(cdpr_v3_norm(cdpr_v3_sub(p->winch, proximal_of(def, c))) > 1e-9))
        cdpr_issue_report(s, PF("winch"), "coincides with the pulley's entry point (the cable's proximal anchor)");
    /* a sagging rope over the pulley, or a rope on a tower whose cables sag (solved as a catenary of weight 0) */
    int sag_tower = -1;
    if (c->tower >= 0 && c->tower < def->n_towers)
        for (int k = 0; k < def->n_cables && sag_tower < 0; ++k)
            if (def->cables[k].tower == c->tower && def->cables[k].sag == CDPR_SAG_IRVINE) sag_tower = k;
    if (c->sag != CDPR_SAG_IRVINE && sag_tower < 0) return;
    if (finite3(p->axis) && cdpr_v3_norm(p->axis) > 0.0 && !(p->axis.x == 0.0 && p->axis.y == 0.0)) {
        if (c->sag == CDPR_SAG_IRVINE)
            cdpr_issue_report(s, PF("axis"), "must be vertical, [0, 0, 1] or [0, 0, -1], under a sagging rope (sag irvine): "
                                             "the catenary hangs in a vertical plane, the pulley's plane only about a "
                                             "vertical axis");
        else
            cdpr_issue_report(s, PF("axis"), "must be vertical, [0, 0, 1] or [0, 0, -1]: tower %d carries sagging cable %d, "
                                             "so its ropes hang as catenaries, in the pulley's plane only about a vertical "
                                             "axis", c->tower + 1, sag_tower + 1);
    }
    if (c->tower >= 0 && c->tower < def->n_towers && !def->towers[c->tower].rigid && finite3(p->winch) && sag_tower >= 0) {
        cdpr_vec3 d = cdpr_v3_sub(p->winch, proximal_of(def, c));
        double off = sqrt(d.x * d.x + d.y * d.y);
        if (off > 1e-9)
            cdpr_issue_report(s, PF("winch"), "must lie on the swivel axis (is %g m off it): on a bending tower whose "
                                              "cables sag the tower is loaded by the catenaries' horizontal tensions "
                                              "only, so a winch segment with a horizontal pull is not modelled", off);
    }
#undef PF
}

static void validate_cable(const cdpr_robot_def *def, int i, cdpr_issue_sink *s)
{
    const cdpr_cable_def *c = &def->cables[i];
    char f[96];
#define CF(name) (snprintf(f, sizeof f, "cables[%d].%s", i + 1, name), f)
    if (c->tower >= def->n_towers || c->tower < -1) {
        cdpr_issue_report(s, CF("tower"), "no tower %d (the robot has %d)", c->tower + 1, def->n_towers);
    } else if (c->tower >= 0) {
        double H = def->towers[c->tower].height;
        if (!(c->height >= 0.0) || !(c->height <= H) || !isfinite(c->height))
            cdpr_issue_report(s, CF("height"), "must lie on the tower, between 0 and %g m (got %g)", H, c->height);
    } else if (!finite3(c->point)) {
        cdpr_issue_report(s, CF("point"), "must be finite");
    }
    if (!finite3(c->distal)) cdpr_issue_report(s, CF("distal"), "must be finite");
    if (!(c->E > 0.0) || !isfinite(c->E)) cdpr_issue_report(s, CF("E"), "Young's modulus must be positive, in Pa (got %g)", c->E);
    if (!(c->area > 0.0) || !isfinite(c->area)) cdpr_issue_report(s, CF("area"), "cross-section must be positive, in m^2 (got %g)", c->area);
    if (!(c->eta >= 0.0) || !isfinite(c->eta)) cdpr_issue_report(s, CF("eta"), "viscosity must be zero or positive, in Pa*s (got %g)", c->eta);
    if (!isfinite(c->act_a)) cdpr_issue_report(s, CF("activation_a"), "must be finite");
    if (!(c->act_b > 0.0) || !isfinite(c->act_b)) cdpr_issue_report(s, CF("activation_b"), "must be positive, in 1/m (got %g)", c->act_b);
    if (!(c->f_min >= 0.0) || !isfinite(c->f_min)) cdpr_issue_report(s, CF("force_min"), "must be zero or positive, in N (got %g)", c->f_min);
    if (!(c->f_max >= 0.0) || !isfinite(c->f_max)) cdpr_issue_report(s, CF("force_max"), "must be zero (none) or positive, in N (got %g)", c->f_max);
    else if (c->f_max > 0.0 && c->f_max <= c->f_min) cdpr_issue_report(s, CF("force_max"), "must exceed force_min (%g N)", c->f_min);
    if (c->sag != CDPR_SAG_NONE && c->sag != CDPR_SAG_IRVINE) cdpr_issue_report(s, CF("sag"), "must be none or irvine");
    if (!(c->density >= 0.0) || !isfinite(c->density))
        cdpr_issue_report(s, CF("density"), "must be zero or positive, in kg/m^3 (got %g)", c->density);
    if (c->sag == CDPR_SAG_IRVINE && (def->gravity.x != 0.0 || def->gravity.y != 0.0 || !(def->gravity.z <= 0.0)))
        cdpr_issue_report(s, CF("sag"), "irvine hangs the cable in the vertical plane: gravity must point along -z "
                                        "(got (%g, %g, %g))", def->gravity.x, def->gravity.y, def->gravity.z);
    if (c->pulley.enabled) validate_pulley(def, c, i, s);
    for (int k = 0; k < i; ++k) {
        const cdpr_cable_def *o = &def->cables[k];
        cdpr_vec3 d1 = cdpr_v3_sub(proximal_of(def, c), proximal_of(def, o));
        cdpr_vec3 d2 = cdpr_v3_sub(c->distal, o->distal);
        if (cdpr_v3_norm(d1) < 1e-9 && cdpr_v3_norm(d2) < 1e-9) {
            cdpr_issue_report(s, CF("distal"), "coincides with cable %d at both ends", k + 1);
            break;
        }
    }
#undef CF
}

/* At most CDPR_MAX_CABLES_PER_TOWER cables on a tower (the tower solve's fixed-size system), counted
 * in storage sized by the tower count; the report names the first cable over the limit. */
static void validate_cables_per_tower(const cdpr_robot_def *def, cdpr_issue_sink *s)
{
    if (def->n_towers <= 0) return;
    int *count = calloc((size_t)def->n_towers, sizeof *count);
    if (!count) {
        cdpr_issue_report(s, "towers", "out of memory while counting the cables of %d towers", def->n_towers);
        return;
    }
    for (int i = 0; i < def->n_cables; ++i) {
        int t = def->cables[i].tower;
        if (t < 0 || t >= def->n_towers || ++count[t] != CDPR_MAX_CABLES_PER_TOWER + 1) continue;
        char f[64];
        snprintf(f, sizeof f, "cables[%d].tower", i + 1);
        cdpr_issue_report(s, f, "tower %d carries more than %d cables", t + 1, CDPR_MAX_CABLES_PER_TOWER);
    }
    free(count);
}

int cdpr_robot_validate(const cdpr_robot_def *def, const char *prefix, cdpr_issue_fn fn, void *user)
{
    cdpr_issue_sink s = {fn, user, prefix, 0};
    if (def->n_cables < 1) cdpr_issue_report(&s, "cables", "a robot needs at least one cable");
    if (def->n_towers < 0) cdpr_issue_report(&s, "towers", "negative count");
    validate_towers(def, &s);
    for (int i = 0; i < def->n_cables; ++i) validate_cable(def, i, &s);
    validate_cables_per_tower(def, &s);
    const cdpr_platform_def *p = &def->platform;
    if (!(p->mass > 0.0) || !isfinite(p->mass)) cdpr_issue_report(&s, "platform.mass", "must be positive, in kg (got %g)", p->mass);
    if (!finite3(p->com)) cdpr_issue_report(&s, "platform.com", "must be finite");
    {
        const double *J = p->inertia.m;
        int ok = 1;
        for (int k = 0; k < 9; ++k) ok = ok && isfinite(J[k]);
        if (ok) ok = fabs(J[1] - J[3]) <= 1e-12 * (fabs(J[0]) + fabs(J[4])) && fabs(J[2] - J[6]) <= 1e-12 * (fabs(J[0]) + fabs(J[8])) &&
                     fabs(J[5] - J[7]) <= 1e-12 * (fabs(J[4]) + fabs(J[8]));
        /* positive definite: leading principal minors (Sylvester) */
        double m1 = J[0], m2 = J[0] * J[4] - J[1] * J[3], m3 = cdpr_m3_det(p->inertia);
        if (!ok || !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0))
            cdpr_issue_report(&s, "platform.inertia", "must be a symmetric positive-definite tensor in kg*m^2");
        else if (J[0] + J[4] < J[8] * (1 - 1e-9) || J[4] + J[8] < J[0] * (1 - 1e-9) || J[0] + J[8] < J[4] * (1 - 1e-9))
            cdpr_issue_report(&s, "platform.inertia", "violates the triangle inequality of a rigid body's principal moments");
    }
    const cdpr_damper_def *d = &def->damper;
    if (d->enabled) {
        if (!(d->inertia > 0.0) || !isfinite(d->inertia)) cdpr_issue_report(&s, "damper.inertia", "must be positive, in kg*m^2 (got %g)", d->inertia);
        if (!(d->mass >= 0.0) || !isfinite(d->mass)) cdpr_issue_report(&s, "damper.mass", "must be zero or positive, in kg (got %g)", d->mass);
        if (!(d->stiffness >= 0.0) || !isfinite(d->stiffness)) cdpr_issue_report(&s, "damper.stiffness", "must be zero or positive, in N*m/rad");
        if (!(d->damping >= 0.0) || !isfinite(d->damping)) cdpr_issue_report(&s, "damper.damping", "must be zero or positive, in N*m*s/rad");
        if (!(d->transverse_inertia >= 0.0) || !isfinite(d->transverse_inertia))
            cdpr_issue_report(&s, "damper.transverse_inertia", "must be zero or positive, in kg*m^2");
    }
    if (def->tower_coupling != CDPR_TOWER_PAPER && def->tower_coupling != CDPR_TOWER_PROJECTED &&
        def->tower_coupling != CDPR_TOWER_RECIPROCAL)
        cdpr_issue_report(&s, "tower_coupling", "must be paper, projected or reciprocal (got %d)", (int)def->tower_coupling);
    if (!finite3(def->gravity)) cdpr_issue_report(&s, "gravity", "must be finite");
    if (!(def->damping_linear >= 0.0) || !isfinite(def->damping_linear)) cdpr_issue_report(&s, "damping.linear", "must be zero or positive, in N*s/m");
    if (!(def->damping_angular >= 0.0) || !isfinite(def->damping_angular)) cdpr_issue_report(&s, "damping.angular", "must be zero or positive, in N*m*s/rad");
    return s.count;
}

/* ---- building the model ---- */

/* Eq. 7 generalised: deflection at height z per unit horizontal load at height a of a Bernoulli
 * cantilever clamped at 0 (z = a = L gives eq. 7's L^3 / (3 E I)). */
double cdpr_cantilever_influence(double EI, double z, double a)
{
    if (z <= a) return z * z * (3.0 * a - z) / (6.0 * EI);
    return a * a * (3.0 * z - a) / (6.0 * EI);
}


/* The swivel frame of a pulley cable: the unit axis, and the reference direction of zero swivel (world x, or y when
 * the axis is nearly along x, made normal to the axis). */
static void pulley_frame(cdpr_cable *c)
{
    cdpr_vec3 a = cdpr_v3_scale(c->def.pulley.axis, 1.0 / cdpr_v3_norm(c->def.pulley.axis));
    cdpr_vec3 x = fabs(a.x) < 0.9 ? cdpr_v3(1.0, 0.0, 0.0) : cdpr_v3(0.0, 1.0, 0.0);
    x = cdpr_v3_axpy(x, -cdpr_v3_dot(x, a), a);
    c->has_pulley = 1;
    c->swivel_axis = a;
    c->swivel_ref = cdpr_v3_scale(x, 1.0 / cdpr_v3_norm(x));
}

cdpr_status cdpr_model_create(const cdpr_robot_def *def, cdpr_model **out, char *err, size_t err_size)
{
    *out = NULL;
    cdpr_issue_first fi = {err, err_size, 0};
    if (cdpr_robot_validate(def, "robot", cdpr_issue_keep_first, &fi) > 0) return CDPR_ERR_INPUT;
    cdpr_model *m = calloc(1, sizeof *m);
    if (!m) return CDPR_ERR_NOMEM;
    m->n_towers = def->n_towers;
    m->n_cables = def->n_cables;
    m->towers = calloc((size_t)(def->n_towers > 0 ? def->n_towers : 1), sizeof *m->towers);
    m->cables = calloc((size_t)def->n_cables, sizeof *m->cables);
    if (!m->towers || !m->cables) {
        cdpr_model_destroy(m);
        return CDPR_ERR_NOMEM;
    }
    for (int j = 0; j < def->n_towers; ++j) {
        cdpr_tower *t = &m->towers[j];
        t->def = def->towers[j];
        double I = t->def.I != 0.0 ? t->def.I : cdpr_tube_second_moment(t->def.outer_diameter, t->def.wall);
        t->EI = t->def.rigid ? (double)INFINITY : t->def.E * I;
    }
    for (int i = 0; i < def->n_cables; ++i) {
        cdpr_cable *c = &m->cables[i];
        c->def = def->cables[i];
        c->law.ES = c->def.E * c->def.area;
        c->law.etaS = c->def.eta * c->def.area;
        c->law.act_a = c->def.act_a;
        c->law.act_b = c->def.act_b;
        c->proximal = proximal_of(def, &c->def);
        c->distal_c = cdpr_v3_sub(c->def.distal, def->platform.com);
        c->weight = c->def.sag == CDPR_SAG_IRVINE ? c->def.density * c->def.area * (0.0 - def->gravity.z) : 0.0;
        m->n_sag += c->def.sag == CDPR_SAG_IRVINE;
        if (c->def.pulley.enabled) pulley_frame(c);
        m->n_pulleys += c->has_pulley;
        if (c->def.tower >= 0) { /* validated: at most CDPR_MAX_CABLES_PER_TOWER per tower */
            cdpr_tower *t = &m->towers[c->def.tower];
            if (t->n_cables >= CDPR_MAX_CABLES_PER_TOWER) {
                cdpr_model_destroy(m);
                return CDPR_ERR_INPUT;
            }
            t->cables[t->n_cables++] = i;
            t->has_sag = t->has_sag || c->def.sag == CDPR_SAG_IRVINE;
            t->has_pulley = t->has_pulley || c->has_pulley;
        }
    }
    for (int j = 0; j < def->n_towers; ++j) {
        cdpr_tower *t = &m->towers[j];
        if (!isfinite(t->EI)) continue;
        for (int a = 0; a < t->n_cables; ++a) {
            double za = m->cables[t->cables[a]].def.height;
            t->tip_influence[a] = cdpr_cantilever_influence(t->EI, t->def.height, za);
            for (int b = 0; b < t->n_cables; ++b)
                t->influence[a * CDPR_MAX_CABLES_PER_TOWER + b] =
                    cdpr_cantilever_influence(t->EI, za, m->cables[t->cables[b]].def.height);
        }
    }
    m->platform = def->platform;
    m->damper = def->damper;
    m->mass = def->platform.mass;
    m->inertia = def->platform.inertia;
    if (def->damper.enabled) {
        m->mass += def->damper.mass;
        m->inertia.m[0] += def->damper.transverse_inertia;
        m->inertia.m[4] += def->damper.transverse_inertia;
    }
    m->inertia_inv = cdpr_m3_inverse(m->inertia);
    m->gravity = def->gravity;
    m->damping_linear = def->damping_linear;
    m->damping_angular = def->damping_angular;
    m->tower_coupling = def->tower_coupling;
    *out = m;
    return CDPR_OK;
}

void cdpr_model_destroy(cdpr_model *model)
{
    if (!model) return;
    free(model->towers);
    free(model->cables);
    free(model);
}

int cdpr_model_count_role(const cdpr_model *model, cdpr_cable_role role)
{
    int n = 0;
    for (int i = 0; i < model->n_cables; ++i) n += model->cables[i].def.role == role;
    return n;
}

/* scenario_setup.c — from a loaded scenario to its model, trajectory and simulation (cdpr_scenario_setup).
 *
 * The loader has checked every value on its own; what is checked here needs the built model and
 * trajectory: geometry at the start (towers on one spot, cables of zero length), the time scales the
 * values make (a stiffness or a damping no integrator can follow), the initial state, the length of
 * the run against the limits of the tables derived from it (wind record), and the settings of the
 * closed loop against the robot. Each check reports at the key it concerns, through the scenario's
 * source marks, and all of them run before the simulation is built, so that independent problems are
 * reported together and nothing slow starts on a scenario that is refused.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/issues.h"
#include "cdpr/control.h"
#include "cdpr/estimator.h"
#include "cdpr/kinematics.h"
#include "io/schema.h"

/** The fastest time scale a scenario may have (s): periods and damping times below it cannot be followed
 *  by any integrator over a run (the paper's robot: 6 ms; a 0.1 kg lab robot on steel wires: 0.1 ms). */
#define SETUP_MIN_TIME_SCALE 1e-6
/** The largest initial stretch of a cable (strain): beyond it a rope has long broken and eq. 3-4 do not hold. */
#define SETUP_MAX_INITIAL_STRAIN 1.0
/** The largest initial speed (m/s) and rate (rad/s) of the platform. */
#define SETUP_MAX_INITIAL_SPEED 100.0

typedef struct setup {
    const cdpr_scenario *sc;
    cdpr_diag_fn diag;
    void *user;
    int count;
    char (*seen)[IO_PATH_MAX]; /* keys already reported, with a hash of the message: no problem twice */
    int n_seen, cap_seen;
} setup;

static void emit(setup *s, const char *path, const char *message)
{
    char q[IO_PATH_MAX], p[IO_PATH_MAX];
    snprintf(q, sizeof q, "%s", path);
    /* the struct path of a section that lands elsewhere ("robot.damper.mass" is the key "damper.mass") */
    if (strncmp(q, "robot.damper.", 13) == 0) snprintf(q, sizeof q, "damper.%s", path + 13);
    else if (strcmp(q, "robot.damper") == 0) snprintf(q, sizeof q, "damper");
    else if (strncmp(q, "trajectory.rpy", 14) == 0) snprintf(q, sizeof q, "trajectory.orientation%s", path + 14);
    io_marks_user_path(s->sc->marks, q, p);
    /* the same problem at the same key (every cable that inherits a default) is said once */
    unsigned long h = 5381;
    for (const char *c = message; *c; ++c) h = h * 33u + (unsigned char)*c;
    char key[IO_PATH_MAX];
    snprintf(key, sizeof key, "%.200s#%lx", p, h);
    for (int i = 0; i < s->n_seen; ++i)
        if (strcmp(s->seen[i], key) == 0) return;
    if (s->n_seen == s->cap_seen) {
        int cap = s->cap_seen ? 2 * s->cap_seen : 16;
        void *grown = realloc(s->seen, (size_t)cap * sizeof *s->seen);
        if (grown) {
            s->seen = grown;
            s->cap_seen = cap;
        }
    }
    if (s->n_seen < s->cap_seen) snprintf(s->seen[s->n_seen++], IO_PATH_MAX, "%s", key);
    const char *file = NULL;
    int line = 0, col = 0;
    cdpr_scenario_locate_in(s->sc, q, &file, &line, &col);
    s->count++;
    if (s->diag) s->diag(s->user, file ? file : "", line, col, p, message);
}

static void report(setup *s, const char *path, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void report(setup *s, const char *path, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    cdpr_format_message_v(msg, sizeof msg, fmt, ap);
    va_end(ap);
    emit(s, path, msg);
}

/* The issue callback of the library's validators: (path, message). */
static void on_issue(void *user, const char *path, const char *message) { emit(user, path, message); }

/* A module's create error "field: message" under section. */
static void module_error(setup *s, const char *section, const char *err)
{
    const char *colon = strstr(err, ": ");
    char path[IO_PATH_MAX];
    if (colon && colon - err < 96) {
        snprintf(path, sizeof path, "%.*s", (int)(colon - err), err);
        if (strncmp(path, section, strlen(section)) != 0) snprintf(path, sizeof path, "%s.%.*s", section, (int)(colon - err), err);
        emit(s, path, colon + 2);
    } else {
        emit(s, section, err);
    }
}

/* The key that holds cable i's proximal anchor. */
static void anchor_key(const cdpr_cable_def *c, int i, char *out, size_t size)
{
    snprintf(out, size, "robot.cables[%d].%s", i + 1, c->tower >= 0 ? "height" : "point");
}

/* ---- geometry at the start ---- */

static cdpr_pose start_pose(const cdpr_scenario *sc, const cdpr_trajectory *traj)
{
    if (sc->simulation.initial_state_given) {
        const double *p = sc->simulation.initial_pose;
        cdpr_pose pose = {cdpr_v3(p[0], p[1], p[2]), {p[3], p[4], p[5]}};
        return pose;
    }
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(traj, 0.0, &ts);
    cdpr_pose pose = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    return pose;
}

static void check_towers(setup *s, const cdpr_model *m)
{
    for (int j = 1; j < m->n_towers; ++j)
        for (int k = 0; k < j; ++k) {
            cdpr_vec3 d = cdpr_v3_sub(m->towers[j].def.base, m->towers[k].def.base);
            if (hypot(d.x, d.y) > 1e-6) continue;
            char p[IO_PATH_MAX];
            snprintf(p, sizeof p, "robot.towers[%d].base", j + 1);
            report(s, p, "stands where tower %d stands (%.3f, %.3f): two towers cannot share a base", k + 1,
                   m->towers[k].def.base.x, m->towers[k].def.base.y);
            break;
        }
    if (m->n_towers < 3) return;
    /* three or more towers span the footprint of the trajectory check: it needs an area */
    double area2 = 0.0, span = 0.0;
    cdpr_vec3 o = m->towers[0].def.base;
    for (int j = 1; j < m->n_towers; ++j) {
        cdpr_vec3 a = cdpr_v3_sub(m->towers[j].def.base, o);
        span = fmax(span, hypot(a.x, a.y));
        for (int k = j + 1; k < m->n_towers; ++k) {
            cdpr_vec3 b = cdpr_v3_sub(m->towers[k].def.base, o);
            area2 = fmax(area2, fabs(a.x * b.y - a.y * b.x));
        }
    }
    if (span > 1e-6 && !(area2 > 1e-9 * span * span)) {
        char p[IO_PATH_MAX];
        snprintf(p, sizeof p, "robot.towers[%d].base", m->n_towers);
        report(s, p, "the %d tower bases lie on one line: the towers' footprint, which every target must lie in, "
                     "has no area", m->n_towers);
    }
}

/* A rope over a pulley needs its platform anchor outside the pulley's circle and off its swivel axis: checked at the
 * start (docs/model.md, "Pulleys"). Returns 1 if not. */
static int check_pulley(setup *s, const cdpr_model *m, cdpr_pose pose, int i)
{
    const cdpr_cable *c = &m->cables[i];
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_vec3 P = cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, c->def.distal));
    cdpr_pulley_run run = cdpr_pulley_geometry(c, c->proximal, P);
    if (isfinite(run.length) && isfinite(run.unit.x + run.unit.y + run.unit.z)) return 0;
    char p[IO_PATH_MAX];
    snprintf(p, sizeof p, "robot.cables[%d].pulley", i + 1);
    report(s, p, "at the start the platform's anchor (%.3f, %.3f, %.3f) m lies on the pulley's swivel axis or inside "
                 "its circle: the rope cannot leave the pulley toward it", P.x, P.y, P.z);
    return 1;
}

static void check_cable_lengths(setup *s, const cdpr_model *m, cdpr_pose pose, const double *len)
{
    for (int i = 0; i < m->n_cables; ++i) {
        if (m->cables[i].has_pulley && check_pulley(s, m, pose, i)) continue;
        if (len[i] > 1e-6) continue;
        const cdpr_cable *c = &m->cables[i];
        char p[IO_PATH_MAX];
        anchor_key(&c->def, i, p, sizeof p);
        report(s, p, "cable %d has no length at the start: its proximal anchor (%.3f, %.3f, %.3f) m is where its distal "
                     "anchor is with the platform at (%.3f, %.3f, %.3f) m, so it has no direction to pull in",
               i + 1, c->proximal.x, c->proximal.y, c->proximal.z, pose.p.x, pose.p.y, pose.p.z);
    }
}

/* ---- time scales ---- */

/* How many decades v lies outside [lo, hi] (0 inside): which of the values behind a time scale is implausible. */
static double decades_out(double v, double lo, double hi)
{
    v = fabs(v);
    if (v < lo) return v > 0.0 ? log10(lo / v) : 400.0;
    if (v > hi) return log10(v / hi);
    return 0.0;
}

/* "what (a U on b V) has" with the numbers only when both are finite (a message never shows inf or nan). */
static void describe(char *out, size_t size, const char *what, double a, const char *ua, double b, const char *ub,
                     const char *has)
{
    if (isfinite(a) && isfinite(b)) snprintf(out, size, "%s (%.3g %s on %.3g %s) %s", what, a, ua, b, ub, has);
    else snprintf(out, size, "%s (numbers beyond the range of doubles) %s", what, has);
}

typedef struct blame {
    char path[IO_PATH_MAX];
    double score;
} blame;

/* Keeps the candidate key whose value lies furthest outside its plausible range (the first on a tie). */
static void consider(blame *b, const char *path, double v, double lo, double hi)
{
    double sc = decades_out(v, lo, hi);
    if (b->path[0] && !(sc > b->score)) return;
    snprintf(b->path, sizeof b->path, "%s", path);
    b->score = sc;
}

static int argmax(const double *v, int n)
{
    int best = 0;
    for (int i = 1; i < n; ++i)
        if (v[i] > v[best]) best = i;
    return best;
}

/* Plausible ranges of the values behind the time scales: not limits, only to name the likely culprit. */
#define RANGE_E 1e8, 1e12        /* Pa: polymer ropes to steel and carbon fibre */
#define RANGE_AREA 1e-8, 1e-2    /* m^2: 0.1 mm to 0.1 m thick */
#define RANGE_ETA 1e3, 1e11      /* Pa s */
#define RANGE_MASS 1e-2, 1e6     /* kg */
#define RANGE_INERTIA 1e-6, 1e7  /* kg m^2 */

static void blame_cable(blame *b, const cdpr_model *m, int i, const char *modulus)
{
    char p[IO_PATH_MAX];
    const cdpr_cable_def *c = &m->cables[i].def;
    snprintf(p, sizeof p, "robot.cables[%d].%s", i + 1, modulus);
    if (strcmp(modulus, "E") == 0) consider(b, p, c->E, RANGE_E);
    else consider(b, p, c->eta, RANGE_ETA);
    snprintf(p, sizeof p, "robot.cables[%d].area", i + 1);
    consider(b, p, c->area, RANGE_AREA);
}

static void check_time_scales(setup *s, const cdpr_model *m, cdpr_pose pose, const double *len)
{
    int n = m->n_cables;
    double *k = calloc((size_t)(4 * n), sizeof *k);
    if (!k) return;
    double *c = k + n, *kr = k + 2 * n, *cr = k + 3 * n;
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    double K = 0, C = 0, KR = 0, CR = 0;
    for (int i = 0; i < n; ++i) {
        const cdpr_cable *cb = &m->cables[i];
        if (!(len[i] > 1e-6)) continue; /* a cable of no length is reported as such */
        double L = len[i];
        cdpr_vec3 r = cdpr_m3_mul_v(R, cb->distal_c);
        double r2 = cdpr_v3_dot(r, r);
        k[i] = cb->def.E * cb->def.area / L;   /* axial stiffness (eq. 4), N/m */
        c[i] = cb->def.eta * cb->def.area / L; /* axial damping (eq. 4), N s/m */
        kr[i] = k[i] * r2;
        cr[i] = c[i] * r2;
        K += k[i], C += c[i], KR += kr[i], CR += cr[i];
    }
    const cdpr_mat3 *Ji = &m->inertia_inv;
    double inv_J = Ji->m[0] + Ji->m[4] + Ji->m[8]; /* >= the largest eigenvalue of J^-1 */
    double J = 1.0 / inv_J, mass = m->mass;
    char done[8][IO_PATH_MAX]; /* one time scale per key: the first (fastest kind) says enough */
    int n_done = 0;
    /* each time scale: its rate (1/s) and what it is; the upper bounds on the rates make the check strict by
     * at most a factor 3 */
    for (int q = 0; q < 8; ++q) {
        blame b = {"", 0.0};
        double rate = 0.0;
        char what[200] = "";
        switch (q) {
        case 0: /* translation: omega^2 <= sum k / m */
            rate = sqrt(K / mass);
            blame_cable(&b, m, argmax(k, n), "E");
            consider(&b, "robot.platform.mass", mass, RANGE_MASS);
            describe(what, sizeof what, "the platform's vibration on its cables", K, "N/m", mass, "kg", "has a period / 2 pi of");
            break;
        case 1: /* rotation: omega^2 <= sum k r^2 trace(J^-1) */
            rate = sqrt(KR * inv_J);
            blame_cable(&b, m, argmax(kr, n), "E");
            consider(&b, "robot.platform.inertia", J, RANGE_INERTIA);
            describe(what, sizeof what, "the platform's rocking on its cables", KR, "N m/rad", J, "kg m^2", "has a period / 2 pi of");
            break;
        case 2: /* the cables' viscosity (eq. 4): m / sum c */
            rate = C / mass;
            blame_cable(&b, m, argmax(c, n), "eta");
            consider(&b, "robot.platform.mass", mass, RANGE_MASS);
            describe(what, sizeof what, "the cables' viscous damping", C, "N s/m", mass, "kg", "has a time constant of");
            break;
        case 3:
            rate = CR * inv_J;
            blame_cable(&b, m, argmax(cr, n), "eta");
            consider(&b, "robot.platform.inertia", J, RANGE_INERTIA);
            describe(what, sizeof what, "the cables' viscous damping of the rotation", CR, "N m s/rad", J, "kg m^2", "has a time constant of");
            break;
        case 4: /* the media damping (eq. 5) */
            rate = m->damping_linear / mass;
            consider(&b, "robot.damping.linear", m->damping_linear, 0.0, 1e6);
            consider(&b, "robot.platform.mass", mass, RANGE_MASS);
            describe(what, sizeof what, "the media damping", m->damping_linear, "N s/m", mass, "kg", "has a time constant of");
            break;
        case 5:
            rate = m->damping_angular * inv_J;
            consider(&b, "robot.damping.angular", m->damping_angular, 0.0, 1e6);
            consider(&b, "robot.platform.inertia", J, RANGE_INERTIA);
            describe(what, sizeof what, "the media damping of the rotation", m->damping_angular, "N m s/rad", J, "kg m^2", "has a time constant of");
            break;
        case 6: /* the damper (eq. 18): the spring and the damping of the relative rotation */
        case 7:
            if (!m->damper.enabled || !(m->damper.inertia > 0.0)) continue;
            {
                double inv = 1.0 / m->damper.inertia + inv_J;
                consider(&b, q == 6 ? "damper.stiffness" : "damper.damping", q == 6 ? m->damper.stiffness : m->damper.damping,
                         0.0, q == 6 ? 1e7 : 1e6);
                consider(&b, "damper.inertia", m->damper.inertia, RANGE_INERTIA);
                rate = q == 6 ? sqrt(m->damper.stiffness * inv) : m->damper.damping * inv;
                if (q == 6) describe(what, sizeof what, "the damper's vibration", m->damper.stiffness, "N m/rad", 1.0 / inv, "kg m^2", "has a period / 2 pi of");
                else describe(what, sizeof what, "the damper's damping", m->damper.damping, "N m s/rad", 1.0 / inv, "kg m^2", "has a time constant of");
            }
            break;
        }
        double tau = 1.0 / rate;
        if (!(rate > 0.0) || tau >= SETUP_MIN_TIME_SCALE) continue;
        int again = 0;
        for (int d = 0; d < n_done; ++d) again |= strcmp(done[d], b.path) == 0;
        if (again) continue;
        snprintf(done[n_done++], IO_PATH_MAX, "%s", b.path);
        char t[64];
        if (tau > 0.0 && isfinite(tau)) snprintf(t, sizeof t, "%.3g s", tau);
        else snprintf(t, sizeof t, "less than 1e-300 s");
        report(s, b.path, "%s %s, faster than %g s, which no integrator can follow over a run (the paper's robot: 6 ms); "
                          "a value here is likely far off", what, t, SETUP_MIN_TIME_SCALE);
    }
    free(k);
}

/* ---- the initial state ---- */

static void check_initial_state(setup *s, const cdpr_model *m, const cdpr_trajectory *traj, const double *len)
{
    const cdpr_sim_def *d = &s->sc->simulation;
    if (!d->initial_state_given) return;
    int far = 0;
    for (int k = 0; k < 3; ++k)
        if (!(fabs(d->initial_pose[k]) <= CDPR_SCENARIO_MAX_LENGTH)) {
            char p[IO_PATH_MAX];
            snprintf(p, sizeof p, "simulation.initial_state.pose[%d]", k + 1);
            report(s, p, "%g m is out of range: coordinates are at most %g m in magnitude", d->initial_pose[k],
                   CDPR_SCENARIO_MAX_LENGTH);
            far = 1;
        }
    for (int k = 0; k < 6; ++k)
        if (!(fabs(d->initial_twist[k]) <= SETUP_MAX_INITIAL_SPEED)) {
            char p[IO_PATH_MAX];
            snprintf(p, sizeof p, "simulation.initial_state.twist[%d]", k + 1);
            report(s, p, "%g %s is out of range: the platform starts at most %g %s fast", d->initial_twist[k],
                   k < 3 ? "m/s" : "rad/s", SETUP_MAX_INITIAL_SPEED, k < 3 ? "m/s" : "rad/s");
        }
    /* the rest lengths in force at t = 0 against the lengths at the given pose */
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(traj, 0.0, &ts);
    cdpr_pose target = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    int n = m->n_cables;
    double *l0 = malloc(sizeof(double) * (size_t)n);
    if (!l0) return;
    if (!far && cdpr_rest_lengths_for_pose(m, d, target, l0) == 0) {
        int worst = -1;
        double strain = 0.0;
        for (int i = 0; i < n; ++i) {
            double e = l0[i] > 0.0 ? (len[i] - l0[i]) / l0[i] : 0.0;
            if (e > strain) strain = e, worst = i;
        }
        if (worst >= 0 && !(strain <= SETUP_MAX_INITIAL_STRAIN))
            report(s, "simulation.initial_state.pose",
                   "at this pose cable %d would be %.3g m long on a rest length of %.3g m (stretched %.3g times): a rope "
                   "breaks at a few per cent, and the cable law (eq. 3-4) holds only far below; start nearer the "
                   "target (%.3f, %.3f, %.3f) m", worst + 1, len[worst], l0[worst], strain, ts.p.x, ts.p.y, ts.p.z);
    }
    free(l0);
}

/* ---- the length of the run ---- */

static double run_duration(const cdpr_scenario *sc, const cdpr_trajectory *traj)
{
    return sc->simulation.duration > 0.0 ? sc->simulation.duration : cdpr_trajectory_duration(traj);
}

/* The key that sets the run's length: simulation.duration, or the part of the trajectory that dominates. */
static const char *duration_key(const cdpr_scenario *sc, const cdpr_trajectory *traj)
{
    if (sc->simulation.duration > 0.0) return "simulation.duration";
    double T = cdpr_trajectory_duration(traj), hs = sc->trajectory.hold_start, he = sc->trajectory.hold_end;
    if (hs > 0.5 * T) return "trajectory.hold_start";
    if (he > 0.5 * T) return "trajectory.hold_end";
    /* the motion takes about length / max_speed + max_speed / max_accel */
    double v = sc->trajectory.max_speed, a = sc->trajectory.max_accel, L = cdpr_trajectory_length(traj);
    return v / a > L / v ? "trajectory.max_accel" : "trajectory.max_speed";
}

/* A time for a message: a number, or "more than 1e308 s" when it overflowed. */
static void time_text(double t, char *out, size_t size)
{
    if (isfinite(t)) snprintf(out, size, "%.7g s", t);
    else snprintf(out, size, "more than 1e308 s");
}

static int check_run_length(setup *s, const cdpr_trajectory *traj)
{
    const cdpr_scenario *sc = s->sc;
    double T = run_duration(sc, traj);
    if (!(T <= CDPR_SCENARIO_MAX_TIME)) {
        char t[48];
        time_text(T, t, sizeof t);
        report(s, duration_key(sc, traj),
               "the run would last %s (the trajectory along %.4g m of path at max_speed %g m/s, max_accel %g m/s^2, with "
               "its holds): a run lasts at most %g s; set simulation.duration or shorten the trajectory", t,
               cdpr_trajectory_length(traj), sc->trajectory.max_speed, sc->trajectory.max_accel, CDPR_SCENARIO_MAX_TIME);
        return 1;
    }
    return 0; /* the wind covers any length of run: beyond one table it is streamed (cdpr/wind.h) */
}

/* ---- the closed loop ---- */

/* The closed loop's needs (the estimator of III.C and the lifting of III.D), all reported at once. */
static void check_closed_loop(setup *s, const cdpr_model *m)
{
    const cdpr_scenario *sc = s->sc;
    if (!sc->control.enabled) return;
    int lower = cdpr_model_count_role(m, CDPR_ROLE_LOWER), upper = cdpr_model_count_role(m, CDPR_ROLE_UPPER);
    if (m->n_cables > CDPR_SENSORS_MAX_CABLES)
        report(s, "control.enabled", "closed loop works with at most %d cables; the robot has %d", CDPR_SENSORS_MAX_CABLES,
               m->n_cables);
    if (lower < 3)
        report(s, "control.enabled", "closed loop estimates the error from the lower cables (III.C): it needs at least 3 "
                                     "cables with role lower; the robot has %d", lower);
    if (upper < 1)
        report(s, "control.enabled", "closed loop lifts the upper cables (III.D): it needs at least 1 cable with role "
                                     "upper; the robot has none");
    if (lower < 3 || upper < 1 || m->n_cables > CDPR_SENSORS_MAX_CABLES) return;
    char err[256] = "";
    cdpr_estimator est;
    cdpr_estimator_def ed = sc->control.estimator;
    ed.model = m;
    if (cdpr_estimator_init(&est, &ed, err, sizeof err) != CDPR_OK) module_error(s, "control", err) /* its messages name estimator.<field> */;
}

/* ---- the robot as built ---- */

/* The plant's model: the file's robot changed by model_error (cdpr_model_error_apply). */
static cdpr_status true_model(setup *s, cdpr_model **out)
{
    const cdpr_robot_def *def = &s->sc->robot;
    cdpr_tower_def *towers = calloc((size_t)def->n_towers + 1, sizeof *towers);
    cdpr_cable_def *cables = calloc((size_t)def->n_cables + 1, sizeof *cables);
    char err[512] = "";
    cdpr_status st = CDPR_ERR_NOMEM;
    cdpr_robot_def built;
    if (towers && cables) {
        st = cdpr_model_error_apply(def, &s->sc->model_error, &built, towers, cables, err, sizeof err);
        if (st != CDPR_OK) module_error(s, "model_error", err);
    }
    if (st == CDPR_OK) {
        st = cdpr_model_create(&built, out, err, sizeof err);
        if (st != CDPR_OK) report(s, "model_error", "the robot as built is not a valid robot: %s", err);
    }
    free(towers);
    free(cables);
    return st;
}

/* ---- the whole set-up ---- */

static cdpr_status scenario_setup(const cdpr_scenario *sc, int with_sim, int n_blocks, const cdpr_block *blocks,
                                  int *blocks_taken, cdpr_scenario_world *out, cdpr_diag_fn diag, void *user);

cdpr_status cdpr_scenario_setup(const cdpr_scenario *sc, int with_sim, cdpr_scenario_world *out, cdpr_diag_fn diag,
                                void *user)
{
    return cdpr_scenario_setup_with(sc, with_sim, 0, NULL, out, diag, user);
}

/* The caller's blocks when no simulation took them. */
static void destroy_blocks(int n, const cdpr_block *blocks)
{
    for (int k = 0; k < n; ++k)
        if (blocks[k].ops && blocks[k].ops->destroy && blocks[k].self) blocks[k].ops->destroy(blocks[k].self);
}

cdpr_status cdpr_scenario_setup_with(const cdpr_scenario *sc, int with_sim, int n_blocks, const cdpr_block *blocks,
                                     cdpr_scenario_world *out, cdpr_diag_fn diag, void *user)
{
    int blocks_taken = 0;
    cdpr_status st = scenario_setup(sc, with_sim, n_blocks, blocks, &blocks_taken, out, diag, user);
    if (!blocks_taken) destroy_blocks(n_blocks, blocks);
    return st;
}

static cdpr_status scenario_setup(const cdpr_scenario *sc, int with_sim, int n_blocks, const cdpr_block *blocks,
                                  int *blocks_taken, cdpr_scenario_world *out, cdpr_diag_fn diag, void *user)
{
    memset(out, 0, sizeof *out);
    setup s = {sc, diag, user, 0, NULL, 0, 0};
    char err[512] = "";
    cdpr_status st = cdpr_model_create(&sc->robot, &out->model, err, sizeof err);
    if (st != CDPR_OK) {
        module_error(&s, "robot", err);
        free(s.seen);
        return st;
    }
    if (!cdpr_model_error_is_zero(&sc->model_error)) { /* the file's robot is the nominal one; the plant's is built */
        out->nominal = out->model;
        out->model = NULL;
        st = true_model(&s, &out->model);
        if (st != CDPR_OK) {
            cdpr_scenario_world_free(out);
            free(s.seen);
            return st;
        }
    }
    st = cdpr_trajectory_create(&sc->trajectory, &out->traj, err, sizeof err);
    if (st != CDPR_OK) {
        module_error(&s, "trajectory", err);
        cdpr_scenario_world_free(out);
        free(s.seen);
        return st;
    }
    if (with_sim) {
        const cdpr_model *m = out->model;
        cdpr_pose pose = start_pose(sc, out->traj);
        double *len = malloc(sizeof(double) * (size_t)m->n_cables);
        if (!len) {
            cdpr_scenario_world_free(out);
            free(s.seen);
            return CDPR_ERR_NOMEM;
        }
        cdpr_cable_vectors(m, pose, NULL, len);
        check_towers(&s, m);
        check_cable_lengths(&s, m, pose, len);
        int degenerate = s.count; /* cables without a direction: the statics would divide by zero */
        check_time_scales(&s, m, pose, len);
        check_initial_state(&s, m, out->traj, len);
        int too_long = check_run_length(&s, out->traj);
        int before_loop = s.count;
        check_closed_loop(&s, out->nominal ? out->nominal : m);
        int no_loop = s.count > before_loop;
        free(len);
        /* The simulation's own set-up (the rest-length table along the trajectory, the wind record, the start)
         * finds the rest: run it too, so that independent problems come together, unless the geometry is
         * degenerate or the run too long for its tables (it would only repeat those); a closed loop the robot cannot
 * run is left out of it. A key reported above is
         * not reported again. */
        if (!degenerate && !too_long) {
            cdpr_sim_modules mods = cdpr_scenario_modules(sc);
            mods.nominal = out->nominal;
            if (no_loop) mods.control_enabled = 0, mods.no_observer = 1; /* the rest is checked in open loop */
            mods.n_blocks = n_blocks;
            mods.blocks = blocks;
            *blocks_taken = 1;
            int before = s.count;
            st = cdpr_sim_create_with(m, out->traj, &sc->simulation, &sc->output, &mods, &out->sim, on_issue, &s);
            if (st != CDPR_OK && s.count == before && before == 0)
                report(&s, "simulation", "the simulation could not be set up: %s", cdpr_status_string(st));
        }
    }
    free(s.seen);
    if (s.count > 0) {
        cdpr_scenario_world_free(out);
        return st != CDPR_OK && st != CDPR_ERR_INPUT ? st : CDPR_ERR_INPUT;
    }
    return CDPR_OK;
}

void cdpr_scenario_world_free(cdpr_scenario_world *w)
{
    if (!w) return;
    cdpr_sim_destroy(w->sim);
    cdpr_trajectory_destroy(w->traj);
    cdpr_model_destroy(w->model);
    cdpr_model_destroy(w->nominal);
    memset(w, 0, sizeof *w);
}

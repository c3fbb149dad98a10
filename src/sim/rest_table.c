/* rest_table.c — commanded rest lengths along the trajectory (inverse kinematics, two modes). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/statics.h"
#include "sim/sim_internal.h"

/** Most entries (nodes times cables) of the rest-length table: 10 million. Set-up computes every node once (a
 *  tension distribution, ~8 us; three for a table kept whole), so this bounds the set-up time (~10 s for 8
 *  cables), not the memory: past CDPR_REST_TABLE_WINDOW nodes only a window is kept. */
#define CDPR_REST_TABLE_MAX_ENTRIES 10000000L

/* The mutable part of a table: the nodes held (all, or a window of CDPR_REST_TABLE_WINDOW) and, for a window,
 * what computing a node needs, with its scratch. */
struct rest_window {
    long first, cap;   /* nodes first .. first + cap - 1 are held (first = -1: none yet) */
    double *l0, *rate; /* cap * n_cables each, node-major */
    const cdpr_model *model;
    const cdpr_trajectory *traj;
    const cdpr_sim_def *def;
    cdpr_tension_solver *solver; /* the pre-tension distribution, prepared (NULL: rigid mode without sag, or too
                                    many cables) */
    double *scratch;             /* 3 n doubles (T, l0(t + h), l0(t - h)) */
    /* the last evaluation, 2 n doubles (rest lengths, then rates) at last_t (NAN: none): a step's stages come
     * back to the same instants (RK4's two midpoints, its end and the next step's start) */
    double last_t, *last;
};

/* The pre-tensions by role: T_ref of the distribution. */
static void pretensions(const cdpr_model *m, const cdpr_sim_def *def, double *tref)
{
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_cable_role r = m->cables[i].def.role;
        tref[i] = r == CDPR_ROLE_UPPER ? def->pretension_upper : (r == CDPR_ROLE_LOWER ? def->pretension_lower : def->pretension_other);
    }
}

/* The rest lengths of the mode for the tensions T of the pre-tension distribution at pose: those that carry T
 * (pretension), or the cables' hanging lengths under T (rigid with sagging cables: the chord of a straight
 * cable, the arc length of a sagging one, so that only the stretch shows as pose error, as without sag). */
static void lengths_of_mode(const cdpr_model *m, const cdpr_sim_def *def, cdpr_pose pose, const double *T, double *l0)
{
    if (def->rest_mode == CDPR_REST_RIGID) cdpr_hanging_lengths_for_tensions(m, pose, T, l0);
    else cdpr_rest_lengths_for_tensions(m, pose, T, l0);
}

/* 1 when the mode needs the pre-tension distribution: pretension, or rigid with a sagging cable. */
static int needs_distribution(const cdpr_model *m, const cdpr_sim_def *def)
{
    return def->rest_mode != CDPR_REST_RIGID || cdpr_cables_sag(m);
}

int cdpr_rest_lengths_for_pose(const cdpr_model *m, const cdpr_sim_def *def, cdpr_pose pose, double *l0)
{
    if (!needs_distribution(m, def)) {
        cdpr_cable_vectors(m, pose, NULL, l0);
        return 0;
    }
    int n = m->n_cables;
    double Tref[256], T[256], *tref = Tref, *tt = T;
    if (n > 256) {
        tref = malloc(sizeof(double) * (size_t)n);
        tt = malloc(sizeof(double) * (size_t)n);
        if (!tref || !tt) { free(tref); free(tt); return -1; }
    }
    pretensions(m, def, tref);
    int rc = cdpr_tension_distribution(m, pose, tref, tt);
    if (rc == 0) lengths_of_mode(m, def, pose, tt, l0);
    if (tref != Tref) { free(tref); free(tt); }
    return rc;
}

/* cdpr_rest_lengths_at with the window's prepared distribution (the same numbers; nothing allocated), or
 * without one (rigid mode without sag; more cables than the prepared distribution takes: allocates). */
static int rest_lengths_by(const rest_window *w, double t, double *l0)
{
    if (!w->solver) return cdpr_rest_lengths_at(w->model, w->traj, w->def, t, l0);
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(w->traj, t, &ts);
    cdpr_pose pose = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    double *tt = w->scratch;
    int rc = cdpr_tension_solver_solve(w->solver, pose, tt);
    if (rc == 0) lengths_of_mode(w->model, w->def, pose, tt, l0);
    return rc;
}

/* Why the pre-tension distribution fails at time t, at the key to change: a cable over its force_max, one that
 * would have to push, or cable directions that cannot balance the weight. */
static void infeasible_message(const cdpr_model *m, const cdpr_trajectory *traj, const cdpr_sim_def *def, double t,
                               char *path, size_t path_size, char *msg, size_t msg_size)
{
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(traj, t, &ts);
    cdpr_pose pose = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    char where[160];
    snprintf(where, sizeof where, "the cables cannot hold the platform at the target (%.3f, %.3f, %.3f) m at t = %.3f s",
             ts.p.x, ts.p.y, ts.p.z, t);
    int n = m->n_cables, rc = -1;
    double *T = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
    if (T) {
        double *tref = T + n;
        for (int i = 0; i < n; ++i) {
            cdpr_cable_role r = m->cables[i].def.role;
            tref[i] = r == CDPR_ROLE_UPPER ? def->pretension_upper : (r == CDPR_ROLE_LOWER ? def->pretension_lower : def->pretension_other);
        }
        rc = cdpr_tension_distribution(m, pose, tref, T);
    }
    int over = -1, slack = -1;
    for (int i = 0; T && rc == -2 && i < n; ++i) {
        double top = m->cables[i].def.f_max, floor_i = fmax(m->cables[i].def.f_min, 1.0);
        if (over < 0 && top > 0.0 && T[i] > top) over = i;
        if (slack < 0 && !(T[i] > floor_i)) slack = i;
    }
    if (rc == -1)
        snprintf(msg, msg_size, "%s: the %d cables' directions there cannot produce the force and moment that hold "
                                "its weight", where, n);
    else if (over >= 0 && isfinite(T[over])) {
        snprintf(path, path_size, "robot.cables[%d].force_max", over + 1);
        snprintf(msg, msg_size, "%s: cable %d would carry %.4g N, above its force_max %.4g N", where, over + 1, T[over],
                 m->cables[over].def.f_max);
    } else if (slack >= 0 && isfinite(T[slack]))
        snprintf(msg, msg_size, "%s: cable %d would have to carry %.4g N, below its lowest tension %.4g N (a cable can only "
                                "pull): the target lies where the cables cannot pull it up and hold it", where, slack + 1,
                 T[slack], fmax(m->cables[slack].def.f_min, 1.0));
    else
        snprintf(msg, msg_size, "%s: no distribution of tensions within the cables' limits holds its weight there", where);
    free(T);
}

int cdpr_rest_lengths_at(const cdpr_model *m, const cdpr_trajectory *traj, const cdpr_sim_def *def, double t, double *l0)
{
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(traj, t, &ts);
    cdpr_pose pose = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    return cdpr_rest_lengths_for_pose(m, def, pose, l0);
}

/* Node k: its rest lengths (exact) and their rates (central difference of the exact function over +-1 ms;
 * one-sided, or zero, where a neighbouring pose cannot be held). Scratch from w; allocates nothing. */
static int node_values(const rest_window *w, double dt, long k, double *l0, double *rt)
{
    int n = w->model->n_cables;
    double *lp = w->scratch + n, *lm = lp + n;
    const double h = 1e-3, t = (double)k * dt;
    int rc = rest_lengths_by(w, t, l0);
    if (rc != 0) return rc;
    int rp = rest_lengths_by(w, t + h, lp);
    int rm = rest_lengths_by(w, t - h, lm);
    for (int i = 0; i < n; ++i) {
        double hi = rp == 0 ? lp[i] : l0[i], lo = rm == 0 ? lm[i] : l0[i];
        double span = (rp == 0 ? h : 0.0) + (rm == 0 ? h : 0.0);
        rt[i] = span > 0.0 ? (hi - lo) / span : 0.0;
    }
    return 0;
}

/* Holds nodes from `first` on (as many as fit in the window and the table). */
static void fill_window(rest_window *w, const cdpr_rest_table *tab, long first)
{
    int n = tab->n_cables;
    w->first = first;
    for (long j = 0; j < w->cap && first + j < tab->n_nodes; ++j)
        node_values(w, tab->dt, first + j, w->l0 + j * n, w->rate + j * n); /* feasible: checked at set-up */
}

static void window_free(rest_window *w)
{
    if (!w) return;
    free(w->l0);
    free(w->rate);
    free(w->scratch);
    free(w->last);
    cdpr_tension_solver_destroy(w->solver);
    free(w);
}

cdpr_status cdpr_rest_table_build(cdpr_rest_table *tab, const cdpr_model *m, const cdpr_trajectory *traj,
                                  const cdpr_sim_def *def, double duration, cdpr_issue_fn fn, void *user)
{
    int n = m->n_cables;
    /* after the trajectory's end the target stands still and so do the rest lengths: the table covers the
     * trajectory, and evaluations past it keep its last values */
    double span = fmin(duration, cdpr_trajectory_duration(traj));
    double want = ceil(span * def->rest_table_rate - 1e-9) + 1.0;
    long limit = CDPR_REST_TABLE_MAX_ENTRIES / (n > 0 ? n : 1);
    if (!(want <= (double)limit)) {
        char msg[320];
        snprintf(msg, sizeof msg,
                 "the rest-length table over the %.4g s of the trajectory at %g Hz would need %.4g nodes for %d cables, "
                 "more than %ld entries (%ld nodes); lower the rate or shorten the trajectory",
                 span, def->rest_table_rate, want, n, (long)CDPR_REST_TABLE_MAX_ENTRIES, limit);
        if (fn) fn(user, "simulation.rest_table_rate", msg);
        return CDPR_ERR_INPUT;
    }
    long nodes = want < 2.0 ? 2 : (long)want;
    tab->n_cables = n;
    tab->n_nodes = nodes;
    tab->dt = span / (double)(nodes - 1);
    if (!(tab->dt > 0)) tab->dt = 1.0;
    rest_window *w = tab->win = calloc(1, sizeof *w);
    if (!w) return CDPR_ERR_NOMEM;
    w->model = m;
    w->traj = traj;
    w->def = def;
    w->scratch = malloc(sizeof(double) * 3 * (size_t)(n > 0 ? n : 1));
    w->last = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
    w->last_t = (double)NAN;
    if (!w->scratch || !w->last) return CDPR_ERR_NOMEM;
    if (needs_distribution(m, def)) {
        pretensions(m, def, w->scratch);
        w->solver = cdpr_tension_solver_create(m, w->scratch); /* NULL past CDPR_TD_MAX_CABLES: the whole table */
    }
    /* a window needs nodes computed during the run without allocating: rigid mode, or the prepared distribution */
    int windowed = nodes > CDPR_REST_TABLE_WINDOW && (!needs_distribution(m, def) || w->solver);
    w->cap = windowed ? CDPR_REST_TABLE_WINDOW : nodes;
    w->l0 = malloc(sizeof(double) * (size_t)(w->cap * n));
    w->rate = malloc(sizeof(double) * (size_t)(w->cap * n));
    if (!w->l0 || !w->rate) return CDPR_ERR_NOMEM;
    /* every node is computed once here: the whole table is kept, or (a window) every node's pose is checked
     * so that a pose the cables cannot hold is reported now, at the trajectory, not in the middle of the run */
    double *l0 = w->l0, *rt = w->rate;
    for (long k = 0; k < nodes; ++k) {
        int rc;
        if (nodes <= w->cap) {
            rc = node_values(w, tab->dt, k, l0 + k * n, rt + k * n);
        } else {
            rc = rest_lengths_by(w, (double)k * tab->dt, l0);
        }
        if (rc != 0) {
            char path[64] = "trajectory", msg[512];
            infeasible_message(m, traj, def, (double)k * tab->dt, path, sizeof path, msg, sizeof msg);
            if (fn) fn(user, path, msg);
            return CDPR_ERR_INPUT;
        }
    }
    if (nodes <= w->cap) w->first = 0;
    else fill_window(w, tab, 0);
    return CDPR_OK;
}

size_t cdpr_rest_table_bytes(const cdpr_rest_table *tab)
{
    return tab->win ? 2 * sizeof(double) * (size_t)(tab->win->cap * tab->n_cables) : 0;
}

/* The cubic Hermite interpolant of the nodes at t (clamped to the table): rest lengths and rates. */
static void hermite(const cdpr_rest_table *tab, double t, double *l0, double *rate)
{
    int n = tab->n_cables;
    rest_window *w = tab->win;
    double u = t / tab->dt;
    if (u < 0.0) u = 0.0;
    long k = u < (double)tab->n_nodes ? (long)u : tab->n_nodes;
    if (k > tab->n_nodes - 2) k = tab->n_nodes - 2;
    double s = u - (double)k;
    if (s > 1.0) s = 1.0;
    if (k < w->first || k + 1 >= w->first + w->cap) /* outside the window: hold from a node before k on */
        fill_window(w, tab, k >= 2 ? k - 2 : 0);
    double s2 = s * s, s3 = s2 * s, h = tab->dt;
    /* written as a + h01 (b - a) + ... (h00 = 1 - h01) so that constant data stay exactly constant */
    double h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    double d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h, d11 = 3 * s2 - 2 * s;
    const double *a = w->l0 + (k - w->first) * n, *b = a + n, *ma = w->rate + (k - w->first) * n, *mb = ma + n;
    for (int i = 0; i < n; ++i) {
        l0[i] = a[i] + h01 * (b[i] - a[i]) + h * (h10 * ma[i] + h11 * mb[i]);
        rate[i] = d01 * (b[i] - a[i]) + d10 * ma[i] + d11 * mb[i];
    }
}

void cdpr_rest_table_eval(const cdpr_rest_table *tab, double t, double *l0, double *rate)
{
    int n = tab->n_cables;
    rest_window *w = tab->win;
    if (t != w->last_t) {
        hermite(tab, t, w->last, w->last + n);
        w->last_t = t;
    }
    memcpy(l0, w->last, sizeof(double) * (size_t)n);
    if (rate) memcpy(rate, w->last + n, sizeof(double) * (size_t)n);
}

void cdpr_rest_table_free(cdpr_rest_table *tab)
{
    window_free(tab->win);
    tab->win = NULL;
}

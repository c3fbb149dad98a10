/* rest_table.c — commanded rest lengths along the trajectory (inverse kinematics, two modes). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cdpr/statics.h"
#include "sim/sim_internal.h"

/** Most entries (nodes times cables) of the rest-length table: 10 million (160 MB with the rates, about 30 s of
 *  set-up for 8 cables; a node costs three tension distributions). */
#define CDPR_REST_TABLE_MAX_ENTRIES 10000000L

int cdpr_rest_lengths_for_pose(const cdpr_model *m, const cdpr_sim_def *def, cdpr_pose pose, double *l0)
{
    if (def->rest_mode == CDPR_REST_RIGID) {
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
    for (int i = 0; i < n; ++i) {
        cdpr_cable_role r = m->cables[i].def.role;
        tref[i] = r == CDPR_ROLE_UPPER ? def->pretension_upper : (r == CDPR_ROLE_LOWER ? def->pretension_lower : def->pretension_other);
    }
    int rc = cdpr_tension_distribution(m, pose, tref, tt);
    if (rc == 0) cdpr_rest_lengths_for_tensions(m, pose, tt, l0);
    if (tref != Tref) { free(tref); free(tt); }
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
    duration = span;
    tab->n_cables = n;
    tab->n_nodes = (int)nodes;
    tab->dt = duration / (double)(nodes - 1);
    if (!(tab->dt > 0)) tab->dt = 1.0;
    tab->l0 = malloc(sizeof(double) * (size_t)(nodes * n));
    tab->rate = malloc(sizeof(double) * (size_t)(nodes * n));
    double *lp = malloc(sizeof(double) * (size_t)n), *lm = malloc(sizeof(double) * (size_t)n);
    if (!tab->l0 || !tab->rate || !lp || !lm) {
        free(lp); free(lm);
        return CDPR_ERR_NOMEM;
    }
    /* node values exact; node derivatives by a central difference of the exact function */
    const double h = 1e-3;
    for (long k = 0; k < nodes; ++k) {
        double t = (double)k * tab->dt;
        double *l0 = tab->l0 + k * n, *rt = tab->rate + k * n;
        int rc = cdpr_rest_lengths_at(m, traj, def, t, l0);
        if (rc == 0) rc = cdpr_rest_lengths_at(m, traj, def, t + h, lp);
        if (rc == 0) rc = cdpr_rest_lengths_at(m, traj, def, t - h, lm);
        if (rc != 0) {
            char path[64] = "trajectory", msg[512];
            infeasible_message(m, traj, def, t, path, sizeof path, msg, sizeof msg);
            if (fn) fn(user, path, msg);
            free(lp); free(lm);
            return CDPR_ERR_INPUT;
        }
        for (int i = 0; i < n; ++i) rt[i] = (lp[i] - lm[i]) / (2.0 * h);
    }
    free(lp);
    free(lm);
    return CDPR_OK;
}

void cdpr_rest_table_eval(const cdpr_rest_table *tab, double t, double *l0, double *rate)
{
    int n = tab->n_cables;
    double u = t / tab->dt;
    if (u < 0.0) u = 0.0;
    int k = (int)u;
    if (k > tab->n_nodes - 2) k = tab->n_nodes - 2;
    double s = u - (double)k;
    if (s > 1.0) s = 1.0;
    double s2 = s * s, s3 = s2 * s, h = tab->dt;
    /* written as a + h01 (b - a) + ... (h00 = 1 - h01) so that constant data stay exactly constant */
    double h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    double d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h, d11 = 3 * s2 - 2 * s;
    const double *a = tab->l0 + (long)k * n, *b = a + n, *ma = tab->rate + (long)k * n, *mb = ma + n;
    for (int i = 0; i < n; ++i) {
        l0[i] = a[i] + h01 * (b[i] - a[i]) + h * (h10 * ma[i] + h11 * mb[i]);
        if (rate) rate[i] = d01 * (b[i] - a[i]) + d10 * ma[i] + d11 * mb[i];
    }
}

void cdpr_rest_table_free(cdpr_rest_table *tab)
{
    free(tab->l0);
    free(tab->rate);
    tab->l0 = tab->rate = NULL;
}

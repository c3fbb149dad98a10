/* workspace.c — pose-by-pose workspace classes on threads, and volume/surface measures (cdpr/workspace.h). */
#define _POSIX_C_SOURCE 200809L
#include "cdpr/workspace.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cdpr/interference.h"
#include "cdpr/plant.h"
#include "cdpr/sensors.h"
#include "cdpr/statics.h"
#include "core/linalg.h"

#define MAX_THREADS 256

/* what one thread owns */
typedef struct ws_thread {
    cdpr_distribution *dist;
    cdpr_plant_work *work;
    double *f, *l0, *W;
} ws_thread;

struct cdpr_workspace {
    const cdpr_model *model;
    cdpr_workspace_def def;
    int n_threads;
    ws_thread th[MAX_THREADS];
    int use_estimator;
    cdpr_estimator est;
    char est_note[240];
    cdpr_interference *itf;
    double lo[CDPR_TD_MAX_CABLES], hi[CDPR_TD_MAX_CABLES];
    /* the batch being evaluated */
    const cdpr_pose *targets;
    cdpr_ws_point *out;
    long n;
    atomic_long next;
};

cdpr_workspace_def cdpr_default_workspace_def(void)
{
    cdpr_workspace_def d;
    memset(&d, 0, sizeof d);
    d.distribution = cdpr_default_distribution_def();
    d.taut_tension = 100.0;
    d.max_sensitivity = 1e-3;
    return d;
}

void cdpr_workspace_default_box(const cdpr_model *m, cdpr_vec3 *lo, cdpr_vec3 *hi)
{
    double l[3] = {HUGE_VAL, HUGE_VAL, 0.0}, h[3] = {-HUGE_VAL, -HUGE_VAL, 0.0};
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_vec3 a = m->cables[i].proximal;
        l[0] = fmin(l[0], a.x); h[0] = fmax(h[0], a.x);
        l[1] = fmin(l[1], a.y); h[1] = fmax(h[1], a.y);
        h[2] = fmax(h[2], a.z);
    }
    *lo = cdpr_v3(l[0], l[1], l[2]);
    *hi = cdpr_v3(h[0], h[1], h[2]);
}

static void free_threads(cdpr_workspace *ws)
{
    for (int t = 0; t < ws->n_threads; ++t) {
        cdpr_distribution_destroy(ws->th[t].dist);
        cdpr_plant_work_destroy(ws->th[t].work);
        free(ws->th[t].f);
    }
}

void cdpr_workspace_destroy(cdpr_workspace *ws)
{
    if (!ws) return;
    free_threads(ws);
    cdpr_interference_destroy(ws->itf);
    free(ws);
}

const char *cdpr_workspace_estimator_note(const cdpr_workspace *ws) { return ws->est_note; }
int cdpr_workspace_threads(const cdpr_workspace *ws) { return ws->n_threads; }

cdpr_status cdpr_workspace_create(const cdpr_model *m, const cdpr_workspace_def *def, cdpr_workspace **out, char *err,
                                  size_t err_size)
{
    *out = NULL;
    if (def->estimator && !def->rest_lengths) {
        snprintf(err, err_size, "estimator: the estimator's class needs the compliant class (rest lengths)");
        return CDPR_ERR_INPUT;
    }
    if (!(def->taut_tension >= 0.0) || !(def->max_sensitivity > 0.0) || !(def->clearance >= 0.0) ||
        !isfinite(def->taut_tension) || !isfinite(def->clearance)) {
        snprintf(err, err_size, "thresholds: taut tension and clearance must be finite and >= 0, the sensitivity > 0");
        return CDPR_ERR_INPUT;
    }
    for (int k = 0; k < 6; ++k)
        if (!isfinite(def->ext_wrench[k])) {
            snprintf(err, err_size, "wrench: must be finite");
            return CDPR_ERR_INPUT;
        }
    cdpr_workspace *ws = calloc(1, sizeof *ws);
    if (!ws) {
        snprintf(err, err_size, "out of memory");
        return CDPR_ERR_NOMEM;
    }
    ws->model = m;
    ws->def = *def;
    int nt = def->threads;
    if (nt <= 0) {
        long c = sysconf(_SC_NPROCESSORS_ONLN);
        nt = c > 0 ? (int)c : 1;
    }
    if (nt > MAX_THREADS) nt = MAX_THREADS;
    int n = m->n_cables;
    for (int t = 0; t < nt; ++t) {
        ws_thread *th = &ws->th[t];
        cdpr_status st = cdpr_distribution_create(m, &def->distribution, &th->dist, err, err_size);
        ws->n_threads = t + 1;
        if (st != CDPR_OK) {
            cdpr_workspace_destroy(ws);
            return st;
        }
        th->work = cdpr_plant_work_create(m);
        th->f = malloc(sizeof(double) * (size_t)(8 * n));
        if (!th->work || !th->f) {
            cdpr_workspace_destroy(ws);
            snprintf(err, err_size, "out of memory");
            return CDPR_ERR_NOMEM;
        }
        th->l0 = th->f + n;
        th->W = th->f + 2 * n;
    }
    for (int i = 0; i < n; ++i) cdpr_distribution_bounds(ws->th[0].dist, i, &ws->lo[i], &ws->hi[i]);
    if (def->estimator) {
        cdpr_estimator_def ed = def->estimator_def ? *def->estimator_def : cdpr_default_estimator_def();
        ed.model = m;
        char e2[160] = "";
        if (n > CDPR_EST_MAX_CABLES || n > CDPR_SENSORS_MAX_CABLES)
            snprintf(ws->est_note, sizeof ws->est_note, "the estimator handles at most %d cables", CDPR_EST_MAX_CABLES);
        else if (cdpr_estimator_init(&ws->est, &ed, e2, sizeof e2) != CDPR_OK)
            snprintf(ws->est_note, sizeof ws->est_note, "the estimator cannot be built for this robot: %s", e2);
        else
            ws->use_estimator = 1;
    }
    if (def->interference) {
        cdpr_status st = cdpr_interference_create(m, NULL, 0, def->clearance, &ws->itf, err, err_size);
        if (st != CDPR_OK) {
            cdpr_workspace_destroy(ws);
            return st;
        }
    }
    *out = ws;
    return CDPR_OK;
}

/* the external wrench about the centre of mass for the static residual */
static void ext_about_com(const cdpr_model *m, cdpr_pose p, const double w[6], cdpr_vec3 *F, cdpr_vec3 *M)
{
    cdpr_mat3 R = cdpr_m3_from_rpy(p.rpy[0], p.rpy[1], p.rpy[2]);
    *F = cdpr_v3(w[0], w[1], w[2]);
    *M = cdpr_v3_sub(cdpr_v3(w[3], w[4], w[5]), cdpr_v3_cross(cdpr_m3_mul_v(R, m->platform.com), *F));
}

static double wrap(double a)
{
    const double pi = CDPR_PI;
    while (a > pi) a -= 2.0 * pi;
    while (a <= -pi) a += 2.0 * pi;
    return a;
}

static void eval_point(cdpr_workspace *ws, ws_thread *th, cdpr_pose target, cdpr_ws_point *o)
{
    const cdpr_model *m = ws->model;
    const cdpr_workspace_def *def = &ws->def;
    int n = m->n_cables;
    memset(o, 0, sizeof *o);
    o->target = target;
    o->compliant_margin = o->tower_deflection = o->lower_tension = o->sensitivity = o->estimator_error = (double)NAN;
    o->cable_cable = o->cable_platform = (double)NAN;
    for (int k = 0; k < 6; ++k) o->error[k] = (double)NAN;
    o->compliant_cable = -1;
    /* rigid */
    double w[6];
    cdpr_gravity_wrench(m, target, w);
    for (int k = 0; k < 6; ++k) w[k] += def->ext_wrench[k];
    cdpr_td_result r;
    if (m->n_sag > 0) { /* the catenaries' pulls, iterated on their linearisation (cdpr/distribution.h) */
        cdpr_distribution_solve(th->dist, target, w, 1, th->f, &r);
    } else {
        cdpr_structure_matrix(m, target, th->W);
        cdpr_distribution_solve_matrix(th->dist, th->W, w, 1, th->f, &r);
    }
    int box = 0;
    for (int k = 0; k < 6; ++k) box |= def->distribution.wrench_box[k] != 0.0;
    int feasible = r.exists && (!box || r.capacity_margin >= 0.0);
    o->sag_iterations = r.sag_iterations;
    o->sag_settled = r.sag_settled;
    if (!r.sag_settled && (r.exists || r.sag_iterations != 1)) {
        /* not held through the catenaries, and not out at the first linearisation (at the straight cables'
         * distribution): the iteration ran out, or lost its way (near a rope's least tension, where its linearised
         * pull is stiff), or could not start: neither in nor out */
        feasible = 0;
        o->flags |= CDPR_WS_SAG_UNSETTLED;
    }
    if (feasible) o->flags |= CDPR_WS_FEASIBLE;
    o->capacity_margin = r.capacity_margin;
    o->tension_margin = r.min_margin;
    o->limiting_cable = r.limiting_cable;
    o->limiting_bound = r.limiting_bound;
    cdpr_pose where = target;
    const cdpr_vec3 *disp = NULL;
    /* compliant */
    if (def->rest_lengths) {
        o->flags |= CDPR_WS_COMPLIANT_DONE;
        int ok = def->rest_lengths(def->rest_user, target, th->l0) == 0;
        cdpr_pose eq = target;
        if (ok) {
            cdpr_vec3 F, M;
            ext_about_com(m, target, def->ext_wrench, &F, &M);
            double rr;
            ok = cdpr_static_equilibrium(m, th->work, th->l0, F, M, target, &eq, &rr) == CDPR_OK;
        }
        if (ok) {
            double y[CDPR_NY];
            cdpr_plant_state_from_pose(m, eq, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y);
            cdpr_plant_inputs in = {th->l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
            cdpr_plant_forces(m, th->work, &in, y);
            double margin = HUGE_VAL, defl = 0.0;
            for (int i = 0; i < n; ++i) {
                /* a slack cable (negative stretch) carries no tension: the few mN of either sign that eq. 3's
                 * activation leaves there (docs/model.md) are not a force the bounds are about */
                double T = th->work->stretch[i] < 0.0 ? 0.0 : th->work->tension[i];
                double mm = fmin(T - ws->lo[i], ws->hi[i] - T);
                if (mm < margin) {
                    margin = mm;
                    o->compliant_cable = i;
                }
            }
            for (int t = 0; t < m->n_towers; ++t) defl = fmax(defl, cdpr_v3_norm(th->work->tower_tip[t]));
            o->compliant_margin = margin;
            o->tower_deflection = defl;
            o->error[0] = eq.p.x - target.p.x;
            o->error[1] = eq.p.y - target.p.y;
            o->error[2] = eq.p.z - target.p.z;
            for (int k = 0; k < 3; ++k) o->error[3 + k] = wrap(eq.rpy[k] - target.rpy[k]);
            if (margin >= 0.0) o->flags |= CDPR_WS_COMPLIANT;
            where = eq;
            disp = th->work->anchor_disp;
            /* estimator, at the reached pose, with ideal sensors and the true tower shift */
            if (ws->use_estimator) {
                o->flags |= CDPR_WS_ESTIMATOR_DONE;
                double rise[CDPR_EST_MAX_CABLES], low = HUGE_VAL;
                for (int i = 0; i < n; ++i)
                    rise[i] = cdpr_rise_angle(cdpr_plant_level_direction(m, th->work, i)); /* as the sensors read it */
                for (int k = 0; k < ws->est.n_lower; ++k) low = fmin(low, th->work->tension[ws->est.lower[k]]);
                cdpr_est_input ei = {th->work->tension, th->l0, rise, th->work->elongation, {eq.rpy[0], eq.rpy[1], eq.rpy[2]},
                                     target.p};
                cdpr_est_output eo;
                cdpr_estimator_step(&ws->est, &ei, &eo);
                double sens = cdpr_estimator_sensitivity(&ws->est, &ei, 1.0, NULL);
                o->lower_tension = low;
                o->sensitivity = sens;
                o->estimator_error = eo.ez - (eq.p.z - target.p.z);
                o->estimator_flags = eo.flags;
                if (eo.valid && low >= def->taut_tension && sens <= def->max_sensitivity && (o->flags & CDPR_WS_COMPLIANT))
                    o->flags |= CDPR_WS_ESTIMATOR;
            }
        }
    }
    if (ws->itf) {
        o->flags |= CDPR_WS_CLEAR_DONE;
        cdpr_interference_result ir;
        if (m->n_sag > 0) {
            /* the ropes in their catenaries: as the plant solved them at the reached pose, else for the rigid
             * class's tensions at the target */
            cdpr_cable_shape shapes[CDPR_TD_MAX_CABLES];
            if (disp) cdpr_cable_shapes_from_plant(m, th->work, shapes);
            else cdpr_cable_shapes_for_tensions(m, target, th->f, shapes);
            cdpr_interference_eval_shapes(ws->itf, where, disp, shapes, &ir);
            o->sag_chords = ir.chords;
        } else {
            cdpr_interference_eval(ws->itf, where, disp, &ir);
        }
        o->cable_cable = ir.cable_cable;
        o->cable_platform = ir.cable_platform;
        o->contacts = ir.contacts;
        if (ir.contacts == 0) o->flags |= CDPR_WS_CLEAR;
    }
}

typedef struct ws_job {
    cdpr_workspace *ws;
    int t;
} ws_job;

static void *worker(void *arg)
{
    ws_job *job = arg;
    cdpr_workspace *ws = job->ws;
    enum { CHUNK = 32 };
    for (;;) {
        long k0 = atomic_fetch_add(&ws->next, CHUNK);
        if (k0 >= ws->n) break;
        long k1 = k0 + CHUNK < ws->n ? k0 + CHUNK : ws->n;
        for (long k = k0; k < k1; ++k) eval_point(ws, &ws->th[job->t], ws->targets[k], &ws->out[k]);
    }
    return NULL;
}

int cdpr_workspace_eval(cdpr_workspace *ws, const cdpr_pose *targets, long n, cdpr_ws_point *out)
{
    ws->targets = targets;
    ws->out = out;
    ws->n = n;
    atomic_store(&ws->next, 0);
    int nt = ws->n_threads;
    if (n < 64) nt = 1;
    pthread_t tid[MAX_THREADS];
    ws_job jobs[MAX_THREADS];
    int started = 0, rc = 0;
    for (int t = 1; t < nt; ++t) {
        jobs[t].ws = ws;
        jobs[t].t = t;
        if (pthread_create(&tid[t], NULL, worker, &jobs[t]) != 0) {
            rc = -1;
            break;
        }
        started = t;
    }
    jobs[0].ws = ws;
    jobs[0].t = 0;
    worker(&jobs[0]);
    for (int t = 1; t <= started; ++t) pthread_join(tid[t], NULL);
    return rc;
}

/* ---- volume and surface ----
 *
 * Volume: the grid points inside times step^3. Surface: Crofton's formula on the lattice. For lines along a
 * direction d, the boundary crossings per unit of perpendicular area measure the projection
 * P_d = integral |n . d| dS, and averaged over all directions |n . d| is 1/2, so S = 2 <P_d>. On the grid,
 * the 13 neighbour directions v (and their opposites) stand for the sphere with the weights of their
 * Voronoi cells, and P_v = (pairs of neighbours along v on either side of the boundary) step^2 / |v|. For a
 * plane of any orientation the weighted average of |n . v| is within about 1 % of 1/2 (weights below). */

struct cdpr_ws_meter {
    int nx, ny, nz, layers;
    double h;
    double *base, *prev, *cur; /* base: the allocation; prev and cur swap between its halves */
    long cross[13];            /* crossings along each direction */
    double weight[13];         /* the weight of each direction (crofton_weights) */
    cdpr_ws_measure res;
};

/* the 13 directions: four within a layer, nine to the next layer */
static const int dirs[13][3] = {{1, 0, 0},  {0, 1, 0},  {1, 1, 0},  {1, -1, 0}, {-1, -1, 1}, {0, -1, 1}, {1, -1, 1},
                                {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},  {-1, 1, 1}, {0, 1, 1},   {1, 1, 1}};

/* The weights of the three kinds of direction (axes, face diagonals, body diagonals): the least-squares fit
 * of 2 sum_v w_v |n . v^| = 1 over all orientations n of the surface (uniform on the sphere, a midpoint
 * rule in latitude and longitude). The estimate is then right on average over orientations (a sphere) and
 * within a few per cent for any one orientation (plane faces along the lattice's diagonals are the worst:
 * docs/analyses.md gives the figures). */
static void crofton_weights(double w[13])
{
    double u[13][3];
    int kind[13];
    for (int d = 0; d < 13; ++d) {
        double n = sqrt((double)(dirs[d][0] * dirs[d][0] + dirs[d][1] * dirs[d][1] + dirs[d][2] * dirs[d][2]));
        for (int q = 0; q < 3; ++q) u[d][q] = dirs[d][q] / n;
        kind[d] = (dirs[d][0] != 0) + (dirs[d][1] != 0) + (dirs[d][2] != 0) - 1;
    }
    const int nt = 180, np = 360;
    const double pi = 3.14159265358979323846;
    double A[9] = {0}, r[3] = {0};
    for (int i = 0; i < nt; ++i) {
        double th = (i + 0.5) * pi / nt, st = sin(th), ct = cos(th);
        for (int j = 0; j < np; ++j) {
            double ph = (j + 0.5) * 2.0 * pi / np, n[3] = {st * cos(ph), st * sin(ph), ct};
            double g[3] = {0, 0, 0}; /* 2 sum over each kind of |n . v^| */
            for (int d = 0; d < 13; ++d) g[kind[d]] += 2.0 * fabs(n[0] * u[d][0] + n[1] * u[d][1] + n[2] * u[d][2]);
            for (int a2 = 0; a2 < 3; ++a2) {
                r[a2] += st * g[a2];
                for (int b2 = 0; b2 < 3; ++b2) A[3 * a2 + b2] += st * g[a2] * g[b2];
            }
        }
    }
    cdpr_dense_solve(3, A, r);
    for (int d = 0; d < 13; ++d) w[d] = r[kind[d]];
}

cdpr_ws_meter *cdpr_ws_meter_create(int nx, int ny, int nz, double step)
{
    if (nx < 1 || ny < 1 || nz < 1 || !(step > 0.0)) return NULL;
    cdpr_ws_meter *mt = calloc(1, sizeof *mt);
    if (!mt) return NULL;
    mt->base = mt->prev = malloc(sizeof(double) * (size_t)nx * (size_t)ny * 2);
    if (!mt->prev) {
        free(mt);
        return NULL;
    }
    mt->cur = mt->prev + (size_t)nx * (size_t)ny;
    mt->nx = nx;
    mt->ny = ny;
    mt->nz = nz;
    mt->h = step;
    crofton_weights(mt->weight);
    return mt;
}

void cdpr_ws_meter_destroy(cdpr_ws_meter *mt)
{
    if (!mt) return;
    free(mt->base);
    free(mt);
}

void cdpr_ws_meter_add(cdpr_ws_meter *mt, const double *field)
{
    int nx = mt->nx, ny = mt->ny, z = mt->layers;
    size_t nl = (size_t)nx * (size_t)ny;
    memcpy(mt->cur, field, sizeof(double) * nl);
    const double *c = mt->cur, *p = mt->prev;
    for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
            int in = c[ix + (size_t)nx * iy] > 0.0;
            if (in) {
                mt->res.count++;
                if (ix == 0 || iy == 0 || ix == nx - 1 || iy == ny - 1 || z == 0 || z == mt->nz - 1) mt->res.touches_box = 1;
            }
            for (int k = 0; k < 13; ++k) {
                if (dirs[k][2] == 1 && z == 0) continue;
                /* the neighbour behind this point along direction k */
                int jx = ix - dirs[k][0], jy = iy - dirs[k][1];
                if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
                const double *L = dirs[k][2] ? p : c;
                int other = L[jx + (size_t)nx * jy] > 0.0;
                if (other != in) mt->cross[k]++;
            }
        }
    double *t = mt->prev;
    mt->prev = mt->cur;
    mt->cur = t;
    mt->layers++;
    double h = mt->h, S = 0.0;
    for (int k = 0; k < 13; ++k) {
        double len = sqrt((double)(dirs[k][0] * dirs[k][0] + dirs[k][1] * dirs[k][1] + dirs[k][2] * dirs[k][2]));
        S += 2.0 * mt->weight[k] * (double)mt->cross[k] * h * h / len;
    }
    mt->res.surface = S;
    mt->res.volume_voxel = (double)mt->res.count * h * h * h;
}

cdpr_ws_measure cdpr_ws_meter_result(const cdpr_ws_meter *mt) { return mt->res; }

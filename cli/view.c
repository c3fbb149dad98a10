/* view.c — reads a run directory for `cdpr view`: the time series thinned to frames for the 3D scene
 * and to min/max envelopes for the plots, the towers' bent shapes, the robot's geometry. view_page.c
 * writes the page from what this file gathers (view_internal.h). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cdpr/kinematics.h"
#include "cdpr/plant.h"
#include "cdpr/report.h"
#include "cli.h"
#include "view.h"
#include "view_internal.h"

const view_asset *view_find_asset(const char *name)
{
    for (int k = 0; k < view_n_assets; ++k)
        if (!strcmp(view_assets[k].name, name)) return &view_assets[k];
    return NULL;
}

view_options view_default_options(void)
{
    view_options o = {0.0, 0.0, VIEW_DEFAULT_FRAMES, 0};
    return o;
}

int view_check_scenario(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    const unsigned need = CDPR_COLUMNS_POSE | CDPR_COLUMNS_ERRORS | CDPR_COLUMNS_CABLES | CDPR_COLUMNS_TOWERS;
    int n = 0;
    if (sc->output.format != CDPR_SERIES_CSV) {
        fn(user, "output.format", "the replay (--view) is made from timeseries.csv: needs csv");
        n++;
    }
    if (sc->output.columns != CDPR_COLUMNS_ALL && (sc->output.columns & need) != need) {
        fn(user, "output.columns", "the replay (--view) needs the pose, errors, cables and towers columns");
        n++;
    }
    return n;
}

/* The largest of 1, 2, 5 times a power of ten that is <= x (1 for x < 1). */
static double nice_floor(double x)
{
    if (!(x >= 1.0)) return 1.0;
    double p = pow(10.0, floor(log10(x)));
    double m = x / p;
    return m >= 5.0 ? 5.0 * p : m >= 2.0 ? 2.0 * p : p;
}

/* ---- the time series: header, column map, rows ---- */

static int find_col(const view_data *d, const char *name)
{
    for (int k = 0; k < d->n_cols; ++k)
        if (!strcmp(d->names[k], name)) return k;
    return -1;
}

static int need_col(view_data *d, const char *name, const char *who)
{
    int k = find_col(d, name);
    if (k < 0) fprintf(stderr, "%s: %s: no column '%s' (a time series of `cdpr run` of this robot has one)\n", who, d->series, name);
    return k;
}

static int read_header(view_data *d, FILE *f, const char *who)
{
    char *line = NULL;
    size_t cap = 0;
    ssize_t n = getline(&line, &cap, f);
    if (n <= 0 || line[n - 1] != '\n') {
        fprintf(stderr, "%s: %s: empty or without a header line\n", who, d->series);
        free(line);
        return -1;
    }
    line[n - 1] = 0;
    int count = 1;
    for (char *p = line; *p; ++p) count += *p == ',';
    d->names = calloc((size_t)count, sizeof *d->names);
    if (!d->names) { free(line); return -1; }
    char *tok = line;
    for (int k = 0; k < count; ++k) {
        char *comma = strchr(tok, ',');
        if (comma) *comma = 0;
        d->names[k] = strdup(tok);
        if (!d->names[k]) { free(line); return -1; }
        d->n_cols = k + 1;
        tok = comma ? comma + 1 : tok + strlen(tok);
    }
    free(line);
    return 0;
}

static int map_columns(view_data *d, const char *who)
{
    static const char *const pose[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    static const char *const err[6] = {"ex", "ey", "ez", "eroll", "epitch", "eyaw"};
    const cdpr_model *m = d->model;
    char name[64];
    int bad = 0;
    if ((d->c.t = need_col(d, "t", who)) < 0) return -1;
    for (int k = 0; k < 6; ++k) {
        snprintf(name, sizeof name, "%s_ref", pose[k]);
        bad |= (d->c.pose[k] = need_col(d, pose[k], who)) < 0;
        bad |= (d->c.ref[k] = need_col(d, name, who)) < 0;
        bad |= (d->c.err[k] = need_col(d, err[k], who)) < 0;
    }
    d->c.tension = calloc((size_t)m->n_cables, sizeof(int));
    d->c.defl = calloc((size_t)m->n_towers + 1, sizeof(int));
    if (!d->c.tension || !d->c.defl) return -1;
    for (int i = 0; i < m->n_cables; ++i) {
        snprintf(name, sizeof name, "cable%d_tension", i + 1);
        bad |= (d->c.tension[i] = need_col(d, name, who)) < 0;
    }
    for (int j = 0; j < m->n_towers; ++j) {
        snprintf(name, sizeof name, "tower%d_deflection", j + 1);
        bad |= (d->c.defl[j] = need_col(d, name, who)) < 0;
    }
    d->c.rest = calloc((size_t)m->n_cables, sizeof(int));
    if (!d->c.rest) return -1;
    for (int i = 0; i < m->n_cables; ++i) {
        d->c.rest[i] = -1;
        if (m->cables[i].weight > 0.0) { /* a sagging cable's shape needs its rest length */
            snprintf(name, sizeof name, "cable%d_rest_length", i + 1);
            bad |= (d->c.rest[i] = need_col(d, name, who)) < 0;
        }
    }
    if (bad) return -1;
    /* the series must be of this robot: no cable or tower beyond the model's */
    snprintf(name, sizeof name, "cable%d_tension", m->n_cables + 1);
    int extra_cable = find_col(d, name) >= 0;
    snprintf(name, sizeof name, "tower%d_deflection", m->n_towers + 1);
    if (extra_cable || find_col(d, name) >= 0) {
        fprintf(stderr, "%s: %s has more %s than resolved.yaml's robot (%d cables, %d towers): not the same run\n", who,
                d->series, extra_cable ? "cables" : "towers", m->n_cables, m->n_towers);
        return -1;
    }
    d->c.wind[0] = find_col(d, "wind_fx");
    d->c.wind[1] = find_col(d, "wind_fy");
    d->c.wind[2] = find_col(d, "wind_fz");
    d->c.damper = find_col(d, "damper_angle");
    return 0;
}

/* Complete lines (ending in a newline) from the current position on; -1 on a read error. */
static long count_rows(FILE *f)
{
    char buf[1 << 16];
    long lines = 0;
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        for (size_t k = 0; k < n; ++k) lines += buf[k] == '\n';
    if (ferror(f)) return -1;
    return lines;
}

/* Parses one data line into vals (n_cols numbers). Returns 0, or -1 after printing FILE:LINE:COL. */
static int parse_row(const view_data *d, char *line, long lineno, double *vals, const char *who)
{
    char *p = line;
    for (int k = 0; k < d->n_cols; ++k) {
        char *end;
        errno = 0;
        vals[k] = strtod(p, &end);
        char want = k + 1 < d->n_cols ? ',' : '\n';
        /* ERANGE on underflow is a valid value (a slack cable's tension decays to subnormals); on
         * overflow it is not a number the run wrote */
        int overflow = errno == ERANGE && fabs(vals[k]) > 1.0;
        if (end == p || overflow || (*end != want && !(want == '\n' && *end == 0))) {
            fprintf(stderr, "%s:%ld:%ld: %s: %s\n", d->series, lineno, (long)(p - line) + 1, d->names[k],
                    end == p || (*end != ',' && *end != '\n' && *end) ? "not a number"
                    : *end == ','                                    ? "more fields than the header's"
                                                                     : "fewer fields than the header's");
            return -1;
        }
        p = end + 1;
    }
    return 0;
}

/* Checks that the columns the page draws hold finite numbers. */
static int check_finite(const view_data *d, const double *v, long lineno, const char *who)
{
    const int *lists[3] = {d->c.pose, d->c.ref, d->c.err};
    int bad = -1;
    if (!isfinite(v[d->c.t])) bad = d->c.t;
    for (int l = 0; l < 3 && bad < 0; ++l)
        for (int k = 0; k < 6 && bad < 0; ++k)
            if (!isfinite(v[lists[l][k]])) bad = lists[l][k];
    for (int i = 0; i < d->model->n_cables && bad < 0; ++i)
        if (!isfinite(v[d->c.tension[i]])) bad = d->c.tension[i];
    for (int j = 0; j < d->model->n_towers && bad < 0; ++j)
        if (!isfinite(v[d->c.defl[j]])) bad = d->c.defl[j];
    if (bad < 0) return 0;
    fprintf(stderr, "%s:%ld: %s: not a finite number\n", d->series, lineno, d->names[bad]);
    return -1;
}

/* ---- the towers' shapes ---- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Heights where each tower's deflection is recorded: its cables' anchors, its quarters and its top. */
static void plan_tower_samples(view_data *d)
{
    const cdpr_model *m = d->model;
    int off = 0;
    for (int j = 0; j < m->n_towers; ++j) {
        const cdpr_tower *tw = &m->towers[j];
        view_tower_plan *tp = &d->towers[j];
        double L = tw->def.height, z[CDPR_MAX_CABLES_PER_TOWER + 4];
        int n = 0;
        for (int a = 0; a < tw->n_cables; ++a) {
            double h = m->cables[tw->cables[a]].def.height;
            z[n++] = h < 0.0 ? 0.0 : h > L ? L : h;
        }
        for (int q = 1; q <= 4; ++q) z[n++] = 0.25 * q * L;
        qsort(z, (size_t)n, sizeof z[0], cmp_double);
        tp->n = 0;
        for (int k = 0; k < n; ++k)
            if (z[k] > 1e-9 * L && (tp->n == 0 || z[k] - tp->z[tp->n - 1] > 1e-6 * L)) tp->z[tp->n++] = z[k];
        tp->offset = off;
        off += tp->n;
    }
    d->n_samples = off;
}

/* Index of height h in a tower's samples (the nearest). */
int view_tower_sample_index(const view_tower_plan *tp, double h)
{
    int best = 0;
    for (int k = 1; k < tp->n; ++k)
        if (fabs(tp->z[k] - h) < fabs(tp->z[best] - h)) best = k;
    return best;
}

/* The horizontal deflection of every tower at its sample heights for the pose and tensions of a row:
 * superposition of the cantilever's influence (cdpr_cantilever_influence, eq. 7) of each cable's pull,
 * the tension along the cable's horizontal direction towards the platform (a sagging cable's horizontal
 * tension H from sag_shapes), as the plant loads the tower. out has 2 * n_samples entries (dx, dy). Returns the largest |tip - recorded| (m). */
static double tower_shapes(view_data *d, const double *v, double *out)
{
    const cdpr_model *m = d->model;
    cdpr_pose pose = {cdpr_v3(v[d->c.pose[0]], v[d->c.pose[1]], v[d->c.pose[2]]),
                      {v[d->c.pose[3]], v[d->c.pose[4]], v[d->c.pose[5]]}};
    cdpr_cable_vectors(m, pose, d->lvec, NULL); /* eq. 1: from the platform's anchors to the towers' */
    double worst = 0.0;
    for (int j = 0; j < m->n_towers; ++j) {
        const cdpr_tower *tw = &m->towers[j];
        const view_tower_plan *tp = &d->towers[j];
        double *o = out + 2 * tp->offset;
        for (int s = 0; s < tp->n; ++s) {
            double dx = 0.0, dy = 0.0;
            for (int a = 0; a < tw->n_cables && isfinite(tw->EI); ++a) {
                int i = tw->cables[a];
                double L = cdpr_v3_norm(d->lvec[i]), T = v[d->c.tension[i]];
                double c = cdpr_cantilever_influence(tw->EI, tp->z[s], m->cables[i].def.height);
                if (m->cables[i].has_pulley && !(m->cables[i].weight > 0.0)) { /* the resultant of both segments */
                    cdpr_pulley_run run = cdpr_pulley_geometry(&m->cables[i], m->cables[i].proximal, d->anchor[i]);
                    cdpr_vec3 pull = cdpr_pulley_pull(&run);
                    dx += c * T * pull.x;
                    dy += c * T * pull.y;
                    continue;
                }
                if (m->cables[i].weight > 0.0) { /* a catenary: its horizontal tension H, along the chord's plan (over
                                                  * a pulley its winch is on the axis: the tower carries H alone) */
                    double span = hypot(d->lvec[i].x, d->lvec[i].y), H = d->sag_H[i];
                    if (span > 0.0) {
                        dx -= c * H * d->lvec[i].x / span;
                        dy -= c * H * d->lvec[i].y / span;
                    }
                    continue;
                }
                dx -= c * T * d->lvec[i].x / L;
                dy -= c * T * d->lvec[i].y / L;
            }
            o[2 * s] = dx;
            o[2 * s + 1] = dy;
        }
        double tip = hypot(o[2 * (tp->n - 1)], o[2 * (tp->n - 1) + 1]);
        double diff = fabs(tip - v[d->c.defl[j]]);
        if (diff > worst) worst = diff;
    }
    return worst;
}

/* The platform's anchors (world) at the row's recorded pose, into d->anchor. */
static void platform_anchors(view_data *d, const double *v)
{
    cdpr_vec3 p = cdpr_v3(v[d->c.pose[0]], v[d->c.pose[1]], v[d->c.pose[2]]);
    cdpr_mat3 R = cdpr_m3_from_rpy(v[d->c.pose[3]], v[d->c.pose[4]], v[d->c.pose[5]]);
    for (int i = 0; i < d->model->n_cables; ++i) d->anchor[i] = cdpr_v3_add(p, cdpr_m3_mul_v(R, d->model->cables[i].def.distal));
}

/* Over a pulley the rope leaves from its exit point, which moves with the platform: its offset from the entry point
 * (the anchor the page draws, deflected with its tower) at the row's pose, by the plant's geometry
 * (cdpr_pulley_geometry) from the platform's anchors (d->anchor); 0 for a point anchor. out has 3 n_cables
 * entries. */
static void exit_points(const view_data *d, double *out)
{
    const cdpr_model *m = d->model;
    for (int i = 0; i < m->n_cables; ++i) {
        const cdpr_cable *c = &m->cables[i];
        cdpr_vec3 o = cdpr_v3(0, 0, 0);
        if (c->has_pulley) o = cdpr_v3_sub(cdpr_pulley_geometry(c, c->proximal, d->anchor[i]).exit, c->proximal);
        out[3 * i] = o.x;
        out[3 * i + 1] = o.y;
        out[3 * i + 2] = o.z;
    }
}

/* A sagging rope hangs below its chord: its shape at the row, in VIEW_SAG_POINTS points at equal steps of rest
 * length, each as (df, dz): the fraction f of the way along the chord from the platform's anchor (horizontally),
 * stored as df = f - k / (VIEW_SAG_POINTS + 1) for the k-th point (small: fewer digits in the page), and the height
 * dz (m) of the rope above the chord there. The page puts them on the chord it draws, so the shape
 * follows its anchors (deflected towers, exaggerated errors) while its sag is drawn to scale. The catenary is the
 * plant's (cdpr_catenary_solve) at rest with the row's rest length, in the vertical plane from the platform's anchor
 * to the proximal anchor (or the pulley's exit point), over the chord of that angle whose catenary carries the
 * row's tension at the platform (cdpr_catenary_chord_for_tension); over a pulley the free segment's catenary, with the
 * run's rest length less the winch segment's and wrap's, over the chord to its tangent exit point
 * (cdpr_pulley_sag_chord_for_tension). It is warm-started from the previous frame. A rope straight
 * or vertical, or slack, or whose catenary does not solve is drawn along its chord (dz = 0); the last is counted. */
static void sag_shapes(view_data *d, const double *v, const double *exit, double *out)
{
    const cdpr_model *m = d->model;
    for (int i = 0; i < m->n_cables; ++i) {
        const cdpr_cable *c = &m->cables[i];
        double *o = out + 2 * VIEW_SAG_POINTS * i;
        d->sag_H[i] = 0.0;
        for (int k = 0; k < VIEW_SAG_POINTS; ++k) {
            o[2 * k] = 0.0;
            o[2 * k + 1] = 0.0;
        }
        if (!(c->weight > 0.0)) continue;
        cdpr_vec3 A = d->anchor[i], B = c->proximal;
        if (exit) B = cdpr_v3_add(B, cdpr_v3(exit[3 * i], exit[3 * i + 1], exit[3 * i + 2]));
        double span = hypot(B.x - A.x, B.y - A.y), rise = B.z - A.z, l0 = v[d->c.rest[i]], T = v[d->c.tension[i]];
        if (!(span > 1e-9) || !(l0 > 0.0) || !(T > 0.0)) continue;
        if (c->has_pulley) { /* the free segment's catenary: its share of the run's rest length, to its tangent exit */
            cdpr_pulley_chord ch;
            if (cdpr_pulley_sag_chord_for_tension(c, c->proximal, A, l0, T, &ch, &l0, NULL, NULL) != 0) {
                d->sag_unsolved++;
                continue;
            }
            span = ch.span;
            rise = ch.rise;
        }
        /* the chord that carries the row's tension at the chord's angle: the tower's bending shortens the chord
         * by millimetres, which a taut sagging rope feels as a large change of tension */
        double C, phi, theta = atan2(rise, span);
        if (cdpr_catenary_chord_for_tension(&c->law, c->weight, l0, T, theta, &C, &phi) == 0) {
            span = C * cos(theta);
            rise = C * sin(theta);
        }
        cdpr_catenary_solution x;
        if (cdpr_catenary_solve(&c->law, c->weight, l0, span, rise, NULL, &d->sag_memory[i], &x, NULL) < 0) {
            d->sag_unsolved++;
            continue;
        }
        if (!(x.H > 0.0)) continue;
        d->sag_H[i] = x.H;
        for (int k = 0; k < VIEW_SAG_POINTS; ++k) {
            double px, pz;
            cdpr_catenary_point(c->weight, l0, &x, l0 * (k + 1.0) / (VIEW_SAG_POINTS + 1.0), &px, &pz);
            o[2 * k] = px / span - (k + 1.0) / (VIEW_SAG_POINTS + 1.0);
            o[2 * k + 1] = pz - px / span * rise;
        }
    }
}

/* ---- the platform's drawing ---- */

/* The solid of the platform's mass and inertia (about its centre of mass, platform axes): a cylinder
 * about z when I_xx = I_yy, a box otherwise; the anchors' bounding box when the tensor is not diagonal
 * or not that of a solid. The loader turns a scenario's `shape` into this tensor and keeps no shape. */
static void platform_solid(view_data *d)
{
    const cdpr_model *m = d->model;
    const double *I = m->platform.inertia.m;
    double mass = m->platform.mass, tr = I[0] + I[4] + I[8];
    double off = fabs(I[1]) + fabs(I[2]) + fabs(I[5]);
    view_solid *s = &d->solid;
    s->center = m->platform.com;
    if (mass > 0.0 && tr > 0.0 && off <= 1e-9 * tr) {
        if (fabs(I[0] - I[4]) <= 1e-9 * tr) {
            double r2 = 2.0 * I[8] / mass, h2 = 12.0 * I[0] / mass - 3.0 * r2;
            if (r2 > 0.0) {
                s->kind = VIEW_SOLID_CYLINDER;
                s->radius = sqrt(r2);
                s->size[2] = h2 > 0.0025 * r2 ? sqrt(h2) : 0.05 * s->radius;
                return;
            }
        } else {
            double q[3] = {6.0 * (I[4] + I[8] - I[0]) / mass, 6.0 * (I[0] + I[8] - I[4]) / mass,
                           6.0 * (I[0] + I[4] - I[8]) / mass};
            if (q[0] > 0.0 && q[1] > 0.0 && q[2] >= 0.0) {
                s->kind = VIEW_SOLID_BOX;
                for (int k = 0; k < 3; ++k) s->size[k] = sqrt(q[k]);
                double big = fmax(s->size[0], fmax(s->size[1], s->size[2]));
                for (int k = 0; k < 3; ++k) s->size[k] = fmax(s->size[k], 0.05 * big);
                return;
            }
        }
    }
    /* the anchors' bounding box */
    cdpr_vec3 lo = m->cables[0].def.distal, hi = lo;
    for (int i = 1; i < m->n_cables; ++i) {
        cdpr_vec3 p = m->cables[i].def.distal;
        lo = cdpr_v3(fmin(lo.x, p.x), fmin(lo.y, p.y), fmin(lo.z, p.z));
        hi = cdpr_v3(fmax(hi.x, p.x), fmax(hi.y, p.y), fmax(hi.z, p.z));
    }
    s->kind = VIEW_SOLID_ANCHORS;
    s->center = cdpr_v3_scale(cdpr_v3_add(lo, hi), 0.5);
    s->size[0] = fmax(hi.x - lo.x, 0.1);
    s->size[1] = fmax(hi.y - lo.y, 0.1);
    s->size[2] = fmax(hi.z - lo.z, 0.1);
}

/* ---- loading ---- */

void view_data_free(view_data *d)
{
    if (d->names)
        for (int k = 0; k < d->n_cols; ++k) free(d->names[k]);
    free(d->names);
    free(d->c.tension);
    free(d->c.defl);
    free(d->c.rest);
    free(d->sag_memory);
    free(d->sag_H);
    free(d->anchor);
    free(d->towers);
    free(d->lvec);
    free(d->frames);
    free(d->bucket_min);
    free(d->bucket_max);
    free(d->summary_json);
    free(d->error_text);
    cdpr_model_destroy(d->model);
    if (d->sc_loaded) cdpr_scenario_free(&d->sc);
    memset(d, 0, sizeof *d);
}

/* Reads a whole small text file (NULL if absent or unreadable). */
static char *read_text(const char *path, size_t limit)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *buf = malloc(limit + 1);
    size_t n = buf ? fread(buf, 1, limit + 1, f) : 0;
    fclose(f);
    if (!buf || n > limit) { free(buf); return NULL; }
    buf[n] = 0;
    return buf;
}

static int load_robot(view_data *d, const char *dir, const char *who)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/resolved.yaml", dir);
    if (access(path, F_OK) != 0) {
        fprintf(stderr, "%s: %s: missing (the robot of the run is read from it; is %s the output directory of "
                        "`cdpr run`?)\n", who, path, dir);
        return -1;
    }
    if (cli_load_scenario(path, NULL, 0, &d->sc) != CLI_OK) return -1;
    d->sc_loaded = 1;
    cli_world w;
    if (cli_build_world(&d->sc, &w) != CLI_OK) return -1;
    d->model = w.model;
    w.model = NULL;
    cli_free_world(&w);
    return 0;
}

/* Frame layout: t, ref[6], err[6], tension[n_cables], deflection[2 n_samples], wind[3], damper, with pulleys
 * exit[3 n_cables], with sagging cables sag[2 VIEW_SAG_POINTS n_cables]. */
static void plan_frames(view_data *d, int max_frames)
{
    /* every stride-th row and the last: at most max_frames */
    d->stride = d->rows > 1 ? (d->rows - 1 + max_frames - 2) / (max_frames - 1) : 1;
    if (d->stride < 1) d->stride = 1;
    d->n_frames = (int)((d->rows - 1) / d->stride + 1);
    if ((d->rows - 1) % d->stride != 0) d->n_frames++; /* always end on the last row */
    d->off_ref = 1;
    d->off_err = 7;
    d->off_tension = 13;
    d->off_defl = d->off_tension + d->model->n_cables;
    d->off_wind = d->off_defl + 2 * d->n_samples;
    d->off_damper = d->off_wind + 3;
    d->off_exit = d->off_damper + 1;
    for (int i = 0; i < d->model->n_cables; ++i) d->has_sag |= d->model->cables[i].weight > 0.0;
    d->off_sag = d->off_exit + (d->model->n_pulleys > 0 ? 3 * d->model->n_cables : 0);
    d->width = d->off_sag + (d->has_sag ? 2 * VIEW_SAG_POINTS * d->model->n_cables : 0);
    d->n_buckets = d->rows < VIEW_PLOT_BUCKETS ? (int)d->rows : VIEW_PLOT_BUCKETS;
}

static void record_frame(view_data *d, int fi, const double *v)
{
    double *fr = d->frames + (size_t)fi * (size_t)d->width;
    fr[0] = v[d->c.t];
    for (int k = 0; k < 6; ++k) {
        fr[d->off_ref + k] = v[d->c.ref[k]];
        fr[d->off_err + k] = v[d->c.err[k]];
    }
    for (int i = 0; i < d->model->n_cables; ++i) fr[d->off_tension + i] = v[d->c.tension[i]];
    platform_anchors(d, v);
    if (d->model->n_pulleys > 0) exit_points(d, fr + d->off_exit);
    if (d->has_sag) sag_shapes(d, v, d->model->n_pulleys > 0 ? fr + d->off_exit : NULL, fr + d->off_sag);
    double diff = tower_shapes(d, v, fr + d->off_defl); /* a sagging cable loads its tower with the H just solved */
    if (diff > d->defl_check) d->defl_check = diff;
    for (int k = 0; k < 3; ++k) fr[d->off_wind + k] = d->c.wind[k] >= 0 ? v[d->c.wind[k]] : 0.0;
    fr[d->off_damper] = d->c.damper >= 0 ? v[d->c.damper] : 0.0;
}

/* Running maxima and the plots' envelopes of one row. */
static void track_row(view_data *d, long r, const double *v)
{
    const cdpr_model *m = d->model;
    for (int i = 0; i < m->n_cables; ++i) d->tension_max = fmax(d->tension_max, v[d->c.tension[i]]);
    for (int j = 0; j < m->n_towers; ++j) d->defl_max = fmax(d->defl_max, v[d->c.defl[j]]);
    double e = sqrt(v[d->c.err[0]] * v[d->c.err[0]] + v[d->c.err[1]] * v[d->c.err[1]] + v[d->c.err[2]] * v[d->c.err[2]]);
    d->err_pos_max = fmax(d->err_pos_max, e);
    if (d->c.wind[0] >= 0 && d->c.wind[1] >= 0 && d->c.wind[2] >= 0) {
        double w = sqrt(v[d->c.wind[0]] * v[d->c.wind[0]] + v[d->c.wind[1]] * v[d->c.wind[1]] + v[d->c.wind[2]] * v[d->c.wind[2]]);
        if (isfinite(w)) d->wind_max = fmax(d->wind_max, w);
    }
    if (d->c.damper >= 0 && isfinite(v[d->c.damper]) && v[d->c.damper] != 0.0) d->has_damper_motion = 1;
    /* plots: e_z, roll, pitch, yaw errors */
    int cols[VIEW_N_SERIES] = {d->c.err[2], d->c.err[3], d->c.err[4], d->c.err[5]};
    long b = (long)((double)r * d->n_buckets / (double)d->rows);
    if (b >= d->n_buckets) b = d->n_buckets - 1;
    for (int s = 0; s < VIEW_N_SERIES; ++s) {
        double x = v[cols[s]];
        double *lo = &d->bucket_min[s * d->n_buckets + b], *hi = &d->bucket_max[s * d->n_buckets + b];
        if (d->bucket_rows[b] == 0 || x < *lo) *lo = x;
        if (d->bucket_rows[b] == 0 || x > *hi) *hi = x;
    }
    d->bucket_rows[b]++;
}

static int read_rows(view_data *d, FILE *f, const char *who)
{
    double *v = malloc(sizeof(double) * (size_t)d->n_cols);
    d->frames = malloc(sizeof(double) * (size_t)d->n_frames * (size_t)d->width);
    d->bucket_min = calloc((size_t)(VIEW_N_SERIES * d->n_buckets), sizeof(double));
    d->bucket_max = calloc((size_t)(VIEW_N_SERIES * d->n_buckets), sizeof(double));
    d->bucket_rows = calloc((size_t)d->n_buckets, sizeof(long));
    d->lvec = malloc(sizeof(cdpr_vec3) * (size_t)d->model->n_cables);
    d->sag_memory = calloc((size_t)d->model->n_cables, sizeof *d->sag_memory);
    d->sag_H = calloc((size_t)d->model->n_cables, sizeof(double));
    d->anchor = malloc(sizeof(cdpr_vec3) * (size_t)d->model->n_cables);
    char *line = NULL;
    size_t cap = 0;
    int rc = 0, fi = 0;
    if (!v || !d->frames || !d->bucket_min || !d->bucket_max || !d->bucket_rows || !d->lvec || !d->sag_memory || !d->sag_H || !d->anchor) {
        fprintf(stderr, "%s: out of memory\n", who);
        rc = -2;
    }
    double t_prev = -INFINITY;
    for (long r = 0; r < d->rows && rc == 0; ++r) {
        long lineno = r + 2;
        if (getline(&line, &cap, f) <= 0) {
            fprintf(stderr, "%s:%ld: the file changed while it was read\n", d->series, lineno);
            rc = -1;
            break;
        }
        if (parse_row(d, line, lineno, v, who) != 0 || check_finite(d, v, lineno, who) != 0) { rc = -1; break; }
        if (!(v[d->c.t] > t_prev)) {
            fprintf(stderr, "%s:%ld: t: %.10g s does not follow the previous row's %.10g s\n", d->series, lineno,
                    v[d->c.t], t_prev);
            rc = -1;
            break;
        }
        t_prev = v[d->c.t];
        track_row(d, r, v);
        if (r % d->stride == 0 || r == d->rows - 1) record_frame(d, fi++, v);
    }
    free(line);
    free(v);
    free(d->bucket_rows);
    d->bucket_rows = NULL;
    return rc;
}

static void choose_scales(view_data *d, const view_options *o)
{
    const cdpr_model *m = d->model;
    double Lmax = 0.0;
    for (int j = 0; j < m->n_towers; ++j) Lmax = fmax(Lmax, m->towers[j].def.height);
    d->deflection_scale = o->deflection_scale;
    if (!(d->deflection_scale > 0.0)) /* automatic: the largest deflection drawn as 5 % of the tallest tower */
        d->deflection_scale = d->defl_max > 0.0 ? fmin(nice_floor(0.05 * Lmax / d->defl_max), VIEW_MAX_SCALE) : 1.0;
    /* the size of the scene: the anchors and the towers' feet */
    cdpr_vec3 lo = m->cables[0].proximal, hi = lo;
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_vec3 p = m->cables[i].proximal;
        lo = cdpr_v3(fmin(lo.x, p.x), fmin(lo.y, p.y), fmin(lo.z, p.z));
        hi = cdpr_v3(fmax(hi.x, p.x), fmax(hi.y, p.y), fmax(hi.z, p.z));
    }
    for (int j = 0; j < m->n_towers; ++j) {
        cdpr_vec3 p = m->towers[j].def.base;
        lo = cdpr_v3(fmin(lo.x, p.x), fmin(lo.y, p.y), fmin(lo.z, p.z));
        hi = cdpr_v3(fmax(hi.x, p.x), fmax(hi.y, p.y), fmax(hi.z, p.z));
    }
    d->span = cdpr_v3_norm(cdpr_v3_sub(hi, lo));
    d->error_scale = o->error_scale;
    if (!(d->error_scale > 0.0)) /* automatic: the largest position error drawn as 4 % of the scene, at most x1000 */
        d->error_scale = d->err_pos_max > 0.0 ? fmin(nice_floor(0.04 * d->span / d->err_pos_max), 1000.0) : 1.0;
}

int view_load(view_data *d, const char *dir, const view_options *o, const char *who)
{
    memset(d, 0, sizeof *d);
    snprintf(d->dir, sizeof d->dir, "%s", dir);
    snprintf(d->series, sizeof d->series, "%s/timeseries.csv", dir);
    if (access(d->series, F_OK) != 0) {
        snprintf(d->series, sizeof d->series, "%s/timeseries.csv.partial", dir);
        if (access(d->series, F_OK) != 0) {
            fprintf(stderr, "%s: %s: no timeseries.csv (is it the output directory of `cdpr run`?)\n", who, dir);
            return -1;
        }
        d->partial = 1;
    }
    if (load_robot(d, dir, who) != 0) return -1;
    FILE *f = fopen(d->series, "r");
    if (!f) {
        fprintf(stderr, "%s: %s: cannot read: %s\n", who, d->series, strerror(errno));
        return -1;
    }
    int rc = read_header(d, f, who) == 0 && map_columns(d, who) == 0 ? 0 : -1;
    if (rc == 0) {
        d->rows = count_rows(f);
        if (d->rows <= 0) {
            fprintf(stderr, "%s: %s: no rows\n", who, d->series);
            rc = -1;
        }
    }
    if (rc == 0) {
        rewind(f);
        char *skip = NULL;
        size_t cap = 0;
        rc = getline(&skip, &cap, f) > 0 ? 0 : -1;
        free(skip);
    }
    if (rc == 0) {
        d->towers = calloc((size_t)d->model->n_towers + 1, sizeof *d->towers);
        if (!d->towers) rc = -2;
    }
    if (rc == 0) {
        plan_tower_samples(d);
        plan_frames(d, o->max_frames);
        rc = read_rows(d, f, who);
    }
    fclose(f);
    if (rc != 0) return rc;
    platform_solid(d);
    choose_scales(d, o);
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    d->summary_json = read_text(path, 1 << 20);
    snprintf(path, sizeof path, "%s/error.txt", dir);
    d->error_text = d->partial ? read_text(path, 4096) : NULL;
    return 0;
}

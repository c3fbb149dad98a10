/* interference.c — cable-cable and cable-platform distances (cdpr/interference.h). */
#include "cdpr/interference.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NMAX 64
#define PMAX 64

typedef struct plane {
    cdpr_vec3 n; /* outward unit normal, platform frame */
    double d;    /* n . x <= d inside */
} plane;

struct cdpr_interference {
    const cdpr_model *model;
    int n;
    double radius[NMAX];     /* m, cable radius sqrt(S / pi) */
    double clearance;        /* m */
    int n_pairs;
    int pairs[NMAX * (NMAX - 1) / 2][2];
    int n_points;
    cdpr_vec3 points[PMAX];  /* platform frame */
    int n_planes;
    plane planes[4 * PMAX * PMAX];
    int own[NMAX][PMAX];     /* own[i][k] = 1 when point k is cable i's anchor (excluded from its clearance) */
};

static double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

double cdpr_segment_distance(cdpr_vec3 p0, cdpr_vec3 p1, cdpr_vec3 q0, cdpr_vec3 q1, double *s_out, double *t_out)
{
    cdpr_vec3 d1 = cdpr_v3_sub(p1, p0), d2 = cdpr_v3_sub(q1, q0), r = cdpr_v3_sub(p0, q0);
    double a = cdpr_v3_dot(d1, d1), e = cdpr_v3_dot(d2, d2), f = cdpr_v3_dot(d2, r);
    double s, t;
    const double eps = 1e-300;
    if (a <= eps && e <= eps) s = t = 0.0;
    else if (a <= eps) {
        s = 0.0;
        t = clamp01(f / e);
    } else {
        double c = cdpr_v3_dot(d1, r);
        if (e <= eps) {
            t = 0.0;
            s = clamp01(-c / a);
        } else {
            /* the closest points of the two lines, clamped to the segments one after the other */
            double b = cdpr_v3_dot(d1, d2), denom = a * e - b * b;
            s = denom > 1e-14 * a * e ? clamp01((b * f - c * e) / denom) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = clamp01(-c / a);
            } else if (t > 1.0) {
                t = 1.0;
                s = clamp01((b - c) / a);
            }
        }
    }
    if (s_out) *s_out = s;
    if (t_out) *t_out = t;
    cdpr_vec3 cp = cdpr_v3_axpy(p0, s, d1), cq = cdpr_v3_axpy(q0, t, d2);
    return cdpr_v3_norm(cdpr_v3_sub(cp, cq));
}

/* the distance of point x from the segment [p0, p1] */
static double point_segment(cdpr_vec3 x, cdpr_vec3 p0, cdpr_vec3 p1)
{
    cdpr_vec3 d = cdpr_v3_sub(p1, p0);
    double dd = cdpr_v3_dot(d, d);
    double s = dd > 0.0 ? clamp01(cdpr_v3_dot(cdpr_v3_sub(x, p0), d) / dd) : 0.0;
    return cdpr_v3_norm(cdpr_v3_sub(x, cdpr_v3_axpy(p0, s, d)));
}

/* The hull's bounding planes: the planes through three points with every point on one side; for a flat
 * set also the planes through two points perpendicular to the set's plane (its edges). */
static void hull_planes(cdpr_interference *itf)
{
    int np = itf->n_points;
    const cdpr_vec3 *P = itf->points;
    double size = 0.0;
    for (int i = 0; i < np; ++i)
        for (int j = i + 1; j < np; ++j) size = fmax(size, cdpr_v3_norm(cdpr_v3_sub(P[i], P[j])));
    double tol = 1e-9 * (size > 0.0 ? size : 1.0);
    itf->n_planes = 0;
    int flat = 1;
    cdpr_vec3 flat_n = cdpr_v3(0, 0, 0);
    for (int i = 0; i < np; ++i)
        for (int j = i + 1; j < np; ++j)
            for (int k = j + 1; k < np; ++k) {
                cdpr_vec3 n = cdpr_v3_cross(cdpr_v3_sub(P[j], P[i]), cdpr_v3_sub(P[k], P[i]));
                double nn = cdpr_v3_norm(n);
                if (!(nn > tol * size)) continue;
                n = cdpr_v3_scale(n, 1.0 / nn);
                double d = cdpr_v3_dot(n, P[i]);
                int above = 0, below = 0;
                for (int q = 0; q < np; ++q) {
                    double s = cdpr_v3_dot(n, P[q]) - d;
                    if (s > tol) ++above;
                    if (s < -tol) ++below;
                }
                if (above && below) {
                    flat = 0;
                    continue;
                }
                if (above || below) flat = 0;
                else flat_n = n;
                for (int sgn = -1; sgn <= 1; sgn += 2) {
                    if ((sgn > 0 && above) || (sgn < 0 && below)) continue;
                    plane pl = {cdpr_v3_scale(n, sgn), sgn * d};
                    int dup = 0;
                    for (int q = 0; q < itf->n_planes && !dup; ++q)
                        dup = cdpr_v3_dot(itf->planes[q].n, pl.n) > 1.0 - 1e-12 && fabs(itf->planes[q].d - pl.d) < tol;
                    if (!dup && itf->n_planes < (int)(sizeof itf->planes / sizeof itf->planes[0])) itf->planes[itf->n_planes++] = pl;
                }
            }
    if (!flat || itf->n_planes == 0) return;
    /* a flat body: add its edges' planes */
    for (int i = 0; i < np; ++i)
        for (int j = i + 1; j < np; ++j) {
            cdpr_vec3 n = cdpr_v3_cross(cdpr_v3_sub(P[j], P[i]), flat_n);
            double nn = cdpr_v3_norm(n);
            if (!(nn > tol)) continue;
            n = cdpr_v3_scale(n, 1.0 / nn);
            double d = cdpr_v3_dot(n, P[i]);
            int above = 0, below = 0;
            for (int q = 0; q < np; ++q) {
                double s = cdpr_v3_dot(n, P[q]) - d;
                if (s > tol) ++above;
                if (s < -tol) ++below;
            }
            if (above && below) continue;
            plane pl = {above ? cdpr_v3_scale(n, -1.0) : n, above ? -d : d};
            if (itf->n_planes < (int)(sizeof itf->planes / sizeof itf->planes[0])) itf->planes[itf->n_planes++] = pl;
        }
}

cdpr_status cdpr_interference_create(const cdpr_model *m, const cdpr_vec3 *body, int n_body, double clearance,
                                     cdpr_interference **out, char *err, size_t err_size)
{
    *out = NULL;
    int n = m->n_cables;
    if (n > NMAX) {
        snprintf(err, err_size, "robot.cables: the interference check handles at most %d cables", NMAX);
        return CDPR_ERR_INPUT;
    }
    if (!(clearance >= 0.0) || !isfinite(clearance)) {
        snprintf(err, err_size, "clearance: must be a finite distance >= 0 m");
        return CDPR_ERR_INPUT;
    }
    if (body && n_body > PMAX) {
        snprintf(err, err_size, "platform points: at most %d", PMAX);
        return CDPR_ERR_INPUT;
    }
    cdpr_interference *itf = calloc(1, sizeof *itf);
    if (!itf) {
        snprintf(err, err_size, "out of memory");
        return CDPR_ERR_NOMEM;
    }
    itf->model = m;
    itf->n = n;
    itf->clearance = clearance;
    for (int i = 0; i < n; ++i) itf->radius[i] = 0.5 * cdpr_cable_diameter(fmax(m->cables[i].def.area, 0.0));
    /* pairs that share no anchor point */
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            double dp = cdpr_v3_norm(cdpr_v3_sub(m->cables[i].proximal, m->cables[j].proximal));
            double dd = cdpr_v3_norm(cdpr_v3_sub(m->cables[i].def.distal, m->cables[j].def.distal));
            if (dp < 1e-9 || dd < 1e-9) continue;
            itf->pairs[itf->n_pairs][0] = i;
            itf->pairs[itf->n_pairs][1] = j;
            itf->n_pairs++;
        }
    /* the platform's points: given, or the distal anchors (duplicates merged) */
    if (body && n_body > 0)
        for (int k = 0; k < n_body; ++k) itf->points[itf->n_points++] = body[k];
    else
        for (int i = 0; i < n && itf->n_points < PMAX; ++i) {
            int dup = 0;
            for (int k = 0; k < itf->n_points && !dup; ++k)
                dup = cdpr_v3_norm(cdpr_v3_sub(itf->points[k], m->cables[i].def.distal)) < 1e-9;
            if (!dup) itf->points[itf->n_points++] = m->cables[i].def.distal;
        }
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < itf->n_points; ++k)
            itf->own[i][k] = cdpr_v3_norm(cdpr_v3_sub(itf->points[k], m->cables[i].def.distal)) < 1e-9;
    hull_planes(itf);
    *out = itf;
    return CDPR_OK;
}

void cdpr_interference_destroy(cdpr_interference *itf) { free(itf); }

/* the part of [p0, p1] (platform frame) inside the hull, as a length (m); 0 when it only touches */
static double inside_length(const cdpr_interference *itf, cdpr_vec3 p0, cdpr_vec3 p1)
{
    if (itf->n_planes == 0) return 0.0;
    double t0 = 0.0, t1 = 1.0;
    cdpr_vec3 d = cdpr_v3_sub(p1, p0);
    for (int k = 0; k < itf->n_planes; ++k) {
        const plane *pl = &itf->planes[k];
        double num = pl->d - cdpr_v3_dot(pl->n, p0), den = cdpr_v3_dot(pl->n, d);
        if (den == 0.0) {
            if (num < 0.0) return 0.0;
            continue;
        }
        double t = num / den;
        if (den < 0.0) t0 = fmax(t0, t);
        else t1 = fmin(t1, t);
        if (t0 > t1) return 0.0;
    }
    return (t1 - t0) * cdpr_v3_norm(d);
}

/* ---- sagging cables: curves ----
 *
 * A curve is a cable's axis c(s), s in [0, smax]: the straight segment A + s (P - A) (smax 1), or a catenary's
 * point at rest-length coordinate s (smax l0) mapped from its plane (px, pz) to the world as
 * A + a px e_h + (pz + b px) e_z, with a = span / Lx and b = (rise - Lz) / Lx so that s = l0 lands on P (Lx, Lz the
 * catenary's own end). Its derivative's direction is the rope's tangent (H, V + w s) / T(s) mapped the same way;
 * its length, 1 per m of rest length, leaves out the strain (1e-4 or so), which moves no stationary point. */
#define NSEG CDPR_INTERFERENCE_SEGMENTS

typedef struct curve {
    cdpr_vec3 A, P;         /* ends, world */
    int sag;                /* 1: catenary, 0: straight */
    double w, smax, a, b;   /* N/m, parameter range, the map's scale and shear */
    cdpr_catenary_solution x;
    cdpr_vec3 eh;           /* horizontal unit from A toward P */
    double sag_depth;       /* m, the largest vertical drop below the chord (0 straight) */
    double dev;             /* m, bound on the polyline's distance from the curve */
    cdpr_vec3 poly[NSEG + 1]; /* the curve at NSEG equal steps of s (sagging only) */
} curve;

static cdpr_vec3 curve_point(const curve *c, double s, cdpr_vec3 *d)
{
    if (!c->sag) {
        cdpr_vec3 u = cdpr_v3_sub(c->P, c->A);
        if (d) *d = u;
        return cdpr_v3_axpy(c->A, s, u);
    }
    double px, pz;
    cdpr_catenary_point(c->w, c->smax, &c->x, s, &px, &pz);
    if (d) {
        double q = c->x.V + c->w * s, T = sqrt(c->x.H * c->x.H + q * q), tx = c->x.H / T, tz = q / T;
        *d = cdpr_v3_axpy(cdpr_v3_scale(c->eh, c->a * tx), tz + c->b * tx, cdpr_v3(0, 0, 1));
    }
    return cdpr_v3_axpy(cdpr_v3_axpy(c->A, c->a * px, c->eh), pz + c->b * px, cdpr_v3(0, 0, 1));
}

/* Sets up cable i's curve from A to P; the catenary when shape is valid and the chord not vertical. */
static void curve_setup(curve *c, const cdpr_cable *cab, cdpr_vec3 A, cdpr_vec3 P, const cdpr_cable_shape *shape)
{
    c->A = A;
    c->P = P;
    c->sag = 0;
    c->smax = 1.0;
    c->sag_depth = c->dev = 0.0;
    if (!shape || !shape->valid || !(shape->l0 > 0.0) || !(shape->x.H > 0.0) || !(cab->weight > 0.0)) return;
    cdpr_vec3 dx = cdpr_v3_sub(P, A);
    double span = sqrt(dx.x * dx.x + dx.y * dx.y);
    if (!(span > 1e-12 * (1.0 + fabs(dx.z)))) return; /* a vertical rope hangs straight */
    double Lx, Lz;
    cdpr_catenary_point(cab->weight, shape->l0, &shape->x, shape->l0, &Lx, &Lz);
    if (!(Lx > 0.0) || !isfinite(Lz)) return;
    c->sag = 1;
    c->w = cab->weight;
    c->smax = shape->l0;
    c->x = shape->x;
    c->eh = cdpr_v3(dx.x / span, dx.y / span, 0.0);
    c->a = span / Lx;
    c->b = (dx.z - Lz) / Lx;
    c->sag_depth = cdpr_catenary_sag(c->w, c->smax, &c->x, Lx, Lz);
    /* a polyline step h off a curve of curvature at most w / H (at the rope's lowest tension) by kappa h^2 / 8;
     * twice that for the map's scale and shear and the strain */
    double h = c->smax / NSEG;
    c->dev = 2.0 * fmax(c->a, 1.0) * (1.0 + fabs(c->b)) * (c->w / c->x.H) * h * h / 8.0;
    for (int k = 0; k <= NSEG; ++k) c->poly[k] = curve_point(c, c->smax * k / NSEG, NULL);
    c->poly[0] = A;
    c->poly[NSEG] = P;
}

static double sq(cdpr_vec3 v) { return cdpr_v3_dot(v, v); }

static double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* The local minimum of |ci(s) - cj(t)| from (s, t) by Gauss-Newton on the two parameters within their ranges,
 * each step halved until it lowers the distance. Returns the distance; s, t and the two points updated. */
static double refine_pair(const curve *ci, const curve *cj, double *s_io, double *t_io, cdpr_vec3 *pa, cdpr_vec3 *pb)
{
    double s = *s_io, t = *t_io;
    cdpr_vec3 di, dj, a = curve_point(ci, s, &di), b = curve_point(cj, t, &dj);
    double f = sq(cdpr_v3_sub(a, b));
    for (int it = 0; it < 60; ++it) {
        cdpr_vec3 r = cdpr_v3_sub(a, b);
        /* minimise |r + di ds - dj dt|^2: the normal equations, a variable at its bound and pushed out held there */
        double A11 = sq(di), A12 = -cdpr_v3_dot(di, dj), A22 = sq(dj), g1 = -cdpr_v3_dot(di, r), g2 = cdpr_v3_dot(dj, r);
        int free_s = !((s <= 0.0 && g1 < 0.0) || (s >= ci->smax && g1 > 0.0));
        int free_t = !((t <= 0.0 && g2 < 0.0) || (t >= cj->smax && g2 > 0.0));
        double ds = 0.0, dt = 0.0, det = A11 * A22 - A12 * A12;
        if (free_s && free_t && det > 1e-14 * A11 * A22) {
            ds = (g1 * A22 - g2 * A12) / det;
            dt = (A11 * g2 - A12 * g1) / det;
        } else if (free_s && A11 > 0.0) {
            ds = g1 / A11;
        } else if (free_t && A22 > 0.0) {
            dt = g2 / A22;
        }
        double frac = 1.0, fn = f;
        cdpr_vec3 an = a, bn = b, dni = di, dnj = dj;
        double sn = s, tn = t;
        for (int half = 0; half < 40; ++half, frac *= 0.5) {
            sn = clampd(s + frac * ds, 0.0, ci->smax);
            tn = clampd(t + frac * dt, 0.0, cj->smax);
            an = curve_point(ci, sn, &dni);
            bn = curve_point(cj, tn, &dnj);
            fn = sq(cdpr_v3_sub(an, bn));
            if (fn <= f) break;
        }
        if (!(fn <= f)) break;
        double moved = fabs(sn - s) / ci->smax + fabs(tn - t) / cj->smax;
        s = sn, t = tn, a = an, b = bn, di = dni, dj = dnj;
        int done = moved <= 1e-13 || fn >= f * (1.0 - 1e-15);
        f = fn;
        if (done) break;
    }
    *s_io = s;
    *t_io = t;
    *pa = a;
    *pb = b;
    return sqrt(f);
}

/* The polyline of a curve: its vertices (NSEG + 1, or the two ends of a straight one). */
static int polyline(const curve *c, const cdpr_vec3 **v, cdpr_vec3 ends[2])
{
    if (c->sag) {
        *v = c->poly;
        return NSEG;
    }
    ends[0] = c->A;
    ends[1] = c->P;
    *v = ends;
    return 1;
}

#define MAX_CANDIDATES 6

/* The smallest distance between two curves (one at least sagging): the closest segment pairs of their
 * polylines, every one within the polylines' bound of the best (at most MAX_CANDIDATES, the closest first),
 * refined on the curves. where: midway between the closest points. */
static double curve_distance(const curve *ci, const curve *cj, cdpr_vec3 *where)
{
    cdpr_vec3 ei[2], ej[2];
    const cdpr_vec3 *vi, *vj;
    int ni = polyline(ci, &vi, ei), nj = polyline(cj, &vj, ej);
    double cd[MAX_CANDIDATES], cs[MAX_CANDIDATES], ct[MAX_CANDIDATES];
    int nc = 0;
    double tol = ci->dev + cj->dev;
    for (int k = 0; k < ni; ++k)
        for (int l = 0; l < nj; ++l) {
            double sg, tg, dd = cdpr_segment_distance(vi[k], vi[k + 1], vj[l], vj[l + 1], &sg, &tg);
            if (nc == MAX_CANDIDATES && dd >= cd[nc - 1]) continue;
            if (nc > 0 && dd > cd[0] + tol) continue;
            int q = nc < MAX_CANDIDATES ? nc++ : nc - 1;
            for (; q > 0 && cd[q - 1] > dd; --q) {
                cd[q] = cd[q - 1];
                cs[q] = cs[q - 1];
                ct[q] = ct[q - 1];
            }
            cd[q] = dd;
            cs[q] = (k + sg) * ci->smax / ni;
            ct[q] = (l + tg) * cj->smax / nj;
        }
    double best = (double)INFINITY;
    for (int q = 0; q < nc; ++q) {
        if (cd[q] > cd[0] + tol) break;
        cdpr_vec3 pa, pb;
        double s = cs[q], t = ct[q], d = refine_pair(ci, cj, &s, &t, &pa, &pb);
        if (d < best) {
            best = d;
            *where = cdpr_v3_scale(cdpr_v3_add(pa, pb), 0.5);
        }
    }
    return best;
}

/* The smallest distance of point X from a sagging curve: the closest segments of its polyline, refined. */
static double point_curve(const curve *c, cdpr_vec3 X)
{
    curve pt; /* the point as a straight curve of no length */
    pt.A = pt.P = X;
    pt.sag = 0;
    pt.smax = 1.0;
    pt.dev = pt.sag_depth = 0.0;
    cdpr_vec3 where;
    return curve_distance(c, &pt, &where);
}

int cdpr_cable_shapes_for_tensions(const cdpr_model *m, cdpr_pose pose, const double *T, cdpr_cable_shape *shapes)
{
    int missing = 0;
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_cable_shape *sh = &shapes[i];
        memset(sh, 0, sizeof *sh);
        if (m->cables[i].def.sag != CDPR_SAG_IRVINE) continue;
        sh->l0 = cdpr_sag_cable_pull(m, pose, i, T[i], &sh->x, NULL, NULL);
        sh->valid = isfinite(sh->l0) && sh->l0 > 0.0;
        missing += !sh->valid;
    }
    return missing;
}

int cdpr_cable_shapes_from_plant(const cdpr_model *m, const cdpr_plant_work *w, cdpr_cable_shape *shapes)
{
    int missing = 0;
    for (int i = 0; i < m->n_cables; ++i) {
        cdpr_cable_shape *sh = &shapes[i];
        memset(sh, 0, sizeof *sh);
        if (m->cables[i].def.sag != CDPR_SAG_IRVINE) continue;
        const cdpr_catenary_memory *mem = &w->sag_memory[i];
        sh->valid = mem->valid && w->tension[i] > 0.0;
        if (sh->valid) {
            sh->l0 = mem->p[2];
            sh->x = mem->x;
        }
        missing += !sh->valid;
    }
    return missing;
}

void cdpr_interference_eval(const cdpr_interference *itf, cdpr_pose pose, const cdpr_vec3 *disp,
                            cdpr_interference_result *res)
{
    cdpr_interference_eval_shapes(itf, pose, disp, NULL, res);
}

void cdpr_interference_eval_shapes(const cdpr_interference *itf, cdpr_pose pose, const cdpr_vec3 *disp,
                                   const cdpr_cable_shape *shapes, cdpr_interference_result *res)
{
    const cdpr_model *m = itf->model;
    int n = itf->n;
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    cdpr_vec3 D[NMAX], P[NMAX];
    for (int i = 0; i < n; ++i) {
        D[i] = cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, m->cables[i].def.distal));
        /* a rope over a pulley is straight from the pulley's exit point (cdpr/kinematics.h) */
        P[i] = m->cables[i].has_pulley ? cdpr_pulley_geometry(&m->cables[i], m->cables[i].proximal, D[i]).exit
                                       : m->cables[i].proximal;
        if (disp) P[i] = cdpr_v3_add(P[i], disp[i]);
    }
    res->cable_cable = (double)INFINITY;
    res->pair[0] = res->pair[1] = -1;
    res->where = cdpr_v3(0, 0, 0);
    res->cable_platform = (double)INFINITY;
    res->platform_cable = -1;
    res->contacts = 0;
    res->chords = 0;
    /* the sagging cables' curves (none without shapes: every cable its chord, as before) */
    curve C[NMAX];
    int any_sag = 0;
    for (int i = 0; i < n; ++i) {
        const cdpr_cable *cab = &m->cables[i];
        int sags = cab->def.sag == CDPR_SAG_IRVINE;
        curve_setup(&C[i], cab, D[i], P[i], sags && shapes && !cab->has_pulley ? &shapes[i] : NULL);
        if (C[i].sag) any_sag = 1;
        else if (sags) {
            /* a vertical rope hangs along its chord; any other sagging rope without a curve is an approximation */
            cdpr_vec3 dx = cdpr_v3_sub(P[i], D[i]);
            double span = sqrt(dx.x * dx.x + dx.y * dx.y);
            if (cab->has_pulley || !shapes || !shapes[i].valid || span > 1e-12 * (1.0 + fabs(dx.z))) res->chords++;
        }
    }
    /* an upper bound on the smallest cable-cable distance: every chord point lies within its rope's sag of the rope */
    double ub = (double)INFINITY;
    if (any_sag)
        for (int k = 0; k < itf->n_pairs; ++k) {
            int i = itf->pairs[k][0], j = itf->pairs[k][1];
            double dc = cdpr_segment_distance(D[i], P[i], D[j], P[j], NULL, NULL);
            ub = fmin(ub, dc + C[i].sag_depth + C[j].sag_depth);
        }
    for (int k = 0; k < itf->n_pairs; ++k) {
        int i = itf->pairs[k][0], j = itf->pairs[k][1];
        double s, t, touch = itf->radius[i] + itf->radius[j] + itf->clearance;
        double dist = cdpr_segment_distance(D[i], P[i], D[j], P[j], &s, &t);
        cdpr_vec3 mid;
        if (C[i].sag || C[j].sag) {
            /* the ropes are no closer than their chords less their sags: refine only a pair that may touch or be
             * the closest */
            double lb = dist - C[i].sag_depth - C[j].sag_depth;
            if (!(lb < fmax(touch, fmin(ub, res->cable_cable)))) continue;
            dist = curve_distance(&C[i], &C[j], &mid);
        } else {
            cdpr_vec3 a = cdpr_v3_axpy(D[i], s, cdpr_v3_sub(P[i], D[i])), b = cdpr_v3_axpy(D[j], t, cdpr_v3_sub(P[j], D[j]));
            mid = cdpr_v3_scale(cdpr_v3_add(a, b), 0.5);
        }
        if (dist < touch) res->contacts++;
        if (dist < res->cable_cable) {
            res->cable_cable = dist;
            res->pair[0] = i;
            res->pair[1] = j;
            res->where = mid;
        }
    }
    if (itf->n_points < 2) return;
    for (int i = 0; i < n; ++i) {
        /* the cable in the platform frame */
        cdpr_vec3 a = m->cables[i].def.distal;
        cdpr_vec3 b = cdpr_m3_tmul_v(R, cdpr_v3_sub(P[i], pose.p));
        double L = cdpr_v3_norm(cdpr_v3_sub(b, a));
        double c;
        if (C[i].sag) {
            /* the polyline's part inside the hull, else the hull's points from the curve (world frame) */
            double in = 0.0;
            for (int k = 0; k < NSEG; ++k)
                in += inside_length(itf, cdpr_m3_tmul_v(R, cdpr_v3_sub(C[i].poly[k], pose.p)),
                                    cdpr_m3_tmul_v(R, cdpr_v3_sub(C[i].poly[k + 1], pose.p)));
            if (in > 1e-9 * (1.0 + L)) c = -in;
            else {
                c = (double)INFINITY;
                for (int k = 0; k < itf->n_points; ++k)
                    if (!itf->own[i][k])
                        c = fmin(c, point_curve(&C[i], cdpr_v3_add(pose.p, cdpr_m3_mul_v(R, itf->points[k]))));
            }
        } else {
            double in = inside_length(itf, a, b);
            if (in > 1e-9 * (1.0 + L)) c = -in;
            else {
                c = (double)INFINITY;
                for (int k = 0; k < itf->n_points; ++k)
                    if (!itf->own[i][k]) c = fmin(c, point_segment(itf->points[k], a, b));
            }
        }
        if (c < itf->radius[i] + itf->clearance) res->contacts++;
        if (c < res->cable_platform) {
            res->cable_platform = c;
            res->platform_cable = i;
        }
    }
}

void cdpr_interference_track_init(cdpr_interference_track *tr)
{
    memset(tr, 0, sizeof *tr);
    tr->cable_cable = tr->cable_platform = (double)INFINITY;
    tr->pair[0] = tr->pair[1] = tr->platform_cable = -1;
    tr->first_contact_t = (double)NAN;
}

void cdpr_interference_track_add(cdpr_interference_track *tr, double t, cdpr_pose pose,
                                 const cdpr_interference_result *r)
{
    tr->samples++;
    if (r->cable_cable < tr->cable_cable) {
        tr->cable_cable = r->cable_cable;
        tr->t_cable_cable = t;
        tr->pose_cable_cable = pose;
        tr->pair[0] = r->pair[0];
        tr->pair[1] = r->pair[1];
    }
    if (r->cable_platform < tr->cable_platform) {
        tr->cable_platform = r->cable_platform;
        tr->t_cable_platform = t;
        tr->pose_cable_platform = pose;
        tr->platform_cable = r->platform_cable;
    }
    if (r->contacts > 0) {
        if (tr->contact_samples == 0) tr->first_contact_t = t;
        tr->contact_samples++;
    }
}

long cdpr_interference_along(const cdpr_interference *itf, const cdpr_trajectory *traj, double t0, double t1,
                             double dt, cdpr_interference_track *tr)
{
    if (!(dt > 0.0) || !(t1 >= t0) || !isfinite(t0) || !isfinite(t1)) return -1;
    double steps = floor((t1 - t0) / dt + 1e-9);
    if (steps > 1e7) return -1;
    long n = (long)steps + 1;
    for (long k = 0; k <= n; ++k) {
        double t = k < n ? t0 + k * dt : t1;
        if (k == n && t1 - (t0 + (n - 1) * dt) <= 1e-12) break; /* the end was the last step */
        cdpr_traj_sample s;
        cdpr_trajectory_eval(traj, t, &s);
        cdpr_pose pose = {s.p, {s.rpy[0], s.rpy[1], s.rpy[2]}};
        cdpr_interference_result r;
        cdpr_interference_eval(itf, pose, NULL, &r);
        cdpr_interference_track_add(tr, t, pose, &r);
    }
    return tr->samples;
}

double cdpr_interference_cable_radius(const cdpr_interference *itf, int i) { return itf->radius[i]; }

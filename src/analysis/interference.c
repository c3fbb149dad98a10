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

void cdpr_interference_eval(const cdpr_interference *itf, cdpr_pose pose, const cdpr_vec3 *disp,
                            cdpr_interference_result *res)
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
    for (int k = 0; k < itf->n_pairs; ++k) {
        int i = itf->pairs[k][0], j = itf->pairs[k][1];
        double s, t;
        double dist = cdpr_segment_distance(D[i], P[i], D[j], P[j], &s, &t);
        if (dist < itf->radius[i] + itf->radius[j] + itf->clearance) res->contacts++;
        if (dist < res->cable_cable) {
            res->cable_cable = dist;
            res->pair[0] = i;
            res->pair[1] = j;
            cdpr_vec3 a = cdpr_v3_axpy(D[i], s, cdpr_v3_sub(P[i], D[i])), b = cdpr_v3_axpy(D[j], t, cdpr_v3_sub(P[j], D[j]));
            res->where = cdpr_v3_scale(cdpr_v3_add(a, b), 0.5);
        }
    }
    if (itf->n_points < 2) return;
    for (int i = 0; i < n; ++i) {
        /* the cable in the platform frame */
        cdpr_vec3 a = m->cables[i].def.distal;
        cdpr_vec3 b = cdpr_m3_tmul_v(R, cdpr_v3_sub(P[i], pose.p));
        double L = cdpr_v3_norm(cdpr_v3_sub(b, a));
        double in = inside_length(itf, a, b);
        double c;
        if (in > 1e-9 * (1.0 + L)) c = -in;
        else {
            c = (double)INFINITY;
            for (int k = 0; k < itf->n_points; ++k)
                if (!itf->own[i][k]) c = fmin(c, point_segment(itf->points[k], a, b));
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

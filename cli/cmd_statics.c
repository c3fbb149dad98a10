/* cmd_statics.c — `cdpr statics FILE --pose ... | --trajectory -o DIR`: tension distributions, their
 * margins, the capacity margin and, along a trajectory, the interference; and the small helpers the
 * analysis commands share (pose and list parsing, JSON endings). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/distribution.h"
#include "cdpr/interference.h"
#include "cdpr/kinematics.h"
#include "cdpr/statics.h"
#include "cli.h"
#include "report/json.h"

#define PI CDPR_PI

/* ---- helpers shared by fk, statics, modes, workspace, ik ---- */

int cli_parse_doubles(const char *s, double *out, int max, int *count)
{
    const char *p = s;
    int k = 0;
    if (!*p) return -1;
    for (;;) {
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(v)) return -1;
        if (k >= max) return -1;
        out[k++] = v;
        p = end;
        if (*p == 0) break;
        if (*p != ',') return -1;
        ++p;
    }
    *count = k;
    return 0;
}

int cli_parse_pose_option(const char *cmd, const char *opt, const char *s, int radians, cdpr_pose *pose)
{
    double v[6];
    if (cli_parse_list(s, v, 6) != 0) {
        fprintf(stderr, "cdpr %s: %s: expected six finite numbers x,y,z,roll,pitch,yaw (m, %s), got '%s'\n", cmd, opt,
                radians ? "rad" : "degrees", s);
        return CLI_BAD_INPUT;
    }
    for (int k = 0; k < 3; ++k)
        if (fabs(v[k]) > 1e6) {
            fprintf(stderr, "cdpr %s: %s: %c = %g m is beyond 1000 km; give a position in metres\n", cmd, opt, "xyz"[k], v[k]);
            return CLI_BAD_INPUT;
        }
    double s2r = radians ? 1.0 : PI / 180.0;
    for (int k = 3; k < 6; ++k)
        if (fabs(v[k] * s2r) > 4.0 * PI) {
            fprintf(stderr, "cdpr %s: %s: angle %g %s is beyond two turns\n", cmd, opt, v[k], radians ? "rad" : "degrees");
            return CLI_BAD_INPUT;
        }
    *pose = (cdpr_pose){cdpr_v3(v[0], v[1], v[2]), {v[3] * s2r, v[4] * s2r, v[5] * s2r}};
    return CLI_OK;
}

int cli_parse_vector_option(const char *cmd, const char *opt, const char *s, int n, double *out)
{
    if (cli_parse_list(s, out, n) != 0) {
        fprintf(stderr, "cdpr %s: %s: expected %d finite numbers separated by commas, got '%s'\n", cmd, opt, n, s);
        return CLI_BAD_INPUT;
    }
    return CLI_OK;
}

int cli_parse_per_cable(const char *cmd, const char *opt, const char *s, int n_cables, double *out)
{
    int n = 0;
    if (cli_parse_doubles(s, out, n_cables, &n) != 0 || n != n_cables) {
        fprintf(stderr, "cdpr %s: %s: expected %d finite numbers (one per cable, in file order), got '%s'\n", cmd, opt,
                n_cables, s);
        return CLI_BAD_INPUT;
    }
    return CLI_OK;
}

void cli_json_pose(cdpr_json *j, const char *key, cdpr_pose p)
{
    double v[6] = {p.p.x, p.p.y, p.p.z, p.rpy[0], p.rpy[1], p.rpy[2]};
    cdpr_json_key_number_array(j, key, 6, v);
}

int cli_json_finish(cdpr_json *j, const char *cmd)
{
    int bad = cdpr_json_finish(j) != 0;
    if (cdpr_json_nonfinite(j) > 0)
        fprintf(stderr, "cdpr %s: warning: %d value%s not finite (first under \"%s\"), written as null\n", cmd,
                cdpr_json_nonfinite(j), cdpr_json_nonfinite(j) > 1 ? "s were" : " was", cdpr_json_first_nonfinite(j));
    if (bad) {
        fprintf(stderr, "cdpr %s: could not write the JSON output\n", cmd);
        return CLI_FAILED;
    }
    return CLI_OK;
}

cdpr_pose cli_trajectory_start(const cli_world *w)
{
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(w->traj, 0.0, &ts);
    return (cdpr_pose){ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
}

const char *cli_td_status_name(int status)
{
    static const char *const names[] = {"ok", "method-failed", "infeasible", "undecided", "not-applicable"};
    return status >= 0 && status <= 4 ? names[status] : "?";
}

void cli_json_distribution(cdpr_json *j, const cdpr_distribution *d, int n, const double *T, const cdpr_td_result *r)
{
    cdpr_json_key_string(j, "status", cli_td_status_name((int)r->status));
    cdpr_json_key_bool(j, "exists", r->exists);
    cdpr_json_key_number_array(j, "tensions", n, T);
    cdpr_json_key(j, "cables");
    cdpr_json_begin_array(j);
    for (int i = 0; i < n; ++i) {
        double lo, hi;
        cdpr_distribution_bounds(d, i, &lo, &hi);
        cdpr_json_begin_object(j);
        cdpr_json_key_int(j, "index", i + 1);
        cdpr_json_key_number(j, "tension", T[i]);
        cdpr_json_key_number(j, "f_min", lo);
        if (isfinite(hi)) cdpr_json_key_number(j, "f_max", hi);
        else {
            cdpr_json_key(j, "f_max");
            cdpr_json_null(j); /* no upper bound */
        }
        cdpr_json_key_number(j, "margin_min", T[i] - lo);
        if (isfinite(hi)) cdpr_json_key_number(j, "margin_max", hi - T[i]);
        else {
            cdpr_json_key(j, "margin_max");
            cdpr_json_null(j);
        }
        cdpr_json_end_object(j);
    }
    cdpr_json_end_array(j);
    cdpr_json_key_number(j, "min_margin", r->min_margin);
    cdpr_json_key(j, "limiting_cable");
    if (r->limiting_cable >= 0) cdpr_json_int(j, r->limiting_cable + 1);
    else cdpr_json_null(j);
    cdpr_json_key_string(j, "limiting_bound", r->limiting_cable < 0 ? "" : (r->limiting_bound < 0 ? "f_min" : "f_max"));
    cdpr_json_key_number(j, "capacity_margin", r->capacity_margin);
    cdpr_json_key_number(j, "moment_scale", cdpr_distribution_moment_scale(d));
    cdpr_json_key_int(j, "rank", r->rank);
    cdpr_json_key_number(j, "residual", r->residual);
}

void cli_print_distribution(const cdpr_distribution *d, int n, const double *T, const cdpr_td_result *r,
                            const char *method)
{
    static const char *const words[] = {"a distribution within the bounds", "the method left the bounds, but a distribution exists",
                                        "NO distribution within the bounds exists", "undecided (the QP stopped)",
                                        "not applicable at this pose"};
    printf("tension distribution (%s): %s\n", method, words[r->status <= 4 ? r->status : 3]);
    printf("%-6s %12s %12s %12s %12s %12s\n", "cable", "tension [N]", "f_min [N]", "f_max [N]", "above min", "below max");
    for (int i = 0; i < n; ++i) {
        double lo, hi;
        cdpr_distribution_bounds(d, i, &lo, &hi);
        printf("%-6d %12.3f %12.3f %12.3f %12.3f %12.3f%s\n", i + 1, T[i], lo, hi, T[i] - lo, hi - T[i],
               (T[i] < lo - 1e-6 || T[i] > hi + 1e-6) ? "   <- out of bounds" : "");
    }
    if (r->limiting_cable >= 0) {
        if (r->exists)
            printf("smallest margin: %.3f N, cable %d at its %s\n", r->min_margin, r->limiting_cable + 1,
                   r->limiting_bound < 0 ? "lower bound (f_min)" : "upper bound (f_max)");
        else
            printf("limited by cable %d: it would have to go %s\n", r->limiting_cable + 1,
                   r->limiting_bound < 0 ? "below f_min (push, or go slack)" : "above f_max");
    }
    printf("capacity margin: %.3f N (moments / %.4g m); rank of J^T: %d; residual |J^T f + w|: %.3g\n", r->capacity_margin,
           cdpr_distribution_moment_scale(d), r->rank, r->residual);
}

/* Cable i at pose carrying T: rest length, chord, arc, sag (m), pulls H and V at the platform (N); over a pulley the
 * free segment's chord and the whole run's hanging length. */
static void hanging_cable(const cdpr_model *m, cdpr_pose pose, const double *T, const double *l0, const cdpr_vec3 *l,
                          int i, double v[6])
{
    double span = sqrt(l[i].x * l[i].x + l[i].y * l[i].y), C = cdpr_v3_norm(l[i]);
    v[0] = l0[i];
    v[1] = C;
    if (m->cables[i].def.sag == CDPR_SAG_IRVINE && m->cables[i].has_pulley) {
        /* over a pulley: the free segment's chord to its exit point, the whole run hanging */
        cdpr_catenary_solution x;
        cdpr_pulley_chord ch;
        double l0c;
        cdpr_pulley_sag_rest_length(m, pose, i, T[i], &l0c, &ch, &x, NULL);
        int ok = isfinite(l0[i]);
        v[1] = ch.length;
        v[2] = ok ? ch.fixed_length + l0c + x.stretch : (double)NAN;
        v[3] = ok ? cdpr_catenary_sag(m->cables[i].weight, l0c, &x, ch.span, ch.rise) : (double)NAN;
        v[4] = ok ? x.H : (double)NAN;
        v[5] = ok ? x.V : (double)NAN;
    } else if (m->cables[i].def.sag == CDPR_SAG_IRVINE) {
        cdpr_catenary_solution x;
        cdpr_sag_cable_pull(m, pose, i, T[i], &x, NULL, NULL);
        v[2] = isfinite(l0[i]) ? l0[i] + x.stretch : (double)NAN;
        v[3] = isfinite(l0[i]) ? cdpr_catenary_sag(m->cables[i].weight, l0[i], &x, span, l[i].z) : (double)NAN;
        v[4] = isfinite(l0[i]) ? x.H : (double)NAN;
        v[5] = isfinite(l0[i]) ? x.V : (double)NAN;
    } else { /* straight: along the chord */
        v[2] = C;
        v[3] = 0.0;
        v[4] = T[i] * span / C;
        v[5] = T[i] * l[i].z / C;
    }
}

static int hanging_setup(const cdpr_model *m, cdpr_pose pose, const double *T, double **l0, cdpr_vec3 **l)
{
    int n = m->n_cables;
    *l0 = malloc(sizeof(double) * (size_t)n);
    *l = malloc(sizeof(cdpr_vec3) * (size_t)n);
    if (!*l0 || !*l) {
        free(*l0);
        free(*l);
        return -1;
    }
    cdpr_rest_lengths_for_tensions(m, pose, T, *l0);
    cdpr_cable_vectors(m, pose, *l, NULL);
    return 0;
}

void cli_json_hanging(cdpr_json *j, const cdpr_model *m, cdpr_pose pose, const double *T, const cdpr_td_result *r)
{
    double *l0;
    cdpr_vec3 *l;
    if (hanging_setup(m, pose, T, &l0, &l) != 0) return;
    cdpr_json_key(j, "hanging");
    cdpr_json_begin_object(j);
    cdpr_json_key_int(j, "sag_iterations", r->sag_iterations);
    cdpr_json_key_bool(j, "sag_settled", r->sag_settled);
    cdpr_json_key_number(j, "residual", r->residual);
    cdpr_json_key(j, "cables");
    cdpr_json_begin_array(j);
    for (int i = 0; i < m->n_cables; ++i) {
        double v[6];
        hanging_cable(m, pose, T, l0, l, i, v);
        cdpr_json_begin_object(j);
        cdpr_json_key_int(j, "index", i + 1);
        cdpr_json_key_bool(j, "sags", m->cables[i].def.sag == CDPR_SAG_IRVINE);
        cdpr_json_key_number(j, "tension", T[i]);
        cdpr_json_key_number(j, "rest_length", v[0]);
        cdpr_json_key_number(j, "chord", v[1]);
        cdpr_json_key_number(j, "arc", v[2]);
        cdpr_json_key_number(j, "sag", v[3]);
        cdpr_json_key_number(j, "H", v[4]);
        cdpr_json_key_number(j, "V", v[5]);
        cdpr_json_end_object(j);
    }
    cdpr_json_end_array(j);
    cdpr_json_end_object(j);
    free(l0);
    free(l);
}

void cli_print_hanging(const cdpr_model *m, cdpr_pose pose, const double *T, const cdpr_td_result *r)
{
    double *l0;
    cdpr_vec3 *l;
    if (hanging_setup(m, pose, T, &l0, &l) != 0) return;
    printf("sagging cables pull along their catenaries' end tangents: %d solve%s on the linearised pulls, %s; "
           "net wrench through the catenaries %.3g N\n",
           r->sag_iterations, r->sag_iterations == 1 ? "" : "s", r->sag_settled ? "settled" : "NOT settled", r->residual);
    printf("rest lengths that hold these tensions here (rigid towers); arc = hanging length, sag = largest drop below "
           "the chord (over a pulley: the chord to the exit point, the arc the whole run)\n");
    printf("%-6s %5s %14s %12s %12s %10s %12s %12s\n", "cable", "sags", "rest len [m]", "chord [m]", "arc [m]", "sag [m]",
           "H [N]", "V [N]");
    for (int i = 0; i < m->n_cables; ++i) {
        double v[6];
        hanging_cable(m, pose, T, l0, l, i, v);
        printf("%-6d %5s %14.6f %12.6f %12.6f %10.6f %12.3f %12.3f\n", i + 1,
               m->cables[i].def.sag == CDPR_SAG_IRVINE ? "yes" : "no", v[0], v[1], v[2], v[3], v[4], v[5]);
    }
    free(l0);
    free(l);
}

int cli_sag_warning(const cdpr_td_result *r, char *buf, size_t size)
{
    if (r->sag_settled) return 0;
    snprintf(buf, size, "the sagging cables' tensions did not settle after %d solves on the linearised pulls (net "
                        "wrench through the catenaries %.3g N): they are the last linearisation's",
             r->sag_iterations, r->residual);
    return 1;
}

/* ---- the command ---- */

static void usage(FILE *f)
{
    fputs("usage: cdpr statics FILE --pose x,y,z,roll,pitch,yaw [--method M] [--wrench fx,fy,fz,mx,my,mz]\n"
          "                          [--wrench-set hfx,hfy,hfz,hmx,hmy,hmz] [--reference T1,...] [--radians] [--json]\n"
          "       cdpr statics FILE --trajectory -o DIR [--dt S] [--method M] [--wrench ...] [--clearance M] [--force]\n"
          "       (both take --set KEY=VALUE ... and --moment-scale RHO)\n\n"
          "Tension distribution with rigid towers: the cable tensions f within [force_min, force_max] that hold\n"
          "the platform's weight plus the external wrench w (N, N*m about the platform origin, world axes):\n"
          "J^T f + w = 0 with J^T columns [u_i; (R b_i) x u_i], u_i from the platform to the anchor.\n"
          "Methods: closed-form, improved-closed-form (default), min-norm, closest (to --reference, default the\n"
          "scenario's simulation.pretension), barycentre (n - rank = 2). Whatever the method, an exact QP says\n"
          "whether any distribution exists, and which cable limits the pose when none does. The capacity\n"
          "margin is the distance (N; moments divided by RHO, default the platform's size) from the required\n"
          "wrench (or the box --wrench-set around it) to the edge of the wrench set the cables can produce.\n"
          "--pose angles are in degrees (--radians: radians); JSON output is SI with angles in radians.\n"
          "--trajectory samples the scenario's trajectory every --dt s (default 0.1), adds the inertia m a of\n"
          "the target motion, and writes DIR/statics.csv (tensions, margins, interference) and DIR/statics.json\n"
          "(the worst margin, the first pose without a distribution, the closest cables, with times).\n"
          "Sagging cables (sag: irvine) pull along their catenaries' end tangents, which turn with the tension: the\n"
          "method is solved again on the pulls linearised at the last tensions until the wrench is held through the\n"
          "catenaries themselves (to 1e-12 of the weight); bounds, feasibility, margins and the capacity margin are\n"
          "those of the linearised pulls there. --pose then also gives per cable the rest length that holds its\n"
          "tension (rigid towers), the chord, the hanging arc length, the sag below the chord and the pulls H, V\n"
          "(JSON \"hanging\"); a pose where the iterations do not settle is a warning (stderr, JSON \"warnings\").\n",
          f);
}

typedef struct statics_opts {
    const char *file, *pose_s, *method_s, *wrench_s, *box_s, *ref_s, *dir, *dt_s, *rho_s, *clear_s;
    int json, radians, trajectory, force;
} statics_opts;

static int build_distribution(const char *cmd, const cdpr_scenario *sc, const cdpr_model *m, const statics_opts *o,
                              cdpr_distribution **dist, double *ref)
{
    cdpr_distribution_def dd = cdpr_default_distribution_def();
    if (o->method_s && cdpr_td_method_from_name(o->method_s, &dd.method) != 0) {
        fprintf(stderr, "cdpr %s: --method: unknown method '%s' (closed-form, improved-closed-form, min-norm, closest, "
                        "barycentre)\n", cmd, o->method_s);
        return CLI_BAD_INPUT;
    }
    if (o->box_s && cli_parse_vector_option(cmd, "--wrench-set", o->box_s, 6, dd.wrench_box) != CLI_OK) return CLI_BAD_INPUT;
    if (o->rho_s) {
        double v;
        if (cli_parse_vector_option(cmd, "--moment-scale", o->rho_s, 1, &v) != CLI_OK) return CLI_BAD_INPUT;
        if (!(v > 0.0)) {
            fprintf(stderr, "cdpr %s: --moment-scale: must be a positive length in m\n", cmd);
            return CLI_BAD_INPUT;
        }
        dd.moment_scale = v;
    }
    int n = m->n_cables;
    if (o->ref_s) {
        if (cli_parse_per_cable(cmd, "--reference", o->ref_s, n, ref) != CLI_OK) return CLI_BAD_INPUT;
    } else
        for (int i = 0; i < n; ++i) {
            cdpr_cable_role r = m->cables[i].def.role;
            ref[i] = r == CDPR_ROLE_UPPER ? sc->simulation.pretension_upper
                     : r == CDPR_ROLE_LOWER ? sc->simulation.pretension_lower : sc->simulation.pretension_other;
        }
    dd.reference = ref;
    char err[300];
    if (cdpr_distribution_create(m, &dd, dist, err, sizeof err) != CDPR_OK) {
        fprintf(stderr, "cdpr %s: %s\n", cmd, err);
        return CLI_BAD_INPUT;
    }
    return CLI_OK;
}

static int statics_pose(const statics_opts *o, const cdpr_scenario *sc, const cli_world *w)
{
    const cdpr_model *m = w->model;
    int n = m->n_cables;
    cdpr_pose pose;
    if (cli_parse_pose_option("statics", "--pose", o->pose_s, o->radians, &pose) != CLI_OK) return CLI_BAD_INPUT;
    double ext[6] = {0};
    if (o->wrench_s && cli_parse_vector_option("statics", "--wrench", o->wrench_s, 6, ext) != CLI_OK) return CLI_BAD_INPUT;
    double *ref = calloc((size_t)n * 2, sizeof *ref);
    if (!ref) return CLI_FAILED;
    double *T = ref + n;
    cdpr_distribution *d = NULL;
    int rc = build_distribution("statics", sc, m, o, &d, ref);
    if (rc != CLI_OK) {
        free(ref);
        return rc;
    }
    double wg[6], wt[6];
    cdpr_gravity_wrench(m, pose, wg);
    for (int k = 0; k < 6; ++k) wt[k] = wg[k] + ext[k];
    cdpr_td_result r;
    cdpr_distribution_solve(d, pose, wt, 1, T, &r);
    const char *method = o->method_s ? o->method_s : "improved-closed-form";
    char warn[300];
    int nw = cli_sag_warning(&r, warn, sizeof warn);
    if (o->json) {
        cdpr_json j;
        cdpr_json_init(&j, stdout, 2);
        cdpr_json_begin_object(&j);
        cli_json_pose(&j, "pose", pose);
        cdpr_json_key_string(&j, "method", method);
        cdpr_json_key_number_array(&j, "weight_wrench", 6, wg);
        cdpr_json_key_number_array(&j, "external_wrench", 6, ext);
        cli_json_distribution(&j, d, n, T, &r);
        if (m->n_sag > 0) cli_json_hanging(&j, m, pose, T, &r);
        cdpr_json_key(&j, "warnings");
        cdpr_json_begin_array(&j);
        if (nw) cdpr_json_string(&j, warn);
        cdpr_json_end_array(&j);
        cdpr_json_end_object(&j);
        rc = cli_json_finish(&j, "statics");
    } else {
        printf("pose: x %.4f m, y %.4f m, z %.4f m, roll %.4f deg, pitch %.4f deg, yaw %.4f deg\n", pose.p.x, pose.p.y,
               pose.p.z, pose.rpy[0] * 180 / PI, pose.rpy[1] * 180 / PI, pose.rpy[2] * 180 / PI);
        printf("wrench held: weight (%.1f, %.1f, %.1f) N + external (%.1f, %.1f, %.1f) N, (%.1f, %.1f, %.1f) N*m\n", wg[0], wg[1],
               wg[2], ext[0], ext[1], ext[2], ext[3], ext[4], ext[5]);
        cli_print_distribution(d, n, T, &r, method);
        if (m->n_sag > 0) cli_print_hanging(m, pose, T, &r);
    }
    if (nw) fprintf(stderr, "cdpr statics: warning: %s\n", warn);
    if (r.status == CDPR_TD_UNDECIDED && rc == CLI_OK) rc = CLI_FAILED;
    cdpr_distribution_destroy(d);
    free(ref);
    return rc;
}

/* ---- along the trajectory ---- */

typedef struct traj_ctx {
    const cdpr_model *m;
    const cdpr_trajectory *traj;
    cdpr_distribution *d;
    cdpr_interference *itf;
    const double *ext;
    double dt, duration;
    long samples;
    /* the summary */
    double worst_margin, t_worst_margin, worst_capacity, t_worst_capacity, first_infeasible;
    int worst_cable, worst_bound, infeasible_samples, blocking_cable, blocking_bound;
    long unsettled; /* samples where the sagging cables' iterations did not settle */
    long chord_samples; /* samples where a sagging cable's interference was checked along its chord (no shape) */
    cdpr_interference_track track;
} traj_ctx;

static int write_traj_csv(FILE *f, const void *arg)
{
    traj_ctx *c = (traj_ctx *)arg;
    const cdpr_model *m = c->m;
    int n = m->n_cables;
    double *T = malloc(sizeof(double) * (size_t)n);
    cdpr_cable_shape *shapes = m->n_sag > 0 ? malloc(sizeof *shapes * (size_t)n) : NULL;
    if (!T || (m->n_sag > 0 && !shapes)) {
        free(T);
        free(shapes);
        return -1;
    }
    fputs("t,x,y,z,roll,pitch,yaw,feasible,capacity_margin,min_margin,limiting_cable", f);
    for (int i = 0; i < n; ++i) fprintf(f, ",cable%d_tension", i + 1);
    fputs(",cable_cable_distance,cable_platform_clearance,contacts\n", f);
    c->worst_margin = c->worst_capacity = HUGE_VAL;
    c->first_infeasible = (double)NAN;
    c->worst_cable = c->blocking_cable = -1;
    c->infeasible_samples = 0;
    c->unsettled = 0;
    c->chord_samples = 0;
    cdpr_interference_track_init(&c->track);
    long steps = (long)floor(c->duration / c->dt + 1e-9);
    for (long k = 0; k <= steps + 1; ++k) {
        double t = k <= steps ? k * c->dt : c->duration;
        if (k == steps + 1 && c->duration - steps * c->dt <= 1e-12) break;
        cdpr_traj_sample ts;
        cdpr_trajectory_eval(c->traj, t, &ts);
        cdpr_pose p = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
        double w[6];
        cdpr_gravity_wrench(m, p, w);
        /* d'Alembert: the cables also accelerate the platform, -m a is a load on it */
        w[0] -= m->mass * ts.a.x;
        w[1] -= m->mass * ts.a.y;
        w[2] -= m->mass * ts.a.z;
        for (int q = 0; q < 6; ++q) w[q] += c->ext[q];
        cdpr_td_result r;
        cdpr_distribution_solve(c->d, p, w, 1, T, &r);
        c->unsettled += !r.sag_settled;
        cdpr_interference_result ir;
        if (shapes) { /* the ropes hanging in their catenaries for these tensions (rigid towers) */
            cdpr_cable_shapes_for_tensions(m, p, T, shapes);
            cdpr_interference_eval_shapes(c->itf, p, NULL, shapes, &ir);
            c->chord_samples += ir.chords > 0;
        } else {
            cdpr_interference_eval(c->itf, p, NULL, &ir);
        }
        cdpr_interference_track_add(&c->track, t, p, &ir);
        fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%.10g,%.10g,%d", t, p.p.x, p.p.y, p.p.z, p.rpy[0], p.rpy[1],
                p.rpy[2], r.exists, r.capacity_margin, r.min_margin, r.limiting_cable + 1);
        for (int i = 0; i < n; ++i) fprintf(f, ",%.10g", T[i]);
        fprintf(f, ",%.10g,%.10g,%d\n", ir.cable_cable, ir.cable_platform, ir.contacts);
        if (!r.exists) {
            if (c->infeasible_samples++ == 0) {
                c->first_infeasible = t;
                c->blocking_cable = r.limiting_cable;
                c->blocking_bound = r.limiting_bound;
            }
        } else if (r.min_margin < c->worst_margin) {
            c->worst_margin = r.min_margin;
            c->t_worst_margin = t;
            c->worst_cable = r.limiting_cable;
            c->worst_bound = r.limiting_bound;
        }
        if (r.capacity_margin < c->worst_capacity) {
            c->worst_capacity = r.capacity_margin;
            c->t_worst_capacity = t;
        }
        c->samples++;
    }
    free(T);
    free(shapes);
    return ferror(f) ? -1 : 0;
}

static void json_track(cdpr_json *j, const cdpr_interference_track *tr)
{
    cdpr_json_key(j, "interference");
    cdpr_json_begin_object(j);
    cdpr_json_key_number(j, "min_cable_cable_distance", tr->cable_cable);
    cdpr_json_key_number(j, "t_cable_cable", tr->t_cable_cable);
    int pair[2] = {tr->pair[0] + 1, tr->pair[1] + 1};
    cdpr_json_key(j, "cables");
    cdpr_json_int_array(j, tr->pair[0] >= 0 ? 2 : 0, pair);
    cli_json_pose(j, "pose_cable_cable", tr->pose_cable_cable);
    cdpr_json_key_number(j, "min_cable_platform_clearance", tr->cable_platform);
    cdpr_json_key_number(j, "t_cable_platform", tr->t_cable_platform);
    cdpr_json_key(j, "platform_cable");
    if (tr->platform_cable >= 0) cdpr_json_int(j, tr->platform_cable + 1);
    else cdpr_json_null(j);
    cdpr_json_key_int(j, "contact_samples", tr->contact_samples);
    cdpr_json_key(j, "first_contact_t");
    if (tr->contact_samples > 0) cdpr_json_number(j, tr->first_contact_t);
    else cdpr_json_null(j);
    cdpr_json_end_object(j);
}

static int write_traj_json(FILE *f, const void *arg)
{
    const traj_ctx *c = arg;
    cdpr_json j;
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_object(&j);
    cdpr_json_key_int(&j, "samples", c->samples);
    cdpr_json_key_number(&j, "dt", c->dt);
    cdpr_json_key_number(&j, "duration", c->duration);
    cdpr_json_key_int(&j, "infeasible_samples", c->infeasible_samples);
    cdpr_json_key_int(&j, "unsettled_sag_samples", c->unsettled);
    cdpr_json_key(&j, "first_infeasible_t");
    if (c->infeasible_samples > 0) cdpr_json_number(&j, c->first_infeasible);
    else cdpr_json_null(&j);
    cdpr_json_key(&j, "worst_min_margin");
    if (isfinite(c->worst_margin)) cdpr_json_number(&j, c->worst_margin);
    else cdpr_json_null(&j);
    cdpr_json_key_number(&j, "t_worst_min_margin", c->t_worst_margin);
    cdpr_json_key(&j, "worst_cable");
    if (c->worst_cable >= 0) cdpr_json_int(&j, c->worst_cable + 1);
    else cdpr_json_null(&j);
    cdpr_json_key_number(&j, "worst_capacity_margin", c->worst_capacity);
    cdpr_json_key_number(&j, "t_worst_capacity_margin", c->t_worst_capacity);
    json_track(&j, &c->track);
    cdpr_json_end_object(&j);
    int rc = cdpr_json_finish(&j);
    return rc;
}

static int statics_trajectory(const statics_opts *o, const cdpr_scenario *sc, const cli_world *w)
{
    const cdpr_model *m = w->model;
    int n = m->n_cables;
    if (!o->dir) {
        fprintf(stderr, "cdpr statics: --trajectory needs -o DIR\n");
        return CLI_BAD_INPUT;
    }
    traj_ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.traj = w->traj;
    c.dt = 0.1;
    if (o->dt_s) {
        if (cli_parse_vector_option("statics", "--dt", o->dt_s, 1, &c.dt) != CLI_OK) return CLI_BAD_INPUT;
        if (!(c.dt > 0.0)) {
            fprintf(stderr, "cdpr statics: --dt: must be a positive time in s\n");
            return CLI_BAD_INPUT;
        }
    }
    c.duration = cdpr_trajectory_duration(w->traj);
    if (c.duration / c.dt > 2e6) {
        fprintf(stderr, "cdpr statics: --dt: %g s gives more than 2,000,000 samples over the %.6g s trajectory; "
                        "use a larger step\n", c.dt, c.duration);
        return CLI_BAD_INPUT;
    }
    double clearance = 0.0;
    if (o->clear_s) {
        if (cli_parse_vector_option("statics", "--clearance", o->clear_s, 1, &clearance) != CLI_OK) return CLI_BAD_INPUT;
        if (!(clearance >= 0.0)) {
            fprintf(stderr, "cdpr statics: --clearance: must be >= 0 m\n");
            return CLI_BAD_INPUT;
        }
    }
    double ext[6] = {0};
    if (o->wrench_s && cli_parse_vector_option("statics", "--wrench", o->wrench_s, 6, ext) != CLI_OK) return CLI_BAD_INPUT;
    c.ext = ext;
    double *ref = calloc((size_t)n, sizeof *ref);
    if (!ref) return CLI_FAILED;
    int rc = build_distribution("statics", sc, m, o, &c.d, ref);
    char err[300];
    if (rc == CLI_OK && cdpr_interference_create(m, NULL, 0, clearance, &c.itf, err, sizeof err) != CDPR_OK) {
        fprintf(stderr, "cdpr statics: %s\n", err);
        rc = CLI_BAD_INPUT;
    }
    if (rc == CLI_OK) rc = cli_prepare_output_dir(o->dir, o->force);
    if (rc == CLI_OK) {
        if (cli_write_file_atomic(o->dir, "statics.csv", write_traj_csv, &c) != 0 ||
            cli_write_file_atomic(o->dir, "statics.json", write_traj_json, &c) != 0) {
            fprintf(stderr, "cdpr statics: cannot write %s/statics.csv or statics.json\n", o->dir);
            rc = CLI_FAILED;
        }
    }
    if (rc == CLI_OK) {
        printf("%ld poses along the trajectory (every %g s over %.3f s) -> %s/statics.csv, statics.json\n", c.samples, c.dt,
               c.duration, o->dir);
        if (c.infeasible_samples > 0)
            printf("NO distribution at %d poses, the first at t = %.3f s (cable %d would have to go %s)\n",
                   c.infeasible_samples, c.first_infeasible, c.blocking_cable + 1,
                   c.blocking_bound < 0 ? "below f_min" : "above f_max");
        else
            printf("a distribution exists at every pose\n");
        if (c.worst_cable >= 0)
            printf("smallest tension margin %.3f N at t = %.3f s (cable %d, %s)\n", c.worst_margin, c.t_worst_margin,
                   c.worst_cable + 1, c.worst_bound < 0 ? "f_min" : "f_max");
        printf("smallest capacity margin %.3f N at t = %.3f s\n", c.worst_capacity, c.t_worst_capacity);
        if (c.track.pair[0] >= 0)
            printf("closest cables: %d and %d, %.4f m apart at t = %.3f s\n", c.track.pair[0] + 1, c.track.pair[1] + 1,
                   c.track.cable_cable, c.track.t_cable_cable);
        if (c.track.platform_cable >= 0)
            printf("closest to the platform: cable %d, clearance %.4f m at t = %.3f s\n", c.track.platform_cable + 1,
                   c.track.cable_platform, c.track.t_cable_platform);
        if (c.track.contact_samples > 0)
            printf("CONTACT at %ld poses, the first at t = %.3f s\n", c.track.contact_samples, c.track.first_contact_t);
        if (c.unsettled > 0)
            fprintf(stderr, "cdpr statics: warning: at %ld poses the sagging cables' tensions did not settle (they are "
                            "the last linearisation's)\n", c.unsettled);
        if (c.chord_samples > 0)
            fprintf(stderr, "cdpr statics: warning: at %ld poses a sagging cable had no rest length for its tension (or "
                            "runs over a pulley): its interference was checked along its straight chord\n", c.chord_samples);
    }
    cdpr_interference_destroy(c.itf);
    cdpr_distribution_destroy(c.d);
    free(ref);
    return rc;
}

int cmd_statics(int argc, char **argv)
{
    statics_opts o;
    memset(&o, 0, sizeof o);
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int n_sets = 0;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); free(sets); return CLI_OK; }
        else if (!strcmp(a, "--pose") && more) o.pose_s = argv[++i];
        else if (!strcmp(a, "--method") && more) o.method_s = argv[++i];
        else if (!strcmp(a, "--wrench") && more) o.wrench_s = argv[++i];
        else if (!strcmp(a, "--wrench-set") && more) o.box_s = argv[++i];
        else if (!strcmp(a, "--reference") && more) o.ref_s = argv[++i];
        else if (!strcmp(a, "--moment-scale") && more) o.rho_s = argv[++i];
        else if (!strcmp(a, "--dt") && more) o.dt_s = argv[++i];
        else if (!strcmp(a, "--clearance") && more) o.clear_s = argv[++i];
        else if (!strcmp(a, "-o") && more) o.dir = argv[++i];
        else if (!strcmp(a, "--set") && more) sets[n_sets++] = argv[++i];
        else if (!strcmp(a, "--trajectory")) o.trajectory = 1;
        else if (!strcmp(a, "--json")) o.json = 1;
        else if (!strcmp(a, "--radians")) o.radians = 1;
        else if (!strcmp(a, "--force")) o.force = 1;
        else if (a[0] == '-') {
            fprintf(stderr, "cdpr statics: unknown option '%s' (or its value is missing)\n", a);
            usage(stderr);
            free(sets);
            return CLI_BAD_INPUT;
        } else if (!o.file) o.file = a;
        else { fprintf(stderr, "cdpr statics: one file at a time\n"); free(sets); return CLI_BAD_INPUT; }
    }
    if (!o.pose_s == !o.trajectory) {
        fprintf(stderr, "cdpr statics: give either --pose or --trajectory\n");
        usage(stderr);
        free(sets);
        return CLI_BAD_INPUT;
    }
    cdpr_scenario sc;
    int rc = cli_load_scenario(o.file, sets, n_sets, &sc);
    free(sets);
    if (rc != CLI_OK) return rc;
    cli_world w;
    if ((rc = cli_build_world(&sc, &w)) != CLI_OK) {
        cdpr_scenario_free(&sc);
        return rc;
    }
    rc = o.trajectory ? statics_trajectory(&o, &sc, &w) : statics_pose(&o, &sc, &w);
    cli_free_world(&w);
    cdpr_scenario_free(&sc);
    return rc;
}

/* cmd_ik.c — `cdpr ik FILE --pose x,y,z,roll,pitch,yaw [--json]`: eq. 1 and eq. 2 at a pose, and whether
 * the pose is inside the footprint, below the anchors, above the ground and holdable by the cables
 * (cdpr/distribution.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/distribution.h"
#include "cdpr/kinematics.h"
#include "cli.h"
#include "report/json.h"

#define PI CDPR_PI

static void usage(FILE *f)
{
    fputs("usage: cdpr ik [FILE] --pose x,y,z,roll,pitch,yaw [--method M] [--radians] [--set KEY=VALUE ...] [--json]\n\n"
          "Cable vectors l_i = a_i - R b_i - r (eq. 1), lengths, unit vectors and the structure matrix J^T (eq. 2,\n"
          "moments about the platform origin) at a pose: x, y, z in m, angles in degrees (--radians: radians;\n"
          "Tait-Bryan z-y'-x''). Then the checks a pose must pass: inside the footprint of the proximal anchors\n"
          "(their convex hull in plan), below the highest anchor, every platform anchor above the ground (z = 0),\n"
          "and a tension distribution within [force_min, force_max] that holds the platform's weight (the\n"
          "method of cdpr statics, default improved-closed-form) with its margins and capacity margin. A failed\n"
          "check is a warning on stderr and in the JSON (\"warnings\"); the exit status stays 0. JSON is SI with\n"
          "angles in radians; a value that is not finite is written null with a warning.\n"
          "Sagging cables (sag: irvine): the distribution pulls along each catenary's end tangent for its tension\n"
          "(cdpr statics --help), and a table (JSON \"hanging\") gives per cable the rest length that holds that\n"
          "tension at the pose with rigid towers, the chord, the hanging arc length, the sag (largest vertical drop\n"
          "below the chord) and the pulls H, V at the platform. l, |l| and J^T above stay the straight chords'.\n",
          f);
}

/* 1 when (x, y) is inside (or on) the convex hull of the points, by the monotone chain hull. */
static int inside_footprint(int n, const double *px, const double *py, double x, double y)
{
    int idx[256], k = 0;
    if (n > 128 || n < 3) return n >= 3;
    for (int i = 0; i < n; ++i) idx[i] = i;
    for (int i = 0; i < n; ++i) /* sort by x then y */
        for (int j = i + 1; j < n; ++j)
            if (px[idx[j]] < px[idx[i]] || (px[idx[j]] == px[idx[i]] && py[idx[j]] < py[idx[i]])) {
                int t = idx[i]; idx[i] = idx[j]; idx[j] = t;
            }
    int hull[260];
#define CROSS(o, a, b) ((px[a] - px[o]) * (py[b] - py[o]) - (py[a] - py[o]) * (px[b] - px[o]))
    for (int i = 0; i < n; ++i) {
        while (k >= 2 && CROSS(hull[k - 2], hull[k - 1], idx[i]) <= 0.0) --k;
        hull[k++] = idx[i];
    }
    for (int i = n - 2, t = k + 1; i >= 0; --i) {
        while (k >= t && CROSS(hull[k - 2], hull[k - 1], idx[i]) <= 0.0) --k;
        hull[k++] = idx[i];
    }
#undef CROSS
    if (k < 4) return 0; /* degenerate: the anchors lie on a line in plan */
    for (int i = 0; i + 1 < k; ++i) {
        int a = hull[i], b = hull[i + 1];
        double c = (px[b] - px[a]) * (y - py[a]) - (py[b] - py[a]) * (x - px[a]);
        if (c < -1e-12 * (1.0 + fabs(px[a]) + fabs(py[a]))) return 0;
    }
    return 1;
}

int cmd_ik(int argc, char **argv)
{
    const char *file = NULL, *pose_s = NULL, *method_s = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int json = 0, radians = 0, n_sets = 0;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); free(sets); return CLI_OK; }
        else if (!strcmp(a, "--pose") && more) pose_s = argv[++i];
        else if (!strncmp(a, "--pose=", 7)) pose_s = a + 7;
        else if (!strcmp(a, "--method") && more) method_s = argv[++i];
        else if (!strcmp(a, "--set") && more) sets[n_sets++] = argv[++i];
        else if (!strcmp(a, "--json")) json = 1;
        else if (!strcmp(a, "--radians")) radians = 1;
        else if (a[0] == '-' && a[1] && !(a[1] >= '0' && a[1] <= '9')) {
            fprintf(stderr, "cdpr ik: unknown option '%s' (or its value is missing)\n", a);
            free(sets);
            return CLI_BAD_INPUT;
        } else if (!file) file = a;
        else { fprintf(stderr, "cdpr ik: one file at a time\n"); free(sets); return CLI_BAD_INPUT; }
    }
    if (!pose_s) {
        fprintf(stderr, "usage: cdpr ik [FILE] --pose x,y,z,roll,pitch,yaw [--json]\n");
        free(sets);
        return CLI_BAD_INPUT;
    }
    cdpr_pose pose;
    if (cli_parse_pose_option("ik", "--pose", pose_s, radians, &pose) != CLI_OK) {
        free(sets);
        return CLI_BAD_INPUT;
    }
    cdpr_td_method method = CDPR_TD_IMPROVED_CLOSED_FORM;
    if (method_s && cdpr_td_method_from_name(method_s, &method) != 0) {
        fprintf(stderr, "cdpr ik: --method: unknown method '%s' (closed-form, improved-closed-form, min-norm, closest, "
                        "barycentre)\n", method_s);
        free(sets);
        return CLI_BAD_INPUT;
    }
    cdpr_scenario sc;
    int rc = cli_load_scenario(file, sets, n_sets, &sc);
    free(sets);
    if (rc != CLI_OK) return rc;
    cdpr_model *m = NULL;
    char err[512];
    if (cdpr_model_create(&sc.robot, &m, err, sizeof err) != CDPR_OK) {
        fprintf(stderr, "%s: %s\n", sc.source, err);
        cdpr_scenario_free(&sc);
        return CLI_BAD_INPUT;
    }
    int n = m->n_cables;
    cdpr_vec3 *l = malloc(sizeof *l * (size_t)n);
    double *len = malloc(sizeof *len * (size_t)n), *JT = malloc(sizeof *JT * 6 * (size_t)n);
    double *px = malloc(sizeof(double) * 3 * (size_t)n), *T = malloc(sizeof(double) * 2 * (size_t)n);
    cdpr_distribution *dist = NULL;
    cdpr_distribution_def dd = cdpr_default_distribution_def();
    dd.method = method;
    if (!l || !len || !JT || !px || !T) rc = CLI_FAILED;
    else if (cdpr_distribution_create(m, &dd, &dist, err, sizeof err) != CDPR_OK) {
        fprintf(stderr, "cdpr ik: %s\n", err);
        rc = CLI_BAD_INPUT;
    }
    if (rc != CLI_OK) {
        free(l); free(len); free(JT); free(px); free(T);
        cdpr_model_destroy(m);
        cdpr_scenario_free(&sc);
        return rc;
    }
    double *py = px + n, *ref = T + n;
    (void)ref;
    cdpr_cable_vectors(m, pose, l, len);
    cdpr_structure_matrix(m, pose, JT);

    /* the checks */
    double top = -HUGE_VAL, lowest_distal = HUGE_VAL;
    cdpr_mat3 R = cdpr_m3_from_rpy(pose.rpy[0], pose.rpy[1], pose.rpy[2]);
    for (int i = 0; i < n; ++i) {
        px[i] = m->cables[i].proximal.x;
        py[i] = m->cables[i].proximal.y;
        top = fmax(top, m->cables[i].proximal.z);
        lowest_distal = fmin(lowest_distal, pose.p.z + cdpr_m3_mul_v(R, m->cables[i].def.distal).z);
    }
    int in_plan = inside_footprint(n, px, py, pose.p.x, pose.p.y);
    int above = pose.p.z > top;
    int underground = lowest_distal < 0.0;
    double w[6];
    cdpr_gravity_wrench(m, pose, w);
    cdpr_td_result tr;
    cdpr_distribution_solve(dist, pose, w, 1, T, &tr);
    char warn[5][300];
    int nw = 0;
    if (!in_plan) snprintf(warn[nw++], sizeof warn[0], "the pose is outside the footprint of the anchors (their convex hull in plan)");
    if (above) snprintf(warn[nw++], sizeof warn[0], "the pose is above the highest anchor (z %.3f m > %.3f m)", pose.p.z, top);
    if (underground) snprintf(warn[nw++], sizeof warn[0], "a platform anchor is below the ground (z %.3f m)", lowest_distal);
    if (!tr.exists) {
        if (tr.limiting_cable >= 0)
            snprintf(warn[nw++], sizeof warn[0], "the cables cannot hold the platform here: cable %d would have to go %s",
                     tr.limiting_cable + 1, tr.limiting_bound < 0 ? "below force_min (push, or go slack)" : "above force_max");
        else
            snprintf(warn[nw++], sizeof warn[0], "the cables cannot hold the platform here");
    }
    nw += cli_sag_warning(&tr, warn[nw], sizeof warn[0]);
    const char *mname = cdpr_td_method_name(method);
    if (json) {
        cdpr_json j;
        cdpr_json_init(&j, stdout, 2);
        cdpr_json_begin_object(&j);
        cli_json_pose(&j, "pose", pose);
        cdpr_json_key(&j, "cables");
        cdpr_json_begin_array(&j);
        for (int i = 0; i < n; ++i) {
            double vec[3] = {l[i].x, l[i].y, l[i].z};
            cdpr_json_begin_object(&j);
            cdpr_json_key_int(&j, "index", i + 1);
            cdpr_json_key_number_array(&j, "vector", 3, vec);
            cdpr_json_key_number(&j, "length", len[i]);
            cdpr_json_key_number_array(&j, "jt", 6, JT + 6 * i);
            cdpr_json_end_object(&j);
        }
        cdpr_json_end_array(&j);
        cdpr_json_key(&j, "feasibility");
        cdpr_json_begin_object(&j);
        cdpr_json_key_bool(&j, "inside_footprint", in_plan);
        cdpr_json_key_bool(&j, "above_anchors", above);
        cdpr_json_key_bool(&j, "below_ground", underground);
        cdpr_json_key_bool(&j, "holdable", tr.exists);
        cdpr_json_key(&j, "distribution");
        cdpr_json_begin_object(&j);
        cdpr_json_key_string(&j, "method", mname);
        cli_json_distribution(&j, dist, n, T, &tr);
        cdpr_json_end_object(&j);
        cdpr_json_end_object(&j);
        if (m->n_sag > 0) cli_json_hanging(&j, m, pose, T, &tr);
        cdpr_json_key(&j, "warnings");
        cdpr_json_begin_array(&j);
        for (int k = 0; k < nw; ++k) cdpr_json_string(&j, warn[k]);
        cdpr_json_end_array(&j);
        cdpr_json_end_object(&j);
        rc = cli_json_finish(&j, "ik");
    } else {
        printf("pose: x %.4f m, y %.4f m, z %.4f m, roll %.4f deg, pitch %.4f deg, yaw %.4f deg\n", pose.p.x, pose.p.y,
               pose.p.z, pose.rpy[0] * 180 / PI, pose.rpy[1] * 180 / PI, pose.rpy[2] * 180 / PI);
        if (m->n_pulleys > 0)
            printf("over a pulley: l is the free segment (platform -> the pulley's exit point), length the whole run "
                   "(winch -> pulley -> platform)\n");
        printf("%-6s %10s %10s %10s %11s   %-57s\n", "cable", "lx [m]", "ly [m]", "lz [m]",
               m->n_pulleys > 0 ? "length [m]" : "|l| [m]", "J^T column: ux uy uz | mx my mz [m]");
        for (int i = 0; i < n; ++i) {
            const double *c = JT + 6 * i;
            printf("%-6d %10.5f %10.5f %10.5f %11.6f   %8.5f %8.5f %8.5f | %8.5f %8.5f %8.5f\n", i + 1, l[i].x, l[i].y,
                   l[i].z, len[i], c[0], c[1], c[2], c[3], c[4], c[5]);
        }
        printf("\n");
        cli_print_distribution(dist, n, T, &tr, mname);
        if (m->n_sag > 0) {
            printf("\n");
            cli_print_hanging(m, pose, T, &tr);
        }
    }
    for (int k = 0; k < nw; ++k) fprintf(stderr, "cdpr ik: warning: %s\n", warn[k]);
    cdpr_distribution_destroy(dist);
    free(l); free(len); free(JT); free(px); free(T);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return rc;
}

/* cmd_fk.c — `cdpr fk FILE --lengths l1,... | --rest-lengths l1,...`: forward kinematics, rigid or
 * elasto-static (cdpr/fk.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/fk.h"
#include "cdpr/statics.h"
#include "cli.h"
#include "report/json.h"

#define PI CDPR_PI

static void usage(FILE *f)
{
    fputs("usage: cdpr fk [FILE] --lengths l1,...,ln [--guess x,y,z,roll,pitch,yaw] [--radians] [--json]\n"
          "       cdpr fk [FILE] --rest-lengths l1,...,ln [--wrench fx,fy,fz,mx,my,mz] [--guess ...] [--json]\n"
          "       (both take --set KEY=VALUE ...; FILE defaults to the embedded paper scenario)\n\n"
          "Rigid: the pose whose geometric cable lengths |a_i - R b_i - r| are the given ones (m, one per cable\n"
          "in file order; n >= 6), by least squares from the bounding-box estimate (or --guess), with the\n"
          "residual, the rank and smallest singular value of J^T there (local uniqueness) and any other pose\n"
          "with the same lengths found from the octants of the box: of the two, the one nearer --guess (or the\n"
          "estimate) is given first, and when that start is about as near both (a mirror pair of a symmetric\n"
          "layout: yaw -a and +a from a start at yaw 0) the output says the lengths do not tell them apart.\n"
          "Elasto-static: the pose at which the platform rests under gravity (plus --wrench: N, N*m about the\n"
          "platform origin, world) for the given REST lengths, with elastic cables and bending towers, and the\n"
          "tensions there. --guess angles are in degrees (--radians: radians); JSON is SI with radians.\n",
          f);
}

static void json_box(cdpr_json *j, cdpr_vec3 lo, cdpr_vec3 hi)
{
    double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
    cdpr_json_key(j, "bounding_box");
    cdpr_json_begin_object(j);
    cdpr_json_key_number_array(j, "lo", 3, l);
    cdpr_json_key_number_array(j, "hi", 3, h);
    cdpr_json_end_object(j);
}

static void print_pose(const char *label, cdpr_pose p)
{
    printf("%s: x %.9f m, y %.9f m, z %.9f m, roll %.9f deg, pitch %.9f deg, yaw %.9f deg\n", label, p.p.x, p.p.y, p.p.z,
           p.rpy[0] * 180 / PI, p.rpy[1] * 180 / PI, p.rpy[2] * 180 / PI);
}

static int fk_rigid(const cdpr_model *m, const double *L, const cdpr_pose *guess, int json)
{
    cdpr_fk_result r;
    cdpr_status st = cdpr_fk_rigid(m, L, guess, 1, &r);
    if (st == CDPR_ERR_INPUT) {
        fprintf(stderr, "cdpr fk: --lengths: the rigid forward kinematics needs at least 6 cables (this robot has %d) "
                        "and positive lengths; use --rest-lengths for the elasto-static pose\n", m->n_cables);
        return CLI_BAD_INPUT;
    }
    int rc = CLI_OK;
    if (json) {
        cdpr_json j;
        cdpr_json_init(&j, stdout, 2);
        cdpr_json_begin_object(&j);
        cdpr_json_key_string(&j, "method", "rigid");
        cli_json_pose(&j, "pose", r.pose);
        cdpr_json_key_bool(&j, "converged", r.converged);
        cdpr_json_key_number(&j, "residual_rms", r.residual_rms);
        cdpr_json_key_number(&j, "residual_max", r.residual_max);
        cdpr_json_key_int(&j, "iterations", r.iterations);
        cli_json_pose(&j, "estimate", r.estimate);
        json_box(&j, r.box_lo, r.box_hi);
        cdpr_json_key_int(&j, "rank", r.rank);
        cdpr_json_key_number(&j, "sigma_min", r.sigma_min);
        cdpr_json_key_number(&j, "sigma_max", r.sigma_max);
        cdpr_json_key_bool(&j, "locally_unique", r.locally_unique);
        cdpr_json_key_int(&j, "other_solutions", r.other_solutions);
        if (r.other_solutions > 0) {
            cli_json_pose(&j, "other_pose", r.other);
            cdpr_json_key_bool(&j, "ambiguous", r.ambiguous);
        }
        cdpr_json_end_object(&j);
        rc = cli_json_finish(&j, "fk");
    } else {
        print_pose("pose", r.pose);
        printf("residual: %.3g m RMS, %.3g m max over the cables (%d iterations)%s\n", r.residual_rms, r.residual_max,
               r.iterations, r.converged ? "" : "  -- NOT CONVERGED: the lengths fit no pose");
        print_pose("estimate (bounding box)", r.estimate);
        printf("J^T at the pose: rank %d, singular values %.4g ... %.4g: %s\n", r.rank, r.sigma_min, r.sigma_max,
               r.locally_unique ? "locally unique" : "NOT locally unique (the lengths fix the pose only to second order)");
        if (r.other_solutions > 0) {
            print_pose("another pose with the same lengths", r.other);
            if (r.ambiguous)
                printf("the lengths do not tell these two apart and the %s is about as near both: --guess near the "
                       "intended pose picks it\n", guess ? "guess" : "estimate");
            else
                printf("(the pose above is the one nearer the %s)\n", guess ? "guess" : "estimate");
        }
    }
    if (!r.converged) {
        fprintf(stderr, "cdpr fk: the lengths are not consistent with any pose (residual %.3g m); the least-squares pose "
                        "is shown\n", r.residual_max);
        if (rc == CLI_OK) rc = CLI_FAILED;
    }
    return rc;
}

static int fk_elastic(const cdpr_model *m, const double *l0, const cdpr_pose *guess, const double ext[6], int json)
{
    int n = m->n_cables;
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double *T = malloc(sizeof(double) * (size_t)(2 * n));
    if (!w || !T) {
        cdpr_plant_work_destroy(w);
        free(T);
        return CLI_FAILED;
    }
    double *len = T + n;
    /* the external moment about the centre of mass for the statics */
    cdpr_vec3 F = cdpr_v3(ext[0], ext[1], ext[2]);
    cdpr_fk_elastic_result r;
    cdpr_pose g0 = guess ? *guess : (cdpr_pose){cdpr_v3(0, 0, 0), {0, 0, 0}};
    cdpr_mat3 R0 = cdpr_m3_from_rpy(g0.rpy[0], g0.rpy[1], g0.rpy[2]);
    cdpr_vec3 M = cdpr_v3_sub(cdpr_v3(ext[3], ext[4], ext[5]), cdpr_v3_cross(cdpr_m3_mul_v(R0, m->platform.com), F));
    cdpr_status st = cdpr_fk_elastic(m, w, l0, F, M, guess, T, &r);
    if (st == CDPR_ERR_INPUT) {
        fprintf(stderr, "cdpr fk: --rest-lengths: every rest length must be positive\n");
        cdpr_plant_work_destroy(w);
        free(T);
        return CLI_BAD_INPUT;
    }
    cdpr_cable_vectors(m, r.pose, NULL, len);
    double *defl = malloc(sizeof(double) * (size_t)(m->n_towers > 0 ? m->n_towers : 1));
    for (int t = 0; t < m->n_towers && defl; ++t) defl[t] = cdpr_v3_norm(w->tower_tip[t]);
    int converged = st == CDPR_OK, rc = CLI_OK;
    if (json) {
        cdpr_json j;
        cdpr_json_init(&j, stdout, 2);
        cdpr_json_begin_object(&j);
        cdpr_json_key_string(&j, "method", "elasto-static");
        cli_json_pose(&j, "pose", r.pose);
        cdpr_json_key_bool(&j, "converged", converged);
        cdpr_json_key_number(&j, "relative_residual", r.relative_residual);
        cli_json_pose(&j, "estimate", r.estimate);
        cdpr_json_key_number_array(&j, "tensions", n, T);
        cdpr_json_key_number_array(&j, "lengths", n, len);
        cdpr_json_key_number_array(&j, "tower_deflections", defl ? m->n_towers : 0, defl);
        cdpr_json_key_bool(&j, "stable", r.stable);
        cdpr_json_key_number(&j, "min_stiffness_eigenvalue", r.min_stiffness_eigenvalue);
        cdpr_json_end_object(&j);
        rc = cli_json_finish(&j, "fk");
    } else {
        print_pose("equilibrium pose", r.pose);
        printf("net wrench there: %.3g of the weight%s\n", r.relative_residual,
               converged ? "" : "  -- NO EQUILIBRIUM FOUND: the last iterate is shown");
        printf("%-6s %12s %12s\n", "cable", "tension [N]", "length [m]");
        for (int i = 0; i < n; ++i) printf("%-6d %12.3f %12.6f\n", i + 1, T[i], len[i]);
        for (int t = 0; t < m->n_towers && defl; ++t) printf("tower %d top deflection: %.3f mm\n", t + 1, defl[t] * 1e3);
        printf("stiffness: %s (smallest eigenvalue of its symmetric part %.4g)\n",
               r.stable ? "positive definite, a stable equilibrium" : "NOT positive definite (neutral or unstable directions)",
               r.min_stiffness_eigenvalue);
    }
    if (!converged) {
        fprintf(stderr, "cdpr fk: no static equilibrium found for these rest lengths (residual %.3g of the weight)\n",
                r.relative_residual);
        if (rc == CLI_OK) rc = CLI_FAILED;
    }
    free(defl);
    free(T);
    cdpr_plant_work_destroy(w);
    return rc;
}

int cmd_fk(int argc, char **argv)
{
    const char *file = NULL, *len_s = NULL, *rest_s = NULL, *guess_s = NULL, *wrench_s = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int n_sets = 0, json = 0, radians = 0;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); free(sets); return CLI_OK; }
        else if (!strcmp(a, "--lengths") && more) len_s = argv[++i];
        else if (!strcmp(a, "--rest-lengths") && more) rest_s = argv[++i];
        else if (!strcmp(a, "--guess") && more) guess_s = argv[++i];
        else if (!strcmp(a, "--wrench") && more) wrench_s = argv[++i];
        else if (!strcmp(a, "--set") && more) sets[n_sets++] = argv[++i];
        else if (!strcmp(a, "--json")) json = 1;
        else if (!strcmp(a, "--radians")) radians = 1;
        else if (a[0] == '-') {
            fprintf(stderr, "cdpr fk: unknown option '%s' (or its value is missing)\n", a);
            usage(stderr);
            free(sets);
            return CLI_BAD_INPUT;
        } else if (!file) file = a;
        else { fprintf(stderr, "cdpr fk: one file at a time\n"); free(sets); return CLI_BAD_INPUT; }
    }
    if (!len_s == !rest_s) {
        fprintf(stderr, "cdpr fk: give either --lengths (rigid) or --rest-lengths (elasto-static)\n");
        free(sets);
        return CLI_BAD_INPUT;
    }
    if (wrench_s && !rest_s) {
        fprintf(stderr, "cdpr fk: --wrench applies to the elasto-static problem (--rest-lengths)\n");
        free(sets);
        return CLI_BAD_INPUT;
    }
    cdpr_scenario sc;
    int rc = cli_load_scenario(file, sets, n_sets, &sc);
    free(sets);
    if (rc != CLI_OK) return rc;
    cli_world w;
    if ((rc = cli_build_world(&sc, &w)) != CLI_OK) {
        cdpr_scenario_free(&sc);
        return rc;
    }
    int n = w.model->n_cables;
    double *v = malloc(sizeof(double) * (size_t)n);
    cdpr_pose guess, *gp = NULL;
    double ext[6] = {0};
    if (!v) rc = CLI_FAILED;
    else if (cli_parse_per_cable("fk", len_s ? "--lengths" : "--rest-lengths", len_s ? len_s : rest_s, n, v) != CLI_OK)
        rc = CLI_BAD_INPUT;
    else if (guess_s && cli_parse_pose_option("fk", "--guess", guess_s, radians, &guess) != CLI_OK)
        rc = CLI_BAD_INPUT;
    else if (wrench_s && cli_parse_vector_option("fk", "--wrench", wrench_s, 6, ext) != CLI_OK)
        rc = CLI_BAD_INPUT;
    if (rc == CLI_OK) {
        for (int i = 0; i < n; ++i)
            if (!(v[i] > 0.0)) {
                fprintf(stderr, "cdpr fk: %s: length %d is %g m; every length must be positive\n",
                        len_s ? "--lengths" : "--rest-lengths", i + 1, v[i]);
                rc = CLI_BAD_INPUT;
                break;
            }
    }
    if (rc == CLI_OK) {
        if (guess_s) gp = &guess;
        rc = len_s ? fk_rigid(w.model, v, gp, json) : fk_elastic(w.model, v, gp, ext, json);
    }
    free(v);
    cli_free_world(&w);
    cdpr_scenario_free(&sc);
    return rc;
}

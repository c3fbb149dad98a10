/* cmd_modes.c — `cdpr modes [FILE] [--pose ...]`: the plant linearised at its static equilibrium:
 * stiffness, damping and mass matrices, natural frequencies, damping ratios, mode shapes (cdpr/modes.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/modes.h"
#include "cli.h"
#include "report/json.h"

#define PI CDPR_PI

static void usage(FILE *f)
{
    fputs("usage: cdpr modes [FILE] [--pose x,y,z,roll,pitch,yaw] [--rest-lengths l1,...] [--no-damper] [--radians]\n"
          "                  [--set KEY=VALUE ...] [--json]\n\n"
          "Linearises the robot about its static equilibrium near the pose (default: the trajectory's start),\n"
          "with the rest lengths of the scenario's rule (simulation.rest_lengths) for that target, or the given\n"
          "ones: the 6x6 stiffness (elastic cables in series with the bending towers and their cross-influence,\n"
          "plus the geometric stiffness of the tensions), the damping (cable viscosity through the same tower\n"
          "solve, media damping), the mass (platform, damper), and with the damper its own degree of freedom.\n"
          "The modes are the eigenvalues of the state matrix: natural frequency, damping ratio, damped frequency\n"
          "and shape (displacement of the platform origin x, y, z in m and rotation vector in rad, scaled to a\n"
          "largest entry of 1). Coordinates of the matrices: centre-of-mass displacement and rotation vector,\n"
          "world axes. --pose angles in degrees (--radians: radians); JSON is SI with radians.\n",
          f);
}

static void json_matrix(cdpr_json *j, const char *key, int n, const double *A)
{
    cdpr_json_key(j, key);
    cdpr_json_begin_array(j);
    for (int i = 0; i < n; ++i) cdpr_json_number_array(j, n, A + n * i);
    cdpr_json_end_array(j);
}

int cmd_modes(int argc, char **argv)
{
    const char *file = NULL, *pose_s = NULL, *rest_s = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int n_sets = 0, json = 0, radians = 0, no_damper = 0;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); free(sets); return CLI_OK; }
        else if (!strcmp(a, "--pose") && more) pose_s = argv[++i];
        else if (!strcmp(a, "--rest-lengths") && more) rest_s = argv[++i];
        else if (!strcmp(a, "--set") && more) sets[n_sets++] = argv[++i];
        else if (!strcmp(a, "--json")) json = 1;
        else if (!strcmp(a, "--radians")) radians = 1;
        else if (!strcmp(a, "--no-damper")) no_damper = 1;
        else if (a[0] == '-') {
            fprintf(stderr, "cdpr modes: unknown option '%s' (or its value is missing)\n", a);
            usage(stderr);
            free(sets);
            return CLI_BAD_INPUT;
        } else if (!file) file = a;
        else { fprintf(stderr, "cdpr modes: one file at a time\n"); free(sets); return CLI_BAD_INPUT; }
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
    const cdpr_model *m = w.model;
    int n = m->n_cables;
    cdpr_pose target = cli_trajectory_start(&w);
    double *l0 = malloc(sizeof(double) * (size_t)n);
    cdpr_plant_work *work = cdpr_plant_work_create(m);
    if (!l0 || !work) rc = CLI_FAILED;
    else if (pose_s && cli_parse_pose_option("modes", "--pose", pose_s, radians, &target) != CLI_OK) rc = CLI_BAD_INPUT;
    else if (rest_s) {
        if (cli_parse_per_cable("modes", "--rest-lengths", rest_s, n, l0) != CLI_OK) rc = CLI_BAD_INPUT;
        for (int i = 0; i < n && rc == CLI_OK; ++i)
            if (!(l0[i] > 0.0)) {
                fprintf(stderr, "cdpr modes: --rest-lengths: length %d must be positive\n", i + 1);
                rc = CLI_BAD_INPUT;
            }
    } else if (cdpr_rest_lengths_for_pose(m, &sc.simulation, target, l0) != 0) {
        fprintf(stderr, "cdpr modes: the cables cannot hold the platform at the target (%.3f, %.3f, %.3f) m with the "
                        "rest-length rule '%s' (see cdpr statics)\n", target.p.x, target.p.y, target.p.z,
                cdpr_rest_mode_name(sc.simulation.rest_mode));
        rc = CLI_BAD_INPUT;
    }
    cdpr_linearisation lin;
    if (rc == CLI_OK) {
        cdpr_linearise_def ld = cdpr_default_linearise_def();
        ld.with_damper = !no_damper;
        cdpr_status st = cdpr_linearise(m, work, l0, target, &ld, &lin);
        if (st == CDPR_ERR_STATICS) {
            fprintf(stderr, "cdpr modes: no static equilibrium near the pose (residual %.3g of the weight)\n",
                    lin.relative_residual);
            rc = CLI_FAILED;
        } else if (st != CDPR_OK) {
            fprintf(stderr, "cdpr modes: the linearisation failed (%s)\n",
                    st == CDPR_ERR_NONFINITE ? "a value is not finite" : "the eigenvalue iteration did not converge");
            rc = CLI_FAILED;
        }
    }
    if (rc == CLI_OK) {
        int nd = lin.n_dof;
        if (json) {
            cdpr_json j;
            cdpr_json_init(&j, stdout, 2);
            cdpr_json_begin_object(&j);
            cli_json_pose(&j, "pose", lin.pose);
            cli_json_pose(&j, "target", target);
            cdpr_json_key_number(&j, "relative_residual", lin.relative_residual);
            cdpr_json_key_number_array(&j, "rest_lengths", n, l0);
            cdpr_json_key_int(&j, "n_dof", nd);
            cdpr_json_key(&j, "coordinates");
            cdpr_json_begin_array(&j);
            static const char *const coord[] = {"x", "y", "z", "rx", "ry", "rz", "damper"};
            for (int k = 0; k < nd; ++k) cdpr_json_string(&j, coord[k]);
            cdpr_json_end_array(&j);
            json_matrix(&j, "stiffness", nd, lin.K);
            json_matrix(&j, "damping", nd, lin.C);
            json_matrix(&j, "mass", nd, lin.M);
            cdpr_json_key_number(&j, "stiffness_asymmetry", lin.K_asymmetry);
            cdpr_json_key_bool(&j, "stable", lin.stable);
            cdpr_json_key(&j, "modes");
            cdpr_json_begin_array(&j);
            for (int k = 0; k < lin.n_modes; ++k) {
                const cdpr_mode *md = &lin.modes[k];
                cdpr_json_begin_object(&j);
                cdpr_json_key_number(&j, "frequency_hz", md->frequency_hz);
                cdpr_json_key_number(&j, "damping_ratio", md->damping_ratio);
                cdpr_json_key_number_array(&j, "shape", 6, md->shape);
                cdpr_json_key_number(&j, "damped_frequency_hz", md->damped_frequency_hz);
                if (nd == 7) cdpr_json_key_number(&j, "damper_angle", md->shape[6]);
                cdpr_json_key_string(&j, "dominant", cdpr_mode_coordinate_name(md->dominant));
                cdpr_json_key_number_array(&j, "energy", nd, md->energy);
                cdpr_json_key_bool(&j, "rigid_body", md->rigid_body);
                cdpr_json_key_bool(&j, "overdamped", md->overdamped);
                cdpr_json_end_object(&j);
            }
            cdpr_json_end_array(&j);
            cdpr_json_end_object(&j);
            rc = cli_json_finish(&j, "modes");
        } else {
            printf("equilibrium: x %.6f m, y %.6f m, z %.6f m, roll %.5f deg, pitch %.5f deg, yaw %.5f deg (residual %.2g)\n",
                   lin.pose.p.x, lin.pose.p.y, lin.pose.p.z, lin.pose.rpy[0] * 180 / PI, lin.pose.rpy[1] * 180 / PI,
                   lin.pose.rpy[2] * 180 / PI, lin.relative_residual);
            printf("stiffness (N/m, N, N*m/rad; CoM displacement and rotation vector, world axes)%s:\n",
                   lin.K_asymmetry > 1e-6 ? ", NOT symmetric" : "");
            for (int i = 0; i < nd; ++i) {
                for (int c = 0; c < nd; ++c) printf(" %12.5g", lin.K[i * nd + c]);
                printf("\n");
            }
            if (lin.K_asymmetry > 1e-6)
                printf("  max |K_ij - K_ji| / max |K_ij| = %.3g (the tower coupling is not reciprocal)\n", lin.K_asymmetry);
            printf("%4s %12s %12s %10s %9s   %s\n", "mode", "f_n [Hz]", "f_d [Hz]", "zeta", "dominant",
                   nd == 7 ? "shape: x y z [m] rx ry rz [rad] damper [rad]" : "shape: x y z [m] rx ry rz [rad]");
            for (int k = 0; k < lin.n_modes; ++k) {
                const cdpr_mode *md = &lin.modes[k];
                printf("%4d %12.5f %12.5f %10.5f %9s  ", k + 1, md->frequency_hz, md->damped_frequency_hz, md->damping_ratio,
                       cdpr_mode_coordinate_name(md->dominant));
                for (int c = 0; c < nd; ++c) printf(" %7.3f", md->shape[c]);
                printf("%s\n", md->rigid_body ? "  (rigid-body: no restoring force)" : md->overdamped ? "  (overdamped)" : "");
            }
            printf("%s\n", lin.stable ? "stable: every mode decays" : "UNSTABLE: a mode grows");
        }
    }
    free(l0);
    cdpr_plant_work_destroy(work);
    cli_free_world(&w);
    cdpr_scenario_free(&sc);
    return rc;
}

/* cmd_tune_damper.c — `cdpr tune-damper [FILE] [--pose x,y,z,roll,pitch,yaw] [--inertia J_d] [--json]`:
 * the platform's linearised yaw frequency at a pose and the Den Hartog damper for it (III.F, eq. 18). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/damper.h"
#include "cdpr/plant.h"
#include "cdpr/statics.h"
#include "cli.h"

/* the paper's damper (section IV) */
#define PAPER_JD 4.0
#define PAPER_CD 3.0728
#define PAPER_BD 0.6171

static void usage(FILE *f)
{
    fputs("usage: cdpr tune-damper [FILE] [--pose x,y,z,roll,pitch,yaw] [--inertia J_d] [--set KEY=VALUE ...] [--json]\n\n"
          "Linearises the robot about its static equilibrium at the pose (default: the trajectory's start),\n"
          "condenses the 6x6 stiffness onto yaw (the other coordinates free), and gives the platform's yaw\n"
          "natural frequency w_p = sqrt(k_yaw / J_zz), Den Hartog's optimal damper for the inertia J_d\n"
          "(default: the scenario's damper.inertia): c_d = J_d (f w_p)^2, f = 1/(1 + J_d/J_zz),\n"
          "b_d = 2 zeta J_d w_p, zeta = sqrt(3 mu / (8 (1 + mu)^3)), and the paper's values beside them.\n"
          "Angles of --pose in degrees.\n",
          f);
}

int cmd_tune_damper(int argc, char **argv)
{
    const char *file = NULL, *pose_s = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int n_sets = 0, json = 0;
    double Jd = (double)NAN;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) { usage(stdout); free(sets); return CLI_OK; }
        else if (!strcmp(argv[i], "--pose") && i + 1 < argc) pose_s = argv[++i];
        else if (!strcmp(argv[i], "--inertia") && i + 1 < argc) {
            char *end;
            Jd = strtod(argv[++i], &end);
            if (*end || !(Jd > 0) || !isfinite(Jd)) {
                fprintf(stderr, "--inertia:1:1: inertia: expected a positive number in kg*m^2, got '%s'\n", argv[i]);
                free(sets);
                return CLI_BAD_INPUT;
            }
        } else if (!strcmp(argv[i], "--set") && i + 1 < argc) sets[n_sets++] = argv[++i];
        else if (!strcmp(argv[i], "--json")) json = 1;
        else if (argv[i][0] == '-') { fprintf(stderr, "cdpr tune-damper: unknown option '%s'\n", argv[i]); usage(stderr); free(sets); return CLI_BAD_INPUT; }
        else if (!file) file = argv[i];
        else { fprintf(stderr, "cdpr tune-damper: one file at a time\n"); free(sets); return CLI_BAD_INPUT; }
    }
    cdpr_scenario sc;
    int rc = cli_load_scenario(file, sets, n_sets, &sc);
    free(sets);
    if (rc != CLI_OK) return rc;
    cli_world w;
    if ((rc = cli_build_world(&sc, &w)) != CLI_OK) { cdpr_scenario_free(&sc); return rc; }
    const cdpr_model *m = w.model;
    cdpr_pose pose;
    if (pose_s) {
        double v[6];
        if (cli_parse_list(pose_s, v, 6) != 0) {
            fprintf(stderr, "--pose:1:1: pose: expected six numbers x,y,z,roll,pitch,yaw (m, degrees), got '%s'\n", pose_s);
            cli_free_world(&w);
            cdpr_scenario_free(&sc);
            return CLI_BAD_INPUT;
        }
        const double d2r = 3.14159265358979323846 / 180.0;
        pose = (cdpr_pose){cdpr_v3(v[0], v[1], v[2]), {v[3] * d2r, v[4] * d2r, v[5] * d2r}};
    } else {
        cdpr_traj_sample ts;
        cdpr_trajectory_eval(w.traj, 0.0, &ts);
        pose = (cdpr_pose){ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    }
    if (!(Jd > 0)) Jd = sc.robot.damper.inertia;
    int n = m->n_cables;
    double *l0 = malloc(sizeof(double) * (size_t)n);
    cdpr_plant_work *work = cdpr_plant_work_create(m);
    rc = CLI_OK;
    cdpr_pose eq;
    double res = 0.0, K[36];
    if (!l0 || !work) rc = CLI_FAILED;
    else if (cdpr_rest_lengths_for_pose(m, &sc.simulation, pose, l0) != 0) {
        fprintf(stderr, "%s: the cables cannot hold the platform at the pose (%.3f, %.3f, %.3f) m\n", sc.source, pose.p.x, pose.p.y, pose.p.z);
        rc = CLI_BAD_INPUT;
    } else if (cdpr_static_equilibrium(m, work, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), pose, &eq, &res) != CDPR_OK ||
               cdpr_static_stiffness(m, work, l0, eq, K) != 0) {
        fprintf(stderr, "%s: no static equilibrium near the pose (residual %.3g of the weight)\n", sc.source, res);
        rc = CLI_FAILED;
    }
    if (rc == CLI_OK) {
        double Jzz = m->platform.inertia.m[8];
        double k = cdpr_condensed_yaw_stiffness(K), kd = K[35];
        double wp = k > 0 ? sqrt(k / Jzz) : (double)NAN;
        cdpr_den_hartog dh = cdpr_den_hartog_tuning(Jzz, Jd, wp);
        double wp_paper = cdpr_den_hartog_platform_frequency(Jzz, PAPER_JD, PAPER_CD);
        double zeta_paper = cdpr_damper_damping_ratio(PAPER_JD, PAPER_BD, wp_paper);
        if (json) {
            printf("{\n  \"pose\": [%.10g, %.10g, %.10g, %.10g, %.10g, %.10g],\n", eq.p.x, eq.p.y, eq.p.z, eq.rpy[0], eq.rpy[1], eq.rpy[2]);
            printf("  \"yaw_stiffness\": %.10g,\n  \"yaw_stiffness_direct\": %.10g,\n  \"platform_inertia_zz\": %.10g,\n", k, kd, Jzz);
            printf("  \"omega_p\": %.10g,\n  \"damper_inertia\": %.10g,\n  \"mass_ratio\": %.10g,\n  \"freq_ratio\": %.10g,\n", wp, Jd,
                   dh.mass_ratio, dh.freq_ratio);
            printf("  \"damping_ratio\": %.10g,\n  \"stiffness\": %.10g,\n  \"damping\": %.10g,\n", dh.damping_ratio, dh.c_d, dh.b_d);
            printf("  \"paper\": {\"inertia\": %g, \"stiffness\": %g, \"damping\": %g, \"implied_omega_p\": %.10g, \"damping_ratio\": %.10g}\n}\n",
                   PAPER_JD, PAPER_CD, PAPER_BD, wp_paper, zeta_paper);
        } else {
            printf("pose (equilibrium): x %.4f m, y %.4f m, z %.4f m\n", eq.p.x, eq.p.y, eq.p.z);
            printf("yaw stiffness: %.4g N*m/rad condensed (other coordinates free), %.4g N*m/rad with them held\n", k, kd);
            printf("platform J_zz: %.4g kg*m^2 -> yaw natural frequency w_p = %.4f rad/s (%.4f Hz)\n", Jzz, wp, wp / (2 * 3.14159265358979323846));
            printf("\nDen Hartog damper for J_d = %g kg*m^2 (mu = %.4f):\n", Jd, dh.mass_ratio);
            printf("  frequency ratio f = %.4f, damping ratio zeta = %.4f\n", dh.freq_ratio, dh.damping_ratio);
            printf("  damper.stiffness = %.5g N*m/rad   damper.damping = %.5g N*m*s/rad\n", dh.c_d, dh.b_d);
            printf("\npaper (J_d 4, c_d 3.0728, b_d 0.6171): tuned for w_p = %.4f rad/s, zeta = %.4f\n", wp_paper, zeta_paper);
            printf("to use: --set damper.inertia=%g --set damper.stiffness=%.6g --set damper.damping=%.6g\n", Jd, dh.c_d, dh.b_d);
        }
    }
    free(l0);
    cdpr_plant_work_destroy(work);
    cli_free_world(&w);
    cdpr_scenario_free(&sc);
    return rc;
}

/* cmd_tune_damper.c — `cdpr tune-damper [FILE] [--pose x,y,z,roll,pitch,yaw] [--inertia J_d] [--json]`:
 * the platform's linearised yaw frequency at a pose and the Den Hartog damper for it (III.F, eq. 18). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/damper.h"
#include "cdpr/modes.h"
#include "cdpr/plant.h"
#include "cdpr/statics.h"
#include "cli.h"
#include "report/json.h"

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
          "The linearisation is that of cdpr modes: its yaw mode (the mode with most of its energy in yaw, all\n"
          "coordinates moving) is shown beside w_p, and the modes of the platform with the damper as the\n"
          "scenario defines it. Angles of --pose in degrees.\n",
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
        const double d2r = CDPR_PI / 180.0;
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
    cdpr_linearisation lin, lin_d;
    int have_damped = 0;
    if (!l0 || !work) rc = CLI_FAILED;
    else if (cdpr_rest_lengths_for_pose(m, &sc.simulation, pose, l0) != 0) {
        fprintf(stderr, "%s: the cables cannot hold the platform at the pose (%.3f, %.3f, %.3f) m\n", sc.source, pose.p.x, pose.p.y, pose.p.z);
        rc = CLI_BAD_INPUT;
    } else {
        /* the primary system: the platform without the damper's degree of freedom (its mass stays on) */
        cdpr_linearise_def ld = cdpr_default_linearise_def();
        ld.with_damper = 0;
        cdpr_status st = cdpr_linearise(m, work, l0, pose, &ld, &lin);
        if (st != CDPR_OK) {
            fprintf(stderr, "%s: no static equilibrium near the pose (residual %.3g of the weight)\n", sc.source, lin.relative_residual);
            rc = CLI_FAILED;
        } else if (m->damper.enabled) {
            ld.with_damper = 1;
            ld.solve_equilibrium = 0;
            have_damped = cdpr_linearise(m, work, l0, lin.pose, &ld, &lin_d) == CDPR_OK;
        }
    }
    if (rc == CLI_OK) {
        cdpr_pose eq = lin.pose;
        double K[36];
        for (int i = 0; i < 6; ++i)
            for (int c = 0; c < 6; ++c) K[6 * i + c] = lin.K[6 * i + c];
        double Jzz = m->platform.inertia.m[8];
        double k = cdpr_condensed_yaw_stiffness(K), kd = K[35];
        double wp = k > 0 ? sqrt(k / Jzz) : (double)NAN;
        int ym = cdpr_linearisation_mode_of(&lin, 5);
        double w_mode = ym >= 0 ? 2 * CDPR_PI * lin.modes[ym].frequency_hz : (double)NAN;
        cdpr_den_hartog dh = cdpr_den_hartog_tuning(Jzz, Jd, wp);
        double wp_paper = cdpr_den_hartog_platform_frequency(Jzz, PAPER_JD, PAPER_CD);
        double zeta_paper = cdpr_damper_damping_ratio(PAPER_JD, PAPER_BD, wp_paper);
        if (json) {
            cdpr_json j;
            cdpr_json_init(&j, stdout, 2);
            cdpr_json_begin_object(&j);
            cli_json_pose(&j, "pose", eq);
            cdpr_json_key_number(&j, "yaw_stiffness", k);
            cdpr_json_key_number(&j, "yaw_stiffness_direct", kd);
            cdpr_json_key_number(&j, "platform_inertia_zz", Jzz);
            cdpr_json_key_number(&j, "omega_p", wp);
            cdpr_json_key_number(&j, "yaw_mode_omega", w_mode);
            cdpr_json_key_number(&j, "damper_inertia", Jd);
            cdpr_json_key_number(&j, "mass_ratio", dh.mass_ratio);
            cdpr_json_key_number(&j, "freq_ratio", dh.freq_ratio);
            cdpr_json_key_number(&j, "damping_ratio", dh.damping_ratio);
            cdpr_json_key_number(&j, "stiffness", dh.c_d);
            cdpr_json_key_number(&j, "damping", dh.b_d);
            cdpr_json_key(&j, "paper");
            cdpr_json_begin_object(&j);
            cdpr_json_key_number(&j, "inertia", PAPER_JD);
            cdpr_json_key_number(&j, "stiffness", PAPER_CD);
            cdpr_json_key_number(&j, "damping", PAPER_BD);
            cdpr_json_key_number(&j, "implied_omega_p", wp_paper);
            cdpr_json_key_number(&j, "damping_ratio", zeta_paper);
            cdpr_json_end_object(&j);
            if (have_damped) {
                /* the two modes of the platform's yaw and the scenario's damper */
                cdpr_json_key(&j, "with_scenario_damper");
                cdpr_json_begin_array(&j);
                for (int q = 0; q < lin_d.n_modes; ++q) {
                    const cdpr_mode *md = &lin_d.modes[q];
                    if (md->energy[5] + md->energy[6] < 0.5) continue;
                    cdpr_json_begin_object(&j);
                    cdpr_json_key_number(&j, "frequency_hz", md->frequency_hz);
                    cdpr_json_key_number(&j, "damping_ratio", md->damping_ratio);
                    cdpr_json_end_object(&j);
                }
                cdpr_json_end_array(&j);
            }
            cdpr_json_end_object(&j);
            rc = cli_json_finish(&j, "tune-damper");
        } else {
            printf("pose (equilibrium): x %.4f m, y %.4f m, z %.4f m\n", eq.p.x, eq.p.y, eq.p.z);
            printf("yaw stiffness: %.4g N*m/rad condensed (other coordinates free), %.4g N*m/rad with them held\n", k, kd);
            printf("platform J_zz: %.4g kg*m^2 -> yaw natural frequency w_p = %.4f rad/s (%.4f Hz)\n", Jzz, wp, wp / (2 * CDPR_PI));
            printf("yaw mode of the linearised robot (cdpr modes, every coordinate moving): %.4f rad/s\n", w_mode);
            printf("\nDen Hartog damper for J_d = %g kg*m^2 (mu = %.4f):\n", Jd, dh.mass_ratio);
            printf("  frequency ratio f = %.4f, damping ratio zeta = %.4f\n", dh.freq_ratio, dh.damping_ratio);
            printf("  damper.stiffness = %.5g N*m/rad   damper.damping = %.5g N*m*s/rad\n", dh.c_d, dh.b_d);
            printf("\npaper (J_d 4, c_d 3.0728, b_d 0.6171): tuned for w_p = %.4f rad/s, zeta = %.4f\n", wp_paper, zeta_paper);
            printf("to use: --set damper.inertia=%g --set damper.stiffness=%.6g --set damper.damping=%.6g\n", Jd, dh.c_d, dh.b_d);
            if (have_damped) {
                printf("with the scenario's damper (c_d %.5g, b_d %.5g) the yaw and damper modes are:", m->damper.stiffness,
                       m->damper.damping);
                for (int q = 0; q < lin_d.n_modes; ++q) {
                    const cdpr_mode *md = &lin_d.modes[q];
                    if (md->energy[5] + md->energy[6] >= 0.5) printf("  %.4f Hz (zeta %.4f)", md->frequency_hz, md->damping_ratio);
                }
                printf("\n");
            }
        }
    }
    free(l0);
    cdpr_plant_work_destroy(work);
    cli_free_world(&w);
    cdpr_scenario_free(&sc);
    return rc;
}

/* cmd_ik.c — `cdpr ik FILE --pose x,y,z,roll,pitch,yaw [--json]`: eq. 1 and eq. 2 at a pose. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/kinematics.h"
#include "cli.h"

int cmd_ik(int argc, char **argv)
{
    const char *file = NULL, *pose_s = NULL;
    int json = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            puts("usage: cdpr ik ROBOT_OR_SCENARIO.yaml --pose x,y,z,roll,pitch,yaw [--json]\n\n"
                 "Cable vectors l_i = a_i - R b_i - r (eq. 1), lengths, unit vectors and the structure matrix\n"
                 "J^T (eq. 2, moments about the platform origin) at a pose: x, y, z in m, angles in degrees\n"
                 "(Tait-Bryan z-y'-x'').");
            return CLI_OK;
        } else if (!strcmp(argv[i], "--pose") && i + 1 < argc) pose_s = argv[++i];
        else if (!strncmp(argv[i], "--pose=", 7)) pose_s = argv[i] + 7;
        else if (!strcmp(argv[i], "--json")) json = 1;
        else if (argv[i][0] == '-' && argv[i][1] && !(argv[i][1] >= '0' && argv[i][1] <= '9')) {
            fprintf(stderr, "cdpr ik: unknown option '%s'\n", argv[i]);
            return CLI_BAD_INPUT;
        } else if (!file) file = argv[i];
        else { fprintf(stderr, "cdpr ik: one file at a time\n"); return CLI_BAD_INPUT; }
    }
    if (!file || !pose_s) { fprintf(stderr, "usage: cdpr ik FILE --pose x,y,z,roll,pitch,yaw [--json]\n"); return CLI_BAD_INPUT; }
    double v[6];
    if (cli_parse_list(pose_s, v, 6) != 0) {
        fprintf(stderr, "--pose:1:1: pose: expected six numbers x,y,z,roll,pitch,yaw (m, degrees), got '%s'\n", pose_s);
        return CLI_BAD_INPUT;
    }
    cdpr_scenario sc;
    int rc = cli_load_scenario(file, NULL, 0, &sc);
    if (rc != CLI_OK) return rc;
    cdpr_model *m = NULL;
    char err[512];
    if (cdpr_model_create(&sc.robot, &m, err, sizeof err) != CDPR_OK) {
        fprintf(stderr, "%s: %s\n", file, err);
        cdpr_scenario_free(&sc);
        return CLI_BAD_INPUT;
    }
    const double d2r = 3.14159265358979323846 / 180.0;
    cdpr_pose pose = {cdpr_v3(v[0], v[1], v[2]), {v[3] * d2r, v[4] * d2r, v[5] * d2r}};
    int n = m->n_cables;
    cdpr_vec3 *l = malloc(sizeof *l * (size_t)n);
    double *len = malloc(sizeof *len * (size_t)n), *JT = malloc(sizeof *JT * 6 * (size_t)n);
    if (!l || !len || !JT) { free(l); free(len); free(JT); cdpr_model_destroy(m); cdpr_scenario_free(&sc); return CLI_FAILED; }
    cdpr_cable_vectors(m, pose, l, len);
    cdpr_structure_matrix(m, pose, JT);
    if (json) {
        printf("{\n  \"pose\": [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g],\n  \"cables\": [\n", v[0], v[1], v[2], pose.rpy[0],
               pose.rpy[1], pose.rpy[2]);
        for (int i = 0; i < n; ++i) {
            const double *c = JT + 6 * i;
            printf("    {\"index\": %d, \"vector\": [%.17g, %.17g, %.17g], \"length\": %.17g, \"jt\": [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g]}%s\n",
                   i + 1, l[i].x, l[i].y, l[i].z, len[i], c[0], c[1], c[2], c[3], c[4], c[5], i + 1 < n ? "," : "");
        }
        printf("  ]\n}\n");
    } else {
        printf("pose: x %.4f m, y %.4f m, z %.4f m, roll %.4f deg, pitch %.4f deg, yaw %.4f deg\n", v[0], v[1], v[2], v[3], v[4], v[5]);
        printf("%-6s %10s %10s %10s %11s   %-57s\n", "cable", "lx [m]", "ly [m]", "lz [m]", "|l| [m]", "J^T column: ux uy uz | mx my mz [m]");
        for (int i = 0; i < n; ++i) {
            const double *c = JT + 6 * i;
            printf("%-6d %10.5f %10.5f %10.5f %11.6f   %8.5f %8.5f %8.5f | %8.5f %8.5f %8.5f\n", i + 1, l[i].x, l[i].y, l[i].z,
                   len[i], c[0], c[1], c[2], c[3], c[4], c[5]);
        }
    }
    free(l); free(len); free(JT);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return CLI_OK;
}

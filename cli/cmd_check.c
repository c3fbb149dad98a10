/* cmd_check.c — `cdpr check [FILE] [--set KEY=VALUE ...]`: validates a robot or scenario file. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static void usage(FILE *f)
{
    fputs("usage: cdpr check [FILE] [--set KEY=VALUE ...] [--strict]\n"
          "\n"
          "Validates a robot or scenario file (default: the paper's scenario, embedded) with the overrides applied,\n"
          "as `cdpr run` would before simulating: syntax, every value, the robot's physics, the trajectory, the\n"
          "limits of the run, and that the cables hold the platform along the trajectory. Prints one line per\n"
          "problem as FILE:LINE:COL: field.path: what is wrong (a problem that an override brings is reported at\n"
          "the override, --set:N:COL). Then the pre-flight check `cdpr run` makes before simulating: every 0.1 s\n"
          "of the run, the platform at rest under the commanded rest lengths with the towers bending: cables\n"
          "slack or above force_max, the lower cables the estimator needs taut, the platform above the ground,\n"
          "inside the footprint and below the anchors, cables that touch; each finding is a warning with its\n"
          "first time and pose (docs/summary.md#pre-flight). Writes nothing.\n"
          "\n"
          "  --set KEY=VALUE   override a value by its dotted path (repeatable, applied in order)\n"
          "  --strict          a pre-flight finding is an error (exit status 3)\n"
          "Exit status: 0 valid (warnings on stderr), 2 invalid, 3 pre-flight findings under --strict.\n",
          f);
}

int cmd_check(int argc, char **argv)
{
    const char *file = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int n_sets = 0, strict = 0;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); free(sets); return CLI_OK; }
        else if (!strcmp(a, "--set") && i + 1 < argc) sets[n_sets++] = argv[++i];
        else if (!strncmp(a, "--set=", 6)) sets[n_sets++] = a + 6;
        else if (!strcmp(a, "--strict")) strict = 1;
        else if (a[0] == '-') {
            fprintf(stderr, "cdpr check: unknown or incomplete option '%s'\n", a);
            usage(stderr);
            free(sets);
            return CLI_BAD_INPUT;
        } else if (!file) file = a;
        else { fprintf(stderr, "cdpr check: one file at a time ('%s')\n", a); free(sets); return CLI_BAD_INPUT; }
    }
    cdpr_scenario sc;
    cdpr_scenario_world w;
    int rc = cli_prepare(file, sets, n_sets, 1, &sc, &w);
    free(sets);
    if (rc != CLI_OK) return rc;
    const char *name = file ? file : "paper scenario";
    cdpr_warning pre[CLI_PREFLIGHT_MAX];
    int n_pre = 0, found = cli_preflight(w.sim, name, strict, pre, &n_pre);
    printf("%s: valid: %d towers, %d cables, %.1f s to simulate", name, w.model->n_towers, w.model->n_cables,
           cdpr_sim_duration(w.sim));
    if (found > 0) printf("; the pre-flight check found %d problem%s (stderr)", found, found == 1 ? "" : "s");
    printf("\n");
    cdpr_scenario_world_free(&w);
    cdpr_scenario_free(&sc);
    return found < 0 ? CLI_FAILED : found > 0 && strict ? CLI_STRICT : CLI_OK;
}

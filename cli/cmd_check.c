/* cmd_check.c — `cdpr check FILE [--set KEY=VALUE ...]`: validates a robot or scenario file. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cmd_check(int argc, char **argv)
{
    const char *file = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int n_sets = 0;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            puts("usage: cdpr check FILE [--set KEY=VALUE ...]\n\n"
                 "Validates a robot or scenario file: syntax, every value, the robot's physics, the trajectory,\n"
                 "and that the cables hold the platform at the start. Prints one line per problem as\n"
                 "FILE:LINE:COL: field.path: what is wrong. Exit status 0 valid, 2 invalid.");
            free(sets);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--set") && i + 1 < argc) sets[n_sets++] = argv[++i];
        else if (argv[i][0] == '-') { fprintf(stderr, "cdpr check: unknown option '%s'\n", argv[i]); free(sets); return CLI_BAD_INPUT; }
        else if (!file) file = argv[i];
        else { fprintf(stderr, "cdpr check: one file at a time\n"); free(sets); return CLI_BAD_INPUT; }
    }
    if (!file) { fprintf(stderr, "usage: cdpr check FILE\n"); free(sets); return CLI_BAD_INPUT; }
    cdpr_scenario sc;
    int rc = cli_load_scenario(file, sets, n_sets, &sc);
    free(sets);
    if (rc != CLI_OK) return rc;
    cli_world w;
    rc = cli_build_world(&sc, &w);
    if (rc == CLI_OK) {
        cli_diag d = {0, &sc};
        cdpr_sim *sim = NULL;
        cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
        cdpr_status st = cdpr_sim_create_with(w.model, w.traj, &sc.simulation, &sc.output, &mods, &sim, cli_print_issue, &d);
        if (st != CDPR_OK) rc = st == CDPR_ERR_INPUT ? CLI_BAD_INPUT : CLI_FAILED;
        else
            printf("%s: valid: %d towers, %d cables, %.1f s of trajectory\n", file, w.model->n_towers, w.model->n_cables,
                   cdpr_sim_duration(sim));
        cdpr_sim_destroy(sim);
        cli_free_world(&w);
    }
    cdpr_scenario_free(&sc);
    return rc;
}

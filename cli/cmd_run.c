/* cmd_run.c — `cdpr run [SCENARIO.yaml] [-o DIR] [--set KEY=VALUE ...] [--force] [--quiet] [--view]` */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "view.h"

static void usage(FILE *f)
{
    fputs("usage: cdpr run [SCENARIO.yaml] [-o DIR] [--set KEY=VALUE ...] [--force] [--quiet] [--view] [--strict]\n"
          "\n"
          "Simulates a scenario (default: the paper's, embedded) and writes DIR/timeseries.csv,\n"
          "DIR/summary.json and DIR/resolved.yaml (every parameter used; `cdpr run DIR/resolved.yaml`\n"
          "reproduces the run). The output section chooses the time series: output.columns (groups),\n"
          "output.format (csv, npy for numpy.load, none) and output.every (one row in N); docs/scenario.md.\n"
          "\n"
          "  -o DIR            output directory (default: out/run)\n"
          "  --set KEY=VALUE   override a value by its dotted path, e.g. --set simulation.duration=20\n"
          "                    or --set robot.cables[2].E=120e9 (repeatable, applied in order)\n"
          "  --force           write into a non-empty directory that holds no previous cdpr output\n"
          "  --quiet           no progress bar\n"
          "  --view            also write DIR/replay.html, the run's 3D replay (as `cdpr view DIR`)\n"
          "  --strict          a warning fails the run: exit status 3, summary.json status \"failed\"\n"
          "\n"
          "Before simulating, a pre-flight check walks the trajectory (as `cdpr check`; with --strict a finding\n"
          "stops the run before anything is written); what it finds and what\n"
          "the run finds (slack cables, forces above force_max, an invalid estimate, saturated compensation,\n"
          "docs/summary.md lists every code) are warnings: one line each on stderr at the end, and in\n"
          "summary.json, whose status is then \"complete_with_warnings\" instead of \"complete\".\n"
          "Exit status: 0 done, 1 the run failed numerically, 2 bad input, 3 warnings under --strict,\n"
          "130/143 interrupted.\n",
          f);
}

int cmd_run(int argc, char **argv)
{
    const char *file = NULL, *dir = "out/run";
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int n_sets = 0, force = 0, quiet = 0, view = 0, strict = 0;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); free(sets); return CLI_OK; }
        else if (!strcmp(a, "-o") && i + 1 < argc) dir = argv[++i];
        else if (!strcmp(a, "--set") && i + 1 < argc) sets[n_sets++] = argv[++i];
        else if (!strncmp(a, "--set=", 6)) sets[n_sets++] = a + 6;
        else if (!strcmp(a, "--force")) force = 1;
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--view")) view = 1;
        else if (!strcmp(a, "--strict")) strict = 1;
        else if (a[0] == '-' ) { fprintf(stderr, "cdpr run: unknown or incomplete option '%s'\n", a); usage(stderr); free(sets); return CLI_BAD_INPUT; }
        else if (!file) file = a;
        else { fprintf(stderr, "cdpr run: more than one scenario file given ('%s')\n", a); free(sets); return CLI_BAD_INPUT; }
    }
    cdpr_scenario sc;
    cdpr_scenario_world w;
    /* everything is checked, the simulation's set-up included, before the directory is touched */
    int rc = cli_prepare(file, sets, n_sets, 1, &sc, &w);
    free(sets);
    if (rc != CLI_OK) return rc;
    cli_diag d = {0, &sc};
    if (view && view_check_scenario(&sc, cli_print_issue, &d) > 0) {
        cdpr_scenario_world_free(&w);
        cdpr_scenario_free(&sc);
        return CLI_BAD_INPUT;
    }
    /* the pre-flight check, before the directory is touched and any simulated time is spent */
    cdpr_warning pre[CLI_PREFLIGHT_MAX];
    int n_pre = 0, found = cli_preflight(w.sim, file ? file : "paper scenario", strict, pre, &n_pre);
    if (found < 0 || (found > 0 && strict)) {
        if (found > 0)
            fprintf(stderr, "%s: not run: --strict and the pre-flight check found %d problem%s\n",
                    file ? file : "paper scenario", found, found == 1 ? "" : "s");
        cdpr_scenario_world_free(&w);
        cdpr_scenario_free(&sc);
        return found < 0 ? CLI_FAILED : CLI_STRICT;
    }
    rc = cli_prepare_output_dir(dir, force);
    if (rc != CLI_OK) {
        cdpr_scenario_world_free(&w);
        cdpr_scenario_free(&sc);
        return rc;
    }
    cli_run_opts opts = {.dir = dir, .label = file ? file : "paper scenario", .progress = !quiet && cli_stderr_is_tty(), .world = &w, .strict = strict, .n_pre = n_pre, .pre = pre};
    cli_run_result res;
    rc = cli_run_scenario(&sc, &opts, &res);
    if (rc == CLI_OK || rc == CLI_STRICT || rc == CLI_SIGINT || rc == CLI_SIGTERM) {
        printf("%s: ", rc == CLI_OK ? "results" : rc == CLI_STRICT ? "failed (--strict); results" : "interrupted; partial results");
        if (res.series[0]) printf("%s/%s, ", dir, res.series);
        printf("%s/summary.json, %s/resolved.yaml\n", dir, dir);
        if (rc == CLI_OK || rc == CLI_STRICT)
            printf("simulated %.1f s in %.2f s (%.0fx real time); RMS error x %.3g mm, y %.3g mm, z %.3g mm\n",
                   res.stats.t, res.wall_time, res.wall_time > 0 ? res.stats.t / res.wall_time : 0.0,
                   1e3 * cdpr_summary_rms(res.summary, "ex"), 1e3 * cdpr_summary_rms(res.summary, "ey"),
                   1e3 * cdpr_summary_rms(res.summary, "ez"));
        if (res.n_warnings || res.warnings_dropped)
            printf("%ld warning%s (stderr, %s/summary.json)\n", res.n_warnings + res.warnings_dropped,
                   res.n_warnings + res.warnings_dropped == 1 ? "" : "s", dir);
    }
    cli_run_result_free(&res);
    cdpr_scenario_world_free(&w);
    cdpr_scenario_free(&sc);
    if (view && (rc == CLI_OK || rc == CLI_SIGINT || rc == CLI_SIGTERM)) {
        view_options vo = view_default_options();
        view_report vr;
        int vrc = view_write_replay(dir, &vo, "cdpr run --view", &vr);
        if (vrc == CLI_OK) view_print_report(stdout, dir, &vr);
        else if (rc == CLI_OK) rc = vrc;
    }
    return rc;
}

/* cmd_plot.c — `cdpr plot DIR [--format png|svg|both] [--quiet]`: the standard figures of a finished run, or
 * of a study. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "plot.h"

static void usage(FILE *f)
{
    fputs("usage: cdpr plot DIR [--format png|svg|both] [--quiet] [--slices z1,z2,... (a workspace directory)]\n"
          "\n"
          "Draws the standard figures of a run (the output directory of `cdpr run`) from DIR/timeseries.csv\n"
          "into DIR/plots: position_errors (mm), orientation_errors (deg), tensions (N), deflections (mm), and,\n"
          "when the run has them, ez_estimate (estimated vs true vertical error, mm) and yaw_damper (angles in\n"
          "deg, moments M, M_f, M_d in N*m). Each figure is a gnuplot script beside its images\n"
          "(DIR/plots/NAME.gp): edit it and re-run `gnuplot DIR/plots/NAME.gp`. Needs gnuplot.\n"
          "\n"
          "  --format F   png (default), svg or both\n"
          "  --quiet      print nothing but errors\n"
          "On the output directory of `cdpr workspace` it redraws that command's figures from DIR/workspace.csv\n"
          "in DIR: slice_z<Z> at the heights recorded in workspace.json (--slices z1,... for others) and cloud.\n"
          "On a study folder of `cdpr sweep` (runs.csv, study.json) it draws DIR/plots/errors_by_case (box plots\n"
          "of the RMS of e_z, roll, pitch and yaw per case) and, with two varied numeric keys, map_ez_rms (the RMS\n"
          "vertical error over them; crosses: runs that failed or lost a cable's tension).\n"
          "Any number of cables and towers: beyond 12 cables (8 towers) a figure draws the range of each role\n"
          "and the two extreme cables. A figure that fails does not stop the others; each failure is named.\n"
          "Exit status: 0 done, 1 gnuplot missing or a figure failed (named on stderr), 2 bad input.\n",
          f);
}

/* Parses a --format value into a PLOT_* mask; 0 if unknown. */
static int parse_format(const char *s)
{
    if (!strcmp(s, "png")) return PLOT_PNG;
    if (!strcmp(s, "svg")) return PLOT_SVG;
    if (!strcmp(s, "both")) return PLOT_PNG | PLOT_SVG;
    return 0;
}

static void print_made(const char *dir, const plot_run_report *rep, int formats)
{
    printf("figures in %s/plots:", dir);
    for (int k = 0; k < rep->made && k < PLOT_STD_MAX; ++k) {
        printf(" %s%s%s", rep->made_names[k], formats & PLOT_PNG ? ".png" : "",
               formats == (PLOT_PNG | PLOT_SVG) ? "/.svg" : formats == PLOT_SVG ? ".svg" : "");
    }
    printf("\n");
    for (int k = 0; k < rep->skipped && k < PLOT_STD_MAX; ++k) printf("  not drawn: %s\n", rep->skip_notes[k]);
    if (rep->every > 1)
        printf("curves drawn from 1 row in %ld of the %ld rows (the 'every %ld' of each script)\n", rep->every, rep->rows,
               rep->every);
    printf("scripts: %s/plots/*.gp (edit and re-run with gnuplot)\n", dir);
}

/* The figures of a workspace directory (cli/ws_plot.c). */
static int plot_workspace_dir(const char *dir, const char *slices, int formats, int quiet)
{
    double zs[PLOT_WS_MAX_SLICES];
    int nz = 0;
    if (slices) {
        if (cli_parse_doubles(slices, zs, PLOT_WS_MAX_SLICES, &nz) != 0) {
            fprintf(stderr, "cdpr plot: --slices: at most %d finite heights separated by commas\n", PLOT_WS_MAX_SLICES);
            return CLI_BAD_INPUT;
        }
    } else nz = plot_workspace_slices(dir, zs, PLOT_WS_MAX_SLICES);
    plot_ws_report rep;
    int rc = plot_workspace(dir, zs, nz, formats, &rep);
    for (int k = 0; k < rep.n_outside; ++k)
        fprintf(stderr, "cdpr plot: --slices: z = %g m is not a layer of the grid; left out\n", rep.outside[k]);
    if (rc != 0) {
        if (rep.status == PLOT_RUN_NO_GNUPLOT) {
            plot_report_no_gnuplot("cdpr plot", dir);
            return CLI_FAILED;
        }
        fprintf(stderr, "cdpr plot: %s\n", rep.message);
        return rep.bad_input ? CLI_BAD_INPUT : CLI_FAILED;
    }
    if (!quiet) {
        printf("figures in %s:", dir);
        for (int k = 0; k < rep.n_slices; ++k) printf(" %s", rep.names[k]);
        printf(" cloud (%s)\nscripts: %s/*.gp (edit and re-run with gnuplot)\n",
               formats == PLOT_PNG ? "png" : formats == PLOT_SVG ? "svg" : "png, svg", dir);
    }
    return CLI_OK;
}

int cmd_plot(int argc, char **argv)
{
    const char *dir = NULL, *slices = NULL;
    int formats = PLOT_PNG, quiet = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); return CLI_OK; }
        else if ((!strcmp(a, "--format") && i + 1 < argc) || !strncmp(a, "--format=", 9)) {
            const char *v = a[8] == '=' ? a + 9 : argv[++i];
            if (!(formats = parse_format(v))) {
                fprintf(stderr, "cdpr plot: unknown format '%s' (png, svg or both)\n", v);
                return CLI_BAD_INPUT;
            }
        }
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--slices") && i + 1 < argc) slices = argv[++i];
        else if (a[0] == '-') { fprintf(stderr, "cdpr plot: unknown or incomplete option '%s'\n", a); usage(stderr); return CLI_BAD_INPUT; }
        else if (!dir) dir = a;
        else { fprintf(stderr, "cdpr plot: more than one directory given ('%s')\n", a); return CLI_BAD_INPUT; }
    }
    if (!dir) { fprintf(stderr, "cdpr plot: which run? give its output directory\n"); usage(stderr); return CLI_BAD_INPUT; }
    if (plot_is_study(dir)) return plot_study_figures(dir, formats, quiet);
    char probe[4200];
    snprintf(probe, sizeof probe, "%s/workspace.csv", dir);
    int is_ws = access(probe, F_OK) == 0;
    snprintf(probe, sizeof probe, "%s/timeseries.csv", dir);
    if (is_ws && access(probe, F_OK) != 0) return plot_workspace_dir(dir, slices, formats, quiet);
    if (slices) {
        fprintf(stderr, "cdpr plot: --slices is for the output directory of `cdpr workspace`\n");
        return CLI_BAD_INPUT;
    }
    plot_run_report rep;
    int rc = plot_run_figures(dir, formats, &rep);
    if (rc != 0 && rep.status == PLOT_RUN_NO_GNUPLOT) {
        char where[4200];
        snprintf(where, sizeof where, "%s/plots", dir);
        plot_report_no_gnuplot("cdpr plot", where);
        return CLI_FAILED;
    }
    if (rc != 0 && (rep.bad_input || rep.failed == 0)) {
        fprintf(stderr, "cdpr plot: %s\n", rep.message);
        return rep.bad_input ? CLI_BAD_INPUT : CLI_FAILED;
    }
    if (rep.partial)
        fprintf(stderr, "cdpr plot: %s holds the partial time series of a failed run (timeseries.csv.partial; why: "
                        "error.txt): drawn as far as it goes\n", dir);
    if (!quiet && rep.made > 0) print_made(dir, &rep, formats);
    if (rep.failed) {
        for (int k = 0; k < rep.failed && k < PLOT_STD_MAX; ++k) fprintf(stderr, "cdpr plot: failed: %s\n", rep.fail_notes[k]);
        fprintf(stderr, "cdpr plot: %d of %d figures failed (", rep.failed, rep.failed + rep.made);
        for (int k = 0; k < rep.failed && k < PLOT_STD_MAX; ++k)
            fprintf(stderr, "%s%.*s", k ? ", " : "", (int)strcspn(rep.fail_notes[k], ":"), rep.fail_notes[k]);
        fprintf(stderr, rep.made ? "); the others were drawn\n" : "); none was drawn\n");
        return CLI_FAILED;
    }
    return CLI_OK;
}

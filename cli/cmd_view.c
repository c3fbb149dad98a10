/* cmd_view.c — `cdpr view DIR [--deflection-scale K] [--error-scale K] [--frames N] [--quiet]`:
 * a finished run as a 3D replay in DIR/replay.html (view.h, docs/viewer.md). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "view.h"

static void usage(FILE *f)
{
    fputs("usage: cdpr view DIR [--deflection-scale K] [--error-scale K] [--frames N] [--quiet]\n"
          "\n"
          "Writes DIR/replay.html, a 3D replay of the run in DIR (the output directory of `cdpr run`: its\n"
          "timeseries.csv, summary.json and resolved.yaml): towers bending, cables coloured by tension, the\n"
          "platform with its frame, damper and wind force, the target and travelled paths, a time slider and\n"
          "plots of e_z, e_roll, e_pitch, e_yaw. One self-contained file: it opens offline in any browser\n"
          "with WebGL, from disk (docs/viewer.md). The factors can also be changed in the page.\n"
          "\n"
          "  --deflection-scale K   draw the towers' deflection K times larger (default: automatic, the\n"
          "                         largest deflection as 5 % of the tallest tower)\n"
          "  --error-scale K        draw the platform's deviation from its target (position, attitude) and the\n"
          "                         damper's rotation K times larger (default: automatic; 1 = true size)\n"
          "  --frames N             frames of the animation at most (default 3000; the plots use every row)\n"
          "  --quiet                print nothing but errors\n"
          "Exit status: 0 done, 1 cannot write, 2 bad input.\n",
          f);
}

/* Parses a scale factor: a finite number in [1e-3, VIEW_MAX_SCALE]. */
static int parse_scale(const char *opt, const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno == ERANGE || !isfinite(v) || v < 1e-3 || v > VIEW_MAX_SCALE) {
        fprintf(stderr, "cdpr view: %s: '%s' is not a factor between 0.001 and %g\n", opt, s, VIEW_MAX_SCALE);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_frames(const char *s, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno == ERANGE || v < VIEW_MIN_FRAMES || v > VIEW_MAX_FRAMES) {
        fprintf(stderr, "cdpr view: --frames: '%s' is not a whole number between %d and %d\n", s, VIEW_MIN_FRAMES,
                VIEW_MAX_FRAMES);
        return -1;
    }
    *out = (int)v;
    return 0;
}

/* Value of option `name` at argv[*i] given as "--name V" or "--name=V"; NULL when argv[*i] is not it. */
static const char *option_value(int argc, char **argv, int *i, const char *name, int *missing)
{
    size_t n = strlen(name);
    const char *a = argv[*i];
    if (strncmp(a, name, n)) return NULL;
    if (a[n] == '=') return a + n + 1;
    if (a[n]) return NULL;
    if (*i + 1 >= argc) { *missing = 1; return NULL; }
    return argv[++*i];
}

int cmd_view(int argc, char **argv)
{
    const char *dir = NULL;
    view_options o = view_default_options();
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v;
        int missing = 0;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); return CLI_OK; }
        else if ((v = option_value(argc, argv, &i, "--deflection-scale", &missing))) {
            if (parse_scale("--deflection-scale", v, &o.deflection_scale) != 0) return CLI_BAD_INPUT;
        } else if ((v = option_value(argc, argv, &i, "--error-scale", &missing))) {
            if (parse_scale("--error-scale", v, &o.error_scale) != 0) return CLI_BAD_INPUT;
        } else if ((v = option_value(argc, argv, &i, "--frames", &missing))) {
            if (parse_frames(v, &o.max_frames) != 0) return CLI_BAD_INPUT;
        } else if (!strcmp(a, "--quiet")) o.quiet = 1;
        else if (a[0] == '-' || missing) {
            fprintf(stderr, "cdpr view: %s '%s'\n", missing ? "missing the value of" : "unknown option", a);
            usage(stderr);
            return CLI_BAD_INPUT;
        } else if (!dir) dir = a;
        else { fprintf(stderr, "cdpr view: more than one directory given ('%s')\n", a); return CLI_BAD_INPUT; }
    }
    if (!dir) { fprintf(stderr, "cdpr view: which run? give its output directory\n"); usage(stderr); return CLI_BAD_INPUT; }
    view_report rep;
    int rc = view_write_replay(dir, &o, "cdpr view", &rep);
    if (rc == CLI_OK && !o.quiet) {
        view_print_report(stdout, dir, &rep);
        printf("tower deflections rebuilt from the cable tensions: tips within %.2g m of the recorded ones "
               "(largest %.3g m)\n", rep.deflection_check, rep.deflection_max);
    }
    return rc;
}

/* view.h — `cdpr view`: a finished run as a 3D replay in one self-contained HTML page.
 *
 * The page (viewer/replay.html, .css, .js, with three.js from Debian's libjs-three) is embedded in
 * the command at build time; view_write_replay reads a run directory (timeseries.csv, summary.json,
 * resolved.yaml), thins the time series to at most a few thousand frames for the 3D scene and to
 * min/max envelopes for the plots, reconstructs the towers' bent shapes, and writes DIR/replay.html.
 * docs/viewer.md describes the page and how it is tested.
 */
#ifndef CDPR_CLI_VIEW_H
#define CDPR_CLI_VIEW_H

#include <stddef.h>
#include <stdio.h>

#include "cdpr/scenario.h"

/* One file of the page, embedded by CMake (viewer/embed.cmake writes generated/viewer_assets.c). */
typedef struct view_asset {
    const char *name;          /* "replay.html", "replay.css", "replay.js", "three.min.js", "OrbitControls.js" */
    const unsigned char *data; /* its bytes (not NUL-terminated) */
    size_t size;
} view_asset;
extern const view_asset view_assets[];
extern const int view_n_assets;
/* The embedded file of that name, or NULL. */
const view_asset *view_find_asset(const char *name);

/* Limits of the options (checked by view_check_options). */
enum { VIEW_DEFAULT_FRAMES = 3000, VIEW_MIN_FRAMES = 10, VIEW_MAX_FRAMES = 200000, VIEW_PLOT_BUCKETS = 1200 };
#define VIEW_MAX_SCALE 1e6

typedef struct view_options {
    double deflection_scale; /* towers' deflection drawn this many times larger; 0 = automatic */
    double error_scale;      /* the platform's deviation from its target drawn this many times larger; 0 = automatic */
    int max_frames;          /* frames of the 3D scene at most (VIEW_MIN_FRAMES..VIEW_MAX_FRAMES) */
    int quiet;               /* print nothing but errors */
} view_options;

/* What the writer did (for the command's message and for `cdpr paper` / `cdpr run --view`). */
typedef struct view_report {
    long rows;               /* rows of the time series */
    int frames;              /* frames written */
    long stride;             /* every stride-th row is a frame */
    int partial;             /* drawn from the partial time series of a failed or interrupted run */
    double deflection_scale; /* the factors in effect */
    double error_scale;
    double deflection_check; /* m, largest |reconstructed - recorded| tip deflection over the frames */
    double deflection_max;   /* m, largest recorded tip deflection */
    long bytes;              /* size of replay.html */
} view_report;

/* Defaults: automatic scales, VIEW_DEFAULT_FRAMES. */
view_options view_default_options(void);

/* Writes run_dir/replay.html (atomically). Returns CLI_OK, CLI_BAD_INPUT (the directory does not
 * hold a readable run: message printed as FILE[:LINE:COL]: what) or CLI_FAILED (cannot write).
 * who prefixes messages ("cdpr view"). */
int view_write_replay(const char *run_dir, const view_options *opts, const char *who, view_report *rep);

/* Checks that a run of scenario sc can be replayed (its time series is a CSV with the pose, error,
 * cable and tower columns); reports what is not as (path, message) through fn; returns the count. */
int view_check_scenario(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user);

/* Prints the one-line result of view_write_replay on f. */
void view_print_report(FILE *f, const char *run_dir, const view_report *rep);

#endif

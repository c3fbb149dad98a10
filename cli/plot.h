/* plot.h — figures of the cdpr command, drawn by gnuplot.
 *
 * cdpr never draws a pixel itself: it writes a gnuplot script beside the data (NAME.gp, which reads
 * the run's CSV by column name, or a small .dat file for geometry), runs `gnuplot NAME.gp` without a
 * shell, checks its exit status and that the images exist. The script locates its own directory, so
 * a user can edit it and re-run it from anywhere: `gnuplot DIR/plots/position_errors.gp`.
 */
#ifndef CDPR_CLI_PLOT_H
#define CDPR_CLI_PLOT_H

#include <stddef.h>
#include <stdio.h>

/* Image formats (bit mask). */
enum { PLOT_PNG = 1, PLOT_SVG = 2 };

/* Image size: the width of every figure, and the height by number of stacked panels. */
enum { PLOT_WIDTH = 900, PLOT_HEIGHT_1 = 540, PLOT_HEIGHT_2 = 640, PLOT_HEIGHT_3 = 760 };

/* Curves are drawn from about this many rows at most (every n-th row of a longer run). */
enum { PLOT_TARGET_POINTS = 3000 };

/* What a scan of a time-series CSV found: the header, the row count, the first row, and which
 * columns are not zero everywhere. */
typedef struct plot_csv {
    int n_cols;
    char **names;           /* n_cols column names (owned) */
    long rows;              /* data rows */
    double *first;          /* values of the first data row (NAN if none) */
    unsigned char *nonzero; /* 1 when the column holds a value other than 0 somewhere */
    double t_first, t_last; /* s, first and last value of the first column */
} plot_csv;

/* Reads path; returns 0, or -1 with a message in err. */
int plot_csv_scan(const char *path, plot_csv *csv, char *err, size_t err_size);
/* Index of a column by name, or -1. */
int plot_csv_find(const plot_csv *csv, const char *name);
/* 1 when the column exists and is not zero everywhere. */
int plot_csv_has(const plot_csv *csv, const char *name);
/* Frees what the scan holds and zeroes it. */
void plot_csv_free(plot_csv *csv);
/* Plot every n-th row so that at most PLOT_TARGET_POINTS rows are drawn. */
long plot_every(const plot_csv *csv);

/* One curve: column y (times scale) against column x of a CSV read by column name. */
typedef struct plot_curve {
    char data[512];   /* data file, relative to the script's directory */
    char x[48], y[48]; /* column names */
    char minus[48];   /* when set, the curve is column y minus this column */
    double scale;     /* multiplies y (unit conversion, e.g. 1000 for m -> mm) */
    char title[128];  /* legend entry (gnuplot enhanced text: e_x gives a subscript) */
    int literal;      /* 1: print the title as it is (names from files may hold _ or ^) */
    char color[8];    /* "#rrggbb" */
    double width;     /* line width */
    int dash;         /* gnuplot dash type, 1 = solid */
    long every;       /* draw every n-th row */
} plot_curve;

enum { PLOT_MAX_CURVES = 24, PLOT_MAX_PANELS = 4 };

/* One panel of a figure: a y axis with its curves, against time. */
typedef struct plot_panel {
    char title[160];
    char ylabel[64];
    int n_curves;
    plot_curve curves[PLOT_MAX_CURVES];
} plot_panel;

/* A figure: panels stacked vertically, sharing the time axis. */
typedef struct plot_figure {
    char name[32];   /* file stem: NAME.gp, NAME.png, NAME.svg */
    char title[200]; /* over the panels */
    char xlabel[48];
    char note[240];  /* small text at the bottom (what was left out, how the data were thinned) */
    int key_first_only; /* 1: the panels share their legend; show it beside the first only */
    int n_panels;
    plot_panel panels[PLOT_MAX_PANELS];
} plot_figure;

/* Starts an empty figure. */
void plot_figure_init(plot_figure *fig, const char *name, const char *title);
/* Adds a panel and returns it (NULL when full). */
plot_panel *plot_add_panel(plot_figure *fig, const char *title, const char *ylabel);
/* Adds a curve to a panel; returns it (NULL when full). */
plot_curve *plot_add_curve(plot_panel *p, const char *data, const char *x, const char *y, double scale,
                           const char *title, const char *color, long every);
/* Removes the panels without curves; returns the number left. */
int plot_drop_empty_panels(plot_figure *fig);

/* Writes DIR/NAME.gp for a time-series figure (atomically); returns 0 or -1. */
int plot_write_figure_script(const char *dir, const plot_figure *fig, int formats, const char *generator);

/* Parts of a script: the head (comments, `formats`, going to the script's directory), the opening
 * of the loop over formats (terminal and output), and the end of the loop. plot_script_begin is
 * head + whitespace-separated data + loop, for hand-written scripts of .dat files (3-D figures). */
void plot_script_head(FILE *f, const char *name, const char *generator, int formats);
void plot_script_loop(FILE *f, const char *name, int width, int height);
void plot_script_begin(FILE *f, const char *name, const char *generator, int formats, int width, int height);
void plot_script_end(FILE *f);
/* Writes s as a gnuplot single-quoted string. */
void plot_quote(FILE *f, const char *s);

/* Outcome of running gnuplot. */
typedef enum plot_run_status { PLOT_RUN_OK = 0, PLOT_RUN_FAILED = 1, PLOT_RUN_NO_GNUPLOT = 2 } plot_run_status;

/* Runs `gnuplot DIR/NAME.gp` (the program named by $CDPR_GNUPLOT, default "gnuplot", found on PATH;
 * no shell), waits for it, checks its exit status and that DIR/NAME.png / .svg exist and are not
 * empty. gnuplot's messages go to DIR/.NAME.log and are printed on stderr if it fails or warns. */
plot_run_status plot_run_gnuplot(const char *dir, const char *name, int formats, char *msg, size_t msg_size);
/* Prints the message for a missing gnuplot on stderr. */
void plot_report_no_gnuplot(const char *who, const char *where);

/* Removes DIR/NAME.{gp,png,svg,dat} (the files a figure writes); missing files are fine. */
void plot_remove_figure_files(const char *dir, const char *name);

/* One error component of the output: column name, label (enhanced text), scale to the unit shown. */
typedef struct plot_component {
    const char *column; /* "ex" */
    const char *label;  /* "e_x" */
    double scale;       /* 1000 (m -> mm) or 180/pi (rad -> deg) */
    const char *unit;   /* "mm" or "°" */
} plot_component;
/* Components 0..2 are ex, ey, ez (mm), 3..5 eroll, epitch, eyaw (deg). */
const plot_component *plot_error_component(int k);

/* Names and roles of a run's cables (for legends and colours). */
typedef struct plot_cables {
    int n;
    char names[64][48];
    int role[64]; /* cdpr_cable_role */
} plot_cables;
/* The cables of a run: cable<i>_tension columns of the CSV, named and given roles from
 * run_dir/resolved.yaml when it can be read. */
void plot_read_cables(const char *run_dir, const plot_csv *csv, plot_cables *out);

/* Curve sets for panels (columns missing from the CSV are left out). */
void plot_add_error_curves(plot_panel *p, const plot_csv *csv, const char *data, int first_component);
void plot_add_tension_curves(plot_panel *p, const plot_csv *csv, const char *data, const plot_cables *cables);
void plot_add_deflection_curves(plot_panel *p, const plot_csv *csv, const char *data);
void plot_add_estimate_curves(plot_panel *p, const plot_csv *csv, const char *data);
void plot_add_yaw_angle_curves(plot_panel *p, const plot_csv *csv, const char *data);
void plot_add_yaw_moment_curves(plot_panel *p, const plot_csv *csv, const char *data);
/* Sets the figure's note on thinning when a run has more than PLOT_TARGET_POINTS rows. */
void plot_note_thinning(plot_figure *fig, const plot_csv *csv);

/* Standard figures of a finished run directory (DIR/timeseries.csv, and DIR/resolved.yaml for the
 * cable names and roles), written into DIR/plots. */
typedef struct plot_run_report {
    int made;           /* figures drawn */
    int skipped;        /* optional figures left out (columns missing or all zero) */
    char made_names[8][32];
    char skip_notes[8][160];
    plot_run_status status;
    int bad_input;      /* 1: the directory holds no usable time series */
    int partial;        /* 1: drawn from the partial time series of a failed run */
    char message[400];
} plot_run_report;

/* Draws the standard figures of a run: position_errors, orientation_errors, tensions, deflections,
 * and, when their columns hold data, ez_estimate and yaw_damper. Returns 0 when all went well, -1
 * otherwise (rep->status tells whether gnuplot was missing). */
int plot_run_figures(const char *run_dir, int formats, plot_run_report *rep);
/* Same, from a time series already scanned; csv_name is its file name in run_dir. */
int plot_run_figures_scanned(const char *run_dir, const plot_csv *csv, const char *csv_name, int formats,
                             plot_run_report *rep);

/* The colours used for series 0, 1, 2, ... (a palette readable by colour-blind people). */
const char *plot_color(int k);

#endif

/* plot.h — figures of the cdpr command, drawn by gnuplot.
 *
 * cdpr never draws a pixel itself: it writes a gnuplot script beside the data (NAME.gp, which reads
 * the run's CSV by column name, or a small .dat file for geometry), runs `gnuplot NAME.gp` without a
 * shell, checks its exit status and that the images exist. The script locates its own directory, so
 * a user can edit it and re-run it from anywhere: `gnuplot DIR/plots/position_errors.gp`.
 *
 * A figure is a set of panels on rows that share the time axis; a row may hold several panels side
 * by side (a short transient beside the settled part, or one run per column). Figures work for any
 * number of cables and towers: up to PLOT_MAX_SINGLE cables (or towers) are drawn one curve each;
 * more are drawn as the band between the lowest and the highest value at each time, with the two
 * extreme ones as curves of their own. gnuplot reads at most 13 value columns at once, so the data
 * are read into as many datablocks as needed.
 */
#ifndef CDPR_CLI_PLOT_H
#define CDPR_CLI_PLOT_H

#include <stddef.h>
#include <stdio.h>

/* Image formats (bit mask). */
enum { PLOT_PNG = 1, PLOT_SVG = 2 };

/* Image size: the default width, and the height of the single-row figures of fig01-fig02. */
enum { PLOT_WIDTH = 900, PLOT_HEIGHT_1 = 540 };

/* Curves are drawn from about this many rows at most (every n-th row of a longer run). */
enum { PLOT_TARGET_POINTS = 3000 };

/* Most cables (or towers) of a panel drawn one curve each; more are drawn as a band. */
enum { PLOT_MAX_SINGLE = 12, PLOT_MAX_SINGLE_TOWERS = 8 };

/* A time-series CSV read into memory: the header, the row count, every column's first value and
 * range over all rows, and the rows a figure draws (1 in `every`). */
typedef struct plot_csv {
    int n_cols;
    char **names;           /* n_cols column names (owned) */
    long rows;              /* data rows in the file */
    long every;             /* 1 row in `every` is kept and drawn: rows 0, every, 2 every, ... */
    long n_kept;
    double *kept;           /* n_kept x n_cols, row by row */
    double *first;          /* values of the first data row (NAN if none) */
    double *min, *max;      /* range of each column over all rows (NAN when no finite value) */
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
/* The file of a run's plots/ that holds the rows its figures draw (plot_csv_write_kept). */
#define PLOT_KEPT_NAME "data.csv"

/* Plot every n-th row so that at most PLOT_TARGET_POINTS rows are drawn. */
long plot_every(const plot_csv *csv);
/* Writes dir/name (atomically): the header and the rows csv keeps (0, every, 2 every, ...) of the
 * file src that csv was scanned from, copied byte for byte; the figures read it instead of src,
 * which spares gnuplot the parsing of every row. Returns 0 or -1. */
int plot_csv_write_kept(const plot_csv *csv, const char *src, const char *dir, const char *name);

/* A curve is a line (column y, or y minus another column, times scale) or a band between the
 * lowest and highest of several columns at each time (filled). */
typedef enum plot_curve_kind { PLOT_LINE = 0, PLOT_BAND = 1 } plot_curve_kind;

typedef struct plot_curve {
    plot_curve_kind kind;
    const plot_csv *src; /* the data read into memory (not owned): ranges and transients */
    char data[512];      /* data file, relative to the script's directory */
    char x[48], y[48];   /* column names (line) */
    char minus[48];      /* when set, the line is column y minus this column */
    int ix, iy, iminus;  /* their indices in src (-1 if none) */
    int group, n_group;  /* band: its columns are fig->pool[group .. group + n_group) */
    double scale;        /* multiplies y (unit conversion, e.g. 1000 for m -> mm) */
    char title[128];     /* legend entry (gnuplot enhanced text: e_x gives a subscript); "" = none */
    int literal;         /* 1: print the title as it is (names from files may hold _ or ^) */
    char color[8];       /* "#rrggbb" */
    double width;        /* line width */
    int dash;            /* gnuplot dash type, 1 = solid */
    long every;          /* draw every n-th row */
    long row0, row1;     /* only the data rows row0..row1 (0-based) when row1 >= 0 (a detail) */
} plot_curve;

enum { PLOT_MAX_CURVES = 24, PLOT_MAX_PANELS = 12, PLOT_MAX_THIN = 4 };

/* One panel: a y axis with its curves, against time, at a place of the figure's grid. */
typedef struct plot_panel {
    char title[160];
    char ylabel[64];
    int row;                  /* 0 = the top row */
    double u0, u1;            /* its horizontal extent in the row, as fractions of the plot area */
    double x_lo, x_hi;        /* s, the time shown; NAN = the data's */
    double y_lo, y_hi;        /* NAN = automatic */
    int key;                  /* 1: its legend is drawn at the right of its row */
    char note[160];           /* small text in the panel's top-left corner (e.g. an RMS value) */
    int n_curves;
    plot_curve curves[PLOT_MAX_CURVES];
} plot_panel;

/* A figure: rows of panels sharing the time axis. */
typedef struct plot_figure {
    char name[32];   /* file stem: NAME.gp, NAME.png, NAME.svg */
    char title[200]; /* over the panels */
    char xlabel[48];
    int width;       /* px; 0 = PLOT_WIDTH */
    int row_height;  /* px per row; 0 = by the number of rows */
    int n_panels;
    plot_panel panels[PLOT_MAX_PANELS];
    int *pool;       /* column indices of the bands (owned) */
    int pool_n, pool_cap;
    int overflow;    /* 1: a panel or curve did not fit (the figure is incomplete) */
    int n_thin;      /* thinned copies of data files (plot_figure_read_thinned) */
    struct {
        char full[512], thin[512];
        long every;
    } thin[PLOT_MAX_THIN];
} plot_figure;

/* Starts an empty figure (plot_figure_free releases what it allocates). */
void plot_figure_init(plot_figure *fig, const char *name, const char *title);
void plot_figure_free(plot_figure *fig);
/* Adds a panel on a new row below the others, full width, with a legend; NULL when full. */
plot_panel *plot_add_panel(plot_figure *fig, const char *title, const char *ylabel);
/* Adds a panel at a row and horizontal extent; NULL when full. */
plot_panel *plot_add_panel_at(plot_figure *fig, int row, double u0, double u1, const char *title, const char *ylabel);
/* Adds a line of column y (times scale) against column x of csv, read from data; NULL when full
 * or when a column is missing. */
plot_curve *plot_add_curve(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data, const char *x,
                           const char *y, double scale, const char *title, const char *color);
/* Adds the band between the lowest and the highest of columns cols[0..n) of csv. */
plot_curve *plot_add_band(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data, const int *cols,
                          int n, double scale, const char *title, const char *color);
/* Says that the file thin (relative to the script, like full) holds rows 0, every, 2 every, ... of
 * full (plot_csv_write_kept): curves of full drawn 1 row in `every` are read from it instead. */
void plot_figure_read_thinned(plot_figure *fig, const char *full, const char *thin, long every);
/* Removes the panels without curves and renumbers the rows; returns the number of panels left. */
int plot_drop_empty_panels(plot_figure *fig);
/* Sets the y range of every panel of a row to the range of all their curves (with a margin). */
void plot_share_y(plot_figure *fig, int row);
/* When a curve starts with a transient far larger than what follows (the first seconds of a
 * compensation, say), splits every row into a narrow panel of the transient and a wide one of the
 * settled part at its own scale; returns the time of the split (s) or NAN when there is none. */
double plot_split_transient(plot_figure *fig);
/* Adds, at the right of every row, a panel of `width` seconds around the largest |value| of curve
 * c (to show what a long noisy run hides); returns the detail's start time, or NAN. */
double plot_add_detail(plot_figure *fig, const plot_curve *c, double width);
/* Range of a curve's values between times t0 and t1 (the rows drawn); returns 0, or -1 if none. */
int plot_curve_range(const plot_figure *fig, const plot_curve *c, double t0, double t1, double *lo, double *hi);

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

/* One script to draw: where, what, and (once run) how it went. */
typedef struct plot_job {
    char dir[4096];
    char name[32];
    int formats;
    plot_run_status status;
    char msg[400];
    double seconds; /* wall time gnuplot took */
} plot_job;
/* Runs the job's gnuplot and waits for that process only (any number of threads may run jobs at
 * once; nothing else of the process is waited for). */
void plot_job_run(plot_job *job);
/* Runs jobs[0..n) in one gnuplot process (a driver script calls each in turn, with `reset session`
 * between them: each draws as it would alone, and the images are the same bytes), which spares the
 * start of a gnuplot per script; when that process fails, each job is run on its own, so that
 * every job still gets its own outcome and one failure does not stop the others. */
void plot_jobs_run_together(plot_job *jobs, int n);

/* Several scripts drawn at once (at most `parallel` gnuplot processes): add them, then run. */
enum { PLOT_BATCH_MAX = 32 };
typedef struct plot_batch {
    int n;
    plot_job job[PLOT_BATCH_MAX];
} plot_batch;
/* Adds a script; returns its index, or -1 when the batch is full. */
int plot_batch_add(plot_batch *b, const char *dir, const char *name, int formats);
/* Runs every script of the batch, `parallel` at a time; each job gets its status and message. It
 * waits for any child process, so it is not for a program that runs other children meanwhile. */
void plot_batch_run(plot_batch *b, int parallel);

/* Prints the message for a missing gnuplot on stderr. */
void plot_report_no_gnuplot(const char *who, const char *where);

/* 1 when dir holds a study of `cdpr sweep` (study.json and runs.csv). */
int plot_is_study(const char *dir);
/* `cdpr plot DIR` on a study (cli/plot_study.c): box plots per case, a map over two varied numeric keys;
 * returns a CLI_* status. */
int plot_study_figures(const char *dir, int formats, int quiet);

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

/* Names, roles and towers of a run's cables (for legends, colours and line styles). */
typedef struct plot_cables {
    int n;
    char (*names)[48]; /* n names (owned) */
    int *role;         /* cdpr_cable_role */
    int *tower;        /* 0-based tower holding it, -1 for a fixed point or unknown */
    int n_towers;      /* towers of the run (tower<j>_deflection columns) */
} plot_cables;
/* The cables of a run: cable<i>_tension columns of the CSV, named and given roles and towers from
 * run_dir/resolved.yaml when it can be read. Returns 0, or -1 out of memory. */
int plot_read_cables(const char *run_dir, const plot_csv *csv, plot_cables *out);
void plot_cables_free(plot_cables *c);

/* Curve sets for panels (columns missing from the CSV are left out). Errors: components first ..
 * first + n - 1 of plot_error_component. Tensions and deflections: one curve per cable or tower,
 * coloured by tower (the same colours in both), dashed by role; a band with its extremes beyond
 * PLOT_MAX_SINGLE cables or PLOT_MAX_SINGLE_TOWERS towers. Tensions: only the cables of role only_role
 * (a cdpr_cable_role), or every cable when it is -1. */
void plot_add_error_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data, int first, int n);
void plot_add_tension_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data,
                             const plot_cables *cables, int only_role);
void plot_add_deflection_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data);
void plot_add_estimate_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data);
void plot_add_yaw_angle_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data);
void plot_add_yaw_moment_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data);
/* 1 when the run carried a torsional damper (its columns hold data). */
int plot_has_damper(const plot_csv *csv);

/* Standard figures of a finished run directory (DIR/timeseries.csv, and DIR/resolved.yaml for the
 * cable names, roles and towers), written into DIR/plots. */
enum { PLOT_STD_MAX = 8 };
typedef struct plot_run_report {
    int made;           /* figures drawn */
    int skipped;        /* optional figures left out (columns missing or all zero) */
    int failed;         /* figures that could not be drawn (the others still are) */
    char made_names[PLOT_STD_MAX][32];
    char skip_notes[PLOT_STD_MAX][160];
    char fail_notes[PLOT_STD_MAX][440];
    long every, rows;   /* the thinning of the curves: 1 row in `every` of `rows` */
    plot_run_status status; /* PLOT_RUN_NO_GNUPLOT when gnuplot is missing */
    int bad_input;      /* 1: the directory holds no usable time series */
    int partial;        /* 1: drawn from the partial time series of a failed run */
    char message[400];  /* why nothing could be drawn, or the first failure */
} plot_run_report;

/* Draws the standard figures of a run: position_errors, orientation_errors, tensions, deflections,
 * and, when their columns hold data, ez_estimate and yaw_damper. A figure that fails does not
 * stop the others. Returns 0 when all went well, -1 otherwise (rep says what failed). */
int plot_run_figures(const char *run_dir, int formats, plot_run_report *rep);
/* Same, from a time series already scanned; csv_name is its file name in run_dir. */
int plot_run_figures_scanned(const char *run_dir, const plot_csv *csv, const char *csv_name, int formats,
                             plot_run_report *rep);
/* The same in two steps, for a caller that runs gnuplot itself: prepare writes run_dir/plots/
 * (data.csv, the rows the figures draw, and each figure's script) and adds a job per figure to
 * batch (emptied first); returns -1 when nothing can be drawn (rep->message says why). Once the
 * jobs have run, collect fills rep from their outcomes; returns 0 when every figure was drawn. */
int plot_run_prepare(const char *run_dir, const plot_csv *csv, const char *csv_name, int formats, plot_run_report *rep,
                     plot_batch *batch);
int plot_run_collect(plot_run_report *rep, const plot_batch *batch);

/* The colours used for series 0, 1, 2, ... (a palette readable by colour-blind people). */
const char *plot_color(int k);

/* ---- workspace figures (ws_plot.c) ---- */
enum { PLOT_WS_MAX_SLICES = 8 };

/* What plot_workspace drew. */
typedef struct plot_ws_report {
    int n_slices;                          /* slice figures made */
    char names[PLOT_WS_MAX_SLICES][32];    /* their names, slice_z<Z> */
    double z[PLOT_WS_MAX_SLICES];          /* m, their layers' heights */
    int n_outside;                         /* asked heights farther than half a step from every layer */
    double outside[PLOT_WS_MAX_SLICES];
    long count[3];                         /* poses of the rigid, compliant and estimator classes */
    int made;                              /* figures drawn */
    plot_run_status status;                /* PLOT_RUN_NO_GNUPLOT when gnuplot is missing */
    int bad_input;                         /* 1 when DIR holds no workspace table */
    char message[600];
} plot_ws_report;

/* Draws the figures of a workspace directory from DIR/workspace.csv: slice_z<Z> (the layers nearest to
 * zs[0..n_zs-1], the classes side by side as heat maps) and cloud (the classes' point clouds side by
 * side), each NAME.gp beside NAME.dat; earlier slice and cloud files are removed first. Returns 0, or -1
 * with rep->message (rep->status PLOT_RUN_NO_GNUPLOT when gnuplot is missing). */
int plot_workspace(const char *dir, const double *zs, int n_zs, int formats, plot_ws_report *rep);
/* Removes the figure files of an earlier drawing in DIR: slice_z*.{gp,dat,png,svg}, cloud.*. */
void plot_workspace_remove_figures(const char *dir);
/* The slice heights recorded in DIR/workspace.json ("slices"), at most max; 0 when none. */
int plot_workspace_slices(const char *dir, double *zs, int max);

#endif

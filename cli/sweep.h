/* sweep.h — `cdpr sweep`: a study of many runs of one base scenario (docs/sweep.md).
 *
 * sweep_spec.c   the study file: parsing, checking, and the runs it defines (run index -> overrides)
 * sweep_run.c    one run -> its record (the JSON text of DIR/runs/NNNNN.json), records read back
 * sweep_exec.c   the runs on threads of one process, the records on disk, resuming, progress
 * sweep_table.c  DIR/runs.csv and DIR/study.json from the records
 * sweep_mpi.c    the runs spread over MPI ranks (compiled only when CMake finds MPI)
 * cmd_sweep.c    the command line
 */
#ifndef CDPR_CLI_SWEEP_H
#define CDPR_CLI_SWEEP_H

#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>

#include "cli.h"

/* ---- the study file ---- */

/* What each run keeps beside its record (per_run). */
enum { SWEEP_KEEP_NONE = 0, SWEEP_KEEP_SUMMARY = 1, SWEEP_KEEP_FULL = 2 };
/* How a varied key takes its values. */
enum { SWEEP_LIST = 0, SWEEP_DRAW = 1, SWEEP_SEED = 2 };
/* Distributions of random draws. */
enum { SWEEP_UNIFORM = 0, SWEEP_NORMAL = 1, SWEEP_LOG_UNIFORM = 2 };
/* Sampling of the random draws. */
enum { SWEEP_RANDOM = 0, SWEEP_LATIN = 1 };

/* One value as the loader's override takes it (KEY=TEXT), and where it was written in the study file. */
typedef struct sweep_value {
    char *text;      /* YAML flow text */
    int line, col;   /* its place in the study file (0 when generated without a place) */
} sweep_value;

/* One override (a `set` entry or a case's): dotted key, value, places. */
typedef struct sweep_set {
    char *key;
    int key_line, key_col;
    sweep_value value;
} sweep_set;

/* A named bundle of overrides (cases:). */
typedef struct sweep_case {
    char *name;
    int line, col;
    sweep_set *sets;
    int n_sets;
} sweep_case;

/* A varied key (vary:, or a seed of replicates:), in file order. */
typedef struct sweep_key {
    char *path;          /* the dotted path, also its column in runs.csv */
    int line, col;       /* of the key */
    int kind;            /* SWEEP_LIST, SWEEP_DRAW, SWEEP_SEED */
    sweep_value *values; /* SWEEP_LIST: the values, in order */
    int n_values;
    int dist;            /* SWEEP_DRAW: the distribution */
    double a, b;         /* its parameters (uniform/log-uniform: bounds; normal: mean, standard deviation) */
    int spec_line, spec_col; /* SWEEP_DRAW, SWEEP_LIST ranges: the place of the value's specification */
    int draw_index;      /* SWEEP_DRAW: its column in the draws table */
} sweep_key;

/* A loaded study. */
typedef struct sweep_spec {
    char *file;               /* the study file as named on the command line */
    char *text;               /* its contents */
    size_t text_len;
    char *scenario;           /* the base scenario's path as resolved (NULL: the embedded paper scenario) */
    char *scenario_text;      /* its contents */
    size_t scenario_len;
    const char *scenario_name; /* for messages: the path, or "<embedded paper scenario>" */
    uint64_t seed;            /* the study seed */
    sweep_set *sets;          /* fixed overrides, in order */
    int n_sets;
    sweep_case *cases;        /* named bundles, the slowest dimension (none: n_cases = 0) */
    int n_cases;
    sweep_key *keys;          /* varied keys, in file order, then the replicate seeds */
    int n_keys;
    int n_draw_keys;          /* keys of kind SWEEP_DRAW */
    long samples;             /* random draws per cell of the grid (0 when nothing is drawn) */
    int sampling;             /* SWEEP_RANDOM or SWEEP_LATIN */
    double *draws;            /* samples x n_draw_keys values, already rounded to what the runs use */
    long replicates;          /* replicate count (0: none) */
    int paired;               /* 1: replicate r has the same seeds in every cell */
    int keep;                 /* SWEEP_KEEP_* */
    long keep_first;          /* only runs below this index keep their outputs (-1: all) */
    long n_runs;              /* the study's size */
    long n_cells;             /* cells of the grid (cases x list keys): the groups of study.json */
    uint64_t fingerprint;     /* of the study file and the base scenario: records of another study are refused */
} sweep_spec;

/* Reports a problem of the study file as FILE:LINE:COL: key: message (counted in the diag). */
typedef struct sweep_diag {
    int count;
    int shown;           /* printed so far (at most SWEEP_MAX_SHOWN, then a count) */
    int quiet;           /* count only (MPI ranks other than 0) */
    const sweep_spec *spec;
} sweep_diag;
enum { SWEEP_MAX_SHOWN = 20 };
void sweep_report(sweep_diag *d, const char *file, int line, int col, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));

/* Loads and checks the study file (not yet the runs' scenarios). Returns CLI_OK or CLI_BAD_INPUT. */
int sweep_spec_load(const char *file, sweep_spec *spec, sweep_diag *d);
void sweep_spec_free(sweep_spec *spec);

/* The overrides of one run, in the order they are applied, and the values of its varied columns. */
typedef struct sweep_run_def {
    long index;
    int n;                    /* overrides */
    char **texts;             /* "key=value" */
    const char **keys;        /* the key of each (points into the spec) */
    int *line, *col;          /* places of each override's key and value in the study file */
    int *vline, *vcol;
    int n_cells;              /* varied columns: case (when cases), then each key */
    char **cells;             /* their text in runs.csv (points into texts or the spec) */
    long cell;                /* the grid cell (group) of the run */
} sweep_run_def;

/* Fills def with run index's overrides. Returns 0, or -1 when out of memory. */
int sweep_run_def_make(const sweep_spec *spec, long index, sweep_run_def *def);
void sweep_run_def_free(sweep_run_def *def);
/* Names of the varied columns of runs.csv (n_cells of a run def). */
int sweep_columns(const sweep_spec *spec, const char **names, int max);

/* Loads each run's scenario and builds its model and trajectory, reporting every distinct problem at
 * its place in the study file (or the base scenario). Returns CLI_OK or CLI_BAD_INPUT. */
int sweep_check_runs(const sweep_spec *spec, sweep_diag *d);

/* ---- one run ---- */

/* Statuses of a run in runs.csv. */
enum { SWEEP_COMPLETE = 0, SWEEP_FAILED = 1, SWEEP_INVALID = 2, SWEEP_CRASHED = 3, SWEEP_N_STATUS = 4 };
const char *sweep_status_name(int status);
/* Classes of metrics: their order in runs.csv. */
enum { SWEEP_M_ERROR = 0, SWEEP_M_WARNINGS = 1, SWEEP_M_OTHER = 2 };

/* Where a run is computed (the timing block of its record). */
typedef struct sweep_where {
    int rank;
    const char *host;
    long pid;      /* of the process running it (0: this process) */
} sweep_where;

/* Runs one run of the study and returns its record's JSON text (malloc'd), or NULL when it was stopped
 * by *stop (nothing to record). out_dir is the study directory (per-run outputs go below it). */
char *sweep_run_one(const sweep_spec *spec, long index, const char *out_dir, const atomic_int *stop,
                    const sweep_where *where);
/* The record of a run the process died in twice (status crashed). */
char *sweep_record_crashed(const sweep_spec *spec, long index, const char *message);

/* A record read back. */
typedef struct sweep_record {
    long run;
    int status;
    char *message;
    int n;             /* metrics, in their order in the record */
    char **names;
    double *values;    /* NAN for null */
    unsigned char *klass; /* SWEEP_M_ERROR (<column>_rms, _max), SWEEP_M_WARNINGS, SWEEP_M_OTHER */
    double wall_time, cpu_time, sim_time; /* s (NAN when unknown) */
    int rank;
} sweep_record;

/* Parses a record's text; checks it belongs to this study and run. Returns 0, or -1 (why in err). */
int sweep_record_parse(const sweep_spec *spec, long index, const char *text, size_t len, sweep_record *r,
                       char *err, size_t err_size);
void sweep_record_free(sweep_record *r);

/* ---- the study directory ---- */

/* Path of run index's record (kind "json"), attempt marker ("start") or output folder (kind NULL). */
void sweep_path(const sweep_spec *spec, const char *dir, long index, const char *kind, char *buf, size_t size);
/* 1 when run index has a valid record in dir. */
int sweep_record_exists(const sweep_spec *spec, const char *dir, long index);
/* Writes a record atomically (temporary + rename) and removes the run's attempt marker. Returns 0 or -1. */
int sweep_record_store(const sweep_spec *spec, const char *dir, long index, const char *text);

/* The runs still to do and what to do with suspects (runs in flight when a process died). */
typedef struct sweep_queue {
    const sweep_spec *spec;
    const char *dir;
    long *pending;       /* run indices to do, in dispatch order (suspects first) */
    long n_pending, next;
    unsigned char *alone; /* per pending entry: run it with nothing else in flight */
    long in_flight;      /* dispatched, not yet done */
    int alone_running;   /* a run that must be alone is in flight */
    long done, failed, crashed, invalid; /* finished in this process (by status) */
    int io_errors;       /* records that could not be stored */
    sweep_where where;   /* where runs are dispatched from (rank 0's host): attempt markers name it */
    long skipped;        /* already recorded when the study started */
    long total;
} sweep_queue;

/* Scans dir: skips recorded runs, records runs that died alone as crashed, orders suspects first. Prints
 * what it finds about suspects (unless quiet). Returns CLI_OK or CLI_FAILED. */
int sweep_queue_init(sweep_queue *q, const sweep_spec *spec, const char *dir, int quiet);
void sweep_queue_free(sweep_queue *q);
/* Next run to dispatch: 1 with *index (its attempt marker written, rank/host noted), 0 when none is left,
 * -1 when one may come later (a run that must be alone waits for the others, or is in flight). */
int sweep_queue_next(sweep_queue *q, long *index, const sweep_where *where);
/* A dispatched run finished: store its record (text NULL: it was stopped, its marker is removed). */
int sweep_queue_done(sweep_queue *q, long index, const char *text);

/* Prepares the study directory: creates it, refuses a folder of another study (or a non-empty folder that
 * is no cdpr output) unless restart, writes the study's marker. Returns CLI_OK or CLI_BAD_INPUT. */
int sweep_prepare_dir(const sweep_spec *spec, const char *dir, int restart);

/* ---- running a study ---- */

/* Options of a study's execution. */
typedef struct sweep_opts {
    const char *dir;
    int jobs;          /* worker threads in this process */
    int progress;      /* a progress bar on stderr (a terminal) */
    int quiet;         /* no progress line at all */
} sweep_opts;

/* Timing of a study's execution (study.json's timing block). */
typedef struct sweep_timing {
    double wall_time;  /* s, of this execution */
    double cpu_time;   /* s, of the process(es), user + system */
    int workers;       /* threads x ranks */
    int ranks;
    long computed;     /* runs computed in this execution */
} sweep_timing;

/* Runs every pending run on opts->jobs threads. Returns CLI_OK when every run has a record, or the
 * signal's exit status. */
int sweep_execute(const sweep_spec *spec, const sweep_opts *opts, sweep_timing *timing);

/* Where a pool of worker threads takes its runs from; both called with the pool's lock held. next: 1 and
 * *index, 0 when none is left, -1 when one may come later; done: the record text (NULL: stopped), taken. */
typedef struct sweep_source {
    int (*next)(void *ctx, long *index);
    void (*done)(void *ctx, long index, char *text);
    void *ctx;
} sweep_source;
typedef struct sweep_pool sweep_pool;
/* Starts jobs worker threads (SIGINT and SIGTERM blocked in them). */
sweep_pool *sweep_pool_start(const sweep_spec *spec, const char *dir, int jobs, const sweep_source *src,
                             const sweep_where *where);
void sweep_pool_lock(sweep_pool *p);
void sweep_pool_unlock(sweep_pool *p);
/* Wakes the workers (the source has something new). Lock held. */
void sweep_pool_notify(sweep_pool *p);
/* Waits up to seconds for a change (lock held). */
void sweep_pool_wait(sweep_pool *p, double seconds);
/* Passes a caught signal to the workers (lock held): runs in flight stop unrecorded. */
void sweep_pool_check_signal(sweep_pool *p);
int sweep_pool_live(const sweep_pool *p);
int sweep_pool_workers(const sweep_pool *p);
/* The signal that stopped the pool (0: none). */
int sweep_pool_stopped(const sweep_pool *p);
/* Joins the workers (all of them must have ended) and frees the pool. */
void sweep_pool_finish(sweep_pool *p);
/* The queue as a pool's source. */
sweep_source sweep_queue_source(sweep_queue *q);
/* CPU time of the process so far, s. */
double sweep_process_cpu(void);
/* Says how the execution ended; returns the exit status (CLI_OK when every run is recorded). */
int sweep_finish_message(const sweep_queue *q, int sig, const char *dir);

/* Progress line state (stderr). */
typedef struct sweep_progress {
    int tty, quiet;
    double t0, last;
    long total, skipped;
} sweep_progress;
void sweep_progress_draw(sweep_progress *p, const sweep_queue *q, int final);

/* Writes DIR/runs.csv and DIR/study.json from the records of every run. Returns CLI_OK or CLI_FAILED. */
int sweep_write_results(const sweep_spec *spec, const char *dir, const sweep_timing *timing);

/* Prints the runs (the first columns of runs.csv) and whether each is recorded. */
void sweep_dry_run(const sweep_spec *spec, const char *dir, FILE *out);

/* The number of CPUs this process may use. */
int sweep_cpus(void);

/* ---- MPI (sweep_mpi.c; stubs report that the build has none) ---- */

/* 1 when the process was started by an MPI launcher (mpirun, srun) with more than one rank. */
int sweep_mpi_launched(void);
/* Runs the study over the MPI ranks; every rank calls it. Returns the exit status of this rank. */
int sweep_mpi_main(const char *file, const sweep_opts *opts, int restart, int dry_run, int jobs_given);

/* Small helpers shared by the sweep files. */
char *sweep_strdup(const char *s);
char *sweep_read_file(const char *path, size_t limit, size_t *len, char *err, size_t err_size);
uint64_t sweep_hash(const void *data, size_t len, uint64_t h);
uint64_t sweep_mix(uint64_t x);
/* Shortest text that reads back to v ("" for a non-finite v: an empty cell). */
void sweep_format_number(double v, char *buf, size_t size);
/* Writes a CSV cell, quoted (RFC 4180) when it holds a comma, a quote or a line break. */
void sweep_csv_cell(FILE *f, const char *s);

#endif

/* cli.h — what the subcommands of the cdpr command share. */
#ifndef CDPR_CLI_H
#define CDPR_CLI_H

#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>

#include "cdpr/model.h"
#include "cdpr/report.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr/trajectory.h"

/* Exit statuses. */
enum { CLI_OK = 0, CLI_FAILED = 1, CLI_BAD_INPUT = 2, CLI_STRICT = 3, CLI_SIGINT = 130, CLI_SIGTERM = 143 };

/* The signal that asked us to stop (0 = none); set by the handler, read by the loops. */
extern volatile sig_atomic_t cli_stop_signal;
/* Installs SIGINT/SIGTERM handlers that only set cli_stop_signal. */
void cli_install_signal_handlers(void);
/* 130 for SIGINT, 143 for SIGTERM. */
int cli_exit_for_signal(int sig);

/* Prints a loader diagnostic as FILE:LINE:COL: path: message on stderr and counts it. */
typedef struct cli_diag {
    int count;
    const cdpr_scenario *sc; /* to locate physics problems reported by path */
} cli_diag;
void cli_print_diag(void *user, const char *file, int line, int col, const char *path, const char *message);
/* An issue (path, message) located through the scenario's marks. */
void cli_print_issue(void *user, const char *path, const char *message);

/* Loads a scenario: from path, or the embedded paper scenario when path is NULL. Returns CLI_OK or
 * CLI_BAD_INPUT (diagnostics printed). */
int cli_load_scenario(const char *path, const char *const *sets, int n_sets, cdpr_scenario *sc);

/* Loads a scenario (the embedded paper scenario when path is NULL), applies the overrides and sets it up
 * (cdpr_scenario_setup: model, trajectory and, with_sim, the simulation), before anything is written. Every problem
 * is printed; one that an override brings at another key is blamed on the override ("--set:N:COL: KEY: with this
 * value, ..."). Returns CLI_OK (sc and w to free) or CLI_BAD_INPUT. */
int cli_prepare(const char *path, const char *const *sets, int n_sets, int with_sim, cdpr_scenario *sc,
                cdpr_scenario_world *w);

/* Model + trajectory of a scenario, built and checked. */
typedef struct cli_world {
    cdpr_model *model;   /* the robot as built (the plant's) */
    cdpr_model *nominal; /* the robot the blocks believe when the scenario has a model_error, else NULL */
    cdpr_trajectory *traj;
} cli_world;
int cli_build_world(const cdpr_scenario *sc, cli_world *w);
void cli_free_world(cli_world *w);

/* Prepares an output directory: creates it, refuses a non-empty directory that is not a cdpr output
 * unless force, removes the final files of a previous run there. Returns CLI_OK or CLI_BAD_INPUT. */
int cli_prepare_output_dir(const char *dir, int force);
/* Writes text to DIR/name atomically (temporary file + rename). */
int cli_write_file_atomic(const char *dir, const char *name, int (*writer)(FILE *, const void *), const void *ctx);

/* Options and results of one simulated scenario. */
typedef struct cli_run_opts {
    const char *dir;   /* output directory (prepared) */
    const char *label; /* shown in the progress line */
    int progress;      /* draw a progress bar on stderr */
    cdpr_scenario_world *world; /* set up already (cli_prepare): run it instead of setting up again; NULL = set up here.
                                 * The caller keeps it and frees it after the run. */
    int quiet;         /* one run of a study (any thread): nothing on stderr, no signal handlers, problems in
                          res->message; dir may be NULL (no file written); res->summary_json receives summary.json */
    const atomic_int *stop; /* quiet runs: stop as interrupted when *stop != 0 (NULL = never) */
    int strict;        /* 1 = a warning fails the run (status "failed", exit CLI_STRICT) */
    int n_pre;         /* warnings found before the run (the pre-flight check), put first */
    const cdpr_warning *pre;
    int preflight;     /* 1 = run the pre-flight check here (when the caller did not: pre == NULL) */
} cli_run_opts;

typedef struct cli_run_result {
    int exit_code;         /* CLI_OK, CLI_FAILED, CLI_BAD_INPUT, CLI_SIGINT, CLI_SIGTERM */
    double wall_time;      /* s */
    cdpr_sim_stats stats;  /* solver counters */
    cdpr_summary *summary; /* statistics (caller destroys), NULL on set-up failure */
    const char *const *names; /* column names (valid until summary is destroyed) */
    int n_cols;
    char message[300];
    char series[64];       /* the time series' file name in the directory ("timeseries.csv"; "" for format none) */
    char *summary_json;    /* quiet runs that ended well or were stopped: the text of summary.json (caller frees via
                              cli_run_result_free) */
    int n_warnings;        /* the run's warnings (pre-flight first), also in summary.json */
    cdpr_warning *warnings; /* n_warnings entries (freed by cli_run_result_free) */
    long warnings_dropped; /* distinct warnings beyond those kept */
} cli_run_result;

/* Most warning lines printed at the end of a run; the rest are counted in one line (summary.json has all). */
#define CLI_WARNING_LINES 12
/* Most pre-flight findings kept. */
#define CLI_PREFLIGHT_MAX 64
/* The pre-flight check of a set-up simulation (cdpr_sim_preflight) into pre (CLI_PREFLIGHT_MAX entries), printed
 * on stderr as "PREFIX: warning: ..." (or "error" when strict), nothing when prefix is NULL (a quiet run);
 * returns their number (dropped ones included), -1 when out of memory. */
int cli_preflight(const cdpr_sim *sim, const char *prefix, int strict, cdpr_warning *pre, int *n_pre);
/* Prints warnings on f, one line each ("PREFIX: warning: ..."), at most CLI_WARNING_LINES, then how many more. */
void cli_print_warnings(FILE *f, const char *prefix, int n, const cdpr_warning *w, long dropped, double run_time);

/* Runs a scenario into opts->dir: timeseries.csv (or .npy, or none: output.format), summary.json, resolved.yaml. */
int cli_run_scenario(const cdpr_scenario *sc, const cli_run_opts *opts, cli_run_result *res);
void cli_run_result_free(cli_run_result *res);

/* Monotonic wall clock, s. */
double cli_now(void);
/* 1 when stderr is a terminal. */
int cli_stderr_is_tty(void);
/* Parses "a,b,c,..." into n doubles; returns 0 or -1. */
int cli_parse_list(const char *s, double *out, int n);

/* Helpers of the analysis commands (cmd_statics.c). */
struct cdpr_json;
struct cdpr_distribution;
struct cdpr_td_result;
/* Parses "a,b,..." into at most max doubles (all finite); *count gets how many. 0 or -1. */
int cli_parse_doubles(const char *s, double *out, int max, int *count);
/* Parses a pose option "x,y,z,roll,pitch,yaw" (m; degrees unless radians), bounded; prints
 * "cdpr CMD: OPT: what" and returns CLI_BAD_INPUT on bad input. */
int cli_parse_pose_option(const char *cmd, const char *opt, const char *s, int radians, cdpr_pose *pose);
/* Parses exactly n finite numbers; prints the error and returns CLI_BAD_INPUT otherwise. */
int cli_parse_vector_option(const char *cmd, const char *opt, const char *s, int n, double *out);
/* Parses one number per cable. */
int cli_parse_per_cable(const char *cmd, const char *opt, const char *s, int n_cables, double *out);
/* Writes "key": [x, y, z, roll, pitch, yaw] (SI, radians). */
void cli_json_pose(struct cdpr_json *j, const char *key, cdpr_pose p);
/* Finishes a JSON document on stdout: warns about values written as null; CLI_OK or CLI_FAILED. */
int cli_json_finish(struct cdpr_json *j, const char *cmd);
/* The trajectory's pose at t = 0. */
cdpr_pose cli_trajectory_start(const cli_world *w);
/* "ok", "method-failed", "infeasible", "undecided", "not-applicable". */
const char *cli_td_status_name(int status);
/* The members of a tension distribution result (status, tensions, per-cable margins, capacity margin). */
void cli_json_distribution(struct cdpr_json *j, const struct cdpr_distribution *d, int n, const double *T,
                           const struct cdpr_td_result *r);
/* The same as a table on stdout. */
void cli_print_distribution(const struct cdpr_distribution *d, int n, const double *T, const struct cdpr_td_result *r,
                            const char *method);
/* The rest lengths (m) that hold the tensions T at pose with rigid towers, and for a sagging cable its chord, its
 * hanging arc length, its sag below the chord and the pulls (H, V) at the platform (cdpr_sag_cable_pull): the
 * "hanging" object of statics and ik --json, a table on stdout. Only for a model with a sagging cable. */
void cli_json_hanging(struct cdpr_json *j, const cdpr_model *m, cdpr_pose pose, const double *T,
                      const struct cdpr_td_result *r);
void cli_print_hanging(const cdpr_model *m, cdpr_pose pose, const double *T, const struct cdpr_td_result *r);
/* The warning (in buf) when sagging cables' iterations did not settle; 0 when there is none. */
int cli_sag_warning(const struct cdpr_td_result *r, char *buf, size_t size);

/* Subcommands. */
int cmd_run(int argc, char **argv);
int cmd_ik(int argc, char **argv);
int cmd_check(int argc, char **argv);
int cmd_schema(int argc, char **argv);
int cmd_paper(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_tune_damper(int argc, char **argv);
int cmd_view(int argc, char **argv);
int cmd_fk(int argc, char **argv);
int cmd_statics(int argc, char **argv);
int cmd_modes(int argc, char **argv);
int cmd_workspace(int argc, char **argv);
int cmd_sweep(int argc, char **argv);

#endif

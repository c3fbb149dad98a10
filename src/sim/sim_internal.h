/* sim_internal.h — the simulation's private layout (src/sim only).
 *
 * What a simulation owns, in three parts:
 *   set-up      read-only after cdpr_sim_create: the model, trajectory and settings, the rest-length
 *               table, the blocks' instances, the column names;
 *   run state   everything that evolves (struct sim_run and the arrays listed in state.c): exactly what
 *               cdpr_sim_save copies, so a restored run continues bit for bit;
 *   scratch     the right-hand side's and the current state's plant evaluations, overwritten freely.
 */
#ifndef CDPR_SIM_INTERNAL_H
#define CDPR_SIM_INTERNAL_H

#include <stdarg.h>

#include "cdpr/block.h"
#include "cdpr/plant.h"
#include "cdpr/sim.h"
#include "sim/integrator.h"

/* Commanded open-loop rest lengths along the trajectory, sampled on a uniform grid and
 * interpolated by cubic Hermite splines (C1 in time, exact node derivatives). A trajectory of up to
 * CDPR_REST_TABLE_WINDOW nodes is tabulated whole at set-up; a longer one keeps a window of that many
 * nodes, computed when an evaluation leaves it (each node is a function of its index alone, so the values
 * are those of a whole table and a restored run continues bit for bit). The window is a cache behind the
 * pointer: evaluating writes it, never allocates; a table belongs to one simulation. */
#define CDPR_REST_TABLE_WINDOW 16384L

typedef struct rest_window rest_window;

typedef struct cdpr_rest_table {
    int n_cables;
    long n_nodes;
    double dt;
    rest_window *win;
} cdpr_rest_table;

/* The open-loop rest lengths of every cable at time t (baseline or pre-tensioned mode). Returns 0,
 * or -2 when the pre-tension distribution has a non-positive tension at that pose. */
int cdpr_rest_lengths_at(const cdpr_model *model, const cdpr_trajectory *traj, const cdpr_sim_def *def, double t,
                         double *l0);
cdpr_status cdpr_rest_table_build(cdpr_rest_table *tab, const cdpr_model *model, const cdpr_trajectory *traj,
                                  const cdpr_sim_def *def, double duration, cdpr_issue_fn fn, void *user);
/* l0 and rate (rate may be NULL) at time t; t is clamped to the table. No allocation. */
void cdpr_rest_table_eval(const cdpr_rest_table *tab, double t, double *l0, double *rate);
void cdpr_rest_table_free(cdpr_rest_table *tab);
/* Bytes the table holds (the whole table, or its window). */
size_t cdpr_rest_table_bytes(const cdpr_rest_table *tab);

/* The scalar part of the run state (saved as one struct). */
typedef struct sim_run {
    double t;            /* s, time of y */
    double y[CDPR_NY];   /* the plant's state */
    long sample_index;   /* the next sample instant is sample_index * sample_dt */
    long row_index;      /* the next output row */
    cdpr_sim_stats stats; /* counters (t, steps, rhs_evals, error_test_fails, tower_failures filled on demand) */
    int failed;          /* 1 after a numerical failure: the run cannot continue */
    int finished;        /* 1 once the checks of the last row ran */
    double correction_max; /* m, largest |correction| any sample has written (compensation_never_acted) */
    long tower_failures_seen; /* tower solve failures already reported (tower_solve_failed) */
    int n_warnings;      /* distinct warnings kept */
    long warnings_dropped;
    cdpr_warning warnings[CDPR_SIM_MAX_WARNINGS];
} sim_run;

struct cdpr_sim {
    /* set-up */
    const cdpr_model *model;   /* the plant's (true) model */
    const cdpr_model *nominal; /* the model the blocks believe */
    const cdpr_trajectory *traj;
    cdpr_sim_def def;
    cdpr_output_def out;
    double duration;
    cdpr_rest_table table;
    int n_blocks;
    cdpr_block *blocks;  /* built-in blocks first, then the user's: the order of the columns */
    int *block_cols;     /* first output column of each block */
    int *sample_order;   /* the blocks sorted by stage (stable): the order of a sample */
    int n_loads, *loads; /* the blocks with a continuous load (called in the right-hand side) */
    int closes_loop;     /* a block closes the loop: blocks are sampled at the sample rate */
    int sampled;         /* the integrator stops at every sample instant (closes_loop or sampled_inputs) */
    cdpr_method method;  /* the integration method in use (def.method with auto resolved) */
    double sample_dt;    /* s, the blocks' sample period: 1 / sample_rate, or 1 / output rate when they only observe */
    long n_rows;
    int n_cols;
    const char **names;
    char (*names_buf)[CDPR_COLUMN_NAME_MAX];
    int n_hull, *hull;   /* the towers' feet on the convex hull of the footprint, counter-clockwise */
    double anchor_top;   /* m, height of the highest proximal anchor */
    /* run state (state.c lists every part) */
    sim_run run;
    cdpr_signals sig;    /* sig.correction points to the run's corrections */
    double *held_l0;     /* open-loop rest lengths held at the last sample (sampled_inputs) */
    cdpr_integrator *integ;
    unsigned char *initial; /* the saved state right after set-up (cdpr_sim_reset) */
    size_t state_bytes;
    /* scratch */
    double *l0_rhs, *l0_rate_rhs;   /* rest lengths of the right-hand side's evaluation */
    double *l0_data, *l0_rate_data; /* rest lengths in force at the current state */
    double *correction_in_force;    /* the corrections the integrator last started with (engine.c: a caller that
                                       changes them between calls restarts it) */
    cdpr_plant_work *work;          /* the right-hand side's evaluations */
    cdpr_plant_work *data;          /* the plant at the current state (cdpr_sim_plant) */
    double warn_period;             /* s, the period of the phase that reports (cdpr_sim_warn's duration) */
    /* the right-hand side's last evaluation, taken as the plant at the current state when it was made at that
     * very point with the inputs still in force (cdpr_sim_evaluate_data_at): a cache, not run state */
    int stage_reuse;                /* 1 when an evaluation depends on (t, y, inputs) alone: no sagging cable,
                                       whose catenary solve starts from its work area's last solution */
    int stage_valid;                /* s->work and s->l0_rhs hold the evaluation at (stage_t, stage_y) */
    double stage_t, stage_y[CDPR_NY];
    char err[256];
};

/* The plant inputs in force at time t (rest lengths with corrections, their rates, every block's load at
 * state y), using the rest-length arrays l0 / l0_rate. No allocation. */
void cdpr_sim_fill_inputs(const cdpr_sim *s, double t, const double *y, double *l0, double *l0_rate,
                          cdpr_plant_inputs *in);
/* Evaluates the plant at the current state into s->data (inputs at the state's time, or at t). When the
 * right-hand side's last evaluation was at exactly this time and state and nothing that sets the inputs ran
 * since (cdpr_sim_forget_stage), it is taken instead, bit for bit the same. */
void cdpr_sim_evaluate_data(cdpr_sim *s);
void cdpr_sim_evaluate_data_at(cdpr_sim *s, double t);
/* Something that sets the plant's inputs may have run (a sample, a held value, a new state, a caller between
 * calls): the right-hand side's last evaluation is no longer the plant at the current state. */
static inline void cdpr_sim_forget_stage(cdpr_sim *s) { s->stage_valid = 0; }
/* The sample phase at the current time: the plant at the current state, then every block's sample in
 * stage order. */
void cdpr_sim_sample_now(cdpr_sim *s);
/* The built-in blocks of a run (sim_blocks.c): appends them to *blocks (capacity given) and returns their
 * number, or -1 after reporting a problem through fn. */
int cdpr_sim_builtin_blocks(const cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_block *blocks, int capacity,
                            cdpr_issue_fn fn, void *user);
/* Reports a module's "field: message" error as section.field (the whole text under section otherwise); returns 1. */
int cdpr_sim_module_error(cdpr_issue_fn fn, void *user, const char *section, const char *err);
/* The engine's own checks (monitor.c): of an output row at time t (the plant at the state in s->data), and of
 * the whole run once its last row is recorded. */
void cdpr_sim_check_row(cdpr_sim *s, double t, const double *row);
void cdpr_sim_check_end(cdpr_sim *s);
/* Set-up checks that only warn (monitor.c): a tolerance the error weights make meaningless. */
void cdpr_sim_check_setup(cdpr_sim *s);
/* 1 when (x, y) lies strictly inside the towers' footprint (s->hull); 1 when the robot has fewer than 3 towers. */
int cdpr_sim_inside_footprint(const cdpr_sim *s, double x, double y);
/* The one rule of a warning list: a report with the code, cable and tower of an entry adds to it (count, period,
 * first and last time, the extreme by |value|); a new one takes the next entry, or is counted in *dropped when the
 * list (max entries) is full. */
void cdpr_warning_list_add(cdpr_warning *list, int *n, int max, long *dropped, double t, double period, long count,
                           const char *code, int cable, int tower, double value, const char *fmt, va_list ap);
/* The warning store's one entry point: count occurrences and period s of duration at time t. */
void cdpr_sim_warn_v(cdpr_sim *s, double t, double period, long count, const char *code, int cable, int tower,
                     double value, const char *fmt, va_list ap);
/* State serialisation (state.c). */
size_t cdpr_sim_compute_state_size(const cdpr_sim *s);

#endif

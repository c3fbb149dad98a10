/* cdpr/ffi.h — the library for foreign-function callers (the Python package `cdpr`, python/, through
 * cffi's ABI mode; any language that can call C and hand it a callback).
 *
 * What a binding would otherwise have to mirror — the scenario's large structs, the diagnostics
 * callback, the summary statistics, the block table — is kept on this side behind two opaque handles:
 *   cdpr_ffi_scenario  a loaded scenario with its model and trajectory (for the analyses of
 *                      cdpr/kinematics.h, fk.h, statics.h, distribution.h, workspace.h, modes.h);
 *   cdpr_ffi_sim       a simulation of it, with the caller's blocks (one callback for all of them), the
 *                      rows written straight into the caller's column-major array, and the summary
 *                      (summary.json's text, the same writer as `cdpr run`'s).
 * The engine's own functions (cdpr/sim.h) take the cdpr_sim of cdpr_ffi_sim_engine. Views return
 * pointers into the simulation's memory, fixed for its life, so a binding wraps them once (NumPy arrays
 * without copies) and reads them after every step or inside its block's callback.
 * Strings returned as char * are allocated: free them with cdpr_ffi_free. Threads: as cdpr/sim.h.
 */
#ifndef CDPR_FFI_H
#define CDPR_FFI_H

#include <stddef.h>

#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/model.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A loaded scenario with its model and trajectory (opaque). */
typedef struct cdpr_ffi_scenario cdpr_ffi_scenario;

/** Loads a scenario from the file `file`, else from `text` (named `name` in messages), else the embedded paper
 *  scenario, applies the overrides "dotted.path=value" in order and builds its model and trajectory. On failure
 *  returns NULL and sets *messages to every problem, one per line, as FILE:LINE:COL: field.path: message (the
 *  command's format; FILE is "--set" and LINE the override's number for a problem of an override). */
CDPR_API cdpr_ffi_scenario *cdpr_ffi_load(const char *file, const char *text, const char *name,
                                          const char *const *sets, int n_sets, char **messages);
/** Frees a scenario (NULL is fine); simulations made from it must be freed first. */
CDPR_API void cdpr_ffi_scenario_free(cdpr_ffi_scenario *s);
/** Frees a string (or any buffer) this interface allocated (NULL is fine). */
CDPR_API void cdpr_ffi_free(void *p);
/** The scenario's model (owned by the scenario). */
CDPR_API const cdpr_model *cdpr_ffi_model(const cdpr_ffi_scenario *s);
/** Where the scenario was loaded from. */
CDPR_API const char *cdpr_ffi_source(const cdpr_ffi_scenario *s);
/** Cables and towers of the model. */
CDPR_API int cdpr_ffi_n_cables(const cdpr_ffi_scenario *s);
/** Towers of the model. */
CDPR_API int cdpr_ffi_n_towers(const cdpr_ffi_scenario *s);
/** Cable i's role (cdpr_cable_role) and name (NULL if unnamed), 0-based. */
CDPR_API int cdpr_ffi_cable_role(const cdpr_ffi_scenario *s, int i);
/** Cable i's name as given in the file, or NULL. */
CDPR_API const char *cdpr_ffi_cable_name(const cdpr_ffi_scenario *s, int i);
/** The undeformed proximal anchor a_i (world) and the distal anchor b_i (platform frame) of cable i, m. */
CDPR_API void cdpr_ffi_cable_anchors(const cdpr_ffi_scenario *s, int i, double proximal[3], double distal[3]);
/** Every parameter in effect, as YAML (resolved.yaml); allocated. */
CDPR_API char *cdpr_ffi_resolved_yaml(const cdpr_ffi_scenario *s);
/** The simulated duration the scenario asks for (s; the trajectory's when simulation.duration is 0). */
CDPR_API double cdpr_ffi_duration(const cdpr_ffi_scenario *s);
/** The target pose at time t (x, y, z m; roll, pitch, yaw rad). */
CDPR_API void cdpr_ffi_target(const cdpr_ffi_scenario *s, double t, double pose[6]);
/** The open-loop rest lengths for a target pose by the scenario's rule (simulation.rest_lengths); 0, or -2 when
 *  the cables cannot hold the platform there. */
CDPR_API int cdpr_ffi_rest_lengths(const cdpr_ffi_scenario *s, const double pose[6], double *l0);
/** cdpr_rest_lengths_for_pose with the model and settings of the scenario given as user: the rule
 *  cdpr_workspace_def.rest_lengths takes (user = the cdpr_ffi_scenario). */
CDPR_API int cdpr_ffi_rest_length_rule(void *user, cdpr_pose target, double *l0);
/** The simulation settings of the scenario (owned by it): what cdpr_rest_lengths_for_pose takes. */
CDPR_API const cdpr_sim_def *cdpr_ffi_sim_def(const cdpr_ffi_scenario *s);

/** What a call of the caller's blocks' callback is for. */
enum { CDPR_FFI_START = 0, /**< once, while the simulation is built (before the sample at t = 0) */
       CDPR_FFI_SAMPLE = 1 /**< a sample at time t */ };

/** The callback of the caller's blocks: block k (0-based, in the order given) starts (event CDPR_FFI_START,
 *  t = 0) or is sampled at time t (CDPR_FFI_SAMPLE); sim is the engine (already usable for cdpr_ffi_view at
 *  the start, which comes before the simulation is handed back), state and values the block's arrays.
 *  Returns 0, or nonzero to fail the start (the set-up then fails) or to stop the run (cdpr_ffi_sim_rows
 *  then ends with status failed). */
typedef int (*cdpr_ffi_block_fn)(void *user, int block, int event, double t, cdpr_sim *sim, double *state,
                                 double *values);

/** A simulation of a scenario (opaque). */
typedef struct cdpr_ffi_sim cdpr_ffi_sim;

/** Builds a simulation of s (the checks and set-up of cdpr_scenario_setup) with n_blocks caller's blocks after
 *  the built-in ones. spec holds 4 ints per block: stage (cdpr_block_stage), closes_loop (1 = its sample writes
 *  the corrections, the loop runs at simulation.sample_rate), n_state (doubles of state the engine saves and
 *  restores with the run: cdpr_ffi_block_state) and n_columns (output columns it records from
 *  cdpr_ffi_block_values); column_names holds all blocks' column names in order. fn is called at the start and
 *  at each sample for each block (NULL with n_blocks = 0). On failure NULL, with *messages as cdpr_ffi_load's. */
CDPR_API cdpr_ffi_sim *cdpr_ffi_sim_create(const cdpr_ffi_scenario *s, int n_blocks, const int *spec,
                                           const char *const *column_names, cdpr_ffi_block_fn fn, void *user,
                                           char **messages);
/** Frees a simulation (NULL is fine). */
CDPR_API void cdpr_ffi_sim_free(cdpr_ffi_sim *s);
/** The engine (cdpr/sim.h), owned by s. */
CDPR_API cdpr_sim *cdpr_ffi_sim_engine(cdpr_ffi_sim *s);
/** Output columns and the name of column k. */
CDPR_API int cdpr_ffi_sim_n_columns(const cdpr_ffi_sim *s);
/** The name of output column k (owned by the simulation). */
CDPR_API const char *cdpr_ffi_sim_column(const cdpr_ffi_sim *s, int k);
/** Computes up to max rows (cdpr_sim_next_row), writing row r's column c to out[c * ld + first + r] (out may be
 *  NULL), and adds each to the summary statistics. Returns the number of rows computed; fewer than max when the
 *  run ends (status complete) or fails (status failed, cdpr_ffi_sim_message). */
CDPR_API long cdpr_ffi_sim_rows(cdpr_ffi_sim *s, double *out, long ld, long first, long max);
/** 0 running, 1 complete (every row computed), -1 failed. */
CDPR_API int cdpr_ffi_sim_status(const cdpr_ffi_sim *s);
/** Why the run failed ("" when it did not). */
CDPR_API const char *cdpr_ffi_sim_message(const cdpr_ffi_sim *s);
/** summary.json of the rows computed so far, as `cdpr run` writes it (status "interrupted" before the end);
 *  allocated. */
CDPR_API char *cdpr_ffi_sim_summary_json(const cdpr_ffi_sim *s);
/** cdpr_sim_reset, and the summary statistics and status start again. */
CDPR_API cdpr_status cdpr_ffi_sim_reset(cdpr_ffi_sim *s);
/** cdpr_sim_restore, and the summary statistics and status start again (they cover the rows after it). */
CDPR_API cdpr_status cdpr_ffi_sim_restore(cdpr_ffi_sim *s, const void *buf, size_t size);
/** A view of the engine's memory by name, *n entries, fixed for the simulation's life: "state" (CDPR_NY),
 *  "tension", "length", "length_rate", "stretch", "elongation" (the plant after the last step or row, n_cables),
 *  "tower_tip" (3 per tower), "rest_length" (in force), "correction" (writable: a CONTROL block writes it),
 *  "ez", "dz_b" (the errors the controllers act on), "estimate.ez", "estimate.dz_b", "estimate.lstar",
 *  "readings.tension", "readings.rise", "readings.rpy". NULL for an unknown name. */
CDPR_API double *cdpr_ffi_view(cdpr_sim *sim, const char *name, int *n);
/** An int of the signals by name: "valid", "has_estimate", "has_readings", "estimate.valid"; NULL if unknown. */
CDPR_API int *cdpr_ffi_int_view(cdpr_sim *sim, const char *name);
/** The pose of the platform origin now (x, y, z m; roll, pitch, yaw rad). */
CDPR_API void cdpr_ffi_sim_pose(const cdpr_ffi_sim *s, double pose[6]);
/** The counters (cdpr_sim_stats) as t, steps, rhs_evals, error_test_fails, resets, samples, tower_failures,
 *  init_residual. */
CDPR_API void cdpr_ffi_sim_stats(const cdpr_ffi_sim *s, double out[8]);
/** Caller's block k's state (n_state doubles, saved and restored with the run) and its column values
 *  (n_columns doubles, recorded into each row). */
CDPR_API double *cdpr_ffi_block_state(cdpr_ffi_sim *s, int k);
/** Caller's block k's column values (n_columns doubles, copied into each output row). */
CDPR_API double *cdpr_ffi_block_values(cdpr_ffi_sim *s, int k);

/** sizeof of a type this interface's callers declare themselves ("cdpr_pose", "cdpr_fk_result",
 *  "cdpr_fk_elastic_result", "cdpr_td_result", "cdpr_distribution_def", "cdpr_linearisation",
 *  "cdpr_linearise_def", "cdpr_mode", "cdpr_warning", "cdpr_ws_point", "cdpr_workspace_def"): a binding checks its layouts against it; 0 for an unknown name. */
CDPR_API size_t cdpr_ffi_sizeof(const char *type);

#ifdef __cplusplus
}
#endif
#endif

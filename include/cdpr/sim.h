/* cdpr/sim.h — the simulation engine: one robot model, one trajectory, one mutable state.
 *
 * A simulation integrates the plant (cdpr/plant.h) between sample instants with the chosen method
 * (the built-in Dormand-Prince 5(4) by default; ARKODE's ERK and SDIRK and CVODE's BDF from SUNDIALS).
 * Everything beyond the plant — sensors, estimator, filters, controllers, disturbances, a user's own
 * code — is a block (cdpr/block.h) the engine calls at each sample, in the right-hand side (loads) and
 * at each output row. Controller-set inputs change only at the sample instants (sampled data); the
 * open-loop commanded rest lengths follow the target pose and are smooth in time. The run starts at
 * rest in static equilibrium under the initial rest lengths unless an initial state is given.
 *
 * The caller drives it: by output rows (cdpr_sim_next_row: named columns, SI units, at the output
 * rate), by one sample period (cdpr_sim_step) or to a time (cdpr_sim_advance_to); after any of them
 * the plant's quantities at the current state are in cdpr_sim_plant. The run state — time, plant
 * state, every block's state, random streams, held values, the integrator's memory, counters — is
 * saved and restored as bytes (cdpr_sim_save / cdpr_sim_restore; bit-exact continuation with the
 * built-in method) and cdpr_sim_reset returns to the start without rebuilding anything.
 * Threads: a simulation is used by one thread at a time; any number may share one model.
 */
#ifndef CDPR_SIM_H
#define CDPR_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "cdpr/block.h"
#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/model.h"
#include "cdpr/status.h"
#include "cdpr/trajectory.h"
#include "cdpr/wind.h"
#include "cdpr/control.h"
#include "cdpr/estimator.h"
#include "cdpr/filter.h"
#include "cdpr/sensors.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Integration methods. */
typedef enum cdpr_method {
    CDPR_METHOD_DP45 = 0,      /**< explicit Dormand-Prince 5(4), ode45's tableau, built-in lean implementation */
    CDPR_METHOD_DIRK = 1,      /**< implicit SDIRK (ARKODE ARKStep, dense Newton) for stiff settings */
    CDPR_METHOD_BDF = 2,       /**< variable-order BDF (CVODE) for stiff settings */
    CDPR_METHOD_ARK_DP45 = 3,  /**< the same Dormand-Prince 5(4) through ARKODE's ERKStep (the reference) */
    CDPR_METHOD_RK43 = 4,      /**< explicit classical Runge-Kutta 4 with a third-order first-same-as-last error
                                    estimate, built in: five evaluations a restarted step instead of seven, for steps
                                    held short by the sample period (docs/model.md) */
    CDPR_METHOD_AUTO = 5       /**< the default: RK43 when the integrator stops at every sample (a block closes the
                                    loop, or sampled_inputs) of 100 Hz or more, DP45 otherwise */
} cdpr_method;

/** How the open-loop commanded rest lengths follow the target pose (docs/model.md). */
typedef enum cdpr_rest_mode {
    /** The paper's baseline: rest length = rigid-cable inverse kinematics length |l_i| (eq. 1),
     *  so every stretch and every tower deflection shows up as pose error. */
    CDPR_REST_RIGID = 0,
    /** Pre-tensioned: rest lengths from a tension distribution that holds the platform at the
     *  target if the towers were rigid (towers still bend and cause error). */
    CDPR_REST_PRETENSION = 1
} cdpr_rest_mode;

/** Numerical and timing settings of a run. */
typedef struct cdpr_sim_def {
    double duration;          /**< s, simulated time; 0 = the trajectory's duration */
    cdpr_method method;       /**< integrator; default AUTO (cdpr_sim_method: the one a simulation uses) */
    double rtol;              /**< relative tolerance; default 1e-6 */
    double atol;              /**< absolute tolerance (state units: m, m/s, rad/s); default 1e-6 */
    double max_step;          /**< s, largest step; 0 = no limit */
    double initial_step;      /**< s, first step; 0 = 1e-4 */
    double sample_rate;       /**< Hz, rate of the sampled-data inputs (controller, sensors); default 1000 */
    int sampled_inputs;       /**< 1 = hold the open-loop rest lengths constant between samples too */
    cdpr_rest_mode rest_mode; /**< baseline or pre-tensioned rest lengths */
    double pretension_upper;  /**< N, reference tension of upper cables for the distribution; default 2000 */
    double pretension_lower;  /**< N, reference tension of lower cables; default 2000 */
    double pretension_other;  /**< N, reference tension of other cables; default 1000 */
    int initial_state_given;  /**< 1 = start from initial_pose/initial_twist instead of static equilibrium */
    double initial_pose[6];   /**< x, y, z (m), roll, pitch, yaw (rad) of the platform origin */
    double initial_twist[6];  /**< vx, vy, vz (m/s, world), wx, wy, wz (rad/s, platform frame) */
    double rest_table_rate;   /**< Hz, sampling of the precomputed rest-length table; default 50 */
} cdpr_sim_def;

/** Output settings: the engine uses the rate; the time-series writer (cdpr/report.h) the rest. */
typedef struct cdpr_output_def {
    double rate;      /**< Hz, rows per second of simulated time; default 100 */
    int precision;    /**< significant digits in the CSV; default 10 */
    unsigned columns; /**< column groups written (CDPR_COLUMNS_* of cdpr/report.h); 0 = all (default) */
    int format;       /**< file format of the time series (cdpr_series_format of cdpr/report.h); default 0 = CSV */
    int every;        /**< write one row in `every` (summaries still use every row); default 1 */
    int measurements; /**< 1 = the sensors block records its readings as columns (meas_*); default 0 */
} cdpr_output_def;

/** Defaults of cdpr_sim_def. */
CDPR_API cdpr_sim_def cdpr_default_sim_def(void);
/** Defaults of cdpr_output_def. */
CDPR_API cdpr_output_def cdpr_default_output_def(void);
/** Name of a method ("dp45", "dirk", "bdf", "arkode-dp45"). */
CDPR_API const char *cdpr_method_name(cdpr_method m);
/** Parses a method name; 0 on success, -1 if unknown. */
CDPR_API int cdpr_method_from_name(const char *name, cdpr_method *out);
/** Name of a rest mode ("rigid", "pretension"). */
CDPR_API const char *cdpr_rest_mode_name(cdpr_rest_mode m);
/** Parses a rest-mode name; 0 on success, -1 if unknown. */
CDPR_API int cdpr_rest_mode_from_name(const char *name, cdpr_rest_mode *out);
/** The open-loop commanded rest lengths (l0, n_cables entries) for a target pose, by the rest mode of
 *  def (rigid inverse kinematics or the pre-tension distribution). Returns 0, or -2 when the cables
 *  cannot hold the platform there with positive tensions. */
CDPR_API int cdpr_rest_lengths_for_pose(const cdpr_model *model, const cdpr_sim_def *def, cdpr_pose pose, double *l0);
/** Checks a sim def; reports problems through fn under prefix and returns their number. */
CDPR_API int cdpr_sim_def_validate(const cdpr_sim_def *def, const char *prefix, cdpr_issue_fn fn, void *user);

/** A running simulation (opaque): the mutable state of one run on a const model. */
typedef struct cdpr_sim cdpr_sim;

/** Counters of a run. */
typedef struct cdpr_sim_stats {
    double t;              /**< s, simulated time reached */
    long steps;            /**< integrator steps */
    long rhs_evals;        /**< right-hand-side evaluations */
    long error_test_fails; /**< rejected steps */
    long resets;           /**< integrator restarts at input changes */
    long samples;          /**< sample instants processed */
    long tower_failures;   /**< tower solves that did not converge */
    double init_residual;  /**< static-equilibrium residual at the start, relative to the weight */
} cdpr_sim_stats;

/** The optional parts of a run beyond the plant; a NULL pointer or a def with enabled = 0 leaves the
 *  part out. The defs are copied. */
typedef struct cdpr_sim_modules {
    const cdpr_wind_def *wind;             /**< wind pulsations on the platform (paper III.E) */
    const cdpr_sensors_def *sensors;       /**< load cells, levels, IMU (III.C); NULL = defaults; n_cables and dt are set by the sim */
    int sensors_ideal;                     /**< 1 = noise-free, bias-free, unquantised sensors */
    const cdpr_estimator_def *estimator;   /**< eq. 8-17 settings; NULL = defaults; the model set by the sim */
    const cdpr_controller_def *controller; /**< the two PID processes (III.D); NULL = defaults; model and dt set by the sim */
    int control_enabled;                   /**< 1 = closed loop at the sample rate; 0 = the estimator only observes, at the output rate */
    int no_observer;                       /**< 1 = in open loop, do not run the estimator at all (ez_est, dzb<i> stay 0) */
    const cdpr_winch_def *winch;           /**< winch model of each upper cable; NULL = defaults */
    const cdpr_filter_def *filter_vertical; /**< two-channel block on ez before process (a) (III.E); NULL = pass-through */
    const cdpr_filter_def *filter_attitude; /**< two-channel block on each dz_b before process (b); NULL = pass-through */
    const cdpr_model *nominal;             /**< the model the blocks (estimator, controller) and the commanded rest
                                                lengths are computed from: the robot as designed, while the plant
                                                integrates the true one given to create (cdpr/model_error.h);
                                                NULL = the same model. Same cables, towers and roles required. */
    int n_blocks;                          /**< the caller's own blocks, after the built-in ones */
    const cdpr_block *blocks;              /**< n_blocks blocks; the simulation destroys them (ops->destroy) */
} cdpr_sim_modules;

/** Builds a simulation: the commanded rest-length table along the trajectory, the initial static
 *  equilibrium, the integrator. The model and trajectory must outlive the simulation. Problems of the
 *  set-up (target outside the towers' footprint, cables that cannot hold the platform, no equilibrium)
 *  are reported through fn with a field path and make it return CDPR_ERR_INPUT. */
CDPR_API cdpr_status cdpr_sim_create(const cdpr_model *model, const cdpr_trajectory *traj, const cdpr_sim_def *def,
                                     const cdpr_output_def *out, cdpr_sim **sim, cdpr_issue_fn fn, void *user);
/** Same as cdpr_sim_create, with the optional modules and the caller's blocks (mods may be NULL). The
 *  built-in blocks, in the order of their columns: estimator (ez_est, dzb<i>), sensors, filter,
 *  controller (cable<i>_correction), wind (wind_fx, wind_fy, wind_fz, wind_mz), torsion (damper_angle,
 *  damper_rate, yaw_torque, yaw_torque_filtered, damper_torque); then the caller's. From this call on
 *  the simulation owns the caller's block instances, also when it fails. */
CDPR_API cdpr_status cdpr_sim_create_with(const cdpr_model *model, const cdpr_trajectory *traj, const cdpr_sim_def *def,
                                          const cdpr_output_def *out, const cdpr_sim_modules *mods, cdpr_sim **sim,
                                          cdpr_issue_fn fn, void *user);
/** Frees a simulation (NULL is fine). */
CDPR_API void cdpr_sim_destroy(cdpr_sim *sim);
/** Number of output columns; *names receives their names (owned by the simulation). */
CDPR_API int cdpr_sim_columns(const cdpr_sim *sim, const char *const **names);
/** Total number of output rows of the run (row 0 at t = 0). */
CDPR_API long cdpr_sim_row_count(const cdpr_sim *sim);
/** Simulated duration (s). */
CDPR_API double cdpr_sim_duration(const cdpr_sim *sim);
/** Advances to the next output instant not before the current time and fills row (cdpr_sim_columns
 *  entries); rows the caller stepped past are skipped. Returns CDPR_OK, CDPR_ERR_RANGE when all rows
 *  are done, or CDPR_ERR_NONFINITE / CDPR_ERR_SOLVER on failure (see cdpr_sim_error). Allocates nothing. */
CDPR_API cdpr_status cdpr_sim_next_row(cdpr_sim *sim, double *row);
/** Advances by one sample period, to the next instant k / sample_rate (the last step ends at the
 *  duration). Returns CDPR_OK, CDPR_ERR_RANGE at the end of the run, or a failure. Allocates nothing. */
CDPR_API cdpr_status cdpr_sim_step(cdpr_sim *sim);
/** Advances to time t (s; not before the current time, at most the duration), sampling on the way.
 *  Returns CDPR_OK, CDPR_ERR_RANGE for a t out of range, or a failure. Allocates nothing. */
CDPR_API cdpr_status cdpr_sim_advance_to(cdpr_sim *sim, double t);
/** The simulated time (s) of the current state. */
CDPR_API double cdpr_sim_time(const cdpr_sim *sim);
/** The pose of the platform origin now. */
CDPR_API cdpr_pose cdpr_sim_pose(const cdpr_sim *sim);
/** The plant's quantities at the current state (tensions, lengths, tower deflections, wrench), as
 *  evaluated after the last step or row; owned by the simulation, valid until it advances. */
CDPR_API const cdpr_plant_work *cdpr_sim_plant(const cdpr_sim *sim);
/** Writes the plant's state (CDPR_NY entries, cdpr/plant.h) at the current time, e.g. a disturbance, and
 *  restarts the integrator. CDPR_ERR_INPUT for a non-finite entry. */
CDPR_API cdpr_status cdpr_sim_set_state(cdpr_sim *sim, const double *y);

/** Bytes of the run state (constant for a simulation). */
CDPR_API size_t cdpr_sim_state_size(const cdpr_sim *sim);
/** Writes the run state into buf (size bytes, at least cdpr_sim_state_size). CDPR_ERR_RANGE if too small. */
CDPR_API cdpr_status cdpr_sim_save(const cdpr_sim *sim, void *buf, size_t size);
/** Restores a state saved from this simulation or one built identically (same model, trajectory,
 *  settings and blocks). Continuing then gives the bytes the saved run would have given (the built-in
 *  method; a SUNDIALS method restarts at the restored state). CDPR_ERR_INPUT for a foreign buffer. */
CDPR_API cdpr_status cdpr_sim_restore(cdpr_sim *sim, const void *buf, size_t size);
/** Returns to the state right after cdpr_sim_create (the initial equilibrium), without rebuilding. */
CDPR_API cdpr_status cdpr_sim_reset(cdpr_sim *sim);

/** One kind of thing that went wrong in a run (a slack cable, an invalid estimate, a saturated
 *  controller...), collected by the engine from any block or check: identical reports (same code,
 *  cable and tower) are counted into one entry. Warnings are part of the run state (saved, restored). */
typedef struct cdpr_warning {
    char code[32];      /**< stable identifier, lower case with underscores, e.g. "cable_slack" */
    int cable;          /**< 1-based cable it concerns, 0 = none */
    int tower;          /**< 1-based tower it concerns, 0 = none */
    double first_t;     /**< s, first occurrence */
    double last_t;      /**< s, last occurrence */
    long count;         /**< occurrences (samples or rows, as the reporter counts them) */
    double duration;    /**< s, how long the condition held: each occurrence counts the period it was found at
                             (an output row's 1 / output.rate, a block sample's period, a pre-flight step) */
    double extreme;     /**< the most extreme value reported (its unit is the message's) */
    char message[160];  /**< what happened, written at the first report */
} cdpr_warning;

/** Most distinct warnings a run keeps; further distinct ones only count (cdpr_sim_warnings_dropped). */
#define CDPR_SIM_MAX_WARNINGS 64

/** Reports a warning at the current time: code (stable, < 32 characters), the cable and tower it concerns
 *  (1-based, 0 = none), a value whose extreme is kept (larger |value| wins; NAN = none) and a printf-style
 *  message, formatted at the first report only. Each report adds the period it was made at to the
 *  entry's duration (a block's sample period from its sample, one output row's from the engine's row
 *  checks). Allocation-free; callable from any block's sample (not from a load, which must stay pure).
 *  The engine itself reports (docs/summary.md lists every code): cable_slack, cable_negative_tension,
 *  cable_over_max, platform_below_ground, platform_outside_footprint, platform_above_anchors,
 *  nonfinite_output, tower_solve_failed at each output row; estimator_invalid_* (one code per failed
 *  assumption), compensation_held, compensation_saturated and winch_speed_limit from the built-in blocks;
 *  compensation_never_acted, tolerance_masked and tolerance_no_effect when the last row is recorded. */
CDPR_API void cdpr_sim_warn(cdpr_sim *sim, const char *code, int cable, int tower, double value, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
/** Number of distinct warnings so far. */
CDPR_API int cdpr_sim_warning_count(const cdpr_sim *sim);
/** Warning k (0-based, in order of first occurrence), or NULL. */
CDPR_API const cdpr_warning *cdpr_sim_warning(const cdpr_sim *sim, int k);
/** Reports of distinct warnings beyond CDPR_SIM_MAX_WARNINGS (counted, not kept). */
CDPR_API long cdpr_sim_warnings_dropped(const cdpr_sim *sim);

/** The pre-flight check, before any simulated time is spent (docs/summary.md#pre-flight): at instants every
 *  0.1 s of the run (at most 20,000, the last at the duration), the platform's static equilibrium under the
 *  commanded open-loop rest lengths (the rest-length mode's table) with the towers bending, gravity only (no
 *  wind, no corrections). Found: no equilibrium within 1 m of the target (preflight_no_equilibrium); a cable
 *  slack, i.e. eq. 3's activation below 0.5 or under force_min (preflight_lower_slack for the lower cables the
 *  estimator needs taut, else preflight_cable_slack); above force_max (preflight_over_max); an anchor of the
 *  platform below the ground, the platform outside the footprint or above the highest anchor
 *  (preflight_below_ground, _outside_footprint, _above_anchors); cables touching each other or the platform at
 *  the target (preflight_interference, for at most 64 cables). Each is one warning per code and cable, its
 *  message naming the first time and pose, counted per instant with the spacing as its period. Writes at most
 *  max entries to out and returns their number (*dropped, may be NULL: distinct findings beyond max), or -1
 *  when out of memory. Touches nothing of the run; allocates its own work memory. */
CDPR_API int cdpr_sim_preflight(const cdpr_sim *sim, cdpr_warning *out, int max, long *dropped);

/** What the stages of a sample hand each other (cdpr/block.h); a block may read and write it. */
CDPR_API cdpr_signals *cdpr_sim_signals(cdpr_sim *sim);
/** The same, read-only. */
CDPR_API const cdpr_signals *cdpr_sim_signals_const(const cdpr_sim *sim);
/** The model, trajectory and settings of the simulation. */
CDPR_API const cdpr_model *cdpr_sim_model(const cdpr_sim *sim);
/** The model the blocks believe (cdpr_sim_modules.nominal, else the plant's). */
CDPR_API const cdpr_model *cdpr_sim_nominal_model(const cdpr_sim *sim);
/** The trajectory of the simulation. */
CDPR_API const cdpr_trajectory *cdpr_sim_trajectory(const cdpr_sim *sim);
/** The numerical settings of the simulation. */
CDPR_API const cdpr_sim_def *cdpr_sim_get_def(const cdpr_sim *sim);
/** The output settings of the simulation. */
CDPR_API const cdpr_output_def *cdpr_sim_get_output_def(const cdpr_sim *sim);
/** s, the period the blocks are sampled at: 1 / sample_rate when a block closes the loop, else one row. */
CDPR_API double cdpr_sim_sample_period(const cdpr_sim *sim);
/** 1 when a block closes the loop (the blocks are sampled at the sample rate). */
CDPR_API int cdpr_sim_closes_loop(const cdpr_sim *sim);
/** The integration method the simulation uses: its def's, with CDPR_METHOD_AUTO resolved. */
CDPR_API cdpr_method cdpr_sim_method(const cdpr_sim *sim);
/** The blocks of the simulation (built-in first), their number, and block k's first output column. */
CDPR_API int cdpr_sim_block_count(const cdpr_sim *sim);
/** Block k (0-based), or NULL. */
CDPR_API const cdpr_block *cdpr_sim_block(const cdpr_sim *sim, int k);
/** The first output column of block k, or -1. */
CDPR_API int cdpr_sim_block_column(const cdpr_sim *sim, int k);
/** Every block's continuous load at (t, y): in's force and moment (about the centre of mass, world)
 *  and cable-drag fields; the rest lengths are left NULL. */
CDPR_API void cdpr_sim_external_load(const cdpr_sim *sim, double t, const double *y, cdpr_plant_inputs *in);
/** The last error as "t = ... s: what" (empty when none). */
CDPR_API const char *cdpr_sim_error(const cdpr_sim *sim);
/** Counters so far. */
CDPR_API cdpr_sim_stats cdpr_sim_get_stats(const cdpr_sim *sim);
/** The current state vector (CDPR_NY entries, see cdpr/plant.h). */
CDPR_API const double *cdpr_sim_state(const cdpr_sim *sim);
/** The rest lengths in force at the current state (n_cables entries: commanded plus corrections). */
CDPR_API const double *cdpr_sim_rest_lengths(const cdpr_sim *sim);
/** The estimator's sensitivity at the start, m of height per N of force error (root sum of squares
 *  over the lower load cells, by a finite difference through the estimator); NAN if not computed. */
CDPR_API double cdpr_sim_estimator_sensitivity(const cdpr_sim *sim);
/** The open-loop commanded rest lengths at time t (n_cables entries written to l0), from the table. */
CDPR_API void cdpr_sim_commanded_rest_lengths(const cdpr_sim *sim, double t, double *l0, double *l0_rate);

#ifdef __cplusplus
}
#endif
#endif

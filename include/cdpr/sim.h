/* cdpr/sim.h — the simulation engine: one robot model, one trajectory, one mutable state.
 *
 * A simulation integrates the plant (cdpr/plant.h) with SUNDIALS ARKODE between sample instants.
 * Controller-set inputs change only at the sample instants (sampled data); the open-loop commanded
 * rest lengths follow the target pose and are smooth in time. The run starts at rest in static
 * equilibrium under the initial rest lengths unless an initial state is given.
 * Rows of output (named columns, SI units) are produced at the output rate.
 */
#ifndef CDPR_SIM_H
#define CDPR_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "cdpr/export.h"
#include "cdpr/model.h"
#include "cdpr/status.h"
#include "cdpr/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Integration methods. */
typedef enum cdpr_method {
    CDPR_METHOD_DP45 = 0,   /**< explicit Dormand-Prince 5(4), MATLAB ode45's tableau (ARKODE ERKStep) */
    CDPR_METHOD_DIRK = 1,   /**< implicit SDIRK (ARKODE ARKStep, dense Newton) for stiff settings */
    CDPR_METHOD_BDF = 2     /**< variable-order BDF (CVODE) for stiff settings */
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
    cdpr_method method;       /**< integrator; default DP45 */
    double rtol;              /**< relative tolerance; default 1e-6 */
    double atol;              /**< absolute tolerance (state units); default 1e-9 */
    double max_step;          /**< s, largest step; 0 = no limit */
    double initial_step;      /**< s, first step; 0 = 1e-4 */
    double sample_rate;       /**< Hz, rate of the sampled-data inputs (controller, sensors); default 1000 */
    int sampled_inputs;       /**< 1 = hold the open-loop rest lengths constant between samples too */
    cdpr_rest_mode rest_mode; /**< baseline or pre-tensioned rest lengths */
    double pretension_upper;  /**< N, reference tension of upper cables for the distribution; default 2000 */
    double pretension_lower;  /**< N, reference tension of lower cables; default 1000 */
    double pretension_other;  /**< N, reference tension of other cables; default 1000 */
    int initial_state_given;  /**< 1 = start from initial_pose/initial_twist instead of static equilibrium */
    double initial_pose[6];   /**< x, y, z (m), roll, pitch, yaw (rad) of the platform origin */
    double initial_twist[6];  /**< vx, vy, vz (m/s, world), wx, wy, wz (rad/s, platform frame) */
    double rest_table_rate;   /**< Hz, sampling of the precomputed rest-length table; default 50 */
} cdpr_sim_def;

/** Output settings. */
typedef struct cdpr_output_def {
    double rate;      /**< Hz, rows per second of simulated time; default 100 */
    int precision;    /**< significant digits in the CSV; default 10 */
} cdpr_output_def;

/** Defaults of cdpr_sim_def. */
CDPR_API cdpr_sim_def cdpr_default_sim_def(void);
/** Defaults of cdpr_output_def. */
CDPR_API cdpr_output_def cdpr_default_output_def(void);
/** Name of a method ("dp45", "dirk", "bdf"). */
CDPR_API const char *cdpr_method_name(cdpr_method m);
/** Parses a method name; 0 on success, -1 if unknown. */
CDPR_API int cdpr_method_from_name(const char *name, cdpr_method *out);
/** Name of a rest mode ("rigid", "pretension"). */
CDPR_API const char *cdpr_rest_mode_name(cdpr_rest_mode m);
/** Parses a rest-mode name; 0 on success, -1 if unknown. */
CDPR_API int cdpr_rest_mode_from_name(const char *name, cdpr_rest_mode *out);
/** Checks a sim def; reports problems through fn under prefix and returns their number. */
CDPR_API int cdpr_sim_def_validate(const cdpr_sim_def *def, const char *prefix, cdpr_issue_fn fn, void *user);

#ifdef __cplusplus
}
#endif
#endif

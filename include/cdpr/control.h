/* cdpr/control.h — error compensation (section III.D): a discrete PID, a winch model, and the
 * paper's two simultaneous processes acting on the upper cables' rest lengths.
 *
 *  (a) synchronized lifting: one PID on the estimated vertical error ez drives the same rest-length
 *      change of ALL upper cables;
 *  (b) separate lifting: one PID per upper cable on its distal anchor height error dz_b (eq. 17)
 *      drives that cable alone.
 *
 * Sign conventions (all lengths in m):
 *  - measurements: ez = z_actual - z_target (negative = platform below target); dz_b > 0 when the
 *    distal anchor is above its target height (cdpr/estimator.h);
 *  - each loop's PID output is a LIFT (m, positive = raise): lift = PID(setpoint 0, measurement);
 *  - the controller's output per upper cable is a rest-length CORRECTION, correction = -(lift_sync +
 *    lift_separate_i): negative = reel in = shorten the cable = raise its anchor. The commanded rest
 *    length of upper cable i is l0_i(trajectory) + correction_i (through the winch, if modelled).
 *
 * PID (period h, error e = r - y, derivative on the measurement y, all discrete):
 *   P_k = kp e_k
 *   D_k = Tf / (Tf + h) D_{k-1} - kd / (Tf + h) (y_k - y_{k-1})          (backward Euler of -kd s/(1 + Tf s) y)
 *   v_k = P_k + I_k + D_k,   u_k = rate_limit(clamp(v_k, out_min, out_max))
 *   I_{k+1} = I_k + ki h e_k  [+ h/Tt (u_k - v_k) with back-calculation; held when clamping and
 *             e_k pushes further into the saturation]
 * Plain C, fixed-size state, nothing allocates, no globals.
 */
#ifndef CDPR_CONTROL_H
#define CDPR_CONTROL_H

#include <stddef.h>

#include "cdpr/export.h"
#include "cdpr/model.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Anti-windup scheme of the PID. */
typedef enum cdpr_antiwindup {
    CDPR_AW_NONE = 0,     /**< plain integration (winds up; for comparison) */
    CDPR_AW_CLAMP = 1,    /**< conditional integration: stop integrating while saturated in the error's direction */
    CDPR_AW_BACKCALC = 2  /**< back-calculation: the integrator tracks the saturated output with time constant Tt */
} cdpr_antiwindup;

/** What defines a PID. Units: "out" = the output unit, "err" = the measurement unit. */
typedef struct cdpr_pid_def {
    double dt;           /**< s, sample period; default 1e-3 (1 kHz) */
    double kp;           /**< out/err, proportional gain; default 1 */
    double ki;           /**< out/(err s), integral gain; default 0 */
    double kd;           /**< out s/err, derivative gain on the measurement; default 0 */
    double d_filter_tau; /**< s, time constant Tf of the first-order derivative filter (0 = raw difference); default 0.01 */
    double out_min;      /**< out, lower output limit; out_min == out_max == 0 means no limits; default 0 */
    double out_max;      /**< out, upper output limit; default 0 */
    double rate_max;     /**< out/s, largest output change per second; 0 = none; default 0 */
    cdpr_antiwindup antiwindup; /**< default CDPR_AW_BACKCALC */
    double tracking_time; /**< s, back-calculation Tt; 0 = auto: sqrt(Ti Td) with kd, else Ti = kp/ki, at least dt
                               (dt when kp = 0) */
} cdpr_pid_def;

/** A PID's state. Fixed size; copy to fork. */
typedef struct cdpr_pid {
    cdpr_pid_def def;   /**< definition */
    double tt;          /**< s, back-calculation time constant in use */
    double integral;    /**< out, I_k */
    double deriv;       /**< out, D_{k-1} */
    double y_prev;      /**< err, the last measurement */
    double u_prev;      /**< out, the last output */
    double v_prev;      /**< out, the last unsaturated output */
    int fresh;          /**< 1 until the first step after init/reset/hold (no derivative kick) */
    int saturated;      /**< 1 when the last output was limited (level or rate) */
} cdpr_pid;

/** Defaults: 1 kHz, kp = 1, ki = kd = 0, Tf = 0.01 s, no limits, back-calculation. */
CDPR_API cdpr_pid_def cdpr_default_pid_def(void);
/** Validates def and initialises pid (output and integral 0); CDPR_ERR_INPUT on a bad def. */
CDPR_API cdpr_status cdpr_pid_init(cdpr_pid *pid, const cdpr_pid_def *def);
/** Zeroes the integral, filter and output memory. */
CDPR_API void cdpr_pid_reset(cdpr_pid *pid);
/** One sample: returns the output u_k (out) for setpoint r and measurement y (err). */
CDPR_API double cdpr_pid_step(cdpr_pid *pid, double r, double y);
/** Skips a sample (measurement unusable): the output and integral stay, the derivative restarts at
 *  the next step; returns the held output. */
CDPR_API double cdpr_pid_hold(cdpr_pid *pid);

/** What defines a winch: the rest length it pays out follows its command through a first-order
 *  lag, at most at its rope speed. */
typedef struct cdpr_winch_def {
    double dt;        /**< s, sample period; default 1e-3 */
    double tau;       /**< s, time constant of the lag (0 = ideal: follows the command at once); default 0.05 */
    double speed_max; /**< m/s, rope speed limit (0 = unlimited); default 0.5 */
} cdpr_winch_def;

/** A winch's state. */
typedef struct cdpr_winch {
    cdpr_winch_def def; /**< definition */
    double position;    /**< m, current paid-out length (or correction) */
    double speed;       /**< m/s, (position_k - position_{k-1}) / dt of the last step */
} cdpr_winch;

/** Defaults: 1 kHz, tau 0.05 s, 0.5 m/s. */
CDPR_API cdpr_winch_def cdpr_default_winch_def(void);
/** Validates def and sets the initial position (m); CDPR_ERR_INPUT on a bad def. */
CDPR_API cdpr_status cdpr_winch_init(cdpr_winch *w, const cdpr_winch_def *def, double position);
/** One sample: moves toward command (m) — exact zero-order-hold response of the lag, then the speed
 *  limit — and returns the new position (m). Ramp linearly at w->speed within the sample if wanted. */
CDPR_API double cdpr_winch_step(cdpr_winch *w, double command);

/** Most cables of a robot the controller accepts. */
#define CDPR_CTRL_MAX_CABLES 32
/** Most upper cables driven by the controller. */
#define CDPR_CTRL_MAX_UPPER 16

/** What defines the compensation controller. */
typedef struct cdpr_controller_def {
    const cdpr_model *model; /**< robot; read at init only to count cables and list upper cables (may be NULL
                                  when n_cables and n_upper are given) */
    int n_cables;            /**< cables of the robot (size of the output arrays); 0 = from the model */
    int n_upper;             /**< upper cables driven; 0 = every CDPR_ROLE_UPPER cable of the model */
    int upper[CDPR_CTRL_MAX_UPPER]; /**< their model cable indices when n_upper > 0 */
    double dt;               /**< s, control period, copied into both PIDs; default 1e-3 */
    int sync_enabled;        /**< 1 = run process (a), synchronized lifting on ez; default 1 */
    int separate_enabled;    /**< 1 = run process (b), separate lifting on each dz_b; default 1 */
    int separate_zero_mean;  /**< 1 = feed process (b) dz_b minus its mean over the upper cables, so that (b)
                                  only tilts and leaves the height to (a); default 1 */
    int hold_when_invalid;   /**< 1 = hold both processes while the estimate is invalid; default 1 */
    cdpr_pid_def sync;       /**< (a): ez (m) -> common lift (m). Default PI kp 0.01, ki 0.5 /s, kd 0,
                                  limits +-0.2 m, rate 0.05 m/s (docs/estimation.md explains the choice) */
    cdpr_pid_def separate;   /**< (b): dz_b (m) -> lift of its cable (m). Default PI kp 0.01, ki 1 /s, kd 0,
                                  limits +-0.05 m, rate 0.02 m/s */
} cdpr_controller_def;

/** One sample's controller input (from cdpr_est_output). */
typedef struct cdpr_ctrl_input {
    double ez;           /**< m, estimated vertical error z_actual - z_target */
    const double *dz_b;  /**< m, distal anchor height errors per model cable (upper entries read); NULL = zeros */
    int valid;           /**< 1 when the estimate may be used */
} cdpr_ctrl_input;

/** One sample's controller output. */
typedef struct cdpr_ctrl_output {
    double correction[CDPR_CTRL_MAX_CABLES]; /**< m, rest-length correction per model cable (upper cables; others 0);
                                                  negative = reel in */
    double lift_sync;                        /**< m, output of process (a) */
    double lift_separate[CDPR_CTRL_MAX_CABLES]; /**< m, output of process (b) per model cable */
    int held;                                /**< 1 when the loops were held (invalid estimate) */
} cdpr_ctrl_output;

/** The controller state. Fixed size. */
typedef struct cdpr_controller {
    cdpr_controller_def def;         /**< definition (model pointer cleared) */
    int n_cables;                    /**< cables of the robot */
    int n_upper;                     /**< upper cables driven */
    int upper[CDPR_CTRL_MAX_UPPER];  /**< their model indices */
    cdpr_pid sync;                   /**< process (a) */
    cdpr_pid separate[CDPR_CTRL_MAX_UPPER]; /**< process (b), one per upper cable */
} cdpr_controller;

/** Defaults: both processes on, the gains stated on the fields, 1 kHz. */
CDPR_API cdpr_controller_def cdpr_default_controller_def(void);
/** Validates def and initialises the controller; CDPR_ERR_INPUT with a message in err on a bad def. */
CDPR_API cdpr_status cdpr_controller_init(cdpr_controller *c, const cdpr_controller_def *def, char *err,
                                          size_t err_size);
/** Zeroes every loop's memory (outputs restart at 0). */
CDPR_API void cdpr_controller_reset(cdpr_controller *c);
/** One control sample; allocation-free. */
CDPR_API void cdpr_controller_step(cdpr_controller *c, const cdpr_ctrl_input *in, cdpr_ctrl_output *out);

#ifdef __cplusplus
}
#endif
#endif

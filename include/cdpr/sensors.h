/* cdpr/sensors.h — the robot's measuring chain: a load cell and an electronic level on each
 * instrumented cable, and an attitude sensor (gyroscope / IMU) on the platform (section III.C).
 *
 * Every channel turns a true value x into a measurement
 *     y = Q(x + bias + sigma * N(0, 1)),   Q(v) = resolution * round(v / resolution)
 * where bias is the channel's fixed bias plus a per-sensor calibration offset drawn once at
 * init (bias_sigma) plus an optional random walk (bias_walk), and Q is skipped when the
 * resolution is 0. A channel slower than the control rate samples at its own rate and holds
 * its last value in between (zero-order hold). Randomness comes from cdpr_rng streams owned by
 * the sensor set, seeded from the def: the same seed gives the same measurements.
 *
 * The rise angle of a cable is the angle of the cable direction above the horizontal, taken
 * at the distal (platform) end and pointing toward the proximal anchor: positive when the
 * proximal anchor is higher than the distal anchor (a hanging platform gives positive angles
 * on horizontal lower cables). Plain C, fixed-size state, nothing allocates.
 */
#ifndef CDPR_SENSORS_H
#define CDPR_SENSORS_H

#include <stdint.h>

#include "cdpr/export.h"
#include "cdpr/math.h"
#include "cdpr/random.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most cables a sensor set can instrument. */
#define CDPR_SENSORS_MAX_CABLES 32

/** Error model and rate of one kind of channel (all channels of that kind share it). */
typedef struct cdpr_channel_def {
    double sigma;      /**< white noise standard deviation (channel unit: N or rad) */
    double bias;       /**< fixed bias added to every measurement (channel unit); typical 0 */
    double bias_sigma; /**< std of a per-sensor calibration offset drawn once at init (channel unit); typical 0 */
    double bias_walk;  /**< bias random walk, channel unit per sqrt(s) (drift); typical 0 */
    double resolution; /**< quantisation step (channel unit); 0 = none */
    double range;      /**< measurements clip to [-range, range] (channel unit); 0 = no clipping */
    double rate;       /**< Hz, sampling rate; 0 = every control sample; held in between when slower */
} cdpr_channel_def;

/** What defines a sensor set. */
typedef struct cdpr_sensors_def {
    int n_cables;    /**< cables of the robot (arrays below and in truth/readings are indexed by cable) */
    double dt;       /**< s, control sample period at which cdpr_sensors_step is called; typical 1e-3 */
    uint64_t seed;   /**< seed of the noise streams; typical 1 */
    cdpr_channel_def force; /**< load cells, N: default sigma 5 N (0.05 % of a 10 kN cell), resolution 0.1 N,
                                 range 10 kN, rate 0 (every sample) */
    cdpr_channel_def level; /**< electronic levels, rad: default sigma 0.01 deg, resolution 0.001 deg,
                                 range 90 deg, rate 0 */
    cdpr_channel_def imu;   /**< attitude (roll, pitch, yaw), rad: default sigma 0.01 deg, resolution
                                 0.001 deg, no range, rate 0 */
    int has_force[CDPR_SENSORS_MAX_CABLES]; /**< 1 = cable i has a load cell; default all 1 */
    int has_level[CDPR_SENSORS_MAX_CABLES]; /**< 1 = cable i has an electronic level; default all 1 */
} cdpr_sensors_def;

/** True values handed to the sensors at one sample (struct of arrays, indexed by cable). */
typedef struct cdpr_sensor_truth {
    const double *tension; /**< N, true tension of each cable (n_cables entries) */
    const double *rise;    /**< rad, true rise angle of each cable (n_cables entries; see cdpr_rise_angle) */
    double rpy[3];         /**< rad, true platform attitude: roll, pitch, yaw (cdpr/math.h convention) */
} cdpr_sensor_truth;

/** What the sensors report at one sample. Uninstrumented cables read 0. */
typedef struct cdpr_sensor_readings {
    double tension[CDPR_SENSORS_MAX_CABLES]; /**< N, measured tensions */
    double rise[CDPR_SENSORS_MAX_CABLES];    /**< rad, measured rise angles */
    double rpy[3];                           /**< rad, measured roll, pitch, yaw */
    int fresh_force; /**< 1 when the load cells sampled at this call (0 = held value) */
    int fresh_level; /**< 1 when the levels sampled at this call */
    int fresh_imu;   /**< 1 when the attitude sensor sampled at this call */
} cdpr_sensor_readings;

/** One channel's private state (held value and bias). */
typedef struct cdpr_channel_state {
    double held; /**< last sampled measurement */
    double bias; /**< current total bias (fixed + calibration offset + walk) */
} cdpr_channel_state;

/** A sensor set: definition, noise streams and held values. Fixed size; copy it to fork. */
typedef struct cdpr_sensors {
    cdpr_sensors_def def;        /**< the definition as given */
    cdpr_rng rng_force;          /**< noise stream of the load cells */
    cdpr_rng rng_level;          /**< noise stream of the levels */
    cdpr_rng rng_imu;            /**< noise stream of the attitude sensor */
    cdpr_channel_state force[CDPR_SENSORS_MAX_CABLES]; /**< load cell states */
    cdpr_channel_state level[CDPR_SENSORS_MAX_CABLES]; /**< level states */
    cdpr_channel_state imu[3];   /**< roll, pitch, yaw channel states */
    long long step_count;        /**< control samples taken so far */
} cdpr_sensors;

/** Defaults: 1 kHz, seed 1, the realistic noise figures stated on each channel, every cable
 *  instrumented; n_cables = 0 must be set by the caller. */
CDPR_API cdpr_sensors_def cdpr_default_sensors_def(void);

/** Validates def and initialises s (draws the calibration offsets); CDPR_ERR_INPUT on a bad def. */
CDPR_API cdpr_status cdpr_sensors_init(cdpr_sensors *s, const cdpr_sensors_def *def);

/** Takes one control sample (time = step_count * dt) of the true values and writes the readings;
 *  allocates nothing. */
CDPR_API void cdpr_sensors_step(cdpr_sensors *s, const cdpr_sensor_truth *truth, cdpr_sensor_readings *out);

/** The rise angle (rad) of a cable whose vector from the distal to the proximal anchor is l
 *  (world frame, e.g. l_i of eq. 1): atan2(l.z, |l.xy|), positive when the proximal end is higher. */
CDPR_API double cdpr_rise_angle(cdpr_vec3 l);

#ifdef __cplusplus
}
#endif
#endif

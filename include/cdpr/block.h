/* cdpr/block.h — sampled-data blocks: how sensors, estimators, filters, controllers, disturbances and
 * a user's own code plug into the simulation engine (cdpr/sim.h).
 *
 * A block is an operation table (cdpr_block_ops, like SUNDIALS' N_Vector or SUNLinearSolver tables)
 * and an instance pointer the engine hands back to every operation. Every op is optional (NULL):
 *   start   once, before the first step, with the sample period the block will be called at;
 *   load    a continuous load on the plant (force and moment about the centre of mass) at (t, y):
 *           called inside the right-hand side, so pure in (t, y), cheap, and allocation-free;
 *   sample  at each sample instant: read the plant and the signals, update the block's state and
 *           write its signals (a controller writes cdpr_signals.correction);
 *   columns the block's output columns (names), appended to the engine's after the blocks before it;
 *   record  fill those columns of an output row (may update display-only state);
 *   state   the block's mutable state as one contiguous region of state_size bytes: cdpr_sim_save
 *           copies it, cdpr_sim_restore writes it back, so a saved run continues bit for bit;
 *   destroy free the instance (called by cdpr_sim_destroy).
 *
 * The order of a sample: blocks are called in stage order (SENSE, ESTIMATE, FILTER, CONTROL, OBSERVE)
 * and, within a stage, in the order they were given to the engine (the built-in blocks first). The
 * signals (cdpr_signals) carry what one stage hands the next: measurements, the estimate, the
 * conditioned errors, the corrections. When any block closes the loop (ops->closes_loop), every block
 * is sampled at simulation.sample_rate and the integrator stops at each sample instant; otherwise the
 * blocks only observe, sampled once per output row. A block's sample and record may read the plant's
 * quantities at the current state (cdpr_sim_plant) without recomputing them.
 *
 * Ownership: the engine owns neither ops (static storage, typically) nor self until it calls destroy.
 * Nothing of this interface allocates during a step unless a block does, which the built-ins never do.
 */
#ifndef CDPR_BLOCK_H
#define CDPR_BLOCK_H

#include <stddef.h>

#include "cdpr/control.h"
#include "cdpr/estimator.h"
#include "cdpr/export.h"
#include "cdpr/plant.h"
#include "cdpr/sensors.h"

#ifdef __cplusplus
extern "C" {
#endif

struct cdpr_sim;

/** Where a block runs in a sample. */
typedef enum cdpr_block_stage {
    CDPR_STAGE_SENSE = 0,    /**< measurements of the plant (sensors) */
    CDPR_STAGE_ESTIMATE = 1, /**< estimates from the measurements */
    CDPR_STAGE_FILTER = 2,   /**< conditioning of the estimate before control */
    CDPR_STAGE_CONTROL = 3,  /**< commands: rest-length corrections */
    CDPR_STAGE_OBSERVE = 4   /**< blocks that only watch (loggers, displays) */
} cdpr_block_stage;

/** Longest column name, terminating zero included. */
#define CDPR_COLUMN_NAME_MAX 32

/** What the stages of a sample hand each other (owned by the engine, read and written by blocks).
 *  Per-cable arrays are indexed by model cable. Values hold from one sample to the next. */
typedef struct cdpr_signals {
    int n_cables;                    /**< cables of the model */
    int has_readings;                /**< 1 once a SENSE block wrote readings */
    cdpr_sensor_readings readings;   /**< the latest measurements (tensions N, rise angles rad, attitude rad) */
    int has_estimate;                /**< 1 once an ESTIMATE block wrote estimate */
    cdpr_est_output estimate;        /**< the latest estimate of the errors (cdpr/estimator.h) */
    double ez;                       /**< m, the vertical error the controllers act on (FILTER output) */
    double dz_b[CDPR_CTRL_MAX_CABLES]; /**< m, the upper anchors' height errors they act on */
    int valid;                       /**< 1 when ez and dz_b may be used */
    double sensitivity;              /**< m/N, the estimator's sensitivity to the lower load cells at its first
                                          sample (cdpr_estimator_sensitivity); NAN until then */
    double *correction;              /**< m, rest-length correction of each cable (n_cables), added to the
                                          open-loop commanded rest length; written by CONTROL blocks, or
                                          by the caller between two calls (the next call then restarts the
                                          integrator) */
} cdpr_signals;

/** The operations of a block (see the header comment). */
typedef struct cdpr_block_ops {
    const char *name;        /**< short name, e.g. "sensors" (messages, docs) */
    cdpr_block_stage stage;  /**< where it runs in a sample */
    int closes_loop;         /**< 1 = its sample changes the plant's inputs (a controller) */
    /** Called once before the first step; dt (s) is the period the block is sampled at. 0 = ok; nonzero
     *  = failure (the first step then fails with this block's name). */
    int (*start)(void *self, const struct cdpr_sim *sim, double dt);
    /** Adds the block's continuous load at time t and state y to in->force and in->moment (N, N*m,
     *  world, moment about the centre of mass) and may set the cable drag fields. */
    void (*load)(const void *self, const struct cdpr_sim *sim, double t, const double *y, cdpr_plant_inputs *in);
    /** One sample at time t (s). */
    void (*sample)(void *self, struct cdpr_sim *sim, double t);
    /** The block's output columns: returns their number and, when names is not NULL, writes them. */
    int (*columns)(const void *self, const struct cdpr_sim *sim, char (*names)[CDPR_COLUMN_NAME_MAX]);
    /** Fills the block's columns of the output row at time t. */
    void (*record)(void *self, const struct cdpr_sim *sim, double t, double *row);
    /** Bytes of the block's mutable state (0 = stateless). */
    size_t (*state_size)(const void *self);
    /** The block's mutable state: state_size bytes at one address. */
    void *(*state)(void *self);
    /** Frees the instance. */
    void (*destroy)(void *self);
} cdpr_block_ops;

/** A block: its operations and its instance. */
typedef struct cdpr_block {
    const cdpr_block_ops *ops; /**< operations (not owned) */
    void *self;                /**< instance (destroyed by the engine through ops->destroy) */
} cdpr_block;

#ifdef __cplusplus
}
#endif
#endif

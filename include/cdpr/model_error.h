/* cdpr/model_error.h — how the robot as built differs from the robot as designed.
 *
 * A simulation may integrate a true robot while its estimator, controllers and planner believe a nominal
 * one (cdpr_sim_modules.nominal). cdpr_model_error_apply builds the true robot's definition from the
 * nominal definition and a cdpr_model_error_def: the towers' compliance, the cables' modulus, the lower
 * anchors' height and the platform's mass, each a fixed error plus an optional random draw from a seeded
 * stream, so that a study can draw many robots reproducibly. All zero (the default) = the nominal robot.
 *
 * Draws: value = mean + sigma * N(0, 1), one independent draw per tower (compliance), per cable (modulus),
 * per lower cable (anchor height) and one for the platform (mass). Each kind has its own stream of the
 * seed (1 towers, 2 cables, 3 lower anchors, 4 platform), and every entry is drawn whether or not its sigma
 * is zero, so changing one sigma never changes the other kinds' draws.
 */
#ifndef CDPR_MODEL_ERROR_H
#define CDPR_MODEL_ERROR_H

#include <stddef.h>
#include <stdint.h>

#include "cdpr/export.h"
#include "cdpr/model.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The errors of the robot as built against the nominal definition. */
typedef struct cdpr_model_error_def {
    double tower_compliance;          /**< relative: 0.05 = the real towers are 5 % more compliant (E I / 1.05) */
    double tower_compliance_sigma;    /**< relative, standard deviation of each tower's own draw */
    double cable_modulus;             /**< relative: 0.1 = every cable's E is 10 % higher than nominal */
    double cable_modulus_sigma;       /**< relative, standard deviation of each cable's own draw */
    double lower_anchor_height;       /**< m, added to the height of every lower cable's proximal anchor */
    double lower_anchor_height_sigma; /**< m, standard deviation of each lower anchor's own draw */
    double platform_mass;             /**< relative: 0.02 = the platform is 2 % heavier (mass and inertia scale) */
    double platform_mass_sigma;       /**< relative, standard deviation of the platform's draw */
    uint64_t seed;                    /**< seed of the draws */
} cdpr_model_error_def;

/** All zero: the robot as designed. */
CDPR_API cdpr_model_error_def cdpr_default_model_error_def(void);
/** 1 when def changes nothing (every error and every sigma zero). */
CDPR_API int cdpr_model_error_is_zero(const cdpr_model_error_def *def);
/** Checks the ranges (relative errors in [-0.5, 1], their sigmas in [0, 0.1]; heights within 1 m, sigma
 *  within 0.1 m); reports under prefix and returns the number of problems. */
CDPR_API int cdpr_model_error_validate(const cdpr_model_error_def *def, const char *prefix, cdpr_issue_fn fn, void *user);
/** Writes the true robot's definition: *out is nominal with its towers and cables copied into towers
 *  (nominal->n_towers entries) and cables (nominal->n_cables) and changed by def: tower E / (1 + c),
 *  cable E * (1 + e), lower anchors' height (tower anchors) or point.z (fixed anchors) + dz, platform mass
 *  and inertia * (1 + m). CDPR_ERR_INPUT (message in err) when
 *  a draw leaves a factor below 0.1 (a sigma far too large for its mean). Allocation-free. */
CDPR_API cdpr_status cdpr_model_error_apply(const cdpr_robot_def *nominal, const cdpr_model_error_def *def,
                                            cdpr_robot_def *out, cdpr_tower_def *towers, cdpr_cable_def *cables,
                                            char *err, size_t err_size);

#ifdef __cplusplus
}
#endif
#endif

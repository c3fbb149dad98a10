/* cdpr/plant.h — the physics of the robot: the right-hand side of the equations of motion.
 *
 * State vector y (CDPR_NY doubles):
 *   y[0..2]   r_c   m      centre of mass, world frame
 *   y[3..6]   q            attitude quaternion (w, x, y, z), platform -> world
 *   y[7..9]   v_c   m/s    velocity of the centre of mass, world frame
 *   y[10..12] w     rad/s  angular velocity, platform frame
 *   y[13]     theta rad    damper angle relative to the platform (phi_d - phi of eq. 18)
 *   y[14]     W_d   rad/s  damper absolute spin rate about the platform z axis
 * One evaluation runs these phases: cable geometry (eq. 1), tower-cable solve (eq. 3, 4, 7,
 * solved together so there is no lag), wrench (eq. 2, 5), damper coupling (eq. 18), rigid-body
 * derivatives (eq. 5-6 with gyroscopic terms). See docs/model.md.
 */
#ifndef CDPR_PLANT_H
#define CDPR_PLANT_H

#include "cdpr/catenary.h"
#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/math.h"
#include "cdpr/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Offsets in the state vector. */
enum {
    CDPR_Y_POS = 0,
    CDPR_Y_QUAT = 3,
    CDPR_Y_VEL = 7,
    CDPR_Y_OMEGA = 10,
    CDPR_Y_DAMPER_ANGLE = 13,
    CDPR_Y_DAMPER_RATE = 14,
    CDPR_NY = 15
};

/** What drives the plant at one instant. Arrays have n_cables entries and are owned by the caller. */
typedef struct cdpr_plant_inputs {
    const double *rest_length;      /**< m, rest length l0 of each cable */
    const double *rest_length_rate; /**< m/s, its time derivative (NULL = all zero) */
    cdpr_vec3 force;                /**< N, external force at the centre of mass, world (wind) */
    cdpr_vec3 moment;               /**< N*m, external moment about the centre of mass, world (wind) */
    cdpr_vec3 wind_velocity;        /**< m/s, wind at the cables, world (used when cable_drag > 0) */
    double cable_drag;              /**< drag coefficient C_d of the cables (typical 1.2); 0 = no wind drag on cables */
    double air_density;             /**< kg/m^3, rho of the air for the cables' drag (1.225) */
} cdpr_plant_inputs;

/** Scratch memory and the results of the last evaluation; one per simulation (not shared between threads).
 *  All arrays have n_cables entries (tower arrays n_towers) and are owned by the work object. */
typedef struct cdpr_plant_work {
    double *length;        /**< m, geometric length |l_i| between the undeformed anchors (the chord); over a pulley
                                the whole run, winch -> pulley -> distal anchor */
    double *free_length;   /**< m, the straight free segment to the platform: length for a point anchor, exit
                                point -> distal anchor over a pulley (the length array itself for a model without
                                pulleys) */
    double *length_rate;   /**< m/s, its rate */
    double *stretch;       /**< m, dl = |l_i| - l0 - e_i */
    double *tension;       /**< N, cable tension f_i (eq. 3-4) */
    double *elongation;    /**< m, e_i: tower deflection seen as cable elongation (eq. 7) */
    cdpr_vec3 *unit;       /**< unit vector from the distal to the proximal anchor (u_i), along the chord (over a
                                pulley, along the free segment toward the exit point) */
    cdpr_vec3 *pull;       /**< per N of tension, the force of cable i on its proximal anchor: -u_i, or over a pulley
                                the resultant of its free and winch segments (the tower carries its horizontal part);
                                filled only for a model with pulleys */
    cdpr_vec3 *swivel_normal; /**< over a pulley: sqrt(kappa) n, n the normal of the pulley's plane (cdpr_pulley_run);
                                   zero for a point anchor */
    cdpr_vec3 *tangent;    /**< unit vector along which cable i pulls the platform: u_i for a straight cable, the
                                catenary's end tangent for a sagging one (tension * tangent is the force) */
    cdpr_vec3 *distal;     /**< m, position of each distal anchor, world */
    cdpr_vec3 *distal_velocity; /**< m/s, velocity of each distal anchor, world */
    cdpr_catenary_memory *sag_memory; /**< the sagging cables' last solutions (warm starts; part of the run state) */
    cdpr_vec3 *anchor_disp; /**< m, horizontal displacement of each cable's proximal anchor (tower bending) */
    cdpr_vec3 *arm;        /**< m, R d_i: each distal anchor from the centre of mass, world frame */
    cdpr_vec3 *tower_tip;  /**< m, horizontal displacement of each tower's free end */
    cdpr_vec3 force;       /**< N, resultant force of the cables on the platform, world */
    cdpr_vec3 moment;      /**< N*m, resultant moment of the cables about the CoM, world */
    double damper_torque;  /**< N*m, torque of the damper on the platform about its z axis (M_d) */
    int tower_iterations;  /**< Newton iterations of the last tower solve (all towers) */
    long tower_iterations_total; /**< Newton iterations of all tower solves (counter) */
    int tower_failures;    /**< tower solves that did not converge (counter, never reset by the plant) */
    int sag_failures;      /**< catenary solves that did not converge, the cable then pulling nothing (counter; they
                                are counted in tower_failures too) */
    long evaluations;      /**< right-hand-side evaluations (counter) */
} cdpr_plant_work;

/** Allocates the work memory for a model. Returns NULL when out of memory. */
CDPR_API cdpr_plant_work *cdpr_plant_work_create(const cdpr_model *model);
/** Frees it (NULL is fine). */
CDPR_API void cdpr_plant_work_destroy(cdpr_plant_work *work);

/** Cable tensions and the resultant wrench at state y (fills work; no derivative). Returns 0, or 1
 *  when a value is not finite. */
CDPR_API int cdpr_plant_forces(const cdpr_model *model, cdpr_plant_work *work, const cdpr_plant_inputs *in,
                               const double *y);
/** dy/dt at state y. Returns 0 on success, 1 (recoverable: retry a smaller step) when a value is
 *  not finite. Allocates nothing. */
CDPR_API int cdpr_plant_rhs(const cdpr_model *model, cdpr_plant_work *work, const cdpr_plant_inputs *in,
                            const double *y, double *ydot);

/** The pose of the platform origin in state y. */
CDPR_API cdpr_pose cdpr_plant_pose(const cdpr_model *model, const double *y);
/** Fills y for a pose of the platform origin and a twist (v: m/s of the origin, world; w: rad/s, platform
 *  frame); the damper starts aligned and at the platform's spin rate. */
CDPR_API void cdpr_plant_state_from_pose(const cdpr_model *model, cdpr_pose pose, cdpr_vec3 v, cdpr_vec3 w,
                                         double *y);
/** The damper's torque M_d (N*m) on the platform about its z axis in state y (eq. 18's coupling:
 *  c_d theta + b_d theta_dot, theta the damper's angle relative to the platform); 0 without a damper. */
CDPR_API double cdpr_plant_damper_torque(const cdpr_model *model, const double *y);
/** The moment (N*m, world) about the centre of mass of a force (N, world) applied with moment (N*m) about
 *  the platform origin, in state y: the transfer M + (origin - com) x F. */
CDPR_API cdpr_vec3 cdpr_plant_moment_about_com(const cdpr_model *model, const double *y, cdpr_vec3 force,
                                               cdpr_vec3 moment);
/** Cable i's vector (m, world) from its distal anchor to its deflected proximal anchor after the last
 *  evaluation in work: what an electronic level on the cable sees (cdpr_rise_angle of it). */
CDPR_API cdpr_vec3 cdpr_plant_deformed_cable_vector(const cdpr_plant_work *work, int i);
/** The direction (not unit for a straight cable) along which a level on cable i at the platform lies after the last
 *  evaluation in work: the deformed cable vector of a straight cable, the catenary's end tangent of a sagging one
 *  (the rope's own direction where the level sits). The sensors and the workspace's estimator class read it. */
CDPR_API cdpr_vec3 cdpr_plant_level_direction(const cdpr_model *model, const cdpr_plant_work *work, int i);
/** Kinetic energy (J) of platform and damper in state y. */
CDPR_API double cdpr_plant_kinetic_energy(const cdpr_model *model, const double *y);

#ifdef __cplusplus
}
#endif
#endif

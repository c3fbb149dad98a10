/* cdpr/modes.h — the plant linearised at a static equilibrium: stiffness, damping and mass matrices,
 * natural frequencies, damping ratios and mode shapes.
 *
 * Coordinates q (world axes): the centre of mass displacement (m, 3), a small rotation vector of the
 * platform (rad, 3), and with the damper fitted its absolute angle about the platform's z axis (rad).
 * About the equilibrium the plant obeys M q'' + C q' + K q = 0 with
 *   K = -d(net wrench)/dq: the cables with the towers solved together (eq. 3, 4, 7 — the towers'
 *       compliance in series with the cables and their cross-influence on one tower) and the geometric
 *       stiffness of the tensions, by central differences of cdpr_static_residual (the plant itself);
 *       plus the damper spring c_d (eq. 18) between the platform's and the damper's rotation;
 *   C = -d(net wrench)/dq': the cables' viscosity (eq. 4) through the same tower solve, by central
 *       differences of cdpr_plant_forces in the velocities, plus the media damping (eq. 5) and b_d;
 *   M = diag(m I, R J R^T, J_d): platform and damper mass, the inertia about the centre of mass with
 *       the damper's transverse inertia, and the damper's axial inertia.
 * K is not symmetric under the `paper` tower coupling (issue: a non-reciprocal coupling), so the modes
 * come from the eigenvalues lambda of the state matrix [0 I; -M^-1 K  -M^-1 C] (real non-symmetric, by
 * Hessenberg QR): natural frequency |lambda|, damping ratio -Re(lambda)/|lambda|, damped frequency
 * Im(lambda). Shapes are the displacement part of the eigenvector, made real by its largest component,
 * expressed for the platform ORIGIN (x, y, z, then the rotation vector ~ roll, pitch, yaw at small
 * angles) and scaled so that the largest |entry| is 1.
 */
#ifndef CDPR_MODES_H
#define CDPR_MODES_H

#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/model.h"
#include "cdpr/plant.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most degrees of freedom: 6 platform coordinates and the damper. */
#define CDPR_MODES_MAX_DOF 7

/** One mode of the linearised plant. */
typedef struct cdpr_mode {
    double frequency_hz;        /**< Hz, natural frequency |lambda| / (2 pi) */
    double damped_frequency_hz; /**< Hz, Im(lambda) / (2 pi); 0 for an overdamped or rigid-body mode */
    double damping_ratio;       /**< -Re(lambda) / |lambda| (NAN for a rigid-body mode) */
    double shape[CDPR_MODES_MAX_DOF]; /**< x, y, z (m), rx, ry, rz (rad) of the platform origin, damper angle (rad) */
    double energy[CDPR_MODES_MAX_DOF]; /**< share of the mode's kinetic energy in each coordinate (sums to 1) */
    double q_re[CDPR_MODES_MAX_DOF];   /**< the complex mode in the matrices' coordinates (CoM displacement, rotation */
    double q_im[CDPR_MODES_MAX_DOF];   /**< vector, damper), largest entry 1: q(t) = Re(q e^{lambda t}) */
    double lambda_re, lambda_im;       /**< its eigenvalue lambda (1/s) */
    int dominant;               /**< the coordinate with the largest energy share (0..6) */
    int rigid_body;             /**< 1 when |lambda| is zero to working precision (no restoring force) */
    int overdamped;             /**< 1 for a pair of real eigenvalues (reported with their geometric mean) */
} cdpr_mode;

/** The linearisation at one pose. Matrices are n_dof x n_dof, row-major, in the coordinates above. */
typedef struct cdpr_linearisation {
    cdpr_pose pose;             /**< the equilibrium pose of the platform origin */
    double relative_residual;   /**< net wrench there over the weight (equilibrium check) */
    int n_dof;                  /**< 6, or 7 with the damper */
    double K[CDPR_MODES_MAX_DOF * CDPR_MODES_MAX_DOF]; /**< stiffness, N/m, N, N*m/rad */
    double C[CDPR_MODES_MAX_DOF * CDPR_MODES_MAX_DOF]; /**< damping, N*s/m, N*s, N*m*s/rad */
    double M[CDPR_MODES_MAX_DOF * CDPR_MODES_MAX_DOF]; /**< mass, kg, kg*m^2 */
    double K_asymmetry;         /**< max |K_ij - K_ji| / max |K_ij| over the platform block */
    int n_modes;                /**< n_dof (complex pairs counted once) */
    cdpr_mode modes[CDPR_MODES_MAX_DOF]; /**< by ascending natural frequency */
    int stable;                 /**< 1 when every eigenvalue has a negative real part (rigid-body modes aside) */
} cdpr_linearisation;

/** Options of cdpr_linearise. */
typedef struct cdpr_linearise_def {
    int solve_equilibrium; /**< 1 (default) = first find the static equilibrium near pose; 0 = pose is one */
    int with_damper;       /**< 1 (default) = include the damper's degree of freedom when the model has one */
} cdpr_linearise_def;

/** Defaults: solve the equilibrium, include the damper. */
CDPR_API cdpr_linearise_def cdpr_default_linearise_def(void);

/** Linearises the plant about the static equilibrium for rest lengths (m, n entries) near pose and
 *  computes the modes. work: the plant's scratch. Returns CDPR_OK, CDPR_ERR_STATICS when no equilibrium
 *  is found (out->pose and residual still written), CDPR_ERR_NONFINITE when a value is not finite, or
 *  CDPR_ERR_SOLVER when the eigenvalue iteration fails. */
CDPR_API cdpr_status cdpr_linearise(const cdpr_model *model, cdpr_plant_work *work, const double *rest_lengths,
                                    cdpr_pose pose, const cdpr_linearise_def *def, cdpr_linearisation *out);

/** The index (into out->modes) of the mode whose energy is most in coordinate k (0..6), -1 if none. */
CDPR_API int cdpr_linearisation_mode_of(const cdpr_linearisation *lin, int k);

/** Name of coordinate k: "x", "y", "z", "roll", "pitch", "yaw", "damper". */
CDPR_API const char *cdpr_mode_coordinate_name(int k);

#ifdef __cplusplus
}
#endif
#endif

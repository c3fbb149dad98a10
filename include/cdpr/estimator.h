/* cdpr/estimator.h — estimation of the platform's position and orientation errors from the
 * force sensors and levels of the lower cables and the platform's attitude sensor (section III.C).
 *
 * Per sample:
 *  0. The input model (cdpr_estimator_estimate, what the simulation runs and a robot controller can):
 *     the displacement e_i of each lower cable's proximal anchor toward the platform is predicted from
 *     the measured tensions of every cable on its tower, eq. 7 superposed with the model's coupling
 *     rule, along the cable directions at the target pose (cdpr_estimator_predict_shifts); steps 1-4
 *     run; then (refine) the shifts are predicted again along the directions of the estimated pose and
 *     steps 1-4 run once more: dh/dl* ~ L/h turns a 0.3 um shift error into 0.3 mm of height.
 *  1. l*_i = l0_i + dl(f_i) + e_i for each lower cable: commanded rest length, static stretch that
 *     carries the measured tension (inverse of eq. 3-4, activation included), and the predicted
 *     displacement e_i of its proximal anchor toward the platform (tower deflection, eq. 7). l*_i is
 *     then the distance from the UNDEFORMED proximal anchor a_i to the distal anchor. With
 *     def.sag_correction, a sagging cable's l0 + dl is replaced by its catenary's chord (and its level's
 *     angle by the chord's). Over a swivel pulley l* is the whole run (winch -> pulley -> platform, what the
 *     winch pays out); the estimator takes the run's exit point and wrap at the target pose (at the first
 *     estimate in the refinement), subtracts the winch segment and the wrap from l*, and uses the free segment
 *     from that exit point in place of the point anchor in steps 2-3 (LSQ; docs/estimation.md, "Pulleys").
 *  2. The unsigned drop h of the distal anchors below the plane of the lower proximal anchors:
 *     - FRUSTUM: eq. 8-10 for exactly four lower cables (trapezoid heights h1, h2, then h);
 *     - LSQ: Gauss-Newton least squares on the n >= 3 lengths for the platform offset with the
 *       rotation held at zero (docs/estimation.md); exact when the rotation is zero.
 *  3. The sign from the levels: alpha = sum of rise angles (eq. 11), sigma(alpha) (eq. 13),
 *     dh = h sigma(alpha) (eq. 14-15). ez = W - dh, where W is the height of the lower proximal
 *     anchors above the target distal anchors (0 when the lower cables are coplanar at the target,
 *     the paper's configuration, so then ez = -dh).
 *  4. The height error dz_b of each upper cable's distal anchor from the measured rotation R:
 *     dz_b = (R b)_z - b_z (eq. 16-17).
 * CDPR_EST_KIND_CABLES (def.kind) replaces steps 2-3: l* of EVERY cable (step 1, the shifts of every
 * tower-mounted anchor predicted) and the rotation measured by the IMU fix the platform's position by
 * Gauss-Newton least squares, min_p sum_i (|a_i - R b_i - p| - l*_i)^2; ez is its z offset from the target.
 * The steep upper cables carry the height (dz/dl* ~ 1/0.6, not L/h ~ 1300), so errors of the towers'
 * compliance, the ropes' modulus or the lower anchors' height stay errors of the same size.
 * Sign conventions: ez = z_actual - z_target (m, negative when the platform hangs below its
 * target); dz_b > 0 when the anchor is above its target height.
 *
 * The target orientation is zero (the paper's assumption III.D). The estimator copies what it
 * needs from the model at init (anchors, cable laws, the towers' influence coefficients): the step
 * reads no model, allocates nothing and is a pure function of the estimator and the input (no memory
 * between samples; filter the outputs elsewhere).
 * Per-cable arrays of the input and output are indexed by MODEL cable index.
 */
#ifndef CDPR_ESTIMATOR_H
#define CDPR_ESTIMATOR_H

#include <stddef.h>

#include "cdpr/cable.h"
#include "cdpr/export.h"
#include "cdpr/math.h"
#include "cdpr/model.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most cables of a model the estimator accepts (per-cable arrays have this size). */
#define CDPR_EST_MAX_CABLES 32
/** Most lower cables used by the estimator. */
#define CDPR_EST_MAX_LOWER 16
/** Most upper cables for which dz_b is computed. */
#define CDPR_EST_MAX_UPPER 16

/** How h is computed from the lower lengths. */
typedef enum cdpr_est_method {
    CDPR_EST_AUTO = 0,    /**< FRUSTUM when there are four lower cables in a frustum layout, else LSQ */
    CDPR_EST_FRUSTUM = 1, /**< eq. 8-10; needs exactly four lower cables in a frustum layout */
    CDPR_EST_LSQ = 2      /**< Gauss-Newton least squares, n >= 3 lower cables */
} cdpr_est_method;

/** Which estimator runs (docs/estimation.md compares them over a Monte Carlo of model errors). */
typedef enum cdpr_est_kind {
    CDPR_EST_KIND_PAPER = 0,  /**< the paper's (III.C): the drop below the lower cables' plane from their lengths
                                   (eq. 8-10 or LSQ), its sign from the levels (eq. 11-15) */
    CDPR_EST_KIND_CABLES = 1  /**< the platform's position fitted to the lengths of EVERY cable (l* as in step 1,
                                   the shifts of every tower-mounted anchor predicted), its attitude taken from the
                                   IMU: the steep upper cables fix the height, with no L/h magnification */
} cdpr_est_kind;

/** Bits of cdpr_est_output.flags: which assumption or computation failed at this sample. */
enum cdpr_est_flag {
    CDPR_EST_FLAG_TILT = 1u << 0,         /**< measured |roll| or |pitch| above tilt_max */
    CDPR_EST_FLAG_NONCOPLANAR = 1u << 1,  /**< lower cables not in one horizontal plane at the target (|W_i| > coplanar_tol) */
    CDPR_EST_FLAG_CLAMPED = 1u << 2,      /**< a negative value under a square root was clamped to 0 */
    CDPR_EST_FLAG_INCONSISTENT = 1u << 3, /**< the clamped value exceeded inconsistency_max^2: lengths cannot close */
    CDPR_EST_FLAG_SLACK = 1u << 4,        /**< a measured lower tension <= 0 (its stretch taken as 0) */
    CDPR_EST_FLAG_NO_CONVERGENCE = 1u << 5, /**< LSQ stopped at max_iterations without meeting step_tol */
    CDPR_EST_FLAG_NONFINITE = 1u << 6,    /**< an input was NaN or infinite (outputs zeroed) */
    CDPR_EST_FLAG_NO_LEVELS = 1u << 7     /**< no rise angles given: sigma = 1 assumed (hanging below) */
};

/** The flags that clear cdpr_est_output.valid by default (CLAMPED and NO_LEVELS only inform:
 *  near the target, noise makes clamping the normal outcome, and h = 0 is then the right answer). */
#define CDPR_EST_INVALID_DEFAULT                                                                \
    (CDPR_EST_FLAG_TILT | CDPR_EST_FLAG_NONCOPLANAR | CDPR_EST_FLAG_INCONSISTENT | CDPR_EST_FLAG_SLACK | \
     CDPR_EST_FLAG_NO_CONVERGENCE | CDPR_EST_FLAG_NONFINITE)

/** What defines an estimator. */
typedef struct cdpr_estimator_def {
    const cdpr_model *model; /**< robot; read by cdpr_estimator_init only (not kept) */
    cdpr_est_kind kind;      /**< which estimator; default CDPR_EST_KIND_PAPER */
    int n_lower;             /**< lower cables used; 0 = every CDPR_ROLE_LOWER cable of the model, in index order */
    int lower[CDPR_EST_MAX_LOWER]; /**< their model cable indices when n_lower > 0 (FRUSTUM: any order) */
    int n_upper;             /**< upper cables for dz_b; 0 = every CDPR_ROLE_UPPER cable of the model */
    int upper[CDPR_EST_MAX_UPPER]; /**< their model cable indices when n_upper > 0 */
    int predict_shifts;      /**< 1 = predict the lower anchors' shift from the measured tensions (eq. 7, the
                                  model's towers and coupling rule); 0 = the paper's assumption that they do
                                  not move; default 1 (no effect on rigid towers) */
    int refine;              /**< 1 = predict the shifts again along the estimated pose and estimate once more
                                  (cdpr_estimator_estimate); default 1 */
    int sag_correction;      /**< 1 = a cable that sags in the model (sag: irvine) enters as its catenary: l* is the
                                  chord of a rope of rest length l0 carrying the measured tension with its chord at
                                  the target's rise angle (cdpr_catenary_chord_for_tension), and its level's
                                  reading, the end tangent, is turned by the chord's angle over it; 0 = the paper's
                                  straight cable (l0 + stretch, the level's angle as the chord's); default 0 */
    cdpr_est_method method;  /**< default CDPR_EST_AUTO */
    double sign_k;           /**< 1/rad, k of eq. 13; default 1e4: on the paper robot sigma = 0.90 at a 1 mm drop
                                  (alpha = 2.9e-4 rad), 0.9997 at 3 mm; 4 levels of 0.01 deg noise give alpha noise 3.5e-4 rad */
    double sign_c;           /**< rad, c of eq. 13; default 0 */
    double tilt_max;         /**< rad, largest measured |roll|, |pitch| for a valid estimate; default 0.5 deg */
    double coplanar_tol;     /**< m, largest |W_i| (lower proximal height above target distal anchor); default 0.01 */
    double inconsistency_max; /**< m, largest sqrt(-x) of a clamped x = h^2 before INCONSISTENT; default 0.05 */
    int max_iterations;      /**< LSQ Gauss-Newton iterations; default 30 */
    double step_tol;         /**< m, LSQ convergence: step norm below this; default 1e-12 */
    unsigned invalid_mask;   /**< flags that clear `valid`; default CDPR_EST_INVALID_DEFAULT */
} cdpr_estimator_def;

/** One sample's measurements and commands. Arrays have model->n_cables entries, indexed by model
 *  cable; the paper's kind reads only the lower cables' entries, CDPR_EST_KIND_CABLES every entry. */
typedef struct cdpr_est_input {
    const double *tension;      /**< N, measured tensions (load cells) */
    const double *rest_length;  /**< m, commanded rest lengths l0 */
    const double *rise;         /**< rad, measured rise angles (levels); NULL = none (sigma = 1) */
    const double *anchor_shift; /**< m, predicted displacement of each lower proximal anchor toward the
                                     platform (tower deflection; cdpr_estimator_predict_shifts); NULL = 0 */
    double rpy[3];              /**< rad, measured roll, pitch, yaw (gyroscope / IMU) */
    cdpr_vec3 target;           /**< m, target position of the platform origin, world frame */
    const cdpr_vec3 *chord_at;  /**< m, the platform origin at which the cables' geometry is taken: the chord
                                     directions of def.sag_correction and the exit points (and wraps) of the pulleys;
                                     NULL = target (cdpr_estimator_estimate's refinement passes its first estimate) */
} cdpr_est_input;

/** One sample's estimate. */
typedef struct cdpr_est_output {
    double ez;       /**< m, estimated vertical error z_actual - z_target (negative = below target) */
    double h;        /**< m, unsigned drop below the lower proximal plane from the lengths (eq. 10 or LSQ), >= 0 */
    double h1, h2;   /**< m, FRUSTUM: trapezoid heights of eq. 8 and eq. 9 (0 for LSQ) */
    double alpha;    /**< rad, sum of the lower cables' rise angles (eq. 11) */
    double sigma;    /**< smoothed sign sigma(alpha) of eq. 13, in (-1, 1) */
    double dh;       /**< m, h sigma(alpha) (eq. 15): drop below the lower proximal plane, signed */
    cdpr_vec3 offset; /**< m, estimated platform offset actual - target; x, y only from LSQ (else 0), z = ez */
    int offset_xy_valid; /**< 1 when offset.x/y were estimated (LSQ) */
    double ez_level; /**< m, vertical error from the levels alone: mean of W_i - l*_i sin(alpha_i) (0 without levels) */
    double tilt;     /**< rad, max(|roll|, |pitch|) measured */
    double lstar[CDPR_EST_MAX_CABLES]; /**< m, l* per model cable (lower cables; others 0); over a pulley the free
                                            segment's length, l* minus the winch segment and the wrap */
    double dz_b[CDPR_EST_MAX_CABLES];  /**< m, eq. 17 per model cable (upper cables; others 0) */
    double residual_rms; /**< m, LSQ rms of |v_i - p| - l*_i at the solution (0 for FRUSTUM) */
    int iterations;      /**< LSQ Gauss-Newton iterations taken */
    cdpr_est_method method; /**< the method used (FRUSTUM or LSQ) */
    unsigned flags;      /**< cdpr_est_flag bits */
    int valid;           /**< 1 when no flag of the def's invalid_mask is set */
} cdpr_est_output;

/** The estimator: geometry copied from the model at init. Fixed size; treat as opaque. */
typedef struct cdpr_estimator {
    cdpr_estimator_def def;   /**< the definition (model pointer cleared after init) */
    int n_cables;             /**< cables of the model */
    int n_lower;              /**< lower cables used */
    int lower[CDPR_EST_MAX_LOWER];          /**< their model indices */
    cdpr_vec3 a[CDPR_EST_MAX_LOWER];        /**< m, undeformed proximal anchors (world) */
    cdpr_vec3 b[CDPR_EST_MAX_LOWER];        /**< m, distal anchors (platform frame) */
    cdpr_cable_law law[CDPR_EST_MAX_LOWER]; /**< cable laws */
    cdpr_tower_coupling coupling;           /**< the model's rule for tower bending as cable elongation */
    cdpr_vec3 a_all[CDPR_EST_MAX_CABLES];   /**< m, proximal anchors of every cable (world) */
    cdpr_vec3 b_all[CDPR_EST_MAX_CABLES];   /**< m, distal anchors of every cable (platform frame) */
    int tw_n[CDPR_EST_MAX_LOWER];           /**< cables on each lower cable's tower (0: rigid or fixed anchor) */
    int tw_self[CDPR_EST_MAX_LOWER];        /**< the lower cable's position in that list */
    int tw_cable[CDPR_EST_MAX_LOWER][CDPR_MAX_CABLES_PER_TOWER]; /**< their model indices */
    double tw_C[CDPR_EST_MAX_LOWER][CDPR_MAX_CABLES_PER_TOWER];  /**< m/N, influence of each on the lower anchor */
    int n_upper;                            /**< upper cables */
    int upper[CDPR_EST_MAX_UPPER];          /**< their model indices */
    cdpr_vec3 bu[CDPR_EST_MAX_UPPER];       /**< m, their distal anchors (platform frame) */
    cdpr_est_method method;   /**< FRUSTUM or LSQ after AUTO was resolved */
    int order[4];             /**< FRUSTUM: positions in lower[] of cables 1..4 of eq. 8-10 (cyclic) */
    double fd, fa, fc, fb;    /**< FRUSTUM: d, a, c, b of eq. 8-10 (m) */
    double w_spread;          /**< m, spread of a_z - b_z over the lower cables (0: exact mirror symmetry) */
    /* CDPR_EST_KIND_CABLES: every cable of the model */
    cdpr_cable_law law_all[CDPR_EST_MAX_CABLES];  /**< cable laws of every cable */
    double weight_all[CDPR_EST_MAX_CABLES];       /**< N/m, weight per length of every cable used by sag_correction
                                                       (the model's, for sag: irvine; 0 otherwise) */
    int all_tw_n[CDPR_EST_MAX_CABLES];            /**< cables on each cable's tower (0: rigid or fixed anchor) */
    int all_tw_self[CDPR_EST_MAX_CABLES];         /**< the cable's position in that list */
    int all_tw_cable[CDPR_EST_MAX_CABLES][CDPR_MAX_CABLES_PER_TOWER]; /**< their model indices */
    double all_tw_C[CDPR_EST_MAX_CABLES][CDPR_MAX_CABLES_PER_TOWER];  /**< m/N, influence of each on the anchor */
    /* swivel pulleys (docs/estimation.md, "Pulleys"): a pulley cable's straight segment ends at its exit point */
    int n_pulleys;                                /**< cables of the model that run over a swivel pulley */
    int n_lower_pulleys;                          /**< of them, lower cables used */
    cdpr_cable cable_all[CDPR_EST_MAX_CABLES];    /**< the model's cables (the pulley's radius, axis and winch, for
                                                       cdpr_pulley_geometry; read only for cables with has_pulley) */
} cdpr_estimator;

/** Defaults: AUTO, eq. 13 k = 1e4 /rad and c = 0, tilt_max 0.5 deg, coplanar_tol 1 cm,
 *  inconsistency_max 5 cm, 30 iterations, shifts predicted and refined, all lower/upper cables. */
CDPR_API cdpr_estimator_def cdpr_default_estimator_def(void);

/** Builds the estimator from def and its model; CDPR_ERR_INPUT (message in err) when the def or
 *  the geometry is unusable (fewer than 3 lower cables, FRUSTUM on a non-frustum layout, ...). */
CDPR_API cdpr_status cdpr_estimator_init(cdpr_estimator *est, const cdpr_estimator_def *def, char *err,
                                         size_t err_size);

/** Estimates one sample from in (the shifts given); pure (est is not modified) and allocation-free. */
CDPR_API void cdpr_estimator_step(const cdpr_estimator *est, const cdpr_est_input *in, cdpr_est_output *out);

/** One sample's measurements and commands: what a robot controller has. */
typedef struct cdpr_est_measurement {
    const double *tension;     /**< N, measured tension of every cable (load cells; n_cables entries) */
    const double *rest_length; /**< m, commanded rest length of every cable */
    const double *rise;        /**< rad, measured rise angles (levels); NULL = none (sigma = 1) */
    double rpy[3];             /**< rad, measured roll, pitch, yaw (gyroscope / IMU) */
    cdpr_vec3 target;          /**< m, target position of the platform origin (world) */
    double target_rpy[3];      /**< rad, target attitude (sets the cable directions of the shift prediction) */
} cdpr_est_measurement;

/** The displacement (m) of each lower cable's proximal anchor toward the platform that the towers'
 *  bending gives when the cables pull with the measured tensions (N, every cable) along their
 *  directions at pose: eq. 7 superposed over the cables of each tower, with the model's coupling rule
 *  (the code the plant runs). shift has n_cables entries; for CDPR_EST_KIND_PAPER non-lower entries are 0,
 *  for CDPR_EST_KIND_CABLES every tower-mounted cable's entry is filled. Allocation-free. */
CDPR_API void cdpr_estimator_predict_shifts(const cdpr_estimator *est, cdpr_vec3 position, const double rpy[3],
                                            const double *tension, double *shift);

/** The estimator as the simulation runs it (the header's step 0): shifts predicted at the target (when
 *  def.predict_shifts), estimated, and (def.refine, when the first estimate is valid) predicted again
 *  at the estimated height and estimated once more. shift (n_cables entries, may be NULL) receives the
 *  shifts of the final estimate. Allocation-free. */
CDPR_API void cdpr_estimator_estimate(const cdpr_estimator *est, const cdpr_est_measurement *in, cdpr_est_output *out,
                                      double *shift);

/** Sensitivity of ez to the measured lower tensions at the operating point in: central finite
 *  differences of step df (N; <= 0 means 1 N) through cdpr_estimator_step. Writes d(ez)/d(f_i) (m/N)
 *  per model cable into dez_df (may be NULL; n_cables entries) and returns their root sum of
 *  squares (m/N; times the load-cell sigma it gives the ez noise sigma; x1000 for mm/N). */
CDPR_API double cdpr_estimator_sensitivity(const cdpr_estimator *est, const cdpr_est_input *in, double df,
                                           double *dez_df);

/** Eq. 8-10: the height h (m) of the frustum whose lateral edges are l[0..3] = l*_1..l*_4 (m, cyclic
 *  order), d/a the proximal/distal distances 1-4 (= 2-3), c/b the proximal/distal distances between
 *  the lines 1-4 and 2-3. Writes the trapezoid heights (eq. 8, 9) to h1, h2 (may be NULL) and ORs
 *  CDPR_EST_FLAG_CLAMPED / _INCONSISTENT (with limit inconsistency_max, m) into *flags (may be NULL). */
CDPR_API double cdpr_frustum_height(const double l[4], double d, double a, double c, double b,
                                    double inconsistency_max, double *h1, double *h2, unsigned *flags);

/** Eq. 13: sigma(alpha) = 2 / (1 + exp(-k (alpha - c))) - 1, alpha and c in rad, k in 1/rad. */
CDPR_API double cdpr_smooth_sign(double alpha, double k, double c);

/** Eq. 16-17: the height error (m) (R b)_z - b_z of a distal anchor b (m, platform frame) under the
 *  rotation of the Tait-Bryan angles rpy (rad). */
CDPR_API double cdpr_distal_height_error(const double rpy[3], cdpr_vec3 b);

/** The deformed lower segment length l* = l0 + dl(f) + shift (m): rest length l0 (m), static stretch
 *  carrying tension f (N) by the cable law (eq. 3-4 inverted; 0 when f <= 0), anchor shift (m). */
CDPR_API double cdpr_lower_segment_length(const cdpr_cable_law *law, double l0, double f, double shift);

#ifdef __cplusplus
}
#endif
#endif

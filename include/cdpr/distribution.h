/* cdpr/distribution.h — tension distribution and wrench feasibility at a pose (rigid towers).
 *
 * Conventions (docs/analyses.md):
 *   W = J^T, the 6 x n structure matrix of cdpr/kinematics.h: column i = [u_i ; (R b_i) x u_i],
 *   u_i the unit vector from the platform (distal) anchor to the proximal anchor, moments about the
 *   platform origin in world axes. A wrench w = (force N, moment N*m about the platform origin, world)
 *   acts on the platform; equilibrium is W f + w = 0 with f_min_i <= f_i <= f_max_i.
 *   The platform's weight is the wrench cdpr_gravity_wrench(): (m g, (R c) x m g).
 *
 * Methods (n cables, rank r of W):
 *   CLOSED_FORM            f = f_m + W^+ (-w - W f_m), f_m = (f_min + f_max)/2 (Pott 2009); fails when
 *                          a tension leaves its bounds.
 *   IMPROVED_CLOSED_FORM   the same, repeatedly fixing the worst violating cable at its violated bound
 *                          and solving for the others (Pott 2013), until feasible or fewer than r remain.
 *   MIN_NORM               the exact minimum of |f|_2 over W f + w = 0, f_min <= f <= f_max (a strictly
 *                          convex QP, solved through its 6-dimensional dual by a semismooth Newton
 *                          method; proven infeasible by a Farkas certificate when no f exists).
 *   CLOSEST                the same QP for min |f - f_ref|_2 (f_ref: def.reference; the simulation's
 *                          pre-tension rule with upper bounds honoured).
 *   BARYCENTRE             the centroid of the polygon of feasible distributions when n - r = 2
 *                          (e.g. n = 8, r = 6): f = f_p + N a, the polygon in a clipped exactly.
 * Feasibility (does ANY distribution exist) is decided by the QP whatever the method: see
 * cdpr_td_result.exists. W^+ is the pseudo-inverse: the rank-deficient poses of symmetric robots (no
 * yaw lever at the centre of a radial layout) are handled, and a wrench with a component outside the
 * range of W is reported as not feasible.
 *
 * Capacity margin (Guay, Cardou, Gouttefarde, Ferland): the signed distance from the required wrench
 * (a point or a box of half-widths around it) to the boundary of the available wrench zonotope
 * {W f : f_min <= f <= f_max}, by the hyperplane-shifting method over the facets of the zonotope in the
 * range of W. Moments are divided by a length rho (def.moment_scale) so both parts are in N. Positive:
 * every required wrench is available with that much to spare; negative: it is not.
 */
#ifndef CDPR_DISTRIBUTION_H
#define CDPR_DISTRIBUTION_H

#include <stddef.h>

#include "cdpr/export.h"
#include "cdpr/kinematics.h"
#include "cdpr/model.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most cables the distribution handles. */
#define CDPR_TD_MAX_CABLES 64

/** Tension distribution methods (see the header comment). */
typedef enum cdpr_td_method {
    CDPR_TD_CLOSED_FORM = 0,
    CDPR_TD_IMPROVED_CLOSED_FORM = 1,
    CDPR_TD_MIN_NORM = 2,
    CDPR_TD_CLOSEST = 3,
    CDPR_TD_BARYCENTRE = 4
} cdpr_td_method;

/** Name of a method ("closed-form", "improved-closed-form", "min-norm", "closest", "barycentre"). */
CDPR_API const char *cdpr_td_method_name(cdpr_td_method m);
/** Parses a method name; 0, or -1 when unknown. */
CDPR_API int cdpr_td_method_from_name(const char *name, cdpr_td_method *out);

/** What defines a distribution problem on a model. Arrays are copied at create time. */
typedef struct cdpr_distribution_def {
    cdpr_td_method method;   /**< default IMPROVED_CLOSED_FORM */
    const double *f_min;     /**< N, per-cable lower bounds; NULL = each cable's force_min */
    const double *f_max;     /**< N, per-cable upper bounds; NULL = each cable's force_max (0 there = no bound) */
    const double *reference; /**< N, f_ref of CLOSEST (n entries); NULL = all zero */
    double moment_scale;     /**< m, rho of the capacity margin; 0 = the largest distance of a distal anchor
                                  from the centre of mass (0.47 m on the paper robot), 1 m if that is 0 */
    double wrench_box[6];    /**< half-widths of the required wrench box around the nominal wrench (N, N*m);
                                  all 0 = the nominal wrench alone */
} cdpr_distribution_def;

/** Defaults: improved closed form, the cables' own bounds, rho from the platform, no wrench box. */
CDPR_API cdpr_distribution_def cdpr_default_distribution_def(void);

/** A distribution solver for one model: bounds and scratch memory (fixed size; one per thread). */
typedef struct cdpr_distribution cdpr_distribution;

/** Builds a solver. CDPR_ERR_INPUT (message "what: why" in err) when the def does not fit the model:
 *  more than CDPR_TD_MAX_CABLES cables, a bound that is negative or below the lower one, CLOSED_FORM,
 *  IMPROVED_CLOSED_FORM or BARYCENTRE with an unbounded cable. */
CDPR_API cdpr_status cdpr_distribution_create(const cdpr_model *model, const cdpr_distribution_def *def,
                                              cdpr_distribution **out, char *err, size_t err_size);
/** Frees it (NULL is fine). */
CDPR_API void cdpr_distribution_destroy(cdpr_distribution *d);
/** Cable i's bounds (N); f_max is +inf for an unbounded cable. */
CDPR_API void cdpr_distribution_bounds(const cdpr_distribution *d, int i, double *f_min, double *f_max);
/** The moment scale rho (m) in use. */
CDPR_API double cdpr_distribution_moment_scale(const cdpr_distribution *d);

/** The outcome of one solve. */
typedef enum cdpr_td_status {
    CDPR_TD_OK = 0,            /**< the method found a distribution within the bounds */
    CDPR_TD_METHOD_FAILED = 1, /**< the method left the bounds, but a distribution exists (exists = 1) */
    CDPR_TD_INFEASIBLE = 2,    /**< no distribution exists (proven by a certificate, or the wrench is out of
                                    the range of W) */
    CDPR_TD_UNDECIDED = 3,     /**< the QP stopped at its iteration limit without a decision (not expected) */
    CDPR_TD_NOT_APPLICABLE = 4 /**< BARYCENTRE on a pose whose redundancy n - rank is not 2 */
} cdpr_td_status;

/** Results of cdpr_distribution_solve. */
typedef struct cdpr_td_result {
    cdpr_td_status status;  /**< see cdpr_td_status */
    int exists;             /**< 1 when some distribution within the bounds exists (QP), 0 when not */
    int rank;               /**< rank of W at the pose */
    double residual;        /**< N (and N*m), max |W f + w| of the tensions returned */
    double min_margin;      /**< N, min over cables of min(f_i - f_min_i, f_max_i - f_i); negative when a
                                 bound is violated */
    int limiting_cable;     /**< 0-based cable with the smallest margin (feasible), or the cable that blocks
                                 the equilibrium (infeasible: at a bound in the certificate); -1 if none */
    int limiting_bound;     /**< -1: its lower bound (it would have to push or go slack), +1: its upper bound */
    double capacity_margin; /**< N, see the header comment (NAN when not computed) */
    int iterations;         /**< iterations of the method (QP: Newton steps; with sag, of its last solve) */
    int sag_iterations;     /**< solves on the linearised pulls of sagging cables (cdpr_distribution_solve; 0
                                 when no cable sags) */
    int sag_settled;        /**< 1 when no cable sags, or when the tensions hold the wrench through the
                                 catenaries' own pulls (to 1e-12 of it plus the platform's weight) and the next
                                 step would be below 1e-10 of the tensions; 0: the tensions are the last
                                 linearisation's, not settled (residual then tells how far off they are) */
} cdpr_td_result;

/** The platform's weight as a wrench on it at pose: (m g, (R c) x m g). */
CDPR_API void cdpr_gravity_wrench(const cdpr_model *model, cdpr_pose pose, double w[6]);

/** Solves the distribution at pose for the total wrench w (weight included by the caller), writes the
 *  tensions (n entries; for INFEASIBLE the QP's closest attempt, clamped to the bounds) and the result.
 *  want_margin = 1 also computes the capacity margin. Allocates nothing.
 *  Sagging cables (sag irvine, rigid towers) pull along their catenaries' end tangents, which turn with the
 *  tension (cdpr_pull_matrix): from the straight cables' distribution, the method is solved again on the pulls
 *  linearised at the last tensions, W(T') T' ~ (W - G) T + G T' (the structure matrix G, the wrench
 *  w + (W - G) T), until the wrench is held through the catenaries themselves; every method, its bounds and the
 *  feasibility, the rank, the limiting cable and the capacity margin are then those of the linearised pulls at
 *  the solution, residual that of the catenaries' pulls (sag_settled says whether it settled). */
CDPR_API void cdpr_distribution_solve(cdpr_distribution *d, cdpr_pose pose, const double w[6], int want_margin,
                                      double *tension, cdpr_td_result *res);

/** The same for a structure matrix given directly (W: 6*n column-major as cdpr_structure_matrix writes). */
CDPR_API void cdpr_distribution_solve_matrix(cdpr_distribution *d, const double *W, const double w[6],
                                             int want_margin, double *tension, cdpr_td_result *res);

/** The capacity margin alone for W (6*n column-major) and the nominal wrench w. Also writes the rank. */
CDPR_API double cdpr_capacity_margin(cdpr_distribution *d, const double *W, const double w[6], int *rank);

#ifdef __cplusplus
}
#endif
#endif

/* cdpr/kinematics.h — cable vectors (eq. 1) and the structure matrix J^T (eq. 2).
 *
 *   l_i = a_i - R b_i - r                                             (eq. 1)
 *   J^T column i = [ u_i ; (R b_i) x u_i ],  u_i = l_i / |l_i|         (eq. 2)
 * r is the platform origin, R its rotation, a_i the undeformed proximal anchor, b_i the distal
 * anchor in the platform frame. Moments in J^T are taken about the platform origin, in world axes.
 * A cable of tension f_i pulls the platform with the wrench f_i * (column i of J^T).
 *
 * A cable whose proximal anchor is a swivel pulley (cdpr_pulley_def) runs winch -> pulley entry -> wrap -> exit
 * (tangent) point -> distal anchor; its l_i is the free segment from the distal anchor to the exit point, and its
 * length the whole run (what stretches and what the winch pays out). J^T keeps the form above with u_i along the
 * free segment, which is minus the gradient of the whole run's length in the pose (docs/model.md, "Pulleys").
 */
#ifndef CDPR_KINEMATICS_H
#define CDPR_KINEMATICS_H

#include "cdpr/catenary.h"
#include "cdpr/export.h"
#include "cdpr/math.h"
#include "cdpr/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A platform pose: origin position (m, world) and Tait-Bryan angles (rad). */
typedef struct cdpr_pose {
    cdpr_vec3 p;   /**< m, platform origin in the world frame */
    double rpy[3]; /**< rad, roll, pitch, yaw */
} cdpr_pose;

/** Eq. 1 for one cable: l = a - R b - r, from the distal anchor b (platform frame) of a platform at
 *  position r with rotation R to the proximal anchor a (world). */
static inline cdpr_vec3 cdpr_cable_vector(cdpr_vec3 a, cdpr_vec3 b, cdpr_mat3 R, cdpr_vec3 r)
{
    return cdpr_v3_sub(cdpr_v3_sub(a, cdpr_m3_mul_v(R, b)), r);
}

/** The rope of a cable over its swivel pulley (docs/model.md, "Pulleys"): all lengths in m, world frame. */
typedef struct cdpr_pulley_run {
    cdpr_vec3 centre;     /**< m, the pulley's centre: r from the swivel axis, toward the distal anchor */
    cdpr_vec3 exit;       /**< m, tangent point where the rope leaves the pulley toward the platform */
    cdpr_vec3 unit;       /**< u: unit vector from the distal anchor to the exit point (the free segment) */
    cdpr_vec3 normal;     /**< n: unit normal of the pulley's plane, axis x radial direction */
    cdpr_vec3 winch_dir;  /**< unit vector from the entry point toward the winch */
    double wrap;          /**< rad, the angle the rope wraps on the pulley, from the entry to the exit point */
    double free_length;   /**< m, exit point -> distal anchor */
    double winch_length;  /**< m, winch -> entry point */
    double length;        /**< m, the whole run: winch_length + radius * wrap + free_length */
    double kappa;         /**< 1, r (1 + cos phi) / rho: how far the exit point swings with the distal anchor (normal to
                               the pulley's plane, per unit of the anchor's motion along n) */
} cdpr_pulley_run;

/** The run of a pulley cable (model cable c with has_pulley) with the pulley's entry point at `entry` and the
 *  distal anchor at `distal` (both m, world). Not finite when the distal anchor lies on the swivel axis or inside the
 *  pulley's circle. The one copy of the pulley's kinematics: kinematics, plant and statics call it. */
CDPR_API cdpr_pulley_run cdpr_pulley_geometry(const cdpr_cable *c, cdpr_vec3 entry, cdpr_vec3 distal);

/** The swivel angle (rad, in (-pi, pi]) of a pulley cable's plane about its axis, from the model's reference direction
 *  (cdpr_cable.swivel_ref), for the entry point and the distal anchor (m, world). */
CDPR_API double cdpr_pulley_swivel(const cdpr_cable *c, cdpr_vec3 entry, cdpr_vec3 distal);

/** Per N of tension, the force of a pulley cable's rope on its tower at the pulley (the resultant of the free and
 *  the winch segments, both pulling away from the pulley): winch_dir - unit. */
static inline cdpr_vec3 cdpr_pulley_pull(const cdpr_pulley_run *run) { return cdpr_v3_sub(run->winch_dir, run->unit); }

/** A cable over its swivel pulley whose free segment hangs as a catenary (docs/model.md, "Sagging cables over
 *  pulleys"; the swivel axis vertical, up or down): the rope leaving the rim at the exit angle phi (rad, measured
 *  about the centre in the pulley's plane as in cdpr_pulley_geometry, so that the wrap is pi - phi). All m, world. */
typedef struct cdpr_pulley_chord {
    cdpr_vec3 exit;        /**< m, the point E of the rim at phi */
    cdpr_vec3 chord;       /**< m, E minus the distal anchor: the catenary's chord */
    cdpr_vec3 horizontal;  /**< unit horizontal direction of the chord, from the distal anchor toward E (the catenary's x);
                                the radial direction toward the axis when the chord is vertical */
    cdpr_vec3 winch_dir;   /**< unit vector from the entry point toward the winch */
    double span, rise;     /**< m, the chord's horizontal length (>= 0) and its rise (E above the distal anchor) */
    double length;         /**< m, |chord| */
    double fixed_length;   /**< m, the rope between the winch and E: winch segment + r (pi - phi) */
    double fixed_height;   /**< m^2, int z da along that rope (a its arc length): its weight's lever */
    double exit_z;         /**< m, E's height */
    double side;           /**< +1 when the chord's horizontal direction is toward the swivel axis (the usual), else -1 */
    double up;             /**< +1 for an axis along +z, -1 along -z */
} cdpr_pulley_chord;

/** The chord of a sagging pulley cable (model cable c with has_pulley and a vertical swivel axis) with the pulley's
 *  entry point at `entry` and the distal anchor at `distal` (m, world), for the exit angle phi (rad). */
CDPR_API cdpr_pulley_chord cdpr_pulley_chord_at(const cdpr_cable *c, cdpr_vec3 entry, cdpr_vec3 distal, double phi);

/** The exit angle (rad) at which the catenary's upper end, pulled with (H, VB) (N: its horizontal tension and the
 *  vertical part of its pull at E, up positive), leaves the rim tangentially: sin phi = side H / T_B,
 *  cos phi = up VB / T_B (the tangency condition; its fixed point in phi is the exit point). */
static inline double cdpr_pulley_tangent_angle(const cdpr_pulley_chord *ch, double H, double VB)
{
    return atan2(ch->side * H, ch->up * VB);
}

/** The rest length (m) of the rope between the winch and E (the winch segment and the wrap) at the exit strain
 *  `strain` under the tension TB (N) at E: its strain falls with its weight, T(z) = TB - w (z_E - z) on the
 *  frictionless path, at strain / TB per N, so the rest length is fixed_length / (1 + strain) plus
 *  w (strain / TB) (z_E fixed_length - fixed_height) / (1 + strain)^2 (first order in w / ES). */
static inline double cdpr_pulley_fixed_rest(const cdpr_pulley_chord *ch, double w, double strain, double TB)
{
    double k = TB > 0.0 ? strain / TB : 0.0, d = 1.0 + strain;
    return ch->fixed_length / d + w * k * (ch->exit_z * ch->fixed_length - ch->fixed_height) / (d * d);
}

/** The strain (1) of a hanging rope at its upper end E: T_B dl / (T_mean l0c), the catenary's sharing of its stretch
 *  dl in proportion to the local tension, for weight w (N/m), rest length l0c (m) and state x. The winch segment and
 *  the wrap carry T_B at this strain, so their rest length is fixed_length / (1 + strain). */
CDPR_API double cdpr_pulley_exit_strain(double w, double l0c, const cdpr_catenary_solution *x);

/** A sagging pulley cable c at rest, its distal anchor at `distal` and the pulley's entry point at `entry` (m, world),
 *  whose whole run of rest length l0 (m) carries the tension T (N) at the platform (a load cell's reading): the exit
 *  chord where its catenary leaves the rim tangentially, iterated from the straight rope's exit point with the chord
 *  for the tension (cdpr_catenary_chord_for_tension) at each, the winch segment and wrap at the linear law's strain
 *  T_B / ES (cdpr_pulley_fixed_rest). Fills chord (its span and rise are the exit chord's, not the catenary's chord
 *  for T), the catenary's rest length l0c (m), its chord length C (m) for T and the rise angle phi (rad) of its end
 *  tangent at the platform (each may be NULL). Returns 0, or -1 when it does not settle. */
CDPR_API int cdpr_pulley_sag_chord_for_tension(const cdpr_cable *c, cdpr_vec3 entry, cdpr_vec3 distal, double l0,
                                               double T, cdpr_pulley_chord *chord, double *l0c, double *C, double *phi);

/** A sagging pulley cable i at pose carrying the tension T (N) at the platform end, rigid towers: the whole run's
 *  rest length (the winch's pay-out; NAN when no rest length gives T), and (each may be NULL) the catenary there
 *  (rest length l0c of the free segment, exit chord, solution), as cdpr_sag_cable_pull. The exit angle is iterated
 *  to tangency with the catenary's rest length for T (cdpr_catenary_rest_length) at each exit point. */
CDPR_API double cdpr_pulley_sag_rest_length(const cdpr_model *model, cdpr_pose pose, int i, double T, double *l0c,
                                            cdpr_pulley_chord *chord, cdpr_catenary_solution *sol, double dHV[2]);

/** Cable vectors l_i (eq. 1) and lengths at a pose; l and length have n_cables entries (either may be NULL). For a
 *  point anchor length = |l_i|; for a pulley l_i is the free segment (distal anchor -> exit point) and length the
 *  whole run (winch -> platform). */
CDPR_API void cdpr_cable_vectors(const cdpr_model *model, cdpr_pose pose, cdpr_vec3 *l, double *length);

/** J^T (eq. 2) at a pose, stored column by column: JT[6*i + k], k = 0..2 force, 3..5 moment about the
 *  platform origin (world axes). JT has 6*n_cables entries. For a pulley u_i is along the free segment. */
CDPR_API void cdpr_structure_matrix(const cdpr_model *model, cdpr_pose pose, double *JT);

/** Sagging cable i (sag irvine) at pose carrying the tension T (N) at the platform end, with rigid towers: its rest
 *  length (cdpr_catenary_rest_length over the chord from the distal to the proximal anchor; NAN when no rest length
 *  gives T), and (each may be NULL) the catenary solution there, the unit direction of its pull on the platform
 *  (the end tangent (H e_h + V e_z) / T, e_h the chord's horizontal direction) and dpull = d(T tangent) / dT along
 *  the rest length (N/N; zero when there is no rest length). The one copy of a sagging cable's pull at a tension:
 *  the distributions, the rest lengths and the command line call it. */
CDPR_API double cdpr_sag_cable_pull(const cdpr_model *model, cdpr_pose pose, int i, double T, cdpr_catenary_solution *sol,
                                    cdpr_vec3 *tangent, cdpr_vec3 *dpull);

/** The structure matrix of cables carrying the tensions T (N) at pose with rigid towers: W as cdpr_structure_matrix
 *  writes it, with a sagging cable's column its pull's direction (cdpr_sag_cable_pull's tangent, which turns with
 *  T), and (G may be NULL) G, the same columns of d(pull_i) / dT_i: the linearised pulls W(T') T' ~ (W - G) T + G T'.
 *  A straight cable's two columns are its cdpr_structure_matrix column. Returns 0, or -1 when a sagging cable has
 *  no rest length for its T (W and G are then partly written). */
CDPR_API int cdpr_pull_matrix(const cdpr_model *model, cdpr_pose pose, const double *T, double *W, double *G);

/** The right-hand side of the linearised pulls at T: b = w + (W - G) T (6 entries), so that G T' = b holds the
 *  wrench w (the platform's load, N and N*m) when W(T') T' + w = 0 to first order (cdpr_pull_matrix's W, G). */
CDPR_API void cdpr_pull_linearised_wrench(int n, const double *W, const double *G, const double *T, const double w[6],
                                          double b[6]);

/** One damped step of the sagging cables' fixed point from T toward Tn: Tt = T + frac (Tn - T), frac halved from
 *  alpha (at most 30 times) until every tension is > 0 and cdpr_pull_matrix succeeds at Tt (W and G then hold
 *  its matrices). Returns the number of halvings, 30 when none kept every rope hanging (W, G, Tt then stale). */
CDPR_API int cdpr_pull_damped_step(const cdpr_model *model, cdpr_pose pose, const double *T, const double *Tn,
                                   double alpha, double *Tt, double *W, double *G);

#ifdef __cplusplus
}
#endif
#endif

/* cdpr/catenary.h — a cable with weight: Irvine's elastic catenary, with the cable law of cdpr/cable.h.
 *
 * The cable hangs in the vertical plane of its chord. Plane coordinates: x horizontal from the distal
 * (platform) end A toward the proximal (tower) end B, z up. Inputs: the span l >= 0 (horizontal distance
 * A -> B), the rise h (height of B above A, any sign), the rest length l0 and the weight per rest length
 * w = density * area * g (N/m). Unknowns:
 *   H      N    horizontal tension, the same all along the span (no horizontal load on the rope)
 *   V      N    vertical part of the pull of the cable on A, up positive; at B the cable pulls the tower
 *               with -(H, V + w l0): V_B - V_A = w l0, the rope's weight
 *   dl     m    stretch: stretched arc length minus l0
 * With s the rest-length coordinate from A, T(s) = sqrt(H^2 + (V + w s)^2) and the mean tension
 * Tm = (1/l0) int T ds, the rope's law (eq. 3 x eq. 4, cdpr/cable.h) ties the stretch to the mean
 * tension, Tm = f(dl, dl_rate), and the stretch is shared along the rope in proportion to the local
 * tension (strain T(s) dl / (l0 Tm); for the linear law that is T(s) / EA, Irvine's). The end B then lies at
 *   l = dl H / Tm + (H / w) (asinh(V_B / H) - asinh(V / H))
 *   h = dl (V + w l0 / 2) / Tm + (T_B - T_A) / w
 * and the three equations (x, z, law) are solved by Newton for (H, V, dl). Every expression is evaluated
 * in a form without cancellation, so that w -> 0 gives the straight cable of cdpr/cable.h to rounding.
 * docs/model.md derives it. Nothing here allocates.
 */
#ifndef CDPR_CATENARY_H
#define CDPR_CATENARY_H

#include "cdpr/cable.h"
#include "cdpr/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One state of a hanging cable (the unknowns above) and the stretch rate used in its law. */
typedef struct cdpr_catenary_solution {
    double H;            /**< N, horizontal tension (>= 0) */
    double V;            /**< N, vertical pull on the distal end A, up positive */
    double stretch;      /**< m, stretched arc length minus rest length */
    double stretch_rate; /**< m/s, its rate (the Voigt term of eq. 4) */
} cdpr_catenary_solution;

/** What one linearisation of the three equations gives at a state. */
typedef struct cdpr_catenary_lin {
    double r[3];         /**< residuals: x (m), z (m), law (N) */
    double step[3];      /**< the Newton step -J^-1 r on (H, V, stretch) */
    double S[3][3];      /**< sensitivity d(H, V, stretch) / d(span, rise, l0) of the solution, -J^-1 dr/dp */
    double dxdf[3];      /**< d(H, V, stretch) / d(law force): the response to a change of the law's value (N) */
    double stretch_rate; /**< m/s, the stretch rate used: the state's, or with rates S[2] . rates (cdpr_catenary_solve) */
    double tension_a;    /**< N, tension at the distal end, sqrt(H^2 + V^2) */
    double tension_b;    /**< N, tension at the proximal end, sqrt(H^2 + (V + w l0)^2) */
    double mean_tension; /**< N, Tm */
    int singular;        /**< 1 when the Newton matrix is singular (step and S are then zero) */
} cdpr_catenary_lin;

/** Warm start of one cable: its last solution, the parameters it was for and its sensitivity. */
typedef struct cdpr_catenary_memory {
    cdpr_catenary_solution x; /**< the last solution */
    double p[3];              /**< span, rise, l0 it solved */
    double S[3][3];           /**< its sensitivity (cdpr_catenary_lin.S) */
    double dxdf[3];           /**< its response to the law's value (cdpr_catenary_lin.dxdf) */
    int valid;                /**< 0 = nothing remembered: start cold */
} cdpr_catenary_memory;

/** Weight per rest length (N/m) of a rope of density (kg/m^3), cross-section area (m^2), under gravity g (m/s^2). */
static inline double cdpr_catenary_weight(double density, double area, double g) { return density * area * g; }

/** The stretch rate (m/s) a solve starts from, for rates = d(span, rise, l0)/dt (NULL = at rest): the
 *  remembered sensitivity's d(stretch)/dp . rates (row 2 of mem's S), or without memory the straight chord's
 *  dC/dt - dl0/dt. (The solve's own rate is that of its linearisation's sensitivity: cdpr_catenary_solve.) */
CDPR_API double cdpr_catenary_stretch_rate(double span, double rise, const double rates[3],
                                           const cdpr_catenary_memory *mem);

/** Linearises the three equations at state x (its stretch_rate used as given) for a cable of law, weight per
 *  length w (N/m), rest length l0 (m), span (m) and rise (m). */
CDPR_API void cdpr_catenary_linearize(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                                      const cdpr_catenary_solution *x, cdpr_catenary_lin *out);

/** A starting state without memory: the straight cable's tension where the chord exceeds l0, else the
 *  parabolic sag of a rope of length l0 (Irvine's initial value). */
CDPR_API cdpr_catenary_solution cdpr_catenary_guess(const cdpr_cable_law *law, double w, double l0, double span,
                                                    double rise);

/** The starting state from memory for new parameters p = (span, rise, l0) and their rates (NULL = at rest):
 *  the last solution moved to first order along its sensitivity, with the stretch rate those rates give and
 *  the change of the Voigt force that makes; a cold guess (at the rate 0) when the memory is empty. */
CDPR_API cdpr_catenary_solution cdpr_catenary_predict(const cdpr_cable_law *law, double w, const double p[3],
                                                      const double rates[3], const cdpr_catenary_memory *mem);

/** Applies a Newton step to x, shortened so that H stays positive and the stretch moves by at most a few
 *  activation widths; returns 1 when the step was below the convergence tolerance: 1e-6 of tension_scale
 *  (N) on H and V, 1e-6 of |stretch| + tension_scale l0 / ES on the stretch (+ 1e-15 m). Newton converging quadratically, x is then within ~1e-12 of the tensions
 *  of the solution (measured: the next step would be 2.5e-12 of them after a step of 1.5e-6). */
CDPR_API int cdpr_catenary_apply(const cdpr_cable_law *law, double l0, cdpr_catenary_solution *x,
                                 const double step[3], double tension_scale);

/** 1 when step, from x, is below cdpr_catenary_apply's convergence tolerance (the test apply makes, alone). */
CDPR_API int cdpr_catenary_step_converged(const cdpr_cable_law *law, double l0, const cdpr_catenary_solution *x,
                                          const double step[3], double tension_scale);

/** Solves one cable (no tower) for span, rise, l0 with rates = d(span, rise, l0)/dt (NULL = at rest), from
 *  mem (updated; NULL = cold). With rates, the Voigt term's stretch rate is d(stretch)/dp . rates from each
 *  linearisation's own sensitivity S (the straight cable's dC/dt - dl0/dt as w -> 0), the law's value moved
 *  with it before the step; so the solution depends on the start only through S taken before the accepted
 *  step (docs/model.md, sagging cables). Fills out and lin (either may be NULL; lin is the last linearisation, before
 *  the last step). Returns the Newton iterations, or -1 when it does not converge (out is then the
 *  zero-force state). */
CDPR_API int cdpr_catenary_solve(const cdpr_cable_law *law, double w, double l0, double span, double rise,
                                 const double rates[3], cdpr_catenary_memory *mem, cdpr_catenary_solution *out,
                                 cdpr_catenary_lin *lin);

/** The rest length (m) at which the cable, at rest over span and rise (m), pulls its distal end A with the
 *  tension T (N): Newton on l0 with the catenary's sensitivity d(H, V) / d l0, from the straight cable's rest
 *  length for T. out (may be NULL) receives the solution there (its stretch is the rope's stretch, so
 *  l0 + stretch is its hanging arc length), dHV (may be NULL) d(H, V) / d l0 there (N/m). Returns the rest
 *  length, or NAN when no rest length gives T (a rope that pulls less than its own weight asks for, or a solve
 *  failing). */
CDPR_API double cdpr_catenary_rest_length(const cdpr_cable_law *law, double w, double span, double rise, double T,
                                          cdpr_catenary_solution *out, double dHV[2]);

/** The chord (m) of a rope of rest length l0 at rest pulled at its distal end A with (H, V) (N): the span and
 *  rise of its proximal end B from A, the equations above evaluated with the stretch that carries the mean
 *  tension (eq. 3-4 inverted, activation included). */
CDPR_API void cdpr_catenary_chord(const cdpr_cable_law *law, double w, double l0, double H, double V, double *span,
                                  double *rise);

/** The chord length C (m) of a rope of rest length l0 at rest whose distal end carries the tension T (N) and whose
 *  chord rises at theta (rad, from A toward B), and the rise angle phi (rad) of its end tangent at A: the rope
 *  seen by a load cell and a level at the platform. Secant iterations on phi from the straight cable's pull
 *  with half the rope's weight at each end. Returns 0, or -1 when the iterations do not settle (C and phi are
 *  then the straight cable's: l0 plus the stretch for T, and theta). */
CDPR_API int cdpr_catenary_chord_for_tension(const cdpr_cable_law *law, double w, double l0, double T, double theta,
                                             double *C, double *phi);

/** The point of the rope at rest-length coordinate s in [0, l0] from the distal end, in the plane
 *  coordinates above (x horizontal toward B, z up, from A), for the state x. */
CDPR_API void cdpr_catenary_point(double w, double l0, const cdpr_catenary_solution *x, double s, double *px,
                                  double *pz);

/** The sag (m) of the rope in state x over its chord (span, rise): the largest vertical distance of the rope below
 *  the chord, at the point whose tangent is parallel to the chord (rest-length coordinate s = (H rise / span - V) / w,
 *  within [0, l0]; w L^2 / 8 H at mid-span for a shallow level rope). 0 for a vertical chord or a weightless rope. */
CDPR_API double cdpr_catenary_sag(double w, double l0, const cdpr_catenary_solution *x, double span, double rise);

#ifdef __cplusplus
}
#endif
#endif

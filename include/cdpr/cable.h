/* cdpr/cable.h — the cable law of the paper: tension-only activation (eq. 3) applied to a
 * Voigt viscoelastic rod (eq. 4), kept non-negative as a whole.
 *
 *   stretch     dl  = L - l0 - e         (m; L geometric length, l0 rest length, e tower elongation)
 *   Voigt       f_v = k dl + c dl_rate,  k = E S / l0, c = eta S / l0  (eq. 4)
 *   activation  s   = 1 / (1 + exp(a - b dl))                          (eq. 3)
 *   positive    P(f_v) = eps ln(1 + exp(f_v / eps)),  eps = k / b      (smooth max(0, f_v))
 *   tension     f   = s P(f_v)
 * a is dimensionless, b in 1/m. f > 0 always, and df/d(dl) > 0 at any rate; where the cable is taut
 * (s = 1 and f_v > 36.8 eps, both to double precision) f = f_v exactly, eq. 3 x eq. 4. docs/model.md
 * derives it. Pure functions; nothing allocates.
 */
#ifndef CDPR_CABLE_H
#define CDPR_CABLE_H

#include "cdpr/export.h"
#include "cdpr/math.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Constants of one cable's law. */
typedef struct cdpr_cable_law {
    double ES;     /**< N, axial stiffness E*S; Dyneema 130 GPa x 1.13e-4 m^2 = 1.47e7 */
    double etaS;   /**< N*s, eta*S; viscous coefficient of eq. 4 */
    double act_a;  /**< 1, activation offset a of eq. 3; typical 5 */
    double act_b;  /**< 1/m, activation slope b of eq. 3; typical 1e5 */
} cdpr_cable_law;

/** Below this value of a - b dl, 1 - activation (eq. 3) is under double precision (exp(-36.8) < 2^-53):
 *  the cable is fully active and the law is exactly the linear Voigt rod of eq. 4. */
#define CDPR_ACTIVATION_SATURATED (-36.8)

/** 1 when the cable is fully active at stretch dl (m): eq. 3's activation is 1 to double precision. */
static inline int cdpr_cable_fully_active(const cdpr_cable_law *law, double dl)
{
    return law->act_a - law->act_b * dl < CDPR_ACTIVATION_SATURATED;
}

/** The linear Voigt rod of eq. 4 for rest length l0 (m): stiffness k = E S / l0 (N/m) and damping
 *  c = eta S / l0 (N*s/m), so that f_v = k dl + c dl_rate. Every evaluation of the law uses these. */
static inline void cdpr_cable_voigt_coefficients(const cdpr_cable_law *law, double l0, double *k, double *c)
{
    double inv_l0 = 1.0 / l0;
    *k = law->ES * inv_l0;
    *c = law->etaS * inv_l0;
}

/** 1 when the law is exactly the linear Voigt rod f = f_v at stretch dl (m) with Voigt force f_v (N) of a
 *  cable of stiffness k = E S / l0 (N/m): the activation is 1 (cdpr_cable_fully_active) and the smooth
 *  positive part is the identity (f_v / eps > 36.8, eps = k / b), both to double precision. */
static inline int cdpr_cable_taut(const cdpr_cable_law *law, double k, double dl, double fv)
{
    return cdpr_cable_fully_active(law, dl) && fv * law->act_b > -CDPR_ACTIVATION_SATURATED * k;
}

/** Activation of eq. 3: 1 / (1 + exp(a - b dl)), evaluated without overflow. */
CDPR_API double cdpr_activation(double a, double b, double dl);

/** Tension (N) of a cable of rest length l0 (m) at stretch dl (m) and stretch rate dl_rate (m/s): always
 *  positive (it underflows to 0 far into slack), non-decreasing in dl. */
CDPR_API double cdpr_cable_force(const cdpr_cable_law *law, double l0, double dl, double dl_rate);

/** d(tension)/d(dl) at (dl, dl_rate), N/m; the chain rule through eq. 3, eq. 4 and the positive part;
 *  never negative. */
CDPR_API double cdpr_cable_force_slope(const cdpr_cable_law *law, double l0, double dl, double dl_rate);

/** Tension and its slope d(tension)/d(dl) in one evaluation (one exponential); returns the tension. */
CDPR_API double cdpr_cable_force_and_slope(const cdpr_cable_law *law, double l0, double dl, double dl_rate, double *slope);

/** The static stretch (m) at which the cable carries tension f (N) with dl_rate = 0: the inverse
 *  of the law, activation included, by bracketed Newton (the law is strictly increasing in dl, so the
 *  answer is unique). f must be positive. */
CDPR_API double cdpr_cable_stretch_for_force(const cdpr_cable_law *law, double l0, double f);

/** The rest length l0 (m) for which a cable of geometric length L (m), with no tower elongation,
 *  carries tension f > 0 (N) at rest. */
CDPR_API double cdpr_cable_rest_length_for_force(const cdpr_cable_law *law, double L, double f);

/** Diameter (m) of a round cable of cross-section area (m^2): sqrt(4 area / pi). */
CDPR_API double cdpr_cable_diameter(double area);

/** Total drag force (N) of a wind of velocity wind_velocity (m/s) on a straight cable whose end-to-end
 *  vector is cable_vector (m), of diameter (m) and drag coefficient cd (typical 1.2), in air of density
 *  rho (kg/m^3), by the cross-flow principle: only the velocity component normal to the cable,
 *  v_n = v - (v.e) e, acts, with 1/2 rho cd diameter |v_n| v_n per metre, times the length. Pass the
 *  wind velocity relative to the cable to include its motion. Zero for a zero-length cable. */
CDPR_API cdpr_vec3 cdpr_cable_drag(double rho, double cd, double diameter, cdpr_vec3 wind_velocity,
                                   cdpr_vec3 cable_vector);

#ifdef __cplusplus
}
#endif
#endif

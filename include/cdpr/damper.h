/* cdpr/damper.h — the torsional dynamic damper of paper section III.F: eq. 18's steady-state
 * response, Den Hartog's optimal tuning, and the damper's moment for time-domain simulation.
 *
 * Eq. 18 (b is an optional viscous damping of the platform itself, zero in the paper):
 *     J   phi''   + b phi' + b_d (phi' - phi_d') + c phi + c_d (phi - phi_d) = M0 e^{i omega t}
 *     J_d phi_d'' + b_d (phi_d' - phi') + c_d (phi_d - phi)                  = 0
 * phi: platform rotation about the vertical axis (rad), phi_d: the damper's (rad); J, J_d in kg m^2,
 * c, c_d in N m/rad, b, b_d in N m s/rad, M0 in N m, omega in rad/s.
 *
 * Den Hartog's tuning (a damped absorber on an undamped primary of natural frequency
 * omega_p = sqrt(c / J)), with mu = J_d / J:
 *     frequency ratio f = omega_d / omega_p = 1 / (1 + mu),   omega_d = sqrt(c_d / J_d)
 *     damping ratio   zeta = b_d / (2 J_d omega_p) = sqrt(3 mu / (8 (1 + mu)^3))
 * so c_d = J_d (f omega_p)^2 and b_d = 2 zeta J_d omega_p. NOTE the convention: Den Hartog's
 * zeta = b_d / c_c with the critical damping c_c = 2 J_d omega_p referred to the PRIMARY's
 * frequency. Referred to the damper's own frequency the same optimum reads
 * zeta_d = b_d / (2 J_d omega_d) = zeta / f = sqrt(3 mu / (8 (1 + mu))). Mixing the two (zeta of the
 * first form with 2 J_d omega_d) under-damps by the factor f.
 * Pure functions; nothing allocates.
 */
#ifndef CDPR_DAMPER_H
#define CDPR_DAMPER_H

#include "cdpr/export.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A complex number (amplitude and phase of a harmonic response: x(t) = Re(z e^{i omega t})). */
typedef struct cdpr_complex {
    double re, im; /**< real and imaginary parts */
} cdpr_complex;

/** The two-degree-of-freedom torsional system of eq. 18. */
typedef struct cdpr_torsion_system {
    double J;   /**< kg m^2, platform yaw inertia; paper 28 */
    double b;   /**< N m s/rad, platform's own yaw damping (not in eq. 18: 0) */
    double c;   /**< N m/rad, platform yaw stiffness (from the cables) */
    double J_d; /**< kg m^2, damper inertia; paper 4 */
    double b_d; /**< N m s/rad, damper viscous constant; paper 0.6171 */
    double c_d; /**< N m/rad, damper torsion spring; paper 3.0728 */
} cdpr_torsion_system;

/** Den Hartog's optimal damper for a primary of inertia J and natural frequency omega_p. */
typedef struct cdpr_den_hartog {
    double mass_ratio;    /**< mu = J_d / J */
    double freq_ratio;    /**< f = 1 / (1 + mu) = omega_d / omega_p */
    double damping_ratio; /**< zeta = b_d / (2 J_d omega_p) = sqrt(3 mu / (8 (1 + mu)^3)) */
    double omega_d;       /**< rad/s, damper natural frequency f omega_p */
    double c_d;           /**< N m/rad, stiffness J_d omega_d^2 */
    double b_d;           /**< N m s/rad, damping 2 zeta J_d omega_p */
    double peak;          /**< |phi| c / M0 at the two fixed points: sqrt(1 + 2 / mu) */
} cdpr_den_hartog;

/** Complex amplitudes of phi (rad) and phi_d (rad) in the steady state of eq. 18 under the moment
 *  M0 e^{i omega t} (N m, rad/s), by solving the 2x2 complex system; either output may be NULL.
 *  CDPR_ERR_RANGE when the system is singular at omega (an undamped resonance). */
CDPR_API cdpr_status cdpr_damper_steady_response(const cdpr_torsion_system *s, double M0, double omega,
                                                 cdpr_complex *phi, cdpr_complex *phi_d);

/** Den Hartog's optimum for a damper of inertia J_d (kg m^2) on a platform of yaw inertia J (kg m^2)
 *  and yaw natural frequency omega_p (rad/s). */
CDPR_API cdpr_den_hartog cdpr_den_hartog_tuning(double J, double J_d, double omega_p);

/** The platform yaw frequency omega_p (rad/s) for which a damper spring c_d (N m/rad) of inertia J_d
 *  on a platform of inertia J is Den Hartog-tuned: sqrt(c_d / J_d) (1 + J_d / J). */
CDPR_API double cdpr_den_hartog_platform_frequency(double J, double J_d, double c_d);

/** Den Hartog's damping ratio b_d / (2 J_d omega_p) of a damper (J_d in kg m^2, b_d in N m s/rad)
 *  on a primary of frequency omega_p (rad/s). */
CDPR_API double cdpr_damper_damping_ratio(double J_d, double b_d, double omega_p);

/** Linearised yaw natural frequency sqrt(k / J) (rad/s) from a yaw stiffness k (N m/rad) and
 *  inertia J (kg m^2); 0 when k <= 0 (no restoring moment). */
CDPR_API double cdpr_yaw_natural_frequency(double k, double J);

/** Moment (N m, about the common axis) the damper exerts on the platform (eq. 18):
 *  c_d (phi_d - phi) + b_d (phi_d' - phi'); the damper feels its negative, so
 *  J_d phi_d'' = -cdpr_damper_moment(...). Angles in rad, rates in rad/s. */
CDPR_API double cdpr_damper_moment(double c_d, double b_d, double phi, double phi_rate, double phi_d,
                                   double phi_d_rate);

#ifdef __cplusplus
}
#endif
#endif

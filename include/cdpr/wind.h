/* cdpr/wind.h — wind pulsations on the platform (paper section III.E) and wind drag on cables.
 *
 * Model (docs/wind-and-damping.md has the derivation):
 *  - The wind blows horizontally along d = (cos dir, sin dir, 0) (the direction the air moves TOWARD,
 *    measured from +x toward +y). Its speed at the platform is U + u(t): U the mean speed, u(t) the
 *    longitudinal gust, a zero-mean stationary random signal.
 *  - u(t) has a one-sided power spectral density S_u(f) (m^2/s^2/Hz, variance = integral over f > 0)
 *    cut off at f_c: white (the paper's "white noise", flat up to f_c), Davenport or Kaimal.
 *    Physical intensity: sigma_u = I_u U is the standard deviation of the UNtruncated spectrum.
 *  - Force on the platform, along d (N): quadratic quasi-steady drag F = 1/2 rho C_d A |U+u| (U+u),
 *    or its linearisation F = 1/2 rho C_d A U^2 + rho C_d A U u. Alternatively (force_psd > 0) the
 *    pulsation F - F_mean is itself white with the one-sided PSD force_psd (N^2/Hz) up to f_c.
 *  - Moment about the platform reference point (N m): the force acts at a centre of pressure set
 *    pressure_height above the reference point and eccentricity to the RIGHT of it when looking
 *    downwind, r = h z + e (d x z), so M = r x (F d) = h F (z x d) + e F z: the yaw moment is
 *    M_z = e F (one channel, fully coherent with the force), the roll/pitch part is h F.
 *    Both offsets are taken in the world frame (the moment arm does not turn with the platform).
 *  - Synthesis: at create time u(t) is built as a sum of cosines at the harmonics k df of a period
 *    T >= duration with uniformly random phases (seeded cdpr_rng) and amplitudes set by the spectrum's
 *    energy in each frequency bin (the spectral representation method); it is tabulated with its
 *    exact time derivative on a grid of step 1/(CDPR_WIND_GRID_PER_CUTOFF f_c) by one FFT, and
 *    evaluated at any t by cubic Hermite interpolation (C1). Evaluation is stateless: the wind seen at
 *    time t depends only on the definition and t, never on the output rate, the integrator's steps or
 *    the order of queries. The signal repeats with the period T (cdpr_wind_period).
 *  - Long records in constant memory: when a span longer than duration asks for more than
 *    CDPR_WIND_STREAM_POINTS table points (span x 20 f_c: 819 s at 2 Hz) and more than duration's own
 *    record, the record is streamed instead (a simulation's run longer than wind.duration): independent
 *    segments of that many points (period P, from sub-streams of the seed), each faded in and out over
 *    half a period, u = cos(theta) a_j + sin(theta) a_j+1, theta from 0 to pi/2 with zero slope at the
 *    ends; the variance is that of one record at every instant, the signal is C1 and never repeats.
 *    Segments are synthesised when first needed into WIND_SLOTS = 3 tables (1.5 MB whatever the span).
 *    The values depend only on the definition and t, as for one table.
 * Ownership: cdpr_wind_create allocates the table; cdpr_wind_destroy frees it. Evaluation never
 * allocates. A one-table wind is only read, so it may be shared by several threads; a streamed one
 * writes its segment tables when evaluated and belongs to one thread.
 */
#ifndef CDPR_WIND_H
#define CDPR_WIND_H

#include <stddef.h>
#include <stdint.h>

#include "cdpr/export.h"
#include "cdpr/math.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Table points per period of the cut-off frequency (the table's Nyquist frequency is 10 f_c). */
#define CDPR_WIND_GRID_PER_CUTOFF 20
/** Largest table size (points) of a record of wind.duration; a definition needing more is rejected. */
#define CDPR_WIND_MAX_GRID (1L << 21)
/** Largest single table (points, 512 KB): a record that must cover a longer span is streamed (cdpr_wind.h). */
#define CDPR_WIND_STREAM_POINTS (1L << 15)
/** Default integral length (m) of the Davenport spectrum (his 1200 m). */
#define CDPR_WIND_DAVENPORT_LENGTH 1200.0
/** Default integral length parameter L_u (m) of the Kaimal spectrum (IEC 61400-1: 8.1 x 42 m). */
#define CDPR_WIND_KAIMAL_LENGTH 340.2

/** Shape of the gust spectrum S_u(f) below the cut-off (zero above it). */
typedef enum cdpr_wind_spectrum {
    /** Flat: S_u = sigma_u^2 / f_c for 0 < f <= f_c (the paper's band-limited white noise). */
    CDPR_WIND_WHITE = 0,
    /** Davenport: f S_u / sigma_u^2 = (2/3) x^2 / (1 + x^2)^(4/3), x = L f / U. */
    CDPR_WIND_DAVENPORT = 1,
    /** Kaimal (IEC 61400-1 form): f S_u / sigma_u^2 = 4 n / (1 + 6 n)^(5/3), n = L f / U. */
    CDPR_WIND_KAIMAL = 2
} cdpr_wind_spectrum;

/** Everything that defines the wind; start from cdpr_wind_default_def(). */
typedef struct cdpr_wind_def {
    int enabled;                 /**< 0 = no wind: force, moment and velocity are zero */
    uint64_t seed;               /**< seed of the gust's random phases; same seed, same wind; typical 1 */
    cdpr_wind_spectrum spectrum; /**< gust spectrum shape; default white (the paper) */
    double mean_speed;           /**< m/s, mean wind speed U at the platform; typical 5 */
    double direction;            /**< rad, horizontal direction the wind blows toward, from +x toward +y; 0 */
    double turbulence_intensity; /**< 1, I_u = sigma_u / U; typical 0.15 */
    double drag_area;            /**< m^2, platform area A projected normal to the wind; typical 1.0 */
    double drag_coefficient;     /**< 1, platform drag coefficient C_d; typical 1.2 (bluff body) */
    double air_density;          /**< kg/m^3, rho; 1.225 (sea level, 15 C) */
    double force_psd;            /**< N^2/Hz, one-sided PSD of a white force pulsation; 0 = physical model */
    double cutoff_hz;            /**< Hz, band limit f_c of the gust; typical 2 */
    double length_scale;         /**< m, integral length of Davenport/Kaimal; 0 = the spectrum's default */
    double duration;             /**< s, shortest period of the synthesised record; typical 600 */
    double span;                 /**< s, time the record must cover without repeating when longer than duration
                                      (a simulation sets its run's length); 0 = duration */
    double eccentricity;         /**< m, e: centre of pressure to the right of the reference, M_z = e F; 0.1 */
    double pressure_height;      /**< m, h: centre of pressure above the reference; roll/pitch moment h F; 0 */
    int linearized;              /**< 1 = F = F_mean + rho C_d A U u; 0 = quadratic drag (default) */
    double cable_drag_coefficient; /**< 1, drag coefficient of the cables for wind drag on them (beyond the
                                        paper; half of each cable's drag acts on the platform); 0 = none (default) */
} cdpr_wind_def;

/** The wind: an immutable table built by cdpr_wind_create. */
typedef struct cdpr_wind cdpr_wind;

/** Defaults: disabled, white gust to 2 Hz, U = 5 m/s along +x, I_u = 0.15, A = 1 m^2, C_d = 1.2. */
CDPR_API cdpr_wind_def cdpr_wind_default_def(void);

/** Checks def; returns 0 when valid, else CDPR_ERR_INPUT and writes "field: problem" into err. */
CDPR_API cdpr_status cdpr_wind_validate(const cdpr_wind_def *def, char *err, size_t err_size);

/** Validates def and synthesises the wind (allocated; the caller owns it, free with cdpr_wind_destroy).
 *  A disabled definition gives a valid object that evaluates to zero. On failure *out is NULL. */
CDPR_API cdpr_status cdpr_wind_create(const cdpr_wind_def *def, cdpr_wind **out, char *err, size_t err_size);

/** Frees a wind (NULL is fine). */
CDPR_API void cdpr_wind_destroy(cdpr_wind *w);

/** The definition the wind was built from. */
CDPR_API const cdpr_wind_def *cdpr_wind_get_def(const cdpr_wind *w);

/** Force (N, world frame) on the platform and moment (N m, world frame, about the platform reference
 *  point) at time t (s); either pointer may be NULL. Allocation-free, stateless. */
CDPR_API void cdpr_wind_eval(const cdpr_wind *w, double t, cdpr_vec3 *force, cdpr_vec3 *moment);

/** Total wind velocity (m/s, world frame) at the platform at time t (s): (U + u(t)) d. In the
 *  force-PSD mode u = (F - F_mean) / (rho C_d A U), or 0 when rho C_d A U = 0. */
CDPR_API cdpr_vec3 cdpr_wind_velocity(const cdpr_wind *w, double t);

/** The gust signal at time t (s): u (m/s) in the physical mode, F - F_mean (N) in the force-PSD mode. */
CDPR_API double cdpr_wind_gust(const cdpr_wind *w, double t);

/** Period (s) after which the wind repeats (>= duration; a power of two times the table step), or HUGE_VAL
 *  for a streamed record, which never repeats. */
CDPR_API double cdpr_wind_period(const cdpr_wind *w);

/** Table step (s) of the synthesised record: 1 / (CDPR_WIND_GRID_PER_CUTOFF f_c). */
CDPR_API double cdpr_wind_grid_step(const cdpr_wind *w);

/** Variance of the synthesised gust signal (m^2/s^2 or N^2): the spectrum's integral over (0, f_c]. */
CDPR_API double cdpr_wind_gust_variance(const cdpr_wind *w);

/** Analytic one-sided PSD (m^2/s^2/Hz) of the gust velocity u of def at f (Hz), zero above f_c;
 *  in the force-PSD mode force_psd / (rho C_d A U)^2 (0 if that is undefined). */
CDPR_API double cdpr_wind_velocity_psd(const cdpr_wind_def *def, double f);

/** Analytic one-sided PSD (N^2/Hz) of the linearised force pulsation of def at f (Hz): force_psd, or
 *  (rho C_d A U)^2 S_u(f); zero above f_c. */
CDPR_API double cdpr_wind_force_psd(const cdpr_wind_def *def, double f);

#ifdef __cplusplus
}
#endif
#endif

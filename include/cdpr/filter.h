/* cdpr/filter.h — digital Butterworth low-pass filters and the paper's two-channel filter block
 * (section III.E: "two channels with transfer functions as low-pass filters ... the output of the
 * filtering block is the sum of these weighted signals").
 *
 * A low-pass of order n (1..8) and cut-off f_c at the sample rate f_s is the analog Butterworth
 * prototype H(s) = prod_k 1 / (s^2/W^2 + 2 sin(theta_k) s/W + 1) [x 1 / (s/W + 1) for odd n],
 * theta_k = (2k+1) pi / (2n), discretised by the bilinear transform s = 2 f_s (1 - z^-1)/(1 + z^-1)
 * with the cut-off pre-warped, W = 2 f_s tan(pi f_c / f_s), so that |H(e^{j 2 pi f_c / f_s})| = 1/sqrt(2)
 * exactly. It runs as cascaded second-order sections (one first-order section for odd n) in
 * transposed direct form II. Every section has unit DC gain.
 *
 * The block: y = w_1 LP_1(x) + w_2 LP_2(x), each channel with its own order and cut-off; its DC gain
 * is w_1 + w_2. All state is fixed-size inside the structs: init, reset and step never allocate, and
 * the structs may be copied freely. Frequencies in Hz, phases in radians.
 */
#ifndef CDPR_FILTER_H
#define CDPR_FILTER_H

#include <stddef.h>

#include "cdpr/export.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Highest order of a low-pass filter. */
#define CDPR_LOWPASS_MAX_ORDER 8

/** One second-order section y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x with its state. */
typedef struct cdpr_biquad {
    double b0, b1, b2; /**< numerator coefficients */
    double a1, a2;     /**< denominator coefficients (a0 = 1) */
    double s1, s2;     /**< transposed direct form II state */
} cdpr_biquad;

/** A digital Butterworth low-pass filter: coefficients and state, fixed size. */
typedef struct cdpr_lowpass {
    int order;          /**< 1..CDPR_LOWPASS_MAX_ORDER */
    double cutoff_hz;   /**< Hz, -3 dB frequency f_c */
    double sample_rate; /**< Hz, f_s */
    int n_sections;     /**< (order + 1) / 2 */
    cdpr_biquad sec[(CDPR_LOWPASS_MAX_ORDER + 1) / 2]; /**< the cascade, the first-order one last */
} cdpr_lowpass;

/** A complex frequency response value. */
typedef struct cdpr_freq_response {
    double re, im; /**< H as a complex number */
    double mag;    /**< |H| */
    double phase;  /**< rad; unwrapped (continuous from 0 at DC) for a single low-pass, in (-pi, pi] for a block */
} cdpr_freq_response;

/** Designs the filter (order 1..8, 0 < cutoff_hz < sample_rate / 2) and resets it to 0; returns
 *  CDPR_ERR_INPUT (lp untouched) for out-of-range arguments. */
CDPR_API cdpr_status cdpr_lowpass_init(cdpr_lowpass *lp, int order, double cutoff_hz, double sample_rate);
/** Sets the state so that a constant input x0 gives the constant output x0 from the next step on. */
CDPR_API void cdpr_lowpass_reset(cdpr_lowpass *lp, double x0);
/** Filters one sample x and returns the output. */
CDPR_API double cdpr_lowpass_step(cdpr_lowpass *lp, double x);
/** The digital filter's response H(e^{j 2 pi f / f_s}) at f (Hz, 0 <= f < f_s / 2) from its coefficients. */
CDPR_API cdpr_freq_response cdpr_lowpass_response(const cdpr_lowpass *lp, double f_hz);
/** The continuous Butterworth prototype's response H(j 2 pi f) of order n and cut-off f_c (Hz) at f (Hz):
 *  |H| = 1 / sqrt(1 + (f / f_c)^(2n)), phase unwrapped. */
CDPR_API cdpr_freq_response cdpr_butterworth_analog_response(int order, double cutoff_hz, double f_hz);

/** One channel of the block. */
typedef struct cdpr_filter_channel_def {
    int order;        /**< 1..8; default 2 (channel 0), 4 (channel 1) */
    double cutoff_hz; /**< Hz; default 0.5 (channel 0), 2 (channel 1) */
} cdpr_filter_channel_def;

/** Definition of the two-channel block; start from cdpr_filter_default_def(). */
typedef struct cdpr_filter_def {
    int enabled;                   /**< 0 = the block passes its input through unchanged */
    cdpr_filter_channel_def ch[2]; /**< the two low-pass channels */
    double weight[2];              /**< 1, channel weights; default 0.5 and 0.5 (unit DC gain) */
} cdpr_filter_def;

/** The two-channel block: definition, sample rate and the two channels' state. */
typedef struct cdpr_filter {
    cdpr_filter_def def; /**< as given to init */
    double sample_rate;  /**< Hz */
    cdpr_lowpass lp[2];  /**< channel filters */
} cdpr_filter;

/** Defaults: disabled; channel 0 order 2 at 0.5 Hz, channel 1 order 4 at 2 Hz, weights 0.5 / 0.5. */
CDPR_API cdpr_filter_def cdpr_filter_default_def(void);
/** Checks def against a sample rate (Hz); CDPR_ERR_INPUT with "field: problem" in err when invalid. */
CDPR_API cdpr_status cdpr_filter_validate(const cdpr_filter_def *def, double sample_rate, char *err, size_t err_size);
/** Validates def, designs both channels at sample_rate (Hz) and resets them to 0. */
CDPR_API cdpr_status cdpr_filter_init(cdpr_filter *f, const cdpr_filter_def *def, double sample_rate, char *err,
                                      size_t err_size);
/** Resets both channels to the steady state of the constant input x0 (output (w_1 + w_2) x0). */
CDPR_API void cdpr_filter_reset(cdpr_filter *f, double x0);
/** Filters one sample x: w_1 LP_1(x) + w_2 LP_2(x), or x when disabled. */
CDPR_API double cdpr_filter_step(cdpr_filter *f, double x);
/** The block's digital response at f (Hz): w_1 H_1 + w_2 H_2 (1 when disabled); phase in (-pi, pi]. */
CDPR_API cdpr_freq_response cdpr_filter_response(const cdpr_filter *f, double f_hz);
/** The block's continuous-prototype response at f (Hz): w_1 H_1(j 2 pi f) + w_2 H_2(j 2 pi f). */
CDPR_API cdpr_freq_response cdpr_filter_analog_response(const cdpr_filter_def *def, double f_hz);

#ifdef __cplusplus
}
#endif
#endif

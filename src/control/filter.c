/* filter.c — Butterworth low-pass filters by the pre-warped bilinear transform, as cascaded
 * sections, and the two-channel weighted filter block of paper section III.E. */
#include "cdpr/filter.h"
#include "core/issues.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define FILTER_PI CDPR_PI

/* ---- design ---- */

/* Section for the analog factor 1 / ((s/W)^2 + 2 zeta (s/W) + 1) with w = tan(pi f_c / f_s):
 * multiplying by w^2 (1 + z^-1)^2 after s/W = (1 - z^-1) / (w (1 + z^-1)) gives the coefficients. */
static cdpr_biquad design_second_order(double w, double zeta)
{
    double a0 = 1.0 + 2.0 * zeta * w + w * w;
    cdpr_biquad q;
    memset(&q, 0, sizeof q);
    q.b0 = w * w / a0;
    q.b1 = 2.0 * w * w / a0;
    q.b2 = w * w / a0;
    q.a1 = (2.0 * w * w - 2.0) / a0;
    q.a2 = (1.0 - 2.0 * zeta * w + w * w) / a0;
    return q;
}

/* Section for 1 / (s/W + 1): w (1 + z^-1) / ((1 + w) + (w - 1) z^-1). */
static cdpr_biquad design_first_order(double w)
{
    cdpr_biquad q;
    memset(&q, 0, sizeof q);
    q.b0 = w / (1.0 + w);
    q.b1 = w / (1.0 + w);
    q.a1 = (w - 1.0) / (1.0 + w);
    return q;
}

cdpr_status cdpr_lowpass_init(cdpr_lowpass *lp, int order, double cutoff_hz, double sample_rate)
{
    if (order < 1 || order > CDPR_LOWPASS_MAX_ORDER) return CDPR_ERR_INPUT;
    if (!isfinite(sample_rate) || !(sample_rate > 0.0)) return CDPR_ERR_INPUT;
    if (!isfinite(cutoff_hz) || !(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * sample_rate)) return CDPR_ERR_INPUT;
    memset(lp, 0, sizeof *lp);
    lp->order = order;
    lp->cutoff_hz = cutoff_hz;
    lp->sample_rate = sample_rate;
    double w = tan(FILTER_PI * cutoff_hz / sample_rate); /* pre-warped: W / (2 f_s) */
    int k = 0;
    for (; k < order / 2; ++k) {
        double theta = (2.0 * k + 1.0) * FILTER_PI / (2.0 * order);
        lp->sec[k] = design_second_order(w, sin(theta));
    }
    if (order % 2) lp->sec[k++] = design_first_order(w);
    lp->n_sections = k;
    return CDPR_OK;
}

/* ---- running ---- */

void cdpr_lowpass_reset(cdpr_lowpass *lp, double x0)
{
    /* With unit DC gain the steady output is x0; from y = b0 x + s1, s2 = b2 x - a2 y. */
    for (int k = 0; k < lp->n_sections; ++k) {
        cdpr_biquad *q = &lp->sec[k];
        q->s2 = (q->b2 - q->a2) * x0;
        q->s1 = (1.0 - q->b0) * x0;
    }
}

double cdpr_lowpass_step(cdpr_lowpass *lp, double x)
{
    for (int k = 0; k < lp->n_sections; ++k) {
        cdpr_biquad *q = &lp->sec[k];
        double y = q->b0 * x + q->s1;
        q->s1 = q->b1 * x - q->a1 * y + q->s2;
        q->s2 = q->b2 * x - q->a2 * y;
        x = y;
    }
    return x;
}

/* ---- frequency responses ---- */

static cdpr_freq_response from_polar(double mag, double phase)
{
    cdpr_freq_response r = {mag * cos(phase), mag * sin(phase), mag, phase};
    return r;
}

static cdpr_freq_response from_complex(double re, double im)
{
    cdpr_freq_response r = {re, im, hypot(re, im), atan2(im, re)};
    return r;
}

cdpr_freq_response cdpr_lowpass_response(const cdpr_lowpass *lp, double f_hz)
{
    double om = 2.0 * FILTER_PI * f_hz / lp->sample_rate;
    double c1 = cos(om), s1 = sin(om), c2 = cos(2.0 * om), s2 = sin(2.0 * om);
    double mag = 1.0, phase = 0.0;
    for (int k = 0; k < lp->n_sections; ++k) {
        const cdpr_biquad *q = &lp->sec[k];
        /* N(e^{-j om}) and D(e^{-j om}) */
        double nr = q->b0 + q->b1 * c1 + q->b2 * c2, ni = -(q->b1 * s1 + q->b2 * s2);
        double dr = 1.0 + q->a1 * c1 + q->a2 * c2, di = -(q->a1 * s1 + q->a2 * s2);
        double d2 = dr * dr + di * di;
        double hr = (nr * dr + ni * di) / d2, hi = (ni * dr - nr * di) / d2;
        mag *= hypot(hr, hi);
        /* A Butterworth section's phase lies in (-pi, 0] below Nyquist (it equals the analog
         * section's at the warped frequency); atan2 may return it as +pi - eps near Nyquist. */
        double ph = atan2(hi, hr);
        if (ph > 0.5 * FILTER_PI) ph -= 2.0 * FILTER_PI;
        phase += ph;
    }
    return from_polar(mag, phase);
}

cdpr_freq_response cdpr_butterworth_analog_response(int order, double cutoff_hz, double f_hz)
{
    double r = f_hz / cutoff_hz, mag = 1.0, phase = 0.0;
    for (int k = 0; k < order / 2; ++k) {
        double zeta = sin((2.0 * k + 1.0) * FILTER_PI / (2.0 * order));
        double re = 1.0 - r * r, im = 2.0 * zeta * r; /* denominator at s = j r */
        mag /= hypot(re, im);
        phase -= atan2(im, re);
    }
    if (order % 2) {
        mag /= hypot(1.0, r);
        phase -= atan(r);
    }
    return from_polar(mag, phase);
}

/* ---- the two-channel block ---- */

cdpr_filter_def cdpr_filter_default_def(void)
{
    cdpr_filter_def d;
    memset(&d, 0, sizeof d);
    d.enabled = 0;
    d.ch[0].order = 2;
    d.ch[0].cutoff_hz = 0.5;
    d.ch[1].order = 4;
    d.ch[1].cutoff_hz = 2.0;
    d.weight[0] = 0.5;
    d.weight[1] = 0.5;
    return d;
}


cdpr_status cdpr_filter_validate(const cdpr_filter_def *def, double sample_rate, char *err, size_t err_size)
{
    if (err && err_size > 0) err[0] = '\0';
    if (!isfinite(sample_rate) || !(sample_rate > 0.0))
        return cdpr_input_error(err, err_size, "sample_rate: must be a finite number > 0 Hz (got %g)", sample_rate);
    if (!def->enabled) return CDPR_OK; /* a disabled block uses none of its fields */
    for (int i = 0; i < 2; ++i) {
        const cdpr_filter_channel_def *c = &def->ch[i];
        if (c->order < 1 || c->order > CDPR_LOWPASS_MAX_ORDER)
            return cdpr_input_error(err, err_size, "channel%d.order: must be 1 to %d (got %d)", i + 1, CDPR_LOWPASS_MAX_ORDER,
                                    c->order);
        if (!isfinite(c->cutoff_hz) || !(c->cutoff_hz > 0.0))
            return cdpr_input_error(err, err_size, "channel%d.cutoff: must be a positive frequency in Hz (got %g)", i + 1,
                                    c->cutoff_hz);
        if (!(c->cutoff_hz < 0.5 * sample_rate))
            return cdpr_input_error(err, err_size,
                                    "channel%d.cutoff: %g Hz is not below the Nyquist frequency %g Hz of the %g Hz samples",
                                    i + 1, c->cutoff_hz, 0.5 * sample_rate, sample_rate);
        if (!isfinite(def->weight[i])) return cdpr_input_error(err, err_size, "weights[%d]: must be a finite number", i + 1);
    }
    return CDPR_OK;
}

cdpr_status cdpr_filter_init(cdpr_filter *f, const cdpr_filter_def *def, double sample_rate, char *err,
                             size_t err_size)
{
    cdpr_status st = cdpr_filter_validate(def, sample_rate, err, err_size);
    if (st != CDPR_OK) return st;
    memset(f, 0, sizeof *f);
    f->def = *def;
    f->sample_rate = sample_rate;
    if (def->enabled)
        for (int i = 0; i < 2; ++i) cdpr_lowpass_init(&f->lp[i], def->ch[i].order, def->ch[i].cutoff_hz, sample_rate);
    return CDPR_OK;
}

void cdpr_filter_reset(cdpr_filter *f, double x0)
{
    for (int i = 0; i < 2; ++i) cdpr_lowpass_reset(&f->lp[i], x0);
}

double cdpr_filter_step(cdpr_filter *f, double x)
{
    if (!f->def.enabled) return x;
    double y0 = cdpr_lowpass_step(&f->lp[0], x);
    double y1 = cdpr_lowpass_step(&f->lp[1], x);
    return f->def.weight[0] * y0 + f->def.weight[1] * y1;
}

cdpr_freq_response cdpr_filter_response(const cdpr_filter *f, double f_hz)
{
    if (!f->def.enabled) return from_complex(1.0, 0.0);
    cdpr_freq_response h0 = cdpr_lowpass_response(&f->lp[0], f_hz);
    cdpr_freq_response h1 = cdpr_lowpass_response(&f->lp[1], f_hz);
    return from_complex(f->def.weight[0] * h0.re + f->def.weight[1] * h1.re,
                        f->def.weight[0] * h0.im + f->def.weight[1] * h1.im);
}

cdpr_freq_response cdpr_filter_analog_response(const cdpr_filter_def *def, double f_hz)
{
    if (!def->enabled) return from_complex(1.0, 0.0);
    cdpr_freq_response h0 = cdpr_butterworth_analog_response(def->ch[0].order, def->ch[0].cutoff_hz, f_hz);
    cdpr_freq_response h1 = cdpr_butterworth_analog_response(def->ch[1].order, def->ch[1].cutoff_hz, f_hz);
    return from_complex(def->weight[0] * h0.re + def->weight[1] * h1.re, def->weight[0] * h0.im + def->weight[1] * h1.im);
}

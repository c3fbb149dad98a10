/* wind.c — band-limited random wind pulsations (paper III.E) by the spectral representation
 * method, tabulated once and evaluated by cubic Hermite interpolation; drag on cables.
 * See cdpr/wind.h for the model and docs/wind-and-damping.md for the formulas. */
#include "cdpr/wind.h"
#include "core/issues.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/random.h"

#define WIND_PI CDPR_PI
/* Sub-stream of cdpr_rng used for the wind, so the same seed elsewhere gives unrelated numbers. */
#define WIND_RNG_STREAM 0x57494e44ULL /* "WIND" */

/* A streamed record's segments: WIND_SLOTS tables of n points each, by segment index (-1: empty). */
#define WIND_SLOTS 3
typedef struct wind_stream {
    long index[WIND_SLOTS];
    double *val[WIND_SLOTS], *der[WIND_SLOTS];
    double *c, *s; /* the FFT's twiddle factors, n / 2 each */
    long next;     /* the slot to reuse next */
} wind_stream;

struct cdpr_wind {
    cdpr_wind_def def;
    long n;          /* table points (power of two), 0 when disabled */
    double dt;       /* s, table step */
    double period;   /* s, n dt (a streamed record: one segment's table; the record never repeats) */
    double variance; /* variance of the gust signal (sum of the bin energies) */
    wind_stream *stream; /* NULL: one table (val, der) over the whole period */
    cdpr_vec3 dir;   /* unit wind direction */
    double half_rca; /* 1/2 rho C_d A, kg/m */
    double k_lin;    /* rho C_d A U, N s/m: dF/du at the mean speed */
    double f_mean;   /* N, 1/2 rho C_d A U^2 */
    double *val;     /* n gust values */
    double *der;     /* n gust time derivatives */
};

cdpr_wind_def cdpr_wind_default_def(void)
{
    cdpr_wind_def d;
    memset(&d, 0, sizeof d);
    d.enabled = 0;
    d.seed = 1;
    d.spectrum = CDPR_WIND_WHITE;
    d.mean_speed = 5.0;
    d.direction = 0.0;
    d.turbulence_intensity = 0.15;
    d.drag_area = 1.0;
    d.drag_coefficient = 1.2;
    d.air_density = 1.225;
    d.force_psd = 0.0;
    d.cutoff_hz = 2.0;
    d.length_scale = 0.0;
    d.duration = 600.0;
    d.eccentricity = 0.1;
    d.pressure_height = 0.0;
    d.linearized = 0;
    d.cable_drag_coefficient = 0.0;
    return d;
}

/* ---- spectra ---- */

static double length_of(const cdpr_wind_def *d)
{
    if (d->length_scale > 0.0) return d->length_scale;
    return d->spectrum == CDPR_WIND_KAIMAL ? CDPR_WIND_KAIMAL_LENGTH : CDPR_WIND_DAVENPORT_LENGTH;
}

static int force_mode(const cdpr_wind_def *d) { return d->force_psd > 0.0; }

/* Energy (variance) of the gust signal in (0, f], f clipped to [0, f_c]: the spectrum's CDF. */
static double gust_cdf(const cdpr_wind_def *d, double f)
{
    if (f <= 0.0) return 0.0;
    if (f > d->cutoff_hz) f = d->cutoff_hz;
    if (force_mode(d)) return d->force_psd * f;
    double sigma = d->turbulence_intensity * d->mean_speed;
    double s2 = sigma * sigma;
    switch (d->spectrum) {
    case CDPR_WIND_DAVENPORT: {
        double x = length_of(d) * f / d->mean_speed;
        return -s2 * expm1(-log1p(x * x) / 3.0); /* s2 (1 - (1 + x^2)^(-1/3)) */
    }
    case CDPR_WIND_KAIMAL: {
        double n = length_of(d) * f / d->mean_speed;
        return -s2 * expm1(-2.0 * log1p(6.0 * n) / 3.0); /* s2 (1 - (1 + 6n)^(-2/3)) */
    }
    case CDPR_WIND_WHITE:
    default:
        return s2 * f / d->cutoff_hz;
    }
}

double cdpr_wind_velocity_psd(const cdpr_wind_def *d, double f)
{
    if (f < 0.0 || f > d->cutoff_hz) return 0.0;
    if (force_mode(d)) {
        double k = d->air_density * d->drag_coefficient * d->drag_area * d->mean_speed;
        return k > 0.0 ? d->force_psd / (k * k) : 0.0;
    }
    double sigma = d->turbulence_intensity * d->mean_speed;
    double s2 = sigma * sigma;
    switch (d->spectrum) {
    case CDPR_WIND_DAVENPORT: {
        double lu = length_of(d) / d->mean_speed;
        double x = lu * f;
        return s2 * (2.0 / 3.0) * lu * x / pow(1.0 + x * x, 4.0 / 3.0);
    }
    case CDPR_WIND_KAIMAL: {
        double lu = length_of(d) / d->mean_speed;
        return s2 * 4.0 * lu / pow(1.0 + 6.0 * lu * f, 5.0 / 3.0);
    }
    case CDPR_WIND_WHITE:
    default:
        return s2 / d->cutoff_hz;
    }
}

double cdpr_wind_force_psd(const cdpr_wind_def *d, double f)
{
    if (f < 0.0 || f > d->cutoff_hz) return 0.0;
    if (force_mode(d)) return d->force_psd;
    double k = d->air_density * d->drag_coefficient * d->drag_area * d->mean_speed;
    return k * k * cdpr_wind_velocity_psd(d, f);
}

/* ---- validation ---- */

/** Largest wind force on the platform a scenario may ask for (N): far beyond any cable robot's strength,
 *  low enough that every force and moment the model derives from it stays finite. */
#define CDPR_WIND_MAX_FORCE 1e12

/* An upper bound of the wind's force (N): the mean drag plus six standard deviations of the gusts, quadratic. */
static double wind_force_bound(const cdpr_wind_def *d)
{
    double k = 0.5 * d->air_density * d->drag_coefficient * d->drag_area;
    if (force_mode(d)) return k * d->mean_speed * d->mean_speed + 6.0 * sqrt(d->force_psd * d->cutoff_hz);
    double u = d->mean_speed * (1.0 + 6.0 * d->turbulence_intensity);
    return k * u * u;
}


static long points_for(const cdpr_wind_def *d, double duration)
{
    double need = ceil(duration * CDPR_WIND_GRID_PER_CUTOFF * d->cutoff_hz);
    if (!(need <= (double)CDPR_WIND_MAX_GRID)) return -1;
    long n = 16;
    while ((double)n < need) n *= 2;
    return n;
}

static long grid_points(const cdpr_wind_def *d) { return points_for(d, d->duration); }

/* The time the record covers without repeating: duration, or the longer span a simulation asks for. */
static double cover_of(const cdpr_wind_def *d) { return d->span > d->duration ? d->span : d->duration; }

cdpr_status cdpr_wind_validate(const cdpr_wind_def *d, char *err, size_t err_size)
{
    if (err && err_size > 0) err[0] = '\0';
    struct { const char *name; double v; double lo; int strict; } f[] = {
        {"mean_speed", d->mean_speed, 0.0, 0},
        {"direction", d->direction, -HUGE_VAL, 0},
        {"turbulence_intensity", d->turbulence_intensity, 0.0, 0},
        {"drag_area", d->drag_area, 0.0, 0},
        {"drag_coefficient", d->drag_coefficient, 0.0, 0},
        {"air_density", d->air_density, 0.0, 0},
        {"force_psd", d->force_psd, 0.0, 0},
        {"cutoff_hz", d->cutoff_hz, 0.0, 1},
        {"length_scale", d->length_scale, 0.0, 0},
        {"duration", d->duration, 0.0, 1},
        {"span", d->span, 0.0, 0},
        {"eccentricity", d->eccentricity, -HUGE_VAL, 0},
        {"pressure_height", d->pressure_height, -HUGE_VAL, 0},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; ++i) {
        if (!isfinite(f[i].v)) return cdpr_input_error(err, err_size, "%s: must be a finite number", f[i].name);
        if (f[i].strict ? !(f[i].v > f[i].lo) : !(f[i].v >= f[i].lo))
            return cdpr_input_error(err, err_size, "%s: must be %s 0 (got %g)", f[i].name, f[i].strict ? ">" : ">=", f[i].v);
    }
    if (d->cutoff_hz < 1e-6)
        return cdpr_input_error(err, err_size, "cutoff_hz: must be at least 1e-6 Hz (a slower gust, of 11 days, is no gust; got %g)",
                                d->cutoff_hz);
    if (d->spectrum != CDPR_WIND_WHITE && d->spectrum != CDPR_WIND_DAVENPORT && d->spectrum != CDPR_WIND_KAIMAL)
        return cdpr_input_error(err, err_size, "spectrum: unknown spectrum %d (white, davenport or kaimal)", (int)d->spectrum);
    if (force_mode(d) && d->spectrum != CDPR_WIND_WHITE)
        return cdpr_input_error(err, err_size, "force_psd: a direct force PSD is white; use the physical model for this spectrum");
    if (!force_mode(d) && d->spectrum != CDPR_WIND_WHITE && !(d->mean_speed > 0.0))
        return cdpr_input_error(err, err_size, "mean_speed: the Davenport and Kaimal spectra need a mean speed > 0");
    if (grid_points(d) < 0) {
        /* the record needs duration * GRID_PER_CUTOFF * cutoff_hz points: name the factor further from the usual */
        int cut = log10(d->cutoff_hz / 50.0) > log10(d->duration / 1e4);
        double most = (double)CDPR_WIND_MAX_GRID / CDPR_WIND_GRID_PER_CUTOFF;
        return cdpr_input_error(err, err_size,
                                "%s: a record of %g s at cutoff_hz %g Hz needs more than %ld table points (duration times "
                                "cutoff_hz is at most %.0f s Hz)", cut ? "cutoff_hz" : "duration", d->duration, d->cutoff_hz,
                                (long)CDPR_WIND_MAX_GRID, floor(most));
    }
    if (d->enabled && !(wind_force_bound(d) <= CDPR_WIND_MAX_FORCE)) {
        /* name the value that lies furthest outside what a wind on a platform can be */
        struct { const char *name; double v, hi; } c[] = {{"mean_speed", d->mean_speed, 100.0},
                                                          {"turbulence_intensity", d->turbulence_intensity, 1.0},
                                                          {"drag_area", d->drag_area, 1e4},
                                                          {"drag_coefficient", d->drag_coefficient, 10.0},
                                                          {"air_density", d->air_density, 10.0},
                                                          {"force_psd", d->force_psd, 1e12}};
        int worst = force_mode(d) ? 5 : 0;
        double out = -1.0;
        for (int i = 0; i < 6; ++i) {
            if ((force_mode(d) && i == 1) || (!force_mode(d) && i == 5)) continue; /* not part of this mode's force */
            double o = c[i].v > c[i].hi ? log10(c[i].v / c[i].hi) : 0.0;
            if (o > out) out = o, worst = i;
        }
        return cdpr_input_error(err, err_size,
                                "%s: %g makes the wind's force on the platform (0.5 rho C_d A U^2 with its gusts) exceed "
                                "%g N", c[worst].name, c[worst].v, CDPR_WIND_MAX_FORCE);
    }
    return CDPR_OK;
}

/* ---- synthesis ---- */

/* In-place radix-2 DFT z_n = sum_m Z_m exp(+2 pi i m n / N) (inverse sign, no scaling); n a power of 2.
 * c[j], s[j] = cos, sin(2 pi j / n) for j < n/2, computed directly for accuracy. */
static void inverse_fft(double *re, double *im, long n, const double *c, const double *s)
{
    for (long i = 1, j = 0; i < n; ++i) {
        long bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) {
            double t = re[i]; re[i] = re[j]; re[j] = t;
            t = im[i]; im[i] = im[j]; im[j] = t;
        }
    }
    for (long len = 2; len <= n; len <<= 1) {
        long half = len >> 1, stride = n / len;
        for (long i = 0; i < n; i += len) {
            for (long k = 0; k < half; ++k) {
                double wr = c[k * stride], wi = s[k * stride];
                long a = i + k, b = i + k + half;
                double xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
                re[b] = re[a] - xr; im[b] = im[a] - xi;
                re[a] += xr; im[a] += xi;
            }
        }
    }
}

/* Fills val (gust) and der (its time derivative), n points, from random phases of the rng sub-stream
 * `stream` and the bin energies; c, s: twiddles. Returns the variance (the sum of the bin energies).
 * Bin k (frequency k df) carries the spectrum's energy in [(k-1/2) df, (k+1/2) df] clipped to
 * (0, f_c]; the first bin also takes (0, df/2], so the variance is exactly the CDF at f_c. */
static double synthesise_into(const cdpr_wind *w, uint64_t stream, double *val, double *der, const double *c,
                              const double *s)
{
    long n = w->n;
    double df = 1.0 / w->period;
    for (long j = 0; j < n; ++j) val[j] = der[j] = 0.0;

    cdpr_rng rng;
    cdpr_rng_seed(&rng, w->def.seed, stream);
    double total = 0.0;
    for (long k = 1; k < n / 2 && ((double)k - 0.5) * df < w->def.cutoff_hz; ++k) {
        double lo = k == 1 ? 0.0 : ((double)k - 0.5) * df;
        double energy = gust_cdf(&w->def, ((double)k + 0.5) * df) - gust_cdf(&w->def, lo);
        double phase = 2.0 * WIND_PI * cdpr_rng_uniform(&rng);
        if (!(energy > 0.0)) continue;
        total += energy;
        double amp = sqrt(2.0 * energy);
        double omega = 2.0 * WIND_PI * (double)k * df;
        /* X = amp/2 e^{i phase}, D = i omega X; slot k holds X + i D, slot n-k conj(X) + i conj(D). */
        double xr = 0.5 * amp * cos(phase), xi = 0.5 * amp * sin(phase);
        double dr = -omega * xi, di = omega * xr;
        val[k] += xr - di;
        der[k] += xi + dr;
        val[n - k] += xr + di;
        der[n - k] += -xi + dr;
    }
    inverse_fft(val, der, n, c, s);
    return total;
}

static void twiddles(long n, double *c, double *s)
{
    for (long j = 0; j < n / 2; ++j) {
        c[j] = cos(2.0 * WIND_PI * (double)j / (double)n);
        s[j] = sin(2.0 * WIND_PI * (double)j / (double)n);
    }
}

/* The rng sub-stream of a streamed record's segment j (segments are independent records). */
static uint64_t segment_stream(long j) { return WIND_RNG_STREAM ^ (0x9E3779B97F4A7C15ULL * (uint64_t)(j + 1)); }

static cdpr_status synthesise(cdpr_wind *w)
{
    long n = w->n;
    double *c = malloc(sizeof(double) * (size_t)(n / 2));
    double *s = malloc(sizeof(double) * (size_t)(n / 2));
    if (!c || !s) {
        free(c);
        free(s);
        return CDPR_ERR_NOMEM;
    }
    twiddles(n, c, s);
    w->variance = synthesise_into(w, WIND_RNG_STREAM, w->val, w->der, c, s);
    free(c);
    free(s);
    return CDPR_OK;
}

static void stream_free(wind_stream *st)
{
    if (!st) return;
    for (int k = 0; k < WIND_SLOTS; ++k) {
        free(st->val[k]);
        free(st->der[k]);
    }
    free(st->c);
    free(st->s);
    free(st);
}

static cdpr_status stream_create(cdpr_wind *w)
{
    wind_stream *st = w->stream = calloc(1, sizeof *st);
    if (!st) return CDPR_ERR_NOMEM;
    size_t bytes = sizeof(double) * (size_t)w->n;
    for (int k = 0; k < WIND_SLOTS; ++k) {
        st->index[k] = -1;
        if (!(st->val[k] = malloc(bytes)) || !(st->der[k] = malloc(bytes))) return CDPR_ERR_NOMEM;
    }
    if (!(st->c = malloc(bytes / 2)) || !(st->s = malloc(bytes / 2))) return CDPR_ERR_NOMEM;
    twiddles(w->n, st->c, st->s);
    /* segment 0 now (its variance is every segment's: the same bin energies, other phases) */
    w->variance = synthesise_into(w, segment_stream(0), st->val[0], st->der[0], st->c, st->s);
    st->index[0] = 0;
    st->next = 1;
    return CDPR_OK;
}

/* The slot holding segment j, synthesised into a slot holding neither j nor `keep` when absent. */
static int segment_slot(const cdpr_wind *w, long j, long keep)
{
    wind_stream *st = w->stream;
    for (int k = 0; k < WIND_SLOTS; ++k)
        if (st->index[k] == j) return k;
    int k = (int)st->next;
    while (st->index[k] == keep) k = (k + 1) % WIND_SLOTS;
    st->next = (k + 1) % WIND_SLOTS;
    synthesise_into(w, segment_stream(j), st->val[k], st->der[k], st->c, st->s);
    st->index[k] = j;
    return k;
}

cdpr_status cdpr_wind_create(const cdpr_wind_def *def, cdpr_wind **out, char *err, size_t err_size)
{
    *out = NULL;
    cdpr_status st = cdpr_wind_validate(def, err, err_size);
    if (st != CDPR_OK) return st;
    cdpr_wind *w = calloc(1, sizeof *w);
    if (!w) return CDPR_ERR_NOMEM;
    w->def = *def;
    const cdpr_wind_def *d = &w->def;
    w->dir = cdpr_v3(cos(d->direction), sin(d->direction), 0.0);
    w->half_rca = 0.5 * d->air_density * d->drag_coefficient * d->drag_area;
    w->k_lin = 2.0 * w->half_rca * d->mean_speed;
    w->f_mean = w->half_rca * d->mean_speed * d->mean_speed;
    w->dt = 1.0 / (CDPR_WIND_GRID_PER_CUTOFF * d->cutoff_hz);
    if (d->enabled) {
        /* one table for wind.duration's record (whatever its size, as asked), and for a longer span up to
         * CDPR_WIND_STREAM_POINTS; past that the record is streamed */
        long own = grid_points(d), one = own > CDPR_WIND_STREAM_POINTS ? own : CDPR_WIND_STREAM_POINTS;
        w->n = points_for(d, cover_of(d)); /* -1: beyond CDPR_WIND_MAX_GRID */
        if (w->n < 0 || w->n > one) { /* streamed: segments of CDPR_WIND_STREAM_POINTS on demand */
            w->n = CDPR_WIND_STREAM_POINTS;
            w->period = (double)w->n * w->dt;
            st = stream_create(w);
        } else {
            w->period = (double)w->n * w->dt;
            w->val = malloc(sizeof(double) * (size_t)w->n);
            w->der = malloc(sizeof(double) * (size_t)w->n);
            st = (w->val && w->der) ? synthesise(w) : CDPR_ERR_NOMEM;
        }
        if (st != CDPR_OK) {
            long n = w->n;
            cdpr_wind_destroy(w);
            cdpr_input_error(err, err_size, "duration: out of memory for %ld wind table points", n);
            return st;
        }
    }
    *out = w;
    return CDPR_OK;
}

void cdpr_wind_destroy(cdpr_wind *w)
{
    if (!w) return;
    free(w->val);
    free(w->der);
    stream_free(w->stream);
    free(w);
}

const cdpr_wind_def *cdpr_wind_get_def(const cdpr_wind *w) { return &w->def; }
double cdpr_wind_period(const cdpr_wind *w) { return w->stream ? HUGE_VAL : w->period; }
double cdpr_wind_grid_step(const cdpr_wind *w) { return w->dt; }
double cdpr_wind_gust_variance(const cdpr_wind *w) { return w->variance; }

/* ---- evaluation ---- */

/* One periodic table (val, der of n points, step dt) at t by cubic Hermite interpolation. */
static double table_at(const cdpr_wind *w, const double *val, const double *der, double t)
{
    double tm = fmod(t, w->period);
    if (tm < 0.0) tm += w->period;
    double x = tm / w->dt;
    long i = (long)floor(x);
    if (i >= w->n) i = w->n - 1;
    if (i < 0) i = 0;
    long j = (i + 1) & (w->n - 1);
    double th = x - (double)i, om = 1.0 - th;
    /* cubic Hermite basis on [t_i, t_i + dt] */
    double h00 = (1.0 + 2.0 * th) * om * om, h10 = th * om * om;
    double h01 = th * th * (3.0 - 2.0 * th), h11 = -th * th * om;
    return h00 * val[i] + h01 * val[j] + w->dt * (h10 * der[i] + h11 * der[j]);
}

/* A streamed record: on [j S, (j + 1) S), S half a segment's period, u = cos(theta) a_j + sin(theta) a_j+1 with
 * independent segments a_j and theta rising from 0 to pi/2 with zero slope at both ends (3 tau^2 - 2 tau^3):
 * the variance is that of one segment at every instant (cos^2 + sin^2 = 1), the signal is C1, and no stretch
 * of it repeats. */
static double streamed_at(const cdpr_wind *w, double t)
{
    double S = 0.5 * w->period, q = floor(t / S);
    long j = (long)q;
    double tau = t / S - q;
    if (tau < 0.0) tau = 0.0;
    if (tau > 1.0) tau = 1.0;
    double theta = 0.5 * WIND_PI * tau * tau * (3.0 - 2.0 * tau);
    int ka = segment_slot(w, j, j + 1), kb = segment_slot(w, j + 1, j);
    const wind_stream *st = w->stream;
    return cos(theta) * table_at(w, st->val[ka], st->der[ka], t) + sin(theta) * table_at(w, st->val[kb], st->der[kb], t);
}

double cdpr_wind_gust(const cdpr_wind *w, double t)
{
    if (w->n == 0 || !isfinite(t)) return 0.0;
    if (w->stream) return streamed_at(w, t);
    return table_at(w, w->val, w->der, t);
}

/* Signed force (N) along the wind direction for a gust value g. */
static double drag_along(const cdpr_wind *w, double g)
{
    if (force_mode(&w->def) || w->def.linearized) return w->f_mean + (force_mode(&w->def) ? g : w->k_lin * g);
    double v = w->def.mean_speed + g;
    return w->half_rca * fabs(v) * v;
}

void cdpr_wind_eval(const cdpr_wind *w, double t, cdpr_vec3 *force, cdpr_vec3 *moment)
{
    double F = w->def.enabled ? drag_along(w, cdpr_wind_gust(w, t)) : 0.0;
    if (force) *force = cdpr_v3_scale(w->dir, F);
    if (moment) {
        /* r = h z + e (d x z); M = r x (F d) = h F (z x d) + e F z */
        cdpr_vec3 z_cross_d = cdpr_v3(-w->dir.y, w->dir.x, 0.0);
        *moment = cdpr_v3(w->def.pressure_height * F * z_cross_d.x, w->def.pressure_height * F * z_cross_d.y,
                          w->def.eccentricity * F);
    }
}

cdpr_vec3 cdpr_wind_velocity(const cdpr_wind *w, double t)
{
    if (!w->def.enabled) return cdpr_v3(0.0, 0.0, 0.0);
    double g = cdpr_wind_gust(w, t);
    double u = force_mode(&w->def) ? (w->k_lin > 0.0 ? g / w->k_lin : 0.0) : g;
    return cdpr_v3_scale(w->dir, w->def.mean_speed + u);
}

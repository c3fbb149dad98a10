/* loop_response.c — the loop transfer of the compensation processes, measured on the simulated plant.
 *
 * The built-in controller (the two PID processes of III.D and the winches) runs as it does in a
 * scenario; this program adds a block of its own at the CONTROL stage, after it, that breaks the loop at
 * the rest-length corrections. The controller's correction c of every upper cable is read, a sinusoid
 * d(t) = A sin(w t) p is added along a pattern p of the upper cables, and the plant receives u = c + d.
 * With the loop closed, c = -L u, so at each frequency the loop transfer is
 *     L(jw) = -C(w) / U(w),    C, U = Fourier coefficients of p.c and p.u at w,
 * each over whole periods after the injection's start-up, minus those of a run without the injection
 * (which removes what the controller does anyway: the initial sag, the path). The patterns:
 *   vertical  process (a): every upper cable alike, p_i = 1/sqrt(n)  (the mean correction is the lift);
 *   attitude  process (b): the roll pattern, p_i proportional to the y of cable i's tower minus the
 *             mean, unit length (process (b) leaves the mean to (a), so the two do not mix).
 * The crossings are found on a logarithmic grid and refined by bisection (in log w):
 *   gain crossover w_c where |L| = 1, phase margin PM = 180 deg + arg L(w_c)  (the lowest PM is quoted);
 *   phase crossover w_180 where arg L = -180 deg, gain margin GM = 1 / |L(w_180)|  (the lowest GM).
 * The scenario is scripts/gain_margin.py's: the paper robot without wind and damper, ideal sensors,
 * the platform held still ((0, 0, 4) m for (a), (2, 1, 4) m for (b)), the processes' output and rate
 * limits lifted so that the loop is linear; A = 0.1 mm.
 *
 * Usage: loop_response [--process vertical|attitude|all] [--filter on|off|both] [--bode] [--wmin W]
 *                      [--wmax W] [--amplitude A] [--center "[x, y, z]"] [--set KEY=VALUE]...
 * Prints one line per loop (and with --bode the grid: w, |L|, arg L in degrees); exits 1 when a run
 * fails or no gain crossover is found in [wmin, wmax] (default 0.1 .. 300 rad/s).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/block.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"

#define MAX_UPPER 32
#define PI 3.14159265358979323846

/* complex numbers as pairs (<complex.h>'s I would shadow the towers' second moment of area I) */
typedef struct cplx {
    double re, im;
} cplx;

static cplx cdiv(cplx a, cplx b)
{
    double d = b.re * b.re + b.im * b.im;
    return (cplx){(a.re * b.re + a.im * b.im) / d, (a.im * b.re - a.re * b.im) / d};
}
static double cmag(cplx a) { return hypot(a.re, a.im); }

/* ---- the injection block ---- */

typedef struct injector {
    double w, amp;              /* rad/s, m: the sinusoid (amp 0 = a baseline run) */
    double t0, t1;              /* s: the window of the Fourier sums [t0, t1) */
    int n_upper, upper[MAX_UPPER];
    double p[MAX_UPPER];        /* the pattern, unit length */
    cplx sc, su;                /* the Fourier sums of p.c and p.u */
    long n;                     /* samples in the window */
} injector;

static int inj_start(void *self, const cdpr_sim *sim, double dt)
{
    (void)dt;
    injector *b = self;
    return b->n_upper > 0 && cdpr_sim_model(sim)->n_cables > 0 ? 0 : 1;
}

static void inj_sample(void *self, cdpr_sim *sim, double t)
{
    injector *b = self;
    cdpr_signals *sig = cdpr_sim_signals(sim);
    double c = 0.0, d = b->amp * sin(b->w * t);
    for (int k = 0; k < b->n_upper; ++k) {
        c += b->p[k] * sig->correction[b->upper[k]];
        sig->correction[b->upper[k]] += d * b->p[k];
    }
    if (t >= b->t0 && t < b->t1) {
        double ce = cos(b->w * t), se = -sin(b->w * t); /* e^{-jwt} */
        b->sc.re += c * ce, b->sc.im += c * se;
        b->su.re += (c + d) * ce, b->su.im += (c + d) * se;
        ++b->n;
    }
}

static const cdpr_block_ops injector_ops = {
    .name = "loop injection", .stage = CDPR_STAGE_CONTROL, .closes_loop = 1, .start = inj_start,
    .sample = inj_sample};

/* ---- one run ---- */

typedef struct loop_case {
    const char *process;   /* "vertical" or "attitude" */
    const char *pid;       /* its key under control */
    const char *center;    /* the held pose */
    int filter;            /* 1 = the filter of III.E on */
} loop_case;

static void diag(void *u, const char *file, int line, int col, const char *path, const char *msg)
{
    (void)u;
    fprintf(stderr, "%s:%d:%d: %s: %s\n", file, line, col, path, msg);
}

static void issue(void *u, const char *path, const char *msg)
{
    (void)u;
    fprintf(stderr, "%s: %s\n", path, msg);
}

/* Runs the case with the injection b until b->t1; 0 on success. */
static const char *center_override;
static double amplitude = 1e-4; /* m */
static const char *user_sets[16];
static int n_user_sets;

static int run(const loop_case *lc, injector *b)
{
    char dur[64], center[80], filt[64];
    snprintf(dur, sizeof dur, "simulation.duration=%.17g", b->t1 + 0.01);
    snprintf(center, sizeof center, "trajectory.center=%s", center_override ? center_override : lc->center);
    snprintf(filt, sizeof filt, "filter.enabled=%s", lc->filter ? "true" : "false");
    const char *sets[] = {dur, "wind.enabled=false", "damper.enabled=false", "sensors.ideal=true", filt,
                          "trajectory.kind=hold", center, "output.rate=1",
                          "control.vertical_pid.out_min=-10", "control.vertical_pid.out_max=10",
                          "control.vertical_pid.rate_max=0", "control.attitude_pid.out_min=-10",
                          "control.attitude_pid.out_max=10", "control.attitude_pid.rate_max=0"};
    enum { N_FIXED = (int)(sizeof sets / sizeof sets[0]) };
    const char *all[N_FIXED + 16];
    int n_sets = 0;
    for (int k = 0; k < N_FIXED; ++k) all[n_sets++] = sets[k];
    for (int k = 0; k < n_user_sets; ++k) all[n_sets++] = user_sets[k];
    const char *yaml = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    if (cdpr_scenario_load_string("paper", yaml, strlen(yaml), all, n_sets, &sc, diag, NULL) != CDPR_OK) return 1;
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    int rc = 1;
    if (cdpr_model_create(&sc.robot, &m, err, sizeof err) == CDPR_OK &&
        cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err) == CDPR_OK) {
        /* the pattern, from the model's upper cables */
        b->n_upper = 0;
        double mean_y = 0.0, norm = 0.0;
        for (int i = 0; i < m->n_cables && b->n_upper < MAX_UPPER; ++i)
            if (m->cables[i].def.role == CDPR_ROLE_UPPER) {
                b->upper[b->n_upper] = i;
                mean_y += m->cables[i].proximal.y;
                ++b->n_upper;
            }
        mean_y /= b->n_upper > 0 ? b->n_upper : 1;
        for (int k = 0; k < b->n_upper; ++k) {
            b->p[k] = strcmp(lc->process, "vertical") == 0 ? 1.0 : m->cables[b->upper[k]].proximal.y - mean_y;
            norm += b->p[k] * b->p[k];
        }
        for (int k = 0; k < b->n_upper; ++k) b->p[k] /= norm > 0.0 ? sqrt(norm) : 1.0;
        b->sc = b->su = (cplx){0.0, 0.0};
        b->n = 0;
        cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
        cdpr_block blk = {&injector_ops, b};
        mods.blocks = &blk;
        mods.n_blocks = 1;
        cdpr_sim *s = NULL;
        if (cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, issue, NULL) == CDPR_OK) {
            cdpr_status st = cdpr_sim_advance_to(s, b->t1);
            if (st == CDPR_OK || st == CDPR_ERR_RANGE) rc = 0;
            else fprintf(stderr, "loop_response: %s\n", cdpr_sim_error(s));
            cdpr_sim_destroy(s);
        }
    } else {
        fprintf(stderr, "loop_response: %s\n", err);
    }
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return rc;
}

/* L(jw) of the case, or NAN on failure. */
static cplx loop_at(const loop_case *lc, double w)
{
    const double amp = amplitude, settle = 20.0;
    double period = 2.0 * PI / w;
    int periods = (int)ceil(10.0 / period);
    if (periods < 4) periods = 4;
    /* whole periods after a start-up of at least 20 s and two periods */
    double t0 = period * ceil(fmax(settle, 2.0 * period) / period), t1 = t0 + periods * period;
    injector on = {.w = w, .amp = amp, .t0 = t0, .t1 = t1}, off = on;
    off.amp = 0.0;
    if (run(lc, &on) != 0 || run(lc, &off) != 0 || on.n == 0) return (cplx){NAN, NAN};
    cplx c = {off.sc.re - on.sc.re, off.sc.im - on.sc.im}, u = {on.su.re - off.su.re, on.su.im - off.su.im};
    return cdiv(c, u); /* -C / U */
}

static double phase_deg(cplx L) { return atan2(L.im, L.re) * 180.0 / PI; }

/* Phase unwrapped to continue from prev (degrees). */
static double unwrap(double ph, double prev)
{
    while (ph - prev > 180.0) ph -= 360.0;
    while (ph - prev < -180.0) ph += 360.0;
    return ph;
}

typedef struct grid_point {
    double w;
    cplx L;
    double mag, ph; /* |L|, arg L unwrapped (deg) */
} grid_point;

/* Bisection in log w of f(w) = 0 between a and b, f being log|L| (what = 0) or the unwrapped phase + 180
 * (what = 1); 8 halvings (the bracket ends ~0.3 % of a grid step apart). */
static grid_point refine(const loop_case *lc, grid_point a, grid_point b, int what)
{
    for (int it = 0; it < 8; ++it) {
        grid_point m;
        m.w = sqrt(a.w * b.w);
        m.L = loop_at(lc, m.w);
        m.mag = cmag(m.L);
        m.ph = unwrap(phase_deg(m.L), a.ph);
        double fa = what == 0 ? log(a.mag) : a.ph + 180.0, fm = what == 0 ? log(m.mag) : m.ph + 180.0;
        if ((fa > 0.0) == (fm > 0.0)) a = m;
        else b = m;
    }
    grid_point r = a;
    double fa = what == 0 ? log(a.mag) : a.ph + 180.0, fb = what == 0 ? log(b.mag) : b.ph + 180.0;
    double s = fa / (fa - fb); /* linear in log w between the bracket ends */
    r.w = exp(log(a.w) + s * (log(b.w) - log(a.w)));
    r.mag = exp(log(a.mag) + s * (log(b.mag) - log(a.mag)));
    r.ph = a.ph + s * (b.ph - a.ph);
    return r;
}

static int measure(const loop_case *lc, double wmin, double wmax, int bode)
{
    enum { PER_DECADE = 8, MAX_POINTS = 256 };
    grid_point g[MAX_POINTS];
    int n = 0;
    for (double w = wmin; w <= wmax * (1.0 + 1e-9) && n < MAX_POINTS; w *= pow(10.0, 1.0 / PER_DECADE)) {
        g[n].w = w;
        g[n].L = loop_at(lc, w);
        if (!isfinite(g[n].L.re) || !isfinite(g[n].L.im)) {
            fprintf(stderr, "loop_response: %s filter=%s: the run at w = %g rad/s failed\n", lc->process,
                    lc->filter ? "on" : "off", w);
            return 1;
        }
        g[n].mag = cmag(g[n].L);
        g[n].ph = n == 0 ? phase_deg(g[n].L) : unwrap(phase_deg(g[n].L), g[n - 1].ph);
        if (bode)
            printf("bode %s filter=%s w %.6g |L| %.6g arg %.3f deg\n", lc->process, lc->filter ? "on" : "off",
                   g[n].w, g[n].mag, g[n].ph);
        ++n;
        /* a lightly damped mode turns the phase within a few per cent of its frequency: where the phase
         * moved by more than 30 deg over a grid step, the step is filled with 24 more points */
        if (n >= 2 && fabs(g[n - 1].ph - g[n - 2].ph) > 30.0 && n + 24 < MAX_POINTS) {
            grid_point last = g[n - 1];
            double w0 = g[n - 2].w, r = pow(last.w / w0, 1.0 / 25.0);
            --n;
            for (int j = 1; j <= 24; ++j) {
                g[n].w = w0 * pow(r, j);
                g[n].L = loop_at(lc, g[n].w);
                if (!isfinite(g[n].L.re) || !isfinite(g[n].L.im)) return 1;
                g[n].mag = cmag(g[n].L);
                g[n].ph = unwrap(phase_deg(g[n].L), g[n - 1].ph);
                if (bode) printf("bode %s filter=%s w %.6g |L| %.6g arg %.3f deg\n", lc->process, lc->filter ? "on" : "off", g[n].w, g[n].mag, g[n].ph);
                ++n;
            }
            last.ph = unwrap(phase_deg(last.L), g[n - 1].ph);
            g[n++] = last;
        }
    }
    double pm = INFINITY, wc = NAN, gm = INFINITY, w180 = NAN;
    for (int k = 0; k + 1 < n; ++k) {
        if ((g[k].mag > 1.0) != (g[k + 1].mag > 1.0)) {
            grid_point c = refine(lc, g[k], g[k + 1], 0);
            double margin = 180.0 + c.ph;
            while (margin > 180.0) margin -= 360.0; /* the distance to the nearest odd multiple of -180 */
            while (margin < -180.0) margin += 360.0;
            if (margin < pm) pm = margin, wc = c.w;
        }
        double a = g[k].ph + 180.0, b = g[k + 1].ph + 180.0;
        for (int j = -2; j <= 2; ++j) /* crossings of -180 deg + j 360 deg */
            if ((a - 360.0 * j > 0.0) != (b - 360.0 * j > 0.0)) {
                grid_point lo = g[k], hi = g[k + 1];
                lo.ph -= 360.0 * j;
                hi.ph -= 360.0 * j;
                grid_point c = refine(lc, lo, hi, 1);
                if (1.0 / c.mag < gm) gm = 1.0 / c.mag, w180 = c.w;
            }
    }
    if (!isfinite(wc)) {
        fprintf(stderr, "loop_response: %s filter=%s: no gain crossover in [%g, %g] rad/s\n", lc->process,
                lc->filter ? "on" : "off", wmin, wmax);
        return 1;
    }
    printf("loop_response: %s filter=%s: gain crossover %.4g rad/s, phase margin %.1f deg; ", lc->process,
           lc->filter ? "on" : "off", wc, pm);
    if (isfinite(w180)) printf("phase crossover %.4g rad/s, gain margin %.3g (%.1f dB)\n", w180, gm, 20.0 * log10(gm));
    else printf("no phase crossover in [%g, %g] rad/s\n", wmin, wmax);
    fflush(stdout);
    return 0;
}

static void usage(void)
{
    fprintf(stderr, "usage: loop_response [--process vertical|attitude|all] [--filter on|off|both] [--bode] "
                    "[--wmin W] [--wmax W] [--amplitude A] [--center \"[x, y, z]\"] [--set KEY=VALUE]...\n");
    exit(2);
}

int main(int argc, char **argv)
{
    const char *process = "all", *filter = "both";
    double wmin = 0.1, wmax = 300.0;
    int bode = 0;
    for (int k = 1; k < argc; ++k) {
        if (strcmp(argv[k], "--process") == 0 && k + 1 < argc) process = argv[++k];
        else if (strcmp(argv[k], "--filter") == 0 && k + 1 < argc) filter = argv[++k];
        else if (strcmp(argv[k], "--bode") == 0) bode = 1;
        else if (strcmp(argv[k], "--set") == 0 && k + 1 < argc && n_user_sets < 16) user_sets[n_user_sets++] = argv[++k];
        else if (strcmp(argv[k], "--amplitude") == 0 && k + 1 < argc) amplitude = atof(argv[++k]);
        else if (strcmp(argv[k], "--center") == 0 && k + 1 < argc) center_override = argv[++k];
        else if (strcmp(argv[k], "--wmin") == 0 && k + 1 < argc) wmin = atof(argv[++k]);
        else if (strcmp(argv[k], "--wmax") == 0 && k + 1 < argc) wmax = atof(argv[++k]);
        else usage();
    }
    if (!(wmin > 0.0 && wmax > wmin && wmax <= 1000.0) || !(amplitude > 0.0 && amplitude <= 0.1)) usage();
    const loop_case cases[] = {{"vertical", "vertical_pid", "[0, 0, 4]", 0}, {"vertical", "vertical_pid", "[0, 0, 4]", 1},
                               {"attitude", "attitude_pid", "[2, 1, 4]", 0}, {"attitude", "attitude_pid", "[2, 1, 4]", 1}};
    int rc = 0, ran = 0;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        const loop_case *lc = &cases[k];
        if (strcmp(process, "all") != 0 && strcmp(process, lc->process) != 0) continue;
        if (strcmp(filter, "both") != 0 && (strcmp(filter, "on") == 0) != lc->filter) continue;
        rc |= measure(lc, wmin, wmax, bode);
        ++ran;
    }
    if (ran == 0) usage();
    return rc;
}

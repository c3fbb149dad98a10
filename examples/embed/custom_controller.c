/* custom_controller.c — a controller written outside the library, running in the simulation's loop.
 *
 * The paper's robot follows its figure-eight with the built-in compensation switched off
 * (control.enabled = false); in its place this program registers its own block (cdpr/block.h) at the
 * CONTROL stage. At every 1 kHz sample it reads the built-in estimator's output — the vertical error
 * ez (eq. 8-15) and each upper anchor's height error dz_b from the measured attitude (eq. 16-17) — and
 * drives the upper cables by pure integral action with a speed limit, no filter, no PID:
 *     lift_{k+1}   = lift_k   - ki   dt  ez_k                         (all upper cables together)
 *     tilt_i,{k+1} = tilt_i,k - ki_t dt (dz_b,i - mean dz_b)          (each upper cable, zero mean)
 *     command_i    = -(lift + tilt_i)    (negative = reel in = raise),  each step limited to v_max dt,
 * and the winches follow the commands through a first-order lag of tau = 50 ms (exact discretisation):
 * the noisy 1 kHz steps of the integrators are not passed to the cables as jumps (with an ideal winch
 * the estimator's noise shakes the platform: try tau = 0).
 * Its state (the integrators) is declared to the engine, so saving and restoring a run includes it.
 * The program runs the same scenario without and with the block and prints both RMS vertical errors
 * after the first 10 s; it exits 0 when the block divides the vertical error by at least 10.
 *
 * Usage: custom_controller [DURATION_S]     (default 60)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/block.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"

typedef struct lift_state {
    double lift;     /* m, common lift of the upper cables */
    double tilt[32]; /* m, each upper cable's own lift */
    double out[32];  /* m, each winch's rest-length correction */
} lift_state;

typedef struct integral_lift {
    double ki, ki_t; /* 1/s, integral gains of the common and the tilting lifts */
    double v_max;    /* m/s, winch speed limit */
    double tau;      /* s, winch lag */
    double dt;       /* s, sample period (set at start) */
    double follow;   /* 1 - exp(-dt / tau): the lag's step */
    lift_state x;    /* the state */
    int n_upper, upper[32];
} integral_lift;

static double limited(double step, double limit) { return step > limit ? limit : (step < -limit ? -limit : step); }

static int lift_start(void *self, const cdpr_sim *sim, double dt)
{
    integral_lift *c = self;
    const cdpr_model *m = cdpr_sim_model(sim);
    c->dt = dt;
    c->follow = c->tau > 0.0 ? 1.0 - exp(-dt / c->tau) : 1.0;
    c->n_upper = 0;
    for (int i = 0; i < m->n_cables && c->n_upper < 32; ++i)
        if (m->cables[i].def.role == CDPR_ROLE_UPPER) c->upper[c->n_upper++] = i;
    return c->n_upper > 0 ? 0 : 1;
}

static void lift_sample(void *self, cdpr_sim *sim, double t)
{
    (void)t;
    integral_lift *c = self;
    cdpr_signals *sig = cdpr_sim_signals(sim);
    const cdpr_est_output *e = &sig->estimate;
    if (sig->has_estimate && e->valid) { /* integrate; hold while the estimate cannot be trusted */
        double limit = c->v_max * c->dt, mean = 0.0;
        c->x.lift += limited(-c->ki * c->dt * e->ez, limit);
        for (int k = 0; k < c->n_upper; ++k) mean += e->dz_b[c->upper[k]] / c->n_upper;
        for (int k = 0; k < c->n_upper; ++k)
            c->x.tilt[k] += limited(-c->ki_t * c->dt * (e->dz_b[c->upper[k]] - mean), limit);
    }
    for (int k = 0; k < c->n_upper; ++k) {
        c->x.out[k] += c->follow * (-(c->x.lift + c->x.tilt[k]) - c->x.out[k]);
        sig->correction[c->upper[k]] = c->x.out[k];
    }
}

static size_t lift_state_size(const void *self) { (void)self; return sizeof(lift_state); }
static void *lift_state_of(void *self) { return &((integral_lift *)self)->x; }

static const cdpr_block_ops integral_lift_ops = {
    .name = "integral lift", .stage = CDPR_STAGE_CONTROL, .closes_loop = 1, .start = lift_start,
    .sample = lift_sample, .state_size = lift_state_size, .state = lift_state_of};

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

/* RMS of ez over the rows after the first 10 s (the controller's start-up), or -1 on failure. */
static double run(const char *duration, const cdpr_block *block)
{
    const char *sets[] = {duration, "control.enabled=false", "wind.enabled=false", "damper.enabled=false"};
    const char *yaml = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    if (cdpr_scenario_load_string("paper", yaml, strlen(yaml), sets, 4, &sc, diag, NULL) != CDPR_OK) return -1;
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    if (cdpr_model_create(&sc.robot, &m, err, sizeof err) != CDPR_OK ||
        cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err) != CDPR_OK)
        return -1;
    cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
    mods.blocks = block;
    mods.n_blocks = block ? 1 : 0;
    cdpr_sim *s = NULL;
    double rms = -1;
    if (cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, issue, NULL) == CDPR_OK) {
        const char *const *names;
        int nc = cdpr_sim_columns(s, &names), c_ez = -1;
        for (int k = 0; k < nc; ++k)
            if (strcmp(names[k], "ez") == 0) c_ez = k;
        double *row = malloc(sizeof(double) * (size_t)nc), sum = 0.0;
        long n = 0;
        cdpr_status st;
        while ((st = cdpr_sim_next_row(s, row)) == CDPR_OK)
            if (row[0] >= 10.0) {
                sum += row[c_ez] * row[c_ez];
                ++n;
            }
        if (st == CDPR_ERR_RANGE && n > 0) rms = sqrt(sum / (double)n);
        else fprintf(stderr, "custom_controller: %s\n", cdpr_sim_error(s));
        free(row);
        cdpr_sim_destroy(s);
    }
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return rms;
}

int main(int argc, char **argv)
{
    char duration[64];
    snprintf(duration, sizeof duration, "simulation.duration=%s", argc > 1 ? argv[1] : "60");
    integral_lift ctrl = {.ki = 0.5, .ki_t = 1.0, .v_max = 0.01, .tau = 0.05};
    cdpr_block block = {&integral_lift_ops, &ctrl};
    double open = run(duration, NULL), closed = run(duration, &block);
    if (open < 0 || closed < 0) return 1;
    printf("custom_controller: RMS vertical error after 10 s: %.3f mm without compensation, %.3f mm with the "
           "integral lift block (%.1fx smaller); final common lift %.2f mm\n",
           1e3 * open, 1e3 * closed, open / closed, 1e3 * ctrl.x.lift);
    return closed < open / 10.0 ? 0 : 1;
}

/* sim_loop.h — the sampled-data loop of a simulation: sense, estimate, filter, control (private). */
#ifndef CDPR_SIM_LOOP_H
#define CDPR_SIM_LOOP_H

#include "cdpr/control.h"
#include "cdpr/estimator.h"
#include "cdpr/filter.h"
#include "cdpr/sensors.h"
#include "cdpr/sim.h"

typedef struct cdpr_sim_loop {
    int control;             /* 1 = closed loop at the sample rate */
    int ideal;               /* ideal sensors */
    cdpr_sensors sensors;
    cdpr_estimator est;
    cdpr_controller ctrl;
    int n_upper;
    int upper[CDPR_CTRL_MAX_UPPER];
    cdpr_winch winch[CDPR_CTRL_MAX_UPPER];
    cdpr_filter fz;                          /* vertical channel block */
    cdpr_filter fb[CDPR_CTRL_MAX_UPPER];     /* attitude blocks, one per upper cable */
    cdpr_lowpass m_filter;                   /* display filter of the yaw torque (M_f of Fig. 9) */
    double rise[CDPR_SENSORS_MAX_CABLES];    /* true rise angles */
    double shift[CDPR_SENSORS_MAX_CABLES];   /* predicted lower anchor shifts from the measured tensions */
    cdpr_est_output out;                     /* last estimate */
    double dzb_filtered[CDPR_CTRL_MAX_CABLES];
    double ez_filtered;
    double yaw_torque, yaw_torque_f;         /* M and M_f, N*m */
    double sensitivity;                      /* m/N at the start */
    int m_started;                           /* the display filter was reset to the first M */
} cdpr_sim_loop;

struct cdpr_sim;
/* Builds the loop (always: the estimator observes even in open loop). Returns 0, or 1 after reporting. */
int cdpr_sim_loop_create(struct cdpr_sim *s, const cdpr_sim_modules *mods, cdpr_issue_fn fn, void *user);
/* One sample at time t (forces_fresh: the plant was just evaluated at this state and inputs): sense the true state, estimate, and (closed loop) filter, control and move the
 * winches, writing s->correction. Allocates nothing. */
void cdpr_sim_loop_sample(struct cdpr_sim *s, double t, int forces_fresh);
/* Reports a module's "field: message" error as section.field (the whole text under section otherwise); returns 1. */
int cdpr_sim_module_error(cdpr_issue_fn fn, void *user, const char *section, const char *err);
/* Extra output columns: their number, and names written to names (n entries, 32 chars each). */
int cdpr_sim_loop_columns(const struct cdpr_sim *s, char *names, int first);
/* Fills the loop's columns of a row. */
void cdpr_sim_loop_record(struct cdpr_sim *s, double t, double *row);

#endif

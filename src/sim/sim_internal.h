/* sim_internal.h — the mutable state of a simulation (private to src/sim). */
#ifndef CDPR_SIM_INTERNAL_H
#define CDPR_SIM_INTERNAL_H

#include "cdpr/plant.h"
#include "cdpr/sim.h"
#include "sim/integrator.h"

/* Commanded open-loop rest lengths along the trajectory, sampled on a uniform grid and
 * interpolated by cubic Hermite splines (C1 in time, exact node derivatives). */
typedef struct cdpr_rest_table {
    int n_cables;
    int n_nodes;
    double dt;
    double *l0;   /* n_nodes * n_cables, node-major */
    double *rate; /* n_nodes * n_cables */
} cdpr_rest_table;

/* The open-loop rest lengths of every cable at time t (baseline or pre-tensioned mode). Returns 0,
 * or -2 when the pre-tension distribution has a non-positive tension at that pose. */
int cdpr_rest_lengths_at(const cdpr_model *model, const cdpr_trajectory *traj, const cdpr_sim_def *def, double t,
                         double *l0);
cdpr_status cdpr_rest_table_build(cdpr_rest_table *tab, const cdpr_model *model, const cdpr_trajectory *traj,
                                  const cdpr_sim_def *def, double duration, cdpr_issue_fn fn, void *user);
/* l0 and rate (rate may be NULL) at time t; t is clamped to the table. No allocation. */
void cdpr_rest_table_eval(const cdpr_rest_table *tab, double t, double *l0, double *rate);
void cdpr_rest_table_free(cdpr_rest_table *tab);

struct cdpr_sim {
    const cdpr_model *model;
    const cdpr_trajectory *traj;
    cdpr_sim_def def;
    cdpr_output_def out;
    double duration;
    cdpr_rest_table table;
    double *correction;  /* controller rest-length change per cable, piecewise constant */
    double *held_l0;     /* open-loop rest lengths held at the last sample (sampled_inputs) */
    double *l0_now;      /* scratch: rest lengths in force at the last evaluation */
    double *l0_rate_now; /* scratch: their rates */
    cdpr_plant_work *work;
    cdpr_integrator *integ;
    cdpr_wind *wind; /* NULL = no wind */
    struct cdpr_sim_loop *loop; /* sense/estimate/control; NULL = nothing to observe */
    double y[CDPR_NY];
    double t;
    int sampled; /* 1 when the loop must stop at every sample instant */
    long sample_index, row_index, n_rows;
    int n_cols;
    const char **names;
    char *names_buf;
    cdpr_sim_stats stats;
    char err[256];
};

/* Fills the plant inputs in force at time t (rest lengths with corrections and rates, loads). */
void cdpr_sim_inputs_at(cdpr_sim *s, double t, cdpr_plant_inputs *in);

#endif

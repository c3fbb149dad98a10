/* view_internal.h — what view.c gathers from a run directory and view_page.c writes into the page. */
#ifndef CDPR_CLI_VIEW_INTERNAL_H
#define CDPR_CLI_VIEW_INTERNAL_H

#include "cdpr/catenary.h"
#include "cdpr/model.h"
#include "cdpr/scenario.h"
#include "view.h"

/* Interior points of a sagging cable's drawn shape (8 segments). */
enum { VIEW_SAG_POINTS = 7 };

/* Series of the side panel: e_z, e_roll, e_pitch, e_yaw. */
enum { VIEW_N_SERIES = 4 };

/* Columns of the time series that the page uses (indices; -1 when absent). */
typedef struct view_cols {
    int t, pose[6], ref[6], err[6];
    int *tension; /* n_cables */
    int *defl;    /* n_towers */
    int *rest;    /* n_cables: cable<i>_rest_length */
    int wind[3], damper;
} view_cols;

/* Heights (m above the foot) where a tower's deflection is recorded in each frame. */
typedef struct view_tower_plan {
    int n;      /* samples; the last is the top */
    int offset; /* index of the first in the frame's deflection block */
    double z[CDPR_MAX_CABLES_PER_TOWER + 4];
} view_tower_plan;

enum { VIEW_SOLID_CYLINDER = 0, VIEW_SOLID_BOX = 1, VIEW_SOLID_ANCHORS = 2 };

/* The platform as drawn: a solid in the platform frame. */
typedef struct view_solid {
    int kind;
    cdpr_vec3 center; /* m, platform frame */
    double radius;    /* m, cylinder */
    double size[3];   /* m, box sides (size[2]: the cylinder's height) */
} view_solid;

typedef struct view_data {
    char dir[4096], series[4200];
    int partial;
    cdpr_scenario sc;
    int sc_loaded;
    cdpr_model *model;
    int n_cols;
    char **names;
    view_cols c;
    long rows;
    /* frames: n_frames records of width doubles (layout in view.c's plan_frames) */
    long stride;
    int n_frames, width;
    int off_ref, off_err, off_tension, off_defl, off_wind, off_damper;
    int off_exit; /* with pulleys: 3 n_cables offsets of each rope's exit point from its entry point (else none) */
    int off_sag;  /* with sagging cables: per cable VIEW_SAG_POINTS pairs (f, dz) of its hanging shape (else none) */
    int has_sag;  /* 1 when a cable sags (sag: irvine) */
    cdpr_catenary_memory *sag_memory; /* n_cables: warm starts of the shapes' catenaries from frame to frame */
    double *sag_H;                    /* n_cables: the shapes' horizontal tensions (N), which load the towers */
    long sag_unsolved;                /* frames where a sagging cable's shape did not solve (drawn straight) */
    double *frames;
    view_tower_plan *towers;
    int n_samples;
    /* plots: per series, n_buckets minima and maxima */
    int n_buckets;
    double *bucket_min, *bucket_max;
    long *bucket_rows;
    /* over all rows */
    double tension_max, defl_max, err_pos_max, wind_max, defl_check, span;
    int has_damper_motion;
    double deflection_scale, error_scale;
    view_solid solid;
    cdpr_vec3 *lvec;   /* scratch: cable vectors */
    cdpr_vec3 *anchor; /* scratch: the platform's anchors (world) at the frame's pose */
    char *summary_json, *error_text;
} view_data;

/* Reads run directory dir. Returns 0, -1 (bad input, printed) or -2 (out of memory, printed). */
int view_load(view_data *d, const char *dir, const view_options *o, const char *who);
void view_data_free(view_data *d);
/* Index of the sample of a tower nearest to height h. */
int view_tower_sample_index(const view_tower_plan *tp, double h);
/* Writes the page. Returns 0 or -1. */
int view_write_page(FILE *f, const view_data *d);

#endif

/* cdpr/scenario.h — a complete experiment: robot, trajectory, simulation and output settings,
 * loaded from YAML with strict checking of every value, and written back as YAML.
 *
 * Every problem found while loading is reported as FILE:LINE:COL: field.path: message through
 * a caller-supplied callback; loading never aborts the process and never accepts junk.
 */
#ifndef CDPR_SCENARIO_H
#define CDPR_SCENARIO_H

#include <stddef.h>
#include <stdio.h>

#include "cdpr/export.h"
#include "cdpr/model.h"
#include "cdpr/sim.h"
#include "cdpr/status.h"
#include "cdpr/trajectory.h"
#include "cdpr/control.h"
#include "cdpr/estimator.h"
#include "cdpr/filter.h"
#include "cdpr/sensors.h"
#include "cdpr/wind.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Receives one diagnostic: file name, 1-based line and column (0 when unknown), dotted field
 *  path (may be empty) and message. */
typedef void (*cdpr_diag_fn)(void *user, const char *file, int line, int col, const char *path, const char *message);

/** The `sensors` section: the measuring chain of III.C. */
typedef struct cdpr_sensors_section {
    int ideal;              /**< 1 = noise-free, bias-free, unquantised sensors */
    cdpr_sensors_def def;   /**< noise model; n_cables and dt are set by the simulation */
} cdpr_sensors_section;

/** The `control` section: estimator, the two PID processes of III.D and the winches. */
typedef struct cdpr_control_section {
    int enabled;                    /**< 1 = closed loop; 0 = the estimator only observes */
    int observe;                    /**< open loop: 1 = run the estimator at the output rate (ez_est); 0 = not at all */
    cdpr_estimator_def estimator;   /**< eq. 8-17 settings (model and compliance set by the simulation) */
    cdpr_controller_def controller; /**< the processes' gains and limits (model and dt set by the simulation) */
    cdpr_winch_def winch;           /**< winch model of each upper cable */
} cdpr_control_section;

/** The `filter` section: the two-channel low-pass blocks of III.E. */
typedef struct cdpr_filter_section {
    int enabled;               /**< 1 = filter the errors before the controllers */
    cdpr_filter_def vertical;  /**< block on ez before the synchronized lifting */
    cdpr_filter_def attitude;  /**< block on each dz_b before the separate lifting */
} cdpr_filter_section;

/** A loaded scenario. All arrays are owned by the scenario (free with cdpr_scenario_free). */
typedef struct cdpr_scenario {
    char *source;                     /**< where it was loaded from (file name or "<embedded paper>") */
    cdpr_robot_def robot;             /**< robot; robot.towers/cables point into the arrays below */
    cdpr_tower_def *towers;           /**< owned towers */
    cdpr_cable_def *cables;           /**< owned cables */
    cdpr_trajectory_def trajectory;   /**< trajectory; .waypoints points into the array below */
    cdpr_vec3 *waypoints;             /**< owned waypoints */
    cdpr_sim_def simulation;          /**< numerical settings */
    cdpr_output_def output;           /**< output settings */
    cdpr_sensors_section sensors;     /**< sensors (III.C) */
    cdpr_control_section control;     /**< estimator and compensation (III.C-D) */
    cdpr_wind_def wind;               /**< wind pulsations (III.E) */
    cdpr_filter_section filter;       /**< filter blocks (III.E) */
    struct cdpr_scenario_marks *marks; /**< private: where each field path stood in the source */
} cdpr_scenario;

/** The simulation modules of a scenario (pointers into sc; valid while sc lives). */
CDPR_API cdpr_sim_modules cdpr_scenario_modules(const cdpr_scenario *sc);

/** The YAML text of the paper's scenario (examples/paper.yaml, embedded at build time). */
CDPR_API const char *cdpr_paper_scenario_yaml(void);

/** Loads a scenario (or a robot-only file, whose other sections take defaults) from a file,
 *  then applies overrides "dotted.path=value" in order. Returns CDPR_OK, or CDPR_ERR_INPUT after
 *  reporting every problem through diag, or CDPR_ERR_IO when the file cannot be read. */
CDPR_API cdpr_status cdpr_scenario_load_file(const char *path, const char *const *overrides, int n_overrides,
                                             cdpr_scenario *out, cdpr_diag_fn diag, void *user);
/** Same as cdpr_scenario_load_file for text in memory; name is used in the messages. */
CDPR_API cdpr_status cdpr_scenario_load_string(const char *name, const char *text, size_t length,
                                               const char *const *overrides, int n_overrides, cdpr_scenario *out,
                                               cdpr_diag_fn diag, void *user);
/** Writes every parameter of the scenario, defaults included, as YAML that loads back to the same values
 *  (doubles printed with 17 significant digits). */
CDPR_API cdpr_status cdpr_scenario_write_yaml(const cdpr_scenario *sc, FILE *out);
/** Where the value of a dotted field path (e.g. "trajectory.center", "robot.cables[2].area")
 *  stood in the source: returns 1 and sets line/col (1-based), or 0 if the field came from a
 *  default (then line/col are those of the nearest enclosing section that was written, or 0). */
CDPR_API int cdpr_scenario_locate(const cdpr_scenario *sc, const char *path, int *line, int *col);
/** Same as cdpr_scenario_locate, also giving the file the position refers to (the scenario's
 *  source, or "--set" for a value given by an override; the string lives as long as sc). */
CDPR_API int cdpr_scenario_locate_in(const cdpr_scenario *sc, const char *path, const char **file, int *line, int *col);
/** The name of cable i (0-based) as given in the file, or NULL if it has none; valid while sc lives. */
CDPR_API const char *cdpr_scenario_cable_name(const cdpr_scenario *sc, int i);
/** Writes the schema reference (every key: type, unit, default, meaning) as Markdown tables. */
CDPR_API void cdpr_scenario_write_schema(FILE *out);
/** Frees what the scenario owns and zeroes it. */
CDPR_API void cdpr_scenario_free(cdpr_scenario *sc);

#ifdef __cplusplus
}
#endif
#endif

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
#include "cdpr/model_error.h"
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

/** Largest magnitude (m) of any length or coordinate in a scenario file (keys in m): 100 km. No cable robot is
 *  larger, and squares of the numbers the model computes stay far from overflow. */
#define CDPR_SCENARIO_MAX_LENGTH 1e5
/** Largest magnitude (s) of any time in a scenario file (keys in s), the longest run: 1e7 s (116 days). */
#define CDPR_SCENARIO_MAX_TIME 1e7
/** Largest mass (kg) in a scenario file: a million tonnes. */
#define CDPR_SCENARIO_MAX_MASS 1e9
/** Largest moment of inertia (kg*m^2) in a scenario file: the inverse of an inertia tensor stays finite. */
#define CDPR_SCENARIO_MAX_INERTIA 1e20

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
    cdpr_model_error_def model_error; /**< the robot as built against the robot above (all zero = none) */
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

/** What a run of a scenario needs, built from it (cdpr_scenario_setup); free with cdpr_scenario_world_free. */
typedef struct cdpr_scenario_world {
    cdpr_model *model;     /**< the robot as built: the plant's (the file's robot changed by model_error) */
    cdpr_model *nominal;   /**< the robot of the file, which the blocks believe, when model_error is not zero; else NULL */
    cdpr_trajectory *traj; /**< the target motion */
    cdpr_sim *sim;         /**< the simulation (NULL when not asked for); it points into the model, the trajectory
                            *   and the scenario, which must outlive it */
} cdpr_scenario_world;

/** Builds the model, the trajectory and (with_sim != 0) the simulation of a loaded scenario, after the checks
 *  that need them: towers sharing a base or all on one line, cables of zero length at the start, time scales
 *  no integrator can follow (a stiffness, a damping or a mass far off), an initial state far from the
 *  target, a run longer than its tables allow (the wind record), a closed loop the robot cannot run. Every
 *  problem is reported through diag at the key it concerns, FILE:LINE:COL from the scenario's marks, all of
 *  them and not only the first. Returns CDPR_OK, or CDPR_ERR_INPUT (or CDPR_ERR_NOMEM) with *out empty. */
CDPR_API cdpr_status cdpr_scenario_setup(const cdpr_scenario *sc, int with_sim, cdpr_scenario_world *out,
                                         cdpr_diag_fn diag, void *user);
/** Same as cdpr_scenario_setup, with the caller's own blocks (cdpr/block.h) added to the simulation after the
 *  built-in ones (as cdpr_sim_modules.blocks). From this call on the simulation owns the blocks' instances,
 *  also when it fails or is not built: they are destroyed then. */
CDPR_API cdpr_status cdpr_scenario_setup_with(const cdpr_scenario *sc, int with_sim, int n_blocks,
                                              const cdpr_block *blocks, cdpr_scenario_world *out, cdpr_diag_fn diag,
                                              void *user);
/** Frees what cdpr_scenario_setup built and zeroes w (an empty world is fine). */
CDPR_API void cdpr_scenario_world_free(cdpr_scenario_world *w);

/** What a key of a scenario file holds (cdpr_scenario_keys). */
typedef enum cdpr_key_type {
    CDPR_KEY_NUMBER = 1, /**< a finite number */
    CDPR_KEY_INTEGER,    /**< an integer (int) */
    CDPR_KEY_SEED,       /**< an unsigned 64-bit integer */
    CDPR_KEY_BOOL,       /**< true or false */
    CDPR_KEY_CHOICE,     /**< one of a list of names */
    CDPR_KEY_VECTOR,     /**< a list of n numbers */
    CDPR_KEY_MATRIX,     /**< a 3x3 nested list of numbers (n = 9, row-major) */
    CDPR_KEY_NAME        /**< a label */
} cdpr_key_type;

/** One key of a scenario, as cdpr_scenario_keys reports it. The pointers are valid during the call. */
typedef struct cdpr_key_info {
    const char *path;     /**< dotted path with 1-based indices, as --set takes it: "robot.cables[2].E" */
    cdpr_key_type type;   /**< what it holds */
    int n;                /**< numbers in a vector or matrix, else 1 */
    const char *unit;     /**< SI unit, "" if none */
    const char *doc;      /**< one sentence */
    const double *value;  /**< numbers and vectors: the value in effect (n numbers); NULL for the other types
                           *   and for input alternatives that are not stored (diameter, outer_diameter, shape) */
    int alternative;      /**< 1: an input form that is converted while loading (diameter -> area, ...) */
    int given;            /**< 1: written in the file or by --set; 0: a default */
} cdpr_key_info;

/** Calls fn for every key of the scenario schema (sections, nested mappings, input alternatives), with the
 *  lists expanded for the entries sc holds (robot.towers[1].height ... robot.cables[8].E,
 *  trajectory.waypoints[1], ...), in the schema's order. Returns the number of keys. */
CDPR_API int cdpr_scenario_keys(const cdpr_scenario *sc, void (*fn)(void *user, const cdpr_key_info *key), void *user);
/** Kinds of node of a YAML document read by cdpr_yaml_read. */
typedef enum cdpr_yaml_kind { CDPR_YAML_SCALAR = 0, CDPR_YAML_MAP = 1, CDPR_YAML_LIST = 2 } cdpr_yaml_kind;

/** One node of a YAML document read by cdpr_yaml_read (owned by the document's root). */
typedef struct cdpr_yaml_node {
    cdpr_yaml_kind kind;                /**< scalar, mapping or list */
    int line, col;                      /**< 1-based position of the node's first character */
    int plain;                          /**< scalar written without quotes (only plain scalars are numbers) */
    const char *text;                   /**< scalar text, NUL-terminated (NULL for collections) */
    int n;                              /**< entries of a mapping or list */
    const struct cdpr_yaml_node *keys;  /**< mapping keys (n scalars, in source order, duplicates kept); NULL for lists */
    const struct cdpr_yaml_node *vals;  /**< mapping values or list items (n) */
} cdpr_yaml_node;

/** Reads one YAML document (a file other than a scenario, e.g. a study) with the scenario loader's
 *  strictness: aliases, anchors, tags, complex keys and a second document are refused, every problem
 *  reported through diag as name:line:col. Returns CDPR_OK with *root (NULL for an empty document; free
 *  with cdpr_yaml_free), CDPR_ERR_INPUT after reporting, or CDPR_ERR_NOMEM. */
CDPR_API cdpr_status cdpr_yaml_read(const char *name, const char *text, size_t length, cdpr_yaml_node **root,
                                    cdpr_diag_fn diag, void *user);
/** Frees a document read by cdpr_yaml_read (NULL is fine). */
CDPR_API void cdpr_yaml_free(cdpr_yaml_node *root);
/** Frees what the scenario owns and zeroes it. */
CDPR_API void cdpr_scenario_free(cdpr_scenario *sc);

#ifdef __cplusplus
}
#endif
#endif

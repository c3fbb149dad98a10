"""The C library, opened with cffi in ABI mode (no compiler at import): the declarations the package
uses, copied from include/cdpr/*.h, and a check of every struct layout against the library's own sizeof
(cdpr_ffi_sizeof), so that a header changed without this file fails at import, not with wrong numbers."""

import os

from cffi import FFI

CDEF = r"""
typedef struct cdpr_model cdpr_model;
typedef struct cdpr_sim cdpr_sim;
typedef struct cdpr_plant_work cdpr_plant_work;
typedef struct cdpr_distribution cdpr_distribution;
typedef struct cdpr_workspace cdpr_workspace;
typedef struct cdpr_ffi_scenario cdpr_ffi_scenario;
typedef struct cdpr_ffi_sim cdpr_ffi_sim;
typedef struct cdpr_sim_def cdpr_sim_def;

typedef struct cdpr_vec3 { double x, y, z; } cdpr_vec3;
typedef struct cdpr_pose { cdpr_vec3 p; double rpy[3]; } cdpr_pose;

typedef struct cdpr_fk_result {
    cdpr_pose pose; cdpr_pose estimate; double residual_rms; double residual_max; int iterations; int converged;
    int rank; double sigma_min; double sigma_max; int locally_unique; int other_solutions; cdpr_pose other;
    cdpr_vec3 box_lo, box_hi; int ambiguous;
} cdpr_fk_result;
typedef struct cdpr_fk_elastic_result {
    cdpr_pose pose; cdpr_pose estimate; double relative_residual; int stable; double min_stiffness_eigenvalue;
} cdpr_fk_elastic_result;
typedef struct cdpr_td_result {
    int status; int exists; int rank; double residual; double min_margin; int limiting_cable; int limiting_bound;
    double capacity_margin; int iterations; int sag_iterations; int sag_settled;
} cdpr_td_result;
typedef struct cdpr_distribution_def {
    int method; const double *f_min; const double *f_max; const double *reference; double moment_scale;
    double wrench_box[6];
} cdpr_distribution_def;
typedef struct cdpr_mode {
    double frequency_hz; double damped_frequency_hz; double damping_ratio; double shape[7]; double energy[7];
    double q_re[7]; double q_im[7]; double lambda_re, lambda_im; int dominant; int rigid_body; int overdamped;
} cdpr_mode;
typedef struct cdpr_linearisation {
    cdpr_pose pose; double relative_residual; int n_dof; double K[49]; double C[49]; double M[49];
    double K_asymmetry; int n_modes; cdpr_mode modes[7]; int stable;
} cdpr_linearisation;
typedef struct cdpr_linearise_def { int solve_equilibrium; int with_damper; } cdpr_linearise_def;
typedef struct cdpr_warning {
    char code[32]; int cable; int tower; double first_t; double last_t; long count; double duration; double extreme;
    char message[160];
} cdpr_warning;
typedef int (*cdpr_rest_length_fn)(void *user, cdpr_pose target, double *l0);
typedef struct cdpr_workspace_def {
    cdpr_distribution_def distribution; double ext_wrench[6]; cdpr_rest_length_fn rest_lengths; void *rest_user;
    int estimator; const void *estimator_def; double taut_tension; double max_sensitivity; int interference;
    double clearance; int threads;
} cdpr_workspace_def;
typedef struct cdpr_ws_point {
    cdpr_pose target; unsigned flags; double capacity_margin; double tension_margin; int limiting_cable;
    int limiting_bound; double error[6]; double compliant_margin; int compliant_cable; double tower_deflection;
    double lower_tension; double sensitivity; double estimator_error; unsigned estimator_flags;
    double cable_cable; double cable_platform; int contacts; int sag_iterations; int sag_settled;
    int sag_chords;
} cdpr_ws_point;

const char *cdpr_version(void);
const char *cdpr_build_commit(void);
const char *cdpr_status_string(int s);
int cdpr_format_double(char *buf, double v, int precision);

/* cdpr/ffi.h */
cdpr_ffi_scenario *cdpr_ffi_load(const char *file, const char *text, const char *name,
                                 const char *const *sets, int n_sets, char **messages);
void cdpr_ffi_scenario_free(cdpr_ffi_scenario *s);
void cdpr_ffi_free(void *p);
const cdpr_model *cdpr_ffi_model(const cdpr_ffi_scenario *s);
const char *cdpr_ffi_source(const cdpr_ffi_scenario *s);
int cdpr_ffi_n_cables(const cdpr_ffi_scenario *s);
int cdpr_ffi_n_towers(const cdpr_ffi_scenario *s);
int cdpr_ffi_cable_role(const cdpr_ffi_scenario *s, int i);
const char *cdpr_ffi_cable_name(const cdpr_ffi_scenario *s, int i);
void cdpr_ffi_cable_anchors(const cdpr_ffi_scenario *s, int i, double proximal[3], double distal[3]);
char *cdpr_ffi_resolved_yaml(const cdpr_ffi_scenario *s);
double cdpr_ffi_duration(const cdpr_ffi_scenario *s);
void cdpr_ffi_target(const cdpr_ffi_scenario *s, double t, double pose[6]);
int cdpr_ffi_rest_lengths(const cdpr_ffi_scenario *s, const double pose[6], double *l0);
int cdpr_ffi_rest_length_rule(void *user, cdpr_pose target, double *l0);
const cdpr_sim_def *cdpr_ffi_sim_def(const cdpr_ffi_scenario *s);
typedef int (*cdpr_ffi_block_fn)(void *user, int block, int event, double t, cdpr_sim *sim, double *state,
                                 double *values);
cdpr_ffi_sim *cdpr_ffi_sim_create(const cdpr_ffi_scenario *s, int n_blocks, const int *spec,
                                  const char *const *column_names, cdpr_ffi_block_fn fn, void *user,
                                  char **messages);
void cdpr_ffi_sim_free(cdpr_ffi_sim *s);
cdpr_sim *cdpr_ffi_sim_engine(cdpr_ffi_sim *s);
int cdpr_ffi_sim_n_columns(const cdpr_ffi_sim *s);
const char *cdpr_ffi_sim_column(const cdpr_ffi_sim *s, int k);
long cdpr_ffi_sim_rows(cdpr_ffi_sim *s, double *out, long ld, long first, long max);
int cdpr_ffi_sim_status(const cdpr_ffi_sim *s);
const char *cdpr_ffi_sim_message(const cdpr_ffi_sim *s);
char *cdpr_ffi_sim_summary_json(const cdpr_ffi_sim *s);
int cdpr_ffi_sim_reset(cdpr_ffi_sim *s);
int cdpr_ffi_sim_restore(cdpr_ffi_sim *s, const void *buf, size_t size);
double *cdpr_ffi_view(cdpr_sim *sim, const char *name, int *n);
int *cdpr_ffi_int_view(cdpr_sim *sim, const char *name);
void cdpr_ffi_sim_pose(const cdpr_ffi_sim *s, double pose[6]);
void cdpr_ffi_sim_stats(const cdpr_ffi_sim *s, double out[8]);
double *cdpr_ffi_block_state(cdpr_ffi_sim *s, int k);
double *cdpr_ffi_block_values(cdpr_ffi_sim *s, int k);
size_t cdpr_ffi_sizeof(const char *type);

/* cdpr/sim.h */
int cdpr_sim_step(cdpr_sim *sim);
int cdpr_sim_advance_to(cdpr_sim *sim, double t);
double cdpr_sim_time(const cdpr_sim *sim);
double cdpr_sim_duration(const cdpr_sim *sim);
long cdpr_sim_row_count(const cdpr_sim *sim);
int cdpr_sim_set_state(cdpr_sim *sim, const double *y);
size_t cdpr_sim_state_size(const cdpr_sim *sim);
int cdpr_sim_save(const cdpr_sim *sim, void *buf, size_t size);
int cdpr_sim_restore(cdpr_sim *sim, const void *buf, size_t size);
int cdpr_sim_warning_count(const cdpr_sim *sim);
const cdpr_warning *cdpr_sim_warning(const cdpr_sim *sim, int k);
long cdpr_sim_warnings_dropped(const cdpr_sim *sim);
const char *cdpr_sim_error(const cdpr_sim *sim);
double cdpr_sim_sample_period(const cdpr_sim *sim);
int cdpr_sim_closes_loop(const cdpr_sim *sim);
int cdpr_rest_lengths_for_pose(const cdpr_model *model, const cdpr_sim_def *def, cdpr_pose pose, double *l0);

/* cdpr/kinematics.h, fk.h, statics.h, distribution.h, modes.h, workspace.h */
void cdpr_cable_vectors(const cdpr_model *model, cdpr_pose pose, cdpr_vec3 *l, double *length);
void cdpr_structure_matrix(const cdpr_model *model, cdpr_pose pose, double *JT);
int cdpr_fk_rigid(const cdpr_model *model, const double *lengths, const cdpr_pose *guess, int search_others,
                  cdpr_fk_result *res);
int cdpr_fk_elastic(const cdpr_model *model, cdpr_plant_work *work, const double *rest_lengths, cdpr_vec3 ext_force,
                    cdpr_vec3 ext_moment, const cdpr_pose *guess, double *tension, cdpr_fk_elastic_result *res);
cdpr_plant_work *cdpr_plant_work_create(const cdpr_model *model);
void cdpr_plant_work_destroy(cdpr_plant_work *work);
int cdpr_static_residual(const cdpr_model *model, cdpr_plant_work *work, const double *rest_length,
                         cdpr_vec3 ext_force, cdpr_vec3 ext_moment, cdpr_pose pose, double res[6]);
int cdpr_static_stiffness(const cdpr_model *model, cdpr_plant_work *work, const double *rest_length,
                          cdpr_pose pose, double K[36]);
void cdpr_rest_lengths_for_tensions(const cdpr_model *model, cdpr_pose pose, const double *T, double *l0);
int cdpr_td_method_from_name(const char *name, int *out);
cdpr_distribution_def cdpr_default_distribution_def(void);
int cdpr_distribution_create(const cdpr_model *model, const cdpr_distribution_def *def, cdpr_distribution **out,
                             char *err, size_t err_size);
void cdpr_distribution_destroy(cdpr_distribution *d);
void cdpr_distribution_bounds(const cdpr_distribution *d, int i, double *f_min, double *f_max);
void cdpr_gravity_wrench(const cdpr_model *model, cdpr_pose pose, double w[6]);
void cdpr_distribution_solve(cdpr_distribution *d, cdpr_pose pose, const double w[6], int want_margin,
                             double *tension, cdpr_td_result *res);
cdpr_linearise_def cdpr_default_linearise_def(void);
int cdpr_linearise(const cdpr_model *model, cdpr_plant_work *work, const double *rest_lengths, cdpr_pose pose,
                   const cdpr_linearise_def *def, cdpr_linearisation *out);
const char *cdpr_mode_coordinate_name(int k);
cdpr_workspace_def cdpr_default_workspace_def(void);
int cdpr_workspace_create(const cdpr_model *model, const cdpr_workspace_def *def, cdpr_workspace **out,
                          char *err, size_t err_size);
void cdpr_workspace_destroy(cdpr_workspace *ws);
const char *cdpr_workspace_estimator_note(const cdpr_workspace *ws);
int cdpr_workspace_threads(const cdpr_workspace *ws);
int cdpr_workspace_eval(cdpr_workspace *ws, const cdpr_pose *targets, long n, cdpr_ws_point *out);
void cdpr_workspace_default_box(const cdpr_model *model, cdpr_vec3 *lo, cdpr_vec3 *hi);
"""

CHECKED_TYPES = ("cdpr_vec3", "cdpr_pose", "cdpr_fk_result", "cdpr_fk_elastic_result", "cdpr_td_result",
                 "cdpr_distribution_def", "cdpr_linearisation", "cdpr_linearise_def", "cdpr_mode", "cdpr_warning",
                 "cdpr_ws_point", "cdpr_workspace_def")

ffi = FFI()
ffi.cdef(CDEF)


def _candidates():
    env = os.environ.get("CDPR_LIBRARY")
    if env:
        return [env]
    out = []
    try:
        from . import _install  # written by `cmake --install`: where the library went
        out.append(_install.LIBRARY)
    except ImportError:
        pass
    out.append("libcdpr-io.so.0")  # the dynamic linker's search (ldconfig's cache, LD_LIBRARY_PATH)
    return out


def _open():
    errors = []
    for path in _candidates():
        try:
            return ffi.dlopen(path), path
        except OSError as e:
            errors.append(f"{path}: {e}")
    raise ImportError("cdpr: cannot open the C library libcdpr-io (build and install it: bash scripts/bootstrap.sh; "
                      "or set CDPR_LIBRARY to build/libcdpr-io.so):\n  " + "\n  ".join(errors))


lib, LIBRARY_PATH = _open()

for _t in CHECKED_TYPES:
    _c = lib.cdpr_ffi_sizeof(_t.encode())
    if _c != ffi.sizeof(_t):
        raise ImportError(f"cdpr: {_t} is {_c} bytes in {LIBRARY_PATH} but {ffi.sizeof(_t)} in cdpr/_ffi.py: "
                          "the package and the library are from different versions")

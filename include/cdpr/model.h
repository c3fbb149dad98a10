/* cdpr/model.h — the robot: towers, cables, platform, damper. Definitions and the immutable model.
 *
 * A cdpr_robot_def is what a user (or the YAML loader) fills in, starting from the defaults
 * below; cdpr_model_create validates it and builds a const cdpr_model that every simulation,
 * estimator and controller reads and none writes. Units are SI; frames are those of cdpr/math.h.
 */
#ifndef CDPR_MODEL_H
#define CDPR_MODEL_H

#include <stddef.h>

#include "cdpr/cable.h"
#include "cdpr/export.h"
#include "cdpr/math.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most cables that may hang on one tower (the tower solve uses a fixed-size dense system). */
#define CDPR_MAX_CABLES_PER_TOWER 16

/** A tower: a vertical uniform cantilever (Bernoulli beam) clamped at its base (eq. 7). */
typedef struct cdpr_tower_def {
    cdpr_vec3 base;        /**< m, world position of the clamped foot; typical (10, 10, 0) */
    double height;         /**< m, free length L of the beam; paper 15 */
    double E;              /**< Pa, Young's modulus; steel 200e9 */
    double I;              /**< m^4, second moment of area; 0 = derive from the tube below */
    double outer_diameter; /**< m, circular tube outer diameter (used when I == 0); typical 0.6 */
    double wall;           /**< m, tube wall thickness (used when I == 0); typical 0.012 */
    int rigid;             /**< 1 = the tower does not bend (reference case for tests) */
} cdpr_tower_def;

/** What a cable is for; the estimator uses LOWER cables, the compensation drives UPPER ones. */
typedef enum cdpr_cable_role { CDPR_ROLE_OTHER = 0, CDPR_ROLE_UPPER = 1, CDPR_ROLE_LOWER = 2 } cdpr_cable_role;

/** How a cable's weight is modelled. */
typedef enum cdpr_sag_model {
    CDPR_SAG_NONE = 0,  /**< the paper's massless straight cable (eq. 1-4) */
    CDPR_SAG_IRVINE = 1 /**< Irvine's elastic catenary under the rope's weight (cdpr/catenary.h) */
} cdpr_sag_model;

/** A swivel pulley at a cable's proximal anchor, and the winch the rope runs to (docs/model.md, "Pulleys"). The
 *  cable's proximal anchor (tower + height, or point) is then the pulley's entry point: where the swivel axis meets
 *  the rope's centre line as it reaches the pulley from the winch. */
typedef struct cdpr_pulley_def {
    int enabled;     /**< 1 = the proximal anchor is a swivel pulley; 0 = a point anchor (the paper's) */
    double radius;   /**< m, radius r of the rope's centre line on the pulley; typical 0.1-0.3 */
    cdpr_vec3 axis;  /**< swivel axis (world; any length, normalised by the model), pointing from the winch's side into
                          the pulley: the rope enters the pulley travelling along it; default (0, 0, 1), up the tower */
    cdpr_vec3 winch; /**< m, world point where the rope leaves the winch drum (fixed to the ground) */
} cdpr_pulley_def;

/** A cable from a proximal anchor (on a tower or a fixed world point) to a platform anchor. */
typedef struct cdpr_cable_def {
    int tower;            /**< index of the tower holding the proximal anchor, or -1 for a fixed point */
    double height;        /**< m, height of the proximal anchor above the tower base (tower anchor) */
    cdpr_vec3 point;      /**< m, world position of a fixed proximal anchor (tower == -1) */
    cdpr_vec3 distal;     /**< m, distal anchor b_i in the platform frame */
    double E;             /**< Pa, Young's modulus; Dyneema 130e9 */
    double eta;           /**< Pa*s, dynamic viscosity of the cable material (eq. 4) */
    double area;          /**< m^2, cross-section S; 12 mm rope ~ 1.131e-4 */
    double act_a;         /**< activation coefficient a of eq. 3 (dimensionless) */
    double act_b;         /**< 1/m, activation coefficient b of eq. 3 */
    double f_min;         /**< N, lowest admissible tension (for checks); 0 = none */
    double f_max;         /**< N, highest admissible tension (for checks); 0 = none */
    cdpr_cable_role role; /**< upper / lower / other */
    cdpr_sag_model sag;   /**< none (massless, straight) or irvine (hangs under its weight) */
    double density;       /**< kg/m^3 of the rope (weight per length density * area * g); Dyneema 975 */
    cdpr_pulley_def pulley; /**< optional swivel pulley at the proximal anchor (disabled: a point anchor) */
} cdpr_cable_def;

/** The rigid platform. */
typedef struct cdpr_platform_def {
    double mass;       /**< kg; paper 350 */
    cdpr_vec3 com;     /**< m, centre of mass in the platform frame */
    cdpr_mat3 inertia; /**< kg*m^2, inertia tensor about the centre of mass, platform axes */
} cdpr_platform_def;

/** Passive torsional dynamic damper co-axial with the platform's z axis (eq. 18). */
typedef struct cdpr_damper_def {
    int enabled;               /**< 0 = no damper (its two states stay at zero) */
    double inertia;            /**< kg*m^2, J_d about the common axis; paper 4 */
    double mass;               /**< kg, m_d, added to the platform's mass; paper 50 */
    double stiffness;          /**< N*m/rad, c_d; paper 3.0728 */
    double damping;            /**< N*m*s/rad, b_d; paper 0.6171 */
    double transverse_inertia; /**< kg*m^2, about axes normal to z through the CoM, added to the platform's */
} cdpr_damper_def;

/** How tower bending enters the cables (section III.B; docs/model.md). */
typedef enum cdpr_tower_coupling {
    /** The paper: the cable's elongation equals the anchor's horizontal deflection along the
     *  horizontal direction of the cable (eq. 7's dx for a single cable). Not derivable from an energy
     *  when a tower carries several cables (its stiffness is not symmetric). */
    CDPR_TOWER_PAPER = 0,
    /** First order geometry: the anchor displacement projected on the cable's unit vector; the force on
     *  the platform along the undeformed cable. */
    CDPR_TOWER_PROJECTED = 1,
    /** From one energy (the default): the cable's stretch is its length to the displaced anchor to first
     *  order, L + u . d, and the tower stores 1/2 d^T C^-1 d; the force on the platform is the gradient,
     *  T (u + (d - (u . d) u) / L). Forces and stiffness are reciprocal (symmetric) by construction. */
    CDPR_TOWER_RECIPROCAL = 2
} cdpr_tower_coupling;

/** Everything that defines a robot. Arrays are owned by the caller; the model copies them. */
typedef struct cdpr_robot_def {
    int n_towers;                 /**< number of towers (0 allowed: fixed anchors only) */
    const cdpr_tower_def *towers; /**< n_towers entries */
    int n_cables;                 /**< number of cables, at least 1 */
    const cdpr_cable_def *cables; /**< n_cables entries */
    cdpr_platform_def platform;   /**< the platform */
    cdpr_damper_def damper;       /**< optional torsional damper */
    cdpr_vec3 gravity;            /**< m/s^2; (0, 0, -9.81) */
    double damping_linear;        /**< N*s/m, media damping of the translation (D of eq. 5) */
    double damping_angular;       /**< N*m*s/rad, media damping of the rotation (D of eq. 5) */
    cdpr_tower_coupling tower_coupling; /**< how tower deflection becomes cable elongation */
} cdpr_robot_def;

/** Defaults: an empty robot, standard gravity, no damping, reciprocal coupling. */
CDPR_API cdpr_robot_def cdpr_default_robot_def(void);
/** Defaults for one tower: 15 m steel tube, 0.6 m x 12 mm. */
CDPR_API cdpr_tower_def cdpr_default_tower_def(void);
/** Defaults for one cable: 12 mm Dyneema, the activation and viscosity of examples/paper.yaml. */
CDPR_API cdpr_cable_def cdpr_default_cable_def(void);
/** Defaults for the damper: the paper's values, disabled. */
CDPR_API cdpr_damper_def cdpr_default_damper_def(void);

/** Eq. 7 generalised (Bernoulli cantilever clamped at its base): the deflection (m) at height z of a
 *  tower of bending stiffness EI (N*m^2) per N of horizontal load at height a (both from the base), the
 *  influence coefficient in m/N; z = a = L gives eq. 7's L^3 / (3 E I). Symmetric in z and a (Maxwell). */
CDPR_API double cdpr_cantilever_influence(double EI, double z, double a);

/** Second moment of area (m^4) of a circular tube. */
CDPR_API double cdpr_tube_second_moment(double outer_diameter, double wall);
/** Inertia tensor of a solid cylinder of axis z (radius, height) about its centre. */
CDPR_API cdpr_mat3 cdpr_cylinder_inertia(double mass, double radius, double height);
/** Inertia tensor of a solid box (sides along x, y, z) about its centre. */
CDPR_API cdpr_mat3 cdpr_box_inertia(double mass, double sx, double sy, double sz);

/** Receives one problem of a definition: a dotted field path (e.g. "robot.cables[2].area") and a message. */
typedef void (*cdpr_issue_fn)(void *user, const char *path, const char *message);

/** Checks a robot definition for unphysical or inconsistent values; reports each problem
 *  through fn (may be NULL) under the path prefix (e.g. "robot") and returns their number. */
CDPR_API int cdpr_robot_validate(const cdpr_robot_def *def, const char *prefix, cdpr_issue_fn fn, void *user);

/** One tower of a built model. */
typedef struct cdpr_tower {
    cdpr_tower_def def; /**< the definition as given */
    double EI;          /**< N*m^2, bending stiffness (infinite for a rigid tower) */
    int n_cables;       /**< cables hanging on this tower */
    int cables[CDPR_MAX_CABLES_PER_TOWER]; /**< their indices */
    /** m/N, influence[a*CDPR_MAX_CABLES_PER_TOWER + b]: deflection at cable a's anchor per N of
     *  horizontal load at cable b's anchor (cantilever formula, docs/model.md) */
    double influence[CDPR_MAX_CABLES_PER_TOWER * CDPR_MAX_CABLES_PER_TOWER];
    double tip_influence[CDPR_MAX_CABLES_PER_TOWER]; /**< m/N, deflection of the free end per N at cable b's anchor */
    int has_sag;        /**< 1 when a cable on this tower sags (its tower solve is the catenary's) */
    int has_pulley;     /**< 1 when a cable on this tower runs over a swivel pulley */
} cdpr_tower;

/** One cable of a built model. */
typedef struct cdpr_cable {
    cdpr_cable_def def;  /**< the definition as given */
    cdpr_cable_law law;  /**< ES, etaS, a, b */
    cdpr_vec3 proximal;  /**< m, world position of the undeformed proximal anchor a_i */
    cdpr_vec3 distal_c;  /**< m, distal anchor relative to the centre of mass, platform frame */
    double weight;       /**< N/m, weight per rest length of a sagging cable, density * area * g (0 for sag none) */
    int has_pulley;      /**< 1 when the proximal anchor is a swivel pulley (def.pulley) */
    cdpr_vec3 swivel_axis; /**< unit swivel axis of the pulley (world) */
    cdpr_vec3 swivel_ref;  /**< unit vector normal to the axis: where the swivel angle is zero */
} cdpr_cable;

/** The immutable robot model. Create with cdpr_model_create, free with cdpr_model_destroy. */
typedef struct cdpr_model {
    int n_towers;          /**< number of towers */
    int n_cables;          /**< number of cables */
    cdpr_tower *towers;    /**< n_towers towers, owned by the model */
    cdpr_cable *cables;    /**< n_cables cables, owned by the model */
    cdpr_platform_def platform; /**< the platform as defined (without the damper) */
    cdpr_damper_def damper;     /**< the damper (enabled or not) */
    double mass;           /**< kg, platform + damper mass */
    cdpr_mat3 inertia;     /**< kg*m^2, platform + damper transverse inertia, about the CoM, body axes */
    cdpr_mat3 inertia_inv; /**< its inverse */
    cdpr_vec3 gravity;     /**< m/s^2 */
    double damping_linear, damping_angular; /**< media damping (eq. 5's D) */
    cdpr_tower_coupling tower_coupling;     /**< see cdpr_tower_coupling */
    int n_sag;             /**< number of cables with sag irvine */
    int n_pulleys;         /**< number of cables whose proximal anchor is a swivel pulley */
} cdpr_model;

/** Validates def and builds a model (allocated; the caller owns it). On failure returns
 *  CDPR_ERR_INPUT and writes the first problem ("path: message") into err. */
CDPR_API cdpr_status cdpr_model_create(const cdpr_robot_def *def, cdpr_model **out, char *err, size_t err_size);
/** Frees a model (NULL is fine). */
CDPR_API void cdpr_model_destroy(cdpr_model *model);

/** The number of cables of a role. */
CDPR_API int cdpr_model_count_role(const cdpr_model *model, cdpr_cable_role role);

#ifdef __cplusplus
}
#endif
#endif

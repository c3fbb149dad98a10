/* test_scenario.c — the strict YAML scenario loader, overrides, source positions and the resolved writer.
 *
 * Expected positions are counted by hand from the literal texts below (line:col, 1-based); the
 * paper's values are recomputed here from the formulas of the paper and of mechanics.
 */
#include "cdpr_test.h"

#include <stdlib.h>
#include <string.h>

#include "cdpr/scenario.h"

/* ---- collecting diagnostics ---- */

typedef struct diag_log {
    char text[64][600];
    int n;
} diag_log;

static void collect(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    diag_log *log = user;
    if (log->n < 64) snprintf(log->text[log->n++], sizeof log->text[0], "%s:%d:%d: %s: %s", file, line, col, path, message);
}

static void dump(const diag_log *log)
{
    for (int i = 0; i < log->n; ++i) print_message("  %s\n", log->text[i]);
}

/* Asserts that one diagnostic starts with prefix ("file:line:col: path: ...") and contains needle. */
static void expect_diag(const diag_log *log, const char *prefix, const char *needle)
{
    for (int i = 0; i < log->n; ++i)
        if (strncmp(log->text[i], prefix, strlen(prefix)) == 0 && strstr(log->text[i], needle)) return;
    print_error("no diagnostic '%s ... %s' among:\n", prefix, needle);
    dump(log);
    fail();
}

static cdpr_status load(const char *text, const char *const *ov, int n_ov, cdpr_scenario *sc, diag_log *log)
{
    memset(log, 0, sizeof *log);
    return cdpr_scenario_load_string("t.yaml", text, strlen(text), ov, n_ov, sc, collect, log);
}

/* Loads text that must fail and checks one of its diagnostics. */
static void expect_fail(const char *text, const char *prefix, const char *needle)
{
    cdpr_scenario sc;
    diag_log log;
    cdpr_status st = load(text, NULL, 0, &sc, &log);
    if (st != CDPR_ERR_INPUT) {
        print_error("loading succeeded (status %d) for:\n%s\n", st, text);
        fail();
    }
    expect_diag(&log, prefix, needle);
    assert_null(sc.cables); /* a failed load owns nothing */
}

/* A small valid scenario; tests splice bad lines into it. */
#define TOWER1 "    - {base: [0, 0, 0], height: 10, I: 1e-4}\n"
#define TOWER2 "    - {base: [4, 0, 0], height: 10, I: 1e-4}\n"
#define PLATFORM "  platform: {mass: 10, inertia: [1, 1, 1]}\n"
#define CABLE1 "    - {tower: 1, height: 9, distal: [0, 0, 0]}\n"
#define CABLE2 "    - {tower: 2, height: 9, distal: [0, 0, 0]}\n"

/* ---- the paper's scenario ---- */

static double pi(void) { return 4.0 * atan(1.0); }

static void test_paper_values(void **state)
{
    (void)state;
    cdpr_scenario sc;
    diag_log log;
    assert_int_equal(load(cdpr_paper_scenario_yaml(), NULL, 0, &sc, &log), CDPR_OK);
    assert_int_equal(log.n, 0);
    const cdpr_robot_def *r = &sc.robot;
    assert_int_equal(r->n_towers, 4);
    assert_int_equal(r->n_cables, 8);
    const double bx[4] = {-10, 10, 10, -10}, by[4] = {-10, -10, 10, 10};
    /* tube 0.6 m x 12 mm: I = pi/64 (D^4 - d^4), d = 0.576 */
    double I = pi() / 64.0 * (pow(0.6, 4) - pow(0.576, 4));
    for (int j = 0; j < 4; ++j) {
        assert_true(r->towers[j].base.x == bx[j] && r->towers[j].base.y == by[j] && r->towers[j].base.z == 0.0);
        assert_true(r->towers[j].height == 15.0);
        assert_true(r->towers[j].E == 200e9);
        assert_rel(r->towers[j].I, I, 1e-14);
        assert_rel(r->towers[j].I, 9.5841577419261e-4, 1e-12);
        assert_false(r->towers[j].rigid);
        assert_true(r->towers[j].outer_diameter == 0.0); /* normalised to I */
    }
    /* distance of neighbour towers c = d = 20 m (section IV) */
    assert_near(r->towers[1].base.x - r->towers[0].base.x, 20.0, 0.0);
    assert_near(r->towers[3].base.y - r->towers[0].base.y, 20.0, 0.0);
    assert_true(r->platform.mass == 350.0);
    /* cylinder r = 0.4, h = 0.5: J_zz = m r^2 / 2 = 28 (the paper's J), J_xx = m (3 r^2 + h^2) / 12 */
    assert_near(r->platform.inertia.m[8], 28.0, 1e-12);
    assert_near(r->platform.inertia.m[0], 350.0 * (3 * 0.16 + 0.25) / 12.0, 1e-12);
    assert_near(r->platform.inertia.m[4], 21.291666666666668, 1e-12);
    assert_true(r->platform.inertia.m[1] == 0.0 && r->platform.inertia.m[5] == 0.0);
    assert_true(r->gravity.z == -9.81 && r->gravity.x == 0.0);
    assert_true(r->damping_linear == 10.0 && r->damping_angular == 2.0);
    assert_int_equal(r->tower_coupling, CDPR_TOWER_PAPER);
    const double s = 0.28284271247461906; /* 0.4 / sqrt(2) */
    assert_near(s * sqrt(2.0), 0.4, 1e-16);
    for (int i = 0; i < 8; ++i) {
        const cdpr_cable_def *c = &r->cables[i];
        int j = i % 4;
        assert_int_equal(c->tower, j);
        assert_int_equal(c->role, i < 4 ? CDPR_ROLE_UPPER : CDPR_ROLE_LOWER);
        assert_true(c->height == (i < 4 ? 15.0 : 4.25));
        /* the distal anchor is the rim corner facing the cable's tower; upper cables to the
         * bottom rim, lower cables to the top rim (crossed) */
        assert_true(c->distal.x == (bx[j] < 0 ? -s : s) && c->distal.y == (by[j] < 0 ? -s : s));
        assert_true(c->distal.z == (i < 4 ? -0.25 : 0.25));
        assert_true(c->E == 130e9 && c->eta == 1e8 && c->act_a == 5.0 && c->act_b == 2e5);
        assert_true(c->f_min == 0.0 && c->f_max == 20000.0);
        assert_rel(c->area, pi() * 0.006 * 0.006, 1e-15); /* 12 mm rope */
    }
    assert_string_equal(cdpr_scenario_cable_name(&sc, 0), "upper1");
    assert_string_equal(cdpr_scenario_cable_name(&sc, 7), "lower4");
    assert_null(cdpr_scenario_cable_name(&sc, 8));
    /* lower cables horizontal when the platform origin is at the 4 m target (III.C) */
    assert_near(r->cables[4].height - (4.0 + r->cables[4].distal.z), 0.0, 0.0);
    const cdpr_trajectory_def *t = &sc.trajectory;
    assert_int_equal(t->kind, CDPR_TRAJ_LEMNISCATE);
    assert_true(t->center.x == 0.0 && t->center.y == 0.0 && t->center.z == 4.0);
    assert_true(t->rpy[0] == 0.0 && t->rpy[1] == 0.0 && t->rpy[2] == 0.0);
    assert_true(t->radius_x == 4.0 && t->radius_y == 4.0 && t->laps == 1);
    assert_true(t->max_speed == 0.15 && t->max_accel == 0.05 && t->hold_start == 2.0 && t->hold_end == 5.0);
    const cdpr_sim_def *m = &sc.simulation;
    assert_true(m->duration == 0.0 && m->rtol == 1e-6 && m->atol == 1e-6 && m->sample_rate == 1000.0);
    assert_int_equal(m->method, CDPR_METHOD_AUTO);
    assert_int_equal(m->rest_mode, CDPR_REST_PRETENSION);
    assert_int_equal(m->sampled_inputs, 0);
    assert_true(m->pretension_upper == 2000.0 && m->pretension_lower == 2000.0 && m->pretension_other == 1000.0);
    assert_int_equal(m->initial_state_given, 0);
    assert_true(sc.output.rate == 100.0);
    assert_int_equal(sc.output.precision, 10);
    const cdpr_damper_def *d = &r->damper;
    /* the final configuration (Figs. 10-11): the paper's J_d and m_d, c_d and b_d tuned by Den Hartog
     * to this robot's yaw mode; compensation, filters and wind on */
    assert_int_equal(d->enabled, 1);
    assert_true(d->inertia == 4.0 && d->mass == 50.0 && d->stiffness == 391.417 && d->damping == 17.1337);
    assert_int_equal(sc.control.enabled, 1);
    assert_int_equal(sc.filter.enabled, 1);
    assert_int_equal(sc.filter.vertical.enabled, 1);
    assert_int_equal(sc.wind.enabled, 1);
    assert_true(sc.wind.seed == 1 && sc.wind.mean_speed == 5.0 && sc.wind.cutoff_hz == 2.0);
    assert_int_equal(sc.sensors.ideal, 0);
    /* J_d = m_d r^2 / 2 = 50 * 0.16 / 2 = 4 for r = 0.4 m; transverse (3 r^2 + h^2) m / 12 with h = 0.2 */
    assert_near(d->transverse_inertia, 50.0 * (3 * 0.16 + 0.04) / 12.0, 1e-15);
    assert_near(0.5 * d->mass * 0.16, d->inertia, 1e-15);
    assert_string_equal(sc.source, "t.yaml");
    cdpr_scenario_free(&sc);
    assert_null(sc.towers);
}

/* Line and column (1-based) of the first occurrence of needle in text, counted independently. */
static void position_of(const char *text, const char *needle, int *line, int *col)
{
    const char *at = strstr(text, needle);
    assert_non_null(at);
    *line = 1;
    const char *bol = text;
    for (const char *p = text; p < at; ++p)
        if (*p == '\n') { (*line)++; bol = p + 1; }
    *col = (int)(at - bol) + 1;
}

static void test_locate(void **state)
{
    (void)state;
    cdpr_scenario sc;
    diag_log log;
    const char *text = cdpr_paper_scenario_yaml();
    assert_int_equal(load(text, NULL, 0, &sc, &log), CDPR_OK);
    int line, col, l2, c2;
    assert_int_equal(cdpr_scenario_locate(&sc, "trajectory.center", &line, &col), 1);
    position_of(text, "[0, 0, 4]", &l2, &c2);
    assert_int_equal(line, l2);
    assert_int_equal(col, c2);
    /* cable 3's area came from cable_defaults.diameter */
    assert_int_equal(cdpr_scenario_locate(&sc, "robot.cables[3].area", &line, &col), 1);
    position_of(text, "diameter: 0.012", &l2, &c2);
    assert_int_equal(line, l2);
    assert_int_equal(col, c2 + 10);
    /* the damper's fields, as the robot's validation names them */
    assert_int_equal(cdpr_scenario_locate(&sc, "robot.damper.mass", &line, &col), 1);
    position_of(text, "mass: 50", &l2, &c2);
    assert_int_equal(line, l2);
    assert_int_equal(col, c2 + 6);
    /* a default: the nearest written parent */
    assert_int_equal(cdpr_scenario_locate(&sc, "simulation.initial_state.pose", &line, &col), 0);
    position_of(text, "  duration: 0", &l2, &c2);
    assert_int_equal(line, l2);
    assert_int_equal(col, 3);
    assert_int_equal(cdpr_scenario_locate(&sc, "robot.towers[2].base[3]", &line, &col), 0);
    position_of(text, "[10, -10, 0]", &l2, &c2);
    assert_int_equal(line, l2);
    assert_int_equal(col, c2);
    /* the trajectory's validation names the orientation by its struct field, rpy */
    assert_int_equal(cdpr_scenario_locate(&sc, "trajectory.rpy", &line, &col), 1);
    position_of(text, "orientation: [0, 0, 0]", &l2, &c2);
    assert_int_equal(line, l2);
    assert_int_equal(col, c2 + 13);
    const char *file = NULL;
    assert_int_equal(cdpr_scenario_locate_in(&sc, "nothing.here", &file, &line, &col), 0);
    assert_int_equal(line, 0);
    assert_string_equal(file, "t.yaml");
    cdpr_scenario_free(&sc);
}

/* ---- bad inputs: each class, its position and path ---- */

static void test_unknown_key(void **state)
{
    (void)state;
    expect_fail("robot:\n  towers:\n" TOWER1 "  platform: {mass: 10, inertia: [1, 1, 1], masss: 3}\n  cables:\n" CABLE1,
                "t.yaml:4:44: robot.platform.masss: ", "unknown key 'masss' (did you mean 'mass'?); allowed keys: mass, com, inertia, shape");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "sensor: {}\n", "t.yaml:7:1: sensor: ",
                "allowed keys: robot, trajectory, simulation, output, damper");
}

static void test_wrong_type(void **state)
{
    (void)state;
    expect_fail("robot:\n  towers: {base: [0, 0, 0]}\n" PLATFORM "  cables:\n" CABLE1, "t.yaml:2:11: robot.towers: ",
                "expected a list of towers (mappings), got a mapping");
    expect_fail("robot:\n  towers:\n" TOWER1 "  platform: [10]\n  cables:\n" CABLE1, "t.yaml:4:13: robot.platform: ",
                "expected a mapping with keys mass, com, inertia, shape; got a list");
    expect_fail("robot:\n  gravity: 9.81\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1, "t.yaml:2:12: robot.gravity: ",
                "expected a list of 3 numbers [x, y, z], got a scalar");
    expect_fail("robot:\n  gravity: [0, -9.81]\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1,
                "t.yaml:2:12: robot.gravity: ", "expected a list of 3 numbers [x, y, z], got 2 numbers");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "trajectory: {laps: 2.5}\n",
                "t.yaml:7:20: trajectory.laps: ", "expected an integer, got '2.5'");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "simulation: {sampled_inputs: yes}\n",
                "t.yaml:7:30: simulation.sampled_inputs: ", "expected true or false, got 'yes'");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "output: {rate: \"100\"}\n",
                "t.yaml:7:16: output.rate: ", "expected a number, got the quoted string \"100\"");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n    - {tower: 2.5, height: 9, distal: [0, 0, 0]}\n",
                "t.yaml:6:15: robot.cables[1].tower: ", "expected an integer, got '2.5'");
}

static void test_junk_numbers(void **state)
{
    (void)state;
    /* the value of mass sits at column 20 of line 4 */
    const char *bad[] = {"12.5kg", "0x10", "1e", ".5.", ".inf", "nan", "-.inf", "1e999", "1_000", "~"};
    const char *why[] = {"unexpected 'kg' after '12.5' (values are plain SI numbers, no units)",
                         "hexadecimal numbers are not allowed",
                         "unexpected 'e' after '1'",
                         "unexpected '.' after '.5'",
                         "'.inf' is not allowed: values must be finite",
                         "'nan' is not allowed: values must be finite",
                         "'-.inf' is not allowed",
                         "'1e999' is not a finite decimal number",
                         "unexpected '_000' after '1'",
                         "expected a number, got an empty value"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        char text[512];
        snprintf(text, sizeof text, "robot:\n  towers:\n" TOWER1 "  platform: {mass: %s, inertia: [1, 1, 1]}\n  cables:\n" CABLE1,
                 bad[k]);
        expect_fail(text, "t.yaml:4:20: robot.platform.mass: ", why[k]);
    }
    expect_fail("robot:\n  towers:\n" TOWER1 "  platform: {mass: , inertia: [1, 1, 1]}\n  cables:\n" CABLE1,
                "t.yaml:4:", "robot.platform.mass: expected a number, got an empty value");
}

static void test_missing_and_duplicate(void **state)
{
    (void)state;
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n    - {tower: 1, height: 9}\n",
                "t.yaml:6:7: robot.cables[1].distal: ", "missing required key 'distal'");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM, "t.yaml:2:3: robot.cables: ", "missing required key 'cables'");
    expect_fail("trajectory: {kind: hold}\n", "t.yaml:1:1: robot: ", "missing required section 'robot'");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n    - {tower: 1, distal: [0, 0, 0]}\n",
                "t.yaml:6:7: robot.cables[1].height: ", "missing required key 'height'");
    expect_fail("robot:\n  towers:\n    - {base: [0, 0, 0], height: 10}\n" PLATFORM "  cables:\n" CABLE1,
                "t.yaml:3:7: robot.towers[1].I: ", "give I, outer_diameter + wall, or rigid: true");
    expect_fail("robot:\n  towers:\n" TOWER1 "  platform: {mass: 10}\n  cables:\n" CABLE1, "t.yaml:4:13: robot.platform.inertia: ",
                "give inertia or shape");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "trajectory:\n  max_speed: 0.1\n  max_speed: 0.2\n",
                "t.yaml:9:3: trajectory.max_speed: ", "duplicate key 'max_speed' (first given at line 8, column 3)");
    expect_fail("robot:\n  towers:\n" TOWER1 "  platform: {mass: 10, inertia: [1, 1, 1], shape: {type: box, size: [1, 1, 1]}}\n  cables:\n" CABLE1,
                "t.yaml:4:51: robot.platform.shape: ", "give either inertia or shape, not both");
}

static void test_physics_checks(void **state)
{
    (void)state;
    /* non-positive mass: found by cdpr_robot_validate, placed at the value */
    expect_fail("robot:\n  towers:\n" TOWER1 "  platform: {mass: -350, inertia: [1, 1, 1]}\n  cables:\n" CABLE1,
                "t.yaml:4:20: robot.platform.mass: ", "must be positive, in kg (got -350)");
    /* zero area in the cable's own keys, and from cable_defaults (reported once, at the default) */
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "    - {tower: 1, height: 8, distal: [1, 0, 0], area: 0}\n",
                "t.yaml:7:54: robot.cables[2].area: ", "cross-section must be positive");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cable_defaults:\n    area: 0\n  cables:\n" CABLE1,
                "t.yaml:6:11: robot.cable_defaults.area: ", "cross-section must be positive");
    /* coincident anchors: cable 2 repeats cable 1 */
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 CABLE1, "t.yaml:7:37: robot.cables[2].distal: ",
                "coincides with cable 1 at both ends");
    /* tower index out of range: 3 of 2, and 0 */
    expect_fail("robot:\n  towers:\n" TOWER1 TOWER2 PLATFORM "  cables:\n    - {tower: 3, height: 9, distal: [0, 0, 0]}\n",
                "t.yaml:7:15: robot.cables[1].tower: ", "no tower 3 (the robot has 2)");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n    - {tower: 0, height: 9, distal: [0, 0, 0]}\n",
                "t.yaml:6:15: robot.cables[1].tower: ", "towers are numbered from 1");
    /* the damper section is validated as robot.damper and reported as damper */
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "damper:\n  inertia: 0\n",
                "t.yaml:8:12: damper.inertia: ", "must be positive");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "output: {precision: 30}\n",
                "t.yaml:7:21: output.precision: ", "between 1 and 17");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "simulation: {rtol: 2}\n",
                "t.yaml:7:20: simulation.rtol: ", "must lie in [1e-12, 1)");
}

static void test_bad_enum(void **state)
{
    (void)state;
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "trajectory: {kind: circle}\n",
                "t.yaml:7:20: trajectory.kind: ", "unknown value 'circle' (allowed: hold, polyline, ellipse, lemniscate)");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n    - {tower: 1, height: 9, distal: [0, 0, 0], role: top}\n",
                "t.yaml:6:54: robot.cables[1].role: ", "unknown value 'top' (allowed: upper, lower, other)");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "simulation: {method: ode45}\n",
                "t.yaml:7:22: simulation.method: ", "(allowed: dp45, dirk, bdf, arkode-dp45, rk43, auto)");
}

static void test_document_errors(void **state)
{
    (void)state;
    expect_fail("robot:\n  gravity: [0, 0, -9.81\n  towers: []\n", "t.yaml:3:9: : ", "YAML syntax error: did not find expected ',' or ']'");
    expect_fail("", "t.yaml:1:1: : ", "empty document");
    expect_fail("# only a comment\n", "t.yaml:1:1: : ", "empty document");
    expect_fail("- robot\n", "t.yaml:1:1: : ", "expected a mapping of sections");
    expect_fail("robot: {}\n---\nrobot: {}\n", "t.yaml:2:1: : ", "a second YAML document");
    expect_fail("robot:\n  gravity: &g [0, 0, -9.81]\n", "t.yaml:2:12: robot.gravity: ", "anchors are not allowed ('&g')");
    expect_fail("robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1 "    - *c\n", "t.yaml:7:7: robot.cables[2]: ",
                "aliases are not allowed ('*c')");
    expect_fail("robot:\n  damping: !!map {linear: 1}\n", "t.yaml:2:12: robot.damping: ", "tags are not allowed");
    /* 64 levels are allowed, the 65th is not: the root mapping is level 1, robot's list level 2 */
    char deep[256];
    snprintf(deep, sizeof deep, "robot: %.*s%.*s\n", 64, "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[",
             64, "]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]");
    expect_fail(deep, "t.yaml:1:71: robot", "nesting deeper than 64 levels");
    snprintf(deep, sizeof deep, "robot: %.*s%.*s\n", 63, "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[",
             63, "]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]");
    expect_fail(deep, "t.yaml:1:8: robot: ", "expected a mapping with keys gravity");
}

/* Every problem is reported, in file order, not just the first. */
static void test_all_problems_reported(void **state)
{
    (void)state;
    const char *text = "robot:\n"
                       "  gravity: [0, 0]\n"                               /* 2:12 */
                       "  towers:\n" TOWER1
                       "  platform: {mass: 0, inertia: [1, 1, 1]}\n"      /* 5:20 */
                       "  cables:\n"
                       "    - {tower: 1, height: 9, distal: [0, 0, x]}\n" /* 7:44 */
                       "trajectory: {kind: blob}\n"                       /* 8:20 */
                       "output: {rate: 1 Hz}\n";                          /* 9:16 */
    cdpr_scenario sc;
    diag_log log;
    assert_int_equal(load(text, NULL, 0, &sc, &log), CDPR_ERR_INPUT);
    if (log.n != 5) dump(&log);
    assert_int_equal(log.n, 5);
    const char *expected[5] = {"t.yaml:2:12: robot.gravity: ", "t.yaml:5:20: robot.platform.mass: must be positive",
                               "t.yaml:7:44: robot.cables[1].distal[3]: 'x' is not a number",
                               "t.yaml:8:20: trajectory.kind: unknown value 'blob'",
                               "t.yaml:9:16: output.rate: '1 Hz' is not a number"};
    for (int i = 0; i < 5; ++i)
        if (strncmp(log.text[i], expected[i], strlen(expected[i])) != 0) {
            print_error("diagnostic %d is '%s', expected '%s...'\n", i, log.text[i], expected[i]);
            fail();
        }
}

/* ---- robot files and example files ---- */

static void test_robot_only(void **state)
{
    (void)state;
    cdpr_scenario sc;
    diag_log log;
    const char *text = "towers:\n  - {base: [0, 0, 0], height: 10, I: 1e-4}\n  - {base: [4, 0, 0], height: 10, rigid: true}\n"
                       "platform: {mass: 10, shape: {type: box, size: [1, 2, 3]}}\n"
                       "cables:\n  - {tower: 1, height: 9, distal: [0, 0, 0]}\n  - {tower: 2, height: 9, distal: [0, 0, 0]}\n"
                       "simulation: {duration: 3}\n";
    assert_int_equal(load(text, NULL, 0, &sc, &log), CDPR_OK);
    assert_int_equal(sc.robot.n_towers, 2);
    assert_int_equal(sc.robot.n_cables, 2);
    /* box inertia m (b^2 + c^2) / 12 etc. */
    assert_near(sc.robot.platform.inertia.m[0], 10.0 * (4 + 9) / 12.0, 1e-13);
    assert_near(sc.robot.platform.inertia.m[4], 10.0 * (1 + 9) / 12.0, 1e-13);
    assert_near(sc.robot.platform.inertia.m[8], 10.0 * (1 + 4) / 12.0, 1e-13);
    assert_true(sc.simulation.duration == 3.0);
    /* the other sections have their defaults */
    cdpr_trajectory_def td = cdpr_default_trajectory_def();
    assert_true(sc.trajectory.max_speed == td.max_speed && sc.trajectory.kind == td.kind);
    assert_true(sc.output.rate == cdpr_default_output_def().rate);
    assert_int_equal(sc.robot.damper.enabled, 0);
    /* a robot file that names no tower coupling gets the reciprocal one (docs/model.md) */
    assert_int_equal(sc.robot.tower_coupling, CDPR_TOWER_RECIPROCAL);
    cdpr_scenario_free(&sc);
    /* each rule by its name */
    const char *names[3] = {"reciprocal", "paper", "projected"};
    const cdpr_tower_coupling rules[3] = {CDPR_TOWER_RECIPROCAL, CDPR_TOWER_PAPER, CDPR_TOWER_PROJECTED};
    for (int c = 0; c < 3; ++c) {
        char buf[512];
        snprintf(buf, sizeof buf, "tower_coupling: %s\n%s", names[c], text);
        assert_int_equal(load(buf, NULL, 0, &sc, &log), CDPR_OK);
        assert_int_equal(sc.robot.tower_coupling, rules[c]);
        cdpr_scenario_free(&sc);
    }
    /* errors in a robot file carry the robot.* paths */
    expect_fail("towers:\n  - {base: [0, 0, 0], height: 10, I: 1e-4}\nplatform: {mass: 10, inertia: [1, 1, 1]}\n"
                "cables:\n  - {tower: 1, height: 9, distal: [0, 0]}\n",
                "t.yaml:5:35: robot.cables[1].distal: ", "expected a list of 3 numbers");
}

static void test_example_files(void **state)
{
    (void)state;
    const char *files[] = {"paper.yaml", "small.yaml", "robot-only.yaml"};
    for (int k = 0; k < 3; ++k) {
        char path[1024];
        snprintf(path, sizeof path, "%s/examples/%s", CDPR_SOURCE_DIR, files[k]);
        cdpr_scenario sc;
        diag_log log;
        memset(&log, 0, sizeof log);
        cdpr_status st = cdpr_scenario_load_file(path, NULL, 0, &sc, collect, &log);
        if (st != CDPR_OK) dump(&log);
        assert_int_equal(st, CDPR_OK);
        if (k == 1) {
            assert_int_equal(sc.robot.n_towers, 2);
            assert_int_equal(sc.robot.n_cables, 6);
            assert_int_equal(sc.robot.cables[3].tower, 1);
            assert_int_equal(sc.robot.cables[4].tower, -1);
            assert_true(sc.robot.cables[4].point.y == 6.0);
            assert_int_equal(sc.trajectory.n_waypoints, 3);
            assert_true(sc.trajectory.waypoints[2].z == 4.5);
            assert_string_equal(cdpr_scenario_cable_name(&sc, 5), "wall_c");
            /* 6 mm rope: pi d^2 / 4 */
            assert_rel(sc.robot.cables[0].area, pi() * 0.003 * 0.003, 1e-15);
            /* box 0.6 x 0.6 x 0.3 of 20 kg: J_zz = m (a^2 + b^2) / 12 */
            assert_near(sc.robot.platform.inertia.m[8], 20.0 * (0.36 + 0.36) / 12.0, 1e-14);
        }
        if (k == 2) {
            assert_int_equal(sc.robot.towers[0].rigid, 1);
            assert_int_equal(sc.robot.n_cables, 8);
        }
        cdpr_scenario_free(&sc);
    }
    /* the file on disk is the embedded one */
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/paper.yaml", CDPR_SOURCE_DIR);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    size_t n = strlen(cdpr_paper_scenario_yaml());
    char *buf = malloc(n + 2);
    assert_int_equal(fread(buf, 1, n + 1, f), n);
    fclose(f);
    assert_memory_equal(buf, cdpr_paper_scenario_yaml(), n);
    free(buf);
    cdpr_scenario sc;
    diag_log log;
    memset(&log, 0, sizeof log);
    assert_int_equal(cdpr_scenario_load_file("/nonexistent/x.yaml", NULL, 0, &sc, collect, &log), CDPR_ERR_IO);
    assert_int_equal(log.n, 1);
    assert_true(strncmp(log.text[0], "/nonexistent/x.yaml:0:0: : ", 27) == 0);
}

/* ---- overrides ---- */

static void test_overrides(void **state)
{
    (void)state;
    const char *ov[] = {"simulation.duration=20",  "robot.cables[2].E=1e11", "trajectory.center=[0, 0, 5]",
                        "robot.damping={linear: 5}", "trajectory.kind=ellipse", "damper.enabled=true",
                        "simulation.initial_state={pose: [0, 0, 4, 0, 0, 0.1]}"};
    cdpr_scenario sc;
    diag_log log;
    assert_int_equal(load(cdpr_paper_scenario_yaml(), ov, 7, &sc, &log), CDPR_OK);
    assert_true(sc.simulation.duration == 20.0);
    assert_true(sc.robot.cables[1].E == 1e11);
    assert_true(sc.robot.cables[0].E == 130e9 && sc.robot.cables[2].E == 130e9);
    assert_true(sc.trajectory.center.z == 5.0);
    assert_true(sc.robot.damping_linear == 5.0 && sc.robot.damping_angular == 0.0); /* the mapping was replaced */
    assert_int_equal(sc.trajectory.kind, CDPR_TRAJ_ELLIPSE);
    assert_int_equal(sc.robot.damper.enabled, 1);
    assert_int_equal(sc.simulation.initial_state_given, 1);
    assert_true(sc.simulation.initial_pose[5] == 0.1 && sc.simulation.initial_twist[0] == 0.0);
    /* positions of overridden values point at the override */
    const char *file;
    int line, col;
    assert_int_equal(cdpr_scenario_locate_in(&sc, "robot.cables[2].E", &file, &line, &col), 1);
    assert_string_equal(file, "--set");
    assert_int_equal(line, 2);
    assert_int_equal(col, 19);
    cdpr_scenario_free(&sc);

    /* an override that makes the scenario invalid is reported at the override */
    const char *bad_value[] = {"simulation.duration=20", "robot.platform.mass=12.5kg", "robot.cables[3].area=0"};
    assert_int_equal(load(cdpr_paper_scenario_yaml(), bad_value, 3, &sc, &log), CDPR_ERR_INPUT);
    assert_int_equal(log.n, 2);
    expect_diag(&log, "--set:2:21: robot.platform.mass: ", "'12.5kg' is not a number");
    expect_diag(&log, "--set:3:22: robot.cables[3].area: ", "cross-section must be positive");
}

static void test_bad_overrides(void **state)
{
    (void)state;
    const char *ov[] = {"robot.cables[9].E=1",     "simulation.duratoin=3","x..y=1",         "trajectory.center=[1, 2]",
                        "nokey",                   "robot.cables[0].E=1",  "simulation.rtol=", "robot.towers[1][2]=3",
                        "trajectory.center=[1, 2", "robot.cables[2]x=1",   "robot.nothing[1]=2"};
    cdpr_scenario sc;
    diag_log log;
    assert_int_equal(load(cdpr_paper_scenario_yaml(), ov, 11, &sc, &log), CDPR_ERR_INPUT);
    if (log.n != 11) dump(&log);
    assert_int_equal(log.n, 11);
    expect_diag(&log, "--set:1:13: robot.cables[9].E: ", "index 9 is beyond the 8 entries of 'robot.cables'");
    expect_diag(&log, "--set:2:12: simulation.duratoin: ", "unknown key 'duratoin' (did you mean 'duration'?)");
    expect_diag(&log, "--set:3:3: x..y: ", "expected a key name");
    expect_diag(&log, "--set:4:19: trajectory.center: ", "expected a list of 3 numbers [x, y, z], got 2 numbers");
    expect_diag(&log, "--set:5:1: : ", "expected KEY=VALUE");
    expect_diag(&log, "--set:6:13: robot.cables[0].E: ", "list indices start at 1");
    expect_diag(&log, "--set:7:17: simulation.rtol: ", "empty value");
    expect_diag(&log, "--set:8:16: robot.towers[1][2]: ", "'robot.towers[1]' is a mapping, not a list");
    expect_diag(&log, "--set:9:", "YAML syntax error");
    expect_diag(&log, "--set:10:16: robot.cables[2]x: ", "unexpected 'x' in the key");
    expect_diag(&log, "--set:11:14: robot.nothing[1]: ", "'robot.nothing' is not set");
}

/* ---- the resolved writer ---- */

static int same_double(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }
static int same_vec(cdpr_vec3 a, cdpr_vec3 b) { return same_double(a.x, b.x) && same_double(a.y, b.y) && same_double(a.z, b.z); }

static void compare_scenarios(const cdpr_scenario *a, const cdpr_scenario *b)
{
    const cdpr_robot_def *r = &a->robot, *s = &b->robot;
    assert_int_equal(r->n_towers, s->n_towers);
    for (int j = 0; j < r->n_towers; ++j) {
        const cdpr_tower_def *t = &r->towers[j], *u = &s->towers[j];
        assert_true(same_vec(t->base, u->base) && same_double(t->height, u->height) && same_double(t->E, u->E));
        assert_true(same_double(t->I, u->I) && same_double(t->outer_diameter, u->outer_diameter) && same_double(t->wall, u->wall));
        assert_int_equal(t->rigid, u->rigid);
    }
    assert_int_equal(r->n_cables, s->n_cables);
    for (int i = 0; i < r->n_cables; ++i) {
        const cdpr_cable_def *c = &r->cables[i], *d = &s->cables[i];
        assert_int_equal(c->tower, d->tower);
        assert_int_equal(c->role, d->role);
        assert_true(same_double(c->height, d->height) && same_vec(c->point, d->point) && same_vec(c->distal, d->distal));
        assert_true(same_double(c->E, d->E) && same_double(c->eta, d->eta) && same_double(c->area, d->area));
        assert_true(same_double(c->act_a, d->act_a) && same_double(c->act_b, d->act_b));
        assert_true(same_double(c->f_min, d->f_min) && same_double(c->f_max, d->f_max));
        const char *na = cdpr_scenario_cable_name(a, i), *nb = cdpr_scenario_cable_name(b, i);
        assert_true((na == NULL && nb == NULL) || (na && nb && strcmp(na, nb) == 0));
    }
    assert_true(same_double(r->platform.mass, s->platform.mass) && same_vec(r->platform.com, s->platform.com));
    for (int k = 0; k < 9; ++k) assert_true(same_double(r->platform.inertia.m[k], s->platform.inertia.m[k]));
    const cdpr_damper_def *p = &r->damper, *q = &s->damper;
    assert_int_equal(p->enabled, q->enabled);
    assert_true(same_double(p->inertia, q->inertia) && same_double(p->mass, q->mass) && same_double(p->stiffness, q->stiffness));
    assert_true(same_double(p->damping, q->damping) && same_double(p->transverse_inertia, q->transverse_inertia));
    assert_true(same_vec(r->gravity, s->gravity) && same_double(r->damping_linear, s->damping_linear));
    assert_true(same_double(r->damping_angular, s->damping_angular));
    assert_int_equal(r->tower_coupling, s->tower_coupling);
    const cdpr_trajectory_def *t = &a->trajectory, *u = &b->trajectory;
    assert_int_equal(t->kind, u->kind);
    assert_true(same_vec(t->center, u->center));
    for (int k = 0; k < 3; ++k) assert_true(same_double(t->rpy[k], u->rpy[k]));
    assert_true(same_double(t->radius_x, u->radius_x) && same_double(t->radius_y, u->radius_y));
    assert_true(same_double(t->z_amplitude, u->z_amplitude) && same_double(t->phase, u->phase));
    assert_int_equal(t->laps, u->laps);
    assert_int_equal(t->n_waypoints, u->n_waypoints);
    for (int k = 0; k < t->n_waypoints; ++k) assert_true(same_vec(t->waypoints[k], u->waypoints[k]));
    assert_true(same_double(t->blend_radius, u->blend_radius) && same_double(t->max_speed, u->max_speed));
    assert_true(same_double(t->max_accel, u->max_accel) && same_double(t->hold_start, u->hold_start));
    assert_true(same_double(t->hold_end, u->hold_end));
    const cdpr_sim_def *m = &a->simulation, *n = &b->simulation;
    assert_true(same_double(m->duration, n->duration) && same_double(m->rtol, n->rtol) && same_double(m->atol, n->atol));
    assert_true(same_double(m->max_step, n->max_step) && same_double(m->initial_step, n->initial_step));
    assert_true(same_double(m->sample_rate, n->sample_rate) && same_double(m->rest_table_rate, n->rest_table_rate));
    assert_int_equal(m->method, n->method);
    assert_int_equal(m->sampled_inputs, n->sampled_inputs);
    assert_int_equal(m->rest_mode, n->rest_mode);
    assert_true(same_double(m->pretension_upper, n->pretension_upper) && same_double(m->pretension_lower, n->pretension_lower));
    assert_true(same_double(m->pretension_other, n->pretension_other));
    assert_int_equal(m->initial_state_given, n->initial_state_given);
    for (int k = 0; k < 6; ++k)
        assert_true(same_double(m->initial_pose[k], n->initial_pose[k]) && same_double(m->initial_twist[k], n->initial_twist[k]));
    assert_true(same_double(a->output.rate, b->output.rate));
    assert_int_equal(a->output.precision, b->output.precision);
}

/* Writes sc to memory (a temporary file); the caller frees. */
static char *write_to_string(const cdpr_scenario *sc, size_t *length)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(cdpr_scenario_write_yaml(sc, f), CDPR_OK);
    long n = ftell(f);
    assert_true(n > 0);
    rewind(f);
    char *buf = malloc((size_t)n + 1);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = '\0';
    fclose(f);
    *length = (size_t)n;
    return buf;
}

static void round_trip(const char *text, const char *const *ov, int n_ov)
{
    cdpr_scenario a, b;
    diag_log log;
    assert_int_equal(load(text, ov, n_ov, &a, &log), CDPR_OK);
    size_t n1, n2, n3;
    char *w1 = write_to_string(&a, &n1);
    char *w2 = write_to_string(&a, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(w1, w2, n1); /* writing is deterministic */
    if (load(w1, NULL, 0, &b, &log) != CDPR_OK) {
        dump(&log);
        fail();
    }
    compare_scenarios(&a, &b);
    /* the written file is a fixed point: writing the reloaded scenario gives the same bytes */
    free(b.source);
    b.source = a.source;
    char *w3 = write_to_string(&b, &n3);
    b.source = NULL;
    assert_int_equal(n1, n3);
    assert_memory_equal(w1, w3, n1);
    /* no cable_defaults, explicit I and inertia */
    assert_null(strstr(w1, "cable_defaults"));
    assert_null(strstr(w1, "outer_diameter"));
    assert_null(strstr(w1, "shape"));
    assert_non_null(strstr(w1, "inertia: [["));
    free(w1);
    free(w2);
    free(w3);
    cdpr_scenario_free(&a);
    cdpr_scenario_free(&b);
}

static void test_round_trip(void **state)
{
    (void)state;
    round_trip(cdpr_paper_scenario_yaml(), NULL, 0);
    /* awkward values: thirds, tiny and huge numbers, negative zero, a waypoint list, a rigid tower,
     * a fixed anchor, an initial state, an enabled damper */
    const char *ov[] = {"robot.towers[2]={base: [0.1, 1e-300, -0.0], height: 15.000000000000002, rigid: true}",
                        "robot.cables[3]={point: [0.3333333333333333, 20000.000000000004, 7], distal: [0, 0, 0.1], role: other}",
                        "trajectory={kind: polyline, waypoints: [[0, 0, 4], [1, 0.1, 4], [1, 1, 4.2]], blend_radius: 0.05}",
                        "simulation.initial_state={pose: [0, 0, 4, 0.001, -0.002, 0.003], twist: [0.1, 0, 0, 0, 0, 1e-7]}",
                        "damper={stiffness: 2.718281828459045}", "robot.platform={mass: 351.7, com: [0, 0, 0.01], "
                        "inertia: [[30, 0.1, 0], [0.1, 30, 0], [0, 0, 28.000000000000004]]}"};
    round_trip(cdpr_paper_scenario_yaml(), ov, 6);
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/small.yaml", CDPR_SOURCE_DIR);
    cdpr_scenario sc;
    diag_log log;
    assert_int_equal(cdpr_scenario_load_file(path, NULL, 0, &sc, collect, &log), CDPR_OK);
    size_t n;
    char *w = write_to_string(&sc, &n);
    cdpr_scenario_free(&sc);
    round_trip(w, NULL, 0);
    free(w);
}

static void test_damper_section(void **state)
{
    (void)state;
    const char *base = "robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1;
    char text[1024];
    cdpr_scenario sc;
    diag_log log;
    /* a damper section switches the damper on unless it says enabled: false */
    snprintf(text, sizeof text, "%sdamper:\n  mass: 40\n", base);
    assert_int_equal(load(text, NULL, 0, &sc, &log), CDPR_OK);
    assert_int_equal(sc.robot.damper.enabled, 1);
    assert_true(sc.robot.damper.mass == 40.0 && sc.robot.damper.inertia == 4.0);
    cdpr_scenario_free(&sc);
    snprintf(text, sizeof text, "%sdamper: {enabled: false, mass: 40}\n", base);
    assert_int_equal(load(text, NULL, 0, &sc, &log), CDPR_OK);
    assert_int_equal(sc.robot.damper.enabled, 0);
    cdpr_scenario_free(&sc);
    assert_int_equal(load(base, NULL, 0, &sc, &log), CDPR_OK);
    assert_int_equal(sc.robot.damper.enabled, 0);
    /* the tower given by I keeps it; a tube gives pi/64 (D^4 - d^4) */
    assert_true(sc.robot.towers[0].I == 1e-4);
    cdpr_scenario_free(&sc);
}

/* The enumerations of the schema agree with the modules' name functions. */
static void test_enum_names(void **state)
{
    (void)state;
    const char *base = "robot:\n  towers:\n" TOWER1 PLATFORM "  cables:\n" CABLE1;
    char text[1024];
    cdpr_scenario sc;
    diag_log log;
    for (int k = 0; k <= CDPR_TRAJ_LEMNISCATE; ++k) {
        snprintf(text, sizeof text, "%strajectory: {kind: %s}\nsimulation: {method: %s, rest_lengths: %s}\n", base,
                 cdpr_traj_kind_name((cdpr_traj_kind)k), cdpr_method_name((cdpr_method)(k % 3)),
                 cdpr_rest_mode_name((cdpr_rest_mode)(k % 2)));
        cdpr_status st = load(text, NULL, 0, &sc, &log);
        if (st != CDPR_OK) {
            /* a hold or polyline without waypoints may be refused by the trajectory's own checks */
            for (int i = 0; i < log.n; ++i) assert_null(strstr(log.text[i], "unknown value"));
            continue;
        }
        assert_int_equal(sc.trajectory.kind, k);
        assert_int_equal(sc.simulation.method, k % 3);
        assert_int_equal(sc.simulation.rest_mode, k % 2);
        cdpr_scenario_free(&sc);
    }
}

/* docs/scenario.md holds the reference generated from the schema tables, unchanged. */
static void test_docs_match_schema(void **state)
{
    (void)state;
    FILE *f = tmpfile();
    assert_non_null(f);
    cdpr_scenario_write_schema(f);
    long n = ftell(f);
    rewind(f);
    char *ref = malloc((size_t)n + 1);
    assert_int_equal(fread(ref, 1, (size_t)n, f), (size_t)n);
    ref[n] = '\0';
    fclose(f);
    char path[1024];
    snprintf(path, sizeof path, "%s/docs/scenario.md", CDPR_SOURCE_DIR);
    FILE *d = fopen(path, "rb");
    assert_non_null(d);
    char *doc = calloc(1, 1 << 20);
    size_t got = fread(doc, 1, (1 << 20) - 1, d);
    fclose(d);
    assert_true(got > 0);
    if (!strstr(doc, ref)) {
        print_error("docs/scenario.md does not contain the current schema reference; regenerate it with\n"
                    "cdpr_scenario_write_schema (see the comment in docs/scenario.md). Current reference:\n%s\n", ref);
        fail();
    }
    free(doc);
    free(ref);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_values),     cmocka_unit_test(test_locate),
        cmocka_unit_test(test_unknown_key),      cmocka_unit_test(test_wrong_type),
        cmocka_unit_test(test_junk_numbers),     cmocka_unit_test(test_missing_and_duplicate),
        cmocka_unit_test(test_physics_checks),   cmocka_unit_test(test_bad_enum),
        cmocka_unit_test(test_document_errors),  cmocka_unit_test(test_all_problems_reported),
        cmocka_unit_test(test_robot_only),       cmocka_unit_test(test_example_files),
        cmocka_unit_test(test_overrides),        cmocka_unit_test(test_bad_overrides),
        cmocka_unit_test(test_round_trip),       cmocka_unit_test(test_damper_section),
        cmocka_unit_test(test_enum_names),       cmocka_unit_test(test_docs_match_schema),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_model_error.c — the robot as built against the robot as designed (cdpr/model_error.h, the
 * scenario's model_error section): what changes in the definition, that the plant gets the built robot
 * and the blocks and the commanded rest lengths the designed one, the static sag against a hand value,
 * and the random draws' statistics and independence.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/model_error.h"
#include "cdpr/random.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr_test.h"
#include "test_robots.h"

static void diag(void *u, const char *file, int line, int col, const char *path, const char *msg)
{
    (void)u;
    print_error("%s:%d:%d: %s: %s\n", file, line, col, path, msg);
}

static void issue(void *u, const char *path, const char *msg)
{
    (void)u;
    print_error("%s: %s\n", path, msg);
}

typedef struct diag_count {
    int n;
    char path[128], msg[256];
} diag_count;

static void count_diag(void *u, const char *file, int line, int col, const char *path, const char *msg)
{
    (void)file, (void)line, (void)col;
    diag_count *d = u;
    if (d->n++ == 0) {
        snprintf(d->path, sizeof d->path, "%s", path);
        snprintf(d->msg, sizeof d->msg, "%s", msg);
    }
}

/* Fixed errors change exactly the fields they name: tower E / (1 + c), cable E * (1 + e), the lower
 * anchors' height + dz (tower anchors) or point.z + dz (fixed anchors), platform mass and inertia * (1 + m). */
static void test_apply_fixed(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 0);
    r.cables[7].tower = -1; /* one lower cable on a fixed point */
    r.cables[7].point = cdpr_v3(-10.0, 10.0, 3.75);
    cdpr_model_error_def e = cdpr_default_model_error_def();
    assert_int_equal(cdpr_model_error_is_zero(&e), 1);
    cdpr_robot_def out;
    cdpr_tower_def towers[4];
    cdpr_cable_def cables[8];
    char err[256] = "";
    /* zero: a copy */
    assert_int_equal(cdpr_model_error_apply(&r.def, &e, &out, towers, cables, err, sizeof err), CDPR_OK);
    assert_memory_equal(towers, r.towers, sizeof towers);
    assert_memory_equal(cables, r.cables, sizeof cables);
    assert_memory_equal(&out.platform, &r.def.platform, sizeof out.platform);
    e.tower_compliance = 0.05;
    e.cable_modulus = 0.1;
    e.lower_anchor_height = 0.004;
    e.platform_mass = 0.02;
    assert_int_equal(cdpr_model_error_is_zero(&e), 0);
    assert_int_equal(cdpr_model_error_apply(&r.def, &e, &out, towers, cables, err, sizeof err), CDPR_OK);
    assert_ptr_equal(out.towers, towers);
    assert_ptr_equal(out.cables, cables);
    for (int j = 0; j < 4; ++j) {
        assert_near(towers[j].E, 200e9 / 1.05, 0.0);
        assert_near(towers[j].outer_diameter, r.towers[j].outer_diameter, 0.0);
    }
    for (int i = 0; i < 8; ++i) {
        assert_near(cables[i].E, 130e9 * 1.1, 0.0);
        double dz = i >= 4 ? 0.004 : 0.0;
        if (i == 7) {
            assert_near(cables[i].point.z, 3.75 + 0.004, 0.0);
            assert_near(cables[i].height, r.cables[i].height, 0.0);
        } else {
            assert_near(cables[i].height, r.cables[i].height + dz, 0.0);
        }
        assert_near(cables[i].area, r.cables[i].area, 0.0);
    }
    assert_near(out.platform.mass, 350.0 * 1.02, 0.0);
    for (int k = 0; k < 9; ++k) assert_near(out.platform.inertia.m[k], r.def.platform.inertia.m[k] * 1.02, 0.0);
    /* the nominal definition is untouched */
    assert_near(r.towers[0].E, 200e9, 0.0);
    assert_near(r.def.platform.mass, 350.0, 0.0);
}

/* Random draws: value = mean + sigma N(0,1) from the seed's stream of each kind (1 towers, 2 cables,
 * 3 lower anchors, 4 platform), every entry drawn; a sigma of one kind does not move another kind's draws. */
static void test_apply_draws(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 0);
    cdpr_model_error_def e = cdpr_default_model_error_def();
    e.seed = 12345;
    e.tower_compliance_sigma = 0.05;
    e.lower_anchor_height_sigma = 0.005;
    cdpr_robot_def out;
    cdpr_tower_def towers[4];
    cdpr_cable_def cables[8];
    char err[256] = "";
    assert_int_equal(cdpr_model_error_apply(&r.def, &e, &out, towers, cables, err, sizeof err), CDPR_OK);
    cdpr_rng rt, ra;
    cdpr_rng_seed(&rt, 12345, 1);
    cdpr_rng_seed(&ra, 12345, 3);
    for (int j = 0; j < 4; ++j) assert_near(towers[j].E, 200e9 / (1.0 + 0.05 * cdpr_rng_normal(&rt)), 0.0);
    for (int i = 0; i < 8; ++i) {
        double dz = 0.005 * cdpr_rng_normal(&ra); /* drawn for every cable, used for the lower ones */
        assert_near(cables[i].height, r.cables[i].height + (i >= 4 ? dz : 0.0), 0.0);
        assert_near(cables[i].E, 130e9, 0.0);
    }
    /* switching the modulus draws on leaves the towers' and the anchors' draws as they were */
    cdpr_tower_def towers2[4];
    cdpr_cable_def cables2[8];
    e.cable_modulus_sigma = 0.1;
    assert_int_equal(cdpr_model_error_apply(&r.def, &e, &out, towers2, cables2, err, sizeof err), CDPR_OK);
    for (int j = 0; j < 4; ++j) assert_near(towers2[j].E, towers[j].E, 0.0);
    for (int i = 0; i < 8; ++i) {
        assert_near(cables2[i].height, cables[i].height, 0.0);
        assert_true(cables2[i].E != 130e9);
    }
    /* statistics over many seeds: the platform's factor has mean 1 + m and standard deviation sigma */
    e = cdpr_default_model_error_def();
    e.platform_mass = 0.01;
    e.platform_mass_sigma = 0.02;
    const int N = 4000;
    double s1 = 0.0, s2 = 0.0;
    for (int k = 0; k < N; ++k) {
        e.seed = (uint64_t)k;
        assert_int_equal(cdpr_model_error_apply(&r.def, &e, &out, towers, cables, err, sizeof err), CDPR_OK);
        double x = out.platform.mass / 350.0 - 1.0;
        s1 += x;
        s2 += x * x;
    }
    double mean = s1 / N, sd = sqrt(s2 / N - mean * mean);
    print_message("model_error draws: platform mass error mean %.5f (0.01), sd %.5f (0.02) over %d seeds\n", mean, sd, N);
    assert_true(fabs(mean - 0.01) < 4.0 * 0.02 / sqrt(N));
    assert_true(fabs(sd - 0.02) < 4.0 * 0.02 / sqrt(2.0 * N));
    /* a sigma far too large for its mean (beyond what validation lets a file give) is refused by name */
    e = cdpr_default_model_error_def();
    e.tower_compliance = -0.5;
    e.tower_compliance_sigma = 0.5;
    int refused = 0;
    for (uint64_t k = 0; k < 200 && !refused; ++k) {
        e.seed = k;
        refused = cdpr_model_error_apply(&r.def, &e, &out, towers, cables, err, sizeof err) == CDPR_ERR_INPUT;
    }
    assert_true(refused);
    assert_non_null(strstr(err, "tower_compliance_sigma: "));
}

/* Three vertical cables from fixed points 5 m above the platform's anchors (the centre of mass' plane),
 * linear law (act_b = 1e9: the activation is 1 at the working stretch): each carries m g / 3, and the
 * platform hangs k = E S / l0 lower by m g / (3 k). Built with 2 % more mass, 10 % stiffer cables and the
 * anchors 4 mm higher, with the commanded rest lengths of the designed robot (l0 = 5 m), it hangs at
 * z_t + 0.004 - 1.02 m g / (3 * 1.1 k): the plant's equilibrium is checked against that to 1e-9 m, the
 * blocks' model against the designed robot. */
static void test_sag_by_hand(void **state)
{
    (void)state;
    test_robot r;
    memset(&r, 0, sizeof r);
    r.def = cdpr_default_robot_def();
    r.def.n_cables = 3;
    for (int i = 0; i < 3; ++i) {
        double a = 2.0 * TEST_PI * i / 3.0;
        cdpr_vec3 b = cdpr_v3(0.3 * cos(a), 0.3 * sin(a), 0.0);
        r.cables[i] = cdpr_default_cable_def();
        r.cables[i].tower = -1;
        r.cables[i].point = cdpr_v3(b.x, b.y, 10.0);
        r.cables[i].distal = b;
        r.cables[i].act_b = 1e9;
        r.cables[i].role = CDPR_ROLE_LOWER;
    }
    const double mass = 100.0;
    r.def.platform.mass = mass;
    r.def.platform.inertia = cdpr_cylinder_inertia(mass, 0.4, 0.1);
    r.def.gravity = cdpr_v3(0.0, 0.0, -9.81);
    cdpr_model *nominal = test_build(&r);
    cdpr_model_error_def e = cdpr_default_model_error_def();
    e.cable_modulus = 0.1;
    e.platform_mass = 0.02;
    e.lower_anchor_height = 0.004;
    cdpr_robot_def built;
    cdpr_tower_def towers[1];
    cdpr_cable_def cables[3];
    char err[256] = "";
    assert_int_equal(cdpr_model_error_apply(&r.def, &e, &built, towers, cables, err, sizeof err), CDPR_OK);
    cdpr_model *plant = NULL;
    assert_int_equal(cdpr_model_create(&built, &plant, err, sizeof err), CDPR_OK);
    cdpr_trajectory_def td = cdpr_default_trajectory_def();
    td.kind = CDPR_TRAJ_HOLD;
    td.center = cdpr_v3(0.0, 0.0, 5.0);
    cdpr_trajectory *traj = NULL;
    assert_int_equal(cdpr_trajectory_create(&td, &traj, err, sizeof err), CDPR_OK);
    cdpr_sim_def sd = cdpr_default_sim_def();
    sd.duration = 1.0;
    sd.rest_mode = CDPR_REST_RIGID;
    cdpr_output_def od = cdpr_default_output_def();
    double k = 130e9 * TEST_PI * 0.006 * 0.006 / 5.0, g = 9.81;
    double z_nom = 5.0 - mass * g / (3.0 * k), z_built = 5.0 + 0.004 - 1.02 * mass * g / (3.0 * 1.1 * k);
    for (int with_error = 0; with_error < 2; ++with_error) {
        cdpr_sim_modules mods;
        memset(&mods, 0, sizeof mods);
        mods.nominal = nominal;
        cdpr_sim *sim = NULL;
        assert_int_equal(cdpr_sim_create_with(with_error ? plant : nominal, traj, &sd, &od, &mods, &sim, issue, NULL),
                         CDPR_OK);
        double l0[3];
        cdpr_sim_commanded_rest_lengths(sim, 0.0, l0, NULL);
        for (int i = 0; i < 3; ++i) assert_near(l0[i], 5.0, 1e-12); /* from the designed robot */
        assert_ptr_equal(cdpr_sim_nominal_model(sim), nominal);
        assert_ptr_equal(cdpr_sim_model(sim), with_error ? plant : nominal);
        double z = cdpr_sim_pose(sim).p.z, want = with_error ? z_built : z_nom;
        print_message("sag by hand: %s robot hangs at %.9f m (hand %.9f m)\n", with_error ? "built" : "designed", z, want);
        assert_near(z, want, 1e-9);
        cdpr_sim_destroy(sim);
    }
    print_message("sag by hand: the built robot's sag differs by %.4f mm (%.4f mm from the mass and the modulus)\n",
                  1e3 * (z_built - z_nom), 1e3 * (z_built - 0.004 - z_nom));
    cdpr_trajectory_destroy(traj);
    cdpr_model_destroy(plant);
    cdpr_model_destroy(nominal);
}

/* The scenario section: zero = one model and the same rows as without the section; a model_error gives the
 * plant the built robot and the blocks the file's; out-of-range values are reported at their key. */
static void test_scenario_section(void **state)
{
    (void)state;
    const char *yaml = cdpr_paper_scenario_yaml();
    const char *zero[] = {"simulation.duration=0.5", "model_error.seed=9"};
    cdpr_scenario sc;
    assert_int_equal(cdpr_scenario_load_string("paper", yaml, strlen(yaml), zero, 2, &sc, diag, NULL), CDPR_OK);
    cdpr_scenario_world w;
    assert_int_equal(cdpr_scenario_setup(&sc, 1, &w, diag, NULL), CDPR_OK);
    assert_null(w.nominal);
    assert_ptr_equal(cdpr_sim_nominal_model(w.sim), w.model);
    cdpr_scenario_world_free(&w);
    cdpr_scenario_free(&sc);

    const char *err_sets[] = {"simulation.duration=0.5", "model_error.tower_compliance=0.05", "model_error.cable_modulus=-0.1",
                              "model_error.lower_anchor_height=0.005", "model_error.platform_mass=0.02"};
    assert_int_equal(cdpr_scenario_load_string("paper", yaml, strlen(yaml), err_sets, 5, &sc, diag, NULL), CDPR_OK);
    assert_int_equal(cdpr_scenario_setup(&sc, 1, &w, diag, NULL), CDPR_OK);
    assert_non_null(w.nominal);
    const cdpr_model *p = cdpr_sim_model(w.sim), *n = cdpr_sim_nominal_model(w.sim);
    assert_ptr_equal(p, w.model);
    assert_ptr_equal(n, w.nominal);
    for (int j = 0; j < p->n_towers; ++j) assert_near(p->towers[j].EI * 1.05, n->towers[j].EI, 1e-9 * n->towers[j].EI);
    for (int i = 0; i < p->n_cables; ++i) {
        assert_near(p->cables[i].def.E, 0.9 * n->cables[i].def.E, 0.0);
        double dz = p->cables[i].def.role == CDPR_ROLE_LOWER ? 0.005 : 0.0;
        assert_near(p->cables[i].proximal.z, n->cables[i].proximal.z + dz, 1e-15);
    }
    assert_near(p->mass - n->mass, 0.02 * 350.0, 1e-12);
    /* the commanded rest lengths are the designed robot's */
    double l0[16], want[16];
    cdpr_sim_commanded_rest_lengths(w.sim, 0.0, l0, NULL);
    cdpr_pose target = {cdpr_v3(0, 0, 4), {0, 0, 0}};
    assert_int_equal(cdpr_rest_lengths_for_pose(n, &sc.simulation, target, want), 0);
    for (int i = 0; i < n->n_cables; ++i) assert_near(l0[i], want[i], 1e-12);
    cdpr_scenario_world_free(&w);
    cdpr_scenario_free(&sc);

    const char *bad[] = {"model_error.tower_compliance=2", "model_error.cable_modulus_sigma=-0.1"};
    diag_count dc = {0, "", ""};
    cdpr_status st = cdpr_scenario_load_string("paper", yaml, strlen(yaml), bad, 2, &sc, count_diag, &dc);
    assert_int_equal(st, CDPR_ERR_INPUT);
    assert_int_equal(dc.n, 2);
    assert_string_equal(dc.path, "model_error.tower_compliance");
    print_message("model_error: refused with '%s: %s'\n", dc.path, dc.msg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_apply_fixed),
        cmocka_unit_test(test_apply_draws),
        cmocka_unit_test(test_sag_by_hand),
        cmocka_unit_test(test_scenario_section),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_analysis_interference.c — segment distances by hand, the crossing of each tower's two cables in the
 * paper's crossed-rim layout (where, by hand), the clearance of cables from the platform's hull, and the
 * worst values along a trajectory. */
#include <string.h>

#include "cdpr/interference.h"
#include "cdpr/trajectory.h"
#include "test_robots.h"

static void test_segment_distance(void **state)
{
    (void)state;
    double s, t;
    /* skew, perpendicular, one above the other's middle */
    assert_near(cdpr_segment_distance(cdpr_v3(0, 0, 0), cdpr_v3(1, 0, 0), cdpr_v3(0.5, -1, 1), cdpr_v3(0.5, 1, 1), &s, &t),
                1.0, 1e-15);
    assert_near(s, 0.5, 1e-15);
    assert_near(t, 0.5, 1e-15);
    /* parallel and apart along their direction: endpoint to endpoint */
    assert_near(cdpr_segment_distance(cdpr_v3(0, 0, 0), cdpr_v3(1, 0, 0), cdpr_v3(2, 1, 0), cdpr_v3(3, 1, 0), &s, &t),
                sqrt(2.0), 1e-15);
    assert_near(s, 1.0, 1e-15);
    assert_near(t, 0.0, 1e-15);
    /* crossing */
    assert_near(cdpr_segment_distance(cdpr_v3(-1, 0, 0), cdpr_v3(1, 0, 0), cdpr_v3(0, -1, 0), cdpr_v3(0, 1, 0), NULL, NULL),
                0.0, 1e-15);
    /* closest point beyond one end: clamped to it, distance to the other segment's interior */
    assert_near(cdpr_segment_distance(cdpr_v3(0, 0, 0), cdpr_v3(1, 0, 0), cdpr_v3(3, -1, 2), cdpr_v3(3, 1, 2), &s, &t),
                sqrt(4.0 + 4.0), 1e-15);
    assert_near(s, 1.0, 1e-15);
}

/* The square test robot (lower cables at 3.75 m to the bottom rim, upper cables to the top rim): at the
 * centre each tower's two cables lie in one vertical plane, the upper one 0.5 m above the lower one at
 * the platform and rising away: their distance is 0.5 m, the smallest of all pairs. With the rims crossed
 * as in examples/paper.yaml (upper cables to the bottom rim, lower cables at 4.25 m to the top rim) the
 * upper cable climbs 11.25 m over the 13.742 m run and meets the level lower cable 0.5 / 11.25 * 13.742 =
 * 0.6108 m from the platform. */
static void test_paper_cable_pairs(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_interference *itf = NULL;
    char err[200];
    assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_pose c = {cdpr_v3(0, 0, 4.0), {0, 0, 0}};
    cdpr_interference_result res;
    cdpr_interference_eval(itf, c, NULL, &res);
    assert_near(res.cable_cable, 0.5, 1e-12);
    assert_int_equal(res.pair[1] - res.pair[0], 4); /* upper i with lower i */
    assert_int_equal(res.contacts, 0);
    cdpr_interference_destroy(itf);
    cdpr_model_destroy(m);

    for (int i = 0; i < 4; ++i) {
        r.cables[i].distal.z = -0.25;    /* upper to the bottom rim */
        r.cables[4 + i].height = 4.25;   /* lower from 4.25 m */
        r.cables[4 + i].distal.z = 0.25; /* to the top rim */
    }
    m = test_build(&r);
    assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_interference_eval(itf, c, NULL, &res);
    assert_near(res.cable_cable, 0.0, 1e-12);
    assert_int_equal(res.contacts, 4);
    int lower = res.pair[1];
    cdpr_vec3 d = cdpr_v3_add(c.p, m->cables[lower].def.distal);
    double run = sqrt(2.0) * (10.0 - TEST_PAPER_C);
    assert_near(cdpr_v3_norm(cdpr_v3_sub(res.where, d)), 0.5 / 11.25 * run, 1e-9);
    assert_near(res.where.z, 4.25, 1e-9);
    cdpr_interference_destroy(itf);
    cdpr_model_destroy(m);
}

/* A box platform (corners +-0.3, +-0.3, +-0.25) with two cables: one from the bottom corner (-0.3, -0.3,
 * -0.25) through the centre to a far anchor on the same line, so it runs inside the box to the opposite top
 * corner, |(0.6, 0.6, 0.5)| = 0.98489 m; the other from the top corner (0.3, 0.3, 0.25) outward along
 * (1, 1, 1): the nearest other corner is the one 0.5 m below its anchor. */
static void test_platform_clearance(void **state)
{
    (void)state;
    test_robot r;
    memset(&r, 0, sizeof r);
    r.def = cdpr_default_robot_def();
    r.def.n_cables = 2;
    r.cables[0] = cdpr_default_cable_def();
    r.cables[0].tower = -1;
    r.cables[0].distal = cdpr_v3(-0.3, -0.3, -0.25);
    r.cables[0].point = cdpr_v3(3.0, 3.0, 2.5);
    r.cables[1] = cdpr_default_cable_def();
    r.cables[1].tower = -1;
    r.cables[1].distal = cdpr_v3(0.3, 0.3, 0.25);
    r.cables[1].point = cdpr_v3(10.3, 10.3, 10.25);
    r.def.platform.mass = 10.0;
    r.def.platform.inertia = cdpr_box_inertia(10.0, 0.6, 0.6, 0.5);
    test_robot_link(&r);
    cdpr_model *m = test_build(&r);
    cdpr_vec3 box[8];
    for (int k = 0; k < 8; ++k) box[k] = cdpr_v3((k & 1) ? 0.3 : -0.3, (k & 2) ? 0.3 : -0.3, (k & 4) ? 0.25 : -0.25);
    cdpr_interference *itf = NULL;
    char err[200];
    assert_int_equal(cdpr_interference_create(m, box, 8, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_pose p = {cdpr_v3(0, 0, 0), {0, 0, 0}};
    cdpr_interference_result res;
    cdpr_interference_eval(itf, p, NULL, &res);
    assert_int_equal(res.platform_cable, 0);
    assert_near(res.cable_platform, -sqrt(0.36 + 0.36 + 0.25), 1e-12);
    assert_true(res.contacts >= 1);
    /* the same robot moved and turned: clearances are a property of the platform frame */
    cdpr_interference_destroy(itf);
    /* only the outward cable: its clearance is 0.5 m */
    r.def.n_cables = 1;
    r.cables[0] = r.cables[1];
    cdpr_model *m1 = test_build(&r);
    assert_int_equal(cdpr_interference_create(m1, box, 8, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_interference_eval(itf, p, NULL, &res);
    assert_near(res.cable_platform, 0.5, 1e-12);
    assert_int_equal(res.contacts, 0);
    /* asking for 0.6 m of clearance makes it a contact */
    cdpr_interference_destroy(itf);
    assert_int_equal(cdpr_interference_create(m1, box, 8, 0.6, &itf, err, sizeof err), CDPR_OK);
    cdpr_interference_eval(itf, p, NULL, &res);
    assert_int_equal(res.contacts, 1);
    cdpr_interference_destroy(itf);
    assert_int_equal(cdpr_interference_create(m1, box, 8, -1.0, &itf, err, sizeof err), CDPR_ERR_INPUT);
    assert_null(itf);
    assert_non_null(strstr(err, "clearance"));
    cdpr_model_destroy(m1);
    cdpr_model_destroy(m);
}

/* Along a hold at the centre the track counts the poses (every dt and the end) and keeps the smallest
 * distance (0.5 m, above) with the first time it occurs; a step of 0 or a walk of more than 1e7 poses is
 * refused. */
static void test_track_along_trajectory(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    cdpr_model *m = test_build(&r);
    cdpr_interference *itf = NULL;
    char err[200];
    assert_int_equal(cdpr_interference_create(m, NULL, 0, 0.0, &itf, err, sizeof err), CDPR_OK);
    cdpr_trajectory_def td = cdpr_default_trajectory_def();
    td.kind = CDPR_TRAJ_HOLD;
    td.center = cdpr_v3(0, 0, 4.0);
    td.hold_start = 2.0;
    cdpr_trajectory *tr = NULL;
    assert_int_equal(cdpr_trajectory_create(&td, &tr, err, sizeof err), CDPR_OK);
    double T = cdpr_trajectory_duration(tr);
    cdpr_interference_track tk;
    cdpr_interference_track_init(&tk);
    long n = cdpr_interference_along(itf, tr, 0.0, T, 0.25, &tk);
    assert_int_equal(n, (long)floor(T / 0.25 + 1e-9) + 1 + (T - 0.25 * floor(T / 0.25 + 1e-9) > 1e-12 ? 1 : 0));
    assert_near(tk.cable_cable, 0.5, 1e-12);
    assert_near(tk.t_cable_cable, 0.0, 0.0); /* the first of equal values is kept */
    assert_int_equal(tk.contact_samples, 0);
    assert_true(isnan(tk.first_contact_t));
    assert_int_equal(cdpr_interference_along(itf, tr, 0.0, T, 0.0, &tk), -1);
    assert_int_equal(cdpr_interference_along(itf, tr, 0.0, 1e30, 1e-9, &tk), -1);
    cdpr_trajectory_destroy(tr);
    cdpr_interference_destroy(itf);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_segment_distance),
        cmocka_unit_test(test_paper_cable_pairs),
        cmocka_unit_test(test_platform_clearance),
        cmocka_unit_test(test_track_along_trajectory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

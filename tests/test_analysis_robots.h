/* test_analysis_robots.h — robots for the analysis tests, beside tests/test_robots.h:
 *  - a 6-tower robot: a regular hexagon of 12 m steel towers (radius 12 m), each with an upper cable
 *    from its top and a lower cable from 3 m, to a 200 kg box platform; the distal anchors are turned
 *    by 20 degrees from the towers' directions so that the cables have a yaw lever (rank 6);
 *  - an 8-tower robot: a regular octagon (radius 10 m) of towers with ONE cable each, alternately from
 *    14 m and from 3 m, distal anchors at 0.42 m, upper ones on the bottom rim, turned +-15 degrees:
 *    n = 8, rank 6, redundancy 2 (the barycentre's case);
 *  - a point mass with cables to fixed anchors (distal anchors at the centre of mass), for the wrench
 *    sets that are known in closed form.
 */
#ifndef CDPR_TEST_ANALYSIS_ROBOTS_H
#define CDPR_TEST_ANALYSIS_ROBOTS_H

#include "test_robots.h"

static inline void test_tower(cdpr_tower_def *t, double x, double y, double h, int rigid)
{
    memset(t, 0, sizeof *t);
    t->base = cdpr_v3(x, y, 0.0);
    t->height = h;
    t->E = 200e9;
    t->outer_diameter = 0.6;
    t->wall = 0.012;
    t->rigid = rigid;
}

static inline void test_hexagon_robot(test_robot *r, int rigid)
{
    memset(r, 0, sizeof *r);
    r->def = cdpr_default_robot_def();
    r->def.n_towers = 6;
    r->def.n_cables = 12;
    for (int j = 0; j < 6; ++j) {
        double a = j * TEST_PI / 3.0;
        test_tower(&r->towers[j], 12.0 * cos(a), 12.0 * sin(a), 12.0, rigid);
        for (int k = 0; k < 2; ++k) {
            cdpr_cable_def *c = &r->cables[j + 6 * k];
            *c = cdpr_default_cable_def();
            c->tower = j;
            c->height = k == 0 ? 12.0 : 3.0;
            double b = a + (k == 0 ? 1.0 : -1.0) * 20.0 * TEST_PI / 180.0;
            c->distal = cdpr_v3(0.35 * cos(b), 0.35 * sin(b), k == 0 ? -0.2 : 0.2);
            c->f_min = 10.0;
            c->f_max = 20000.0;
            c->role = k == 0 ? CDPR_ROLE_UPPER : CDPR_ROLE_LOWER;
        }
    }
    r->def.platform.mass = 200.0;
    r->def.platform.inertia = cdpr_box_inertia(200.0, 0.7, 0.7, 0.4);
    r->def.gravity = cdpr_v3(0.0, 0.0, -9.81);
    test_robot_link(r);
}

static inline void test_octagon_robot(test_robot *r, int rigid)
{
    memset(r, 0, sizeof *r);
    r->def = cdpr_default_robot_def();
    r->def.n_towers = 8;
    r->def.n_cables = 8;
    for (int j = 0; j < 8; ++j) {
        double a = j * TEST_PI / 4.0;
        test_tower(&r->towers[j], 10.0 * cos(a), 10.0 * sin(a), 14.0, rigid);
        cdpr_cable_def *c = &r->cables[j];
        *c = cdpr_default_cable_def();
        c->tower = j;
        c->height = (j % 2 == 0) ? 14.0 : 3.0;
        double b = a + ((j % 2 == 0) ? 15.0 : -15.0) * TEST_PI / 180.0; /* opposite yaw levers up and down */
        c->distal = cdpr_v3(0.42 * cos(b), 0.42 * sin(b), (j % 2 == 0) ? -0.2 : 0.2);
        c->f_min = 10.0;
        c->f_max = 15000.0;
        c->role = (j % 2 == 0) ? CDPR_ROLE_UPPER : CDPR_ROLE_LOWER;
    }
    r->def.platform.mass = 150.0;
    r->def.platform.inertia = cdpr_box_inertia(150.0, 0.6, 0.6, 0.4);
    r->def.gravity = cdpr_v3(0.0, 0.0, -9.81);
    test_robot_link(r);
}

/* A point mass (distal anchors at the centre of mass) on cables to the n fixed anchors a[]. */
static inline void test_point_mass_robot(test_robot *r, int n, const cdpr_vec3 *a, double f_min, double f_max,
                                         cdpr_vec3 gravity)
{
    memset(r, 0, sizeof *r);
    r->def = cdpr_default_robot_def();
    r->def.n_towers = 0;
    r->def.n_cables = n;
    for (int i = 0; i < n; ++i) {
        cdpr_cable_def *c = &r->cables[i];
        *c = cdpr_default_cable_def();
        c->tower = -1;
        c->point = a[i];
        c->distal = cdpr_v3(0, 0, 0);
        c->f_min = f_min;
        c->f_max = f_max;
    }
    r->def.platform.mass = 10.0;
    r->def.platform.inertia = cdpr_cylinder_inertia(10.0, 0.1, 0.1);
    r->def.gravity = gravity;
    test_robot_link(r);
}

#endif

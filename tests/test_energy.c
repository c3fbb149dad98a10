/* test_energy.c — the reciprocal tower coupling is derived from one energy, the other two are not.
 *
 * The paper's robot (examples/paper.yaml: four 15 m towers of 0.6 m x 12 mm that bend ~7 mm, two cables
 * on each) with every dissipation off (cable viscosity eta = 0, media damping 0, no damper), released
 * from 0.5 / -0.3 / 0.8 mm and 0.2 / -0.1 / 0.3 mrad off its static equilibrium, integrated by cdpr_sim
 * (dp45, rtol 1e-11, atol 1e-12). The test writes the energy out itself, from the state and the rest
 * lengths alone:
 *   E = 1/2 m |v|^2 + 1/2 w . J w - m g . r_c                       (platform)
 *     + sum_a 1/2 k_a s_a^2                                          (cables, k = E S / l0; all taut)
 *     + sum_towers 1/2 (F_x^T C F_x + F_y^T C F_y)                    (towers' bending, eq. 7's beam)
 * where, per tower, the loads F_b = T_b h_b, the stretches s_a = g_a - sum_b G_ab T_b (g = L - l0) and the
 * tensions T = k s come from the test's own solve of (I + K G) T = K g, with C the cantilever influence
 * matrix written here and G_ab = C_ab (h_b . q_a) (q_a = h_a; the paper's rule q_a = h_a / |h_a|).
 * Checks:
 *  (a) reciprocal coupling: E is conserved to 1e-6 of the oscillation's energy over 100 s (measured
 *      3.7e-7; the change is the integrator's: 5.4e-6 at rtol 1e-9, 1.2e-6 at 1e-10, 2.3e-7 at 1e-12);
 *      the test's tensions are the plant's;
 *  (b) paper and projected couplings, 10 s: the same energy is not conserved (the check can fail;
 *      measured 1.09 and 3.8e-3 of the oscillation's energy);
 *  (c) the 6 x 6 stiffness -d(net wrench)/d(CoM displacement, rotation vector) at the static equilibrium,
 *      by central differences of cdpr_static_residual, is symmetric to rounding under the reciprocal
 *      coupling (6e-11 of its largest entry), and not under the other two (the force-per-rad against
 *      moment-per-m entries: 3.2e4 N paper, 80 N projected);
 *  (d) the static sag of the paper run under each coupling (docs/model.md has them from cdpr modes: 10.83 mm
 *      paper, 8.375 mm reciprocal, 8.377 mm projected).
 */
#include <stdlib.h>

#include "cdpr/plant.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr/statics.h"
#include "cdpr/trajectory.h"
#include "cdpr_test.h"
#include "test_robots.h"

enum { NC = 8, NT = 4 };

typedef struct paper_case {
    cdpr_scenario sc;
    cdpr_model *m;
    double EI[NT];
} paper_case;

static void print_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    (void)user;
    print_error("%s:%d:%d: %s: %s\n", file, line, col, path, message);
}

/* The paper scenario with the given coupling; dissipation off when lossless. */
static void paper_case_load(paper_case *pc, cdpr_tower_coupling coupling, int lossless)
{
    const char *text = cdpr_paper_scenario_yaml();
    memset(pc, 0, sizeof *pc);
    assert_int_equal(cdpr_scenario_load_string("paper", text, strlen(text), NULL, 0, &pc->sc, print_diag, NULL), CDPR_OK);
    cdpr_robot_def *r = &pc->sc.robot;
    assert_int_equal(r->n_cables, NC);
    assert_int_equal(r->n_towers, NT);
    r->tower_coupling = coupling;
    r->damper.enabled = 0;
    if (lossless) {
        r->damping_linear = r->damping_angular = 0.0;
        for (int i = 0; i < NC; ++i) pc->sc.cables[i].eta = 0.0;
    }
    for (int j = 0; j < NT; ++j) {
        const cdpr_tower_def *t = &pc->sc.towers[j];
        assert_false(t->rigid);
        double D = t->outer_diameter, d = D - 2.0 * t->wall;
        pc->EI[j] = t->E * (t->I != 0.0 ? t->I : TEST_PI / 64.0 * (D * D * D * D - d * d * d * d));
    }
    char err[256] = "";
    cdpr_status st = cdpr_model_create(r, &pc->m, err, sizeof err);
    if (st != CDPR_OK) print_error("%s\n", err);
    assert_int_equal(st, CDPR_OK);
}

static void paper_case_free(paper_case *pc)
{
    cdpr_model_destroy(pc->m);
    cdpr_scenario_free(&pc->sc);
}

/* Deflection at height z of a cantilever clamped at 0 per N of horizontal load at height a (eq. 7 generalised). */
static double influence(double EI, double z, double a)
{
    return z <= a ? z * z * (3 * a - z) / (6 * EI) : a * a * (3 * z - a) / (6 * EI);
}

/* Solves A x = b (n x n, row-major, n <= NC) by Gaussian elimination with partial pivoting. */
static void gauss(int n, double A[NC][NC], double *b)
{
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
        for (int k = 0; k < n; ++k) {
            double t = A[c][k];
            A[c][k] = A[p][k];
            A[p][k] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < n; ++r) {
            double f = A[r][c] / A[c][c];
            for (int k = c; k < n; ++k) A[r][k] -= f * A[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; --r) {
        for (int k = r + 1; k < n; ++k) b[r] -= A[r][k] * b[k];
        b[r] /= A[r][r];
    }
}

typedef struct energy_parts {
    double kinetic, gravity, cables, towers, total;
    double T[NC];      /* the test's tensions */
    double min_bdl;    /* smallest b * stretch (the law is linear above a + 36.8) */
} energy_parts;

/* The energy of state y under rest lengths l0, written out from the definitions (see the header). */
static energy_parts energy(const paper_case *pc, const double *l0, const double *y)
{
    const cdpr_robot_def *r = &pc->sc.robot;
    const cdpr_model *m = pc->m;
    energy_parts e = {0};
    cdpr_vec3 rc = cdpr_v3(y[0], y[1], y[2]), v = cdpr_v3(y[7], y[8], y[9]), w = cdpr_v3(y[10], y[11], y[12]);
    cdpr_mat3 R = cdpr_q_to_m3(cdpr_q_normalize((cdpr_quat){y[3], y[4], y[5], y[6]}));
    const double *J = r->platform.inertia.m;
    double mass = r->platform.mass;
    e.kinetic = 0.5 * mass * cdpr_v3_dot(v, v) +
                0.5 * (w.x * (J[0] * w.x + J[1] * w.y + J[2] * w.z) + w.y * (J[3] * w.x + J[4] * w.y + J[5] * w.z) +
                       w.z * (J[6] * w.x + J[7] * w.y + J[8] * w.z));
    e.gravity = -mass * cdpr_v3_dot(r->gravity, rc);
    e.min_bdl = HUGE_VAL;
    for (int t = 0; t < NT; ++t) {
        int idx[NC], k = 0;
        for (int i = 0; i < NC; ++i)
            if (r->cables[i].tower == t) idx[k++] = i;
        double z[NC], hx[NC], hy[NC], qx[NC], qy[NC], kk[NC], g[NC], A[NC][NC], T[NC];
        const cdpr_tower_def *tw = &r->towers[t];
        for (int a = 0; a < k; ++a) {
            const cdpr_cable_def *c = &r->cables[idx[a]];
            cdpr_vec3 anchor = cdpr_v3(tw->base.x, tw->base.y, tw->base.z + c->height);
            cdpr_vec3 p = cdpr_v3_add(rc, cdpr_m3_mul_v(R, cdpr_v3_sub(c->distal, r->platform.com)));
            cdpr_vec3 l = cdpr_v3_sub(anchor, p);
            double L = cdpr_v3_norm(l);
            z[a] = c->height;
            hx[a] = -l.x / L;
            hy[a] = -l.y / L;
            double hn = r->tower_coupling == CDPR_TOWER_PAPER ? hypot(hx[a], hy[a]) : 1.0;
            qx[a] = hx[a] / hn;
            qy[a] = hy[a] / hn;
            kk[a] = c->E * c->area / l0[idx[a]];
            g[a] = L - l0[idx[a]];
        }
        for (int a = 0; a < k; ++a) {
            for (int b = 0; b < k; ++b)
                A[a][b] = (a == b) + kk[a] * influence(pc->EI[t], z[a], z[b]) * (hx[b] * qx[a] + hy[b] * qy[a]);
            T[a] = kk[a] * g[a];
        }
        gauss(k, A, T);
        for (int a = 0; a < k; ++a) {
            double s = T[a] / kk[a];
            e.cables += 0.5 * kk[a] * s * s;
            e.T[idx[a]] = T[a];
            e.min_bdl = fmin(e.min_bdl, r->cables[idx[a]].act_b * s - r->cables[idx[a]].act_a);
            for (int b = 0; b < k; ++b)
                e.towers += 0.5 * influence(pc->EI[t], z[a], z[b]) * T[a] * T[b] * (hx[a] * hx[b] + hy[a] * hy[b]);
        }
        (void)m;
    }
    e.total = e.kinetic + e.gravity + e.cables + e.towers;
    return e;
}

static cdpr_trajectory *hold_at(cdpr_vec3 center)
{
    cdpr_trajectory_def td = cdpr_default_trajectory_def();
    td.kind = CDPR_TRAJ_HOLD;
    td.center = center;
    cdpr_trajectory *traj = NULL;
    char err[256] = "";
    assert_int_equal(cdpr_trajectory_create(&td, &traj, err, sizeof err), CDPR_OK);
    return traj;
}

static void print_issue(void *user, const char *path, const char *message)
{
    (void)user;
    print_error("%s: %s\n", path, message);
}

/* Releases the lossless paper robot off its equilibrium for duration s and returns the worst energy
 * change relative to the oscillation's energy. */
static double energy_run(cdpr_tower_coupling coupling, double duration, const char *name)
{
    paper_case pc;
    paper_case_load(&pc, coupling, 1);
    const cdpr_model *m = pc.m;
    cdpr_trajectory *traj = hold_at(cdpr_v3(0, 0, 4));
    cdpr_sim_def sd = pc.sc.simulation; /* the paper's rest lengths (pre-tensioned), tolerances tightened */
    sd.duration = duration;
    sd.rtol = 1e-11;
    sd.atol = 1e-12;
    sd.method = CDPR_METHOD_DP45;
    sd.sampled_inputs = 0;
    sd.initial_state_given = 0;
    cdpr_output_def od = cdpr_default_output_def();
    od.rate = 20.0;
    cdpr_sim *sim = NULL;
    /* first the static equilibrium the sim starts from, then the release from a displaced state */
    assert_int_equal(cdpr_sim_create(m, traj, &sd, &od, &sim, print_issue, NULL), CDPR_OK);
    double l0[NC], yeq[CDPR_NY], y0[CDPR_NY];
    cdpr_sim_commanded_rest_lengths(sim, 0.0, l0, NULL);
    memcpy(yeq, cdpr_sim_state(sim), sizeof yeq);
    cdpr_sim_destroy(sim);
    cdpr_pose eq = cdpr_plant_pose(m, yeq);
    const double dpose[6] = {5e-4, -3e-4, 8e-4, 2e-4, -1e-4, 3e-4};
    sd.initial_state_given = 1;
    for (int k = 0; k < 3; ++k) sd.initial_pose[k] = (&eq.p.x)[k] + dpose[k];
    for (int k = 0; k < 3; ++k) sd.initial_pose[3 + k] = eq.rpy[k] + dpose[3 + k];
    memset(sd.initial_twist, 0, sizeof sd.initial_twist);
    assert_int_equal(cdpr_sim_create(m, traj, &sd, &od, &sim, print_issue, NULL), CDPR_OK);
    memcpy(y0, cdpr_sim_state(sim), sizeof y0);
    energy_parts e_eq = energy(&pc, l0, yeq), e0 = energy(&pc, l0, y0);
    double E_osc = e0.total - e_eq.total;
    assert_true(E_osc > 0.0);
    /* the test's tower solve is the plant's (the plant's stretch law, its coupling rule) */
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    int nc = cdpr_sim_columns(sim, NULL);
    double *row = malloc(sizeof(double) * (size_t)nc);
    double worst = 0.0, ke_max = 0.0, worst_T = 0.0, tower_max = 0.0, min_bdl = HUGE_VAL;
    while (cdpr_sim_next_row(sim, row) == CDPR_OK) {
        const double *y = cdpr_sim_state(sim);
        energy_parts e = energy(&pc, l0, y);
        worst = fmax(worst, fabs(e.total - e0.total));
        ke_max = fmax(ke_max, e.kinetic);
        tower_max = fmax(tower_max, e.towers);
        min_bdl = fmin(min_bdl, e.min_bdl);
        assert_int_equal(cdpr_plant_forces(m, w, &in, y), 0);
        for (int i = 0; i < NC; ++i) worst_T = fmax(worst_T, fabs(w->tension[i] - e.T[i]) / e.T[i]);
    }
    cdpr_sim_stats st = cdpr_sim_get_stats(sim);
    print_message("%s coupling, %.0f s lossless: oscillation energy %.4g J (peak kinetic %.4g J, towers store %.4g J), "
                  "worst |dE| = %.3g J = %.3g of it; tensions against the plant's %.2g (relative); b dl - a >= %.0f; "
                  "%ld steps, %ld rhs, %ld tower failures\n",
                  name, st.t, E_osc, ke_max, tower_max, worst, worst / E_osc, worst_T, min_bdl, st.steps,
                  st.rhs_evals, st.tower_failures);
    assert_true(st.t > duration - 1e-6);
    assert_true(ke_max > 0.25 * E_osc);       /* it did oscillate (E is not the paper rule's energy) */
    assert_true(min_bdl > 37.0);              /* every cable stayed taut: the law is k s exactly */
    assert_true(worst_T < 1e-9);              /* the energy's tensions are the plant's */
    assert_int_equal(st.tower_failures, 0);
    free(row);
    cdpr_plant_work_destroy(w);
    cdpr_sim_destroy(sim);
    cdpr_trajectory_destroy(traj);
    paper_case_free(&pc);
    return worst / E_osc;
}

static void test_energy_reciprocal_100s(void **state)
{
    (void)state;
    double rel = energy_run(CDPR_TOWER_RECIPROCAL, 100.0, "reciprocal");
    assert_true(rel < 1e-6);
}

static void test_energy_not_conserved_paper_projected(void **state)
{
    (void)state;
    double paper = energy_run(CDPR_TOWER_PAPER, 10.0, "paper");
    double projected = energy_run(CDPR_TOWER_PROJECTED, 10.0, "projected");
    assert_true(paper > 1e-2);
    assert_true(projected > 1e-4);
}

/* ---- (c) stiffness ---- */

/* The pose whose centre of mass is moved by x[0..2] and whose attitude is turned by the world rotation
 * vector x[3..5]. */
static cdpr_pose perturbed(const cdpr_model *m, cdpr_pose p, const double x[6])
{
    cdpr_mat3 R = cdpr_m3_from_rpy(p.rpy[0], p.rpy[1], p.rpy[2]);
    cdpr_mat3 R2 = cdpr_m3_mul(test_rotvec(cdpr_v3(x[3], x[4], x[5])), R);
    cdpr_vec3 c = cdpr_v3_add(p.p, cdpr_m3_mul_v(R, m->platform.com));
    cdpr_pose out;
    out.p = cdpr_v3_sub(cdpr_v3_add(c, cdpr_v3(x[0], x[1], x[2])), cdpr_m3_mul_v(R2, m->platform.com));
    cdpr_m3_to_rpy(R2, out.rpy);
    return out;
}

typedef struct stiffness_result {
    double asym_trans; /* N/m, largest |K_ij - K_ji| of the translational block */
    double asym_mixed; /* N, largest |K_ij - K_ji| between a force per rad and a moment per m */
    double asym_rel;   /* largest |K_ij - K_ji| / max |K| over the whole matrix (mixed units) */
    double kzz;        /* N/m */
    double sag;        /* m, the equilibrium's height below the target */
} stiffness_result;

static stiffness_result stiffness_case(cdpr_tower_coupling coupling)
{
    paper_case pc;
    paper_case_load(&pc, coupling, 0);
    const cdpr_model *m = pc.m;
    cdpr_trajectory *traj = hold_at(cdpr_v3(0, 0, 4));
    cdpr_sim_def sd = pc.sc.simulation;
    sd.duration = 0.0;
    cdpr_output_def od = cdpr_default_output_def();
    cdpr_sim *sim = NULL;
    assert_int_equal(cdpr_sim_create(m, traj, &sd, &od, &sim, print_issue, NULL), CDPR_OK);
    double l0[NC];
    cdpr_sim_commanded_rest_lengths(sim, 0.0, l0, NULL);
    cdpr_pose eq = cdpr_plant_pose(m, cdpr_sim_state(sim));
    cdpr_sim_destroy(sim);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double K[6][6], res0[6], kmax = 0.0;
    cdpr_static_residual(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), eq, res0);
    for (int i = 0; i < 6; ++i) assert_true(fabs(res0[i]) < 1e-9 * m->mass * 9.81); /* at equilibrium */
    const double h[6] = {1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5};
    for (int j = 0; j < 6; ++j) {
        double x[6] = {0}, rp[6], rm[6];
        x[j] = h[j];
        cdpr_static_residual(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), perturbed(m, eq, x), rp);
        x[j] = -h[j];
        cdpr_static_residual(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), perturbed(m, eq, x), rm);
        for (int i = 0; i < 6; ++i) K[i][j] = -(rp[i] - rm[i]) / (2.0 * h[j]);
    }
    stiffness_result sr = {0};
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) kmax = fmax(kmax, fabs(K[i][j]));
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            double a = fabs(K[i][j] - K[j][i]);
            if (i < 3 && j < 3) sr.asym_trans = fmax(sr.asym_trans, a);
            if (i < 3 && j >= 3) sr.asym_mixed = fmax(sr.asym_mixed, a);
            sr.asym_rel = fmax(sr.asym_rel, a / kmax);
        }
    sr.kzz = K[2][2];
    sr.sag = 4.0 - eq.p.z;
    assert_int_equal(w->tower_failures, 0);
    cdpr_plant_work_destroy(w);
    cdpr_trajectory_destroy(traj);
    paper_case_free(&pc);
    return sr;
}

static void test_stiffness_symmetric(void **state)
{
    (void)state;
    const char *names[3] = {"paper", "projected", "reciprocal"};
    const cdpr_tower_coupling rules[3] = {CDPR_TOWER_PAPER, CDPR_TOWER_PROJECTED, CDPR_TOWER_RECIPROCAL};
    stiffness_result sr[3];
    for (int c = 0; c < 3; ++c) {
        sr[c] = stiffness_case(rules[c]);
        print_message("%-10s coupling: static sag %.3f mm, K_zz %.4g N/m; asymmetry of K: %.3g N/m (translation), "
                      "%.3g N (force per rad against moment per m), %.3g of max |K| (all)\n", names[c], 1e3 * sr[c].sag,
                      sr[c].kzz, sr[c].asym_trans, sr[c].asym_mixed, sr[c].asym_rel);
    }
    /* reciprocal: symmetric to the rounding of the central differences (|res| ~ 3e3 N known to ~1e-12
     * relative, h = 1e-5: ~1e-3 N/m); the others are not */
    assert_true(sr[2].asym_trans < 1e-2);
    assert_true(sr[2].asym_mixed < 1e-2);
    assert_true(sr[2].asym_rel < 1e-8);
    /* the paper's rule and the projection couple translation and tilt unequally both ways (a cable's
     * force on the platform and its stretch do not come from one function) */
    assert_true(sr[0].asym_mixed > 1e3);
    assert_true(sr[0].asym_rel > 1e-3);
    assert_true(sr[1].asym_mixed > 1.0);
    assert_true(sr[1].asym_rel > 1e-6);
    /* the couplings differ in the cables' elongation, hence in the sag: paper (|h| = 1 in the elongation)
     * sags more than projected and reciprocal, which share the stretch L + u . d to first order */
    assert_true(sr[0].sag > sr[2].sag + 1e-3);
    assert_true(fabs(sr[1].sag - sr[2].sag) < 1e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stiffness_symmetric),
        cmocka_unit_test(test_energy_not_conserved_paper_projected),
        cmocka_unit_test(test_energy_reciprocal_100s),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_analysis_modes.c — the linearised plant and its modes:
 *  - a single vertical cable by hand (vertical spring E S / l0, pendulum g / L, damping eta S / l0);
 *  - the stiffness against finite differences of the static equilibrium under small loads (towers bending,
 *    the non-reciprocal `paper` coupling included);
 *  - every mode of the paper robot against free-vibration runs of the time-domain engine started on the
 *    mode: the damped frequency within 1 % and the damping ratio within 5 %;
 *  - the damper's degree of freedom (eq. 18) in K, C and M;
 *  - the repeated lateral pair of a robot with a 90-degree symmetry (the octagon): two shapes, each the
 *    other turned by 90 degrees about z, not one whirl reported twice. */
#include <stdlib.h>
#include <string.h>

#include "cdpr/modes.h"
#include "cdpr/scenario.h"
#include "cdpr/sim.h"
#include "cdpr/statics.h"
#include "analysis/alg.h"
#include "test_analysis_robots.h"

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

static void test_vertical_cable_by_hand(void **state)
{
    (void)state;
    test_robot r;
    test_pendulum_robot(&r, 350.0, 10.0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double l0 = 6.0;
    cdpr_linearisation lin;
    cdpr_pose guess = {cdpr_v3(0, 0, 3.99), {0, 0, 0}};
    assert_int_equal(cdpr_linearise(m, w, &l0, guess, NULL, &lin), CDPR_OK);
    double ES = m->cables[0].law.ES, etaS = m->cables[0].law.etaS, mass = 350.0, g = 9.81;
    double L = 10.0 - lin.pose.p.z; /* the stretched length */
    assert_near(L, l0 + mass * g * l0 / ES, 1e-9);
    /* stiffness: E S / l0 vertically, T / L sideways (the tension's geometric stiffness), no rotation */
    assert_near(lin.K[6 * 2 + 2], ES / l0, 1e-6 * ES / l0);
    assert_near(lin.K[0], mass * g / L, 1e-6 * mass * g / L);
    assert_near(lin.K[7], mass * g / L, 1e-6 * mass * g / L);
    assert_near(lin.C[6 * 2 + 2], etaS / l0, 1e-6 * etaS / l0);
    int seen_v = 0, seen_p = 0, rigid = 0;
    double wv = sqrt(ES / l0 / mass), wp = sqrt(g / L), zv = etaS / l0 / (2.0 * sqrt(ES / l0 * mass));
    for (int k = 0; k < lin.n_modes; ++k) {
        const cdpr_mode *md = &lin.modes[k];
        if (md->rigid_body) {
            ++rigid;
            continue;
        }
        double wn = 2 * TEST_PI * md->frequency_hz;
        if (md->dominant == 2) {
            ++seen_v;
            assert_near(wn, wv, 1e-6 * wv);
            assert_near(md->damping_ratio, zv, 1e-6 * zv);
        } else {
            ++seen_p;
            assert_true(md->dominant == 0 || md->dominant == 1);
            assert_near(wn, wp, 1e-6 * wp);
            assert_near(md->damping_ratio, 0.0, 1e-9);
        }
    }
    assert_int_equal(seen_v, 1);
    assert_int_equal(seen_p, 2);
    assert_int_equal(rigid, 3); /* a cable at the centre of mass holds no rotation */
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* the rotation vector of R1 R0^T (small) */
static cdpr_vec3 rotation_between(cdpr_pose a, cdpr_pose b)
{
    cdpr_mat3 R0 = cdpr_m3_from_rpy(a.rpy[0], a.rpy[1], a.rpy[2]), R1 = cdpr_m3_from_rpy(b.rpy[0], b.rpy[1], b.rpy[2]);
    cdpr_mat3 D = cdpr_m3_mul(R1, cdpr_m3_transpose(R0));
    return cdpr_v3(0.5 * (D.m[7] - D.m[5]), 0.5 * (D.m[2] - D.m[6]), 0.5 * (D.m[3] - D.m[1]));
}

/* K^-1 against the displacement under small loads: for load k (+-0.5 N or N*m about the CoM), the
 * equilibrium moves by C e_k with C = K^-1; central differences of the solved equilibria. */
static void stiffness_by_equilibria(cdpr_pose target)
{
    test_robot r;
    test_square_robot(&r, 0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    double ref[8], T[8], l0[8];
    for (int i = 0; i < 8; ++i) ref[i] = 2000.0;
    assert_int_equal(cdpr_tension_distribution(m, target, ref, T), 0);
    cdpr_rest_lengths_for_tensions(m, target, T, l0);
    cdpr_linearisation lin;
    cdpr_linearise_def ld = cdpr_default_linearise_def();
    assert_int_equal(cdpr_linearise(m, w, l0, target, &ld, &lin), CDPR_OK);
    assert_true(lin.K_asymmetry > 1e-4); /* the paper coupling: not reciprocal */
    double K[36], Kinv[36];
    for (int i = 0; i < 36; ++i) K[i] = lin.K[i];
    /* invert K column by column with the test's own Gauss-Jordan */
    double A[6][12];
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 12; ++j) A[i][j] = j < 6 ? K[6 * i + j] : (j - 6 == i ? 1.0 : 0.0);
    for (int c = 0; c < 6; ++c) {
        int p = c;
        for (int i = c + 1; i < 6; ++i)
            if (fabs(A[i][c]) > fabs(A[p][c])) p = i;
        for (int j = 0; j < 12; ++j) { double t = A[c][j]; A[c][j] = A[p][j]; A[p][j] = t; }
        double d = A[c][c];
        for (int j = 0; j < 12; ++j) A[c][j] /= d;
        for (int i = 0; i < 6; ++i)
            if (i != c) {
                double f = A[i][c];
                for (int j = 0; j < 12; ++j) A[i][j] -= f * A[c][j];
            }
    }
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) Kinv[6 * i + j] = A[i][j + 6];
    const double load = 0.5; /* small: the yaw restoring moment of this layout is strongly nonlinear */
    for (int k = 0; k < 6; ++k) {
        double col[6];
        cdpr_pose eq[2];
        for (int s = 0; s < 2; ++s) {
            double sg = s ? -1.0 : 1.0;
            cdpr_vec3 F = cdpr_v3(k == 0 ? sg * load : 0, k == 1 ? sg * load : 0, k == 2 ? sg * load : 0);
            cdpr_vec3 M = cdpr_v3(k == 3 ? sg * load : 0, k == 4 ? sg * load : 0, k == 5 ? sg * load : 0);
            double rr;
            assert_int_equal(cdpr_static_equilibrium(m, w, l0, F, M, lin.pose, &eq[s], &rr), CDPR_OK);
        }
        cdpr_vec3 dp = cdpr_v3_sub(eq[0].p, eq[1].p), dr = rotation_between(eq[1], eq[0]);
        double d[6] = {dp.x, dp.y, dp.z, dr.x, dr.y, dr.z};
        double big = 0.0;
        for (int i = 0; i < 6; ++i) {
            col[i] = d[i] / (2.0 * load);
            big = fmax(big, fabs(Kinv[6 * i + k]));
        }
        for (int i = 0; i < 6; ++i) assert_near(col[i], Kinv[6 * i + k], 1e-4 * big);
    }
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

static void test_stiffness_against_equilibria(void **state)
{
    (void)state;
    stiffness_by_equilibria((cdpr_pose){cdpr_v3(0, 0, 4.0), {0, 0, 0}});
    stiffness_by_equilibria((cdpr_pose){cdpr_v3(2.0, -1.0, 5.0), {0, 0, 0}});
}

/* ---- free vibration in the engine ---- */

typedef struct run_out {
    double f, zeta; /* measured damped frequency (Hz) and damping ratio */
} run_out;

/* Starts the engine at eq + eps Re(q), velocity eps Re(lambda q) (the mode alone, to first order),
 * records coordinate `coord` of the pose and measures its zero crossings (frequency) and the decay of
 * its peaks (damping). */
static run_out free_vibration(const cdpr_model *m, cdpr_scenario *sc, const cdpr_linearisation *lin, const cdpr_mode *md)
{
    run_out out = {0, 0};
    double eps = 1e-4, q[6], v[6];
    for (int i = 0; i < 6; ++i) {
        q[i] = eps * md->q_re[i];
        v[i] = eps * (md->lambda_re * md->q_re[i] - md->lambda_im * md->q_im[i]);
    }
    /* the platform origin is the centre of mass on the paper robot: the coordinates are the pose's */
    cdpr_mat3 R0 = cdpr_m3_from_rpy(lin->pose.rpy[0], lin->pose.rpy[1], lin->pose.rpy[2]);
    cdpr_vec3 phi = cdpr_v3(q[3], q[4], q[5]);
    double a = cdpr_v3_norm(phi);
    cdpr_mat3 Q = cdpr_m3_identity();
    if (a > 0.0) {
        cdpr_mat3 Rr = test_rotvec(phi);
        Q = Rr;
    }
    double rpy[3];
    cdpr_m3_to_rpy(cdpr_m3_mul(Q, R0), rpy);
    cdpr_mat3 R = cdpr_m3_mul(Q, R0);
    cdpr_vec3 wb = cdpr_m3_tmul_v(R, cdpr_v3(v[3], v[4], v[5]));
    double pose[6] = {lin->pose.p.x + q[0], lin->pose.p.y + q[1], lin->pose.p.z + q[2], rpy[0], rpy[1], rpy[2]};
    double twist[6] = {v[0], v[1], v[2], wb.x, wb.y, wb.z};
    sc->simulation.initial_state_given = 1;
    memcpy(sc->simulation.initial_pose, pose, sizeof pose);
    memcpy(sc->simulation.initial_twist, twist, sizeof twist);
    double fd = md->damped_frequency_hz, zeta = md->damping_ratio;
    /* about 12 periods, or until the amplitude is down by e^-6 */
    double dur = fmin(12.0 / fd, 6.0 / (zeta * 2 * TEST_PI * md->frequency_hz));
    sc->simulation.duration = dur;
    sc->output.rate = fmax(400.0, 200.0 * fd);
    cdpr_trajectory *tr = NULL;
    char err[256];
    assert_int_equal(cdpr_trajectory_create(&sc->trajectory, &tr, err, sizeof err), CDPR_OK);
    cdpr_sim_modules mods = cdpr_scenario_modules(sc);
    cdpr_sim *s = NULL;
    assert_int_equal(cdpr_sim_create_with(m, tr, &sc->simulation, &sc->output, &mods, &s, issue, NULL), CDPR_OK);
    int nc = cdpr_sim_columns(s, NULL);
    long nr = cdpr_sim_row_count(s);
    double *row = malloc(sizeof(double) * (size_t)nc);
    double *t = malloc(sizeof(double) * (size_t)nr), *x = malloc(sizeof(double) * (size_t)nr);
    int coord = md->dominant < 6 ? md->dominant : 5;
    double eqv[6] = {lin->pose.p.x, lin->pose.p.y, lin->pose.p.z, lin->pose.rpy[0], lin->pose.rpy[1], lin->pose.rpy[2]};
    for (long k = 0; k < nr; ++k) {
        assert_int_equal(cdpr_sim_next_row(s, row), CDPR_OK);
        t[k] = row[0];
        x[k] = row[1 + coord] - eqv[coord];
    }
    /* zero crossings by linear interpolation */
    double first = -1.0, last = -1.0;
    int crossings = 0;
    for (long k = 1; k < nr; ++k)
        if ((x[k - 1] < 0.0 && x[k] >= 0.0) || (x[k - 1] > 0.0 && x[k] <= 0.0)) {
            double tc = t[k - 1] + (t[k] - t[k - 1]) * x[k - 1] / (x[k - 1] - x[k]);
            if (crossings == 0) first = tc;
            last = tc;
            crossings++;
        }
    if (crossings >= 3) out.f = (crossings - 1) / (2.0 * (last - first));
    /* decay: least squares of log |peak| against time over the peaks between crossings */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int np = 0;
    long k0 = 0;
    for (long k = 1; k < nr; ++k) {
        int cross = (x[k - 1] < 0.0) != (x[k] < 0.0);
        if (!cross) continue;
        if (k0 > 0) {
            double peak = 0.0, tp = 0.0;
            for (long j = k0; j < k; ++j)
                if (fabs(x[j]) > peak) { peak = fabs(x[j]); tp = t[j]; }
            sx += tp;
            sy += log(peak);
            sxx += tp * tp;
            sxy += tp * log(peak);
            np++;
        }
        k0 = k;
    }
    if (np >= 3) {
        double slope = (np * sxy - sx * sy) / (np * sxx - sx * sx); /* = Re(lambda) */
        double wd = 2 * TEST_PI * out.f;
        out.zeta = -slope / sqrt(slope * slope + wd * wd);
    }
    print_message("mode %-5s: %.5f Hz (linearised %.5f), zeta %.5f (linearised %.5f), %d crossings\n",
                  cdpr_mode_coordinate_name(md->dominant), out.f, fd, out.zeta, zeta, crossings);
    free(row);
    free(t);
    free(x);
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    return out;
}

static void test_modes_against_simulation(void **state)
{
    (void)state;
    const char *sets[] = {"damper.enabled=false", "wind.enabled=false", "control.enabled=false", "control.observe=false",
                          "filter.enabled=false", "trajectory.kind=hold", "simulation.rtol=1e-10", "simulation.atol=1e-12"};
    cdpr_scenario sc;
    const char *yaml = cdpr_paper_scenario_yaml();
    assert_int_equal(cdpr_scenario_load_string("paper", yaml, strlen(yaml), sets, 8, &sc, diag, NULL), CDPR_OK);
    cdpr_model *m = NULL;
    char err[256];
    assert_int_equal(cdpr_model_create(&sc.robot, &m, err, sizeof err), CDPR_OK);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_trajectory *tr = NULL;
    assert_int_equal(cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err), CDPR_OK);
    cdpr_traj_sample ts;
    cdpr_trajectory_eval(tr, 0.0, &ts);
    cdpr_trajectory_destroy(tr);
    cdpr_pose target = {ts.p, {ts.rpy[0], ts.rpy[1], ts.rpy[2]}};
    double l0[8];
    assert_int_equal(cdpr_rest_lengths_for_pose(m, &sc.simulation, target, l0), 0);
    cdpr_linearisation lin;
    assert_int_equal(cdpr_linearise(m, w, l0, target, NULL, &lin), CDPR_OK);
    assert_int_equal(lin.n_dof, 6);
    assert_true(lin.stable);
    for (int k = 0; k < lin.n_modes; ++k) {
        run_out r = free_vibration(m, &sc, &lin, &lin.modes[k]);
        double fd = lin.modes[k].damped_frequency_hz;
        assert_true(fabs(r.f - fd) <= 0.01 * fd);
        assert_true(fabs(r.zeta - lin.modes[k].damping_ratio) <= 0.05 * lin.modes[k].damping_ratio);
    }
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
}

/* The damper (eq. 18): its axial inertia is the seventh mass, its spring and dashpot couple its angle
 * to the platform's rotation about the platform's z axis (e_z = R e3), K_6 += c_d e e^T with
 * e = (0, 0, 0, e_z, -1). */
static void test_damper_degree_of_freedom(void **state)
{
    (void)state;
    test_robot r;
    test_square_robot(&r, 1);
    r.def.damper = cdpr_default_damper_def();
    r.def.damper.enabled = 1;
    r.def.damper.stiffness = 400.0;
    r.def.damper.damping = 17.0;
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose target = {cdpr_v3(0.5, 0.3, 4.0), {0.005, -0.003, 0.0}};
    double ref[8], T[8], l0[8];
    for (int i = 0; i < 8; ++i) ref[i] = 2000.0;
    assert_int_equal(cdpr_tension_distribution(m, target, ref, T), 0);
    cdpr_rest_lengths_for_tensions(m, target, T, l0);
    cdpr_linearisation a, b;
    cdpr_linearise_def ld = cdpr_default_linearise_def();
    assert_int_equal(cdpr_linearise(m, w, l0, target, &ld, &a), CDPR_OK);
    ld.with_damper = 0;
    assert_int_equal(cdpr_linearise(m, w, l0, target, &ld, &b), CDPR_OK);
    assert_int_equal(a.n_dof, 7);
    assert_int_equal(b.n_dof, 6);
    cdpr_mat3 R = cdpr_m3_from_rpy(a.pose.rpy[0], a.pose.rpy[1], a.pose.rpy[2]);
    double e[7] = {0, 0, 0, R.m[2], R.m[5], R.m[8], -1.0};
    for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j) {
            double k6 = (i < 6 && j < 6) ? b.K[6 * i + j] : 0.0, c6 = (i < 6 && j < 6) ? b.C[6 * i + j] : 0.0;
            assert_near(a.K[7 * i + j], k6 + 400.0 * e[i] * e[j], 1e-9 * (1.0 + fabs(k6)));
            assert_near(a.C[7 * i + j], c6 + 17.0 * e[i] * e[j], 1e-9 * (1.0 + fabs(c6)));
        }
    assert_near(a.M[48], m->damper.inertia, 0.0);
    assert_near(a.M[0], 350.0 + m->damper.mass, 1e-12);
    assert_int_equal(a.n_modes, 7);
    int dm = cdpr_linearisation_mode_of(&a, 6);
    assert_true(dm >= 0);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

/* The eigenvalue solver on a matrix with known eigenvalues: a block diagonal of rotation-scaling blocks
 * (a +- b i, one pair repeated, as the symmetric robots' x and y modes are) and real ones (0 twice, -3),
 * hidden by a similarity with a fixed non-orthogonal matrix. */
static void test_eigen_solver(void **state)
{
    (void)state;
    enum { N = 9 };
    double D[N * N] = {0};
    const double blocks[3][2] = {{-0.5, 20.0}, {-0.5, 20.0}, {-2.0, 3.0}};
    for (int k = 0; k < 3; ++k) {
        int i = 2 * k;
        D[i * N + i] = D[(i + 1) * N + i + 1] = blocks[k][0];
        D[i * N + i + 1] = blocks[k][1];
        D[(i + 1) * N + i] = -blocks[k][1];
    }
    D[6 * N + 6] = 0.0;
    D[7 * N + 7] = 0.0;
    D[8 * N + 8] = -3.0;
    double S[N * N], Si[N * N], A[N * N], T[N * N];
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) S[i * N + j] = (i == j ? 2.0 : 0.0) + 0.3 * sin(1.0 + i * 7 + j * 3);
    /* S^-1 by Gauss-Jordan */
    double G[N][2 * N];
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < 2 * N; ++j) G[i][j] = j < N ? S[i * N + j] : (j - N == i);
    for (int c = 0; c < N; ++c) {
        int p = c;
        for (int i = c + 1; i < N; ++i)
            if (fabs(G[i][c]) > fabs(G[p][c])) p = i;
        for (int j = 0; j < 2 * N; ++j) { double t = G[c][j]; G[c][j] = G[p][j]; G[p][j] = t; }
        double dd = G[c][c];
        for (int j = 0; j < 2 * N; ++j) G[c][j] /= dd;
        for (int i = 0; i < N; ++i)
            if (i != c) {
                double f = G[i][c];
                for (int j = 0; j < 2 * N; ++j) G[i][j] -= f * G[c][j];
            }
    }
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) Si[i * N + j] = G[i][j + N];
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
            double t = 0.0;
            for (int k = 0; k < N; ++k) t += S[i * N + k] * D[k * N + j];
            T[i * N + j] = t;
        }
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
            double t = 0.0;
            for (int k = 0; k < N; ++k) t += T[i * N + k] * Si[k * N + j];
            A[i * N + j] = t;
        }
    double Aw[N * N], wr[N], wi[N];
    memcpy(Aw, A, sizeof A);
    assert_int_equal(cda_eigenvalues(N, Aw, wr, wi), 0);
    const double er[N] = {-0.5, -0.5, -0.5, -0.5, -2.0, -2.0, 0.0, 0.0, -3.0};
    const double ei[N] = {20.0, -20.0, 20.0, -20.0, 3.0, -3.0, 0.0, 0.0, 0.0};
    int used[N] = {0};
    for (int k = 0; k < N; ++k) { /* every expected eigenvalue found once */
        int best = -1;
        double bd = HUGE_VAL;
        for (int i = 0; i < N; ++i)
            if (!used[i] && hypot(wr[i] - er[k], wi[i] - ei[k]) < bd) { bd = hypot(wr[i] - er[k], wi[i] - ei[k]); best = i; }
        assert_true(bd < 1e-6); /* the repeated zero is defective-free here; 1e-6 covers its sqrt(eps) spread */
        used[best] = 1;
        /* and its eigenvector: A x = lambda x */
        double xr[N], xi[N];
        if (k == 6 || k == 7) continue;
        assert_int_equal(cda_eigenvector(N, A, wr[best], wi[best], NULL, xr, xi), 0);
        for (int i = 0; i < N; ++i) {
            double ar = 0.0, ai = 0.0;
            for (int j = 0; j < N; ++j) {
                ar += A[i * N + j] * xr[j];
                ai += A[i * N + j] * xi[j];
            }
            assert_near(ar, wr[best] * xr[i] - wi[best] * xi[i], 1e-6);
            assert_near(ai, wr[best] * xi[i] + wi[best] * xr[i], 1e-6);
        }
    }
}

/* The octagon robot (four-fold symmetric: a turn by 90 degrees about z maps it onto itself) at the centre
 * with flexible towers: its lateral pair is repeated in exact arithmetic (split only by the central
 * differences), so the two modes must be the x and the y mode of one subspace, the second the first turned
 * by 90 degrees: (x, y, z, rx, ry, rz) -> (-y, x, z, -ry, rx, rz), up to sign. */
static void test_repeated_pair_of_symmetric_robot(void **state)
{
    (void)state;
    test_robot r;
    test_octagon_robot(&r, 0);
    cdpr_model *m = test_build(&r);
    cdpr_plant_work *w = cdpr_plant_work_create(m);
    cdpr_pose target = {cdpr_v3(0.0, 0.0, 5.0), {0.0, 0.0, 0.0}};
    double ref[8], T[8], l0[8];
    for (int i = 0; i < 8; ++i) ref[i] = 600.0;
    assert_int_equal(cdpr_tension_distribution(m, target, ref, T), 0);
    cdpr_rest_lengths_for_tensions(m, target, T, l0);
    cdpr_linearisation lin;
    cdpr_linearise_def ld = cdpr_default_linearise_def();
    assert_int_equal(cdpr_linearise(m, w, l0, target, &ld, &lin), CDPR_OK);
    int ix = cdpr_linearisation_mode_of(&lin, 0), iy = cdpr_linearisation_mode_of(&lin, 1);
    assert_true(ix >= 0 && iy >= 0);
    assert_int_not_equal(ix, iy);
    const cdpr_mode *a = &lin.modes[ix], *b = &lin.modes[iy];
    assert_near(a->frequency_hz, b->frequency_hz, 1e-5 * a->frequency_hz);
    double turned[6] = {-a->shape[1], a->shape[0], a->shape[2], -a->shape[4], a->shape[3], a->shape[5]};
    double dp = 0.0, dm = 0.0;
    for (int k = 0; k < 6; ++k) {
        dp = fmax(dp, fabs(b->shape[k] - turned[k]));
        dm = fmax(dm, fabs(b->shape[k] + turned[k]));
    }
    print_message("octagon lateral pair: %.6f / %.6f Hz, |y shape -+ turned x shape| = %.2e / %.2e\n", a->frequency_hz,
                  b->frequency_hz, dp, dm);
    assert_true(fmin(dp, dm) < 1e-4);
    /* each moves mostly along one lateral axis (the anchors' turn adds a little of the other), where a
     * whirl x +- i y shares its energy equally */
    print_message("energy shares x %.3g y %.3g / x %.3g y %.3g\n", a->energy[0], a->energy[1], b->energy[0], b->energy[1]);
    assert_true(a->energy[0] > 10.0 * a->energy[1]);
    assert_true(b->energy[1] > 10.0 * b->energy[0]);
    cdpr_plant_work_destroy(w);
    cdpr_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eigen_solver),
        cmocka_unit_test(test_vertical_cable_by_hand),
        cmocka_unit_test(test_stiffness_against_equilibria),
        cmocka_unit_test(test_modes_against_simulation),
        cmocka_unit_test(test_damper_degree_of_freedom),
        cmocka_unit_test(test_repeated_pair_of_symmetric_robot),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

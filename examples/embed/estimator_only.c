/* estimator_only.c — the error estimator of the paper (eq. 8-17) as a robot controller would embed it,
 * fed from a recorded run: links only the dependency-free core library (cdpr-core), no integrator, no
 * parser.
 *
 * The robot is compiled in (the paper's robot of examples/paper.yaml: a controller knows its robot).
 * Each row of the run's timeseries.csv gives what the controller has at that instant: the commanded
 * rest lengths (cable<i>_rest_length), what the load cells, levels and gyroscope measured (meas_*:
 * `cdpr run` writes them with output.measurements = true) and the target (x_ref ... yaw_ref). The
 * estimator's whole input model runs on them (cdpr_estimator_estimate: the towers' deflection predicted
 * from the measured tensions, the estimate, one refinement), and its ez is compared with the ez_est
 * column the simulation wrote: with 17 significant digits in the file they agree to 1e-12 m.
 * The estimator samples where the row does in an open-loop run (in closed loop the rest lengths a row
 * shows include the correction of that same sample, which the estimate did not yet see).
 *
 * Usage: estimator_only RUN/timeseries.csv      exit 0 when every row agrees to 1e-12 m
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/estimator.h"
#include "cdpr/model.h"

/* The paper's robot (examples/paper.yaml): four 15 m steel towers 0.6 m x 12 mm on a 20 m square, upper
 * cables from the tops to the bottom rim, lower cables at 4.25 m to the top rim, 12 mm Dyneema. */
static cdpr_model *paper_robot(void)
{
    static const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    const double r = 0.28284271247461906;
    cdpr_tower_def towers[4];
    cdpr_cable_def cables[8];
    for (int j = 0; j < 4; ++j) {
        towers[j] = cdpr_default_tower_def();
        towers[j].base = cdpr_v3(10 * sx[j], 10 * sy[j], 0);
        towers[j].height = 15;
        towers[j].E = 200e9;
        towers[j].outer_diameter = 0.6;
        towers[j].wall = 0.012;
    }
    for (int i = 0; i < 8; ++i) {
        int j = i % 4, upper = i < 4;
        cables[i] = cdpr_default_cable_def();
        cables[i].role = upper ? CDPR_ROLE_UPPER : CDPR_ROLE_LOWER;
        cables[i].tower = j;
        cables[i].height = upper ? 15 : 4.25;
        cables[i].distal = cdpr_v3(r * sx[j], r * sy[j], upper ? -0.25 : 0.25);
        cables[i].E = 130e9;
        cables[i].eta = 1e8;
        cables[i].area = 0.25 * CDPR_PI * 0.012 * 0.012;
        cables[i].act_a = 5;
        cables[i].act_b = 2e5;
        cables[i].f_max = 20000;
    }
    cdpr_robot_def def = cdpr_default_robot_def();
    def.n_towers = 4;
    def.towers = towers;
    def.n_cables = 8;
    def.cables = cables;
    def.tower_coupling = CDPR_TOWER_PAPER;
    cdpr_model *m = NULL;
    char err[256];
    if (cdpr_model_create(&def, &m, err, sizeof err) != CDPR_OK) fprintf(stderr, "estimator_only: robot: %s\n", err);
    return m;
}

enum { MAX_COLS = 512 };

/* Splits a CSV line in place into fields; returns their number. */
static int split(char *line, char **field)
{
    int n = 0;
    for (char *p = line; n < MAX_COLS;) {
        field[n++] = p;
        char *c = strchr(p, ',');
        if (!c) break;
        *c = '\0';
        p = c + 1;
    }
    char *nl = strchr(field[n - 1], '\n');
    if (nl) *nl = '\0';
    return n;
}

static int column(char **names, int n, const char *name)
{
    for (int k = 0; k < n; ++k)
        if (strcmp(names[k], name) == 0) return k;
    fprintf(stderr, "estimator_only: the run has no column %s (record it with output.measurements = true)\n", name);
    return -1;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: estimator_only RUN/timeseries.csv\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    if (!f) {
        perror(argv[1]);
        return 2;
    }
    cdpr_model *m = paper_robot();
    if (!m) return 1;
    cdpr_estimator_def ed = cdpr_default_estimator_def();
    ed.model = m;
    cdpr_estimator est;
    char err[256];
    if (cdpr_estimator_init(&est, &ed, err, sizeof err) != CDPR_OK) {
        fprintf(stderr, "estimator_only: %s\n", err);
        return 1;
    }
    static char header[1 << 16], line[1 << 16];
    char *names[MAX_COLS], *fields[MAX_COLS];
    if (!fgets(header, sizeof header, f)) return 2;
    int nc = split(header, names), n = m->n_cables;
    int c_l0[8], c_t[8], c_r[8], c_rpy[3], c_ref[6], c_est = column(names, nc, "ez_est"), bad = c_est < 0;
    const char *ref[6] = {"x_ref", "y_ref", "z_ref", "roll_ref", "pitch_ref", "yaw_ref"}, *rpy[3] = {"meas_roll", "meas_pitch", "meas_yaw"};
    for (int i = 0; i < n; ++i) {
        char a[32], b[32], c[32];
        snprintf(a, sizeof a, "cable%d_rest_length", i + 1);
        snprintf(b, sizeof b, "meas_tension%d", i + 1);
        snprintf(c, sizeof c, "meas_rise%d", i + 1);
        bad |= (c_l0[i] = column(names, nc, a)) < 0 || (c_t[i] = column(names, nc, b)) < 0 || (c_r[i] = column(names, nc, c)) < 0;
    }
    for (int k = 0; k < 3; ++k) bad |= (c_rpy[k] = column(names, nc, rpy[k])) < 0;
    for (int k = 0; k < 6; ++k) bad |= (c_ref[k] = column(names, nc, ref[k])) < 0;
    if (bad) return 2;
    long rows = 0;
    double worst = 0.0, largest = 0.0;
    while (fgets(line, sizeof line, f)) {
        if (split(line, fields) != nc) {
            fprintf(stderr, "estimator_only: row %ld has the wrong number of fields\n", rows + 1);
            return 2;
        }
        double l0[8], T[8], rise[8];
        for (int i = 0; i < n; ++i) {
            l0[i] = strtod(fields[c_l0[i]], NULL);
            T[i] = strtod(fields[c_t[i]], NULL);
            rise[i] = strtod(fields[c_r[i]], NULL);
        }
        cdpr_est_measurement meas = {T, l0, rise, {0, 0, 0}, cdpr_v3(0, 0, 0), {0, 0, 0}};
        for (int k = 0; k < 3; ++k) meas.rpy[k] = strtod(fields[c_rpy[k]], NULL);
        meas.target = cdpr_v3(strtod(fields[c_ref[0]], NULL), strtod(fields[c_ref[1]], NULL), strtod(fields[c_ref[2]], NULL));
        for (int k = 0; k < 3; ++k) meas.target_rpy[k] = strtod(fields[c_ref[3 + k]], NULL);
        cdpr_est_output out;
        cdpr_estimator_estimate(&est, &meas, &out, NULL);
        double d = fabs(out.ez - strtod(fields[c_est], NULL));
        if (d > worst) worst = d;
        if (fabs(out.ez) > largest) largest = fabs(out.ez);
        ++rows;
    }
    fclose(f);
    cdpr_model_destroy(m);
    printf("estimator_only: %ld rows; |ez - ez_est| at most %.3g m (ez up to %.3g m)\n", rows, worst, largest);
    return rows > 0 && worst <= 1e-12 && largest > 1e-3 ? 0 : 1;
}

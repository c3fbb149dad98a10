/* bench_estimators.c [KIND] [N] [FILE] — the cost of one cdpr_estimator_estimate (shift prediction, estimate,
 * refinement) of each estimator kind on the paper robot (or FILE's, e.g. examples/pulleys.yaml) near its target (lengths and tensions of a rigid
 * robot, not a consistent measurement: only the cost is of interest): N estimates (default 1000) of
 * kind 0 (paper) or 1 (cables), a tension changed a little each time. Counted by instructions, which a
 * shared machine does not change (bench/results/estimators.txt):
 *   valgrind --tool=callgrind --toggle-collect=cdpr_estimator_estimate build/bench/bench_estimators KIND [N FILE]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/cdpr.h"

int main(int argc, char **argv)
{
    int kind = argc > 1 ? atoi(argv[1]) : 0, n = argc > 2 ? atoi(argv[2]) : 1000;
    cdpr_scenario sc;
    const char *yaml = cdpr_paper_scenario_yaml();
    cdpr_status st = argc > 3 ? cdpr_scenario_load_file(argv[3], NULL, 0, &sc, NULL, NULL)
                              : cdpr_scenario_load_string("paper", yaml, strlen(yaml), NULL, 0, &sc, NULL, NULL);
    if (st != CDPR_OK) return 1;
    cdpr_model *m = NULL;
    char err[256] = "";
    if (cdpr_model_create(&sc.robot, &m, err, sizeof err) != CDPR_OK) return 1;
    cdpr_estimator_def d = sc.control.estimator;
    d.model = m;
    d.kind = kind == 1 ? CDPR_EST_KIND_CABLES : CDPR_EST_KIND_PAPER;
    cdpr_estimator e;
    if (cdpr_estimator_init(&e, &d, err, sizeof err) != CDPR_OK) return 1;
    /* 1 cm below the target, upper cables at 1.4 kN, lower at 1.2 kN, lengths as if rigid */
    cdpr_pose pose = {cdpr_v3(0, 0, 3.99), {0, 0, 0}};
    double L[8], l0[8], t[8], rise[8];
    cdpr_vec3 lv[8];
    cdpr_cable_vectors(m, pose, lv, L);
    for (int i = 0; i < 8; ++i) {
        int up = m->cables[i].def.role == CDPR_ROLE_UPPER;
        t[i] = up ? 1400.0 : 1200.0;
        l0[i] = L[i] - (up ? 2.5e-3 : 1.2e-3);
        rise[i] = cdpr_rise_angle(lv[i]);
    }
    cdpr_est_measurement meas = {t, l0, rise, {1e-4, -1e-4, 0.0}, cdpr_v3(0, 0, 4), {0, 0, 0}};
    cdpr_est_output o;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
        t[4] += 1e-3;
        cdpr_estimator_estimate(&e, &meas, &o, NULL);
        sum += o.ez;
    }
    printf("kind %s: %d estimates, mean ez %.6g m\n", kind == 1 ? "cables" : "paper", n, sum / n);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
    return 0;
}

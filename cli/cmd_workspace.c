/* cmd_workspace.c — `cdpr workspace [FILE] --step S -o DIR`: the rigid wrench-feasible workspace, the
 * workspace with compliant towers, the estimator's workspace and the interference-free one on a grid
 * (cdpr/workspace.h), written as DIR/workspace.csv and DIR/workspace.json, with gnuplot figures. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cdpr/workspace.h"
#include "cli.h"
#include "plot.h"
#include "report/json.h"

#define PI CDPR_PI
#define MAX_POSES 10000000L
#define MAX_SLICES 8

static void usage(FILE *f)
{
    fputs("usage: cdpr workspace [FILE] (--step S | --grid N) -o DIR [--orientation roll,pitch,yaw] [--radians]\n"
          "                      [--box x0,y0,z0,x1,y1,z1] [--wrench fx,fy,fz,mx,my,mz] [--wrench-set hfx,hfy,hfz,hmx,hmy,hmz]\n"
          "                      [--classes rigid,compliant,estimator,interference] [--method M] [--moment-scale RHO]\n"
          "                      [--taut N] [--max-sensitivity MM_PER_N] [--clearance M] [--slices z1,z2,...]\n"
          "                      [--threads N] [--no-plot] [--force] [--set KEY=VALUE ...]\n\n"
          "Evaluates every pose of a grid (step S in m, or N points along the longest side of the box; default\n"
          "box: the anchors' extent in plan, from the ground to the highest anchor) at one orientation:\n"
          "  rigid        a tension distribution within [force_min, force_max] holds the weight + --wrench (and\n"
          "               every wrench of the --wrench-set box around it); the capacity margin in N;\n"
          "  compliant    with the scenario's rest-length rule and bending towers: the pose really reached,\n"
          "               its error and tensions; feasible when every tension is within its bounds;\n"
          "  estimator    the estimator's lower cables carry >= --taut N (default 100), its estimate is valid\n"
          "               and its conditioning is <= --max-sensitivity mm of height per N of force error (1);\n"
          "  interference no cable within its radius (+ --clearance) of another cable or of the platform.\n"
          "DIR/workspace.csv has one row per pose, the columns x,y,z,feasible first (feasible: rigid class,\n"
          "1 or 0), then the margins and each class's columns, and `class` (0 infeasible, 1 feasible and the\n"
          "estimator usable, 2 feasible without the estimator). DIR/workspace.json has the counts, volumes and\n"
          "surfaces. Figures (gnuplot): slice_z<Z>.png per --slices height (default: the trajectory's start\n"
          "height and the box's quarter and three-quarter heights), the three workspaces side by side as heat\n"
          "maps, and cloud.png, the three as point clouds side by side; `cdpr plot DIR` redraws them from\n"
          "workspace.csv. Angles in degrees unless --radians. All cores are used unless --threads.\n",
          f);
}

typedef struct ws_opts {
    const char *file, *dir, *step_s, *grid_s, *orient_s, *box_s, *wrench_s, *wset_s, *classes_s, *method_s, *rho_s;
    const char *taut_s, *sens_s, *clear_s, *slices_s, *threads_s;
    int radians, no_plot, force;
} ws_opts;

typedef struct rest_ctx {
    const cdpr_model *m;
    const cdpr_sim_def *sim;
} rest_ctx;

static int rest_lengths(void *user, cdpr_pose target, double *l0)
{
    const rest_ctx *c = user;
    return cdpr_rest_lengths_for_pose(c->m, c->sim, target, l0);
}

static int parse_positive(const char *opt, const char *s, double *v, int allow_zero)
{
    if (cli_parse_vector_option("workspace", opt, s, 1, v) != CLI_OK) return CLI_BAD_INPUT;
    if (!(allow_zero ? *v >= 0.0 : *v > 0.0)) {
        fprintf(stderr, "cdpr workspace: %s: must be %s, got %g\n", opt, allow_zero ? ">= 0" : "positive", *v);
        return CLI_BAD_INPUT;
    }
    return CLI_OK;
}

/* the grid */
typedef struct grid {
    cdpr_vec3 lo;
    double h;
    int nx, ny, nz;
} grid;

typedef struct ws_totals {
    long n, rigid, compliant, estimator, clear, compliant_done, estimator_done, clear_done;
    long sag_settled, sag_unsettled, sag_linearised_out; /* rigid class with sagging cables */
    long sag_iterations, sag_iterations_max;
    long sag_chord_poses; /* interference class: poses where a sagging cable was checked along its chord */
    long sag_no_rest; /* compliant class with sag: held in the rigid class, but no rest lengths or no equilibrium */
    double margin_min, margin_max, err_max, sens_min;
    cdpr_ws_measure m_rigid, m_compliant, m_estimator, m_clear;
} ws_totals;


static void csv_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, ",%.10g", v == 0.0 ? 0.0 : v);
    else fputs(",nan", f);
}

static int point_class(const cdpr_ws_point *p, int compliant_on, int estimator_on)
{
    int ok = compliant_on ? (p->flags & CDPR_WS_COMPLIANT) != 0 : (p->flags & CDPR_WS_FEASIBLE) != 0;
    if (!ok) return 0;
    if (estimator_on && (p->flags & CDPR_WS_ESTIMATOR)) return 1;
    return 2;
}

static int run_grid(cdpr_workspace *ws, const ws_opts *o, const grid *g, const double rpy[3], int compliant_on,
                    int estimator_on, int clear_on, int sag_on, FILE *csv, ws_totals *tot)
{
    long nl = (long)g->nx * g->ny;
    cdpr_pose *targets = malloc(sizeof *targets * (size_t)nl);
    cdpr_ws_point *pts = malloc(sizeof *pts * (size_t)nl);
    double *field = malloc(sizeof(double) * (size_t)nl * 4);
    cdpr_ws_meter *mt[4] = {cdpr_ws_meter_create(g->nx, g->ny, g->nz, g->h), cdpr_ws_meter_create(g->nx, g->ny, g->nz, g->h),
                            cdpr_ws_meter_create(g->nx, g->ny, g->nz, g->h), cdpr_ws_meter_create(g->nx, g->ny, g->nz, g->h)};
    int rc = CLI_OK;
    if (!targets || !pts || !field || !mt[0] || !mt[1] || !mt[2] || !mt[3]) rc = CLI_FAILED;
    fputs("x,y,z,feasible,capacity_margin,tension_margin,limiting_cable", csv);
    if (sag_on) fputs(",sag_settled,sag_iterations", csv);
    if (compliant_on)
        fputs(",compliant_feasible,reached_dx,reached_dy,reached_dz,reached_droll,reached_dpitch,reached_dyaw,"
              "compliant_margin,compliant_cable,tower_deflection", csv);
    if (estimator_on) fputs(",estimator_usable,lower_min_tension,estimator_sensitivity,estimator_error", csv);
    if (clear_on) fputs(",interference_free,cable_cable_distance,cable_platform_clearance,contacts", csv);
    if (clear_on && sag_on) fputs(",sag_chords", csv);
    fputs(",class\n", csv);
    tot->margin_min = tot->sens_min = HUGE_VAL;
    tot->margin_max = tot->err_max = -HUGE_VAL;
    for (int iz = 0; iz < g->nz && rc == CLI_OK; ++iz) {
        if (cli_stop_signal) {
            rc = cli_exit_for_signal(cli_stop_signal);
            break;
        }
        for (int iy = 0; iy < g->ny; ++iy)
            for (int ix = 0; ix < g->nx; ++ix) {
                cdpr_pose p = {cdpr_v3(g->lo.x + ix * g->h, g->lo.y + iy * g->h, g->lo.z + iz * g->h), {rpy[0], rpy[1], rpy[2]}};
                targets[ix + (long)g->nx * iy] = p;
            }
        cdpr_workspace_eval(ws, targets, nl, pts);
        for (long k = 0; k < nl; ++k) {
            const cdpr_ws_point *p = &pts[k];
            int feas = (p->flags & CDPR_WS_FEASIBLE) != 0, comp = (p->flags & CDPR_WS_COMPLIANT) != 0;
            int est = (p->flags & CDPR_WS_ESTIMATOR) != 0, clr = (p->flags & CDPR_WS_CLEAR) != 0;
            int cls = point_class(p, compliant_on, estimator_on);
            tot->n++;
            tot->rigid += feas;
            tot->compliant += comp;
            tot->estimator += est;
            tot->clear += clr;
            if (isfinite(p->capacity_margin)) {
                tot->margin_min = fmin(tot->margin_min, p->capacity_margin);
                tot->margin_max = fmax(tot->margin_max, p->capacity_margin);
            }
            if (comp) tot->err_max = fmax(tot->err_max, fabs(p->error[2]));
            if (est) tot->sens_min = fmin(tot->sens_min, p->sensitivity);
            field[k] = feas ? 1.0 : -1.0;
            field[nl + k] = comp ? 1.0 : -1.0;
            field[2 * nl + k] = est ? 1.0 : -1.0;
            field[3 * nl + k] = clr ? 1.0 : -1.0;
            fprintf(csv, "%.10g,%.10g,%.10g,%d", p->target.p.x, p->target.p.y, p->target.p.z, feas);
            csv_num(csv, p->capacity_margin);
            csv_num(csv, p->tension_margin);
            fprintf(csv, ",%d", p->limiting_cable + 1);
            if (sag_on) {
                fprintf(csv, ",%d,%d", p->sag_settled, p->sag_iterations);
                tot->sag_settled += p->sag_settled != 0;
                tot->sag_unsettled += (p->flags & CDPR_WS_SAG_UNSETTLED) != 0;
                tot->sag_linearised_out += !p->sag_settled && !(p->flags & CDPR_WS_SAG_UNSETTLED);
                tot->sag_iterations += p->sag_iterations;
                if (p->sag_iterations > tot->sag_iterations_max) tot->sag_iterations_max = p->sag_iterations;
            }
            if (compliant_on) {
                tot->sag_no_rest += sag_on && feas && isnan(p->error[2]);
                fprintf(csv, ",%d", comp);
                for (int q = 0; q < 6; ++q) csv_num(csv, p->error[q]);
                csv_num(csv, p->compliant_margin);
                fprintf(csv, ",%d", p->compliant_cable + 1);
                csv_num(csv, p->tower_deflection);
            }
            if (estimator_on) {
                fprintf(csv, ",%d", est);
                csv_num(csv, p->lower_tension);
                csv_num(csv, p->sensitivity);
                csv_num(csv, p->estimator_error);
            }
            if (clear_on) {
                fprintf(csv, ",%d", clr);
                csv_num(csv, p->cable_cable);
                csv_num(csv, p->cable_platform);
                fprintf(csv, ",%d", p->contacts);
                if (sag_on) {
                    fprintf(csv, ",%d", p->sag_chords);
                    tot->sag_chord_poses += p->sag_chords > 0;
                }
            }
            fprintf(csv, ",%d\n", cls);
        }
        for (int q = 0; q < 4; ++q) cdpr_ws_meter_add(mt[q], field + q * nl);
    }
    if (rc == CLI_OK) {
        tot->m_rigid = cdpr_ws_meter_result(mt[0]);
        tot->m_compliant = cdpr_ws_meter_result(mt[1]);
        tot->m_estimator = cdpr_ws_meter_result(mt[2]);
        tot->m_clear = cdpr_ws_meter_result(mt[3]);
    }
    for (int q = 0; q < 4; ++q) cdpr_ws_meter_destroy(mt[q]);
    free(targets);
    free(pts);
    free(field);
    (void)o;
    return rc;
}

static void json_measure(cdpr_json *j, const char *key, const cdpr_ws_measure *m, long count, int evaluated)
{
    cdpr_json_key(j, key);
    if (!evaluated) {
        cdpr_json_null(j);
        return;
    }
    cdpr_json_begin_object(j);
    cdpr_json_key_int(j, "points", count);
    cdpr_json_key_number(j, "volume", m->volume_voxel);
    cdpr_json_key_number(j, "surface", m->surface);
    cdpr_json_key_bool(j, "touches_box", m->touches_box);
    cdpr_json_end_object(j);
}

typedef struct json_ctx {
    const grid *g;
    const double *rpy;
    const ws_totals *t;
    int compliant_on, estimator_on, clear_on, sag_on;
    const char *note;
    const cdpr_workspace_def *def;
    const double *slices;
    int n_slices;
} json_ctx;

static int write_json(FILE *f, const void *arg)
{
    const json_ctx *c = arg;
    cdpr_json j;
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_object(&j);
    cdpr_json_key(&j, "grid");
    cdpr_json_begin_object(&j);
    double lo[3] = {c->g->lo.x, c->g->lo.y, c->g->lo.z};
    double hi[3] = {c->g->lo.x + (c->g->nx - 1) * c->g->h, c->g->lo.y + (c->g->ny - 1) * c->g->h,
                    c->g->lo.z + (c->g->nz - 1) * c->g->h};
    int nn[3] = {c->g->nx, c->g->ny, c->g->nz};
    cdpr_json_key_number_array(&j, "lo", 3, lo);
    cdpr_json_key_number_array(&j, "hi", 3, hi);
    cdpr_json_key_number(&j, "step", c->g->h);
    cdpr_json_key(&j, "points");
    cdpr_json_int_array(&j, 3, nn);
    cdpr_json_end_object(&j);
    cdpr_json_key_number_array(&j, "orientation", 3, c->rpy);
    cdpr_json_key_number_array(&j, "external_wrench", 6, c->def->ext_wrench);
    cdpr_json_key_number_array(&j, "wrench_set", 6, c->def->distribution.wrench_box);
    cdpr_json_key_string(&j, "method", cdpr_td_method_name(c->def->distribution.method));
    cdpr_json_key_int(&j, "poses", c->t->n);
    json_measure(&j, "rigid", &c->t->m_rigid, c->t->rigid, 1);
    json_measure(&j, "compliant", &c->t->m_compliant, c->t->compliant, c->compliant_on);
    json_measure(&j, "estimator", &c->t->m_estimator, c->t->estimator, c->estimator_on);
    json_measure(&j, "interference_free", &c->t->m_clear, c->t->clear, c->clear_on);
    if (c->sag_on) { /* the rigid class with sagging cables: how its iterations ended */
        cdpr_json_key(&j, "sag");
        cdpr_json_begin_object(&j);
        cdpr_json_key_int(&j, "settled", c->t->sag_settled);
        cdpr_json_key_int(&j, "unsettled", c->t->sag_unsettled);
        cdpr_json_key_int(&j, "no_linearised_distribution", c->t->sag_linearised_out);
        cdpr_json_key_int(&j, "iterations_max", c->t->sag_iterations_max);
        cdpr_json_key_number(&j, "iterations_mean", c->t->n > 0 ? (double)c->t->sag_iterations / (double)c->t->n : 0.0);
        cdpr_json_key_string(&j, "linearised", "capacity_margin, limiting_cable");
        cdpr_json_end_object(&j);
    }
    cdpr_json_key(&j, "capacity_margin_range");
    double mr[2] = {c->t->margin_min, c->t->margin_max};
    cdpr_json_number_array(&j, isfinite(mr[0]) ? 2 : 0, mr);
    if (c->compliant_on) cdpr_json_key_number(&j, "max_reached_z_error", c->t->err_max > -HUGE_VAL ? c->t->err_max : (double)NAN);
    if (c->estimator_on) {
        cdpr_json_key_number(&j, "taut_tension", c->def->taut_tension);
        cdpr_json_key_number(&j, "max_sensitivity", c->def->max_sensitivity);
    }
    cdpr_json_key_string(&j, "estimator_note", c->note);
    cdpr_json_key_number_array(&j, "slices", c->n_slices, c->slices);
    cdpr_json_end_object(&j);
    return cdpr_json_finish(&j);
}

static int remove_own_files(const char *dir)
{
    /* a previous workspace output in the same directory: none of its files may pass for this run's */
    char path[4096];
    snprintf(path, sizeof path, "%s/.cdpr-output", dir);
    if (access(path, F_OK) != 0) return 0;
    static const char *const names[] = {"workspace.csv", "workspace.json"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; ++k) {
        snprintf(path, sizeof path, "%s/%s", dir, names[k]);
        unlink(path);
    }
    plot_workspace_remove_figures(dir);
    return 0;
}

int cmd_workspace(int argc, char **argv)
{
    ws_opts o;
    memset(&o, 0, sizeof o);
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int n_sets = 0;
    if (!sets) return CLI_FAILED;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        const char **slot = NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); free(sets); return CLI_OK; }
        else if (!strcmp(a, "--radians")) { o.radians = 1; continue; }
        else if (!strcmp(a, "--no-plot")) { o.no_plot = 1; continue; }
        else if (!strcmp(a, "--force")) { o.force = 1; continue; }
        else if (!strcmp(a, "-o")) slot = &o.dir;
        else if (!strcmp(a, "--step")) slot = &o.step_s;
        else if (!strcmp(a, "--grid")) slot = &o.grid_s;
        else if (!strcmp(a, "--orientation")) slot = &o.orient_s;
        else if (!strcmp(a, "--box")) slot = &o.box_s;
        else if (!strcmp(a, "--wrench")) slot = &o.wrench_s;
        else if (!strcmp(a, "--wrench-set")) slot = &o.wset_s;
        else if (!strcmp(a, "--classes")) slot = &o.classes_s;
        else if (!strcmp(a, "--method")) slot = &o.method_s;
        else if (!strcmp(a, "--moment-scale")) slot = &o.rho_s;
        else if (!strcmp(a, "--taut")) slot = &o.taut_s;
        else if (!strcmp(a, "--max-sensitivity")) slot = &o.sens_s;
        else if (!strcmp(a, "--clearance")) slot = &o.clear_s;
        else if (!strcmp(a, "--slices")) slot = &o.slices_s;
        else if (!strcmp(a, "--threads")) slot = &o.threads_s;
        else if (!strcmp(a, "--set")) {
            if (!more) slot = NULL;
            else { sets[n_sets++] = argv[++i]; continue; }
        } else if (a[0] != '-') {
            if (!o.file) { o.file = a; continue; }
            fprintf(stderr, "cdpr workspace: one file at a time\n");
            free(sets);
            return CLI_BAD_INPUT;
        }
        if (!slot || !more) {
            fprintf(stderr, "cdpr workspace: unknown option '%s' (or its value is missing)\n", a);
            usage(stderr);
            free(sets);
            return CLI_BAD_INPUT;
        }
        *slot = argv[++i];
    }
    if (!o.dir) { fprintf(stderr, "cdpr workspace: -o DIR is required\n"); free(sets); return CLI_BAD_INPUT; }
    if (!o.step_s == !o.grid_s) { fprintf(stderr, "cdpr workspace: give either --step S or --grid N\n"); free(sets); return CLI_BAD_INPUT; }
    cdpr_scenario sc;
    int rc = cli_load_scenario(o.file, sets, n_sets, &sc);
    free(sets);
    if (rc != CLI_OK) return rc;
    cli_world w;
    if ((rc = cli_build_world(&sc, &w)) != CLI_OK) {
        cdpr_scenario_free(&sc);
        return rc;
    }
    const cdpr_model *m = w.model;
    cdpr_workspace_def def = cdpr_default_workspace_def();
    rest_ctx rctx = {m, &sc.simulation};
    double rpy[3] = {0, 0, 0}, box[6], v;
    int compliant_on = 1, estimator_on = 1, clear_on = 1;
    cdpr_vec3 blo, bhi;
    cdpr_workspace_default_box(m, &blo, &bhi);
    grid g;
    memset(&g, 0, sizeof g);
    double zs[MAX_SLICES];
    int n_slices = 0;
    /* options */
    if (rc == CLI_OK && o.orient_s) {
        if (cli_parse_vector_option("workspace", "--orientation", o.orient_s, 3, rpy) != CLI_OK) rc = CLI_BAD_INPUT;
        for (int k = 0; k < 3 && rc == CLI_OK; ++k) rpy[k] *= o.radians ? 1.0 : PI / 180.0;
    }
    if (rc == CLI_OK && o.box_s) {
        if (cli_parse_vector_option("workspace", "--box", o.box_s, 6, box) != CLI_OK) rc = CLI_BAD_INPUT;
        else if (!(box[3] >= box[0] && box[4] >= box[1] && box[5] >= box[2]) || fabs(box[0]) > 1e6 || fabs(box[3]) > 1e6 ||
                 fabs(box[1]) > 1e6 || fabs(box[4]) > 1e6 || fabs(box[2]) > 1e6 || fabs(box[5]) > 1e6) {
            fprintf(stderr, "cdpr workspace: --box: need x0 <= x1, y0 <= y1, z0 <= z1 within 1000 km\n");
            rc = CLI_BAD_INPUT;
        } else {
            blo = cdpr_v3(box[0], box[1], box[2]);
            bhi = cdpr_v3(box[3], box[4], box[5]);
        }
    }
    if (rc == CLI_OK && o.wrench_s && cli_parse_vector_option("workspace", "--wrench", o.wrench_s, 6, def.ext_wrench) != CLI_OK)
        rc = CLI_BAD_INPUT;
    if (rc == CLI_OK && o.wset_s &&
        cli_parse_vector_option("workspace", "--wrench-set", o.wset_s, 6, def.distribution.wrench_box) != CLI_OK)
        rc = CLI_BAD_INPUT;
    if (rc == CLI_OK && o.method_s && cdpr_td_method_from_name(o.method_s, &def.distribution.method) != 0) {
        fprintf(stderr, "cdpr workspace: --method: unknown method '%s'\n", o.method_s);
        rc = CLI_BAD_INPUT;
    }
    if (rc == CLI_OK && o.rho_s) {
        if (parse_positive("--moment-scale", o.rho_s, &v, 0) != CLI_OK) rc = CLI_BAD_INPUT;
        else def.distribution.moment_scale = v;
    }
    if (rc == CLI_OK && o.taut_s) {
        if (parse_positive("--taut", o.taut_s, &v, 1) != CLI_OK) rc = CLI_BAD_INPUT;
        else def.taut_tension = v;
    }
    if (rc == CLI_OK && o.sens_s) {
        if (parse_positive("--max-sensitivity", o.sens_s, &v, 0) != CLI_OK) rc = CLI_BAD_INPUT;
        else def.max_sensitivity = v * 1e-3; /* mm/N -> m/N */
    }
    if (rc == CLI_OK && o.clear_s) {
        if (parse_positive("--clearance", o.clear_s, &v, 1) != CLI_OK) rc = CLI_BAD_INPUT;
        else def.clearance = v;
    }
    if (rc == CLI_OK && o.threads_s) {
        if (parse_positive("--threads", o.threads_s, &v, 0) != CLI_OK || v != floor(v) || v > 256) {
            if (rc == CLI_OK) fprintf(stderr, "cdpr workspace: --threads: a whole number from 1 to 256\n");
            rc = CLI_BAD_INPUT;
        } else def.threads = (int)v;
    }
    if (rc == CLI_OK && o.classes_s) {
        compliant_on = estimator_on = clear_on = 0;
        char buf[256];
        snprintf(buf, sizeof buf, "%s", o.classes_s);
        for (char *tok = strtok(buf, ","); tok && rc == CLI_OK; tok = strtok(NULL, ",")) {
            if (!strcmp(tok, "rigid")) continue;
            else if (!strcmp(tok, "compliant")) compliant_on = 1;
            else if (!strcmp(tok, "estimator")) estimator_on = compliant_on = 1;
            else if (!strcmp(tok, "interference")) clear_on = 1;
            else {
                fprintf(stderr, "cdpr workspace: --classes: unknown class '%s' (rigid, compliant, estimator, interference)\n", tok);
                rc = CLI_BAD_INPUT;
            }
        }
    }
    /* the grid */
    if (rc == CLI_OK) {
        double ext = fmax(bhi.x - blo.x, fmax(bhi.y - blo.y, bhi.z - blo.z));
        if (o.step_s) {
            if (parse_positive("--step", o.step_s, &g.h, 0) != CLI_OK) rc = CLI_BAD_INPUT;
        } else {
            if (parse_positive("--grid", o.grid_s, &v, 0) != CLI_OK || v != floor(v) || v < 2 || v > 1e4) {
                if (rc == CLI_OK) fprintf(stderr, "cdpr workspace: --grid: a whole number of points from 2 to 10000\n");
                rc = CLI_BAD_INPUT;
            } else g.h = ext > 0.0 ? ext / (v - 1.0) : 1.0;
        }
        if (rc == CLI_OK) {
            double cnt[3] = {floor((bhi.x - blo.x) / g.h + 1e-9) + 1, floor((bhi.y - blo.y) / g.h + 1e-9) + 1,
                             floor((bhi.z - blo.z) / g.h + 1e-9) + 1};
            if (cnt[0] * cnt[1] * cnt[2] > (double)MAX_POSES || cnt[0] * cnt[1] > 4e6) {
                fprintf(stderr, "cdpr workspace: --step: %g m gives %.3g poses over the box; at most %ld: use a larger step\n",
                        g.h, cnt[0] * cnt[1] * cnt[2], MAX_POSES);
                rc = CLI_BAD_INPUT;
            } else {
                g.lo = blo;
                g.nx = (int)cnt[0];
                g.ny = (int)cnt[1];
                g.nz = (int)cnt[2];
            }
        }
    }
    if (rc == CLI_OK) {
        if (o.slices_s) {
            if (cli_parse_doubles(o.slices_s, zs, MAX_SLICES, &n_slices) != 0) {
                fprintf(stderr, "cdpr workspace: --slices: at most %d finite heights separated by commas\n", MAX_SLICES);
                rc = CLI_BAD_INPUT;
            }
        } else {
            double z0 = cli_trajectory_start(&w).p.z;
            /* the start height and the quarter and three-quarter heights; a quarter within a step of
             * the start gives way to the middle */
            zs[0] = z0;
            zs[1] = blo.z + 0.25 * (bhi.z - blo.z);
            zs[2] = blo.z + 0.75 * (bhi.z - blo.z);
            for (int k = 1; k < 3; ++k)
                if (fabs(zs[k] - z0) < g.h) zs[k] = blo.z + 0.5 * (bhi.z - blo.z);
            n_slices = 3;
        }
    }
    if (rc == CLI_OK && compliant_on) {
        def.rest_lengths = rest_lengths;
        def.rest_user = &rctx;
    }
    def.estimator = estimator_on;
    def.estimator_def = &sc.control.estimator;
    def.interference = clear_on;
    cdpr_workspace *ws = NULL;
    char err[300];
    if (rc == CLI_OK && cdpr_workspace_create(m, &def, &ws, err, sizeof err) != CDPR_OK) {
        fprintf(stderr, "cdpr workspace: %s\n", err);
        rc = CLI_BAD_INPUT;
    }
    const char *note = ws ? cdpr_workspace_estimator_note(ws) : "";
    if (rc == CLI_OK && estimator_on && note[0]) {
        fprintf(stderr, "cdpr workspace: warning: no estimator class: %s\n", note);
        estimator_on = 0;
    }
    if (rc == CLI_OK) {
        remove_own_files(o.dir);
        rc = cli_prepare_output_dir(o.dir, o.force);
    }
    /* the slices: heights inside the box (the figures take the nearest layer) */
    double zin[MAX_SLICES];
    int ns = 0;
    for (int s = 0; s < n_slices && rc == CLI_OK; ++s) {
        int iz = (int)floor((zs[s] - g.lo.z) / g.h + 0.5);
        if (iz < 0 || iz >= g.nz) {
            fprintf(stderr, "cdpr workspace: --slices: z = %g m is outside the box (%g .. %g m); left out\n", zs[s], g.lo.z,
                    g.lo.z + (g.nz - 1) * g.h);
            continue;
        }
        zin[ns++] = zs[s];
    }
    ws_totals tot;
    memset(&tot, 0, sizeof tot);
    if (rc == CLI_OK) {
        char tmp[4096], fin[4096];
        snprintf(tmp, sizeof tmp, "%s/.workspace.csv.tmp", o.dir);
        snprintf(fin, sizeof fin, "%s/workspace.csv", o.dir);
        FILE *csv = fopen(tmp, "w");
        if (!csv) {
            fprintf(stderr, "cdpr workspace: cannot write in %s\n", o.dir);
            rc = CLI_FAILED;
        } else {
            cli_install_signal_handlers();
            double t0 = cli_now();
            rc = run_grid(ws, &o, &g, rpy, compliant_on, estimator_on, clear_on, m->n_sag > 0, csv, &tot);
            double t1 = cli_now();
            if (fclose(csv) != 0 && rc == CLI_OK) rc = CLI_FAILED;
            csv = NULL;
            if (rc == CLI_OK && rename(tmp, fin) != 0) rc = CLI_FAILED;
            if (rc != CLI_OK) unlink(tmp);
            if (rc == CLI_OK) {
                fprintf(stderr, "cdpr workspace: %ld poses in %.2f s on %d thread%s\n", tot.n, t1 - t0,
                        cdpr_workspace_threads(ws), cdpr_workspace_threads(ws) > 1 ? "s" : "");
                if (tot.sag_unsettled > 0)
                    fprintf(stderr, "cdpr workspace: warning: at %ld poses the sagging cables' distribution did not settle "
                            "on the linearised pulls (it ran out of solves, or a later linearisation had no distribution): "
                            "neither held nor shown not to be, left out of the rigid class (sag_settled 0 in "
                            "workspace.csv)\n", tot.sag_unsettled);
                if (tot.sag_no_rest > 0)
                    fprintf(stderr, "cdpr workspace: warning: at %ld poses held in the rigid class the compliant class got "
                            "no rest lengths from the scenario's rule, or no equilibrium from them (with sagging cables "
                            "the rule's distribution may not settle): left out of the compliant class, reached_dz nan\n",
                            tot.sag_no_rest);
                if (tot.sag_chord_poses > 0)
                    fprintf(stderr, "cdpr workspace: warning: at %ld poses a sagging cable had no catenary (slack beyond "
                            "its length, no rest length for its tension, or over a pulley): the interference class took "
                            "its straight chord (sag_chords in workspace.csv)\n", tot.sag_chord_poses);
                if (tot.sag_linearised_out > 0)
                    fprintf(stderr, "cdpr workspace: note: %ld poses are out of the rigid class because no distribution "
                            "holds the wrench on the sagging cables' pulls linearised at the straight cables' "
                            "distribution (an approximation, not a proof for the catenaries)\n", tot.sag_linearised_out);
            }
        }
        if (csv) fclose(csv);
    }
    if (rc == CLI_OK) {
        json_ctx jc = {&g, rpy, &tot, compliant_on, estimator_on, clear_on, m->n_sag > 0, note, &def, zin, ns};
        if (cli_write_file_atomic(o.dir, "workspace.json", write_json, &jc) != 0) {
            fprintf(stderr, "cdpr workspace: cannot write %s/workspace.json\n", o.dir);
            rc = CLI_FAILED;
        }
    }
    if (rc == CLI_OK) {
        printf("%ld poses (%d x %d x %d, step %.4g m) -> %s/workspace.csv, workspace.json\n", tot.n, g.nx, g.ny, g.nz, g.h, o.dir);
        printf("  rigid (wrench-feasible): %ld poses, %.4g m^3, surface %.4g m^2%s\n", tot.rigid, tot.m_rigid.volume_voxel,
               tot.m_rigid.surface, tot.m_rigid.touches_box ? " (cut by the box)" : "");
        if (m->n_sag > 0)
            printf("    with sagging cables: held through the catenaries at %ld of the %ld settled poses; %ld without a "
                   "distribution on the linearised pulls, %ld not settled (%ld solves at most)\n",
                   tot.rigid, tot.sag_settled, tot.sag_linearised_out, tot.sag_unsettled, tot.sag_iterations_max);
        if (compliant_on)
            printf("  compliant towers:        %ld poses, %.4g m^3, surface %.4g m^2; largest |z error| %.3f mm\n", tot.compliant,
                   tot.m_compliant.volume_voxel, tot.m_compliant.surface, tot.err_max > -HUGE_VAL ? tot.err_max * 1e3 : 0.0);
        if (estimator_on)
            printf("  estimator usable:        %ld poses, %.4g m^3, surface %.4g m^2 (lower cables >= %g N, <= %g mm/N)\n",
                   tot.estimator, tot.m_estimator.volume_voxel, tot.m_estimator.surface, def.taut_tension, def.max_sensitivity * 1e3);
        if (clear_on)
            printf("  interference-free:       %ld poses, %.4g m^3\n", tot.clear, tot.m_clear.volume_voxel);
    }
    if (rc == CLI_OK && !o.no_plot) {
        plot_ws_report rep;
        if (plot_workspace(o.dir, zin, ns, PLOT_PNG, &rep) != 0) {
            if (rep.status == PLOT_RUN_NO_GNUPLOT) plot_report_no_gnuplot("cdpr workspace", o.dir);
            else {
                fprintf(stderr, "cdpr workspace: %s\n", rep.message);
                rc = CLI_FAILED;
            }
        }
    }
    cdpr_workspace_destroy(ws);
    cli_free_world(&w);
    cdpr_scenario_free(&sc);
    return rc;
}

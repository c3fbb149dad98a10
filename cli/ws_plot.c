/* ws_plot.c — the figures of a workspace directory, drawn from DIR/workspace.csv alone: by
 * `cdpr workspace -o DIR` after the evaluation and by `cdpr plot DIR` at any later time (one code path).
 *
 * slice_z<Z>.png  one horizontal layer, the three workspaces side by side as heat maps: rigid (the
 *                 capacity margin, N), compliant towers (reached z minus target z, mm) and the estimator's
 *                 (its conditioning, mm of height per N of force error); blank where the class fails.
 * cloud.png       the same three workspaces as 3D point clouds side by side, coloured by the same values.
 * Each figure is NAME.gp beside NAME.dat (x y and the three values, NaN outside the class), so a user can
 * edit the script and re-run gnuplot. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plot.h"

enum { WS_MAX_COLS = 64 };

/* the columns the figures read (-1 when absent) */
typedef struct ws_cols {
    int x, y, z, feasible, margin, comp, dz, est, sens, n;
} ws_cols;

static int split_csv(char *line, char **f, int max)
{
    int n = 0;
    char *p = line;
    while (n < max) {
        f[n++] = p;
        char *c = strchr(p, ',');
        if (!c) break;
        *c = 0;
        p = c + 1;
    }
    char *e = f[n - 1] + strcspn(f[n - 1], "\r\n");
    *e = 0;
    return n;
}

static int find_col(char **names, int n, const char *name)
{
    for (int k = 0; k < n; ++k)
        if (!strcmp(names[k], name)) return k;
    return -1;
}

/* value of column k of a split row, NAN when absent */
static double val(char **f, int n, int k)
{
    if (k < 0 || k >= n) return (double)NAN;
    return strtod(f[k], NULL);
}

/* the three heat-map values of a row: margin in the rigid class, z error (mm) in the compliant class,
 * sensitivity (mm/N) in the estimator class; NAN outside */
static void row_values(char **f, int n, const ws_cols *c, double v[3])
{
    v[0] = val(f, n, c->feasible) == 1.0 ? val(f, n, c->margin) : (double)NAN;
    v[1] = c->comp >= 0 && val(f, n, c->comp) == 1.0 ? val(f, n, c->dz) * 1e3 : (double)NAN;
    v[2] = c->est >= 0 && val(f, n, c->est) == 1.0 ? val(f, n, c->sens) * 1e3 : (double)NAN;
}

static void num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, " %.6g", v);
    else fputs(" nan", f);
}

static const char *const panel_title[3] = {"rigid: capacity margin [N]", "compliant towers: reached z - target z [mm]",
                                           "estimator usable: sensitivity [mm/N]"};

static int write_slice_script(const char *dir, const char *name, double z, double h, const double lo[2],
                              const double hi[2], int panels, int formats)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.gp", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    plot_script_begin(f, name, "cdpr workspace", formats, 420 * panels + 60, 460);
    fprintf(f, "  set multiplot layout 1,%d title 'Workspaces at z = %.3f m (grid step %.3g m)'\n", panels, z, h);
    fputs("  set size ratio -1\n  set xlabel 'x [m]'\n  set ylabel 'y [m]'\n  set palette rgb 33,13,10\n", f);
    fprintf(f, "  set xrange [%.6g:%.6g]\n  set yrange [%.6g:%.6g]\n", lo[0] - h / 2, hi[0] + h / 2, lo[1] - h / 2,
            hi[1] + h / 2);
    for (int k = 0; k < panels; ++k)
        fprintf(f, "  set title '%s'\n  plot '%s.dat' using 1:2:%d with image notitle\n", panel_title[k], name, 3 + k);
    fputs("  unset multiplot\n", f);
    plot_script_end(f);
    return fclose(f) == 0 ? 0 : -1;
}

static int write_cloud_script(const char *dir, const double lo[3], const double hi[3], int panels, const long count[3],
                              int formats)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/cloud.gp", dir);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    plot_script_begin(f, "cloud", "cdpr workspace", formats, 440 * panels + 60, 520);
    fprintf(f, "  set multiplot layout 1,%d title 'Feasible poses: the workspaces side by side'\n", panels);
    fputs("  set xlabel 'x [m]'\n  set ylabel 'y [m]'\n  set zlabel 'z [m]' rotate parallel\n"
          "  set view 60, 30\n  set view equal xyz\n  set palette rgb 33,13,10\n  set colorbox vertical\n",
          f);
    fprintf(f, "  set xrange [%.6g:%.6g]\n  set yrange [%.6g:%.6g]\n  set zrange [%.6g:%.6g]\n  set xyplane 0\n", lo[0],
            hi[0], lo[1], hi[1], lo[2], hi[2]);
    static const char *const what[3] = {"rigid (capacity margin, N)", "compliant towers (z error, mm)",
                                        "estimator usable (mm/N)"};
    for (int k = 0; k < panels; ++k)
        fprintf(f, "  set title '%s: %ld poses'\n  splot 'cloud.dat' using 1:2:($%d == $%d ? $3 : 1/0):%d "
                   "with points pt 7 ps 0.35 palette notitle\n",
                what[k], count[k], 4 + k, 4 + k, 4 + k);
    fputs("  unset multiplot\n", f);
    plot_script_end(f);
    return fclose(f) == 0 ? 0 : -1;
}

void plot_workspace_remove_figures(const char *dir)
{
    char path[4200];
    DIR *d = opendir(dir);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        const char *dot = strrchr(e->d_name, '.');
        int ours = !strncmp(e->d_name, "slice_z", 7) || !strncmp(e->d_name, "cloud.", 6);
        if (!ours || !dot || (strcmp(dot, ".gp") && strcmp(dot, ".dat") && strcmp(dot, ".png") && strcmp(dot, ".svg")))
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        unlink(path);
    }
    if (d) closedir(d);
}

int plot_workspace(const char *dir, const double *zs, int n_zs, int formats, plot_ws_report *rep)
{
    memset(rep, 0, sizeof *rep);
    char path[4200];
    snprintf(path, sizeof path, "%s/workspace.csv", dir);
    FILE *in = fopen(path, "r");
    if (!in) {
        snprintf(rep->message, sizeof rep->message, "%.300s: cannot read: %s", path, strerror(errno));
        rep->bad_input = 1;
        return -1;
    }
    char *line = NULL, *head = NULL, *names[WS_MAX_COLS], *f[WS_MAX_COLS];
    size_t cap = 0;
    ws_cols c;
    int rc = 0;
    if (getline(&line, &cap, in) < 0 || !(head = strdup(line))) rc = -1;
    else {
        c.n = split_csv(head, names, WS_MAX_COLS);
        c.x = find_col(names, c.n, "x");
        c.y = find_col(names, c.n, "y");
        c.z = find_col(names, c.n, "z");
        c.feasible = find_col(names, c.n, "feasible");
        c.margin = find_col(names, c.n, "capacity_margin");
        c.comp = find_col(names, c.n, "compliant_feasible");
        c.dz = find_col(names, c.n, "reached_dz");
        c.est = find_col(names, c.n, "estimator_usable");
        c.sens = find_col(names, c.n, "estimator_sensitivity");
        if (c.x != 0 || c.y != 1 || c.z != 2 || c.feasible != 3 || c.margin < 0) rc = -1;
    }
    if (rc != 0) {
        snprintf(rep->message, sizeof rep->message, "%.300s: not a workspace table (x,y,z,feasible,capacity_margin...)", path);
        rep->bad_input = 1;
        free(line);
        free(head);
        fclose(in);
        return -1;
    }
    int panels = c.est >= 0 ? 3 : c.comp >= 0 ? 2 : 1;
    /* first pass: the grid (rows by z, then y, then x) and its layers */
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, h = 0.0;
    double *layer_z = NULL, first_x = NAN;
    long n_layers = 0, layer_cap = 0, rows = 0;
    while (getline(&line, &cap, in) >= 0) {
        if (line[0] == '\n' || !line[0]) continue;
        int n = split_csv(line, f, WS_MAX_COLS);
        double p[3] = {val(f, n, 0), val(f, n, 1), val(f, n, 2)};
        if (!(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]))) continue;
        if (rows == 0) first_x = p[0];
        else if (!(h > 0.0) && p[0] != first_x) h = fabs(p[0] - first_x);
        ++rows;
        for (int k = 0; k < 3; ++k) {
            lo[k] = fmin(lo[k], p[k]);
            hi[k] = fmax(hi[k], p[k]);
        }
        if (n_layers == 0 || layer_z[n_layers - 1] != p[2]) {
            if (n_layers == layer_cap) {
                long nc = layer_cap ? 2 * layer_cap : 64;
                double *t = realloc(layer_z, sizeof *t * (size_t)nc);
                if (!t) { rc = -1; break; }
                layer_z = t;
                layer_cap = nc;
            }
            layer_z[n_layers++] = p[2];
            if (n_layers == 2 && !(h > 0.0)) h = p[2] - layer_z[0];
        }
    }
    if (rc == 0 && rows == 0) {
        snprintf(rep->message, sizeof rep->message, "%.300s: no poses", path);
        rep->bad_input = 1;
        rc = -1;
    }
    if (!(h > 0.0)) h = 1.0;
    /* the layers drawn: nearest to each asked height, distinct, in the order asked */
    long pick[PLOT_WS_MAX_SLICES];
    int np = 0;
    for (int s = 0; s < n_zs && rc == 0 && np < PLOT_WS_MAX_SLICES; ++s) {
        long best = -1;
        for (long l = 0; l < n_layers; ++l)
            if (best < 0 || fabs(layer_z[l] - zs[s]) < fabs(layer_z[best] - zs[s])) best = l;
        if (best < 0 || fabs(layer_z[best] - zs[s]) > 0.5 * h + 1e-9 * fabs(zs[s])) {
            rep->outside[rep->n_outside++] = zs[s];
            continue;
        }
        int dup = 0;
        for (int q = 0; q < np; ++q) dup |= pick[q] == best;
        if (!dup) pick[np++] = best;
    }
    /* second pass: the slices' and the cloud's data */
    FILE *sd[PLOT_WS_MAX_SLICES] = {NULL}, *cd = NULL;
    plot_workspace_remove_figures(dir);
    for (int s = 0; s < np && rc == 0; ++s) {
        snprintf(rep->names[s], sizeof rep->names[s], "slice_z%.3f", layer_z[pick[s]]);
        rep->z[s] = layer_z[pick[s]];
        snprintf(path, sizeof path, "%s/%s.dat", dir, rep->names[s]);
        if (!(sd[s] = fopen(path, "w"))) rc = -1;
    }
    rep->n_slices = np;
    snprintf(path, sizeof path, "%s/cloud.dat", dir);
    if (rc == 0 && !(cd = fopen(path, "w"))) rc = -1;
    if (rc == 0) {
        rewind(in);
        if (getline(&line, &cap, in) < 0) rc = -1;
    }
    long layer = -1;
    double last_z = NAN, last_y = NAN;
    while (rc == 0 && getline(&line, &cap, in) >= 0) {
        if (line[0] == '\n' || !line[0]) continue;
        int n = split_csv(line, f, WS_MAX_COLS);
        double p[3] = {val(f, n, 0), val(f, n, 1), val(f, n, 2)};
        if (!(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]))) continue;
        if (p[2] != last_z) {
            ++layer;
            last_z = p[2];
            last_y = NAN;
        }
        double v[3];
        row_values(f, n, &c, v);
        for (int k = 0; k < 3; ++k) rep->count[k] += isfinite(v[k]);
        for (int s = 0; s < np; ++s) {
            if (pick[s] != layer) continue;
            if (p[1] != last_y && isfinite(last_y)) fputc('\n', sd[s]); /* one block per row of the image */
            fprintf(sd[s], "%.6g %.6g", p[0], p[1]);
            for (int k = 0; k < 3; ++k) num(sd[s], v[k]);
            fputc('\n', sd[s]);
        }
        last_y = p[1];
        if (isfinite(v[0]) || isfinite(v[1]) || isfinite(v[2])) {
            fprintf(cd, "%.6g %.6g %.6g", p[0], p[1], p[2]);
            for (int k = 0; k < 3; ++k) num(cd, v[k]);
            fputc('\n', cd);
        }
    }
    for (int s = 0; s < np; ++s)
        if (sd[s] && fclose(sd[s]) != 0) rc = -1;
    if (cd && fclose(cd) != 0) rc = -1;
    free(line);
    free(head);
    free(layer_z);
    fclose(in);
    if (rc != 0) {
        if (!rep->message[0]) snprintf(rep->message, sizeof rep->message, "cannot write the figures' data in %.300s", dir);
        return -1;
    }
    /* scripts, then gnuplot */
    for (int s = 0; s < np && rc == 0; ++s)
        if (write_slice_script(dir, rep->names[s], rep->z[s], h, lo, hi, panels, formats) != 0) rc = -1;
    if (rc == 0 && write_cloud_script(dir, lo, hi, panels, rep->count, formats) != 0) rc = -1;
    if (rc != 0) {
        snprintf(rep->message, sizeof rep->message, "cannot write the gnuplot scripts in %.300s", dir);
        return -1;
    }
    for (int s = 0; s <= np; ++s) {
        const char *name = s < np ? rep->names[s] : "cloud";
        char msg[512];
        plot_run_status ps = plot_run_gnuplot(dir, name, formats, msg, sizeof msg);
        if (ps == PLOT_RUN_NO_GNUPLOT) {
            rep->status = PLOT_RUN_NO_GNUPLOT;
            return -1;
        }
        if (ps != PLOT_RUN_OK) {
            rep->status = PLOT_RUN_FAILED;
            snprintf(rep->message, sizeof rep->message, "%.500s", msg);
            rc = -1;
        } else {
            rep->made++;
        }
    }
    return rc;
}

int plot_workspace_slices(const char *dir, double *zs, int max)
{
    /* the "slices" array of DIR/workspace.json (written by cdpr workspace), or 0 heights */
    char path[4200];
    snprintf(path, sizeof path, "%s/workspace.json", dir);
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    const char *p = strstr(buf, "\"slices\": [");
    if (!p) return 0;
    p += strlen("\"slices\": [");
    int k = 0;
    while (k < max) {
        char *e;
        double v = strtod(p, &e);
        if (e == p || !isfinite(v)) break;
        zs[k++] = v;
        p = e + strspn(e, " \n,");
        if (*p == ']') break;
    }
    return k;
}

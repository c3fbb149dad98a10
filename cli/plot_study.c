/* plot_study.c — `cdpr plot DIR` on a study folder (runs.csv and study.json of `cdpr sweep`).
 *
 * Two figures, from the table alone:
 *   errors_by_case  a study with cases: box plots per case of the RMS of e_z (mm) and of roll, pitch and yaw
 *                   (deg) over the case's complete runs (median, quartiles by linear interpolation, whiskers to
 *                   the furthest run within 1.5 IQR of the box, the others drawn as points);
 *   map_ez_rms      a study varying two numeric keys: log10 of the RMS vertical error (mm) at each pair of
 *                   values, and crosses where a run did not complete or a cable went slack (lowest tension
 *                   <= 0): the stability boundary of the grid.
 * The numbers are computed here and written to NAME.dat beside NAME.gp, which gnuplot draws. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cdpr/math.h"
#include "cli.h"
#include "plot.h"

enum { MAX_COLS = 256, MAX_CASES = 64 };

typedef struct study_table {
    int n_cols;
    char *names[MAX_COLS];
    long n_rows;
    char ***cell; /* n_rows x n_cols strings */
} study_table;

/* Splits one CSV line in place (fields may be "quoted", with "" for a quote); returns the field count. */
static int split_csv(char *line, char **out, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        if (n == max) return n;
        if (*p == '"') {
            char *w = ++p;
            out[n++] = w;
            for (;;) {
                if (*p == '\0') break;
                if (*p == '"' && p[1] == '"') { *w++ = '"'; p += 2; continue; }
                if (*p == '"') { ++p; break; }
                *w++ = *p++;
            }
            *w = '\0';
            while (*p && *p != ',') ++p;
        } else {
            out[n++] = p;
            while (*p && *p != ',') ++p;
        }
        if (*p != ',') break;
        *p++ = '\0';
    }
    return n;
}

static void table_free(study_table *t)
{
    for (long r = 0; r < t->n_rows; ++r) {
        if (t->cell[r]) free(t->cell[r][0]);
        free(t->cell[r]);
    }
    free(t->cell);
    if (t->n_cols > 0) free(t->names[0]);
    memset(t, 0, sizeof *t);
}

static char *read_line(FILE *f)
{
    size_t cap = 256, len = 0;
    char *s = malloc(cap);
    int c;
    if (!s) return NULL;
    while ((c = fgetc(f)) != EOF && c != '\n') {
        if (len + 1 >= cap) {
            char *g = realloc(s, cap *= 2);
            if (!g) { free(s); return NULL; }
            s = g;
        }
        s[len++] = (char)c;
    }
    if (c == EOF && len == 0) { free(s); return NULL; }
    if (len > 0 && s[len - 1] == '\r') --len;
    s[len] = '\0';
    return s;
}

static int table_read(const char *path, study_table *t, char *err, size_t err_size)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "r");
    if (!f) { snprintf(err, err_size, "%.300s: cannot read", path); return -1; }
    char *head = read_line(f);
    if (!head) { fclose(f); snprintf(err, err_size, "%.300s: empty", path); return -1; }
    t->n_cols = split_csv(head, t->names, MAX_COLS);
    long cap = 64;
    t->cell = calloc((size_t)cap, sizeof *t->cell);
    char *line;
    while (t->cell && (line = read_line(f)) != NULL) {
        if (t->n_rows == cap) {
            char ***g = realloc(t->cell, sizeof *t->cell * (size_t)(cap *= 2));
            if (!g) { free(line); break; }
            t->cell = g;
        }
        char **row = calloc(MAX_COLS, sizeof *row);
        if (!row) { free(line); break; }
        int n = split_csv(line, row, MAX_COLS);
        for (int k = n; k < t->n_cols; ++k) row[k] = line + strlen(line); /* missing fields: empty */
        t->cell[t->n_rows++] = row;
    }
    fclose(f);
    if (!t->cell) { snprintf(err, err_size, "out of memory"); return -1; }
    return 0;
}

static int col_of(const study_table *t, const char *name)
{
    for (int k = 0; k < t->n_cols; ++k)
        if (!strcmp(t->names[k], name)) return k;
    return -1;
}

static int is_number(const char *s, double *v)
{
    char *end;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(x)) return 0;
    if (v) *v = x;
    return 1;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Quantile q of sorted x[0..n-1], linear interpolation between order statistics (R's type 7). */
static double quantile(const double *x, long n, double q)
{
    double h = (double)(n - 1) * q;
    long i = (long)floor(h);
    if (i >= n - 1) return x[n - 1];
    return x[i] + (h - (double)i) * (x[i + 1] - x[i]);
}

/* ---- box plots per case ---- */

typedef struct metric { const char *col, *label; double scale; } metric;

static const metric box_metrics[4] = {{"ez_rms", "RMS e_z (mm)", 1e3},
                                      {"eroll_rms", "RMS roll error (deg)", 180.0 / CDPR_PI},
                                      {"epitch_rms", "RMS pitch error (deg)", 180.0 / CDPR_PI},
                                      {"eyaw_rms", "RMS yaw error (deg)", 180.0 / CDPR_PI}};

static int write_boxes(const char *plots, const study_table *t, int formats, char *msg, size_t msg_size)
{
    int ccase = col_of(t, "case"), cstat = col_of(t, "status");
    const char *cases[MAX_CASES];
    int n_cases = 0;
    for (long r = 0; r < t->n_rows; ++r) {
        const char *c = t->cell[r][ccase];
        int k = 0;
        while (k < n_cases && strcmp(cases[k], c)) ++k;
        if (k == n_cases && n_cases < MAX_CASES) cases[n_cases++] = c;
    }
    char path[4400];
    snprintf(path, sizeof path, "%.4100s/errors_by_case.dat", plots);
    FILE *f = fopen(path, "w");
    if (!f) { snprintf(msg, msg_size, "%.300s: cannot write", path); return -1; }
    double *x = malloc(sizeof(double) * (size_t)(t->n_rows > 0 ? t->n_rows : 1));
    if (!x) { fclose(f); return -1; }
    long used = 0, skipped = 0;
    /* block 2m: the boxes of metric m (x, whisker low, q1, median, q3, whisker high, n, case);
     * block 2m+1: its outliers (x, value) */
    for (int m = 0; m < 4; ++m) {
        int cm = col_of(t, box_metrics[m].col);
        fprintf(f, "# %s: x wlo q1 median q3 whi n case\n", box_metrics[m].col);
        double *out = malloc(sizeof(double) * (size_t)(t->n_rows > 0 ? t->n_rows : 1) * 2);
        long n_out = 0;
        for (int k = 0; k < n_cases; ++k) {
            long n = 0;
            for (long r = 0; r < t->n_rows; ++r) {
                double v;
                if (strcmp(t->cell[r][ccase], cases[k])) continue;
                if (strcmp(t->cell[r][cstat], "complete") || cm < 0 || !is_number(t->cell[r][cm], &v)) {
                    if (m == 0) ++skipped;
                    continue;
                }
                x[n++] = v * box_metrics[m].scale;
            }
            if (m == 0) used += n;
            if (n == 0) continue;
            qsort(x, (size_t)n, sizeof *x, cmp_double);
            double q1 = quantile(x, n, 0.25), med = quantile(x, n, 0.5), q3 = quantile(x, n, 0.75), iqr = q3 - q1;
            double wlo = q1, whi = q3;
            for (long i = 0; i < n; ++i) {
                if (x[i] >= q1 - 1.5 * iqr && x[i] < wlo) wlo = x[i];
                if (x[i] <= q3 + 1.5 * iqr && x[i] > whi) whi = x[i];
                if ((x[i] < q1 - 1.5 * iqr || x[i] > q3 + 1.5 * iqr) && out) {
                    out[2 * n_out] = k + 1;
                    out[2 * n_out + 1] = x[i];
                    ++n_out;
                }
            }
            fprintf(f, "%d %.9g %.9g %.9g %.9g %.9g %ld \"%s\"\n", k + 1, wlo, q1, med, q3, whi, n, cases[k]);
        }
        fprintf(f, "\n\n# outliers: x value\n");
        for (long i = 0; i < n_out; ++i) fprintf(f, "%g %.9g\n", out[2 * i], out[2 * i + 1]);
        if (n_out == 0) fprintf(f, "NaN NaN\n");
        fprintf(f, "\n\n");
        free(out);
    }
    free(x);
    fclose(f);

    snprintf(path, sizeof path, "%.4100s/errors_by_case.gp", plots);
    FILE *g = fopen(path, "w");
    if (!g) { snprintf(msg, msg_size, "%.300s: cannot write", path); return -1; }
    plot_script_begin(g, "errors_by_case", "cdpr plot (a study)", formats, 1200, 900);
    fprintf(g, "  set multiplot layout 2,2 title 'RMS errors of %ld complete runs by case (box: quartiles; whiskers: 1.5 IQR)'\n",
            used);
    fputs("  set style fill solid 0.35 border -1\n  set boxwidth 0.5\n  set grid ytics\n  set xtics rotate by -20\n"
          "  set key off\n",
          g);
    fprintf(g, "  set xrange [0.4:%d.6]\n", n_cases);
    for (int m = 0; m < 4; ++m) {
        fprintf(g, "  set title '%s'\n  set ylabel '%s'\n", box_metrics[m].label, box_metrics[m].label);
        fprintf(g,
                "  plot 'errors_by_case.dat' index %d using 1:3:2:6:5:xticlabels(8) with candlesticks whiskerbars lc rgb '#3060a0', \\\n"
                "       '' index %d using 1:4:4:4:4 with candlesticks lt -1 lw 2, \\\n"
                "       '' index %d using 1:2 with points pt 6 ps 0.6 lc rgb '#a03030'\n",
                2 * m, 2 * m, 2 * m + 1);
    }
    fputs("  unset multiplot\n", g);
    plot_script_end(g);
    fclose(g);
    if (skipped > 0) fprintf(stderr, "cdpr plot: %ld runs that did not complete are left out of the boxes\n", skipped);
    return 0;
}

/* ---- a map over two varied keys ---- */

static int write_map(const char *plots, const study_table *t, int ka, int kb, int formats, char *msg, size_t msg_size)
{
    int cez = col_of(t, "ez_rms"), cstat = col_of(t, "status"), ct = col_of(t, "tension_min");
    char path[4400];
    snprintf(path, sizeof path, "%.4100s/map_ez_rms.dat", plots);
    FILE *f = fopen(path, "w");
    if (!f) { snprintf(msg, msg_size, "%.300s: cannot write", path); return -1; }
    long good = 0, bad = 0;
    fprintf(f, "# stable runs: %s %s log10(RMS e_z / mm)\n", t->names[ka], t->names[kb]);
    for (long r = 0; r < t->n_rows; ++r) {
        double a, b, ez, tmin = 1.0;
        if (!is_number(t->cell[r][ka], &a) || !is_number(t->cell[r][kb], &b)) continue;
        int ok = !strcmp(t->cell[r][cstat], "complete") && cez >= 0 && is_number(t->cell[r][cez], &ez) && ez > 0.0;
        if (ct >= 0 && is_number(t->cell[r][ct], &tmin) && !(tmin > 0.0)) ok = 0;
        if (ok) { fprintf(f, "%.9g %.9g %.6f\n", a, b, log10(ez * 1e3)); ++good; }
    }
    if (good == 0) fprintf(f, "NaN NaN NaN\n");
    fprintf(f, "\n\n# runs that failed or lost a cable's tension: %s %s\n", t->names[ka], t->names[kb]);
    for (long r = 0; r < t->n_rows; ++r) {
        double a, b, ez, tmin = 1.0;
        if (!is_number(t->cell[r][ka], &a) || !is_number(t->cell[r][kb], &b)) continue;
        int ok = !strcmp(t->cell[r][cstat], "complete") && cez >= 0 && is_number(t->cell[r][cez], &ez) && ez > 0.0;
        if (ct >= 0 && is_number(t->cell[r][ct], &tmin) && !(tmin > 0.0)) ok = 0;
        if (!ok) { fprintf(f, "%.9g %.9g\n", a, b); ++bad; }
    }
    if (bad == 0) fprintf(f, "NaN NaN\n");
    fclose(f);
    /* logarithmic axes when every value of the key is positive and they span more than a decade */
    int loga = 1, logb = 1;
    double amin = HUGE_VAL, amax = -HUGE_VAL, bmin = HUGE_VAL, bmax = -HUGE_VAL;
    for (long r = 0; r < t->n_rows; ++r) {
        double a, b;
        if (!is_number(t->cell[r][ka], &a) || !is_number(t->cell[r][kb], &b)) continue;
        if (!(a > 0)) loga = 0;
        if (!(b > 0)) logb = 0;
        amin = fmin(amin, a), amax = fmax(amax, a), bmin = fmin(bmin, b), bmax = fmax(bmax, b);
    }
    loga = loga && amax > 10 * amin;
    logb = logb && bmax > 10 * bmin;
    snprintf(path, sizeof path, "%.4100s/map_ez_rms.gp", plots);
    FILE *g = fopen(path, "w");
    if (!g) { snprintf(msg, msg_size, "%.300s: cannot write", path); return -1; }
    plot_script_begin(g, "map_ez_rms", "cdpr plot (a study)", formats, 900, 700);
    fprintf(g, "  set title 'log_{10} RMS e_z (mm) over %ld runs; crosses: %ld that failed or lost a cable''s tension'\n",
            good + bad, bad);
    fputs("  set xlabel ", g);
    plot_quote(g, t->names[ka]);
    fputs(" noenhanced\n  set ylabel ", g);
    plot_quote(g, t->names[kb]);
    fprintf(g, " noenhanced\n  %s\n  %s\n", loga ? "set logscale x" : "unset logscale x", logb ? "set logscale y" : "unset logscale y");
    /* a margin of a third of a grid step around the values (a factor on a logarithmic axis) */
    double ma = loga ? pow(amax / amin, 0.06) : 0.06 * (amax - amin), mb = logb ? pow(bmax / bmin, 0.06) : 0.06 * (bmax - bmin);
    if (!(ma > 0)) ma = loga ? 2.0 : 1.0;
    if (!(mb > 0)) mb = logb ? 2.0 : 1.0;
    fprintf(g, "  set xrange [%.9g:%.9g]\n  set yrange [%.9g:%.9g]\n", loga ? amin / ma : amin - ma, loga ? amax * ma : amax + ma,
            logb ? bmin / mb : bmin - mb, logb ? bmax * mb : bmax + mb);
    fputs("  set palette defined (0 '#2040a0', 1 '#40a0c0', 2 '#f0e060', 3 '#d04020')\n  set cblabel 'log_{10} RMS e_z (mm)'\n"
          "  set key outside bottom center horizontal\n  set grid\n"
          "  plot 'map_ez_rms.dat' index 0 using 1:2:3 with points pt 5 ps 3.5 palette title 'complete, every cable taut', \\\n"
          "       '' index 1 using 1:2 with points pt 2 ps 2 lw 2 lc rgb '#000000' title 'failed or slack'\n",
          g);
    plot_script_end(g);
    fclose(g);
    return 0;
}

int plot_is_study(const char *dir)
{
    char a[4200], b[4200];
    snprintf(a, sizeof a, "%.4000s/study.json", dir);
    snprintf(b, sizeof b, "%.4000s/runs.csv", dir);
    FILE *f = fopen(a, "r"), *g = fopen(b, "r");
    int yes = f && g;
    if (f) fclose(f);
    if (g) fclose(g);
    return yes;
}

int plot_study_figures(const char *dir, int formats, int quiet)
{
    char path[4400], plots[4200], err[600] = "";
    snprintf(path, sizeof path, "%.4000s/runs.csv", dir);
    study_table t;
    if (table_read(path, &t, err, sizeof err) != 0) {
        fprintf(stderr, "cdpr plot: %s\n", err);
        return CLI_BAD_INPUT;
    }
    int crun = col_of(&t, "run"), cstat = col_of(&t, "status");
    if (crun != 0 || cstat < 0) {
        fprintf(stderr, "cdpr plot: %s: not a study table (no columns run ... status)\n", path);
        table_free(&t);
        return CLI_BAD_INPUT;
    }
    snprintf(plots, sizeof plots, "%.4000s/plots", dir);
    if (mkdir(plots, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "cdpr plot: cannot create %s\n", plots);
        table_free(&t);
        return CLI_FAILED;
    }
    /* the varied keys lie between run and status: numeric ones are map axes; a case column gives boxes */
    int numeric[MAX_COLS], n_num = 0, has_case = col_of(&t, "case") > 0;
    for (int k = 1; k < cstat; ++k) {
        if (!strcmp(t.names[k], "case")) continue;
        int all = t.n_rows > 0, distinct = 0;
        for (long r = 0; r < t.n_rows && all; ++r) all = is_number(t.cell[r][k], NULL);
        for (long r = 1; r < t.n_rows && all && !distinct; ++r) distinct = strcmp(t.cell[r][k], t.cell[0][k]) != 0;
        if (all && distinct && !strstr(t.names[k], "seed")) numeric[n_num++] = k;
    }
    const char *names[2];
    int n_fig = 0, rc = CLI_OK;
    if (has_case && write_boxes(plots, &t, formats, err, sizeof err) == 0) names[n_fig++] = "errors_by_case";
    if (n_num == 2 && write_map(plots, &t, numeric[0], numeric[1], formats, err, sizeof err) == 0) names[n_fig++] = "map_ez_rms";
    table_free(&t);
    if (n_fig == 0) {
        fprintf(stderr, "cdpr plot: %s: nothing to draw (box plots need cases; a map needs exactly two varied numeric keys)%s%s\n",
                dir, err[0] ? ": " : "", err);
        return CLI_BAD_INPUT;
    }
    for (int k = 0; k < n_fig; ++k) {
        char msg[400] = "";
        plot_run_status st = plot_run_gnuplot(plots, names[k], formats, msg, sizeof msg);
        if (st == PLOT_RUN_NO_GNUPLOT) {
            plot_report_no_gnuplot("cdpr plot", plots);
            return CLI_FAILED;
        } else if (st != PLOT_RUN_OK) {
            fprintf(stderr, "cdpr plot: %s: %s\n", names[k], msg);
            rc = CLI_FAILED;
        }
    }
    if (!quiet) {
        printf("figures in %s:", plots);
        for (int k = 0; k < n_fig; ++k) printf(" %s", names[k]);
        printf("\nscripts: %s/*.gp (edit and re-run with gnuplot)\n", plots);
    }
    return rc;
}

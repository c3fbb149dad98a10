/* plot.c — gnuplot scripts beside the data, gnuplot run without a shell, the standard run figures. */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700 /* realpath */
#include "plot.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

extern char **environ;

/* ==== the time-series CSV ==== */

static char *dup_range(const char *s, size_t n)
{
    char *c = malloc(n + 1);
    if (!c) return NULL;
    memcpy(c, s, n);
    c[n] = 0;
    return c;
}

static int scan_header(char *line, plot_csv *csv)
{
    size_t len = strcspn(line, "\r\n");
    line[len] = 0;
    int n = 1;
    for (const char *p = line; *p; ++p) n += *p == ',';
    csv->names = calloc((size_t)n, sizeof *csv->names);
    csv->first = malloc(sizeof(double) * (size_t)n);
    csv->min = malloc(sizeof(double) * (size_t)n);
    csv->max = malloc(sizeof(double) * (size_t)n);
    csv->nonzero = calloc((size_t)n, 1);
    if (!csv->names || !csv->first || !csv->min || !csv->max || !csv->nonzero) return -1;
    csv->n_cols = n;
    const char *p = line;
    for (int k = 0; k < n; ++k) {
        size_t w = strcspn(p, ",");
        if (!(csv->names[k] = dup_range(p, w))) return -1;
        csv->first[k] = csv->min[k] = csv->max[k] = (double)NAN;
        p += w + (p[w] == ',');
    }
    return 0;
}

/* Parses one data row into row[]; returns the number of fields read. */
static int scan_row(const char *line, plot_csv *csv, double *row)
{
    const char *p = line;
    int k = 0;
    for (; k < csv->n_cols && *p && *p != '\n' && *p != '\r'; ++k) {
        char *end;
        double v = strtod(p, &end);
        if (end == p) v = (double)NAN;
        row[k] = v;
        if (csv->rows == 0) csv->first[k] = v;
        if (v != 0.0) csv->nonzero[k] = 1;
        if (isfinite(v)) {
            if (!(v >= csv->min[k])) csv->min[k] = v;
            if (!(v <= csv->max[k])) csv->max[k] = v;
        }
        if (k == 0) {
            if (csv->rows == 0) csv->t_first = v;
            csv->t_last = v;
        }
        p = end + strcspn(end, ",\r\n");
        if (*p == ',') ++p;
    }
    return k;
}

/* Keeps 1 row in csv->every of the rows read (all of them so far, in csv->kept). */
static void thin_rows(plot_csv *csv)
{
    long n = (csv->rows + PLOT_TARGET_POINTS - 1) / PLOT_TARGET_POINTS;
    csv->every = n < 1 ? 1 : n;
    long k = 0;
    for (long r = 0; r < csv->rows; r += csv->every, ++k)
        if (k != r) memmove(csv->kept + k * csv->n_cols, csv->kept + r * csv->n_cols, sizeof(double) * (size_t)csv->n_cols);
    csv->n_kept = k;
    double *shrunk = realloc(csv->kept, sizeof(double) * (size_t)(k > 0 ? k : 1) * (size_t)csv->n_cols);
    if (shrunk) csv->kept = shrunk;
}

int plot_csv_scan(const char *path, plot_csv *csv, char *err, size_t err_size)
{
    memset(csv, 0, sizeof *csv);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, err_size, "%s: cannot read: %s", path, strerror(errno));
        return -1;
    }
    char *line = NULL;
    size_t cap = 0;
    long kept_cap = 0;
    int rc = 0;
    if (getline(&line, &cap, f) < 0 || scan_header(line, csv) != 0) {
        snprintf(err, err_size, "%s: no header line (empty file?)", path);
        rc = -1;
    }
    while (rc == 0 && getline(&line, &cap, f) >= 0) {
        if (line[0] == '\n' || line[0] == 0) continue;
        if (csv->rows == kept_cap) {
            long nc = kept_cap ? 2 * kept_cap : 4096;
            double *k = realloc(csv->kept, sizeof(double) * (size_t)nc * (size_t)csv->n_cols);
            if (!k) {
                snprintf(err, err_size, "%s: out of memory reading row %ld", path, csv->rows + 1);
                rc = -1;
                break;
            }
            csv->kept = k;
            kept_cap = nc;
        }
        if (scan_row(line, csv, csv->kept + csv->rows * csv->n_cols) != csv->n_cols) {
            snprintf(err, err_size, "%s: row %ld has fewer than %d fields", path, csv->rows + 1, csv->n_cols);
            rc = -1;
            break;
        }
        csv->rows++;
    }
    free(line);
    fclose(f);
    if (rc == 0 && csv->rows == 0) {
        snprintf(err, err_size, "%s: no data rows", path);
        rc = -1;
    }
    if (rc == 0) thin_rows(csv);
    if (rc != 0) plot_csv_free(csv);
    return rc;
}

int plot_csv_find(const plot_csv *csv, const char *name)
{
    for (int k = 0; k < csv->n_cols; ++k)
        if (!strcmp(csv->names[k], name)) return k;
    return -1;
}

int plot_csv_has(const plot_csv *csv, const char *name)
{
    int k = plot_csv_find(csv, name);
    return k >= 0 && csv->nonzero[k];
}

void plot_csv_free(plot_csv *csv)
{
    if (csv->names)
        for (int k = 0; k < csv->n_cols; ++k) free(csv->names[k]);
    free(csv->names);
    free(csv->first);
    free(csv->min);
    free(csv->max);
    free(csv->nonzero);
    free(csv->kept);
    memset(csv, 0, sizeof *csv);
}

long plot_every(const plot_csv *csv) { return csv->every < 1 ? 1 : csv->every; }

typedef struct kept_ctx {
    const plot_csv *csv;
    const char *src;
} kept_ctx;

/* Copies the header and every `every`-th data row of src (rows counted as the scanner counts them:
 * empty lines are not rows). */
static int write_kept(FILE *out, const void *vctx)
{
    const kept_ctx *c = vctx;
    FILE *in = fopen(c->src, "r");
    if (!in) return -1;
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    long row = -1, every = plot_every(c->csv), written = 0;
    while ((len = getline(&line, &cap, in)) >= 0) {
        if (row >= 0 && (line[0] == '\n' || line[0] == 0)) continue;
        if (row < 0 || row % every == 0) {
            if (row >= 0 && written >= c->csv->n_kept) break;
            fwrite(line, 1, (size_t)len, out);
            if (len == 0 || line[len - 1] != '\n') fputc('\n', out);
            written += row >= 0;
        }
        ++row;
    }
    free(line);
    int bad = ferror(in) || written != c->csv->n_kept;
    fclose(in);
    return bad || ferror(out) ? -1 : 0;
}

int plot_csv_write_kept(const plot_csv *csv, const char *src, const char *dir, const char *name)
{
    kept_ctx c = {csv, src};
    return cli_write_file_atomic(dir, name, write_kept, &c);
}

/* ==== figure descriptions ==== */

const char *plot_color(int k)
{
    /* Okabe & Ito's palette without its yellow, then two darker tones */
    static const char *const c[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#8C564B"};
    return c[(k % 8 + 8) % 8];
}

void plot_figure_init(plot_figure *fig, const char *name, const char *title)
{
    memset(fig, 0, sizeof *fig);
    snprintf(fig->name, sizeof fig->name, "%s", name);
    snprintf(fig->title, sizeof fig->title, "%s", title);
    snprintf(fig->xlabel, sizeof fig->xlabel, "time t (s)");
}

void plot_figure_free(plot_figure *fig)
{
    free(fig->pool);
    fig->pool = NULL;
    fig->pool_n = fig->pool_cap = 0;
}

static int n_rows(const plot_figure *fig)
{
    int n = 0;
    for (int i = 0; i < fig->n_panels; ++i)
        if (fig->panels[i].row + 1 > n) n = fig->panels[i].row + 1;
    return n;
}

plot_panel *plot_add_panel_at(plot_figure *fig, int row, double u0, double u1, const char *title, const char *ylabel)
{
    if (fig->n_panels >= PLOT_MAX_PANELS) {
        fig->overflow = 1;
        return NULL;
    }
    plot_panel *p = &fig->panels[fig->n_panels++];
    memset(p, 0, sizeof *p);
    snprintf(p->title, sizeof p->title, "%s", title ? title : "");
    snprintf(p->ylabel, sizeof p->ylabel, "%s", ylabel ? ylabel : "");
    p->row = row;
    p->u0 = u0;
    p->u1 = u1;
    p->x_lo = p->x_hi = p->y_lo = p->y_hi = (double)NAN;
    p->key = 1;
    return p;
}

plot_panel *plot_add_panel(plot_figure *fig, const char *title, const char *ylabel)
{
    return plot_add_panel_at(fig, n_rows(fig), 0.0, 1.0, title, ylabel);
}

static plot_curve *new_curve(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data, const char *title,
                             const char *color)
{
    if (!p) return NULL;
    if (p->n_curves >= PLOT_MAX_CURVES) {
        fig->overflow = 1;
        return NULL;
    }
    plot_curve *c = &p->curves[p->n_curves++];
    memset(c, 0, sizeof *c);
    c->src = csv;
    snprintf(c->data, sizeof c->data, "%s", data);
    snprintf(c->x, sizeof c->x, "t");
    c->ix = plot_csv_find(csv, "t");
    c->iy = c->iminus = -1;
    c->scale = 1.0;
    snprintf(c->title, sizeof c->title, "%s", title ? title : "");
    snprintf(c->color, sizeof c->color, "%s", color ? color : plot_color(p->n_curves - 1));
    c->width = 1.5;
    c->dash = 1;
    c->every = plot_every(csv);
    c->row0 = 0;
    c->row1 = -1;
    return c;
}

plot_curve *plot_add_curve(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data, const char *x,
                           const char *y, double scale, const char *title, const char *color)
{
    int ix = plot_csv_find(csv, x), iy = plot_csv_find(csv, y);
    if (ix < 0 || iy < 0) return NULL;
    plot_curve *c = new_curve(fig, p, csv, data, title, color);
    if (!c) return NULL;
    snprintf(c->x, sizeof c->x, "%s", x);
    snprintf(c->y, sizeof c->y, "%s", y);
    c->ix = ix;
    c->iy = iy;
    c->scale = scale;
    return c;
}

plot_curve *plot_add_band(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data, const int *cols,
                          int n, double scale, const char *title, const char *color)
{
    if (n < 1 || plot_csv_find(csv, "t") < 0) return NULL;
    if (fig->pool_n + n > fig->pool_cap) {
        int cap = fig->pool_cap ? fig->pool_cap : 64;
        while (cap < fig->pool_n + n) cap *= 2;
        int *np = realloc(fig->pool, sizeof *np * (size_t)cap);
        if (!np) {
            fig->overflow = 1;
            return NULL;
        }
        fig->pool = np;
        fig->pool_cap = cap;
    }
    plot_curve *c = new_curve(fig, p, csv, data, title, color);
    if (!c) return NULL;
    c->kind = PLOT_BAND;
    c->group = fig->pool_n;
    c->n_group = n;
    memcpy(fig->pool + fig->pool_n, cols, sizeof *cols * (size_t)n);
    fig->pool_n += n;
    c->scale = scale;
    return c;
}

void plot_figure_read_thinned(plot_figure *fig, const char *full, const char *thin, long every)
{
    if (fig->n_thin >= PLOT_MAX_THIN || every <= 1) return; /* then the full file is read, as it can be */
    snprintf(fig->thin[fig->n_thin].full, sizeof fig->thin[0].full, "%s", full);
    snprintf(fig->thin[fig->n_thin].thin, sizeof fig->thin[0].thin, "%s", thin);
    fig->thin[fig->n_thin++].every = every;
}

int plot_drop_empty_panels(plot_figure *fig)
{
    int k = 0;
    for (int i = 0; i < fig->n_panels; ++i)
        if (fig->panels[i].n_curves > 0) {
            if (k != i) fig->panels[k] = fig->panels[i];
            ++k;
        }
    fig->n_panels = k;
    /* renumber the rows that are left 0, 1, ... in their order */
    int next = 0;
    for (int r = 0; k > 0 && r <= PLOT_MAX_PANELS * 4; ++r) {
        int used = 0;
        for (int i = 0; i < k; ++i)
            if (fig->panels[i].row == r) fig->panels[i].row = -1 - next, used = 1;
        next += used;
    }
    for (int i = 0; i < k; ++i) fig->panels[i].row = -1 - fig->panels[i].row;
    return k;
}

/* ==== values of the curves (the rows drawn) ==== */

/* The value of curve c at kept row r: the line, or the band's low (hi = 0) or high (hi = 1) edge. */
static double curve_value(const plot_figure *fig, const plot_curve *c, long r, int hi)
{
    const double *row = c->src->kept + r * c->src->n_cols;
    if (c->kind == PLOT_LINE) {
        double v = row[c->iy];
        if (c->iminus >= 0) v -= row[c->iminus];
        return v * c->scale;
    }
    double m = (double)NAN;
    for (int k = 0; k < c->n_group; ++k) {
        double v = row[fig->pool[c->group + k]];
        if (isnan(m) || (hi ? v > m : v < m)) m = v;
    }
    return m * c->scale;
}

int plot_curve_range(const plot_figure *fig, const plot_curve *c, double t0, double t1, double *lo, double *hi)
{
    double a = HUGE_VAL, b = -HUGE_VAL;
    if (c->ix < 0) return -1;
    for (long r = 0; r < c->src->n_kept; ++r) {
        double t = c->src->kept[r * c->src->n_cols + c->ix];
        if (!(t >= t0 && t <= t1)) continue;
        for (int h = 0; h < 1 + (c->kind == PLOT_BAND); ++h) {
            double v = curve_value(fig, c, r, h);
            if (!isfinite(v)) continue;
            if (v < a) a = v;
            if (v > b) b = v;
        }
    }
    if (!(a <= b)) return -1;
    *lo = a;
    *hi = b;
    return 0;
}

static int panel_range(const plot_figure *fig, const plot_panel *p, double t0, double t1, double *lo, double *hi)
{
    double a = HUGE_VAL, b = -HUGE_VAL;
    for (int k = 0; k < p->n_curves; ++k) {
        double l, h;
        if (plot_curve_range(fig, &p->curves[k], t0, t1, &l, &h) != 0) continue;
        if (l < a) a = l;
        if (h > b) b = h;
    }
    if (!(a <= b)) return -1;
    *lo = a;
    *hi = b;
    return 0;
}

void plot_share_y(plot_figure *fig, int row)
{
    double a = HUGE_VAL, b = -HUGE_VAL;
    for (int i = 0; i < fig->n_panels; ++i) {
        const plot_panel *p = &fig->panels[i];
        double l, h;
        if (p->row != row || panel_range(fig, p, -HUGE_VAL, HUGE_VAL, &l, &h) != 0) continue;
        if (l < a) a = l;
        if (h > b) b = h;
    }
    if (!(a <= b)) return;
    double pad = b > a ? 0.05 * (b - a) : (a != 0 ? 0.05 * fabs(a) : 1.0);
    for (int i = 0; i < fig->n_panels; ++i)
        if (fig->panels[i].row == row) fig->panels[i].y_lo = a - pad, fig->panels[i].y_hi = b + pad;
}

/* The smallest of 1, 2, 5 times a power of ten that is >= x. */
static double nice_ceil(double x)
{
    double p = pow(10.0, floor(log10(x)));
    for (int k = 0; k < 3; ++k) {
        static const double m[3] = {1, 2, 5};
        if (m[k] * p >= x * (1 - 1e-12)) return m[k] * p;
    }
    return 10 * p;
}

/* When a panel's curves start far outside the range they keep after the first quarter of the run,
 * the time from the start after which they stay near it (rounded up to 1, 2, 5 x 10^k s); NAN when
 * there is no such transient. */
static double panel_transient(const plot_figure *fig, const plot_panel *p)
{
    if (p->n_curves == 0 || p->curves[0].ix < 0) return (double)NAN;
    const plot_csv *s = p->curves[0].src;
    double T0 = s->t_first, D = s->t_last - s->t_first;
    if (!(D > 0)) return (double)NAN;
    double lo, hi, flo, fhi;
    if (panel_range(fig, p, T0 + 0.25 * D, HUGE_VAL, &lo, &hi) != 0) return (double)NAN;
    if (panel_range(fig, p, -HUGE_VAL, HUGE_VAL, &flo, &fhi) != 0) return (double)NAN;
    double R = hi - lo;
    if (!(R > 0)) R = fmax(1e-12, 0.1 * fmax(fabs(lo), fabs(hi)));
    if (fhi - flo < 3 * R) return (double)NAN; /* the start does not dwarf the rest */
    double band_lo = lo - 0.5 * R, band_hi = hi + 0.5 * R, t_out = (double)NAN;
    for (int k = 0; k < p->n_curves; ++k) {
        const plot_curve *c = &p->curves[k];
        for (long r = 0; r < c->src->n_kept; ++r) {
            double t = c->src->kept[r * c->src->n_cols + c->ix];
            if (t >= T0 + 0.25 * D) break;
            for (int h = 0; h < 1 + (c->kind == PLOT_BAND); ++h) {
                double v = curve_value(fig, c, r, h);
                if (isfinite(v) && (v < band_lo || v > band_hi) && !(t <= t_out)) t_out = t;
            }
        }
    }
    if (isnan(t_out)) return (double)NAN;
    double ts = nice_ceil(fmax(t_out - T0, 1e-3 * D));
    return ts <= D / 3 ? ts : (double)NAN;
}

double plot_split_transient(plot_figure *fig)
{
    double ts = (double)NAN;
    for (int i = 0; i < fig->n_panels; ++i) {
        const plot_panel *p = &fig->panels[i];
        if (p->u0 != 0.0 || p->u1 != 1.0) return (double)NAN; /* rows already divided */
        double t = panel_transient(fig, p);
        if (!(t <= ts)) ts = isnan(t) ? ts : t;
    }
    if (isnan(ts) || fig->n_panels * 2 > PLOT_MAX_PANELS) return (double)NAN;
    int n = fig->n_panels;
    for (int i = 0; i < n; ++i) {
        plot_panel *wide = &fig->panels[i];
        double lo, hi;
        /* a row without a transient of its own keeps one scale in both parts */
        if (isnan(panel_transient(fig, wide)) && !isfinite(wide->y_lo) &&
            panel_range(fig, wide, -HUGE_VAL, HUGE_VAL, &lo, &hi) == 0) {
            double pad = hi > lo ? 0.05 * (hi - lo) : (lo != 0 ? 0.05 * fabs(lo) : 1.0);
            wide->y_lo = lo - pad;
            wide->y_hi = hi + pad;
        }
        double T0 = wide->curves[0].src->t_first;
        plot_panel *narrow = &fig->panels[fig->n_panels++];
        *narrow = *wide;
        narrow->u1 = 0.22;
        narrow->x_lo = T0;
        narrow->x_hi = T0 + ts;
        narrow->key = 0;
        narrow->note[0] = 0;
        snprintf(narrow->title, sizeof narrow->title, "the first %g s", ts);
        wide->u0 = 0.22;
        wide->x_lo = T0 + ts;
        wide->ylabel[0] = 0;
        char t[sizeof wide->title];
        snprintf(t, sizeof t, "%.120s%sfrom t = %g s", wide->title, wide->title[0] ? ", " : "", T0 + ts);
        snprintf(wide->title, sizeof wide->title, "%s", t);
    }
    return ts;
}

double plot_add_detail(plot_figure *fig, const plot_curve *c, double width)
{
    if (!c || c->kind != PLOT_LINE || c->ix < 0 || fig->n_panels * 2 > PLOT_MAX_PANELS) return (double)NAN;
    const plot_csv *s = c->src;
    double best = -1, tc = (double)NAN;
    for (long r = 0; r < s->n_kept; ++r) {
        double v = fabs(curve_value(fig, c, r, 0));
        if (isfinite(v) && v > best) best = v, tc = s->kept[r * s->n_cols + c->ix];
    }
    if (isnan(tc) || !(s->t_last - s->t_first > 4 * width)) return (double)NAN;
    double t0 = fmin(fmax(tc - width / 2, s->t_first), s->t_last - width);
    t0 = floor(t0 * 10 + 0.5) / 10;
    int n = fig->n_panels;
    for (int i = 0; i < n; ++i) {
        plot_panel *full = &fig->panels[i];
        if (full->u0 != 0.0 || full->u1 != 1.0) return (double)NAN;
    }
    for (int i = 0; i < n; ++i) {
        plot_panel *full = &fig->panels[i];
        plot_panel *zoom = &fig->panels[fig->n_panels++];
        *zoom = *full;
        full->u1 = 0.72;
        full->key = 0;
        zoom->u0 = 0.72;
        zoom->x_lo = t0;
        zoom->x_hi = t0 + width;
        zoom->ylabel[0] = 0;
        zoom->note[0] = 0;
        snprintf(zoom->title, sizeof zoom->title, "detail: %g to %g s", t0, t0 + width);
        /* every row of the window, not the thinned rows of the whole run */
        for (int k = 0; k < zoom->n_curves; ++k) {
            plot_curve *z = &zoom->curves[k];
            const plot_csv *zs = z->src;
            long a = -1, b = -1;
            for (long r = 0; r < zs->n_kept && z->ix >= 0; ++r) {
                double t = zs->kept[r * zs->n_cols + z->ix];
                if (t >= t0 && a < 0) a = r;
                if (t <= t0 + width) b = r;
            }
            if (a < 0 || b < a) continue;
            z->row0 = (a > 0 ? a - 1 : 0) * z->every;
            z->row1 = (b + 1) * z->every + z->every;
            z->every = 1;
        }
    }
    return t0;
}

/* ==== scripts ==== */

void plot_quote(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; ++s) {
        if (*s == '\'') fputc('\'', f);
        if (*s == '\n') { fputc(' ', f); continue; }
        fputc(*s, f);
    }
    fputc('\'', f);
}

static const char *formats_string(int formats)
{
    if ((formats & PLOT_PNG) && (formats & PLOT_SVG)) return "png svg";
    return (formats & PLOT_SVG) ? "svg" : "png";
}

void plot_script_head(FILE *f, const char *name, const char *generator, int formats)
{
    fprintf(f, "# %s.gp, written by %s.\n", name, generator);
    fputs("# Edit it and re-run it from anywhere: gnuplot path/to/this/script.gp\n"
          "# It reads its data relative to its own directory and writes the images there.\n\n", f);
    fprintf(f, "formats = \"%s\"   # \"png\", \"svg\" or \"png svg\"\n\n", formats_string(formats));
    fputs("# go to the directory of this script (ARG0 is its path when run as `gnuplot FILE`)\n"
          "here = \".\"\n"
          "do for [i = strlen(ARG0):1:-1] { if (ARG0[i:i] eq \"/\") { here = (i > 1) ? ARG0[1:i-1] : \"/\"; break } }\n"
          "cd here\n"
          "set encoding utf8\n\n",
          f);
}

void plot_script_loop(FILE *f, const char *name, int width, int height)
{
    fputs("do for [fmt in formats] {\n", f);
    fprintf(f,
            "  if (fmt eq \"svg\") {\n"
            "    set terminal svg size %d,%d font 'DejaVu Sans,10' enhanced background '#ffffff'\n"
            "  } else {\n"
            "    set terminal pngcairo size %d,%d font 'DejaVu Sans,10' enhanced\n"
            "  }\n",
            width, height, width, height);
    fprintf(f, "  set output '%s.'.fmt\n", name);
}

void plot_script_begin(FILE *f, const char *name, const char *generator, int formats, int width, int height)
{
    plot_script_head(f, name, generator, formats);
    fputs("set datafile separator whitespace\n\n", f);
    plot_script_loop(f, name, width, height);
}

void plot_script_end(FILE *f)
{
    fputs("  set output\n}\n", f);
}

/* The data of a figure: each data file is read once per datablock, every n-th row, into datablocks
 * whose columns are the time and each distinct curve's values (a band takes two: low and high).
 * gnuplot takes at most 14 columns in a `using`, so a file with more curves fills several blocks.
 * (gnuplot re-reads a file for every curve otherwise, which made drawing slower than simulating.) */
enum { TABLE_MAX_VALUES = 13, MAX_FIG_CURVES = PLOT_MAX_PANELS * PLOT_MAX_CURVES };

typedef struct table_plan {
    int n_tables;
    const char *data[MAX_FIG_CURVES]; /* file of table k */
    long every[MAX_FIG_CURVES], row0[MAX_FIG_CURVES], row1[MAX_FIG_CURVES];
    int n_cols[MAX_FIG_CURVES];       /* columns of table k, time included */
    const plot_curve *first[MAX_FIG_CURVES][TABLE_MAX_VALUES + 1]; /* the curve behind each column (from 2) */
    int table[PLOT_MAX_PANELS][PLOT_MAX_CURVES]; /* curve -> table */
    int col[PLOT_MAX_PANELS][PLOT_MAX_CURVES];   /* curve -> its (first) column in the table, 1-based */
    int band[PLOT_MAX_PANELS][PLOT_MAX_CURVES];  /* band curve -> its array number b<k> */
    int n_bands;
} table_plan;

static int same_values(const plot_figure *fig, const plot_curve *a, const plot_curve *b)
{
    if (a->kind != b->kind || a->scale != b->scale || strcmp(a->data, b->data) || a->every != b->every ||
        a->row0 != b->row0 || a->row1 != b->row1 || strcmp(a->x, b->x))
        return 0;
    if (a->kind == PLOT_LINE) return !strcmp(a->y, b->y) && !strcmp(a->minus, b->minus);
    return a->n_group == b->n_group &&
           !memcmp(fig->pool + a->group, fig->pool + b->group, sizeof(int) * (size_t)a->n_group);
}

static void plan_tables(const plot_figure *fig, table_plan *tp)
{
    memset(tp, 0, sizeof *tp);
    for (int i = 0; i < fig->n_panels; ++i)
        for (int k = 0; k < fig->panels[i].n_curves; ++k) {
            const plot_curve *c = &fig->panels[i].curves[k];
            int width = c->kind == PLOT_BAND ? 2 : 1, found = 0;
            /* the same values already read (a curve drawn in two panels)? */
            for (int t = 0; t < tp->n_tables && !found; ++t)
                for (int j = 2; j <= tp->n_cols[t] && !found; ++j)
                    if (tp->first[t][j - 1] && same_values(fig, tp->first[t][j - 1], c)) {
                        tp->table[i][k] = t;
                        tp->col[i][k] = j;
                        found = 1;
                    }
            if (c->kind == PLOT_BAND) {
                int b = 0;
                for (int i2 = 0; i2 <= i && !b; ++i2)
                    for (int k2 = 0; k2 < (i2 == i ? k : fig->panels[i2].n_curves) && !b; ++k2) {
                        const plot_curve *o = &fig->panels[i2].curves[k2];
                        if (o->kind == PLOT_BAND && o->n_group == c->n_group &&
                            !memcmp(fig->pool + o->group, fig->pool + c->group, sizeof(int) * (size_t)c->n_group))
                            b = tp->band[i2][k2];
                    }
                tp->band[i][k] = b ? b : ++tp->n_bands;
            }
            if (found) continue;
            int t = 0;
            while (t < tp->n_tables && (strcmp(tp->data[t], c->data) || tp->every[t] != c->every || tp->row0[t] != c->row0 ||
                                        tp->row1[t] != c->row1 || tp->n_cols[t] - 1 + width > TABLE_MAX_VALUES))
                ++t;
            if (t == tp->n_tables) {
                tp->data[t] = c->data;
                tp->every[t] = c->every;
                tp->row0[t] = c->row0;
                tp->row1[t] = c->row1;
                tp->n_cols[t] = 1;
                tp->n_tables++;
            }
            tp->table[i][k] = t;
            tp->col[i][k] = tp->n_cols[t] + 1;
            tp->first[t][tp->n_cols[t]] = c;
            tp->n_cols[t] += width;
        }
}

static void write_band_arrays(FILE *f, const plot_figure *fig, const table_plan *tp)
{
    int written = 0;
    for (int i = 0; i < fig->n_panels; ++i)
        for (int k = 0; k < fig->panels[i].n_curves; ++k) {
            const plot_curve *c = &fig->panels[i].curves[k];
            if (c->kind != PLOT_BAND || tp->band[i][k] <= written) continue;
            written = tp->band[i][k];
            fprintf(f, "# b%d: the columns of", written);
            for (int j = 0; j < c->n_group; ++j) fprintf(f, " %s", c->src->names[fig->pool[c->group + j]]);
            fprintf(f, "\narray b%d[%d] = [", written, c->n_group);
            for (int j = 0; j < c->n_group; ++j) fprintf(f, "%s%d", j ? ", " : "", fig->pool[c->group + j] + 1);
            fputs("]\n", f);
        }
}

/* A column by its number (1-based) when the scan found it: gnuplot finds a column by name by
 * comparing it with the header's names at every row, which took most of a figure's time. */
static void write_column(FILE *f, int index, const char *name)
{
    if (index >= 0) fprintf(f, "column(%d)", index + 1);
    else fprintf(f, "column(\"%s\")", name);
}

static void write_values(FILE *f, const plot_curve *c, int band)
{
    if (c->kind == PLOT_BAND) {
        /* the lowest and the highest of the band's columns in this row (NaN skipped) */
        for (int h = 0; h < 2; ++h)
            fprintf(f, ":(m = NaN, sum [i=1:|b%d|] (v = column(b%d[i]), m = (m != m || v %c m) ? v : m, 0), m*%.17g)", band,
                    band, h ? '>' : '<', c->scale);
    } else if (c->minus[0]) {
        fputs(":((", f);
        write_column(f, c->iy, c->y);
        fputc('-', f);
        write_column(f, c->iminus, c->minus);
        fprintf(f, ")*%.17g)", c->scale);
    } else {
        fputs(":(", f);
        write_column(f, c->iy, c->y);
        fprintf(f, "*%.17g)", c->scale);
    }
}

static void write_tables(FILE *f, const plot_figure *fig, const table_plan *tp)
{
    fputs("# the data: each CSV is read into datablocks ($d1, ...) of at most 13 values; its first line names the\n"
          "# columns, which are read by number (listed by name below)\n"
          "set datafile separator ','\n"
          "set datafile columnheaders\n",
          f);
    if (tp->n_bands) {
        fputs("# bands: the lowest and the highest of these columns at each time\n", f);
        write_band_arrays(f, fig, tp);
    }
    for (int t = 0; t < tp->n_tables; ++t) {
        char rows[64] = "";
        const char *thin = NULL;
        for (int k = 0; k < fig->n_thin && !thin && tp->row1[t] < 0; ++k)
            if (!strcmp(fig->thin[k].full, tp->data[t]) && fig->thin[k].every == tp->every[t]) thin = fig->thin[k].thin;
        if (tp->row1[t] >= 0) snprintf(rows, sizeof rows, " of rows %ld to %ld", tp->row0[t], tp->row1[t]);
        if (thin)
            fprintf(f, "# $d%d <- %s: rows 0, %ld, %ld, ... of %s (to draw every row, read that file instead); its columns:"
                       "\n#   1: %s",
                    t + 1, thin, tp->every[t], 2 * tp->every[t], tp->data[t], tp->first[t][1] ? tp->first[t][1]->x : "t");
        else
            fprintf(f, "# $d%d <- %s, 1 row in %ld%s; its columns:\n#   1: %s", t + 1, tp->data[t], tp->every[t], rows,
                    tp->first[t][1] ? tp->first[t][1]->x : "t");
        for (int j = 2; j <= tp->n_cols[t]; ++j) {
            const plot_curve *c = tp->first[t][j - 1];
            if (!c) continue;
            if (c->kind == PLOT_BAND)
                fprintf(f, "\n#   %d, %d: lowest and highest of %d columns, times %.6g", j, j + 1, c->n_group, c->scale);
            else if (c->minus[0])
                fprintf(f, "\n#   %d: %s - %s (columns %d - %d), times %.6g", j, c->y, c->minus, c->iy + 1, c->iminus + 1,
                        c->scale);
            else
                fprintf(f, "\n#   %d: %s (column %d), times %.6g", j, c->y, c->iy + 1, c->scale);
        }
        fprintf(f, "\nset table $d%d\nplot ", t + 1);
        plot_quote(f, thin ? thin : tp->data[t]);
        if (tp->row1[t] >= 0) fprintf(f, " every %ld::%ld::%ld", tp->every[t], tp->row0[t], tp->row1[t]);
        else if (!thin) fprintf(f, " every %ld", tp->every[t]);
        fputs(" using (", f);
        if (tp->first[t][1]) write_column(f, tp->first[t][1]->ix, tp->first[t][1]->x);
        else fputs("column(\"t\")", f);
        fputc(')', f);
        for (int j = 2; j <= tp->n_cols[t]; ++j) {
            const plot_curve *c = tp->first[t][j - 1];
            if (!c) continue;
            int band = 0;
            for (int i = 0; i < fig->n_panels && !band; ++i)
                for (int k = 0; k < fig->panels[i].n_curves; ++k)
                    if (&fig->panels[i].curves[k] == c) band = tp->band[i][k];
            write_values(f, c, band);
        }
        fputs(" with table\nunset table\n", f);
    }
    fputs("set datafile separator whitespace\nset datafile nocolumnheaders\n\n", f);
}

static void write_curve(FILE *f, const plot_curve *c, int table, int col, int first, int key)
{
    fputs(first ? "  plot " : ", \\\n       ", f);
    if (c->kind == PLOT_BAND)
        fprintf(f, "$d%d using 1:%d:%d with filledcurves fc rgb '%s' fs transparent solid 0.3 noborder", table + 1, col,
                col + 1, c->color);
    else
        fprintf(f, "$d%d using 1:%d with lines lw %.3g lc rgb '%s' dt %d", table + 1, col, c->width, c->color, c->dash);
    if (!key || !c->title[0]) {
        fputs(" notitle", f);
        return;
    }
    fputs(" title ", f);
    plot_quote(f, c->title);
    if (c->literal) fputs(" noenhanced", f);
}

typedef struct figure_ctx {
    const plot_figure *fig;
    int formats;
    const char *generator;
} figure_ctx;

/* Pixels the y tic labels of a panel take: gnuplot's tics for the range shown, about 5 of them,
 * at 7 px a character. */
static int ytic_width(const plot_figure *fig, const plot_panel *p)
{
    double lo = p->y_lo, hi = p->y_hi;
    if (!(isfinite(lo) && isfinite(hi)) &&
        panel_range(fig, p, isfinite(p->x_lo) ? p->x_lo : -HUGE_VAL, isfinite(p->x_hi) ? p->x_hi : HUGE_VAL, &lo, &hi) != 0)
        return 40;
    double span = hi - lo;
    if (!(span > 0)) span = fmax(fabs(hi), 1e-300);
    double step = nice_ceil(span / 6.0);
    int decimals = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (decimals > 12) decimals = 12;
    int chars = 1;
    for (double v = ceil(lo / step) * step; v <= hi + 1e-9 * step && chars < 30; v += step) {
        char buf[64];
        int len = snprintf(buf, sizeof buf, "%.*f", decimals, fabs(v) < 1e-12 * step ? 0.0 : v);
        if (len > chars) chars = len;
    }
    return (int)(7.5 * chars) + 12;
}

/* The figure's geometry in pixels. */
typedef struct layout {
    int W, H, rows;
    int top, row_h, bottom, tics, key_w, left;
    int titled[PLOT_MAX_PANELS]; /* rows with a panel title */
} layout;

static void plan_layout(const plot_figure *fig, layout *L)
{
    memset(L, 0, sizeof *L);
    L->rows = n_rows(fig);
    L->W = fig->width > 0 ? fig->width : PLOT_WIDTH;
    L->row_h = fig->row_height > 0 ? fig->row_height : L->rows <= 1 ? 430 : L->rows == 2 ? 270 : L->rows == 3 ? 225 : 190;
    L->top = 40;
    L->tics = 38;
    L->bottom = 30;
    L->left = 60;
    for (int i = 0; i < fig->n_panels; ++i) {
        const plot_panel *p = &fig->panels[i];
        int tw = ytic_width(fig, p) + 34; /* the leftmost panels share the widest tic labels and the y label */
        if (p->u0 == 0 && tw > L->left) L->left = tw;
        if (p->title[0] && p->row < PLOT_MAX_PANELS) L->titled[p->row] = 1;
        for (int k = 0; p->key && k < p->n_curves; ++k) {
            /* about 6.3 px a character at 10 pt, the line sample and the margins beside it */
            int w = p->curves[k].title[0] ? (int)(6.3 * (double)strlen(p->curves[k].title)) + 60 : 0;
            if (w > L->key_w) L->key_w = w < 150 ? 150 : w > 320 ? 320 : w;
        }
    }
    L->H = L->top + L->rows * L->row_h + L->bottom;
}

static void write_panel(FILE *f, const plot_figure *fig, const layout *L, const table_plan *tp, int i)
{
    const plot_panel *p = &fig->panels[i];
    double W = L->W, H = L->H;
    double area_l = L->left / W, area_r = 1.0 - (L->key_w + 10) / W, area_w = area_r - area_l;
    double l = area_l + p->u0 * area_w + (p->u0 > 0 ? (ytic_width(fig, p) + (p->ylabel[0] ? 24 : 4)) / W : 0.0);
    double r = area_l + p->u1 * area_w - (p->u1 < 1 ? 12.0 / W : 0.0);
    double row_top = L->top + p->row * L->row_h + (L->titled[p->row] ? 22 : 0);
    double row_bottom = L->top + (p->row + 1) * L->row_h - L->tics;
    fprintf(f, "  set lmargin at screen %.4f\n  set rmargin at screen %.4f\n", l, r);
    fprintf(f, "  set tmargin at screen %.4f\n  set bmargin at screen %.4f\n", 1 - row_top / H, 1 - row_bottom / H);
    fputs("  set title ", f);
    plot_quote(f, p->title);
    fputs(" noenhanced\n  set ylabel ", f);
    plot_quote(f, p->ylabel);
    fputs("\n  set xlabel ", f);
    plot_quote(f, p->row == L->rows - 1 ? fig->xlabel : "");
    fputc('\n', f);
    char xlo[32] = "*", xhi[32] = "*";
    if (isfinite(p->x_lo)) snprintf(xlo, sizeof xlo, "%.10g", p->x_lo);
    if (isfinite(p->x_hi)) snprintf(xhi, sizeof xhi, "%.10g", p->x_hi);
    fprintf(f, "  set xrange [%s:%s]\n  set autoscale xfix\n", xlo, xhi);
    if (isfinite(p->y_lo) && isfinite(p->y_hi)) fprintf(f, "  set yrange [%.10g:%.10g]\n", p->y_lo, p->y_hi);
    else fputs("  set yrange [*:*]\n", f);
    int key = 0;
    for (int k = 0; p->key && k < p->n_curves; ++k) key |= p->curves[k].title[0] != 0;
    if (key)
        fprintf(f, "  set key at screen %.4f,%.4f left top Left reverse vertical spacing 1.1 samplen 2.5\n",
                area_r + 4.0 / W, 1 - row_top / H);
    else
        fputs("  unset key\n", f);
    if (p->note[0]) {
        fputs("  set label 98 ", f);
        plot_quote(f, p->note);
        fputs(" at graph 0.015,0.93 left front font ',9' boxed noenhanced\n", f);
    }
    for (int k = 0; k < p->n_curves; ++k) write_curve(f, &p->curves[k], tp->table[i][k], tp->col[i][k], k == 0, key);
    fputc('\n', f);
    if (p->note[0]) fputs("  unset label 98\n", f);
}

static int write_figure(FILE *f, const void *vctx)
{
    const figure_ctx *ctx = vctx;
    const plot_figure *fig = ctx->fig;
    layout L;
    plan_layout(fig, &L);
    table_plan *tp = malloc(sizeof *tp);
    if (!tp) return -1;
    plan_tables(fig, tp);
    fprintf(f, "# %s\n", fig->title);
    plot_script_head(f, fig->name, ctx->generator, ctx->formats);
    write_tables(f, fig, tp);
    plot_script_loop(f, fig->name, L.W, L.H);
    fputs("  set multiplot title ", f);
    plot_quote(f, fig->title);
    fputs(" font ',12'\n"
          "  set grid\n"
          "  set style textbox opaque noborder\n",
          f);
    for (int i = 0; i < fig->n_panels; ++i) write_panel(f, fig, &L, tp, i);
    fputs("  unset multiplot\n", f);
    plot_script_end(f);
    free(tp);
    return ferror(f) ? -1 : 0;
}

int plot_write_figure_script(const char *dir, const plot_figure *fig, int formats, const char *generator)
{
    char name[64];
    snprintf(name, sizeof name, "%s.gp", fig->name);
    figure_ctx ctx = {fig, formats, generator};
    return cli_write_file_atomic(dir, name, write_figure, &ctx);
}

void plot_remove_figure_files(const char *dir, const char *name)
{
    static const char *const ext[] = {"gp", "png", "svg", "dat"};
    char p[4096];
    for (size_t k = 0; k < sizeof ext / sizeof ext[0]; ++k) {
        snprintf(p, sizeof p, "%.4000s/%.31s.%s", dir, name, ext[k]);
        unlink(p);
    }
}

/* ==== running gnuplot ==== */

static const char *gnuplot_program(void)
{
    const char *g = getenv("CDPR_GNUPLOT");
    return g && g[0] ? g : "gnuplot";
}

void plot_report_no_gnuplot(const char *who, const char *where)
{
    fprintf(stderr,
            "%s: gnuplot is not installed (cannot run '%s'): the figures were not drawn.\n"
            "  Install it (Debian/Ubuntu: apt-get install gnuplot-nox) and draw them with `gnuplot %s/*.gp`,\n"
            "  or re-run this command. ($CDPR_GNUPLOT names another gnuplot program.)\n",
            who, gnuplot_program(), where);
}

/* Copies the log to stderr, prefixed, and removes it. */
static void flush_log(const char *log, const char *prefix, int show)
{
    FILE *f = fopen(log, "r");
    if (f) {
        char line[1024];
        while (fgets(line, sizeof line, f))
            if (show && line[0] != '\n') fprintf(stderr, "%s%s%s", prefix, line, strchr(line, '\n') ? "" : "\n");
        fclose(f);
    }
    unlink(log);
}

static int file_nonempty(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : 0;
}

static void job_paths(const char *dir, const char *name, char *script, char *log, size_t n)
{
    snprintf(script, n, "%.4000s/%.31s.gp", dir, name);
    snprintf(log, n, "%.4000s/.%.31s.log", dir, name);
}

/* Spawns gnuplot on the script with its output in log; returns its pid, or -1 with *spawn_errno. */
static pid_t spawn_gnuplot(const char *script, const char *log, int *spawn_errno)
{
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    char *argv[3] = {(char *)gnuplot_program(), (char *)script, NULL};
    pid_t pid;
    int e = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (e != 0) {
        *spawn_errno = e;
        return -1;
    }
    return pid;
}

/* The outcome of a gnuplot that could not start (err) or ended with wait status `status`. */
static plot_run_status job_outcome(const char *dir, const char *name, int formats, int started, int err, int status,
                                   char *msg, size_t msg_size)
{
    char script[4096], log[4096], prefix[128];
    job_paths(dir, name, script, log, sizeof script);
    snprintf(prefix, sizeof prefix, "gnuplot (%s.gp): ", name);
    if (!started) {
        unlink(log);
        snprintf(msg, msg_size, "cannot run %s: %s", gnuplot_program(), strerror(err));
        return (err == ENOENT || err == EACCES || err == ENOEXEC) ? PLOT_RUN_NO_GNUPLOT : PLOT_RUN_FAILED;
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
        flush_log(log, prefix, 1);
        snprintf(msg, msg_size, "%s could not be started", gnuplot_program());
        return PLOT_RUN_NO_GNUPLOT;
    }
    int ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    /* gnuplot's warnings matter (a column it could not read draws nothing): show them */
    flush_log(log, prefix, !ok || file_size(log) > 0);
    if (!ok) {
        if (WIFSIGNALED(status))
            snprintf(msg, msg_size, "gnuplot %.31s.gp was killed by signal %d", name, WTERMSIG(status));
        else
            snprintf(msg, msg_size, "gnuplot %.300s/%.31s.gp failed (exit status %d)", dir, name, WEXITSTATUS(status));
        return PLOT_RUN_FAILED;
    }
    static const struct { int bit; const char *ext; } out[] = {{PLOT_PNG, "png"}, {PLOT_SVG, "svg"}};
    for (size_t k = 0; k < 2; ++k) {
        if (!(formats & out[k].bit)) continue;
        char img[4096];
        snprintf(img, sizeof img, "%.4000s/%.31s.%s", dir, name, out[k].ext);
        if (!file_nonempty(img)) {
            snprintf(msg, msg_size, "gnuplot %.31s.gp ran but wrote no %.300s", name, img);
            return PLOT_RUN_FAILED;
        }
    }
    msg[0] = 0;
    return PLOT_RUN_OK;
}

/* Waits for child pid; a stop signal (SIGINT, SIGTERM) meanwhile ends it, so that the command
 * stops within its second even when the child draws several figures. Returns 0, or -1 (errno). */
static int wait_child(pid_t pid, int *status)
{
    for (int ended = 0;;) {
        pid_t r = waitpid(pid, status, WNOHANG);
        if (r == pid) return 0;
        if (r < 0 && errno != EINTR) return -1;
        if (cli_stop_signal && !ended) ended = kill(pid, SIGTERM) == 0;
        struct timespec nap = {0, 5000000}; /* 5 ms */
        nanosleep(&nap, NULL);
    }
}

void plot_job_run(plot_job *j)
{
    char script[4096], log[4096];
    int err = 0, status = 0;
    double t = cli_now();
    job_paths(j->dir, j->name, script, log, sizeof script);
    pid_t pid = spawn_gnuplot(script, log, &err);
    if (pid > 0 && wait_child(pid, &status) != 0) {
        snprintf(j->msg, sizeof j->msg, "lost track of gnuplot: %s", strerror(errno));
        j->status = PLOT_RUN_FAILED;
        j->seconds = cli_now() - t;
        return;
    }
    j->status = job_outcome(j->dir, j->name, j->formats, pid > 0, err, status, j->msg, sizeof j->msg);
    j->seconds = cli_now() - t;
}

/* The driver of a group: calls each job's script by its absolute path (every script goes to its
 * own directory, so a relative path would be wrong after the first). */
static int write_driver(const char *path, const plot_job *jobs, int n)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fputs("# drawn by cdpr: each script as if alone\n", f);
    int bad = 0;
    for (int k = 0; k < n && !bad; ++k) {
        char abs[PATH_MAX], script[PATH_MAX + 64];
        if (!realpath(jobs[k].dir, abs)) {
            bad = 1;
            break;
        }
        snprintf(script, sizeof script, "%s/%s.gp", abs, jobs[k].name);
        fputs("call ", f);
        plot_quote(f, script);
        fputs("\nreset session\n", f);
    }
    bad |= ferror(f);
    bad |= fclose(f) != 0;
    return bad ? -1 : 0;
}

void plot_jobs_run_together(plot_job *jobs, int n)
{
    if (n <= 0) return;
    if (n == 1) {
        plot_job_run(jobs);
        return;
    }
    char driver[4096], log[4096];
    snprintf(driver, sizeof driver, "%.4000s/.%.31s.group.gp", jobs[0].dir, jobs[0].name);
    snprintf(log, sizeof log, "%.4000s/.%.31s.group.log", jobs[0].dir, jobs[0].name);
    double t = cli_now();
    int err = 0, status = 0;
    pid_t pid = write_driver(driver, jobs, n) == 0 ? spawn_gnuplot(driver, log, &err) : (pid_t)-1;
    if (pid > 0 && wait_child(pid, &status) != 0) status = -1;
    unlink(driver);
    int started = pid > 0;
    if (started && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        char prefix[128];
        snprintf(prefix, sizeof prefix, "gnuplot (%.31s.gp and %d more): ", jobs[0].name, n - 1);
        flush_log(log, prefix, 1); /* its warnings, if any */
        double share = (cli_now() - t) / n;
        for (int k = 0; k < n; ++k) { /* exit status 0: do the images exist? */
            jobs[k].status = job_outcome(jobs[k].dir, jobs[k].name, jobs[k].formats, 1, 0, 0, jobs[k].msg, sizeof jobs[k].msg);
            jobs[k].seconds = share;
        }
        return;
    }
    unlink(log);
    if (pid < 0 && err != 0 && (err == ENOENT || err == EACCES || err == ENOEXEC)) { /* no gnuplot at all */
        for (int k = 0; k < n; ++k)
            jobs[k].status = job_outcome(jobs[k].dir, jobs[k].name, jobs[k].formats, 0, err, 0, jobs[k].msg, sizeof jobs[k].msg);
        return;
    }
    for (int k = 0; k < n && !cli_stop_signal; ++k) plot_job_run(&jobs[k]); /* which one failed; the others drawn */
}

int plot_batch_add(plot_batch *b, const char *dir, const char *name, int formats)
{
    if (b->n >= PLOT_BATCH_MAX) return -1;
    int k = b->n++;
    snprintf(b->job[k].dir, sizeof b->job[k].dir, "%s", dir);
    snprintf(b->job[k].name, sizeof b->job[k].name, "%s", name);
    b->job[k].formats = formats;
    b->job[k].status = PLOT_RUN_FAILED;
    b->job[k].seconds = 0;
    snprintf(b->job[k].msg, sizeof b->job[k].msg, "not run");
    return k;
}

void plot_batch_run(plot_batch *b, int parallel)
{
    pid_t pid[PLOT_BATCH_MAX];
    double started[PLOT_BATCH_MAX];
    int next = 0, running = 0;
    if (parallel < 1) parallel = 1;
    while (next < b->n || running > 0) {
        while (running < parallel && next < b->n) {
            char script[4096], log[4096];
            int k = next++, err = 0;
            job_paths(b->job[k].dir, b->job[k].name, script, log, sizeof script);
            started[k] = cli_now();
            pid[k] = spawn_gnuplot(script, log, &err);
            if (pid[k] < 0)
                b->job[k].status = job_outcome(b->job[k].dir, b->job[k].name, b->job[k].formats, 0, err, 0, b->job[k].msg,
                                               sizeof b->job[k].msg);
            else
                running++;
        }
        if (running == 0) continue;
        int status = 0;
        pid_t done = waitpid(-1, &status, 0);
        if (done < 0) {
            if (errno == EINTR) continue;
            /* no child left to wait for: those still marked running are lost */
            for (int k = 0; k < next; ++k)
                if (pid[k] > 0) {
                    pid[k] = -1;
                    snprintf(b->job[k].msg, sizeof b->job[k].msg, "lost track of gnuplot: %s", strerror(errno));
                }
            running = 0;
            continue;
        }
        for (int k = 0; k < next; ++k)
            if (pid[k] == done) {
                pid[k] = -1;
                running--;
                b->job[k].status = job_outcome(b->job[k].dir, b->job[k].name, b->job[k].formats, 1, 0, status,
                                               b->job[k].msg, sizeof b->job[k].msg);
                b->job[k].seconds = cli_now() - started[k];
            }
    }
}

plot_run_status plot_run_gnuplot(const char *dir, const char *name, int formats, char *msg, size_t msg_size)
{
    plot_batch *b = malloc(sizeof *b);
    if (!b) {
        snprintf(msg, msg_size, "out of memory");
        return PLOT_RUN_FAILED;
    }
    b->n = 0;
    plot_batch_add(b, dir, name, formats);
    plot_batch_run(b, 1);
    plot_run_status st = b->job[0].status;
    snprintf(msg, msg_size, "%s", b->job[0].msg);
    free(b);
    return st;
}

/* ==== curve sets ==== */

#define RAD2DEG (180.0 / CDPR_PI)

const plot_component *plot_error_component(int k)
{
    static const plot_component c[6] = {
        {"ex", "e_x", 1e3, "mm"},           {"ey", "e_y", 1e3, "mm"},
        {"ez", "e_z", 1e3, "mm"},           {"eroll", "e_{roll}", RAD2DEG, "°"},
        {"epitch", "e_{pitch}", RAD2DEG, "°"}, {"eyaw", "e_{yaw}", RAD2DEG, "°"},
    };
    return &c[k < 0 ? 0 : k > 5 ? 5 : k];
}

static void silent_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    (void)user, (void)file, (void)line, (void)col, (void)path, (void)message;
}

/* Number of the column "<prefix><n><suffix>" (n >= 1), or 0. */
static int numbered(const char *name, const char *prefix, const char *suffix)
{
    size_t lp = strlen(prefix), ls = strlen(suffix), len = strlen(name);
    if (len <= lp + ls || strncmp(name, prefix, lp) || strcmp(name + len - ls, suffix)) return 0;
    int n = 0;
    for (size_t k = lp; k < len - ls; ++k) {
        if (name[k] < '0' || name[k] > '9' || n > 100000000) return 0;
        n = 10 * n + (name[k] - '0');
    }
    return n;
}

void plot_cables_free(plot_cables *c)
{
    free(c->names);
    free(c->role);
    free(c->tower);
    memset(c, 0, sizeof *c);
}

int plot_read_cables(const char *run_dir, const plot_csv *csv, plot_cables *rc)
{
    memset(rc, 0, sizeof *rc);
    int n = 0;
    for (int k = 0; k < csv->n_cols; ++k) {
        n += numbered(csv->names[k], "cable", "_tension") > 0;
        rc->n_towers += numbered(csv->names[k], "tower", "_deflection") > 0;
    }
    rc->names = calloc((size_t)n + 1, sizeof *rc->names);
    rc->role = calloc((size_t)n + 1, sizeof *rc->role);
    rc->tower = calloc((size_t)n + 1, sizeof *rc->tower);
    if (!rc->names || !rc->role || !rc->tower) {
        plot_cables_free(rc);
        return -1;
    }
    for (int k = 0; k < csv->n_cols && rc->n < n; ++k) {
        int i = numbered(csv->names[k], "cable", "_tension");
        if (i <= 0) continue;
        snprintf(rc->names[rc->n], sizeof rc->names[0], "cable%d", i);
        rc->role[rc->n] = CDPR_ROLE_OTHER;
        rc->tower[rc->n++] = -1;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/resolved.yaml", run_dir);
    if (access(path, R_OK) != 0) return 0;
    cdpr_scenario sc;
    if (cdpr_scenario_load_file(path, NULL, 0, &sc, silent_diag, NULL) != CDPR_OK) return 0;
    if (sc.robot.n_cables == rc->n) {
        for (int i = 0; i < rc->n; ++i) {
            const char *nm = cdpr_scenario_cable_name(&sc, i);
            if (nm) snprintf(rc->names[i], sizeof rc->names[0], "%.28s (cable%d)", nm, (i + 1) % 100000);
            rc->role[i] = (int)sc.robot.cables[i].role;
            rc->tower[i] = sc.robot.cables[i].tower;
        }
    }
    cdpr_scenario_free(&sc);
    return 0;
}

static const char *role_word(int role)
{
    return role == CDPR_ROLE_UPPER ? "upper" : role == CDPR_ROLE_LOWER ? "lower" : "other";
}

static const char *role_color(int role)
{
    return role == CDPR_ROLE_UPPER ? "#0072B2" : role == CDPR_ROLE_LOWER ? "#D55E00" : "#009E73";
}

/* Band of columns cols[0..n) with the two extreme columns drawn as curves: the one that reaches the
 * highest value and the one that reaches the lowest (|values| when by_abs). */
static void add_band_with_extremes(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data, const int *cols,
                                   int n, double scale, const char *what, const char *const *names, const char *color)
{
    char title[128];
    snprintf(title, sizeof title, "%s (%d): range", what, n);
    plot_curve *b = plot_add_band(fig, p, csv, data, cols, n, scale, title, color);
    if (b) b->literal = 1;
    int hi = -1, lo = -1;
    for (int k = 0; k < n; ++k) {
        int c = cols[k];
        if (isfinite(csv->max[c]) && (hi < 0 || csv->max[c] > csv->max[cols[hi]])) hi = k;
        if (isfinite(csv->min[c]) && (lo < 0 || csv->min[c] < csv->min[cols[lo]])) lo = k;
    }
    for (int e = 0; e < 2; ++e) {
        int k = e ? lo : hi;
        if (k < 0 || (e && lo == hi)) continue;
        snprintf(title, sizeof title, "%s %s", e ? "min" : "max", names[k]);
        plot_curve *c = plot_add_curve(fig, p, csv, data, "t", csv->names[cols[k]], scale, title, color);
        if (!c) continue;
        c->literal = 1;
        c->width = 1.2;
        c->dash = e ? 2 : 1;
    }
}

void plot_add_error_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data, int first, int n)
{
    for (int k = 0; k < n; ++k) {
        const plot_component *c = plot_error_component(first + k);
        plot_add_curve(fig, p, csv, data, "t", c->column, c->scale, c->label, plot_color((first + k) % 3));
    }
}

/* Colour of tower j (0-based), the same in the tension and the deflection curves. */
static const char *tower_color(int j) { return j < 0 ? "#666666" : plot_color(j); }

void plot_add_tension_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data,
                             const plot_cables *rc, int only_role)
{
    if (rc->n <= PLOT_MAX_SINGLE && rc->n_towers <= PLOT_MAX_SINGLE_TOWERS) {
        /* one curve per cable: the colour says the tower, the line style the role */
        for (int i = 0; i < rc->n; ++i) {
            if (only_role >= 0 && rc->role[i] != only_role) continue;
            char col[48];
            snprintf(col, sizeof col, "cable%d_tension", i + 1);
            int anchored = rc->tower[i] >= 0 && rc->tower[i] < PLOT_MAX_SINGLE_TOWERS;
            plot_curve *c = plot_add_curve(fig, p, csv, data, "t", col, 1.0, rc->names[i],
                                           anchored ? tower_color(rc->tower[i]) : plot_color(4 + i));
            if (!c) continue;
            c->literal = 1;
            c->dash = rc->role[i] == CDPR_ROLE_LOWER ? 2 : rc->role[i] == CDPR_ROLE_OTHER ? 4 : 1;
            c->width = rc->role[i] == CDPR_ROLE_LOWER ? 1.8 : 1.5;
        }
        return;
    }
    /* many cables: a band per role and its two extreme cables */
    int *cols = malloc(sizeof *cols * (size_t)(rc->n + 1));
    const char **names = malloc(sizeof *names * (size_t)(rc->n + 1));
    for (int role = 0; cols && names && role < 3; ++role) {
        if (only_role >= 0 && role != only_role) continue;
        int n = 0;
        for (int i = 0; i < rc->n; ++i) {
            char col[48];
            snprintf(col, sizeof col, "cable%d_tension", i + 1);
            int k = plot_csv_find(csv, col);
            if (rc->role[i] != role || k < 0) continue;
            cols[n] = k;
            names[n++] = rc->names[i];
        }
        char what[48];
        snprintf(what, sizeof what, "%s cables", role_word(role));
        if (n > 0) add_band_with_extremes(fig, p, csv, data, cols, n, 1.0, what, names, role_color(role));
    }
    free(cols);
    free((void *)names);
}

void plot_add_deflection_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data)
{
    int n = 0;
    for (int k = 0; k < csv->n_cols; ++k) n += numbered(csv->names[k], "tower", "_deflection") > 0;
    if (n <= PLOT_MAX_SINGLE_TOWERS) {
        for (int j = 1; j <= n; ++j) {
            char col[48], title[48];
            snprintf(col, sizeof col, "tower%d_deflection", j);
            snprintf(title, sizeof title, "tower%d", j);
            plot_add_curve(fig, p, csv, data, "t", col, 1e3, title, tower_color(j - 1));
        }
        return;
    }
    int *cols = malloc(sizeof *cols * (size_t)n);
    const char **names = malloc(sizeof *names * (size_t)n);
    char(*buf)[24] = malloc(sizeof *buf * (size_t)n);
    int m = 0;
    for (int k = 0; cols && names && buf && k < csv->n_cols; ++k) {
        int j = numbered(csv->names[k], "tower", "_deflection");
        if (j <= 0) continue;
        snprintf(buf[m], sizeof buf[0], "tower%d", j);
        names[m] = buf[m];
        cols[m++] = k;
    }
    if (m > 0) add_band_with_extremes(fig, p, csv, data, cols, m, 1e3, "towers", names, "#606060");
    free(cols);
    free((void *)names);
    free(buf);
}

void plot_add_estimate_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data)
{
    /* the estimate first and thin (it may be noisy), the true error over it */
    plot_curve *c = plot_add_curve(fig, p, csv, data, "t", "ez_est", 1e3, "estimate Δh (eq. 15)", plot_color(1));
    if (c) c->width = 1.0;
    c = plot_add_curve(fig, p, csv, data, "t", "ez", 1e3, "true e_z", plot_color(0));
    if (c) c->width = 2.0;
}

int plot_has_damper(const plot_csv *csv)
{
    return plot_csv_has(csv, "damper_angle") || plot_csv_has(csv, "damper_torque");
}

/* The larger signal first, the smaller over it: with noisy signals the last curve hides the others. */
void plot_add_yaw_angle_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data)
{
    if (plot_csv_has(csv, "damper_angle"))
        plot_add_curve(fig, p, csv, data, "t", "damper_angle", RAD2DEG, "damper φ_d", plot_color(1));
    if (plot_csv_has(csv, "yaw")) plot_add_curve(fig, p, csv, data, "t", "yaw", RAD2DEG, "platform φ (yaw)", plot_color(0));
}

void plot_add_yaw_moment_curves(plot_figure *fig, plot_panel *p, const plot_csv *csv, const char *data)
{
    if (plot_csv_has(csv, "yaw_torque"))
        plot_add_curve(fig, p, csv, data, "t", "yaw_torque", 1.0, "M (on the platform)", "#999999");
    if (plot_csv_has(csv, "damper_torque"))
        plot_add_curve(fig, p, csv, data, "t", "damper_torque", 1.0, "M_d (of the damper)", plot_color(1));
    if (plot_csv_has(csv, "yaw_torque_filtered"))
        plot_add_curve(fig, p, csv, data, "t", "yaw_torque_filtered", 1.0, "M_f (M filtered)", plot_color(0));
}

/* ==== the standard figures of one run ==== */

enum { STD_POSITION, STD_ORIENTATION, STD_TENSIONS, STD_DEFLECTIONS, STD_ESTIMATE, STD_YAW, STD_N };

/* Describes standard figure k in fig; returns NULL, or why the figure does not apply to this run. */
static const char *build_standard(int k, plot_figure *fig, const plot_csv *csv, const char *data, const plot_cables *rc)
{
    const char *why = NULL;
    int damper = plot_has_damper(csv);
    switch (k) {
    case STD_POSITION:
    case STD_ORIENTATION:
        /* a panel per component: overplotted, a noisy component hid the others, and their scales
         * differ tenfold or more (e_z against e_x, e_y; yaw against roll, pitch) */
        plot_figure_init(fig, k == STD_POSITION ? "position_errors" : "orientation_errors",
                         k == STD_POSITION ? "Position errors of the platform (actual − target)"
                                           : "Orientation errors of the platform (Tait–Bryan z-y′-x″ angles)");
        for (int j = 0; j < 3; ++j) {
            const plot_component *c = plot_error_component(3 * (k == STD_ORIENTATION) + j);
            char ylabel[64];
            snprintf(ylabel, sizeof ylabel, "%s (%s)", c->label, c->unit);
            plot_panel *p = plot_add_panel(fig, "", ylabel);
            plot_add_error_curves(fig, p, csv, data, 3 * (k == STD_ORIENTATION) + j, 1);
            if (p) p->key = 0;
        }
        break;
    case STD_TENSIONS:
        /* a panel per role (upper, lower, other), the same colours (towers) in each */
        plot_figure_init(fig, "tensions",
                         rc->n <= PLOT_MAX_SINGLE && rc->n_towers <= PLOT_MAX_SINGLE_TOWERS
                             ? "Cable tensions (colour: tower)"
                             : "Cable tensions by role: the range of the cables and the two extreme ones");
        for (int role = CDPR_ROLE_UPPER, j = 0; j < 3; ++j, role = (role + 1) % 3) {
            int any = 0;
            for (int i = 0; i < rc->n; ++i) any |= rc->role[i] == role;
            if (!any) continue;
            char title[48];
            snprintf(title, sizeof title, "%s cables", role_word(role));
            plot_add_tension_curves(fig, plot_add_panel(fig, title, "tension (N)"), csv, data, rc, role);
        }
        break;
    case STD_DEFLECTIONS:
        plot_figure_init(fig, "deflections", "Tower deflections (horizontal, at the free end)");
        plot_add_deflection_curves(fig, plot_add_panel(fig, "", "deflection (mm)"), csv, data);
        break;
    case STD_ESTIMATE:
        plot_figure_init(fig, "ez_estimate", "Vertical position error: estimated from the lower cables vs true");
        plot_add_estimate_curves(fig, plot_add_panel(fig, "", "vertical error (mm)"), csv, data);
        if (!plot_csv_has(csv, "ez_est")) why = "no estimate in this run (column ez_est missing or all zero)";
        break;
    default:
        plot_figure_init(fig, "yaw_damper",
                         damper ? "Rotation about the vertical axis: platform and damper"
                                : "Rotation about the vertical axis: the platform's yaw and the moment on it (no damper)");
        plot_add_yaw_angle_curves(fig, plot_add_panel(fig, "angles", "angle (°)"), csv, data);
        plot_add_yaw_moment_curves(fig, plot_add_panel(fig, "moments about the vertical axis", "moment (N·m)"), csv, data);
        plot_drop_empty_panels(fig);
        if (!damper && !plot_csv_has(csv, "yaw_torque"))
            why = "no damper or yaw-moment data in this run (columns missing or all zero)";
        break;
    }
    plot_drop_empty_panels(fig);
    if (!why && fig->n_panels == 0) why = "none of its columns are in the time series";
    if (!why && k != STD_YAW) plot_split_transient(fig);
    return why;
}

static void skip(plot_run_report *rep, const char *dir, const char *name, const char *why)
{
    plot_remove_figure_files(dir, name);
    if (rep->skipped < PLOT_STD_MAX)
        snprintf(rep->skip_notes[rep->skipped], sizeof rep->skip_notes[0], "%.31s: %.120s", name, why);
    rep->skipped++;
}

static void fail_figure(plot_run_report *rep, const char *name, const char *why)
{
    if (rep->failed < PLOT_STD_MAX)
        snprintf(rep->fail_notes[rep->failed], sizeof rep->fail_notes[0], "%.31s: %.400s", name, why);
    if (rep->failed == 0) snprintf(rep->message, sizeof rep->message, "%.31s: %.360s", name, why);
    rep->failed++;
    if (rep->status == PLOT_RUN_OK) rep->status = PLOT_RUN_FAILED;
}

static int make_dir(const char *d)
{
    return mkdir(d, 0777) == 0 || errno == EEXIST ? 0 : -1;
}

/* Finds the run's time series: timeseries.csv, or the partial one of a failed run. */
static int locate_series(const char *run_dir, char *path, size_t n, char *rel, size_t rel_n)
{
    snprintf(path, n, "%s/timeseries.csv", run_dir);
    snprintf(rel, rel_n, "../timeseries.csv");
    if (access(path, F_OK) == 0) return 0;
    snprintf(path, n, "%s/timeseries.csv.partial", run_dir);
    snprintf(rel, rel_n, "../timeseries.csv.partial");
    return access(path, F_OK) == 0 ? 0 : -1;
}

int plot_run_figures(const char *run_dir, int formats, plot_run_report *rep)
{
    memset(rep, 0, sizeof *rep);
    char csv_path[4096], data[64], err[600];
    if (locate_series(run_dir, csv_path, sizeof csv_path, data, sizeof data) != 0) {
        snprintf(rep->message, sizeof rep->message, "%.300s: no timeseries.csv (is it the output directory of `cdpr run`?)",
                 run_dir);
        rep->status = PLOT_RUN_FAILED;
        rep->bad_input = 1;
        return -1;
    }
    plot_csv csv;
    if (plot_csv_scan(csv_path, &csv, err, sizeof err) != 0) {
        snprintf(rep->message, sizeof rep->message, "%.390s", err);
        rep->status = PLOT_RUN_FAILED;
        rep->bad_input = 1;
        return -1;
    }
    int rc = plot_run_figures_scanned(run_dir, &csv, data + 3, formats, rep);
    rep->partial = strstr(data, ".partial") != NULL;
    plot_csv_free(&csv);
    return rc;
}

int plot_run_prepare(const char *run_dir, const plot_csv *csv, const char *csv_name, int formats, plot_run_report *rep,
                     plot_batch *batch)
{
    char plots[4096], data[160], src[4096];
    memset(rep, 0, sizeof *rep);
    batch->n = 0;
    rep->every = plot_every(csv);
    rep->rows = csv->rows;
    snprintf(data, sizeof data, "../%.150s", csv_name);
    if (plot_csv_find(csv, "t") < 0) {
        snprintf(rep->message, sizeof rep->message, "%.250s/%.100s: no column 't' (not a cdpr time series)", run_dir, csv_name);
        rep->status = PLOT_RUN_FAILED;
        rep->bad_input = 1;
        return -1;
    }
    snprintf(plots, sizeof plots, "%s/plots", run_dir);
    if (make_dir(plots) != 0) {
        snprintf(rep->message, sizeof rep->message, "%.280s: cannot create the directory: %.80s", plots, strerror(errno));
        rep->status = PLOT_RUN_FAILED;
        return -1;
    }
    /* the rows drawn, in a file of their own: gnuplot reads 1/every of the time series */
    snprintf(src, sizeof src, "%.3900s/%.150s", run_dir, csv_name);
    int thinned = plot_every(csv) > 1 && plot_csv_write_kept(csv, src, plots, PLOT_KEPT_NAME) == 0;
    plot_cables rc;
    plot_figure *fig = malloc(sizeof *fig);
    if (!fig || plot_read_cables(run_dir, csv, &rc) != 0) {
        free(fig);
        snprintf(rep->message, sizeof rep->message, "out of memory");
        rep->status = PLOT_RUN_FAILED;
        return -1;
    }
    for (int k = 0; k < STD_N; ++k) {
        const char *why = build_standard(k, fig, csv, data, &rc);
        if (thinned) plot_figure_read_thinned(fig, data, PLOT_KEPT_NAME, plot_every(csv));
        if (why) {
            skip(rep, plots, fig->name, why);
        } else {
            plot_remove_figure_files(plots, fig->name);
            if (fig->overflow) fail_figure(rep, fig->name, "more panels or curves than a figure holds");
            else if (plot_write_figure_script(plots, fig, formats, "cdpr plot") != 0)
                fail_figure(rep, fig->name, "cannot write the script");
            else
                plot_batch_add(batch, plots, fig->name, formats);
        }
        plot_figure_free(fig);
    }
    plot_cables_free(&rc);
    free(fig);
    return 0;
}

int plot_run_collect(plot_run_report *rep, const plot_batch *batch)
{
    for (int j = 0; j < batch->n; ++j) {
        if (batch->job[j].status == PLOT_RUN_OK) {
            if (rep->made < PLOT_STD_MAX)
                snprintf(rep->made_names[rep->made], sizeof rep->made_names[0], "%s", batch->job[j].name);
            rep->made++;
        } else {
            if (batch->job[j].status == PLOT_RUN_NO_GNUPLOT) rep->status = PLOT_RUN_NO_GNUPLOT;
            fail_figure(rep, batch->job[j].name, batch->job[j].msg);
        }
    }
    return rep->failed ? -1 : 0;
}

int plot_run_figures_scanned(const char *run_dir, const plot_csv *csv, const char *csv_name, int formats,
                             plot_run_report *rep)
{
    plot_batch *batch = malloc(sizeof *batch);
    if (!batch) {
        memset(rep, 0, sizeof *rep);
        snprintf(rep->message, sizeof rep->message, "out of memory");
        rep->status = PLOT_RUN_FAILED;
        return -1;
    }
    int rc = plot_run_prepare(run_dir, csv, csv_name, formats, rep, batch);
    if (rc == 0) {
        plot_batch_run(batch, 2);
        rc = plot_run_collect(rep, batch);
    }
    free(batch);
    return rc;
}

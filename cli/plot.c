/* plot.c — gnuplot scripts beside the data, gnuplot run without a shell, the standard run figures. */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"

extern char **environ;

/* ---- the time-series CSV ---- */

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
    csv->nonzero = calloc((size_t)n, 1);
    if (!csv->names || !csv->first || !csv->nonzero) return -1;
    csv->n_cols = n;
    const char *p = line;
    for (int k = 0; k < n; ++k) {
        size_t w = strcspn(p, ",");
        if (!(csv->names[k] = dup_range(p, w))) return -1;
        csv->first[k] = (double)NAN;
        p += w + (p[w] == ',');
    }
    return 0;
}

/* Parses one data row; returns the number of fields read. */
static int scan_row(const char *line, plot_csv *csv)
{
    const char *p = line;
    int k = 0;
    for (; k < csv->n_cols && *p && *p != '\n' && *p != '\r'; ++k) {
        char *end;
        double v = strtod(p, &end);
        if (end == p) v = (double)NAN;
        if (csv->rows == 0) csv->first[k] = v;
        if (v != 0.0) csv->nonzero[k] = 1;
        if (k == 0) {
            if (csv->rows == 0) csv->t_first = v;
            csv->t_last = v;
        }
        p = end + strcspn(end, ",\r\n");
        if (*p == ',') ++p;
    }
    return k;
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
    int rc = 0;
    if (getline(&line, &cap, f) < 0 || scan_header(line, csv) != 0) {
        snprintf(err, err_size, "%s: no header line (empty file?)", path);
        rc = -1;
    }
    while (rc == 0 && getline(&line, &cap, f) >= 0) {
        if (line[0] == '\n' || line[0] == 0) continue;
        if (scan_row(line, csv) != csv->n_cols) {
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
    free(csv->nonzero);
    memset(csv, 0, sizeof *csv);
}

long plot_every(const plot_csv *csv)
{
    long n = (csv->rows + PLOT_TARGET_POINTS - 1) / PLOT_TARGET_POINTS;
    return n < 1 ? 1 : n;
}

/* ---- figure descriptions ---- */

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

plot_panel *plot_add_panel(plot_figure *fig, const char *title, const char *ylabel)
{
    if (fig->n_panels >= PLOT_MAX_PANELS) return NULL;
    plot_panel *p = &fig->panels[fig->n_panels++];
    memset(p, 0, sizeof *p);
    snprintf(p->title, sizeof p->title, "%s", title ? title : "");
    snprintf(p->ylabel, sizeof p->ylabel, "%s", ylabel ? ylabel : "");
    return p;
}

plot_curve *plot_add_curve(plot_panel *p, const char *data, const char *x, const char *y, double scale,
                           const char *title, const char *color, long every)
{
    if (p->n_curves >= PLOT_MAX_CURVES) return NULL;
    plot_curve *c = &p->curves[p->n_curves++];
    memset(c, 0, sizeof *c);
    snprintf(c->data, sizeof c->data, "%s", data);
    snprintf(c->x, sizeof c->x, "%s", x);
    snprintf(c->y, sizeof c->y, "%s", y);
    c->scale = scale;
    snprintf(c->title, sizeof c->title, "%s", title);
    snprintf(c->color, sizeof c->color, "%s", color ? color : plot_color(p->n_curves - 1));
    c->width = 1.5;
    c->dash = 1;
    c->every = every < 1 ? 1 : every;
    return c;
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
    return k;
}

/* ---- scripts ---- */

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

static int figure_height(int n_panels)
{
    return n_panels <= 1 ? PLOT_HEIGHT_1 : n_panels == 2 ? PLOT_HEIGHT_2 : PLOT_HEIGHT_3;
}

/* The data of a figure: each data file is read once, every n-th row, into a datablock whose
 * columns are the x column and each curve's y expression (gnuplot re-reads a file for every curve
 * otherwise, which made drawing slower than simulating). */
typedef struct table_plan {
    int n_tables;
    const char *data[PLOT_MAX_PANELS * PLOT_MAX_CURVES]; /* file of table k */
    long every[PLOT_MAX_PANELS * PLOT_MAX_CURVES];
    int n_cols[PLOT_MAX_PANELS * PLOT_MAX_CURVES];       /* columns of table k, x included */
    int table[PLOT_MAX_PANELS][PLOT_MAX_CURVES];         /* curve -> table */
    int col[PLOT_MAX_PANELS][PLOT_MAX_CURVES];           /* curve -> its column in the table (1-based) */
} table_plan;

static void plan_tables(const plot_figure *fig, table_plan *tp)
{
    memset(tp, 0, sizeof *tp);
    for (int i = 0; i < fig->n_panels; ++i)
        for (int k = 0; k < fig->panels[i].n_curves; ++k) {
            const plot_curve *c = &fig->panels[i].curves[k];
            int t = 0;
            while (t < tp->n_tables && (strcmp(tp->data[t], c->data) || tp->every[t] != c->every)) ++t;
            if (t == tp->n_tables) {
                tp->data[t] = c->data;
                tp->every[t] = c->every;
                tp->n_cols[t] = 1;
                tp->n_tables++;
            }
            tp->table[i][k] = t;
            tp->col[i][k] = ++tp->n_cols[t];
        }
}

static void write_tables(FILE *f, const plot_figure *fig, const table_plan *tp)
{
    fputs("# the data: each CSV is read once, columns by name, into a datablock ($d1, ...)\n"
          "set datafile separator ','\n",
          f);
    for (int t = 0; t < tp->n_tables; ++t) {
        const char *x = NULL;
        fprintf(f, "# $d%d <- %s, 1 row in %ld; its columns:", t + 1, tp->data[t], tp->every[t]);
        for (int i = 0; i < fig->n_panels; ++i)
            for (int k = 0; k < fig->panels[i].n_curves; ++k) {
                const plot_curve *c = &fig->panels[i].curves[k];
                if (tp->table[i][k] != t) continue;
                if (!x) fprintf(f, "\n#   1: %s", x = c->x);
                fprintf(f, "\n#   %d: %s%s%s, times %.6g", tp->col[i][k], c->y, c->minus[0] ? " - " : "", c->minus, c->scale);
            }
        fprintf(f, "\nset table $d%d\nplot ", t + 1);
        plot_quote(f, tp->data[t]);
        fprintf(f, " every %ld using (column(\"%s\"))", tp->every[t], x);
        for (int i = 0; i < fig->n_panels; ++i)
            for (int k = 0; k < fig->panels[i].n_curves; ++k) {
                const plot_curve *c = &fig->panels[i].curves[k];
                if (tp->table[i][k] != t) continue;
                if (c->minus[0])
                    fprintf(f, ":((column(\"%s\")-column(\"%s\"))*%.17g)", c->y, c->minus, c->scale);
                else
                    fprintf(f, ":(column(\"%s\")*%.17g)", c->y, c->scale);
            }
        fputs(" with table\nunset table\n", f);
    }
    fputs("set datafile separator whitespace\n\n", f);
}

static void write_curve(FILE *f, const plot_curve *c, int table, int col, int first)
{
    fprintf(f, "%s$d%d using 1:%d with lines lw %.3g lc rgb '%s' dt %d title ", first ? "  plot " : ", \\\n       ",
            table + 1, col, c->width, c->color, c->dash);
    plot_quote(f, c->title);
    if (c->literal) fputs(" noenhanced", f);
}

typedef struct figure_ctx {
    const plot_figure *fig;
    int formats;
    const char *generator;
} figure_ctx;

static int write_figure(FILE *f, const void *vctx)
{
    const figure_ctx *ctx = vctx;
    const plot_figure *fig = ctx->fig;
    int H = figure_height(fig->n_panels);
    int titled = 0;
    for (int i = 0; i < fig->n_panels; ++i) titled |= fig->panels[i].title[0] != 0;
    /* pixels: bottom for the x label and the note, top for the title (and a panel title), between
     * panels for the x tic labels (and the next panel's title) */
    double bottom = 70.0 / H, top = 1.0 - (titled ? 62.0 : 42.0) / H, spacing = (titled ? 74.0 : 50.0) / H;
    table_plan *tp = malloc(sizeof *tp);
    if (!tp) return -1;
    plan_tables(fig, tp);
    fprintf(f, "# %s\n", fig->title);
    plot_script_head(f, fig->name, ctx->generator, ctx->formats);
    write_tables(f, fig, tp);
    plot_script_loop(f, fig->name, PLOT_WIDTH, H);
    fprintf(f, "  set multiplot layout %d,1 margins 0.09,0.79,%.3f,%.3f spacing 0.0,%.3f title ", fig->n_panels, bottom,
            top, spacing);
    plot_quote(f, fig->title);
    fputs(" font ',12'\n"
          "  set grid\n"
          "  set autoscale xfix\n"
          "  set key outside right top vertical spacing 1.1 samplen 2.5\n", /* set for each format: a panel may unset it */
          f);
    for (int i = 0; i < fig->n_panels; ++i) {
        const plot_panel *p = &fig->panels[i];
        int last = i == fig->n_panels - 1;
        fputs("  set title ", f);
        plot_quote(f, p->title);
        fputs("\n  set ylabel ", f);
        plot_quote(f, p->ylabel);
        fputs("\n  set xlabel ", f);
        plot_quote(f, last ? fig->xlabel : "");
        fputc('\n', f);
        if (last && fig->note[0]) {
            fputs("  set label 99 ", f);
            plot_quote(f, fig->note);
            fputs(" at screen 0.01,0.015 left font ',8' textcolor rgb '#555555' noenhanced\n", f);
        }
        if (fig->key_first_only && i == 1) fputs("  unset key\n", f);
        for (int k = 0; k < p->n_curves; ++k) write_curve(f, &p->curves[k], tp->table[i][k], tp->col[i][k], k == 0);
        fputc('\n', f);
        if (last && fig->note[0]) fputs("  unset label 99\n", f);
    }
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

/* ---- running gnuplot ---- */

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

/* Spawns gnuplot on the script with its output in log; returns its wait status, or -1 with errno. */
static int spawn_and_wait(const char *script, const char *log, int *spawn_errno)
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
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            *spawn_errno = errno;
            return -1;
        }
    }
    return status;
}

plot_run_status plot_run_gnuplot(const char *dir, const char *name, int formats, char *msg, size_t msg_size)
{
    char script[4096], log[4096], prefix[128];
    snprintf(script, sizeof script, "%s/%s.gp", dir, name);
    snprintf(log, sizeof log, "%s/.%s.log", dir, name);
    snprintf(prefix, sizeof prefix, "gnuplot (%s.gp): ", name);
    int err = 0;
    int status = spawn_and_wait(script, log, &err);
    if (status < 0) {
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
            snprintf(msg, msg_size, "gnuplot %s.gp was killed by signal %d", name, WTERMSIG(status));
        else
            snprintf(msg, msg_size, "gnuplot %s/%s.gp failed (exit status %d)", dir, name, WEXITSTATUS(status));
        return PLOT_RUN_FAILED;
    }
    static const struct { int bit; const char *ext; } out[] = {{PLOT_PNG, "png"}, {PLOT_SVG, "svg"}};
    for (size_t k = 0; k < 2; ++k) {
        if (!(formats & out[k].bit)) continue;
        char img[4096];
        snprintf(img, sizeof img, "%s/%s.%s", dir, name, out[k].ext);
        if (!file_nonempty(img)) {
            snprintf(msg, msg_size, "gnuplot %s.gp ran but wrote no %s", name, img);
            return PLOT_RUN_FAILED;
        }
    }
    msg[0] = 0;
    return PLOT_RUN_OK;
}

/* ---- curve sets ---- */

#define RAD2DEG (180.0 / 3.14159265358979323846)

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

void plot_read_cables(const char *run_dir, const plot_csv *csv, plot_cables *rc)
{
    memset(rc, 0, sizeof *rc);
    for (int k = 0; k < csv->n_cols && rc->n < 64; ++k) {
        const char *nm = csv->names[k];
        size_t len = strlen(nm);
        if (!strncmp(nm, "cable", 5) && len > 8 && !strcmp(nm + len - 8, "_tension")) {
            snprintf(rc->names[rc->n], sizeof rc->names[0], "%.*s", (int)(len - 8), nm);
            rc->role[rc->n++] = CDPR_ROLE_OTHER;
        }
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/resolved.yaml", run_dir);
    if (access(path, R_OK) != 0) return;
    cdpr_scenario sc;
    if (cdpr_scenario_load_file(path, NULL, 0, &sc, silent_diag, NULL) != CDPR_OK) return;
    if (sc.robot.n_cables == rc->n) {
        for (int i = 0; i < rc->n; ++i) {
            const char *nm = cdpr_scenario_cable_name(&sc, i);
            if (nm) snprintf(rc->names[i], sizeof rc->names[0], "%.28s (cable%d)", nm, (i + 1) % 100000);
            rc->role[i] = (int)sc.robot.cables[i].role;
        }
    }
    cdpr_scenario_free(&sc);
}

/* Colour of cable i: blues for upper cables, reds for lower ones, greens otherwise. */
static const char *cable_color(const plot_cables *rc, int i)
{
    static const char *const upper[] = {"#08306B", "#2171B5", "#4292C6", "#6BAED6"};
    static const char *const lower[] = {"#7F2704", "#D94801", "#F16913", "#FD8D3C"};
    static const char *const other[] = {"#00441B", "#238B45", "#41AB5D", "#74C476"};
    int k = 0;
    for (int j = 0; j < i; ++j) k += rc->role[j] == rc->role[i];
    const char *const *pal = rc->role[i] == CDPR_ROLE_UPPER ? upper : rc->role[i] == CDPR_ROLE_LOWER ? lower : other;
    return pal[k % 4];
}

void plot_note_thinning(plot_figure *fig, const plot_csv *csv)
{
    long every = plot_every(csv);
    if (every > 1)
        snprintf(fig->note, sizeof fig->note, "1 row in %ld of %ld drawn (edit 'every %ld' in %s.gp to draw them all)", every,
                 csv->rows, every, fig->name);
}

static plot_curve *add_series(plot_panel *p, const plot_csv *csv, const char *data, const char *col, double scale,
                              const char *title, const char *color)
{
    if (plot_csv_find(csv, col) < 0) return NULL;
    return plot_add_curve(p, data, "t", col, scale, title, color, plot_every(csv));
}

void plot_add_error_curves(plot_panel *p, const plot_csv *csv, const char *data, int first)
{
    for (int k = 0; k < 3; ++k) {
        const plot_component *c = plot_error_component(first + k);
        add_series(p, csv, data, c->column, c->scale, c->label, plot_color(k));
    }
}

void plot_add_tension_curves(plot_panel *p, const plot_csv *csv, const char *data, const plot_cables *rc)
{
    for (int i = 0; i < rc->n; ++i) {
        char col[48];
        snprintf(col, sizeof col, "cable%d_tension", i + 1);
        plot_curve *c = add_series(p, csv, data, col, 1.0, rc->names[i], cable_color(rc, i));
        if (c) {
            c->literal = 1;
            c->dash = rc->role[i] == CDPR_ROLE_LOWER ? 2 : 1;
        }
    }
}

void plot_add_deflection_curves(plot_panel *p, const plot_csv *csv, const char *data)
{
    for (int j = 1; j < 1000; ++j) {
        char col[48], title[48];
        snprintf(col, sizeof col, "tower%d_deflection", j);
        if (plot_csv_find(csv, col) < 0) break;
        snprintf(title, sizeof title, "tower%d", j);
        add_series(p, csv, data, col, 1e3, title, plot_color(j - 1));
    }
}

void plot_add_estimate_curves(plot_panel *p, const plot_csv *csv, const char *data)
{
    /* the estimate first and thin (it may be noisy), the true error over it */
    plot_curve *c = add_series(p, csv, data, "ez_est", 1e3, "estimate Δh (eq. 15)", plot_color(1));
    if (c) c->width = 1.0;
    c = add_series(p, csv, data, "ez", 1e3, "true e_z", plot_color(0));
    if (c) c->width = 2.0;
}

/* The larger signal first, the smaller over it: with noisy signals the last curve hides the others. */
void plot_add_yaw_angle_curves(plot_panel *p, const plot_csv *csv, const char *data)
{
    if (plot_csv_has(csv, "damper_angle")) add_series(p, csv, data, "damper_angle", RAD2DEG, "damper φ_d", plot_color(1));
    if (plot_csv_has(csv, "yaw")) add_series(p, csv, data, "yaw", RAD2DEG, "platform φ (yaw)", plot_color(0));
}

void plot_add_yaw_moment_curves(plot_panel *p, const plot_csv *csv, const char *data)
{
    if (plot_csv_has(csv, "yaw_torque")) add_series(p, csv, data, "yaw_torque", 1.0, "M (on the platform)", "#999999");
    if (plot_csv_has(csv, "damper_torque")) add_series(p, csv, data, "damper_torque", 1.0, "M_d (of the damper)", plot_color(1));
    if (plot_csv_has(csv, "yaw_torque_filtered"))
        add_series(p, csv, data, "yaw_torque_filtered", 1.0, "M_f (M filtered)", plot_color(0));
}

/* ---- the standard figures of one run ---- */

enum { STD_POSITION, STD_ORIENTATION, STD_TENSIONS, STD_DEFLECTIONS, STD_ESTIMATE, STD_YAW, STD_N };

/* Describes standard figure k in fig; returns NULL, or why the figure does not apply to this run. */
static const char *build_standard(int k, plot_figure *fig, const plot_csv *csv, const char *data, const plot_cables *rc)
{
    const char *why = NULL;
    switch (k) {
    case STD_POSITION:
        plot_figure_init(fig, "position_errors", "Position errors of the platform (actual − target)");
        plot_add_error_curves(plot_add_panel(fig, "", "error (mm)"), csv, data, 0);
        break;
    case STD_ORIENTATION:
        plot_figure_init(fig, "orientation_errors", "Orientation errors of the platform (Tait–Bryan z-y′-x″ angles)");
        plot_add_error_curves(plot_add_panel(fig, "", "error (°)"), csv, data, 3);
        break;
    case STD_TENSIONS:
        plot_figure_init(fig, "tensions", "Cable tensions (upper cables solid, lower dashed)");
        plot_add_tension_curves(plot_add_panel(fig, "", "tension (N)"), csv, data, rc);
        break;
    case STD_DEFLECTIONS:
        plot_figure_init(fig, "deflections", "Tower deflections (horizontal, at the free end)");
        plot_add_deflection_curves(plot_add_panel(fig, "", "deflection (mm)"), csv, data);
        break;
    case STD_ESTIMATE:
        plot_figure_init(fig, "ez_estimate", "Vertical position error: estimated from the lower cables vs true");
        plot_add_estimate_curves(plot_add_panel(fig, "", "vertical error (mm)"), csv, data);
        if (!plot_csv_has(csv, "ez_est")) why = "no estimate in this run (column ez_est missing or all zero)";
        break;
    default:
        plot_figure_init(fig, "yaw_damper", "Rotation about the vertical axis: platform and damper");
        plot_add_yaw_angle_curves(plot_add_panel(fig, "angles", "angle (°)"), csv, data);
        plot_add_yaw_moment_curves(plot_add_panel(fig, "moments about the vertical axis", "moment (N·m)"), csv, data);
        plot_drop_empty_panels(fig);
        if (!plot_csv_has(csv, "damper_angle") && !plot_csv_has(csv, "yaw_torque") && !plot_csv_has(csv, "damper_torque"))
            why = "no damper or yaw-moment data in this run (columns missing or all zero)";
        break;
    }
    if (!why && fig->n_panels > 0 && fig->panels[0].n_curves == 0) why = "none of its columns are in the time series";
    plot_note_thinning(fig, csv);
    return why;
}

static int draw(const char *dir, plot_figure *fig, int formats, plot_run_report *rep)
{
    plot_remove_figure_files(dir, fig->name);
    if (plot_write_figure_script(dir, fig, formats, "cdpr plot") != 0) {
        snprintf(rep->message, sizeof rep->message, "%.300s/%.31s.gp: cannot write the script", dir, fig->name);
        rep->status = PLOT_RUN_FAILED;
        return -1;
    }
    rep->status = plot_run_gnuplot(dir, fig->name, formats, rep->message, sizeof rep->message);
    if (rep->status != PLOT_RUN_OK) return -1;
    if (rep->made < 8) snprintf(rep->made_names[rep->made], sizeof rep->made_names[0], "%s", fig->name);
    rep->made++;
    return 0;
}

static void skip(plot_run_report *rep, const char *dir, const char *name, const char *why)
{
    plot_remove_figure_files(dir, name);
    if (rep->skipped < 8) snprintf(rep->skip_notes[rep->skipped], sizeof rep->skip_notes[0], "%.31s: %.120s", name, why);
    rep->skipped++;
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

int plot_run_figures_scanned(const char *run_dir, const plot_csv *csv, const char *csv_name, int formats,
                             plot_run_report *rep)
{
    char plots[4096], data[160];
    memset(rep, 0, sizeof *rep);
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
    plot_cables rc;
    plot_read_cables(run_dir, csv, &rc);
    plot_figure *fig = malloc(sizeof *fig);
    int rcode = fig ? 0 : -1;
    for (int k = 0; fig && k < STD_N && rcode == 0; ++k) {
        const char *why = build_standard(k, fig, csv, data, &rc);
        if (why) skip(rep, plots, fig->name, why);
        else rcode = draw(plots, fig, formats, rep);
    }
    if (!fig) {
        snprintf(rep->message, sizeof rep->message, "out of memory");
        rep->status = PLOT_RUN_FAILED;
    }
    free(fig);
    return rcode;
}

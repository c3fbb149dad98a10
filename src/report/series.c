/* series.c — the time series of a run as a file: column groups, CSV or NumPy .npy, decimation.
 *
 * Rows go through one buffer of the writer's own (a few hundred kB) that is handed to fwrite whole, so
 * a row costs its formatting and a copy. The .npy file (NumPy's format, version 1.0, or 2.0 when the
 * header is longer than 65535 bytes) holds one record per row: a float64 field per column, in the
 * machine's byte order, named by the column. Its header states the row count, which is known only at
 * the end: the header is written first with room for any count and rewritten by cdpr_series_close,
 * so even the file of a failed run reads back with the rows it got. */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/report.h"
#include "report/fmt.h"

/* ---- column groups ---- */

static const char *const group_names[CDPR_COLUMNS_N_GROUPS] = {"pose",      "errors", "cables", "towers",
                                                               "estimator", "wind",   "damper", "measurements"};

static int starts_with(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

static int one_of(const char *s, const char *const *list)
{
    for (; *list; ++list)
        if (strcmp(s, *list) == 0) return 1;
    return 0;
}

unsigned cdpr_column_group(const char *name)
{
    static const char *const pose[] = {"x", "y", "z", "roll", "pitch", "yaw", NULL};
    static const char *const errors[] = {"ex", "ey", "ez", "eroll", "epitch", "eyaw", NULL};
    if (starts_with(name, "meas_")) return CDPR_COLUMNS_MEASUREMENTS;
    if (one_of(name, pose) || ends_with(name, "_ref")) return CDPR_COLUMNS_POSE;
    if (one_of(name, errors)) return CDPR_COLUMNS_ERRORS;
    if (starts_with(name, "cable")) return CDPR_COLUMNS_CABLES;
    if (starts_with(name, "tower")) return CDPR_COLUMNS_TOWERS;
    if (strcmp(name, "ez_est") == 0 || starts_with(name, "dzb")) return CDPR_COLUMNS_ESTIMATOR;
    if (starts_with(name, "wind_")) return CDPR_COLUMNS_WIND;
    if (starts_with(name, "damper_") || starts_with(name, "yaw_torque")) return CDPR_COLUMNS_DAMPER;
    return 0;
}

const char *cdpr_column_group_name(int k) { return k >= 0 && k < CDPR_COLUMNS_N_GROUPS ? group_names[k] : NULL; }

int cdpr_column_group_from_name(const char *name, unsigned *bit)
{
    if (strcmp(name, "all") == 0) {
        *bit = CDPR_COLUMNS_ALL;
        return 0;
    }
    for (int k = 0; k < CDPR_COLUMNS_N_GROUPS; ++k)
        if (strcmp(name, group_names[k]) == 0) {
            *bit = 1u << k;
            return 0;
        }
    return -1;
}

int cdpr_columns_select(int n, const char *const *names, unsigned mask, int *index)
{
    int m = 0;
    for (int i = 0; i < n; ++i)
        if (mask == CDPR_COLUMNS_ALL || strcmp(names[i], "t") == 0 || (cdpr_column_group(names[i]) & mask))
            index[m++] = i;
    return m;
}

/* ---- formats ---- */

static const char *const format_names[] = {"csv", "npy", "none"};

const char *cdpr_series_format_name(cdpr_series_format f)
{
    return (unsigned)f < sizeof format_names / sizeof format_names[0] ? format_names[f] : "?";
}

int cdpr_series_format_from_name(const char *name, cdpr_series_format *out)
{
    for (size_t k = 0; k < sizeof format_names / sizeof format_names[0]; ++k)
        if (strcmp(name, format_names[k]) == 0) {
            *out = (cdpr_series_format)k;
            return 0;
        }
    return -1;
}

const char *cdpr_series_format_extension(cdpr_series_format f)
{
    return f == CDPR_SERIES_CSV ? "csv" : f == CDPR_SERIES_NPY ? "npy" : NULL;
}

/* ---- the writer ---- */

struct cdpr_series {
    FILE *f;
    cdpr_series_format format;
    int precision, every;
    int n_sel;
    int *sel;                 /* indices of the written columns in a row */
    const char *const *names; /* all columns' names */
    long seen, written;       /* rows given, rows written */
    char *buf;
    size_t len, cap, row_max; /* bytes buffered, buffer size, most bytes one row takes */
    size_t npy_header;        /* .npy: bytes of magic, version, length and header text */
    int failed;
};

static int flush(cdpr_series *w)
{
    if (w->len && !w->failed && fwrite(w->buf, 1, w->len, w->f) != w->len) w->failed = 1;
    w->len = 0;
    return w->failed ? -1 : 0;
}

static int little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

/* The .npy header's Python dict for `rows` rows, into out (cap bytes, NULL to measure); its length. */
static size_t npy_dict(const cdpr_series *w, long rows, char *out, size_t cap)
{
    size_t n = 0;
#define NPY_PUT(c)                             \
    do {                                       \
        if (out && n < cap) out[n] = (char)(c); \
        n++;                                   \
    } while (0)
    const char *type = little_endian() ? "<f8" : ">f8";
    char tail[96];
    snprintf(tail, sizeof tail, "], 'fortran_order': False, 'shape': (%ld,), }", rows);
    for (const char *p = "{'descr': ["; *p; ++p) NPY_PUT(*p);
    for (int i = 0; i < w->n_sel; ++i) {
        NPY_PUT('(');
        NPY_PUT('\'');
        for (const char *p = w->names[w->sel[i]]; *p; ++p) {
            if (*p == '\'' || *p == '\\') NPY_PUT('\\');
            NPY_PUT(*p);
        }
        NPY_PUT('\'');
        for (const char *p = ", '"; *p; ++p) NPY_PUT(*p);
        for (const char *p = type; *p; ++p) NPY_PUT(*p);
        for (const char *p = i + 1 < w->n_sel ? "'), " : "')"; *p; ++p) NPY_PUT(*p);
    }
    for (const char *p = tail; *p; ++p) NPY_PUT(*p);
#undef NPY_PUT
    return n;
}

/* Writes the .npy header for `rows` rows at the file's current position: magic, version, length, the
 * dict padded with spaces to w->npy_header bytes in all, and a newline. */
static int npy_write_header(cdpr_series *w, long rows)
{
    char *h = malloc(w->npy_header);
    if (!h) return -1;
    const int v2 = w->npy_header - 10 > 65535;
    const size_t pre = v2 ? 12 : 10, text = w->npy_header - pre;
    memcpy(h, "\x93NUMPY", 6);
    h[6] = v2 ? 2 : 1;
    h[7] = 0;
    for (int k = 0; k < (v2 ? 4 : 2); ++k) h[8 + k] = (char)((text >> (8 * k)) & 0xff); /* little-endian length */
    size_t d = npy_dict(w, rows, h + pre, text);
    memset(h + pre + d, ' ', text - d - 1);
    h[w->npy_header - 1] = '\n';
    int rc = fwrite(h, 1, w->npy_header, w->f) == w->npy_header ? 0 : -1;
    free(h);
    return rc;
}

static int csv_write_header(cdpr_series *w)
{
    for (int i = 0; i < w->n_sel; ++i) {
        const char *name = w->names[w->sel[i]];
        size_t k = strlen(name);
        if (w->len + k + 2 > w->cap && flush(w) != 0) return -1;
        if (i) w->buf[w->len++] = ',';
        if (k + 2 > w->cap) { /* a name longer than the buffer */
            if (fwrite(name, 1, k, w->f) != k) return -1;
            continue;
        }
        memcpy(w->buf + w->len, name, k);
        w->len += k;
    }
    w->buf[w->len++] = '\n';
    return 0;
}

cdpr_status cdpr_series_open(const char *path, const cdpr_output_def *out, int n, const char *const *names,
                             cdpr_series **wp)
{
    *wp = NULL;
    cdpr_series_format format = (cdpr_series_format)out->format;
    if ((format != CDPR_SERIES_CSV && format != CDPR_SERIES_NPY) || out->every < 1 || n < 1 ||
        (format == CDPR_SERIES_CSV && (out->precision < 1 || out->precision > 17)))
        return CDPR_ERR_INPUT;
    cdpr_series *w = calloc(1, sizeof *w);
    if (!w) return CDPR_ERR_NOMEM;
    w->format = format;
    w->precision = out->precision;
    w->every = out->every;
    w->names = names;
    w->sel = malloc(sizeof(int) * (size_t)n);
    if (!w->sel) {
        cdpr_series_close(w);
        return CDPR_ERR_NOMEM;
    }
    w->n_sel = cdpr_columns_select(n, names, out->columns, w->sel);
    w->row_max = format == CDPR_SERIES_CSV ? (size_t)w->n_sel * (FMT_MAX + 1) + 2 : (size_t)w->n_sel * sizeof(double);
    w->cap = w->row_max * 4 > 256 * 1024 ? w->row_max * 4 : 256 * 1024;
    w->buf = malloc(w->cap);
    if (!w->buf) {
        cdpr_series_close(w);
        return CDPR_ERR_NOMEM;
    }
    w->f = fopen(path, "wb");
    if (!w->f) {
        int e = errno;
        cdpr_series_close(w);
        errno = e;
        return CDPR_ERR_IO;
    }
    int rc;
    if (format == CDPR_SERIES_NPY) {
        /* room for any row count (19 digits), a newline, padded to a multiple of 64 bytes */
        size_t text = npy_dict(w, 0, NULL, 0) + 18 + 1;
        size_t total = (10 + text + 63) / 64 * 64;
        if (total - 10 > 65535) total = (12 + text + 63) / 64 * 64;
        w->npy_header = total;
        rc = npy_write_header(w, 0);
    } else {
        rc = csv_write_header(w);
    }
    if (rc != 0) {
        cdpr_series_close(w);
        return CDPR_ERR_IO;
    }
    *wp = w;
    return CDPR_OK;
}

int cdpr_series_write(cdpr_series *w, const double *row)
{
    if (w->failed) return -1;
    if (w->seen++ % w->every != 0) return 0;
    if (w->cap - w->len < w->row_max && flush(w) != 0) return -1;
    char *o = w->buf + w->len;
    if (w->format == CDPR_SERIES_NPY) {
        for (int i = 0; i < w->n_sel; ++i, o += sizeof(double)) memcpy(o, &row[w->sel[i]], sizeof(double));
    } else {
        for (int i = 0; i < w->n_sel; ++i) {
            double v = row[w->sel[i]];
            if (v == 0.0) v = 0.0; /* no "-0" */
            o += cdpr_fmt_g(o, v, w->precision, NULL);
            *o++ = ',';
        }
        o[-1] = '\n';
    }
    w->len = (size_t)(o - w->buf);
    w->written++;
    return 0;
}

long cdpr_series_rows(const cdpr_series *w) { return w->written; }

int cdpr_series_close(cdpr_series *w)
{
    if (!w) return 0;
    int rc = 0;
    if (w->f) {
        rc = flush(w);
        if (rc == 0 && w->format == CDPR_SERIES_NPY)
            rc = fseek(w->f, 0, SEEK_SET) == 0 && npy_write_header(w, w->written) == 0 ? 0 : -1;
        if (fclose(w->f) != 0) rc = -1;
    }
    free(w->buf);
    free(w->sel);
    free(w);
    return rc;
}

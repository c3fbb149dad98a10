/* schema_output.c — the `output` section: rate of the rows, and what the time-series file holds
 * (columns, format, precision, decimation) (cdpr/sim.h, cdpr/report.h). */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "cdpr/report.h"
#include "io/schema.h"

/* `columns`: one group name or a list of them; "all" alone means every column. */
static void bind_columns(io_binder *b, const ynode *node, const char *path, void *base, const schema_field *f)
{
    char names[200] = "all";
    for (int k = 0; k < CDPR_COLUMNS_N_GROUPS; ++k) {
        strcat(names, ", ");
        strcat(names, cdpr_column_group_name(k));
    }
    if (node->poisoned) return;
    unsigned mask = 0;
    int all = 0;
    if (node->kind == YNODE_SCALAR && !ynode_is_null(node)) {
        if (cdpr_column_group_from_name(node->text, &mask) != 0) {
            io_error(b, node, path, "unknown column group '%s' (allowed: %s)", node->text, names);
            return;
        }
    } else if (node->kind == YNODE_SEQ) {
        if (node->n == 0) {
            io_error(b, node, path, "an empty list writes no column: name groups (%s)", names);
            return;
        }
        for (int i = 0; i < node->n; ++i) {
            const ynode *item = node->vals[i];
            char p[IO_PATH_MAX];
            io_path_index(p, path, i + 1);
            unsigned bit = 0;
            if (item->poisoned) return;
            if (item->kind != YNODE_SCALAR || ynode_is_null(item)) {
                io_error(b, item, p, "expected a column group name, got %s", ynode_kind_phrase(item));
                return;
            }
            if (cdpr_column_group_from_name(item->text, &bit) != 0) {
                io_error(b, item, p, "unknown column group '%s' (allowed: %s)", item->text, names);
                return;
            }
            if (bit == CDPR_COLUMNS_ALL) all = 1;
            if (mask & bit) {
                io_error(b, item, p, "column group '%s' is listed twice", item->text);
                return;
            }
            mask |= bit;
        }
        if (all && node->n > 1) {
            io_error(b, node, path, "'all' already holds every group: give it alone");
            return;
        }
    } else {
        io_error(b, node, path, "expected a column group or a list of them (%s), got %s", names, ynode_kind_phrase(node));
        return;
    }
    memcpy((char *)base + f->offset, &mask, sizeof mask);
}

static void write_columns(io_writer *w, const schema_field *f, const void *base)
{
    unsigned mask;
    memcpy(&mask, (const char *)base + f->offset, sizeof mask);
    io_w_key(w, f->key);
    if (mask == CDPR_COLUMNS_ALL) {
        fputs(" all\n", w->f);
        return;
    }
    fputs(" [", w->f);
    for (int k = 0, first = 1; k < CDPR_COLUMNS_N_GROUPS; ++k)
        if (mask & (1u << k)) {
            fprintf(w->f, "%s%s", first ? "" : ", ", cdpr_column_group_name(k));
            first = 0;
        }
    fputs("]\n", w->f);
}

static const schema_custom columns_custom = {.type_doc = "group name or list of them: `all` \\| `pose` \\| `errors` "
                                                         "\\| `cables` \\| `towers` \\| `estimator` \\| `wind` \\| `damper` "
                                                         "\\| `measurements`",
                                             .bind = bind_columns, .write = write_columns, .default_doc = "`all`"};

static const schema_enum_value format_values[] = {
    {"csv", CDPR_SERIES_CSV}, {"npy", CDPR_SERIES_NPY}, {"none", CDPR_SERIES_NONE}};
static const schema_enum format_enum = {format_values, 3};

static const schema_field output_fields[] = {
    {.key = "rate", .type = ST_DOUBLE, .offset = offsetof(cdpr_output_def, rate), .unit = "Hz",
     .doc = "rows per second of simulated time (in open loop also the rate at which the estimator observes)"},
    {.key = "precision", .type = ST_INT, .offset = offsetof(cdpr_output_def, precision), .unit = "digits",
     .doc = "significant digits of the numbers in the CSV (17 reads back every double exactly)"},
    {.key = "columns", .type = ST_CUSTOM, .offset = offsetof(cdpr_output_def, columns), .unit = "",
     .doc = "column groups written to the time series; the time t always (docs/scenario.md lists the columns of each)",
     .aux = &columns_custom},
    {.key = "format", .type = ST_ENUM, .offset = offsetof(cdpr_output_def, format), .unit = "",
     .doc = "time-series file: timeseries.csv, timeseries.npy (NumPy records, exact values) or none (the summary only)",
     .aux = &format_enum},
    {.key = "every", .type = ST_INT, .offset = offsetof(cdpr_output_def, every), .unit = "rows",
     .doc = "write one row in this many (the summary statistics still use every row)"},
    {.key = "measurements", .type = ST_BOOL, .offset = offsetof(cdpr_output_def, measurements), .unit = "",
     .doc = "also record what the sensors measured at each row (meas_tension<i>, meas_rise<i>, meas_roll, meas_pitch, "
            "meas_yaw: the estimator's inputs, e.g. to feed an estimator from a recorded run)"},
};
static const schema_table output_table = {output_fields, 6, NULL, NULL};

static void output_defaults(cdpr_scenario *sc) { sc->output = cdpr_default_output_def(); }

static int output_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    int n = 0;
    const cdpr_output_def *o = &sc->output;
    if (!(o->rate > 0.0 && o->rate <= 1e6) || !isfinite(o->rate)) {
        n++;
        if (fn) fn(user, "output.rate", "must be a positive rate in Hz, at most 1e6");
    }
    if (o->precision < 1 || o->precision > 17) {
        n++;
        if (fn) fn(user, "output.precision", "must be between 1 and 17 significant digits");
    }
    if (o->every < 1 || o->every > 1000000000) {
        n++;
        if (fn) fn(user, "output.every", "must be a whole number of rows between 1 and 1e9 (1 writes every row)");
    }
    return n;
}

const schema_section schema_section_output = {
    .name = "output",
    .doc = "What is written: rows of named columns in SI units (timeseries.csv or .npy), and summary.json.",
    .table = &output_table,
    .offset = offsetof(cdpr_scenario, output),
    .enabled_offset = -1,
    .defaults = output_defaults,
    .validate = output_validate,
};

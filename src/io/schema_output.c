/* schema_output.c — the `output` section: rate and precision of the CSV rows (cdpr/sim.h). */
#include <math.h>
#include <stddef.h>

#include "io/schema.h"

static const schema_field output_fields[] = {
    {.key = "rate", .type = ST_DOUBLE, .offset = offsetof(cdpr_output_def, rate), .unit = "Hz",
     .doc = "rows per second of simulated time"},
    {.key = "precision", .type = ST_INT, .offset = offsetof(cdpr_output_def, precision), .unit = "digits",
     .doc = "significant digits of the numbers in the CSV"},
};
static const schema_table output_table = {output_fields, 2, NULL, NULL};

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
    return n;
}

const schema_section schema_section_output = {
    .name = "output",
    .doc = "What is written: rows of named columns in SI units.",
    .table = &output_table,
    .offset = offsetof(cdpr_scenario, output),
    .enabled_offset = -1,
    .defaults = output_defaults,
    .validate = output_validate,
};

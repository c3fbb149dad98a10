/* schema_filter.c — the `filter` section: the two-channel low-pass blocks of III.E (cdpr/filter.h). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "io/schema.h"

static const schema_field channel_fields[] = {
    {.key = "order", .type = ST_INT, .offset = offsetof(cdpr_filter_channel_def, order), .unit = "",
     .doc = "order of the Butterworth low-pass, 1 to 8"},
    {.key = "cutoff", .type = ST_DOUBLE, .offset = offsetof(cdpr_filter_channel_def, cutoff_hz), .unit = "Hz",
     .doc = "cut-off frequency"},
};
static const schema_table channel_table = {channel_fields, 2, NULL, NULL};

static const schema_field block_fields[] = {
    {.key = "channel1", .type = ST_MAP, .offset = offsetof(cdpr_filter_def, ch[0]), .unit = "", .doc = "first low-pass channel", .aux = &channel_table},
    {.key = "channel2", .type = ST_MAP, .offset = offsetof(cdpr_filter_def, ch[1]), .unit = "", .doc = "second low-pass channel", .aux = &channel_table},
    {.key = "weights", .type = ST_VEC, .offset = offsetof(cdpr_filter_def, weight), .n = 2, .unit = "",
     .doc = "weights of the two channels in the block's output (their sum is the DC gain)"},
};
static const schema_table block_table = {block_fields, 3, NULL, NULL};

static const schema_field filter_fields[] = {
    {.key = "enabled", .type = ST_BOOL, .offset = offsetof(cdpr_filter_section, enabled), .unit = "",
     .doc = "true: filter the errors before the controllers (default true when the section is present)"},
    {.key = "vertical", .type = ST_MAP, .offset = offsetof(cdpr_filter_section, vertical), .unit = "",
     .doc = "block on the estimated vertical error, before the synchronized lifting", .aux = &block_table},
    {.key = "attitude", .type = ST_MAP, .offset = offsetof(cdpr_filter_section, attitude), .unit = "",
     .doc = "block on each anchor height error, before the separate lifting", .aux = &block_table},
};
static const schema_table filter_table = {filter_fields, 3, NULL, NULL};

static void filter_defaults(cdpr_scenario *sc)
{
    sc->filter.enabled = 0;
    sc->filter.vertical = cdpr_filter_default_def();
    sc->filter.attitude = cdpr_filter_default_def();
}

/* Every problem of a block, at its key: the filter module's validation reports the first one ("channel1.cutoff:
 * ..."); that field is then given its default and the block checked again, until it passes. */
static int block_validate(const cdpr_filter_def *d, double fs, const char *prefix, cdpr_issue_fn fn, void *user)
{
    cdpr_filter_def e = *d, fallback = cdpr_filter_default_def();
    e.enabled = 1;
    int n = 0;
    for (int round = 0; round < 8; ++round) {
        char err[256] = "";
        if (cdpr_filter_validate(&e, fs, err, sizeof err) == CDPR_OK) break;
        const char *colon = strstr(err, ": ");
        char path[160];
        if (colon) snprintf(path, sizeof path, "%s.%.*s", prefix, (int)(colon - err), err);
        else snprintf(path, sizeof path, "%s", prefix);
        if (fn) fn(user, path, colon ? colon + 2 : err);
        n++;
        int ch = strncmp(err, "channel2", 8) == 0;
        if (strncmp(err, "weights", 7) == 0) {
            e.weight[0] = fallback.weight[0];
            e.weight[1] = fallback.weight[1];
        } else if (strstr(err, ".order")) {
            e.ch[ch].order = fallback.ch[ch].order;
        } else if (strstr(err, ".cutoff")) {
            e.ch[ch].cutoff_hz = fmin(fallback.ch[ch].cutoff_hz, 0.25 * fs);
        } else {
            break; /* the sample rate: reported with the simulation's settings */
        }
    }
    return n;
}

static int filter_validate(const cdpr_scenario *sc, cdpr_issue_fn fn, void *user)
{
    double fs = sc->simulation.sample_rate > 0 ? sc->simulation.sample_rate : 1000.0;
    return block_validate(&sc->filter.vertical, fs, "filter.vertical", fn, user) +
           block_validate(&sc->filter.attitude, fs, "filter.attitude", fn, user);
}

/* the blocks carry the section's switch */
static void filter_finish(cdpr_scenario *sc)
{
    sc->filter.vertical.enabled = sc->filter.enabled;
    sc->filter.attitude.enabled = sc->filter.enabled;
}

const schema_section schema_section_filter = {
    .name = "filter",
    .doc = "The two-channel low-pass filter blocks of section III.E, one for each kind of regulator.",
    .table = &filter_table,
    .offset = offsetof(cdpr_scenario, filter),
    .enabled_offset = offsetof(cdpr_filter_section, enabled),
    .defaults = filter_defaults,
    .validate = filter_validate,
    .finish = filter_finish,
};

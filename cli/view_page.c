/* view_page.c — writes replay.html: the embedded page (viewer/) with three.js and the run's data as JSON.
 *
 * The template viewer/replay.html holds markers `<!-- cdpr:NAME -->` where the style sheet, the
 * libraries, the data and the page's script go. The data are integers in stated units (ints are short
 * and exact), written in a fixed order, so that the same run gives the same bytes. */
#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "cdpr/model.h"
#include "cli.h"
#include "view.h"
#include "view_internal.h"

/* Writes s as a JSON string; '<' is escaped so that no "</script" can end the data block. */
static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; ++p) {
        if (*p == '"' || *p == '\\') fprintf(f, "\\%c", *p);
        else if (*p == '\n') fputs("\\n", f);
        else if (*p < 0x20 || *p == '<' || *p == '>' || *p == '&') fprintf(f, "\\u%04x", *p);
        else fputc(*p, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double v) { fprintf(f, "%.9g", isfinite(v) ? (v == 0.0 ? 0.0 : v) : 0.0); }

static void json_vec(FILE *f, cdpr_vec3 v)
{
    fputc('[', f);
    json_num(f, v.x);
    fputc(',', f);
    json_num(f, v.y);
    fputc(',', f);
    json_num(f, v.z);
    fputc(']', f);
}

/* v in units of unit, rounded to an integer (0 for what is not finite or too large). */
static long long quant(double v, double unit)
{
    double q = v / unit;
    return isfinite(q) && fabs(q) < 9e15 ? llround(q) : 0;
}

/* One array over the frames: for each frame, n values from offset off (stride 1), in units of unit. */
static void frame_array(FILE *f, const view_data *d, const char *key, int off, int n, double unit)
{
    fprintf(f, ",\n\"%s\":[", key);
    for (int fi = 0; fi < d->n_frames; ++fi) {
        const double *fr = d->frames + (size_t)fi * (size_t)d->width;
        for (int k = 0; k < n; ++k) fprintf(f, "%s%lld", fi || k ? "," : "", quant(fr[off + k], unit));
        if (fi % 64 == 63) fputc('\n', f);
    }
    fputc(']', f);
}

static const char *role_name(cdpr_cable_role r)
{
    return r == CDPR_ROLE_UPPER ? "upper" : r == CDPR_ROLE_LOWER ? "lower" : "other";
}

static void write_robot(FILE *f, const view_data *d)
{
    const cdpr_model *m = d->model;
    fputs("\"robot\":{\"towers\":[", f);
    for (int j = 0; j < m->n_towers; ++j) {
        const cdpr_tower *tw = &m->towers[j];
        const view_tower_plan *tp = &d->towers[j];
        fprintf(f, "%s\n{\"name\":\"tower%d\",\"base\":", j ? "," : "", j + 1);
        json_vec(f, tw->def.base);
        fputs(",\"height\":", f);
        json_num(f, tw->def.height);
        fprintf(f, ",\"rigid\":%s,\"samples\":[", isfinite(tw->EI) ? "false" : "true");
        for (int s = 0; s < tp->n; ++s) {
            if (s) fputc(',', f);
            json_num(f, tp->z[s]);
        }
        fputs("]}", f);
    }
    fputs("],\n\"cables\":[", f);
    for (int i = 0; i < m->n_cables; ++i) {
        const cdpr_cable *c = &m->cables[i];
        char fallback[32];
        snprintf(fallback, sizeof fallback, "cable%d", i + 1);
        const char *name = cdpr_scenario_cable_name(&d->sc, i);
        fprintf(f, "%s\n{\"name\":", i ? "," : "");
        json_str(f, name && name[0] ? name : fallback);
        fprintf(f, ",\"column\":\"cable%d\",\"role\":\"%s\",\"tower\":%d,\"sample\":%d,\"proximal\":", i + 1,
                role_name(c->def.role), c->def.tower,
                c->def.tower >= 0 ? view_tower_sample_index(&d->towers[c->def.tower], c->def.height) : -1);
        json_vec(f, c->proximal);
        fputs(",\"distal\":", f);
        json_vec(f, c->def.distal);
        fprintf(f, ",\"sags\":%s", c->weight > 0.0 ? "true" : "false");
        fputs(",\"f_min\":", f);
        json_num(f, c->def.f_min);
        fputs(",\"f_max\":", f);
        json_num(f, c->def.f_max);
        fputc('}', f);
    }
    const view_solid *s = &d->solid;
    static const char *const kinds[] = {"cylinder", "box", "anchors"};
    fprintf(f, "],\n\"platform\":{\"solid\":\"%s\",\"center\":", kinds[s->kind]);
    json_vec(f, s->center);
    fputs(",\"radius\":", f);
    json_num(f, s->radius);
    fputs(",\"size\":", f);
    json_vec(f, cdpr_v3(s->size[0], s->size[1], s->size[2]));
    fputs(",\"mass\":", f);
    json_num(f, m->platform.mass);
    /* the damper as a disc of its mass and inertia (J = m r^2 / 2), co-axial with the platform's z */
    const cdpr_damper_def *dm = &m->damper;
    double r = dm->mass > 0.0 && dm->inertia > 0.0 ? sqrt(2.0 * dm->inertia / dm->mass) : 0.0;
    fprintf(f, "},\n\"damper\":{\"enabled\":%s,\"radius\":", dm->enabled ? "true" : "false");
    json_num(f, r);
    fputs("}}", f);
}

static void write_plots(FILE *f, const view_data *d)
{
    static const char *const keys[VIEW_N_SERIES] = {"ez", "eroll", "epitch", "eyaw"};
    static const char *const labels[VIEW_N_SERIES] = {"e_z", "e_roll", "e_pitch", "e_yaw"};
    static const char *const units[VIEW_N_SERIES] = {"mm", "deg", "deg", "deg"};
    const double deg = 180.0 / CDPR_PI;
    const double scale[VIEW_N_SERIES] = {1e3, deg, deg, deg};
    fprintf(f, ",\n\"plots\":{\"n\":%d,\"series\":[", d->n_buckets);
    int first = 1;
    for (int s = 0; s < VIEW_N_SERIES; ++s) {
        fprintf(f, "%s\n{\"key\":\"%s\",\"label\":\"%s\",\"unit\":\"%s\",\"min\":[", first ? "" : ",", keys[s], labels[s],
                units[s]);
        first = 0;
        for (int b = 0; b < d->n_buckets; ++b) {
            double v = d->bucket_min[s * d->n_buckets + b] * scale[s];
            fprintf(f, "%s%.4g", b ? "," : "", v == 0.0 ? 0.0 : v);
        }
        fputs("],\"max\":[", f);
        for (int b = 0; b < d->n_buckets; ++b) {
            double v = d->bucket_max[s * d->n_buckets + b] * scale[s];
            fprintf(f, "%s%.4g", b ? "," : "", v == 0.0 ? 0.0 : v);
        }
        fputs("]}", f);
    }
    fputs("]}", f);
}

static void write_data(FILE *f, const view_data *d)
{
    const cdpr_model *m = d->model;
    const double *first = d->frames, *last = d->frames + (size_t)(d->n_frames - 1) * (size_t)d->width;
    const char *slash = strrchr(d->series, '/');
    fputs("{\"format\":1,\"generator\":\"cdpr " CDPR_VERSION_STRING "\",\n\"run\":{\"dir\":", f);
    json_str(f, d->dir);
    fputs(",\"series\":", f);
    json_str(f, slash ? slash + 1 : d->series);
    fprintf(f, ",\"partial\":%s,\"error\":", d->partial ? "true" : "false");
    json_str(f, d->error_text ? d->error_text : "");
    fprintf(f, ",\"rows\":%ld,\"stride\":%ld,\"t0\":", d->rows, d->stride);
    json_num(f, first[0]);
    fputs(",\"t1\":", f);
    json_num(f, last[0]);
    fputs("},\n\"scales\":{\"deflection\":", f);
    json_num(f, d->deflection_scale);
    fputs(",\"error\":", f);
    json_num(f, d->error_scale);
    fputs(",\"tension_max\":", f);
    json_num(f, d->tension_max);
    fputs(",\"slack_below\":1,\"wind_max\":", f);
    json_num(f, d->wind_max);
    fputs(",\"deflection_max\":", f);
    json_num(f, d->defl_max);
    fputs(",\"error_max\":", f);
    json_num(f, d->err_pos_max);
    fputs(",\"span\":", f);
    json_num(f, d->span);
    fputs("},\n", f);
    write_robot(f, d);
    int wind = d->wind_max > 0.0, damper = m->damper.enabled && d->c.damper >= 0;
    fprintf(f, ",\n\"frames\":{\"n\":%d,\"sag_points\":%d,\"units\":{\"t\":1,\"ref_pos\":1e-4,\"ref_rot\":1e-6,\"err_pos\":1e-6,"
               "\"err_rot\":1e-7,\"tension\":0.1,\"deflection\":1e-7,\"wind\":0.01,\"damper\":1e-6,\"exit\":1e-6,\"sag\":1e-4},\n\"t\":[",
            d->n_frames, d->has_sag ? (int)VIEW_SAG_POINTS : 0);
    for (int fi = 0; fi < d->n_frames; ++fi)
        fprintf(f, "%s%.10g%s", fi ? "," : "", d->frames[(size_t)fi * (size_t)d->width], fi % 64 == 63 ? "\n" : "");
    fputc(']', f);
    frame_array(f, d, "ref_pos", d->off_ref, 3, 1e-4);
    frame_array(f, d, "ref_rot", d->off_ref + 3, 3, 1e-6);
    frame_array(f, d, "err_pos", d->off_err, 3, 1e-6);
    frame_array(f, d, "err_rot", d->off_err + 3, 3, 1e-7);
    frame_array(f, d, "tension", d->off_tension, m->n_cables, 0.1);
    frame_array(f, d, "deflection", d->off_defl, 2 * d->n_samples, 1e-7);
    if (wind) frame_array(f, d, "wind", d->off_wind, 3, 0.01);
    else fputs(",\n\"wind\":null", f);
    if (damper) frame_array(f, d, "damper", d->off_damper, 1, 1e-6);
    else fputs(",\n\"damper\":null", f);
    if (m->n_pulleys > 0) frame_array(f, d, "exit", d->off_exit, 3 * m->n_cables, 1e-6);
    else fputs(",\n\"exit\":null", f);
    if (d->has_sag) frame_array(f, d, "sag", d->off_sag, 2 * VIEW_SAG_POINTS * m->n_cables, 1e-4);
    else fputs(",\n\"sag\":null", f);
    fputc('}', f);
    write_plots(f, d);
    fputs("}\n", f);
}

/* summary.json as it is, with '<' escaped as in a JSON string (it can only stand inside strings). */
static void write_summary(FILE *f, const char *json)
{
    if (!json) { fputs("null", f); return; }
    for (const char *p = json; *p; ++p) {
        if (*p == '<') fputs("\\u003c", f);
        else fputc(*p, f);
    }
}

static void put_asset(FILE *f, const char *name)
{
    const view_asset *a = view_find_asset(name);
    if (a) fwrite(a->data, 1, a->size, f);
}

/* The content for a marker of the template; returns 0, or -1 for an unknown marker. */
static int put_marker(FILE *f, const char *name, size_t n, const view_data *d)
{
    if (n == 5 && !strncmp(name, "style", n)) {
        fputs("<style>\n", f);
        put_asset(f, "replay.css");
        fputs("</style>", f);
    } else if (n == 5 && !strncmp(name, "three", n)) {
        fputs("<script>/* three.js r111, MIT License, Copyright 2010-2019 three.js authors (Debian's libjs-three) */\n", f);
        put_asset(f, "three.min.js");
        fputs("\n</script>\n<script>/* three.js r111 examples/js/controls/OrbitControls.js, MIT License */\n", f);
        put_asset(f, "OrbitControls.js");
        fputs("\n</script>", f);
    } else if (n == 4 && !strncmp(name, "data", n)) {
        fputs("<script type=\"application/json\" id=\"cdpr-data\">", f);
        write_data(f, d);
        fputs("</script>\n<script type=\"application/json\" id=\"cdpr-summary\">", f);
        write_summary(f, d->summary_json);
        fputs("</script>", f);
    } else if (n == 3 && !strncmp(name, "app", n)) {
        fputs("<script>\n", f);
        put_asset(f, "replay.js");
        fputs("</script>", f);
    } else {
        return -1;
    }
    return 0;
}

int view_write_page(FILE *f, const view_data *d)
{
    const view_asset *t = view_find_asset("replay.html");
    if (!t) return -1;
    static const char open[] = "<!-- cdpr:", close[] = " -->";
    const char *p = (const char *)t->data, *end = p + t->size;
    while (p < end) {
        const char *m = NULL;
        for (const char *q = p; q + sizeof open - 1 <= end; ++q)
            if (!memcmp(q, open, sizeof open - 1)) { m = q; break; }
        if (!m) { fwrite(p, 1, (size_t)(end - p), f); break; }
        fwrite(p, 1, (size_t)(m - p), f);
        const char *name = m + sizeof open - 1, *stop = name;
        while (stop + sizeof close - 1 <= end && memcmp(stop, close, sizeof close - 1)) ++stop;
        if (stop + sizeof close - 1 > end || put_marker(f, name, (size_t)(stop - name), d) != 0) return -1;
        p = stop + sizeof close - 1;
    }
    return ferror(f) ? -1 : 0;
}

static int write_page_cb(FILE *f, const void *ctx) { return view_write_page(f, ctx); }

int view_write_replay(const char *run_dir, const view_options *opts, const char *who, view_report *rep)
{
    memset(rep, 0, sizeof *rep);
    view_data d;
    int rc = view_load(&d, run_dir, opts, who);
    if (rc != 0) {
        view_data_free(&d);
        return rc == -1 ? CLI_BAD_INPUT : CLI_FAILED;
    }
    rep->rows = d.rows;
    rep->frames = d.n_frames;
    rep->stride = d.stride;
    rep->partial = d.partial;
    rep->deflection_scale = d.deflection_scale;
    rep->error_scale = d.error_scale;
    rep->deflection_check = d.defl_check;
    rep->deflection_max = d.defl_max;
    /* the tips rebuilt from the tensions and the pose must be the recorded deflections: otherwise
     * resolved.yaml is not the robot of this time series */
    if (d.defl_check > 1e-6 + 1e-4 * d.defl_max)
        fprintf(stderr, "%s: warning: %s: the towers' deflections rebuilt from the cable tensions differ from the "
                        "recorded tower*_deflection by up to %.3g m: resolved.yaml may not be the robot of this run\n",
                who, d.series, d.defl_check);
    if (d.sag_unsolved > 0)
        fprintf(stderr, "%s: warning: %s: in %ld frames a sagging cable's catenary did not solve: drawn along its "
                        "chord there\n", who, d.series, d.sag_unsolved);
    if (cli_write_file_atomic(run_dir, "replay.html", write_page_cb, &d) != 0) {
        fprintf(stderr, "%s: %s/replay.html: cannot write: %s\n", who, run_dir, strerror(errno));
        view_data_free(&d);
        return CLI_FAILED;
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/replay.html", run_dir);
    struct stat st;
    rep->bytes = stat(path, &st) == 0 ? (long)st.st_size : 0;
    view_data_free(&d);
    return CLI_OK;
}

void view_print_report(FILE *f, const char *run_dir, const view_report *rep)
{
    fprintf(f, "replay: %s/replay.html (%.1f MB; %d frames: one row in %ld of %ld%s; tower deflection x%g, "
               "platform error x%g)\n",
            run_dir, (double)rep->bytes / 1e6, rep->frames, rep->stride, rep->rows,
            rep->partial ? ", partial run" : "", rep->deflection_scale, rep->error_scale);
}

/* sweep_run.c — one run of a study and its record: DIR/runs/NNNNN.json, written once the run is over
 * (atomically: a temporary file renamed), read back to resume and to build the table. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "report/json.h"
#include "sweep.h"

static const char *const status_names[SWEEP_N_STATUS] = {"complete", "failed", "invalid", "crashed"};

const char *sweep_status_name(int status) { return status >= 0 && status < SWEEP_N_STATUS ? status_names[status] : "?"; }

static int status_from_name(const char *s)
{
    for (int i = 0; i < SWEEP_N_STATUS; ++i)
        if (!strcmp(s, status_names[i])) return i;
    return -1;
}

void sweep_path(const sweep_spec *spec, const char *dir, long index, const char *kind, char *buf, size_t size)
{
    int width = 5;
    for (long n = spec->n_runs - 1; n >= 100000; n /= 10) width++;
    if (kind)
        snprintf(buf, size, "%s/runs/%0*ld.%s", dir, width, index, kind);
    else
        snprintf(buf, size, "%s/runs/%0*ld", dir, width, index);
}

/* ---- the metrics of a run, from its summary.json ---- */

typedef struct metrics {
    int n, cap;
    char **names;
    double *values;
    unsigned char *klass;
    int nomem;
} metrics;

static void metric_add(metrics *m, const char *name, const char *suffix, double v, int klass)
{
    if (m->nomem) return;
    if (m->n == m->cap) {
        int cap = m->cap ? 2 * m->cap : 32;
        char **nn = realloc(m->names, sizeof *nn * (size_t)cap);
        if (nn) m->names = nn;
        double *vv = realloc(m->values, sizeof *vv * (size_t)cap);
        if (vv) m->values = vv;
        unsigned char *kk = realloc(m->klass, (size_t)cap);
        if (kk) m->klass = kk;
        if (!nn || !vv || !kk) {
            m->nomem = 1;
            return;
        }
        m->cap = cap;
    }
    size_t len = strlen(name) + strlen(suffix) + 1;
    char *s = malloc(len);
    if (!s) {
        m->nomem = 1;
        return;
    }
    snprintf(s, len, "%s%s", name, suffix);
    m->names[m->n] = s;
    m->values[m->n] = v;
    m->klass[m->n] = (unsigned char)klass;
    m->n++;
}

static void metrics_free(metrics *m)
{
    for (int i = 0; i < m->n; ++i) free(m->names[i]);
    free(m->names);
    free(m->values);
    free(m->klass);
    memset(m, 0, sizeof *m);
}

static const cdpr_yaml_node *map_get(const cdpr_yaml_node *m, const char *key)
{
    if (!m || m->kind != CDPR_YAML_MAP) return NULL;
    for (int i = 0; i < m->n; ++i)
        if (m->keys[i].kind == CDPR_YAML_SCALAR && !strcmp(m->keys[i].text, key)) return &m->vals[i];
    return NULL;
}

/* A number of a JSON text (null: (double)NAN). */
static double num(const cdpr_yaml_node *n)
{
    if (!n || n->kind != CDPR_YAML_SCALAR || !n->plain) return NAN;
    char *end;
    double v = strtod(n->text, &end);
    return end != n->text && !*end ? v : (double)NAN;
}

/* Every error column of summary.json (RMS and max), its warnings when it lists some, then the tension
 * extremes over the cables, the largest tower deflection and the right-hand-side evaluations. */
static int summary_metrics(const char *json, metrics *m)
{
    cdpr_yaml_node *root = NULL;
    if (cdpr_yaml_read("summary.json", json, strlen(json), &root, NULL, NULL) != CDPR_OK || !root) return -1;
    const cdpr_yaml_node *errors = map_get(root, "errors");
    for (int i = 0; errors && errors->kind == CDPR_YAML_MAP && i < errors->n; ++i) {
        metric_add(m, errors->keys[i].text, "_rms", num(map_get(&errors->vals[i], "rms")), SWEEP_M_ERROR);
        metric_add(m, errors->keys[i].text, "_max", num(map_get(&errors->vals[i], "max_abs")), SWEEP_M_ERROR);
    }
    const cdpr_yaml_node *warnings = map_get(root, "warnings");
    if (warnings)
        metric_add(m, "warnings", "", warnings->kind == CDPR_YAML_SCALAR ? num(warnings) : (double)warnings->n,
                   SWEEP_M_WARNINGS);
    const cdpr_yaml_node *tensions = map_get(root, "tensions");
    if (tensions && tensions->kind == CDPR_YAML_MAP && tensions->n > 0) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (int i = 0; i < tensions->n; ++i) {
            double a = num(map_get(&tensions->vals[i], "min")), b = num(map_get(&tensions->vals[i], "max"));
            if (a < lo) lo = a;
            if (b > hi) hi = b;
        }
        metric_add(m, "tension_min", "", isfinite(lo) ? lo : (double)NAN, SWEEP_M_OTHER);
        metric_add(m, "tension_max", "", isfinite(hi) ? hi : (double)NAN, SWEEP_M_OTHER);
    }
    const cdpr_yaml_node *defl = map_get(root, "tower_deflection_max");
    if (defl && defl->kind == CDPR_YAML_MAP && defl->n > 0) {
        double hi = -HUGE_VAL;
        for (int i = 0; i < defl->n; ++i)
            if (num(&defl->vals[i]) > hi) hi = num(&defl->vals[i]);
        metric_add(m, "deflection_max", "", isfinite(hi) ? hi : (double)NAN, SWEEP_M_OTHER);
    }
    const cdpr_yaml_node *solver = map_get(root, "solver");
    if (solver) metric_add(m, "rhs_evals", "", num(map_get(solver, "rhs_evals")), SWEEP_M_OTHER);
    cdpr_yaml_free(root);
    return m->nomem ? -1 : 0;
}

/* ---- records ---- */

typedef struct record_in {
    const sweep_spec *spec;
    long index;
    const sweep_run_def *def;
    int status;
    const char *message;
    const metrics *m;
    double wall, cpu, sim_time;
    const sweep_where *where;
} record_in;

static char *record_text(const record_in *r)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return NULL;
    cdpr_json j;
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_object(&j);
    char fp[32];
    snprintf(fp, sizeof fp, "%016llx", (unsigned long long)r->spec->fingerprint);
    cdpr_json_key_string(&j, "study", fp);
    cdpr_json_key_int(&j, "run", r->index);
    cdpr_json_key(&j, "overrides");
    cdpr_json_begin_array(&j);
    for (int i = 0; r->def && i < r->def->n; ++i) cdpr_json_string(&j, r->def->texts[i]);
    cdpr_json_end_array(&j);
    cdpr_json_key_string(&j, "status", sweep_status_name(r->status));
    cdpr_json_key_string(&j, "message", r->message ? r->message : "");
    static const char *const blocks[] = {"errors", "warnings", "metrics"};
    for (int k = 0; k < 3; ++k) {
        int any = 0;
        for (int i = 0; r->m && i < r->m->n; ++i) any |= r->m->klass[i] == k;
        if (!any) continue;
        if (k == SWEEP_M_WARNINGS) {
            for (int i = 0; i < r->m->n; ++i)
                if (r->m->klass[i] == k) cdpr_json_key_number(&j, "warnings", r->m->values[i]);
            continue;
        }
        cdpr_json_key(&j, blocks[k]);
        cdpr_json_begin_object(&j);
        for (int i = 0; i < r->m->n; ++i)
            if (r->m->klass[i] == k) cdpr_json_key_number(&j, r->m->names[i], r->m->values[i]);
        cdpr_json_end_object(&j);
    }
    cdpr_json_key(&j, "timing");
    cdpr_json_begin_inline_object(&j);
    cdpr_json_key_number(&j, "wall_time_s", r->wall);
    cdpr_json_key_number(&j, "cpu_time_s", r->cpu);
    cdpr_json_key_number(&j, "simulated_time_s", r->sim_time);
    cdpr_json_key_int(&j, "rank", r->where ? r->where->rank : 0);
    cdpr_json_key_string(&j, "host", r->where && r->where->host ? r->where->host : "");
    cdpr_json_end_object(&j);
    cdpr_json_end_object(&j);
    int rc = cdpr_json_finish(&j);
    if (fclose(f) != 0 || rc != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

char *sweep_record_crashed(const sweep_spec *spec, long index, const char *message)
{
    sweep_run_def def;
    if (sweep_run_def_make(spec, index, &def) != 0) return NULL;
    record_in r = {spec, index, &def, SWEEP_CRASHED, message, NULL, NAN, NAN, NAN, NULL};
    char *t = record_text(&r);
    sweep_run_def_free(&def);
    return t;
}

/* Loader problems of a run (should not happen: every run was checked before the study began). */
typedef struct first_problem {
    char msg[300];
    int n;
} first_problem;

static void first_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    first_problem *f = user;
    if (f->n++ == 0) snprintf(f->msg, sizeof f->msg, "%s%s%s", path ? path : "", path && path[0] ? ": " : "", message);
}

static double thread_cpu(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return NAN;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

char *sweep_run_one(const sweep_spec *spec, long index, const char *out_dir, const atomic_int *stop,
                    const sweep_where *where)
{
    sweep_run_def def;
    if (sweep_run_def_make(spec, index, &def) != 0) return NULL;
    double t0 = cli_now(), c0 = thread_cpu();
    record_in r = {spec, index, &def, SWEEP_COMPLETE, "", NULL, NAN, NAN, NAN, where};
    metrics m = {0};
    first_problem fp = {"", 0};
    cdpr_scenario sc;
    cli_run_result res;
    memset(&res, 0, sizeof res);
    int stopped = 0;
    cdpr_status st = cdpr_scenario_load_string(spec->scenario_name, spec->scenario_text, spec->scenario_len,
                                               (const char *const *)def.texts, def.n, &sc, first_diag, &fp);
    if (st != CDPR_OK) {
        r.status = SWEEP_INVALID;
        r.message = fp.n ? fp.msg : cdpr_status_string(st);
    } else {
        int keep = spec->keep != SWEEP_KEEP_NONE && (spec->keep_first < 0 || index < spec->keep_first);
        if (!keep || spec->keep != SWEEP_KEEP_FULL) sc.output.format = CDPR_SERIES_NONE;
        char dir[4096];
        sweep_path(spec, out_dir, index, NULL, dir, sizeof dir);
        if (keep && cli_prepare_output_dir(dir, 0) != CLI_OK) {
            r.status = SWEEP_FAILED;
            r.message = "cannot prepare the run's output folder";
        } else {
            char label[32];
            snprintf(label, sizeof label, "run %ld", index);
            cli_run_opts o = {.dir = keep ? dir : NULL, .label = label, .quiet = 1, .stop = stop, .preflight = 1};
            int rc = cli_run_scenario(&sc, &o, &res);
            r.sim_time = res.stats.t;
            if (rc == CLI_SIGINT || rc == CLI_SIGTERM) {
                stopped = 1;
            } else if (rc == CLI_OK) {
                if (!res.summary_json || summary_metrics(res.summary_json, &m) != 0) {
                    r.status = SWEEP_FAILED;
                    r.message = "the run's summary could not be read back";
                } else {
                    r.m = &m;
                }
            } else {
                r.status = rc == CLI_BAD_INPUT ? SWEEP_INVALID : SWEEP_FAILED;
                r.message = res.message[0] ? res.message : "the run failed";
            }
        }
        cdpr_scenario_free(&sc);
    }
    r.wall = cli_now() - t0;
    r.cpu = thread_cpu() - c0;
    char *text = stopped ? NULL : record_text(&r);
    cli_run_result_free(&res);
    metrics_free(&m);
    sweep_run_def_free(&def);
    return text;
}

int sweep_record_parse(const sweep_spec *spec, long index, const char *text, size_t len, sweep_record *r, char *err,
                       size_t err_size)
{
    memset(r, 0, sizeof *r);
    r->wall_time = r->cpu_time = r->sim_time = NAN;
    cdpr_yaml_node *root = NULL;
    if (cdpr_yaml_read("record", text, len, &root, NULL, NULL) != CDPR_OK || !root || root->kind != CDPR_YAML_MAP) {
        cdpr_yaml_free(root);
        snprintf(err, err_size, "not a record");
        return -1;
    }
    char fp[32];
    snprintf(fp, sizeof fp, "%016llx", (unsigned long long)spec->fingerprint);
    const cdpr_yaml_node *study = map_get(root, "study"), *run = map_get(root, "run"), *status = map_get(root, "status"),
                         *message = map_get(root, "message");
    int rc = -1;
    if (!study || study->kind != CDPR_YAML_SCALAR || strcmp(study->text, fp)) {
        snprintf(err, err_size, "a record of another study");
    } else if (num(run) != (double)index) {
        snprintf(err, err_size, "the record of another run");
    } else if (!status || status->kind != CDPR_YAML_SCALAR || (r->status = status_from_name(status->text)) < 0) {
        snprintf(err, err_size, "no valid status");
    } else {
        rc = 0;
    }
    if (rc == 0) {
        r->run = index;
        r->message = sweep_strdup(message && message->kind == CDPR_YAML_SCALAR ? message->text : "");
        metrics m = {0};
        const cdpr_yaml_node *errors = map_get(root, "errors"), *warnings = map_get(root, "warnings"),
                             *other = map_get(root, "metrics");
        for (int i = 0; errors && errors->kind == CDPR_YAML_MAP && i < errors->n; ++i)
            metric_add(&m, errors->keys[i].text, "", num(&errors->vals[i]), SWEEP_M_ERROR);
        if (warnings) metric_add(&m, "warnings", "", num(warnings), SWEEP_M_WARNINGS);
        for (int i = 0; other && other->kind == CDPR_YAML_MAP && i < other->n; ++i)
            metric_add(&m, other->keys[i].text, "", num(&other->vals[i]), SWEEP_M_OTHER);
        const cdpr_yaml_node *timing = map_get(root, "timing");
        r->wall_time = num(map_get(timing, "wall_time_s"));
        r->cpu_time = num(map_get(timing, "cpu_time_s"));
        r->sim_time = num(map_get(timing, "simulated_time_s"));
        r->rank = (int)num(map_get(timing, "rank"));
        r->n = m.n;
        r->names = m.names;
        r->values = m.values;
        r->klass = m.klass;
        if (m.nomem || !r->message) {
            sweep_record_free(r);
            snprintf(err, err_size, "out of memory");
            rc = -1;
        }
    }
    cdpr_yaml_free(root);
    return rc;
}

void sweep_record_free(sweep_record *r)
{
    for (int i = 0; i < r->n; ++i) free(r->names[i]);
    free(r->names);
    free(r->values);
    free(r->klass);
    free(r->message);
    memset(r, 0, sizeof *r);
}

int sweep_record_exists(const sweep_spec *spec, const char *dir, long index)
{
    char path[4096], err[128];
    sweep_path(spec, dir, index, "json", path, sizeof path);
    if (access(path, F_OK) != 0) return 0;
    size_t len;
    char *text = sweep_read_file(path, 1 << 20, &len, err, sizeof err);
    if (!text) return 0;
    sweep_record r;
    int ok = sweep_record_parse(spec, index, text, len, &r, err, sizeof err) == 0;
    if (ok) sweep_record_free(&r);
    free(text);
    return ok;
}

int sweep_record_store(const sweep_spec *spec, const char *dir, long index, const char *text)
{
    char path[4096], tmp[4200], marker[4096];
    sweep_path(spec, dir, index, "json", path, sizeof path);
    sweep_path(spec, dir, index, "start", marker, sizeof marker);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) return -1;
    size_t n = strlen(text);
    int rc = fwrite(text, 1, n, f) == n ? 0 : -1;
    if (fclose(f) != 0) rc = -1;
    if (rc == 0 && rename(tmp, path) != 0) rc = -1;
    if (rc != 0) {
        unlink(tmp);
        return -1;
    }
    unlink(marker);
    return 0;
}

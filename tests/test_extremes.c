/* test_extremes.c — every numeric key of the scenario schema, set to extreme values, gets a clear answer
 * in bounded time.
 *
 * The keys come from the schema itself (cdpr_scenario_keys on a loaded example, so list entries such as
 * robot.cables[8].E and trajectory.waypoints[2] are included). Each value is given to the cdpr command
 * as `--set KEY=VALUE` in a child process with a time limit, and the answer must be one of
 *   - a run (`cdpr run`, capped at a short simulated time) that exits 0 and writes only finite numbers;
 *   - a refusal, exit 2, where every line reads `--set:1:COL: KEY...: message` (blaming the key that was
 *     set, at its position), no message holds a NaN or an infinity, and the output directory was not
 *     created.
 * A hang, a crash, a numerical failure (exit 1), a non-finite number in the results or a blame on
 * another key fails the test. Keys that set the length of the run (simulation.duration, the
 * trajectory's and the wind's) are also tried uncapped with `cdpr check`, whose set-up must answer in
 * the same time.
 */
#define _DEFAULT_SOURCE /* wait4 */
#include "cdpr_test.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cdpr/scenario.h"

#if defined(__SANITIZE_ADDRESS__)
#define SLOWDOWN 6.0 /* a sanitizer build runs several times slower */
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SLOWDOWN 6.0
#endif
#endif
#ifndef SLOWDOWN
#define SLOWDOWN 1.0
#endif

/** The answer must come within this many seconds of the child's processor time (times SLOWDOWN): processor time,
 *  not wall time, so that a machine shared with other jobs does not make the test fail; a child that has not
 *  answered after KILL_S seconds of wall time has hung, and is killed. */
#define LIMIT_S 2.0
#define KILL_S 30.0
/** Simulated time of the capped runs, s; and the wind record (its shortest period), which is synthesised at set-up. */
#define CAP "simulation.duration=0.05"
#define CAP_WIND "wind.duration=1"
#define JOBS 2

/* Huge, tiny, zero of both signs, the largest and the smallest double, the largest integers (which pass for
 * plausible magnitudes where 1e300 is refused at once). */
static const char *const NUMBERS[] = {"1e300", "-1e300", "1e-300", "-1e-300", "0", "-0", "1.7976931348623157e308",
                                      "4.9e-324", "2147483647", "-2147483648", "9223372036854775807"};
/* The second and later entries of a list (robot.cables[2] ...) are tried with fewer values. */
static const char *const SOME_NUMBERS[] = {"1e300", "-1e300", "1e-300", "0", "9223372036854775807"};
/* Text the loader must refuse as not finite. */
static const char *const NONFINITE[] = {".nan", "-1e999"};
static const char *const INTEGERS[] = {"2147483647", "-2147483648", "0", "-0", "-1", "9223372036854775807",
                                       "-9223372036854775808", "1e300"};
static const char *const SEEDS[] = {"0", "18446744073709551615", "18446744073709551616", "-1"};
#define COUNT(a) ((int)(sizeof(a) / sizeof(a)[0]))

typedef struct xkey {
    char path[256];
    cdpr_key_type type;
    int n;
    double value[9];
    int has_value;
    int given;
} xkey;

typedef struct keylist {
    xkey *k;
    int n, cap;
} keylist;

typedef struct xcase {
    char key[256];     /* the key set (the refusal must name it or a part of it) */
    char set[1400];    /* KEY=VALUE */
    int check_only;    /* cdpr check, uncapped */
    int nonfinite;     /* the value is a NaN/infinity text (messages may quote it) */
} xcase;

typedef struct caselist {
    xcase *c;
    int n, cap;
} caselist;

static void on_key(void *user, const cdpr_key_info *k)
{
    keylist *l = user;
    if (k->type == CDPR_KEY_BOOL || k->type == CDPR_KEY_CHOICE || k->type == CDPR_KEY_NAME) return;
    if (l->n == l->cap) {
        l->cap = l->cap ? 2 * l->cap : 256;
        l->k = realloc(l->k, (size_t)l->cap * sizeof *l->k);
        assert_non_null(l->k);
    }
    xkey *x = &l->k[l->n++];
    memset(x, 0, sizeof *x);
    snprintf(x->path, sizeof x->path, "%s", k->path);
    x->type = k->type;
    x->n = k->n;
    x->given = k->given;
    if (k->value && k->n <= 9) {
        memcpy(x->value, k->value, (size_t)k->n * sizeof(double));
        x->has_value = 1;
    }
}

static void add_case(caselist *l, const char *key, const char *set, int check_only, int nonfinite)
{
    if (l->n == l->cap) {
        l->cap = l->cap ? 2 * l->cap : 1024;
        l->c = realloc(l->c, (size_t)l->cap * sizeof *l->c);
        assert_non_null(l->c);
    }
    xcase *c = &l->c[l->n++];
    snprintf(c->key, sizeof c->key, "%s", key);
    snprintf(c->set, sizeof c->set, "%s", set);
    c->check_only = check_only;
    c->nonfinite = nonfinite;
}

/* A list of n numbers with component j replaced by text; a matrix is written as 3 rows. */
static void vector_text(const xkey *k, int j, const char *text, char *out, size_t size)
{
    size_t len = (size_t)snprintf(out, size, "[");
    for (int i = 0; i < k->n && len < size; ++i) {
        const char *sep = i == 0 ? "" : ", ";
        if (k->type == CDPR_KEY_MATRIX) sep = i == 0 ? "[" : (i % 3 == 0 ? "], [" : ", ");
        if (i == j) len += (size_t)snprintf(out + len, size - len, "%s%s", sep, text);
        else len += (size_t)snprintf(out + len, size - len, "%s%.17g", sep, k->has_value ? k->value[i] : 0.0);
    }
    if (len < size) snprintf(out + len, size - len, "%s]", k->type == CDPR_KEY_MATRIX ? "]" : "");
}

/* Keys whose value sets how long the run or its tables are: tried uncapped too. */
static int sets_length(const char *path)
{
    static const char *const prefixes[] = {"simulation.duration", "simulation.rest_table_rate", "trajectory.radius",
                                           "trajectory.z_amplitude", "trajectory.laps", "trajectory.waypoints",
                                           "trajectory.blend_radius", "trajectory.max_", "trajectory.hold_",
                                           "wind.duration", "wind.cutoff_hz", "output.rate"};
    for (int i = 0; i < COUNT(prefixes); ++i)
        if (strncmp(path, prefixes[i], strlen(prefixes[i])) == 0) return 1;
    return 0;
}

/* A key of the same kind as one already tried (robot.cables[3].E is like robot.cables[2].E): the
 * second example file only adds the kinds the first did not have. */
static void pattern(const char *path, char *out, size_t size)
{
    size_t j = 0;
    for (const char *p = path; *p && j + 1 < size; ++p) {
        out[j++] = *p;
        if (*p == '[') {
            while (p[1] && p[1] != ']') ++p;
        }
    }
    out[j] = '\0';
}

/* A second or later entry of a list: "[2]" ... anywhere in the path. */
static int later_entry(const char *path)
{
    for (const char *p = strchr(path, '['); p; p = strchr(p + 1, '['))
        if (!(p[1] == '1' && p[2] == ']')) return 1;
    return 0;
}

static void cases_for_key(caselist *l, const xkey *k)
{
    char set[1400], v[900];
    /* a sanitizer build, several times slower, tries every key with the shorter list of values */
    int check = sets_length(k->path) && (SLOWDOWN == 1.0 || strcmp(k->path, "simulation.duration") == 0);
    int later = later_entry(k->path) || SLOWDOWN > 1.0;
    const char *const *numbers = later ? SOME_NUMBERS : NUMBERS;
    int n_numbers = later ? COUNT(SOME_NUMBERS) : COUNT(NUMBERS);
    switch (k->type) {
    case CDPR_KEY_NUMBER:
        for (int i = 0; i < n_numbers; ++i) {
            snprintf(set, sizeof set, "%s=%s", k->path, numbers[i]);
            add_case(l, k->path, set, 0, 0);
            if (check) add_case(l, k->path, set, 1, 0);
        }
        for (int i = 0; i < COUNT(NONFINITE) && !later; ++i) {
            snprintf(set, sizeof set, "%s=%s", k->path, NONFINITE[i]);
            add_case(l, k->path, set, 0, 1);
        }
        break;
    case CDPR_KEY_INTEGER:
        for (int i = 0; i < COUNT(INTEGERS); ++i) {
            snprintf(set, sizeof set, "%s=%s", k->path, INTEGERS[i]);
            add_case(l, k->path, set, 0, 0);
            if (check) add_case(l, k->path, set, 1, 0);
        }
        break;
    case CDPR_KEY_SEED:
        for (int i = 0; i < COUNT(SEEDS); ++i) {
            snprintf(set, sizeof set, "%s=%s", k->path, SEEDS[i]);
            add_case(l, k->path, set, 0, 0);
        }
        break;
    case CDPR_KEY_VECTOR:
    case CDPR_KEY_MATRIX:
        for (int j = 0; j < k->n; ++j) {
            for (int i = 0; i < n_numbers; ++i) {
                vector_text(k, j, numbers[i], v, sizeof v);
                snprintf(set, sizeof set, "%s=%s", k->path, v);
                add_case(l, k->path, set, 0, 0);
                if (check) add_case(l, k->path, set, 1, 0);
            }
            if (j == 0 && !later) {
                vector_text(k, j, ".nan", v, sizeof v);
                snprintf(set, sizeof set, "%s=%s", k->path, v);
                add_case(l, k->path, set, 0, 1);
            }
        }
        break;
    default: break;
    }
}

/* ---- running the cases ---- */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct slot {
    pid_t pid;
    int index;
    double t0;
    char dir[512], out[512], err[512];
} slot;

typedef struct results {
    int failures, printed, ok, refused;
    double slowest;
    char slowest_set[1500];
} results;

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (n + 1 >= cap) buf = realloc(buf, cap *= 2);
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) break;
    }
    buf[n] = '\0';
    fclose(f);
    return buf;
}

/* A NaN or an infinity written by printf ("nan", "-nan", "inf", "infinity", any case) as a word. */
static int has_nonfinite_word(const char *s)
{
    for (const char *p = s; *p; ++p) {
        if (p > s && (isalnum((unsigned char)p[-1]) || p[-1] == '_')) continue;
        int n = 0;
        if (!strncasecmp(p, "nan", 3)) n = 3;
        else if (!strncasecmp(p, "infinity", 8)) n = 8;
        else if (!strncasecmp(p, "inf", 3)) n = 3;
        if (n && !isalnum((unsigned char)p[n]) && p[n] != '_') return 1;
    }
    return 0;
}

static void report(results *r, const xcase *c, const char *what, const char *detail)
{
    r->failures++;
    const char *all = getenv("CDPR_EXTREMES_ALL"); /* print every failure, not only the first 150 */
    if (r->printed++ >= 150 && !(all && all[0])) return;
    printf("FAIL --set %s%s: %s\n", c->set, c->check_only ? " (cdpr check, uncapped)" : "", what);
    if (detail && detail[0]) {
        char line[400];
        snprintf(line, sizeof line, "%s", detail);
        char *nl = strchr(line, '\n');
        if (nl && nl[1]) nl[1] = '\0';
        printf("    %s%s", line, line[strlen(line) - 1] == '\n' ? "" : "\n");
    }
}

/* Does the diagnostic line blame the key set, at its --set position? A key that must come with it and is
 * missing ("simulation.initial_state.pose: missing required key" for a twist alone) is named as the missing key. */
static int blames_key(const char *line, const char *key)
{
    if (strncmp(line, "--set:1:", 8) != 0) return 0;
    const char *p = line + 8;
    while (isdigit((unsigned char)*p)) ++p;
    if (strncmp(p, ": ", 2) != 0) return 0;
    p += 2;
    size_t n = strlen(key);
    if (strncmp(p, key, n) == 0 && (p[n] == ':' || p[n] == '.' || p[n] == '[')) return 1;
    const char *dot = strrchr(key, '.'), *colon = strchr(p, ':');
    size_t parent = dot ? (size_t)(dot - key) + 1 : 0;
    return dot && colon && strncmp(p, key, parent) == 0 && !memchr(p + parent, '.', (size_t)(colon - p) - parent) &&
           strncmp(colon, ": missing required key", 22) == 0;
}

static int file_exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

static void remove_run_dir(const char *dir)
{
    static const char *const names[] = {"timeseries.csv", "summary.json", "resolved.yaml", "error.txt",
                                        "timeseries.csv.partial", ".cdpr-output", ".summary.json.tmp",
                                        ".resolved.yaml.tmp"};
    char p[600];
    for (int i = 0; i < COUNT(names); ++i) {
        snprintf(p, sizeof p, "%s/%s", dir, names[i]);
        unlink(p);
    }
    rmdir(dir);
}

static void judge(results *r, const xcase *c, const slot *s, int status, double elapsed, double wall)
{
    double limit = LIMIT_S * SLOWDOWN;
    char *out = read_all(s->out), *err = read_all(s->err);
    if (!out) out = calloc(1, 1);
    if (!err) err = calloc(1, 1);
    if (elapsed > r->slowest) {
        r->slowest = elapsed;
        snprintf(r->slowest_set, sizeof r->slowest_set, "%s%s", c->set, c->check_only ? " (check)" : "");
    }
    char msg[200];
    if (WIFSIGNALED(status)) {
        snprintf(msg, sizeof msg, "%s after %.2f s", WTERMSIG(status) == SIGKILL ? "no answer (killed)" : "crashed",
                 wall);
        report(r, c, msg, err);
    } else if (elapsed > limit) {
        snprintf(msg, sizeof msg, "answered after %.2f s of processor time (limit %.1f s)", elapsed, limit);
        report(r, c, msg, err);
    } else if (WEXITSTATUS(status) == 0) {
        r->ok++;
        if (has_nonfinite_word(out)) report(r, c, "a non-finite number on stdout", out);
        if (!c->check_only) {
            char p[600];
            snprintf(p, sizeof p, "%s/timeseries.csv", s->dir);
            char *csv = read_all(p);
            if (!csv) report(r, c, "exit 0 without timeseries.csv", err);
            else if (has_nonfinite_word(strchr(csv, '\n') ? strchr(csv, '\n') : csv))
                report(r, c, "a non-finite number in timeseries.csv", NULL);
            free(csv);
            snprintf(p, sizeof p, "%s/summary.json", s->dir);
            char *js = read_all(p);
            if (js && has_nonfinite_word(js)) report(r, c, "a non-finite number in summary.json", NULL);
            free(js);
        }
    } else if (WEXITSTATUS(status) == 2) {
        r->refused++;
        if (!c->check_only && file_exists(s->dir)) report(r, c, "refused, but the output directory was created", NULL);
        if (!err[0]) report(r, c, "exit 2 without a message", NULL);
        for (char *line = err; line && *line;) {
            char *nl = strchr(line, '\n');
            if (nl) *nl = '\0';
            if (!blames_key(line, c->key)) report(r, c, "the message does not blame the key at its --set position", line);
            else if (!c->nonfinite && has_nonfinite_word(line)) report(r, c, "a NaN or infinity in the message", line);
            line = nl ? nl + 1 : NULL;
        }
    } else {
        snprintf(msg, sizeof msg, "exit status %d", WEXITSTATUS(status));
        report(r, c, msg, err);
    }
    free(out);
    free(err);
}

static pid_t start(const xcase *c, const char *file, slot *s)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int o = open(s->out, O_WRONLY | O_CREAT | O_TRUNC, 0644), e = open(s->err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (o < 0 || e < 0) _exit(99);
        dup2(o, 1);
        dup2(e, 2);
        int in = open("/dev/null", O_RDONLY);
        if (in >= 0) dup2(in, 0);
        if (c->check_only)
            execl(CDPR_CLI_PATH, CDPR_CLI_PATH, "check", file, "--set", c->set, (char *)NULL);
        else if (strcmp(c->key, "wind.duration") == 0)
            execl(CDPR_CLI_PATH, CDPR_CLI_PATH, "run", file, "-o", s->dir, "--quiet", "--set", c->set, "--set", CAP,
                  (char *)NULL);
        else
            execl(CDPR_CLI_PATH, CDPR_CLI_PATH, "run", file, "-o", s->dir, "--quiet", "--set", c->set, "--set", CAP,
                  "--set", CAP_WIND, (char *)NULL);
        _exit(98);
    }
    return pid;
}

static void run_cases(const caselist *l, const char *file, const char *tmp, results *r)
{
    slot slots[JOBS];
    memset(slots, 0, sizeof slots);
    int next = 0, running = 0;
    double kill_after = KILL_S * SLOWDOWN;
    while (next < l->n || running > 0) {
        for (int j = 0; j < JOBS && next < l->n; ++j) {
            if (slots[j].pid) continue;
            slot *s = &slots[j];
            s->index = next;
            snprintf(s->dir, sizeof s->dir, "%s/run%d", tmp, j);
            snprintf(s->out, sizeof s->out, "%s/out%d", tmp, j);
            snprintf(s->err, sizeof s->err, "%s/err%d", tmp, j);
            remove_run_dir(s->dir);
            s->t0 = now_s();
            s->pid = start(&l->c[next], file, s);
            next++;
            running++;
        }
        int status;
        struct rusage ru;
        pid_t pid = wait4(-1, &status, WNOHANG, &ru);
        if (pid == 0) {
            struct timespec ms = {0, 1000000};
            nanosleep(&ms, NULL);
            for (int j = 0; j < JOBS; ++j)
                if (slots[j].pid && now_s() - slots[j].t0 > kill_after) kill(slots[j].pid, SIGKILL);
            continue;
        }
        if (pid < 0) break;
        for (int j = 0; j < JOBS; ++j) {
            if (slots[j].pid != pid) continue;
            double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
                         1e-6 * (double)ru.ru_stime.tv_usec;
            judge(r, &l->c[slots[j].index], &slots[j], status, cpu, now_s() - slots[j].t0);
            remove_run_dir(slots[j].dir);
            slots[j].pid = 0;
            running--;
        }
    }
}

/* ---- the tests ---- */

typedef struct seen {
    char (*p)[256];
    int n, cap;
} seen;

static int seen_add(seen *s, const char *path, int given)
{
    char pat[256];
    pattern(path, pat, sizeof pat - 2);
    strcat(pat, given ? "+" : "-"); /* a key written in the file is another case than a default */
    for (int i = 0; i < s->n; ++i)
        if (strcmp(s->p[i], pat) == 0) return 0;
    if (s->n == s->cap) {
        s->cap = s->cap ? 2 * s->cap : 256;
        s->p = realloc(s->p, (size_t)s->cap * sizeof *s->p);
    }
    snprintf(s->p[s->n++], 256, "%s", pat);
    return 1;
}

static seen g_seen;

static void sweep(const char *name, int only_new_kinds)
{
    char file[512];
    snprintf(file, sizeof file, "%s/examples/%s", CDPR_SOURCE_DIR, name);
    cdpr_scenario sc;
    assert_int_equal(cdpr_scenario_load_file(file, NULL, 0, &sc, NULL, NULL), CDPR_OK);
    keylist keys = {NULL, 0, 0};
    int all = cdpr_scenario_keys(&sc, on_key, &keys);
    cdpr_scenario_free(&sc);
    caselist cases = {NULL, 0, 0};
    int tried = 0;
    const char *only = getenv("CDPR_EXTREMES_ONLY"); /* a key prefix: try only those keys (while debugging) */
    for (int i = 0; i < keys.n; ++i) {
        int is_new = seen_add(&g_seen, keys.k[i].path, keys.k[i].given);
        if (only_new_kinds && !is_new) continue;
        if (only && strncmp(keys.k[i].path, only, strlen(only)) != 0) continue;
        cases_for_key(&cases, &keys.k[i]);
        tried++;
    }
    char tmp[] = "/tmp/cdpr_extremes_XXXXXX";
    assert_non_null(mkdtemp(tmp));
    results r;
    memset(&r, 0, sizeof r);
    double t0 = now_s();
    run_cases(&cases, file, tmp, &r);
    char p[600];
    for (int j = 0; j < JOBS; ++j) {
        snprintf(p, sizeof p, "%s/out%d", tmp, j);
        unlink(p);
        snprintf(p, sizeof p, "%s/err%d", tmp, j);
        unlink(p);
    }
    rmdir(tmp);
    printf("%s: %d keys in the schema walk, %d numeric keys tried, %d cases: %d runs, %d refusals, %d failures; "
           "slowest %.3f s (--set %s); %.1f s in all\n",
           name, all, tried, cases.n, r.ok, r.refused, r.failures, r.slowest, r.slowest_set, now_s() - t0);
    free(keys.k);
    free(cases.c);
    assert_int_equal(r.failures, 0);
}

static void test_paper_keys(void **state)
{
    (void)state;
    sweep("paper.yaml", 0);
}

static void test_small_robot_keys(void **state)
{
    (void)state;
    sweep("small.yaml", 1); /* polyline waypoints, fixed anchors, a box */
}

/* The walk sees every key of the schema: each section, list entries expanded for the scenario. */
static void test_walk_covers_the_schema(void **state)
{
    (void)state;
    char file[512];
    snprintf(file, sizeof file, "%s/examples/paper.yaml", CDPR_SOURCE_DIR);
    cdpr_scenario sc;
    assert_int_equal(cdpr_scenario_load_file(file, NULL, 0, &sc, NULL, NULL), CDPR_OK);
    keylist keys = {NULL, 0, 0};
    cdpr_scenario_keys(&sc, on_key, &keys);
    const char *const expect[] = {"robot.gravity", "robot.towers[4].height", "robot.towers[1].outer_diameter",
                                  "robot.cables[8].E", "robot.cables[1].diameter", "robot.platform.inertia",
                                  "robot.platform.shape.radius", "robot.platform.shape.size", "robot.cable_defaults.E",
                                  "trajectory.radius_x", "simulation.initial_state.twist", "simulation.pretension.upper",
                                  "output.rate", "damper.stiffness", "sensors.imu.sigma", "sensors.seed",
                                  "control.vertical_pid.kp", "control.estimator.max_iterations", "wind.cutoff_hz",
                                  "filter.vertical.channel1.cutoff", "filter.attitude.weights"};
    for (int i = 0; i < COUNT(expect); ++i) {
        int found = -1;
        for (int k = 0; k < keys.n && found < 0; ++k)
            if (strcmp(keys.k[k].path, expect[i]) == 0) found = k;
        if (found < 0) fail_msg("the walk misses %s", expect[i]);
    }
    for (int k = 0; k < keys.n; ++k) {
        if (strcmp(keys.k[k].path, "robot.cables[3].height") == 0) {
            assert_true(keys.k[k].has_value);
            assert_true(keys.k[k].value[0] == 15.0);
        }
        if (strcmp(keys.k[k].path, "robot.cables[1].tower") == 0) assert_int_equal(keys.k[k].type, CDPR_KEY_INTEGER);
        if (strcmp(keys.k[k].path, "robot.platform.inertia") == 0) {
            assert_int_equal(keys.k[k].n, 9);
            assert_near(keys.k[k].value[8], 0.5 * 350 * 0.4 * 0.4, 1e-9); /* cylinder J_zz = m r^2 / 2 */
        }
    }
    free(keys.k);
    cdpr_scenario_free(&sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_walk_covers_the_schema),
        cmocka_unit_test(test_paper_keys),
        cmocka_unit_test(test_small_robot_keys),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(g_seen.p);
    return rc;
}

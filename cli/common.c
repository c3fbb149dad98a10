/* common.c — diagnostics, loading, output directories, signals for the cdpr command. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

volatile sig_atomic_t cli_stop_signal = 0;

static void on_signal(int sig) { cli_stop_signal = sig; }

/* A signal ignored on entry stays ignored: a shell starts background jobs with SIGINT ignored so that
 * Ctrl-C does not reach them, and nohup does the same with SIGHUP; catching it would undo that. */
static void catch_unless_ignored(int sig, const struct sigaction *sa)
{
    struct sigaction old;
    if (sigaction(sig, NULL, &old) == 0 && !(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) return;
    sigaction(sig, sa, NULL);
}

void cli_install_signal_handlers(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    catch_unless_ignored(SIGINT, &sa);
    catch_unless_ignored(SIGTERM, &sa);
}

int cli_exit_for_signal(int sig) { return sig == SIGTERM ? CLI_SIGTERM : CLI_SIGINT; }

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_stderr_is_tty(void) { return isatty(2); }

void cli_print_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    cli_diag *d = user;
    if (d) d->count++;
    if (line > 0)
        fprintf(stderr, "%s:%d:%d: %s%s%s\n", file, line, col, path ? path : "", path && path[0] ? ": " : "", message);
    else
        fprintf(stderr, "%s: %s%s%s\n", file, path ? path : "", path && path[0] ? ": " : "", message);
}

void cli_print_issue(void *user, const char *path, const char *message)
{
    cli_diag *d = user;
    int line = 0, col = 0;
    const char *file = "<input>";
    if (d && d->sc) {
        file = d->sc->source ? d->sc->source : file;
        const char *where = NULL;
        cdpr_scenario_locate_in(d->sc, path, &where, &line, &col);
        if (where) file = where;
    }
    cli_print_diag(user, file, line, col, path, message);
}

int cli_load_scenario(const char *path, const char *const *sets, int n_sets, cdpr_scenario *sc)
{
    cli_diag d = {0, NULL};
    cdpr_status st;
    if (path) {
        st = cdpr_scenario_load_file(path, sets, n_sets, sc, cli_print_diag, &d);
    } else {
        const char *text = cdpr_paper_scenario_yaml();
        st = cdpr_scenario_load_string("<embedded paper scenario>", text, strlen(text), sets, n_sets, sc, cli_print_diag, &d);
    }
    if (st == CDPR_OK) return CLI_OK;
    if (st == CDPR_ERR_IO && d.count == 0) fprintf(stderr, "%s: cannot read the file: %s\n", path, strerror(errno));
    return CLI_BAD_INPUT;
}

int cli_build_world(const cdpr_scenario *sc, cli_world *w)
{
    cli_diag d = {0, sc};
    cdpr_scenario_world sw;
    memset(w, 0, sizeof *w);
    cdpr_status st = cdpr_scenario_setup(sc, 0, &sw, cli_print_diag, &d);
    if (st != CDPR_OK) return st == CDPR_ERR_INPUT ? CLI_BAD_INPUT : CLI_FAILED;
    w->model = sw.model;
    w->nominal = sw.nominal;
    w->traj = sw.traj;
    return CLI_OK;
}

/* ---- loading and setting up, with every problem blamed on the key the user gave ---- */

/* One diagnostic kept until it is known whom to blame. */
typedef struct kept_diag {
    char *file, *path, *msg;
    int line, col;
} kept_diag;

typedef struct diag_list {
    kept_diag *d;
    int n, cap;
} diag_list;

static char *dup_str(const char *s)
{
    size_t n = strlen(s ? s : "") + 1;
    char *p = malloc(n);
    if (p) memcpy(p, s ? s : "", n);
    return p;
}

static void keep_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    diag_list *l = user;
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 16;
        kept_diag *d = realloc(l->d, (size_t)cap * sizeof *d);
        if (!d) return;
        l->d = d;
        l->cap = cap;
    }
    kept_diag *k = &l->d[l->n++];
    k->file = dup_str(file);
    k->path = dup_str(path);
    k->msg = dup_str(message);
    k->line = line;
    k->col = col;
}

static void free_diags(diag_list *l)
{
    for (int i = 0; i < l->n; ++i) {
        free(l->d[i].file);
        free(l->d[i].path);
        free(l->d[i].msg);
    }
    free(l->d);
    memset(l, 0, sizeof *l);
}

/* Loads (embedded scenario when path is NULL) and sets up; collects the problems into l. */
static cdpr_status load_and_setup(const char *path, const char *const *sets, int n_sets, int with_sim, cdpr_scenario *sc,
                                  cdpr_scenario_world *w, diag_list *l)
{
    cdpr_status st;
    memset(w, 0, sizeof *w);
    if (path) {
        st = cdpr_scenario_load_file(path, sets, n_sets, sc, keep_diag, l);
    } else {
        const char *text = cdpr_paper_scenario_yaml();
        st = cdpr_scenario_load_string("<embedded paper scenario>", text, strlen(text), sets, n_sets, sc, keep_diag, l);
    }
    if (st != CDPR_OK) return st;
    st = cdpr_scenario_setup(sc, with_sim, w, keep_diag, l);
    if (st != CDPR_OK) cdpr_scenario_free(sc);
    return st;
}

/* a and b name the same value or one lies inside the other ("a.b" and "a.b[2]"). */
static int related(const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b), n = na < nb ? na : nb;
    if (strncmp(a, b, n) != 0) return 0;
    char next = na < nb ? b[n] : a[n];
    return next == '\0' || next == '.' || next == '[';
}

/* path is key or lies inside it ("a.b[2]" in "a.b"). */
static int inside(const char *path, const char *key)
{
    size_t n = strlen(key);
    return strncmp(path, key, n) == 0 && (path[n] == '\0' || path[n] == '.' || path[n] == '[');
}

/* The KEY of override "KEY=VALUE" (into out) and the column of its value. */
static int override_key(const char *set, char *out, size_t size)
{
    const char *eq = strchr(set, '=');
    size_t n = eq ? (size_t)(eq - set) : strlen(set);
    while (n > 0 && set[n - 1] == ' ') --n;
    snprintf(out, size, "%.*s", (int)n, set);
    return eq ? (int)(eq - set) + 2 : 1;
}

/* The problems of the scenario with every override but one (skip), computed once per skip. */
typedef struct trial_cache {
    diag_list *runs; /* n_sets entries; runs[j] valid when done[j] */
    int *done;
} trial_cache;

static int problem_without(const char *file, const char *const *sets, int n_sets, int skip, int with_sim,
                           trial_cache *c, const char *path)
{
    if (!c->done[skip]) {
        const char **rest = calloc((size_t)n_sets, sizeof *rest);
        int n = 0;
        for (int j = 0; rest && j < n_sets; ++j)
            if (j != skip) rest[n++] = sets[j];
        cdpr_scenario sc;
        cdpr_scenario_world w;
        if (rest && load_and_setup(file, rest, n, with_sim, &sc, &w, &c->runs[skip]) == CDPR_OK) {
            cdpr_scenario_world_free(&w);
            cdpr_scenario_free(&sc);
        }
        free(rest);
        c->done[skip] = 1;
    }
    const diag_list *l = &c->runs[skip];
    for (int i = 0; i < l->n; ++i)
        if (related(l->d[i].path, path)) return 1;
    return 0;
}

/* A problem at a key the overrides did not set comes from the override without which it goes away (tried in
 * order; without any of them in turn it stays: it is the file's own, or several overrides make it together, and
 * it stays where it is). It is reported at that override, as "with this value, <key>: <message>", unless the
 * override's key has a problem of its own: that is the cause, and the consequence is not repeated. */
static void blame_overrides(const char *file, const char *const *sets, int n_sets, int with_sim, diag_list *l)
{
    char key[256];
    int *culprit = calloc((size_t)l->n, sizeof *culprit);
    trial_cache c = {calloc((size_t)n_sets, sizeof(diag_list)), calloc((size_t)n_sets, sizeof(int))};
    if (!culprit || !c.runs || !c.done) {
        free(culprit);
        free(c.runs);
        free(c.done);
        return;
    }
    for (int i = 0; i < l->n; ++i) {
        kept_diag *d = &l->d[i];
        if (strcmp(d->file, "--set") == 0) continue; /* at an override already */
        int under_override = 0;
        for (int k = 0; k < n_sets && !under_override; ++k) {
            override_key(sets[k], key, sizeof key);
            under_override = inside(d->path, key);
        }
        if (under_override) continue;
        for (int j = 0; j < n_sets && !culprit[i]; ++j)
            if (!problem_without(file, sets, n_sets, j, with_sim, &c, d->path)) culprit[i] = j + 1;
    }
    for (int j = 0; j < n_sets; ++j) free_diags(&c.runs[j]);
    free(c.runs);
    free(c.done);
    for (int i = 0; i < l->n; ++i) {
        if (!culprit[i]) continue;
        kept_diag *d = &l->d[i];
        int col = override_key(sets[culprit[i] - 1], key, sizeof key);
        int direct = 0;
        for (int j = 0; j < l->n && !direct; ++j)
            direct = !culprit[j] && strcmp(l->d[j].file, "--set") == 0 && l->d[j].line == culprit[i] && inside(l->d[j].path, key);
        char msg[1024];
        const char *dot = strchr(d->path, '.');
        if (dot) snprintf(msg, sizeof msg, "with this value, %s: %s", d->path, d->msg);
        else snprintf(msg, sizeof msg, "with this value, %s", d->msg);
        free(d->file);
        free(d->path);
        free(d->msg);
        d->file = dup_str("--set");
        d->path = dup_str(key);
        d->msg = direct ? NULL : dup_str(msg);
        d->line = culprit[i];
        d->col = col;
    }
    /* the same message twice at one key (several cables with one cause) is said once */
    for (int i = 0; i < l->n; ++i)
        for (int j = 0; j < i && l->d[i].msg; ++j)
            if (l->d[j].msg && strcmp(l->d[j].path, l->d[i].path) == 0 && strcmp(l->d[j].msg, l->d[i].msg) == 0) {
                free(l->d[i].msg);
                l->d[i].msg = NULL;
            }
    free(culprit);
}

int cli_prepare(const char *path, const char *const *sets, int n_sets, int with_sim, cdpr_scenario *sc,
                cdpr_scenario_world *w)
{
    diag_list l = {NULL, 0, 0};
    cdpr_status st = load_and_setup(path, sets, n_sets, with_sim, sc, w, &l);
    if (st == CDPR_OK) {
        free_diags(&l);
        return CLI_OK;
    }
    if (st == CDPR_ERR_IO && l.n == 0) fprintf(stderr, "%s: cannot read the file: %s\n", path, strerror(errno));
    if (st != CDPR_ERR_IO && n_sets > 0) blame_overrides(path, sets, n_sets, with_sim, &l);
    for (int i = 0; i < l.n; ++i)
        if (l.d[i].msg) cli_print_diag(NULL, l.d[i].file, l.d[i].line, l.d[i].col, l.d[i].path, l.d[i].msg);
    free_diags(&l);
    return st == CDPR_ERR_NOMEM ? CLI_FAILED : CLI_BAD_INPUT;
}

void cli_free_world(cli_world *w)
{
    cdpr_trajectory_destroy(w->traj);
    cdpr_model_destroy(w->model);
    cdpr_model_destroy(w->nominal);
    memset(w, 0, sizeof *w);
}

/* ---- output directories ---- */

#define CLI_MARKER ".cdpr-output"

/* Files a run writes (with the temporaries of cli_write_file_atomic); only these are ever removed, and
 * only from a directory that holds the marker, i.e. where cdpr wrote them. */
static const char *const own_files[] = {"timeseries.csv", "summary.json", "resolved.yaml", "error.txt",
                                        "timeseries.csv.partial", ".summary.json.tmp", ".resolved.yaml.tmp",
                                        "timeseries.npy", "timeseries.npy.partial", "replay.html", ".replay.html.tmp",
                                        CLI_MARKER};

static int mkdir_p(const char *dir)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; ++p) {
        if (*p == '/') {
            *p = 0;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            *p = '/';
        }
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
    return 0;
}

int cli_prepare_output_dir(const char *dir, int force)
{
    struct stat st;
    char path[4096];
    int ours = 0;
    if (stat(dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode)) {
            fprintf(stderr, "%s: exists and is not a directory\n", dir);
            return CLI_BAD_INPUT;
        }
        snprintf(path, sizeof path, "%s/%s", dir, CLI_MARKER);
        ours = access(path, F_OK) == 0;
        int empty = 1;
        DIR *d = opendir(dir);
        if (d) {
            struct dirent *e;
            while ((e = readdir(d)))
                if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) { empty = 0; break; }
            closedir(d);
        }
        if (!empty && !ours && !force) {
            fprintf(stderr, "%s: the directory is not empty and holds no previous cdpr output; "
                            "choose another with -o, or pass --force\n", dir);
            return CLI_BAD_INPUT;
        }
    } else if (mkdir_p(dir) != 0) {
        fprintf(stderr, "%s: cannot create the directory: %s\n", dir, strerror(errno));
        return CLI_BAD_INPUT;
    }
    /* a previous output: remove its results so that none of them can pass for this run's. A directory
     * taken with --force keeps every file; those named like a result are replaced when the run writes
     * them. */
    for (size_t k = 0; ours && k < sizeof own_files / sizeof own_files[0]; ++k) {
        snprintf(path, sizeof path, "%s/%s", dir, own_files[k]);
        unlink(path);
    }
    snprintf(path, sizeof path, "%s/%s", dir, CLI_MARKER);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "%s: cannot write in the directory: %s\n", dir, strerror(errno));
        return CLI_BAD_INPUT;
    }
    fputs("This directory holds the output of the cdpr command; cdpr may overwrite the files it wrote here.\n", f);
    fclose(f);
    return CLI_OK;
}

int cli_write_file_atomic(const char *dir, const char *name, int (*writer)(FILE *, const void *), const void *ctx)
{
    char tmp[4096], fin[4096];
    snprintf(tmp, sizeof tmp, "%s/.%s.tmp", dir, name);
    snprintf(fin, sizeof fin, "%s/%s", dir, name);
    FILE *f = fopen(tmp, "w");
    if (!f) return -1;
    int rc = writer(f, ctx);
    if (fclose(f) != 0) rc = -1;
    if (rc == 0 && rename(tmp, fin) != 0) rc = -1;
    if (rc != 0) unlink(tmp);
    return rc;
}

int cli_parse_list(const char *s, double *out, int n)
{
    const char *p = s;
    for (int k = 0; k < n; ++k) {
        char *end;
        errno = 0;
        out[k] = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(out[k])) return -1;
        p = end;
        if (k < n - 1) {
            if (*p != ',') return -1;
            ++p;
        }
    }
    return *p == 0 ? 0 : -1;
}

static void print_warning_lines(FILE *f, const char *prefix, const char *kind, int n, const cdpr_warning *w,
                                long dropped, double run_time)
{
    char line[512];
    for (int k = 0; k < n && k < CLI_WARNING_LINES; ++k) {
        cdpr_warning_format(&w[k], run_time, line, sizeof line);
        fprintf(f, "%s: %s: %s\n", prefix, kind, line);
    }
    long more = (n > CLI_WARNING_LINES ? n - CLI_WARNING_LINES : 0) + dropped;
    if (more > 0) fprintf(f, "%s: %s: %ld more (summary.json lists them)\n", prefix, kind, more);
}

void cli_print_warnings(FILE *f, const char *prefix, int n, const cdpr_warning *w, long dropped, double run_time)
{
    print_warning_lines(f, prefix, "warning", n, w, dropped, run_time);
}

int cli_preflight(const cdpr_sim *sim, const char *prefix, int strict, cdpr_warning *pre, int *n_pre)
{
    long dropped = 0;
    int n = cdpr_sim_preflight(sim, pre, CLI_PREFLIGHT_MAX, &dropped);
    *n_pre = n > 0 ? n : 0;
    if (n < 0) {
        if (prefix) fprintf(stderr, "%s: the pre-flight check ran out of memory\n", prefix);
        return -1;
    }
    if (!prefix) return n + (int)dropped; /* quiet: the findings go to the caller only */
    char p[512];
    snprintf(p, sizeof p, "%s: pre-flight", prefix);
    print_warning_lines(stderr, p, strict ? "error" : "warning", n, pre, dropped, cdpr_sim_duration(sim));
    return n + (int)dropped;
}

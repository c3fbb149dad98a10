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
    char err[512] = "";
    cli_diag d = {0, sc};
    memset(w, 0, sizeof *w);
    if (cdpr_model_create(&sc->robot, &w->model, err, sizeof err) != CDPR_OK) {
        /* err is "path: message" */
        char *colon = strstr(err, ": ");
        if (colon) {
            *colon = 0;
            cli_print_issue(&d, err, colon + 2);
        } else {
            cli_print_issue(&d, "robot", err);
        }
        return CLI_BAD_INPUT;
    }
    if (cdpr_trajectory_create(&sc->trajectory, &w->traj, err, sizeof err) != CDPR_OK) {
        cli_print_issue(&d, "trajectory", err);
        cli_free_world(w);
        return CLI_BAD_INPUT;
    }
    return CLI_OK;
}

void cli_free_world(cli_world *w)
{
    cdpr_trajectory_destroy(w->traj);
    cdpr_model_destroy(w->model);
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

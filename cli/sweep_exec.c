/* sweep_exec.c — a study's runs on the threads of one process: the study folder, the queue of runs still
 * to do (resuming skips recorded runs), attempt markers for the runs in flight, progress with ETA. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "sweep.h"

#define STUDY_MARKER ".cdpr-study"

/* ---- the study folder ---- */

static int write_text(const char *dir, const char *name, const char *text, size_t len)
{
    char tmp[4200], fin[4200];
    snprintf(tmp, sizeof tmp, "%s/.%s.tmp", dir, name);
    snprintf(fin, sizeof fin, "%s/%s", dir, name);
    FILE *f = fopen(tmp, "w");
    if (!f) return -1;
    int rc = fwrite(text, 1, len, f) == len ? 0 : -1;
    if (fclose(f) != 0) rc = -1;
    if (rc == 0 && rename(tmp, fin) != 0) rc = -1;
    if (rc != 0) unlink(tmp);
    return rc;
}

static int make_dirs(const char *dir)
{
    char buf[4200];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; ++p)
        if (*p == '/') {
            *p = 0;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            *p = '/';
        }
    return mkdir(buf, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

static int dir_is_empty(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return 1;
    struct dirent *e;
    int empty = 1;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            empty = 0;
            break;
        }
    closedir(d);
    return empty;
}

/* The table and the aggregates: removed before runs are made, so that none can pass for this study's. */
static void remove_results(const char *dir)
{
    static const char *const results[] = {"runs.csv", "study.json", ".runs.csv.tmp", ".study.json.tmp"};
    char path[4200];
    for (size_t i = 0; i < sizeof results / sizeof results[0]; ++i) {
        snprintf(path, sizeof path, "%s/%s", dir, results[i]);
        unlink(path);
    }
}

/* --restart: removes the records, markers and results of the previous study (only files named as cdpr
 * writes them; the per-run folders are cleaned when their run is made again). */
static void remove_previous(const char *dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/runs", dir);
    DIR *d = opendir(path);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d))) {
            const char *dot = strchr(e->d_name, '.');
            if (!dot || dot == e->d_name) continue;
            int digits = 1;
            for (const char *q = e->d_name; q < dot; ++q) digits = digits && *q >= '0' && *q <= '9';
            if (!digits || (strcmp(dot, ".json") && strcmp(dot, ".start") && strcmp(dot, ".json.tmp"))) continue;
            snprintf(path, sizeof path, "%s/runs/%s", dir, e->d_name);
            unlink(path);
        }
        closedir(d);
    }
    remove_results(dir);
}

int sweep_prepare_dir(const sweep_spec *spec, const char *dir, int restart)
{
    struct stat st;
    char path[4200], want[64];
    snprintf(want, sizeof want, "%016llx\n", (unsigned long long)spec->fingerprint);
    if (stat(dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode)) {
            fprintf(stderr, "%s: exists and is not a directory\n", dir);
            return CLI_BAD_INPUT;
        }
        snprintf(path, sizeof path, "%s/%s", dir, STUDY_MARKER);
        char err[128];
        size_t len = 0;
        char *have = access(path, F_OK) == 0 ? sweep_read_file(path, 4096, &len, err, sizeof err) : NULL;
        if (have) {
            if (strcmp(have, want) != 0) {
                if (!restart) {
                    fprintf(stderr, "%s: holds the runs of another study (other runs or another base scenario); "
                                    "choose another folder with -o, or pass --restart to discard them\n", dir);
                    free(have);
                    return CLI_BAD_INPUT;
                }
                remove_previous(dir);
            }
            free(have);
        } else if (!dir_is_empty(dir)) {
            fprintf(stderr, "%s: the folder is not empty and holds no cdpr study; choose another with -o\n", dir);
            return CLI_BAD_INPUT;
        }
    }
    snprintf(path, sizeof path, "%s/runs", dir);
    if (make_dirs(path) != 0) {
        fprintf(stderr, "%s: cannot create the folder: %s\n", path, strerror(errno));
        return CLI_BAD_INPUT;
    }
    if (write_text(dir, STUDY_MARKER, want, strlen(want)) != 0 ||
        write_text(dir, "study.yaml", spec->text, spec->text_len) != 0 ||
        write_text(dir, "base.yaml", spec->scenario_text, spec->scenario_len) != 0) {
        fprintf(stderr, "%s: cannot write in the folder: %s\n", dir, strerror(errno));
        return CLI_BAD_INPUT;
    }
    return CLI_OK;
}

/* ---- the queue ---- */

/* An attempt marker: how many times the run was started without finishing, whether the last time it ran
 * alone, and where. */
typedef struct marker {
    int attempts, alone, rank;
    long pid;
    char host[128];
} marker;

static int read_marker(const sweep_spec *spec, const char *dir, long index, marker *m)
{
    char path[4096], err[64];
    memset(m, 0, sizeof *m);
    sweep_path(spec, dir, index, "start", path, sizeof path);
    if (access(path, F_OK) != 0) return 0;
    size_t len;
    char *t = sweep_read_file(path, 4096, &len, err, sizeof err);
    if (!t) return 0;
    if (sscanf(t, "attempts %d alone %d rank %d pid %ld host %127s", &m->attempts, &m->alone, &m->rank, &m->pid,
               m->host) < 4)
        m->attempts = 1;
    free(t);
    return 1;
}

static int write_marker(const sweep_spec *spec, const char *dir, long index, const marker *m)
{
    char path[4096], tmp[4200], text[300];
    sweep_path(spec, dir, index, "start", path, sizeof path);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    int n = snprintf(text, sizeof text, "attempts %d alone %d rank %d pid %ld host %s\n", m->attempts, m->alone, m->rank,
                     m->pid, m->host[0] ? m->host : "-");
    FILE *f = fopen(tmp, "w");
    if (!f) return -1;
    int rc = fwrite(text, 1, (size_t)n, f) == (size_t)n ? 0 : -1;
    if (fclose(f) != 0) rc = -1;
    if (rc == 0 && rename(tmp, path) != 0) rc = -1;
    return rc;
}

int sweep_queue_init(sweep_queue *q, const sweep_spec *spec, const char *dir, int quiet)
{
    memset(q, 0, sizeof *q);
    q->spec = spec;
    q->dir = dir;
    q->total = spec->n_runs;
    q->pending = malloc(sizeof *q->pending * (size_t)(spec->n_runs + 1));
    q->alone = calloc((size_t)spec->n_runs + 1, 1);
    long *normal = malloc(sizeof *normal * (size_t)(spec->n_runs + 1));
    if (!q->pending || !q->alone || !normal) {
        free(normal);
        fprintf(stderr, "%s: out of memory\n", dir);
        return CLI_FAILED;
    }
    long n_normal = 0;
    for (long i = 0; i < spec->n_runs; ++i) {
        if (sweep_record_exists(spec, dir, i)) {
            q->skipped++;
            continue;
        }
        marker m;
        if (!read_marker(spec, dir, i, &m)) {
            normal[n_normal++] = i;
            continue;
        }
        if (m.alone) {
            /* it was running with nothing else in flight when its process died: the run is the cause */
            char msg[400];
            snprintf(msg, sizeof msg, "the process died during this run (%d attempts, the last alone, on rank %d of host %s, "
                                      "pid %ld); delete its .start file to try it again", m.attempts, m.rank, m.host, m.pid);
            char *text = sweep_record_crashed(spec, i, msg);
            if (!text || sweep_record_store(spec, dir, i, text) != 0) {
                free(text);
                free(normal);
                fprintf(stderr, "%s: cannot write the record of run %ld\n", dir, i);
                return CLI_FAILED;
            }
            free(text);
            if (!quiet) fprintf(stderr, "sweep: run %ld crashed its process again, alone: recorded as crashed\n", i);
            q->crashed++;
            q->skipped++;
            continue;
        }
        /* in flight when a process died (or was killed): again, first; after two such deaths, alone */
        q->alone[q->n_pending] = m.attempts >= 2;
        q->pending[q->n_pending++] = i;
        if (!quiet)
            fprintf(stderr, "sweep: run %ld was in flight when the study stopped (rank %d on %s, pid %ld, attempt %d): "
                            "running it again%s\n", i, m.rank, m.host, m.pid, m.attempts,
                    m.attempts >= 2 ? ", alone, to tell whether it is the cause" : "");
    }
    memcpy(q->pending + q->n_pending, normal, sizeof *normal * (size_t)n_normal);
    q->n_pending += n_normal;
    free(normal);
    return CLI_OK;
}

void sweep_queue_free(sweep_queue *q)
{
    free(q->pending);
    free(q->alone);
    memset(q, 0, sizeof *q);
}

int sweep_queue_next(sweep_queue *q, long *index, const sweep_where *where)
{
    if (q->alone_running) return -1;
    if (q->next >= q->n_pending) return 0;
    int alone = q->alone[q->next];
    if (alone && q->in_flight > 0) return -1;
    long i = q->pending[q->next];
    marker m;
    read_marker(q->spec, q->dir, i, &m);
    m.attempts++;
    m.alone = alone;
    m.rank = where ? where->rank : 0;
    m.pid = (long)getpid();
    snprintf(m.host, sizeof m.host, "%s", where && where->host && where->host[0] ? where->host : "-");
    write_marker(q->spec, q->dir, i, &m); /* best effort: a marker only helps to name a crash */
    q->next++;
    q->in_flight++;
    q->alone_running = alone;
    *index = i;
    return 1;
}

int sweep_queue_done(sweep_queue *q, long index, const char *text)
{
    q->in_flight--;
    q->alone_running = 0;
    if (!text) {
        char marker_path[4096];
        sweep_path(q->spec, q->dir, index, "start", marker_path, sizeof marker_path);
        unlink(marker_path); /* stopped on request: not a crash */
        return 0;
    }
    sweep_record r;
    char err[128];
    if (sweep_record_parse(q->spec, index, text, strlen(text), &r, err, sizeof err) != 0) {
        fprintf(stderr, "%s: run %ld: %s; it stays to do\n", q->dir, index, err);
        return -1;
    }
    int status = r.status;
    sweep_record_free(&r);
    if (sweep_record_store(q->spec, q->dir, index, text) != 0) {
        fprintf(stderr, "%s: cannot write the record of run %ld: %s\n", q->dir, index, strerror(errno));
        return -1;
    }
    q->done++;
    if (status == SWEEP_FAILED) q->failed++;
    if (status == SWEEP_INVALID) q->invalid++;
    if (status == SWEEP_CRASHED) q->crashed++;
    return 0;
}

/* ---- progress ---- */

static void format_duration(double s, char *buf, size_t size)
{
    if (!isfinite(s) || s < 0) snprintf(buf, size, "?");
    else if (s < 60) snprintf(buf, size, "%.0fs", s);
    else if (s < 3600) snprintf(buf, size, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
    else snprintf(buf, size, "%dh%02dm", (int)(s / 3600), (int)fmod(s / 60, 60));
}

void sweep_progress_draw(sweep_progress *p, const sweep_queue *q, int final)
{
    if (p->quiet) return;
    double now = cli_now();
    if (!final && now - p->last < (p->tty ? 0.2 : 30.0)) return;
    p->last = now;
    long recorded = q->skipped + q->done, todo = q->total - q->skipped;
    double elapsed = now - p->t0, eta = q->done > 0 ? elapsed / (double)q->done * (double)(todo - q->done) : (double)NAN;
    char e1[32], e2[32];
    format_duration(elapsed, e1, sizeof e1);
    format_duration(eta, e2, sizeof e2);
    char bad[96] = "";
    if (q->failed || q->invalid || q->crashed)
        snprintf(bad, sizeof bad, ", %ld failed, %ld invalid, %ld crashed", q->failed, q->invalid, q->crashed);
    if (p->tty) {
        int width = 30, fill = q->total > 0 ? (int)((double)width * (double)recorded / (double)q->total) : width;
        fputs("\rsweep [", stderr);
        for (int k = 0; k < width; ++k) fputc(k < fill ? '#' : ' ', stderr);
        fprintf(stderr, "] %ld/%ld runs%s  %s elapsed, ETA %s   %s", recorded, q->total, bad, e1, final ? "0s" : e2,
                final ? "\n" : "");
    } else {
        fprintf(stderr, "sweep: %ld/%ld runs recorded%s, %s elapsed, ETA %s\n", recorded, q->total, bad, e1,
                final ? "0s" : e2);
    }
    fflush(stderr);
}

/* ---- threads ---- */

typedef struct exec_ctx {
    const sweep_spec *spec;
    const sweep_opts *opts;
    sweep_queue q;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    atomic_int stop;
    int live;       /* workers still running */
    int io_errors;
    sweep_where where;
} exec_ctx;

static void *worker(void *arg)
{
    exec_ctx *x = arg;
    pthread_mutex_lock(&x->mu);
    for (;;) {
        long index = -1;
        int r = 0;
        while (!atomic_load(&x->stop) && (r = sweep_queue_next(&x->q, &index, &x->where)) < 0)
            pthread_cond_wait(&x->cv, &x->mu);
        if (atomic_load(&x->stop) || r == 0) break;
        pthread_mutex_unlock(&x->mu);
        char *text = sweep_run_one(x->spec, index, x->opts->dir, &x->stop, &x->where);
        pthread_mutex_lock(&x->mu);
        if (sweep_queue_done(&x->q, index, text) != 0) x->io_errors++;
        free(text);
        pthread_cond_broadcast(&x->cv);
    }
    x->live--;
    pthread_cond_broadcast(&x->cv);
    pthread_mutex_unlock(&x->mu);
    return NULL;
}

static double process_cpu(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0) return NAN;
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

int sweep_execute(const sweep_spec *spec, const sweep_opts *opts, sweep_timing *timing)
{
    exec_ctx *x = calloc(1, sizeof *x);
    if (!x) return CLI_FAILED;
    x->spec = spec;
    x->opts = opts;
    char host[128] = "";
    gethostname(host, sizeof host - 1);
    x->where.rank = 0;
    x->where.host = host;
    memset(timing, 0, sizeof *timing);
    double t0 = cli_now(), c0 = process_cpu();
    int rc = sweep_queue_init(&x->q, spec, opts->dir, opts->quiet);
    if (rc != CLI_OK) {
        free(x);
        return rc;
    }
    if (x->q.n_pending > 0) remove_results(opts->dir);
    pthread_mutex_init(&x->mu, NULL);
    pthread_cond_init(&x->cv, NULL);
    atomic_init(&x->stop, 0);
    int jobs = opts->jobs;
    if (jobs > x->q.n_pending) jobs = (int)(x->q.n_pending > 0 ? x->q.n_pending : 0);
    pthread_t *tid = calloc((size_t)(jobs > 0 ? jobs : 1), sizeof *tid);
    /* the signals go to this thread only: the workers see them through x->stop */
    cli_install_signal_handlers();
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    int started = 0;
    for (int i = 0; tid && i < jobs; ++i) {
        pthread_mutex_lock(&x->mu);
        x->live++;
        pthread_mutex_unlock(&x->mu);
        if (pthread_create(&tid[i], NULL, worker, x) != 0) {
            pthread_mutex_lock(&x->mu);
            x->live--;
            pthread_mutex_unlock(&x->mu);
            break;
        }
        started++;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    sweep_progress prog = {opts->progress, opts->quiet || (!opts->progress && x->q.n_pending == 0), t0, t0,
                           x->q.total, x->q.skipped};
    pthread_mutex_lock(&x->mu);
    while (x->live > 0) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 200000000L;
        if (ts.tv_nsec >= 1000000000L) {
            ts.tv_sec++;
            ts.tv_nsec -= 1000000000L;
        }
        pthread_cond_timedwait(&x->cv, &x->mu, &ts);
        if (cli_stop_signal && !atomic_load(&x->stop)) {
            atomic_store(&x->stop, (int)cli_stop_signal);
            pthread_cond_broadcast(&x->cv);
        }
        sweep_progress_draw(&prog, &x->q, 0);
    }
    pthread_mutex_unlock(&x->mu);
    for (int i = 0; i < started; ++i) pthread_join(tid[i], NULL);
    free(tid);
    if (x->q.n_pending > 0) sweep_progress_draw(&prog, &x->q, 1);
    timing->wall_time = cli_now() - t0;
    timing->cpu_time = process_cpu() - c0;
    timing->workers = started;
    timing->ranks = 1;
    timing->computed = x->q.done;
    int sig = atomic_load(&x->stop);
    long recorded = x->q.skipped + x->q.done;
    if (sig) {
        fprintf(stderr, "sweep: interrupted: %ld of %ld runs recorded in %s/runs; run the same command again to "
                        "resume\n", recorded, x->q.total, opts->dir);
        rc = cli_exit_for_signal(sig);
    } else if (recorded < x->q.total) {
        fprintf(stderr, "sweep: %ld of %ld runs recorded (%d records could not be written); run the same command "
                        "again to resume\n", recorded, x->q.total, x->io_errors);
        rc = CLI_FAILED;
    }
    pthread_cond_destroy(&x->cv);
    pthread_mutex_destroy(&x->mu);
    sweep_queue_free(&x->q);
    free(x);
    return rc;
}

/* ---- dry run ---- */

void sweep_dry_run(const sweep_spec *spec, const char *dir, FILE *out)
{
    const char *names[256];
    int nc = sweep_columns(spec, names, 256);
    fputs("run", out);
    for (int i = 0; i < nc; ++i) {
        fputc(',', out);
        sweep_csv_cell(out, names[i]);
    }
    fputs(",recorded\n", out);
    long recorded = 0;
    for (long i = 0; i < spec->n_runs; ++i) {
        sweep_run_def def;
        if (sweep_run_def_make(spec, i, &def) != 0) break;
        fprintf(out, "%ld", i);
        for (int k = 0; k < def.n_cells; ++k) {
            fputc(',', out);
            sweep_csv_cell(out, def.cells[k]);
        }
        int have = dir && sweep_record_exists(spec, dir, i);
        recorded += have;
        fprintf(out, ",%s\n", have ? "yes" : "no");
        sweep_run_def_free(&def);
    }
    fprintf(stderr, "sweep: %ld runs (%ld cells x %ld), %ld already recorded%s%s\n", spec->n_runs, spec->n_cells,
            spec->n_cells > 0 ? spec->n_runs / spec->n_cells : 0, recorded, dir ? " in " : "", dir ? dir : "");
}

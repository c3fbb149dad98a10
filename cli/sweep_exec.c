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
    m.pid = where && where->pid ? where->pid : (long)getpid();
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

struct sweep_pool {
    const sweep_spec *spec;
    const char *dir;
    sweep_source src;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    atomic_int stop;
    int live; /* workers still running */
    int started;
    pthread_t *tid;
    sweep_where where;
};

static void *worker(void *arg)
{
    sweep_pool *p = arg;
    pthread_mutex_lock(&p->mu);
    for (;;) {
        long index = -1;
        int r = 0;
        while (!atomic_load(&p->stop) && (r = p->src.next(p->src.ctx, &index)) < 0) pthread_cond_wait(&p->cv, &p->mu);
        if (atomic_load(&p->stop) || r == 0) break;
        pthread_mutex_unlock(&p->mu);
        char *text = sweep_run_one(p->spec, index, p->dir, &p->stop, &p->where);
        pthread_mutex_lock(&p->mu);
        p->src.done(p->src.ctx, index, text); /* takes text */
        pthread_cond_broadcast(&p->cv);
    }
    p->live--;
    pthread_cond_broadcast(&p->cv);
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

sweep_pool *sweep_pool_start(const sweep_spec *spec, const char *dir, int jobs, const sweep_source *src,
                             const sweep_where *where)
{
    sweep_pool *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    p->spec = spec;
    p->dir = dir;
    p->src = *src;
    p->where = *where;
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->cv, NULL);
    atomic_init(&p->stop, 0);
    p->tid = calloc((size_t)(jobs > 0 ? jobs : 1), sizeof *p->tid);
    /* the signals go to the calling thread only: the workers see them through the stop flag */
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    for (int i = 0; p->tid && i < jobs; ++i) {
        pthread_mutex_lock(&p->mu);
        p->live++;
        pthread_mutex_unlock(&p->mu);
        if (pthread_create(&p->tid[i], NULL, worker, p) != 0) {
            pthread_mutex_lock(&p->mu);
            p->live--;
            pthread_mutex_unlock(&p->mu);
            break;
        }
        p->started++;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return p;
}

void sweep_pool_lock(sweep_pool *p) { pthread_mutex_lock(&p->mu); }
void sweep_pool_unlock(sweep_pool *p) { pthread_mutex_unlock(&p->mu); }
void sweep_pool_notify(sweep_pool *p) { pthread_cond_broadcast(&p->cv); }
int sweep_pool_live(const sweep_pool *p) { return p->live; }
int sweep_pool_workers(const sweep_pool *p) { return p->started; }
int sweep_pool_stopped(const sweep_pool *p) { return atomic_load(&p->stop); }

void sweep_pool_wait(sweep_pool *p, double seconds)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    long ns = ts.tv_nsec + (long)(seconds * 1e9);
    ts.tv_sec += ns / 1000000000L;
    ts.tv_nsec = ns % 1000000000L;
    pthread_cond_timedwait(&p->cv, &p->mu, &ts);
}

void sweep_pool_check_signal(sweep_pool *p)
{
    if (cli_stop_signal && !atomic_load(&p->stop)) {
        atomic_store(&p->stop, (int)cli_stop_signal);
        pthread_cond_broadcast(&p->cv);
    }
}

void sweep_pool_finish(sweep_pool *p)
{
    if (!p) return;
    for (int i = 0; i < p->started; ++i) pthread_join(p->tid[i], NULL);
    free(p->tid);
    pthread_cond_destroy(&p->cv);
    pthread_mutex_destroy(&p->mu);
    free(p);
}

/* The queue as the pool's source (one process; rank 0 under MPI). */
static int queue_next_cb(void *ctx, long *index)
{
    sweep_queue *q = ctx;
    return sweep_queue_next(q, index, &q->where);
}

static void queue_done_cb(void *ctx, long index, char *text)
{
    sweep_queue *q = ctx;
    if (sweep_queue_done(q, index, text) != 0) q->io_errors++;
    free(text);
}

sweep_source sweep_queue_source(sweep_queue *q)
{
    sweep_source s = {queue_next_cb, queue_done_cb, q};
    return s;
}

double sweep_process_cpu(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0) return NAN;
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

int sweep_finish_message(const sweep_queue *q, int sig, const char *dir)
{
    long recorded = q->skipped + q->done;
    if (sig) {
        fprintf(stderr, "sweep: interrupted: %ld of %ld runs recorded in %s/runs; run the same command again to "
                        "resume\n", recorded, q->total, dir);
        return cli_exit_for_signal(sig);
    }
    if (recorded < q->total) {
        fprintf(stderr, "sweep: %ld of %ld runs recorded (%d records could not be written); run the same command "
                        "again to resume\n", recorded, q->total, q->io_errors);
        return CLI_FAILED;
    }
    return CLI_OK;
}

int sweep_execute(const sweep_spec *spec, const sweep_opts *opts, sweep_timing *timing)
{
    memset(timing, 0, sizeof *timing);
    double t0 = cli_now(), c0 = sweep_process_cpu();
    sweep_queue q;
    char host[128] = "";
    gethostname(host, sizeof host - 1);
    int rc = sweep_queue_init(&q, spec, opts->dir, 0);
    if (rc != CLI_OK) return rc;
    q.where.rank = 0;
    q.where.host = host;
    if (q.n_pending > 0) remove_results(opts->dir);
    int jobs = opts->jobs;
    if (jobs > q.n_pending) jobs = (int)q.n_pending;
    cli_install_signal_handlers();
    sweep_source src = sweep_queue_source(&q);
    sweep_pool *pool = sweep_pool_start(spec, opts->dir, jobs, &src, &q.where);
    if (!pool) {
        sweep_queue_free(&q);
        return CLI_FAILED;
    }
    sweep_progress prog = {opts->progress, opts->quiet || q.n_pending == 0, t0, t0, q.total, q.skipped};
    sweep_pool_lock(pool);
    while (sweep_pool_live(pool) > 0) {
        sweep_pool_wait(pool, 0.2);
        sweep_pool_check_signal(pool);
        sweep_progress_draw(&prog, &q, 0);
    }
    sweep_pool_unlock(pool);
    int sig = sweep_pool_stopped(pool);
    timing->workers = sweep_pool_workers(pool);
    sweep_pool_finish(pool);
    if (q.n_pending > 0) sweep_progress_draw(&prog, &q, 1);
    timing->wall_time = cli_now() - t0;
    timing->cpu_time = sweep_process_cpu() - c0;
    timing->ranks = 1;
    timing->computed = q.done;
    rc = sweep_finish_message(&q, sig, opts->dir);
    sweep_queue_free(&q);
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

/* sweep_mpi.c — `mpirun -n K cdpr sweep STUDY.yaml`: the runs of a study spread over MPI ranks (compiled
 * only when CMake finds MPI; the only file that includes mpi.h).
 *
 * Every rank reads the study (a shared file system) and checks that it reads the same one (fingerprint);
 * rank 0 checks the runs, prepares the folder and holds the queue. Each rank runs -j threads. A rank's
 * main thread asks rank 0 for a run whenever one of its threads is free (TAG_WANT -> TAG_JOB with the
 * index, -1 for no more, -2 for not now) and sends each record back (TAG_RECORD: "index\n" + the record's
 * text) or, for a run stopped by a signal, TAG_ABORT; TAG_BYE when it is done. Rank 0 runs threads too,
 * writes every record (so they are the same bytes as in one process), and builds runs.csv and study.json
 * from them. Rank 0 writes each run's attempt marker (rank, host, pid) before it hands the run out: when
 * a rank dies (mpirun then ends the job), the next start names the runs that were in flight there and
 * runs them again, alone after a second death, and records as crashed a run that killed its process while
 * running alone. Only the main thread of each rank calls MPI (MPI_THREAD_FUNNELED). */
#define _POSIX_C_SOURCE 200809L
#include <mpi.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sweep.h"

enum { TAG_WANT = 1, TAG_JOB, TAG_RECORD, TAG_ABORT, TAG_BYE };

int sweep_mpi_launched(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"};
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; ++i)
        if (getenv(vars[i])) return 1;
    return 0;
}

static void nap(double s)
{
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&ts, NULL);
}

/* ---- rank 0 ---- */

typedef struct coordinator {
    sweep_queue q;
    sweep_pool *pool;
    int size, byes;
    int stopping; /* a signal came: hand out nothing more */
} coordinator;

/* Answers every message waiting; the pool's lock is held for the queue. Returns 1 if any was handled. */
static int serve(coordinator *c)
{
    int handled = 0;
    for (;;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) return handled;
        handled = 1;
        int len = 0;
        MPI_Get_count(&st, MPI_CHAR, &len);
        char *buf = malloc((size_t)len + 1);
        if (!buf) {
            fprintf(stderr, "sweep: out of memory for a message of rank %d\n", st.MPI_SOURCE);
            MPI_Abort(MPI_COMM_WORLD, CLI_FAILED);
        }
        MPI_Recv(buf, len, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        buf[len] = '\0';
        sweep_pool_lock(c->pool);
        if (st.MPI_TAG == TAG_WANT) {
            long index = -1;
            /* the message is "host pid" of the asking rank: the attempt marker names them */
            char *sp = strrchr(buf, ' ');
            long pid = sp ? strtol(sp + 1, NULL, 10) : 0;
            if (sp) *sp = '\0';
            sweep_where w = {st.MPI_SOURCE, buf, pid};
            int r = c->stopping ? 0 : sweep_queue_next(&c->q, &index, &w);
            long reply = r > 0 ? index : r == 0 ? -1 : -2;
            sweep_pool_unlock(c->pool);
            MPI_Send(&reply, 1, MPI_LONG, st.MPI_SOURCE, TAG_JOB, MPI_COMM_WORLD);
            free(buf);
            continue;
        }
        if (st.MPI_TAG == TAG_RECORD || st.MPI_TAG == TAG_ABORT) {
            char *end;
            long index = strtol(buf, &end, 10);
            const char *text = st.MPI_TAG == TAG_RECORD && *end == '\n' ? end + 1 : NULL;
            if (st.MPI_TAG == TAG_RECORD && !text)
                fprintf(stderr, "sweep: a malformed record from rank %d\n", st.MPI_SOURCE);
            else if (sweep_queue_done(&c->q, index, text) != 0)
                c->q.io_errors++;
            sweep_pool_notify(c->pool); /* a run that must run alone may go now */
        } else if (st.MPI_TAG == TAG_BYE) {
            c->byes++;
        }
        sweep_pool_unlock(c->pool);
        free(buf);
    }
}

static int coordinate(const sweep_spec *spec, const sweep_opts *opts, int jobs, int size, sweep_timing *timing,
                      const char *host)
{
    coordinator *c = calloc(1, sizeof *c);
    if (!c) return CLI_FAILED;
    double t0 = cli_now(), c0 = sweep_process_cpu();
    int rc = sweep_queue_init(&c->q, spec, opts->dir, 0);
    if (rc != CLI_OK) {
        free(c);
        return rc;
    }
    c->q.where.rank = 0;
    c->q.where.host = host;
    c->size = size;
    if (c->q.n_pending > 0) {
        char p[4200];
        static const char *const results[] = {"runs.csv", "study.json"};
        for (int i = 0; i < 2; ++i) {
            snprintf(p, sizeof p, "%s/%s", opts->dir, results[i]);
            unlink(p);
        }
    }
    sweep_source src = sweep_queue_source(&c->q);
    c->pool = sweep_pool_start(spec, opts->dir, jobs, &src, &c->q.where);
    if (!c->pool) {
        sweep_queue_free(&c->q);
        free(c);
        return CLI_FAILED;
    }
    sweep_progress prog = {opts->progress, opts->quiet || c->q.n_pending == 0, t0, t0, c->q.total, c->q.skipped};
    for (;;) {
        int handled = serve(c);
        sweep_pool_lock(c->pool);
        sweep_pool_check_signal(c->pool);
        if (sweep_pool_stopped(c->pool)) c->stopping = 1;
        sweep_progress_draw(&prog, &c->q, 0);
        int done = sweep_pool_live(c->pool) == 0 && c->byes == size - 1;
        sweep_pool_unlock(c->pool);
        if (done) break;
        if (!handled) nap(0.002);
    }
    int sig = sweep_pool_stopped(c->pool);
    timing->workers = sweep_pool_workers(c->pool);
    sweep_pool_finish(c->pool);
    if (c->q.n_pending > 0) sweep_progress_draw(&prog, &c->q, 1);
    timing->wall_time = cli_now() - t0;
    timing->cpu_time = sweep_process_cpu() - c0;
    timing->computed = c->q.done;
    rc = sweep_finish_message(&c->q, sig, opts->dir);
    sweep_queue_free(&c->q);
    free(c);
    return rc;
}

/* ---- the other ranks: runs asked from rank 0, on this rank's threads ---- */

typedef struct outbox_item {
    long index;
    char *text; /* NULL: stopped */
} outbox_item;

typedef struct worker_rank {
    long *inbox; /* runs received, not yet taken by a thread */
    int n_in;
    outbox_item *out; /* finished, not yet sent */
    int n_out;
    int running;      /* taken by a thread */
    int closed;       /* rank 0 has no more runs */
    int capacity;     /* threads */
} worker_rank;

static int inbox_next(void *ctx, long *index)
{
    worker_rank *w = ctx;
    if (w->n_in > 0) {
        *index = w->inbox[0];
        memmove(w->inbox, w->inbox + 1, sizeof *w->inbox * (size_t)--w->n_in);
        w->running++;
        return 1;
    }
    return w->closed ? 0 : -1;
}

static void outbox_done(void *ctx, long index, char *text)
{
    worker_rank *w = ctx;
    w->running--;
    w->out[w->n_out].index = index;
    w->out[w->n_out].text = text;
    w->n_out++;
}

static void send_record(long index, const char *text)
{
    char head[32];
    int hn = snprintf(head, sizeof head, "%ld\n", index);
    if (!text) {
        MPI_Send(head, hn, MPI_CHAR, 0, TAG_ABORT, MPI_COMM_WORLD);
        return;
    }
    size_t n = strlen(text);
    char *msg = malloc((size_t)hn + n);
    if (!msg) {
        MPI_Send(head, hn, MPI_CHAR, 0, TAG_ABORT, MPI_COMM_WORLD); /* the run stays to do */
        return;
    }
    memcpy(msg, head, (size_t)hn);
    memcpy(msg + hn, text, n);
    MPI_Send(msg, (int)((size_t)hn + n), MPI_CHAR, 0, TAG_RECORD, MPI_COMM_WORLD);
    free(msg);
}

static int work(const sweep_spec *spec, const sweep_opts *opts, int jobs, int rank, const char *host, int *workers)
{
    worker_rank w = {0};
    w.capacity = jobs;
    w.inbox = calloc((size_t)jobs, sizeof *w.inbox);
    w.out = calloc((size_t)jobs, sizeof *w.out);
    if (!w.inbox || !w.out) {
        fprintf(stderr, "sweep: rank %d: out of memory\n", rank);
        MPI_Abort(MPI_COMM_WORLD, CLI_FAILED);
    }
    sweep_source src = {inbox_next, outbox_done, &w};
    sweep_where where = {rank, host, 0};
    char want[200];
    snprintf(want, sizeof want, "%s %ld", host, (long)getpid());
    sweep_pool *pool = sweep_pool_start(spec, opts->dir, jobs, &src, &where);
    if (!pool) MPI_Abort(MPI_COMM_WORLD, CLI_FAILED);
    *workers = sweep_pool_workers(pool);
    double retry_at = 0;
    sweep_pool_lock(pool);
    for (;;) {
        sweep_pool_check_signal(pool);
        if (sweep_pool_stopped(pool)) w.closed = 1;
        /* send what is finished (outside the lock: MPI may block) */
        while (w.n_out > 0) {
            outbox_item it = w.out[--w.n_out];
            sweep_pool_unlock(pool);
            send_record(it.index, it.text);
            free(it.text);
            sweep_pool_lock(pool);
        }
        /* ask for runs while a thread would be free */
        while (!w.closed && w.n_in + w.running < w.capacity && cli_now() >= retry_at) {
            sweep_pool_unlock(pool);
            long reply;
            MPI_Send(want, (int)strlen(want) + 1, MPI_CHAR, 0, TAG_WANT, MPI_COMM_WORLD);
            MPI_Recv(&reply, 1, MPI_LONG, 0, TAG_JOB, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            sweep_pool_lock(pool);
            if (reply >= 0) {
                if (sweep_pool_stopped(pool)) {
                    sweep_pool_unlock(pool);
                    send_record(reply, NULL); /* stopped meanwhile: give it back */
                    sweep_pool_lock(pool);
                } else {
                    w.inbox[w.n_in++] = reply;
                    sweep_pool_notify(pool);
                }
            } else if (reply == -1) {
                w.closed = 1;
                sweep_pool_notify(pool);
            } else {
                retry_at = cli_now() + 0.05;
            }
        }
        if (sweep_pool_stopped(pool))
            while (w.n_in > 0) { /* received but never started: give them back */
                long index = w.inbox[--w.n_in];
                sweep_pool_unlock(pool);
                send_record(index, NULL);
                sweep_pool_lock(pool);
            }
        if (sweep_pool_live(pool) == 0 && w.n_out == 0) break;
        sweep_pool_wait(pool, 0.01);
    }
    int sig = sweep_pool_stopped(pool);
    sweep_pool_unlock(pool);
    sweep_pool_finish(pool);
    MPI_Send(host, (int)strlen(host) + 1, MPI_CHAR, 0, TAG_BYE, MPI_COMM_WORLD);
    free(w.inbox);
    free(w.out);
    return sig ? cli_exit_for_signal(sig) : CLI_OK;
}

/* ---- every rank ---- */

/* Threads per rank when -j is not given: the CPUs this rank may use, shared with the other ranks on its
 * node unless the launcher bound each rank to its own CPUs. */
static int default_jobs(MPI_Comm node)
{
    int local = 1;
    MPI_Comm_size(node, &local);
    int mine = sweep_cpus();
    long online = sysconf(_SC_NPROCESSORS_ONLN);
    if (online > 0 && mine < online) return mine; /* bound: these CPUs are this rank's */
    int j = mine / (local > 0 ? local : 1);
    return j > 0 ? j : 1;
}

int sweep_mpi_main(const char *file, const sweep_opts *opts_in, int restart, int dry_run, int jobs_given)
{
    int provided = 0, rank = 0, size = 1;
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "cdpr sweep: MPI could not be started\n");
        return CLI_FAILED;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
    sweep_opts opts = *opts_in;
    if (!jobs_given) opts.jobs = default_jobs(node);
    MPI_Comm_free(&node);
    if (rank != 0) opts.progress = 0, opts.quiet = 1;
    char host[128] = "";
    gethostname(host, sizeof host - 1);
    if (!host[0]) snprintf(host, sizeof host, "-");

    /* every rank reads the study; rank 0 says what is wrong, and checks the runs */
    sweep_spec spec;
    sweep_diag d = {0};
    d.quiet = rank != 0;
    int rc = sweep_spec_load(file, &spec, &d);
    if (rc == CLI_OK && rank == 0) rc = sweep_check_runs(&spec, &d);
    unsigned long long fp = rc == CLI_OK ? (unsigned long long)spec.fingerprint : 0, fp0 = fp;
    MPI_Bcast(&fp0, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    int bad = rc != CLI_OK || fp != fp0, any_bad = 0;
    if (bad && rank != 0 && fp0 != 0)
        fprintf(stderr, "cdpr sweep: rank %d on %s reads another study or base scenario than rank 0 (files that "
                        "differ between the nodes?)\n", rank, host);
    MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (any_bad) {
        sweep_spec_free(&spec);
        MPI_Finalize();
        return CLI_BAD_INPUT;
    }
    if (dry_run) {
        if (rank == 0) sweep_dry_run(&spec, opts.dir, stdout);
        sweep_spec_free(&spec);
        MPI_Finalize();
        return CLI_OK;
    }
    if (rank == 0) rc = sweep_prepare_dir(&spec, opts.dir, restart);
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rc != CLI_OK) {
        sweep_spec_free(&spec);
        MPI_Finalize();
        return rc;
    }
    cli_install_signal_handlers();
    sweep_timing timing;
    memset(&timing, 0, sizeof timing);
    int workers = 0;
    double c0 = sweep_process_cpu();
    if (rank == 0) {
        rc = coordinate(&spec, &opts, opts.jobs, size, &timing, host);
        workers = timing.workers;
    } else {
        rc = work(&spec, &opts, opts.jobs, rank, host, &workers);
    }
    /* the whole study's CPU time and workers, for study.json */
    double cpu = sweep_process_cpu() - c0, cpu_all = 0;
    int workers_all = 0;
    MPI_Reduce(&cpu, &cpu_all, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(&workers, &workers_all, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        timing.cpu_time = cpu_all;
        timing.workers = workers_all;
        timing.ranks = size;
        if (rc == CLI_OK) rc = sweep_write_results(&spec, opts.dir, &timing);
        if (rc == CLI_OK) printf("study: %ld runs on %d ranks; %s/runs.csv, %s/study.json\n", spec.n_runs, size, opts.dir,
                                 opts.dir);
    }
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    sweep_spec_free(&spec);
    MPI_Finalize();
    return rc;
}

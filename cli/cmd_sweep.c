/* cmd_sweep.c — `cdpr sweep STUDY.yaml [-o DIR] [-j N] [--dry-run] [--restart] [--quiet]` (docs/sweep.md) */
#include <stdlib.h>
#include <string.h>

#include "sweep.h"

static void usage(FILE *f)
{
    fputs("usage: cdpr sweep STUDY.yaml [-o DIR] [-j N] [--dry-run] [--restart] [--quiet]\n"
          "       mpirun -n K cdpr sweep STUDY.yaml [-o DIR] [-j N]\n"
          "\n"
          "Runs a study: a base scenario (scenario:, or the embedded paper scenario) with fixed overrides\n"
          "(set:), named cases (cases:), keys varied over lists, ranges and random draws (vary:, samples:,\n"
          "sampling: random | latin, seed:) and replicate seeds (replicates:). Every run is fixed by the\n"
          "study file and its index. Writes DIR/runs.csv (run, the varied columns, status, <error>_rms and\n"
          "<error>_max of every error of summary.json, then the other metrics and the message; no timing:\n"
          "the same bytes whatever -j or the MPI ranks), DIR/study.json (statistics per metric and per\n"
          "cell of the grid, timing) and DIR/runs/NNNNN.json, one record per run, written when the run\n"
          "ends. Running the same command again resumes: recorded runs are skipped. See docs/sweep.md.\n"
          "\n"
          "  -o DIR      the study folder (default: out/<name of the study file>)\n"
          "  -j N        runs at a time in this process (default: the CPUs it may use; with MPI, those\n"
          "              CPUs shared among the ranks of the node)\n"
          "  --dry-run   check every run and list them (the first columns of runs.csv, and whether\n"
          "              each is already recorded in DIR); runs nothing\n"
          "  --restart   discard the records of another study found in DIR\n"
          "  --quiet     no progress line\n"
          "Exit status: 0 every run recorded (whatever their status), 1 records could not be written,\n"
          "2 bad input, 130/143 interrupted (run the same command again to resume).\n",
          f);
}

/* out/<file name without folder and extension> */
static void default_dir(const char *file, char *buf, size_t size)
{
    const char *base = strrchr(file, '/');
    base = base ? base + 1 : file;
    size_t n = strlen(base);
    const char *dot = strrchr(base, '.');
    if (dot && dot != base) n = (size_t)(dot - base);
    snprintf(buf, size, "out/%.*s", (int)n, base);
}

int cmd_sweep(int argc, char **argv)
{
    const char *file = NULL, *dir = NULL;
    int jobs = 0, dry = 0, restart = 0, quiet = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); return CLI_OK; }
        else if (!strcmp(a, "-o") && i + 1 < argc) dir = argv[++i];
        else if ((!strcmp(a, "-j") && i + 1 < argc) || !strncmp(a, "-j", 2)) {
            const char *v = a[2] ? a + 2 : argv[++i];
            char *end;
            long n = strtol(v, &end, 10);
            if (end == v || *end || n < 1 || n > 4096) {
                fprintf(stderr, "cdpr sweep: -j: expected a number of runs at a time from 1 to 4096, got '%s'\n", v);
                return CLI_BAD_INPUT;
            }
            jobs = (int)n;
        }
        else if (!strcmp(a, "--dry-run")) dry = 1;
        else if (!strcmp(a, "--restart")) restart = 1;
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (a[0] == '-') { fprintf(stderr, "cdpr sweep: unknown or incomplete option '%s'\n", a); usage(stderr); return CLI_BAD_INPUT; }
        else if (!file) file = a;
        else { fprintf(stderr, "cdpr sweep: more than one study file given ('%s')\n", a); return CLI_BAD_INPUT; }
    }
    if (!file) {
        fprintf(stderr, "cdpr sweep: no study file given\n");
        usage(stderr);
        return CLI_BAD_INPUT;
    }
    char dbuf[4096];
    if (!dir) {
        default_dir(file, dbuf, sizeof dbuf);
        dir = dbuf;
    }
    sweep_opts opts = {dir, jobs > 0 ? jobs : sweep_cpus(), !quiet && cli_stderr_is_tty(), quiet};
    if (sweep_mpi_launched()) return sweep_mpi_main(file, &opts, restart, dry, jobs > 0);

    sweep_spec spec;
    sweep_diag d = {0};
    int rc = sweep_spec_load(file, &spec, &d);
    if (rc == CLI_OK) rc = sweep_check_runs(&spec, &d);
    if (rc != CLI_OK) { sweep_spec_free(&spec); return CLI_BAD_INPUT; }
    if (dry) {
        sweep_dry_run(&spec, dir, stdout);
        sweep_spec_free(&spec);
        return CLI_OK;
    }
    rc = sweep_prepare_dir(&spec, dir, restart);
    sweep_timing timing;
    if (rc == CLI_OK) rc = sweep_execute(&spec, &opts, &timing);
    if (rc == CLI_OK) rc = sweep_write_results(&spec, dir, &timing);
    if (rc == CLI_OK) printf("study: %ld runs; %s/runs.csv, %s/study.json\n", spec.n_runs, dir, dir);
    sweep_spec_free(&spec);
    return rc;
}

#ifndef CDPR_HAVE_MPI
/* This build has no MPI: refuse to run under an MPI launcher, where every rank would run the whole study. */
int sweep_mpi_launched(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"};
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; ++i)
        if (getenv(vars[i])) return 1;
    return 0;
}

int sweep_mpi_main(const char *file, const sweep_opts *opts, int restart, int dry_run, int jobs_given)
{
    (void)opts, (void)restart, (void)dry_run, (void)jobs_given;
    fprintf(stderr, "cdpr sweep: %s: started by an MPI launcher, but this cdpr was built without MPI (CMake found "
                    "none: install libopenmpi-dev and rebuild); run it without mpirun, or with -n 1\n", file);
    return CLI_BAD_INPUT;
}
#endif

/* main.c — the cdpr command: dispatches to the subcommands. */
#include <stdio.h>
#include <string.h>

#include "cdpr/version.h"
#include "cli.h"

typedef struct command {
    const char *name;
    int (*fn)(int, char **);
    const char *help;
} command;

static const command commands[] = {
    {"run", cmd_run, "simulate a scenario (default: the paper's) and write its results"},
    {"ik", cmd_ik, "cable vectors, lengths and J^T at a pose, and whether the cables can hold it"},
    {"fk", cmd_fk, "the pose for given cable lengths (rigid) or rest lengths (elasto-static)"},
    {"statics", cmd_statics, "tension distribution, margins and capacity margin at a pose or along the trajectory"},
    {"modes", cmd_modes, "stiffness, mass and damping at a pose; natural frequencies, damping ratios, mode shapes"},
    {"workspace", cmd_workspace, "wrench-feasible, compliant-tower and estimator workspaces on a grid, with figures"},
    {"check", cmd_check, "validate a robot or scenario file"},
    {"tune-damper", cmd_tune_damper, "the platform's yaw frequency and the Den Hartog damper for it"},
    {"schema", cmd_schema, "print the reference of every scenario key (Markdown)"},
    {"paper", cmd_paper, "run the paper's scenarios and draw its figures 1-11 with a results table"},
    {"sweep", cmd_sweep, "run a study: many runs of a scenario with varied keys, on every core or over MPI"},
    {"plot", cmd_plot, "draw the standard figures of a finished run with gnuplot"},
    {"view", cmd_view, "write a finished run's 3D replay, DIR/replay.html (opens offline in a browser)"},
};

/* The command's version, and what it is built from and runs with (each library reports its own). */
static void print_version(void)
{
    char sundials[128], yaml[64];
    cdpr_sundials_version(sundials, sizeof sundials);
    cdpr_yaml_version(yaml, sizeof yaml);
    printf("cdpr %s\n"
           "library:  libcdpr %s, commit %s\n"
           "SUNDIALS: %s\n"
           "libyaml:  %s\n",
           CDPR_VERSION_STRING, cdpr_version(), cdpr_build_commit(), sundials, yaml);
}

static void usage(FILE *f)
{
    fprintf(f, "cdpr %s — simulation, estimation and control of large cable-driven parallel robots\n\n"
               "usage: cdpr COMMAND [ARGS]   (cdpr COMMAND --help for each)\n\ncommands:\n", CDPR_VERSION_STRING);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i) fprintf(f, "  %-12s %s\n", commands[i].name, commands[i].help);
    fputs("\noptions:\n  --help       this text\n  --version    the version, the commit it was built from, the SUNDIALS and libyaml versions\n", f);
}

int main(int argc, char **argv)
{
    if (argc < 2) { usage(stderr); return CLI_BAD_INPUT; }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")) { print_version(); return CLI_OK; }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) { usage(stdout); return CLI_OK; }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i)
        if (!strcmp(argv[1], commands[i].name)) return commands[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "cdpr: unknown command '%s'\n\n", argv[1]);
    usage(stderr);
    return CLI_BAD_INPUT;
}

/* cmd_schema.c — `cdpr schema`: the reference of every scenario key, generated from the loader's tables. */
#include <string.h>

#include "cli.h"

int cmd_schema(int argc, char **argv)
{
    if (argc > 1 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        puts("usage: cdpr schema\n\nPrints every key of a scenario file (type, unit, default, meaning) as Markdown tables:\n"
             "the reference of docs/scenario.md, generated from the same tables the loader uses.");
        return CLI_OK;
    }
    if (argc > 1) {
        fprintf(stderr, "cdpr schema: takes no arguments\n");
        return CLI_BAD_INPUT;
    }
    cdpr_scenario_write_schema(stdout);
    return CLI_OK;
}

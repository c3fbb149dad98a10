/* main.c — the cdpr command: dispatches to the subcommands. */
#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--version") == 0) {
        printf("cdpr %s\n", CDPR_VERSION_STRING);
        return 0;
    }
    fprintf(stderr, "usage: cdpr --version\n");
    return 2;
}

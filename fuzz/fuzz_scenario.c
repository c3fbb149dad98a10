/* fuzz_scenario.c — libFuzzer target for the scenario loader (src/io/).
 *
 * One input is a scenario text; every line of it that starts with "#--set " is also one override
 * "KEY=VALUE", applied as `--set KEY=VALUE` would be (to YAML the line is a comment; at most
 * FUZZ_MAX_OVERRIDES are used).
 *
 * Properties checked (a violation aborts, which libFuzzer reports as a crash):
 *   1. the loader never crashes, leaks or reads out of bounds (ASan, UBSan, LeakSanitizer);
 *   2. it returns CDPR_OK, CDPR_ERR_INPUT or CDPR_ERR_NOMEM, and CDPR_ERR_INPUT comes with at least
 *      one diagnostic (a failed load is never silent);
 *   3. a scenario that loads is written by cdpr_scenario_write_yaml, the text loads again, and
 *      writing that gives the same bytes (docs/scenario.md, "The resolved file");
 *   4. the model and the trajectory of a scenario that loads are built and freed without fault
 *      (their status is not checked: the simulation's set-up reports what they refuse).
 *
 * Build: cmake -DCDPR_FUZZ=ON with CC=clang (fuzz/CMakeLists.txt); run:
 *   build-fuzz/fuzz/fuzz_scenario -max_total_time=60 fuzz/corpus
 */
#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/model.h"
#include "cdpr/scenario.h"
#include "cdpr/trajectory.h"

#define FUZZ_MAX_OVERRIDES 8

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct fuzz_diags {
    int count;
} fuzz_diags;

static void count_diag(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    fuzz_diags *d = user;
    (void)file;
    (void)line;
    (void)col;
    /* touch every string: a dangling pointer shows up here under ASan */
    if (path && message && strlen(path) + strlen(message) < (size_t)-1) d->count++;
}

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "fuzz_scenario: property violated: %s\n", what);
        abort();
    }
}

/* Writes the scenario to a fresh string (malloc'ed, *len bytes plus a terminating zero). */
static char *write_to_string(const cdpr_scenario *sc, size_t *len)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    require(f != NULL, "open_memstream");
    cdpr_status st = cdpr_scenario_write_yaml(sc, f);
    require(fclose(f) == 0, "closing the memstream");
    require(st == CDPR_OK, "cdpr_scenario_write_yaml failed on a loaded scenario");
    *len = n;
    return buf;
}

/* Collects the overrides: every line that starts with "#--set " (pointers into copy, which is cut
 * at the line ends; the text handed to the loader is the original bytes). */
static void find_overrides(char *copy, size_t size, const char **ovs, int *n_ovs)
{
    *n_ovs = 0;
    for (size_t i = 0; i < size && *n_ovs < FUZZ_MAX_OVERRIDES; ++i) {
        if ((i == 0 || copy[i - 1] == '\n' || copy[i - 1] == '\0') && strncmp(copy + i, "#--set ", 7) == 0) {
            char *line = copy + i + 7;
            char *nl = strchr(line, '\n');
            if (nl) *nl = '\0';
            ovs[(*n_ovs)++] = line;
            i = nl ? (size_t)(nl - copy) : size;
        }
    }
}

/* Property 4: what a simulation would build first from the loaded definitions. */
static void build_model_and_trajectory(const cdpr_scenario *sc)
{
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[512];
    if (cdpr_model_create(&sc->robot, &m, err, sizeof err) == CDPR_OK)
        (void)cdpr_trajectory_create(&sc->trajectory, &tr, err, sizeof err);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* a zero-terminated copy: the loader takes a length, the override split needs a C string */
    char *copy = malloc(size + 1);
    if (!copy) return 0;
    if (size) memcpy(copy, data, size);
    copy[size] = '\0';
    const char *ovs[FUZZ_MAX_OVERRIDES];
    int n_ovs = 0;
    find_overrides(copy, size, ovs, &n_ovs);

    cdpr_scenario sc;
    fuzz_diags d = {0};
    cdpr_status st = cdpr_scenario_load_string("fuzz.yaml", (const char *)data, size, ovs, n_ovs, &sc, count_diag, &d);
    require(st == CDPR_OK || st == CDPR_ERR_INPUT || st == CDPR_ERR_NOMEM, "unexpected status from the loader");
    if (st == CDPR_ERR_INPUT) require(d.count > 0, "a rejected scenario without any diagnostic");
    if (st != CDPR_OK) {
        require(sc.cables == NULL && sc.towers == NULL && sc.source == NULL, "a failed load still owns memory");
        free(copy);
        return 0;
    }

    build_model_and_trajectory(&sc);
    size_t len1 = 0, len2 = 0;
    char *text1 = write_to_string(&sc, &len1);
    cdpr_scenario back;
    fuzz_diags d2 = {0};
    /* the same name: the writer quotes the source in its header comment */
    st = cdpr_scenario_load_string("fuzz.yaml", text1, len1, NULL, 0, &back, count_diag, &d2);
    if (st != CDPR_OK) fprintf(stderr, "written text that does not load:\n%s\n", text1);
    require(st == CDPR_OK, "the written scenario does not load again");
    char *text2 = write_to_string(&back, &len2);
    if (len1 != len2 || memcmp(text1, text2, len1) != 0) fprintf(stderr, "first:\n%s\nsecond:\n%s\n", text1, text2);
    require(len1 == len2 && memcmp(text1, text2, len1) == 0, "writing the reloaded scenario gives other bytes");
    free(text1);
    free(text2);
    cdpr_scenario_free(&back);
    cdpr_scenario_free(&sc);
    free(copy);
    return 0;
}

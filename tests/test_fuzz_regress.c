/* test_fuzz_regress.c — the fuzzer's seed corpus and its findings, run through the scenario loader.
 *
 * fuzz/corpus/valid_NAME  must load (overrides included: lines "#--set KEY=VALUE", as in
 *                         fuzz/fuzz_scenario.c), and the resolved text must load again and be
 *                         written back byte for byte;
 * fuzz/corpus/bad_NAME    must be rejected with CDPR_ERR_INPUT and at least one diagnostic that
 *                         carries a position (line >= 1) in the file or in an override;
 * fuzz/regress/NAME       inputs that once crashed or misbehaved, and hand-made edge cases
 *                         (docs/reliability.md): each must load and round-trip, or be rejected with
 *                         a diagnostic, never crash (this suite also runs under ASan + UBSan in CI);
 * examples/NAME.yaml      the fuzzer's other seeds: must load and round-trip.
 */
#define _POSIX_C_SOURCE 200809L
#include "cdpr_test.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/scenario.h"

#define MAX_OVERRIDES 8

typedef struct diag_count {
    int n;           /* diagnostics */
    int positioned;  /* of them, with a line >= 1 */
    char first[512]; /* the first one, for failure messages */
} diag_count;

static void count(void *user, const char *file, int line, int col, const char *path, const char *message)
{
    diag_count *c = user;
    if (c->n == 0) snprintf(c->first, sizeof c->first, "%s:%d:%d: %s: %s", file, line, col, path, message);
    c->n++;
    if (line >= 1) c->positioned++;
}

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    for (size_t got; buf && (got = fread(buf + n, 1, cap - n, f)) > 0;) {
        n += got;
        if (n == cap) {
            char *b = realloc(buf, 2 * cap + 1);
            if (!b) { free(buf); buf = NULL; break; }
            buf = b;
            cap *= 2;
        }
    }
    fclose(f);
    if (buf) buf[n] = '\0';
    *len = n;
    return buf;
}

/* The overrides of an input: every line starting with "#--set " (copy is cut at the line ends). */
static int overrides_of(char *copy, size_t size, const char **ovs)
{
    int n = 0;
    for (size_t i = 0; i < size && n < MAX_OVERRIDES; ++i) {
        if ((i == 0 || copy[i - 1] == '\n' || copy[i - 1] == '\0') && strncmp(copy + i, "#--set ", 7) == 0) {
            char *line = copy + i + 7, *nl = strchr(line, '\n');
            if (nl) *nl = '\0';
            ovs[n++] = line;
            i = nl ? (size_t)(nl - copy) : size;
        }
    }
    return n;
}

static char *written(const cdpr_scenario *sc, size_t *len)
{
    char *buf = NULL;
    FILE *f = open_memstream(&buf, len);
    assert_non_null(f);
    assert_int_equal(cdpr_scenario_write_yaml(sc, f), CDPR_OK);
    assert_int_equal(fclose(f), 0);
    return buf;
}

/* Writes sc, reloads the text, writes again: both texts must be equal. */
static void assert_round_trip(const char *name, const cdpr_scenario *sc)
{
    size_t n1 = 0, n2 = 0;
    char *t1 = written(sc, &n1);
    cdpr_scenario back;
    diag_count c = {0};
    cdpr_status st = cdpr_scenario_load_string("in.yaml", t1, n1, NULL, 0, &back, count, &c);
    if (st != CDPR_OK) print_error("%s: the resolved text does not load: %s\n", name, c.first);
    assert_int_equal(st, CDPR_OK);
    assert_int_equal(back.robot.n_cables, sc->robot.n_cables);
    char *t2 = written(&back, &n2);
    if (n1 != n2 || memcmp(t1, t2, n1) != 0) print_error("%s: writing the reloaded scenario gives other bytes\n", name);
    assert_true(n1 == n2 && memcmp(t1, t2, n1) == 0);
    free(t1);
    free(t2);
    cdpr_scenario_free(&back);
}

typedef enum expect { EXPECT_LOAD, EXPECT_REJECT, EXPECT_NO_CRASH } expect;

/* Loads one file as the fuzzer does and checks the expectation; returns 1 if it loaded. */
static int check_file(const char *path, expect want)
{
    size_t len = 0;
    char *text = read_all(path, &len);
    if (!text) print_error("cannot read %s\n", path);
    assert_non_null(text);
    char *copy = malloc(len + 1);
    assert_non_null(copy);
    memcpy(copy, text, len + 1);
    const char *ovs[MAX_OVERRIDES];
    int n_ovs = overrides_of(copy, len, ovs);
    /* "in.yaml" for every input: the writer quotes the name, and assert_round_trip reloads under it */
    cdpr_scenario sc;
    diag_count c = {0};
    cdpr_status st = cdpr_scenario_load_string("in.yaml", text, len, ovs, n_ovs, &sc, count, &c);
    int loaded = st == CDPR_OK;
    if (want == EXPECT_LOAD && !loaded) print_error("%s: expected to load, got: %s\n", path, c.first);
    if (want == EXPECT_REJECT && loaded) print_error("%s: expected to be rejected, but it loaded\n", path);
    if (want == EXPECT_LOAD) assert_int_equal(st, CDPR_OK);
    if (want == EXPECT_REJECT) {
        assert_int_equal(st, CDPR_ERR_INPUT);
        assert_true(c.positioned >= 1);
    }
    assert_true(st == CDPR_OK || st == CDPR_ERR_INPUT);
    if (loaded) {
        assert_int_equal(c.n, 0);
        assert_round_trip(path, &sc);
        cdpr_scenario_free(&sc);
    } else {
        assert_true(c.n >= 1); /* never rejected in silence */
        assert_null(sc.cables);
        assert_null(sc.source);
    }
    free(copy);
    free(text);
    return loaded;
}

/* Runs every regular file of dir whose name starts with prefix (NULL = all but dot files). */
static int check_dir(const char *dir, const char *prefix, const char *suffix, expect want, int *n_loaded)
{
    DIR *d = opendir(dir);
    if (!d) print_error("cannot open %s\n", dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *name = e->d_name;
        size_t len = strlen(name), sl = suffix ? strlen(suffix) : 0;
        if (name[0] == '.' || (prefix && strncmp(name, prefix, strlen(prefix)) != 0)) continue;
        if (suffix && (len < sl || strcmp(name + len - sl, suffix) != 0)) continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, name);
        int loaded = check_file(path, want);
        if (n_loaded) *n_loaded += loaded;
        n++;
    }
    closedir(d);
    return n;
}

static void test_valid_seeds_load_and_round_trip(void **state)
{
    (void)state;
    int n = check_dir(CDPR_SOURCE_DIR "/fuzz/corpus", "valid_", NULL, EXPECT_LOAD, NULL);
    assert_true(n >= 2);
    n = check_dir(CDPR_SOURCE_DIR "/examples", NULL, ".yaml", EXPECT_LOAD, NULL);
    assert_true(n >= 3);
}

static void test_broken_seeds_are_rejected_with_a_position(void **state)
{
    (void)state;
    int n = check_dir(CDPR_SOURCE_DIR "/fuzz/corpus", "bad_", NULL, EXPECT_REJECT, NULL);
    assert_true(n >= 20);
}

static void test_regressions_do_not_crash(void **state)
{
    (void)state;
    int loaded = 0;
    int n = check_dir(CDPR_SOURCE_DIR "/fuzz/regress", NULL, NULL, EXPECT_NO_CRASH, &loaded);
    print_message("fuzz/regress: %d inputs, %d of them load\n", n, loaded);
    assert_true(n >= 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_seeds_load_and_round_trip),
        cmocka_unit_test(test_broken_seeds_are_rejected_with_a_position),
        cmocka_unit_test(test_regressions_do_not_crash),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_report.c — the time-series writer (column groups, CSV, .npy, decimation) and the summary
 * statistics, checked against values computed here from the rows given. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cdpr/report.h"
#include "report/json.h"
#include "cdpr/scenario.h"
#include "cdpr_test.h"

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, (size_t)n, f), (size_t)n);
    b[n] = 0;
    fclose(f);
    *len = (size_t)n;
    return b;
}

static void temp_path(char *out, size_t n, const char *name)
{
    const char *dir = getenv("TMPDIR");
    snprintf(out, n, "%s/cdpr_test_report_%ld_%s", dir && *dir ? dir : "/tmp", (long)getpid(), name);
}

static void diag(void *u, const char *file, int line, int col, const char *path, const char *msg)
{
    (void)u;
    fprintf(stderr, "%s:%d:%d: %s: %s\n", file, line, col, path, msg);
}

static void issue(void *u, const char *path, const char *msg)
{
    (void)u;
    fprintf(stderr, "%s: %s\n", path, msg);
}

/* Every column the engine writes for the paper's final configuration belongs to exactly the group its
 * name says, with the counts of the paper robot: 8 cables, 4 towers, 4 upper cables, 4 lower. */
static void test_engine_columns_have_groups(void **state)
{
    (void)state;
    const char *sets[] = {"simulation.duration=0.5"};
    const char *text = cdpr_paper_scenario_yaml();
    cdpr_scenario sc;
    assert_int_equal(cdpr_scenario_load_string("paper", text, strlen(text), sets, 1, &sc, diag, NULL), CDPR_OK);
    cdpr_model *m = NULL;
    cdpr_trajectory *tr = NULL;
    char err[256];
    assert_int_equal(cdpr_model_create(&sc.robot, &m, err, sizeof err), CDPR_OK);
    assert_int_equal(cdpr_trajectory_create(&sc.trajectory, &tr, err, sizeof err), CDPR_OK);
    cdpr_sim_modules mods = cdpr_scenario_modules(&sc);
    cdpr_sim *s = NULL;
    assert_int_equal(cdpr_sim_create_with(m, tr, &sc.simulation, &sc.output, &mods, &s, issue, NULL), CDPR_OK);
    const char *const *names;
    int n = cdpr_sim_columns(s, &names);
    int count[CDPR_COLUMNS_N_GROUPS] = {0};
    assert_string_equal(names[0], "t");
    assert_int_equal(cdpr_column_group("t"), 0);
    for (int i = 1; i < n; ++i) {
        unsigned g = cdpr_column_group(names[i]);
        if (g == 0 || (g & (g - 1))) {
            print_error("column %s has no group or several\n", names[i]);
            fail();
        }
        for (int k = 0; k < CDPR_COLUMNS_N_GROUPS; ++k) count[k] += (g >> k) & 1;
    }
    const int expected[CDPR_COLUMNS_N_GROUPS] = {12, 6, 8 * 3 + 4, 4, 1 + 4, 4, 5};
    for (int k = 0; k < CDPR_COLUMNS_N_GROUPS; ++k) {
        if (count[k] != expected[k]) print_error("group %s: %d columns\n", cdpr_column_group_name(k), count[k]);
        assert_int_equal(count[k], expected[k]);
    }
    /* selection: t first, then the groups' columns in row order */
    int *idx = malloc(sizeof(int) * (size_t)n);
    assert_int_equal(cdpr_columns_select(n, names, CDPR_COLUMNS_ALL, idx), n);
    int m2 = cdpr_columns_select(n, names, CDPR_COLUMNS_ERRORS | CDPR_COLUMNS_TOWERS, idx);
    assert_int_equal(m2, 1 + 6 + 4);
    assert_int_equal(idx[0], 0);
    for (int i = 1; i < m2; ++i) assert_true(idx[i] > idx[i - 1]);
    assert_string_equal(names[idx[1]], "ex");
    assert_string_equal(names[idx[m2 - 1]], "tower4_deflection");
    free(idx);
    cdpr_sim_destroy(s);
    cdpr_trajectory_destroy(tr);
    cdpr_model_destroy(m);
    cdpr_scenario_free(&sc);
}

static void test_group_names(void **state)
{
    (void)state;
    unsigned bit = 99;
    assert_int_equal(cdpr_column_group_from_name("all", &bit), 0);
    assert_int_equal(bit, CDPR_COLUMNS_ALL);
    for (int k = 0; k < CDPR_COLUMNS_N_GROUPS; ++k) {
        assert_int_equal(cdpr_column_group_from_name(cdpr_column_group_name(k), &bit), 0);
        assert_int_equal(bit, 1u << k);
    }
    assert_int_equal(cdpr_column_group_from_name("Pose", &bit), -1);
    assert_null(cdpr_column_group_name(CDPR_COLUMNS_N_GROUPS));
    cdpr_series_format f;
    assert_int_equal(cdpr_series_format_from_name("npy", &f), 0);
    assert_int_equal(f, CDPR_SERIES_NPY);
    assert_int_equal(cdpr_series_format_from_name("hdf5", &f), -1);
    assert_string_equal(cdpr_series_format_extension(CDPR_SERIES_CSV), "csv");
    assert_null(cdpr_series_format_extension(CDPR_SERIES_NONE));
}

/* A small table of rows: t, x, ez, cable1_tension, wind_fx; -0 and values that need every digit. */
enum { NC = 5, NR = 23 };
static const char *const cols[NC] = {"t", "x", "ez", "cable1_tension", "wind_fx"};

static void fill_rows(double rows[NR][NC])
{
    for (int r = 0; r < NR; ++r) {
        rows[r][0] = 0.01 * r;
        rows[r][1] = r % 3 == 0 ? -0.0 : 1.0 / (r + 3);
        rows[r][2] = -1.2345678901234567e-3 * r;
        rows[r][3] = 1500.0 + 0.1 * r;
        rows[r][4] = r == 7 ? 1e-300 : -2.5e10 * r;
    }
}

static void write_series(const char *path, cdpr_output_def od, double rows[NR][NC], long *written)
{
    cdpr_series *w = NULL;
    assert_int_equal(cdpr_series_open(path, &od, NC, cols, &w), CDPR_OK);
    for (int r = 0; r < NR; ++r) assert_int_equal(cdpr_series_write(w, rows[r]), 0);
    *written = cdpr_series_rows(w);
    assert_int_equal(cdpr_series_close(w), 0);
}

/* CSV with every column: the header and each row as the printf loop of cdpr_csv_write_row writes it. */
static void test_csv_all_columns(void **state)
{
    (void)state;
    double rows[NR][NC];
    fill_rows(rows);
    char path[512];
    temp_path(path, sizeof path, "all.csv");
    long written;
    write_series(path, cdpr_default_output_def(), rows, &written);
    assert_int_equal(written, NR);
    char *want = NULL;
    size_t nw = 0;
    FILE *f = open_memstream(&want, &nw);
    fputs("t,x,ez,cable1_tension,wind_fx\n", f);
    for (int r = 0; r < NR; ++r)
        for (int c = 0; c < NC; ++c) fprintf(f, "%.10g%c", rows[r][c] == 0.0 ? 0.0 : rows[r][c], c + 1 < NC ? ',' : '\n');
    fclose(f);
    size_t ng;
    char *got = read_all(path, &ng);
    assert_int_equal(ng, nw);
    assert_string_equal(got, want);
    free(got);
    free(want);
    remove(path);
}

/* CSV with groups, precision and decimation: columns t, ez and wind_fx of rows 0, 4, 8, ... */
static void test_csv_groups_every(void **state)
{
    (void)state;
    double rows[NR][NC];
    fill_rows(rows);
    char path[512];
    temp_path(path, sizeof path, "sel.csv");
    cdpr_output_def od = cdpr_default_output_def();
    od.columns = CDPR_COLUMNS_ERRORS | CDPR_COLUMNS_WIND;
    od.every = 4;
    od.precision = 17;
    long written;
    write_series(path, od, rows, &written);
    assert_int_equal(written, (NR + 3) / 4);
    size_t ng;
    char *got = read_all(path, &ng);
    char *line = strtok(got, "\n");
    assert_string_equal(line, "t,ez,wind_fx");
    int r = 0;
    while ((line = strtok(NULL, "\n"))) {
        double t, ez, fx;
        char tail;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf%c", &t, &ez, &fx, &tail), 3);
        /* 17 digits read back exactly */
        assert_true(t == rows[r][0] && ez == rows[r][2] && fx == rows[r][4]);
        r += 4;
    }
    assert_int_equal(r / 4, written);
    free(got);
    remove(path);
}

static uint32_t le32(const unsigned char *p) { return p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24; }

/* .npy: NumPy's layout (magic, version 1.0, header length, a dict naming the fields and the row count,
 * data aligned to 64 bytes), then the rows' values bit for bit, -0 included. */
static void test_npy_layout_and_values(void **state)
{
    (void)state;
    double rows[NR][NC];
    fill_rows(rows);
    char path[512];
    temp_path(path, sizeof path, "t.npy");
    cdpr_output_def od = cdpr_default_output_def();
    od.format = CDPR_SERIES_NPY;
    od.columns = CDPR_COLUMNS_POSE | CDPR_COLUMNS_CABLES;
    od.every = 2;
    long written;
    write_series(path, od, rows, &written);
    assert_int_equal(written, (NR + 1) / 2);
    size_t n;
    unsigned char *b = (unsigned char *)read_all(path, &n);
    assert_memory_equal(b, "\x93NUMPY\x01\x00", 8);
    size_t hlen = b[8] | (size_t)b[9] << 8, data = 10 + hlen;
    assert_int_equal(data % 64, 0);
    assert_int_equal(b[data - 1], '\n');
    char *h = malloc(hlen + 1);
    memcpy(h, b + 10, hlen);
    h[hlen] = 0;
    const uint16_t one = 1;
    const char *type = *(const unsigned char *)&one ? "<f8" : ">f8";
    char want[256];
    snprintf(want, sizeof want,
             "{'descr': [('t', '%s'), ('x', '%s'), ('cable1_tension', '%s')], 'fortran_order': False, 'shape': (%ld,), }",
             type, type, type, written);
    assert_memory_equal(h, want, strlen(want));
    for (size_t k = strlen(want); k + 1 < hlen; ++k) assert_int_equal(h[k], ' ');
    assert_int_equal(n - data, (size_t)written * 3 * sizeof(double));
    const int pick[3] = {0, 1, 3};
    for (long r = 0; r < written; ++r)
        for (int c = 0; c < 3; ++c) assert_memory_equal(b + data + (size_t)(r * 3 + c) * 8, &rows[2 * r][pick[c]], 8);
    free(h);
    free(b);
    remove(path);
}

/* A header longer than 65535 bytes takes NumPy's version 2.0 (a 4-byte length). */
static void test_npy_long_header(void **state)
{
    (void)state;
    enum { N = 3000 };
    char **names = malloc(sizeof(char *) * N);
    double *row = calloc(N, sizeof(double));
    for (int i = 0; i < N; ++i) {
        names[i] = malloc(32);
        snprintf(names[i], 32, i ? "cable%d_tension" : "t", i);
        row[i] = i;
    }
    char path[512];
    temp_path(path, sizeof path, "long.npy");
    cdpr_output_def od = cdpr_default_output_def();
    od.format = CDPR_SERIES_NPY;
    cdpr_series *w = NULL;
    assert_int_equal(cdpr_series_open(path, &od, N, (const char *const *)names, &w), CDPR_OK);
    assert_int_equal(cdpr_series_write(w, row), 0);
    assert_int_equal(cdpr_series_close(w), 0);
    size_t n;
    unsigned char *b = (unsigned char *)read_all(path, &n);
    assert_int_equal(b[6], 2);
    size_t hlen = le32(b + 8), data = 12 + hlen;
    assert_true(hlen > 65535);
    assert_int_equal(data % 64, 0);
    assert_int_equal(n - data, N * sizeof(double));
    assert_non_null(strstr((char *)b + 12, "'shape': (1,)"));
    assert_memory_equal(b + data + 8 * 2999, &row[2999], 8);
    free(b);
    for (int i = 0; i < N; ++i) free(names[i]);
    free(names);
    free(row);
    remove(path);
}

static void test_open_refuses(void **state)
{
    (void)state;
    cdpr_series *w = (cdpr_series *)1;
    cdpr_output_def od = cdpr_default_output_def();
    od.format = CDPR_SERIES_NONE;
    assert_int_equal(cdpr_series_open("/tmp/never", &od, NC, cols, &w), CDPR_ERR_INPUT);
    assert_null(w);
    od = cdpr_default_output_def();
    od.every = 0;
    assert_int_equal(cdpr_series_open("/tmp/never", &od, NC, cols, &w), CDPR_ERR_INPUT);
    od = cdpr_default_output_def();
    od.precision = 18;
    assert_int_equal(cdpr_series_open("/tmp/never", &od, NC, cols, &w), CDPR_ERR_INPUT);
    od = cdpr_default_output_def();
    assert_int_equal(cdpr_series_open("/nonexistent-dir/x.csv", &od, NC, cols, &w), CDPR_ERR_IO);
    assert_null(w);
    assert_int_equal(cdpr_series_close(NULL), 0);
}

/* A full disk: the write or the close reports it. */
static void test_io_error_reported(void **state)
{
    (void)state;
    FILE *probe = fopen("/dev/full", "wb");
    if (!probe) {
        print_message("no /dev/full here: skipped\n");
        return;
    }
    fclose(probe);
    double rows[NR][NC];
    fill_rows(rows);
    cdpr_output_def od = cdpr_default_output_def();
    cdpr_series *w = NULL;
    assert_int_equal(cdpr_series_open("/dev/full", &od, NC, cols, &w), CDPR_OK);
    int failed = 0;
    for (int k = 0; k < 20000 && !failed; ++k) failed = cdpr_series_write(w, rows[k % NR]) != 0;
    assert_true(failed);
    assert_int_equal(cdpr_series_close(w), -1);
}

/* The summary: RMS and max |.| of the error columns and of a difference, min/max of tensions. */
static void test_summary_statistics(void **state)
{
    (void)state;
    const char *names[] = {"t", "ez", "ez_est", "cable1_tension"};
    cdpr_summary *s = cdpr_summary_create(4, names);
    assert_int_equal(cdpr_summary_track_difference(s, "ez_est_error", "ez_est", "ez"), 0);
    assert_int_equal(cdpr_summary_track_difference(s, "x", "nope", "ez"), -1);
    const double r[3][4] = {{0, 3, 2, 100}, {1, -4, -1, 50}, {2, 0, 1, 70}};
    for (int k = 0; k < 3; ++k) cdpr_summary_add(s, r[k]);
    assert_int_equal(cdpr_summary_rows(s), 3);
    assert_near(cdpr_summary_rms(s, "ez"), sqrt((9.0 + 16.0) / 3.0), 1e-15);
    assert_near(cdpr_summary_max_abs(s, "ez"), 4.0, 0);
    assert_near(cdpr_summary_rms(s, "ez_est_error"), sqrt((1.0 + 9.0 + 1.0) / 3.0), 1e-15);
    double lo, hi;
    assert_int_equal(cdpr_summary_range(s, "cable1_tension", &lo, &hi), 0);
    assert_near(lo, 50.0, 0);
    assert_near(hi, 100.0, 0);
    assert_true(isnan(cdpr_summary_rms(s, "ex")));
    cdpr_summary_destroy(s);
}

/* summary.json, all of it, against the text written out by hand from the rows below. */
static void test_summary_json_text(void **state)
{
    (void)state;
    const char *names[] = {"t", "ez", "cable1_tension", "tower1_deflection"};
    cdpr_summary *s = cdpr_summary_create(4, names);
    const double r[3][4] = {{0, 3, 100, 0.001}, {1, -4, 50, -0.003}, {2, 0, 70, 0.002}};
    assert_int_equal(cdpr_summary_track_difference(s, "d", "ez", "cable1_tension"), 0);
    for (int k = 0; k < 3; ++k) cdpr_summary_add(s, r[k]);
    assert_int_equal(cdpr_summary_invalidate(s, "d"), 0); /* e.g. no estimator ran: null, not a number */
    assert_int_equal(cdpr_summary_invalidate(s, "nothing"), -1);
    assert_true(isnan(cdpr_summary_rms(s, "d")) && isnan(cdpr_summary_max_abs(s, "d")));
    /* a warning reported in 3 samples of 1 s, the first at 0.5 s: 3 s counted, at most the 2 s simulated */
    cdpr_warning wn = {"cable_slack", 1, 0, 0.5, 1.5, 3, 3.0, -2.5, "cable 1 \"slack\""};
    cdpr_run_info info;
    memset(&info, 0, sizeof info);
    info.n_warnings = 1;
    info.warnings = &wn;
    info.warnings_dropped = 4;
    info.scenario = "a\"b";
    info.status = "complete_with_warnings";
    info.message = "";
    info.duration = 2;
    info.stats.t = 2;
    info.stats.steps = 10;
    info.stats.rhs_evals = 60;
    info.stats.error_test_fails = 1;
    info.stats.resets = 2;
    info.stats.samples = 3;
    info.stats.init_residual = 1e-12;
    info.method = "dp45";
    info.wall_time = 0.5;
    const char *extra_names[] = {"x_extra"};
    const double extra_values[] = {-0.0};
    info.n_extra = 1;
    info.extra_names = extra_names;
    info.extra_values = extra_values;
    char *got = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&got, &n);
    assert_int_equal(cdpr_summary_write_json(s, &info, f), 0);
    fclose(f);
    /* sqrt(25 / 3) = 2.88675134594..., 10 digits */
    const char *want = "{\n"
                       "  \"scenario\": \"a\\\"b\",\n"
                       "  \"status\": \"complete_with_warnings\",\n"
                       "  \"message\": \"\",\n"
                       "  \"warnings\": [\n"
                       "    {\"code\": \"cable_slack\", \"cable\": 1, \"tower\": 0, \"first_t\": 0.5, \"last_t\": 1.5, "
                       "\"count\": 3, \"duration\": 2, \"fraction\": 1, \"extreme\": -2.5, "
                       "\"message\": \"cable 1 \\\"slack\\\"\"}\n"
                       "  ],\n"
                       "  \"warnings_dropped\": 4,\n"
                       "  \"duration\": 2,\n"
                       "  \"simulated_time\": 2,\n"
                       "  \"rows\": 3,\n"
                       "  \"errors\": {\n"
                       "    \"ez\": {\"rms\": 2.886751346, \"max_abs\": 4},\n"
                       "    \"d\": {\"rms\": null, \"max_abs\": null}\n"
                       "  },\n"
                       "  \"tensions\": {\n"
                       "    \"cable1\": {\"min\": 50, \"max\": 100}\n"
                       "  },\n"
                       "  \"tower_deflection_max\": {\n"
                       "    \"tower1\": 0.003\n"
                       "  },\n"
                       "  \"solver\": {\"method\": \"dp45\", \"steps\": 10, \"rhs_evals\": 60, \"rejected_steps\": 1, "
                       "\"restarts\": 2, \"samples\": 3, \"tower_solve_failures\": 0, \"initial_residual\": 1e-12},\n"
                       "  \"x_extra\": 0,\n"
                       "  \"timing\": {\"wall_time_s\": 0.5, \"real_time_factor\": 4}\n"
                       "}\n";
    assert_string_equal(got, want);
    free(got);
    /* the same warning as a line of text: the share of the run capped at the run */
    char line[256];
    cdpr_warning_format(&wn, 2.0, line, sizeof line);
    assert_string_equal(line, "cable_slack: cable 1 \"slack\" (2 s, 100% of the run, 3 times from t = 0.5 s to 1.5 s; extreme -2.5)");
    wn.duration = 0.5;
    wn.extreme = (double)NAN;
    cdpr_warning_format(&wn, 2.0, line, sizeof line);
    assert_string_equal(line, "cable_slack: cable 1 \"slack\" (0.5 s, 25% of the run, 3 times from t = 0.5 s to 1.5 s)");
    cdpr_summary_destroy(s);
}

/* The JSON writer's one-line objects: nested in an indented document, holding an array, misuse caught. */
static void test_json_inline_object(void **state)
{
    (void)state;
    char *got = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&got, &n);
    cdpr_json j;
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_object(&j);
    cdpr_json_key(&j, "a");
    cdpr_json_begin_inline_object(&j);
    cdpr_json_key_int(&j, "b", 1);
    cdpr_json_key(&j, "c");
    cdpr_json_begin_inline_object(&j);
    cdpr_json_end_object(&j);
    cdpr_json_key_number_array(&j, "d", 2, (const double[]){0.5, 2});
    cdpr_json_end_object(&j);
    cdpr_json_key_int(&j, "e", 3);
    cdpr_json_end_object(&j);
    assert_int_equal(cdpr_json_finish(&j), 0);
    fclose(f);
    assert_string_equal(got, "{\n  \"a\": {\"b\": 1, \"c\": {}, \"d\": [0.5, 2]},\n  \"e\": 3\n}\n");
    free(got);
    f = fopen("/dev/null", "w");
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_inline_object(&j);
    cdpr_json_end_array(&j); /* an object closed as an array */
    assert_int_equal(cdpr_json_finish(&j), -1);
    cdpr_json_init(&j, f, 0);
    cdpr_json_begin_inline_object(&j);
    cdpr_json_int(&j, 1); /* a value without a key */
    cdpr_json_end_object(&j);
    assert_int_equal(cdpr_json_finish(&j), -1);
    fclose(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_engine_columns_have_groups), cmocka_unit_test(test_group_names),
        cmocka_unit_test(test_csv_all_columns),            cmocka_unit_test(test_csv_groups_every),
        cmocka_unit_test(test_npy_layout_and_values),      cmocka_unit_test(test_npy_long_header),
        cmocka_unit_test(test_open_refuses),               cmocka_unit_test(test_io_error_reported),
        cmocka_unit_test(test_summary_statistics),         cmocka_unit_test(test_summary_json_text),
        cmocka_unit_test(test_json_inline_object),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

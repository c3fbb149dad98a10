/* test_analysis_json.c — the JSON writer: exact text, shortest round-trip numbers, escaping, non-finite
 * values and misuse. */
#include <stdlib.h>
#include <string.h>

#include "cdpr/random.h"
#include "cdpr_test.h"
#include "report/json.h"

/* the text written so far into a temporary file */
static char *slurp(FILE *f)
{
    long n = ftell(f);
    char *s = malloc((size_t)n + 1);
    rewind(f);
    size_t got = fread(s, 1, (size_t)n, f);
    s[got] = '\0';
    return s;
}

static void test_pretty_document(void **state)
{
    (void)state;
    FILE *f = tmpfile();
    assert_non_null(f);
    cdpr_json j;
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_object(&j);
    cdpr_json_key_string(&j, "name", "paper");
    double pose[3] = {0.1, -2.5, 4.0};
    cdpr_json_key_number_array(&j, "pose", 3, pose);
    cdpr_json_key(&j, "cables");
    cdpr_json_begin_array(&j);
    cdpr_json_begin_object(&j);
    cdpr_json_key_int(&j, "index", 1);
    cdpr_json_key_bool(&j, "taut", 1);
    cdpr_json_end_object(&j);
    cdpr_json_end_array(&j);
    cdpr_json_key(&j, "empty");
    cdpr_json_begin_object(&j);
    cdpr_json_end_object(&j);
    cdpr_json_key(&j, "none");
    cdpr_json_null(&j);
    cdpr_json_end_object(&j);
    assert_int_equal(cdpr_json_finish(&j), 0);
    char *s = slurp(f);
    const char *want = "{\n  \"name\": \"paper\",\n  \"pose\": [0.1, -2.5, 4],\n  \"cables\": [\n    {\n"
                       "      \"index\": 1,\n      \"taut\": true\n    }\n  ],\n  \"empty\": {},\n  \"none\": null\n}\n";
    assert_string_equal(s, want);
    assert_int_equal(cdpr_json_nonfinite(&j), 0);
    free(s);
    fclose(f);
}

static void test_compact_document(void **state)
{
    (void)state;
    FILE *f = tmpfile();
    cdpr_json j;
    cdpr_json_init(&j, f, 0);
    cdpr_json_begin_array(&j);
    cdpr_json_int(&j, -3);
    cdpr_json_string(&j, "a");
    cdpr_json_begin_object(&j);
    cdpr_json_key_number(&j, "x", 1e300);
    cdpr_json_end_object(&j);
    cdpr_json_end_array(&j);
    assert_int_equal(cdpr_json_finish(&j), 0);
    char *s = slurp(f);
    assert_string_equal(s, "[-3,\"a\",{\"x\":1e+300}]\n");
    free(s);
    fclose(f);
}

/* significant digits of a decimal text: the mantissa without sign, point, leading and trailing zeros */
static int significant_digits(const char *s)
{
    char d[40];
    int n = 0;
    for (const char *p = s; *p && *p != 'e'; ++p)
        if (*p >= '0' && *p <= '9') d[n++] = *p;
    int a = 0, b = n;
    while (a < b && d[a] == '0') ++a;
    while (b > a && d[b - 1] == '0') --b;
    return b - a;
}

/* the fewest digits that read back, by linear search */
static int fewest_digits(double v)
{
    char buf[40];
    for (int d = 1; d <= 17; ++d) {
        snprintf(buf, sizeof buf, "%.*g", d, v);
        if (strtod(buf, NULL) == v) return d;
    }
    return 99;
}

static void check_number(double v)
{
    char buf[40];
    cdpr_json_format_double(v, buf, sizeof buf);
    if (strtod(buf, NULL) != v) {
        print_error("%.17g printed as %s\n", v, buf);
        fail();
    }
    if (v != 0.0) assert_int_equal(significant_digits(buf), fewest_digits(v));
}

/* every finite double reads back exactly, with the fewest significant digits */
static void test_numbers_round_trip(void **state)
{
    (void)state;
    cdpr_rng rng;
    cdpr_rng_seed(&rng, 7, 1);
    for (int k = 0; k < 20000; ++k) {
        uint64_t bits = cdpr_rng_next(&rng);
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v)) check_number(v);
        check_number(cdpr_rng_uniform(&rng) * 100.0); /* ordinary magnitudes too */
        check_number((double)(long)(cdpr_rng_uniform(&rng) * 1e6));
    }
    struct { double v; const char *s; } fixed[] = {
        {0.1, "0.1"}, {1.0 / 3.0, "0.3333333333333333"}, {-0.0, "0"}, {0.0, "0"}, {350.0, "350"},
        {950.0, "950"}, {-2.5, "-2.5"}, {9.81, "9.81"}, {1e10, "10000000000"}, {1e20, "1e+20"},
        {1e-7, "1e-07"}, {0.001, "0.001"}, {5e-324, "5e-324"}, {1.7976931348623157e308, "1.7976931348623157e+308"}};
    char buf[40];
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; ++i) {
        cdpr_json_format_double(fixed[i].v, buf, sizeof buf);
        assert_string_equal(buf, fixed[i].s);
    }
    cdpr_json_format_double((double)NAN, buf, sizeof buf);
    assert_string_equal(buf, "null");
}

static void test_nonfinite_become_null(void **state)
{
    (void)state;
    FILE *f = tmpfile();
    cdpr_json j;
    cdpr_json_init(&j, f, 0);
    cdpr_json_begin_object(&j);
    cdpr_json_key_number(&j, "ok", 2.0);
    double v[3] = {1.0, (double)NAN, (double)INFINITY};
    cdpr_json_key_number_array(&j, "length", 3, v);
    cdpr_json_key_number(&j, "later", -(double)INFINITY);
    cdpr_json_end_object(&j);
    assert_int_equal(cdpr_json_finish(&j), 0);
    char *s = slurp(f);
    assert_string_equal(s, "{\"ok\":2,\"length\":[1,null,null],\"later\":null}\n");
    assert_int_equal(cdpr_json_nonfinite(&j), 3);
    assert_string_equal(cdpr_json_first_nonfinite(&j), "length");
    free(s);
    fclose(f);
}

static void test_string_escaping(void **state)
{
    (void)state;
    FILE *f = tmpfile();
    cdpr_json j;
    cdpr_json_init(&j, f, 0);
    /* quotes, backslash, control characters, valid UTF-8 (e, degree, euro, an emoji), and invalid bytes:
     * a lone continuation byte, an overlong encoding, a surrogate, a truncated sequence at the end */
    cdpr_json_string(&j, "a\"b\\c\n\t\x01 \xc3\xa9\xc2\xb0\xe2\x82\xac\xf0\x9f\x98\x80 \x80 \xc0\xaf \xed\xa0\x80 \xe2\x82");
    assert_int_equal(cdpr_json_finish(&j), 0);
    char *s = slurp(f);
    assert_string_equal(s, "\"a\\\"b\\\\c\\n\\t\\u0001 \xc3\xa9\xc2\xb0\xe2\x82\xac\xf0\x9f\x98\x80 \xef\xbf\xbd "
                           "\xef\xbf\xbd\xef\xbf\xbd \xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd \xef\xbf\xbd\xef\xbf\xbd\"\n");
    free(s);
    fclose(f);
}

static void test_misuse_is_reported(void **state)
{
    (void)state;
    FILE *f = tmpfile();
    cdpr_json j;
    /* a value in an object without a key */
    cdpr_json_init(&j, f, 0);
    cdpr_json_begin_object(&j);
    cdpr_json_number(&j, 1.0);
    cdpr_json_end_object(&j);
    assert_int_equal(cdpr_json_finish(&j), -1);
    /* unbalanced */
    cdpr_json_init(&j, f, 0);
    cdpr_json_begin_array(&j);
    assert_int_equal(cdpr_json_finish(&j), -1);
    /* wrong closer */
    cdpr_json_init(&j, f, 0);
    cdpr_json_begin_array(&j);
    cdpr_json_end_object(&j);
    assert_int_equal(cdpr_json_finish(&j), -1);
    /* a key in an array, two top-level values, nothing at all */
    cdpr_json_init(&j, f, 0);
    cdpr_json_begin_array(&j);
    cdpr_json_key(&j, "x");
    cdpr_json_end_array(&j);
    assert_int_equal(cdpr_json_finish(&j), -1);
    cdpr_json_init(&j, f, 0);
    cdpr_json_int(&j, 1);
    cdpr_json_int(&j, 2);
    assert_int_equal(cdpr_json_finish(&j), -1);
    cdpr_json_init(&j, f, 0);
    assert_int_equal(cdpr_json_finish(&j), -1);
    /* too deep: refused, never past the fixed stack */
    cdpr_json_init(&j, f, 0);
    for (int k = 0; k < CDPR_JSON_MAX_DEPTH + 5; ++k) cdpr_json_begin_array(&j);
    for (int k = 0; k < CDPR_JSON_MAX_DEPTH + 5; ++k) cdpr_json_end_array(&j);
    assert_int_equal(cdpr_json_finish(&j), -1);
    fclose(f);
}

static void test_io_error_is_reported(void **state)
{
    (void)state;
    FILE *f = fopen("/dev/full", "w");
    if (!f) skip();
    cdpr_json j;
    cdpr_json_init(&j, f, 2);
    cdpr_json_begin_object(&j);
    for (int k = 0; k < 2000; ++k) cdpr_json_key_number(&j, "value", k);
    cdpr_json_end_object(&j);
    assert_int_equal(cdpr_json_finish(&j), -1);
    fclose(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pretty_document),     cmocka_unit_test(test_compact_document),
        cmocka_unit_test(test_numbers_round_trip),  cmocka_unit_test(test_nonfinite_become_null),
        cmocka_unit_test(test_string_escaping),     cmocka_unit_test(test_misuse_is_reported),
        cmocka_unit_test(test_io_error_is_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

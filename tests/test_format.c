/* test_format.c — the double formatter (cdpr_format_double) against the C library's printf and strtod:
 * every precision 1..17 over millions of random doubles and the edge cases (subnormals, powers of ten
 * and their neighbours, exact and near halfway cases, +-0, the largest double, inf, nan); its table
 * of powers of ten and its exponent estimate checked with big-integer arithmetic written here; the
 * CSV row writer against the fprintf loop it replaced. */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <locale.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cdpr/report.h"
#include "cdpr_test.h"
#include "report/fmt.h"
#include "report/pow10_table.h"

/* ---- a small independent big-integer (base 2^32, little-endian) ---- */

enum { TB_WORDS = 80 };
typedef struct tbig {
    uint32_t w[TB_WORDS];
    int n;
} tbig;

static void tb_norm(tbig *a)
{
    while (a->n > 0 && a->w[a->n - 1] == 0) a->n--;
}

static void tb_set(tbig *a, uint64_t v)
{
    memset(a, 0, sizeof *a);
    a->w[0] = (uint32_t)v;
    a->w[1] = (uint32_t)(v >> 32);
    a->n = 2;
    tb_norm(a);
}

static void tb_mul(tbig *r, const tbig *a, const tbig *b)
{
    tbig t;
    memset(&t, 0, sizeof t);
    for (int i = 0; i < a->n; ++i) {
        uint64_t carry = 0;
        for (int j = 0; j < b->n; ++j) {
            uint64_t cur = (uint64_t)a->w[i] * b->w[j] + t.w[i + j] + carry;
            t.w[i + j] = (uint32_t)cur;
            carry = cur >> 32;
        }
        for (int k = i + b->n; carry; ++k) {
            uint64_t cur = (uint64_t)t.w[k] + carry;
            t.w[k] = (uint32_t)cur;
            carry = cur >> 32;
        }
    }
    t.n = a->n + b->n;
    tb_norm(&t);
    *r = t;
}

static void tb_pow(tbig *r, uint32_t base, int e)
{
    tbig b;
    tb_set(r, 1);
    tb_set(&b, base);
    for (int k = 0; k < e; ++k) tb_mul(r, r, &b);
}

static void tb_shl(tbig *a, int bits)
{
    tbig t;
    memset(&t, 0, sizeof t);
    int words = bits / 32, r = bits % 32;
    for (int i = 0; i < a->n; ++i) {
        uint64_t v = (uint64_t)a->w[i] << r;
        t.w[i + words] |= (uint32_t)v;
        t.w[i + words + 1] |= (uint32_t)(v >> 32);
    }
    t.n = a->n + words + 1;
    tb_norm(&t);
    *a = t;
}

static int tb_cmp(const tbig *a, const tbig *b)
{
    if (a->n != b->n) return a->n < b->n ? -1 : 1;
    for (int i = a->n - 1; i >= 0; --i)
        if (a->w[i] != b->w[i]) return a->w[i] < b->w[i] ? -1 : 1;
    return 0;
}

static void tb_from128(tbig *a, uint64_t hi, uint64_t lo)
{
    tb_set(a, lo);
    a->w[2] = (uint32_t)hi;
    a->w[3] = (uint32_t)(hi >> 32);
    a->n = 4;
    tb_norm(a);
}

/* The table: P * 2^e <= 10^s < (P + 1) * 2^e, P in [2^127, 2^128). */
static void test_pow10_table_exact(void **state)
{
    (void)state;
    for (int s = FMT_POW10_MIN; s <= FMT_POW10_MAX; ++s) {
        const fmt_pow10 *p = &fmt_pow10_table[s - FMT_POW10_MIN];
        assert_true(p->hi >> 63); /* P >= 2^127 */
        tbig P, P1, ten;
        tb_from128(&P, p->hi, p->lo);
        uint64_t lo1 = p->lo + 1, hi1 = p->hi + (lo1 == 0);
        tb_from128(&P1, hi1, lo1);
        if (hi1 < p->hi) P1.w[4] = 1, P1.n = 5; /* P + 1 = 2^128 */
        tb_pow(&ten, 10, s >= 0 ? s : -s);
        /* s >= 0: compare P * 2^e with 10^s; s < 0: P * 2^e vs 1 / 10^-s  <=>  P * 10^-s vs 2^-e */
        tbig lhs = P, lhs1 = P1, rhs;
        if (s >= 0) {
            rhs = ten;
            if (p->e >= 0) {
                tb_shl(&lhs, p->e);
                tb_shl(&lhs1, p->e);
            } else {
                tb_shl(&rhs, -p->e);
            }
        } else {
            tb_mul(&lhs, &lhs, &ten);
            tb_mul(&lhs1, &lhs1, &ten);
            tb_set(&rhs, 1);
            tb_shl(&rhs, -p->e);
        }
        if (!(tb_cmp(&lhs, &rhs) <= 0 && tb_cmp(&rhs, &lhs1) < 0)) {
            print_error("table entry for 10^%d is not floor(10^s / 2^e)\n", s);
            fail();
        }
    }
}

/* floor(e log10 2) = k  <=>  10^k <= 2^e < 10^(k+1) */
static void test_floor_log10_pow2(void **state)
{
    (void)state;
    for (int e = -1100; e <= 1100; ++e) {
        int k = cdpr_fmt_floor_log10_pow2(e);
        tbig two, lo, hi;
        tb_set(&two, 1);
        tb_shl(&two, e >= 0 ? e : -e);
        if (e >= 0) {
            assert_true(k >= 0);
            tb_pow(&lo, 10, k);
            tb_pow(&hi, 10, k + 1);
            assert_true(tb_cmp(&lo, &two) <= 0 && tb_cmp(&two, &hi) < 0);
        } else {
            /* 10^k <= 2^e  <=>  2^-e <= 10^-k;  2^e < 10^(k+1)  <=>  10^(-k-1) < 2^-e */
            assert_true(k < 0);
            tb_pow(&lo, 10, -k);
            tb_pow(&hi, 10, -k - 1);
            assert_true(tb_cmp(&two, &lo) <= 0 && tb_cmp(&hi, &two) < 0);
        }
    }
}

/* ---- against printf ---- */

static uint64_t rng_state = 0x9E3779B97F4A7C15u;
static uint64_t rnd(void)
{
    /* splitmix64 */
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

static double from_bits(uint64_t b)
{
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

static long n_checked, n_slow;

/* Checks v at precision p against snprintf; returns 0 or fails the test. */
static void check(double v, int p)
{
    char got[CDPR_FORMAT_MAX], want[64];
    int slow = 0;
    int len = cdpr_fmt_g(got, v, p, &slow);
    snprintf(want, sizeof want, "%.*g", p, v);
    n_checked++;
    n_slow += slow;
    if (strcmp(got, want) != 0 || len != (int)strlen(want)) {
        print_error("%.*g: v = %a, precision %d: got \"%s\" (length %d)\n", p, v, v, p, got, len);
        fail();
    }
}

static void check_all_p(double v)
{
    for (int p = 1; p <= 17; ++p) check(v, p);
}

static void test_edge_cases(void **state)
{
    (void)state;
    const double fixed[] = {0.0, -0.0, 1.0, -1.0, DBL_MAX, -DBL_MAX, DBL_MIN, -DBL_MIN, DBL_TRUE_MIN, -DBL_TRUE_MIN,
                            DBL_EPSILON, 0.1, 0.5, 1.5, 2.5, 9.5, 0.25, 0.125, 0.375, 123456789012345678.0,
                            9.999999999999999e22, 1e23, 5e-324, 2.2250738585072009e-308, 1e-4, 9.9999e-5, 0.0001,
                            99999.5, 1e17, 1e16, 9007199254740993.0, 4.35, 0.15, 1e21, 1e22, HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; ++i) check_all_p(fixed[i]);
    check_all_p((double)NAN);
    check_all_p(-(double)NAN);
    /* powers of ten and their neighbours, every decimal exponent of a double */
    for (int k = -323; k <= 308; ++k) {
        char s[16];
        snprintf(s, sizeof s, "1e%d", k);
        double v = strtod(s, NULL);
        double w = v;
        for (int j = 0; j < 3; ++j) w = nextafter(w, 0.0);
        for (int j = 0; j < 7; ++j, w = nextafter(w, HUGE_VAL)) {
            check_all_p(w);
            check_all_p(-w);
        }
    }
    /* every binary exponent: 2^e and its neighbours, the largest mantissa */
    for (int e = -1074; e <= 1023; ++e) {
        double v = ldexp(1.0, e);
        check_all_p(v);
        check_all_p(nextafter(v, 0.0));
        check_all_p(nextafter(v, HUGE_VAL));
    }
    /* subnormals */
    for (int i = 0; i < 20000; ++i) check(from_bits(rnd() & ((UINT64_C(1) << 52) - 1)), 1 + (int)(rnd() % 17));
    /* the gaps of the %g layout: exponents -5..-3 and p-1..p around the switch to e-notation */
    for (int p = 1; p <= 17; ++p)
        for (int k = -6; k <= 18; ++k)
            for (int i = 0; i < 200; ++i) check(((double)(rnd() >> 11) * 0x1p-53 * 9.0 + 1.0) * pow(10.0, k), p);
}

/* Exact ties (binary fractions with a short decimal expansion) and values within an ulp of a tie. */
static void test_halfway_cases(void **state)
{
    (void)state;
    long slow_before = n_slow;
    /* exact: odd / 2^j has exactly j decimals; at p = (its digits - 1) it is a tie */
    for (int j = 1; j <= 30; ++j)
        for (int i = 0; i < 400; ++i) {
            double v = ldexp((double)(2 * (rnd() % 100000) + 1), -j);
            check_all_p(v);
            check_all_p(-v);
        }
    /* integers + 1/2 and larger exact ties: (2n+1) * 5 * 10^k / 10 */
    for (int i = 0; i < 20000; ++i) check_all_p((double)(rnd() % 10000000) + 0.5);
    for (int i = 0; i < 5000; ++i) check_all_p((double)((rnd() % 1000000) * 10 + 5) * 1e3);
    /* the doubles nearest to decimal ties D + 1/2 at the last kept digit, and their neighbours */
    for (int p = 1; p <= 17; ++p)
        for (int i = 0; i < 3000; ++i) {
            uint64_t lo = 1, span;
            for (int k = 1; k < p; ++k) lo *= 10;
            span = 9 * lo;
            uint64_t D = lo + rnd() % span;
            int X = (int)(rnd() % 600) - 300;
            char s[64];
            snprintf(s, sizeof s, "%llu5e%d", (unsigned long long)D, X - p);
            double v = strtod(s, NULL);
            check(nextafter(v, 0.0), p);
            check(v, p);
            check(nextafter(v, HUGE_VAL), p);
        }
    /* the exact comparison must have been needed, and right, many times */
    assert_true(n_slow - slow_before > 20000);
}

static void test_random_doubles(void **state)
{
    (void)state;
    /* every bit pattern equally likely: all exponents */
    for (int i = 0; i < 150000; ++i) check_all_p(from_bits(rnd()));
    /* values like a simulation's: a few units to a few thousand, both signs, mm to km */
    for (int i = 0; i < 150000; ++i) {
        double v = ((double)(rnd() >> 11) * 0x1p-53 - 0.5) * pow(10.0, (int)(rnd() % 12) - 6);
        check_all_p(v);
    }
    /* the default precision, a million more */
    for (int i = 0; i < 1000000; ++i) check(((double)(rnd() >> 11) * 0x1p-53 - 0.5) * 4000.0, 10);
    print_message("checked %ld numbers against printf, %ld by the exact path\n", n_checked, n_slow);
}

/* 17 digits identify every double: strtod gives the same bits back. */
static void test_round_trip(void **state)
{
    (void)state;
    for (int i = 0; i < 500000; ++i) {
        double v = from_bits(rnd());
        if (isnan(v)) continue;
        char s[CDPR_FORMAT_MAX];
        assert_true(cdpr_format_double(s, v, 17) > 0);
        double w = strtod(s, NULL);
        assert_memory_equal(&v, &w, sizeof v);
    }
}

static void test_public_api(void **state)
{
    (void)state;
    char s[CDPR_FORMAT_MAX];
    assert_int_equal(cdpr_format_double(s, 2.5, 1), 1);
    assert_string_equal(s, "2"); /* tie to even */
    assert_int_equal(cdpr_format_double(s, 3.5, 1), 1);
    assert_string_equal(s, "4");
    cdpr_format_double(s, 0.125, 2);
    assert_string_equal(s, "0.12");
    cdpr_format_double(s, 1e-5, 10);
    assert_string_equal(s, "1e-05");
    cdpr_format_double(s, -DBL_MAX, 17);
    assert_string_equal(s, "-1.7976931348623157e+308");
    cdpr_format_double(s, 123456.0, 5);
    assert_string_equal(s, "1.2346e+05");
    assert_int_equal(cdpr_format_double(s, 1.0, 0), -1);
    assert_string_equal(s, "");
    assert_int_equal(cdpr_format_double(s, 1.0, 18), -1);
}

/* A locale with a decimal comma changes printf, not the formatter. */
static void test_locale_independent(void **state)
{
    (void)state;
    const char *names[] = {"de_DE.UTF-8", "fr_FR.UTF-8", "de_DE", "C.UTF-8"};
    const char *set = NULL;
    for (size_t i = 0; i < sizeof names / sizeof names[0] && !set; ++i) set = setlocale(LC_NUMERIC, names[i]);
    char s[CDPR_FORMAT_MAX], p[64];
    cdpr_format_double(s, 1.5, 10);
    snprintf(p, sizeof p, "%.10g", 1.5);
    print_message("locale %s: printf writes %s\n", set ? set : "(none installed)", p);
    assert_string_equal(s, "1.5");
    setlocale(LC_NUMERIC, "C");
}

/* The CSV writer writes what the fprintf loop it replaced wrote, -0 as 0, long rows too. */
static void test_csv_row_matches_fprintf(void **state)
{
    (void)state;
    enum { N = 400 };
    double row[N];
    for (int trial = 0; trial < 200; ++trial) {
        int n = 1 + (int)(rnd() % N), p = 1 + (int)(rnd() % 17);
        for (int i = 0; i < n; ++i) {
            uint64_t r = rnd() % 8;
            row[i] = r == 0 ? -0.0 : r == 1 ? 0.0 : r == 2 ? from_bits(rnd()) : ((double)(rnd() >> 11) * 0x1p-53 - 0.5) * 1e3;
        }
        char *a = NULL, *b = NULL;
        size_t na = 0, nb = 0;
        FILE *fa = open_memstream(&a, &na), *fb = open_memstream(&b, &nb);
        assert_int_equal(cdpr_csv_write_row(fa, n, row, p), 0);
        for (int i = 0; i < n; ++i) fprintf(fb, "%s%.*g", i ? "," : "", p, row[i] == 0.0 ? 0.0 : row[i]);
        fputc('\n', fb);
        fclose(fa);
        fclose(fb);
        assert_int_equal(na, nb);
        assert_memory_equal(a, b, na);
        free(a);
        free(b);
    }
    assert_int_equal(cdpr_csv_write_row(stdout, 1, row, 0), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pow10_table_exact),  cmocka_unit_test(test_floor_log10_pow2),
        cmocka_unit_test(test_edge_cases),         cmocka_unit_test(test_halfway_cases),
        cmocka_unit_test(test_random_doubles),     cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_public_api),         cmocka_unit_test(test_locale_independent),
        cmocka_unit_test(test_csv_row_matches_fprintf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

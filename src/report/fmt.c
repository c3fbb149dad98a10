/* fmt.c — a double as the text printf("%.*g") writes in the C locale, in a tenth of its time.
 *
 * Method (fixed number of significant digits, p <= 17):
 *  1. v = mn * 2^qn with a 64-bit mantissa mn in [2^63, 2^64); k0 = floor(log10(2^e2)) where
 *     2^e2 <= v < 2^(e2+1), so the decimal exponent k of v is k0 or k0 + 1.
 *  2. N = v * 10^s with s = p - 1 - k0 lies in [10^(p-1), 10^(p+1)). It is computed from a table of
 *     10^s rounded down to 128-bit mantissas (pow10_table.h): N's integer part I and 64 bits F of its
 *     fraction come out of one 64 x 128-bit product. The computed N is below the true one by less
 *     than 2 units of F (the table's and the product's truncations, both downwards).
 *  3. If I has p + 1 digits, the last one goes into the rounding remainder and the exponent is k0 + 1.
 *     The remainder decides the rounding (to nearest); only when it lies within the error bound of
 *     the tie (1/2 of the last kept digit) is the answer not certain. Then v * 10^s is compared with
 *     the tie exactly, in big-integer arithmetic; an exact tie rounds to the even digit, as glibc
 *     does. This happens for exact ties (2.5 to one digit) and for about 1 double in 2^61 otherwise.
 *  4. A carry to 10^p adds one to the exponent. The p digits, without trailing zeros, are laid out
 *     as %g does: fixed notation when -4 <= exponent < p, else d.ddde+XX.
 * No locale, no allocation, no state: safe from any thread. */
#include "report/fmt.h"

#include <string.h>

#include "report/pow10_table.h"

#if !defined(__SIZEOF_INT128__)
#error "fmt.c needs a 128-bit integer type (GCC or Clang on a 64-bit target)"
#endif
__extension__ typedef unsigned __int128 fmt_u128;

static const char fmt_digits2[200] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                     "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                     "8081828384858687888990919293949596979899";

static const uint64_t fmt_pow10_u64[19] = {1u,
                                           10u,
                                           100u,
                                           1000u,
                                           10000u,
                                           100000u,
                                           1000000u,
                                           10000000u,
                                           100000000u,
                                           1000000000u,
                                           10000000000u,
                                           100000000000u,
                                           1000000000000u,
                                           10000000000000u,
                                           100000000000000u,
                                           1000000000000000u,
                                           10000000000000000u,
                                           100000000000000000u,
                                           1000000000000000000u};

int cdpr_fmt_floor_log10_pow2(int e)
{
    /* 78913 / 2^18 approximates log10(2) closely enough that the floor is exact for |e| <= 1650 */
    return e >= 0 ? (int)(((uint32_t)e * 78913u) >> 18) : -(int)((((uint32_t)-e * 78913u) >> 18) + 1u);
}

/* ---- the exact comparison (rare path) ---- */

enum { FMT_BIG_WORDS = 40 }; /* 1280 bits; the operands reach ~850 */

typedef struct fmt_big {
    uint32_t w[FMT_BIG_WORDS]; /* little-endian base-2^32 digits */
    int n;                     /* words in use (no leading zero word) */
} fmt_big;

static void big_set(fmt_big *b, uint64_t v)
{
    b->w[0] = (uint32_t)v;
    b->w[1] = (uint32_t)(v >> 32);
    b->n = b->w[1] ? 2 : b->w[0] ? 1 : 0;
}

static void big_mul_small(fmt_big *b, uint32_t f)
{
    uint64_t carry = 0;
    for (int i = 0; i < b->n; ++i) {
        carry += (uint64_t)b->w[i] * f;
        b->w[i] = (uint32_t)carry;
        carry >>= 32;
    }
    if (carry) b->w[b->n++] = (uint32_t)carry;
}

static void big_mul_pow5(fmt_big *b, int e)
{
    static const uint32_t pow5[14] = {1u,      5u,       25u,       125u,       625u,        3125u,      15625u,
                                      78125u,  390625u,  1953125u,  9765625u,   48828125u,   244140625u, 1220703125u};
    for (; e >= 13; e -= 13) big_mul_small(b, pow5[13]);
    if (e > 0) big_mul_small(b, pow5[e]);
}

static void big_shl(fmt_big *b, int bits)
{
    if (b->n == 0) return;
    int words = bits / 32, r = bits % 32;
    if (r) {
        uint32_t top = b->w[b->n - 1] >> (32 - r);
        for (int i = b->n - 1; i > 0; --i) b->w[i] = (b->w[i] << r) | (b->w[i - 1] >> (32 - r));
        b->w[0] <<= r;
        if (top) b->w[b->n++] = top;
    }
    if (words) {
        memmove(b->w + words, b->w, sizeof b->w[0] * (size_t)b->n);
        memset(b->w, 0, sizeof b->w[0] * (size_t)words);
        b->n += words;
    }
}

static int big_cmp(const fmt_big *a, const fmt_big *b)
{
    if (a->n != b->n) return a->n < b->n ? -1 : 1;
    for (int i = a->n - 1; i >= 0; --i)
        if (a->w[i] != b->w[i]) return a->w[i] < b->w[i] ? -1 : 1;
    return 0;
}

/* Sign of 2 * m * 2^q * 10^s - h2, exactly. */
static int cmp_exact(uint64_t m, int q, int s, uint64_t h2)
{
    fmt_big a, b;
    big_set(&a, m);
    big_set(&b, h2);
    int e2 = q + s + 1, e5 = s;
    if (e5 >= 0) big_mul_pow5(&a, e5);
    else big_mul_pow5(&b, -e5);
    if (e2 >= 0) big_shl(&a, e2);
    else big_shl(&b, -e2);
    return big_cmp(&a, &b);
}

/* ---- layout ---- */

/* Writes the 8 decimal digits of x < 10^8, zero-padded, into out[0..8). */
static void put8(char *out, uint32_t x)
{
    const uint32_t a = x / 10000u, b = x % 10000u;
    memcpy(out, fmt_digits2 + 2 * (a / 100u), 2);
    memcpy(out + 2, fmt_digits2 + 2 * (a % 100u), 2);
    memcpy(out + 4, fmt_digits2 + 2 * (b / 100u), 2);
    memcpy(out + 6, fmt_digits2 + 2 * (b % 100u), 2);
}

/* Writes the 18 decimal digits of d < 10^18, zero-padded, into out[0..18): two independent 8-digit
 * blocks in 32-bit arithmetic and a 2-digit head. */
static void put18(char *out, uint64_t d)
{
    const uint64_t top = d / 100000000u;
    const uint32_t low = (uint32_t)(d - top * 100000000u);
    const uint32_t head = (uint32_t)(top / 100000000u);
    const uint32_t mid = (uint32_t)(top - (uint64_t)head * 100000000u);
    memcpy(out, fmt_digits2 + 2 * head, 2);
    put8(out + 2, mid);
    put8(out + 10, low);
}

static char *put_special(char *o, const char *s)
{
    size_t n = strlen(s);
    memcpy(o, s, n);
    return o + n;
}

int cdpr_fmt_g(char *buf, double v, int p, int *slow)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    char *o = buf;
    const int neg = (int)(bits >> 63);
    const uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);
    const int bexp = (int)((bits >> 52) & 0x7ff);
    if (slow) *slow = 0;
    if (neg) *o++ = '-';
    if (bexp == 0x7ff) {
        o = put_special(o, frac ? "nan" : "inf");
        *o = 0;
        return (int)(o - buf);
    }
    if (bexp == 0 && frac == 0) {
        *o++ = '0';
        *o = 0;
        return (int)(o - buf);
    }
    /* 1. v = m * 2^q exactly; mn * 2^qn with the leading bit at 63 */
    const uint64_t m = bexp ? frac | (UINT64_C(1) << 52) : frac;
    const int q = bexp ? bexp - 1075 : -1074;
    const int lz = __builtin_clzll(m);
    const uint64_t mn = m << lz;
    const int qn = q - lz;
    const int k0 = cdpr_fmt_floor_log10_pow2(qn + 63);

    /* 2. N = v * 10^s: integer part I, fraction bits F */
    const int s = p - 1 - k0;
    const fmt_pow10 *pw = &fmt_pow10_table[s - FMT_POW10_MIN];
    const fmt_u128 lo = (fmt_u128)mn * pw->lo;
    const fmt_u128 hi = (fmt_u128)mn * pw->hi + (lo >> 64); /* floor(mn * P / 2^64) */
    const int sh = -(64 + qn + pw->e);                      /* N = hi / 2^sh, sh in [67, 127] */
    const fmt_u128 t = hi >> (sh - 64);
    uint64_t I = (uint64_t)(t >> 64);
    const uint64_t F = (uint64_t)t;

    /* 3. round to p digits */
    int X = k0, up, certain;
    uint64_t h2; /* twice the tie point at scale s, for the exact comparison */
    if (I >= fmt_pow10_u64[p]) {
        const unsigned r = (unsigned)(I % 10);
        I /= 10;
        X = k0 + 1;
        up = r > 5 || (r == 5 && F != 0);
        certain = up || r < 4 || (r == 4 && F < UINT64_MAX - 1);
        h2 = 20 * I + 10;
    } else {
        const uint64_t half = UINT64_C(1) << 63;
        up = F > half;
        certain = up || F < half - 1;
        h2 = 2 * I + 1;
    }
    if (!certain) {
        const int c = cmp_exact(m, q, s, h2);
        up = c > 0 || (c == 0 && (I & 1));
        if (slow) *slow = 1;
    }
    I += (uint64_t)up;
    if (I == fmt_pow10_u64[p]) {
        I = fmt_pow10_u64[p - 1];
        X++;
    }

    /* 4. layout: the p digits, nd of them significant (trailing zeros dropped). The copies have
     * fixed sizes and may write past the text's end, within the first FMT_MAX (40) bytes of buf. */
    char dg_buf[36];
    put18(dg_buf, I);
    memset(dg_buf + 18, '0', 18);
    const char *dg = dg_buf + 18 - p;
    int nd = p;
    while (nd > 1 && dg[nd - 1] == '0') nd--;
    if (X < -4 || X >= p) {
        o[0] = dg[0];
        o[1] = '.';
        memcpy(o + 2, dg + 1, 16);
        o += nd > 1 ? nd + 1 : 1;
        int ax = X < 0 ? -X : X;
        o[0] = 'e';
        o[1] = X < 0 ? '-' : '+';
        o += 2;
        if (ax >= 100) {
            *o++ = (char)('0' + ax / 100);
            ax %= 100;
        }
        memcpy(o, fmt_digits2 + 2 * ax, 2);
        o += 2;
    } else if (X >= 0) {
        memcpy(o, dg, 17);
        if (nd <= X + 1) {
            o += X + 1;
        } else {
            o[X + 1] = '.';
            memcpy(o + X + 2, dg + X + 1, 16);
            o += nd + 1;
        }
    } else {
        const int z = -X - 1;
        memcpy(o, "0.000", 5);
        memcpy(o + 2 + z, dg, 17);
        o += 2 + z + nd;
    }
    *o = 0;
    return (int)(o - buf);
}

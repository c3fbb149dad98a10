/* json.c — the streaming JSON writer (json.h). */
#include "report/json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void put(cdpr_json *j, const char *s, size_t n)
{
    if (n && fwrite(s, 1, n, j->f) != n) j->io_error = 1;
}

static void puts_(cdpr_json *j, const char *s) { put(j, s, strlen(s)); }

/* 1 when the innermost level (or an enclosing one) is an inline array or object */
static int is_inline(const cdpr_json *j)
{
    for (int d = 0; d < j->depth; ++d)
        if (j->kind[d] == 'A' || j->kind[d] == 'O') return 1;
    return 0;
}

/* 1 when level d is an object ('o', or 'O' written on one line) */
static int is_object(const cdpr_json *j, int d) { return j->kind[d] == 'o' || j->kind[d] == 'O'; }

static void newline(cdpr_json *j, int level)
{
    static const char spaces[] = "                                ";
    put(j, "\n", 1);
    long n = (long)level * j->indent;
    while (n > 0) {
        size_t k = n > 32 ? 32 : (size_t)n;
        put(j, spaces, k);
        n -= (long)k;
    }
}

/* separator and indentation before an element of the innermost container (a key or an array value) */
static void before_item(cdpr_json *j)
{
    int d = j->depth - 1;
    if (j->count[d] > 0) puts_(j, j->indent && !is_inline(j) ? "," : (j->indent ? ", " : ","));
    if (j->indent && !is_inline(j)) newline(j, j->depth);
    j->count[d]++;
}

/* what must come before any value; returns 0 when a value may be written here */
static int before_value(cdpr_json *j)
{
    if (j->depth == 0) {
        if (j->top_done) { j->misuse = 1; return -1; }
        return 0;
    }
    if (is_object(j, j->depth - 1)) {
        if (!j->have_key) { j->misuse = 1; return -1; }
        j->have_key = 0;
        return 0;
    }
    before_item(j);
    return 0;
}

static void after_value(cdpr_json *j)
{
    if (j->depth == 0) j->top_done = 1;
}

void cdpr_json_init(cdpr_json *j, FILE *f, int indent)
{
    memset(j, 0, sizeof *j);
    j->f = f;
    j->indent = indent < 0 ? 0 : (indent > 8 ? 8 : indent);
}

static void open_(cdpr_json *j, char kind, const char *text)
{
    if (before_value(j) != 0) return;
    if (j->depth >= CDPR_JSON_MAX_DEPTH) { j->misuse = 1; return; }
    puts_(j, text);
    j->kind[j->depth] = kind;
    j->count[j->depth] = 0;
    j->depth++;
}

static void close_(cdpr_json *j, int object, const char *text)
{
    if (j->depth == 0) { j->misuse = 1; return; }
    char k = j->kind[j->depth - 1];
    if (object != (k == 'o' || k == 'O') || j->have_key) { j->misuse = 1; return; }
    int inl = is_inline(j);
    j->depth--;
    if (j->count[j->depth] > 0 && j->indent && !inl) newline(j, j->depth);
    puts_(j, text);
    after_value(j);
}

void cdpr_json_begin_object(cdpr_json *j) { open_(j, 'o', "{"); }
void cdpr_json_begin_inline_object(cdpr_json *j) { open_(j, 'O', "{"); }
void cdpr_json_end_object(cdpr_json *j) { close_(j, 1, "}"); }
void cdpr_json_begin_array(cdpr_json *j) { open_(j, 'a', "["); }
void cdpr_json_end_array(cdpr_json *j) { close_(j, 0, "]"); }

/* Writes s as a JSON string: escapes, and every byte that is not part of a valid UTF-8 sequence as U+FFFD. */
static void write_string(cdpr_json *j, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    put(j, "\"", 1);
    while (*p) {
        unsigned char c = *p;
        if (c < 0x80) {
            char esc[8];
            switch (c) {
            case '"': puts_(j, "\\\""); break;
            case '\\': puts_(j, "\\\\"); break;
            case '\n': puts_(j, "\\n"); break;
            case '\r': puts_(j, "\\r"); break;
            case '\t': puts_(j, "\\t"); break;
            case '\b': puts_(j, "\\b"); break;
            case '\f': puts_(j, "\\f"); break;
            default:
                if (c < 0x20) {
                    snprintf(esc, sizeof esc, "\\u%04x", c);
                    puts_(j, esc);
                } else put(j, (const char *)p, 1);
            }
            ++p;
            continue;
        }
        /* the length of a valid sequence starting at p, 0 if invalid (RFC 3629 table) */
        int n = 0;
        unsigned char lo = 0x80, hi = 0xBF;
        if (c >= 0xC2 && c <= 0xDF) n = 2;
        else if (c == 0xE0) { n = 3; lo = 0xA0; }
        else if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) n = 3;
        else if (c == 0xED) { n = 3; hi = 0x9F; }
        else if (c == 0xF0) { n = 4; lo = 0x90; }
        else if (c >= 0xF1 && c <= 0xF3) n = 4;
        else if (c == 0xF4) { n = 4; hi = 0x8F; }
        int ok = n > 0;
        for (int k = 1; ok && k < n; ++k) {
            unsigned char lim_lo = k == 1 ? lo : 0x80, lim_hi = k == 1 ? hi : 0xBF;
            if (p[k] < lim_lo || p[k] > lim_hi) ok = 0;
        }
        if (ok) {
            put(j, (const char *)p, (size_t)n);
            p += n;
        } else {
            puts_(j, "\xEF\xBF\xBD");
            ++p;
        }
    }
    put(j, "\"", 1);
}

void cdpr_json_key(cdpr_json *j, const char *key)
{
    if (j->depth == 0 || !is_object(j, j->depth - 1) || j->have_key || !key) { j->misuse = 1; return; }
    before_item(j);
    write_string(j, key);
    puts_(j, j->indent ? ": " : ":");
    j->have_key = 1;
    size_t n = strlen(key);
    if (n >= sizeof j->last_key) n = sizeof j->last_key - 1;
    memcpy(j->last_key, key, n);
    j->last_key[n] = '\0';
}

void cdpr_json_string(cdpr_json *j, const char *s)
{
    if (!s) { cdpr_json_null(j); return; }
    if (before_value(j) != 0) return;
    write_string(j, s);
    after_value(j);
}

int cdpr_json_format_double(double v, char *buf, size_t size)
{
    if (!isfinite(v)) return snprintf(buf, size, "null");
    if (v == 0.0) return snprintf(buf, size, "0");
    /* the fewest significant digits d that read back exactly: reading back is monotone in d (more digits
     * are never farther from v), so bisect over 1..17 */
    int lo = 1, hi = 17;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        snprintf(buf, size, "%.*g", mid, v);
        if (strtod(buf, NULL) == v) hi = mid;
        else lo = mid + 1;
    }
    /* print integers below 1e15 (exact in a double, so no digit is added) and ordinary fractions
     * without an exponent: %g switches to the exponent form when the decimal exponent reaches the
     * precision, so raise the precision to the exponent + 1 (trailing zeros are dropped) */
    char e[40];
    snprintf(e, sizeof e, "%.*e", lo - 1, v);
    int exp10 = atoi(strchr(e, 'e') + 1);
    int digits = lo;
    if (exp10 >= digits && exp10 < 15) digits = exp10 + 1;
    return snprintf(buf, size, "%.*g", digits, v);
}

static void number_text(cdpr_json *j, double v, const char *text)
{
    if (before_value(j) != 0) return;
    if (!isfinite(v)) {
        if (j->nonfinite++ == 0) {
            /* inside an array this is the array's key */
            memcpy(j->first_nonfinite, j->last_key, sizeof j->first_nonfinite);
        }
        puts_(j, "null");
    } else puts_(j, text);
    after_value(j);
}

void cdpr_json_number(cdpr_json *j, double v)
{
    char buf[40];
    cdpr_json_format_double(v, buf, sizeof buf);
    number_text(j, v, buf);
}

void cdpr_json_number_digits(cdpr_json *j, double v, int digits)
{
    char buf[40];
    if (digits < 1) digits = 1;
    if (digits > 17) digits = 17;
    if (isfinite(v)) snprintf(buf, sizeof buf, "%.*g", digits, v == 0.0 ? 0.0 : v);
    number_text(j, v, buf);
}

void cdpr_json_int(cdpr_json *j, long long v)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%lld", v);
    if (before_value(j) != 0) return;
    puts_(j, buf);
    after_value(j);
}

void cdpr_json_bool(cdpr_json *j, int v)
{
    if (before_value(j) != 0) return;
    puts_(j, v ? "true" : "false");
    after_value(j);
}

void cdpr_json_null(cdpr_json *j)
{
    if (before_value(j) != 0) return;
    puts_(j, "null");
    after_value(j);
}

void cdpr_json_number_array(cdpr_json *j, int n, const double *v)
{
    open_(j, 'A', "[");
    for (int i = 0; i < n; ++i) cdpr_json_number(j, v[i]);
    cdpr_json_end_array(j);
}

void cdpr_json_int_array(cdpr_json *j, int n, const int *v)
{
    open_(j, 'A', "[");
    for (int i = 0; i < n; ++i) cdpr_json_int(j, v[i]);
    cdpr_json_end_array(j);
}

void cdpr_json_key_number(cdpr_json *j, const char *key, double v)
{
    cdpr_json_key(j, key);
    cdpr_json_number(j, v);
}

void cdpr_json_key_int(cdpr_json *j, const char *key, long long v)
{
    cdpr_json_key(j, key);
    cdpr_json_int(j, v);
}

void cdpr_json_key_string(cdpr_json *j, const char *key, const char *s)
{
    cdpr_json_key(j, key);
    cdpr_json_string(j, s);
}

void cdpr_json_key_bool(cdpr_json *j, const char *key, int v)
{
    cdpr_json_key(j, key);
    cdpr_json_bool(j, v);
}

void cdpr_json_key_number_array(cdpr_json *j, const char *key, int n, const double *v)
{
    cdpr_json_key(j, key);
    cdpr_json_number_array(j, n, v);
}

int cdpr_json_finish(cdpr_json *j)
{
    if (j->depth != 0 || !j->top_done || j->have_key) j->misuse = 1;
    put(j, "\n", 1);
    if (fflush(j->f) != 0 || ferror(j->f)) j->io_error = 1;
    return j->misuse || j->io_error ? -1 : 0;
}

int cdpr_json_nonfinite(const cdpr_json *j) { return j->nonfinite; }

const char *cdpr_json_first_nonfinite(const cdpr_json *j) { return j->first_nonfinite; }

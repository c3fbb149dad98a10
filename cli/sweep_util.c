/* sweep_util.c — small helpers of `cdpr sweep`: strings, files, hashes, numbers, CPUs, messages. */
#define _GNU_SOURCE /* sched_getaffinity */
#include <math.h>
#include <sched.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/read_file.h"
#include "report/json.h"
#include "sweep.h"

char *sweep_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *c = malloc(n);
    if (c) memcpy(c, s, n);
    return c;
}

char *sweep_read_file(const char *path, size_t limit, size_t *len, char *err, size_t err_size)
{
    cdpr_status why;
    return io_read_file(path, limit, len, &why, err, err_size);
}

/* FNV-1a, 64 bits, continued from h (start with 14695981039346656037). */
uint64_t sweep_hash(const void *data, size_t len, uint64_t h)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < len; ++i) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

/* splitmix64's finaliser: a bijection of 64-bit words that spreads every input bit over the output. */
uint64_t sweep_mix(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

void sweep_format_number(double v, char *buf, size_t size)
{
    if (!isfinite(v)) {
        buf[0] = '\0';
        return;
    }
    char tmp[40];
    cdpr_json_format_double(v, tmp, sizeof tmp);
    snprintf(buf, size, "%s", tmp);
}

int sweep_cpus(void)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) {
        int n = CPU_COUNT(&set);
        if (n > 0) return n;
    }
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

void sweep_report(sweep_diag *d, const char *file, int line, int col, const char *key, const char *fmt, ...)
{
    d->count++;
    if (d->quiet) return;
    if (d->shown >= SWEEP_MAX_SHOWN) return;
    d->shown++;
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line > 0)
        fprintf(stderr, "%s:%d:%d: %s%s%s\n", file, line, col, key ? key : "", key && key[0] ? ": " : "", msg);
    else
        fprintf(stderr, "%s: %s%s%s\n", file, key ? key : "", key && key[0] ? ": " : "", msg);
}

void sweep_csv_cell(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; ++s) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

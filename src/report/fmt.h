/* fmt.h — private: the double formatter behind cdpr_format_double (fmt.c). */
#ifndef CDPR_REPORT_FMT_H
#define CDPR_REPORT_FMT_H

#include <stdint.h>

/* Bytes of buffer cdpr_fmt_g may write to (the text itself has at most 24 characters and its NUL). */
enum { FMT_MAX = 40 };

/* Writes v as printf("%.*g", p, v) does in the C locale (p in 1..17) into buf (at least
 * FMT_MAX bytes), NUL-terminated; returns the length. *slow (if not NULL) is set to 1 when
 * the exact big-integer comparison decided the last digit (v lies within 2^-62 of a rounding tie). */
int cdpr_fmt_g(char *buf, double v, int p, int *slow);

/* floor(e * log10(2)) for |e| <= 1100: the decimal exponent estimate of 2^e. */
int cdpr_fmt_floor_log10_pow2(int e);

#endif

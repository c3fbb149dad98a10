/* json.h — the one JSON writer of cdpr: a small streaming writer to a FILE.
 *
 * Objects, arrays, keys, strings (escaped; invalid UTF-8 bytes become U+FFFD so the output is always
 * valid UTF-8), numbers printed with the fewest significant digits that read back to the same double
 * (or a fixed number of digits on request), booleans and null. A number that is not finite (NaN, inf)
 * is written as null and counted: the caller checks cdpr_json_nonfinite() and warns, or refuses the
 * output (cdpr_json_first_nonfinite names the key under which the first one was written). Misuse
 * (a value in an object without a key, an unbalanced end, nesting deeper than CDPR_JSON_MAX_DEPTH)
 * and I/O errors are recorded, never crash; cdpr_json_finish reports them. Nothing allocates.
 *
 *     cdpr_json j;
 *     cdpr_json_init(&j, stdout, 2);
 *     cdpr_json_begin_object(&j);
 *     cdpr_json_key_number(&j, "mass", 350.0);
 *     cdpr_json_key(&j, "pose"); cdpr_json_number_array(&j, 6, pose);
 *     cdpr_json_end_object(&j);
 *     if (cdpr_json_finish(&j) != 0) ...;            // I/O error or unbalanced
 *     if (cdpr_json_nonfinite(&j)) warn(...);         // some value written as null
 */
#ifndef CDPR_REPORT_JSON_H
#define CDPR_REPORT_JSON_H

#include <stdio.h>

#include "cdpr/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Deepest nesting of objects and arrays. */
#define CDPR_JSON_MAX_DEPTH 32

/** A writer's state; fill with cdpr_json_init, lives on the caller's stack. */
typedef struct cdpr_json {
    FILE *f;                                  /**< where the text goes (not owned) */
    int indent;                               /**< spaces per level; 0 = everything on one line */
    int depth;                                /**< open containers */
    char kind[CDPR_JSON_MAX_DEPTH];           /**< 'o' object or 'a' array ('O', 'A': on one line), per open level */
    int count[CDPR_JSON_MAX_DEPTH];           /**< values written at each level */
    int have_key;                             /**< a key was written and waits for its value */
    int top_done;                             /**< the top-level value is complete */
    int misuse;                               /**< calls out of order (see above) */
    int io_error;                             /**< a write to f failed */
    int nonfinite;                            /**< non-finite numbers written as null */
    char last_key[64];                        /**< the most recent key (truncated) */
    char first_nonfinite[64];                 /**< the key of the first non-finite number ("" = top level or none) */
} cdpr_json;

/** Starts a writer on f with indent spaces per level (0 = compact). */
CDPR_API void cdpr_json_init(cdpr_json *j, FILE *f, int indent);
/** Opens an object ({). */
CDPR_API void cdpr_json_begin_object(cdpr_json *j);
/** Opens an object written on one line whatever the indent ({"a": 1, "b": 2}); close it with
 *  cdpr_json_end_object. */
CDPR_API void cdpr_json_begin_inline_object(cdpr_json *j);
/** Closes the innermost object (}). */
CDPR_API void cdpr_json_end_object(cdpr_json *j);
/** Opens an array ([). */
CDPR_API void cdpr_json_begin_array(cdpr_json *j);
/** Closes the innermost array (]). */
CDPR_API void cdpr_json_end_array(cdpr_json *j);
/** Writes the key of the next member of the innermost object (escaped like a string). */
CDPR_API void cdpr_json_key(cdpr_json *j, const char *key);
/** Writes a string value (NULL writes null). */
CDPR_API void cdpr_json_string(cdpr_json *j, const char *s);
/** Writes a number with the fewest significant digits (at most 17) that read back to v exactly;
 *  zero of either sign is written 0; NaN and inf are written null and counted. */
CDPR_API void cdpr_json_number(cdpr_json *j, double v);
/** Writes a number with `digits` significant digits (1..17), as %.*g; non-finite as for cdpr_json_number. */
CDPR_API void cdpr_json_number_digits(cdpr_json *j, double v, int digits);
/** Writes an integer. */
CDPR_API void cdpr_json_int(cdpr_json *j, long long v);
/** Writes true (v != 0) or false. */
CDPR_API void cdpr_json_bool(cdpr_json *j, int v);
/** Writes null. */
CDPR_API void cdpr_json_null(cdpr_json *j);
/** Writes an array of n numbers (cdpr_json_number each). */
CDPR_API void cdpr_json_number_array(cdpr_json *j, int n, const double *v);
/** Writes an array of n integers. */
CDPR_API void cdpr_json_int_array(cdpr_json *j, int n, const int *v);

/** Key then number. */
CDPR_API void cdpr_json_key_number(cdpr_json *j, const char *key, double v);
/** Key then integer. */
CDPR_API void cdpr_json_key_int(cdpr_json *j, const char *key, long long v);
/** Key then string. */
CDPR_API void cdpr_json_key_string(cdpr_json *j, const char *key, const char *s);
/** Key then boolean. */
CDPR_API void cdpr_json_key_bool(cdpr_json *j, const char *key, int v);
/** Key then an array of n numbers. */
CDPR_API void cdpr_json_key_number_array(cdpr_json *j, const char *key, int n, const double *v);

/** Ends the document (a newline after the top-level value). Returns 0 when the document is complete
 *  and balanced and every write succeeded, -1 otherwise. */
CDPR_API int cdpr_json_finish(cdpr_json *j);
/** The number of non-finite values written as null so far. */
CDPR_API int cdpr_json_nonfinite(const cdpr_json *j);
/** The key under which the first non-finite value was written ("" when none or outside an object). */
CDPR_API const char *cdpr_json_first_nonfinite(const cdpr_json *j);

/** Writes the shortest decimal text of a finite v that reads back to v (at most 17 significant digits,
 *  zero as "0") into buf (at least 32 bytes); returns its length. Non-finite v writes "null". */
CDPR_API int cdpr_json_format_double(double v, char *buf, size_t size);

#ifdef __cplusplus
}
#endif
#endif

/* issues.h — collecting validation problems as (dotted field path, message) (private to the libraries;
 * exported from cdpr-core because cdpr-sim and cdpr-io report through it too).
 * The validators of the model, the trajectory and the simulation settings share it. */
#ifndef CDPR_ISSUES_H
#define CDPR_ISSUES_H

#include <stdarg.h>
#include <stddef.h>

#include "cdpr/export.h"
#include "cdpr/model.h"
#include "cdpr/status.h"

/* The libraries' one message formatter: printf-style into buf (always terminated, truncated to size).
 * Every reporter below, the loader's diagnostics and the engine's warnings format through it. */
CDPR_API void cdpr_format_message_v(char *buf, size_t size, const char *fmt, va_list ap);
CDPR_API void cdpr_format_message(char *buf, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

typedef struct cdpr_issue_sink {
    cdpr_issue_fn fn;   /* receives each problem (may be NULL: only count) */
    void *user;
    const char *prefix; /* path prefix ("robot", "trajectory"), may be empty */
    int count;          /* problems reported */
} cdpr_issue_sink;

/* Reports one problem at prefix.field with a printf-style message. */
CDPR_API void cdpr_issue_report(cdpr_issue_sink *s, const char *field, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Keeps the first problem reported as "path: message" in buf (an cdpr_issue_fn's user data). */
typedef struct cdpr_issue_first {
    char *buf;
    size_t size;
    int seen; /* problems reported */
} cdpr_issue_first;
CDPR_API void cdpr_issue_keep_first(void *user, const char *path, const char *message);

/* Formats a message into err (if given) and returns CDPR_ERR_INPUT: the modules' create/validate errors. */
CDPR_API cdpr_status cdpr_input_error(char *err, size_t err_size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#endif

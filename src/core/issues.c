/* issues.c — see issues.h. */
#include "core/issues.h"

#include <stdarg.h>
#include <stdio.h>

void cdpr_format_message_v(char *buf, size_t size, const char *fmt, va_list ap)
{
    if (!buf || size == 0) return;
    if (vsnprintf(buf, size, fmt, ap) < 0) buf[0] = '\0';
}

void cdpr_format_message(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cdpr_format_message_v(buf, size, fmt, ap);
    va_end(ap);
}

void cdpr_issue_report(cdpr_issue_sink *s, const char *field, const char *fmt, ...)
{
    char path[256], msg[256];
    va_list ap;
    va_start(ap, fmt);
    cdpr_format_message_v(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (s->prefix && s->prefix[0])
        snprintf(path, sizeof path, "%s.%s", s->prefix, field);
    else
        snprintf(path, sizeof path, "%s", field);
    s->count++;
    if (s->fn) s->fn(s->user, path, msg);
}

void cdpr_issue_keep_first(void *user, const char *path, const char *message)
{
    cdpr_issue_first *f = user;
    if (f->seen++ == 0 && f->buf && f->size) snprintf(f->buf, f->size, "%s: %s", path, message);
}

cdpr_status cdpr_input_error(char *err, size_t err_size, const char *fmt, ...)
{
    if (err && err_size > 0) {
        va_list ap;
        va_start(ap, fmt);
        cdpr_format_message_v(err, err_size, fmt, ap);
        va_end(ap);
    }
    return CDPR_ERR_INPUT;
}

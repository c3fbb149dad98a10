/* issues.c — see issues.h. */
#include "core/issues.h"

#include <stdarg.h>
#include <stdio.h>

void cdpr_issue_report(cdpr_issue_sink *s, const char *field, const char *fmt, ...)
{
    char path[256], msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (s->prefix && s->prefix[0])
        snprintf(path, sizeof path, "%s.%s", s->prefix, field);
    else
        snprintf(path, sizeof path, "%s", field);
    s->count++;
    if (s->fn) s->fn(s->user, path, msg);
}

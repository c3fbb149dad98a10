/* read_file.c — a whole file into memory, bounded (read_file.h). */
#include "io/read_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static char *refuse(cdpr_status *status, cdpr_status code, char *err, size_t err_size, const char *reason)
{
    *status = code;
    if (err && err_size) snprintf(err, err_size, "%s", reason);
    return NULL;
}

char *io_read_file(const char *path, size_t limit, size_t *len, cdpr_status *status, char *err, size_t err_size)
{
    struct stat info;
    if (stat(path, &info) == 0 && S_ISDIR(info.st_mode))
        return refuse(status, CDPR_ERR_IO, err, err_size, "cannot read the file: it is a directory");
    FILE *f = fopen(path, "rb");
    if (!f) {
        char msg[160];
        snprintf(msg, sizeof msg, "cannot read the file: %s", strerror(errno));
        return refuse(status, CDPR_ERR_IO, err, err_size, msg);
    }
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap) break;
        if (n > limit) {
            free(buf);
            fclose(f);
            char msg[96];
            snprintf(msg, sizeof msg, "the file is too large (more than %zu bytes)", limit);
            return refuse(status, CDPR_ERR_INPUT, err, err_size, msg);
        }
        char *bigger = realloc(buf, 2 * cap + 1);
        if (!bigger) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = bigger;
        cap *= 2;
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf) return refuse(status, CDPR_ERR_NOMEM, err, err_size, "cannot read the file: out of memory");
    if (bad) {
        free(buf);
        return refuse(status, CDPR_ERR_IO, err, err_size, "cannot read the file: read error");
    }
    buf[n] = '\0';
    *len = n;
    *status = CDPR_OK;
    return buf;
}

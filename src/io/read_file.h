/* read_file.h — private: a whole file into memory, bounded, for the scenario loader and the CLI's study
 * files (one copy of the reading, its limits and its messages). */
#ifndef CDPR_IO_READ_FILE_H
#define CDPR_IO_READ_FILE_H

#include <stddef.h>

#include "cdpr/status.h"

/** Reads path into a new NUL-terminated buffer (free() it) and stores its length in *len. Refuses a
 *  directory and anything longer than limit bytes (also endless inputs such as /dev/zero) before reading
 *  the rest. On failure returns NULL, sets *status (CDPR_ERR_IO: cannot read it, CDPR_ERR_INPUT: too large,
 *  CDPR_ERR_NOMEM) and writes the reason to err ("cannot read the file: ..." or "the file is too large
 *  ..."). */
char *io_read_file(const char *path, size_t limit, size_t *len, cdpr_status *status, char *err, size_t err_size);

#endif

/* io_diag.h — private: the diagnostics list and the source marks of the scenario loader.
 *
 * Every problem found while loading is collected here first (never printed directly), then
 * sorted by position (the file first, then the --set overrides in order) and handed to the
 * caller's cdpr_diag_fn. Marks remember where each field path stood in the source, so that
 * problems found later (physics checks) can still be reported as file:line:col.
 */
#ifndef CDPR_IO_DIAG_H
#define CDPR_IO_DIAG_H

#include <stddef.h>

#include "cdpr/scenario.h"

/** Longest field path kept (longer paths are truncated). */
#define IO_PATH_MAX 256

/** Origin of a position: IO_ORIGIN_FILE is the scenario text, k >= 1 the k-th --set override. */
#define IO_ORIGIN_FILE 0
/** No position known (line and column are reported as 0). */
#define IO_ORIGIN_NONE (-1)

/** One collected problem. */
typedef struct io_diag {
    int origin;   /**< IO_ORIGIN_FILE, override number, or IO_ORIGIN_NONE */
    int line;     /**< 1-based, 0 unknown */
    int col;      /**< 1-based, 0 unknown */
    long seq;     /**< order of arrival (ties keep it) */
    char *path;   /**< dotted field path, owned */
    char *msg;    /**< message, owned */
} io_diag;

/** The growing list of problems of one load. */
typedef struct io_diags {
    io_diag *items;
    int n, cap;
    int nomem; /**< an allocation failed: at least one message was lost */
} io_diags;

/** Adds a problem (printf-style message). */
void io_diag_add(io_diags *d, int origin, int line, int col, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
/** Sorts the problems by position and passes each to fn (file for origin 0, "--set" for overrides). */
void io_diag_emit(io_diags *d, const char *file, cdpr_diag_fn fn, void *user);
/** Frees the list. */
void io_diag_free(io_diags *d);

/** One recorded position of a field path. */
typedef struct io_mark {
    char *path;
    int origin, line, col;
    char *alias; /**< the key the value came from when it was inherited ("robot.cable_defaults.E"), or NULL */
} io_mark;

/** Private part of a cdpr_scenario: marks and the cable names. */
struct cdpr_scenario_marks {
    io_mark *items;
    int n, cap;
    char **cable_names; /**< n_cable_names entries, NULL where unnamed */
    int n_cable_names;
};

/** Records where path stood (a later record of the same path wins). Returns -1 on allocation failure. */
int io_marks_add(struct cdpr_scenario_marks *m, const char *path, int origin, int line, int col);
/** Records that path took its value from the key alias (at origin, line, col): problems found at path are
 *  reported at alias. Returns -1 on allocation failure. */
int io_marks_add_alias(struct cdpr_scenario_marks *m, const char *path, const char *alias, int origin, int line, int col);
/** The key a problem at path is reported at: the alias of its mark, or path itself (into out, IO_PATH_MAX). */
void io_marks_user_path(const struct cdpr_scenario_marks *m, const char *path, char *out);
/** Finds path: 1 exact, 0 nearest recorded parent (path cut at '.' or '['), -1 nothing. */
int io_marks_find(const struct cdpr_scenario_marks *m, const char *path, const io_mark **out);
/** Frees the marks and the names. */
void io_marks_free(struct cdpr_scenario_marks *m);

/** Cuts the last segment (".key" or "[n]") from path in place; returns 0 when nothing is left to cut. */
int io_path_parent(char *path);
/** 1 if a equals b or one lies under the other at a segment boundary ("a.b" vs "a.b.c", "a.b[2]"). */
int io_path_related(const char *a, const char *b);

#endif

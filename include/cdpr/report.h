/* cdpr/report.h — writing results: CSV rows and the summary statistics of a run. */
#ifndef CDPR_REPORT_H
#define CDPR_REPORT_H

#include <stdio.h>

#include "cdpr/export.h"
#include "cdpr/sim.h"
#include "cdpr/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Size of the buffer cdpr_format_double needs (the text has at most 24 characters; the rest is room
 *  for the fixed-size copies that make it fast). */
#define CDPR_FORMAT_MAX 40

/** Writes v into buf exactly as printf("%.*g", precision, v) does in the C locale, byte for byte
 *  ("-0", "inf", "-nan" included), whatever the process's locale, for precision 1..17; correctly
 *  rounded (ties to even), about ten times faster than printf. buf must hold CDPR_FORMAT_MAX bytes
 *  (bytes after the text may be overwritten). Returns the length, or -1 (buf = "") for a precision
 *  outside 1..17. Thread-safe; allocates nothing. */
CDPR_API int cdpr_format_double(char *buf, double v, int precision);

/** Writes the CSV header line (comma-separated names). */
CDPR_API int cdpr_csv_write_header(FILE *f, int n, const char *const *names);
/** Writes one CSV row with `precision` significant digits (1..17), each number as "%.*g" writes it and
 *  -0 as 0 (cdpr_format_double); returns 0, or -1 on an I/O error or a precision outside 1..17. */
CDPR_API int cdpr_csv_write_row(FILE *f, int n, const double *row, int precision);

/** Running statistics over the rows of a run (opaque). */
typedef struct cdpr_summary cdpr_summary;

/** Creates the statistics for these columns: RMS and max |.| of every error column (ex, ey, ez, eroll,
 *  epitch, eyaw and any other column whose name is registered with cdpr_summary_track), min/max of every
 *  *_tension column, max of every *_deflection column. names must outlive the summary. */
CDPR_API cdpr_summary *cdpr_summary_create(int n, const char *const *names);
/** Also tracks RMS and max |.| of column a minus column b under a label (e.g. the estimator's error
 *  "ez_est" - "ez"); returns 0, or -1 if a column is missing. */
CDPR_API int cdpr_summary_track_difference(cdpr_summary *s, const char *label, const char *a, const char *b);
/** Also tracks RMS and max |.| of a column by name; returns 0, or -1 if it is missing. */
CDPR_API int cdpr_summary_track(cdpr_summary *s, const char *column);
/** Adds one row. */
CDPR_API void cdpr_summary_add(cdpr_summary *s, const double *row);
/** RMS of a tracked column or difference label (NAN if unknown). */
CDPR_API double cdpr_summary_rms(const cdpr_summary *s, const char *name);
/** max |.| of a tracked column or difference label (NAN if unknown). */
CDPR_API double cdpr_summary_max_abs(const cdpr_summary *s, const char *name);
/** Minimum and maximum of a column seen so far (min/max tension etc.); returns -1 if unknown. */
CDPR_API int cdpr_summary_range(const cdpr_summary *s, const char *column, double *min, double *max);
/** Rows added. */
CDPR_API long cdpr_summary_rows(const cdpr_summary *s);
/** Frees the statistics. */
CDPR_API void cdpr_summary_destroy(cdpr_summary *s);

/** Facts about a run that go into summary.json beside the statistics. */
typedef struct cdpr_run_info {
    const char *scenario;   /**< source of the scenario */
    const char *status;     /**< "complete", "interrupted" or "failed" */
    const char *message;    /**< failure or interruption message ("" if none) */
    double duration;        /**< s, simulated time requested */
    cdpr_sim_stats stats;   /**< solver counters */
    const char *method;     /**< integrator name */
    double wall_time;       /**< s, measured by the caller (the timing block: the one part that varies run to run) */
    int n_extra;            /**< extra scalar figures */
    const char *const *extra_names;  /**< their names */
    const double *extra_values;      /**< their values */
} cdpr_run_info;

/** Writes summary.json: the run facts, every statistic, and a "timing" block last. */
CDPR_API int cdpr_summary_write_json(const cdpr_summary *s, const cdpr_run_info *info, FILE *f);

#ifdef __cplusplus
}
#endif
#endif

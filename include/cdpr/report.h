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

/* ---- the time series: column groups, file formats, the writer ---- */

/** Column groups of output.columns (a bit mask; the column t is always written). */
enum {
    CDPR_COLUMNS_ALL = 0u,            /**< every column (also those of no group) */
    CDPR_COLUMNS_POSE = 1u << 0,      /**< x y z roll pitch yaw and their targets *_ref */
    CDPR_COLUMNS_ERRORS = 1u << 1,    /**< ex ey ez eroll epitch eyaw */
    CDPR_COLUMNS_CABLES = 1u << 2,    /**< cable<i>_rest_length, _length, _tension, _correction */
    CDPR_COLUMNS_TOWERS = 1u << 3,    /**< tower<i>_deflection */
    CDPR_COLUMNS_ESTIMATOR = 1u << 4, /**< ez_est, dzb<i> */
    CDPR_COLUMNS_WIND = 1u << 5,      /**< wind_fx wind_fy wind_fz wind_mz */
    CDPR_COLUMNS_DAMPER = 1u << 6,    /**< damper_angle damper_rate damper_torque yaw_torque yaw_torque_filtered */
    CDPR_COLUMNS_MEASUREMENTS = 1u << 7, /**< meas_tension<i> meas_rise<i> meas_roll meas_pitch meas_yaw (when
                                              output.measurements is on) */
    CDPR_COLUMNS_N_GROUPS = 8         /**< number of groups */
};

/** The group bit of an output column by its name; 0 for t and for a column of no group. */
CDPR_API unsigned cdpr_column_group(const char *name);
/** The name of group k (0 .. CDPR_COLUMNS_N_GROUPS-1, the bit 1u << k): "pose", "errors", ...; NULL if none. */
CDPR_API const char *cdpr_column_group_name(int k);
/** Parses a group name into its bit; "all" gives CDPR_COLUMNS_ALL. Returns 0, or -1 if unknown. */
CDPR_API int cdpr_column_group_from_name(const char *name, unsigned *bit);
/** Chooses the columns a group mask writes: t, then every column whose group is in mask (all columns
 *  when mask is CDPR_COLUMNS_ALL), in row order. Writes their indices to index (n entries at most)
 *  and returns their number. */
CDPR_API int cdpr_columns_select(int n, const char *const *names, unsigned mask, int *index);

/** File formats of the time series (output.format). */
typedef enum cdpr_series_format {
    CDPR_SERIES_CSV = 0,  /**< timeseries.csv: a header line of names, rows of "%.{precision}g" numbers */
    CDPR_SERIES_NPY = 1,  /**< timeseries.npy: NumPy's format, a 1-D array of records of float64 fields named
                               by the columns (numpy.load(f)["ez"]), exact values */
    CDPR_SERIES_NONE = 2  /**< no time series (the summary only) */
} cdpr_series_format;

/** Name of a format ("csv", "npy", "none"). */
CDPR_API const char *cdpr_series_format_name(cdpr_series_format f);
/** Parses a format name; 0 on success, -1 if unknown. */
CDPR_API int cdpr_series_format_from_name(const char *name, cdpr_series_format *out);
/** The file name extension of a format ("csv", "npy"; NULL for none). */
CDPR_API const char *cdpr_series_format_extension(cdpr_series_format f);

/** A time-series file being written (opaque). */
typedef struct cdpr_series cdpr_series;

/** Creates (or truncates) path and writes the head of a time series of rows of n named columns, of which
 *  the columns, format, precision and decimation of out are written (format none is refused with
 *  CDPR_ERR_INPUT, as are a precision outside 1..17 and every < 1). Returns CDPR_OK, CDPR_ERR_IO when the
 *  file cannot be created (errno tells why) or CDPR_ERR_NOMEM. names must outlive the writer. */
CDPR_API cdpr_status cdpr_series_open(const char *path, const cdpr_output_def *out, int n, const char *const *names,
                                      cdpr_series **w);
/** Gives the writer the next row (n values); rows 0, every, 2 every, ... are written. Returns 0, or -1 on an
 *  I/O error (the writer then ignores further rows). Allocates nothing. */
CDPR_API int cdpr_series_write(cdpr_series *w, const double *row);
/** Rows written to the file so far. */
CDPR_API long cdpr_series_rows(const cdpr_series *w);
/** Finishes the file (an .npy header gets its row count) and closes it; frees the writer (NULL is fine).
 *  Returns 0, or -1 if any write or the close failed. */
CDPR_API int cdpr_series_close(cdpr_series *w);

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
/** Marks a tracked column or difference as not meaningful (e.g. the estimator's error when no estimator
 *  ran): its RMS and max |.| become NAN, written null. Returns 0, or -1 if unknown. */
CDPR_API int cdpr_summary_invalidate(cdpr_summary *s, const char *name);
/** Rows added. */
CDPR_API long cdpr_summary_rows(const cdpr_summary *s);
/** Frees the statistics. */
CDPR_API void cdpr_summary_destroy(cdpr_summary *s);

/** Facts about a run that go into summary.json beside the statistics. */
typedef struct cdpr_run_info {
    const char *scenario;   /**< source of the scenario */
    const char *status;     /**< "complete" (no warning), "complete_with_warnings", "interrupted" or "failed" */
    const char *message;    /**< failure or interruption message ("" if none) */
    double duration;        /**< s, simulated time requested */
    cdpr_sim_stats stats;   /**< solver counters */
    const char *method;     /**< integrator name */
    double wall_time;       /**< s, measured by the caller (the timing block: the one part that varies run to run) */
    int n_extra;            /**< extra scalar figures */
    const char *const *extra_names;  /**< their names */
    const double *extra_values;      /**< their values */
    int n_warnings;                  /**< warnings of the run (pre-flight and simulation), in order */
    const cdpr_warning *warnings;    /**< their entries (cdpr/sim.h) */
    long warnings_dropped;           /**< distinct warnings beyond those kept */
} cdpr_run_info;

/** One warning as one line of text (no newline): "code: message (cable 5; 138.7 s, 100% of the run, in 13867
 *  rows from t = 0 to 138.66 s; extreme -0.0325)", with run_time (s, the simulated time; 0 = no share
 *  given). Returns the length snprintf would have written. */
CDPR_API int cdpr_warning_format(const cdpr_warning *w, double run_time, char *buf, size_t size);

/** Writes summary.json: the run facts, the warnings, every statistic, and a "timing" block last
 *  (docs/summary.md describes every key). */
CDPR_API int cdpr_summary_write_json(const cdpr_summary *s, const cdpr_run_info *info, FILE *f);

#ifdef __cplusplus
}
#endif
#endif

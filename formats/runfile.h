/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile.h - the run file: one HDF5 file per test run, holding raw
 * accelerometer counts, RLG data, the channel table, data-quality records,
 * events and provenance.  Schema v1 is documented in formats/runfile.md;
 * that document, not this code, is the contract for outside readers
 * (h5py, MATLAB, HDFView).
 *
 * Writing (capture daemon, importers, synth):
 *     rf_create -> rf_append_accel / rf_append_rlg / rf_record_gap /
 *     rf_record_event / rf_count_frames ... rf_flush ... -> rf_close
 * The file is created under a temporary name and renamed into place by
 * rf_close (or, for a live capture that must be readable while it grows,
 * created in place with RF_CREATE_SWMR so a crash loses at most the last
 * flush interval).
 *
 * Reading (analysis):
 *     rf_open -> rf_meta / rf_chantab ... rf_read_counts / rf_read_accel /
 *     rf_read_rlg_counts / rf_read_rlg_rate ... -> rf_close_reader
 *
 * Accelerometer rows: row r holds sample index r (counted from the start
 * of the run) of every channel; a sample that was never received holds
 * RF_MISSING and is covered by a gap record.
 */
#ifndef DL_RUNFILE_H
#define DL_RUNFILE_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"
#include "chantab.h"

struct provenance; /* provenance.h: where the data came from, under /provenance */

#define RF_FORMAT_NAME "ditherlab-run"
#define RF_FORMAT_VERSION 1
#define RF_MISSING INT32_MIN /* fill value of never-received samples */

/* Length of the fixed-size strings used in compound records. */
#define RF_STR_SHORT 32
#define RF_STR_TEXT 128

/* Run metadata that the technician supplies (all optional strings). */
struct rf_run_info {
	char imu_serial[RF_STR_SHORT];
	char label[RF_STR_SHORT]; /* e.g. "before", "after" */
	char operator_name[RF_STR_SHORT];
	char test_number[RF_STR_SHORT];
	char location[RF_STR_SHORT];
	double temperature_C;  /* NAN when not given */
	int64_t start_unix_ns; /* time of sample 0 */
	bool start_given;      /* start_unix_ns was set by the user
					  * (0 = 1970 is a time, not "unset") */
	char description[RF_STR_TEXT];
};

/* A gap: `count` consecutive samples of a channel group never received.
 * group is the measuring point (1..n) for accelerometer data, or
 * RF_GROUP_GYRO_BASE + gyro index for RLG seconds. */
#define RF_GROUP_GYRO_BASE 1000
struct rf_gap {
	int32_t group;
	int64_t first; /* first missing sample (or second) index */
	int64_t count;
};

/* An event or technician note at a point in the run. */
struct rf_event {
	double time_s;           /* seconds since sample 0 */
	char kind[RF_STR_SHORT]; /* "note", "overload", "start", "stop", ... */
	char text[RF_STR_TEXT];
};

/* Frame accounting: every frame seen is in exactly one of these. */
enum rf_frame_cause {
	RF_FRAMES_STORED = 0, /* decoded and stored */
	RF_FRAMES_DUPLICATE,  /* same sample index seen before; dropped */
	RF_FRAMES_LATE,       /* arrived after its rows were written */
	RF_FRAMES_UNKNOWN_ID, /* CAN ID not in the protocol */
	RF_FRAMES_MALFORMED,  /* unparsable line or wrong payload length */
	RF_FRAMES_ERROR,      /* CAN error frames */
	RF_FRAMES_DROPPED,    /* lost before us (kernel/DROPCOUNT), counted */
	RF_FRAMES_NCAUSES
};
extern const char *const rf_frame_cause_names[RF_FRAMES_NCAUSES];

/* An example of a rejected input record, kept for the report. */
struct rf_reject {
	int64_t record; /* line number (logs) or frame number */
	char cause[RF_STR_SHORT];
	char text[RF_STR_TEXT];
};

/* ------------------------------------------------------------ writing */

struct rf_writer;

enum rf_create_flags {
	RF_CREATE_FORCE = 1, /* overwrite an existing file */
	RF_CREATE_SWMR = 2,  /* write in place, readable while it grows */
};

/*
 * Creates a run file for the channels and gyros of `t`.  Every object of
 * the schema is created here (SWMR forbids creating any later).  Returns a
 * handle, or NULL with detail in err (DL_EEXIST when the file exists and
 * RF_CREATE_FORCE is not given).
 */
struct rf_writer *rf_create(const char *path, const struct chantab *t,
			    const struct rf_run_info *info, const struct provenance *prov,
			    unsigned flags, struct dl_err *err);

/* Appends `nrows` rows of n_channels raw counts (row-major, channel index
 * fastest).  Rows continue from the last appended row.  Returns 0 / on
 * error a DL_E* code. */
int rf_append_accel(struct rf_writer *w, const int32_t *rows, size_t nrows, struct dl_err *err);

/* Appends `n` seconds of RLG data: counts[n][n_gyros] and valid[n][n_gyros]
 * (1 = received; counts of an invalid entry are ignored and stored as 0).
 * `first_second` is the DAQ's second index of the first row; it must
 * continue the series (no jumps: record missing seconds as invalid rows).
 * Returns 0 / on error a DL_E* code. */
int rf_append_rlg(struct rf_writer *w, int64_t first_second, const int32_t *counts,
		  const uint8_t *valid, size_t n, struct dl_err *err);

/* Records a gap / an event / a rejected-record example.  Return 0 / on
 * error a DL_E* code.  At most RF_MAX_REJECT_EXAMPLES examples are kept;
 * later ones are silently counted by the caller's frame counts only. */
int rf_record_gap(struct rf_writer *w, const struct rf_gap *g, struct dl_err *err);
int rf_record_event(struct rf_writer *w, const struct rf_event *e, struct dl_err *err);
#define RF_MAX_REJECT_EXAMPLES 20
int rf_record_reject(struct rf_writer *w, const struct rf_reject *r, struct dl_err *err);

/* Sets /provenance source_sha256 after the fact, for sources hashed while
 * they are read.  Not for RF_CREATE_SWMR files (DL_EUSAGE).  Returns 0 / on
 * error a DL_E* code. */
int rf_set_source_sha256(struct rf_writer *w, const char *hex, struct dl_err *err);

/* Adds to the frame counters.  Cannot fail (written at flush/close). */
void rf_count_frames(struct rf_writer *w, enum rf_frame_cause cause, uint64_t n);

/* Declares how many accelerometer rows / RLG seconds the run should have
 * had (for completeness figures), when the source knows it.  By default
 * the expected length is the number of rows written. */
void rf_set_expected(struct rf_writer *w, int64_t accel_rows, int64_t rlg_seconds);

/* Writes counters and completeness, flushes HDF5 buffers to disk.  After it
 * returns a SWMR reader sees everything appended so far. */
int rf_flush(struct rf_writer *w, struct dl_err *err);

/* Finishes the file (marks it closed cleanly) and renames it into place.
 * Returns 0 / on error a DL_E* code; the handle is freed in every case. */
int rf_close(struct rf_writer *w, struct dl_err *err);

/* Gives up on a file: a temporary one (imports) is deleted; one written
 * in place (RF_CREATE_SWMR), which readers may have seen, is never deleted
 * but written as far as it goes and left with closed_cleanly = 0.
 * Accepts NULL.  Cannot fail. */
void rf_abort(struct rf_writer *w);

/* Rows / seconds appended so far. */
int64_t rf_accel_rows(const struct rf_writer *w);
int64_t rf_rlg_seconds(const struct rf_writer *w);

/* ------------------------------------------------------------ reading */

struct rf_reader;

/* What the file says about itself. */
struct rf_meta {
	int format_version;
	char ditherlab_version[RF_STR_SHORT];
	double sample_rate_Hz;
	double rlg_rate_Hz;
	int n_channels;
	int n_gyros;
	int64_t n_rows; /* accelerometer rows (samples per channel) */
	int64_t n_rlg_seconds;
	int64_t rlg_first_second; /* DAQ second index of RLG row 0 */
	int64_t expected_rows;
	int64_t expected_rlg_seconds;
	bool closed_cleanly; /* false: writer crashed or is still writing */
	/* What the last flush's /quality/status vouched for: while a writer
	 * is at work the datasets may already hold rows past these (written
	 * but not yet flushed), never fewer. */
	int64_t status_rows;
	int64_t status_rlg_seconds;
	int64_t last_flush_unix_ns; /* 0 when the writer never said */
	struct rf_run_info run;
	char start_iso[40];
	char source_kind[RF_STR_SHORT];
	char source_file[1024];
	char source_sha256[72];
	char command_line[1024];
	char raw_log[1024]; /* /provenance raw_log, "" if none */
};

enum rf_open_flags {
	RF_OPEN_SWMR = 1, /* the file may be growing: open with SWMR read */
};

/* Opens a run file read-only.  NULL with detail in err on failure (not a
 * run file, unsupported version, missing objects). */
struct rf_reader *rf_open(const char *path, unsigned flags, struct dl_err *err);

/* Closes a reader.  Accepts NULL.  Cannot fail. */
void rf_close_reader(struct rf_reader *r);

const struct rf_meta *rf_meta(const struct rf_reader *r);

/* The channel table stored in the file (sample rate, channels, gyros;
 * text = NULL).  The pointer lives as long as the reader. */
const struct chantab *rf_chantab(const struct rf_reader *r);

/* SWMR: re-reads extents so n_rows/n_rlg_seconds include what the writer
 * flushed since.  Returns 0 / on error a DL_E* code. */
int rf_refresh(struct rf_reader *r, struct dl_err *err);

/* Raw counts of rows [first, first+n) for all channels, row-major.
 * Missing samples read RF_MISSING.  Returns 0 / on error a DL_E* code
 * (DL_EINVAL when the range is past the end). */
int rf_read_counts(struct rf_reader *r, int64_t first, size_t n, int32_t *rows, struct dl_err *err);

/* One channel of rows [first, first+n) in m/s^2; missing samples are NAN.
 * Returns 0 / on error a DL_E* code. */
int rf_read_accel(struct rf_reader *r, int channel, int64_t first, size_t n, double *out,
		  struct dl_err *err);

/* Gyro `g` as a rate series in deg/h (arcsec per second equals deg/h), one
 * value per RLG row; missing seconds are NAN.  `out` must hold
 * n_rlg_seconds values.  Returns 0 / on error a DL_E* code. */
int rf_read_rlg_rate(struct rf_reader *r, int g, double *out, struct dl_err *err);

/* Raw gyro counts and validity, n_rlg_seconds x n_gyros each. */
int rf_read_rlg_counts(struct rf_reader *r, int32_t *counts, uint8_t *valid, struct dl_err *err);

/* The same for RLG rows [first, first+n) only (n x n_gyros each), so a
 * reader that follows a growing file reads each second once.  Returns 0 /
 * on error a DL_E* code (DL_EINVAL past the end). */
int rf_read_rlg_rows(struct rf_reader *r, int64_t first, size_t n, int32_t *counts, uint8_t *valid,
		     struct dl_err *err);

/* Gap, event and reject-example records, and frame counters.  The arrays
 * are owned by the reader.  Return the number of records (>= 0) or a
 * DL_E* code.  rf_events reads only the first `max` events (a file may
 * hold millions) and returns how many the file has. */
int rf_gaps(struct rf_reader *r, const struct rf_gap **gaps, struct dl_err *err);
int64_t rf_events(struct rf_reader *r, size_t max, const struct rf_event **events,
		  struct dl_err *err);
int rf_rejects(struct rf_reader *r, const struct rf_reject **rejects, struct dl_err *err);

/* Gap / event records [first, first+max) into the caller's array (fewer
 * when the table ends sooner), for readers that follow a growing file and
 * must not re-read a table that may hold millions of records.  Return how
 * many records the table holds in all (>= 0), or a DL_E* code. */
int64_t rf_gaps_range(struct rf_reader *r, int64_t first, size_t max, struct rf_gap *out,
		      struct dl_err *err);
int64_t rf_events_range(struct rf_reader *r, int64_t first, size_t max, struct rf_event *out,
			struct dl_err *err);
int rf_frame_counts(struct rf_reader *r, uint64_t counts[RF_FRAMES_NCAUSES], struct dl_err *err);

/* Completeness of a channel group (point 1..n, or RF_GROUP_GYRO_BASE+g):
 * received samples / expected samples, 0..1, as of the last rf_open or
 * rf_refresh (a writer rewrites the table at every flush). */
double rf_completeness(struct rf_reader *r, int32_t group);

/* "point 3" or "gyro 2" for a channel group.  Cannot fail. */
void rf_group_name(int32_t group, char *buf, size_t n);

/* ------------------------------------------------------------ checking */

/*
 * Checks a file against schema v1: every required object present with the
 * documented type and shape, lengths consistent, attributes in range.  For
 * each problem calls report(problem, ctx).  Returns the number of problems
 * found (0 = valid), or a negative DL_E* code if the file cannot be opened
 * at all or a writer still has it open (then err says why).  A file left
 * by a crashed writer (closed_cleanly = 0) is checked as it is, through a
 * SWMR read as the reader does; its status may count fewer rows than it
 * holds (the rows after the last status write), never more.
 */
int rf_validate(const char *path, void (*report)(const char *problem, void *ctx), void *ctx,
		struct dl_err *err);

/* The id of a process on this machine that has `path` open for writing
 * (a capture or `synth --live` still writing it), or 0.  Reads /proc;
 * 0 where it cannot tell.  Cannot fail. */
int rf_writer_pid(const char *path);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * catalog.h - the run catalog: an SQLite database (formats/catalog.md)
 * with one row per run file and one per derived result, so that a
 * campaign knows which outputs came from which runs and options, and
 * redoes only what changed.
 *
 * The database is shared by many processes (a local campaign's runner,
 * Slurm array tasks on shared storage, a user's `catalog list`): WAL
 * mode, a busy timeout, and every change in one short transaction, so a
 * process killed at any point leaves it consistent.  A file that is not
 * ours (another application's SQLite database, a different schema, a
 * corrupt file) is refused and never written: only a missing file is
 * created.
 */
#ifndef DL_CATALOG_H
#define DL_CATALOG_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"

#define CAT_SCHEMA_VERSION 1
#define CAT_APPLICATION_ID 0x444c4354 /* "DLCT" */
#define CAT_MAX_GROUPS 64

struct cat_db;

enum cat_open_flags {
	CAT_CREATE = 1,   /* create the database when the file does not exist */
	CAT_READONLY = 2, /* list/show: never write */
};

/* Opens (or with CAT_CREATE creates) the catalog at path.  NULL with a
 * one-line reason in err: not an SQLite database, another application's,
 * a newer schema, locked longer than the busy timeout. */
struct cat_db *cat_open(const char *path, unsigned flags, struct dl_err *err);
/* Closes the database.  Accepts NULL.  Returns 0 / DL_EIO. */
int cat_close(struct cat_db *db, struct dl_err *err);

/* One run file as indexed. */
struct cat_run {
	int64_t id;
	char path[4096]; /* absolute, symlinks resolved */
	char sha256[65];
	int64_t size, mtime_ns, inode;
	char imu_serial[32], label[32], test_number[32], operator_name[32];
	char start_utc[40];
	double duration_s; /* accelerometer rows / rate, or RLG seconds when longer */
	double sample_rate_Hz, rlg_rate_Hz;
	int n_channels, n_gyros;
	char gyros[256];                /* "g1:x:570,g2:y:490,..." sensitive axis and dither Hz */
	int n_groups;                   /* completeness per channel group */
	char group[CAT_MAX_GROUPS][16]; /* "P1".., "G1".. */
	double completeness[CAT_MAX_GROUPS];
	int n_gaps;
	bool closed_cleanly;
	bool writing; /* a writer had it open when indexed */
	char indexed_utc[32];
};

/* What cat_add_run did. */
enum cat_add_outcome {
	CAT_ADDED,     /* a new row */
	CAT_UNCHANGED, /* indexed before, same size, time and inode (not re-hashed) */
	CAT_UPDATED,   /* the file at this path changed: its row was updated */
	CAT_MOVED,     /* same SHA-256 as a row whose file is gone: path updated */
	CAT_DUPLICATE, /* same SHA-256 as another indexed file that exists */
};
const char *cat_add_outcome_name(enum cat_add_outcome o);

/*
 * Indexes one run file: reads its metadata, hashes it unless its size,
 * modification time and inode equal the row's, and inserts or updates
 * the row (see enum cat_add_outcome).  *run receives the row (for a
 * duplicate, the other file's row).  Returns 0 / DL_EINVAL for a file
 * that is not a run file, DL_EIO with detail.
 */
int cat_add_run(struct cat_db *db, const char *path, enum cat_add_outcome *outcome,
		struct cat_run *run, struct dl_err *err);

/* Filters of cat_list_runs; empty strings match everything. */
struct cat_filter {
	const char *imu, *label, *test, *since; /* since: ISO 8601 start time */
};

/* Calls fn for every run that matches, ordered by start time then path.
 * fn returning non-zero stops the walk.  Returns the number of runs
 * listed, or a DL_E* code. */
int cat_list_runs(struct cat_db *db, const struct cat_filter *f,
		  int (*fn)(const struct cat_run *r, void *ctx), void *ctx, struct dl_err *err);

/* The row of one run by path (resolved) or SHA-256 prefix (at least 8
 * hex digits).  Returns 1 found / 0 not / DL_E*. */
int cat_find_run(struct cat_db *db, const char *path_or_sha, struct cat_run *r, struct dl_err *err);

/* Removes the row of the run at path_or_sha (never the file; results
 * that used it keep their record).  Returns how many runs were removed
 * (0 or 1), or DL_E*. */
int cat_forget_run(struct cat_db *db, const char *path_or_sha, struct dl_err *err);

/* ------------------------------------------------------------ results */

struct cat_input {
	char path[4096];
	char sha256[65];
};

/* One derived result: what a campaign task produced.  Zero it before
 * first use; cat_result_release frees its inputs. */
struct cat_result {
	int64_t id;
	char task[160];      /* stable task id, "peaks/A1-t3" */
	char campaign[4096]; /* the campaign file it belongs to */
	char kind[32];       /* spectrum, peaks, accuracy, allan, report, campaign-... */
	char options[2048];  /* the analysis options as given to the command */
	char key[65];        /* SHA-256 of version, kind, options and input SHA-256s */
	char output[4096];
	char output_sha256[65];
	int64_t output_size, output_mtime_ns;
	int n_inputs;
	struct cat_input *inputs; /* n_inputs, heap */
	char version[32];
	char started_utc[32];
	double wall_s;
	int exit_status; /* 0 success; 128+N killed by signal N */
	char error[512]; /* the task's last error line */
};

/* Adds an input (copied) to r.  Cannot fail. */
void cat_result_add_input(struct cat_result *r, const char *path, const char *sha256);
void cat_result_release(struct cat_result *r);

/* Appends a result row (and its inputs) in one transaction.  Returns 0 /
 * DL_E*; r->id is set. */
int cat_add_result(struct cat_db *db, struct cat_result *r, struct dl_err *err);

/* The newest result of `task`, any key (0 none, 1 found), and the newest
 * successful one with `key` (the record that makes a rerun unnecessary). */
int cat_last_result(struct cat_db *db, const char *task, struct cat_result *r, struct dl_err *err);
int cat_result_by_key(struct cat_db *db, const char *key, const char *output, struct cat_result *r,
		      struct dl_err *err);

/* Calls fn for every result (newest first), of one task when task is
 * not NULL.  Returns how many, or DL_E*. */
int cat_list_results(struct cat_db *db, const char *task,
		     int (*fn)(const struct cat_result *r, void *ctx), void *ctx,
		     struct dl_err *err);

/* Removes result rows of `task` (all of them with "*"), never files.
 * Returns how many, or DL_E*. */
int cat_forget_results(struct cat_db *db, const char *task, struct dl_err *err);

/* A run's stat triple as the catalog compares it. */
int cat_stat(const char *path, int64_t *size, int64_t *mtime_ns, int64_t *inode,
	     struct dl_err *err);

#endif

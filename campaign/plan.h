/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * plan.h - a campaign as a list of tasks, and running them.
 *
 * The planner turns a campaign file (formats/campaign.h) and the run
 * catalog (formats/catalog.h) into tasks in a fixed order: the per-run
 * analyses (spectrum, allan) over the runs sorted by path, then the
 * per-pair ones (peaks, accuracy, report) over the pairs sorted by name.
 * Each task is one ditherlab subcommand with a stable id ("peaks/A1-t3"),
 * an output path derived from the run or pair and the options, and a key
 * (SHA-256 of the ditherlab version, the analysis, its options and its
 * inputs' SHA-256s): a task whose key has a successful result in the
 * catalog with its output still as recorded is up to date.  The same plan
 * is made by every process that reads the same campaign and catalog, so a
 * Slurm array element can run "task N" of it.
 *
 * Tasks run as child processes of the ditherlab binary (one crashing
 * task never takes the runner down); each result, failed or not, is a
 * row in the catalog.  The campaign tables (campaign/tables.h) are the
 * last step, made from what the catalog holds.
 */
#ifndef DL_CAMP_PLAN_H
#define DL_CAMP_PLAN_H

#include <stdbool.h>
#include <stdio.h>
#include "../common/dl.h"
#include "../formats/campaign.h"
#include "../formats/catalog.h"

struct camp_run {
	char path[4096]; /* absolute, as the commands get it */
	char stem[96];   /* names its outputs */
	struct cat_run cat;
};

struct camp_pair {
	char name[64];     /* "A1-t3", or the [pair NAME] */
	int before, after; /* indices into runs */
};

enum camp_state { CAMP_TODO, CAMP_UPTODATE };

#define CAMP_MAX_ARGS 96
#define CAMP_MAX_INPUTS 16 /* two runs and the files the options name */

struct camp_task {
	int index;
	char id[160];
	enum camp_kind kind;
	int run, pair; /* -1 where not used */
	int argc;
	char *argv[CAMP_MAX_ARGS]; /* "spectrum", ...: the ditherlab subcommand */
	char options[2048];        /* the analysis options, as recorded */
	char output[4096];
	bool to_stdout; /* the command prints its tables: the runner captures them */
	int n_inputs;
	char input_path[CAMP_MAX_INPUTS][4096];
	char input_sha256[CAMP_MAX_INPUTS][65];
	char key[65];
	enum camp_state state;
	char reason[600]; /* why it runs (or "up to date") */
};

struct camp_plan {
	const struct campaign *cf;
	char campaign_path[4096]; /* absolute */
	char catalog_path[4096];
	char outdir[4096];
	int nruns;
	struct camp_run *runs;
	int npairs;
	struct camp_pair *pairs;
	int ntasks;
	struct camp_task *tasks;
	char digest[65]; /* SHA-256 of every task's id and key, in order */
};

/* Resolves a path of the campaign file against its directory. */
void camp_resolve(const struct campaign *cf, const char *path, char *out, size_t n);

/*
 * Builds the plan: selects and indexes the runs (each glob must match a
 * run file, each explicit pair's runs must exist), forms the pairs
 * (by IMU serial and test number from the runs' labels, or explicit;
 * the two runs of a pair must have the same gyro set), and lists the
 * tasks with their keys.  Option values that name an existing file
 * (relative to the campaign file) are given as absolute paths and hashed
 * as inputs.  Returns 0 / DL_EINVAL "FILE:LINE: ..." / DL_EIO.
 */
int camp_plan_build(struct camp_plan *p, const struct campaign *cf, struct cat_db *db,
		    struct dl_err *err);
void camp_plan_release(struct camp_plan *p);

/* Decides each task's state and reason from the catalog.  Returns the
 * number of tasks to run, or a DL_E* code. */
int camp_plan_check(struct camp_plan *p, struct cat_db *db, struct dl_err *err);

/* Writes the plan as a tab-separated task list: a "# ditherlab campaign
 * plan" header with the digest, then per task index, id, state, output
 * and the command line (formats/campaign.md).  Returns 0 / -1. */
int camp_plan_write(FILE *f, const struct camp_plan *p);

/* ------------------------------------------------------------ running */

/* What the runner tells its caller (cli/ draws the progress line). */
struct camp_events {
	void (*started)(void *user, const struct camp_task *t, int running);
	void (*finished)(void *user, const struct camp_task *t, const struct cat_result *r);
	void *user;
};

/*
 * Runs the tasks in state CAMP_TODO (all of `only` when only >= 0: that
 * one task, whatever its state), at most `jobs` at once, each as
 * `exe SUBCOMMAND ...` with its stderr in OUTDIR/logs/ID.log, and records
 * each result in the catalog.  A failing task does not stop the others.
 * Returns the number of failed tasks, or a DL_E* code when the runner
 * itself cannot go on (the catalog cannot be written).
 */
int camp_plan_run(struct camp_plan *p, struct cat_db *db, const char *exe, int jobs, int only,
		  const struct camp_events *ev, struct dl_err *err);

/* ------------------------------------------------------------ finish */

#define CAMP_FINISH_OUTPUTS 4 /* campaign.md, .csv, .json, .html */

/* The campaign tables (campaign/tables.h) as the last step: made from
 * the per-pair results the catalog holds, recorded like a task. */
struct camp_finish {
	bool applicable; /* the campaign has [peaks] or [accuracy] */
	enum camp_state state;
	char reason[600];
	char key[65];
	char output[CAMP_FINISH_OUTPUTS][4096];
	int missing; /* pairs without a current peaks/accuracy result */
	char missing_text[1024];
};

/* Decides whether the tables are up to date (call after camp_plan_check,
 * which says which pair results are current).  Returns 0 / DL_E*. */
int camp_finish_check(struct camp_plan *p, struct cat_db *db, struct camp_finish *fin,
		      struct dl_err *err);

/* Writes the tables and the HTML report (OUTPUT/campaign.{md,csv,json,html})
 * and records them.  Returns 0 / DL_E*. */
int camp_finish_run(struct camp_plan *p, struct cat_db *db, struct camp_finish *fin,
		    const char *command_line, struct dl_err *err);

#endif

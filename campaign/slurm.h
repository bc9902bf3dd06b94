/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * slurm.h - a campaign's tasks as a Slurm job array (`campaign --slurm`).
 *
 * A campaign past one machine runs the same tasks a local run would, one
 * per array element: each element runs `ditherlab campaign FILE --task ID`
 * on whichever node Slurm gives it and records its result row in the
 * catalog on shared storage, and a job that depends on the whole array
 * (afterok) runs `campaign FILE --finish` for the campaign tables and
 * report.  So the outputs are the ones a local run makes, by the same
 * code; this module only writes the submission (the task list and two
 * batch scripts, in a directory of their own under the campaign's output
 * tree) and calls sbatch.
 *
 * Only the tasks that need work are submitted; the caller decides which
 * (the same planning a local run does).  The task list is frozen at
 * submission: an element reads its task's ID from its line, so a second
 * submission while the first is still queued writes a new directory and
 * never changes what a queued element runs.  A site's MaxArraySize
 * (scontrol show config; Slurm's default 1001) splits a long list into
 * several arrays, and the finish job waits for all of them.
 */
#ifndef DL_CAMPAIGN_SLURM_H
#define DL_CAMPAIGN_SLURM_H

#include <stdbool.h>
#include "../common/dl.h"
#include "plan.h"

#define CSLURM_MAX_ARGS 16
#define CSLURM_MAX_ARRAYS 64

/* The sbatch options --slurm-opt gave, each as sbatch spells it
 * ("--partition=debug"); they go to every job of the submission.
 * max_running is the array's "%K" limit (0: Slurm decides). */
struct cslurm_opts {
	int n;
	char arg[CSLURM_MAX_ARGS][320];
	int max_running;
};

/*
 * Adds "KEY=VALUE[,KEY=VALUE...]" to o.  KEY is partition, time, mem,
 * account, qos, constraint, cpus-per-task (sbatch's options of those
 * names) or max-running (elements at once).  Values are checked for
 * their shape here (a value sbatch would misread is refused, not passed
 * on); sbatch checks them against the site.  DL_EINVAL naming the item.
 */
int cslurm_opts_add(struct cslurm_opts *o, const char *spec, struct dl_err *err);

/* A submission: what to run and where its files go. */
struct cslurm_plan {
	const char *campaign;    /* the campaign file (made absolute here) */
	const char *outdir;      /* the campaign's output tree: the
				    submission goes to OUTDIR/slurm/<stamp>/ */
	const char *name;        /* the jobs' name (the campaign's), or NULL */
	const char *program;     /* the ditherlab the jobs run; NULL: this one */
	const char *const *task; /* the IDs `--task` takes, of the tasks to run */
	int n_tasks;             /* may be 0 when only the tables need work */
	bool tables;             /* submit the --finish job (after the array) */
};

/* What was submitted. */
struct cslurm_jobs {
	char dir[4096]; /* the submission's directory: tasks, scripts, logs */
	int n_arrays;   /* arrays of at most MaxArraySize elements */
	char array_id[CSLURM_MAX_ARRAYS][32];
	int array_size[CSLURM_MAX_ARRAYS];
	char finish_id[32]; /* the job running --finish ("" if none) */
	int max_array_size; /* the site's limit the split used */
};

/*
 * Writes the task list and the batch scripts and submits the arrays and
 * the finish job.  sbatch not on PATH, or refusing a job, is DL_EIO with
 * its reason (and any arrays already submitted are cancelled, so no
 * half-submission is left queued).  With tasks the finish job depends
 * on the arrays (afterok); with none (only the tables are out of date)
 * it is the one job.  Neither tasks nor tables is DL_EUSAGE: the caller
 * says "nothing to do" instead of submitting an empty array.
 */
int cslurm_submit(const struct cslurm_plan *p, const struct cslurm_opts *o,
		  struct cslurm_jobs *jobs, struct dl_err *err);

/*
 * cslurm_submit for a checked campaign plan (campaign/plan.h): its tasks
 * in state CAMP_TODO, by index, and the whole plan beside them as
 * plan.tsv (camp_plan_write's task list) for the record of what was
 * submitted and why; tables as in struct cslurm_plan.
 */
int cslurm_submit_plan(const struct camp_plan *p, bool tables, const struct cslurm_opts *o,
		       struct cslurm_jobs *jobs, struct dl_err *err);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * slurmcli.h - `campaign --slurm` and `--slurm-opt`: the two options as
 * entries of campaign's option table, and the submission's messages.
 * The submission itself is campaign/slurm.c; this is what cli/ adds to
 * it (usage errors, printing the job ids), kept out of cmd-campaign.c so
 * that the local runner's command stays the local runner's.
 */
#ifndef DL_SLURMCLI_H
#define DL_SLURMCLI_H

#include <stdbool.h>
#include "../campaign/plan.h"
#include "../campaign/slurm.h"
#include "parseopt.h"

struct slurmcli {
	bool on;
	bool given_opt; /* --slurm-opt was given (meaningless without --slurm) */
	struct cslurm_opts opts;
};

po_call_fn slurmcli_opt;

/* The options, for a struct slurmcli `s` of static storage. */
#define SLURMCLI_OPTIONS(s) \
	PO_FLAG_OPT(0, "slurm", &(s).on, \
		    "submit the tasks to run as a Slurm job array (sbatch), and\n" \
		    "a job after it (afterok) for the campaign tables and report"), \
		PO_CALL_OPT(0, "slurm-opt", &(s), "KEY=VAL,...", slurmcli_opt, \
			    "sbatch options for --slurm: partition, time, mem, account,\n" \
			    "qos, constraint, cpus-per-task; max-running=K elements at once")

/* After option parsing: --slurm-opt without --slurm, or --slurm with an
 * option that runs tasks here (conflict names it, NULL: none), is a
 * usage error. */
void slurmcli_check(const char *cmd, const struct slurmcli *s, const char *conflict);

/*
 * Submits the plan's tasks that need work (ntodo of them, from
 * camp_plan_check) and, with tables, the job for the campaign tables
 * after them; prints the job ids, or says that there is nothing to
 * submit.  Returns the exit status.
 */
int slurmcli_submit(const struct slurmcli *s, const struct camp_plan *p, int ntodo, bool tables,
		    bool quiet);

#endif

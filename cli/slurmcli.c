/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * slurmcli.c - `campaign --slurm`: the options' checks and the
 * submission's messages (slurmcli.h).  The job ids go to stdout, one
 * "KIND ID" line each, so a script can wait for them; what they mean
 * goes to stderr.
 */
#include "slurmcli.h"

#include <stdio.h>
#include "cli.h"

void slurmcli_opt(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct slurmcli *s = value;
	struct dl_err err = DL_ERR_INIT;
	if (cslurm_opts_add(&s->opts, arg, &err))
		usage_error(cmd, "%s", err.msg);
	s->given_opt = true;
}

void slurmcli_check(const char *cmd, const struct slurmcli *s, const char *conflict)
{
	if (s->given_opt && !s->on)
		usage_error(cmd, "--slurm-opt is for --slurm");
	if (s->on && conflict)
		usage_error(cmd, "--slurm submits the tasks to Slurm: %s runs them here", conflict);
}

int slurmcli_submit(const struct slurmcli *s, const struct camp_plan *p, int ntodo, bool quiet)
{
	if (ntodo == 0) {
		fprintf(stderr, "campaign: 0 tasks to run: nothing submitted to Slurm\n");
		return EXIT_OK;
	}
	struct cslurm_jobs j;
	struct dl_err err = DL_ERR_INIT;
	if (cslurm_submit_plan(p, &s->opts, &j, &err))
		die_err(&err);
	for (int i = 0; i < j.n_arrays; i++)
		printf("array %s\n", j.array_id[i]);
	printf("finish %s\n", j.finish_id);
	if (!quiet) {
		fprintf(stderr, "campaign: %d task%s to run, submitted to Slurm as ", ntodo,
			ntodo == 1 ? "" : "s");
		for (int i = 0; i < j.n_arrays; i++)
			fprintf(stderr, "%sarray %s (%d elements)", i ? ", " : "", j.array_id[i],
				j.array_size[i]);
		fprintf(stderr,
			"; job %s makes the campaign tables after all of %s succeeded\n"
			"campaign: task list, scripts and logs in %s/; a failed task cancels "
			"the tables job, and running --slurm again submits only what failed\n",
			j.finish_id, j.n_arrays == 1 ? "it" : "them", j.dir);
	}
	return EXIT_OK; /* main() flushes stdout (cli_finish) */
}

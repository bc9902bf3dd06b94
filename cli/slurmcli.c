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

int slurmcli_submit(const struct slurmcli *s, const struct camp_plan *p, int ntodo, bool tables,
		    bool quiet)
{
	if (ntodo == 0 && !tables) {
		fprintf(stderr, "campaign: 0 tasks to run: nothing submitted to Slurm\n");
		return EXIT_OK;
	}
	struct cslurm_jobs j;
	struct dl_err err = DL_ERR_INIT;
	if (cslurm_submit_plan(p, tables, &s->opts, &j, &err))
		die_err(&err);
	for (int i = 0; i < j.n_arrays; i++)
		printf("array %s\n", j.array_id[i]);
	if (tables)
		printf("finish %s\n", j.finish_id);
	if (quiet)
		return EXIT_OK; /* main() flushes stdout (cli_finish) */
	fprintf(stderr, "campaign: %d task%s to run", ntodo, ntodo == 1 ? "" : "s");
	if (ntodo) {
		fprintf(stderr, ", submitted to Slurm as ");
		for (int i = 0; i < j.n_arrays; i++)
			fprintf(stderr, "%sarray %s (%d elements)", i ? ", " : "", j.array_id[i],
				j.array_size[i]);
	}
	if (tables && ntodo)
		fprintf(stderr, "; job %s makes the campaign tables after all of %s succeeded",
			j.finish_id, j.n_arrays == 1 ? "it" : "them");
	else if (tables)
		fprintf(stderr, "; only the campaign tables are out of date: job %s makes them",
			j.finish_id);
	fprintf(stderr, "\ncampaign: task list, scripts and logs in %s/", j.dir);
	if (ntodo)
		fprintf(stderr,
			"; a failed task fails its element%s, and running --slurm again "
			"submits only what failed",
			tables ? " and cancels the tables job" : "");
	fputc('\n', stderr);
	return EXIT_OK;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-campaign.c - `ditherlab campaign CAMPAIGN.ini`: reprocess a test
 * campaign (formats/campaign.md).  The campaign file names the runs, the
 * pairs and the analyses; the plan (campaign/plan.h) is a list of
 * ditherlab commands, of which only those whose inputs, options or
 * ditherlab version changed since their recorded result run, -j at a
 * time, each in its own process.  --task N runs one planned task and
 * --plan-out writes the list: what a Slurm array element and its
 * submitter use.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "progline.h"
#include "slurmcli.h"
#include "../campaign/plan.h"
#include "../formats/inifile.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static struct campaign_cli {
	int jobs, task;
	bool dry_run, quiet, finish;
	const char *plan_out;
} cli = { .jobs = 0, .task = -1 };
static struct slurmcli slurm;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_INT_OPT('j', "jobs", &cli.jobs, "N", 1, 1024,
		   "tasks at once (default: the number of cores)"),
	PO_FLAG_OPT('n', "dry-run", &cli.dry_run, "list what would run and why; run nothing"),
	PO_INT_OPT(0, "task", &cli.task, "N", 0, 1e9,
		   "run planned task N only (0-based, as --plan-out lists)\n"
		   "and record its result: one Slurm array element"),
	PO_FLAG_OPT(0, "finish", &cli.finish,
		    "only the campaign tables and report, from the results\n"
		    "the catalog holds (the job after a Slurm array)"),
	PO_STRING_OPT(
		0, "plan-out", &cli.plan_out, "FILE",
		"write the plan as a tab-separated task list\n(formats/campaign.md) and run nothing"),
	PO_FLAG_OPT('q', "quiet", &cli.quiet, "no progress line, no summary"),
	SLURMCLI_OPTIONS(slurm),
	PO_END_OF_TABLE,
};

const struct cmd_help cmd_campaign_help = {
	"usage: ditherlab campaign CAMPAIGN.ini [-j N] [--dry-run] [--task N] [--plan-out FILE]\n"
	"       ditherlab campaign CAMPAIGN.ini --slurm [--slurm-opt KEY=VALUE,...]\n",
	"Runs a campaign's analyses over its runs and before/after pairs: each task\n"
	"a ditherlab command (spectrum, allan, ods per run; peaks, accuracy, report per\n"
	"pair) in a process of its own, its result recorded in the catalog, so a\n"
	"rerun does only what failed or changed (inputs' SHA-256s, options,\n"
	"ditherlab version).  Outputs go to the campaign's output tree, named by\n"
	"the run or pair and the options; task logs to OUTPUT/logs/.\n",
	options,
	"examples:\n"
	"    ditherlab campaign camp.ini --dry-run\n"
	"    ditherlab campaign camp.ini -j 2\n",
	NULL, /* no sub-commands */
};

/* The entry of a command's option table named `name` (included tables
 * too), or NULL; names[] collects every name for "did you mean". */
static const struct po_opt *find_opt(const struct po_opt *t, const char *name, const char **names,
				     int *n)
{
	for (; t && t->kind != PO_END; t++) {
		const struct po_opt *o;

		if (t->kind == PO_INCLUDE) {
			if ((o = find_opt(t->value, name, names, n)))
				return o;
			continue;
		}
		if (!t->long_name)
			continue;
		if (*n < 256)
			names[(*n)++] = t->long_name;
		if (!strcmp(t->long_name, name))
			return t;
	}
	return NULL;
}

/* Every analysis option must be one its command takes, and not one the
 * campaign sets itself. */
static void check_options(struct campaign *cf)
{
	static const char *const reserved[] = { "output", "force", "quiet", "format",
						"before", "after", "help" };

	for (int k = 0; k < CAMP_NKINDS; k++) {
		struct camp_analysis *a = &cf->an[k];
		const struct cmd *c = cli_find(camp_kind_name(k));

		for (int i = 0; i < a->nopts; i++) {
			struct camp_opt *o = &a->opt[i];
			const char *names[256], *near;
			int n = 0;
			const struct po_opt *po;
			bool on;

			for (unsigned r = 0; r < sizeof reserved / sizeof reserved[0]; r++)
				if (!strcmp(o->key, reserved[r]))
					die("%s:%d: [%s] %s: the campaign sets it", cf->path,
					    o->line, camp_kind_name(k), o->key);
			po = find_opt(c->help->opts, o->key, names, &n);
			if (!po) {
				near = po_closest(o->key, names, n);
				die("%s:%d: %s has no option --%s%s%s%s", cf->path, o->line,
				    camp_kind_name(k), o->key, near ? "; did you mean --" : "",
				    near ? near : "", near ? "?" : "");
			}
			if (po->kind == PO_RENAMED)
				die("%s:%d: [%s] %s: now %s", cf->path, o->line, camp_kind_name(k),
				    o->key, po->help);
			if (po->flags & PO_LIST)
				die("%s:%d: [%s] %s: the campaign gives the runs", cf->path,
				    o->line, camp_kind_name(k), o->key);
			if (po->kind != PO_FLAG && !o->value[0])
				die("%s:%d: [%s] %s needs a value", cf->path, o->line,
				    camp_kind_name(k), o->key);
			if (po->kind == PO_FLAG) {
				on = true;
				if (o->value[0] && !inifile_bool(o->value, &on))
					die("%s:%d: [%s] %s is a flag: yes or no", cf->path,
					    o->line, camp_kind_name(k), o->key);
				o->flag = true;
				if (!on) /* "no": as if not given */
					memmove(o, o + 1, (size_t)(--a->nopts - i--) * sizeof *o);
			}
		}
	}
}

/* The progress line and the failures, as tasks start and end. */
struct watch {
	struct progline line;
	int done, failed, total;
	const struct camp_task *current;
	bool quiet;
	char (*fail)[1200];
};

static void on_started(void *user, const struct camp_task *t, int running)
{
	struct watch *w = user;
	char cur[200];

	(void)running;
	w->current = t;
	snprintf(cur, sizeof cur, "running %s", t->id);
	progline_tasks(&w->line, (uint64_t)w->done, cur);
}

static void on_finished(void *user, const struct camp_task *t, const struct cat_result *r)
{
	struct watch *w = user;
	char cur[200];

	w->done++;
	if (r->exit_status) {
		snprintf(w->fail[w->failed++], sizeof w->fail[0], "%s: exit %d: %s", t->id,
			 r->exit_status, r->error);
	}
	snprintf(cur, sizeof cur, "%s %s", r->exit_status ? "failed" : "done", t->id);
	progline_tasks(&w->line, (uint64_t)w->done, cur);
}

static void exe_path(char *buf, size_t n)
{
	ssize_t k = readlink("/proc/self/exe", buf, n - 1);

	if (k <= 0)
		die("cannot find the ditherlab binary (/proc/self/exe)");
	buf[k] = 0;
}

static void write_plan(const struct camp_plan *p, const char *path)
{
	struct outfile of;
	struct dl_err err = DL_ERR_INIT;
	FILE *f = outfile_open_stream(&of, path, true, &err);

	if (!f || outfile_close_stream(&of, f, camp_plan_write(f, p), &err))
		die_err(&err);
}

static void dry_run(const struct camp_plan *p, const struct camp_finish *fin, int todo, int total)
{
	for (int i = 0; i < p->ntasks; i++) {
		const struct camp_task *t = &p->tasks[i];

		printf("%4d  %-5s %-28s %s\n", t->index, t->state == CAMP_TODO ? "run" : "skip",
		       t->id, t->reason);
	}
	printf("   -  %-5s %-28s %s\n", fin->state == CAMP_TODO ? "run" : "skip", "campaign tables",
	       fin->reason);
	printf("%d tasks to run, %d up to date\n", todo, total - todo);
}

/* The campaign tables, when they are not up to date; a warning names
 * the pairs they had to do without. */
static bool finish(struct camp_plan *p, struct cat_db *db, struct camp_finish *fin)
{
	struct dl_err err = DL_ERR_INIT;

	if (!fin->applicable || fin->state == CAMP_UPTODATE)
		return false;
	if (fin->missing)
		warn("the campaign tables lack %d pair results (failed or not run): %s",
		     fin->missing, fin->missing_text);
	if (camp_finish_run(p, db, fin, cli_command_line(), &err))
		die_err(&err);
	if (!cli.quiet)
		fprintf(stderr, "campaign: tables in %s\n", fin->output[CAMP_FINISH_OUTPUTS - 1]);
	return true;
}

int cmd_campaign(int argc, char **argv)
{
	struct campaign cf;
	struct camp_plan p;
	struct camp_finish fin;
	struct cat_db *db;
	struct dl_err err = DL_ERR_INIT;
	struct watch w = { .quiet = false };
	struct camp_events ev = { on_started, on_finished, &w };
	char exe[PATH_MAX];
	double t0 = dl_monotonic();
	int n = po_parse("campaign", options, argc, argv), todo, failed, total;

	if (n != 1)
		usage_error("campaign", "expected one campaign file");
	slurmcli_check("campaign", &slurm,
		       cli.task >= 0 ? "--task"
		       : cli.finish  ? "--finish"
		       : cli.jobs    ? "-j"
				     : NULL);
	if (cli.jobs == 0)
		cli.jobs = (int)sysconf(_SC_NPROCESSORS_ONLN) > 0
				 ? (int)sysconf(_SC_NPROCESSORS_ONLN)
				 : 1;
	if (camp_load(&cf, argv[0], &err))
		die_err(&err);
	check_options(&cf);
	{
		char dbpath[8192];

		camp_resolve(&cf, cf.catalog, dbpath, sizeof dbpath);
		db = cat_open(dbpath, CAT_CREATE, &err);
		if (!db)
			die_err(&err);
	}
	if (camp_plan_build(&p, &cf, db, &err) || (todo = camp_plan_check(&p, db, &err)) < 0 ||
	    camp_finish_check(&p, db, &fin, &err))
		die_err(&err);
	total = p.ntasks + fin.applicable;
	if (cli.finish) {
		if (fin.state == CAMP_UPTODATE && !cli.quiet)
			fprintf(stderr, "campaign: %s\n", fin.reason);
		finish(&p, db, &fin);
		cat_close(db, NULL);
		camp_plan_release(&p);
		camp_release(&cf);
		return fin.missing ? EXIT_FAIL : EXIT_OK;
	}
	if (cli.task >= p.ntasks)
		die("%s: --task %d: the plan has %d tasks (0..%d)", cf.path, cli.task, p.ntasks,
		    p.ntasks - 1);
	if (cli.plan_out || cli.dry_run) {
		if (cli.plan_out)
			write_plan(&p, cli.plan_out);
		if (cli.dry_run)
			dry_run(&p, &fin, todo + (fin.state == CAMP_TODO), total);
		cat_close(db, NULL);
		camp_plan_release(&p);
		camp_release(&cf);
		return EXIT_OK;
	}
	if (slurm.on) {
		/* the tables job when there are tables and they will change */
		int st = slurmcli_submit(&slurm, &p, todo,
					 fin.applicable && (todo || fin.state == CAMP_TODO),
					 cli.quiet);

		cat_close(db, NULL);
		camp_plan_release(&p);
		camp_release(&cf);
		return st;
	}
	if (cli.task >= 0) {
		todo = p.tasks[cli.task].state == CAMP_TODO;
		if (!todo && !cli.quiet)
			fprintf(stderr, "campaign: task %d (%s) is up to date\n", cli.task,
				p.tasks[cli.task].id);
	}
	w.total = todo;
	w.fail = dl_calloc((size_t)(todo ? todo : 1), sizeof *w.fail);
	progline_begin(&w.line, "campaign", (uint64_t)todo, cli.quiet);
	exe_path(exe, sizeof exe);
	failed = todo ? camp_plan_run(&p, db, exe, cli.jobs, cli.task, &ev, &err) : 0;
	progline_end(&w.line);
	if (failed < 0)
		die_err(&err);
	if (cli.task < 0 && todo &&
	    (camp_plan_check(&p, db, &err) < 0 || camp_finish_check(&p, db, &fin, &err)))
		die_err(&err);
	if (cli.task < 0) {
		todo += fin.state == CAMP_TODO;
		w.done += finish(&p, db, &fin);
	}
	if (!cli.quiet && cli.task < 0) {
		fprintf(stderr, "campaign: %d tasks to run, %d up to date", todo, total - todo);
		if (todo)
			fprintf(stderr, "; %d done, %d failed (%.1f s, -j %d)", w.done - w.failed,
				w.failed, dl_monotonic() - t0, cli.jobs);
		fputc('\n', stderr);
	}
	for (int i = 0; i < w.failed; i++)
		fprintf(stderr, "ditherlab: error: %s\n", w.fail[i]);
	if (w.failed && !cli.quiet)
		fprintf(stderr, "campaign: the task logs are in %s/logs/\n", p.outdir);
	free(w.fail);
	if (cat_close(db, &err))
		die_err(&err);
	camp_plan_release(&p);
	camp_release(&cf);
	return failed ? EXIT_FAIL : EXIT_OK;
}

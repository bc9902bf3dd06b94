/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-accuracy.c - `ditherlab accuracy`: the paper's gyro accuracy figure
 * (standard deviation of the 100 s means) with its interval and the bias,
 * per gyro and run; with --before/--after, the repeatability comparison
 * of Table 10 with its trend column and a summary.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "gyroin.h"
#include "../report/gyroreport.h"
#include "../report/report.h"
#include "../formats/provenance.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct acc_cli {
	struct gyroin in;
	struct accuracy_opts ao;
	double span[2];
	bool has_span, force, quiet;
	double threshold;
	int format;
	const char *output;
	const char **runs[3]; /* plain, before, after */
	int nruns[3];
	int list; /* where the next run goes */
};

static struct acc_cli cli = { .ao.window_s = 100, .threshold = 1e-4 };

static void add_run(const char *cmd, const char *opt, const char *path, void *value)
{
	struct acc_cli *c = value;
	int list = c->list;

	(void)cmd;
	(void)opt;
	c->runs[list] = dl_realloc(c->runs[list], (c->nruns[list] + 1) * sizeof(char *));
	c->runs[list][c->nruns[list]++] = path;
}

static void set_list(const char *cmd, const char *opt, const char *arg, void *value)
{
	(void)cmd;
	(void)arg;
	((struct acc_cli *)value)->list = !strcmp(opt, "--after") ? 2 : 1;
}

static void parse_span(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct acc_cli *c = value;
	char buf[256], *f[3];

	dl_strlcpy(buf, arg, sizeof buf);
	if (cli_split(buf, ':', f, 3) != 2)
		usage_error(cmd, "%s must be START:END in seconds", opt);
	c->span[0] = cli_double(cmd, opt, f[0]);
	c->span[1] = cli_double(cmd, opt, f[1]);
	if (!(c->span[0] >= 0 && c->span[1] > c->span[0]))
		usage_error(cmd, "%s: need 0 <= START < END", opt);
	c->has_span = true;
}

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	GYROIN_ACCURACY_WINDOW(&cli.ao.window_s),
	PO_CALL_OPT(0, "span", &cli, "A:B", parse_span,
		    "also the same over the time span A..B s from the start"),
	PO_SWITCH("before", &cli, "RUN...", set_list, "the runs that follow are 'before' runs"),
	PO_SWITCH("after", &cli, "RUN...", set_list, "the runs that follow are 'after' runs"),
	GYROIN_THRESHOLD(&cli.threshold),
	GYROIN_CONFIDENCE(&cli.ao.confidence),
	PO_ENUM_OPT(0, "format", &cli.format, "F", "md|csv|json", "md (default), csv, json"),
	CLI_OUTPUT_OPTIONS(&cli.output, &cli.force, &cli.quiet,
			   "also write the tables to an HDF5 result file"),
	GYROIN_OPTIONS(cli.in),
	PO_ARGS_CALL(&cli, add_run),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_accuracy_help = {
	"usage: ditherlab accuracy RUN... [options]\n"
	"       ditherlab accuracy --before RUN... --after RUN... [options]\n",
	"The gyro accuracy of the paper: the standard deviation (N-1) of the\n"
	"non-overlapping window means (100 s) over the run, with a chi-square\n"
	"interval, and the bias (mean rate), per gyro, in deg/h.  Windows with a\n"
	"missing sample are skipped and counted.  With --before and --after, each\n"
	"before run is compared with the after run of the same test number (in the\n"
	"order given when a run has none), gyro by gyro, gyros paired by sensitive\n"
	"axis (Table 10): trend Improvement when the accuracy improved by at least the\n"
	"threshold, Degradation when it got worse by more, else Small perturbation.\n"
	"RUN is a run file, a text/CSV series or a .npy array.\n",
	options,
	"examples:\n"
	"    ditherlab accuracy run1.h5 --span 0:3600\n"
	"    ditherlab accuracy --before b1.h5 b2.h5 --after a1.h5 a2.h5\n",
	NULL, /* no sub-commands */
};

static void parse_args(struct acc_cli *c, int argc, char **argv)
{
	po_parse("accuracy", options, argc, argv);
	if (c->nruns[1] != c->nruns[2])
		usage_error("accuracy",
			    "%d --before runs but %d --after runs: they are "
			    "compared in pairs",
			    c->nruns[1], c->nruns[2]);
	if (c->nruns[0] + c->nruns[1] == 0)
		usage_error("accuracy", "no run given");
	if (c->nruns[0] && c->nruns[1])
		usage_error("accuracy", "give either runs or --before/--after runs");
	for (int l = 0; l < 3; l++)
		gyroin_check_old_f("accuracy", (char **)c->runs[l], c->nruns[l], c->force);
}

/* What to do about too few windows: a --window that gives two, when the
 * span is long enough for one of at least two samples. */
static const char *window_advice(const struct gyro_series *s, const struct accuracy_result *r)
{
	static char buf[128];
	double half = accuracy_two_windows(r, s->tau0);

	if (r->n_gapped)
		snprintf(buf, sizeof buf, " (%zu windows hold a gap)", r->n_gapped);
	else if (half > 0)
		snprintf(buf, sizeof buf, "; use --accuracy-window %g or shorter", half);
	else
		snprintf(buf, sizeof buf, "; the series is too short for any window");
	return buf;
}

static void accuracy_of(const struct acc_cli *c, const struct gyro_series *s,
			const struct accuracy_opts *o, struct accuracy_result *r)
{
	struct dl_err err = DL_ERR_INIT;

	if (accuracy_compute(s->rate, s->n, s->tau0, o, r, &err))
		die("%s: %s: %s", s->source, s->name, err.msg);
	if (r->n_windows < 2)
		die("%s: %s: %zu whole %g s windows without a gap in %g s: the accuracy "
		    "needs 2%s",
		    s->source, s->name, r->n_windows, o->window_s, r->t_end_s - r->t_start_s,
		    window_advice(s, r));
	if (r->n_gapped)
		warn("%s: %s: %zu of %zu windows skipped for missing samples", s->source, s->name,
		     r->n_gapped, r->n_gapped + r->n_windows);
}

/* accuracy rows of one run; returns its gyros (caller frees) */
static struct t10_gyro *run_rows(const struct acc_cli *c, const char *path, struct restab *t,
				 int *ng)
{
	struct gyro_series *s;
	struct t10_gyro *rg;

	gyroin_load(&c->in, path, &s, ng);
	rg = dl_calloc(*ng + 1, sizeof *rg);
	for (int g = 0; g < *ng; g++) {
		struct accuracy_result r;
		char span[64];

		accuracy_of(c, &s[g], &c->ao, &r);
		snprintf(span, sizeof span, "%g:%g", r.t_start_s, r.t_end_s);
		gyroreport_accuracy_row(t, path, s[g].name, span, &r);
		rg[g].accuracy = r.accuracy;
		rg[g].axis = s[g].axis;
		rg[g].dither_Hz = s[g].dither_Hz;
		dl_strlcpy(rg[g].name, s[g].name, sizeof rg[g].name);
		if (c->has_span) {
			struct accuracy_opts o = c->ao;

			o.t_start_s = c->span[0];
			o.t_end_s = c->span[1];
			accuracy_of(c, &s[g], &o, &r);
			snprintf(span, sizeof span, "%g:%g", r.t_start_s, r.t_end_s);
			gyroreport_accuracy_row(t, path, s[g].name, span, &r);
		}
	}
	gyroseries_destroy(s, *ng);
	return rg;
}

/* The before/after pairs: by the run files' test numbers when every run
 * has one, else in the order given; a label that names the other side is
 * warned about.  perm[i] is the after run of before run i. */
static bool pair_tests(const struct acc_cli *c, int *perm, char (*test)[72])
{
	int n = c->nruns[1];
	struct rpt_run_id *id[2];
	struct rf_run_info *ri[2];
	struct dl_err err = DL_ERR_INIT;
	char warning[2400];
	int rc;

	for (int l = 0; l < 2; l++) {
		id[l] = dl_calloc(n + 1, sizeof *id[l]);
		ri[l] = dl_calloc(n + 1, sizeof *ri[l]);
		for (int i = 0; i < n; i++) {
			id[l][i].path = c->runs[l + 1][i];
			if (gyroin_run_info(id[l][i].path, &ri[l][i]))
				id[l][i].test = ri[l][i].test_number;
			if (rpt_label_warning(warning, sizeof warning, id[l][i].path,
					      ri[l][i].label, l ? RPT_AFTER : RPT_BEFORE))
				warn("%s", warning);
		}
	}
	if ((rc = rpt_pair_tests(id[0], id[1], n, perm, test, warning, sizeof warning, &err)) < 0)
		die("%s", err.msg);
	if (*warning)
		warn("%s", warning);
	for (int l = 0; l < 2; l++) {
		free(id[l]);
		free(ri[l]);
	}
	return rc == 1;
}

static void table10(const struct acc_cli *c, struct restab *acc_tab, struct restab **tab,
		    struct restab **sum)
{
	int n = c->nruns[1], ne = 0, *perm = dl_malloc((n + 1) * sizeof *perm);
	char(*test)[72] = dl_calloc(n + 1, sizeof *test);
	struct t10_entry *e = NULL;
	struct dl_err err = DL_ERR_INIT;

	pair_tests(c, perm, test);
	for (int i = 0; i < n; i++) {
		const char *bp = c->runs[1][i], *ap = c->runs[2][perm[i]];
		int gb, ga;
		struct t10_gyro *b = run_rows(c, bp, acc_tab, &gb);
		struct t10_gyro *a = run_rows(c, ap, acc_tab, &ga);

		if (gyroreport_t10_pair(bp, b, gb, ap, a, ga, test[i], &e, &ne, &err))
			die("%s", err.msg);
		free(b);
		free(a);
	}
	free(perm);
	free(test);
	gyroreport_table10(e, ne, c->threshold, tab, sum);
	free(e);
}

int cmd_accuracy(int argc, char **argv)
{
	struct acc_cli c;
	struct restab *t[3];
	int nt = 1;
	struct dl_err err = DL_ERR_INIT;
	struct provenance prov = { .command_line = cli_command_line(), .source_kind = "accuracy" };

	parse_args(&cli, argc, argv);
	c = cli;
	for (int l = 0; l < 3; l++)
		for (int i = 0; i < c.nruns[l]; i++)
			cli_input(c.runs[l][i]);
	cli_output(c.output, c.force, OF_FILE);
	t[0] = gyroreport_accuracy_create(c.ao.confidence);
	if (c.nruns[1]) {
		table10(&c, t[0], &t[1], &t[2]);
		nt = 3;
	} else {
		for (int i = 0; i < c.nruns[0]; i++) {
			int ng;

			free(run_rows(&c, c.runs[0][i], t[0], &ng));
		}
	}
	/* the inputs are hashed only for outputs that record provenance */
	for (int l = 0; l < 3 && (c.output || c.format == RESTAB_JSON); l++)
		for (int i = 0; i < c.nruns[l]; i++)
			if (prov_add_hashed(&prov, c.runs[l][i], 0, &err))
				die_err(&err);
	if (restab_print(stdout, c.format, t, nt, &prov))
		die("writing the tables failed");
	if (c.output && restab_write_h5(c.output, c.force, t, nt, &prov, &err))
		die_err(&err);
	for (int i = 0; i < nt; i++)
		restab_destroy(t[i]);
	for (int l = 0; l < 3; l++)
		free(c.runs[l]);
	return EXIT_OK;
}

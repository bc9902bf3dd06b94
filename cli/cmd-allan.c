/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-allan.c - `ditherlab allan`: Allan-family deviations of gyro rate
 * series with EDF, confidence intervals and the noise type per tau, the
 * five-term noise coefficients and a Table 6-style summary.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "gyroin.h"
#include "../report/gyroreport.h"
#include "progline.h"
#include "../formats/provenance.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct allan_cli {
	struct gyroin in;
	bool dev[ALLAN_NDEV];
	bool dev_given;
	int taus_kind; /* enum allan_taus, or -1 for a list */
	double *tau_list;
	int ntau;
	int format;
	const char *output;
	bool force, quiet, no_ci, no_summary, timing;
	double confidence, window;
	int threads, repeat;
};

static struct allan_cli cli = { .threads = 2, .repeat = 1, .window = 100 };

static po_call_fn parse_devs, parse_taus;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_CALL_OPT(0, "dev", &cli, "LIST", parse_devs,
		    "adev,oadev,mdev,tdev,hdev,ohdev,totdev (default oadev)"),
	PO_CALL_OPT(0, "taus", &cli, "T", parse_taus,
		    "octave (default), decade, all, or a list of taus in s"),
	PO_ENUM_OPT(0, "format", &cli.format, "F", "md|csv|json", "md (default), csv, json"),
	CLI_OUTPUT_OPTIONS(&cli.output, &cli.force, &cli.quiet,
			   "also write the tables to an HDF5 result file"),
	GYROIN_CONFIDENCE(&cli.confidence),
	GYROIN_ACCURACY_WINDOW(&cli.window),
	PO_INT_OPT(0, "threads", &cli.threads, "N", 1, 16,
		   "threads for the phase and the taus (default 2)"),
	PO_FLAG_OPT(0, "no-ci", &cli.no_ci, "deviations only: no noise ID, EDF or intervals"),
	PO_FLAG_OPT(0, "no-summary", &cli.no_summary, "no noise coefficients or summary tables"),
	PO_FLAG_OPT(0, "timing", &cli.timing,
		    "print the analysis time on stderr and the time\nloading the input took"),
	PO_INT_OPT(0, "repeat", &cli.repeat, "N", 1, INFINITY,
		   "with --timing: the best of N analyses"),
	GYROIN_OPTIONS(cli.in),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_allan_help = {
	"usage: ditherlab allan INPUT... [options]\n",
	"Allan statistics of gyro rate series (NIST SP 1065) from run files, text/CSV\n"
	"or .npy files: each deviation at each tau with its equivalent degrees of\n"
	"freedom (Greenhall-Riley), chi-square interval and the noise type identified\n"
	"there; then the IEEE 952/647 noise coefficients (quantization, ARW, bias\n"
	"instability, RRW, rate ramp) by slope reading and by a five-term fit, and\n"
	"a per-gyro summary (bias, bias instability, ARW, RRW, accuracy).  Rates\n"
	"are in deg/h; gaps are never filled.\n",
	options,
	"example:\n"
	"    ditherlab allan run.h5 --gyro g1 --dev adev,oadev,mdev --taus decade\n",
	NULL, /* no sub-commands */
};

static void parse_devs(const char *cmd, const char *opt, const char *text, void *value)
{
	struct allan_cli *c = value;
	char *f[ALLAN_NDEV + 1], *arg = dl_strdup(text);
	int n = cli_split(arg, ',', f, ALLAN_NDEV + 1);

	memset(c->dev, 0, sizeof c->dev);
	for (int i = 0; i < n; i++) {
		int d = allan_dev_parse(f[i]);
		if (d < 0)
			usage_error(cmd, "%s: unknown deviation '%s'", opt, f[i]);
		c->dev[d] = true;
	}
	c->dev_given = true;
	free(arg);
}

static void parse_taus(const char *cmd, const char *opt, const char *text, void *value)
{
	struct allan_cli *c = value;
	char *f[4096], *arg = dl_strdup(text);
	int n;

	if (!strcmp(arg, "octave") || !strcmp(arg, "decade") || !strcmp(arg, "all")) {
		c->taus_kind = arg[0] == 'o' ? ALLAN_TAUS_OCTAVE
			     : arg[0] == 'd' ? ALLAN_TAUS_DECADE
					     : ALLAN_TAUS_ALL;
		free(arg);
		return;
	}
	n = cli_split(arg, ',', f, 4096);
	c->taus_kind = -1;
	c->tau_list = dl_realloc(c->tau_list, n * sizeof *c->tau_list);
	c->ntau = n;
	for (int i = 0; i < n; i++) {
		c->tau_list[i] = cli_double(cmd, opt, f[i]);
		if (!(c->tau_list[i] > 0))
			usage_error(cmd, "%s: %s is not a positive tau", opt, f[i]);
	}
	free(arg);
}

/* The inputs are argv[0..*n-1]. */
static void parse_args(struct allan_cli *c, int argc, char **argv, int *n)
{
	*n = po_parse("allan", options, argc, argv);
	if (!c->dev_given)
		c->dev[ALLAN_OADEV] = true;
	if (!*n)
		usage_error("allan", "no input file");
	gyroin_check_old_f("allan", argv, *n, c->force);
}

/* averaging factors of the tau option for one series */
static size_t *make_m(const struct allan_cli *c, const struct allan *a, const char *path,
		      size_t *nm)
{
	struct dl_err err = DL_ERR_INIT;
	size_t *m;
	int k;

	if (c->taus_kind >= 0) {
		*nm = allan_taus(c->taus_kind, a, NULL, 0);
		m = dl_malloc((*nm ? *nm : 1) * sizeof *m);
		allan_taus(c->taus_kind, a, m, *nm);
		return m;
	}
	m = dl_malloc(c->ntau * sizeof *m);
	if ((k = allan_taus_list(a, c->tau_list, c->ntau, m, &err)) < 0)
		die("%s: --taus: %s", path, err.msg);
	*nm = (size_t)k;
	return m;
}

struct outputs {
	struct restab **t;
	int n;
};

static void add_table(struct outputs *o, struct restab *t)
{
	o->t = dl_realloc(o->t, (o->n + 1) * sizeof *o->t);
	o->t[o->n++] = t;
}

/* Listed taus a deviation has no term for (longer than the series or its
 * longest gap-free segment supports) are named, one warning each; when
 * none is left the table would be empty, so that is an error. */
static void check_dropped(const struct allan_cli *c, const struct gyro_series *s, enum allan_dev d,
			  const size_t *m, size_t nm, const struct allan_point *p, size_t np,
			  const struct allan_info *info)
{
	for (size_t i = 0, k = 0; i < nm && c->taus_kind < 0; i++) {
		if (k < np && p[k].m == m[i]) {
			k++;
			continue;
		}
		warn("%s: %s: %s at tau %g s: no term (the longest gap-free segment is "
		     "%zu samples, %g s): left out",
		     s->source, s->name, allan_dev_name(d), (double)m[i] * info->tau0,
		     info->longest, (double)info->longest * info->tau0);
	}
	if (np == 0)
		die("%s: %s: %s: no tau the series supports (the longest gap-free segment "
		    "is %g s)",
		    s->source, s->name, allan_dev_name(d), (double)info->longest * info->tau0);
}

/* the deviations of one series; returns the analysis time */
static double analyse_devs(const struct allan_cli *c, const struct gyro_series *s,
			   struct outputs *out, struct allan **keep)
{
	struct dl_err err = DL_ERR_INIT;
	struct allan_opts o = { c->confidence, c->threads, c->no_ci };
	double best = INFINITY;

	for (int r = 0; r < c->repeat; r++) {
		double t0 = dl_monotonic();
		struct allan *a = allan_create_threads(s->rate, s->n, s->tau0, c->threads, &err);
		size_t nm, np, *m;
		struct allan_point *p;
		struct allan_info info;

		if (!a)
			die("%s: %s: %s", s->source, s->name, err.msg);
		m = make_m(c, a, s->source, &nm);
		p = dl_malloc((nm ? nm : 1) * sizeof *p);
		allan_get_info(a, &info);
		for (int d = 0; d < ALLAN_NDEV; d++) {
			if (!c->dev[d])
				continue;
			if (allan_compute(a, d, m, nm, &o, p, &np, &err))
				die_err(&err);
			if (r == c->repeat - 1) {
				check_dropped(c, s, d, m, nm, p, np, &info);
				add_table(out, gyroreport_allan_table(s->source, s->name, d, p, np,
								      &info, c->confidence));
			}
		}
		if (dl_monotonic() - t0 < best)
			best = dl_monotonic() - t0;
		free(m);
		free(p);
		if (r == c->repeat - 1)
			*keep = a;
		else
			allan_destroy(a);
	}
	return best;
}

static void summarise(const struct allan_cli *c, const struct gyro_series *s, const struct allan *a,
		      struct outputs *out, struct restab *sum)
{
	struct dl_err err = DL_ERR_INIT;
	struct noise_model slopes, fit;
	struct accuracy_opts ao = { .window_s = c->window, .confidence = c->confidence };
	struct accuracy_result acc;

	if (gyroreport_noise(a, c->threads, &slopes, &fit, &err))
		die("%s: %s: %s", s->source, s->name, err.msg);
	add_table(out, gyroreport_noise_table(s->source, s->name, &slopes, &fit));
	if (accuracy_compute(s->rate, s->n, s->tau0, &ao, &acc, &err))
		die("%s: %s: %s", s->source, s->name, err.msg);
	gyroreport_summary_row(sum, s->source, s->name, &fit, &acc);
}

int cmd_allan(int argc, char **argv)
{
	struct allan_cli c;
	struct outputs out = { NULL, 0 };
	struct restab *sum = NULL;
	struct dl_err err = DL_ERR_INIT;
	struct provenance prov = { .command_line = cli_command_line(), .source_kind = "allan" };
	double total = 0, load = 0;
	size_t values = 0;

	int nin;

	parse_args(&cli, argc, argv, &nin);
	c = cli;
	for (int f = 0; f < nin; f++)
		cli_input(argv[f]);
	cli_output(c.output, c.force, OF_FILE);
	if (!c.no_summary)
		sum = gyroreport_summary_create();
	for (int f = 0; f < nin; f++) {
		struct gyro_series *s;
		int n;

		double t0 = dl_monotonic();

		gyroin_load(&c.in, argv[f], &s, &n);
		load += dl_monotonic() - t0;
		for (int g = 0; g < n; g++) {
			values += s[g].n;
			struct allan *a = NULL;

			if (s[g].n_missing)
				warn("%s: %s: %zu of %zu samples missing: analysed as gaps",
				     argv[f], s[g].name, s[g].n_missing, s[g].n);
			total += analyse_devs(&c, &s[g], &out, &a);
			if (sum)
				summarise(&c, &s[g], a, &out, sum);
			allan_destroy(a);
		}
		gyroseries_destroy(s, n);
	}
	if (sum)
		add_table(&out, sum);
	if (c.timing)
		fprintf(stderr,
			"ditherlab allan: analysis %.6f s (best of %d); "
			"loading the input %.6f s (%zu values)\n",
			total, c.repeat, load, values);
	/* the inputs are hashed only for outputs that record provenance */
	for (int f = 0; f < nin && (c.output || c.format == RESTAB_JSON); f++)
		if (prov_add_hashed(&prov, argv[f], 0, &err))
			die_err(&err);
	if (restab_print(stdout, c.format, out.t, out.n, &prov))
		die("writing the tables failed");
	if (c.output && restab_write_h5(c.output, c.force, out.t, out.n, &prov, &err))
		die_err(&err);
	for (int i = 0; i < out.n; i++)
		restab_destroy(out.t[i]);
	free(out.t);
	free(c.tau_list);
	return EXIT_OK;
}

/*
 * cmd-allan.c - `ditherlab allan`: Allan-family deviations of gyro rate
 * series with EDF, confidence intervals and the noise type per tau, the
 * five-term noise coefficients and a Table 6-style summary.
 */
#include "cli.h"
#include "commands.h"
#include "gyroin.h"
#include "../report/gyroreport.h"
#include "progline.h"
#include "../formats/provenance.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char cmd_allan_usage[] =
	"usage: ditherlab allan INPUT... [options]\n\n"
	"Allan statistics of gyro rate series (NIST SP 1065) from run files, text/CSV\n"
	"or .npy files: each deviation at each tau with its equivalent degrees of\n"
	"freedom (Greenhall-Riley), chi-square interval and the noise type identified\n"
	"there; then the IEEE 952/647 noise coefficients (quantization, ARW, bias\n"
	"instability, RRW, rate ramp) by slope reading and by a five-term fit, and\n"
	"a per-gyro summary (bias, bias instability, ARW, RRW, accuracy).  Rates\n"
	"are in deg/h; gaps are never filled.\n\n"
	"options:\n"
	"  --dev LIST       adev,oadev,mdev,tdev,hdev,ohdev,totdev (default oadev)\n"
	"  --taus T         octave (default), decade, all, or a list of taus in s\n"
	"  --format F       md (default), csv, json\n"
	"  --output FILE    also write the tables to an HDF5 result file\n"
	"  --force          overwrite --output\n"
	"  --confidence C   two-sided confidence of the intervals (default 1 sigma,\n"
	"                   erf(1/sqrt 2) = 0.682689492)\n"
	"  --window S       accuracy window of the summary, s (default 100)\n"
	"  --threads N      threads for the phase and the taus (default 2)\n"
	"  --no-ci          deviations only: no noise ID, EDF or intervals\n"
	"  --no-summary     no noise coefficients or summary tables\n"
	"  --timing         print the analysis time on stderr (--repeat N: best of N)\n"
	"                   and the time loading the input took\n"
	GYROIN_USAGE
	"\nexample:\n"
	"    ditherlab allan run.h5 --gyro 1 --dev adev,oadev,mdev --taus decade\n";

struct allan_cli {
	struct gyroin in;
	bool dev[ALLAN_NDEV];
	int taus_kind;           /* enum allan_taus, or -1 for a list */
	double *tau_list;
	int ntau;
	int format;
	const char *output;
	bool force, no_ci, no_summary, timing;
	double confidence, window;
	int threads, repeat;
};

static void parse_devs(struct allan_cli *c, char *arg)
{
	char *f[ALLAN_NDEV + 1];
	int n = cli_split(arg, ',', f, ALLAN_NDEV + 1);

	memset(c->dev, 0, sizeof c->dev);
	for (int i = 0; i < n; i++) {
		int d = allan_dev_parse(f[i]);
		if (d < 0)
			usage_error("allan", "--dev: unknown deviation '%s'", f[i]);
		c->dev[d] = true;
	}
}

static void parse_taus(struct allan_cli *c, char *arg)
{
	char *f[4096];
	int n;

	if (!strcmp(arg, "octave") || !strcmp(arg, "decade") || !strcmp(arg, "all")) {
		c->taus_kind = arg[0] == 'o' ? ALLAN_TAUS_OCTAVE
			       : arg[0] == 'd' ? ALLAN_TAUS_DECADE : ALLAN_TAUS_ALL;
		return;
	}
	n = cli_split(arg, ',', f, 4096);
	c->taus_kind = -1;
	c->tau_list = dl_realloc(c->tau_list, n * sizeof *c->tau_list);
	c->ntau = n;
	for (int i = 0; i < n; i++) {
		c->tau_list[i] = cli_double("allan", "--taus", f[i]);
		if (!(c->tau_list[i] > 0))
			usage_error("allan", "--taus: %s is not a positive tau", f[i]);
	}
}

static void parse_args(struct allan_cli *c, int argc, char **argv)
{
	static const struct option lo[] = {
		{ "dev", required_argument, NULL, 'd' },
		{ "taus", required_argument, NULL, 't' },
		{ "format", required_argument, NULL, 'f' },
		{ "output", required_argument, NULL, 'o' },
		{ "force", no_argument, NULL, 'F' },
		{ "confidence", required_argument, NULL, 'c' },
		{ "window", required_argument, NULL, 'w' },
		{ "threads", required_argument, NULL, 'j' },
		{ "no-ci", no_argument, NULL, 'N' },
		{ "no-summary", no_argument, NULL, 'Q' },
		{ "timing", no_argument, NULL, 'T' },
		{ "repeat", required_argument, NULL, 'r' },
		GYROIN_LONGOPTS,
		{ NULL, 0, NULL, 0 }
	};
	int opt;

	c->dev[ALLAN_OADEV] = true;
	c->threads = 2;
	c->repeat = 1;
	c->window = 100;
	while ((opt = getopt_long(argc, argv, "d:t:f:o:" GYROIN_SHORTOPTS, lo, NULL)) != -1) {
		if (gyroin_option(&c->in, "allan", opt, optarg))
			continue;
		switch (opt) {
		case 'd': parse_devs(c, optarg); break;
		case 't': parse_taus(c, optarg); break;
		case 'f':
			if ((c->format = restab_format_parse(optarg)) < 0)
				usage_error("allan", "--format must be md, csv or json");
			break;
		case 'o': c->output = optarg; break;
		case 'F': c->force = true; break;
		case 'c':
			c->confidence = cli_double("allan", "--confidence", optarg);
			if (!(c->confidence > 0 && c->confidence < 1))
				usage_error("allan", "--confidence must be between 0 and 1");
			break;
		case 'w': c->window = cli_double("allan", "--window", optarg); break;
		case 'j': c->threads = (int)cli_int("allan", "--threads", optarg); break;
		case 'N': c->no_ci = true; break;
		case 'Q': c->no_summary = true; break;
		case 'T': c->timing = true; break;
		case 'r': c->repeat = (int)cli_int("allan", "--repeat", optarg); break;
		default: usage_error("allan", "unknown option");
		}
	}
	if (optind >= argc)
		usage_error("allan", "no input file");
	if (c->threads < 1 || c->threads > 16)
		usage_error("allan", "--threads must be 1..16");
	if (c->repeat < 1)
		usage_error("allan", "--repeat must be >= 1");
}

/* averaging factors of the tau option for one series */
static size_t *make_m(const struct allan_cli *c, const struct allan *a,
		      const char *path, size_t *nm)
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
static void check_dropped(const struct allan_cli *c, const struct gyro_series *s,
			  enum allan_dev d, const size_t *m, size_t nm,
			  const struct allan_point *p, size_t np,
			  const struct allan_info *info)
{
	for (size_t i = 0, k = 0; i < nm && c->taus_kind < 0; i++) {
		if (k < np && p[k].m == m[i]) {
			k++;
			continue;
		}
		warn("%s: %s: %s at tau %g s: no term (the longest gap-free segment is "
		     "%zu samples, %g s): left out", s->source, s->name, allan_dev_name(d),
		     (double)m[i] * info->tau0, info->longest, (double)info->longest * info->tau0);
	}
	if (np == 0)
		die("%s: %s: %s: no tau the series supports (the longest gap-free segment "
		    "is %g s)", s->source, s->name, allan_dev_name(d),
		    (double)info->longest * info->tau0);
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
				add_table(out, gyroreport_allan_table(s->source, s->name, d, p,
								      np, &info, c->confidence));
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

static void summarise(const struct allan_cli *c, const struct gyro_series *s,
		      const struct allan *a, struct outputs *out, struct restab *sum)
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
	struct allan_cli c = { 0 };
	struct outputs out = { NULL, 0 };
	struct restab *sum = NULL;
	struct dl_err err = DL_ERR_INIT;
	struct provenance prov = { .command_line = cli_command_line(), .source_kind = "allan" };
	double total = 0, load = 0;
	size_t values = 0;

	parse_args(&c, argc, argv);
	for (int f = optind; f < argc; f++)
		cli_input(argv[f]);
	cli_output(c.output, c.force, OF_FILE);
	if (!c.no_summary)
		sum = gyroreport_summary_create();
	for (int f = optind; f < argc; f++) {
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
		fprintf(stderr, "ditherlab allan: analysis %.6f s (best of %d); "
			"loading the input %.6f s (%zu values)\n", total, c.repeat, load, values);
	/* the inputs are hashed only for outputs that record provenance */
	for (int f = optind; f < argc && (c.output || c.format == RESTAB_JSON); f++)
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

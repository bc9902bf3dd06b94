/*
 * cmd-peaks.c - `ditherlab peaks`: the coupled-vibration peak table of one
 * run, or the before/after comparison laid out as the paper's Table 9.
 */
#include "cli.h"
#include "commands.h"
#include "gyroin.h"
#include "specopts.h"
#include "../analyze/peaks.h"
#include "../report/report.h"
#include "../common/outfile.h"
#include "../formats/provenance.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

const char cmd_peaks_usage[] =
	"usage: ditherlab peaks BEFORE [AFTER] [-o FILE] [--format md|csv|json|html]\n\n"
	"For each measuring axis, the amplitude of the coupled dither component\n"
	"(the gyro whose sensitive axis it is: x -> 570, y -> 490, z -> 670 Hz for\n"
	"the paper's IMU, Table 8) and of the same-direction components, each\n"
	"found near its nominal frequency, with an estimate exact for a sinusoid\n"
	"(window kernel inversion; Grandke's formula for Hann).  With two inputs\n"
	"(run files or spectrum files) the table compares them as the paper's\n"
	"Table 9: before, after and reduction ratio (before - after) / before, and\n"
	"a summary (groups attenuated, attenuated by more than 50%, the largest).\n\n"
	"options:\n"
	"  -o, --output FILE   write the table here (default: standard output)\n"
	"  -f, --force         overwrite FILE\n"
	"  --format F          md (default), csv, json or html\n"
	"  --search HZ         half width of the search band (default 5)\n"
	"  --coupled SPEC      coupled frequency per axis, e.g. x=570,y=490,z=670\n"
	"                      (default: from the channel table's gyros)\n"
	"spectrum options, for run-file inputs:\n"
	SPECOPTS_USAGE
	"\nexamples:\n"
	"    ditherlab peaks before.h5 after.h5 -o table9.md\n"
	"    ditherlab peaks run.h5 --format csv\n";

enum { O_FORMAT = 2000, O_SEARCH, O_COUPLED };

/* Inputs given the wrong way round, or of different tests, are compared
 * as given but warned about: a label that names the other side, or two
 * run files with different test numbers. */
static void check_sides(char *const *path, const struct specfile *s, int n)
{
	struct rf_run_info ri[2];

	for (int i = 0; i < n; i++) {
		if (n == 2 && rpt_label_contradicts(s[i].run_label, i ? RPT_AFTER : RPT_BEFORE))
			warn("%s: given as the %s input, but its label is '%s'", path[i],
			     i ? "after" : "before", s[i].run_label);
		gyroin_run_info(path[i], &ri[i]);
	}
	if (n == 2 && ri[0].test_number[0] && ri[1].test_number[0] &&
	    strcmp(ri[0].test_number, ri[1].test_number))
		warn("%s is test %s but %s is test %s: compared as given", path[0],
		     ri[0].test_number, path[1], ri[1].test_number);
}

static void write_table(const struct pk_table *t, enum pk_format fmt,
			const char *out, bool force, const struct provenance *prov)
{
	struct outfile of;
	struct dl_err err = DL_ERR_INIT;
	FILE *f;

	if (!out) {
		if (pk_table_write(stdout, t, fmt, prov) || fflush(stdout))
			die("cannot write the table to standard output");
		return;
	}
	if (!(f = outfile_open_stream(&of, out, force, &err)) ||
	    outfile_close_stream(&of, f, pk_table_write(f, t, fmt, prov), &err))
		die_err(&err);
}

int cmd_peaks(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "output", required_argument, NULL, 'o' },
		{ "force", no_argument, NULL, 'f' },
		{ "format", required_argument, NULL, O_FORMAT },
		{ "search", required_argument, NULL, O_SEARCH },
		{ "coupled", required_argument, NULL, O_COUPLED },
		SPECOPTS_LONGOPTS,
		{ NULL, 0, NULL, 0 }
	};
	const char *out = NULL;
	bool force = false;
	enum pk_format fmt = PK_FMT_MD;
	struct pk_options po;
	struct specopts so;
	struct specfile s[2];
	struct pk_table t;
	struct dl_err err = DL_ERR_INIT;
	struct provenance prov = { .command_line = cli_command_line(), .source_kind = "peaks" };
	int c, n;

	specopts_init(&so);
	pk_options_defaults(&po);
	while ((c = getopt_long(argc, argv, "o:f", longopts, NULL)) != -1) {
		if (specopts_handle(&so, "peaks", c, optarg))
			continue;
		switch (c) {
		case 'o': out = optarg; break;
		case 'f': force = true; break;
		case O_FORMAT:
			if (pk_format_parse(optarg, &fmt, &err))
				usage_error("peaks", "--format: %s", err.msg);
			break;
		case O_SEARCH:
			po.search_Hz = cli_double("peaks", "--search", optarg);
			if (!(po.search_Hz > 0))
				usage_error("peaks", "--search must be positive");
			break;
		case O_COUPLED:
			if (pk_parse_coupled(&po, optarg, &err))
				usage_error("peaks", "--coupled: %s", err.msg);
			break;
		default: usage_error("peaks", "unknown option");
		}
	}
	n = argc - optind;
	if (n < 1 || n > 2)
		usage_error("peaks", "expected one or two run or spectrum files");
	for (int i = 0; i < n; i++)
		cli_input(argv[optind + i]);
	cli_output(out, force, OF_STREAM);
	for (int i = 0; i < n; i++) {
		specopts_load(&so, "peaks", argv[optind + i], &s[i]);
		if (pk_check_spectrum(&s[i], argv[optind + i], &err))
			die("%s", err.msg);
		/* hashed up to 256 MiB: a spectrum file, not a gigabyte run */
		if (prov_add_hashed(&prov, argv[optind + i], 256u << 20, &err))
			die_err(&err);
	}
	check_sides(argv + optind, s, n);
	if (pk_table_build(&s[0], n == 2 ? &s[1] : NULL, &po, &t, &err))
		die("%s", err.msg);
	dl_strlcpy(t.before_file, argv[optind], sizeof(t.before_file));
	if (n == 2)
		dl_strlcpy(t.after_file, argv[optind + 1], sizeof(t.after_file));
	write_table(&t, fmt, out, force, &prov);
	pk_table_release(&t);
	for (int i = 0; i < n; i++)
		spf_release(&s[i]);
	return EXIT_OK;
}

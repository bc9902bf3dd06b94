/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-peaks.c - `ditherlab peaks`: the coupled-vibration peak table of one
 * run, or the before/after comparison laid out as the paper's Table 9.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "gyroin.h"
#include "specopts.h"
#include "../analyze/peaks.h"
#include "../report/report.h"
#include "../common/outfile.h"
#include "../formats/provenance.h"

#include <stdio.h>
#include <string.h>

static struct peaks_cli {
	const char *out;
	bool force;
	int format; /* enum pk_format */
	struct pk_options po;
	struct specopts so;
} cli;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	CLI_OUTPUT_OPTIONS(&cli.out, &cli.force, &cli.so.quiet,
			   "write the table here (default: standard output)"),
	PO_ENUM_OPT(0, "format", &cli.format, "F", "md|csv|json|html",
		    "md (default), csv, json or html"),
	PEAKOPTS_OPTIONS(cli.po),
	PO_HEAD("spectrum options, for run-file inputs:"),
	SPECOPTS_OPTIONS(cli.so),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_peaks_help = {
	"usage: ditherlab peaks BEFORE [AFTER] [-o FILE] [--format md|csv|json|html]\n",
	"For each measuring axis, the amplitude of the coupled dither component\n"
	"(the gyro whose sensitive axis it is: x -> 570, y -> 490, z -> 670 Hz for\n"
	"the paper's IMU, Table 8) and of the same-direction components, each\n"
	"found near its nominal frequency, with an estimate exact for a sinusoid\n"
	"(window kernel inversion; Grandke's formula for Hann).  With two inputs\n"
	"(run files or spectrum files) the table compares them as the paper's\n"
	"Table 9: before, after and reduction ratio (before - after) / before, and\n"
	"a summary (groups attenuated, attenuated by more than 50%, the largest).\n",
	options,
	"examples:\n"
	"    ditherlab peaks before.h5 after.h5 -o table9.md\n"
	"    ditherlab peaks run.h5 --format csv\n",
	NULL, /* no sub-commands */
};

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

static void write_table(const struct pk_table *t, enum pk_format fmt, const char *out, bool force,
			const struct provenance *prov)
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
	struct specopts *so = &cli.so;
	struct pk_options *po = &cli.po;
	const char *out;
	bool force;
	struct specfile s[2];
	struct pk_table t;
	struct dl_err err = DL_ERR_INIT;
	struct provenance prov = { .command_line = cli_command_line(), .source_kind = "peaks" };
	int n;

	specopts_init(so);
	pk_options_defaults(po);
	n = po_parse("peaks", options, argc, argv);
	out = cli.out;
	force = cli.force;
	if (n < 1 || n > 2)
		usage_error("peaks", "expected one or two run or spectrum files");
	for (int i = 0; i < n; i++)
		cli_input(argv[i]);
	cli_output(out, force, OF_STREAM);
	for (int i = 0; i < n; i++) {
		specopts_load(so, "peaks", argv[i], &s[i]);
		if (pk_check_spectrum(&s[i], argv[i], &err))
			die("%s", err.msg);
		/* hashed up to 256 MiB: a spectrum file, not a gigabyte run */
		if (prov_add_hashed(&prov, argv[i], 256u << 20, &err))
			die_err(&err);
	}
	check_sides(argv, s, n);
	if (pk_table_build(&s[0], n == 2 ? &s[1] : NULL, po, &t, &err))
		die("%s", err.msg);
	dl_strlcpy(t.before_file, argv[0], sizeof(t.before_file));
	if (n == 2)
		dl_strlcpy(t.after_file, argv[1], sizeof(t.after_file));
	write_table(&t, (enum pk_format)cli.format, out, force, &prov);
	pk_table_release(&t);
	for (int i = 0; i < n; i++)
		spf_release(&s[i]);
	return EXIT_OK;
}

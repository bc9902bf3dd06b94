/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-ods.c - `ditherlab ods`: the operating deflection shapes of a run,
 * per gyro dither frequency the complex response of every accelerometer
 * channel (amplitude, phase relative to a reference channel, coherence),
 * as a table on standard output and optionally an ODS file (-o).
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "progline.h"
#include "specopts.h"
#include "../analyze/ods.h"
#include "../formats/provenance.h"
#include "../report/odstab.h"

#include <complex.h>
#include <stdio.h>
#include <string.h>

static struct ods_cli {
	const char *out, *reference;
	bool force;
	int format; /* enum ods_format */
	double search_Hz;
	int n_gyros, gyros[ODS_MAX_GYROS];
	struct specopts so;
} cli;

/* --gyro g1,g3 (checked against the run by ods_compute) */
static void parse_gyros(const char *cmd, const char *opt, const char *arg, void *value)
{
	char buf[256], *f[ODS_MAX_GYROS];
	int n;

	dl_strlcpy(buf, arg, sizeof(buf));
	n = cli_split(buf, ',', f, ODS_MAX_GYROS);
	cli.n_gyros = 0;
	for (int i = 0; i < n; i++)
		cli.gyros[cli.n_gyros++] = cli_gyro(cmd, opt, f[i], -1, false);
}

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	CLI_OUTPUT_OPTIONS(&cli.out, &cli.force, &cli.so.quiet,
			   "also write the shapes to an ODS file (HDF5, formats/ods-file.md)"),
	PO_ENUM_OPT(0, "format", &cli.format, "F", "md|csv|json",
		    "table on standard output: md (default), csv or json"),
	PO_STRING_OPT(0, "reference", &cli.reference, "CH",
		      "phase reference channel, e.g. 3x (default: per gyro the\n"
		      "channel with the largest response)"),
	PO_CALL_OPT(0, "gyro", &cli, "LIST", parse_gyros,
		    "only these gyros: g1,g3 (default all of the run's)"),
	PO_POSITIVE(0, "search", &cli.search_Hz, "HZ",
		    "half width of the band searched around each nominal\n"
		    "dither frequency (default 5)"),
	PO_HEAD("spectrum options (as `spectrum`):"),
	SPECOPTS_OPTIONS(cli.so),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_ods_help = {
	"usage: ditherlab ods RUN.h5 [-o ODS.h5] [--format md|csv|json] [options]\n"
	"       ditherlab ods ODS.h5 [--format md|csv|json]\n",
	"Operating deflection shapes: for each gyro of the run's channel table, the\n"
	"frequency it actually dithers at (found within --search of the nominal one)\n"
	"and there the complex response of every accelerometer channel: amplitude\n"
	"(m/s^2 peak, the estimator of `peaks`), phase in degrees relative to the\n"
	"reference channel from the cross-spectrum with it, and the coherence.  The\n"
	"measured acceleration is Re(A e^{i 2 pi f t}) with A = amplitude e^{i phase}.\n"
	"Segments that touch a gap are skipped and counted.  Given an ODS file, prints\n"
	"its shapes.\n",
	options,
	"examples:\n"
	"    ditherlab ods run.h5 -o run-ods.h5\n"
	"    ditherlab ods run.h5 --reference 1x --window flattop --format json\n",
	NULL, /* no sub-commands */
};

/* Whether a spectrum option differs from its default: it would be
 * ignored on an ODS file, which is said rather than done silently. */
static bool analysis_options_given(void)
{
	struct specopts d;

	specopts_init(&d);
	d.run.cfg.fmax_Hz = 0;
	return memcmp(&d.run.cfg, &cli.so.run.cfg, sizeof(d.run.cfg)) ||
	       d.run.from_s != cli.so.run.from_s || d.run.to_s != cli.so.run.to_s ||
	       cli.search_Hz != 5.0;
}

/* --select is resolved against the run's own channel table. */
static void select_channels(const char *path, struct specrun_opts *o)
{
	struct dl_err err = DL_ERR_INIT;
	struct rf_reader *r = rf_open(path, 0, &err);

	if (!r)
		die("%s", err.msg);
	specopts_select("ods", cli.so.select, rf_chantab(r), o);
	rf_close_reader(r);
}

/* What a reader of the table should not miss: skipped segments, dead
 * channels, a channel the reference does not explain. */
static void warn_quality(const struct ods_set *s)
{
	for (int g = 0; g < s->ngyro; g++) {
		const struct ods_gyro *og = &s->gyro[g];
		char list[256] = "";
		int dead = 0;
		if (og->segments_skipped)
			warn("%s: gyro %s: %lld segments skipped because they touch a gap",
			     s->run_path, og->name, (long long)og->segments_skipped);
		for (int i = 0; i < og->nline; i++)
			if (cabs(og->line[i].resp) == 0 && dead++ < 8)
				snprintf(list + strlen(list), sizeof(list) - strlen(list), "%s%s",
					 dead > 1 ? ", " : "", og->line[i].channel);
		if (dead)
			warn("%s: gyro %s: %d channel%s with no response at %.3f Hz (dead?): %s%s",
			     s->run_path, og->name, dead, dead > 1 ? "s" : "", og->f_Hz, list,
			     dead > 8 ? ", ..." : "");
	}
}

static void write_table(const struct ods_set *s, const struct provenance *prov)
{
	if (ods_table_write(stdout, s, (enum ods_format)cli.format, prov) || fflush(stdout))
		die("cannot write the table to standard output");
}

int cmd_ods(int argc, char **argv)
{
	struct ods_options o;
	struct ods_set s;
	struct dl_err err = DL_ERR_INIT;
	struct provenance prov = { .command_line = cli_command_line(), .source_kind = "ods" };
	const char *wis;
	int n;

	specopts_init(&cli.so);
	cli.so.run.cfg.fmax_Hz = 0; /* every dither frequency below Nyquist */
	cli.search_Hz = 5.0;
	n = po_parse("ods", options, argc, argv);
	if (n != 1)
		usage_error("ods", "expected one run file");
	cli_input(argv[0]);
	cli_output(cli.out, cli.force, OF_FILE);
	if (ods_file_probe(argv[0])) {
		if (cli.out)
			usage_error("ods", "%s is an ODS file already: -o is for a run's", argv[0]);
		if (cli.reference || cli.n_gyros || cli.so.select || analysis_options_given())
			usage_error("ods",
				    "%s is an ODS file: its shapes were taken with its own "
				    "options (--reference, --gyro, --select and the spectrum "
				    "options are for a run)",
				    argv[0]);
		/* an ODS file shows as it was computed (the options are its own) */
		if (ods_file_read(argv[0], &s, &err))
			die("%s", err.msg);
		prov_add_source(&prov, argv[0], "");
		write_table(&s, &prov);
		ods_set_release(&s);
		return EXIT_OK;
	}
	ods_options_defaults(&o);
	o.run = cli.so.run;
	o.search_Hz = cli.search_Hz;
	o.n_gyros = cli.n_gyros;
	memcpy(o.gyros, cli.gyros, sizeof(o.gyros));
	if (cli.reference)
		dl_strlcpy(o.reference, cli.reference, sizeof(o.reference));
	if (cli.so.select)
		select_channels(argv[0], &o.run);
	wis = cli.so.no_wisdom ? NULL : spec_default_wisdom_path();
	o.run.cfg.wisdom_path = wis && *wis ? wis : NULL;
	o.run.cfg.measure = o.run.cfg.wisdom_path != NULL;
	if (ods_compute(argv[0], &o, &s, cli_progress(cli.so.quiet), &err))
		die("%s", err.msg);
	warn_quality(&s);
	prov_add_source(&prov, s.run_path, s.run_sha256);
	if (cli.out && ods_file_write(cli.out, &s, cli.force, prov.command_line, &err)) {
		ods_set_release(&s);
		die_err(&err);
	}
	write_table(&s, &prov);
	if (!cli.so.quiet)
		fprintf(stderr, "%s: %d gyros x %d channels, %s window, %g Hz resolution%s%s\n",
			argv[0], s.ngyro, s.ngyro ? s.gyro[0].nline : 0, s.window, s.resolution_Hz,
			cli.out ? " -> " : "", cli.out ? cli.out : "");
	ods_set_release(&s);
	return EXIT_OK;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-spectrum.c - `ditherlab spectrum`: Welch autospectra of a run file
 * into a spectrum result file, with CSV and UFF 58 exports.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "specopts.h"

#include <stdio.h>
#include <string.h>

static struct spectrum_cli {
	const char *out, *csv, *uff;
	int csv_q, uff_q, uff_fmt;
	bool force, asd;
	struct specopts so;
} cli;

static const char *const csv_quantity[] = { "peak", "rms", "psd", "asd" };

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	CLI_OUTPUT_OPTIONS(&cli.out, &cli.force, &cli.so.quiet,
			   "spectrum file to write (HDF5, formats/spectrum-file.md)"),
	PO_FLAG_OPT(0, "asd", &cli.asd, "also store the amplitude spectral density"),
	PO_STRING_OPT(0, "csv", &cli.csv, "FILE",
		      "CSV export: frequency, then one column per channel"),
	PO_ENUM_OPT(0, "csv-quantity", &cli.csv_q, "Q", "peak|rms|psd|asd",
		    "peak (default), rms, psd or asd"),
	PO_STRING_OPT(0, "uff", &cli.uff, "FILE",
		      "UFF export: datasets 151, 164 and one 58 per channel"),
	PO_ENUM_OPT(0, "uff-format", &cli.uff_fmt, "F", "ascii|binary",
		    "ascii (default) or binary (58b)"),
	PO_ENUM_OPT(0, "uff-quantity", &cli.uff_q, "Q", "peak|rms|psd",
		    "peak (default, function type 12), rms or psd (type 9)"),
	SPECOPTS_OPTIONS(cli.so),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_spectrum_help = {
	"usage: ditherlab spectrum RUN.h5 -o SPEC.h5 [options]\n",
	"Welch-averaged autospectra of the accelerometer channels of a run: line\n"
	"spacing exactly as asked, one-sided scaling, per channel the peak and RMS\n"
	"amplitude spectra and the PSD (m/s^2, (m/s^2)^2/Hz), with window, ENBW,\n"
	"overlap, averages and the span used.  Segments that touch a gap are\n"
	"skipped and counted.  Streams the run (memory does not grow with its\n"
	"length) and works on channels in parallel.\n",
	options,
	"example:\n"
	"    ditherlab spectrum run.h5 -o run-spec.h5 --window flattop --csv run-spec.csv\n",
	NULL, /* no sub-commands */
};

int cmd_spectrum(int argc, char **argv)
{
	struct specopts *so = &cli.so;
	const char *out, *csv, *uff, *csv_q, *uff_q;
	struct specfile s;
	struct dl_err err = DL_ERR_INIT;
	bool force;
	int n;

	specopts_init(so);
	n = po_parse("spectrum", options, argc, argv);
	out = cli.out, csv = cli.csv, uff = cli.uff, force = cli.force;
	csv_q = csv_quantity[cli.csv_q];
	uff_q = csv_quantity[cli.uff_q];
	so->run.with_asd = cli.asd || cli.csv_q == 3;
	if (n != 1)
		usage_error("spectrum", "expected one run file");
	if (!out && !csv && !uff)
		usage_error("spectrum", "give -o SPEC.h5 (and/or --csv / --uff)");
	cli_input(argv[0]);
	cli_output(out, force, OF_FILE);
	cli_output(csv, force, OF_STREAM);
	cli_output(uff, force, OF_STREAM);
	if (spf_probe(argv[0]))
		die("%s: is a spectrum file; give a run file", argv[0]);
	specopts_load(so, "spectrum", argv[0], &s);
	if (s.resolution_Hz != so->run.cfg.resolution_Hz && !so->quiet)
		fprintf(stderr, "%s: resolution %g Hz taken as %.17g Hz (%g S/s / %lld samples)\n",
			argv[0], so->run.cfg.resolution_Hz, s.resolution_Hz, s.sample_rate_Hz,
			(long long)s.segment_length);
	for (int i = 0; i < s.n_channels; i++)
		if (s.ch[i].n_averages == 0)
			warn("%s: channel %s: every segment touches a gap (spectrum is zero)",
			     argv[0], s.ch[i].name);
		else if (s.ch[i].n_skipped)
			warn("%s: channel %s: %lld segments skipped because they touch a gap",
			     argv[0], s.ch[i].name, (long long)s.ch[i].n_skipped);
	if ((out && spf_write(out, &s, force, &err)) ||
	    (csv && spf_write_csv(csv, &s, csv_q, force, &err)) ||
	    (uff && spf_write_uff(uff, &s, uff_q, cli.uff_fmt == 1, force, &err))) {
		spf_release(&s);
		die_err(&err);
	}
	if (!so->quiet)
		fprintf(stderr, "%s: %d channels, %zu lines of %g Hz, %s window, %lld averages\n",
			out   ? out
			: csv ? csv
			      : uff,
			s.n_channels, s.n_lines, s.resolution_Hz, s.window,
			(long long)(s.n_channels ? s.ch[0].n_averages : 0));
	spf_release(&s);
	return EXIT_OK;
}

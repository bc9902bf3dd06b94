/*
 * cmd-spectrum.c - `ditherlab spectrum`: Welch autospectra of a run file
 * into a spectrum result file, with CSV and UFF 58 exports.
 */
#include "cli.h"
#include "commands.h"
#include "specopts.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

const char cmd_spectrum_usage[] =
	"usage: ditherlab spectrum RUN.h5 -o SPEC.h5 [options]\n\n"
	"Welch-averaged autospectra of the accelerometer channels of a run: line\n"
	"spacing exactly as asked, one-sided scaling, per channel the peak and RMS\n"
	"amplitude spectra and the PSD (m/s^2, (m/s^2)^2/Hz), with window, ENBW,\n"
	"overlap, averages and the span used.  Segments that touch a gap are\n"
	"skipped and counted.  Streams the run (memory does not grow with its\n"
	"length) and works on channels in parallel.\n\n"
	"options:\n"
	"  -o, --output FILE   spectrum file to write (HDF5, formats/spectrum-file.md)\n"
	"  -f, --force         overwrite existing outputs\n"
	"  --asd               also store the amplitude spectral density\n"
	"  --csv FILE          CSV export: frequency, then one column per channel\n"
	"  --csv-quantity Q    peak (default), rms, psd or asd\n"
	"  --uff FILE          UFF export: datasets 151, 164 and one 58 per channel\n"
	"  --uff-format F      ascii (default) or binary (58b)\n"
	"  --uff-quantity Q    peak (default, function type 12), rms or psd (type 9)\n"
	SPECOPTS_USAGE
	"\nexample:\n"
	"    ditherlab spectrum run.h5 -o run-spec.h5 --window flattop --csv run-spec.csv\n";

enum { O_ASD = 2000, O_CSV, O_CSV_Q, O_UFF, O_UFF_FMT, O_UFF_Q };

int cmd_spectrum(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "output", required_argument, NULL, 'o' },
		{ "force", no_argument, NULL, 'f' },
		{ "asd", no_argument, NULL, O_ASD },
		{ "csv", required_argument, NULL, O_CSV },
		{ "csv-quantity", required_argument, NULL, O_CSV_Q },
		{ "uff", required_argument, NULL, O_UFF },
		{ "uff-format", required_argument, NULL, O_UFF_FMT },
		{ "uff-quantity", required_argument, NULL, O_UFF_Q },
		SPECOPTS_LONGOPTS,
		{ NULL, 0, NULL, 0 }
	};
	const char *out = NULL, *csv = NULL, *csv_q = "peak", *uff = NULL;
	const char *uff_q = "peak";
	bool force = false, binary = false;
	struct specopts so;
	struct specfile s;
	struct dl_err err = DL_ERR_INIT;
	int c;

	specopts_init(&so);
	while ((c = getopt_long(argc, argv, "o:f", longopts, NULL)) != -1) {
		if (specopts_handle(&so, "spectrum", c, optarg))
			continue;
		switch (c) {
		case 'o': out = optarg; break;
		case 'f': force = true; break;
		case O_ASD: so.run.with_asd = true; break;
		case O_CSV: csv = optarg; break;
		case O_CSV_Q: csv_q = optarg; break;
		case O_UFF: uff = optarg; break;
		case O_UFF_Q: uff_q = optarg; break;
		case O_UFF_FMT:
			if (strcmp(optarg, "ascii") && strcmp(optarg, "binary"))
				usage_error("spectrum", "--uff-format must be ascii or binary");
			binary = !strcmp(optarg, "binary");
			break;
		default: usage_error("spectrum", "unknown option");
		}
	}
	if (optind + 1 != argc)
		usage_error("spectrum", "expected one run file");
	if (!out && !csv && !uff)
		usage_error("spectrum", "give -o SPEC.h5 (and/or --csv / --uff)");
	if (strcmp(csv_q, "peak") && strcmp(csv_q, "rms") && strcmp(csv_q, "psd") &&
	    strcmp(csv_q, "asd"))
		usage_error("spectrum", "--csv-quantity must be peak, rms, psd or asd");
	if (!strcmp(csv_q, "asd"))
		so.run.with_asd = true;
	if (strcmp(uff_q, "peak") && strcmp(uff_q, "rms") && strcmp(uff_q, "psd"))
		usage_error("spectrum", "--uff-quantity must be peak, rms or psd");
	cli_input(argv[optind]);
	cli_output(out, force, OF_FILE);
	cli_output(csv, force, OF_STREAM);
	cli_output(uff, force, OF_STREAM);
	if (spf_probe(argv[optind]))
		die("%s: is a spectrum file; give a run file", argv[optind]);
	specopts_load(&so, "spectrum", argv[optind], &s);
	if (s.resolution_Hz != so.run.cfg.resolution_Hz && !so.quiet)
		fprintf(stderr, "%s: resolution %g Hz taken as %.17g Hz (%g S/s / %lld samples)\n",
			argv[optind], so.run.cfg.resolution_Hz, s.resolution_Hz, s.sample_rate_Hz,
			(long long)s.segment_length);
	for (int i = 0; i < s.n_channels; i++)
		if (s.ch[i].n_averages == 0)
			warn("%s: channel %s: every segment touches a gap (spectrum is zero)",
			     argv[optind], s.ch[i].name);
		else if (s.ch[i].n_skipped)
			warn("%s: channel %s: %lld segments skipped because they touch a gap",
			     argv[optind], s.ch[i].name, (long long)s.ch[i].n_skipped);
	if ((out && spf_write(out, &s, force, &err)) ||
	    (csv && spf_write_csv(csv, &s, csv_q, force, &err)) ||
	    (uff && spf_write_uff(uff, &s, uff_q, binary, force, &err))) {
		spf_release(&s);
		die_err(&err);
	}
	if (!so.quiet)
		fprintf(stderr, "%s: %d channels, %zu lines of %g Hz, %s window, %lld averages\n",
			out ? out : csv ? csv : uff, s.n_channels, s.n_lines,
			s.resolution_Hz, s.window,
			(long long)(s.n_channels ? s.ch[0].n_averages : 0));
	spf_release(&s);
	return EXIT_OK;
}

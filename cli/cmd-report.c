/*
 * cmd-report.c - `ditherlab report`: the before/after comparison report
 * of two IMU builds as one self-contained HTML page (report/report.h
 * gathers and renders; this file only parses options).
 */
#include "cli.h"
#include "progline.h"
#include "commands.h"
#include "specopts.h"
#include "../report/report.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char cmd_report_usage[] =
	"usage: ditherlab report --before RUN... --after RUN... -o REPORT.html [options]\n\n"
	"The before/after comparison report a lab hands on, as one HTML file (inline\n"
	"CSS and SVG charts; no scripts, no network; prints on A4): run metadata, a\n"
	"summary verdict, data quality per run, the coupled-vibration peak table\n"
	"(Table 9) and spectra overlays per measuring axis for each pair of\n"
	"vibration runs, gyro accuracy per test (Table 10, Figure 12), Allan\n"
	"deviation curves and noise coefficients (Table 6 style) for each pair of\n"
	"gyro runs, the model's Table 4 and coupled FRFs with the accelerations it\n"
	"predicts beside the measured ones (with --before-imu/--after-imu), and the\n"
	"provenance of every input (SHA-256, its own recorded origin).\n\n"
	"A run shows dither spectra when its accelerometer rate reaches the dither\n"
	"frequencies, and gyro statistics when it holds two accuracy windows of RLG\n"
	"data; before and after runs pair by test number (in the order given when a\n"
	"run has none), gyros by sensitive axis.\n"
	"A run may show both.  The numbers equal those of `ditherlab peaks`,\n"
	"`accuracy` and `allan` with the same settings.\n\n"
	"options:\n"
	"  --before RUN...      run files of the build before the change\n"
	"  --after RUN...       run files of the build after it\n"
	"  --before-imu FILE    IMU description of the before build (model sections)\n"
	"  --after-imu FILE     IMU description of the after build\n"
	"  -o, --output FILE    the HTML report to write\n"
	"  -f, --force          overwrite FILE\n"
	"  --title TEXT         report title (default: from the IMU serial)\n"
	"  --search HZ          Table 9 search half width (default 5)\n"
	"  --coupled SPEC       coupled frequency per axis, e.g. x=570,y=490,z=670\n"
	"  --accuracy-window S  accuracy window, s (default 100)\n"
	"  --threshold T        Table 10 trend threshold, deg/h (default 1e-4)\n"
	"  --no-gyro            leave the gyro statistics out (Table 10, Allan)\n"
	"  --confidence C       two-sided confidence of the intervals (default 1 sigma,\n"
	"                       erf(1/sqrt 2) = 0.682689492)\n"
	"spectrum options (as for `ditherlab peaks`):\n"
	SPECOPTS_USAGE
	"\nexample:\n"
	"    ditherlab report --before before.h5 gyro-b1.h5 --after after.h5 gyro-a1.h5 \\\n"
	"        --before-imu before.imu --after-imu after.imu --window flattop -o report.html\n";

enum { O_BEFORE = 3000, O_AFTER, O_BIMU, O_AIMU, O_TITLE, O_SEARCH, O_COUPLED,
       O_AWIN, O_THRESHOLD, O_CONF, O_NO_GYRO };

struct report_cli {
	struct specopts so;
	struct rpt_options ro;
	const char *out;
	bool force;
	const char **runs[2];
	int nruns[2];
};

static void add_run(struct report_cli *c, int side, const char *path)
{
	if (side < 0)
		usage_error("report", "'%s': say whether it is a --before or an --after run", path);
	c->runs[side] = dl_realloc(c->runs[side], (c->nruns[side] + 1) * sizeof(char *));
	c->runs[side][c->nruns[side]++] = path;
}

static double positive(const char *opt, const char *arg)
{
	double v = cli_double("report", opt, arg);

	if (!(v > 0))
		usage_error("report", "%s must be positive", opt);
	return v;
}

static void parse_args(struct report_cli *c, int argc, char **argv)
{
	static const struct option lo[] = {
		{ "before", no_argument, NULL, O_BEFORE },
		{ "after", no_argument, NULL, O_AFTER },
		{ "before-imu", required_argument, NULL, O_BIMU },
		{ "after-imu", required_argument, NULL, O_AIMU },
		{ "output", required_argument, NULL, 'o' },
		{ "force", no_argument, NULL, 'f' },
		{ "title", required_argument, NULL, O_TITLE },
		{ "search", required_argument, NULL, O_SEARCH },
		{ "coupled", required_argument, NULL, O_COUPLED },
		{ "accuracy-window", required_argument, NULL, O_AWIN },
		{ "threshold", required_argument, NULL, O_THRESHOLD },
		{ "confidence", required_argument, NULL, O_CONF },
		{ "no-gyro", no_argument, NULL, O_NO_GYRO },
		SPECOPTS_LONGOPTS,
		{ NULL, 0, NULL, 0 }
	};
	struct dl_err err = DL_ERR_INIT;
	int opt, side = -1;

	/* leading '-': run files come back in order as option 1 */
	while ((opt = getopt_long(argc, argv, "-o:f", lo, NULL)) != -1) {
		if (specopts_handle(&c->so, "report", opt, optarg))
			continue;
		switch (opt) {
		case 1: add_run(c, side, optarg); break;
		case O_BEFORE: side = RPT_BEFORE; break;
		case O_AFTER: side = RPT_AFTER; break;
		case O_BIMU: c->ro.imu[0] = optarg; break;
		case O_AIMU: c->ro.imu[1] = optarg; break;
		case 'o': c->out = optarg; break;
		case 'f': c->force = true; break;
		case O_TITLE: c->ro.title = optarg; break;
		case O_NO_GYRO: c->ro.no_gyro = true; break;
		case O_SEARCH: c->ro.peaks.search_Hz = positive("--search", optarg); break;
		case O_COUPLED:
			if (pk_parse_coupled(&c->ro.peaks, optarg, &err))
				usage_error("report", "--coupled: %s", err.msg);
			break;
		case O_AWIN: c->ro.accuracy_window_s = positive("--accuracy-window", optarg); break;
		case O_THRESHOLD:
			c->ro.threshold = cli_double("report", "--threshold", optarg);
			if (!(c->ro.threshold >= 0))
				usage_error("report", "--threshold must be >= 0");
			break;
		case O_CONF:
			c->ro.confidence = cli_double("report", "--confidence", optarg);
			if (!(c->ro.confidence > 0 && c->ro.confidence < 1))
				usage_error("report", "--confidence must be between 0 and 1");
			break;
		default: usage_error("report", "unknown option");
		}
	}
	if (!c->nruns[0] || !c->nruns[1])
		usage_error("report", "give at least one --before run and one --after run");
	if (!c->out)
		usage_error("report", "give the report file with -o REPORT.html");
	if (!c->ro.imu[0] != !c->ro.imu[1])
		usage_error("report", "give both --before-imu and --after-imu, or neither");
	if (c->so.channels)
		usage_error("report", "--channels is not supported: the report covers every channel");
}

int cmd_report(int argc, char **argv)
{
	struct report_cli c;
	struct report r;
	struct dl_err err = DL_ERR_INIT;
	const char *wis;

	memset(&c, 0, sizeof c);
	specopts_init(&c.so);
	rpt_options_defaults(&c.ro);
	parse_args(&c, argc, argv);
	for (int s = 0; s < 2; s++) {
		for (int i = 0; i < c.nruns[s]; i++)
			cli_input(c.runs[s][i]);
		cli_input(c.ro.imu[s]);
	}
	cli_output(c.out, c.force, OF_STREAM);   /* before the work, not after */
	wis = c.so.no_wisdom ? NULL : spec_default_wisdom_path();
	c.ro.spec = c.so.run;
	c.ro.spec.cfg.wisdom_path = wis && *wis ? wis : NULL;
	c.ro.spec.cfg.measure = c.ro.spec.cfg.wisdom_path != NULL;
	c.ro.progress = cli_progress(c.so.quiet);
	c.ro.command_line = cli_command_line();
	if (report_gather(&r, &c.ro, c.runs[0], c.nruns[0], c.runs[1], c.nruns[1], &err) ||
	    report_write_html(&r, c.out, c.force, &err)) {
		report_release(&r);
		die_err(&err);
	}
	if (*r.pair_warning)
		warn("%s", r.pair_warning);
	for (int i = 0; i < r.n_runs; i++) {
		const struct rpt_run *u = &r.run[i];
		long long skipped = 0;
		int nch = 0;
		char w[1400];

		if (rpt_label_warning(w, sizeof w, u->path, u->meta.run.label, u->side))
			warn("%s", w);
		if (!u->vib && !u->gyro)
			warn("%s: shows neither dither spectra (%s) nor gyro statistics (%s)",
			     u->path, u->vib_note, u->gyro_note);
		for (int ch = 0; u->vib && ch < u->spec.n_channels; ch++) {
			skipped += u->spec.ch[ch].n_skipped;
			nch += u->spec.ch[ch].n_skipped > 0;
		}
		if (skipped)
			warn("%s: %lld spectrum segments of %d channels skipped because they touch a gap",
			     u->path, skipped, nch);
	}
	if (!c.so.quiet)
		fprintf(stderr, "%s: %d runs, %d vibration pair%s, %d gyro pair%s%s\n", c.out, r.n_runs,
			r.n_vib, r.n_vib == 1 ? "" : "s", r.n_t10_pairs, r.n_t10_pairs == 1 ? "" : "s",
			r.model ? ", model" : "");
	report_release(&r);
	free(c.runs[0]);
	free(c.runs[1]);
	return EXIT_OK;
}

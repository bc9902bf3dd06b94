/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-report.c - `ditherlab report`: the before/after comparison report
 * of two IMU builds as one self-contained HTML page (report/report.h
 * gathers and renders; this file only parses options).
 */
#include "cli.h"
#include "progline.h"
#include "commands.h"
#include "parseopt.h"
#include "gyroin.h"
#include "specopts.h"
#include "../report/report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static struct report_cli {
	struct specopts so;
	struct rpt_options ro;
	const char *out;
	bool force;
	const char **runs[2];
	int nruns[2];
	int side; /* where the next run goes: -1 not said yet */
} cli = { .side = -1 };

static void add_run(const char *cmd, const char *opt, const char *path, void *value)
{
	struct report_cli *c = value;
	int side = c->side;

	(void)opt;
	if (side < 0)
		usage_error(cmd, "'%s': say whether it is a --before or an --after run", path);
	c->runs[side] = dl_realloc(c->runs[side], (c->nruns[side] + 1) * sizeof(char *));
	c->runs[side][c->nruns[side]++] = path;
}

static void set_side(const char *cmd, const char *opt, const char *arg, void *value)
{
	(void)cmd;
	(void)arg;
	((struct report_cli *)value)->side = !strcmp(opt, "--after") ? RPT_AFTER : RPT_BEFORE;
}

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_SWITCH("before", &cli, "RUN...", set_side, "run files of the build before the change"),
	PO_SWITCH("after", &cli, "RUN...", set_side, "run files of the build after it"),
	PO_STRING_OPT(0, "before-imu", &cli.ro.imu[0], "FILE",
		      "IMU description of the before build (model sections)"),
	PO_STRING_OPT(0, "after-imu", &cli.ro.imu[1], "FILE", "IMU description of the after build"),
	PO_STRING_OPT(0, "design", &cli.ro.design, "FILE",
		      "a design `model optimize` wrote from --before-imu:\n"
		      "the recommendation section"),
	PO_STRING_OPT(0, "torques", &cli.ro.torques, "FILE",
		      "identified torques (JSON of `model torque`) the\n"
		      "recommendation is predicted with"),
	CLI_OUTPUT_OPTIONS(&cli.out, &cli.force, &cli.so.quiet, "the HTML report to write"),
	PO_STRING_OPT(0, "title", &cli.ro.title, "TEXT",
		      "report title (default: from the IMU serial)"),
	PEAKOPTS_OPTIONS(cli.ro.peaks),
	PO_POSITIVE(0, "accuracy-window", &cli.ro.accuracy_window_s, "S",
		    "accuracy window: length of the averaged means, s\n(default 100)"),
	GYROIN_THRESHOLD(&cli.ro.threshold),
	PO_FLAG_OPT(0, "no-gyro", &cli.ro.no_gyro,
		    "leave the gyro statistics out (Table 10, Allan)"),
	GYROIN_CONFIDENCE(&cli.ro.confidence),
	PO_HEAD("spectrum options (as for `ditherlab peaks`):"),
	SPECOPTS_OPTIONS(cli.so),
	PO_ARGS_CALL(&cli, add_run),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_report_help = {
	"usage: ditherlab report --before RUN... --after RUN... -o REPORT.html [options]\n",
	"The before/after comparison report a lab hands on, as one HTML file (inline\n"
	"CSS and SVG charts; no scripts, no network; prints on A4): run metadata, a\n"
	"summary verdict, data quality per run, the coupled-vibration peak table\n"
	"(Table 9) and spectra overlays per measuring axis for each pair of\n"
	"vibration runs, gyro accuracy per test (Table 10, Figure 12), Allan\n"
	"deviation curves and noise coefficients (Table 6 style) for each pair of\n"
	"gyro runs, the model's Table 4 and coupled FRFs with the accelerations it\n"
	"predicts beside the measured ones (with --before-imu/--after-imu), what to\n"
	"change (with --design: a design `model optimize` wrote), and the\n"
	"provenance of every input (SHA-256, its own recorded origin).\n\n"
	"A run shows dither spectra when its accelerometer rate reaches the dither\n"
	"frequencies, and gyro statistics when it holds two accuracy windows of RLG\n"
	"data; before and after runs pair by test number (in the order given when a\n"
	"run has none), gyros by sensitive axis.\n"
	"A run may show both.  The numbers equal those of `ditherlab peaks`,\n"
	"`accuracy` and `allan` with the same settings.\n",
	options,
	"example:\n"
	"    ditherlab report --before before.h5 gyro-b1.h5 --after after.h5 gyro-a1.h5 \\\n"
	"        --before-imu before.imu --after-imu after.imu --window flattop -o report.html\n",
	NULL, /* no sub-commands */
};

static void check_args(const struct report_cli *c)
{
	if (!c->nruns[0] || !c->nruns[1])
		usage_error("report", "give at least one --before run and one --after run");
	if (!c->out)
		usage_error("report", "give the report file with -o REPORT.html");
	if (!c->ro.imu[0] != !c->ro.imu[1])
		usage_error("report", "give both --before-imu and --after-imu, or neither");
	if ((c->ro.design || c->ro.torques) && !c->ro.imu[0])
		usage_error("report",
			    "--design and --torques need --before-imu (the build it changes)");
	if (c->ro.torques && !c->ro.design)
		usage_error("report", "--torques is for the recommendation: give --design too");
	if (c->so.select)
		usage_error("report", "--select is not supported: the report covers every channel");
}

int cmd_report(int argc, char **argv)
{
	struct report_cli c;
	struct report r;
	int n;
	struct dl_err err = DL_ERR_INIT;
	const char *wis;

	specopts_init(&cli.so);
	rpt_options_defaults(&cli.ro);
	n = po_parse("report", options, argc, argv);
	(void)n; /* the runs went to add_run */
	check_args(&cli);
	c = cli;
	for (int s = 0; s < 2; s++) {
		for (int i = 0; i < c.nruns[s]; i++)
			cli_input(c.runs[s][i]);
		cli_input(c.ro.imu[s]);
	}
	cli_input(c.ro.design);
	cli_input(c.ro.torques);
	cli_output(c.out, c.force, OF_STREAM); /* before the work, not after */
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
		fprintf(stderr, "%s: %d runs, %d vibration pair%s, %d gyro pair%s%s\n", c.out,
			r.n_runs, r.n_vib, r.n_vib == 1 ? "" : "s", r.n_t10_pairs,
			r.n_t10_pairs == 1 ? "" : "s", r.model ? ", model" : "");
	report_release(&r);
	free(c.runs[0]);
	free(c.runs[1]);
	return EXIT_OK;
}

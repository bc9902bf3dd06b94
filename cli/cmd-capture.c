/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-capture.c - `ditherlab capture --iface can0`: record a live test
 * from SocketCAN into a run file (acquire/capture.h does the work) until
 * the duration is up or the technician presses Ctrl-C (SIGINT) or the
 * service manager sends SIGTERM; either way the file is closed cleanly.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "acqshared.h"
#include "runinfo.h"
#include "../acquire/capture.h"
#include "../acquire/socketcan.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static volatile sig_atomic_t stop_requested;

static struct capture_cli {
	struct capture_opts o;
	const char *ifaces[CANSRC_MAX_IFACES], *channels, *dbc_path;
	int n_ifaces;
} cli = { .o = { .wait_s = 30, .stop = &stop_requested, .io.asm_opts.window_rows = 4096 } };

static po_call_fn add_ifaces;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_CALL_OPT(0, "iface", &cli, "IF[,IF...]", add_ifaces,
		    "SocketCAN interfaces (repeatable; at most 8)"),
	PO_STRING_OPT(0, "channels", &cli.channels, "FILE",
		      "channel table (formats/channel-table.md)"),
	PO_STRING_OPT(0, "dbc", &cli.dbc_path, "FILE",
		      "the DAQ's DBC (default: formats/ditherlab.dbc)"),
	CLI_OUTPUT_OPTIONS(&cli.o.io.output, &cli.o.io.force, &cli.o.io.quiet, "run file to write"),
	PO_STRING_OPT(0, "log", &cli.o.raw_log, "FILE",
		      "also write every frame received to FILE as a\n"
		      "candump log (re-importable with `acquire --from`)"),
	PO_POSITIVE(0, "duration", &cli.o.duration_s, "S",
		    "stop after S seconds (default: until Ctrl-C)"),
	PO_DOUBLE_OPT(0, "wait", &cli.o.wait_s, "S", 0, INFINITY,
		      "fail if no sample block arrives within S seconds\n"
		      "(default 30; 0 waits for ever)"),
	PO_INT_OPT(0, "rcvbuf", &cli.o.rcvbuf, "BYTES", 4096, 1 << 30,
		   "socket receive buffer (default 8 MiB)"),
	ACQ_REORDER_OPTIONS(&cli.o.io.asm_opts.window_rows,
			    "reorder window in samples (default 4096, 2 s at\n"
			    "2048 S/s; the RLG window is as many seconds).  A\n"
			    "kill loses under 1 s; a block still missing holds\n"
			    "back the rows after it for up to this window"),
	PO_FLAG_OPT(0, "strict", &cli.o.io.strict,
		    "every warning is an error (the file is still\n"
		    "closed cleanly with what was captured)"),
	RUNINFO_OPTIONS(cli.o.io.info),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_capture_help = {
	"usage: ditherlab capture --iface IF[,IF...] --channels TABLE [--dbc FILE] -o RUN.h5 [options]\n",
	"Captures the DAQ's CAN (FD) frames from SocketCAN into a run file, through\n"
	"the same decoder and sample assembler as `acquire`.  The run starts with\n"
	"the first sample block; the file is written in place with SWMR (readable\n"
	"by `info`, h5py, ... while it grows) and flushed twice a second.  Kernel\n"
	"drops, error frames, unknown IDs, duplicates and gaps are counted and\n"
	"recorded; link down/up and a vanished interface are recorded as events\n"
	"and the capture carries on.  Ctrl-C or SIGTERM ends it cleanly.\n",
	options,
	"example (needs a CAN interface; the help test does not run it):\n"
	"    ip link set can0 up type can bitrate 1000000 dbitrate 5000000 fd on\n"
	"    ditherlab capture --iface can0 --channels testdata/paper-imu.channels \\\n"
	"        --label before --test-number 3 --log run3.log -o run3.h5\n",
	NULL, /* no sub-commands */
};


/* The status line: redrawn in place on a terminal, nothing otherwise. */
static void status_line(void *ctx, const struct import_stats *st, double t)
{
	(void)ctx;
	uint64_t lost = 0;
	for (int c = 1; c < RF_FRAMES_NCAUSES; c++)
		lost += st->frames[c];
	fprintf(stderr,
		"\rcapture: %.0f s, %lld rows, %lld RLG s, %llu frames, %llu not stored, %lld gaps  ",
		t, (long long)st->rows, (long long)st->seconds, (unsigned long long)st->lines,
		(unsigned long long)lost, (long long)(st->gaps + st->gyro_gaps));
}

/* Splits a comma list into ifaces[], appending (cut in place: an argv
 * string). */
static void add_ifaces(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct capture_cli *c = value;
	char *list = (char *)arg;

	(void)opt;
	for (char *save = NULL, *tok = strtok_r(list, ",", &save); tok;
	     tok = strtok_r(NULL, ",", &save)) {
		if (c->n_ifaces == CANSRC_MAX_IFACES)
			usage_error(cmd, "at most %d interfaces", CANSRC_MAX_IFACES);
		c->ifaces[c->n_ifaces++] = tok;
	}
}

int cmd_capture(int argc, char **argv)
{
	struct capture_opts o;
	struct import_stats st;
	struct dl_err err = DL_ERR_INIT;
	const char **ifaces = cli.ifaces, *channels, *dbc_path;
	int n_ifaces;

	cli_run_info_init(&cli.o.io.info);
	if (po_parse("capture", options, argc, argv))
		usage_error("capture", "unexpected argument '%s'", argv[0]);
	o = cli.o;
	channels = cli.channels, dbc_path = cli.dbc_path, n_ifaces = cli.n_ifaces;
	if (!n_ifaces)
		usage_error("capture",
			    "--iface IF is required (e.g. can0; see 'ip link show type can')");
	if (!channels)
		usage_error("capture", "--channels TABLE is required");
	if (!o.io.output)
		usage_error("capture", "-o RUN.h5 is required");

	cli_input(channels);
	cli_input(dbc_path);
	cli_output(o.io.output, o.io.force, OF_INPLACE);
	cli_output(o.raw_log, o.io.force, OF_INPLACE);

	struct chantab *t = dl_calloc(1, sizeof(*t));
	if (cht_load(t, channels, &err) < 0)
		die_err(&err);
	/* the RLG window spans the same time as the sample window */
	o.io.asm_opts.window_seconds = (int64_t)ceil((double)o.io.asm_opts.window_rows /
						     t->sample_rate_Hz * t->rlg_rate_Hz);
	if (o.io.asm_opts.window_seconds < 1)
		o.io.asm_opts.window_seconds = 1;
	struct dbc *db = acq_load_dbc(dbc_path);
	o.ifaces = ifaces;
	o.n_ifaces = n_ifaces;
	o.io.t = t;
	o.io.db = db;
	o.io.dbc_name = dbc_path ? dbc_path : "formats/ditherlab.dbc (built in)";
	o.io.command_line = cli_command_line();
	if (!o.io.quiet && isatty(2))
		o.status = status_line;
	cli_catch_stop_signals(&stop_requested);
	int rc = capture_run(&o, &st, &err);
	if (o.status)
		fputc('\n', stderr);
	if (rc < 0)
		die_err(&err);
	acq_print_summary(&o.io, &st);
	dbc_destroy(db);
	cht_release(t);
	free(t);
	return EXIT_OK;
}

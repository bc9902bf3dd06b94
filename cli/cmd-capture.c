/*
 * cmd-capture.c - `ditherlab capture --iface can0`: record a live test
 * from SocketCAN into a run file (acquire/capture.h does the work) until
 * the duration is up or the technician presses Ctrl-C (SIGINT) or the
 * service manager sends SIGTERM; either way the file is closed cleanly.
 */
#include "cli.h"
#include "commands.h"
#include "acqshared.h"
#include "runinfo.h"
#include "../acquire/capture.h"
#include "../acquire/socketcan.h"

#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const char cmd_capture_usage[] =
	"usage: ditherlab capture --iface IF[,IF...] --channels TABLE [--dbc FILE] -o RUN.h5 [options]\n"
	"\n"
	"Captures the DAQ's CAN (FD) frames from SocketCAN into a run file, through\n"
	"the same decoder and sample assembler as `acquire`.  The run starts with\n"
	"the first sample block; the file is written in place with SWMR (readable\n"
	"by `info`, h5py, ... while it grows) and flushed twice a second.  Kernel\n"
	"drops, error frames, unknown IDs, duplicates and gaps are counted and\n"
	"recorded; link down/up and a vanished interface are recorded as events\n"
	"and the capture carries on.  Ctrl-C or SIGTERM ends it cleanly.\n"
	"\n"
	"    --iface IF[,IF...]   SocketCAN interfaces (repeatable; at most 8)\n"
	"    --channels FILE      channel table (formats/channel-table.md)\n"
	"    --dbc FILE           the DAQ's DBC (default: formats/ditherlab.dbc)\n"
	"    -o, --output FILE    run file to write\n"
	"    --log FILE           also write every frame received to FILE as a\n"
	"                         candump log (re-importable with `acquire --from`)\n"
	"    --duration S         stop after S seconds (default: until Ctrl-C)\n"
	"    --wait S             fail if no sample block arrives within S seconds\n"
	"                         (default 30; 0 waits for ever)\n"
	"    --rcvbuf BYTES       socket receive buffer (default 8 MiB)\n"
	"    --window ROWS        reorder window in samples (default 4096, 2 s at\n"
	"                         2048 S/s; the RLG window is as many seconds).  A\n"
	"                         kill loses under 1 s; a block still missing holds\n"
	"                         back the rows after it for up to this window\n"
	"    --strict             every warning is an error (the file is still\n"
	"                         closed cleanly with what was captured)\n"
	"    --force              overwrite an existing run file / log\n"
	"    -q, --quiet          no status line, no summary\n"
	CLI_RUN_INFO_USAGE
	"\n"
	"example:\n"
	"    ip link set can0 up type can bitrate 1000000 dbitrate 5000000 fd on\n"
	"    ditherlab capture --iface can0 --channels testdata/paper-imu.channels \\\n"
	"        --label before --test-number 3 --log run3.log -o run3.h5\n";

enum {
	OPT_IFACE = 1, OPT_CHANNELS, OPT_DBC, OPT_LOG, OPT_DURATION, OPT_WAIT,
	OPT_RCVBUF, OPT_WINDOW, OPT_STRICT, OPT_FORCE,
};

static const struct option options[] = {
	{ "iface", required_argument, NULL, OPT_IFACE },
	{ "channels", required_argument, NULL, OPT_CHANNELS },
	{ "dbc", required_argument, NULL, OPT_DBC },
	{ "output", required_argument, NULL, 'o' },
	{ "log", required_argument, NULL, OPT_LOG },
	{ "duration", required_argument, NULL, OPT_DURATION },
	{ "wait", required_argument, NULL, OPT_WAIT },
	{ "rcvbuf", required_argument, NULL, OPT_RCVBUF },
	{ "window", required_argument, NULL, OPT_WINDOW },
	{ "strict", no_argument, NULL, OPT_STRICT },
	{ "force", no_argument, NULL, OPT_FORCE },
	{ "quiet", no_argument, NULL, 'q' },
	CLI_RUN_INFO_OPTIONS,
	{ NULL, 0, NULL, 0 },
};

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
	(void)sig;
	stop_requested = 1;
}

/* SIGINT/SIGTERM end the capture at the next poll (at most 0.2 s) instead
 * of killing the process with the file open. */
static void catch_stop_signals(void)
{
	struct sigaction sa = { .sa_handler = on_signal };
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
}

/* The status line: redrawn in place on a terminal, nothing otherwise. */
static void status_line(void *ctx, const struct import_stats *st, double t)
{
	(void)ctx;
	uint64_t lost = 0;
	for (int c = 1; c < RF_FRAMES_NCAUSES; c++)
		lost += st->frames[c];
	fprintf(stderr, "\rcapture: %.0f s, %lld rows, %lld RLG s, %llu frames, %llu not stored, %lld gaps  ",
		t, (long long)st->rows, (long long)st->seconds, (unsigned long long)st->lines,
		(unsigned long long)lost, (long long)(st->gaps + st->gyro_gaps));
}

/* Splits a comma list into ifaces[], appending. */
static void add_ifaces(char *list, const char **ifaces, int *n)
{
	for (char *save = NULL, *tok = strtok_r(list, ",", &save); tok;
	     tok = strtok_r(NULL, ",", &save)) {
		if (*n == CANSRC_MAX_IFACES)
			usage_error("capture", "at most %d interfaces", CANSRC_MAX_IFACES);
		ifaces[(*n)++] = tok;
	}
}

int cmd_capture(int argc, char **argv)
{
	struct capture_opts o = { .wait_s = 30, .stop = &stop_requested };
	struct import_stats st;
	struct dl_err err = DL_ERR_INIT;
	const char *ifaces[CANSRC_MAX_IFACES], *channels = NULL, *dbc_path = NULL;
	int n_ifaces = 0, c;

	cli_run_info_init(&o.io.info);
	o.io.asm_opts.window_rows = 4096;
	while ((c = getopt_long(argc, argv, "o:q", options, NULL)) != -1) {
		if (cli_run_info_option("capture", c, optarg, &o.io.info))
			continue;
		switch (c) {
		case OPT_IFACE: add_ifaces(optarg, ifaces, &n_ifaces); break;
		case OPT_CHANNELS: channels = optarg; break;
		case OPT_DBC: dbc_path = optarg; break;
		case 'o': o.io.output = optarg; break;
		case OPT_LOG: o.raw_log = optarg; break;
		case OPT_DURATION:
			o.duration_s = cli_double("capture", "--duration", optarg);
			if (!(o.duration_s > 0))
				usage_error("capture", "--duration must be positive");
			break;
		case OPT_WAIT:
			o.wait_s = cli_double("capture", "--wait", optarg);
			if (!(o.wait_s >= 0))
				usage_error("capture", "--wait must be 0 or more seconds");
			break;
		case OPT_RCVBUF:
			o.rcvbuf = cli_int("capture", "--rcvbuf", optarg);
			if (o.rcvbuf < 4096)
				usage_error("capture", "--rcvbuf must be at least 4096 bytes");
			break;
		case OPT_WINDOW:
			o.io.asm_opts.window_rows = cli_int("capture", "--window", optarg);
			if (o.io.asm_opts.window_rows < 64 || o.io.asm_opts.window_rows > (1 << 24))
				usage_error("capture", "--window must be 64..16777216 samples");
			break;
		case OPT_STRICT: o.io.strict = true; break;
		case OPT_FORCE: o.io.force = true; break;
		case 'q': o.io.quiet = true; break;
		default: usage_error("capture", "unknown option");
		}
	}
	if (optind < argc)
		usage_error("capture", "unexpected argument '%s'", argv[optind]);
	if (!n_ifaces)
		usage_error("capture", "--iface IF is required (e.g. can0; see 'ip link show type can')");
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
	catch_stop_signals();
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

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-monitor.c - `ditherlab monitor RUN.h5`: a live view of a run file
 * while capture or synth --live writes it, in a browser (monitor/ does
 * the work: monitor.h follows the file, monserver.h serves it).
 *
 * A separate process from the writer by design: it only reads the file
 * (SWMR), so it can never slow or block the capture, and a crash of
 * either leaves the other running.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "specopts.h"
#include "../monitor/monitor.h"
#include "../monitor/monserver.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#define TICK_NS 100000000L /* reads the file ten times a second */

static struct mon_opts opts;
static const char *listen_at = "127.0.0.1:8080", *print_url;
static double duration_s, wait_s;
static bool quiet;
static volatile sig_atomic_t stop_requested;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_STRING_OPT(0, "listen", &listen_at, "HOST:PORT",
		      "address to serve on (default 127.0.0.1:8080, this\n"
		      "machine only; 0.0.0.0:8080 for the lab network;\n"
		      "port 0: any free port)"),
	PO_POSITIVE(0, "span", &opts.span_s, "S",
		    "spectra, levels and health over the last S seconds\n"
		    "(default 10)"),
	PO_POSITIVE(0, "resolution", &opts.resolution_Hz, "HZ",
		    "spectral line spacing (default 0.5; a divisor of\n"
		    "the sample rate)"),
	PO_CALL_OPT(0, "window", &opts.window, "W", specopts_window,
		    "hann (default), hamming, blackman-harris, flattop,\n"
		    "rect"),
	PO_STRING_OPT(0, "select", &opts.select, "LIST",
		      "channels to show spectra and levels of: names\n"
		      "(1x,3z), point numbers (2 = 2x,2y,2z); default all"),
	PO_RENAMED_OPT("channels",
		       "--select (the channels to monitor; --channels is the "
		       "channel-table file)"),
	PO_STRING_OPT(0, "reference", &opts.reference, "FILE",
		      "run file or spectrum file (ditherlab spectrum) whose\n"
		      "coupled levels are shown beside the live ones, or a\n"
		      "level-limits table (formats/level-limits.md)"),
	PO_STRING_OPT(0, "print", &print_url, "URL",
		      "answer one API request (e.g. /api/levels) on\n"
		      "stdout and exit, without serving"),
	PO_POSITIVE(0, "duration", &duration_s, "S",
		    "stop after S seconds (default: at SIGINT/SIGTERM)"),
	PO_POSITIVE(0, "wait", &wait_s, "S",
		    "wait up to S seconds for RUN.h5 to appear (start the\n"
		    "monitor before the capture; default: it must exist)"),
	PO_FLAG_OPT('q', "quiet", &quiet, "do not print the address served on"),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_monitor_help = {
	"usage: ditherlab monitor RUN.h5 [--listen HOST:PORT] [--span S] [--resolution HZ]\n"
	"       [--select LIST] [--reference RUN.h5|TABLE] [--print URL] [--wait S]\n",
	"Serves a live view of a run file that capture or synth --live is writing\n"
	"(or a finished one): open http://127.0.0.1:8080/ in a browser.  The page\n"
	"shows spectra, the coupled dither level of every axis, channel health\n"
	"(dead, flat, clipping, DC offset, gaps), frames and gyro rates, updated\n"
	"every second from the JSON API of formats/monitor-api.md.  It only reads\n"
	"the file, never blocks the writer, and keeps serving the last data after\n"
	"the writer stops.  Stops cleanly on SIGINT or SIGTERM.\n",
	options,
	"examples:\n"
	"    ditherlab monitor before.h5 --print /api/levels\n"
	"    ditherlab monitor before.h5 --print '/api/spectrum?channel=1x&quantity=peak'\n"
	"    ditherlab monitor before.h5 --listen 127.0.0.1:0 --span 4 --duration 1\n",
	NULL, /* no sub-commands */
};

static int print_one(struct mon *m)
{
	struct mon_reply rep;

	if (!mon_route_url(m, print_url, &rep))
		die("--print %s: not an API route (/api/status, /api/spectrum?channel=NAME, "
		    "/api/levels, /api/health, /api/gyros)",
		    print_url);
	if (rep.status != 200) {
		/* the body is {"error": "..."}: say it as one line */
		while (rep.len && rep.body[rep.len - 1] == '\n')
			rep.body[--rep.len] = 0;
		fprintf(stderr, "ditherlab: error: monitor --print %s: HTTP %d %s\n", print_url,
			rep.status, rep.body);
		free(rep.body);
		return EXIT_FAIL;
	}
	fwrite(rep.body, 1, rep.len, stdout); /* a write error is cli_finish's to report */
	free(rep.body);
	return EXIT_OK;
}

/* Serves until a signal or --duration; a failed read of the file (the
 * writer mid-flush, a full disk) is said once and retried at the next
 * tick, the last good data still served. */
static void serve(struct mon *m, const char *path)
{
	struct dl_err err = DL_ERR_INIT;
	struct mon_server *s = mon_server_open(m, listen_at, &err);
	struct timespec tick = { 0, TICK_NS };
	int64_t t0 = dl_realtime_ns();
	char last_warning[sizeof(err.msg)] = "";

	if (!s)
		die_err(&err);
	if (!quiet) {
		/* the host as given (a bare port is loopback), the port as bound */
		const char *colon = strrchr(listen_at, ':');
		int hl = colon ? (int)(colon - listen_at) : 0;
		fprintf(stderr, "ditherlab: monitor: serving %s on http://%.*s:%d/\n", path,
			hl ? hl : 9, hl ? listen_at : "127.0.0.1", mon_server_port(s));
	}
	while (!stop_requested &&
	       !(duration_s > 0 && (double)(dl_realtime_ns() - t0) * 1e-9 >= duration_s)) {
		if (mon_server_tick(s, &err) < 0 && strcmp(err.msg, last_warning)) {
			warn("%s (still serving the last data read)", err.msg);
			dl_strlcpy(last_warning, err.msg, sizeof(last_warning));
		}
		nanosleep(&tick, NULL);
	}
	mon_server_close(s);
}

static void catch_stop_signals_if_serving(void)
{
	if (print_url)
		return;
	cli_catch_stop_signals(&stop_requested);
	signal(SIGPIPE, SIG_IGN); /* a client gone mid-answer is not our death */
}

/* Opens the run, with --wait retrying while it does not exist yet (a
 * writer gives an in-place file its name once its schema is complete, so
 * a file that exists is one the reader can open). */
static struct mon *open_run(const char *path, struct dl_err *err)
{
	struct timespec pause = { 0, 200000000L };
	int64_t t0 = dl_realtime_ns();
	struct mon *m;

	while (!(m = mon_open(path, &opts, err)) && wait_s > 0 && err->code == DL_EIO &&
	       access(path, F_OK) != 0 && !stop_requested &&
	       (double)(dl_realtime_ns() - t0) * 1e-9 < wait_s) {
		dl_err_reset(err);
		nanosleep(&pause, NULL);
	}
	if (!m && stop_requested && err->code == DL_EIO)
		exit(EXIT_OK); /* stopped while waiting: nothing to serve */
	return m;
}

int cmd_monitor(int argc, char **argv)
{
	struct dl_err err = DL_ERR_INIT;
	struct mon *m;
	int n, rc = EXIT_OK;

	mon_opts_defaults(&opts);
	n = po_parse("monitor", options, argc, argv);
	if (n != 1)
		usage_error("monitor", n ? "one run file, not %d" : "no run file given", n);
	cli_input(argv[0]);
	cli_input(opts.reference);
	if (!print_url) {
		struct sockaddr_storage sa;
		if (mon_parse_listen(listen_at, &sa, &err))
			usage_error("monitor", "%s", err.msg);
	}
	catch_stop_signals_if_serving();
	if (!(m = open_run(argv[0], &err)))
		die_err(&err);
	if (print_url)
		rc = print_one(m);
	else if (!stop_requested)
		serve(m, argv[0]);
	mon_close(m);
	return rc;
}

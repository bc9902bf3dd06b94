/*
 * cmd-info.c - `ditherlab info RUN.h5`: the human summary of a run file:
 * what, when, how long, which channels, how complete, what went wrong
 * (report/runtext.h writes it).
 */
#include "cli.h"
#include "commands.h"
#include "../report/runtext.h"

#include <stdio.h>
#include <string.h>

const char cmd_info_usage[] =
	"usage: ditherlab info [--channels] RUN.h5...\n"
	"\n"
	"Summarises a run file: metadata, duration, rates, channels and gyros,\n"
	"completeness per channel group, gaps, frame counts, events and where\n"
	"the data came from.  --channels lists every channel with its conversion.\n"
	"\n"
	"example:\n"
	"    ditherlab info before.h5\n";

int cmd_info(int argc, char **argv)
{
	bool all = false;
	int first = 1;

	if (argc > 1 && !strcmp(argv[1], "--channels")) {
		all = true;
		first = 2;
	}
	if (first >= argc)
		usage_error("info", "no run file given");
	for (int i = first; i < argc; i++) {
		struct dl_err err = DL_ERR_INIT;
		struct rf_reader *r = rf_open(argv[i], 0, &err);
		cli_warn_temps(argv[i]);
		if (!r)
			die_err(&err);
		if (i > first)
			printf("\n");
		/* a write error (no message) is cli_finish's to report */
		if (runtext_print(stdout, r, argv[i], all, &err) && err.msg[0]) {
			rf_close_reader(r);
			die_err(&err);
		}
		rf_close_reader(r);
	}
	return EXIT_OK;
}

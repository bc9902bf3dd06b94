/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-info.c - `ditherlab info RUN.h5`: the human summary of a run file:
 * what, when, how long, which channels, how complete, what went wrong
 * (report/runtext.h writes it).
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "../report/runtext.h"

#include <stdio.h>
#include <string.h>

static bool list_channels;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_FLAG_OPT(0, "list-channels", &list_channels, "list every channel with its conversion"),
	PO_RENAMED_OPT("channels", "--list-channels (--channels is the channel-table file)"),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_info_help = {
	"usage: ditherlab info [--list-channels] RUN.h5...\n",
	"Summarises a run file: metadata, duration, rates, channels and gyros,\n"
	"completeness per channel group, gaps, frame counts, events and where\n"
	"the data came from.\n",
	options,
	"example:\n"
	"    ditherlab info before.h5\n",
	NULL, /* no sub-commands */
};

int cmd_info(int argc, char **argv)
{
	int n = po_parse("info", options, argc, argv);
	bool all = list_channels;

	if (!n)
		usage_error("info", "no run file given");
	for (int i = 0; i < n; i++) {
		struct dl_err err = DL_ERR_INIT;
		struct rf_reader *r = rf_open(argv[i], 0, &err);
		cli_warn_temps(argv[i]);
		if (!r)
			die_err(&err);
		if (i > 0)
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

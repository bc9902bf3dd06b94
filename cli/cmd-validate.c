/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-validate.c - `ditherlab validate RUN.h5...`: check run files against
 * schema v1; exit 0 only if every file is valid.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "../formats/runfile.h"

#include <stdio.h>

static bool quiet;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_FLAG_OPT('q', "quiet", &quiet, "print only the problems, not the valid files"),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_validate_help = {
	"usage: ditherlab validate [-q] RUN.h5...\n",
	"Checks each run file against the run-file schema (formats/runfile.md):\n"
	"every required group, dataset and attribute with its type and shape,\n"
	"consistent lengths, readable sample data, and gap records that account\n"
	"for every missing sample.  Prints each problem; exits 0 only when all\n"
	"files are valid, 1 otherwise.\n",
	options,
	"example:\n"
	"    ditherlab validate before.h5 after.h5\n",
	NULL, /* no sub-commands */
};

struct report_ctx {
	const char *path;
};

static void print_problem(const char *problem, void *ctx)
{
	const struct report_ctx *rc = ctx;
	fprintf(stderr, "ditherlab: error: %s: %s\n", rc->path, problem);
}

int cmd_validate(int argc, char **argv)
{
	int status = EXIT_OK, nfiles = po_parse("validate", options, argc, argv);

	if (!nfiles)
		usage_error("validate", "no run file given");
	for (int i = 0; i < nfiles; i++) {
		struct dl_err err = DL_ERR_INIT;
		struct report_ctx ctx = { argv[i] };
		int n = rf_validate(argv[i], print_problem, &ctx, &err);
		cli_warn_temps(argv[i]);
		if (n < 0) {
			fprintf(stderr, "ditherlab: error: %s\n", err.msg);
			status = EXIT_FAIL;
		} else if (n > 0) {
			fprintf(stderr, "ditherlab: %s: %d problem%s: not a valid run file\n",
				argv[i], n, n == 1 ? "" : "s");
			status = EXIT_FAIL;
		} else if (!quiet) {
			printf("%s: valid run file (schema v%d)\n", argv[i], RF_FORMAT_VERSION);
		}
	}
	return status;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-acquire.c - `ditherlab acquire --from FILE`: import a recorded
 * candump log or audio file into a run file (acquire/import.h does the
 * work), and the DBC inspection helpers --dump-dbc and --decode that show
 * how ditherlab reads a lab's DBC file.
 */
#include "cli.h"
#include "progline.h"
#include "commands.h"
#include "parseopt.h"
#include "acqshared.h"
#include "runinfo.h"
#include "../formats/candecode.h"
#include "../acquire/import.h"
#include "../formats/candump.h"
#include "../formats/dbc.h"
#include "../report/dbctext.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static struct acquire_cli {
	struct import_opts o;
	const char *channels, *dbc_path, *decode;
	bool dump;
} cli;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_STRING_OPT(0, "from", &cli.o.source, "FILE",
		      "candump log, or audio file (by extension)"),
	PO_STRING_OPT(0, "channels", &cli.channels, "FILE",
		      "channel table (formats/channel-table.md)"),
	PO_STRING_OPT(0, "dbc", &cli.dbc_path, "FILE",
		      "the DAQ's DBC (default: formats/ditherlab.dbc,\n"
		      "built in; formats/can-protocol.md)"),
	CLI_OUTPUT_OPTIONS(&cli.o.output, &cli.o.force, &cli.o.quiet, "run file to write"),
	PO_STRING_OPT(0, "rlg", &cli.o.rlg_file, "FILE",
		      "audio only: RLG data from a candump log or a CSV\n"
		      "(second,<gyro 1 counts>,<gyro 2 counts>,...)"),
	PO_POSITIVE(0, "full-scale", &cli.o.audio_full_scale_V, "V",
		    "audio only: input volts that read digital full\n"
		    "scale (default: each channel's full_scale_V, so\n"
		    "24-bit samples are the ADC counts)"),
	ACQ_REORDER_OPTIONS(&cli.o.asm_opts.window_rows,
			    "reorder window in samples (default 32768)"),
	PO_FLAG_OPT(0, "strict", &cli.o.strict, "every warning is an error (no output written)"),
	PO_FLAG_OPT(0, "dry-run", &cli.o.dry_run,
		    "decode and assemble, report counts and gaps,\n"
		    "write nothing (candump logs)"),
	PO_FLAG_OPT(0, "dump-dbc", &cli.dump, "print the DBC's messages and signals as read"),
	PO_STRING_OPT(0, "decode", &cli.decode, "LOG",
		      "print every frame of LOG decoded with the DBC"),
	RUNINFO_OPTIONS(cli.o.info),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_acquire_help = {
	"usage: ditherlab acquire --from FILE --channels TABLE [--dbc FILE] -o RUN.h5 [options]\n"
	"       ditherlab acquire [--dbc FILE] --dump-dbc\n"
	"       ditherlab acquire [--dbc FILE] --decode LOG\n",
	"Imports a recorded capture into a run file: a candump log (can-utils\n"
	"syntax, classic and CAN FD) decoded with the DBC, or a multichannel\n"
	"audio file (WAV, RF64, W64, FLAC, ...; file channel i is the channel\n"
	"with audio_channel = i).  Samples are placed by their sample index;\n"
	"missing ones are recorded as gaps; duplicate, late, unknown and\n"
	"malformed frames are counted (warnings) and the first ones kept in the\n"
	"run file.  The output appears only when complete.\n",
	options,
	"examples:\n"
	"    ditherlab acquire --from run42.log --channels testdata/paper-imu.channels \\\n"
	"        --label before -o run42.h5\n"
	"    ditherlab acquire --from rec.wav --rlg rec-rlg.log \\\n"
	"        --channels testdata/paper-imu.channels -o rec.h5\n",
	NULL, /* no sub-commands */
};

static void warn_line(void *user, const char *msg)
{
	(void)user;
	warn("%s", msg);
}

int cmd_acquire(int argc, char **argv)
{
	struct import_opts o;
	struct import_stats st;
	struct dl_err err = DL_ERR_INIT;
	const char *channels, *dbc_path, *decode;
	bool dump;
	int n;

	cli_run_info_init(&cli.o.info);
	n = po_parse("acquire", options, argc, argv);
	if (n)
		usage_error("acquire", "unexpected argument '%s'", argv[0]);
	o = cli.o;
	channels = cli.channels, dbc_path = cli.dbc_path, decode = cli.decode, dump = cli.dump;
	cli_input(o.source);
	cli_input(channels);
	cli_input(dbc_path);
	cli_input(o.rlg_file);
	cli_output(o.output, o.force, OF_FILE);
	if (dump || decode) {
		struct dbc *db = acq_load_dbc(dbc_path);
		int rc = 0;

		if (dump)
			rc = dbctext_dump(stdout, db);
		if (decode && !rc)
			rc = dbctext_decode_log(stdout, db, decode, warn_line, NULL, &err);
		dbc_destroy(db);
		/* a write error (no message) is cli_finish's to report */
		if (rc && err.msg[0])
			die_err(&err);
		return EXIT_OK;
	}
	if (!o.source)
		usage_error("acquire",
			    "--from FILE is required (for a live bus: ditherlab capture)");
	if (!strcmp(o.source, "-"))
		usage_error("acquire",
			    "--from needs a file (the log is read twice: start time, then data)");
	if (!channels)
		usage_error("acquire", "--channels TABLE is required");
	if (!o.output && !o.dry_run)
		usage_error("acquire", "-o RUN.h5 is required");
	if (o.dry_run && o.output)
		usage_error("acquire", "--dry-run writes nothing: drop -o");

	struct chantab *t = dl_calloc(1, sizeof(*t));
	if (cht_load(t, channels, &err) < 0)
		die_err(&err);
	bool audio = import_is_audio(o.source);
	if (audio && o.dry_run)
		usage_error("acquire", "--dry-run is for candump logs");
	bool need_dbc = !audio || o.rlg_file;
	struct dbc *db = need_dbc ? acq_load_dbc(dbc_path) : NULL;
	o.t = t;
	o.db = db;
	o.dbc_name = need_dbc ? (dbc_path ? dbc_path : "formats/ditherlab.dbc (built in)") : NULL;
	o.command_line = cli_command_line();
	o.progress = cli_progress(o.quiet);
	int rc = audio ? import_audio(&o, &st, &err) : import_candump(&o, &st, &err);
	if (rc < 0)
		die_err(&err);
	acq_print_summary(&o, &st);
	dbc_destroy(db);
	cht_release(t);
	free(t);
	return EXIT_OK;
}

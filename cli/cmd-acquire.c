/*
 * cmd-acquire.c - `ditherlab acquire --from FILE`: import a recorded
 * candump log or audio file into a run file (acquire/import.h does the
 * work), and the DBC inspection helpers --dump-dbc and --decode that show
 * how ditherlab reads a lab's DBC file.
 */
#include "cli.h"
#include "progline.h"
#include "commands.h"
#include "acqshared.h"
#include "runinfo.h"
#include "../formats/candecode.h"
#include "../acquire/import.h"
#include "../formats/candump.h"
#include "../formats/dbc.h"
#include "../report/dbctext.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char cmd_acquire_usage[] =
	"usage: ditherlab acquire --from FILE --channels TABLE [--dbc FILE] -o RUN.h5 [options]\n"
	"       ditherlab acquire [--dbc FILE] --dump-dbc\n"
	"       ditherlab acquire [--dbc FILE] --decode LOG\n"
	"\n"
	"Imports a recorded capture into a run file: a candump log (can-utils\n"
	"syntax, classic and CAN FD) decoded with the DBC, or a multichannel\n"
	"audio file (WAV, RF64, W64, FLAC, ...; file channel i is the channel\n"
	"with audio_channel = i).  Samples are placed by their sample index;\n"
	"missing ones are recorded as gaps; duplicate, late, unknown and\n"
	"malformed frames are counted (warnings) and the first ones kept in the\n"
	"run file.  The output appears only when complete.\n"
	"\n"
	"    --from FILE          candump log, or audio file (by extension)\n"
	"    --channels FILE      channel table (formats/channel-table.md)\n"
	"    --dbc FILE           the DAQ's DBC (default: formats/ditherlab.dbc,\n"
	"                         built in; formats/can-protocol.md)\n"
	"    -o, --output FILE    run file to write\n"
	"    --rlg FILE           audio only: RLG data from a candump log or a CSV\n"
	"                         (second,<gyro 1 counts>,<gyro 2 counts>,...)\n"
	"    --full-scale V       audio only: input volts that read digital full\n"
	"                         scale (default: each channel's full_scale_V, so\n"
	"                         24-bit samples are the ADC counts)\n"
	"    --window ROWS        reorder window in samples (default 32768)\n"
	"    --strict             every warning is an error (no output written)\n"
	"    --dry-run            decode and assemble, report counts and gaps,\n"
	"                         write nothing (candump logs)\n"
	"    --force              overwrite an existing run file\n"
	"    -q, --quiet          no progress line, no summary\n"
	"    --dump-dbc           print the DBC's messages and signals as read\n"
	"    --decode LOG         print every frame of LOG decoded with the DBC\n"
	CLI_RUN_INFO_USAGE
	"\n"
	"examples:\n"
	"    ditherlab acquire --from run42.log --channels testdata/paper-imu.channels \\\n"
	"        --label before -o run42.h5\n"
	"    ditherlab acquire --from rec.wav --rlg rec-rlg.log \\\n"
	"        --channels testdata/paper-imu.channels -o rec.h5\n";

enum {
	OPT_FROM = 1, OPT_CHANNELS, OPT_DBC, OPT_RLG, OPT_FULL_SCALE, OPT_WINDOW,
	OPT_STRICT, OPT_FORCE, OPT_DUMP, OPT_DECODE, OPT_DRY_RUN,
};

static const struct option options[] = {
	{ "from", required_argument, NULL, OPT_FROM },
	{ "channels", required_argument, NULL, OPT_CHANNELS },
	{ "dbc", required_argument, NULL, OPT_DBC },
	{ "output", required_argument, NULL, 'o' },
	{ "rlg", required_argument, NULL, OPT_RLG },
	{ "full-scale", required_argument, NULL, OPT_FULL_SCALE },
	{ "window", required_argument, NULL, OPT_WINDOW },
	{ "strict", no_argument, NULL, OPT_STRICT },
	{ "dry-run", no_argument, NULL, OPT_DRY_RUN },
	{ "force", no_argument, NULL, OPT_FORCE },
	{ "quiet", no_argument, NULL, 'q' },
	{ "dump-dbc", no_argument, NULL, OPT_DUMP },
	{ "decode", required_argument, NULL, OPT_DECODE },
	CLI_RUN_INFO_OPTIONS,
	{ NULL, 0, NULL, 0 },
};

static void warn_line(void *user, const char *msg)
{
	(void)user;
	warn("%s", msg);
}

int cmd_acquire(int argc, char **argv)
{
	struct import_opts o = { 0 };
	struct import_stats st;
	struct dl_err err = DL_ERR_INIT;
	const char *channels = NULL, *dbc_path = NULL, *decode = NULL;
	bool dump = false;
	int c;

	cli_run_info_init(&o.info);
	while ((c = getopt_long(argc, argv, "o:q", options, NULL)) != -1) {
		if (cli_run_info_option("acquire", c, optarg, &o.info))
			continue;
		switch (c) {
		case OPT_FROM: o.source = optarg; break;
		case OPT_CHANNELS: channels = optarg; break;
		case OPT_DBC: dbc_path = optarg; break;
		case 'o': o.output = optarg; break;
		case OPT_RLG: o.rlg_file = optarg; break;
		case OPT_FULL_SCALE:
			o.audio_full_scale_V = cli_double("acquire", "--full-scale", optarg);
			if (!(o.audio_full_scale_V > 0))
				usage_error("acquire", "--full-scale must be positive");
			break;
		case OPT_WINDOW:
			o.asm_opts.window_rows = cli_int("acquire", "--window", optarg);
			if (o.asm_opts.window_rows < 64 || o.asm_opts.window_rows > (1 << 24))
				usage_error("acquire", "--window must be 64..16777216 samples");
			break;
		case OPT_STRICT: o.strict = true; break;
		case OPT_DRY_RUN: o.dry_run = true; break;
		case OPT_FORCE: o.force = true; break;
		case 'q': o.quiet = true; break;
		case OPT_DUMP: dump = true; break;
		case OPT_DECODE: decode = optarg; break;
		default: usage_error("acquire", "unknown option");
		}
	}
	if (optind < argc)
		usage_error("acquire", "unexpected argument '%s'", argv[optind]);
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
		usage_error("acquire", "--from FILE is required (for a live bus: ditherlab capture)");
	if (!strcmp(o.source, "-"))
		usage_error("acquire", "--from needs a file (the log is read twice: start time, then data)");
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

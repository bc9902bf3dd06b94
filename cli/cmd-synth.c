/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-synth.c - `ditherlab synth`: write a synthetic run for tests, demos
 * and dry runs (sim/synth.h does the work).
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "runinfo.h"
#include "progline.h"
#include "../common/sha256.h"
#include "../sim/synth.h"
#include "../sim/audiowrite.h"
#include "../sim/encode.h"
#include "../acquire/import.h"
#include "../formats/candump.h"
#include "../formats/dbc.h"
#include "../formats/provenance.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Command-line settings are kept apart from the scenario so that they can
 * be applied after a --scenario file is read, in either option order. */
struct synth_cli {
	const char *channels, *output, *scenario;
	const char *candump, *dbc, *iface, *audio, *audio_rlg;
	double duration, rate, noise, mains, mains_freq, latitude, pace;
	int64_t seed;
	bool no_earth, force, quiet;
	char *tone_spec[SYNTH_MAX_TONES];
	char *gap_spec[SYNTH_MAX_GAPS];
	int ntone, ngap;
	char *gyro_spec[64];
	int ngyro;
	char *dead_spec[CHT_MAX_CHANNELS];
	int ndead;
	struct rf_run_info info;
};

static struct synth_cli cli = {
	.duration = -1,
	.rate = -1,
	.noise = -1,
	.mains = -1,
	.mains_freq = -1,
	.latitude = -1,
	.seed = -1,
};

static po_call_fn add_spec, set_iface;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_STRING_OPT(0, "channels", &cli.channels, "FILE",
		      "channel table (formats/channel-table.md)"),
	CLI_OUTPUT_OPTIONS(&cli.output, &cli.force, &cli.quiet, "run file to write (HDF5)"),
	PO_STRING_OPT(0, "scenario", &cli.scenario, "FILE",
		      "scenario file (formats/scenario.md); options below\n"
		      "are applied on top of it"),
	PO_POSITIVE(0, "duration", &cli.duration, "S", "run length in seconds (default 60)"),
	PO_DOUBLE_ANY(0, "rate", &cli.rate, "HZ", "accelerometer rate (default: the table's)"),
	PO_I64_OPT(0, "seed", &cli.seed, "N", 0, INFINITY, "random seed (default 1)"),
	PO_CALL_OPT(0, "tone", &cli, "CH:F:A[:PH[:H2:H3...]]", add_spec,
		    "sinusoid on channel CH (1x, 24 or all) at F Hz,\n"
		    "A m/s^2 peak, phase PH degrees, harmonics relative\n"
		    "to A; repeatable"),
	PO_DOUBLE_ANY(0, "noise", &cli.noise, "RMS",
		      "white noise per channel, m/s^2 RMS (default 0.01)"),
	PO_DOUBLE_ANY(0, "mains", &cli.mains, "A", "50 Hz hum of A m/s^2 peak on every channel"),
	PO_DOUBLE_ANY(0, "mains-freq", &cli.mains_freq, "HZ", "mains frequency (default 50)"),
	PO_CALL_OPT(0, "gyro-terms", &cli, "G:TERM=V[,TERM=V...]", add_spec,
		    "gyro G (g1, g2, ... or all) error terms: bias\n"
		    "(deg/h), arw (deg/rt-h), bi (bias instability,\n"
		    "deg/h), rrw (deg/h/rt-h), ramp (deg/h/h), q (arcsec);\n"
		    "defaults: bias and arw of the paper's Table 6"),
	PO_RENAMED_OPT("gyro", "--gyro-terms (a gyro's error terms; --gyro selects gyros)"),
	PO_DOUBLE_ANY(0, "latitude", &cli.latitude, "DEG",
		      "for the Earth-rate component (default 28.2;\n"
		      "x north, y east, z up)"),
	PO_FLAG_OPT(0, "no-earth-rate", &cli.no_earth, "no Earth rate on the gyros"),
	PO_CALL_OPT(0, "gap", &cli, "GROUP:START:LEN", add_spec,
		    "samples of point GROUP (1..8) or gyro gN missing\n"
		    "from START for LEN seconds; repeatable"),
	PO_CALL_OPT(0, "dead", &cli, "CH", add_spec,
		    "channel CH (1x, 24) reads 0 counts throughout, as a\n"
		    "disconnected sensor does; repeatable"),
	PO_DOUBLE_ANY(0, "live", &cli.pace, "PACE",
		      "write in place with SWMR, flush every second of\n"
		      "data and sleep PACE seconds (a live-capture stand-in)"),
	PO_STRING_OPT(0, "candump", &cli.candump, "FILE",
		      "also (or instead) write the run as a candump log, as\n"
		      "the DAQ would send it (formats/can-protocol.md)"),
	PO_STRING_OPT(0, "dbc", &cli.dbc, "FILE",
		      "protocol for --candump (default: built-in\n"
		      "formats/ditherlab.dbc)"),
	PO_CALL_OPT(0, "iface", &cli.iface, "NAME", set_iface,
		    "interface name in the log (default can0)"),
	PO_STRING_OPT(0, "audio", &cli.audio, "FILE",
		      "also write the accelerometer data as a 24-bit\n"
		      "audio file (.wav .rf64 .w64 .caf, or .flac up to 8\n"
		      "channels); one count = one LSB, file channel = the\n"
		      "table's audio_channel"),
	PO_STRING_OPT(0, "audio-rlg", &cli.audio_rlg, "FILE",
		      "the gyro data as CSV (second,g1,g2,...), the side\n"
		      "file of an audio recording"),
	RUNINFO_OPTIONS(cli.info),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_synth_help = {
	"usage: ditherlab synth --channels TABLE [-o RUN.h5] [--candump LOG] [--audio WAV] [options]\n",
	"Generates a run: per channel tones, harmonics, broadband noise and mains\n"
	"hum; per gyro the five-term error model plus Earth rate; optional gaps.\n"
	"Seeded: the same options give a byte-identical data set.\n",
	options,
	"example:\n"
	"    ditherlab synth --channels testdata/paper-imu.channels --duration 600 \\\n"
	"        --tone all:490:0.3 --tone 1x:570.37:0.623 --noise 0.02 \\\n"
	"        --gap 3:100:0.5 --label before -o before.h5\n",
	NULL, /* no sub-commands */
};

/* --tone, --gap, --gyro-terms: kept as given, applied to the scenario */
static void add_spec(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct synth_cli *o = value;
	char *spec = (char *)arg; /* an argv string: ours to cut up */

	if (!strcmp(opt, "--tone")) {
		if (o->ntone == SYNTH_MAX_TONES)
			usage_error(cmd, "more than %d --tone options", SYNTH_MAX_TONES);
		o->tone_spec[o->ntone++] = spec;
	} else if (!strcmp(opt, "--dead")) {
		if (o->ndead == CHT_MAX_CHANNELS)
			usage_error(cmd, "more than %d --dead options", CHT_MAX_CHANNELS);
		o->dead_spec[o->ndead++] = spec;
	} else if (!strcmp(opt, "--gap")) {
		if (o->ngap == SYNTH_MAX_GAPS)
			usage_error(cmd, "more than %d --gap options", SYNTH_MAX_GAPS);
		o->gap_spec[o->ngap++] = spec;
	} else {
		if (o->ngyro == 64)
			usage_error(cmd, "too many %s options", opt);
		o->gyro_spec[o->ngyro++] = spec;
	}
}

static void set_iface(const char *cmd, const char *opt, const char *arg, void *value)
{
	if (!arg[0] || strlen(arg) >= CD_IFNAME_LEN || strpbrk(arg, " \t"))
		usage_error(cmd, "%s: '%s' is not an interface name", opt, arg);
	*(const char **)value = arg;
}

static void parse_options(struct synth_cli *o, int argc, char **argv)
{
	cli_run_info_init(&o->info);
	if (po_parse("synth", options, argc, argv))
		usage_error("synth", "unexpected argument '%s'", argv[0]);
	if (!o->channels)
		usage_error("synth", "--channels TABLE is required");
	if (!o->output && !o->candump && !o->audio && !o->audio_rlg)
		usage_error("synth", "-o RUN.h5 (or --candump, --audio, --audio-rlg) is required");
	cli_input(o->channels);
	cli_input(o->scenario);
	cli_input(o->dbc);
	cli_output(o->output, o->force, o->pace > 0 ? OF_INPLACE : OF_FILE);
	cli_output(o->candump, o->force, OF_STREAM);
	cli_output(o->audio, o->force, OF_FILE);
	cli_output(o->audio_rlg, o->force, OF_STREAM);
}

/* Scenario file first, then every command-line setting on top. */
static void build_scenario(struct synth_cli *o, const struct chantab *t, struct synth_scenario *sc)
{
	struct dl_err err = DL_ERR_INIT;

	scenario_defaults(sc);
	if (o->scenario && scenario_load(sc, t, o->scenario, &err) < 0)
		die_err(&err);
	if (o->duration > 0)
		sc->duration_s = o->duration;
	if (o->rate > 0)
		sc->sample_rate_Hz = o->rate;
	if (o->seed >= 0)
		sc->seed = (uint64_t)o->seed;
	if (o->noise >= 0)
		sc->noise_rms = o->noise;
	if (o->mains >= 0)
		sc->mains_amplitude = o->mains;
	if (o->mains_freq > 0)
		sc->mains_Hz = o->mains_freq;
	if (o->latitude != -1)
		sc->latitude_deg = o->latitude;
	if (o->no_earth)
		sc->earth_rate = false;
	for (int i = 0; i < o->ntone; i++) {
		if (sc->n_tones == SYNTH_MAX_TONES)
			usage_error("synth", "more than %d tones in all", SYNTH_MAX_TONES);
		if (scenario_parse_tone(&sc->tone[sc->n_tones++], t, o->tone_spec[i], &err) < 0)
			usage_error("synth", "%s", err.msg);
	}
	for (int i = 0; i < o->ngap; i++) {
		if (sc->n_gaps == SYNTH_MAX_GAPS)
			usage_error("synth", "more than %d gaps in all", SYNTH_MAX_GAPS);
		if (scenario_parse_gap(&sc->gap[sc->n_gaps++], t, o->gap_spec[i], &err) < 0)
			usage_error("synth", "%s", err.msg);
	}
	for (int i = 0; i < o->ndead; i++)
		if (scenario_parse_dead(sc, t, o->dead_spec[i], &err) < 0)
			usage_error("synth", "%s", err.msg);
	for (int i = 0; i < o->ngyro; i++)
		if (scenario_parse_gyro(sc, t->n_gyros, o->gyro_spec[i], &err))
			usage_error("synth", "%s", err.msg);
}

/* A fresh generator: the same scenario gives the same data, so each output
 * (run file, candump log, audio file) gets its own pass. */
static struct synth *new_synth(const struct synth_scenario *sc, const struct chantab *t)
{
	struct dl_err err = DL_ERR_INIT;
	struct synth *s = synth_create(sc, t, &err);
	if (!s)
		die_err(&err);
	return s;
}

static void write_candump(const struct synth_cli *o, const struct chantab *t,
			  const struct synth_scenario *sc)
{
	struct dl_err err = DL_ERR_INIT;
	struct enc_stats st;
	struct dbc *db = o->dbc ? dbc_load(o->dbc, &err)
				: dbc_parse(import_default_dbc, strlen(import_default_dbc),
					    "built-in DBC", &err);
	if (!db)
		die_err(&err);
	struct synth *s = new_synth(sc, t);
	int64_t start = o->info.start_given ? o->info.start_unix_ns : sc->start_unix_ns;
	if (enc_write_candump(s, t, db, o->candump, o->iface ? o->iface : "can0", start, o->force,
			      &st, &err) < 0)
		die_err(&err);
	if (st.skipped_blocks)
		warn("%s: %llu sample blocks with missing samples not sent (gaps)", o->candump,
		     (unsigned long long)st.skipped_blocks);
	if (st.trailing_rows)
		warn("%s: the last %lld rows do not fill a frame and were not sent", o->candump,
		     (long long)st.trailing_rows);
	if (!o->quiet)
		fprintf(stderr, "ditherlab: wrote %s: %llu frames\n", o->candump,
			(unsigned long long)st.frames);
	synth_destroy(s);
	dbc_destroy(db);
}

static void write_other_outputs(const struct synth_cli *o, const struct chantab *t,
				const struct synth_scenario *sc)
{
	struct dl_err err = DL_ERR_INIT;
	if (o->candump)
		write_candump(o, t, sc);
	if (o->audio) {
		struct synth *s = new_synth(sc, t);
		int64_t missing;
		if (audiowrite_synth(s, t, o->audio, o->force, &missing, &err) < 0)
			die_err(&err);
		if (missing)
			warn("%s: %lld missing samples (gaps) written as 0", o->audio,
			     (long long)missing);
		if (!o->quiet)
			fprintf(stderr, "ditherlab: wrote %s\n", o->audio);
		synth_destroy(s);
	}
	if (o->audio_rlg) {
		struct synth *s = new_synth(sc, t);
		if (audiowrite_rlg_csv(s, t, o->audio_rlg, o->force, &err) < 0)
			die_err(&err);
		synth_destroy(s);
	}
}

int cmd_synth(int argc, char **argv)
{
	struct synth_cli *o = &cli;
	struct synth_scenario *sc = dl_calloc(1, sizeof(*sc));
	struct dl_err err = DL_ERR_INIT;
	struct synth_write_opts wo = { 0 };
	struct provenance prov = { 0 };
	struct chantab *t = dl_calloc(1, sizeof(*t));
	struct synth *s;
	char hash[65], *config;

	parse_options(o, argc, argv);
	if (cht_load(t, o->channels, &err) < 0)
		die_err(&err);
	build_scenario(o, t, sc);
	if (o->audio && audiowrite_check(o->audio, t, &err) < 0)
		die_err(&err); /* before any output is written */
	s = synth_create(sc, t, &err);
	if (!s)
		die_err(&err);
	if (sha256_file(o->channels, hash, &err) < 0)
		die_err(&err);
	prov.command_line = cli_command_line();
	prov.source_kind = "synth";
	prov_add_source(&prov, o->channels, hash);
	if (!(config = scenario_config_text(o->channels, t, o->scenario, &err)))
		die_err(&err);
	prov.config_text = config;
	wo.rf_flags = (o->force ? RF_CREATE_FORCE : 0) | (o->pace > 0 ? RF_CREATE_SWMR : 0);
	wo.progress = cli_progress(o->quiet);
	wo.pace_s = o->pace > 0 ? o->pace : 0;
	if (o->output) {
		if (synth_write_run(s, o->output, &o->info, &prov, &wo, &err) < 0)
			die_err(&err);
		if (!o->quiet)
			fprintf(stderr,
				"ditherlab: wrote %s: %lld rows x %d channels at %g S/s, %lld gyro seconds\n",
				o->output, (long long)synth_total_rows(s), t->n_channels,
				synth_sample_rate(s), (long long)synth_total_seconds(s));
	}
	synth_destroy(s);
	write_other_outputs(o, t, sc);
	free(config);
	cht_release(t);
	free(t);
	free(sc);
	return EXIT_OK;
}

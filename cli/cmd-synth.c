/*
 * cmd-synth.c - `ditherlab synth`: write a synthetic run for tests, demos
 * and dry runs (sim/synth.h does the work).
 */
#include "cli.h"
#include "commands.h"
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

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char cmd_synth_usage[] =
	"usage: ditherlab synth --channels TABLE [-o RUN.h5] [--candump LOG] [--audio WAV] [options]\n"
	"\n"
	"Generates a run: per channel tones, harmonics, broadband noise and mains\n"
	"hum; per gyro the five-term error model plus Earth rate; optional gaps.\n"
	"Seeded: the same options give a byte-identical data set.\n"
	"\n"
	"    --channels FILE      channel table (formats/channel-table.md)\n"
	"    -o, --output FILE    run file to write (HDF5)\n"
	"    --scenario FILE      scenario file (formats/scenario.md); options below\n"
	"                         are applied on top of it\n"
	"    --duration S         run length in seconds (default 60)\n"
	"    --rate HZ            accelerometer rate (default: the table's)\n"
	"    --seed N             random seed (default 1)\n"
	"    --tone CH:F:A[:PH[:H2:H3...]]\n"
	"                         sinusoid on channel CH (1x, 24 or all) at F Hz,\n"
	"                         A m/s^2 peak, phase PH degrees, harmonics relative\n"
	"                         to A; repeatable\n"
	"    --noise RMS          white noise per channel, m/s^2 RMS (default 0.01)\n"
	"    --mains A            50 Hz hum of A m/s^2 peak on every channel\n"
	"    --mains-freq HZ      mains frequency (default 50)\n"
	"    --gyro G:TERM=V[,TERM=V...]\n"
	"                         gyro G (1.. or all) error terms: bias (deg/h),\n"
	"                         arw (deg/rt-h), bi (bias instability, deg/h),\n"
	"                         rrw (deg/h/rt-h), ramp (deg/h/h), q (arcsec);\n"
	"                         defaults: bias and arw of the paper's Table 6\n"
	"    --latitude DEG       for the Earth-rate component (default 28.2;\n"
	"                         x north, y east, z up)\n"
	"    --no-earth-rate      no Earth rate on the gyros\n"
	"    --gap GROUP:START:LEN  samples of point GROUP (1..8) or gyro gN missing\n"
	"                         from START for LEN seconds; repeatable\n"
	"    --live PACE          write in place with SWMR, flush every second of\n"
	"                         data and sleep PACE seconds (a live-capture stand-in)\n"
	"    --candump FILE       also (or instead) write the run as a candump log, as\n"
	"                         the DAQ would send it (formats/can-protocol.md)\n"
	"    --dbc FILE           protocol for --candump (default: built-in\n"
	"                         formats/ditherlab.dbc)\n"
	"    --iface NAME         interface name in the log (default can0)\n"
	"    --audio FILE         also write the accelerometer data as a 24-bit\n"
	"                         audio file (.wav .rf64 .w64 .caf, or .flac up to 8\n"
	"                         channels); one count = one\n"
	"                         LSB, file channel = the table's audio_channel\n"
	"    --audio-rlg FILE     the gyro data as CSV (second,g1,g2,...), the side\n"
	"                         file of an audio recording\n"
	"    --force              overwrite an existing output\n"
	"    -q, --quiet          no progress line\n"
	CLI_RUN_INFO_USAGE
	"\n"
	"example:\n"
	"    ditherlab synth --channels testdata/paper-imu.channels --duration 600 \\\n"
	"        --tone all:490:0.3 --tone 1x:570.37:0.623 --noise 0.02 \\\n"
	"        --gap 3:100:0.5 --label before -o before.h5\n";

enum {
	OPT_CHANNELS = 1,
	OPT_SCENARIO,
	OPT_DURATION,
	OPT_RATE,
	OPT_SEED,
	OPT_TONE,
	OPT_NOISE,
	OPT_MAINS,
	OPT_MAINS_FREQ,
	OPT_GYRO,
	OPT_LATITUDE,
	OPT_NO_EARTH,
	OPT_GAP,
	OPT_LIVE,
	OPT_FORCE,
	OPT_CANDUMP,
	OPT_DBC,
	OPT_IFACE,
	OPT_AUDIO,
	OPT_AUDIO_RLG,
};

static const struct option options[] = {
	{ "channels", required_argument, NULL, OPT_CHANNELS },
	{ "output", required_argument, NULL, 'o' },
	{ "scenario", required_argument, NULL, OPT_SCENARIO },
	{ "duration", required_argument, NULL, OPT_DURATION },
	{ "rate", required_argument, NULL, OPT_RATE },
	{ "seed", required_argument, NULL, OPT_SEED },
	{ "tone", required_argument, NULL, OPT_TONE },
	{ "noise", required_argument, NULL, OPT_NOISE },
	{ "mains", required_argument, NULL, OPT_MAINS },
	{ "mains-freq", required_argument, NULL, OPT_MAINS_FREQ },
	{ "gyro", required_argument, NULL, OPT_GYRO },
	{ "latitude", required_argument, NULL, OPT_LATITUDE },
	{ "no-earth-rate", no_argument, NULL, OPT_NO_EARTH },
	{ "gap", required_argument, NULL, OPT_GAP },
	{ "live", required_argument, NULL, OPT_LIVE },
	{ "force", no_argument, NULL, OPT_FORCE },
	{ "candump", required_argument, NULL, OPT_CANDUMP },
	{ "dbc", required_argument, NULL, OPT_DBC },
	{ "iface", required_argument, NULL, OPT_IFACE },
	{ "audio", required_argument, NULL, OPT_AUDIO },
	{ "audio-rlg", required_argument, NULL, OPT_AUDIO_RLG },
	{ "quiet", no_argument, NULL, 'q' },
	CLI_RUN_INFO_OPTIONS,
	{ NULL, 0, NULL, 0 },
};

/* Command-line settings are kept apart from the scenario so that they can
 * be applied after a --scenario file is read, in either option order. */
struct synth_cli {
	const char *channels, *output, *scenario;
	const char *candump, *dbc, *iface, *audio, *audio_rlg;
	struct synth_scenario over;  /* tones/gaps/gyro terms from options */
	double duration, rate, noise, mains, mains_freq, latitude, pace;
	long long seed;
	bool no_earth, force, quiet;
	bool gyro_set[CHT_MAX_GYROS][6];
	char *tone_spec[SYNTH_MAX_TONES];
	char *gap_spec[SYNTH_MAX_GAPS];
	int ntone, ngap;
	char *gyro_spec[64];
	int ngyro;
	struct rf_run_info info;
};

static void parse_options(struct synth_cli *o, int argc, char **argv)
{
	int c;

	memset(o, 0, sizeof(*o));
	o->duration = o->rate = o->noise = o->mains = o->mains_freq = o->latitude = -1;
	o->seed = -1;
	cli_run_info_init(&o->info);
	while ((c = getopt_long(argc, argv, "o:q", options, NULL)) != -1) {
		if (cli_run_info_option("synth", c, optarg, &o->info))
			continue;
		switch (c) {
		case OPT_CHANNELS: o->channels = optarg; break;
		case 'o': o->output = optarg; break;
		case OPT_SCENARIO: o->scenario = optarg; break;
		case OPT_DURATION: o->duration = cli_double("synth", "--duration", optarg); break;
		case OPT_RATE: o->rate = cli_double("synth", "--rate", optarg); break;
		case OPT_SEED: o->seed = cli_int("synth", "--seed", optarg); break;
		case OPT_NOISE: o->noise = cli_double("synth", "--noise", optarg); break;
		case OPT_MAINS: o->mains = cli_double("synth", "--mains", optarg); break;
		case OPT_MAINS_FREQ: o->mains_freq = cli_double("synth", "--mains-freq", optarg); break;
		case OPT_LATITUDE: o->latitude = cli_double("synth", "--latitude", optarg); break;
		case OPT_NO_EARTH: o->no_earth = true; break;
		case OPT_LIVE: o->pace = cli_double("synth", "--live", optarg); break;
		case OPT_FORCE: o->force = true; break;
		case OPT_CANDUMP: o->candump = optarg; break;
		case OPT_DBC: o->dbc = optarg; break;
		case OPT_IFACE:
			if (!optarg[0] || strlen(optarg) >= CD_IFNAME_LEN || strpbrk(optarg, " \t"))
				usage_error("synth", "--iface: '%s' is not an interface name", optarg);
			o->iface = optarg;
			break;
		case OPT_AUDIO: o->audio = optarg; break;
		case OPT_AUDIO_RLG: o->audio_rlg = optarg; break;
		case 'q': o->quiet = true; break;
		case OPT_TONE:
			if (o->ntone == SYNTH_MAX_TONES)
				usage_error("synth", "more than %d --tone options", SYNTH_MAX_TONES);
			o->tone_spec[o->ntone++] = optarg;
			break;
		case OPT_GAP:
			if (o->ngap == SYNTH_MAX_GAPS)
				usage_error("synth", "more than %d --gap options", SYNTH_MAX_GAPS);
			o->gap_spec[o->ngap++] = optarg;
			break;
		case OPT_GYRO:
			if (o->ngyro == 64)
				usage_error("synth", "too many --gyro options");
			o->gyro_spec[o->ngyro++] = optarg;
			break;
		default:
			usage_error("synth", "unknown option");
		}
	}
	if (optind < argc)
		usage_error("synth", "unexpected argument '%s'", argv[optind]);
	if (!o->channels)
		usage_error("synth", "--channels TABLE is required");
	if (!o->output && !o->candump && !o->audio && !o->audio_rlg)
		usage_error("synth", "-o RUN.h5 (or --candump, --audio, --audio-rlg) is required");
	if (o->duration == 0 || (o->duration < 0 && o->duration != -1))
		usage_error("synth", "--duration must be positive");
	if (o->seed < -1)
		usage_error("synth", "--seed must not be negative");
	cli_input(o->channels);
	cli_input(o->scenario);
	cli_input(o->dbc);
	cli_output(o->output, o->force, o->pace > 0 ? OF_INPLACE : OF_FILE);
	cli_output(o->candump, o->force, OF_STREAM);
	cli_output(o->audio, o->force, OF_FILE);
	cli_output(o->audio_rlg, o->force, OF_STREAM);
}

/* Scenario file first, then every command-line setting on top. */
static void build_scenario(struct synth_cli *o, const struct chantab *t,
			   struct synth_scenario *sc)
{
	struct dl_err err = DL_ERR_INIT;

	scenario_defaults(sc);
	if (o->scenario && scenario_load(sc, t, o->scenario, &err) < 0)
		die_err(&err);
	if (o->duration > 0) sc->duration_s = o->duration;
	if (o->rate > 0) sc->sample_rate_Hz = o->rate;
	if (o->seed >= 0) sc->seed = (uint64_t)o->seed;
	if (o->noise >= 0) sc->noise_rms = o->noise;
	if (o->mains >= 0) sc->mains_amplitude = o->mains;
	if (o->mains_freq > 0) sc->mains_Hz = o->mains_freq;
	if (o->latitude != -1) sc->latitude_deg = o->latitude;
	if (o->no_earth) sc->earth_rate = false;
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
		: dbc_parse(import_default_dbc, strlen(import_default_dbc), "built-in DBC", &err);
	if (!db)
		die_err(&err);
	struct synth *s = new_synth(sc, t);
	int64_t start = o->info.start_given ? o->info.start_unix_ns : sc->start_unix_ns;
	if (enc_write_candump(s, t, db, o->candump, o->iface ? o->iface : "can0", start,
			      o->force, &st, &err) < 0)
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
			warn("%s: %lld missing samples (gaps) written as 0", o->audio, (long long)missing);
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
	struct synth_cli *o = dl_calloc(1, sizeof(*o));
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
		die_err(&err);   /* before any output is written */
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
			fprintf(stderr, "ditherlab: wrote %s: %lld rows x %d channels at %g S/s, %lld gyro seconds\n",
				o->output, (long long)synth_total_rows(s), t->n_channels,
				synth_sample_rate(s), (long long)synth_total_seconds(s));
	}
	synth_destroy(s);
	write_other_outputs(o, t, sc);
	free(config);
	cht_release(t);
	free(t);
	free(sc);
	free(o);
	return EXIT_OK;
}

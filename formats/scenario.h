/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * scenario.h - what a synthetic run is made of, as a scenario file
 * (formats/scenario.md) and the --tone / --gap options give it: run
 * length, seed, rate, noise and mains, tones, per-gyro error terms, gaps.
 *
 * The reader is here with the other parsers of outside input; the
 * generator that turns a scenario into data is sim/synth.h, the gyro
 * error model sim/gyronoise.h.  Start from scenario_defaults, then
 * scenario_load and/or the option parsers add on top.
 */
#ifndef DL_SCENARIO_H
#define DL_SCENARIO_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"
#include "chantab.h"
#include "runfile.h"

/* The five IEEE Std 952/647 noise terms plus a constant bias of one gyro,
 * in the units the gyro community quotes them in (sim/gyronoise.h says
 * what each does to the Allan deviation). */
struct gyronoise_params {
	double bias_deg_h;
	double quantization_arcsec;
	double arw_deg_rt_h;
	double bias_instability_deg_h;
	double rrw_deg_h_rt_h;
	double ramp_deg_h_h;
};

#define SYNTH_MAX_TONES 512
#define SYNTH_MAX_HARMONICS 8
#define SYNTH_MAX_GAPS 64
#define SYNTH_MAX_DURATION_S (30 * 86400.0)

struct synth_tone {
	int channel; /* channel index, or -1 for every channel */
	double freq_Hz;
	double amplitude; /* peak, m/s^2 */
	double phase_rad;
	int n_harmonics; /* relative amplitudes of 2f, 3f, ... */
	double harmonic[SYNTH_MAX_HARMONICS];
	const char *file; /* scenario file and line of freq_Hz, for */
	int line;         /* errors; NULL / 0 for a --tone option */
};

struct synth_gap {
	int32_t group; /* point 1..n, or RF_GROUP_GYRO_BASE + g */
	double start_s;
	double length_s;
	const char *file; /* scenario file and line of start_s, for */
	int line;         /* errors; NULL / 0 for a --gap option */
};

struct synth_scenario {
	double duration_s;
	uint64_t seed;
	double sample_rate_Hz;  /* 0: the channel table's */
	double noise_rms;       /* white noise per channel, m/s^2 RMS */
	double mains_amplitude; /* m/s^2 peak on every channel, 0 = off */
	double mains_Hz;        /* 50 */
	double latitude_deg;    /* Earth rate: x north, y east, z up */
	bool earth_rate;
	int n_tones;
	struct synth_tone tone[SYNTH_MAX_TONES];
	struct gyronoise_params gyro[CHT_MAX_GYROS];
	int n_gaps;
	struct synth_gap gap[SYNTH_MAX_GAPS];
	int64_t start_unix_ns; /* 0: a fixed epoch, for reproducibility */
	/* Channels that read 0 counts throughout: a disconnected or dead
	 * sensor, for the checks that must flag one (ditherlab monitor). */
	bool dead[CHT_MAX_CHANNELS];
};

/* Defaults: 60 s, seed 1, no tones, noise 0.01 m/s^2, gyros per the paper's
 * Table 6 (bias, ARW), latitude 28.2 deg with Earth rate on.  Cannot fail. */
void scenario_defaults(struct synth_scenario *sc);

/* Reads scenario keys from an INI file on top of what sc holds; `t` names
 * channels.  Errors name FILE:LINE.  Returns 0 / on error a DL_E* code. */
int scenario_load(struct synth_scenario *sc, const struct chantab *t, const char *path,
		  struct dl_err *err);

/* Parses a --tone spec "CH:FREQ:AMP[:PHASE_DEG[:H2[:H3...]]]", CH = "1x",
 * a channel index, or "all".  Returns 0 / on error DL_EINVAL. */
int scenario_parse_tone(struct synth_tone *tone, const struct chantab *t, const char *spec,
			struct dl_err *err);

/* Parses a --dead spec "CH" (a channel name such as 1x, or a 1-based
 * channel index) and marks that channel dead.  Returns 0 / on error
 * DL_EINVAL. */
int scenario_parse_dead(struct synth_scenario *sc, const struct chantab *t, const char *spec,
			struct dl_err *err);

/* Parses a --gap spec "GROUP:START_S:LENGTH_S", GROUP = point number or
 * "g1".."gN".  Returns 0 / on error DL_EINVAL. */
int scenario_parse_gap(struct synth_gap *gap, const struct chantab *t, const char *spec,
		       struct dl_err *err);

/*
 * What a synthetic run was made from, for its /provenance/config_text:
 * the channel table at channels_path as read (t->text) and, when
 * scenario_path is not NULL, the scenario file as it is on disk.
 * Returns the text (caller frees) / NULL with the detail in err.
 */
char *scenario_config_text(const char *channels_path, const struct chantab *t,
			   const char *scenario_path, struct dl_err *err);

/*
 * Applies a --gyro-terms spec "G:TERM=V[,TERM=V...]" to sc's gyros: G is
 * g1..gN (the gyro selector of every command) or "all", TERM a short name of the scenario file's [gyro N] keys
 * (bias, arw, bi, rrw, ramp, q: one table serves both).  Returns 0 / on
 * error DL_EINVAL (terms before the bad one are applied).
 */
int scenario_parse_gyro(struct synth_scenario *sc, int ngyros, const char *spec,
			struct dl_err *err);

#endif

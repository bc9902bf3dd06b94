/*
 * synth.h - synthetic test runs: what `ditherlab synth` writes, and the
 * signal source the importers' round-trip tests and the demo start from.
 *
 * A scenario (INI file, documented in formats/scenario.md, and/or command
 * line options) gives per-channel tones (frequency, amplitude in m/s^2,
 * phase, harmonics), broadband noise, optional mains hum, per-gyro rate
 * errors (gyronoise.h) plus the Earth-rate component on the gyro's axis,
 * and optional gaps.  The generator is a handle:
 *     synth_create -> synth_accel_block (rows in order) / synth_rlg
 *                  -> synth_destroy
 * Output depends only on the scenario, the channel table and the seed, not
 * on the block sizes asked for.  Values are raw counts exactly as a 24-bit
 * DAQ would deliver them through the channel table's conversion.
 */
#ifndef DL_SYNTH_H
#define DL_SYNTH_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"
#include "../formats/chantab.h"
#include "../formats/runfile.h"
#include "gyronoise.h"

#define SYNTH_MAX_TONES 512
#define SYNTH_MAX_HARMONICS 8
#define SYNTH_MAX_GAPS 64
#define SYNTH_MAX_DURATION_S (30 * 86400.0)

struct synth_tone {
	int channel;                /* channel index, or -1 for every channel */
	double freq_Hz;
	double amplitude;           /* peak, m/s^2 */
	double phase_rad;
	int n_harmonics;            /* relative amplitudes of 2f, 3f, ... */
	double harmonic[SYNTH_MAX_HARMONICS];
	const char *file;           /* scenario file and line of freq_Hz, for */
	int line;                   /* errors; NULL / 0 for a --tone option */
};

struct synth_gap {
	int32_t group;              /* point 1..n, or RF_GROUP_GYRO_BASE + g */
	double start_s;
	double length_s;
	const char *file;           /* scenario file and line of start_s, for */
	int line;                   /* errors; NULL / 0 for a --gap option */
};

struct synth_scenario {
	double duration_s;
	uint64_t seed;
	double sample_rate_Hz;      /* 0: the channel table's */
	double noise_rms;           /* white noise per channel, m/s^2 RMS */
	double mains_amplitude;     /* m/s^2 peak on every channel, 0 = off */
	double mains_Hz;            /* 50 */
	double latitude_deg;        /* Earth rate: x north, y east, z up */
	bool earth_rate;
	int n_tones;
	struct synth_tone tone[SYNTH_MAX_TONES];
	struct gyronoise_params gyro[CHT_MAX_GYROS];
	int n_gaps;
	struct synth_gap gap[SYNTH_MAX_GAPS];
	int64_t start_unix_ns;      /* 0: a fixed epoch, for reproducibility */
};

/* Defaults: 60 s, seed 1, no tones, noise 0.01 m/s^2, gyros per the paper's
 * Table 6 (bias, ARW), latitude 28.2 deg with Earth rate on.  Cannot fail. */
void synth_scenario_defaults(struct synth_scenario *sc);

/* Reads scenario keys from an INI file on top of what sc holds; `t` names
 * channels.  Errors name FILE:LINE.  Returns 0 / on error a DL_E* code. */
int synth_scenario_load(struct synth_scenario *sc, const struct chantab *t,
			const char *path, struct dl_err *err);

/* Parses a --tone spec "CH:FREQ:AMP[:PHASE_DEG[:H2[:H3...]]]", CH = "1x",
 * a channel index, or "all".  Returns 0 / on error DL_EINVAL. */
int synth_parse_tone(struct synth_tone *tone, const struct chantab *t,
		     const char *spec, struct dl_err *err);

/* Parses a --gap spec "GROUP:START_S:LENGTH_S", GROUP = point number or
 * "g1".."gN".  Returns 0 / on error DL_EINVAL. */
int synth_parse_gap(struct synth_gap *gap, const struct chantab *t,
		    const char *spec, struct dl_err *err);

struct synth;

struct synth *synth_create(const struct synth_scenario *sc,
			   const struct chantab *t, struct dl_err *err);
void synth_destroy(struct synth *s);

int64_t synth_total_rows(const struct synth *s);
int64_t synth_total_seconds(const struct synth *s);
double synth_sample_rate(const struct synth *s);

/* The next `n` rows (n_channels counts each, row-major); rows inside gaps
 * hold RF_MISSING.  Must be called for consecutive rows from 0.  Returns
 * the number of rows produced (0 at the end). */
size_t synth_accel_block(struct synth *s, size_t n, int32_t *rows);

/* Gyro data for every second: counts[n_seconds][n_gyros] and valid (0 in
 * gaps).  Returns 0 / on error a DL_E* code. */
int synth_rlg(struct synth *s, int32_t *counts, uint8_t *valid,
	      struct dl_err *err);

/* True if point group `group` misses row `row` (or gyro second). */
bool synth_in_gap(const struct synth *s, int32_t group, int64_t index);

struct synth_write_opts {
	unsigned rf_flags;   /* RF_CREATE_FORCE, RF_CREATE_SWMR */
	bool quiet;          /* no progress line */
	double pace_s;       /* > 0: flush after every second of data and
			      * sleep this long, like a live capture */
};

/* Writes the whole synthetic run as a run file (gaps recorded, expected
 * lengths set).  Returns 0 / on error a DL_E* code. */
int synth_write_run(struct synth *s, const char *path,
		    const struct rf_run_info *info,
		    const struct provenance *prov,
		    const struct synth_write_opts *opt, struct dl_err *err);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * synth.h - synthetic test runs: what `ditherlab synth` writes, and the
 * signal source the importers' round-trip tests and the demo start from.
 *
 * A scenario (formats/scenario.h: an INI file, documented in
 * formats/scenario.md, and/or command line options) gives per-channel tones (frequency, amplitude in m/s^2,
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

struct dl_progress; /* common/progress.h */
#include "../formats/chantab.h"
#include "../formats/runfile.h"
#include "../formats/scenario.h"
#include "gyronoise.h"

struct synth;

struct synth *synth_create(const struct synth_scenario *sc, const struct chantab *t,
			   struct dl_err *err);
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
int synth_rlg(struct synth *s, int32_t *counts, uint8_t *valid, struct dl_err *err);

/* True if point group `group` misses row `row` (or gyro second). */
bool synth_in_gap(const struct synth *s, int32_t group, int64_t index);

struct synth_write_opts {
	unsigned rf_flags;                  /* RF_CREATE_FORCE, RF_CREATE_SWMR */
	const struct dl_progress *progress; /* NULL: no reports */
	double pace_s;                      /* > 0: flush after every second of data and
			      * sleep this long, like a live capture */
};

/* Writes the whole synthetic run as a run file (gaps recorded, expected
 * lengths set).  Returns 0 / on error a DL_E* code. */
int synth_write_run(struct synth *s, const char *path, const struct rf_run_info *info,
		    const struct provenance *prov, const struct synth_write_opts *opt,
		    struct dl_err *err);

#endif

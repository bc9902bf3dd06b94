/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * audiowrite.h - writing synthetic runs as multichannel audio files (what
 * a 24-bit multichannel recorder produces), plus the per-second RLG CSV
 * side file (formats/rlgcsv.h).  The importer is import_audio() in
 * acquire/import.h.
 */
#ifndef DL_AUDIOWRITE_H
#define DL_AUDIOWRITE_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"
#include "../formats/chantab.h"
#include "synth.h"

/*
 * Writes the accelerometer rows of s as 24-bit PCM: file channel
 * audio_channel-1 holds the channel's counts (a count is one 24-bit LSB).
 * Format by extension: .wav (WAVE_FORMAT_EXTENSIBLE above 2 channels),
 * .rf64, .w64, .caf, .flac (FLAC allows at most 8 channels: more is an
 * error before anything is written).  Missing samples
 * are written as 0 and counted in *missing.  Consumes the synth's rows.
 * Returns 0 / on error a DL_E* code (no file left under `path`).
 */
int audiowrite_synth(struct synth *s, const struct chantab *t, const char *path, bool force,
		     int64_t *missing, struct dl_err *err);

/* Whether audiowrite_synth can write `path` for table t (a known
 * extension; FLAC only up to 8 channels), so a caller can refuse before
 * it writes anything.  Returns 0 / DL_EUSAGE (unknown extension) or
 * DL_EINVAL (more channels than FLAC holds) with detail. */
int audiowrite_check(const char *path, const struct chantab *t, struct dl_err *err);

/* Writes the synth's gyro counts as "second,g1,g2,..." CSV (empty field =
 * missing second).  Returns 0 / on error a DL_E* code. */
int audiowrite_rlg_csv(struct synth *s, const struct chantab *t, const char *path, bool force,
		       struct dl_err *err);

#endif

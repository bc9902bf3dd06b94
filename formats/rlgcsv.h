/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * rlgcsv.h - the RLG side file of an audio recording: per-second gyro
 * counts as "second,g1,g2,..." CSV, one line per second, an empty field
 * for a second a gyro missed (what `ditherlab synth --audio-rlg` writes,
 * sim/audiowrite.h, and `acquire --from rec.wav --rlg rec-rlg.csv` reads).
 *
 * The parser only parses: every count it finds goes to a callback, so the
 * importer (acquire/audio.c) decides what to store and what to reject.
 */
#ifndef DL_RLGCSV_H
#define DL_RLGCSV_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"

/* One count: gyro `gyro` (0-based) in second `second` (>= 0), read from
 * line `line` of the file, whose text is `text`.  Returns 0 to go on, or a
 * DL_E* code (with err set) that ends the read with it. */
typedef int (*rlgcsv_fn)(void *user, int64_t second, int gyro, int32_t count, int64_t line,
			 const char *text, struct dl_err *err);

/*
 * Reads `path`: a header "second" and n_gyros column names, then
 * "SECOND,COUNT,..." rows; blank lines and '#' comments are skipped.
 * Calls fn for every count present.  Returns 0 / on error a DL_E* code
 * with "FILE:LINE: problem" (a file without a single row is an error).
 */
int rlgcsv_read(const char *path, int n_gyros, rlgcsv_fn fn, void *user, struct dl_err *err);

/* Whether a side file's name says it is this CSV (".csv"; anything else
 * is read as a candump log). */
bool rlgcsv_named(const char *path);

#endif

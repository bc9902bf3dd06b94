/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * encode.h - the DAQ side of the protocol: a run turned into the CAN
 * frames the front end would send, written as a candump log.  Used by
 * `ditherlab synth --candump` (and later by the live simulator).
 *
 * Timing, as a DAQ does it: a sample block is sent when its last sample is
 * complete, time stamp = start + (first + n) / rate; gyro datum k when
 * second k is over, at start + (k + 1) s, before the blocks of that
 * instant.  Blocks holding a missing sample are not sent (the DAQ lost
 * them), so gaps survive the trip as gaps.  Trailing rows that do not fill
 * a block are not sent either.
 */
#ifndef DL_ENCODE_H
#define DL_ENCODE_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"
#include "../formats/chantab.h"
#include "../formats/dbc.h"
#include "synth.h"

struct enc_stats {
	uint64_t frames;         /* lines written */
	uint64_t skipped_blocks; /* blocks with missing samples, not sent */
	int64_t trailing_rows;   /* rows after the last full block, not sent */
};

/*
 * Writes all of synth s (rows and gyro seconds) as a candump log on
 * interface `iface`, sample 0 at start_unix_ns.  Consumes the synth's
 * rows.  Returns 0 / on error a DL_E* code (no file left under `path`).
 */
int enc_write_candump(struct synth *s, const struct chantab *t, const struct dbc *db,
		      const char *path, const char *iface, int64_t start_unix_ns, bool force,
		      struct enc_stats *st, struct dl_err *err);

#endif

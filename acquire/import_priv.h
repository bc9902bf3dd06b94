/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * import_priv.h - what the candump and audio importers share inside
 * acquire/: writer setup with provenance, rejection bookkeeping, closing.
 */
#ifndef DL_IMPORT_PRIV_H
#define DL_IMPORT_PRIV_H

#include "import.h"
#include "../formats/candump.h"

struct imp {
	const struct import_opts *o;
	struct import_stats *st;
	struct rf_writer *w;
	struct decoder *d; /* for naming frames decided late; may be NULL */
	int n_examples[RF_FRAMES_NCAUSES];
	const char *file; /* the file records come from now, if not
				* o->source (an RLG side file) */
};

/* Creates the run file (start time start_ns unless the options give one).
 * Returns 0 / on error a DL_E* code. */
int imp_begin(struct imp *im, const struct import_opts *o, const char *kind, int64_t start_ns,
	      struct import_stats *st, struct dl_err *err);

/* Counts n records of `cause` (in the run file too unless `counted`, i.e.
 * the assembler did), keeps an example, and fails under --strict.
 * Returns 0 / on error a DL_E* code. */
int imp_reject(struct imp *im, enum rf_frame_cause cause, uint64_t n, int64_t line, const char *why,
	       const char *text, bool counted, struct dl_err *err);

/* The next frame of a candump log; malformed lines and DROPCOUNT lines
 * on the way are counted (imp_reject).  Returns 1 with *f, 0 at the end,
 * or a DL_E* code. */
int imp_read_frame(struct imp *im, struct cd_reader *r, struct cd_frame *f, struct dl_err *err);

/* Decodes one frame and stores it (asm_put) or counts it by cause, as
 * record number `record` (a log line, or a frame count for a socket); r is
 * the log it came from, for the text of rejected lines, or NULL (then the
 * frame is formatted as candump would log it).  Returns 0 / on error a
 * DL_E* code. */
int imp_feed_frame(struct imp *im, struct decoder *d, struct assembler *a, const struct cd_frame *f,
		   int64_t record, struct cd_reader *r, struct dec_result *res, struct dl_err *err);

/* Time of the first sample of the block in f (decoded into res, a
 * DEC_ACCEL): the frame's timestamp is taken as the moment the block's
 * last sample was complete. */
int64_t imp_block_start_ns(const struct chantab *t, const struct decoder *d,
			   const struct cd_frame *f, const struct dec_result *res);

/* Time of sample 0 and, in *base, its DAQ index, from the n frames f
 * (sample blocks among them): the base is asm_pick_base's, the time that
 * of the block with that index (imp_block_start_ns).  0 and -1 without a
 * block.  d names the streams (its unwrapping state is not touched). */
int64_t imp_pick_start(const struct import_opts *o, const struct decoder *d,
		       const struct cd_frame *f, int n, int64_t *base);

/* Finishes the assembler (may be NULL), fills the stats, closes the run
 * file under its final name.  Returns 0 / on error a DL_E* code. */
int imp_end(struct imp *im, struct assembler *a, struct dl_err *err);

#endif

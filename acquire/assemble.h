/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * assemble.h - the sample assembler: places decoded sample blocks and RLG
 * seconds by their index into run-file rows, in bounded memory.
 *
 * Blocks may arrive out of order, twice, or never.  The assembler keeps a
 * reorder window of `window_rows` rows (a ring indexed by sample index);
 * when a block lands beyond the window, the oldest rows are written to the
 * run file.  A row a stream never delivered holds RF_MISSING and becomes
 * part of a gap record (one per point of the stream).  A block is
 *     stored     - its rows were free and inside the window,
 *     duplicate  - some of its rows were already received,
 *     late       - its rows were already written (as a gap),
 *     malformed  - its index jumps more than max_jump_rows past the newest,
 *                  lies outside 0..2^52, or is an outlier (below).
 * Row 0 is the base: given by the caller (asm_fix_base, from asm_pick_base
 * over the first blocks: the smallest index that is not isolated), or else
 * the smallest index seen before the window first fills.
 * A frame more than a window ahead of everything seen is held: if
 * JUMP_CONFIRM frames land near each other there, the stream jumped (a
 * long outage) and they are placed; if the stream goes on without it, it
 * was a stray and is counted malformed (an outlier).  Such late decisions
 * are counted in the run file and reported through asm_next_resolved.
 * With a base, RLG row 0 is the interval holding sample `base`, and every
 * interval that ended by the last sample is a row, stored or a gap.
 * Memory is O(window), independent of the run length; the same code serves
 * a live capture.  RLG seconds go through a second, smaller window.
 */
#ifndef DL_ASSEMBLE_H
#define DL_ASSEMBLE_H

#include <stdint.h>
#include "../common/dl.h"
#include "../formats/runfile.h"
#include "../formats/candecode.h"

struct asm_opts {
	int64_t window_rows;    /* power of two; 0 = 32768 */
	int64_t max_jump_rows;  /* 0 = 10 minutes of samples */
	int64_t window_seconds; /* power of two; 0 = 64 */
};

struct assembler;

/* Creates an assembler writing to w (NULL: a dry run that assembles and
 * counts but writes nothing), for the streams of decoder d (NULL: RLG
 * seconds only).  Cannot fail (allocation aborts). */
struct assembler *asm_create(struct rf_writer *w, const struct chantab *t, const struct decoder *d,
			     const struct asm_opts *opts);

/* Fixes row 0 at DAQ sample index `base` (and RLG row 0 at the interval
 * holding it), before the first asm_put.  Ignores base < 0.  Cannot fail. */
void asm_fix_base(struct assembler *a, int64_t base);

/* Which of n block indices first[] is the base: the smallest that has at
 * least JUMP_CONFIRM - 1 others within the window of o (isolated indices
 * are strays); the smallest of all if every one is isolated; -1 if n = 0.
 * Returns its position in first[]. */
int asm_pick_base(const struct asm_opts *o, const int64_t *first, int n);

/* Frees an assembler (without flushing).  Accepts NULL.  Cannot fail. */
void asm_destroy(struct assembler *a);

/*
 * Takes a DEC_ACCEL or DEC_RLG result.  *cause says what became of it
 * (RF_FRAMES_STORED, _DUPLICATE, _LATE, _MALFORMED); the frame is counted
 * in the run file under that cause.  Returns 0 / on error (writing the run
 * file failed) a DL_E* code.
 */
int asm_put(struct assembler *a, const struct dec_result *r, enum rf_frame_cause *cause,
	    struct dl_err *err);

/* *cause of a frame held far ahead: not counted yet; its fate comes later
 * through asm_next_resolved. */
#define ASM_HELD RF_FRAMES_NCAUSES

/* asm_put with the caller's record number (log line, frame count), kept
 * for a held frame; only this one holds frames far ahead (asm_put places
 * them at once), so *cause may be ASM_HELD. */
int asm_put_rec(struct assembler *a, const struct dec_result *r, int64_t record,
		enum rf_frame_cause *cause, struct dl_err *err);

/* Why the last asm_put's frame was malformed (e.g. "jumps too far ahead");
 * "" otherwise.  Cannot fail. */
const char *asm_reason(const struct assembler *a);

/* A held frame whose fate was decided later (counted in the run file
 * already), oldest first; NULL when there is none left. */
struct asm_resolved {
	int64_t record, first;
	enum rf_frame_cause cause;
	bool rlg;
	int slot;           /* stream, or gyro */
	const char *reason; /* as asm_reason */
};
const struct asm_resolved *asm_next_resolved(struct assembler *a);

/* Writes every row of the windows that all slots have received, from the
 * oldest on (the complete prefix): a live capture calls it before each
 * flush, so a crash loses only what came since, unless a block is still
 * missing (then rows after it wait until it comes or the window passes).
 * Returns 0 / on error a DL_E* code. */
int asm_flush_ready(struct assembler *a, struct dl_err *err);

/* Writes every row and second still in the windows and closes open gaps.
 * Returns 0 / on error a DL_E* code. */
int asm_finish(struct assembler *a, struct dl_err *err);

/* Gap records written so far and the samples they cover: accelerometer
 * (per point, so a 2-point stream counts twice) and RLG.  Cannot fail. */
void asm_gap_totals(const struct assembler *a, int64_t *acc_gaps, int64_t *acc_missing,
		    int64_t *rlg_gaps, int64_t *rlg_missing);

/* Rows and RLG seconds written (or, in a dry run, passed) so far.
 * Cannot fail. */
void asm_lengths(const struct assembler *a, int64_t *rows, int64_t *seconds);

/* Rows up to the newest sample received, the window included (what the
 * file will hold once asm_finish has written the window).  Cannot fail. */
int64_t asm_rows_received(const struct assembler *a);

/* DAQ sample index of row 0 (-1 while not yet known). */
int64_t asm_base_index(const struct assembler *a);

/* Overload/fault status bits seen (OR of all stored status words). */
uint32_t asm_status_seen(const struct assembler *a);

#endif

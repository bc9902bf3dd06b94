/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * candecode.h - the frame decoder: CAN frames in, accelerometer sample blocks
 * and RLG seconds out, as the DBC file and the channel table describe them.
 *
 * The mapping is built once (dec_create, the "plan"): each channel's
 * `signal` names either one DBC signal (one sample per frame) or a series
 * S_0, S_1, ... S_{N-1} (N consecutive samples per frame).  The message
 * carrying them is a "stream"; it must have a sample-index signal (DBC
 * attribute DitherlabRole = "sample_index", or a name ending in
 * _SAMPLE_INDEX) and may have a status word (role "status" or _STATUS).
 * All channels of one measuring point live in one stream.  A gyro's signal
 * (RLG<g>_ANGLE by default) lives in a message with a second index (role
 * "second_index" or a name ending in _SECOND).  formats/can-protocol.md
 * documents this for labs with their own DBC.
 *
 * dec_frame() then classifies each frame and extracts its values.  The
 * decoder is the same for the offline importer and a live capture: it
 * only sees struct cd_frame.  Wrapping 32-bit indices are unwrapped per
 * stream, so the decoder keeps a little state (one instance per source).
 */
#ifndef DL_DECODE_H
#define DL_DECODE_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"
#include "candump.h"
#include "chantab.h"
#include "dbc.h"

#define DEC_MAX_SAMPLES 64 /* samples per channel per frame */
#define DEC_MAX_VALUES 512 /* samples of all channels in one frame */

/* One accelerometer stream (a DBC message carrying channel samples). */
struct dec_stream {
	const struct dbc_message *msg;
	const struct dbc_signal *index_sig;
	const struct dbc_signal *status_sig; /* may be NULL */
	int n_samples;                       /* samples per channel in one frame */
	int n_ch;                            /* channels carried */
	int ch[CHT_MAX_CHANNELS];            /* their channel indices */
	int n_points;
	int points[CHT_MAX_POINTS]; /* measuring points carried (1-based) */
	/* sig[c * n_samples + k]: sample k of the stream's channel c */
	const struct dbc_signal **sig;
	/* the same signals compiled, in dec_result.values order (k * n_ch + c) */
	struct dbc_fast_signal *fast;
};

struct dec_gyro {
	const struct dbc_message *msg;
	const struct dbc_signal *second_sig;
	const struct dbc_signal *angle_sig;
};

enum dec_kind {
	DEC_ACCEL = 1,   /* a sample block: stream, first, values */
	DEC_RLG,         /* a gyro second: gyro, first, angle */
	DEC_UNKNOWN,     /* ID not used by the channel table */
	DEC_MALFORMED,   /* known ID, wrong length/type; why says so */
	DEC_ERROR_FRAME, /* CAN error frame */
};

struct dec_result {
	enum dec_kind kind;
	int stream;                     /* DEC_ACCEL */
	int gyro;                       /* DEC_RLG, 0-based */
	int64_t first;                  /* unwrapped sample index / second index */
	uint32_t status;                /* status word, 0 if none */
	int32_t angle;                  /* DEC_RLG */
	int32_t values[DEC_MAX_VALUES]; /* [k * n_ch + c], sample-major */
	char why[96];                   /* DEC_MALFORMED */
};

struct decoder;

/*
 * Builds the mapping of every channel and gyro of `t` onto `db`.  Both must
 * outlive the decoder.  NULL with detail in err when a signal is missing,
 * split, too wide for 32-bit counts, a float, or a stream lacks its index.
 */
struct decoder *dec_create(const struct dbc *db, const struct chantab *t, struct dl_err *err);

/* Frees a decoder.  Accepts NULL.  Cannot fail. */
void dec_destroy(struct decoder *d);

int dec_n_streams(const struct decoder *d);
const struct dec_stream *dec_stream(const struct decoder *d, int i);

/* The message carrying gyro g (0-based), or NULL if g has none. */
const struct dec_gyro *dec_gyro(const struct decoder *d, int g);

/* Stream index carrying measuring point p (1-based). */
int dec_stream_of_point(const struct decoder *d, int point);

/* Classifies a frame and decodes it into *r.  Returns r->kind.  Cannot
 * fail. */
enum dec_kind dec_frame(struct decoder *d, const struct cd_frame *f, struct dec_result *r);

/*
 * The inverse, for encoders: fills `f` (id, flags, len, data; not the
 * timestamp or interface) with stream s's frame holding samples
 * [first, first + n_samples) given as values[k * n_ch + c].  Cannot fail.
 */
void dec_encode_accel(const struct decoder *d, int s, int64_t first, uint32_t status,
		      const int32_t *values, struct cd_frame *f);

/* Same for gyro g's datum of one second.  Cannot fail. */
void dec_encode_rlg(const struct decoder *d, int g, int64_t second, int32_t angle,
		    struct cd_frame *f);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * rfchunks.h - reading the accelerometer counts of a run file as raw
 * compressed chunks, to be decoded in several threads.
 *
 * Why: libhdf5 is not thread-safe, so with rf_read_counts() all inflating
 * happens on the reading thread, and for a long run that is half of the
 * work of a spectrum.  The run-file schema (formats/runfile.md) stores
 * /accel/counts as int32 in chunks of (rows_per_chunk, n_channels) with the
 * shuffle and deflate filters; rfc_read() fetches a chunk's stored bytes
 * (H5Dread_chunk, cheap) on the HDF5 thread and rfc_decode() - inflating
 * (libdeflate, zlib format, Adler-32 checked) and byte shuffling, safe in
 * any thread with its own scratch - turns them into rows.
 *
 *     rfc_open -> rfc_scratch_init (one per thread)
 *              -> { rfc_read (HDF5 thread) ; rfc_decode (any thread) }
 *              -> rfc_scratch_release, rfc_close
 *
 * rfc_open() returns NULL when the file's layout is anything else (other
 * filters, chunk shape, type); callers then use rf_read_counts().
 */
#ifndef DL_RFCHUNKS_H
#define DL_RFCHUNKS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

struct rfc;

/* Opens /accel/counts of the run file `path` (read-only) if it has the
 * layout described above; NULL otherwise (no error: use rf_read_counts). */
struct rfc *rfc_open(const char *path);
void rfc_close(struct rfc *c); /* accepts NULL */

size_t rfc_chunk_rows(const struct rfc *c);
int rfc_channels(const struct rfc *c);

/* A chunk's stored bytes.  buf is grown as needed (realloc) and owned by
 * the caller.  Returns 0 / -1 (chunk not stored, read error). */
struct rfc_raw {
	void *buf;
	size_t cap;
	size_t size;
	uint32_t filter_mask; /* bit i set: filter i was skipped */
};
int rfc_read(struct rfc *c, int64_t chunk, struct rfc_raw *raw);

/* What one decoding thread needs: an output buffer of one chunk and an
 * inflater. */
struct rfc_scratch {
	unsigned char *buf;
	size_t size;
	struct libdeflate_decompressor *inflater;
};

/* Prepares a scratch for chunks of chunk_rows x channels int32.  Returns
 * 0 / -1 (out of memory).  rfc_scratch_release accepts a zeroed one. */
int rfc_scratch_init(struct rfc_scratch *s, size_t chunk_rows, int channels);
void rfc_scratch_release(struct rfc_scratch *s);

/* Decodes a chunk into rows[rfc_chunk_rows][channels] (host int32).
 * Thread-safe with a scratch per thread.  Returns 0 / -1 for corrupt
 * data. */
int rfc_decode(const struct rfc *c, const struct rfc_raw *raw, int32_t *rows,
	       struct rfc_scratch *scratch);

/* The layout rfc_decode() assumes, for decoding without a file (tests,
 * fuzzing): chunk shape, and whether shuffle precedes deflate. */
struct rfc_layout {
	size_t chunk_rows;
	int channels;
	bool shuffle;
	int deflate_index; /* position of deflate in the pipeline */
};

/* rfc_decode() for an explicit layout.  Thread-safe.  Returns 0 / -1. */
int rfc_decode_layout(const struct rfc_layout *l, const struct rfc_raw *raw, int32_t *rows,
		      struct rfc_scratch *scratch);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * chunkpack.h - compresses run-file sample chunks on worker threads.
 *
 * Deflate is most of the cost of writing a run file (the candump import
 * spends three quarters of its time in it), and libhdf5 filters chunks one
 * at a time on the calling thread.  So the writer applies the two filters
 * of the schema itself, shuffle then deflate (zlib format, exactly what
 * HDF5's own filters produce and every reader undoes), on a small pool of
 * threads, with libdeflate, and hands finished chunks to H5Dwrite_chunk in
 * order.  Only the caller's thread ever calls HDF5.
 *
 * The threads are its own, not common/workers' pool: the pool runs one
 * parallel loop and returns when it is done, while these threads compress
 * in the background as the caller goes on (a capture keeps receiving
 * frames while the last second is deflated); a chunk is collected later.
 *
 *   chunkpack_create -> chunkpack_slot (fill it) -> chunkpack_submit ...
 *   chunkpack_done (in submission order) -> chunkpack_release ...
 *   chunkpack_destroy
 */
#ifndef DL_CHUNKPACK_H
#define DL_CHUNKPACK_H

#include <stddef.h>
#include <stdint.h>

struct chunkpack;

/* A finished chunk: the compressed bytes of chunk number `index`. */
struct chunkpack_result {
	int64_t index;
	const void *data;
	size_t size;
};

/* A pool for chunks of `chunk_bytes` bytes of `elem_size`-byte elements,
 * compressed at deflate `level` by `nthreads` threads (0: one per core, at
 * most 4).  NULL if threads cannot be started. */
struct chunkpack *chunkpack_create(size_t chunk_bytes, size_t elem_size, int level, int nthreads);

/* A free chunk buffer to fill (chunk_bytes long); blocks while every slot
 * is busy and finished chunks wait to be collected (then returns NULL: the
 * caller must collect with chunkpack_done first). */
void *chunkpack_slot(struct chunkpack *p);

/* Queues the slot last returned by chunkpack_slot as chunk `index`. */
void chunkpack_submit(struct chunkpack *p, int64_t index);

/* The oldest submitted chunk if it is compressed (wait = 0), or once it is
 * (wait = 1; meanwhile the caller packs queued chunks itself instead of
 * sleeping, so a producer that outruns the threads lends them its core).
 * Returns 1 with *out filled, 0 if none is ready or pending.  The data
 * stays valid until chunkpack_release. */
int chunkpack_done(struct chunkpack *p, int wait, struct chunkpack_result *out);

/* Gives the oldest collected chunk's slot back to the pool. */
void chunkpack_release(struct chunkpack *p);

/* Number of submitted chunks not yet released. */
int chunkpack_pending(const struct chunkpack *p);

/* Shuffle + deflate of one buffer on the calling thread (for the partial
 * chunk of a flush).  Returns the compressed size, or 0 if `out` (of
 * `out_size` bytes) is too small. */
size_t chunkpack_one(const void *in, size_t nbytes, size_t elem_size, int level, void *out,
		     size_t out_size);

/* Stops the threads and frees everything (pending chunks are dropped).
 * Accepts NULL. */
void chunkpack_destroy(struct chunkpack *p);

#endif

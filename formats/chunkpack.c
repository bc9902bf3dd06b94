/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * chunkpack.c - shuffle + deflate of run-file chunks on worker threads
 * (see chunkpack.h).
 *
 * A ring of slots, each owning a raw and a compressed buffer, moves through
 * FREE -> FILLING -> QUEUED -> WORKING -> DONE -> (collected) -> FREE.  The
 * writer fills and collects in ring order, so chunks reach the file in the
 * order they were appended whatever order the threads finish them in.
 */
#include "chunkpack.h"
#include "../common/byteshuffle.h"
#include "../common/dl.h"

#include <libdeflate.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define NSLOTS 8

enum slot_state { FREE, FILLING, QUEUED, WORKING, DONE };

struct slot {
	enum slot_state state;
	int64_t index;
	uint8_t *raw, *shuffled, *packed;
	size_t packed_size;
};

struct chunkpack {
	size_t chunk_bytes, elem_size, packed_cap;
	int level, nthreads;
	struct slot slot[NSLOTS];
	int head;       /* oldest submitted, not yet released */
	int tail;       /* next slot to fill */
	int count;      /* slots between head and tail */
	bool collected; /* head has been handed out by _done */
	bool stop;
	struct libdeflate_compressor *caller; /* for chunks the caller packs */
	pthread_mutex_t mu;
	pthread_cond_t work, done;
	pthread_t thread[4];
};

static void shuffle(const uint8_t *in, uint8_t *out, size_t nbytes, size_t es)
{
	size_t n = nbytes / es;

	if (es == 4) {
		shuffle4(in, n, out);
	} else {
		for (size_t b = 0; b < es; b++)
			for (size_t i = 0; i < n; i++)
				out[b * n + i] = in[i * es + b];
	}
	/* HDF5 leaves the bytes that do not fill an element unshuffled */
	memcpy(out + n * es, in + n * es, nbytes - n * es);
}

static size_t pack(struct libdeflate_compressor *c, const void *in, size_t nbytes, size_t es,
		   uint8_t *tmp, void *out, size_t out_size)
{
	shuffle(in, tmp, nbytes, es);
	return libdeflate_zlib_compress(c, tmp, nbytes, out, out_size);
}

size_t chunkpack_one(const void *in, size_t nbytes, size_t elem_size, int level, void *out,
		     size_t out_size)
{
	struct libdeflate_compressor *c = libdeflate_alloc_compressor(level);
	uint8_t *tmp = dl_malloc(nbytes);
	size_t n = c ? pack(c, in, nbytes, elem_size, tmp, out, out_size) : 0;

	free(tmp);
	if (c)
		libdeflate_free_compressor(c);
	return n;
}

/* The oldest queued slot, or NULL.  Called with the lock held. */
static struct slot *next_queued(struct chunkpack *p)
{
	for (int k = 0; k < p->count; k++) {
		struct slot *t = &p->slot[(p->head + k) % NSLOTS];
		if (t->state == QUEUED)
			return t;
	}
	return NULL;
}

/* Packs slot s with compressor c outside the lock.  Called, and returns,
 * with the lock held. */
static void pack_slot(struct chunkpack *p, struct slot *s, struct libdeflate_compressor *c)
{
	s->state = WORKING;
	pthread_mutex_unlock(&p->mu);
	s->packed_size = c ? pack(c, s->raw, p->chunk_bytes, p->elem_size, s->shuffled, s->packed,
				  p->packed_cap)
			   : 0;
	pthread_mutex_lock(&p->mu);
	s->state = DONE;
	pthread_cond_broadcast(&p->done);
}

static void *worker(void *arg)
{
	struct chunkpack *p = arg;
	struct libdeflate_compressor *c = libdeflate_alloc_compressor(p->level);

	pthread_mutex_lock(&p->mu);
	for (;;) {
		struct slot *s = next_queued(p);
		if (s)
			pack_slot(p, s, c);
		else if (p->stop)
			break;
		else
			pthread_cond_wait(&p->work, &p->mu);
	}
	pthread_mutex_unlock(&p->mu);
	if (c)
		libdeflate_free_compressor(c);
	return NULL;
}

struct chunkpack *chunkpack_create(size_t chunk_bytes, size_t elem_size, int level, int nthreads)
{
	struct chunkpack *p = dl_calloc(1, sizeof(*p));

	if (nthreads <= 0) {
		long n = sysconf(_SC_NPROCESSORS_ONLN);
		nthreads = n < 1 ? 1 : n > 4 ? 4 : (int)n;
	}
	p->chunk_bytes = chunk_bytes;
	p->elem_size = elem_size;
	p->level = level;
	/* deflate never grows data by more than a few bytes per 64 KiB */
	p->packed_cap = chunk_bytes + chunk_bytes / 64 + 1024;
	for (int i = 0; i < NSLOTS; i++) {
		p->slot[i].raw = dl_malloc(chunk_bytes);
		p->slot[i].shuffled = dl_malloc(chunk_bytes);
		p->slot[i].packed = dl_malloc(p->packed_cap);
	}
	pthread_mutex_init(&p->mu, NULL);
	pthread_cond_init(&p->work, NULL);
	pthread_cond_init(&p->done, NULL);
	p->caller = libdeflate_alloc_compressor(level);
	for (int i = 0; i < nthreads; i++) {
		if (pthread_create(&p->thread[i], NULL, worker, p) != 0)
			break;
		p->nthreads++;
	}
	if (p->nthreads == 0) {
		chunkpack_destroy(p);
		return NULL;
	}
	return p;
}

void *chunkpack_slot(struct chunkpack *p)
{
	struct slot *s;

	pthread_mutex_lock(&p->mu);
	if (p->count == NSLOTS) {
		pthread_mutex_unlock(&p->mu);
		return NULL;
	}
	s = &p->slot[p->tail];
	s->state = FILLING;
	pthread_mutex_unlock(&p->mu);
	return s->raw;
}

void chunkpack_submit(struct chunkpack *p, int64_t index)
{
	pthread_mutex_lock(&p->mu);
	p->slot[p->tail].index = index;
	p->slot[p->tail].state = QUEUED;
	p->tail = (p->tail + 1) % NSLOTS;
	p->count++;
	pthread_cond_signal(&p->work);
	pthread_mutex_unlock(&p->mu);
}

int chunkpack_done(struct chunkpack *p, int wait, struct chunkpack_result *out)
{
	struct slot *s;
	int got = 0;

	pthread_mutex_lock(&p->mu);
	if (p->count > 0 && !p->collected) {
		s = &p->slot[p->head];
		/* A caller that must wait packs queued chunks itself rather than
		 * sleep: when producing outruns the threads, all cores compress. */
		while (wait && s->state != DONE) {
			struct slot *q = p->caller ? next_queued(p) : NULL;
			if (q)
				pack_slot(p, q, p->caller);
			else
				pthread_cond_wait(&p->done, &p->mu);
		}
		if (s->state == DONE) {
			out->index = s->index;
			out->data = s->packed;
			out->size = s->packed_size;
			p->collected = true;
			got = 1;
		}
	}
	pthread_mutex_unlock(&p->mu);
	return got;
}

void chunkpack_release(struct chunkpack *p)
{
	pthread_mutex_lock(&p->mu);
	if (p->collected) {
		p->slot[p->head].state = FREE;
		p->head = (p->head + 1) % NSLOTS;
		p->count--;
		p->collected = false;
	}
	pthread_mutex_unlock(&p->mu);
}

int chunkpack_pending(const struct chunkpack *p)
{
	return p->count;
}

void chunkpack_destroy(struct chunkpack *p)
{
	if (!p)
		return;
	pthread_mutex_lock(&p->mu);
	p->stop = true;
	pthread_cond_broadcast(&p->work);
	pthread_mutex_unlock(&p->mu);
	for (int i = 0; i < p->nthreads; i++)
		pthread_join(p->thread[i], NULL);
	pthread_mutex_destroy(&p->mu);
	pthread_cond_destroy(&p->work);
	pthread_cond_destroy(&p->done);
	if (p->caller)
		libdeflate_free_compressor(p->caller);
	for (int i = 0; i < NSLOTS; i++) {
		free(p->slot[i].raw);
		free(p->slot[i].shuffled);
		free(p->slot[i].packed);
	}
	free(p);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * allan.c - the Allan-family deviations of a rate series with gaps,
 * each O(N) per tau; EDF and confidence intervals per point.  See allan.h;
 * the whole curve with noise ID and intervals (allan_compute) is
 * allan_compute.c, above the noise ID that reads the phase kept here.
 *
 * Layout: allan_create() keeps one phase array per gap-free segment, all in
 * one allocation, each starting on a cache line; it integrates the rate
 * on the caller's threads.  A deviation at averaging factor m is a sum of
 * squared phase differences over each segment (never across a gap),
 * divided by the total number of terms.  The hot kernels (OADEV / OHDEV
 * second and third differences) use 4- and 8-wide vectors with
 * independent accumulators and AVX2 / AVX-512 clones chosen at load time;
 * several factors share one pass where their loads overlap (consecutive
 * factors for "all", doubling ones for octave lists).  Parallel steps run
 * on the process's worker pool (common/workers.h).  Every sum is cut into
 * fixed pieces whatever the thread count, so no result depends on the
 * number of threads; no clone contracts multiply-adds, so the deviations
 * do not depend on the CPU either: tables are reproducible.
 */
#include "allan_priv.h"
#include "edf.h"
#include "ksum.h"
#include "../common/workers.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

struct segment {
	size_t first; /* index of the first sample in the input */
	size_t n;     /* samples; the phase has n + 1 points */
	size_t off;   /* offset of the phase in a->x */
};

struct allan {
	struct allan_info info;
	struct segment *seg;
	double *x;
	void *xbuf; /* the allocation x lies in */
};

static const char *const dev_names[ALLAN_NDEV] = { "adev", "oadev", "mdev",  "tdev",
						   "hdev", "ohdev", "totdev" };

const char *allan_dev_name(enum allan_dev dev)
{
	return (unsigned)dev < ALLAN_NDEV ? dev_names[dev] : "?";
}

int allan_dev_parse(const char *name)
{
	for (int i = 0; i < ALLAN_NDEV; i++)
		if (!strcmp(name, dev_names[i]))
			return i;
	return -1;
}

/*
 * The phase arrays start on cache lines (X_ALIGN doubles): the kernels'
 * shifted vector loads at factors that are multiples of X_ALIGN then never
 * straddle two lines, which halves their cost.  The line is found inside a
 * plain allocation (not posix_memalign, whose larger internal request
 * never fits the hole the previous handle left, so every allan_create would
 * touch fresh pages).  Large arrays get transparent huge pages where the
 * kernel offers them: on the lab's virtual machines a 4 KiB page fault
 * costs ~10 us, so touching 80 MB of fresh memory would otherwise cost
 * more than the statistics.
 */
#define X_ALIGN 8

static double *big_alloc(size_t n, void **base)
{
	const size_t line = X_ALIGN * sizeof(double), huge = 2u << 20;
	size_t bytes = n * sizeof(double);
	void *p = NULL;

	if (bytes >= (64u << 20) && posix_memalign(&p, huge, bytes) == 0) {
		madvise(p, bytes, MADV_HUGEPAGE);
		*base = p;
		return p;
	}
	*base = dl_malloc(bytes + line);
	return (double *)(((uintptr_t)*base + line - 1) & ~(uintptr_t)(line - 1));
}

/* ---- threads ---- */

/* A parallel for over [0, n) in pieces of `step` indices. */
struct ranges {
	void (*fn)(void *ctx, size_t lo, size_t hi);
	void *ctx;
	size_t n, step;
	size_t next; /* atomic */
};

static void ranges_worker(void *arg)
{
	struct ranges *r = arg;
	size_t lo;

	while ((lo = __atomic_fetch_add(&r->next, r->step, __ATOMIC_RELAXED)) < r->n)
		r->fn(r->ctx, lo, lo + r->step < r->n ? lo + r->step : r->n);
}

static void run_ranges(void (*fn)(void *, size_t, size_t), void *ctx, size_t n, size_t step,
		       int threads)
{
	struct ranges r = { fn, ctx, n, step, 0 };
	size_t pieces = (n + step - 1) / step;

	workers_run(ranges_worker, &r, (size_t)threads < pieces ? threads : (int)pieces);
}

/* ---- allan_create: segments, mean, phase ---- */

#define SCAN_BLOCK 256
#define PHASE_BLOCK 64
#define OPEN_PIECE (1u << 16) /* samples per work item of allan_create */

struct scan {
	struct ksum sum;
	size_t run;
	size_t cap;
};

static void seg_start(struct allan *a, struct scan *sc, size_t i)
{
	if (a->info.n_segments == sc->cap) {
		sc->cap = sc->cap ? 2 * sc->cap : 16;
		a->seg = dl_realloc(a->seg, sc->cap * sizeof *a->seg);
	}
	a->seg[a->info.n_segments++] = (struct segment){ .first = i };
}

/* One sample at a time: the path for blocks that hold a gap. */
static int scan_scalar(struct allan *a, struct scan *sc, const double *rate, size_t i0, size_t i1,
		       struct dl_err *err)
{
	for (size_t i = i0; i < i1; i++) {
		if (isinf(rate[i]))
			return dl_fail(err, DL_EINVAL, "sample %zu is infinite", i);
		if (isnan(rate[i])) {
			sc->run = 0;
			continue;
		}
		if (sc->run++ == 0)
			seg_start(a, sc, i);
		a->seg[a->info.n_segments - 1].n++;
		ksum_add(&sc->sum, rate[i]);
	}
	return 0;
}

struct block_sums {
	const double *rate;
	size_t n;
	double *bs;
};

/* plain sums of the blocks [lo, hi) of SCAN_BLOCK samples */
static void block_sums(void *ctx, size_t lo, size_t hi)
{
	const struct block_sums *c = ctx;

	for (size_t k = lo; k < hi; k++) {
		size_t b = k * SCAN_BLOCK, e = b + SCAN_BLOCK < c->n ? b + SCAN_BLOCK : c->n;

		c->bs[k] = sum4(c->rate + b, e - b);
	}
}

/* Finds the gap-free segments and the mean.  The block sums are taken in
 * parallel; then, in order, whole blocks without a gap take the fast
 * path (one compensated add of the block sum), blocks with one are
 * scanned sample by sample. */
static int scan_segments(struct allan *a, const double *rate, size_t n, int threads,
			 struct dl_err *err)
{
	struct scan sc = { { 0, 0 }, 0, 0 };
	size_t nb = (n + SCAN_BLOCK - 1) / SCAN_BLOCK;
	struct block_sums c = { rate, n, dl_malloc((nb ? nb : 1) * sizeof *c.bs) };
	int rc = 0;

	run_ranges(block_sums, &c, nb, OPEN_PIECE / SCAN_BLOCK, threads);
	for (size_t k = 0; k < nb && !rc; k++) {
		size_t b = k * SCAN_BLOCK, e = b + SCAN_BLOCK < n ? b + SCAN_BLOCK : n;

		if (!isfinite(c.bs[k])) {
			rc = scan_scalar(a, &sc, rate, b, e, err);
			continue;
		}
		if (sc.run == 0)
			seg_start(a, &sc, b);
		sc.run += e - b;
		a->seg[a->info.n_segments - 1].n += e - b;
		ksum_add(&sc.sum, c.bs[k]);
	}
	free(c.bs);
	for (size_t s = 0; s < a->info.n_segments; s++) {
		a->info.n_valid += a->seg[s].n;
		if (a->seg[s].n > a->info.longest)
			a->info.longest = a->seg[s].n;
	}
	if (a->info.n_valid)
		a->info.mean = ksum_value(&sc.sum) / a->info.n_valid;
	return rc;
}

/*
 * Phase of each segment: x[0] = 0, x[k] = tau0 sum_{j<k} (r_j - mean).
 * Two levels: plain sums inside blocks of PHASE_BLOCK samples on top of
 * compensated offsets, so rounding does not build up with N.  The blocks
 * are grouped in fixed pieces of OPEN_PIECE samples; a block's offset is
 * the compensated sum of the pieces before it in its segment plus that
 * of the blocks before it in its piece, so the result does not depend on
 * who computes what.  A running sum is one chain of dependent adds, and
 * doing it in one pass needs each piece's offset before the piece, so the
 * caller writes pieces from the front in one pass while pool threads, if
 * they come, take pieces from the back and only sum them (read only);
 * where the two meet the offsets of the back pieces are known, and all
 * threads write those.  Alone, the caller does everything in one pass.
 */
struct piece {
	size_t seg, b0, b1; /* blocks [b0, b1) of segment seg */
	size_t g0;          /* index of block b0 over all segments */
	double sum;         /* of the piece, then its offset in the segment */
};

struct phase_job {
	struct allan *a;
	const double *rate;
	struct piece *pc;
	double *blk; /* per block: its offset in its piece */
};

/* 8-double vectors (unaligned access through v8du); the kernels below and
 * the phase integration use them */
typedef double v8d __attribute__((vector_size(64)));
typedef double v8du __attribute__((vector_size(64), aligned(8)));
typedef long long v8l __attribute__((vector_size(64)));
#define load8(p) (*(const v8du *)(p))

/* Lane shuffles with constant indices: GCC's __builtin_shuffle takes a mask
 * vector, clang (which builds the fuzz targets) has __builtin_shufflevector
 * with the indices as arguments; both give the same lanes. */
#ifdef __clang__
#define SHUF2(a, b, ...) __builtin_shufflevector(a, b, __VA_ARGS__)
#define SHUF1(a, ...) __builtin_shufflevector(a, a, __VA_ARGS__)
#else
#define SHUF2(a, b, ...) __builtin_shuffle(a, b, (v8l){ __VA_ARGS__ })
#define SHUF1(a, ...) __builtin_shuffle(a, (v8l){ __VA_ARGS__ })
#endif

/*
 * The running sum of (r[j] - mean) tau0 over j < n (n <= PHASE_BLOCK):
 * returns the total and, if x is not NULL, stores base + the sum up to j
 * in x[j].  Eight at a time: the running sum inside a vector in three
 * shifted adds, plus the last sum of the vector before, so the chain of
 * dependent adds is one per eight samples instead of one per sample.
 */
DL_TARGET_CLONES("avx512f", "default")
static double block_prefix(const double *r, double *x, size_t n, double mean, double tau0,
			   double base)
{
	const v8d zero = { 0 };
	v8d carry = zero;
	size_t i = 0;
	double t;

	for (; i + 8 <= n; i += 8) {
		v8d v = (load8(r + i) - mean) * tau0;

		v += SHUF2(zero, v, 0, 8, 9, 10, 11, 12, 13, 14);
		v += SHUF2(zero, v, 0, 1, 8, 9, 10, 11, 12, 13);
		v += SHUF2(zero, v, 0, 1, 2, 3, 8, 9, 10, 11);
		v += carry;
		if (x)
			*(v8du *)(x + i) = v + base;
		carry = SHUF1(v, 7, 7, 7, 7, 7, 7, 7, 7);
	}
	for (t = carry[0]; i < n; i++) {
		t += (r[i] - mean) * tau0;
		if (x)
			x[i] = t + base;
	}
	return t;
}

/* step 1: the sums of the blocks, and their offsets within their piece */
static void phase_sums(void *ctx, size_t lo, size_t hi)
{
	struct phase_job *j = ctx;
	double mean = j->a->info.mean, tau0 = j->a->info.tau0;

	for (struct piece *p = j->pc + lo; p < j->pc + hi; p++) {
		const struct segment *sg = &j->a->seg[p->seg];
		const double *r = j->rate + sg->first;
		struct ksum off = { 0, 0 };

		for (size_t b = p->b0, g = p->g0; b < p->b1; b++, g++) {
			size_t i = b * PHASE_BLOCK,
			       e = i + PHASE_BLOCK < sg->n ? i + PHASE_BLOCK : sg->n;

			j->blk[g] = ksum_value(&off);
			ksum_add(&off, block_prefix(r + i, NULL, e - i, mean, tau0, 0));
		}
		p->sum = ksum_value(&off);
	}
}

/* step 3: the phase, each block's running sum on its offset */
static void phase_write(void *ctx, size_t lo, size_t hi)
{
	struct phase_job *j = ctx;
	double mean = j->a->info.mean, tau0 = j->a->info.tau0;

	for (const struct piece *p = j->pc + lo; p < j->pc + hi; p++) {
		const struct segment *sg = &j->a->seg[p->seg];
		const double *r = j->rate + sg->first;
		double *x = j->a->x + sg->off + 1;

		for (size_t b = p->b0, g = p->g0; b < p->b1; b++, g++) {
			size_t i = b * PHASE_BLOCK,
			       e = i + PHASE_BLOCK < sg->n ? i + PHASE_BLOCK : sg->n;

			block_prefix(r + i, x + i, e - i, mean, tau0, p->sum + j->blk[g]);
		}
	}
}

/* Piece p in one pass: each block written as soon as its offset is known
 * (the same offsets, added the same way as in the two-pass route);
 * *pieces is the sum of the pieces before p in its segment. */
static void phase_onepass(struct phase_job *j, const struct piece *p, struct ksum *pieces)
{
	const struct segment *sg = &j->a->seg[p->seg];
	const double *r = j->rate + sg->first;
	double *x = j->a->x + sg->off + 1, mean = j->a->info.mean, tau0 = j->a->info.tau0, base;
	struct ksum off = { 0, 0 };

	if (p->b0 == 0) {
		*pieces = (struct ksum){ 0, 0 };
		x[-1] = 0;
	}
	base = ksum_value(pieces);
	for (size_t b = p->b0; b < p->b1; b++) {
		size_t i = b * PHASE_BLOCK, e = i + PHASE_BLOCK < sg->n ? i + PHASE_BLOCK : sg->n;

		ksum_add(&off,
			 block_prefix(r + i, x + i, e - i, mean, tau0, base + ksum_value(&off)));
	}
	ksum_add(pieces, ksum_value(&off));
}

/* who does which piece: the caller [0, front), pool threads [back, npc) */
struct phase_split {
	struct phase_job *j;
	size_t npc;
	pthread_t caller;
	pthread_mutex_t lock;
	size_t front, back;
	struct ksum pieces; /* the caller's: sum of its segment's pieces so far */
};

/* next piece from the front (caller) or the back (pool); npc when none */
static size_t phase_take(struct phase_split *sp, bool front)
{
	size_t k = sp->npc;

	pthread_mutex_lock(&sp->lock);
	if (sp->front < sp->back)
		k = front ? sp->front++ : --sp->back;
	pthread_mutex_unlock(&sp->lock);
	return k;
}

static void phase_split(void *arg)
{
	struct phase_split *sp = arg;
	bool front = pthread_equal(pthread_self(), sp->caller);
	size_t k;

	while ((k = phase_take(sp, front)) < sp->npc) {
		if (front)
			phase_onepass(sp->j, &sp->j->pc[k], &sp->pieces);
		else
			phase_sums(sp->j, k, k + 1);
	}
}

static size_t seg_blocks(const struct segment *sg)
{
	return (sg->n + PHASE_BLOCK - 1) / PHASE_BLOCK;
}

static void integrate(struct allan *a, const double *rate, int threads)
{
	const size_t per = OPEN_PIECE / PHASE_BLOCK;
	struct phase_job j = { a, rate, NULL, NULL };
	struct phase_split sp = { .j = &j, .caller = pthread_self() };
	size_t nb = 0, npc = 0;

	for (size_t s = 0; s < a->info.n_segments; s++)
		npc += (seg_blocks(&a->seg[s]) + per - 1) / per;
	j.pc = dl_malloc(npc * sizeof *j.pc);
	npc = 0;
	for (size_t s = 0; s < a->info.n_segments; s++) {
		size_t bs = seg_blocks(&a->seg[s]);

		for (size_t b = 0; b < bs; b += per)
			j.pc[npc++] = (struct piece){ s, b, b + per < bs ? b + per : bs, nb + b,
						      0 };
		nb += bs;
	}
	j.blk = dl_malloc(nb * sizeof *j.blk);
	sp.npc = sp.back = npc;
	pthread_mutex_init(&sp.lock, NULL);
	workers_run(phase_split, &sp, npc < 2 ? 1 : threads); /* one piece: one pass */
	pthread_mutex_destroy(&sp.lock);
	/* the back pieces: their offsets, in order, then written by all */
	for (size_t k = sp.back; k < npc; k++) {
		double t = j.pc[k].sum;

		if (j.pc[k].b0 == 0) {
			sp.pieces = (struct ksum){ 0, 0 };
			a->x[a->seg[j.pc[k].seg].off] = 0;
		}
		j.pc[k].sum = ksum_value(&sp.pieces);
		ksum_add(&sp.pieces, t);
	}
	j.pc += sp.back;
	run_ranges(phase_write, &j, npc - sp.back, 1, threads);
	free(j.pc - sp.back);
	free(j.blk);
}

struct allan *allan_create(const double *rate, size_t n, double tau0, struct dl_err *err)
{
	return allan_create_threads(rate, n, tau0, 1, err);
}

struct allan *allan_create_threads(const double *rate, size_t n, double tau0, int threads,
				   struct dl_err *err)
{
	struct allan *a;
	size_t off = 0;

	if (!(tau0 > 0) || !isfinite(tau0)) {
		dl_fail(err, DL_EINVAL, "sample interval %g s is not positive", tau0);
		return NULL;
	}
	a = dl_calloc(1, sizeof *a);
	a->info.n = n;
	a->info.tau0 = tau0;
	if (scan_segments(a, rate, n, threads, err) || a->info.n_valid < 2) {
		if (a->info.n_valid < 2 && !(err && err->code))
			dl_fail(err, DL_EINVAL, "%zu valid samples: at least 2 are needed",
				a->info.n_valid);
		allan_destroy(a);
		return NULL;
	}
	for (size_t s = 0; s < a->info.n_segments; s++) {
		a->seg[s].off = off;
		off += (a->seg[s].n + X_ALIGN) / X_ALIGN * X_ALIGN; /* n + 1 rounded up */
	}
	a->x = big_alloc(off, &a->xbuf);
	integrate(a, rate, threads);
	return a;
}

void allan_destroy(struct allan *a)
{
	if (!a)
		return;
	free(a->seg);
	free(a->xbuf);
	free(a);
}

void allan_get_info(const struct allan *a, struct allan_info *info)
{
	*info = a->info;
}

const double *allan_segment(const struct allan *a, size_t s, size_t *len, size_t *first)
{
	if (s >= a->info.n_segments)
		return NULL;
	*len = a->seg[s].n + 1;
	if (first)
		*first = a->seg[s].first;
	return a->x + a->seg[s].off;
}

size_t allan_taus(enum allan_taus kind, const struct allan *a, size_t *m, size_t cap)
{
	size_t max = a->info.longest, k = 0;
	static const size_t dec[3] = { 1, 2, 4 };

	if (kind == ALLAN_TAUS_ALL) {
		for (size_t v = 1; v <= max; v++, k++)
			if (m && k < cap)
				m[k] = v;
		return k;
	}
	if (kind == ALLAN_TAUS_OCTAVE) {
		for (size_t v = 1; v <= max; v *= 2, k++)
			if (m && k < cap)
				m[k] = v;
		return k;
	}
	for (size_t p = 1; p <= max; p *= 10) {
		for (int j = 0; j < 3 && p * dec[j] <= max; j++, k++)
			if (m && k < cap)
				m[k] = p * dec[j];
		if (p > max / 10)
			break;
	}
	return k;
}

int allan_taus_list(const struct allan *a, const double *tau, int n, size_t *m, struct dl_err *err)
{
	double tau0 = a->info.tau0;

	for (int i = 0; i < n; i++) {
		double mf = tau[i] / tau0;
		size_t v = (size_t)llround(mf);

		if (v < 1 || fabs(mf - v) > 1e-6 * mf)
			return dl_fail(err, DL_EINVAL,
				       "tau %g s is not a multiple of the %g s "
				       "sample interval",
				       tau[i], tau0);
		if (i && v <= m[i - 1])
			return dl_fail(err, DL_EINVAL, "the list must be ascending (%g s)", tau[i]);
		m[i] = v;
	}
	return n;
}

/* ---- kernels: sums of squared differences over one segment ---- */

typedef double v4d __attribute__((vector_size(32)));
/* the same with 8-byte alignment, for unaligned loads (vector types may
 * alias their element type) */
typedef double v4du __attribute__((vector_size(32), aligned(8)));
#define load4(p) (*(const v4du *)(p))

/* the eight lanes of one accumulator, added in a fixed order */
#define HSUM8(a) ((((a)[0] + (a)[4]) + ((a)[1] + (a)[5])) + (((a)[2] + (a)[6]) + ((a)[3] + (a)[7])))

/* the four lanes of two accumulators, added in a fixed order */
#define HSUM(a, b) \
	((((a)[0] + (b)[0]) + ((a)[1] + (b)[1])) + (((a)[2] + (b)[2]) + ((a)[3] + (b)[3])))

/* sum over i < n of (x[i+2m] - 2 x[i+m] + x[i])^2 */
DL_TARGET_CLONES("avx2", "default")
static double sum_d2(const double *x, size_t m, size_t n)
{
	v4d a0 = { 0 }, a1 = { 0 };
	const double *y = x + m, *z = x + 2 * m;
	size_t i = 0;
	double s;

	for (; i + 8 <= n; i += 8) {
		v4d d0 = load4(z + i) - 2 * load4(y + i) + load4(x + i);
		v4d d1 = load4(z + i + 4) - 2 * load4(y + i + 4) + load4(x + i + 4);

		a0 += d0 * d0;
		a1 += d1 * d1;
	}
	s = HSUM(a0, a1);
	for (; i < n; i++) {
		double d = z[i] - 2 * y[i] + x[i];
		s += d * d;
	}
	return s;
}

/*
 * The same for the eight consecutive factors m .. m+7 at once (tau lists
 * like "all"): x[i] is loaded once, and the points x[i + m + g] and
 * x[i + 2m + 2g] of factor m + g are cut out of two and three loads by
 * vector shifts, so the eight cost about the memory traffic of one.  The
 * last of those loads reaches two points past the longest term, hence the
 * vector loop stops 10 (not 8) before n.
 */
DL_TARGET_CLONES("avx512f", "avx2", "default")
static void sum_d2_x8(const double *x, size_t m, size_t n, double out[8])
{
	static const v8l shift[8] = {
		{ 0, 1, 2, 3, 4, 5, 6, 7 },     { 1, 2, 3, 4, 5, 6, 7, 8 },
		{ 2, 3, 4, 5, 6, 7, 8, 9 },     { 3, 4, 5, 6, 7, 8, 9, 10 },
		{ 4, 5, 6, 7, 8, 9, 10, 11 },   { 5, 6, 7, 8, 9, 10, 11, 12 },
		{ 6, 7, 8, 9, 10, 11, 12, 13 }, { 7, 8, 9, 10, 11, 12, 13, 14 },
	};
	v8d acc[8] = { { 0 } };
	const double *y = x + m, *z = x + 2 * m;
	size_t i = 0;

	for (; i + 10 <= n; i += 8) {
		v8d x0 = load8(x + i), y0 = load8(y + i), y1 = load8(y + i + 8);
		v8d z0 = load8(z + i), z1 = load8(z + i + 8), z2 = load8(z + i + 16);

#pragma GCC unroll 8
		for (int g = 0; g < 8; g++) {
#ifdef __clang__
			/* no mask-vector shuffle in clang: load the shifted points */
			v8d mid = load8(y + i + g), far = load8(z + i + 2 * g);
			(void)y0;
			(void)y1;
			(void)z0;
			(void)z1;
			(void)z2;
			(void)shift;
#else
			v8d mid = __builtin_shuffle(y0, y1, shift[g]);
			v8d far = g < 4 ? __builtin_shuffle(z0, z1, shift[2 * g])
					: __builtin_shuffle(z1, z2, shift[2 * g - 8]);
#endif
			v8d d = far - 2 * mid + x0;

			acc[g] += d * d;
		}
	}
	for (int g = 0; g < 8; g++) {
		out[g] = HSUM8(acc[g]);
		for (size_t t = i; t < n; t++) {
			double d = z[t + 2 * g] - 2 * y[t + g] + x[t];
			out[g] += d * d;
		}
	}
}

/*
 * The same for g <= OCT_G doubling factors m, 2m ... 2^(g-1) m at once
 * (octave tau lists): tau 2^k m reads x[i], x[i + 2^k m] and
 * x[i + 2^(k+1) m], so the far point of one tau is the middle point of the
 * next, and the g taus need g + 2 loads per i instead of 3 g.  A group
 * shorter than OCT_G repeats its last stream (work thrown away) so that
 * the loop is always the same unrolled one.  Sums all n terms of every tau
 * (the caller checks they exist).
 */
#define OCT_G 4

DL_TARGET_CLONES("avx512f", "avx2", "default")
static void sum_d2_doubling(const double *x, size_t m, int g, size_t n, double *out)
{
	v8d acc[OCT_G] = { { 0 } };
	const double *far[OCT_G + 1];
	size_t i = 0;

#pragma GCC unroll 8
	for (int k = 0; k <= OCT_G; k++)
		far[k] = x + (m << (k < g ? k : g));
	for (; i + 8 <= n; i += 8) {
		v8d x0 = load8(x + i), mid = load8(far[0] + i);

#pragma GCC unroll 8
		for (int k = 0; k < OCT_G; k++) {
			v8d f = load8(far[k + 1] + i), d = f - 2 * mid + x0;

			acc[k] += d * d;
			mid = f;
		}
	}
	for (int k = 0; k < g; k++) {
		v8d a = acc[k];

		out[k] = HSUM8(a);
		for (size_t t = i; t < n; t++) {
			double d = far[k + 1][t] - 2 * far[k][t] + x[t];
			out[k] += d * d;
		}
	}
}

/* sum over i < n of (x[i+3m] - 3 x[i+2m] + 3 x[i+m] - x[i])^2 */
DL_TARGET_CLONES("avx2", "default")
static double sum_d3(const double *x, size_t m, size_t n)
{
	v4d a0 = { 0 }, a1 = { 0 };
	const double *y = x + m, *z = x + 2 * m, *w = x + 3 * m;
	size_t i = 0;
	double s;

	for (; i + 8 <= n; i += 8) {
		v4d d0 = load4(w + i) - 3 * load4(z + i) + 3 * load4(y + i) - load4(x + i);
		v4d d1 = load4(w + i + 4) - 3 * load4(z + i + 4) + 3 * load4(y + i + 4) -
			 load4(x + i + 4);

		a0 += d0 * d0;
		a1 += d1 * d1;
	}
	s = HSUM(a0, a1);
	for (; i < n; i++) {
		double d = w[i] - 3 * z[i] + 3 * y[i] - x[i];
		s += d * d;
	}
	return s;
}

/* Non-overlapping: terms at i = 0, m, 2m ...; order 2 or 3. */
static double sum_stride(const double *x, size_t m, size_t terms, int order)
{
	double s = 0;

	for (size_t k = 0; k < terms; k++) {
		const double *p = x + k * m;
		double d = order == 2 ? p[2 * m] - 2 * p[m] + p[0]
				      : p[3 * m] - 3 * p[2 * m] + 3 * p[m] - p[0];
		s += d * d;
	}
	return s;
}

/* MDEV: squares of the m-sums of second differences, sliding window. */
static double sum_mod(const double *x, size_t m, size_t terms)
{
	struct ksum w = { 0, 0 };
	double s = 0;

	for (size_t i = 0; i < m; i++)
		ksum_add(&w, x[i + 2 * m] - 2 * x[i + m] + x[i]);
	for (size_t j = 0; j < terms; j++) {
		double v = ksum_value(&w);

		s += v * v;
		if (j + 1 < terms) {
			size_t k = j + m;
			ksum_add(&w, x[k + 2 * m] - 2 * x[k + m] + x[k]);
			ksum_add(&w, -(x[j + 2 * m] - 2 * x[j + m] + x[j]));
		}
	}
	return s;
}

/* TOTDEV: second differences of the doubly reflected phase around i = 1..L-2 */
static inline double reflect(const double *x, size_t L, long k)
{
	if (k < 0)
		return 2 * x[0] - x[-k];
	if (k > (long)L - 1)
		return 2 * x[L - 1] - x[2 * ((long)L - 1) - k];
	return x[k];
}

static double sum_tot(const double *x, size_t L, size_t m)
{
	double s = 0;

	for (long i = 1; i <= (long)L - 2; i++) {
		double d = reflect(x, L, i - (long)m) - 2 * x[i] + reflect(x, L, i + (long)m);
		s += d * d;
	}
	return s;
}

/* Terms of `dev` at m in a segment of n samples (phase n + 1 points). */
static size_t seg_terms(enum allan_dev dev, size_t m, size_t n)
{
	size_t L = n + 1, K = n / m;

	switch (dev) {
	case ALLAN_ADEV: return K >= 2 ? K - 1 : 0;
	case ALLAN_OADEV: return L > 2 * m ? L - 2 * m : 0;
	case ALLAN_MDEV:
	case ALLAN_TDEV: return L + 1 > 3 * m ? L + 1 - 3 * m : 0;
	case ALLAN_HDEV: return K >= 3 ? K - 2 : 0;
	case ALLAN_OHDEV: return L > 3 * m ? L - 3 * m : 0;
	case ALLAN_TOTDEV: return m <= n && L >= 3 ? L - 2 : 0;
	default: return 0;
	}
}

static double seg_sum(enum allan_dev dev, const double *x, size_t L, size_t m, size_t terms)
{
	switch (dev) {
	case ALLAN_ADEV: return sum_stride(x, m, terms, 2);
	case ALLAN_OADEV: return sum_d2(x, m, terms);
	case ALLAN_MDEV:
	case ALLAN_TDEV: return sum_mod(x, m, terms);
	case ALLAN_HDEV: return sum_stride(x, m, terms, 3);
	case ALLAN_OHDEV: return sum_d3(x, m, terms);
	case ALLAN_TOTDEV: return sum_tot(x, L, m);
	default: return NAN;
	}
}

double allan_deviation(const struct allan *a, enum allan_dev dev, size_t m, size_t *n_terms)
{
	double sum = 0;
	size_t total = 0;
	double tau = m * a->info.tau0, var;

	for (size_t s = 0; s < a->info.n_segments; s++) {
		size_t t = seg_terms(dev, m, a->seg[s].n);

		if (!t)
			continue;
		sum += seg_sum(dev, a->x + a->seg[s].off, a->seg[s].n + 1, m, t);
		total += t;
	}
	*n_terms = total;
	if (!total)
		return NAN;
	switch (dev) {
	case ALLAN_MDEV: var = sum / (2.0 * m * m * tau * tau * total); break;
	case ALLAN_TDEV: var = sum / (6.0 * m * m * total); break;
	case ALLAN_HDEV:
	case ALLAN_OHDEV: var = sum / (6.0 * tau * tau * total); break;
	default: var = sum / (2.0 * tau * tau * total); break;
	}
	return sqrt(var);
}

static double seg_edf(enum allan_dev dev, size_t m, size_t L, int alpha)
{
	switch (dev) {
	case ALLAN_ADEV: return edf_greenhall(alpha, 2, m, L, false, false);
	case ALLAN_OADEV: return edf_greenhall(alpha, 2, m, L, true, false);
	case ALLAN_MDEV:
	case ALLAN_TDEV: return edf_greenhall(alpha, 2, m, L, true, true);
	case ALLAN_HDEV: return edf_greenhall(alpha, 3, m, L, false, false);
	case ALLAN_OHDEV: return edf_greenhall(alpha, 3, m, L, true, false);
	case ALLAN_TOTDEV: return edf_totdev(alpha, m, L);
	default: return NAN;
	}
}

double allan_edf(const struct allan *a, enum allan_dev dev, size_t m, int alpha)
{
	double tot = 0, inv = 0;

	for (size_t s = 0; s < a->info.n_segments; s++) {
		size_t t = seg_terms(dev, m, a->seg[s].n);
		double e;

		if (!t)
			continue;
		e = seg_edf(dev, m, a->seg[s].n + 1, alpha);
		if (!(e > 0))
			return NAN;
		tot += t;
		inv += (double)t * t / e;
	}
	return inv > 0 ? tot * tot / inv : NAN;
}

/*
 * Overlapping ADEV/HDEV: the hot case.  The phase is cut into chunks of
 * consecutive terms, and one work item computes every tau over one chunk,
 * so the chunk and its neighbours are read from cache for all taus
 * instead of once per tau from memory.  Partial sums are kept per (chunk,
 * tau) and added in chunk order, so the result does not depend on the
 * number of threads.
 */
#define CHUNK_MIN 8192
#define PART_MAX (1u << 22) /* partial sums kept at most (32 MiB) */

struct chunk {
	const double *x; /* phase of its segment */
	size_t len;      /* phase points in the segment */
	size_t i0, i1;   /* term range */
};

struct ojob {
	const size_t *m;
	size_t nm;
	int order; /* 2 for OADEV, 3 for OHDEV */
	struct chunk *ch;
	size_t nch;
	double *part;         /* nch x nm */
	size_t next;          /* atomic */
	void (*then)(void *); /* work to take on afterwards, or NULL */
	void *then_arg;
};

/* How many of m[0..nm), at most OCT_G, are m[0], 2 m[0], 4 m[0] ... with
 * terms up to i1 in a segment of len phase points. */
static int doubling_run(const size_t *m, size_t nm, size_t i1, size_t len)
{
	int g = 0;

	while (g < OCT_G && (size_t)g < nm && i1 + 2 * m[g] <= len &&
	       (g == 0 || m[g] == 2 * m[g - 1]))
		g++;
	return g;
}

static void overlap_worker(void *arg)
{
	struct ojob *j = arg;
	size_t c;

	while ((c = __atomic_fetch_add(&j->next, 1, __ATOMIC_RELAXED)) < j->nch) {
		const struct chunk *ch = &j->ch[c];

		for (size_t k = 0; k < j->nm; k++) {
			size_t span = j->order * j->m[k], end;
			int g;

			if (ch->len <= span || ch->i0 >= ch->len - span)
				break; /* m ascending: no longer tau has terms here */
			end = ch->i1 < ch->len - span ? ch->i1 : ch->len - span;
			if (j->order == 2 && k + 7 < j->nm && j->m[k + 7] == j->m[k] + 7 &&
			    ch->i1 + 2 * j->m[k + 7] <= ch->len) {
				/* eight consecutive factors, all with terms to i1 */
				sum_d2_x8(ch->x + ch->i0, j->m[k], ch->i1 - ch->i0,
					  &j->part[c * j->nm + k]);
				k += 7;
				continue;
			}
			g = j->order == 2 ? doubling_run(j->m + k, j->nm - k, ch->i1, ch->len) : 0;
			if (g >= 2) {
				sum_d2_doubling(ch->x + ch->i0, j->m[k], g, ch->i1 - ch->i0,
						&j->part[c * j->nm + k]);
				k += g - 1;
				continue;
			}
			j->part[c * j->nm + k] =
				j->order == 2 ? sum_d2(ch->x + ch->i0, j->m[k], end - ch->i0)
					      : sum_d3(ch->x + ch->i0, j->m[k], end - ch->i0);
		}
	}
	if (j->then)
		j->then(j->then_arg);
}

void allan_overlapping(const struct allan *a, enum allan_dev dev, const size_t *m, size_t nm,
		       struct allan_point *out, int threads, void (*then)(void *), void *then_arg)
{
	struct ojob j = { m, nm, dev == ALLAN_OHDEV ? 3 : 2, NULL, 0, NULL, 0, then, then_arg };
	size_t terms = 0, chunk, k = 0;

	for (size_t s = 0; s < a->info.n_segments; s++)
		terms += seg_terms(dev, m[0], a->seg[s].n);
	chunk = terms / (PART_MAX / nm + 1) + 1;
	if (chunk < CHUNK_MIN)
		chunk = CHUNK_MIN;
	for (size_t s = 0; s < a->info.n_segments; s++)
		j.nch += (seg_terms(dev, m[0], a->seg[s].n) + chunk - 1) / chunk;
	j.ch = dl_malloc((j.nch ? j.nch : 1) * sizeof *j.ch);
	j.part = dl_calloc(j.nch ? j.nch * nm : 1, sizeof *j.part);
	for (size_t s = 0; s < a->info.n_segments; s++) {
		size_t t = seg_terms(dev, m[0], a->seg[s].n);

		for (size_t i = 0; i < t; i += chunk)
			j.ch[k++] = (struct chunk){ a->x + a->seg[s].off, a->seg[s].n + 1, i,
						    i + chunk < t ? i + chunk : t };
	}
	workers_run(overlap_worker, &j, threads);
	for (size_t t = 0; t < nm; t++) {
		double sum = 0, tau = m[t] * a->info.tau0;
		size_t nt = 0;

		for (size_t c = 0; c < j.nch; c++)
			sum += j.part[c * nm + t];
		for (size_t s = 0; s < a->info.n_segments; s++)
			nt += seg_terms(dev, m[t], a->seg[s].n);
		out[t].m = m[t];
		out[t].tau = tau;
		out[t].n_terms = nt;
		out[t].dev = nt ? sqrt(sum / ((j.order == 2 ? 2.0 : 6.0) * tau * tau * nt)) : NAN;
	}
	free(j.ch);
	free(j.part);
}

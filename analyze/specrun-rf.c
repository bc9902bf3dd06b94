/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * specrun-rf.c - spectra of a run file, streamed in row blocks with the
 * channels split between worker threads while the next block is read
 * (see specrun.h).  When the run file has the standard layout the
 * reading thread only fetches compressed chunks and the workers inflate
 * them too (formats/rfchunks.h), so both cores share all the work.  The
 * threads are common/workers' pool; every channel is fed by one thread in
 * row order, so the result does not depend on the number of threads.
 */
#include "specrun.h"
#include "../common/workers.h"
#include "../formats/rfchunks.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void specrun_opts_defaults(struct specrun_opts *o)
{
	memset(o, 0, sizeof(*o));
	spec_config_defaults(&o->cfg);
	o->n_threads = 2;
	o->block_rows = 65536;
}

struct worker {
	struct spec_acc **acc; /* all accumulators */
	const int *chan;       /* run-file channel of each accumulator */
	const struct chantab *tab;
	int first, step, n; /* this worker: first, first+step, ... < n */
	const int32_t *rows;
	size_t nrows;
	size_t stride;
};

/* Rows per tile: a tile of all channels stays in the L2 cache while each
 * of this worker's channels takes its column from it. */
#define TILE_ROWS 1024

static void work(struct worker *w)
{

	for (size_t r0 = 0; r0 < w->nrows; r0 += TILE_ROWS) {
		size_t nr = w->nrows - r0 < TILE_ROWS ? w->nrows - r0 : TILE_ROWS;
		const int32_t *tile = w->rows + r0 * w->stride;
		for (int i = w->first; i < w->n; i += w->step) {
			const struct cht_channel *c = &w->tab->ch[w->chan[i]];
			spec_acc_feed_counts(w->acc[i], tile + w->chan[i], nr, w->stride,
					     c->conversion, c->offset, RF_MISSING);
		}
	}
}

/* Row range [*first, *end) of the span asked for. */
static int span_rows(const struct rf_meta *m, const struct specrun_opts *o, const char *path,
		     int64_t *first, int64_t *end, struct dl_err *err)
{
	double fs = m->sample_rate_Hz;

	*first = (int64_t)llround(o->from_s * fs);
	*end = o->to_s > 0 ? (int64_t)llround(o->to_s * fs) : m->n_rows;
	if (*end > m->n_rows)
		*end = m->n_rows;
	if (o->from_s < 0 || *first >= *end)
		return dl_fail(err, DL_EINVAL,
			       "%s: time span %g..%g s is empty (the run is %.3f s long)", path,
			       o->from_s, o->to_s, (double)m->n_rows / fs);
	return 0;
}

/* A span shorter than one segment averages nothing: refused, with the
 * lengths and the coarsest resolution that would fit. */
static int span_holds_segment(const struct rf_meta *m, const struct specrun_opts *o,
			      const char *path, int64_t rows, const struct spec_plan *p,
			      struct dl_err *err)
{
	double fs = m->sample_rate_Hz;
	size_t seg = spec_plan_segment_length(p);

	if (rows >= (int64_t)seg)
		return 0;
	return dl_fail(err, DL_EINVAL,
		       "%s: %s %.3f s (%lld samples at %g S/s), shorter than "
		       "one spectral segment of %zu samples (%g s at %g Hz resolution)%s%.10g Hz",
		       path,
		       o->from_s > 0 || o->to_s > 0 ? "the span analysed holds" : "the run holds",
		       (double)rows / fs, (long long)rows, fs, seg, (double)seg / fs,
		       spec_plan_config(p)->resolution_Hz,
		       rows >= 8 ? "; a resolution that fits: --resolution "
				 : "; too short for any spectrum, e.g. ",
		       fs / (double)(rows >= 8 ? rows : 8));
}

static void fill_meta(struct specfile *s, const struct rf_reader *r, const char *path,
		      const int *chan, int n)
{
	const struct chantab *t = rf_chantab(r);
	const struct rf_meta *m = rf_meta(r);

	for (int i = 0; i < n; i++) {
		const struct cht_channel *c = &t->ch[chan[i]];
		s->ch[i].index = chan[i];
		s->ch[i].point = c->point;
		s->ch[i].axis = c->axis;
		dl_strlcpy(s->ch[i].name, c->name, sizeof(s->ch[i].name));
	}
	s->n_gyros = t->n_gyros < CHT_MAX_GYROS ? t->n_gyros : CHT_MAX_GYROS;
	for (int g = 0; g < s->n_gyros; g++) {
		dl_strlcpy(s->gyro[g].name, t->gyro[g].name, sizeof(s->gyro[g].name));
		s->gyro[g].axis = t->gyro[g].axis;
		s->gyro[g].dither_Hz = t->gyro[g].dither_Hz;
	}
	dl_strlcpy(s->source_file, path, sizeof(s->source_file));
	dl_strlcpy(s->run_label, m->run.label, sizeof(s->run_label));
	dl_strlcpy(s->imu_serial, m->run.imu_serial, sizeof(s->imu_serial));
	dl_strlcpy(s->ditherlab_version, DITHERLAB_VERSION, sizeof(s->ditherlab_version));
	{
		char iso[32];
		int64_t ns;
		dl_utc_now(iso, &ns);
		dl_strlcpy(s->created_utc, iso, sizeof(s->created_utc));
	}
}

/* Feeds block `rows` to all accumulators in nt shares (share i: channels
 * i, i+nt, ...) on the pool, while the caller first runs its `during`
 * callback (here: reading the next block) and then takes shares too. */
struct pass {
	struct worker w[8];
	int nt;
	atomic_int next; /* the next share to take */
	pthread_t caller;
	void (*during)(void *);
	void *ctx;
};

static void pass_share(void *arg)
{
	struct pass *p = arg;
	int i;

	if (p->during && pthread_equal(pthread_self(), p->caller))
		p->during(p->ctx);
	while ((i = atomic_fetch_add(&p->next, 1)) < p->nt)
		work(&p->w[i]);
}

static void pass_run(struct pass *p, struct spec_acc **acc, const int *chan, int n,
		     const struct chantab *tab, const int32_t *rows, size_t nrows, size_t stride,
		     void (*during)(void *), void *ctx)
{
	for (int i = 0; i < p->nt; i++)
		p->w[i] = (struct worker){ .acc = acc,
					   .chan = chan,
					   .tab = tab,
					   .first = i,
					   .step = p->nt,
					   .n = n,
					   .rows = rows,
					   .nrows = nrows,
					   .stride = stride };
	atomic_store(&p->next, 0);
	p->caller = pthread_self();
	p->during = during;
	p->ctx = ctx;
	workers_run(pass_share, p, p->nt + 1);
}

/*
 * The chunked path works in phases per block: decode the block's chunks,
 * then feed the channels.  Each phase is a list of items that the threads
 * (the reading thread included) take one at a time from a shared counter,
 * so a thread the scheduler holds back on a busy machine delays the
 * phase by one item, not by its whole share.
 */
#define GROUP_CHANNELS 4 /* channels per feeding item */

struct phase {
	atomic_int next;
	atomic_int ids; /* thread ids handed out, the caller's is 0 */
	pthread_t caller;
	void (*before)(void *);
	void *ctx;
	int n_items;
	void (*fn)(struct phase *ph, int item);
	/* decoding */
	const struct rfc *c;
	struct rfc_raw *raw;
	struct rfc_scratch *scratch; /* one per thread */
	atomic_int failed;
	/* feeding */
	struct spec_acc **acc;
	const int *chan;
	int n_acc;
	const struct chantab *tab;
	const int32_t *rows;
	size_t nrows, stride;
	/* rows of the block */
	int32_t *block;
};

/* which scratch buffer this thread uses in the current phase (0..nt) */
static _Thread_local int thread_id;

static void phase_worker(void *arg)
{
	struct phase *ph = arg;
	int i;

	if (pthread_equal(pthread_self(), ph->caller)) {
		thread_id = 0;
		if (ph->before)
			ph->before(ph->ctx);
	} else {
		thread_id = atomic_fetch_add(&ph->ids, 1); /* 1..nt: the pool lends at most nt */
	}
	while ((i = atomic_fetch_add(&ph->next, 1)) < ph->n_items)
		ph->fn(ph, i);
}

/* Runs a phase on up to nt pool threads plus the caller, which first
 * calls before(ctx) (reading the next block) when given and then takes
 * items too. */
static void phase_run(struct phase *ph, int nt, void (*before)(void *), void *ctx)
{
	atomic_store(&ph->next, 0);
	atomic_store(&ph->ids, 1);
	ph->caller = pthread_self();
	ph->before = before;
	ph->ctx = ctx;
	workers_run(phase_worker, ph, nt + 1);
}

static void decode_item(struct phase *ph, int i)
{
	size_t per = rfc_chunk_rows(ph->c) * (size_t)rfc_channels(ph->c);

	if (rfc_decode(ph->c, &ph->raw[i], ph->block + (size_t)i * per, &ph->scratch[thread_id]))
		atomic_store(&ph->failed, 1);
}

static void feed_item(struct phase *ph, int g)
{
	int i0 = g * GROUP_CHANNELS, i1 = i0 + GROUP_CHANNELS;

	if (i1 > ph->n_acc)
		i1 = ph->n_acc;
	for (size_t r0 = 0; r0 < ph->nrows; r0 += TILE_ROWS) {
		size_t nr = ph->nrows - r0 < TILE_ROWS ? ph->nrows - r0 : TILE_ROWS;
		const int32_t *tile = ph->rows + r0 * ph->stride;
		for (int i = i0; i < i1; i++) {
			const struct cht_channel *c = &ph->tab->ch[ph->chan[i]];
			spec_acc_feed_counts(ph->acc[i], tile + ph->chan[i], nr, ph->stride,
					     c->conversion, c->offset, RF_MISSING);
		}
	}
}

/* Reads the raw chunks [c0, c0+n); false if any is not stored. */
static bool read_raws(struct rfc *c, int64_t c0, int n, struct rfc_raw *raw)
{
	for (int i = 0; i < n; i++)
		if (rfc_read(c, c0 + i, &raw[i]))
			return false;
	return true;
}

struct chunked {
	struct rfc *c;
	size_t C;      /* rows per chunk */
	int per_block; /* chunks per block */
	struct rfc_raw *raw[2];
	int32_t *rows;
	struct rfc_scratch scratch[9];
	/* the read of the next block, done by the caller of phase_run */
	int64_t next_c0;
	int next_n;
	int next_buf;
	bool next_ok;
};

static void read_next(void *arg)
{
	struct chunked *k = arg;

	if (k->next_n > 0)
		k->next_ok = read_raws(k->c, k->next_c0, k->next_n, k->raw[k->next_buf]);
}

static void chunked_free(struct chunked *k, int nt)
{
	for (int b = 0; b < 2; b++) {
		for (int i = 0; i < k->per_block; i++)
			free(k->raw[b][i].buf);
		free(k->raw[b]);
	}
	for (int t = 0; t <= nt; t++)
		rfc_scratch_release(&k->scratch[t]);
	free(k->rows);
}

static int stream_chunked(struct rf_reader *r, const char *path, struct chunked *k,
			  struct spec_acc **acc, const int *chan, int n, int64_t first, int64_t end,
			  int nt, const struct dl_progress *prog, struct dl_err *err)
{
	const struct rf_meta *m = rf_meta(r);
	size_t C = k->C, nc = (size_t)m->n_channels;
	int64_t c0 = first / (int64_t)C, c_end = (end + (int64_t)C - 1) / (int64_t)C;
	int cur = 0, nb = (int)(c_end - c0 < k->per_block ? c_end - c0 : k->per_block);
	bool ok = read_raws(k->c, c0, nb, k->raw[cur]);
	struct phase ph;

	memset(&ph, 0, sizeof(ph));
	ph.c = k->c;
	ph.scratch = k->scratch;
	ph.block = k->rows;
	ph.acc = acc;
	ph.chan = chan;
	ph.n_acc = n;
	ph.tab = rf_chantab(r);
	ph.stride = nc;
	while (nb > 0) {
		int64_t r0 = c0 * (int64_t)C, lo = first > r0 ? first : r0;
		int64_t hi = r0 + (int64_t)nb * (int64_t)C, nc0 = c0 + nb;
		int nn = (int)(c_end - nc0 < k->per_block ? c_end - nc0 : k->per_block);
		if (hi > end)
			hi = end;
		if (!ok && rf_read_counts(r, r0, (size_t)(hi - r0), k->rows, err))
			return err->code;
		if (ok) {
			ph.fn = decode_item;
			ph.n_items = nb;
			ph.raw = k->raw[cur];
			atomic_store(&ph.failed, 0);
			phase_run(&ph, nt, NULL, NULL);
			if (atomic_load(&ph.failed))
				return dl_fail(
					err, DL_EINVAL,
					"%s: /accel/counts: corrupt chunk in rows %lld..%lld", path,
					(long long)r0, (long long)hi);
		}
		ph.fn = feed_item;
		ph.n_items = (n + GROUP_CHANNELS - 1) / GROUP_CHANNELS;
		ph.rows = k->rows + (size_t)(lo - r0) * nc;
		ph.nrows = (size_t)(hi - lo);
		k->next_c0 = nc0;
		k->next_n = nn;
		k->next_buf = 1 - cur;
		k->next_ok = true;
		phase_run(&ph, nt, read_next, k);
		ok = k->next_ok;
		dl_progress_update(prog, (uint64_t)(hi - first));
		c0 = nc0;
		nb = nn;
		cur = 1 - cur;
	}
	return 0;
}

/* The chunked path, if the file allows it: returns 1 when not applicable. */
static int try_chunked(struct rf_reader *r, const char *path, struct spec_acc **acc,
		       const int *chan, int n, int64_t first, int64_t end,
		       const struct specrun_opts *o, const struct dl_progress *prog,
		       struct dl_err *err)
{
	const struct rf_meta *m = rf_meta(r);
	size_t B = o->block_rows ? o->block_rows : 65536;
	int nt = o->n_threads < 1 ? 2 : o->n_threads > 8 ? 8 : o->n_threads, rc;
	struct chunked k;

	memset(&k, 0, sizeof(k));
	if (!(k.c = rfc_open(path)))
		return 1;
	if (rfc_channels(k.c) != m->n_channels) {
		rfc_close(k.c);
		return 1;
	}
	k.C = rfc_chunk_rows(k.c);
	k.per_block = (int)(B / k.C) > 0 ? (int)(B / k.C) : 1;
	for (int b = 0; b < 2; b++)
		k.raw[b] = dl_calloc((size_t)k.per_block, sizeof(struct rfc_raw));
	k.rows = dl_malloc((size_t)k.per_block * k.C * (size_t)m->n_channels * sizeof(int32_t));
	for (int t = 0; t <= nt; t++)
		if (rfc_scratch_init(&k.scratch[t], k.C, m->n_channels)) {
			chunked_free(&k, nt);
			rfc_close(k.c);
			return 1;
		}
	rc = stream_chunked(r, path, &k, acc, chan, n, first, end, nt, prog, err);
	chunked_free(&k, nt);
	rfc_close(k.c);
	return rc;
}

/* The read of the next block in the plain path, done by the caller of
 * pass_run while the pool feeds the current one. */
struct next_read {
	struct rf_reader *r;
	int64_t pos;
	size_t n;
	int32_t *buf;
	struct dl_err *err;
	int rc;
};

static void read_block(void *arg)
{
	struct next_read *nr = arg;

	if (nr->n > 0)
		nr->rc = rf_read_counts(nr->r, nr->pos, nr->n, nr->buf, nr->err);
}

static int stream(struct rf_reader *r, struct spec_acc **acc, const int *chan, int n, int64_t first,
		  int64_t end, const struct specrun_opts *o, const struct dl_progress *prog,
		  struct dl_err *err)
{
	const struct rf_meta *m = rf_meta(r);
	size_t B = o->block_rows ? o->block_rows : 65536, nc = (size_t)m->n_channels;
	int32_t *buf[2] = { dl_malloc(B * nc * sizeof(int32_t)),
			    dl_malloc(B * nc * sizeof(int32_t)) };
	struct pass p = { .nt = o->n_threads < 1 ? 2 : o->n_threads > 8 ? 8 : o->n_threads };
	int64_t pos = first;
	size_t got = (size_t)(end - pos < (int64_t)B ? end - pos : (int64_t)B);
	int cur = 0, rc = rf_read_counts(r, pos, got, buf[0], err);

	while (!rc && got > 0) {
		int64_t next = pos + (int64_t)got;
		size_t nn = (size_t)(end - next < (int64_t)B ? end - next : (int64_t)B);
		struct next_read nr = { r, next, nn, buf[1 - cur], err, 0 };
		pass_run(&p, acc, chan, n, rf_chantab(r), buf[cur], got, nc, read_block, &nr);
		rc = nr.rc;
		if (prog)
			dl_progress_update(prog, (uint64_t)(next - first));
		pos = next;
		got = nn;
		cur = 1 - cur;
	}
	free(buf[0]);
	free(buf[1]);
	return rc;
}

int specrun_compute(struct rf_reader *r, const char *path, const struct specrun_opts *o,
		    struct specfile *out, const struct dl_progress *prog, struct dl_err *err)
{
	const struct rf_meta *m = rf_meta(r);
	char label[4200];
	struct spec_config cfg = o->cfg;
	struct spec_plan *plan;
	struct spec_acc **acc;
	int chan[CHT_MAX_CHANNELS], n = o->n_channels ? o->n_channels : m->n_channels;
	int64_t first, end;
	int rc;

	memset(out, 0, sizeof(*out));
	for (int i = 0; i < n; i++) {
		chan[i] = o->n_channels ? o->channels[i] : i;
		if (chan[i] < 0 || chan[i] >= m->n_channels)
			return dl_fail(err, DL_EINVAL, "%s: no channel %d", path, chan[i]);
	}
	if ((rc = span_rows(m, o, path, &first, &end, err)))
		return rc;
	cfg.sample_rate_Hz = m->sample_rate_Hz;
	if (!(plan = spec_plan_create(&cfg, err)))
		return err->code ? err->code : DL_EINVAL;
	if ((rc = span_holds_segment(m, o, path, end - first, plan, err))) {
		spec_plan_destroy(plan);
		return rc;
	}
	acc = dl_calloc((size_t)n, sizeof(*acc));
	for (int i = 0; i < n; i++)
		acc[i] = spec_acc_create(plan);
	/* named, so that a report over many runs says which one it reads */
	snprintf(label, sizeof(label), "spectrum %s", path);
	dl_progress_begin(prog, label, (uint64_t)(end - first));
	rc = o->plain_reads ? 1 : try_chunked(r, path, acc, chan, n, first, end, o, prog, err);
	if (rc == 1)
		rc = stream(r, acc, chan, n, first, end, o, prog, err);
	dl_progress_end(prog);
	if (!rc) {
		spf_init(out, n, spec_plan_lines(plan), o->with_asd);
		specrun_collect(out, plan, acc, n);
		fill_meta(out, r, path, chan, n);
		out->time_from_s = (double)first / m->sample_rate_Hz;
		out->time_to_s = (double)end / m->sample_rate_Hz;
	}
	for (int i = 0; i < n; i++)
		spec_acc_destroy(acc[i]);
	free(acc);
	spec_plan_destroy(plan);
	return rc;
}

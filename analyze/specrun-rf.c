/*
 * specrun-rf.c - spectra of a run file, streamed in row blocks with the
 * channels split between worker threads while the next block is read
 * (see specrun.h).
 */
#include "specrun.h"

#include <math.h>
#include <pthread.h>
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
	pthread_t tid;
	struct spec_acc **acc;      /* all accumulators */
	const int *chan;            /* run-file channel of each accumulator */
	const struct chantab *tab;
	int first, step, n;         /* this worker: first, first+step, ... < n */
	const int32_t *rows;
	size_t nrows;
	size_t stride;
};

static void *work(void *arg)
{
	struct worker *w = arg;

	for (int i = w->first; i < w->n; i += w->step) {
		const struct cht_channel *c = &w->tab->ch[w->chan[i]];
		spec_acc_feed_counts(w->acc[i], w->rows + w->chan[i], w->nrows,
				     w->stride, c->conversion, c->offset,
				     RF_MISSING);
	}
	return NULL;
}

/* Row range [*first, *end) of the span asked for. */
static int span_rows(const struct rf_meta *m, const struct specrun_opts *o,
		     const char *path, int64_t *first, int64_t *end,
		     struct dl_err *err)
{
	double fs = m->sample_rate_Hz;

	*first = (int64_t)llround(o->from_s * fs);
	*end = o->to_s > 0 ? (int64_t)llround(o->to_s * fs) : m->n_rows;
	if (*end > m->n_rows)
		*end = m->n_rows;
	if (o->from_s < 0 || *first >= *end)
		return dl_fail(err, DL_EINVAL,
			       "%s: time span %g..%g s is empty (the run is %.3f s long)",
			       path, o->from_s, o->to_s, (double)m->n_rows / fs);
	return 0;
}

static void fill_meta(struct specfile *s, const struct rf_reader *r,
		      const char *path, const int *chan, int n)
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

/* Feeds block `rows` to all accumulators with nt threads (nt-1 spawned
 * while the caller's `during` callback runs, here: reading the next block). */
struct pass {
	struct worker w[8];
	int nt;
};

static void pass_start(struct pass *p, struct spec_acc **acc, const int *chan,
		       int n, const struct chantab *tab, const int32_t *rows,
		       size_t nrows, size_t stride)
{
	for (int i = 0; i < p->nt; i++) {
		p->w[i] = (struct worker){ .acc = acc, .chan = chan, .tab = tab,
					   .first = i, .step = p->nt, .n = n,
					   .rows = rows, .nrows = nrows,
					   .stride = stride };
		if (pthread_create(&p->w[i].tid, NULL, work, &p->w[i]))
			work(&p->w[i]), p->w[i].tid = 0;
	}
}

static void pass_join(struct pass *p)
{
	for (int i = 0; i < p->nt; i++)
		if (p->w[i].tid)
			pthread_join(p->w[i].tid, NULL);
}

static int stream(struct rf_reader *r, struct spec_acc **acc, const int *chan,
		  int n, int64_t first, int64_t end, const struct specrun_opts *o,
		  struct progress *prog, struct dl_err *err)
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
		pass_start(&p, acc, chan, n, rf_chantab(r), buf[cur], got, nc);
		if (nn > 0)
			rc = rf_read_counts(r, next, nn, buf[1 - cur], err);
		pass_join(&p);
		if (prog)
			progress_update(prog, (uint64_t)(next - first));
		pos = next;
		got = nn;
		cur = 1 - cur;
	}
	free(buf[0]);
	free(buf[1]);
	return rc;
}

int specrun_compute(struct rf_reader *r, const char *path,
		    const struct specrun_opts *o, struct specfile *out,
		    bool quiet, struct dl_err *err)
{
	const struct rf_meta *m = rf_meta(r);
	struct progress progress, *prog = &progress;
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
	acc = dl_calloc((size_t)n, sizeof(*acc));
	for (int i = 0; i < n; i++)
		acc[i] = spec_acc_create(plan);
	progress_start(prog, "spectrum", (uint64_t)(end - first), quiet);
	rc = stream(r, acc, chan, n, first, end, o, prog, err);
	progress_finish(prog);
	if (!rc) {
		sf_alloc(out, n, spec_plan_lines(plan), o->with_asd);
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

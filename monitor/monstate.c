/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monstate.c - following a growing run file (monitor.h): the incremental
 * reading and the rings the answers are rendered from (monjson.c).
 *
 * Spectra.  Welch segments of N = fs / resolution rows start at multiples
 * of the hop H from row 0 of the run, so the segments of any span that
 * starts on the hop grid are exactly the ones scipy.signal.welch cuts
 * from that span.  Each segment is transformed once, when its last row
 * arrives (the last N rows are kept for that), and its power spectrum is
 * kept in a ring of the span's segments; the block average over the span
 * is then a mean over the ring, the exponential average a running one.
 *
 * Levels and health.  Every channel's samples are summed per bin of
 * round(fs) rows (count, mean and M2 by Chan's update, extremes, zero,
 * clipped and missing samples) into a ring of the span's bins, so the
 * statistics over the last span are a merge of a few dozen bins.
 *
 * Records.  Gap and event tables are read from the last record seen on;
 * totals per channel group are kept, and the last few records.
 */
#include "monpriv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void mon_opts_defaults(struct mon_opts *o)
{
	memset(o, 0, sizeof(*o));
	o->span_s = 10;
	o->resolution_Hz = 0.5;
	o->window = WIN_HANN;
	o->overlap = 0.5;
}

static void hstat_add(struct mon_hstat *h, int32_t v)
{
	if (v == RF_MISSING) {
		h->missing++;
		return;
	}
	double d = v - h->mean;
	h->n++;
	h->mean += d / (double)h->n;
	h->m2 += d * (v - h->mean);
	if (h->n == 1 || v < h->min)
		h->min = v;
	if (h->n == 1 || v > h->max)
		h->max = v;
	h->zeros += v == 0;
	h->clipped += v >= MON_CLIP_HI || v <= MON_CLIP_LO;
}

void mon_hstat_merge(struct mon_hstat *a, const struct mon_hstat *b)
{
	a->missing += b->missing;
	if (!b->n)
		return;
	if (!a->n) {
		int64_t miss = a->missing;
		*a = *b;
		a->missing = miss;
		return;
	}
	double n = (double)(a->n + b->n), d = b->mean - a->mean;
	a->m2 += b->m2 + d * d * (double)a->n * (double)b->n / n;
	a->mean += d * (double)b->n / n;
	a->n += b->n;
	a->min = b->min < a->min ? b->min : a->min;
	a->max = b->max > a->max ? b->max : a->max;
	a->zeros += b->zeros;
	a->clipped += b->clipped;
}

/* Folds rows into the open health bin of every channel, closing bins. */
static void take_health(struct mon *m, const int32_t *rows, size_t n)
{
	int nch = m->meta.n_channels;

	for (size_t i = 0; i < n; i++) {
		struct mon_hstat *bin = m->hbins +
					(size_t)(m->hbin_next % m->n_hbins) * (size_t)nch;
		for (int c = 0; c < nch; c++)
			hstat_add(&bin[c], rows[i * (size_t)nch + (size_t)c]);
		if (++m->hbin_fill == m->bin_rows) {
			m->hbin_next++;
			m->hbin_fill = 0;
			memset(m->hbins + (size_t)(m->hbin_next % m->n_hbins) * (size_t)nch, 0,
			       (size_t)nch * sizeof(*bin));
		}
	}
}

/* Transforms segment j (rows [jH, jH+N), all in the history ring) of
 * every monitored channel into its ring slot. */
static void take_segment(struct mon *m, int64_t j)
{
	size_t N = m->seg_len, nch = (size_t)m->meta.n_channels, slot = (size_t)(j % m->n_segs);
	int64_t first = j * (int64_t)m->hop;

	for (int k = 0; k < m->n_sel; k++) {
		struct mon_chan *mc = &m->sel[k];
		const struct cht_channel *c = &m->tab->ch[mc->index];
		for (size_t i = 0; i < N; i++)
			m->gather[i] = m->hist[((size_t)(first + (int64_t)i) % N) * nch +
					       (size_t)mc->index];
		spec_acc_reset(m->acc);
		spec_acc_feed_counts(m->acc, m->gather, N, 1, c->conversion, c->offset, RF_MISSING);
		double *p = mc->seg + slot * m->lines;
		mc->seg_ok[slot] = spec_acc_averages(m->acc) == 1;
		spec_acc_result(m->acc, SPEC_Q_POWER, p);
		if (mc->seg_ok[slot]) {
			/* running mean until the span's count, then exponential
			 * with that time constant (spectrum.h's convention) */
			mc->n_exp++;
			double w = 1.0 / (double)(mc->n_exp < m->n_segs ? mc->n_exp : m->n_segs);
			for (size_t l = 0; l < m->lines; l++)
				mc->expavg[l] += (p[l] - mc->expavg[l]) * w;
		}
	}
	m->seg_next = j + 1;
}

/* Rows [m->consumed, m->consumed + n) of all channels: history, health,
 * and every segment they complete. */
static void take_rows(struct mon *m, const int32_t *rows, size_t n)
{
	size_t nch = (size_t)m->meta.n_channels, N = m->seg_len;

	take_health(m, rows, n);
	while (n > 0) {
		/* up to the end of the next segment, so no row it needs is
		 * overwritten in the N-row history before it is transformed */
		int64_t seg_end = m->seg_next * (int64_t)m->hop + (int64_t)N;
		size_t take = n;
		if (seg_end > m->consumed && (int64_t)take > seg_end - m->consumed)
			take = (size_t)(seg_end - m->consumed);
		for (size_t i = 0; i < take; i++)
			memcpy(m->hist + ((size_t)(m->consumed + (int64_t)i) % N) * nch,
			       rows + i * nch, nch * sizeof(*rows));
		m->consumed += (int64_t)take;
		rows += take * nch;
		n -= take;
		if (m->consumed == seg_end)
			take_segment(m, m->seg_next);
	}
}

/* Starts following at row `from` (on the hop grid), forgetting what the
 * rings held: the first read of a long file, or after the file shrank. */
static void restart_at(struct mon *m, int64_t from)
{
	size_t nch = (size_t)m->meta.n_channels;

	m->consumed = from;
	m->seg_next = from / (int64_t)m->hop;
	m->origin = from;
	memset(m->hbins, 0, (size_t)m->n_hbins * nch * sizeof(*m->hbins));
	m->hbin_next = 0;
	m->hbin_fill = 0;
	for (int k = 0; k < m->n_sel; k++) {
		memset(m->sel[k].seg_ok, 0, (size_t)m->n_segs * sizeof(bool));
		memset(m->sel[k].expavg, 0, m->lines * sizeof(double));
		m->sel[k].n_exp = 0;
	}
}

static int update_accel(struct mon *m, int64_t usable, struct dl_err *err)
{
	/* what the rings can hold: the span's segments and bins */
	int64_t keep = (int64_t)(m->n_segs - 1) * (int64_t)m->hop + (int64_t)m->seg_len;
	int64_t keep_h = (int64_t)(m->n_hbins - 1) * m->bin_rows;
	int64_t from = usable - (keep > keep_h ? keep : keep_h);
	int rc = 0;

	if (from < 0)
		from = 0;
	from -= from % (int64_t)m->hop;
	if (usable < m->consumed || m->consumed < from)
		restart_at(m, from);
	while (m->consumed < usable) {
		size_t n = (size_t)(usable - m->consumed);
		if (n > m->block_rows)
			n = m->block_rows;
		if ((rc = rf_read_counts(m->r, m->consumed, n, m->block, err)))
			return rc;
		take_rows(m, m->block, n);
	}
	return 0;
}

/* New RLG seconds into the gyro ring. */
static int update_rlg(struct mon *m, int64_t usable, struct dl_err *err)
{
	int ng = m->meta.n_gyros;
	int64_t from = usable - MON_GYRO_SECONDS;

	if (!ng)
		return 0;
	if (from < 0)
		from = 0;
	if (usable < m->rlg_consumed || m->rlg_consumed < from)
		m->rlg_consumed = from;
	while (m->rlg_consumed < usable) {
		size_t n = (size_t)(usable - m->rlg_consumed);
		if (n > MON_GYRO_SECONDS)
			n = MON_GYRO_SECONDS;
		int rc = rf_read_rlg_rows(m->r, m->rlg_consumed, n, m->rlg_counts, m->rlg_valid,
					  err);
		if (rc)
			return rc;
		for (size_t i = 0; i < n; i++) {
			size_t slot = (size_t)((m->rlg_consumed + (int64_t)i) % MON_GYRO_SECONDS);
			for (int g = 0; g < ng; g++) {
				double scale = m->tab->gyro[g].scale_arcsec_per_count *
					       m->meta.rlg_rate_Hz;
				size_t at = i * (size_t)ng + (size_t)g;
				m->rate[slot * (size_t)ng + (size_t)g] =
					m->rlg_valid[at] ? m->rlg_counts[at] * scale : NAN;
			}
		}
		m->rlg_consumed += (int64_t)n;
	}
	return 0;
}

/* Gap and event records appended since the last call. */
static int update_records(struct mon *m, struct dl_err *err)
{
	struct rf_gap g[MON_BATCH];
	struct rf_event e[MON_BATCH];
	int64_t total, got;

	do {
		if ((total = rf_gaps_range(m->r, m->n_gaps, MON_BATCH, g, err)) < 0)
			return (int)total;
		got = total - m->n_gaps < MON_BATCH ? total - m->n_gaps : MON_BATCH;
		for (int64_t i = 0; i < got; i++) {
			int32_t grp = g[i].group;
			int slot = grp >= RF_GROUP_GYRO_BASE
					 ? CHT_MAX_POINTS + grp - RF_GROUP_GYRO_BASE
					 : grp - 1;
			if (slot >= 0 && slot < CHT_MAX_POINTS + CHT_MAX_GYROS)
				m->gap_missing[slot] += g[i].count;
			m->last_gaps[(m->n_gaps + i) % MON_LAST_RECORDS] = g[i];
		}
		m->n_gaps += got;
	} while (got == MON_BATCH);
	do {
		if ((total = rf_events_range(m->r, m->n_events, MON_BATCH, e, err)) < 0)
			return (int)total;
		got = total - m->n_events < MON_BATCH ? total - m->n_events : MON_BATCH;
		for (int64_t i = 0; i < got; i++)
			m->last_events[(m->n_events + i) % MON_LAST_RECORDS] = e[i];
		m->n_events += got;
	} while (got == MON_BATCH);
	return 0;
}

/* Whether a writer still has the file, asked at most once a second
 * (rf_writer_pid walks /proc). */
static void update_writer(struct mon *m)
{
	int64_t now = dl_realtime_ns();

	if (now - m->writer_checked_ns < 1000000000 && m->writer_checked_ns)
		return;
	m->writer_checked_ns = now;
	m->writer_pid = m->meta.closed_cleanly ? 0 : rf_writer_pid(m->path);
}

static int update_once(struct mon *m, struct dl_err *err)
{
	int64_t before = m->consumed, rlg_before = m->rlg_consumed, gaps = m->n_gaps;
	int rc = rf_refresh(m->r, err);

	if (rc)
		return rc;
	/* Nothing flushed since the last call (most ticks): only the writer
	 * may have gone; the records and counters are as they were. */
	const struct rf_meta *now = rf_meta(m->r);
	if (m->generation && now->last_flush_unix_ns == m->meta.last_flush_unix_ns &&
	    now->n_rows == m->meta.n_rows && now->closed_cleanly == m->meta.closed_cleanly) {
		update_writer(m);
		return 0;
	}
	m->meta = *now;
	/* While the file is being written, only what the last flush
	 * vouched for: rows past it may be extended but not yet filled. */
	int64_t rows = m->meta.n_rows, secs = m->meta.n_rlg_seconds;
	if (!m->meta.closed_cleanly) {
		if (m->meta.status_rows < rows)
			rows = m->meta.status_rows;
		if (m->meta.status_rlg_seconds < secs)
			secs = m->meta.status_rlg_seconds;
	}
	m->usable_rows = rows;
	m->usable_seconds = secs;
	if ((rc = update_accel(m, rows, err)) || (rc = update_rlg(m, secs, err)) ||
	    (rc = update_records(m, err)))
		return rc;
	if ((rc = rf_frame_counts(m->r, m->frames, err)))
		return rc;
	/* read here, so that answering never touches HDF5 */
	for (int p = 0; p < m->tab->n_points + m->tab->n_gyros; p++)
		m->complete[p] =
			rf_completeness(m->r, p < m->tab->n_points
						      ? p + 1
						      : RF_GROUP_GYRO_BASE + p - m->tab->n_points);
	update_writer(m);
	if (m->consumed != before || m->rlg_consumed != rlg_before || m->n_gaps != gaps) {
		m->generation++;
		m->data_ns = dl_realtime_ns();
		return 1;
	}
	return 0;
}

int mon_update(struct mon *m, struct dl_err *err)
{
	struct dl_err e = DL_ERR_INIT;
	int rc = update_once(m, &e);

	/* kept for the status: a client sees why the data stopped growing */
	dl_strlcpy(m->read_error, rc < 0 ? e.msg : "", sizeof(m->read_error));
	if (rc < 0)
		dl_fail(err, rc, "%s", e.msg);
	return rc;
}

uint64_t mon_generation(const struct mon *m)
{
	return m->generation;
}

const struct chantab *mon_chantab(const struct mon *m)
{
	return m->tab;
}

/* Ring sizes and buffers for the options; the options are checked here
 * against the run (as spec_plan_create checks the resolution). */
static int size_rings(struct mon *m, const struct mon_opts *o, struct dl_err *err)
{
	struct spec_config cfg;
	double fs = m->meta.sample_rate_Hz;
	size_t nch = (size_t)m->meta.n_channels;

	spec_config_defaults(&cfg);
	cfg.sample_rate_Hz = fs;
	cfg.resolution_Hz = o->resolution_Hz;
	cfg.fmax_Hz = fs; /* up to Nyquist */
	cfg.window = o->window;
	cfg.overlap = o->overlap;
	if (!(m->plan = spec_plan_create(&cfg, err)))
		return err->code;
	m->seg_len = spec_plan_segment_length(m->plan);
	m->hop = spec_plan_hop(m->plan);
	m->lines = spec_plan_lines(m->plan);
	int64_t span_rows = llround(o->span_s * fs);
	if (!(o->span_s > 0) || span_rows < (int64_t)m->seg_len)
		return dl_fail(
			err, DL_EINVAL,
			"--span %g s is shorter than one segment (%zu samples = %g s at %g Hz resolution)",
			o->span_s, m->seg_len, (double)m->seg_len / fs,
			spec_plan_config(m->plan)->resolution_Hz);
	m->n_segs = (int)((span_rows - (int64_t)m->seg_len) / (int64_t)m->hop) + 1;
	int idx[CHT_MAX_CHANNELS];
	m->n_sel = (int)nch;
	if (o->select && (m->n_sel = cht_select(m->tab, o->select, idx, err)) < 0) {
		char why[sizeof(err->msg)];
		dl_strlcpy(why, err->msg, sizeof(why));
		return dl_fail(err, DL_EINVAL, "--select: %s", why);
	}
	if ((double)m->n_segs * (double)m->lines * m->n_sel > MON_MAX_RING_VALUES)
		return dl_fail(
			err, DL_EINVAL,
			"--span %g s at %g Hz resolution keeps %d segments of %zu lines per channel: more than the monitor's %g values; shorten the span or coarsen the resolution",
			o->span_s, o->resolution_Hz, m->n_segs, m->lines,
			(double)MON_MAX_RING_VALUES);
	m->bin_rows = llround(fs) > 0 ? llround(fs) : 1;
	/* the span's bins, one more for the bin being filled */
	m->n_hbins = (int)((span_rows + m->bin_rows - 1) / m->bin_rows) + 1;
	m->span_rows = span_rows;
	m->block_rows = m->hop > 8192 ? m->hop : 8192;
	m->block = dl_malloc(m->block_rows * nch * sizeof(*m->block));
	m->hist = dl_malloc(m->seg_len * nch * sizeof(*m->hist));
	m->gather = dl_malloc(m->seg_len * sizeof(*m->gather));
	m->hbins = dl_calloc((size_t)m->n_hbins * nch, sizeof(*m->hbins));
	m->acc = spec_acc_create(m->plan);
	for (int k = 0; k < m->n_sel; k++) {
		struct mon_chan *mc = &m->sel[k];
		mc->index = o->select ? idx[k] : k;
		mc->seg = dl_calloc((size_t)m->n_segs * m->lines, sizeof(double));
		mc->seg_ok = dl_calloc((size_t)m->n_segs, sizeof(bool));
		mc->expavg = dl_calloc(m->lines, sizeof(double));
	}
	if (m->meta.n_gyros) {
		size_t ng = (size_t)m->meta.n_gyros;
		m->rlg_counts = dl_malloc(MON_GYRO_SECONDS * ng * sizeof(int32_t));
		m->rlg_valid = dl_malloc(MON_GYRO_SECONDS * ng);
		m->rate = dl_malloc(MON_GYRO_SECONDS * ng * sizeof(double));
	}
	return 0;
}

struct mon *mon_open(const char *path, const struct mon_opts *o, struct dl_err *err)
{
	struct mon *m = dl_calloc(1, sizeof(*m));

	dl_strlcpy(m->path, path, sizeof(m->path));
	m->opts = *o;
	m->opts.reference = NULL;
	if (!(m->r = rf_open(path, RF_OPEN_SWMR, err)))
		goto fail;
	m->meta = *rf_meta(m->r);
	m->tab = rf_chantab(m->r);
	if (size_rings(m, o, err))
		goto fail;
	restart_at(m, 0);
	if (o->reference && mon_reference_load(m, o->reference, err)) {
		char why[sizeof(err->msg)];
		dl_strlcpy(why, err->msg, sizeof(why));
		dl_fail(err, err->code, "--reference: %s", why);
		goto fail;
	}
	if (mon_update(m, err) < 0)
		goto fail;
	return m;
fail:
	mon_close(m);
	return NULL;
}

void mon_close(struct mon *m)
{
	if (!m)
		return;
	for (int k = 0; k < m->n_sel; k++) {
		free(m->sel[k].seg);
		free(m->sel[k].seg_ok);
		free(m->sel[k].expavg);
	}
	spec_acc_destroy(m->acc);
	spec_plan_destroy(m->plan);
	free(m->block);
	free(m->hist);
	free(m->gather);
	free(m->hbins);
	free(m->rlg_counts);
	free(m->rlg_valid);
	free(m->rate);
	rf_close_reader(m->r);
	free(m);
}

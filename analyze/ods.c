/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * ods.c - operating deflection shapes of a run (see ods.h): the gyros'
 * frequencies and amplitudes from the Welch autospectra, then the phases
 * and coherences from cross-spectra at the lines found.
 */
#include "ods.h"
#include "peaks.h"
#include "../common/sha256.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ods_options_defaults(struct ods_options *o)
{
	memset(o, 0, sizeof(*o));
	specrun_opts_defaults(&o->run);
	o->run.cfg.fmax_Hz = 0; /* up to Nyquist: any dither frequency the run can hold */
	o->search_Hz = 5.0;
}

/* What pass 1 decides for one gyro. */
struct found {
	size_t line; /* line k of the cross-spectra */
	int largest; /* channel (index in the spectrum) with the largest tone */
	int ref;     /* phase reference channel */
	double f_Hz;
	double amp[ODS_MAX_LINES];
};

/* Median of the n values of v (v is reordered).  n > 0. */
static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

static double median(double *v, size_t n)
{
	qsort(v, n, sizeof(*v), cmp_double);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/*
 * Whether the tone at line k of amp stands out of the lines around it: the
 * median over +-max(2 search, 24 lines), leaving out +-6 lines (the widest
 * main lobe, flat-top's, is +-5), must be ODS_MIN_PROMINENCE_DB below it.
 * A flat band (a constant run, noise only) fails; a noise-free synthetic
 * tone (median 0) passes.  *db is the margin found.
 */
static bool prominent(const double *amp, size_t lines, size_t k, double search_lines, double *db)
{
	long w = (long)ceil(2 * search_lines) > 24 ? (long)ceil(2 * search_lines) : 24;
	double *v = dl_malloc((size_t)(2 * w + 1) * sizeof(double)), med;
	size_t n = 0;

	for (long j = (long)k - w; j <= (long)k + w; j++)
		if (j >= 1 && j < (long)lines && labs(j - (long)k) > 6)
			v[n++] = amp[j];
	med = n ? median(v, n) : 0;
	free(v);
	*db = med > 0 ? 20 * log10(amp[k] / med) : INFINITY;
	return *db >= ODS_MIN_PROMINENCE_DB;
}

/* Pass 1 for gyro g: frequency found, reference, amplitudes. */
static int locate(const struct specfile *s, const struct chantab *t, int g,
		  const struct ods_options *o, int forced_ref, const char *path, struct found *fd,
		  struct dl_err *err)
{
	const struct cht_gyro *gy = &t->gyro[g];
	double f0 = gy->dither_Hz, df = s->resolution_Hz, db;
	size_t N = (size_t)s->segment_length;
	struct pk_estimate e, best;
	enum win_type w;
	long lo, hi;

	memset(&best, 0, sizeof(best));
	if (win_parse(s->window, &w, err))
		return err->code;
	memset(fd, 0, sizeof(*fd));
	fd->largest = -1;
	for (int c = 0; c < s->n_channels; c++) {
		if (pk_estimate(s->peak + (size_t)c * s->n_lines, s->n_lines, df, w, N,
				f0 - o->search_Hz, f0 + o->search_Hz, &e, err)) {
			char why[sizeof(err->msg)];
			dl_strlcpy(why, err->msg, sizeof(why));
			return dl_fail(err, DL_EINVAL,
				       "%s: gyro %s (nominal %g Hz), channel %s: %s", path,
				       gy->name, f0, s->ch[c].name, why);
		}
		if (fd->largest < 0 || e.amplitude > best.amplitude) {
			fd->largest = c;
			best = e;
		}
	}
	lo = (long)ceil((f0 - o->search_Hz) / df - 1e-9);
	hi = (long)floor((f0 + o->search_Hz) / df + 1e-9);
	if (!(best.amplitude > 0))
		return dl_fail(err, DL_EINVAL,
			       "%s: gyro %s: no response at all within %g Hz of its nominal %g Hz "
			       "(every channel is zero there)",
			       path, gy->name, o->search_Hz, f0);
	if ((long)best.line <= lo || (long)best.line >= hi ||
	    !prominent(s->peak + (size_t)fd->largest * s->n_lines, s->n_lines, best.line,
		       o->search_Hz / df, &db))
		return dl_fail(
			err, DL_EINVAL,
			"%s: gyro %s: no dither tone found within %g Hz of its nominal %g Hz (the "
			"largest line there, %s at %.3f Hz, is %s): check the channel table's dither_Hz, "
			"widen --search or leave the gyro out (--gyro)",
			path, gy->name, o->search_Hz, f0, s->ch[fd->largest].name, best.freq_Hz,
			(long)best.line <= lo || (long)best.line >= hi
				? "at the edge of the band searched"
				: "not 20 dB above the level around it");
	fd->line = best.line;
	fd->f_Hz = best.freq_Hz;
	/* each channel on the lines next to the frequency found */
	for (int c = 0; c < s->n_channels; c++) {
		if (pk_estimate(s->peak + (size_t)c * s->n_lines, s->n_lines, df, w, N,
				fd->f_Hz - 1.5 * df, fd->f_Hz + 1.5 * df, &e, err)) {
			char why[sizeof(err->msg)];
			dl_strlcpy(why, err->msg, sizeof(why));
			return dl_fail(err, DL_EINVAL, "%s: gyro %s, channel %s: %s", path,
				       gy->name, s->ch[c].name, why);
		}
		fd->amp[c] = e.amplitude;
	}
	fd->ref = forced_ref >= 0 ? forced_ref : fd->largest;
	if (!(fd->amp[fd->ref] > 0))
		return dl_fail(
			err, DL_EINVAL,
			"%s: reference channel %s has no response at gyro %s's %.3f Hz "
			"(amplitude 0: dead or disconnected?): choose another with --reference",
			path, s->ch[fd->ref].name, gy->name, fd->f_Hz);
	return 0;
}

/* ------------------------------------------------------------ pass 2 */

/* The cross-spectra of all channels with each gyro's reference at one
 * line per gyro, over segments placed as the Welch engine places them. */
struct xspec {
	int nch, ng;
	size_t N, hop;
	enum spec_detrend detrend;
	double *buf; /* column-major: channel c's segment at buf + c N */
	size_t have;
	int64_t fed, last_nan; /* rows fed, last row with a missing sample (any channel) */
	double complex *tab;   /* ng x N: w[i] exp(-2 pi i k_g i / N) */
	double complex *tsum;  /* ng: sum of tab (the mean's transform) */
	double complex *tramp; /* ng: sum (i - c) tab (the slope's) */
	double t_sq;
	int ref[ODS_MAX_GYROS];
	double complex *X; /* ng x nch: this segment's lines */
	double complex *G; /* ng x nch: sum X_c conj(X_ref) */
	double *P;         /* ng x nch: sum |X_c|^2 */
	int64_t used, skipped;
};

static void xspec_init(struct xspec *x, const struct specfile *s, const struct found *fd, int ng)
{
	enum win_type w;
	double *win, c;
	struct dl_err err = DL_ERR_INIT;

	memset(x, 0, sizeof(*x));
	x->nch = s->n_channels;
	x->ng = ng;
	x->N = (size_t)s->segment_length;
	x->hop = (size_t)s->hop;
	spec_detrend_parse(s->detrend, &x->detrend, &err);
	win_parse(s->window, &w, &err);
	win = dl_malloc(x->N * sizeof(double));
	win_fill(w, win, x->N);
	x->buf = dl_malloc(x->N * (size_t)x->nch * sizeof(double));
	x->tab = dl_malloc(x->N * (size_t)ng * sizeof(double complex));
	x->tsum = dl_calloc((size_t)ng, sizeof(double complex));
	x->tramp = dl_calloc((size_t)ng, sizeof(double complex));
	x->X = dl_calloc((size_t)ng * (size_t)x->nch, sizeof(double complex));
	x->G = dl_calloc((size_t)ng * (size_t)x->nch, sizeof(double complex));
	x->P = dl_calloc((size_t)ng * (size_t)x->nch, sizeof(double));
	c = 0.5 * ((double)x->N - 1.0);
	for (size_t i = 0; i < x->N; i++)
		x->t_sq += ((double)i - c) * ((double)i - c);
	for (int g = 0; g < ng; g++) {
		x->ref[g] = fd[g].ref;
		for (size_t i = 0; i < x->N; i++) {
			/* the phase reduced modulo N keeps the twiddle exact */
			double ph = -2 * M_PI * (double)((fd[g].line * i) % x->N) / (double)x->N;
			double complex v = win[i] * cexp(I * ph);
			x->tab[(size_t)g * x->N + i] = v;
			x->tsum[g] += v;
			x->tramp[g] += ((double)i - c) * v;
		}
	}
	free(win);
	x->last_nan = -1;
}

static void xspec_release(struct xspec *x)
{
	free(x->buf);
	free(x->tab);
	free(x->tsum);
	free(x->tramp);
	free(x->X);
	free(x->G);
	free(x->P);
}

/* A full segment: its lines per channel, accumulated against each
 * gyro's reference; a segment with a missing sample in any channel is
 * skipped, so every channel's phase comes from the same segments. */
static void xspec_segment(struct xspec *x)
{
	size_t N = x->N;
	double c = 0.5 * ((double)N - 1.0);

	if (x->last_nan >= x->fed - (int64_t)N) {
		x->skipped++;
		return;
	}
	x->used++;
	for (int ch = 0; ch < x->nch; ch++) {
		const double *v = x->buf + (size_t)ch * N;
		double sx = 0, stx = 0, a, b;
		for (size_t i = 0; i < N; i++) {
			sx += v[i];
			stx += ((double)i - c) * v[i];
		}
		a = x->detrend == SPEC_DETREND_NONE ? 0 : sx / (double)N;
		b = x->detrend == SPEC_DETREND_LINEAR ? stx / x->t_sq : 0;
		for (int g = 0; g < x->ng; g++) {
			const double complex *t = x->tab + (size_t)g * N;
			double re = 0, im = 0;
			for (size_t i = 0; i < N; i++) {
				re += v[i] * creal(t[i]);
				im += v[i] * cimag(t[i]);
			}
			x->X[(size_t)g * x->nch + ch] = re + I * im - a * x->tsum[g] -
							b * x->tramp[g];
		}
	}
	for (int g = 0; g < x->ng; g++) {
		const double complex *X = x->X + (size_t)g * x->nch;
		double complex r = X[x->ref[g]];
		for (int ch = 0; ch < x->nch; ch++) {
			x->G[(size_t)g * x->nch + ch] += X[ch] * conj(r);
			x->P[(size_t)g * x->nch + ch] += creal(X[ch] * conj(X[ch]));
		}
	}
}

/* Feeds n rows of counts (stride: channels per row) of the selected
 * channels, converted with the table. */
static void xspec_feed(struct xspec *x, const int32_t *rows, size_t n, size_t stride,
		       const struct specfile *s, const struct chantab *t)
{
	size_t i = 0;

	while (i < n) {
		size_t k = x->N - x->have;
		if (k > n - i)
			k = n - i;
		for (int ch = 0; ch < x->nch; ch++) {
			const struct cht_channel *cc = &t->ch[s->ch[ch].index];
			double *dst = x->buf + (size_t)ch * x->N + x->have;
			const int32_t *src = rows + i * stride + s->ch[ch].index;
			for (size_t j = 0; j < k; j++) {
				int32_t v = src[j * stride];
				if (v == RF_MISSING) {
					dst[j] = 0;
					if (x->fed + (int64_t)j > x->last_nan)
						x->last_nan = x->fed + (int64_t)j;
				} else {
					dst[j] = (double)v * cc->conversion + cc->offset;
				}
			}
		}
		x->have += k;
		x->fed += (int64_t)k;
		i += k;
		if (x->have == x->N) {
			xspec_segment(x);
			for (int ch = 0; ch < x->nch; ch++)
				memmove(x->buf + (size_t)ch * x->N,
					x->buf + (size_t)ch * x->N + x->hop,
					(x->N - x->hop) * sizeof(double));
			x->have = x->N - x->hop;
		}
	}
}

static int cross_pass(struct rf_reader *r, const char *path, const struct specfile *s,
		      struct xspec *x, const struct dl_progress *prog, struct dl_err *err)
{
	const struct rf_meta *m = rf_meta(r);
	int64_t first = llround(s->time_from_s * m->sample_rate_Hz);
	int64_t end = llround(s->time_to_s * m->sample_rate_Hz), pos = first;
	size_t B = 16384, nc = (size_t)m->n_channels;
	int32_t *rows = dl_malloc(B * nc * sizeof(int32_t));
	char label[1100];
	int rc = 0;

	snprintf(label, sizeof(label), "cross-spectra %s", path);
	dl_progress_begin(prog, label, (uint64_t)(end - first));
	while (pos < end && !rc) {
		size_t n = end - pos < (int64_t)B ? (size_t)(end - pos) : B;
		if (!(rc = rf_read_counts(r, pos, n, rows, err))) {
			xspec_feed(x, rows, n, nc, s, rf_chantab(r));
			pos += (int64_t)n;
			dl_progress_update(prog, (uint64_t)(pos - first));
		}
	}
	dl_progress_end(prog);
	free(rows);
	return rc;
}

/* ------------------------------------------------------------ result */

static void fill_gyro(struct ods_gyro *og, const struct cht_gyro *gy, const struct specfile *s,
		      const struct found *fd, const struct xspec *x, int g)
{
	dl_strlcpy(og->name, gy->name, sizeof(og->name));
	og->axis = gy->axis;
	og->f_nominal_Hz = gy->dither_Hz;
	og->f_Hz = fd->f_Hz;
	og->reference = fd->ref;
	og->segments_used = x->used;
	og->segments_skipped = x->skipped;
	ods_gyro_alloc(og, s->n_channels);
	for (int c = 0; c < s->n_channels; c++) {
		struct ods_line *l = &og->line[c];
		double complex G = x->G[(size_t)g * x->nch + c];
		double pc = x->P[(size_t)g * x->nch + c], pr = x->P[(size_t)g * x->nch + fd->ref];
		dl_strlcpy(l->channel, s->ch[c].name, sizeof(l->channel));
		l->point = s->ch[c].point;
		l->axis = s->ch[c].axis;
		/* the reference's own line is real by construction: exactly 0 deg */
		l->resp = cabs(G) > 0 && c != fd->ref ? fd->amp[c] * G / cabs(G) : fd->amp[c];
		l->coherence = pc > 0 && pr > 0 ? creal(G * conj(G)) / (pc * pr) : 0;
		if (l->coherence > 1)
			l->coherence = 1; /* rounding of an exactly coherent pair */
	}
}

static void fill_set(struct ods_set *out, const struct specfile *s, const struct ods_options *o,
		     const char *path)
{
	dl_strlcpy(out->run_path, path, sizeof(out->run_path));
	dl_strlcpy(out->run_label, s->run_label, sizeof(out->run_label));
	dl_strlcpy(out->imu_serial, s->imu_serial, sizeof(out->imu_serial));
	out->sample_rate_Hz = s->sample_rate_Hz;
	out->resolution_Hz = s->resolution_Hz;
	dl_strlcpy(out->window, s->window, sizeof(out->window));
	out->segment_length = s->segment_length;
	out->time_from_s = s->time_from_s;
	out->time_to_s = s->time_to_s;
	snprintf(out->options, sizeof(out->options),
		 "window=%s resolution_Hz=%.10g overlap=%g detrend=%s span_s=%g:%g search_Hz=%g "
		 "reference=%s channels=%d",
		 s->window, s->resolution_Hz, s->overlap, s->detrend, s->time_from_s, s->time_to_s,
		 o->search_Hz, o->reference[0] ? o->reference : "largest", s->n_channels);
}

/* The forced reference's index in the spectrum, -1 for none. */
static int find_reference(const struct specfile *s, const char *name, const char *path, int *ref,
			  struct dl_err *err)
{
	*ref = -1;
	if (!name[0])
		return 0;
	for (int c = 0; c < s->n_channels; c++)
		if (!strcmp(s->ch[c].name, name))
			*ref = c;
	if (*ref < 0)
		return dl_fail(err, DL_EINVAL,
			       "%s: --reference %s: no such channel among the %d analysed (%s..%s)",
			       path, name, s->n_channels, s->ch[0].name,
			       s->ch[s->n_channels - 1].name);
	return 0;
}

/* The channel-table indices of the gyros asked for (all: every one). */
static int pick_gyros(const struct chantab *t, const struct ods_options *o, const char *path,
		      int *gi, int *ng, struct dl_err *err)
{
	*ng = o->n_gyros ? o->n_gyros : t->n_gyros < ODS_MAX_GYROS ? t->n_gyros : ODS_MAX_GYROS;
	for (int g = 0; g < *ng; g++) {
		gi[g] = o->n_gyros ? o->gyros[g] : g;
		if (gi[g] < 0 || gi[g] >= t->n_gyros)
			return dl_fail(err, DL_EINVAL, "%s: --gyro g%d: the run has %d gyro%s",
				       path, gi[g] + 1, t->n_gyros, t->n_gyros == 1 ? "" : "s");
	}
	return 0;
}

static int compute(struct rf_reader *r, const char *path, const struct ods_options *o,
		   struct ods_set *out, const struct dl_progress *prog, struct dl_err *err)
{
	const struct chantab *t = rf_chantab(r);
	int gi[ODS_MAX_GYROS], ng, ref, rc;
	struct found *fd = dl_calloc(ODS_MAX_GYROS, sizeof(*fd));
	struct specfile s;
	struct xspec x;

	memset(&x, 0, sizeof(x));
	memset(&s, 0, sizeof(s));
	rc = pick_gyros(t, o, path, gi, &ng, err);
	if (!rc)
		rc = specrun_compute(r, path, &o->run, &s, prog, err);
	if (!rc)
		rc = pk_check_spectrum(&s, path, err);
	if (!rc)
		rc = find_reference(&s, o->reference, path, &ref, err);
	for (int g = 0; g < ng && !rc; g++)
		rc = locate(&s, t, gi[g], o, ref, path, &fd[g], err);
	if (!rc) {
		xspec_init(&x, &s, fd, ng);
		rc = cross_pass(r, path, &s, &x, prog, err);
	}
	if (!rc && x.used == 0)
		rc = dl_fail(err, DL_EINVAL,
			     "%s: no segment of %lld samples is free of gaps in every channel "
			     "(%lld skipped): no phases can be measured; try a finer --resolution "
			     "or a --span without gaps",
			     path, (long long)s.segment_length, (long long)x.skipped);
	if (!rc)
		rc = sha256_file_progress(path, out->run_sha256, prog, err);
	if (!rc) {
		fill_set(out, &s, o, path);
		out->ngyro = ng;
		for (int g = 0; g < ng; g++)
			fill_gyro(&out->gyro[g], &t->gyro[gi[g]], &s, &fd[g], &x, g);
	}
	xspec_release(&x);
	spf_release(&s);
	free(fd);
	return rc;
}

int ods_compute(const char *run_path, const struct ods_options *o, struct ods_set *out,
		const struct dl_progress *prog, struct dl_err *err)
{
	struct rf_reader *r;
	int rc;

	memset(out, 0, sizeof(*out));
	if (o->run.cfg.average != SPEC_AVG_RMS)
		return dl_fail(
			err, DL_EINVAL,
			"%s: --average %s: an ODS needs linear (rms) averaging, the only one "
			"that keeps the cross-spectrum's phase",
			run_path, spec_average_name(o->run.cfg.average));
	if (!(o->search_Hz > 0))
		return dl_fail(err, DL_EINVAL, "search band %g Hz is not positive", o->search_Hz);
	if (!(r = rf_open(run_path, 0, err)))
		return err->code ? err->code : DL_EINVAL;
	if (rf_chantab(r)->n_gyros == 0)
		rc = dl_fail(err, DL_EINVAL,
			     "%s: the run's channel table has no gyros, so no dither frequencies "
			     "to take shapes at ([gyro N] sections, formats/channel-table.md)",
			     run_path);
	else
		rc = compute(r, run_path, o, out, prog, err);
	rf_close_reader(r);
	if (rc)
		ods_set_release(out);
	return rc;
}

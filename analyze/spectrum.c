/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * spectrum.c - the Welch engine: FFT plan shared by all channels, one
 * streaming accumulator per channel (see spectrum.h for the scaling).
 */
#include "spectrum.h"
#include "../formats/specfile.h"
#include "../common/outfile.h"

#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* FFTW's planner and wisdom functions are not thread-safe. */
static pthread_mutex_t planner_lock = PTHREAD_MUTEX_INITIALIZER;

struct spec_plan {
	struct spec_config cfg;
	size_t n; /* segment length */
	size_t hop;
	size_t lines; /* kept lines 0..lines-1 */
	double *window;
	struct win_metrics wm;
	fftw_plan fft;
	/* DFT lines 0..lines-1 of w[i] and of (i - (n-1)/2) w[i]: detrending
	 * after the transform, X = DFT(x w) - a W - b T, saves a pass */
	fftw_complex *wdft, *tdft;
	double t_sq; /* sum (i - (n-1)/2)^2 */
};

struct spec_acc {
	const struct spec_plan *p;
	double *buf; /* current segment: have samples */
	size_t have;
	int64_t fed;      /* samples fed so far */
	int64_t last_nan; /* absolute index of the last missing sample */
	double *in;       /* FFT input, fftw_malloc'ed */
	fftw_complex *out;
	double *acc; /* averaged |X|^2, lines values */
	int64_t n_avg;
	int64_t n_skip;
};

void spec_config_defaults(struct spec_config *c)
{
	memset(c, 0, sizeof(*c));
	c->resolution_Hz = 0.5;
	c->fmax_Hz = 800.0;
	c->window = WIN_HANN;
	c->overlap = 0.5;
	c->average = SPEC_AVG_RMS;
	c->exp_averages = 8;
	c->detrend = SPEC_DETREND_MEAN;
}

static const char *const avg_names[] = { "rms", "peak-hold", "exponential" };
static const char *const detrend_names[] = { "none", "mean", "linear" };

const char *spec_average_name(enum spec_average a)
{
	return (unsigned)a < 3 ? avg_names[a] : "?";
}

const char *spec_detrend_name(enum spec_detrend d)
{
	return (unsigned)d < 3 ? detrend_names[d] : "?";
}

static int parse_name(const char *s, const char *const *names, int n)
{
	for (int i = 0; i < n; i++)
		if (!strcasecmp(s, names[i])) /* "Hann" as "hann" */
			return i;
	return -1;
}

/* Index of s in the three names, or names[to] when s is alias (an older
 * spelling); else DL_EINVAL "unknown WHAT 's' (use LIST)". */
static int parse_choice(const char *s, const char *const *names, const char *alias, int to,
			const char *what, const char *list, struct dl_err *err)
{
	int i = parse_name(s, names, 3);

	if (i < 0 && !strcasecmp(s, alias))
		i = to;
	if (i < 0)
		return dl_fail(err, DL_EINVAL, "unknown %s '%s' (use %s)", what, s, list);
	return i;
}

int spec_average_parse(const char *s, enum spec_average *a, struct dl_err *err)
{
	int i = parse_choice(s, avg_names, "linear", SPEC_AVG_RMS, "averaging",
			     "rms, peak-hold or exponential", err);

	if (i < 0)
		return i;
	*a = (enum spec_average)i;
	return 0;
}

int spec_detrend_parse(const char *s, enum spec_detrend *d, struct dl_err *err)
{
	int i = parse_choice(s, detrend_names, "constant", SPEC_DETREND_MEAN, "detrend",
			     "none, mean or linear", err);

	if (i < 0)
		return i;
	*d = (enum spec_detrend)i;
	return 0;
}

const char *spec_default_wisdom_path(void)
{
	static char path[4096];
	const char *e = getenv("DITHERLAB_FFTW_WISDOM");

	if (e)
		return e;
	if ((e = getenv("XDG_CACHE_HOME")) && *e)
		snprintf(path, sizeof(path), "%s/ditherlab/fftw-wisdom", e);
	else if ((e = getenv("HOME")) && *e)
		snprintf(path, sizeof(path), "%s/.cache/ditherlab/fftw-wisdom", e);
	else
		path[0] = 0;
	return path;
}

/* Saves wisdom through common/outfile (a temporary name created
 * exclusively, renamed at once when complete), creating the directory.
 * Failure only costs planning time next run, so it is ignored. */
static void save_wisdom(const char *path)
{
	struct dl_err err = DL_ERR_INIT;
	struct outfile of;
	char dir[4096];
	char *slash;
	FILE *f;

	dl_strlcpy(dir, path, sizeof(dir));
	slash = strrchr(dir, '/');
	if (slash && slash != dir) {
		*slash = 0;
		char *q = strrchr(dir, '/');
		if (q && q != dir) { /* ~/.cache, then ~/.cache/ditherlab */
			*q = 0;
			mkdir(dir, 0755);
			*q = '/';
		}
		mkdir(dir, 0755);
	}
	if (outfile_begin(&of, path, true, &err))
		return;
	if (!(f = outfile_fopen(&of))) {
		outfile_abort(&of);
		return;
	}
	fftw_export_wisdom_to_file(f);
	if (fclose(f) != 0)
		outfile_abort(&of);
	else
		outfile_commit_now(&of, &err); /* a cache, not one of the command's outputs */
}

static int make_fft(struct spec_plan *p)
{
	const char *wis = p->cfg.wisdom_path;
	unsigned flags = p->cfg.measure ? FFTW_MEASURE : FFTW_ESTIMATE;
	double *in = fftw_malloc(p->n * sizeof(double));
	fftw_complex *out = fftw_malloc((p->n / 2 + 1) * sizeof(fftw_complex));
	char *before = NULL, *after = NULL;

	if (!in || !out) {
		fftw_free(in);
		fftw_free(out);
		return DL_ENOMEM;
	}
	pthread_mutex_lock(&planner_lock);
	if (wis && *wis) {
		fftw_import_wisdom_from_filename(wis);
		before = fftw_export_wisdom_to_string();
	}
	p->fft = fftw_plan_dft_r2c_1d((int)p->n, in, out, flags);
	if (wis && *wis && p->fft) {
		after = fftw_export_wisdom_to_string();
		if (!before || !after || strcmp(before, after))
			save_wisdom(wis);
	}
	pthread_mutex_unlock(&planner_lock);
	free(before);
	free(after);
	fftw_free(in);
	fftw_free(out);
	return p->fft ? 0 : DL_EIO;
}

static int check_config(const struct spec_config *c, size_t *n, struct dl_err *err)
{
	double ratio;

	if (!(c->sample_rate_Hz > 0) || !isfinite(c->sample_rate_Hz))
		return dl_fail(err, DL_EINVAL, "sample rate %g Hz is not positive",
			       c->sample_rate_Hz);
	if (!(c->resolution_Hz > 0) || !isfinite(c->resolution_Hz))
		return dl_fail(err, DL_EINVAL, "resolution %g Hz is not positive",
			       c->resolution_Hz);
	ratio = c->sample_rate_Hz / c->resolution_Hz;
	if (fabs(ratio - round(ratio)) > SPEC_RESOLUTION_TOL * ratio) {
		/* the two whole segment lengths around the asked one; printed
		 * with 10 digits, each is within the tolerance of fs / N */
		double lo = floor(ratio) >= 1 ? floor(ratio) : 1, hi = ceil(ratio);

		return dl_fail(
			err, DL_EINVAL,
			"resolution %g Hz does not divide the sample rate %g Hz (segment length %.4f samples); "
			"use %.10g Hz (%.0f samples) or %.10g Hz (%.0f samples): a resolution within %g relative "
			"of sample rate / N is taken as exactly that",
			c->resolution_Hz, c->sample_rate_Hz, ratio, c->sample_rate_Hz / hi, hi,
			c->sample_rate_Hz / lo, lo, SPEC_RESOLUTION_TOL);
	}
	if (ratio < 8 || ratio > SPF_MAX_SEGMENT)
		return dl_fail(
			err, DL_EINVAL,
			"segment length %.0f samples (sample rate / resolution) is out of range 8..%d",
			ratio, SPF_MAX_SEGMENT);
	if (!(c->overlap >= 0 && c->overlap < 1))
		return dl_fail(err, DL_EINVAL, "overlap %g is not in [0, 1)", c->overlap);
	if (c->fmax_Hz < 0 || !isfinite(c->fmax_Hz))
		return dl_fail(err, DL_EINVAL, "fmax %g Hz is negative", c->fmax_Hz);
	if (c->average == SPEC_AVG_EXPONENTIAL && c->exp_averages < 1)
		return dl_fail(err, DL_EINVAL,
			       "exponential averaging needs a time constant of at least 1 segment");
	*n = (size_t)round(ratio);
	return 0;
}

/* DFTs of the window and of the window times a centred ramp. */
static void trend_transforms(struct spec_plan *p)
{
	double *in = fftw_malloc(p->n * sizeof(double));
	fftw_complex *out = fftw_malloc((p->n / 2 + 1) * sizeof(fftw_complex));
	double c = 0.5 * ((double)p->n - 1.0);

	if (!in || !out) {
		fprintf(stderr, "ditherlab: out of memory\n");
		abort();
	}
	p->wdft = fftw_malloc(p->lines * sizeof(fftw_complex));
	p->tdft = fftw_malloc(p->lines * sizeof(fftw_complex));
	p->t_sq = 0;
	memcpy(in, p->window, p->n * sizeof(double));
	fftw_execute_dft_r2c(p->fft, in, out);
	memcpy(p->wdft, out, p->lines * sizeof(fftw_complex));
	for (size_t i = 0; i < p->n; i++) {
		in[i] = ((double)i - c) * p->window[i];
		p->t_sq += ((double)i - c) * ((double)i - c);
	}
	fftw_execute_dft_r2c(p->fft, in, out);
	memcpy(p->tdft, out, p->lines * sizeof(fftw_complex));
	fftw_free(in);
	fftw_free(out);
}

struct spec_plan *spec_plan_create(const struct spec_config *c, struct dl_err *err)
{
	struct spec_plan *p;
	size_t n = 0, nyq_lines;
	int rc;

	if (check_config(c, &n, err))
		return NULL;
	p = dl_calloc(1, sizeof(*p));
	p->cfg = *c;
	p->cfg.wisdom_path = NULL; /* not kept: caller's string */
	/* the resolution used is exactly fs / N (the asked one is within
	 * SPEC_RESOLUTION_TOL of it): line frequencies are k fs / N */
	p->cfg.resolution_Hz = c->sample_rate_Hz / (double)n;
	p->n = n;
	p->hop = (size_t)llround((double)n * (1.0 - c->overlap));
	if (p->hop < 1)
		p->hop = 1;
	if (p->hop > n)
		p->hop = n;
	nyq_lines = n / 2 + 1;
	p->lines = nyq_lines;
	if (c->fmax_Hz > 0) {
		size_t l = (size_t)floor(c->fmax_Hz / p->cfg.resolution_Hz + 1e-9) + 1;
		if (l < p->lines)
			p->lines = l;
	}
	p->window = dl_malloc(n * sizeof(double));
	win_fill(c->window, p->window, n);
	win_metrics(p->window, n, &p->wm);
	p->cfg.wisdom_path = c->wisdom_path;
	rc = make_fft(p);
	p->cfg.wisdom_path = NULL;
	if (rc) {
		dl_fail(err, rc, "FFTW could not plan a %zu-point transform", n);
		spec_plan_destroy(p);
		return NULL;
	}
	trend_transforms(p);
	return p;
}

void spec_plan_destroy(struct spec_plan *p)
{
	if (!p)
		return;
	if (p->fft) {
		pthread_mutex_lock(&planner_lock);
		fftw_destroy_plan(p->fft);
		pthread_mutex_unlock(&planner_lock);
	}
	fftw_free(p->wdft);
	fftw_free(p->tdft);
	free(p->window);
	free(p);
}

const struct spec_config *spec_plan_config(const struct spec_plan *p)
{
	return &p->cfg;
}
size_t spec_plan_segment_length(const struct spec_plan *p)
{
	return p->n;
}
size_t spec_plan_hop(const struct spec_plan *p)
{
	return p->hop;
}
size_t spec_plan_lines(const struct spec_plan *p)
{
	return p->lines;
}
const struct win_metrics *spec_plan_window(const struct spec_plan *p)
{
	return &p->wm;
}

double spec_plan_enbw_Hz(const struct spec_plan *p)
{
	return p->wm.nenbw_bins * p->cfg.resolution_Hz;
}

struct spec_acc *spec_acc_create(const struct spec_plan *p)
{
	struct spec_acc *a = dl_calloc(1, sizeof(*a));

	a->p = p;
	a->buf = dl_malloc(p->n * sizeof(double));
	a->in = fftw_malloc(p->n * sizeof(double));
	a->out = fftw_malloc((p->n / 2 + 1) * sizeof(fftw_complex));
	if (!a->in || !a->out) {
		fprintf(stderr, "ditherlab: out of memory\n");
		abort();
	}
	a->acc = dl_malloc(p->lines * sizeof(double));
	spec_acc_reset(a);
	return a;
}

void spec_acc_destroy(struct spec_acc *a)
{
	if (!a)
		return;
	free(a->buf);
	fftw_free(a->in);
	fftw_free(a->out);
	free(a->acc);
	free(a);
}

void spec_acc_reset(struct spec_acc *a)
{
	a->have = 0;
	a->fed = 0;
	a->last_nan = -1;
	a->n_avg = 0;
	a->n_skip = 0;
	memset(a->acc, 0, a->p->lines * sizeof(double));
}

/* in = window * segment, returning the trend (mean a, slope b) that
 * subtract_trend() removes from the transform. */
/* in = x w; returns sum x.  Four partial sums and restrict pointers let
 * the compiler vectorise the loop. */
static double window_sum(const double *restrict x, const double *restrict w, double *restrict in,
			 size_t n)
{
	double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
	size_t i = 0;

	for (; i + 4 <= n; i += 4) {
		in[i] = x[i] * w[i];
		in[i + 1] = x[i + 1] * w[i + 1];
		in[i + 2] = x[i + 2] * w[i + 2];
		in[i + 3] = x[i + 3] * w[i + 3];
		s0 += x[i];
		s1 += x[i + 1];
		s2 += x[i + 2];
		s3 += x[i + 3];
	}
	for (; i < n; i++) {
		in[i] = x[i] * w[i];
		s0 += x[i];
	}
	return (s0 + s1) + (s2 + s3);
}

/* in = window * segment, returning the trend (mean a, slope b) that
 * subtract_trend() removes from the transform. */
static void window_segment(const struct spec_plan *p, const double *x, double *in, double *a,
			   double *b)
{
	size_t n = p->n;
	double sx, stx = 0, c = 0.5 * ((double)n - 1.0);

	sx = window_sum(x, p->window, in, n);
	if (p->cfg.detrend == SPEC_DETREND_LINEAR)
		for (size_t i = 0; i < n; i++)
			stx += ((double)i - c) * x[i];
	*a = p->cfg.detrend == SPEC_DETREND_NONE ? 0.0 : sx / (double)n;
	*b = p->cfg.detrend == SPEC_DETREND_LINEAR ? stx / p->t_sq : 0.0;
}

/* The DFT of a window times a line a + b (i - c), subtracted. */
static void subtract_trend(const struct spec_plan *p, fftw_complex *out, double a, double b)
{
	for (size_t k = 0; k < p->lines; k++) {
		out[k][0] -= a * p->wdft[k][0] + b * p->tdft[k][0];
		out[k][1] -= a * p->wdft[k][1] + b * p->tdft[k][1];
	}
}

static void process_segment(struct spec_acc *a)
{
	const struct spec_plan *p = a->p;
	int64_t start = a->fed - (int64_t)p->n;
	double ta, tb;

	if (a->last_nan >= start) {
		a->n_skip++;
		return;
	}
	window_segment(p, a->buf, a->in, &ta, &tb);
	fftw_execute_dft_r2c(p->fft, a->in, a->out);
	if (ta != 0 || tb != 0)
		subtract_trend(p, a->out, ta, tb);
	a->n_avg++;
	for (size_t k = 0; k < p->lines; k++) {
		double re = a->out[k][0], im = a->out[k][1];
		double pw = re * re + im * im;
		switch (p->cfg.average) {
		case SPEC_AVG_PEAK_HOLD:
			if (pw > a->acc[k] || a->n_avg == 1)
				a->acc[k] = pw;
			break;
		case SPEC_AVG_EXPONENTIAL: {
			int64_t tau = a->n_avg < p->cfg.exp_averages ? a->n_avg
								     : p->cfg.exp_averages;
			a->acc[k] += (pw - a->acc[k]) / (double)tau;
			break;
		}
		default: a->acc[k] += pw;
		}
	}
}

/* Called when the segment buffer is full: average it, keep the overlap. */
static void segment_full(struct spec_acc *a)
{
	const struct spec_plan *p = a->p;

	process_segment(a);
	memmove(a->buf, a->buf + p->hop, (p->n - p->hop) * sizeof(double));
	a->have = p->n - p->hop;
}

void spec_acc_feed(struct spec_acc *a, const double *x, size_t n, size_t stride)
{
	size_t i = 0;

	while (i < n) {
		size_t k = a->p->n - a->have, j;
		double *dst = a->buf + a->have;
		if (k > n - i)
			k = n - i;
		for (j = 0; j < k; j++) {
			double v = x[(i + j) * stride];
			if (isnan(v))
				a->last_nan = a->fed + (int64_t)j;
			dst[j] = v;
		}
		a->have += k;
		a->fed += (int64_t)k;
		i += k;
		if (a->have == a->p->n)
			segment_full(a);
	}
}

void spec_acc_feed_counts(struct spec_acc *a, const int32_t *rows, size_t n, size_t stride,
			  double conversion, double offset, int32_t missing)
{
	size_t i = 0;

	while (i < n) {
		size_t k = a->p->n - a->have, j;
		double *dst = a->buf + a->have;
		const int32_t *src = rows + i * stride;
		if (k > n - i)
			k = n - i;
		for (j = 0; j < k; j++) {
			int32_t c = src[j * stride];
			if (c == missing) {
				a->last_nan = a->fed + (int64_t)j;
				dst[j] = NAN;
			} else {
				dst[j] = (double)c * conversion + offset;
			}
		}
		a->have += k;
		a->fed += (int64_t)k;
		i += k;
		if (a->have == a->p->n)
			segment_full(a);
	}
}

int64_t spec_acc_averages(const struct spec_acc *a)
{
	return a->n_avg;
}
int64_t spec_acc_skipped(const struct spec_acc *a)
{
	return a->n_skip;
}

void spec_acc_result(const struct spec_acc *a, enum spec_quantity q, double *out)
{
	const struct spec_plan *p = a->p;
	double s1 = p->wm.sum, s2 = p->wm.sum_sq, fs = p->cfg.sample_rate_Hz;
	double norm = 1.0;

	if (p->cfg.average == SPEC_AVG_RMS && a->n_avg > 0)
		norm = 1.0 / (double)a->n_avg;
	for (size_t k = 0; k < p->lines; k++) {
		bool edge = k == 0 || (p->n % 2 == 0 && k == p->n / 2);
		double x = a->acc[k] * norm * (edge ? 1.0 : 2.0);
		double pw = x / (s1 * s1);
		switch (q) {
		case SPEC_Q_PEAK: out[k] = sqrt(pw * (k == 0 ? 1.0 : 2.0)); break;
		case SPEC_Q_RMS: out[k] = sqrt(pw); break;
		case SPEC_Q_POWER: out[k] = pw; break;
		case SPEC_Q_PSD: out[k] = x / (fs * s2); break;
		case SPEC_Q_ASD: out[k] = sqrt(x / (fs * s2)); break;
		}
	}
}

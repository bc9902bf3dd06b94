/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * peaks.c - kernel-inversion peak estimates and the coupled-vibration peak
 * tables (see peaks.h).
 */
#include "peaks.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Solves K(1-d)/K(d) = r for d in [0, 0.5]. */
static double solve_delta(enum win_type t, size_t n, double r)
{
	double lo = 0.0, hi = 0.5;

	if (r <= win_kernel(t, n, 1.0) / win_kernel(t, n, 0.0))
		return 0.0;
	if (r >= 1.0)
		return 0.5;
	for (int i = 0; i < 60; i++) {
		double mid = 0.5 * (lo + hi);
		double g = win_kernel(t, n, 1.0 - mid) / win_kernel(t, n, mid);
		if (g < r)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

int pk_estimate(const double *amp, size_t lines, double df, enum win_type t, size_t n, double f_lo,
		double f_hi, struct pk_estimate *e, struct dl_err *err)
{
	long lo = (long)ceil(f_lo / df - 1e-9), hi = (long)floor(f_hi / df + 1e-9);
	size_t k;
	int s;
	double d, r;

	if (lo < 0)
		lo = 0;
	if (hi > (long)lines - 1)
		hi = (long)lines - 1;
	if (hi < lo)
		return dl_fail(err, DL_EINVAL,
			       "no spectral line between %g and %g Hz (spectrum ends at %g Hz)",
			       f_lo, f_hi, (double)(lines - 1) * df);
	k = (size_t)lo;
	for (long i = lo; i <= hi; i++)
		if (amp[i] > amp[k])
			k = (size_t)i;
	if (k == 0 || k + 1 >= lines)
		return dl_fail(err, DL_EINVAL,
			       "largest line near %g Hz is at the edge of the spectrum",
			       (double)k * df);
	if (!(amp[k] > 0)) {
		memset(e, 0, sizeof(*e));
		e->freq_Hz = (double)k * df;
		e->line = k;
		return 0;
	}
	s = amp[k + 1] >= amp[k - 1] ? 1 : -1;
	r = amp[k + s] / amp[k];
	d = solve_delta(t, n, r);
	e->line = k;
	e->delta_bins = s * d;
	e->freq_Hz = ((double)k + s * d) * df;
	e->amplitude = amp[k] * win_kernel(t, n, 0.0) / win_kernel(t, n, d);
	e->amplitude_rms = e->amplitude / sqrt(2.0);
	return 0;
}

void pk_options_defaults(struct pk_options *o)
{
	memset(o, 0, sizeof(*o));
	o->search_Hz = 5.0;
}

int pk_parse_coupled(struct pk_options *o, const char *spec, struct dl_err *err)
{
	const char *p = spec;

	while (*p) {
		char axis = p[0], *end;
		double f;
		if (!strchr("xyz", axis) || axis == 0 || p[1] != '=')
			return dl_fail(
				err, DL_EINVAL,
				"coupled frequencies '%s': expected AXIS=HZ[,AXIS=HZ...] with axis x, y or z",
				spec);
		f = strtod(p + 2, &end);
		if (end == p + 2 || !(f > 0) || (*end && *end != ','))
			return dl_fail(err, DL_EINVAL,
				       "coupled frequencies '%s': bad frequency for axis %c", spec,
				       axis);
		o->coupled_Hz[axis - 'x'] = f;
		p = *end ? end + 1 : end;
	}
	return 0;
}

void pk_table_release(struct pk_table *t)
{
	free(t->rows);
	memset(t, 0, sizeof(*t));
}

static int find_channel(const struct specfile *s, const char *name)
{
	for (int i = 0; i < s->n_channels; i++)
		if (!strcmp(s->ch[i].name, name))
			return i;
	return -1;
}

static int estimate_in(const struct specfile *s, int ch, double f0, double search,
		       struct pk_estimate *e, struct dl_err *err)
{
	enum win_type w;
	int rc = win_parse(s->window, &w, err);

	if (rc)
		return rc;
	rc = pk_estimate(s->peak + (size_t)ch * s->n_lines, s->n_lines, s->resolution_Hz, w,
			 (size_t)s->segment_length, f0 - search, f0 + search, e, err);
	if (rc) {
		char why[sizeof(err->msg)];
		dl_strlcpy(why, err->msg, sizeof(why));
		return dl_fail(err, rc, "channel %s, %g Hz component: %s", s->ch[ch].name, f0, why);
	}
	return 0;
}

/* Nominal frequency of the coupled component of `axis`, or 0. */
static double coupled_freq(const struct specfile *s, const struct pk_options *o, char axis)
{
	if (axis >= 'x' && axis <= 'z' && o->coupled_Hz[axis - 'x'] > 0)
		return o->coupled_Hz[axis - 'x'];
	for (int g = 0; g < s->n_gyros; g++)
		if (s->gyro[g].axis == axis)
			return s->gyro[g].dither_Hz;
	return 0;
}

/* Appends the rows of one channel: its coupled component, or its
 * same-direction components. */
static int add_rows(struct pk_table *t, const struct specfile *b, const struct specfile *a,
		    const struct pk_options *o, int ch, bool coupled, struct dl_err *err)
{
	const struct spf_channel *c = &b->ch[ch];
	double fc = coupled_freq(b, o, c->axis), f0s[CHT_MAX_GYROS + 1];
	int ach = -1, rc, nf = 0;

	if (a && (ach = find_channel(a, c->name)) < 0)
		return dl_fail(err, DL_EINVAL,
			       "channel %s of the first spectrum is not in the second", c->name);
	if (coupled && a && fabs(coupled_freq(a, o, c->axis) - fc) > 1e-9)
		return dl_fail(
			err, DL_EINVAL,
			"the spectra's gyro tables put different dither "
			"frequencies on the %c axis (%g Hz before, %g Hz after): the coupled "
			"components would not compare; give them with --coupled",
			c->axis, fc, coupled_freq(a, o, c->axis));
	if (coupled && !(fc > 0))
		return dl_fail(
			err, DL_EINVAL,
			"no gyro has sensitive axis %c: give the coupled frequency with --coupled",
			c->axis);
	if (coupled)
		f0s[nf++] = fc;
	else
		for (int g = 0; g < b->n_gyros; g++)
			if (fabs(b->gyro[g].dither_Hz - fc) > 1e-9)
				f0s[nf++] = b->gyro[g].dither_Hz;
	for (int i = 0; i < nf; i++) {
		struct pk_row *r = &t->rows[t->n_rows];
		memset(r, 0, sizeof(*r));
		r->channel = ch;
		r->point = c->point;
		r->axis = c->axis;
		memcpy(r->name, c->name, sizeof(r->name));
		r->nominal_Hz = f0s[i];
		r->coupled = coupled;
		if ((rc = estimate_in(b, ch, f0s[i], o->search_Hz, &r->before, err)))
			return rc;
		if (a) {
			if ((rc = estimate_in(a, ach, f0s[i], o->search_Hz, &r->after, err)))
				return rc;
			r->reduction = r->before.amplitude > 0
					     ? (r->before.amplitude - r->after.amplitude) /
						       r->before.amplitude
					     : 0;
		}
		t->n_rows++;
	}
	return 0;
}

static void summarise(struct pk_table *t)
{
	t->max_row = -1;
	for (int i = 0; i < t->n_rows; i++) {
		const struct pk_row *r = &t->rows[i];
		if (!r->coupled)
			continue;
		t->n_coupled++;
		if (!t->compare)
			continue;
		t->n_attenuated += r->reduction > 0;
		t->n_over_half += r->reduction > 0.5;
		if (t->max_row < 0 || r->reduction > t->max_reduction) {
			t->max_reduction = r->reduction;
			t->max_row = i;
		}
	}
}

int pk_check_spectrum(const struct specfile *s, const char *name, struct dl_err *err)
{
	for (int c = 0; c < s->n_channels; c++) {
		const double *amp = s->peak + (size_t)c * s->n_lines;

		if (s->ch[c].n_averages < 1)
			return dl_fail(err, DL_EINVAL,
				       "%s: channel %s: no segment averaged: "
				       "%.3f s of data (%.3f..%.3f s) against a segment of %lld "
				       "samples (%g s at %g Hz resolution)%s",
				       name, s->ch[c].name, s->time_to_s - s->time_from_s,
				       s->time_from_s, s->time_to_s, (long long)s->segment_length,
				       s->sample_rate_Hz > 0
					       ? (double)s->segment_length / s->sample_rate_Hz
					       : 0,
				       s->resolution_Hz,
				       s->ch[c].n_skipped ? "; every segment touches a gap" : "");
		for (size_t k = 0; k < s->n_lines; k++)
			if (!(amp[k] >= 0) || isinf(amp[k]))
				return dl_fail(err, DL_EINVAL,
					       "%s: channel %s: amplitude %g at "
					       "%g Hz is not a finite non-negative number",
					       name, s->ch[c].name, amp[k],
					       s->freq_Hz ? s->freq_Hz[k]
							  : (double)k * s->resolution_Hz);
	}
	return 0;
}

/* The fewest averages of any channel of s (INT64_MAX for none). */
static int64_t fewest_averages(const struct specfile *s, int64_t least)
{
	for (int i = 0; s && i < s->n_channels; i++)
		if (s->ch[i].n_averages < least)
			least = s->ch[i].n_averages;
	return least;
}

int pk_table_build(const struct specfile *before, const struct specfile *after,
		   const struct pk_options *o, struct pk_table *t, struct dl_err *err)
{
	int rc = 0;

	memset(t, 0, sizeof(*t));
	t->compare = after != NULL;
	t->rows = dl_calloc((size_t)before->n_channels * (size_t)(before->n_gyros + 1),
			    sizeof(*t->rows));
	t->search_Hz = o->search_Hz;
	memcpy(t->window, before->window, sizeof(t->window));
	t->resolution_Hz = before->resolution_Hz;
	/* "at least N averages" holds for both inputs */
	t->min_averages = fewest_averages(after, fewest_averages(before, INT64_MAX));
	if ((rc = pk_check_spectrum(before,
				    *before->source_file ? before->source_file
							 : "the first spectrum",
				    err)) ||
	    (after && (rc = pk_check_spectrum(after,
					      *after->source_file ? after->source_file
								  : "the second spectrum",
					      err))))
		return rc;
	if (after && fabs(after->resolution_Hz - before->resolution_Hz) > 1e-9)
		return dl_fail(err, DL_EINVAL,
			       "the spectra have different resolutions (%g and %g Hz)",
			       before->resolution_Hz, after->resolution_Hz);
	for (int pass = 0; pass < 2 && !rc; pass++)
		for (int i = 0; i < before->n_channels && !rc; i++)
			rc = add_rows(t, before, after, o, i, pass == 0, err);
	if (!rc)
		summarise(t);
	return rc;
}

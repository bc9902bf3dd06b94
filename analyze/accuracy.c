/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * accuracy.c - std of non-overlapping window means, bias, Table 10 trend.
 * See accuracy.h.
 */
#include "accuracy.h"
#include "chisq.h"
#include "ksum.h"

#include <math.h>
#include <stdlib.h>

/* Sample index range [*i0, *i1) of the span; sample i covers
 * [i tau0, (i + 1) tau0). */
static int span_indices(size_t n, double tau0, const struct accuracy_opts *o, size_t *i0,
			size_t *i1, struct dl_err *err)
{
	double t0 = o->t_start_s, t1 = o->t_end_s > 0 ? o->t_end_s : INFINITY;
	double a, b;

	if (!(t0 >= 0) || !(t1 > t0))
		return dl_fail(err, DL_EINVAL, "time span %g..%g s is empty", t0, t1);
	a = ceil(t0 / tau0 - 1e-9);
	b = floor(t1 / tau0 + 1e-9);
	*i0 = a < (double)n ? (size_t)a : n;
	*i1 = b < (double)n ? (size_t)b : n;
	if (*i1 <= *i0)
		return dl_fail(err, DL_EINVAL,
			       "time span %g..%g s holds no sample of "
			       "the %g s record",
			       t0, t1, n * tau0);
	return 0;
}

int accuracy_compute(const double *rate, size_t n, double tau0, const struct accuracy_opts *opts,
		     struct accuracy_result *res, struct dl_err *err)
{
	struct accuracy_opts o = opts ? *opts : (struct accuracy_opts){ 0 };
	double mf, conf;
	size_t m, i0 = 0, i1 = 0, nw, k = 0;
	struct ksum sum = { 0, 0 }, msum = { 0, 0 };
	double ss = 0;
	double *means;
	int rc;

	if (o.window_s == 0)
		o.window_s = 100;
	conf = o.confidence > 0 ? o.confidence : erf(M_SQRT1_2);
	if (!(tau0 > 0))
		return dl_fail(err, DL_EINVAL, "sample interval %g s is not positive", tau0);
	mf = o.window_s / tau0;
	if (!(mf >= 1) || fabs(mf - round(mf)) > 1e-9 * mf)
		return dl_fail(err, DL_EINVAL,
			       "window %g s is not a whole number of "
			       "%g s samples",
			       o.window_s, tau0);
	m = (size_t)round(mf);
	if ((rc = span_indices(n, tau0, &o, &i0, &i1, err)))
		return rc;
	*res = (struct accuracy_result){ .window_s = o.window_s,
					 .t_start_s = i0 * tau0,
					 .t_end_s = i1 * tau0 };
	for (size_t i = i0; i < i1; i++)
		if (!isnan(rate[i])) {
			ksum_add(&sum, rate[i]);
			res->n_valid++;
		}
	if (!res->n_valid)
		return dl_fail(err, DL_EINVAL, "no valid sample in %g..%g s", res->t_start_s,
			       res->t_end_s);
	res->bias = ksum_value(&sum) / res->n_valid;
	nw = (i1 - i0) / m;
	res->tail_samples = (i1 - i0) - nw * m;
	means = dl_malloc((nw ? nw : 1) * sizeof *means);
	for (size_t w = 0; w < nw; w++) {
		struct ksum s = { 0, 0 };
		size_t j;

		for (j = 0; j < m && !isnan(rate[i0 + w * m + j]); j++)
			ksum_add(&s, rate[i0 + w * m + j] - res->bias);
		if (j < m) {
			res->n_gapped++;
			continue;
		}
		means[k] = ksum_value(&s) / m;
		ksum_add(&msum, means[k++]);
	}
	res->n_windows = k;
	res->accuracy = res->lo = res->hi = NAN;
	if (k >= 2) {
		double mean = ksum_value(&msum) / k;

		for (size_t w = 0; w < k; w++)
			ss += (means[w] - mean) * (means[w] - mean);
		res->accuracy = sqrt(ss / (k - 1));
		chisq_dev_interval(res->accuracy, (double)(k - 1), conf, &res->lo, &res->hi);
	}
	free(means);
	return 0;
}

double accuracy_two_windows(const struct accuracy_result *r, double tau0)
{
	double half = floor((r->t_end_s - r->t_start_s) / 2 / tau0) * tau0;

	return half >= 2 * tau0 ? half : 0;
}

enum accuracy_trend accuracy_trend(double before, double after, double threshold)
{
	double slack = 1e-9 * threshold;

	if (before - after >= threshold - slack)
		return TREND_IMPROVEMENT;
	if (after - before > threshold + slack)
		return TREND_DEGRADATION;
	return TREND_SMALL;
}

const char *accuracy_trend_name(enum accuracy_trend t)
{
	switch (t) {
	case TREND_IMPROVEMENT: return "Improvement";
	case TREND_DEGRADATION: return "Degradation";
	default: return "Small perturbation";
	}
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyroreport.c - result tables of the gyro analysis.  See gyroreport.h.
 *
 * Numbers go into the tables at full precision (%.17g) and each column
 * rounds them for display (restab_col_format), so the HDF5 result file
 * keeps every digit while the printed tables stay readable.  A fitted
 * noise term the data do not resolve (NNLS puts it at 0, or the slope
 * reading finds no region) is stored as NaN and shown as "not resolved",
 * never as a 0 that reads like a measured value.
 */
#include "gyroreport.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NOT_RESOLVED "not resolved"

/* Display formats of columns first..first+n-1 of t. */
static void formats(struct restab *t, int first, const char *const *fmt, int n)
{
	for (int i = 0; i < n; i++)
		if (fmt[i])
			restab_col_format(t, first + i, fmt[i], NULL);
}

/* A fitted coefficient, or NaN when the fit gives the term no weight. */
static double resolved(double c)
{
	return c > 0 && isfinite(c) ? c : NAN;
}

void gyroreport_confidence_text(double confidence, char *buf, size_t n)
{
	double one_sigma = erf(M_SQRT1_2);

	if (!(confidence > 0) || fabs(confidence - one_sigma) < 1e-12)
		snprintf(buf, n, "%.7g %% (1 sigma, erf(1/sqrt 2))", 100 * one_sigma);
	else
		snprintf(buf, n, "%.10g %%", 100 * confidence);
}

const char *gyroreport_alpha_name(int alpha)
{
	switch (alpha) {
	case 2: return "white PM (quantization)";
	case 1: return "flicker PM";
	case 0: return "white FM (angle random walk)";
	case -1: return "flicker FM (bias instability)";
	case -2: return "random walk FM (rate random walk)";
	case -3: return "flicker walk FM";
	case -4: return "random run FM (rate ramp)";
	}
	return "?";
}

struct restab *gyroreport_allan_table(const char *input, const char *gyro, enum allan_dev dev,
				      const struct allan_point *p, size_t n,
				      const struct allan_info *info, double confidence)
{
	static const char *const fmt[] = { "%.7g", NULL, "%.12g", "%.7g", "%.7g", "%.4g" };
	char conf[64];
	static const char *const cols[] = { "tau_s", "m",     "dev_deg_h", "lo_deg_h", "hi_deg_h",
					    "edf",   "alpha", "noise",     "n_terms" };
	char title[1200];
	struct restab *t;

	snprintf(title, sizeof title, "%s %s %s", input, gyro, allan_dev_name(dev));
	t = restab_create(title, 9, cols);
	formats(t, 0, fmt, 6);
	for (size_t i = 0; i < n; i++) {
		char al[16];
		bool none = isnan(p[i].edf) && !p[i].alpha_measured; /* --no-ci */

		snprintf(al, sizeof al, "%d", p[i].alpha);
		restab_row(t, "%.17g\t%zu\t%.17g\t%.17g\t%.17g\t%.17g\t%s\t%s%s\t%zu", p[i].tau,
			   p[i].m, p[i].dev, p[i].lo, p[i].hi, p[i].edf, none ? "-" : al,
			   none ? "-" : gyroreport_alpha_name(p[i].alpha),
			   none || p[i].alpha_measured ? "" : " (carried)", p[i].n_terms);
	}
	gyroreport_confidence_text(confidence, conf, sizeof conf);
	restab_note(t,
		    "%zu samples (%zu missing, %zu gap-free segments), tau0 %g s, "
		    "mean %.7g deg/h; deviations in deg/h; interval: chi-square on the "
		    "Greenhall EDF for the noise identified at each tau, at %s confidence",
		    info->n, info->n - info->n_valid, info->n_segments, info->tau0, info->mean,
		    conf);
	return t;
}

int gyroreport_noise(const struct allan *a, int threads, struct noise_model *slopes,
		     struct noise_model *fit, struct dl_err *err)
{
	size_t nm = allan_taus(ALLAN_TAUS_OCTAVE, a, NULL, 0), np;
	size_t *m = dl_malloc((nm ? nm : 1) * sizeof *m);
	struct allan_point *p = dl_malloc((nm ? nm : 1) * sizeof *p);
	struct allan_opts o = { 0, threads, false };
	int rc;

	allan_taus(ALLAN_TAUS_OCTAVE, a, m, nm);
	rc = allan_compute(a, ALLAN_OADEV, m, nm, &o, p, &np, err);
	if (!rc) {
		noiseid_read_slopes(p, np, slopes);
		rc = noiseid_fit(p, np, fit, err);
	}
	free(m);
	free(p);
	return rc;
}

struct restab *gyroreport_noise_table(const char *input, const char *gyro,
				      const struct noise_model *slopes,
				      const struct noise_model *fit)
{
	static const char *const fmt[] = { "%.5g", "%.2g", "%.6g", "%.5g", "%.2g" };
	static const char *const cols[] = { "term",          "unit", "slope_reading", "slope_sigma",
					    "read_at_tau_s", "fit",  "fit_sigma" };
	char title[1200];
	struct restab *t;

	snprintf(title, sizeof title, "%s %s noise coefficients (IEEE 952/647)", input, gyro);
	t = restab_create(title, 7, cols);
	formats(t, 2, fmt, 5);
	restab_col_format(t, 2, "%.5g", NOT_RESOLVED);
	restab_col_format(t, 5, "%.5g", NOT_RESOLVED);
	for (int k = 0; k < NOISE_NTERMS; k++)
		restab_row(t, "%s\t%s\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g", noiseid_term_name(k),
			   noiseid_term_unit(k), slopes->coef[k], slopes->sigma[k],
			   slopes->tau_read[k], resolved(fit->coef[k]),
			   isnan(resolved(fit->coef[k])) ? NAN : fit->sigma[k]);
	restab_note(t,
		    "slope reading: fixed-slope line through the OADEV points whose "
		    "local slope is within 1/8 of the term's (bias instability: minimum "
		    "/ 0.664); fit: EDF-weighted non-negative least squares of the "
		    "five-term Allan variance; sigmas ignore the correlation between "
		    "overlapping taus (optimistic); not resolved: the slope reading "
		    "found no region, or the fit gives the term no weight (NaN in "
		    "HDF5, null in JSON)");
	return t;
}

struct restab *gyroreport_summary_create(void)
{
	static const char *const cols[] = { "input",          "gyro",
					    "bias_deg_h",     "bias_instability_deg_h",
					    "arw_deg_rt_h",   "rrw_deg_h_rt_h",
					    "accuracy_deg_h", "accuracy_window_s" };
	struct restab *t = restab_create("Gyro summary (Table 6 style)", 8, cols);

	restab_col_format(t, 2, "%.7g", NULL);
	for (int c = 3; c < 6; c++)
		restab_col_format(t, c, "%.5g", NOT_RESOLVED);
	restab_col_format(t, 6, "%.5g", NULL);
	restab_col_format(t, 7, "%g", NULL);
	restab_note(t,
		    "bias instability, ARW, RRW: the five-term fit; not resolved: "
		    "the fit gives the term no weight (the data do not show it)");
	return t;
}

void gyroreport_summary_row(struct restab *t, const char *input, const char *gyro,
			    const struct noise_model *fit, const struct accuracy_result *acc)
{
	restab_row(t, "%s\t%s\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g", input, gyro, acc->bias,
		   resolved(fit->coef[NOISE_BI]), resolved(fit->coef[NOISE_ARW]),
		   resolved(fit->coef[NOISE_RRW]), acc->accuracy, acc->window_s);
}

struct restab *gyroreport_accuracy_create(double confidence)
{
	static const char *const cols[] = { "input",    "gyro",           "span_s",
					    "windows",  "gapped_windows", "accuracy_deg_h",
					    "lo_deg_h", "hi_deg_h",       "bias_deg_h" };
	static const char *const fmt[] = { "%.7g", "%.7g", "%.7g", "%.7g" };
	struct restab *t = restab_create("Gyro accuracy", 9, cols);
	char conf[64];

	formats(t, 5, fmt, 4);
	gyroreport_confidence_text(confidence, conf, sizeof conf);
	restab_note(t,
		    "accuracy: standard deviation (N-1) of the non-overlapping "
		    "window means; interval: chi-square with N-1 dof at %s "
		    "confidence; bias: mean rate",
		    conf);
	return t;
}

void gyroreport_accuracy_row(struct restab *t, const char *input, const char *gyro,
			     const char *span, const struct accuracy_result *r)
{
	restab_row(t, "%s\t%s\t%s\t%zu\t%zu\t%.17g\t%.17g\t%.17g\t%.17g", input, gyro, span,
		   r->n_windows, r->n_gapped, r->accuracy, r->lo, r->hi, r->bias);
}

/* "g1 (y axis, 490 Hz), g2 (x axis, 570 Hz)" */
static void describe_gyros(const struct gyro_id *g, int n, char *buf, size_t len)
{
	size_t k = 0;

	buf[0] = 0;
	for (int i = 0; i < n && k < len; i++) {
		k += snprintf(buf + k, len - k, "%s%s", i ? ", " : "", g[i].name);
		if (k < len && (g[i].axis || g[i].dither_Hz > 0))
			k += snprintf(buf + k, len - k, " (%c axis, %g Hz)",
				      g[i].axis ? g[i].axis : '?', g[i].dither_Hz);
	}
}

/* Every gyro has an axis. */
static bool all_axes(const struct gyro_id *g, int n)
{
	for (int i = 0; i < n; i++)
		if (!g[i].axis)
			return false;
	return true;
}

/* No axis twice (two gyros on one axis cannot pair by axis). */
static bool distinct_axes(const struct gyro_id *g, int n)
{
	for (int i = 0; i < n; i++)
		for (int j = 0; j < i; j++)
			if (g[j].axis == g[i].axis)
				return false;
	return true;
}

int gyroreport_pair_gyros(const char *ref_path, const struct gyro_id *ref, int nref,
			  const char *other_path, const struct gyro_id *other, int nother,
			  int *perm, struct dl_err *err)
{
	/* axes known on both sides: by axis or not at all; names only pair
	 * series that carry no axis (text and .npy inputs) */
	bool by_axis = all_axes(ref, nref) && all_axes(other, nother);
	bool can = !by_axis || (distinct_axes(ref, nref) && distinct_axes(other, nother));
	char a[512], b[512];

	if (nref == 0 && nother == 0)
		return 0;
	for (int i = 0; i < nref && nref == nother && can; i++) {
		perm[i] = -1;
		for (int j = 0; j < nother && perm[i] < 0; j++)
			if (by_axis ? ref[i].axis == other[j].axis
				    : !strcmp(ref[i].name, other[j].name))
				perm[i] = j;
		if (perm[i] < 0)
			break;
		if (i == nref - 1)
			return 0;
	}
	describe_gyros(ref, nref, a, sizeof a);
	describe_gyros(other, nother, b, sizeof b);
	return dl_fail(err, DL_EINVAL,
		       "%s and %s: the gyros do not pair by %s: %s has %s; %s has %s", ref_path,
		       other_path, by_axis ? "sensitive axis" : "name", ref_path, a, other_path, b);
}

void gyroreport_pair_name(char *out, size_t n, const char *before, const char *after)
{
	if (!strcmp(before, after))
		snprintf(out, n, "%s", before);
	else
		snprintf(out, n, "%s / %s", before, after);
}

static struct restab *table10_rows(const struct t10_entry *e, int n, double threshold)
{
	static const char *const cols[] = { "test",        "gyro",         "before_deg_h",
					    "after_deg_h", "change_deg_h", "trend" };
	struct restab *t = restab_create(
		"Repeatability of the measured accuracy "
		"(Table 10)",
		6, cols);
	static const char *const fmt[] = { "%.4e", "%.4e", "%.3e" };

	formats(t, 2, fmt, 3);

	for (int i = 0; i < n; i++)
		restab_row(t, "%s\t%s\t%.17g\t%.17g\t%.17g\t%s", e[i].test, e[i].gyro, e[i].before,
			   e[i].after, e[i].after - e[i].before,
			   accuracy_trend_name(accuracy_trend(e[i].before, e[i].after, threshold)));
	restab_note(t,
		    "trend: Improvement if the accuracy improved by at least "
		    "%g deg/h, Degradation if it got worse by more, else Small "
		    "perturbation",
		    threshold);
	return t;
}

int gyroreport_t10_pair(const char *before_path, const struct t10_gyro *b, int nb,
			const char *after_path, const struct t10_gyro *a, int na, const char *test,
			struct t10_entry **e, int *ne, struct dl_err *err)
{
	struct gyro_id *ib = dl_calloc(nb + 1, sizeof *ib), *ia = dl_calloc(na + 1, sizeof *ia);
	int *perm = dl_malloc((nb + 1) * sizeof *perm), rc;

	for (int g = 0; g < nb; g++)
		ib[g] = (struct gyro_id){ b[g].name, b[g].axis, b[g].dither_Hz };
	for (int g = 0; g < na; g++)
		ia[g] = (struct gyro_id){ a[g].name, a[g].axis, a[g].dither_Hz };
	rc = gyroreport_pair_gyros(before_path, ib, nb, after_path, ia, na, perm, err);
	if (!rc) {
		*e = dl_realloc(*e, (*ne + nb + 1) * sizeof **e);
		for (int g = 0; g < nb; g++) {
			struct t10_entry *x = &(*e)[(*ne)++];
			const struct t10_gyro *y = &a[perm[g]];

			dl_strlcpy(x->test, test, sizeof x->test);
			gyroreport_pair_name(x->gyro, sizeof x->gyro, b[g].name, y->name);
			x->before = b[g].accuracy;
			x->after = y->accuracy;
		}
	}
	free(ib);
	free(ia);
	free(perm);
	return rc;
}

/* per-gyro aggregates of the Table 10 rows */
struct t10_mean {
	const char *name;
	int n, trend[3];
	double before, after;
};

static struct restab *table10_summary(const struct t10_entry *e, int n, double threshold)
{
	static const char *const cols[] = { "gyro",
					    "tests",
					    "mean_before_deg_h",
					    "mean_after_deg_h",
					    "mean_change_deg_h",
					    "improvement",
					    "small_perturbation",
					    "degradation" };
	struct t10_mean *g = dl_calloc(n ? n : 1, sizeof *g);
	int ng = 0, tot[3] = { 0, 0, 0 };
	struct restab *t = restab_create("Table 10 summary", 8, cols);
	static const char *const fmt[] = { "%.4e", "%.4e", "%.3e" };

	formats(t, 2, fmt, 3);

	for (int i = 0; i < n; i++) {
		int k = 0, tr = accuracy_trend(e[i].before, e[i].after, threshold);

		while (k < ng && strcmp(g[k].name, e[i].gyro))
			k++;
		if (k == ng)
			g[ng++].name = e[i].gyro;
		g[k].n++;
		g[k].trend[tr]++;
		tot[tr]++;
		g[k].before += e[i].before;
		g[k].after += e[i].after;
	}
	for (int k = 0; k < ng; k++)
		restab_row(t, "%s\t%d\t%.17g\t%.17g\t%.17g\t%d\t%d\t%d", g[k].name, g[k].n,
			   g[k].before / g[k].n, g[k].after / g[k].n,
			   (g[k].after - g[k].before) / g[k].n, g[k].trend[TREND_IMPROVEMENT],
			   g[k].trend[TREND_SMALL], g[k].trend[TREND_DEGRADATION]);
	restab_note(t,
		    "%d improvement, %d small perturbation, %d degradation of %d "
		    "comparisons (threshold %g deg/h)",
		    tot[TREND_IMPROVEMENT], tot[TREND_SMALL], tot[TREND_DEGRADATION], n, threshold);
	free(g);
	return t;
}

void gyroreport_table10(const struct t10_entry *e, int n, double threshold, struct restab **table,
			struct restab **summary)
{
	*table = table10_rows(e, n, threshold);
	*summary = table10_summary(e, n, threshold);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tables.c - Table 9 and Table 10 across a campaign's pairs (tables.h).
 *
 * The statistics are over the values the pair tables print: a reader who
 * takes the reduction ratios of one measuring axis from every pair's
 * Table 9 and averages them gets the campaign's mean.  Standard
 * deviations are sample ones (N-1); the interval of a mean change of
 * accuracy is Student's t with N-1 degrees of freedom (analyze/tdist), as
 * a campaign has few tests per gyro.
 */
#include "tables.h"
#include "cattab.h"
#include "../analyze/tdist.h"
#include "../formats/provenance.h"
#include "../formats/tablecsv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* mean, sample std, min, max of the finite x[0..n); returns how many */
static int stats(const double *x, int n, double *mean, double *sd, double *lo, double *hi)
{
	double s = 0, ss = 0;
	int k = 0;

	*lo = INFINITY;
	*hi = -INFINITY;
	for (int i = 0; i < n; i++)
		if (isfinite(x[i])) {
			s += x[i];
			k++;
			*lo = fmin(*lo, x[i]);
			*hi = fmax(*hi, x[i]);
		}
	*mean = k ? s / k : NAN;
	for (int i = 0; i < n; i++)
		if (isfinite(x[i]))
			ss += (x[i] - *mean) * (x[i] - *mean);
	*sd = k > 1 ? sqrt(ss / (k - 1)) : NAN;
	if (!k)
		*lo = *hi = NAN;
	return k;
}

static double num(const char *s)
{
	char *end;
	double v = strtod(s, &end);

	return end != s && !*end ? v : NAN;
}

/* ------------------------------------------------------------ Table 9 */

struct t9_axis {
	char point[16], axis[8], nominal[32];
	double *pct; /* per pair, NaN where the pair has no such axis */
};

static int load_peaks(const struct ctab_pair *p, struct t9_axis **ax, int *nax, int npairs, int pi,
		      struct dl_err *err)
{
	static const char *const cols[] = { "component",         "point", "axis", "nominal_Hz",
					    "reduction_percent", NULL };
	struct tcsv csv;
	const struct tcsv_table *t;
	int c[5], rc;

	if ((rc = tcsv_load(&csv, p->peaks_csv, err))) {
		tcsv_release(&csv);
		return rc;
	}
	if (!(t = tcsv_find(&csv, cols, c))) {
		tcsv_release(&csv);
		return dl_fail(err, DL_EINVAL,
			       "%s: not a before/after peak table (no reduction_percent column)",
			       p->peaks_csv);
	}
	for (size_t r = 0; r < t->nrow; r++) {
		int k;

		if (strcmp(tcsv_cell(t, r, c[0]), "coupled"))
			continue;
		for (k = 0; k < *nax; k++)
			if (!strcmp((*ax)[k].point, tcsv_cell(t, r, c[1])) &&
			    !strcmp((*ax)[k].axis, tcsv_cell(t, r, c[2])))
				break;
		if (k == *nax) {
			if (*nax == CTAB_MAX_AXES) {
				tcsv_release(&csv);
				return dl_fail(err, DL_EINVAL, "%s: more than %d measuring axes",
					       p->peaks_csv, CTAB_MAX_AXES);
			}
			*ax = dl_realloc(*ax, (size_t)(*nax + 1) * sizeof **ax);
			memset(&(*ax)[k], 0, sizeof **ax);
			dl_strlcpy((*ax)[k].point, tcsv_cell(t, r, c[1]), sizeof(*ax)[k].point);
			dl_strlcpy((*ax)[k].axis, tcsv_cell(t, r, c[2]), sizeof(*ax)[k].axis);
			dl_strlcpy((*ax)[k].nominal, tcsv_cell(t, r, c[3]), sizeof(*ax)[k].nominal);
			(*ax)[k].pct = dl_malloc((size_t)npairs * sizeof(double));
			for (int i = 0; i < npairs; i++)
				(*ax)[k].pct[i] = NAN;
			(*nax)++;
		}
		(*ax)[k].pct[pi] = num(tcsv_cell(t, r, c[4]));
	}
	tcsv_release(&csv);
	return 0;
}

static void table9(struct ctab *out, const struct ctab_pair *p, int n, struct t9_axis *ax, int nax)
{
	const char **cols = dl_malloc((size_t)(n + 8) * sizeof *cols);
	char(*pc)[96] = dl_malloc((size_t)n * sizeof *pc);
	struct cattab_row row = { .len = 0 };
	int nc = 0, every = 0, over = 0, best = -1, pairs_with = 0;
	double sum = 0, cnt = 0;

	cols[nc++] = "point";
	cols[nc++] = "axis";
	cols[nc++] = "nominal_Hz";
	cols[nc++] = "pairs";
	for (int i = 0; i < n; i++) {
		snprintf(pc[i], sizeof pc[i], "%s_percent", p[i].name);
		cols[nc++] = pc[i];
	}
	cols[nc++] = "mean_percent";
	cols[nc++] = "std_percent";
	cols[nc++] = "min_percent";
	cols[nc++] = "max_percent";
	out->t9 = restab_create("Table 9 across pairs: reduction ratio of the coupled component",
				nc, cols);
	for (int i = 0; i < n; i++)
		pairs_with += p[i].peaks_csv != NULL;
	for (int k = 0; k < nax; k++) {
		double m, sd, lo, hi;
		int got = stats(ax[k].pct, n, &m, &sd, &lo, &hi);
		bool all = got == pairs_with;

		cattab_cell(&row, "%s", ax[k].point);
		cattab_cell(&row, "%s", ax[k].axis);
		cattab_cell(&row, "%s", ax[k].nominal);
		cattab_cell(&row, "%d", got);
		for (int i = 0; i < n; i++) {
			if (isfinite(ax[k].pct[i]))
				cattab_cell(&row, "%.10g", ax[k].pct[i]);
			else
				cattab_cell(&row, "%s", "");
			all &= !isfinite(ax[k].pct[i]) || ax[k].pct[i] > 0;
		}
		cattab_cell(&row, "%.10g", m);
		cattab_cell(&row, "%.10g", sd);
		cattab_cell(&row, "%.10g", lo);
		cattab_cell(&row, "%.10g", hi);
		cattab_add(out->t9, &row);
		if (k < CTAB_MAX_AXES) {
			snprintf(out->axis[k], sizeof out->axis[k], "%s%s", ax[k].point,
				 ax[k].axis);
			out->ax_mean[k] = m;
			out->ax_min[k] = lo;
			out->ax_max[k] = hi;
			out->naxes = k + 1;
		}
		for (int i = 0; i < n; i++)
			if (isfinite(ax[k].pct[i])) {
				sum += ax[k].pct[i];
				cnt++;
			}
		every += got && all;
		over += m > 50;
		if (isfinite(m) && (best < 0 || m > out->ax_mean[best]))
			best = k;
	}
	restab_note(out->t9,
		    "reduction ratio (before - after) / before in percent, as each pair's Table 9 "
		    "prints it; std: sample standard deviation (N-1) over the pairs");
	if (best >= 0) {
		char where[16];

		dl_strlcpy(where, out->axis[best], sizeof where);
		snprintf(out->verdict[out->nverdict++], sizeof out->verdict[0],
			 "Coupled vibration (Table 9) over %d pairs: reduced at %d of %d measuring "
			 "axes in every pair, by %.1f %% on average; %d axes by more than 50 %% on "
			 "average; the largest mean reduction %.1f %% at %s (%s Hz).",
			 pairs_with, every, nax, cnt ? sum / cnt : NAN, over, out->ax_mean[best],
			 where, ax[best].nominal);
	}
	restab_note(out->t9, "%s", best >= 0 ? out->verdict[out->nverdict - 1] : "no coupled rows");
	free(cols);
	free(pc);
}

/* Per pair: the summary of its Table 9, from the same values. */
static void table9_pairs(struct ctab *out, const struct ctab_pair *p, int n, struct t9_axis *ax,
			 int nax)
{
	static const char *const cols[] = { "pair",       "imu_serial", "test",        "axes",
					    "attenuated", "over_half",  "max_percent", "max_at" };
	struct cattab_row row = { .len = 0 };

	out->t9_pairs = restab_create("Table 9 per pair", 8, cols);
	for (int i = 0; i < n; i++) {
		int axes = 0, att = 0, over = 0, best = -1;

		if (!p[i].peaks_csv)
			continue;
		for (int k = 0; k < nax; k++) {
			double v = ax[k].pct[i];

			if (!isfinite(v))
				continue;
			axes++;
			att += v > 0;
			over += v > 50;
			if (best < 0 || v > ax[best].pct[i])
				best = k;
		}
		cattab_cell(&row, "%s", p[i].name);
		cattab_cell(&row, "%s", p[i].imu_serial);
		cattab_cell(&row, "%s", p[i].test);
		cattab_cell(&row, "%d", axes);
		cattab_cell(&row, "%d", att);
		cattab_cell(&row, "%d", over);
		cattab_cell(&row, "%.10g", best >= 0 ? ax[best].pct[i] : NAN);
		cattab_cell(&row, "%s%s", best >= 0 ? ax[best].point : "",
			    best >= 0 ? ax[best].axis : "");
		cattab_add(out->t9_pairs, &row);
	}
	restab_note(out->t9_pairs, "attenuated: reduction > 0; over_half: reduction > 50 %%");
}

/* ------------------------------------------------------------ Table 10 */

struct t10_row {
	int pair;
	char test[32], gyro[16], before[40], after[40], change[40], trend[40];
};

static int load_accuracy(const struct ctab_pair *p, int pi, struct t10_row **rows, int *nrows,
			 struct dl_err *err)
{
	static const char *const cols[] = { "test",        "gyro",         "before_deg_h",
					    "after_deg_h", "change_deg_h", "trend",
					    NULL };
	struct tcsv csv;
	const struct tcsv_table *t;
	int c[6], rc;

	if ((rc = tcsv_load(&csv, p->accuracy_csv, err))) {
		tcsv_release(&csv);
		return rc;
	}
	if (!(t = tcsv_find(&csv, cols, c))) {
		tcsv_release(&csv);
		return dl_fail(
			err, DL_EINVAL,
			"%s: no Table 10 in it (test, gyro, before_deg_h, after_deg_h, "
			"change_deg_h, trend): the pair's runs hold no two accuracy windows?",
			p->accuracy_csv);
	}
	for (size_t r = 0; r < t->nrow; r++) {
		struct t10_row *x;

		*rows = dl_realloc(*rows, (size_t)(*nrows + 1) * sizeof **rows);
		x = &(*rows)[(*nrows)++];
		x->pair = pi;
		dl_strlcpy(x->test, tcsv_cell(t, r, c[0]), sizeof x->test);
		dl_strlcpy(x->gyro, tcsv_cell(t, r, c[1]), sizeof x->gyro);
		dl_strlcpy(x->before, tcsv_cell(t, r, c[2]), sizeof x->before);
		dl_strlcpy(x->after, tcsv_cell(t, r, c[3]), sizeof x->after);
		dl_strlcpy(x->change, tcsv_cell(t, r, c[4]), sizeof x->change);
		dl_strlcpy(x->trend, tcsv_cell(t, r, c[5]), sizeof x->trend);
	}
	tcsv_release(&csv);
	return 0;
}

static void table10(struct ctab *out, const struct ctab_pair *p, struct t10_row *rows, int nrows)
{
	static const char *const tcols[] = {
		"pair",         "imu_serial",  "test",         "gyro",
		"before_deg_h", "after_deg_h", "change_deg_h", "trend"
	};
	static const char *const gcols[] = { "gyro",
					     "comparisons",
					     "mean_before_deg_h",
					     "mean_after_deg_h",
					     "mean_change_deg_h",
					     "std_change_deg_h",
					     "ci_lo_deg_h",
					     "ci_hi_deg_h",
					     "improvement",
					     "small_perturbation",
					     "degradation",
					     "verdict" };
	struct cattab_row row = { .len = 0 };
	double *b = dl_malloc((size_t)(nrows + 1) * sizeof *b),
	       *a = dl_malloc((size_t)(nrows + 1) * sizeof *a),
	       *d = dl_malloc((size_t)(nrows + 1) * sizeof *d);
	char better[256] = "", worse[256] = "", same[256] = "";

	out->t10_tests = restab_create("Table 10 across tests", 8, tcols);
	for (int i = 0; i < nrows; i++) {
		const struct t10_row *x = &rows[i];

		cattab_cell(&row, "%s", p[x->pair].name);
		cattab_cell(&row, "%s", p[x->pair].imu_serial);
		cattab_cell(&row, "%s", x->test);
		cattab_cell(&row, "%s", x->gyro);
		cattab_cell(&row, "%s", x->before);
		cattab_cell(&row, "%s", x->after);
		cattab_cell(&row, "%s", x->change);
		cattab_cell(&row, "%s", x->trend);
		cattab_add(out->t10_tests, &row);
		int g;
		for (g = 0; g < out->ngyros; g++)
			if (!strcmp(out->gyro[g], x->gyro))
				break;
		if (g == out->ngyros && g < CTAB_MAX_GYROS)
			dl_strlcpy(out->gyro[out->ngyros++], x->gyro, sizeof out->gyro[0]);
	}
	out->t10 = restab_create("Table 10 across tests per gyro", 12, gcols);
	for (int g = 0; g < out->ngyros; g++) {
		int n = 0, imp = 0, sp = 0, deg = 0;
		double mb, ma, md, sd, lo, hi, ci_lo, ci_hi, unused;
		const char *verdict;

		for (int i = 0; i < nrows; i++) {
			if (strcmp(rows[i].gyro, out->gyro[g]))
				continue;
			b[n] = num(rows[i].before);
			a[n] = num(rows[i].after);
			d[n] = num(rows[i].change);
			imp += !strcmp(rows[i].trend, "Improvement");
			deg += !strcmp(rows[i].trend, "Degradation");
			sp += !strcmp(rows[i].trend, "Small perturbation");
			n++;
		}
		stats(b, n, &mb, &unused, &lo, &hi);
		stats(a, n, &ma, &unused, &lo, &hi);
		n = stats(d, n, &md, &sd, &lo, &hi);
		tdist_mean_interval(md, sd, n, out->confidence, &ci_lo, &ci_hi);
		verdict = n < 2     ? "one test: no interval"
			: ci_hi < 0 ? "better after"
			: ci_lo > 0 ? "worse after"
				    : "no significant change";
		out->g_mean[g] = md;
		out->g_lo[g] = ci_lo;
		out->g_hi[g] = ci_hi;
		cattab_cell(&row, "%s", out->gyro[g]);
		cattab_cell(&row, "%d", n);
		cattab_cell(&row, "%.10g", mb);
		cattab_cell(&row, "%.10g", ma);
		cattab_cell(&row, "%.10g", md);
		cattab_cell(&row, "%.10g", sd);
		cattab_cell(&row, "%.10g", ci_lo);
		cattab_cell(&row, "%.10g", ci_hi);
		cattab_cell(&row, "%d", imp);
		cattab_cell(&row, "%d", sp);
		cattab_cell(&row, "%d", deg);
		cattab_cell(&row, "%s", verdict);
		cattab_add(out->t10, &row);
		char *list = verdict[0] == 'b' ? better : verdict[0] == 'w' ? worse : same;
		size_t len = strlen(list);
		snprintf(list + len, 256 - len, "%s%s", len ? ", " : "", out->gyro[g]);
	}
	restab_note(out->t10,
		    "change = after - before (negative: more accurate after); interval: Student t "
		    "with N-1 degrees of freedom at %g %% on the mean change; better/worse after "
		    "when the interval excludes 0",
		    100 * out->confidence);
	if (out->ngyros)
		snprintf(out->verdict[out->nverdict++], sizeof out->verdict[0],
			 "Gyro accuracy (Table 10) over %d comparisons: better after for %s; worse "
			 "after for %s; no significant change for %s (%g %% interval of the mean "
			 "change).",
			 nrows, better[0] ? better : "none", worse[0] ? worse : "none",
			 same[0] ? same : "none", 100 * out->confidence);
	free(b);
	free(a);
	free(d);
}

/* ------------------------------------------------------------ per IMU */

static void builds(struct ctab *out, const struct ctab_pair *p, int n, const struct t9_axis *ax,
		   int nax, const struct t10_row *rows, int nrows)
{
	static const char *const cols[] = { "imu_serial",           "pairs",
					    "coupled_mean_percent", "coupled_min_percent",
					    "coupled_max_percent",  "over_half",
					    "axis_values",          "improvement",
					    "small_perturbation",   "degradation" };
	struct cattab_row row = { .len = 0 };
	double *v = dl_malloc((size_t)(n * nax + 1) * sizeof *v);

	out->builds = restab_create("Per IMU build", 10, cols);
	for (int i = 0; i < n; i++) {
		int seen = 0, pairs = 0, nv = 0, over = 0, imp = 0, sp = 0, deg = 0;
		double m, sd, lo, hi;

		for (int j = 0; j < i; j++)
			seen |= !strcmp(p[j].imu_serial, p[i].imu_serial);
		if (seen)
			continue;
		for (int j = i; j < n; j++) {
			if (strcmp(p[j].imu_serial, p[i].imu_serial))
				continue;
			pairs++;
			for (int k = 0; k < nax; k++)
				if (isfinite(ax[k].pct[j])) {
					v[nv++] = ax[k].pct[j];
					over += ax[k].pct[j] > 50;
				}
			for (int r = 0; r < nrows; r++)
				if (rows[r].pair == j) {
					imp += !strcmp(rows[r].trend, "Improvement");
					deg += !strcmp(rows[r].trend, "Degradation");
					sp += !strcmp(rows[r].trend, "Small perturbation");
				}
		}
		stats(v, nv, &m, &sd, &lo, &hi);
		cattab_cell(&row, "%s", p[i].imu_serial);
		cattab_cell(&row, "%d", pairs);
		cattab_cell(&row, "%.10g", m);
		cattab_cell(&row, "%.10g", lo);
		cattab_cell(&row, "%.10g", hi);
		cattab_cell(&row, "%d", over);
		cattab_cell(&row, "%d", nv);
		cattab_cell(&row, "%d", imp);
		cattab_cell(&row, "%d", sp);
		cattab_cell(&row, "%d", deg);
		cattab_add(out->builds, &row);
	}
	restab_note(out->builds,
		    "coupled_*: over every pair and measuring axis of the IMU; over_half: axis "
		    "values above 50 %% of axis_values; the last three count Table 10 trends");
	free(v);
}

int ctab_build(struct ctab *t, const struct ctab_pair *p, int n, double confidence,
	       struct dl_err *err)
{
	struct t9_axis *ax = NULL;
	struct t10_row *rows = NULL;
	int nax = 0, nrows = 0, rc = 0, have9 = 0, have10 = 0;

	memset(t, 0, sizeof *t);
	t->confidence = confidence;
	for (int i = 0; i < n && !rc; i++) {
		if (p[i].peaks_csv) {
			have9++;
			rc = load_peaks(&p[i], &ax, &nax, n, i, err);
		}
		if (!rc && p[i].accuracy_csv) {
			have10++;
			rc = load_accuracy(&p[i], i, &rows, &nrows, err);
		}
	}
	if (!rc && have9) {
		table9(t, p, n, ax, nax);
		table9_pairs(t, p, n, ax, nax);
	}
	if (!rc && have10)
		table10(t, p, rows, nrows);
	if (!rc && (have9 || have10))
		builds(t, p, n, ax, nax, rows, nrows);
	if (!rc && !have9 && !have10)
		rc = dl_fail(err, DL_EINVAL,
			     "no pair has a peaks or accuracy result: no campaign tables to make");
	for (int k = 0; k < nax; k++)
		free(ax[k].pct);
	free(ax);
	free(rows);
	return rc;
}

void ctab_release(struct ctab *t)
{
	restab_destroy(t->t9);
	restab_destroy(t->t9_pairs);
	restab_destroy(t->t10);
	restab_destroy(t->t10_tests);
	restab_destroy(t->builds);
	memset(t, 0, sizeof *t);
}

/* The tables that exist, in the order of the report. */
static int tables_of(const struct ctab *t, struct restab **v)
{
	int n = 0;

	if (t->t9)
		v[n++] = t->t9;
	if (t->t9_pairs)
		v[n++] = t->t9_pairs;
	if (t->t10)
		v[n++] = t->t10;
	if (t->t10_tests)
		v[n++] = t->t10_tests;
	if (t->builds)
		v[n++] = t->builds;
	return n;
}

int ctab_write(FILE *f, enum restab_format fmt, const struct ctab *t, const struct provenance *prov)
{
	struct restab *v[5];

	return restab_print(f, fmt, v, tables_of(t, v), prov);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * report.c - gathers the before/after comparison report (see report.h):
 * run metadata and data quality, dither spectra and Table 9 per pair of
 * vibration runs, gyro accuracy, Allan curves and noise coefficients per
 * gyro run with Table 10 per pair, and the IMU model's predictions.  The
 * rendering is in reporthtml.c.
 */
#include "report.h"
#include "gyroreport.h"
#include "reportident.h"
#include "../analyze/gyroseries.h"
#include "../common/sha256.h"
#include "../model/decouple.h"
#include "../model/imumodel.h"
#include "../model/imuresp.h"
#include "../sim/imusim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* A tone counts as present when it stands this far over the median line
 * of the +-20 Hz around it (amplitude ratio, 10 dB). */
#define DETECT_RATIO 3.1623
#define FLOOR_BAND_HZ 20.0
/* The model's FRF grid. */
#define FRF_FMIN_HZ 2.0
#define FRF_FMAX_HZ 800.0
#define FRF_STEP_HZ 1.0

void rpt_options_defaults(struct rpt_options *o)
{
	memset(o, 0, sizeof *o);
	specrun_opts_defaults(&o->spec);
	pk_options_defaults(&o->peaks);
	o->accuracy_window_s = 100;
	o->threshold = 1e-4;
}

/* ------------------------------------------------------------ run files */

static void read_quality(struct rpt_run *u, struct rf_reader *r)
{
	struct dl_err err = DL_ERR_INIT;
	const struct rf_gap *gaps;
	const struct rf_event *ev;
	int ng = rf_gaps(r, &gaps, &err);

	for (int p = 1; p <= u->n_points && p < CHT_MAX_CHANNELS / 3 + 1; p++)
		u->complete[p - 1] = rf_completeness(r, p);
	/* a run without RLG data has no gyro completeness (NaN), not 0 % */
	for (int g = 0; g < u->n_gyros; g++)
		u->complete[u->n_points + g] = u->meta.n_rlg_seconds > 0
						     ? rf_completeness(r, RF_GROUP_GYRO_BASE + g)
						     : NAN;
	u->n_gaps = ng > 0 ? ng : 0;
	for (int i = 0; i < u->n_gaps; i++) {
		if (i < RPT_MAX_GAPS_SHOWN)
			u->gaps[i] = gaps[i];
		if (gaps[i].group >= RF_GROUP_GYRO_BASE)
			u->gap_seconds += gaps[i].count;
		else
			u->gap_samples += gaps[i].count;
	}
	if (rf_frame_counts(r, u->frames, &err))
		memset(u->frames, 0, sizeof u->frames);
	int64_t ne = rf_events(r, RPT_MAX_EVENTS_SHOWN, &ev, &err);
	u->n_events = ne < 0 ? 0 : ne > INT32_MAX ? INT32_MAX : (int)ne;
	for (int i = 0; i < u->n_events && i < RPT_MAX_EVENTS_SHOWN; i++)
		u->events[i] = ev[i];
}

/* Whether the run's accelerometer data can show the dither tones; if not,
 * why in u->vib_note. */
static bool vib_possible(struct rpt_run *u, const struct chantab *t, const struct rpt_options *o)
{
	double fmax = 0, fs = u->meta.sample_rate_Hz, res = o->spec.cfg.resolution_Hz;

	for (int g = 0; g < t->n_gyros; g++)
		if (t->gyro[g].dither_Hz > fmax)
			fmax = t->gyro[g].dither_Hz;
	for (int a = 0; a < 3; a++)
		if (o->peaks.coupled_Hz[a] > fmax)
			fmax = o->peaks.coupled_Hz[a];
	if (t->n_channels == 0 || u->meta.n_rows == 0) {
		snprintf(u->vib_note, sizeof u->vib_note, "no accelerometer data");
		return false;
	}
	if (fmax <= 0) {
		snprintf(u->vib_note, sizeof u->vib_note,
			 "the channel table names no gyro dither frequency");
		return false;
	}
	if (fs / 2 < fmax + o->peaks.search_Hz + FLOOR_BAND_HZ) {
		snprintf(u->vib_note, sizeof u->vib_note,
			 "accelerometers at %g S/s cannot show the %g Hz dither (Nyquist %g Hz)",
			 fs, fmax, fs / 2);
		return false;
	}
	if ((double)u->meta.n_rows < fs / res) {
		snprintf(u->vib_note, sizeof u->vib_note,
			 "%.3f s of accelerometer data is shorter than one %g s segment",
			 u->duration_s, 1 / res);
		return false;
	}
	return true;
}

static int load_spectra(struct rpt_run *u, struct rf_reader *r, const struct rpt_options *o,
			struct dl_err *err)
{
	struct specrun_opts so = o->spec;
	int rc;

	/* the spectra must reach the dither tones and the floor band */
	if (so.cfg.fmax_Hz > 0 && so.cfg.fmax_Hz > u->meta.sample_rate_Hz / 2)
		so.cfg.fmax_Hz = 0;
	rc = specrun_compute(r, u->path, &so, &u->spec, o->progress, err);
	if (rc)
		return rc;
	if (o->command_line)
		dl_strlcpy(u->spec.command_line, o->command_line, sizeof u->spec.command_line);
	for (int c = 0; c < u->spec.n_channels; c++)
		if (u->spec.ch[c].n_averages == 0) {
			snprintf(u->vib_note, sizeof u->vib_note,
				 "channel %s has no complete "
				 "segment without a gap",
				 u->spec.ch[c].name);
			u->vib = false;
			break;
		}
	return 0;
}

static int gyro_stats(struct rpt_gyro *g, const struct gyro_series *s, const struct rpt_options *o,
		      struct dl_err *err)
{
	struct accuracy_opts ao = { .window_s = o->accuracy_window_s, .confidence = o->confidence };
	struct allan_opts alo = { o->confidence, 2, false };
	struct allan *a;
	size_t nm, *m;
	int rc;

	dl_strlcpy(g->name, s->name, sizeof g->name);
	g->axis = s->axis;
	g->dither_Hz = s->dither_Hz;
	rc = accuracy_compute(s->rate, s->n, s->tau0, &ao, &g->acc, err);
	if (rc)
		return rc;
	if (!(a = allan_create(s->rate, s->n, s->tau0, err)))
		return err->code ? err->code : DL_EINVAL;
	allan_get_info(a, &g->info);
	nm = allan_taus(ALLAN_TAUS_OCTAVE, a, NULL, 0);
	m = dl_malloc((nm ? nm : 1) * sizeof *m);
	g->pts = dl_malloc((nm ? nm : 1) * sizeof *g->pts);
	allan_taus(ALLAN_TAUS_OCTAVE, a, m, nm);
	rc = allan_compute(a, ALLAN_OADEV, m, nm, &alo, g->pts, &g->n_pts, err);
	if (!rc)
		rc = gyroreport_noise(a, 2, &g->slopes, &g->fit, err);
	free(m);
	allan_destroy(a);
	return rc;
}

/* Returns 0, 1 when the data is too gappy (noted in u->gyro_note) or a
 * DL_E* code. */
static int load_gyros(struct rpt_run *u, const struct rpt_options *o, struct dl_err *err)
{
	struct gyroseries_opts go = { 0 };
	struct gyro_series *s = NULL;
	int n = 0, rc;

	rc = gyroseries_load(u->path, &go, &s, &n, err);
	if (rc)
		return rc;
	u->g = dl_calloc(n ? n : 1, sizeof *u->g);
	for (int i = 0; i < n; i++) {
		rc = gyro_stats(&u->g[i], &s[i], o, err);
		u->n_g = i + 1;
		if (rc) {
			char msg[sizeof u->path + sizeof s[i].name + sizeof err->msg + 8];

			snprintf(msg, sizeof msg, "%s: %s: %s", u->path, s[i].name, err->msg);
			dl_strlcpy(err->msg, msg, sizeof err->msg);
			break;
		}
		if (u->g[i].acc.n_windows < 2) {
			snprintf(u->gyro_note, sizeof u->gyro_note,
				 "%s: %zu whole %g s windows "
				 "without a gap; the accuracy needs 2 (%zu windows hold a gap)",
				 s[i].name, u->g[i].acc.n_windows, u->g[i].acc.window_s,
				 u->g[i].acc.n_gapped);
			rc = 1;
			break;
		}
	}
	gyroseries_destroy(s, n);
	return rc;
}

static int load_run(struct rpt_run *u, const char *path, enum rpt_side side,
		    const struct rpt_options *o, struct dl_err *err)
{
	struct rf_reader *r;
	const struct chantab *t;
	double win = o->accuracy_window_s > 0 ? o->accuracy_window_s : 100;
	int rc = 0;

	dl_strlcpy(u->path, path, sizeof u->path);
	u->side = side;
	if (!(r = rf_open(path, 0, err)))
		return err->code ? err->code : DL_EINVAL;
	u->meta = *rf_meta(r);
	t = rf_chantab(r);
	u->n_points = t->n_points;
	u->n_gyros = t->n_gyros;
	u->duration_s = u->meta.sample_rate_Hz > 0 ? (double)u->meta.n_rows / u->meta.sample_rate_Hz
						   : 0;
	read_quality(u, r);
	if ((u->vib = vib_possible(u, t, o)))
		rc = load_spectra(u, r, o, err);
	rf_close_reader(r);
	if (rc)
		return rc;
	if (o->no_gyro)
		snprintf(u->gyro_note, sizeof u->gyro_note, "gyro statistics left out (--no-gyro)");
	else if (u->meta.n_gyros < 1 || u->meta.n_rlg_seconds < 1)
		snprintf(u->gyro_note, sizeof u->gyro_note, "no RLG data");
	else if ((double)u->meta.n_rlg_seconds / u->meta.rlg_rate_Hz < 2 * win)
		snprintf(u->gyro_note, sizeof u->gyro_note,
			 "%lld s of RLG data is shorter than two %g s accuracy windows "
			 "(--accuracy-window %g would fit)",
			 (long long)u->meta.n_rlg_seconds, win,
			 floor((double)u->meta.n_rlg_seconds / u->meta.rlg_rate_Hz / 2));
	else if ((rc = load_gyros(u, o, err)) == 0)
		u->gyro = true;
	if (rc == 1)
		rc = 0; /* not enough gap-free data: noted */
	if (rc)
		return rc;
	return sha256_file_progress(path, u->sha256, o->progress, err);
}

/* ------------------------------------------------------------ pairs */

/* Indices of the runs of one side that can show vib (or gyro) data. */
static int runs_with(const struct report *r, enum rpt_side side, bool vib, int *idx)
{
	int n = 0;

	for (int i = 0; i < r->n_runs; i++)
		if (r->run[i].side == side && (vib ? r->run[i].vib : r->run[i].gyro))
			idx[n++] = i;
	return n;
}

/* Fails for unequal pair counts, naming the side with fewer such runs,
 * that side's runs left out and why, and what to do. */
static int pair_mismatch(const struct report *r, int nb, int na, bool vib, struct dl_err *err)
{
	enum rpt_side few = nb < na ? RPT_BEFORE : RPT_AFTER;
	const char *what = vib ? "dither spectra" : "gyro data",
		   *side = few == RPT_BEFORE ? "before" : "after";
	char why[600];
	size_t k = 0;

	why[0] = 0;
	for (int i = 0; i < r->n_runs && k < sizeof why; i++) {
		const struct rpt_run *u = &r->run[i];

		if (u->side == few && !(vib ? u->vib : u->gyro))
			k += snprintf(why + k, sizeof why - k, "%s%s: %s", k ? "; " : "", u->path,
				      vib ? u->vib_note : u->gyro_note);
	}
	return dl_fail(err, DL_EINVAL,
		       "%d before run%s but %d after run%s have %s: the %s side "
		       "lacks %s (%s); runs are compared in pairs: give %s runs with %s%s",
		       nb, nb == 1 ? "" : "s", na, na == 1 ? "" : "s", what, side, what,
		       *why ? why : "no run", side, what,
		       vib ? "" : ", or --no-gyro to leave the gyro sections out");
}

static bool has_test(const struct rpt_run_id *r)
{
	return r->test && *r->test;
}

/* Every run has a test number, none twice. */
static bool distinct_tests(const struct rpt_run_id *r, int n)
{
	for (int i = 0; i < n; i++) {
		if (!has_test(&r[i]))
			return false;
		for (int j = 0; j < i; j++)
			if (!strcmp(r[i].test, r[j].test))
				return false;
	}
	return true;
}

int rpt_pair_runs(const struct rpt_run_id *before, int nb, const struct rpt_run_id *after, int na,
		  int *perm, struct dl_err *err)
{
	bool by_test = nb > 0 && nb == na && distinct_tests(before, nb) &&
		       distinct_tests(after, na);
	bool shared = false;

	/* numbering that goes on across the builds (before tests 1-3, after
	 * 4-6) names no pair: then in order, and the caller says so */
	for (int i = 0; by_test && i < nb; i++)
		for (int j = 0; j < na; j++)
			shared |= !strcmp(before[i].test, after[j].test);
	if (by_test && !shared) {
		for (int i = 0; i < nb; i++)
			perm[i] = i;
		return RPT_PAIRED_IN_ORDER_TESTS_DIFFER;
	}
	for (int i = 0; i < nb; i++) {
		perm[i] = by_test ? -1 : i;
		for (int j = 0; j < na && perm[i] < 0; j++)
			if (!strcmp(before[i].test, after[j].test))
				perm[i] = j;
		if (perm[i] < 0) {
			char tests[512];
			size_t k = 0;

			tests[0] = 0;
			for (int j = 0; j < na && k < sizeof tests; j++)
				k += snprintf(tests + k, sizeof tests - k, "%s%s", j ? ", " : "",
					      after[j].test);
			return dl_fail(err, DL_EINVAL,
				       "%s is test %s, but no after run is (the after "
				       "runs are tests %s): runs are paired by test number",
				       before[i].path, before[i].test, tests);
		}
	}
	return by_test;
}

void rpt_test_label(char *out, size_t n, int how, int i, const char *before, const char *after)
{
	if (how == 1)
		snprintf(out, n, "%s", before);
	else if (how == RPT_PAIRED_IN_ORDER_TESTS_DIFFER)
		snprintf(out, n, "%s / %s", before, after);
	else
		snprintf(out, n, "%d", i + 1);
}

int rpt_pair_tests(const struct rpt_run_id *before, const struct rpt_run_id *after, int n,
		   int *perm, char (*test)[72], char *warning, size_t wn, struct dl_err *err)
{
	int how = rpt_pair_runs(before, n, after, n, perm, err);

	if (wn)
		warning[0] = 0;
	if (how < 0)
		return how;
	if (how == RPT_PAIRED_IN_ORDER_TESTS_DIFFER)
		snprintf(warning, wn,
			 "the before and after runs share no test number (%s is test "
			 "%s, %s test %s): paired in the order given",
			 before[0].path, before[0].test, after[0].path, after[0].test);
	for (int i = 0; test && i < n; i++)
		rpt_test_label(test[i], sizeof test[i], how, i, before[i].test,
			       after[perm[i]].test);
	return how;
}

const char *rpt_label_contradicts(const char *label, enum rpt_side side)
{
	const char *word = side == RPT_BEFORE ? "after" : "before";

	return label && strcasestr(label, word) ? word : NULL;
}

bool rpt_label_warning(char *buf, size_t n, const char *path, const char *label, enum rpt_side side)
{
	if (!rpt_label_contradicts(label, side))
		return false;
	snprintf(buf, n, "%s: given as a%s run, but its label is '%s'", path,
		 side == RPT_AFTER ? "n after" : " before", label);
	return true;
}

/* Median of the peak spectrum within FLOOR_BAND_HZ of f. */
static double floor_near(const struct specfile *s, int ch, double f)
{
	double *v = dl_malloc(s->n_lines * sizeof *v), med;
	size_t n = 0;

	for (size_t k = 0; k < s->n_lines; k++)
		if (fabs(s->freq_Hz[k] - f) <= FLOOR_BAND_HZ)
			v[n++] = s->peak[(size_t)ch * s->n_lines + k];
	for (size_t i = 1; i < n; i++) /* insertion sort: ~80 values */
		for (size_t j = i; j > 0 && v[j - 1] > v[j]; j--) {
			double x = v[j];
			v[j] = v[j - 1];
			v[j - 1] = x;
		}
	med = n ? v[n / 2] : 0;
	free(v);
	return med;
}

/* Pairs the before runs b[0..n) with the after runs a[0..n) (by test
 * number when they carry one: a[] is reordered so that a[i] pairs with
 * b[i]), with Table 10's test labels when test is not NULL.  Returns what
 * rpt_pair_runs does; a pairing in order despite test numbers is noted in
 * r->pair_warning. */
static int pair_runs(struct report *r, const int *b, int *a, int n, char (*test)[72],
		     struct dl_err *err)
{
	char warning[sizeof r->pair_warning];
	struct rpt_run_id *ib = dl_calloc(n + 1, sizeof *ib), *ia = dl_calloc(n + 1, sizeof *ia);
	int *perm = dl_malloc((n + 1) * sizeof *perm), *a0 = dl_malloc((n + 1) * sizeof *a0), rc;

	for (int i = 0; i < n; i++) {
		ib[i] = (struct rpt_run_id){ r->run[b[i]].path, r->run[b[i]].meta.run.test_number };
		ia[i] = (struct rpt_run_id){ r->run[a[i]].path, r->run[a[i]].meta.run.test_number };
		a0[i] = a[i];
	}
	rc = rpt_pair_tests(ib, ia, n, perm, test, warning, sizeof warning, err);
	for (int i = 0; rc >= 0 && i < n; i++)
		a[i] = a0[perm[i]];
	if (*warning)
		dl_strlcpy(r->pair_warning, warning, sizeof r->pair_warning);
	free(ib);
	free(ia);
	free(perm);
	free(a0);
	return rc;
}

static int build_vib(struct report *r, struct dl_err *err)
{
	int *b = dl_malloc((r->n_runs + 1) * sizeof *b),
	    *a = dl_malloc((r->n_runs + 1) * sizeof *a);
	int nb = runs_with(r, RPT_BEFORE, true, b), na = runs_with(r, RPT_AFTER, true, a), rc = 0;

	if (nb != na) {
		rc = pair_mismatch(r, nb, na, true, err);
		goto done;
	}
	if ((rc = pair_runs(r, b, a, nb, NULL, err)) < 0)
		goto done;
	rc = 0;
	r->vib = dl_calloc(nb ? nb : 1, sizeof *r->vib);
	r->coupled_max = -INFINITY;
	for (int i = 0; i < nb; i++) {
		struct rpt_vib *v = &r->vib[i];
		const struct specfile *sb = &r->run[b[i]].spec;

		v->before = b[i];
		v->after = a[i];
		r->n_vib = i + 1;
		rc = pk_table_build(sb, &r->run[a[i]].spec, &r->opt.peaks, &v->table, err);
		if (rc)
			goto done;
		dl_strlcpy(v->table.before_file, r->run[b[i]].path, sizeof v->table.before_file);
		dl_strlcpy(v->table.after_file, r->run[a[i]].path, sizeof v->table.after_file);
		v->detected = dl_calloc(v->table.n_rows ? v->table.n_rows : 1, sizeof *v->detected);
		for (int k = 0; k < v->table.n_rows; k++) {
			const struct pk_row *row = &v->table.rows[k];
			double fl = floor_near(sb, row->channel, row->nominal_Hz);

			v->detected[k] = row->before.amplitude > DETECT_RATIO * fl;
			v->n_detected += v->detected[k] && row->coupled;
		}
		r->coupled_total += v->table.n_coupled;
		r->coupled_attenuated += v->table.n_attenuated;
		r->coupled_over_half += v->table.n_over_half;
		if (v->table.max_row >= 0 && v->table.max_reduction > r->coupled_max)
			r->coupled_max = v->table.max_reduction;
	}
done:
	free(b);
	free(a);
	return rc;
}

static void accuracy_rows(struct report *r, const struct rpt_run *u)
{
	for (int g = 0; g < u->n_g; g++) {
		char span[64];

		snprintf(span, sizeof span, "%g:%g", u->g[g].acc.t_start_s, u->g[g].acc.t_end_s);
		gyroreport_accuracy_row(r->acc_tab, u->path, u->g[g].name, span, &u->g[g].acc);
	}
}

static void summary_rows(struct report *r, const struct rpt_run *u)
{
	for (int g = 0; g < u->n_g; g++)
		gyroreport_summary_row(r->summary, u->path, u->g[g].name, &u->g[g].fit,
				       &u->g[g].acc);
}

/* Puts the gyros of run u in the order of the reference run's (paired
 * by sensitive axis, else by name), so that gyro g of every run is the
 * same gyro.  Returns 0 / DL_EINVAL naming both runs. */
static int align_gyros(const struct rpt_run *ref, struct rpt_run *u, struct dl_err *err)
{
	struct gyro_id *gr = dl_calloc(ref->n_g + 1, sizeof *gr),
		       *gu = dl_calloc(u->n_g + 1, sizeof *gu);
	int *perm = dl_malloc((ref->n_g + 1) * sizeof *perm), rc;

	for (int g = 0; g < ref->n_g; g++)
		gr[g] = (struct gyro_id){ ref->g[g].name, ref->g[g].axis, ref->g[g].dither_Hz };
	for (int g = 0; g < u->n_g; g++)
		gu[g] = (struct gyro_id){ u->g[g].name, u->g[g].axis, u->g[g].dither_Hz };
	rc = gyroreport_pair_gyros(ref->path, gr, ref->n_g, u->path, gu, u->n_g, perm, err);
	if (!rc) {
		struct rpt_gyro *old = dl_malloc((u->n_g + 1) * sizeof *old);

		memcpy(old, u->g, u->n_g * sizeof *old);
		for (int g = 0; g < u->n_g; g++)
			u->g[g] = old[perm[g]];
		free(old);
	}
	free(gr);
	free(gu);
	free(perm);
	return rc;
}

/*
 * The gyro verdict: per gyro, the trend of its mean accuracy over the
 * tests (accuracy_trend on the means, the Table 10 threshold); better
 * after only when every gyro's mean improved by at least the threshold,
 * worse after when every gyro's got worse by more, about the same when
 * no gyro's mean moved beyond it, and mixed otherwise.  A count of
 * improved comparisons is no verdict: 7 of 12 improved with g2's mean
 * worse is mixed.
 */
static void gyro_verdict(struct report *r)
{
	int ng = r->n_t10_pairs ? r->n_t10 / r->n_t10_pairs : 0;

	memset(r->gyro_trend, 0, sizeof r->gyro_trend);
	r->gyro_verdict = RPT_SAME;
	if (ng == 0)
		return;
	for (int g = 0; g < ng; g++) {
		double b = 0, a = 0;

		for (int i = 0; i < r->n_t10_pairs; i++) {
			b += r->t10[i * ng + g].before;
			a += r->t10[i * ng + g].after;
		}
		r->gyro_trend[accuracy_trend(b / r->n_t10_pairs, a / r->n_t10_pairs,
					     r->opt.threshold)]++;
	}
	r->gyro_verdict = r->gyro_trend[TREND_IMPROVEMENT] == ng ? RPT_BETTER
			: r->gyro_trend[TREND_DEGRADATION] == ng ? RPT_WORSE
			: r->gyro_trend[TREND_SMALL] == ng       ? RPT_SAME
								 : RPT_MIXED;
}

const char *rpt_verdict_name(enum rpt_verdict v)
{
	static const char *const n[] = { "better after", "worse after", "about the same", "mixed" };

	return n[v];
}

/* A run's gyros as Table 10 compares them (caller frees). */
static struct t10_gyro *t10_gyros(const struct rpt_run *u)
{
	struct t10_gyro *t = dl_calloc(u->n_g + 1, sizeof *t);

	for (int g = 0; g < u->n_g; g++) {
		dl_strlcpy(t[g].name, u->g[g].name, sizeof t[g].name);
		t[g].axis = u->g[g].axis;
		t[g].dither_Hz = u->g[g].dither_Hz;
		t[g].accuracy = u->g[g].acc.accuracy;
	}
	return t;
}

static int build_gyro(struct report *r, struct dl_err *err)
{
	int *b = dl_malloc((r->n_runs + 1) * sizeof *b),
	    *a = dl_malloc((r->n_runs + 1) * sizeof *a);
	int nb = runs_with(r, RPT_BEFORE, false, b), na = runs_with(r, RPT_AFTER, false, a), rc = 0;
	char(*test)[72] = dl_calloc(nb + 1, sizeof *test);

	if (nb != na) {
		rc = pair_mismatch(r, nb, na, false, err);
		goto done;
	}
	if (nb == 0)
		goto done;
	if ((rc = pair_runs(r, b, a, nb, test, err)) < 0)
		goto done;
	rc = 0;
	for (int i = 0; i < nb && !rc; i++) {
		if (i)
			rc = align_gyros(&r->run[b[0]], &r->run[b[i]], err);
		if (!rc)
			rc = align_gyros(&r->run[b[0]], &r->run[a[i]], err);
	}
	if (rc)
		goto done;
	r->n_t10_pairs = nb;
	r->gyro_run[0] = dl_malloc(nb * sizeof *r->gyro_run[0]);
	r->gyro_run[1] = dl_malloc(nb * sizeof *r->gyro_run[1]);
	r->acc_tab = gyroreport_accuracy_create(r->opt.confidence);
	r->summary = gyroreport_summary_create();
	for (int i = 0; i < nb && !rc; i++) {
		const struct rpt_run *ub = &r->run[b[i]], *ua = &r->run[a[i]];
		struct t10_gyro *tb = t10_gyros(ub), *ta = t10_gyros(ua);

		r->gyro_run[0][i] = b[i];
		r->gyro_run[1][i] = a[i];
		accuracy_rows(r, ub);
		accuracy_rows(r, ua);
		summary_rows(r, ub);
		summary_rows(r, ua);
		rc = gyroreport_t10_pair(ub->path, tb, ub->n_g, ua->path, ta, ua->n_g, test[i],
					 &r->t10, &r->n_t10, err);
		free(tb);
		free(ta);
	}
	if (rc)
		goto done;
	for (int k = 0; k < r->n_t10; k++)
		r->t10_trend[accuracy_trend(r->t10[k].before, r->t10[k].after, r->opt.threshold)]++;
	gyroreport_table10(r->t10, r->n_t10, r->opt.threshold, &r->t10_tab, &r->t10_sum);
	gyro_verdict(r);
done:
	free(b);
	free(a);
	free(test);
	return rc;
}

/* ------------------------------------------------------------ the model */

static char unit_axis(const double *ax)
{
	for (int k = 0; k < 3; k++)
		if (fabs(fabs(ax[k]) - 1) < 1e-9)
			return (char)('x' + k);
	return 0;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* |C_ij| (i != j) and the direct |H_ii| on a grid that includes the
 * resonances exactly (the coupled peaks are sharp). */
static int model_frf(struct rpt_model *mo, const struct imodel *m, struct dl_err *err)
{
	int ng = mo->n_gyros, n = imodel_ndof(m),
	    base = (int)((FRF_FMAX_HZ - FRF_FMIN_HZ) / FRF_STEP_HZ) + 1;
	double complex X[IMODEL_MAX_DOF * IMU_MAX_GYROS];

	mo->freq_Hz = dl_malloc((base + ng) * sizeof *mo->freq_Hz);
	for (int k = 0; k < base; k++)
		mo->freq_Hz[k] = FRF_FMIN_HZ + k * FRF_STEP_HZ;
	for (int g = 0; g < ng; g++)
		mo->freq_Hz[base + g] = mo->f_Hz[g];
	mo->n_lines = base + ng;
	qsort(mo->freq_Hz, mo->n_lines, sizeof *mo->freq_Hz, cmp_double);
	mo->frf_dB = dl_malloc((size_t)mo->n_lines * ng * ng * sizeof *mo->frf_dB);
	for (int k = 0; k < mo->n_lines; k++) {
		int rc = imodel_dither_response(m, 2 * M_PI * mo->freq_Hz[k], X, err);

		if (rc)
			return rc;
		for (int i = 0; i < ng; i++)
			for (int j = 0; j < ng; j++)
				mo->frf_dB[((size_t)k * ng + i) * ng + j] =
					imr_db(i == j ? imr_direct(m, &X[i * n], i)
						      : imr_coupled(m, &X[i * n], j));
	}
	return 0;
}

/* The accelerations predicted at the channels of `t`. */
static int model_predict(struct rpt_model *mo, const struct imodel *m, const struct chantab *t,
			 struct dl_err *err)
{
	struct synth_scenario *sc = dl_calloc(1, sizeof *sc);
	struct imsim_drive drv;
	struct imsim_report rep;
	int rc;

	scenario_defaults(sc);
	sc->n_tones = 0;
	imsim_drive_defaults(&drv);
	mo->drive_arcsec = drv.amplitude_arcsec[0];
	rc = imsim_tones(m, t, &drv, sc, &rep, err);
	if (!rc) {
		mo->n_channels = t->n_channels;
		mo->pred = dl_malloc((size_t)t->n_channels * mo->n_gyros * sizeof *mo->pred);
		for (int g = 0; g < mo->n_gyros; g++)
			for (int c = 0; c < t->n_channels; c++)
				mo->pred[c * mo->n_gyros + g] =
					sc->tone[g * t->n_channels + c].amplitude;
	}
	free(sc);
	return rc;
}

static int load_model(struct rpt_model *mo, const char *path, const struct chantab *t,
		      const char *run, const struct specrun_opts *spec, struct dl_err *err)
{
	struct imu_desc d;
	struct imodel *m = NULL;
	int rc;

	memset(&d, 0, sizeof d);
	rc = imu_load(&d, path, err);
	if (rc)
		goto done;
	dl_strlcpy(mo->path, path, sizeof mo->path);
	dl_strlcpy(mo->sha256, d.sha256, sizeof mo->sha256);
	if (!(m = imodel_create(&d, 0, err))) {
		rc = err->code ? err->code : DL_EINVAL;
		goto done;
	}
	mo->n_gyros = imodel_ngyros(m);
	for (int g = 0; g < mo->n_gyros; g++) {
		dl_strlcpy(mo->gyro_name[g], d.gyro[g].name, sizeof mo->gyro_name[g]);
		mo->gyro_axis[g] = unit_axis(d.gyro[g].axis);
	}
	rc = dcp_peaks(m, mo->peak_dB, mo->f_Hz, err);
	for (int i = 0; !rc && i < mo->n_gyros; i++)
		for (int j = 0; j < mo->n_gyros; j++)
			dcp_peak_name(m, i, j, mo->peak_name[i][j], sizeof mo->peak_name[i][j]);
	mo->n_cols = dcp_peak_columns(m, mo->col);
	if (!rc)
		rc = model_frf(mo, m, err);
	if (!rc && t)
		rc = model_predict(mo, m, t, err);
	if (!rc && run)
		mo->ident = rpt_ident_create(&d, m, run, spec);
done:
	if (rc && !strstr(err->msg, path)) {
		char msg[2 * sizeof err->msg + 64];

		snprintf(msg, sizeof msg, "%s: %s", path, err->msg);
		dl_strlcpy(err->msg, msg, sizeof err->msg);
	}
	imodel_destroy(m);
	imu_release(&d);
	return rc;
}

static int build_model(struct report *r, struct dl_err *err)
{
	struct rf_reader *rd = NULL;
	const struct chantab *t = NULL;
	int rc = 0;

	if (!r->opt.imu[0] && !r->opt.imu[1])
		return 0;
	if (!r->opt.imu[0] || !r->opt.imu[1])
		return dl_fail(err, DL_EUSAGE, "give both IMU files (before and after) or none");
	if (r->n_vib) {
		if (!(rd = rf_open(r->run[r->vib[0].before].path, 0, err)))
			return err->code ? err->code : DL_EIO;
		t = rf_chantab(rd);
	}
	/* each build's torques from its own run of the first pair */
	for (int s = 0; s < 2 && !rc; s++)
		rc = load_model(&r->m[s], r->opt.imu[s], t,
				r->n_vib ? r->run[s ? r->vib[0].after : r->vib[0].before].path
					 : NULL,
				&r->opt.spec, err);
	if (!rc && r->m[0].n_gyros != r->m[1].n_gyros)
		rc = dl_fail(err, DL_EINVAL, "%s has %d gyros, %s has %d", r->m[0].path,
			     r->m[0].n_gyros, r->m[1].path, r->m[1].n_gyros);
	rf_close_reader(rd);
	r->model = rc == 0;
	return rc;
}

/* ------------------------------------------------------------ gather */

static void set_created(struct report *r)
{
	const char *sde = getenv("SOURCE_DATE_EPOCH");
	char iso[32];
	int64_t ns;

	if (r->opt.created_utc && *r->opt.created_utc) {
		dl_strlcpy(r->created_utc, r->opt.created_utc, sizeof r->created_utc);
	} else if (sde && *sde) {
		dl_utc_format((int64_t)strtoll(sde, NULL, 10) * 1000000000LL, r->created_utc);
	} else {
		dl_utc_now(iso, &ns);
		dl_strlcpy(r->created_utc, iso, sizeof r->created_utc);
	}
}

static void set_title(struct report *r)
{
	const char *serial = "";

	if (r->opt.title && *r->opt.title) {
		dl_strlcpy(r->title, r->opt.title, sizeof r->title);
		return;
	}
	for (int i = 0; i < r->n_runs && !*serial; i++)
		serial = r->run[i].meta.run.imu_serial;
	if (*serial)
		snprintf(r->title, sizeof r->title, "IMU %s: before/after vibration test report",
			 serial);
	else
		snprintf(r->title, sizeof r->title, "Before/after vibration test report");
}

int report_gather(struct report *r, const struct rpt_options *o, const char *const *before,
		  int n_before, const char *const *after, int n_after, struct dl_err *err)
{
	int rc = 0;

	memset(r, 0, sizeof *r);
	r->opt = *o;
	if (r->opt.accuracy_window_s <= 0)
		r->opt.accuracy_window_s = 100;
	if (n_before < 1 || n_after < 1)
		return dl_fail(err, DL_EUSAGE, "need at least one before run and one after run");
	r->run = dl_calloc(n_before + n_after, sizeof *r->run);
	for (int i = 0; i < n_before + n_after && !rc; i++) {
		bool b = i < n_before;

		rc = load_run(&r->run[i], b ? before[i] : after[i - n_before],
			      b ? RPT_BEFORE : RPT_AFTER, &r->opt, err);
		r->n_runs = i + 1;
	}
	if (!rc)
		rc = build_vib(r, err);
	if (!rc)
		rc = build_gyro(r, err);
	if (!rc)
		rc = build_model(r, err);
	if (!rc)
		rc = rpt_rec_gather(r, err);
	set_created(r);
	set_title(r);
	return rc;
}

void report_release(struct report *r)
{
	rpt_rec_release(r);
	for (int i = 0; i < r->n_runs; i++) {
		spf_release(&r->run[i].spec);
		for (int g = 0; g < r->run[i].n_g; g++)
			free(r->run[i].g[g].pts);
		free(r->run[i].g);
	}
	free(r->run);
	for (int i = 0; i < r->n_vib; i++) {
		pk_table_release(&r->vib[i].table);
		free(r->vib[i].detected);
	}
	free(r->vib);
	free(r->t10);
	free(r->gyro_run[0]);
	free(r->gyro_run[1]);
	restab_destroy(r->acc_tab);
	restab_destroy(r->t10_tab);
	restab_destroy(r->t10_sum);
	restab_destroy(r->summary);
	for (int s = 0; s < 2; s++) {
		free(r->m[s].freq_Hz);
		free(r->m[s].frf_dB);
		free(r->m[s].pred);
		rpt_ident_destroy(r->m[s].ident);
	}
	memset(r, 0, sizeof *r);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * synth.c - synthetic runs (see synth.h): tones, noise and mains on the
 * accelerometer channels, five-term error models plus Earth rate on the
 * gyros, and gaps, all from one seed.
 *
 * Tones are evaluated with a rotating phasor that is re-anchored with an
 * exact sin/cos every ANCHOR rows counted from the start of the run, so a
 * 3-hour run costs a complex multiply per tone per sample and the output
 * does not depend on the block sizes callers ask for.  Noise comes from one
 * generator stream consumed in row order, also independent of block size.
 */
#include "synth.h"
#include "../common/progress.h"
#include "../common/rng.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define ANCHOR 1024
#define EARTH_RATE_DEG_H 15.041067
#define MAX_TERMS (SYNTH_MAX_TONES * (SYNTH_MAX_HARMONICS + 1) + 1)

/* One sinusoid on one channel (a tone, one of its harmonics, or mains). */
struct term {
	int channel;  /* -1: all channels */
	double omega; /* rad per sample */
	double amplitude;
	double phase;
	double re, im; /* current phasor value */
	double rot_re, rot_im;
};

struct synth {
	struct synth_scenario sc;
	const struct chantab *t;
	double fs;
	int64_t rows, seconds, next_row;
	struct term *terms;
	int nterms;
	struct rng noise;
	double *row;                       /* one row in m/s^2 */
	struct rf_gap gap[SYNTH_MAX_GAPS]; /* the scenario's gaps in rows/seconds, inside the run */
};

static void add_term(struct synth *s, int ch, double f, double amp, double ph)
{
	struct term *tm;

	if (s->nterms >= MAX_TERMS || amp == 0)
		return;
	tm = &s->terms[s->nterms++];
	tm->channel = ch;
	tm->omega = 2 * M_PI * f / s->fs;
	tm->amplitude = amp;
	tm->phase = ph;
	tm->rot_re = cos(tm->omega);
	tm->rot_im = sin(tm->omega);
}

/* A gap of the scenario in rows (or seconds) of the run, cut to the run:
 * start and length may be any number of seconds, their product with the
 * rate is not converted to an integer unless it fits. */
static struct rf_gap clip_gap(const struct synth_gap *g, double rate, int64_t total)
{
	struct rf_gap r = { g->group, total, 0 };
	double first = g->start_s * rate, end = first + g->length_s * rate;

	if (!(first < (double)total))
		return r;
	r.first = (int64_t)llround(first);
	r.count = end < (double)total ? (int64_t)llround(end) - r.first : total - r.first;
	if (r.count < 0 || r.first >= total)
		r.count = 0;
	else if (r.count > total - r.first)
		r.count = total - r.first;
	return r;
}

struct synth *synth_create(const struct synth_scenario *sc, const struct chantab *t,
			   struct dl_err *err)
{
	struct synth *s;

	if (!(sc->duration_s > 0) || sc->duration_s > SYNTH_MAX_DURATION_S) {
		dl_fail(err, DL_EUSAGE, "synth: duration must be in (0, 30 days]");
		return NULL;
	}
	if (sc->sample_rate_Hz < 0 || sc->sample_rate_Hz > CHT_MAX_RATE_HZ) {
		dl_fail(err, DL_EUSAGE, "synth: sample rate %g S/s is out of range (0, %g]",
			sc->sample_rate_Hz, CHT_MAX_RATE_HZ);
		return NULL;
	}
	for (int i = 0; i < sc->n_gaps; i++)
		if (!(sc->gap[i].start_s < sc->duration_s)) { /* it would be dropped */
			const struct synth_gap *g = &sc->gap[i];
			if (g->file)
				dl_fail(err, DL_EINVAL,
					"%s:%d: gap start_s %g is not inside the run (%g s)",
					g->file, g->line, g->start_s, sc->duration_s);
			else
				dl_fail(err, DL_EUSAGE,
					"synth: a --gap starting at %g s is not inside the run (%g s)",
					g->start_s, sc->duration_s);
			return NULL;
		}
	s = dl_calloc(1, sizeof(*s));
	s->sc = *sc;
	s->t = t;
	s->fs = sc->sample_rate_Hz > 0 ? sc->sample_rate_Hz : t->sample_rate_Hz;
	s->rows = (int64_t)floor(sc->duration_s * s->fs + 0.5);
	s->seconds = t->n_gyros ? (int64_t)floor(sc->duration_s * t->rlg_rate_Hz + 1e-9) : 0;
	for (int i = 0; i < sc->n_gaps; i++) {
		bool gyro = sc->gap[i].group >= RF_GROUP_GYRO_BASE;
		s->gap[i] = clip_gap(&sc->gap[i], gyro ? t->rlg_rate_Hz : s->fs,
				     gyro ? s->seconds : s->rows);
	}
	s->terms = dl_calloc(MAX_TERMS, sizeof(*s->terms));
	for (int i = 0; i < sc->n_tones; i++) {
		const struct synth_tone *tn = &sc->tone[i];
		if (tn->channel >= t->n_channels || tn->freq_Hz < 0 || tn->freq_Hz >= s->fs / 2) {
			if (tn->file) /* from a scenario: bad input at its line */
				dl_fail(err, DL_EINVAL,
					"%s:%d: tone freq_Hz %g is not below the Nyquist frequency %g Hz (%g S/s)",
					tn->file, tn->line, tn->freq_Hz, s->fs / 2, s->fs);
			else
				dl_fail(err, DL_EUSAGE,
					"synth: tone %d (%g Hz on channel %d) is not below Nyquist (%g Hz) on a channel of the table",
					i + 1, tn->freq_Hz, tn->channel + 1, s->fs / 2);
			synth_destroy(s);
			return NULL;
		}
		add_term(s, tn->channel, tn->freq_Hz, tn->amplitude, tn->phase_rad);
		for (int h = 0; h < tn->n_harmonics; h++)
			if (tn->freq_Hz * (h + 2) < s->fs / 2)
				add_term(s, tn->channel, tn->freq_Hz * (h + 2),
					 tn->amplitude * tn->harmonic[h], tn->phase_rad * (h + 2));
	}
	if (sc->mains_amplitude > 0 && !(sc->mains_Hz < s->fs / 2)) { /* it would alias */
		dl_fail(err, DL_EUSAGE,
			"synth: mains %g Hz is not below the Nyquist frequency %g Hz (%g S/s)",
			sc->mains_Hz, s->fs / 2, s->fs);
		synth_destroy(s);
		return NULL;
	}
	if (sc->mains_amplitude > 0)
		add_term(s, -1, sc->mains_Hz, sc->mains_amplitude, 0);
	rng_seed(&s->noise, sc->seed);
	s->row = dl_calloc((size_t)t->n_channels, sizeof(double));
	return s;
}

void synth_destroy(struct synth *s)
{
	if (!s)
		return;
	free(s->terms);
	free(s->row);
	free(s);
}

int64_t synth_total_rows(const struct synth *s)
{
	return s->rows;
}
int64_t synth_total_seconds(const struct synth *s)
{
	return s->seconds;
}
double synth_sample_rate(const struct synth *s)
{
	return s->fs;
}

bool synth_in_gap(const struct synth *s, int32_t group, int64_t index)
{
	for (int i = 0; i < s->sc.n_gaps; i++) {
		const struct rf_gap *g = &s->gap[i];
		if (g->group == group && index >= g->first && index - g->first < g->count)
			return true;
	}
	return false;
}

static int32_t to_counts(double v, const struct cht_channel *c)
{
	double x = nearbyint((v - c->offset) / c->conversion);
	if (x > 8388607.0)
		x = 8388607.0;
	if (x < -8388608.0)
		x = -8388608.0;
	return (int32_t)x;
}

static void anchor_terms(struct synth *s, int64_t row)
{
	for (int k = 0; k < s->nterms; k++) {
		struct term *tm = &s->terms[k];
		double ph = fmod(tm->omega * (double)row, 2 * M_PI) + tm->phase;
		tm->re = cos(ph);
		tm->im = sin(ph);
	}
}

size_t synth_accel_block(struct synth *s, size_t n, int32_t *rows)
{
	int nch = s->t->n_channels;
	size_t done = 0;

	while (done < n && s->next_row < s->rows) {
		int64_t r = s->next_row;
		int32_t *out = rows + done * (size_t)nch;

		if (r % ANCHOR == 0)
			anchor_terms(s, r);
		for (int c = 0; c < nch; c++)
			s->row[c] = s->sc.noise_rms > 0 ? s->sc.noise_rms * rng_gauss(&s->noise)
							: 0;
		for (int k = 0; k < s->nterms; k++) {
			struct term *tm = &s->terms[k];
			double v = tm->amplitude * tm->im;
			double re = tm->re * tm->rot_re - tm->im * tm->rot_im;
			tm->im = tm->re * tm->rot_im + tm->im * tm->rot_re;
			tm->re = re;
			if (tm->channel < 0)
				for (int c = 0; c < nch; c++)
					s->row[c] += v;
			else
				s->row[tm->channel] += v;
		}
		for (int c = 0; c < nch; c++)
			out[c] = s->sc.dead[c] ? 0 : to_counts(s->row[c], &s->t->ch[c]);
		for (int p = 1; p <= s->t->n_points && s->sc.n_gaps; p++)
			if (synth_in_gap(s, p, r))
				for (int a = 0; a < 3; a++)
					out[3 * (p - 1) + a] = RF_MISSING;
		s->next_row++;
		done++;
	}
	return done;
}

int synth_rlg(struct synth *s, int32_t *counts, uint8_t *valid, struct dl_err *err)
{
	const struct chantab *t = s->t;
	size_t n = (size_t)s->seconds, ng = (size_t)t->n_gyros;
	double tau0 = 1.0 / t->rlg_rate_Hz, lat = s->sc.latitude_deg * M_PI / 180;
	double *rate = dl_malloc((n ? n : 1) * sizeof(double));
	int rc = 0;

	for (size_t g = 0; g < ng && rc == 0; g++) {
		const struct cht_gyro *gy = &t->gyro[g];
		double earth = 0, angle = 0, scale = gy->scale_arcsec_per_count;
		double prev_count = 0;

		if (s->sc.earth_rate)
			earth = gy->axis == 'x' ? EARTH_RATE_DEG_H * cos(lat)
			      : gy->axis == 'z' ? EARTH_RATE_DEG_H * sin(lat)
						: 0;
		rc = gyronoise_generate(&s->sc.gyro[g], tau0, s->sc.seed * 1000003ULL + g, n, rate,
					err);
		/* The DAQ counts the integrated angle in units of `scale`; the
		 * per-interval datum is the difference of the counter. */
		for (size_t i = 0; i < n && rc == 0; i++) {
			double c;
			angle += (rate[i] + earth) * tau0; /* arcsec */
			c = floor(angle / scale);
			counts[i * ng + g] = (int32_t)(c - prev_count);
			prev_count = c;
			valid[i * ng + g] = !synth_in_gap(s, RF_GROUP_GYRO_BASE + (int32_t)g,
							  (int64_t)i);
		}
	}
	free(rate);
	return rc;
}

/* ---- the run-file sink ---- */

static int record_gaps(struct synth *s, struct rf_writer *w, struct dl_err *err)
{
	for (int i = 0; i < s->sc.n_gaps; i++)
		if (s->gap[i].count > 0 && rf_record_gap(w, &s->gap[i], err) < 0)
			return err ? err->code : DL_EIO;
	return 0;
}

int synth_write_run(struct synth *s, const char *path, const struct rf_run_info *info,
		    const struct provenance *prov, const struct synth_write_opts *opt,
		    struct dl_err *err)
{
	struct rf_run_info ri = *info;
	struct chantab tab = *s->t;
	size_t block = (size_t)ceil(s->fs), got, ng = (size_t)tab.n_gyros;
	size_t nsec = (size_t)s->seconds, sec_done = 0;
	int32_t *rows = NULL, *gc = NULL;
	uint8_t *gv = NULL;
	struct rf_writer *w;
	int rc = 0;

	tab.sample_rate_Hz = s->fs;
	if (!ri.start_given)
		ri.start_unix_ns = s->sc.start_unix_ns;
	w = rf_create(path, &tab, &ri, prov, opt->rf_flags, err);
	if (!w)
		return err ? err->code : DL_EIO;
	if (nsec && ng) {
		gc = dl_malloc(nsec * ng * sizeof(*gc));
		gv = dl_malloc(nsec * ng);
		rc = synth_rlg(s, gc, gv, err);
	}
	if (rc == 0)
		rc = record_gaps(s, w, err);
	rf_set_expected(w, s->rows, s->seconds);
	rows = dl_malloc(block * (size_t)tab.n_channels * sizeof(*rows));
	dl_progress_begin(opt->progress, "synth", (uint64_t)s->rows);
	/* One second of data per step; the gyro seconds that are complete by
	 * then go in with it, as a DAQ would deliver them. */
	while (rc == 0 && (got = synth_accel_block(s, block, rows)) > 0) {
		size_t sec_due;
		rc = rf_append_accel(w, rows, got, err);
		sec_due = (size_t)floor((double)rf_accel_rows(w) / s->fs * tab.rlg_rate_Hz + 1e-9);
		if (sec_due > nsec)
			sec_due = nsec;
		if (rc == 0 && gc && sec_due > sec_done) {
			rc = rf_append_rlg(w, (int64_t)sec_done, gc + sec_done * ng,
					   gv + sec_done * ng, sec_due - sec_done, err);
			sec_done = sec_due;
		}
		if (rc == 0 && opt->pace_s > 0) {
			rc = rf_flush(w, err);
			usleep((useconds_t)(opt->pace_s * 1e6));
		}
		dl_progress_update(opt->progress, (uint64_t)rf_accel_rows(w));
	}
	dl_progress_end(opt->progress);
	if (rc == 0 && gc && sec_done < nsec)
		rc = rf_append_rlg(w, (int64_t)sec_done, gc + sec_done * ng, gv + sec_done * ng,
				   nsec - sec_done, err);
	free(rows);
	free(gc);
	free(gv);
	if (rc) {
		rf_abort(w);
		return rc;
	}
	return rf_close(w, err);
}

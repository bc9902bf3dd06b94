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
#include "../formats/inifile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#define ANCHOR 1024
#define EARTH_RATE_DEG_H 15.041067
#define MAX_TERMS (SYNTH_MAX_TONES * (SYNTH_MAX_HARMONICS + 1) + 1)

/* One sinusoid on one channel (a tone, one of its harmonics, or mains). */
struct term {
	int channel;       /* -1: all channels */
	double omega;      /* rad per sample */
	double amplitude;
	double phase;
	double re, im;     /* current phasor value */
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
	double *row;       /* one row in m/s^2 */
	struct rf_gap gap[SYNTH_MAX_GAPS];  /* the scenario's gaps in rows/seconds, inside the run */
};

void synth_scenario_defaults(struct synth_scenario *sc)
{
	/* The paper's Table 6: bias drift and angle random walk of RLG 1-3. */
	static const double bias[3] = { 0.075, 0.11, 0.106 };
	static const double arw[3] = { 0.00065, 0.00057, 0.00041 };

	memset(sc, 0, sizeof(*sc));
	sc->duration_s = 60;
	sc->seed = 1;
	sc->noise_rms = 0.01;
	sc->mains_Hz = 50;
	sc->latitude_deg = 28.2;
	sc->earth_rate = true;
	sc->start_unix_ns = 1798761600LL * 1000000000LL; /* 2027-01-01T00:00:00Z */
	for (int g = 0; g < CHT_MAX_GYROS; g++) {
		sc->gyro[g].bias_deg_h = bias[g % 3];
		sc->gyro[g].arw_deg_rt_h = arw[g % 3];
	}
}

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

struct synth *synth_create(const struct synth_scenario *sc,
			   const struct chantab *t, struct dl_err *err)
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
		if (!(sc->gap[i].start_s < sc->duration_s)) {   /* it would be dropped */
			const struct synth_gap *g = &sc->gap[i];
			if (g->file)
				dl_fail(err, DL_EINVAL, "%s:%d: gap start_s %g is not inside the run (%g s)",
					g->file, g->line, g->start_s, sc->duration_s);
			else
				dl_fail(err, DL_EUSAGE, "synth: a --gap starting at %g s is not inside the run (%g s)",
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
		s->gap[i] = clip_gap(&sc->gap[i], gyro ? t->rlg_rate_Hz : s->fs, gyro ? s->seconds : s->rows);
	}
	s->terms = dl_calloc(MAX_TERMS, sizeof(*s->terms));
	for (int i = 0; i < sc->n_tones; i++) {
		const struct synth_tone *tn = &sc->tone[i];
		if (tn->channel >= t->n_channels || tn->freq_Hz < 0 ||
		    tn->freq_Hz >= s->fs / 2) {
			if (tn->file)   /* from a scenario: bad input at its line */
				dl_fail(err, DL_EINVAL, "%s:%d: tone freq_Hz %g is not below the Nyquist frequency %g Hz (%g S/s)",
					tn->file, tn->line, tn->freq_Hz, s->fs / 2, s->fs);
			else
				dl_fail(err, DL_EUSAGE, "synth: tone %d (%g Hz on channel %d) is not below Nyquist (%g Hz) on a channel of the table",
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
	if (sc->mains_amplitude > 0 && !(sc->mains_Hz < s->fs / 2)) {   /* it would alias */
		dl_fail(err, DL_EUSAGE, "synth: mains %g Hz is not below the Nyquist frequency %g Hz (%g S/s)",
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

int64_t synth_total_rows(const struct synth *s) { return s->rows; }
int64_t synth_total_seconds(const struct synth *s) { return s->seconds; }
double synth_sample_rate(const struct synth *s) { return s->fs; }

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
			s->row[c] = s->sc.noise_rms > 0 ? s->sc.noise_rms * rng_gauss(&s->noise) : 0;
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
			out[c] = to_counts(s->row[c], &s->t->ch[c]);
		for (int p = 1; p <= s->t->n_points && s->sc.n_gaps; p++)
			if (synth_in_gap(s, p, r))
				for (int a = 0; a < 3; a++)
					out[3 * (p - 1) + a] = RF_MISSING;
		s->next_row++;
		done++;
	}
	return done;
}

int synth_rlg(struct synth *s, int32_t *counts, uint8_t *valid,
	      struct dl_err *err)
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
			earth = gy->axis == 'x' ? EARTH_RATE_DEG_H * cos(lat) :
				gy->axis == 'z' ? EARTH_RATE_DEG_H * sin(lat) : 0;
		rc = gyronoise_generate(&s->sc.gyro[g], tau0, s->sc.seed * 1000003ULL + g, n, rate, err);
		/* The DAQ counts the integrated angle in units of `scale`; the
		 * per-interval datum is the difference of the counter. */
		for (size_t i = 0; i < n && rc == 0; i++) {
			double c;
			angle += (rate[i] + earth) * tau0; /* arcsec */
			c = floor(angle / scale);
			counts[i * ng + g] = (int32_t)(c - prev_count);
			prev_count = c;
			valid[i * ng + g] = !synth_in_gap(s, RF_GROUP_GYRO_BASE + (int32_t)g, (int64_t)i);
		}
	}
	free(rate);
	return rc;
}

/* ---- scenario parsing ---- */

static int parse_channel_spec(const struct chantab *t, const char *spec)
{
	long n;
	if (!strcasecmp(spec, "all") || !strcmp(spec, "*"))
		return -1;
	int c = cht_find_channel(t, spec);
	if (c >= 0)
		return c;
	if (inifile_long(spec, &n) && n >= 1 && n <= t->n_channels)
		return (int)n - 1;
	return -2;
}

int synth_parse_tone(struct synth_tone *tone, const struct chantab *t,
		     const char *spec, struct dl_err *err)
{
	char buf[512], *f[4 + SYNTH_MAX_HARMONICS];
	int n = 0;
	double v;

	memset(tone, 0, sizeof(*tone));
	if (!dl_strlcpy(buf, spec, sizeof(buf)))
		return dl_fail(err, DL_EINVAL, "--tone '%s': too long", spec);
	for (char *p = buf, *q; n < 4 + SYNTH_MAX_HARMONICS; p = q + 1) {
		f[n++] = p;
		if (!(q = strchr(p, ':')))
			break;
		*q = '\0';
	}
	if (n < 3)
		return dl_fail(err, DL_EINVAL, "--tone '%s': expected CHANNEL:FREQ_HZ:AMPLITUDE[:PHASE_DEG[:H2:H3...]]", spec);
	tone->channel = parse_channel_spec(t, f[0]);
	if (tone->channel == -2)
		return dl_fail(err, DL_EINVAL, "--tone '%s': no channel '%s' (use e.g. 1x, 24 or all)", spec, f[0]);
	if (!inifile_double(f[1], &tone->freq_Hz) || tone->freq_Hz < 0)
		return dl_fail(err, DL_EINVAL, "--tone '%s': frequency '%s' is not a number >= 0", spec, f[1]);
	if (!inifile_double(f[2], &tone->amplitude))
		return dl_fail(err, DL_EINVAL, "--tone '%s': amplitude '%s' is not a number", spec, f[2]);
	if (n > 3) {
		if (!inifile_double(f[3], &v))
			return dl_fail(err, DL_EINVAL, "--tone '%s': phase '%s' is not a number", spec, f[3]);
		tone->phase_rad = v * M_PI / 180;
	}
	for (int h = 4; h < n; h++) {
		if (!inifile_double(f[h], &tone->harmonic[h - 4]))
			return dl_fail(err, DL_EINVAL, "--tone '%s': harmonic '%s' is not a number", spec, f[h]);
		tone->n_harmonics = h - 3;
	}
	return 0;
}

static int parse_group(const struct chantab *t, const char *spec, int32_t *group)
{
	long n;
	if ((spec[0] == 'g' || spec[0] == 'G') && inifile_long(spec + 1, &n) &&
	    n >= 1 && n <= t->n_gyros) {
		*group = RF_GROUP_GYRO_BASE + (int32_t)n - 1;
		return 0;
	}
	if (inifile_long(spec, &n) && n >= 1 && n <= t->n_points) {
		*group = (int32_t)n;
		return 0;
	}
	return -1;
}

int synth_parse_gap(struct synth_gap *gap, const struct chantab *t,
		    const char *spec, struct dl_err *err)
{
	char buf[256], *a, *b;

	if (!dl_strlcpy(buf, spec, sizeof(buf)) || !(a = strchr(buf, ':')) ||
	    !(b = strchr(a + 1, ':')))
		return dl_fail(err, DL_EINVAL, "--gap '%s': expected GROUP:START_S:LENGTH_S (GROUP = point 1..%d or g1..g%d)",
			       spec, t->n_points, t->n_gyros);
	*a++ = '\0';
	*b++ = '\0';
	gap->file = NULL;
	gap->line = 0;
	if (parse_group(t, buf, &gap->group) < 0)
		return dl_fail(err, DL_EINVAL, "--gap '%s': no channel group '%s' (point 1..%d or g1..g%d)",
			       spec, buf, t->n_points, t->n_gyros);
	if (!inifile_double(a, &gap->start_s) || gap->start_s < 0 ||
	    !inifile_double(b, &gap->length_s) || gap->length_s <= 0)
		return dl_fail(err, DL_EINVAL, "--gap '%s': start must be >= 0 and length > 0 seconds", spec);
	return 0;
}

struct scenario_state {
	struct synth_scenario *sc;
	const struct chantab *t;
	const char *name;
	struct dl_err *err;
	char tone_section[SYNTH_MAX_TONES][64];
	char gap_section[SYNTH_MAX_GAPS][64];
	int tone_line[SYNTH_MAX_TONES], gap_line[SYNTH_MAX_GAPS];   /* headers */
	int first_tone, first_gap;
	int section_line;          /* header line of the key being read */
};

/* The index of the tone (gap) that section `sec` describes, adding one
 * (and noting its header line) the first time the section is seen. */
static int section_slot(struct scenario_state *st, char names[][64], int *lines,
			int first, int *count, int max, const char *sec)
{
	for (int i = first; i < *count; i++)
		if (!strcmp(names[i], sec))
			return i;
	if (*count >= max)
		return -1;
	dl_strlcpy(names[*count], sec, 64);
	lines[*count] = st->section_line;
	return (*count)++;
}

/* The numeric [run] keys with their ranges, checked here so that a bad
 * value is reported at its line (exit 1), not later as a usage error. */
static int run_number(struct scenario_state *st, const char *key,
		      const char *val, double d, int line)
{
	struct synth_scenario *sc = st->sc;
	static const struct { const char *key; double lo, hi; bool open_lo; } lim[] = {
		{ "duration_s", 0, SYNTH_MAX_DURATION_S, true },
		{ "sample_rate_Hz", 0, CHT_MAX_RATE_HZ, true },
		{ "noise_rms", 0, 1e9, false },
		{ "mains_amplitude", 0, 1e9, false },
		{ "mains_Hz", 0, CHT_MAX_RATE_HZ, true },
		{ "latitude_deg", -90, 90, false },
		{ "start_unix_s", 0, (double)DL_TIME_MAX_S, false },
	};
	double *dst[] = { &sc->duration_s, &sc->sample_rate_Hz, &sc->noise_rms,
			  &sc->mains_amplitude, &sc->mains_Hz, &sc->latitude_deg, NULL };
	for (size_t i = 0; i < sizeof(lim) / sizeof(lim[0]); i++) {
		if (strcmp(key, lim[i].key))
			continue;
		if (!(lim[i].open_lo ? d > lim[i].lo : d >= lim[i].lo) || d > lim[i].hi)
			return inifile_bad(st->err, st->name, line, "[run] %s = %s is out of range %c%.10g, %.10g]",
					   key, val, lim[i].open_lo ? '(' : '[', lim[i].lo, lim[i].hi);
		if (dst[i])
			*dst[i] = d;
		else
			dl_time_from_s(d, &sc->start_unix_ns);
		return 0;
	}
	return inifile_bad(st->err, st->name, line, "[run]: unknown key '%s'", key);
}

static int run_key(struct scenario_state *st, const char *key, const char *val, int line)
{
	struct synth_scenario *sc = st->sc;
	double d;
	long n;

	if (!strcmp(key, "earth_rate")) {
		if (!inifile_bool(val, &sc->earth_rate))
			return inifile_bad(st->err, st->name, line, "earth_rate: '%s' is not true or false", val);
		return 0;
	}
	if (!strcmp(key, "seed")) {
		if (!inifile_long(val, &n) || n < 0)
			return inifile_bad(st->err, st->name, line, "seed: '%s' is not a non-negative integer", val);
		sc->seed = (uint64_t)n;
		return 0;
	}
	if (!inifile_double(val, &d))
		return inifile_bad(st->err, st->name, line, "%s: '%s' is not a number", key, val);
	return run_number(st, key, val, d, line);
}

static int tone_key(struct scenario_state *st, const char *sec, const char *key,
		    const char *val, int line)
{
	int i = section_slot(st, st->tone_section, st->tone_line, st->first_tone, &st->sc->n_tones,
			     SYNTH_MAX_TONES, sec);
	struct synth_tone *tn;
	double d;

	if (i < 0)
		return inifile_bad(st->err, st->name, line, "more than %d tones", SYNTH_MAX_TONES);
	tn = &st->sc->tone[i];
	if (!strcmp(key, "channel")) {
		tn->channel = parse_channel_spec(st->t, val);
		if (tn->channel == -2)
			return inifile_bad(st->err, st->name, line, "channel: no channel '%s' (use e.g. 1x, 24 or all)", val);
	} else if (!strcmp(key, "harmonics")) {
		tn->n_harmonics = inifile_doubles(val, tn->harmonic, SYNTH_MAX_HARMONICS);
		if (tn->n_harmonics < 0)
			return inifile_bad(st->err, st->name, line, "harmonics: '%s' is not a list of up to %d numbers", val, SYNTH_MAX_HARMONICS);
	} else if (!inifile_double(val, &d)) {
		return inifile_bad(st->err, st->name, line, "%s: '%s' is not a number", key, val);
	} else if (!strcmp(key, "freq_Hz") && d >= 0) {
		tn->freq_Hz = d;
		tn->file = st->name;
		tn->line = line;
	} else if (!strcmp(key, "amplitude")) {
		tn->amplitude = d;
	} else if (!strcmp(key, "phase_deg")) {
		tn->phase_rad = d * M_PI / 180;
	} else {
		return inifile_bad(st->err, st->name, line, "[%s] %s: unknown key or value out of range", sec, key);
	}
	return 0;
}

static int gyro_key(struct scenario_state *st, int g, const char *key,
		    const char *val, int line)
{
	struct gyronoise_params *p = &st->sc->gyro[g];
	double d;

	if (!inifile_double(val, &d))
		return inifile_bad(st->err, st->name, line, "%s: '%s' is not a number", key, val);
	if (!strcmp(key, "bias_deg_h"))
		p->bias_deg_h = d;
	else if (!strcmp(key, "arw_deg_rt_h") && d >= 0)
		p->arw_deg_rt_h = d;
	else if (!strcmp(key, "bias_instability_deg_h") && d >= 0)
		p->bias_instability_deg_h = d;
	else if (!strcmp(key, "rrw_deg_h_rt_h") && d >= 0)
		p->rrw_deg_h_rt_h = d;
	else if (!strcmp(key, "ramp_deg_h_h"))
		p->ramp_deg_h_h = d;
	else if (!strcmp(key, "quantization_arcsec") && d >= 0)
		p->quantization_arcsec = d;
	else
		return inifile_bad(st->err, st->name, line, "[gyro %d] %s = %s: unknown key or value out of range", g + 1, key, val);
	return 0;
}

static int gap_key(struct scenario_state *st, const char *sec, const char *key,
		   const char *val, int line)
{
	int i = section_slot(st, st->gap_section, st->gap_line, st->first_gap, &st->sc->n_gaps,
			     SYNTH_MAX_GAPS, sec);
	struct synth_gap *g;
	double d;

	if (i < 0)
		return inifile_bad(st->err, st->name, line, "more than %d gaps", SYNTH_MAX_GAPS);
	g = &st->sc->gap[i];
	if (!strcmp(key, "group")) {
		if (parse_group(st->t, val, &g->group) < 0)
			return inifile_bad(st->err, st->name, line, "group: no channel group '%s' (point 1..%d or g1..g%d)",
					   val, st->t->n_points, st->t->n_gyros);
	} else if (!inifile_double(val, &d) || d < 0) {
		return inifile_bad(st->err, st->name, line, "%s: '%s' is not a number >= 0", key, val);
	} else if (!strcmp(key, "start_s")) {
		g->start_s = d;
		g->file = st->name;
		g->line = line;
	} else if (!strcmp(key, "length_s")) {
		g->length_s = d;
	} else {
		return inifile_bad(st->err, st->name, line, "[%s] %s: unknown key", sec, key);
	}
	return 0;
}

static int scenario_handler(void *user, const char *sec, const char *key,
			    const char *val, int line, int section_line)
{
	struct scenario_state *st = user;
	long g;

	st->section_line = section_line;
	if (!strcasecmp(sec, "run"))
		return run_key(st, key, val, line);
	if (!strncasecmp(sec, "tone", 4) && (sec[4] == '\0' || sec[4] == ' '))
		return tone_key(st, sec, key, val, line);
	if (!strncasecmp(sec, "gap", 3) && (sec[3] == '\0' || sec[3] == ' '))
		return gap_key(st, sec, key, val, line);
	if (!strncasecmp(sec, "gyro ", 5)) {
		if (!inifile_long(sec + 5, &g) || g < 1 || g > CHT_MAX_GYROS)
			return inifile_bad(st->err, st->name, section_line, "[%s]: gyro number must be 1..%d", sec, CHT_MAX_GYROS);
		return gyro_key(st, (int)g - 1, key, val, line);
	}
	return inifile_bad(st->err, st->name, section_line, "unknown section [%s] (expected [run], [tone ...], [gyro N] or [gap ...])", sec);
}

int synth_scenario_load(struct synth_scenario *sc, const struct chantab *t,
			const char *path, struct dl_err *err)
{
	struct scenario_state *st = dl_calloc(1, sizeof(*st));
	char *text;
	size_t len;
	int rc, first_tone = sc->n_tones, first_gap = sc->n_gaps;

	st->sc = sc;
	st->t = t;
	st->name = path;
	st->err = err;
	st->first_tone = first_tone;
	st->first_gap = first_gap;
	rc = inifile_slurp(path, &text, &len, err);
	if (rc == 0) {
		rc = inifile_parse(text, len, path, scenario_handler, st, err);
		free(text);
	}
	for (int i = first_tone; rc == 0 && i < sc->n_tones; i++)
		if (sc->tone[i].freq_Hz <= 0)
			rc = inifile_bad(err, path, st->tone_line[i], "[%s] has no freq_Hz", st->tone_section[i]);
	for (int i = first_gap; rc == 0 && i < sc->n_gaps; i++)
		if (sc->gap[i].group == 0 || sc->gap[i].length_s <= 0)
			rc = inifile_bad(err, path, st->gap_line[i], "[%s] needs group and length_s", st->gap_section[i]);
	free(st);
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

int synth_write_run(struct synth *s, const char *path,
		    const struct rf_run_info *info,
		    const struct provenance *prov,
		    const struct synth_write_opts *opt, struct dl_err *err)
{
	struct rf_run_info ri = *info;
	struct chantab tab = *s->t;
	size_t block = (size_t)ceil(s->fs), got, ng = (size_t)tab.n_gyros;
	size_t nsec = (size_t)s->seconds, sec_done = 0;
	int32_t *rows = NULL, *gc = NULL;
	uint8_t *gv = NULL;
	struct progress pr;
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
	progress_start(&pr, "synth", (uint64_t)s->rows, opt->quiet);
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
		progress_update(&pr, (uint64_t)rf_accel_rows(w));
	}
	progress_finish(&pr);
	if (rc == 0 && gc && sec_done < nsec)
		rc = rf_append_rlg(w, (int64_t)sec_done, gc + sec_done * ng,
				   gv + sec_done * ng, nsec - sec_done, err);
	free(rows);
	free(gc);
	free(gv);
	if (rc) {
		rf_abort(w);
		return rc;
	}
	return rf_close(w, err);
}

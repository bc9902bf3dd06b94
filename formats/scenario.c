/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * scenario.c - reader of synth scenario files (formats/scenario.md) and of
 * the --tone / --gap specs that add to them (formats/scenario.h).
 *
 * A scenario is outside input like any other file a user hands in, so it
 * is parsed here, beside the other formats, and fuzzed
 * (tests/fuzz/scenario_fuzz.c); sim/synth.c only generates from the
 * struct this fills.  libinih does the INI syntax, through
 * formats/inifile.h so that every key knows its line; numeric [run] keys
 * are range-checked at their line.
 */
#include "scenario.h"
#include "inifile.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void scenario_defaults(struct synth_scenario *sc)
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

int scenario_parse_dead(struct synth_scenario *sc, const struct chantab *t, const char *spec,
			struct dl_err *err)
{
	int c = parse_channel_spec(t, spec);

	if (c < 0)
		return dl_fail(err, DL_EINVAL,
			       "--dead: no channel '%s' (name one channel: 1x, or 1..%d)", spec,
			       t->n_channels);
	sc->dead[c] = true;
	return 0;
}

int scenario_parse_tone(struct synth_tone *tone, const struct chantab *t, const char *spec,
			struct dl_err *err)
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
		return dl_fail(
			err, DL_EINVAL,
			"--tone '%s': expected CHANNEL:FREQ_HZ:AMPLITUDE[:PHASE_DEG[:H2:H3...]]",
			spec);
	tone->channel = parse_channel_spec(t, f[0]);
	if (tone->channel == -2)
		return dl_fail(err, DL_EINVAL,
			       "--tone '%s': no channel '%s' (use e.g. 1x, 24 or all)", spec, f[0]);
	if (!inifile_double(f[1], &tone->freq_Hz) || tone->freq_Hz < 0)
		return dl_fail(err, DL_EINVAL, "--tone '%s': frequency '%s' is not a number >= 0",
			       spec, f[1]);
	if (!inifile_double(f[2], &tone->amplitude))
		return dl_fail(err, DL_EINVAL, "--tone '%s': amplitude '%s' is not a number", spec,
			       f[2]);
	if (n > 3) {
		if (!inifile_double(f[3], &v))
			return dl_fail(err, DL_EINVAL, "--tone '%s': phase '%s' is not a number",
				       spec, f[3]);
		tone->phase_rad = v * M_PI / 180;
	}
	for (int h = 4; h < n; h++) {
		if (!inifile_double(f[h], &tone->harmonic[h - 4]))
			return dl_fail(err, DL_EINVAL, "--tone '%s': harmonic '%s' is not a number",
				       spec, f[h]);
		tone->n_harmonics = h - 3;
	}
	return 0;
}

static int parse_group(const struct chantab *t, const char *spec, int32_t *group)
{
	long n;
	if ((spec[0] == 'g' || spec[0] == 'G') && inifile_long(spec + 1, &n) && n >= 1 &&
	    n <= t->n_gyros) {
		*group = RF_GROUP_GYRO_BASE + (int32_t)n - 1;
		return 0;
	}
	if (inifile_long(spec, &n) && n >= 1 && n <= t->n_points) {
		*group = (int32_t)n;
		return 0;
	}
	return -1;
}

int scenario_parse_gap(struct synth_gap *gap, const struct chantab *t, const char *spec,
		       struct dl_err *err)
{
	char buf[256], *a, *b;

	if (!dl_strlcpy(buf, spec, sizeof(buf)) || !(a = strchr(buf, ':')) ||
	    !(b = strchr(a + 1, ':')))
		return dl_fail(
			err, DL_EINVAL,
			"--gap '%s': expected GROUP:START_S:LENGTH_S (GROUP = point 1..%d or g1..g%d)",
			spec, t->n_points, t->n_gyros);
	*a++ = '\0';
	*b++ = '\0';
	gap->file = NULL;
	gap->line = 0;
	if (parse_group(t, buf, &gap->group) < 0)
		return dl_fail(err, DL_EINVAL,
			       "--gap '%s': no channel group '%s' (point 1..%d or g1..g%d)", spec,
			       buf, t->n_points, t->n_gyros);
	if (!inifile_double(a, &gap->start_s) || gap->start_s < 0 ||
	    !inifile_double(b, &gap->length_s) || gap->length_s <= 0)
		return dl_fail(err, DL_EINVAL,
			       "--gap '%s': start must be >= 0 and length > 0 seconds", spec);
	return 0;
}

struct scenario_state {
	struct synth_scenario *sc;
	const struct chantab *t;
	const char *name;
	struct dl_err *err;
	char tone_section[SYNTH_MAX_TONES][64];
	char gap_section[SYNTH_MAX_GAPS][64];
	int tone_line[SYNTH_MAX_TONES], gap_line[SYNTH_MAX_GAPS]; /* headers */
	int first_tone, first_gap;
	int section_line; /* header line of the key being read */
};

/* The index of the tone (gap) that section `sec` describes, adding one
 * (and noting its header line) the first time the section is seen. */
static int section_slot(struct scenario_state *st, char names[][64], int *lines, int first,
			int *count, int max, const char *sec)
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
static int run_number(struct scenario_state *st, const char *key, const char *val, double d,
		      int line)
{
	struct synth_scenario *sc = st->sc;
	static const struct {
		const char *key;
		double lo, hi;
		bool open_lo;
	} lim[] = {
		{ "duration_s", 0, SYNTH_MAX_DURATION_S, true },
		{ "sample_rate_Hz", 0, CHT_MAX_RATE_HZ, true },
		{ "noise_rms", 0, 1e9, false },
		{ "mains_amplitude", 0, 1e9, false },
		{ "mains_Hz", 0, CHT_MAX_RATE_HZ, true },
		{ "latitude_deg", -90, 90, false },
		{ "start_unix_s", 0, (double)DL_TIME_MAX_S, false },
	};
	double *dst[] = { &sc->duration_s,
			  &sc->sample_rate_Hz,
			  &sc->noise_rms,
			  &sc->mains_amplitude,
			  &sc->mains_Hz,
			  &sc->latitude_deg,
			  NULL };
	for (size_t i = 0; i < sizeof(lim) / sizeof(lim[0]); i++) {
		if (strcmp(key, lim[i].key))
			continue;
		if (!(lim[i].open_lo ? d > lim[i].lo : d >= lim[i].lo) || d > lim[i].hi)
			return inifile_bad(st->err, st->name, line,
					   "[run] %s = %s is out of range %c%.10g, %.10g]", key,
					   val, lim[i].open_lo ? '(' : '[', lim[i].lo, lim[i].hi);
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
			return inifile_bad(st->err, st->name, line,
					   "earth_rate: '%s' is not true or false", val);
		return 0;
	}
	if (!strcmp(key, "seed")) {
		if (!inifile_long(val, &n) || n < 0)
			return inifile_bad(st->err, st->name, line,
					   "seed: '%s' is not a non-negative integer", val);
		sc->seed = (uint64_t)n;
		return 0;
	}
	if (!inifile_double(val, &d))
		return inifile_bad(st->err, st->name, line, "%s: '%s' is not a number", key, val);
	return run_number(st, key, val, d, line);
}

static int tone_key(struct scenario_state *st, const char *sec, const char *key, const char *val,
		    int line)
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
			return inifile_bad(st->err, st->name, line,
					   "channel: no channel '%s' (use e.g. 1x, 24 or all)",
					   val);
	} else if (!strcmp(key, "harmonics")) {
		tn->n_harmonics = inifile_doubles(val, tn->harmonic, SYNTH_MAX_HARMONICS);
		if (tn->n_harmonics < 0)
			return inifile_bad(st->err, st->name, line,
					   "harmonics: '%s' is not a list of up to %d numbers", val,
					   SYNTH_MAX_HARMONICS);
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
		return inifile_bad(st->err, st->name, line,
				   "[%s] %s: unknown key or value out of range", sec, key);
	}
	return 0;
}

/* The gyro error terms, once for the scenario file and --gyro: the
 * [gyro N] key, the option's short name, the field, and whether a
 * negative value means something (a bias or a ramp has a sign, a noise
 * coefficient has none). */
static const struct gyro_term {
	const char *key, *name;
	size_t offset;
	bool has_sign;
} gyro_terms[] = {
	{ "bias_deg_h", "bias", offsetof(struct gyronoise_params, bias_deg_h), true },
	{ "arw_deg_rt_h", "arw", offsetof(struct gyronoise_params, arw_deg_rt_h), false },
	{ "bias_instability_deg_h", "bi", offsetof(struct gyronoise_params, bias_instability_deg_h),
	  false },
	{ "rrw_deg_h_rt_h", "rrw", offsetof(struct gyronoise_params, rrw_deg_h_rt_h), false },
	{ "ramp_deg_h_h", "ramp", offsetof(struct gyronoise_params, ramp_deg_h_h), true },
	{ "quantization_arcsec", "q", offsetof(struct gyronoise_params, quantization_arcsec),
	  false },
};

/* The term named s (its key, or its short name); NULL if none is. */
static const struct gyro_term *gyro_term(const char *s, bool short_name)
{
	for (size_t i = 0; i < sizeof gyro_terms / sizeof gyro_terms[0]; i++)
		if (!strcmp(s, short_name ? gyro_terms[i].name : gyro_terms[i].key))
			return &gyro_terms[i];
	return NULL;
}

static double *term_field(struct gyronoise_params *p, const struct gyro_term *tm)
{
	return (double *)((char *)p + tm->offset);
}

static int gyro_key(struct scenario_state *st, int g, const char *key, const char *val, int line)
{
	const struct gyro_term *tm = gyro_term(key, false);
	double d;

	if (!inifile_double(val, &d))
		return inifile_bad(st->err, st->name, line, "%s: '%s' is not a number", key, val);
	if (!tm || (d < 0 && !tm->has_sign))
		return inifile_bad(st->err, st->name, line,
				   "[gyro %d] %s = %s: unknown key or value out of range", g + 1,
				   key, val);
	*term_field(&st->sc->gyro[g], tm) = d;
	return 0;
}

char *scenario_config_text(const char *channels_path, const struct chantab *t,
			   const char *scenario_path, struct dl_err *err)
{
	char *scen = NULL, *out;
	size_t len = 0, n;

	if (scenario_path && inifile_slurp(scenario_path, &scen, &len, err) < 0)
		return NULL;
	n = strlen(t->text) + len + strlen(channels_path) +
	    (scenario_path ? strlen(scenario_path) : 0) + 64;
	out = dl_malloc(n);
	snprintf(out, n, "; channel table %s\n%s%s%s%s%s", channels_path, t->text,
		 scenario_path ? "\n; scenario " : "", scenario_path ? scenario_path : "",
		 scenario_path ? "\n" : "", scen ? scen : "");
	free(scen);
	return out;
}

/* One TERM=VALUE of a --gyro spec, applied to gyros g0..g1. */
static int gyro_item(struct synth_scenario *sc, int g0, int g1, char *item, struct dl_err *err)
{
	char *eq = strchr(item, '=');
	const struct gyro_term *tm;
	double v;

	if (!eq)
		return dl_fail(err, DL_EINVAL, "--gyro-terms: '%s' is not TERM=VALUE", item);
	*eq = '\0';
	if (!inifile_double(eq + 1, &v))
		return dl_fail(err, DL_EINVAL, "--gyro-terms: '%s' is not a number", eq + 1);
	if (!(tm = gyro_term(item, true)))
		return dl_fail(err, DL_EINVAL,
			       "--gyro-terms: unknown term '%s' (bias, arw, bi, rrw, ramp, q)",
			       item);
	if (v < 0 && !tm->has_sign)
		return dl_fail(err, DL_EINVAL, "--gyro-terms: %s must not be negative", item);
	for (int g = g0; g <= g1; g++)
		*term_field(&sc->gyro[g], tm) = v;
	return 0;
}

int scenario_parse_gyro(struct synth_scenario *sc, int ngyros, const char *spec, struct dl_err *err)
{
	char *buf = dl_malloc(strlen(spec) + 1), *colon, *save = NULL, *item;
	long g;
	int g0 = 0, g1 = -1, rc = 0;

	strcpy(buf, spec);
	if (!(colon = strchr(buf, ':'))) {
		free(buf);
		return dl_fail(err, DL_EINVAL,
			       "--gyro-terms '%s': expected G:TERM=VALUE[,TERM=VALUE...]", spec);
	}
	*colon = '\0';
	if (!strcasecmp(buf, "all")) {
		g0 = 0;
		g1 = ngyros - 1;
	} else if ((buf[0] != 'g' && buf[0] != 'G') || !inifile_long(buf + 1, &g) || g < 1) {
		/* gN, the gyro selector of every command (a bare number was the old one) */
		rc = dl_fail(err, DL_EINVAL,
			     "--gyro-terms: '%s' is not a gyro: name it g1, g2, ... "
			     "(the first, the second, ...) or all",
			     buf);
	} else if (g > ngyros) {
		rc = dl_fail(err, DL_EINVAL, "--gyro-terms: no gyro '%s' (there are %d)", buf,
			     ngyros);
	} else {
		g0 = g1 = (int)g - 1;
	}
	for (item = strtok_r(colon + 1, ",", &save); !rc && item; item = strtok_r(NULL, ",", &save))
		rc = gyro_item(sc, g0, g1, item, err);
	free(buf);
	return rc;
}

static int gap_key(struct scenario_state *st, const char *sec, const char *key, const char *val,
		   int line)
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
			return inifile_bad(st->err, st->name, line,
					   "group: no channel group '%s' (point 1..%d or g1..g%d)",
					   val, st->t->n_points, st->t->n_gyros);
	} else if (!inifile_double(val, &d) || d < 0) {
		return inifile_bad(st->err, st->name, line, "%s: '%s' is not a number >= 0", key,
				   val);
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

static int scenario_handler(void *user, const char *sec, const char *key, const char *val, int line,
			    int section_line)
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
			return inifile_bad(st->err, st->name, section_line,
					   "[%s]: gyro number must be 1..%d", sec, CHT_MAX_GYROS);
		return gyro_key(st, (int)g - 1, key, val, line);
	}
	return inifile_bad(
		st->err, st->name, section_line,
		"unknown section [%s] (expected [run], [tone ...], [gyro N] or [gap ...])", sec);
}

int scenario_load(struct synth_scenario *sc, const struct chantab *t, const char *path,
		  struct dl_err *err)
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
			rc = inifile_bad(err, path, st->tone_line[i], "[%s] has no freq_Hz",
					 st->tone_section[i]);
	for (int i = first_gap; rc == 0 && i < sc->n_gaps; i++)
		if (sc->gap[i].group == 0 || sc->gap[i].length_s <= 0)
			rc = inifile_bad(err, path, st->gap_line[i],
					 "[%s] needs group and length_s", st->gap_section[i]);
	free(st);
	return rc;
}

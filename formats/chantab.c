/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * chantab.c - reads the channel table (INI, see formats/channel-table.md).
 *
 * formats/inifile.c does the reading (libinih, with line numbers); this
 * file interprets the keys of [daq], [point N] and [gyro N], then checks the
 * table as a whole (points and gyros numbered without holes, signal names
 * unique), naming the line of the section at fault.
 */
#include "chantab.h"
#include "inifile.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

struct parse_state {
	struct chantab *t;
	const char *name;
	struct dl_err *err;
	double full_scale_V; /* defaults from [daq] */
	double sensitivity;
	int point_line[CHT_MAX_POINTS + 1];
	int gyro_line[CHT_MAX_GYROS + 1];
	int max_point, max_gyro;
	bool sens_set[CHT_MAX_CHANNELS];
	bool fs_set[CHT_MAX_CHANNELS];
	bool gyro_axis_set[CHT_MAX_GYROS];
	int audio_line[CHT_MAX_CHANNELS]; /* line of x_audio_channel, 0 = default */
	bool rate_set;
	int line;
};

#define BAD(ps, ...) inifile_bad((ps)->err, (ps)->name, (ps)->line, __VA_ARGS__)

static bool parse_axis(const char *v, char *axis)
{
	if (v[0] && strchr("xyzXYZ", v[0]) && v[1] == '\0') {
		*axis = (char)tolower((unsigned char)v[0]);
		return true;
	}
	return false;
}

static int axis_index(char a)
{
	return a == 'x' ? 0 : a == 'y' ? 1 : 2;
}

/* "point 3" -> 3; 0 if the section is not of that kind, -1 if malformed */
static int section_number(const char *section, const char *kind)
{
	size_t k = strlen(kind);
	long n;

	if (strncasecmp(section, kind, k) || section[k] != ' ')
		return 0;
	if (!inifile_long(section + k + 1, &n) || n < 1 || n > 1000000)
		return -1;
	return (int)n;
}

static int daq_key(struct parse_state *ps, const char *key, const char *val)
{
	double d;

	if (!inifile_double(val, &d))
		return BAD(ps, "[daq] %s: '%s' is not a number", key, val);
	if (!strcmp(key, "sample_rate_Hz")) {
		if (d <= 0 || d > CHT_MAX_RATE_HZ)
			return BAD(ps, "[daq] sample_rate_Hz: %s is out of range (0, %g]", val,
				   CHT_MAX_RATE_HZ);
		ps->t->sample_rate_Hz = d;
		ps->rate_set = true;
	} else if (!strcmp(key, "rlg_rate_Hz")) {
		if (d <= 0 || d > 1000)
			return BAD(ps, "[daq] rlg_rate_Hz: %s is out of range (0, 1000]", val);
		ps->t->rlg_rate_Hz = d;
	} else if (!strcmp(key, "full_scale_V")) {
		if (d <= 0 || d > 1000)
			return BAD(ps, "[daq] full_scale_V: %s is out of range (0, 1000]", val);
		ps->full_scale_V = d;
	} else if (!strcmp(key, "sensitivity_mV_per_g")) {
		if (d <= 0 || d > 1e6)
			return BAD(ps, "[daq] sensitivity_mV_per_g: %s is out of range (0, 1e6]",
				   val);
		ps->sensitivity = d;
	} else {
		return BAD(ps, "[daq]: unknown key '%s'", key);
	}
	return 0;
}

/* x_sensitivity_mV_per_g, y_sign, z_signal, ...: one axis of a point. */
static int axis_key(struct parse_state *ps, struct cht_channel *c, const char *key, const char *val)
{
	const char *k = key + 2;
	double d;
	long n;

	if (!strcmp(k, "sensitivity_mV_per_g") || !strcmp(k, "full_scale_V")) {
		if (!inifile_double(val, &d) || d <= 0)
			return BAD(ps, "%s: '%s' is not a positive number", key, val);
		if (k[0] == 's') {
			c->sensitivity_mV_per_g = d;
			ps->sens_set[c->index] = true;
		} else {
			c->full_scale_V = d;
			ps->fs_set[c->index] = true;
		}
	} else if (!strcmp(k, "sign")) {
		if (!inifile_long(val, &n) || (n != 1 && n != -1))
			return BAD(ps, "%s: '%s' must be +1 or -1", key, val);
		c->sign = (int)n;
	} else if (!strcmp(k, "signal")) {
		if (!val[0] || !dl_strlcpy(c->signal, val, sizeof(c->signal)))
			return BAD(ps, "%s: '%s' is empty or longer than %d characters", key, val,
				   CHT_SIGNAL_LEN - 1);
	} else if (!strcmp(k, "audio_channel")) {
		if (!inifile_long(val, &n) || n < 1 || n > 4096)
			return BAD(ps, "%s: '%s' must be a channel number 1..4096", key, val);
		c->audio_channel = (int)n;
		ps->audio_line[c->index] = ps->line;
	} else if (!strcmp(k, "offset_m_per_s2")) {
		if (!inifile_double(val, &d))
			return BAD(ps, "%s: '%s' is not a number", key, val);
		c->offset = d;
	} else {
		return BAD(ps, "[point]: unknown key '%s'", key);
	}
	return 0;
}

static int point_key(struct parse_state *ps, int p, const char *key, const char *val)
{
	struct cht_channel *c = &ps->t->ch[3 * (p - 1)];
	double d, v3[3];

	if (!strcmp(key, "serial")) {
		for (int a = 0; a < 3; a++)
			dl_strlcpy(c[a].serial, val, sizeof(c[a].serial));
	} else if (!strcmp(key, "position_mm")) {
		if (inifile_doubles(val, v3, 3) != 3)
			return BAD(ps, "position_mm: '%s' is not three numbers x, y, z", val);
		for (int a = 0; a < 3; a++)
			memcpy(c[a].position_mm, v3, sizeof(v3));
	} else if (!strcmp(key, "sensitivity_mV_per_g") || !strcmp(key, "full_scale_V")) {
		bool sens = key[0] == 's';
		if (!inifile_double(val, &d) || d <= 0)
			return BAD(ps, "%s: '%s' is not a positive number", key, val);
		for (int a = 0; a < 3; a++) {
			if (sens && !ps->sens_set[c[a].index])
				c[a].sensitivity_mV_per_g = d;
			if (!sens && !ps->fs_set[c[a].index])
				c[a].full_scale_V = d;
		}
	} else if (key[0] && strchr("xyzXYZ", key[0]) && key[1] == '_') {
		return axis_key(ps, &c[axis_index((char)tolower((unsigned char)key[0]))], key, val);
	} else {
		return BAD(ps, "[point]: unknown key '%s'", key);
	}
	return 0;
}

static int gyro_key(struct parse_state *ps, int g, const char *key, const char *val)
{
	struct cht_gyro *gy = &ps->t->gyro[g - 1];
	double d;

	if (!strcmp(key, "axis")) {
		if (!parse_axis(val, &gy->axis))
			return BAD(ps, "axis: '%s' must be x, y or z", val);
		ps->gyro_axis_set[g - 1] = true;
	} else if (!strcmp(key, "dither_Hz")) {
		if (!inifile_double(val, &d) || d <= 0 || d > 1e5)
			return BAD(ps, "dither_Hz: '%s' is not a frequency in (0, 1e5]", val);
		gy->dither_Hz = d;
	} else if (!strcmp(key, "scale_arcsec_per_count")) {
		if (!inifile_double(val, &d) || d <= 0)
			return BAD(ps, "scale_arcsec_per_count: '%s' is not a positive number",
				   val);
		gy->scale_arcsec_per_count = d;
	} else if (!strcmp(key, "serial")) {
		dl_strlcpy(gy->serial, val, sizeof(gy->serial));
	} else if (!strcmp(key, "signal")) {
		if (!val[0] || !dl_strlcpy(gy->signal, val, sizeof(gy->signal)))
			return BAD(ps, "signal: '%s' is empty or longer than %d characters", val,
				   CHT_SIGNAL_LEN - 1);
	} else {
		return BAD(ps, "[gyro]: unknown key '%s'", key);
	}
	return 0;
}

static void init_point(struct parse_state *ps, int p)
{
	for (int a = 0; a < 3; a++) {
		struct cht_channel *c = &ps->t->ch[3 * (p - 1) + a];
		c->index = 3 * (p - 1) + a;
		c->point = p;
		c->axis = "xyz"[a];
		c->sign = 1;
		c->sensitivity_mV_per_g = ps->sensitivity;
		c->full_scale_V = ps->full_scale_V;
		c->audio_channel = c->index + 1;
		snprintf(c->signal, sizeof(c->signal), "ACC%d_%c", p, "XYZ"[a]);
		snprintf(c->name, sizeof(c->name), "%d%c", p, "xyz"[a]);
	}
}

static void init_gyro(struct parse_state *ps, int g)
{
	struct cht_gyro *gy = &ps->t->gyro[g - 1];
	gy->index = g - 1;
	gy->scale_arcsec_per_count = 1.0;
	snprintf(gy->signal, sizeof(gy->signal), "RLG%d_ANGLE", g);
	snprintf(gy->name, sizeof(gy->name), "g%d", g);
}

/* A [point N] or [gyro N] section (kind "point" or "gyro"): N, 0 when the
 * section is not of that kind, or DL_EINVAL when N is not 1..max.  The first
 * time N is seen its header line goes to first_line[N], init fills its
 * defaults and *max_seen is raised; ps->line is then the key's line. */
static int numbered_section(struct parse_state *ps, const char *section, const char *kind, int max,
			    int *first_line, int *max_seen, void (*init)(struct parse_state *, int),
			    int line)
{
	int n = section_number(section, kind);

	if (n < 0 || n > max)
		return BAD(ps, "[%s]: %s number must be 1..%d", section, kind, max);
	if (n > 0) {
		if (!first_line[n]) {
			first_line[n] = ps->line;
			init(ps, n);
			if (n > *max_seen)
				*max_seen = n;
		}
		ps->line = line;
	}
	return n;
}

static int handler(void *user, const char *section, const char *key, const char *val, int line,
		   int section_line)
{
	struct parse_state *ps = user;
	int p, g;

	/* what is wrong with a whole section is told at its header */
	ps->line = section_line ? section_line : line;
	if (!strcasecmp(section, "daq")) {
		ps->line = line;
		return daq_key(ps, key, val);
	}
	p = numbered_section(ps, section, "point", CHT_MAX_POINTS, ps->point_line, &ps->max_point,
			     init_point, line);
	if (p)
		return p < 0 ? p : point_key(ps, p, key, val);
	g = numbered_section(ps, section, "gyro", CHT_MAX_GYROS, ps->gyro_line, &ps->max_gyro,
			     init_gyro, line);
	if (g)
		return g < 0 ? g : gyro_key(ps, g, key, val);
	return BAD(ps, "unknown section [%s] (expected [daq], [point N] or [gyro N])", section);
}

static int check_gyros(struct parse_state *ps)
{
	for (int g = 1; g <= ps->max_gyro; g++) {
		if (!ps->gyro_line[g])
			return inifile_bad(
				ps->err, ps->name, ps->gyro_line[ps->max_gyro],
				"[gyro %d] is missing (gyros must be numbered 1..%d without holes)",
				g, ps->max_gyro);
		if (!ps->gyro_axis_set[g - 1])
			return inifile_bad(ps->err, ps->name, ps->gyro_line[g],
					   "[gyro %d] has no axis", g);
		if (ps->t->gyro[g - 1].dither_Hz <= 0)
			return inifile_bad(ps->err, ps->name, ps->gyro_line[g],
					   "[gyro %d] has no dither_Hz", g);
	}
	return 0;
}

/* Each recorded source (DBC signal, audio file channel) feeds one
 * channel or gyro: two readers of one source would silently get the same
 * data.  Reported at the second user's key (or section) line. */
static int check_unique_sources(struct parse_state *ps)
{
	const struct chantab *t = ps->t;
	for (int i = 0; i < t->n_channels; i++) {
		const struct cht_channel *c = &t->ch[i];
		for (int j = 0; j < i; j++) {
			if (!strcmp(t->ch[j].signal, c->signal))
				return inifile_bad(
					ps->err, ps->name, ps->point_line[c->point],
					"channel %s uses signal %s, already used by channel %s",
					c->name, c->signal, t->ch[j].name);
			if (t->ch[j].audio_channel == c->audio_channel)
				return inifile_bad(
					ps->err, ps->name,
					ps->audio_line[i] ? ps->audio_line[i]
							  : ps->point_line[c->point],
					"channel %s uses audio_channel %d, already used by channel %s",
					c->name, c->audio_channel, t->ch[j].name);
		}
	}
	for (int g = 0; g < t->n_gyros; g++) {
		const struct cht_gyro *gy = &t->gyro[g];
		for (int j = 0; j < g; j++)
			if (!strcmp(t->gyro[j].signal, gy->signal))
				return inifile_bad(ps->err, ps->name, ps->gyro_line[g + 1],
						   "gyros %s and %s both use signal %s",
						   t->gyro[j].name, gy->name, gy->signal);
		for (int i = 0; i < t->n_channels; i++)
			if (!strcmp(t->ch[i].signal, gy->signal))
				return inifile_bad(
					ps->err, ps->name, ps->gyro_line[g + 1],
					"gyro %s uses signal %s, already used by channel %s",
					gy->name, gy->signal, t->ch[i].name);
	}
	return 0;
}

/* Cross-section checks once everything is read. */
static int check_table(struct parse_state *ps)
{
	struct chantab *t = ps->t;

	if (ps->max_point == 0)
		return dl_fail(
			ps->err, DL_EINVAL,
			"%s: no [point N] sections: the table lists no accelerometer channels",
			ps->name);
	for (int p = 1; p <= ps->max_point; p++)
		if (!ps->point_line[p])
			return inifile_bad(
				ps->err, ps->name, ps->point_line[ps->max_point],
				"[point %d] is missing (points must be numbered 1..%d without holes)",
				p, ps->max_point);
	if (check_gyros(ps))
		return DL_EINVAL;
	if (!ps->rate_set)
		return dl_fail(ps->err, DL_EINVAL, "%s: [daq] sample_rate_Hz is missing", ps->name);
	t->n_points = ps->max_point;
	t->n_channels = 3 * ps->max_point;
	t->n_gyros = ps->max_gyro;
	for (int i = 0; i < t->n_channels; i++) {
		struct cht_channel *c = &t->ch[i];
		c->conversion = cht_conversion(c->full_scale_V, c->sensitivity_mV_per_g, c->sign);
	}
	return check_unique_sources(ps);
}

int cht_parse(struct chantab *t, const char *text, size_t len, const char *name, struct dl_err *err)
{
	struct parse_state *ps = dl_calloc(1, sizeof(*ps));
	int rc;

	memset(t, 0, sizeof(*t));
	t->rlg_rate_Hz = 1.0;
	dl_strlcpy(t->path, name, sizeof(t->path));
	t->text = dl_malloc(len + 1);
	memcpy(t->text, text, len);
	t->text[len] = '\0';
	ps->t = t;
	ps->name = name;
	ps->err = err;
	ps->full_scale_V = 1.0;
	ps->sensitivity = 10.0;
	rc = inifile_parse(text, len, name, handler, ps, err);
	if (rc == 0)
		rc = check_table(ps);
	free(ps);
	return rc;
}

int cht_load(struct chantab *t, const char *path, struct dl_err *err)
{
	char *text;
	size_t len;
	int rc;

	memset(t, 0, sizeof(*t));
	rc = inifile_slurp(path, &text, &len, err);
	if (rc)
		return rc;
	rc = cht_parse(t, text, len, path, err);
	free(text);
	return rc;
}

void cht_release(struct chantab *t)
{
	free(t->text);
	t->text = NULL;
}

int cht_find_channel(const struct chantab *t, const char *name)
{
	for (int i = 0; i < t->n_channels; i++)
		if (!strcasecmp(t->ch[i].name, name))
			return i;
	return -1;
}

/* Adds channel i to idx[0..*n) unless it is there. */
static void select_add(int *idx, int *n, int i)
{
	for (int k = 0; k < *n; k++)
		if (idx[k] == i)
			return;
	idx[(*n)++] = i;
}

int cht_select(const struct chantab *t, const char *list, int idx[CHT_MAX_CHANNELS],
	       struct dl_err *err)
{
	int n = 0;
	const char *p = list;

	for (;;) {
		size_t len = strcspn(p, ",");
		char field[24];
		char *end;
		long pt;
		int c = -1;
		if (len > 0 && len < sizeof(field)) {
			memcpy(field, p, len);
			field[len] = 0;
			c = cht_find_channel(t, field);
			pt = strtol(field, &end, 10);
			if (c >= 0)
				select_add(idx, &n, c);
			else if (*end == 0 && end != field && pt >= 1 && pt <= t->n_points) {
				for (int k = 0; k < t->n_channels; k++)
					if (t->ch[k].point == pt)
						select_add(idx, &n, k);
			} else {
				len = 0; /* an unknown name: the error below */
			}
		}
		if (len == 0 || len >= sizeof(field))
			return dl_fail(
				err, DL_EINVAL,
				"no channel '%.*s' in the run (names look like 1x, points 1..%d)",
				(int)(strcspn(p, ",") < 32 ? strcspn(p, ",") : 32), p, t->n_points);
		p += len;
		if (!*p)
			return n;
		p++;
	}
}

int cht_gyro_on_axis(const struct chantab *t, char axis)
{
	for (int g = 0; g < t->n_gyros; g++)
		if (t->gyro[g].axis == axis)
			return g;
	return -1;
}

int cht_audio_channels(const struct chantab *t)
{
	int n = 0;
	for (int i = 0; i < t->n_channels; i++)
		if (t->ch[i].audio_channel > n)
			n = t->ch[i].audio_channel;
	return n;
}

double cht_conversion(double full_scale_V, double sensitivity_mV_per_g, int sign)
{
	/* counts -> volts -> g -> m/s^2 */
	return (double)sign * (full_scale_V / 8388608.0) / (sensitivity_mV_per_g / 1000.0) *
	       STANDARD_GRAVITY;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imu.c - reader and rewriter of IMU description files (formats/imu.h,
 * syntax in formats/imu-file.md).
 *
 * libinih does the INI syntax, through formats/inifile.h so that every
 * key knows its line.  Keys carry their unit in their name and
 * are converted to SI here, from one table.  Values that a section does not
 * set come from the [isolators] / [gyros] default sections; what is still
 * missing after the whole file is read is reported with the line of the
 * section header.
 */
#include "imu.h"
#include "../common/outfile.h"
#include "../common/sha256.h"
#include "inifile.h"

#include <ctype.h>
#include <stdarg.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* What a key sets. */
enum imu_field {
	F_NAME,
	F_MASS,
	F_CENTROID,
	F_INERTIA,
	F_INCLUDES,
	F_DAMPING,
	F_PAPER_ETA,
	F_POS,
	F_AXIS,
	F_EULER,
	F_KAX,
	F_KRAD,
	F_KRAD2,
	F_ETA,
	F_GMASS,
	F_J,
	F_JT,
	F_KD,
	F_FD,
	F_Q,
	F_AXES,
	F_TMASS,
	F_TRANGE,
	F_NFIELDS
};

/* Which section kinds a key may appear in (bit mask). */
enum { S_IMU = 1, S_ISO = 2, S_GYRO = 4, S_ACC = 8, S_TRIM = 16 };

struct key_def {
	const char *key;
	enum imu_field field;
	int n;        /* number of values, 0 for text */
	double scale; /* to SI */
	int sections;
};

static const struct key_def keys[] = {
	{ "name", F_NAME, 0, 1, S_IMU },
	{ "mass_kg", F_MASS, 1, 1, S_IMU },
	{ "mass_g", F_MASS, 1, 1e-3, S_IMU },
	{ "centroid_mm", F_CENTROID, 3, 1e-3, S_IMU },
	{ "centroid_m", F_CENTROID, 3, 1, S_IMU },
	{ "inertia_kg_mm2", F_INERTIA, 9, 1e-6, S_IMU },
	{ "inertia_kg_m2", F_INERTIA, 9, 1, S_IMU },
	{ "includes_gyros", F_INCLUDES, 0, 1, S_IMU },
	{ "damping", F_DAMPING, 0, 1, S_IMU },
	{ "paper_loss_factor", F_PAPER_ETA, 1, 1, S_IMU },
	{ "position_mm", F_POS, 3, 1e-3, S_ISO | S_GYRO | S_ACC | S_TRIM },
	{ "position_m", F_POS, 3, 1, S_ISO | S_GYRO | S_ACC | S_TRIM },
	{ "axis", F_AXIS, 3, 1, S_ISO | S_GYRO | S_ACC },
	{ "euler_zyx_deg", F_EULER, 3, M_PI / 180, S_ISO },
	{ "k_axial_N_per_mm", F_KAX, 1, 1e3, S_ISO },
	{ "k_axial_N_per_m", F_KAX, 1, 1, S_ISO },
	{ "k_radial_N_per_mm", F_KRAD, 1, 1e3, S_ISO },
	{ "k_radial_N_per_m", F_KRAD, 1, 1, S_ISO },
	{ "k_radial2_N_per_mm", F_KRAD2, 1, 1e3, S_ISO },
	{ "k_radial2_N_per_m", F_KRAD2, 1, 1, S_ISO },
	{ "loss_factor", F_ETA, 1, 1, S_ISO },
	{ "mass_kg", F_GMASS, 1, 1, S_GYRO },
	{ "inertia_kg_mm2", F_J, 1, 1e-6, S_GYRO },
	{ "inertia_kg_m2", F_J, 1, 1, S_GYRO },
	{ "transverse_inertia_kg_mm2", F_JT, 1, 1e-6, S_GYRO },
	{ "transverse_inertia_kg_m2", F_JT, 1, 1, S_GYRO },
	{ "k_dither_Nm_per_rad", F_KD, 1, 1, S_GYRO },
	{ "dither_Hz", F_FD, 1, 1, S_GYRO },
	{ "Q", F_Q, 1, 1, S_GYRO },
	{ "axes", F_AXES, 0, 1, S_ACC },
	{ "mass_g", F_TMASS, 1, 1e-3, S_TRIM },
	{ "mass_kg", F_TMASS, 1, 1, S_TRIM },
	{ "mass_range_g", F_TRANGE, 2, 1e-3, S_TRIM },
	{ "mass_range_kg", F_TRANGE, 2, 1, S_TRIM },
};

/* Values of one section as read, before defaults are applied. */
struct sec_vals {
	bool set[F_NFIELDS];
	double v[F_NFIELDS][9];
	char text[F_NFIELDS][64];
	int line[F_NFIELDS];
	const char *key[F_NFIELDS]; /* the key (unit variant) that set it */
	int header_line;
	char name[IMU_NAME_LEN];
};

struct parse_state {
	int line;
	int section_line; /* of the current section's header */
	const char *file;
	struct dl_err *err;
	int rc;
	struct sec_vals imu, iso_def, gyro_def;
	int n_iso, n_gyro, n_acc, n_trim;
	struct sec_vals *iso, *gyro, *acc, *trim;
	char cur_section[128];
	struct sec_vals *cur;
	int cur_kind;
};

static int fail_at(struct parse_state *ps, int line, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
static int fail_at(struct parse_state *ps, int line, const char *fmt, ...)
{
	char msg[768];
	va_list ap;

	if (ps->rc)
		return 0;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	ps->rc = dl_fail(ps->err, DL_EINVAL, "%s:%d: %s", ps->file, line, msg);
	return 0;
}

static struct sec_vals *grow(struct sec_vals **arr, int *n, int max)
{
	if (*n >= max)
		return NULL;
	*arr = dl_realloc(*arr, (size_t)(*n + 1) * sizeof(**arr));
	memset(&(*arr)[*n], 0, sizeof(**arr));
	return &(*arr)[(*n)++];
}

/* The next [KIND N] section in arr as the current section kind, or NULL
 * when there are max of them already (the error is recorded, `what` in it). */
static struct sec_vals *numbered_section(struct parse_state *ps, struct sec_vals **arr, int *n,
					 int max, int kind, const char *what)
{
	struct sec_vals *s = grow(arr, n, max);

	ps->cur_kind = kind;
	if (!s)
		fail_at(ps, ps->section_line, "more than %d %s", max, what);
	return s;
}

/* Switches to a new section named `section`. */
static int enter_section(struct parse_state *ps, const char *section)
{
	const char *arg = strchr(section, ' ');
	size_t kl = arg ? (size_t)(arg - section) : strlen(section);
	struct sec_vals *s = NULL;

	dl_strlcpy(ps->cur_section, section, sizeof(ps->cur_section));
	while (arg && *arg == ' ')
		arg++;
	if (!strcmp(section, "imu")) {
		s = &ps->imu, ps->cur_kind = S_IMU;
	} else if (!strcmp(section, "isolators")) {
		s = &ps->iso_def, ps->cur_kind = S_ISO;
	} else if (!strcmp(section, "gyros")) {
		s = &ps->gyro_def, ps->cur_kind = S_GYRO;
	} else if (arg && *arg && kl == 8 && !strncmp(section, "isolator", 8)) {
		if (!(s = numbered_section(ps, &ps->iso, &ps->n_iso, IMU_MAX_ISOLATORS, S_ISO,
					   "isolators")))
			return 0;
	} else if (arg && *arg && kl == 4 && !strncmp(section, "gyro", 4)) {
		if (!(s = numbered_section(ps, &ps->gyro, &ps->n_gyro, IMU_MAX_GYROS, S_GYRO,
					   "gyros")))
			return 0;
	} else if (arg && *arg && kl == 5 && !strncmp(section, "accel", 5)) {
		if (!(s = numbered_section(ps, &ps->acc, &ps->n_acc, IMU_MAX_ACCELS, S_ACC,
					   "accelerometer points")))
			return 0;
	} else if (arg && *arg && kl == 4 && !strncmp(section, "trim", 4)) {
		if (!(s = numbered_section(ps, &ps->trim, &ps->n_trim, IMU_MAX_TRIMS, S_TRIM,
					   "trim sites")))
			return 0;
	} else {
		return fail_at(ps, ps->section_line,
			       "unknown section [%s] (expected [imu], [isolators], "
			       "[isolator N], [gyros], [gyro N], [accel N] or [trim NAME])",
			       section);
	}
	if (s->header_line && s != &ps->imu && s != &ps->iso_def && s != &ps->gyro_def)
		return fail_at(ps, ps->section_line, "duplicate section [%s]", section);
	if (!s->header_line) {
		s->header_line = ps->section_line;
		dl_strlcpy(s->name, arg ? arg : section, sizeof(s->name));
	}
	ps->cur = s;
	return 1;
}

static bool same_named(const struct sec_vals *arr, int n, const char *name)
{
	for (int i = 0; i < n - 1; i++)
		if (!strcmp(arr[i].name, name))
			return true;
	return false;
}

static int handle_key(struct parse_state *ps, const char *section, const char *name,
		      const char *value)
{
	const struct key_def *kd = NULL;

	if (ps->rc)
		return 0;

	if (!*section)
		return fail_at(ps, ps->line, "key '%s' outside a section", name);
	if (!ps->cur || strcmp(section, ps->cur_section)) {
		if (!enter_section(ps, section))
			return 0;
		if ((ps->cur_kind == S_ISO && same_named(ps->iso, ps->n_iso, ps->cur->name)) ||
		    (ps->cur_kind == S_GYRO && same_named(ps->gyro, ps->n_gyro, ps->cur->name)) ||
		    (ps->cur_kind == S_ACC && same_named(ps->acc, ps->n_acc, ps->cur->name)) ||
		    (ps->cur_kind == S_TRIM && same_named(ps->trim, ps->n_trim, ps->cur->name)))
			return fail_at(ps, ps->section_line, "duplicate section [%s]", section);
	}
	for (size_t i = 0; i < sizeof(keys) / sizeof(keys[0]); i++)
		if (!strcmp(keys[i].key, name) && (keys[i].sections & ps->cur_kind)) {
			kd = &keys[i];
			break;
		}
	if (!kd)
		return fail_at(ps, ps->line, "unknown key '%s' in [%s]", name, section);
	if (ps->cur->set[kd->field] && !strcmp(ps->cur->key[kd->field], name))
		return fail_at(ps, ps->line, "'%s' given twice in [%s] (first on line %d)", name,
			       section, ps->cur->line[kd->field]);
	if (ps->cur->set[kd->field])
		return fail_at(
			ps, ps->line,
			"'%s' and '%s' (line %d) in [%s] set the same value in different units: give one",
			name, ps->cur->key[kd->field], ps->cur->line[kd->field], section);
	if (kd->n == 0) {
		if (!dl_strlcpy(ps->cur->text[kd->field], value, sizeof(ps->cur->text[0])))
			return fail_at(ps, ps->line, "value of '%s' is too long", name);
	} else {
		if (inifile_doubles(value, ps->cur->v[kd->field], 9) != kd->n)
			return fail_at(ps, ps->line, "'%s' needs %d number%s, got '%s'", name,
				       kd->n, kd->n > 1 ? "s" : "", value);
		for (int i = 0; i < kd->n; i++)
			ps->cur->v[kd->field][i] *= kd->scale;
	}
	ps->cur->set[kd->field] = true;
	ps->cur->line[kd->field] = ps->line;
	ps->cur->key[kd->field] = kd->key;
	return 1;
}

static int handler(void *user, const char *section, const char *name, const char *value, int line,
		   int section_line)
{
	struct parse_state *ps = user;

	ps->line = line;
	ps->section_line = section_line ? section_line : line;
	handle_key(ps, section, name, value);
	return ps->rc;
}

/* ---- checks and conversion into struct imu_desc ---- */

static bool get(const struct sec_vals *s, const struct sec_vals *def, enum imu_field f,
		const double **v, int *line)
{
	if (s->set[f]) {
		*v = s->v[f], *line = s->line[f];
		return true;
	}
	if (def && def->set[f]) {
		*v = def->v[f], *line = def->line[f];
		return true;
	}
	return false;
}

static int need(struct parse_state *ps, const struct sec_vals *s, const struct sec_vals *def,
		enum imu_field f, const char *what, const char *sec, double lo, double *out,
		int *line)
{
	const double *v;

	if (!get(s, def, f, &v, line))
		return fail_at(ps, s->header_line, "[%s%s%s]: missing %s", sec,
			       strcmp(sec, s->name) ? " " : "", strcmp(sec, s->name) ? s->name : "",
			       what);
	if (!(v[0] > lo))
		return fail_at(ps, *line, "%s must be > %g, got %g", what, lo, v[0]);
	*out = v[0];
	return 1;
}

static bool unit_vector(const double *in, double *out)
{
	double n = sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2]);

	if (!(n > 1e-9))
		return false;
	for (int i = 0; i < 3; i++)
		out[i] = in[i] / n;
	return true;
}

/* Any unit vector perpendicular to a. */
static void perpendicular(const double *a, double *p)
{
	double t[3] = { 0, 0, 0 }, d;
	int k = fabs(a[0]) < 0.9 ? 0 : 1;

	t[k] = 1;
	d = t[0] * a[0] + t[1] * a[1] + t[2] * a[2];
	for (int i = 0; i < 3; i++)
		t[i] -= d * a[i];
	unit_vector(t, p);
}

/* Columns of R = Rz(a) Ry(b) Rx(c): the local x, y, z axes. */
static void euler_axes(const double *e, double x[3], double y[3])
{
	double ca = cos(e[0]), sa = sin(e[0]), cb = cos(e[1]), sb = sin(e[1]);
	double cc = cos(e[2]), sc = sin(e[2]);

	x[0] = ca * cb, x[1] = sa * cb, x[2] = -sb;
	y[0] = ca * sb * sc - sa * cc, y[1] = sa * sb * sc + ca * cc, y[2] = cb * sc;
}

static int finish_isolator(struct parse_state *ps, const struct sec_vals *s, struct imu_isolator *o)
{
	const double *v;
	int line;

	dl_strlcpy(o->name, s->name, sizeof(o->name));
	if (!get(s, NULL, F_POS, &v, &line))
		return fail_at(ps, s->header_line, "[isolator %s]: missing position_mm", s->name);
	memcpy(o->pos, v, sizeof(o->pos));
	o->pos_line = line;
	if (s->set[F_AXIS] && s->set[F_EULER])
		return fail_at(ps, s->line[F_EULER], "give either axis or euler_zyx_deg, not both");
	if (get(s, s->set[F_AXIS] ? NULL : &ps->iso_def, F_EULER, &v, &line)) {
		euler_axes(v, o->axis, o->radial);
	} else {
		if (get(s, &ps->iso_def, F_AXIS, &v, &line) && !unit_vector(v, o->axis))
			return fail_at(ps, line, "axis must not be the zero vector");
		if (!get(s, &ps->iso_def, F_AXIS, &v, &line))
			return fail_at(ps, s->header_line,
				       "[isolator %s]: missing axis (or euler_zyx_deg)", s->name);
		perpendicular(o->axis, o->radial);
	}
	if (!need(ps, s, &ps->iso_def, F_KAX, "k_axial", "isolator", 0, &o->k_axial, &line) ||
	    !need(ps, s, &ps->iso_def, F_KRAD, "k_radial", "isolator", 0, &o->k_radial, &line))
		return 0;
	o->k_radial2 = o->k_radial;
	if (get(s, &ps->iso_def, F_KRAD2, &v, &line)) {
		if (!(v[0] > 0))
			return fail_at(ps, line, "k_radial2 must be > 0, got %g", v[0]);
		o->k_radial2 = v[0];
		o->k_radial2_given = true;
	}
	/* where an optimized stiffness is written back (imu_write) */
	o->k_line[0] = s->set[F_KAX] ? s->line[F_KAX] : 0;
	o->k_line[1] = s->set[F_KRAD] ? s->line[F_KRAD] : 0;
	o->k_line[2] = s->set[F_KRAD2] ? s->line[F_KRAD2] : 0;
	o->loss_factor = 0;
	if (get(s, &ps->iso_def, F_ETA, &v, &line)) {
		if (!(v[0] >= 0 && v[0] < 10))
			return fail_at(ps, line, "loss_factor must be in [0, 10), got %g", v[0]);
		o->loss_factor = v[0];
	}
	return 1;
}

static int finish_gyro(struct parse_state *ps, const struct sec_vals *s, struct imu_gyro *o)
{
	const double *v;
	int line, lf = 0, lk = 0;
	bool has_f, has_k;
	const double *vf = NULL, *vk = NULL;

	dl_strlcpy(o->name, s->name, sizeof(o->name));
	if (!get(s, NULL, F_POS, &v, &line))
		return fail_at(ps, s->header_line, "[gyro %s]: missing position_mm", s->name);
	memcpy(o->pos, v, sizeof(o->pos));
	if (!get(s, NULL, F_AXIS, &v, &line))
		return fail_at(ps, s->header_line, "[gyro %s]: missing axis", s->name);
	if (!unit_vector(v, o->axis))
		return fail_at(ps, line, "axis must not be the zero vector");
	if (!need(ps, s, &ps->gyro_def, F_J, "inertia (dither inertia)", "gyro", 0, &o->J, &line) ||
	    !need(ps, s, &ps->gyro_def, F_Q, "Q", "gyro", 0, &o->Q, &line))
		return 0;
	o->mass = 0;
	if (get(s, &ps->gyro_def, F_GMASS, &v, &line)) {
		if (!(v[0] >= 0))
			return fail_at(ps, line, "mass must be >= 0, got %g", v[0]);
		o->mass = v[0];
	}
	o->J_transverse = 0;
	if (get(s, &ps->gyro_def, F_JT, &v, &line)) {
		if (!(v[0] >= 0))
			return fail_at(ps, line, "transverse_inertia must be >= 0, got %g", v[0]);
		o->J_transverse = v[0];
	}
	has_f = get(s, NULL, F_FD, &vf, &lf);
	has_k = get(s, NULL, F_KD, &vk, &lk);
	if (has_f && has_k)
		return fail_at(ps, lk, "give either dither_Hz or k_dither_Nm_per_rad, not both");
	if (!has_f && !has_k)
		return fail_at(ps, s->header_line,
			       "[gyro %s]: missing dither_Hz (or k_dither_Nm_per_rad)", s->name);
	if (has_f) {
		if (!(vf[0] > 0))
			return fail_at(ps, lf, "dither_Hz must be > 0, got %g", vf[0]);
		o->dither_Hz = vf[0];
		o->k_dither = o->J * pow(2 * M_PI * vf[0], 2);
	} else {
		if (!(vk[0] > 0))
			return fail_at(ps, lk, "k_dither must be > 0, got %g", vk[0]);
		o->k_dither = vk[0];
		o->dither_Hz = sqrt(vk[0] / o->J) / (2 * M_PI);
	}
	return 1;
}

static int finish_accel(struct parse_state *ps, const struct sec_vals *s, struct imu_accel *o)
{
	const double *v;
	int line;

	dl_strlcpy(o->name, s->name, sizeof(o->name));
	if (!get(s, NULL, F_POS, &v, &line))
		return fail_at(ps, s->header_line, "[accel %s]: missing position_mm", s->name);
	memcpy(o->pos, v, sizeof(o->pos));
	if (s->set[F_AXIS] && s->set[F_AXES])
		return fail_at(ps, s->line[F_AXES], "give either axes or axis, not both");
	if (s->set[F_AXIS]) {
		o->n_axes = 1;
		if (!unit_vector(s->v[F_AXIS], o->axis[0]))
			return fail_at(ps, s->line[F_AXIS], "axis must not be the zero vector");
		strcpy(o->axis_name[0], "a");
		return 1;
	}
	const char *ax = s->set[F_AXES] ? s->text[F_AXES] : "xyz";
	o->n_axes = 0;
	for (const char *c = ax; *c; c++) {
		int k = *c - 'x';
		if (isspace((unsigned char)*c) || *c == ',')
			continue;
		if (k < 0 || k > 2 || o->n_axes >= 3)
			return fail_at(ps, s->line[F_AXES],
				       "axes must be letters from x, y, z (at most 3), got '%s'",
				       ax);
		memset(o->axis[o->n_axes], 0, sizeof(o->axis[0]));
		o->axis[o->n_axes][k] = 1;
		snprintf(o->axis_name[o->n_axes], sizeof(o->axis_name[0]), "%c", *c);
		o->n_axes++;
	}
	if (!o->n_axes)
		return fail_at(ps, s->line[F_AXES], "axes is empty");
	return 1;
}

/* The box the file's isolators, gyros and accelerometer points span (m);
 * returns the margin beyond it where a trim site on the block can still
 * sensibly be: 20 % of the box's largest side. */
static double block_extent(const struct imu_desc *d, double lo[3], double hi[3])
{
	const double *pts[IMU_MAX_ISOLATORS + IMU_MAX_GYROS + IMU_MAX_ACCELS + 1];
	int n = 0;
	double big = 0;

	pts[n++] = d->centroid;
	for (int i = 0; i < d->n_isolators; i++)
		pts[n++] = d->iso[i].pos;
	for (int i = 0; i < d->n_gyros; i++)
		pts[n++] = d->gyro[i].pos;
	for (int i = 0; i < d->n_accels; i++)
		pts[n++] = d->acc[i].pos;
	for (int a = 0; a < 3; a++) {
		lo[a] = hi[a] = pts[0][a];
		for (int i = 1; i < n; i++)
			lo[a] = fmin(lo[a], pts[i][a]), hi[a] = fmax(hi[a], pts[i][a]);
		big = fmax(big, hi[a] - lo[a]);
	}
	return 0.2 * big;
}

/* A trim site: position on the block, a mass range a balancing weight can
 * have (at most a tenth of the IMU's mass: more is a redesign, not a
 * trim), the installed mass 0 or in that range. */
static int finish_trim(struct parse_state *ps, const struct sec_vals *s, const struct imu_desc *d,
		       struct imu_trim *o)
{
	const double *v;
	double lo[3], hi[3], margin;
	int line;

	dl_strlcpy(o->name, s->name, sizeof(o->name));
	if (!get(s, NULL, F_POS, &v, &line))
		return fail_at(ps, s->header_line, "[trim %s]: missing position_mm", s->name);
	memcpy(o->pos, v, sizeof(o->pos));
	o->pos_line = line;
	margin = block_extent(d, lo, hi);
	for (int a = 0; a < 3; a++)
		if (!(v[a] >= lo[a] - margin && v[a] <= hi[a] + margin))
			return fail_at(
				ps, line,
				"trim site %s: %c = %g mm is off the block (its isolators, "
				"gyros and accelerometer points span %c = %g to %g mm, and a "
				"trim site may lie at most %g mm beyond)",
				s->name, 'x' + a, v[a] * 1e3, 'x' + a, lo[a] * 1e3, hi[a] * 1e3,
				margin * 1e3);
	if (!get(s, NULL, F_TRANGE, &v, &line))
		return fail_at(ps, s->header_line,
			       "[trim %s]: missing mass_range_g (the lightest and heaviest "
			       "mass that may be installed there)",
			       s->name);
	if (!(v[0] >= 0 && v[1] > v[0]))
		return fail_at(ps, line,
			       "mass_range must be MIN, MAX with 0 <= MIN < MAX, got %g, %g g",
			       v[0] * 1e3, v[1] * 1e3);
	if (v[1] > 0.1 * d->mass)
		return fail_at(
			ps, line,
			"mass_range up to %g g is more than a tenth of the IMU's mass (%g g): "
			"that is a redesign, not a trim mass",
			v[1] * 1e3, d->mass * 1e3);
	o->mass_min = v[0], o->mass_max = v[1];
	o->mass = 0;
	o->mass_line = 0;
	if (get(s, NULL, F_TMASS, &v, &line)) {
		if (!(v[0] == 0 || (v[0] >= o->mass_min && v[0] <= o->mass_max)))
			return fail_at(ps, line,
				       "installed mass %g g is neither 0 nor in the site's "
				       "mass_range %g to %g g",
				       v[0] * 1e3, o->mass_min * 1e3, o->mass_max * 1e3);
		o->mass = v[0];
		o->mass_line = line;
	}
	return 1;
}

static int finish_imu(struct parse_state *ps, struct imu_desc *d)
{
	const struct sec_vals *s = &ps->imu;
	int line;
	const double *v;

	if (!s->header_line)
		return fail_at(ps, 1, "no [imu] section");
	dl_strlcpy(d->name, s->set[F_NAME] ? s->text[F_NAME] : "", sizeof(d->name));
	if (!need(ps, s, NULL, F_MASS, "mass_kg (or mass_g)", "imu", 0, &d->mass, &line))
		return 0;
	if (get(s, NULL, F_CENTROID, &v, &line))
		memcpy(d->centroid, v, sizeof(d->centroid));
	if (!get(s, NULL, F_INERTIA, &v, &line))
		return fail_at(ps, s->header_line, "[imu]: missing inertia_kg_mm2");
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			d->inertia[i][j] = v[3 * i + j];
			if (fabs(v[3 * i + j] - v[3 * j + i]) >
			    1e-9 * (fabs(v[0]) + fabs(v[4]) + fabs(v[8])))
				return fail_at(ps, line,
					       "inertia tensor is not symmetric "
					       "(element %d,%d = %g but %d,%d = %g)",
					       i + 1, j + 1, v[3 * i + j], j + 1, i + 1,
					       v[3 * j + i]);
		}
	/* Positive definite (Sylvester) and the triangle inequality of a
	 * physical body's principal moments (checked on the diagonal). */
	double *I = &d->inertia[0][0];
	double m2 = I[0] * I[4] - I[1] * I[3];
	double det = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6]) +
		     I[2] * (I[3] * I[7] - I[4] * I[6]);
	if (!(I[0] > 0 && m2 > 0 && det > 0))
		return fail_at(ps, line, "inertia tensor is not positive definite");
	d->includes_gyros = true;
	if (s->set[F_INCLUDES]) {
		const char *t = s->text[F_INCLUDES];
		if (!inifile_bool(t, &d->includes_gyros))
			return fail_at(ps, s->line[F_INCLUDES],
				       "includes_gyros must be yes or no, got '%s'", t);
	}
	d->paper_damping = false;
	if (s->set[F_DAMPING]) {
		const char *t = s->text[F_DAMPING];
		if (!strcmp(t, "paper"))
			d->paper_damping = true;
		else if (strcmp(t, "per-element"))
			return fail_at(ps, s->line[F_DAMPING],
				       "damping must be per-element or paper, got '%s'", t);
	}
	d->paper_loss_factor = 0.2;
	if (s->set[F_PAPER_ETA]) {
		if (!(s->v[F_PAPER_ETA][0] >= 0 && s->v[F_PAPER_ETA][0] < 10))
			return fail_at(ps, s->line[F_PAPER_ETA],
				       "paper_loss_factor must be in [0, 10)");
		d->paper_loss_factor = s->v[F_PAPER_ETA][0];
	}
	return 1;
}

/* Keys the default sections may not hold (they are per element). */
static int check_defaults(struct parse_state *ps)
{
	static const enum imu_field per_elem[] = { F_POS, F_FD, F_KD };
	for (size_t i = 0; i < 3; i++) {
		if (ps->iso_def.set[per_elem[i]])
			return fail_at(
				ps, ps->iso_def.line[per_elem[i]],
				"[isolators] holds defaults; this key belongs in an [isolator N] section");
		if (ps->gyro_def.set[per_elem[i]] || ps->gyro_def.set[F_AXIS])
			return fail_at(
				ps,
				ps->gyro_def.line[ps->gyro_def.set[F_AXIS] ? F_AXIS : per_elem[i]],
				"[gyros] holds defaults; this key belongs in a [gyro N] section");
	}
	return 1;
}

int imu_parse(struct imu_desc *d, const char *text, size_t len, const char *name,
	      struct dl_err *err)
{
	struct parse_state ps;
	int r;

	memset(d, 0, sizeof(*d));
	memset(&ps, 0, sizeof(ps));
	ps.file = name, ps.err = err;
	dl_strlcpy(d->path, name, sizeof(d->path));
	if (memchr(text, 0, len)) {
		ps.rc = dl_fail(err, DL_EINVAL, "%s: not a text file (NUL byte)", name);
		goto out;
	}
	r = inifile_parse(text, len, name, handler, &ps, err);
	if (r && !ps.rc)
		ps.rc = r;
	if (ps.rc || !finish_imu(&ps, d) || !check_defaults(&ps))
		goto out;
	if (!ps.n_iso)
		fail_at(&ps, ps.imu.header_line,
			"no [isolator N] sections: the block needs supports");
	for (int i = 0; i < ps.n_iso && !ps.rc; i++)
		finish_isolator(&ps, &ps.iso[i], &d->iso[i]);
	for (int i = 0; i < ps.n_gyro && !ps.rc; i++)
		finish_gyro(&ps, &ps.gyro[i], &d->gyro[i]);
	for (int i = 0; i < ps.n_acc && !ps.rc; i++)
		finish_accel(&ps, &ps.acc[i], &d->acc[i]);
	d->n_isolators = ps.n_iso;
	d->n_gyros = ps.n_gyro;
	d->n_accels = ps.n_acc;
	/* trim sites last: their bounds are the extent of everything else */
	for (int i = 0; i < ps.n_trim && !ps.rc; i++)
		finish_trim(&ps, &ps.trim[i], d, &d->trim[i]);
	d->n_trims = ps.n_trim;
	d->text = dl_malloc(len + 1);
	memcpy(d->text, text, len);
	d->text[len] = 0;
	{
		struct sha256 h;
		sha256_init(&h);
		sha256_update(&h, text, len);
		sha256_final_hex(&h, d->sha256);
	}
out:
	free(ps.iso);
	free(ps.gyro);
	free(ps.acc);
	free(ps.trim);
	return ps.rc;
}

int imu_load(struct imu_desc *d, const char *path, struct dl_err *err)
{
	char *buf;
	size_t n;
	int rc;

	memset(d, 0, sizeof(*d));
	rc = inifile_slurp(path, &buf, &n, err);
	if (rc)
		return rc;
	rc = imu_parse(d, buf, n, path, err);
	free(buf);
	return rc;
}

void imu_release(struct imu_desc *d)
{
	if (!d)
		return;
	free(d->text);
	d->text = NULL;
}

int imu_find_isolator(const struct imu_desc *d, const char *name)
{
	for (int i = 0; i < d->n_isolators; i++)
		if (!strcmp(d->iso[i].name, name))
			return i;
	return -1;
}

int imu_find_trim(const struct imu_desc *d, const char *name)
{
	for (int i = 0; i < d->n_trims; i++)
		if (!strcmp(d->trim[i].name, name))
			return i;
	return -1;
}

/* The isolator whose position key is on `line`, or -1. */
static int iso_on_line(const struct imu_desc *d, int line)
{
	for (int i = 0; i < d->n_isolators; i++)
		if (d->iso[i].pos_line == line)
			return i;
	return -1;
}

FILE *imu_text_begin(struct outfile *of, const char *path, const char *header, bool force,
		     struct dl_err *err)
{
	FILE *f;

	if (!(f = outfile_open_stream(of, path, force, err)))
		return NULL;
	for (const char *h = header; h && *h;) {
		size_t l = strcspn(h, "\n");
		fprintf(f, "; %.*s\n", (int)l, h);
		h += l + (h[l] == '\n');
	}
	return f;
}

int imu_text_end(FILE *f, struct outfile *of, struct dl_err *err)
{
	return outfile_close_stream(of, f, 0, err);
}

/* ---- values the optimizer changes besides positions ---- */

static const char *const k_key[3] = { "k_axial_N_per_mm", "k_radial_N_per_mm",
				      "k_radial2_N_per_mm" };

static double iso_k(const struct imu_isolator *o, int which)
{
	return which == 0 ? o->k_axial : which == 1 ? o->k_radial : o->k_radial2;
}

static bool differs(double a, double b)
{
	return fabs(a - b) > 1e-12 * fmax(fabs(a), fabs(b));
}

/* Whether isolator k's stiffness `which` is one orig does not have (and
 * so must be written: k_radial2 only if it is set apart from k_radial). */
static bool k_changed(const struct imu_desc *d, const struct imu_desc *orig, int k, int which)
{
	if (!orig || k >= orig->n_isolators || (which == 2 && !d->iso[k].k_radial2_given))
		return false;
	return differs(iso_k(&d->iso[k], which), iso_k(&orig->iso[k], which));
}

static bool trim_changed(const struct imu_desc *d, const struct imu_desc *orig, int t)
{
	return orig && t < orig->n_trims && differs(d->trim[t].mass, orig->trim[t].mass);
}

/*
 * The stiffness and trim-mass lines of line `line` of d->text: a changed
 * value's own line is replaced; a changed value that came from a default
 * (or was not given) gets a new line after its section's position.
 * Returns true when the text line itself was replaced.
 */
static bool write_changed_values(FILE *f, const struct imu_desc *d, const struct imu_desc *orig,
				 int line, bool after_position)
{
	for (int k = 0; k < d->n_isolators; k++)
		for (int w = 0; w < 3; w++) {
			int own = d->iso[k].k_line[w];
			if (!k_changed(d, orig, k, w) ||
			    (after_position ? own || d->iso[k].pos_line != line : own != line))
				continue;
			fprintf(f, "%s = %.4f   ; optimized, was %.4f\n", k_key[w],
				iso_k(&d->iso[k], w) * 1e-3, iso_k(&orig->iso[k], w) * 1e-3);
			if (!after_position)
				return true;
		}
	for (int t = 0; t < d->n_trims; t++) {
		const struct imu_trim *o = &d->trim[t];
		if (!trim_changed(d, orig, t) ||
		    (after_position ? o->mass_line || o->pos_line != line : o->mass_line != line))
			continue;
		fprintf(f, "mass_g = %.3f   ; optimized, was %.3f\n", o->mass * 1e3,
			orig->trim[t].mass * 1e3);
		return !after_position;
	}
	return false;
}

int imu_write(const struct imu_desc *d, const struct imu_desc *orig, const char *path,
	      const char *header, bool force, struct dl_err *err)
{
	struct outfile of;
	FILE *f = imu_text_begin(&of, path, header, force, err);
	int line = 1;
	const char *p = d->text ? d->text : "";

	if (!f)
		return err->code ? err->code : DL_EIO;
	while (*p) {
		const char *e = strchr(p, '\n');
		size_t l = e ? (size_t)(e - p) : strlen(p);
		int k = iso_on_line(d, line);
		if (k >= 0) {
			const struct imu_isolator *o = &d->iso[k];
			fprintf(f, "position_mm = %.4f, %.4f, %.4f", o->pos[0] * 1e3,
				o->pos[1] * 1e3, o->pos[2] * 1e3);
			if (orig && k < orig->n_isolators &&
			    (fabs(o->pos[0] - orig->iso[k].pos[0]) > 1e-9 ||
			     fabs(o->pos[1] - orig->iso[k].pos[1]) > 1e-9 ||
			     fabs(o->pos[2] - orig->iso[k].pos[2]) > 1e-9))
				fprintf(f, "   ; optimized, was %.4f, %.4f, %.4f",
					orig->iso[k].pos[0] * 1e3, orig->iso[k].pos[1] * 1e3,
					orig->iso[k].pos[2] * 1e3);
			fputc('\n', f);
		} else if (!write_changed_values(f, d, orig, line, false)) {
			fprintf(f, "%.*s\n", (int)l, p);
		}
		write_changed_values(f, d, orig, line, true);
		p += l + (e ? 1 : 0);
		line++;
	}
	return imu_text_end(f, &of, err);
}

/* Where imu_write_edits finds the lines it rewrites. */
struct edit_scan {
	const struct imu_edit *e;
	int n;
	int *key_line;     /* per edit: the line of its key, 0 if none */
	int *section_line; /* per edit: its section's header line */
};

static int edit_scan_key(void *user, const char *section, const char *key, const char *value,
			 int line, int section_line)
{
	struct edit_scan *s = user;

	(void)value;
	for (int i = 0; i < s->n; i++) {
		if (strcmp(section, s->e[i].section))
			continue;
		s->section_line[i] = section_line;
		for (int k = 0; k < 3 && s->e[i].keys[k]; k++)
			if (!strcmp(key, s->e[i].keys[k]))
				s->key_line[i] = line;
	}
	return 0;
}

/* The edited line of edit e: "key = value   ; comment". */
static void edit_line(FILE *f, const struct imu_edit *e)
{
	fprintf(f, "%s = %s", e->keys[0], e->value);
	if (e->was[0])
		fprintf(f, "   ; %s", e->was);
	fputc('\n', f);
}

int imu_write_edits(const struct imu_desc *d, const struct imu_edit *e, int n, const char *path,
		    const char *header, bool force, struct dl_err *err)
{
	const char *p = d->text ? d->text : "";
	int *lines = dl_calloc((size_t)(2 * n + 1), sizeof *lines), line = 1, rc;
	struct edit_scan s = { e, n, lines, lines + n };
	struct outfile of;
	FILE *f;

	rc = inifile_parse(p, strlen(p), d->path, edit_scan_key, &s, err);
	for (int i = 0; !rc && i < n; i++)
		if (!s.section_line[i])
			rc = dl_fail(err, DL_EINVAL, "%s: no [%s] section with keys to put %s in",
				     d->path, e[i].section, e[i].keys[0]);
	if (rc || !(f = imu_text_begin(&of, path, header, force, err))) {
		free(lines);
		return rc ? rc : (err->code ? err->code : DL_EIO);
	}
	while (*p) {
		const char *nl = strchr(p, '\n');
		size_t l = nl ? (size_t)(nl - p) : strlen(p);
		int done = 0;
		for (int i = 0; i < n; i++)
			if (s.key_line[i] == line && !done++)
				edit_line(f, &e[i]);
		if (!done)
			fprintf(f, "%.*s\n", (int)l, p);
		/* a key the section does not set yet goes right below its
		 * header, so it overrides the [gyros]/[isolators] default */
		for (int i = 0; i < n; i++)
			if (!s.key_line[i] && s.section_line[i] == line)
				edit_line(f, &e[i]);
		p += l + (nl ? 1 : 0);
		line++;
	}
	free(lines);
	return imu_text_end(f, &of, err);
}

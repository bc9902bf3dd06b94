/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * decouple.c - Eq. 28 objective, Table 4 coupled peaks and the NLopt
 * search over isolator coordinates (model/decouple.h).
 *
 * The optimizer works in millimetres, percent and grams (the variables'
 * natural scales, so BOBYQA's trust region and CRS2's population are well
 * conditioned) and re-assembles only what a variable changes per
 * evaluation (the isolators' stiffness; the block's 6 x 6 of the mass
 * matrix for trim masses): one dsygv for the in-system dither
 * resonances, then one zgesv with one right-hand side per gyro at each
 * of them.
 */
#include "decouple.h"
#include "imuresp.h"
#include "../common/progress.h"

#include <ctype.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* |z| without hypot's overflow care: the model's responses are far from
 * both ends of the double range, and hypot was 6 % of an evaluation. */
static double mag(double complex z)
{
	return sqrt(creal(z) * creal(z) + cimag(z) * cimag(z));
}

int dcp_objective(const struct imodel *m, const struct dcp_weights *w, double *F, double *f_Hz,
		  struct dl_err *err)
{
	int n = imodel_ndof(m), ng = imodel_ngyros(m), rc;
	double f[IMU_MAX_GYROS], sum = 0;
	double complex X[IMODEL_MAX_DOF * IMU_MAX_GYROS];
	double row[IMODEL_MAX_DOF];

	rc = imodel_dither_freqs(m, f, err);
	if (rc)
		return rc;
	for (int k = 0; k < ng; k++) {
		rc = imodel_dither_response(m, 2 * M_PI * f[k], X, err);
		if (rc)
			return rc;
		for (int i = 0; i < ng; i++) {
			const double complex *q = &X[i * n];
			const double *p = imodel_gyro(m, i)->pos;
			double num = 0;
			for (int a = 0; a < 3; a++) {
				double e[3] = { 0, 0, 0 };
				double complex t = 0;
				e[a] = 1;
				imodel_point_translation(m, p, e, row);
				for (int l = 0; l < n; l++)
					t += row[l] * q[l];
				num += w->beta1 * mag(t);
			}
			for (int j = 0; j < ng; j++)
				if (j != i)
					num += w->beta2 * mag(imr_coupled(m, q, j));
			sum += num / mag(imr_direct(m, q, i));
		}
	}
	*F = sum;
	if (f_Hz)
		memcpy(f_Hz, f, sizeof(double) * (size_t)ng);
	return 0;
}

int dcp_channel_gyro(const struct imodel *m, const struct imu_desc *d, int k)
{
	int p, ax, best = 0;
	double big = -1;

	imr_accel_channel(d, k, &p, &ax);
	for (int g = 0; g < imodel_ngyros(m); g++) {
		const double *n = imodel_gyro(m, g)->axis, *e = d->acc[p].axis[ax];
		double c = fabs(n[0] * e[0] + n[1] * e[1] + n[2] * e[2]);
		if (c > big)
			big = c, best = g;
	}
	return best;
}

int dcp_coupled(const struct imodel *m, const struct imu_desc *d, const double complex *torque,
		double complex *acc, double *f_Hz, double *rms, double *worst, struct dl_err *err)
{
	int n = imodel_ndof(m), ng = imodel_ngyros(m), na = imr_n_accel(d), rc;
	double f[IMU_MAX_GYROS], sum = 0, big = 0;
	double complex X[IMU_MAX_GYROS][IMODEL_MAX_DOF * IMU_MAX_GYROS];
	double row[IMODEL_MAX_DOF];

	if (na < 1)
		return dl_fail(err, DL_EINVAL,
			       "%s has no [accel N] points: no coupled responses to predict",
			       d->path);
	rc = imodel_dither_freqs(m, f, err);
	for (int g = 0; g < ng && !rc; g++)
		rc = imodel_dither_response(m, 2 * M_PI * f[g], X[g], err);
	if (rc)
		return rc;
	for (int k = 0; k < na; k++) {
		int g = dcp_channel_gyro(m, d, k);
		double w = 2 * M_PI * f[g];
		double complex a = 0;
		imr_accel_row(m, d, k, row);
		for (int l = 0; l < n; l++)
			a += row[l] * X[g][g * n + l];
		a *= -w * w * torque[g];
		if (acc)
			acc[k] = a;
		sum += creal(a) * creal(a) + cimag(a) * cimag(a);
		big = fmax(big, mag(a));
	}
	if (worst)
		*worst = big;
	if (f_Hz)
		memcpy(f_Hz, f, sizeof(double) * (size_t)ng);
	if (rms)
		*rms = sqrt(sum / na);
	return 0;
}

int dcp_amplitude_torques(const struct imodel *m, double arcsec, double complex *torque,
			  struct dl_err *err)
{
	int n = imodel_ndof(m), ng = imodel_ngyros(m), rc;
	double f[IMU_MAX_GYROS];
	double complex X[IMODEL_MAX_DOF * IMU_MAX_GYROS];

	rc = imodel_dither_freqs(m, f, err);
	for (int g = 0; g < ng && !rc; g++) {
		rc = imodel_dither_response(m, 2 * M_PI * f[g], X, err);
		if (!rc)
			torque[g] = arcsec * (M_PI / 648000) / X[g * n + 6 + g];
	}
	return rc;
}

int dcp_peaks(const struct imodel *m, double peak[IMU_MAX_GYROS][IMU_MAX_GYROS], double *f_Hz,
	      struct dl_err *err)
{
	int n = imodel_ndof(m), ng = imodel_ngyros(m), rc;
	double complex X[IMODEL_MAX_DOF * IMU_MAX_GYROS];

	rc = imodel_dither_freqs(m, f_Hz, err);
	if (rc)
		return rc;
	for (int j = 0; j < ng; j++) {
		rc = imodel_dither_response(m, 2 * M_PI * f_Hz[j], X, err);
		if (rc)
			return rc;
		for (int i = 0; i < ng; i++)
			peak[i][j] = imr_db(i == j ? imr_direct(m, &X[i * n], i)
						   : imr_coupled(m, &X[i * n], j));
	}
	return 0;
}

/* 'x', 'y', 'z' if the gyro's axis is a global axis, else 0. */
static char axis_letter(const struct imodel *m, int g)
{
	const double *a = imodel_gyro(m, g)->axis;

	for (int k = 0; k < 3; k++)
		if (fabs(fabs(a[k]) - 1) < 1e-9)
			return (char)('x' + k);
	return 0;
}

void dcp_peak_name(const struct imodel *m, int i, int j, char *buf, size_t n)
{
	char a = axis_letter(m, i), b = axis_letter(m, j);

	if (a && b)
		snprintf(buf, n, "H_%cr%c", a, b);
	else
		snprintf(buf, n, "H_g%dr%d", i + 1, j + 1);
}

int dcp_peak_columns(const struct imodel *m, int pairs[][2])
{
	int ng = imodel_ngyros(m), n = 0;
	char a[32], b[32];

	for (int i = 0; i < ng; i++)
		for (int j = 0; j < ng; j++)
			if (i != j) {
				int k = n++;
				pairs[k][0] = i, pairs[k][1] = j;
				/* insertion by name */
				dcp_peak_name(m, i, j, a, sizeof(a));
				while (k > 0) {
					dcp_peak_name(m, pairs[k - 1][0], pairs[k - 1][1], b,
						      sizeof(b));
					if (strcmp(b, a) <= 0)
						break;
					int t0 = pairs[k - 1][0], t1 = pairs[k - 1][1];
					pairs[k - 1][0] = pairs[k][0],
						  pairs[k - 1][1] = pairs[k][1];
					pairs[k][0] = t0, pairs[k][1] = t1;
					k--;
				}
			}
	return n;
}

/* ---- design variables ---- */

static int find_iso(const struct imu_desc *d, long k)
{
	char name[24];

	snprintf(name, sizeof(name), "%ld", k);
	return imu_find_isolator(d, name);
}

/* The paper's bounds (mm) of a coordinate of isolator number k, if any. */
static bool paper_bounds(long k, int coord, double *lo, double *hi)
{
	if (coord == 0 && k >= 1 && k <= 4) {
		*lo = 80, *hi = 100;
		return true;
	}
	if (coord == 2 && (k == 1 || k == 2 || k == 5 || k == 6)) {
		*lo = 43, *hi = 63;
		return true;
	}
	if (coord == 2 && (k == 3 || k == 4 || k == 7 || k == 8)) {
		*lo = -51, *hi = -31;
		return true;
	}
	return false;
}

int dcp_paper_vars(const struct imu_desc *d, struct dcp_var *v, struct dl_err *err)
{
	return dcp_parse_free(d, "x1-4,z1-8", v, DCP_MAX_VARS, err);
}

/* The term letters' codes passed as `coord` to each_in_term's callback:
 * 0-2 a coordinate, these two the other kinds. */
enum { C_STIFFNESS = 3, C_TRIM = 4 };

static enum dcp_kind kind_of(int coord)
{
	return coord == C_STIFFNESS ? DCP_STIFFNESS : coord == C_TRIM ? DCP_TRIM : DCP_POSITION;
}

/* What one unit of the optimizer's internal variable is in SI: mm,
 * percent, gram. */
static double unit_of(enum dcp_kind k)
{
	return k == DCP_STIFFNESS ? 1e-2 : 1e-3;
}

/* Its inverse, written out (x * 1e3 and x / 1e-3 differ in the last bit,
 * which would change the search's path). */
static double per_unit(enum dcp_kind k)
{
	return k == DCP_STIFFNESS ? 1e2 : 1e3;
}

/* "mB" (trim site B) or "m" (every site): fn(user, site, C_TRIM, -1). */
static int each_trim(const struct imu_desc *d, const char *term, int (*fn)(void *, int, int, long),
		     void *user, struct dl_err *err)
{
	int k, rc;

	if (!d->n_trims)
		return dl_fail(err, DL_EINVAL,
			       "'%s': %s has no trim sites ([trim NAME] sections) to put a mass at",
			       term, d->path);
	if (!term[1]) {
		for (k = 0; k < d->n_trims; k++)
			if ((rc = fn(user, k, C_TRIM, -1)))
				return dl_fail(err, rc, "'%s': trim site %s given twice", term,
					       d->trim[k].name);
		return 0;
	}
	k = imu_find_trim(d, term + 1);
	if (k < 0)
		return dl_fail(err, DL_EINVAL, "'%s': no trim site named '%s' (%s has %d: %s%s)",
			       term, term + 1, d->path, d->n_trims, d->trim[0].name,
			       d->n_trims > 1 ? ", ..." : "");
	if ((rc = fn(user, k, C_TRIM, -1)))
		return dl_fail(err, rc, "'%s': trim site %s given twice", term, d->trim[k].name);
	return 0;
}

/* Parses "x1-4" / "z7" / "yfront" / "k1-8" / "mB" at s (up to ',' or '='
 * or end).  Calls fn for each (iso or trim site, coord code).  Returns 0
 * / DL_EINVAL. */
static int each_in_term(const struct imu_desc *d, const char *s, size_t len,
			int (*fn)(void *, int, int, long), void *user, struct dl_err *err)
{
	char term[64], *dash, *end;
	int coord;
	long a, b;

	if (len >= 1 && len < sizeof(term) && s[0] == 'm') {
		memcpy(term, s, len);
		term[len] = 0;
		return each_trim(d, term, fn, user, err);
	}
	if (len < 2 || len >= sizeof(term) || !strchr("xyzk", s[0]))
		return dl_fail(err, DL_EINVAL,
			       "'%.*s': a variable is x, y, z (position) or k (stiffness) followed "
			       "by isolator names or a range (x1-4, k1-8), or m with a trim "
			       "site's name (mB; m alone: every site)",
			       (int)len, s);
	memcpy(term, s, len);
	term[len] = 0;
	coord = term[0] == 'k' ? C_STIFFNESS : term[0] - 'x';
	dash = strchr(term + 1, '-');
	a = strtol(term + 1, &end, 10);
	if (dash && end == dash && isdigit((unsigned char)term[1])) {
		b = strtol(dash + 1, &end, 10);
		if (*end || b < a)
			return dl_fail(err, DL_EINVAL, "'%s': bad isolator range", term);
	} else if (*end == 0 && isdigit((unsigned char)term[1])) {
		b = a;
	} else {
		int k = imu_find_isolator(d, term + 1);
		if (k < 0)
			return dl_fail(err, DL_EINVAL, "'%s': no isolator named '%s'", term,
				       term + 1);
		return fn(user, k, coord, -1);
	}
	for (long i = a; i <= b; i++) {
		int k = find_iso(d, i);
		int rc;
		if (k < 0)
			return dl_fail(err, DL_EINVAL, "'%s': no isolator named '%ld'", term, i);
		rc = fn(user, k, coord, i);
		if (rc)
			return dl_fail(err, rc, "'%s': isolator %ld %s %c given twice", term, i,
				       coord == C_STIFFNESS ? "stiffness" : "coordinate", term[0]);
	}
	return 0;
}

struct free_ctx {
	const struct imu_desc *d;
	struct dcp_var *v;
	int n, max;
};

static int add_free(void *user, int k, int coord, long number)
{
	struct free_ctx *c = user;
	double lo, hi;

	for (int i = 0; i < c->n; i++)
		if (c->v[i].iso == k && c->v[i].coord == coord)
			return DL_EINVAL;
	if (c->n >= c->max)
		return DL_EINVAL;
	if (coord == C_STIFFNESS) {
		lo = 0.5, hi = 2; /* a compound half as stiff to twice as stiff */
	} else if (coord == C_TRIM) {
		lo = c->d->trim[k].mass_min, hi = c->d->trim[k].mass_max;
	} else {
		double x = c->d->iso[k].pos[coord] * 1e3;
		if (number < 0 || !paper_bounds(number, coord, &lo, &hi))
			lo = x - 10, hi = x + 10;
		lo *= 1e-3, hi *= 1e-3;
	}
	c->v[c->n++] = (struct dcp_var){ k, coord, lo, hi, kind_of(coord) };
	return 0;
}

int dcp_parse_free(const struct imu_desc *d, const char *spec, struct dcp_var *v, int max,
		   struct dl_err *err)
{
	struct free_ctx c = { d, v, 0, max };
	const char *p = spec;

	while (*p) {
		size_t l = strcspn(p, ",");
		int rc = each_in_term(d, p, l, add_free, &c, err);
		if (rc)
			return rc;
		p += l;
		if (*p == ',')
			p++;
	}
	if (!c.n)
		return dl_fail(err, DL_EINVAL, "no free variables in '%s'", spec);
	return c.n;
}

/* set_bound's answer for bounds a variable cannot have */
enum { BOUND_OUTSIDE = 1 };

struct bound_ctx {
	const struct imu_desc *d;
	struct dcp_var *v;
	int nv;
	double lo, hi;
};

static int set_bound(void *user, int k, int coord, long number)
{
	struct bound_ctx *c = user;

	(void)number;
	if (coord == C_STIFFNESS && !(c->lo > 0))
		return BOUND_OUTSIDE;
	if (coord == C_TRIM &&
	    (c->lo < c->d->trim[k].mass_min - 1e-12 || c->hi > c->d->trim[k].mass_max + 1e-12))
		return BOUND_OUTSIDE;
	for (int i = 0; i < c->nv; i++)
		if (c->v[i].iso == k && c->v[i].coord == coord) {
			c->v[i].lo = c->lo, c->v[i].hi = c->hi;
			return 0;
		}
	return DL_EUSAGE;
}

int dcp_parse_bounds(const struct imu_desc *d, const char *spec, struct dcp_var *v, int nv,
		     struct dl_err *err)
{
	const char *eq = strchr(spec, '=');
	struct bound_ctx c = { d, v, nv, 0, 0 };
	char *end;
	double scale = spec[0] == 'k' ? 1e-2 : 1e-3; /* percent; mm and grams */
	int rc;

	if (!eq)
		return dl_fail(err, DL_EINVAL, "bounds '%s': expected VARS=LO:HI (mm)", spec);
	c.lo = strtod(eq + 1, &end);
	if (end == eq + 1 || *end != ':')
		return dl_fail(err, DL_EINVAL, "bounds '%s': expected VARS=LO:HI (mm)", spec);
	c.hi = strtod(end + 1, &end);
	if (*end || !(c.lo < c.hi))
		return dl_fail(err, DL_EINVAL, "bounds '%s': expected LO < HI in mm", spec);
	c.lo *= scale, c.hi *= scale;
	rc = each_in_term(d, spec, (size_t)(eq - spec), set_bound, &c, err);
	if (rc == DL_EUSAGE)
		return dl_fail(err, DL_EINVAL, "bounds '%s': not a free variable (see --free)",
			       spec);
	if (rc == BOUND_OUTSIDE)
		return dl_fail(err, DL_EINVAL,
			       spec[0] == 'k'
				       ? "bounds '%s': a stiffness factor is a percentage > 0"
				       : "bounds '%s': outside the trim site's mass_range",
			       spec);
	return rc;
}

/* ---- the search ---- */

void dcp_options_defaults(struct dcp_options *o)
{
	memset(o, 0, sizeof(*o));
	o->w.beta1 = 1;
	o->w.beta2 = 1;
	o->global = DCP_CRS2;
	o->max_global = 6000;
	o->max_local = 1500;
	o->seed = 1;
}

struct opt_ctx {
	struct imodel *m;
	const struct imu_desc *d;
	const struct dcp_var *v;
	int nv, evals;
	bool stiffness, trims; /* variables of those kinds are free */
	double pos[IMU_MAX_ISOLATORS][3];
	double k[IMU_MAX_ISOLATORS][3];
	double mt[IMU_MAX_TRIMS];
	const struct dcp_options *o;
	double best;
	int failed;
	struct dl_err *err;
};

double dcp_var_value(const struct imu_desc *d, const struct dcp_var *v)
{
	switch (v->kind) {
	case DCP_STIFFNESS: return 1;
	case DCP_TRIM: return d->trim[v->iso].mass;
	default: return d->iso[v->iso].pos[v->coord];
	}
}

void dcp_var_name(const struct imu_desc *d, const struct dcp_var *v, char *buf, size_t n)
{
	if (v->kind == DCP_TRIM)
		snprintf(buf, n, "m%s", d->trim[v->iso].name);
	else
		snprintf(buf, n, "%c%s", v->kind == DCP_STIFFNESS ? 'k' : 'x' + v->coord,
			 d->iso[v->iso].name);
}

/* The design x (SI) into the context's arrays, from d's values. */
static void design_values(struct opt_ctx *c, const double *x)
{
	for (int j = 0; j < c->d->n_isolators; j++) {
		memcpy(c->pos[j], c->d->iso[j].pos, sizeof(c->pos[j]));
		c->k[j][0] = c->d->iso[j].k_axial;
		c->k[j][1] = c->d->iso[j].k_radial;
		c->k[j][2] = c->d->iso[j].k_radial2;
	}
	for (int t = 0; t < c->d->n_trims; t++)
		c->mt[t] = c->d->trim[t].mass;
	for (int i = 0; i < c->nv; i++) {
		const struct dcp_var *v = &c->v[i];
		if (v->kind == DCP_POSITION)
			c->pos[v->iso][v->coord] = x[i];
		else if (v->kind == DCP_TRIM)
			c->mt[v->iso] = x[i];
		else
			for (int a = 0; a < 3; a++)
				c->k[v->iso][a] *= x[i];
	}
}

/* The model at the context's arrays: only what free variables change
 * is re-assembled (isolator positions always, as before there were other
 * kinds). */
static int set_model(struct opt_ctx *c)
{
	if (c->stiffness)
		imodel_set_isolator_stiffness(c->m, (const double(*)[3])c->k);
	imodel_set_isolators(c->m, (const double(*)[3])c->pos);
	return c->trims ? imodel_set_trims(c->m, c->mt, c->err) : 0;
}

static int objective(struct opt_ctx *c, double *F)
{
	if (c->o->objective == DCP_COUPLED)
		return dcp_coupled(c->m, c->o->d, c->o->torque, NULL, NULL, F, NULL, c->err);
	if (c->o->objective == DCP_COUPLED_MAX)
		return dcp_coupled(c->m, c->o->d, c->o->torque, NULL, NULL, NULL, F, c->err);
	return dcp_objective(c->m, &c->o->w, F, NULL, c->err);
}

static void init_ctx(struct opt_ctx *c, const struct imu_desc *d, const struct dcp_var *v, int nv)
{
	c->d = d, c->v = v, c->nv = nv;
	for (int i = 0; i < nv; i++) {
		c->stiffness |= v[i].kind == DCP_STIFFNESS;
		c->trims |= v[i].kind == DCP_TRIM;
	}
}

int dcp_apply(struct imodel *m, const struct imu_desc *d, const struct dcp_var *v, int nv,
	      const double *x, struct dl_err *err)
{
	struct opt_ctx c = { .m = m, .err = err };

	init_ctx(&c, d, v, nv);
	c.stiffness = c.trims = true; /* from d's values, whatever was set before */
	design_values(&c, x);
	return set_model(&c);
}

void dcp_design_desc(struct imu_desc *od, const struct dcp_var *v, int nv, const double *x)
{
	for (int i = 0; i < nv; i++) {
		struct imu_isolator *o = &od->iso[v[i].iso];
		if (v[i].kind == DCP_POSITION) {
			o->pos[v[i].coord] = x[i];
		} else if (v[i].kind == DCP_TRIM) {
			od->trim[v[i].iso].mass = x[i];
		} else {
			o->k_axial *= x[i];
			o->k_radial *= x[i];
			o->k_radial2 *= x[i];
		}
	}
}

/* Objective at x (mm, %, g); a failed solve is a (reported) huge value. */
static double eval(unsigned n, const double *x, double *grad, void *data)
{
	struct opt_ctx *c = data;
	double F, xs[DCP_MAX_VARS];

	(void)grad;
	for (unsigned i = 0; i < n; i++)
		xs[i] = x[i] * unit_of(c->v[i].kind);
	design_values(c, xs);
	if (set_model(c) || objective(c, &F)) {
		c->failed++;
		F = HUGE_VAL;
	}
	c->evals++;
	if (F < c->best)
		c->best = F;
	if (c->o->progress)
		c->o->progress(c->o->user, c->evals, c->best);
	return F;
}

static nlopt_algorithm global_alg(enum dcp_algorithm a)
{
	switch (a) {
	case DCP_ISRES: return NLOPT_GN_ISRES;
	case DCP_ESCH: return NLOPT_GN_ESCH;
	default: return NLOPT_GN_CRS2_LM;
	}
}

static int run_stage(nlopt_algorithm alg, struct opt_ctx *c, const double *lb, const double *ub,
		     int maxeval, double *x, double *f, int *code)
{
	nlopt_opt opt = nlopt_create(alg, (unsigned)c->nv);

	if (!opt)
		return DL_EIO;
	nlopt_set_lower_bounds(opt, lb);
	nlopt_set_upper_bounds(opt, ub);
	nlopt_set_min_objective(opt, eval, c);
	nlopt_set_maxeval(opt, maxeval);
	if (alg == NLOPT_LN_BOBYQA) {
		nlopt_set_xtol_abs1(opt, 1e-4); /* 0.1 um */
		nlopt_set_ftol_rel(opt, 1e-10);
	}
	*code = nlopt_optimize(opt, x, f);
	nlopt_destroy(opt);
	return 0;
}

const char *dcp_algorithm_name(enum dcp_algorithm a)
{
	return a == DCP_ISRES ? "GN_ISRES" : a == DCP_ESCH ? "GN_ESCH" : "GN_CRS2_LM";
}

int dcp_on_bounds(const struct imu_desc *d, const struct dcp_var *v, int nv, const double *x,
		  char *list, size_t n)
{
	size_t l = 0;
	int on = 0;

	if (n)
		list[0] = 0;
	for (int i = 0; i < nv; i++) {
		double tol = 1e-6 * (v[i].hi - v[i].lo);
		bool lo = x[i] <= v[i].lo + tol, hi = x[i] >= v[i].hi - tol;
		char name[48];
		/* no trim mass at all is a choice, not a bound the optimum may
		 * lie beyond */
		if ((!lo && !hi) || (lo && v[i].kind == DCP_TRIM && v[i].lo == 0))
			continue;
		on++;
		dcp_var_name(d, &v[i], name, sizeof(name));
		if (l < n)
			l += (size_t)snprintf(list + l, n - l, "%s%s = %g %s (%s)",
					      on > 1 ? ", " : "", name, x[i] * per_unit(v[i].kind),
					      v[i].kind == DCP_STIFFNESS ? "%"
					      : v[i].kind == DCP_TRIM    ? "g"
									 : "mm",
					      lo ? "lower bound" : "upper bound");
	}
	return on;
}

const char *dcp_result_name(int code)
{
	static const struct {
		int code;
		const char *text;
	} names[] = {
		{ NLOPT_SUCCESS, "NLOPT_SUCCESS (converged)" },
		{ NLOPT_STOPVAL_REACHED, "NLOPT_STOPVAL_REACHED (reached the stop value)" },
		{ NLOPT_FTOL_REACHED,
		  "NLOPT_FTOL_REACHED (converged: F changed less than its tolerance)" },
		{ NLOPT_XTOL_REACHED,
		  "NLOPT_XTOL_REACHED (converged: the positions moved less than 0.1 um)" },
		{ NLOPT_MAXEVAL_REACHED,
		  "NLOPT_MAXEVAL_REACHED (stopped at its evaluation limit)" },
		{ NLOPT_MAXTIME_REACHED, "NLOPT_MAXTIME_REACHED (stopped at its time limit)" },
		{ NLOPT_FAILURE, "NLOPT_FAILURE" },
		{ NLOPT_INVALID_ARGS, "NLOPT_INVALID_ARGS" },
		{ NLOPT_OUT_OF_MEMORY, "NLOPT_OUT_OF_MEMORY" },
		{ NLOPT_ROUNDOFF_LIMITED,
		  "NLOPT_ROUNDOFF_LIMITED (stopped: roundoff limits progress)" },
		{ NLOPT_FORCED_STOP, "NLOPT_FORCED_STOP" },
	};

	for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); i++)
		if (names[i].code == code)
			return names[i].text;
	return "unknown NLopt result";
}

int dcp_optimize(struct imodel *m, const struct imu_desc *d, const struct dcp_var *v, int nv,
		 const struct dcp_options *o, struct dcp_result *res, struct dl_err *err)
{
	struct opt_ctx c = { .m = m, .o = o, .best = HUGE_VAL, .err = err };
	double lb[DCP_MAX_VARS], ub[DCP_MAX_VARS], x[DCP_MAX_VARS], f;
	double t0 = dl_monotonic();
	int rc, e1;

	memset(res, 0, sizeof(*res));
	if (nv < 2 || nv > DCP_MAX_VARS)
		return dl_fail(err, DL_EINVAL, "need 2 to %d free variables, got %d", DCP_MAX_VARS,
			       nv);
	if (o->objective != DCP_EQ28 && !o->d)
		return dl_fail(err, DL_EUSAGE, "the coupled objective needs the IMU description");
	init_ctx(&c, d, v, nv);
	for (int i = 0; i < nv; i++)
		x[i] = dcp_var_value(d, &v[i]);
	design_values(&c, x);
	if ((rc = set_model(&c)) || (rc = objective(&c, &res->F0)))
		return rc;
	for (int i = 0; i < nv; i++) {
		double u = per_unit(v[i].kind);
		if (!(v[i].lo < v[i].hi))
			return dl_fail(err, DL_EINVAL, "variable %d: empty bounds", i + 1);
		lb[i] = v[i].lo * u, ub[i] = v[i].hi * u;
		x[i] = fmin(ub[i], fmax(lb[i], x[i] * u));
	}
	nlopt_srand((unsigned long)o->seed);
	/* (NLopt reads maxeval 0 as "no limit": a stage of 0 is skipped.) */
	if (o->max_global > 0 &&
	    run_stage(global_alg(o->global), &c, lb, ub, o->max_global, x, &f, &res->nlopt_global))
		return dl_fail(err, DL_EIO, "NLopt could not create the global optimizer");
	e1 = c.evals;
	if (o->max_local > 0 &&
	    run_stage(NLOPT_LN_BOBYQA, &c, lb, ub, o->max_local, x, &f, &res->nlopt_local))
		return dl_fail(err, DL_EIO, "NLopt could not create BOBYQA");
	res->evals_global = e1;
	res->evals_local = c.evals - e1;
	if (res->nlopt_global < 0 && res->nlopt_global != NLOPT_ROUNDOFF_LIMITED)
		return dl_fail(err, DL_EIO, "NLopt global stage failed: %s",
			       dcp_result_name(res->nlopt_global));
	if (res->nlopt_local < 0 && res->nlopt_local != NLOPT_ROUNDOFF_LIMITED)
		return dl_fail(err, DL_EIO, "NLopt BOBYQA failed: %s",
			       dcp_result_name(res->nlopt_local));
	/* Leave the model at the best point and recompute F there. */
	for (int i = 0; i < nv; i++)
		res->x[i] = x[i] * unit_of(v[i].kind);
	design_values(&c, res->x);
	if (!(rc = set_model(&c)))
		rc = objective(&c, &res->F);
	res->seconds = dl_monotonic() - t0;
	return rc;
}

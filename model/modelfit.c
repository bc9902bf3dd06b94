/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * modelfit.c - model updating by variable projection and MINPACK's
 * Levenberg-Marquardt (model/modelfit.h).
 *
 * The residual of one evaluation: for every measurement and gyro, the
 * model (re-assembled in place, imodel_update) gives the FRF column at
 * the measured frequency, the torque is its weighted least-squares
 * solution (tqid_project), and what is left, scaled by the measured
 * shape's norm, goes into the residual vector.  The cost is thus the sum
 * of squared relative residuals: every gyro of every run counts alike,
 * whatever its amplitude.
 */
#include "modelfit.h"
#include "../common/rng.h"

#include <cminpack.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------- parameters */

static const char *const group_names[] = { "products", "com", "cavity", "dither", "isolators" };

/* The parameter's current value in d, in its unit. */
static double param_value(const struct imu_desc *d, enum mfit_kind k, int g)
{
	switch (k) {
	case MFIT_PXY: return -d->inertia[0][1] * 1e6;
	case MFIT_PXZ: return -d->inertia[0][2] * 1e6;
	case MFIT_PYZ: return -d->inertia[1][2] * 1e6;
	case MFIT_CX:
	case MFIT_CY:
	case MFIT_CZ: return d->centroid[k - MFIT_CX] * 1e3;
	case MFIT_J: return d->gyro[g].J * 1e6;
	case MFIT_FD: return sqrt(d->gyro[g].k_dither / d->gyro[g].J) / (2 * M_PI);
	case MFIT_KISO: return 1;
	}
	return 0;
}

static void add_param(const struct imu_desc *d, struct mfit_param *p, int *np, enum mfit_kind k,
		      int g)
{
	static const char *base[] = { "pxy", "pxz", "pyz", "cx", "cy", "cz", "J", "f", "kiso" };
	struct mfit_param *q = &p[*np];
	double imin = fmin(d->inertia[0][0], fmin(d->inertia[1][1], d->inertia[2][2])) * 1e6;

	for (int i = 0; i < *np; i++)
		if (p[i].kind == k && p[i].gyro == g)
			return; /* named twice (e.g. "products,pxy"): once */
	memset(q, 0, sizeof *q);
	q->kind = k;
	q->gyro = g;
	if (k == MFIT_J || k == MFIT_FD)
		snprintf(q->name, sizeof q->name, "%s%d", base[k], g + 1);
	else
		snprintf(q->name, sizeof q->name, "%s", base[k]);
	q->x0 = param_value(d, k, g);
	switch (k) {
	case MFIT_PXY:
	case MFIT_PXZ:
	case MFIT_PYZ:
		q->lo = q->x0 - 0.05 * imin, q->hi = q->x0 + 0.05 * imin, q->unit = "kg mm^2";
		break;
	case MFIT_CX:
	case MFIT_CY:
	case MFIT_CZ: q->lo = q->x0 - 10, q->hi = q->x0 + 10, q->unit = "mm"; break;
	case MFIT_J: q->lo = 0.5 * q->x0, q->hi = 2 * q->x0, q->unit = "kg mm^2"; break;
	case MFIT_FD: q->lo = 0.95 * q->x0, q->hi = 1.05 * q->x0, q->unit = "Hz"; break;
	case MFIT_KISO: q->lo = 0.5, q->hi = 2, q->unit = ""; break;
	}
	(*np)++;
}

/* Adds the members of group or parameter `name`; false if it names none. */
static bool add_named(const struct imu_desc *d, const char *name, struct mfit_param *p, int *np)
{
	static const char *single[] = { "pxy", "pxz", "pyz", "cx", "cy", "cz" };
	bool known = false;
	char *end;
	long g;

	for (int k = 0; k < 6; k++)
		if (!strcmp(name, single[k]) || !strcmp(name, group_names[k < 3 ? 0 : 1])) {
			add_param(d, p, np, (enum mfit_kind)k, 0);
			known = true;
		}
	for (int k = 0; k < d->n_gyros; k++)
		for (int grp = 2; grp <= 3; grp++)
			if (!strcmp(name, group_names[grp])) {
				add_param(d, p, np, grp == 2 ? MFIT_J : MFIT_FD, k);
				known = true;
			}
	if (!strcmp(name, "kiso") || !strcmp(name, group_names[4])) {
		add_param(d, p, np, MFIT_KISO, 0);
		known = true;
	}
	if ((name[0] == 'J' || name[0] == 'f') && name[1] >= '1' && name[1] <= '9') {
		g = strtol(name + 1, &end, 10);
		if (*end || g > d->n_gyros)
			return false;
		add_param(d, p, np, name[0] == 'J' ? MFIT_J : MFIT_FD, (int)g - 1);
		known = true;
	}
	return known;
}

int mfit_parse_free(const struct imu_desc *d, const char *spec, struct mfit_param *p, int max,
		    struct dl_err *err)
{
	char buf[512], *save = NULL;
	int np = 0;

	if (max < MFIT_MAX_PARAMS)
		return dl_fail(err, DL_EINVAL, "room for %d parameters, not %d", MFIT_MAX_PARAMS,
			       max);
	if (strlen(spec) >= sizeof buf)
		return dl_fail(err, DL_EINVAL, "the list is too long");
	dl_strlcpy(buf, spec, sizeof buf);
	for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
		if (!add_named(d, t, p, &np))
			return dl_fail(err, DL_EINVAL,
				       "unknown parameter '%s' (known: the groups products, com, "
				       "cavity, dither, isolators, or pxy pxz pyz cx cy cz J1..J%d "
				       "f1..f%d kiso)",
				       t, d->n_gyros, d->n_gyros);
	}
	if (!np)
		return dl_fail(err, DL_EINVAL, "names no parameter");
	return np;
}

int mfit_parse_bounds(const char *spec, struct mfit_param *p, int np, struct dl_err *err)
{
	const char *eq = strchr(spec, '=');
	char name[32], *end;
	double lo, hi;
	int hits = 0;

	if (!eq || eq == spec || (size_t)(eq - spec) >= sizeof name)
		return dl_fail(err, DL_EINVAL, "'%s': expected NAME=LO:HI", spec);
	snprintf(name, sizeof name, "%.*s", (int)(eq - spec), spec);
	lo = strtod(eq + 1, &end);
	if (end == eq + 1 || *end != ':')
		return dl_fail(err, DL_EINVAL, "'%s': expected NAME=LO:HI", spec);
	hi = strtod(end + 1, &end);
	if (*end || !isfinite(lo) || !isfinite(hi) || !(lo < hi))
		return dl_fail(err, DL_EINVAL, "'%s': need finite LO < HI", spec);
	for (int i = 0; i < np; i++) {
		bool in_group = false;
		for (int k = 0; k < 5; k++)
			if (!strcmp(name, group_names[k]))
				in_group = (k == 0 && p[i].kind <= MFIT_PYZ) ||
					   (k == 1 && p[i].kind >= MFIT_CX &&
					    p[i].kind <= MFIT_CZ) ||
					   (k == 2 && p[i].kind == MFIT_J) ||
					   (k == 3 && p[i].kind == MFIT_FD) ||
					   (k == 4 && p[i].kind == MFIT_KISO);
		if (!in_group && strcmp(name, p[i].name))
			continue;
		p[i].lo = lo, p[i].hi = hi;
		hits++;
	}
	if (!hits)
		return dl_fail(err, DL_EINVAL, "'%s': %s is not a free parameter", spec, name);
	return 0;
}

void mfit_apply(struct imu_desc *d, const struct mfit_param *p, int np, const double *x)
{
	static const int off[3][2] = { { 0, 1 }, { 0, 2 }, { 1, 2 } };

	for (int i = 0; i < np; i++) {
		struct imu_gyro *gy = &d->gyro[p[i].gyro];
		switch (p[i].kind) {
		case MFIT_PXY:
		case MFIT_PXZ:
		case MFIT_PYZ: {
			const int *ij = off[p[i].kind - MFIT_PXY];
			d->inertia[ij[0]][ij[1]] = d->inertia[ij[1]][ij[0]] = -x[i] * 1e-6;
			break;
		}
		case MFIT_CX:
		case MFIT_CY:
		case MFIT_CZ: d->centroid[p[i].kind - MFIT_CX] = x[i] * 1e-3; break;
		case MFIT_J:
			gy->J = x[i] * 1e-6;
			gy->dither_Hz = sqrt(gy->k_dither / gy->J) / (2 * M_PI);
			break;
		case MFIT_FD:
			gy->dither_Hz = x[i];
			gy->k_dither = gy->J * (2 * M_PI * x[i]) * (2 * M_PI * x[i]);
			break;
		case MFIT_KISO:
			/* a scale of the file's stiffnesses: applied to d's, so
			 * the evaluator applies it to a fresh copy each time */
			for (int j = 0; j < d->n_isolators; j++) {
				d->iso[j].k_axial *= x[i];
				d->iso[j].k_radial *= x[i];
				d->iso[j].k_radial2 *= x[i];
			}
			break;
		}
	}
}

void mfit_options_defaults(struct mfit_options *o)
{
	memset(o, 0, sizeof *o);
	o->max_eval = 2000;
	o->starts = 1;
	o->seed = 1;
}

/* ---------------------------------------------------------- evaluation */

struct mfit_eval {
	const struct imu_desc *d0;
	struct imu_desc work; /* d0 with the parameters applied */
	struct imodel *m;
	const struct tqid_meas *meas;
	int nmeas, nres, ngyros;
	/* a cavity inertia or flexure is free: each gyro's in-system
	 * resonance must meet the frequency it was measured dithering at */
	bool freq_terms;
	const struct mfit_param *p;
	int np;
	tqid_rows_t R; /* the accelerometer functionals of the current model */
	/* the box change of variable: x = lo + span (1 + sin u) / 2 */
	double lo[MFIT_MAX_PARAMS], span[MFIT_MAX_PARAMS];
	int evals, iterations;
	bool failed; /* the last evaluation gave no physical model */
};

struct mfit_eval *mfit_eval_create(const struct imu_desc *d, const struct tqid_meas *meas,
				   int nmeas, const struct mfit_param *p, int np, unsigned flags,
				   struct dl_err *err)
{
	struct mfit_eval *e = dl_calloc(1, sizeof *e);

	e->d0 = d;
	e->work = *d;
	e->meas = meas;
	e->nmeas = nmeas;
	e->p = p;
	e->np = np;
	for (int i = 0; i < np; i++) {
		e->lo[i] = p[i].lo, e->span[i] = p[i].hi - p[i].lo;
		e->freq_terms |= p[i].kind == MFIT_J || p[i].kind == MFIT_FD;
	}
	if (!(e->m = imodel_create(d, flags, err))) {
		free(e);
		return NULL;
	}
	for (int k = 0; k < nmeas; k++) {
		if (tqid_check(e->m, d, &meas[k], err)) {
			mfit_eval_destroy(e);
			return NULL;
		}
		for (int g = 0; g < meas[k].ng; g++)
			e->nres += 2 * meas[k].g[g].n + e->freq_terms;
		e->ngyros += meas[k].ng;
	}
	return e;
}

void mfit_eval_destroy(struct mfit_eval *e)
{
	if (!e)
		return;
	imodel_destroy(e->m);
	free(e);
}

/* The residual vector r (e->nres) at parameters x; per-measurement sums
 * of squares into ss (may be NULL).  Returns the total, or -1 when x
 * gives no physical model. */
static double residual(struct mfit_eval *e, const double *x, double *r, double *ss)
{
	struct dl_err err = DL_ERR_INIT;
	double total = 0, f[IMU_MAX_GYROS];
	int o = 0;

	e->evals++;
	e->work = *e->d0;
	mfit_apply(&e->work, e->p, e->np, x);
	if (imodel_update(e->m, &e->work, &err) ||
	    (e->freq_terms && imodel_dither_freqs(e->m, f, &err)))
		return -1;
	tqid_rows(e->m, &e->work, e->R);
	for (int k = 0; k < e->nmeas; k++) {
		double s = 0;
		for (int g = 0; g < e->meas[k].ng; g++) {
			const struct tqid_gyro_meas *mg = &e->meas[k].g[g];
			double complex a[TQID_MAX_CH], T;
			double rel;
			if (tqid_frf(e->m, (const double(*)[IMODEL_MAX_DOF])e->R, mg, a, NULL,
				     &err))
				return -1;
			rel = tqid_project(mg, a, &T, r ? r + o : NULL);
			o += 2 * mg->n;
			s += rel * rel;
			if (e->freq_terms) {
				/* the mismatch in half-power half-widths f / 2Q: one
				 * counts as much as a shape not explained at all */
				double df = (f[g] - mg->f_Hz) * 2 * e->work.gyro[g].Q / mg->f_Hz;
				if (r)
					r[o] = df;
				o++;
				s += df * df;
			}
		}
		if (ss)
			ss[k] = s;
		total += s;
	}
	return total;
}

double mfit_eval_cost(struct mfit_eval *e, const double *x)
{
	return residual(e, x, NULL, NULL);
}

static void to_x(const struct mfit_eval *e, const double *u, double *x)
{
	for (int i = 0; i < e->np; i++)
		x[i] = e->lo[i] + e->span[i] * (1 + sin(u[i])) / 2;
}

static void to_u(const struct mfit_eval *e, const double *x, double *u)
{
	for (int i = 0; i < e->np; i++)
		u[i] = asin(fmax(-1, fmin(1, 2 * (x[i] - e->lo[i]) / e->span[i] - 1)));
}

/* lmdif's callback: u the transformed parameters. */
static int lm_fcn(void *user, int m, int n, const double *u, double *fvec, int iflag)
{
	struct mfit_eval *e = user;
	double x[MFIT_MAX_PARAMS];

	if (iflag == 0) {
		e->iterations++;
		return 0;
	}
	to_x(e, u, x);
	if (residual(e, x, fvec, NULL) < 0) {
		/* no physical body there: a residual far above any real one,
		 * so LM shortens the step */
		for (int i = 0; i < m; i++)
			fvec[i] = 1e3 / sqrt((double)m);
	}
	(void)n;
	return 0;
}

/* Standard errors and correlations from the central-difference Jacobian
 * in x at the solution: cov = s^2 (Jt J)^+ through the SVD of J. */
static void covariance(struct mfit_eval *e, const double *x, double cost, struct mfit_result *res)
{
	int m = e->nres, n = e->np;
	double *J = dl_calloc((size_t)m * n, sizeof *J), *r1 = dl_malloc(sizeof(double) * m);
	double *r2 = dl_malloc(sizeof(double) * m), s[MFIT_MAX_PARAMS],
	       VT[MFIT_MAX_PARAMS * MFIT_MAX_PARAMS];
	double superb[MFIT_MAX_PARAMS], cov[MFIT_MAX_PARAMS][MFIT_MAX_PARAMS], s2;
	bool ok = true;

	for (int j = 0; j < n && ok; j++) {
		double xp[MFIT_MAX_PARAMS], h = 1e-5 * e->span[j];
		memcpy(xp, x, sizeof(double) * n);
		xp[j] = x[j] + h;
		ok = residual(e, xp, r1, NULL) >= 0;
		xp[j] = x[j] - h;
		ok = ok && residual(e, xp, r2, NULL) >= 0;
		for (int i = 0; i < m; i++)
			J[i * n + j] = (r1[i] - r2[i]) / (2 * h);
	}
	res->rank = 0;
	if (ok &&
	    !LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'O', 'A', m, n, J, n, s, NULL, 1, VT, n, superb)) {
		for (int k = 0; k < n; k++)
			res->rank += s[k] > 1e-10 * s[0];
	}
	s2 = res->dof > 0 ? cost / res->dof : NAN;
	for (int a = 0; a < n; a++)
		for (int b = 0; b < n; b++) {
			double v = 0;
			for (int k = 0; k < res->rank; k++)
				v += VT[k * n + a] * VT[k * n + b] / (s[k] * s[k]);
			cov[a][b] = s2 * v;
		}
	for (int a = 0; a < n; a++) {
		res->se[a] = res->rank == n ? sqrt(cov[a][a]) : NAN;
		for (int b = 0; b < n; b++)
			res->corr[a][b] = res->rank == n ? cov[a][b] / sqrt(cov[a][a] * cov[b][b])
							 : NAN;
	}
	free(J);
	free(r1);
	free(r2);
}

/* One LM run from x (in place); returns the final cost. */
static double lm_run(struct mfit_eval *e, double *x, int max_eval, int *info)
{
	int m = e->nres, n = e->np, nfev = 0, ipvt[MFIT_MAX_PARAMS];
	double u[MFIT_MAX_PARAMS], diag[MFIT_MAX_PARAMS], qtf[MFIT_MAX_PARAMS];
	double wa1[MFIT_MAX_PARAMS], wa2[MFIT_MAX_PARAMS], wa3[MFIT_MAX_PARAMS];
	double *fvec = dl_malloc(sizeof(double) * m), *wa4 = dl_malloc(sizeof(double) * m);
	double *fjac = dl_malloc(sizeof(double) * m * n), cost;

	to_u(e, x, u);
	*info = lmdif(lm_fcn, e, m, n, u, fvec, 1e-12, 1e-10, 0, max_eval, 0, diag, 1, 1, 1, &nfev,
		      fjac, m, ipvt, qtf, wa1, wa2, wa3, wa4);
	to_x(e, u, x);
	cost = residual(e, x, NULL, NULL);
	free(fvec);
	free(wa4);
	free(fjac);
	return cost < 0 ? INFINITY : cost;
}

int mfit_fit(const struct imu_desc *d, const struct tqid_meas *meas, int nmeas,
	     const struct mfit_param *p, int np, const struct mfit_options *o,
	     struct mfit_result *res, struct dl_err *err)
{
	struct mfit_eval *e;
	struct rng rng;
	double x0[MFIT_MAX_PARAMS], ss[MFIT_MAX_RUNS], best = INFINITY, cost0;
	int ntorques = 0;

	memset(res, 0, sizeof *res);
	if (nmeas < 1 || nmeas > MFIT_MAX_RUNS)
		return dl_fail(err, DL_EINVAL, "give 1 to %d measurements, not %d", MFIT_MAX_RUNS,
			       nmeas);
	if (!(e = mfit_eval_create(d, meas, nmeas, p, np, o->model_flags, err)))
		return err->code;
	for (int k = 0; k < nmeas; k++)
		ntorques += meas[k].ng;
	res->np = np;
	res->nmeas = nmeas;
	res->dof = e->nres - np - 2 * ntorques;
	for (int i = 0; i < np; i++)
		x0[i] = p[i].x0;
	cost0 = residual(e, x0, NULL, ss);
	if (cost0 < 0) {
		mfit_eval_destroy(e);
		return dl_fail(err, DL_EINVAL,
			       "%s: the model cannot be built from the file's values", d->path);
	}
	res->residual0_dB = 10 * log10(fmax(cost0 / e->ngyros, 1e-30));
	for (int k = 0; k < nmeas; k++)
		res->meas0_dB[k] = 10 * log10(fmax(ss[k] / meas[k].ng, 1e-30));
	rng_seed(&rng, o->seed);
	for (int s = 0; s < (o->starts > 0 ? o->starts : 1); s++) {
		double x[MFIT_MAX_PARAMS], c;
		int info, it0 = e->iterations, ev0 = e->evals;
		/* the first start is the file's values, moved into the bounds
		 * where --bounds excluded them */
		for (int i = 0; i < np; i++)
			x[i] = s == 0 ? fmax(p[i].lo, fmin(p[i].hi, x0[i]))
				      : p[i].lo + (p[i].hi - p[i].lo) * rng_uniform(&rng);
		c = lm_run(e, x, o->max_eval, &info);
		if (c < best) {
			best = c;
			memcpy(res->x, x, sizeof(double) * np);
			res->info = info;
			res->iterations = e->iterations - it0;
			res->evaluations = e->evals - ev0;
			res->best_start = s;
		}
	}
	if (!isfinite(best)) {
		mfit_eval_destroy(e);
		return dl_fail(err, DL_EINVAL, "%s: no start reached a physical model", d->path);
	}
	residual(e, res->x, NULL, ss);
	res->residual_dB = 10 * log10(fmax(best / e->ngyros, 1e-30));
	for (int k = 0; k < nmeas; k++)
		res->meas_dB[k] = 10 * log10(fmax(ss[k] / meas[k].ng, 1e-30));
	for (int i = 0; i < np; i++) {
		double tol = 1e-3 * (p[i].hi - p[i].lo);
		res->on_bound[i] = res->x[i] - p[i].lo < tol || p[i].hi - res->x[i] < tol;
	}
	covariance(e, res->x, best, res);
	mfit_eval_destroy(e);
	return 0;
}

/* ---------------------------------------------------------- the file */

/* "a, b, c" of n values times scale, "%.*g" with `digits`. */
static void vec_text(char *buf, size_t len, const double *v, int n, double scale, int digits)
{
	size_t l = 0;

	buf[0] = 0;
	for (int i = 0; i < n && l < len; i++)
		l += (size_t)snprintf(buf + l, len - l, "%s%.*g", i ? ", " : "", digits,
				      v[i] * scale);
}

static struct imu_edit *new_edit(struct imu_edit *e, int *n, const char *section, const char *k0,
				 const char *k1)
{
	for (int i = 0; i < *n; i++)
		if (!strcmp(e[i].section, section) && !strcmp(e[i].keys[0], k0))
			return &e[i]; /* J and f of one gyro both rewrite its frequency */
	memset(&e[*n], 0, sizeof e[*n]);
	dl_strlcpy(e[*n].section, section, sizeof e[*n].section);
	e[*n].keys[0] = k0;
	e[*n].keys[1] = k1;
	return &e[(*n)++];
}

int mfit_write(const struct imu_desc *d, const struct mfit_param *p, int np, const double *x,
	       const char *path, const char *header, bool force, struct dl_err *err)
{
	struct imu_desc fd = *d;
	struct imu_edit *e = dl_calloc(4 + 2 * IMU_MAX_GYROS + 3 * IMU_MAX_ISOLATORS, sizeof *e);
	char sec[IMU_NAME_LEN + 16], was[280];
	int n = 0, rc;

	mfit_apply(&fd, p, np, x);
	for (int i = 0; i < np; i++) {
		struct imu_edit *t;
		const struct imu_gyro *g0 = &d->gyro[p[i].gyro], *g1 = &fd.gyro[p[i].gyro];
		switch (p[i].kind) {
		case MFIT_PXY:
		case MFIT_PXZ:
		case MFIT_PYZ:
			t = new_edit(e, &n, "imu", "inertia_kg_mm2", "inertia_kg_m2");
			vec_text(t->value, sizeof t->value, &fd.inertia[0][0], 9, 1e6, 8);
			vec_text(was, sizeof was, &d->inertia[0][0], 9, 1e6, 8);
			snprintf(t->was, sizeof t->was, "fitted, was %s", was);
			break;
		case MFIT_CX:
		case MFIT_CY:
		case MFIT_CZ:
			t = new_edit(e, &n, "imu", "centroid_mm", "centroid_m");
			vec_text(t->value, sizeof t->value, fd.centroid, 3, 1e3, 8);
			vec_text(was, sizeof was, d->centroid, 3, 1e3, 8);
			snprintf(t->was, sizeof t->was, "fitted, was %s", was);
			break;
		case MFIT_J:
			snprintf(sec, sizeof sec, "gyro %s", g0->name);
			t = new_edit(e, &n, sec, "inertia_kg_mm2", "inertia_kg_m2");
			snprintf(t->value, sizeof t->value, "%.8g", g1->J * 1e6);
			snprintf(t->was, sizeof t->was, "fitted, was %.8g", g0->J * 1e6);
			/* the flexure is held, so its frequency moves */
			__attribute__((fallthrough));
		case MFIT_FD:
			snprintf(sec, sizeof sec, "gyro %s", g0->name);
			t = new_edit(e, &n, sec, "dither_Hz", "k_dither_Nm_per_rad");
			snprintf(t->value, sizeof t->value, "%.9g", g1->dither_Hz);
			snprintf(t->was, sizeof t->was, "fitted, was %.9g (k %.8g N m/rad)",
				 g0->dither_Hz, g0->k_dither);
			break;
		case MFIT_KISO:
			for (int j = 0; j < d->n_isolators; j++) {
				static const char *k[3][2] = {
					{ "k_axial_N_per_mm", "k_axial_N_per_m" },
					{ "k_radial_N_per_mm", "k_radial_N_per_m" },
					{ "k_radial2_N_per_mm", "k_radial2_N_per_m" },
				};
				double v0[3] = { d->iso[j].k_axial, d->iso[j].k_radial,
						 d->iso[j].k_radial2 };
				double v1[3] = { fd.iso[j].k_axial, fd.iso[j].k_radial,
						 fd.iso[j].k_radial2 };
				snprintf(sec, sizeof sec, "isolator %s", d->iso[j].name);
				for (int a = 0; a < 3; a++) {
					t = new_edit(e, &n, sec, k[a][0], k[a][1]);
					snprintf(t->value, sizeof t->value, "%.8g", v1[a] * 1e-3);
					snprintf(t->was, sizeof t->was, "fitted (x %.6g), was %.8g",
						 x[i], v0[a] * 1e-3);
				}
			}
			break;
		}
	}
	rc = imu_write_edits(d, e, n, path, header, force, err);
	free(e);
	return rc;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * designchange.c - per-component effect of a design change
 * (model/designchange.h): the model of the starting design, moved to the
 * whole design and to each variable's value alone.
 */
#include "designchange.h"
#include "imuresp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double dch_change_db(const struct dch_eval *e, int c)
{
	double a = cabs(e->a0[c]), b = cabs(e->a1[c]);

	if (a == 0 || b == 0)
		return a == b ? 0 : a == 0 ? 400 : -400;
	return 20 * log10(b / a);
}

/* The components of one single change sorted into its top list. */
static void rank_top(struct dch_single *s, const double complex *a0, const double complex *a,
		     int nc)
{
	s->n_top = 0;
	for (int c = 0; c < nc; c++) {
		double db = cabs(a0[c]) > 0 && cabs(a[c]) > 0 ? 20 * log10(cabs(a[c]) / cabs(a0[c]))
							      : 0;
		int k = s->n_top < DCH_TOP ? s->n_top++ : DCH_TOP;
		if (k == DCH_TOP && db >= s->top_db[DCH_TOP - 1])
			continue;
		if (k == DCH_TOP)
			k = DCH_TOP - 1;
		while (k > 0 && s->top_db[k - 1] > db) {
			s->top[k] = s->top[k - 1], s->top_db[k] = s->top_db[k - 1];
			k--;
		}
		s->top[k] = c, s->top_db[k] = db;
	}
}

static int cmp_single(const void *a, const void *b)
{
	const struct dch_single *x = a, *y = b;

	return (x->rms_db > y->rms_db) - (x->rms_db < y->rms_db);
}

int dch_evaluate(const struct imu_desc *d, unsigned flags, const struct dcp_var *v, int nv,
		 const double *x, const double complex *torque, struct dch_eval *out,
		 struct dl_err *err)
{
	struct imodel *m = imodel_create(d, flags, err);
	double x0[DCP_MAX_VARS], xs[DCP_MAX_VARS];
	double complex *a = NULL;
	int rc, nc;

	if (!m)
		return err->code;
	memset(out, 0, sizeof(*out));
	out->ng = imodel_ngyros(m);
	out->na = imr_n_accel(d);
	nc = out->na;
	for (int k = 0; k < nc; k++)
		out->gyro[k] = dcp_channel_gyro(m, d, k);
	for (int i = 0; i < nv; i++)
		x0[i] = dcp_var_value(d, &v[i]);
	rc = dcp_coupled(m, d, torque, out->a0, out->f0_Hz, &out->rms0, &out->worst0, err);
	if (!rc && !(rc = dcp_apply(m, d, v, nv, x, err)))
		rc = dcp_coupled(m, d, torque, out->a1, out->f1_Hz, &out->rms1, &out->worst1, err);
	a = dl_malloc(sizeof(*a) * (size_t)(nc > 0 ? nc : 1));
	for (int i = 0; i < nv && !rc; i++) {
		struct dch_single *s = &out->single[out->n_single];
		double rms;
		if (fabs(x[i] - x0[i]) <= 1e-9 * fmax(1, fabs(x0[i])))
			continue; /* not part of the change */
		memcpy(xs, x0, sizeof(double) * (size_t)nv);
		xs[i] = x[i];
		if ((rc = dcp_apply(m, d, v, nv, xs, err)) ||
		    (rc = dcp_coupled(m, d, torque, a, NULL, &rms, NULL, err)))
			break;
		s->var = i, s->from = x0[i], s->to = x[i];
		s->rms_db = 20 * log10(rms / out->rms0);
		rank_top(s, out->a0, a, nc);
		out->n_single++;
	}
	qsort(out->single, (size_t)out->n_single, sizeof(out->single[0]), cmp_single);
	free(a);
	imodel_destroy(m);
	return rc;
}

static bool same(double a, double b)
{
	return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b)) + 1e-12;
}

/* The same block and gyros: what a design change does not touch. */
static bool same_body(const struct imu_desc *d0, const struct imu_desc *d1)
{
	bool ok = same(d0->mass, d1->mass);

	for (int a = 0; a < 3; a++) {
		ok = ok && same(d0->centroid[a], d1->centroid[a]);
		for (int b = 0; b < 3; b++)
			ok = ok && same(d0->inertia[a][b], d1->inertia[a][b]);
	}
	for (int g = 0; g < d0->n_gyros; g++)
		for (int a = 0; a < 3; a++)
			ok = ok && same(d0->gyro[g].pos[a], d1->gyro[g].pos[a]) &&
			     same(d0->gyro[g].axis[a], d1->gyro[g].axis[a]) &&
			     same(d0->gyro[g].J, d1->gyro[g].J) &&
			     same(d0->gyro[g].k_dither, d1->gyro[g].k_dither);
	return ok;
}

int dch_vars_between(const struct imu_desc *d0, const struct imu_desc *d1, struct dcp_var *v,
		     double *x, struct dl_err *err)
{
	int n = 0;

	if (d0->n_isolators != d1->n_isolators || d0->n_trims != d1->n_trims ||
	    d0->n_gyros != d1->n_gyros || imr_n_accel(d0) != imr_n_accel(d1))
		return dl_fail(err, DL_EINVAL,
			       "%s and %s are not versions of one IMU build (different isolators, "
			       "gyros, accelerometer points or trim sites)",
			       d0->path, d1->path);
	if (!same_body(d0, d1))
		return dl_fail(err, DL_EINVAL,
			       "%s and %s: the [imu] mass properties or the gyros differ: not a "
			       "design change of isolators and trim masses (as `model optimize` "
			       "writes)",
			       d0->path, d1->path);
	for (int j = 0; j < d0->n_isolators; j++) {
		const struct imu_isolator *a = &d0->iso[j], *b = &d1->iso[j];
		double f = b->k_axial / a->k_axial;
		if (strcmp(a->name, b->name))
			return dl_fail(err, DL_EINVAL,
				       "%s and %s: isolator %d is '%s' in one, '%s' "
				       "in the other",
				       d0->path, d1->path, j + 1, a->name, b->name);
		for (int c = 0; c < 3; c++)
			if (!same(a->pos[c], b->pos[c])) {
				v[n] = (struct dcp_var){ j, c, -HUGE_VAL, HUGE_VAL, DCP_POSITION };
				x[n++] = b->pos[c];
			}
		if (!same(f, 1)) {
			/* the file holds stiffnesses to 4 decimals of N/mm */
			if (fabs(b->k_radial / a->k_radial - f) > 1e-5 * f ||
			    fabs(b->k_radial2 / a->k_radial2 - f) > 1e-5 * f)
				return dl_fail(err, DL_EINVAL,
					       "%s: isolator %s's stiffnesses change by different "
					       "factors (a design change scales them together)",
					       d1->path, b->name);
			v[n] = (struct dcp_var){ j, 3, 0, HUGE_VAL, DCP_STIFFNESS };
			x[n++] = f;
		}
	}
	for (int t = 0; t < d0->n_trims; t++) {
		if (strcmp(d0->trim[t].name, d1->trim[t].name) ||
		    !same(d0->trim[t].pos[0], d1->trim[t].pos[0]) ||
		    !same(d0->trim[t].pos[1], d1->trim[t].pos[1]) ||
		    !same(d0->trim[t].pos[2], d1->trim[t].pos[2]))
			return dl_fail(err, DL_EINVAL,
				       "%s and %s: trim site %d differs in name or "
				       "position",
				       d0->path, d1->path, t + 1);
		if (!same(d0->trim[t].mass, d1->trim[t].mass)) {
			v[n] = (struct dcp_var){ t, 4, d1->trim[t].mass_min, d1->trim[t].mass_max,
						 DCP_TRIM };
			x[n++] = d1->trim[t].mass;
		}
	}
	return n;
}

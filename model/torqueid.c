/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * torqueid.c - dither-torque identification by weighted linear least
 * squares (model/torqueid.h).  One complex solve of the model per gyro at
 * the frequency the measurement found, the functionals of the measured
 * channels, and the closed-form one-column least squares.
 */
#include "torqueid.h"
#include "imuresp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define ARCSEC (M_PI / (180.0 * 3600.0))

void tqid_rows(const struct imodel *m, const struct imu_desc *d, tqid_rows_t R)
{
	for (int k = 0; k < imr_n_accel(d) && k < TQID_MAX_CH; k++)
		imr_accel_row(m, d, k, R[k]);
}

int tqid_frf(const struct imodel *m, const tqid_rows_t R, const struct tqid_gyro_meas *mg,
	     double complex *a, double complex *phi, struct dl_err *err)
{
	int n = imodel_ndof(m);
	double omega = 2 * M_PI * mg->f_Hz;
	double complex x[IMODEL_MAX_DOF] = { 0 };
	int rc;

	/* a unit torque pair on gyro g's flexure enters only its dither row */
	x[6 + mg->gyro] = 1;
	if ((rc = imodel_solve(m, omega, 1, x, x, err)))
		return rc;
	for (int k = 0; k < mg->n; k++) {
		const double *row = R[mg->chan[k]];
		double complex s = 0;
		for (int i = 0; i < n; i++)
			s += row[i] * x[i];
		a[k] = -omega * omega * s;
	}
	if (phi)
		*phi = x[6 + mg->gyro];
	return 0;
}

double tqid_project(const struct tqid_gyro_meas *mg, const double complex *a,
		    double complex *torque, double *r)
{
	double complex num = 0;
	double den = 0, yy = 0, rr = 0, scale;

	for (int k = 0; k < mg->n; k++) {
		num += mg->w[k] * conj(a[k]) * mg->y[k];
		den += mg->w[k] * (creal(a[k]) * creal(a[k]) + cimag(a[k]) * cimag(a[k]));
		yy += mg->w[k] *
		      (creal(mg->y[k]) * creal(mg->y[k]) + cimag(mg->y[k]) * cimag(mg->y[k]));
	}
	*torque = den > 0 ? num / den : 0;
	scale = yy > 0 ? 1 / sqrt(yy) : 0;
	for (int k = 0; k < mg->n; k++) {
		double complex e = sqrt(mg->w[k]) * (mg->y[k] - a[k] * *torque) * scale;
		if (r) {
			r[2 * k] = creal(e);
			r[2 * k + 1] = cimag(e);
		}
		rr += creal(e) * creal(e) + cimag(e) * cimag(e);
	}
	return sqrt(rr);
}

int tqid_check(const struct imodel *m, const struct imu_desc *d, const struct tqid_meas *meas,
	       struct dl_err *err)
{
	double f[IMU_MAX_GYROS];
	int rc;

	if (meas->ng != d->n_gyros)
		return dl_fail(err, DL_EINVAL, "%s: measures %d gyros, %s describes %d",
			       meas->source, meas->ng, d->path, d->n_gyros);
	if ((rc = imodel_dither_freqs(m, f, err)))
		return rc;
	for (int g = 0; g < meas->ng; g++) {
		const struct tqid_gyro_meas *mg = &meas->g[g];
		int weighted = 0;
		double wsum = 0;

		if (mg->gyro != g)
			return dl_fail(err, DL_EINVAL, "%s: measurement %d is not of IMU gyro %s",
				       meas->source, g + 1, d->gyro[g].name);
		if (!(mg->f_Hz > 0) || fabs(mg->f_Hz - f[g]) > TQID_FREQ_TOL * f[g])
			return dl_fail(err, DL_EINVAL,
				       "%s: gyro %s dithers at %.3f Hz, but %s puts its in-system "
				       "dither resonance at %.3f Hz (more than %.0f%% apart: not "
				       "this IMU, or the wrong gyro)",
				       meas->source, d->gyro[g].name, mg->f_Hz, d->path, f[g],
				       100 * TQID_FREQ_TOL);
		for (int k = 0; k < mg->n; k++) {
			if (!(mg->w[k] >= 0 && mg->w[k] <= 1) || !isfinite(creal(mg->y[k])) ||
			    !isfinite(cimag(mg->y[k])))
				return dl_fail(err, DL_EINVAL,
					       "%s: gyro %s: channel %d has a non-finite response "
					       "or a coherence outside [0, 1]",
					       meas->source, d->gyro[g].name, k + 1);
			wsum += mg->w[k];
			weighted += mg->w[k] > 0;
		}
		if (wsum == 0)
			return dl_fail(err, DL_EINVAL,
				       "%s: gyro %s at %.3f Hz: the coherence of every channel is "
				       "0: nothing measured there to identify a torque from",
				       meas->source, d->gyro[g].name, mg->f_Hz);
		if (weighted < 2)
			return dl_fail(err, DL_EINVAL,
				       "%s: gyro %s: only %d channel with non-zero coherence "
				       "matches the IMU file's accelerometers (need 2 or more)",
				       meas->source, d->gyro[g].name, weighted);
	}
	return 0;
}

/* The torque's relative standard error: the residual variance per
 * complex sample over the information sum w |a|^2. */
static double torque_rse(const struct tqid_gyro_meas *mg, const double complex *a, double complex T)
{
	double ss = 0, info = 0, nw = 0;

	for (int k = 0; k < mg->n; k++) {
		double complex e = mg->y[k] - a[k] * T;
		ss += mg->w[k] * (creal(e) * creal(e) + cimag(e) * cimag(e));
		info += mg->w[k] * (creal(a[k]) * creal(a[k]) + cimag(a[k]) * cimag(a[k]));
		nw += mg->w[k] > 0;
	}
	if (nw < 2 || info == 0 || cabs(T) == 0)
		return INFINITY;
	return sqrt(ss / (nw - 1) / info) / cabs(T);
}

int tqid_identify(const struct imodel *m, const struct imu_desc *d, const struct tqid_meas *meas,
		  struct tqid_result *res, struct dl_err *err)
{
	int rc = tqid_check(m, d, meas, err);
	static _Thread_local tqid_rows_t R;

	memset(res, 0, sizeof *res);
	if (rc)
		return rc;
	tqid_rows(m, d, R);
	res->ng = meas->ng;
	for (int g = 0; g < meas->ng; g++) {
		const struct tqid_gyro_meas *mg = &meas->g[g];
		struct tqid_gyro_result *o = &res->g[g];
		double complex a[TQID_MAX_CH], phi;

		if ((rc = tqid_frf(m, (const double(*)[IMODEL_MAX_DOF])R, mg, a, &phi, err)))
			return rc;
		o->f_Hz = mg->f_Hz;
		o->rel = tqid_project(mg, a, &o->torque, NULL);
		if (cabs(o->torque) == 0)
			return dl_fail(err, DL_EINVAL,
				       "%s: gyro %s: the model predicts no response at the "
				       "weighted channels, so no torque can be identified",
				       meas->source, d->gyro[g].name);
		o->rel_dB = 20 * log10(fmax(o->rel, 1e-20));
		o->dither_arcsec = cabs(o->torque * phi) / ARCSEC;
		o->torque_rse = torque_rse(mg, a, o->torque);
		o->poor = o->rel_dB > TQID_POOR_DB;
		o->ill = !(o->torque_rse <= TQID_ILL_RSE);
		for (int k = 0; k < mg->n; k++) {
			double ym = cabs(mg->y[k]);
			o->p[k] = a[k] * o->torque;
			o->error_dB[k] =
				ym > 0 ? 20 * log10(fmax(cabs(mg->y[k] - o->p[k]) / ym, 1e-20))
				       : NAN;
		}
	}
	return 0;
}

/* The global axis ('x'..'z') a unit vector lies on, or 0. */
static char unit_axis(const double *a)
{
	for (int k = 0; k < 3; k++)
		if (fabs(fabs(a[k]) - 1) < 1e-9)
			return (char)('x' + k);
	return 0;
}

/* The ODS gyro measuring IMU gyro g: the one on its axis (the channel
 * table's gyros are named by position, the IMU file's freely), or for a
 * skewed IMU gyro the one named "g<NAME>" or NAME. */
static int ods_gyro_of(const struct imu_gyro *gy, const struct ods_set *s)
{
	char ax = unit_axis(gy->axis), gname[IMU_NAME_LEN + 2];

	snprintf(gname, sizeof gname, "g%s", gy->name);
	for (int k = 0; k < s->ngyro; k++)
		if (ax ? s->gyro[k].axis == ax
		       : (!strcmp(s->gyro[k].name, gname) || !strcmp(s->gyro[k].name, gy->name)))
			return k;
	return -1;
}

int tqid_from_ods(const struct imu_desc *d, const struct ods_set *s, const char *path,
		  struct tqid_meas *out, struct dl_err *err)
{
	int na = imr_n_accel(d);

	memset(out, 0, sizeof *out);
	dl_strlcpy(out->source, path, sizeof out->source);
	out->ng = d->n_gyros;
	for (int g = 0; g < d->n_gyros; g++) {
		const struct imu_gyro *gy = &d->gyro[g];
		struct tqid_gyro_meas *mg = &out->g[g];
		int k = ods_gyro_of(gy, s);
		char ax = unit_axis(gy->axis);

		if (k < 0)
			return ax ? dl_fail(err, DL_EINVAL,
					    "%s: no gyro on the %c axis, where %s has gyro %s "
					    "(a run of another IMU?)",
					    path, ax, d->path, gy->name)
				  : dl_fail(err, DL_EINVAL,
					    "%s: no gyro g%s for the skewed gyro %s of %s", path,
					    gy->name, gy->name, d->path);
		mg->gyro = g;
		dl_strlcpy(mg->name, s->gyro[k].name, sizeof mg->name);
		mg->f_Hz = s->gyro[k].f_Hz;
		for (int c = 0; c < na; c++) {
			char name[48];
			int l;
			imr_accel_name(d, c, name, sizeof name);
			if ((l = ods_find_line(&s->gyro[k], name)) < 0)
				continue;
			mg->chan[mg->n] = c;
			mg->y[mg->n] = s->gyro[k].line[l].resp;
			mg->w[mg->n] = s->gyro[k].line[l].coherence;
			mg->n++;
		}
		if (mg->n < 2)
			return dl_fail(err, DL_EINVAL,
				       "%s: gyro %s: %d of the measured channels are accelerometer "
				       "channels of %s (need 2 or more; channel names as 1x, 3z)",
				       path, s->gyro[k].name, mg->n, d->path);
	}
	return 0;
}

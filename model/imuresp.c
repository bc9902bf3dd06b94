/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imuresp.c - Table 2 and accelerometer responses of the IMU model
 * (model/imuresp.h): one complex solve per frequency for all dither
 * excitations at once, then the output functionals.
 */
#include "imuresp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int imr_n_accel(const struct imu_desc *d)
{
	int n = 0;

	for (int i = 0; i < d->n_accels; i++)
		n += d->acc[i].n_axes;
	return n;
}

/* Point and axis of channel k. */
static void channel(const struct imu_desc *d, int k, int *pt, int *ax)
{
	for (int i = 0; i < d->n_accels; i++) {
		if (k < d->acc[i].n_axes) {
			*pt = i, *ax = k;
			return;
		}
		k -= d->acc[i].n_axes;
	}
	*pt = *ax = 0;
}

void imr_accel_channel(const struct imu_desc *d, int k, int *point, int *axis)
{
	channel(d, k, point, axis);
}

void imr_accel_name(const struct imu_desc *d, int k, char *buf, size_t n)
{
	int p, a;

	channel(d, k, &p, &a);
	snprintf(buf, n, "%s%s", d->acc[p].name, d->acc[p].axis_name[a]);
}

void imr_accel_row(const struct imodel *m, const struct imu_desc *d, int k, double *row)
{
	int p, a;

	channel(d, k, &p, &a);
	imodel_point_translation(m, d->acc[p].pos, d->acc[p].axis[a], row);
}

static double complex dot(const double *r, const double complex *q, int n)
{
	double complex s = 0;

	for (int i = 0; i < n; i++)
		s += r[i] * q[i];
	return s;
}

int imr_respond(const struct imodel *m, const struct imu_desc *d, double omega,
		double complex t2[][IMR_TABLE2], double complex *acc, double complex *q,
		struct dl_err *err)
{
	int n = imodel_ndof(m), ng = imodel_ngyros(m), na = imr_n_accel(d);
	double complex X[IMODEL_MAX_DOF * IMU_MAX_GYROS];
	double row[IMODEL_MAX_DOF];
	int rc = imodel_dither_response(m, omega, X, err);

	if (rc)
		return rc;
	for (int g = 0; g < ng; g++) {
		const double complex *x = &X[g * n];
		const struct imu_gyro *gy = imodel_gyro(m, g);
		for (int a = 0; a < 3; a++) {
			double e[3] = { 0, 0, 0 };
			e[a] = 1;
			imodel_point_translation(m, gy->pos, e, row);
			t2[g][a] = dot(row, x, n);
			imodel_cavity_rotation(m, g, e, row);
			t2[g][3 + a] = dot(row, x, n);
		}
		for (int k = 0; acc && k < na; k++) {
			imr_accel_row(m, d, k, row);
			acc[g * na + k] = -omega * omega * dot(row, x, n);
		}
	}
	if (q)
		memcpy(q, X, sizeof(double complex) * (size_t)(n * ng));
	return 0;
}

double complex imr_coupled(const struct imodel *m, const double complex *q, int j)
{
	const double *a = imodel_gyro(m, j)->axis;

	return a[0] * q[3] + a[1] * q[4] + a[2] * q[5];
}

double complex imr_direct(const struct imodel *m, const double complex *q, int g)
{
	return imr_coupled(m, q, g) + q[6 + g];
}

double imr_db(double complex z)
{
	double a = cabs(z);

	return a > 0 ? 20 * log10(a) : -400;
}

double complex *imr_sweep(const struct imodel *m, const struct imu_desc *d, double fmin_Hz,
			  double step_Hz, int n, void (*progress)(void *, int), void *user,
			  struct dl_err *err)
{
	int ng = imodel_ngyros(m), na = imr_n_accel(d), nr = IMR_TABLE2 + na;
	double complex *out = dl_malloc(sizeof(double complex) * (size_t)n * (size_t)(ng * nr) + 1);
	double complex t2[IMU_MAX_GYROS][IMR_TABLE2];
	double complex *acc = dl_malloc(sizeof(double complex) * (size_t)(ng * na + 1));

	for (int l = 0; l < n; l++) {
		if (imr_respond(m, d, 2 * M_PI * (fmin_Hz + l * step_Hz), t2, acc, NULL, err)) {
			free(out);
			free(acc);
			return NULL;
		}
		for (int g = 0; g < ng; g++) {
			double complex *o = &out[((size_t)l * ng + g) * nr];
			for (int k = 0; k < IMR_TABLE2; k++)
				o[k] = t2[g][k];
			for (int k = 0; k < na; k++)
				o[IMR_TABLE2 + k] = acc[g * na + k];
		}
		if (progress)
			progress(user, l + 1);
	}
	free(acc);
	return out;
}

void imr_response_name(const struct imu_desc *d, int r, char *buf, size_t n)
{
	static const char *t2[IMR_TABLE2] = { "tx", "ty", "tz", "rx", "ry", "rz" };
	char an[48];

	if (r < IMR_TABLE2) {
		snprintf(buf, n, "%s", t2[r]);
		return;
	}
	imr_accel_name(d, r - IMR_TABLE2, an, sizeof(an));
	snprintf(buf, n, "acc%s", an);
}

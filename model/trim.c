/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * trim.c - mass properties of the block with trim masses (model/trim.h).
 *
 * Two forms of the same physics: trim_mass_properties moves the centroid
 * to the combined one and shifts every inertia there (what the IMU file
 * and the decoupling conditions of Eq. 25 talk about), trim_add_point_mass
 * keeps the reference point and adds the point mass's rigid-body 6 x 6
 * (what the optimizer does thousands of times).  tests/model/trim_test.c
 * checks both against a closed form and against each other.
 */
#include "trim.h"

#include <string.h>

/* m (|r|^2 E - r r^T): a point mass's inertia tensor about r's origin. */
static void point_inertia(double m, const double r[3], double I[3][3])
{
	double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			I[i][j] += m * ((i == j ? r2 : 0) - r[i] * r[j]);
}

void trim_mass_properties(const struct imu_desc *d, const double *mt, struct trim_mass *out)
{
	double total = d->mass, g[3], r[3];

	for (int a = 0; a < 3; a++)
		g[a] = d->mass * d->centroid[a];
	for (int k = 0; k < d->n_trims; k++) {
		double m = mt ? mt[k] : d->trim[k].mass;
		total += m;
		for (int a = 0; a < 3; a++)
			g[a] += m * d->trim[k].pos[a];
	}
	for (int a = 0; a < 3; a++)
		out->centroid[a] = g[a] / total;
	out->mass = total;
	/* [imu]'s tensor about its own centroid, carried to the new one
	 * (parallel axes), plus each point mass about the new centroid */
	memcpy(out->inertia, d->inertia, sizeof(out->inertia));
	for (int a = 0; a < 3; a++)
		r[a] = d->centroid[a] - out->centroid[a];
	point_inertia(d->mass, r, out->inertia);
	for (int k = 0; k < d->n_trims; k++) {
		double m = mt ? mt[k] : d->trim[k].mass;
		for (int a = 0; a < 3; a++)
			r[a] = d->trim[k].pos[a] - out->centroid[a];
		point_inertia(m, r, out->inertia);
	}
}

void trim_add_point_mass(double M6[6][6], const double c[3], const double p[3], double m)
{
	double r[3], S[3][3];

	for (int a = 0; a < 3; a++)
		r[a] = p[a] - c[a];
	/* u(p) = x + theta x r = x - S(r) theta with S(r) v = r x v: the
	 * kinetic energy m |u|^2 / 2 gives m [E, -S; S^T, S^T S] */
	S[0][0] = 0, S[0][1] = -r[2], S[0][2] = r[1];
	S[1][0] = r[2], S[1][1] = 0, S[1][2] = -r[0];
	S[2][0] = -r[1], S[2][1] = r[0], S[2][2] = 0;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double sts = 0;
			for (int k = 0; k < 3; k++)
				sts += S[k][i] * S[k][j];
			M6[i][j] += i == j ? m : 0;
			M6[i][3 + j] -= m * S[i][j];
			M6[3 + i][j] -= m * S[j][i];
			M6[3 + i][3 + j] += m * sts;
		}
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * trim.h - the block's mass properties with trim masses installed: the
 * [imu] section's mass, centroid and inertia tensor plus point masses at
 * the file's trim sites (formats/imu.h), combined by the parallel-axis
 * theorem into one rigid body (total mass, shifted centroid, the full
 * tensor about it, products of inertia included).  The model
 * (model/imumodel.h) is built on these, so an installed balancing weight
 * is part of every prediction.
 */
#ifndef DL_TRIM_H
#define DL_TRIM_H

#include "../formats/imu.h"

struct trim_mass {
	double mass;          /* kg: [imu] mass plus every trim mass */
	double centroid[3];   /* m: of that total */
	double inertia[3][3]; /* kg m^2 tensor about that centroid; element
	                         (i, j) = integral (r^2 delta_ij - x_i x_j) dm */
};

/*
 * The mass properties of d's block with mt[k] (kg) at trim site k, or,
 * with mt NULL, the masses installed in the file.  Cannot fail (masses
 * are >= 0 and [imu]'s mass > 0, as formats/imu.c checks).
 */
void trim_mass_properties(const struct imu_desc *d, const double *mt, struct trim_mass *out);

/* Adds to the 6 x 6 rigid-body mass matrix M6 (translations, then
 * rotations, at reference point c) a point mass m at p: the same body
 * change as above without moving the reference point.  Cannot fail. */
void trim_add_point_mass(double M6[6][6], const double c[3], const double p[3], double m);

#endif

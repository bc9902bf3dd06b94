/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * ksum.h - compensated (Neumaier) summation in double precision.
 *
 * The gyro statistics sum millions of terms and integrate rates into
 * angles; long double would keep the digits but is many times slower on
 * the x86 virtual machines the lab uses, so sums that matter carry their
 * rounding error in a second double instead.
 */
#ifndef DL_KSUM_H
#define DL_KSUM_H

#include <math.h>
#include <stddef.h>

struct ksum {
	double s, c; /* sum and running compensation */
};

static inline void ksum_add(struct ksum *k, double v)
{
	double t = k->s + v;

	if (fabs(k->s) >= fabs(v))
		k->c += (k->s - t) + v;
	else
		k->c += (v - t) + k->s;
	k->s = t;
}

static inline double ksum_value(const struct ksum *k)
{
	return k->s + k->c;
}

/* Plain sum of a short run v[0..n), the kind fed to ksum_add: four
 * partial sums, so the adds do not wait on each other. */
static inline double sum4(const double *v, size_t n)
{
	double p0 = 0, p1 = 0, p2 = 0, p3 = 0;
	size_t i = 0;

	for (; i + 4 <= n; i += 4) {
		p0 += v[i];
		p1 += v[i + 1];
		p2 += v[i + 2];
		p3 += v[i + 3];
	}
	for (; i < n; i++)
		p0 += v[i];
	return (p0 + p1) + (p2 + p3);
}

#endif

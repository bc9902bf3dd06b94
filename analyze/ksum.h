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

struct ksum {
	double s, c;   /* sum and running compensation */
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

#endif

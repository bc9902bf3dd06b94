/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tdist_test.c - Student's t quantiles and CDF against scipy.stats.t
 * (values printed by scipy 1.10, Debian 12), from 1 degree of freedom,
 * where the tails are heaviest, to 1000.  scipy's own quantile is good to
 * a few 1e-9 (at p 0.995, nu 10 its t gives a tail 4.6e-11 off, ours
 * 6e-17 by scipy's sf), so quantiles agree to 1e-8 relative.
 */
#include "../test.h"
#include "../../analyze/tdist.h"

#include <math.h>

static const struct {
	double p, nu, t;
} ref[] = {
	{ 0.975, 1, 12.706204736432095 },  { 0.975, 2, 4.302652729911275 },
	{ 0.975, 3, 3.182446305284263 },   { 0.95, 5, 2.015048372669157 },
	{ 0.995, 10, 3.169272667175838 },  { 0.8413447460685429, 30, 1.0169467521862139 },
	{ 0.9999, 4, 13.033671721107503 }, { 0.6, 1000, 0.25341451583949864 },
};

TEST(quantiles_equal_scipy)
{
	for (unsigned i = 0; i < sizeof ref / sizeof ref[0]; i++) {
		double t = tdist_ppf(ref[i].p, ref[i].nu);

		ASSERT_MSG(fabs(t - ref[i].t) <= 1e-8 * ref[i].t, "p %g nu %g: %.17g, scipy %.17g",
			   ref[i].p, ref[i].nu, t, ref[i].t);
		ASSERT(fabs(tdist_ppf(1 - ref[i].p, ref[i].nu) + ref[i].t) <= 1e-8 * ref[i].t);
	}
}

TEST(cdf_equals_scipy)
{
	ASSERT(fabs(tdist_cdf(-2.5, 3) - 0.04385332350403277) < 1e-13);
	ASSERT(fabs(tdist_cdf(1.0, 7) - 0.8246916685898963) < 1e-13);
	ASSERT(tdist_cdf(0, 4) == 0.5);
}

TEST(interval_of_a_mean_and_bad_arguments)
{
	double lo, hi;

	/* three values 1, 2, 3: mean 2, s 1, t(0.975, 2) / sqrt 3 */
	tdist_mean_interval(2, 1, 3, 0.95, &lo, &hi);
	ASSERT(fabs(hi - 2 - 4.302652729911275 / sqrt(3)) < 1e-9);
	ASSERT(fabs(2 - lo - 4.302652729911275 / sqrt(3)) < 1e-9);
	tdist_mean_interval(2, 1, 1, 0.95, &lo, &hi);
	ASSERT(isnan(lo) && isnan(hi));
	ASSERT(isnan(tdist_ppf(0, 3)) && isnan(tdist_ppf(1, 3)) && isnan(tdist_ppf(0.5, 0)));
}

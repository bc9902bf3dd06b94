/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * allan_noiseid_test.c - power-law noise identification by lag-1
 * autocorrelation on series of known type: white PM (differenced white
 * noise, alpha 2), white FM (alpha 0), flicker FM (Kasdin, alpha -1),
 * random-walk FM (alpha -2), at several averaging factors; and the EDF
 * that follows from it against closed forms.
 */
#include "../test.h"
#include "../../analyze/allan.h"
#include "../../analyze/noiseid.h"
#include "../../analyze/edf.h"
#include "../../common/rng.h"
#include "../../sim/gyronoise.h"

#include <stdlib.h>

#define N 65536

static int alpha_of(const double *y, size_t m, int dmax)
{
	struct dl_err err = DL_ERR_INIT;
	struct allan *a = allan_create(y, N, 1.0, &err);
	int alpha = 99;

	if (a && noiseid_alpha(a, m, dmax, &alpha, NULL, &err))
		alpha = 98;
	allan_destroy(a);
	return alpha;
}

TEST(identifies_power_laws)
{
	static double w[N + 1], y[N];
	struct rng r;
	struct gyronoise_params fl = { .bias_instability_deg_h = 1 };
	struct dl_err err = DL_ERR_INIT;

	rng_seed(&r, 7);
	for (int i = 0; i <= N; i++)
		w[i] = rng_gauss(&r);
	for (size_t m = 1; m <= 64; m *= 4) {
		for (int i = 0; i < N; i++)
			y[i] = w[i];
		ASSERT_INT(alpha_of(y, m, 1), 0);
		for (int i = 0; i < N; i++)
			y[i] = w[i + 1] - w[i]; /* white PM */
		if (m == 1) /* averaging white PM over m turns it towards FM-like */
			ASSERT_INT(alpha_of(y, m, 1), 2);
		y[0] = w[0];
		for (int i = 1; i < N; i++)
			y[i] = y[i - 1] + w[i]; /* random walk FM */
		ASSERT_INT(alpha_of(y, m, 1), -2);
	}
	ASSERT_INT(gyronoise_generate(&fl, 1.0, 3, N, y, &err), 0);
	/* flicker sits on a rounding boundary after one difference (rho near
	 * -1/4), so it needs many averages: checked where there are >= 1000 */
	ASSERT_INT(alpha_of(y, 16, 1), -1);
	ASSERT_INT(alpha_of(y, 64, 1), -1);
}

TEST(too_few_averages)
{
	static double y[N];
	struct dl_err err = DL_ERR_INIT;
	struct allan *a;
	int alpha;

	for (int i = 0; i < N; i++)
		y[i] = i % 3;
	a = allan_create(y, N, 1.0, &err);
	ASSERT(a);
	ASSERT_INT(noiseid_alpha(a, N / 31, 1, &alpha, NULL, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "too few"));
	allan_destroy(a);
}

TEST(edf_closed_forms)
{
	/* ADEV of white FM at m = 1 from N phase points: N - 2 correlated
	 * squared differences, so fewer dof than terms but more than half;
	 * and the Table 2 asymptote r / (a0 - a1/r) for long records. */
	double e = edf_greenhall(0, 2, 1, 10001, false, false);

	ASSERT(e < 9999 && e > 9999 / 2.0);
	/* OADEV white FM, large m: Table 2 row alpha 0, d 2: (2/3, 1/3) */
	e = edf_greenhall(0, 2, 1000, 100001, true, false);
	{
		double M = 1 + floor(1000.0 * (100001 - 2001.0) / 1000), r = M / 1000;
		ASSERT_REL(e, r / (2.0 / 3 - 1.0 / 3 / r), 1e-12);
	}
	ASSERT(isnan(edf_greenhall(-3, 2, 1, 1000, true, false)));   /* alpha + 2d <= 1 */
	ASSERT(isnan(edf_greenhall(0, 2, 600, 1000, false, false))); /* N < L */
	ASSERT_NEAR(edf_totdev(0, 10, 1001), 1.5 * 100.1, 1e-12);
	ASSERT_NEAR(edf_totdev(-2, 10, 1001), 0.93 * 100.1 - 0.36, 1e-12);
}

TEST(alternating_extremes)
{
	/* +-1e300 in turn: the sums of the lag-1 estimate overflowed to inf
	 * and lround(NAN) was undefined; the estimate is scale-free, so the
	 * series reads as +-1 does, the bluest noise there is (alpha 2). */
	static double y[N];

	for (int i = 0; i < N; i++)
		y[i] = i % 2 ? 1e300 : -1e300;
	ASSERT_INT(alpha_of(y, 1, 1), 2);
	for (int i = 0; i < N; i++)
		y[i] = i % 2 ? 1 : -1;
	ASSERT_INT(alpha_of(y, 1, 1), 2);
}

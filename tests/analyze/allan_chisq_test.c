/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * allan_chisq_test.c - the incomplete gamma function and chi-square
 * quantiles of analyze/chisq.c against scipy.stats.chi2 (run at test time
 * through $PYTHON) and against closed forms.
 */
#include "../test.h"
#include "../../analyze/chisq.h"

#include <stdlib.h>

/* Grid of (p, nu) the EDF code meets: fractional, tiny and huge nu. */
static const double grid_p[] = { 1e-10, 1e-4,   0.0005, 0.01, 0.025,  0.1585,
				 0.5,   0.8415, 0.975,  0.99, 0.9999, 1 - 1e-10 };
static const double grid_nu[] = { 0.3, 0.5, 1,    1.5, 2,      3,    4.7, 9.55,
				  10,  30,  99.5, 107, 782.03, 5000, 1e5, 3e6 };
#define NP (sizeof grid_p / sizeof grid_p[0])
#define NNU (sizeof grid_nu / sizeof grid_nu[0])

TEST(chisq_ppf_matches_scipy)
{
	const char *py = getenv("PYTHON");
	char cmd[4096];
	int len;
	FILE *f;
	double worst = 0;

	if (!py)
		py = "/usr/bin/python3";
	len = snprintf(cmd, sizeof cmd, "%s -c 'import scipy.stats as s\nfor nu in [", py);
	for (size_t j = 0; j < NNU; j++)
		len += snprintf(cmd + len, sizeof cmd - len, "%.17g,", grid_nu[j]);
	len += snprintf(cmd + len, sizeof cmd - len, "]:\n for p in [");
	for (size_t i = 0; i < NP; i++)
		len += snprintf(cmd + len, sizeof cmd - len, "%.17g,", grid_p[i]);
	snprintf(cmd + len, sizeof cmd - len, "]:\n  print(repr(float(s.chi2.ppf(p, nu))))'");
	f = popen(cmd, "r");
	ASSERT(f != NULL);
	for (size_t j = 0; j < NNU; j++) {
		for (size_t i = 0; i < NP; i++) {
			double ref, ours, rel;

			ASSERT_MSG(fscanf(f, "%lf", &ref) == 1, "scipy gave no value");
			ours = chisq_ppf(grid_p[i], grid_nu[j]);
			rel = fabs(ours - ref) / ref;
			if (rel > worst)
				worst = rel;
			/* scipy itself is off by ~1e-9 at millions of dof in the
			 * far tail: see chisq_large_nu_poisson below */
			ASSERT_MSG(rel < (grid_nu[j] > 1e6 ? 1e-9 : 1e-11),
				   "chi2.ppf(%g, %g): ours %.17g scipy %.17g", grid_p[i],
				   grid_nu[j], ours, ref);
		}
	}
	printf("# worst relative difference to scipy: %.3g\n", worst);
	ASSERT(pclose(f) == 0);
}

TEST(gamma_p_closed_forms)
{
	/* P(1, x) = 1 - e^-x; P(1/2, x) = erf(sqrt x); chi2 with 2 dof */
	for (double x = 0.01; x < 40; x *= 1.7) {
		ASSERT_REL(chisq_gamma_p(1, x), -expm1(-x), 1e-13);
		ASSERT_REL(chisq_gamma_q(1, x), exp(-x), 1e-12);
		ASSERT_REL(chisq_gamma_p(0.5, x), erf(sqrt(x)), 1e-13);
	}
	ASSERT_REL(chisq_ppf(0.5, 2), 2 * log(2.0), 1e-14);
	ASSERT(isnan(chisq_ppf(0.5, 0)));
	ASSERT(isnan(chisq_gamma_p_inv(1, 1.5)));
	ASSERT(isinf(chisq_gamma_p_inv(3, 1)));
	ASSERT(chisq_gamma_p_inv(3, 0) == 0);
}

TEST(gamma_inverse_round_trip)
{
	for (double a = 0.05; a < 2e6; a *= 2.3)
		for (double p = 1e-12; p < 1; p = p < 0.5 ? p * 7 : 1 - (1 - p) / 7) {
			double x = chisq_gamma_p_inv(a, p);
			double back = p < 0.5 ? chisq_gamma_p(a, x) : 1 - chisq_gamma_q(a, x);

			ASSERT_MSG(fabs(back - p) <= 1e-10 * (p < 0.5 ? p : 1 - p) + 1e-300,
				   "a=%g p=%.17g x=%.17g back=%.17g", a, p, x, back);
			if (p > 1 - 1e-12)
				break;
		}
}

TEST(dev_interval_nbs10)
{
	/* 10 means, 9 dof, 1 sigma (68.27 %): factors 0.8292 / 1.3527 (reference note §4) */
	double lo, hi;

	chisq_dev_interval(1.0, 9, erf(M_SQRT1_2), &lo, &hi);
	ASSERT_NEAR(lo, 0.8292, 5e-5);
	ASSERT_NEAR(hi, 1.3527, 5e-5);
	chisq_dev_interval(1.0, 107, 0.95, &lo, &hi);
	ASSERT_NEAR(lo, 0.8821, 5e-5);
	ASSERT_NEAR(hi, 1.1546, 5e-5);
}

TEST(chisq_large_nu_poisson)
{
	/* For integer a, P(a, x) = sum_{k >= a} e^-x x^k / k! (Poisson tail),
	 * an independent formula; at a = 1.5e6 it shows our 1e-10 quantile
	 * is the right one (scipy's P there is 6e-6 off). */
	double a = 1.5e6, x = 0.5 * chisq_ppf(1e-10, 2 * a), sum = 0;

	for (double k = a; k < a + 1e5; k++) {
		double t = exp(k * log(x) - x - lgamma(k + 1));

		sum += t;
		if (t < 1e-30 * sum)
			break;
	}
	ASSERT_REL(sum, 1e-10, 1e-8);
	ASSERT_REL(chisq_gamma_p(a, x), 1e-10, 1e-10);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tdist.c - Student's t distribution (tdist.h) through the regularized
 * incomplete beta function, evaluated by its continued fraction (modified
 * Lentz), and a quantile by bisection on the monotonic CDF: 200 halvings
 * reach the double precision of the CDF whatever the tail.
 */
#include "tdist.h"

#include <math.h>

/* The continued fraction of I_x(a, b) (converges for x < (a+1)/(a+b+2)). */
static double beta_cf(double a, double b, double x)
{
	const double tiny = 1e-300;
	double c = 1, d = 1 - (a + b) * x / (a + 1), h;

	if (fabs(d) < tiny)
		d = tiny;
	d = 1 / d;
	h = d;
	for (int m = 1; m <= 1000; m++) {
		double m2 = 2.0 * m, aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2)), del;

		d = 1 + aa * d;
		d = fabs(d) < tiny ? 1 / tiny : 1 / d;
		c = 1 + aa / c;
		if (fabs(c) < tiny)
			c = tiny;
		h *= d * c;
		aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
		d = 1 + aa * d;
		d = fabs(d) < tiny ? 1 / tiny : 1 / d;
		c = 1 + aa / c;
		if (fabs(c) < tiny)
			c = tiny;
		del = d * c;
		h *= del;
		if (fabs(del - 1) < 1e-16)
			break;
	}
	return h;
}

/* The regularized incomplete beta function I_x(a, b). */
static double beta_inc(double a, double b, double x)
{
	double front;

	if (x <= 0)
		return 0;
	if (x >= 1)
		return 1;
	front = exp(lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log1p(-x));
	if (x < (a + 1) / (a + b + 2))
		return front * beta_cf(a, b, x) / a;
	return 1 - front * beta_cf(b, a, 1 - x) / b;
}

double tdist_cdf(double t, double nu)
{
	double tail;

	if (!(nu > 0) || isnan(t))
		return NAN;
	if (isinf(t))
		return t > 0 ? 1 : 0;
	tail = 0.5 * beta_inc(nu / 2, 0.5, nu / (nu + t * t));
	return t > 0 ? 1 - tail : tail;
}

double tdist_ppf(double p, double nu)
{
	double lo = 0, hi = 1;

	if (!(p > 0 && p < 1) || !(nu > 0))
		return NAN;
	if (p == 0.5)
		return 0;
	if (p < 0.5)
		return -tdist_ppf(1 - p, nu);
	while (tdist_cdf(hi, nu) < p && hi < 1e300)
		hi *= 2;
	for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; i++) {
		double mid = 0.5 * (lo + hi);

		if (tdist_cdf(mid, nu) < p)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

void tdist_mean_interval(double m, double s, int n, double conf, double *lo, double *hi)
{
	double h;

	if (n < 2 || !(conf > 0 && conf < 1)) {
		*lo = *hi = NAN;
		return;
	}
	h = tdist_ppf(0.5 * (1 + conf), n - 1) * s / sqrt((double)n);
	*lo = m - h;
	*hi = m + h;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tdist.h - Student's t distribution, for the confidence interval of a
 * mean from a few values: the campaign's mean change of gyro accuracy
 * over its tests (three or four pairs, where the normal quantile would
 * claim too narrow an interval).
 */
#ifndef DL_TDIST_H
#define DL_TDIST_H

/* P(T <= t) for nu > 0 degrees of freedom. */
double tdist_cdf(double t, double nu);

/* The t with P(T <= t) = p, 0 < p < 1; NaN outside. */
double tdist_ppf(double p, double nu);

/* Two-sided interval of the mean of n values with mean m and sample
 * standard deviation s (N-1): m -+ t_{(1+conf)/2, n-1} s / sqrt(n).
 * NaN bounds when n < 2. */
void tdist_mean_interval(double m, double s, int n, double conf, double *lo, double *hi);

#endif

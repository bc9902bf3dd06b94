/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * chisq.h - the regularized incomplete gamma function, its inverse, and
 * the chi-square quantiles built on them.
 *
 * Confidence intervals of Allan-type deviations (NIST SP 1065 eq. 45) and
 * of the accuracy figure need chi-square quantiles at non-integer degrees
 * of freedom (equivalent degrees of freedom are real numbers), from below
 * one to millions.  Written here because GSL's inverse fails at a
 * million (chisq.c says how); checked against scipy.stats.chi2.ppf in
 * tests/analyze/allan_chisq_test.c.
 */
#ifndef DL_CHISQ_H
#define DL_CHISQ_H

/* P(a, x) = gamma(a, x) / Gamma(a), the regularized lower incomplete gamma
 * function, for a > 0, x >= 0.  Returns NAN for arguments outside that. */
double chisq_gamma_p(double a, double x);

/* Q(a, x) = 1 - P(a, x), computed without cancellation. */
double chisq_gamma_q(double a, double x);

/* The x >= 0 with P(a, x) = p, for a > 0 and 0 <= p <= 1 (relative
 * accuracy about 1e-14).  Returns NAN outside that domain, INFINITY
 * for p = 1. */
double chisq_gamma_p_inv(double a, double p);

/* The p-quantile of the chi-square distribution with nu > 0 degrees of
 * freedom: 2 P^-1(nu/2, p).  As scipy.stats.chi2.ppf(p, nu). */
double chisq_ppf(double p, double nu);

/*
 * Chi-square confidence bounds of a deviation `dev` estimated with `edf`
 * equivalent degrees of freedom at two-sided confidence `conf` (e.g.
 * 0.683): lo = dev sqrt(edf / chi2(1 - (1-conf)/2)), hi = dev
 * sqrt(edf / chi2((1-conf)/2)) (SP 1065 eq. 45).  NAN bounds when edf
 * is not positive.
 */
void chisq_dev_interval(double dev, double edf, double conf, double *lo, double *hi);

#endif

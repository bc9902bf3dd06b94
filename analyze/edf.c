/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * edf.c - Greenhall-Riley EDF algorithm (2004, eqs. 7-10 and Tables 1-3)
 * and the SP 1065 TOTDEV formula.  See edf.h.
 *
 * The algorithm evaluates the generalized autocovariance s_z(t) of the
 * d-th difference filter for power-law noise alpha, sums its squares over
 * the J lags that matter (BasicSum), and uses the asymptotic tables when J
 * would exceed J_MAX.
 */
#include "edf.h"

#include <math.h>

#define J_MAX 100

/* eq. 7: s_w(t) for the frequency exponent alpha (powers by products:
 * this is evaluated thousands of times per tau) */
static double sw(double t, int alpha)
{
	double at = fabs(t), t2 = t * t;

	switch (alpha) {
	case 2: return -at;
	case 1: return t == 0 ? 0 : t2 * log(at);
	case 0: return t2 * at;
	case -1: return t == 0 ? 0 : t2 * t2 * log(at);
	case -2: return t2 * t2 * at;
	case -3: return t == 0 ? 0 : t2 * t2 * t2 * log(at);
	case -4: return t2 * t2 * t2 * at;
	}
	return NAN;
}

/* eq. 8: s_x(t); F = INFINITY is the limit used in case 2b */
static double sx(double t, double F, int alpha)
{
	if (isinf(F))
		return sw(t, alpha + 2);
	return F * F * (2 * sw(t, alpha) - sw(t - 1 / F, alpha) - sw(t + 1 / F, alpha));
}

/* eq. 9: s_z(t) = binomial d-th difference of s_x */
static double sz(double t, double F, int alpha, int d)
{
	static const double c[4][4] = { { 0 }, { 2, -1 }, { 6, -4, 1 }, { 20, -15, 6, -1 } };
	double s = c[d][0] * sx(t, F, alpha);

	for (int k = 1; k <= d; k++)
		s += c[d][k] * (sx(t - k, F, alpha) + sx(t + k, F, alpha));
	return s;
}

/*
 * eq. 10 when F = S (unmodified overlapping estimators, and the alpha = 1
 * large-J case): the points t +- 1/F that s_x(t) needs at t = j/S are the
 * neighbours (j +- 1)/S on the same grid, so s_w is evaluated once per
 * grid point and shift k instead of three times per lag (a third of the
 * logarithms).  Needs an integer J <= J_MAX.
 */
static double basic_sum_grid(double J, double M, double S, int alpha, int d)
{
	static const double c[4][4] = { { 0 }, { 2, -1 }, { 6, -4, 1 }, { 20, -15, 6, -1 } };
	double w[7][J_MAX + 3]; /* w[k + d][i + 1] = s_w(i/S + k), i = -1 .. J + 1 */
	double sum = 0;
	int n = (int)J;

	for (int k = -d; k <= d; k++)
		for (int i = -1; i <= n + 1; i++)
			w[k + d][i + 1] = sw(i / S + k, alpha);
	for (int j = 0; j <= n; j++) {
		double z = 0, wt;

		for (int k = -d; k <= d; k++) {
			const double *r = w[k + d] + j + 1;

			z += c[d][k < 0 ? -k : k] * (S * S * (2 * r[0] - r[-1] - r[1]));
		}
		wt = j == 0 ? 1 : j == n ? 1 - J / M : 2 * (1 - j / M);
		sum += wt * z * z;
	}
	return sum;
}

/* eq. 10 */
static double basic_sum(double J, double M, double S, double F, int alpha, int d)
{
	double s0, sJ, sum;

	if (F == S && J == floor(J) && J <= J_MAX)
		return basic_sum_grid(J, M, S, alpha, d);
	s0 = sz(0, F, alpha, d);
	sJ = sz(J / S, F, alpha, d);
	sum = s0 * s0 + (1 - J / M) * sJ * sJ;

	for (int j = 1; j < (int)J; j++) {
		double z = sz(j / S, F, alpha, d);
		sum += 2 * (1 - j / M) * z * z;
	}
	return sum;
}

/* Tables 1 (modified) and 2 (unmodified): (a0, a1) per alpha row 2..-4, d */
static const double table1[7][3][2] = {
	{ { 2.0 / 3, 1.0 / 3 }, { 7.0 / 9, 0.5 }, { 22.0 / 25, 2.0 / 3 } },
	{ { 0.840, 0.345 }, { 0.997, 0.616 }, { 1.141, 0.843 } },
	{ { 1.079, 0.368 }, { 1.033, 0.607 }, { 1.184, 0.848 } },
	{ { NAN, NAN }, { 1.048, 0.534 }, { 1.180, 0.816 } },
	{ { NAN, NAN }, { 1.302, 0.535 }, { 1.175, 0.777 } },
	{ { NAN, NAN }, { NAN, NAN }, { 1.194, 0.703 } },
	{ { NAN, NAN }, { NAN, NAN }, { 1.489, 0.702 } },
};
static const double table2[7][3][2] = {
	{ { 1.5, 0.5 }, { 35.0 / 18, 1 }, { 231.0 / 100, 1.5 } },
	{ { 78.6, 25.2 }, { 790, 410 }, { 9950, 6520 } },
	{ { 2.0 / 3, 1.0 / 6 }, { 2.0 / 3, 1.0 / 3 }, { 7.0 / 9, 0.5 } },
	{ { NAN, NAN }, { 0.852, 0.375 }, { 0.997, 0.617 } },
	{ { NAN, NAN }, { 1.079, 0.368 }, { 1.033, 0.607 } },
	{ { NAN, NAN }, { NAN, NAN }, { 1.053, 0.553 } },
	{ { NAN, NAN }, { NAN, NAN }, { 1.302, 0.535 } },
};
/* Table 3 (alpha = 1, unmodified): (b0, b1) per d */
static const double table3[3][2] = { { 6, 4 }, { 15.23, 12 }, { 47.8, 40 } };

static double binom(int n, int k)
{
	double r = 1;

	for (int i = 1; i <= k; i++)
		r = r * (n - k + i) / i;
	return r;
}

static double edf_modified(int alpha, int d, double M, double J, double S, double r)
{
	const double *a = table1[2 - alpha][d - 1];
	double s0;

	if (J <= J_MAX) {
		s0 = sz(0, 1, alpha, d);
		return s0 * s0 * M / basic_sum(J, M, S, 1, alpha, d);
	}
	if (r > d + 1)
		return r / (a[0] - a[1] / r);
	s0 = sz(0, 1, alpha, d);
	return s0 * s0 * J_MAX / basic_sum(J_MAX, J_MAX, J_MAX / r, 1, alpha, d);
}

static double edf_unmodified(int alpha, int d, double m, double M, double J, double S, double r)
{
	const double *a = table2[2 - alpha][d - 1];
	double s0, Fp;

	if (alpha == 2) {
		/* case 4; K = ceil(r) <= d is not covered by the paper's formula */
		if (ceil(r) <= d)
			return NAN;
		return M / (binom(4 * d, 2 * d) / pow(binom(2 * d, d), 2) - d / 2.0 / r);
	}
	if (alpha == 1) {
		const double *b = table3[d - 1];
		double bl = b[0] + b[1] * log(m);

		if (J <= J_MAX) {
			s0 = sz(0, m, 1, d);
			return s0 * s0 * M / basic_sum(J, M, S, m, 1, d);
		}
		if (r > d + 1)
			return bl * bl * r / (a[0] - a[1] / r);
		return bl * bl * J_MAX / basic_sum(J_MAX, J_MAX, J_MAX / r, J_MAX / r, 1, d);
	}
	/* case 2, alpha <= 0 */
	if (J <= J_MAX) {
		Fp = m * (d + 1) <= J_MAX ? m : INFINITY;
		s0 = sz(0, Fp, alpha, d);
		return s0 * s0 * M / basic_sum(J, M, S, Fp, alpha, d);
	}
	if (r > d + 1)
		return r / (a[0] - a[1] / r);
	s0 = sz(0, INFINITY, alpha, d);
	return s0 * s0 * J_MAX / basic_sum(J_MAX, J_MAX, J_MAX / r, INFINITY, alpha, d);
}

double edf_greenhall(int alpha, int d, size_t m_, size_t N_, bool overlapping, bool modified)
{
	double m = (double)m_, N = (double)N_;
	double F = modified ? 1 : m, S = overlapping ? m : 1;
	double L, M, J, r;

	if (d < 1 || d > 3 || alpha > 2 || alpha < -4 || alpha + 2 * d <= 1 || m_ < 1)
		return NAN;
	L = m / F + m * d;
	if (N < L)
		return NAN;
	M = 1 + floor(S * (N - L) / m);
	J = fmin(M, (d + 1) * S);
	r = M / S;
	if (modified)
		return edf_modified(alpha, d, M, J, S, r);
	return edf_unmodified(alpha, d, m, M, J, S, r);
}

double edf_totdev(int alpha, size_t m, size_t N)
{
	static const double bc[3][2] = { { 1.50, 0 }, { 1.17, 0.22 }, { 0.93, 0.36 } };
	int row = alpha >= 0 ? 0 : alpha == -1 ? 1 : 2;
	double edf;

	if (m < 1 || alpha < -2)
		return NAN;
	edf = bc[row][0] * (double)N / (double)m - bc[row][1];
	return edf > 0 ? edf : NAN;
}

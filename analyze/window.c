/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * window.c - periodic cosine-sum windows, their scaling sums and their
 * exact spectral kernels (see window.h).
 */
#include "window.h"

#include <complex.h>
#include <math.h>
#include <string.h>
#include <strings.h>

static const char *const names[WIN_NTYPES] = {
	[WIN_RECT] = "rect",       [WIN_HANN] = "hann",
	[WIN_HAMMING] = "hamming", [WIN_BLACKMAN_HARRIS] = "blackman-harris",
	[WIN_FLATTOP] = "flattop",
};

const char *win_name(enum win_type t)
{
	return (unsigned)t < WIN_NTYPES ? names[t] : "?";
}

int win_parse(const char *name, enum win_type *t, struct dl_err *err)
{
	for (int i = 0; i < WIN_NTYPES; i++)
		if (!strcasecmp(name, names[i])) {
			*t = (enum win_type)i;
			return 0;
		}
	if (!strcasecmp(name, "rectangular") || !strcasecmp(name, "boxcar")) {
		*t = WIN_RECT;
		return 0;
	}
	if (!strcasecmp(name, "blackmanharris")) {
		*t = WIN_BLACKMAN_HARRIS;
		return 0;
	}
	if (!strcasecmp(name, "flat-top")) {
		*t = WIN_FLATTOP;
		return 0;
	}
	return dl_fail(err, DL_EINVAL,
		       "unknown window '%s' (use hann, flattop, hamming, blackman-harris or rect)",
		       name);
}

int win_coefficients(enum win_type t, double a[WIN_MAX_TERMS])
{
	static const double hann[] = { 0.5, 0.5 };
	static const double hamming[] = { 0.54, 0.46 };
	static const double bh[] = { 0.35875, 0.48829, 0.14128, 0.01168 };
	static const double ft[] = { 0.21557895, 0.41663158, 0.277263158, 0.083578947,
				     0.006947368 };
	const double *c;
	int n;

	switch (t) {
	case WIN_HANN:
		c = hann;
		n = 2;
		break;
	case WIN_HAMMING:
		c = hamming;
		n = 2;
		break;
	case WIN_BLACKMAN_HARRIS:
		c = bh;
		n = 4;
		break;
	case WIN_FLATTOP:
		c = ft;
		n = 5;
		break;
	default: a[0] = 1.0; return 1;
	}
	memcpy(a, c, (size_t)n * sizeof(*a));
	return n;
}

void win_fill(enum win_type t, double *w, size_t n)
{
	double a[WIN_MAX_TERMS];
	int nt = win_coefficients(t, a);

	for (size_t i = 0; i < n; i++) {
		double v = a[0], sign = -1.0;
		for (int m = 1; m < nt; m++, sign = -sign)
			v += sign * a[m] * cos(2.0 * M_PI * (double)m * (double)i / (double)n);
		w[i] = v;
	}
}

void win_metrics(const double *w, size_t n, struct win_metrics *m)
{
	double s1 = 0, s2 = 0;

	for (size_t i = 0; i < n; i++) {
		s1 += w[i];
		s2 += w[i] * w[i];
	}
	m->sum = s1;
	m->sum_sq = s2;
	m->coherent_gain = s1 / (double)n;
	m->nenbw_bins = (double)n * s2 / (s1 * s1);
}

/* sum_{k=0}^{n-1} exp(-2 pi i u k / n), exactly. */
static double complex dirichlet(double u, double n)
{
	double s = sin(M_PI * u / n);

	if (fabs(s) < 1e-300 || fabs(u) < 1e-12)
		return n;
	return cexp(-I * M_PI * u * (n - 1.0) / n) * (sin(M_PI * u) / s);
}

double win_kernel(enum win_type t, size_t n, double nu)
{
	double a[WIN_MAX_TERMS], dn = (double)n, sign = -1.0;
	int nt = win_coefficients(t, a);
	double complex x = a[0] * dirichlet(nu, dn);

	for (int m = 1; m < nt; m++, sign = -sign)
		x += 0.5 * sign * a[m] * (dirichlet(nu - m, dn) + dirichlet(nu + m, dn));
	return cabs(x);
}

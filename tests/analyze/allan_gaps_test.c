/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * allan_gaps_test.c - the O(N) engine against a direct transcription of
 * the SP 1065 formulas (O(N m), written independently here) on random
 * data with gaps: each gap-free run is its own phase record and the terms
 * of all runs are pooled.  Also: gaps are not zeros, the thread count does
 * not change a bit of the result, tau lists, bad input.
 */
#include "../test.h"
#include "../../analyze/allan.h"
#include "../../common/rng.h"

#include <stdlib.h>

#define N 3000

/* direct formulas on one phase record x[0..L) (L = samples + 1) */
static void ref_segment(enum allan_dev dev, const double *x, long L, long m, double *sum, long *cnt)
{
	if (dev == ALLAN_ADEV || dev == ALLAN_OADEV) {
		long stride = dev == ALLAN_ADEV ? m : 1;
		for (long i = 0; i + 2 * m <= L - 1; i += stride) {
			double d = x[i + 2 * m] - 2 * x[i + m] + x[i];
			*sum += d * d;
			++*cnt;
		}
	} else if (dev == ALLAN_HDEV || dev == ALLAN_OHDEV) {
		long stride = dev == ALLAN_HDEV ? m : 1;
		for (long i = 0; i + 3 * m <= L - 1; i += stride) {
			double d = x[i + 3 * m] - 3 * x[i + 2 * m] + 3 * x[i + m] - x[i];
			*sum += d * d;
			++*cnt;
		}
	} else if (dev == ALLAN_MDEV || dev == ALLAN_TDEV) {
		for (long j = 0; j + 3 * m <= L; j++) {
			double s = 0;
			for (long i = j; i < j + m; i++)
				s += x[i + 2 * m] - 2 * x[i + m] + x[i];
			*sum += s * s;
			++*cnt;
		}
	} else if (dev == ALLAN_TOTDEV && m <= L - 1 && L >= 3) {
		/* extended record: x*(-j) = 2x(0) - x(j), x*(L-1+j) = 2x(L-1) - x(L-1-j) */
		double *e = malloc((3 * L) * sizeof *e);
		for (long k = -L + 1; k < 2 * L - 1; k++) {
			double v = k < 0     ? 2 * x[0] - x[-k]
				 : k > L - 1 ? 2 * x[L - 1] - x[2 * (L - 1) - k]
					     : x[k];
			e[k + L - 1] = v;
		}
		for (long i = 1; i <= L - 2; i++) {
			double d = e[i - m + L - 1] - 2 * e[i + L - 1] + e[i + m + L - 1];
			*sum += d * d;
			++*cnt;
		}
		free(e);
	}
}

static double ref_dev(enum allan_dev dev, const double *y, long n, long m)
{
	double sum = 0, mean = 0, tau = m;
	long cnt = 0, nv = 0;
	double *x = malloc((n + 1) * sizeof *x);

	for (long i = 0; i < n; i++)
		if (!isnan(y[i])) {
			mean += y[i];
			nv++;
		}
	mean /= nv;
	for (long i = 0; i < n;) {
		long L = 1;
		if (isnan(y[i])) {
			i++;
			continue;
		}
		x[0] = 0;
		for (; i < n && !isnan(y[i]); i++, L++)
			x[L] = x[L - 1] + (y[i] - mean);
		ref_segment(dev, x, L, m, &sum, &cnt);
	}
	free(x);
	if (cnt < 1)
		return NAN;
	switch (dev) {
	case ALLAN_MDEV: return sqrt(sum / (2.0 * m * m * tau * tau * cnt));
	case ALLAN_TDEV: return sqrt(sum / (6.0 * m * m * cnt));
	case ALLAN_HDEV:
	case ALLAN_OHDEV: return sqrt(sum / (6.0 * tau * tau * cnt));
	default: return sqrt(sum / (2.0 * tau * tau * cnt));
	}
}

static double *gappy_series(void)
{
	static double y[N];
	struct rng r;

	rng_seed(&r, 42);
	for (int i = 0; i < N; i++)
		y[i] = 1000.0 + rng_gauss(&r) + 1e-3 * i; /* offset + drift */
	for (int i = 700; i < 713; i++)                   /* gaps of 13, 1 and 40 samples */
		y[i] = NAN;
	y[1500] = NAN;
	for (int i = 2200; i < 2240; i++)
		y[i] = NAN;
	return y;
}

TEST(matches_direct_formulas_across_gaps)
{
	double *y = gappy_series();
	struct dl_err err = DL_ERR_INIT;
	struct allan *a = allan_create(y, N, 1.0, &err);
	static const size_t ms[] = { 1, 2, 3, 7, 16, 50, 128, 333 };
	struct allan_info in;

	ASSERT(a);
	allan_get_info(a, &in);
	ASSERT_INT(in.n_segments, 4);
	ASSERT_INT(in.n_valid, N - 54);
	ASSERT_INT(in.longest, 787);
	for (int d = 0; d < ALLAN_NDEV; d++)
		for (size_t k = 0; k < sizeof ms / sizeof ms[0]; k++) {
			size_t nt;
			double ours = allan_deviation(a, d, ms[k], &nt);
			double ref = ref_dev(d, y, N, ms[k]);

			if (isnan(ref) && isnan(ours))
				continue;
			ASSERT_MSG(fabs(ours - ref) <= 1e-10 * ref, "%s m=%zu: %.15g vs %.15g",
				   allan_dev_name(d), ms[k], ours, ref);
		}
	allan_destroy(a);
}

TEST(gaps_are_not_zeros)
{
	double *y = gappy_series(), z[N];
	struct dl_err err = DL_ERR_INIT;
	struct allan *a = allan_create(y, N, 1.0, &err), *b;
	size_t nt;

	for (int i = 0; i < N; i++)
		z[i] = isnan(y[i]) ? 0 : y[i];
	b = allan_create(z, N, 1.0, &err);
	ASSERT(a && b);
	/* zero-filling a 1000 deg/h series would add huge steps */
	ASSERT(allan_deviation(b, ALLAN_OADEV, 1, &nt) >
	       10 * allan_deviation(a, ALLAN_OADEV, 1, &nt));
	allan_destroy(a);
	allan_destroy(b);
}

TEST(threads_do_not_change_results)
{
	double *y = gappy_series();
	struct dl_err err = DL_ERR_INIT;
	struct allan *a = allan_create(y, N, 0.5, &err);
	size_t m[800], nm = allan_taus(ALLAN_TAUS_ALL, a, m, 800), n1, n2;
	struct allan_point p1[800], p2[800];

	ASSERT(a);
	ASSERT_INT(nm, 787);
	for (int d = 0; d < ALLAN_NDEV; d++) {
		struct allan_opts o1 = { 0, 1, false }, o2 = { 0, 2, false };

		ASSERT_INT(allan_compute(a, d, m, nm, &o1, p1, &n1, &err), 0);
		ASSERT_INT(allan_compute(a, d, m, nm, &o2, p2, &n2, &err), 0);
		ASSERT_INT(n1, n2);
		ASSERT(n1 > 100);
		ASSERT(memcmp(p1, p2, n1 * sizeof *p1) == 0);
		ASSERT_NEAR(p1[0].tau, 0.5, 0);
	}
	allan_destroy(a);
}

TEST(tau_lists)
{
	double y[1000];
	struct dl_err err = DL_ERR_INIT;
	struct allan *a;
	size_t m[64], n;

	for (int i = 0; i < 1000; i++)
		y[i] = i % 7;
	a = allan_create(y, 1000, 1.0, &err);
	ASSERT(a);
	n = allan_taus(ALLAN_TAUS_OCTAVE, a, m, 64);
	ASSERT_INT(n, 10);
	ASSERT_INT(m[9], 512);
	n = allan_taus(ALLAN_TAUS_DECADE, a, m, 64);
	ASSERT_INT(n, 10);
	ASSERT_INT(m[3], 10);
	ASSERT_INT(m[9], 1000);
	ASSERT_INT(allan_taus(ALLAN_TAUS_ALL, a, NULL, 0), 1000);
	{
		/* a list in seconds: whole multiples of tau0, ascending */
		double tl[3] = { 2, 5, 40 }, down[2] = { 5, 2 }, frac[1] = { 1.5 };

		ASSERT_INT(allan_taus_list(a, tl, 3, m, &err), 3);
		ASSERT(m[0] == 2 && m[1] == 5 && m[2] == 40);
		ASSERT_INT(allan_taus_list(a, down, 2, m, &err), DL_EINVAL);
		ASSERT_MSG(strstr(err.msg, "ascending (2 s)"), "%s", err.msg);
		ASSERT_INT(allan_taus_list(a, frac, 1, m, &err), DL_EINVAL);
		ASSERT_MSG(strstr(err.msg,
				  "tau 1.5 s is not a multiple of the 1 s sample interval"),
			   "%s", err.msg);
	}
	allan_destroy(a);
}

TEST(bad_input)
{
	double y[4] = { 1, NAN, NAN, NAN }, z[3] = { 1, INFINITY, 2 };
	struct dl_err err = DL_ERR_INIT;
	struct allan *a;
	size_t m[2] = { 2, 1 }, np;
	struct allan_point p[2];

	ASSERT(allan_create(y, 4, 1.0, &err) == NULL);
	ASSERT(strstr(err.msg, "1 valid samples: at least 2"));
	ASSERT(allan_create(z, 3, 1.0, &err) == NULL);
	ASSERT(strstr(err.msg, "sample 1 is infinite"));
	ASSERT(allan_create(y, 4, 0, &err) == NULL);
	y[1] = 3;
	y[2] = 2;
	a = allan_create(y, 3, 1.0, &err);
	ASSERT(a);
	ASSERT_INT(allan_compute(a, ALLAN_ADEV, m, 2, NULL, p, &np, &err), DL_EUSAGE);
	allan_destroy(a);
	allan_destroy(NULL);
}

TEST(chunked_kernels_match_per_tau_sums)
{
	/* allan_compute takes the chunked (and, for consecutive factors, the
	 * eight-at-once) path for OADEV/OHDEV; allan_deviation sums per tau */
	double *y = gappy_series();
	struct dl_err err = DL_ERR_INIT;
	struct allan *a = allan_create(y, N, 1.0, &err);
	size_t m[800], nm = allan_taus(ALLAN_TAUS_ALL, a, m, 800), np;
	struct allan_point p[800];
	struct allan_opts o = { 0, 2, true };

	ASSERT(a);
	for (int d = ALLAN_OADEV; d <= ALLAN_OHDEV; d += ALLAN_OHDEV - ALLAN_OADEV) {
		ASSERT_INT(allan_compute(a, d, m, nm, &o, p, &np, &err), 0);
		for (size_t k = 0; k < np; k++) {
			size_t nt;
			double ref = allan_deviation(a, d, p[k].m, &nt);

			ASSERT_INT(nt, p[k].n_terms);
			ASSERT_MSG(fabs(p[k].dev - ref) <= 1e-12 * ref, "%s m=%zu: %.17g vs %.17g",
				   allan_dev_name(d), p[k].m, p[k].dev, ref);
		}
	}
	allan_destroy(a);
}

/* points of allan_compute equal the per-tau sums of allan_deviation */
static int check_against_per_tau(const struct allan *a, const size_t *m, size_t nm, int threads,
				 struct allan_point *p, size_t *np)
{
	struct dl_err err = DL_ERR_INIT;
	struct allan_opts o = { 0, threads, true };
	int bad = 0;

	if (allan_compute(a, ALLAN_OADEV, m, nm, &o, p, np, &err))
		return -1;
	for (size_t k = 0; k < *np; k++) {
		size_t nt;
		double ref = allan_deviation(a, ALLAN_OADEV, p[k].m, &nt);

		if (nt != p[k].n_terms || !(fabs(p[k].dev - ref) <= 1e-12 * ref)) {
			printf("# m=%zu: %.17g (%zu terms) vs %.17g (%zu)\n", p[k].m, p[k].dev,
			       p[k].n_terms, ref, nt);
			bad++;
		}
	}
	return bad;
}

TEST(octave_kernels_on_a_long_record)
{
	/* long enough for many chunks, with segments in which the longest
	 * octave taus end inside a chunk; factor lists with doubling runs of
	 * every length, broken by other factors */
	enum { NL = 200000 };
	static const size_t mixed[] = { 1,   2,   4,   6,    12,   24,   48,   96,    100,
					200, 300, 600, 1200, 2400, 4800, 9600, 19200, 38400 };
	double *y = malloc(NL * sizeof *y);
	size_t m[64], nm, np1, np2;
	struct allan_point p1[64], p2[64];
	struct dl_err err = DL_ERR_INIT;
	struct allan *a, *b;
	struct rng r;

	rng_seed(&r, 7);
	for (int i = 0; i < NL; i++)
		y[i] = 10.0 + 0.03 * rng_gauss(&r);
	for (int i = 50000; i < 50007; i++)
		y[i] = NAN;
	y[130001] = NAN;
	a = allan_create(y, NL, 1.0, &err);
	ASSERT(a);
	/* the phase integrated on two threads is the same to the bit, however
	 * the pieces fell between the one-pass and the two-pass route */
	for (int rep = 0; rep < 8; rep++) {
		b = allan_create_threads(y, NL, 1.0, 2, &err);
		ASSERT(b);
		for (size_t s = 0; s < 3; s++) {
			size_t l1, l2;
			const double *x1 = allan_segment(a, s, &l1, NULL);
			const double *x2 = allan_segment(b, s, &l2, NULL);

			ASSERT_INT(l1, l2);
			ASSERT(memcmp(x1, x2, l1 * sizeof *x1) == 0);
		}
		if (rep < 7)
			allan_destroy(b);
	}
	ASSERT(allan_segment(a, 3, &np1, NULL) == NULL);
	nm = allan_taus(ALLAN_TAUS_OCTAVE, a, m, 64);
	ASSERT_INT(nm, 17);
	ASSERT_INT(check_against_per_tau(a, m, nm, 1, p1, &np1), 0);
	ASSERT_INT(check_against_per_tau(a, m, nm, 2, p2, &np2), 0);
	ASSERT_INT(np1, np2);
	ASSERT(memcmp(p1, p2, np1 * sizeof *p1) == 0);
	/* and the direct formulas at a short, a middle and the longest tau */
	for (size_t k = 0; k < np1; k += 8) {
		double ref = ref_dev(ALLAN_OADEV, y, NL, (long)p1[k].m);

		ASSERT_MSG(fabs(p1[k].dev - ref) <= 1e-10 * ref, "m=%zu: %.15g vs %.15g", p1[k].m,
			   p1[k].dev, ref);
	}
	nm = sizeof mixed / sizeof mixed[0];
	ASSERT_INT(check_against_per_tau(a, mixed, nm, 2, p1, &np1), 0);
	ASSERT_INT(np1, nm);
	allan_destroy(a);
	allan_destroy(b);
	free(y);
}

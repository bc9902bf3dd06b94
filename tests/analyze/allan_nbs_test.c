/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * allan_nbs_test.c - the NBS-14 / NIST SP 1065 reference data sets: every
 * deviation at every published tau, to the published digits, and the
 * "standard deviation of averaged data" row (the accuracy figure).
 *
 * The 1000-point set is regenerated here from its published generator
 * (Park-Miller LCG, seed 1234567890 as sample 0, y = n / (2^31 - 1)); the
 * 10-point set is typed in.  Published values: SP 1065 Table 31 / Riley's
 * test suite.
 */
#include "../test.h"
#include "../../analyze/allan.h"
#include "../../analyze/accuracy.h"
#include "../../analyze/edf.h"
#include "../../analyze/chisq.h"

#include <stdint.h>
#include <stdlib.h>

static double nbs1000[1000];

static void make_nbs1000(void)
{
	uint64_t n = 1234567890;

	for (int i = 0; i < 1000; i++) {
		nbs1000[i] = (double)n / 2147483647.0;
		n = (16807 * n) % 2147483647;
	}
}

static const double nbs10[9] = { 892, 809, 823, 798, 671, 644, 883, 903, 677 };

/*
 * |x - published| within one unit of the published last digit.  Half a
 * unit would be too strict for the tables themselves: at tau = 1 HDEV and
 * OHDEV are the same number (70.806073...) yet SP 1065 prints 70.80608 and
 * 70.80607, and HDEV(100) = 3.9108606e-02 is printed 3.910860e-02, so the
 * published last digit is sometimes truncated rather than rounded.
 */
static bool matches(double x, double pub, int digits)
{
	double unit = pow(10, floor(log10(fabs(pub))) - (digits - 1));

	return fabs(x - pub) <= unit * (1 + 1e-9);
}

struct row {
	enum allan_dev dev;
	double v[3];
};

static int check_rows(const double *y, size_t n, const size_t *m, int nm, const struct row *rows,
		      int nrows, int digits)
{
	struct dl_err err = DL_ERR_INIT;
	struct allan *a = allan_create(y, n, 1.0, &err);
	int bad = 0;

	if (!a) {
		printf("# %s\n", err.msg);
		return 1;
	}
	for (int r = 0; r < nrows; r++)
		for (int k = 0; k < nm; k++) {
			size_t nt;
			double d = allan_deviation(a, rows[r].dev, m[k], &nt);

			if (!matches(d, rows[r].v[k], digits)) {
				printf("# %s(m=%zu) = %.10g, published %.10g\n",
				       allan_dev_name(rows[r].dev), m[k], d, rows[r].v[k]);
				bad++;
			}
		}
	allan_destroy(a);
	return bad;
}

TEST(nbs1000_generator)
{
	make_nbs1000();
	ASSERT_NEAR(nbs1000[1] * 2147483647.0, 395529916, 1e-3);
	ASSERT_NEAR(nbs1000[2] * 2147483647.0, 1209410747, 1e-3);
	ASSERT_NEAR(nbs1000[3] * 2147483647.0, 633705974, 1e-3);
	ASSERT_NEAR(nbs1000[0], 0.5748904732, 5e-11);
}

TEST(nbs1000_all_deviations)
{
	static const size_t m[3] = { 1, 10, 100 };
	static const struct row rows[] = {
		{ ALLAN_ADEV, { 2.922319e-01, 9.965736e-02, 3.897804e-02 } },
		{ ALLAN_OADEV, { 2.922319e-01, 9.159953e-02, 3.241343e-02 } },
		{ ALLAN_MDEV, { 2.922319e-01, 6.172376e-02, 2.170921e-02 } },
		{ ALLAN_TDEV, { 1.687202e-01, 3.563623e-01, 1.253382e+00 } },
		{ ALLAN_HDEV, { 2.943883e-01, 1.052754e-01, 3.910860e-02 } },
		{ ALLAN_OHDEV, { 2.943883e-01, 9.581083e-02, 3.237638e-02 } },
		{ ALLAN_TOTDEV, { 2.922319e-01, 9.134743e-02, 3.406530e-02 } },
	};

	make_nbs1000();
	ASSERT_INT(check_rows(nbs1000, 1000, m, 3, rows, 7, 7), 0);
}

TEST(nbs1000_more_digits)
{
	static const size_t m[2] = { 10, 100 };
	static const struct row rows[] = {
		{ ALLAN_OADEV, { 9.1599534e-02, 3.2413430e-02 } },
	};
	static const size_t m100[1] = { 100 };
	static const struct row adev[] = { { ALLAN_ADEV, { 3.8978043e-02 } } };

	make_nbs1000();
	ASSERT_INT(check_rows(nbs1000, 1000, m, 2, rows, 1, 8), 0);
	ASSERT_INT(check_rows(nbs1000, 1000, m100, 1, adev, 1, 8), 0);
}

TEST(nbs10_all_deviations)
{
	static const size_t m[2] = { 1, 2 };
	static const struct row rows[] = {
		{ ALLAN_ADEV, { 91.22945, 115.8082 } },   { ALLAN_OADEV, { 91.22945, 85.95287 } },
		{ ALLAN_MDEV, { 91.22945, 74.78849 } },   { ALLAN_TDEV, { 52.67135, 86.35831 } },
		{ ALLAN_HDEV, { 70.80608, 116.7980 } },   { ALLAN_OHDEV, { 70.80607, 85.61487 } },
		{ ALLAN_TOTDEV, { 91.22945, 93.90379 } },
	};

	ASSERT_INT(check_rows(nbs10, 9, m, 2, rows, 7, 7), 0);
}

static double accuracy_at(const double *y, size_t n, double window)
{
	struct accuracy_opts o = { .window_s = window };
	struct accuracy_result r;
	struct dl_err err = DL_ERR_INIT;

	if (accuracy_compute(y, n, 1.0, &o, &r, &err))
		return NAN;
	return r.accuracy;
}

TEST(nbs_std_of_averaged_data)
{
	struct accuracy_opts o = { .window_s = 100 };
	struct accuracy_result r;
	struct dl_err err = DL_ERR_INIT;

	make_nbs1000();
	ASSERT(matches(accuracy_at(nbs1000, 1000, 1), 2.884664e-01, 7));
	ASSERT(matches(accuracy_at(nbs1000, 1000, 10), 9.296352e-02, 7));
	ASSERT(matches(accuracy_at(nbs1000, 1000, 100), 3.206656e-02, 7));
	ASSERT(matches(accuracy_at(nbs10, 9, 1), 100.9770, 7));
	ASSERT(matches(accuracy_at(nbs10, 9, 2), 102.6039, 7));
	/* the bias is the mean, 4.8977446e-01 / 788.8889 */
	ASSERT_INT(accuracy_compute(nbs1000, 1000, 1.0, &o, &r, &err), 0);
	ASSERT(matches(r.bias, 4.8977446e-01, 8));
	ASSERT_INT(r.n_windows, 10);
	/* 10 means: 9 dof, 1-sigma factors 0.8292 / 1.3527 */
	ASSERT_NEAR(r.lo / r.accuracy, 0.8292, 1e-4);
	ASSERT_NEAR(r.hi / r.accuracy, 1.3527, 1e-4);
	ASSERT_INT(accuracy_compute(nbs10, 9, 1.0, NULL, &r, &err), 0);
	ASSERT(matches(r.bias, 788.8889, 7));
}

TEST(nbs1000_phase_form)
{
	/* PHASE.DAT is x = [0, cumsum(y - mean)]; ours must be the same */
	struct dl_err err = DL_ERR_INIT;
	struct allan *a;
	const double *x;
	size_t len, first;
	long double acc = 0, mean = 0;
	double worst = 0;

	make_nbs1000();
	a = allan_create(nbs1000, 1000, 1.0, &err);
	ASSERT(a);
	x = allan_segment(a, 0, &len, &first);
	ASSERT_INT(len, 1001);
	ASSERT_INT(first, 0);
	for (int i = 0; i < 1000; i++)
		mean += nbs1000[i];
	mean /= 1000;
	for (int i = 0; i < 1000; i++) {
		acc += nbs1000[i] - mean;
		worst = fmax(worst, fabs(x[i + 1] - (double)acc));
	}
	ASSERT(x[0] == 0);
	allan_destroy(a);
	ASSERT(worst < 1e-13);
}

TEST(edf_worked_numbers)
{
	/* PHASE.DAT (N = 1001 phase points), white FM, OADEV: Stable32 and
	 * allantools give edf 782.03 at m = 1 and 9.55 at m = 128, intervals
	 * [2.85114e-01, 2.99910e-01] and [2.30463e-02, 3.70214e-02]. */
	struct dl_err err = DL_ERR_INIT;
	struct allan *a;
	size_t nt;
	double e1 = edf_greenhall(0, 2, 1, 1001, true, false);
	double e128 = edf_greenhall(0, 2, 128, 1001, true, false);
	double lo, hi, d;

	ASSERT_NEAR(e1, 782.03, 0.005);
	ASSERT_NEAR(e128, 9.55, 0.005);
	make_nbs1000();
	a = allan_create(nbs1000, 1000, 1.0, &err);
	ASSERT(a);
	ASSERT_REL(allan_edf(a, ALLAN_OADEV, 1, 0), e1, 1e-12);
	d = allan_deviation(a, ALLAN_OADEV, 1, &nt);
	chisq_dev_interval(d, e1, erf(M_SQRT1_2), &lo, &hi);
	ASSERT(matches(lo, 2.85114e-01, 6));
	ASSERT(matches(hi, 2.99910e-01, 6));
	d = allan_deviation(a, ALLAN_OADEV, 128, &nt);
	chisq_dev_interval(d, e128, erf(M_SQRT1_2), &lo, &hi);
	ASSERT(matches(lo, 2.30463e-02, 6));
	ASSERT(matches(hi, 3.70214e-02, 6));
	allan_destroy(a);
}

TEST(two_windows_advice)
{
	struct accuracy_result r = { .t_start_s = 0, .t_end_s = 301 };

	/* 301 s at 1 s: two windows of 150 s fit */
	ASSERT_NEAR(accuracy_two_windows(&r, 1), 150, 0);
	/* at 0.5 s: 150.5 s is still a whole number of samples */
	ASSERT_NEAR(accuracy_two_windows(&r, 0.5), 150.5, 1e-12);
	/* 3 s at 1 s: a window of one sample is no window */
	r.t_end_s = 3;
	ASSERT_NEAR(accuracy_two_windows(&r, 1), 0, 0);
	r.t_end_s = 4;
	ASSERT_NEAR(accuracy_two_windows(&r, 1), 2, 0);
}

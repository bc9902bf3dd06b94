/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * spectrum_test.c - the window sums against published values, the window
 * kernel against a direct DFT, Welch scaling (Parseval, on-bin tones),
 * streaming and gap handling, and the peak estimator on off-bin
 * sinusoids in noise with every window.
 */
#include "../test.h"
#include "../../analyze/peaks.h"
#include "../../analyze/spectrum.h"
#include "../../common/rng.h"

#include <complex.h>
#include <stdlib.h>

#define FS 2048.0

/* x[i] = sum of tones + gaussian noise (seeded). */
static double *make_signal(size_t n, const double *f, const double *a, int ntones, double noise,
			   uint64_t seed)
{
	double *x = malloc(n * sizeof(double));
	struct rng r;

	rng_seed(&r, seed);
	for (size_t i = 0; i < n; i++) {
		double t = (double)i / FS, v = noise * rng_gauss(&r);
		for (int k = 0; k < ntones; k++)
			v += a[k] * sin(2 * M_PI * f[k] * t + 0.7 * k + 0.3);
		x[i] = v;
	}
	return x;
}

static struct spec_plan *plan_for(enum win_type w, double fmax, double res)
{
	struct spec_config c;
	struct dl_err err = DL_ERR_INIT;

	spec_config_defaults(&c);
	c.sample_rate_Hz = FS;
	c.resolution_Hz = res;
	c.fmax_Hz = fmax;
	c.window = w;
	return spec_plan_create(&c, &err);
}

TEST(window_metrics_match_published_values)
{
	/* Heinzel et al. 2002 / MATLAB: NENBW in bins, coherent gain */
	static const struct {
		enum win_type t;
		double nenbw, cg;
	} ref[] = {
		{ WIN_RECT, 1.0, 1.0 },
		{ WIN_HANN, 1.5, 0.5 },
		{ WIN_HAMMING, 1.3628, 0.54 },
		{ WIN_BLACKMAN_HARRIS, 2.0044, 0.35875 },
		{ WIN_FLATTOP, 3.7702, 0.21557895 },
	};
	double w[4096];
	struct win_metrics m;

	for (size_t i = 0; i < sizeof(ref) / sizeof(ref[0]); i++) {
		win_fill(ref[i].t, w, 4096);
		win_metrics(w, 4096, &m);
		ASSERT_NEAR(m.nenbw_bins, ref[i].nenbw, 1e-4);
		ASSERT_NEAR(m.coherent_gain, ref[i].cg, 1e-9);
	}
	/* periodic Hann: w[0] = 0, w[N/2] = 1 */
	win_fill(WIN_HANN, w, 4096);
	ASSERT_NEAR(w[0], 0.0, 1e-15);
	ASSERT_NEAR(w[2048], 1.0, 1e-15);
}

TEST(window_kernel_equals_direct_dft)
{
	size_t n = 1000;
	double w[1000];

	for (int t = 0; t < WIN_NTYPES; t++) {
		win_fill((enum win_type)t, w, n);
		for (double nu = -3.0; nu <= 3.0; nu += 0.37) {
			double complex x = 0;
			for (size_t i = 0; i < n; i++)
				x += w[i] * cexp(-2 * M_PI * I * nu * (double)i / (double)n);
			ASSERT_NEAR(win_kernel((enum win_type)t, n, nu), cabs(x), 1e-9 * (double)n);
		}
	}
}

TEST(on_bin_tone_amplitude_and_psd_scaling)
{
	/* 100 Hz, on a line: peak spectrum reads the amplitude exactly */
	double f[] = { 100.0 }, a[] = { 2.5 };
	size_t n = 16 * 4096;
	double *x = make_signal(n, f, a, 1, 0.0, 1);
	struct spec_plan *p = plan_for(WIN_HANN, 800, 0.5);
	struct spec_acc *acc = spec_acc_create(p);
	double *pk = malloc(spec_plan_lines(p) * sizeof(double));
	double *rms = malloc(spec_plan_lines(p) * sizeof(double));
	double *psd = malloc(spec_plan_lines(p) * sizeof(double));

	spec_acc_feed(acc, x, n, 1);
	spec_acc_result(acc, SPEC_Q_PEAK, pk);
	spec_acc_result(acc, SPEC_Q_RMS, rms);
	spec_acc_result(acc, SPEC_Q_PSD, psd);
	ASSERT_INT(spec_acc_averages(acc), 31);
	ASSERT_INT(spec_plan_lines(p), 1601);
	ASSERT_NEAR(spec_plan_enbw_Hz(p), 0.75, 1e-12);
	ASSERT_REL(pk[200], 2.5, 1e-9);
	ASSERT_REL(rms[200], 2.5 / sqrt(2.0), 1e-9);
	/* on-bin: RMS^2 = PSD * ENBW */
	ASSERT_REL(psd[200] * spec_plan_enbw_Hz(p), rms[200] * rms[200], 1e-9);
	free(x);
	free(pk);
	free(rms);
	free(psd);
	spec_acc_destroy(acc);
	spec_plan_destroy(p);
}

TEST(parseval_psd_integral_equals_variance)
{
	double f[] = { 490.13, 570.37, 669.81 }, a[] = { 0.623, 1.976, 0.846 };
	size_t n = 60 * 2048;
	double *x = make_signal(n, f, a, 3, 0.3, 7);
	double mean = 0, var = 0;

	for (size_t i = 0; i < n; i++)
		mean += x[i];
	mean /= (double)n;
	for (size_t i = 0; i < n; i++)
		var += (x[i] - mean) * (x[i] - mean);
	var /= (double)n;
	for (int t = 0; t < WIN_NTYPES; t++) {
		struct spec_plan *p = plan_for((enum win_type)t, 0, 0.5);
		struct spec_acc *acc = spec_acc_create(p);
		size_t lines = spec_plan_lines(p);
		double *psd = malloc(lines * sizeof(double)), integral = 0;
		ASSERT_INT(lines, 2049);
		spec_acc_feed(acc, x, n, 1);
		spec_acc_result(acc, SPEC_Q_PSD, psd);
		for (size_t k = 0; k < lines; k++)
			integral += psd[k] * 0.5;
		printf("# %-15s PSD integral / variance - 1 = %+.2e\n", win_name((enum win_type)t),
		       integral / var - 1);
		ASSERT_MSG(fabs(integral / var - 1) < 0.005, "%s: integral %g variance %g",
			   win_name((enum win_type)t), integral, var);
		free(psd);
		spec_acc_destroy(acc);
		spec_plan_destroy(p);
	}
	free(x);
}

TEST(off_bin_sinusoids_in_noise_every_window)
{
	double f[] = { 490.13, 570.37, 669.81 }, a[] = { 0.623, 1.976, 0.846 };
	size_t n = 60 * 2048;
	double *x = make_signal(n, f, a, 3, 0.01, 3);

	for (int t = 0; t < WIN_NTYPES; t++) {
		struct spec_plan *p = plan_for((enum win_type)t, 800, 0.5);
		struct spec_acc *acc = spec_acc_create(p);
		size_t lines = spec_plan_lines(p);
		double *pk = malloc(lines * sizeof(double));
		struct dl_err err = DL_ERR_INIT;
		double ea = 0, ef = 0;
		spec_acc_feed(acc, x, n, 1);
		spec_acc_result(acc, SPEC_Q_PEAK, pk);
		for (int k = 0; k < 3; k++) {
			struct pk_estimate e;
			ASSERT(pk_estimate(pk, lines, 0.5, (enum win_type)t,
					   spec_plan_segment_length(p), f[k] - 5, f[k] + 5, &e,
					   &err) == 0);
			ASSERT_MSG(fabs(e.amplitude / a[k] - 1) < 0.005 &&
					   fabs(e.freq_Hz - f[k]) < 0.02,
				   "%s %g Hz: got %.6f Hz amplitude %.6f (want %g)",
				   win_name((enum win_type)t), f[k], e.freq_Hz, e.amplitude, a[k]);
			ea = fmax(ea, fabs(e.amplitude / a[k] - 1));
			ef = fmax(ef, fabs(e.freq_Hz - f[k]));
		}
		printf("# %-15s max amplitude error %.2e relative, max frequency error %.2e Hz\n",
		       win_name((enum win_type)t), ea, ef);
		free(pk);
		spec_acc_destroy(acc);
		spec_plan_destroy(p);
	}
	free(x);
}

TEST(hann_and_flattop_estimates_are_exact_without_noise)
{
	double f[] = { 490.25 }, a[] = { 1.0 }; /* half a bin off: -15 % raw */
	size_t n = 4 * 4096;
	double *x = make_signal(n, f, a, 1, 0.0, 1);
	enum win_type ws[] = { WIN_HANN, WIN_FLATTOP };

	for (int i = 0; i < 2; i++) {
		struct spec_plan *p = plan_for(ws[i], 800, 0.5);
		struct spec_acc *acc = spec_acc_create(p);
		double *pk = malloc(spec_plan_lines(p) * sizeof(double));
		struct pk_estimate e;
		struct dl_err err = DL_ERR_INIT;
		spec_acc_feed(acc, x, n, 1);
		spec_acc_result(acc, SPEC_Q_PEAK, pk);
		ASSERT(pk_estimate(pk, spec_plan_lines(p), 0.5, ws[i], 4096, 485, 495, &e, &err) ==
		       0);
		ASSERT_NEAR(e.amplitude, 1.0, 1e-5);
		ASSERT_NEAR(e.freq_Hz, 490.25, 1e-5);
		if (ws[i] == WIN_HANN) /* the raw line is 15 % low */
			ASSERT_NEAR(pk[980], 0.849, 0.002);
		free(pk);
		spec_acc_destroy(acc);
		spec_plan_destroy(p);
	}
	free(x);
}

TEST(streaming_in_chunks_equals_one_call)
{
	double f[] = { 570.37 }, a[] = { 1.0 };
	size_t n = 20000;
	double *x = make_signal(n, f, a, 1, 0.1, 5);
	struct spec_plan *p = plan_for(WIN_HANN, 800, 0.5);
	struct spec_acc *one = spec_acc_create(p), *many = spec_acc_create(p);
	size_t lines = spec_plan_lines(p), done = 0, step = 1;
	double *r1 = malloc(lines * sizeof(double)), *r2 = malloc(lines * sizeof(double));

	spec_acc_feed(one, x, n, 1);
	while (done < n) {
		size_t k = step < n - done ? step : n - done;
		spec_acc_feed(many, x + done, k, 1);
		done += k;
		step = step * 3 + 1;
	}
	spec_acc_result(one, SPEC_Q_PSD, r1);
	spec_acc_result(many, SPEC_Q_PSD, r2);
	ASSERT_INT(spec_acc_averages(one), (20000 - 4096) / 2048 + 1);
	ASSERT(memcmp(r1, r2, lines * sizeof(double)) == 0);
	free(x);
	free(r1);
	free(r2);
	spec_acc_destroy(one);
	spec_acc_destroy(many);
	spec_plan_destroy(p);
}

TEST(segments_touching_a_gap_are_skipped_and_counted)
{
	double f[] = { 100 }, a[] = { 1.0 };
	size_t n = 10 * 4096; /* 19 segments at 50 % overlap */
	double *x = make_signal(n, f, a, 1, 0.0, 1);
	struct spec_plan *p = plan_for(WIN_HANN, 800, 0.5);
	struct spec_acc *acc = spec_acc_create(p);
	double *pk = malloc(spec_plan_lines(p) * sizeof(double));

	x[5000] = NAN; /* in segments starting at 2048 and 4096 */
	spec_acc_feed(acc, x, n, 1);
	ASSERT_INT(spec_acc_averages(acc), 17);
	ASSERT_INT(spec_acc_skipped(acc), 2);
	spec_acc_result(acc, SPEC_Q_PEAK, pk);
	ASSERT_REL(pk[200], 1.0, 1e-9);
	free(x);
	free(pk);
	spec_acc_destroy(acc);
	spec_plan_destroy(p);
}

TEST(peak_hold_and_exponential_averaging)
{
	double f[] = { 100 }, a[] = { 1.0 };
	size_t n = 8 * 4096;
	double *x = make_signal(n, f, a, 1, 0.0, 1);
	struct spec_config c;
	struct dl_err err = DL_ERR_INIT;
	double pk[1601];

	/* amplitude doubles in the last segment only */
	for (size_t i = n - 4096; i < n; i++)
		x[i] *= 2;
	spec_config_defaults(&c);
	c.sample_rate_Hz = FS;
	c.overlap = 0;
	c.average = SPEC_AVG_PEAK_HOLD;
	struct spec_plan *p = spec_plan_create(&c, &err);
	struct spec_acc *acc = spec_acc_create(p);
	spec_acc_feed(acc, x, n, 1);
	spec_acc_result(acc, SPEC_Q_PEAK, pk);
	ASSERT_REL(pk[200], 2.0, 1e-9);
	spec_acc_destroy(acc);
	spec_plan_destroy(p);
	/* exponential, time constant 2: 1 1 1 1 1 1 1 4 -> (1 + 4)/2 in power */
	c.average = SPEC_AVG_EXPONENTIAL;
	c.exp_averages = 2;
	p = spec_plan_create(&c, &err);
	acc = spec_acc_create(p);
	spec_acc_feed(acc, x, n, 1);
	spec_acc_result(acc, SPEC_Q_PEAK, pk);
	ASSERT_REL(pk[200], sqrt(2.5), 1e-9);
	spec_acc_destroy(acc);
	spec_plan_destroy(p);
	free(x);
}

TEST(any_sample_rate_gives_the_asked_line_spacing)
{
	/* fs 2000 Hz at 0.5 Hz: 4000-point segments (not a power of two) */
	struct spec_config c;
	struct dl_err err = DL_ERR_INIT;
	struct spec_plan *p;

	spec_config_defaults(&c);
	c.sample_rate_Hz = 2000;
	p = spec_plan_create(&c, &err);
	ASSERT(p != NULL);
	ASSERT_INT(spec_plan_segment_length(p), 4000);
	ASSERT_INT(spec_plan_lines(p), 1601);
	spec_plan_destroy(p);
	c.sample_rate_Hz = 2000.3;
	ASSERT(spec_plan_create(&c, &err) == NULL);
	ASSERT(err.code == DL_EINVAL && strstr(err.msg, "does not divide"));
	c.sample_rate_Hz = 2048;
	c.overlap = 1.0;
	ASSERT(spec_plan_create(&c, &err) == NULL);
}

TEST(linear_detrend_removes_a_ramp)
{
	struct spec_config c;
	struct dl_err err = DL_ERR_INIT;
	double *x = malloc(8192 * sizeof(double)), pk[1601];

	for (int i = 0; i < 8192; i++)
		x[i] = 5.0 + 0.01 * i;
	spec_config_defaults(&c);
	c.sample_rate_Hz = FS;
	c.detrend = SPEC_DETREND_LINEAR;
	struct spec_plan *p = spec_plan_create(&c, &err);
	struct spec_acc *acc = spec_acc_create(p);
	spec_acc_feed(acc, x, 8192, 1);
	spec_acc_result(acc, SPEC_Q_PEAK, pk);
	for (int k = 0; k < 1601; k++)
		ASSERT_NEAR(pk[k], 0, 1e-9);
	spec_acc_destroy(acc);
	spec_plan_destroy(p);
	free(x);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * synth_test.c - the synthetic-data generators against closed forms: the
 * Allan deviation of each gyro noise term (IEEE Std 952 formulas), tone
 * amplitudes and phases, and independence from the caller's block size.
 */
#include "../test.h"
#include "../../sim/synth.h"

#include <stdlib.h>
#include <string.h>

/* Non-overlapping Allan deviation of y at m samples per cluster: the plain
 * textbook estimator, independent of analyze/. */
static double adev(const double *y, size_t n, size_t m)
{
	size_t k = n / m;
	double s = 0, prev = 0;
	for (size_t i = 0; i < k; i++) {
		double mean = 0;
		for (size_t j = 0; j < m; j++)
			mean += y[i * m + j];
		mean /= (double)m;
		if (i)
			s += (mean - prev) * (mean - prev);
		prev = mean;
	}
	return sqrt(s / (2.0 * (double)(k - 1)));
}

TEST(angle_random_walk)
{
	struct gyronoise_params p = { .arw_deg_rt_h = 0.00065 };
	size_t n = 1 << 18;
	double *y = malloc(n * sizeof(double));
	ASSERT(gyronoise_generate(&p, 1.0, 42, n, y, NULL) == 0);
	/* ADEV(tau) = N*60/sqrt(tau): 0.039 deg/h at 1 s, 0.0039 at 100 s */
	ASSERT_REL(adev(y, n, 1), 0.039, 0.01);
	ASSERT_REL(adev(y, n, 100), 0.0039, 0.06);
	free(y);
}

TEST(bias_instability_floor)
{
	struct gyronoise_params p = { .bias_instability_deg_h = 0.01 };
	size_t n = 1 << 18;
	double *y = malloc(n * sizeof(double));
	ASSERT(gyronoise_generate(&p, 1.0, 7, n, y, NULL) == 0);
	/* flicker: flat ADEV of 0.664 B */
	ASSERT_REL(adev(y, n, 16), 0.00664, 0.08);
	ASSERT_REL(adev(y, n, 256), 0.00664, 0.15);
	free(y);
}

TEST(rate_random_walk)
{
	struct gyronoise_params p = { .rrw_deg_h_rt_h = 0.06 };
	size_t n = 1 << 20;
	double *y = malloc(n * sizeof(double));
	ASSERT(gyronoise_generate(&p, 1.0, 3, n, y, NULL) == 0);
	/* ADEV = K/60 * sqrt(tau/3) with tau in s: 0.001*sqrt(1000/3) */
	ASSERT_REL(adev(y, n, 1000), 0.001 * sqrt(1000.0 / 3), 0.15);
	free(y);
}

TEST(quantization)
{
	/* Quantization errors are only random when the angle moves by more
	 * than a pulse between readings, so a white term of 2 arcsec/s runs
	 * under it; the two add in variance: ADEV^2 = (N*60)^2 + 3 Q^2. */
	struct gyronoise_params p = { .bias_deg_h = 10.3,
				      .arw_deg_rt_h = 2.0 / 60,
				      .quantization_arcsec = 0.5 };
	size_t n = 1 << 18;
	double *y = malloc(n * sizeof(double)), a1;
	ASSERT(gyronoise_generate(&p, 1.0, 5, n, y, NULL) == 0);
	a1 = adev(y, n, 1);
	ASSERT_REL(a1 * a1 - 4.0, 3 * 0.25, 0.1);
	/* the angle is preserved: quantized rates integrate to the truth
	 * within one pulse over the record */
	double sum = 0;
	for (size_t i = 0; i < n; i++)
		sum += y[i];
	struct gyronoise_params w = p;
	w.quantization_arcsec = 0;
	double *z = malloc(n * sizeof(double)), sz = 0;
	ASSERT(gyronoise_generate(&w, 1.0, 5, n, z, NULL) == 0);
	for (size_t i = 0; i < n; i++)
		sz += z[i];
	ASSERT_NEAR(sum, sz, 2 * sqrt(12) * 0.5);
	free(y);
	free(z);
}

static void table(struct chantab *t)
{
	memset(t, 0, sizeof(*t));
	t->sample_rate_Hz = 1000;
	t->rlg_rate_Hz = 1;
	t->n_points = 2;
	t->n_channels = 6;
	t->n_gyros = 1;
	for (int i = 0; i < 6; i++) {
		t->ch[i].index = i;
		t->ch[i].conversion = 1e-5;
		snprintf(t->ch[i].name, sizeof(t->ch[i].name), "%d%c", i / 3 + 1, "xyz"[i % 3]);
	}
	t->gyro[0].axis = 'z';
	t->gyro[0].scale_arcsec_per_count = 0.001;
	t->gyro[0].dither_Hz = 600;
}

TEST(tones_and_block_independence)
{
	struct chantab t;
	struct synth_scenario sc;
	struct dl_err err = DL_ERR_INIT;
	size_t n = 10000;
	int32_t *a = malloc(n * 6 * sizeof(int32_t)), *b = malloc(n * 6 * sizeof(int32_t));

	table(&t);
	scenario_defaults(&sc);
	sc.duration_s = 10;
	sc.noise_rms = 0;
	ASSERT(scenario_parse_tone(&sc.tone[sc.n_tones++], &t, "2y:123.456:0.75:60", &err) == 0);
	ASSERT(scenario_parse_tone(&sc.tone[sc.n_tones++], &t, "all:10:0.01", &err) == 0);
	struct synth *s1 = synth_create(&sc, &t, &err), *s2 = synth_create(&sc, &t, &err);
	ASSERT(s1 && s2);
	ASSERT_INT(synth_accel_block(s1, n, a), n);
	for (size_t done = 0; done < n;)
		done += synth_accel_block(s2, 1 + done % 777, b + done * 6);
	ASSERT(memcmp(a, b, n * 6 * sizeof(int32_t)) == 0);
	for (size_t r = 0; r < n; r += 997) {
		double tt = (double)r / 1000;
		double want = 0.75 * sin(2 * M_PI * 123.456 * tt + M_PI / 3) +
			      0.01 * sin(2 * M_PI * 10 * tt);
		ASSERT_NEAR(a[r * 6 + 4] * 1e-5, want, 0.5e-5 + 1e-12);
	}
	ASSERT_INT(synth_accel_block(s1, 10, a), 0); /* end of the run */
	synth_destroy(s1);
	synth_destroy(s2);
	free(a);
	free(b);
}

TEST(earth_rate_and_gaps)
{
	struct chantab t;
	struct synth_scenario sc;
	struct dl_err err = DL_ERR_INIT;
	int32_t c[100];
	uint8_t v[100];

	table(&t);
	scenario_defaults(&sc);
	sc.duration_s = 100;
	sc.latitude_deg = 30;
	sc.gyro[0] = (struct gyronoise_params){ 0 };
	ASSERT(scenario_parse_gap(&sc.gap[sc.n_gaps++], &t, "g1:10:5", &err) == 0);
	struct synth *s = synth_create(&sc, &t, &err);
	ASSERT(synth_rlg(s, c, v, &err) == 0);
	long long sum = 0;
	for (int i = 0; i < 100; i++)
		sum += c[i];
	/* z up: 15.041067 sin(30 deg) deg/h = 7.5205 arcsec/s -> 7520.5 counts/s */
	ASSERT_NEAR((double)sum / 100, 7520.5335, 0.02);
	for (int i = 0; i < 100; i++)
		ASSERT_INT(v[i], i < 10 || i >= 15);
	synth_destroy(s);
}

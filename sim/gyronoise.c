/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyronoise.c - the five-term RLG error model as a time series (see
 * gyronoise.h for the coefficient definitions).
 *
 * Each term is generated from its own stream of the seeded generator, so
 * switching one term on or off leaves the others' realisations unchanged.
 * Flicker (bias instability) uses Kasdin & Walter's fractional integration
 * (1 - z^-1)^(-1/2) of white noise, applied by FFT convolution over the
 * whole record: its one-sided PSD is Q/(pi f) for f << 1/tau0, so an
 * innovation variance Q = B^2 gives h_-1 = B^2/pi and the Allan floor
 * sqrt(2 ln 2 h_-1) = 0.664 B.
 */
#include "gyronoise.h"
#include "../common/rng.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SQRT_HOUR 60.0 /* sqrt(3600 s) */

static uint64_t term_seed(uint64_t seed, int term)
{
	return seed * 0x9e3779b97f4a7c15ULL + (uint64_t)term * 0xd1b54a32d192ed03ULL + 1;
}

/* Adds Kasdin flicker with innovation sigma `b` to rate[0..n). */
static int add_flicker(double *rate, size_t n, double b, uint64_t seed, struct dl_err *err)
{
	size_t len = 1, nc;
	double *x, *h;
	fftw_complex *X, *H;
	fftw_plan px, ph, pinv;
	struct rng r;

	while (len < 2 * n)
		len <<= 1;
	nc = len / 2 + 1;
	x = fftw_alloc_real(len);
	h = fftw_alloc_real(len);
	X = fftw_alloc_complex(nc);
	H = fftw_alloc_complex(nc);
	if (!x || !h || !X || !H) {
		fftw_free(x);
		fftw_free(h);
		fftw_free(X);
		fftw_free(H);
		return dl_fail(err, DL_ENOMEM, "flicker noise: cannot allocate %zu points", len);
	}
	px = fftw_plan_dft_r2c_1d((int)len, x, X, FFTW_ESTIMATE);
	ph = fftw_plan_dft_r2c_1d((int)len, h, H, FFTW_ESTIMATE);
	pinv = fftw_plan_dft_c2r_1d((int)len, X, x, FFTW_ESTIMATE);
	memset(x, 0, len * sizeof(double));
	memset(h, 0, len * sizeof(double));
	rng_seed(&r, seed);
	for (size_t i = 0; i < n; i++)
		x[i] = b * rng_gauss(&r);
	/* h_0 = 1, h_k = h_{k-1} (k - 1 + alpha/2) / k with alpha = 1 */
	h[0] = 1.0;
	for (size_t k = 1; k < n; k++)
		h[k] = h[k - 1] * ((double)k - 0.5) / (double)k;
	fftw_execute(px);
	fftw_execute(ph);
	for (size_t i = 0; i < nc; i++) {
		double re = X[i][0] * H[i][0] - X[i][1] * H[i][1];
		double im = X[i][0] * H[i][1] + X[i][1] * H[i][0];
		X[i][0] = re / (double)len;
		X[i][1] = im / (double)len;
	}
	fftw_execute(pinv);
	for (size_t i = 0; i < n; i++)
		rate[i] += x[i];
	fftw_destroy_plan(px);
	fftw_destroy_plan(ph);
	fftw_destroy_plan(pinv);
	fftw_free(x);
	fftw_free(h);
	fftw_free(X);
	fftw_free(H);
	return 0;
}

/* Quantizes the integrated angle to pulses of size S = sqrt(12) Q, as a
 * pulse counter does; the rate is then pulses x S / tau0. */
static void quantize(double *rate, size_t n, double q_arcsec, double tau0, uint64_t seed)
{
	double pulse = sqrt(12.0) * q_arcsec, angle;
	double prev;
	struct rng r;

	rng_seed(&r, seed);
	angle = rng_uniform(&r) * pulse; /* random initial phase */
	prev = floor(angle / pulse);
	for (size_t i = 0; i < n; i++) {
		double now;
		angle += rate[i] * tau0; /* deg/h x s = arcsec */
		now = floor(angle / pulse);
		rate[i] = (now - prev) * pulse / tau0;
		prev = now;
	}
}

int gyronoise_generate(const struct gyronoise_params *p, double tau0, uint64_t seed, size_t n,
		       double *rate, struct dl_err *err)
{
	struct rng r;
	double sigma_w, k_step, walk = 0;

	if (!(tau0 > 0))
		return dl_fail(err, DL_EUSAGE, "gyro noise: sample interval must be positive");
	if (p->quantization_arcsec < 0 || p->arw_deg_rt_h < 0 || p->bias_instability_deg_h < 0 ||
	    p->rrw_deg_h_rt_h < 0)
		return dl_fail(err, DL_EUSAGE, "gyro noise: coefficients must not be negative");
	/* ARW N: ADEV(tau) = N*60/sqrt(tau s) deg/h, so white samples of
	 * interval tau0 have sigma N*60/sqrt(tau0).  RRW K: the rate walks
	 * with steps of K/60 * sqrt(tau0) deg/h. */
	sigma_w = p->arw_deg_rt_h * SQRT_HOUR / sqrt(tau0);
	k_step = p->rrw_deg_h_rt_h / SQRT_HOUR * sqrt(tau0);
	rng_seed(&r, term_seed(seed, 1));
	for (size_t i = 0; i < n; i++)
		rate[i] = p->bias_deg_h + sigma_w * rng_gauss(&r);
	if (k_step > 0) {
		rng_seed(&r, term_seed(seed, 2));
		for (size_t i = 0; i < n; i++) {
			walk += k_step * rng_gauss(&r);
			rate[i] += walk;
		}
	}
	if (p->ramp_deg_h_h != 0)
		for (size_t i = 0; i < n; i++)
			rate[i] += p->ramp_deg_h_h * ((double)i + 0.5) * tau0 / 3600.0;
	if (p->bias_instability_deg_h > 0 &&
	    add_flicker(rate, n, p->bias_instability_deg_h, term_seed(seed, 3), err) < 0)
		return err ? err->code : DL_ENOMEM;
	if (p->quantization_arcsec > 0)
		quantize(rate, n, p->quantization_arcsec, tau0, term_seed(seed, 4));
	return 0;
}

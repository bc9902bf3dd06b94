/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * noiseid.h - gyro noise identification.
 *
 * Two jobs: (1) the power-law noise type alpha at one tau, by the lag-1
 * autocorrelation method of Riley & Greenhall (2004), which the EDF of
 * each Allan point needs; (2) the IEEE Std 952/647 five-term gyro model
 * sigma^2(tau) = 3Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 +
 * R^2 tau^2/2, read both from the slopes of an ADEV curve and by a
 * weighted non-negative least-squares fit of all five terms.
 *
 * Units (rate in deg/h, tau in s): Q arcsec, N (ARW) deg/sqrt(h), B (bias
 * instability) deg/h, K (RRW) deg/h/sqrt(h), R (ramp) deg/h/h.
 */
#ifndef DL_NOISEID_H
#define DL_NOISEID_H

#include "allan.h"

/* Scratch memory for noiseid_alpha, reused across calls (one per thread).
 * Start zeroed; release with noiseid_work_release. */
struct noiseid_work {
	double *v;
	size_t cap;
};
void noiseid_work_release(struct noiseid_work *w);

/*
 * alpha (2 white PM ... -4) of the rate averaged over m samples, from the
 * lag-1 autocorrelation of the m-averages, differencing at most dmax
 * times.  Needs at least 32 averages.  `w` may be NULL.  Returns 0 /
 * DL_EINVAL when there are too few.
 */
int noiseid_alpha(const struct allan *a, size_t m, int dmax, int *alpha, struct noiseid_work *w,
		  struct dl_err *err);

enum noise_term { NOISE_Q, NOISE_ARW, NOISE_BI, NOISE_RRW, NOISE_RAMP, NOISE_NTERMS };

/* "quantization", ... and the unit of each coefficient. */
const char *noiseid_term_name(enum noise_term t);
const char *noiseid_term_unit(enum noise_term t);

/* ADEV (rate unit deg/h) of one term with coefficient c at tau (s). */
double noiseid_term_adev(enum noise_term t, double c, double tau);

struct noise_model {
	double coef[NOISE_NTERMS];     /* NAN: not seen (slope reading) */
	double sigma[NOISE_NTERMS];    /* 1-sigma uncertainty, NAN if unknown */
	double tau_read[NOISE_NTERMS]; /* slope reading: tau it was read at */
};

/*
 * Slope reading: for each term, the taus where the local log-log slope of
 * the curve is within 1/8 of the term's slope (-1, -1/2, 0, +1/2, +1) and
 * the EDF is at least 10; the coefficient is the fixed-slope line through
 * those points, weighted by EDF.  Bias instability is the minimum of the
 * curve / 0.664 where the curve turns up significantly after it (a later
 * point's lower confidence bound above the minimum).  Terms with fewer than
 * two such points (no floor) are NAN.  pts must be an ADEV-type curve (ADEV or OADEV).
 */
void noiseid_read_slopes(const struct allan_point *pts, size_t n, struct noise_model *out);

/*
 * Least-squares fit of the five-term model to the Allan variance, each
 * point weighted by its EDF (var(sigma^2) = 2 sigma^4 / edf), with all
 * coefficients >= 0 (exact NNLS over the 32 active sets).  sigma[] is the
 * formal uncertainty from the weighted normal equations.  Returns 0 /
 * DL_EINVAL with fewer than 2 points.
 */
int noiseid_fit(const struct allan_point *pts, size_t n, struct noise_model *out,
		struct dl_err *err);

#endif

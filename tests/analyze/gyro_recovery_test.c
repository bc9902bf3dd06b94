/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyro_recovery_test.c - synthetic gyro data with known angle random walk,
 * bias instability and rate random walk (sim/gyronoise.h): the five-term
 * fit and the slope reading must recover them within their statistical
 * uncertainty.
 *
 * Tolerance and why: a coefficient scales as sigma(tau), and an Allan
 * variance with nu equivalent degrees of freedom is sigma^2 chi2(nu)/nu,
 * so one point determines a coefficient to a relative standard
 * uncertainty 1/sqrt(2 nu) if its term makes all of the variance there,
 * and 1/(f sqrt(2 nu)) if it makes a fraction f.  The uncertainty of a
 * term is that figure at its best tau (nu: Greenhall EDF for the term's
 * noise type; f: from the true model).  We allow 3.5 such uncertainties
 * plus 2 % for model mismatch; the fit, which uses all taus, is usually
 * well inside.  The slope reading ignores the other terms, so it is also
 * allowed their share at the tau it read: sqrt(total / term) - 1 from the
 * true model (for bias instability read at the curve's minimum this is
 * ~15 %, the known upward bias of min/0.664).  With 2^20 s of data this is ~2 % for ARW, ~15 % for bias
 * instability and ~60 % for RRW: a 12-day record pins RRW down no better.
 * Record: 2^20 s at 1 Hz; N = 0.0003 deg/sqrt(h), B = 0.003 deg/h,
 * K = 0.002 deg/h/sqrt(h), bias 10 deg/h: ARW dominates below ~80 s, the
 * flicker floor from there to ~10^4 s, RRW above.
 */
#include "../test.h"
#include "../../analyze/allan.h"
#include "../../analyze/noiseid.h"
#include "../../sim/gyronoise.h"

#include <stdlib.h>

#define NS (1u << 20)

static const struct gyronoise_params truth = {
	.bias_deg_h = 10,
	.arw_deg_rt_h = 0.0003,
	.bias_instability_deg_h = 0.003,
	.rrw_deg_h_rt_h = 0.002,
};

static double model_var(int term, double tau)
{
	static const double *const c[3] = { &truth.arw_deg_rt_h, &truth.bias_instability_deg_h,
					    &truth.rrw_deg_h_rt_h };
	double v = noiseid_term_adev(term, *c[term - NOISE_ARW], tau);

	return v * v;
}

/* relative standard uncertainty of a term's coefficient: the best over
 * octave taus of 1 / (f sqrt(2 edf)) */
static double rel_unc(const struct allan *a, const size_t *m, size_t nm, int term, int alpha)
{
	double best = INFINITY;

	for (size_t i = 0; i < nm; i++) {
		double tau = (double)m[i], tot = 0, f, e, u;

		for (int t = NOISE_ARW; t <= NOISE_RRW; t++)
			tot += model_var(t, tau);
		f = model_var(term, tau) / tot;
		e = allan_edf(a, ALLAN_OADEV, m[i], alpha);
		u = 1.0 / (f * sqrt(2.0 * e));
		if (e > 0 && u < best)
			best = u;
	}
	return best;
}

static void check_seed(uint64_t seed, int *bad)
{
	struct dl_err err = DL_ERR_INIT;
	double *y = malloc(NS * sizeof *y);
	struct allan *a;
	size_t m[32], nm, np;
	struct allan_point p[32];
	struct allan_opts o = { 0, 2, false };
	struct noise_model fit, sl;
	/* term, its noise type alpha, true value */
	struct {
		int term, alpha;
		double v;
	} t[3] = {
		{ NOISE_ARW, 0, truth.arw_deg_rt_h },
		{ NOISE_BI, -1, truth.bias_instability_deg_h },
		{ NOISE_RRW, -2, truth.rrw_deg_h_rt_h },
	};

	if (gyronoise_generate(&truth, 1.0, seed, NS, y, &err)) {
		printf("# %s\n", err.msg);
		++*bad;
		free(y);
		return;
	}
	a = allan_create(y, NS, 1.0, &err);
	nm = allan_taus(ALLAN_TAUS_OCTAVE, a, m, 32);
	allan_compute(a, ALLAN_OADEV, m, nm, &o, p, &np, &err);
	noiseid_fit(p, np, &fit, &err);
	noiseid_read_slopes(p, np, &sl);
	for (int k = 0; k < 3; k++) {
		double tol = 3.5 * rel_unc(a, m, nm, t[k].term, t[k].alpha) + 0.02;
		double ef = fit.coef[t[k].term] / t[k].v - 1;
		double es = sl.coef[t[k].term] / t[k].v - 1;

		printf("# seed %llu %s: fit %.5g (%+.1f %%) slopes %.5g (%+.1f %%) "
		       "true %.5g, tolerance %.1f %%\n",
		       (unsigned long long)seed, noiseid_term_name(t[k].term), fit.coef[t[k].term],
		       100 * ef, sl.coef[t[k].term], 100 * es, t[k].v, 100 * tol);
		if (!(fabs(ef) <= tol))
			++*bad;
		/* slope reading: RRW only shows at the last octave or two */
		if (t[k].term != NOISE_RRW) {
			double tr = sl.tau_read[t[k].term], tot = 0;

			for (int q = NOISE_ARW; q <= NOISE_RRW; q++)
				tot += model_var(q, tr);
			if (!(fabs(es) <= tol + sqrt(tot / model_var(t[k].term, tr)) - 1))
				++*bad;
		}
	}
	/* no quantization was put in: the fit may give it only the ~1 % of the
	 * tau = 1 s variance that the white part of discrete Kasdin flicker
	 * adds there (below 0.15 of ARW in deviation, 2.25 % in variance) */
	printf("# seed %llu quantization %.3g arcsec, ramp %.3g deg/h/h\n",
	       (unsigned long long)seed, fit.coef[NOISE_Q], fit.coef[NOISE_RAMP]);
	if (!(noiseid_term_adev(NOISE_Q, fit.coef[NOISE_Q], 1) <
	      0.15 * noiseid_term_adev(NOISE_ARW, truth.arw_deg_rt_h, 1)))
		++*bad;
	allan_destroy(a);
	free(y);
}

TEST(recovers_arw_bias_instability_rrw)
{
	int bad = 0;

	for (uint64_t seed = 1; seed <= 3; seed++)
		check_seed(seed, &bad);
	ASSERT_INT(bad, 0);
}

TEST(term_adev_conventions)
{
	/* IEEE 952 readings: N at tau = 1 h on the -1/2 line, K at tau = 3 h
	 * on the +1/2 line, B floor 0.664 B, Q at sqrt(3) s, R at sqrt(2) h */
	ASSERT_REL(noiseid_term_adev(NOISE_ARW, 0.001, 3600), 0.001, 1e-12);
	ASSERT_REL(noiseid_term_adev(NOISE_RRW, 0.002, 3 * 3600), 0.002, 1e-12);
	ASSERT_REL(noiseid_term_adev(NOISE_BI, 1, 1e5), 0.6642824703, 1e-9);
	ASSERT_REL(noiseid_term_adev(NOISE_Q, 0.5, sqrt(3)), 0.5, 1e-12);
	ASSERT_REL(noiseid_term_adev(NOISE_RAMP, 0.1, 3600 * sqrt(2)), 0.1, 1e-12);
}

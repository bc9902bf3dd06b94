/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyronoise.h - synthetic RLG rate errors with the five IEEE Std 952/647
 * noise terms, for synthetic runs and for tests of the Allan analysis.
 *
 * Coefficients are in the units the gyro community quotes them in, and the
 * generated series is a rate in deg/h sampled every tau0 seconds:
 *   quantization Q   arcsec          ADEV = sqrt(3) Q / tau
 *   angle random walk N  deg/sqrt(h) ADEV = N / sqrt(tau)  (tau in h)
 *   bias instability B   deg/h       ADEV floor = 0.664 B  (flicker, Kasdin)
 *   rate random walk K   deg/h/sqrt(h) ADEV = K sqrt(tau/3) (tau in h)
 *   rate ramp R          deg/h/h     ADEV = R tau / sqrt(2) (tau in h)
 * plus a constant bias (deg/h).  Quantization is applied to the integrated
 * angle, as a pulse counter does, so it is exact, not an approximation.
 */
#ifndef DL_GYRONOISE_H
#define DL_GYRONOISE_H

#include <stddef.h>
#include <stdint.h>
#include "../common/dl.h"
#include "../formats/scenario.h" /* struct gyronoise_params */

/*
 * Fills rate[0..n) with a realisation (deg/h, mean over each tau0 interval)
 * from the given seed.  Returns 0 / on error a DL_E* code.
 */
int gyronoise_generate(const struct gyronoise_params *p, double tau0, uint64_t seed, size_t n,
		       double *rate, struct dl_err *err);

#endif

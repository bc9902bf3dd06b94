/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * rng.h - seeded pseudo-random numbers for synthetic data.
 *
 * xoshiro256** (Blackman & Vigna) seeded through splitmix64: fast, good
 * statistics, and identical output on every machine for the same seed,
 * which is what makes `ditherlab synth --seed N` byte-reproducible.
 */
#ifndef DL_RNG_H
#define DL_RNG_H

#include <stdint.h>

struct rng {
	uint64_t s[4];
	double spare;
	int has_spare;
};

void rng_seed(struct rng *r, uint64_t seed);
uint64_t rng_u64(struct rng *r);
/* Uniform in [0, 1). */
double rng_uniform(struct rng *r);
/* Standard normal (Marsaglia polar method). */
double rng_gauss(struct rng *r);

#endif

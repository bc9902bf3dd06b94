/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * byteshuffle_test.c - the 4-byte shuffle against its definition (byte b
 * of element i at b * n + i, as HDF5's H5Z_FILTER_SHUFFLE lays it out),
 * and unshuffle as its inverse, at sizes that exercise the 16-element
 * vector blocks, their tails and sizes below one block.
 */
#include "../test.h"
#include "../../common/byteshuffle.h"
#include "../../common/rng.h"

#include <stdlib.h>

static const size_t sizes[] = { 0, 1, 3, 15, 16, 17, 31, 32, 33, 100, 49157 };

TEST(shuffle_matches_definition)
{
	struct rng rng;
	rng_seed(&rng, 7);
	for (size_t t = 0; t < sizeof(sizes) / sizeof(sizes[0]); t++) {
		size_t n = sizes[t];
		uint8_t *in = malloc(4 * n + 1), *out = malloc(4 * n + 1);
		for (size_t i = 0; i < 4 * n; i++)
			in[i] = (uint8_t)rng_u64(&rng);
		shuffle4(in, n, out);
		size_t bad = 0;
		for (size_t i = 0; i < n; i++)
			for (size_t b = 0; b < 4; b++)
				bad += out[b * n + i] != in[4 * i + b];
		ASSERT(bad == 0);
		free(in);
		free(out);
	}
}

TEST(unshuffle_inverts_shuffle)
{
	struct rng rng;
	rng_seed(&rng, 8);
	for (size_t t = 0; t < sizeof(sizes) / sizeof(sizes[0]); t++) {
		size_t n = sizes[t];
		int32_t *v = malloc(4 * n + 4), *back = malloc(4 * n + 4);
		uint8_t *planes = malloc(4 * n + 1), *bytes = malloc(4 * n + 1);
		for (size_t i = 0; i < n; i++) {
			v[i] = (int32_t)(uint32_t)rng_u64(&rng);
			uint32_t u = (uint32_t)v[i]; /* little-endian bytes */
			for (int b = 0; b < 4; b++)
				bytes[4 * i + b] = (uint8_t)(u >> (8 * b));
		}
		shuffle4(bytes, n, planes);
		unshuffle4_le32(planes, n, back);
		size_t bad = 0;
		for (size_t i = 0; i < n; i++)
			bad += back[i] != v[i];
		ASSERT(bad == 0);
		free(v);
		free(back);
		free(planes);
		free(bytes);
	}
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * byteshuffle.h - HDF5's shuffle filter for 4-byte elements, both ways.
 *
 * The run file's samples are int32 chunks stored shuffle-then-deflate:
 * byte b of element i goes to plane b, position i.  The writer shuffles
 * every chunk before deflate and the readers unshuffle after inflate, so
 * at hundreds of MB per run these two loops are worth doing 16 elements
 * at a time (SSE2, on every x86-64); elsewhere they fall back to plain
 * loops with the same results.
 */
#ifndef DL_BYTESHUFFLE_H
#define DL_BYTESHUFFLE_H

#include <stddef.h>
#include <stdint.h>

/* n 4-byte elements at in (4n bytes) to 4 planes of n bytes at out. */
void shuffle4(const uint8_t *in, size_t n, uint8_t *out);

/* 4 planes of n bytes at in back to n little-endian int32 values. */
void unshuffle4_le32(const uint8_t *in, size_t n, int32_t *out);

#endif

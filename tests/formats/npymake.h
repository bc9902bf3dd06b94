/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * npymake.h - small .npy files made in memory for the tests of the .npy
 * parser (tests/formats/npy_test.c) and of the gyro series built from it
 * (tests/analyze/gyro_series_test.c).
 */
#ifndef DL_NPYMAKE_H
#define DL_NPYMAKE_H

#include <stdio.h>
#include <string.h>

/* A .npy v1.0 file of dtype descr (e.g. "<f8"), shape (rows, cols), the
 * header padded to 64 bytes as NumPy does, into buf; returns its size. */
static inline size_t make_npy(unsigned char *buf, const char *descr, int rows, int cols,
			      const void *data, size_t bytes)
{
	char hdr[128];
	int hl = snprintf(hdr, sizeof hdr,
			  "{'descr': '%s', 'fortran_order': False, "
			  "'shape': (%d, %d), }",
			  descr, rows, cols);

	while ((10 + hl + 1) % 64)
		hdr[hl++] = ' ';
	hdr[hl++] = '\n';
	memcpy(buf, "\x93NUMPY\x01\x00", 8);
	buf[8] = hl & 0xff;
	buf[9] = hl >> 8;
	memcpy(buf + 10, hdr, hl);
	memcpy(buf + 10 + hl, data, bytes);
	return 10 + hl + bytes;
}

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * npy_test.c - the .npy parser (formats/npy.h): header fields, the bounds
 * on the shape, and values of every dtype read as double columns, from a
 * buffer and from a file descriptor, in pieces.
 */
#include "../test.h"
#include "../../formats/npy.h"
#include "npymake.h"

#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

static int count_chunks(void *user, size_t r0, size_t nr, struct dl_err *err)
{
	size_t *rows = user;
	*rows += nr;
	return 0;
}

static int parse(const unsigned char *buf, size_t len, struct npy_header *h, struct dl_err *err)
{
	return npy_header_parse(buf, len, len, "a.npy", 64, h, err);
}

TEST(header_and_columns)
{
	unsigned char buf[512];
	double d[6] = { 1, 2, NAN, 4, 5, 6 }, c0[3], c1[3], *col[2] = { c0, c1 };
	int16_t k[2] = { 7, -8 };
	struct npy_header h;
	struct dl_err err = DL_ERR_INIT;
	size_t len = make_npy(buf, "<f8", 3, 2, d, sizeof d), rows = 0;
	struct npy_src src = { buf, -1, len, "a.npy" };

	ASSERT_INT(parse(buf, len, &h, &err), 0);
	ASSERT(h.type == 'f' && h.size == 8 && h.rows == 3 && h.cols == 2);
	ASSERT_INT(h.data_off, 128); /* 10 bytes and the dict, padded to 64 */
	ASSERT_INT(npy_read_columns(&src, &h, col, count_chunks, &rows, &err), 0);
	ASSERT_INT(rows, 3);
	ASSERT_NEAR(c0[2], 5, 0);
	ASSERT(isnan(c0[1]));
	ASSERT_NEAR(c1[2], 6, 0);
	len = make_npy(buf, "<i2", 2, 1, k, sizeof k);
	src.len = len;
	ASSERT_INT(parse(buf, len, &h, &err), 0);
	ASSERT_INT(npy_read_columns(&src, &h, col, count_chunks, &rows, &err), 0);
	ASSERT_NEAR(c0[1], -8, 0);
}

TEST(bad_headers)
{
	unsigned char buf[512];
	double d[6] = { 0 };
	struct npy_header h;
	struct dl_err err = DL_ERR_INIT;
	size_t len = make_npy(buf, "<f8", 3, 2, d, sizeof d);

	ASSERT_INT(npy_header_parse(buf, len, len - 8, "a.npy", 64, &h, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "shorter than its shape"));
	ASSERT_INT(npy_header_parse(buf, len, len, "a.npy", 1, &h, &err), DL_EINVAL);
	ASSERT_STR(err.msg, "a.npy: .npy shape (3, 2) must be (N,) or (N, k) with k <= 1");
	len = make_npy(buf, ">f8", 3, 2, d, sizeof d);
	ASSERT_INT(parse(buf, len, &h, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "dtype"));
	ASSERT_INT(parse((const unsigned char *)"NUMPY", 5, &h, &err), DL_EINVAL);
	ASSERT_STR(err.msg, "a.npy: not a .npy file");
	memcpy(buf, "\x93NUMPY\x04\x00", 8);
	ASSERT_INT(parse(buf, len, &h, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "version 4"));
}

/* 300 000 rows of float64 (2.4 MB): several pieces, read in place by pread. */
TEST(file_in_pieces)
{
	size_t n = 300000, len, rows = 0;
	double *d = malloc(n * sizeof(double)), *c = malloc(n * sizeof(double));
	unsigned char *buf = malloc(n * sizeof(double) + 128);
	const char *path = test_path("big.npy");
	struct npy_header h;
	struct dl_err err = DL_ERR_INIT;
	FILE *f;

	for (size_t i = 0; i < n; i++)
		d[i] = (double)i / 3;
	len = make_npy(buf, "<f8", (int)n, 1, d, n * sizeof(double));
	f = fopen(path, "wb");
	fwrite(buf, 1, len, f);
	fclose(f);
	struct npy_src src = { NULL, open(path, O_RDONLY), len, path };
	ASSERT(src.fd >= 0);
	ASSERT_INT(npy_header_parse(buf, 128, len, path, 64, &h, &err), 0);
	ASSERT_INT(npy_read_columns(&src, &h, &c, count_chunks, &rows, &err), 0);
	ASSERT_INT(rows, n);
	ASSERT(!memcmp(c, d, n * sizeof(double)));
	close(src.fd);
	free(d);
	free(c);
	free(buf);
}

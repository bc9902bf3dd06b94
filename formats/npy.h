/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * npy.h - NumPy .npy arrays (format versions 1-3), as engineers export gyro
 * series from Python: a 1-D array of N values or a 2-D C-order array of N
 * rows and k columns, little-endian float32/64 or int16/32/64.  The parser
 * reads the header and then the values as double columns, in pieces, from
 * a buffer in memory or from a file descriptor (pread, no copy of the whole
 * file); what the values mean is analyze/gyroseries.h's business.
 */
#ifndef DL_NPY_H
#define DL_NPY_H

#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"

struct npy_header {
	char type; /* 'f' or 'i' */
	int size;  /* bytes per value */
	size_t rows, cols;
	size_t data_off;
};

/*
 * Where the bytes of a .npy come from: a buffer in memory, or a file read
 * with pread straight into the columns (no copy of the whole file in
 * memory, no page faults on a mapping: 80 MB of float64 load at the speed
 * of the page cache).
 */
struct npy_src {
	const unsigned char *buf; /* or NULL: read from fd */
	int fd;
	size_t len;       /* bytes in all */
	const char *name; /* for messages */
};

/* n bytes at offset off of the source into dst.  Returns 0 / DL_EIO. */
int npy_read(const struct npy_src *src, size_t off, void *dst, size_t n, struct dl_err *err);

/*
 * Parses the header in the first len bytes b of a .npy of `total` bytes:
 * a supported dtype, C order, shape (N,) or (N, k) with 1 <= k <=
 * max_cols, and N rows that the file's bytes hold.  Returns 0 / on error
 * DL_EINVAL with detail.
 */
int npy_header_parse(const unsigned char *b, size_t len, size_t total, const char *name,
		     size_t max_cols, struct npy_header *h, struct dl_err *err);

/* Called after rows [r0, r0 + nr) of every column are filled (still in
 * cache).  Returns 0 to go on, or a DL_E* code that ends the read. */
typedef int (*npy_chunk_fn)(void *user, size_t r0, size_t nr, struct dl_err *err);

/* Reads all h->rows values of each of the h->cols columns into col[c]
 * (h->rows doubles each), calling fn after every piece of about 1 MiB.
 * Returns 0 / on error a DL_E* code. */
int npy_read_columns(const struct npy_src *src, const struct npy_header *h, double *const *col,
		     npy_chunk_fn fn, void *user, struct dl_err *err);

#endif

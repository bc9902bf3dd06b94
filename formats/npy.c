/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * npy.c - reader of NumPy .npy arrays (formats/npy.h).  The header is a
 * Python dict literal; only the three keys NumPy writes are looked at, and
 * the shape is bounded against the bytes really there before a caller
 * allocates from it.  Values are converted from little-endian int16/32/64
 * or float32/64 to double in 1 MiB pieces.
 */
#include "npy.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/*
 * The dimensions of a .npy 'shape' tuple at s ("(100,)", "(100, 3)",
 * "(2, 3, 4)", "()"): up to max of them into dims.  Returns how many the
 * tuple has (so a caller sees a 3-D array as 3, not as its first two), or
 * -1 if it is not a tuple of integers.
 */
static int npy_shape(const char *s, unsigned long long *dims, int max)
{
	int n = 0;

	while (*s == ' ')
		s++;
	if (*s++ != '(')
		return -1;
	for (;;) {
		char *end;
		unsigned long long v;

		while (*s == ' ')
			s++;
		if (*s == ')')
			return n;
		if (!isdigit((unsigned char)*s))
			return -1;
		v = strtoull(s, &end, 10);
		if (n < max)
			dims[n] = v;
		n++;
		s = end;
		while (*s == ' ')
			s++;
		if (*s == ',')
			s++;
		else if (*s != ')')
			return -1;
	}
}

/* The shape tuple as written in the header, for messages. */
static const char *npy_shape_text(const char *sh, char *buf, size_t n)
{
	size_t k = 0;

	if (!sh)
		return "(missing)";
	for (sh += 8; *sh == ' '; sh++)
		;
	while (k + 1 < n && *sh && *sh != ')')
		buf[k++] = *sh++;
	if (k + 1 < n && *sh == ')')
		buf[k++] = ')';
	buf[k] = 0;
	return buf;
}

int npy_header_parse(const unsigned char *b, size_t len, size_t total, const char *name,
		     size_t max_cols, struct npy_header *h, struct dl_err *err)
{
	size_t hl, off;
	char dict[4096], *d, *sh, shape[64];
	unsigned long long r = 0, c = 1, dims[3];
	int n;

	if (len < 10 || memcmp(b, "\x93NUMPY", 6))
		return dl_fail(err, DL_EINVAL, "%s: not a .npy file", name);
	if (b[6] == 1) {
		hl = b[8] | (size_t)b[9] << 8;
		off = 10;
	} else if (b[6] == 2 || b[6] == 3) {
		if (len < 12)
			return dl_fail(err, DL_EINVAL, "%s: truncated .npy header", name);
		hl = b[8] | (size_t)b[9] << 8 | (size_t)b[10] << 16 | (size_t)b[11] << 24;
		off = 12;
	} else {
		return dl_fail(err, DL_EINVAL, "%s: .npy version %d is not supported", name, b[6]);
	}
	if (hl >= sizeof dict || off + hl > len)
		return dl_fail(err, DL_EINVAL, "%s: .npy header is truncated or too long", name);
	memcpy(dict, b + off, hl);
	dict[hl] = 0;
	h->data_off = off + hl;
	d = strstr(dict, "'descr':");
	if (!d || sscanf(d + 8, " '%*[<|]%c%d'", &h->type, &h->size) != 2 ||
	    !((h->type == 'f' && (h->size == 4 || h->size == 8)) ||
	      (h->type == 'i' && (h->size == 2 || h->size == 4 || h->size == 8))))
		return dl_fail(err, DL_EINVAL,
			       "%s: .npy dtype must be little-endian "
			       "float32/64 or int16/32/64",
			       name);
	if (!strstr(dict, "'fortran_order': False"))
		return dl_fail(err, DL_EINVAL, "%s: Fortran-order .npy is not supported", name);
	sh = strstr(dict, "'shape':");
	n = sh ? npy_shape(sh + 8, dims, 3) : -1;
	if (n < 1 || n > 2 || dims[0] == 0 || (n == 2 && (dims[1] == 0 || dims[1] > max_cols)))
		return dl_fail(err, DL_EINVAL,
			       "%s: .npy shape %s must be (N,) or (N, k) "
			       "with k <= %zu",
			       name, npy_shape_text(sh, shape, sizeof shape), max_cols);
	r = dims[0];
	c = n == 2 ? dims[1] : 1;
	h->rows = r;
	h->cols = c;
	if (r > (total - h->data_off) / c / h->size)
		return dl_fail(err, DL_EINVAL,
			       "%s: .npy data is shorter than its "
			       "shape (%llu x %llu)",
			       name, r, c);
	return 0;
}

static double npy_value(const unsigned char *p, const struct npy_header *h)
{
	if (h->type == 'f') {
		if (h->size == 8) {
			double v;
			memcpy(&v, p, 8);
			return v;
		}
		float v;
		memcpy(&v, p, 4);
		return v;
	}
	if (h->size == 2) {
		int16_t v;
		memcpy(&v, p, 2);
		return v;
	}
	if (h->size == 4) {
		int32_t v;
		memcpy(&v, p, 4);
		return v;
	}
	int64_t v;
	memcpy(&v, p, 8);
	return (double)v;
}

int npy_read(const struct npy_src *src, size_t off, void *dst, size_t n, struct dl_err *err)
{
	if (src->buf) {
		memcpy(dst, src->buf + off, n);
		return 0;
	}
	while (n) {
		ssize_t got = pread(src->fd, dst, n, (off_t)off);
		if (got <= 0)
			return dl_fail(err, DL_EIO, "%s: read error at byte %zu%s%s", src->name,
				       off, got < 0 ? ": " : " (the file shrank)",
				       got < 0 ? strerror(errno) : "");
		dst = (unsigned char *)dst + got;
		off += (size_t)got;
		n -= (size_t)got;
	}
	return 0;
}

/* Converts rows [r0, r0 + nr) of raw little-endian values into the columns. */
static void npy_convert(const struct npy_header *h, const unsigned char *raw, size_t r0, size_t nr,
			double *const *col)
{
	for (size_t i = 0; i < nr; i++)
		for (size_t c = 0; c < h->cols; c++)
			col[c][r0 + i] = npy_value(raw + (i * h->cols + c) * h->size, h);
}

/* float64 of one column is read in place, anything else through a
 * buffer of whole rows. */
int npy_read_columns(const struct npy_src *src, const struct npy_header *h, double *const *col,
		     npy_chunk_fn fn, void *user, struct dl_err *err)
{
	size_t row = h->cols * (size_t)h->size, chunk = (1u << 20) / row;
	bool in_place = h->type == 'f' && h->size == 8 && h->cols == 1; /* the common case */
	unsigned char *raw = in_place ? NULL : dl_malloc(chunk * row);
	int rc = 0;

	for (size_t r = 0; r < h->rows && !rc; r += chunk) {
		size_t nr = h->rows - r < chunk ? h->rows - r : chunk;
		rc = npy_read(src, h->data_off + r * row, in_place ? (void *)(col[0] + r) : raw,
			      nr * row, err);
		if (rc)
			break;
		if (!in_place)
			npy_convert(h, raw, r, nr, col);
		rc = fn(user, r, nr, err);
	}
	free(raw);
	return rc;
}

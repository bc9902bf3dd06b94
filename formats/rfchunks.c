/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * rfchunks.c - raw chunk reads of /accel/counts and their thread-safe
 * decoding (inflate with libdeflate, unshuffle, little-endian int32); see
 * rfchunks.h.
 */
#include "rfchunks.h"
#include "../common/byteshuffle.h"
#include "../common/dl.h"

#include <hdf5.h>
#include <stdlib.h>
#include <string.h>
#include <libdeflate.h>

struct rfc {
	hid_t file, dset;
	struct rfc_layout l; /* filter pipeline: [shuffle,] deflate */
};

/* Checks the filter pipeline: (shuffle, deflate) or (deflate). */
static bool filters_ok(hid_t dcpl, struct rfc *c)
{
	int n = H5Pget_nfilters(dcpl);
	unsigned flags, cd[8];
	size_t ncd;
	H5Z_filter_t f[2];

	if (n < 1 || n > 2)
		return false;
	for (int i = 0; i < n; i++) {
		ncd = 8;
		f[i] = H5Pget_filter2(dcpl, (unsigned)i, &flags, &ncd, cd, 0, NULL, NULL);
	}
	c->l.shuffle = n == 2;
	c->l.deflate_index = n - 1;
	return (n == 1 || f[0] == H5Z_FILTER_SHUFFLE) && f[n - 1] == H5Z_FILTER_DEFLATE;
}

static bool layout_ok(struct rfc *c)
{
	hid_t type = H5Dget_type(c->dset), dcpl = H5Dget_create_plist(c->dset);
	hid_t sp = H5Dget_space(c->dset);
	hsize_t chunk[2], dims[2];
	bool ok = H5Tequal(type, H5T_STD_I32LE) > 0 && H5Sget_simple_extent_ndims(sp) == 2 &&
		  H5Pget_layout(dcpl) == H5D_CHUNKED && H5Pget_chunk(dcpl, 2, chunk) == 2 &&
		  filters_ok(dcpl, c);

	if (ok) {
		H5Sget_simple_extent_dims(sp, dims, NULL);
		ok = chunk[1] == dims[1] && chunk[0] > 0 && dims[1] > 0;
		c->l.chunk_rows = (size_t)chunk[0];
		c->l.channels = (int)dims[1];
	}
	H5Sclose(sp);
	H5Pclose(dcpl);
	H5Tclose(type);
	return ok;
}

struct rfc *rfc_open(const char *path)
{
	struct rfc *c = dl_calloc(1, sizeof(*c));

	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
	c->file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
	c->dset = c->file >= 0 ? H5Dopen2(c->file, "/accel/counts", H5P_DEFAULT) : -1;
	if (c->dset < 0 || !layout_ok(c)) {
		rfc_close(c);
		return NULL;
	}
	return c;
}

void rfc_close(struct rfc *c)
{
	if (!c)
		return;
	if (c->dset >= 0)
		H5Dclose(c->dset);
	if (c->file >= 0)
		H5Fclose(c->file);
	free(c);
}

size_t rfc_chunk_rows(const struct rfc *c)
{
	return c->l.chunk_rows;
}
int rfc_channels(const struct rfc *c)
{
	return c->l.channels;
}

int rfc_read(struct rfc *c, int64_t chunk, struct rfc_raw *raw)
{
	hsize_t off[2] = { (hsize_t)chunk * c->l.chunk_rows, 0 }, n = 0;

	if (H5Dget_chunk_storage_size(c->dset, off, &n) < 0 || n == 0)
		return -1;
	if (n > raw->cap) {
		raw->buf = dl_realloc(raw->buf, (size_t)n);
		raw->cap = (size_t)n;
	}
	if (H5Dread_chunk(c->dset, H5P_DEFAULT, off, &raw->filter_mask, raw->buf) < 0)
		return -1;
	raw->size = (size_t)n;
	return 0;
}

int rfc_scratch_init(struct rfc_scratch *s, size_t chunk_rows, int channels)
{
	s->size = chunk_rows * (size_t)channels * 4;
	s->buf = malloc(s->size ? s->size : 1);
	s->inflater = libdeflate_alloc_decompressor();
	if (!s->buf || !s->inflater) {
		rfc_scratch_release(s);
		return -1;
	}
	return 0;
}

void rfc_scratch_release(struct rfc_scratch *s)
{
	free(s->buf);
	if (s->inflater)
		libdeflate_free_decompressor(s->inflater);
	s->buf = NULL;
	s->inflater = NULL;
}

int rfc_decode(const struct rfc *c, const struct rfc_raw *raw, int32_t *rows,
	       struct rfc_scratch *scratch)
{
	return rfc_decode_layout(&c->l, raw, rows, scratch);
}

int rfc_decode_layout(const struct rfc_layout *l, const struct rfc_raw *raw, int32_t *rows,
		      struct rfc_scratch *scratch)
{
	size_t nv = l->chunk_rows * (size_t)l->channels, nb = nv * 4, out = 0;
	const unsigned char *bytes = raw->buf;
	bool inflate_it = !(raw->filter_mask & (1u << l->deflate_index));
	bool unshuffle = l->shuffle && !(raw->filter_mask & 1u);

	if (inflate_it) {
		if (nb > scratch->size ||
		    libdeflate_zlib_decompress(scratch->inflater, bytes, raw->size, scratch->buf,
					       nb, &out) != LIBDEFLATE_SUCCESS ||
		    out != nb)
			return -1;
		bytes = scratch->buf;
	} else if (raw->size != nb) {
		return -1;
	}
	if (unshuffle) {
		unshuffle4_le32(bytes, nv, rows);
		return 0;
	}
	for (size_t i = 0; i < nv; i++)
		rows[i] = (int32_t)((uint32_t)bytes[4 * i] | (uint32_t)bytes[4 * i + 1] << 8 |
				    (uint32_t)bytes[4 * i + 2] << 16 |
				    (uint32_t)bytes[4 * i + 3] << 24);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * h5attr.c - scalar HDF5 attribute helpers (see h5attr.h).
 *
 * Files come from outside, so nothing about an attribute is assumed: it is
 * read only when its dataspace holds exactly one element and its type class
 * is the one asked for.  An attribute written as an array, a compound, or a
 * string of an unexpected length would otherwise overflow the caller's
 * buffer (H5Aread writes every element it has).  Datasets likewise: type
 * class and rank are checked before anything is read, and an extent is
 * believed only when the bytes stored could hold it.
 */
#include "h5attr.h"
#include "../common/dl.h"
#include "../common/outfile.h"

#include <libdeflate.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* longest string attribute read (a command line, a file path) */
#define H5A_MAX_STR (1u << 20)

hid_t h5a_string_type(size_t size)
{
	hid_t t = H5Tcopy(H5T_C_S1);

	H5Tset_size(t, size);
	H5Tset_strpad(t, H5T_STR_NULLTERM);
	return t;
}

int h5a_write(hid_t loc, const char *name, hid_t type, const void *value)
{
	hid_t sp = H5Screate(H5S_SCALAR), a;
	int rc = -1;

	a = H5Acreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
	if (a >= 0) {
		rc = H5Awrite(a, type, value) < 0 ? -1 : 0;
		H5Aclose(a);
	}
	H5Sclose(sp);
	return rc;
}

int h5a_write_str(hid_t loc, const char *name, const char *value)
{
	hid_t t = h5a_string_type(strlen(value) + 1);
	int rc = h5a_write(loc, name, t, value);

	H5Tclose(t);
	return rc;
}

int h5a_write_f64(hid_t loc, const char *name, double value)
{
	return h5a_write(loc, name, H5T_NATIVE_DOUBLE, &value);
}

int h5a_write_i64(hid_t loc, const char *name, int64_t value)
{
	return h5a_write(loc, name, H5T_NATIVE_INT64, &value);
}

/* Opens attribute `name` if it exists and holds exactly one element.
 * Returns the attribute (>= 0), H5A_MISSING or H5A_BAD. */
static hid_t open_single(hid_t loc, const char *name)
{
	hid_t a, sp;
	hssize_t n;

	if (H5Aexists(loc, name) <= 0)
		return H5A_MISSING;
	if ((a = H5Aopen(loc, name, H5P_DEFAULT)) < 0)
		return H5A_BAD;
	sp = H5Aget_space(a);
	n = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
	if (sp >= 0)
		H5Sclose(sp);
	if (n != 1) {
		H5Aclose(a);
		return H5A_BAD;
	}
	return a;
}

int h5a_read(hid_t loc, const char *name, hid_t mtype, void *out)
{
	hid_t a = open_single(loc, name), t;
	H5T_class_t c;
	int rc = H5A_BAD;

	if (a < 0)
		return (int)a;
	t = H5Aget_type(a);
	c = H5Tget_class(t);
	if ((c == H5T_INTEGER || c == H5T_FLOAT) && H5Aread(a, mtype, out) >= 0)
		rc = H5A_OK;
	H5Tclose(t);
	H5Aclose(a);
	return rc;
}

/* A variable-length string: HDF5 allocates it, we copy and free it.  The
 * memory type takes the file's character set (h5py writes UTF-8), as HDF5
 * converts no string between sets. */
static int read_vlen_str(hid_t a, H5T_cset_t cset, char *buf, size_t n)
{
	hid_t mt = H5Tcopy(H5T_C_S1);
	char *s = NULL;
	int rc = H5A_BAD;

	H5Tset_size(mt, H5T_VARIABLE);
	H5Tset_cset(mt, cset);
	if (H5Aread(a, mt, &s) >= 0) {
		if (s)
			dl_strlcpy(buf, s, n);
		rc = H5A_OK;
	}
	if (s)
		H5free_memory(s);
	H5Tclose(mt);
	return rc;
}

/* A fixed-length string of any padding, converted to NUL-terminated. */
static int read_fixed_str(hid_t a, H5T_cset_t cset, size_t sz, char *buf, size_t n)
{
	char *tmp;
	hid_t mt;
	int rc = H5A_BAD;

	if (sz == 0 || sz > H5A_MAX_STR)
		return H5A_BAD;
	tmp = dl_calloc(sz + 1, 1);
	mt = h5a_string_type(sz + 1);
	H5Tset_cset(mt, cset);
	if (H5Aread(a, mt, tmp) >= 0) {
		tmp[sz] = '\0';
		dl_strlcpy(buf, tmp, n);
		rc = H5A_OK;
	}
	H5Tclose(mt);
	free(tmp);
	return rc;
}

int h5a_read_str(hid_t loc, const char *name, char *buf, size_t n)
{
	hid_t a, t;
	int rc = H5A_BAD;

	buf[0] = '\0';
	if ((a = open_single(loc, name)) < 0)
		return (int)a;
	t = H5Aget_type(a);
	if (H5Tget_class(t) == H5T_STRING) {
		H5T_cset_t cs = H5Tget_cset(t);
		rc = H5Tis_variable_str(t) > 0 ? read_vlen_str(a, cs, buf, n)
					       : read_fixed_str(a, cs, H5Tget_size(t), buf, n);
	}
	H5Tclose(t);
	H5Aclose(a);
	if (rc != H5A_OK)
		buf[0] = '\0';
	return rc;
}

/* ------------------------------------------------------------ datasets */

static const char *class_name(H5T_class_t c, size_t size, bool is_signed, char *buf, size_t n)
{
	switch (c) {
	case H5T_INTEGER: snprintf(buf, n, "%sint%zu", is_signed ? "" : "u", 8 * size); return buf;
	case H5T_FLOAT: snprintf(buf, n, "float%zu", 8 * size); return buf;
	case H5T_STRING: return "string";
	case H5T_COMPOUND: return "compound";
	default: return "other";
	}
}

/* Whether the element type of d is the one wanted; else says why. */
/* Whether every member of compound type t lies inside it.  HDF5 1.10
 * decodes member offsets without that check and its conversion then
 * copies from outside the buffer (a use after free odsfile_fuzz found);
 * a member that overlaps its record's end is refused before any read. */
static bool members_inside(hid_t t)
{
	size_t size = H5Tget_size(t);
	int nm = H5Tget_nmembers(t);

	if (nm < 1)
		return false;
	for (int m = 0; m < nm; m++) {
		hid_t mt = H5Tget_member_type(t, (unsigned)m);
		size_t off = H5Tget_member_offset(t, (unsigned)m),
		       ms = mt >= 0 ? H5Tget_size(mt) : 0;
		bool nested = mt >= 0 && H5Tget_class(mt) == H5T_COMPOUND;
		bool in = mt >= 0 && ms > 0 && off <= size && ms <= size - off &&
			  (!nested || members_inside(mt));
		if (mt >= 0)
			H5Tclose(mt);
		if (!in)
			return false;
	}
	return true;
}

static bool type_ok(hid_t d, const char *path, const struct h5d_want *w, char *why, size_t n)
{
	hid_t t = H5Dget_type(d);
	H5T_class_t c = H5Tget_class(t);
	size_t sz = H5Tget_size(t);
	bool is_signed = c == H5T_INTEGER && H5Tget_sign(t) == H5T_SGN_2, ok;
	char got[32], want[32];

	ok = c == w->cls && (!w->size || sz == w->size) &&
	     (c != H5T_INTEGER || w->sign == 0 || (w->sign < 0) == is_signed);
	if (ok && c == H5T_COMPOUND && !members_inside(t)) {
		H5Tclose(t);
		snprintf(why, n, "%s: compound type with a member outside its %zu-byte record",
			 path, sz);
		return false;
	}
	H5Tclose(t);
	if (!ok)
		snprintf(why, n, "%s: type is %s, expected %s", path,
			 class_name(c, sz, is_signed, got, sizeof(got)),
			 class_name(w->cls, w->size, w->sign < 0, want, sizeof(want)));
	return ok;
}

hid_t h5d_open_checked(hid_t loc, const char *path, const struct h5d_want *w, hsize_t dims[2],
		       char *why, size_t n)
{
	hid_t d, sp;
	int r;

	dims[0] = dims[1] = 0;
	if (H5Lexists(loc, path, H5P_DEFAULT) <= 0 || (d = H5Dopen2(loc, path, H5P_DEFAULT)) < 0) {
		snprintf(why, n, "%s: required dataset is missing", path);
		return -1;
	}
	if (!type_ok(d, path, w, why, n)) {
		H5Dclose(d);
		return -1;
	}
	sp = H5Dget_space(d);
	r = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
	if (r == w->rank && r > 0)
		H5Sget_simple_extent_dims(sp, dims, NULL);
	if (sp >= 0)
		H5Sclose(sp);
	if (r != w->rank) {
		snprintf(why, n, "%s: has %d dimensions, expected %d", path, r, w->rank);
		H5Dclose(d);
		return -1;
	}
	return d;
}

/* A compact dataset keeps its data in the object header: HDF5 1.10 copies
 * the extent's bytes from it without checking that they are there (an
 * over-read the spectrum fuzz target found), so they must be. */
static bool compact_short(hid_t d, double bytes)
{
	hid_t dcpl = H5Dget_create_plist(d);
	bool compact = dcpl >= 0 && H5Pget_layout(dcpl) == H5D_COMPACT;

	if (dcpl >= 0)
		H5Pclose(dcpl);
	return compact && (double)H5Dget_storage_size(d) < bytes;
}

/* HDF5 1.10 copies a chunk out at its full size even when its filters
 * gave back fewer bytes (a damaged deflate stream), reading past the end
 * of its own buffer (found by tests/fuzz/specfile_fuzz).  So before a
 * filtered dataset is read, every stored chunk is inflated here and must
 * come to exactly one chunk: shuffle keeps the size, deflate must give it,
 * any other filter is refused.  Only for datasets small enough to read
 * twice; the large accelerometer counts are decoded and checked by
 * rfchunks.c. */
static int chunk_filters(hid_t dcpl, const char *path, int *deflate_at, char *why, size_t n)
{
	int nf = H5Pget_nfilters(dcpl);

	*deflate_at = -1;
	for (int i = 0; i < nf; i++) {
		unsigned flags, cd[8];
		size_t ncd = 8;
		char name[64] = "";
		H5Z_filter_t id = H5Pget_filter2(dcpl, (unsigned)i, &flags, &ncd, cd, sizeof name,
						 name, NULL);

		if (id == H5Z_FILTER_DEFLATE)
			*deflate_at = i;
		else if (id != H5Z_FILTER_SHUFFLE) {
			snprintf(why, n,
				 "%s: filter %d (%s) is not supported (only shuffle and deflate)",
				 path, (int)id, name[0] ? name : "unnamed");
			return -1;
		}
	}
	return 0;
}

static int chunk_sound(hid_t d, hsize_t i, bool filtered, int deflate_at, size_t chunk_bytes,
		       void *raw, void *out, struct libdeflate_decompressor *dec)
{
	hsize_t off[H5S_MAX_RANK], size = 0;
	unsigned mask = 0;
	uint32_t fmask = 0;
	haddr_t addr;
	size_t got = 0;
	hid_t sp = H5Dget_space(d);
	herr_t info = H5Dget_chunk_info(d, sp, i, off, &mask, &addr, &size);

	H5Sclose(sp);
	if (info < 0 || size > chunk_bytes + chunk_bytes / 16 + 1024)
		return -1;
	/* Unfiltered, a chunk is stored whole: HDF5 1.10 reads what the index
	 * says is stored and copies a whole chunk out of it (an over-read
	 * specfile_fuzz found with a 31-byte chunk of 136). */
	if (!filtered)
		return size == chunk_bytes ? 0 : -1;
	if (H5Dread_chunk(d, H5P_DEFAULT, off, &fmask, raw) < 0)
		return -1;
	if (deflate_at < 0 || (fmask & (1u << deflate_at)))
		return size == chunk_bytes ? 0 : -1;
	if (libdeflate_zlib_decompress(dec, raw, (size_t)size, out, chunk_bytes, &got) !=
	    LIBDEFLATE_SUCCESS)
		return -1;
	return got == chunk_bytes ? 0 : -1;
}

static int chunks_sound(hid_t d, const char *path, char *why, size_t n)
{
	hid_t dcpl = H5Dget_create_plist(d), t, sp;
	hsize_t cdims[H5S_MAX_RANK], nchunks = 0;
	size_t chunk_bytes;
	int rank, deflate_at, rc = 0;
	bool filtered;
	void *raw, *out;
	struct libdeflate_decompressor *dec;

	if (dcpl < 0 || H5Pget_layout(dcpl) != H5D_CHUNKED) {
		if (dcpl >= 0)
			H5Pclose(dcpl);
		return 0;
	}
	rank = H5Pget_chunk(dcpl, H5S_MAX_RANK, cdims);
	filtered = H5Pget_nfilters(dcpl) > 0;
	rc = chunk_filters(dcpl, path, &deflate_at, why, n);
	H5Pclose(dcpl);
	if (rc < 0 || rank < 1)
		return rc;
	t = H5Dget_type(d);
	chunk_bytes = H5Tget_size(t);
	H5Tclose(t);
	for (int i = 0; i < rank; i++)
		chunk_bytes *= (size_t)cdims[i];
	if (chunk_bytes > (64u << 20))
		return 0;
	sp = H5Dget_space(d);
	rc = H5Dget_num_chunks(d, sp, &nchunks) < 0 || chunk_bytes == 0 ? -1 : 0;
	H5Sclose(sp);
	if (rc < 0) {
		snprintf(why, n, "%s: its chunk index cannot be read (damaged)", path);
		return -1;
	}
	raw = dl_malloc(chunk_bytes + chunk_bytes / 16 + 1024);
	out = dl_malloc(chunk_bytes);
	dec = libdeflate_alloc_decompressor();
	for (hsize_t i = 0; i < nchunks && rc == 0 && dec; i++)
		if (chunk_sound(d, i, filtered, deflate_at, chunk_bytes, raw, out, dec) < 0) {
			snprintf(why, n,
				 "%s: chunk %llu is damaged (it does not hold one whole chunk)",
				 path, (unsigned long long)i);
			rc = -1;
		}
	if (dec)
		libdeflate_free_decompressor(dec);
	free(raw);
	free(out);
	return rc;
}

int h5d_plausible(hid_t d, const char *path, const hsize_t *dims, int rank, char *why, size_t n)
{
	hid_t t = H5Dget_type(d);
	double bytes = (double)H5Tget_size(t), held;

	H5Tclose(t);
	for (int i = 0; i < rank; i++)
		bytes *= (double)dims[i];
	held = (double)H5Dget_storage_size(d) * H5D_MAX_RATIO + H5D_SLACK_BYTES;
	if (compact_short(d, bytes)) {
		snprintf(why, n,
			 "%s: compact data of %llu bytes is shorter than its extent needs (%.0f)",
			 path, (unsigned long long)H5Dget_storage_size(d), bytes);
		return -1;
	}
	if (bytes <= held)
		return bytes <= 256.0 * 1024 * 1024 ? chunks_sound(d, path, why, n) : 0;
	if (rank == 2)
		snprintf(why, n,
			 "%s: extent %llux%llu is more than the file holds (%llu bytes stored)",
			 path, (unsigned long long)dims[0], (unsigned long long)dims[1],
			 (unsigned long long)H5Dget_storage_size(d));
	else
		snprintf(why, n, "%s: extent %llu is more than the file holds (%llu bytes stored)",
			 path, (unsigned long long)(rank ? dims[0] : 1),
			 (unsigned long long)H5Dget_storage_size(d));
	return -1;
}

void h5t_terminate_strings(hid_t mtype, void *buf, size_t nrec)
{
	size_t size = H5Tget_size(mtype);
	int nm = H5Tget_class(mtype) == H5T_COMPOUND ? H5Tget_nmembers(mtype) : 0;

	for (int m = 0; m < nm; m++) {
		hid_t t = H5Tget_member_type(mtype, (unsigned)m);
		size_t at = H5Tget_member_offset(mtype, (unsigned)m), len = H5Tget_size(t);

		if (H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) == 0 && len > 0)
			for (size_t i = 0; i < nrec; i++)
				((char *)buf)[i * size + at + len - 1] = '\0';
		H5Tclose(t);
	}
}

int h5d_read_rows(hid_t d, hid_t mtype, hsize_t first, hsize_t n, void *out)
{
	hid_t fsp = H5Dget_space(d), msp;
	herr_t rc = -1;

	if (fsp < 0)
		return -1;
	if (H5Sselect_hyperslab(fsp, H5S_SELECT_SET, &first, NULL, &n, NULL) >= 0) {
		msp = H5Screate_simple(1, &n, NULL);
		rc = H5Dread(d, mtype, msp, fsp, H5P_DEFAULT, out);
		H5Sclose(msp);
	}
	H5Sclose(fsp);
	if (rc >= 0)
		h5t_terminate_strings(mtype, out, (size_t)n);
	return rc < 0 ? -1 : 0;
}

/* ------------------------------------------------------------ outputs */

hid_t h5f_create_output(struct outfile *of, const char *path, bool force, hid_t fcpl, hid_t fapl,
			struct dl_err *err)
{
	hid_t f;

	if (outfile_begin(of, path, force, err))
		return -1;
	/* exclusive: never through a symlink planted at the name */
	if ((f = H5Fcreate(of->tmp_path, H5F_ACC_EXCL, fcpl, fapl)) < 0) {
		outfile_abort(of);
		dl_fail(err, DL_EIO, "%s: cannot create the HDF5 file", path);
	}
	return f;
}

int h5f_close_output(struct outfile *of, hid_t file, int rc, struct dl_err *err)
{
	if (H5Fclose(file) < 0 && !rc)
		rc = dl_fail(err, DL_EIO, "%s: writing the file failed", of->final_path);
	if (rc) {
		outfile_abort(of);
		return rc;
	}
	return outfile_commit(of, err);
}

/* ------------------------------------------------------------ compound types */

static hid_t member_type(const struct h5t_member *m, bool *owned)
{
	hsize_t three = 3;

	*owned = m->kind == H5T_M_V3 || m->kind == H5T_M_STR;
	switch (m->kind) {
	case H5T_M_I32: return H5T_NATIVE_INT32;
	case H5T_M_I64: return H5T_NATIVE_INT64;
	case H5T_M_U64: return H5T_NATIVE_UINT64;
	case H5T_M_U8: return H5T_NATIVE_UINT8;
	case H5T_M_F64: return H5T_NATIVE_DOUBLE;
	case H5T_M_V3: return H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, &three);
	case H5T_M_STR: break;
	}
	return h5a_string_type(m->size);
}

/* The compound type of a struct of the given size, members in table order. */
hid_t h5t_compound(size_t size, const struct h5t_member *m, size_t n)
{
	hid_t t = H5Tcreate(H5T_COMPOUND, size);

	for (size_t i = 0; i < n; i++) {
		bool owned;
		hid_t mt = member_type(&m[i], &owned);
		H5Tinsert(t, m[i].name, m[i].off, mt);
		if (owned)
			H5Tclose(mt);
	}
	return t;
}

/* ------------------------------------------------------------ tables */

int h5a_read_fields(hid_t loc, const char *where, const struct h5a_field *a, size_t n,
		    bool required, void *base, char *why, size_t wn)
{
	for (size_t i = 0; i < n; i++) {
		char *p = (char *)base + a[i].off;
		int rc = a[i].kind == H5A_STR ? h5a_read_str(loc, a[i].name, p, a[i].size)
					      : h5a_read(loc, a[i].name,
							 a[i].kind == H5A_F64 ? H5T_NATIVE_DOUBLE
									      : H5T_NATIVE_INT64,
							 p);
		if (rc == H5A_BAD || (rc == H5A_MISSING && required)) {
			snprintf(why, wn, "%s: attribute '%s' is %s", where, a[i].name,
				 rc == H5A_MISSING      ? "missing"
				 : a[i].kind == H5A_STR ? "not a single string"
							: "not a single number");
			return -1;
		}
	}
	return 0;
}

int h5d_write_table(hid_t loc, const char *name, hid_t type, size_t n, const void *recs)
{
	hsize_t dims[1] = { n };
	hid_t sp = H5Screate_simple(1, dims, NULL);
	hid_t d = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	int rc = -1;

	if (d >= 0) {
		rc = n && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, recs) < 0 ? -1 : 0;
		H5Dclose(d);
	}
	H5Sclose(sp);
	return rc;
}

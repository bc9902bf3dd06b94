/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * h5attr.h - small HDF5 helpers for the result-file formats: scalar
 * numeric and string attributes, written and read back by name, and
 * datasets opened only when their type, rank and extent are what a reader
 * expects.  Used by the run file and every result file; every reader of
 * outside files goes through them, so a hostile file cannot make H5Aread
 * or H5Dread write past a buffer.
 */
#ifndef DL_H5ATTR_H
#define DL_H5ATTR_H

#include <hdf5.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* A fixed-length, NUL-terminated ASCII string type of `size` bytes; the
 * caller closes it with H5Tclose.  Cannot fail in practice. */
hid_t h5a_string_type(size_t size);

/* Scalar attributes.  Return 0 / -1 on any HDF5 failure. */
int h5a_write(hid_t loc, const char *name, hid_t type, const void *value);
int h5a_write_str(hid_t loc, const char *name, const char *value);
int h5a_write_f64(hid_t loc, const char *name, double value);
int h5a_write_i64(hid_t loc, const char *name, int64_t value);

/* What the readers return: read, absent, or present but not one value of
 * the expected class (an array, a compound, a string where a number is
 * due, a string longer than 1 MiB) or unreadable. */
enum { H5A_OK = 0, H5A_MISSING = -1, H5A_BAD = -2 };

/* Reads a one-element integer or float attribute converted to `mtype`.
 * Returns H5A_OK, H5A_MISSING or H5A_BAD. */
int h5a_read(hid_t loc, const char *name, hid_t mtype, void *out);

/* Reads a one-element string attribute (fixed-length with any padding, or
 * variable-length) into buf, truncated to n-1 characters; buf is "" unless
 * H5A_OK.  Returns H5A_OK, H5A_MISSING or H5A_BAD. */
int h5a_read_str(hid_t loc, const char *name, char *buf, size_t n);

/* A table of attributes read into the fields of a struct: each entry
 * names the attribute, its kind and where it goes (offsetof, sizeof), so a
 * format's header is written down once as a table. */
enum h5a_kind { H5A_F64, H5A_I64, H5A_STR };
struct h5a_field {
	const char *name;
	enum h5a_kind kind;
	size_t off, size;
};

/* Reads the n attributes of table a from loc into the struct at base:
 * floats as double, integers as int64_t, strings truncated to the field.
 * An absent attribute is an error only when `required`.  Returns 0, or -1
 * with "WHERE: attribute 'NAME' is missing / not a single string|number"
 * in why. */
int h5a_read_fields(hid_t loc, const char *where, const struct h5a_field *a, size_t n,
		    bool required, void *base, char *why, size_t wn);

/* ------------------------------------------------------------ outputs */

/* An HDF5 output written through common/outfile.h (its promises: a
 * temporary name beside the target, created exclusively so a planted
 * symlink is never followed, renamed into place when complete):
 * outfile_begin, then H5Fcreate(of->tmp_path, H5F_ACC_EXCL, fcpl, fapl)
 * (either may be H5P_DEFAULT).  Returns the file, or -1 with err set and
 * nothing left behind. */
struct outfile;
struct dl_err;
hid_t h5f_create_output(struct outfile *of, const char *path, bool force, hid_t fcpl, hid_t fapl,
			struct dl_err *err);

/* Closes file and commits it when rc is 0, else removes it.  Returns rc,
 * DL_EIO ("PATH: writing the file failed") or the commit's code. */
int h5f_close_output(struct outfile *of, hid_t file, int rc, struct dl_err *err);

/* ------------------------------------------------------------ datasets */

/* What a dataset must be: element class, size in bytes (0: any), for
 * integers the sign (< 0 signed, > 0 unsigned, 0 either), and rank. */
struct h5d_want {
	H5T_class_t cls;
	size_t size;
	int sign;
	int rank;
};

/* Opens dataset `path` of loc when it exists and has the wanted type and
 * rank, and fills dims (zero beyond the rank).  Returns it, or -1 with
 * "PATH: problem" in why. */
hid_t h5d_open_checked(hid_t loc, const char *path, const struct h5d_want *w, hsize_t dims[2],
		       char *why, size_t n);

/* The most a stored byte expands to (deflate's limit is 1032:1), and what
 * a file still being written may hold beyond its stored chunks. */
#define H5D_MAX_RATIO 1100.0
#define H5D_SLACK_BYTES (64.0 * 1024 * 1024)

/* 0 when the file stores enough bytes for an extent dims (rank 0..2) of d
 * (an extent of 2^40 rows with nothing written reads as fill values and
 * would be allocated in full), else -1 with the reason in why. */
int h5d_plausible(hid_t d, const char *path, const hsize_t *dims, int rank, char *why, size_t n);

/* Reads rows [first, first+n) of a 1-D dataset into out, converted to
 * mtype; n > 0.  Returns 0 / -1 (outside the extent, unreadable). */
int h5d_read_rows(hid_t d, hid_t mtype, hsize_t first, hsize_t n, void *out);

/* Writes a 1-D dataset `name` of n records of compound type `type` (n may
 * be 0: an empty table).  Returns 0 / -1 on an HDF5 failure. */
int h5d_write_table(hid_t loc, const char *name, hid_t type, size_t n, const void *recs);

/* ------------------------------------------------------------ compound types */

/* One member of a compound type: its name, offset (HOFFSET) and element
 * kind; a string member (H5T_M_STR) carries its size, V3 is double[3]. */
enum h5t_kind { H5T_M_I32, H5T_M_I64, H5T_M_U64, H5T_M_U8, H5T_M_F64, H5T_M_V3, H5T_M_STR };
struct h5t_member {
	const char *name;
	size_t off;
	enum h5t_kind kind;
	size_t size;
};

/* The compound type of a struct of `size` bytes with the n members in
 * table order, so that each record layout is written down once as a table;
 * the caller closes it with H5Tclose. */
hid_t h5t_compound(size_t size, const struct h5t_member *m, size_t n);

/* After reading nrec records of compound type mtype into buf: ends every
 * fixed-length string member with a NUL.  HDF5 copies a string member
 * byte for byte when file and memory types match, so a crafted file's
 * 32 non-NUL bytes would reach a 32-byte C string unterminated (found by
 * runfile_fuzz).  Every compound read of outside data goes through it. */
void h5t_terminate_strings(hid_t mtype, void *buf, size_t nrec);

#endif

/*
 * h5attr.h - small HDF5 attribute helpers for the result-file formats:
 * scalar numeric and fixed-length string attributes, written and read
 * back by name.  Used by the run file and every result file.
 */
#ifndef DL_H5ATTR_H
#define DL_H5ATTR_H

#include <hdf5.h>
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

/* Reads a scalar attribute converted to `mtype`.  Returns 0 / -1 when it
 * is missing or not convertible. */
int h5a_read(hid_t loc, const char *name, hid_t mtype, void *out);

/* Reads a fixed-length string attribute into buf (truncated to n-1
 * characters).  Returns 0 / -1 when missing or not a fixed string. */
int h5a_read_str(hid_t loc, const char *name, char *buf, size_t n);

#endif

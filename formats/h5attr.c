/*
 * h5attr.c - scalar HDF5 attribute helpers (see h5attr.h).
 */
#include "h5attr.h"
#include "../common/dl.h"

#include <stdlib.h>
#include <string.h>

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

int h5a_read(hid_t loc, const char *name, hid_t mtype, void *out)
{
	hid_t a;
	int rc;

	if (H5Aexists(loc, name) <= 0)
		return -1;
	if ((a = H5Aopen(loc, name, H5P_DEFAULT)) < 0)
		return -1;
	rc = H5Aread(a, mtype, out) < 0 ? -1 : 0;
	H5Aclose(a);
	return rc;
}

int h5a_read_str(hid_t loc, const char *name, char *buf, size_t n)
{
	hid_t a, t;
	int rc = -1;

	buf[0] = '\0';
	if (H5Aexists(loc, name) <= 0)
		return -1;
	if ((a = H5Aopen(loc, name, H5P_DEFAULT)) < 0)
		return -1;
	t = H5Aget_type(a);
	if (H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
		size_t sz = H5Tget_size(t);
		char *tmp = dl_calloc(sz + 1, 1);
		hid_t mt = h5a_string_type(sz + 1);
		if (H5Aread(a, mt, tmp) >= 0) {
			dl_strlcpy(buf, tmp, n);
			rc = 0;
		}
		H5Tclose(mt);
		free(tmp);
	}
	H5Tclose(t);
	H5Aclose(a);
	return rc;
}

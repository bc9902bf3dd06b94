/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * restab_h5.c - result tables into an HDF5 file for the report: one group
 * per table, one dataset per column, /provenance as in every output.
 * See restab.h.
 */
#include "restab.h"
#include "../common/outfile.h"
#include "../formats/h5attr.h"
#include "../formats/provenance.h"

#include <hdf5.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>


static bool cell_number(const char *s, double *v)
{
	char *end;

	if (!*s || !strcasecmp(s, "nan") || !strcmp(s, "-")) {
		*v = NAN;
		return true;
	}
	*v = strtod(s, &end);
	return end != s && !*end;
}

/* a scalar fixed-length string attribute */
static int attr_string(hid_t obj, const char *name, const char *value)
{
	hid_t ty = H5Tcopy(H5T_C_S1), sp = H5Screate(H5S_SCALAR), at;
	int rc;

	H5Tset_size(ty, strlen(value) + 1);
	H5Tset_strpad(ty, H5T_STR_NULLTERM);
	at = H5Acreate2(obj, name, ty, sp, H5P_DEFAULT, H5P_DEFAULT);
	rc = at < 0 || H5Awrite(at, ty, value) < 0 ? -1 : 0;
	if (at >= 0)
		H5Aclose(at);
	H5Sclose(sp);
	H5Tclose(ty);
	return rc;
}

static int dataset_double(hid_t g, const char *name, hsize_t n, const double *v)
{
	hid_t sp = H5Screate_simple(1, &n, NULL), ds;
	int rc;

	ds = H5Dcreate2(g, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	rc = ds < 0 || H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
	if (ds >= 0)
		H5Dclose(ds);
	H5Sclose(sp);
	return rc ? -1 : 0;
}

static void group_name(const char *title, int i, char *out, size_t n)
{
	size_t k = 0;

	k = snprintf(out, n, "%02d_", i);
	for (const char *p = title; *p && k + 1 < n; p++)
		out[k++] = (*p == '/' || *p == '.' || (unsigned char)*p < 0x20) ? '_' : *p;
	out[k] = 0;
}

static int write_column(hid_t g, const struct restab *t, int c, size_t nrow)
{
	double *v = dl_malloc((nrow ? nrow : 1) * sizeof *v);
	bool numeric = true;
	hsize_t dim = nrow;
	int rc = 0;

	for (size_t r = 0; r < nrow && numeric; r++)
		numeric = cell_number(restab_cell_raw(t, r, c), &v[r]);
	if (numeric) {
		rc = dataset_double(g, restab_col(t, c), dim, v);
	} else {
		size_t w = 1;
		char *buf;
		hid_t ty, sp, ds;

		for (size_t r = 0; r < nrow; r++)
			if (strlen(restab_cell(t, r, c)) + 1 > w)
				w = strlen(restab_cell(t, r, c)) + 1;
		buf = dl_calloc(nrow ? nrow : 1, w);
		for (size_t r = 0; r < nrow; r++)
			memcpy(buf + r * w, restab_cell(t, r, c), strlen(restab_cell(t, r, c)));
		ty = H5Tcopy(H5T_C_S1);
		H5Tset_size(ty, w);
		H5Tset_strpad(ty, H5T_STR_NULLTERM);
		sp = H5Screate_simple(1, &dim, NULL);
		ds = H5Dcreate2(g, restab_col(t, c), ty, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
		rc = ds < 0 || H5Dwrite(ds, ty, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0;
		if (ds >= 0)
			H5Dclose(ds);
		H5Sclose(sp);
		H5Tclose(ty);
		free(buf);
	}
	free(v);
	return rc ? -1 : 0;
}

static int write_table(hid_t file, const struct restab *t, int i)
{
	const char *title;
	int ncol, rc = 0;
	size_t nrow, len = 1;
	char name[256], *notes;
	hid_t g;

	restab_shape(t, &title, &ncol, &nrow);
	group_name(title, i, name, sizeof name);
	g = H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	if (g < 0)
		return -1;
	rc |= attr_string(g, "title", title);
	for (int k = 0; k < restab_nnotes(t); k++)
		len += strlen(restab_note_text(t, k)) + 1;
	notes = dl_calloc(1, len);
	for (int k = 0; k < restab_nnotes(t); k++) {
		strcat(notes, restab_note_text(t, k));
		strcat(notes, "\n");
	}
	rc |= attr_string(g, "notes", notes);
	free(notes);
	for (int c = 0; c < ncol && !rc; c++)
		rc |= write_column(g, t, c, nrow);
	H5Gclose(g);
	return rc;
}

int restab_write_h5(const char *path, bool force, struct restab *const *tabs, int ntab,
		    const struct provenance *prov, struct dl_err *err)
{
	struct outfile of;
	hid_t file;
	int rc;

	if ((file = h5f_create_output(&of, path, force, H5P_DEFAULT, H5P_DEFAULT, err)) < 0)
		return err->code;
	rc = prov_write_h5(file, prov)
		   ? dl_fail(err, DL_EIO, "%s: writing /provenance failed", path)
		   : 0;
	for (int i = 0; i < ntab && !rc; i++)
		if (write_table(file, tabs[i], i))
			rc = dl_fail(err, DL_EIO, "%s: writing table '%d' failed", path, i);
	return h5f_close_output(&of, file, rc, err);
}

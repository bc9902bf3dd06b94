/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * specfile.c - reader and writer of the HDF5 spectrum result file
 * (schema in formats/spectrum-file.md) and its CSV export.
 */
#include "specfile.h"
#include "../common/outfile.h"
#include "h5attr.h"
#include "provenance.h"

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void spf_init(struct specfile *s, int n_channels, size_t n_lines, bool with_asd)
{
	size_t n = (size_t)n_channels * n_lines;

	memset(s, 0, sizeof(*s));
	s->n_channels = n_channels;
	s->n_lines = n_lines;
	s->freq_Hz = dl_calloc(n_lines ? n_lines : 1, sizeof(double));
	s->peak = dl_calloc(n ? n : 1, sizeof(double));
	s->rms = dl_calloc(n ? n : 1, sizeof(double));
	s->psd = dl_calloc(n ? n : 1, sizeof(double));
	s->asd = with_asd ? dl_calloc(n ? n : 1, sizeof(double)) : NULL;
	s->ch = dl_calloc(n_channels > 0 ? (size_t)n_channels : 1, sizeof(*s->ch));
	dl_strlcpy(s->unit, "m/s^2", sizeof(s->unit));
}

void spf_release(struct specfile *s)
{
	free(s->freq_Hz);
	free(s->peak);
	free(s->rms);
	free(s->psd);
	free(s->asd);
	free(s->ch);
	memset(s, 0, sizeof(*s));
}

const double *spf_quantity(const struct specfile *s, const char *q, const char **unit)
{
	static char u2[3][48];
	static __thread int slot;
	char *u = u2[slot++ % 3];

	if (!strcmp(q, "peak") || !strcmp(q, "rms")) {
		*unit = s->unit;
		return !strcmp(q, "peak") ? s->peak : s->rms;
	}
	if (!strcmp(q, "psd")) {
		snprintf(u, sizeof(u2[0]), "(%s)^2/Hz", s->unit);
		*unit = u;
		return s->psd;
	}
	if (!strcmp(q, "asd") && s->asd) {
		snprintf(u, sizeof(u2[0]), "%s/sqrt(Hz)", s->unit);
		*unit = u;
		return s->asd;
	}
	return NULL;
}

/* ------------------------------------------------------------ writing */

struct ch_rec {
	int32_t index, point;
	char axis[2];
	char name[16];
	int64_t n_averages, n_skipped;
};

struct gyro_rec {
	char name[16];
	char axis[2];
	double dither_Hz;
};

static int write_array(hid_t g, const char *name, const double *v, int rank, const hsize_t *dims,
		       const char *unit, const char *what)
{
	hid_t sp = H5Screate_simple(rank, dims, NULL), d, dcpl;
	int rc = -1;

	dcpl = H5Pcreate(H5P_DATASET_CREATE);
	if (dims[rank - 1] > 0 && dims[0] > 0) {
		hsize_t chunk[2] = { 1, dims[rank - 1] };
		if (rank == 1)
			chunk[0] = dims[0];
		H5Pset_chunk(dcpl, rank, chunk);
		H5Pset_shuffle(dcpl);
		H5Pset_deflate(dcpl, 4);
	}
	d = H5Dcreate2(g, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
	if (d >= 0) {
		rc = H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0 ? -1 : 0;
		rc |= h5a_write_str(d, "unit", unit);
		rc |= h5a_write_str(d, "description", what);
		H5Dclose(d);
	}
	H5Pclose(dcpl);
	H5Sclose(sp);
	return rc;
}

static const struct h5t_member ch_members[] = {
	{ "index", HOFFSET(struct ch_rec, index), H5T_M_I32, 0 },
	{ "point", HOFFSET(struct ch_rec, point), H5T_M_I32, 0 },
	{ "axis", HOFFSET(struct ch_rec, axis), H5T_M_STR, 2 },
	{ "name", HOFFSET(struct ch_rec, name), H5T_M_STR, 16 },
	{ "n_averages", HOFFSET(struct ch_rec, n_averages), H5T_M_I64, 0 },
	{ "n_skipped", HOFFSET(struct ch_rec, n_skipped), H5T_M_I64, 0 },
};

static hid_t ch_type(void)
{
	return h5t_compound(sizeof(struct ch_rec), ch_members, 6);
}

static const struct h5t_member gyro_members[] = {
	{ "name", HOFFSET(struct gyro_rec, name), H5T_M_STR, 16 },
	{ "axis", HOFFSET(struct gyro_rec, axis), H5T_M_STR, 2 },
	{ "dither_Hz", HOFFSET(struct gyro_rec, dither_Hz), H5T_M_F64, 0 },
};

static hid_t gyro_type(void)
{
	return h5t_compound(sizeof(struct gyro_rec), gyro_members, 3);
}

/* The format and the analysed run's label and serial on the root, where
 * the file came from in /provenance (formats/provenance.md). */
static int write_root(hid_t f, const struct specfile *s)
{
	struct provenance p = { .command_line = s->command_line,
				.source_kind = "spectrum",
				.created_utc = s->created_utc };
	int rc = h5a_write_str(f, "format", SPF_FORMAT_NAME);

	rc |= h5a_write_i64(f, "format_version", SPF_FORMAT_VERSION);
	rc |= h5a_write_str(f, "run_label", s->run_label);
	rc |= h5a_write_str(f, "imu_serial", s->imu_serial);
	prov_add_source(&p, s->source_file, s->source_sha256);
	rc |= prov_write_h5(f, &p);
	return rc;
}

static int write_settings(hid_t g, const struct specfile *s)
{
	int rc = h5a_write_f64(g, "sample_rate_Hz", s->sample_rate_Hz);

	rc |= h5a_write_f64(g, "resolution_Hz", s->resolution_Hz);
	rc |= h5a_write_f64(g, "fmax_Hz", s->fmax_Hz);
	rc |= h5a_write_f64(g, "overlap", s->overlap);
	rc |= h5a_write_str(g, "window", s->window);
	rc |= h5a_write_str(g, "averaging", s->averaging);
	rc |= h5a_write_str(g, "detrend", s->detrend);
	rc |= h5a_write_i64(g, "exp_averages", s->exp_averages);
	rc |= h5a_write_i64(g, "segment_length", s->segment_length);
	rc |= h5a_write_i64(g, "hop", s->hop);
	rc |= h5a_write_f64(g, "enbw_Hz", s->enbw_Hz);
	rc |= h5a_write_f64(g, "nenbw_bins", s->nenbw_bins);
	rc |= h5a_write_f64(g, "coherent_gain", s->coherent_gain);
	rc |= h5a_write_f64(g, "window_sum", s->window_sum);
	rc |= h5a_write_f64(g, "window_sum_sq", s->window_sum_sq);
	rc |= h5a_write_f64(g, "time_from_s", s->time_from_s);
	rc |= h5a_write_f64(g, "time_to_s", s->time_to_s);
	rc |= h5a_write_str(g, "unit", s->unit);
	return rc;
}

static int write_data(hid_t g, const struct specfile *s)
{
	hsize_t d1[1] = { s->n_lines }, d2[2] = { (hsize_t)s->n_channels, s->n_lines };
	const char *u;
	int rc = write_array(g, "frequency_Hz", s->freq_Hz, 1, d1, "Hz", "frequency of each line");

	rc |= write_array(g, "peak", s->peak, 2, d2, s->unit,
			  "peak amplitude of a sinusoid on the line, per channel");
	rc |= write_array(g, "rms", s->rms, 2, d2, s->unit,
			  "RMS amplitude per line (square root of the power spectrum)");
	spf_quantity(s, "psd", &u);
	rc |= write_array(g, "psd", s->psd, 2, d2, u, "one-sided power spectral density");
	if (s->asd) {
		spf_quantity(s, "asd", &u);
		rc |= write_array(g, "asd", s->asd, 2, d2, u,
				  "amplitude spectral density, sqrt(psd)");
	}
	return rc;
}

static int write_meta_tables(hid_t f, const struct specfile *s)
{
	struct ch_rec *cr = dl_calloc((size_t)s->n_channels + 1, sizeof(*cr));
	struct gyro_rec gr[CHT_MAX_GYROS];
	hid_t ct = ch_type(), gt = gyro_type();
	int rc;

	memset(gr, 0, sizeof(gr));
	for (int i = 0; i < s->n_channels; i++) {
		cr[i].index = s->ch[i].index;
		cr[i].point = s->ch[i].point;
		cr[i].axis[0] = s->ch[i].axis;
		dl_strlcpy(cr[i].name, s->ch[i].name, sizeof(cr[i].name));
		cr[i].n_averages = s->ch[i].n_averages;
		cr[i].n_skipped = s->ch[i].n_skipped;
	}
	for (int i = 0; i < s->n_gyros; i++) {
		dl_strlcpy(gr[i].name, s->gyro[i].name, sizeof(gr[i].name));
		gr[i].axis[0] = s->gyro[i].axis;
		gr[i].dither_Hz = s->gyro[i].dither_Hz;
	}
	rc = h5d_write_table(f, "channels", ct, (size_t)s->n_channels, cr);
	rc |= h5d_write_table(f, "gyros", gt, (size_t)s->n_gyros, gr);
	H5Tclose(ct);
	H5Tclose(gt);
	free(cr);
	return rc;
}

int spf_write(const char *path, const struct specfile *s, bool force, struct dl_err *err)
{
	struct outfile of;
	hid_t f, g;
	int rc;

	if ((f = h5f_create_output(&of, path, force, H5P_DEFAULT, H5P_DEFAULT, err)) < 0)
		return err->code;
	rc = write_root(f, s);
	g = H5Gcreate2(f, "spectrum", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	rc |= g < 0 ? -1 : write_settings(g, s) | write_data(g, s);
	if (g >= 0)
		H5Gclose(g);
	rc |= write_meta_tables(f, s);
	if (rc)
		rc = dl_fail(err, DL_EIO, "%s: writing the spectrum file failed", path);
	return h5f_close_output(&of, f, rc, err);
}

/* ------------------------------------------------------------ reading */

/* The attributes of the spectrum file and their places in struct specfile
 * (exp_averages, an int, is read through i64 and narrowed). */
#define F(name, kind) \
	{ \
#name, kind, offsetof(struct specfile, name), sizeof(((struct specfile *)0)->name) \
	}

static const struct h5a_field settings[] = {
	F(sample_rate_Hz, H5A_F64), F(resolution_Hz, H5A_F64),  F(fmax_Hz, H5A_F64),
	F(overlap, H5A_F64),        F(window, H5A_STR),         F(averaging, H5A_STR),
	F(detrend, H5A_STR),        F(segment_length, H5A_I64), F(hop, H5A_I64),
	F(enbw_Hz, H5A_F64),        F(nenbw_bins, H5A_F64),     F(coherent_gain, H5A_F64),
	F(window_sum, H5A_F64),     F(window_sum_sq, H5A_F64),  F(time_from_s, H5A_F64),
	F(time_to_s, H5A_F64),      F(unit, H5A_STR),
};
static const struct h5a_field provenance[] = {
	F(ditherlab_version, H5A_STR), F(created_utc, H5A_STR),   F(command_line, H5A_STR),
	F(source_file, H5A_STR),       F(source_sha256, H5A_STR),
};
static const struct h5a_field run_fields[] = {
	F(run_label, H5A_STR),
	F(imu_serial, H5A_STR),
};
#undef F

static int read_settings(hid_t g, struct specfile *s, char *why, size_t n)
{
	int64_t i64 = 0;

	if (h5a_read_fields(g, "/spectrum", settings, sizeof(settings) / sizeof(settings[0]), true,
			    s, why, n))
		return -1;
	if (h5a_read(g, "exp_averages", H5T_NATIVE_INT64, &i64) != H5A_OK || i64 < 0 ||
	    i64 > INT32_MAX) {
		snprintf(
			why, n,
			"/spectrum: attribute 'exp_averages' is missing or not a single number in range");
		return -1;
	}
	s->exp_averages = (int)i64;
	return 0;
}

/* Opens a dataset of class cls and the given rank, that the file holds
 * (h5d_plausible) when it is read whole; dims filled.  -1 with the
 * problem in why. */
static hid_t open_dataset(hid_t loc, const char *name, H5T_class_t cls, int rank, hsize_t dims[2],
			  char *why, size_t n)
{
	struct h5d_want w = { cls, 0, 0, rank };
	hid_t d = h5d_open_checked(loc, name, &w, dims, why, n);

	if (d >= 0 && h5d_plausible(d, name, dims, rank, why, n)) {
		H5Dclose(d);
		return -1;
	}
	return d;
}

/* Reads a float dataset of exactly the given shape. */
static int read_array(hid_t g, const char *name, int rank, const hsize_t *want, double *out,
		      char *why, size_t n)
{
	hsize_t dims[2];
	hid_t d = open_dataset(g, name, H5T_FLOAT, rank, dims, why, n);
	int rc = -1;

	if (d < 0)
		return -1;
	if (dims[0] != want[0] || (rank == 2 && dims[1] != want[1]))
		snprintf(why, n, "%s: shape does not match /channels and frequency_Hz", name);
	else if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
		snprintf(why, n, "%s: cannot be read (truncated or corrupt)", name);
	else
		rc = 0;
	H5Dclose(d);
	return rc;
}

/* Number of records of a 1-D compound table, at most max, or -1. */
static long table_len(hid_t f, const char *name, long max, char *why, size_t n)
{
	hsize_t dims[2];
	hid_t d = open_dataset(f, name, H5T_COMPOUND, 1, dims, why, n);

	if (d < 0)
		return -1;
	H5Dclose(d);
	if (dims[0] > (hsize_t)max) {
		snprintf(why, n, "%s: %llu records, at most %ld expected", name,
			 (unsigned long long)dims[0], max);
		return -1;
	}
	return (long)dims[0];
}

static int read_table(hid_t f, const char *name, hid_t type, void *recs)
{
	hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
	int rc;

	if (d < 0)
		return -1;
	rc = H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, recs) < 0 ? -1 : 0;
	if (rc == 0) {
		hid_t sp = H5Dget_space(d);
		hssize_t n = sp < 0 ? 0 : H5Sget_simple_extent_npoints(sp);

		h5t_terminate_strings(type, recs, n > 0 ? (size_t)n : 0);
		if (sp >= 0)
			H5Sclose(sp);
	}
	H5Dclose(d);
	return rc;
}

static int read_meta_tables(hid_t f, struct specfile *s, long nch, long ng)
{
	struct ch_rec *cr = dl_calloc((size_t)nch + 1, sizeof(*cr));
	struct gyro_rec gr[CHT_MAX_GYROS];
	hid_t ct = ch_type(), gt = gyro_type();
	int rc = read_table(f, "channels", ct, cr);

	if (ng > 0)
		rc |= read_table(f, "gyros", gt, gr);
	for (long i = 0; i < nch && !rc; i++) {
		s->ch[i].index = cr[i].index;
		s->ch[i].point = cr[i].point;
		s->ch[i].axis = cr[i].axis[0];
		cr[i].name[15] = 0;
		dl_strlcpy(s->ch[i].name, cr[i].name, sizeof(s->ch[i].name));
		s->ch[i].n_averages = cr[i].n_averages;
		s->ch[i].n_skipped = cr[i].n_skipped;
	}
	s->n_gyros = (int)ng;
	for (long i = 0; i < ng && !rc; i++) {
		gr[i].name[15] = 0;
		dl_strlcpy(s->gyro[i].name, gr[i].name, sizeof(s->gyro[i].name));
		s->gyro[i].axis = gr[i].axis[0];
		s->gyro[i].dither_Hz = gr[i].dither_Hz;
	}
	H5Tclose(ct);
	H5Tclose(gt);
	free(cr);
	return rc;
}

static int read_root(hid_t f, struct specfile *s, const char *path, struct dl_err *err)
{
	char fmt[64] = "", why[256];
	int64_t ver = 0;
	hid_t g;
	int rc;

	if (h5a_read_str(f, "format", fmt, sizeof(fmt)) || strcmp(fmt, SPF_FORMAT_NAME))
		return dl_fail(err, DL_EINVAL,
			       "%s: not a ditherlab spectrum file (root attribute format is '%s')",
			       path, fmt);
	if (h5a_read(f, "format_version", H5T_NATIVE_INT64, &ver))
		return dl_fail(
			err, DL_EINVAL,
			"%s: /: attribute 'format_version' is missing or not a single number",
			path);
	if (ver != 1 && ver != SPF_FORMAT_VERSION)
		return dl_fail(
			err, DL_EINVAL,
			"%s: unsupported spectrum file version %lld (this ditherlab reads 1 and %d)",
			path, (long long)ver, SPF_FORMAT_VERSION);
	if (h5a_read_fields(f, "/", run_fields, sizeof(run_fields) / sizeof(run_fields[0]), false,
			    s, why, sizeof(why)))
		return dl_fail(err, DL_EINVAL, "%s: %s", path, why);
	/* version 1 kept the provenance on the root group */
	if (ver == 1)
		g = f;
	else if (H5Lexists(f, "provenance", H5P_DEFAULT) <= 0 ||
		 (g = H5Gopen2(f, "provenance", H5P_DEFAULT)) < 0)
		return dl_fail(err, DL_EINVAL, "%s: /provenance: required group is missing", path);
	rc = h5a_read_fields(g, ver == 1 ? "/" : PROV_GROUP, provenance,
			     sizeof(provenance) / sizeof(provenance[0]), false, s, why,
			     sizeof(why));
	if (g != f)
		H5Gclose(g);
	return rc ? dl_fail(err, DL_EINVAL, "%s: %s", path, why) : 0;
}

/* The number of lines: frequency_Hz's length, at least 3 and no more than
 * a segment of the spectrum command's longest gives. */
static long line_count(hid_t g, char *why, size_t n)
{
	hsize_t dims[2];
	hid_t d = open_dataset(g, "/spectrum/frequency_Hz", H5T_FLOAT, 1, dims, why, n);

	if (d < 0)
		return -1;
	H5Dclose(d);
	if (dims[0] < 3 || dims[0] > SPF_MAX_SEGMENT / 2 + 1) {
		snprintf(why, n, "/spectrum/frequency_Hz: %llu lines, expected 3..%d",
			 (unsigned long long)dims[0], SPF_MAX_SEGMENT / 2 + 1);
		return -1;
	}
	return (long)dims[0];
}

static int read_arrays(hid_t g, struct specfile *s, char *why, size_t n)
{
	hsize_t d1[1] = { s->n_lines }, d2[2] = { (hsize_t)s->n_channels, s->n_lines };

	return read_array(g, "/spectrum/frequency_Hz", 1, d1, s->freq_Hz, why, n) ||
	       read_array(g, "/spectrum/peak", 2, d2, s->peak, why, n) ||
	       read_array(g, "/spectrum/rms", 2, d2, s->rms, why, n) ||
	       read_array(g, "/spectrum/psd", 2, d2, s->psd, why, n) ||
	       (s->asd && read_array(g, "/spectrum/asd", 2, d2, s->asd, why, n));
}

static int read_body(hid_t f, struct specfile *s, const char *path, struct dl_err *err)
{
	struct specfile hdr;
	char why[512];
	long nch, ng, nl;
	hid_t g;
	int rc;

	if ((nch = table_len(f, "/channels", CHT_MAX_CHANNELS, why, sizeof(why))) < 0 ||
	    (ng = table_len(f, "/gyros", CHT_MAX_GYROS, why, sizeof(why))) < 0)
		return dl_fail(err, DL_EINVAL, "%s: %s", path, why);
	if (H5Lexists(f, "spectrum", H5P_DEFAULT) <= 0 ||
	    (g = H5Gopen2(f, "spectrum", H5P_DEFAULT)) < 0)
		return dl_fail(err, DL_EINVAL, "%s: /spectrum: required group is missing", path);
	if ((nl = line_count(g, why, sizeof(why))) < 0) {
		H5Gclose(g);
		return dl_fail(err, DL_EINVAL, "%s: %s", path, why);
	}
	memset(&hdr, 0, sizeof(hdr));
	rc = read_settings(g, &hdr, why, sizeof(why));
	/* keep the provenance read_root() stored; spf_init clears *s */
	memcpy((char *)&hdr + offsetof(struct specfile, ditherlab_version),
	       (char *)s + offsetof(struct specfile, ditherlab_version),
	       sizeof(*s) - offsetof(struct specfile, ditherlab_version));
	spf_init(s, (int)nch, (size_t)nl, H5Lexists(g, "asd", H5P_DEFAULT) > 0);
	memcpy(s, &hdr, offsetof(struct specfile, n_lines));
	memcpy((char *)s + offsetof(struct specfile, ditherlab_version),
	       (char *)&hdr + offsetof(struct specfile, ditherlab_version),
	       sizeof(*s) - offsetof(struct specfile, ditherlab_version));
	if (rc) {
		H5Gclose(g);
		return dl_fail(err, DL_EINVAL, "%s: %s", path, why);
	}
	rc = read_arrays(g, s, why, sizeof(why));
	H5Gclose(g);
	if (rc)
		return dl_fail(err, DL_EINVAL, "%s: %s", path, why);
	if (read_meta_tables(f, s, nch, ng))
		return dl_fail(err, DL_EINVAL,
			       "%s: cannot read /channels or /gyros (wrong member types?)", path);
	if (!(s->resolution_Hz > 0) || s->segment_length < 3 ||
	    s->segment_length > SPF_MAX_SEGMENT || (int64_t)s->n_lines > s->segment_length / 2 + 1)
		return dl_fail(
			err, DL_EINVAL,
			"%s: /spectrum: resolution, segment length or number of lines out of range",
			path);
	return 0;
}

int spf_read_fapl(const char *path, hid_t fapl, struct specfile *s, struct dl_err *err)
{
	hid_t f;
	int rc;

	memset(s, 0, sizeof(*s));
	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
	f = H5Fopen(path, H5F_ACC_RDONLY, fapl);
	if (f < 0)
		return dl_fail(err, DL_EINVAL, "%s: cannot open as an HDF5 file", path);
	rc = read_root(f, s, path, err);
	if (!rc)
		rc = read_body(f, s, path, err);
	H5Fclose(f);
	return rc;
}

int spf_read(const char *path, struct specfile *s, struct dl_err *err)
{
	return spf_read_fapl(path, H5P_DEFAULT, s, err);
}

bool spf_probe(const char *path)
{
	char fmt[64] = "";
	hid_t f;

	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
	if (H5Fis_hdf5(path) <= 0)
		return false;
	f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
	if (f < 0)
		return false;
	h5a_read_str(f, "format", fmt, sizeof(fmt));
	H5Fclose(f);
	return !strcmp(fmt, SPF_FORMAT_NAME);
}

/* ------------------------------------------------------------ CSV */

int spf_write_csv(const char *path, const struct specfile *s, const char *quantity, bool force,
		  struct dl_err *err)
{
	struct outfile of;
	const char *unit;
	const double *v = spf_quantity(s, quantity, &unit);
	FILE *f;

	if (!v)
		return dl_fail(err, DL_EINVAL,
			       "no '%s' spectrum to export (use peak, rms, psd or asd)", quantity);
	if (!(f = outfile_open_stream(&of, path, force, err)))
		return err->code;
	fprintf(f, "frequency_Hz");
	for (int c = 0; c < s->n_channels; c++)
		fprintf(f, ",point %d %c %s (%s)", s->ch[c].point, s->ch[c].axis, quantity, unit);
	fputc('\n', f);
	for (size_t k = 0; k < s->n_lines; k++) {
		fprintf(f, "%.6f", s->freq_Hz[k]);
		for (int c = 0; c < s->n_channels; c++)
			fprintf(f, ",%.9e", v[(size_t)c * s->n_lines + k]);
		fputc('\n', f);
	}
	return outfile_close_stream(&of, f, 0, err);
}

/*
 * specfile.c - reader and writer of the HDF5 spectrum result file
 * (schema in formats/spectrum-file.md) and its CSV export.
 */
#include "specfile.h"
#include "../common/outfile.h"
#include "h5attr.h"

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sf_alloc(struct specfile *s, int n_channels, size_t n_lines,
	      bool with_asd)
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

void sf_release(struct specfile *s)
{
	free(s->freq_Hz);
	free(s->peak);
	free(s->rms);
	free(s->psd);
	free(s->asd);
	free(s->ch);
	memset(s, 0, sizeof(*s));
}

const double *sf_quantity(const struct specfile *s, const char *q,
			  const char **unit)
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

static int write_array(hid_t g, const char *name, const double *v, int rank,
		       const hsize_t *dims, const char *unit, const char *what)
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

static hid_t ch_type(void)
{
	hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(struct ch_rec));
	hid_t s2 = h5a_string_type(2), s16 = h5a_string_type(16);

	H5Tinsert(t, "index", HOFFSET(struct ch_rec, index), H5T_NATIVE_INT32);
	H5Tinsert(t, "point", HOFFSET(struct ch_rec, point), H5T_NATIVE_INT32);
	H5Tinsert(t, "axis", HOFFSET(struct ch_rec, axis), s2);
	H5Tinsert(t, "name", HOFFSET(struct ch_rec, name), s16);
	H5Tinsert(t, "n_averages", HOFFSET(struct ch_rec, n_averages), H5T_NATIVE_INT64);
	H5Tinsert(t, "n_skipped", HOFFSET(struct ch_rec, n_skipped), H5T_NATIVE_INT64);
	H5Tclose(s2);
	H5Tclose(s16);
	return t;
}

static hid_t gyro_type(void)
{
	hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(struct gyro_rec));
	hid_t s2 = h5a_string_type(2), s16 = h5a_string_type(16);

	H5Tinsert(t, "name", HOFFSET(struct gyro_rec, name), s16);
	H5Tinsert(t, "axis", HOFFSET(struct gyro_rec, axis), s2);
	H5Tinsert(t, "dither_Hz", HOFFSET(struct gyro_rec, dither_Hz), H5T_NATIVE_DOUBLE);
	H5Tclose(s2);
	H5Tclose(s16);
	return t;
}

static int write_table(hid_t f, const char *name, hid_t type, size_t n,
		       const void *recs)
{
	hsize_t dims[1] = { n };
	hid_t sp = H5Screate_simple(1, dims, NULL);
	hid_t d = H5Dcreate2(f, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	int rc = -1;

	if (d >= 0) {
		rc = n == 0 ? 0 : H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, recs) < 0 ? -1 : 0;
		H5Dclose(d);
	}
	H5Sclose(sp);
	return rc;
}

static int write_root(hid_t f, const struct specfile *s)
{
	int rc = h5a_write_str(f, "format", SF_FORMAT_NAME);

	rc |= h5a_write_i64(f, "format_version", SF_FORMAT_VERSION);
	rc |= h5a_write_str(f, "ditherlab_version", DITHERLAB_VERSION);
	rc |= h5a_write_str(f, "created_utc", s->created_utc);
	rc |= h5a_write_str(f, "command_line", s->command_line);
	rc |= h5a_write_str(f, "source_file", s->source_file);
	rc |= h5a_write_str(f, "source_sha256", s->source_sha256);
	rc |= h5a_write_str(f, "run_label", s->run_label);
	rc |= h5a_write_str(f, "imu_serial", s->imu_serial);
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
	int rc = write_array(g, "frequency_Hz", s->freq_Hz, 1, d1, "Hz",
			     "frequency of each line");

	rc |= write_array(g, "peak", s->peak, 2, d2, s->unit,
			  "peak amplitude of a sinusoid on the line, per channel");
	rc |= write_array(g, "rms", s->rms, 2, d2, s->unit,
			  "RMS amplitude per line (square root of the power spectrum)");
	sf_quantity(s, "psd", &u);
	rc |= write_array(g, "psd", s->psd, 2, d2, u,
			  "one-sided power spectral density");
	if (s->asd) {
		sf_quantity(s, "asd", &u);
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
	rc = write_table(f, "channels", ct, (size_t)s->n_channels, cr);
	rc |= write_table(f, "gyros", gt, (size_t)s->n_gyros, gr);
	H5Tclose(ct);
	H5Tclose(gt);
	free(cr);
	return rc;
}

int sf_write(const char *path, const struct specfile *s, bool force,
	     struct dl_err *err)
{
	struct outfile of;
	hid_t f, g;
	int rc;

	if ((rc = outfile_begin(&of, path, force, err)))
		return rc;
	f = H5Fcreate(of.tmp_path, H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
	if (f < 0) {
		outfile_abort(&of);
		return dl_fail(err, DL_EIO, "%s: cannot create HDF5 file", path);
	}
	rc = write_root(f, s);
	g = H5Gcreate2(f, "spectrum", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	rc |= g < 0 ? -1 : write_settings(g, s) | write_data(g, s);
	if (g >= 0)
		H5Gclose(g);
	rc |= write_meta_tables(f, s);
	if (H5Fclose(f) < 0 || rc) {
		outfile_abort(&of);
		return dl_fail(err, DL_EIO, "%s: writing the spectrum file failed", path);
	}
	return outfile_commit(&of, err);
}

/* ------------------------------------------------------------ reading */

static int read_settings(hid_t g, struct specfile *s)
{
	int64_t i64;
	int rc = h5a_read(g, "sample_rate_Hz", H5T_NATIVE_DOUBLE, &s->sample_rate_Hz);

	rc |= h5a_read(g, "resolution_Hz", H5T_NATIVE_DOUBLE, &s->resolution_Hz);
	rc |= h5a_read(g, "fmax_Hz", H5T_NATIVE_DOUBLE, &s->fmax_Hz);
	rc |= h5a_read(g, "overlap", H5T_NATIVE_DOUBLE, &s->overlap);
	rc |= h5a_read_str(g, "window", s->window, sizeof(s->window));
	rc |= h5a_read_str(g, "averaging", s->averaging, sizeof(s->averaging));
	rc |= h5a_read_str(g, "detrend", s->detrend, sizeof(s->detrend));
	rc |= h5a_read(g, "exp_averages", H5T_NATIVE_INT64, &i64);
	s->exp_averages = (int)i64;
	rc |= h5a_read(g, "segment_length", H5T_NATIVE_INT64, &s->segment_length);
	rc |= h5a_read(g, "hop", H5T_NATIVE_INT64, &s->hop);
	rc |= h5a_read(g, "enbw_Hz", H5T_NATIVE_DOUBLE, &s->enbw_Hz);
	rc |= h5a_read(g, "nenbw_bins", H5T_NATIVE_DOUBLE, &s->nenbw_bins);
	rc |= h5a_read(g, "coherent_gain", H5T_NATIVE_DOUBLE, &s->coherent_gain);
	rc |= h5a_read(g, "window_sum", H5T_NATIVE_DOUBLE, &s->window_sum);
	rc |= h5a_read(g, "window_sum_sq", H5T_NATIVE_DOUBLE, &s->window_sum_sq);
	rc |= h5a_read(g, "time_from_s", H5T_NATIVE_DOUBLE, &s->time_from_s);
	rc |= h5a_read(g, "time_to_s", H5T_NATIVE_DOUBLE, &s->time_to_s);
	rc |= h5a_read_str(g, "unit", s->unit, sizeof(s->unit));
	return rc;
}

/* Reads a dataset of exactly the given shape. */
static int read_array(hid_t g, const char *name, int rank,
		      const hsize_t *want, double *out)
{
	hid_t d, sp;
	hsize_t dims[2] = { 0, 0 };
	int rc = -1;

	if (H5Lexists(g, name, H5P_DEFAULT) <= 0)
		return -1;
	d = H5Dopen2(g, name, H5P_DEFAULT);
	if (d < 0)
		return -1;
	sp = H5Dget_space(d);
	if (H5Sget_simple_extent_ndims(sp) == rank) {
		H5Sget_simple_extent_dims(sp, dims, NULL);
		if (dims[0] == want[0] && (rank == 1 || dims[1] == want[1]))
			rc = H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
				     H5P_DEFAULT, out) < 0 ? -1 : 0;
	}
	H5Sclose(sp);
	H5Dclose(d);
	return rc;
}

/* Number of records of a 1-D table, or -1. */
static long table_len(hid_t f, const char *name)
{
	hid_t d, sp;
	hsize_t n = 0;
	long r = -1;

	if (H5Lexists(f, name, H5P_DEFAULT) <= 0)
		return -1;
	d = H5Dopen2(f, name, H5P_DEFAULT);
	sp = H5Dget_space(d);
	if (H5Sget_simple_extent_ndims(sp) == 1) {
		H5Sget_simple_extent_dims(sp, &n, NULL);
		r = (long)n;
	}
	H5Sclose(sp);
	H5Dclose(d);
	return r;
}

static int read_table(hid_t f, const char *name, hid_t type, void *recs)
{
	hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
	int rc;

	if (d < 0)
		return -1;
	rc = H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, recs) < 0 ? -1 : 0;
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

static int read_root(hid_t f, struct specfile *s, const char *path,
		     struct dl_err *err)
{
	char fmt[64] = "";
	int64_t ver = 0;

	if (h5a_read_str(f, "format", fmt, sizeof(fmt)) || strcmp(fmt, SF_FORMAT_NAME))
		return dl_fail(err, DL_EINVAL, "%s: not a ditherlab spectrum file (root attribute format is '%s')",
			       path, fmt);
	if (h5a_read(f, "format_version", H5T_NATIVE_INT64, &ver) || ver != SF_FORMAT_VERSION)
		return dl_fail(err, DL_EINVAL, "%s: unsupported spectrum file version %lld",
			       path, (long long)ver);
	h5a_read_str(f, "ditherlab_version", s->ditherlab_version, sizeof(s->ditherlab_version));
	h5a_read_str(f, "created_utc", s->created_utc, sizeof(s->created_utc));
	h5a_read_str(f, "command_line", s->command_line, sizeof(s->command_line));
	h5a_read_str(f, "source_file", s->source_file, sizeof(s->source_file));
	h5a_read_str(f, "source_sha256", s->source_sha256, sizeof(s->source_sha256));
	h5a_read_str(f, "run_label", s->run_label, sizeof(s->run_label));
	h5a_read_str(f, "imu_serial", s->imu_serial, sizeof(s->imu_serial));
	return 0;
}

static int read_body(hid_t f, struct specfile *s, const char *path,
		     struct dl_err *err)
{
	struct specfile hdr;
	long nch = table_len(f, "channels"), ng = table_len(f, "gyros"), nl;
	hid_t g;
	int rc;

	if (nch < 0 || ng < 0 || ng > CHT_MAX_GYROS || H5Lexists(f, "spectrum", H5P_DEFAULT) <= 0)
		return dl_fail(err, DL_EINVAL, "%s: /channels, /gyros or /spectrum missing or malformed", path);
	g = H5Gopen2(f, "spectrum", H5P_DEFAULT);
	nl = table_len(g, "frequency_Hz");
	if (nl < 3) {
		H5Gclose(g);
		return dl_fail(err, DL_EINVAL, "%s: /spectrum/frequency_Hz missing or shorter than 3 lines", path);
	}
	memset(&hdr, 0, sizeof(hdr));
	rc = read_settings(g, &hdr);
	/* keep the provenance read_root() stored; sf_alloc clears *s */
	memcpy((char *)&hdr + offsetof(struct specfile, ditherlab_version),
	       (char *)s + offsetof(struct specfile, ditherlab_version),
	       sizeof(*s) - offsetof(struct specfile, ditherlab_version));
	sf_alloc(s, (int)nch, (size_t)nl, H5Lexists(g, "asd", H5P_DEFAULT) > 0);
	memcpy(s, &hdr, offsetof(struct specfile, n_lines));
	memcpy((char *)s + offsetof(struct specfile, ditherlab_version),
	       (char *)&hdr + offsetof(struct specfile, ditherlab_version),
	       sizeof(*s) - offsetof(struct specfile, ditherlab_version));
	hsize_t d1[1] = { (hsize_t)nl }, d2[2] = { (hsize_t)nch, (hsize_t)nl };
	rc |= read_array(g, "frequency_Hz", 1, d1, s->freq_Hz);
	rc |= read_array(g, "peak", 2, d2, s->peak);
	rc |= read_array(g, "rms", 2, d2, s->rms);
	rc |= read_array(g, "psd", 2, d2, s->psd);
	if (s->asd)
		rc |= read_array(g, "asd", 2, d2, s->asd);
	H5Gclose(g);
	if (rc)
		return dl_fail(err, DL_EINVAL, "%s: /spectrum attributes or arrays missing or of the wrong shape", path);
	if (read_meta_tables(f, s, nch, ng))
		return dl_fail(err, DL_EINVAL, "%s: cannot read /channels or /gyros", path);
	if (!(s->resolution_Hz > 0) || s->segment_length < 3)
		return dl_fail(err, DL_EINVAL, "%s: resolution or segment length out of range", path);
	return 0;
}

int sf_read(const char *path, struct specfile *s, struct dl_err *err)
{
	hid_t f;
	int rc;

	memset(s, 0, sizeof(*s));
	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
	f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
	if (f < 0)
		return dl_fail(err, DL_EINVAL, "%s: cannot open as an HDF5 file", path);
	rc = read_root(f, s, path, err);
	if (!rc)
		rc = read_body(f, s, path, err);
	H5Fclose(f);
	return rc;
}

bool sf_probe(const char *path)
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
	return !strcmp(fmt, SF_FORMAT_NAME);
}

/* ------------------------------------------------------------ CSV */

int sf_write_csv(const char *path, const struct specfile *s,
		 const char *quantity, bool force, struct dl_err *err)
{
	struct outfile of;
	const char *unit;
	const double *v = sf_quantity(s, quantity, &unit);
	FILE *f;
	int rc;

	if (!v)
		return dl_fail(err, DL_EINVAL, "no '%s' spectrum to export (use peak, rms, psd or asd)", quantity);
	if ((rc = outfile_begin_stream(&of, path, force, err)))
		return rc;
	f = outfile_fopen(&of);
	if (!f) {
		outfile_abort(&of);
		return dl_fail(err, DL_EIO, "%s: cannot create", path);
	}
	fprintf(f, "frequency_Hz");
	for (int c = 0; c < s->n_channels; c++)
		fprintf(f, ",point %d %c %s (%s)", s->ch[c].point, s->ch[c].axis,
			quantity, unit);
	fputc('\n', f);
	for (size_t k = 0; k < s->n_lines; k++) {
		fprintf(f, "%.6f", s->freq_Hz[k]);
		for (int c = 0; c < s->n_channels; c++)
			fprintf(f, ",%.9e", v[(size_t)c * s->n_lines + k]);
		fputc('\n', f);
	}
	if (fclose(f) != 0) {
		outfile_abort(&of);
		return dl_fail(err, DL_EIO, "%s: write failed", path);
	}
	return outfile_commit(&of, err);
}

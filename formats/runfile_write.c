/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile_write.c - the run-file writer (see runfile.h, runfile.md).
 *
 * Every object of the schema is created in rf_create, before SWMR writing
 * starts, because a SWMR writer may only append to existing datasets or
 * overwrite their data.  Accelerometer rows fill one chunk (one second of
 * data) at a time; full chunks are shuffled and deflated on worker threads
 * (chunkpack.h) and written in order with H5Dwrite_chunk, so the caller's
 * thread does not wait for compression.  rf_flush also writes the partial
 * chunk (padded with the fill value, rewritten whole once it fills), so a
 * crash loses at most what came after the last flush.  Counters,
 * completeness and the status record are small fixed-size datasets
 * rewritten at each flush.
 */
#include "runfile_schema.h"
#include "../common/outfile.h"
#include "chunkpack.h"
#include "h5attr.h"
#include "provenance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define RLG_CHUNK 256
#define TABLE_CHUNK 64

struct rf_writer {
	hid_t file;
	hid_t counts, rlg_counts, rlg_valid, rlg_second;
	hid_t gaps, events, rejects, frames, complete, status;
	struct outfile out;
	bool swmr;
	int nch, ngyro, npoints;
	size_t chunk_rows;
	struct chunkpack *pack; /* compresses full chunks on threads */
	int32_t *buf;           /* the chunk being filled */
	size_t nbuf;            /* rows in it */
	int64_t chunk_index;    /* which chunk of the dataset it is */
	int64_t rows_written;   /* extent of the dataset */
	uint8_t *partial;       /* compressed partial chunk (flush) */
	int32_t *padded;        /* partial chunk padded with fill */
	int64_t rlg_seconds;
	int64_t rlg_next_second; /* expected DAQ second of the next row */
	int64_t expected_rows, expected_seconds;
	int64_t n_gaps, n_events, n_rejects;
	int64_t *gap_samples; /* per group: samples covered by gaps */
	int64_t *gyro_valid;  /* per gyro: valid seconds */
	uint64_t frames_by_cause[RF_FRAMES_NCAUSES];
	char path[4096];
};

/* The caller's thread is busy producing the data (a capture or an import
 * parsing its input), so compression gets the other cores, at least one. */
static int compress_threads(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN) - 1;
	return n < 1 ? 1 : n > 4 ? 4 : (int)n;
}

/* ---- small HDF5 helpers ---- */

static size_t chunk_bytes(const struct rf_writer *w)
{
	return w->chunk_rows * (size_t)w->nch * sizeof(int32_t);
}


static int h5fail(struct dl_err *err, const char *path, const char *what)
{
	return dl_fail(err, DL_EIO, "%s: cannot %s (HDF5 error)", path, what);
}

static int attr_string(hid_t loc, const char *name, const char *value)
{
	return h5a_write_str(loc, name, value ? value : "");
}

static int attr_int32(hid_t loc, const char *name, int32_t v)
{
	return h5a_write(loc, name, H5T_NATIVE_INT32, &v);
}

/* A growable chunked dataset, rank 1 or 2 (second dim fixed). */
static hid_t create_growable(hid_t file, const char *path, hid_t type, int rank, hsize_t cols,
			     hsize_t chunk_rows, bool compress, const void *fill)
{
	hsize_t dims[2] = { 0, cols }, maxd[2] = { H5S_UNLIMITED, cols };
	hsize_t chunk[2] = { chunk_rows, cols };
	hid_t sp = H5Screate_simple(rank, dims, maxd);
	hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
	hid_t d;

	H5Pset_chunk(dcpl, rank, chunk);
	if (compress) {
		H5Pset_shuffle(dcpl);
		H5Pset_deflate(dcpl, RF_DEFLATE_LEVEL);
	}
	if (fill)
		H5Pset_fill_value(dcpl, type, fill);
	d = H5Dcreate2(file, path, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
	H5Pclose(dcpl);
	H5Sclose(sp);
	return d;
}

/* A fixed-size dataset written now (and possibly rewritten later). */
static hid_t create_fixed(hid_t file, const char *path, hid_t type, int rank, const hsize_t *dims,
			  const void *data)
{
	hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
	hid_t d = H5Dcreate2(file, path, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	if (d >= 0 && data && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
		H5Dclose(d);
		d = -1;
	}
	H5Sclose(sp);
	return d;
}

/* Appends n rows (of `cols` elements, cols=0 for rank 1) at row `at`. */
static int append_rows(hid_t d, hid_t type, int64_t at, size_t n, hsize_t cols, const void *data)
{
	int rank = cols ? 2 : 1;
	hsize_t newd[2] = { (hsize_t)at + n, cols };
	hsize_t start[2] = { (hsize_t)at, 0 }, count[2] = { n, cols };
	hid_t fsp, msp;
	herr_t rc;

	if (n == 0)
		return 0;
	if (H5Dset_extent(d, newd) < 0)
		return -1;
	fsp = H5Dget_space(d);
	H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start, NULL, count, NULL);
	msp = H5Screate_simple(rank, count, NULL);
	rc = H5Dwrite(d, type, msp, fsp, H5P_DEFAULT, data);
	H5Sclose(msp);
	H5Sclose(fsp);
	return rc < 0 ? -1 : 0;
}

/* Appends one record of a compound table (gaps, events, rejects) at row
 * *n and counts it; "cannot WHAT" when HDF5 fails. */
static int append_record(struct rf_writer *w, hid_t d, hid_t (*type)(void), int64_t *n,
			 const void *rec, const char *what, struct dl_err *err)
{
	hid_t t = type();
	int rc = append_rows(d, t, *n, 1, 0, rec);

	H5Tclose(t);
	if (rc < 0)
		return h5fail(err, w->path, what);
	(*n)++;
	return 0;
}

/* ---- creation ---- */

static int write_run_group(hid_t file, const struct rf_run_info *info)
{
	hid_t g = H5Gcreate2(file, RFP_RUN, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	struct rf_run_info empty = { .temperature_C = NAN };
	char iso[40];
	int rc = 0;

	if (g < 0)
		return -1;
	if (!info)
		info = &empty;
	dl_utc_format(info->start_unix_ns, iso);
	rc |= attr_string(g, "imu_serial", info->imu_serial);
	rc |= attr_string(g, "label", info->label);
	rc |= attr_string(g, "operator", info->operator_name);
	rc |= attr_string(g, "test_number", info->test_number);
	rc |= attr_string(g, "location", info->location);
	rc |= attr_string(g, "description", info->description);
	rc |= h5a_write_f64(g, "temperature_C", info->temperature_C);
	rc |= attr_string(g, "start_time_utc", iso);
	rc |= h5a_write_i64(g, "start_time_unix_ns", info->start_unix_ns);
	H5Gclose(g);
	return rc;
}

static int write_channel_tables(struct rf_writer *w, const struct chantab *t)
{
	hsize_t n = (hsize_t)t->n_channels, ng = (hsize_t)t->n_gyros;
	struct rfs_channel *rec = dl_calloc(n, sizeof(*rec));
	struct rfs_gyro *grec = dl_calloc(ng ? ng : 1, sizeof(*grec));
	double *conv = dl_calloc(n, sizeof(double));
	double *off = dl_calloc(n, sizeof(double));
	hid_t ct = rfs_channel_type(), gt = rfs_gyro_type(), d;
	int rc = 0;

	for (hsize_t i = 0; i < n; i++) {
		const struct cht_channel *c = &t->ch[i];
		rec[i].index = c->index;
		dl_strlcpy(rec[i].name, c->name, sizeof(rec[i].name));
		rec[i].point = c->point;
		rec[i].axis[0] = c->axis;
		rec[i].sign = c->sign;
		rec[i].sensitivity_mV_per_g = c->sensitivity_mV_per_g;
		rec[i].full_scale_V = c->full_scale_V;
		memcpy(rec[i].position_mm, c->position_mm, sizeof(c->position_mm));
		dl_strlcpy(rec[i].serial, c->serial, sizeof(rec[i].serial));
		dl_strlcpy(rec[i].signal, c->signal, sizeof(rec[i].signal));
		rec[i].audio_channel = c->audio_channel;
		rec[i].conversion = conv[i] = c->conversion;
		rec[i].offset = off[i] = c->offset;
	}
	for (hsize_t g = 0; g < ng; g++) {
		const struct cht_gyro *gy = &t->gyro[g];
		grec[g].index = gy->index;
		dl_strlcpy(grec[g].name, gy->name, sizeof(grec[g].name));
		grec[g].axis[0] = gy->axis;
		grec[g].dither_Hz = gy->dither_Hz;
		grec[g].scale_arcsec_per_count = gy->scale_arcsec_per_count;
		dl_strlcpy(grec[g].serial, gy->serial, sizeof(grec[g].serial));
		dl_strlcpy(grec[g].signal, gy->signal, sizeof(grec[g].signal));
	}
	if ((d = create_fixed(w->file, RFP_CHANNELS, ct, 1, &n, rec)) < 0)
		rc = -1;
	else
		H5Dclose(d);
	if ((d = create_fixed(w->file, RFP_CONVERSION, H5T_NATIVE_DOUBLE, 1, &n, conv)) < 0)
		rc = -1;
	else {
		rc |= attr_string(d, "unit", "m/s^2 per count");
		H5Dclose(d);
	}
	if ((d = create_fixed(w->file, RFP_OFFSET, H5T_NATIVE_DOUBLE, 1, &n, off)) < 0)
		rc = -1;
	else {
		rc |= attr_string(d, "unit", "m/s^2");
		H5Dclose(d);
	}
	if ((d = create_fixed(w->file, RFP_GYROS, gt, 1, &ng, grec)) < 0)
		rc = -1;
	else
		H5Dclose(d);
	H5Tclose(ct);
	H5Tclose(gt);
	free(rec);
	free(grec);
	free(conv);
	free(off);
	return rc;
}

static int create_groups(struct rf_writer *w, const struct chantab *t)
{
	hid_t g;
	int rc = 0;
	int32_t missing = RF_MISSING;

	g = H5Gcreate2(w->file, RFP_ACCEL, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	if (g < 0)
		return -1;
	rc |= h5a_write_f64(g, "sample_rate_Hz", t->sample_rate_Hz);
	rc |= attr_int32(g, "n_channels", t->n_channels);
	rc |= attr_int32(g, "missing_value", missing);
	rc |= attr_string(g, "unit", "m/s^2");
	H5Gclose(g);
	g = H5Gcreate2(w->file, RFP_RLG, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	if (g < 0)
		return -1;
	rc |= h5a_write_f64(g, "rate_Hz", t->rlg_rate_Hz);
	rc |= attr_int32(g, "n_gyros", t->n_gyros);
	rc |= attr_string(g, "unit",
			  "counts per interval; x scale_arcsec_per_count / interval = deg/h");
	H5Gclose(g);
	g = H5Gcreate2(w->file, RFP_QUALITY, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	if (g < 0)
		return -1;
	H5Gclose(g);
	return rc;
}

static int create_datasets(struct rf_writer *w)
{
	int32_t missing = RF_MISSING;
	hid_t gt = rfs_gap_type(), et = rfs_event_type(), rt = rfs_reject_type();
	hid_t ft = rfs_frames_type(), ct = rfs_complete_type(), st = rfs_status_type();
	hsize_t nf = RF_FRAMES_NCAUSES, nc = (hsize_t)(w->npoints + w->ngyro);
	struct rfs_frames fr[RF_FRAMES_NCAUSES] = { { "", 0 } };
	struct rfs_complete *cr = dl_calloc(nc ? nc : 1, sizeof(*cr));
	struct rfs_status status = { 0 };
	hsize_t gcols = (hsize_t)(w->ngyro ? w->ngyro : 1);
	int rc = 0;

	for (int i = 0; i < RF_FRAMES_NCAUSES; i++)
		dl_strlcpy(fr[i].cause, rf_frame_cause_names[i], sizeof(fr[i].cause));
	w->counts = create_growable(w->file, RFP_COUNTS, H5T_NATIVE_INT32, 2, (hsize_t)w->nch,
				    w->chunk_rows, true, &missing);
	w->rlg_counts = create_growable(w->file, RFP_RLG_COUNTS, H5T_NATIVE_INT32, 2, gcols,
					RLG_CHUNK, true, NULL);
	w->rlg_valid = create_growable(w->file, RFP_RLG_VALID, H5T_NATIVE_UINT8, 2, gcols,
				       RLG_CHUNK, true, NULL);
	w->rlg_second = create_growable(w->file, RFP_RLG_SECOND, H5T_NATIVE_INT64, 1, 0, RLG_CHUNK,
					true, NULL);
	w->gaps = create_growable(w->file, RFP_GAPS, gt, 1, 0, TABLE_CHUNK, false, NULL);
	w->events = create_growable(w->file, RFP_EVENTS, et, 1, 0, TABLE_CHUNK, false, NULL);
	w->rejects = create_growable(w->file, RFP_REJECTS, rt, 1, 0, TABLE_CHUNK, false, NULL);
	w->frames = create_fixed(w->file, RFP_FRAMES, ft, 1, &nf, fr);
	w->complete = create_fixed(w->file, RFP_COMPLETE, ct, 1, &nc, cr);
	w->status = create_fixed(w->file, RFP_STATUS, st, 0, NULL, &status);
	if (w->counts < 0 || w->rlg_counts < 0 || w->rlg_valid < 0 || w->rlg_second < 0 ||
	    w->gaps < 0 || w->events < 0 || w->rejects < 0 || w->frames < 0 || w->complete < 0 ||
	    w->status < 0)
		rc = -1;
	if (w->counts >= 0)
		rc |= attr_string(w->counts, "unit",
				  "counts (x /accel/conversion + /accel/offset = m/s^2)");
	free(cr);
	H5Tclose(gt);
	H5Tclose(et);
	H5Tclose(rt);
	H5Tclose(ft);
	H5Tclose(ct);
	H5Tclose(st);
	return rc;
}

static void close_handles(struct rf_writer *w)
{
	hid_t *ds[] = { &w->counts, &w->rlg_counts, &w->rlg_valid, &w->rlg_second, &w->gaps,
			&w->events, &w->rejects,    &w->frames,    &w->complete,   &w->status };
	for (size_t i = 0; i < sizeof(ds) / sizeof(ds[0]); i++)
		if (*ds[i] > 0) {
			H5Dclose(*ds[i]);
			*ds[i] = -1;
		}
	if (w->file > 0) {
		H5Fclose(w->file);
		w->file = -1;
	}
}

static void free_writer(struct rf_writer *w)
{
	chunkpack_destroy(w->pack);
	free(w->partial);
	free(w->padded);
	free(w->gap_samples);
	free(w->gyro_valid);
	free(w);
}

struct rf_writer *rf_create(const char *path, const struct chantab *t,
			    const struct rf_run_info *info, const struct provenance *prov,
			    unsigned flags, struct dl_err *err)
{
	struct rf_writer *w;
	hid_t fapl, fcpl, root;
	char iso[32];
	int rc = 0;

	rfs_quiet_hdf5();
	if (t->n_channels <= 0 || t->sample_rate_Hz <= 0) {
		dl_fail(err, DL_EUSAGE, "%s: channel table has no channels or no sample rate",
			path);
		return NULL;
	}
	w = dl_calloc(1, sizeof(*w));
	w->file = w->counts = w->rlg_counts = w->rlg_valid = w->rlg_second = -1;
	w->gaps = w->events = w->rejects = w->frames = w->complete = w->status = -1;
	w->swmr = flags & RF_CREATE_SWMR;
	w->nch = t->n_channels;
	w->ngyro = t->n_gyros;
	w->npoints = t->n_points;
	w->expected_rows = w->expected_seconds = -1;
	w->rlg_next_second = -1;
	w->chunk_rows = (size_t)llround(t->sample_rate_Hz);
	if (w->chunk_rows < 256)
		w->chunk_rows = 256;
	w->pack = chunkpack_create(chunk_bytes(w), sizeof(int32_t), RF_DEFLATE_LEVEL,
				   compress_threads());
	if (!w->pack) {
		dl_fail(err, DL_EIO, "%s: cannot start compression threads", path);
		free_writer(w);
		return NULL;
	}
	w->buf = chunkpack_slot(w->pack);
	w->partial = dl_malloc(2 * chunk_bytes(w) + 1024);
	w->padded = dl_malloc(chunk_bytes(w));
	w->gap_samples = dl_calloc((size_t)w->npoints + 1, sizeof(int64_t));
	w->gyro_valid = dl_calloc((size_t)w->ngyro + 1, sizeof(int64_t));
	dl_strlcpy(w->path, path, sizeof(w->path));

	/* Every output is made under a temporary name.  A live capture's
	 * file takes its name once its schema is complete and SWMR writing
	 * has begun, and is then written in place so readers can follow it;
	 * any other output only appears under its name once complete. */
	fapl = H5Pcreate(H5P_FILE_ACCESS);
	H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110);
	fcpl = H5Pcreate(H5P_FILE_CREATE);
	w->file = h5f_create_output(&w->out, path, flags & RF_CREATE_FORCE, fcpl, fapl, err);
	H5Pclose(fapl);
	H5Pclose(fcpl);
	if (w->file < 0)
		goto fail;
	root = H5Gopen2(w->file, "/", H5P_DEFAULT);
	dl_utc_now(iso, NULL);
	rc |= attr_string(root, "format", RF_FORMAT_NAME);
	rc |= attr_int32(root, "format_version", RF_FORMAT_VERSION);
	rc |= attr_string(root, "ditherlab_version", DITHERLAB_VERSION);
	rc |= attr_string(root, "created_utc", iso);
	H5Gclose(root);
	rc |= write_run_group(w->file, info);
	rc |= prov_write_h5(w->file, prov);
	rc |= create_groups(w, t);
	rc |= write_channel_tables(w, t);
	rc |= create_datasets(w);
	if (rc) {
		h5fail(err, path, "create the run-file objects");
		goto fail;
	}
	if (w->swmr &&
	    (H5Fflush(w->file, H5F_SCOPE_GLOBAL) < 0 || H5Fstart_swmr_write(w->file) < 0)) {
		h5fail(err, path, "start SWMR writing");
		goto fail;
	}
	/* the open file keeps its descriptor across the rename; now, not
	 * at the command's end: readers follow a live file */
	if (w->swmr && outfile_commit_now(&w->out, err) < 0)
		goto fail;
	return w;
fail:
	close_handles(w);
	outfile_abort(&w->out);
	free_writer(w);
	return NULL;
}

/* ---- appending ---- */

/* Puts compressed chunk `index` into /accel/counts, growing the dataset to
 * `rows` rows if it is shorter. */
static int put_chunk(struct rf_writer *w, int64_t index, const void *data, size_t size,
		     int64_t rows, struct dl_err *err)
{
	hsize_t offset[2] = { (hsize_t)index * w->chunk_rows, 0 };
	hsize_t dims[2] = { (hsize_t)rows, (hsize_t)w->nch };

	if (size == 0)
		return h5fail(err, w->path, "compress a sample chunk");
	if (rows > w->rows_written) {
		if (H5Dset_extent(w->counts, dims) < 0)
			return h5fail(err, w->path, "extend /accel/counts");
		w->rows_written = rows;
	}
	if (H5Dwrite_chunk(w->counts, H5P_DEFAULT, 0, offset, size, data) < 0)
		return h5fail(err, w->path, "write accelerometer samples");
	return 0;
}

/* Writes the chunks the threads have finished, in order; with wait, all
 * of them. */
static int collect_chunks(struct rf_writer *w, int wait, struct dl_err *err)
{
	struct chunkpack_result res;

	while (chunkpack_done(w->pack, wait, &res)) {
		int rc = put_chunk(w, res.index, res.data, res.size,
				   (res.index + 1) * (int64_t)w->chunk_rows, err);
		chunkpack_release(w->pack);
		if (rc)
			return rc;
	}
	return 0;
}

/* The chunk being filled is full: queue it and take a fresh buffer. */
static int submit_chunk(struct rf_writer *w, struct dl_err *err)
{
	int rc;

	chunkpack_submit(w->pack, w->chunk_index);
	w->chunk_index++;
	w->nbuf = 0;
	rc = collect_chunks(w, 0, err);
	while (rc == 0 && !(w->buf = chunkpack_slot(w->pack)))
		rc = collect_chunks(w, 1, err);
	return rc;
}

/* Writes everything appended so far, the partial chunk included (padded
 * with the fill value; it is written again, whole, once it fills up). */
static int write_buffer(struct rf_writer *w, struct dl_err *err)
{
	size_t nb = chunk_bytes(w), used = w->nbuf * (size_t)w->nch, size;
	int rc = collect_chunks(w, 1, err);

	if (rc || w->nbuf == 0)
		return rc;
	memcpy(w->padded, w->buf, used * sizeof(int32_t));
	for (size_t i = used; i < nb / sizeof(int32_t); i++)
		w->padded[i] = RF_MISSING;
	size = chunkpack_one(w->padded, nb, sizeof(int32_t), RF_DEFLATE_LEVEL, w->partial,
			     2 * nb + 1024);
	return put_chunk(w, w->chunk_index, w->partial, size,
			 w->chunk_index * (int64_t)w->chunk_rows + (int64_t)w->nbuf, err);
}

int rf_append_accel(struct rf_writer *w, const int32_t *rows, size_t nrows, struct dl_err *err)
{
	size_t rowsz = (size_t)w->nch;

	while (nrows > 0) {
		size_t take = w->chunk_rows - w->nbuf;
		if (take > nrows)
			take = nrows;
		memcpy(w->buf + w->nbuf * rowsz, rows, take * rowsz * sizeof(int32_t));
		w->nbuf += take;
		rows += take * rowsz;
		nrows -= take;
		if (w->nbuf == w->chunk_rows && submit_chunk(w, err) < 0)
			return err ? err->code : DL_EIO;
	}
	return 0;
}

int rf_append_rlg(struct rf_writer *w, int64_t first_second, const int32_t *counts,
		  const uint8_t *valid, size_t n, struct dl_err *err)
{
	size_t ng = (size_t)w->ngyro;
	int32_t *c;
	int64_t *sec;
	int rc = 0;

	if (n == 0)
		return 0;
	if (ng == 0)
		return dl_fail(err, DL_EUSAGE, "%s: RLG data for a run without gyros", w->path);
	if (w->rlg_next_second >= 0 && first_second != w->rlg_next_second)
		return dl_fail(err, DL_EUSAGE,
			       "%s: RLG second %lld does not continue the series (expected %lld)",
			       w->path, (long long)first_second, (long long)w->rlg_next_second);
	c = dl_malloc(n * ng * sizeof(*c));
	sec = dl_malloc(n * sizeof(*sec));
	for (size_t i = 0; i < n; i++) {
		sec[i] = first_second + (int64_t)i;
		for (size_t g = 0; g < ng; g++) {
			bool ok = valid[i * ng + g] != 0;
			c[i * ng + g] = ok ? counts[i * ng + g] : 0;
			w->gyro_valid[g] += ok;
		}
	}
	if (append_rows(w->rlg_counts, H5T_NATIVE_INT32, w->rlg_seconds, n, ng, c) < 0 ||
	    append_rows(w->rlg_valid, H5T_NATIVE_UINT8, w->rlg_seconds, n, ng, valid) < 0 ||
	    append_rows(w->rlg_second, H5T_NATIVE_INT64, w->rlg_seconds, n, 0, sec) < 0)
		rc = h5fail(err, w->path, "write RLG data");
	free(c);
	free(sec);
	if (rc)
		return rc;
	w->rlg_seconds += (int64_t)n;
	w->rlg_next_second = first_second + (int64_t)n;
	return 0;
}

int rf_record_gap(struct rf_writer *w, const struct rf_gap *g, struct dl_err *err)
{
	if (g->count <= 0 || g->first < 0)
		return dl_fail(err, DL_EUSAGE, "%s: empty or negative gap", w->path);
	if (g->group >= 1 && g->group <= w->npoints)
		w->gap_samples[g->group] += g->count;
	else if (g->group < RF_GROUP_GYRO_BASE || g->group >= RF_GROUP_GYRO_BASE + w->ngyro)
		return dl_fail(err, DL_EUSAGE, "%s: gap for unknown channel group %d", w->path,
			       g->group);
	return append_record(w, w->gaps, rfs_gap_type, &w->n_gaps, g, "write a gap record", err);
}

int rf_record_event(struct rf_writer *w, const struct rf_event *e, struct dl_err *err)
{
	return append_record(w, w->events, rfs_event_type, &w->n_events, e, "write an event", err);
}

int rf_record_reject(struct rf_writer *w, const struct rf_reject *r, struct dl_err *err)
{
	if (w->n_rejects >= RF_MAX_REJECT_EXAMPLES)
		return 0;
	return append_record(w, w->rejects, rfs_reject_type, &w->n_rejects, r,
			     "write a rejected-record example", err);
}

int rf_set_source_sha256(struct rf_writer *w, const char *hex, struct dl_err *err)
{
	if (w->swmr)
		return dl_fail(err, DL_EUSAGE,
			       "%s: provenance is fixed once SWMR writing has started", w->path);
	return prov_set_sha256_h5(w->file, hex) < 0
		     ? h5fail(err, w->path, "write /provenance source_sha256")
		     : 0;
}

void rf_count_frames(struct rf_writer *w, enum rf_frame_cause cause, uint64_t n)
{
	if ((unsigned)cause < RF_FRAMES_NCAUSES)
		w->frames_by_cause[cause] += n;
}

void rf_set_expected(struct rf_writer *w, int64_t accel_rows, int64_t rlg_seconds)
{
	w->expected_rows = accel_rows;
	w->expected_seconds = rlg_seconds;
}

int64_t rf_accel_rows(const struct rf_writer *w)
{
	return w->chunk_index * (int64_t)w->chunk_rows + (int64_t)w->nbuf;
}

int64_t rf_rlg_seconds(const struct rf_writer *w)
{
	return w->rlg_seconds;
}

/* ---- flushing ---- */

static int write_summaries(struct rf_writer *w, bool closing)
{
	struct rfs_frames fr[RF_FRAMES_NCAUSES];
	size_t nc = (size_t)(w->npoints + w->ngyro);
	struct rfs_complete *cr = dl_calloc(nc ? nc : 1, sizeof(*cr));
	int64_t rows = rf_accel_rows(w);
	int64_t exp_rows = w->expected_rows >= 0 ? w->expected_rows : rows;
	int64_t exp_sec = w->expected_seconds >= 0 ? w->expected_seconds : w->rlg_seconds;
	struct rfs_status st;
	hid_t ft, ct, stt;
	int rc = 0;

	if (exp_rows < rows)
		exp_rows = rows;
	if (exp_sec < w->rlg_seconds)
		exp_sec = w->rlg_seconds;
	for (int i = 0; i < RF_FRAMES_NCAUSES; i++) {
		dl_strlcpy(fr[i].cause, rf_frame_cause_names[i], sizeof(fr[i].cause));
		fr[i].count = w->frames_by_cause[i];
	}
	for (int p = 0; p < w->npoints; p++) {
		cr[p].group = p + 1;
		rf_group_name(p + 1, cr[p].name, sizeof(cr[p].name));
		cr[p].expected = exp_rows;
		cr[p].received = rows - w->gap_samples[p + 1];
		if (cr[p].received < 0)
			cr[p].received = 0;
	}
	for (int g = 0; g < w->ngyro; g++) {
		struct rfs_complete *c = &cr[w->npoints + g];
		c->group = RF_GROUP_GYRO_BASE + g;
		rf_group_name(c->group, c->name, sizeof(c->name));
		c->expected = exp_sec;
		c->received = w->gyro_valid[g];
	}
	for (size_t i = 0; i < nc; i++)
		cr[i].fraction = cr[i].expected ? (double)cr[i].received / (double)cr[i].expected
						: 1.0;
	st.closed_cleanly = closing;
	st.accel_rows = rows;
	st.rlg_seconds = w->rlg_seconds;
	st.expected_rows = exp_rows;
	st.expected_rlg_seconds = exp_sec;
	dl_utc_now(NULL, &st.last_flush_unix_ns);
	ft = rfs_frames_type();
	ct = rfs_complete_type();
	stt = rfs_status_type();
	if (H5Dwrite(w->frames, ft, H5S_ALL, H5S_ALL, H5P_DEFAULT, fr) < 0 ||
	    (nc && H5Dwrite(w->complete, ct, H5S_ALL, H5S_ALL, H5P_DEFAULT, cr) < 0) ||
	    H5Dwrite(w->status, stt, H5S_ALL, H5S_ALL, H5P_DEFAULT, &st) < 0)
		rc = -1;
	H5Tclose(ft);
	H5Tclose(ct);
	H5Tclose(stt);
	free(cr);
	return rc;
}

/* Two flushes: the samples (and the datasets' new extents) are on disk
 * before the status record that counts them is written, so a kill at
 * any moment leaves status rows <= dataset rows, never more (a kill
 * between the two leaves the previous status: fewer rows than stored). */
int rf_flush(struct rf_writer *w, struct dl_err *err)
{
	if (write_buffer(w, err) < 0)
		return err ? err->code : DL_EIO;
	if (H5Fflush(w->file, H5F_SCOPE_GLOBAL) < 0)
		return h5fail(err, w->path, "flush");
	if (write_summaries(w, false) < 0)
		return h5fail(err, w->path, "write the quality records");
	if (H5Fflush(w->file, H5F_SCOPE_GLOBAL) < 0)
		return h5fail(err, w->path, "flush");
	return 0;
}

int rf_close(struct rf_writer *w, struct dl_err *err)
{
	int rc = 0;

	if (!w)
		return 0;
	if (write_buffer(w, err) < 0)
		rc = err ? err->code : DL_EIO;
	else if (write_summaries(w, true) < 0)
		rc = h5fail(err, w->path, "write the quality records");
	close_handles(w);
	if (!w->swmr) {
		if (rc == 0)
			rc = outfile_commit(&w->out, err);
		else
			outfile_abort(&w->out);
	}
	free_writer(w);
	return rc;
}

/* An in-place (SWMR) file may have been read already: it is never
 * deleted, only brought as far as it goes (samples, then the status,
 * still closed_cleanly = 0) and closed.  If writing fails (a full disk),
 * the file is left as its last flush made it: closing it would write a
 * superblock claiming space that never reached the disk (a "truncated"
 * file no reader opens), and libhdf5 1.10 crashes closing a file whose
 * flush failed; its handles are dropped instead (rfs_quiet_hdf5 turns off
 * the library's exit hook, which would close it). */
void rf_abort(struct rf_writer *w)
{
	if (!w)
		return;
	if (w->swmr) {
		struct dl_err e2 = DL_ERR_INIT;
		if (write_buffer(w, &e2) < 0 || H5Fflush(w->file, H5F_SCOPE_GLOBAL) < 0 ||
		    write_summaries(w, false) < 0 || H5Fflush(w->file, H5F_SCOPE_GLOBAL) < 0)
			w->file = w->counts = w->rlg_counts = w->rlg_valid = w->rlg_second =
				w->gaps = w->events = w->rejects = w->frames = w->complete =
					w->status = -1;
	}
	close_handles(w);
	if (!w->swmr)
		outfile_abort(&w->out);
	free_writer(w);
}

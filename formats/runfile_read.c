/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile_read.c - the run-file reader (see runfile.h, runfile.md).
 *
 * Opening reads the small things (metadata, channel table, provenance) into
 * memory once; sample data is read on demand by hyperslab so any range of a
 * run of any length can be read in bounded memory.  Opened with
 * RF_OPEN_SWMR, the reader follows a file that a capture is still writing:
 * rf_refresh() picks up what the writer has flushed since.
 */
#include "runfile_schema.h"
#include "h5attr.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct rf_reader {
	hid_t file;
	hid_t counts;
	bool swmr;
	struct rf_meta meta;
	struct chantab tab;
	struct rf_gap *gaps;
	struct rf_event *events;
	struct rf_reject *rejects;
	struct rfs_complete *complete;
	int n_complete;
	char path[4096];
};

static int h5fail(struct dl_err *err, const char *path, const char *what)
{
	return dl_fail(err, DL_EINVAL, "%s: %s", path, what);
}

/* Current extent of a dataset whose rank was checked. */
static void dims_of(hid_t d, hsize_t dims[2])
{
	hid_t sp = H5Dget_space(d);

	H5Sget_simple_extent_dims(sp, dims, NULL);
	H5Sclose(sp);
}

/* Opens a dataset of the schema after checking its type and rank
 * (rfs_want, as the validator does) and, when it is read whole, that the
 * file stores enough bytes for its extent.  Fills dims.  Returns it, or
 * -1 with "FILE: PATH: problem" in err. */
static hid_t open_checked(struct rf_reader *r, const char *path, bool whole, hsize_t dims[2],
			  struct dl_err *err)
{
	const struct h5d_want *w = rfs_want(path);
	char why[512];
	hid_t d = h5d_open_checked(r->file, path, w, dims, why, sizeof(why));

	if (d >= 0 && r->swmr && H5Drefresh(d) >= 0 && w->rank > 0)
		dims_of(d, dims);
	if (d >= 0 && whole && h5d_plausible(d, path, dims, w->rank, why, sizeof(why))) {
		H5Dclose(d);
		d = -1;
	}
	if (d < 0)
		h5fail(err, r->path, why);
	return d;
}

/*
 * Reads a whole table of the schema (1-D, or the scalar status) into a new
 * array after open_checked; more than max_rows rows is an error (the
 * schema's limit, or what the caller can use).  Returns rows, or -1 with
 * the problem in err.
 */
static int64_t read_table(struct rf_reader *r, const char *path, hid_t mtype, size_t recsize,
			  int64_t max_rows, void **out, struct dl_err *err)
{
	hsize_t dims[2];
	hid_t d = open_checked(r, path, true, dims, err);
	int64_t n = rfs_want(path)->rank == 0 ? 1 : (int64_t)dims[0];
	char why[512];

	*out = NULL;
	if (d < 0)
		return -1;
	if (n > max_rows) {
		H5Dclose(d);
		snprintf(why, sizeof(why), "%s: %lld rows, at most %lld expected", path,
			 (long long)n, (long long)max_rows);
		return h5fail(err, r->path, why), -1;
	}
	*out = dl_calloc((size_t)(n ? n : 1), recsize);
	if (n > 0 && H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, *out) < 0) {
		H5Dclose(d);
		free(*out);
		*out = NULL;
		snprintf(why, sizeof(why),
			 "%s: cannot be read (wrong member types, truncated or corrupt)", path);
		return h5fail(err, r->path, why), -1;
	}
	H5Dclose(d);
	h5t_terminate_strings(mtype, *out, (size_t)n);
	return n;
}

static int load_channels(struct rf_reader *r, struct dl_err *err)
{
	hid_t ct = rfs_channel_type(), gt = rfs_gyro_type();
	struct rfs_channel *ch = NULL;
	struct rfs_gyro *gy = NULL;
	int64_t n = read_table(r, RFP_CHANNELS, ct, sizeof(*ch), CHT_MAX_CHANNELS, (void **)&ch,
			       err);
	int64_t ng = n < 0 ? -1
			   : read_table(r, RFP_GYROS, gt, sizeof(*gy), CHT_MAX_GYROS, (void **)&gy,
					err);
	int rc = 0;

	H5Tclose(ct);
	H5Tclose(gt);
	if (n < 0 || ng < 0) {
		rc = err ? err->code : DL_EINVAL;
		goto out;
	}
	if (n < 1) {
		rc = h5fail(err, r->path, "/accel/channels: no channels");
		goto out;
	}
	r->tab.n_channels = (int)n;
	r->tab.n_points = (int)((n + 2) / 3);
	r->tab.n_gyros = (int)ng;
	for (int64_t i = 0; i < n; i++) {
		struct cht_channel *c = &r->tab.ch[i];
		c->index = (int)i;
		c->point = ch[i].point;
		c->axis = ch[i].axis[0];
		c->sign = ch[i].sign;
		c->sensitivity_mV_per_g = ch[i].sensitivity_mV_per_g;
		c->full_scale_V = ch[i].full_scale_V;
		memcpy(c->position_mm, ch[i].position_mm, sizeof(c->position_mm));
		dl_strlcpy(c->serial, ch[i].serial, sizeof(c->serial));
		dl_strlcpy(c->signal, ch[i].signal, sizeof(c->signal));
		dl_strlcpy(c->name, ch[i].name, sizeof(c->name));
		c->audio_channel = ch[i].audio_channel;
		c->conversion = ch[i].conversion;
		c->offset = ch[i].offset;
	}
	for (int64_t g = 0; g < ng; g++) {
		struct cht_gyro *y = &r->tab.gyro[g];
		y->index = (int)g;
		y->axis = gy[g].axis[0];
		y->dither_Hz = gy[g].dither_Hz;
		y->scale_arcsec_per_count = gy[g].scale_arcsec_per_count;
		dl_strlcpy(y->serial, gy[g].serial, sizeof(y->serial));
		dl_strlcpy(y->signal, gy[g].signal, sizeof(y->signal));
		dl_strlcpy(y->name, gy[g].name, sizeof(y->name));
	}
out:
	free(ch);
	free(gy);
	return rc;
}

/* The conversion stored in /accel/conversion is authoritative (it is what
 * outside readers use); the channel table copy must agree. */
static int load_conversion(struct rf_reader *r, struct dl_err *err)
{
	int n = r->tab.n_channels;
	double *conv = NULL, *off = NULL;
	int64_t nc = read_table(r, RFP_CONVERSION, H5T_NATIVE_DOUBLE, sizeof(double),
				CHT_MAX_CHANNELS, (void **)&conv, err);
	int64_t no = nc < 0 ? -1
			    : read_table(r, RFP_OFFSET, H5T_NATIVE_DOUBLE, sizeof(double),
					 CHT_MAX_CHANNELS, (void **)&off, err);
	int rc = 0;

	if (nc < 0 || no < 0)
		rc = err ? err->code : DL_EINVAL;
	else if (nc != n || no != n)
		rc = h5fail(err, r->path,
			    "/accel/conversion or /accel/offset: not one value per channel");
	else
		for (int i = 0; i < n; i++) {
			r->tab.ch[i].conversion = conv[i];
			r->tab.ch[i].offset = off[i];
		}
	free(conv);
	free(off);
	return rc;
}

/* An attribute that is present must be what the schema says; absent is
 * allowed for these (what they default to is the caller's). */
static int bad_attr(struct rf_reader *r, const char *group, const char *name, const char *what,
		    struct dl_err *err)
{
	return dl_fail(err, DL_EINVAL, "%s: %s: attribute '%s' is not %s", r->path, group, name,
		       what);
}

static int opt_str(struct rf_reader *r, hid_t g, const char *group, const char *name, char *buf,
		   size_t n, struct dl_err *err)
{
	if (h5a_read_str(g, name, buf, n) == H5A_BAD)
		return bad_attr(r, group, name, "a single string", err);
	return 0;
}

static int opt_num(struct rf_reader *r, hid_t g, const char *group, const char *name, hid_t mtype,
		   void *out, struct dl_err *err)
{
	if (h5a_read(g, name, mtype, out) == H5A_BAD)
		return bad_attr(r, group, name, "a single number", err);
	return 0;
}

/* Opens group `path` if present; -1 when absent (not an error here). */
static hid_t open_group(struct rf_reader *r, const char *path)
{
	return H5Lexists(r->file, path, H5P_DEFAULT) > 0 ? H5Gopen2(r->file, path, H5P_DEFAULT)
							 : -1;
}

static int load_run_info(struct rf_reader *r, struct dl_err *err)
{
	struct rf_run_info *ri = &r->meta.run;
	hid_t g = open_group(r, RFP_RUN);
	int rc;

	ri->temperature_C = NAN;
	if (g < 0)
		return 0;
	rc = opt_str(r, g, RFP_RUN, "imu_serial", ri->imu_serial, sizeof(ri->imu_serial), err) ||
	     opt_str(r, g, RFP_RUN, "label", ri->label, sizeof(ri->label), err) ||
	     opt_str(r, g, RFP_RUN, "operator", ri->operator_name, sizeof(ri->operator_name),
		     err) ||
	     opt_str(r, g, RFP_RUN, "test_number", ri->test_number, sizeof(ri->test_number), err) ||
	     opt_str(r, g, RFP_RUN, "location", ri->location, sizeof(ri->location), err) ||
	     opt_str(r, g, RFP_RUN, "description", ri->description, sizeof(ri->description), err) ||
	     opt_num(r, g, RFP_RUN, "temperature_C", H5T_NATIVE_DOUBLE, &ri->temperature_C, err) ||
	     opt_num(r, g, RFP_RUN, "start_time_unix_ns", H5T_NATIVE_INT64, &ri->start_unix_ns,
		     err) ||
	     opt_str(r, g, RFP_RUN, "start_time_utc", r->meta.start_iso, sizeof(r->meta.start_iso),
		     err);
	H5Gclose(g);
	return rc ? err ? err->code : DL_EINVAL : 0;
}

static int load_provenance(struct rf_reader *r, struct dl_err *err)
{
	hid_t g = open_group(r, RFP_PROV);
	struct rf_meta *m = &r->meta;
	int rc;

	if (g < 0)
		return 0;
	rc = opt_str(r, g, RFP_PROV, "source_kind", m->source_kind, sizeof(m->source_kind), err) ||
	     opt_str(r, g, RFP_PROV, "source_file", m->source_file, sizeof(m->source_file), err) ||
	     opt_str(r, g, RFP_PROV, "source_sha256", m->source_sha256, sizeof(m->source_sha256),
		     err) ||
	     opt_str(r, g, RFP_PROV, "command_line", m->command_line, sizeof(m->command_line),
		     err) ||
	     opt_str(r, g, RFP_PROV, "raw_log", m->raw_log, sizeof(m->raw_log), err);
	H5Gclose(g);
	return rc ? err ? err->code : DL_EINVAL : 0;
}

static int load_status(struct rf_reader *r, struct dl_err *err)
{
	hid_t st = rfs_status_type();
	struct rfs_status *s = NULL;
	int64_t n = read_table(r, RFP_STATUS, st, sizeof(*s), 1, (void **)&s, err);

	H5Tclose(st);
	if (n != 1) {
		free(s);
		return err ? err->code : DL_EINVAL;
	}
	r->meta.closed_cleanly = s->closed_cleanly;
	r->meta.status_rows = s->accel_rows;
	r->meta.status_rlg_seconds = s->rlg_seconds;
	r->meta.last_flush_unix_ns = s->last_flush_unix_ns;
	r->meta.expected_rows = s->expected_rows;
	r->meta.expected_rlg_seconds = s->expected_rlg_seconds;
	free(s);
	return 0;
}

/* /accel/counts: n_channels columns, rows the file can hold. */
static int refresh_counts(struct rf_reader *r, struct dl_err *err)
{
	hsize_t dims[2];
	char why[512];

	if (r->swmr && H5Drefresh(r->counts) < 0)
		return h5fail(err, r->path, "cannot refresh /accel/counts");
	dims_of(r->counts, dims);
	if ((int64_t)dims[1] != r->meta.n_channels) {
		snprintf(why, sizeof(why), "%s: %llu columns, /accel/channels has %d channels",
			 RFP_COUNTS, (unsigned long long)dims[1], r->meta.n_channels);
		return h5fail(err, r->path, why);
	}
	if (h5d_plausible(r->counts, RFP_COUNTS, dims, 2, why, sizeof(why)))
		return h5fail(err, r->path, why);
	r->meta.n_rows = (int64_t)dims[0];
	return 0;
}

/* /rlg/counts and /rlg/valid: S x n_gyros, read whole by the analyses, so
 * the file must hold them; /rlg/second_index: S rows. */
static int refresh_rlg(struct rf_reader *r, struct dl_err *err)
{
	static const char *const paths[] = { RFP_RLG_COUNTS, RFP_RLG_VALID };
	hsize_t ds[2], dims[2];
	char why[512];
	hid_t d = open_checked(r, RFP_RLG_SECOND, true, ds, err);
	int64_t first = 0;
	hsize_t rows;

	if (d < 0)
		return err ? err->code : DL_EINVAL;
	if (ds[0] > 0 && h5d_read_rows(d, H5T_NATIVE_INT64, 0, 1, &first) < 0) {
		H5Dclose(d);
		return h5fail(err, r->path,
			      "/rlg/second_index: cannot be read (truncated or corrupt)");
	}
	H5Dclose(d);
	rows = ds[0];
	for (int i = 0; i < 2; i++) {
		if ((d = open_checked(r, paths[i], true, dims, err)) < 0)
			return err ? err->code : DL_EINVAL;
		H5Dclose(d);
		/* without gyros the writer keeps one placeholder column: HDF5
		 * cannot chunk a dataset with a zero-sized dimension */
		if ((int64_t)dims[1] != r->meta.n_gyros &&
		    !(r->meta.n_gyros == 0 && dims[1] == 1)) {
			snprintf(why, sizeof(why),
				 "%s: shape %llux%llu, expected %d columns (one per gyro)",
				 paths[i], (unsigned long long)dims[0], (unsigned long long)dims[1],
				 r->meta.n_gyros);
			return h5fail(err, r->path, why);
		}
		/* The writer grows the three datasets one after another, so a
		 * file being written (or killed) may have one a row ahead:
		 * readers take the rows all three hold; validate reports a
		 * disagreement in a file that was closed cleanly. */
		if (dims[0] < rows)
			rows = dims[0];
	}
	r->meta.n_rlg_seconds = (int64_t)rows;
	r->meta.rlg_first_second = first;
	return 0;
}

int rf_refresh(struct rf_reader *r, struct dl_err *err)
{
	int rc = refresh_counts(r, err);

	if (!rc)
		rc = refresh_rlg(r, err);
	if (!rc)
		rc = load_status(r, err);
	/* the writer rewrites completeness at every flush: read it anew */
	free(r->complete);
	r->complete = NULL;
	return rc;
}

/* The record tables read later on demand: the schema's type and rank now,
 * so every command refuses a malformed file at once; those read whole must
 * also fit what the file stores. */
static int check_tables(struct rf_reader *r, struct dl_err *err)
{
	static const struct {
		const char *path;
		bool whole;
	} tables[] = {
		{ RFP_GAPS, true },     { RFP_FRAMES, true }, { RFP_REJECTS, true },
		{ RFP_COMPLETE, true }, { RFP_EVENTS, true },
	};
	hsize_t dims[2];

	for (size_t i = 0; i < sizeof(tables) / sizeof(tables[0]); i++) {
		hid_t d = open_checked(r, tables[i].path, tables[i].whole, dims, err);
		if (d < 0)
			return err ? err->code : DL_EINVAL;
		H5Dclose(d);
	}
	return 0;
}

/* Root attributes: format name and version. */
static int check_root(struct rf_reader *r, struct dl_err *err)
{
	hid_t root = H5Gopen2(r->file, "/", H5P_DEFAULT);
	char fmt[64];
	int32_t ver = 0;
	int rc = 0;

	if (h5a_read_str(root, "format", fmt, sizeof(fmt)) != H5A_OK || strcmp(fmt, RF_FORMAT_NAME))
		rc = dl_fail(err, DL_EINVAL,
			     "%s: not a ditherlab run file (root attribute format is not '%s')",
			     r->path, RF_FORMAT_NAME);
	else if (h5a_read(root, "format_version", H5T_NATIVE_INT32, &ver) == H5A_BAD)
		rc = bad_attr(r, "/", "format_version", "a single integer", err);
	else if (ver != RF_FORMAT_VERSION)
		rc = dl_fail(
			err, DL_EINVAL,
			"%s: run-file format version %d is not supported (this ditherlab reads version %d)",
			r->path, ver, RF_FORMAT_VERSION);
	else
		rc = opt_str(r, root, "/", "ditherlab_version", r->meta.ditherlab_version,
			     sizeof(r->meta.ditherlab_version), err);
	H5Gclose(root);
	r->meta.format_version = ver;
	return rc;
}

/* Rates: sample_rate_Hz required, rate_Hz defaults to 1; both within the
 * channel table's (0, 1e6]. */
static int load_rates(struct rf_reader *r, struct dl_err *err)
{
	hid_t g = open_group(r, RFP_ACCEL);
	double *fs = &r->meta.sample_rate_Hz;
	int rc;

	if (g < 0 || h5a_read(g, "sample_rate_Hz", H5T_NATIVE_DOUBLE, fs) != H5A_OK || !(*fs > 0) ||
	    *fs > CHT_MAX_RATE_HZ) {
		if (g >= 0)
			H5Gclose(g);
		return dl_fail(
			err, DL_EINVAL,
			"%s: /accel: attribute sample_rate_Hz is missing, not a single number or not in (0, %g]",
			r->path, CHT_MAX_RATE_HZ);
	}
	H5Gclose(g);
	r->meta.rlg_rate_Hz = 1.0;
	if ((g = open_group(r, RFP_RLG)) < 0)
		return 0;
	rc = opt_num(r, g, RFP_RLG, "rate_Hz", H5T_NATIVE_DOUBLE, &r->meta.rlg_rate_Hz, err);
	H5Gclose(g);
	if (!rc && (!(r->meta.rlg_rate_Hz > 0) || r->meta.rlg_rate_Hz > CHT_MAX_RATE_HZ))
		rc = dl_fail(err, DL_EINVAL, "%s: /rlg: rate_Hz %g is not in (0, %g]", r->path,
			     r->meta.rlg_rate_Hz, CHT_MAX_RATE_HZ);
	return rc;
}

struct rf_reader *rf_open(const char *path, unsigned flags, struct dl_err *err)
{
	return rfs_open_fapl(path, flags, H5P_DEFAULT, err);
}

struct rf_reader *rfs_open_fapl(const char *path, unsigned flags, hid_t fapl, struct dl_err *err)
{
	struct rf_reader *r = dl_calloc(1, sizeof(*r));
	unsigned mode = H5F_ACC_RDONLY;
	hsize_t dims[2];

	rfs_quiet_hdf5();
	dl_strlcpy(r->path, path, sizeof(r->path));
	r->file = r->counts = -1;
	r->swmr = flags & RF_OPEN_SWMR;
	if (r->swmr)
		mode |= H5F_ACC_SWMR_READ;
	if (fapl == H5P_DEFAULT && H5Fis_hdf5(path) <= 0) {
		FILE *f = fopen(path, "rb");
		if (!f)
			dl_fail(err, DL_EIO, "%s: cannot open: no such file or not readable", path);
		else {
			fclose(f);
			dl_fail(err, DL_EINVAL, "%s: not an HDF5 file, or truncated", path);
		}
		goto fail;
	}
	r->file = H5Fopen(path, mode, fapl);
	if (r->file < 0 && !r->swmr) {
		/* A capture still writing the file holds it in SWMR mode, and
		 * only a SWMR reader may open it then. */
		r->swmr = true;
		r->file = H5Fopen(path, mode | H5F_ACC_SWMR_READ, fapl);
	}
	if (r->file < 0) {
		dl_fail(err, DL_EINVAL,
			"%s: HDF5 cannot open it (truncated, or still open by a crashed writer: try 'h5clear -s %s')",
			path, path);
		goto fail;
	}
	if (check_root(r, err) || load_rates(r, err) || load_channels(r, err) ||
	    load_conversion(r, err))
		goto fail;
	r->tab.sample_rate_Hz = r->meta.sample_rate_Hz;
	r->tab.rlg_rate_Hz = r->meta.rlg_rate_Hz;
	r->meta.n_channels = r->tab.n_channels;
	r->meta.n_gyros = r->tab.n_gyros;
	/* A 32 MiB chunk cache holds tens of one-second chunks, so reading
	 * one channel at a time, or blocks that straddle chunk boundaries,
	 * decompresses each chunk once instead of once per read. */
	if ((r->counts = open_checked(r, RFP_COUNTS, false, dims, err)) < 0)
		goto fail;
	H5Dclose(r->counts);
	hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
	H5Pset_chunk_cache(dapl, 12421, 32u << 20, 1.0);
	r->counts = H5Dopen2(r->file, RFP_COUNTS, dapl);
	H5Pclose(dapl);
	if (r->counts < 0) {
		dl_fail(err, DL_EINVAL, "%s: /accel/counts cannot be opened", path);
		goto fail;
	}
	if (load_run_info(r, err) || load_provenance(r, err) || rf_refresh(r, err) ||
	    check_tables(r, err))
		goto fail;
	return r;
fail:
	rf_close_reader(r);
	return NULL;
}

void rf_close_reader(struct rf_reader *r)
{
	if (!r)
		return;
	if (r->counts >= 0)
		H5Dclose(r->counts);
	if (r->file >= 0)
		H5Fclose(r->file);
	free(r->gaps);
	free(r->events);
	free(r->rejects);
	free(r->complete);
	free(r);
}

const struct rf_meta *rf_meta(const struct rf_reader *r)
{
	return &r->meta;
}

const struct chantab *rf_chantab(const struct rf_reader *r)
{
	return &r->tab;
}

/* Reads rows [first, first+n), columns [c0, c0+nc) of /accel/counts. */
static int read_block(struct rf_reader *r, int64_t first, size_t n, int c0, int nc, int32_t *out,
		      struct dl_err *err)
{
	hsize_t start[2] = { (hsize_t)first, (hsize_t)c0 }, count[2] = { n, (hsize_t)nc };
	hid_t fsp, msp;
	herr_t rc;

	if (first < 0 || first + (int64_t)n > r->meta.n_rows)
		return dl_fail(err, DL_EINVAL,
			       "%s: rows %lld..%lld are outside the run (%lld rows)", r->path,
			       (long long)first, (long long)(first + (int64_t)n),
			       (long long)r->meta.n_rows);
	if (n == 0)
		return 0;
	fsp = H5Dget_space(r->counts);
	H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start, NULL, count, NULL);
	msp = H5Screate_simple(2, count, NULL);
	rc = H5Dread(r->counts, H5T_NATIVE_INT32, msp, fsp, H5P_DEFAULT, out);
	H5Sclose(msp);
	H5Sclose(fsp);
	if (rc < 0)
		return dl_fail(err, DL_EIO,
			       "%s: cannot read /accel/counts rows %lld..%lld (corrupt data?)",
			       r->path, (long long)first, (long long)(first + (int64_t)n));
	return 0;
}

int rf_read_counts(struct rf_reader *r, int64_t first, size_t n, int32_t *rows, struct dl_err *err)
{
	return read_block(r, first, n, 0, r->meta.n_channels, rows, err);
}

int rf_read_accel(struct rf_reader *r, int channel, int64_t first, size_t n, double *out,
		  struct dl_err *err)
{
	int32_t *tmp;
	const struct cht_channel *c;
	int rc;

	if (channel < 0 || channel >= r->meta.n_channels)
		return dl_fail(err, DL_EUSAGE, "%s: no channel %d", r->path, channel);
	c = &r->tab.ch[channel];
	tmp = dl_malloc((n ? n : 1) * sizeof(*tmp));
	rc = read_block(r, first, n, channel, 1, tmp, err);
	if (rc == 0)
		for (size_t i = 0; i < n; i++)
			out[i] = tmp[i] == RF_MISSING ? NAN
						      : (double)tmp[i] * c->conversion + c->offset;
	free(tmp);
	return rc;
}

/* Rows [first, first+n) of one of the RLG datasets (range checked). */
static int read_rlg(struct rf_reader *r, const char *path, hid_t mtype, int64_t first, size_t n,
		    void *out, struct dl_err *err)
{
	hid_t d;
	hsize_t start[2] = { (hsize_t)first, 0 };
	hsize_t count[2] = { (hsize_t)n, (hsize_t)r->meta.n_gyros };
	hid_t fsp, msp;
	herr_t rc;

	if (first < 0 || first + (int64_t)n > r->meta.n_rlg_seconds)
		return dl_fail(err, DL_EINVAL,
			       "%s: RLG rows %lld..%lld are outside the run (%lld rows)", r->path,
			       (long long)first, (long long)(first + (int64_t)n),
			       (long long)r->meta.n_rlg_seconds);
	if ((d = H5Dopen2(r->file, path, H5P_DEFAULT)) < 0)
		return dl_fail(err, DL_EINVAL, "%s: %s is missing", r->path, path);
	if (count[0] == 0 || count[1] == 0) {
		H5Dclose(d);
		return 0;
	}
	fsp = H5Dget_space(d);
	rc = H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start, NULL, count, NULL);
	msp = H5Screate_simple(2, count, NULL);
	if (rc >= 0)
		rc = H5Dread(d, mtype, msp, fsp, H5P_DEFAULT, out);
	H5Sclose(msp);
	H5Sclose(fsp);
	H5Dclose(d);
	if (rc < 0)
		return dl_fail(err, DL_EINVAL, "%s: cannot read %s (wrong shape or corrupt)",
			       r->path, path);
	return 0;
}

int rf_read_rlg_rows(struct rf_reader *r, int64_t first, size_t n, int32_t *counts, uint8_t *valid,
		     struct dl_err *err)
{
	if (read_rlg(r, RFP_RLG_COUNTS, H5T_NATIVE_INT32, first, n, counts, err) < 0 ||
	    read_rlg(r, RFP_RLG_VALID, H5T_NATIVE_UINT8, first, n, valid, err) < 0)
		return err ? err->code : DL_EINVAL;
	return 0;
}

int rf_read_rlg_counts(struct rf_reader *r, int32_t *counts, uint8_t *valid, struct dl_err *err)
{
	return rf_read_rlg_rows(r, 0, (size_t)r->meta.n_rlg_seconds, counts, valid, err);
}

int rf_read_rlg_rate(struct rf_reader *r, int g, double *out, struct dl_err *err)
{
	size_t n = (size_t)r->meta.n_rlg_seconds, ng = (size_t)r->meta.n_gyros;
	int32_t *c;
	uint8_t *v;
	double scale;
	int rc;

	if (g < 0 || g >= r->meta.n_gyros)
		return dl_fail(err, DL_EUSAGE, "%s: no gyro %d", r->path, g + 1);
	size_t total = n * ng;
	c = dl_malloc((total ? total : 1) * sizeof(*c));
	v = dl_malloc(total ? total : 1);
	rc = rf_read_rlg_counts(r, c, v, err);
	/* counts x arcsec/count over one interval = arcsec/s = deg/h */
	scale = r->tab.gyro[g].scale_arcsec_per_count * r->meta.rlg_rate_Hz;
	if (rc == 0)
		for (size_t i = 0; i < n; i++)
			out[i] = v[i * ng + (size_t)g] ? (double)c[i * ng + (size_t)g] * scale
						       : NAN;
	free(c);
	free(v);
	return rc;
}

/* Most gap records a run can have: each covers at least one sample of one
 * group, and the records of a group do not overlap. */
static int64_t max_gaps(const struct rf_reader *r)
{
	double n = (double)r->meta.n_rows * r->tab.n_points +
		   (double)r->meta.n_rlg_seconds * r->meta.n_gyros;

	return n > 1e15 ? (int64_t)1e15 : (int64_t)n;
}

/* Re-reads a record table into *store (owned by the reader): a SWMR
 * writer may have appended since the last call. */
static int reload_records(struct rf_reader *r, const char *path, hid_t (*type)(void),
			  size_t recsize, int64_t max_rows, void **store, struct dl_err *err)
{
	hid_t t = type();
	int64_t n;

	free(*store);
	n = read_table(r, path, t, recsize, max_rows, store, err);
	H5Tclose(t);
	if (n < 0)
		return err ? err->code : DL_EINVAL;
	return n > INT32_MAX
		     ? h5fail(err, r->path, "/quality/gaps: more records than can be listed")
		     : (int)n;
}

int rf_gaps(struct rf_reader *r, const struct rf_gap **gaps, struct dl_err *err)
{
	int n = reload_records(r, RFP_GAPS, rfs_gap_type, sizeof(**gaps), max_gaps(r),
			       (void **)&r->gaps, err);
	*gaps = r->gaps;
	return n;
}

int64_t rf_events(struct rf_reader *r, size_t max, const struct rf_event **events,
		  struct dl_err *err)
{
	hsize_t dims[2];
	hid_t t, d = open_checked(r, RFP_EVENTS, true, dims, err);
	hsize_t n;

	*events = NULL;
	if (d < 0)
		return err ? err->code : DL_EINVAL;
	n = dims[0] < max ? dims[0] : max;
	free(r->events);
	r->events = dl_calloc(n ? n : 1, sizeof(*r->events));
	t = rfs_event_type();
	if (n && h5d_read_rows(d, t, 0, n, r->events) < 0) {
		H5Tclose(t);
		H5Dclose(d);
		return h5fail(err, r->path,
			      "/events: cannot be read (wrong member types, truncated or corrupt)");
	}
	H5Tclose(t);
	H5Dclose(d);
	*events = r->events;
	return (int64_t)dims[0];
}

/* Records [first, first+max) of a record table of type `type` into out. */
static int64_t read_range(struct rf_reader *r, const char *path, hid_t (*type)(void), int64_t first,
			  size_t max, void *out, struct dl_err *err)
{
	hsize_t dims[2];
	hid_t t, d = open_checked(r, path, false, dims, err);
	int64_t n;
	int rc = 0;

	if (d < 0)
		return err ? err->code : DL_EINVAL;
	if (first < 0)
		first = 0;
	n = (int64_t)dims[0] - first;
	if (n > (int64_t)max)
		n = (int64_t)max;
	if (n > 0) {
		t = type();
		rc = h5d_read_rows(d, t, (hsize_t)first, (hsize_t)n, out);
		H5Tclose(t);
	}
	H5Dclose(d);
	if (rc < 0)
		return dl_fail(err, DL_EINVAL,
			       "%s: %s: records %lld..%lld cannot be read (truncated or corrupt)",
			       r->path, path, (long long)first, (long long)(first + n));
	return (int64_t)dims[0];
}

int64_t rf_gaps_range(struct rf_reader *r, int64_t first, size_t max, struct rf_gap *out,
		      struct dl_err *err)
{
	return read_range(r, RFP_GAPS, rfs_gap_type, first, max, out, err);
}

int64_t rf_events_range(struct rf_reader *r, int64_t first, size_t max, struct rf_event *out,
			struct dl_err *err)
{
	return read_range(r, RFP_EVENTS, rfs_event_type, first, max, out, err);
}

int rf_rejects(struct rf_reader *r, const struct rf_reject **rejects, struct dl_err *err)
{
	int n = reload_records(r, RFP_REJECTS, rfs_reject_type, sizeof(**rejects),
			       RF_MAX_REJECT_EXAMPLES, (void **)&r->rejects, err);
	*rejects = r->rejects;
	return n;
}

int rf_frame_counts(struct rf_reader *r, uint64_t counts[RF_FRAMES_NCAUSES], struct dl_err *err)
{
	hid_t t = rfs_frames_type();
	struct rfs_frames *fr = NULL;
	int64_t n = read_table(r, RFP_FRAMES, t, sizeof(*fr), RF_FRAMES_NCAUSES, (void **)&fr, err);

	H5Tclose(t);
	memset(counts, 0, RF_FRAMES_NCAUSES * sizeof(uint64_t));
	if (n < 0) {
		free(fr);
		return err ? err->code : DL_EINVAL;
	}
	/* Matched by name, so a file with causes in another order still reads. */
	for (int64_t i = 0; i < n; i++)
		for (int c = 0; c < RF_FRAMES_NCAUSES; c++)
			if (!strcmp(fr[i].cause, rf_frame_cause_names[c]))
				counts[c] = fr[i].count;
	free(fr);
	return 0;
}

double rf_completeness(struct rf_reader *r, int32_t group)
{
	hid_t t;

	if (!r->complete) {
		t = rfs_complete_type();
		int64_t n = read_table(r, RFP_COMPLETE, t, sizeof(*r->complete),
				       CHT_MAX_POINTS + CHT_MAX_GYROS, (void **)&r->complete, NULL);
		H5Tclose(t);
		r->n_complete = n < 0 ? 0 : (int)n;
	}
	for (int i = 0; i < r->n_complete; i++)
		if (r->complete[i].group == group)
			return r->complete[i].fraction;
	return NAN;
}

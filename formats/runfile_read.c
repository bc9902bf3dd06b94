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

/* Number of rows (first dimension) of a dataset, or -1. */
static int64_t rows_of(hid_t d)
{
	hsize_t dims[2] = { 0, 0 };
	hid_t sp = H5Dget_space(d);
	int rank = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);

	if (rank < 1 || rank > 2) {
		if (sp >= 0)
			H5Sclose(sp);
		return rank == 0 ? 1 : -1;
	}
	H5Sget_simple_extent_dims(sp, dims, NULL);
	H5Sclose(sp);
	return (int64_t)dims[0];
}

/* Reads a whole 1-D compound dataset into a new array; returns rows or -1. */
static int64_t read_table(hid_t file, const char *path, hid_t mtype,
			  size_t recsize, void **out)
{
	hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
	int64_t n;

	*out = NULL;
	if (d < 0)
		return -1;
	H5Drefresh(d);
	n = rows_of(d);
	if (n < 0 || n > 100000000) {
		H5Dclose(d);
		return -1;
	}
	*out = dl_calloc((size_t)(n ? n : 1), recsize);
	if (n > 0 && H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, *out) < 0) {
		H5Dclose(d);
		free(*out);
		*out = NULL;
		return -1;
	}
	H5Dclose(d);
	return n;
}

static int load_channels(struct rf_reader *r, struct dl_err *err)
{
	hid_t ct = rfs_channel_type(), gt = rfs_gyro_type();
	struct rfs_channel *ch = NULL;
	struct rfs_gyro *gy = NULL;
	int64_t n = read_table(r->file, RFP_CHANNELS, ct, sizeof(*ch), (void **)&ch);
	int64_t ng = read_table(r->file, RFP_GYROS, gt, sizeof(*gy), (void **)&gy);
	int rc = 0;

	H5Tclose(ct);
	H5Tclose(gt);
	if (n < 1 || n > CHT_MAX_CHANNELS || ng < 0 || ng > CHT_MAX_GYROS) {
		rc = h5fail(err, r->path, "cannot read /accel/channels and /rlg/gyros (missing, wrong type or size)");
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
	int64_t nc = read_table(r->file, RFP_CONVERSION, H5T_NATIVE_DOUBLE, sizeof(double), (void **)&conv);
	int64_t no = read_table(r->file, RFP_OFFSET, H5T_NATIVE_DOUBLE, sizeof(double), (void **)&off);
	int rc = 0;

	if (nc != n || no != n)
		rc = h5fail(err, r->path, "/accel/conversion or /accel/offset missing or not one value per channel");
	else
		for (int i = 0; i < n; i++) {
			r->tab.ch[i].conversion = conv[i];
			r->tab.ch[i].offset = off[i];
		}
	free(conv);
	free(off);
	return rc;
}

static void load_run_info(struct rf_reader *r)
{
	struct rf_run_info *ri = &r->meta.run;
	hid_t g = H5Gopen2(r->file, RFP_RUN, H5P_DEFAULT);

	ri->temperature_C = NAN;
	if (g < 0)
		return;
	h5a_read_str(g, "imu_serial", ri->imu_serial, sizeof(ri->imu_serial));
	h5a_read_str(g, "label", ri->label, sizeof(ri->label));
	h5a_read_str(g, "operator", ri->operator_name, sizeof(ri->operator_name));
	h5a_read_str(g, "test_number", ri->test_number, sizeof(ri->test_number));
	h5a_read_str(g, "location", ri->location, sizeof(ri->location));
	h5a_read_str(g, "description", ri->description, sizeof(ri->description));
	h5a_read(g, "temperature_C", H5T_NATIVE_DOUBLE, &ri->temperature_C);
	h5a_read(g, "start_time_unix_ns", H5T_NATIVE_INT64, &ri->start_unix_ns);
	h5a_read_str(g, "start_time_utc", r->meta.start_iso, sizeof(r->meta.start_iso));
	H5Gclose(g);
}

static void load_provenance(struct rf_reader *r)
{
	hid_t g = H5Gopen2(r->file, RFP_PROV, H5P_DEFAULT);
	if (g < 0)
		return;
	h5a_read_str(g, "source_kind", r->meta.source_kind, sizeof(r->meta.source_kind));
	h5a_read_str(g, "source_file", r->meta.source_file, sizeof(r->meta.source_file));
	h5a_read_str(g, "source_sha256", r->meta.source_sha256, sizeof(r->meta.source_sha256));
	h5a_read_str(g, "command_line", r->meta.command_line, sizeof(r->meta.command_line));
	if (H5Aexists(g, "raw_log") > 0)
		h5a_read_str(g, "raw_log", r->meta.raw_log, sizeof(r->meta.raw_log));
	H5Gclose(g);
}

static int load_status(struct rf_reader *r)
{
	hid_t st = rfs_status_type();
	struct rfs_status *s = NULL;
	int64_t n = read_table(r->file, RFP_STATUS, st, sizeof(*s), (void **)&s);

	H5Tclose(st);
	if (n != 1) {
		free(s);
		return -1;
	}
	r->meta.closed_cleanly = s->closed_cleanly;
	r->meta.expected_rows = s->expected_rows;
	r->meta.expected_rlg_seconds = s->expected_rlg_seconds;
	free(s);
	return 0;
}

int rf_refresh(struct rf_reader *r, struct dl_err *err)
{
	hid_t d;
	int64_t first = 0;

	if (r->swmr && H5Drefresh(r->counts) < 0)
		return h5fail(err, r->path, "cannot refresh /accel/counts");
	r->meta.n_rows = rows_of(r->counts);
	d = H5Dopen2(r->file, RFP_RLG_SECOND, H5P_DEFAULT);
	if (d < 0)
		return h5fail(err, r->path, "/rlg/second_index is missing");
	if (r->swmr)
		H5Drefresh(d);
	r->meta.n_rlg_seconds = rows_of(d);
	if (r->meta.n_rlg_seconds > 0) {
		hsize_t start = 0, count = 1;
		hid_t fsp = H5Dget_space(d), msp = H5Screate_simple(1, &count, NULL);
		H5Sselect_hyperslab(fsp, H5S_SELECT_SET, &start, NULL, &count, NULL);
		H5Dread(d, H5T_NATIVE_INT64, msp, fsp, H5P_DEFAULT, &first);
		H5Sclose(msp);
		H5Sclose(fsp);
	}
	r->meta.rlg_first_second = first;
	H5Dclose(d);
	if (load_status(r) < 0)
		return h5fail(err, r->path, "/quality/status is missing or unreadable");
	if (r->meta.n_rows < 0 || r->meta.n_rlg_seconds < 0)
		return h5fail(err, r->path, "sample datasets have the wrong shape");
	return 0;
}

struct rf_reader *rf_open(const char *path, unsigned flags,
			  struct dl_err *err)
{
	struct rf_reader *r = dl_calloc(1, sizeof(*r));
	hid_t root, g;
	char fmt[64];
	int32_t ver = 0;
	unsigned mode = H5F_ACC_RDONLY;

	rfs_quiet_hdf5();
	dl_strlcpy(r->path, path, sizeof(r->path));
	r->file = r->counts = -1;
	r->swmr = flags & RF_OPEN_SWMR;
	if (r->swmr)
		mode |= H5F_ACC_SWMR_READ;
	if (H5Fis_hdf5(path) <= 0) {
		FILE *f = fopen(path, "rb");
		if (!f)
			dl_fail(err, DL_EIO, "%s: cannot open: no such file or not readable", path);
		else {
			fclose(f);
			dl_fail(err, DL_EINVAL, "%s: not an HDF5 file, or truncated", path);
		}
		goto fail;
	}
	r->file = H5Fopen(path, mode, H5P_DEFAULT);
	if (r->file < 0 && !r->swmr) {
		/* A capture still writing the file holds it in SWMR mode, and
		 * only a SWMR reader may open it then. */
		r->swmr = true;
		r->file = H5Fopen(path, mode | H5F_ACC_SWMR_READ, H5P_DEFAULT);
	}
	if (r->file < 0) {
		dl_fail(err, DL_EINVAL, "%s: HDF5 cannot open it (truncated, or still open by a crashed writer: try 'h5clear -s %s')", path, path);
		goto fail;
	}
	root = H5Gopen2(r->file, "/", H5P_DEFAULT);
	if (h5a_read_str(root, "format", fmt, sizeof(fmt)) < 0 || strcmp(fmt, RF_FORMAT_NAME)) {
		H5Gclose(root);
		dl_fail(err, DL_EINVAL, "%s: not a ditherlab run file (root attribute format is not '%s')", path, RF_FORMAT_NAME);
		goto fail;
	}
	h5a_read(root, "format_version", H5T_NATIVE_INT32, &ver);
	h5a_read_str(root, "ditherlab_version", r->meta.ditherlab_version, sizeof(r->meta.ditherlab_version));
	H5Gclose(root);
	if (ver != RF_FORMAT_VERSION) {
		dl_fail(err, DL_EINVAL, "%s: run-file format version %d is not supported (this ditherlab reads version %d)", path, ver, RF_FORMAT_VERSION);
		goto fail;
	}
	r->meta.format_version = ver;
	g = H5Gopen2(r->file, RFP_ACCEL, H5P_DEFAULT);
	if (g < 0 || h5a_read(g, "sample_rate_Hz", H5T_NATIVE_DOUBLE, &r->meta.sample_rate_Hz) < 0 ||
	    !(r->meta.sample_rate_Hz > 0)) {
		if (g >= 0)
			H5Gclose(g);
		dl_fail(err, DL_EINVAL, "%s: /accel or its sample_rate_Hz attribute is missing or invalid", path);
		goto fail;
	}
	H5Gclose(g);
	g = H5Gopen2(r->file, RFP_RLG, H5P_DEFAULT);
	r->meta.rlg_rate_Hz = 1.0;
	if (g >= 0) {
		h5a_read(g, "rate_Hz", H5T_NATIVE_DOUBLE, &r->meta.rlg_rate_Hz);
		H5Gclose(g);
	}
	if (load_channels(r, err) < 0 || load_conversion(r, err) < 0)
		goto fail;
	r->tab.sample_rate_Hz = r->meta.sample_rate_Hz;
	r->tab.rlg_rate_Hz = r->meta.rlg_rate_Hz;
	r->meta.n_channels = r->tab.n_channels;
	r->meta.n_gyros = r->tab.n_gyros;
	/* A 32 MiB chunk cache holds tens of one-second chunks, so reading
	 * one channel at a time, or blocks that straddle chunk boundaries,
	 * decompresses each chunk once instead of once per read. */
	hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
	H5Pset_chunk_cache(dapl, 12421, 32u << 20, 1.0);
	r->counts = H5Dopen2(r->file, RFP_COUNTS, dapl);
	H5Pclose(dapl);
	if (r->counts < 0) {
		dl_fail(err, DL_EINVAL, "%s: /accel/counts is missing", path);
		goto fail;
	}
	load_run_info(r);
	load_provenance(r);
	if (rf_refresh(r, err) < 0)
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
static int read_block(struct rf_reader *r, int64_t first, size_t n, int c0,
		      int nc, int32_t *out, struct dl_err *err)
{
	hsize_t start[2] = { (hsize_t)first, (hsize_t)c0 }, count[2] = { n, (hsize_t)nc };
	hid_t fsp, msp;
	herr_t rc;

	if (first < 0 || first + (int64_t)n > r->meta.n_rows)
		return dl_fail(err, DL_EINVAL, "%s: rows %lld..%lld are outside the run (%lld rows)", r->path,
			       (long long)first, (long long)(first + (int64_t)n), (long long)r->meta.n_rows);
	if (n == 0)
		return 0;
	fsp = H5Dget_space(r->counts);
	H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start, NULL, count, NULL);
	msp = H5Screate_simple(2, count, NULL);
	rc = H5Dread(r->counts, H5T_NATIVE_INT32, msp, fsp, H5P_DEFAULT, out);
	H5Sclose(msp);
	H5Sclose(fsp);
	if (rc < 0)
		return dl_fail(err, DL_EIO, "%s: cannot read /accel/counts rows %lld..%lld (corrupt data?)", r->path,
			       (long long)first, (long long)(first + (int64_t)n));
	return 0;
}

int rf_read_counts(struct rf_reader *r, int64_t first, size_t n,
		   int32_t *rows, struct dl_err *err)
{
	return read_block(r, first, n, 0, r->meta.n_channels, rows, err);
}

int rf_read_accel(struct rf_reader *r, int channel, int64_t first, size_t n,
		  double *out, struct dl_err *err)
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
			out[i] = tmp[i] == RF_MISSING ? NAN : (double)tmp[i] * c->conversion + c->offset;
	free(tmp);
	return rc;
}

static int read_rlg(struct rf_reader *r, const char *path, hid_t mtype,
		    void *out, struct dl_err *err)
{
	hid_t d = H5Dopen2(r->file, path, H5P_DEFAULT);
	hsize_t start[2] = { 0, 0 };
	hsize_t count[2] = { (hsize_t)r->meta.n_rlg_seconds, (hsize_t)r->meta.n_gyros };
	hid_t fsp, msp;
	herr_t rc;

	if (d < 0)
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
		return dl_fail(err, DL_EINVAL, "%s: cannot read %s (wrong shape or corrupt)", r->path, path);
	return 0;
}

int rf_read_rlg_counts(struct rf_reader *r, int32_t *counts, uint8_t *valid,
		       struct dl_err *err)
{
	if (read_rlg(r, RFP_RLG_COUNTS, H5T_NATIVE_INT32, counts, err) < 0 ||
	    read_rlg(r, RFP_RLG_VALID, H5T_NATIVE_UINT8, valid, err) < 0)
		return err ? err->code : DL_EINVAL;
	return 0;
}

int rf_read_rlg_rate(struct rf_reader *r, int g, double *out,
		     struct dl_err *err)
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
			out[i] = v[i * ng + (size_t)g] ? (double)c[i * ng + (size_t)g] * scale : NAN;
	free(c);
	free(v);
	return rc;
}

/* Re-reads a record table into *store (owned by the reader): a SWMR
 * writer may have appended since the last call. */
static int reload_records(struct rf_reader *r, const char *path,
			  hid_t (*type)(void), size_t recsize, void **store,
			  struct dl_err *err)
{
	hid_t t = type();
	int64_t n;

	free(*store);
	n = read_table(r->file, path, t, recsize, store);
	H5Tclose(t);
	if (n < 0)
		return dl_fail(err, DL_EINVAL, "%s: %s is missing or unreadable", r->path, path);
	return (int)n;
}

int rf_gaps(struct rf_reader *r, const struct rf_gap **gaps,
	    struct dl_err *err)
{
	int n = reload_records(r, RFP_GAPS, rfs_gap_type, sizeof(**gaps), (void **)&r->gaps, err);
	*gaps = r->gaps;
	return n;
}

int rf_events(struct rf_reader *r, const struct rf_event **events,
	      struct dl_err *err)
{
	int n = reload_records(r, RFP_EVENTS, rfs_event_type, sizeof(**events), (void **)&r->events, err);
	*events = r->events;
	return n;
}

int rf_rejects(struct rf_reader *r, const struct rf_reject **rejects,
	       struct dl_err *err)
{
	int n = reload_records(r, RFP_REJECTS, rfs_reject_type, sizeof(**rejects), (void **)&r->rejects, err);
	*rejects = r->rejects;
	return n;
}

int rf_frame_counts(struct rf_reader *r, uint64_t counts[RF_FRAMES_NCAUSES],
		    struct dl_err *err)
{
	hid_t t = rfs_frames_type();
	struct rfs_frames *fr = NULL;
	int64_t n = read_table(r->file, RFP_FRAMES, t, sizeof(*fr), (void **)&fr);

	H5Tclose(t);
	memset(counts, 0, RF_FRAMES_NCAUSES * sizeof(uint64_t));
	if (n < 0) {
		free(fr);
		return dl_fail(err, DL_EINVAL, "%s: /quality/frame_counts is missing or unreadable", r->path);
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
		int64_t n = read_table(r->file, RFP_COMPLETE, t, sizeof(*r->complete), (void **)&r->complete);
		H5Tclose(t);
		r->n_complete = n < 0 ? 0 : (int)n;
	}
	for (int i = 0; i < r->n_complete; i++)
		if (r->complete[i].group == group)
			return r->complete[i].fraction;
	return NAN;
}

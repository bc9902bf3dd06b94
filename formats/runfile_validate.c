/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile_validate.c - checks a file against run-file schema v1 and says
 * exactly what is wrong (see rf_validate in runfile.h).
 *
 * It deliberately does not use the reader: the reader stops at the first
 * problem, the validator goes on and lists them all.  It also reads every
 * sample chunk, so a file whose data was cut short (a copy interrupted, a
 * disk full) is caught even when its metadata is intact, and it checks that
 * every missing sample is accounted for by a gap record.
 */
#include "runfile_schema.h"
#include "h5attr.h"

#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct vstate {
	hid_t file;
	void (*report)(const char *problem, void *ctx);
	void *ctx;
	int problems;
	int64_t n_channels, n_gyros, rows, seconds;
	int64_t vouched, vouched_s; /* not closed cleanly: rows and RLG
				  * seconds its last flush counted (the rules
				  * hold up to there); else INT64_MAX */
};

static void problem(struct vstate *v, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void problem(struct vstate *v, const char *fmt, ...)
{
	char buf[1024];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof(buf), fmt, ap);
	va_end(ap);
	v->problems++;
	if (v->report)
		v->report(buf, v->ctx);
}

/*
 * Opens dataset `path` and checks its element type and rank against the
 * schema (rfs_want), the same check the reader makes.  Fills dims.
 * Returns the open dataset, or -1 after reporting.
 */
static hid_t check_dataset(struct vstate *v, const char *path, hsize_t dims[2])
{
	char why[512];
	hid_t d = h5d_open_checked(v->file, path, rfs_want(path), dims, why, sizeof(why));

	if (d < 0)
		problem(v, "%s", why);
	return d;
}

/* Checks that a compound dataset has the named members. */
static void check_members(struct vstate *v, hid_t d, const char *path, const char *const *names)
{
	hid_t t = H5Dget_type(d);
	for (int i = 0; names[i]; i++)
		if (H5Tget_member_index(t, names[i]) < 0)
			problem(v, "%s: member '%s' is missing", path, names[i]);
	H5Tclose(t);
}

static void check_root(struct vstate *v)
{
	char fmt[64], ver[64];
	int32_t version = 0;

	if (h5a_read_str(v->file, "format", fmt, sizeof(fmt)))
		problem(v, "/: attribute 'format' is missing or not a fixed-length string");
	else if (strcmp(fmt, RF_FORMAT_NAME))
		problem(v, "/: attribute 'format' is '%s', expected '%s'", fmt, RF_FORMAT_NAME);
	if (h5a_read(v->file, "format_version", H5T_NATIVE_INT32, &version))
		problem(v, "/: attribute 'format_version' is missing");
	else if (version != RF_FORMAT_VERSION)
		problem(v, "/: format_version is %d, this validator checks version %d", version,
			RF_FORMAT_VERSION);
	if (h5a_read_str(v->file, "ditherlab_version", ver, sizeof(ver)))
		problem(v, "/: attribute 'ditherlab_version' is missing");
	static const char *const groups[] = { RFP_RUN,     RFP_ACCEL, RFP_RLG,
					      RFP_QUALITY, RFP_PROV,  NULL };
	for (int i = 0; groups[i]; i++)
		if (H5Lexists(v->file, groups[i], H5P_DEFAULT) <= 0)
			problem(v, "%s: required group is missing", groups[i]);
}

/* Metadata attributes: optional, but one string or number when present
 * (an array of them overflowed readers). */
static void check_meta_attrs(struct vstate *v)
{
	for (const struct rfs_attr *a = rfs_meta_attrs; a->group; a++) {
		char buf[64];
		double x;
		hid_t g;
		if (H5Lexists(v->file, a->group, H5P_DEFAULT) <= 0 ||
		    (g = H5Gopen2(v->file, a->group, H5P_DEFAULT)) < 0)
			continue;
		if ((a->is_string ? h5a_read_str(g, a->name, buf, sizeof(buf))
				  : h5a_read(g, a->name, H5T_NATIVE_DOUBLE, &x)) == H5A_BAD)
			problem(v, "%s: attribute '%s' is not a single %s", a->group, a->name,
				a->is_string ? "string" : "number");
		H5Gclose(g);
	}
}

static void check_group_attrs(struct vstate *v)
{
	double rate = 0;
	int32_t n = 0;
	hid_t g;

	if (H5Lexists(v->file, RFP_ACCEL, H5P_DEFAULT) > 0 &&
	    (g = H5Gopen2(v->file, RFP_ACCEL, H5P_DEFAULT)) >= 0) {
		if (h5a_read(g, "sample_rate_Hz", H5T_NATIVE_DOUBLE, &rate))
			problem(v, "/accel: attribute 'sample_rate_Hz' is missing");
		else if (!(rate > 0) || rate > CHT_MAX_RATE_HZ)
			problem(v, "/accel: sample_rate_Hz is %g, must be in (0, %g]", rate,
				CHT_MAX_RATE_HZ);
		if (h5a_read(g, "n_channels", H5T_NATIVE_INT32, &n))
			problem(v, "/accel: attribute 'n_channels' is missing");
		v->n_channels = n;
		H5Gclose(g);
	}
	if (H5Lexists(v->file, RFP_RLG, H5P_DEFAULT) > 0 &&
	    (g = H5Gopen2(v->file, RFP_RLG, H5P_DEFAULT)) >= 0) {
		if (h5a_read(g, "rate_Hz", H5T_NATIVE_DOUBLE, &rate))
			problem(v, "/rlg: attribute 'rate_Hz' is missing");
		else if (!(rate > 0))
			problem(v, "/rlg: rate_Hz is %g, must be positive", rate);
		if (h5a_read(g, "n_gyros", H5T_NATIVE_INT32, &n))
			problem(v, "/rlg: attribute 'n_gyros' is missing");
		v->n_gyros = n;
		H5Gclose(g);
	}
}

/* Reads every chunk of /accel/counts; counts fully-missing rows per point. */
static void check_counts_data(struct vstate *v, hid_t d, int64_t *missing)
{
	size_t nch = (size_t)v->n_channels, block = 8192;
	int32_t *buf = dl_malloc(block * nch * sizeof(*buf));
	int64_t bad_values = 0, first_bad = -1;

	for (int64_t r0 = 0; r0 < v->rows; r0 += (int64_t)block) {
		hsize_t start[2] = { (hsize_t)r0, 0 }, count[2] = { block, nch };
		hid_t fsp, msp;
		herr_t rc;
		if (r0 + (int64_t)block > v->rows)
			count[0] = (hsize_t)(v->rows - r0);
		fsp = H5Dget_space(d);
		H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start, NULL, count, NULL);
		msp = H5Screate_simple(2, count, NULL);
		rc = H5Dread(d, H5T_NATIVE_INT32, msp, fsp, H5P_DEFAULT, buf);
		H5Sclose(msp);
		H5Sclose(fsp);
		if (rc < 0) {
			problem(v,
				"/accel/counts: rows %lld..%lld cannot be read (file truncated or corrupt)",
				(long long)r0, (long long)(r0 + (int64_t)count[0]));
			break;
		}
		for (hsize_t i = 0; i < count[0]; i++) {
			const int32_t *row = buf + i * nch;
			for (size_t c = 0; c < nch; c++)
				if (row[c] != RF_MISSING &&
				    (row[c] > 8388607 || row[c] < -8388608)) {
					if (first_bad < 0)
						first_bad = r0 + (int64_t)i;
					bad_values++;
				}
			for (size_t p = 0; p + 2 < nch && r0 + (int64_t)i < v->vouched; p += 3)
				if (row[p] == RF_MISSING && row[p + 1] == RF_MISSING &&
				    row[p + 2] == RF_MISSING)
					missing[p / 3 + 1]++;
		}
	}
	if (bad_values)
		problem(v,
			"/accel/counts: %lld values outside the 24-bit range (first in row %lld)",
			(long long)bad_values, (long long)first_bad);
	free(buf);
}

/* A file its writer did not close: rows after its last flush may lack
 * their gap records yet (they were never vouched for). */
static void read_vouched(struct vstate *v)
{
	struct rfs_status st;
	hsize_t dims[2];
	char why[512];
	/* checked as the schema says first: a 2-D status read into one
	 * struct overflowed the stack (check_quality reports the problem) */
	hid_t d = h5d_open_checked(v->file, RFP_STATUS, rfs_want(RFP_STATUS), dims, why,
				   sizeof(why));
	hid_t t = rfs_status_type();
	if (d >= 0 && H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &st) >= 0 &&
	    !st.closed_cleanly && st.accel_rows >= 0 && st.rlg_seconds >= 0) {
		v->vouched = st.accel_rows;
		v->vouched_s = st.rlg_seconds;
	}
	H5Tclose(t);
	if (d >= 0)
		H5Dclose(d);
}

/* Two RLG datasets agree in length: exactly, or in a file its writer did
 * not close, both up to what its last flush vouched for (they grow one
 * after the other, and a kill can fall in between). */
static bool same_rows(const struct vstate *v, hsize_t a, hsize_t b)
{
	if (v->vouched_s == INT64_MAX)
		return a == b;
	return (int64_t)a >= v->vouched_s && (int64_t)b >= v->vouched_s;
}

static void check_accel(struct vstate *v, int64_t *missing)
{
	static const char *const members[] = { "index",       "name",   "point",
					       "axis",        "sign",   "sensitivity_mV_per_g",
					       "position_mm", "serial", "signal",
					       "conversion",  "offset", NULL };
	hsize_t dims[2];
	char why[512];
	hid_t d;

	d = check_dataset(v, RFP_COUNTS, dims);
	if (d >= 0 && h5d_plausible(d, RFP_COUNTS, dims, 2, why, sizeof(why))) {
		problem(v, "%s", why);
		H5Dclose(d);
		d = -1;
	}
	if (d >= 0) {
		v->rows = (int64_t)dims[0];
		if (v->n_channels && (int64_t)dims[1] != v->n_channels)
			problem(v, "/accel/counts: %llu columns, /accel n_channels says %lld",
				(unsigned long long)dims[1], (long long)v->n_channels);
		else if (dims[1] > 0 && dims[1] <= CHT_MAX_CHANNELS) {
			v->n_channels = (int64_t)dims[1];
			check_counts_data(v, d, missing);
		}
		H5Dclose(d);
	}
	const char *vecs[] = { RFP_CONVERSION, RFP_OFFSET };
	for (int i = 0; i < 2; i++) {
		d = check_dataset(v, vecs[i], dims);
		if (d < 0)
			continue;
		if ((int64_t)dims[0] != v->n_channels || dims[0] > CHT_MAX_CHANNELS)
			problem(v, "%s: %llu values, expected one per channel (%lld)", vecs[i],
				(unsigned long long)dims[0], (long long)v->n_channels);
		else if (i == 0 && dims[0] > 0 &&
			 h5d_plausible(d, vecs[i], dims, 1, why, sizeof(why)))
			problem(v, "%s", why);
		else if (i == 0 && dims[0] > 0) {
			double *c = dl_malloc(dims[0] * sizeof(double));
			if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c) >= 0)
				for (hsize_t k = 0; k < dims[0]; k++)
					if (!isfinite(c[k]) || c[k] == 0) {
						problem(v,
							"/accel/conversion[%llu] is %g: must be finite and non-zero",
							(unsigned long long)k, c[k]);
						break;
					}
			free(c);
		}
		H5Dclose(d);
	}
	d = check_dataset(v, RFP_CHANNELS, dims);
	if (d >= 0) {
		check_members(v, d, RFP_CHANNELS, members);
		if ((int64_t)dims[0] != v->n_channels)
			problem(v, "/accel/channels: %llu rows, expected %lld channels",
				(unsigned long long)dims[0], (long long)v->n_channels);
		H5Dclose(d);
	}
}

/* Rows a streamed check reads at a time: bounded memory for any extent. */
#define VBLOCK 65536

/* /rlg/second_index counts up by one, read in blocks. */
static void check_seconds(struct vstate *v, hid_t s, hsize_t n)
{
	int64_t *sec = dl_malloc(VBLOCK * sizeof(*sec)), prev = 0;
	char why[512];

	if (h5d_plausible(s, RFP_RLG_SECOND, &n, 1, why, sizeof(why))) {
		problem(v, "%s", why);
		n = 0;
	}
	for (hsize_t r0 = 0; r0 < n; r0 += VBLOCK) {
		hsize_t k = n - r0 < VBLOCK ? n - r0 : VBLOCK;
		if (h5d_read_rows(s, H5T_NATIVE_INT64, r0, k, sec) < 0) {
			problem(v, "/rlg/second_index: cannot be read (truncated or corrupt)");
			break;
		}
		hsize_t i;
		for (i = 0; i < k && (int64_t)(r0 + i) < v->vouched_s; i++) {
			if ((r0 || i) && (prev == INT64_MAX || sec[i] != prev + 1))
				break;
			prev = sec[i];
		}
		if (i < k && (int64_t)(r0 + i) < v->vouched_s) {
			problem(v,
				"/rlg/second_index: row %llu is %lld after %lld (must count up by one)",
				(unsigned long long)(r0 + i), (long long)sec[i], (long long)prev);
			break;
		}
	}
	free(sec);
}

static void check_rlg(struct vstate *v)
{
	static const char *const members[] = {
		"index", "name", "axis", "dither_Hz", "scale_arcsec_per_count", NULL
	};
	hsize_t dc[2], dv[2], ds[2], dg[2];
	hid_t c = check_dataset(v, RFP_RLG_COUNTS, dc);
	hid_t val = check_dataset(v, RFP_RLG_VALID, dv);
	hid_t s = check_dataset(v, RFP_RLG_SECOND, ds);
	hid_t g = check_dataset(v, RFP_GYROS, dg);

	if (c >= 0 && val >= 0 && (!same_rows(v, dc[0], dv[0]) || dc[1] != dv[1]))
		problem(v, "/rlg/valid: shape %llux%llu differs from /rlg/counts %llux%llu",
			(unsigned long long)dv[0], (unsigned long long)dv[1],
			(unsigned long long)dc[0], (unsigned long long)dc[1]);
	if (c >= 0 && s >= 0 && !same_rows(v, dc[0], ds[0]))
		problem(v, "/rlg/second_index: %llu rows, /rlg/counts has %llu",
			(unsigned long long)ds[0], (unsigned long long)dc[0]);
	if (c >= 0 && v->n_gyros && (int64_t)dc[1] != v->n_gyros)
		problem(v, "/rlg/counts: %llu columns, /rlg n_gyros says %lld",
			(unsigned long long)dc[1], (long long)v->n_gyros);
	if (g >= 0) {
		check_members(v, g, RFP_GYROS, members);
		if ((int64_t)dg[0] != v->n_gyros)
			problem(v, "/rlg/gyros: %llu rows, /rlg n_gyros says %lld",
				(unsigned long long)dg[0], (long long)v->n_gyros);
	}
	if (s >= 0)
		check_seconds(v, s, ds[0]);
	v->seconds = c >= 0 ? (int64_t)dc[0] : 0;
	if (c >= 0)
		H5Dclose(c);
	if (val >= 0)
		H5Dclose(val);
	if (s >= 0)
		H5Dclose(s);
	if (g >= 0)
		H5Dclose(g);
}

/* the first bad gap records listed; the rest are counted */
#define MAX_GAP_PROBLEMS 20

/* One gap record: inside the run (no overflow on any values), of a known
 * group; adds what it covers to covered[point]. */
static void check_gap(struct vstate *v, const struct rf_gap *g, hsize_t i, int64_t *covered,
		      int *shown)
{
	bool gyro = g->group >= RF_GROUP_GYRO_BASE;
	int64_t len = gyro ? v->seconds : v->rows;
	int npoints = (int)(v->n_channels / 3);
	bool quiet = ++*shown > MAX_GAP_PROBLEMS;

	if (g->count <= 0 || g->first < 0 || g->first > len || g->count > len - g->first) {
		if (!quiet)
			problem(v,
				"/quality/gaps[%llu]: %lld samples from %lld of group %d are outside the run (%lld)",
				(unsigned long long)i, (long long)g->count, (long long)g->first,
				g->group, (long long)len);
	} else if (!gyro && g->group >= 1 && g->group <= npoints && g->group <= CHT_MAX_POINTS) {
		covered[g->group] = g->count > INT64_MAX - covered[g->group]
					  ? INT64_MAX
					  : covered[g->group] + g->count;
		--*shown;
	} else if (!gyro || g->group >= RF_GROUP_GYRO_BASE + v->n_gyros) {
		if (!quiet)
			problem(v, "/quality/gaps[%llu]: unknown channel group %d",
				(unsigned long long)i, g->group);
	} else {
		--*shown;
	}
}

/* Gap records: inside the run, and covering exactly the missing samples. */
static void check_gaps(struct vstate *v, const int64_t *missing)
{
	static const char *const members[] = { "group", "first", "count", NULL };
	int64_t covered[CHT_MAX_POINTS + 1] = { 0 };
	hsize_t dims[2];
	hid_t d = check_dataset(v, RFP_GAPS, dims);
	hid_t t;
	struct rf_gap *g;
	int npoints = (int)(v->n_channels / 3), shown = 0;
	char why[512];

	if (d < 0)
		return;
	if (h5d_plausible(d, RFP_GAPS, dims, 1, why, sizeof(why))) {
		problem(v, "%s", why);
		dims[0] = 0;
	}
	check_members(v, d, RFP_GAPS, members);
	t = rfs_gap_type();
	g = dl_malloc(VBLOCK * sizeof(*g));
	for (hsize_t r0 = 0; r0 < dims[0]; r0 += VBLOCK) {
		hsize_t k = dims[0] - r0 < VBLOCK ? dims[0] - r0 : VBLOCK;
		if (h5d_read_rows(d, t, r0, k, g) < 0) {
			problem(v, "/quality/gaps: cannot be read");
			break;
		}
		for (hsize_t i = 0; i < k; i++)
			check_gap(v, &g[i], r0 + i, covered, &shown);
	}
	if (shown > MAX_GAP_PROBLEMS)
		problem(v, "/quality/gaps: %d more bad records", shown - MAX_GAP_PROBLEMS);
	for (int p = 1; p <= npoints && p <= CHT_MAX_POINTS; p++)
		if (covered[p] != missing[p])
			problem(v,
				"point %d: %lld samples are missing from /accel/counts but gap records cover %lld",
				p, (long long)missing[p], (long long)covered[p]);
	free(g);
	H5Tclose(t);
	H5Dclose(d);
}

static void check_quality(struct vstate *v)
{
	char why[512];
	hsize_t dims[2];
	hid_t d;
	struct rfs_status st;
	hid_t t;

	const struct {
		const char *path;
		const char *const *members;
	} tables[] = {
		{ RFP_FRAMES, (const char *const[]){ "cause", "count", NULL } },
		{ RFP_REJECTS, (const char *const[]){ "record", "cause", "text", NULL } },
		{ RFP_COMPLETE,
		  (const char *const[]){ "group", "expected", "received", "fraction", NULL } },
		{ RFP_EVENTS, (const char *const[]){ "time_s", "kind", "text", NULL } },
	};
	for (size_t i = 0; i < sizeof(tables) / sizeof(tables[0]); i++) {
		d = check_dataset(v, tables[i].path, dims);
		if (d >= 0) {
			if (h5d_plausible(d, tables[i].path, dims, 1, why, sizeof(why)))
				problem(v, "%s", why);
			check_members(v, d, tables[i].path, tables[i].members);
			H5Dclose(d);
		}
	}
	d = check_dataset(v, RFP_STATUS, dims);
	if (d < 0)
		return;
	t = rfs_status_type();
	if (H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &st) < 0) {
		problem(v, "/quality/status: cannot be read (wrong members?)");
	} else {
		/* not closed cleanly: the status is the last flush's, and the
		 * rows written after it may be there too */
		bool open_end = !st.closed_cleanly;
		if (open_end ? st.accel_rows > v->rows : st.accel_rows != v->rows)
			problem(v,
				"/quality/status: accel_rows is %lld but /accel/counts has %lld rows (file cut short?)",
				(long long)st.accel_rows, (long long)v->rows);
		if (open_end ? st.rlg_seconds > v->seconds : st.rlg_seconds != v->seconds)
			problem(v,
				"/quality/status: rlg_seconds is %lld but /rlg/counts has %lld rows",
				(long long)st.rlg_seconds, (long long)v->seconds);
	}
	H5Tclose(t);
	H5Dclose(d);
}

int rf_validate(const char *path, void (*report)(const char *problem, void *ctx), void *ctx,
		struct dl_err *err)
{
	FILE *f;

	rfs_quiet_hdf5();
	if (!(f = fopen(path, "rb")))
		return dl_fail(err, DL_EIO, "%s: cannot open: no such file or not readable", path);
	fclose(f);
	if (H5Fis_hdf5(path) <= 0)
		return dl_fail(err, DL_EINVAL,
			       "%s: not an HDF5 file (or its superblock is truncated)", path);
	int pid = rf_writer_pid(path);
	if (pid)
		return dl_fail(
			err, DL_EINVAL,
			"%s: being written (process %d has it open); run validate after it closes",
			path, pid);
	return rfs_validate_fapl(path, H5P_DEFAULT, report, ctx, err);
}

int rfs_validate_fapl(const char *path, hid_t fapl, void (*report)(const char *problem, void *ctx),
		      void *ctx, struct dl_err *err)
{
	struct vstate v = { .report = report, .ctx = ctx };
	int64_t missing[CHT_MAX_POINTS + 2] = { 0 };

	rfs_quiet_hdf5();
	v.vouched = v.vouched_s = INT64_MAX;
	v.file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
	if (v.file < 0) {
		/* a crashed SWMR writer leaves its superblock marked open; a SWMR
		 * read takes the file as it is, as the reader does */
		v.file = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
	}
	if (v.file < 0)
		return dl_fail(err, DL_EINVAL, "%s: HDF5 cannot open it (truncated or damaged)",
			       path);
	check_root(&v);
	read_vouched(&v);
	check_group_attrs(&v);
	check_meta_attrs(&v);
	check_accel(&v, missing);
	check_rlg(&v);
	check_gaps(&v, missing);
	check_quality(&v);
	if (H5Lexists(v.file, RFP_CONFIG, H5P_DEFAULT) <= 0)
		problem(&v, "%s: required dataset is missing", RFP_CONFIG);
	H5Fclose(v.file);
	return v.problems;
}

/* Whether process `pid`'s descriptor `fd` is open for writing. */
static bool fd_writes(const char *pid, const char *fd)
{
	char p[600], line[128];
	snprintf(p, sizeof(p), "/proc/%s/fdinfo/%s", pid, fd);
	FILE *f = fopen(p, "r");
	bool w = false;
	while (f && fgets(line, sizeof(line), f))
		if (!strncmp(line, "flags:", 6))
			w = (strtoul(line + 6, NULL, 8) & O_ACCMODE) != O_RDONLY;
	if (f)
		fclose(f);
	return w;
}

/* Whether process `pid` has the file (dev, ino) open for writing. */
static bool pid_writes(const char *pid, const struct stat *sb)
{
	char p[600];
	snprintf(p, sizeof(p), "/proc/%s/fd", pid);
	DIR *d = opendir(p);
	struct dirent *e;
	bool w = false;
	while (d && !w && (e = readdir(d))) {
		struct stat fs;
		snprintf(p, sizeof(p), "/proc/%s/fd/%s", pid, e->d_name);
		if (e->d_name[0] != '.' && !stat(p, &fs) && fs.st_dev == sb->st_dev &&
		    fs.st_ino == sb->st_ino)
			w = fd_writes(pid, e->d_name);
	}
	if (d)
		closedir(d);
	return w;
}

int rf_writer_pid(const char *path)
{
	struct stat sb;
	DIR *d;
	struct dirent *e;
	int found = 0, self = (int)getpid();
	if (stat(path, &sb) || !(d = opendir("/proc")))
		return 0;
	while (!found && (e = readdir(d))) {
		int pid = atoi(e->d_name);
		if (pid > 0 && pid != self && pid_writes(e->d_name, &sb))
			found = pid;
	}
	closedir(d);
	return found;
}

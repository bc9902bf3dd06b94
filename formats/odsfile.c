/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * odsfile.c - the operating-deflection-shape file (format
 * "ditherlab-ods", formats/ods-file.md): writer and the checking reader.
 * Two flat compound tables, /gyros and /lines (one row per gyro and
 * channel, grouped by gyro), so that h5py reads a column as
 * f["lines"]["amp"] and a program reads it back without guessing shapes.
 */
#include "odsfile.h"
#include "../common/outfile.h"
#include "h5attr.h"
#include "provenance.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ods_gyro_alloc(struct ods_gyro *g, int nline)
{
	free(g->line);
	g->line = dl_calloc(nline > 0 ? (size_t)nline : 1, sizeof(*g->line));
	g->nline = nline;
}

void ods_set_release(struct ods_set *s)
{
	for (int g = 0; g < ODS_MAX_GYROS; g++)
		free(s->gyro[g].line);
	memset(s, 0, sizeof(*s));
}

int ods_find_line(const struct ods_gyro *g, const char *channel)
{
	for (int i = 0; i < g->nline; i++)
		if (!strcmp(g->line[i].channel, channel))
			return i;
	return -1;
}

/* ------------------------------------------------------------ records */

struct gyro_rec {
	char name[16];
	char axis[2];
	double f_nominal_Hz, f_Hz;
	int32_t reference;
	char reference_channel[16];
	int32_t n_lines;
	int64_t segments_used, segments_skipped;
};

struct line_rec {
	int32_t gyro; /* row in /gyros */
	char gyro_name[16];
	char channel[16];
	int32_t point;
	char axis[2];
	double freq_Hz;
	double resp_re, resp_im; /* what the reader takes */
	double amp, phase_deg;   /* the same, for a reader's convenience */
	double coherence;
};

static const struct h5t_member gyro_members[] = {
	{ "name", HOFFSET(struct gyro_rec, name), H5T_M_STR, 16 },
	{ "axis", HOFFSET(struct gyro_rec, axis), H5T_M_STR, 2 },
	{ "f_nominal_Hz", HOFFSET(struct gyro_rec, f_nominal_Hz), H5T_M_F64, 0 },
	{ "f_Hz", HOFFSET(struct gyro_rec, f_Hz), H5T_M_F64, 0 },
	{ "reference", HOFFSET(struct gyro_rec, reference), H5T_M_I32, 0 },
	{ "reference_channel", HOFFSET(struct gyro_rec, reference_channel), H5T_M_STR, 16 },
	{ "n_lines", HOFFSET(struct gyro_rec, n_lines), H5T_M_I32, 0 },
	{ "segments_used", HOFFSET(struct gyro_rec, segments_used), H5T_M_I64, 0 },
	{ "segments_skipped", HOFFSET(struct gyro_rec, segments_skipped), H5T_M_I64, 0 },
};

static const struct h5t_member line_members[] = {
	{ "gyro", HOFFSET(struct line_rec, gyro), H5T_M_I32, 0 },
	{ "gyro_name", HOFFSET(struct line_rec, gyro_name), H5T_M_STR, 16 },
	{ "channel", HOFFSET(struct line_rec, channel), H5T_M_STR, 16 },
	{ "point", HOFFSET(struct line_rec, point), H5T_M_I32, 0 },
	{ "axis", HOFFSET(struct line_rec, axis), H5T_M_STR, 2 },
	{ "freq_Hz", HOFFSET(struct line_rec, freq_Hz), H5T_M_F64, 0 },
	{ "resp_re", HOFFSET(struct line_rec, resp_re), H5T_M_F64, 0 },
	{ "resp_im", HOFFSET(struct line_rec, resp_im), H5T_M_F64, 0 },
	{ "amp", HOFFSET(struct line_rec, amp), H5T_M_F64, 0 },
	{ "phase_deg", HOFFSET(struct line_rec, phase_deg), H5T_M_F64, 0 },
	{ "coherence", HOFFSET(struct line_rec, coherence), H5T_M_F64, 0 },
};

#define NELEM(a) (sizeof(a) / sizeof((a)[0]))

static hid_t gyro_type(void)
{
	return h5t_compound(sizeof(struct gyro_rec), gyro_members, NELEM(gyro_members));
}

static hid_t line_type(void)
{
	return h5t_compound(sizeof(struct line_rec), line_members, NELEM(line_members));
}

/* The attributes of /ods and /provenance and their places in struct ods_set. */
#define F(name, field, kind) \
	{ \
		name, kind, offsetof(struct ods_set, field), sizeof(((struct ods_set *)0)->field) \
	}
static const struct h5a_field ods_attrs[] = {
	F("sample_rate_Hz", sample_rate_Hz, H5A_F64),
	F("resolution_Hz", resolution_Hz, H5A_F64),
	F("window", window, H5A_STR),
	F("segment_length", segment_length, H5A_I64),
	F("time_from_s", time_from_s, H5A_F64),
	F("time_to_s", time_to_s, H5A_F64),
	F("options", options, H5A_STR),
	F("run_file", run_path, H5A_STR),
	F("run_sha256", run_sha256, H5A_STR),
	F("run_label", run_label, H5A_STR),
	F("imu_serial", imu_serial, H5A_STR),
};
static const struct h5a_field prov_attrs[] = {
	F("ditherlab_version", ditherlab_version, H5A_STR),
	F("created_utc", created_utc, H5A_STR),
	F("command_line", command_line, H5A_STR),
};
#undef F

/* ------------------------------------------------------------ writing */

static int write_attrs(hid_t g, const struct ods_set *s)
{
	int rc = 0;

	for (size_t i = 0; i < NELEM(ods_attrs); i++) {
		const char *p = (const char *)s + ods_attrs[i].off;
		switch (ods_attrs[i].kind) {
		case H5A_F64: rc |= h5a_write_f64(g, ods_attrs[i].name, *(const double *)p); break;
		case H5A_I64: rc |= h5a_write_i64(g, ods_attrs[i].name, *(const int64_t *)p); break;
		default: rc |= h5a_write_str(g, ods_attrs[i].name, p);
		}
	}
	return rc;
}

static int write_tables(hid_t f, const struct ods_set *s)
{
	struct gyro_rec gr[ODS_MAX_GYROS];
	struct line_rec *lr;
	size_t n = 0;
	hid_t gt = gyro_type(), lt = line_type();
	int rc;

	for (int g = 0; g < s->ngyro; g++)
		n += (size_t)s->gyro[g].nline;
	lr = dl_calloc(n + 1, sizeof(*lr));
	memset(gr, 0, sizeof(gr));
	n = 0;
	for (int g = 0; g < s->ngyro; g++) {
		const struct ods_gyro *og = &s->gyro[g];
		dl_strlcpy(gr[g].name, og->name, sizeof(gr[g].name));
		gr[g].axis[0] = og->axis;
		gr[g].f_nominal_Hz = og->f_nominal_Hz;
		gr[g].f_Hz = og->f_Hz;
		gr[g].reference = og->reference;
		if (og->reference >= 0 && og->reference < og->nline)
			dl_strlcpy(gr[g].reference_channel, og->line[og->reference].channel,
				   sizeof(gr[g].reference_channel));
		gr[g].n_lines = og->nline;
		gr[g].segments_used = og->segments_used;
		gr[g].segments_skipped = og->segments_skipped;
		for (int i = 0; i < og->nline; i++, n++) {
			const struct ods_line *l = &og->line[i];
			lr[n].gyro = g;
			dl_strlcpy(lr[n].gyro_name, og->name, sizeof(lr[n].gyro_name));
			dl_strlcpy(lr[n].channel, l->channel, sizeof(lr[n].channel));
			lr[n].point = l->point;
			lr[n].axis[0] = l->axis;
			lr[n].freq_Hz = og->f_Hz;
			lr[n].resp_re = creal(l->resp);
			lr[n].resp_im = cimag(l->resp);
			lr[n].amp = cabs(l->resp);
			lr[n].phase_deg = carg(l->resp) * 180 / M_PI;
			lr[n].coherence = l->coherence;
		}
	}
	rc = h5d_write_table(f, "gyros", gt, (size_t)s->ngyro, gr);
	rc |= h5d_write_table(f, "lines", lt, n, lr);
	H5Tclose(gt);
	H5Tclose(lt);
	free(lr);
	return rc;
}

int ods_file_write(const char *path, const struct ods_set *s, bool force, const char *command_line,
		   struct dl_err *err)
{
	struct provenance p = { .command_line = command_line ? command_line : "",
				.source_kind = "ods" };
	struct outfile of;
	hid_t f, g;
	int rc;

	if ((f = h5f_create_output(&of, path, force, H5P_DEFAULT, H5P_DEFAULT, err)) < 0)
		return err->code;
	prov_add_source(&p, s->run_path, s->run_sha256);
	rc = h5a_write_str(f, "format", ODS_FORMAT_NAME);
	rc |= h5a_write_i64(f, "format_version", ODS_FORMAT_VERSION);
	rc |= prov_write_h5(f, &p);
	g = H5Gcreate2(f, "ods", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
	rc |= g < 0 ? -1 : write_attrs(g, s);
	if (g >= 0)
		H5Gclose(g);
	rc |= write_tables(f, s);
	if (rc)
		rc = dl_fail(err, DL_EIO, "%s: writing the ODS file failed", path);
	return h5f_close_output(&of, f, rc, err);
}

/* ------------------------------------------------------------ reading */

/* Reads the 1-D compound table `name` of at most max records (at least
 * one) into a new buffer of records of mtype.  NULL with why. */
static void *read_table(hid_t f, const char *name, hid_t mtype, size_t rec, long max, long *n,
			char *why, size_t wn)
{
	struct h5d_want w = { H5T_COMPOUND, 0, 0, 1 };
	hsize_t dims[2];
	hid_t d = h5d_open_checked(f, name, &w, dims, why, wn);
	void *buf;

	if (d < 0)
		return NULL;
	if (h5d_plausible(d, name, dims, 1, why, wn) || dims[0] < 1 || dims[0] > (hsize_t)max) {
		if (dims[0] < 1 || dims[0] > (hsize_t)max)
			snprintf(why, wn, "%s: %llu records, expected 1..%ld", name,
				 (unsigned long long)dims[0], max);
		H5Dclose(d);
		return NULL;
	}
	buf = dl_calloc((size_t)dims[0], rec);
	if (H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
		snprintf(why, wn, "%s: cannot be read (missing members, wrong types or corrupt)",
			 name);
		free(buf);
		H5Dclose(d);
		return NULL;
	}
	h5t_terminate_strings(mtype, buf, (size_t)dims[0]);
	H5Dclose(d);
	*n = (long)dims[0];
	return buf;
}

static bool axis_ok(char a)
{
	return a == 'x' || a == 'y' || a == 'z';
}

/* Checks gyro record g and fills s->gyro[g] (lines allocated). */
static int take_gyro(struct ods_set *s, int g, const struct gyro_rec *r, char *why, size_t wn)
{
	struct ods_gyro *og = &s->gyro[g];

	if (!r->name[0] || !axis_ok(r->axis[0]) || !(r->f_nominal_Hz > 0) ||
	    !isfinite(r->f_nominal_Hz) || !(r->f_Hz > 0) || !isfinite(r->f_Hz)) {
		snprintf(why, wn,
			 "/gyros: record %d: empty name, axis not x/y/z or frequency "
			 "not a positive number",
			 g);
		return -1;
	}
	if (r->n_lines < 1 || r->n_lines > ODS_MAX_LINES || r->reference < 0 ||
	    r->reference >= r->n_lines || r->segments_used < 1 || r->segments_skipped < 0) {
		snprintf(why, wn,
			 "/gyros: record %d (%s): n_lines %d (1..%d), reference %d or "
			 "segment counts out of range",
			 g, r->name, r->n_lines, ODS_MAX_LINES, r->reference);
		return -1;
	}
	dl_strlcpy(og->name, r->name, sizeof(og->name));
	og->axis = r->axis[0];
	og->f_nominal_Hz = r->f_nominal_Hz;
	og->f_Hz = r->f_Hz;
	og->reference = r->reference;
	og->segments_used = r->segments_used;
	og->segments_skipped = r->segments_skipped;
	ods_gyro_alloc(og, r->n_lines);
	return 0;
}

static int take_line(struct ods_line *l, const struct line_rec *r, long i, int g, char *why,
		     size_t wn)
{
	if (r->gyro != g) {
		snprintf(why, wn,
			 "/lines: record %ld belongs to gyro %d, expected %d (rows are "
			 "grouped by gyro, n_lines each)",
			 i, r->gyro, g);
		return -1;
	}
	if (!r->channel[0] || strlen(r->channel) >= sizeof(l->channel) || !axis_ok(r->axis[0]) ||
	    r->point < 1 || r->point > CHT_MAX_POINTS || !isfinite(r->resp_re) ||
	    !isfinite(r->resp_im) || !(r->coherence >= 0 && r->coherence <= 1)) {
		snprintf(why, wn,
			 "/lines: record %ld: bad channel name, point, axis, a response "
			 "that is not finite or a coherence outside 0..1",
			 i);
		return -1;
	}
	dl_strlcpy(l->channel, r->channel, sizeof(l->channel));
	l->point = r->point;
	l->axis = r->axis[0];
	l->resp = r->resp_re + I * r->resp_im;
	l->coherence = r->coherence;
	return 0;
}

static int read_tables(hid_t f, struct ods_set *s, char *why, size_t wn)
{
	hid_t gt = gyro_type(), lt = line_type();
	long ng = 0, nl = 0, want = 0, i = 0;
	struct gyro_rec *gr = read_table(f, "/gyros", gt, sizeof(*gr), ODS_MAX_GYROS, &ng, why, wn);
	struct line_rec *lr = gr ? read_table(f, "/lines", lt, sizeof(*lr),
					      (long)ODS_MAX_GYROS * ODS_MAX_LINES, &nl, why, wn)
				 : NULL;
	int rc = lr ? 0 : -1;

	for (int g = 0; g < ng && !rc; g++) {
		rc = take_gyro(s, g, &gr[g], why, wn);
		want += rc ? 0 : gr[g].n_lines;
		s->ngyro = g + 1;
	}
	if (!rc && want != nl) {
		snprintf(why, wn, "/lines: %ld records, /gyros' n_lines add up to %ld", nl, want);
		rc = -1;
	}
	for (int g = 0; g < s->ngyro && !rc; g++)
		for (int k = 0; k < s->gyro[g].nline && !rc; k++, i++)
			rc = take_line(&s->gyro[g].line[k], &lr[i], i, g, why, wn);
	free(gr);
	free(lr);
	H5Tclose(gt);
	H5Tclose(lt);
	return rc;
}

static int read_file(hid_t f, struct ods_set *s, const char *path, struct dl_err *err)
{
	char fmt[64] = "", why[512];
	int64_t ver = 0;
	hid_t g;
	int rc;

	if (h5a_read_str(f, "format", fmt, sizeof(fmt)) || strcmp(fmt, ODS_FORMAT_NAME))
		return dl_fail(err, DL_EINVAL,
			       "%s: not a ditherlab ODS file (root attribute format is '%s')", path,
			       fmt);
	if (h5a_read(f, "format_version", H5T_NATIVE_INT64, &ver) || ver != ODS_FORMAT_VERSION)
		return dl_fail(err, DL_EINVAL,
			       "%s: unsupported ODS file version %lld (this ditherlab reads %d)",
			       path, (long long)ver, ODS_FORMAT_VERSION);
	if (H5Lexists(f, "provenance", H5P_DEFAULT) > 0 &&
	    (g = H5Gopen2(f, "provenance", H5P_DEFAULT)) >= 0) {
		rc = h5a_read_fields(g, PROV_GROUP, prov_attrs, NELEM(prov_attrs), false, s, why,
				     sizeof(why));
		H5Gclose(g);
		if (rc)
			return dl_fail(err, DL_EINVAL, "%s: %s", path, why);
	}
	if (H5Lexists(f, "ods", H5P_DEFAULT) <= 0 || (g = H5Gopen2(f, "ods", H5P_DEFAULT)) < 0)
		return dl_fail(err, DL_EINVAL, "%s: /ods: required group is missing", path);
	rc = h5a_read_fields(g, "/ods", ods_attrs, NELEM(ods_attrs), true, s, why, sizeof(why));
	H5Gclose(g);
	if (!rc && (!(s->resolution_Hz > 0) || !(s->sample_rate_Hz > 0) || s->segment_length < 8)) {
		snprintf(why, sizeof(why),
			 "/ods: sample rate, resolution or segment length out "
			 "of range");
		rc = -1;
	}
	if (!rc)
		rc = read_tables(f, s, why, sizeof(why));
	return rc ? dl_fail(err, DL_EINVAL, "%s: %s", path, why) : 0;
}

int ods_file_read_fapl(const char *path, hid_t fapl, struct ods_set *s, struct dl_err *err)
{
	hid_t f;
	int rc;

	memset(s, 0, sizeof(*s));
	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
	if ((f = H5Fopen(path, H5F_ACC_RDONLY, fapl)) < 0)
		return dl_fail(err, DL_EINVAL, "%s: cannot open as an HDF5 file", path);
	rc = read_file(f, s, path, err);
	H5Fclose(f);
	if (rc)
		ods_set_release(s);
	return rc;
}

int ods_file_read(const char *path, struct ods_set *s, struct dl_err *err)
{
	return ods_file_read_fapl(path, H5P_DEFAULT, s, err);
}

bool ods_file_probe(const char *path)
{
	char fmt[64] = "";
	hid_t f;

	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
	if (H5Fis_hdf5(path) <= 0 || (f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT)) < 0)
		return false;
	h5a_read_str(f, "format", fmt, sizeof(fmt));
	H5Fclose(f);
	return !strcmp(fmt, ODS_FORMAT_NAME);
}

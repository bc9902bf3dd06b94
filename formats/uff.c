/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * uff.c - writer of UFF datasets 151, 164 and 58/58b (layout in uff.h).
 */
#include "uff.h"
#include "../common/outfile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

struct uff_writer {
	struct outfile of;
	FILE *f;
	enum uff_encoding enc;
	char date[16], time[16]; /* "14-Dec-26", "19:47:10" */
};

void uff58_init(struct uff58 *r)
{
	memset(r, 0, sizeof(*r));
	r->dx = 1.0;
}

/* A string for a fixed-width field: NULL -> "NONE", control characters
 * -> spaces, at most `width` characters. */
static const char *field(const char *s, size_t width, char *buf)
{
	size_t i;

	if (!s || !*s)
		s = "NONE";
	for (i = 0; i < width && s[i]; i++)
		buf[i] = (s[i] < 0x20 || s[i] > 0x7e) ? ' ' : s[i];
	buf[i] = 0;
	return buf;
}

static void stamp(struct uff_writer *w)
{
	static const char *const mon[] = { "Jan", "Feb", "Mar", "Apr", "May", "Jun",
					   "Jul", "Aug", "Sep", "Oct", "Nov", "Dec" };
	time_t now = time(NULL);
	struct tm tm;

	gmtime_r(&now, &tm);
	snprintf(w->date, sizeof(w->date), "%02d-%s-%02d", tm.tm_mday, mon[tm.tm_mon],
		 tm.tm_year % 100);
	snprintf(w->time, sizeof(w->time), "%02d:%02d:%02d", tm.tm_hour, tm.tm_min, tm.tm_sec);
}

static void write_151(struct uff_writer *w, const struct uff_header *h)
{
	char b[96];
	FILE *f = w->f;

	fprintf(f, "%6d\n%6d\n", -1, 151);
	fprintf(f, "%-80s\n", field(h ? h->model_name : NULL, 80, b));
	fprintf(f, "%-80s\n", field(h ? h->description : NULL, 80, b));
	fprintf(f, "%-80s\n", field(h ? h->application : NULL, 80, b));
	fprintf(f, "%-10s%-10s%10d%10d%10d\n", w->date, w->time, 0, 0, 0);
	fprintf(f, "%-10s%-10s\n", w->date, w->time);
	fprintf(f, "%-80s\n", field(h ? h->application : NULL, 80, b));
	fprintf(f, "%-10s%-10s\n", w->date, w->time);
	fprintf(f, "%6d\n", -1);
}

/* A D25.17 field: like %25.17E with the exponent letter D. */
static void put_d25(FILE *f, double v)
{
	char b[40], *e;

	snprintf(b, sizeof(b), "%25.17E", v);
	if ((e = strchr(b, 'E')))
		*e = 'D';
	fputs(b, f);
}

static void write_164(struct uff_writer *w)
{
	FILE *f = w->f;

	fprintf(f, "%6d\n%6d\n", -1, 164);
	fprintf(f, "%10d%-20s%10d\n", 1, "SI", 2);
	put_d25(f, 1.0);
	put_d25(f, 1.0);
	put_d25(f, 1.0);
	fputc('\n', f);
	put_d25(f, 273.15);
	fputc('\n', f);
	fprintf(f, "%6d\n", -1);
}

struct uff_writer *uff_create(const char *path, enum uff_encoding enc, const struct uff_header *h,
			      bool force, struct dl_err *err)
{
	struct uff_writer *w = dl_calloc(1, sizeof(*w));

	w->enc = enc;
	if (!(w->f = outfile_open_stream(&w->of, path, force, err))) {
		free(w);
		return NULL;
	}
	stamp(w);
	write_151(w, h);
	write_164(w);
	return w;
}

static void write_axis(FILE *f, const struct uff58_axis *a)
{
	char l[24], u[24];

	fprintf(f, "%10d%5d%5d%5d %-20s %-20s\n", a->data_type, a->length_exp, a->force_exp,
		a->temp_exp, field(a->label, 20, l), field(a->units, 20, u));
}

static int values_per_point(const struct uff58 *r)
{
	return (r->complex_data ? 2 : 1) + (r->x ? 1 : 0);
}

/* The k-th value of the data stream: [x,] re [, im] per point. */
static double value_at(const struct uff58 *r, size_t k)
{
	int per = values_per_point(r);
	size_t i = k / (size_t)per, j = k % (size_t)per;
	double v;

	if (r->x && j == 0)
		return r->x[i];
	if (r->x)
		j--;
	v = j == 0 ? r->re[i] : r->im[i];
	return fabs(v) < 1e-99 ? 0.0 : v;
}

static void write_header_lines(struct uff_writer *w, const struct uff58 *r, size_t nvals)
{
	FILE *f = w->f;
	char b[96], e1[12], e2[12];

	fprintf(f, "%6d\n", -1);
	if (w->enc == UFF_BINARY)
		fprintf(f, "%6db%6d%6d%12d%12zu%6d%6d%12d%12d\n", 58, 1, 2, 11, nvals * 8, 0, 0, 0,
			0);
	else
		fprintf(f, "%6d\n", 58);
	for (int i = 0; i < 5; i++)
		fprintf(f, "%-80s\n", field(r->id[i], 80, b));
	fprintf(f, "%5d%10d%5d%10d %-10s%10d%4d %-10s%10d%4d\n", r->func_type, r->func_id,
		r->version, r->load_case, field(r->rsp_entity, 10, e1), r->rsp_node, r->rsp_dir,
		field(r->ref_entity, 10, e2), r->ref_node, r->ref_dir);
	fprintf(f, "%10d%10zu%10d%13.5E%13.5E%13.5E\n", r->complex_data ? 6 : 4, r->n, r->x ? 0 : 1,
		r->x ? 0.0 : r->x_min, r->x ? 0.0 : r->dx, r->z_value);
	write_axis(f, &r->abscissa);
	write_axis(f, &r->ordinate);
	write_axis(f, &r->denominator);
	write_axis(f, &r->z_axis);
}

static void write_binary(FILE *f, const struct uff58 *r, size_t nvals)
{
	for (size_t k = 0; k < nvals; k++) {
		double v = value_at(r, k);
		unsigned char b[8];
		uint64_t u;
		memcpy(&u, &v, 8);
		for (int i = 0; i < 8; i++)
			b[i] = (unsigned char)(u >> (8 * i)); /* little endian */
		fwrite(b, 1, 8, f);
	}
}

static void write_ascii(FILE *f, const struct uff58 *r, size_t nvals)
{
	int per = values_per_point(r);

	for (size_t k = 0; k < nvals; k++) {
		int j = (int)(k % (size_t)per);
		bool abscissa = r->x && j == 0;
		bool eol;
		fprintf(f, abscissa ? "%13.5E" : "%20.12E", value_at(r, k));
		if (!r->x)
			eol = k % 4 == 3; /* 4E20.12 */
		else if (!r->complex_data)
			eol = k % 4 == 3; /* 2(E13.5,E20.12) */
		else
			eol = j == 2; /* E13.5,2E20.12 */
		if (eol || k + 1 == nvals)
			fputc('\n', f);
	}
}

int uff58_write(struct uff_writer *w, const struct uff58 *r, struct dl_err *err)
{
	size_t nvals;

	if (r->n < 1 || !r->re || (r->complex_data && !r->im))
		return dl_fail(err, DL_EINVAL, "UFF 58: no data values");
	if (!r->x && !(r->dx > 0))
		return dl_fail(err, DL_EINVAL, "UFF 58: abscissa increment %g is not positive",
			       r->dx);
	nvals = r->n * (size_t)values_per_point(r);
	write_header_lines(w, r, nvals);
	if (w->enc == UFF_BINARY)
		write_binary(w->f, r, nvals);
	else
		write_ascii(w->f, r, nvals);
	fprintf(w->f, "%6d\n", -1);
	if (ferror(w->f))
		return dl_fail(err, DL_EIO, "%s: write failed", w->of.final_path);
	return 0;
}

int uff_close(struct uff_writer *w, struct dl_err *err)
{
	int rc = outfile_close_stream(&w->of, w->f, 0, err);

	free(w);
	return rc;
}

void uff_abort(struct uff_writer *w)
{
	if (!w)
		return;
	fclose(w->f);
	outfile_abort(&w->of);
	free(w);
}

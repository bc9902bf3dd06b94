/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyroseries.c - loading gyro rate series: run files through the run-file
 * reader, text/CSV through formats/gyrotext.h and .npy through
 * formats/npy.h; here the file is recognised, the columns chosen and
 * converted to deg/h.  See gyroseries.h.
 */
#include "gyroseries.h"
#include "../formats/runfile.h"
#include "../formats/chantab.h"
#include "../formats/gyrotext.h"
#include "../formats/npy.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#define GS_MAX_COLS GYROTEXT_MAX_COLS /* the same for .npy files */

int gyroseries_units_parse(const char *text)
{
	static const char *const names[] = { "deg/h", "deg/s", "arcsec", "counts" };

	for (int i = 0; i < 4; i++)
		if (!strcmp(text, names[i]))
			return i;
	return -1;
}

void gyroseries_destroy(struct gyro_series *s, int n)
{
	if (!s)
		return;
	for (int i = 0; i < n; i++)
		free(s[i].rate);
	free(s);
}

/* factor from the file's unit to deg/h */
static int unit_factor(const struct gyroseries_opts *o, const char *name, double *f, double *tau0,
		       struct dl_err *err)
{
	double rate = o && o->rate_Hz > 0 ? o->rate_Hz : 1.0;
	double scale = o && o->scale ? o->scale : 1.0;
	int u = o ? o->units : GS_DEG_H;

	*tau0 = 1.0 / rate;
	switch (u) {
	case GS_DEG_H: *f = scale; return 0;
	case GS_DEG_S: *f = 3600.0 * scale; return 0;
	case GS_ARCSEC: *f = rate * scale; return 0;
	case GS_COUNTS:
		if (!o || !o->scale)
			return dl_fail(err, DL_EUSAGE,
				       "%s: counts need a scale "
				       "(arcsec per count)",
				       name);
		*f = rate * scale;
		return 0;
	}
	return dl_fail(err, DL_EUSAGE, "%s: unknown units %d", name, u);
}

static void name_series(struct gyro_series *s, const char *name, const char *src, double tau0)
{
	dl_strlcpy(s->name, name, sizeof s->name);
	dl_strlcpy(s->source, src, sizeof s->source);
	s->tau0 = tau0;
}

static void finish_series(struct gyro_series *s, const char *name, const char *src, double tau0)
{
	name_series(s, name, src, tau0);
	s->n_missing = 0;
	for (size_t i = 0; i < s->n; i++)
		s->n_missing += isnan(s->rate[i]);
}

/* ---------------------------------------------------------------- text */

static bool is_time_name(const char *s)
{
	static const char *const t[] = { "t",      "time",    "t_s",       "time_s",
					 "second", "seconds", "timestamp", "sec" };

	for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
		if (!strcasecmp(s, t[i]))
			return true;
	return false;
}

/* Which columns become series: the named/numbered one, or all but time. */
static int select_columns(const struct gyrotext *tp, const char *name, const char *column, int *sel,
			  struct dl_err *err)
{
	int k = 0;

	if (column) {
		char *end;
		long c = strtol(column, &end, 10);

		for (int i = 0; i < tp->ncols; i++)
			if (tp->header && !strcmp(tp->names[i], column)) {
				sel[0] = i;
				return 1;
			}
		if (*column && !*end && c >= 1 && c <= tp->ncols) {
			sel[0] = (int)c - 1;
			return 1;
		}
		return dl_fail(err, DL_EINVAL, "%s: no column '%s' (the file has %d)", name, column,
			       tp->ncols);
	}
	for (int i = 0; i < tp->ncols; i++)
		if (!(tp->header && tp->ncols > 1 && is_time_name(tp->names[i])))
			sel[k++] = i;
	return k;
}

static int text_to_series(struct gyrotext *tp, const char *name, const struct gyroseries_opts *o,
			  struct gyro_series **out, int *n_out, struct dl_err *err)
{
	int sel[GS_MAX_COLS], k, rc;
	double f, tau0;
	struct gyro_series *s;

	if ((rc = unit_factor(o, name, &f, &tau0, err)))
		return rc;
	if (tp->n == 0)
		return dl_fail(err, DL_EINVAL, "%s: no data lines", name);
	if ((k = select_columns(tp, name, o ? o->column : NULL, sel, err)) < 0)
		return k;
	if (k == 0)
		return dl_fail(err, DL_EINVAL, "%s: only a time column", name);
	s = dl_calloc(k, sizeof *s);
	for (int j = 0; j < k; j++) {
		s[j].n = tp->n;
		s[j].rate = tp->col[sel[j]];
		tp->col[sel[j]] = NULL;
		for (size_t i = 0; i < tp->n; i++)
			s[j].rate[i] *= f;
		finish_series(&s[j], tp->names[sel[j]], name, tau0);
	}
	*out = s;
	*n_out = k;
	return 0;
}

int gyroseries_parse_text(const char *text, size_t len, const char *name,
			  const struct gyroseries_opts *opts, struct gyro_series **out, int *n_out,
			  struct dl_err *err)
{
	struct gyrotext *tp = dl_malloc(sizeof(*tp));
	int rc = gyrotext_parse(text, len, name, tp, err);

	if (!rc)
		rc = text_to_series(tp, name, opts, out, n_out, err);
	gyrotext_release(tp);
	free(tp);
	return rc;
}

/* ----------------------------------------------------------------- npy */

/* A .npy being read into series: the columns, and their factor to deg/h. */
struct npy_series {
	const struct npy_header *h;
	struct gyro_series *s;
	double f;
	const char *name;
};

/* Rows [r0, r0 + nr) of every series, just filled (still in cache): to
 * deg/h, missing values counted; an error at an infinity. */
static int npy_scale(void *user, size_t r0, size_t nr, struct dl_err *err)
{
	const struct npy_series *ns = user;
	const struct npy_header *h = ns->h;
	struct gyro_series *s = ns->s;
	double f = ns->f;

	for (size_t c = 0; c < h->cols; c++) {
		double *x = s[c].rate + r0;
		size_t nan = 0;
		int inf = 0;

		for (size_t i = 0; i < nr; i++) { /* branch-free */
			inf |= fabs(x[i]) == INFINITY;
			nan += x[i] != x[i];
			x[i] *= f;
		}
		s[c].n_missing += nan;
		for (size_t i = 0; inf && i < nr; i++)
			if (isinf(x[i]))
				return dl_fail(err, DL_EINVAL, "%s: row %zu column %zu is infinite",
					       ns->name, r0 + i, c + 1);
	}
	return 0;
}

static int npy_load(const struct npy_src *src, const struct gyroseries_opts *opts,
		    struct gyro_series **out, int *n_out, struct dl_err *err)
{
	unsigned char head[8192];
	size_t hn = src->len < sizeof head ? src->len : sizeof head;
	struct npy_header h;
	struct npy_series ns;
	struct gyro_series *s;
	double *col[GS_MAX_COLS], f, tau0;
	int rc;

	if ((rc = npy_read(src, 0, head, hn, err)) ||
	    (rc = npy_header_parse(head, hn, src->len, src->name, GS_MAX_COLS, &h, err)) ||
	    (rc = unit_factor(opts, src->name, &f, &tau0, err)))
		return rc;
	if (opts && opts->column)
		return dl_fail(err, DL_EUSAGE, "%s: --column applies to text files", src->name);
	s = dl_calloc(h.cols, sizeof *s);
	for (size_t c = 0; c < h.cols; c++) {
		s[c].n = h.rows;
		col[c] = s[c].rate = dl_malloc_huge(h.rows * sizeof(double));
	}
	ns = (struct npy_series){ &h, s, f, src->name };
	rc = npy_read_columns(src, &h, col, npy_scale, &ns, err);
	for (size_t c = 0; c < h.cols; c++) {
		char nm[32];
		snprintf(nm, sizeof nm, "col%zu", c + 1);
		name_series(&s[c], nm, src->name, tau0);
	}
	if (rc) {
		gyroseries_destroy(s, (int)h.cols);
		return rc;
	}
	*out = s;
	*n_out = (int)h.cols;
	return 0;
}

int gyroseries_parse_npy(const unsigned char *buf, size_t len, const char *name,
			 const struct gyroseries_opts *opts, struct gyro_series **out, int *n_out,
			 struct dl_err *err)
{
	struct npy_src src = { buf, -1, len, name };

	return npy_load(&src, opts, out, n_out, err);
}

/* ------------------------------------------------------------ run file */

static int load_runfile(const char *path, struct gyro_series **out, int *n_out, struct dl_err *err)
{
	struct rf_reader *r = rf_open(path, 0, err);
	const struct rf_meta *m;
	const struct chantab *t;
	struct gyro_series *s;
	int rc = 0, ng;

	if (!r)
		return err && err->code ? err->code : DL_EIO;
	m = rf_meta(r);
	ng = m->n_gyros;
	t = rf_chantab(r);
	if (m->n_gyros < 1 || m->n_rlg_seconds < 1 || !(m->rlg_rate_Hz > 0)) {
		rf_close_reader(r);
		return dl_fail(err, DL_EINVAL, "%s: the run has no gyro data", path);
	}
	s = dl_calloc(m->n_gyros, sizeof *s);
	for (int g = 0; g < m->n_gyros && !rc; g++) {
		s[g].n = (size_t)m->n_rlg_seconds;
		s[g].rate = dl_malloc(s[g].n * sizeof(double));
		rc = rf_read_rlg_rate(r, g, s[g].rate, err);
		finish_series(&s[g], t && t->gyro[g].name[0] ? t->gyro[g].name : "g?", path,
			      1.0 / m->rlg_rate_Hz);
		if (t) {
			s[g].dither_Hz = t->gyro[g].dither_Hz;
			s[g].axis = t->gyro[g].axis;
		}
	}
	rf_close_reader(r); /* m and t die with the reader */
	if (rc) {
		gyroseries_destroy(s, ng);
		return rc;
	}
	*out = s;
	*n_out = ng;
	return 0;
}

/* ---------------------------------------------------------------- files */

static int read_whole(const char *path, unsigned char **buf, size_t *len, struct dl_err *err)
{
	FILE *f = fopen(path, "rb");
	struct stat st;
	size_t cap, n = 0, got;
	unsigned char *b;

	if (!f)
		return dl_fail(err, DL_EINVAL, "%s: %s", path, strerror(errno));
	/* one read of the known size for regular files; grow for pipes */
	cap = fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) ? (size_t)st.st_size + 1 : 1 << 16;
	b = dl_malloc(cap);
	while ((got = fread(b + n, 1, cap - n, f)) > 0) {
		n += got;
		if (n == cap)
			b = dl_realloc(b, cap *= 2);
	}
	if (ferror(f)) {
		fclose(f);
		free(b);
		return dl_fail(err, DL_EIO, "%s: read error", path);
	}
	fclose(f);
	*buf = b;
	*len = n;
	return 0;
}

/* HDF5's signature at offset 0 or after a user block (512, 1024, ...). */
static bool hdf5_signature(const unsigned char *buf, size_t len)
{
	for (size_t off = 0; off + 8 <= len; off = off ? 2 * off : 512)
		if (!memcmp(buf + off, "\x89HDF\r\n\x1a\n", 8))
			return true;
	return false;
}

bool gyroseries_is_hdf5(const char *path)
{
	unsigned char buf[4096 + 8];
	FILE *f = fopen(path, "rb");
	size_t n;

	if (!f)
		return false;
	n = fread(buf, 1, sizeof buf, f);
	fclose(f);
	return hdf5_signature(buf, n);
}

/* A name that says HDF5 (.h5, .hdf5, .hdf, .he5): such a file is never
 * parsed as text, so a damaged run file is not read as numbers. */
static bool hdf5_name(const char *path)
{
	static const char *const ext[] = { ".h5", ".hdf5", ".hdf", ".he5" };
	size_t n = strlen(path);

	for (size_t i = 0; i < sizeof ext / sizeof ext[0]; i++) {
		size_t k = strlen(ext[i]);

		if (n > k && !strcasecmp(path + n - k, ext[i]))
			return true;
	}
	return false;
}

/* The first bytes of path and, for a regular file, its size (else 0). */
static int peek_file(const char *path, unsigned char *head, size_t *n, size_t *size, bool *regular,
		     struct dl_err *err)
{
	int fd = open(path, O_RDONLY);
	struct stat st;
	ssize_t got;

	if (fd < 0)
		return dl_fail(err, DL_EINVAL, "%s: %s", path, strerror(errno));
	*regular = fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
	*size = *regular ? (size_t)st.st_size : 0;
	got = *regular ? pread(fd, head, *n, 0) : 0;
	close(fd);
	if (got < 0)
		return dl_fail(err, DL_EIO, "%s: read error: %s", path, strerror(errno));
	*n = (size_t)got;
	return 0;
}

/* HDF5's signature in a regular file, read at each candidate offset. */
static bool hdf5_signature_at(const char *path, size_t size)
{
	unsigned char sig[8];
	int fd = open(path, O_RDONLY);
	bool found = false;

	for (size_t off = 0; fd >= 0 && !found && off + 8 <= size; off = off ? 2 * off : 512)
		found = pread(fd, sig, 8, (off_t)off) == 8 && hdf5_signature(sig, 8);
	if (fd >= 0)
		close(fd);
	return found;
}

/* A regular .npy file: read from its descriptor, never whole into memory. */
static int load_npy_file(const char *path, size_t size, const struct gyroseries_opts *opts,
			 struct gyro_series **out, int *n_out, struct dl_err *err)
{
	struct npy_src src = { NULL, open(path, O_RDONLY), size, path };
	int rc;

	if (src.fd < 0)
		return dl_fail(err, DL_EINVAL, "%s: %s", path, strerror(errno));
	posix_fadvise(src.fd, 0, 0, POSIX_FADV_SEQUENTIAL);
	rc = npy_load(&src, opts, out, n_out, err);
	close(src.fd);
	return rc;
}

static int not_hdf5(const char *path, struct dl_err *err)
{
	return dl_fail(err, DL_EINVAL,
		       "%s: not an HDF5 file (no HDF5 signature at offset 0, "
		       "512, 1024, ...): damaged, or not a run file",
		       path);
}

int gyroseries_load(const char *path, const struct gyroseries_opts *opts, struct gyro_series **out,
		    int *n_out, struct dl_err *err)
{
	unsigned char head[16], *buf = NULL;
	size_t hn = sizeof head, size = 0, len = 0;
	bool regular;
	int rc = peek_file(path, head, &hn, &size, &regular, err);

	if (rc)
		return rc;
	/* Run files and .npy arrays are read where they lie; only text (and
	 * what comes through a pipe) is read whole. */
	if (regular && hdf5_signature_at(path, size))
		return load_runfile(path, out, n_out, err);
	if (regular && hdf5_name(path))
		return not_hdf5(path, err);
	if (regular && hn >= 6 && !memcmp(head, "\x93NUMPY", 6))
		return load_npy_file(path, size, opts, out, n_out, err);
	if ((rc = read_whole(path, &buf, &len, err)))
		return rc;
	if (hdf5_signature(buf, len)) {
		free(buf);
		return load_runfile(path, out, n_out, err);
	}
	if (hdf5_name(path)) {
		free(buf);
		return not_hdf5(path, err);
	}
	if (len >= 6 && !memcmp(buf, "\x93NUMPY", 6))
		rc = gyroseries_parse_npy(buf, len, path, opts, out, n_out, err);
	else
		rc = gyroseries_parse_text((const char *)buf, len, path, opts, out, n_out, err);
	free(buf);
	return rc;
}

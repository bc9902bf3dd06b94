/*
 * gyroseries.c - loading gyro rate series: run files through the run-file
 * reader, text/CSV and .npy parsed here.  See gyroseries.h.
 */
#include "gyroseries.h"
#include "../formats/runfile.h"
#include "../formats/chantab.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#define GS_MAX_COLS 64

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
static int unit_factor(const struct gyroseries_opts *o, const char *name,
		       double *f, double *tau0, struct dl_err *err)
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
			return dl_fail(err, DL_EUSAGE, "%s: counts need a scale "
				       "(arcsec per count)", name);
		*f = rate * scale;
		return 0;
	}
	return dl_fail(err, DL_EUSAGE, "%s: unknown units %d", name, u);
}

static void name_series(struct gyro_series *s, const char *name, const char *src,
			double tau0)
{
	dl_strlcpy(s->name, name, sizeof s->name);
	dl_strlcpy(s->source, src, sizeof s->source);
	s->tau0 = tau0;
}

static void finish_series(struct gyro_series *s, const char *name, const char *src,
			  double tau0)
{
	name_series(s, name, src, tau0);
	s->n_missing = 0;
	for (size_t i = 0; i < s->n; i++)
		s->n_missing += isnan(s->rate[i]);
}

/* ---------------------------------------------------------------- text */

struct text_parse {
	const char *name;
	char delim;            /* ',', ';', '\t' or ' ' (any blank run) */
	int ncols;
	char names[GS_MAX_COLS][64];
	bool header;
	double *col[GS_MAX_COLS];
	size_t n, cap;
};

/* Splits one line (NUL-terminated, modified) into fields. */
static int split_fields(char *line, char delim, char **f, int max)
{
	int n = 0;
	char *p = line;

	if (delim == ' ') {
		while (*p) {
			while (*p == ' ' || *p == '\t')
				p++;
			if (!*p)
				break;
			if (n == max)
				return max + 1;
			f[n++] = p;
			while (*p && *p != ' ' && *p != '\t')
				p++;
			if (*p)
				*p++ = 0;
		}
		return n;
	}
	for (;;) {
		char *e = strchr(p, delim);
		if (n == max)
			return max + 1;
		f[n++] = p;
		if (!e)
			break;
		*e = 0;
		p = e + 1;
	}
	return n;
}

static char *trim(char *s)
{
	char *e;

	while (isspace((unsigned char)*s))
		s++;
	e = s + strlen(s);
	while (e > s && isspace((unsigned char)e[-1]))
		*--e = 0;
	if (*s == '"' && e - s >= 2 && e[-1] == '"') {
		e[-1] = 0;
		s++;
	}
	return s;
}

/* True for a line holding only blanks, or a '#' comment. */
static bool blank_or_comment(const char *s)
{
	while (isspace((unsigned char)*s))
		s++;
	return !*s || *s == '#';
}

static bool is_missing_token(const char *s)
{
	return !*s || !strcasecmp(s, "nan") || !strcasecmp(s, "na") || !strcmp(s, "-");
}

/* A number, or NAN for a missing token.  Returns false if it is neither. */
static bool parse_value(const char *s, double *v)
{
	char *end;

	if (is_missing_token(s)) {
		*v = NAN;
		return true;
	}
	errno = 0;
	*v = strtod(s, &end);
	if (end == s || *end || errno == ERANGE || isinf(*v))
		return false;
	return true;
}

static char pick_delim(const char *line)
{
	if (strchr(line, ','))
		return ',';
	if (strchr(line, ';'))
		return ';';
	/* tabs alone: TSV (empty fields are missing values); tabs mixed
	 * with spaces: any run of blanks separates */
	if (strchr(line, '\t') && !strchr(line, ' '))
		return '\t';
	return ' ';
}

static int first_line(struct text_parse *tp, char *line, int lineno,
		      struct dl_err *err)
{
	char *f[GS_MAX_COLS + 1];
	int n;
	double v;

	tp->delim = pick_delim(line);
	n = split_fields(line, tp->delim, f, GS_MAX_COLS);
	if (n > GS_MAX_COLS)
		return dl_fail(err, DL_EINVAL, "%s:%d: more than %d columns",
			       tp->name, lineno, GS_MAX_COLS);
	tp->ncols = n;
	for (int i = 0; i < n; i++) {
		char *s = f[i] = trim(f[i]);
		if (!parse_value(s, &v) || (*s && isalpha((unsigned char)*s) &&
					     strcasecmp(s, "nan") && strcasecmp(s, "na")))
			tp->header = true;
	}
	for (int i = 0; i < n; i++) {
		char *s = f[i];
		if (tp->header)
			dl_strlcpy(tp->names[i], *s ? s : "?", sizeof tp->names[i]);
		else
			snprintf(tp->names[i], sizeof tp->names[i], "col%d", i + 1);
		tp->col[i] = NULL;
	}
	return 0;
}

static int data_line(struct text_parse *tp, char *line, int lineno,
		     struct dl_err *err)
{
	char *f[GS_MAX_COLS + 1];
	int n = split_fields(line, tp->delim, f, GS_MAX_COLS);

	if (n != tp->ncols)
		return dl_fail(err, DL_EINVAL, "%s:%d: %d fields, the file has %d "
			       "columns", tp->name, lineno, n > GS_MAX_COLS ? n - 1 : n,
			       tp->ncols);
	if (tp->n == tp->cap) {
		tp->cap = tp->cap ? 2 * tp->cap : 4096;
		for (int i = 0; i < tp->ncols; i++)
			tp->col[i] = dl_realloc(tp->col[i], tp->cap * sizeof(double));
	}
	for (int i = 0; i < n; i++) {
		char *s = trim(f[i]);
		double v;

		if (tp->ncols == 1 && !*s)
			return dl_fail(err, DL_EINVAL, "%s:%d: empty value", tp->name, lineno);
		if (!parse_value(s, &v))
			return dl_fail(err, DL_EINVAL, "%s:%d: column %d: '%.40s' is not "
				       "a number", tp->name, lineno, i + 1, s);
		tp->col[i][tp->n] = v;
	}
	tp->n++;
	return 0;
}

static bool is_time_name(const char *s)
{
	static const char *const t[] = { "t", "time", "t_s", "time_s", "second",
					 "seconds", "timestamp", "sec" };

	for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
		if (!strcasecmp(s, t[i]))
			return true;
	return false;
}

/* Which columns become series: the named/numbered one, or all but time. */
static int select_columns(const struct text_parse *tp, const char *column,
			  int *sel, struct dl_err *err)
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
		return dl_fail(err, DL_EINVAL, "%s: no column '%s' (the file has %d)",
			       tp->name, column, tp->ncols);
	}
	for (int i = 0; i < tp->ncols; i++)
		if (!(tp->header && tp->ncols > 1 && is_time_name(tp->names[i])))
			sel[k++] = i;
	return k;
}

static int text_to_series(struct text_parse *tp, const struct gyroseries_opts *o,
			  struct gyro_series **out, int *n_out, struct dl_err *err)
{
	int sel[GS_MAX_COLS], k, rc;
	double f, tau0;
	struct gyro_series *s;

	if ((rc = unit_factor(o, tp->name, &f, &tau0, err)))
		return rc;
	if (tp->n == 0)
		return dl_fail(err, DL_EINVAL, "%s: no data lines", tp->name);
	if ((k = select_columns(tp, o ? o->column : NULL, sel, err)) < 0)
		return k;
	if (k == 0)
		return dl_fail(err, DL_EINVAL, "%s: only a time column", tp->name);
	s = dl_calloc(k, sizeof *s);
	for (int j = 0; j < k; j++) {
		s[j].n = tp->n;
		s[j].rate = tp->col[sel[j]];
		tp->col[sel[j]] = NULL;
		for (size_t i = 0; i < tp->n; i++)
			s[j].rate[i] *= f;
		finish_series(&s[j], tp->names[sel[j]], tp->name, tau0);
	}
	*out = s;
	*n_out = k;
	return 0;
}

int gyroseries_parse_text(const char *text, size_t len, const char *name,
			  const struct gyroseries_opts *opts,
			  struct gyro_series **out, int *n_out,
			  struct dl_err *err)
{
	struct text_parse tp = { .name = name };
	char *buf = dl_malloc(len + 1), *p = buf, *end = buf + len;
	int lineno = 0, rc = 0;
	bool first = true;

	memcpy(buf, text, len);
	buf[len] = 0;
	while (p < end && !rc) {
		char *nl = memchr(p, '\n', end - p), *line = p;

		if (nl)
			*nl = 0;
		p = nl ? nl + 1 : end;
		lineno++;
		if (strlen(line) != (size_t)((nl ? nl : end) - line)) {
			rc = dl_fail(err, DL_EINVAL, "%s:%d: NUL byte in a text file",
				     name, lineno);
			break;
		}
		line[strcspn(line, "\r")] = 0;
		/* blank and comment lines are looked at, not trimmed: trimming
		 * in place would eat a TSV's empty last field and the closing
		 * quote of the last quoted CSV field */
		if (blank_or_comment(line))
			continue;
		if (first) {
			/* first_line splits the line in place: keep a copy in
			 * case it turns out to be data, not a header */
			char *copy = dl_strdup(line);

			first = false;
			rc = first_line(&tp, line, lineno, err);
			if (!rc && !tp.header)
				rc = data_line(&tp, copy, lineno, err);
			free(copy);
			continue;
		}
		rc = data_line(&tp, line, lineno, err);
	}
	if (!rc && first)
		rc = dl_fail(err, DL_EINVAL, "%s: no data lines", name);
	if (!rc)
		rc = text_to_series(&tp, opts, out, n_out, err);
	for (int i = 0; i < tp.ncols; i++)
		free(tp.col[i]);
	free(buf);
	return rc;
}

/* ----------------------------------------------------------------- npy */

struct npy_header {
	char type;        /* 'f' or 'i' */
	int size;         /* bytes per value */
	size_t rows, cols;
	size_t data_off;
};

/*
 * The dimensions of a .npy 'shape' tuple at s ("(100,)", "(100, 3)",
 * "(2, 3, 4)", "()"): up to max of them into dims.  Returns how many the
 * tuple has (so a caller sees a 3-D array as 3, not as its first two), or
 * -1 if it is not a tuple of integers.
 */
static int npy_shape(const char *s, unsigned long long *dims, int max)
{
	int n = 0;

	while (*s == ' ')
		s++;
	if (*s++ != '(')
		return -1;
	for (;;) {
		char *end;
		unsigned long long v;

		while (*s == ' ')
			s++;
		if (*s == ')')
			return n;
		if (!isdigit((unsigned char)*s))
			return -1;
		v = strtoull(s, &end, 10);
		if (n < max)
			dims[n] = v;
		n++;
		s = end;
		while (*s == ' ')
			s++;
		if (*s == ',')
			s++;
		else if (*s != ')')
			return -1;
	}
}

/* The shape tuple as written in the header, for messages. */
static const char *npy_shape_text(const char *sh, char *buf, size_t n)
{
	size_t k = 0;

	if (!sh)
		return "(missing)";
	for (sh += 8; *sh == ' '; sh++)
		;
	while (k + 1 < n && *sh && *sh != ')')
		buf[k++] = *sh++;
	if (k + 1 < n && *sh == ')')
		buf[k++] = ')';
	buf[k] = 0;
	return buf;
}

/* b holds the first len bytes of a .npy of total bytes. */
static int npy_header_parse(const unsigned char *b, size_t len, size_t total,
			    const char *name, struct npy_header *h, struct dl_err *err)
{
	size_t hl, off;
	char dict[4096], *d, *sh, shape[64];
	unsigned long long r = 0, c = 1, dims[3];
	int n;

	if (len < 10 || memcmp(b, "\x93NUMPY", 6))
		return dl_fail(err, DL_EINVAL, "%s: not a .npy file", name);
	if (b[6] == 1) {
		hl = b[8] | (size_t)b[9] << 8;
		off = 10;
	} else if (b[6] == 2 || b[6] == 3) {
		if (len < 12)
			return dl_fail(err, DL_EINVAL, "%s: truncated .npy header", name);
		hl = b[8] | (size_t)b[9] << 8 | (size_t)b[10] << 16 | (size_t)b[11] << 24;
		off = 12;
	} else {
		return dl_fail(err, DL_EINVAL, "%s: .npy version %d is not supported",
			       name, b[6]);
	}
	if (hl >= sizeof dict || off + hl > len)
		return dl_fail(err, DL_EINVAL, "%s: .npy header is truncated or too long", name);
	memcpy(dict, b + off, hl);
	dict[hl] = 0;
	h->data_off = off + hl;
	d = strstr(dict, "'descr':");
	if (!d || sscanf(d + 8, " '%*[<|]%c%d'", &h->type, &h->size) != 2 ||
	    !((h->type == 'f' && (h->size == 4 || h->size == 8)) ||
	      (h->type == 'i' && (h->size == 2 || h->size == 4 || h->size == 8))))
		return dl_fail(err, DL_EINVAL, "%s: .npy dtype must be little-endian "
			       "float32/64 or int16/32/64", name);
	if (!strstr(dict, "'fortran_order': False"))
		return dl_fail(err, DL_EINVAL, "%s: Fortran-order .npy is not supported", name);
	sh = strstr(dict, "'shape':");
	n = sh ? npy_shape(sh + 8, dims, 3) : -1;
	if (n < 1 || n > 2 || dims[0] == 0 || (n == 2 && (dims[1] == 0 || dims[1] > GS_MAX_COLS)))
		return dl_fail(err, DL_EINVAL, "%s: .npy shape %s must be (N,) or (N, k) "
			       "with k <= %d", name, npy_shape_text(sh, shape, sizeof shape),
			       GS_MAX_COLS);
	r = dims[0];
	c = n == 2 ? dims[1] : 1;
	h->rows = r;
	h->cols = c;
	if (r > (total - h->data_off) / c / h->size)
		return dl_fail(err, DL_EINVAL, "%s: .npy data is shorter than its "
			       "shape (%llu x %llu)", name, r, c);
	return 0;
}

static double npy_value(const unsigned char *p, const struct npy_header *h)
{
	if (h->type == 'f') {
		if (h->size == 8) {
			double v;
			memcpy(&v, p, 8);
			return v;
		}
		float v;
		memcpy(&v, p, 4);
		return v;
	}
	if (h->size == 2) {
		int16_t v;
		memcpy(&v, p, 2);
		return v;
	}
	if (h->size == 4) {
		int32_t v;
		memcpy(&v, p, 4);
		return v;
	}
	int64_t v;
	memcpy(&v, p, 8);
	return (double)v;
}

/*
 * Where the bytes of a .npy come from: a buffer in memory, or a file read
 * with pread straight into the series (no copy of the whole file in
 * memory, no page faults on a mapping: 80 MB of float64 load at the speed
 * of the page cache).
 */
struct npy_src {
	const unsigned char *buf;   /* or NULL: read from fd */
	int fd;
	size_t len;
	const char *name;
};

static int npy_read(const struct npy_src *src, size_t off, void *dst, size_t n,
		    struct dl_err *err)
{
	if (src->buf) {
		memcpy(dst, src->buf + off, n);
		return 0;
	}
	while (n) {
		ssize_t got = pread(src->fd, dst, n, (off_t)off);
		if (got <= 0)
			return dl_fail(err, DL_EIO, "%s: read error at byte %zu%s%s", src->name, off,
				       got < 0 ? ": " : " (the file shrank)",
				       got < 0 ? strerror(errno) : "");
		dst = (unsigned char *)dst + got;
		off += (size_t)got;
		n -= (size_t)got;
	}
	return 0;
}

/* Converts rows [r0, r0 + nr) of raw little-endian values into the series. */
static void npy_convert(const struct npy_header *h, const unsigned char *raw,
			size_t r0, size_t nr, struct gyro_series *s)
{
	for (size_t i = 0; i < nr; i++)
		for (size_t c = 0; c < h->cols; c++)
			s[c].rate[r0 + i] = npy_value(raw + (i * h->cols + c) * h->size, h);
}

/* Rows [r0, r0 + nr) of every series, just filled (still in cache): to
 * deg/h, missing values counted; false at an infinity (*bad: its row). */
static bool npy_scale(const struct npy_header *h, struct gyro_series *s, size_t r0,
		      size_t nr, double f, size_t *bad)
{
	for (size_t c = 0; c < h->cols; c++) {
		double *x = s[c].rate + r0;
		size_t nan = 0;
		int inf = 0;

		for (size_t i = 0; i < nr; i++) {    /* branch-free */
			inf |= fabs(x[i]) == INFINITY;
			nan += x[i] != x[i];
			x[i] *= f;
		}
		s[c].n_missing += nan;
		for (size_t i = 0; inf && i < nr; i++)
			if (isinf(x[i])) {
				bad[0] = r0 + i, bad[1] = c;
				return false;
			}
	}
	return true;
}

/* Fills every series with the data in 1 MiB pieces, each converted to
 * deg/h while it is in cache: float64 of one column read in place,
 * anything else through a buffer of whole rows. */
static int npy_fill(const struct npy_src *src, const struct npy_header *h,
		    struct gyro_series *s, double f, struct dl_err *err)
{
	size_t row = h->cols * (size_t)h->size, chunk = (1u << 20) / row, bad[2];
	bool in_place = h->type == 'f' && h->size == 8 && h->cols == 1;   /* the common case */
	unsigned char *raw = in_place ? NULL : dl_malloc(chunk * row);
	int rc = 0;

	for (size_t r = 0; r < h->rows && !rc; r += chunk) {
		size_t nr = h->rows - r < chunk ? h->rows - r : chunk;
		rc = npy_read(src, h->data_off + r * row, in_place ? (void *)(s[0].rate + r) : raw,
			      nr * row, err);
		if (rc)
			break;
		if (!in_place)
			npy_convert(h, raw, r, nr, s);
		if (!npy_scale(h, s, r, nr, f, bad))
			rc = dl_fail(err, DL_EINVAL, "%s: row %zu column %zu is infinite", src->name,
				     bad[0], bad[1] + 1);
	}
	free(raw);
	return rc;
}

static int npy_load(const struct npy_src *src, const struct gyroseries_opts *opts,
		    struct gyro_series **out, int *n_out, struct dl_err *err)
{
	unsigned char head[8192];
	size_t hn = src->len < sizeof head ? src->len : sizeof head;
	struct npy_header h;
	struct gyro_series *s;
	double f, tau0;
	int rc;

	if ((rc = npy_read(src, 0, head, hn, err)) ||
	    (rc = npy_header_parse(head, hn, src->len, src->name, &h, err)) ||
	    (rc = unit_factor(opts, src->name, &f, &tau0, err)))
		return rc;
	if (opts && opts->column)
		return dl_fail(err, DL_EUSAGE, "%s: --column applies to text files", src->name);
	s = dl_calloc(h.cols, sizeof *s);
	for (size_t c = 0; c < h.cols; c++) {
		s[c].n = h.rows;
		s[c].rate = dl_malloc_huge(h.rows * sizeof(double));
	}
	rc = npy_fill(src, &h, s, f, err);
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
			 const struct gyroseries_opts *opts,
			 struct gyro_series **out, int *n_out, struct dl_err *err)
{
	struct npy_src src = { buf, -1, len, name };

	return npy_load(&src, opts, out, n_out, err);
}

/* ------------------------------------------------------------ run file */

static int load_runfile(const char *path, struct gyro_series **out, int *n_out,
			struct dl_err *err)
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
		finish_series(&s[g], t && t->gyro[g].name[0] ? t->gyro[g].name : "g?",
			      path, 1.0 / m->rlg_rate_Hz);
		if (t) {
			s[g].dither_Hz = t->gyro[g].dither_Hz;
			s[g].axis = t->gyro[g].axis;
		}
	}
	rf_close_reader(r);   /* m and t die with the reader */
	if (rc) {
		gyroseries_destroy(s, ng);
		return rc;
	}
	*out = s;
	*n_out = ng;
	return 0;
}

/* ---------------------------------------------------------------- files */

static int read_whole(const char *path, unsigned char **buf, size_t *len,
		     struct dl_err *err)
{
	FILE *f = fopen(path, "rb");
	struct stat st;
	size_t cap, n = 0, got;
	unsigned char *b;

	if (!f)
		return dl_fail(err, DL_EINVAL, "%s: %s", path, strerror(errno));
	/* one read of the known size for regular files; grow for pipes */
	cap = fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) ? (size_t)st.st_size + 1
								  : 1 << 16;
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
static int peek_file(const char *path, unsigned char *head, size_t *n, size_t *size,
		     bool *regular, struct dl_err *err)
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
	return dl_fail(err, DL_EINVAL, "%s: not an HDF5 file (no HDF5 signature at offset 0, "
		       "512, 1024, ...): damaged, or not a run file", path);
}

int gyroseries_load(const char *path, const struct gyroseries_opts *opts,
		    struct gyro_series **out, int *n_out, struct dl_err *err)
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
		rc = gyroseries_parse_text((const char *)buf, len, path, opts, out,
					   n_out, err);
	free(buf);
	return rc;
}

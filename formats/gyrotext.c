/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyrotext.c - parser of gyro series in text (formats/gyrotext.h).  The
 * delimiter is chosen from the first line that is not blank or a
 * comment; the same line is a header when any field is not a number.
 * Columns grow by doubling, so a long file costs amortised O(1) a value.
 */
#include "gyrotext.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* The parse under way: the columns, and how the file splits them. */
struct text_parse {
	const char *name;
	char delim; /* ',', ';', '\t' or ' ' (any blank run) */
	struct gyrotext *t;
	size_t cap;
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

static int first_line(struct text_parse *tp, char *line, int lineno, struct dl_err *err)
{
	struct gyrotext *t = tp->t;
	char *f[GYROTEXT_MAX_COLS + 1];
	int n;
	double v;

	tp->delim = pick_delim(line);
	n = split_fields(line, tp->delim, f, GYROTEXT_MAX_COLS);
	if (n > GYROTEXT_MAX_COLS)
		return dl_fail(err, DL_EINVAL, "%s:%d: more than %d columns", tp->name, lineno,
			       GYROTEXT_MAX_COLS);
	t->ncols = n;
	for (int i = 0; i < n; i++) {
		char *s = f[i] = trim(f[i]);
		if (!parse_value(s, &v) || (*s && isalpha((unsigned char)*s) &&
					    strcasecmp(s, "nan") && strcasecmp(s, "na")))
			t->header = true;
	}
	for (int i = 0; i < n; i++) {
		char *s = f[i];
		if (t->header)
			dl_strlcpy(t->names[i], *s ? s : "?", sizeof t->names[i]);
		else
			snprintf(t->names[i], sizeof t->names[i], "col%d", i + 1);
		t->col[i] = NULL;
	}
	return 0;
}

static int data_line(struct text_parse *tp, char *line, int lineno, struct dl_err *err)
{
	struct gyrotext *t = tp->t;
	char *f[GYROTEXT_MAX_COLS + 1];
	int n = split_fields(line, tp->delim, f, GYROTEXT_MAX_COLS);

	if (n != t->ncols)
		return dl_fail(err, DL_EINVAL,
			       "%s:%d: %d fields, the file has %d "
			       "columns",
			       tp->name, lineno, n > GYROTEXT_MAX_COLS ? n - 1 : n, t->ncols);
	if (t->n == tp->cap) {
		tp->cap = tp->cap ? 2 * tp->cap : 4096;
		for (int i = 0; i < t->ncols; i++)
			t->col[i] = dl_realloc(t->col[i], tp->cap * sizeof(double));
	}
	for (int i = 0; i < n; i++) {
		char *s = trim(f[i]);
		double v;

		if (t->ncols == 1 && !*s)
			return dl_fail(err, DL_EINVAL, "%s:%d: empty value", tp->name, lineno);
		if (!parse_value(s, &v))
			return dl_fail(err, DL_EINVAL,
				       "%s:%d: column %d: '%.40s' is not "
				       "a number",
				       tp->name, lineno, i + 1, s);
		t->col[i][t->n] = v;
	}
	t->n++;
	return 0;
}

int gyrotext_parse(const char *text, size_t len, const char *name, struct gyrotext *t,
		   struct dl_err *err)
{
	struct text_parse tp = { .name = name, .t = t };
	char *buf = dl_malloc(len + 1), *p = buf, *end = buf + len;
	int lineno = 0, rc = 0;
	bool first = true;

	memset(t, 0, sizeof(*t));
	memcpy(buf, text, len);
	buf[len] = 0;
	while (p < end && !rc) {
		char *nl = memchr(p, '\n', end - p), *line = p;

		if (nl)
			*nl = 0;
		p = nl ? nl + 1 : end;
		lineno++;
		if (strlen(line) != (size_t)((nl ? nl : end) - line)) {
			rc = dl_fail(err, DL_EINVAL, "%s:%d: NUL byte in a text file", name,
				     lineno);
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
			if (!rc && !t->header)
				rc = data_line(&tp, copy, lineno, err);
			free(copy);
			continue;
		}
		rc = data_line(&tp, line, lineno, err);
	}
	if (!rc && first)
		rc = dl_fail(err, DL_EINVAL, "%s: no data lines", name);
	free(buf);
	return rc;
}

void gyrotext_release(struct gyrotext *t)
{
	for (int i = 0; i < t->ncols; i++) {
		free(t->col[i]);
		t->col[i] = NULL;
	}
}

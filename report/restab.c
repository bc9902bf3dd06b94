/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * restab.c - result tables in Markdown, CSV and JSON.  See restab.h.
 */
#include "restab.h"
#include "../common/json.h"
#include "../common/dl.h"
#include "../formats/provenance.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

struct restab {
	char *title;
	int ncol;
	char **cols;
	char **fmt;      /* per column: display format of numbers, or NULL */
	char **nan_text; /* per column: what a NaN shows as, or NULL */
	char **raw;      /* nrow x ncol, as given (full precision) */
	char **cells;    /* nrow x ncol, as displayed */
	size_t nrow, cap;
	char **notes;
	int nnote;
};

int restab_format_parse(const char *text)
{
	if (!strcmp(text, "md"))
		return RESTAB_MD;
	if (!strcmp(text, "csv"))
		return RESTAB_CSV;
	if (!strcmp(text, "json"))
		return RESTAB_JSON;
	return -1;
}

struct restab *restab_create(const char *title, int ncol, const char *const *cols)
{
	struct restab *t = dl_calloc(1, sizeof *t);

	t->title = dl_strdup(title);
	t->ncol = ncol;
	t->cols = dl_calloc(ncol, sizeof *t->cols);
	t->fmt = dl_calloc(ncol, sizeof *t->fmt);
	t->nan_text = dl_calloc(ncol, sizeof *t->nan_text);
	for (int i = 0; i < ncol; i++)
		t->cols[i] = dl_strdup(cols[i]);
	return t;
}

void restab_col_format(struct restab *t, int c, const char *fmt, const char *nan_text)
{
	free(t->fmt[c]);
	free(t->nan_text[c]);
	t->fmt[c] = fmt ? dl_strdup(fmt) : NULL;
	t->nan_text[c] = nan_text ? dl_strdup(nan_text) : NULL;
}

/* A cell that is entirely a number (or "nan"), in *v. */
static bool cell_value(const char *s, double *v)
{
	char *end;

	if (!*s)
		return false;
	*v = strtod(s, &end);
	return !*end;
}

/* The displayed text of a raw cell of column c (allocated). */
static char *display(const struct restab *t, int c, const char *raw)
{
	double v;
	char *s;

	if (!cell_value(raw, &v) || (!t->fmt[c] && !t->nan_text[c]))
		return dl_strdup(raw);
	if (isnan(v) && t->nan_text[c])
		return dl_strdup(t->nan_text[c]);
	if (!t->fmt[c])
		return dl_strdup(raw);
	if (asprintf(&s, t->fmt[c], v) < 0) {
		fputs("ditherlab: out of memory\n", stderr);
		abort();
	}
	return s;
}

void restab_destroy(struct restab *t)
{
	if (!t)
		return;
	for (size_t i = 0; i < t->nrow * t->ncol; i++) {
		free(t->cells[i]);
		free(t->raw[i]);
	}
	for (int i = 0; i < t->ncol; i++) {
		free(t->cols[i]);
		free(t->fmt[i]);
		free(t->nan_text[i]);
	}
	free(t->fmt);
	free(t->nan_text);
	free(t->raw);
	for (int i = 0; i < t->nnote; i++)
		free(t->notes[i]);
	free(t->cells);
	free(t->cols);
	free(t->notes);
	free(t->title);
	free(t);
}

static char *vformat(const char *fmt, va_list ap)
{
	char *s;

	if (vasprintf(&s, fmt, ap) < 0) {
		fputs("ditherlab: out of memory\n", stderr);
		abort();
	}
	return s;
}

void restab_row(struct restab *t, const char *fmt, ...)
{
	va_list ap;
	char *line, *p;

	va_start(ap, fmt);
	line = vformat(fmt, ap);
	va_end(ap);
	if (t->nrow == t->cap) {
		t->cap = t->cap ? 2 * t->cap : 16;
		t->cells = dl_realloc(t->cells, t->cap * t->ncol * sizeof *t->cells);
		t->raw = dl_realloc(t->raw, t->cap * t->ncol * sizeof *t->raw);
	}
	p = line;
	for (int i = 0; i < t->ncol; i++) {
		char *e = p ? strchr(p, '\t') : NULL;
		size_t k = t->nrow * t->ncol + i;

		if (e)
			*e = 0;
		t->raw[k] = dl_strdup(p ? p : "");
		t->cells[k] = display(t, i, t->raw[k]);
		p = e ? e + 1 : NULL;
	}
	t->nrow++;
	free(line);
}

void restab_note(struct restab *t, const char *fmt, ...)
{
	va_list ap;

	t->notes = dl_realloc(t->notes, (t->nnote + 1) * sizeof *t->notes);
	va_start(ap, fmt);
	t->notes[t->nnote++] = vformat(fmt, ap);
	va_end(ap);
}

static void print_md(FILE *f, const struct restab *t)
{
	fprintf(f, "## %s\n\n|", t->title);
	for (int i = 0; i < t->ncol; i++)
		fprintf(f, " %s |", t->cols[i]);
	fputs("\n|", f);
	for (int i = 0; i < t->ncol; i++)
		fputs("---|", f);
	fputc('\n', f);
	for (size_t r = 0; r < t->nrow; r++) {
		fputc('|', f);
		for (int i = 0; i < t->ncol; i++)
			fprintf(f, " %s |", t->cells[r * t->ncol + i]);
		fputc('\n', f);
	}
	for (int i = 0; i < t->nnote; i++)
		fprintf(f, "%s%s\n", i ? "" : "\n", t->notes[i]);
	fputc('\n', f);
}

static void csv_cell(FILE *f, const char *s)
{
	if (!strpbrk(s, ",\"\n")) {
		fputs(s, f);
		return;
	}
	fputc('"', f);
	for (; *s; s++) {
		if (*s == '"')
			fputc('"', f);
		fputc(*s, f);
	}
	fputc('"', f);
}

static void print_csv(FILE *f, const struct restab *t)
{
	fprintf(f, "# %s\n", t->title);
	for (int i = 0; i < t->nnote; i++)
		fprintf(f, "# %s\n", t->notes[i]);
	for (int i = 0; i < t->ncol; i++) {
		if (i)
			fputc(',', f);
		csv_cell(f, t->cols[i]);
	}
	fputc('\n', f);
	for (size_t r = 0; r < t->nrow; r++) {
		for (int i = 0; i < t->ncol; i++) {
			if (i)
				fputc(',', f);
			csv_cell(f, t->cells[r * t->ncol + i]);
		}
		fputc('\n', f);
	}
}

/* true if s is a number in JSON's grammar: -?digits[.digits][(e|E)[+-]digits] */
static bool json_number(const char *s)
{
	const char *p = s;

	if (*p == '-')
		p++;
	if (!isdigit((unsigned char)*p))
		return false;
	while (isdigit((unsigned char)*p))
		p++;
	if (*p == '.') {
		if (!isdigit((unsigned char)*++p))
			return false;
		while (isdigit((unsigned char)*p))
			p++;
	}
	if (*p == 'e' || *p == 'E') {
		p++;
		if (*p == '+' || *p == '-')
			p++;
		if (!isdigit((unsigned char)*p))
			return false;
		while (isdigit((unsigned char)*p))
			p++;
	}
	return !*p && isfinite(strtod(s, NULL));
}

/* A cell given as NaN: null in JSON whatever it displays as. */
static bool isnan_cell(const char *raw)
{
	double v;

	return cell_value(raw, &v) && isnan(v);
}

static void json_value(FILE *f, const char *s)
{
	if (!*s || !strcasecmp(s, "nan") || !strcmp(s, "-"))
		fputs("null", f);
	else if (json_number(s))
		fputs(s, f);
	else
		dl_json_string(f, s);
}

static void print_json_table(FILE *f, const struct restab *t)
{
	fputs("{\"title\": ", f);
	dl_json_string(f, t->title);
	fputs(", \"columns\": [", f);
	for (int i = 0; i < t->ncol; i++) {
		fputs(i ? ", " : "", f);
		dl_json_string(f, t->cols[i]);
	}
	fputs("], \"rows\": [", f);
	for (size_t r = 0; r < t->nrow; r++) {
		fputs(r ? ",\n    {" : "\n    {", f);
		for (int i = 0; i < t->ncol; i++) {
			fputs(i ? ", " : "", f);
			dl_json_string(f, t->cols[i]);
			fputs(": ", f);
			json_value(f, isnan_cell(t->raw[r * t->ncol + i])
					      ? "nan"
					      : t->cells[r * t->ncol + i]);
		}
		fputc('}', f);
	}
	fputs("], \"notes\": [", f);
	for (int i = 0; i < t->nnote; i++) {
		fputs(i ? ", " : "", f);
		dl_json_string(f, t->notes[i]);
	}
	fputs("]}", f);
}

int restab_print(FILE *f, enum restab_format fmt, struct restab *const *tabs, int ntab,
		 const struct provenance *prov)
{
	if (fmt == RESTAB_JSON) {
		fputs("{\"provenance\": ", f);
		prov_write_json(f, prov);
		fputs(",\n \"tables\": [", f);
	}
	for (int i = 0; i < ntab; i++) {
		if (fmt == RESTAB_MD)
			print_md(f, tabs[i]);
		else if (fmt == RESTAB_CSV) {
			if (i)
				fputc('\n', f);
			print_csv(f, tabs[i]);
		} else {
			fputs(i ? ",\n  " : "\n  ", f);
			print_json_table(f, tabs[i]);
		}
	}
	if (fmt == RESTAB_JSON)
		fputs("]}\n", f);
	return ferror(f) ? -1 : 0;
}


void restab_shape(const struct restab *t, const char **title, int *ncol, size_t *nrow)
{
	*title = t->title;
	*ncol = t->ncol;
	*nrow = t->nrow;
}

const char *restab_col(const struct restab *t, int c)
{
	return t->cols[c];
}

const char *restab_cell(const struct restab *t, size_t r, int c)
{
	return t->cells[r * t->ncol + c];
}

const char *restab_cell_raw(const struct restab *t, size_t r, int c)
{
	return t->raw[r * t->ncol + c];
}

int restab_nnotes(const struct restab *t)
{
	return t->nnote;
}

const char *restab_note_text(const struct restab *t, int i)
{
	return t->notes[i];
}

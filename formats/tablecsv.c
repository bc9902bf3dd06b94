/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tablecsv.c - the CSV tables ditherlab writes, read back (tablecsv.h).
 */
#include "tablecsv.h"
#include "inifile.h"

#include <stdlib.h>
#include <string.h>

#define TCSV_MAX_COLS 4096

struct lexer {
	const char *p, *end;
	int line;
	const char *name;
	struct dl_err *err;
};

/* One cell starting at lx->p; *eol is set when the record ends after it.
 * Returns a new string, or NULL after filling err. */
static char *cell(struct lexer *lx, int *eol)
{
	size_t cap = 16, n = 0;
	char *s = dl_malloc(cap);

	*eol = 0;
	if (lx->p < lx->end && *lx->p == '"') {
		int start = lx->line;

		for (lx->p++;; lx->p++) {
			if (lx->p >= lx->end) {
				free(s);
				dl_fail(lx->err, DL_EINVAL, "%s:%d: quoted cell never closed",
					lx->name, start);
				return NULL;
			}
			if (*lx->p == '"') {
				if (lx->p + 1 < lx->end && lx->p[1] == '"') {
					lx->p++;
				} else {
					lx->p++;
					break;
				}
			} else if (*lx->p == '\n') {
				lx->line++;
			}
			if (n + 2 > cap)
				s = dl_realloc(s, cap *= 2);
			s[n++] = *lx->p;
		}
		if (lx->p < lx->end && *lx->p != ',' && *lx->p != '\n' && *lx->p != '\r') {
			free(s);
			dl_fail(lx->err, DL_EINVAL, "%s:%d: text after a closing quote", lx->name,
				lx->line);
			return NULL;
		}
	} else {
		while (lx->p < lx->end && *lx->p != ',' && *lx->p != '\n') {
			if (*lx->p == '"') {
				free(s);
				dl_fail(lx->err, DL_EINVAL,
					"%s:%d: a quote inside an unquoted cell", lx->name,
					lx->line);
				return NULL;
			}
			if (n + 2 > cap)
				s = dl_realloc(s, cap *= 2);
			s[n++] = *lx->p++;
		}
		if (n && s[n - 1] == '\r')
			n--;
	}
	if (lx->p < lx->end && *lx->p == '\r')
		lx->p++;
	if (lx->p >= lx->end || *lx->p == '\n') {
		*eol = 1;
		if (lx->p < lx->end)
			lx->p++;
		lx->line++;
	} else {
		lx->p++; /* the comma */
	}
	s[n] = 0;
	return s;
}

/* One record into *cells (grown); returns the cell count or -1. */
static int record(struct lexer *lx, char ***cells, int *cap)
{
	int n = 0, eol = 0;

	while (!eol) {
		char *c = cell(lx, &eol);

		if (!c)
			goto fail;
		if (n == TCSV_MAX_COLS) {
			free(c);
			dl_fail(lx->err, DL_EINVAL, "%s:%d: more than %d cells", lx->name, lx->line,
				TCSV_MAX_COLS);
			goto fail;
		}
		if (n == *cap)
			*cells = dl_realloc(*cells,
					    (size_t)(*cap = *cap ? *cap * 2 : 16) * sizeof(char *));
		(*cells)[n++] = c;
	}
	return n;
fail:
	for (int i = 0; i < n; i++)
		free((*cells)[i]);
	return -1;
}

static bool blank_line(const char *p, const char *end)
{
	while (p < end && (*p == ' ' || *p == '\t' || *p == '\r'))
		p++;
	return p >= end || *p == '\n';
}

int tcsv_parse(struct tcsv *t, const char *text, size_t len, const char *name, struct dl_err *err)
{
	struct lexer lx = { text, text + len, 1, name, err };
	struct tcsv_table *cur = NULL;
	char *title = NULL, **rec = NULL;
	int cap = 0, n;

	memset(t, 0, sizeof *t);
	while (lx.p < lx.end) {
		const char *nl = memchr(lx.p, '\n', (size_t)(lx.end - lx.p));
		const char *eolp = nl ? nl : lx.end;

		if (blank_line(lx.p, lx.end)) {
			cur = NULL; /* a blank line ends a table */
			lx.p = nl ? nl + 1 : lx.end;
			lx.line++;
			continue;
		}
		if (*lx.p == '#') {
			if (!cur && !title) {
				const char *s = lx.p + 1;
				size_t k;

				if (s < eolp && *s == ' ')
					s++;
				k = (size_t)(eolp - s);
				if (k && s[k - 1] == '\r')
					k--;
				title = dl_malloc(k + 1);
				memcpy(title, s, k);
				title[k] = 0;
			}
			lx.p = nl ? nl + 1 : lx.end;
			lx.line++;
			continue;
		}
		int line = lx.line;
		if ((n = record(&lx, &rec, &cap)) < 0)
			goto fail;
		if (!cur) {
			t->tab = dl_realloc(t->tab, (size_t)(t->ntab + 1) * sizeof *t->tab);
			cur = &t->tab[t->ntab++];
			memset(cur, 0, sizeof *cur);
			cur->title = title ? title : dl_strdup("");
			title = NULL;
			cur->ncol = n;
			cur->cols = dl_malloc((size_t)n * sizeof(char *));
			memcpy(cur->cols, rec, (size_t)n * sizeof(char *));
			cur->line = line;
			continue;
		}
		if (n != cur->ncol) {
			for (int i = 0; i < n; i++)
				free(rec[i]);
			dl_fail(err, DL_EINVAL, "%s:%d: %d cells, the header (line %d) has %d",
				name, line, n, cur->line, cur->ncol);
			goto fail;
		}
		cur->cells = dl_realloc(cur->cells, (cur->nrow + 1) * (size_t)n * sizeof(char *));
		memcpy(cur->cells + cur->nrow * (size_t)n, rec, (size_t)n * sizeof(char *));
		cur->nrow++;
	}
	free(title);
	free(rec);
	return 0;
fail:
	free(title);
	free(rec);
	return DL_EINVAL;
}

int tcsv_load(struct tcsv *t, const char *path, struct dl_err *err)
{
	char *text;
	size_t len;
	int rc;

	memset(t, 0, sizeof *t);
	if ((rc = inifile_slurp(path, &text, &len, err)))
		return rc;
	rc = tcsv_parse(t, text, len, path, err);
	free(text);
	return rc;
}

void tcsv_release(struct tcsv *t)
{
	for (int i = 0; i < t->ntab; i++) {
		struct tcsv_table *x = &t->tab[i];

		for (int c = 0; c < x->ncol; c++)
			free(x->cols[c]);
		for (size_t k = 0; k < x->nrow * (size_t)x->ncol; k++)
			free(x->cells[k]);
		free(x->cols);
		free(x->cells);
		free(x->title);
	}
	free(t->tab);
	memset(t, 0, sizeof *t);
}

const struct tcsv_table *tcsv_find(const struct tcsv *t, const char *const *cols, int *idx)
{
	for (int i = 0; i < t->ntab; i++) {
		const struct tcsv_table *x = &t->tab[i];
		int k;

		for (k = 0; cols[k]; k++) {
			idx[k] = -1;
			for (int c = 0; c < x->ncol; c++)
				if (!strcmp(x->cols[c], cols[k]))
					idx[k] = c;
			if (idx[k] < 0)
				break;
		}
		if (!cols[k])
			return x;
	}
	return NULL;
}

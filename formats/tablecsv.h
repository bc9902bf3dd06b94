/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tablecsv.h - reads back the CSV tables ditherlab writes (report/restab.c,
 * `peaks --format csv`): blocks separated by blank lines, each a few
 * "# ..." comment lines (the first of a restab block is its title), a
 * header line and rows, cells quoted as RFC 4180 when they hold a comma,
 * a quote or a newline.  The campaign reads its tasks' outputs this way,
 * so the campaign tables are made of exactly the numbers the per-pair
 * tables print.  The file is outside input (anyone may edit it): every
 * row must have the header's number of cells.
 */
#ifndef DL_TABLECSV_H
#define DL_TABLECSV_H

#include <stddef.h>
#include "../common/dl.h"

struct tcsv_table {
	char *title; /* first comment line of the block without "# ", or "" */
	int ncol;
	char **cols;
	size_t nrow;
	char **cells; /* nrow * ncol */
	int line;     /* of the header */
};

struct tcsv {
	int ntab;
	struct tcsv_table *tab;
};

/* Parses text (name for messages).  Returns 0 / DL_EINVAL with
 * "NAME:LINE: ..."; release with tcsv_release in every case. */
int tcsv_parse(struct tcsv *t, const char *text, size_t len, const char *name, struct dl_err *err);
/* Reads a file of at most 64 MiB. */
int tcsv_load(struct tcsv *t, const char *path, struct dl_err *err);
void tcsv_release(struct tcsv *t);

/* The first table whose header holds every name in cols (NULL-ended),
 * or NULL; *idx receives their column numbers. */
const struct tcsv_table *tcsv_find(const struct tcsv *t, const char *const *cols, int *idx);
/* A cell. */
static inline const char *tcsv_cell(const struct tcsv_table *t, size_t r, int c)
{
	return t->cells[r * (size_t)t->ncol + (size_t)c];
}

#endif

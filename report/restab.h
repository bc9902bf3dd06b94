/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * restab.h - a small result table (title, named columns, text cells)
 * printed as Markdown, CSV or JSON, so that every gyro table (Allan
 * points, noise coefficients, accuracy, Table 10) has the three formats
 * with one code path.  Cells are text; numeric-looking cells are written
 * as JSON numbers, "nan"/"" as null.
 */
#ifndef DL_RESTAB_H
#define DL_RESTAB_H

#include <stdio.h>

enum restab_format { RESTAB_MD, RESTAB_CSV, RESTAB_JSON };

/* "md", "csv", "json"; -1 if unknown. */
int restab_format_parse(const char *text);

struct restab;
struct provenance; /* formats/provenance.h */

/* A table with ncol columns named by cols[] (copied). */
struct restab *restab_create(const char *title, int ncol, const char *const *cols);
void restab_destroy(struct restab *t);

/*
 * Display format of column c: a cell that is entirely a number is shown
 * as printf(fmt, value) (NULL: as given), a NaN cell as nan_text (NULL:
 * as formatted).  Set before adding rows.  Cells keep the text they were
 * given too: give numbers at full precision ("%.17g") and let the column
 * round them for display; restab_write_h5 stores the full values.
 */
void restab_col_format(struct restab *t, int c, const char *fmt, const char *nan_text);

/* Appends a row of ncol cells given printf-style: one format with exactly
 * ncol fields separated by '\t'. */
void restab_row(struct restab *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* A note printed under the table (md), as a comment line (csv), or in a
 * "notes" array (json). */
void restab_note(struct restab *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/*
 * Prints tables in order.  md: "## title", a pipe table, notes; csv: "# title",
 * "# note" lines, the header and rows of each table, tables separated by a blank line; json:
 * one object {"provenance": {...} (formats/provenance.md), "tables":
 * [{"title", "columns", "rows": [{col: value}], "notes"}]}; prov may be
 * NULL (an empty record).  Returns 0 / -1 on a write error.
 */
int restab_print(FILE *f, enum restab_format fmt, struct restab *const *tabs, int ntab,
		 const struct provenance *prov);

#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"

/* Read access to a table: shape, column names, cells, notes. */
void restab_shape(const struct restab *t, const char **title, int *ncol, size_t *nrow);
const char *restab_col(const struct restab *t, int c);
const char *restab_cell(const struct restab *t, size_t r, int c);     /* as displayed */
const char *restab_cell_raw(const struct restab *t, size_t r, int c); /* as given */
int restab_nnotes(const struct restab *t);
const char *restab_note_text(const struct restab *t, int i);

/*
 * Writes tables to an HDF5 result file `path` (via a temporary name): one
 * group per table named by its title, one dataset per column (float64 when
 * every cell is a number or empty, else fixed-length strings), the notes
 * as an attribute; the /provenance group of every output (prov may be
 * NULL).  Returns 0 / on error a DL_E* code.
 */
int restab_write_h5(const char *path, bool force, struct restab *const *tabs, int ntab,
		    const struct provenance *prov, struct dl_err *err);
#endif

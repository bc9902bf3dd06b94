/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyrotext.h - gyro series as engineers bring them in text: one value per
 * line, or columns separated by ',', ';', tabs or blanks, with an
 * optional header line of column names.  Blank lines and '#' comments are
 * skipped; "nan", "NA", "-" (and an empty field of a multi-column file)
 * are a missing value, NAN.  What the numbers mean (units, rate, which
 * columns are series) is analyze/gyroseries.h's business: this parser only
 * turns the bytes into named columns of doubles.
 */
#ifndef DL_GYROTEXT_H
#define DL_GYROTEXT_H

#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"

#define GYROTEXT_MAX_COLS 64

struct gyrotext {
	int ncols;
	bool header;                       /* the first line named the columns */
	char names[GYROTEXT_MAX_COLS][64]; /* header names, or "col1", "col2", ... */
	double *col[GYROTEXT_MAX_COLS];    /* n values each (NAN = missing) */
	size_t n;                          /* data lines */
};

/*
 * Parses len bytes of text (`name` is used in messages) into *t.  A file
 * without a single data line is an error; so is a NUL byte, a line with
 * another number of fields than the first, a field that is not a number.
 * Returns 0 / on error a DL_E* code with "NAME:LINE: problem" in err; *t
 * is to be released with gyrotext_release either way.
 */
int gyrotext_parse(const char *text, size_t len, const char *name, struct gyrotext *t,
		   struct dl_err *err);

/* Frees the columns still in t (a caller may take them, setting the
 * pointer NULL).  Cannot fail. */
void gyrotext_release(struct gyrotext *t);

#endif

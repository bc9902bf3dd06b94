/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cattab.h - the catalog as tables for a person or a script: the runs
 * `catalog list` prints (md, csv or json through report/restab), one run
 * in full with the results made from it (`catalog show`), and the row
 * builder the campaign tables share.
 */
#ifndef DL_CATTAB_H
#define DL_CATTAB_H

#include <stdio.h>
#include "../common/dl.h"
#include "../formats/catalog.h"
#include "../report/restab.h"

/* A row of text cells joined for restab_row (tabs in a value become
 * spaces, so that no value splits into two cells). */
struct cattab_row {
	char buf[16384];
	size_t len;
	int n;
};
void cattab_cell(struct cattab_row *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void cattab_add(struct restab *t, struct cattab_row *r);

/* Prints the runs that match f as one table (columns in catalog.md).
 * Returns how many were listed, or a DL_E* code. */
int cattab_list(FILE *f, struct cat_db *db, const struct cat_filter *flt, enum restab_format fmt,
		const char *command_line, struct dl_err *err);

/* Prints one run (by path or SHA-256 prefix) field by field, then every
 * result whose inputs include it.  Returns 1 / 0 not found / DL_E*. */
int cattab_show(FILE *f, struct cat_db *db, const char *key, struct dl_err *err);

#endif

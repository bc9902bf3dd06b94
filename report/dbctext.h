/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dbctext.h - how ditherlab reads a lab's DBC file, as text for people
 * and for cross-checks (`ditherlab acquire --dump-dbc`, `--decode LOG`):
 * one line per message and per signal with every field as parsed, and
 * one line per frame of a candump log with its signals in physical
 * units ("unknown" for an id the DBC lacks, "short" for a frame shorter
 * than its message).  Numbers carry 17 significant digits.
 */
#ifndef DL_DBCTEXT_H
#define DL_DBCTEXT_H

#include <stdio.h>
#include "../common/dl.h"
#include "../formats/dbc.h"

/* The messages and signals of db.  Returns 0 / DL_EIO on a write error. */
int dbctext_dump(FILE *out, const struct dbc *db);

/* Every frame of the candump log at path decoded through db; a line the
 * log reader refuses is passed to warn and skipped.  Returns 0 / on
 * error a DL_E* code (the log cannot be opened; DL_EIO on a write error,
 * err->msg then empty). */
int dbctext_decode_log(FILE *out, const struct dbc *db, const char *path,
		       void (*warn)(void *user, const char *msg), void *user, struct dl_err *err);

#endif

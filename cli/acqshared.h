/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * acqshared.h - what `acquire` and `capture` share: the reorder option,
 * DBC loading and the end-of-run summary.
 */
#ifndef DL_CLI_ACQSHARED_H
#define DL_CLI_ACQSHARED_H

#include "../acquire/import.h"
#include "parseopt.h"

/* The reorder window of the sample assembler, in rows (acquire, capture).
 * It was --window, which is the spectral window's name now. */
#define ACQ_REORDER_OPTIONS(v, help) \
	PO_I64_OPT(0, "reorder-rows", v, "ROWS", 64, 1 << 24, help), \
		PO_RENAMED_OPT("window", "--reorder-rows (the reorder window, samples)")

/* The DBC at path, or the built-in formats/ditherlab.dbc if path is NULL;
 * dies with the reader's error (file:line) if it cannot be read. */
struct dbc *acq_load_dbc(const char *path);

/* Warnings for every count of lost or rejected data, then (unless quiet)
 * one line saying what was written. */
void acq_print_summary(const struct import_opts *o, const struct import_stats *st);

#endif

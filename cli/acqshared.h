/*
 * acqshared.h - what `acquire` and `capture` share: DBC loading and the
 * end-of-run summary.
 */
#ifndef DL_CLI_ACQSHARED_H
#define DL_CLI_ACQSHARED_H

#include "../acquire/import.h"

/* The DBC at path, or the built-in formats/ditherlab.dbc if path is NULL;
 * dies with the reader's error (file:line) if it cannot be read. */
struct dbc *acq_load_dbc(const char *path);

/* Warnings for every count of lost or rejected data, then (unless quiet)
 * one line saying what was written. */
void acq_print_summary(const struct import_opts *o, const struct import_stats *st);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runtext.h - a run file described for a person, as `ditherlab info`
 * prints it: what (format and writer version, label, IMU, test, operator,
 * notes), when and how long, where the data came from (and whether its
 * log was cut), the channels and gyros (every channel's conversion with
 * all_channels), how complete each group is, gaps, frame counts,
 * rejected records and events.  A file not closed cleanly says whether
 * it is still being written and what to do after a crash.
 */
#ifndef DL_RUNTEXT_H
#define DL_RUNTEXT_H

#include <stdbool.h>
#include <stdio.h>
#include "../common/dl.h"
#include "../formats/runfile.h"

/* Writes the description of the open run file r (named path) to f.
 * Returns 0 / on error a DL_E* code: a record that cannot be read (named
 * in err), or DL_EIO with err->msg empty on a write error to f, which
 * its owner reports (the CLI: "standard output: write error"). */
int runtext_print(FILE *f, struct rf_reader *r, const char *path, bool all_channels,
		  struct dl_err *err);

#endif

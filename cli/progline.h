/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * progline.h - the one-line progress display on stderr for long work.
 *
 * Shown only when stderr is a terminal and the user did not ask for
 * --quiet; redrawn at most a few times per second so it costs nothing.
 * Library work reports through the struct dl_progress cli_progress()
 * returns (common/progress.h); a command's own loops draw one directly.
 */
#ifndef DL_PROGLINE_H
#define DL_PROGLINE_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/progress.h"

struct progline {
	const char *what;
	uint64_t total;
	bool enabled;
	double last_draw;
	double t0;
};

/* quiet=true disables it; otherwise enabled when stderr is a TTY. */
void progline_begin(struct progline *p, const char *what, uint64_t total, bool quiet);
void progline_update(struct progline *p, uint64_t done);
/* The line of work made of tasks: "what: DONE/TOTAL, CURRENT, ETA S"
 * (the ETA from the mean time per task so far). */
void progline_tasks(struct progline *p, uint64_t done, const char *current);
/* Clears the line.  Safe when disabled. */
void progline_end(struct progline *p);

/* A dl_progress that draws the line, for library calls; NULL when quiet
 * or stderr is not a terminal (then the library does not report). */
const struct dl_progress *cli_progress(bool quiet);

#endif

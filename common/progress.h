/*
 * progress.h - the one-line progress display on stderr for long work.
 *
 * Shown only when stderr is a terminal and the user did not ask for
 * --quiet; redrawn at most a few times per second so it costs nothing.
 */
#ifndef DL_PROGRESS_H
#define DL_PROGRESS_H

#include <stdbool.h>
#include <stdint.h>

struct progress {
	const char *what;
	uint64_t total;
	bool enabled;
	double last_draw;
	double t0;
};

/* quiet=true disables it; otherwise enabled when stderr is a TTY. */
void progress_start(struct progress *p, const char *what, uint64_t total,
		    bool quiet);
void progress_update(struct progress *p, uint64_t done);
/* Clears the line.  Safe when disabled. */
void progress_finish(struct progress *p);

/* Monotonic seconds, for timing and throttling. */
double dl_monotonic(void);

#endif

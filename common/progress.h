/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * progress.h - how long library work tells its caller how far it has got.
 *
 * The library never draws anything (dl.h): work that takes seconds (an
 * import, a synthetic run, a spectrum, hashing a large file) calls the
 * struct dl_progress its caller passed, and the caller decides what to
 * show.  cli/progline.h supplies the one that draws the throttled
 * one-line display on a terminal.  NULL means nobody is listening.
 */
#ifndef DL_PROGRESS_H
#define DL_PROGRESS_H

#include <stdint.h>

struct dl_progress {
	/* work named `what` of `total` units (0: unknown) begins */
	void (*begin)(void *user, const char *what, uint64_t total);
	/* `done` units are complete; called as often as convenient */
	void (*update)(void *user, uint64_t done);
	/* the work ended (completed or failed) */
	void (*end)(void *user);
	void *user;
};

static inline void dl_progress_begin(const struct dl_progress *p, const char *what, uint64_t total)
{
	if (p && p->begin)
		p->begin(p->user, what, total);
}

static inline void dl_progress_update(const struct dl_progress *p, uint64_t done)
{
	if (p && p->update)
		p->update(p->user, done);
}

static inline void dl_progress_end(const struct dl_progress *p)
{
	if (p && p->end)
		p->end(p->user);
}

/* Monotonic seconds, for timing and throttling. */
double dl_monotonic(void);

#endif

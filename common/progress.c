/*
 * progress.c - throttled progress line on stderr (see progress.h).
 */
#include "progress.h"

#include <stdio.h>
#include <time.h>
#include <unistd.h>

double dl_monotonic(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void progress_start(struct progress *p, const char *what, uint64_t total,
		    bool quiet)
{
	p->what = what;
	p->total = total;
	p->enabled = !quiet && isatty(STDERR_FILENO);
	p->t0 = dl_monotonic();
	p->last_draw = 0;
}

void progress_update(struct progress *p, uint64_t done)
{
	double now;

	if (!p->enabled)
		return;
	now = dl_monotonic();
	if (now - p->last_draw < 0.2 && done < p->total)
		return;
	p->last_draw = now;
	if (p->total)
		fprintf(stderr, "\r%s: %5.1f%% (%.1f s)", p->what,
			100.0 * (double)done / (double)p->total, now - p->t0);
	else
		fprintf(stderr, "\r%s: %llu (%.1f s)", p->what,
			(unsigned long long)done, now - p->t0);
}

void progress_finish(struct progress *p)
{
	if (p->enabled)
		fprintf(stderr, "\r\033[K");
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * progline.c - throttled progress line on stderr (see progline.h).
 */
#include "progline.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

void progline_begin(struct progline *p, const char *what, uint64_t total, bool quiet)
{
	p->what = what;
	p->total = total;
	p->enabled = !quiet && isatty(STDERR_FILENO);
	p->t0 = dl_monotonic();
	p->last_draw = 0;
}

void progline_update(struct progline *p, uint64_t done)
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
		fprintf(stderr, "\r%s: %llu (%.1f s)", p->what, (unsigned long long)done,
			now - p->t0);
}

void progline_tasks(struct progline *p, uint64_t done, const char *current)
{
	double now, el;

	if (!p->enabled)
		return;
	now = dl_monotonic();
	el = now - p->t0;
	p->last_draw = now;
	fprintf(stderr, "\r\033[K%s: %llu/%llu done, %s", p->what, (unsigned long long)done,
		(unsigned long long)p->total, current);
	if (done && done < p->total)
		fprintf(stderr, ", ETA %.0f s", el / (double)done * (double)(p->total - done));
}

void progline_end(struct progline *p)
{
	if (p->enabled)
		fprintf(stderr, "\r\033[K");
}

/* The library's reports drawn as the line; the name is copied, the
 * library's label may not outlive its begin call. */
static struct progline line;
static char line_what[4200];

static void on_begin(void *user, const char *what, uint64_t total)
{
	(void)user;
	snprintf(line_what, sizeof(line_what), "%s", what);
	progline_begin(&line, line_what, total, false);
}

static void on_update(void *user, uint64_t done)
{
	(void)user;
	progline_update(&line, done);
}

static void on_end(void *user)
{
	(void)user;
	progline_end(&line);
}

const struct dl_progress *cli_progress(bool quiet)
{
	static const struct dl_progress draw = { on_begin, on_update, on_end, NULL };

	return quiet || !isatty(STDERR_FILENO) ? NULL : &draw;
}

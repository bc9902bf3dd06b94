/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monitor.h - the live view of a run file while a writer (capture,
 * synth --live) grows it: what `ditherlab monitor` serves.
 *
 * A struct mon follows one run file through a SWMR reader that never
 * writes it.  Each mon_update() reads only what the writer flushed since
 * the last call (rows up to the last flush's status, new RLG seconds, new
 * gap and event records) and folds it into fixed-size rings: the power
 * spectra of the last --span seconds' Welch segments per monitored
 * channel, per-second level statistics of every channel, the last
 * seconds of every gyro's rate.  So memory is set by the span and the
 * channel count, never by the run's length, and a monitor started on an
 * hour-long file reads only its last span.
 *
 * The answers (formats/monitor-api.md is their contract) are rendered
 * from those rings by mon_route(): JSON documents for /api/status,
 * /api/spectrum, /api/levels, /api/health, /api/gyros.  A struct mon is
 * not thread-safe: the server (monserver.h) serialises mon_update and
 * mon_route with one mutex, and only the thread that calls mon_update
 * touches HDF5.
 */
#ifndef DL_MONITOR_H
#define DL_MONITOR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "../common/dl.h"
#include "../analyze/window.h"
#include "../formats/chantab.h"

struct mon_opts {
	double span_s;        /* spectra and levels over the last span (10) */
	double resolution_Hz; /* Welch line spacing (0.5) */
	enum win_type window; /* Hann */
	double overlap;       /* 0.5 */
	const char
		*select; /* monitored channels (spectra, levels), "1x,3": cht_select; NULL: all */
	const char *reference; /* run file whose coupled levels are shown beside, or NULL */
};

/* Defaults as in the comments above.  Cannot fail. */
void mon_opts_defaults(struct mon_opts *o);

struct mon;

/* Opens `path` (a growing or a finished run file) read-only with SWMR and
 * checks that the options fit it (a span of at least one segment, the
 * resolution a divisor of the rate).  With o->reference, computes the
 * reference run's coupled levels once.  NULL with detail in err. */
struct mon *mon_open(const char *path, const struct mon_opts *o, struct dl_err *err);
void mon_close(struct mon *m); /* accepts NULL */

/* Reads what the writer flushed since the last call.  Returns 1 when new
 * data was taken in, 0 when there was none, or a negative DL_E* code
 * (the monitor keeps what it had and may be updated again). */
int mon_update(struct mon *m, struct dl_err *err);

/* Counter of updates that took in data (the SSE id). */
uint64_t mon_generation(const struct mon *m);

/* The channel table of the run (names for option parsing). */
const struct chantab *mon_chantab(const struct mon *m);

/* An answer: HTTP status, content type and a body the caller frees. */
struct mon_reply {
	int status;
	const char *content_type;
	char *body;
	size_t len;
};

/* Looks up a query argument by name: its value, or NULL when absent. */
typedef const char *(*mon_arg_fn)(void *ctx, const char *name);

/*
 * Answers a GET of `path` (no query string; arguments through `arg`) for
 * the API routes of formats/monitor-api.md.  Unknown paths give 404,
 * bad arguments 400, a spectrum with no complete segment yet 503, each
 * with a JSON {"error": "..."} body.  Returns false (nothing filled) for
 * a path that is not an API route (/api/... or not).  Cannot fail: out of
 * memory aborts, as everywhere in the library.
 */
bool mon_route(struct mon *m, const char *path, mon_arg_fn arg, void *ctx, struct mon_reply *rep);

/* mon_route for a URL with its query string ("/api/spectrum?channel=1x"),
 * decoded as a server decodes it (monquery.c).  Same contract. */
bool mon_route_url(struct mon *m, const char *url, struct mon_reply *rep);

/* The /api/status document (also what each Server-Sent Event carries).
 * Caller frees.  Cannot fail. */
char *mon_status_json(struct mon *m, size_t *len);

/* The page served at "/": self-contained HTML (monitor/page.html, which
 * the build embeds in page.c), drawing its charts from the API above.
 * The string is static and NUL-terminated; *len excludes the NUL.
 * Cannot fail. */
void monitor_page(const char **body, size_t *len);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * capture.c - the live capture loop (see capture.h).
 *
 * Frames are read in batches, copied to the raw log first (so a frame is
 * on disk in some form before anything can reject it), then decoded and
 * assembled by the importer's code.  The frames wait in a bounded list
 * until START_BLOCKS sample blocks (or START_HOLD_S after the first) show
 * the run's first sample, as in an import: the smallest block index that
 * is not a stray, and its block's time.  Every FLUSH_S the complete rows
 * of the reorder window, the run file and the raw log are flushed, so a
 * kill loses less than a second (formats/runfile.md, Crash safety).
 */
#include "capture.h"
#include "import_priv.h"
#include "socketcan.h"
#include "../common/outfile.h"
#include "../common/progress.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define BATCH_FRAMES 256
#define PENDING_MAX 65536 /* frames held before the run begins */
#define START_BLOCKS 64   /* sample blocks that decide the run's start */
#define START_HOLD_S 0.2  /* or this long after the first one */
#define FLUSH_S 0.5       /* a kill loses under 1 s, however busy */
#define POLL_MS 200

struct cap {
	struct capture_opts *o;
	struct import_stats *st;
	struct imp im;
	struct cansrc *src;
	struct decoder *d;
	struct assembler *a;
	struct dec_result *res;
	FILE *log;
	char *log_abs; /* realpath of the raw log */
	char source[256];
	uint64_t record; /* frames received */
	struct cd_frame *pending;
	int n_pending, n_pending_blocks;
	double first_block_t; /* monotonic time of the first block */
	uint64_t pending_drops;
	struct cansrc_news notes; /* link changes before the run file exists */
	int64_t start_ns;
};

static int open_raw_log(struct cap *c, struct dl_err *err)
{
	const char *path = c->o->raw_log;
	/* in place, never through a symlink (outfile.h) */
	int fd = outfile_inplace_open(path, c->o->io.force, err);
	if (fd < 0)
		return err ? err->code : DL_EIO;
	if (!(c->log = fdopen(fd, "w"))) {
		if (fd >= 0)
			close(fd);
		return dl_fail(err, DL_EIO, "cannot create '%s': %s", path, strerror(errno));
	}
	setvbuf(c->log, NULL, _IOFBF, 1 << 20);
	/* the run file names it, absolute, so `info` can find it from anywhere */
	c->log_abs = realpath(path, NULL);
	c->o->io.raw_log = c->log_abs ? c->log_abs : path;
	return 0;
}

static int log_frame(struct cap *c, const struct cd_frame *f, struct dl_err *err)
{
	char line[CD_MAX_LINE + 2];
	size_t n = cd_format_line(line, sizeof(line), f);
	if (n && fwrite(line, 1, n, c->log) != n)
		return dl_fail(err, DL_EIO, "%s: write failed: %s", c->o->raw_log, strerror(errno));
	return 0;
}

static int record_note(struct cap *c, int64_t unix_ns, const char *text, struct dl_err *err)
{
	struct rf_event e = { .time_s = (double)(unix_ns - c->start_ns) * 1e-9 };
	dl_strlcpy(e.kind, "link", sizeof(e.kind));
	dl_strlcpy(e.text, text, sizeof(e.text));
	return rf_record_event(c->im.w, &e, err);
}

static int take_news(struct cap *c, const struct cansrc_news *nw, struct dl_err *err)
{
	int rc = 0;
	if (!c->im.w) {
		c->pending_drops += nw->dropped;
		for (int i = 0;
		     i < nw->n_notes &&
		     c->notes.n_notes < (int)(sizeof(c->notes.note) / sizeof(c->notes.note[0]));
		     i++)
			c->notes.note[c->notes.n_notes++] = nw->note[i];
		return 0;
	}
	if (nw->dropped)
		rc = imp_reject(&c->im, RF_FRAMES_DROPPED, nw->dropped, (int64_t)c->record,
				"kernel socket queue overrun", "", false, err);
	for (int i = 0; !rc && i < nw->n_notes; i++)
		rc = record_note(c, nw->note[i].unix_ns, nw->note[i].text, err);
	return rc;
}

/* The run's first blocks are in: the run starts, the file is created,
 * and what waited is stored or counted. */
static int begin_run(struct cap *c, struct dl_err *err)
{
	struct import_opts *io = &c->o->io;
	int64_t base;
	c->start_ns = imp_pick_start(io, c->d, c->pending, c->n_pending, &base);
	int rc = imp_begin(&c->im, io, "socketcan", c->start_ns, c->st, err);
	if (rc)
		return rc;
	c->a = asm_create(c->im.w, io->t, c->d, &io->asm_opts);
	asm_fix_base(c->a, base);
	struct cansrc_news held = c->notes;
	held.dropped = c->pending_drops;
	rc = take_news(c, &held, err);
	for (int i = 0; !rc && i < c->n_pending; i++)
		rc = imp_feed_frame(&c->im, c->d, c->a, &c->pending[i],
				    (int64_t)(c->record - (uint64_t)(c->n_pending - i)), NULL,
				    c->res, err);
	c->n_pending = 0;
	return rc;
}

static int take_frame(struct cap *c, const struct cd_frame *f, struct dl_err *err)
{
	c->record++;
	if (c->log && log_frame(c, f, err))
		return err->code;
	if (c->im.w)
		return imp_feed_frame(&c->im, c->d, c->a, f, (int64_t)c->record, NULL, c->res, err);
	if (c->n_pending == PENDING_MAX && !c->n_pending_blocks)
		return dl_fail(
			err, DL_EINVAL,
			"%s: %d frames and no sample block of the channel table's streams: check --channels and --dbc%s",
			c->source, PENDING_MAX, c->log ? " (the raw log has every frame)" : "");
	c->pending[c->n_pending++] = *f;
	if (dec_frame(c->d, f, c->res) == DEC_ACCEL && !c->n_pending_blocks++)
		c->first_block_t = dl_monotonic();
	if (c->n_pending_blocks >= START_BLOCKS || c->n_pending == PENDING_MAX)
		return begin_run(c, err);
	return 0;
}

/* Begins the run once the first block has waited START_HOLD_S (or at the
 * end, with whatever blocks came). */
static int begin_if_due(struct cap *c, bool ending, struct dl_err *err)
{
	if (c->im.w || !c->n_pending_blocks)
		return 0;
	if (ending || dl_monotonic() - c->first_block_t >= START_HOLD_S)
		return begin_run(c, err);
	return 0;
}

static int flush_all(struct cap *c, struct dl_err *err)
{
	if (c->log && fflush(c->log) != 0)
		return dl_fail(err, DL_EIO, "%s: write failed: %s", c->o->raw_log, strerror(errno));
	if (!c->im.w)
		return 0;
	int rc = asm_flush_ready(c->a, err);
	return rc ? rc : rf_flush(c->im.w, err);
}

/* The counts so far, for the status callback. */
static void report_status(struct cap *c, double elapsed)
{
	struct import_stats *st = c->st;
	if (!c->o->status)
		return;
	if (c->a) {
		asm_lengths(c->a, &st->rows, &st->seconds);
		asm_gap_totals(c->a, &st->gaps, &st->missing, &st->gyro_gaps, &st->missing_seconds);
	}
	st->lines = c->record;
	c->o->status(c->o->status_ctx, st, elapsed);
}

static int run_loop(struct cap *c, struct dl_err *err)
{
	struct capture_opts *o = c->o;
	struct cd_frame *f = dl_malloc(BATCH_FRAMES * sizeof(*f));
	struct cansrc_news nw;
	double t0 = dl_monotonic(), last_flush = t0;
	int rc = 0;
	while (!rc && !(o->stop && *o->stop)) {
		double now = dl_monotonic();
		if (o->duration_s > 0 && now - t0 >= o->duration_s)
			break;
		if (!c->im.w && o->wait_s > 0 && now - t0 >= o->wait_s) {
			rc = dl_fail(err, DL_EINVAL,
				     "%s: no sample block in %g s (%llu frames received)%s",
				     c->source, o->wait_s, (unsigned long long)c->record,
				     c->record ? ": check --channels and --dbc"
					       : ": is the DAQ sending?");
			break;
		}
		int n = cansrc_read(c->src, f, BATCH_FRAMES, POLL_MS, &nw, err);
		if (n < 0) {
			rc = n;
			break;
		}
		rc = take_news(c, &nw, err);
		for (int i = 0; !rc && i < n; i++)
			rc = take_frame(c, &f[i], err);
		if (!rc)
			rc = begin_if_due(c, false, err);
		if (!rc && now - last_flush >= FLUSH_S) {
			rc = flush_all(c, err);
			last_flush = now;
			report_status(c, now - t0);
		}
	}
	free(f);
	return rc;
}

/* Ends the run file whatever happened: a capture is never deleted.  The
 * first error is the one reported. */
static int end_run(struct cap *c, int rc, struct dl_err *err)
{
	struct dl_err e2 = DL_ERR_INIT;
	struct rf_event e = { 0 };
	if (c->im.w) {
		struct cansrc_news nw;
		cansrc_sync_drops(c->src, &nw);
		if (take_news(c, &nw, rc ? &e2 : err) && !rc)
			rc = err->code;
		/* the moment it stopped, on the clock the frames' stamps use, but
		 * never before the last sample (a replay can outrun the clock) */
		double clock_s = (double)(dl_realtime_ns() - c->start_ns) * 1e-9;
		double data_s = (double)asm_rows_received(c->a) / c->o->io.t->sample_rate_Hz;
		e.time_s = clock_s > data_s ? clock_s : data_s;
		dl_strlcpy(e.kind, "stop", sizeof(e.kind));
		dl_strlcpy(e.text, rc ? "capture ended by an error" : "capture stopped",
			   sizeof(e.text));
		(void)rf_record_event(c->im.w, &e, &e2);
		int rc2 = imp_end(&c->im, c->a, rc ? &e2 : err);
		if (!rc)
			rc = rc2;
	}
	if (c->log && fclose(c->log) != 0 && !rc)
		rc = dl_fail(err, DL_EIO, "%s: write failed: %s", c->o->raw_log, strerror(errno));
	c->log = NULL;
	return rc;
}

int capture_run(struct capture_opts *o, struct import_stats *st, struct dl_err *err)
{
	struct cap c = { .o = o, .st = st };
	size_t k = 0;
	int rc;
	memset(st, 0, sizeof(*st));
	k += (size_t)snprintf(c.source, sizeof(c.source), "socketcan:");
	for (int i = 0; i < o->n_ifaces && k < sizeof(c.source); i++)
		k += (size_t)snprintf(c.source + k, sizeof(c.source) - k, "%s%s", i ? "," : "",
				      o->ifaces[i]);
	o->io.source = c.source;
	o->io.live = true;
	if (!o->io.db)
		return dl_fail(err, DL_EUSAGE, "capture_run: no DBC");
	c.src = cansrc_open(o->ifaces, o->n_ifaces, o->rcvbuf, err);
	c.d = c.src ? dec_create(o->io.db, o->io.t, err) : NULL;
	if (!c.d) {
		rc = err->code;
		goto out;
	}
	if (o->raw_log && (rc = open_raw_log(&c, err)))
		goto out;
	c.res = dl_malloc(sizeof(*c.res));
	c.pending = dl_malloc(PENDING_MAX * sizeof(*c.pending));
	rc = run_loop(&c, err);
	if (!rc)
		rc = begin_if_due(&c, true, err);
	if (!rc && !c.im.w)
		rc = dl_fail(err, DL_EINVAL,
			     "%s: stopped before any sample block arrived (%llu frames received)",
			     c.source, (unsigned long long)c.record);
	bool had_log = c.log != NULL;
	rc = end_run(&c, rc, err);
	if (had_log && !c.record)
		unlink(o->raw_log); /* nothing came: leave no empty log behind */
	st->lines = c.record;
out:
	if (c.log)
		fclose(c.log);
	asm_destroy(c.a);
	dec_destroy(c.d);
	cansrc_close(c.src);
	free(c.res);
	free(c.pending);
	o->io.raw_log = NULL;
	free(c.log_abs);
	return rc;
}

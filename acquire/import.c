/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * import.c - the candump importer: a pre-pass over the first frames for
 * the run's start time, then one streaming pass: read a line, decode the
 * frame, hand data frames to the assembler, count and sample everything
 * else.  Shared helpers (writer setup, rejection bookkeeping) are used by
 * the audio importer in audio.c too.
 */
#include "import.h"
#include "import_priv.h"
#include "../common/progress.h"
#include "../common/sha256.h"
#include "../formats/candump.h"
#include "../formats/provenance.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#define SHA_MAX_BYTES (64u << 20) /* hash inputs up to this size */
#define PRESCAN_RECORDS 100000
#define PRESCAN_BLOCKS 4096 /* sample blocks that decide the base */

bool import_is_audio(const char *path)
{
	static const char *const ext[] = { ".wav", ".rf64", ".w64", ".flac",
					   ".aif", ".aiff", ".caf", ".ogg" };
	size_t n = strlen(path);
	for (size_t i = 0; i < sizeof(ext) / sizeof(ext[0]); i++) {
		size_t k = strlen(ext[i]);
		if (n > k && !strcasecmp(path + n - k, ext[i]))
			return true;
	}
	return false;
}

/* ------------------------------------------------------------ shared */

static int take_resolved(struct imp *im, struct decoder *d, struct assembler *a,
			 struct dl_err *err);

int imp_begin(struct imp *im, const struct import_opts *o, const char *kind, int64_t start_ns,
	      struct import_stats *st, struct dl_err *err)
{
	struct rf_run_info info = o->info;
	struct provenance prov = { 0 };
	struct stat sb;
	char hash[65] = "";
	memset(st, 0, sizeof(*st));
	im->o = o;
	im->st = st;
	if (!info.start_given)
		info.start_unix_ns = start_ns;
	/* candump logs are hashed while they are read (import_candump);
	 * other sources here, if not too large to read twice */
	if (!o->dry_run && !o->live && strcmp(kind, "candump") && !stat(o->source, &sb) &&
	    (uint64_t)sb.st_size <= SHA_MAX_BYTES && sha256_file(o->source, hash, err) < 0)
		return err->code;
	size_t n = strlen(o->t->text ? o->t->text : "") + 256;
	char *config = dl_malloc(n);
	snprintf(config, n, "; channel table %s\n; DBC %s\n%s", o->t->path,
		 o->dbc_name ? o->dbc_name : "none", o->t->text ? o->t->text : "");
	prov.command_line = o->command_line;
	prov.source_kind = kind;
	prov_add_source(&prov, o->source, hash);
	prov.config_text = config;
	prov.raw_log = o->raw_log;
	if (o->dry_run) {
		free(config);
		return 0;
	}
	im->w = rf_create(o->output, o->t, &info, &prov,
			  (o->force ? RF_CREATE_FORCE : 0) | (o->live ? RF_CREATE_SWMR : 0), err);
	free(config);
	return im->w ? 0 : err->code;
}

static const char *const cause_words[RF_FRAMES_NCAUSES] = {
	"stored",    "duplicate frame", "late frame",     "unknown CAN ID",
	"malformed", "CAN error frame", "dropped frames",
};

int imp_reject(struct imp *im, enum rf_frame_cause cause, uint64_t n, int64_t line, const char *why,
	       const char *text, bool counted, struct dl_err *err)
{
	struct import_stats *st = im->st;
	st->frames[cause] += n;
	if (!counted && im->w)
		rf_count_frames(im->w, cause, n);
	const char *file = im->file ? im->file : im->o->source;
	if (cause == RF_FRAMES_MALFORMED && !st->first_bad_line) {
		st->first_bad_line = line;
		st->first_bad_file = file;
		snprintf(st->first_bad, sizeof(st->first_bad), "%s", why);
	}
	if (im->o->strict)
		return dl_fail(err, DL_EINVAL, "%s:%lld: %s%s%s (--strict)", file, (long long)line,
			       cause_words[cause], why[0] ? ": " : "", why);
	bool keep = cause == RF_FRAMES_MALFORMED ? im->n_examples[cause] < 16
						 : im->n_examples[cause] < 1;
	if (!keep || !im->w)
		return 0;
	im->n_examples[cause]++;
	struct rf_reject r = { .record = line };
	dl_strlcpy(r.cause, rf_frame_cause_names[cause], sizeof(r.cause));
	snprintf(r.text, sizeof(r.text), "%s%s%s", why, why[0] ? ": " : "", text);
	return rf_record_reject(im->w, &r, err);
}

int imp_end(struct imp *im, struct assembler *a, struct dl_err *err)
{
	struct import_stats *st = im->st;
	int rc = a ? asm_finish(a, err) : 0;
	if (!rc && a && im->d)
		rc = take_resolved(im, im->d, a, err);
	if (rc)
		return rc;
	if (a) {
		int64_t gaps, missing; /* added to gaps the caller found */
		asm_gap_totals(a, &gaps, &missing, &st->gyro_gaps, &st->missing_seconds);
		st->gaps += gaps;
		st->missing += missing;
		st->status_bits = asm_status_seen(a);
	}
	if (im->w) {
		st->rows = rf_accel_rows(im->w);
		st->seconds = rf_rlg_seconds(im->w);
	} else if (a) {
		asm_lengths(a, &st->rows, &st->seconds);
	}
	if (im->o->strict && (st->gaps || st->gyro_gaps))
		return dl_fail(err, DL_EINVAL,
			       "%s: %lld accelerometer and %lld RLG gap(s) (--strict)",
			       im->o->source, (long long)st->gaps, (long long)st->gyro_gaps);
	rc = im->w ? rf_close(im->w, err) : 0;
	im->w = NULL;
	return rc;
}

/* ------------------------------------------------------------ candump */

int imp_read_frame(struct imp *im, struct cd_reader *r, struct cd_frame *f, struct dl_err *err)
{
	for (;;) {
		uint64_t dropped = 0;
		struct dl_err e2;
		dl_err_reset(&e2);
		int k = cd_next(r, f, &dropped, &e2), rc = 0;
		if (k == 0 || k == CD_FRAME)
			return k;
		if (k == DL_EIO)
			return dl_fail(err, DL_EIO, "%s", e2.msg);
		if (k == DL_EINVAL)
			rc = imp_reject(im, RF_FRAMES_MALFORMED, 1, cd_line(r), cd_error_reason(r),
					cd_line_text(r), false, err);
		else if (k == CD_DROPCOUNT && dropped)
			rc = imp_reject(im, RF_FRAMES_DROPPED, dropped, cd_line(r), "",
					cd_line_text(r), false, err);
		if (rc)
			return rc;
	}
}

static int64_t frame_ns(const struct cd_frame *f)
{
	return f->ts_sec * 1000000000LL + f->ts_nsec;
}

int64_t imp_block_start_ns(const struct chantab *t, const struct decoder *d,
			   const struct cd_frame *f, const struct dec_result *res)
{
	int n = dec_stream(d, res->stream)->n_samples;
	int64_t start = frame_ns(f) - llround(n / t->sample_rate_Hz * 1e9);
	if (!f->ts_ns_digits) /* the log's resolution is 1 us */
		start = (start + 500) / 1000 * 1000;
	return start;
}

int64_t imp_pick_start(const struct import_opts *o, const struct decoder *d,
		       const struct cd_frame *f, int n, int64_t *base)
{
	int64_t *first = dl_malloc((size_t)(n ? n : 1) * sizeof(int64_t));
	int *at = dl_malloc((size_t)(n ? n : 1) * sizeof(int));
	struct dec_result *res = dl_malloc(sizeof(*res));
	struct decoder *d2 = dec_create(o->db, o->t, NULL); /* its own unwrapping */
	int nb = 0, k;
	for (int i = 0; d2 && i < n; i++)
		if (dec_frame(d2, &f[i], res) == DEC_ACCEL) {
			first[nb] = res->first;
			at[nb++] = i;
		}
	k = asm_pick_base(&o->asm_opts, first, nb);
	int64_t start = 0;
	*base = -1;
	if (k >= 0) {
		dec_frame(d2, &f[at[k]], res);
		start = imp_block_start_ns(o->t, d, &f[at[k]], res);
		*base = first[k];
	}
	dec_destroy(d2);
	free(res);
	free(first);
	free(at);
	return start;
}

/* Time of sample 0 and its index (*base, -1 if unknown), from the sample
 * blocks among the log's first records (imp_pick_start); the first
 * record's time if there is none. */
static int64_t prescan_start(const struct import_opts *o, int64_t *base, struct dl_err *err)
{
	struct cd_reader *r = cd_open(o->source, err);
	struct decoder *d = r ? dec_create(o->db, o->t, err) : NULL;
	struct dec_result *res = dl_malloc(sizeof(*res));
	struct cd_frame *blocks = dl_malloc(PRESCAN_BLOCKS * sizeof(*blocks));
	int64_t start = 0, first_ts = 0;
	int nb = 0;
	*base = -1;
	for (int i = 0; d && i < PRESCAN_RECORDS && nb < PRESCAN_BLOCKS; i++) {
		uint64_t dropped;
		struct dl_err e2 = DL_ERR_INIT;
		int rc = cd_next(r, &blocks[nb], &dropped, &e2);
		if (rc == 0 || rc == DL_EIO)
			break;
		if (rc != CD_FRAME)
			continue;
		if (!first_ts)
			first_ts = frame_ns(&blocks[nb]);
		if (dec_frame(d, &blocks[nb], res) == DEC_ACCEL)
			nb++;
	}
	if (nb)
		start = imp_pick_start(o, d, blocks, nb, base);
	free(blocks);
	free(res);
	dec_destroy(d);
	cd_close(r);
	return start ? start : first_ts;
}

/* The text kept with a rejected frame: the log line, or for a frame that
 * came from a socket, the frame as candump would log it. */
static const char *record_text(struct cd_reader *r, const struct cd_frame *f, char *buf, size_t n)
{
	if (r)
		return cd_line_text(r);
	size_t k = cd_format_line(buf, n, f);
	if (k)
		buf[k - 1] = 0; /* no '\n' */
	else
		buf[0] = 0;
	return buf;
}

/* "ACC1_BLOCK index 123" */
static void frame_name(const struct decoder *d, bool rlg, int slot, int64_t first, char *buf,
		       size_t n)
{
	snprintf(buf, n, "%s index %lld",
		 rlg ? dec_gyro(d, slot)->msg->name : dec_stream(d, slot)->msg->name,
		 (long long)first);
}

/* Frames the assembler held and has now decided about: counted here as
 * they would have been when they came. */
static int take_resolved(struct imp *im, struct decoder *d, struct assembler *a, struct dl_err *err)
{
	const struct asm_resolved *q;
	int rc = 0;
	char why[160];
	while ((q = asm_next_resolved(a))) {
		if (rc)
			continue; /* drain the queue anyway */
		if (q->cause == RF_FRAMES_STORED) {
			im->st->frames[q->cause]++;
			continue;
		}
		frame_name(d, q->rlg, q->slot, q->first, why, sizeof(why));
		if (q->reason[0])
			snprintf(why + strlen(why), sizeof(why) - strlen(why), " %s", q->reason);
		rc = imp_reject(im, q->cause, 1, q->record, why, "", true, err);
	}
	return rc;
}

int imp_feed_frame(struct imp *im, struct decoder *d, struct assembler *a, const struct cd_frame *f,
		   int64_t record, struct cd_reader *r, struct dec_result *res, struct dl_err *err)
{
	enum rf_frame_cause cause;
	char why[160], text[CD_MAX_LINE + 2];
	im->d = d;
	switch (dec_frame(d, f, res)) {
	case DEC_ACCEL:
	case DEC_RLG: {
		int rc = asm_put_rec(a, res, record, &cause, err);
		if (!rc)
			rc = take_resolved(im, d, a, err);
		if (!rc && cause == RF_FRAMES_STORED)
			im->st->frames[cause]++;
		if (rc || cause == RF_FRAMES_STORED || cause == ASM_HELD)
			return rc;
		bool rlg = res->kind == DEC_RLG;
		frame_name(d, rlg, rlg ? res->gyro : res->stream, res->first, why, sizeof(why));
		if (asm_reason(a)[0])
			snprintf(why + strlen(why), sizeof(why) - strlen(why), " %s",
				 asm_reason(a));
		return imp_reject(im, cause, 1, record, why, record_text(r, f, text, sizeof(text)),
				  true, err);
	}
	case DEC_UNKNOWN:
		snprintf(why, sizeof(why), "ID 0x%X%s", f->id, f->extended ? " (extended)" : "");
		return imp_reject(im, RF_FRAMES_UNKNOWN_ID, 1, record, why,
				  record_text(r, f, text, sizeof(text)), false, err);
	case DEC_ERROR_FRAME:
		snprintf(why, sizeof(why), "error class 0x%X", f->id);
		return imp_reject(im, RF_FRAMES_ERROR, 1, record, why,
				  record_text(r, f, text, sizeof(text)), false, err);
	case DEC_MALFORMED:
		return imp_reject(im, RF_FRAMES_MALFORMED, 1, record, res->why,
				  record_text(r, f, text, sizeof(text)), false, err);
	}
	return 0;
}

int import_candump(const struct import_opts *o, struct import_stats *st, struct dl_err *err)
{
	struct imp im = { 0 };
	struct decoder *d = NULL;
	struct assembler *a = NULL;
	struct cd_reader *r = NULL;
	struct dec_result *res = dl_malloc(sizeof(*res));
	int rc;

	if (!o->db) {
		rc = dl_fail(err, DL_EUSAGE, "import_candump: no DBC");
		goto out;
	}
	int64_t base;
	int64_t start = prescan_start(o, &base, err);
	d = dec_create(o->db, o->t, err);
	r = d ? cd_open(o->source, err) : NULL;
	if (!r) {
		rc = err->code;
		goto out;
	}
	if ((rc = imp_begin(&im, o, "candump", start, st, err)))
		goto out;
	a = asm_create(im.w, o->t, d, &o->asm_opts);
	asm_fix_base(a, base);
	dl_progress_begin(o->progress, "import", cd_file_size(r));
	for (;;) {
		struct cd_frame f;
		int k = imp_read_frame(&im, r, &f, err);
		if (k <= 0) {
			rc = k;
			break;
		}
		if ((++st->lines & 0xFFFF) == 0)
			dl_progress_update(o->progress, cd_bytes_read(r));
		if ((rc = imp_feed_frame(&im, d, a, &f, cd_line(r), r, res, err)))
			break;
	}
	dl_progress_end(o->progress);
	st->lines = (uint64_t)cd_line(r);
	if (!rc && !st->frames[RF_FRAMES_STORED])
		rc = dl_fail(
			err, DL_EINVAL,
			"%s: no frame of the protocol in %llu lines (%llu malformed, %llu unknown IDs)%s%s",
			o->source, (unsigned long long)st->lines,
			(unsigned long long)st->frames[RF_FRAMES_MALFORMED],
			(unsigned long long)st->frames[RF_FRAMES_UNKNOWN_ID],
			st->first_bad_line ? "; first malformed: " : "", st->first_bad);
	/* The log is hashed as it is read: large logs too, in one pass. */
	char hex[65];
	if (!rc && im.w && cd_digest(r, hex))
		rc = rf_set_source_sha256(im.w, hex, err);
	if (!rc)
		rc = imp_end(&im, a, err);
out:
	rf_abort(im.w);
	asm_destroy(a);
	cd_close(r);
	dec_destroy(d);
	free(res);
	return rc;
}

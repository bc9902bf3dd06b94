/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * audio.c - the importer of multichannel audio files through libsndfile
 * (file channels -> channel-table channels, volts -> counts through the
 * documented full-scale setting, RLG data from a side file: the CSV of
 * formats/rlgcsv.h or a candump log).  The header's bounds are checked by
 * formats/audiofile.h; the writer `ditherlab synth --audio` uses is
 * sim/audiowrite.h.  Samples are read normalised to +-1.0 as doubles,
 * which is exact for 16- and 24-bit integer files.
 */
#include "import_priv.h"
#include "../common/progress.h"
#include "../formats/audiofile.h"
#include "../formats/candump.h"
#include "../formats/rlgcsv.h"

#include <math.h>
#include <sndfile.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define AUDIO_BLOCK 4096
#define FULL_COUNTS 8388608.0 /* 2^23: full scale of the 24-bit ADC */

/* ------------------------------------------------------------ RLG side file */

/* One count of the CSV side file (formats/rlgcsv.h) into the assembler. */
struct rlg_csv_sink {
	struct imp *im;
	struct assembler *a;
};

static int rlg_csv_count(void *user, int64_t second, int gyro, int32_t count, int64_t line,
			 const char *text, struct dl_err *err)
{
	struct rlg_csv_sink *k = user;
	struct dec_result r = { .kind = DEC_RLG, .first = second, .gyro = gyro, .angle = count };
	enum rf_frame_cause cause;
	int rc = asm_put(k->a, &r, &cause, err);
	if (!rc && cause != RF_FRAMES_STORED)
		rc = imp_reject(k->im, cause, 1, line, "RLG second repeated or out of order", text,
				true, err);
	return rc;
}

static int rlg_from_csv(struct imp *im, struct assembler *a, const char *path, struct dl_err *err)
{
	struct rlg_csv_sink k = { im, a };
	im->file = path;
	int rc = rlgcsv_read(path, im->o->t->n_gyros, rlg_csv_count, &k, err);
	im->file = NULL;
	return rc;
}

static int rlg_from_candump(struct imp *im, struct assembler *a, struct decoder *d,
			    const char *path, struct dl_err *err)
{
	struct cd_reader *r = cd_open(path, err);
	struct dec_result *res = dl_malloc(sizeof(*res));
	int rc = r ? 0 : err->code;
	im->file = path;
	while (!rc) {
		struct cd_frame f;
		int k = imp_read_frame(im, r, &f, err);
		if (k <= 0) {
			rc = k;
			break;
		}
		if (dec_frame(d, &f, res) == DEC_RLG) {
			enum rf_frame_cause cause;
			rc = asm_put(a, res, &cause, err);
			if (!rc && cause != RF_FRAMES_STORED)
				rc = imp_reject(im, cause, 1, cd_line(r), "RLG frame",
						cd_line_text(r), true, err);
			else if (!rc)
				im->st->frames[cause]++;
		} else {
			rc = imp_reject(im, RF_FRAMES_UNKNOWN_ID, 1, cd_line(r), "not an RLG frame",
					cd_line_text(r), false, err);
		}
	}
	free(res);
	cd_close(r);
	im->file = NULL;
	return rc;
}

/* ------------------------------------------------------------ import */

/* What the sample loop finds besides plain samples: NaN (no value: a gap
 * of the channel's point, since gap records are per point) and values
 * beyond the 24-bit range (clipped and counted). */
struct audio_scan {
	int64_t gap_start[CHT_MAX_POINTS + 1]; /* open gap per point, or -1 */
	int64_t first_clip_frame;
	int first_clip_channel;
	double first_clip_value;
};

#define MAX_COUNT 8388607.0

/* One file sample (normalised to +-1.0) as counts; *nan / *clip report
 * a missing or out-of-range value.  Exactly full scale (+1.0, one LSB
 * above the 24-bit maximum) saturates without being counted. */
static int32_t to_count(double x, double scale, bool *nan, bool *clip)
{
	double v = nearbyint(x * scale);
	*nan = isnan(v);
	*clip = !*nan && (v > MAX_COUNT + 1 || v < -MAX_COUNT - 1);
	if (*nan)
		return RF_MISSING;
	return (int32_t)(v > MAX_COUNT ? MAX_COUNT : v < -MAX_COUNT - 1 ? -MAX_COUNT - 1 : v);
}

/* Opens or closes the gap of point p at row r. */
static int track_gap(struct imp *im, struct audio_scan *sc, int p, bool missing, int64_t r,
		     struct dl_err *err)
{
	int64_t *g0 = &sc->gap_start[p];
	if (missing && *g0 < 0)
		*g0 = r;
	if (missing || *g0 < 0)
		return 0;
	struct rf_gap gap = { p, *g0, r - *g0 };
	im->st->gaps++;
	im->st->missing += gap.count;
	*g0 = -1;
	return rf_record_gap(im->w, &gap, err);
}

/* Converts n file frames into table rows, the NaN rows of a point made
 * missing as a whole and recorded as gaps from row `row0` on. */
static int convert_block(struct imp *im, struct audio_scan *sc, const double *buf, int nfc,
			 sf_count_t n, const double *scale, int64_t row0, int32_t *rows,
			 struct dl_err *err)
{
	const struct chantab *t = im->o->t;
	int nch = t->n_channels, rc = 0;
	for (sf_count_t i = 0; i < n && !rc; i++) {
		bool gap[CHT_MAX_POINTS + 1] = { false };
		int32_t *row = rows + i * nch;
		for (int c = 0; c < nch; c++) {
			const struct cht_channel *ch = &t->ch[c];
			double x = buf[i * nfc + ch->audio_channel - 1];
			bool nan, clip;
			row[c] = to_count(x, scale[c], &nan, &clip);
			gap[ch->point] |= nan;
			im->st->nan_samples += nan;
			if (clip && !im->st->clipped++) {
				sc->first_clip_frame = row0 + i + 1;
				sc->first_clip_channel = ch->audio_channel;
				sc->first_clip_value = x;
			}
		}
		for (int c = 0; c < nch; c++)
			if (gap[t->ch[c].point])
				row[c] = RF_MISSING;
		for (int p = 1; p <= t->n_points && !rc; p++)
			rc = track_gap(im, sc, p, gap[p], row0 + i, err);
	}
	return rc;
}

/* Clipping goes into /quality/rejects (one record with the count) as
 * well as a warning, so the run says what was done to its samples. */
static int record_clipping(struct imp *im, const struct audio_scan *sc, double full_scale,
			   struct dl_err *err)
{
	struct import_stats *st = im->st;
	if (!st->clipped)
		return 0;
	char fs[48] = "";
	if (full_scale > 0)
		snprintf(fs, sizeof(fs), " at --full-scale %g V", full_scale);
	snprintf(
		st->clip_text, sizeof(st->clip_text),
		"%lld samples beyond the 24-bit range clipped%s (first: frame %lld, file channel %d, value %g)",
		(long long)st->clipped, fs, (long long)sc->first_clip_frame, sc->first_clip_channel,
		sc->first_clip_value);
	if (im->o->strict)
		return dl_fail(err, DL_EINVAL, "%s: %s (--strict)", im->o->source, st->clip_text);
	struct rf_reject r = { .record = sc->first_clip_frame };
	dl_strlcpy(r.cause, "clipped", sizeof(r.cause));
	dl_strlcpy(r.text, st->clip_text, sizeof(r.text));
	return rf_record_reject(im->w, &r, err);
}

static int read_samples(struct imp *im, SNDFILE *sf, const SF_INFO *fi, double full_scale,
			struct dl_err *err)
{
	const struct chantab *t = im->o->t;
	int nfc = fi->channels;
	double *buf = dl_malloc((size_t)AUDIO_BLOCK * (size_t)nfc * sizeof(double));
	int32_t *rows = dl_malloc((size_t)AUDIO_BLOCK * (size_t)t->n_channels * sizeof(int32_t));
	double scale[CHT_MAX_CHANNELS];
	struct audio_scan sc = { .first_clip_frame = 0 };
	int rc = 0;
	for (int p = 0; p <= CHT_MAX_POINTS; p++)
		sc.gap_start[p] = -1;
	for (int c = 0; c < t->n_channels; c++)
		scale[c] = (full_scale > 0 ? full_scale / t->ch[c].full_scale_V : 1.0) *
			   FULL_COUNTS;
	dl_progress_begin(im->o->progress, "import", (uint64_t)fi->frames);
	int64_t done = 0;
	for (;;) {
		sf_count_t n = sf_readf_double(sf, buf, AUDIO_BLOCK);
		if (n <= 0)
			break;
		if ((rc = convert_block(im, &sc, buf, nfc, n, scale, done, rows, err)) ||
		    (rc = rf_append_accel(im->w, rows, (size_t)n, err)))
			break;
		done += n;
		dl_progress_update(im->o->progress, (uint64_t)done);
	}
	dl_progress_end(im->o->progress);
	for (int p = 1; p <= t->n_points && !rc; p++)
		rc = track_gap(im, &sc, p, false, done, err);
	if (!rc && sf_error(sf))
		rc = dl_fail(err, DL_EINVAL, "%s: %s after %lld sample frames", im->o->source,
			     sf_strerror(sf), (long long)done);
	if (!rc && !done)
		rc = dl_fail(err, DL_EINVAL, "%s: the file holds no sample frames", im->o->source);
	if (!rc)
		rc = record_clipping(im, &sc, full_scale, err);
	if (!rc)
		im->st->truncated = done < fi->frames ? fi->frames - done
						      : audiofile_truncated_frames(sf, fi);
	free(buf);
	free(rows);
	return rc;
}

int import_audio(const struct import_opts *o, struct import_stats *st, struct dl_err *err)
{
	SF_INFO fi = { 0 };
	struct imp im = { 0 };
	struct import_opts oo = *o;
	struct chantab *t = dl_malloc(sizeof(*t));
	struct decoder *d = NULL;
	struct assembler *a = NULL;
	struct stat sb;
	int rc;

	*t = *o->t;
	oo.t = t;
	SNDFILE *sf = sf_open(o->source, SFM_READ, &fi);
	if (!sf) {
		rc = dl_fail(err, DL_EINVAL, "%s: cannot read as an audio file: %s", o->source,
			     sf_strerror(NULL));
		goto out;
	}
	int need = cht_audio_channels(t);
	if (fi.channels < need) {
		rc = dl_fail(
			err, DL_EINVAL,
			"%s: the file has %d channels, the channel table needs %d (audio_channel up to %d)",
			o->source, fi.channels, need, need);
		goto out;
	}
	if ((rc = audiofile_check_header(o->source, &fi, err)))
		goto out;
	double table_rate = t->sample_rate_Hz;
	t->sample_rate_Hz = fi.samplerate;
	sf_command(sf, SFC_SET_NORM_DOUBLE, NULL, SF_TRUE);
	if (o->rlg_file && !rlgcsv_named(o->rlg_file) && !(d = dec_create(o->db, o->t, err))) {
		rc = err->code;
		goto out;
	}
	int64_t start = 0;
	if (!stat(o->source, &sb))
		start = (int64_t)sb.st_mtime * 1000000000LL -
			llround((double)fi.frames / fi.samplerate * 1e9);
	if ((rc = imp_begin(&im, &oo, "audio", start, st, err)))
		goto out;
	st->extra_channels = fi.channels - need;
	if (table_rate != fi.samplerate) {
		st->table_rate_Hz = table_rate;
		st->file_rate_Hz = fi.samplerate;
		if (o->strict) {
			rc = dl_fail(
				err, DL_EINVAL,
				"%s: the file's sample rate %d S/s is not the channel table's %g S/s (%s) (--strict)",
				o->source, fi.samplerate, table_rate, o->t->path);
			goto out;
		}
	}
	if ((rc = read_samples(&im, sf, &fi, o->audio_full_scale_V, err)))
		goto out;
	if (o->strict && (st->extra_channels || st->truncated || (!o->rlg_file && t->n_gyros))) {
		rc = dl_fail(err, DL_EINVAL, "%s: %s (--strict)", o->source,
			     st->truncated ? "the file is shorter than its header says"
			     : st->extra_channels
				     ? "the file has channels the channel table does not use"
				     : "no RLG data (--rlg FILE)");
		goto out;
	}
	if (o->rlg_file) {
		a = asm_create(im.w, t, d, &o->asm_opts);
		rc = d ? rlg_from_candump(&im, a, d, o->rlg_file, err)
		       : rlg_from_csv(&im, a, o->rlg_file, err);
		if (rc)
			goto out;
	} else if (t->n_gyros) {
		struct rf_event ev = {
			0, "note", "no RLG data in the source (audio file without a side file)"
		};
		st->no_rlg = true;
		rf_set_expected(im.w, rf_accel_rows(im.w),
				(int64_t)floor(rf_accel_rows(im.w) / t->sample_rate_Hz *
					       t->rlg_rate_Hz));
		if ((rc = rf_record_event(im.w, &ev, err)))
			goto out;
	}
	rc = imp_end(&im, a, err);
out:
	rf_abort(im.w);
	asm_destroy(a);
	dec_destroy(d);
	if (sf)
		sf_close(sf);
	free(t);
	return rc;
}

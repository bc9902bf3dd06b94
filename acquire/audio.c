/*
 * audio.c - multichannel audio files through libsndfile: the importer
 * (file channels -> channel-table channels, volts -> counts through the
 * documented full-scale setting, RLG data from a side file) and the
 * writer `ditherlab synth --audio` uses.  Samples are read normalised to
 * +-1.0 as doubles, which is exact for 16- and 24-bit integer files.
 */
#include "audio.h"
#include "import_priv.h"
#include "../common/outfile.h"
#include "../common/progress.h"
#include "../formats/candump.h"

#include <errno.h>
#include <math.h>
#include <sndfile.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#define AUDIO_BLOCK 4096
#define FULL_COUNTS 8388608.0    /* 2^23: full scale of the 24-bit ADC */
#define FLAC_MAX_CHANNELS 8      /* the FLAC format's limit */

static bool ends_with(const char *s, const char *ext)
{
	size_t n = strlen(s), k = strlen(ext);
	return n > k && !strcasecmp(s + n - k, ext);
}

/* Highest audio_channel of the table: the file must have that many. */
static int channels_needed(const struct chantab *t)
{
	int n = 0;
	for (int i = 0; i < t->n_channels; i++)
		if (t->ch[i].audio_channel > n)
			n = t->ch[i].audio_channel;
	return n;
}

/* ------------------------------------------------------------ RLG side file */

/* "second,g1,g2,..." then one line per second; an empty field = missing. */
static int rlg_from_csv(struct imp *im, struct assembler *a, const char *path,
			struct dl_err *err)
{
	const struct chantab *t = im->o->t;
	FILE *f = fopen(path, "r");
	char line[4096];
	int64_t ln = 0, rows = 0;
	int rc = 0;
	if (!f)
		return dl_fail(err, DL_EIO, "cannot open '%s': %s", path, strerror(errno));
	im->file = path;
	while (!rc && fgets(line, sizeof(line), f)) {
		ln++;
		line[strcspn(line, "\r\n")] = 0;
		if (!line[0] || line[0] == '#')
			continue;
		if (ln == 1 || !strncmp(line, "second", 6)) {
			int fields = 1;
			for (char *p = line; *p; p++)
				fields += *p == ',';
			if (strncmp(line, "second", 6) || fields != 1 + t->n_gyros)
				rc = dl_fail(err, DL_EINVAL, "%s:%lld: header must be 'second' and %d gyro columns",
					     path, (long long)ln, t->n_gyros);
			continue;
		}
		char *p = line, *end;
		struct dec_result r = { .kind = DEC_RLG };
		long long sec = strtoll(p, &end, 10);
		if (end == p || *end != ',' || sec < 0) {
			rc = dl_fail(err, DL_EINVAL, "%s:%lld: expected 'SECOND,COUNTS,...'", path, (long long)ln);
			break;
		}
		r.first = sec;
		rows++;
		p = end + 1;
		for (int g = 0; g < t->n_gyros && !rc; g++) {
			if (*p == ',' || !*p) {          /* missing */
				p += *p == ',';
				continue;
			}
			long long v = strtoll(p, &end, 10);
			if (end == p || (*end && *end != ',') || v < INT32_MIN || v > INT32_MAX) {
				rc = dl_fail(err, DL_EINVAL, "%s:%lld: gyro %d: bad count", path, (long long)ln, g + 1);
				break;
			}
			r.gyro = g;
			r.angle = (int32_t)v;
			enum rf_frame_cause cause;
			rc = asm_put(a, &r, &cause, err);
			if (!rc && cause != RF_FRAMES_STORED)
				rc = imp_reject(im, cause, 1, ln, "RLG second repeated or out of order",
						line, true, err);
			p = *end ? end + 1 : end;
		}
	}
	fclose(f);
	if (!rc && !rows)
		rc = dl_fail(err, DL_EINVAL, "%s: no RLG data: %lld line(s), no 'SECOND,COUNTS,...' row", path,
			     (long long)ln);
	im->file = NULL;
	return rc;
}

static int rlg_from_candump(struct imp *im, struct assembler *a,
			    struct decoder *d, const char *path,
			    struct dl_err *err)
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
			rc = imp_reject(im, RF_FRAMES_UNKNOWN_ID, 1, cd_line(r),
					"not an RLG frame", cd_line_text(r), false, err);
		}
	}
	free(res);
	cd_close(r);
	im->file = NULL;
	return rc;
}

/* ------------------------------------------------------------ import */

/* Sample frames a header announces but the file lacks.  libsndfile
 * silently shortens such files; its log says "data : N (should be M)". */
/* Bytes per sample of an uncompressed container's subtype, 0 for the
 * others (FLAC, Ogg, ... say PCM_24 of what they decode to). */
static int sample_bytes(int format)
{
	static const int plain[] = { SF_FORMAT_WAV, SF_FORMAT_WAVEX, SF_FORMAT_RF64,
				     SF_FORMAT_W64, SF_FORMAT_AIFF, SF_FORMAT_CAF };
	bool uncompressed = false;
	for (size_t i = 0; i < sizeof(plain) / sizeof(plain[0]); i++)
		uncompressed |= (format & SF_FORMAT_TYPEMASK) == plain[i];
	if (!uncompressed)
		return 0;
	static const struct { int sub, bytes; } width[] = {
		{ SF_FORMAT_PCM_S8, 1 }, { SF_FORMAT_PCM_U8, 1 }, { SF_FORMAT_PCM_16, 2 },
		{ SF_FORMAT_PCM_24, 3 }, { SF_FORMAT_PCM_32, 4 }, { SF_FORMAT_FLOAT, 4 },
		{ SF_FORMAT_DOUBLE, 8 },
	};
	for (size_t i = 0; i < sizeof(width) / sizeof(width[0]); i++)
		if ((format & SF_FORMAT_SUBMASK) == width[i].sub)
			return width[i].bytes;
	return 0;
}

static int64_t truncated_frames(SNDFILE *sf, const SF_INFO *fi)
{
	char log[8192] = "";
	sf_command(sf, SFC_GET_LOG_INFO, log, sizeof(log));
	for (char *p = log; (p = strstr(p, "\ndata")); p++) {
		long long n, m;
		char *q = strchr(p, ':');
		if (!q || sscanf(q, ": %lld (should be %lld)", &n, &m) != 2 || n <= m)
			continue;
		int bytes = sample_bytes(fi->format);
		if (!bytes)
			return 1;
		int64_t announced = n / ((int64_t)bytes * fi->channels);
		return announced > fi->frames ? announced - fi->frames : 1;
	}
	return 0;
}

/* What the sample loop finds besides plain samples: NaN (no value: a gap
 * of the channel's point, since gap records are per point) and values
 * beyond the 24-bit range (clipped and counted). */
struct audio_scan {
	int64_t gap_start[CHT_MAX_POINTS + 1];   /* open gap per point, or -1 */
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
static int track_gap(struct imp *im, struct audio_scan *sc, int p, bool missing,
		     int64_t r, struct dl_err *err)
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
static int convert_block(struct imp *im, struct audio_scan *sc, const double *buf,
			 int nfc, sf_count_t n, const double *scale, int64_t row0,
			 int32_t *rows, struct dl_err *err)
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
static int record_clipping(struct imp *im, const struct audio_scan *sc,
			   double full_scale, struct dl_err *err)
{
	struct import_stats *st = im->st;
	if (!st->clipped)
		return 0;
	char fs[48] = "";
	if (full_scale > 0)
		snprintf(fs, sizeof(fs), " at --full-scale %g V", full_scale);
	snprintf(st->clip_text, sizeof(st->clip_text),
		 "%lld samples beyond the 24-bit range clipped%s (first: frame %lld, file channel %d, value %g)",
		 (long long)st->clipped, fs, (long long)sc->first_clip_frame,
		 sc->first_clip_channel, sc->first_clip_value);
	if (im->o->strict)
		return dl_fail(err, DL_EINVAL, "%s: %s (--strict)", im->o->source, st->clip_text);
	struct rf_reject r = { .record = sc->first_clip_frame };
	dl_strlcpy(r.cause, "clipped", sizeof(r.cause));
	dl_strlcpy(r.text, st->clip_text, sizeof(r.text));
	return rf_record_reject(im->w, &r, err);
}

static int read_samples(struct imp *im, SNDFILE *sf, const SF_INFO *fi,
			double full_scale, struct dl_err *err)
{
	const struct chantab *t = im->o->t;
	int nfc = fi->channels;
	double *buf = dl_malloc((size_t)AUDIO_BLOCK * (size_t)nfc * sizeof(double));
	int32_t *rows = dl_malloc((size_t)AUDIO_BLOCK * (size_t)t->n_channels * sizeof(int32_t));
	double scale[CHT_MAX_CHANNELS];
	struct audio_scan sc = { .first_clip_frame = 0 };
	struct progress pr;
	int rc = 0;
	for (int p = 0; p <= CHT_MAX_POINTS; p++)
		sc.gap_start[p] = -1;
	for (int c = 0; c < t->n_channels; c++)
		scale[c] = (full_scale > 0 ? full_scale / t->ch[c].full_scale_V : 1.0) * FULL_COUNTS;
	progress_start(&pr, "import", (uint64_t)fi->frames, im->o->quiet);
	int64_t done = 0;
	for (;;) {
		sf_count_t n = sf_readf_double(sf, buf, AUDIO_BLOCK);
		if (n <= 0)
			break;
		if ((rc = convert_block(im, &sc, buf, nfc, n, scale, done, rows, err)) ||
		    (rc = rf_append_accel(im->w, rows, (size_t)n, err)))
			break;
		done += n;
		progress_update(&pr, (uint64_t)done);
	}
	progress_finish(&pr);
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
						      : truncated_frames(sf, fi);
	free(buf);
	free(rows);
	return rc;
}

/* Sizes taken from the header, bounded before anything is allocated
 * from them: a rate within the schema's (the channel table's) limit, a
 * frame count the file can hold, at least one frame. */
static int check_header(const struct import_opts *o, const SF_INFO *fi,
			struct dl_err *err)
{
	struct stat sb;
	if (fi->samplerate <= 0 || fi->samplerate > CHT_MAX_RATE_HZ)
		return dl_fail(err, DL_EINVAL, "%s: the header's sample rate %d S/s is out of range (0, %g]",
			       o->source, fi->samplerate, CHT_MAX_RATE_HZ);
	if (fi->frames <= 0)
		return dl_fail(err, DL_EINVAL, "%s: the file holds no sample frames", o->source);
	int bytes = sample_bytes(fi->format);
	if (bytes && !stat(o->source, &sb) &&
	    fi->frames > sb.st_size / bytes / fi->channels)
		return dl_fail(err, DL_EINVAL, "%s: the header claims %lld sample frames of %d channels, more than its %lld bytes hold",
			       o->source, (long long)fi->frames, fi->channels, (long long)sb.st_size);
	if ((double)fi->frames / fi->samplerate > (double)DL_TIME_MAX_S)
		return dl_fail(err, DL_EINVAL, "%s: the header claims %lld sample frames at %d S/s, a run of more than %lld s",
			       o->source, (long long)fi->frames, fi->samplerate, DL_TIME_MAX_S);
	return 0;
}

int import_audio(const struct import_opts *o, struct import_stats *st,
		 struct dl_err *err)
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
	int need = channels_needed(t);
	if (fi.channels < need) {
		rc = dl_fail(err, DL_EINVAL, "%s: the file has %d channels, the channel table needs %d (audio_channel up to %d)",
			     o->source, fi.channels, need, need);
		goto out;
	}
	if ((rc = check_header(o, &fi, err)))
		goto out;
	double table_rate = t->sample_rate_Hz;
	t->sample_rate_Hz = fi.samplerate;
	sf_command(sf, SFC_SET_NORM_DOUBLE, NULL, SF_TRUE);
	if (o->rlg_file && !ends_with(o->rlg_file, ".csv") &&
	    !(d = dec_create(o->db, o->t, err))) {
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
			rc = dl_fail(err, DL_EINVAL, "%s: the file's sample rate %d S/s is not the channel table's %g S/s (%s) (--strict)",
				     o->source, fi.samplerate, table_rate, o->t->path);
			goto out;
		}
	}
	if ((rc = read_samples(&im, sf, &fi, o->audio_full_scale_V, err)))
		goto out;
	if (o->strict && (st->extra_channels || st->truncated || (!o->rlg_file && t->n_gyros))) {
		rc = dl_fail(err, DL_EINVAL, "%s: %s (--strict)", o->source,
			     st->truncated ? "the file is shorter than its header says"
			     : st->extra_channels ? "the file has channels the channel table does not use"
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
		struct rf_event ev = { 0, "note", "no RLG data in the source (audio file without a side file)" };
		st->no_rlg = true;
		rf_set_expected(im.w, rf_accel_rows(im.w),
				(int64_t)floor(rf_accel_rows(im.w) / t->sample_rate_Hz * t->rlg_rate_Hz));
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

/* ------------------------------------------------------------ writer */

static int audio_format(const char *path, int channels)
{
	if (ends_with(path, ".rf64"))
		return SF_FORMAT_RF64 | SF_FORMAT_PCM_24;
	if (ends_with(path, ".w64"))
		return SF_FORMAT_W64 | SF_FORMAT_PCM_24;
	if (ends_with(path, ".flac"))
		return SF_FORMAT_FLAC | SF_FORMAT_PCM_24;
	if (ends_with(path, ".caf"))
		return SF_FORMAT_CAF | SF_FORMAT_PCM_24;
	if (ends_with(path, ".wav"))
		return (channels > 2 ? SF_FORMAT_WAVEX : SF_FORMAT_WAV) | SF_FORMAT_PCM_24;
	return 0;
}

int audio_check_writable(const char *path, const struct chantab *t,
			 struct dl_err *err)
{
	int nfc = channels_needed(t), format = audio_format(path, nfc);
	if (!format)
		return dl_fail(err, DL_EUSAGE, "%s: unknown audio extension (.wav .rf64 .w64 .caf .flac)", path);
	if ((format & SF_FORMAT_TYPEMASK) == SF_FORMAT_FLAC && nfc > FLAC_MAX_CHANNELS)
		return dl_fail(err, DL_EINVAL, "%s: FLAC holds at most %d channels, the channel table needs %d (audio_channel up to %d); use .wav, .w64 or .caf",
			       path, FLAC_MAX_CHANNELS, nfc, nfc);
	return 0;
}

int audio_write_synth(struct synth *s, const struct chantab *t,
		      const char *path, bool force, int64_t *missing,
		      struct dl_err *err)
{
	struct outfile of = { .active = false };
	SF_INFO fi = { 0 };
	int nfc = channels_needed(t);
	int rc = outfile_begin(&of, path, force, err);
	if (rc)
		return rc;
	fi.channels = nfc;
	fi.samplerate = (int)llround(synth_sample_rate(s));
	fi.format = audio_format(path, nfc);
	if ((rc = audio_check_writable(path, t, err))) {
		outfile_abort(&of);
		return rc;
	}
	int fd = outfile_open_fd(&of);
	SNDFILE *sf = fd < 0 ? NULL : sf_open_fd(fd, SFM_WRITE, &fi, SF_TRUE);
	if (!sf && fd >= 0)
		close(fd);
	if (!sf) {
		outfile_abort(&of);
		return dl_fail(err, DL_EINVAL, "%s: cannot write this format with %d channels at %d S/s: %s",
			       path, nfc, fi.samplerate, sf_strerror(NULL));
	}
	int32_t *rows = dl_malloc((size_t)AUDIO_BLOCK * (size_t)t->n_channels * sizeof(int32_t));
	int *out = dl_calloc((size_t)AUDIO_BLOCK * (size_t)nfc, sizeof(int));
	size_t n;
	*missing = 0;
	while (!rc && (n = synth_accel_block(s, AUDIO_BLOCK, rows)) > 0) {
		for (size_t i = 0; i < n; i++)
			for (int c = 0; c < t->n_channels; c++) {
				int32_t v = rows[i * t->n_channels + c];
				if (v == RF_MISSING)
					(*missing)++, v = 0;
				if (v > 8388607)
					v = 8388607;
				if (v < -8388608)
					v = -8388608;
				/* libsndfile's int is left-justified 32-bit */
				out[i * nfc + t->ch[c].audio_channel - 1] = (int)((uint32_t)v << 8);
			}
		if (sf_writef_int(sf, out, (sf_count_t)n) != (sf_count_t)n)
			rc = dl_fail(err, DL_EIO, "%s: write failed: %s", path, sf_strerror(sf));
	}
	free(rows);
	free(out);
	if (sf_close(sf) && !rc)
		rc = dl_fail(err, DL_EIO, "%s: close failed", path);
	if (rc) {
		outfile_abort(&of);
		return rc;
	}
	return outfile_commit(&of, err);
}

int audio_write_rlg_csv(struct synth *s, const struct chantab *t,
			const char *path, bool force, struct dl_err *err)
{
	struct outfile of = { .active = false };
	int64_t ns = synth_total_seconds(s);
	int ng = t->n_gyros;
	FILE *f = outfile_open_stream(&of, path, force, err);
	if (!f)
		return err->code;
	int32_t *counts = dl_malloc((size_t)(ns * ng + 1) * sizeof(int32_t));
	uint8_t *valid = dl_malloc((size_t)(ns * ng + 1));
	int rc = synth_rlg(s, counts, valid, err);
	if (rc)
		goto out;
	fprintf(f, "second");
	for (int g = 0; g < ng; g++)
		fprintf(f, ",%s", t->gyro[g].name);
	fprintf(f, "\n");
	for (int64_t i = 0; i < ns; i++) {
		fprintf(f, "%lld", (long long)i);
		for (int g = 0; g < ng; g++)
			if (valid[i * ng + g])
				fprintf(f, ",%d", counts[i * ng + g]);
			else
				fprintf(f, ",");
		fprintf(f, "\n");
	}
out:
	free(counts);
	free(valid);
	return outfile_close_stream(&of, f, rc, err);
}

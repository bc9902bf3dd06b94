/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * audiowrite.c - synthetic runs as multichannel audio files through
 * libsndfile (sim/audiowrite.h), and the RLG CSV side file
 * (formats/rlgcsv.h) beside them.  Both are written through an outfile,
 * so a failed write leaves nothing under the final name.
 */
#include "audiowrite.h"
#include "../common/outfile.h"

#include <errno.h>
#include <math.h>
#include <sndfile.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#define AUDIO_BLOCK 4096
#define FLAC_MAX_CHANNELS 8 /* the FLAC format's limit */

static bool ends_with(const char *s, const char *ext)
{
	size_t n = strlen(s), k = strlen(ext);
	return n > k && !strcasecmp(s + n - k, ext);
}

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

int audiowrite_check(const char *path, const struct chantab *t, struct dl_err *err)
{
	int nfc = cht_audio_channels(t), format = audio_format(path, nfc);
	if (!format)
		return dl_fail(err, DL_EUSAGE,
			       "%s: unknown audio extension (.wav .rf64 .w64 .caf .flac)", path);
	if ((format & SF_FORMAT_TYPEMASK) == SF_FORMAT_FLAC && nfc > FLAC_MAX_CHANNELS)
		return dl_fail(
			err, DL_EINVAL,
			"%s: FLAC holds at most %d channels, the channel table needs %d (audio_channel up to %d); use .wav, .w64 or .caf",
			path, FLAC_MAX_CHANNELS, nfc, nfc);
	return 0;
}

int audiowrite_synth(struct synth *s, const struct chantab *t, const char *path, bool force,
		     int64_t *missing, struct dl_err *err)
{
	struct outfile of = { .active = false };
	SF_INFO fi = { 0 };
	int nfc = cht_audio_channels(t);
	int rc = outfile_begin(&of, path, force, err);
	if (rc)
		return rc;
	fi.channels = nfc;
	fi.samplerate = (int)llround(synth_sample_rate(s));
	fi.format = audio_format(path, nfc);
	if ((rc = audiowrite_check(path, t, err))) {
		outfile_abort(&of);
		return rc;
	}
	int fd = outfile_open_fd(&of);
	SNDFILE *sf = fd < 0 ? NULL : sf_open_fd(fd, SFM_WRITE, &fi, SF_TRUE);
	if (!sf && fd >= 0)
		close(fd);
	if (!sf) {
		outfile_abort(&of);
		return dl_fail(err, DL_EINVAL,
			       "%s: cannot write this format with %d channels at %d S/s: %s", path,
			       nfc, fi.samplerate, sf_strerror(NULL));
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

int audiowrite_rlg_csv(struct synth *s, const struct chantab *t, const char *path, bool force,
		       struct dl_err *err)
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

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * audiofile.c - bounds on an audio header (formats/audiofile.h).  The
 * frame size of an uncompressed container's subtype turns a byte count
 * into frames; compressed containers (FLAC, Ogg, ...) say PCM_24 of what
 * they decode to, so for them only libsndfile's own checks apply.
 */
#include "audiofile.h"
#include "chantab.h"

#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* Bytes per sample of an uncompressed container's subtype, 0 for the
 * others (FLAC, Ogg, ... say PCM_24 of what they decode to). */
static int sample_bytes(int format)
{
	static const int plain[] = { SF_FORMAT_WAV, SF_FORMAT_WAVEX, SF_FORMAT_RF64,
				     SF_FORMAT_W64, SF_FORMAT_AIFF,  SF_FORMAT_CAF };
	bool uncompressed = false;
	for (size_t i = 0; i < sizeof(plain) / sizeof(plain[0]); i++)
		uncompressed |= (format & SF_FORMAT_TYPEMASK) == plain[i];
	if (!uncompressed)
		return 0;
	static const struct {
		int sub, bytes;
	} width[] = {
		{ SF_FORMAT_PCM_S8, 1 }, { SF_FORMAT_PCM_U8, 1 }, { SF_FORMAT_PCM_16, 2 },
		{ SF_FORMAT_PCM_24, 3 }, { SF_FORMAT_PCM_32, 4 }, { SF_FORMAT_FLOAT, 4 },
		{ SF_FORMAT_DOUBLE, 8 },
	};
	for (size_t i = 0; i < sizeof(width) / sizeof(width[0]); i++)
		if ((format & SF_FORMAT_SUBMASK) == width[i].sub)
			return width[i].bytes;
	return 0;
}

int64_t audiofile_truncated_frames(SNDFILE *sf, const SF_INFO *fi)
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

/* Sizes taken from the header, bounded before anything is allocated
 * from them: a rate within the schema's (the channel table's) limit, a
 * frame count the file can hold, at least one frame. */
int audiofile_check_header(const char *path, const SF_INFO *fi, struct dl_err *err)
{
	struct stat sb;
	if (fi->samplerate <= 0 || fi->samplerate > CHT_MAX_RATE_HZ)
		return dl_fail(err, DL_EINVAL,
			       "%s: the header's sample rate %d S/s is out of range (0, %g]", path,
			       fi->samplerate, CHT_MAX_RATE_HZ);
	if (fi->frames <= 0)
		return dl_fail(err, DL_EINVAL, "%s: the file holds no sample frames", path);
	int bytes = sample_bytes(fi->format);
	if (bytes && !stat(path, &sb) && fi->frames > sb.st_size / bytes / fi->channels)
		return dl_fail(
			err, DL_EINVAL,
			"%s: the header claims %lld sample frames of %d channels, more than its %lld bytes hold",
			path, (long long)fi->frames, fi->channels, (long long)sb.st_size);
	if ((double)fi->frames / fi->samplerate > (double)DL_TIME_MAX_S)
		return dl_fail(
			err, DL_EINVAL,
			"%s: the header claims %lld sample frames at %d S/s, a run of more than %lld s",
			path, (long long)fi->frames, fi->samplerate, DL_TIME_MAX_S);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * audio_fuzz.c - libFuzzer target for audio files: the input is the file.
 * libsndfile parses the container; the header's bounds
 * (formats/audiofile.c: rate, frame count against the bytes really there,
 * run length) are driven directly, the samples read to the end and the
 * truncation check run; a file that passes then goes through the whole
 * import (acquire/audio.c: channel count, sample conversion, run file).
 * libsndfile opens files by path, so the input is written to a
 * memory-backed scratch file; the run file goes beside it.
 */
#include "fuzzutil.h"
#include "../../formats/audiofile.h"

/* Whether the header passed the bounds (the samples were then read). */
static bool read_header(const char *path)
{
	struct dl_err err = DL_ERR_INIT;
	SF_INFO fi = { 0 };
	SNDFILE *sf = sf_open(path, SFM_READ, &fi);
	double buf[4096];
	bool ok;

	if (!sf)
		return false;
	ok = audiofile_check_header(path, &fi, &err) == 0;
	if (ok && fi.channels <= 64) {
		sf_count_t n, done = 0;
		while ((n = sf_readf_double(sf, buf, 4096 / fi.channels)) > 0)
			done += n;
		if (done > fi.frames || audiofile_truncated_frames(sf, &fi) < 0)
			abort();
	}
	sf_close(sf);
	return ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char in[256];

	if (!fuzz_file("in.wav", data, size, in, sizeof(in)))
		return 0;
	/* the import (slow: a run file each time) for what passes the header */
	if (read_header(in))
		fuzz_import_audio(in, NULL);
	unlink(in);
	return 0;
}

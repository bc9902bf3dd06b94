/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * rlgcsv_fuzz.c - libFuzzer target for the RLG side file of an audio
 * import (`acquire --from rec.wav --rlg rec-rlg.csv`): the input is the
 * CSV.  It goes first to the parser itself (formats/rlgcsv.c), whose
 * every count must be in range; a file the parser takes then goes through
 * the importer (acquire/audio.c) beside a small valid WAV made once, the
 * sample assembler and a run file (memory-backed scratch files).
 */
#include "fuzzutil.h"
#include "../../formats/rlgcsv.h"

#include <sndfile.h>

/* 3 channels at 256 S/s for 4 s, the table's rate and points. */
static const char *wav(void)
{
	static char path[256];
	SF_INFO fi = { .samplerate = 256,
		       .channels = 3,
		       .format = SF_FORMAT_WAV | SF_FORMAT_PCM_24 };
	static int frames[256 * 4 * 3];
	SNDFILE *sf;

	if (path[0])
		return path;
	fuzz_path("in.wav", path, sizeof(path));
	for (size_t i = 0; i < sizeof(frames) / sizeof(frames[0]); i++)
		frames[i] = (int)(i * 7919 % 65536) << 8;
	if (!(sf = sf_open(path, SFM_WRITE, &fi)) || sf_writef_int(sf, frames, 256 * 4) != 256 * 4)
		abort();
	sf_close(sf);
	return path;
}

/* What the parser promises of every count it passes on. */
static int check_count(void *user, int64_t second, int gyro, int32_t count, int64_t line,
		       const char *text, struct dl_err *err)
{
	if (second < 0 || gyro < 0 || gyro >= *(int *)user || line < 1 || !text)
		abort();
	return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct dl_err err = DL_ERR_INIT;
	int n_gyros = fuzz_table()->n_gyros;
	char csv[256];

	if (!fuzz_file("rlg.csv", data, size, csv, sizeof(csv)))
		return 0;
	/* the import (slow: a run file each time) for what the parser takes */
	if (rlgcsv_read(csv, n_gyros, check_count, &n_gyros, &err) == 0)
		fuzz_import_audio(wav(), csv);
	unlink(csv);
	return 0;
}

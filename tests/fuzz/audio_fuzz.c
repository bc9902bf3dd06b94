/*
 * audio_fuzz.c - libFuzzer target for the audio-file import path
 * (acquire/audio.c through libsndfile: header, channel count, rate, frame
 * count against the data really there, sample conversion, run file): the
 * input is the audio file.  libsndfile opens it by path, so it is written
 * to a memory-backed scratch file; the run file goes beside it.
 */
#include "fuzzutil.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char in[256];

	if (!fuzz_file("in.wav", data, size, in, sizeof(in)))
		return 0;
	fuzz_import_audio(in, NULL);
	unlink(in);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * rfchunk_fuzz.c - libFuzzer target for the run-file chunk decoder
 * (formats/rfchunks.h): the stored bytes of a chunk come from a file, so
 * any bytes must decode or be refused, never crash.  The first input byte
 * picks the filter mask and the layout; the rest is the chunk.
 */
#include "../../formats/rfchunks.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct rfc_layout l = { 16, 3, true, 1 };
	struct rfc_raw raw;
	int32_t rows[16 * 3 + 1];
	struct rfc_scratch scratch;

	if (size < 1)
		return 0;
	l.shuffle = data[0] & 4;
	l.deflate_index = l.shuffle ? 1 : 0;
	l.chunk_rows = 1 + (data[0] >> 4);
	memset(&raw, 0, sizeof(raw));
	raw.filter_mask = data[0] & 3;
	raw.size = size - 1;
	raw.buf = malloc(size);
	memcpy(raw.buf, data + 1, size - 1);
	if (rfc_scratch_init(&scratch, l.chunk_rows, l.channels) == 0)
		rfc_decode_layout(&l, &raw, rows, &scratch);
	rfc_scratch_release(&scratch);
	free(raw.buf);
	return 0;
}

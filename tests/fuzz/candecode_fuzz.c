/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * candecode_fuzz.c - libFuzzer target for the CAN frame decoder
 * (formats/candecode.c: dec_frame), the parser of every frame a capture
 * receives from the bus and an import reads from a log.  The decoder is
 * built once from the built-in DBC and a small channel table; the input is
 * a sequence of frames, each [selector, length, payload...]: the selector
 * picks a stream's or the gyro's ID (so payloads reach the signal
 * extraction and the index unwrapping), or a raw ID and flags from the
 * next bytes.  Every result must stay within what dec_result holds.
 */
#include "fuzzutil.h"
#include "../../formats/candecode.h"
#include "../../formats/dbc.h"

/* A fresh decoder (its index unwrapping starts anew with every input). */
static struct decoder *decoder(void)
{
	static struct dbc *db;
	struct dl_err err = DL_ERR_INIT;
	struct decoder *d;

	if (!db)
		db = dbc_parse(import_default_dbc, strlen(import_default_dbc), "built-in DBC",
			       &err);
	if (!db || !(d = dec_create(db, fuzz_table(), &err)))
		abort();
	return d;
}

/* The frame the next record of the input describes; false at the end. */
static bool next_frame(const uint8_t **p, const uint8_t *e, struct decoder *d, struct cd_frame *f)
{
	uint8_t sel, len;

	if (e - *p < 2)
		return false;
	sel = (*p)[0];
	len = (*p)[1] & 0x7f;
	*p += 2;
	memset(f, 0, sizeof(*f));
	switch (sel & 3) {
	case 0: f->id = dec_stream(d, (sel >> 2) % dec_n_streams(d))->msg->id; break;
	case 1: f->id = dec_gyro(d, 0) ? dec_gyro(d, 0)->msg->id : 0; break;
	default:
		if (e - *p < 4)
			return false;
		f->id = (uint32_t)(*p)[0] | (uint32_t)(*p)[1] << 8 | (uint32_t)(*p)[2] << 16 |
			(uint32_t)((*p)[3] & 0x1f) << 24;
		f->extended = sel & 4;
		f->rtr = sel & 8;
		f->error = (sel & 3) == 3 && (sel & 16);
		*p += 4;
	}
	f->len = len > 64 ? 64 : len;
	f->fd = f->len > 8 || (sel & 32);
	if ((size_t)(e - *p) < f->len)
		f->len = (uint8_t)(e - *p);
	memcpy(f->data, *p, f->len);
	*p += f->len;
	return true;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct dec_result r;
	struct decoder *d = decoder();
	const uint8_t *p = data, *e = data + size;
	struct cd_frame f;

	while (next_frame(&p, e, d, &f)) {
		switch (dec_frame(d, &f, &r)) {
		case DEC_ACCEL:
			if (r.stream < 0 || r.stream >= dec_n_streams(d))
				abort();
			break;
		case DEC_RLG:
			if (r.gyro < 0 || r.gyro >= fuzz_table()->n_gyros)
				abort();
			break;
		case DEC_MALFORMED:
			if (!memchr(r.why, 0, sizeof(r.why)))
				abort();
			break;
		default: break;
		}
	}
	dec_destroy(d);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * encode.c - synth rows -> CAN frames (through the decoder's mapping run
 * backwards, dec_encode_*) -> candump lines, in time order, through a
 * 1 MiB stdio buffer into a temporary file renamed on success.
 */
#include "encode.h"
#include "../formats/candecode.h"
#include "../common/outfile.h"
#include "../formats/candump.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int64_t gcd64(int64_t a, int64_t b)
{
	while (b) {
		int64_t t = a % b;
		a = b;
		b = t;
	}
	return a;
}

struct enc {
	FILE *f;
	struct decoder *d;
	const struct chantab *t;
	int64_t start_ns;
	double rate;
	const char *iface;
	struct enc_stats *st;
	int32_t *rlg_counts;
	uint8_t *rlg_valid;
	int64_t n_seconds, next_second;
};

static void put_frame(struct enc *e, struct cd_frame *f, int64_t ns)
{
	char line[CD_MAX_LINE];
	ns = (ns + 500) / 1000 * 1000; /* candump writes microseconds */
	f->ts_sec = ns / 1000000000LL;
	f->ts_nsec = (int32_t)(ns % 1000000000LL);
	f->ts_ns_digits = false;
	dl_strlcpy(f->iface, e->iface, sizeof(f->iface));
	size_t n = cd_format_line(line, sizeof(line), f);
	fwrite(line, 1, n, e->f);
	e->st->frames++;
}

/* Gyro data of every second complete by sample `row_end`. */
static void put_seconds(struct enc *e, int64_t row_end)
{
	double per_second = e->rate / e->t->rlg_rate_Hz;
	while (e->next_second < e->n_seconds &&
	       (double)(e->next_second + 1) * per_second <= (double)row_end + 1e-9) {
		int64_t k = e->next_second++;
		int64_t ns = e->start_ns + llround((double)(k + 1) / e->t->rlg_rate_Hz * 1e9);
		for (int g = 0; g < e->t->n_gyros; g++) {
			struct cd_frame f;
			if (!e->rlg_valid[k * e->t->n_gyros + g])
				continue;
			dec_encode_rlg(e->d, g, k, e->rlg_counts[k * e->t->n_gyros + g], &f);
			put_frame(e, &f, ns);
		}
	}
}

/* Frames of every stream whose block ends in rows [r0, r0 + n) of `rows`
 * (absolute row index r0). */
static void put_blocks(struct enc *e, const int32_t *rows, int64_t r0, int64_t n, int32_t *vals)
{
	int nch = e->t->n_channels;
	for (int64_t i = 0; i < n; i++) {
		int64_t end = r0 + i + 1;
		put_seconds(e, end);
		for (int s = 0; s < dec_n_streams(e->d); s++) {
			const struct dec_stream *st = dec_stream(e->d, s);
			if (end % st->n_samples)
				continue;
			int64_t first = end - st->n_samples;
			bool missing = false;
			for (int k = 0; k < st->n_samples; k++)
				for (int c = 0; c < st->n_ch; c++) {
					int32_t v = rows[(first - r0 + k) * nch + st->ch[c]];
					missing |= v == RF_MISSING;
					vals[k * st->n_ch + c] = v;
				}
			if (missing) {
				e->st->skipped_blocks++;
				continue;
			}
			struct cd_frame f;
			dec_encode_accel(e->d, s, first, 0, vals, &f);
			put_frame(e, &f, e->start_ns + llround((double)end / e->rate * 1e9));
		}
	}
}

int enc_write_candump(struct synth *s, const struct chantab *t, const struct dbc *db,
		      const char *path, const char *iface, int64_t start_unix_ns, bool force,
		      struct enc_stats *st, struct dl_err *err)
{
	struct enc e = { 0 };
	struct outfile of = { .active = false };
	char *vbuf = NULL;
	int32_t *rows = NULL, vals[DEC_MAX_VALUES];
	int rc;
	memset(st, 0, sizeof(*st));
	e.d = dec_create(db, t, err);
	if (!e.d)
		return err->code;
	if (!(e.f = outfile_open_stream(&of, path, force, err))) {
		rc = err->code;
		goto out;
	}
	e.t = t;
	e.st = st;
	e.iface = iface;
	e.start_ns = start_unix_ns;
	e.rate = synth_sample_rate(s);
	e.n_seconds = synth_total_seconds(s);
	e.rlg_counts = dl_malloc((size_t)(e.n_seconds * t->n_gyros + 1) * sizeof(int32_t));
	e.rlg_valid = dl_malloc((size_t)(e.n_seconds * t->n_gyros + 1));
	if ((rc = synth_rlg(s, e.rlg_counts, e.rlg_valid, err)))
		goto out;
	/* a block of rows that is a whole number of every stream's frames */
	int64_t lcm = 1;
	for (int i = 0; i < dec_n_streams(e.d); i++) {
		int64_t n = dec_stream(e.d, i)->n_samples;
		lcm = lcm / gcd64(lcm, n) * n;
	}
	int64_t block = lcm * ((4096 + lcm - 1) / lcm);
	rows = dl_malloc((size_t)(block * t->n_channels) * sizeof(int32_t));
	vbuf = dl_malloc(1 << 20);
	setvbuf(e.f, vbuf, _IOFBF, 1 << 20);
	int64_t r0 = 0;
	size_t n;
	while ((n = synth_accel_block(s, (size_t)block, rows)) > 0) {
		put_blocks(&e, rows, r0, (int64_t)n, vals);
		r0 += (int64_t)n;
	}
	st->trailing_rows = r0 % lcm;
	put_seconds(&e, r0);
out:
	if (e.f) /* before free(vbuf): the stream's buffer */
		rc = outfile_close_stream(&of, e.f, rc, err);
	free(vbuf);
	free(rows);
	free(e.rlg_counts);
	free(e.rlg_valid);
	dec_destroy(e.d);
	return rc;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyroseries_fuzz.c - libFuzzer target for the gyro series parsers of
 * outside input: the text/CSV parser (formats/gyrotext.c) and the .npy
 * parser (formats/npy.c) are driven directly, each column they return
 * checked against what they promise; then the same bytes go through the
 * series built from them (analyze/gyroseries.c), and whatever comes back
 * is run through the Allan and accuracy code too, so NAN/odd lengths
 * reach them.
 */
#include "../../analyze/gyroseries.h"
#include "../../analyze/allan.h"
#include "../../analyze/accuracy.h"
#include "../../formats/gyrotext.h"
#include "../../formats/npy.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

static void exercise(struct gyro_series *s, int n)
{
	for (int i = 0; i < n; i++) {
		struct dl_err err = DL_ERR_INIT;
		struct allan *a = allan_create(s[i].rate, s[i].n, s[i].tau0, &err);
		struct accuracy_result r;
		struct accuracy_opts o = { .window_s = 2 * s[i].tau0 };

		if (a) {
			size_t m[64], nm = allan_taus(ALLAN_TAUS_OCTAVE, a, m, 64), np;
			struct allan_point p[64];

			if (nm > 64)
				nm = 64;
			allan_compute(a, ALLAN_TOTDEV, m, nm, NULL, p, &np, &err);
			allan_compute(a, ALLAN_OHDEV, m, nm, NULL, p, &np, &err);
			allan_destroy(a);
		}
		accuracy_compute(s[i].rate, s[i].n, s[i].tau0, &o, &r, &err);
	}
}

/* The text parser alone: every value finite or NAN, the names set. */
static void text(const uint8_t *data, size_t size)
{
	struct gyrotext *t = malloc(sizeof(*t));
	struct dl_err err = DL_ERR_INIT;

	if (gyrotext_parse((const char *)data, size, "fuzz", t, &err) == 0) {
		if (t->ncols < 1 || t->ncols > GYROTEXT_MAX_COLS)
			abort();
		for (int c = 0; c < t->ncols; c++)
			for (size_t i = 0; i < t->n; i++)
				if (isinf(t->col[c][i]) || !t->names[c][0])
					abort();
	}
	gyrotext_release(t);
	free(t);
}

static int no_check(void *user, size_t r0, size_t nr, struct dl_err *err)
{
	return 0;
}

/* The .npy parser alone: a shape within the bytes, every value read. */
static void npy(const uint8_t *data, size_t size)
{
	struct npy_header h;
	struct npy_src src = { data, -1, size, "fuzz" };
	struct dl_err err = DL_ERR_INIT;
	double *col[4] = { NULL };

	if (npy_header_parse(data, size, size, "fuzz", 4, &h, &err))
		return;
	if (h.rows > (size - h.data_off) / h.cols / (size_t)h.size || h.rows > (1u << 24))
		abort();
	for (size_t c = 0; c < h.cols; c++)
		col[c] = malloc(h.rows * sizeof(double));
	npy_read_columns(&src, &h, col, no_check, NULL, &err);
	for (size_t c = 0; c < h.cols; c++)
		free(col[c]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct gyro_series *s;
	int n;
	struct dl_err err = DL_ERR_INIT;
	struct gyroseries_opts o = { .rate_Hz = 1 };

	text(data, size);
	npy(data, size);
	if (gyroseries_parse_text((const char *)data, size, "fuzz", &o, &s, &n, &err) == 0) {
		exercise(s, n);
		gyroseries_destroy(s, n);
	}
	if (gyroseries_parse_npy(data, size, "fuzz", &o, &s, &n, &err) == 0) {
		exercise(s, n);
		gyroseries_destroy(s, n);
	}
	return 0;
}

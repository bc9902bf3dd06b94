/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * assemble_test.c - the decoder's 32-bit index unwrapping and the
 * assembler's placement rules on hand-made frames (dry-run assembler, so
 * gap totals and causes are checked directly): row 0 is the smallest
 * index seen while the window fills, reordering inside the window is
 * free, a block behind the window is late if its rows were a gap and a
 * duplicate otherwise, a wild index jump is malformed; a stray far ahead
 * is an outlier, a real jump is followed.
 */
#include "../test.h"
#include "../../acquire/assemble.h"
#include "../../formats/candecode.h"
#include "../../acquire/import.h"

#include <stdlib.h>

struct fixture {
	struct chantab t;
	struct dbc *db;
	struct decoder *d;
};

static int setup(struct fixture *fx)
{
	char path[1024];
	struct dl_err err = DL_ERR_INIT;
	snprintf(path, sizeof(path), "%s/testdata/paper-imu.channels", test_srcdir());
	memset(fx, 0, sizeof(*fx));
	if (cht_load(&fx->t, path, &err) < 0)
		return -1;
	fx->db = dbc_parse(import_default_dbc, strlen(import_default_dbc), "dbc", &err);
	fx->d = fx->db ? dec_create(fx->db, &fx->t, &err) : NULL;
	return fx->d ? 0 : -1;
}

static void teardown(struct fixture *fx)
{
	dec_destroy(fx->d);
	dbc_destroy(fx->db);
	cht_release(&fx->t);
}

/* Decodes an encoded block of point p starting at `first` (mod 2^32). */
static void block(struct fixture *fx, int p, int64_t first, struct dec_result *r)
{
	int32_t vals[18];
	struct cd_frame f;
	for (int i = 0; i < 18; i++)
		vals[i] = (int32_t)(first % 1000) * 100 + i - 900;
	dec_encode_accel(fx->d, dec_stream_of_point(fx->d, p), first, 0, vals, &f);
	dec_frame(fx->d, &f, r);
}

TEST(index_unwraps_past_2_32)
{
	struct fixture fx;
	ASSERT(setup(&fx) == 0);
	static struct dec_result r;
	int64_t want = (INT64_C(1) << 32) - 12;
	for (int i = 0; i < 5; i++, want += 6) {
		block(&fx, 1, want, &r);
		ASSERT(r.kind == DEC_ACCEL);
		ASSERT_INT(r.first, want);
		ASSERT_INT(r.values[17], (int32_t)(want % 1000) * 100 + 17 - 900);
	}
	teardown(&fx);
}

/* The fixture and a dry-run assembler with a 64-row window (NULL if the
 * fixture cannot be built). */
static struct assembler *open_asm(struct fixture *fx, struct asm_opts *o)
{
	*o = (struct asm_opts){ .window_rows = 64 };
	return setup(fx) == 0 ? asm_create(NULL, &fx->t, fx->d, o) : NULL;
}

TEST(window_rules)
{
	struct fixture fx;
	struct asm_opts o;
	struct assembler *a = open_asm(&fx, &o);
	ASSERT(a);
	static struct dec_result r;
	enum rf_frame_cause c;
	struct dl_err err = DL_ERR_INIT;
	int64_t order[] = { 30, 0, 24, 6, 12, 18 }; /* reordered start */
	for (int p = 1; p <= 8; p++)
		for (int i = 0; i < 6; i++) {
			block(&fx, p, order[i], &r);
			ASSERT(asm_put(a, &r, &c, &err) == 0 && c == RF_FRAMES_STORED);
		}
	block(&fx, 2, 12, &r);
	ASSERT(asm_put(a, &r, &c, &err) == 0 && c == RF_FRAMES_DUPLICATE);
	/* point 3 misses 36..41; everything else runs to 200 */
	for (int64_t i = 36; i < 204; i += 6)
		for (int p = 1; p <= 8; p++) {
			if (p == 3 && i == 36)
				continue;
			block(&fx, p, i, &r);
			ASSERT(asm_put(a, &r, &c, &err) == 0 && c == RF_FRAMES_STORED);
		}
	ASSERT_INT(asm_base_index(a), 0);
	block(&fx, 3, 36, &r); /* its rows were written as a gap */
	ASSERT(asm_put(a, &r, &c, &err) == 0 && c == RF_FRAMES_LATE);
	block(&fx, 4, 36, &r); /* written, and had been received */
	ASSERT(asm_put(a, &r, &c, &err) == 0 && c == RF_FRAMES_DUPLICATE);
	block(&fx, 5, 204 + 600 * 2048, &r); /* 10 minutes ahead */
	ASSERT(asm_put(a, &r, &c, &err) == 0 && c == RF_FRAMES_MALFORMED);
	ASSERT(asm_finish(a, &err) == 0);
	int64_t gaps, missing, rg, rm, rows, secs;
	asm_gap_totals(a, &gaps, &missing, &rg, &rm);
	asm_lengths(a, &rows, &secs);
	ASSERT_INT(gaps, 1);
	ASSERT_INT(missing, 6);
	ASSERT_INT(rows, 204);
	asm_destroy(a);
	teardown(&fx);
}

/* Puts every point's block at index i; returns how many were stored. */
static int all_points(struct fixture *fx, struct assembler *a, int64_t i, int64_t record,
		      enum rf_frame_cause want)
{
	static struct dec_result r;
	enum rf_frame_cause c;
	struct dl_err err = DL_ERR_INIT;
	int n = 0;
	for (int p = 1; p <= 8; p++) {
		block(fx, p, i, &r);
		if (asm_put_rec(a, &r, record, &c, &err) == 0 && c == want)
			n++;
	}
	return n;
}

/* A stray far ahead is held, then an outlier once the stream goes on
 * without it; a real jump (blocks landing together far ahead) is followed
 * and the held ones placed, none lost. */
TEST(stray_and_jump)
{
	struct fixture fx;
	struct asm_opts o;
	struct assembler *a = open_asm(&fx, &o);
	ASSERT(a);
	static struct dec_result r;
	enum rf_frame_cause c;
	struct dl_err err = DL_ERR_INIT;
	const struct asm_resolved *q;
	int64_t first[] = { 100000, 0, 6, 12, 18 }; /* a stray first */
	ASSERT_INT(asm_pick_base(&o, first, 5), 1);
	asm_fix_base(a, 0);
	block(&fx, 2, 100000, &r);
	ASSERT(asm_put_rec(a, &r, 1, &c, &err) == 0 && c == ASM_HELD);
	ASSERT(asm_next_resolved(a) == NULL);
	for (int64_t i = 0; i < 54; i += 6) /* 72 frames */
		ASSERT_INT(all_points(&fx, a, i, 2, RF_FRAMES_STORED), 8);
	q = asm_next_resolved(a);
	ASSERT(q && q->record == 1 && q->cause == RF_FRAMES_MALFORMED && q->first == 100000);
	ASSERT(strstr(q->reason, "outlier"));
	ASSERT(asm_next_resolved(a) == NULL);
	/* the stream jumps 1000 samples (a long outage): 3 held, the 4th places all */
	for (int p = 1; p <= 3; p++) {
		block(&fx, p, 1000, &r);
		ASSERT(asm_put_rec(a, &r, 10 + p, &c, &err) == 0 && c == ASM_HELD);
	}
	block(&fx, 4, 1000, &r);
	ASSERT(asm_put_rec(a, &r, 14, &c, &err) == 0 && c == RF_FRAMES_STORED);
	for (int k = 1; k <= 3; k++) {
		q = asm_next_resolved(a);
		ASSERT(q && q->record == 10 + k && q->cause == RF_FRAMES_STORED);
	}
	ASSERT(asm_next_resolved(a) == NULL);
	ASSERT(asm_finish(a, &err) == 0);
	int64_t rows, secs;
	asm_lengths(a, &rows, &secs);
	ASSERT_INT(rows, 1006);
	asm_destroy(a);
	teardown(&fx);
}

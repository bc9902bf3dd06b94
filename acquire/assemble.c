/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * assemble.c - two instances of one reorder window: accelerometer rows
 * (slots = DBC streams, columns = channels) and RLG seconds (slots =
 * columns = gyros).  A window is a ring indexed by absolute index modulo
 * its size, so nothing is ever moved; rows leave it in order, through
 * the run-file writer, with gap bookkeeping per slot.
 */
#include "assemble.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Indices beyond this are garbage whatever the DBC (2^52 samples is
 * 70 000 years at 2048 S/s); checking first keeps index arithmetic
 * far from int64 overflow. */
#define INDEX_LIMIT (INT64_C(1) << 52)
#define HOLD_MAX 8     /* far-ahead frames held at once */
#define JUMP_CONFIRM 4 /* frames near each other that confirm a jump */
#define STRAY_AFTER 64 /* near frames after which a held one is a stray */

struct gapset {
	int64_t open; /* first missing row of the open gap, or -1 */
	int n, cap;
	int64_t *first, *count; /* closed gaps, in row order */
};

struct window {
	int64_t size; /* power of two */
	int64_t max_jump;
	int n_slots, width;  /* slots; values per row */
	int *ncols;          /* per slot */
	int **cols;          /* per slot: column indices */
	int64_t base;        /* absolute index of row 0, -1 until fixed */
	int64_t lo, hi;      /* smallest index / largest end seen, -1 */
	int64_t next;        /* absolute index of the next row to write */
	int32_t *val;        /* [size][width] */
	uint8_t *got;        /* [size][n_slots] */
	struct gapset *gaps; /* per slot */
	int n_open;          /* slots with an open gap */
	int (*emit)(struct assembler *a, int64_t first, int64_t pos, int64_t n, struct dl_err *err);
	int (*gap)(struct assembler *a, int slot, int64_t first, int64_t count, struct dl_err *err);
};

/* A frame far ahead of its stream, held until more frames say whether
 * the stream jumped (then it is placed) or it was a stray (an outlier). */
struct held {
	bool rlg; /* which window */
	int slot;
	int64_t first, record;
	uint32_t status;
	int n_after; /* frames near the stream since it was held */
	int32_t vals[DEC_MAX_VALUES];
};

struct assembler {
	struct rf_writer *w;
	const struct decoder *d;
	struct window acc, rlg;
	int64_t per_second; /* samples per RLG interval */
	uint32_t status;
	const char *reason; /* why the last frame was not stored */
	struct held held[HOLD_MAX];
	int n_held;
	struct asm_resolved *done; /* held frames decided, for the caller */
	int n_done, cap_done, head_done;
	bool rlg_follows; /* RLG rows start with the accelerometer base */
};

/* ------------------------------------------------------------ windows */

static int64_t pow2_at_least(int64_t n, int64_t dflt)
{
	int64_t p = 1;
	if (n <= 0)
		n = dflt;
	while (p < n)
		p <<= 1;
	return p;
}

static void win_init(struct window *wn, int64_t size, int64_t max_jump, int n_slots, int width)
{
	wn->size = size;
	wn->max_jump = max_jump;
	wn->n_slots = n_slots;
	wn->width = width;
	wn->ncols = dl_calloc((size_t)(n_slots ? n_slots : 1), sizeof(int));
	wn->cols = dl_calloc((size_t)(n_slots ? n_slots : 1), sizeof(int *));
	wn->base = wn->lo = wn->hi = -1;
	wn->val = dl_malloc((size_t)(size * (width ? width : 1)) * sizeof(int32_t));
	for (int64_t i = 0; i < size * width; i++)
		wn->val[i] = RF_MISSING;
	wn->got = dl_calloc((size_t)(size * (n_slots ? n_slots : 1)), 1);
	wn->gaps = dl_calloc((size_t)(n_slots ? n_slots : 1), sizeof(*wn->gaps));
	for (int s = 0; s < n_slots; s++)
		wn->gaps[s].open = -1;
}

static void win_release(struct window *wn)
{
	for (int s = 0; s < wn->n_slots; s++) {
		free(wn->cols[s]);
		free(wn->gaps[s].first);
		free(wn->gaps[s].count);
	}
	free(wn->ncols);
	free(wn->cols);
	free(wn->val);
	free(wn->got);
	free(wn->gaps);
}

static void gap_push(struct gapset *g, int64_t first, int64_t count)
{
	if (g->n == g->cap) {
		g->cap = g->cap ? 2 * g->cap : 16;
		g->first = dl_realloc(g->first, (size_t)g->cap * sizeof(int64_t));
		g->count = dl_realloc(g->count, (size_t)g->cap * sizeof(int64_t));
	}
	g->first[g->n] = first;
	g->count[g->n++] = count;
}

/* True if rows [first, first+n) (relative) were all written as missing. */
static bool in_gap(const struct gapset *g, int64_t first, int64_t n)
{
	int lo = 0, hi = g->n;
	while (lo < hi) { /* last gap starting at or before first */
		int mid = (lo + hi) / 2;
		if (g->first[mid] <= first)
			lo = mid + 1;
		else
			hi = mid;
	}
	if (g->open >= 0 && first >= g->open)
		return true;
	return lo > 0 && first + n <= g->first[lo - 1] + g->count[lo - 1];
}

static int close_gap(struct assembler *a, struct window *wn, int s, int64_t end, struct dl_err *err)
{
	struct gapset *g = &wn->gaps[s];
	if (g->open < 0)
		return 0;
	int64_t first = g->open;
	g->open = -1;
	wn->n_open--;
	gap_push(g, first, end - first);
	return wn->gap(a, s, first, end - first, err);
}

/* Writes rows [next, upto) out of the window. */
static int win_flush(struct assembler *a, struct window *wn, int64_t upto, struct dl_err *err)
{
	while (wn->next < upto) {
		int64_t pos = wn->next & (wn->size - 1);
		int64_t n = upto - wn->next;
		if (n > wn->size - pos)
			n = wn->size - pos;
		/* the usual case, every slot present and no gap open, in one scan */
		bool complete = wn->n_open == 0 &&
				!memchr(wn->got + pos * wn->n_slots, 0, (size_t)(n * wn->n_slots));
		for (int64_t i = 0; i < n && !complete; i++) {
			int64_t row = wn->next + i - wn->base;
			const uint8_t *got = wn->got + (pos + i) * wn->n_slots;
			for (int s = 0; s < wn->n_slots; s++) {
				struct gapset *g = &wn->gaps[s];
				if (got[s]) {
					int rc = close_gap(a, wn, s, row, err);
					if (rc)
						return rc;
				} else if (g->open < 0) {
					g->open = row;
					wn->n_open++;
				}
			}
		}
		int rc = wn->emit(a, wn->next, pos, n, err);
		if (rc)
			return rc;
		for (int64_t i = 0; i < n * wn->width; i++)
			wn->val[pos * wn->width + i] = RF_MISSING;
		memset(wn->got + pos * wn->n_slots, 0, (size_t)(n * wn->n_slots));
		wn->next += n;
	}
	return 0;
}

static void win_fix_base(struct window *wn, int64_t base)
{
	wn->base = wn->next = base;
	if (wn->lo < 0)
		wn->lo = wn->hi = base;
}

/* The first row at or after `next` that some slot has not received (or
 * hi): rows before it can be written without deciding any gap. */
static int64_t win_complete_end(const struct window *wn)
{
	int64_t r = wn->next;
	while (r < wn->hi) {
		int64_t pos = r & (wn->size - 1);
		if (memchr(wn->got + pos * wn->n_slots, 0, (size_t)wn->n_slots))
			break;
		r++;
	}
	return r;
}

/* Puts n consecutive rows of slot s starting at absolute index first;
 * vals[k * ncols + c]. */
static int win_put(struct assembler *a, struct window *wn, int s, int64_t first, int n,
		   const int32_t *vals, enum rf_frame_cause *cause, struct dl_err *err)
{
	int64_t end = first + n;
	if (wn->hi >= 0 && end > wn->hi + wn->max_jump) {
		a->reason = "jumps too far ahead";
		*cause = RF_FRAMES_MALFORMED;
		return 0;
	}
	if (wn->base >= 0 && end <= wn->base - wn->size) {
		a->reason = "is an outlier: far before the run's first sample";
		*cause = RF_FRAMES_MALFORMED;
		return 0;
	}
	if (wn->base < 0 && wn->lo >= 0) {
		int64_t lo = first < wn->lo ? first : wn->lo;
		int64_t hi = end > wn->hi ? end : wn->hi;
		if (hi - lo > wn->size)
			win_fix_base(wn, wn->lo);
	}
	if (wn->base >= 0 && first < wn->next) {
		*cause = first < wn->base || in_gap(&wn->gaps[s], first - wn->base, n)
			       ? RF_FRAMES_LATE
			       : RF_FRAMES_DUPLICATE;
		return 0;
	}
	if (wn->base >= 0 && end > wn->next + wn->size) {
		int rc = win_flush(a, wn, end - wn->size, err);
		if (rc)
			return rc;
	}
	for (int k = 0; k < n; k++)
		if (wn->got[((first + k) & (wn->size - 1)) * wn->n_slots + s]) {
			*cause = RF_FRAMES_DUPLICATE;
			return 0;
		}
	int nc = wn->ncols[s];
	for (int k = 0; k < n; k++) {
		int64_t pos = (first + k) & (wn->size - 1);
		int32_t *row = wn->val + pos * wn->width;
		for (int c = 0; c < nc; c++)
			row[wn->cols[s][c]] = vals[k * nc + c];
		wn->got[pos * wn->n_slots + s] = 1;
	}
	if (wn->lo < 0 || first < wn->lo)
		wn->lo = first;
	if (end > wn->hi)
		wn->hi = end;
	*cause = RF_FRAMES_STORED;
	return 0;
}

/* Writes the window out up to absolute index `end` (at least its newest
 * row) and closes the gaps still open there. */
static int win_finish(struct assembler *a, struct window *wn, int64_t end, struct dl_err *err)
{
	if (wn->lo < 0)
		return 0;
	if (wn->base < 0)
		win_fix_base(wn, wn->lo);
	if (end < wn->hi)
		end = wn->hi;
	int rc = win_flush(a, wn, end, err);
	for (int s = 0; !rc && s < wn->n_slots; s++)
		rc = close_gap(a, wn, s, end - wn->base, err);
	return rc;
}

/* ------------------------------------------------------------ sinks */

static int emit_accel(struct assembler *a, int64_t first, int64_t pos, int64_t n,
		      struct dl_err *err)
{
	(void)first;
	if (!a->w)
		return 0;
	return rf_append_accel(a->w, a->acc.val + pos * a->acc.width, (size_t)n, err);
}

static int emit_rlg(struct assembler *a, int64_t first, int64_t pos, int64_t n, struct dl_err *err)
{
	if (!a->w)
		return 0;
	return rf_append_rlg(a->w, first, a->rlg.val + pos * a->rlg.width,
			     a->rlg.got + pos * a->rlg.n_slots, (size_t)n, err);
}

static int gap_accel(struct assembler *a, int s, int64_t first, int64_t count, struct dl_err *err)
{
	const struct dec_stream *st = dec_stream(a->d, s);
	for (int p = 0; a->w && p < st->n_points; p++) {
		struct rf_gap g = { st->points[p], first, count };
		int rc = rf_record_gap(a->w, &g, err);
		if (rc)
			return rc;
	}
	return 0;
}

static int gap_rlg(struct assembler *a, int s, int64_t first, int64_t count, struct dl_err *err)
{
	struct rf_gap g = { RF_GROUP_GYRO_BASE + s, first, count };
	return a->w ? rf_record_gap(a->w, &g, err) : 0;
}

/* ------------------------------------------------------------ strays */

static struct window *win_of(struct assembler *a, bool rlg)
{
	return rlg ? &a->rlg : &a->acc;
}

static int rows_per_frame(const struct assembler *a, bool rlg, int slot)
{
	return rlg ? 1 : dec_stream(a->d, slot)->n_samples;
}

/* More than a window ahead of everything seen (but not a wild jump,
 * which win_put calls malformed at once). */
static bool is_far(const struct window *wn, int64_t end)
{
	return wn->hi >= 0 && end > wn->hi + wn->size && end <= wn->hi + wn->max_jump;
}

/* Counts a held frame whose fate is now decided and queues it for the
 * caller (asm_next_resolved). */
static void resolve(struct assembler *a, const struct held *h, enum rf_frame_cause cause,
		    const char *reason)
{
	if (a->w)
		rf_count_frames(a->w, cause, 1);
	if (a->n_done == a->cap_done) {
		a->cap_done = a->cap_done ? 2 * a->cap_done : 16;
		a->done = dl_realloc(a->done, (size_t)a->cap_done * sizeof(*a->done));
	}
	a->done[a->n_done++] = (struct asm_resolved){
		.record = h->record,
		.cause = cause,
		.rlg = h->rlg,
		.slot = h->slot,
		.first = h->first,
		.reason = reason,
	};
}

static struct held take_held(struct assembler *a, int i)
{
	struct held h = a->held[i];
	memmove(&a->held[i], &a->held[i + 1], (size_t)(a->n_held - i - 1) * sizeof(h));
	a->n_held--;
	return h;
}

/* Held frame i goes into its window after all (the stream reached it or
 * jumped to it). */
static int place_held(struct assembler *a, int i, struct dl_err *err)
{
	struct held h = take_held(a, i);
	enum rf_frame_cause cause;
	a->reason = "";
	int rc = win_put(a, win_of(a, h.rlg), h.slot, h.first, rows_per_frame(a, h.rlg, h.slot),
			 h.vals, &cause, err);
	if (rc)
		return rc;
	if (!h.rlg && cause == RF_FRAMES_STORED)
		a->status |= h.status;
	resolve(a, &h, cause, a->reason);
	return 0;
}

static void drop_held(struct assembler *a, int i)
{
	struct held h = take_held(a, i);
	resolve(a, &h, RF_FRAMES_MALFORMED,
		"is an outlier: far ahead of its stream, and no frame came near it");
}

/* A frame near its stream arrived: held frames the stream has caught up
 * with are placed, those it keeps ignoring are strays. */
static int age_held(struct assembler *a, bool rlg, struct dl_err *err)
{
	const struct window *wn = win_of(a, rlg);
	for (int i = 0; i < a->n_held;) {
		struct held *h = &a->held[i];
		int rc = 0;
		if (h->rlg != rlg)
			i++;
		else if (!is_far(wn, h->first + rows_per_frame(a, rlg, h->slot)))
			rc = place_held(a, i, err);
		else if (++h->n_after >= STRAY_AFTER)
			drop_held(a, i);
		else
			i++;
		if (rc)
			return rc;
	}
	return 0;
}

/* A frame far ahead: held until JUMP_CONFIRM frames near each other say
 * the stream really jumped there (a long outage); then they are placed. */
static int hold_far(struct assembler *a, bool rlg, int slot, const struct dec_result *r,
		    int64_t record, enum rf_frame_cause *cause, struct dl_err *err)
{
	struct window *wn = win_of(a, rlg);
	int near = 0;
	for (int i = 0; i < a->n_held; i++)
		near += a->held[i].rlg == rlg && llabs(a->held[i].first - r->first) <= wn->size;
	if (near + 1 >= JUMP_CONFIRM) {
		for (int i = 0; i < a->n_held;) {
			int rc = 0;
			if (a->held[i].rlg == rlg && llabs(a->held[i].first - r->first) <= wn->size)
				rc = place_held(a, i, err);
			else
				i++;
			if (rc)
				return rc;
		}
		a->reason = "";
		const int32_t *vals = rlg ? &r->angle : r->values;
		int rc = win_put(a, wn, slot, r->first, rows_per_frame(a, rlg, slot), vals, cause,
				 err);
		if (!rc && !rlg && *cause == RF_FRAMES_STORED)
			a->status |= r->status;
		return rc;
	}
	if (a->n_held == HOLD_MAX)
		drop_held(a, 0);
	struct held *h = &a->held[a->n_held++];
	*h = (struct held){
		.rlg = rlg, .slot = slot, .first = r->first, .record = record, .status = r->status
	};
	int nv = rlg ? 1 : dec_stream(a->d, slot)->n_ch * rows_per_frame(a, rlg, slot);
	memcpy(h->vals, rlg ? &r->angle : r->values, (size_t)nv * sizeof(int32_t));
	*cause = ASM_HELD;
	return 0;
}

/* ------------------------------------------------------------ API */

struct assembler *asm_create(struct rf_writer *w, const struct chantab *t, const struct decoder *d,
			     const struct asm_opts *opts)
{
	struct asm_opts o = opts ? *opts : (struct asm_opts){ 0 };
	struct assembler *a = dl_calloc(1, sizeof(*a));
	a->w = w;
	a->d = d;
	a->reason = "";
	int64_t jump = o.max_jump_rows > 0 ? o.max_jump_rows : (int64_t)(600 * t->sample_rate_Hz);
	int n_streams = d ? dec_n_streams(d) : 0;
	win_init(&a->acc, pow2_at_least(o.window_rows, 32768), jump, n_streams, t->n_channels);
	for (int s = 0; s < n_streams; s++) {
		const struct dec_stream *st = dec_stream(d, s);
		a->acc.ncols[s] = st->n_ch;
		a->acc.cols[s] = dl_malloc((size_t)st->n_ch * sizeof(int));
		memcpy(a->acc.cols[s], st->ch, (size_t)st->n_ch * sizeof(int));
	}
	a->acc.emit = emit_accel;
	a->acc.gap = gap_accel;
	win_init(&a->rlg, pow2_at_least(o.window_seconds, 64), 3600, t->n_gyros, t->n_gyros);
	for (int g = 0; g < t->n_gyros; g++) {
		a->rlg.ncols[g] = 1;
		a->rlg.cols[g] = dl_malloc(sizeof(int));
		a->rlg.cols[g][0] = g;
	}
	a->rlg.emit = emit_rlg;
	a->rlg.gap = gap_rlg;
	a->per_second = t->rlg_rate_Hz > 0 ? llround(t->sample_rate_Hz / t->rlg_rate_Hz) : 0;
	return a;
}

void asm_destroy(struct assembler *a)
{
	if (!a)
		return;
	win_release(&a->acc);
	win_release(&a->rlg);
	free(a->done);
	free(a);
}

/* floor(x / y) for y > 0 */
static int64_t floor_div(int64_t x, int64_t y)
{
	return x >= 0 ? x / y : -((-x + y - 1) / y);
}

void asm_fix_base(struct assembler *a, int64_t base)
{
	if (base < 0 || base > INDEX_LIMIT)
		return;
	win_fix_base(&a->acc, base);
	if (a->rlg.n_slots && a->per_second > 0) {
		win_fix_base(&a->rlg, floor_div(base, a->per_second));
		a->rlg_follows = true;
	}
}

static int put_frame(struct assembler *a, const struct dec_result *r, int64_t record, bool may_hold,
		     enum rf_frame_cause *cause, struct dl_err *err)
{
	bool rlg;
	int slot, n, rc = 0;
	*cause = RF_FRAMES_MALFORMED;
	a->reason = "";
	if (r->kind == DEC_ACCEL && a->d) {
		rlg = false;
		slot = r->stream;
	} else if (r->kind == DEC_RLG && r->gyro >= 0 && r->gyro < a->rlg.n_slots) {
		rlg = true;
		slot = r->gyro;
	} else {
		return dl_fail(err, DL_EUSAGE, "asm_put: not a data frame");
	}
	n = rows_per_frame(a, rlg, slot);
	struct window *wn = win_of(a, rlg);
	if (r->first < 0 || r->first > INDEX_LIMIT) {
		a->reason = "is out of range";
	} else if (may_hold && is_far(wn, r->first + n)) {
		rc = hold_far(a, rlg, slot, r, record, cause, err);
	} else {
		rc = win_put(a, wn, slot, r->first, n, rlg ? &r->angle : r->values, cause, err);
		if (!rc && !rlg && *cause == RF_FRAMES_STORED)
			a->status |= r->status;
		if (!rc && *cause != RF_FRAMES_MALFORMED)
			rc = age_held(a, rlg, err);
	}
	if (!rc && a->w && *cause != ASM_HELD)
		rf_count_frames(a->w, *cause, 1);
	return rc;
}

int asm_put_rec(struct assembler *a, const struct dec_result *r, int64_t record,
		enum rf_frame_cause *cause, struct dl_err *err)
{
	return put_frame(a, r, record, true, cause, err);
}

int asm_put(struct assembler *a, const struct dec_result *r, enum rf_frame_cause *cause,
	    struct dl_err *err)
{
	return put_frame(a, r, -1, false, cause, err);
}

const char *asm_reason(const struct assembler *a)
{
	return a->reason;
}

const struct asm_resolved *asm_next_resolved(struct assembler *a)
{
	if (a->head_done < a->n_done)
		return &a->done[a->head_done++];
	a->head_done = a->n_done = 0;
	return NULL;
}

int asm_flush_ready(struct assembler *a, struct dl_err *err)
{
	int rc = 0;
	if (a->acc.base >= 0)
		rc = win_flush(a, &a->acc, win_complete_end(&a->acc), err);
	if (!rc && a->rlg.base >= 0)
		rc = win_flush(a, &a->rlg, win_complete_end(&a->rlg), err);
	return rc;
}

int asm_finish(struct assembler *a, struct dl_err *err)
{
	int rc = 0;
	/* what the stream reached goes in; the rest were strays */
	for (int i = 0; !rc && i < a->n_held;) {
		const struct held *h = &a->held[i];
		if (!is_far(win_of(a, h->rlg), h->first + rows_per_frame(a, h->rlg, h->slot)))
			rc = place_held(a, i, err);
		else
			drop_held(a, i);
	}
	if (!rc)
		rc = win_finish(a, &a->acc, a->acc.hi, err);
	/* every RLG interval that ended within the run is a row, stored or a gap */
	int64_t rlg_end = a->rlg_follows && a->acc.hi >= 0 ? floor_div(a->acc.hi, a->per_second)
							   : -1;
	return rc ? rc : win_finish(a, &a->rlg, rlg_end, err);
}

int asm_pick_base(const struct asm_opts *o, const int64_t *first, int n)
{
	int64_t window = pow2_at_least(o ? o->window_rows : 0, 32768);
	int best = -1, lowest = -1;
	for (int i = 0; i < n; i++) {
		if (first[i] < 0 || first[i] > INDEX_LIMIT)
			continue;
		if (lowest < 0 || first[i] < first[lowest])
			lowest = i;
		if (best >= 0 && first[i] >= first[best])
			continue;
		int near = 0;
		for (int j = 0; j < n && near < JUMP_CONFIRM - 1; j++)
			near += j != i && llabs(first[j] - first[i]) <= window;
		if (near >= JUMP_CONFIRM - 1)
			best = i;
	}
	return best >= 0 ? best : lowest;
}

int64_t asm_base_index(const struct assembler *a)
{
	return a->acc.base;
}

void asm_lengths(const struct assembler *a, int64_t *rows, int64_t *seconds)
{
	*rows = a->acc.base >= 0 ? a->acc.next - a->acc.base : 0;
	*seconds = a->rlg.base >= 0 ? a->rlg.next - a->rlg.base : 0;
}

int64_t asm_rows_received(const struct assembler *a)
{
	const struct window *wn = &a->acc;
	int64_t base = wn->base >= 0 ? wn->base : wn->lo;
	return base >= 0 && wn->hi > base ? wn->hi - base : 0;
}

uint32_t asm_status_seen(const struct assembler *a)
{
	return a->status;
}

static void win_totals(const struct window *wn, const struct decoder *d, int64_t *gaps,
		       int64_t *missing)
{
	*gaps = *missing = 0;
	for (int s = 0; s < wn->n_slots; s++) {
		int np = d ? dec_stream(d, s)->n_points : 1;
		for (int i = 0; i < wn->gaps[s].n; i++) {
			*gaps += np;
			*missing += np * wn->gaps[s].count[i];
		}
	}
}

void asm_gap_totals(const struct assembler *a, int64_t *acc_gaps, int64_t *acc_missing,
		    int64_t *rlg_gaps, int64_t *rlg_missing)
{
	win_totals(&a->acc, a->d, acc_gaps, acc_missing);
	win_totals(&a->rlg, NULL, rlg_gaps, rlg_missing);
}

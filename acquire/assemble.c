/*
 * assemble.c - two instances of one reorder window: accelerometer rows
 * (slots = DBC streams, columns = channels) and RLG seconds (slots =
 * columns = gyros).  A window is a ring indexed by absolute index modulo
 * its size, so nothing is ever moved; rows leave it in order, through
 * the run-file writer, with gap bookkeeping per slot.
 */
#include "assemble.h"

#include <stdlib.h>
#include <string.h>

struct gapset {
	int64_t open;            /* first missing row of the open gap, or -1 */
	int n, cap;
	int64_t *first, *count;  /* closed gaps, in row order */
};

struct window {
	int64_t size;            /* power of two */
	int64_t max_jump;
	int n_slots, width;      /* slots; values per row */
	int *ncols;              /* per slot */
	int **cols;              /* per slot: column indices */
	int64_t base;            /* absolute index of row 0, -1 until fixed */
	int64_t lo, hi;          /* smallest index / largest end seen, -1 */
	int64_t next;            /* absolute index of the next row to write */
	int32_t *val;            /* [size][width] */
	uint8_t *got;            /* [size][n_slots] */
	struct gapset *gaps;     /* per slot */
	int n_open;              /* slots with an open gap */
	int (*emit)(struct assembler *a, int64_t first, int64_t pos,
		    int64_t n, struct dl_err *err);
	int (*gap)(struct assembler *a, int slot, int64_t first,
		   int64_t count, struct dl_err *err);
};

struct assembler {
	struct rf_writer *w;
	const struct decoder *d;
	struct window acc, rlg;
	uint32_t status;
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

static void win_init(struct window *wn, int64_t size, int64_t max_jump,
		     int n_slots, int width)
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

static void win_free(struct window *wn)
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
	while (lo < hi) {        /* last gap starting at or before first */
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

static int close_gap(struct assembler *a, struct window *wn, int s,
		     int64_t end, struct dl_err *err)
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
static int win_flush(struct assembler *a, struct window *wn, int64_t upto,
		     struct dl_err *err)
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

static void win_fix_base(struct window *wn)
{
	wn->base = wn->lo;
	wn->next = wn->lo;
}

/* Puts n consecutive rows of slot s starting at absolute index first;
 * vals[k * ncols + c]. */
static int win_put(struct assembler *a, struct window *wn, int s,
		   int64_t first, int n, const int32_t *vals,
		   enum rf_frame_cause *cause, struct dl_err *err)
{
	int64_t end = first + n;
	if (wn->hi >= 0 && end > wn->hi + wn->max_jump) {
		*cause = RF_FRAMES_MALFORMED;
		return 0;
	}
	if (wn->base < 0 && wn->lo >= 0) {
		int64_t lo = first < wn->lo ? first : wn->lo;
		int64_t hi = end > wn->hi ? end : wn->hi;
		if (hi - lo > wn->size)
			win_fix_base(wn);
	}
	if (wn->base >= 0 && first < wn->next) {
		*cause = first < wn->base || in_gap(&wn->gaps[s], first - wn->base, n)
			? RF_FRAMES_LATE : RF_FRAMES_DUPLICATE;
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

static int win_finish(struct assembler *a, struct window *wn,
		      struct dl_err *err)
{
	if (wn->lo < 0)
		return 0;
	if (wn->base < 0)
		win_fix_base(wn);
	int rc = win_flush(a, wn, wn->hi, err);
	for (int s = 0; !rc && s < wn->n_slots; s++)
		rc = close_gap(a, wn, s, wn->hi - wn->base, err);
	return rc;
}

/* ------------------------------------------------------------ sinks */

static int emit_accel(struct assembler *a, int64_t first, int64_t pos,
		      int64_t n, struct dl_err *err)
{
	(void)first;
	if (!a->w)
		return 0;
	return rf_append_accel(a->w, a->acc.val + pos * a->acc.width, (size_t)n, err);
}

static int emit_rlg(struct assembler *a, int64_t first, int64_t pos,
		    int64_t n, struct dl_err *err)
{
	if (!a->w)
		return 0;
	return rf_append_rlg(a->w, first, a->rlg.val + pos * a->rlg.width,
			     a->rlg.got + pos * a->rlg.n_slots, (size_t)n, err);
}

static int gap_accel(struct assembler *a, int s, int64_t first, int64_t count,
		     struct dl_err *err)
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

static int gap_rlg(struct assembler *a, int s, int64_t first, int64_t count,
		   struct dl_err *err)
{
	struct rf_gap g = { RF_GROUP_GYRO_BASE + s, first, count };
	return a->w ? rf_record_gap(a->w, &g, err) : 0;
}

/* ------------------------------------------------------------ API */

struct assembler *asm_create(struct rf_writer *w, const struct chantab *t,
			     const struct decoder *d,
			     const struct asm_opts *opts)
{
	struct asm_opts o = opts ? *opts : (struct asm_opts){ 0 };
	struct assembler *a = dl_calloc(1, sizeof(*a));
	a->w = w;
	a->d = d;
	int64_t jump = o.max_jump_rows > 0 ? o.max_jump_rows
		: (int64_t)(600 * t->sample_rate_Hz);
	int n_streams = d ? dec_n_streams(d) : 0;
	win_init(&a->acc, pow2_at_least(o.window_rows, 32768), jump,
		 n_streams, t->n_channels);
	for (int s = 0; s < n_streams; s++) {
		const struct dec_stream *st = dec_stream(d, s);
		a->acc.ncols[s] = st->n_ch;
		a->acc.cols[s] = dl_malloc((size_t)st->n_ch * sizeof(int));
		memcpy(a->acc.cols[s], st->ch, (size_t)st->n_ch * sizeof(int));
	}
	a->acc.emit = emit_accel;
	a->acc.gap = gap_accel;
	win_init(&a->rlg, pow2_at_least(o.window_seconds, 64), 3600,
		 t->n_gyros, t->n_gyros);
	for (int g = 0; g < t->n_gyros; g++) {
		a->rlg.ncols[g] = 1;
		a->rlg.cols[g] = dl_malloc(sizeof(int));
		a->rlg.cols[g][0] = g;
	}
	a->rlg.emit = emit_rlg;
	a->rlg.gap = gap_rlg;
	return a;
}

void asm_destroy(struct assembler *a)
{
	if (!a)
		return;
	win_free(&a->acc);
	win_free(&a->rlg);
	free(a);
}

int asm_put(struct assembler *a, const struct dec_result *r,
	    enum rf_frame_cause *cause, struct dl_err *err)
{
	int rc;
	*cause = RF_FRAMES_MALFORMED;
	if (r->kind == DEC_ACCEL && a->d) {
		const struct dec_stream *st = dec_stream(a->d, r->stream);
		rc = win_put(a, &a->acc, r->stream, r->first, st->n_samples,
			     r->values, cause, err);
		if (!rc && *cause == RF_FRAMES_STORED)
			a->status |= r->status;
	} else if (r->kind == DEC_RLG) {
		rc = win_put(a, &a->rlg, r->gyro, r->first, 1, &r->angle, cause, err);
	} else {
		return dl_fail(err, DL_EUSAGE, "asm_put: not a data frame");
	}
	if (!rc && a->w)
		rf_count_frames(a->w, *cause, 1);
	return rc;
}

int asm_finish(struct assembler *a, struct dl_err *err)
{
	int rc = win_finish(a, &a->acc, err);
	return rc ? rc : win_finish(a, &a->rlg, err);
}

int64_t asm_base_index(const struct assembler *a) { return a->acc.base; }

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

uint32_t asm_status_seen(const struct assembler *a) { return a->status; }

static void win_totals(const struct window *wn, const struct decoder *d,
		       int64_t *gaps, int64_t *missing)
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

void asm_gap_totals(const struct assembler *a, int64_t *acc_gaps,
		    int64_t *acc_missing, int64_t *rlg_gaps,
		    int64_t *rlg_missing)
{
	win_totals(&a->acc, a->d, acc_gaps, acc_missing);
	win_totals(&a->rlg, NULL, rlg_gaps, rlg_missing);
}

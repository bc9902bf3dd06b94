/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * candecode.c - builds the channel/gyro -> DBC signal mapping, classifies
 * frames by ID through a small open-addressing table, and moves sample
 * bits with the DBC module's precomputed layouts.  The encoder functions
 * are the same mapping run backwards, so a log we write is by construction
 * one the decoder reads, and the round-trip tests check both against
 * independent tools.
 */
#include "candecode.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEC_HASH 256 /* power of two, > 2 * messages used */

enum slot_kind { SLOT_FREE = 0, SLOT_STREAM, SLOT_GYRO };

struct slot {
	uint32_t key; /* id | extended << 31 */
	uint8_t kind;
	int index;
};

struct unwrap {
	bool seen;
	int64_t last;
};

struct decoder {
	const struct dbc *db;
	const struct chantab *t;
	int n_streams;
	struct dec_stream stream[CHT_MAX_POINTS];
	int point_stream[CHT_MAX_POINTS + 1];
	int n_gyros;
	struct dec_gyro gyro[CHT_MAX_GYROS];
	struct unwrap sw[CHT_MAX_POINTS], gw[CHT_MAX_GYROS];
	struct slot table[DEC_HASH];
};

static uint32_t msg_key(uint32_t id, bool ext)
{
	return id | (ext ? 1u << 31 : 0);
}

static unsigned hash_key(uint32_t k)
{
	return (k * 2654435761u) >> 24 & (DEC_HASH - 1);
}

static int table_add(struct decoder *d, const struct dbc_message *m, uint8_t kind, int index,
		     struct dl_err *err)
{
	uint32_t k = msg_key(m->id, m->extended);
	for (unsigned h = hash_key(k), n = 0; n < DEC_HASH; h = (h + 1) & (DEC_HASH - 1), n++) {
		struct slot *s = &d->table[h];
		if (s->kind == SLOT_FREE) {
			s->key = k;
			s->kind = kind;
			s->index = index;
			return 0;
		}
		if (s->key == k)
			return kind == s->kind && index == s->index
				     ? 0
				     : dl_fail(err, DL_EINVAL,
					       "DBC message %s carries both gyro and accelerometer data",
					       m->name);
	}
	return dl_fail(err, DL_EINVAL, "too many CAN messages in use");
}

static const struct slot *table_find(const struct decoder *d, uint32_t k)
{
	for (unsigned h = hash_key(k), n = 0; n < DEC_HASH; h = (h + 1) & (DEC_HASH - 1), n++) {
		const struct slot *s = &d->table[h];
		if (s->kind == SLOT_FREE)
			return NULL;
		if (s->key == k)
			return s;
	}
	return NULL;
}

/* The signal of message m with DitherlabRole `role`, else the one whose
 * name ends in `suffix`. */
static const struct dbc_signal *role_signal(const struct dbc *db, const struct dbc_message *m,
					    const char *role, const char *suffix)
{
	size_t ls = strlen(suffix);
	for (int i = 0; i < m->n_signals; i++) {
		const char *r = dbc_attr(db, "DitherlabRole", DBC_OBJ_SIG, m, &m->sig[i]);
		if (r && !strcmp(r, role))
			return &m->sig[i];
	}
	for (int i = 0; i < m->n_signals; i++) {
		size_t n = strlen(m->sig[i].name);
		if (n >= ls && !strcmp(m->sig[i].name + n - ls, suffix))
			return &m->sig[i];
	}
	return NULL;
}

static int check_count_signal(const struct dbc_message *m, const struct dbc_signal *s,
			      const char *what, struct dl_err *err)
{
	if (s->valtype != DBC_INT)
		return dl_fail(err, DL_EINVAL,
			       "DBC signal %s (%s): float signals cannot hold raw counts", s->name,
			       what);
	if (s->length > 32 || (s->length == 32 && !s->is_signed))
		return dl_fail(err, DL_EINVAL,
			       "DBC signal %s (%s): %d bits do not fit 32-bit signed counts",
			       s->name, what, s->length);
	if (s->mux_value >= 0 || s->n_mux_ranges)
		return dl_fail(
			err, DL_EINVAL,
			"DBC signal %s (%s) is multiplexed; sample signals must be in every frame of %s",
			s->name, what, m->name);
	return 0;
}

/* Finds channel c's signals: S itself, or S_0..S_{N-1}.  Returns N, or a
 * DL_E* code. */
static int find_channel_signals(const struct dbc *db, const struct cht_channel *c,
				const struct dbc_message **msg, const struct dbc_signal **sig,
				struct dl_err *err)
{
	const struct dbc_signal *s = dbc_find_signal(db, c->signal, msg);
	if (s) {
		sig[0] = s;
		return 1;
	}
	int n = 0;
	char name[DBC_NAME_LEN + 16];
	for (; n < DEC_MAX_SAMPLES; n++) {
		const struct dbc_message *m;
		snprintf(name, sizeof(name), "%s_%d", c->signal, n);
		s = dbc_find_signal(db, name, &m);
		if (!s)
			break;
		if (n && m != *msg)
			return dl_fail(err, DL_EINVAL,
				       "channel %s: DBC signal %s is in message %s, %s_0 in %s",
				       c->name, name, m->name, c->signal, (*msg)->name);
		*msg = m;
		sig[n] = s;
	}
	if (!n)
		return dl_fail(err, DL_EINVAL,
			       "channel %s: the DBC has no signal %s (nor %s_0, %s_1, ...)",
			       c->name, c->signal, c->signal, c->signal);
	return n;
}

static int add_channel(struct decoder *d, const struct cht_channel *c, struct dl_err *err)
{
	const struct dbc_message *m = NULL;
	const struct dbc_signal *sig[DEC_MAX_SAMPLES];
	int n = find_channel_signals(d->db, c, &m, sig, err);
	if (n < 0)
		return n;
	for (int k = 0; k < n; k++) {
		int rc = check_count_signal(m, sig[k], c->name, err);
		if (rc)
			return rc;
	}
	int si = 0;
	while (si < d->n_streams && d->stream[si].msg != m)
		si++;
	struct dec_stream *s = &d->stream[si];
	if (si == d->n_streams) {
		if (si == CHT_MAX_POINTS)
			return dl_fail(err, DL_EINVAL, "more than %d accelerometer messages",
				       CHT_MAX_POINTS);
		memset(s, 0, sizeof(*s));
		s->msg = m;
		s->n_samples = n;
		s->index_sig = role_signal(d->db, m, "sample_index", "_SAMPLE_INDEX");
		s->status_sig = role_signal(d->db, m, "status", "_STATUS");
		if (!s->index_sig)
			return dl_fail(
				err, DL_EINVAL,
				"DBC message %s carries channel %s but no sample index signal (DitherlabRole \"sample_index\" or a name ending in _SAMPLE_INDEX)",
				m->name, c->name);
		if (s->index_sig->valtype != DBC_INT || s->index_sig->is_signed)
			return dl_fail(err, DL_EINVAL,
				       "DBC signal %s: a sample index must be an unsigned integer",
				       s->index_sig->name);
		s->sig = dl_calloc((size_t)(CHT_MAX_CHANNELS * n), sizeof(*s->sig));
		d->n_streams++;
		if (table_add(d, m, SLOT_STREAM, si, err))
			return err->code;
	}
	if (n != s->n_samples)
		return dl_fail(err, DL_EINVAL,
			       "channel %s has %d samples per frame in %s, other channels there %d",
			       c->name, n, m->name, s->n_samples);
	if ((s->n_ch + 1) * n > DEC_MAX_VALUES)
		return dl_fail(err, DL_EINVAL, "DBC message %s carries more than %d samples",
			       m->name, DEC_MAX_VALUES);
	for (int k = 0; k < n; k++)
		s->sig[s->n_ch * n + k] = sig[k];
	s->ch[s->n_ch++] = c->index;
	int ps = d->point_stream[c->point];
	if (ps >= 0 && ps != si)
		return dl_fail(err, DL_EINVAL, "point %d is split across DBC messages %s and %s",
			       c->point, d->stream[ps].msg->name, m->name);
	if (ps < 0) {
		d->point_stream[c->point] = si;
		s->points[s->n_points++] = c->point;
	}
	return 0;
}

static int add_gyro(struct decoder *d, const struct cht_gyro *g, struct dl_err *err)
{
	struct dec_gyro *dg = &d->gyro[g->index];
	dg->angle_sig = dbc_find_signal(d->db, g->signal, &dg->msg);
	if (!dg->angle_sig)
		return dl_fail(err, DL_EINVAL, "gyro %s: the DBC has no signal %s", g->name,
			       g->signal);
	int rc = check_count_signal(dg->msg, dg->angle_sig, g->name, err);
	if (rc)
		return rc;
	dg->second_sig = role_signal(d->db, dg->msg, "second_index", "_SECOND");
	if (!dg->second_sig || dg->second_sig->valtype != DBC_INT || dg->second_sig->is_signed)
		return dl_fail(
			err, DL_EINVAL,
			"DBC message %s carries gyro %s but no unsigned second index signal (DitherlabRole \"second_index\" or a name ending in _SECOND)",
			dg->msg->name, g->name);
	return table_add(d, dg->msg, SLOT_GYRO, g->index, err);
}

/* The sample signals compiled, in the order dec_frame stores them. */
static void compile_stream(struct dec_stream *s)
{
	s->fast = dl_calloc((size_t)(s->n_ch * s->n_samples), sizeof(*s->fast));
	for (int c = 0; c < s->n_ch; c++)
		for (int k = 0; k < s->n_samples; k++)
			dbc_fast_signal_init(&s->fast[k * s->n_ch + c],
					     s->sig[c * s->n_samples + k]);
}

struct decoder *dec_create(const struct dbc *db, const struct chantab *t, struct dl_err *err)
{
	struct decoder *d = dl_calloc(1, sizeof(*d));
	d->db = db;
	d->t = t;
	for (int p = 0; p <= CHT_MAX_POINTS; p++)
		d->point_stream[p] = -1;
	for (int i = 0; i < t->n_channels; i++)
		if (add_channel(d, &t->ch[i], err))
			goto fail;
	for (int g = 0; g < t->n_gyros; g++)
		if (add_gyro(d, &t->gyro[g], err))
			goto fail;
	d->n_gyros = t->n_gyros;
	for (int i = 0; i < d->n_streams; i++)
		compile_stream(&d->stream[i]);
	return d;
fail:
	dec_destroy(d);
	return NULL;
}

void dec_destroy(struct decoder *d)
{
	if (!d)
		return;
	for (int i = 0; i < d->n_streams; i++) {
		free(d->stream[i].sig);
		free(d->stream[i].fast);
	}
	free(d);
}

int dec_n_streams(const struct decoder *d)
{
	return d->n_streams;
}

const struct dec_stream *dec_stream(const struct decoder *d, int i)
{
	return i >= 0 && i < d->n_streams ? &d->stream[i] : NULL;
}

const struct dec_gyro *dec_gyro(const struct decoder *d, int g)
{
	return g >= 0 && g < d->n_gyros ? &d->gyro[g] : NULL;
}

int dec_stream_of_point(const struct decoder *d, int point)
{
	return point >= 1 && point <= CHT_MAX_POINTS ? d->point_stream[point] : -1;
}

/* Extends an index of `bits` bits to 64 bits, nearest to the last one. */
static int64_t unwrap(struct unwrap *u, uint64_t raw, int bits)
{
	if (!u->seen || bits >= 63) {
		u->seen = true;
		u->last = (int64_t)raw;
		return u->last;
	}
	uint64_t mod = UINT64_C(1) << bits, half = mod >> 1;
	uint64_t lastlow = (uint64_t)u->last & (mod - 1);
	int64_t delta = (int64_t)((raw - lastlow) & (mod - 1));
	if ((uint64_t)delta >= half)
		delta -= (int64_t)mod;
	int64_t v = u->last + delta;
	if (v < 0)
		v = (int64_t)raw;
	if (v > u->last)
		u->last = v;
	return v;
}

static enum dec_kind malformed(struct dec_result *r, const char *fmt, int a, int b)
{
	r->kind = DEC_MALFORMED;
	snprintf(r->why, sizeof(r->why), fmt, a, b);
	return r->kind;
}

static enum dec_kind check_shape(const struct cd_frame *f, const struct dbc_message *m,
				 struct dec_result *r)
{
	if (f->rtr)
		return malformed(r, "remote request for data message (%d/%d)", 0, 0);
	if (f->len != m->size)
		return malformed(r, "payload is %d bytes, DBC says %d", f->len, m->size);
	if (f->fd != m->fd)
		return malformed(r,
				 f->fd ? "CAN FD frame for a classic message%.0d%.0d"
				       : "classic frame for a CAN FD message%.0d%.0d",
				 0, 0);
	return 0;
}

enum dec_kind dec_frame(struct decoder *d, const struct cd_frame *f, struct dec_result *r)
{
	if (f->error)
		return r->kind = DEC_ERROR_FRAME;
	const struct slot *sl = table_find(d, msg_key(f->id, f->extended));
	if (!sl)
		return r->kind = DEC_UNKNOWN;
	if (sl->kind == SLOT_GYRO) {
		const struct dec_gyro *g = &d->gyro[sl->index];
		if (check_shape(f, g->msg, r))
			return r->kind;
		r->kind = DEC_RLG;
		r->gyro = sl->index;
		r->first = unwrap(&d->gw[sl->index], dbc_get_raw(g->second_sig, f->data),
				  g->second_sig->length);
		r->angle = (int32_t)dbc_raw_to_int(g->angle_sig,
						   dbc_get_raw(g->angle_sig, f->data));
		return r->kind;
	}
	const struct dec_stream *s = &d->stream[sl->index];
	if (check_shape(f, s->msg, r))
		return r->kind;
	r->kind = DEC_ACCEL;
	r->stream = sl->index;
	r->first = unwrap(&d->sw[sl->index], dbc_get_raw(s->index_sig, f->data),
			  s->index_sig->length);
	r->status = s->status_sig ? (uint32_t)dbc_get_raw(s->status_sig, f->data) : 0;
	for (int j = 0, n = s->n_ch * s->n_samples; j < n; j++)
		r->values[j] = (int32_t)dbc_fast_get_int(&s->fast[j], f->data);
	return r->kind;
}

static void frame_shell(const struct dbc_message *m, struct cd_frame *f)
{
	memset(f->data, 0, sizeof(f->data));
	f->id = m->id;
	f->extended = m->extended;
	f->fd = m->fd;
	f->flags = m->fd ? CD_BRS : 0;
	f->len = (uint8_t)m->size;
	f->rtr = f->error = false;
	f->raw_dlc = 0;
	f->dir = 0;
}

void dec_encode_accel(const struct decoder *d, int si, int64_t first, uint32_t status,
		      const int32_t *values, struct cd_frame *f)
{
	const struct dec_stream *s = &d->stream[si];
	frame_shell(s->msg, f);
	dbc_set_raw(s->index_sig, f->data, (uint64_t)first);
	if (s->status_sig)
		dbc_set_raw(s->status_sig, f->data, status);
	for (int c = 0; c < s->n_ch; c++)
		for (int k = 0; k < s->n_samples; k++)
			dbc_set_raw(s->sig[c * s->n_samples + k], f->data,
				    (uint64_t)(int64_t)values[k * s->n_ch + c]);
}

void dec_encode_rlg(const struct decoder *d, int g, int64_t second, int32_t angle,
		    struct cd_frame *f)
{
	const struct dec_gyro *dg = &d->gyro[g];
	frame_shell(dg->msg, f);
	dbc_set_raw(dg->second_sig, f->data, (uint64_t)second);
	dbc_set_raw(dg->angle_sig, f->data, (uint64_t)(int64_t)angle);
}

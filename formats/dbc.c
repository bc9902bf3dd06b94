/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dbc.c - DBC reader: a small tokenizer over the whole text (strings may
 * span lines, as CM_ comments do), one parser function per statement kind
 * that ditherlab uses, and a skipper for the rest.  Signal layouts are
 * checked against the message size and turned into (first byte, byte
 * count, shift) so that extraction is a few loads and shifts, not a loop
 * over bits: the importer decodes millions of 24-bit samples per second.
 * Every lookup while parsing (message by ID or name, signal by name,
 * attribute value by object) goes through a hash table, so a DBC of 100k
 * signals parses in linear time; signals that share payload bits in the
 * same frame (over the sample index, say) are refused.
 *
 * Debian packages no DBC parser for C (cantools and canmatrix are Python;
 * canmatrix reads our DBC back in the tests).
 */
#include "dbc.h"

#include <ctype.h>
#include <math.h>
#include <endian.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------ storage */

struct attr_def {
	char *name;
	enum dbc_obj obj;
	bool is_enum;
	int n_enums;
	char **enums;
	char *def; /* BA_DEF_DEF_ value, or NULL */
};

struct attr_val {
	int def;
	enum dbc_obj obj;
	int msg, sig; /* indices, -1 when not applicable */
	char *node;   /* BU_/EV_ name */
	char *value;
};

struct msg_key {
	uint32_t key; /* id | extended << 31 */
	int index;
};

/* Open addressing from a 64-bit hash to a value (an index, or a message
 * and signal index packed); the caller compares keys, so one kind of
 * table serves IDs, names and attribute objects. */
struct htab {
	uint64_t *hash;
	int64_t *val;
	size_t cap, n;
};

struct dbc {
	int n_msgs, cap_msgs;
	struct dbc_message *msgs;
	int *cap_sigs; /* allocated signals of each message */
	struct htab by_id, by_name, sigs, attrs;
	int n_defs, cap_defs;
	struct attr_def *defs;
	int n_vals, cap_vals;
	struct attr_val *vals;
	struct msg_key *keys; /* sorted, for dbc_find_message */
	char *comment;
};

/* ------------------------------------------------------------ hashing */

static uint64_t mix(uint64_t h)
{
	h ^= h >> 33;
	h *= 0xff51afd7ed558ccdULL;
	h ^= h >> 33;
	return h | 1; /* 0 marks a free slot */
}

static uint64_t hash_str(const char *s, uint64_t seed)
{
	uint64_t h = 1469598103934665603ULL ^ seed;

	while (*s)
		h = (h ^ (unsigned char)*s++) * 1099511628211ULL;
	return mix(h);
}

/* Index of the first slot for hash hv that is free or whose value is the
 * key (eq); the table has free slots. */
static size_t ht_slot(const struct htab *h, uint64_t hv,
		      bool (*eq)(const struct dbc *, int64_t, const void *), const struct dbc *db,
		      const void *key)
{
	size_t i = hv & (h->cap - 1);

	while (h->hash[i] && !(h->hash[i] == hv && eq(db, h->val[i], key)))
		i = (i + 1) & (h->cap - 1);
	return i;
}

/* The value stored for key, or -1. */
static int64_t ht_get(const struct htab *h, uint64_t hv,
		      bool (*eq)(const struct dbc *, int64_t, const void *), const struct dbc *db,
		      const void *key)
{
	size_t i;

	if (!h->cap)
		return -1;
	i = ht_slot(h, hv, eq, db, key);
	return h->hash[i] ? h->val[i] : -1;
}

static void ht_grow(struct htab *h)
{
	struct htab old = *h;

	h->cap = old.cap ? 2 * old.cap : 64;
	h->hash = dl_calloc(h->cap, sizeof(*h->hash));
	h->val = dl_calloc(h->cap, sizeof(*h->val));
	for (size_t i = 0; i < old.cap; i++)
		if (old.hash[i]) {
			size_t j = old.hash[i] & (h->cap - 1);
			while (h->hash[j])
				j = (j + 1) & (h->cap - 1);
			h->hash[j] = old.hash[i];
			h->val[j] = old.val[i];
		}
	free(old.hash);
	free(old.val);
}

/* Stores val for key, replacing what was stored for it. */
static void ht_put(struct htab *h, uint64_t hv,
		   bool (*eq)(const struct dbc *, int64_t, const void *), const struct dbc *db,
		   const void *key, int64_t val)
{
	size_t i;

	if (2 * (h->n + 1) > h->cap)
		ht_grow(h);
	i = ht_slot(h, hv, eq, db, key);
	h->n += !h->hash[i];
	h->hash[i] = hv;
	h->val[i] = val;
}

static void ht_free(struct htab *h)
{
	free(h->hash);
	free(h->val);
}

/* Keys: a message ID (id | extended << 31), a message name, a signal of a
 * message (packed mi << 32 | si), an attribute value's object. */
struct sig_key {
	int mi;
	const char *name;
};

static uint32_t msg_key_of(const struct dbc_message *m)
{
	return m->id | (m->extended ? 1u << 31 : 0);
}

static bool eq_id(const struct dbc *db, int64_t v, const void *key)
{
	return msg_key_of(&db->msgs[v]) == *(const uint32_t *)key;
}

static bool eq_name(const struct dbc *db, int64_t v, const void *key)
{
	return !strcmp(db->msgs[v].name, key);
}

static bool eq_sig(const struct dbc *db, int64_t v, const void *key)
{
	const struct sig_key *k = key;
	return (int)(v >> 32) == k->mi &&
	       !strcmp(db->msgs[k->mi].sig[v & 0xFFFFFFFF].name, k->name);
}

static uint64_t sig_hash(int mi, const char *name)
{
	return hash_str(name, mix((uint64_t)mi + 1));
}

/* ------------------------------------------------------------ tokenizer */

enum tok_type { T_EOF, T_IDENT, T_NUM, T_STR, T_PUNCT };

struct tok {
	enum tok_type type;
	const char *s;
	size_t n;
	int line;
	bool bol;      /* first token on its line */
	bool indented; /* ... and preceded by white space */
};

struct lexer {
	const char *p, *end;
	int line;
	bool bol, indented;
	struct tok cur;
	bool have;
	const char *name;
	struct dl_err *err;
};

static int lex_fail(struct lexer *lx, int line, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

static int lex_fail(struct lexer *lx, int line, const char *fmt, ...)
{
	char buf[768];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof(buf), fmt, ap);
	va_end(ap);
	for (char *c = buf; *c; c++) /* an error is one line */
		if (*c == '\n' || *c == '\r')
			*c = ' ';
	return dl_fail(lx->err, DL_EINVAL, "%s:%d: %s", lx->name, line, buf);
}

static bool is_ident_start(int c)
{
	return isalpha(c) || c == '_';
}
static bool is_ident_char(int c)
{
	return isalnum(c) || c == '_';
}

static const char *scan_number(const char *p, const char *end)
{
	while (p < end && isdigit((unsigned char)*p))
		p++;
	if (p < end && *p == '.') {
		p++;
		while (p < end && isdigit((unsigned char)*p))
			p++;
	}
	if (p < end && (*p == 'e' || *p == 'E')) {
		const char *q = p + 1;
		if (q < end && (*q == '+' || *q == '-'))
			q++;
		if (q < end && isdigit((unsigned char)*q)) {
			while (q < end && isdigit((unsigned char)*q))
				q++;
			p = q;
		}
	}
	return p;
}

/* Reads the next token into lx->cur.  Returns 0 / DL_EINVAL for an
 * unterminated string. */
static int lex_read(struct lexer *lx)
{
	const char *p = lx->p;
	while (p < lx->end) {
		if (*p == '\n') {
			lx->line++;
			lx->bol = true;
			lx->indented = false;
		} else if (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\f' || *p == '\v') {
			if (lx->bol)
				lx->indented = true;
		} else {
			break;
		}
		p++;
	}
	struct tok *t = &lx->cur;
	t->line = lx->line;
	t->bol = lx->bol;
	t->indented = lx->indented;
	t->s = p;
	lx->bol = false;
	if (p >= lx->end) {
		t->type = T_EOF;
		t->n = 0;
		lx->p = p;
		return 0;
	}
	unsigned char c = (unsigned char)*p;
	if (is_ident_start(c)) {
		const char *q = p + 1;
		while (q < lx->end && is_ident_char((unsigned char)*q))
			q++;
		t->type = T_IDENT;
		t->n = (size_t)(q - p);
	} else if (isdigit(c) || (c == '.' && p + 1 < lx->end && isdigit((unsigned char)p[1]))) {
		const char *q = scan_number(p, lx->end);
		t->type = T_NUM;
		t->n = (size_t)(q - p);
	} else if (c == '"') {
		const char *q = p + 1;
		int line = lx->line;
		while (q < lx->end && *q != '"') {
			if (*q == '\\' && q + 1 < lx->end)
				q++;
			if (*q == '\n')
				lx->line++;
			q++;
		}
		if (q >= lx->end)
			return lex_fail(lx, line, "string is not terminated");
		t->type = T_STR;
		t->s = p + 1;
		t->n = (size_t)(q - p - 1);
		p = q; /* the closing quote is consumed below */
		t->line = line;
		lx->p = p + 1;
		return 0;
	} else {
		t->type = T_PUNCT;
		t->n = 1;
	}
	lx->p = p + t->n;
	return 0;
}

static int peek(struct lexer *lx, struct tok **t)
{
	if (!lx->have) {
		int rc = lex_read(lx);
		if (rc)
			return rc;
		lx->have = true;
	}
	*t = &lx->cur;
	return 0;
}

static int next(struct lexer *lx, struct tok *out)
{
	struct tok *t;
	int rc = peek(lx, &t);
	if (rc)
		return rc;
	*out = *t;
	lx->have = false;
	return 0;
}

static bool tok_is(const struct tok *t, const char *s)
{
	return t->n == strlen(s) && !memcmp(t->s, s, t->n);
}

static bool tok_punct(const struct tok *t, char c)
{
	return t->type == T_PUNCT && t->s[0] == c;
}

/* A token for a one-line message: at most 40 characters, line breaks
 * and other control characters as \n, \r, \xNN; a string that runs over
 * a line end says so (most likely its closing quote is missing). */
static const char *tok_desc(const struct tok *t, char *buf, size_t n)
{
	size_t k = 0, shown = t->n > 40 ? 40 : t->n;
	bool spans = t->type == T_STR && memchr(t->s, '\n', t->n);
	if (t->type == T_EOF)
		return "end of file";
	buf[k++] = '\'';
	for (size_t i = 0; i < shown && k + 8 < n; i++) {
		unsigned char c = (unsigned char)t->s[i];
		if (c == '\n' || c == '\r')
			k += (size_t)snprintf(buf + k, n - k, "\\%c", c == '\n' ? 'n' : 'r');
		else if (c < 0x20 || c == 0x7F)
			k += (size_t)snprintf(buf + k, n - k, "\\x%02X", c);
		else
			buf[k++] = (char)c;
	}
	snprintf(buf + k, n - k, "'%s",
		 spans ? " (a string from this line runs past its end: missing '\"'?)" : "");
	return buf;
}

static int expect_punct(struct lexer *lx, char c, const char *what)
{
	struct tok t;
	char b[256];
	int rc = next(lx, &t);
	if (rc)
		return rc;
	if (!tok_punct(&t, c))
		return lex_fail(lx, t.line, "%s: expected '%c', got %s", what, c,
				tok_desc(&t, b, sizeof(b)));
	return 0;
}

/* The next token, which must be of `type` (desc: "a name", ...). */
static int expect_type(struct lexer *lx, struct tok *t, enum tok_type type, const char *desc,
		       const char *what)
{
	char b[256];
	int rc = next(lx, t);
	if (rc)
		return rc;
	if (t->type != type)
		return lex_fail(lx, t->line, "%s: expected %s, got %s", what, desc,
				tok_desc(t, b, sizeof(b)));
	return 0;
}

static int expect_ident(struct lexer *lx, char *out, size_t n, const char *what)
{
	struct tok t;
	int rc = expect_type(lx, &t, T_IDENT, "a name", what);
	if (rc)
		return rc;
	if (t.n >= n)
		return lex_fail(lx, t.line, "%s: name '%.*s...' is longer than %zu characters",
				what, 40, t.s, n - 1);
	memcpy(out, t.s, t.n);
	out[t.n] = 0;
	return 0;
}

/* Unescaped copy of a string token. */
static char *tok_strdup(const struct tok *t)
{
	char *s = dl_malloc(t->n + 1), *o = s;
	for (size_t i = 0; i < t->n; i++) {
		if (t->s[i] == '\\' && i + 1 < t->n)
			i++;
		*o++ = t->s[i];
	}
	*o = 0;
	return s;
}

static int expect_string(struct lexer *lx, char **out, const char *what)
{
	struct tok t;
	int rc = expect_type(lx, &t, T_STR, "a quoted string", what);
	if (rc)
		return rc;
	*out = tok_strdup(&t);
	return 0;
}

/* A number with an optional sign: the sign is a separate token. */
static int expect_number(struct lexer *lx, double *v, char *text, size_t n, const char *what)
{
	struct tok t;
	char b[256], buf[80];
	int rc = next(lx, &t);
	bool neg = false;
	if (rc)
		return rc;
	if (tok_punct(&t, '-') || tok_punct(&t, '+')) {
		neg = t.s[0] == '-';
		if ((rc = next(lx, &t)))
			return rc;
	}
	if (t.type != T_NUM || t.n >= sizeof(buf) - 2)
		return lex_fail(lx, t.line, "%s: expected a number, got %s", what,
				tok_desc(&t, b, sizeof(b)));
	snprintf(buf, sizeof(buf), "%s%.*s", neg ? "-" : "", (int)t.n, t.s);
	*v = strtod(buf, NULL);
	if (text)
		dl_strlcpy(text, buf, n);
	return 0;
}

/* A non-negative integer that fits in 32 bits (IDs, sizes, bit numbers). */
static int expect_uint(struct lexer *lx, uint64_t max, uint64_t *v, const char *what)
{
	struct tok t;
	int rc = expect_type(lx, &t, T_NUM, "an integer", what);
	if (rc)
		return rc;
	uint64_t x = 0;
	for (size_t i = 0; i < t.n; i++) {
		if (!isdigit((unsigned char)t.s[i]))
			return lex_fail(lx, t.line, "%s: %.*s is not an integer", what, (int)t.n,
					t.s);
		x = x * 10 + (uint64_t)(t.s[i] - '0');
		if (x > max)
			return lex_fail(lx, t.line, "%s: %.*s is out of range (max %llu)", what,
					(int)t.n, t.s, (unsigned long long)max);
	}
	*v = x;
	return 0;
}

/* Skips the rest of a statement: up to and including ';', or up to the
 * next line that starts with a keyword. */
static bool looks_like_keyword(const struct tok *t)
{
	if (t->type != T_IDENT || !t->bol)
		return false;
	if (tok_is(t, "VERSION"))
		return true;
	for (size_t i = 0; i < t->n; i++)
		if (!isupper((unsigned char)t->s[i]) && t->s[i] != '_')
			return false;
	return t->s[t->n - 1] == '_';
}

static int skip_statement(struct lexer *lx)
{
	struct tok *t;
	int rc;
	for (;;) {
		if ((rc = peek(lx, &t)))
			return rc;
		if (t->type == T_EOF || looks_like_keyword(t))
			return 0;
		lx->have = false;
		if (tok_punct(t, ';'))
			return 0;
	}
}

/* Skips tokens until the next token at the start of a line. */
static int skip_line(struct lexer *lx, bool stop_at_unindented_only)
{
	struct tok *t;
	int rc;
	for (;;) {
		if ((rc = peek(lx, &t)))
			return rc;
		if (t->type == T_EOF)
			return 0;
		if (t->bol && (!stop_at_unindented_only || !t->indented))
			return 0;
		lx->have = false;
	}
}

static int end_statement(struct lexer *lx, const char *what)
{
	return expect_punct(lx, ';', what);
}

/* ------------------------------------------------------------ parsing */

struct parser {
	struct lexer lx;
	struct dbc *db;
	int cur_msg; /* message that SG_ lines belong to, or -1 */
};

static void *grow(void *p, int *cap, int need, size_t size)
{
	if (need <= *cap)
		return p;
	int n = *cap ? *cap * 2 : 16;
	while (n < need)
		n *= 2;
	*cap = n;
	return dl_realloc(p, (size_t)n * size);
}

static int find_msg_index(const struct dbc *db, uint64_t file_id)
{
	uint32_t key = (uint32_t)(file_id & 0x9FFFFFFFu);
	return (int)ht_get(&db->by_id, mix(key), eq_id, db, &key);
}

/* Index of signal `name` of message mi, or -1. */
static int find_sig_index(const struct dbc *db, int mi, const char *name)
{
	struct sig_key k = { mi, name };
	int64_t v = ht_get(&db->sigs, sig_hash(mi, name), eq_sig, db, &k);
	return v < 0 ? -1 : (int)(v & 0xFFFFFFFF);
}

/* Message id then signal name, as in CM_ SG_, VAL_, SIG_VALTYPE_, BA_. */
static int parse_msg_ref(struct parser *ps, const char *what, int *mi)
{
	uint64_t id;
	struct tok *t;
	int rc = peek(&ps->lx, &t);
	int line = rc ? 0 : t->line;
	if (rc || (rc = expect_uint(&ps->lx, 0xFFFFFFFFu, &id, what)))
		return rc;
	*mi = find_msg_index(ps->db, id);
	if (*mi < 0)
		return lex_fail(&ps->lx, line,
				"%s refers to message %llu, which is not defined by a BO_ line",
				what, (unsigned long long)id);
	return 0;
}

static int parse_sig_ref(struct parser *ps, const char *what, int *mi, int *si)
{
	char name[DBC_NAME_LEN];
	int rc = parse_msg_ref(ps, what, mi);
	int line = ps->lx.cur.line;
	if (rc || (rc = expect_ident(&ps->lx, name, sizeof(name), what)))
		return rc;
	if ((*si = find_sig_index(ps->db, *mi, name)) >= 0)
		return 0;
	return lex_fail(&ps->lx, line, "%s refers to signal %s, which message %s does not have",
			what, name, ps->db->msgs[*mi].name);
}

static int parse_bo(struct parser *ps, int line)
{
	struct dbc *db = ps->db;
	uint64_t id, size;
	int rc;
	struct dbc_message m = { 0 };
	m.line = line;
	m.mux_switch = -1;
	if ((rc = expect_uint(&ps->lx, 0xFFFFFFFFu, &id, "BO_")) ||
	    (rc = expect_ident(&ps->lx, m.name, sizeof(m.name), "BO_")) ||
	    (rc = expect_punct(&ps->lx, ':', "BO_")) ||
	    (rc = expect_uint(&ps->lx, 0xFFFF, &size, "BO_ size")))
		return rc;
	struct tok *t;
	if ((rc = peek(&ps->lx, &t)))
		return rc;
	if (t->type == T_IDENT && !t->bol &&
	    (rc = expect_ident(&ps->lx, m.transmitter, sizeof(m.transmitter), "BO_ transmitter")))
		return rc;
	m.extended = (id & 0x80000000u) != 0;
	m.id = (uint32_t)(id & 0x1FFFFFFFu);
	if (!m.extended && m.id > 0x7FF)
		return lex_fail(
			&ps->lx, line,
			"BO_ %s: standard ID 0x%X is above 0x7FF (set bit 31 for an extended ID)",
			m.name, m.id);
	if (!m.extended && (id & 0x60000000u))
		return lex_fail(&ps->lx, line, "BO_ %s: ID %llu has flag bits set", m.name,
				(unsigned long long)id);
	if (size > DBC_MAX_PAYLOAD)
		return lex_fail(&ps->lx, line, "BO_ %s: size %llu bytes is more than 64", m.name,
				(unsigned long long)size);
	m.size = (int)size;
	if (!strcmp(m.name, "VECTOR__INDEPENDENT_SIG_MSG")) {
		/* pseudo-message holding unused signals: parse its SG_ lines
		 * into nothing */
		ps->cur_msg = -2;
		return 0;
	}
	if (find_msg_index(db, id) >= 0)
		return lex_fail(&ps->lx, line, "BO_ %s: ID %llu is defined twice", m.name,
				(unsigned long long)id);
	int other = (int)ht_get(&db->by_name, hash_str(m.name, 0), eq_name, db, m.name);
	if (other >= 0)
		return lex_fail(&ps->lx, line,
				"BO_ %s: message name is defined twice (also ID %u at line %d)",
				m.name, db->msgs[other].id, db->msgs[other].line);
	int cap = db->cap_msgs;
	db->msgs = grow(db->msgs, &db->cap_msgs, db->n_msgs + 1, sizeof(m));
	if (db->cap_msgs != cap)
		db->cap_sigs = dl_realloc(db->cap_sigs,
					  (size_t)db->cap_msgs * sizeof(*db->cap_sigs));
	db->msgs[db->n_msgs] = m;
	db->cap_sigs[db->n_msgs] = 0;
	uint32_t key = msg_key_of(&m);
	ht_put(&db->by_id, mix(key), eq_id, db, &key, db->n_msgs);
	ht_put(&db->by_name, hash_str(m.name, 0), eq_name, db, m.name, db->n_msgs);
	ps->cur_msg = db->n_msgs++;
	return 0;
}

static int parse_mux_indicator(struct parser *ps, const struct tok *t, struct dbc_signal *s)
{
	if (tok_is(t, "M")) {
		s->mux_switch = true;
		return 0;
	}
	if (t->n >= 2 && t->s[0] == 'm' && isdigit((unsigned char)t->s[1])) {
		size_t i = 1;
		int64_t v = 0;
		while (i < t->n && isdigit((unsigned char)t->s[i]) && v < (1LL << 40))
			v = v * 10 + (t->s[i++] - '0');
		if (i == t->n || (i + 1 == t->n && t->s[i] == 'M')) {
			s->mux_value = v;
			s->mux_switch = i + 1 == t->n;
			return 0;
		}
	}
	return lex_fail(&ps->lx, t->line,
			"SG_ %s: '%.*s' is not a multiplexer indicator (M, mN or mNM)", s->name,
			(int)t->n, t->s);
}

/* The receivers: names separated by commas, up to the end of the line. */
static int parse_receivers(struct parser *ps, struct dbc_signal *s)
{
	char buf[1024] = "", b[256];
	size_t len = 0;
	struct tok *t;
	int rc;
	for (;;) {
		if ((rc = peek(&ps->lx, &t)))
			return rc;
		if (t->type == T_EOF || t->bol)
			break;
		if (t->type == T_IDENT && len + t->n + 2 < sizeof(buf)) {
			if (len)
				buf[len++] = ',';
			memcpy(buf + len, t->s, t->n);
			len += t->n;
			buf[len] = 0;
		} else if (!tok_punct(t, ',') && t->type != T_IDENT) {
			return lex_fail(&ps->lx, t->line,
					"SG_ %s: unexpected %s in the receiver list", s->name,
					tok_desc(t, b, sizeof(b)));
		}
		ps->lx.have = false;
	}
	s->receivers = dl_strdup(buf);
	return 0;
}

static int parse_sg(struct parser *ps, int line)
{
	struct dbc_signal s = { 0 };
	struct tok t, *pt;
	uint64_t start, len, order;
	char *unit = NULL;
	int rc;
	s.line = line;
	s.mux_value = -1;
	if (ps->cur_msg == -1)
		return lex_fail(&ps->lx, line, "SG_ outside a message (no BO_ line before it)");
	if ((rc = expect_ident(&ps->lx, s.name, sizeof(s.name), "SG_")) ||
	    (rc = peek(&ps->lx, &pt)))
		return rc;
	if (pt->type == T_IDENT) {
		if ((rc = next(&ps->lx, &t)) || (rc = parse_mux_indicator(ps, &t, &s)))
			return rc;
	}
	if ((rc = expect_punct(&ps->lx, ':', "SG_")) ||
	    (rc = expect_uint(&ps->lx, 511, &start, "SG_ start bit")) ||
	    (rc = expect_punct(&ps->lx, '|', "SG_")) ||
	    (rc = expect_uint(&ps->lx, 64, &len, "SG_ length")) ||
	    (rc = expect_punct(&ps->lx, '@', "SG_")) ||
	    (rc = expect_uint(&ps->lx, 1, &order, "SG_ byte order")))
		return rc;
	if ((rc = next(&ps->lx, &t)))
		return rc;
	if (!tok_punct(&t, '+') && !tok_punct(&t, '-'))
		return lex_fail(&ps->lx, t.line, "SG_ %s: expected '+' or '-' after the byte order",
				s.name);
	s.is_signed = t.s[0] == '-';
	if ((rc = expect_punct(&ps->lx, '(', "SG_")) ||
	    (rc = expect_number(&ps->lx, &s.factor, NULL, 0, "SG_ factor")) ||
	    (rc = expect_punct(&ps->lx, ',', "SG_")) ||
	    (rc = expect_number(&ps->lx, &s.offset, NULL, 0, "SG_ offset")) ||
	    (rc = expect_punct(&ps->lx, ')', "SG_")) || (rc = expect_punct(&ps->lx, '[', "SG_")) ||
	    (rc = expect_number(&ps->lx, &s.min, NULL, 0, "SG_ minimum")) ||
	    (rc = expect_punct(&ps->lx, '|', "SG_")) ||
	    (rc = expect_number(&ps->lx, &s.max, NULL, 0, "SG_ maximum")) ||
	    (rc = expect_punct(&ps->lx, ']', "SG_")) ||
	    (rc = expect_string(&ps->lx, &unit, "SG_ unit")))
		return rc;
	dl_strlcpy(s.unit, unit, sizeof(s.unit));
	free(unit);
	if (len == 0)
		return lex_fail(&ps->lx, line, "SG_ %s: length 0", s.name);
	s.start = (int)start;
	s.length = (int)len;
	s.big_endian = order == 0;
	if ((rc = parse_receivers(ps, &s)))
		return rc;
	if (ps->cur_msg == -2) {
		free(s.receivers);
		return 0;
	}
	struct dbc *db = ps->db;
	struct dbc_message *m = &db->msgs[ps->cur_msg];
	if (find_sig_index(db, ps->cur_msg, s.name) >= 0) {
		free(s.receivers);
		return lex_fail(&ps->lx, line, "SG_ %s: defined twice in message %s", s.name,
				m->name);
	}
	m->sig = grow(m->sig, &db->cap_sigs[ps->cur_msg], m->n_signals + 1, sizeof(s));
	m->sig[m->n_signals] = s;
	struct sig_key k = { ps->cur_msg, m->sig[m->n_signals].name };
	ht_put(&db->sigs, sig_hash(ps->cur_msg, s.name), eq_sig, db, &k,
	       (int64_t)ps->cur_msg << 32 | m->n_signals);
	m->n_signals++;
	return 0;
}

static int parse_cm(struct parser *ps)
{
	struct tok t;
	char name[DBC_NAME_LEN];
	char **dst = NULL, *text = NULL;
	int mi, si, rc;
	struct tok *pt;
	if ((rc = peek(&ps->lx, &pt)))
		return rc;
	if (pt->type == T_STR) {
		dst = &ps->db->comment;
	} else {
		if ((rc = next(&ps->lx, &t)))
			return rc;
		if (tok_is(&t, "BO_")) {
			if ((rc = parse_msg_ref(ps, "CM_ BO_", &mi)))
				return rc;
			dst = &ps->db->msgs[mi].comment;
		} else if (tok_is(&t, "SG_")) {
			if ((rc = parse_sig_ref(ps, "CM_ SG_", &mi, &si)))
				return rc;
			dst = &ps->db->msgs[mi].sig[si].comment;
		} else if (tok_is(&t, "BU_") || tok_is(&t, "EV_")) {
			if ((rc = expect_ident(&ps->lx, name, sizeof(name), "CM_")))
				return rc;
		} else {
			return lex_fail(&ps->lx, t.line,
					"CM_: expected BU_, BO_, SG_, EV_ or a string");
		}
	}
	if ((rc = expect_string(&ps->lx, &text, "CM_")))
		return rc;
	if (dst) {
		free(*dst);
		*dst = text;
	} else {
		free(text);
	}
	return end_statement(&ps->lx, "CM_");
}

static enum dbc_obj obj_kind(const struct tok *t, bool *ok)
{
	*ok = true;
	if (tok_is(t, "BU_"))
		return DBC_OBJ_NODE;
	if (tok_is(t, "BO_"))
		return DBC_OBJ_MSG;
	if (tok_is(t, "SG_"))
		return DBC_OBJ_SIG;
	if (tok_is(t, "EV_"))
		return DBC_OBJ_ENV;
	*ok = false;
	return DBC_OBJ_NET;
}

static int find_def(const struct dbc *db, const char *name)
{
	for (int i = 0; i < db->n_defs; i++)
		if (!strcmp(db->defs[i].name, name))
			return i;
	return -1;
}

static int parse_ba_def(struct parser *ps, int line)
{
	struct attr_def d = { 0 };
	struct tok t, *pt;
	char type[16];
	bool ok;
	int rc;
	if ((rc = peek(&ps->lx, &pt)))
		return rc;
	if (pt->type == T_IDENT) {
		d.obj = obj_kind(pt, &ok);
		if (!ok)
			return lex_fail(&ps->lx, pt->line, "BA_DEF_: unknown object type '%.*s'",
					(int)pt->n, pt->s);
		ps->lx.have = false;
	}
	if ((rc = expect_string(&ps->lx, &d.name, "BA_DEF_")))
		return rc;
	if ((rc = expect_ident(&ps->lx, type, sizeof(type), "BA_DEF_ type")))
		goto fail;
	if (!strcmp(type, "ENUM")) {
		d.is_enum = true;
		for (;;) {
			if ((rc = next(&ps->lx, &t)))
				goto fail;
			if (tok_punct(&t, ';'))
				break;
			if (tok_punct(&t, ','))
				continue;
			if (t.type != T_STR) {
				rc = lex_fail(&ps->lx, t.line, "BA_DEF_ %s: expected an enum label",
					      d.name);
				goto fail;
			}
			d.enums = dl_realloc(d.enums, (size_t)(d.n_enums + 1) * sizeof(char *));
			d.enums[d.n_enums++] = tok_strdup(&t);
		}
	} else if (!strcmp(type, "INT") || !strcmp(type, "HEX") || !strcmp(type, "FLOAT") ||
		   !strcmp(type, "STRING")) {
		if ((rc = skip_statement(&ps->lx)))
			goto fail;
	} else {
		rc = lex_fail(&ps->lx, line, "BA_DEF_ %s: unknown type %s", d.name, type);
		goto fail;
	}
	if (find_def(ps->db, d.name) >= 0) {
		rc = lex_fail(&ps->lx, line, "BA_DEF_ %s: defined twice", d.name);
		goto fail;
	}
	ps->db->defs = grow(ps->db->defs, &ps->db->cap_defs, ps->db->n_defs + 1, sizeof(d));
	ps->db->defs[ps->db->n_defs++] = d;
	return 0;
fail:
	free(d.name);
	for (int i = 0; i < d.n_enums; i++)
		free(d.enums[i]);
	free(d.enums);
	return rc;
}

/* An attribute value: a string or a number (kept as text). */
static int parse_attr_value(struct parser *ps, char **out, const char *what)
{
	struct tok *pt;
	char text[80];
	double v;
	int rc = peek(&ps->lx, &pt);
	if (rc)
		return rc;
	if (pt->type == T_STR)
		return expect_string(&ps->lx, out, what);
	if ((rc = expect_number(&ps->lx, &v, text, sizeof(text), what)))
		return rc;
	*out = dl_strdup(text);
	return 0;
}

static int parse_ba_def_def(struct parser *ps, int line)
{
	char *name = NULL, *value = NULL;
	int rc;
	if ((rc = expect_string(&ps->lx, &name, "BA_DEF_DEF_")))
		return rc;
	if ((rc = parse_attr_value(ps, &value, "BA_DEF_DEF_")) ||
	    (rc = end_statement(&ps->lx, "BA_DEF_DEF_")))
		goto out;
	int d = find_def(ps->db, name);
	if (d < 0) {
		rc = lex_fail(&ps->lx, line, "BA_DEF_DEF_ %s: attribute has no BA_DEF_", name);
		goto out;
	}
	free(ps->db->defs[d].def);
	ps->db->defs[d].def = value;
	value = NULL;
out:
	free(name);
	free(value);
	return rc;
}

static uint64_t attr_hash(const struct attr_val *a)
{
	return mix(((uint64_t)a->def * 8 + a->obj) * 0x9E3779B97F4A7C15ULL ^
		   ((uint64_t)(a->msg + 1) << 32 | (uint32_t)(a->sig + 1)));
}

static bool eq_attr(const struct dbc *db, int64_t v, const void *key)
{
	const struct attr_val *a = &db->vals[v], *k = key;
	return a->def == k->def && a->obj == k->obj && a->msg == k->msg && a->sig == k->sig;
}

static int parse_ba(struct parser *ps, int line)
{
	struct attr_val a = { .msg = -1, .sig = -1 };
	char *name = NULL, node[DBC_NAME_LEN];
	struct tok *pt;
	bool ok;
	int rc;
	if ((rc = expect_string(&ps->lx, &name, "BA_")) || (rc = peek(&ps->lx, &pt)))
		goto out;
	a.obj = DBC_OBJ_NET;
	if (pt->type == T_IDENT) {
		a.obj = obj_kind(pt, &ok);
		if (!ok) {
			rc = lex_fail(&ps->lx, pt->line, "BA_ %s: unknown object type '%.*s'", name,
				      (int)pt->n, pt->s);
			goto out;
		}
		ps->lx.have = false;
		if (a.obj == DBC_OBJ_MSG)
			rc = parse_msg_ref(ps, "BA_ BO_", &a.msg);
		else if (a.obj == DBC_OBJ_SIG)
			rc = parse_sig_ref(ps, "BA_ SG_", &a.msg, &a.sig);
		else if (!(rc = expect_ident(&ps->lx, node, sizeof(node), "BA_")))
			a.node = dl_strdup(node);
		if (rc)
			goto out;
	}
	if ((rc = parse_attr_value(ps, &a.value, "BA_")) || (rc = end_statement(&ps->lx, "BA_")))
		goto out;
	a.def = find_def(ps->db, name);
	if (a.def < 0) {
		rc = lex_fail(&ps->lx, line, "BA_ %s: attribute has no BA_DEF_", name);
		goto out;
	}
	ps->db->vals = grow(ps->db->vals, &ps->db->cap_vals, ps->db->n_vals + 1, sizeof(a));
	ps->db->vals[ps->db->n_vals] = a;
	/* the last value given for an object is the one that counts */
	ht_put(&ps->db->attrs, attr_hash(&a), eq_attr, ps->db, &a, ps->db->n_vals);
	ps->db->n_vals++;
	a.node = a.value = NULL;
out:
	free(name);
	free(a.node);
	free(a.value);
	return rc;
}

static int parse_val(struct parser *ps)
{
	struct tok *pt;
	int mi, si, rc;
	if ((rc = peek(&ps->lx, &pt)))
		return rc;
	if (pt->type != T_NUM) /* environment variable values */
		return skip_statement(&ps->lx);
	if ((rc = parse_sig_ref(ps, "VAL_", &mi, &si)))
		return rc;
	struct dbc_signal *s = &ps->db->msgs[mi].sig[si];
	for (;;) {
		double v;
		char *text;
		if ((rc = peek(&ps->lx, &pt)))
			return rc;
		if (tok_punct(pt, ';')) {
			ps->lx.have = false;
			return 0;
		}
		int line = pt->line;
		if ((rc = expect_number(&ps->lx, &v, NULL, 0, "VAL_")))
			return rc;
		/* A value description names a raw value: an integer of the
		 * signal's width, at most 64 bits (2^63 as a double is the first
		 * that does not fit). */
		if (!(v == floor(v) && fabs(v) < 9223372036854775808.0))
			return lex_fail(&ps->lx, line, "VAL_: value %g is not a 64-bit integer", v);
		if ((rc = expect_string(&ps->lx, &text, "VAL_")))
			return rc;
		s->values = dl_realloc(s->values, (size_t)(s->n_values + 1) * sizeof(*s->values));
		s->values[s->n_values].value = (int64_t)v;
		s->values[s->n_values++].text = text;
	}
}

static int parse_sig_valtype(struct parser *ps)
{
	struct tok *pt;
	uint64_t v;
	int mi, si, rc;
	if ((rc = parse_sig_ref(ps, "SIG_VALTYPE_", &mi, &si)) || (rc = peek(&ps->lx, &pt)))
		return rc;
	if (tok_punct(pt, ':'))
		ps->lx.have = false;
	if ((rc = expect_uint(&ps->lx, 2, &v, "SIG_VALTYPE_")))
		return rc;
	ps->db->msgs[mi].sig[si].valtype = (enum dbc_valtype)v;
	return end_statement(&ps->lx, "SIG_VALTYPE_");
}

static int parse_sg_mul_val(struct parser *ps)
{
	struct tok *pt;
	int mi, si, rc;
	if ((rc = parse_sig_ref(ps, "SG_MUL_VAL_", &mi, &si)))
		return rc;
	struct dbc_signal *s = &ps->db->msgs[mi].sig[si];
	if ((rc = expect_ident(&ps->lx, s->mux_switch_name, sizeof(s->mux_switch_name),
			       "SG_MUL_VAL_")))
		return rc;
	for (;;) {
		uint64_t lo, hi;
		if ((rc = peek(&ps->lx, &pt)))
			return rc;
		if (tok_punct(pt, ';')) {
			ps->lx.have = false;
			return 0;
		}
		if (tok_punct(pt, ',')) {
			ps->lx.have = false;
			continue;
		}
		if ((rc = expect_uint(&ps->lx, UINT64_MAX / 10, &lo, "SG_MUL_VAL_")) ||
		    (rc = expect_punct(&ps->lx, '-', "SG_MUL_VAL_")) ||
		    (rc = expect_uint(&ps->lx, UINT64_MAX / 10, &hi, "SG_MUL_VAL_")))
			return rc;
		s->mux_ranges = dl_realloc(s->mux_ranges,
					   (size_t)(s->n_mux_ranges + 1) * sizeof(*s->mux_ranges));
		s->mux_ranges[s->n_mux_ranges].lo = lo;
		s->mux_ranges[s->n_mux_ranges++].hi = hi;
	}
}

static int parse_statement(struct parser *ps, const struct tok *kw)
{
	struct lexer *lx = &ps->lx;
	char *s = NULL;
	int rc;
	if (tok_is(kw, "BO_"))
		return parse_bo(ps, kw->line);
	if (tok_is(kw, "SG_"))
		return parse_sg(ps, kw->line);
	ps->cur_msg = -1;
	if (tok_is(kw, "VERSION")) {
		if ((rc = expect_string(lx, &s, "VERSION")))
			return rc;
		free(s);
		return 0;
	}
	if (tok_is(kw, "NS_"))
		return skip_line(lx, true);
	if (tok_is(kw, "BS_") || tok_is(kw, "BU_"))
		return skip_line(lx, false);
	if (tok_is(kw, "CM_"))
		return parse_cm(ps);
	if (tok_is(kw, "BA_DEF_"))
		return parse_ba_def(ps, kw->line);
	if (tok_is(kw, "BA_DEF_DEF_"))
		return parse_ba_def_def(ps, kw->line);
	if (tok_is(kw, "BA_"))
		return parse_ba(ps, kw->line);
	if (tok_is(kw, "VAL_"))
		return parse_val(ps);
	if (tok_is(kw, "SIG_VALTYPE_"))
		return parse_sig_valtype(ps);
	if (tok_is(kw, "SG_MUL_VAL_"))
		return parse_sg_mul_val(ps);
	if (kw->n && kw->s[kw->n - 1] == '_')
		return skip_statement(lx); /* VAL_TABLE_, EV_, BO_TX_BU_, ... */
	return lex_fail(lx, kw->line, "'%.*s' is not a DBC keyword", (int)(kw->n > 40 ? 40 : kw->n),
			kw->s);
}

/* ------------------------------------------------------------ checking */

static bool valid_fd_size(int n)
{
	return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

static int layout_signal(struct parser *ps, const struct dbc_message *m, struct dbc_signal *s)
{
	int bits = 8 * m->size;
	if (s->valtype == DBC_FLOAT32 && s->length != 32)
		return lex_fail(&ps->lx, s->line, "SG_ %s: float signal is %d bits, not 32",
				s->name, s->length);
	if (s->valtype == DBC_FLOAT64 && s->length != 64)
		return lex_fail(&ps->lx, s->line, "SG_ %s: double signal is %d bits, not 64",
				s->name, s->length);
	if (s->big_endian) {
		int msb = 8 * (s->start / 8) + 7 - s->start % 8;
		int lsb = msb + s->length - 1;
		if (lsb >= bits)
			return lex_fail(
				&ps->lx, s->line,
				"SG_ %s: Motorola bits %d|%d run past the %d-byte message %s",
				s->name, s->start, s->length, m->size, m->name);
		s->first_byte = msb / 8;
		s->n_bytes = lsb / 8 - msb / 8 + 1;
		s->shift = 7 - lsb % 8;
	} else {
		if (s->start + s->length > bits)
			return lex_fail(&ps->lx, s->line,
					"SG_ %s: Intel bits %d|%d run past the %d-byte message %s",
					s->name, s->start, s->length, m->size, m->name);
		s->first_byte = s->start / 8;
		s->shift = s->start % 8;
		s->n_bytes = (s->shift + s->length + 7) / 8;
	}
	s->load8 = s->first_byte + 8 <= m->size;
	return 0;
}

/* Payload bits of a laid-out signal, in Intel numbering (bit b is bit
 * b % 8 of byte b / 8), into bits[]; returns how many. */
static int signal_bits(const struct dbc_signal *s, int bits[64])
{
	for (int i = 0; i < s->length; i++) {
		if (s->big_endian) {
			int lin = 8 * (s->start / 8) + 7 - s->start % 8 + i; /* MSB first */
			bits[i] = 8 * (lin / 8) + 7 - lin % 8;
		} else {
			bits[i] = s->start + i;
		}
	}
	return s->length;
}

/* Marks signal k's bits in own[] (the signal on each bit; with stamp[],
 * only where stamp[] == tag, else where own[] >= 0), after checking them
 * against base[] too when given; fails naming both signals on a bit
 * already taken. */
static int claim_bits(struct parser *ps, const struct dbc_message *m, int k, int *own, int *stamp,
		      int tag, const int *base)
{
	int bits[64], n = signal_bits(&m->sig[k], bits);

	for (int i = 0; i < n; i++) {
		int b = bits[i], other = -1;
		if (base && base[b] >= 0)
			other = base[b];
		else if (own && (stamp ? stamp[b] == tag : own[b] >= 0))
			other = own[b];
		if (other >= 0)
			return lex_fail(&ps->lx, m->sig[k].line,
					"SG_ %s overlaps SG_ %s in message %s (bit %d): "
					"both would be decoded from the same payload bits",
					m->sig[k].name, m->sig[other].name, m->name, b);
		if (own)
			own[b] = k;
		if (stamp)
			stamp[b] = tag;
	}
	return 0;
}

static int by_mux_value(const void *a, const void *b, void *sig)
{
	const struct dbc_signal *s = sig;
	int64_t x = s[*(const int *)a].mux_value, y = s[*(const int *)b].mux_value;
	return x < y ? -1 : x > y;
}

/*
 * Signals of a message that are in the same frame must not share bits:
 * the plain ones (and the multiplexer) with each other and with every
 * multiplexed one, multiplexed ones with those of the same switch value.
 * (Extended multiplexing, SG_MUL_VAL_ ranges, is checked against the plain
 * signals only.)  Sorting by switch value keeps this O(n log n).
 */
static int check_overlaps(struct parser *ps, const struct dbc_message *m)
{
	enum { BITS = 8 * DBC_MAX_PAYLOAD };
	int base[BITS], owner[BITS], stamp[BITS], nmux = 0, rc = 0;
	int *mux = dl_malloc((size_t)(m->n_signals ? m->n_signals : 1) * sizeof(*mux));

	for (int b = 0; b < BITS; b++)
		base[b] = stamp[b] = -1;
	for (int k = 0; k < m->n_signals && !rc; k++) {
		const struct dbc_signal *s = &m->sig[k];
		if (s->mux_value < 0 && !s->n_mux_ranges && !s->mux_switch_name[0])
			rc = claim_bits(ps, m, k, base, NULL, 0, NULL);
		else
			mux[nmux++] = k;
	}
	qsort_r(mux, (size_t)nmux, sizeof(*mux), by_mux_value, m->sig);
	/* tag = the group's ordinal, so groups never share a stamp */
	for (int i = 0, tag = 0; i < nmux && !rc; i++) {
		const struct dbc_signal *s = &m->sig[mux[i]];
		if (i && s->mux_value != m->sig[mux[i - 1]].mux_value)
			tag++;
		if (s->n_mux_ranges || s->mux_switch_name[0])
			rc = claim_bits(ps, m, mux[i], NULL, NULL, 0, base);
		else
			rc = claim_bits(ps, m, mux[i], owner, stamp, tag, base);
	}
	free(mux);
	return rc;
}

static int finish(struct parser *ps)
{
	struct dbc *db = ps->db;
	for (int i = 0; i < db->n_msgs; i++) {
		struct dbc_message *m = &db->msgs[i];
		const char *ff = dbc_attr(db, "VFrameFormat", DBC_OBJ_MSG, m, NULL);
		m->fd = m->size > 8 || (ff && strstr(ff, "_FD"));
		if (!valid_fd_size(m->size))
			return lex_fail(
				&ps->lx, m->line,
				"BO_ %s: %d bytes is not a CAN FD payload length (0-8, 12, 16, 20, 24, 32, 48, 64)",
				m->name, m->size);
		for (int k = 0; k < m->n_signals; k++) {
			int rc = layout_signal(ps, m, &m->sig[k]);
			if (rc)
				return rc;
			if (m->sig[k].mux_switch && m->mux_switch < 0 && m->sig[k].mux_value < 0)
				m->mux_switch = k;
		}
		int rc = check_overlaps(ps, m);
		if (rc)
			return rc;
		for (int k = 0; k < m->n_signals; k++) {
			struct dbc_signal *s = &m->sig[k];
			if (s->mux_value >= 0 && m->mux_switch < 0 && !s->mux_switch_name[0])
				return lex_fail(
					&ps->lx, s->line,
					"SG_ %s: multiplexed signal in message %s, which has no M signal",
					s->name, m->name);
		}
	}
	db->keys = dl_malloc((size_t)(db->n_msgs ? db->n_msgs : 1) * sizeof(*db->keys));
	for (int i = 0; i < db->n_msgs; i++) {
		db->keys[i].key = db->msgs[i].id | (db->msgs[i].extended ? 1u << 31 : 0);
		db->keys[i].index = i;
	}
	return 0;
}

static int key_cmp(const void *a, const void *b)
{
	uint32_t x = ((const struct msg_key *)a)->key;
	uint32_t y = ((const struct msg_key *)b)->key;
	return x < y ? -1 : x > y;
}

struct dbc *dbc_parse(const char *text, size_t len, const char *name, struct dl_err *err)
{
	struct parser ps = { 0 };
	ps.lx.p = text;
	ps.lx.end = text + len;
	ps.lx.line = 1;
	ps.lx.bol = true;
	ps.lx.name = name;
	ps.lx.err = err;
	ps.db = dl_calloc(1, sizeof(*ps.db));
	ps.cur_msg = -1;
	int rc = 0;
	for (;;) {
		struct tok kw;
		char b[256];
		if ((rc = next(&ps.lx, &kw)))
			break;
		if (kw.type == T_EOF)
			break;
		if (kw.type != T_IDENT) {
			rc = lex_fail(&ps.lx, kw.line, "expected a DBC keyword, got %s",
				      tok_desc(&kw, b, sizeof(b)));
			break;
		}
		if ((rc = parse_statement(&ps, &kw)))
			break;
	}
	if (!rc)
		rc = finish(&ps);
	if (rc) {
		dbc_destroy(ps.db);
		return NULL;
	}
	qsort(ps.db->keys, (size_t)ps.db->n_msgs, sizeof(*ps.db->keys), key_cmp);
	return ps.db;
}

struct dbc *dbc_load(const char *path, struct dl_err *err)
{
	FILE *f = fopen(path, "rb");
	if (!f) {
		dl_fail(err, DL_EIO, "cannot open '%s': %s", path, strerror(errno));
		return NULL;
	}
	size_t cap = 1 << 16, n = 0, got;
	char *buf = dl_malloc(cap);
	while ((got = fread(buf + n, 1, cap - n, f)) > 0) {
		n += got;
		if (n == cap)
			buf = dl_realloc(buf, cap *= 2);
	}
	bool bad = ferror(f);
	fclose(f);
	struct dbc *db = NULL;
	if (bad)
		dl_fail(err, DL_EIO, "cannot read '%s'", path);
	else
		db = dbc_parse(buf, n, path, err);
	free(buf);
	return db;
}

void dbc_destroy(struct dbc *db)
{
	if (!db)
		return;
	for (int i = 0; i < db->n_msgs; i++) {
		struct dbc_message *m = &db->msgs[i];
		for (int k = 0; k < m->n_signals; k++) {
			struct dbc_signal *s = &m->sig[k];
			free(s->receivers);
			free(s->comment);
			free(s->mux_ranges);
			for (int v = 0; v < s->n_values; v++)
				free(s->values[v].text);
			free(s->values);
		}
		free(m->sig);
		free(m->comment);
	}
	for (int i = 0; i < db->n_defs; i++) {
		free(db->defs[i].name);
		free(db->defs[i].def);
		for (int e = 0; e < db->defs[i].n_enums; e++)
			free(db->defs[i].enums[e]);
		free(db->defs[i].enums);
	}
	for (int i = 0; i < db->n_vals; i++) {
		free(db->vals[i].node);
		free(db->vals[i].value);
	}
	free(db->msgs);
	free(db->cap_sigs);
	ht_free(&db->by_id);
	ht_free(&db->by_name);
	ht_free(&db->sigs);
	ht_free(&db->attrs);
	free(db->defs);
	free(db->vals);
	free(db->keys);
	free(db->comment);
	free(db);
}

/* ------------------------------------------------------------ lookups */

int dbc_n_messages(const struct dbc *db)
{
	return db->n_msgs;
}

const struct dbc_message *dbc_message(const struct dbc *db, int i)
{
	return i >= 0 && i < db->n_msgs ? &db->msgs[i] : NULL;
}

const struct dbc_message *dbc_find_message(const struct dbc *db, uint32_t id, bool extended)
{
	struct msg_key k = { (id & 0x1FFFFFFFu) | (extended ? 1u << 31 : 0), 0 };
	const struct msg_key *hit = bsearch(&k, db->keys, (size_t)db->n_msgs, sizeof(k), key_cmp);
	return hit ? &db->msgs[hit->index] : NULL;
}

const struct dbc_signal *dbc_message_signal(const struct dbc_message *m, const char *name)
{
	for (int i = 0; i < m->n_signals; i++)
		if (!strcmp(m->sig[i].name, name))
			return &m->sig[i];
	return NULL;
}

const struct dbc_signal *dbc_find_signal(const struct dbc *db, const char *name,
					 const struct dbc_message **msg)
{
	for (int i = 0; i < db->n_msgs; i++) {
		const struct dbc_signal *s = dbc_message_signal(&db->msgs[i], name);
		if (s) {
			if (msg)
				*msg = &db->msgs[i];
			return s;
		}
	}
	return NULL;
}

static const char *enum_label(const struct attr_def *d, const char *v)
{
	if (!d->is_enum || !v)
		return v;
	char *end;
	long i = strtol(v, &end, 10);
	if (*v && !*end)
		return i >= 0 && i < d->n_enums ? d->enums[i] : NULL;
	return v;
}

const char *dbc_attr(const struct dbc *db, const char *attr, enum dbc_obj kind,
		     const struct dbc_message *m, const struct dbc_signal *s)
{
	int d = find_def(db, attr);
	if (d < 0)
		return NULL;
	struct attr_val k = { .def = d, .obj = kind, .msg = -1, .sig = -1 };
	if (kind == DBC_OBJ_MSG || kind == DBC_OBJ_SIG)
		k.msg = m ? (int)(m - db->msgs) : -1;
	if (kind == DBC_OBJ_SIG)
		k.sig = m && s ? (int)(s - m->sig) : -1;
	int64_t i = ht_get(&db->attrs, attr_hash(&k), eq_attr, db, &k);
	return enum_label(&db->defs[d], i >= 0 ? db->vals[i].value : db->defs[d].def);
}

const char *dbc_comment(const struct dbc *db)
{
	return db->comment;
}

/* ------------------------------------------------------------ bits */

typedef unsigned __int128 u128;

static u128 load_bytes(const struct dbc_signal *s, const uint8_t *data)
{
	const uint8_t *p = data + s->first_byte;
	u128 v = 0;
	if (s->big_endian)
		for (int i = 0; i < s->n_bytes; i++)
			v = v << 8 | p[i];
	else
		for (int i = s->n_bytes - 1; i >= 0; i--)
			v = v << 8 | p[i];
	return v;
}

static void store_bytes(const struct dbc_signal *s, uint8_t *data, u128 v)
{
	uint8_t *p = data + s->first_byte;
	if (s->big_endian)
		for (int i = s->n_bytes - 1; i >= 0; i--, v >>= 8)
			p[i] = (uint8_t)v;
	else
		for (int i = 0; i < s->n_bytes; i++, v >>= 8)
			p[i] = (uint8_t)v;
}

static uint64_t low_mask(int len)
{
	return len >= 64 ? UINT64_MAX : (UINT64_C(1) << len) - 1;
}

uint64_t dbc_get_raw(const struct dbc_signal *s, const uint8_t *data)
{
	if (!s->big_endian && s->n_bytes <= 8) {
		uint64_t v = 0;
		/* A fixed 8-byte load is one instruction; the bytes past the
		 * signal are masked off.  Only where 8 bytes fit in the
		 * message. */
		if (s->load8)
			memcpy(&v, data + s->first_byte, 8);
		else
			memcpy(&v, data + s->first_byte, (size_t)s->n_bytes);
		return le64toh(v) >> s->shift & low_mask(s->length);
	}
	return (uint64_t)(load_bytes(s, data) >> s->shift) & low_mask(s->length);
}

void dbc_fast_signal_init(struct dbc_fast_signal *fs, const struct dbc_signal *s)
{
	memset(fs, 0, sizeof(*fs));
	fs->s = s;
	/* an unsigned 64-bit signal is masked to 63 bits by dbc_raw_to_int:
	 * leave that to the general path */
	fs->fast = !s->big_endian && s->load8 && s->valtype == DBC_INT && s->length < 64 &&
		   s->shift + s->length <= 64;
	if (!fs->fast)
		return;
	fs->byte = (uint8_t)s->first_byte;
	fs->lsh = (uint8_t)(64 - s->shift - s->length);
	fs->rsh = (uint8_t)(64 - s->length);
	fs->is_signed = s->is_signed;
}

void dbc_set_raw(const struct dbc_signal *s, uint8_t *data, uint64_t raw)
{
	u128 m = (u128)low_mask(s->length) << s->shift;
	u128 v = load_bytes(s, data);
	v = (v & ~m) | (((u128)(raw & low_mask(s->length))) << s->shift);
	store_bytes(s, data, v);
}

int64_t dbc_raw_to_int(const struct dbc_signal *s, uint64_t raw)
{
	if (s->is_signed && s->length < 64 && (raw >> (s->length - 1)) & 1)
		raw |= ~low_mask(s->length);
	return s->is_signed ? (int64_t)raw : (int64_t)(raw & INT64_MAX);
}

double dbc_raw_to_phys(const struct dbc_signal *s, uint64_t raw)
{
	if (s->valtype == DBC_FLOAT32) {
		uint32_t u = (uint32_t)raw;
		float f;
		memcpy(&f, &u, sizeof(f));
		return (double)f * s->factor + s->offset;
	}
	if (s->valtype == DBC_FLOAT64) {
		double d;
		memcpy(&d, &raw, sizeof(d));
		return d * s->factor + s->offset;
	}
	if (s->is_signed)
		return (double)dbc_raw_to_int(s, raw) * s->factor + s->offset;
	return (double)raw * s->factor + s->offset;
}

static bool present(const struct dbc_message *m, const struct dbc_signal *s, const uint8_t *data,
		    int depth)
{
	if (s->mux_value < 0 && !s->n_mux_ranges)
		return true;
	if (depth > 8)
		return false;
	const struct dbc_signal *sw = s->mux_switch_name[0]
					    ? dbc_message_signal(m, s->mux_switch_name)
					    : (m->mux_switch >= 0 ? &m->sig[m->mux_switch] : NULL);
	if (!sw || sw == s || !present(m, sw, data, depth + 1))
		return false;
	uint64_t v = dbc_get_raw(sw, data);
	if (s->n_mux_ranges) {
		for (int i = 0; i < s->n_mux_ranges; i++)
			if (v >= s->mux_ranges[i].lo && v <= s->mux_ranges[i].hi)
				return true;
		return false;
	}
	return v == (uint64_t)s->mux_value;
}

bool dbc_signal_present(const struct dbc_message *m, const struct dbc_signal *s,
			const uint8_t *data)
{
	return present(m, s, data, 0);
}

const char *dbc_value_text(const struct dbc_signal *s, int64_t value)
{
	for (int i = 0; i < s->n_values; i++)
		if (s->values[i].value == value)
			return s->values[i].text;
	return NULL;
}

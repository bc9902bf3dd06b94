/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * candump.c - can-utils log lines: a hand-written byte parser (no scanf:
 * an hour of a 24-channel capture is ten million lines), the writer that
 * produces the same syntax candump -L does, and a reader that pulls lines
 * out of 1 MiB read(2) blocks.
 *
 * can-utils' parse_canframe (its lib.c) is compiled into each of its
 * programs; Debian ships it as no library to link.
 */
#include "candump.h"
#include "../common/sha256.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

/* ------------------------------------------------------------ parsing */

/* Hex digit values plus one; 0 = not a hex digit. */
static const uint8_t hex1[256] = {
	['0'] = 1,  ['1'] = 2,  ['2'] = 3,  ['3'] = 4,  ['4'] = 5,  ['5'] = 6,
	['6'] = 7,  ['7'] = 8,  ['8'] = 9,  ['9'] = 10, ['A'] = 11, ['B'] = 12,
	['C'] = 13, ['D'] = 14, ['E'] = 15, ['F'] = 16, ['a'] = 11, ['b'] = 12,
	['c'] = 13, ['d'] = 14, ['e'] = 15, ['f'] = 16,
};

static int hexval(unsigned char c)
{
	return hex1[c] - 1;
}

static bool valid_fd_len(int n)
{
	return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

static bool is_space(char c)
{
	return c == ' ' || c == '\t';
}

static int parse_drop(const char *p, const char *e, uint64_t *dropped, struct dl_err *err)
{
	static const char key[] = "dropped ";
	const char *q = memmem(p, (size_t)(e - p), key, sizeof(key) - 1);
	uint64_t n = 0;
	if (!q)
		return dl_fail(err, DL_EINVAL, "DROPCOUNT line without 'dropped N'");
	q += sizeof(key) - 1;
	if (q >= e || hexval((unsigned char)*q) < 0 || *q > '9')
		return dl_fail(err, DL_EINVAL, "DROPCOUNT line without a count");
	while (q < e && *q >= '0' && *q <= '9' && n < UINT64_MAX / 10)
		n = n * 10 + (uint64_t)(*q++ - '0');
	*dropped = n;
	return CD_DROPCOUNT;
}

static int parse_timestamp(const char **pp, const char *e, struct cd_frame *f, struct dl_err *err)
{
	const char *p = *pp;
	int64_t sec = 0;
	int nd = 0;
	if (p >= e || *p != '(')
		return dl_fail(err, DL_EINVAL, "line does not start with '(' (timestamp)");
	p++;
	/* digits are counted past what is kept, so that an overlong number
	 * is reported rather than overflowing (18 digits fit in int64) */
	while (p < e && *p >= '0' && *p <= '9') {
		if (nd < 18)
			sec = sec * 10 + (*p - '0');
		p++;
		nd++;
	}
	if (!nd || p >= e || *p != '.')
		return dl_fail(err, DL_EINVAL, "bad timestamp: expected (SECONDS.FRACTION)");
	if (nd > 18 || sec > DL_TIME_MAX_S)
		return dl_fail(err, DL_EINVAL, "timestamp %.*s s is after 2200-01-01 (%lld s)",
			       nd > 24 ? 24 : nd, p - nd, DL_TIME_MAX_S);
	p++;
	int32_t frac = 0;
	nd = 0;
	while (p < e && *p >= '0' && *p <= '9') {
		if (nd < 9)
			frac = frac * 10 + (*p - '0');
		p++;
		nd++;
	}
	if (nd != 6 && nd != 9)
		return dl_fail(err, DL_EINVAL, "timestamp has %d decimal places, not 6 or 9", nd);
	if (p >= e || *p != ')')
		return dl_fail(err, DL_EINVAL, "bad timestamp: expected ')'");
	f->ts_sec = sec;
	f->ts_nsec = nd == 6 ? frac * 1000 : frac;
	f->ts_ns_digits = nd == 9;
	*pp = p + 1;
	return 0;
}

#ifdef __SSE2__
/*
 * 32 hex digits to 16 bytes, or -1 if any of them is not a hex digit
 * (then nothing is stored and the scalar loop takes over, and reports it
 * if it is an error).  CAN FD payloads are 128 digits, so this is where a
 * candump import spends much of its parsing time.
 */
static int hex32(const char *in, uint8_t *out)
{
	for (int h = 0; h < 2; h++) {
		__m128i c = _mm_loadu_si128((const __m128i *)(in + 16 * h));
		__m128i d = _mm_sub_epi8(c, _mm_set1_epi8('0'));
		__m128i l = _mm_sub_epi8(_mm_or_si128(c, _mm_set1_epi8(0x20)), _mm_set1_epi8('a'));
		/* unsigned x < k as min(x, k - 1) == x */
		__m128i is_d = _mm_cmpeq_epi8(_mm_min_epu8(d, _mm_set1_epi8(9)), d);
		__m128i is_l = _mm_cmpeq_epi8(_mm_min_epu8(l, _mm_set1_epi8(5)), l);
		if (_mm_movemask_epi8(_mm_or_si128(is_d, is_l)) != 0xFFFF)
			return -1;
		__m128i v =
			_mm_or_si128(_mm_and_si128(is_d, d),
				     _mm_andnot_si128(is_d, _mm_add_epi8(l, _mm_set1_epi8(10))));
		/* each 16-bit lane holds (high digit, low digit): make it one byte */
		__m128i b = _mm_or_si128(_mm_slli_epi16(_mm_and_si128(v, _mm_set1_epi16(0xFF)), 4),
					 _mm_srli_epi16(v, 8));
		_mm_storel_epi64((__m128i *)(out + 8 * h), _mm_packus_epi16(b, b));
	}
	return 0;
}
#endif

/* Hex bytes with optional '.' separators, up to `max`; stops at '_',
 * white space or the end. */
static int parse_data(const char **pp, const char *e, struct cd_frame *f, int max,
		      struct dl_err *err)
{
	const char *p = *pp;
	int n = 0;
#ifdef __SSE2__
	while (e - p >= 32 && n + 16 <= max && hex32(p, f->data + n) == 0) {
		n += 16;
		p += 32;
	}
#endif
	/* plain hex pairs */
	while (p + 1 < e && n < max) {
		unsigned hi = hex1[(unsigned char)p[0]], lo = hex1[(unsigned char)p[1]];
		if (!hi || !lo)
			break;
		f->data[n++] = (uint8_t)((hi - 1) << 4 | (lo - 1));
		p += 2;
	}
	while (p < e && !is_space(*p) && *p != '_') {
		if (*p == '.') {
			p++;
			continue;
		}
		int hi = hexval((unsigned char)*p);
		int lo = p + 1 < e ? hexval((unsigned char)p[1]) : -1;
		if (hi < 0 || lo < 0)
			return dl_fail(err, DL_EINVAL, "bad payload byte '%.*s'",
				       e - p >= 2 ? 2 : 1, p);
		if (n == max)
			return dl_fail(err, DL_EINVAL, "payload longer than %d bytes", max);
		f->data[n++] = (uint8_t)(hi << 4 | lo);
		p += 2;
	}
	f->len = (uint8_t)n;
	*pp = p;
	return 0;
}

static int parse_raw_dlc(const char **pp, const char *e, struct cd_frame *f, struct dl_err *err)
{
	const char *p = *pp;
	if (p >= e || *p != '_')
		return 0;
	int d = p + 1 < e ? hexval((unsigned char)p[1]) : -1;
	if (f->len != 8 || d < 9)
		return dl_fail(err, DL_EINVAL, "raw DLC '_%c' needs 8 bytes and a value 9..F",
			       p + 1 < e ? p[1] : ' ');
	f->raw_dlc = (uint8_t)d;
	*pp = p + 2;
	return 0;
}

static int parse_id(const char **pp, const char *e, struct cd_frame *f, struct dl_err *err)
{
	const char *p = *pp;
	uint32_t v = 0;
	int nd = 0, h;
	while (p < e && (h = hexval((unsigned char)*p)) >= 0 && nd < 9) {
		v = v << 4 | (uint32_t)h;
		p++;
		nd++;
	}
	if (p >= e || *p != '#')
		return dl_fail(err, DL_EINVAL, "frame has no '#' after a 3- or 8-digit hex ID");
	if (nd == 3) {
		if (v > 0x7FF)
			return dl_fail(err, DL_EINVAL, "11-bit ID %03X is above 7FF", v);
		f->id = v;
	} else if (nd == 8) {
		if (v > 0x3FFFFFFF)
			return dl_fail(err, DL_EINVAL, "ID %08X has flag bits set", v);
		f->error = (v & 0x20000000u) != 0;
		f->extended = !f->error;
		f->id = v & 0x1FFFFFFFu;
	} else {
		return dl_fail(err, DL_EINVAL, "CAN ID has %d hex digits, not 3 or 8", nd);
	}
	*pp = p + 1;
	return 0;
}

static int parse_frame(const char **pp, const char *e, struct cd_frame *f, struct dl_err *err)
{
	const char *p = *pp;
	int rc = parse_id(&p, e, f, err);
	if (rc)
		return rc;
	if (p < e && *p == '#') {
		int fl = p + 1 < e ? hexval((unsigned char)p[1]) : -1;
		if (f->error)
			return dl_fail(err, DL_EINVAL, "error frame written as CAN FD");
		if (fl < 0 || fl > 7)
			return dl_fail(err, DL_EINVAL, "CAN FD flags after '##' must be 0..7");
		f->fd = true;
		f->flags = (uint8_t)fl;
		p += 2;
		if ((rc = parse_data(&p, e, f, 64, err)))
			return rc;
		if (!valid_fd_len(f->len))
			return dl_fail(err, DL_EINVAL,
				       "CAN FD payload of %d bytes is not a valid FD length",
				       f->len);
	} else if (p < e && (*p == 'R' || *p == 'r')) {
		f->rtr = true;
		p++;
		if (p < e && *p >= '0' && *p <= '8')
			f->len = (uint8_t)(*p++ - '0');
		if ((rc = parse_raw_dlc(&p, e, f, err)))
			return rc;
	} else {
		if ((rc = parse_data(&p, e, f, 8, err)) || (rc = parse_raw_dlc(&p, e, f, err)))
			return rc;
	}
	*pp = p;
	return 0;
}

int cd_parse_line(const char *line, size_t len, struct cd_frame *f, uint64_t *dropped,
		  struct dl_err *err)
{
	const char *p = line, *e = line + len;
	while (e > p && (e[-1] == '\r' || is_space(e[-1])))
		e--;
	while (p < e && is_space(*p))
		p++;
	if (p == e)
		return CD_BLANK;
	if (e - p >= 10 && !memcmp(p, "DROPCOUNT:", 10)) {
		uint64_t n = 0;
		int rc = parse_drop(p, e, &n, err);
		if (rc == CD_DROPCOUNT && dropped)
			*dropped = n;
		return rc;
	}
	memset(f, 0, offsetof(struct cd_frame, data));
	int rc = parse_timestamp(&p, e, f, err);
	if (rc)
		return rc;
	if (p >= e || !is_space(*p))
		return dl_fail(err, DL_EINVAL, "no interface name after the timestamp");
	while (p < e && is_space(*p))
		p++;
	const char *ifs = p;
	while (p < e && !is_space(*p))
		p++;
	if (p - ifs >= CD_IFNAME_LEN)
		return dl_fail(err, DL_EINVAL, "interface name is longer than %d characters",
			       CD_IFNAME_LEN - 1);
	memcpy(f->iface, ifs, (size_t)(p - ifs));
	f->iface[p - ifs] = 0;
	while (p < e && is_space(*p))
		p++;
	if (p >= e)
		return dl_fail(err, DL_EINVAL, "no frame after the interface name");
	if ((rc = parse_frame(&p, e, f, err)))
		return rc;
	if (p < e && !is_space(*p))
		return dl_fail(err, DL_EINVAL, "unexpected '%c' in the frame", *p);
	while (p < e && is_space(*p))
		p++;
	if (p < e && (*p == 'R' || *p == 'T') && p + 1 == e) {
		f->dir = *p;
		p++;
	}
	if (p != e)
		return dl_fail(err, DL_EINVAL, "unexpected text after the frame");
	return CD_FRAME;
}

/* ------------------------------------------------------------ writing */

static const char hex_upper[] = "0123456789ABCDEF";

static char *put_hex(char *o, uint32_t v, int digits)
{
	for (int i = digits - 1; i >= 0; i--)
		o[i] = hex_upper[v & 15], v >>= 4;
	return o + digits;
}

size_t cd_format_line(char *buf, size_t n, const struct cd_frame *f)
{
	char tmp[CD_MAX_LINE];
	int k = f->ts_ns_digits
		      ? snprintf(tmp, sizeof(tmp), "(%010lld.%09d) %s ", (long long)f->ts_sec,
				 (int)f->ts_nsec, f->iface)
		      : snprintf(tmp, sizeof(tmp), "(%010lld.%06d) %s ", (long long)f->ts_sec,
				 (int)(f->ts_nsec / 1000), f->iface);
	char *o = tmp + k;
	if (f->error)
		o = put_hex(o, f->id | 0x20000000u, 8);
	else
		o = put_hex(o, f->id, f->extended ? 8 : 3);
	*o++ = '#';
	int len = f->len > 64 ? 64 : f->len;
	if (f->fd) {
		*o++ = '#';
		*o++ = hex_upper[f->flags & 15];
	} else if (f->rtr) {
		*o++ = 'R';
		if (len && len <= 8)
			*o++ = hex_upper[len];
		len = 0;
	} else if (len > 8) {
		len = 8;
	}
	for (int i = 0; i < len; i++) {
		*o++ = hex_upper[f->data[i] >> 4];
		*o++ = hex_upper[f->data[i] & 15];
	}
	if (!f->fd && f->raw_dlc >= 9 && (f->rtr ? f->len : len) == 8) {
		*o++ = '_';
		*o++ = hex_upper[f->raw_dlc & 15];
	}
	if (f->dir == 'R' || f->dir == 'T') {
		*o++ = ' ';
		*o++ = f->dir;
	}
	*o++ = '\n';
	size_t total = (size_t)(o - tmp);
	if (total >= n)
		return 0;
	memcpy(buf, tmp, total);
	buf[total] = 0;
	return total;
}

/* ------------------------------------------------------------ reader */

#define CD_BUF (1u << 20)

struct cd_reader {
	int fd;
	bool own_fd;
	char *buf;
	size_t pos, end;
	bool eof;
	int64_t line;
	uint64_t consumed, size;
	const char *cur; /* the last line, in buf until the next read */
	size_t cur_len;
	bool text_ready; /* text holds the last line */
	char text[CD_MAX_LINE + 1];
	char why[256];
	char path[1024];
	struct sha256 digest; /* of every byte read, for provenance */
};

struct cd_reader *cd_open(const char *path, struct dl_err *err)
{
	int fd = strcmp(path, "-") ? open(path, O_RDONLY | O_CLOEXEC) : 0;
	if (fd < 0) {
		dl_fail(err, DL_EIO, "cannot open '%s': %s", path, strerror(errno));
		return NULL;
	}
	struct cd_reader *r = dl_calloc(1, sizeof(*r));
	sha256_init(&r->digest);
	r->fd = fd;
	r->own_fd = fd != 0;
	r->buf = dl_malloc(CD_BUF);
	struct stat st;
	if (!fstat(fd, &st) && S_ISREG(st.st_mode))
		r->size = (uint64_t)st.st_size;
	dl_strlcpy(r->path, path, sizeof(r->path));
	posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
	return r;
}

void cd_close(struct cd_reader *r)
{
	if (!r)
		return;
	if (r->own_fd)
		close(r->fd);
	sha256_discard(&r->digest);
	free(r->buf);
	free(r);
}

bool cd_digest(struct cd_reader *r, char hex[65])
{
	hex[0] = '\0';
	if (!r->eof || !r->digest.ctx)
		return false;
	sha256_final_hex(&r->digest, hex);
	return true;
}

/* Makes room and reads more.  Returns bytes read, 0 at EOF, -1 on error. */
static ssize_t refill(struct cd_reader *r)
{
	if (r->pos) {
		memmove(r->buf, r->buf + r->pos, r->end - r->pos);
		r->end -= r->pos;
		r->pos = 0;
	}
	ssize_t got;
	do
		got = read(r->fd, r->buf + r->end, CD_BUF - r->end);
	while (got < 0 && errno == EINTR);
	if (got > 0) {
		sha256_update(&r->digest, r->buf + r->end, (size_t)got);
		r->end += (size_t)got;
	}
	return got;
}

/* Finds the next line.  Returns 1 with [*s, *n) set, 0 at EOF, -1 on a
 * read error; *toolong is set for a line longer than CD_MAX_LINE (then
 * the line is skipped up to its '\n'), *truncated for a last line without
 * '\n'. */
static int next_line(struct cd_reader *r, const char **s, size_t *n, bool *toolong, bool *truncated)
{
	*toolong = *truncated = false;
	for (;;) {
		char *nl = memchr(r->buf + r->pos, '\n', r->end - r->pos);
		if (nl) {
			*s = r->buf + r->pos;
			*n = (size_t)(nl - *s);
			r->consumed += *n + 1;
			r->pos += *n + 1;
			if (*n > CD_MAX_LINE)
				*toolong = true;
			return 1;
		}
		if (r->end - r->pos > CD_MAX_LINE) {
			/* discard the long line up to its end */
			*toolong = true;
			r->consumed += r->end - r->pos;
			r->pos = r->end = 0;
			for (;;) {
				ssize_t got = refill(r);
				if (got < 0)
					return -1;
				if (got == 0) {
					*s = r->buf;
					*n = 0;
					return 1;
				}
				nl = memchr(r->buf, '\n', r->end);
				if (nl) {
					r->pos = (size_t)(nl - r->buf) + 1;
					r->consumed += r->pos;
					*s = r->buf;
					*n = 0;
					return 1;
				}
				r->consumed += r->end;
				r->end = 0;
			}
		}
		if (r->eof) {
			if (r->pos == r->end)
				return 0;
			*s = r->buf + r->pos;
			*n = r->end - r->pos;
			r->consumed += *n;
			r->pos = r->end;
			*truncated = true;
			return 1;
		}
		ssize_t got = refill(r);
		if (got < 0)
			return -1;
		if (got == 0)
			r->eof = true;
	}
}

int cd_next(struct cd_reader *r, struct cd_frame *f, uint64_t *dropped, struct dl_err *err)
{
	for (;;) {
		const char *s;
		size_t n;
		bool toolong, truncated;
		int rc = next_line(r, &s, &n, &toolong, &truncated);
		if (rc < 0)
			return dl_fail(err, DL_EIO, "%s: read error: %s", r->path, strerror(errno));
		if (rc == 0)
			return 0;
		r->line++;
		/* the text is copied out only if someone asks for it */
		r->cur = s;
		r->cur_len = n;
		r->text_ready = false;
		struct dl_err e2;
		dl_err_reset(&e2);
		if (toolong)
			rc = dl_fail(&e2, DL_EINVAL, "line is longer than %d characters",
				     CD_MAX_LINE);
		else
			rc = cd_parse_line(s, n, f, dropped, &e2);
		if (rc == CD_BLANK)
			continue;
		if (rc < 0) {
			snprintf(r->why, sizeof(r->why), "%s%s", e2.msg,
				 truncated ? " (last line is truncated)" : "");
			return dl_fail(err, rc, "%s:%lld: %s", r->path, (long long)r->line, r->why);
		}
		return rc;
	}
}

int64_t cd_line(const struct cd_reader *r)
{
	return r->line;
}
const char *cd_error_reason(const struct cd_reader *r)
{
	return r->why;
}
const char *cd_line_text(struct cd_reader *r)
{
	if (!r->text_ready) {
		size_t keep = r->cur_len > CD_MAX_LINE ? CD_MAX_LINE : r->cur_len;
		if (keep)
			memcpy(r->text, r->cur, keep);
		while (keep && r->text[keep - 1] == '\r')
			keep--;
		r->text[keep] = 0;
		r->text_ready = true;
	}
	return r->text;
}
uint64_t cd_bytes_read(const struct cd_reader *r)
{
	return r->consumed;
}
uint64_t cd_file_size(const struct cd_reader *r)
{
	return r->size;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * inifile.c - libinih with line numbers (see inifile.h).
 *
 * inih does not tell a handler which line it is on, so we feed it through
 * our own fgets-like reader that counts lines.
 */
#include "inifile.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

struct ini_state {
	const char *text;
	size_t len, pos;
	int line;
	const char *name;
	inifile_handler fn;
	void *user;
	struct dl_err *err;
	int rc;
	int fail_line;    /* line of the handler's first failure */
	int section_line; /* line of the last [section] header */
	int too_long;     /* a line inih cannot take, or 0 */
	int max_line;     /* ... the longest it can */
};

int inifile_bad(struct dl_err *err, const char *name, int line, const char *fmt, ...)
{
	char msg[768];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return dl_fail(err, DL_EINVAL, "%s:%d: %s", name, line, msg);
}

/* Length of a line without its comment: 0 for a comment line, else up to
 * the first ';' after white space (inih's inline comment rule), blanks
 * before it dropped. */
static size_t without_comment(const char *l, size_t n)
{
	size_t i = 0, end;
	while (i < n && isspace((unsigned char)l[i]))
		i++;
	if (i == n || l[i] == ';' || l[i] == '#')
		return 0;
	for (end = i; end < n; end++)
		if (l[end] == ';' && isspace((unsigned char)l[end - 1]))
			break;
	while (end > i && isspace((unsigned char)l[end - 1]))
		end--;
	return end;
}

/*
 * inih's line reader: one line per call, counted.  inih reads into a
 * buffer of `num` bytes (INI_MAX_LINE, 200 in Debian's build) and would
 * take the rest of a longer line for a new line, so a long line is handed
 * over without its comment (comments may be any length), and a line that
 * is still too long stops the parse with st->too_long set.
 */
static char *reader(char *str, int num, void *stream)
{
	struct ini_state *st = stream;
	const char *l = st->text + st->pos;
	size_t n = 0, take;

	if (st->pos >= st->len || num < 3 || st->too_long)
		return NULL;
	while (st->pos + n < st->len && l[n] != '\n')
		n++;
	st->pos += n + (st->pos + n < st->len); /* past the '\n' */
	st->line++;
	take = n;
	for (size_t i = 0; i < n && (l[i] == '[' || isspace((unsigned char)l[i])); i++)
		if (l[i] == '[') {
			st->section_line = st->line;
			break;
		}
	if (n + 2 > (size_t)num && (take = without_comment(l, n)) + 2 > (size_t)num) {
		st->too_long = st->line;
		st->max_line = num - 3; /* inih also needs '\r', '\n', NUL */
		return NULL;
	}
	for (size_t i = 0; i < take; i++)
		str[i] = l[i] ? l[i] : ' '; /* a NUL would silently cut the line */
	str[take] = '\n';
	str[take + 1] = '\0';
	return str;
}

static int handler(void *user, const char *section, const char *key, const char *value)
{
	struct ini_state *st = user;

	if (st->rc) /* inih goes on after an error; the first one is told */
		return 0;
	int rc = st->fn(st->user, section, key, value, st->line, st->section_line);
	if (rc) {
		st->rc = rc;
		st->fail_line = st->line;
	}
	return rc == 0;
}

int inifile_parse(const char *text, size_t len, const char *name, inifile_handler fn, void *user,
		  struct dl_err *err)
{
	struct ini_state st = { text, len, 0, 0, name, fn, user, err, 0, 0, 0, 0, 0 };
	int line = ini_parse_stream(reader, &st, handler, &st);

	if (line == 0 && !st.too_long)
		return 0;
	/* inih reports its first error, which may be a syntax error (say a
	 * section header without ']') before the key our handler refused */
	if (st.rc && st.fail_line == line)
		return st.rc;
	if (line == 0 || (st.too_long && line > st.too_long))
		return inifile_bad(
			err, name, st.too_long,
			"line is longer than %d characters without its comment (the INI reader's limit)",
			st.max_line);
	return inifile_bad(err, name, line,
			   "syntax error (expected [section], key = value or ; comment)");
}

int inifile_slurp(const char *path, char **text, size_t *len, struct dl_err *err)
{
	FILE *f = fopen(path, "rb");
	size_t cap = 0, n;
	char *buf = NULL;

	*text = NULL;
	*len = 0;
	if (!f)
		return dl_fail(err, DL_EIO, "%s: cannot open: %s", path, strerror(errno));
	do {
		if (cap - *len < 4096) {
			cap = cap ? 2 * cap : 8192;
			if (cap > (64u << 20)) {
				fclose(f);
				free(buf);
				return dl_fail(err, DL_EINVAL,
					       "%s: larger than 64 MiB, not a configuration file",
					       path);
			}
			buf = dl_realloc(buf, cap + 1);
		}
		n = fread(buf + *len, 1, cap - *len, f);
		*len += n;
	} while (n > 0);
	if (ferror(f)) {
		fclose(f);
		free(buf);
		return dl_fail(err, DL_EIO, "%s: read error", path);
	}
	fclose(f);
	buf[*len] = '\0';
	*text = buf;
	return 0;
}

static const char *skip_blank(const char *p)
{
	while (isspace((unsigned char)*p))
		p++;
	return p;
}

bool inifile_double(const char *v, double *out)
{
	char *end;
	errno = 0;
	*out = strtod(v, &end);
	return end != v && !*skip_blank(end) && !errno && isfinite(*out);
}

bool inifile_long(const char *v, long *out)
{
	char *end;
	errno = 0;
	*out = strtol(v, &end, 10);
	return end != v && !*skip_blank(end) && !errno;
}

bool inifile_bool(const char *v, bool *out)
{
	static const char *const yes[] = { "true", "yes", "on", "1" };
	static const char *const no[] = { "false", "no", "off", "0" };
	for (int i = 0; i < 4; i++) {
		if (!strcasecmp(v, yes[i])) {
			*out = true;
			return true;
		}
		if (!strcasecmp(v, no[i])) {
			*out = false;
			return true;
		}
	}
	return false;
}

int inifile_doubles(const char *v, double *out, int max)
{
	const char *p = v;
	int n = 0;

	for (;;) {
		char *end;
		p = skip_blank(p);
		if (n == max)
			return -1;
		errno = 0;
		out[n] = strtod(p, &end);
		if (end == p || errno || !isfinite(out[n]))
			return -1;
		n++;
		p = skip_blank(end);
		if (!*p)
			return n;
		if (*p != ',')
			return -1;
		p++;
	}
}

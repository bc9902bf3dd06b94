/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monquery.c - one API request given as a URL with its query string
 * ("/api/spectrum?channel=1x&quantity=peak"), answered without a server:
 * what `ditherlab monitor --print` prints, and what the fuzz target
 * feeds every kind of bytes.  libmicrohttpd splits and decodes the query
 * of real requests itself; this is the same for a string: pairs split on
 * '&', key and value on the first '=', %XX and '+' decoded.
 */
#include "monitor.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#define MQ_MAX_ARGS 16

struct query {
	int n;
	char *key[MQ_MAX_ARGS], *val[MQ_MAX_ARGS];
};

static int hexval(int c)
{
	return isdigit(c) ? c - '0' : tolower(c) - 'a' + 10;
}

/* Decodes %XX and '+' in place; a '%' not followed by two hex digits
 * stays as it is, a decoded NUL ends the string. */
static void decode(char *s)
{
	char *o = s;

	for (; *s; s++) {
		if (*s == '+') {
			*o++ = ' ';
		} else if (*s == '%' && isxdigit((unsigned char)s[1]) &&
			   isxdigit((unsigned char)s[2])) {
			*o++ = (char)(hexval((unsigned char)s[1]) * 16 +
				      hexval((unsigned char)s[2]));
			s += 2;
		} else {
			*o++ = *s;
		}
	}
	*o = 0;
}

static const char *lookup(void *ctx, const char *name)
{
	const struct query *q = ctx;

	for (int i = 0; i < q->n; i++)
		if (!strcmp(q->key[i], name))
			return q->val[i];
	return NULL;
}

bool mon_route_url(struct mon *m, const char *url, struct mon_reply *rep)
{
	char *copy = dl_strdup(url), *qs = strchr(copy, '?');
	struct query q = { 0 };
	bool found;

	if (qs) {
		*qs++ = 0;
		while (qs && q.n < MQ_MAX_ARGS) {
			char *amp = strchr(qs, '&'), *eq;
			if (amp)
				*amp++ = 0;
			if (*qs) {
				eq = strchr(qs, '=');
				if (eq)
					*eq++ = 0;
				q.key[q.n] = qs;
				q.val[q.n] = eq ? eq : qs + strlen(qs); /* "key" alone: "" */
				decode(q.key[q.n]);
				decode(q.val[q.n]);
				q.n++;
			}
			qs = amp;
		}
	}
	decode(copy);
	found = mon_route(m, copy, lookup, &q, rep);
	free(copy);
	return found;
}

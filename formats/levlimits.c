/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * levlimits.c - the level-limits table reader (levlimits.h,
 * formats/level-limits.md).  Lines are read whole, so an error names the
 * line; every value is checked (a positive finite number), every name
 * resolved against the run's channel table, so a typo in a limits file is
 * an error, never a silently unlimited channel.
 */
#include "levlimits.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Which channels `who` names: a channel, a point number, an axis or all.
 * Returns how many were marked in on[]. */
static int resolve(const struct chantab *t, const char *who, bool on[CHT_MAX_CHANNELS])
{
	int n = 0, c = cht_find_channel(t, who);
	char *end;
	long p = strtol(who, &end, 10);

	memset(on, 0, CHT_MAX_CHANNELS * sizeof(bool));
	for (int k = 0; k < t->n_channels; k++) {
		const struct cht_channel *ch = &t->ch[k];
		bool hit = c >= 0                  ? k == c
			 : !strcasecmp(who, "all") ? true
			 : (*end == 0 && end != who)
				 ? ch->point == p
				 : strlen(who) == 1 && (who[0] | 0x20) == ch->axis;
		if (hit) {
			on[k] = true;
			n++;
		}
	}
	return n;
}

int lim_parse(const char *text, size_t len, const char *name, const struct chantab *t,
	      double limit[CHT_MAX_CHANNELS], struct dl_err *err)
{
	const char *p = text, *end = text + len;
	bool on[CHT_MAX_CHANNELS];
	int line = 0, n = 0;

	for (int k = 0; k < CHT_MAX_CHANNELS; k++)
		limit[k] = NAN;
	while (p < end) {
		const char *nl = memchr(p, '\n', (size_t)(end - p));
		size_t ll = nl ? (size_t)(nl - p) : (size_t)(end - p);
		char buf[256], who[64], val[64], extra[8];
		line++;
		if (ll >= sizeof(buf))
			return dl_fail(err, DL_EINVAL, "%s:%d: line longer than %zu characters",
				       name, line, sizeof(buf) - 1);
		memcpy(buf, p, ll);
		buf[ll] = 0;
		p += ll + (nl != NULL);
		if (memchr(buf, 0, ll))
			return dl_fail(err, DL_EINVAL, "%s:%d: a NUL byte: not a text file", name,
				       line);
		char *hash = strchr(buf, '#');
		if (hash)
			*hash = 0;
		for (char *c = buf; *c; c++)
			if (*c == ',' || *c == '\t' || *c == '\r')
				*c = ' ';
		int f = sscanf(buf, "%63s %63s %7s", who, val, extra);
		if (f <= 0)
			continue; /* blank or comment */
		if (f != 2)
			return dl_fail(err, DL_EINVAL,
				       "%s:%d: expected 'CHANNEL LIMIT' (e.g. '1x 0.8'), got %s",
				       name, line,
				       f == 1 ? "a name alone" : "more than two fields");
		char *e;
		double v = strtod(val, &e);
		if (*e || !isfinite(v) || v <= 0)
			return dl_fail(err, DL_EINVAL,
				       "%s:%d: limit '%s' is not a positive number (m/s^2 peak)",
				       name, line, val);
		if (!resolve(t, who, on))
			return dl_fail(
				err, DL_EINVAL,
				"%s:%d: '%s' names no channel of the run (a channel such as 1x, a point 1..%d, an axis x/y/z, or all)",
				name, line, who, t->n_points);
		for (int k = 0; k < t->n_channels; k++)
			if (on[k])
				limit[k] = v;
	}
	for (int k = 0; k < t->n_channels; k++)
		n += !isnan(limit[k]);
	if (!n)
		return dl_fail(err, DL_EINVAL, "%s: no limits in it (lines look like '1x 0.8')",
			       name);
	return n;
}

int lim_load(const char *path, const struct chantab *t, double limit[CHT_MAX_CHANNELS],
	     struct dl_err *err)
{
	FILE *f = fopen(path, "rb");
	char *buf;
	size_t n;
	int rc;

	if (!f)
		return dl_fail(err, DL_EIO, "%s: cannot open: no such file or not readable", path);
	buf = dl_malloc(LIM_MAX_BYTES + 1);
	n = fread(buf, 1, LIM_MAX_BYTES + 1, f);
	if (ferror(f))
		rc = dl_fail(err, DL_EIO, "%s: read error", path);
	else if (n > LIM_MAX_BYTES)
		rc = dl_fail(err, DL_EINVAL, "%s: larger than %d bytes: not a limits table", path,
			     LIM_MAX_BYTES);
	else
		rc = lim_parse(buf, n, path, t, limit, err);
	fclose(f);
	free(buf);
	return rc;
}

bool lim_probe(const char *path)
{
	static const char sig[8] = { '\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n' };
	char head[8] = { 0 };
	FILE *f = fopen(path, "rb");
	size_t n;

	if (!f)
		return false;
	n = fread(head, 1, sizeof(head), f);
	fclose(f);
	return !(n == sizeof(head) && !memcmp(head, sig, sizeof(sig)));
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * campaign.c - the campaign file reader (campaign.h, campaign.md).
 *
 * inih hands over keys only, so a section without keys ([spectrum] to
 * run the spectra with their defaults) would go unseen: a first pass
 * over the lines finds every [section] header, the second (inifile)
 * reads the keys with their lines.
 */
#include "campaign.h"
#include "inifile.h"

#include <ctype.h>
#include <libgen.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const char *const kind_names[CAMP_NKINDS] = { "spectrum", "allan",    "ods",
						     "peaks",    "accuracy", "report" };

const char *camp_kind_name(enum camp_kind k)
{
	return (unsigned)k < CAMP_NKINDS ? kind_names[k] : "?";
}

bool camp_kind_per_pair(enum camp_kind k)
{
	return k == CAMP_PEAKS || k == CAMP_ACCURACY || k == CAMP_REPORT;
}

struct parse {
	struct campaign *c;
	const char *name;
	struct dl_err *err;
	unsigned seen; /* [campaign] keys given once */
};

static int kind_of(const char *section)
{
	for (int k = 0; k < CAMP_NKINDS; k++)
		if (!strcasecmp(section, kind_names[k]))
			return k;
	return -1;
}

/* "pair NAME": the name, else NULL */
static const char *pair_name(const char *section)
{
	if (strncasecmp(section, "pair", 4) || !isspace((unsigned char)section[4]))
		return NULL;
	section += 4;
	while (isspace((unsigned char)*section))
		section++;
	return *section ? section : NULL;
}

/* A name that goes into output file names: letters, digits, . _ - */
static bool safe_name(const char *s)
{
	if (!*s || *s == '.' || strlen(s) >= 64)
		return false;
	for (; *s; s++)
		if (!isalnum((unsigned char)*s) && !strchr("._-", *s))
			return false;
	return true;
}

static int copy_value(struct parse *p, int line, const char *key, const char *v, char *dst,
		      size_t n)
{
	if (!*v)
		return inifile_bad(p->err, p->name, line, "%s: empty value", key);
	if (!dl_strlcpy(dst, v, n))
		return inifile_bad(p->err, p->name, line, "%s: value longer than %zu characters",
				   key, n - 1);
	return 0;
}

/* runs = catalog: imu=... label=... test=... since=... */
static int parse_query(struct parse *p, int line, const char *v)
{
	struct campaign *c = p->c;
	char buf[CAMP_VALUE], *save = NULL, *w;

	dl_strlcpy(buf, v, sizeof buf);
	c->query = true;
	c->query_line = line;
	for (w = strtok_r(buf + strlen("catalog:"), " \t", &save); w;
	     w = strtok_r(NULL, " \t", &save)) {
		char *eq = strchr(w, '='), *dst;

		if (!eq || !eq[1])
			return inifile_bad(p->err, p->name, line,
					   "runs: '%s' in a catalog query must be KEY=VALUE "
					   "(imu, label, test, since)",
					   w);
		*eq = 0;
		dst = !strcmp(w, "imu")   ? c->q_imu
		    : !strcmp(w, "label") ? c->q_label
		    : !strcmp(w, "test")  ? c->q_test
		    : !strcmp(w, "since") ? c->q_since
					  : NULL;
		if (!dst)
			return inifile_bad(p->err, p->name, line,
					   "runs: unknown catalog query key '%s' (imu, label, "
					   "test, since)",
					   w);
		if (!dl_strlcpy(dst, eq + 1, 64))
			return inifile_bad(p->err, p->name, line, "runs: %s: value too long", w);
	}
	return 0;
}

static int campaign_key(struct parse *p, const char *key, const char *v, int line)
{
	static const char *const once[] = { "name",         "catalog",     "output",    "pairs",
					    "before-label", "after-label", "confidence" };
	struct campaign *c = p->c;

	for (unsigned i = 0; i < sizeof once / sizeof once[0]; i++)
		if (!strcmp(key, once[i])) {
			if (p->seen & (1u << i))
				return inifile_bad(p->err, p->name, line, "%s given twice", key);
			p->seen |= 1u << i;
		}
	if (!strcmp(key, "name"))
		return copy_value(p, line, key, v, c->name, sizeof c->name);
	if (!strcmp(key, "catalog"))
		return copy_value(p, line, key, v, c->catalog, sizeof c->catalog);
	if (!strcmp(key, "output"))
		return copy_value(p, line, key, v, c->output, sizeof c->output);
	if (!strcmp(key, "before-label"))
		return copy_value(p, line, key, v, c->before_label, sizeof c->before_label);
	if (!strcmp(key, "after-label"))
		return copy_value(p, line, key, v, c->after_label, sizeof c->after_label);
	if (!strcmp(key, "confidence")) {
		if (!inifile_double(v, &c->confidence) || !(c->confidence > 0) ||
		    !(c->confidence < 1))
			return inifile_bad(p->err, p->name, line,
					   "confidence: '%s' must be a number in (0, 1)", v);
		return 0;
	}
	if (!strcmp(key, "pairs")) {
		c->pairing_line = line;
		if (!strcmp(v, "by-serial-test"))
			c->pairing = CAMP_PAIR_AUTO;
		else if (!strcmp(v, "explicit"))
			c->pairing = CAMP_PAIR_EXPLICIT;
		else
			return inifile_bad(p->err, p->name, line,
					   "pairs: '%s' must be by-serial-test or explicit", v);
		return 0;
	}
	if (!strcmp(key, "runs")) {
		if (!strncmp(v, "catalog:", 8))
			return parse_query(p, line, v);
		if (c->nglobs == CAMP_MAX_GLOBS)
			return inifile_bad(p->err, p->name, line, "more than %d runs lines",
					   CAMP_MAX_GLOBS);
		c->glob_line[c->nglobs] = line;
		return copy_value(p, line, key, v, c->glob[c->nglobs++], CAMP_VALUE);
	}
	return inifile_bad(p->err, p->name, line,
			   "unknown key '%s' in [campaign] (name, catalog, output, runs, pairs, "
			   "before-label, after-label, confidence)",
			   key);
}

static int pair_key(struct parse *p, const char *pname, const char *key, const char *v, int line,
		    int section_line)
{
	struct campaign *c = p->c;
	struct camp_pair_spec *ps = NULL;

	for (int i = 0; i < c->npairs; i++)
		if (!strcmp(c->pairs[i].name, pname))
			ps = &c->pairs[i];
	if (!ps)
		return inifile_bad(p->err, p->name, line, "internal: pair section not seen");
	if (!strcmp(key, "before") || !strcmp(key, "after")) {
		bool b = key[0] == 'b';
		int *l = b ? &ps->before_line : &ps->after_line;

		if (*l)
			return inifile_bad(p->err, p->name, line, "%s given twice in [pair %s]",
					   key, pname);
		*l = line;
		return copy_value(p, line, key, v, b ? ps->before : ps->after, CAMP_VALUE);
	}
	return inifile_bad(p->err, p->name, line, "unknown key '%s' in [pair %s] (before, after)",
			   key, pname);
}

static int analysis_key(struct parse *p, int k, const char *key, const char *v, int line)
{
	struct camp_analysis *a = &p->c->an[k];
	struct camp_opt *o;

	for (int i = 0; i < a->nopts; i++)
		if (!strcmp(a->opt[i].key, key))
			return inifile_bad(p->err, p->name, line,
					   "%s: option '%s' given twice (also line %d)",
					   kind_names[k], key, a->opt[i].line);
	if (a->nopts == CAMP_MAX_OPTS)
		return inifile_bad(p->err, p->name, line, "%s: more than %d options", kind_names[k],
				   CAMP_MAX_OPTS);
	if (strlen(key) >= sizeof a->opt[0].key || key[0] == '-')
		return inifile_bad(p->err, p->name, line,
				   "%s: '%s' is not an option name (write it without '--')",
				   kind_names[k], key);
	o = &a->opt[a->nopts++];
	dl_strlcpy(o->key, key, sizeof o->key);
	o->line = line;
	if (!dl_strlcpy(o->value, v, sizeof o->value))
		return inifile_bad(p->err, p->name, line, "%s: value too long", key);
	return 0;
}

static int on_key(void *user, const char *section, const char *key, const char *value, int line,
		  int section_line)
{
	struct parse *p = user;
	const char *pname;
	int k;

	if (!section_line)
		return inifile_bad(p->err, p->name, line, "'%s' before any [section]", key);
	if (!strcmp(section, "campaign"))
		return campaign_key(p, key, value, line);
	if ((pname = pair_name(section)))
		return pair_key(p, pname, key, value, line, section_line);
	if ((k = kind_of(section)) >= 0)
		return analysis_key(p, k, key, value, line);
	return inifile_bad(p->err, p->name, section_line, "internal: section [%s] not seen",
			   section);
}

/* First pass: every [section] header, so that a section without keys
 * still counts and an unknown one is named at its line. */
static int scan_sections(struct parse *p, const char *text, size_t len)
{
	struct campaign *c = p->c;
	int line = 0;
	bool have_campaign = false;

	for (size_t pos = 0; pos < len;) {
		const char *l = text + pos, *nl = memchr(l, '\n', len - pos);
		size_t n = nl ? (size_t)(nl - l) : len - pos;
		char sec[256];
		const char *s = l, *end;
		const char *pname;
		int k;

		pos += n + 1;
		line++;
		while (s < l + n && isspace((unsigned char)*s))
			s++;
		if (s == l + n || *s != '[')
			continue;
		end = memchr(s, ']', (size_t)(l + n - s));
		if (!end)
			continue; /* inifile reports the syntax error */
		s++;
		while (s < end && isspace((unsigned char)*s))
			s++;
		while (end > s && isspace((unsigned char)end[-1]))
			end--;
		if ((size_t)(end - s) >= sizeof sec)
			return inifile_bad(p->err, p->name, line, "section name too long");
		memcpy(sec, s, (size_t)(end - s));
		sec[end - s] = 0;
		if (!strcmp(sec, "campaign")) {
			if (have_campaign)
				return inifile_bad(p->err, p->name, line,
						   "a second [campaign] section");
			have_campaign = true;
		} else if ((pname = pair_name(sec))) {
			struct camp_pair_spec *ps;

			if (!safe_name(pname))
				return inifile_bad(p->err, p->name, line,
						   "pair name '%s': use letters, digits, '.', '_' "
						   "and '-' (it names output files)",
						   pname);
			for (int i = 0; i < c->npairs; i++)
				if (!strcmp(c->pairs[i].name, pname))
					return inifile_bad(p->err, p->name, line,
							   "pair '%s' defined twice (also line %d)",
							   pname, c->pairs[i].line);
			if (c->npairs == CAMP_MAX_PAIRS)
				return inifile_bad(p->err, p->name, line, "more than %d pairs",
						   CAMP_MAX_PAIRS);
			c->pairs = dl_realloc(c->pairs, (size_t)(c->npairs + 1) * sizeof *ps);
			ps = &c->pairs[c->npairs++];
			memset(ps, 0, sizeof *ps);
			dl_strlcpy(ps->name, pname, sizeof ps->name);
			ps->line = line;
		} else if ((k = kind_of(sec)) >= 0) {
			if (c->an[k].enabled)
				return inifile_bad(p->err, p->name, line,
						   "[%s] given twice (also line %d)", sec,
						   c->an[k].line);
			c->an[k].enabled = true;
			c->an[k].line = line;
		} else {
			return inifile_bad(
				p->err, p->name, line,
				"unknown analysis [%s] (known: spectrum, allan, ods, peaks, "
				"accuracy, report; also [campaign] and [pair NAME])",
				sec);
		}
	}
	if (!have_campaign)
		return inifile_bad(p->err, p->name, 1, "no [campaign] section");
	return 0;
}

/* What the sections say together. */
static int check(struct parse *p)
{
	struct campaign *c = p->c;
	bool any = false;

	for (int k = 0; k < CAMP_NKINDS; k++)
		any |= c->an[k].enabled;
	if (!any)
		return inifile_bad(
			p->err, p->name, 1,
			"no analysis: add a section [spectrum], [allan], [ods], [peaks], "
			"[accuracy] or [report]");
	if (!c->catalog[0])
		return inifile_bad(p->err, p->name, 1, "[campaign] needs catalog = FILE.db");
	if (!c->output[0])
		return inifile_bad(p->err, p->name, 1, "[campaign] needs output = DIR");
	for (int i = 0; i < c->npairs; i++) {
		struct camp_pair_spec *ps = &c->pairs[i];

		if (!ps->before[0] || !ps->after[0])
			return inifile_bad(p->err, p->name, ps->line,
					   "[pair %s] needs both before = RUN and after = RUN",
					   ps->name);
	}
	if (c->pairing == CAMP_PAIR_EXPLICIT && !c->npairs)
		return inifile_bad(p->err, p->name, c->pairing_line,
				   "pairs = explicit, but no [pair NAME] section");
	if (c->pairing == CAMP_PAIR_AUTO && c->npairs)
		return inifile_bad(p->err, p->name, c->pairs[0].line,
				   "[pair %s] needs pairs = explicit in [campaign]",
				   c->pairs[0].name);
	if (c->pairing == CAMP_PAIR_AUTO && !c->nglobs && !c->query)
		return inifile_bad(p->err, p->name, 1,
				   "no runs: give runs = GLOB... or runs = catalog: QUERY");
	if (!strcmp(c->before_label, c->after_label))
		return inifile_bad(p->err, p->name, 1, "before-label and after-label are both '%s'",
				   c->before_label);
	return 0;
}

int camp_parse(struct campaign *c, const char *text, size_t len, const char *name, const char *dir,
	       struct dl_err *err)
{
	struct parse p = { c, name, err, 0 };
	int rc;

	memset(c, 0, sizeof *c);
	dl_strlcpy(c->path, name, sizeof c->path);
	dl_strlcpy(c->dir, dir, sizeof c->dir);
	dl_strlcpy(c->before_label, "before", sizeof c->before_label);
	dl_strlcpy(c->after_label, "after", sizeof c->after_label);
	c->confidence = 0.95;
	if ((rc = scan_sections(&p, text, len)) ||
	    (rc = inifile_parse(text, len, name, on_key, &p, err)))
		return rc;
	return check(&p);
}

int camp_load(struct campaign *c, const char *path, struct dl_err *err)
{
	char *text, dirbuf[4096], real[PATH_MAX];
	size_t len;
	int rc;

	memset(c, 0, sizeof *c);
	if ((rc = inifile_slurp(path, &text, &len, err)))
		return rc;
	dl_strlcpy(dirbuf, path, sizeof dirbuf);
	/* absolute: the catalog records paths that mean the same from any
	 * directory (and on every node of a cluster) */
	rc = camp_parse(c, text, len, path, realpath(dirname(dirbuf), real) ? real : dirbuf, err);
	free(text);
	return rc;
}

void camp_release(struct campaign *c)
{
	free(c->pairs);
	c->pairs = NULL;
	c->npairs = 0;
}

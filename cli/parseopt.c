/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * parseopt.c - parsing argv against an option table and printing the
 * table as usage text (parseopt.h).  Own code, not getopt_long: the table
 * carries validation and help, and errors name the new spelling of a
 * renamed option or the closest one of a mistyped name.
 */
#include "parseopt.h"
#include "cli.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define USAGE_COL 24

static bool parses(const struct po_opt *o)
{
	return o->kind != PO_HEADING && o->kind != PO_ARGS && o->long_name;
}

/* A table with its PO_INCLUDE tables spread in: what parsing looks at. */
struct flat {
	const struct po_opt *o[256];
	int n;
};

static void flatten(struct flat *f, const struct po_opt *opts)
{
	for (const struct po_opt *o = opts; o->kind != PO_END; o++)
		if (o->kind == PO_INCLUDE)
			flatten(f, o->value);
		else if (f->n < 256)
			f->o[f->n++] = o;
}

/* whether the option takes a value */
static bool takes(const struct po_opt *o)
{
	return o->arg && !(o->flags & PO_LIST);
}

/* Levenshtein distance, case-insensitive, of two short names. */
static int distance(const char *a, const char *b)
{
	size_t na = strlen(a), nb = strlen(b);
	int row[128], prev;

	if (na > 120 || nb > 120)
		return 1000;
	for (size_t j = 0; j <= nb; j++)
		row[j] = (int)j;
	for (size_t i = 1; i <= na; i++) {
		prev = row[0];
		row[0] = (int)i;
		for (size_t j = 1; j <= nb; j++) {
			int sub = prev + (tolower((unsigned char)a[i - 1]) !=
					  tolower((unsigned char)b[j - 1]));
			int best = row[j] + 1 < row[j - 1] + 1 ? row[j] + 1 : row[j - 1] + 1;
			prev = row[j];
			row[j] = sub < best ? sub : best;
		}
	}
	return row[nb];
}

const char *po_closest(const char *typed, const char *const *names, int n)
{
	const char *best = NULL;
	int bd = 1000, limit = (int)strlen(typed) / 3;

	if (limit < 1)
		limit = 1;
	for (int i = 0; i < n; i++) {
		int d = distance(typed, names[i]);
		if (*typed && !strncmp(names[i], typed, strlen(typed)))
			d = 0;
		if (d < bd) {
			bd = d;
			best = names[i];
		}
	}
	return bd <= limit ? best : NULL;
}

noreturn static void unknown_long(const char *cmd, const struct flat *f, const char *name)
{
	const char *names[256], *near;
	int n = 0;

	for (int i = 0; i < f->n; i++)
		if (parses(f->o[i]) && f->o[i]->kind != PO_RENAMED && !(f->o[i]->flags & PO_HIDDEN))
			names[n++] = f->o[i]->long_name;
	near = po_closest(name, names, n);
	if (near)
		usage_error(cmd, "unknown option '--%s'; did you mean '--%s'?", name, near);
	usage_error(cmd, "unknown option '--%s'", name);
}

/* The entry of "--name" (len characters): exact, else a unique prefix. */
static const struct po_opt *find_long(const char *cmd, const struct flat *f, const char *name,
				      size_t len)
{
	const struct po_opt *hit = NULL;
	char typed[128];

	for (int i = 0; i < f->n; i++)
		if (parses(f->o[i]) && strlen(f->o[i]->long_name) == len &&
		    !strncmp(f->o[i]->long_name, name, len))
			return f->o[i];
	for (int i = 0; i < f->n; i++) {
		const struct po_opt *o = f->o[i];
		if (!parses(o) || strncmp(o->long_name, name, len))
			continue;
		if (hit)
			usage_error(cmd, "'--%.*s' is ambiguous: --%s or --%s?", (int)len, name,
				    hit->long_name, o->long_name);
		hit = o;
	}
	if (hit)
		return hit;
	snprintf(typed, sizeof typed, "%.*s", (int)(len < 100 ? len : 100), name);
	unknown_long(cmd, f, typed);
}

static const struct po_opt *find_short(const char *cmd, const struct flat *f, char c)
{
	for (int i = 0; i < f->n; i++)
		if (parses(f->o[i]) && f->o[i]->short_name == c)
			return f->o[i];
	usage_error(cmd, "unknown option '-%c'", c);
}

static void range_error(const char *cmd, const char *opt, const struct po_opt *o)
{
	if (o->min == 0 && isinf(o->max) && (o->flags & PO_MIN_OPEN))
		usage_error(cmd, "%s must be positive", opt);
	if (o->min == 0 && isinf(o->max))
		usage_error(cmd, "%s must be >= 0", opt);
	if (isinf(o->max))
		usage_error(cmd, "%s must be %s %g", opt,
			    o->flags & PO_MIN_OPEN ? ">" : ">=", o->min);
	if (o->flags & (PO_MIN_OPEN | PO_MAX_OPEN))
		usage_error(cmd, "%s must be between %g and %g", opt, o->min, o->max);
	usage_error(cmd, "%s must be %.17g..%.17g", opt, o->min, o->max);
}

static void check_range(const char *cmd, const char *opt, const struct po_opt *o, double v)
{
	bool lo = (o->flags & PO_MIN_OPEN) ? v > o->min : v >= o->min;
	bool hi = (o->flags & PO_MAX_OPEN) ? v < o->max : v <= o->max;

	if (!(lo && hi))
		range_error(cmd, opt, o);
}

/* "md, csv or json" from "md|csv|json" */
static void choices_text(const char *choices, char *buf, size_t n)
{
	size_t k = 0;
	const char *last = strrchr(choices, '|');

	for (const char *p = choices; *p && k + 5 < n; p++) {
		if (*p != '|') {
			buf[k++] = *p;
		} else if (p == last) {
			memcpy(buf + k, " or ", 4);
			k += 4;
		} else {
			memcpy(buf + k, ", ", 2);
			k += 2;
		}
	}
	buf[k] = '\0';
}

static void set_enum(const char *cmd, const char *opt, const struct po_opt *o, const char *arg)
{
	const char *p = o->choices;
	char list[256];

	for (int i = 0; *p; i++) {
		size_t len = strcspn(p, "|");
		if (strlen(arg) == len && !strncasecmp(p, arg, len)) {
			*(int *)o->value = i;
			return;
		}
		p += len + (p[len] == '|');
	}
	choices_text(o->choices, list, sizeof list);
	usage_error(cmd, "%s must be %s (not '%s')", opt, list, arg);
}

static void apply(const char *cmd, const struct po_opt *o, const char *arg)
{
	char opt[140];
	double v;

	snprintf(opt, sizeof opt, "--%s", o->long_name);
	switch (o->kind) {
	case PO_FLAG: *(bool *)o->value = true; break;
	case PO_STRING: *(const char **)o->value = arg; break;
	case PO_ENUM: set_enum(cmd, opt, o, arg); break;
	case PO_CALL: o->call(cmd, opt, arg, o->value); break;
	case PO_RENAMED: usage_error(cmd, "%s is now %s", opt, o->help);
	case PO_INT:
	case PO_I64:
		v = (double)cli_int(cmd, opt, arg);
		check_range(cmd, opt, o, v);
		if (o->kind == PO_INT)
			*(int *)o->value = (int)v;
		else
			*(int64_t *)o->value = cli_int(cmd, opt, arg);
		break;
	case PO_DOUBLE:
		v = cli_double(cmd, opt, arg);
		check_range(cmd, opt, o, v);
		*(double *)o->value = v;
		break;
	default: break;
	}
}

/* "--name[=value]" at argv[*i]; takes the next word as value if needed */
static void parse_long(const char *cmd, const struct flat *opts, int argc, char **argv, int *i)
{
	const char *name = argv[*i] + 2, *eq = strchr(name, '=');
	const struct po_opt *o = find_long(cmd, opts, name,
					   eq ? (size_t)(eq - name) : strlen(name));
	const char *arg = eq ? eq + 1 : NULL;

	if (o->kind == PO_RENAMED)
		apply(cmd, o, NULL);
	if (!takes(o) && arg)
		usage_error(cmd, "--%s takes no value", o->long_name);
	if (takes(o) && !arg) {
		if (*i + 1 >= argc)
			usage_error(cmd, "--%s needs a value (%s)", o->long_name, o->arg);
		arg = argv[++*i];
	}
	apply(cmd, o, arg);
}

/* "-abc" / "-ovalue" / "-o value" at argv[*i] */
static void parse_short(const char *cmd, const struct flat *opts, int argc, char **argv, int *i)
{
	for (const char *p = argv[*i] + 1; *p; p++) {
		const struct po_opt *o = find_short(cmd, opts, *p);
		if (!takes(o)) {
			apply(cmd, o, NULL);
			continue;
		}
		if (p[1]) {
			apply(cmd, o, p + 1);
		} else {
			if (*i + 1 >= argc)
				usage_error(cmd, "-%c needs a value (%s)", *p, o->arg);
			apply(cmd, o, argv[++*i]);
		}
		return;
	}
}

int po_parse(const char *cmd, const struct po_opt *opts, int argc, char **argv)
{
	const struct po_opt *args = NULL;
	struct flat f = { .n = 0 };
	bool options = true;
	int n = 0;

	flatten(&f, opts);
	for (int i = 0; i < f.n; i++)
		if (f.o[i]->kind == PO_ARGS)
			args = f.o[i];
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];
		if (options && !strcmp(a, "--")) {
			options = false;
		} else if (options && a[0] == '-' && a[1] == '-') {
			parse_long(cmd, &f, argc, argv, &i);
		} else if (options && a[0] == '-' && a[1]) {
			parse_short(cmd, &f, argc, argv, &i);
		} else if (args) {
			args->call(cmd, NULL, argv[i], args->value);
		} else {
			argv[n++] = argv[i];
		}
	}
	return n;
}

/* help text lines after the first, indented to the column */
static void print_help_text(FILE *out, const char *help, int col)
{
	for (const char *p = help; *p;) {
		size_t len = strcspn(p, "\n");
		fprintf(out, "%.*s\n", (int)len, p);
		p += len;
		if (*p == '\n' && *++p)
			fprintf(out, "%*s", col, "");
	}
}

/* "  left    help..." with the help at col (on the next line if left is long) */
static void print_entry(FILE *out, const char *left, const char *help, int col)
{
	if ((int)strlen(left) + 1 < col)
		fprintf(out, "%-*s", col, left);
	else
		fprintf(out, "%s\n%*s", left, col, "");
	print_help_text(out, help ? help : "", col);
}

static void usage_at(FILE *out, const struct po_opt *opts, int indent)
{
	int col = USAGE_COL + indent - 2;

	for (const struct po_opt *o = opts; o->kind != PO_END; o++) {
		char left[160];

		if (o->kind == PO_HEADING) {
			fprintf(out, "%s%*s%s\n", o == opts ? "" : "\n", indent - 2, "", o->help);
			continue;
		}
		if (!parses(o) || o->kind == PO_RENAMED || (o->flags & PO_HIDDEN))
			continue;
		if (o->short_name)
			snprintf(left, sizeof left, "%*s-%c, --%s%s%s", indent, "", o->short_name,
				 o->long_name, o->arg ? " " : "", o->arg ? o->arg : "");
		else
			snprintf(left, sizeof left, "%*s--%s%s%s", indent, "", o->long_name,
				 o->arg ? " " : "", o->arg ? o->arg : "");
		print_entry(out, left, o->help, col);
	}
}

void po_usage(FILE *out, const struct po_opt *opts)
{
	usage_at(out, opts, 2);
}

void po_print_help(FILE *out, const struct cmd_help *h)
{
	fputs(h->synopsis, out);
	if (h->about)
		fprintf(out, "\n%s", h->about);
	for (const struct cmd_sub *c = h->subs; c && c->synopsis; c++) {
		char left[160];

		if (c == h->subs)
			fputs("\nsub-commands:\n", out);
		snprintf(left, sizeof left, "  %s", c->synopsis);
		print_entry(out, left, c->about, USAGE_COL);
		usage_at(out, c->opts, 6);
	}
	if (h->opts) {
		fputc('\n', out);
		po_usage(out, h->opts);
	}
	if (h->examples)
		fprintf(out, "\n%s", h->examples);
}

void po_list(FILE *out, const struct cmd_help *h)
{
	struct flat f = { .n = 0 };

	if (h->opts)
		flatten(&f, h->opts);
	for (const struct cmd_sub *c = h->subs; c && c->synopsis; c++)
		flatten(&f, c->opts);
	for (int i = 0; i < f.n; i++) {
		const struct po_opt *o = f.o[i];
		bool seen = false;

		for (int k = 0; k < i && !seen; k++) /* a shared group or name: once */
			seen = f.o[k] == o || (parses(f.o[k]) && parses(o) &&
					       !strcmp(f.o[k]->long_name, o->long_name));
		if (!seen && parses(o) && o->kind != PO_RENAMED && !(o->flags & PO_HIDDEN))
			fprintf(out, "--%s\n", o->long_name);
	}
}

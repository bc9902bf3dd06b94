/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * parseopt.h - option tables: each command declares its options once, in
 * one table that parses argv and generates the usage text, in the spirit
 * of git's parse-options.  A table is a static array of struct po_opt
 * ending in PO_END_OF_TABLE; its entries point at the command's settings
 * (a file-scope struct, so the table is a constant and `help` can print
 * it without running the command).  Groups of options several commands
 * take (output, spectral, run metadata, gyro input) are macros in the
 * header of their module, declared once and spread into each table.
 *
 * One meaning per option name across all commands: when a name changes
 * meaning, the old spelling stays in the table as PO_RENAMED and names the
 * new one.  A mistyped option or command gets "did you mean".
 */
#ifndef DL_PARSEOPT_H
#define DL_PARSEOPT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

enum po_kind {
	PO_END,
	PO_HEADING,
	PO_FLAG,
	PO_INT,
	PO_I64,
	PO_DOUBLE,
	PO_STRING,
	PO_ENUM,
	PO_CALL,
	PO_RENAMED,
	PO_ARGS,
	PO_INCLUDE,
};

/* flags */
enum {
	PO_HIDDEN = 1,   /* parsed, not in the usage (see its PO_RENAMED twin) */
	PO_MIN_OPEN = 2, /* the range excludes min */
	PO_MAX_OPEN = 4, /* the range excludes max */
	PO_LIST = 8,     /* the arg names the positional arguments that follow
			    * (--before RUN...): shown, not taken */
};

/* What a PO_CALL or PO_ARGS entry runs: `opt` is "--name" (NULL for a
 * positional argument), `arg` its value (NULL for an option without one).
 * Bad values are usage_error(cmd, ...). */
typedef void po_call_fn(const char *cmd, const char *opt, const char *arg, void *value);

struct po_opt {
	enum po_kind kind;
	char short_name;       /* 0: none */
	const char *long_name; /* without "--" */
	const char *arg;       /* argument name in the usage; NULL: takes none */
	const char *help;      /* usage text ('\n' continues it); PO_RENAMED:
				  * the new name and what it means */
	void *value;           /* bool, int, int64_t, double, const char *, int */
	double min, max;       /* PO_INT, PO_I64, PO_DOUBLE: allowed range */
	const char *choices;   /* PO_ENUM: "md|csv|json" (case-insensitive) */
	po_call_fn *call;
	unsigned flags;
};

#define PO_END_OF_TABLE \
	{ \
		.kind = PO_END \
	}
#define PO_HEAD(text) \
	{ \
		.kind = PO_HEADING, .help = (text) \
	}
#define PO_FLAG_OPT(s, l, v, h) \
	{ \
		.kind = PO_FLAG, .short_name = (s), .long_name = (l), .help = (h), .value = (v) \
	}
#define PO_NUM_(k, s, l, v, a, lo, hi, open, h) \
	{ \
		.kind = (k), .short_name = (s), .long_name = (l), .arg = (a), .help = (h), \
		.value = (v), .min = (lo), .max = (hi), .flags = (open) \
	}
#define PO_INT_OPT(s, l, v, a, lo, hi, h) PO_NUM_(PO_INT, s, l, v, a, lo, hi, 0, h)
#define PO_I64_OPT(s, l, v, a, lo, hi, h) PO_NUM_(PO_I64, s, l, v, a, lo, hi, 0, h)
#define PO_DOUBLE_OPT(s, l, v, a, lo, hi, h) PO_NUM_(PO_DOUBLE, s, l, v, a, lo, hi, 0, h)
/* any value (no range) */
#define PO_INT_ANY(s, l, v, a, h) PO_INT_OPT(s, l, v, a, -INFINITY, INFINITY, h)
#define PO_DOUBLE_ANY(s, l, v, a, h) PO_DOUBLE_OPT(s, l, v, a, -INFINITY, INFINITY, h)
/* a range with open ends: open = PO_MIN_OPEN | PO_MAX_OPEN */
#define PO_DOUBLE_OPEN(s, l, v, a, lo, hi, open, h) PO_NUM_(PO_DOUBLE, s, l, v, a, lo, hi, open, h)
#define PO_POSITIVE(s, l, v, a, h) PO_DOUBLE_OPEN(s, l, v, a, 0, INFINITY, PO_MIN_OPEN, h)
#define PO_STRING_OPT(s, l, v, a, h) \
	{ \
		.kind = PO_STRING, .short_name = (s), .long_name = (l), .arg = (a), .help = (h), \
		.value = (v) \
	}
#define PO_ENUM_OPT(s, l, v, a, ch, h) \
	{ \
		.kind = PO_ENUM, .short_name = (s), .long_name = (l), .arg = (a), .help = (h), \
		.value = (v), .choices = (ch) \
	}
#define PO_CALL_OPT(s, l, v, a, fn, h) \
	{ \
		.kind = PO_CALL, .short_name = (s), .long_name = (l), .arg = (a), .help = (h), \
		.value = (v), .call = (fn) \
	}
/* --before RUN...: switches where the positional arguments that follow go */
#define PO_SWITCH(l, v, a, fn, h) \
	{ \
		.kind = PO_CALL, .long_name = (l), .arg = (a), .help = (h), .value = (v), \
		.call = (fn), .flags = PO_LIST \
	}
#define PO_RENAMED_OPT(l, now) \
	{ \
		.kind = PO_RENAMED, .long_name = (l), .help = (now) \
	}
/* every option of another table (a group shared by sub-commands, whose
 * help shows it once): parsed here, not printed here */
#define PO_INCLUDE_TABLE(t) \
	{ \
		.kind = PO_INCLUDE, .value = (void *)(t) \
	}
/* positional arguments go to fn in order instead of staying in argv */
#define PO_ARGS_CALL(v, fn) \
	{ \
		.kind = PO_ARGS, .value = (v), .call = (fn) \
	}

/* A sub-command (`model modes`): its synopsis, what it does, its table. */
struct cmd_sub {
	const char *synopsis; /* "modes IMU"; NULL ends a list */
	const char *about;    /* '\n' continues it */
	const struct po_opt *opts;
};

/* Everything `help` prints about a command: the synopsis ("usage: ..."
 * lines), what it does, its sub-commands with their options, the options
 * (from the table) and examples (each a line run by
 * tests/cli/t030-help-examples.sh). */
struct cmd_help {
	const char *synopsis;
	const char *about;
	const struct po_opt *opts;  /* NULL: about says it all */
	const char *examples;       /* "example:\n    ditherlab ...\n" */
	const struct cmd_sub *subs; /* NULL: none */
};

/*
 * Parses argv[1..argc-1] against the table: "--name value", "--name=value",
 * a unique prefix of a name, "-x value", "-xvalue", bundled flags ("-fq"),
 * "--" ending the options.  Positional arguments are left in
 * argv[0..n-1] (in order; argv[0], the command name, is overwritten) and
 * n is returned, unless the table has a PO_ARGS entry.  A bad option or
 * value is usage_error(cmd, ...): exit 2.
 */
int po_parse(const char *cmd, const struct po_opt *opts, int argc, char **argv);

/* The option lines of a table, aligned, as `help` shows them. */
void po_usage(FILE *out, const struct po_opt *opts);

/* Prints a command's whole help (synopsis, about, options, examples). */
void po_print_help(FILE *out, const struct cmd_help *h);

/* One "--name" per line for every option a command's tables parse
 * (hidden and renamed ones left out): what the help test checks the
 * usage against. */
void po_list(FILE *out, const struct cmd_help *h);

/* Of the n names, the one closest to `typed` (edit distance at most a
 * third of its length, at least 1, or a name it is a prefix of); NULL if
 * none is close. */
const char *po_closest(const char *typed, const char *const *names, int n);

#endif

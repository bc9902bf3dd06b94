/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-catalog.c - `ditherlab catalog DB add|list|show|forget`: the run
 * catalog (formats/catalog.md) from the command line.  add indexes run
 * files (a directory recursively), list and show print what it holds,
 * forget removes rows and never files.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "progline.h"
#include "../campaign/cattab.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static struct catalog_cli {
	const char *imu, *label, *test, *since;
	int format;
	bool quiet, results;
} cli;

static const struct po_opt add_opts[] = {
	PO_FLAG_OPT('q', "quiet", &cli.quiet, "no line per file, no summary"),
	PO_END_OF_TABLE,
};

static const struct po_opt list_opts[] = {
	PO_STRING_OPT(0, "imu", &cli.imu, "SERIAL", "only runs of this IMU serial"),
	PO_STRING_OPT(0, "label", &cli.label, "L",
		      "only runs with this label (before, after, ...)"),
	PO_STRING_OPT(0, "test", &cli.test, "N", "only runs of this test number"),
	PO_STRING_OPT(0, "since", &cli.since, "TIME",
		      "only runs that started at or after TIME (ISO 8601,\n"
		      "2026-12-14 or 2026-12-14T09:30:00Z)"),
	PO_ENUM_OPT(0, "format", &cli.format, "F", "md|csv|json", "md (default), csv or json"),
	PO_END_OF_TABLE,
};

static const struct po_opt no_opts[] = { PO_END_OF_TABLE };

static const struct po_opt forget_opts[] = {
	PO_FLAG_OPT(0, "results", &cli.results,
		    "forget result rows of the task ids given (\"*\": all)\ninstead of runs"),
	PO_END_OF_TABLE,
};

static const struct cmd_sub catalog_subs[] = {
	{ "DB add RUN...|DIR...",
	  "index run files (a directory: every *.h5 under it);\n"
	  "unchanged files are not re-hashed, moved ones updated",
	  add_opts },
	{ "DB list", "the runs, filtered, as md, csv or json", list_opts },
	{ "DB show RUN|SHA256", "one run in full and the results made from it", no_opts },
	{ "DB forget RUN|SHA256...", "remove rows (never files)", forget_opts },
	{ NULL, NULL, NULL },
};

const struct cmd_help cmd_catalog_help = {
	"usage: ditherlab catalog DB <sub> [args]\n",
	"The run catalog: an SQLite database (formats/catalog.md) with one row per\n"
	"run file (path, SHA-256, IMU serial, label, test number, times, rates,\n"
	"channels, gyros, completeness, gaps) and one per derived result (what\n"
	"`ditherlab campaign` made, from which inputs and options).  DB is created\n"
	"by the first `add`; a file that is not a ditherlab catalog is refused and\n"
	"never written.\n",
	NULL,
	"examples:\n"
	"    ditherlab catalog new.db add before.h5 after.h5\n"
	"    ditherlab catalog runs.db list --label before --format csv\n"
	"    ditherlab catalog runs.db show before.h5\n",
	catalog_subs,
};

static struct cat_db *open_db(const char *path, unsigned flags)
{
	struct dl_err err = DL_ERR_INIT;
	struct cat_db *db = cat_open(path, flags, &err);

	if (!db)
		die_err(&err);
	return db;
}

struct add_stats {
	int n[5], errors, skipped, not_runs;
	bool quiet;
};

/* One file; in a directory (in_dir) an .h5 that is not a run file (a
 * spectrum or ODS file of a campaign's output tree) is skipped and
 * counted, named on its own line: only a file asked for by name is an
 * error. */
static void add_one(struct cat_db *db, const char *path, struct add_stats *st, bool in_dir)
{
	struct dl_err err = DL_ERR_INIT;
	enum cat_add_outcome how;
	struct cat_run *r = dl_malloc(sizeof *r);
	int rc = cat_add_run(db, path, &how, r, &err);

	if (rc == DL_EINVAL && in_dir) {
		if (!st->quiet)
			printf("skipped    %s\n", err.msg);
		st->not_runs++;
	} else if (rc) {
		warn("%s", err.msg);
		st->errors++;
	} else {
		st->n[how]++;
		if (!st->quiet && how == CAT_DUPLICATE)
			printf("duplicate  %s (same SHA-256 as %s)\n", path, r->path);
		else if (!st->quiet)
			printf("%-10s %s%s\n", cat_add_outcome_name(how), path,
			       r->writing ? " (still being written)" : "");
	}
	free(r);
}

/* Every *.h5 under dir, in name order (so the output does not depend on
 * the directory's order). */
static void add_dir(struct cat_db *db, const char *dir, struct add_stats *st, int depth)
{
	struct dirent **ents;
	int n = scandir(dir, &ents, NULL, alphasort);

	if (n < 0) {
		warn("%s: %s", dir, strerror(errno));
		st->errors++;
		return;
	}
	for (int i = 0; i < n; i++) {
		char path[8192];
		struct stat sb;
		size_t len = strlen(ents[i]->d_name);

		if (ents[i]->d_name[0] == '.') {
			free(ents[i]);
			continue;
		}
		snprintf(path, sizeof path, "%s/%s", dir, ents[i]->d_name);
		free(ents[i]);
		if (lstat(path, &sb))
			continue;
		if (S_ISDIR(sb.st_mode) && depth < 32)
			add_dir(db, path, st, depth + 1);
		else if (S_ISREG(sb.st_mode) && len > 3 && !strcmp(path + strlen(path) - 3, ".h5"))
			add_one(db, path, st, true);
		else if (S_ISREG(sb.st_mode))
			st->skipped++;
	}
	free(ents);
}

static int sub_add(const char *dbpath, int argc, char **argv)
{
	struct add_stats st = { .quiet = false };
	struct cat_db *db;
	struct dl_err err = DL_ERR_INIT;
	int n = po_parse("catalog add", add_opts, argc, argv);

	st.quiet = cli.quiet;
	if (n < 1)
		usage_error("catalog", "add needs run files or directories");
	db = open_db(dbpath, CAT_CREATE);
	for (int i = 0; i < n; i++) {
		struct stat sb;

		if (stat(argv[i], &sb)) {
			warn("%s: %s", argv[i], strerror(errno));
			st.errors++;
		} else if (S_ISDIR(sb.st_mode)) {
			add_dir(db, argv[i], &st, 0);
		} else {
			add_one(db, argv[i], &st, false);
		}
	}
	if (cat_close(db, &err))
		die_err(&err);
	if (!cli.quiet)
		fprintf(stderr,
			"catalog: %d added, %d updated, %d moved, %d unchanged, %d duplicates, "
			"%d not indexed, %d .h5 files in directories not run files%s\n",
			st.n[CAT_ADDED], st.n[CAT_UPDATED], st.n[CAT_MOVED], st.n[CAT_UNCHANGED],
			st.n[CAT_DUPLICATE], st.errors, st.not_runs,
			st.skipped ? " (files not named *.h5 in directories skipped)" : "");
	if (st.n[CAT_ADDED] + st.n[CAT_UPDATED] + st.n[CAT_MOVED] + st.n[CAT_UNCHANGED] +
		    st.n[CAT_DUPLICATE] ==
	    0)
		die("no run file indexed");
	return st.errors ? EXIT_FAIL : EXIT_OK;
}

static int sub_list(const char *dbpath, int argc, char **argv)
{
	static const enum restab_format fmts[] = { RESTAB_MD, RESTAB_CSV, RESTAB_JSON };
	struct cat_filter f;
	struct dl_err err = DL_ERR_INIT;
	struct cat_db *db;
	int n;

	if (po_parse("catalog list", list_opts, argc, argv) != 0)
		usage_error("catalog", "list takes no arguments besides its options");
	f = (struct cat_filter){ cli.imu, cli.label, cli.test, cli.since };
	db = open_db(dbpath, CAT_READONLY);
	n = cattab_list(stdout, db, &f, fmts[cli.format], cli_command_line(), &err);
	cat_close(db, NULL);
	if (n < 0)
		die_err(&err);
	if (n == 0)
		warn("%s: no run matches", dbpath);
	return EXIT_OK;
}

static int sub_show(const char *dbpath, int argc, char **argv)
{
	struct dl_err err = DL_ERR_INIT;
	struct cat_db *db;
	int found;

	if (argc != 2)
		usage_error("catalog", "show needs one run file or SHA-256 prefix");
	db = open_db(dbpath, CAT_READONLY);
	found = cattab_show(stdout, db, argv[1], &err);
	cat_close(db, NULL);
	if (found < 0)
		die_err(&err);
	if (!found)
		die("%s: %s is not in the catalog", dbpath, argv[1]);
	return EXIT_OK;
}

static int sub_forget(const char *dbpath, int argc, char **argv)
{
	struct dl_err err = DL_ERR_INIT;
	struct cat_db *db;
	int n = po_parse("catalog forget", forget_opts, argc, argv), missing = 0;

	if (n < 1)
		usage_error("catalog", "forget needs run files, SHA-256 prefixes or task ids");
	db = open_db(dbpath, 0);
	for (int i = 0; i < n; i++) {
		int k = cli.results ? cat_forget_results(db, argv[i], &err)
				    : cat_forget_run(db, argv[i], &err);

		if (k < 0)
			die_err(&err);
		if (!k) {
			warn("%s: %s is not in the catalog", dbpath, argv[i]);
			missing++;
		} else if (cli.results) {
			printf("forgot %d results of %s\n", k, argv[i]);
		} else {
			printf("forgot %s\n", argv[i]);
		}
	}
	if (cat_close(db, &err))
		die_err(&err);
	return missing ? EXIT_FAIL : EXIT_OK;
}

int cmd_catalog(int argc, char **argv)
{
	static const char *const names[] = { "add", "list", "show", "forget" };
	const char *near;

	if (argc < 3)
		usage_error("catalog", "expected DB and a sub-command (add, list, show, forget)");
	if (!strcmp(argv[2], "add"))
		return sub_add(argv[1], argc - 2, argv + 2);
	if (!strcmp(argv[2], "list"))
		return sub_list(argv[1], argc - 2, argv + 2);
	if (!strcmp(argv[2], "show"))
		return sub_show(argv[1], argc - 2, argv + 2);
	if (!strcmp(argv[2], "forget"))
		return sub_forget(argv[1], argc - 2, argv + 2);
	near = po_closest(argv[2], names, 4);
	if (near)
		usage_error("catalog", "'%s' is not a catalog sub-command; did you mean '%s'?",
			    argv[2], near);
	usage_error("catalog", "'%s' is not a catalog sub-command (add, list, show, forget)",
		    argv[2]);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cli.h - what every `ditherlab CMD` implementation shares.
 *
 * Each subcommand lives in its own cli/cmd-<name>.c as
 *     int cmd_<name>(int argc, char **argv);
 * registered in the table in cli/ditherlab.c with its struct cmd_help.  A
 * command declares its options in one table (parseopt.h) that parses argv
 * and is its help, calls library code, prints, and returns the exit status:
 *     0 success, 1 bad input or runtime failure, 2 usage error.
 * Only code under cli/ prints to the user or exits.
 */
#ifndef DL_CLI_H
#define DL_CLI_H

#include <signal.h>
#include <stdbool.h>
#include <stdnoreturn.h>
#include "../common/dl.h"
#include "../common/outfile.h"

struct cmd_help; /* parseopt.h */

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

/* One entry of the dispatch table. */
struct cmd {
	const char *name;
	int (*fn)(int argc, char **argv);
	const char *summary;         /* one line for `ditherlab help` */
	const struct cmd_help *help; /* usage, options and examples, for --help */
};

/* Finds a command by name (for `help CMD`); NULL if there is none. */
const struct cmd *cli_find(const char *name);

/* "ditherlab: error: ..." on stderr, then exit(1).  For runtime failures
 * and bad input. */
noreturn void die(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Same for a struct dl_err returned by library code. */
noreturn void die_err(const struct dl_err *err);

/* "ditherlab: warning: ..." on stderr; the run goes on. */
void warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* "ditherlab CMD: error: ..." plus a pointer to --help, then exit(2). */
noreturn void usage_error(const char *cmd, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* True if argv holds -h or --help before any "--". */
bool cli_wants_help(int argc, char **argv);

/* The whole command line as given, for provenance records. */
const char *cli_command_line(void);

/*
 * Inputs and outputs, declared right after option parsing, before any
 * work (common/outfile.h does the checks).  cli_input: a file the command
 * reads (NULL: none), which no output may be.  cli_output: an output
 * (NULL: none) written as `how` (OF_FILE, OF_STREAM, OF_INPLACE); exits
 * with a one-line error if it exists without force, is an input, or
 * cannot be written that way.  Declare the inputs first.
 */
void cli_input(const char *path);
void cli_output(const char *path, bool force, unsigned how);

/* Warns about temporary files of unfinished writes beside `path`. */
void cli_warn_temps(const char *path);

/* The end of every command: stdout written out (else exit 1 with one line),
 * then every deferred output renamed into place.  Returns status. */
int cli_finish(int status);

/* SIGINT, SIGTERM and SIGHUP set *flag instead of killing the process, so
 * a long-running command (capture, monitor) ends at its next poll with
 * its files closed.  Cannot fail. */
void cli_catch_stop_signals(volatile sig_atomic_t *flag);

/*
 * The output group of an option table, the same in every command that
 * writes: -o/--output FILE (what it is: `what`), -f/--force, -q/--quiet.
 * (No command uses -f for anything else.)  Entries of parseopt.h.
 */
#define CLI_OUTPUT_OPTIONS(out, force, quiet, what) \
	PO_STRING_OPT('o', "output", out, "FILE", what), \
		PO_FLAG_OPT('f', "force", force, "overwrite existing outputs"), \
		PO_FLAG_OPT('q', "quiet", quiet, "no progress line, no summary")

/*
 * The gyro selector, one syntax for every command: gN, the N-th gyro
 * (1-based, in the order of the channel table, IMU file or input
 * columns), or `all` where `all_ok`.  Returns N - 1, or -1 for all; with
 * n_gyros >= 0 also checks that the gyro exists.  Anything else (a bare
 * number or a name, the old spellings) is a usage error naming the syntax.
 */
int cli_gyro(const char *cmd, const char *opt, const char *text, int n_gyros, bool all_ok);

/* Number parsing for options: the whole string must be a number.  On bad
 * text they call usage_error naming the option. */
double cli_double(const char *cmd, const char *opt, const char *text);
long long cli_int(const char *cmd, const char *opt, const char *text);

/* Splits "a:b:c" style option values in place.  Returns the number of
 * fields (at most max). */
int cli_split(char *text, char sep, char **fields, int max);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cli.c - the error, warning and option helpers every command uses.
 *
 * Messages follow git's rules: "ditherlab: error: <what failed>", lowercase,
 * no trailing period, the failing thing named first, one line.
 */
#include "cli.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <ctype.h>

static char command_line[8192];

void cli_set_command_line(int argc, char **argv);

void cli_set_command_line(int argc, char **argv)
{
	size_t used = 0;

	command_line[0] = '\0';
	for (int i = 0; i < argc && used + 4 < sizeof(command_line); i++) {
		int n = snprintf(command_line + used, sizeof(command_line) - used, "%s%s",
				 i ? " " : "", argv[i]);
		if (n < 0)
			break;
		used += (size_t)n;
	}
	if (used >= sizeof(command_line))
		command_line[sizeof(command_line) - 1] = '\0';
}

const char *cli_command_line(void)
{
	return command_line;
}

noreturn void die(const char *fmt, ...)
{
	va_list ap;

	fflush(stdout);
	fputs("ditherlab: error: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	exit(EXIT_FAIL);
}

noreturn void die_err(const struct dl_err *err)
{
	if (err->code == DL_EUSAGE)
		usage_error(NULL, "%s", err->msg);
	die("%s", err->msg[0] ? err->msg : dl_strerror(err->code));
}

void warn(const char *fmt, ...)
{
	va_list ap;

	fflush(stdout);
	fputs("ditherlab: warning: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
}

noreturn void usage_error(const char *cmd, const char *fmt, ...)
{
	va_list ap;

	fflush(stdout);
	fprintf(stderr, "ditherlab%s%s: error: ", cmd ? " " : "", cmd ? cmd : "");
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	fprintf(stderr, "see 'ditherlab help%s%s'\n", cmd ? " " : "", cmd ? cmd : "");
	exit(EXIT_USAGE);
}

bool cli_wants_help(int argc, char **argv)
{
	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "--"))
			break;
		if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help"))
			return true;
	}
	return false;
}

void cli_input(const char *path)
{
	outfile_add_input(path);
}

void cli_output(const char *path, bool force, unsigned how)
{
	struct dl_err err = DL_ERR_INIT;

	if (path && outfile_claim(path, force, how, &err))
		die_err(&err);
}

static void warn_temp(const char *tmp, long pid, bool running, void *ctx)
{
	warn("%s: temporary file of an unfinished write of %s: %s", tmp, (const char *)ctx,
	     running ? "its process is still running"
		     : "its process is gone (interrupted or killed); remove it");
	(void)pid;
}

void cli_warn_temps(const char *path)
{
	outfile_find_temps(path, warn_temp, (void *)path);
}

int cli_finish(int status)
{
	struct dl_err err = DL_ERR_INIT;
	int bad = fflush(stdout) != 0, e = errno;

	if (bad || ferror(stdout)) {
		fprintf(stderr, "ditherlab: error: standard output: write error%s%s\n",
			bad ? ": " : "", bad ? strerror(e) : "");
		return EXIT_FAIL; /* the exit cleanup removes deferred outputs */
	}
	if (status == EXIT_OK && outfile_commit_all(&err))
		die_err(&err);
	if (fclose(stdout) != 0) {
		fprintf(stderr, "ditherlab: error: standard output: write error: %s\n",
			strerror(errno));
		return EXIT_FAIL;
	}
	return status;
}

static volatile sig_atomic_t *stop_flag;

static void on_stop_signal(int sig)
{
	(void)sig;
	*stop_flag = 1;
}

void cli_catch_stop_signals(volatile sig_atomic_t *flag)
{
	struct sigaction sa = { .sa_handler = on_stop_signal };

	stop_flag = flag;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
}

double cli_double(const char *cmd, const char *opt, const char *text)
{
	char *end;
	double v;

	errno = 0;
	v = strtod(text, &end);
	if (end == text || *end || errno)
		usage_error(cmd, "%s: '%s' is not a number", opt, text);
	return v;
}

long long cli_int(const char *cmd, const char *opt, const char *text)
{
	char *end;
	long long v;

	errno = 0;
	v = strtoll(text, &end, 0);
	if (end == text || *end || errno)
		usage_error(cmd, "%s: '%s' is not an integer", opt, text);
	return v;
}

int cli_split(char *text, char sep, char **fields, int max)
{
	int n = 0;
	char *p = text;

	while (n < max) {
		char *q = strchr(p, sep);
		fields[n++] = p;
		if (!q)
			break;
		*q = '\0';
		p = q + 1;
	}
	return n;
}

int cli_gyro(const char *cmd, const char *opt, const char *text, int n_gyros, bool all_ok)
{
	char *end;
	long g;

	if (all_ok && !strcasecmp(text, "all"))
		return -1;
	errno = 0;
	g = (text[0] == 'g' || text[0] == 'G') && isdigit((unsigned char)text[1])
		  ? strtol(text + 1, &end, 10)
		  : -1;
	if (g < 1 || *end || errno)
		usage_error(
			cmd,
			"%s: '%s' is not a gyro: name it g1, g2, ... (the first, the second, ...)%s",
			opt, text, all_ok ? " or all" : "");
	if (n_gyros >= 0 && g > n_gyros)
		usage_error(cmd, "%s: no gyro '%s' (there are %d)", opt, text, n_gyros);
	return (int)g - 1;
}

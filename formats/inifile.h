/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * inifile.h - INI files through libinih, with line numbers.
 *
 * Every ditherlab configuration file (channel table, synth scenario, IMU
 * description) is INI.  libinih tokenizes; this wrapper adds what it lacks:
 * the line number of every key (so messages can say FILE:LINE for any
 * check, not only for a handler failure), reading a whole file with a size
 * limit, and a uniform "FILE:LINE: syntax error" message.  Also the value
 * parsers every config reader needs.
 */
#ifndef DL_INIFILE_H
#define DL_INIFILE_H

#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"

/* Called for each key, with its line and the line of its [section]
 * header (0 before any header); returns 0 to accept, or a DL_E* code
 * after filling err (use inifile_bad) to stop parsing. */
typedef int (*inifile_handler)(void *user, const char *section, const char *key, const char *value,
			       int line, int section_line);

/* Parses text; `name` is the file name for messages.  Returns 0 / on error
 * a DL_E* code with "NAME:LINE: ..." in err. */
int inifile_parse(const char *text, size_t len, const char *name, inifile_handler fn, void *user,
		  struct dl_err *err);

/* Reads a whole file (at most 64 MiB) into a NUL-terminated buffer to free
 * with free().  Returns 0 / on error DL_EIO or DL_EINVAL with detail. */
int inifile_slurp(const char *path, char **text, size_t *len, struct dl_err *err);

/* Fills err with "NAME:LINE: <message>" and returns DL_EINVAL. */
int inifile_bad(struct dl_err *err, const char *name, int line, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

/* Value parsers: the whole value (surrounding blanks allowed) must parse. */
bool inifile_double(const char *v, double *out); /* finite */
bool inifile_long(const char *v, long *out);
bool inifile_bool(const char *v, bool *out); /* true/false/yes/no/1/0 */
/* "a, b, c": up to max numbers; returns how many, or -1 on bad text. */
int inifile_doubles(const char *v, double *out, int max);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * json.h - the one JSON string writer every --format json output uses, so
 * escaping is done right (and the same) everywhere.
 */
#ifndef DL_JSON_H
#define DL_JSON_H

#include <stdio.h>

/* Writes s as a JSON string literal, quotes included: '"' and '\' are
 * escaped, control characters written as \u00XX.  Cannot fail (errors
 * show in ferror(f)). */
void dl_json_string(FILE *f, const char *s);

#endif

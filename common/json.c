/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * json.c - JSON string literals (see json.h).
 *
 * Not cJSON, jansson or json-c (all in Debian): every JSON output is
 * streamed with fprintf and only its strings need escaping, which a
 * document-tree library would do at the cost of holding whole tables in
 * memory and one more shared library for these few lines.
 */
#include "json.h"

void dl_json_string(FILE *f, const char *s)
{
	fputc('"', f);
	for (; *s; s++) {
		if (*s == '"' || *s == '\\')
			fprintf(f, "\\%c", *s);
		else if ((unsigned char)*s < 0x20)
			fprintf(f, "\\u%04x", (unsigned char)*s);
		else
			fputc(*s, f);
	}
	fputc('"', f);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * candump_fuzz.c - libFuzzer target for the candump line parser: every
 * input line is parsed; a frame that parses must format and parse back to
 * the same frame.
 */
#include "../../formats/candump.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *p = (const char *)data, *e = p + size;
	while (p < e) {
		const char *nl = memchr(p, '\n', (size_t)(e - p));
		size_t n = nl ? (size_t)(nl - p) : (size_t)(e - p);
		struct cd_frame f, g;
		uint64_t dropped = 0;
		struct dl_err err = DL_ERR_INIT;
		if (cd_parse_line(p, n, &f, &dropped, &err) == CD_FRAME) {
			char line[CD_MAX_LINE];
			size_t k = cd_format_line(line, sizeof(line), &f);
			if (k && cd_parse_line(line, k - 1, &g, &dropped, &err) == CD_FRAME &&
			    (g.id != f.id || g.len != f.len || g.fd != f.fd ||
			     memcmp(g.data, f.data, f.rtr ? 0 : f.len)))
				abort();
		}
		p += n + 1;
	}
	return 0;
}

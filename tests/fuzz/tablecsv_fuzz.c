/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tablecsv_fuzz.c - libFuzzer target for the reader of ditherlab's CSV
 * tables (tcsv_parse in formats/tablecsv.c), which the campaign tables
 * read back from its tasks' outputs: any bytes give tables whose every
 * row has its header's cells, or a refusal naming the line.
 */
#include "../../formats/tablecsv.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const char *const cols[] = { "point", "axis", NULL };
	struct tcsv t;
	struct dl_err err = DL_ERR_INIT;
	int idx[2];

	if (tcsv_parse(&t, (const char *)data, size, "fuzz.csv", &err) == 0) {
		size_t n = 0;

		for (int i = 0; i < t.ntab; i++)
			for (size_t r = 0; r < t.tab[i].nrow; r++)
				for (int c = 0; c < t.tab[i].ncol; c++)
					n += strlen(tcsv_cell(&t.tab[i], r, c));
		if (n == (size_t)-1)
			abort();
		tcsv_find(&t, cols, idx);
	}
	tcsv_release(&t);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * chantab_fuzz.c - libFuzzer target for the channel-table reader
 * (cht_parse on the input bytes).
 */
#include "../../formats/chantab.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct chantab *t = calloc(1, sizeof(*t));
	struct dl_err err = DL_ERR_INIT;
	(void)cht_parse(t, (const char *)data, size, "fuzz.channels", &err);
	cht_release(t);
	free(t);
	return 0;
}

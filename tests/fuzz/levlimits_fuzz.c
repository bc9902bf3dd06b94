/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * levlimits_fuzz.c - libFuzzer target for the level-limits table reader
 * (lim_parse on the input bytes, against a small channel table).
 */
#include "fuzzutil.h"
#include "../../formats/levlimits.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	double limit[CHT_MAX_CHANNELS];
	struct dl_err err = DL_ERR_INIT;

	(void)lim_parse((const char *)data, size, "fuzz.limits", fuzz_table(), limit, &err);
	return 0;
}

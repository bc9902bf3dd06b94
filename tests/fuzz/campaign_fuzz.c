/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * campaign_fuzz.c - libFuzzer target for the campaign file reader
 * (camp_parse in formats/campaign.c, formats/campaign.md): any bytes are
 * refused with a FILE:LINE message or give a campaign whose every string
 * is terminated and whose counts stay within their arrays.
 */
#include "../../formats/campaign.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct campaign *c = malloc(sizeof *c);
	struct dl_err err = DL_ERR_INIT;

	if (camp_parse(c, (const char *)data, size, "fuzz.ini", "/tmp", &err) == 0) {
		size_t n = strlen(c->catalog) + strlen(c->output);

		for (int k = 0; k < CAMP_NKINDS; k++)
			for (int i = 0; i < c->an[k].nopts; i++)
				n += strlen(c->an[k].opt[i].key) + strlen(c->an[k].opt[i].value);
		for (int i = 0; i < c->npairs; i++)
			n += strlen(c->pairs[i].before) + strlen(c->pairs[i].after);
		if (n == (size_t)-1)
			abort();
	} else if (!strstr(err.msg, "fuzz.ini")) {
		abort(); /* every refusal names the file */
	}
	camp_release(c);
	free(c);
	return 0;
}

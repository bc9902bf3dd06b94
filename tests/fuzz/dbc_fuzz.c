/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dbc_fuzz.c - libFuzzer target for the DBC reader: parse the input; if
 * it is a valid DBC, get and set every signal of every message on a
 * pattern payload (the layouts the reader accepted must stay in bounds).
 */
#include "../../formats/dbc.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct dl_err err = DL_ERR_INIT;
	struct dbc *db = dbc_parse((const char *)data, size, "fuzz.dbc", &err);
	if (!db)
		return 0;
	for (int i = 0; i < dbc_n_messages(db); i++) {
		const struct dbc_message *m = dbc_message(db, i);
		uint8_t *buf = malloc(m->size ? (size_t)m->size : 1);
		memset(buf, 0xA5, (size_t)m->size);
		for (int k = 0; k < m->n_signals; k++) {
			const struct dbc_signal *s = &m->sig[k];
			uint64_t raw = dbc_get_raw(s, buf);
			(void)dbc_raw_to_phys(s, raw);
			(void)dbc_signal_present(m, s, buf);
			(void)dbc_value_text(s, dbc_raw_to_int(s, raw));
			dbc_set_raw(s, buf, ~raw);
			if (dbc_get_raw(s, buf) !=
			    (~raw &
			     (s->length == 64 ? UINT64_MAX : (UINT64_C(1) << s->length) - 1)))
				abort();
		}
		(void)dbc_attr(db, "VFrameFormat", DBC_OBJ_MSG, m, NULL);
		(void)dbc_find_message(db, m->id, m->extended);
		free(buf);
	}
	dbc_destroy(db);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dbctext.c - a DBC file and a candump log through it, as text
 * (report/dbctext.h).
 */
#include "dbctext.h"
#include "../formats/candump.h"

/* One line per message and signal, stable, for people and for the
 * canmatrix cross-check (tests/acquire/t020-dbc-canmatrix.sh). */
int dbctext_dump(FILE *out, const struct dbc *db)
{
	for (int i = 0; i < dbc_n_messages(db); i++) {
		const struct dbc_message *m = dbc_message(db, i);
		fprintf(out, "message %s id=0x%X extended=%d fd=%d size=%d\n", m->name, m->id,
			m->extended, m->fd, m->size);
		for (int k = 0; k < m->n_signals; k++) {
			const struct dbc_signal *s = &m->sig[k];
			fprintf(out,
				"  signal %s start=%d length=%d order=%s signed=%d float=%d factor=%.17g offset=%.17g min=%.17g max=%.17g unit=\"%s\" mux=%s%lld\n",
				s->name, s->start, s->length, s->big_endian ? "motorola" : "intel",
				s->is_signed, (int)s->valtype, s->factor, s->offset, s->min, s->max,
				s->unit, s->mux_switch ? "M" : "", (long long)s->mux_value);
		}
	}
	return ferror(out) ? DL_EIO : 0;
}

int dbctext_decode_log(FILE *out, const struct dbc *db, const char *path,
		       void (*warn)(void *user, const char *msg), void *user, struct dl_err *err)
{
	struct cd_reader *r = cd_open(path, err);
	struct cd_frame f;
	uint64_t dropped;
	int rc;
	if (!r)
		return err->code ? err->code : DL_EIO;
	while ((rc = cd_next(r, &f, &dropped, err)) != 0) {
		if (rc < 0) {
			warn(user, err->msg);
			continue;
		}
		if (rc != CD_FRAME)
			continue;
		const struct dbc_message *m = dbc_find_message(db, f.id, f.extended);
		if (!m || f.error) {
			fprintf(out, "%lld unknown\n", (long long)cd_line(r));
			continue;
		}
		if (f.len < m->size) {
			fprintf(out, "%lld %s short\n", (long long)cd_line(r), m->name);
			continue;
		}
		fprintf(out, "%lld %s", (long long)cd_line(r), m->name);
		for (int k = 0; k < m->n_signals; k++)
			if (dbc_signal_present(m, &m->sig[k], f.data))
				fprintf(out, " %s=%.17g", m->sig[k].name,
					dbc_raw_to_phys(&m->sig[k],
							dbc_get_raw(&m->sig[k], f.data)));
		fputc('\n', out);
	}
	cd_close(r);
	err->msg[0] = 0;
	return ferror(out) ? DL_EIO : 0;
}

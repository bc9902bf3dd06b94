/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * specfile-uff.c - a spectrum file's channels as UFF dataset 58 functions
 * (see spf_write_uff in specfile.h; the writer is formats/uff.h).
 */
#include "specfile.h"
#include "uff.h"

#include <stdio.h>
#include <string.h>

static void set_axes(struct uff58 *r, const char *quantity, const char *unit)
{
	bool psd = !strcmp(quantity, "psd");

	r->abscissa = (struct uff58_axis){ UFF_SDT_FREQUENCY, 0, 0, 0, "Frequency", "Hz" };
	r->ordinate = (struct uff58_axis){ UFF_SDT_ACCELERATION, psd ? 2 : 1, 0, 0,
					   "Acceleration",       unit };
	if (psd)
		r->denominator =
			(struct uff58_axis){ UFF_SDT_FREQUENCY, 0, 0, 0, "Frequency", "Hz" };
	r->func_type = psd ? UFF_FT_PSD : UFF_FT_SPECTRUM;
}

int spf_write_uff(const char *path, const struct specfile *s, const char *quantity, bool binary,
		  bool force, struct dl_err *err)
{
	char app[64], id1[256], id2[256], id4[1100], id5[256];
	struct uff_header h = { "ditherlab spectrum", s->source_file, app };
	const char *unit;
	const double *v = spf_quantity(s, quantity, &unit);
	struct uff_writer *w;
	struct uff58 r;
	int rc = 0;

	if (!v || !strcmp(quantity, "asd"))
		return dl_fail(err, DL_EINVAL,
			       "UFF export of '%s' is not supported (use peak, rms or psd)",
			       quantity);
	snprintf(app, sizeof(app), "ditherlab %s", DITHERLAB_VERSION);
	if (!(w = uff_create(path, binary ? UFF_BINARY : UFF_ASCII, &h, force, err)))
		return err->code;
	for (int c = 0; c < s->n_channels && !rc; c++) {
		const struct spf_channel *ch = &s->ch[c];
		uff58_init(&r);
		snprintf(id1, sizeof(id1), "ditherlab spectrum %s %s amplitude %s", ch->name,
			 quantity, unit);
		snprintf(id2, sizeof(id2), "window %s ENBW %.4g Hz overlap %.0f%% %s averages %lld",
			 s->window, s->enbw_Hz, 100 * s->overlap, s->averaging,
			 (long long)ch->n_averages);
		snprintf(id4, sizeof(id4), "source %s", s->source_file);
		snprintf(id5, sizeof(id5), "span %.3f-%.3f s, %lld segments skipped (gaps)",
			 s->time_from_s, s->time_to_s, (long long)ch->n_skipped);
		r.id[0] = id1;
		r.id[1] = id2;
		r.id[2] = s->created_utc;
		r.id[3] = id4;
		r.id[4] = id5;
		r.rsp_entity = "IMU";
		r.rsp_node = ch->point;
		r.rsp_dir = ch->axis == 'x' ? 1 : ch->axis == 'y' ? 2 : ch->axis == 'z' ? 3 : 0;
		r.func_id = c + 1;
		r.n = s->n_lines;
		r.x_min = s->freq_Hz[0];
		r.dx = s->resolution_Hz;
		r.re = v + (size_t)c * s->n_lines;
		set_axes(&r, quantity, unit);
		rc = uff58_write(w, &r, err);
	}
	if (rc) {
		uff_abort(w);
		return rc;
	}
	return uff_close(w, err);
}

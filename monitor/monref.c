/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monref.c - the reference levels the monitor shows beside the live ones
 * (--reference): the coupled dither level of every channel in a
 * before-build run, so the technician sees at once whether the IMU now
 * couples more or less than it did.
 *
 * The reference is a run file (its whole length through the same Welch
 * settings as the live spectra) or a spectrum file that `ditherlab
 * spectrum` wrote; either way the level is the same amplitude-exact peak
 * estimate /api/levels gives (analyze/peaks.h), at the dither frequency
 * of the gyro coupled to the channel's axis in the live run's table.  Or
 * it is a level-limits table (formats/level-limits.md): the most each
 * axis may show, flagged when the live level exceeds it.
 */
#include "monpriv.h"
#include "../analyze/peaks.h"
#include "../analyze/specrun.h"
#include "../formats/levlimits.h"

#include <math.h>
#include <string.h>

static int load_spectra(struct mon *m, const char *path, struct specfile *s, struct dl_err *err)
{
	struct specrun_opts o;
	struct rf_reader *r;
	int rc;

	if (spf_probe(path))
		return spf_read(path, s, err);
	if (!(r = rf_open(path, RF_OPEN_SWMR, err)))
		return err->code;
	specrun_opts_defaults(&o);
	o.cfg.resolution_Hz = m->opts.resolution_Hz;
	o.cfg.window = m->opts.window;
	o.cfg.overlap = m->opts.overlap;
	o.cfg.fmax_Hz = 0; /* up to Nyquist */
	o.n_threads = 1;   /* beside a capture: one core at most */
	rc = specrun_compute(r, path, &o, s, NULL, err);
	rf_close_reader(r);
	return rc;
}

int mon_reference_load(struct mon *m, const char *path, struct dl_err *err)
{
	struct specfile s;
	enum win_type w;
	int rc, found = 0;

	memset(&s, 0, sizeof(s));
	for (int c = 0; c < CHT_MAX_CHANNELS; c++)
		m->ref_level[c] = m->limit[c] = NAN;
	dl_strlcpy(m->reference, path, sizeof(m->reference));
	if (lim_probe(path)) {
		if ((rc = lim_load(path, m->tab, m->limit, err)) < 0)
			return rc;
		m->have_reference = true;
		m->reference_kind = "limits";
		return 0;
	}
	m->reference_kind = spf_probe(path) ? "spectrum" : "run";
	if ((rc = load_spectra(m, path, &s, err)) || (rc = win_parse(s.window, &w, err)))
		goto out;
	for (int c = 0; c < m->tab->n_channels; c++) {
		const struct cht_channel *ch = &m->tab->ch[c];
		int g = cht_gyro_on_axis(m->tab, ch->axis), k;
		struct pk_estimate e;
		struct dl_err perr = DL_ERR_INIT;
		for (k = 0; k < s.n_channels; k++)
			if (!strcmp(s.ch[k].name, ch->name))
				break;
		if (g < 0 || k == s.n_channels || s.ch[k].n_averages < 1)
			continue;
		double f0 = m->tab->gyro[g].dither_Hz;
		if (!pk_estimate(s.peak + (size_t)k * s.n_lines, s.n_lines, s.resolution_Hz, w,
				 (size_t)s.segment_length, f0 - MON_SEARCH_HZ, f0 + MON_SEARCH_HZ,
				 &e, &perr)) {
			m->ref_level[c] = e.amplitude;
			found++;
		}
	}
	if (!found)
		rc = dl_fail(
			err, DL_EINVAL,
			"%s: no channel of the monitored run has a coupled level there (no channel of the same name with a complete segment and a peak at its dither frequency)",
			path);
	else
		m->have_reference = true;
out:
	spf_release(&s);
	return rc;
}

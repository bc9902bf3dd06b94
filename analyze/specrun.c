/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * specrun.c - copying Welch results into a spectrum-file structure (the
 * part of specrun.h that needs no run file).
 */
#include "specrun.h"

#include <string.h>

void specrun_collect(struct specfile *s, const struct spec_plan *p, struct spec_acc *const *acc,
		     int n)
{
	const struct spec_config *c = spec_plan_config(p);
	const struct win_metrics *wm = spec_plan_window(p);
	size_t lines = spec_plan_lines(p);

	s->sample_rate_Hz = c->sample_rate_Hz;
	s->resolution_Hz = c->resolution_Hz;
	s->fmax_Hz = (double)(lines - 1) * c->resolution_Hz;
	s->overlap = 1.0 - (double)spec_plan_hop(p) / (double)spec_plan_segment_length(p);
	dl_strlcpy(s->window, win_name(c->window), sizeof(s->window));
	dl_strlcpy(s->averaging, spec_average_name(c->average), sizeof(s->averaging));
	dl_strlcpy(s->detrend, spec_detrend_name(c->detrend), sizeof(s->detrend));
	s->exp_averages = c->exp_averages;
	s->segment_length = (int64_t)spec_plan_segment_length(p);
	s->hop = (int64_t)spec_plan_hop(p);
	s->enbw_Hz = spec_plan_enbw_Hz(p);
	s->nenbw_bins = wm->nenbw_bins;
	s->coherent_gain = wm->coherent_gain;
	s->window_sum = wm->sum;
	s->window_sum_sq = wm->sum_sq;
	for (size_t k = 0; k < lines; k++)
		s->freq_Hz[k] = (double)k * c->resolution_Hz;
	for (int i = 0; i < n; i++) {
		size_t off = (size_t)i * lines;
		spec_acc_result(acc[i], SPEC_Q_PEAK, s->peak + off);
		spec_acc_result(acc[i], SPEC_Q_RMS, s->rms + off);
		spec_acc_result(acc[i], SPEC_Q_PSD, s->psd + off);
		if (s->asd)
			spec_acc_result(acc[i], SPEC_Q_ASD, s->asd + off);
		s->ch[i].n_averages = spec_acc_averages(acc[i]);
		s->ch[i].n_skipped = spec_acc_skipped(acc[i]);
	}
}

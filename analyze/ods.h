/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * ods.h - operating deflection shapes of a run: for each gyro of the
 * run's channel table, the complex response of every accelerometer
 * channel at the frequency that gyro actually dithers at.
 *
 * Two passes over the run:
 *  1. the Welch autospectra of `spectrum` (specrun_compute, same options);
 *     per gyro the channel with the largest tone within search_Hz of the
 *     nominal frequency gives the frequency found and its line k; every
 *     channel's amplitude is the `peaks` estimator (pk_estimate, window
 *     kernel inversion, exact for a lone sinusoid) on the lines next to
 *     the frequency found, so a weak channel is measured at the gyro's
 *     frequency and not at whatever is largest near it;
 *  2. the cross-spectrum of every channel with the gyro's reference at
 *     line k, G_cr = <X_c conj(X_r)>, and the autospectra there, averaged
 *     over the segments (same length, hop, window and detrend as pass 1)
 *     free of gaps in every channel: phase = arg G_cr (the window's
 *     phase at an off-bin tone is the same for both channels and cancels),
 *     coherence = |G_cr|^2 / (G_cc G_rr).
 * The reference is --reference when given, else per gyro the channel with
 * the largest response.  The set holds the gyros asked for (o->gyros), in
 * that order, or all of the run's.
 *
 * Refused, each with one line saying why: a run whose table has no gyros,
 * a gyro whose frequency is not found (no line within search_Hz standing
 * ODS_MIN_PROMINENCE_DB above the level around it), a reference that is
 * not in the run or has no response (dead, all zero, every segment in a
 * gap), averaging other than rms (cross-spectra are linear averages).
 */
#ifndef DL_ODS_H
#define DL_ODS_H

#include "../common/progress.h"
#include "../formats/odsfile.h"
#include "specrun.h"

#define ODS_MIN_PROMINENCE_DB 20.0 /* tone over the median level of its band */

struct ods_options {
	struct specrun_opts run;  /* window, resolution, span, channels, threads: as `spectrum` */
	double search_Hz;         /* half width of the band searched around each nominal (5) */
	char reference[16];       /* phase reference channel ("3x"); "" = largest per gyro */
	int n_gyros;              /* gyros to take shapes at, 0: every gyro of the run */
	int gyros[ODS_MAX_GYROS]; /* their 0-based indices in the channel table */
};

void ods_options_defaults(struct ods_options *o);

/*
 * Computes the ODS of the run at run_path into *out (released with
 * ods_set_release in every case), hashing the run for provenance.  Reports
 * the passes through progress (NULL: none).  Returns 0 / on error a DL_E*
 * code with a one-line detail naming the run in err.
 */
int ods_compute(const char *run_path, const struct ods_options *o, struct ods_set *out,
		const struct dl_progress *progress, struct dl_err *err);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * accuracy.h - the gyro accuracy figure of the paper (Table 6, Table 10):
 * the standard deviation (N-1) of the non-overlapping window means
 * (100 s by default) over a run, with its chi-square confidence interval,
 * and the bias (mean rate); and the before/after trend of Table 10.
 *
 * Windows are laid on the time grid from the start of the analysed span.
 * A window that contains a missing sample is not used (its mean would be
 * of a different length of data) and is counted; the samples after the
 * last whole window are counted too.
 */
#ifndef DL_ACCURACY_H
#define DL_ACCURACY_H

#include <stddef.h>
#include "../common/dl.h"

struct accuracy_opts {
	double window_s;   /* window length, s (0: 100) */
	double t_start_s;  /* analysed span from the first sample, s */
	double t_end_s;    /* end of the span (0 or INFINITY: to the end) */
	double confidence; /* two-sided (0: 1 sigma, 0.6827) */
};

struct accuracy_result {
	double window_s;
	double t_start_s, t_end_s; /* span actually analysed */
	size_t n_windows;          /* complete windows used */
	size_t n_gapped;           /* windows skipped for missing samples */
	size_t tail_samples;       /* samples after the last whole window */
	size_t n_valid;            /* valid samples in the span */
	double accuracy;           /* std (N-1) of the window means; NAN if < 2 */
	double lo, hi;             /* its confidence interval (dof n_windows - 1) */
	double bias;               /* mean of the valid samples in the span */
};

/*
 * Accuracy of rate[0..n) (deg/h, NAN = missing) sampled every tau0 s.
 * The window must be a whole number of samples.  Returns 0 / on error a
 * DL_E* code (bad window or span, no valid data).
 */
int accuracy_compute(const double *rate, size_t n, double tau0, const struct accuracy_opts *opts,
		     struct accuracy_result *res, struct dl_err *err);

/* The longest window (a whole number of samples tau0) that fits twice in
 * r's span, the advice when a run gave fewer than two windows; 0 when
 * that window would hold fewer than two samples. */
double accuracy_two_windows(const struct accuracy_result *r, double tau0);

enum accuracy_trend { TREND_IMPROVEMENT, TREND_SMALL, TREND_DEGRADATION };

/* Table 10's trend: improvement if before - after >= threshold,
 * degradation if after - before > threshold, else small perturbation.
 * Differences within 1e-9 relative of the threshold count as equal to it
 * (the paper's figures are decimal: 2.11e-3 -> 2.01e-3 is exactly 1e-4). */
enum accuracy_trend accuracy_trend(double before, double after, double threshold);
const char *accuracy_trend_name(enum accuracy_trend t);

#endif

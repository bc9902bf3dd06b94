/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * window.h - spectral windows for Welch spectra and amplitude-accurate
 * peak estimates.
 *
 * All windows are periodic ("DFT-even", as scipy.signal.get_window and
 * MATLAB's 'periodic' option make them), because a Welch segment is one
 * period of a DFT.  Each is a cosine sum
 *     w[n] = sum_m (-1)^m a_m cos(2 pi m n / N),   n = 0..N-1
 * so its spectral kernel (the response of a DFT bin to a unit sinusoid nu
 * bins away) has a closed form; win_kernel() evaluates it, and the peak
 * estimators of peaks.h invert it to get exact amplitude and frequency of
 * an off-bin sinusoid.
 *
 * Coefficients (scipy.signal.windows names in brackets):
 *   rect              1                                          [boxcar]
 *   hann              0.5, 0.5                                   [hann]
 *   hamming           0.54, 0.46                                 [hamming]
 *   blackman-harris   0.35875, 0.48829, 0.14128, 0.01168         [blackmanharris]
 *   flattop           0.21557895, 0.41663158, 0.277263158,
 *                     0.083578947, 0.006947368                   [flattop]
 */
#ifndef DL_WINDOW_H
#define DL_WINDOW_H

#include <stddef.h>
#include "../common/dl.h"

enum win_type { WIN_RECT = 0, WIN_HANN, WIN_HAMMING, WIN_BLACKMAN_HARRIS, WIN_FLATTOP, WIN_NTYPES };

#define WIN_MAX_TERMS 5

/* Name as used on the command line and in result files ("hann"). */
const char *win_name(enum win_type t);

/* Parses a window name in any case (also "rectangular", "boxcar",
 * "flat-top", "blackmanharris").  Returns 0 and sets
 * *t, or DL_EINVAL (detail in err) for an unknown name. */
int win_parse(const char *name, enum win_type *t, struct dl_err *err);

/* The cosine-sum coefficients a_0..a_{n-1}; returns n.  Cannot fail. */
int win_coefficients(enum win_type t, double a[WIN_MAX_TERMS]);

/* Fills w[0..n-1] with the periodic window.  Cannot fail. */
void win_fill(enum win_type t, double *w, size_t n);

/* Sums that fix the scaling of a windowed DFT of length n. */
struct win_metrics {
	double sum;           /* S1 = sum w[n]                          */
	double sum_sq;        /* S2 = sum w[n]^2                        */
	double coherent_gain; /* S1 / N                                 */
	double nenbw_bins;    /* N S2 / S1^2: noise bandwidth in bins   */
};

/* Metrics of the n-point window w (as filled by win_fill).  Cannot fail. */
void win_metrics(const double *w, size_t n, struct win_metrics *m);

/*
 * |W(nu)|: magnitude of the n-point DFT, at a bin nu bins away from a unit
 * complex exponential, of that exponential times the window (nu real; the
 * value at nu = 0 is S1).  Exact (sum of Dirichlet kernels), no
 * large-n approximation.  Cannot fail.
 */
double win_kernel(enum win_type t, size_t n, double nu);

#endif

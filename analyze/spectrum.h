/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * spectrum.h - Welch-averaged autospectra with exact line spacing.
 *
 * Plan, then execute (FFTW style): a spec_plan holds what is costly to set
 * up and the same for every channel - the FFTW r2c plan for segments of
 * N = fs / resolution samples (any N, not only powers of two), the window
 * and its scaling sums.  A spec_acc is one channel's running average: it is
 * fed samples in order, in chunks of any size, and keeps only one segment
 * of history, so memory does not grow with the length of the run.  NAN
 * marks a missing sample; a segment that contains one is skipped and
 * counted.  Several accumulators may be fed from different threads at once
 * with the same plan (FFTW's new-array execute is thread-safe); creating
 * and destroying plans must happen on one thread at a time (serialised
 * here with a mutex).
 *
 * Segments start at multiples of the hop H = round(N (1 - overlap)) from
 * the first sample fed, exactly as scipy.signal.welch places them.  Each
 * segment is detrended (mean or least-squares line removed), windowed and
 * transformed; |X[k]|^2 is averaged over segments (rms: linear mean of
 * power; peak-hold: maximum; exponential: running mean with time constant
 * `exp_averages` segments, linear until that many).  One-sided scaling
 * (factor 2 on every line but DC and Nyquist):
 *     power  P[k]   = 2 |X[k]|^2 / S1^2        ((unit)^2, RMS^2 of a line)
 *     rms    A_rms  = sqrt(P[k])               (RMS amplitude of a sinusoid on the line)
 *     peak   A_pk   = sqrt(2) A_rms            (peak amplitude; at DC = A_rms)
 *     psd    G[k]   = 2 |X[k]|^2 / (fs S2)     ((unit)^2/Hz, = scipy 'density')
 *     asd    sqrt(G[k])
 * with S1 = sum w, S2 = sum w^2; ENBW = fs S2 / (N S1^2) ... in Hz
 * = nenbw_bins * resolution.
 *
 * The run-file driver specrun_compute() (specrun.h) streams a run file in
 * row blocks and works on channels in parallel.
 */
#ifndef DL_SPECTRUM_H
#define DL_SPECTRUM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "../common/dl.h"
#include "../common/progress.h"
#include "window.h"

enum spec_average {
	SPEC_AVG_RMS = 0,
	SPEC_AVG_PEAK_HOLD,
	SPEC_AVG_EXPONENTIAL,
};

enum spec_detrend {
	SPEC_DETREND_NONE = 0,
	SPEC_DETREND_MEAN,
	SPEC_DETREND_LINEAR,
};

enum spec_quantity {
	SPEC_Q_PEAK = 0, /* peak amplitude, unit */
	SPEC_Q_RMS,      /* RMS amplitude, unit */
	SPEC_Q_POWER,    /* RMS^2 per line, unit^2 */
	SPEC_Q_PSD,      /* unit^2/Hz */
	SPEC_Q_ASD,      /* unit/sqrt(Hz) */
};

struct spec_config {
	double sample_rate_Hz;
	double resolution_Hz; /* line spacing; fs/resolution must be whole */
	double fmax_Hz;       /* highest line kept; 0 or > Nyquist: Nyquist */
	enum win_type window;
	double overlap; /* fraction of a segment, 0 <= overlap < 1 */
	enum spec_average average;
	int exp_averages; /* time constant of exponential averaging */
	enum spec_detrend detrend;
	const char *wisdom_path; /* FFTW wisdom file to load/update, or NULL */
	bool measure;            /* FFTW_MEASURE (with wisdom) instead of ESTIMATE */
};

/* Defaults: 0.5 Hz, 800 Hz, Hann, 50 % overlap, rms, mean detrend,
 * exp_averages 8, no wisdom, FFTW_ESTIMATE.  sample_rate_Hz is 0 and must
 * be set.  Cannot fail. */
void spec_config_defaults(struct spec_config *c);

const char *spec_average_name(enum spec_average a);
const char *spec_detrend_name(enum spec_detrend d);
/* Parse "rms" / "peak-hold" / "exponential", "none" / "mean" / "linear".
 * Return 0 / DL_EINVAL. */
int spec_average_parse(const char *s, enum spec_average *a, struct dl_err *err);
int spec_detrend_parse(const char *s, enum spec_detrend *d, struct dl_err *err);

/* The default wisdom file: $DITHERLAB_FFTW_WISDOM, else
 * $XDG_CACHE_HOME/ditherlab/fftw-wisdom, else ~/.cache/ditherlab/fftw-wisdom
 * ("" when none of those is set).  Cannot fail. */
const char *spec_default_wisdom_path(void);

struct spec_plan;

/* A resolution within this relative distance of sample rate / N (N
 * whole) is taken as exactly fs / N, which spec_plan_config() reports. */
#define SPEC_RESOLUTION_TOL 1e-6

/*
 * Checks the configuration (fs/resolution a whole number >= 8, overlap,
 * fmax) and plans the FFT (loading wisdom first and saving it after when
 * planning learned something; an unwritable wisdom file is not an error).
 * Returns the plan, or NULL with DL_EINVAL detail in err.
 */
struct spec_plan *spec_plan_create(const struct spec_config *c, struct dl_err *err);
void spec_plan_destroy(struct spec_plan *p); /* accepts NULL */

const struct spec_config *spec_plan_config(const struct spec_plan *p);
size_t spec_plan_segment_length(const struct spec_plan *p);
size_t spec_plan_hop(const struct spec_plan *p);
size_t spec_plan_lines(const struct spec_plan *p); /* lines 0..fmax */
const struct win_metrics *spec_plan_window(const struct spec_plan *p);
double spec_plan_enbw_Hz(const struct spec_plan *p);

/* One channel's running average. */
struct spec_acc;

struct spec_acc *spec_acc_create(const struct spec_plan *p);
void spec_acc_destroy(struct spec_acc *a); /* accepts NULL */
/* Forget everything fed so far (the next sample starts a segment). */
void spec_acc_reset(struct spec_acc *a);

/* Feeds n samples x[0], x[stride], ... (NAN = missing).  Cannot fail. */
void spec_acc_feed(struct spec_acc *a, const double *x, size_t n, size_t stride);

/* Feeds n raw counts rows[0], rows[stride], ... converted as
 * count * conversion + offset; `missing` counts are missing samples.
 * Cannot fail. */
void spec_acc_feed_counts(struct spec_acc *a, const int32_t *rows, size_t n, size_t stride,
			  double conversion, double offset, int32_t missing);

int64_t spec_acc_averages(const struct spec_acc *a); /* segments used */
int64_t spec_acc_skipped(const struct spec_acc *a);  /* segments with gaps */

/* Writes spec_plan_lines() values of quantity q into out (zeros when no
 * segment was averaged).  Cannot fail. */
void spec_acc_result(const struct spec_acc *a, enum spec_quantity q, double *out);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * allan.h - Allan-family stability statistics of a gyro rate series
 * (NIST SP 1065): ADEV, OADEV, MDEV, TDEV, HDEV, OHDEV, TOTDEV, with
 * equivalent degrees of freedom (Greenhall-Riley), chi-square confidence
 * intervals and the power-law noise type identified per tau.
 *
 * Input is a rate ("frequency") series: gyro rate in deg/h, one value per
 * tau0 seconds, NAN where a sample is missing.  allan_create() splits it
 * into gap-free segments and integrates each into a phase (angle) series
 * after removing the overall mean (so an Earth-rate offset of 10 deg/h
 * costs no digits).  Every statistic is then O(N) per tau, summed over
 * segments: a term that would straddle a gap is never formed, so gaps are
 * exact gaps, not zeros and not interpolated.  Deviations come out in the
 * unit of the input rate.
 *
 *     a = allan_create(rate, n, tau0, &err);
 *     nm = allan_taus(ALLAN_TAUS_OCTAVE, a, m, cap);
 *     allan_compute(a, ALLAN_OADEV, m, nm, &opts, points, &np, &err);
 *     allan_destroy(a);
 */
#ifndef DL_ALLAN_H
#define DL_ALLAN_H

#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"

enum allan_dev {
	ALLAN_ADEV,
	ALLAN_OADEV,
	ALLAN_MDEV,
	ALLAN_TDEV,
	ALLAN_HDEV,
	ALLAN_OHDEV,
	ALLAN_TOTDEV,
	ALLAN_NDEV
};

/* "adev", "oadev", ... ; allan_dev_parse returns -1 for an unknown name. */
const char *allan_dev_name(enum allan_dev dev);
int allan_dev_parse(const char *name);

struct allan;

/*
 * Prepares rate[0..n) sampled every tau0 s (NAN = missing).  Fails with
 * DL_EINVAL if tau0 is not positive or fewer than 2 samples are valid.
 * The caller's array is not kept.  Returns the object / NULL on error.
 */
struct allan *allan_create(const double *rate, size_t n, double tau0, struct dl_err *err);
/* The same, integrating the phase on `threads` threads (<= 1: serial); the
 * result does not depend on the number. */
struct allan *allan_create_threads(const double *rate, size_t n, double tau0, int threads,
				   struct dl_err *err);
void allan_destroy(struct allan *a);

struct allan_info {
	size_t n;          /* samples, gaps included */
	size_t n_valid;    /* samples that are not NAN */
	size_t n_segments; /* gap-free runs */
	size_t longest;    /* samples in the longest run */
	double tau0;       /* s */
	double mean;       /* mean rate of the valid samples */
};
void allan_get_info(const struct allan *a, struct allan_info *info);

/* Segment s (0 <= s < n_segments): its phase x[0..len) in rate-unit
 * seconds (len = samples + 1, x[0] = 0, mean removed) and the index of its
 * first sample in the input.  For code that works on the segments
 * directly (noise identification). */
const double *allan_segment(const struct allan *a, size_t s, size_t *len, size_t *first);

enum allan_taus { ALLAN_TAUS_OCTAVE, ALLAN_TAUS_DECADE, ALLAN_TAUS_ALL };

/*
 * Averaging factors m (tau = m tau0) of a tau list, as allantools makes
 * them: octave 1, 2, 4 ...; decade 1, 2, 4, 10, 20, 40 ...; all 1, 2, 3 ...
 * up to the longest segment.  Writes at most `cap` into m (m may be NULL
 * to count) and returns how many there are.
 */
size_t allan_taus(enum allan_taus kind, const struct allan *a, size_t *m, size_t cap);

/*
 * Averaging factors of a list of taus (s): m[i] = tau[i] / tau0, each a
 * whole multiple of the sample interval (to 1e-6) and the list ascending.
 * Returns n / on error DL_EINVAL naming the tau.
 */
int allan_taus_list(const struct allan *a, const double *tau, int n, size_t *m, struct dl_err *err);

struct allan_point {
	double tau;          /* s */
	size_t m;            /* averaging factor */
	double dev;          /* deviation, unit of the rate */
	size_t n_terms;      /* squared differences summed */
	double edf;          /* equivalent degrees of freedom (NAN if unknown) */
	double lo, hi;       /* confidence interval of dev */
	int alpha;           /* power-law exponent used for the EDF */
	bool alpha_measured; /* false: carried over from a shorter tau */
};

struct allan_opts {
	double confidence; /* two-sided, e.g. 0.6827; 0 gives the default 1 sigma */
	int threads;       /* taus computed in parallel; <= 1 is serial */
	bool no_ci;        /* skip noise ID, EDF and intervals (speed) */
};

/*
 * Computes `dev` at the averaging factors m[0..nm), ascending.  Points
 * with no term (m too long for every segment) are dropped, so *nout <=
 * nm; out must hold nm points.  Returns 0 / on error a DL_E* code.
 */
int allan_compute(const struct allan *a, enum allan_dev dev, const size_t *m, size_t nm,
		  const struct allan_opts *opts, struct allan_point *out, size_t *nout,
		  struct dl_err *err);

/* The deviation at one m over all segments (NAN when it has no term; the
 * number of terms in *n_terms), and the EDF of that estimate for noise
 * type alpha (segments combined as independent estimates weighted by
 * their term counts).  For callers that need only part of allan_compute. */
double allan_deviation(const struct allan *a, enum allan_dev dev, size_t m, size_t *n_terms);
double allan_edf(const struct allan *a, enum allan_dev dev, size_t m, int alpha);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * allan_priv.h - what allan.c (the phase, the kernels, one deviation at a
 * time) gives allan_compute.c (a whole curve on threads, with the noise ID
 * and the intervals) inside analyze/.  The split keeps the deviations
 * below the noise identification (analyze/noiseid.h reads struct allan)
 * and the curve above it, so no two files include each other.
 */
#ifndef DL_ALLAN_PRIV_H
#define DL_ALLAN_PRIV_H

#include "allan.h"

/*
 * OADEV or OHDEV at the ascending factors m[0..nm) into out (m, tau,
 * n_terms, dev), every factor over one chunk of the phase per work item,
 * on `threads` threads of the worker pool.  Each thread runs then(then_arg)
 * when no chunk is left (NULL: nothing), so per-tau work that follows
 * takes the threads as they come free.  The sums do not depend on the
 * number of threads.
 */
void allan_overlapping(const struct allan *a, enum allan_dev dev, const size_t *m, size_t nm,
		       struct allan_point *out, int threads, void (*then)(void *), void *then_arg);

#endif

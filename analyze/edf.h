/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * edf.h - equivalent degrees of freedom of Allan-type variance estimates.
 *
 * Greenhall & Riley, "Uncertainty of stability variances based on finite
 * differences" (2004), for the deviations built on d-th differences of
 * phase (ADEV/OADEV/MDEV/TDEV: d = 2; HDEV/OHDEV: d = 3), and NIST SP 1065
 * Table 7 for TOTDEV.  The EDF turns an estimate into a chi-square
 * confidence interval (chisq_dev_interval).
 */
#ifndef DL_EDF_H
#define DL_EDF_H

#include <stdbool.h>
#include <stddef.h>

/*
 * EDF of a d-th difference variance (d = 1, 2, 3) at averaging factor m
 * from N phase points, for power-law noise S_y(f) ~ f^alpha (alpha from
 * -4 to 2, with alpha + 2d > 1).  `overlapping`: stride 1 instead of m;
 * `modified`: the modified (phase-averaged) variance (F = 1).  Returns the
 * EDF, or NAN when (alpha, d) is outside the method or N is too short.
 */
double edf_greenhall(int alpha, int d, size_t m, size_t N, bool overlapping, bool modified);

/* EDF of TOTDEV (SP 1065 Table 7: b N/m - c) for N phase points; white
 * and flicker PM use the white-FM row (the table lists only FM noises). */
double edf_totdev(int alpha, size_t m, size_t N);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imuresp.h - the responses engineers read off the IMU model: the
 * paper's Table 2 responses of each gyro cavity to each dither torque, the
 * predicted accelerations at the accelerometer points, and frequency
 * sweeps of both (Figure 7).
 *
 * Excitation g is a unit dither torque (N m) of gyro g, the internal
 * torque pair between its cavity and the block.  Responses per N m:
 *   tx, ty, tz  translation of cavity g's centroid, m        (H_gx ..)
 *   rx, ry, rz  rotation of cavity g about global x, y, z, rad (H_grx ..)
 *   accel       acceleration at an accelerometer point along its axis,
 *               m/s^2 = -w^2 * displacement
 * A "coupled" rotation of excitation i toward gyro j is the block's
 * rotation about n_j (equal to cavity i's rotation about axis j for an
 * orthogonal triad, and what gyro j's case turns by for a skewed one).
 * dB is 20 log10 of the magnitude in these SI units.
 */
#ifndef DL_IMURESP_H
#define DL_IMURESP_H

#include <complex.h>
#include <stdbool.h>
#include "imumodel.h"

#define IMR_TABLE2 6

/* Number of accelerometer channels of d (sum of the points' axes). */
int imr_n_accel(const struct imu_desc *d);

/* Point (index into d->acc) and axis (into its axes) of channel k. */
void imr_accel_channel(const struct imu_desc *d, int k, int *point, int *axis);

/* Name of accelerometer channel k ("1x", "3a") into buf. */
void imr_accel_name(const struct imu_desc *d, int k, char *buf, size_t n);

/* The functional (row of length n) of accelerometer channel k's
 * displacement.  Cannot fail. */
void imr_accel_row(const struct imodel *m, const struct imu_desc *d, int k, double *row);

/*
 * Responses at angular frequency omega of every excitation g:
 * t2[g][0..5] the Table 2 responses, acc[g][k] accelerometer channel k
 * (acc may be NULL; it has imr_n_accel(d) entries per excitation),
 * q[g * n + dof] (may be NULL) the generalised coordinates.
 * Returns 0 / on error DL_EINVAL.
 */
int imr_respond(const struct imodel *m, const struct imu_desc *d, double omega,
		double complex t2[][IMR_TABLE2], double complex *acc, double complex *q,
		struct dl_err *err);

/* Coupled block rotation of excitation i about n_j (see above) from the
 * response q (n values) of excitation i. */
double complex imr_coupled(const struct imodel *m, const double complex *q, int j);

/* Direct response of excitation g: cavity g's rotation about n_g. */
double complex imr_direct(const struct imodel *m, const double complex *q, int g);

/*
 * A frequency sweep of every response of every excitation: n lines from
 * fmin_Hz in steps of step_Hz; H[(line * gyros + g) * nr + r] with
 * nr = IMR_TABLE2 + imr_n_accel(d) responses (Table 2 first).  progress
 * (may be NULL) is called with the number of lines done.  Returns the
 * array (free() it) / NULL on error with detail in err.
 */
double complex *imr_sweep(const struct imodel *m, const struct imu_desc *d, double fmin_Hz,
			  double step_Hz, int n, void (*progress)(void *, int), void *user,
			  struct dl_err *err);

/* Short name of response r of a sweep: "tx".."rz", "acc1x" ... */
void imr_response_name(const struct imu_desc *d, int r, char *buf, size_t n);

/*
 * Writes a sweep from imr_sweep as UFF dataset 58 functions (FRF,
 * complex), one per excitation and response (node/direction scheme in
 * model/imuresp-uff.c), ASCII or binary 58b, through formats/uff.h;
 * `command` goes into ID line 4.  Returns 0 / on error a DL_E* code.
 */
int imr_write_uff(const char *path, const struct imodel *m, const struct imu_desc *d,
		  double fmin_Hz, double step_Hz, int n, const double complex *H, bool binary,
		  bool force, const char *command, struct dl_err *err);

/* 20 log10 |z|, -400 for 0. */
double imr_db(double complex z);

#endif

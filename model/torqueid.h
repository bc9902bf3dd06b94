/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * torqueid.h - dither-torque identification: each gyro's dither is the
 * only source at its frequency, so its drive torque is one complex
 * unknown against the measured complex responses of every accelerometer
 * channel at that frequency (an operating deflection shape).  Solved by
 * weighted linear least squares with the model's FRFs from that gyro's
 * torque to the channels (model/imuresp.h), as transfer-path analysis
 * identifies forces by matrix inversion, here a 1-column matrix per gyro.
 *
 * Measurements come in as struct tqid_meas (what model/ needs of an ODS:
 * per IMU gyro the frequency found, and per matched IMU accelerometer
 * channel the complex response and a weight); tqid_from_ods builds one
 * from formats/odsfile.h's struct ods_set.
 *
 * Weights are the channels' coherence with the reference channel (in
 * [0, 1]): a channel whose tone does not stand out from the noise counts
 * less, one with coherence 0 not at all.  With every tone well above the
 * noise all channels count alike, i.e. the fit minimises the absolute
 * error in m/s^2, which is what equal noise floors call for.
 *
 * Measured phases are relative to a reference channel, so the identified
 * torque's phase is too: the torque is the complex factor that maps the
 * model's FRF column onto the measured shape.
 */
#ifndef DL_TORQUEID_H
#define DL_TORQUEID_H

#include <complex.h>
#include <stdbool.h>
#include "imumodel.h"
#include "../formats/odsfile.h"

#define TQID_MAX_CH IMU_MAX_ACCELS * 3

/* Relative residual above which a fit is called poor (-10 dB). */
#define TQID_POOR_DB (-10.0)
/* Relative standard error of a torque above which it is called
 * ill-determined. */
#define TQID_ILL_RSE 0.1

/* The measured shape of one IMU gyro's dither. */
struct tqid_gyro_meas {
	int gyro;                    /* IMU gyro index */
	char name[IMU_NAME_LEN + 2]; /* as the measurement names it: "g1" */
	double f_Hz;                 /* frequency found in the measurement */
	int n;                       /* channels */
	int chan[TQID_MAX_CH];
	double complex y[TQID_MAX_CH]; /* m/s^2 peak, phase re the reference */
	double w[TQID_MAX_CH];         /* weight: coherence, 0..1 */
};

/* One measurement (a run or an ODS file) of every IMU gyro. */
struct tqid_meas {
	char source[1024]; /* file name, for messages */
	int ng;            /* = the IMU's gyros */
	struct tqid_gyro_meas g[IMU_MAX_GYROS];
};

/* The identified torque of one gyro and how well the model explains the
 * measured shape with it. */
struct tqid_gyro_result {
	double f_Hz;
	double complex torque;         /* N m peak */
	double dither_arcsec;          /* |phi_g|: the flexure's peak angle */
	double rel;                    /* ||sqrt(w)(y - p)|| / ||sqrt(w) y|| */
	double rel_dB;                 /* 20 log10 rel */
	double torque_rse;             /* relative standard error of |torque| */
	double complex p[TQID_MAX_CH]; /* predicted, per measured channel */
	double error_dB[TQID_MAX_CH];  /* 20 log10 |y - p| / |y|, NAN for y = 0 */
	bool poor;                     /* rel_dB > TQID_POOR_DB */
	bool ill;                      /* torque_rse > TQID_ILL_RSE */
};

struct tqid_result {
	int ng;
	struct tqid_gyro_result g[IMU_MAX_GYROS];
};

/* The displacement functionals of every accelerometer channel of d
 * (imr_accel_row), R[k] for channel k: what tqid_frf needs, computed once
 * per model.  Cannot fail. */
typedef double tqid_rows_t[TQID_MAX_CH][IMODEL_MAX_DOF];
void tqid_rows(const struct imodel *m, const struct imu_desc *d, tqid_rows_t R);

/*
 * The model's acceleration per N m of gyro mg->gyro's dither torque at
 * mg's frequency, at each of its channels (a[k] for mg->chan[k]), and
 * optionally the dither angle per N m (*phi, rad).  R: tqid_rows of m.
 * Returns 0 / DL_EINVAL.
 */
int tqid_frf(const struct imodel *m, const tqid_rows_t R, const struct tqid_gyro_meas *mg,
	     double complex *a, double complex *phi, struct dl_err *err);

/*
 * The weighted least-squares torque for the FRF column a against mg:
 * T = sum w conj(a) y / sum w |a|^2, and the residual written as 2 n
 * reals (re, im per channel) scaled by 1/||sqrt(w) y|| into r (may be
 * NULL).  Returns the relative residual norm.  a must not be all zero
 * where w > 0 (tqid_check says so first).
 */
double tqid_project(const struct tqid_gyro_meas *mg, const double complex *a,
		    double complex *torque, double *r);

/*
 * Checks a measurement against an IMU model before any fit: every gyro
 * measured, frequencies within TQID_FREQ_TOL of the model's in-system
 * dither resonances, weights not all zero, at least 2 weighted channels.
 * Fails with DL_EINVAL naming meas->source, the gyro and the problem.
 */
#define TQID_FREQ_TOL 0.05
int tqid_check(const struct imodel *m, const struct imu_desc *d, const struct tqid_meas *meas,
	       struct dl_err *err);

/*
 * The measurement of every gyro of d in the ODS s (read from `path`): the
 * ODS gyro on the IMU gyro's axis (or named g<NAME> for a skewed one),
 * its frequency found, and the lines whose channel names are d's
 * accelerometer channels, with their coherence as weight.  Fails with
 * DL_EINVAL naming path: an IMU gyro not measured, fewer than 2
 * channels in common.
 */
int tqid_from_ods(const struct imu_desc *d, const struct ods_set *s, const char *path,
		  struct tqid_meas *out, struct dl_err *err);

/* Identifies every gyro's torque (checks first).  Returns 0 / DL_EINVAL. */
int tqid_identify(const struct imodel *m, const struct imu_desc *d, const struct tqid_meas *meas,
		  struct tqid_result *res, struct dl_err *err);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * torquetab.h - the tables of dither-torque identification and model
 * updating (model/torqueid.h, model/modelfit.h) for `ditherlab model
 * torque` and `ditherlab model fit`: text for people, the JSON
 * records for programs, and the provenance header of a fitted IMU file.
 */
#ifndef DL_TORQUETAB_H
#define DL_TORQUETAB_H

#include <stdio.h>
#include "../model/modelfit.h"

/* Correlation above which two parameters are flagged as not separately
 * identifiable. */
#define TQTAB_CORR_FLAG 0.95

/* One JSON array: per gyro {"gyro", "torque_Nm": [re, im],
 * "dither_arcsec", "residual_rel", "channels": [{"channel", "measured":
 * [re, im], "predicted": [re, im], "error_dB"}]}.  Returns 0 / DL_EIO. */
int tqtab_torque_json(FILE *f, const struct imu_desc *d, const struct tqid_meas *meas,
		      const struct tqid_result *res);

/* The same for people: per gyro the torque (magnitude, phase), the
 * equivalent dither amplitude, the relative residual, warnings, then per
 * channel measured, predicted and the error in dB.  Returns 0 / DL_EIO. */
int tqtab_torque_text(FILE *f, const struct imu_desc *d, const struct tqid_meas *meas,
		      const struct tqid_result *res);

/* The fit's estimates with standard errors and bounds, correlations above
 * TQTAB_CORR_FLAG, the residual before and after (in total and per run),
 * iterations and evaluations.  Returns 0 / DL_EIO. */
int tqtab_fit_text(FILE *f, const struct mfit_param *p, const struct tqid_meas *meas,
		   const struct mfit_options *o, const struct mfit_result *res);

/* The fitted IMU file's header: version, command, the input file and its
 * SHA-256, the runs, the residual before and after, the solver. */
void tqtab_fit_header(char *buf, size_t n, const struct imu_desc *d, const struct tqid_meas *meas,
		      const struct mfit_param *p, const struct mfit_options *o,
		      const struct mfit_result *res, const char *command_line);

#endif

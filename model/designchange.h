/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * designchange.h - what a design change does to every coupled component:
 * the acceleration each accelerometer channel of the IMU file sees at
 * the in-system dither resonance of the gyro whose axis is along the
 * channel's (model/decouple.h, dcp_coupled), with each gyro driven by a
 * given (identified, or assumed) complex torque, before and after the
 * change, and the same for every variable of the change alone, so that
 * the few changes that do most can be named to a test engineer.
 *
 * The torques are held while the design changes (the drive the bench
 * identified), and each gyro is read at the new design's in-system
 * resonance (a dither loop tracks resonance): what `model simulate
 * --torques` of the new design puts into a run.
 */
#ifndef DL_DESIGNCHANGE_H
#define DL_DESIGNCHANGE_H

#include <complex.h>
#include "decouple.h"

#define DCH_MAX_COMP (3 * IMU_MAX_ACCELS)
#define DCH_TOP 3

/* One variable of the change applied alone. */
struct dch_single {
	int var;                /* index into the variables */
	double from, to;        /* its value before and in the design (SI) */
	double rms_db;          /* change of the RMS coupled acceleration, dB */
	int top[DCH_TOP];       /* the components it lowers most ... */
	double top_db[DCH_TOP]; /* ... by these dB (n_top of them) */
	int n_top;
};

struct dch_eval {
	int ng, na;             /* gyros, accelerometer channels = components */
	int gyro[DCH_MAX_COMP]; /* channel k's coupled gyro */
	double f0_Hz[IMU_MAX_GYROS], f1_Hz[IMU_MAX_GYROS];
	double complex a0[DCH_MAX_COMP], a1[DCH_MAX_COMP]; /* m/s^2 peak */
	double rms0, rms1;                                 /* m/s^2 */
	double worst0, worst1;                             /* the largest component, m/s^2 */
	int n_single;                                      /* variables that changed */
	struct dch_single single[DCP_MAX_VARS];            /* largest reduction first */
};

/*
 * Evaluates the change of d to the design x of the variables v (model
 * built from d with imodel_create flags), with torque[g] N m.  Returns 0
 * / on error DL_EINVAL.
 */
int dch_evaluate(const struct imu_desc *d, unsigned flags, const struct dcp_var *v, int nv,
		 const double *x, const double complex *torque, struct dch_eval *out,
		 struct dl_err *err);

/* 20 log10 |a1 / a0| of component c (-400 / +400 for a zero). */
double dch_change_db(const struct dch_eval *e, int c);

/*
 * The change from d0 to d1, two versions of one IMU file (the same
 * isolators, gyros, points and trim sites): every isolator coordinate,
 * stiffness factor and trim mass that differs becomes a variable in v
 * with its d1 value in x.  Fails with DL_EINVAL when the files are not
 * versions of one build or an isolator's stiffnesses change by different
 * factors.  Returns the number of variables (0: no change).
 */
int dch_vars_between(const struct imu_desc *d0, const struct imu_desc *d1, struct dcp_var *v,
		     double *x, struct dl_err *err);

#endif

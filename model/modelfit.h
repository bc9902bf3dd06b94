/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * modelfit.h - model updating: adjusts the uncertain parameters of an IMU
 * description so that the model reproduces the measured operating shapes
 * of one or more runs, with every run's dither torques estimated jointly
 * by variable projection (for fixed parameters the torques are the linear
 * least-squares solution of model/torqueid.h, so the nonlinear solver
 * sees only the parameters and the projected residual).
 *
 * Solver: MINPACK's Levenberg-Marquardt (lmdif, libcminpack).  The problem
 * is a small, smooth nonlinear least-squares one (8 parameters, hundreds
 * of residuals), which is what LM is for: it uses the residual vector, not
 * only its norm as NLopt's local methods would, converges quadratically
 * near a small-residual solution, and leaves behind the Jacobian the
 * standard errors need.  Bounds are kept by the smooth change of variable
 * x = lo + (hi - lo) (1 + sin u) / 2 (as MINUIT does); the standard
 * errors come from a central-difference Jacobian in x at the solution.
 * Deterministic: the first start is the file's values; further starts
 * (--starts) are drawn in the bounds from a seeded generator.
 *
 * Parameters (names for --free; groups expand to their members):
 *   products   pxy pxz pyz   products of inertia of the locked total at
 *                            the centroid, kg mm^2 (tensor element -P)
 *   com        cx cy cz      the centroid (centre of mass), mm
 *   cavity     J1 .. Jn      gyro cavity inertia about its axis, kg mm^2
 *                            (flexure stiffness held: its frequency moves)
 *   dither     f1 .. fn      fixed-base dither frequency sqrt(k/J)/2pi,
 *                            Hz, i.e. the flexure stiffness
 *   isolators  kiso          one scale factor on every isolator stiffness
 * (n = the IMU file's gyros, numbered in file order.)
 *
 * With a cavity inertia or a dither frequency free, the residual also
 * holds, per gyro and run, the in-system dither resonance's distance from
 * the frequency the gyro was measured dithering at (a dither loop drives
 * at resonance), in half-power half-widths f / 2Q: the shapes alone
 * hardly tell a flexure's stiffness from the products of inertia.
 */
#ifndef DL_MODELFIT_H
#define DL_MODELFIT_H

#include <stdbool.h>
#include <stdint.h>
#include "torqueid.h"

#define MFIT_MAX_PARAMS (7 + 2 * IMU_MAX_GYROS)
#define MFIT_MAX_RUNS 16

enum mfit_kind {
	MFIT_PXY,
	MFIT_PXZ,
	MFIT_PYZ,
	MFIT_CX,
	MFIT_CY,
	MFIT_CZ,
	MFIT_J,
	MFIT_FD,
	MFIT_KISO
};

struct mfit_param {
	char name[16];
	enum mfit_kind kind;
	int gyro;         /* for J, f */
	double lo, hi;    /* bounds, in the unit below */
	double x0;        /* the file's value */
	const char *unit; /* "kg mm^2", "mm", "Hz", "" */
};

/*
 * Parses --free ("products,com", "pxy,J2") into p (at most max entries, in
 * the order above, each once) with default bounds: products +-5% of the
 * smallest moment of inertia, centroid +-10 mm, cavity inertia x0.5..x2,
 * dither frequency +-5%, isolator scale 0.5..2.  Unknown names fail with
 * DL_EINVAL naming the name and the known ones.  Returns the count.
 */
int mfit_parse_free(const struct imu_desc *d, const char *spec, struct mfit_param *p, int max,
		    struct dl_err *err);

/* Applies --bounds "NAME=LO:HI" (the parameter's unit; a group name sets
 * all its members).  Bounds that exclude the file's value move the first
 * start onto the nearer bound.  Returns 0 / DL_EINVAL (not free, lo >= hi). */
int mfit_parse_bounds(const char *spec, struct mfit_param *p, int np, struct dl_err *err);

/* Writes the parameter values x (their units) into d.  Cannot fail. */
void mfit_apply(struct imu_desc *d, const struct mfit_param *p, int np, const double *x);

struct mfit_options {
	int max_eval; /* objective evaluations per start (default 2000) */
	int starts;   /* 1 = from the file's values only (default) */
	uint64_t seed;
	unsigned model_flags; /* of imodel_create */
};
void mfit_options_defaults(struct mfit_options *o);

struct mfit_result {
	int np;
	double x[MFIT_MAX_PARAMS];  /* estimates */
	double se[MFIT_MAX_PARAMS]; /* standard errors (NAN if singular) */
	double corr[MFIT_MAX_PARAMS][MFIT_MAX_PARAMS];
	bool on_bound[MFIT_MAX_PARAMS];   /* within 1e-3 of the span of a bound */
	int rank;                         /* of the Jacobian (np = full) */
	double residual0_dB, residual_dB; /* RMS relative residual, before/after */
	int nmeas;
	double meas0_dB[MFIT_MAX_RUNS], meas_dB[MFIT_MAX_RUNS]; /* per run */
	int iterations, evaluations, info; /* of the best start; info: lmdif's */
	int best_start;
	int dof; /* residuals - parameters - 2 x torques */
};

/*
 * Fits the free parameters p of d (the start) to the measurements meas[0
 * .. nmeas-1] (each checked with tqid_check against the start model).
 * Returns 0 / on error DL_EINVAL with detail (a measurement does not fit
 * this IMU, a parameter set gives no physical body at the start).
 */
int mfit_fit(const struct imu_desc *d, const struct tqid_meas *meas, int nmeas,
	     const struct mfit_param *p, int np, const struct mfit_options *o,
	     struct mfit_result *res, struct dl_err *err);

/* The projected residual of one evaluation at x, its sum of squares
 * returned (for the benchmark and tests): the model of d with x applied,
 * the torques solved.  Returns < 0 on error. */
struct mfit_eval;
struct mfit_eval *mfit_eval_create(const struct imu_desc *d, const struct tqid_meas *meas,
				   int nmeas, const struct mfit_param *p, int np, unsigned flags,
				   struct dl_err *err);
double mfit_eval_cost(struct mfit_eval *e, const double *x);
void mfit_eval_destroy(struct mfit_eval *e);

/*
 * Writes d's file text with the fitted values of p (x) rewritten (a
 * "; fitted, was ..." comment on each changed line, new keys added to
 * the section they belong to) after `header`, through formats/imu.h's
 * imu_write_edits.  Returns 0 / a DL_E* code.
 */
int mfit_write(const struct imu_desc *d, const struct mfit_param *p, int np, const double *x,
	       const char *path, const char *header, bool force, struct dl_err *err);

#endif

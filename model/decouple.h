/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * decouple.h - the paper's dynamic decoupling optimization (Section 4):
 * the objective of Eq. 28, the coupled-peak table (Table 4) and the search
 * over isolator coordinates with NLopt (a global algorithm, then a BOBYQA
 * polish), seeded and reproducible.
 *
 * The objective, with excitation i = a unit dither torque of gyro i and
 * every ratio evaluated at each in-system dither resonance w_k (the
 * coupled model's dither eigenfrequencies, recomputed for every layout,
 * because real dither loops track resonance and the half-power band f/Q
 * is narrower than the in-system shift):
 *
 *   F = sum_k sum_i [ b1 * sum_a |H_ia(w_k)| + b2 * sum_{j!=i} |C_ij(w_k)| ]
 *                   / |H_iri(w_k)|
 *
 * H_ia: translation of cavity i along global axis a (m per N m), C_ij: the
 * block's rotation about n_j (rad per N m, = H_irj for an orthogonal
 * triad), H_iri: cavity i's rotation about n_i.  Defaults b1 = b2 = 1.
 */
#ifndef DL_DECOUPLE_H
#define DL_DECOUPLE_H

#include <stdbool.h>
#include <stdint.h>
#include "imumodel.h"

#define DCP_MAX_VARS (4 * IMU_MAX_ISOLATORS + IMU_MAX_TRIMS)

struct dcp_weights {
	double beta1, beta2;
};

/* What a design variable changes. */
enum dcp_kind {
	DCP_POSITION,  /* coordinate `coord` of isolator `iso`, m */
	DCP_STIFFNESS, /* isolator `iso`'s stiffnesses, all scaled by one
	                  factor (1 = as in the file): a softer or harder
	                  compound of the same part */
	DCP_TRIM,      /* the mass at trim site `iso`, kg */
};

/* One design variable of `kind`, bounded in [lo, hi] (its unit). */
struct dcp_var {
	int iso;   /* the isolator, or for DCP_TRIM the trim site */
	int coord; /* 0 x, 1 y, 2 z for DCP_POSITION */
	double lo, hi;
	enum dcp_kind kind;
};

/*
 * F of the model as it stands (see above).  Fills f_Hz (the in-system
 * dither resonances used) when not NULL.  Returns 0 / on error DL_EINVAL.
 */
int dcp_objective(const struct imodel *m, const struct dcp_weights *w, double *F, double *f_Hz,
		  struct dl_err *err);

/*
 * Table 4: peak[i][j] = |C_ij| in dB at gyro j's in-system resonance
 * (the coupled peak; on the diagonal the direct response |H_iri| at w_i).
 * f_Hz gets those resonances.  Returns 0 / on error DL_EINVAL.
 */
int dcp_peaks(const struct imodel *m, double peak[IMU_MAX_GYROS][IMU_MAX_GYROS], double *f_Hz,
	      struct dl_err *err);

/* Table 4 column name of (i, j), "H_xry" for axis-aligned gyros,
 * "H_g1r3" otherwise. */
void dcp_peak_name(const struct imodel *m, int i, int j, char *buf, size_t n);

/*
 * Table 4's columns: every coupled pair (i, j), i != j, in the order of
 * their names (H_xry, H_xrz, H_yrx, H_yrz, H_zrx, H_zry: the paper's
 * order, whatever order the IMU file lists its gyros in).  pairs needs
 * room for ngyros * (ngyros - 1).  Returns the number of columns.  Both
 * `ditherlab model` and the report lay Table 4 out this way.
 */
int dcp_peak_columns(const struct imodel *m, int pairs[][2]);

/*
 * The paper's Section 4.2 design set: x of isolators 1-4 in [80, 100] mm,
 * z of 1, 2, 5, 6 in [43, 63] mm, z of 3, 4, 7, 8 in [-51, -31] mm.
 * Needs isolators named 1..8.  Returns the number of variables / on error
 * DL_EINVAL.
 */
int dcp_paper_vars(const struct imu_desc *d, struct dcp_var *v, struct dl_err *err);

/*
 * Parses --free "x1-4,z1-8,k1-8,mA,m" into v[0..]: a coordinate letter
 * with isolator names or ranges of numeric names (bounds from the paper's
 * set where the variable is in it, else +-10 mm around the current
 * value); k with isolators: their stiffness factor (bounds 0.5 to 2); m
 * with a trim site's name, or m alone for every site: its mass (bounds:
 * 0, or the site's minimum, to its maximum).  Returns the number of
 * variables / on error DL_EINVAL.
 */
int dcp_parse_free(const struct imu_desc *d, const char *spec, struct dcp_var *v, int max,
		   struct dl_err *err);

/* Applies --bounds "x1-4=80:100" (mm; k: percent, m: grams) to the
 * matching variables.  Returns 0 / on error DL_EINVAL (no such free
 * variable, lo >= hi, a stiffness factor <= 0 or a trim mass outside the
 * site's range). */
int dcp_parse_bounds(const struct imu_desc *d, const char *spec, struct dcp_var *v, int nv,
		     struct dl_err *err);

enum dcp_algorithm { DCP_CRS2, DCP_ISRES, DCP_ESCH };

/* What is minimised: Eq. 28 (unit torques, coupled over direct), or the
 * RMS of the coupled components (dcp_coupled) with each gyro driven by
 * a given complex torque, or the largest of them (no component may grow
 * past it: the RMS lets a small one grow while the large ones fall). */
enum dcp_objective_kind { DCP_EQ28, DCP_COUPLED, DCP_COUPLED_MAX };

/*
 * The gyro whose coupled component accelerometer channel k of d
 * measures: the one whose dither axis is most nearly along the channel's
 * axis.  A rotation about that axis moves no point along it, so what the
 * channel sees at that gyro's frequency is coupling (the paper's Table 8:
 * x -> the x-gyro's 570 Hz, ...).  Cannot fail (the model has gyros).
 */
int dcp_channel_gyro(const struct imodel *m, const struct imu_desc *d, int k);

/*
 * The coupled components: acc[k] (m/s^2 peak, complex) at accelerometer
 * channel k of d (k < imr_n_accel(d)) at the in-system resonance of its
 * gyro g = dcp_channel_gyro (f_Hz[g], may be NULL), g driven by
 * torque[g] (N m); *rms and *worst (either may be NULL) their RMS and
 * the largest magnitude.  Returns 0 / DL_EINVAL.
 */
int dcp_coupled(const struct imodel *m, const struct imu_desc *d, const double complex *torque,
		double complex *acc, double *f_Hz, double *rms, double *worst, struct dl_err *err);

/* The torques of the assumption used without identified ones: each gyro
 * driven so that its dither (relative to the block) is `arcsec` peak in
 * the model as it stands.  Returns 0 / DL_EINVAL. */
int dcp_amplitude_torques(const struct imodel *m, double arcsec, double complex *torque,
			  struct dl_err *err);

struct dcp_options {
	struct dcp_weights w;
	enum dcp_algorithm global;
	int max_global; /* evaluations of the global stage */
	int max_local;  /* evaluations of the BOBYQA polish */
	uint64_t seed;
	/* called every evaluation with the count and the best F so far */
	void (*progress)(void *user, int evals, double best);
	void *user;
	/* DCP_COUPLED: the torques, and the description whose accelerometer
	 * channels count */
	enum dcp_objective_kind objective;
	double complex torque[IMU_MAX_GYROS];
	const struct imu_desc *d;
};

/* NLopt's name of the global algorithm: "GN_CRS2_LM", "GN_ISRES", "GN_ESCH". */
const char *dcp_algorithm_name(enum dcp_algorithm a);

/* Defaults: b1 = b2 = 1, CRS2, 6000 + 1500 evaluations, seed 1. */
void dcp_options_defaults(struct dcp_options *o);

struct dcp_result {
	double x[DCP_MAX_VARS]; /* best values (m, factor, kg) */
	double F0, F;           /* objective before and after */
	int evals_global, evals_local;
	int nlopt_global, nlopt_local; /* nlopt_result codes */
	double seconds;
};

/* An nlopt_result code as text: "NLOPT_MAXEVAL_REACHED (stopped at its
 * evaluation limit)".  Static storage; never NULL. */
const char *dcp_result_name(int code);

/*
 * The variables that x (m) leaves on one of their bounds (within a
 * millionth of the range), where the optimum may lie outside them: listed
 * into list as "x1 = 80 mm (lower bound), ..." (cut at n).  Returns how
 * many.
 */
int dcp_on_bounds(const struct imu_desc *d, const struct dcp_var *v, int nv, const double *x,
		  char *list, size_t n);

/* The value of variable v in description d (m, factor 1, kg). */
double dcp_var_value(const struct imu_desc *d, const struct dcp_var *v);

/* The variable's name as --free spells it ("z3", "k2", "mB") into buf. */
void dcp_var_name(const struct imu_desc *d, const struct dcp_var *v, char *buf, size_t n);

/* Sets the model to the design x of the variables (every other value as
 * in d: the model must have been built from d).  Returns 0 / DL_EINVAL. */
int dcp_apply(struct imodel *m, const struct imu_desc *d, const struct dcp_var *v, int nv,
	      const double *x, struct dl_err *err);

/* Writes the design x into od (a copy of d): positions, stiffnesses,
 * installed trim masses.  Cannot fail. */
void dcp_design_desc(struct imu_desc *od, const struct dcp_var *v, int nv, const double *x);

/*
 * Minimises F over the variables v (starting point: the model's current
 * values, clamped into the bounds) and leaves the model at the best
 * design.  Returns 0 / on error DL_EINVAL (bad bounds, a failed solve) or
 * DL_EIO (NLopt failed).
 */
int dcp_optimize(struct imodel *m, const struct imu_desc *d, const struct dcp_var *v, int nv,
		 const struct dcp_options *o, struct dcp_result *res, struct dl_err *err);

#endif

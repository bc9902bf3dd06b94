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

#define DCP_MAX_VARS (3 * IMU_MAX_ISOLATORS)

struct dcp_weights {
	double beta1, beta2;
};

/* One design variable: coordinate `coord` (0 x, 1 y, 2 z) of isolator
 * `iso`, bounded in [lo, hi] (m). */
struct dcp_var {
	int iso;
	int coord;
	double lo, hi;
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
 * Parses --free "x1-4,z1-8" (coordinate letter, isolator names or ranges
 * of numeric names) into v[0..], bounds taken from the paper's set where
 * the variable is in it, else +-10 mm around the current value.  Returns
 * the number of variables / on error DL_EINVAL.
 */
int dcp_parse_free(const struct imu_desc *d, const char *spec, struct dcp_var *v, int max,
		   struct dl_err *err);

/* Applies --bounds "x1-4=80:100" (mm) to the matching variables.
 * Returns 0 / on error DL_EINVAL (no such free variable, lo >= hi). */
int dcp_parse_bounds(const struct imu_desc *d, const char *spec, struct dcp_var *v, int nv,
		     struct dl_err *err);

enum dcp_algorithm { DCP_CRS2, DCP_ISRES, DCP_ESCH };

struct dcp_options {
	struct dcp_weights w;
	enum dcp_algorithm global;
	int max_global; /* evaluations of the global stage */
	int max_local;  /* evaluations of the BOBYQA polish */
	uint64_t seed;
	/* called every evaluation with the count and the best F so far */
	void (*progress)(void *user, int evals, double best);
	void *user;
};

/* NLopt's name of the global algorithm: "GN_CRS2_LM", "GN_ISRES", "GN_ESCH". */
const char *dcp_algorithm_name(enum dcp_algorithm a);

/* Defaults: b1 = b2 = 1, CRS2, 6000 + 1500 evaluations, seed 1. */
void dcp_options_defaults(struct dcp_options *o);

struct dcp_result {
	double x[DCP_MAX_VARS]; /* best coordinates, m */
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

/*
 * Minimises F over the variables v (starting point: the model's current
 * positions, clamped into the bounds) and leaves the model at the best
 * layout.  Returns 0 / on error DL_EINVAL (bad bounds, a failed solve) or
 * DL_EIO (NLopt failed).
 */
int dcp_optimize(struct imodel *m, const struct imu_desc *d, const struct dcp_var *v, int nv,
		 const struct dcp_options *o, struct dcp_result *res, struct dl_err *err);

#endif

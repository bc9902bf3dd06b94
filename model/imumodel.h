/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imumodel.h - the multi-rigid-body dynamic model of a dithered-RLG IMU
 * (the paper's Section 3.1): the sensor block and one cavity per gyro as
 * unconstrained 6-DOF rigid bodies, isolators and dither flexures as
 * spring elements, revolute joints as the constraint matrix B, reduced to
 * Bt M B and Bt K* B with 6 + (number of gyros) DOF.
 *
 * Coordinates of the reduced model, all SI:
 *     q = [x y z  theta_x theta_y theta_z  phi_1 .. phi_n]
 * x..theta_z are the block's small translations and rotations at the
 * reference point c (the centroid given in the IMU file, moved to the
 * combined centroid when trim masses are installed: model/trim.h), phi_g is gyro
 * g's dither angle RELATIVE to the block about its unit axis n_g.  The
 * dither drive is an internal torque pair (cavity +T, block -T), so it
 * enters only row 6+g.  Damping is hysteretic (complex stiffness): per
 * element by default (isolator loss factor on each isolator, 1/Q on each
 * dither spring), or one factor on the whole stiffness (Eq. 15) with
 * IMODEL_PAPER_DAMPING.
 *
 * Life cycle: imodel_create (plan: sizes, mass matrix) -> imodel_modes /
 * imodel_solve / imodel_dither_response ... -> imodel_destroy.
 * imodel_set_isolators re-assembles the stiffness after isolators moved
 * (the optimizer's inner loop).  Linear algebra is LAPACK (dsygv, zgesv).
 */
#ifndef DL_IMUMODEL_H
#define DL_IMUMODEL_H

#include <complex.h>
#include <stdbool.h>
#include "../common/dl.h"
#include "../formats/imu.h"

#define IMODEL_MAX_DOF (6 + IMU_MAX_GYROS)

enum imodel_flags {
	IMODEL_PAPER_DAMPING = 1, /* (1 + i*eta) on the whole K, Eq. 15 */
	IMODEL_PER_ELEMENT = 2,   /* force per-element even if the file
	                                 says damping = paper */
};

struct imodel;

/*
 * Builds the model of `d`.  flags: enum imodel_flags (0 = what the file
 * says).  Fails with DL_EINVAL (detail in err, naming d->path) when the
 * masses do not make a physical body, e.g. the cavities weigh more than
 * the locked total they are part of.  Returns NULL on error.
 */
struct imodel *imodel_create(const struct imu_desc *d, unsigned flags, struct dl_err *err);
void imodel_destroy(struct imodel *m);

/*
 * Re-assembles m from `d`, a description with the same gyros (the model
 * fit's inner loop: new mass properties, centroid, dither or isolator
 * stiffnesses, without a new allocation).  The flags of imodel_create
 * stay.  On DL_EINVAL (as imodel_create) m must not be used until an
 * update succeeds.
 */
int imodel_update(struct imodel *m, const struct imu_desc *d, struct dl_err *err);

/* Number of DOF (6 + gyros) and of gyros. */
int imodel_ndof(const struct imodel *m);
int imodel_ngyros(const struct imodel *m);
/* A short name of DOF k: "x" .. "rz", "phi1" .. (static storage). */
const char *imodel_dof_name(const struct imodel *m, int k);
bool imodel_paper_damping(const struct imodel *m);

/*
 * The reduced matrices, n x n row-major (n = imodel_ndof), written to
 * caller arrays: mass, real stiffness (undamped), complex stiffness K*.
 * Cannot fail.
 */
void imodel_mass(const struct imodel *m, double *M);
void imodel_stiffness(const struct imodel *m, double *K);
void imodel_kstar(const struct imodel *m, double complex *Ks);

/*
 * The 24-DOF-style unconstrained matrices and B, for inspection and
 * tests: N = 6 * (1 + gyros) rows; M0, K0 are N x N (K0 complex), B is
 * N x n; K0 of the isolator layout imodel_create was given (moving them
 * with imodel_set_isolators updates only the reduced matrices).  Cannot
 * fail.
 */
int imodel_nfull(const struct imodel *m);
void imodel_unconstrained(const struct imodel *m, double *M0, double complex *K0, double *B);

/* Moves the isolators to the positions in pos[i][3] (m) and re-assembles
 * the stiffness.  Cannot fail. */
void imodel_set_isolators(struct imodel *m, const double (*pos)[3]);

/* Sets every isolator's stiffness to k[i] = {axial, radial, radial2}
 * (N/m) and re-assembles the stiffness.  Cannot fail. */
void imodel_set_isolator_stiffness(struct imodel *m, const double (*k)[3]);

/*
 * Sets the mass at every trim site of the IMU file to mass[k] (kg) in
 * place of the installed one and updates the mass matrix (the reference
 * point stays where imodel_create put it: the centroid with the
 * installed masses).  Returns 0 / on error DL_EINVAL (a mass matrix that
 * is not positive definite: negative masses).
 */
int imodel_set_trims(struct imodel *m, const double *mass, struct dl_err *err);

/* Undamped modes: K phi = w^2 M phi. */
struct imodel_modes {
	int n;
	double freq_Hz[IMODEL_MAX_DOF];               /* ascending */
	double shape[IMODEL_MAX_DOF][IMODEL_MAX_DOF]; /* [mode][dof], M-normalised */
	double ked[IMODEL_MAX_DOF][IMODEL_MAX_DOF];   /* [mode][dof], percent */
	int dominant[IMODEL_MAX_DOF];                 /* dof with the largest KED */
	int dither_mode[IMU_MAX_GYROS];               /* mode of gyro g's dither */
};

/* Solves the generalised eigenproblem (dsygv).  Returns 0 / on error
 * DL_EINVAL (matrix not positive definite: a mechanism). */
int imodel_modes(const struct imodel *m, struct imodel_modes *out, struct dl_err *err);

/* In-system dither resonances in Hz (the coupled model's eigenfrequency
 * of each gyro's dither mode).  Returns 0 / on error DL_EINVAL. */
int imodel_dither_freqs(const struct imodel *m, double *f_Hz, struct dl_err *err);

/*
 * X = H(w) F for the n x nrhs column-major right-hand sides F, where
 * H(w) = (K* - w^2 M)^-1 (zgesv).  X may alias F.  Returns 0 / on error
 * DL_EINVAL (singular: w on an undamped resonance).
 */
int imodel_solve(const struct imodel *m, double omega, int nrhs, const double complex *F,
		 double complex *X, struct dl_err *err);

/* Response q (n x gyros, column-major: column g for a unit dither torque
 * of gyro g, N m) at angular frequency omega.  Returns 0 / DL_EINVAL. */
int imodel_dither_response(const struct imodel *m, double omega, double complex *X,
			   struct dl_err *err);

/*
 * Output functionals: row vectors r (length n) such that r . q is a
 * physical response.  Cannot fail.
 *   point_translation: displacement of the block point p (m) along a
 *   cavity_rotation:   rotation of gyro g's cavity about unit vector a
 *   block_rotation:    rotation of the block about a
 */
void imodel_point_translation(const struct imodel *m, const double p[3], const double a[3],
			      double *r);
void imodel_cavity_rotation(const struct imodel *m, int g, const double a[3], double *r);
void imodel_block_rotation(const struct imodel *m, const double a[3], double *r);

/* The gyro's description as the model uses it (axis, position). */
const struct imu_gyro *imodel_gyro(const struct imodel *m, int g);
/* The reference point c (m). */
void imodel_reference(const struct imodel *m, double c[3]);

/* Decoupling diagnostics (Section 3.2). */
struct imodel_decoupling {
	double elastic_centre[3];    /* m, relative to c */
	double coupling_at_ec;       /* ||K_t,theta(P)||_F at it, N/rad */
	double coupling_at_c;        /* ||K_t,theta|| at c, N/rad */
	double eq24[6];              /* sum x, y, z (m); sum xy, xz, yz (m^2) */
	double eq25[3];              /* products of inertia Pxy, Pxz, Pyz of
	                                 the locked total at c, kg m^2 */
	double eq25_rel;             /* max |P| / min diagonal */
	double locked_inertia[3][3]; /* tensor at c, kg m^2 */
	double locked_mass;
};
void imodel_decoupling(const struct imodel *m, struct imodel_decoupling *out);

#endif

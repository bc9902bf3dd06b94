/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * smallmat.h - dense kernels for the IMU model's small matrices (n <= 16:
 * 6 block DOF + one per gyro).
 *
 * Why not LAPACK: at n = 9 the reference LAPACK (and OpenBLAS alike)
 * spends most of its time in call overhead (argument checks, lsame string
 * tests, blocked code paths with one block), and the optimizer evaluates
 * the model thousands of times: dsygv + 3 zgesv were two thirds of an
 * objective evaluation.  These are the textbook algorithms, with the same
 * numerical properties as the LAPACK routines they replace (Cholesky;
 * cyclic Jacobi, which is at least as accurate as QL for symmetric
 * matrices; LU with partial pivoting on |re| + |im| as zgetrf).
 * tests/model/imumodel_test.c checks them against LAPACK.
 *
 * Matrices are row-major n x n arrays of SM_MAX x SM_MAX storage or
 * flat n * n arrays, as each function says.
 */
#ifndef DL_SMALLMAT_H
#define DL_SMALLMAT_H

#include <complex.h>
#include <stdbool.h>

#define SM_MAX 16

/* M = Ut U for a symmetric positive definite M (flat n x n, row-major);
 * U upper triangular (flat, zero below the diagonal).  False if M is not
 * positive definite. */
bool sm_cholesky(int n, const double *M, double *U);

/*
 * The generalised symmetric eigenproblem K phi = lambda M phi, with M = Ut U
 * from sm_cholesky (flat n x n each).  lambda ascending; phi[r] is the
 * M-normalised eigenvector of lambda[r] (phi Mt phi = 1), its largest
 * component positive; Mphi[r] = M phi[r] (for kinetic energies).
 */
void sm_sygv(int n, const double *K, const double *U, double *lambda, double phi[][SM_MAX],
	     double Mphi[][SM_MAX]);

/*
 * Solves A X = B in place: A flat n x n complex (destroyed; as A is
 * symmetric here its layout does not matter: it is read column-major),
 * B n x nrhs column-major, overwritten by X.  False if A is singular.
 */
bool sm_zsolve(int n, int nrhs, double complex *A, double complex *B);

#endif

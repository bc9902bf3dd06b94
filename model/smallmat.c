/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * smallmat.c - dense kernels for the IMU model's small matrices (see
 * smallmat.h for why they are not LAPACK calls).
 */
#include "smallmat.h"

#include <math.h>
#include <string.h>

/* glibc defines C11's CMPLX only for GCC >= 4.7; clang (the fuzz build)
 * identifies itself as GCC 4.2 and gets none, although it has the builtin. */
#if !defined(CMPLX) && defined(__clang__)
#define CMPLX(re, im) __builtin_complex((double)(re), (double)(im))
#endif

bool sm_cholesky(int n, const double *M, double *U)
{
	memset(U, 0, sizeof(double) * (size_t)(n * n));
	for (int i = 0; i < n; i++) {
		double d = M[i * n + i];
		for (int l = 0; l < i; l++)
			d -= U[l * n + i] * U[l * n + i];
		if (!(d > 0))
			return false;
		U[i * n + i] = sqrt(d);
		for (int j = i + 1; j < n; j++) {
			double v = M[i * n + j];
			for (int l = 0; l < i; l++)
				v -= U[l * n + i] * U[l * n + j];
			U[i * n + j] = v / U[i * n + i];
		}
	}
	return true;
}

/* C = U^-T K U^-1, symmetric. */
static void congruence_inverse(int n, const double *K, const double *U, double C[][SM_MAX])
{
	double X[SM_MAX][SM_MAX];

	for (int j = 0; j < n; j++) /* U^T X = K, column by column */
		for (int i = 0; i < n; i++) {
			double v = K[i * n + j];
			for (int l = 0; l < i; l++)
				v -= U[l * n + i] * X[l][j];
			X[i][j] = v / U[i * n + i];
		}
	for (int i = 0; i < n; i++) /* C U = X, row by row */
		for (int j = 0; j < n; j++) {
			double v = X[i][j];
			for (int l = 0; l < j; l++)
				v -= C[i][l] * U[l * n + j];
			C[i][j] = v / U[j * n + j];
		}
	for (int i = 0; i < n; i++)
		for (int j = 0; j < i; j++)
			C[i][j] = C[j][i] = 0.5 * (C[i][j] + C[j][i]);
}

/* One Jacobi rotation zeroing C[p][q] (C = Jt C J, kept symmetric; the
 * diagonal by the tangent, which is exact in rounding); Z <- Z J. */
static void rotate(int n, double C[][SM_MAX], double Z[][SM_MAX], int p, int q)
{
	double apq = C[p][q], theta = (C[q][q] - C[p][p]) / (2 * apq);
	double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
	double c = 1 / sqrt(t * t + 1), s = t * c;

	C[p][p] -= t * apq;
	C[q][q] += t * apq;
	C[p][q] = C[q][p] = 0;
	for (int k = 0; k < n; k++) {
		double a = C[k][p], b = C[k][q];
		if (k != p && k != q) {
			C[k][p] = C[p][k] = c * a - s * b;
			C[k][q] = C[q][k] = s * a + c * b;
		}
		a = Z[k][p], b = Z[k][q];
		Z[k][p] = c * a - s * b;
		Z[k][q] = s * a + c * b;
	}
}

/* Cyclic Jacobi on the symmetric C; eigenvectors are the columns of Z.
 * An element below 1e-18 of the geometric mean of its two diagonal
 * elements is dropped (its effect on the eigenvalues is ~1e-36 relative),
 * so each eigenvalue is found to its own relative precision, small ones
 * too; the sweeps end when nothing is left off the diagonal (quadratic
 * convergence: 5-7 sweeps at 9 x 9). */
static void jacobi(int n, double C[][SM_MAX], double Z[][SM_MAX])
{
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			Z[i][j] = i == j;
	for (int sweep = 0; sweep < 50; sweep++) {
		int rotations = 0;
		for (int p = 0; p < n; p++)
			for (int q = p + 1; q < n; q++) {
				if (C[p][q] == 0)
					continue;
				if (C[p][q] * C[p][q] <= 1e-36 * fabs(C[p][p] * C[q][q])) {
					C[p][q] = C[q][p] = 0;
					continue;
				}
				rotate(n, C, Z, p, q);
				rotations++;
			}
		if (!rotations)
			return;
	}
}

void sm_sygv(int n, const double *K, const double *U, double *lambda, double phi[][SM_MAX],
	     double Mphi[][SM_MAX])
{
	double C[SM_MAX][SM_MAX], Z[SM_MAX][SM_MAX];
	int order[SM_MAX];

	congruence_inverse(n, K, U, C);
	jacobi(n, C, Z);
	for (int i = 0; i < n; i++) { /* ascending, by insertion */
		int k = i;
		while (k > 0 && C[order[k - 1]][order[k - 1]] > C[i][i]) {
			order[k] = order[k - 1];
			k--;
		}
		order[k] = i;
	}
	for (int r = 0; r < n; r++) {
		int c = order[r];
		double big = 0, sign;
		lambda[r] = C[c][c];
		for (int k = n - 1; k >= 0; k--) { /* phi = U^-1 z */
			double v = Z[k][c];
			for (int l = k + 1; l < n; l++)
				v -= U[k * n + l] * phi[r][l];
			phi[r][k] = v / U[k * n + k];
		}
		for (int k = 0; k < n; k++) { /* M phi = Ut z */
			double v = 0;
			for (int l = 0; l <= k; l++)
				v += U[l * n + k] * Z[l][c];
			Mphi[r][k] = v;
			if (fabs(phi[r][k]) > fabs(big))
				big = phi[r][k];
		}
		sign = big < 0 ? -1 : 1;
		for (int k = 0; k < n; k++) {
			phi[r][k] *= sign;
			Mphi[r][k] *= sign;
		}
	}
}

bool sm_zsolve(int n, int nrhs, double complex *A, double complex *B)
{
	for (int k = 0; k < n; k++) {
		int p = k;
		double best = -1, pr, pi, d;
		for (int i = k; i < n; i++) {
			double a = fabs(creal(A[i + k * n])) + fabs(cimag(A[i + k * n]));
			if (a > best)
				best = a, p = i;
		}
		if (!(best > 0))
			return false;
		if (p != k) {
			for (int j = 0; j < n; j++) {
				double complex t = A[k + j * n];
				A[k + j * n] = A[p + j * n];
				A[p + j * n] = t;
			}
			for (int r = 0; r < nrhs; r++) {
				double complex t = B[k + r * n];
				B[k + r * n] = B[p + r * n];
				B[p + r * n] = t;
			}
		}
		/* multipliers l_ik = a_ik / a_kk (written out: no __muldc3) */
		d = creal(A[k + k * n]) * creal(A[k + k * n]) +
		    cimag(A[k + k * n]) * cimag(A[k + k * n]);
		pr = creal(A[k + k * n]) / d, pi = -cimag(A[k + k * n]) / d;
		for (int i = k + 1; i < n; i++) {
			double ar = creal(A[i + k * n]), ai = cimag(A[i + k * n]);
			A[i + k * n] = CMPLX(ar * pr - ai * pi, ar * pi + ai * pr);
		}
		for (int j = k + 1; j < n + nrhs; j++) {
			double complex *col = j < n ? &A[j * n] : &B[(j - n) * n];
			double br = creal(col[k]), bi = cimag(col[k]);
			if (br == 0 && bi == 0)
				continue;
			for (int i = k + 1; i < n; i++) {
				double lr = creal(A[i + k * n]), li = cimag(A[i + k * n]);
				col[i] -= CMPLX(lr * br - li * bi, lr * bi + li * br);
			}
		}
	}
	for (int r = 0; r < nrhs; r++) { /* back substitution */
		double complex *x = &B[r * n];
		for (int k = n - 1; k >= 0; k--) {
			double ur = creal(A[k + k * n]), ui = cimag(A[k + k * n]);
			double d = ur * ur + ui * ui, xr = creal(x[k]), xi = cimag(x[k]);
			x[k] = CMPLX((xr * ur + xi * ui) / d, (xi * ur - xr * ui) / d);
			xr = creal(x[k]), xi = cimag(x[k]);
			for (int i = 0; i < k; i++) {
				double lr = creal(A[i + k * n]), li = cimag(A[i + k * n]);
				x[i] -= CMPLX(lr * xr - li * xi, lr * xi + li * xr);
			}
		}
	}
	return true;
}

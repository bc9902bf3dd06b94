/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * smallmat_test.c - the model's fast paths against the slow, independent
 * ones they replace:
 *   - model/smallmat.c against LAPACK: the generalised eigenproblem of the
 *     paper IMU's K, M (dsygv: eigenvalues to 1e-12 relative, eigenvectors
 *     to 1e-9 up to sign, M-orthonormal) and complex solves of K* - w^2 M
 *     at, below and between resonances (zgesv, 1e-10 relative), and a
 *     singular matrix refused;
 *   - imodel_set_isolators (closed-form isolator blocks on the fixed part)
 *     against imodel_create of the same layout (the literal Bt K0 B
 *     assembly): K and K* equal to 1e-12, with per-element and paper damping.
 */
#include "../test.h"
#include "../../formats/imu.h"
#include "../../model/imumodel.h"
#include "../../model/smallmat.h"

#include <complex.h>
#include <lapacke.h>
#include <stdlib.h>

static struct imodel *paper_model(struct imu_desc *d, unsigned flags)
{
	struct dl_err err = DL_ERR_INIT;
	char path[4096];

	snprintf(path, sizeof(path), "%s/testdata/paper-imu-before.imu", test_srcdir());
	if (imu_load(d, path, &err)) {
		fprintf(stderr, "# %s\n", err.msg);
		return NULL;
	}
	return imodel_create(d, flags, &err);
}

TEST(sygv_equals_lapack_dsygv)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	double K[SM_MAX * SM_MAX], M[SM_MAX * SM_MAX], U[SM_MAX * SM_MAX], A[SM_MAX * SM_MAX],
		B[SM_MAX * SM_MAX], w[SM_MAX], lam[SM_MAX], phi[SM_MAX][SM_MAX],
		Mphi[SM_MAX][SM_MAX];
	int n;

	ASSERT(m);
	n = imodel_ndof(m);
	imodel_stiffness(m, K);
	imodel_mass(m, M);
	ASSERT(sm_cholesky(n, M, U));
	sm_sygv(n, K, U, lam, phi, Mphi);
	memcpy(A, K, sizeof(double) * n * n);
	memcpy(B, M, sizeof(double) * n * n);
	ASSERT_INT(LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', n, A, n, B, n, w), 0);
	for (int r = 0; r < n; r++) {
		double dot = 0, s;
		ASSERT_MSG(fabs(lam[r] / w[r] - 1) < 1e-12, "eigenvalue %d: %.17g vs %.17g", r,
			   lam[r], w[r]);
		for (int k = 0; k < n; k++)
			dot += phi[r][k] * A[k * n + r];
		s = dot < 0 ? -1 : 1;
		for (int k = 0; k < n; k++) {
			double mk = 0;
			ASSERT_MSG(fabs(phi[r][k] - s * A[k * n + r]) <
					   1e-9 * sqrt(1 / M[0]) + 1e-9 * fabs(A[k * n + r]),
				   "mode %d dof %d", r, k);
			for (int l = 0; l < n; l++)
				mk += M[k * n + l] * phi[r][l];
			ASSERT_MSG(fabs(mk - Mphi[r][k]) < 1e-12 * (1 + fabs(mk)), "M phi %d %d", r,
				   k);
		}
		for (int q = 0; q < n; q++) { /* M-orthonormal */
			double v = 0;
			for (int k = 0; k < n; k++)
				v += phi[r][k] * Mphi[q][k];
			ASSERT_MSG(fabs(v - (r == q)) < 1e-12, "phi %d M phi %d = %g", r, q, v);
		}
	}
	imodel_destroy(m);
	imu_release(&d);
}

TEST(zsolve_equals_lapack_zgesv)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	double M[SM_MAX * SM_MAX], freqs[] = { 0, 37, 491.6, 530, 672.25, 2000 };
	double complex Ks[SM_MAX * SM_MAX];
	int n;

	ASSERT(m);
	n = imodel_ndof(m);
	imodel_kstar(m, Ks);
	imodel_mass(m, M);
	for (size_t f = 0; f < sizeof(freqs) / sizeof(freqs[0]); f++) {
		double w2 = pow(2 * M_PI * freqs[f], 2);
		double complex A[SM_MAX * SM_MAX], A2[SM_MAX * SM_MAX], X[SM_MAX * 3],
			Y[SM_MAX * 3];
		lapack_int ipiv[SM_MAX];
		for (int i = 0; i < n * n; i++)
			A[i] = A2[i] = Ks[i] - w2 * M[i];
		for (int i = 0; i < n * 3; i++) /* unit torques and a dense column */
			X[i] = Y[i] = (i % n == 6 + i / n) +
				      (i / n == 2 ? 0.3 - 0.1 * I * (i % n) : 0);
		ASSERT(sm_zsolve(n, 3, A, X));
		ASSERT_INT(LAPACKE_zgesv(LAPACK_COL_MAJOR, n, 3, A2, n, ipiv, Y, n), 0);
		for (int r = 0; r < 3; r++) {
			double norm = 0;
			for (int k = 0; k < n; k++)
				norm = fmax(norm, cabs(Y[r * n + k]));
			for (int k = 0; k < n; k++)
				ASSERT_MSG(cabs(X[r * n + k] - Y[r * n + k]) <= 1e-10 * norm,
					   "%g Hz rhs %d dof %d", freqs[f], r, k);
		}
	}
	{
		double complex S[4] = { 1, 2, 2, 4 }, b[2] = { 1, 1 };
		ASSERT(!sm_zsolve(2, 1, S, b));
	}
	imodel_destroy(m);
	imu_release(&d);
}

static void compare_moved(unsigned flags)
{
	struct imu_desc d, moved;
	struct imodel *m = paper_model(&d, flags), *ref;
	struct dl_err err = DL_ERR_INIT;
	double pos[IMU_MAX_ISOLATORS][3], K1[SM_MAX * SM_MAX], K2[SM_MAX * SM_MAX];
	double complex Ks1[SM_MAX * SM_MAX], Ks2[SM_MAX * SM_MAX];
	int n;

	ASSERT(m);
	n = imodel_ndof(m);
	moved = d;
	for (int j = 0; j < d.n_isolators; j++)
		for (int a = 0; a < 3; a++)
			pos[j][a] = moved.iso[j].pos[a] = d.iso[j].pos[a] +
							  1e-3 * (3 * j - 2 * a + 1);
	imodel_set_isolators(m, (const double(*)[3])pos);
	ref = imodel_create(&moved, flags, &err);
	ASSERT(ref);
	imodel_stiffness(m, K1);
	imodel_stiffness(ref, K2);
	imodel_kstar(m, Ks1);
	imodel_kstar(ref, Ks2);
	for (int i = 0; i < n * n; i++) {
		double scale = fabs(K2[(i / n) * n + i / n]);
		ASSERT_MSG(fabs(K1[i] - K2[i]) <= 1e-12 * scale, "K[%d]: %.17g vs %.17g", i, K1[i],
			   K2[i]);
		ASSERT_MSG(cabs(Ks1[i] - Ks2[i]) <= 1e-12 * scale, "K*[%d]", i);
	}
	imodel_destroy(ref);
	imodel_destroy(m);
	imu_release(&d);
}

TEST(moved_isolators_equal_full_assembly)
{
	compare_moved(0);
}

TEST(moved_isolators_equal_full_assembly_paper_damping)
{
	compare_moved(IMODEL_PAPER_DAMPING);
}

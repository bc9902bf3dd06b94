/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imumodel_test.c - the IMU model against closed forms and independent
 * derivations:
 *   - a fully symmetric layout: uncoupled frequencies sqrt(sum k / m) and
 *     sqrt(sum k r^2 / I) to 1e-9, zero coupled responses, dither modes of
 *     the block-gyro quartic and of the free-block formula;
 *   - the B^T M B, B^T K B assembly against the direct 9-DOF derivation
 *     (block plus three cavities, explicit axis-aligned entries);
 *   - reciprocity H = H^T, static limit H(0) = K*^-1 from the direct K6,
 *     modal superposition = direct solve for one loss factor;
 *   - the IMU file reader's FILE:LINE errors.
 */
#include "../test.h"
#include "papermodel.h"
#include "../../formats/imu.h"
#include "../../model/imumodel.h"
#include "../../model/imuresp.h"
#include "../../model/decouple.h"

#include <complex.h>
#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>

#define KP 58e3
#define KR 65e3

/* A symmetric IMU: 8 mounts at (+-a, +-b, +-h), axial z; gyros (if any)
 * at the centroid on x, y, z. */
static void symmetric_text(char *buf, size_t n, int ngyros, double kscale)
{
	static const double a = 95, b = 85, h = 57;
	int k = 0, len;

	len = snprintf(buf, n,
		       "[imu]\nmass_kg = 5\ninertia_kg_m2 = 0.020,0,0, 0,0.025,0, 0,0,0.030\n"
		       "[isolators]\naxis = 0,0,1\nk_axial_N_per_m = %.17g\n"
		       "k_radial_N_per_m = %.17g\nloss_factor = 0.2\n",
		       KP * kscale, KR * kscale);
	for (int sx = -1; sx <= 1; sx += 2)
		for (int sy = -1; sy <= 1; sy += 2)
			for (int sz = -1; sz <= 1; sz += 2)
				len += snprintf(buf + len, n - (size_t)len,
						"[isolator %d]\nposition_mm = %g,%g,%g\n", ++k,
						sx * a, sy * b, sz * h);
	for (int g = 0; g < ngyros; g++)
		len += snprintf(buf + len, n - (size_t)len,
				"[gyro %d]\naxis = %d,%d,%d\nposition_mm = 0,0,0\nmass_kg = 0.3\n"
				"inertia_kg_mm2 = %d\ntransverse_inertia_kg_mm2 = 150\n"
				"dither_Hz = %d\nQ = 150\n",
				g + 1, g == 0, g == 1, g == 2, 400 + 50 * g, 490 + 80 * g);
}

static struct imodel *model_of(const char *text, struct imu_desc *d, unsigned flags)
{
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;

	if (imu_parse(d, text, strlen(text), "test.imu", &err)) {
		fprintf(stderr, "# parse: %s\n", err.msg);
		return NULL;
	}
	m = imodel_create(d, flags, &err);
	if (!m)
		fprintf(stderr, "# create: %s\n", err.msg);
	return m;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

TEST(symmetric_layout_uncoupled_frequencies)
{
	char text[8192];
	struct imu_desc d;
	struct imodel_modes md;
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;
	double a = 0.095, b = 0.085, h = 0.057, ref[6];

	symmetric_text(text, sizeof(text), 0, 1);
	m = model_of(text, &d, 0);
	ASSERT(m);
	ASSERT_INT(imodel_ndof(m), 6);
	ASSERT_INT(imodel_modes(m, &md, &err), 0);
	ref[0] = sqrt(8 * KR / 5);                            /* x */
	ref[1] = sqrt(8 * KR / 5);                            /* y */
	ref[2] = sqrt(8 * KP / 5);                            /* z */
	ref[3] = sqrt(8 * (KR * h * h + KP * b * b) / 0.020); /* rx */
	ref[4] = sqrt(8 * (KR * h * h + KP * a * a) / 0.025); /* ry */
	ref[5] = sqrt(8 * (KR * b * b + KR * a * a) / 0.030); /* rz */
	for (int i = 0; i < 6; i++)
		ref[i] /= 2 * M_PI;
	qsort(ref, 6, sizeof(double), cmp_double);
	for (int i = 0; i < 6; i++)
		ASSERT_REL(md.freq_Hz[i], ref[i], 1e-9);
	/* the reference report's Test A values (4 decimals) */
	ASSERT_NEAR(ref[0], 48.4835, 1e-4);
	ASSERT_NEAR(ref[5], 84.4672, 1e-4);
	imodel_destroy(m);
	imu_release(&d);
}

/* Roots w^2 of J(I-J) w^4 - (Kr J + kd I) w^2 + Kr kd = 0. */
static void quartic(double J, double In, double Kr, double kd, double w2[2])
{
	double A = J * (In - J), B = -(Kr * J + kd * In), C = Kr * kd;
	double s = sqrt(B * B - 4 * A * C);

	w2[1] = (-B + s) / (2 * A);
	w2[0] = C / (A * w2[1]); /* product of the roots: no cancellation */
}

TEST(symmetric_layout_dither_modes_and_zero_coupling)
{
	char text[8192];
	struct imu_desc d;
	struct imodel_modes md;
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;
	double a = 0.095, b = 0.085, h = 0.057;
	double Kr[3], Iax[3] = { 0.020, 0.025, 0.030 };
	double pk[IMU_MAX_GYROS][IMU_MAX_GYROS], f[IMU_MAX_GYROS];
	double complex t2[IMU_MAX_GYROS][IMR_TABLE2], q[IMODEL_MAX_DOF * IMU_MAX_GYROS];

	symmetric_text(text, sizeof(text), 3, 1);
	m = model_of(text, &d, 0);
	ASSERT(m);
	ASSERT_INT(imodel_ndof(m), 9);
	ASSERT_INT(imodel_modes(m, &md, &err), 0);
	Kr[0] = 8 * (KR * h * h + KP * b * b);
	Kr[1] = 8 * (KR * h * h + KP * a * a);
	Kr[2] = 8 * (KR * b * b + KR * a * a);
	for (int g = 0; g < 3; g++) {
		double J = (400 + 50 * g) * 1e-6, kd = J * pow(2 * M_PI * (490 + 80 * g), 2);
		double w2[2];
		quartic(J, Iax[g], Kr[g], kd, w2);
		/* the dither mode is the upper root; the rocking mode the lower */
		ASSERT_REL(md.freq_Hz[md.dither_mode[g]], sqrt(w2[1]) / (2 * M_PI), 1e-9);
		bool found = false;
		for (int r = 0; r < 9; r++)
			if (fabs(md.freq_Hz[r] - sqrt(w2[0]) / (2 * M_PI)) < 1e-9 * md.freq_Hz[r])
				found = true;
		ASSERT_MSG(found, "rocking root of gyro %d not among the modes", g + 1);
	}
	/* translations untouched */
	ASSERT_REL(md.freq_Hz[0], sqrt(8 * KP / 5) / (2 * M_PI), 1e-9);
	/* zero coupled responses at and off resonance */
	ASSERT_INT(dcp_peaks(m, pk, f, &err), 0);
	for (int w = 0; w < 3; w++) {
		double om = 2 * M_PI * (w == 0 ? f[0] : w == 1 ? f[2] : 123.0);
		ASSERT_INT(imr_respond(m, &d, om, t2, NULL, q, &err), 0);
		for (int i = 0; i < 3; i++) {
			double direct = cabs(imr_direct(m, &q[i * 9], i));
			for (int j = 0; j < 3; j++)
				if (j != i)
					ASSERT_MSG(cabs(imr_coupled(m, &q[i * 9], j)) <
							   1e-14 * direct,
						   "coupled %d->%d = %g", i, j,
						   cabs(imr_coupled(m, &q[i * 9], j)));
			for (int k = 0; k < 3; k++) /* gyros at the centroid: no translation */
				ASSERT(cabs(t2[i][k]) < 1e-14 * direct);
		}
	}
	imodel_destroy(m);
	imu_release(&d);
}

TEST(free_block_dither_formula)
{
	char text[8192];
	struct imu_desc d;
	struct imodel_modes md;
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;
	double Iax[3] = { 0.020, 0.025, 0.030 };

	/* mounts 1e-6 times as stiff: the block is practically free */
	symmetric_text(text, sizeof(text), 3, 1e-6);
	m = model_of(text, &d, 0);
	ASSERT(m);
	ASSERT_INT(imodel_modes(m, &md, &err), 0);
	for (int g = 0; g < 3; g++) {
		double J = (400 + 50 * g) * 1e-6, kd = J * pow(2 * M_PI * (490 + 80 * g), 2);
		double w = sqrt(kd * Iax[g] / (J * (Iax[g] - J)));
		ASSERT_REL(md.freq_Hz[md.dither_mode[g]], w / (2 * M_PI), 1e-9);
	}
	imodel_destroy(m);
	imu_release(&d);
}

/* The direct derivation: K6 from the explicit axis-aligned entries. */
static void direct_k6(const struct imu_desc *d, double K[6][6])
{
	memset(K, 0, sizeof(double) * 36);
	for (int j = 0; j < d->n_isolators; j++) {
		const struct imu_isolator *o = &d->iso[j];
		double kx = o->k_radial, ky = o->k_radial, kz = o->k_axial;
		double x = o->pos[0] - d->centroid[0], y = o->pos[1] - d->centroid[1];
		double z = o->pos[2] - d->centroid[2];
		K[0][0] += kx, K[1][1] += ky, K[2][2] += kz;
		K[0][4] += kx * z, K[0][5] -= kx * y;
		K[1][3] -= ky * z, K[1][5] += ky * x;
		K[2][3] += kz * y, K[2][4] -= kz * x;
		K[3][3] += ky * z * z + kz * y * y;
		K[4][4] += kx * z * z + kz * x * x;
		K[5][5] += kx * y * y + ky * x * x;
		K[3][4] -= kz * x * y, K[3][5] -= ky * x * z, K[4][5] -= kx * y * z;
	}
	for (int i = 0; i < 6; i++)
		for (int k = 0; k < i; k++)
			K[i][k] = K[k][i];
}

TEST(reduced_matrices_match_direct_derivation)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	double M[81], K[81], K6[6][6], M9[9][9] = { { 0 } }, scaleM = 0, scaleK = 0;
	double complex Ks[81];

	ASSERT(m);
	ASSERT_INT(imodel_ndof(m), 9);
	ASSERT(fabs(d.iso[0].axis[2] - 1) < 1e-15); /* axial z: the explicit form applies */
	imodel_mass(m, M);
	imodel_stiffness(m, K);
	imodel_kstar(m, Ks);
	direct_k6(&d, K6);
	/* M9 = [[M6 locked, C], [C^T, diag J]], C col g = [0; J_g n_g] */
	for (int i = 0; i < 3; i++) {
		M9[i][i] = d.mass;
		for (int j = 0; j < 3; j++)
			M9[3 + i][3 + j] = d.inertia[i][j];
	}
	for (int g = 0; g < 3; g++) {
		M9[6 + g][6 + g] = d.gyro[g].J;
		for (int a = 0; a < 3; a++)
			M9[3 + a][6 + g] = M9[6 + g][3 + a] = d.gyro[g].J * d.gyro[g].axis[a];
	}
	for (int i = 0; i < 81; i++) {
		scaleM = fmax(scaleM, fabs(M9[i / 9][i % 9]));
		scaleK = fmax(scaleK, fabs(K[i]));
	}
	for (int i = 0; i < 9; i++)
		for (int j = 0; j < 9; j++) {
			double kd = i == j && i >= 6 ? d.gyro[i - 6].k_dither : 0;
			double k6 = i < 6 && j < 6 ? K6[i][j] : 0;
			double complex ks = k6 * (1 + 0.2 * I) + kd * (1 + I / 150.0);
			ASSERT_MSG(fabs(M[i * 9 + j] - M9[i][j]) <= 1e-12 * scaleM,
				   "M[%d][%d] = %.15g, direct %.15g", i, j, M[i * 9 + j], M9[i][j]);
			ASSERT_MSG(fabs(K[i * 9 + j] - (k6 + kd)) <= 1e-12 * scaleK,
				   "K[%d][%d] = %.15g, direct %.15g", i, j, K[i * 9 + j], k6 + kd);
			ASSERT_MSG(cabs(Ks[i * 9 + j] - ks) <= 1e-12 * scaleK,
				   "K*[%d][%d] = %.15g%+.15gi, direct %.15g%+.15gi", i, j,
				   creal(Ks[i * 9 + j]), cimag(Ks[i * 9 + j]), creal(ks),
				   cimag(ks));
		}
	imodel_destroy(m);
	imu_release(&d);
}

/* Full H(w) by solving with the identity. */
static int full_h(const struct imodel *m, double w, double complex *H)
{
	struct dl_err err = DL_ERR_INIT;
	int n = imodel_ndof(m);

	memset(H, 0, sizeof(double complex) * (size_t)(n * n));
	for (int i = 0; i < n; i++)
		H[i * n + i] = 1;
	return imodel_solve(m, w, n, H, H, &err);
}

TEST(reciprocity)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	double complex H[81];
	double freqs[] = { 10, 37.7, 44, 300, 491.6, 572.2, 700 };

	ASSERT(m);
	for (size_t k = 0; k < sizeof(freqs) / sizeof(freqs[0]); k++) {
		double big = 0;
		ASSERT_INT(full_h(m, 2 * M_PI * freqs[k], H), 0);
		for (int i = 0; i < 81; i++)
			big = fmax(big, cabs(H[i]));
		for (int i = 0; i < 9; i++)
			for (int j = 0; j < i; j++)
				ASSERT_MSG(cabs(H[i * 9 + j] - H[j * 9 + i]) <= 1e-12 * big,
					   "H[%d][%d] != H[%d][%d] at %g Hz", i, j, j, i, freqs[k]);
	}
	imodel_destroy(m);
	imu_release(&d);
}

TEST(static_limit)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	double complex H[81], A[36];
	double K6[6][6];
	lapack_int ipiv[6];

	ASSERT(m);
	ASSERT_INT(full_h(m, 0, H), 0);
	/* Independent: inverse of the direct K6 (1 + 0.2i) and 1/k_d*. */
	direct_k6(&d, K6);
	memset(A, 0, sizeof(A));
	for (int i = 0; i < 6; i++) {
		double complex e[6] = { 0 };
		e[i] = 1;
		double complex Kc[36];
		for (int k = 0; k < 36; k++)
			Kc[k] = K6[k / 6][k % 6] * (1 + 0.2 * I);
		ASSERT_INT(LAPACKE_zgesv(LAPACK_ROW_MAJOR, 6, 1, Kc, 6, ipiv, e, 1), 0);
		for (int k = 0; k < 6; k++)
			A[k * 6 + i] = e[k];
	}
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++)
			ASSERT_MSG(cabs(H[i * 9 + j] - A[i * 6 + j]) <=
					   1e-9 * cabs(A[i * 6 + i]) + 1e-15,
				   "H(0)[%d][%d]", i, j);
	for (int g = 0; g < 3; g++) {
		double complex kd = d.gyro[g].k_dither * (1 + I / d.gyro[g].Q);
		ASSERT(cabs(H[(6 + g) * 9 + 6 + g] - 1 / kd) <= 1e-12 * cabs(1 / kd));
		for (int k = 0; k < 6; k++) /* an internal torque moves nothing statically */
			ASSERT(cabs(H[k * 9 + 6 + g]) <= 1e-12 * cabs(1 / kd));
	}
	imodel_destroy(m);
	imu_release(&d);
}

TEST(modal_superposition_equals_direct_solve_single_loss_factor)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, IMODEL_PAPER_DAMPING);
	struct imodel_modes md;
	struct dl_err err = DL_ERR_INIT;
	double complex H[81];
	double freqs[] = { 0, 20, 37.8, 44.2, 250, 491.6, 572.2, 672.2, 800 };

	ASSERT(m);
	ASSERT_INT(imodel_modes(m, &md, &err), 0);
	for (size_t k = 0; k < sizeof(freqs) / sizeof(freqs[0]); k++) {
		double w = 2 * M_PI * freqs[k], big = 0, worst = 0;
		ASSERT_INT(full_h(m, w, H), 0);
		for (int i = 0; i < 81; i++)
			big = fmax(big, cabs(H[i]));
		for (int i = 0; i < 9; i++)
			for (int j = 0; j < 9; j++) {
				double complex s = 0;
				for (int r = 0; r < 9; r++) {
					double wr2 = pow(2 * M_PI * md.freq_Hz[r], 2);
					s += md.shape[r][i] * md.shape[r][j] /
					     (wr2 * (1 + 0.2 * I) - w * w);
				}
				worst = fmax(worst, cabs(s - H[i * 9 + j]));
			}
		ASSERT_MSG(worst <= 1e-10 * big, "%g Hz: modal vs direct %g (of %g)", freqs[k],
			   worst, big);
	}
	imodel_destroy(m);
	imu_release(&d);
}

TEST(per_element_damping_keeps_dither_q)
{
	struct imu_desc d;
	struct imodel *pe = paper_model(&d, 0), *pd;
	double pk1[IMU_MAX_GYROS][IMU_MAX_GYROS], pk2[IMU_MAX_GYROS][IMU_MAX_GYROS];
	double f[IMU_MAX_GYROS];
	struct dl_err err = DL_ERR_INIT;

	ASSERT(pe);
	pd = imodel_create(&d, IMODEL_PAPER_DAMPING, &err);
	ASSERT(pd);
	ASSERT_INT(dcp_peaks(pe, pk1, f, &err), 0);
	ASSERT_INT(dcp_peaks(pd, pk2, f, &err), 0);
	/* direct dither peak ~ Q / k_d: Q 150 vs 1/0.2 = 5 -> 29.5 dB */
	for (int g = 0; g < 3; g++)
		ASSERT_NEAR(pk1[g][g] - pk2[g][g], 20 * log10(150 / 5.0), 0.1);
	imodel_destroy(pe);
	imodel_destroy(pd);
	imu_release(&d);
}

static void expect_error(const char *text, const char *want)
{
	struct imu_desc d;
	struct dl_err err = DL_ERR_INIT;
	int rc = imu_parse(&d, text, strlen(text), "bad.imu", &err);

	imu_release(&d);
	if (rc != DL_EINVAL || !strstr(err.msg, want))
		test_fail_here(__FILE__, __LINE__, "rc %d msg '%s', wanted '%s'", rc, err.msg,
			       want);
}

TEST(reader_errors_name_file_and_line)
{
	static const char base[] =
		"[imu]\nmass_kg = 5\ninertia_kg_m2 = 1,0,0, 0,1,0, 0,0,1\n"
		"[isolators]\naxis = 0,0,1\nk_axial_N_per_mm = 58\nk_radial_N_per_mm = 65\n"
		"[isolator 1]\nposition_mm = 1,2,3\n";
	char t[2048];

	expect_error("[imu]\nmass_kg = five\n", "bad.imu:2: 'mass_kg' needs 1 number");
	expect_error("[imu]\nmass_kg = 5\nfoo = 1\n", "bad.imu:3: unknown key 'foo' in [imu]");
	expect_error("[imu]\nmass_kg = 5\ninertia_kg_m2 = 1,2,3\n",
		     "bad.imu:3: 'inertia_kg_m2' needs 9");
	expect_error("[imu]\nmass_kg = 5\ninertia_kg_m2 = 1,0.5,0, 0,1,0, 0,0,1\n",
		     "bad.imu:3: inertia tensor is not symmetric");
	expect_error("[imu]\nmass_kg = 5\ninertia_kg_m2 = 1,0,0, 0,-1,0, 0,0,1\n",
		     "bad.imu:3: inertia tensor is not positive definite");
	snprintf(t, sizeof(t),
		 "%s[gyro 1]\naxis = 1,0,0\nposition_mm = 0,0,0\nQ = 100\n"
		 "inertia_kg_mm2 = 400\n",
		 base);
	expect_error(t, "bad.imu:10: [gyro 1]: missing dither_Hz"); /* its header */
	snprintf(t, sizeof(t), "%s[isolator 2]\naxis = 0,0,0\nposition_mm = 1,2,3\n", base);
	expect_error(t, "bad.imu:11: axis must not be the zero vector");
	snprintf(t, sizeof(t),
		 "%s[isolator 2]\nposition_mm = 1,2,3\n[isolator 1]\nposition_mm = 1,2,3\n", base);
	expect_error(t, "duplicate section [isolator 1]");
	expect_error("[imu]\nmass_kg = 5\n[bogus]\nx = 1\n", "bad.imu:3: unknown section [bogus]");
	expect_error("[imu]\nmass_kg 5\n", "bad.imu:2: syntax error");
	/* cavities heavier than the locked total they belong to */
	snprintf(t, sizeof(t),
		 "%s[gyro 1]\naxis = 1,0,0\nposition_mm = 0,0,0\nQ = 100\n"
		 "inertia_kg_mm2 = 400\ndither_Hz = 500\nmass_kg = 9\n",
		 base);
	{
		struct imu_desc d;
		struct dl_err err = DL_ERR_INIT;
		ASSERT_INT(imu_parse(&d, t, strlen(t), "bad.imu", &err), 0);
		ASSERT(imodel_create(&d, 0, &err) == NULL);
		ASSERT(strstr(err.msg, "not a physical body"));
		imu_release(&d);
	}
}

TEST(euler_orientation_equals_axis)
{
	static const char head[] =
		"[imu]\nmass_kg = 5\ninertia_kg_m2 = 0.02,0,0, 0,0.025,0, 0,0,0.03\n"
		"[isolators]\nk_axial_N_per_mm = 58\nk_radial_N_per_mm = 65\n"
		"k_radial2_N_per_mm = 65\n";
	static const char *orient[2] = { "axis = 0, 0, 1", "euler_zyx_deg = 30, -90, 0" };
	double K[2][36];

	for (int v = 0; v < 2; v++) {
		char t[2048];
		int len = snprintf(t, sizeof(t), "%s", head);
		struct imu_desc d;
		struct imodel *m;
		for (int k = 0; k < 4; k++)
			len += snprintf(t + len, sizeof(t) - (size_t)len,
					"[isolator %d]\n%s\nposition_mm = %d, %d, %d\n", k + 1,
					orient[v], k & 1 ? 90 : -90, k & 2 ? 80 : -70, 30 + 10 * k);
		m = model_of(t, &d, 0);
		ASSERT(m);
		imodel_stiffness(m, K[v]);
		imodel_destroy(m);
		imu_release(&d);
	}
	for (int i = 0; i < 36; i++)
		ASSERT_NEAR(K[1][i], K[0][i], 1e-9 * fabs(K[0][0]));
}

TEST(rewritten_description_round_trips)
{
	struct imu_desc d, o, r;
	struct dl_err err = DL_ERR_INIT;
	const char *out = test_path("moved.imu");
	struct imodel *m = paper_model(&d, 0);

	ASSERT(m);
	imodel_destroy(m);
	o = d;
	o.iso[2].pos[0] = 0.0912345;
	o.iso[5].pos[2] = -0.0333333;
	ASSERT_INT(imu_write(&o, &d, out, "a header\nof two lines", false, &err), 0);
	ASSERT_INT(imu_write(&o, &d, out, "again", false, &err), DL_EEXIST);
	ASSERT_INT(imu_load(&r, out, &err), 0);
	ASSERT_INT(r.n_isolators, d.n_isolators);
	for (int j = 0; j < d.n_isolators; j++)
		for (int a = 0; a < 3; a++)
			ASSERT_NEAR(r.iso[j].pos[a], o.iso[j].pos[a], 1e-7);
	ASSERT_NEAR(r.iso[2].pos[0], 0.0912345, 1e-7);
	ASSERT(strstr(r.text, "; a header\n; of two lines\n") == r.text);
	ASSERT(strstr(r.text, "; optimized, was 100.1000, -87.6000, -51.2000"));
	ASSERT_INT(r.n_gyros, 3);
	ASSERT_NEAR(r.gyro[1].k_dither, d.gyro[1].k_dither, 1e-9);
	imu_release(&r);
	imu_release(&d);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imumodel.c - assembly and solution of the IMU multi-rigid-body model
 * (model/imumodel.h).
 *
 * Assembly follows the paper's Section 3.1 literally so each step can be
 * checked: unconstrained bodies (block + cavities, 6 DOF each, each at its
 * own reference point), spring elements (isolators: ground to block;
 * dither flexures: block to cavity, on the relative rotation about n),
 * the revolute joints as B (cavity q = T(r) q_block + [0; n] phi), and the
 * reduced Bt M B, Bt K* B.  tests/model/imumodel_test.c checks the result
 * against a direct 9-DOF derivation (block plus three cavities, explicit
 * axis-aligned entries), as tests/model/refmodel.py does independently.
 *
 * Matrices are row-major n x n unless said otherwise; LAPACK is called
 * through LAPACKE in row-major layout.  The LAPACK is the reference one,
 * linked statically (see the Makefile): no thread pool to start or to
 * contend with for 9 x 9 problems.
 */
#include "imumodel.h"
#include "smallmat.h"
#include "trim.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NF_MAX (6 * (1 + IMU_MAX_GYROS))

struct imodel {
	int ng, n, nf;  /* gyros, reduced DOF, unconstrained DOF */
	unsigned flags; /* of imodel_create */
	bool paper;     /* one loss factor on the whole K */
	double paper_eta;
	double c[3]; /* reference point */
	int niso;
	struct imu_isolator iso[IMU_MAX_ISOLATORS];
	struct imu_gyro gyro[IMU_MAX_GYROS];
	double M0[NF_MAX * NF_MAX];         /* unconstrained mass */
	double complex K0[NF_MAX * NF_MAX]; /* unconstrained K* */
	double B[NF_MAX * IMODEL_MAX_DOF];  /* constraint matrix */
	double M[IMODEL_MAX_DOF * IMODEL_MAX_DOF];
	double U[IMODEL_MAX_DOF * IMODEL_MAX_DOF];          /* M = Ut U, for the modes */
	double K[IMODEL_MAX_DOF * IMODEL_MAX_DOF];          /* Re K* */
	double complex Ks[IMODEL_MAX_DOF * IMODEL_MAX_DOF]; /* K* */
	/* What moving isolators does not change (imodel_set_isolators): the
	 * reduced K* and Re K* of everything but the isolators, and each
	 * isolator's stiffness in global axes. */
	double K_fixed[IMODEL_MAX_DOF * IMODEL_MAX_DOF];
	double complex Ks_fixed[IMODEL_MAX_DOF * IMODEL_MAX_DOF];
	double kg[IMU_MAX_ISOLATORS][3][3];
	char dof_names[IMODEL_MAX_DOF][16];
	/* Trim masses: M as imodel_create made it (with the installed
	 * masses), which imodel_set_trims changes by the difference. */
	int ntrim;
	struct imu_trim trim[IMU_MAX_TRIMS];
	double M_created[IMODEL_MAX_DOF * IMODEL_MAX_DOF];
};

/* S(r) v = r x v */
static void skew(const double r[3], double S[3][3])
{
	S[0][0] = 0, S[0][1] = -r[2], S[0][2] = r[1];
	S[1][0] = r[2], S[1][1] = 0, S[1][2] = -r[0];
	S[2][0] = -r[1], S[2][1] = r[0], S[2][2] = 0;
}

/* T(r) = [I -S(r); 0 I]: 6 coordinates at a point to those at r from it. */
static void transfer(const double r[3], double T[6][6])
{
	double S[3][3];

	skew(r, S);
	memset(T, 0, sizeof(double) * 36);
	for (int i = 0; i < 6; i++)
		T[i][i] = 1;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			T[i][3 + j] = -S[i][j];
}

/* A += s * Tt X T for 6x6 X (real). Ta, Tb: transfer of rows, cols. */
static void add_congruence(double *A, int lda, int ra, int ca, const double Ta[6][6],
			   const double X[6][6], const double Tb[6][6], double s)
{
	double XT[6][6];

	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++) {
			double v = 0;
			for (int k = 0; k < 6; k++)
				v += X[i][k] * Tb[k][j];
			XT[i][j] = v;
		}
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++) {
			double v = 0;
			for (int k = 0; k < 6; k++)
				v += Ta[k][i] * XT[k][j];
			A[(ra + i) * lda + ca + j] += s * v;
		}
}

static void sub3(const double a[3], const double b[3], double o[3])
{
	for (int i = 0; i < 3; i++)
		o[i] = a[i] - b[i];
}

/* The 6x6 mass matrix of a cavity at its centroid. */
static void cavity_mass(const struct imu_gyro *g, double Mc[6][6])
{
	memset(Mc, 0, sizeof(double) * 36);
	for (int i = 0; i < 3; i++) {
		Mc[i][i] = g->mass;
		for (int j = 0; j < 3; j++)
			Mc[3 + i][3 + j] = (i == j ? g->J_transverse : 0) +
					   (g->J - g->J_transverse) * g->axis[i] * g->axis[j];
	}
}

/* Cholesky test of a symmetric 6x6 (is it a mass matrix?). */
static bool positive_definite(const double A[6][6])
{
	double L[36];

	memcpy(L, A, sizeof(L));
	return LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', 6, L, 6) == 0;
}

/* The block body's mass about c: the given mass with the installed trim
 * masses (c is their combined centroid, model/trim.h), less the cavities
 * when the file gives the locked total. */
static int block_mass(struct imodel *m, const struct imu_desc *d, const struct trim_mass *tm,
		      double Mb[6][6], struct dl_err *err)
{
	memset(Mb, 0, sizeof(double) * 36);
	for (int i = 0; i < 3; i++) {
		Mb[i][i] = tm->mass;
		for (int j = 0; j < 3; j++)
			Mb[3 + i][3 + j] = tm->inertia[i][j];
	}
	if (!d->includes_gyros)
		return 0;
	for (int g = 0; g < m->ng; g++) {
		double T[6][6], Mc[6][6], r[3];
		sub3(m->gyro[g].pos, m->c, r);
		transfer(r, T);
		cavity_mass(&m->gyro[g], Mc);
		add_congruence(&Mb[0][0], 6, 0, 0, T, Mc, T, -1);
	}
	if (!positive_definite(Mb))
		return dl_fail(err, DL_EINVAL,
			       "%s: the gyro cavities (mass, inertia, position) do not fit "
			       "inside the locked total mass properties of [imu]: the bare "
			       "block left over is not a physical body",
			       d->path);
	return 0;
}

/* Isolator stiffness in global axes: sum of k e e^T over its local axes. */
static void isolator_k(const struct imu_isolator *o, double kg[3][3])
{
	double r2[3];

	r2[0] = o->axis[1] * o->radial[2] - o->axis[2] * o->radial[1];
	r2[1] = o->axis[2] * o->radial[0] - o->axis[0] * o->radial[2];
	r2[2] = o->axis[0] * o->radial[1] - o->axis[1] * o->radial[0];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			kg[i][j] = o->k_axial * o->axis[i] * o->axis[j] +
				   o->k_radial * o->radial[i] * o->radial[j] +
				   o->k_radial2 * r2[i] * r2[j];
}

/* Unconstrained K*: isolators on the block (unless without_isolators),
 * dither springs block-cavity. */
static void assemble_k0(struct imodel *m, bool without_isolators)
{
	int nf = m->nf;

	memset(m->K0, 0, sizeof(m->K0[0]) * (size_t)(nf * nf));
	for (int j = 0; j < m->niso && !without_isolators; j++) {
		const struct imu_isolator *o = &m->iso[j];
		double T[6][6], X[6][6] = { { 0 } }, kg[3][3], r[3], tmp[36] = { 0 };
		double complex f = m->paper ? 1 : 1 + I * o->loss_factor;
		sub3(o->pos, m->c, r);
		transfer(r, T);
		isolator_k(o, kg);
		for (int a = 0; a < 3; a++)
			for (int b = 0; b < 3; b++)
				X[a][b] = kg[a][b];
		add_congruence(tmp, 6, 0, 0, T, X, T, 1);
		for (int a = 0; a < 6; a++)
			for (int b = 0; b < 6; b++)
				m->K0[a * nf + b] += f * tmp[a * 6 + b];
	}
	for (int g = 0; g < m->ng; g++) {
		const struct imu_gyro *gy = &m->gyro[g];
		/* the spring acts on the relative rotation about n: its six
		 * non-zero coordinates, block (-n) and cavity (+n) */
		int at[6];
		double w[6];
		double complex f = m->paper ? 1 : 1 + I / gy->Q;
		for (int a = 0; a < 3; a++) {
			at[a] = 3 + a, w[a] = -gy->axis[a];
			at[3 + a] = 6 * (1 + g) + 3 + a, w[3 + a] = gy->axis[a];
		}
		for (int a = 0; a < 6; a++)
			for (int b = 0; b < 6; b++)
				m->K0[at[a] * nf + at[b]] += f * gy->k_dither * w[a] * w[b];
	}
	if (m->paper)
		for (int a = 0; a < nf * nf; a++)
			m->K0[a] *= 1 + I * m->paper_eta;
}

/* B: block rows identity; cavity g rows [T(r_g), e_g at column 6+g]. */
static void assemble_b(struct imodel *m)
{
	int n = m->n;

	memset(m->B, 0, sizeof(m->B));
	for (int i = 0; i < 6; i++)
		m->B[i * n + i] = 1;
	for (int g = 0; g < m->ng; g++) {
		double T[6][6], r[3];
		int row = 6 * (1 + g);
		sub3(m->gyro[g].pos, m->c, r);
		transfer(r, T);
		for (int i = 0; i < 6; i++)
			for (int j = 0; j < 6; j++)
				m->B[(row + i) * n + j] = T[i][j];
		for (int a = 0; a < 3; a++)
			m->B[(row + 3 + a) * n + 6 + g] = m->gyro[g].axis[a];
	}
}

/* Bt X B for an unconstrained matrix X (complex: K0; M0 goes through a
 * complex copy once).  B is sparse (an identity, the cavities' transfer
 * matrices and one axis per dither DOF: about 3 entries a row), so the
 * product runs over its non-zeros: (Bt X) first, then times B.  This is
 * what keeps a whole re-assembly (imodel_update, the model fit's inner
 * loop) in microseconds. */
static void reduce_complex(const struct imodel *m, const double complex *X, double complex *out)
{
	int n = m->n, nf = m->nf;
	double complex BX[IMODEL_MAX_DOF * NF_MAX]; /* Bt X, n x nf */

	memset(BX, 0, sizeof(BX[0]) * (size_t)(n * nf));
	for (int a = 0; a < nf; a++)
		for (int i = 0; i < n; i++) {
			double ba = m->B[a * n + i];
			if (ba == 0)
				continue;
			for (int b = 0; b < nf; b++)
				BX[i * nf + b] += ba * X[a * nf + b];
		}
	for (int i = 0; i < n * n; i++)
		out[i] = 0;
	for (int b = 0; b < nf; b++)
		for (int j = 0; j < n; j++) {
			double bb = m->B[b * n + j];
			if (bb == 0)
				continue;
			for (int i = 0; i < n; i++)
				out[i * n + j] += BX[i * nf + b] * bb;
		}
}

/* Re K* (K* without the loss factors) of a reduced K*. */
static void real_part(const struct imodel *m, const double complex *Ks, double *K)
{
	for (int i = 0; i < m->n * m->n; i++)
		K[i] = m->paper ? creal(Ks[i] / (1 + I * m->paper_eta)) : creal(Ks[i]);
}

static void assemble_stiffness(struct imodel *m)
{
	assemble_k0(m, false);
	reduce_complex(m, m->K0, m->Ks);
	real_part(m, m->Ks, m->K);
}

/*
 * The optimizer's path (thousands of layouts): isolators tie the block to
 * the ground, so in K0 they touch only the block's 6 x 6 and B's block
 * rows are [I 0]: Bt K0 B is the fixed part plus the isolators' 6 x 6 at
 * the centroid, T(r)t kg T(r) = [kg, -kg S; S kg, -S kg S] with S = S(r),
 * each times its loss factor.  The same numbers as assemble_stiffness
 * (tests/model/imumodel_test.c checks it) at ~1/50 of the work.
 */
static void prepare_fast_stiffness(struct imodel *m)
{
	assemble_k0(m, true);
	reduce_complex(m, m->K0, m->Ks_fixed);
	real_part(m, m->Ks_fixed, m->K_fixed);
	for (int j = 0; j < m->niso; j++)
		isolator_k(&m->iso[j], m->kg[j]);
	assemble_stiffness(m); /* K0 and the matrices of the full model */
}

/* Isolator j's (real) 6 x 6 at the centroid, in closed form. */
static void isolator_block(const struct imodel *m, int j, double blk[6][6])
{
	double r[3], S[3][3], kS[3][3], Sk[3][3];
	const double(*kg)[3] = m->kg[j];

	sub3(m->iso[j].pos, m->c, r);
	skew(r, S);
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++) {
			kS[a][b] = kg[a][0] * S[0][b] + kg[a][1] * S[1][b] + kg[a][2] * S[2][b];
			Sk[a][b] = S[a][0] * kg[0][b] + S[a][1] * kg[1][b] + S[a][2] * kg[2][b];
		}
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++) {
			blk[a][b] = kg[a][b];
			blk[a][3 + b] = -kS[a][b];
			blk[3 + a][b] = Sk[a][b];
			blk[3 + a][3 + b] =
				-(S[a][0] * kS[0][b] + S[a][1] * kS[1][b] + S[a][2] * kS[2][b]);
		}
}

static void fast_stiffness(struct imodel *m)
{
	int n = m->n;
	double complex pf = m->paper ? 1 + I * m->paper_eta : 1;

	memcpy(m->Ks, m->Ks_fixed, sizeof(double complex) * (size_t)(n * n));
	memcpy(m->K, m->K_fixed, sizeof(double) * (size_t)(n * n));
	for (int j = 0; j < m->niso; j++) {
		double blk[6][6];
		double complex f = pf * (m->paper ? 1 : 1 + I * m->iso[j].loss_factor);
		isolator_block(m, j, blk);
		for (int a = 0; a < 6; a++)
			for (int b = 0; b < 6; b++) {
				m->K[a * n + b] += blk[a][b];
				m->Ks[a * n + b] += f * blk[a][b];
			}
	}
}

/* (Re)builds every matrix of m from d; m->ng, n, nf and flags are set.
 * Returns 0 / DL_EINVAL (the masses do not make a physical body). */
static int assemble(struct imodel *m, const struct imu_desc *d, struct dl_err *err)
{
	double Mb[6][6];
	struct trim_mass tm;

	m->paper = (d->paper_damping || (m->flags & IMODEL_PAPER_DAMPING)) &&
		   !(m->flags & IMODEL_PER_ELEMENT);
	m->paper_eta = d->paper_loss_factor;
	trim_mass_properties(d, NULL, &tm);
	memcpy(m->c, tm.centroid, sizeof(m->c));
	m->ntrim = d->n_trims;
	memcpy(m->trim, d->trim, sizeof(m->trim[0]) * (size_t)m->ntrim);
	m->niso = d->n_isolators;
	memcpy(m->iso, d->iso, sizeof(m->iso[0]) * (size_t)m->niso);
	memcpy(m->gyro, d->gyro, sizeof(m->gyro[0]) * (size_t)m->ng);
	if (block_mass(m, d, &tm, Mb, err))
		return err->code;
	/* Unconstrained mass: block at c, each cavity at its centroid. */
	memset(m->M0, 0, sizeof(m->M0[0]) * (size_t)(m->nf * m->nf));
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++)
			m->M0[i * m->nf + j] = Mb[i][j];
	for (int g = 0; g < m->ng; g++) {
		double Mc[6][6];
		int o = 6 * (1 + g);
		cavity_mass(&m->gyro[g], Mc);
		for (int i = 0; i < 6; i++)
			for (int j = 0; j < 6; j++)
				m->M0[(o + i) * m->nf + o + j] = Mc[i][j];
	}
	assemble_b(m);
	{
		double complex *M0c = dl_malloc(sizeof(double complex) * NF_MAX * NF_MAX);
		double complex Mc[IMODEL_MAX_DOF * IMODEL_MAX_DOF];
		for (int i = 0; i < m->nf * m->nf; i++)
			M0c[i] = m->M0[i];
		reduce_complex(m, M0c, Mc);
		for (int i = 0; i < m->n * m->n; i++)
			m->M[i] = creal(Mc[i]);
		free(M0c);
	}
	memcpy(m->M_created, m->M, sizeof(m->M));
	if (!sm_cholesky(m->n, m->M, m->U))
		return dl_fail(err, DL_EINVAL,
			       "%s: the model's mass matrix is not positive definite", d->path);
	prepare_fast_stiffness(m);
	return 0;
}

struct imodel *imodel_create(const struct imu_desc *d, unsigned flags, struct dl_err *err)
{
	struct imodel *m;
	static const char *names[6] = { "x", "y", "z", "rx", "ry", "rz" };

	if (d->n_gyros > IMU_MAX_GYROS || d->n_isolators > IMU_MAX_ISOLATORS) {
		dl_fail(err, DL_EINVAL, "%s: too many gyros or isolators", d->path);
		return NULL;
	}
	m = dl_calloc(1, sizeof(*m));
	m->ng = d->n_gyros;
	m->n = 6 + m->ng;
	m->nf = 6 * (1 + m->ng);
	m->flags = flags;
	for (int k = 0; k < m->n; k++) {
		if (k < 6)
			dl_strlcpy(m->dof_names[k], names[k], sizeof(m->dof_names[k]));
		else
			snprintf(m->dof_names[k], sizeof(m->dof_names[k]), "phi%d", k - 5);
	}
	if (assemble(m, d, err)) {
		free(m);
		return NULL;
	}
	return m;
}

int imodel_update(struct imodel *m, const struct imu_desc *d, struct dl_err *err)
{
	if (d->n_gyros != m->ng || d->n_isolators > IMU_MAX_ISOLATORS)
		return dl_fail(err, DL_EINVAL, "%s: %d gyros, the model was built with %d", d->path,
			       d->n_gyros, m->ng);
	return assemble(m, d, err);
}

void imodel_destroy(struct imodel *m)
{
	free(m);
}

int imodel_ndof(const struct imodel *m)
{
	return m->n;
}
int imodel_ngyros(const struct imodel *m)
{
	return m->ng;
}
int imodel_nfull(const struct imodel *m)
{
	return m->nf;
}
bool imodel_paper_damping(const struct imodel *m)
{
	return m->paper;
}
const struct imu_gyro *imodel_gyro(const struct imodel *m, int g)
{
	return &m->gyro[g];
}

const char *imodel_dof_name(const struct imodel *m, int k)
{
	return (k >= 0 && k < m->n) ? m->dof_names[k] : "?";
}

void imodel_reference(const struct imodel *m, double c[3])
{
	memcpy(c, m->c, sizeof(m->c));
}

void imodel_mass(const struct imodel *m, double *M)
{
	memcpy(M, m->M, sizeof(double) * (size_t)(m->n * m->n));
}

void imodel_stiffness(const struct imodel *m, double *K)
{
	memcpy(K, m->K, sizeof(double) * (size_t)(m->n * m->n));
}

void imodel_kstar(const struct imodel *m, double complex *Ks)
{
	memcpy(Ks, m->Ks, sizeof(double complex) * (size_t)(m->n * m->n));
}

void imodel_unconstrained(const struct imodel *m, double *M0, double complex *K0, double *B)
{
	int nf = m->nf, n = m->n;

	for (int i = 0; i < nf; i++) {
		for (int j = 0; j < nf; j++) {
			M0[i * nf + j] = m->M0[i * nf + j];
			K0[i * nf + j] = m->K0[i * nf + j];
		}
		for (int j = 0; j < n; j++)
			B[i * n + j] = m->B[i * n + j];
	}
}

void imodel_set_isolators(struct imodel *m, const double (*pos)[3])
{
	for (int j = 0; j < m->niso; j++)
		memcpy(m->iso[j].pos, pos[j], sizeof(m->iso[j].pos));
	fast_stiffness(m);
}

void imodel_set_isolator_stiffness(struct imodel *m, const double (*k)[3])
{
	for (int j = 0; j < m->niso; j++) {
		m->iso[j].k_axial = k[j][0];
		m->iso[j].k_radial = k[j][1];
		m->iso[j].k_radial2 = k[j][2];
		isolator_k(&m->iso[j], m->kg[j]);
	}
	fast_stiffness(m);
}

int imodel_set_trims(struct imodel *m, const double *mass, struct dl_err *err)
{
	double M6[6][6] = { { 0 } };
	int n = m->n;

	/* M is linear in the point masses: add what differs from the
	 * installed ones, at the reference point imodel_create chose */
	for (int k = 0; k < m->ntrim; k++)
		trim_add_point_mass(M6, m->c, m->trim[k].pos, mass[k] - m->trim[k].mass);
	memcpy(m->M, m->M_created, sizeof(m->M));
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++)
			m->M[i * n + j] += M6[i][j];
	if (!sm_cholesky(n, m->M, m->U))
		return dl_fail(err, DL_EINVAL,
			       "the trim masses leave a mass matrix that is not positive definite");
	return 0;
}

/* Assigns each gyro the mode with the most kinetic energy in its dither
 * DOF, each mode to at most one gyro (largest share first). */
static void assign_dither_modes(struct imodel_modes *o, int ng)
{
	bool used[IMODEL_MAX_DOF] = { false }, done[IMU_MAX_GYROS] = { false };

	for (int round = 0; round < ng; round++) {
		int bg = -1, br = -1;
		double best = -1;
		for (int g = 0; g < ng; g++)
			for (int r = 0; r < o->n && !done[g]; r++)
				if (!used[r] && o->ked[r][6 + g] > best)
					best = o->ked[r][6 + g], bg = g, br = r;
		done[bg] = used[br] = true;
		o->dither_mode[bg] = br;
	}
}

int imodel_modes(const struct imodel *m, struct imodel_modes *o, struct dl_err *err)
{
	int n = m->n;
	double w[IMODEL_MAX_DOF], Mphi[IMODEL_MAX_DOF][SM_MAX], phi[IMODEL_MAX_DOF][SM_MAX];

	/* K phi = w M phi with M's Cholesky factor from imodel_create (M
	 * does not change with the isolator layout) */
	sm_sygv(n, m->K, m->U, w, phi, Mphi);
	memset(o, 0, sizeof(*o));
	o->n = n;
	for (int r = 0; r < n; r++) {
		double tot = 0, big = -1;
		if (w[r] <= 0)
			return dl_fail(err, DL_EINVAL,
				       "mode %d has w^2 = %g <= 0: the isolators "
				       "leave a rigid-body mechanism",
				       r + 1, w[r]);
		o->freq_Hz[r] = sqrt(w[r]) / (2 * M_PI);
		for (int k = 0; k < n; k++) {
			o->shape[r][k] = phi[r][k];
			tot += phi[r][k] * Mphi[r][k];
		}
		for (int k = 0; k < n; k++) {
			o->ked[r][k] = 100 * phi[r][k] * Mphi[r][k] / tot;
			if (o->ked[r][k] > big)
				big = o->ked[r][k], o->dominant[r] = k;
		}
	}
	assign_dither_modes(o, m->ng);
	return 0;
}

int imodel_dither_freqs(const struct imodel *m, double *f_Hz, struct dl_err *err)
{
	struct imodel_modes md;
	int rc = imodel_modes(m, &md, err);

	if (rc)
		return rc;
	for (int g = 0; g < m->ng; g++)
		f_Hz[g] = md.freq_Hz[md.dither_mode[g]];
	return 0;
}

int imodel_solve(const struct imodel *m, double omega, int nrhs, const double complex *F,
		 double complex *X, struct dl_err *err)
{
	int n = m->n;
	double complex A[IMODEL_MAX_DOF * IMODEL_MAX_DOF];
	double w2 = omega * omega;

	/* K* and M are (complex) symmetric, so the row-major A is also its
	 * column-major self; F and X are column-major n x nrhs. */
	for (int i = 0; i < n * n; i++)
		A[i] = m->Ks[i] - w2 * m->M[i];
	if (X != F)
		memcpy(X, F, sizeof(double complex) * (size_t)(n * nrhs));
	if (!sm_zsolve(n, nrhs, A, X))
		return dl_fail(err, DL_EINVAL,
			       "dynamic stiffness is singular at %g Hz "
			       "(undamped resonance?)",
			       omega / (2 * M_PI));
	return 0;
}

int imodel_dither_response(const struct imodel *m, double omega, double complex *X,
			   struct dl_err *err)
{
	int n = m->n;

	memset(X, 0, sizeof(double complex) * (size_t)(n * m->ng));
	for (int g = 0; g < m->ng; g++)
		X[g * n + 6 + g] = 1;
	return imodel_solve(m, omega, m->ng, X, X, err);
}

void imodel_point_translation(const struct imodel *m, const double p[3], const double a[3],
			      double *r)
{
	double d[3], S[3][3];

	sub3(p, m->c, d);
	skew(d, S);
	memset(r, 0, sizeof(double) * (size_t)m->n);
	/* u = x + theta x d = x - S(d) theta */
	for (int i = 0; i < 3; i++) {
		r[i] = a[i];
		for (int j = 0; j < 3; j++)
			r[3 + j] -= a[i] * S[i][j];
	}
}

void imodel_block_rotation(const struct imodel *m, const double a[3], double *r)
{
	memset(r, 0, sizeof(double) * (size_t)m->n);
	for (int i = 0; i < 3; i++)
		r[3 + i] = a[i];
}

void imodel_cavity_rotation(const struct imodel *m, int g, const double a[3], double *r)
{
	imodel_block_rotation(m, a, r);
	r[6 + g] = a[0] * m->gyro[g].axis[0] + a[1] * m->gyro[g].axis[1] +
		   a[2] * m->gyro[g].axis[2];
}

/* The isolator-only 6x6 stiffness at c (real). */
static void isolator_k6(const struct imodel *m, double K6[6][6])
{
	memset(K6, 0, sizeof(double) * 36);
	for (int j = 0; j < m->niso; j++) {
		double blk[6][6];
		isolator_block(m, j, blk);
		for (int a = 0; a < 36; a++)
			K6[a / 6][a % 6] += blk[a / 6][a % 6];
	}
}

/* K_t,theta(P) = K_tt S(r) + K_t,theta, as 3x3. */
static void coupling_at(const double K6[6][6], const double r[3], double C[3][3])
{
	double S[3][3];

	skew(r, S);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			C[i][j] = K6[i][3 + j];
			for (int k = 0; k < 3; k++)
				C[i][j] += K6[i][k] * S[k][j];
		}
}

static double frob3(const double C[3][3])
{
	double s = 0;

	for (int i = 0; i < 9; i++)
		s += C[i / 3][i % 3] * C[i / 3][i % 3];
	return sqrt(s);
}

/* Point P where the coupling block is symmetric (least squares over the
 * antisymmetric part, which is linear in r). */
static void elastic_centre(const double K6[6][6], double r[3])
{
	double A0[3], L[3][3], C[3][3], e[3] = { 0, 0, 0 }, N[9], rhs[3];
	lapack_int ipiv[3];

	coupling_at(K6, e, C);
	A0[0] = C[1][2] - C[2][1], A0[1] = C[2][0] - C[0][2], A0[2] = C[0][1] - C[1][0];
	for (int k = 0; k < 3; k++) {
		double u[3] = { 0, 0, 0 };
		u[k] = 1;
		coupling_at(K6, u, C);
		L[0][k] = C[1][2] - C[2][1] - A0[0];
		L[1][k] = C[2][0] - C[0][2] - A0[1];
		L[2][k] = C[0][1] - C[1][0] - A0[2];
	}
	for (int i = 0; i < 3; i++) {
		rhs[i] = 0;
		for (int k = 0; k < 3; k++) {
			N[i * 3 + k] = 0;
			for (int l = 0; l < 3; l++)
				N[i * 3 + k] += L[l][i] * L[l][k];
			rhs[i] -= L[k][i] * A0[k];
		}
	}
	if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, 3, 1, N, 3, ipiv, rhs, 1))
		rhs[0] = rhs[1] = rhs[2] = NAN;
	memcpy(r, rhs, sizeof(rhs));
}

void imodel_decoupling(const struct imodel *m, struct imodel_decoupling *o)
{
	double K6[6][6], C[3][3], zero[3] = { 0, 0, 0 }, dmin;
	int n = m->n;

	memset(o, 0, sizeof(*o));
	isolator_k6(m, K6);
	elastic_centre(K6, o->elastic_centre);
	coupling_at(K6, zero, C);
	o->coupling_at_c = frob3(C);
	coupling_at(K6, o->elastic_centre, C);
	o->coupling_at_ec = frob3(C);
	for (int j = 0; j < m->niso; j++) {
		double r[3];
		sub3(m->iso[j].pos, m->c, r);
		for (int a = 0; a < 3; a++)
			o->eq24[a] += r[a];
		o->eq24[3] += r[0] * r[1];
		o->eq24[4] += r[0] * r[2];
		o->eq24[5] += r[1] * r[2];
	}
	o->locked_mass = m->M[0];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			o->locked_inertia[i][j] = m->M[(3 + i) * n + 3 + j];
	o->eq25[0] = -o->locked_inertia[0][1];
	o->eq25[1] = -o->locked_inertia[0][2];
	o->eq25[2] = -o->locked_inertia[1][2];
	dmin = fmin(o->locked_inertia[0][0],
		    fmin(o->locked_inertia[1][1], o->locked_inertia[2][2]));
	o->eq25_rel = fmax(fabs(o->eq25[0]), fmax(fabs(o->eq25[1]), fabs(o->eq25[2]))) / dmin;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * torquefit_test.c - dither-torque identification and model updating
 * (model/torqueid.h, model/modelfit.h) on shapes the model itself makes:
 * a "true" IMU (the paper's with other products of inertia and an offset
 * centre of mass), three known complex torques, the 24 accelerations
 * they give, seen through an unknown reference phase.  What this checks
 * is the solvers (exact recovery, bounds, errors, the rewritten file);
 * tests/model/t070-torque-fit.sh checks the same against measured
 * operating shapes of a run made by an independent numpy model.
 */
#include "../test.h"
#include "papermodel.h"
#include "../../model/imuresp.h"
#include "../../model/modelfit.h"

#include <complex.h>
#include <stdlib.h>

static const double complex true_T[3] = { 0.021 + 0.004 * I, -0.013 + 0.011 * I,
					  0.009 - 0.017 * I };

/* The true IMU: products (kg mm^2) and centroid offset (mm) changed. */
static void make_truth(struct imu_desc *t, const struct imu_desc *d)
{
	static const double P[3] = { 420, -950, 610 }, c[3] = { 2.5, -1.8, 3.1 };

	*t = *d;
	t->inertia[0][1] = t->inertia[1][0] = -P[0] * 1e-6;
	t->inertia[0][2] = t->inertia[2][0] = -P[1] * 1e-6;
	t->inertia[1][2] = t->inertia[2][1] = -P[2] * 1e-6;
	for (int k = 0; k < 3; k++)
		t->centroid[k] = c[k] * 1e-3;
}

/* The measured shapes of the true IMU at its in-system resonances (a
 * little detuned, as a dither loop is), each rotated by the phase of a
 * reference channel as an ODS reports them, every channel coherence 1. */
static int measure(const struct imu_desc *t, struct tqid_meas *ms, double complex *seen_T)
{
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m = imodel_create(t, 0, &err);
	double f[IMU_MAX_GYROS];
	int na = imr_n_accel(t);

	if (!m || imodel_dither_freqs(m, f, &err))
		return -1;
	memset(ms, 0, sizeof *ms);
	snprintf(ms->source, sizeof ms->source, "model-made shapes");
	ms->ng = t->n_gyros;
	for (int g = 0; g < t->n_gyros; g++) {
		struct tqid_gyro_meas *mg = &ms->g[g];
		double complex a[TQID_MAX_CH], ref;
		static tqid_rows_t R;
		mg->gyro = g;
		mg->f_Hz = f[g] + 0.3 * (g - 1);
		mg->n = na;
		for (int k = 0; k < na; k++)
			mg->chan[k] = k, mg->w[k] = 1;
		tqid_rows(m, t, R);
		if (tqid_frf(m, (const double(*)[IMODEL_MAX_DOF])R, mg, a, NULL, &err))
			return -1;
		ref = a[g + 2] * true_T[g]; /* some channel as the reference */
		ref /= cabs(ref);
		for (int k = 0; k < na; k++)
			mg->y[k] = a[k] * true_T[g] / ref;
		seen_T[g] = true_T[g] / ref;
	}
	imodel_destroy(m);
	return 0;
}

TEST(torque_of_the_true_model_is_exact)
{
	struct imu_desc d, t;
	struct imodel *m0 = paper_model(&d, 0), *m;
	struct dl_err err = DL_ERR_INIT;
	static struct tqid_meas ms;
	static struct tqid_result res;
	double complex seen[3];

	ASSERT(m0);
	make_truth(&t, &d);
	ASSERT(measure(&t, &ms, seen) == 0);
	m = imodel_create(&t, 0, &err);
	ASSERT(m);
	ASSERT_MSG(tqid_identify(m, &t, &ms, &res, &err) == 0, "%s", err.msg);
	for (int g = 0; g < 3; g++) {
		ASSERT_NEAR(cabs(res.g[g].torque - seen[g]) / cabs(seen[g]), 0, 1e-9);
		ASSERT(res.g[g].rel_dB < -150);
		ASSERT(!res.g[g].poor && !res.g[g].ill);
		ASSERT(res.g[g].dither_arcsec > 0);
	}
	/* the nominal model explains the same shapes worse, but not badly:
	 * the products move only the small coupled components */
	ASSERT(tqid_identify(m0, &d, &ms, &res, &err) == 0);
	for (int g = 0; g < 3; g++)
		ASSERT_MSG(res.g[g].rel_dB > -60 && res.g[g].rel_dB < -10, "gyro %d: %g dB", g,
			   res.g[g].rel_dB);
	imodel_destroy(m);
	imodel_destroy(m0);
	imu_release(&d);
}

TEST(bad_measurements_are_named)
{
	struct imu_desc d, t;
	struct imodel *m = paper_model(&d, 0);
	struct dl_err err = DL_ERR_INIT;
	static struct tqid_meas ms, bad;
	static struct tqid_result res;
	double complex seen[3];

	ASSERT(m);
	make_truth(&t, &d);
	ASSERT(measure(&t, &ms, seen) == 0);
	bad = ms;
	for (int k = 0; k < bad.g[1].n; k++)
		bad.g[1].w[k] = 0;
	ASSERT(tqid_identify(m, &d, &bad, &res, &err) == DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "coherence of every channel is 0"), "%s", err.msg);
	bad = ms;
	bad.g[2].f_Hz = 600;
	ASSERT(tqid_identify(m, &d, &bad, &res, &err) == DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "dithers at 600.000 Hz"), "%s", err.msg);
	bad = ms;
	bad.ng = 2;
	ASSERT(tqid_identify(m, &d, &bad, &res, &err) == DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "measures 2 gyros"), "%s", err.msg);
	imodel_destroy(m);
	imu_release(&d);
}

TEST(free_lists_and_bounds)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	struct dl_err err = DL_ERR_INIT;
	struct mfit_param p[MFIT_MAX_PARAMS];
	int np;

	ASSERT(m);
	np = mfit_parse_free(&d, "products,com,J2,pxy,f1,kiso", p, MFIT_MAX_PARAMS, &err);
	ASSERT_MSG(np == 9, "%d %s", np, err.msg);
	ASSERT(!strcmp(p[0].name, "pxy") && !strcmp(p[5].name, "cz") && !strcmp(p[6].name, "J2"));
	ASSERT_NEAR(p[0].x0, 109.0, 1e-9); /* Pxy of the file */
	ASSERT(mfit_parse_free(&d, "products,massx", p, MFIT_MAX_PARAMS, &err) == DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "unknown parameter 'massx'"), "%s", err.msg);
	ASSERT(mfit_parse_free(&d, "J4", p, MFIT_MAX_PARAMS, &err) == DL_EINVAL);
	np = mfit_parse_free(&d, "com", p, MFIT_MAX_PARAMS, &err);
	ASSERT(mfit_parse_bounds("com=-3:3", p, np, &err) == 0);
	ASSERT(p[2].lo == -3 && p[2].hi == 3);
	ASSERT(mfit_parse_bounds("pxy=-3:3", p, np, &err) == DL_EINVAL);
	ASSERT(mfit_parse_bounds("cx=3:-3", p, np, &err) == DL_EINVAL);
	imodel_destroy(m);
	imu_release(&d);
}

TEST(fit_recovers_products_and_offset)
{
	struct imu_desc d, t, back;
	struct imodel *m = paper_model(&d, 0);
	struct dl_err err = DL_ERR_INIT;
	static struct tqid_meas ms;
	struct mfit_param p[MFIT_MAX_PARAMS];
	struct mfit_options o;
	static struct mfit_result res;
	double complex seen[3];
	double want[6] = { 420, -950, 610, 2.5, -1.8, 3.1 };
	int np;

	ASSERT(m);
	make_truth(&t, &d);
	ASSERT(measure(&t, &ms, seen) == 0);
	np = mfit_parse_free(&d, "products,com", p, MFIT_MAX_PARAMS, &err);
	ASSERT(np == 6);
	mfit_options_defaults(&o);
	ASSERT_MSG(mfit_fit(&d, &ms, 1, p, np, &o, &res, &err) == 0, "%s", err.msg);
	for (int i = 0; i < np; i++)
		ASSERT_MSG(fabs(res.x[i] - want[i]) < 1e-3 * fabs(want[i]) + 1e-3,
			   "%s = %g, want %g", p[i].name, res.x[i], want[i]);
	ASSERT_MSG(res.residual_dB < res.residual0_dB - 60, "%g -> %g dB", res.residual0_dB,
		   res.residual_dB);
	ASSERT(res.rank == np && res.iterations > 0 && res.evaluations > res.iterations);
	/* the file written back reads as the fitted values */
	ASSERT(mfit_write(&d, p, np, res.x, test_path("fitted.imu"), "test header", false, &err) ==
	       0);
	memset(&back, 0, sizeof back);
	ASSERT_MSG(imu_load(&back, test_path("fitted.imu"), &err) == 0, "%s", err.msg);
	ASSERT_NEAR(-back.inertia[0][2] * 1e6, res.x[1], 1e-4);
	ASSERT_NEAR(back.centroid[2] * 1e3, res.x[5], 1e-6);
	ASSERT_NEAR(back.inertia[0][0], d.inertia[0][0], 1e-15);
	imu_release(&back);
	imodel_destroy(m);
	imu_release(&d);
}

TEST(fitted_gyro_and_isolator_keys_go_where_they_belong)
{
	struct imu_desc d, back;
	struct imodel *m = paper_model(&d, 0);
	struct dl_err err = DL_ERR_INIT;
	struct mfit_param p[MFIT_MAX_PARAMS];
	double x[MFIT_MAX_PARAMS];
	int np;

	ASSERT(m);
	np = mfit_parse_free(&d, "J2,f3,kiso", p, MFIT_MAX_PARAMS, &err);
	ASSERT(np == 3);
	x[0] = 600, x[1] = 668.5, x[2] = 1.25;
	ASSERT_MSG(mfit_write(&d, p, np, x, test_path("keys.imu"), "h", false, &err) == 0, "%s",
		   err.msg);
	memset(&back, 0, sizeof back);
	ASSERT_MSG(imu_load(&back, test_path("keys.imu"), &err) == 0, "%s", err.msg);
	/* J2 moved with its flexure held; gyro 1 keeps the [gyros] default */
	ASSERT_NEAR(back.gyro[1].J, 600e-6, 1e-12);
	ASSERT_REL(back.gyro[1].k_dither, d.gyro[1].k_dither, 1e-7);
	ASSERT_NEAR(back.gyro[0].J, d.gyro[0].J, 1e-15);
	ASSERT_NEAR(back.gyro[2].dither_Hz, 668.5, 1e-6);
	for (int j = 0; j < d.n_isolators; j++)
		ASSERT_REL(back.iso[j].k_axial, 1.25 * d.iso[j].k_axial, 1e-7);
	imu_release(&back);
	imodel_destroy(m);
	imu_release(&d);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * trim_test.c - trim masses: the [trim NAME] sections of an IMU file and
 * the block's mass properties with a mass installed, against a closed
 * form written out here (two point masses on a block whose tensor is
 * diagonal, the parallel-axis theorem by hand), and the optimizer's path
 * (imodel_set_trims: the reference point kept, the point mass's 6 x 6
 * added) against the model built from a file with the mass installed
 * (the centroid moved): the same accelerations at every point.
 */
#include "../test.h"
#include "../../model/designchange.h"
#include "../../model/imuresp.h"
#include "../../model/trim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A 4 kg block, diagonal tensor, centroid (10, 0, -5) mm, four
 * isolators, one gyro, two points, and two trim sites. */
static const char *block_text(double mass_a_g, char *buf, size_t n)
{
	snprintf(
		buf, n,
		"[imu]\nmass_kg = 4\ncentroid_mm = 10, 0, -5\n"
		"inertia_kg_mm2 = 20000, 0, 0,  0, 30000, 0,  0, 0, 40000\n"
		"includes_gyros = no\n"
		"[isolators]\naxis = 0, 0, 1\nk_axial_N_per_mm = 50\nk_radial_N_per_mm = 60\n"
		"loss_factor = 0.2\n"
		"[isolator 1]\nposition_mm = 80, 70, 50\n[isolator 2]\nposition_mm = -80, 70, -50\n"
		"[isolator 3]\nposition_mm = 80, -70, -50\n[isolator 4]\nposition_mm = -80, -70, 50\n"
		"[gyro 1]\naxis = 0, 0, 1\ndither_Hz = 500\nposition_mm = 0, 10, 0\n"
		"inertia_kg_mm2 = 400\nmass_kg = 0.3\nQ = 100\n"
		"[accel 1]\nposition_mm = 70, -60, 40\n[accel 2]\nposition_mm = -70, 60, -40\n"
		"[trim A]\nposition_mm = 60, 40, 30\nmass_range_g = 0, 200\nmass_g = %g\n"
		"[trim B]\nposition_mm = -50, -20, 45\nmass_range_g = 5, 100\n",
		mass_a_g);
	return buf;
}

static int parse(struct imu_desc *d, const char *text, struct dl_err *err)
{
	return imu_parse(d, text, strlen(text), "t.imu", err);
}

TEST(trim_sections_are_read_in_si)
{
	struct imu_desc d;
	struct dl_err err = DL_ERR_INIT;
	char buf[4096];

	ASSERT(parse(&d, block_text(150, buf, sizeof buf), &err) == 0);
	ASSERT(d.n_trims == 2);
	ASSERT_STR(d.trim[0].name, "A");
	ASSERT(fabs(d.trim[0].mass - 0.150) < 1e-15 && fabs(d.trim[0].mass_max - 0.2) < 1e-15);
	ASSERT(fabs(d.trim[1].pos[2] - 0.045) < 1e-15 && d.trim[1].mass == 0);
	ASSERT(fabs(d.trim[1].mass_min - 0.005) < 1e-15);
	ASSERT(imu_find_trim(&d, "B") == 1 && imu_find_trim(&d, "C") == -1);
	imu_release(&d);
}

TEST(parallel_axis_theorem_closed_form)
{
	struct imu_desc d;
	struct dl_err err = DL_ERR_INIT;
	struct trim_mass tm;
	char buf[4096];
	/* 150 g at A (60, 40, 30), 50 g at B (-50, -20, 45), mm */
	const double M = 4, ma = 0.15, mb = 0.05, c[3] = { 10, 0, -5 };
	const double pa[3] = { 60, 40, 30 }, pb[3] = { -50, -20, 45 };
	double tot = M + ma + mb, g[3],
	       Iref[3][3] = { { 20000, 0, 0 }, { 0, 30000, 0 }, { 0, 0, 40000 } };
	double mt[2] = { ma, mb };

	ASSERT(parse(&d, block_text(150, buf, sizeof buf), &err) == 0);
	trim_mass_properties(&d, mt, &tm);
	for (int a = 0; a < 3; a++)
		g[a] = (M * c[a] + ma * pa[a] + mb * pb[a]) / tot;
	/* about the new centroid G, in kg mm^2: I_block + M (|c-G|^2 E - (c-G)(c-G)^T)
	 * + sum m (|p-G|^2 E - (p-G)(p-G)^T), element by element */
	{
		const double *pts[3] = { c, pa, pb }, ms[3] = { M, ma, mb };
		for (int k = 0; k < 3; k++) {
			double r[3] = { pts[k][0] - g[0], pts[k][1] - g[1], pts[k][2] - g[2] };
			double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
			Iref[0][0] += ms[k] * (r2 - r[0] * r[0]);
			Iref[1][1] += ms[k] * (r2 - r[1] * r[1]);
			Iref[2][2] += ms[k] * (r2 - r[2] * r[2]);
			Iref[0][1] -= ms[k] * r[0] * r[1];
			Iref[0][2] -= ms[k] * r[0] * r[2];
			Iref[1][2] -= ms[k] * r[1] * r[2];
		}
		Iref[1][0] = Iref[0][1], Iref[2][0] = Iref[0][2], Iref[2][1] = Iref[1][2];
	}
	ASSERT(fabs(tm.mass - tot) < 1e-12);
	for (int a = 0; a < 3; a++)
		ASSERT(fabs(tm.centroid[a] * 1e3 - g[a]) < 1e-9);
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++)
			ASSERT(fabs(tm.inertia[a][b] * 1e6 - Iref[a][b]) < 1e-6);
	/* the products of inertia the masses add are not zero: what a trim
	 * mass is for (Pxy = -Iref[0][1]) */
	ASSERT(fabs(Iref[0][1]) > 100);
	/* with no mass (mt NULL: the file's, 150 g at A only) */
	trim_mass_properties(&d, NULL, &tm);
	ASSERT(fabs(tm.mass - (M + ma)) < 1e-12);
	imu_release(&d);
}

/* Accelerations at both points for the gyro's unit torque near 500 Hz. */
static void point_response(const struct imodel *m, const struct imu_desc *d, double f,
			   double complex *acc)
{
	double complex t2[IMU_MAX_GYROS][IMR_TABLE2];
	struct dl_err err = DL_ERR_INIT;

	ASSERT(imr_respond(m, d, 2 * M_PI * f, t2, acc, NULL, &err) == 0);
}

TEST(set_trims_equals_a_model_built_with_the_mass_installed)
{
	struct imu_desc d0, d1;
	struct dl_err err = DL_ERR_INIT;
	char buf[4096];
	double mt[2] = { 0.150, 0.080 };
	double complex a0[8], a1[8];
	double f0[1], f1[1];

	ASSERT(parse(&d0, block_text(0, buf, sizeof buf), &err) == 0);
	ASSERT(parse(&d1, block_text(150, buf, sizeof buf), &err) == 0);
	d1.trim[1].mass = 0.080;
	struct imodel *m0 = imodel_create(&d0, 0, &err), *m1 = imodel_create(&d1, 0, &err);
	ASSERT(m0 && m1);
	ASSERT(imodel_set_trims(m0, mt, &err) == 0);
	ASSERT(imodel_dither_freqs(m0, f0, &err) == 0 && imodel_dither_freqs(m1, f1, &err) == 0);
	ASSERT(fabs(f0[0] - f1[0]) < 1e-9 * f1[0]);
	point_response(m0, &d0, 505, a0);
	point_response(m1, &d1, 505, a1);
	for (int k = 0; k < 6; k++)
		ASSERT(cabs(a0[k] - a1[k]) <= 1e-9 * cabs(a1[k]) + 1e-18);
	/* and the mass does something: at least one point moves by > 1 % */
	{
		double complex b[8];
		struct imodel *mb = imodel_create(&d0, 0, &err);
		double worst = 0;
		point_response(mb, &d0, 505, b);
		for (int k = 0; k < 6; k++)
			worst = fmax(worst, cabs(b[k] - a1[k]) / cabs(a1[k]));
		ASSERT(worst > 0.01);
		imodel_destroy(mb);
	}
	imodel_destroy(m0);
	imodel_destroy(m1);
	imu_release(&d0);
	imu_release(&d1);
}

/* One line of `text` replaced: a bad trim section. */
static void expect_error(const char *from, const char *to, const char *want)
{
	struct imu_desc d;
	struct dl_err err = DL_ERR_INIT;
	char buf[4096], bad[4096], *p;

	block_text(0, buf, sizeof buf);
	p = strstr(buf, from);
	ASSERT(p);
	snprintf(bad, sizeof bad, "%.*s%s%s", (int)(p - buf), buf, to, p + strlen(from));
	ASSERT(parse(&d, bad, &err) == DL_EINVAL);
	if (!strstr(err.msg, want))
		fprintf(stderr, "# got: %s\n", err.msg);
	ASSERT(strstr(err.msg, want) != NULL);
	ASSERT(strchr(err.msg, '\n') == NULL);
	imu_release(&d);
}

TEST(bad_trim_sections_name_file_line_and_problem)
{
	expect_error("mass_range_g = 0, 200", "mass_range_g = 200, 10",
		     "t.imu:32: mass_range must be MIN, MAX with 0 <= MIN < MAX");
	expect_error("mass_range_g = 0, 200", "mass_range_g = -5, 10", "0 <= MIN < MAX");
	expect_error("mass_range_g = 0, 200", "mass_range_g = 0, 900",
		     "more than a tenth of the IMU's mass");
	expect_error("mass_range_g = 0, 200", "mass_range_g = 10", "needs 2 numbers");
	expect_error("mass_range_g = 0, 200\n", "", "missing mass_range_g");
	expect_error("mass_g = 0", "mass_g = 300", "neither 0 nor in the site's mass_range");
	expect_error("mass_g = 0", "colour = red", "t.imu:33: unknown key 'colour' in [trim A]");
	expect_error("position_mm = 60, 40, 30", "position_mm = 600, 40, 30",
		     "t.imu:31: trim site A: x = 600 mm is off the block");
	expect_error("[trim B]", "[trim A]", "given twice in [trim A]");
}

TEST(optimized_trim_mass_is_written_back)
{
	struct imu_desc d, od, back;
	struct dl_err err = DL_ERR_INIT;
	char buf[4096], path[64] = "/tmp/trim_test_XXXXXX";
	int fd = mkstemp(path);

	ASSERT(fd >= 0);
	close(fd);
	ASSERT(parse(&d, block_text(150, buf, sizeof buf), &err) == 0);
	od = d;
	od.trim[0].mass = 0.0425; /* its own mass line is replaced */
	od.trim[1].mass = 0.0300; /* a new line after the position */
	od.iso[2].k_axial *= 1.5, od.iso[2].k_radial *= 1.5, od.iso[2].k_radial2 *= 1.5;
	ASSERT(imu_write(&od, &d, path, "test", true, &err) == 0);
	ASSERT(imu_load(&back, path, &err) == 0);
	ASSERT(fabs(back.trim[0].mass - 0.0425) < 1e-9 && fabs(back.trim[1].mass - 0.03) < 1e-9);
	ASSERT(fabs(back.iso[2].k_axial - 75e3) < 1e-6 && fabs(back.iso[2].k_radial - 90e3) < 1e-6);
	ASSERT(fabs(back.iso[1].k_axial - 50e3) < 1e-6);
	imu_release(&back);
	remove(path);
	imu_release(&d);
}

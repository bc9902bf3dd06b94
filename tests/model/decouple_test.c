/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * decouple_test.c - the parts of model/decouple.h that lay results out
 * for people: Table 4's column order (the paper's, H_xry H_xrz H_yrx
 * H_yrz H_zrx H_zry, whatever order the IMU file lists its gyros in; by
 * gyro number for a skewed layout), the variables left on a bound, and
 * NLopt's algorithm names.  The numbers themselves are checked against
 * an independent model in t010-model-cli.sh.
 */
#include "../test.h"
#include "papermodel.h"
#include "../../model/decouple.h"

#include <stdio.h>
#include <stdlib.h>

static void column_names(const struct imodel *m, char *out, size_t n)
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], nc = dcp_peak_columns(m, pairs);
	size_t l = 0;

	out[0] = 0;
	for (int k = 0; k < nc; k++) {
		char name[32];

		dcp_peak_name(m, pairs[k][0], pairs[k][1], name, sizeof name);
		l += (size_t)snprintf(out + l, n - l, "%s%s", k ? " " : "", name);
	}
}

TEST(table4_columns_in_the_papers_order)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	char names[256];

	ASSERT(m);
	/* the file lists gyro 1 on y, 2 on x, 3 on z: the columns follow the
	 * axes, not the file */
	ASSERT(d.gyro[0].axis[1] == 1 && d.gyro[1].axis[0] == 1);
	column_names(m, names, sizeof names);
	ASSERT_STR(names, "H_xry H_xrz H_yrx H_yrz H_zrx H_zry");
	imodel_destroy(m);
	imu_release(&d);
}

/* The paper's IMU with its three gyros tilted off the global axes. */
static int write_skewed(const char *out)
{
	static const char *gyros =
		"[gyro 1]\naxis = 0.1, 1, 0.1\ndither_Hz = 490\nposition_mm = -10, 35, 15\n\n"
		"[gyro 2]\naxis = 1, 0.1, -0.1\ndither_Hz = 570\nposition_mm = 40, 0, 15\n\n"
		"[gyro 3]\naxis = -0.1, 0.1, 1\ndither_Hz = 670\nposition_mm = 5, -5, -35\n";
	char path[4096], *text = NULL, *cut;
	size_t len = 0;
	FILE *f, *o;

	snprintf(path, sizeof(path), "%s/testdata/paper-imu-before.imu", test_srcdir());
	if (!(f = fopen(path, "r")))
		return -1;
	text = calloc(1, 1 << 20);
	len = fread(text, 1, (1 << 20) - 1, f);
	fclose(f);
	text[len] = 0;
	if (!(cut = strstr(text, "[gyro 1]")) || !(o = fopen(out, "w"))) {
		free(text);
		return -1;
	}
	*cut = 0;
	fprintf(o, "%s%s", text, gyros);
	free(text);
	return fclose(o);
}

TEST(table4_columns_of_a_skewed_layout_by_gyro_number)
{
	const char *path = test_path("skew.imu");
	struct imu_desc d;
	struct imodel *m;
	struct dl_err err = DL_ERR_INIT;
	char names[256];

	ASSERT_INT(write_skewed(path), 0);
	ASSERT_MSG(imu_load(&d, path, &err) == 0, "%s", err.msg);
	m = imodel_create(&d, 0, &err);
	ASSERT_MSG(m, "%s", err.msg);
	column_names(m, names, sizeof names);
	ASSERT_STR(names, "H_g1r2 H_g1r3 H_g2r1 H_g2r3 H_g3r1 H_g3r2");
	imodel_destroy(m);
	imu_release(&d);
}

TEST(variables_on_their_bounds_are_named)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	struct dcp_var v[DCP_MAX_VARS];
	struct dl_err err = DL_ERR_INIT;
	double x[DCP_MAX_VARS];
	char list[512];
	int nv;

	ASSERT(m);
	nv = dcp_parse_free(&d, "x1-2", v, DCP_MAX_VARS, &err);
	ASSERT_INT(nv, 2);
	x[0] = v[0].lo;                 /* on the lower bound */
	x[1] = (v[1].lo + v[1].hi) / 2; /* inside */
	ASSERT_INT(dcp_on_bounds(&d, v, nv, x, list, sizeof list), 1);
	ASSERT_MSG(strstr(list, "x1 = ") && strstr(list, "(lower bound)"), "%s", list);
	x[1] = v[1].hi;
	ASSERT_INT(dcp_on_bounds(&d, v, nv, x, list, sizeof list), 2);
	ASSERT_MSG(strstr(list, ", x2 = ") && strstr(list, "(upper bound)"), "%s", list);
	x[0] = x[1] = (v[0].lo + v[0].hi) / 2;
	ASSERT_INT(dcp_on_bounds(&d, v, nv, x, list, sizeof list), 0);
	ASSERT_STR(list, "");
	imodel_destroy(m);
	imu_release(&d);
}

TEST(algorithm_names_are_nlopts)
{
	ASSERT_STR(dcp_algorithm_name(DCP_CRS2), "GN_CRS2_LM");
	ASSERT_STR(dcp_algorithm_name(DCP_ISRES), "GN_ISRES");
	ASSERT_STR(dcp_algorithm_name(DCP_ESCH), "GN_ESCH");
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * uff_test.c - UFF 58/58b files written by formats/uff.c are read back by
 * an independent parser of the documented record layout
 * (tests/formats/uff58_parse.py, run with $PYTHON): a real autospectrum,
 * a complex FRF (the model's export) and uneven-abscissa functions, in
 * ASCII and binary.
 */
#include "../test.h"
#include "../../formats/uff.h"

#include <stdlib.h>

#define N 37

static double re[N], im[N], xs[N];

static void fill(void)
{
	for (int i = 0; i < N; i++) {
		re[i] = sin(0.3 * i) * pow(10, i % 7 - 3);
		im[i] = -cos(0.7 * i) / (1 + i);
		xs[i] = 0.5 * i * i + 1;
	}
	re[5] = 1e-200; /* written as 0 */
	re[6] = 0;
}

static void json_array(FILE *f, const char *key, const double *v, bool flush)
{
	fprintf(f, ", \"%s\": [", key);
	for (int i = 0; i < N; i++)
		fprintf(f, "%s%.17g", i ? ", " : "", flush && fabs(v[i]) < 1e-99 ? 0.0 : v[i]);
	fputc(']', f);
}

/* Writes the four functions and their expectation. */
static int write_case(const char *uff, const char *json, enum uff_encoding enc)
{
	struct uff_header h = { "ditherlab test", "uff_test", "ditherlab " DITHERLAB_VERSION };
	struct dl_err err = DL_ERR_INIT;
	struct uff_writer *w = uff_create(uff, enc, &h, true, &err);
	struct uff58 r;
	FILE *f = fopen(json, "w");

	if (!w || !f)
		return -1;
	fputs("{\"functions\": [\n", f);
	/* 1: autospectrum, peak amplitude, point 3 +Y */
	uff58_init(&r);
	r.id[0] = "autospectrum 3y peak";
	r.func_type = UFF_FT_AUTOSPECTRUM;
	r.rsp_entity = "IMU";
	r.rsp_node = 3;
	r.rsp_dir = 2;
	r.n = N;
	r.x_min = 0;
	r.dx = 0.5;
	r.abscissa = (struct uff58_axis){ UFF_SDT_FREQUENCY, 0, 0, 0, "Frequency", "Hz" };
	r.ordinate = (struct uff58_axis){ UFF_SDT_ACCELERATION, 1, 0, 0, "Acceleration", "m/s^2" };
	r.re = re;
	if (uff58_write(w, &r, &err))
		return -1;
	fprintf(f,
		"{\"func_type\": 2, \"rsp_node\": 3, \"rsp_dir\": 2, \"rsp_entity\": \"IMU\", \"n\": %d, \"ord_type\": 4, \"even\": 1, \"id1\": \"autospectrum 3y peak\", \"ordinate\": {\"data_type\": 12, \"length_exp\": 1, \"units\": \"m/s^2\"}, \"abscissa\": {\"data_type\": 18, \"units\": \"Hz\"}",
		N);
	json_array(f, "re", re, true);
	fputs("},\n", f);
	/* 2: complex accelerance FRF, response 8 -Z over reference 1 +X */
	r.id[0] = "FRF 8-Z/1+X";
	r.func_type = UFF_FT_FRF;
	r.complex_data = true;
	r.rsp_node = 8;
	r.rsp_dir = -3;
	r.ref_entity = "IMU";
	r.ref_node = 1;
	r.ref_dir = 1;
	r.denominator = (struct uff58_axis){ UFF_SDT_FORCE, 0, 1, 0, "Force", "N" };
	r.im = im;
	if (uff58_write(w, &r, &err))
		return -1;
	fprintf(f,
		"{\"func_type\": 4, \"rsp_node\": 8, \"rsp_dir\": -3, \"ref_node\": 1, \"ref_dir\": 1, \"ref_entity\": \"IMU\", \"n\": %d, \"ord_type\": 6, \"even\": 1, \"denominator\": {\"data_type\": 13, \"force_exp\": 1}",
		N);
	json_array(f, "re", re, true);
	json_array(f, "im", im, true);
	fputs("},\n", f);
	/* 3: the same, uneven abscissa */
	r.x = xs;
	if (uff58_write(w, &r, &err))
		return -1;
	fprintf(f, "{\"func_type\": 4, \"n\": %d, \"ord_type\": 6, \"even\": 0", N);
	json_array(f, "x", xs, false);
	json_array(f, "re", re, true);
	json_array(f, "im", im, true);
	fputs("},\n", f);
	/* 4: real, uneven */
	r.complex_data = false;
	r.func_type = UFF_FT_PSD;
	if (uff58_write(w, &r, &err))
		return -1;
	fprintf(f, "{\"func_type\": 9, \"n\": %d, \"ord_type\": 4, \"even\": 0", N);
	json_array(f, "x", xs, false);
	json_array(f, "re", re, true);
	fputs("}\n]}\n", f);
	fclose(f);
	return uff_close(w, &err);
}

static int run_parser(const char *uff, const char *json)
{
	char cmd[4096];
	const char *py = getenv("PYTHON");

	snprintf(cmd, sizeof(cmd), "%s %s/tests/formats/uff58_parse.py %s %s",
		 py ? py : "/usr/bin/python3", test_srcdir(), uff, json);
	return system(cmd);
}

TEST(ascii_uff58_reads_back_with_independent_parser)
{
	const char *u = test_path("a.uff"), *j = test_path("a.json");

	fill();
	ASSERT(write_case(u, j, UFF_ASCII) == 0);
	ASSERT(run_parser(u, j) == 0);
}

TEST(binary_uff58b_reads_back_with_independent_parser)
{
	const char *u = test_path("b.uff"), *j = test_path("b.json");

	fill();
	ASSERT(write_case(u, j, UFF_BINARY) == 0);
	ASSERT(run_parser(u, j) == 0);
}

TEST(uff_refuses_empty_functions_and_existing_files)
{
	struct dl_err err = DL_ERR_INIT;
	const char *u = test_path("c.uff");
	struct uff_writer *w = uff_create(u, UFF_ASCII, NULL, false, &err);
	struct uff58 r;

	ASSERT(w != NULL);
	uff58_init(&r);
	ASSERT(uff58_write(w, &r, &err) == DL_EINVAL);
	ASSERT(uff_close(w, &err) == 0);
	ASSERT(uff_create(u, UFF_ASCII, NULL, false, &err) == NULL);
	ASSERT_INT(err.code, DL_EEXIST);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * modeltab_test.c - the IMU model's tables (report/modeltab.h): Table 4's
 * text and JSON in the paper's column order (each value under its own
 * name, not under its neighbour's), the FRF grid labels (the digits the
 * grid needs, trailing zeros dropped), the FRF CSV's shape, the modes
 * tables' columns, and DL_EIO on a stream that cannot be written.  The
 * numbers are checked against an independent model in t010-model-cli.sh.
 */
#include "../test.h"
#include "../model/papermodel.h"
#include "../../report/modeltab.h"
#include "../../model/imuresp.h"
#include "../../formats/provenance.h"

#include <stdio.h>
#include <stdlib.h>

/* pk[i][j] = 10 i + j: each cell tells where it came from. */
static void tagged(double pk[IMU_MAX_GYROS][IMU_MAX_GYROS])
{
	for (int i = 0; i < IMU_MAX_GYROS; i++)
		for (int j = 0; j < IMU_MAX_GYROS; j++)
			pk[i][j] = -(10 * i + j);
}

TEST(table4_text_in_the_papers_column_order)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	double pk[IMU_MAX_GYROS][IMU_MAX_GYROS], z[IMU_MAX_GYROS][IMU_MAX_GYROS] = { { 0 } };
	char *buf = NULL, want[256];
	size_t len = 0;
	FILE *f;

	ASSERT(m);
	tagged(pk);
	f = open_memstream(&buf, &len);
	ASSERT_INT(modeltab_table4_header(f, m), 0);
	ASSERT_INT(modeltab_table4_row(f, m, "before", pk), 0);
	ASSERT_INT(modeltab_table4_change(f, m, z, pk), 0);
	fclose(f);
	snprintf(want, sizeof want, "%-34s %8s %8s %8s %8s %8s %8s\n",
		 "coupled response peaks (dB)", "H_xry", "H_xrz", "H_yrx", "H_yrz", "H_zrx",
		 "H_zry");
	ASSERT_MSG(!strncmp(buf, want, strlen(want)), "%s", buf);
	/* gyro 1 is on y, gyro 2 on x, gyro 3 on z: H_xry = pk[1][0],
	 * H_zrx = pk[2][1], ... */
	snprintf(want, sizeof want, "%-34s %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f\n", "before", -10.0,
		 -12.0, -1.0, -2.0, -21.0, -20.0);
	ASSERT_MSG(strstr(buf, want), "%s", buf);
	snprintf(want, sizeof want, "%-34s %+8.2f %+8.2f %+8.2f %+8.2f %+8.2f %+8.2f\n",
		 "  change (dB)", -10.0, -12.0, -1.0, -2.0, -21.0, -20.0);
	ASSERT_MSG(strstr(buf, want), "%s", buf);
	free(buf);
	imodel_destroy(m);
	imu_release(&d);
}

TEST(table4_json_in_the_same_order)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	double pk[IMU_MAX_GYROS][IMU_MAX_GYROS], fr[IMU_MAX_GYROS] = { 490, 570, 670 };
	char *buf = NULL;
	size_t len = 0;
	FILE *f;
	struct provenance prov = { .command_line = "ditherlab model peaks x",
				   .source_kind = "model" };

	ASSERT(m);
	tagged(pk);
	prov_add_source(&prov, "x", "");
	f = open_memstream(&buf, &len);
	ASSERT_INT(modeltab_peaks_json_begin(f, m, &prov), 0);
	ASSERT_INT(modeltab_peaks_json_file(f, &d, m, pk, fr, 1.5, true), 0);
	ASSERT_INT(modeltab_peaks_json_end(f), 0);
	fclose(f);
	ASSERT_MSG(strstr(buf,
			  "\"coupled_peaks_dB\": {\"H_xry\": -10.0000, \"H_xrz\": -12.0000, "
			  "\"H_yrx\": -1.0000, \"H_yrz\": -2.0000, \"H_zrx\": -21.0000, "
			  "\"H_zry\": -20.0000}"),
		   "%s", buf);
	ASSERT_MSG(strstr(buf,
			  "\"direct_peaks_dB\": {\"1\": 0.0000, \"2\": -11.0000, \"3\": -22.0000}"),
		   "%s", buf);
	ASSERT_MSG(strstr(buf, "\"objective_eq28\": 1.5}\n  ]\n}\n"), "%s", buf);
	/* the one provenance shape (formats/provenance.md) */
	ASSERT_MSG(
		strstr(buf,
		       "\"command_line\": \"ditherlab model peaks x\", \"source_kind\": \"model\", "
		       "\"source_file\": [\"x\"], \"source_sha256\": [\"\"]}"),
		"%s", buf);
	free(buf);
	imodel_destroy(m);
	imu_release(&d);
}

TEST(grid_labels_carry_the_digits_the_grid_needs)
{
	struct modeltab_grid g;
	char b[64];

	modeltab_grid_init(&g, 0, 800, 0.5);
	ASSERT_INT(g.n, 1601);
	ASSERT_STR(modeltab_grid_label(&g, 0, b, sizeof b), "0");
	ASSERT_STR(modeltab_grid_label(&g, 1, b, sizeof b), "0.5");
	ASSERT_STR(modeltab_grid_label(&g, 1600, b, sizeof b), "800");
	modeltab_grid_init(&g, 493.8203, 493.8205, 1e-4);
	ASSERT_INT(g.n, 3);
	ASSERT_STR(modeltab_grid_label(&g, 0, b, sizeof b), "493.8203");
	ASSERT_STR(modeltab_grid_label(&g, 1, b, sizeof b), "493.8204");
	ASSERT_STR(modeltab_grid_label(&g, 2, b, sizeof b), "493.8205");
	modeltab_grid_init(&g, 10, 10, 1);
	ASSERT_INT(g.n, 1);
}

TEST(frf_csv_has_a_column_pair_per_excitation_and_response)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	struct dl_err err = DL_ERR_INIT;
	struct modeltab_grid g;
	double complex *H;
	char *buf = NULL, *line;
	size_t len = 0;
	int nr, lines = 0, commas = 0;
	FILE *f;

	ASSERT(m);
	modeltab_grid_init(&g, 480, 481, 0.5);
	H = imr_sweep(m, &d, g.fmin, g.step, g.n, NULL, NULL, &err);
	ASSERT_MSG(H, "%s", err.msg);
	nr = IMR_TABLE2 + imr_n_accel(&d);
	f = open_memstream(&buf, &len);
	ASSERT_INT(modeltab_frf_csv(f, &d, m, &g, H, "cmd"), 0);
	fclose(f);
	ASSERT_MSG(!strncmp(buf, "# ditherlab " DITHERLAB_VERSION " model frf; command: cmd\n", 30),
		   "%s", buf);
	line = strstr(buf, "\nf_Hz,");
	ASSERT(line);
	for (char *p = line + 1; *p && *p != '\n'; p++)
		commas += *p == ',';
	ASSERT_INT(commas, 2 * d.n_gyros * nr);
	for (char *p = line + 1; *p; p++)
		lines += *p == '\n';
	ASSERT_INT(lines, 1 + g.n);
	ASSERT(strstr(buf, "\n480.5,"));
	free(buf);
	free(H);
	imodel_destroy(m);
	imu_release(&d);
}

TEST(modes_tables_and_write_errors)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	struct imodel_modes md;
	struct imodel_decoupling dc;
	struct dl_err err = DL_ERR_INIT;
	char *buf = NULL;
	size_t len = 0;
	FILE *f;

	ASSERT(m);
	ASSERT_INT(imodel_modes(m, &md, &err), 0);
	imodel_decoupling(m, &dc);
	f = open_memstream(&buf, &len);
	ASSERT_INT(modeltab_modes_tables(f, RESTAB_CSV, &d, m, &md, &dc, "cmd"), 0);
	fclose(f);
	ASSERT_MSG(strstr(buf, "\nmode,f_Hz,dominant,ked_percent_"), "%s", buf);
	ASSERT(strstr(buf, "\ngyro,fixed_base_Hz,in_system_Hz,mode,decoupling_rate_percent\n"));
	ASSERT(strstr(buf, "\nquantity,value,unit\n"));
	free(buf);
	/* a full disk: every writer says so */
	f = fopen("/dev/full", "w");
	ASSERT(f);
	setvbuf(f, NULL, _IONBF, 0);
	ASSERT_INT(modeltab_modes_text(f, &d, m, &md, &dc), DL_EIO);
	ASSERT_INT(modeltab_table4_header(f, m), DL_EIO);
	fclose(f);
	imodel_destroy(m);
	imu_release(&d);
}

TEST(optimize_header_names_the_algorithm_and_seed)
{
	struct imu_desc d = { 0 };
	struct dcp_options o;
	struct dcp_result res = { 0 };
	char buf[1024];

	dl_strlcpy(d.path, "x.imu", sizeof d.path);
	dcp_options_defaults(&o);
	o.global = DCP_ISRES;
	o.seed = 7;
	res.F0 = 2, res.F = 1, res.evals_global = 10, res.evals_local = 5;
	modeltab_optimize_header(buf, sizeof buf, &d, &o, &res, "ditherlab model optimize");
	ASSERT_MSG(strstr(buf, "NLopt GN_ISRES (10 evaluations) + BOBYQA (5), seed 7\n"), "%s",
		   buf);
	ASSERT(strstr(buf, ": 2 -> 1\n"));
}

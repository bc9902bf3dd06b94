/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * chantab_test.c - the channel-table reader: the paper's example table,
 * conversion factors against the closed form, and errors that name lines.
 */
#include "../test.h"
#include "../../formats/chantab.h"

#include <stdio.h>
#include <string.h>

static int parse(struct chantab *t, const char *text, struct dl_err *err)
{
	return cht_parse(t, text, strlen(text), "t.channels", err);
}

TEST(paper_example_table)
{
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	char path[512];

	snprintf(path, sizeof(path), "%s/testdata/paper-imu.channels", test_srcdir());
	ASSERT_MSG(cht_load(&t, path, &err) == 0, "%s", err.msg);
	ASSERT_INT(t.n_points, 8);
	ASSERT_INT(t.n_channels, 24);
	ASSERT_INT(t.n_gyros, 3);
	ASSERT_NEAR(t.sample_rate_Hz, 2048, 0);
	/* Table 8 follows from the gyro axes: x -> 570, y -> 490, z -> 670 */
	ASSERT_NEAR(t.gyro[cht_gyro_on_axis(&t, 'x')].dither_Hz, 570, 0);
	ASSERT_NEAR(t.gyro[cht_gyro_on_axis(&t, 'y')].dither_Hz, 490, 0);
	ASSERT_NEAR(t.gyro[cht_gyro_on_axis(&t, 'z')].dither_Hz, 670, 0);
	ASSERT_INT(cht_find_channel(&t, "5y"), 13);
	ASSERT_STR(t.ch[13].signal, "ACC5_Y");
	ASSERT_STR(t.gyro[2].signal, "RLG3_ANGLE");
	/* 1 V full scale over 2^23 counts at 10 mV/g: */
	ASSERT_REL(t.ch[0].conversion, 1.0 / 8388608.0 / 0.010 * 9.80665, 1e-15);
	for (int i = 0; i < 24; i++)
		ASSERT_NEAR(fabs(t.ch[i].position_mm[0]), 75, 0);
	cht_release(&t);
}

TEST(per_axis_overrides)
{
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	const char *text =
		"[daq]\nsample_rate_Hz = 4096\nfull_scale_V = 5\n"
		"[point 1]\nsensitivity_mV_per_g = 100\ny_sensitivity_mV_per_g = 98.5\n"
		"z_sign = -1\nx_signal = MY_X\nx_offset_m_per_s2 = 0.25\n"
		"[gyro 1]\naxis = Z\ndither_Hz = 600\nscale_arcsec_per_count = 1.5\n";

	ASSERT_MSG(parse(&t, text, &err) == 0, "%s", err.msg);
	ASSERT_INT(t.n_channels, 3);
	ASSERT_REL(t.ch[0].conversion, 5.0 / 8388608 / 0.100 * 9.80665, 1e-15);
	ASSERT_REL(t.ch[1].conversion, 5.0 / 8388608 / 0.0985 * 9.80665, 1e-15);
	ASSERT_REL(t.ch[2].conversion, -5.0 / 8388608 / 0.100 * 9.80665, 1e-15);
	ASSERT_STR(t.ch[0].signal, "MY_X");
	ASSERT_NEAR(t.ch[0].offset, 0.25, 0);
	ASSERT(t.gyro[0].axis == 'z');
	ASSERT_NEAR(t.gyro[0].scale_arcsec_per_count, 1.5, 0);
	cht_release(&t);
}

/* Each bad table must fail with a message naming the right line: a key's
 * own, or for what is wrong with a whole section, its header's. */
static void expect_error(const char *text, const char *want)
{
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	int rc = parse(&t, text, &err);
	cht_release(&t);
	ASSERT_MSG(rc < 0, "accepted a bad table; wanted '%s'", want);
	ASSERT_MSG(strstr(err.msg, want) != NULL, "message '%s' lacks '%s'", err.msg, want);
}

TEST(errors_name_the_line)
{
	expect_error("[daq]\nsample_rate_Hz = fast\n",
		     "t.channels:2: [daq] sample_rate_Hz: 'fast' is not a number");
	expect_error("[daq]\nsample_rate_Hz = 2048\n[point 1]\ncolour = red\n",
		     "t.channels:4: [point]: unknown key 'colour'");
	expect_error("[daq]\nsample_rate_Hz = 2048\n[point 1]\nserial=a\n[point 3]\nserial=b\n",
		     "t.channels:5: [point 2] is missing");
	expect_error("[daq]\nsample_rate_Hz = 2048\n[point 1]\n[gyro 1]\naxis = w\n",
		     "t.channels:5: axis: 'w' must be x, y or z");
	expect_error(
		"[daq]\nsample_rate_Hz = 2048\n[point 1]\nserial=a\n[gyro 1]\ndither_Hz = 490\n",
		"t.channels:5: [gyro 1] has no axis");
	expect_error("[daq]\nsample_rate_Hz=1\n[point 1]\nx_signal = S\ny_signal = S\n",
		     "channel 1y uses signal S, already used by channel 1x");
	expect_error("[daq]\nsample_rate_Hz = 2048\nthis is not ini\n",
		     "t.channels:3: syntax error");
	expect_error("[point 1]\nserial = a\n", "sample_rate_Hz is missing");
	expect_error("[daq]\nsample_rate_Hz = 2048\n", "no [point N] sections");
	expect_error("[daq]\nsample_rate_Hz = 2048\n[point 1]\nposition_mm = 1, 2\n",
		     "t.channels:4: position_mm: '1, 2' is not three numbers");
	expect_error("[daq]\nsample_rate_Hz = 2048\n[point 1]\nx_sign = 2\n",
		     "t.channels:4: x_sign: '2' must be +1 or -1");
	expect_error("[daq]\nsample_rate_Hz = 2048\n[point 99]\nserial = a\n",
		     "point number must be 1..64");
	expect_error("[bogus]\nk = v\n", "t.channels:1: unknown section [bogus]");
	expect_error("[daq]\nsample_rate_Hz = 2048\n[point 1\nserial = a\n",
		     "t.channels:3: syntax error");
}

TEST(missing_file)
{
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	ASSERT(cht_load(&t, "/nonexistent/x.channels", &err) == DL_EIO);
	ASSERT(strstr(err.msg, "/nonexistent/x.channels: cannot open") != NULL);
	cht_release(&t);
}

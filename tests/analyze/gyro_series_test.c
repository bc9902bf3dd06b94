/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyro_series_test.c - gyro series from text and .npy: header and column
 * selection, unit conversions (1 arcsec/s = 1 deg/h), missing values kept
 * as NAN and counted.  The parsers themselves are tested in
 * tests/formats/gyrotext_test.c and npy_test.c.
 */
#include "../test.h"
#include "../../analyze/gyroseries.h"
#include "../formats/npymake.h"

#include <stdlib.h>

static int parse(const char *text, const struct gyroseries_opts *o, struct gyro_series **s, int *n,
		 struct dl_err *err)
{
	return gyroseries_parse_text(text, strlen(text), "x.csv", o, s, n, err);
}

TEST(csv_header_time_column_and_gaps)
{
	struct gyro_series *s;
	int n;
	struct dl_err err = DL_ERR_INIT;
	struct gyroseries_opts o = { .rate_Hz = 2 };

	ASSERT_INT(parse("time_s,g1,\"g 2\"\n0,1,2\n0.5,,4\n1,NA,-\n", &o, &s, &n, &err), 0);
	ASSERT_INT(n, 2);
	ASSERT_STR(s[0].name, "g1");
	ASSERT_STR(s[1].name, "g 2");
	ASSERT_NEAR(s[0].tau0, 0.5, 0);
	ASSERT(isnan(s[0].rate[1]) && isnan(s[0].rate[2]) && isnan(s[1].rate[2]));
	ASSERT_NEAR(s[1].rate[1], 4, 0);
	gyroseries_destroy(s, n);
	o.column = "g 2";
	ASSERT_INT(parse("time_s,g1,\"g 2\"\n0,1,2\n", &o, &s, &n, &err), 0);
	ASSERT_INT(n, 1);
	ASSERT_NEAR(s[0].rate[0], 2, 0);
	gyroseries_destroy(s, n);
	o.column = "1"; /* by number: even the time column */
	ASSERT_INT(parse("t;g1\n7;1\n", &o, &s, &n, &err), 0);
	ASSERT_NEAR(s[0].rate[0], 7, 0);
	gyroseries_destroy(s, n);
	o.column = "g9";
	ASSERT_INT(parse("t,g1\n7,1\n", &o, &s, &n, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "no column 'g9'"));
}

TEST(series_from_one_column)
{
	struct gyro_series *s;
	int n;
	struct dl_err err = DL_ERR_INIT;

	ASSERT_INT(parse("# comment\n10.5\n\n11\r\nnan\n-2e-3\n", NULL, &s, &n, &err), 0);
	ASSERT_INT(n, 1);
	ASSERT_INT(s[0].n, 4);
	ASSERT_STR(s[0].name, "col1");
	ASSERT_STR(s[0].source, "x.csv");
	ASSERT(isnan(s[0].rate[2]));
	ASSERT_INT(s[0].n_missing, 1);
	ASSERT_NEAR(s[0].tau0, 1, 0);
	gyroseries_destroy(s, n);
	ASSERT_INT(parse("g1\n", NULL, &s, &n, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "no data lines"));
	ASSERT_INT(parse("1\n2\n1.5x\n", NULL, &s, &n, &err), DL_EINVAL);
	ASSERT_STR(err.msg, "x.csv:3: column 1: '1.5x' is not a number");
	ASSERT_INT(gyroseries_load("/nonexistent/x.csv", NULL, &s, &n, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "/nonexistent/x.csv: No such file"));
}

TEST(unit_conversions)
{
	struct gyro_series *s;
	int n;
	struct dl_err err = DL_ERR_INIT;
	struct gyroseries_opts o = { .rate_Hz = 10, .units = GS_DEG_S };

	ASSERT_INT(parse("0.001\n", &o, &s, &n, &err), 0);
	ASSERT_REL(s[0].rate[0], 3.6, 1e-15); /* 0.001 deg/s = 3.6 deg/h */
	gyroseries_destroy(s, n);
	o.units = GS_ARCSEC; /* 0.5 arcsec per 0.1 s */
	ASSERT_INT(parse("0.5\n", &o, &s, &n, &err), 0);
	ASSERT_REL(s[0].rate[0], 5.0, 1e-15);
	gyroseries_destroy(s, n);
	o.units = GS_COUNTS;
	ASSERT_INT(parse("3\n", &o, &s, &n, &err), DL_EUSAGE);
	ASSERT(strstr(err.msg, "counts need a scale"));
	o.scale = 1.0 / 8; /* 1/8 arcsec per count */
	ASSERT_INT(parse("3\n", &o, &s, &n, &err), 0);
	ASSERT_REL(s[0].rate[0], 3.75, 1e-15);
	gyroseries_destroy(s, n);
	ASSERT_INT(gyroseries_units_parse("deg/h"), GS_DEG_H);
	ASSERT_INT(gyroseries_units_parse("rad/s"), -1);
}

TEST(npy_arrays)
{
	unsigned char buf[512];
	double d[6] = { 1, 2, NAN, 4, 5, 6 };
	int32_t c[2] = { 7, -8 };
	struct gyro_series *s;
	int n;
	struct dl_err err = DL_ERR_INIT;
	struct gyroseries_opts o = { .units = GS_COUNTS, .scale = 2 };
	size_t len = make_npy(buf, "<f8", 3, 2, d, sizeof d);

	ASSERT_INT(gyroseries_parse_npy(buf, len, "a.npy", NULL, &s, &n, &err), 0);
	ASSERT_INT(n, 2);
	ASSERT_INT(s[0].n, 3);
	ASSERT_NEAR(s[0].rate[2], 5, 0);
	ASSERT(isnan(s[0].rate[1]));
	ASSERT_INT(s[0].n_missing, 1);
	ASSERT_NEAR(s[1].rate[2], 6, 0);
	gyroseries_destroy(s, n);
	len = make_npy(buf, "<i4", 2, 1, c, sizeof c);
	ASSERT_INT(gyroseries_parse_npy(buf, len, "c.npy", &o, &s, &n, &err), 0);
	ASSERT_NEAR(s[0].rate[1], -16, 0);
	ASSERT_INT(s[0].n_missing, 0);
	gyroseries_destroy(s, n);
	o.column = "1";
	ASSERT_INT(gyroseries_parse_npy(buf, len, "c.npy", &o, &s, &n, &err), DL_EUSAGE);
	ASSERT(strstr(err.msg, "--column applies to text files"));
	d[3] = INFINITY;
	len = make_npy(buf, "<f8", 3, 2, d, sizeof d);
	ASSERT_INT(gyroseries_parse_npy(buf, len, "a.npy", NULL, &s, &n, &err), DL_EINVAL);
	ASSERT_STR(err.msg, "a.npy: row 1 column 2 is infinite");
}

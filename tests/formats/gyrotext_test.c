/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyrotext_test.c - the text parser of gyro series (formats/gyrotext.h):
 * delimiters, headers, missing values, and the errors that name the line.
 */
#include "../test.h"
#include "../../formats/gyrotext.h"

#include <math.h>
#include <string.h>

static int parse(const char *text, struct gyrotext *t, struct dl_err *err)
{
	return gyrotext_parse(text, strlen(text), "x.csv", t, err);
}

TEST(one_value_per_line)
{
	struct gyrotext t;
	struct dl_err err = DL_ERR_INIT;

	ASSERT_INT(parse("# comment\n10.5\n\n11\r\nnan\n-2e-3\n", &t, &err), 0);
	ASSERT_INT(t.ncols, 1);
	ASSERT(!t.header);
	ASSERT_INT(t.n, 4);
	ASSERT_STR(t.names[0], "col1");
	ASSERT_NEAR(t.col[0][0], 10.5, 0);
	ASSERT_NEAR(t.col[0][1], 11, 0);
	ASSERT(isnan(t.col[0][2]));
	ASSERT_NEAR(t.col[0][3], -2e-3, 0);
	gyrotext_release(&t);
}

TEST(header_quotes_and_missing_fields)
{
	struct gyrotext t;
	struct dl_err err = DL_ERR_INIT;

	ASSERT_INT(parse("time_s,g1,\"g 2\"\n0,1,2\n0.5,,4\n1,NA,-\n", &t, &err), 0);
	ASSERT(t.header);
	ASSERT_INT(t.ncols, 3);
	ASSERT_STR(t.names[0], "time_s");
	ASSERT_STR(t.names[2], "g 2");
	ASSERT_INT(t.n, 3);
	ASSERT(isnan(t.col[1][1]) && isnan(t.col[1][2]) && isnan(t.col[2][2]));
	ASSERT_NEAR(t.col[2][1], 4, 0);
	gyrotext_release(&t);
	ASSERT_INT(parse("a\tb\n1\t\n", &t, &err), 0); /* TSV: empty last field */
	ASSERT(isnan(t.col[1][0]));
	gyrotext_release(&t);
}

TEST(whitespace_columns_without_header)
{
	struct gyrotext t;
	struct dl_err err = DL_ERR_INIT;

	ASSERT_INT(parse("  1  2\t3\n4 5 6\n", &t, &err), 0);
	ASSERT_INT(t.ncols, 3);
	ASSERT_INT(t.n, 2);
	ASSERT_NEAR(t.col[2][1], 6, 0);
	gyrotext_release(&t);
}

TEST(bad_text_names_the_line)
{
	struct gyrotext t;
	struct dl_err err = DL_ERR_INIT;

	ASSERT_INT(parse("g1,g2\n1,2\n3\n", &t, &err), DL_EINVAL);
	ASSERT_STR(err.msg, "x.csv:3: 1 fields, the file has 2 columns");
	gyrotext_release(&t);
	ASSERT_INT(parse("1\n2\n1.5x\n", &t, &err), DL_EINVAL);
	ASSERT_STR(err.msg, "x.csv:3: column 1: '1.5x' is not a number");
	gyrotext_release(&t);
	ASSERT_INT(parse("1\ninf\n", &t, &err), DL_EINVAL);
	gyrotext_release(&t);
	ASSERT_INT(parse("# only a comment\n", &t, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "no data lines"));
	ASSERT_INT(gyrotext_parse("1\n\0002\n", 5, "x.csv", &t, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "x.csv:2: NUL byte"));
	gyrotext_release(&t);
	ASSERT_INT(parse("1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,"
			 "1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1\n",
			 &t, &err),
		   DL_EINVAL);
	ASSERT_STR(err.msg, "x.csv:1: more than 64 columns");
	/* a header alone parses: that it holds no data is the caller's to say */
	ASSERT_INT(parse("g1\n", &t, &err), 0);
	ASSERT_INT(t.n, 0);
	gyrotext_release(&t);
}

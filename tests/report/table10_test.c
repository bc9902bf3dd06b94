/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * table10_test.c - Table 10's pairing, the one place `ditherlab accuracy
 * --before/--after` and the report share: runs pair by test number
 * (whatever order they are given in), in order when none carry one or the
 * numbering goes on across the builds (with the warning to give), and fail
 * naming the run whose test has no partner; gyros pair by sensitive axis
 * (names may differ: "g1 / b"), by name when no axis is known, and each
 * entry takes the accuracy of its own partner.  End to end: t040, t063.
 */
#include "../test.h"
#include "../../report/report.h"

#include <stdlib.h>

static void ids(struct rpt_run_id *r, const char *p0, const char *t0, const char *p1,
		const char *t1)
{
	r[0] = (struct rpt_run_id){ p0, t0 };
	r[1] = (struct rpt_run_id){ p1, t1 };
}

TEST(runs_pair_by_test_number_in_any_order)
{
	struct rpt_run_id b[2], a[2];
	struct dl_err err = DL_ERR_INIT;
	char test[2][72], w[512];
	int perm[2];

	ids(b, "b1.h5", "1", "b2.h5", "2");
	ids(a, "a2.h5", "2", "a1.h5", "1");
	ASSERT_INT(rpt_pair_tests(b, a, 2, perm, test, w, sizeof w, &err), 1);
	ASSERT(perm[0] == 1 && perm[1] == 0);
	ASSERT_STR(test[0], "1");
	ASSERT_STR(test[1], "2");
	ASSERT_STR(w, "");
}

TEST(runs_numbered_on_across_builds_pair_in_order_with_a_warning)
{
	struct rpt_run_id b[2], a[2];
	struct dl_err err = DL_ERR_INIT;
	char test[2][72], w[512];
	int perm[2];

	ids(b, "b1.h5", "1", "b2.h5", "2");
	ids(a, "a1.h5", "3", "a2.h5", "4");
	ASSERT_INT(rpt_pair_tests(b, a, 2, perm, test, w, sizeof w, &err),
		   RPT_PAIRED_IN_ORDER_TESTS_DIFFER);
	ASSERT(perm[0] == 0 && perm[1] == 1);
	ASSERT_STR(test[0], "1 / 3");
	ASSERT_STR(test[1], "2 / 4");
	ASSERT_STR(w,
		   "the before and after runs share no test number (b1.h5 is test 1, "
		   "a1.h5 test 3): paired in the order given");
}

TEST(runs_without_test_numbers_pair_in_order)
{
	struct rpt_run_id b[2], a[2];
	struct dl_err err = DL_ERR_INIT;
	char test[2][72], w[512];
	int perm[2];

	ids(b, "b1.csv", NULL, "b2.csv", NULL);
	ids(a, "a1.csv", "", "a2.csv", NULL);
	ASSERT_INT(rpt_pair_tests(b, a, 2, perm, test, w, sizeof w, &err), 0);
	ASSERT(perm[0] == 0 && perm[1] == 1);
	ASSERT_STR(test[0], "1");
	ASSERT_STR(test[1], "2");
	ASSERT_STR(w, "");
	/* no labels wanted (Table 9) */
	ASSERT_INT(rpt_pair_tests(b, a, 2, perm, NULL, w, sizeof w, &err), 0);
}

TEST(a_test_without_partner_is_named)
{
	struct rpt_run_id b[2], a[2];
	struct dl_err err = DL_ERR_INIT;
	char test[2][72], w[512];
	int perm[2];

	ids(b, "b1.h5", "1", "b5.h5", "5");
	ids(a, "a1.h5", "1", "a2.h5", "2");
	ASSERT_INT(rpt_pair_tests(b, a, 2, perm, test, w, sizeof w, &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "b5.h5 is test 5, but no after run is"), "%s", err.msg);
}

static struct t10_gyro gy(const char *name, char axis, double acc)
{
	struct t10_gyro g = { .axis = axis, .dither_Hz = 0, .accuracy = acc };

	snprintf(g.name, sizeof g.name, "%s", name);
	return g;
}

TEST(gyros_pair_by_axis_and_keep_their_own_accuracy)
{
	struct t10_gyro b[3] = { gy("g1", 'y', 1e-3), gy("g2", 'x', 2e-3), gy("g3", 'z', 3e-3) };
	struct t10_gyro a[3] = { gy("a", 'x', 2.5e-3), gy("b", 'y', 1.5e-3),
				 gy("g3", 'z', 3.5e-3) };
	struct t10_entry *e = NULL;
	struct dl_err err = DL_ERR_INIT;
	int ne = 0;

	ASSERT_INT(gyroreport_t10_pair("b.h5", b, 3, "a.h5", a, 3, "7", &e, &ne, &err), 0);
	ASSERT_INT(ne, 3);
	ASSERT_STR(e[0].gyro, "g1 / b");
	ASSERT(e[0].before == 1e-3 && e[0].after == 1.5e-3);
	ASSERT_STR(e[1].gyro, "g2 / a");
	ASSERT(e[1].before == 2e-3 && e[1].after == 2.5e-3);
	ASSERT_STR(e[2].gyro, "g3");
	ASSERT_STR(e[2].test, "7");
	/* a second pair appends */
	ASSERT_INT(gyroreport_t10_pair("b.h5", b, 3, "a.h5", a, 3, "8", &e, &ne, &err), 0);
	ASSERT_INT(ne, 6);
	ASSERT_STR(e[5].test, "8");
	free(e);
}

TEST(gyros_without_axes_pair_by_name_or_fail_naming_both_runs)
{
	struct t10_gyro b[2] = { gy("g1", 0, 1), gy("g2", 0, 2) };
	struct t10_gyro a[2] = { gy("g2", 0, 20), gy("g1", 0, 10) };
	struct t10_entry *e = NULL;
	struct dl_err err = DL_ERR_INIT;
	int ne = 0;

	ASSERT_INT(gyroreport_t10_pair("b.csv", b, 2, "a.csv", a, 2, "1", &e, &ne, &err), 0);
	ASSERT(ne == 2 && e[0].after == 10 && e[1].after == 20);
	snprintf(a[1].name, sizeof a[1].name, "g9");
	ASSERT_INT(gyroreport_t10_pair("b.csv", b, 2, "a.csv", a, 2, "2", &e, &ne, &err),
		   DL_EINVAL);
	ASSERT_INT(ne, 2);
	ASSERT_MSG(strstr(err.msg, "b.csv and a.csv: the gyros do not pair by name"), "%s",
		   err.msg);
	free(e);
}

TEST(a_label_naming_the_other_side_is_warned_about)
{
	char w[256] = "untouched";

	ASSERT(!rpt_label_warning(w, sizeof w, "b1.h5", "before 1", RPT_BEFORE));
	ASSERT(!rpt_label_warning(w, sizeof w, "b1.h5", NULL, RPT_BEFORE));
	ASSERT_STR(w, "untouched");
	ASSERT(rpt_label_warning(w, sizeof w, "b7.h5", "After", RPT_BEFORE));
	ASSERT_STR(w, "b7.h5: given as a before run, but its label is 'After'");
	ASSERT(rpt_label_warning(w, sizeof w, "a7.h5", "before", RPT_AFTER));
	ASSERT_STR(w, "a7.h5: given as an after run, but its label is 'before'");
}

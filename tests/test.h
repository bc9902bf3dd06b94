/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * test.h - the tiny test framework of ditherlab's C tests.
 *
 *   TEST(name) { ASSERT(cond); ASSERT_NEAR(x, ref, tol); ASSERT_REL(x, ref, rel); }
 *
 * Tests register themselves (a constructor per TEST); tests/test_main.c
 * runs them all and prints TAP ("ok 3 - name" / "not ok 3 - name"), which
 * tests/run counts.  A failed ASSERT prints file:line and the values and
 * ends that test; the others still run.
 */
#ifndef DL_TEST_H
#define DL_TEST_H

#include <math.h>
#include <stdio.h>
#include <string.h>

struct test_case {
	const char *name;
	void (*fn)(void);
};
void test_register(const char *name, void (*fn)(void));
void test_fail_here(const char *file, int line, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
extern int test_failed_flag;
/* A scratch directory for this test program (removed at exit). */
const char *test_tmpdir(void);
/* Path inside the scratch directory (a static buffer ring of 8). */
const char *test_path(const char *name);
/* Directory of the source tree (from the SRCDIR env, default "."). */
const char *test_srcdir(void);

#define TEST(name) \
	static void test_##name(void); \
	__attribute__((constructor)) static void register_##name(void) \
	{ \
		test_register(#name, test_##name); \
	} \
	static void test_##name(void)

#define ASSERT(cond) \
	do { \
		if (!(cond)) { \
			test_fail_here(__FILE__, __LINE__, "%s", #cond); \
			return; \
		} \
	} while (0)

#define ASSERT_MSG(cond, ...) \
	do { \
		if (!(cond)) { \
			test_fail_here(__FILE__, __LINE__, __VA_ARGS__); \
			return; \
		} \
	} while (0)

#define ASSERT_INT(a, b) \
	do { \
		long long a_ = (long long)(a), b_ = (long long)(b); \
		if (a_ != b_) { \
			test_fail_here(__FILE__, __LINE__, "%s == %lld, expected %lld", #a, a_, \
				       b_); \
			return; \
		} \
	} while (0)

#define ASSERT_NEAR(a, b, tol) \
	do { \
		double a_ = (a), b_ = (b), t_ = (tol); \
		if (!(fabs(a_ - b_) <= t_)) { \
			test_fail_here(__FILE__, __LINE__, "%s == %.12g, expected %.12g +- %g", \
				       #a, a_, b_, t_); \
			return; \
		} \
	} while (0)

#define ASSERT_REL(a, b, rel) \
	do { \
		double a_ = (a), b_ = (b), r_ = (rel); \
		if (!(fabs(a_ - b_) <= r_ * fabs(b_))) { \
			test_fail_here(__FILE__, __LINE__, "%s == %.12g, expected %.12g (rel %g)", \
				       #a, a_, b_, r_); \
			return; \
		} \
	} while (0)

#define ASSERT_STR(a, b) \
	do { \
		const char *a_ = (a), *b_ = (b); \
		if (strcmp(a_, b_)) { \
			test_fail_here(__FILE__, __LINE__, "%s == \"%s\", expected \"%s\"", #a, \
				       a_, b_); \
			return; \
		} \
	} while (0)

#endif

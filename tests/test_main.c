/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * test_main.c - runner linked into every tests/MODULE/NAME_test program:
 * runs each registered TEST and prints TAP lines.  An optional argument
 * runs only the tests whose name contains it.
 */
#include "test.h"

#include <stdarg.h>
#include <stdlib.h>
#include <unistd.h>

#define MAX_TESTS 512

static struct test_case cases[MAX_TESTS];
static int ncases;
int test_failed_flag;
static char tmpdir[256];

void test_register(const char *name, void (*fn)(void))
{
	if (ncases < MAX_TESTS)
		cases[ncases++] = (struct test_case){ name, fn };
}

void test_fail_here(const char *file, int line, const char *fmt, ...)
{
	va_list ap;

	test_failed_flag = 1;
	printf("# %s:%d: ", file, line);
	va_start(ap, fmt);
	vprintf(fmt, ap);
	va_end(ap);
	printf("\n");
}

const char *test_tmpdir(void)
{
	if (!tmpdir[0]) {
		snprintf(tmpdir, sizeof(tmpdir), "/tmp/dltest-XXXXXX");
		if (!mkdtemp(tmpdir)) {
			perror("mkdtemp");
			exit(1);
		}
	}
	return tmpdir;
}

const char *test_path(const char *name)
{
	static char ring[8][512];
	static int next;
	char *p = ring[next++ % 8];
	snprintf(p, 512, "%s/%s", test_tmpdir(), name);
	return p;
}

const char *test_srcdir(void)
{
	const char *s = getenv("SRCDIR");
	return s ? s : ".";
}

static void cleanup(void)
{
	char cmd[300];
	if (tmpdir[0] && !getenv("KEEP_TMP")) {
		snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmpdir);
		if (system(cmd) != 0)
			fprintf(stderr, "could not remove %s\n", tmpdir);
	}
}

int main(int argc, char **argv)
{
	int failed = 0, run = 0;

	atexit(cleanup);
	for (int i = 0; i < ncases; i++) {
		if (argc > 1 && !strstr(cases[i].name, argv[1]))
			continue;
		test_failed_flag = 0;
		fflush(stdout);
		cases[i].fn();
		run++;
		printf("%sok %d - %s\n", test_failed_flag ? "not " : "", run, cases[i].name);
		fflush(stdout);
		failed += test_failed_flag;
	}
	printf("1..%d\n", run);
	return failed ? 1 : 0;
}

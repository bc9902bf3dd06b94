/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * page_test.c - the page the monitor serves (monitor.h, monitor_page) is
 * the file monitor/page.html byte for byte: the build's od/sed rule
 * loses, adds or reorders nothing, and the length excludes the NUL.  That the
 * page works in a browser against a live server: t250-monitor-page.sh.
 */
#include "../test.h"
#include "../../monitor/monitor.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

TEST(page_is_the_html_file)
{
	char path[4096];
	const char *body = NULL;
	size_t len = 0;
	snprintf(path, sizeof path, "%s/monitor/page.html", test_srcdir());
	FILE *f = fopen(path, "rb");
	ASSERT_MSG(f != NULL, "cannot open %s", path);
	fseek(f, 0, SEEK_END);
	long n = ftell(f);
	rewind(f);
	char *want = malloc((size_t)n);
	size_t got = fread(want, 1, (size_t)n, f);
	fclose(f);
	monitor_page(&body, &len);
	int same = got == (size_t)n && len == (size_t)n && memcmp(body, want, len) == 0;
	free(want);
	ASSERT_MSG(same, "served page (%zu bytes) differs from %s (%ld bytes)", len, path, n);
	ASSERT(body[len] == '\0');
	ASSERT(strlen(body) == len); /* no NUL inside: a C string as well */
	ASSERT(strncmp(body, "<!DOCTYPE html>", 15) == 0);
	ASSERT(strstr(body, "</html>") != NULL);
}

/* Self-contained: nothing the page would fetch from another origin (a
 * lab PC may have no internet, and a page that loads from elsewhere could
 * leak what it shows). */
TEST(page_loads_nothing_from_outside)
{
	const char *body;
	size_t len;
	monitor_page(&body, &len);
	const char *p = body;
	while ((p = strstr(p, "http")) != NULL) {
		ASSERT_MSG(strncmp(p, "http://www.w3.org/2000/svg", 26) == 0,
			   "external reference at byte %td: %.40s", p - body, p);
		p += 4;
	}
	ASSERT(strstr(body, "src=") == NULL);
	ASSERT(strstr(body, "@import") == NULL);
	ASSERT(strstr(body, "url(http") == NULL);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * page.c - the page the monitor serves at "/" (monitor.h, monitor_page),
 * as bytes in the binary, so an installed ditherlab needs no data files.
 *
 * monitor/page.html stays a real HTML file (edited, linted and viewed as
 * one); the Makefile's page rule dumps it with od into page-html.inc, a
 * list of byte values, in the build directory.  A byte list rather than a
 * string literal: no escaping of quotes, backslashes or C trigraphs in the
 * page's JavaScript, and no limit on string-literal length.
 */
#include "monitor.h"

static const char page_html[] = {
#include "page-html.inc"
	0 /* so the page is also a C string */
};

void monitor_page(const char **body, size_t *len)
{
	*body = page_html;
	*len = sizeof page_html - 1;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * page.h - the one HTML page `ditherlab monitor` serves at "/".
 *
 * The page is self-contained (its styles and scripts inline, no external
 * resources) and draws every chart itself from the JSON API of
 * formats/monitor-api.md, so the server only hands out these bytes.  The
 * source is monitor/page.html; the build embeds it in the binary, so an
 * installed ditherlab needs no data files next to it.
 */
#ifndef DL_MONITOR_PAGE_H
#define DL_MONITOR_PAGE_H

#include <stddef.h>

/* Sets *body to the page (UTF-8 HTML, static storage, never freed; also
 * NUL-terminated) and *len to its length in bytes without the NUL. */
void monitor_page(const char **body, size_t *len);

/* The Content-Type to serve it with. */
#define MONITOR_PAGE_TYPE "text/html; charset=utf-8"

#endif

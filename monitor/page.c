/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * page.c - the page the monitor serves at "/" (monitor.h, monitor_page).
 *
 * Self-contained (the server's Content-Security-Policy forbids loading
 * anything from elsewhere), so it works on a lab network with no internet.
 * This first page lists the API and shows the live status from
 * /api/events as text; the charted page replaces it.
 */
#include "monitor.h"

#include <string.h>

static const char page[] =
	"<!DOCTYPE html>\n"
	"<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
	"<title>ditherlab monitor</title>\n"
	"<style>body{font:14px sans-serif;margin:2em}pre{background:#f4f4f4;padding:1em}</style>\n"
	"</head><body>\n"
	"<h1>ditherlab monitor</h1>\n"
	"<p>The live state of the run file, as JSON (formats/monitor-api.md):</p>\n"
	"<ul>\n"
	"<li><a href=\"/api/status\">/api/status</a>: file growth, writer, frames, completeness</li>\n"
	"<li><a href=\"/api/spectrum?channel=1x\">/api/spectrum?channel=1x</a>: Welch spectrum of a channel over the span</li>\n"
	"<li><a href=\"/api/levels\">/api/levels</a>: coupled dither level of every monitored axis</li>\n"
	"<li><a href=\"/api/health\">/api/health</a>: RMS, peak, DC, clipped, flat or dead sensors, gaps</li>\n"
	"<li><a href=\"/api/gyros\">/api/gyros</a>: each gyro's rate over the last seconds</li>\n"
	"<li><a href=\"/api/events\">/api/events</a>: the status as Server-Sent Events, every second</li>\n"
	"</ul>\n"
	"<p>Status (live):</p><pre id=\"status\">waiting for the first event...</pre>\n"
	"<script>\n"
	"var es = new EventSource('/api/events');\n"
	"es.addEventListener('status', function (e) {\n"
	"  var s = JSON.parse(e.data);\n"
	"  document.getElementById('status').textContent =\n"
	"    'writer: ' + s.writer.state + '\\nseconds: ' + s.seconds.toFixed(1) +\n"
	"    '\\nrows: ' + s.rows + '\\ngaps: ' + s.gaps + '\\nupdated: ' + s.server_time_utc;\n"
	"});\n"
	"</script>\n"
	"</body></html>\n";

void monitor_page(const char **body, size_t *len)
{
	*body = page;
	*len = sizeof(page) - 1;
}

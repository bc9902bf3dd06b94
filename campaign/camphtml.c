/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * camphtml.c - the HTML campaign report (tables.h): one self-contained
 * page (inline CSS and SVG, no scripts), whose first screen and printed
 * page is the verdict, the two charts and the combined tables; the
 * per-pair detail stays in each pair's own `ditherlab report` page,
 * linked from a table at the end.  One page per pair rather than one
 * long page: a pair's page is exactly what `ditherlab report` makes for
 * it (same code, same numbers), and a campaign of 50 pairs stays a page
 * that opens at once and prints its summary on one sheet.
 */
#include "tables.h"
#include "../formats/provenance.h"
#include "../report/svgplot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char css[] =
	"body{font:13px/1.4 sans-serif;margin:1.5em auto;max-width:186mm;color:#222}\n"
	"h1{font-size:20px}h2{font-size:16px;margin-top:1.6em;border-bottom:1px solid #ccc}\n"
	"table{border-collapse:collapse;margin:.6em 0;font-size:11px}\n"
	"th,td{border:1px solid #bbb;padding:2px 5px;text-align:right}\n"
	"th{background:#eee}td.t{text-align:left}\n"
	".verdict{background:#f4f8ff;border-left:4px solid #0072b2;padding:.4em .8em}\n"
	".note{color:#555;font-size:11px;margin:.2em 0}.wide{overflow-x:auto}\n"
	"@page{size:A4;margin:14mm 12mm}@media print{.pagebreak{break-before:page}}\n";

static void esc(FILE *f, const char *s)
{
	svgplot_escape(f, s);
}

static bool numeric(const char *s)
{
	char *end;

	if (!*s)
		return false;
	(void)strtod(s, &end);
	return !*end;
}

/* A table with an id and every header cell's data-col name, so a script
 * reads the numbers back as from the csv. */
static void table_html(FILE *f, const struct restab *t, const char *id)
{
	const char *title;
	int nc;
	size_t nr;

	if (!t)
		return;
	restab_shape(t, &title, &nc, &nr);
	fprintf(f, "<h3>");
	esc(f, title);
	fprintf(f, "</h3>\n<div class=\"wide\"><table id=\"%s\">\n<tr>", id);
	for (int c = 0; c < nc; c++) {
		fprintf(f, "<th data-col=\"");
		esc(f, restab_col(t, c));
		fprintf(f, "\">");
		esc(f, restab_col(t, c));
		fprintf(f, "</th>");
	}
	fprintf(f, "</tr>\n");
	for (size_t r = 0; r < nr; r++) {
		fprintf(f, "<tr>");
		for (int c = 0; c < nc; c++) {
			const char *v = restab_cell(t, r, c);
			char *end;
			double x = strtod(v, &end);

			if (numeric(v) && fabs(x) < 1e15 && strchr(v, '.'))
				fprintf(f, "<td>%.4g</td>", x); /* the csv has every digit */
			else {
				fprintf(f, "<td%s>", numeric(v) ? "" : " class=\"t\"");
				esc(f, v);
				fprintf(f, "</td>");
			}
		}
		fprintf(f, "</tr>\n");
	}
	fprintf(f, "</table></div>\n");
	for (int i = 0; i < restab_nnotes(t); i++) {
		fprintf(f, "<p class=\"note\">");
		esc(f, restab_note_text(t, i));
		fprintf(f, "</p>\n");
	}
}

/* Mean value per category with its bars (min..max, or an interval). */
static void chart(FILE *f, const char *id, const char *title, const char *xlabel,
		  const char *ylabel, int n, const double *mean, const double *lo, const double *hi)
{
	static const struct svgplot_style dot = { "#0072b2", NULL, 1.4 },
					  bar = { "#0072b2", NULL, 1.0 };
	struct svgplot p;
	double x[64], ylo = INFINITY, yhi = -INFINITY;

	if (n <= 0)
		return;
	if (n > 64)
		n = 64;
	for (int i = 0; i < n; i++)
		x[i] = i + 1;
	svgplot_extent(mean, (size_t)n, false, &ylo, &yhi);
	svgplot_extent(lo, (size_t)n, false, &ylo, &yhi);
	svgplot_extent(hi, (size_t)n, false, &ylo, &yhi);
	if (!isfinite(ylo))
		return;
	svgplot_init(&p, 660, 260);
	p.xinteger = true;
	ylo = fmin(ylo, 0);
	yhi = fmax(yhi, 0);
	/* room above and below: a marker at the extreme stays inside */
	svgplot_range(&p, 0.5, n + 0.5, ylo - 0.06 * (yhi - ylo), yhi + 0.06 * (yhi - ylo));
	p.title = title;
	p.xlabel = xlabel;
	p.ylabel = ylabel;
	p.id = id;
	svgplot_begin(f, &p);
	svgplot_errbars(f, &p, x, lo, hi, (size_t)n, &bar);
	svgplot_markers(f, &p, x, mean, (size_t)n, 3, &dot);
	svgplot_end(f, &p);
}

/* The relative path from directory base to path (both absolute). */
static const char *rel(const char *path, const char *base)
{
	size_t n = strlen(base);

	if (!strncmp(path, base, n) && path[n] == '/')
		return path + n + 1;
	return path;
}

static void link(FILE *f, const char *path, const char *base, const char *text)
{
	if (!path) {
		fprintf(f, "<td class=\"t\">-</td>");
		return;
	}
	fprintf(f, "<td class=\"t\"><a href=\"");
	esc(f, rel(path, base));
	fprintf(f, "\">%s</a></td>", text);
}

int ctab_write_html(FILE *f, const struct ctab *t, const char *title, const struct ctab_pair *pairs,
		    int n, const char *base, const struct provenance *prov)
{
	char ptext[8192], xl[160];

	fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>");
	esc(f, title);
	fprintf(f,
		"</title>\n<meta name=\"generator\" content=\"ditherlab %s\">\n<style>\n%s</style>"
		"\n</head><body>\n<h1>",
		DITHERLAB_VERSION, css);
	esc(f, title);
	fprintf(f, "</h1>\n<div class=\"verdict\" id=\"verdict\">\n");
	for (int i = 0; i < t->nverdict; i++) {
		fprintf(f, "<p>");
		esc(f, t->verdict[i]);
		fprintf(f, "</p>\n");
	}
	fprintf(f, "</div>\n");
	if (t->t9) {
		fprintf(f, "<h2>Coupled vibration across the campaign (Table 9)</h2>\n");
		snprintf(xl, sizeof xl, "measuring axis (1 = %s ... %d = %s)", t->axis[0], t->naxes,
			 t->axis[t->naxes - 1]);
		chart(f, "chart-table9",
		      "reduction ratio per measuring axis: mean, min..max over pairs", xl,
		      "reduction (%)", t->naxes, t->ax_mean, t->ax_min, t->ax_max);
		table_html(f, t->t9, "campaign-table9");
		table_html(f, t->t9_pairs, "campaign-table9-pairs");
	}
	if (t->t10) {
		fprintf(f, "<h2>Gyro accuracy across the campaign (Table 10)</h2>\n");
		snprintf(xl, sizeof xl, "gyro (1 = %s ... %d = %s)", t->gyro[0], t->ngyros,
			 t->gyro[t->ngyros - 1]);
		chart(f, "chart-table10", "mean change of accuracy per gyro with its interval", xl,
		      "after - before (deg/h)", t->ngyros, t->g_mean, t->g_lo, t->g_hi);
		table_html(f, t->t10, "campaign-table10");
	}
	table_html(f, t->builds, "campaign-builds");
	if (t->t10_tests) {
		fprintf(f, "<div class=\"pagebreak\"></div>\n");
		table_html(f, t->t10_tests, "campaign-table10-tests");
	}
	fprintf(f,
		"<h2>Per pair</h2>\n<table id=\"pairs\">\n<tr><th data-col=\"pair\">pair</th>"
		"<th data-col=\"imu_serial\">IMU</th><th data-col=\"test\">test</th>"
		"<th data-col=\"report\">report</th><th data-col=\"table9\">Table 9</th>"
		"<th data-col=\"table10\">Table 10</th></tr>\n");
	for (int i = 0; i < n; i++) {
		fprintf(f, "<tr><td class=\"t\">");
		esc(f, pairs[i].name);
		fprintf(f, "</td><td class=\"t\">");
		esc(f, pairs[i].imu_serial);
		fprintf(f, "</td><td class=\"t\">");
		esc(f, pairs[i].test);
		fprintf(f, "</td>");
		link(f, pairs[i].report_html, base, "report");
		link(f, pairs[i].peaks_csv, base, "csv");
		link(f, pairs[i].accuracy_csv, base, "csv");
		fprintf(f, "</tr>\n");
	}
	fprintf(f, "</table>\n<h2>Provenance</h2>\n<p class=\"note\">");
	prov_text(prov, ptext, sizeof ptext);
	esc(f, ptext);
	fprintf(f, "</p>\n</body></html>\n");
	return ferror(f) ? -1 : 0;
}

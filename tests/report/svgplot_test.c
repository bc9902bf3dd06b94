/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * svgplot_test.c - the report's SVG charts: data-to-pixel mapping on
 * linear and log axes (corners and the geometric middle land where the
 * closed form puts them), polylines broken at NAN and at non-positive
 * values on a log axis, 1-2-5 and decade ticks with their labels, whole-
 * number ticks, one label notation per axis, the legend in its own strip
 * below the plot area (rows and columns, the chart grows by exactly its
 * height), escaping.  Well-formedness of whole pages is checked with
 * xml.etree in t050-report.sh, legends against the data of every chart
 * in t052-report-charts.sh.
 */
#include "../test.h"
#include "../../report/svgplot.h"

#include <stdlib.h>

static const struct svgplot_style solid = { "#000", NULL, 1 };

/* Renders one chart with one line through (x, y) into a string. */
static char *render(struct svgplot *p, const double *x, const double *y, size_t n)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);

	svgplot_begin(f, p);
	if (n)
		svgplot_line(f, p, x, y, n, &solid);
	svgplot_end(f, p);
	fclose(f);
	return buf;
}

static int count(const char *s, const char *what)
{
	int n = 0;

	for (const char *q = s; (q = strstr(q, what)); q += strlen(what))
		n++;
	return n;
}

TEST(linear_corners_map_to_the_plot_area)
{
	struct svgplot p;
	double x[2] = { 0, 10 }, y[2] = { -1, 1 };
	char *s;

	svgplot_init(&p, 400, 300);
	svgplot_range(&p, 0, 10, -1, 1);
	s = render(&p, x, y, 2);
	/* left = ml 62, right = 400 - 14, bottom = 300 - 40, top = 26 */
	ASSERT_MSG(strstr(s, "d=\" M62.0 260.0 L386.0 26.0\""), "%s", s);
	free(s);
}

TEST(log_axes_put_the_geometric_middle_in_the_middle)
{
	struct svgplot p;
	double x[1] = { 100 }, y[1] = { 1e-3 };
	char *s;

	svgplot_init(&p, 462, 340); /* plot area 386 x 274 */
	p.xlog = p.ylog = true;
	svgplot_range(&p, 1, 1e4, 1e-5, 1e-1);
	s = render(&p, x, y, 1);
	ASSERT_MSG(strstr(s, "d=\" M255.0 163.0\""), "%s", s);
	free(s);
}

TEST(nan_and_nonpositive_values_break_the_line)
{
	struct svgplot p;
	double x[5] = { 1, 2, 3, 4, 5 }, y[5] = { 1, 2, NAN, 2, 1 };
	double ylog[5] = { 1, 2, 0, -1, 1 };
	char *s;

	svgplot_init(&p, 400, 300);
	svgplot_range(&p, 1, 5, 0, 3);
	s = render(&p, x, y, 5);
	ASSERT_INT(count(strstr(s, "<path"), " M"), 2);
	ASSERT_INT(count(strstr(s, "<path"), " L"), 2);
	free(s);
	p.ylog = true;
	svgplot_range(&p, 1, 5, 0.1, 10);
	s = render(&p, x, ylog, 5);
	ASSERT_INT(count(strstr(s, "<path"), " M"), 2);
	ASSERT_INT(count(strstr(s, "<path"), " L"), 1);
	free(s);
}

TEST(linear_ticks_step_by_one_two_five)
{
	struct svgplot p;
	char *s;

	svgplot_init(&p, 400, 300);
	svgplot_range(&p, 0, 10, 0, 0.7);
	s = render(&p, NULL, NULL, 0);
	for (int v = 0; v <= 10; v += 2) {
		char want[32];
		snprintf(want, sizeof want, "\">%d</text>", v);
		ASSERT_MSG(strstr(s, want), "no x tick %d", v);
	}
	ASSERT(!strstr(s, "\">1</text>") && !strstr(s, "\">3</text>"));
	/* y: 0.7 / 5 = 0.14 -> step 0.1 */
	ASSERT(strstr(s, "\">0.1</text>") && strstr(s, "\">0.7</text>"));
	ASSERT(!strstr(s, "\">0.8</text>"));
	free(s);
}

TEST(log_ticks_label_decades)
{
	struct svgplot p;
	char *s;

	svgplot_init(&p, 400, 300);
	p.xlog = p.ylog = true;
	svgplot_range(&p, 1, 1e4, 1e-6, 1e-3);
	s = render(&p, NULL, NULL, 0);
	ASSERT(strstr(s, "\">1</text>") && strstr(s, "\">100</text>") &&
	       strstr(s, "\">10000</text>"));
	ASSERT(strstr(s, "10<tspan dy=\"-5\" font-size=\"8\">-6</tspan>"));
	/* 10^-6 needs a power, so the whole y axis is written in powers */
	ASSERT(strstr(s, "\">10<tspan dy=\"-5\" font-size=\"8\">-3</tspan></text>"));
	ASSERT(!strstr(s, "\">0.001</text>"));
	/* minor ticks 2..9 of 3 x-decades and 3 y-decades, unlabelled */
	ASSERT(!strstr(s, "\">20</text>"));
	free(s);
	/* less than two decades: 2 and 5 are labelled too */
	svgplot_range(&p, 2, 60, 0.3, 4);
	s = render(&p, NULL, NULL, 0);
	ASSERT(strstr(s, "\">20</text>") && strstr(s, "\">50</text>") &&
	       strstr(s, "\">0.5</text>"));
	free(s);
}

TEST(integer_ticks)
{
	struct svgplot p;
	char *s;

	svgplot_init(&p, 228, 190);
	p.xinteger = true;
	svgplot_range(&p, 0.5, 2.5, 0, 1);
	s = render(&p, NULL, NULL, 0);
	ASSERT(strstr(s, "\">1</text>") && strstr(s, "\">2</text>"));
	ASSERT(!strstr(s, "\">1.5</text>") && !strstr(s, "\">0.5</text>"));
	free(s);
}

TEST(text_is_escaped)
{
	struct svgplot p;
	char *s;

	svgplot_init(&p, 400, 300);
	p.title = "a<b & \"c\"";
	p.id = "x\"y";
	svgplot_range(&p, 0, 1, 0, 1);
	s = render(&p, NULL, NULL, 0);
	ASSERT(strstr(s, ">a&lt;b &amp; &quot;c&quot;</text>"));
	ASSERT(strstr(s, "id=\"x&quot;y\""));
	free(s);
}

/* The labels of one axis (class xtick or ytick), in order, into out. */
static int labels(const char *s, const char *cls, char out[][64], int max)
{
	char key[32];
	int n = 0;

	snprintf(key, sizeof key, "class=\"%s\"", cls);
	for (const char *q = s; n < max && (q = strstr(q, key)); q++) {
		const char *a = strchr(q, '>') + 1, *b = strstr(a, "</text>");

		snprintf(out[n++], 64, "%.*s", (int)(b - a), a);
	}
	return n;
}

TEST(one_notation_per_axis)
{
	struct svgplot p;
	char l[16][64];
	char *s;
	int n;

	svgplot_init(&p, 400, 300);
	p.xlog = p.ylog = true;
	svgplot_range(&p, 1, 100, 1e-4, 1e-1); /* y: 10^-4 cannot be plain */
	s = render(&p, NULL, NULL, 0);
	n = labels(s, "ytick", l, 16);
	ASSERT_INT(n, 4);
	for (int i = 0; i < n; i++) {
		char want[64];
		snprintf(want, sizeof want, "10<tspan dy=\"-5\" font-size=\"8\">%d</tspan>", i - 4);
		ASSERT_MSG(!strcmp(l[i], want), "y label %d: %s", i, l[i]);
	}
	/* x: 1..100 plain, 2 and 5 labelled between (less than two decades
	 * would say 20, 50 too; here there are exactly two) */
	n = labels(s, "xtick", l, 16);
	ASSERT_INT(n, 3);
	ASSERT(!strcmp(l[0], "1") && !strcmp(l[1], "10") && !strcmp(l[2], "100"));
	free(s);
	/* minor labels of a short power axis: 2x10^-5 beside 10^-5 */
	svgplot_range(&p, 1, 100, 1e-5, 6e-5);
	s = render(&p, NULL, NULL, 0);
	n = labels(s, "ytick", l, 16);
	ASSERT_INT(n, 3);
	ASSERT_MSG(!strcmp(l[1], "2&#215;10<tspan dy=\"-5\" font-size=\"8\">-5</tspan>"), "%s",
		   l[1]);
	free(s);
	/* a linear axis that %g would write as 1e-05: powers there too, 0 as 0 */
	p.xlog = p.ylog = false;
	svgplot_range(&p, 0, 1, 0, 5e-5);
	s = render(&p, NULL, NULL, 0);
	ASSERT(!strstr(s, "e-05"));
	n = labels(s, "ytick", l, 16);
	ASSERT_INT(n, 6);
	ASSERT(!strcmp(l[0], "0"));
	ASSERT_MSG(!strcmp(l[5], "5&#215;10<tspan dy=\"-5\" font-size=\"8\">-5</tspan>"), "%s",
		   l[5]);
	free(s);
}

/* Number after `attr="` in s. */
static double attr(const char *s, const char *a)
{
	char key[32];
	const char *q;

	snprintf(key, sizeof key, " %s=\"", a);
	q = strstr(s, key);
	return q ? atof(q + strlen(key)) : NAN;
}

/* The <text ...> element whose content is `what`, or NULL. */
static const char *text_of(const char *s, const char *what)
{
	char key[80];
	const char *q;

	snprintf(key, sizeof key, ">%s</text>", what);
	if (!(q = strstr(s, key)))
		return NULL;
	while (q > s && strncmp(q, "<text", 5))
		q--;
	return q;
}

TEST(legend_stands_below_the_plot_area)
{
	static const char *const names[8] = { "before, test 1", "before, test 2", "before, test 3",
					      "before, test 4", "after, test 1",  "after, test 2",
					      "after, test 3",  "after, test 4" };
	const struct svgplot_style *st[8];
	double x[2] = { 1, 1e4 }, y[2] = { 1e-1, 1e-4 };
	struct svgplot p;
	char *buf = NULL, *box;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);

	for (int i = 0; i < 8; i++)
		st[i] = &solid;
	svgplot_init(&p, 345, 250);
	p.xlog = p.ylog = true;
	p.xlabel = "tau";
	svgplot_range(&p, 1, 1e4, 1e-4, 1e-1);
	svgplot_legend_reserve(&p, names, 8);
	/* 14 characters: 36 + 5.6 * 14 = 114.4 px columns, two fit in 337 px */
	ASSERT_INT(p.legend_cols, 2);
	ASSERT_INT(p.legend_rows, 4);
	ASSERT_NEAR(p.legend_h, 4 + 6 + 4 * 13 + 2, 1e-9);
	ASSERT_NEAR(p.height, 250 + p.legend_h, 1e-9);
	svgplot_begin(f, &p);
	svgplot_line(f, &p, x, y, 2, &solid);
	svgplot_legend(f, &p, names, st, 8);
	svgplot_end(f, &p);
	fclose(f);
	/* the plot area keeps its 250 px layout: bottom at 250 - 40 */
	ASSERT_MSG(strstr(buf, "d=\" M62.0 26.0 L331.0 210.0\""), "%s", buf);
	ASSERT_MSG(strstr(buf, "height=\"184.0\"/></clipPath>"), "%s", buf);
	/* box under the x label (baseline 244), inside the chart */
	box = strstr(buf, "class=\"legend-box\"");
	ASSERT(box);
	ASSERT_NEAR(attr(box, "y"), 254, 1e-9);
	ASSERT_NEAR(attr(box, "height"), 6 + 4 * 13, 1e-9);
	ASSERT_NEAR(attr(box, "width"), 2 * 114.4, 0.05);
	ASSERT(attr(box, "x") >= 4 && attr(box, "x") + attr(box, "width") <= 345 - 4);
	ASSERT(attr(box, "y") + attr(box, "height") <= p.height);
	/* column by column: "after, test 1" heads the second column */
	ASSERT(text_of(box, "before, test 1") && text_of(box, "after, test 1"));
	ASSERT_NEAR(attr(text_of(box, "after, test 1"), "x") -
			    attr(text_of(box, "before, test 1"), "x"),
		    114.4, 0.05);
	ASSERT_NEAR(attr(text_of(box, "after, test 1"), "y"), 254 + 13, 1e-9);
	ASSERT_NEAR(attr(text_of(box, "before, test 4"), "y"), 254 + 13 + 3 * 13, 1e-9);
	free(buf);
}

TEST(no_legend_without_room)
{
	static const char *const names[1] = { "a" };
	const struct svgplot_style *st[1] = { &solid };
	struct svgplot p;
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);

	svgplot_init(&p, 200, 100);
	svgplot_range(&p, 0, 1, 0, 1);
	svgplot_begin(f, &p);
	svgplot_legend(f, &p, names, st, 1); /* no svgplot_legend_reserve */
	svgplot_end(f, &p);
	fclose(f);
	ASSERT(!strstr(buf, "legend"));
	ASSERT_NEAR(p.height, 100, 0);
	free(buf);
}

/*
 * svgplot_test.c - the report's SVG charts: data-to-pixel mapping on
 * linear and log axes (corners and the geometric middle land where the
 * closed form puts them), polylines broken at NAN and at non-positive
 * values on a log axis, 1-2-5 and decade ticks with their labels, whole-
 * number ticks, escaping.  Well-formedness of whole pages is checked with
 * xml.etree in t050-report.sh.
 */
#include "../test.h"
#include "../../analyze/svgplot.h"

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

	svgplot_init(&p, 462, 340);   /* plot area 386 x 274 */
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
	ASSERT(strstr(s, "\">1</text>") && strstr(s, "\">100</text>") && strstr(s, "\">10000</text>"));
	ASSERT(strstr(s, "10<tspan dy=\"-5\" font-size=\"8\">-6</tspan>"));
	ASSERT(strstr(s, "\">0.001</text>"));
	/* minor ticks 2..9 of 3 x-decades and 3 y-decades, unlabelled */
	ASSERT(!strstr(s, "\">20</text>"));
	free(s);
	/* less than two decades: 2 and 5 are labelled too */
	svgplot_range(&p, 2, 60, 0.3, 4);
	s = render(&p, NULL, NULL, 0);
	ASSERT(strstr(s, "\">20</text>") && strstr(s, "\">50</text>") && strstr(s, "\">0.5</text>"));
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

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * svgplot.c - line charts as inline SVG for the HTML report.  See
 * svgplot.h.  Ticks: 1-2-5 steps on a linear axis, decades (minor ticks
 * at 2..9, labelled at 2 and 5 when less than two decades show) on a log
 * axis.  An axis's labels are all plain numbers or all powers of ten
 * (a reader compares 0.001 with 10^-4 badly).  The legend lives in its own
 * strip under the x label, so the plot area is data only.
 *
 * Not cairo's SVG surface or PLplot: they write text as glyph outlines
 * (not searchable or selectable in the report) and would add their chain
 * of shared libraries to every command's start-up; the charts are text.
 */
#include "svgplot.h"

#include <math.h>
#include <string.h>

#define MAX_TICKS 64
#define LEGEND_ROW 13 /* px per legend row */
#define LEGEND_PAD 4  /* px between the x label and the legend box */
#define CHAR_W 5.6    /* px, a generous mean glyph width at 10 px */

/* Each chart gets its own clip path id: inline SVGs share the page's ids. */
static unsigned clip_seq;

void svgplot_init(struct svgplot *p, double width, double height)
{
	memset(p, 0, sizeof *p);
	p->width = width;
	p->height = height;
	p->ml = 62;
	p->mr = 14;
	p->mt = 26;
	p->mb = 40;
	p->x1 = p->y1 = 1;
}

static void fix_range(double *lo, double *hi, bool logscale)
{
	if (!isfinite(*lo) || !isfinite(*hi)) {
		*lo = logscale ? 1 : 0;
		*hi = logscale ? 10 : 1;
	}
	if (logscale) {
		if (!(*hi > 0))
			*hi = 1;
		if (!(*lo > 0) || *lo >= *hi)
			*lo = *hi / 10;
	} else if (*lo >= *hi) {
		double d = *lo ? fabs(*lo) * 0.1 : 1;
		*lo -= d;
		*hi += d;
	}
}

void svgplot_range(struct svgplot *p, double x0, double x1, double y0, double y1)
{
	fix_range(&x0, &x1, p->xlog);
	fix_range(&y0, &y1, p->ylog);
	p->x0 = x0;
	p->x1 = x1;
	p->y0 = y0;
	p->y1 = y1;
}

void svgplot_extent(const double *y, size_t n, bool logscale, double *lo, double *hi)
{
	for (size_t i = 0; i < n; i++) {
		if (!isfinite(y[i]) || (logscale && !(y[i] > 0)))
			continue;
		if (y[i] < *lo)
			*lo = y[i];
		if (y[i] > *hi)
			*hi = y[i];
	}
}

static double axis_t(double v, bool logscale)
{
	return logscale ? log10(v) : v;
}

static double px_x(const struct svgplot *p, double x)
{
	double a = axis_t(p->x0, p->xlog), b = axis_t(p->x1, p->xlog);

	return p->ml + (axis_t(x, p->xlog) - a) / (b - a) * (p->width - p->ml - p->mr);
}

/* The plot area's bottom edge: above the x axis margin and the legend. */
static double plot_bottom(const struct svgplot *p)
{
	return p->height - p->mb - p->legend_h;
}

static double px_y(const struct svgplot *p, double y)
{
	double a = axis_t(p->y0, p->ylog), b = axis_t(p->y1, p->ylog);

	return plot_bottom(p) - (axis_t(y, p->ylog) - a) / (b - a) * (plot_bottom(p) - p->mt);
}

static bool drawable(const struct svgplot *p, double x, double y)
{
	return isfinite(x) && isfinite(y) && (!p->xlog || x > 0) && (!p->ylog || y > 0);
}

void svgplot_escape(FILE *f, const char *s)
{
	for (; *s; s++)
		switch (*s) {
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '"': fputs("&quot;", f); break;
		default: fputc(*s, f);
		}
}

struct tick {
	double v;
	bool major, label;
};

/* Ticks of a linear axis: about five steps of 1, 2 or 5 x 10^k. */
static int linear_ticks(double lo, double hi, bool integer, struct tick *t)
{
	double raw = (hi - lo) / 5, mag = pow(10, floor(log10(raw))), norm = raw / mag;
	double step = (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
	int n = 0;

	if (integer && step < 1)
		step = 1;

	for (double v = ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9 && n < MAX_TICKS;
	     v += step) {
		t[n].v = fabs(v) < step * 1e-9 ? 0 : v;
		t[n].major = t[n].label = true;
		n++;
	}
	return n;
}

/* Ticks of a log axis: every decade, minor ticks at 2..9. */
static int log_ticks(double lo, double hi, struct tick *t)
{
	int k0 = (int)floor(log10(lo)), k1 = (int)ceil(log10(hi)), n = 0, majors = 0;
	bool few;

	for (int k = k0; k <= k1; k++)
		majors += pow(10, k) >= lo * (1 - 1e-9) && pow(10, k) <= hi * (1 + 1e-9);
	few = majors < 2;
	for (int k = k0; k <= k1 && n < MAX_TICKS; k++)
		for (int m = 1; m <= 9 && n < MAX_TICKS; m++) {
			double v = m * pow(10, k);

			if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9))
				continue;
			if (k1 - k0 > 8 && m > 1)
				continue; /* many decades: majors only */
			t[n].v = v;
			t[n].major = m == 1;
			t[n].label = m == 1 || (few && (m == 2 || m == 5));
			n++;
		}
	return n;
}

/* Decade exponent of v > 0. */
static int decade(double v)
{
	return (int)floor(log10(v) + 1e-9);
}

/* Whether plain %g would print v with an exponent ("1e-05"), or, on a log
 * axis, v is outside 0.001..99999 where plain numbers stay short. */
static bool needs_power(double v, bool logscale)
{
	char buf[32];

	if (v == 0)
		return false;
	if (logscale)
		return decade(v) < -3 || decade(v) > 4;
	snprintf(buf, sizeof buf, "%g", v);
	return strchr(buf, 'e') != NULL;
}

/* One notation for an axis: powers of ten when any label needs them. */
static bool axis_powers(const struct tick *t, int n, bool logscale)
{
	for (int i = 0; i < n; i++)
		if (t[i].label && needs_power(fabs(t[i].v), logscale))
			return true;
	return false;
}

/* "0.002", or with `powers` "2&#215;10^-3" / "10^-3" (superscript tspan). */
static void tick_label(FILE *f, double v, bool powers)
{
	double m;
	int k;

	if (!powers || v == 0) {
		fprintf(f, "%g", v);
		return;
	}
	k = decade(fabs(v));
	m = v / pow(10, k);
	if (fabs(m - 1) > 1e-6)
		fprintf(f, "%g&#215;", round(m * 1e6) / 1e6);
	fprintf(f, "10<tspan dy=\"-5\" font-size=\"8\">%d</tspan>", k);
}

static void axis_x(FILE *f, const struct svgplot *p, double top, double bottom)
{
	struct tick t[MAX_TICKS];
	int n = p->xlog ? log_ticks(p->x0, p->x1, t) : linear_ticks(p->x0, p->x1, p->xinteger, t);
	bool powers = axis_powers(t, n, p->xlog);

	for (int i = 0; i < n; i++) {
		double x = px_x(p, t[i].v);

		fprintf(f,
			"<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n",
			x, top, x, bottom, t[i].major ? "#d8d8d8" : "#efefef");
		fprintf(f,
			"<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n",
			x, bottom, x, bottom + (t[i].major ? 5 : 3));
		if (t[i].label) {
			fprintf(f,
				"<text class=\"xtick\" x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">",
				x, bottom + 16);
			tick_label(f, t[i].v, powers);
			fputs("</text>\n", f);
		}
	}
}

static void axis_y(FILE *f, const struct svgplot *p, double left, double right)
{
	struct tick t[MAX_TICKS];
	int n = p->ylog ? log_ticks(p->y0, p->y1, t) : linear_ticks(p->y0, p->y1, false, t);
	bool powers = axis_powers(t, n, p->ylog);

	for (int i = 0; i < n; i++) {
		double y = px_y(p, t[i].v);

		fprintf(f,
			"<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n",
			left, y, right, y, t[i].major ? "#d8d8d8" : "#efefef");
		fprintf(f,
			"<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n",
			left - (t[i].major ? 5 : 3), y, left, y);
		if (t[i].label) {
			fprintf(f,
				"<text class=\"ytick\" x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">",
				left - 7, y + 4);
			tick_label(f, t[i].v, powers);
			fputs("</text>\n", f);
		}
	}
}

void svgplot_begin(FILE *f, const struct svgplot *p)
{
	double l = p->ml, r = p->width - p->mr, t = p->mt, b = plot_bottom(p);

	clip_seq++;
	fprintf(f,
		"<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" width=\"%g\" height=\"%g\" "
		"viewBox=\"0 0 %g %g\" style=\"font-family:Helvetica,Arial,sans-serif;font-size:10px\"",
		p->width, p->height, p->width, p->height);
	if (p->id) {
		fputs(" id=\"", f);
		svgplot_escape(f, p->id);
		fputc('"', f);
	}
	fputs(">\n", f);
	fprintf(f,
		"<defs><clipPath id=\"dlclip%u\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
		"height=\"%.1f\"/></clipPath></defs>\n",
		clip_seq, l, t, r - l, b - t);
	fprintf(f, "<rect x=\"0\" y=\"0\" width=\"%g\" height=\"%g\" fill=\"#fff\"/>\n", p->width,
		p->height);
	axis_x(f, p, t, b);
	axis_y(f, p, l, r);
	fprintf(f,
		"<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
		"stroke=\"#333\"/>\n",
		l, t, r - l, b - t);
	if (p->title) {
		fprintf(f,
			"<text class=\"title\" x=\"%.1f\" y=\"16\" text-anchor=\"middle\" "
			"font-size=\"12\" font-weight=\"bold\">",
			(l + r) / 2);
		svgplot_escape(f, p->title);
		fputs("</text>\n", f);
	}
	if (p->xlabel) {
		fprintf(f, "<text class=\"xlabel\" x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">",
			(l + r) / 2, b + p->mb - 6);
		svgplot_escape(f, p->xlabel);
		fputs("</text>\n", f);
	}
	if (p->ylabel) {
		fprintf(f,
			"<text transform=\"translate(13,%.1f) rotate(-90)\" text-anchor=\"middle\">",
			(t + b) / 2);
		svgplot_escape(f, p->ylabel);
		fputs("</text>\n", f);
	}
}

static void style_attrs(FILE *f, const struct svgplot_style *s)
{
	fprintf(f, " stroke=\"%s\" stroke-width=\"%g\"", s->color, s->width > 0 ? s->width : 1.2);
	if (s->dash)
		fprintf(f, " stroke-dasharray=\"%s\"", s->dash);
}

void svgplot_line(FILE *f, const struct svgplot *p, const double *x, const double *y, size_t n,
		  const struct svgplot_style *s)
{
	bool pen = false;

	fprintf(f, "<path clip-path=\"url(#dlclip%u)\" fill=\"none\" stroke-linejoin=\"round\"",
		clip_seq);
	style_attrs(f, s);
	fputs(" d=\"", f);
	for (size_t i = 0; i < n; i++) {
		if (!drawable(p, x[i], y[i])) {
			pen = false;
			continue;
		}
		fprintf(f, "%s%.1f %.1f", pen ? " L" : " M", px_x(p, x[i]), px_y(p, y[i]));
		pen = true;
	}
	fputs("\"/>\n", f);
}

void svgplot_markers(FILE *f, const struct svgplot *p, const double *x, const double *y, size_t n,
		     double r, const struct svgplot_style *s)
{
	fprintf(f, "<g clip-path=\"url(#dlclip%u)\" fill=\"%s\">\n", clip_seq, s->color);
	for (size_t i = 0; i < n; i++)
		if (drawable(p, x[i], y[i]))
			fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%g\"/>\n", px_x(p, x[i]),
				px_y(p, y[i]), r);
	fputs("</g>\n", f);
}

void svgplot_errbars(FILE *f, const struct svgplot *p, const double *x, const double *lo,
		     const double *hi, size_t n, const struct svgplot_style *s)
{
	fprintf(f, "<g clip-path=\"url(#dlclip%u)\" fill=\"none\"", clip_seq);
	style_attrs(f, s);
	fputs(">\n", f);
	for (size_t i = 0; i < n; i++) {
		double xp, a, b;

		if (!drawable(p, x[i], lo[i]) || !drawable(p, x[i], hi[i]))
			continue;
		xp = px_x(p, x[i]);
		a = px_y(p, lo[i]);
		b = px_y(p, hi[i]);
		fprintf(f, "<path d=\"M%.1f %.1f V%.1f M%.1f %.1f h6 M%.1f %.1f h6\"/>\n", xp, a, b,
			xp - 3, a, xp - 3, b);
	}
	fputs("</g>\n", f);
}

void svgplot_vmark(FILE *f, const struct svgplot *p, double x, const char *label)
{
	double xp;

	if (!drawable(p, x, p->y0) || x < p->x0 || x > p->x1)
		return;
	xp = px_x(p, x);
	fprintf(f,
		"<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#888\" "
		"stroke-dasharray=\"1 3\"/>\n",
		xp, p->mt, xp, plot_bottom(p));
	if (label) {
		fprintf(f,
			"<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"8\" "
			"fill=\"#555\">",
			xp, p->mt - 3);
		svgplot_escape(f, label);
		fputs("</text>\n", f);
	}
}

/* Width of one legend column: the sample line, a gap, the longest name. */
static double legend_colw(const char *const *names, int n)
{
	size_t longest = 0;

	for (int i = 0; i < n; i++)
		if (strlen(names[i]) > longest)
			longest = strlen(names[i]);
	return 36 + CHAR_W * (double)longest;
}

void svgplot_legend_reserve(struct svgplot *p, const char *const *names, int n)
{
	double avail = p->width - 8;

	p->height -= p->legend_h;
	p->legend_rows = p->legend_cols = 0;
	p->legend_h = 0;
	if (n <= 0)
		return;
	p->legend_colw = legend_colw(names, n);
	p->legend_cols = (int)(avail / p->legend_colw);
	if (p->legend_cols < 1)
		p->legend_cols = 1;
	if (p->legend_cols > n)
		p->legend_cols = n;
	p->legend_rows = (n + p->legend_cols - 1) / p->legend_cols;
	p->legend_cols = (n + p->legend_rows - 1) / p->legend_rows; /* no empty column */
	p->legend_h = LEGEND_PAD + 6 + LEGEND_ROW * p->legend_rows + 2;
	p->height += p->legend_h;
}

void svgplot_legend(FILE *f, const struct svgplot *p, const char *const *names,
		    const struct svgplot_style *const *styles, int n)
{
	double w = p->legend_cols * p->legend_colw, x0, y0;

	if (n <= 0 || !p->legend_rows || n > p->legend_rows * p->legend_cols)
		return;
	/* centred under the plot area, kept inside the chart */
	x0 = (p->ml + p->width - p->mr) / 2 - w / 2;
	if (x0 + w > p->width - 4)
		x0 = p->width - 4 - w;
	if (x0 < 4)
		x0 = 4;
	y0 = p->height - p->legend_h + LEGEND_PAD;
	fprintf(f,
		"<g class=\"legend\"><rect class=\"legend-box\" x=\"%.1f\" y=\"%.1f\" "
		"width=\"%.1f\" height=\"%d\" fill=\"none\" stroke=\"#ccc\"/>\n",
		x0, y0, w, 6 + LEGEND_ROW * p->legend_rows);
	for (int i = 0; i < n; i++) {
		double x = x0 + (i / p->legend_rows) * p->legend_colw;
		double ly = y0 + 13 + LEGEND_ROW * (i % p->legend_rows);

		fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" fill=\"none\"",
			x + 5, ly - 3.5, x + 23, ly - 3.5);
		style_attrs(f, styles[i]);
		fprintf(f, "/>\n<text x=\"%.1f\" y=\"%.1f\">", x + 27, ly);
		svgplot_escape(f, names[i]);
		fputs("</text>\n", f);
	}
	fputs("</g>\n", f);
}

void svgplot_end(FILE *f, const struct svgplot *p)
{
	(void)p;
	fputs("</svg>\n", f);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * svgplot.h - small line charts as inline SVG, for the HTML report: linear
 * or logarithmic axes with "nice" ticks (1-2-5 steps, decades with minor
 * ticks), grid, axis labels, a title, polylines (broken at NAN and, on a
 * log axis, at values <= 0), markers, vertical error bars and a legend.
 *
 * The legend never sits on the data: svgplot_legend_reserve() makes room
 * for it below the x-axis label (the chart grows, the plot area keeps its
 * size), so no curve, marker or bar can be under it.  Each axis writes its
 * tick labels in one notation: plain numbers, or powers of ten for all of
 * them when any one would need an exponent.
 *
 * No JavaScript, no fonts to load, no external references: the SVG is
 * plain XML text that browsers render inline and that prints crisply.
 * Coordinates are written with one decimal (a chart is a few hundred
 * pixels wide), so output is byte-identical for identical data.  Each
 * chart's clip path gets the next number of a process-wide counter (ids
 * must be unique in a page), so charts are drawn from one thread at a time.
 *
 *     struct svgplot p;
 *     svgplot_init(&p, 560, 300);
 *     p.xlog = p.ylog = true; svgplot_range(&p, 1, 1e4, 1e-4, 1e-1);
 *     p.title = "..."; p.xlabel = "tau (s)"; p.ylabel = "deg/h";
 *     svgplot_legend_reserve(&p, names, 2);
 *     svgplot_begin(f, &p);
 *     svgplot_line(f, &p, x, y, n, &style);
 *     svgplot_legend(f, &p, names, styles, 2);
 *     svgplot_end(f, &p);
 */
#ifndef DL_SVGPLOT_H
#define DL_SVGPLOT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

struct svgplot_style {
	const char *color; /* CSS colour, e.g. "#0072b2" */
	const char *dash;  /* stroke-dasharray, NULL for solid */
	double width;      /* stroke width, px */
};

struct svgplot {
	double width, height;  /* px */
	double ml, mr, mt, mb; /* margins, px */
	double x0, x1, y0, y1; /* data range */
	bool xlog, ylog;
	bool xinteger; /* linear x ticks at whole numbers only */
	/* the legend's room below the x label (svgplot_legend_reserve) */
	int legend_rows, legend_cols;
	double legend_colw, legend_h; /* column width, reserved height, px */
	const char *title;            /* NULL: none */
	const char *xlabel, *ylabel;
	const char *id; /* id attribute of the <svg>, or NULL */
};

/* Zeroes p and sets the size and default margins.  Cannot fail. */
void svgplot_init(struct svgplot *p, double width, double height);

/* Sets the data range; widens an empty range and, on a log axis, clamps
 * to positive values.  Cannot fail. */
void svgplot_range(struct svgplot *p, double x0, double x1, double y0, double y1);

/* Expands [*lo, *hi] to take y[0..n) (finite values; positive ones only if
 * `logscale`).  Start with *lo = INFINITY, *hi = -INFINITY. */
void svgplot_extent(const double *y, size_t n, bool logscale, double *lo, double *hi);

/* Opens the <svg> and draws frame, grid, ticks, tick labels, axis labels
 * and title.  Cannot fail (write errors show in ferror(f)). */
void svgplot_begin(FILE *f, const struct svgplot *p);

/* A polyline through (x[i], y[i]) clipped to the plot area. */
void svgplot_line(FILE *f, const struct svgplot *p, const double *x, const double *y, size_t n,
		  const struct svgplot_style *s);

/* Circle markers of radius r at (x[i], y[i]) (filled with the colour). */
void svgplot_markers(FILE *f, const struct svgplot *p, const double *x, const double *y, size_t n,
		     double r, const struct svgplot_style *s);

/* Vertical bars from lo[i] to hi[i] at x[i], with short caps. */
void svgplot_errbars(FILE *f, const struct svgplot *p, const double *x, const double *lo,
		     const double *hi, size_t n, const struct svgplot_style *s);

/* A dotted vertical marker line at x with a small label at the top. */
void svgplot_vmark(FILE *f, const struct svgplot *p, double x, const char *label);

/* Makes room for a legend of names[0..n) below the x-axis label: entries
 * in as many columns as the chart's width takes (filled column by column,
 * so n/2 before and n/2 after entries stand in two columns), p->height
 * grows by the rows it needs.  Call before svgplot_begin; n <= 0: none. */
void svgplot_legend_reserve(struct svgplot *p, const char *const *names, int n);

/* Draws the legend (a <g class="legend"> with a <rect class="legend-box">
 * around it) in the room svgplot_legend_reserve made for the same names;
 * draws nothing when no room was made. */
void svgplot_legend(FILE *f, const struct svgplot *p, const char *const *names,
		    const struct svgplot_style *const *styles, int n);

/* Closes the <svg>. */
void svgplot_end(FILE *f, const struct svgplot *p);

/* Writes s with &, <, >, " escaped (for text and attribute values). */
void svgplot_escape(FILE *f, const char *s);

#endif

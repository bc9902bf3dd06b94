/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * reporthtml.c - renders a gathered report (report.h) as one
 * self-contained HTML page: inline CSS (screen and A4 print), inline SVG
 * charts (svgplot.h), no scripts and no external references.  Table 9 is
 * written by the peak-table formatter (peakfmt.c), the gyro tables from
 * the same result tables `ditherlab accuracy` and `allan` print, so the
 * numbers are theirs.  Every table carries an id and every header cell a
 * data-col name (the list is in the README, t053 holds the page to it),
 * for tests and for anyone who scrapes the page.
 *
 * Written for a reader who prints it: everything fits the A4 text column
 * (header cells wrap, wide tables use small type), legends stand under
 * their charts (svgplot), Figure 7 is the paper's 3 x 3 array and an
 * unchanged same-direction table folds to one line.
 */
#include "report.h"
#include "identhtml.h"
#include "reportident.h"
#include "svgplot.h"
#include "../common/outfile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define C_BEFORE "#0072b2"
#define C_AFTER "#d55e00"
#define N_DASH 4
/* Chart widths: three small or two half charts in a row (1 px borders,
 * 4 px gaps) fit the 186 mm - 2 x 2 mm print column, 688 px. */
#define SMALL_W 224
#define HALF_W 340

static const char *const dashes[N_DASH] = { NULL, "6 3", "2 2", "8 3 2 3" };

static const char css[] =
	"body{font-family:Helvetica,Arial,sans-serif;font-size:10.5pt;color:#222;max-width:190mm;"
	"margin:1.5em auto;padding:0 1em;line-height:1.35}\n"
	"h1{font-size:17pt;margin:0 0 .2em}h2{font-size:13pt;border-bottom:2px solid #0072b2;"
	"padding-bottom:2px;margin-top:1.6em;break-after:avoid}\n"
	"h3{font-size:11pt;margin:1.1em 0 .3em;break-after:avoid}h4{font-size:10pt;margin:.8em 0 .3em;"
	"break-after:avoid}\n"
	"table{border-collapse:collapse;margin:.4em 0 .6em;font-size:8.5pt;break-inside:auto}\n"
	"th,td{border:1px solid #bbb;padding:2px 6px;text-align:right;vertical-align:top;white-space:nowrap}\n"
	"th,td.w,th.w,td.mono{white-space:normal}\n"
	"#quality-table,#runs{font-size:7.5pt}#quality-table td,#quality-table th,#runs td,#runs th"
	"{padding:2px 3px}\n"
	"th{background:#eef3f8;font-weight:600}tr{break-inside:avoid}\n"
	"td.l,th.l{text-align:left}td.bad{background:#fde6d8}td.good{background:#e3f3e6}\n"
	".sub{color:#555;margin:0 0 .8em}.note{color:#555;font-size:8.5pt}\n"
	".verdict{border:1px solid #0072b2;background:#f3f8fc;padding:.5em 1em;margin:.6em 0}\n"
	".verdict li{margin:.2em 0}.verdict b{color:#0b3d66}\n"
	".charts{display:flex;flex-wrap:wrap;gap:4px}.charts svg,.grid svg{break-inside:avoid}\n"
	".grid{display:grid;gap:4px;justify-content:start}\n"
	"svg.chart{border:1px solid #ddd;background:#fff}\n"
	".mono{font-family:Menlo,Consolas,monospace;font-size:7.5pt;word-break:break-all}\n"
	".key{display:inline-block;width:14px;height:3px;vertical-align:middle;margin:0 4px;"
	"overflow:hidden;font-size:3px;line-height:3px}\n"
	"section{break-inside:auto}\n"
	"@page{size:A4;margin:14mm 12mm}\n"
	"@media print{body{margin:0;padding:0 2mm;max-width:none;font-size:9.5pt}h2{break-before:auto}"
	".verdict{break-inside:avoid}}\n";

static void esc(FILE *f, const char *s)
{
	svgplot_escape(f, s);
}

/* The file name after the last '/'. */
static const char *base(const char *path)
{
	const char *s = strrchr(path, '/');

	return s ? s + 1 : path;
}

static const char *side_name(enum rpt_side s)
{
	return s == RPT_BEFORE ? "before" : "after";
}

static const char *or_dash(const char *s)
{
	return s && *s ? s : "-";
}

static void td_text(FILE *f, const char *cls, const char *s)
{
	fprintf(f, "<td%s%s%s>", cls ? " class=\"" : "", cls ? cls : "", cls ? "\"" : "");
	esc(f, or_dash(s));
	fputs("</td>", f);
}

static void duration_text(char *buf, size_t n, double s)
{
	int h = (int)(s / 3600), m = (int)(fmod(s, 3600) / 60);

	if (h)
		snprintf(buf, n, "%dh %02dm %02.0fs", h, m, floor(fmod(s, 60)));
	else if (m)
		snprintf(buf, n, "%dm %02.0fs", m, floor(fmod(s, 60)));
	else
		snprintf(buf, n, "%.2f s", s);
}

static const struct svgplot_style *style_of(enum rpt_side side, int k, double width)
{
	static struct svgplot_style st[2][N_DASH];

	for (int s = 0; s < 2; s++)
		for (int d = 0; d < N_DASH; d++) {
			st[s][d].color = s ? C_AFTER : C_BEFORE;
			st[s][d].dash = dashes[d];
			st[s][d].width = width;
		}
	return &st[side][k % N_DASH];
}

/* ------------------------------------------------------------ result tables */

/* "before_deg_h" -> "before (deg/h)"; the raw name goes into data-col. */
static void col_label(FILE *f, const char *c)
{
	static const struct {
		const char *suffix, *unit;
	} units[] = {
		{ "_deg_h_rt_h", " (&#176;/h/&#8730;h)" },
		{ "_deg_rt_h", " (&#176;/&#8730;h)" },
		{ "_deg_h", " (&#176;/h)" },
		{ "_s", " (s)" },
	};
	size_t n = strlen(c);

	for (size_t u = 0; u < sizeof units / sizeof units[0]; u++) {
		size_t k = strlen(units[u].suffix);

		if (n > k && !strcmp(c + n - k, units[u].suffix)) {
			for (size_t i = 0; i < n - k; i++)
				fputc(c[i] == '_' ? ' ' : c[i], f);
			fputs(units[u].unit, f);
			return;
		}
	}
	for (size_t i = 0; i < n; i++)
		fputc(c[i] == '_' ? ' ' : c[i], f);
}

static bool is_number(const char *s)
{
	char *end;

	if (!*s)
		return false;
	strtod(s, &end);
	return !*end;
}

/* A result table with its notes; `input` columns show the file's base name
 * with the path as a tooltip. */
static void restab_html(FILE *f, const struct restab *t, const char *id)
{
	const char *title;
	int nc;
	size_t nr;

	restab_shape(t, &title, &nc, &nr);
	fprintf(f, "<table id=\"%s\">\n<tr>", id);
	for (int c = 0; c < nc; c++) {
		fprintf(f, "<th data-col=\"%s\"%s>", restab_col(t, c),
			strcmp(restab_col(t, c), "input") && strcmp(restab_col(t, c), "gyro") &&
					strcmp(restab_col(t, c), "trend")
				? ""
				: " class=\"l\"");
		col_label(f, restab_col(t, c));
		fputs("</th>", f);
	}
	fputs("</tr>\n", f);
	for (size_t r = 0; r < nr; r++) {
		fputs("<tr>", f);
		for (int c = 0; c < nc; c++) {
			const char *v = restab_cell(t, r, c);

			if (!strcmp(restab_col(t, c), "input")) {
				fputs("<td class=\"l\" title=\"", f);
				esc(f, v);
				fputs("\">", f);
				esc(f, base(v));
				fputs("</td>", f);
			} else if (!strcmp(restab_col(t, c), "trend")) {
				td_text(f,
					!strcmp(v, "Improvement")   ? "l good"
					: !strcmp(v, "Degradation") ? "l bad"
								    : "l",
					v);
			} else {
				td_text(f, is_number(v) ? NULL : "l", v);
			}
		}
		fputs("</tr>\n", f);
	}
	fputs("</table>\n", f);
	for (int i = 0; i < restab_nnotes(t); i++) {
		fputs("<p class=\"note\">", f);
		esc(f, restab_note_text(t, i));
		fputs("</p>\n", f);
	}
}

/* ------------------------------------------------------------ header */

static void section_header(FILE *f, const struct report *r)
{
	fputs("<header>\n<h1>", f);
	esc(f, r->title);
	fprintf(f,
		"</h1>\n<p class=\"sub\">Report made %s by ditherlab %s. Before: ", r->created_utc,
		DITHERLAB_VERSION);
	for (int s = 0, k; s < 2; s++) {
		k = 0;
		for (int i = 0; i < r->n_runs; i++)
			if (r->run[i].side == (enum rpt_side)s) {
				fputs(k++ ? ", " : "", f);
				esc(f, base(r->run[i].path));
			}
		fputs(s ? ".</p>\n" : "; after: ", f);
	}
	fputs("<table id=\"runs\">\n<tr><th data-col=\"run\" class=\"l\">run</th><th data-col=\"side\" class=\"l\">side</th>"
	      "<th data-col=\"label\" class=\"l\">label</th><th data-col=\"imu_serial\" class=\"l\">IMU serial</th><th data-col=\"test\">test</th>"
	      "<th data-col=\"start_utc\" class=\"l\">start (UTC)</th><th data-col=\"duration\">duration</th><th data-col=\"operator\" class=\"l\">operator</th>"
	      "<th data-col=\"location\" class=\"l\">location</th><th data-col=\"temperature_C\">temp. (&#176;C)</th><th data-col=\"notes\" class=\"l\">notes</th></tr>\n",
	      f);
	for (int i = 0; i < r->n_runs; i++) {
		const struct rpt_run *u = &r->run[i];
		const struct rf_run_info *ri = &u->meta.run;
		char dur[64];

		duration_text(dur, sizeof dur, u->duration_s);
		fputs("<tr>", f);
		td_text(f, "l", base(u->path));
		td_text(f, "l", side_name(u->side));
		td_text(f, "l", ri->label);
		td_text(f, "l", ri->imu_serial);
		td_text(f, NULL, ri->test_number);
		td_text(f, "l", u->meta.start_iso);
		td_text(f, NULL, dur);
		td_text(f, "l", ri->operator_name);
		td_text(f, "l", ri->location);
		if (isnan(ri->temperature_C))
			fputs("<td>-</td>", f);
		else
			fprintf(f, "<td>%.1f</td>", ri->temperature_C);
		td_text(f, "l w", ri->description);
		fputs("</tr>\n", f);
	}
	fputs("</table>\n</header>\n", f);
}

/* ------------------------------------------------------------ verdict */

static void verdict_vib(FILE *f, const struct report *r)
{
	const char *head;

	if (!r->n_vib) {
		fputs("<li>No pair of runs with dither spectra: no coupled-vibration comparison "
		      "(see Data quality).</li>\n",
		      f);
		return;
	}
	if (r->coupled_total && r->coupled_over_half * 2 > r->coupled_total)
		head = "After couples less";
	else if (r->coupled_attenuated * 2 > r->coupled_total)
		head = "After couples somewhat less";
	else
		head = "After does not couple less";
	fprintf(f,
		"<li id=\"verdict-coupled\"><b>%s:</b> <span class=\"n-over-half\">%d</span> of "
		"<span class=\"n-coupled\">%d</span> coupled components reduced by more than 50%%, "
		"<span class=\"n-attenuated\">%d</span> reduced at all",
		head, r->coupled_over_half, r->coupled_total, r->coupled_attenuated);
	if (r->coupled_max > 0)
		fprintf(f, "; largest reduction <span class=\"max-reduction\">%.1f</span>%%",
			round(r->coupled_max * 1000) / 10);
	else /* a negative "largest reduction" would read as a result */
		fprintf(f,
			"; none reduced: the smallest increase is after = <span "
			"class=\"min-increase\">%.3g</span> &#215; before",
			1 - r->coupled_max);
	if (r->n_vib > 1)
		fprintf(f, " (%d test pairs)", r->n_vib);
	fputs(" (Table 9).</li>\n", f);
	for (int i = 0; i < r->n_vib; i++)
		if (r->vib[i].n_detected < r->vib[i].table.n_coupled)
			fprintf(f,
				"<li>Pair %d: %d of %d coupled components stand less than 10 dB over "
				"the spectrum floor before; their amplitudes are noise estimates.</li>\n",
				i + 1, r->vib[i].table.n_coupled - r->vib[i].n_detected,
				r->vib[i].table.n_coupled);
}

/* Mean ARW of gyro g over the runs of one side with gyro statistics. */
static double mean_arw(const struct report *r, enum rpt_side side, int g)
{
	double sum = 0;
	int n = 0;

	for (int i = 0; i < r->n_runs; i++)
		if (r->run[i].side == side && r->run[i].gyro && g < r->run[i].n_g &&
		    isfinite(r->run[i].g[g].fit.coef[NOISE_ARW])) {
			sum += r->run[i].g[g].fit.coef[NOISE_ARW];
			n++;
		}
	return n ? sum / n : NAN;
}

/* Significant digits (3 or more, up to 7) that print two different
 * values differently, so "a -> b" never shows a change as none. */
static int sig_digits(double a, double b)
{
	char x[32], y[32];
	int d = 3;

	for (; d < 7 && a != b; d++) {
		snprintf(x, sizeof x, "%.*g", d, a);
		snprintf(y, sizeof y, "%.*g", d, b);
		if (strcmp(x, y))
			break;
	}
	return d;
}

static void verdict_gyro(FILE *f, const struct report *r)
{
	int imp = r->t10_trend[TREND_IMPROVEMENT], ng;

	if (!r->n_t10) {
		fputs("<li>No pair of runs with enough gyro data: no accuracy comparison "
		      "(see Data quality).</li>\n",
		      f);
		return;
	}
	ng = r->n_t10 / r->n_t10_pairs;
	fprintf(f,
		"<li id=\"verdict-gyro\"><b>Gyro accuracy <span class=\"gyro-verdict\">%s</span>:"
		"</b> the mean accuracy over the tests improved on <span class=\"n-gyros-improved\">%d"
		"</span> of %d gyros, got worse on <span class=\"n-gyros-degraded\">%d</span>; per "
		"comparison improved on <span class=\"n-improved\">%d</span> of <span "
		"class=\"n-compared\">%d</span>, small perturbation on <span class=\"n-small\">%d"
		"</span>, degraded on <span class=\"n-degraded\">%d</span> (Table 10, threshold %g "
		"\xc2\xb0/h). Rule: better after when every gyro's mean accuracy improved by at least "
		"the threshold, worse after when every gyro's got worse by more, about the same when "
		"none moved by more, else mixed.</li>\n",
		rpt_verdict_name(r->gyro_verdict), r->gyro_trend[TREND_IMPROVEMENT], ng,
		r->gyro_trend[TREND_DEGRADATION], imp, r->n_t10, r->t10_trend[TREND_SMALL],
		r->t10_trend[TREND_DEGRADATION], r->opt.threshold);
	fputs("<li><b>Angle random walk</b> (five-term fit, mean before \xe2\x86\x92 after):", f);
	for (int g = 0; g < ng; g++) {
		double b = mean_arw(r, RPT_BEFORE, g), a = mean_arw(r, RPT_AFTER, g);
		int d = sig_digits(b, a);

		fprintf(f, "%s %s %.*g \xe2\x86\x92 %.*g", g ? ";" : "", r->t10[g].gyro, d, b, d,
			a);
	}
	fputs(" \xc2\xb0/\xe2\x88\x9ah.</li>\n", f);
}

static void verdict_model(FILE *f, const struct report *r)
{
	int lower = 0, n = 0, ng = r->m[0].n_gyros;
	double sum = 0;

	if (!r->model)
		return;
	for (int i = 0; i < ng; i++)
		for (int j = 0; j < ng; j++)
			if (i != j) {
				double d = r->m[1].peak_dB[i][j] - r->m[0].peak_dB[i][j];
				lower += d < 0;
				sum += d;
				n++;
			}
	fprintf(f,
		"<li><b>Model:</b> the after build's coupled response peaks are lower on "
		"%d of %d (mean change %+.1f dB, Table 4).</li>\n",
		lower, n, n ? sum / n : 0);
}

static void verdict_quality(FILE *f, const struct report *r)
{
	double worst = 1;
	int wr = -1, wg = 0, unclean = 0;
	int64_t gaps = 0;
	char name[32];

	for (int i = 0; i < r->n_runs; i++) {
		const struct rpt_run *u = &r->run[i];

		unclean += !u->meta.closed_cleanly;
		gaps += u->n_gaps;
		for (int k = 0; k < u->n_points + u->n_gyros; k++)
			if (u->complete[k] < worst) {
				worst = u->complete[k];
				wr = i;
				wg = k < u->n_points ? k + 1 : RF_GROUP_GYRO_BASE + k - u->n_points;
			}
	}
	fprintf(f, "<li><b>Data:</b> %d run%s, %s; %lld gap%s", r->n_runs,
		r->n_runs == 1 ? "" : "s",
		unclean ? "some NOT closed cleanly" : "all closed cleanly", (long long)gaps,
		gaps == 1 ? "" : "s");
	if (wr >= 0) {
		rf_group_name(wg, name, sizeof name);
		fprintf(f, "; lowest completeness %.3f%% (", 100 * worst);
		esc(f, base(r->run[wr].path));
		fprintf(f, ", %s)", name);
	} else {
		fputs("; every channel group 100% complete", f);
	}
	fputs(".</li>\n", f);
}

static void section_verdict(FILE *f, const struct report *r)
{
	fputs("<section id=\"summary\">\n<h2>Summary</h2>\n<div class=\"verdict\"><ul>\n", f);
	verdict_vib(f, r);
	verdict_gyro(f, r);
	verdict_model(f, r);
	verdict_quality(f, r);
	fputs("</ul></div>\n</section>\n", f);
}

/* ------------------------------------------------------------ data quality */

/* A completeness cell: "100" when whole (short, so 8 points and 3 gyros
 * fit the page), else the percentage to 0.01 marked bad; NAN: "-". */
static void completeness_cell(FILE *f, double c)
{
	if (isnan(c))
		fputs("<td>-</td>", f);
	else if (c >= 1)
		fputs("<td>100</td>", f);
	else
		fprintf(f, "<td class=\"bad\">%.2f</td>", 100 * c);
}

static void quality_row(FILE *f, const struct rpt_run *u, int max_points, int max_gyros)
{
	uint64_t rejected = 0;
	char dur[64];

	for (int c = 1; c < RF_FRAMES_NCAUSES; c++)
		rejected += u->frames[c];
	duration_text(dur, sizeof dur, u->duration_s);
	fputs("<tr>", f);
	td_text(f, "l", base(u->path));
	td_text(f, NULL, dur);
	fprintf(f, "<td>%g</td>", u->meta.sample_rate_Hz);
	for (int p = 0; p < max_points; p++)
		completeness_cell(f, p < u->n_points ? u->complete[p] : NAN);
	for (int g = 0; g < max_gyros; g++)
		completeness_cell(f, g < u->n_gyros && u->meta.n_rlg_seconds
					     ? u->complete[u->n_points + g]
					     : NAN);
	fprintf(f, "<td>%d</td><td>%llu</td><td", u->n_gaps,
		(unsigned long long)u->frames[RF_FRAMES_STORED]);
	for (int c = 1, k = 0; c < RF_FRAMES_NCAUSES; c++)
		if (u->frames[c])
			fprintf(f, "%s%s %llu", k++ ? ", " : " class=\"bad\" title=\"",
				rf_frame_cause_names[c], (unsigned long long)u->frames[c]);
	fprintf(f, "%s>%llu</td>", rejected ? "\"" : "", (unsigned long long)rejected);
	fprintf(f, "<td class=\"l%s\">%s</td></tr>\n", u->meta.closed_cleanly ? "" : " bad",
		u->meta.closed_cleanly ? "yes" : "NO");
}

static void quality_uses(FILE *f, const struct report *r)
{
	fputs("<table id=\"run-use\">\n<tr><th data-col=\"run\" class=\"l\">run</th><th data-col=\"spectra\" class=\"l\">dither spectra "
	      "(Table 9)</th><th data-col=\"gyro\" class=\"l\">gyro statistics (Table 10, Allan)</th></tr>\n",
	      f);
	for (int i = 0; i < r->n_runs; i++) {
		const struct rpt_run *u = &r->run[i];
		char gy[RPT_NOTE + 64];

		if (u->gyro)
			snprintf(gy, sizeof gy, "used: %d gyros, %lld s", u->n_g,
				 (long long)u->meta.n_rlg_seconds);
		fputs("<tr>", f);
		td_text(f, "l", base(u->path));
		td_text(f, "l w", u->vib ? "used" : u->vib_note);
		td_text(f, "l w", u->gyro ? gy : u->gyro_note);
		fputs("</tr>\n", f);
	}
	fputs("</table>\n", f);
}

static void quality_gaps(FILE *f, const struct report *r)
{
	bool any = false;

	for (int i = 0; i < r->n_runs; i++)
		any |= r->run[i].n_gaps > 0;
	if (!any)
		return;
	fputs("<h3>Gaps</h3>\n<table id=\"gaps\">\n<tr><th data-col=\"run\" class=\"l\">run</th><th data-col=\"group\" class=\"l\">"
	      "group</th><th data-col=\"from_s\">from (s)</th><th data-col=\"missing\">missing</th></tr>\n",
	      f);
	for (int i = 0; i < r->n_runs; i++) {
		const struct rpt_run *u = &r->run[i];

		for (int k = 0; k < u->n_gaps && k < RPT_MAX_GAPS_SHOWN; k++) {
			const struct rf_gap *g = &u->gaps[k];
			bool gyro = g->group >= RF_GROUP_GYRO_BASE;
			double rate = gyro ? u->meta.rlg_rate_Hz : u->meta.sample_rate_Hz;
			char name[32];

			rf_group_name(g->group, name, sizeof name);
			fputs("<tr>", f);
			td_text(f, "l", base(u->path));
			td_text(f, "l", name);
			fprintf(f, "<td>%.3f</td><td>%lld %s</td></tr>\n",
				rate > 0 ? g->first / rate : 0, (long long)g->count,
				gyro ? "s" : "samples");
		}
		if (u->n_gaps > RPT_MAX_GAPS_SHOWN)
			fprintf(f,
				"<tr><td class=\"l\" colspan=\"4\">... %d more gaps in %s</td></tr>\n",
				u->n_gaps - RPT_MAX_GAPS_SHOWN, base(u->path));
	}
	fputs("</table>\n", f);
}

static void quality_events(FILE *f, const struct report *r)
{
	bool any = false;

	for (int i = 0; i < r->n_runs; i++)
		any |= r->run[i].n_events > 0;
	if (!any)
		return;
	fputs("<h3>Events and notes</h3>\n<table id=\"events\">\n<tr><th data-col=\"run\" class=\"l\">run</th>"
	      "<th data-col=\"time_s\">time (s)</th><th data-col=\"kind\" class=\"l\">kind</th><th data-col=\"text\" class=\"l\">text</th></tr>\n",
	      f);
	for (int i = 0; i < r->n_runs; i++) {
		const struct rpt_run *u = &r->run[i];

		for (int k = 0; k < u->n_events && k < RPT_MAX_EVENTS_SHOWN; k++) {
			fputs("<tr>", f);
			td_text(f, "l", base(u->path));
			fprintf(f, "<td>%.3f</td>", u->events[k].time_s);
			td_text(f, "l", u->events[k].kind);
			td_text(f, "l w", u->events[k].text);
			fputs("</tr>\n", f);
		}
		if (u->n_events > RPT_MAX_EVENTS_SHOWN)
			fprintf(f,
				"<tr><td class=\"l\" colspan=\"4\">... %d more events in %s</td></tr>\n",
				u->n_events - RPT_MAX_EVENTS_SHOWN, base(u->path));
	}
	fputs("</table>\n", f);
}

static void section_quality(FILE *f, const struct report *r)
{
	int mp = 0, mg = 0;

	for (int i = 0; i < r->n_runs; i++) {
		if (r->run[i].n_points > mp)
			mp = r->run[i].n_points;
		if (r->run[i].n_gyros > mg)
			mg = r->run[i].n_gyros;
	}
	fputs("<section id=\"quality\">\n<h2>Data quality</h2>\n<p>Completeness per channel group "
	      "(received / expected samples, %) as the run file records it; frames rejected are "
	      "duplicates, late, unknown, malformed, error and dropped frames together.</p>\n"
	      "<table id=\"quality-table\">\n<tr><th data-col=\"run\" class=\"l\">run</th><th data-col=\"duration\" class=\"w\">duration</th>"
	      "<th data-col=\"rate_Hz\">S/s</th>",
	      f);
	for (int p = 1; p <= mp; p++)
		fprintf(f, "<th data-col=\"P%d\">P%d</th>", p, p);
	for (int g = 1; g <= mg; g++)
		fprintf(f, "<th data-col=\"G%d\">G%d</th>", g, g);
	fputs("<th data-col=\"gaps\">gaps</th><th data-col=\"frames_stored\" class=\"w\">frames stored</th><th data-col=\"frames_rejected\" class=\"w\">frames rejected</th>"
	      "<th data-col=\"closed\" class=\"l\">closed</th></tr>\n",
	      f);
	for (int i = 0; i < r->n_runs; i++)
		quality_row(f, &r->run[i], mp, mg);
	fputs("</table>\n<h3>What each run shows</h3>\n", f);
	quality_uses(f, r);
	quality_gaps(f, r);
	quality_events(f, r);
	fputs("</section>\n", f);
}

/* ------------------------------------------------------------ Table 9 */

static void pair_heading(FILE *f, const struct report *r, int before, int after, const char *what,
			 int k)
{
	fprintf(f, "<h3>%s %d: ", what, k);
	esc(f, base(r->run[before].path));
	fputs(" (before) vs ", f);
	esc(f, base(r->run[after].path));
	fputs(" (after)</h3>\n", f);
}

static void section_table9(FILE *f, const struct report *r)
{
	if (!r->n_vib)
		return;
	fputs("<h2 id=\"coupled\">Coupled-vibration peaks (Table 9)</h2>\n<p>For each measuring axis "
	      "the amplitude of the coupled dither component (the gyro whose sensitive axis it is) and "
	      "of the same-direction components, peak m/s&sup2;, estimated exactly for a sinusoid from "
	      "the Welch spectrum; reduction ratio = (before &#8722; after) / before.</p>\n",
	      f);
	for (int i = 0; i < r->n_vib; i++) {
		const struct rpt_vib *v = &r->vib[i];
		char id[32];

		snprintf(id, sizeof id, "table9-%d", i + 1);
		fprintf(f, "<section id=\"%s\">\n", id);
		pair_heading(f, r, v->before, v->after, "Test pair", i + 1);
		pk_table_write_html_fragment(f, &v->table, 4, id);
		if (v->n_detected < v->table.n_coupled) {
			fputs("<p class=\"note\">Less than 10 dB over the spectrum floor before "
			      "(amplitude is a noise estimate):",
			      f);
			for (int k = 0; k < v->table.n_rows; k++)
				if (v->table.rows[k].coupled && !v->detected[k])
					fprintf(f, " %s", v->table.rows[k].name);
			fputs(".</p>\n", f);
		}
		fputs("</section>\n", f);
	}
}

/* ------------------------------------------------------------ spectra */

/* The frequency band the overlays show: the dither components +- 30 Hz. */
static void overlay_band(const struct rpt_vib *v, double *lo, double *hi)
{
	*lo = INFINITY;
	*hi = -INFINITY;
	for (int k = 0; k < v->table.n_rows; k++) {
		double f0 = v->table.rows[k].nominal_Hz;
		if (f0 < *lo)
			*lo = f0;
		if (f0 > *hi)
			*hi = f0;
	}
	*lo = floor((*lo - 30) / 10) * 10;
	*hi = ceil((*hi + 30) / 10) * 10;
	if (*lo < 0)
		*lo = 0;
}

static void overlay_chart(FILE *f, const struct rpt_vib *v, const struct specfile *b,
			  const struct specfile *a, int cb, double lo, double hi)
{
	const struct specfile *s[2] = { b, a };
	const double *y[2];
	size_t k0 = 0, k1 = 0;
	double ylo = INFINITY, yhi = -INFINITY;
	int ca = -1;
	struct svgplot p;
	char title[64];
	const struct svgplot_style *st[2] = { style_of(RPT_BEFORE, 0, 1),
					      style_of(RPT_AFTER, 0, 1) };
	const char *names[2] = { "before", "after" };

	for (int c = 0; c < a->n_channels; c++)
		if (!strcmp(a->ch[c].name, b->ch[cb].name))
			ca = c;
	if (ca < 0)
		return;
	while (k0 < b->n_lines && b->freq_Hz[k0] < lo)
		k0++;
	for (k1 = k0; k1 < b->n_lines && b->freq_Hz[k1] <= hi; k1++)
		;
	y[0] = b->peak + (size_t)cb * b->n_lines;
	y[1] = a->peak + (size_t)ca * a->n_lines;
	svgplot_extent(y[0] + k0, k1 - k0, true, &ylo, &yhi);
	svgplot_extent(y[1] + k0, k1 > a->n_lines ? 0 : k1 - k0, true, &ylo, &yhi);
	if (ylo < yhi * 1e-5)
		ylo = yhi * 1e-5;
	svgplot_init(&p, SMALL_W, 172);
	p.ml = 50;
	p.mt = 32;
	p.mb = 32;
	p.ylog = true;
	svgplot_range(&p, lo, hi, ylo / 1.5, yhi * 3);
	snprintf(title, sizeof title, "point %d, %c-axis", b->ch[cb].point, b->ch[cb].axis - 32);
	p.title = title;
	p.xlabel = "frequency (Hz)";
	p.ylabel = "m/s\xc2\xb2 peak";
	svgplot_legend_reserve(&p, names, 2);
	svgplot_begin(f, &p);
	for (int k = 0; k < v->table.n_rows; k++)
		if (v->table.rows[k].channel == cb)
			svgplot_vmark(f, &p, v->table.rows[k].nominal_Hz,
				      v->table.rows[k].coupled ? "coupled" : NULL);
	for (int i = 0; i < 2; i++)
		svgplot_line(f, &p, s[i]->freq_Hz + k0, y[i] + k0,
			     k1 <= s[i]->n_lines ? k1 - k0 : 0, st[i]);
	svgplot_legend(f, &p, names, st, 2);
	svgplot_end(f, &p);
}

static void section_spectra(FILE *f, const struct report *r)
{
	if (!r->n_vib)
		return;
	fputs("<h2 id=\"spectra\">Spectra before and after (Figure 11)</h2>\n", f);
	for (int i = 0; i < r->n_vib; i++) {
		const struct rpt_vib *v = &r->vib[i];
		const struct specfile *b = &r->run[v->before].spec, *a = &r->run[v->after].spec;
		double lo, hi;

		overlay_band(v, &lo, &hi);
		fprintf(f, "<section id=\"spectra-%d\">\n", i + 1);
		pair_heading(f, r, v->before, v->after, "Test pair", i + 1);
		fprintf(f,
			"<p>Peak-amplitude spectra, %s window, %g Hz lines, %g&#8211;%g Hz; dotted "
			"lines mark the dither components of Table 9. <span class=\"key\" "
			"style=\"background:%s\">&nbsp;</span>before <span class=\"key\" "
			"style=\"background:%s\">&nbsp;</span>after</p>\n<div class=\"charts\">\n",
			b->window, b->resolution_Hz, lo, hi, C_BEFORE, C_AFTER);
		for (int c = 0; c < b->n_channels; c++)
			overlay_chart(f, v, b, a, c, lo, hi);
		fputs("</div>\n</section>\n", f);
	}
}

/* ------------------------------------------------------------ gyro accuracy */

/* Runs of one side with gyro statistics, in the order of the Table 10
 * pairs (by test number when the runs carry one). */
static int gyro_runs(const struct report *r, enum rpt_side side, const struct rpt_run **out)
{
	for (int i = 0; i < r->n_t10_pairs; i++)
		out[i] = &r->run[r->gyro_run[side][i]];
	return r->n_t10_pairs;
}

/* Figure 12: accuracy of gyro g per test, before and after, with intervals. */
static void accuracy_chart(FILE *f, const struct report *r, int g)
{
	const struct rpt_run **u = dl_malloc((r->n_runs + 1) * sizeof *u);
	int n = 0;
	double *x = dl_malloc((r->n_runs + 1) * 4 * sizeof *x), *y = x + r->n_runs + 1;
	double *lo = y + r->n_runs + 1, *hi = lo + r->n_runs + 1, ylo = INFINITY, yhi = -INFINITY;
	struct svgplot p;
	char title[200];
	const char *names[2] = { "before", "after" };
	const struct svgplot_style *st[2] = { style_of(RPT_BEFORE, 0, 1.4),
					      style_of(RPT_AFTER, 0, 1.4) };

	svgplot_init(&p, SMALL_W, 190);
	for (int s = 0; s < 2; s++) {
		n = gyro_runs(r, (enum rpt_side)s, u);
		for (int i = 0; i < n; i++) {
			y[i] = u[i]->g[g].acc.accuracy;
			lo[i] = u[i]->g[g].acc.lo;
			hi[i] = u[i]->g[g].acc.hi;
		}
		svgplot_extent(lo, n, false, &ylo, &yhi);
		svgplot_extent(hi, n, false, &ylo, &yhi);
	}
	p.xinteger = true;
	svgplot_range(&p, 0.5, n + 0.5, ylo - 0.1 * (yhi - ylo), yhi + 0.35 * (yhi - ylo));
	snprintf(title, sizeof title, "%s accuracy per test", r->t10[g].gyro);
	p.title = title;
	p.xlabel = "test";
	p.ylabel = "accuracy (\xc2\xb0/h)";
	p.ml = 66;
	svgplot_legend_reserve(&p, names, 2);
	svgplot_begin(f, &p);
	for (int s = 0; s < 2; s++) {
		n = gyro_runs(r, (enum rpt_side)s, u);
		for (int i = 0; i < n; i++) {
			x[i] = i + 1 + (s ? 0.08 : -0.08);
			y[i] = u[i]->g[g].acc.accuracy;
			lo[i] = u[i]->g[g].acc.lo;
			hi[i] = u[i]->g[g].acc.hi;
		}
		svgplot_errbars(f, &p, x, lo, hi, n, st[s]);
		svgplot_line(f, &p, x, y, n, st[s]);
		svgplot_markers(f, &p, x, y, n, 3, st[s]);
	}
	svgplot_legend(f, &p, names, st, 2);
	svgplot_end(f, &p);
	free(u);
	free(x);
}

static void section_accuracy(FILE *f, const struct report *r)
{
	int ng;

	fputs("<h2 id=\"accuracy\">Gyro accuracy repeatability (Table 10, Figure 12)</h2>\n", f);
	if (!r->n_t10) {
		fputs("<p class=\"note\">No before/after pair of runs holds enough RLG data; see "
		      "Data quality for why each run was not used.</p>\n",
		      f);
		return;
	}
	ng = r->n_t10 / r->n_t10_pairs;
	fprintf(f,
		"<p>Accuracy: standard deviation (N&#8722;1) of the non-overlapping %g s means "
		"of the gyro rate, per run and gyro; each before run is compared with the after run "
		"of the same test number (in the order given when a run has none), gyros paired by "
		"sensitive axis.</p>\n",
		r->opt.accuracy_window_s);
	restab_html(f, r->t10_tab, "table10");
	fputs("<h3>Per gyro</h3>\n", f);
	restab_html(f, r->t10_sum, "table10-summary");
	fputs("<div class=\"charts\">\n", f);
	for (int g = 0; g < ng; g++)
		accuracy_chart(f, r, g);
	fputs("</div>\n<p class=\"note\">Bars: the accuracy's confidence interval (chi-square, "
	      "N&#8722;1 degrees of freedom).</p>\n<h3>Per run</h3>\n",
	      f);
	restab_html(f, r->acc_tab, "accuracy-runs");
}

/* ------------------------------------------------------------ Allan */

/* The legend of an Allan chart: "before, test 1", ... "after, test N",
 * each with its side's colour and its test's dash. */
static int allan_legend(const struct report *r, const char **names, const struct svgplot_style **st,
			char (*nm)[48])
{
	const struct rpt_run **u = dl_malloc((r->n_runs + 1) * sizeof *u);
	int nl = 0;

	for (int s = 0; s < 2; s++) {
		int n = gyro_runs(r, (enum rpt_side)s, u);

		for (int i = 0; i < n; i++, nl++) {
			snprintf(nm[nl], sizeof nm[nl], "%s, test %d", side_name((enum rpt_side)s),
				 i + 1);
			names[nl] = nm[nl];
			st[nl] = style_of((enum rpt_side)s, i, 1.3);
		}
	}
	free(u);
	return nl;
}

/* Decades that take every tau, deviation and interval end of gyro g. */
static void allan_range(const struct report *r, int g, struct svgplot *p)
{
	const struct rpt_run **u = dl_malloc((r->n_runs + 1) * sizeof *u);
	double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;

	for (int s = 0; s < 2; s++) {
		int n = gyro_runs(r, (enum rpt_side)s, u);

		for (int i = 0; i < n; i++) {
			const struct rpt_gyro *gy = &u[i]->g[g];
			for (size_t k = 0; k < gy->n_pts; k++) {
				svgplot_extent(&gy->pts[k].tau, 1, true, &xlo, &xhi);
				svgplot_extent(&gy->pts[k].dev, 1, true, &ylo, &yhi);
				svgplot_extent(&gy->pts[k].lo, 1, true, &ylo, &yhi);
				svgplot_extent(&gy->pts[k].hi, 1, true, &ylo, &yhi);
			}
		}
	}
	free(u);
	p->xlog = p->ylog = true;
	svgplot_range(p, pow(10, floor(log10(xlo))), pow(10, ceil(log10(xhi))),
		      pow(10, floor(log10(ylo))), pow(10, ceil(log10(yhi))));
}

/* One gyro's OADEV curve with its interval bars. */
static void allan_curve(FILE *f, const struct svgplot *p, const struct rpt_gyro *gy,
			const struct svgplot_style *line, const struct svgplot_style *bars)
{
	size_t np = gy->n_pts;
	double *x = dl_malloc((np + 1) * 4 * sizeof *x), *y = x + np + 1;
	double *lo = y + np + 1, *hi = lo + np + 1;

	for (size_t k = 0; k < np; k++) {
		x[k] = gy->pts[k].tau;
		y[k] = gy->pts[k].dev;
		lo[k] = gy->pts[k].lo;
		hi[k] = gy->pts[k].hi;
	}
	svgplot_errbars(f, p, x, lo, hi, np, bars);
	svgplot_line(f, p, x, y, np, line);
	free(x);
}

static void allan_chart(FILE *f, const struct report *r, int g)
{
	const struct rpt_run **u = dl_malloc((r->n_runs + 1) * sizeof *u);
	const char **names = dl_malloc(2 * (r->n_runs + 1) * sizeof *names);
	const struct svgplot_style **st = dl_malloc(2 * (r->n_runs + 1) * sizeof *st);
	char(*nm)[48] = dl_malloc(2 * (r->n_runs + 1) * sizeof *nm);
	int nl = allan_legend(r, names, st, nm), k = 0;
	struct svgplot p;
	char title[200];

	svgplot_init(&p, HALF_W, 250);
	allan_range(r, g, &p);
	snprintf(title, sizeof title, "%s overlapping Allan deviation", r->t10[g].gyro);
	p.title = title;
	p.xlabel = "averaging time \xcf\x84 (s)";
	p.ylabel = "OADEV (\xc2\xb0/h)";
	svgplot_legend_reserve(&p, names, nl);
	svgplot_begin(f, &p);
	for (int s = 0; s < 2; s++) {
		int n = gyro_runs(r, (enum rpt_side)s, u);

		for (int i = 0; i < n; i++)
			allan_curve(f, &p, &u[i]->g[g], st[k++],
				    style_of((enum rpt_side)s, 0, 0.7));
	}
	svgplot_legend(f, &p, names, st, nl);
	svgplot_end(f, &p);
	free(u);
	free(names);
	free(st);
	free(nm);
}

static void section_allan(FILE *f, const struct report *r)
{
	int ng;

	if (!r->n_t10)
		return;
	ng = r->n_t10 / r->n_t10_pairs;
	fputs("<h2 id=\"allan\">Allan deviations and noise coefficients</h2>\n<p>Overlapping Allan "
	      "deviation of each gyro's rate at octave averaging times (NIST SP 1065), bars the "
	      "confidence interval from the equivalent degrees of freedom of the noise identified "
	      "at each &#964;. Coefficients: five-term IEEE 952/647 fit.</p>\n<div class=\"charts\">\n",
	      f);
	for (int g = 0; g < ng; g++)
		allan_chart(f, r, g);
	fputs("</div>\n<h3>Gyro summary (Table 6 style)</h3>\n", f);
	restab_html(f, r->summary, "table6");
}

/* ------------------------------------------------------------ the model */

/* Table 4 in the paper's column order, the one `ditherlab model peaks`
 * prints (dcp_peak_columns). */
static void table4(FILE *f, const struct report *r)
{
	int ng = r->m[0].n_gyros;

	fputs("<table id=\"table4\">\n<tr><th data-col=\"build\" class=\"l\">coupled response peaks (dB re 1 rad/N&#183;m)"
	      "</th>",
	      f);
	for (int k = 0; k < r->m[0].n_cols; k++) {
		int i = r->m[0].col[k][0], j = r->m[0].col[k][1];

		fprintf(f, "<th data-col=\"%s\">%s</th>", r->m[0].peak_name[i][j],
			r->m[0].peak_name[i][j]);
	}
	fputs("<th data-col=\"resonances_Hz\">dither resonances (Hz)</th></tr>\n", f);
	for (int s = 0; s < 3; s++) {
		fputs("<tr>", f);
		if (s < 2) {
			fprintf(f, "<td class=\"l\">%s: ", side_name((enum rpt_side)s));
			esc(f, base(r->m[s].path));
			fputs("</td>", f);
		} else {
			fputs("<td class=\"l\">change (after &#8722; before)</td>", f);
		}
		for (int k = 0; k < r->m[0].n_cols; k++) {
			int i = r->m[0].col[k][0], j = r->m[0].col[k][1];
			double d = r->m[1].peak_dB[i][j] - r->m[0].peak_dB[i][j];

			if (s < 2)
				fprintf(f, "<td>%.1f</td>", r->m[s].peak_dB[i][j]);
			else
				fprintf(f, "<td class=\"%s\">%+.1f</td>", d < 0 ? "good" : "bad",
					d);
		}
		fputs("<td>", f);
		for (int g = 0; s < 2 && g < ng; g++)
			fprintf(f, "%s%.1f", g ? " / " : "", r->m[s].f_Hz[g]);
		fputs("</td></tr>\n", f);
	}
	fputs("</table>\n", f);
}

/* A gyro as the Figure 7 titles name it: its dither axis, else its name. */
static void gyro_label(const struct rpt_model *m, int g, char *buf, size_t n)
{
	if (m->gyro_axis[g])
		snprintf(buf, n, "%c", m->gyro_axis[g]);
	else
		snprintf(buf, n, "%s", m->gyro_name[g]);
}

/* |H_ij| of build s over the grid, dB, into y. */
static void frf_column(const struct rpt_model *m, int i, int j, double *y)
{
	for (int k = 0; k < m->n_lines; k++)
		y[k] = m->frf_dB[((size_t)k * m->n_gyros + i) * m->n_gyros + j];
}

/* One cell of Figure 7: the response about gyro j's axis to gyro i's
 * dither torque (direct when i == j), before and after, with the point
 * Table 4 reads (gyro j's in-system dither resonance) marked by a dotted
 * line and a dot on each curve. */
static void frf_chart(FILE *f, const struct report *r, int i, int j)
{
	double ylo = INFINITY, yhi = -INFINITY, *y[2];
	const char *names[2] = { "before", "after" };
	const struct svgplot_style *st[2] = { style_of(RPT_BEFORE, 0, 1.1),
					      style_of(RPT_AFTER, 2, 1.1) };
	struct svgplot p;
	char title[200], a[IMU_NAME_LEN], b[IMU_NAME_LEN];

	for (int s = 0; s < 2; s++) {
		y[s] = dl_malloc(r->m[s].n_lines * sizeof *y[s]);
		frf_column(&r->m[s], i, j, y[s]);
		svgplot_extent(y[s], r->m[s].n_lines, false, &ylo, &yhi);
	}
	svgplot_init(&p, SMALL_W, 190);
	if (ylo < yhi - 120)
		ylo = yhi - 120; /* the static end falls off to -inf dB */
	svgplot_range(&p, 0, 800, floor(ylo / 20) * 20, ceil(yhi / 20) * 20 + 10);
	gyro_label(&r->m[0], i, a, sizeof a);
	gyro_label(&r->m[0], j, b, sizeof b);
	snprintf(title, sizeof title, "%s dither \xe2\x86\x92 %s (%s)", a, b,
		 i == j ? "direct" : "coupled");
	p.title = title;
	p.xlabel = "frequency (Hz)";
	p.ylabel = "|H| (dB re 1 rad/N\xc2\xb7m)";
	svgplot_legend_reserve(&p, names, 2);
	svgplot_begin(f, &p);
	for (int s = 0; s < 2; s++)
		svgplot_vmark(f, &p, r->m[s].f_Hz[j], NULL);
	for (int s = 0; s < 2; s++) {
		svgplot_line(f, &p, r->m[s].freq_Hz, y[s], r->m[s].n_lines, st[s]);
		svgplot_markers(f, &p, &r->m[s].f_Hz[j], &r->m[s].peak_dB[i][j], 1, 2.5, st[s]);
		free(y[s]);
	}
	svgplot_legend(f, &p, names, st, 2);
	svgplot_end(f, &p);
}

/* Figure 7: the 3 x 3 array of FRFs, rows the response directions,
 * columns the gyros' dither torques, the direct terms on the diagonal. */
static void figure7(FILE *f, const struct report *r)
{
	int ng = r->m[0].n_gyros;

	fprintf(f,
		"<div class=\"grid\" id=\"figure7\" style=\"grid-template-columns:repeat(%d,auto)\">\n",
		ng);
	for (int j = 0; j < ng; j++)
		for (int i = 0; i < ng; i++)
			frf_chart(f, r, i, j);
	fputs("</div>\n", f);
}

/* IMU gyro whose dither axis is `axis`, or -1. */
static int model_gyro(const struct rpt_model *m, char axis)
{
	for (int g = 0; g < m->n_gyros; g++)
		if (m->gyro_axis[g] == axis)
			return g;
	return -1;
}

static void model_vs_measured(FILE *f, const struct report *r)
{
	const struct rpt_vib *v = &r->vib[0];
	const struct specfile *sb = &r->run[v->before].spec;

	/* issue 14: at the torques identified from the runs when both could
	 * be; at an assumed dither amplitude otherwise, saying why */
	if (r->m[0].ident && r->m[1].ident && !r->m[0].ident->note[0] && !r->m[1].ident->note[0]) {
		rpt_ident_html(f, r);
		return;
	}
	for (int s = 0; s < 2; s++)
		if (r->m[s].ident && r->m[s].ident->note[0]) {
			fputs("<p class=\"note\">No dither torques identified: ", f);
			esc(f, r->m[s].ident->note);
			fputs("</p>\n", f);
		}
	fprintf(f,
		"<h3>Predicted beside measured (pair 1)</h3>\n<p>The model's acceleration at each "
		"measuring axis at its coupled gyro's in-system dither frequency, for %g arcsec peak "
		"dither of every gyro (the measured dither amplitude is not in the run file, so "
		"compare the reduction ratios first).</p>\n<table id=\"model-vs-measured\">\n<tr>"
		"<th data-col=\"point\">point</th><th data-col=\"axis\" class=\"l\">axis</th><th data-col=\"measured_before_m_s2\" class=\"w\">measured before (m/s&sup2;)</th>"
		"<th data-col=\"measured_after_m_s2\" class=\"w\">measured after (m/s&sup2;)</th><th data-col=\"measured_reduction_percent\" class=\"w\">measured reduction</th>"
		"<th data-col=\"model_before_m_s2\" class=\"w\">model before (m/s&sup2;)</th><th data-col=\"model_after_m_s2\" class=\"w\">model after (m/s&sup2;)"
		"</th><th data-col=\"model_reduction_percent\" class=\"w\">model reduction</th></tr>\n",
		r->m[0].drive_arcsec);
	for (int k = 0; k < v->table.n_rows; k++) {
		const struct pk_row *row = &v->table.rows[k];
		int ch = sb->ch[row->channel].index, g0 = model_gyro(&r->m[0], row->axis);
		int g1 = model_gyro(&r->m[1], row->axis);
		double pb, pa;

		if (!row->coupled || g0 < 0 || g1 < 0 || ch >= r->m[0].n_channels ||
		    ch >= r->m[1].n_channels)
			continue;
		pb = r->m[0].pred[ch * r->m[0].n_gyros + g0];
		pa = r->m[1].pred[ch * r->m[1].n_gyros + g1];
		int d = pk_amp_decimals(row->before.amplitude, row->after.amplitude,
					row->reduction);

		fprintf(f,
			"<tr><td>%d</td><td class=\"l\">%c-axis</td><td>%.*f</td><td>%.*f</td>"
			"<td>%.1f%%</td><td>%.3g</td><td>%.3g</td><td>%.1f%%</td></tr>\n",
			row->point, row->axis - 32, d, row->before.amplitude, d,
			row->after.amplitude, 100 * row->reduction, pb, pa,
			pb > 0 ? 100 * (pb - pa) / pb : 0);
	}
	fputs("</table>\n", f);
}

static void section_model(FILE *f, const struct report *r)
{
	if (!r->model)
		return;
	fputs("<h2 id=\"model\">Model prediction (Table 4, Figure 7)</h2>\n<p>The multi-rigid-body "
	      "model of each build (",
	      f);
	esc(f, base(r->m[0].path));
	fputs(", ", f);
	esc(f, base(r->m[1].path));
	fputs("): coupled response peaks |C<sub>ij</sub>| at each gyro's in-system dither resonance "
	      "(the block's rotation about gyro j's axis per N&#183;m of gyro i's dither torque).</p>\n",
	      f);
	table4(f, r);
	fputs("<h3>Frequency responses (Figure 7)</h3>\n<p>Column: the gyro whose dither torque "
	      "excites the block; row: the axis of the rotation that responds; the diagonal holds "
	      "the direct terms, the rest the couplings of Table 4. Dotted lines and dots: where "
	      "Table 4 reads each curve, at the responding gyro's in-system dither resonance.</p>\n",
	      f);
	figure7(f, r);
	if (r->n_vib && r->m[0].pred && r->m[1].pred)
		model_vs_measured(f, r);
}

/* ------------------------------------------------------------ provenance */

static void provenance_row(FILE *f, const char *role, const char *path, const char *sha,
			   const struct rf_meta *m)
{
	fprintf(f, "<tr><td class=\"l\"><b>%s</b></td><td class=\"l w\">", role);
	esc(f, path);
	fputs("</td><td class=\"l mono\">", f);
	esc(f, sha);
	fputs("</td></tr>\n<tr><td></td><td class=\"l w mono\" colspan=\"2\">", f);
	if (m) {
		fputs("written by ditherlab ", f);
		esc(f, m->ditherlab_version);
		fputs("; source ", f);
		esc(f, or_dash(m->source_kind));
		if (m->source_file[0]) {
			fputc(' ', f);
			esc(f, m->source_file);
		}
		if (m->source_sha256[0]) {
			fputs(" (sha256 ", f);
			esc(f, m->source_sha256);
			fputc(')', f);
		}
		fputs("<br>command: ", f);
		esc(f, or_dash(m->command_line));
	} else {
		fputs("IMU description file", f);
	}
	fputs("</td></tr>\n", f);
}

static void section_provenance(FILE *f, const struct report *r)
{
	const struct specrun_opts *so = &r->opt.spec;
	char conf[64];

	gyroreport_confidence_text(r->opt.confidence, conf, sizeof conf);
	fprintf(f,
		"<h2 id=\"provenance\">Provenance</h2>\n<p>Made by ditherlab %s on %s. Command:</p>\n"
		"<p class=\"mono\" id=\"command-line\">",
		DITHERLAB_VERSION, r->created_utc);
	esc(f, or_dash(r->opt.command_line));
	fprintf(f,
		"</p>\n<p>Settings: spectra %s window, %g Hz lines, %g overlap, %s averaging, "
		"%s detrend; peaks searched within &#177;%g Hz of the nominal frequency; accuracy "
		"windows %g s; Table 10 threshold %g &#176;/h; intervals at %s confidence.</p>\n",
		win_name(so->cfg.window), so->cfg.resolution_Hz, so->cfg.overlap,
		spec_average_name(so->cfg.average), spec_detrend_name(so->cfg.detrend),
		r->opt.peaks.search_Hz, r->opt.accuracy_window_s, r->opt.threshold, conf);
	fputs("<table id=\"inputs\">\n<tr><th data-col=\"role\" class=\"l\">role</th><th data-col=\"file\" class=\"l\">file (below: its own "
	      "recorded provenance)</th><th data-col=\"sha256\" class=\"l\">SHA-256</th></tr>\n",
	      f);
	for (int i = 0; i < r->n_runs; i++)
		provenance_row(f, side_name(r->run[i].side), r->run[i].path, r->run[i].sha256,
			       &r->run[i].meta);
	for (int s = 0; r->model && s < 2; s++)
		provenance_row(f, s ? "after IMU" : "before IMU", r->m[s].path, r->m[s].sha256,
			       NULL);
	fputs("</table>\n", f);
}

/* ------------------------------------------------------------ page */

int report_render_html(FILE *f, const struct report *r)
{
	fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>", f);
	esc(f, r->title);
	fprintf(f,
		"</title>\n<meta name=\"generator\" content=\"ditherlab %s\">\n<style>\n%s</style>\n"
		"</head>\n<body>\n",
		DITHERLAB_VERSION, css);
	section_header(f, r);
	section_verdict(f, r);
	section_quality(f, r);
	section_table9(f, r);
	section_spectra(f, r);
	section_accuracy(f, r);
	section_allan(f, r);
	section_model(f, r);
	rpt_rec_html(f, r);
	section_provenance(f, r);
	fputs("</body>\n</html>\n", f);
	return ferror(f) ? DL_EIO : 0;
}

int report_write_html(const struct report *r, const char *path, bool force, struct dl_err *err)
{
	struct outfile of;
	FILE *f = outfile_open_stream(&of, path, force, err);
	int rc;

	if (!f)
		return err->code;
	rc = report_render_html(f, r) ? dl_fail(err, DL_EIO, "%s: write failed", path) : 0;
	return outfile_close_stream(&of, f, rc, err);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * peakfmt.c - writes peak tables as Markdown, CSV, JSON or HTML, laid out
 * and rounded as the paper's Table 9 (see peaks.h).
 */
#include "../analyze/peaks.h"
#include "../common/json.h"
#include "../formats/provenance.h"

#include <math.h>
#include <string.h>

int pk_format_parse(const char *s, enum pk_format *f, struct dl_err *err)
{
	static const char *const names[] = { "md", "csv", "json", "html" };

	for (int i = 0; i < 4; i++)
		if (!strcmp(s, names[i])) {
			*f = (enum pk_format)i;
			return 0;
		}
	if (!strcmp(s, "markdown")) {
		*f = PK_FMT_MD;
		return 0;
	}
	return dl_fail(err, DL_EINVAL, "unknown table format '%s' (use md, csv, json or html)", s);
}

/* "X-axis" */
static const char *axis_label(char a)
{
	return a == 'x' ? "X-axis" : a == 'y' ? "Y-axis" : a == 'z' ? "Z-axis" : "?";
}

/* Rounds to 0.1 percent, never printing "-0.0". */
static double pct(double ratio)
{
	double v = round(ratio * 1000.0) / 10.0;
	return v == 0 ? 0.0 : v;
}

int pk_amp_decimals(double before, double after, double reduction)
{
	int d = 3;

	/* 3 decimals as the paper prints them, more while a change that
	 * shows as a percentage would not show in the amplitudes */
	while (d < 9 && pct(reduction) != 0 && isfinite(before) && isfinite(after) &&
	       round(before * pow(10, d)) == round(after * pow(10, d)))
		d++;
	return d;
}

static void summary_text(FILE *f, const struct pk_table *t)
{
	const struct pk_row *m = t->max_row >= 0 ? &t->rows[t->max_row] : NULL;

	fprintf(f, "%d of %d groups attenuated; %d of %d attenuated by more than 50%%",
		t->n_attenuated, t->n_coupled, t->n_over_half, t->n_coupled);
	if (m && t->max_reduction > 0)
		fprintf(f, "; largest attenuation %.1f%% (point %d %s, %.2f Hz)",
			pct(t->max_reduction), m->point, axis_label(m->axis), m->before.freq_Hz);
	else if (m) /* a negative "largest attenuation" reads as a result */
		fprintf(f,
			"; none attenuated: the smallest increase is point %d %s, after = "
			"%.3g x before",
			m->point, axis_label(m->axis), 1 - t->max_reduction);
}

static void settings_text(FILE *f, const struct pk_table *t)
{
	fprintf(f,
		"window %s, resolution %g Hz, peak searched within +-%g Hz of the nominal frequency, at least %lld averages",
		t->window, t->resolution_Hz, t->search_Hz, (long long)t->min_averages);
}

static int amp_decimals(const struct pk_row *r)
{
	return pk_amp_decimals(r->before.amplitude, r->after.amplitude, r->reduction);
}

/* The HTML header row; data-col names are the CSV's columns. */
static void html_header(FILE *f, const struct pk_table *t, const char *id, bool coupled)
{
	fprintf(f,
		"<table id=\"%s-%s\">\n<tr><th data-col=\"point\">Measuring point</th>"
		"<th data-col=\"axis\">Axis</th><th data-col=\"nominal_Hz\">Nominal (Hz)</th>"
		"<th data-col=\"frequency_Hz\">Frequency (Hz)</th>",
		id, coupled ? "coupled" : "same");
	fputs(t->compare
		      ? "<th data-col=\"before_m_s2\">Before (m/s&sup2;)</th><th data-col=\"after_m_s2\">"
			"After (m/s&sup2;)</th><th data-col=\"reduction_percent\">Reduction ratio</th></tr>\n"
		      : "<th data-col=\"amplitude_m_s2\">Amplitude (m/s&sup2; peak)</th>"
			"<th data-col=\"rms_m_s2\">RMS (m/s&sup2;)</th></tr>\n",
	      f);
}

/* One table section (coupled or same-direction rows) in md or html (then
 * with table id `id`-coupled / -same). */
static void write_rows(FILE *f, const struct pk_table *t, bool coupled, const char *id)
{
	bool html = id != NULL;
	const char *c0 = html ? "<tr><td>" : "| ", *cs = html ? "</td><td>" : " | ";
	const char *ce = html ? "</td></tr>\n" : " |\n";

	if (html) {
		html_header(f, t, id, coupled);
	} else {
		fputs("| Measuring point | Axis | Nominal (Hz) | Frequency (Hz) | ", f);
		fputs(t->compare
			      ? "Before (m/s²) | After (m/s²) | Reduction ratio |\n|---:|---|---:|---:|---:|---:|---:|\n"
			      : "Amplitude (m/s² peak) | RMS (m/s²) |\n|---:|---|---:|---:|---:|---:|\n",
		      f);
	}
	for (int i = 0; i < t->n_rows; i++) {
		const struct pk_row *r = &t->rows[i];
		if (r->coupled != coupled)
			continue;
		fprintf(f, "%s%d%s%s%s%g%s%.2f%s", c0, r->point, cs, axis_label(r->axis), cs,
			r->nominal_Hz, cs, r->before.freq_Hz, cs);
		if (t->compare)
			fprintf(f, "%.*f%s%.*f%s%.1f%%%s", amp_decimals(r), r->before.amplitude, cs,
				amp_decimals(r), r->after.amplitude, cs, pct(r->reduction), ce);
		else
			fprintf(f, "%.3f%s%.3f%s", r->before.amplitude, cs, r->before.amplitude_rms,
				ce);
	}
	if (html)
		fputs("</table>\n", f);
}

static void write_md(FILE *f, const struct pk_table *t, const char *prov)
{
	fprintf(f, "# %s\n\n",
		t->compare ? "Coupled vibration peaks before and after"
			   : "Dither peaks of one run");
	if (t->compare)
		fprintf(f, "before: `%s`  \nafter: `%s`  \n", t->before_file, t->after_file);
	else
		fprintf(f, "run: `%s`  \n", t->before_file);
	settings_text(f, t);
	fputs("\n\n## Coupled components\n\n", f);
	write_rows(f, t, true, NULL);
	if (t->compare) {
		fputs("\nSummary: ", f);
		summary_text(f, t);
		fputs(".\n", f);
	}
	fputs("\n## Same-direction components\n\n", f);
	write_rows(f, t, false, NULL);
	if (prov)
		fprintf(f, "\n<!-- %s -->\n", prov);
}

/* Same-direction rows of a comparison, and whether all show 0.0 %. */
static int same_unchanged(const struct pk_table *t, bool *all)
{
	int n = 0;

	*all = t->compare;
	for (int i = 0; i < t->n_rows; i++)
		if (!t->rows[i].coupled) {
			n++;
			*all &= pct(t->rows[i].reduction) == 0;
		}
	return n;
}

int pk_table_write_html_fragment(FILE *f, const struct pk_table *t, int hlevel, const char *id)
{
	int h = hlevel < 1 ? 1 : hlevel > 6 ? 6 : hlevel, n_same;
	bool fold;

	fputs("<p>", f);
	settings_text(f, t);
	fprintf(f, "</p>\n<h%d>Coupled components</h%d>\n", h, h);
	write_rows(f, t, true, id);
	if (t->compare) {
		fputs("<p>Summary: ", f);
		summary_text(f, t);
		fputs(".</p>\n", f);
	}
	fprintf(f, "<h%d>Same-direction components</h%d>\n", h, h);
	n_same = same_unchanged(t, &fold);
	if (fold && n_same)
		fprintf(f,
			"<details id=\"%s-same-folded\"><summary>All %d same-direction components "
			"unchanged: reduction 0.0%% on every one</summary>\n",
			id, n_same);
	write_rows(f, t, false, id);
	if (fold && n_same)
		fputs("</details>\n", f);
	return ferror(f) ? DL_EIO : 0;
}

static void write_html(FILE *f, const struct pk_table *t, const char *prov)
{
	fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>ditherlab peaks</title>\n"
	      "<style>table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 8px;text-align:right}</style>\n"
	      "</head><body>\n",
	      f);
	if (prov)
		fprintf(f, "<!-- %s -->\n", prov);
	fprintf(f, "<h1>%s</h1>\n",
		t->compare ? "Coupled vibration peaks before and after"
			   : "Dither peaks of one run");
	pk_table_write_html_fragment(f, t, 2, "table9");
	fputs("</body></html>\n", f);
}

static void write_csv(FILE *f, const struct pk_table *t, const char *prov)
{
	if (prov)
		fprintf(f, "# %s\n", prov);
	fputs(t->compare
		      ? "component,point,axis,nominal_Hz,frequency_Hz,before_m_s2,after_m_s2,reduction_percent\n"
		      : "component,point,axis,nominal_Hz,frequency_Hz,amplitude_m_s2,rms_m_s2\n",
	      f);
	for (int pass = 0; pass < 2; pass++)
		for (int i = 0; i < t->n_rows; i++) {
			const struct pk_row *r = &t->rows[i];
			if (r->coupled != (pass == 0))
				continue;
			fprintf(f, "%s,%d,%c,%g,%.2f,", r->coupled ? "coupled" : "same", r->point,
				r->axis, r->nominal_Hz, r->before.freq_Hz);
			if (t->compare)
				fprintf(f, "%.*f,%.*f,%.1f\n", amp_decimals(r), r->before.amplitude,
					amp_decimals(r), r->after.amplitude, pct(r->reduction));
			else
				fprintf(f, "%.3f,%.3f\n", r->before.amplitude,
					r->before.amplitude_rms);
		}
}

static void json_est(FILE *f, const char *key, const struct pk_estimate *e)
{
	fprintf(f, "\"%s\": {\"frequency_Hz\": %.6f, \"amplitude_m_s2\": %.9g, \"rms_m_s2\": %.9g}",
		key, e->freq_Hz, e->amplitude, e->amplitude_rms);
}

static void write_json(FILE *f, const struct pk_table *t, const struct provenance *prov)
{
	fputs("{\n  \"provenance\": ", f);
	prov_write_json(f, prov);
	fputs(",\n  \"before_file\": ", f);
	dl_json_string(f, t->before_file);
	if (t->compare) {
		fputs(",\n  \"after_file\": ", f);
		dl_json_string(f, t->after_file);
	}
	fprintf(f,
		",\n  \"window\": \"%s\", \"resolution_Hz\": %g, \"search_Hz\": %g, \"min_averages\": %lld,\n  \"rows\": [\n",
		t->window, t->resolution_Hz, t->search_Hz, (long long)t->min_averages);
	for (int i = 0; i < t->n_rows; i++) {
		const struct pk_row *r = &t->rows[i];
		fprintf(f,
			"    {\"component\": \"%s\", \"point\": %d, \"axis\": \"%c\", \"channel\": \"%s\", \"nominal_Hz\": %g, ",
			r->coupled ? "coupled" : "same", r->point, r->axis, r->name, r->nominal_Hz);
		json_est(f, "before", &r->before);
		if (t->compare) {
			fputs(", ", f);
			json_est(f, "after", &r->after);
			fprintf(f, ", \"reduction\": %.9g", r->reduction);
		}
		fprintf(f, "}%s\n", i + 1 < t->n_rows ? "," : "");
	}
	fputs("  ]", f);
	if (t->compare)
		fprintf(f,
			",\n  \"summary\": {\"groups\": %d, \"attenuated\": %d, \"over_50_percent\": %d, \"max_reduction\": %.9g}",
			t->n_coupled, t->n_attenuated, t->n_over_half, t->max_reduction);
	fputs("\n}\n", f);
}

int pk_table_write(FILE *f, const struct pk_table *t, enum pk_format fmt,
		   const struct provenance *prov)
{
	char line[8192];
	const char *text = NULL;

	if (prov && fmt != PK_FMT_JSON) {
		prov_text(prov, line, sizeof(line));
		text = line;
	}
	switch (fmt) {
	case PK_FMT_CSV: write_csv(f, t, text); break;
	case PK_FMT_JSON: write_json(f, t, prov); break;
	case PK_FMT_HTML: write_html(f, t, text); break;
	default: write_md(f, t, text);
	}
	return ferror(f) ? DL_EIO : 0;
}

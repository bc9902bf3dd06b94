/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * odstab.c - the ODS table in Markdown, CSV and JSON (odstab.h).  Numbers
 * in CSV and JSON keep 9 significant digits so that a program reading
 * them loses nothing a test could see; Markdown rounds for a person.
 */
#include "odstab.h"
#include "../common/json.h"
#include "../formats/provenance.h"

#include <complex.h>
#include <math.h>
#include <string.h>

static double phase_deg(double complex z)
{
	return carg(z) * 180.0 / M_PI;
}

static void write_md(FILE *f, const struct ods_set *s, const char *prov)
{
	fprintf(f, "# Operating deflection shapes of %s\n\n", s->run_path);
	fprintf(f,
		"%s window, %g Hz resolution, %.3f..%.3f s of the run; amplitude in m/s^2 peak, "
		"phase relative to the gyro's reference channel, coherence with it.\n",
		s->window, s->resolution_Hz, s->time_from_s, s->time_to_s);
	for (int g = 0; g < s->ngyro; g++) {
		const struct ods_gyro *og = &s->gyro[g];
		fprintf(f,
			"\n## %s (%c axis): %.3f Hz (nominal %g Hz), reference %s, %lld segments "
			"(%lld skipped for gaps)\n\n",
			og->name, og->axis, og->f_Hz, og->f_nominal_Hz,
			og->line[og->reference].channel, (long long)og->segments_used,
			(long long)og->segments_skipped);
		fputs("| channel | point | axis | amplitude (m/s^2) | phase (deg) | coherence |\n"
		      "|---|---:|---|---:|---:|---:|\n",
		      f);
		for (int i = 0; i < og->nline; i++) {
			const struct ods_line *l = &og->line[i];
			fprintf(f, "| %s | %d | %c | %.4g | %.2f | %.4f |\n", l->channel, l->point,
				l->axis, cabs(l->resp), phase_deg(l->resp), l->coherence);
		}
	}
	if (prov)
		fprintf(f, "\n<!-- %s -->\n", prov);
}

static void write_csv(FILE *f, const struct ods_set *s, const char *prov)
{
	if (prov)
		fprintf(f, "# %s\n", prov);
	fputs("gyro,freq_Hz,channel,point,axis,amp_m_s2,phase_deg,coherence,reference\n", f);
	for (int g = 0; g < s->ngyro; g++) {
		const struct ods_gyro *og = &s->gyro[g];
		for (int i = 0; i < og->nline; i++) {
			const struct ods_line *l = &og->line[i];
			fprintf(f, "%s,%.12g,%s,%d,%c,%.9g,%.9g,%.9g,%s\n", og->name, og->f_Hz,
				l->channel, l->point, l->axis, cabs(l->resp), phase_deg(l->resp),
				l->coherence, og->line[og->reference].channel);
		}
	}
}

static void write_json(FILE *f, const struct ods_set *s, const struct provenance *prov)
{
	fputs("{\n  \"provenance\": ", f);
	prov_write_json(f, prov);
	fputs(",\n  \"run\": ", f);
	dl_json_string(f, s->run_path);
	fputs(", \"run_sha256\": ", f);
	dl_json_string(f, s->run_sha256);
	fputs(", \"options\": ", f);
	dl_json_string(f, s->options);
	fprintf(f,
		",\n  \"window\": \"%s\", \"resolution_Hz\": %.10g, \"time_from_s\": %.9g, "
		"\"time_to_s\": %.9g,\n  \"gyros\": [\n",
		s->window, s->resolution_Hz, s->time_from_s, s->time_to_s);
	for (int g = 0; g < s->ngyro; g++) {
		const struct ods_gyro *og = &s->gyro[g];
		fprintf(f,
			"    {\"gyro\": \"%s\", \"axis\": \"%c\", \"nominal_Hz\": %.9g, \"freq_Hz\": "
			"%.12g, \"reference\": \"%s\", \"segments_used\": %lld, \"segments_skipped\": "
			"%lld}%s\n",
			og->name, og->axis, og->f_nominal_Hz, og->f_Hz,
			og->line[og->reference].channel, (long long)og->segments_used,
			(long long)og->segments_skipped, g + 1 < s->ngyro ? "," : "");
	}
	fputs("  ],\n  \"records\": [\n", f);
	for (int g = 0; g < s->ngyro; g++) {
		const struct ods_gyro *og = &s->gyro[g];
		for (int i = 0; i < og->nline; i++) {
			const struct ods_line *l = &og->line[i];
			bool last = g + 1 == s->ngyro && i + 1 == og->nline;
			fprintf(f,
				"    {\"gyro\": \"%s\", \"freq_Hz\": %.12g, \"channel\": \"%s\", "
				"\"point\": %d, \"axis\": \"%c\", \"amp\": %.9g, \"phase_deg\": %.9g, "
				"\"coherence\": %.9g}%s\n",
				og->name, og->f_Hz, l->channel, l->point, l->axis, cabs(l->resp),
				phase_deg(l->resp), l->coherence, last ? "" : ",");
		}
	}
	fputs("  ]\n}\n", f);
}

int ods_table_write(FILE *f, const struct ods_set *s, enum ods_format fmt,
		    const struct provenance *prov)
{
	char line[8192];
	const char *text = NULL;

	if (prov && fmt != ODS_FMT_JSON) {
		prov_text(prov, line, sizeof(line));
		text = line;
	}
	switch (fmt) {
	case ODS_FMT_CSV: write_csv(f, s, text); break;
	case ODS_FMT_JSON: write_json(f, s, prov); break;
	default: write_md(f, s, text);
	}
	return ferror(f) ? DL_EIO : 0;
}

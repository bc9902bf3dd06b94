/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * identhtml.c - the report's "Identified dither torques" and "Predicted
 * beside measured" sections (report/identhtml.h) from what
 * report/reportident.h gathered: the torques of each build, the fitted
 * parameters, every coupled component measured beside predicted, and in
 * words where the rigid-body model does not explain the measurement.
 */
#include "identhtml.h"
#include "reportident.h"
#include "svgplot.h"
#include "../model/imuresp.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *side[2] = { "before", "after" };

/* IMU gyro of build s on axis `axis`, or -1. */
static int gyro_on(const struct rpt_model *mo, char axis)
{
	for (int g = 0; g < mo->n_gyros; g++)
		if (mo->gyro_axis[g] == axis)
			return g;
	return -1;
}

static void torque_table(FILE *f, const struct report *r)
{
	fputs("<table id=\"identified-torques\">\n<tr><th data-col=\"build\" class=\"l\">build</th>"
	      "<th data-col=\"gyro\" class=\"l\">gyro</th><th data-col=\"freq_Hz\">frequency (Hz)</th>"
	      "<th data-col=\"torque_Nm\">torque (N&#183;m peak)</th><th data-col=\"phase_deg\">phase "
	      "(&deg;)</th><th data-col=\"dither_arcsec\">dither (arcsec peak)</th>"
	      "<th data-col=\"residual_dB\" class=\"w\">shape residual, IMU file (dB)</th>"
	      "<th data-col=\"residual_fitted_dB\" class=\"w\">shape residual, fitted (dB)</th></tr>\n",
	      f);
	for (int s = 0; s < 2; s++) {
		const struct rpt_ident *id = r->m[s].ident;
		for (int g = 0; g < id->tq.ng; g++) {
			const struct tqid_gyro_result *o = &id->tq.g[g];
			fprintf(f,
				"<tr><td class=\"l\">%s</td><td class=\"l\">%s</td><td>%.3f</td>"
				"<td>%.4g</td><td>%.1f</td><td>%.2f</td><td>%.1f</td>",
				side[s], id->meas.g[g].name, o->f_Hz, cabs(o->torque),
				carg(o->torque) * 180 / M_PI, o->dither_arcsec, o->rel_dB);
			if (id->fitted)
				fprintf(f, "<td>%.1f</td></tr>\n", id->tq_fit.g[g].rel_dB);
			else
				fputs("<td>-</td></tr>\n", f);
		}
	}
	fputs("</table>\n", f);
}

static void fit_text(FILE *f, const struct report *r)
{
	for (int s = 0; s < 2; s++) {
		const struct rpt_ident *id = r->m[s].ident;
		fprintf(f, "<p>%s build, fitted to ", s ? "After" : "Before");
		svgplot_escape(f, id->run_path);
		if (!id->fitted) {
			fputs(": ", f);
			svgplot_escape(f, id->fit_note);
			fputs("</p>\n", f);
			continue;
		}
		fputs(" (<code>model fit --free " RPT_IDENT_FREE "</code>):", f);
		for (int i = 0; i < id->fit_np; i++)
			fprintf(f, "%s %s = %.4g &plusmn; %.2g %s (file %.4g)", i ? "," : "",
				id->fitp[i].name, id->fit.x[i], id->fit.se[i], id->fitp[i].unit,
				id->fitp[i].x0);
		fprintf(f, "; shape residual %.1f dB &rarr; %.1f dB.</p>\n", id->fit.residual0_dB,
			id->fit.residual_dB);
	}
}

/* One build's cells of a coupled row: predicted with the file's model and
 * with the fitted one, each with its difference from the measured.  The
 * differences, or NAN, go to d[0], d[1]. */
static void predicted_cells(FILE *f, const struct rpt_model *mo, const struct pk_row *row,
			    double measured, double d[2])
{
	const struct rpt_ident *id = mo->ident;
	int g = gyro_on(mo, row->axis), k = g < 0 ? -1 : rpt_ident_find(id, g, row->name);

	d[0] = d[1] = NAN;
	if (k < 0) {
		fputs("<td>-</td><td>-</td><td>-</td>", f);
		return;
	}
	d[0] = imr_db(id->tq.g[g].p[k]) - 20 * log10(measured);
	fprintf(f, "<td>%.3g</td><td>%+.1f</td>", cabs(id->tq.g[g].p[k]), d[0]);
	if (id->fitted) {
		d[1] = imr_db(id->tq_fit.g[g].p[k]) - 20 * log10(measured);
		fprintf(f, "<td>%+.1f</td>", d[1]);
	} else {
		fputs("<td>-</td>", f);
	}
}

/* A coupled component the fitted model misses. */
struct miss {
	int point;
	char axis;
	int side;
	double db;
};

static int by_size(const void *a, const void *b)
{
	double x = fabs(((const struct miss *)a)->db), y = fabs(((const struct miss *)b)->db);

	return (x < y) - (x > y);
}

/* The plain statement: how many coupled components the model explains,
 * which it does not even after the fit (the worst few), and whether the
 * fit determined its parameters at all. */
static void verdict(FILE *f, const struct report *r, int n, int ok_file, int ok_fit,
		    struct miss *miss, int n_missed)
{
	fprintf(f,
		"<p id=\"model-explains\">With the identified torques the rigid-body model puts "
		"<b>%d of %d</b> coupled components within %.0f dB of the measured ones with the IMU "
		"files as given, and <b>%d of %d</b> after fitting the products of inertia and the "
		"centre of mass to each run.",
		ok_file, n, RPT_IDENT_MISS_DB, ok_fit, n);
	qsort(miss, (size_t)n_missed, sizeof *miss, by_size);
	if (n_missed) {
		fprintf(f,
			" <b>The rigid-body model cannot explain %d of them</b> even fitted (worst:",
			n_missed);
		for (int i = 0; i < n_missed && i < 6; i++)
			fprintf(f, "%s point %d %c-axis %s %+.1f dB", i ? "," : "", miss[i].point,
				miss[i].axis, side[miss[i].side], miss[i].db);
		fputs("): what remains is not a rigid-body response to the dither torques "
		      "(flexible modes of the block or its mounts, accelerometer misalignment or "
		      "cross-axis sensitivity, or another source at the dither frequencies).",
		      f);
	}
	for (int s = 0; s < 2; s++) {
		const struct rpt_ident *id = r->m[s].ident;
		int undetermined = 0;
		if (!id->fitted)
			continue;
		for (int i = 0; i < id->fit_np; i++)
			undetermined += id->fit.on_bound[i] ||
					!(id->fit.se[i] < fabs(id->fit.x[i]));
		fprintf(f, " %s: shape residual %.1f dB after the fit (0 dB = nothing explained)",
			s ? "After" : "Before", id->fit.residual_dB);
		if (undetermined)
			fprintf(f,
				"; %d of %d fitted parameters end on a bound or have a standard error "
				"larger than their value, so the measurement does not determine them",
				undetermined, id->fit_np);
		fputc('.', f);
	}
	fputs("</p>\n", f);
}

void rpt_ident_html(FILE *f, const struct report *r)
{
	const struct rpt_vib *v = &r->vib[0];
	struct miss *miss = dl_calloc((size_t)(2 * v->table.n_rows + 1), sizeof *miss);
	int n = 0, ok_file = 0, ok_fit = 0, n_missed = 0;

	fputs("<h3>Identified dither torques (pair 1)</h3>\n<p>Each gyro's dither torque "
	      "identified from its build's vibration run: the operating deflection shape at the "
	      "frequency the gyro dithers at (<code>ditherlab ods</code>), fitted by weighted least "
	      "squares (weights: coherence) with the model's FRFs from that gyro's torque to every "
	      "accelerometer channel (<code>ditherlab model torque</code>). Phases are relative to "
	      "each gyro's reference channel. The shape residual is the part of the measured shape "
	      "the model does not reproduce.</p>\n",
	      f);
	torque_table(f, r);
	fit_text(f, r);
	fputs("<h3>Predicted beside measured (pair 1)</h3>\n<p>Each coupled component (the "
	      "response of an axis at the frequency of the gyro dithering about that axis) "
	      "measured (Table 9) and predicted by the model at the identified torques; "
	      "difference = 20 log<sub>10</sub> predicted / measured.</p>\n"
	      "<table id=\"model-vs-measured\">\n<tr><th data-col=\"point\">point</th>"
	      "<th data-col=\"axis\" class=\"l\">axis</th>"
	      "<th data-col=\"measured_before_m_s2\" class=\"w\">measured before (m/s&sup2;)</th>"
	      "<th data-col=\"measured_after_m_s2\" class=\"w\">measured after (m/s&sup2;)</th>"
	      "<th data-col=\"model_before_m_s2\" class=\"w\">model before (m/s&sup2;)</th>"
	      "<th data-col=\"diff_before_dB\" class=\"w\">before diff (dB)</th>"
	      "<th data-col=\"diff_before_fitted_dB\" class=\"w\">fitted (dB)</th>"
	      "<th data-col=\"model_after_m_s2\" class=\"w\">model after (m/s&sup2;)</th>"
	      "<th data-col=\"diff_after_dB\" class=\"w\">after diff (dB)</th>"
	      "<th data-col=\"diff_after_fitted_dB\" class=\"w\">fitted (dB)</th></tr>\n",
	      f);
	for (int k = 0; k < v->table.n_rows; k++) {
		const struct pk_row *row = &v->table.rows[k];
		int dec = pk_amp_decimals(row->before.amplitude, row->after.amplitude,
					  row->reduction);
		double db[2][2];

		if (!row->coupled)
			continue;
		fprintf(f, "<tr><td>%d</td><td class=\"l\">%c-axis</td><td>%.*f</td><td>%.*f</td>",
			row->point, row->axis - 32, dec, row->before.amplitude, dec,
			row->after.amplitude);
		predicted_cells(f, &r->m[0], row, row->before.amplitude, db[0]);
		predicted_cells(f, &r->m[1], row, row->after.amplitude, db[1]);
		fputs("</tr>\n", f);
		for (int s = 0; s < 2; s++) {
			n++;
			ok_file += fabs(db[s][0]) <= RPT_IDENT_MISS_DB;
			ok_fit += fabs(db[s][1]) <= RPT_IDENT_MISS_DB;
			if (!(fabs(db[s][1]) <= RPT_IDENT_MISS_DB) && isfinite(db[s][1]))
				miss[n_missed++] = (struct miss){ row->point, row->axis, s,
								  db[s][1] };
		}
	}
	fputs("</table>\n", f);
	verdict(f, r, n, ok_file, ok_fit, miss, n_missed);
	free(miss);
}

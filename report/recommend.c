/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * recommend.c - a design change in words and tables (report/recommend.h).
 * Every number comes from model/designchange.c; this file only lays it
 * out, the same way for the terminal, JSON and the HTML report.
 */
#include "recommend.h"
#include "../common/json.h"
#include "../model/imuresp.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

void rec_sentence(char *buf, size_t n, const struct imu_desc *d, const struct dcp_var *v,
		  double from, double to)
{
	if (v->kind == DCP_TRIM) {
		const struct imu_trim *t = &d->trim[v->iso];
		char at[96];
		snprintf(at, sizeof(at), "trim site %s (%.1f, %.1f, %.1f mm)", t->name,
			 t->pos[0] * 1e3, t->pos[1] * 1e3, t->pos[2] * 1e3);
		if (from == 0)
			snprintf(buf, n, "add %.1f g at %s", to * 1e3, at);
		else if (to == 0)
			snprintf(buf, n, "remove the %.1f g at %s", from * 1e3, at);
		else
			snprintf(buf, n, "change the mass at %s from %.1f g to %.1f g", at,
				 from * 1e3, to * 1e3);
	} else if (v->kind == DCP_STIFFNESS) {
		const struct imu_isolator *o = &d->iso[v->iso];
		snprintf(buf, n,
			 "fit isolator %s with a part %.2f times as stiff (k_axial %.1f -> %.1f "
			 "N/mm, k_radial %.1f -> %.1f N/mm)",
			 o->name, to / from, o->k_axial * from * 1e-3, o->k_axial * to * 1e-3,
			 o->k_radial * from * 1e-3, o->k_radial * to * 1e-3);
	} else {
		snprintf(buf, n, "move isolator %s in %c from %.1f mm to %.1f mm",
			 d->iso[v->iso].name, 'x' + v->coord, from * 1e3, to * 1e3);
	}
}

static void channel_parts(const struct imu_desc *d, int k, const char **point, char *axis, size_t n)
{
	int p, a;

	imr_accel_channel(d, k, &p, &a);
	*point = d->acc[p].name;
	snprintf(axis, n, "%s", d->acc[p].axis_name[a]);
}

void rec_component_name(char *buf, size_t n, const struct imu_desc *d, const struct dch_eval *e,
			int c)
{
	int g = e->gyro[c];
	const char *pt;
	char ax[8];

	channel_parts(d, c, &pt, ax, sizeof(ax));
	for (char *s = ax; *s; s++)
		*s = (char)toupper((unsigned char)*s);
	snprintf(buf, n, "point %s %s at %.1f Hz (g%d)", pt, ax, e->f1_Hz[g], g + 1);
}

/* "add 12.0 g at ...: RMS coupled acceleration -3.1 dB; point 5 Y ... -9.8 dB, ..." */
static void single_text(char *buf, size_t n, const struct imu_desc *d, const struct dcp_var *v,
			const struct dch_eval *e, const struct dch_single *s)
{
	size_t l;

	rec_sentence(buf, n, d, &v[s->var], s->from, s->to);
	l = strlen(buf);
	l += (size_t)snprintf(buf + l, l < n ? n - l : 0, ": RMS coupled acceleration %+.1f dB",
			      s->rms_db);
	for (int i = 0; i < s->n_top && l < n; i++) {
		char c[96];
		rec_component_name(c, sizeof(c), d, e, s->top[i]);
		l += (size_t)snprintf(buf + l, n - l, "%s %s %+.1f dB", i ? "," : ";", c,
				      s->top_db[i]);
	}
}

static double rms_db(const struct dch_eval *e)
{
	return 20 * log10(e->rms1 / e->rms0);
}

int rec_text(FILE *f, const struct imu_desc *d, const struct dcp_var *v, const struct dch_eval *e,
	     const struct rec_drive *drv, int n_best)
{
	char name[32], line[1024];

	fprintf(f,
		"\nPredicted coupled components (m/s^2 peak; each channel at the in-system\n"
		"resonance of the gyro along its axis)\n");
	fprintf(f, "torques: %s\n", drv->source);
	fprintf(f, "%-8s %-5s %17s %11s %11s %10s\n", "channel", "gyro", "frequency Hz", "before",
		"after", "change dB");
	for (int k = 0; k < e->na; k++) {
		int g = e->gyro[k];
		char fr[32];
		imr_accel_name(d, k, name, sizeof(name));
		snprintf(fr, sizeof(fr), "%.2f->%.2f", e->f0_Hz[g], e->f1_Hz[g]);
		fprintf(f, "%-8s g%-4d %17s %11.4e %11.4e %+10.2f\n", name, g + 1, fr,
			cabs(e->a0[k]), cabs(e->a1[k]), dch_change_db(e, k));
	}
	fprintf(f,
		"RMS over the %d components: %.4e -> %.4e m/s^2 (%+.2f dB); the largest: "
		"%.4e -> %.4e m/s^2\n",
		e->na, e->rms0, e->rms1, rms_db(e), e->worst0, e->worst1);
	if (!e->n_single) {
		fprintf(f, "\nThe design changes nothing: no recommendation.\n");
		return ferror(f) ? DL_EIO : 0;
	}
	fprintf(f, "\nWhat to change (each change alone, largest reduction first):\n");
	for (int i = 0; i < e->n_single && i < n_best; i++) {
		single_text(line, sizeof(line), d, v, e, &e->single[i]);
		fprintf(f, "%d. %s\n", i + 1, line);
	}
	if (e->n_single > n_best)
		fprintf(f, "(%d more changes of the design, each smaller alone)\n",
			e->n_single - n_best);
	return ferror(f) ? DL_EIO : 0;
}

static void json_complex(FILE *f, double complex z)
{
	fprintf(f, "[%.17g, %.17g]", creal(z), cimag(z));
}

static const char *unit_name(enum dcp_kind k)
{
	return k == DCP_TRIM ? "kg" : k == DCP_STIFFNESS ? "factor" : "m";
}

int rec_json(FILE *f, const struct imu_desc *d, const struct dcp_var *v, const struct dch_eval *e,
	     const struct rec_drive *drv, const struct provenance *prov)
{
	char name[64], ax[8], line[1024];
	const char *pt;

	/* the torques as formats/torques.md records, so that this file
	 * drives `model simulate --torques` of both designs */
	fprintf(f, "{\n  \"torques_source\": ");
	dl_json_string(f, drv->source);
	fprintf(f, ",\n  \"torques\": [");
	for (int g = 0; g < e->ng; g++) {
		fprintf(f, "%s{\"gyro\": \"g%d\", \"torque_Nm\": ", g ? ", " : "", g + 1);
		json_complex(f, drv->torque[g]);
		fputc('}', f);
	}
	fprintf(f, "],\n  \"gyros\": [");
	for (int g = 0; g < e->ng; g++)
		fprintf(f, "%s{\"gyro\": \"g%d\", \"f_before_Hz\": %.17g, \"f_after_Hz\": %.17g}",
			g ? ", " : "", g + 1, e->f0_Hz[g], e->f1_Hz[g]);
	fprintf(f, "],\n  \"rms_before\": %.17g, \"rms_after\": %.17g, \"rms_change_dB\": %.17g,\n",
		e->rms0, e->rms1, rms_db(e));
	fprintf(f, "  \"max_before\": %.17g, \"max_after\": %.17g,\n", e->worst0, e->worst1);
	fprintf(f, "  \"components\": [\n");
	for (int c = 0; c < e->na; c++) {
		imr_accel_name(d, c, name, sizeof(name));
		channel_parts(d, c, &pt, ax, sizeof(ax));
		fprintf(f, "    {\"gyro\": \"g%d\", \"channel\": ", e->gyro[c] + 1);
		dl_json_string(f, name);
		fprintf(f, ", \"point\": ");
		dl_json_string(f, pt);
		fprintf(f, ", \"axis\": ");
		dl_json_string(f, ax);
		fprintf(f, ", \"before\": ");
		json_complex(f, e->a0[c]);
		fprintf(f, ", \"after\": ");
		json_complex(f, e->a1[c]);
		fprintf(f, ", \"change_dB\": %.17g}%s\n", dch_change_db(e, c),
			c + 1 < e->na ? "," : "");
	}
	fprintf(f, "  ],\n  \"changes\": [\n");
	for (int i = 0; i < e->n_single; i++) {
		const struct dch_single *s = &e->single[i];
		dcp_var_name(d, &v[s->var], name, sizeof(name));
		fprintf(f,
			"    {\"rank\": %d, \"variable\": \"%s\", \"unit\": \"%s\", \"from\": %.17g, "
			"\"to\": %.17g, \"rms_change_dB\": %.17g, \"text\": ",
			i + 1, name, unit_name(v[s->var].kind), s->from, s->to, s->rms_db);
		single_text(line, sizeof(line), d, v, e, s);
		dl_json_string(f, line);
		fprintf(f, "}%s\n", i + 1 < e->n_single ? "," : "");
	}
	fprintf(f, "  ],\n  \"provenance\": ");
	prov_write_json(f, prov);
	fprintf(f, "\n}\n");
	return ferror(f) ? DL_EIO : 0;
}

static void html_esc(FILE *f, const char *s)
{
	for (; *s; s++) {
		if (*s == '<')
			fputs("&lt;", f);
		else if (*s == '>')
			fputs("&gt;", f);
		else if (*s == '&')
			fputs("&amp;", f);
		else
			fputc(*s, f);
	}
}

void rec_html(FILE *f, const struct imu_desc *d, const char *design_path, const struct dcp_var *v,
	      const struct dch_eval *e, const struct rec_drive *drv, int n_best)
{
	char name[32], line[1024];

	fprintf(f,
		"<section id=\"recommendation\">\n<h2>What to change: the recommended design</h2>\n");
	fprintf(f, "<p>The model's prediction for <code>");
	html_esc(f, design_path);
	fprintf(f, "</code> against <code>");
	html_esc(f, d->path);
	fprintf(f, "</code>, each gyro driven by the torques of ");
	html_esc(f, drv->source);
	fprintf(f,
		"; each accelerometer channel read at the in-system dither resonance of the "
		"gyro along its axis (the coupled component, the paper's Table 8).  RMS of the "
		"%d coupled components: %.3e &rarr; %.3e m/s&sup2; (<b>%+.1f dB</b>).</p>\n",
		e->na, e->rms0, e->rms1, rms_db(e));
	if (!e->n_single)
		fprintf(f, "<p>The design changes nothing: no recommendation.</p>\n");
	else
		fprintf(f, "<ol class=\"recommend\">\n");
	for (int i = 0; i < e->n_single && i < n_best; i++) {
		single_text(line, sizeof(line), d, v, e, &e->single[i]);
		fprintf(f, "<li>");
		html_esc(f, line);
		fprintf(f, "</li>\n");
	}
	if (e->n_single)
		fprintf(f, "</ol>\n");
	fprintf(f,
		"<table class=\"num\" id=\"recommendation-components\"><thead><tr>"
		"<th data-col=\"channel\">channel</th><th data-col=\"gyro\">gyro</th>"
		"<th data-col=\"frequency_Hz\">frequency Hz</th>"
		"<th data-col=\"before_m_s2\">before m/s&sup2;</th>"
		"<th data-col=\"after_m_s2\">after m/s&sup2;</th>"
		"<th data-col=\"change_dB\">change dB</th></tr></thead><tbody>\n");
	for (int k = 0; k < e->na; k++) {
		int g = e->gyro[k];
		imr_accel_name(d, k, name, sizeof(name));
		fprintf(f, "<tr><td>");
		html_esc(f, name);
		fprintf(f,
			"</td><td>g%d</td><td>%.2f &rarr; %.2f</td><td>%.3e</td><td>%.3e</td>"
			"<td>%+.2f</td></tr>\n",
			g + 1, e->f0_Hz[g], e->f1_Hz[g], cabs(e->a0[k]), cabs(e->a1[k]),
			dch_change_db(e, k));
	}
	fprintf(f, "</tbody></table>\n</section>\n");
}

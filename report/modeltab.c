/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * modeltab.c - the IMU model's results as text, tables and files
 * (report/modeltab.h).  The text layouts are those `ditherlab model` has
 * always printed; result tables carry 17 significant digits, so that
 * every number reads back to the same double.
 */
#include "modeltab.h"
#include "../common/json.h"
#include "../formats/provenance.h"
#include "../model/imuresp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int status(FILE *f)
{
	return ferror(f) ? DL_EIO : 0;
}

const char *modeltab_damping_text(const struct imodel *m)
{
	return imodel_paper_damping(m) ? "paper (one factor on the whole K, Eq. 15)"
				       : "per element (isolators: their loss factor; dither: 1/Q)";
}

/* ---- modes ---- */

static void print_modes(FILE *f, const struct imu_desc *d, const struct imodel *m,
			const struct imodel_modes *md)
{
	int n = md->n, ng = imodel_ngyros(m);

	fprintf(f, "IMU %s (%s), sha256 %s\n", d->path, d->name, d->sha256);
	fprintf(f, "model: %d DOF (block 6 + %d gyro dither), damping %s\n\n", n, ng,
		modeltab_damping_text(m));
	fprintf(f, "mode   f (Hz)  dominant  kinetic-energy distribution (%%) per DOF\n");
	fprintf(f, "                         ");
	for (int k = 0; k < n; k++)
		fprintf(f, "%7s", imodel_dof_name(m, k));
	fputc('\n', f);
	for (int r = 0; r < n; r++) {
		fprintf(f, "%4d %9.3f  %-8s ", r + 1, md->freq_Hz[r],
			imodel_dof_name(m, md->dominant[r]));
		for (int k = 0; k < n; k++)
			fprintf(f, "%7.2f", md->ked[r][k]);
		fputc('\n', f);
	}
	fprintf(f, "\nmode shapes (mass-normalised, m / rad per sqrt(kg))\n     ");
	for (int k = 0; k < n; k++)
		fprintf(f, " %10s", imodel_dof_name(m, k));
	fputc('\n', f);
	for (int r = 0; r < n; r++) {
		fprintf(f, "%4d ", r + 1);
		for (int k = 0; k < n; k++)
			fprintf(f, " %10.3e", md->shape[r][k]);
		fputc('\n', f);
	}
	fprintf(f, "\ndither modes (decoupling rate = kinetic energy in the dither DOF)\n");
	for (int g = 0; g < ng; g++) {
		int r = md->dither_mode[g];
		fprintf(f,
			"  gyro %-4s fixed-base %8.3f Hz  in-system %8.3f Hz  (mode %d, %.2f%%)\n",
			imodel_gyro(m, g)->name, imodel_gyro(m, g)->dither_Hz, md->freq_Hz[r],
			r + 1, md->ked[r][6 + g]);
	}
}

static void print_decoupling(FILE *f, const struct imodel_decoupling *dc)
{
	const double *e = dc->elastic_centre;

	fprintf(f, "\nelastic centre of the isolators: %.3f %.3f %.3f mm from the centroid\n",
		e[0] * 1e3, e[1] * 1e3, e[2] * 1e3);
	fprintf(f,
		"  ||K_t,theta|| = %.4g N/rad at the centroid, %.4g N/rad at the elastic centre\n",
		dc->coupling_at_c, dc->coupling_at_ec);
	fprintf(f, "decoupling condition Eq. 24 (isolator layout about the centroid; 0 = met)\n");
	fprintf(f, "  sum x = %.3f  sum y = %.3f  sum z = %.3f mm\n", dc->eq24[0] * 1e3,
		dc->eq24[1] * 1e3, dc->eq24[2] * 1e3);
	fprintf(f, "  sum xy = %.1f  sum xz = %.1f  sum yz = %.1f mm^2\n", dc->eq24[3] * 1e6,
		dc->eq24[4] * 1e6, dc->eq24[5] * 1e6);
	fprintf(f,
		"decoupling condition Eq. 25 (products of inertia of the locked IMU; 0 = met)\n");
	fprintf(f,
		"  Pxy = %.1f  Pxz = %.1f  Pyz = %.1f kg mm^2; largest / smallest moment = 1/%.0f\n",
		dc->eq25[0] * 1e6, dc->eq25[1] * 1e6, dc->eq25[2] * 1e6,
		dc->eq25_rel > 0 ? 1 / dc->eq25_rel : INFINITY);
	fprintf(f, "  locked total: %.4g kg, inertia diag %.4g %.4g %.4g kg mm^2\n",
		dc->locked_mass, dc->locked_inertia[0][0] * 1e6, dc->locked_inertia[1][1] * 1e6,
		dc->locked_inertia[2][2] * 1e6);
}

int modeltab_modes_text(FILE *f, const struct imu_desc *d, const struct imodel *m,
			const struct imodel_modes *md, const struct imodel_decoupling *dc)
{
	print_modes(f, d, m, md);
	print_decoupling(f, dc);
	return status(f);
}

/* The modes as result tables (restab: csv, json, md), every number with
 * 17 significant digits so that it reads back to the same double. */
#define FULL "%.17g"

static struct restab *modes_table(const struct imodel *m, const struct imodel_modes *md,
				  bool shapes)
{
	const char *cols[2 + IMODEL_MAX_DOF + 1];
	char names[IMODEL_MAX_DOF][32], row[64 * (IMODEL_MAX_DOF + 3)];
	int n = md->n, nc = 0;
	struct restab *t;

	cols[nc++] = "mode";
	if (!shapes) {
		cols[nc++] = "f_Hz";
		cols[nc++] = "dominant";
	}
	for (int k = 0; k < n; k++) {
		snprintf(names[k], sizeof(names[k]), "%s_%s", shapes ? "shape" : "ked_percent",
			 imodel_dof_name(m, k));
		cols[nc++] = names[k];
	}
	t = restab_create(shapes ? "mode shapes" : "modes", nc, cols);
	if (shapes)
		restab_note(t, "mass-normalised: m or rad per sqrt(kg)");
	else
		restab_note(t, "kinetic-energy distribution of each mode over the DOF, percent");
	for (int r = 0; r < n; r++) {
		int l = snprintf(row, sizeof(row), "%d", r + 1);
		if (!shapes)
			l += snprintf(row + l, sizeof(row) - l, "\t" FULL "\t%s", md->freq_Hz[r],
				      imodel_dof_name(m, md->dominant[r]));
		for (int k = 0; k < n; k++)
			l += snprintf(row + l, sizeof(row) - l, "\t" FULL,
				      shapes ? md->shape[r][k] : md->ked[r][k]);
		restab_row(t, "%s", row);
	}
	return t;
}

static struct restab *dither_table(const struct imodel *m, const struct imodel_modes *md)
{
	static const char *cols[] = { "gyro", "fixed_base_Hz", "in_system_Hz", "mode",
				      "decoupling_rate_percent" };
	struct restab *t = restab_create("dither modes", 5, cols);

	restab_note(t, "decoupling rate = kinetic energy of the mode in the gyro's dither DOF");
	for (int g = 0; g < imodel_ngyros(m); g++) {
		int r = md->dither_mode[g];
		restab_row(t, "%s\t" FULL "\t" FULL "\t%d\t" FULL, imodel_gyro(m, g)->name,
			   imodel_gyro(m, g)->dither_Hz, md->freq_Hz[r], r + 1, md->ked[r][6 + g]);
	}
	return t;
}

static struct restab *decoupling_table(const struct imodel_decoupling *dc)
{
	static const char *cols[] = { "quantity", "value", "unit" };
	static const char *eq24[] = { "eq24_sum_x",  "eq24_sum_y",  "eq24_sum_z",
				      "eq24_sum_xy", "eq24_sum_xz", "eq24_sum_yz" };
	static const char *eq25[] = { "eq25_Pxy", "eq25_Pxz", "eq25_Pyz" };
	struct restab *t = restab_create("decoupling", 3, cols);

	restab_note(t, "positions relative to the centroid; Eq. 24 and Eq. 25 are met at 0");
	for (int k = 0; k < 3; k++)
		restab_row(t, "elastic_centre_%c\t" FULL "\tm", 'x' + k, dc->elastic_centre[k]);
	restab_row(t, "coupling_at_centroid\t" FULL "\tN/rad", dc->coupling_at_c);
	restab_row(t, "coupling_at_elastic_centre\t" FULL "\tN/rad", dc->coupling_at_ec);
	for (int k = 0; k < 6; k++)
		restab_row(t, "%s\t" FULL "\t%s", eq24[k], dc->eq24[k], k < 3 ? "m" : "m^2");
	for (int k = 0; k < 3; k++)
		restab_row(t, "%s\t" FULL "\tkg m^2", eq25[k], dc->eq25[k]);
	restab_row(t, "eq25_largest_over_smallest_moment\t" FULL "\t1", dc->eq25_rel);
	restab_row(t, "locked_mass\t" FULL "\tkg", dc->locked_mass);
	for (int i = 0; i < 3; i++)
		for (int j = i; j < 3; j++)
			restab_row(t, "locked_inertia_%c%c\t" FULL "\tkg m^2", 'x' + i, 'x' + j,
				   dc->locked_inertia[i][j]);
	return t;
}

int modeltab_modes_tables(FILE *f, enum restab_format fmt, const struct imu_desc *d,
			  const struct imodel *m, const struct imodel_modes *md,
			  const struct imodel_decoupling *dc, const char *command_line)
{
	struct restab *t[4] = { modes_table(m, md, false), modes_table(m, md, true),
				dither_table(m, md), decoupling_table(dc) };
	struct provenance prov = { .command_line = command_line, .source_kind = "model" };
	int rc;

	restab_note(t[0], "imu %s sha256 %s; %d DOF; damping %s", d->path, d->sha256, md->n,
		    modeltab_damping_text(m));
	prov_add_source(&prov, d->path, d->sha256);
	rc = restab_print(f, fmt, t, 4, &prov) ? DL_EIO : 0;
	for (int i = 0; i < 4; i++)
		restab_destroy(t[i]);
	return rc;
}

/* ---- frf ---- */

/* The fewest decimals (up to 15) that write x back within a billionth
 * of a step: the grid's own resolution, so --fmin 493.8203 --step 1e-4
 * labels lines 493.8203, 493.8204 (not 493.82 twice, nor 493.82040000000001). */
static int grid_decimals(double x, double step)
{
	char buf[64];

	for (int d = 0; d < 15; d++) {
		snprintf(buf, sizeof(buf), "%.*f", d, x);
		if (fabs(strtod(buf, NULL) - x) <= 1e-9 * step)
			return d;
	}
	return 15;
}

void modeltab_grid_init(struct modeltab_grid *g, double fmin, double fmax, double step)
{
	g->fmin = fmin;
	g->step = step;
	g->n = (int)floor((fmax - fmin) / step + 1e-9) + 1;
	g->decimals = grid_decimals(fmin, step);
	if (grid_decimals(step, step) > g->decimals)
		g->decimals = grid_decimals(step, step);
}

const char *modeltab_grid_label(const struct modeltab_grid *g, int l, char *buf, size_t n)
{
	size_t k = (size_t)snprintf(buf, n, "%.*f", g->decimals, g->fmin + l * g->step);

	if (g->decimals > 0 && k < n) {
		while (buf[k - 1] == '0')
			buf[--k] = 0;
		if (buf[k - 1] == '.')
			buf[--k] = 0;
	}
	return buf;
}

int modeltab_frf_csv(FILE *f, const struct imu_desc *d, const struct imodel *m,
		     const struct modeltab_grid *s, const double complex *H,
		     const char *command_line)
{
	int ng = imodel_ngyros(m), nr = IMR_TABLE2 + imr_n_accel(d);
	char name[64], fb[64];

	fprintf(f, "# ditherlab %s model frf; command: %s\n", DITHERLAB_VERSION, command_line);
	fprintf(f, "# imu: %s sha256 %s; damping %s\n", d->path, d->sha256,
		modeltab_damping_text(m));
	fprintf(f,
		"# excitation gN: unit dither torque (N m) of gyro N; tx..tz: m, rx..rz: rad,"
		" accPA: m/s^2 at point P axis A; dB = 20 log10 |H| in those units\n");
	fprintf(f, "f_Hz");
	for (int g = 0; g < ng; g++)
		for (int r = 0; r < nr; r++) {
			imr_response_name(d, r, name, sizeof(name));
			fprintf(f, ",g%s.%s_dB,g%s.%s_deg", imodel_gyro(m, g)->name, name,
				imodel_gyro(m, g)->name, name);
		}
	fputc('\n', f);
	for (int l = 0; l < s->n; l++) {
		fputs(modeltab_grid_label(s, l, fb, sizeof(fb)), f);
		for (int g = 0; g < ng; g++)
			for (int r = 0; r < nr; r++) {
				double complex h = H[((size_t)l * ng + g) * nr + r];
				fprintf(f, ",%.6f,%.4f", imr_db(h), carg(h) * 180 / M_PI);
			}
		fputc('\n', f);
	}
	return status(f);
}

int modeltab_frf_json(FILE *f, const struct imu_desc *d, const struct imodel *m,
		      const struct modeltab_grid *s, const double complex *H,
		      const char *command_line)
{
	int ng = imodel_ngyros(m), nr = IMR_TABLE2 + imr_n_accel(d);
	char name[64], fb[64];
	struct provenance prov = { .command_line = command_line, .source_kind = "model" };

	prov_add_source(&prov, d->path, d->sha256);
	fputs("{\n  \"provenance\": ", f);
	prov_write_json(f, &prov);
	fprintf(f, ",\n  \"damping\": \"%s\",\n",
		imodel_paper_damping(m) ? "paper" : "per-element");
	fprintf(f, "  \"f_Hz\": [");
	for (int l = 0; l < s->n; l++)
		fprintf(f, "%s%s", l ? ", " : "", modeltab_grid_label(s, l, fb, sizeof(fb)));
	fprintf(f, "],\n  \"responses\": [\n");
	for (int g = 0; g < ng; g++)
		for (int r = 0; r < nr; r++) {
			imr_response_name(d, r, name, sizeof(name));
			fprintf(f,
				"    {\"excitation\": \"g%s\", \"response\": \"%s\", \"unit\": \"%s\",\n      \"dB\": [",
				imodel_gyro(m, g)->name, name,
				r < 3   ? "m/(N m)"
				: r < 6 ? "rad/(N m)"
					: "(m/s^2)/(N m)");
			for (int l = 0; l < s->n; l++)
				fprintf(f, "%s%.6f", l ? ", " : "",
					imr_db(H[((size_t)l * ng + g) * nr + r]));
			fprintf(f, "],\n      \"phase_deg\": [");
			for (int l = 0; l < s->n; l++)
				fprintf(f, "%s%.4f", l ? ", " : "",
					carg(H[((size_t)l * ng + g) * nr + r]) * 180 / M_PI);
			fprintf(f, "]}%s\n", (g == ng - 1 && r == nr - 1) ? "" : ",");
		}
	fprintf(f, "  ]\n}\n");
	return status(f);
}

/* ---- Table 3 and Table 4 ---- */

int modeltab_table3(FILE *f, const struct imu_desc *d, const struct imu_desc *o)
{
	fprintf(f, "\nTable 3: isolator positions (mm), * = changed by the optimizer\n");
	fprintf(f, "%-10s %10s %10s %10s\n", "isolator", "x", "y", "z");
	for (int j = 0; j < d->n_isolators; j++) {
		fprintf(f, "%-10s", d->iso[j].name);
		for (int a = 0; a < 3; a++) {
			bool ch = fabs(o->iso[j].pos[a] - d->iso[j].pos[a]) > 1e-9;
			fprintf(f, " %9.3f%c", o->iso[j].pos[a] * 1e3, ch ? '*' : ' ');
		}
		fputc('\n', f);
	}
	return status(f);
}

int modeltab_design_extra(FILE *f, const struct imu_desc *d, const struct imu_desc *o)
{
	bool any = false;

	for (int j = 0; j < d->n_isolators; j++)
		if (fabs(o->iso[j].k_axial / d->iso[j].k_axial - 1) > 1e-12) {
			if (!any)
				fprintf(f,
					"\nisolator stiffness (N/mm), changed by the optimizer\n"
					"%-10s %21s %21s\n",
					"isolator", "k_axial", "k_radial");
			any = true;
			fprintf(f, "%-10s %9.2f -> %8.2f %9.2f -> %8.2f\n", d->iso[j].name,
				d->iso[j].k_axial * 1e-3, o->iso[j].k_axial * 1e-3,
				d->iso[j].k_radial * 1e-3, o->iso[j].k_radial * 1e-3);
		}
	any = false;
	for (int t = 0; t < d->n_trims; t++)
		if (o->trim[t].mass != d->trim[t].mass) {
			if (!any)
				fprintf(f,
					"\ntrim masses (g), changed by the optimizer\n"
					"%-10s %28s %9s %16s\n",
					"site", "position mm", "range g", "mass g");
			any = true;
			fprintf(f, "%-10s %8.1f %8.1f %8.1f %4.0f-%-4.0f %7.2f -> %6.2f\n",
				d->trim[t].name, d->trim[t].pos[0] * 1e3, d->trim[t].pos[1] * 1e3,
				d->trim[t].pos[2] * 1e3, d->trim[t].mass_min * 1e3,
				d->trim[t].mass_max * 1e3, d->trim[t].mass * 1e3,
				o->trim[t].mass * 1e3);
		}
	return status(f);
}

int modeltab_table4_header(FILE *f, const struct imodel *m)
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], n = dcp_peak_columns(m, pairs);
	char name[32];

	fprintf(f, "%-34s", "coupled response peaks (dB)");
	for (int k = 0; k < n; k++) {
		dcp_peak_name(m, pairs[k][0], pairs[k][1], name, sizeof(name));
		fprintf(f, " %8s", name);
	}
	fputc('\n', f);
	fprintf(f,
		"  dB re 1 rad/(N m): H_irj is the block's rotation about gyro j's axis per N m\n"
		"  of gyro i's dither torque, at gyro j's in-system dither resonance\n");
	return status(f);
}

int modeltab_table4_row(FILE *f, const struct imodel *m, const char *label,
			double pk[IMU_MAX_GYROS][IMU_MAX_GYROS])
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], n = dcp_peak_columns(m, pairs);

	fprintf(f, "%-34.34s", label);
	for (int k = 0; k < n; k++)
		fprintf(f, " %8.2f", pk[pairs[k][0]][pairs[k][1]]);
	fputc('\n', f);
	return status(f);
}

int modeltab_table4_change(FILE *f, const struct imodel *m, double a[IMU_MAX_GYROS][IMU_MAX_GYROS],
			   double b[IMU_MAX_GYROS][IMU_MAX_GYROS])
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], n = dcp_peak_columns(m, pairs);

	fprintf(f, "%-34s", "  change (dB)");
	for (int k = 0; k < n; k++)
		fprintf(f, " %+8.2f", b[pairs[k][0]][pairs[k][1]] - a[pairs[k][0]][pairs[k][1]]);
	fputc('\n', f);
	return status(f);
}

int modeltab_resonances(FILE *f, const struct imodel *m, const double *fr)
{
	fprintf(f, "  at the in-system dither resonances:");
	for (int g = 0; g < imodel_ngyros(m); g++)
		fprintf(f, " gyro %s %.3f Hz", imodel_gyro(m, g)->name, fr[g]);
	fputc('\n', f);
	return status(f);
}

int modeltab_peaks_json_begin(FILE *f, const struct imodel *m, const struct provenance *prov)
{
	fputs("{\n  \"provenance\": ", f);
	prov_write_json(f, prov);
	fprintf(f,
		",\n  \"damping\": \"%s\",\n  \"unit\": \"dB re 1 rad/(N m), "
		"at the in-system dither resonances\",\n  \"files\": [\n",
		imodel_paper_damping(m) ? "paper" : "per-element");
	return status(f);
}

/* One file's Table 4 as a JSON object. */
int modeltab_peaks_json_file(FILE *f, const struct imu_desc *d, const struct imodel *m,
			     double pk[IMU_MAX_GYROS][IMU_MAX_GYROS], const double *fr,
			     double objective, bool last)
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], n = dcp_peak_columns(m, pairs);
	char name[32];

	fprintf(f, "    {\"imu\": ");
	dl_json_string(f, d->path);
	fprintf(f, ", \"sha256\": \"%s\",\n     \"dither_resonances_Hz\": {", d->sha256);
	for (int g = 0; g < imodel_ngyros(m); g++) {
		fprintf(f, "%s", g ? ", " : "");
		dl_json_string(f, imodel_gyro(m, g)->name);
		fprintf(f, ": %.6f", fr[g]);
	}
	fprintf(f, "},\n     \"coupled_peaks_dB\": {");
	for (int k = 0; k < n; k++) {
		dcp_peak_name(m, pairs[k][0], pairs[k][1], name, sizeof(name));
		fprintf(f, "%s\"%s\": %.4f", k ? ", " : "", name, pk[pairs[k][0]][pairs[k][1]]);
	}
	fprintf(f, "},\n     \"direct_peaks_dB\": {");
	for (int g = 0; g < imodel_ngyros(m); g++) {
		fprintf(f, "%s", g ? ", " : "");
		dl_json_string(f, imodel_gyro(m, g)->name);
		fprintf(f, ": %.4f", pk[g][g]);
	}
	fprintf(f, "},\n     \"objective_eq28\": %.12g}%s\n", objective, last ? "" : ",");
	return status(f);
}

int modeltab_peaks_json_end(FILE *f)
{
	fprintf(f, "  ]\n}\n");
	return status(f);
}

/* ---- optimize and simulate ---- */

/* "Eq. 28 (beta1 1, beta2 1<sep>" or the coupled objective's words, up
 * to where "the in-system dither resonances)" follows. */
static void objective_name(char *buf, size_t n, const struct dcp_options *o, const char *sep)
{
	if (o->objective != DCP_EQ28)
		snprintf(buf, n,
			 "%s coupled acceleration, m/s^2 (every accelerometer channel, "
			 "torques held%s",
			 o->objective == DCP_COUPLED ? "RMS" : "largest", sep);
	else
		snprintf(buf, n, "Eq. 28 (beta1 %g, beta2 %g%s", o->w.beta1, o->w.beta2, sep);
}

void modeltab_optimize_header(char *buf, size_t n, const struct imu_desc *d,
			      const struct dcp_options *o, const struct dcp_result *res,
			      const char *command_line)
{
	char obj[160];

	objective_name(obj, sizeof(obj), o, ", at");
	snprintf(buf, n,
		 "written by ditherlab %s: %s\n"
		 "from %s (sha256 %s)\n"
		 "objective %s the in-system dither resonances): %.6g -> %.6g\n"
		 "NLopt %s (%d evaluations) + BOBYQA (%d), seed %llu\n",
		 DITHERLAB_VERSION, command_line, d->path, d->sha256, obj, res->F0, res->F,
		 dcp_algorithm_name(o->global), res->evals_global, res->evals_local,
		 (unsigned long long)o->seed);
}

/* An NLopt result code by its name, as NLopt's documentation gives it. */
static const char *stage_result(int code, int evals)
{
	if (evals == 0)
		return "not run";
	return dcp_result_name(code);
}

int modeltab_optimize_summary(FILE *f, const struct dcp_options *o, const struct dcp_result *res,
			      int nv)
{
	char obj[160];

	objective_name(obj, sizeof(obj), o, "; evaluated at");
	fprintf(f, "objective %s the in-system dither resonances)\n", obj);
	fprintf(f, "  before %.6g  after %.6g  (%.2f dB)\n", res->F0, res->F,
		20 * log10(res->F / res->F0));
	fprintf(f,
		"  %d free variables; %d global + %d BOBYQA evaluations in %.2f s\n"
		"  NLopt: global stage %s, BOBYQA %s\n",
		nv, res->evals_global, res->evals_local, res->seconds,
		stage_result(res->nlopt_global, res->evals_global),
		stage_result(res->nlopt_local, res->evals_local));
	return status(f);
}

int modeltab_simulate_summary(FILE *f, const struct imu_desc *d, const struct imsim_report *rep)
{
	for (int g = 0; g < d->n_gyros; g++)
		if (rep->torque_Nm[g] == 0)
			fprintf(f, "gyro %s: %.3f Hz in-system, dither off\n", d->gyro[g].name,
				rep->f_Hz[g]);
		else
			fprintf(f,
				"gyro %s: %.3f Hz in-system, dither %.2f arcsec peak, torque %.4g N m peak\n",
				d->gyro[g].name, rep->f_Hz[g], rep->amplitude_arcsec[g],
				rep->torque_Nm[g]);
	return status(f);
}

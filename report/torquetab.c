/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * torquetab.c - tables of torque identification and model updating
 * (report/torquetab.h).
 */
#include "torquetab.h"
#include "../common/json.h"
#include "../model/imuresp.h"

#include <complex.h>
#include <math.h>
#include <string.h>

static int status(FILE *f)
{
	return ferror(f) ? DL_EIO : 0;
}

/* A JSON number, null for what JSON cannot hold. */
static void jnum(FILE *f, double v)
{
	if (isfinite(v))
		fprintf(f, "%.9g", v);
	else
		fputs("null", f);
}

static void jcomplex(FILE *f, double complex z)
{
	fputc('[', f);
	jnum(f, creal(z));
	fputs(", ", f);
	jnum(f, cimag(z));
	fputc(']', f);
}

int tqtab_torque_json(FILE *f, const struct imu_desc *d, const struct tqid_meas *meas,
		      const struct tqid_result *res)
{
	fputs("[\n", f);
	for (int g = 0; g < res->ng; g++) {
		const struct tqid_gyro_meas *mg = &meas->g[g];
		const struct tqid_gyro_result *o = &res->g[g];
		/* "gN": the N-th gyro of the IMU file, as formats/torques.md
		 * reads it back (the run may name its gyros otherwise) */
		fprintf(f, "  {\"gyro\": \"g%d\"", mg->gyro + 1);
		fputs(", \"torque_Nm\": ", f);
		jcomplex(f, o->torque);
		fputs(", \"dither_arcsec\": ", f);
		jnum(f, o->dither_arcsec);
		fputs(", \"residual_rel\": ", f);
		jnum(f, o->rel);
		fputs(", \"channels\": [\n", f);
		for (int k = 0; k < mg->n; k++) {
			char name[48];
			imr_accel_name(d, mg->chan[k], name, sizeof name);
			fputs("    {\"channel\": ", f);
			dl_json_string(f, name);
			fputs(", \"measured\": ", f);
			jcomplex(f, mg->y[k]);
			fputs(", \"predicted\": ", f);
			jcomplex(f, o->p[k]);
			fputs(", \"error_dB\": ", f);
			jnum(f, o->error_dB[k]);
			fprintf(f, "}%s\n", k + 1 < mg->n ? "," : "");
		}
		fprintf(f, "  ]}%s\n", g + 1 < res->ng ? "," : "");
	}
	fputs("]\n", f);
	return status(f);
}

static double deg(double complex z)
{
	return carg(z) * 180 / M_PI;
}

int tqtab_torque_text(FILE *f, const struct imu_desc *d, const struct tqid_meas *meas,
		      const struct tqid_result *res)
{
	fprintf(f,
		"dither torques of %s identified with the model of %s\n"
		"(weighted least squares per gyro, weights = coherence; phases relative to each "
		"gyro's reference channel)\n",
		meas->source, d->path);
	for (int g = 0; g < res->ng; g++) {
		const struct tqid_gyro_meas *mg = &meas->g[g];
		const struct tqid_gyro_result *o = &res->g[g];
		fprintf(f,
			"\ngyro %s (IMU gyro %s) at %.3f Hz: torque %.4g N m peak, phase %.1f deg; "
			"dither %.2f arcsec peak\n"
			"  relative residual %.4g (%.1f dB), torque standard error %.2g%%\n",
			mg->name, d->gyro[mg->gyro].name, o->f_Hz, cabs(o->torque), deg(o->torque),
			o->dither_arcsec, o->rel, o->rel_dB, 100 * o->torque_rse);
		if (o->poor)
			fprintf(f,
				"  WARNING: poor fit (residual above %.0f dB): the model does not "
				"explain this shape\n",
				TQID_POOR_DB);
		if (o->ill)
			fprintf(f,
				"  WARNING: ill-conditioned: the torque is determined to only %.0f%%\n",
				100 * o->torque_rse);
		fprintf(f, "  %-7s %12s %9s %12s %9s %9s %9s\n", "channel", "measured", "phase",
			"predicted", "phase", "diff dB", "error dB");
		for (int k = 0; k < mg->n; k++) {
			char name[48];
			imr_accel_name(d, mg->chan[k], name, sizeof name);
			fprintf(f, "  %-7s %12.5g %9.2f %12.5g %9.2f %9.2f %9.2f\n", name,
				cabs(mg->y[k]), deg(mg->y[k]), cabs(o->p[k]), deg(o->p[k]),
				imr_db(o->p[k]) - imr_db(mg->y[k]), o->error_dB[k]);
		}
	}
	fputs("\n(m/s^2 peak; diff dB = 20 log10 |predicted| / |measured|, error dB = 20 log10 "
	      "|measured - predicted| / |measured|)\n",
	      f);
	return status(f);
}

int tqtab_fit_text(FILE *f, const struct mfit_param *p, const struct tqid_meas *meas,
		   const struct mfit_options *o, const struct mfit_result *res)
{
	int flagged = 0;

	fprintf(f,
		"model fit: %d free parameters, %d run%s, torques by variable projection; "
		"MINPACK Levenberg-Marquardt (lmdif), %d start%s (seed %llu), best start %d\n"
		"  %d iterations, %d evaluations, MINPACK info %d; Jacobian rank %d of %d\n",
		res->np, res->nmeas, res->nmeas == 1 ? "" : "s", o->starts,
		o->starts == 1 ? "" : "s", (unsigned long long)o->seed, res->best_start + 1,
		res->iterations, res->evaluations, res->info, res->rank, res->np);
	fprintf(f, "residual (RMS relative, all gyros): before %.2f dB, after %.2f dB (%+.2f dB)\n",
		res->residual0_dB, res->residual_dB, res->residual_dB - res->residual0_dB);
	for (int k = 0; k < res->nmeas; k++)
		fprintf(f, "  %s: %.2f dB -> %.2f dB\n", meas[k].source, res->meas0_dB[k],
			res->meas_dB[k]);
	fprintf(f, "\n  %-6s %14s %12s %14s %24s\n", "param", "estimate", "std error", "start",
		"bounds");
	for (int i = 0; i < res->np; i++)
		fprintf(f, "  %-6s %14.6g %12.3g %14.6g   [%.6g, %.6g] %s%s\n", p[i].name,
			res->x[i], res->se[i], p[i].x0, p[i].lo, p[i].hi, p[i].unit,
			res->on_bound[i] ? "  ON A BOUND (widen with --bounds)" : "");
	for (int a = 0; a < res->np; a++)
		for (int b = a + 1; b < res->np; b++)
			if (fabs(res->corr[a][b]) > TQTAB_CORR_FLAG) {
				if (!flagged++)
					fputs("\nnot separately identifiable (|correlation| > 0.95):\n",
					      f);
				fprintf(f, "  %s and %s: %.4f\n", p[a].name, p[b].name,
					res->corr[a][b]);
			}
	if (res->rank < res->np)
		fputs("\nWARNING: the Jacobian is rank deficient: some free parameters do not change "
		      "the residual at all; no standard errors\n",
		      f);
	return status(f);
}

void tqtab_fit_header(char *buf, size_t n, const struct imu_desc *d, const struct tqid_meas *meas,
		      const struct mfit_param *p, const struct mfit_options *o,
		      const struct mfit_result *res, const char *command_line)
{
	size_t l = (size_t)snprintf(buf, n,
				    "written by ditherlab %s: %s\nfrom %s (sha256 %s)\nfitted to",
				    DITHERLAB_VERSION, command_line, d->path, d->sha256);

	for (int k = 0; k < res->nmeas && l < n; k++)
		l += (size_t)snprintf(buf + l, n - l, " %s", meas[k].source);
	for (int i = 0; i < res->np && l < n; i++)
		l += (size_t)snprintf(buf + l, n - l, "\nfitted %s = %.8g +- %.2g %s (was %.8g)",
				      p[i].name, res->x[i], res->se[i], p[i].unit, p[i].x0);
	if (l < n)
		snprintf(buf + l, n - l,
			 "\nresidual %.2f dB -> %.2f dB; MINPACK lmdif, %d iterations, starts %d, "
			 "seed %llu\n",
			 res->residual0_dB, res->residual_dB, res->iterations, o->starts,
			 (unsigned long long)o->seed);
}

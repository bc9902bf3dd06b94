/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-model.c - `ditherlab model SUB IMU ...`: the IMU dynamic model from
 * the command line.  One command with sub-subcommands dispatched from the
 * table below (modes, frf, peaks here; optimize, simulate, torque and
 * fit in cmd-model-<sub>.c); each parses its
 * options, calls model/ for the numbers and report/modeltab for the
 * tables and files.
 */
#include "modelcli.h"
#include "commands.h"
#include "../model/imuresp.h"
#include "../model/decouple.h"
#include "progline.h"
#include "../report/modeltab.h"
#include "../formats/provenance.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int modes_format; /* of "text|csv|json|md" */
static int frf_format;   /* 0 csv, 1 json */
static int peaks_format; /* 0 text, 1 json */
static struct frf_cli {
	double fmin, fmax, step;
	const char *uff;
	bool uff_binary;
} frf = { 0, 800, 0.5, NULL, false };

static const struct po_opt modes_opts[] = {
	PO_ENUM_OPT(0, "format", &modes_format, "F", "text|csv|json|md",
		    "text (default: 3 decimals), csv, json or md\n"
		    "(csv and json carry every number at full precision)"),
	PO_INCLUDE_TABLE(model_common_opts), PO_END_OF_TABLE
};

static const struct po_opt frf_opts[] = {
	PO_DOUBLE_ANY(0, "fmin", &frf.fmin, "F", "lowest line of the sweep, Hz (default 0)"),
	PO_DOUBLE_ANY(0, "fmax", &frf.fmax, "F", "highest line, Hz (default 800)"),
	PO_DOUBLE_ANY(0, "step", &frf.step, "F",
		      "line spacing, Hz (default 0.5: 1601 lines); f_Hz is\n"
		      "printed with the digits the grid needs"),
	PO_ENUM_OPT(0, "format", &frf_format, "F", "csv|json", "csv (default) or json"),
	PO_STRING_OPT(0, "uff", &frf.uff, "FILE",
		      "also every FRF (complex) as UFF dataset 58\n(function type 4)"),
	PO_FLAG_OPT(0, "uff-binary", &frf.uff_binary, "the UFF file as binary 58b"),
	PO_INCLUDE_TABLE(model_common_opts),
	PO_END_OF_TABLE
};

static const struct po_opt peaks_opts[] = { PO_ENUM_OPT(0, "format", &peaks_format, "F",
							"text|json", "text (default) or json"),
					    PO_INCLUDE_TABLE(model_common_opts), PO_END_OF_TABLE };

static const struct cmd_sub model_subs[] = {
	{ "modes IMU",
	  "natural frequencies, mode shapes, kinetic-energy\n"
	  "distribution, elastic centre, Eqs. 24/25 residuals",
	  modes_opts },
	{ "frf IMU",
	  "FRFs of every dither excitation: Table 2 responses\n"
	  "(m or rad per N m) and accelerometer points\n"
	  "(m/s^2 per N m), dB and phase",
	  frf_opts },
	{ "peaks IMU [IMU2 ...]",
	  "Table 4: coupled peaks in dB re 1 rad/(N m) (the\n"
	  "block's rotation about gyro j's axis per N m of\n"
	  "gyro i's dither torque) at the in-system dither\n"
	  "resonances, and the change from the first",
	  peaks_opts },
	{ "optimize IMU -o IMU-OPT",
	  "minimise Eq. 28 over isolator coordinates; or,\n"
	  "with trim masses (m), isolator stiffness (k) or\n"
	  "--torques, the predicted coupled components, and\n"
	  "say what to change",
	  model_optimize_opts },
	{ "simulate IMU --channels TABLE -o RUN.h5",
	  "a synthetic run of the predicted accelerations", model_simulate_opts },
	{ "torque IMU RUN.h5|ODS.h5",
	  "each gyro's dither torque identified from the measured\n"
	  "operating shape (weighted least squares on the model's\n"
	  "FRFs), and the per-channel residual",
	  model_torque_opts },
	{ "fit IMU RUN.h5 [RUN2.h5 ...] --free LIST -o FITTED.imu",
	  "model updating: fit the free parameters so the model\n"
	  "reproduces the measured shapes (torques by variable\n"
	  "projection, MINPACK Levenberg-Marquardt)",
	  model_fit_opts },
	{ NULL, NULL, NULL },
};

const struct cmd_help cmd_model_help = {
	"usage: ditherlab model <sub> IMU [options]\n",
	"The multi-rigid-body model of a dithered-RLG IMU (paper Sections 3-4).\n"
	"IMU is an IMU description file (formats/imu-file.md).\n",
	model_common_opts,
	"examples:\n"
	"    ditherlab model modes testdata/paper-imu-before.imu\n"
	"    ditherlab model frf testdata/paper-imu-before.imu --format json -o frf.json\n"
	"    ditherlab model peaks testdata/paper-imu-before.imu testdata/paper-imu-after.imu\n"
	"    ditherlab model optimize testdata/paper-imu-before.imu --seed 7 --max-global 600 \\\n"
	"        --max-local 300 -o opt.imu\n"
	"    ditherlab model optimize testdata/paper-imu-before.imu --free m,k1-8 \\\n"
	"        --max-global 600 --max-local 300 -o trim.imu\n"
	"    ditherlab model simulate testdata/paper-imu-after.imu \\\n"
	"        --channels testdata/paper-imu.channels --dither-amplitude g2:50 -o after.h5\n"
	"    ditherlab model torque testdata/paper-imu-before.imu before.h5 --format json\n"
	"    ditherlab model fit testdata/paper-imu-before.imu before.h5 --free products,com \\\n"
	"        -o fitted.imu\n",
	model_subs,
};

static int sub_modes(struct model_args *a, int argc, char **argv)
{
	struct imu_desc d;
	struct imodel *m;
	struct imodel_modes md;
	struct imodel_decoupling dc;
	struct dl_err err = DL_ERR_INIT;
	struct outfile of;
	FILE *f;
	int n = model_parse(modes_opts, argc, argv);
	static const int as_restab[] = { -1, RESTAB_CSV, RESTAB_JSON, RESTAB_MD };
	int format = as_restab[modes_format]; /* -1: the text report */

	if (n != 1)
		usage_error(SUB, "modes needs one IMU file");
	model_claim(a, n, argv, OF_STREAM);
	model_load(&d, argv[0]);
	m = model_build(&d, a);
	if (imodel_modes(m, &md, &err))
		die("%s: %s", d.path, err.msg);
	imodel_decoupling(m, &dc);
	f = model_open_out(&of, a);
	if (format >= 0 ? modeltab_modes_tables(f, format, &d, m, &md, &dc, cli_command_line())
			: modeltab_modes_text(f, &d, m, &md, &dc))
		die("writing the tables failed");
	model_close_out(f, &of, a);
	imodel_destroy(m);
	imu_release(&d);
	return EXIT_OK;
}

/* ---- frf ---- */

static void sweep_progress(void *user, int done)
{
	progline_update(user, (uint64_t)done);
}

/* Runs the sweep: out[line][excitation][response] complex. */
static double complex *run_sweep(const struct imu_desc *d, const struct imodel *m,
				 const struct modeltab_grid *s, bool quiet)
{
	struct dl_err err = DL_ERR_INIT;
	struct progline p;
	double complex *H;

	progline_begin(&p, "frf", (uint64_t)s->n, quiet);
	H = imr_sweep(m, d, s->fmin, s->step, s->n, sweep_progress, &p, &err);
	progline_end(&p);
	if (!H)
		die("%s: %s", d->path, err.msg);
	return H;
}

static int sub_frf(struct model_args *a, int argc, char **argv)
{
	int n = model_parse(frf_opts, argc, argv);
	const char *uff = frf.uff;
	bool uff_binary = frf.uff_binary, json = frf_format == 1;
	double fmin = frf.fmin, fmax = frf.fmax, step = frf.step;
	struct modeltab_grid s;
	struct imu_desc d;
	struct imodel *m;
	struct outfile of;
	double complex *H;
	FILE *f;
	int nr;

	if (n != 1)
		usage_error(SUB, "frf needs one IMU file");
	if (uff_binary && !uff)
		usage_error(SUB, "--uff-binary needs --uff FILE");
	if (!(fmin >= 0 && fmax >= fmin && step > 0))
		usage_error(SUB, "need 0 <= --fmin <= --fmax and --step > 0");
	model_claim(a, n, argv, OF_STREAM);
	cli_output(uff, a->force, OF_STREAM);
	modeltab_grid_init(&s, fmin, fmax, step);
	if (s.n > 1000000)
		usage_error(SUB, "more than 10^6 frequency lines; use a larger --step");
	model_load(&d, argv[0]);
	m = model_build(&d, a);
	nr = IMR_TABLE2 + imr_n_accel(&d);
	if ((double)s.n * d.n_gyros * nr > 2e7)
		usage_error(SUB,
			    "%d lines x %d excitations x %d responses is more than 2e7 values; "
			    "use a larger --step or a narrower band",
			    s.n, d.n_gyros, nr);
	H = run_sweep(&d, m, &s, a->quiet);
	if (uff) {
		struct dl_err err = DL_ERR_INIT;
		if (imr_write_uff(uff, m, &d, s.fmin, s.step, s.n, H, uff_binary, a->force,
				  cli_command_line(), &err))
			die_err(&err);
	}
	f = model_open_out(&of, a);
	/* a write error is close_out's to report */
	(json ? modeltab_frf_json : modeltab_frf_csv)(f, &d, m, &s, H, cli_command_line());
	model_close_out(f, &of, a);
	free(H);
	imodel_destroy(m);
	imu_release(&d);
	return EXIT_OK;
}

/* ---- peaks (Table 4) ---- */

static double objective_of(const struct imodel *m, const char *path)
{
	struct dcp_weights w = { 1, 1 };
	struct dl_err err = DL_ERR_INIT;
	double F;

	if (dcp_objective(m, &w, &F, NULL, &err))
		die("%s: %s", path, err.msg);
	return F;
}

static int sub_peaks(struct model_args *a, int argc, char **argv)
{
	double first[IMU_MAX_GYROS][IMU_MAX_GYROS], pk[IMU_MAX_GYROS][IMU_MAX_GYROS];
	double fr[IMU_MAX_GYROS];
	struct outfile of;
	int n = model_parse(peaks_opts, argc, argv), ng0 = -1;
	bool json = peaks_format == 1;
	FILE *f;

	if (n < 1)
		usage_error(SUB, "peaks needs at least one IMU file");
	model_claim(a, n, argv, OF_STREAM);
	f = model_open_out(&of, a);
	for (int k = 0; k < n; k++) {
		struct imu_desc d;
		struct imodel *m;
		model_load(&d, argv[k]);
		m = model_build(&d, a);
		if (ng0 >= 0 && imodel_ngyros(m) != ng0)
			die("%s: has %d gyros, %s has %d: not comparable", argv[k],
			    imodel_ngyros(m), argv[0], ng0);
		model_peaks_of(m, pk, fr, argv[k]);
		if (k == 0) {
			ng0 = imodel_ngyros(m);
			if (json) {
				struct provenance prov = { .command_line = cli_command_line(),
							   .source_kind = "model" };
				struct dl_err err = DL_ERR_INIT;
				for (int i = 0; i < n; i++)
					if (prov_add_hashed(&prov, argv[i], 0, &err))
						die_err(&err);
				modeltab_peaks_json_begin(f, m, &prov);
			} else {
				fprintf(f, "damping %s\n", modeltab_damping_text(m));
				modeltab_table4_header(f, m);
			}
			memcpy(first, pk, sizeof(pk));
		}
		if (json) {
			modeltab_peaks_json_file(f, &d, m, pk, fr, objective_of(m, d.path),
						 k == n - 1);
		} else {
			modeltab_table4_row(f, m, argv[k], pk);
			if (k > 0)
				modeltab_table4_change(f, m, first, pk);
			modeltab_resonances(f, m, fr);
			fprintf(f, "  objective Eq. 28 (beta1 = beta2 = 1): F = %.12g\n",
				objective_of(m, argv[k]));
		}
		imodel_destroy(m);
		imu_release(&d);
	}
	if (json)
		modeltab_peaks_json_end(f);
	model_close_out(f, &of, a);
	return EXIT_OK;
}

/* ---- dispatch ---- */

static const struct {
	const char *name;
	int (*fn)(struct model_args *, int, char **);
} subs[] = {
	{ "modes", sub_modes },
	{ "frf", sub_frf },
	{ "peaks", sub_peaks },
	{ "optimize", model_sub_optimize },
	{ "simulate", model_sub_simulate },
	{ "torque", model_sub_torque },
	{ "fit", model_sub_fit },
};

int cmd_model(int argc, char **argv)
{
	const char *names[sizeof(subs) / sizeof(subs[0])], *near;

	if (argc < 2)
		usage_error(SUB,
			    "which one: modes, frf, peaks, optimize, simulate, torque or fit?");
	for (size_t i = 0; i < sizeof(subs) / sizeof(subs[0]); i++) {
		names[i] = subs[i].name;
		if (!strcmp(argv[1], subs[i].name)) {
			model_args.sub = subs[i].name;
			return subs[i].fn(&model_args, argc - 1, argv + 1);
		}
	}
	near = po_closest(argv[1], names, (int)(sizeof(subs) / sizeof(subs[0])));
	usage_error(SUB,
		    "'%s' is not a model sub-command (modes, frf, peaks, optimize, simulate, "
		    "torque, fit)%s%s%s",
		    argv[1], near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "");
}

/*
 * cmd-model.c - `ditherlab model SUB IMU ...`: the IMU dynamic model from
 * the command line.  One command with sub-subcommands dispatched from the
 * table below (modes, frf, peaks here; optimize and simulate in
 * cmd-model-optimize.c and cmd-model-simulate.c); each parses its
 * options, calls model/ for the numbers and report/modeltab for the
 * tables and files.
 */
#include "modelcli.h"
#include "commands.h"
#include "../model/imuresp.h"
#include "../model/decouple.h"
#include "../common/progress.h"
#include "../report/modeltab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char cmd_model_usage[] =
	"usage: ditherlab model <sub> IMU [options]\n"
	"\n"
	"The multi-rigid-body model of a dithered-RLG IMU (paper Sections 3-4).\n"
	"IMU is an IMU description file (formats/imu-file.md).\n"
	"\n"
	"  modes IMU               natural frequencies, mode shapes, kinetic-energy\n"
	"                          distribution, elastic centre, Eqs. 24/25 residuals\n"
	"      --format text|json|csv  -o FILE   (default text on stdout: 3 decimals;\n"
	"                          json and csv carry every number at full precision)\n"
	"  frf IMU                 FRFs of every dither excitation: Table 2 responses\n"
	"                          (m or rad per N m) and accelerometer points\n"
	"                          (m/s^2 per N m), dB and phase\n"
	"      --fmin F --fmax F --step F   sweep in Hz (default 0:800:0.5, 1601 lines);\n"
	"                          f_Hz is printed with the digits the grid needs\n"
	"      --format csv|json  -o FILE   (default csv on stdout)\n"
	"      --uff FILE [--uff-binary]    also every FRF (complex) as UFF dataset 58\n"
	"                          (function type 4), ASCII or binary 58b\n"
	"  peaks IMU [IMU2 ...]    Table 4: coupled peaks in dB re 1 rad/(N m) (the\n"
	"                          block's rotation about gyro j's axis per N m of\n"
	"                          gyro i's dither torque) at the in-system dither\n"
	"                          resonances, and the change from the first\n"
	"      --format text|json -o FILE   (default text on stdout)\n"
	"  optimize IMU -o IMU-OPT minimise Eq. 28 over isolator coordinates\n"
	"      --free LIST         e.g. x1-4,z1-8 (default: the paper's Section 4.2 set)\n"
	"      --bounds VARS=LO:HI mm, repeatable (default: the paper's ranges)\n"
	"      --algorithm crs2|isres|esch   global stage (then BOBYQA), default crs2\n"
	"      --max-global N --max-local N  evaluations (default 6000, 1500)\n"
	"      --beta1 B --beta2 B weights of Eq. 28 (default 1, 1)\n"
	"      --seed N            NLopt seed (default 1); same seed, same layout\n"
	"                          (warns naming every variable that ends on a bound)\n"
	"  simulate IMU --channels TABLE -o RUN.h5\n"
	"                          a synthetic run of the predicted accelerations\n"
	"      --channels FILE     channel table: where the accelerometers are (required)\n"
	"      --dither-amplitude [G:]ARCSEC  peak dither amplitude of gyro G, or of\n"
	"                          every gyro (repeatable; default 60 arcsec each)\n"
	"      --dither-torque [G:]NM  peak drive torque instead (N m); 0 switches\n"
	"                          a gyro's dither off (so does an amplitude of 0)\n"
	"      --scenario-out FILE also (or instead of -o) write the tones as a synth\n"
	"                          scenario: `ditherlab synth --channels TABLE\n"
	"                          --scenario FILE` gives the same data\n"
	"      --duration S --seed N --noise RMS   as for ditherlab synth\n"
	"      --label, --imu-serial, ... run metadata as for ditherlab synth\n"
	"\n"
	"common options:\n"
	"  --paper-damping         one loss factor on the whole stiffness (Eq. 15)\n"
	"                          instead of per element (isolators 0.2, dither 1/Q)\n"
	"  --force                 overwrite an existing output\n"
	"  -q, --quiet             no progress line\n"
	"\n"
	"examples:\n"
	"    ditherlab model modes testdata/paper-imu-before.imu\n"
	"    ditherlab model frf testdata/paper-imu-before.imu --format json -o frf.json\n"
	"    ditherlab model peaks testdata/paper-imu-before.imu testdata/paper-imu-after.imu\n"
	"    ditherlab model optimize testdata/paper-imu-before.imu --seed 7 -o opt.imu\n"
	"    ditherlab model simulate testdata/paper-imu-after.imu \\\n"
	"        --channels testdata/paper-imu.channels -o after.h5\n";

static int sub_modes(struct model_args *a, int argc, char **argv)
{
	static const struct option own[] = {
		{ "format", required_argument, NULL, O_FORMAT },
	};
	struct option opts[8];
	struct imu_desc d;
	struct imodel *m;
	struct imodel_modes md;
	struct imodel_decoupling dc;
	struct dl_err err = DL_ERR_INIT;
	struct outfile of;
	FILE *f;
	int c, format = -1;   /* -1: the text report */

	model_make_opts(opts, own, 1);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (model_common_opt(a, c))
			continue;
		if (c != O_FORMAT)
			usage_error(SUB, "modes: unknown option");
		format = strcmp(optarg, "text") ? restab_format_parse(optarg) : -1;
		if (format < 0 && strcmp(optarg, "text"))
			usage_error(SUB, "modes: --format must be text, csv, json or md");
	}
	if (optind != argc - 1)
		usage_error(SUB, "modes needs one IMU file");
	model_claim(a, argc, argv, OF_STREAM);
	model_load(&d, argv[optind]);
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
	progress_update(user, (uint64_t)done);
}

/* Runs the sweep: out[line][excitation][response] complex. */
static double complex *run_sweep(const struct imu_desc *d, const struct imodel *m,
				 const struct modeltab_grid *s, bool quiet)
{
	struct dl_err err = DL_ERR_INIT;
	struct progress p;
	double complex *H;

	progress_start(&p, "frf", (uint64_t)s->n, quiet);
	H = imr_sweep(m, d, s->fmin, s->step, s->n, sweep_progress, &p, &err);
	progress_finish(&p);
	if (!H)
		die("%s: %s", d->path, err.msg);
	return H;
}

static int sub_frf(struct model_args *a, int argc, char **argv)
{
	static const struct option own[] = {
		{ "fmin", required_argument, NULL, O_FMIN },
		{ "fmax", required_argument, NULL, O_FMAX },
		{ "step", required_argument, NULL, O_STEP },
		{ "format", required_argument, NULL, O_FORMAT },
		{ "uff", required_argument, NULL, O_UFF },
		{ "uff-binary", no_argument, NULL, O_UFFB },
	};
	struct option opts[12];
	const char *uff = NULL;
	bool uff_binary = false;
	double fmin = 0, fmax = 800, step = 0.5;
	bool json = false;
	struct modeltab_grid s;
	struct imu_desc d;
	struct imodel *m;
	struct outfile of;
	double complex *H;
	FILE *f;
	int c, nr;

	model_make_opts(opts, own, 6);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (model_common_opt(a, c))
			continue;
		switch (c) {
		case O_UFF: uff = optarg; break;
		case O_UFFB: uff_binary = true; break;
		case O_FMIN: fmin = cli_double(SUB, "--fmin", optarg); break;
		case O_FMAX: fmax = cli_double(SUB, "--fmax", optarg); break;
		case O_STEP: step = cli_double(SUB, "--step", optarg); break;
		case O_FORMAT:
			if (!strcmp(optarg, "json"))
				json = true;
			else if (strcmp(optarg, "csv"))
				usage_error(SUB, "--format must be csv or json");
			break;
		default: usage_error(SUB, "frf: unknown option");
		}
	}
	if (optind != argc - 1)
		usage_error(SUB, "frf needs one IMU file");
	if (uff_binary && !uff)
		usage_error(SUB, "--uff-binary needs --uff FILE");
	if (!(fmin >= 0 && fmax >= fmin && step > 0))
		usage_error(SUB, "need 0 <= --fmin <= --fmax and --step > 0");
	model_claim(a, argc, argv, OF_STREAM);
	cli_output(uff, a->force, OF_STREAM);
	modeltab_grid_init(&s, fmin, fmax, step);
	if (s.n > 1000000)
		usage_error(SUB, "more than 10^6 frequency lines; use a larger --step");
	model_load(&d, argv[optind]);
	m = model_build(&d, a);
	nr = IMR_TABLE2 + imr_n_accel(&d);
	if ((double)s.n * d.n_gyros * nr > 2e7)
		usage_error(SUB, "%d lines x %d excitations x %d responses is more than 2e7 values; "
			    "use a larger --step or a narrower band", s.n, d.n_gyros, nr);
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
	static const struct option own[] = {
		{ "format", required_argument, NULL, O_FORMAT },
	};
	struct option opts[8];
	double first[IMU_MAX_GYROS][IMU_MAX_GYROS], pk[IMU_MAX_GYROS][IMU_MAX_GYROS];
	double fr[IMU_MAX_GYROS];
	struct outfile of;
	bool json = false;
	int c, ng0 = -1;
	FILE *f;

	model_make_opts(opts, own, 1);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (model_common_opt(a, c))
			continue;
		if (c == O_FORMAT && (!strcmp(optarg, "json") || !strcmp(optarg, "text")))
			json = !strcmp(optarg, "json");
		else
			usage_error(SUB, "peaks: unknown option (--format text|json, -o FILE)");
	}
	if (optind >= argc)
		usage_error(SUB, "peaks needs at least one IMU file");
	model_claim(a, argc, argv, OF_STREAM);
	f = model_open_out(&of, a);
	for (int k = optind; k < argc; k++) {
		struct imu_desc d;
		struct imodel *m;
		model_load(&d, argv[k]);
		m = model_build(&d, a);
		if (ng0 >= 0 && imodel_ngyros(m) != ng0)
			die("%s: has %d gyros, %s has %d: not comparable", argv[k],
			    imodel_ngyros(m), argv[optind], ng0);
		model_peaks_of(m, pk, fr, argv[k]);
		if (k == optind) {
			ng0 = imodel_ngyros(m);
			if (json) {
				modeltab_peaks_json_begin(f, m, cli_command_line());
			} else {
				fprintf(f, "damping %s\n", modeltab_damping_text(m));
				modeltab_table4_header(f, m);
			}
			memcpy(first, pk, sizeof(pk));
		}
		if (json) {
			modeltab_peaks_json_file(f, &d, m, pk, fr, objective_of(m, d.path),
						 k == argc - 1);
		} else {
			modeltab_table4_row(f, m, argv[k], pk);
			if (k > optind)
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
};

int cmd_model(int argc, char **argv)
{
	struct model_args a = { 0 };

	if (argc < 2)
		usage_error(SUB, "which one: modes, frf, peaks, optimize or simulate?");
	for (size_t i = 0; i < sizeof(subs) / sizeof(subs[0]); i++)
		if (!strcmp(argv[1], subs[i].name)) {
			a.sub = subs[i].name;
			optind = 1;
			return subs[i].fn(&a, argc - 1, argv + 1);
		}
	usage_error(SUB, "'%s' is not a model sub-command (modes, frf, peaks, optimize, simulate)",
		    argv[1]);
}

/*
 * cmd-model.c - `ditherlab model SUB IMU ...`: the IMU dynamic model from
 * the command line.  One command with sub-subcommands dispatched from the
 * table below (modes, frf, peaks, optimize, simulate); each parses its
 * options, calls model/ and prints.  All numbers come from model/imumodel,
 * model/imuresp and model/decouple.
 */
#include "cli.h"
#include "commands.h"
#include "../formats/imu.h"
#include "../model/imumodel.h"
#include "../model/imuresp.h"
#include "../model/decouple.h"
#include "../common/outfile.h"
#include "../common/progress.h"
#include "../sim/imusim.h"
#include "../report/modeltab.h"
#include "runinfo.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

/* Options every sub-subcommand shares. */
struct model_args {
	const char *sub;
	bool paper_damping, force, quiet;
	const char *out;
};

#define SUB "model"

enum {
	O_PAPER = 1000, O_FORCE, O_FMIN, O_FMAX, O_STEP, O_FORMAT,
	O_FREE, O_BOUNDS, O_ALG, O_MAXG, O_MAXL, O_B1, O_B2, O_SEED,
	O_CHANNELS, O_AMP, O_TORQUE, O_DURATION, O_NOISE, O_SCEN, O_UFF, O_UFFB,
};

static const struct option common_opts[] = {
	{ "paper-damping", no_argument, NULL, O_PAPER },
	{ "force", no_argument, NULL, O_FORCE },
	{ "quiet", no_argument, NULL, 'q' },
	{ "output", required_argument, NULL, 'o' },
};

/* Builds the getopt table: common options + the sub's own. */
static void make_opts(struct option *all, const struct option *own, int n_own)
{
	int k = 0;

	for (size_t i = 0; i < sizeof(common_opts) / sizeof(common_opts[0]); i++)
		all[k++] = common_opts[i];
	for (int i = 0; i < n_own; i++)
		all[k++] = own[i];
	memset(&all[k], 0, sizeof(all[k]));
}

/* Handles a common option; false if c is not one. */
static bool common_opt(struct model_args *a, int c)
{
	switch (c) {
	case O_PAPER: a->paper_damping = true; return true;
	case O_FORCE: a->force = true; return true;
	case 'q': a->quiet = true; return true;
	case 'o': a->out = optarg; return true;
	default: return false;
	}
}

/* Before any work: the files argv[optind..] are inputs, -o an output. */
static void claim(const struct model_args *a, int argc, char **argv, unsigned how)
{
	for (int k = optind; k < argc; k++)
		cli_input(argv[k]);
	cli_output(a->out, a->force, how);
}

static void load(struct imu_desc *d, const char *path)
{
	struct dl_err err = DL_ERR_INIT;

	if (imu_load(d, path, &err))
		die_err(&err);
}

static struct imodel *build(const struct imu_desc *d, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;

	/* checked before the model exists: dying with it held only here
	 * left LeakSanitizer a lost block to report */
	if (strcmp(a->sub, "modes") && d->n_gyros == 0)
		die("%s: no [gyro N] sections: there is no dither excitation to %s",
		    d->path, !strcmp(a->sub, "frf") ? "respond to" : "decouple");
	if (!(m = imodel_create(d, a->paper_damping ? IMODEL_PAPER_DAMPING : 0, &err)))
		die_err(&err);
	return m;
}

/* Opens the output (temporary name) or stdout. */
static FILE *open_out(struct outfile *of, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;
	FILE *f;

	if (!a->out)
		return stdout;
	if (outfile_begin_stream(of, a->out, a->force, &err))
		die_err(&err);
	f = outfile_fopen(of);
	if (!f) {
		outfile_abort(of);
		die("%s: cannot create: %s", a->out, strerror(errno));
	}
	return f;
}

static void close_out(FILE *f, struct outfile *of, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;

	if (f == stdout) {
		if (fflush(f))
			die("stdout: write error");
		return;
	}
	if (fflush(f) || ferror(f)) {
		fclose(f);
		outfile_abort(of);
		die("%s: write error", a->out);
	}
	fclose(f);
	if (outfile_commit(of, &err))
		die_err(&err);
}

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

	make_opts(opts, own, 1);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (common_opt(a, c))
			continue;
		if (c != O_FORMAT)
			usage_error(SUB, "modes: unknown option");
		format = strcmp(optarg, "text") ? restab_format_parse(optarg) : -1;
		if (format < 0 && strcmp(optarg, "text"))
			usage_error(SUB, "modes: --format must be text, csv, json or md");
	}
	if (optind != argc - 1)
		usage_error(SUB, "modes needs one IMU file");
	claim(a, argc, argv, OF_STREAM);
	load(&d, argv[optind]);
	m = build(&d, a);
	if (imodel_modes(m, &md, &err))
		die("%s: %s", d.path, err.msg);
	imodel_decoupling(m, &dc);
	f = open_out(&of, a);
	if (format >= 0 ? modeltab_modes_tables(f, format, &d, m, &md, &dc, cli_command_line())
			: modeltab_modes_text(f, &d, m, &md, &dc))
		die("writing the tables failed");
	close_out(f, &of, a);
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

	make_opts(opts, own, 6);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (common_opt(a, c))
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
	claim(a, argc, argv, OF_STREAM);
	cli_output(uff, a->force, OF_STREAM);
	modeltab_grid_init(&s, fmin, fmax, step);
	if (s.n > 1000000)
		usage_error(SUB, "more than 10^6 frequency lines; use a larger --step");
	load(&d, argv[optind]);
	m = build(&d, a);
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
	f = open_out(&of, a);
	/* a write error is close_out's to report */
	(json ? modeltab_frf_json : modeltab_frf_csv)(f, &d, m, &s, H, cli_command_line());
	close_out(f, &of, a);
	free(H);
	imodel_destroy(m);
	imu_release(&d);
	return EXIT_OK;
}

/* ---- peaks (Table 4) ---- */

static void peaks_of(const struct imodel *m, double pk[IMU_MAX_GYROS][IMU_MAX_GYROS],
		     double *f, const char *path)
{
	struct dl_err err = DL_ERR_INIT;

	if (dcp_peaks(m, pk, f, &err))
		die("%s: %s", path, err.msg);
}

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

	make_opts(opts, own, 1);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (common_opt(a, c))
			continue;
		if (c == O_FORMAT && (!strcmp(optarg, "json") || !strcmp(optarg, "text")))
			json = !strcmp(optarg, "json");
		else
			usage_error(SUB, "peaks: unknown option (--format text|json, -o FILE)");
	}
	if (optind >= argc)
		usage_error(SUB, "peaks needs at least one IMU file");
	claim(a, argc, argv, OF_STREAM);
	f = open_out(&of, a);
	for (int k = optind; k < argc; k++) {
		struct imu_desc d;
		struct imodel *m;
		load(&d, argv[k]);
		m = build(&d, a);
		if (ng0 >= 0 && imodel_ngyros(m) != ng0)
			die("%s: has %d gyros, %s has %d: not comparable", argv[k],
			    imodel_ngyros(m), argv[optind], ng0);
		peaks_of(m, pk, fr, argv[k]);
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
	close_out(f, &of, a);
	return EXIT_OK;
}

/* ---- optimize ---- */

static void opt_progress(void *user, int evals, double best)
{
	struct progress *p = user;

	(void)best;
	progress_update(p, (uint64_t)evals);
}

struct opt_args {
	struct dcp_options o;
	const char *free_spec;
	const char *bounds[DCP_MAX_VARS];
	int n_bounds;
};

static void parse_opt_args(struct model_args *a, struct opt_args *oa, int argc, char **argv)
{
	static const struct option own[] = {
		{ "free", required_argument, NULL, O_FREE },
		{ "bounds", required_argument, NULL, O_BOUNDS },
		{ "algorithm", required_argument, NULL, O_ALG },
		{ "max-global", required_argument, NULL, O_MAXG },
		{ "max-local", required_argument, NULL, O_MAXL },
		{ "beta1", required_argument, NULL, O_B1 },
		{ "beta2", required_argument, NULL, O_B2 },
		{ "seed", required_argument, NULL, O_SEED },
	};
	struct option opts[16];
	int c;

	make_opts(opts, own, 8);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (common_opt(a, c))
			continue;
		switch (c) {
		case O_FREE: oa->free_spec = optarg; break;
		case O_BOUNDS:
			if (oa->n_bounds >= DCP_MAX_VARS)
				usage_error(SUB, "too many --bounds");
			oa->bounds[oa->n_bounds++] = optarg;
			break;
		case O_ALG:
			if (!strcmp(optarg, "crs2"))
				oa->o.global = DCP_CRS2;
			else if (!strcmp(optarg, "isres"))
				oa->o.global = DCP_ISRES;
			else if (!strcmp(optarg, "esch"))
				oa->o.global = DCP_ESCH;
			else
				usage_error(SUB, "--algorithm must be crs2, isres or esch");
			break;
		case O_MAXG: oa->o.max_global = (int)cli_int(SUB, "--max-global", optarg); break;
		case O_MAXL: oa->o.max_local = (int)cli_int(SUB, "--max-local", optarg); break;
		case O_B1: oa->o.w.beta1 = cli_double(SUB, "--beta1", optarg); break;
		case O_B2: oa->o.w.beta2 = cli_double(SUB, "--beta2", optarg); break;
		case O_SEED: oa->o.seed = (uint64_t)cli_int(SUB, "--seed", optarg); break;
		default: usage_error(SUB, "optimize: unknown option");
		}
	}
	if (optind != argc - 1)
		usage_error(SUB, "optimize needs one IMU file");
	if (!a->out)
		usage_error(SUB, "optimize needs -o IMU-OPT (the optimized description)");
	if (oa->o.max_global < 0 || oa->o.max_local < 0 || oa->o.max_global + oa->o.max_local < 1)
		usage_error(SUB, "--max-global and --max-local must be >= 0, not both 0");
	if (oa->o.w.beta1 < 0 || oa->o.w.beta2 < 0)
		usage_error(SUB, "--beta1 and --beta2 must be >= 0");
}

/* Names every variable the optimizer left on one of its bounds: there the
 * optimum may lie outside the bounds, which only the user can widen. */
static void warn_on_bounds(const struct imu_desc *d, const struct dcp_var *v, int nv,
			   const double *x)
{
	char list[2048];
	int on = dcp_on_bounds(d, v, nv, x, list, sizeof(list));

	if (on)
		warn("%d of %d variables ended on a bound: %s; the optimum may lie outside the "
		     "bounds (widen them with --bounds)", on, nv, list);
}

static int sub_optimize(struct model_args *a, int argc, char **argv)
{
	struct opt_args oa = { 0 };
	struct imu_desc d, od;
	struct imodel *m;
	struct dcp_var v[DCP_MAX_VARS];
	struct dcp_result res;
	struct dl_err err = DL_ERR_INIT;
	struct progress p;
	double pk0[IMU_MAX_GYROS][IMU_MAX_GYROS], pk1[IMU_MAX_GYROS][IMU_MAX_GYROS];
	double f0[IMU_MAX_GYROS], f1[IMU_MAX_GYROS];
	char header[2048];
	int nv;

	dcp_options_defaults(&oa.o);
	parse_opt_args(a, &oa, argc, argv);
	claim(a, argc, argv, OF_STREAM);
	load(&d, argv[optind]);
	nv = oa.free_spec ? dcp_parse_free(&d, oa.free_spec, v, DCP_MAX_VARS, &err)
			  : dcp_paper_vars(&d, v, &err);
	if (nv < 0)
		die("%s: --free: %s", d.path, err.msg);
	for (int i = 0; i < oa.n_bounds; i++)
		if (dcp_parse_bounds(&d, oa.bounds[i], v, nv, &err))
			die("%s: --bounds: %s", d.path, err.msg);
	m = build(&d, a);
	peaks_of(m, pk0, f0, d.path);
	progress_start(&p, "optimize: evaluations", (uint64_t)(oa.o.max_global + oa.o.max_local), a->quiet);
	oa.o.progress = opt_progress;
	oa.o.user = &p;
	if (dcp_optimize(m, &d, v, nv, &oa.o, &res, &err))
		die("%s: %s", d.path, err.msg);
	progress_finish(&p);
	peaks_of(m, pk1, f1, d.path);
	/* The optimized description: the input with the new positions. */
	od = d;
	for (int i = 0; i < nv; i++)
		od.iso[v[i].iso].pos[v[i].coord] = res.x[i];
	modeltab_optimize_header(header, sizeof(header), &d, &oa.o, &res, cli_command_line());
	if (imu_write(&od, &d, a->out, header, a->force, &err))
		die_err(&err);
	modeltab_optimize_summary(stdout, &oa.o, &res, nv);
	warn_on_bounds(&d, v, nv, res.x);
	modeltab_table3(stdout, &d, &od);
	printf("\nTable 4: ");
	modeltab_table4_header(stdout, m);
	modeltab_table4_row(stdout, m, "before optimization", pk0);
	modeltab_table4_row(stdout, m, "after optimization", pk1);
	modeltab_table4_change(stdout, m, pk0, pk1);
	modeltab_resonances(stdout, m, f1);
	printf("\nwrote %s\n", a->out);
	imodel_destroy(m);
	imu_release(&d);
	return EXIT_OK;
}

/* ---- simulate ---- */

/* "G:VALUE" or "VALUE" (every gyro) into per-gyro values. */
static void per_gyro(const struct imu_desc *d, const char *opt, const char *spec,
		     double *vals, bool *set)
{
	const char *colon = strchr(spec, ':');
	double v = cli_double(SUB, opt, colon ? colon + 1 : spec);

	if (!(v >= 0))
		usage_error(SUB, "%s: value must be >= 0 (0 switches a gyro's dither off)", opt);
	for (int g = 0; g < d->n_gyros; g++)
		if (!colon || (strlen(d->gyro[g].name) == (size_t)(colon - spec) &&
			       !strncmp(d->gyro[g].name, spec, (size_t)(colon - spec)))) {
			vals[g] = v;
			set[g] = true;
			if (colon)
				return;
		}
	if (colon)
		usage_error(SUB, "%s: the IMU file has no gyro '%.*s'", opt, (int)(colon - spec), spec);
}

/* Warns where the channel table's gyros disagree with the IMU file's. */
static void check_gyros(const struct imu_desc *d, const struct chantab *t)
{
	for (int g = 0; g < d->n_gyros; g++) {
		const double *ax = d->gyro[g].axis;
		for (int k = 0; k < 3; k++) {
			int tg;
			if (fabs(fabs(ax[k]) - 1) > 1e-9)
				continue;
			tg = cht_gyro_on_axis(t, (char)('x' + k));
			if (tg < 0)
				warn("%s: no gyro on axis %c, the IMU file's gyro %s dithers about it",
				     t->path, 'x' + k, d->gyro[g].name);
			else if (fabs(t->gyro[tg].dither_Hz - d->gyro[g].dither_Hz) > 10)
				warn("%s: gyro on axis %c dithers at %g Hz, the IMU file's at %g Hz",
				     t->path, 'x' + k, t->gyro[tg].dither_Hz, d->gyro[g].dither_Hz);
		}
	}
}

struct sim_args {
	const char *channels, *scenario_out;
	const char *amp[IMU_MAX_GYROS * 2], *torque[IMU_MAX_GYROS * 2];
	int n_amp, n_torque;
	double duration, noise;
	long long seed;
	struct rf_run_info info;
};

static void parse_sim_args(struct model_args *a, struct sim_args *sa, int argc, char **argv)
{
	static const struct option own[] = {
		{ "channels", required_argument, NULL, O_CHANNELS },
		{ "dither-amplitude", required_argument, NULL, O_AMP },
		{ "dither-torque", required_argument, NULL, O_TORQUE },
		{ "duration", required_argument, NULL, O_DURATION },
		{ "noise", required_argument, NULL, O_NOISE },
		{ "seed", required_argument, NULL, O_SEED },
		{ "scenario-out", required_argument, NULL, O_SCEN },
		CLI_RUN_INFO_OPTIONS,
	};
	struct option opts[32];
	int c;

	make_opts(opts, own, (int)(sizeof(own) / sizeof(own[0])));
	sa->duration = 60, sa->noise = -1, sa->seed = 1;
	cli_run_info_init(&sa->info);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (common_opt(a, c) || cli_run_info_option(SUB, c, optarg, &sa->info))
			continue;
		switch (c) {
		case O_CHANNELS: sa->channels = optarg; break;
		case O_AMP:
			if (sa->n_amp == IMU_MAX_GYROS * 2)
				usage_error(SUB, "too many --dither-amplitude");
			sa->amp[sa->n_amp++] = optarg;
			break;
		case O_TORQUE:
			if (sa->n_torque == IMU_MAX_GYROS * 2)
				usage_error(SUB, "too many --dither-torque");
			sa->torque[sa->n_torque++] = optarg;
			break;
		case O_DURATION: sa->duration = cli_double(SUB, "--duration", optarg); break;
		case O_NOISE: sa->noise = cli_double(SUB, "--noise", optarg); break;
		case O_SEED: sa->seed = cli_int(SUB, "--seed", optarg); break;
		case O_SCEN: sa->scenario_out = optarg; break;
		default: usage_error(SUB, "simulate: unknown option");
		}
	}
	if (optind != argc - 1)
		usage_error(SUB, "simulate needs one IMU file");
	if (!a->out && !sa->scenario_out)
		usage_error(SUB, "simulate needs -o RUN.h5 (or --scenario-out FILE)");
	if (!sa->channels)
		usage_error(SUB, "simulate needs --channels TABLE (where the accelerometers are)");
	if (!(sa->duration > 0) || sa->seed < 0)
		usage_error(SUB, "--duration must be > 0 and --seed >= 0");
}

static char *sim_config_text(const struct imu_desc *d, const struct chantab *t)
{
	size_t n = strlen(d->text) + strlen(t->text) + strlen(d->path) + strlen(t->path) + 64;
	char *out = dl_malloc(n);

	snprintf(out, n, "; IMU description %s\n%s\n; channel table %s\n%s", d->path, d->text,
		 t->path, t->text);
	return out;
}

static int sub_simulate(struct model_args *a, int argc, char **argv)
{
	struct sim_args sa = { 0 };
	struct imu_desc d;
	struct chantab *t = dl_calloc(1, sizeof(*t));
	struct synth_scenario *sc = dl_calloc(1, sizeof(*sc));
	struct imsim_drive drv;
	struct imsim_report rep;
	struct synth_write_opts wo = { 0 };
	struct rf_provenance prov = { 0 };
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;
	struct synth *s;
	bool set[IMU_MAX_GYROS] = { false };
	char *config;

	parse_sim_args(a, &sa, argc, argv);
	cli_input(sa.channels);
	claim(a, argc, argv, OF_FILE);
	cli_output(sa.scenario_out, a->force, OF_STREAM);
	load(&d, argv[optind]);
	if (cht_load(t, sa.channels, &err) < 0)
		die_err(&err);
	imsim_drive_defaults(&drv);
	for (int i = 0; i < sa.n_amp; i++)
		per_gyro(&d, "--dither-amplitude", sa.amp[i], drv.amplitude_arcsec, set);
	for (int i = 0; i < sa.n_torque; i++)
		per_gyro(&d, "--dither-torque", sa.torque[i], drv.torque_Nm, drv.torque_given);
	check_gyros(&d, t);
	m = build(&d, a);
	synth_scenario_defaults(sc);
	sc->duration_s = sa.duration;
	sc->seed = (uint64_t)sa.seed;
	if (sa.noise >= 0)
		sc->noise_rms = sa.noise;
	if (imsim_tones(m, t, &drv, sc, &rep, &err))
		die("%s: %s", d.path, err.msg);
	s = synth_create(sc, t, &err);
	if (!s)
		die_err(&err);
	if (sa.scenario_out) {
		char header[4096];
		/* short lines: libinih reads at most 200 characters a line */
		snprintf(header, sizeof(header),
			 "written by ditherlab %s model simulate\n"
			 "the accelerations that the IMU model of\n  %.150s\n"
			 "  (sha256 %s)\npredicts at the points of\n  %.150s\n"
			 "use: ditherlab synth --channels TABLE --scenario THIS [--candump LOG] [--audio WAV]",
			 DITHERLAB_VERSION, d.path, d.sha256, t->path);
		if (imsim_write_scenario(sc, t, sa.scenario_out, header, a->force, &err))
			die_err(&err);
	}
	prov.command_line = cli_command_line();
	prov.source_kind = "model";
	prov.source_file = d.path;
	prov.source_sha256 = d.sha256;
	prov.config_text = config = sim_config_text(&d, t);
	wo.rf_flags = a->force ? RF_CREATE_FORCE : 0;
	wo.quiet = a->quiet;
	if (a->out && synth_write_run(s, a->out, &sa.info, &prov, &wo, &err) < 0)
		die_err(&err);
	modeltab_simulate_summary(stdout, &d, &rep);
	if (a->out)
		printf("wrote %s: %lld rows x %d channels at %g S/s\n", a->out,
		       (long long)synth_total_rows(s), t->n_channels, synth_sample_rate(s));
	if (sa.scenario_out)
		printf("wrote %s: %d tones\n", sa.scenario_out, sc->n_tones);
	synth_destroy(s);
	free(config);
	imodel_destroy(m);
	imu_release(&d);
	cht_release(t);
	free(t);
	free(sc);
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
	{ "optimize", sub_optimize },
	{ "simulate", sub_simulate },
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

/*
 * cmd-model.c - `ditherlab model SUB IMU ...`: the IMU dynamic model from
 * the command line.  One command with sub-subcommands dispatched from the
 * table below (modes, frf, peaks, optimize, simulate); each parses its
 * options, calls model/ and prints.  All numbers come from model/imumodel,
 * model/imuresp and model/decouple.
 */
#include "cli.h"
#include "../common/json.h"
#include "commands.h"
#include "../formats/imu.h"
#include "../model/imumodel.h"
#include "../model/imuresp.h"
#include "../model/decouple.h"
#include "../common/outfile.h"
#include "../common/progress.h"
#include "../sim/imusim.h"
#include "../report/restab.h"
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

static const char *damping_text(const struct imodel *m)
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
		damping_text(m));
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
		fprintf(f, "  gyro %-4s fixed-base %8.3f Hz  in-system %8.3f Hz  (mode %d, %.2f%%)\n",
			imodel_gyro(m, g)->name, imodel_gyro(m, g)->dither_Hz, md->freq_Hz[r],
			r + 1, md->ked[r][6 + g]);
	}
}

static void print_decoupling(FILE *f, const struct imodel_decoupling *dc)
{
	const double *e = dc->elastic_centre;

	fprintf(f, "\nelastic centre of the isolators: %.3f %.3f %.3f mm from the centroid\n",
		e[0] * 1e3, e[1] * 1e3, e[2] * 1e3);
	fprintf(f, "  ||K_t,theta|| = %.4g N/rad at the centroid, %.4g N/rad at the elastic centre\n",
		dc->coupling_at_c, dc->coupling_at_ec);
	fprintf(f, "decoupling condition Eq. 24 (isolator layout about the centroid; 0 = met)\n");
	fprintf(f, "  sum x = %.3f  sum y = %.3f  sum z = %.3f mm\n", dc->eq24[0] * 1e3,
		dc->eq24[1] * 1e3, dc->eq24[2] * 1e3);
	fprintf(f, "  sum xy = %.1f  sum xz = %.1f  sum yz = %.1f mm^2\n", dc->eq24[3] * 1e6,
		dc->eq24[4] * 1e6, dc->eq24[5] * 1e6);
	fprintf(f, "decoupling condition Eq. 25 (products of inertia of the locked IMU; 0 = met)\n");
	fprintf(f, "  Pxy = %.1f  Pxz = %.1f  Pyz = %.1f kg mm^2; largest / smallest moment = 1/%.0f\n",
		dc->eq25[0] * 1e6, dc->eq25[1] * 1e6, dc->eq25[2] * 1e6,
		dc->eq25_rel > 0 ? 1 / dc->eq25_rel : INFINITY);
	fprintf(f, "  locked total: %.4g kg, inertia diag %.4g %.4g %.4g kg mm^2\n",
		dc->locked_mass, dc->locked_inertia[0][0] * 1e6, dc->locked_inertia[1][1] * 1e6,
		dc->locked_inertia[2][2] * 1e6);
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
	t = restab_new(shapes ? "mode shapes" : "modes", nc, cols);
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
	struct restab *t = restab_new("dither modes", 5, cols);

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
	static const char *eq24[] = { "eq24_sum_x", "eq24_sum_y", "eq24_sum_z",
				      "eq24_sum_xy", "eq24_sum_xz", "eq24_sum_yz" };
	static const char *eq25[] = { "eq25_Pxy", "eq25_Pxz", "eq25_Pyz" };
	struct restab *t = restab_new("decoupling", 3, cols);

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

static void print_modes_tables(FILE *f, int format, const struct imu_desc *d,
			       const struct imodel *m, const struct imodel_modes *md,
			       const struct imodel_decoupling *dc)
{
	struct restab *t[4] = { modes_table(m, md, false), modes_table(m, md, true),
				dither_table(m, md), decoupling_table(dc) };

	restab_note(t[0], "imu %s sha256 %s; %d DOF; damping %s", d->path, d->sha256, md->n,
		    damping_text(m));

	if (restab_print(f, format, t, 4, cli_command_line()))
		die("writing the tables failed");
	for (int i = 0; i < 4; i++)
		restab_free(t[i]);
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
	if (format >= 0) {
		print_modes_tables(f, format, &d, m, &md, &dc);
	} else {
		print_modes(f, &d, m, &md);
		print_decoupling(f, &dc);
	}
	close_out(f, &of, a);
	imodel_destroy(m);
	imu_release(&d);
	return EXIT_OK;
}

/* ---- frf ---- */

struct sweep {
	double fmin, fmax, step;
	int n;
	bool json;
	int decimals;    /* of the f_Hz column: what fmin and step need */
};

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

/* Line l's frequency with the grid's decimals, trailing zeros dropped. */
static const char *line_freq(const struct sweep *s, int l, char *buf, size_t n)
{
	size_t k = (size_t)snprintf(buf, n, "%.*f", s->decimals, s->fmin + l * s->step);

	if (s->decimals > 0 && k < n) {
		while (buf[k - 1] == '0')
			buf[--k] = 0;
		if (buf[k - 1] == '.')
			buf[--k] = 0;
	}
	return buf;
}

static void sweep_progress(void *user, int done)
{
	progress_update(user, (uint64_t)done);
}

/* Runs the sweep: out[line][excitation][response] complex. */
static double complex *run_sweep(const struct imu_desc *d, const struct imodel *m,
				 const struct sweep *s, bool quiet)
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

static void write_csv(FILE *f, const struct imu_desc *d, const struct imodel *m,
		      const struct sweep *s, const double complex *H, int nr)
{
	int ng = imodel_ngyros(m);
	char name[64], fb[64];

	fprintf(f, "# ditherlab %s model frf; command: %s\n", DITHERLAB_VERSION, cli_command_line());
	fprintf(f, "# imu: %s sha256 %s; damping %s\n", d->path, d->sha256, damping_text(m));
	fprintf(f, "# excitation gN: unit dither torque (N m) of gyro N; tx..tz: m, rx..rz: rad,"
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
		fputs(line_freq(s, l, fb, sizeof(fb)), f);
		for (int g = 0; g < ng; g++)
			for (int r = 0; r < nr; r++) {
				double complex h = H[((size_t)l * ng + g) * nr + r];
				fprintf(f, ",%.6f,%.4f", imr_db(h), carg(h) * 180 / M_PI);
			}
		fputc('\n', f);
	}
}

static void write_json(FILE *f, const struct imu_desc *d, const struct imodel *m,
		       const struct sweep *s, const double complex *H, int nr)
{
	int ng = imodel_ngyros(m);
	char name[64], fb[64];

	fprintf(f, "{\n  \"provenance\": {\"ditherlab\": \"%s\", \"command\": ", DITHERLAB_VERSION);
	dl_json_string(f, cli_command_line());
	fprintf(f, ", \"imu\": ");
	dl_json_string(f, d->path);
	fprintf(f, ", \"imu_sha256\": \"%s\", \"damping\": \"%s\"},\n", d->sha256,
		imodel_paper_damping(m) ? "paper" : "per-element");
	fprintf(f, "  \"f_Hz\": [");
	for (int l = 0; l < s->n; l++)
		fprintf(f, "%s%s", l ? ", " : "", line_freq(s, l, fb, sizeof(fb)));
	fprintf(f, "],\n  \"responses\": [\n");
	for (int g = 0; g < ng; g++)
		for (int r = 0; r < nr; r++) {
			imr_response_name(d, r, name, sizeof(name));
			fprintf(f, "    {\"excitation\": \"g%s\", \"response\": \"%s\", \"unit\": \"%s\",\n      \"dB\": [",
				imodel_gyro(m, g)->name, name,
				r < 3 ? "m/(N m)" : r < 6 ? "rad/(N m)" : "(m/s^2)/(N m)");
			for (int l = 0; l < s->n; l++)
				fprintf(f, "%s%.6f", l ? ", " : "", imr_db(H[((size_t)l * ng + g) * nr + r]));
			fprintf(f, "],\n      \"phase_deg\": [");
			for (int l = 0; l < s->n; l++)
				fprintf(f, "%s%.4f", l ? ", " : "",
					carg(H[((size_t)l * ng + g) * nr + r]) * 180 / M_PI);
			fprintf(f, "]}%s\n", (g == ng - 1 && r == nr - 1) ? "" : ",");
		}
	fprintf(f, "  ]\n}\n");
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
	struct sweep s = { 0, 800, 0.5, 0, false, 0 };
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
		case O_FMIN: s.fmin = cli_double(SUB, "--fmin", optarg); break;
		case O_FMAX: s.fmax = cli_double(SUB, "--fmax", optarg); break;
		case O_STEP: s.step = cli_double(SUB, "--step", optarg); break;
		case O_FORMAT:
			if (!strcmp(optarg, "json"))
				s.json = true;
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
	if (!(s.fmin >= 0 && s.fmax >= s.fmin && s.step > 0))
		usage_error(SUB, "need 0 <= --fmin <= --fmax and --step > 0");
	claim(a, argc, argv, OF_STREAM);
	cli_output(uff, a->force, OF_STREAM);
	s.n = (int)floor((s.fmax - s.fmin) / s.step + 1e-9) + 1;
	s.decimals = grid_decimals(s.fmin, s.step);
	if (grid_decimals(s.step, s.step) > s.decimals)
		s.decimals = grid_decimals(s.step, s.step);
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
	if (s.json)
		write_json(f, &d, m, &s, H, nr);
	else
		write_csv(f, &d, m, &s, H, nr);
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

/* Table 4's columns: every coupled pair (i, j), in the order of their
 * names (H_xry, H_xrz, H_yrx, ... as in the paper). */
static int table4_pairs(const struct imodel *m, int pairs[][2])
{
	int ng = imodel_ngyros(m), n = 0;
	char a[32], b[32];

	for (int i = 0; i < ng; i++)
		for (int j = 0; j < ng; j++)
			if (i != j) {
				int k = n++;
				pairs[k][0] = i, pairs[k][1] = j;
				/* insertion by name */
				dcp_peak_name(m, i, j, a, sizeof(a));
				while (k > 0) {
					dcp_peak_name(m, pairs[k - 1][0], pairs[k - 1][1], b, sizeof(b));
					if (strcmp(b, a) <= 0)
						break;
					int t0 = pairs[k - 1][0], t1 = pairs[k - 1][1];
					pairs[k - 1][0] = pairs[k][0], pairs[k - 1][1] = pairs[k][1];
					pairs[k][0] = t0, pairs[k][1] = t1;
					k--;
				}
			}
	return n;
}

static void print_table4_header(FILE *f, const struct imodel *m)
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], n = table4_pairs(m, pairs);
	char name[32];

	fprintf(f, "%-34s", "coupled response peaks (dB)");
	for (int k = 0; k < n; k++) {
		dcp_peak_name(m, pairs[k][0], pairs[k][1], name, sizeof(name));
		fprintf(f, " %8s", name);
	}
	fputc('\n', f);
	fprintf(f, "  dB re 1 rad/(N m): H_irj is the block's rotation about gyro j's axis per N m\n"
		   "  of gyro i's dither torque, at gyro j's in-system dither resonance\n");
}

static void print_table4_row(FILE *f, const struct imodel *m, const char *label,
			     double pk[IMU_MAX_GYROS][IMU_MAX_GYROS])
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], n = table4_pairs(m, pairs);

	fprintf(f, "%-34.34s", label);
	for (int k = 0; k < n; k++)
		fprintf(f, " %8.2f", pk[pairs[k][0]][pairs[k][1]]);
	fputc('\n', f);
}

static void print_table4_change(FILE *f, const struct imodel *m,
				double a[IMU_MAX_GYROS][IMU_MAX_GYROS],
				double b[IMU_MAX_GYROS][IMU_MAX_GYROS])
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], n = table4_pairs(m, pairs);

	fprintf(f, "%-34s", "  change (dB)");
	for (int k = 0; k < n; k++)
		fprintf(f, " %+8.2f", b[pairs[k][0]][pairs[k][1]] - a[pairs[k][0]][pairs[k][1]]);
	fputc('\n', f);
}

static void print_resonances(FILE *f, const struct imodel *m, const double *fr)
{
	fprintf(f, "  at the in-system dither resonances:");
	for (int g = 0; g < imodel_ngyros(m); g++)
		fprintf(f, " gyro %s %.3f Hz", imodel_gyro(m, g)->name, fr[g]);
	fputc('\n', f);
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

/* One file's Table 4 as a JSON object. */
static void peaks_json(FILE *f, const struct imu_desc *d, const struct imodel *m,
		       double pk[IMU_MAX_GYROS][IMU_MAX_GYROS], const double *fr, bool last)
{
	int pairs[IMU_MAX_GYROS * IMU_MAX_GYROS][2], n = table4_pairs(m, pairs);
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
	fprintf(f, "},\n     \"objective_eq28\": %.12g}%s\n", objective_of(m, d->path), last ? "" : ",");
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
				fprintf(f, "{\n  \"provenance\": {\"ditherlab\": \"%s\", \"command\": ",
					DITHERLAB_VERSION);
				dl_json_string(f, cli_command_line());
				fprintf(f, "},\n  \"damping\": \"%s\",\n  \"unit\": \"dB re 1 rad/(N m), "
					   "at the in-system dither resonances\",\n  \"files\": [\n",
					imodel_paper_damping(m) ? "paper" : "per-element");
			} else {
				fprintf(f, "damping %s\n", damping_text(m));
				print_table4_header(f, m);
			}
			memcpy(first, pk, sizeof(pk));
		}
		if (json) {
			peaks_json(f, &d, m, pk, fr, k == argc - 1);
		} else {
			print_table4_row(f, m, argv[k], pk);
			if (k > optind)
				print_table4_change(f, m, first, pk);
			print_resonances(f, m, fr);
			fprintf(f, "  objective Eq. 28 (beta1 = beta2 = 1): F = %.12g\n",
				objective_of(m, argv[k]));
		}
		imodel_destroy(m);
		imu_release(&d);
	}
	if (json)
		fprintf(f, "  ]\n}\n");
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

static void print_table3(FILE *f, const struct imu_desc *d, const struct imu_desc *o)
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

/* An NLopt result code by its name, as NLopt's documentation gives it. */
static const char *stage_result(int code, int evals)
{
	if (evals == 0)
		return "not run";
	return dcp_result_name(code);
}

/* Names every variable the optimizer left on one of its bounds: there the
 * optimum may lie outside the bounds, which only the user can widen. */
static void warn_on_bounds(const struct imu_desc *d, const struct dcp_var *v, int nv,
			   const double *x)
{
	char list[2048];
	size_t l = 0;
	int on = 0;

	list[0] = 0;
	for (int i = 0; i < nv; i++) {
		double tol = 1e-6 * (v[i].hi - v[i].lo);
		bool lo = x[i] <= v[i].lo + tol, hi = x[i] >= v[i].hi - tol;
		if (!lo && !hi)
			continue;
		on++;
		if (l < sizeof(list))
			l += (size_t)snprintf(list + l, sizeof(list) - l, "%s%c%s = %g mm (%s)",
					      on > 1 ? ", " : "", 'x' + v[i].coord, d->iso[v[i].iso].name,
					      x[i] * 1e3, lo ? "lower bound" : "upper bound");
	}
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
	snprintf(header, sizeof(header),
		 "written by ditherlab %s: %s\n"
		 "from %s (sha256 %s)\n"
		 "objective Eq. 28 (beta1 %g, beta2 %g, at the in-system dither resonances): %.6g -> %.6g\n"
		 "NLopt %s (%d evaluations) + BOBYQA (%d), seed %llu\n",
		 DITHERLAB_VERSION, cli_command_line(), d.path, d.sha256, oa.o.w.beta1,
		 oa.o.w.beta2, res.F0, res.F,
		 oa.o.global == DCP_ISRES ? "GN_ISRES" : oa.o.global == DCP_ESCH ? "GN_ESCH" : "GN_CRS2_LM",
		 res.evals_global, res.evals_local, (unsigned long long)oa.o.seed);
	if (imu_write(&od, &d, a->out, header, a->force, &err))
		die_err(&err);
	printf("objective Eq. 28 (beta1 %g, beta2 %g; evaluated at the in-system dither resonances)\n",
	       oa.o.w.beta1, oa.o.w.beta2);
	printf("  before %.6g  after %.6g  (%.2f dB)\n", res.F0, res.F, 20 * log10(res.F / res.F0));
	printf("  %d free variables; %d global + %d BOBYQA evaluations in %.2f s\n"
	       "  NLopt: global stage %s, BOBYQA %s\n", nv, res.evals_global, res.evals_local,
	       res.seconds, stage_result(res.nlopt_global, res.evals_global),
	       stage_result(res.nlopt_local, res.evals_local));
	warn_on_bounds(&d, v, nv, res.x);
	print_table3(stdout, &d, &od);
	printf("\nTable 4: ");
	print_table4_header(stdout, m);
	print_table4_row(stdout, m, "before optimization", pk0);
	print_table4_row(stdout, m, "after optimization", pk1);
	print_table4_change(stdout, m, pk0, pk1);
	print_resonances(stdout, m, f1);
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
	scenario_defaults(sc);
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
	for (int g = 0; g < d.n_gyros; g++)
		if (rep.torque_Nm[g] == 0)
			printf("gyro %s: %.3f Hz in-system, dither off\n", d.gyro[g].name, rep.f_Hz[g]);
		else
			printf("gyro %s: %.3f Hz in-system, dither %.2f arcsec peak, torque %.4g N m peak\n",
			       d.gyro[g].name, rep.f_Hz[g], rep.amplitude_arcsec[g], rep.torque_Nm[g]);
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

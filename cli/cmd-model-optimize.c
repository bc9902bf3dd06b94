/*
 * cmd-model-optimize.c - `ditherlab model optimize IMU -o IMU-OPT`: the
 * paper's decoupling optimization (Eq. 28 over isolator coordinates,
 * model/decouple.h); writes the optimized description and prints Table 3
 * and Table 4 before and after (report/modeltab.h).
 */
#include "modelcli.h"
#include "../common/progress.h"
#include "../model/decouple.h"
#include "../report/modeltab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

	model_make_opts(opts, own, 8);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (model_common_opt(a, c))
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

int model_sub_optimize(struct model_args *a, int argc, char **argv)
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
	model_claim(a, argc, argv, OF_STREAM);
	model_load(&d, argv[optind]);
	nv = oa.free_spec ? dcp_parse_free(&d, oa.free_spec, v, DCP_MAX_VARS, &err)
			  : dcp_paper_vars(&d, v, &err);
	if (nv < 0)
		die("%s: --free: %s", d.path, err.msg);
	for (int i = 0; i < oa.n_bounds; i++)
		if (dcp_parse_bounds(&d, oa.bounds[i], v, nv, &err))
			die("%s: --bounds: %s", d.path, err.msg);
	m = model_build(&d, a);
	model_peaks_of(m, pk0, f0, d.path);
	progress_start(&p, "optimize: evaluations", (uint64_t)(oa.o.max_global + oa.o.max_local), a->quiet);
	oa.o.progress = opt_progress;
	oa.o.user = &p;
	if (dcp_optimize(m, &d, v, nv, &oa.o, &res, &err))
		die("%s: %s", d.path, err.msg);
	progress_finish(&p);
	model_peaks_of(m, pk1, f1, d.path);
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


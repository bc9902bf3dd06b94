/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-model-optimize.c - `ditherlab model optimize IMU -o IMU-OPT`: the
 * paper's decoupling optimization (Eq. 28 over isolator coordinates,
 * model/decouple.h); writes the optimized description and prints Table 3
 * and Table 4 before and after (report/modeltab.h).
 */
#include "modelcli.h"
#include "progline.h"
#include "../model/decouple.h"
#include "../report/modeltab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void opt_progress(void *user, int evals, double best)
{
	struct progline *p = user;

	(void)best;
	progline_update(p, (uint64_t)evals);
}

static struct opt_args {
	struct dcp_options o;
	int algorithm; /* of "crs2|isres|esch": enum dcp_algorithm */
	int64_t seed;
	const char *free_spec;
	const char *bounds[DCP_MAX_VARS];
	int n_bounds;
} opt = { .seed = 1 };

static void add_bounds(const char *cmd, const char *opt_name, const char *arg, void *value)
{
	struct opt_args *oa = value;

	if (oa->n_bounds >= DCP_MAX_VARS)
		usage_error(cmd, "too many %s", opt_name);
	oa->bounds[oa->n_bounds++] = arg;
}

const struct po_opt model_optimize_opts[] = {
	PO_STRING_OPT(0, "free", &opt.free_spec, "LIST",
		      "e.g. x1-4,z1-8 (default: the paper's Section 4.2 set)"),
	PO_CALL_OPT(0, "bounds", &opt, "VARS=LO:HI", add_bounds,
		    "mm, repeatable (default: the paper's ranges)"),
	PO_ENUM_OPT(0, "algorithm", &opt.algorithm, "A", "crs2|isres|esch",
		    "global stage (then BOBYQA): crs2 (default), isres, esch"),
	PO_INT_OPT(0, "max-global", &opt.o.max_global, "N", 0, 1e9,
		   "evaluations of the global stage (default 6000)"),
	PO_INT_OPT(0, "max-local", &opt.o.max_local, "N", 0, 1e9,
		   "evaluations of the local stage (default 1500)"),
	PO_DOUBLE_OPT(0, "beta1", &opt.o.w.beta1, "B", 0, INFINITY, "weight of Eq. 28 (default 1)"),
	PO_DOUBLE_OPT(0, "beta2", &opt.o.w.beta2, "B", 0, INFINITY, "weight of Eq. 28 (default 1)"),
	PO_I64_OPT(0, "seed", &opt.seed, "N", 0, INFINITY,
		   "NLopt seed (default 1); same seed, same layout\n"
		   "(warns naming every variable that ends on a bound)"),
	PO_INCLUDE_TABLE(model_common_opts),
	PO_END_OF_TABLE
};

/* The IMU file is argv[0]. */
static void parse_opt_args(struct model_args *a, struct opt_args *oa, int argc, char **argv)
{
	if (model_parse(model_optimize_opts, argc, argv) != 1)
		usage_error(SUB, "optimize needs one IMU file");
	oa->o.global = (enum dcp_algorithm)oa->algorithm;
	oa->o.seed = (uint64_t)oa->seed;
	if (!a->out)
		usage_error(SUB, "optimize needs -o IMU-OPT (the optimized description)");
	if (oa->o.max_global + oa->o.max_local < 1)
		usage_error(SUB, "--max-global and --max-local must be >= 0, not both 0");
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
		     "bounds (widen them with --bounds)",
		     on, nv, list);
}

int model_sub_optimize(struct model_args *a, int argc, char **argv)
{
	struct opt_args oa;
	struct imu_desc d, od;
	struct imodel *m;
	struct dcp_var v[DCP_MAX_VARS];
	struct dcp_result res;
	struct dl_err err = DL_ERR_INIT;
	struct progline p;
	double pk0[IMU_MAX_GYROS][IMU_MAX_GYROS], pk1[IMU_MAX_GYROS][IMU_MAX_GYROS];
	double f0[IMU_MAX_GYROS], f1[IMU_MAX_GYROS];
	char header[2048];
	int nv;

	dcp_options_defaults(&opt.o);
	parse_opt_args(a, &opt, argc, argv);
	oa = opt;
	model_claim(a, 1, argv, OF_STREAM);
	model_load(&d, argv[0]);
	nv = oa.free_spec ? dcp_parse_free(&d, oa.free_spec, v, DCP_MAX_VARS, &err)
			  : dcp_paper_vars(&d, v, &err);
	if (nv < 0)
		die("%s: --free: %s", d.path, err.msg);
	for (int i = 0; i < oa.n_bounds; i++)
		if (dcp_parse_bounds(&d, oa.bounds[i], v, nv, &err))
			die("%s: --bounds: %s", d.path, err.msg);
	m = model_build(&d, a);
	model_peaks_of(m, pk0, f0, d.path);
	progline_begin(&p, "optimize: evaluations", (uint64_t)(oa.o.max_global + oa.o.max_local),
		       a->quiet);
	oa.o.progress = opt_progress;
	oa.o.user = &p;
	if (dcp_optimize(m, &d, v, nv, &oa.o, &res, &err))
		die("%s: %s", d.path, err.msg);
	progline_end(&p);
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

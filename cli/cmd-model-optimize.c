/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-model-optimize.c - `ditherlab model optimize IMU -o IMU-OPT`: the
 * paper's decoupling optimization (Eq. 28 over isolator coordinates,
 * model/decouple.h); writes the optimized description and prints Table 3
 * and Table 4 before and after (report/modeltab.h).  With the variables
 * that drive coupling at the dither frequencies (trim masses, isolator
 * stiffness) or identified torques, it minimises the predicted coupled
 * accelerations instead and says what to change, component by component
 * (model/designchange.h, report/recommend.h).
 */
#include "modelcli.h"
#include "progline.h"
#include "../formats/provenance.h"
#include "../model/decouple.h"
#include "../model/designchange.h"
#include "../report/modeltab.h"
#include "../report/recommend.h"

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
	int objective; /* of "auto|eq28|coupled|coupled-max" */
	const char *torques, *changes;
	int best;
} opt = { .seed = 1, .best = 3 };

static void add_bounds(const char *cmd, const char *opt_name, const char *arg, void *value)
{
	struct opt_args *oa = value;

	if (oa->n_bounds >= DCP_MAX_VARS)
		usage_error(cmd, "too many %s", opt_name);
	oa->bounds[oa->n_bounds++] = arg;
}

const struct po_opt model_optimize_opts[] = {
	PO_STRING_OPT(0, "free", &opt.free_spec, "LIST",
		      "e.g. x1-4,z1-8 (default: the paper's Section 4.2 set);\n"
		      "k1-8 isolator stiffness, mA a trim site's mass, m\n"
		      "every trim site's"),
	PO_CALL_OPT(0, "bounds", &opt, "VARS=LO:HI", add_bounds,
		    "mm (k: %, m: g), repeatable (default: the paper's\n"
		    "ranges, k 50:200, m the site's mass_range_g)"),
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
	PO_ENUM_OPT(0, "objective", &opt.objective, "OBJ", "auto|eq28|coupled|coupled-max",
		    "eq28; coupled: the RMS of the predicted coupled\n"
		    "components (each channel at the dither frequency\n"
		    "of the gyro along its axis); coupled-max: the\n"
		    "largest of them (auto: coupled with --torques or\n"
		    "trim or stiffness variables, else eq28)"),
	PO_STRING_OPT(0, "torques", &opt.torques, "FILE",
		      "identified torques (JSON of `model torque`) to\n"
		      "predict with (default: 60 arcsec dither assumed)"),
	PO_STRING_OPT(0, "changes", &opt.changes, "FILE",
		      "also write every component's change and the\n"
		      "recommended changes as JSON"),
	PO_INT_OPT(0, "best", &opt.best, "N", 1, 100, "changes named in words (default 3)"),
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

/* The coupled objective: asked for, or implied by identified torques or
 * by variables Eq. 28 was not made for. */
static bool coupled_objective(const struct opt_args *oa, const struct dcp_var *v, int nv)
{
	if (oa->objective)
		return oa->objective >= 2;
	if (oa->torques || oa->changes)
		return true;
	for (int i = 0; i < nv; i++)
		if (v[i].kind != DCP_POSITION)
			return true;
	return false;
}

/* Every coupled component's change, the best changes in words, and the
 * JSON of both. */
static void report_changes(const struct model_args *a, const struct opt_args *oa,
			   const struct imu_desc *d, const struct dcp_var *v, int nv,
			   const double *x, const struct rec_drive *drv)
{
	struct dch_eval *e = dl_calloc(1, sizeof(*e));
	struct dl_err err = DL_ERR_INIT;
	struct provenance prov = { 0 };
	struct outfile of;
	FILE *f;

	if (dch_evaluate(d, a->paper_damping ? IMODEL_PAPER_DAMPING : 0, v, nv, x, drv->torque, e,
			 &err))
		die("%s: %s", d->path, err.msg);
	rec_text(stdout, d, v, e, drv, oa->best);
	if (oa->changes) {
		prov.command_line = cli_command_line();
		prov.source_kind = "model optimize";
		prov_add_source(&prov, d->path, d->sha256);
		if (oa->torques)
			prov_add_source(&prov, oa->torques, NULL);
		if (!(f = outfile_open_stream(&of, oa->changes, a->force, &err)))
			die_err(&err);
		if (outfile_close_stream(&of, f, rec_json(f, d, v, e, drv, &prov), &err))
			die_err(&err);
		printf("wrote %s\n", oa->changes);
	}
	free(e);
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
	struct rec_drive drv;
	double pk0[IMU_MAX_GYROS][IMU_MAX_GYROS], pk1[IMU_MAX_GYROS][IMU_MAX_GYROS];
	double f0[IMU_MAX_GYROS], f1[IMU_MAX_GYROS];
	char header[2048], source[1200];
	bool coupled, report;
	int nv;

	dcp_options_defaults(&opt.o);
	parse_opt_args(a, &opt, argc, argv);
	oa = opt;
	model_claim(a, 1, argv, OF_STREAM);
	cli_input(oa.torques);
	cli_output(oa.changes, a->force, OF_STREAM);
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
	coupled = coupled_objective(&oa, v, nv);
	/* the components are reported for a coupled objective, and for an
	 * Eq. 28 one (unit torques) when --changes or --torques ask for them */
	report = coupled || oa.changes || oa.torques;
	if (report) {
		model_torques(&d, m, oa.torques, drv.torque, source, sizeof(source));
		drv.source = source;
		if (!oa.torques)
			warn("torques %s", source);
	}
	if (coupled) {
		oa.o.objective = oa.objective == 3 ? DCP_COUPLED_MAX : DCP_COUPLED;
		oa.o.d = &d;
		memcpy(oa.o.torque, drv.torque, sizeof(drv.torque));
	}
	progline_begin(&p, "optimize: evaluations", (uint64_t)(oa.o.max_global + oa.o.max_local),
		       a->quiet);
	oa.o.progress = opt_progress;
	oa.o.user = &p;
	if (dcp_optimize(m, &d, v, nv, &oa.o, &res, &err))
		die("%s: %s", d.path, err.msg);
	progline_end(&p);
	model_peaks_of(m, pk1, f1, d.path);
	/* The optimized description: the input with the new design. */
	od = d;
	dcp_design_desc(&od, v, nv, res.x);
	modeltab_optimize_header(header, sizeof(header), &d, &oa.o, &res, cli_command_line());
	if (coupled) /* the design holds only for the drive it was found with */
		snprintf(header + strlen(header), sizeof(header) - strlen(header),
			 "predicted with the torques of %s\n", source);
	if (imu_write(&od, &d, a->out, header, a->force, &err))
		die_err(&err);
	modeltab_optimize_summary(stdout, &oa.o, &res, nv);
	warn_on_bounds(&d, v, nv, res.x);
	modeltab_table3(stdout, &d, &od);
	modeltab_design_extra(stdout, &d, &od);
	printf("\nTable 4: ");
	modeltab_table4_header(stdout, m);
	modeltab_table4_row(stdout, m, "before optimization", pk0);
	modeltab_table4_row(stdout, m, "after optimization", pk1);
	modeltab_table4_change(stdout, m, pk0, pk1);
	modeltab_resonances(stdout, m, f1);
	if (report)
		report_changes(a, &oa, &d, v, nv, res.x, &drv);
	printf("\nwrote %s\n", a->out);
	imodel_destroy(m);
	imu_release(&d);
	return EXIT_OK;
}

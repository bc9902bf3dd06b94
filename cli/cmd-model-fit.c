/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-model-fit.c - `ditherlab model fit IMU RUN.h5 [RUN2.h5 ...] --free
 * LIST -o FITTED.imu`: model updating (model/modelfit.h).  The uncertain
 * parameters named by --free are adjusted, with every run's dither
 * torques estimated jointly, so that the model reproduces the measured
 * operating shapes; prints the estimates with standard errors and writes
 * the input IMU file with the fitted values and a provenance header.
 */
#include "modelcli.h"
#include "../model/modelfit.h"
#include "../report/torquetab.h"

#include <stdio.h>
#include <stdlib.h>

static struct fit_args {
	struct mfit_options o;
	const char *free_spec, *reference;
	const char *bounds[MFIT_MAX_PARAMS];
	int n_bounds;
	int64_t seed;
} fit = { .seed = 1 };

static void add_bounds(const char *cmd, const char *opt_name, const char *arg, void *value)
{
	struct fit_args *fa = value;

	if (fa->n_bounds >= MFIT_MAX_PARAMS)
		usage_error(cmd, "too many %s", opt_name);
	fa->bounds[fa->n_bounds++] = arg;
}

const struct po_opt model_fit_opts[] = {
	PO_STRING_OPT(0, "free", &fit.free_spec, "LIST",
		      "parameters to fit (required): groups products, com,\n"
		      "cavity, dither, isolators, or pxy pxz pyz cx cy cz\n"
		      "J1.. f1.. kiso"),
	PO_CALL_OPT(0, "bounds", &fit, "NAME=LO:HI", add_bounds,
		    "in the parameter's unit, repeatable (default: products\n"
		    "+-5% of the smallest moment, com +-10 mm, cavity\n"
		    "x0.5..2, dither +-5%, isolators x0.5..2)"),
	PO_INT_OPT(0, "starts", &fit.o.starts, "N", 1, 1000,
		   "Levenberg-Marquardt runs: the file's values, then\n"
		   "N-1 random starts in the bounds (default 1)"),
	PO_INT_OPT(0, "max-eval", &fit.o.max_eval, "N", 10, 1e7,
		   "evaluations per start (default 2000)"),
	PO_I64_OPT(0, "seed", &fit.seed, "N", 0, INFINITY,
		   "seed of the random starts (default 1); same seed, same fit"),
	PO_STRING_OPT(0, "reference", &fit.reference, "CH",
		      "for runs: the ODS phase reference channel"),
	PO_INCLUDE_TABLE(model_common_opts),
	PO_END_OF_TABLE
};

int model_sub_fit(struct model_args *a, int argc, char **argv)
{
	struct imu_desc d;
	struct dl_err err = DL_ERR_INIT;
	struct mfit_param p[MFIT_MAX_PARAMS];
	/* static: a die() on the way leaves nothing allocated behind */
	static struct mfit_result res_s;
	static struct tqid_meas meas[MFIT_MAX_RUNS];
	struct mfit_result *res = &res_s;
	char header[4096];
	int n, np;

	mfit_options_defaults(&fit.o);
	n = model_parse(model_fit_opts, argc, argv);
	if (n < 2)
		usage_error(SUB, "fit needs an IMU file and one or more run or ODS files");
	if (n - 1 > MFIT_MAX_RUNS)
		usage_error(SUB, "fit takes at most %d runs", MFIT_MAX_RUNS);
	if (!fit.free_spec)
		usage_error(SUB, "fit needs --free LIST (e.g. --free products,com)");
	if (!a->out)
		usage_error(SUB, "fit needs -o FITTED.imu (the fitted description)");
	fit.o.seed = (uint64_t)fit.seed;
	fit.o.model_flags = a->paper_damping ? IMODEL_PAPER_DAMPING : 0;
	model_claim(a, n, argv, OF_STREAM);
	model_load(&d, argv[0]);
	if ((np = mfit_parse_free(&d, fit.free_spec, p, MFIT_MAX_PARAMS, &err)) < 0)
		die("%s: --free: %s", d.path, err.msg);
	for (int i = 0; i < fit.n_bounds; i++)
		if (mfit_parse_bounds(fit.bounds[i], p, np, &err))
			die("%s: --bounds: %s", d.path, err.msg);
	imodel_destroy(model_build(&d, a)); /* a physical body with gyros, or exit */
	for (int k = 1; k < n; k++)
		model_measure(&d, argv[k], fit.reference, a->quiet, &meas[k - 1]);
	if (mfit_fit(&d, meas, n - 1, p, np, &fit.o, res, &err))
		die("%s", err.msg);
	tqtab_fit_header(header, sizeof header, &d, meas, p, &fit.o, res, cli_command_line());
	if (mfit_write(&d, p, np, res->x, a->out, header, a->force, &err))
		die_err(&err);
	if (tqtab_fit_text(stdout, p, meas, &fit.o, res))
		die("stdout: write error");
	for (int i = 0; i < np; i++)
		if (res->on_bound[i])
			warn("%s ended on a bound (%g %s): the best fit may lie outside; widen it "
			     "with --bounds",
			     p[i].name, res->x[i], p[i].unit);
	printf("\nwrote %s\n", a->out);
	imu_release(&d);
	return EXIT_OK;
}

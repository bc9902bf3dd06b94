/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * fit_bench.c - the cost of one model-fit objective evaluation as
 * mfit_fit pays it (model/modelfit.h), for scripts/bench.d/55-modelfit.sh.
 *
 *   fit_bench IMU FREE EVALS REPEATS ODS.h5 [ODS2.h5 ...]
 *
 * Times EVALS evaluations at points of a fixed pseudo-random walk within
 * +-10% of each free parameter's span around the file's values: apply the
 * parameters, re-assemble the model, one solve per gyro and measurement,
 * project out the torques.  Best of REPEATS, in-process, as
 * tests/model/refmodel.py fit-cost times numpy.  Prints
 *     seconds_per_eval cost_at_the_file's_values cost_at_X1
 *     NAME=VALUE ... (X1, the point numpy must evaluate to the same cost)
 *     NAME=VALUE ... (the file's values, the same for the first cost)
 */
#include "../../common/progress.h"
#include "../../model/modelfit.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char *msg)
{
	fprintf(stderr, "fit_bench: %s\n", msg);
	return 1;
}

int main(int argc, char **argv)
{
	struct imu_desc d;
	struct dl_err err = DL_ERR_INIT;
	struct mfit_param p[MFIT_MAX_PARAMS];
	static struct tqid_meas meas[MFIT_MAX_RUNS];
	struct mfit_eval *e;
	double x[MFIT_MAX_PARAMS], x1[MFIT_MAX_PARAMS], best = 1e99, sink = 0, c0, c1;
	unsigned long long rng = 12345;
	int np, nm = argc - 5, evals, reps;

	if (argc < 6 || nm > MFIT_MAX_RUNS)
		return fail("usage: fit_bench IMU FREE EVALS REPEATS ODS.h5 [ODS2.h5 ...]");
	evals = atoi(argv[3]);
	reps = atoi(argv[4]);
	if (imu_load(&d, argv[1], &err) ||
	    (np = mfit_parse_free(&d, argv[2], p, MFIT_MAX_PARAMS, &err)) < 0)
		return fail(err.msg);
	for (int k = 0; k < nm; k++) {
		struct ods_set s;
		memset(&s, 0, sizeof s);
		if (ods_file_read(argv[5 + k], &s, &err) ||
		    tqid_from_ods(&d, &s, argv[5 + k], &meas[k], &err))
			return fail(err.msg);
		ods_set_release(&s);
	}
	if (!(e = mfit_eval_create(&d, meas, nm, p, np, 0, &err)))
		return fail(err.msg);
	for (int i = 0; i < np; i++) {
		x[i] = p[i].x0;
		x1[i] = p[i].x0 + 0.07 * (p[i].hi - p[i].lo) * (i % 2 ? -1 : 1);
	}
	c0 = mfit_eval_cost(e, x);
	c1 = mfit_eval_cost(e, x1);
	for (int r = 0; r < reps; r++) {
		double t0 = dl_monotonic(), t;
		for (int k = 0; k < evals; k++) {
			for (int i = 0; i < np; i++) {
				rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
				x[i] = p[i].x0 +
				       0.2 * (p[i].hi - p[i].lo) *
					       ((double)(rng >> 11) / 9007199254740992.0 - 0.5);
			}
			sink += mfit_eval_cost(e, x);
		}
		t = (dl_monotonic() - t0) / evals;
		if (t < best)
			best = t;
	}
	printf("%.9f %.12g %.12g\n", best, c0 + 0 * sink, c1);
	for (int i = 0; i < np; i++)
		printf("%s%s=%.17g", i ? " " : "", p[i].name, x1[i]);
	putchar('\n');
	for (int i = 0; i < np; i++)
		printf("%s%s=%.17g", i ? " " : "", p[i].name, p[i].x0);
	putchar('\n');
	mfit_eval_destroy(e);
	imu_release(&d);
	return 0;
}

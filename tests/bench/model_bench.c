/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * model_bench.c - the cost of one Eq. 28 objective evaluation as the
 * optimizer pays it, for scripts/bench.d/50-model.sh.
 *
 *   model_bench IMU EVALS REPEATS
 *
 * Times EVALS evaluations of what dcp_optimize does per point: move every
 * isolator (a fixed pseudo-random walk of +-5 mm around the file's layout,
 * the same every run), re-assemble the stiffness, and evaluate F (the
 * in-system dither resonances, then one solve per resonance).  Best of
 * REPEATS, in-process, as tests/model/refmodel.py bench-objective times
 * numpy (which rebuilds its model and evaluates F).  Prints "seconds_per_eval
 * F_of_the_file" (F of the unmoved layout, to check against numpy's).
 */
#include "../../formats/imu.h"
#include "../../model/decouple.h"
#include "../../common/progress.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
	struct imu_desc d;
	struct imodel *m;
	struct dl_err err = DL_ERR_INIT;
	struct dcp_weights w = { 1, 1 };
	double pos[IMU_MAX_ISOLATORS][3], F0, F, best = 1e99, sink = 0;
	unsigned long long rng = 12345;
	int evals, reps;

	if (argc != 4) {
		fprintf(stderr, "usage: model_bench IMU EVALS REPEATS\n");
		return 2;
	}
	evals = atoi(argv[2]);
	reps = atoi(argv[3]);
	if (imu_load(&d, argv[1], &err) || !(m = imodel_create(&d, 0, &err)) ||
	    dcp_objective(m, &w, &F0, NULL, &err)) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	for (int r = 0; r < reps; r++) {
		double t0 = dl_monotonic();
		for (int e = 0; e < evals; e++) {
			for (int j = 0; j < d.n_isolators; j++)
				for (int a = 0; a < 3; a++) {
					rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
					pos[j][a] =
						d.iso[j].pos[a] +
						5e-3 * ((double)(rng >> 11) / 9007199254740992.0 -
							0.5);
				}
			imodel_set_isolators(m, (const double(*)[3])pos);
			if (dcp_objective(m, &w, &F, NULL, &err)) {
				fprintf(stderr, "%s\n", err.msg);
				return 1;
			}
			sink += F;
		}
		double t = (dl_monotonic() - t0) / evals;
		if (t < best)
			best = t;
	}
	printf("%.9f %.12g\n", best, F0 + 0 * sink);
	imodel_destroy(m);
	imu_release(&d);
	return 0;
}

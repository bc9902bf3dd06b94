/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile_bench.c - write throughput of the run-file writer, for
 * scripts/bench.d/10-runfile.sh.
 *
 *   runfile_bench CHANNELS SECONDS OUT.h5 RAW.bin
 *
 * Generates SECONDS of realistic data (dither tones and noise on every
 * channel) with synth, keeps it in memory, then times only the writer:
 * rf_create, one-second appends (as a capture does), rf_close.  The same
 * rows go to RAW.bin (int32, row-major) so h5py can write identical data.
 * Prints "seconds samples bytes_on_disk".
 */
#include "../../sim/synth.h"
#include "../../common/progress.h"

#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

int main(int argc, char **argv)
{
	struct chantab t;
	struct synth_scenario sc;
	struct dl_err err = DL_ERR_INIT;
	struct rf_writer *w;
	struct synth *s;
	struct stat st;
	double t0, t1;
	size_t rows, fs;
	int32_t *data;
	FILE *raw;

	if (argc != 5) {
		fprintf(stderr, "usage: runfile_bench CHANNELS SECONDS OUT.h5 RAW.bin\n");
		return 2;
	}
	if (cht_load(&t, argv[1], &err) < 0) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	scenario_defaults(&sc);
	sc.duration_s = atof(argv[2]);
	sc.noise_rms = 0.02;
	for (int f = 0; f < 3; f++)
		scenario_parse_tone(&sc.tone[sc.n_tones++], &t,
				    f == 0   ? "all:490:0.8"
				    : f == 1 ? "all:570:0.5"
					     : "all:670:0.3",
				    &err);
	s = synth_create(&sc, &t, &err);
	rows = (size_t)synth_total_rows(s);
	fs = (size_t)t.sample_rate_Hz;
	data = malloc(rows * (size_t)t.n_channels * sizeof(int32_t));
	synth_accel_block(s, rows, data);
	raw = fopen(argv[4], "wb");
	fwrite(data, sizeof(int32_t), rows * (size_t)t.n_channels, raw);
	fclose(raw);

	t0 = dl_monotonic();
	w = rf_create(argv[3], &t, NULL, NULL, RF_CREATE_FORCE, &err);
	for (size_t r = 0; w && r < rows; r += fs) {
		size_t n = rows - r < fs ? rows - r : fs;
		if (rf_append_accel(w, data + r * (size_t)t.n_channels, n, &err) < 0)
			break;
	}
	if (!w || rf_close(w, &err) < 0) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	t1 = dl_monotonic();
	stat(argv[3], &st);
	printf("%.6f %zu %lld\n", t1 - t0, rows * (size_t)t.n_channels, (long long)st.st_size);
	synth_destroy(s);
	free(data);
	cht_release(&t);
	return 0;
}

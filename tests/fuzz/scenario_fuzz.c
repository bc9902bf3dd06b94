/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * scenario_fuzz.c - libFuzzer target for the synth scenario reader
 * (scenario_load in formats/scenario.c, formats/scenario.md) and what a
 * scenario then drives: synth_create, the first rows, the gyro series and
 * the gap records.  Any start, length, rate or duration must be refused or cut to
 * the run, never overflow.  The input is the scenario file, and the same
 * bytes as a --gyro spec.
 */
#include "../../formats/scenario.h"
#include "../../sim/synth.h"
#include "fuzzutil.h"

static void run(const struct synth_scenario *sc, const struct chantab *t)
{
	struct dl_err err = DL_ERR_INIT;
	struct synth *s = synth_create(sc, t, &err);
	int32_t rows[64 * 3];
	int64_t ns;

	if (!s)
		return;
	synth_accel_block(s, 64, rows);
	ns = synth_total_seconds(s);
	if (ns > 0 && ns <= 100000) {
		int32_t *c = malloc((size_t)ns * (size_t)t->n_gyros * sizeof(*c));
		uint8_t *v = malloc((size_t)ns * (size_t)t->n_gyros);
		synth_rlg(s, c, v, &err);
		free(c);
		free(v);
	}
	for (int32_t g = 1; g <= t->n_points; g++)
		synth_in_gap(s, g, synth_total_rows(s) - 1);
	synth_destroy(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct synth_scenario sc;
	struct dl_err err = DL_ERR_INIT;
	char path[256];

	if (!fuzz_file("in.scenario", data, size, path, sizeof(path)))
		return 0;
	scenario_defaults(&sc);
	sc.duration_s = 1;
	if (scenario_load(&sc, fuzz_table(), path, &err) == 0)
		run(&sc, fuzz_table());
	unlink(path);
	/* the same bytes as a --gyro spec (one table serves both) */
	if (size < 512) {
		char spec[512];

		memcpy(spec, data, size);
		spec[size] = 0;
		scenario_parse_gyro(&sc, fuzz_table()->n_gyros, spec, &err);
	}
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile_fuzz.c - libFuzzer target for the run-file reader and validator
 * (formats/runfile_read.c, runfile_validate.c): the input is an HDF5 file
 * image, opened through the core driver.  Whatever opens is read the way
 * the commands read it (metadata, a block of samples, the gyro series,
 * gaps, events, rejects, frame counts, completeness) and validated: no
 * crash, no overflow, no allocation the file cannot justify, on any bytes.
 * Seeds: a small synthetic run and crafted copies (tests/formats/crafted_h5.py).
 */
#include "../../formats/runfile_schema.h"
#include "fuzzutil.h"

static void count_problem(const char *problem, void *ctx)
{
	(void)problem;
	++*(int *)ctx;
}

static void exercise(struct rf_reader *r)
{
	const struct rf_meta *m = rf_meta(r);
	struct dl_err err = DL_ERR_INIT;
	const struct rf_gap *gaps;
	const struct rf_event *ev;
	const struct rf_reject *rej;
	uint64_t fc[RF_FRAMES_NCAUSES];
	size_t n = m->n_rows < 300 ? (size_t)m->n_rows : 300;
	int32_t *rows = malloc((n ? n : 1) * (size_t)m->n_channels * sizeof(*rows));
	double *acc = malloc((n ? n : 1) * sizeof(*acc));

	rf_read_counts(r, 0, n, rows, &err);
	rf_read_accel(r, 0, 0, n, acc, &err);
	if (m->n_gyros > 0 && m->n_rlg_seconds <= 100000) {
		double *rate = malloc(((size_t)m->n_rlg_seconds + 1) * sizeof(*rate));
		rf_read_rlg_rate(r, 0, rate, &err);
		free(rate);
	}
	rf_gaps(r, &gaps, &err);
	rf_events(r, 50, &ev, &err);
	rf_rejects(r, &rej, &err);
	rf_frame_counts(r, fc, &err);
	rf_completeness(r, 1);
	rf_refresh(r, &err);
	free(rows);
	free(acc);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	hid_t fapl = fuzz_image_fapl(data, size);
	struct dl_err err = DL_ERR_INIT;
	struct rf_reader *r = rfs_open_fapl("fuzz.h5", 0, fapl, &err);
	int problems = 0;

	if (r) {
		exercise(r);
		rf_close_reader(r);
	}
	rfs_validate_fapl("fuzz.h5", fapl, count_problem, &problems, &err);
	H5Pclose(fapl);
	return 0;
}

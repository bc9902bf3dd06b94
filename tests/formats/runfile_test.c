/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile_test.c - run-file writer and reader round trips: samples, RLG
 * data, gaps, events, rejects, counters, completeness, partial flushes,
 * and the no-half-written-file rules.
 */
#include "../test.h"
#include "../../formats/runfile.h"
#include "../../formats/provenance.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void small_table(struct chantab *t, int npoints, int ngyros, double fs)
{
	memset(t, 0, sizeof(*t));
	t->sample_rate_Hz = fs;
	t->rlg_rate_Hz = 1;
	t->n_points = npoints;
	t->n_channels = 3 * npoints;
	t->n_gyros = ngyros;
	for (int i = 0; i < t->n_channels; i++) {
		t->ch[i].index = i;
		t->ch[i].point = i / 3 + 1;
		t->ch[i].axis = "xyz"[i % 3];
		t->ch[i].sign = 1;
		t->ch[i].sensitivity_mV_per_g = 10;
		t->ch[i].full_scale_V = 1;
		t->ch[i].conversion = cht_conversion(1, 10, 1) * (1 + 0.01 * i);
		t->ch[i].offset = 0.001 * i;
		snprintf(t->ch[i].name, sizeof(t->ch[i].name), "%d%c", i / 3 + 1, "xyz"[i % 3]);
	}
	for (int g = 0; g < ngyros; g++) {
		t->gyro[g].index = g;
		t->gyro[g].axis = "xyz"[g % 3];
		t->gyro[g].dither_Hz = 490 + 80 * g;
		t->gyro[g].scale_arcsec_per_count = 0.5;
	}
}

static int32_t value_at(int64_t row, int ch)
{
	return (int32_t)((row * 7919 + ch * 104729) % 16000000) - 8000000;
}

TEST(write_read_round_trip)
{
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	const char *path = test_path("rt.h5");
	struct rf_run_info info = { .temperature_C = 21.5, .start_unix_ns = 1700000000123456789LL };
	struct provenance prov = { .command_line = "ditherlab test",
				   .source_kind = "test",
				   .config_text = "cfg" };
	size_t nrows = 5000, nch = 6;
	int32_t *rows = malloc(nrows * nch * sizeof(int32_t));

	small_table(&t, 2, 2, 1000);
	strcpy(info.label, "after");
	strcpy(info.imu_serial, "IMU-7");
	struct rf_writer *w;

	prov_add_source(&prov, "in.log", "abc");
	w = rf_create(path, &t, &info, &prov, 0, &err);
	ASSERT_MSG(w, "%s", err.msg);
	/* not visible under its final name until closed */
	ASSERT(access(path, F_OK) != 0);
	for (size_t r = 0; r < nrows; r++)
		for (size_t c = 0; c < nch; c++)
			rows[r * nch + c] = value_at((int64_t)r, (int)c);
	for (size_t r = 1200; r < 1300; r++)
		for (size_t c = 3; c < 6; c++)
			rows[r * nch + c] = RF_MISSING;
	/* odd block sizes and a flush in the middle of a chunk */
	ASSERT(rf_append_accel(w, rows, 777, &err) == 0);
	ASSERT(rf_flush(w, &err) == 0);
	ASSERT(rf_append_accel(w, rows + 777 * nch, 3001, &err) == 0);
	ASSERT(rf_append_accel(w, rows + 3778 * nch, nrows - 3778, &err) == 0);
	struct rf_gap gap = { 2, 1200, 100 };
	ASSERT(rf_record_gap(w, &gap, &err) == 0);
	int32_t gc[10 * 2];
	uint8_t gv[10 * 2];
	for (int i = 0; i < 20; i++) {
		gc[i] = 1000 + i;
		gv[i] = i != 7;
	}
	ASSERT(rf_append_rlg(w, 100, gc, gv, 10, &err) == 0);
	ASSERT(rf_append_rlg(w, 105, gc, gv, 1, &err) < 0); /* must continue */
	struct rf_event ev = { 2.5, "note", "isolator 3 re-torqued" };
	ASSERT(rf_record_event(w, &ev, &err) == 0);
	struct rf_reject rj = { 1042, "malformed", "1A3##4..." };
	ASSERT(rf_record_reject(w, &rj, &err) == 0);
	rf_count_frames(w, RF_FRAMES_STORED, 900);
	rf_count_frames(w, RF_FRAMES_DUPLICATE, 3);
	rf_set_expected(w, 5000, 12);
	ASSERT_MSG(rf_close(w, &err) == 0, "%s", err.msg);
	ASSERT(access(path, F_OK) == 0);

	struct rf_reader *r = rf_open(path, 0, &err);
	ASSERT_MSG(r, "%s", err.msg);
	const struct rf_meta *m = rf_meta(r);
	ASSERT_INT(m->n_rows, 5000);
	ASSERT_INT(m->n_channels, 6);
	ASSERT_INT(m->n_rlg_seconds, 10);
	ASSERT_INT(m->rlg_first_second, 100);
	ASSERT(m->closed_cleanly);
	ASSERT_NEAR(m->sample_rate_Hz, 1000, 0);
	ASSERT_STR(m->run.label, "after");
	ASSERT_STR(m->run.imu_serial, "IMU-7");
	ASSERT_NEAR(m->run.temperature_C, 21.5, 0);
	ASSERT_INT(m->run.start_unix_ns, 1700000000123456789LL);
	ASSERT_STR(m->start_iso, "2023-11-14T22:13:20.123456789Z");
	ASSERT_STR(m->source_file, "in.log");
	int32_t *back = malloc(nrows * nch * sizeof(int32_t));
	ASSERT(rf_read_counts(r, 0, nrows, back, &err) == 0);
	ASSERT(memcmp(back, rows, nrows * nch * sizeof(int32_t)) == 0);
	ASSERT(rf_read_counts(r, 4999, 2, back, &err) == DL_EINVAL);
	double x[10];
	ASSERT(rf_read_accel(r, 4, 1195, 10, x, &err) == 0);
	ASSERT_NEAR(x[0], value_at(1195, 4) * t.ch[4].conversion + 0.004, 1e-12);
	ASSERT(isnan(x[5]));
	double rate[10];
	ASSERT(rf_read_rlg_rate(r, 1, rate, &err) == 0);
	ASSERT_NEAR(rate[0], 1001 * 0.5, 1e-12); /* counts x arcsec/count per s = deg/h */
	ASSERT(isnan(rate[3]));                  /* gv[7] is gyro 1 of second 3 */
	const struct rf_gap *gaps;
	ASSERT_INT(rf_gaps(r, &gaps, &err), 1);
	ASSERT_INT(gaps[0].first, 1200);
	const struct rf_event *evs;
	ASSERT_INT(rf_events(r, 10, &evs, &err), 1);
	ASSERT_STR(evs[0].text, "isolator 3 re-torqued");
	const struct rf_reject *rjs;
	ASSERT_INT(rf_rejects(r, &rjs, &err), 1);
	ASSERT_INT(rjs[0].record, 1042);
	uint64_t fc[RF_FRAMES_NCAUSES];
	ASSERT(rf_frame_counts(r, fc, &err) == 0);
	ASSERT_INT(fc[RF_FRAMES_STORED], 900);
	ASSERT_INT(fc[RF_FRAMES_DUPLICATE], 3);
	ASSERT_NEAR(rf_completeness(r, 1), 1.0, 0);
	ASSERT_NEAR(rf_completeness(r, 2), 4900.0 / 5000, 1e-15);
	ASSERT_NEAR(rf_completeness(r, RF_GROUP_GYRO_BASE + 1), 9.0 / 12, 1e-15);
	ASSERT_NEAR(t.ch[5].conversion, rf_chantab(r)->ch[5].conversion, 0);
	rf_close_reader(r);
	free(rows);
	free(back);
}

TEST(no_overwrite_without_force_and_abort_leaves_nothing)
{
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	const char *path = test_path("exists.h5");
	FILE *f = fopen(path, "w");
	fputs("precious", f);
	fclose(f);
	small_table(&t, 1, 0, 100);
	ASSERT(rf_create(path, &t, NULL, NULL, 0, &err) == NULL);
	ASSERT_INT(err.code, DL_EEXIST);
	struct rf_writer *w = rf_create(path, &t, NULL, NULL, RF_CREATE_FORCE, &err);
	ASSERT(w);
	int32_t row[3] = { 1, 2, 3 };
	ASSERT(rf_append_accel(w, row, 1, &err) == 0);
	rf_abort(w);
	f = fopen(path, "r");
	char buf[16] = "";
	ASSERT(fgets(buf, sizeof(buf), f));
	fclose(f);
	ASSERT_STR(buf, "precious"); /* the old file is untouched */
}

TEST(open_rejects_non_run_files)
{
	struct dl_err err = DL_ERR_INIT;
	const char *path = test_path("text.h5");
	FILE *f = fopen(path, "w");
	fputs("not hdf5\n", f);
	fclose(f);
	ASSERT(rf_open(path, 0, &err) == NULL);
	ASSERT(strstr(err.msg, "not an HDF5 file") != NULL);
	ASSERT(rf_open(test_path("none.h5"), 0, &err) == NULL);
	ASSERT(strstr(err.msg, "cannot open") != NULL);
}

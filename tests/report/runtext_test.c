/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runtext_test.c - the run-file description `ditherlab info` prints
 * (report/runtext.h): a small run written here with a label, a gap and
 * an event reads back as the lines a person looks for (label, duration,
 * channels, the worst point's completeness, the gap, the event), every
 * channel's conversion only when asked, DL_EIO on a full disk.  The
 * command's handling of crashed and live files: t120, t140.
 */
#include "../test.h"
#include "../../report/runtext.h"
#include "../../formats/provenance.h"

#include <stdlib.h>
#include <string.h>

static void write_run(const char *path)
{
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	struct rf_run_info info = { .temperature_C = 21.5, .start_unix_ns = 1700000000000000000LL };
	struct provenance prov = { .command_line = "ditherlab test",
				   .source_kind = "test",
				   .config_text = "cfg" };
	struct rf_gap gap = { 2, 100, 50 };
	struct rf_event ev = { 0.25, "note", "isolator 3 re-torqued" };
	int32_t *rows = calloc(1000 * 6, sizeof *rows);
	struct rf_writer *w;

	prov_add_source(&prov, "in.log", "abc");
	memset(&t, 0, sizeof t);
	t.sample_rate_Hz = 1000;
	t.rlg_rate_Hz = 1;
	t.n_points = 2;
	t.n_channels = 6;
	t.n_gyros = 1;
	t.gyro[0].axis = 'y';
	t.gyro[0].dither_Hz = 490;
	t.gyro[0].scale_arcsec_per_count = 0.5;
	for (int i = 0; i < 6; i++) {
		t.ch[i].index = i;
		t.ch[i].point = i / 3 + 1;
		t.ch[i].axis = "xyz"[i % 3];
		t.ch[i].sign = 1;
		t.ch[i].sensitivity_mV_per_g = 10;
		t.ch[i].full_scale_V = 1;
		t.ch[i].conversion = cht_conversion(1, 10, 1);
		snprintf(t.ch[i].name, sizeof t.ch[i].name, "%d%c", i / 3 + 1, "xyz"[i % 3]);
	}
	strcpy(info.label, "before");
	strcpy(info.test_number, "3");
	for (int r = 100; r < 150; r++)
		for (int c = 3; c < 6; c++)
			rows[r * 6 + c] = RF_MISSING;
	w = rf_create(path, &t, &info, &prov, 0, &err);
	if (!w || rf_append_accel(w, rows, 1000, &err) || rf_record_gap(w, &gap, &err) ||
	    rf_record_event(w, &ev, &err) || rf_close(w, &err))
		fprintf(stderr, "# %s\n", err.msg);
	free(rows);
}

static char *describe(const char *path, bool all, int *rc)
{
	struct dl_err err = DL_ERR_INIT;
	struct rf_reader *r = rf_open(path, 0, &err);
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);

	*rc = r ? runtext_print(f, r, path, all, &err) : -100;
	fclose(f);
	if (r)
		rf_close_reader(r);
	return buf;
}

TEST(a_run_described_for_a_person)
{
	const char *path = test_path("info.h5");
	char *s;
	int rc;

	write_run(path);
	s = describe(path, false, &rc);
	ASSERT_INT(rc, 0);
	ASSERT_MSG(strstr(s, "  run:        label 'before', IMU -, test 3\n"), "%s", s);
	ASSERT_MSG(strstr(s, "  duration:   1.000s (1000 samples per channel at 1000 S/s)\n"), "%s",
		   s);
	ASSERT_MSG(
		strstr(s,
		       "  channels:   6 accelerometer (2 triaxial points), 1 gyros\n    gyro 1:   axis y, dither 490 Hz, 0.5 arcsec/count, serial -\n"),
		"%s", s);
	ASSERT_MSG(
		strstr(s,
		       "  complete:   accelerometers 95.0000% (worst: point 2), gyros 100.0000%\n"),
		"%s", s);
	ASSERT_MSG(
		strstr(s,
		       "  gaps:       1\n    point 2   50 samples missing from 0.100 s (index 100)\n"),
		"%s", s);
	ASSERT_MSG(strstr(s,
			  "  events:     1\n         0.250 s  note       isolator 3 re-torqued\n"),
		   "%s", s);
	ASSERT(!strstr(s, "m/s^2/count"));
	free(s);
	s = describe(path, true, &rc);
	ASSERT_INT(rc, 0);
	ASSERT_MSG(strstr(s, "m/s^2/count") && strstr(s, "\n    6    2z    +1"), "%s", s);
	free(s);
}

TEST(a_full_disk_is_an_error)
{
	const char *path = test_path("info2.h5");
	struct dl_err err = DL_ERR_INIT;
	struct rf_reader *r;
	FILE *f = fopen("/dev/full", "w");

	write_run(path);
	ASSERT(f);
	setvbuf(f, NULL, _IONBF, 0);
	r = rf_open(path, 0, &err);
	ASSERT_MSG(r, "%s", err.msg);
	ASSERT_INT(runtext_print(f, r, path, false, &err), DL_EIO);
	ASSERT_STR(err.msg, "");
	rf_close_reader(r);
	fclose(f);
}

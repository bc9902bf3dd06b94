/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imusim_test.c - the checks and records around a model-driven run
 * (sim/imusim.h): the IMU file's gyros against the channel table's (a
 * dither frequency 50 Hz off is named, agreeing files give no note), the
 * provenance text holding both inputs, the scenario header's lines short
 * enough for libinih.  The tones themselves are checked end to end in
 * tests/model/t020-model-simulate.sh.
 */
#include "../test.h"
#include "../model/papermodel.h"
#include "../../formats/chantab.h"
#include "../../sim/imusim.h"

#include <stdlib.h>

struct notes {
	int n;
	char last[512];
};

static void note(void *user, const char *msg)
{
	struct notes *n = user;

	n->n++;
	snprintf(n->last, sizeof n->last, "%s", msg);
}

static int load_table(struct chantab *t)
{
	char path[4096];
	struct dl_err err = DL_ERR_INIT;

	snprintf(path, sizeof(path), "%s/testdata/paper-imu.channels", test_srcdir());
	if (cht_load(t, path, &err) < 0) {
		fprintf(stderr, "# %s\n", err.msg);
		return -1;
	}
	return 0;
}

TEST(gyros_of_the_imu_file_checked_against_the_table)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	struct chantab *t = calloc(1, sizeof *t);
	struct notes n = { 0 };

	ASSERT(m && t);
	ASSERT_INT(load_table(t), 0);
	ASSERT_INT(imsim_check_gyros(&d, t, note, &n), 0);
	ASSERT_INT(n.n, 0);
	d.gyro[1].dither_Hz += 50; /* gyro 2, on x */
	ASSERT_INT(imsim_check_gyros(&d, t, note, &n), 1);
	ASSERT_INT(n.n, 1);
	ASSERT_MSG(strstr(n.last, "gyro on axis x dithers at ") &&
			   strstr(n.last, "the IMU file's at 620 Hz"),
		   "%s", n.last);
	imodel_destroy(m);
	imu_release(&d);
	cht_release(t);
	free(t);
}

TEST(provenance_and_scenario_header_name_both_inputs)
{
	struct imu_desc d;
	struct imodel *m = paper_model(&d, 0);
	struct chantab *t = calloc(1, sizeof *t);
	char header[4096], *text, *line;

	ASSERT(m && t);
	ASSERT_INT(load_table(t), 0);
	text = imsim_config_text(&d, t);
	ASSERT(strstr(text, "; IMU description ") && strstr(text, d.text));
	ASSERT(strstr(text, "; channel table ") && strstr(text, t->text));
	free(text);
	imsim_scenario_header(header, sizeof header, &d, t);
	ASSERT(strstr(header, d.sha256));
	ASSERT(strstr(header, "use: ditherlab synth --channels TABLE --scenario THIS"));
	for (char *save = NULL, *p = header; (line = strtok_r(p, "\n", &save)); p = NULL)
		ASSERT_MSG(strlen(line) < 198, "%zu: %s", strlen(line), line);
	imodel_destroy(m);
	imu_release(&d);
	cht_release(t);
	free(t);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * papermodel.h - the model of the paper's IMU before optimization
 * (testdata/paper-imu-before.imu, Table 1 layout), for the C tests of
 * model/ and report/.  NULL (the reason on stderr as a TAP comment) if
 * it cannot be read or built; release d with imu_release in every case.
 */
#ifndef DL_TESTS_PAPERMODEL_H
#define DL_TESTS_PAPERMODEL_H

#include "../test.h"
#include "../../model/imumodel.h"

#include <stdio.h>

static inline struct imodel *paper_model(struct imu_desc *d, unsigned flags)
{
	char path[4096];
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;

	snprintf(path, sizeof(path), "%s/testdata/paper-imu-before.imu", test_srcdir());
	if (imu_load(d, path, &err)) {
		fprintf(stderr, "# %s\n", err.msg);
		return NULL;
	}
	m = imodel_create(d, flags, &err);
	if (!m)
		fprintf(stderr, "# %s\n", err.msg);
	return m;
}

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imu_fuzz.c - libFuzzer target for the IMU description reader
 * (formats/imu.c) and, when a file parses, the model built from it: no
 * crash, no hang, no leak on any input.
 */
#include "../../formats/imu.h"
#include "../../model/imumodel.h"

#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct imu_desc *d = calloc(1, sizeof(*d));
	struct dl_err err = DL_ERR_INIT;

	if (!d)
		return 0;
	if (imu_parse(d, (const char *)data, size, "fuzz.imu", &err) == 0) {
		struct imodel *m = imodel_create(d, 0, &err);
		if (m) {
			struct imodel_modes md;
			(void)imodel_modes(m, &md, &err);
			imodel_destroy(m);
		}
	}
	imu_release(d);
	free(d);
	return 0;
}

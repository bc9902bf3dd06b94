/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * torques_fuzz.c - libFuzzer target for the identified-torques reader
 * (formats/torques.c): no crash, no hang, no leak on any input, for an
 * IMU of 1 to 8 gyros (the first byte picks how many).
 */
#include "../../formats/torques.h"

#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct torque_set ts;
	struct dl_err err = DL_ERR_INIT;
	int ng = size ? 1 + data[0] % IMU_MAX_GYROS : 3;

	(void)torques_parse(&ts, (const char *)data, size, "fuzz.json", ng, &err);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * torques.h - the identified dither torques `ditherlab model torque`
 * writes (one JSON record per gyro, formats/torques.md), read back for
 * `model optimize --torques` and `model simulate --torques`, which predict
 * a design's coupled responses with the torques the bench measured.
 *
 * Only the record's "gyro" ("gN": the N-th gyro of the IMU file) and
 * "torque_Nm" ([re, im], N m peak) are used; the other members are the
 * identification's own report and are ignored.  JSON syntax through
 * libjansson, which names the line and column of a syntax error.
 */
#ifndef DL_TORQUES_H
#define DL_TORQUES_H

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"
#include "imu.h"

struct torque_set {
	int n_gyros;                             /* of the IMU file it was checked against */
	double complex torque_Nm[IMU_MAX_GYROS]; /* peak complex torque of gyro g */
	char path[1024];
	char sha256[65];
};

/*
 * Reads the torques of an IMU with n_gyros gyros from the JSON text:
 * an array of records, an object holding one as "torques" or "gyros", or
 * records one after another (JSON lines).  Every gyro g1 .. gN must be
 * named once and no other: errors are DL_EINVAL with "NAME: record K:
 * problem".  Returns 0 / on error a DL_E* code.
 */
int torques_parse(struct torque_set *ts, const char *text, size_t len, const char *name,
		  int n_gyros, struct dl_err *err);

/* The same from a file (DL_EIO when it cannot be read). */
int torques_load(struct torque_set *ts, const char *path, int n_gyros, struct dl_err *err);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * recommend.h - a design change as a test engineer reads it: every
 * coupled component's predicted change in dB (per accelerometer point
 * and axis, at each gyro's dither resonance), and the few variables of
 * the change that do most, each in one sentence one can act on ("add
 * 12.0 g at trim site B: RMS coupled acceleration -3.1 dB; point 5 Y at
 * 570.4 Hz (g2) -9.8 dB, ...").  Text for `model optimize`, JSON for
 * tools and tests, and the HTML section of the before/after report.
 */
#ifndef DL_RECOMMEND_H
#define DL_RECOMMEND_H

#include <stdio.h>
#include "../formats/provenance.h"
#include "../model/designchange.h"

/* Where the torques came from: an identified set's file, or the
 * assumption's words; and the torques themselves. */
struct rec_drive {
	const char *source; /* "FILE.json (identified by model torque)" or the assumption */
	double complex torque[IMU_MAX_GYROS];
};

/* The sentence for variable v's change from -> to (SI): "add 12.0 g at
 * trim site B (60, -40, 55 mm)", "move isolator 3 in z from -51.2 to
 * -31.0 mm", "fit isolator 2 with a part 1.50 times as stiff (...)". */
void rec_sentence(char *buf, size_t n, const struct imu_desc *d, const struct dcp_var *v,
		  double from, double to);

/* Component c ("point 5 Y at 570.4 Hz (g2)") into buf. */
void rec_component_name(char *buf, size_t n, const struct imu_desc *d, const struct dch_eval *e,
			int c);

/*
 * The per-component table and the best n_best single changes as text.
 * Returns 0 / on a write error DL_EIO.
 */
int rec_text(FILE *f, const struct imu_desc *d, const struct dcp_var *v, const struct dch_eval *e,
	     const struct rec_drive *drv, int n_best);

/* The same as one JSON object (formats/design-change.md; its "torques"
 * are formats/torques.md records), with provenance.  Returns 0 / DL_EIO. */
int rec_json(FILE *f, const struct imu_desc *d, const struct dcp_var *v, const struct dch_eval *e,
	     const struct rec_drive *drv, const struct provenance *prov);

/* The report's recommendation section (an HTML fragment). */
void rec_html(FILE *f, const struct imu_desc *d, const char *design_path, const struct dcp_var *v,
	      const struct dch_eval *e, const struct rec_drive *drv, int n_best);

#endif

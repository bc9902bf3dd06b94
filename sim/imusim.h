/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * imusim.h - synthetic test runs that come from the IMU model: the
 * accelerations the model predicts at a channel table's accelerometer
 * points when the gyros dither with given amplitudes, as tones for
 * sim/synth.h (which adds noise, gyro data and writes the run file).
 *
 * Each gyro g dithers at its in-system resonance w_g (the coupled model's
 * eigenfrequency; a real dither loop tracks resonance).  Its drive torque
 * T_g is set so that the dither angle phi_g (relative to the block) has
 * the requested peak amplitude and phase 0, or given directly in N m.
 * Channel c then gets one tone per gyro: Re(a_cg e^{i w_g t}) with
 * a_cg = -w_g^2 * (displacement of c's point along c's axis per N m) * T_g.
 */
#ifndef DL_IMUSIM_H
#define DL_IMUSIM_H

#include <stdbool.h>
#include "../model/imumodel.h"
#include "synth.h"

struct imsim_drive {
	/* per IMU gyro: peak dither amplitude (arcsec), used unless the
	 * torque is given; or the peak drive torque (N m), used when
	 * torque_given[g] or torque_Nm[g] > 0.  An amplitude or a given
	 * torque of 0 switches the gyro's dither off: it adds no tones. */
	double amplitude_arcsec[IMU_MAX_GYROS];
	double torque_Nm[IMU_MAX_GYROS];
	bool torque_given[IMU_MAX_GYROS];
	/* phase of a given torque (rad; 0 by default): an identified torque
	 * is complex, and its phase sets the tones' phases */
	double torque_phase_rad[IMU_MAX_GYROS];
};

/* 60 arcsec peak for every gyro.  Cannot fail. */
void imsim_drive_defaults(struct imsim_drive *drv);

/* What imsim_tones computed, for reports and tests. */
struct imsim_report {
	double f_Hz[IMU_MAX_GYROS];      /* in-system dither frequencies */
	double torque_Nm[IMU_MAX_GYROS]; /* peak drive torque */
	double amplitude_arcsec[IMU_MAX_GYROS];
};

/*
 * Appends to sc one tone per channel of t per dithering gyro of m (the
 * accelerations predicted at t's channel positions and axes).  Fails with
 * DL_EINVAL if sc has no room for them, the dither frequency of a
 * dithering gyro is not below t's Nyquist frequency or a solve fails.  Returns 0 / on error a DL_E* code.
 */
int imsim_tones(const struct imodel *m, const struct chantab *t, const struct imsim_drive *drv,
		struct synth_scenario *sc, struct imsim_report *rep, struct dl_err *err);

/*
 * Writes the run settings and tones of sc as a synth scenario file
 * (formats/scenario.md) after `header` as comment lines, so that
 * `ditherlab synth --scenario FILE` makes the same data as a candump log
 * or an audio file.  Tones are named "<channel>-g<k>".  Written through
 * common/outfile.h.  Returns 0 / on error a DL_E* code.
 */
int imsim_write_scenario(const struct synth_scenario *sc, const struct chantab *t, const char *path,
			 const char *header, bool force, struct dl_err *err);

/*
 * Where the channel table's gyros disagree with the IMU file's: for each
 * IMU gyro whose axis is a global axis, the table has no gyro on that
 * axis, or its gyro there dithers more than 10 Hz away.  Each finding is
 * one sentence passed to note (the CLI warns with it).  Returns how many.
 */
int imsim_check_gyros(const struct imu_desc *d, const struct chantab *t,
		      void (*note)(void *user, const char *msg), void *user);

/* What a simulated run was made from, for its /provenance/config_text:
 * the IMU description and the channel table as read.  Caller frees. */
char *imsim_config_text(const struct imu_desc *d, const struct chantab *t);

/* The header of a scenario written by imsim_write_scenario: what made it
 * and how to use it, in lines short enough for libinih (200 characters). */
void imsim_scenario_header(char *buf, size_t n, const struct imu_desc *d, const struct chantab *t);

#endif

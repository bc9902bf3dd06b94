/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * reportident.h - what the before/after report shows of the model meeting
 * the measurement (issue 14): for each build, the dither torques
 * identified from its vibration run's operating shapes with its IMU file
 * (model/torqueid.h), the same after fitting the products of inertia and
 * the centre of mass to that run (model/modelfit.h), and so the predicted
 * beside the measured coupled components at the identified torques, not
 * at an assumed dither amplitude.
 */
#ifndef DL_REPORTIDENT_H
#define DL_REPORTIDENT_H

#include "../model/modelfit.h"
#include "../analyze/specrun.h"

/* The free set the report fits: what issue 14 found to drive coupling. */
#define RPT_IDENT_FREE "products,com"
/* A coupled component the model misses by more than this (dB) is named
 * as one the rigid-body model does not explain. */
#define RPT_IDENT_MISS_DB 6.0

struct rpt_ident {
	char note[320]; /* "" when identified, else why not (shown) */
	char run_path[1024];
	char chan_name[TQID_MAX_CH][16]; /* the IMU file's channels */
	struct tqid_meas meas;
	struct tqid_result tq; /* with the IMU file as given */
	bool fitted;
	char fit_note[320]; /* why not, when !fitted */
	int fit_np;
	struct mfit_param fitp[MFIT_MAX_PARAMS];
	struct mfit_result fit;
	struct tqid_result tq_fit; /* with the fitted model */
};

/*
 * Identifies the torques of run_path's dither with the model of d (m),
 * the ODS computed with the report's spectral options, then fits
 * RPT_IDENT_FREE.  Never fails: what cannot be done is a note in the
 * result (the report says it).  Destroy with rpt_ident_destroy.
 */
struct rpt_ident *rpt_ident_create(const struct imu_desc *d, const struct imodel *m,
				   const char *run_path, const struct specrun_opts *spec);
void rpt_ident_destroy(struct rpt_ident *id);

/* Index into id->meas.g[g] of the channel named `channel` ("1x"), or -1. */
int rpt_ident_find(const struct rpt_ident *id, int g, const char *channel);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * reportrec.c - the before/after report's recommendation section: the
 * design `model optimize` proposed (--design OPT.imu) against the before
 * build's IMU file (--before-imu), every coupled component's predicted
 * change and the best few changes in words, with the identified torques
 * (--torques) or the stated 60-arcsec assumption.  The change is read
 * back from the two files (model/designchange.h, dch_vars_between), so
 * the report needs nothing of the optimizer's run but its output.
 */
#include "report.h"
#include "recommend.h"
#include "../formats/torques.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct rpt_rec {
	struct imu_desc base, design;
	struct dcp_var v[DCP_MAX_VARS];
	double x[DCP_MAX_VARS];
	int nv;
	struct dch_eval e;
	struct rec_drive drv;
	char source[1200];
};

/* The drive: the identified torques, or the assumption said in words. */
static int rec_drive_of(struct rpt_rec *rc, const char *torques, struct dl_err *err)
{
	struct torque_set ts;
	struct imodel *m;
	int st;

	rc->drv.source = rc->source;
	if (torques) {
		if ((st = torques_load(&ts, torques, rc->base.n_gyros, err)))
			return st;
		memcpy(rc->drv.torque, ts.torque_Nm, sizeof(ts.torque_Nm));
		snprintf(rc->source, sizeof(rc->source), "%s (identified by model torque)",
			 torques);
		return 0;
	}
	if (!(m = imodel_create(&rc->base, 0, err)))
		return err->code;
	st = dcp_amplitude_torques(m, 60, rc->drv.torque, err);
	imodel_destroy(m);
	snprintf(rc->source, sizeof(rc->source),
		 "an assumed drive (each gyro 60 arcsec peak dither in the before build; no "
		 "identified torques given)");
	return st;
}

int rpt_rec_gather(struct report *r, struct dl_err *err)
{
	struct rpt_rec *rc;
	int st;

	if (!r->opt.design)
		return 0;
	if (!r->opt.imu[0])
		return dl_fail(err, DL_EUSAGE,
			       "a design to recommend needs the before build's IMU file");
	r->rec = rc = dl_calloc(1, sizeof(*rc));
	if ((st = imu_load(&rc->base, r->opt.imu[0], err)) ||
	    (st = imu_load(&rc->design, r->opt.design, err)))
		return st;
	if ((rc->nv = dch_vars_between(&rc->base, &rc->design, rc->v, rc->x, err)) < 0)
		return rc->nv;
	if ((st = rec_drive_of(rc, r->opt.torques, err)))
		return st;
	return dch_evaluate(&rc->base, 0, rc->v, rc->nv, rc->x, rc->drv.torque, &rc->e, err);
}

void rpt_rec_html(FILE *f, const struct report *r)
{
	const struct rpt_rec *rc = r->rec;

	if (rc)
		rec_html(f, &rc->base, rc->design.path, rc->v, &rc->e, &rc->drv, 3);
}

void rpt_rec_release(struct report *r)
{
	if (!r->rec)
		return;
	imu_release(&r->rec->base);
	imu_release(&r->rec->design);
	free(r->rec);
	r->rec = NULL;
}

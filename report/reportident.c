/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * reportident.c - torque identification and model fit for the report
 * (report/reportident.h).
 */
#include "reportident.h"
#include "../analyze/ods.h"
#include "../model/imuresp.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The fit of RPT_IDENT_FREE and the torques with the fitted model. */
static void fit(struct rpt_ident *id, const struct imu_desc *d)
{
	struct dl_err err = DL_ERR_INIT;
	struct mfit_options o;
	struct imu_desc fd;
	struct imodel *fm;

	mfit_options_defaults(&o);
	id->fit_np = mfit_parse_free(d, RPT_IDENT_FREE, id->fitp, MFIT_MAX_PARAMS, &err);
	if (id->fit_np < 0 || mfit_fit(d, &id->meas, 1, id->fitp, id->fit_np, &o, &id->fit, &err)) {
		snprintf(id->fit_note, sizeof id->fit_note, "no fit: %s", err.msg);
		return;
	}
	fd = *d;
	mfit_apply(&fd, id->fitp, id->fit_np, id->fit.x);
	if (!(fm = imodel_create(&fd, 0, &err)) ||
	    tqid_identify(fm, &fd, &id->meas, &id->tq_fit, &err))
		snprintf(id->fit_note, sizeof id->fit_note, "no fit: %s", err.msg);
	else
		id->fitted = true;
	imodel_destroy(fm);
}

struct rpt_ident *rpt_ident_create(const struct imu_desc *d, const struct imodel *m,
				   const char *run_path, const struct specrun_opts *spec)
{
	struct rpt_ident *id = dl_calloc(1, sizeof *id);
	struct dl_err err = DL_ERR_INIT;
	struct ods_options o;
	struct ods_set s;

	dl_strlcpy(id->run_path, run_path, sizeof id->run_path);
	for (int c = 0; c < imr_n_accel(d) && c < TQID_MAX_CH; c++)
		imr_accel_name(d, c, id->chan_name[c], sizeof id->chan_name[c]);
	memset(&s, 0, sizeof s);
	ods_options_defaults(&o);
	o.run = *spec;
	o.run.cfg.fmax_Hz = 0; /* every dither frequency below Nyquist */
	if (ods_compute(run_path, &o, &s, NULL, &err) ||
	    tqid_from_ods(d, &s, run_path, &id->meas, &err) ||
	    tqid_identify(m, d, &id->meas, &id->tq, &err))
		snprintf(id->note, sizeof id->note, "%s", err.msg);
	ods_set_release(&s);
	if (!id->note[0])
		fit(id, d);
	return id;
}

void rpt_ident_destroy(struct rpt_ident *id)
{
	free(id);
}

int rpt_ident_find(const struct rpt_ident *id, int g, const char *channel)
{
	const struct tqid_gyro_meas *mg = &id->meas.g[g];

	for (int k = 0; id->note[0] == 0 && k < mg->n; k++)
		if (!strcmp(id->chan_name[mg->chan[k]], channel))
			return k;
	return -1;
}

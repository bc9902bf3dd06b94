/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-model-torque.c - `ditherlab model torque IMU RUN.h5|ODS.h5`: each
 * gyro's dither torque identified from the measured operating shape by
 * weighted least squares with the model's FRFs (model/torqueid.h), with
 * how well the model then explains every channel (report/torquetab.h).
 */
#include "modelcli.h"
#include "../report/torquetab.h"

#include <stdio.h>
#include <stdlib.h>

static struct torque_args {
	int format; /* of "text|json" */
	const char *reference;
} tq;

const struct po_opt model_torque_opts[] = {
	PO_ENUM_OPT(0, "format", &tq.format, "F", "text|json",
		    "text (default) or json (one record per gyro)"),
	PO_STRING_OPT(0, "reference", &tq.reference, "CH",
		      "for a run: the ODS phase reference channel (default:\n"
		      "per gyro the largest); an ODS file keeps its own"),
	PO_INCLUDE_TABLE(model_common_opts), PO_END_OF_TABLE
};

/* Poor fits and ill-determined torques also go to stderr, so that a
 * script reading the JSON still sees them. */
static void warn_fit(const struct tqid_meas *meas, const struct tqid_result *res)
{
	for (int g = 0; g < res->ng; g++) {
		const struct tqid_gyro_result *o = &res->g[g];
		if (o->poor)
			warn("%s: gyro %s: poor fit, residual %.1f dB (above %.0f dB): the model "
			     "does not explain this shape",
			     meas->source, meas->g[g].name, o->rel_dB, TQID_POOR_DB);
		if (o->ill)
			warn("%s: gyro %s: ill-conditioned: torque standard error %.0f%%",
			     meas->source, meas->g[g].name, 100 * o->torque_rse);
	}
}

int model_sub_torque(struct model_args *a, int argc, char **argv)
{
	struct imu_desc d;
	struct imodel *m;
	int rc;
	struct dl_err err = DL_ERR_INIT;
	struct outfile of;
	/* static: a die() on the way leaves nothing allocated behind */
	static struct tqid_meas meas_s;
	static struct tqid_result res_s;
	struct tqid_meas *meas = &meas_s;
	struct tqid_result *res = &res_s;
	FILE *f;

	if (model_parse(model_torque_opts, argc, argv) != 2)
		usage_error(SUB, "torque needs an IMU file and a run or ODS file");
	model_claim(a, 2, argv, OF_STREAM);
	model_load(&d, argv[0]);
	imodel_destroy(model_build(&d, a)); /* a physical body with gyros, or exit */
	model_measure(&d, argv[1], tq.reference, a->quiet, meas);
	m = model_build(&d, a);
	rc = tqid_identify(m, &d, meas, res, &err);
	imodel_destroy(m);
	if (rc)
		die("%s", err.msg);
	f = model_open_out(&of, a);
	if (tq.format ? tqtab_torque_json(f, &d, meas, res) : tqtab_torque_text(f, &d, meas, res))
		die("writing the table failed");
	model_close_out(f, &of, a);
	warn_fit(meas, res);
	imu_release(&d);
	return EXIT_OK;
}

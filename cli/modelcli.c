/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * modelcli.c - what the `ditherlab model` sub-commands share
 * (cli/modelcli.h).
 */
#include "modelcli.h"
#include "progline.h"
#include "../analyze/ods.h"
#include "../model/decouple.h"
#include "../formats/torques.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

struct model_args model_args;

const struct po_opt model_common_opts[] = {
	PO_HEAD("common options:"),
	PO_FLAG_OPT(0, "paper-damping", &model_args.paper_damping,
		    "one loss factor on the whole stiffness (Eq. 15)\n"
		    "instead of per element (isolators 0.2, dither 1/Q)"),
	CLI_OUTPUT_OPTIONS(&model_args.out, &model_args.force, &model_args.quiet,
			   "the output (default: standard output; for optimize\n"
			   "the optimized IMU file, for fit the fitted one, for\n"
			   "simulate the run file)"),
	PO_END_OF_TABLE
};

int model_parse(const struct po_opt *opts, int argc, char **argv)
{
	char cmd[64];

	snprintf(cmd, sizeof cmd, "%s %s", SUB, argv[0]);
	return po_parse(cmd, opts, argc, argv);
}

void model_claim(const struct model_args *a, int n, char **argv, unsigned how)
{
	for (int k = 0; k < n; k++)
		cli_input(argv[k]);
	cli_output(a->out, a->force, how);
}

void model_load(struct imu_desc *d, const char *path)
{
	struct dl_err err = DL_ERR_INIT;

	if (imu_load(d, path, &err))
		die_err(&err);
}

struct imodel *model_build(const struct imu_desc *d, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;

	/* checked before the model exists: dying with it held only here
	 * left LeakSanitizer a lost block to report */
	if (strcmp(a->sub, "modes") && d->n_gyros == 0)
		die("%s: no [gyro N] sections: there is no dither excitation to %s", d->path,
		    !strcmp(a->sub, "frf")                                ? "respond to"
		    : !strcmp(a->sub, "torque") || !strcmp(a->sub, "fit") ? "identify"
									  : "decouple");
	if (!(m = imodel_create(d, a->paper_damping ? IMODEL_PAPER_DAMPING : 0, &err)))
		die_err(&err);
	return m;
}

FILE *model_open_out(struct outfile *of, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;
	FILE *f;

	if (!a->out)
		return stdout;
	if (!(f = outfile_open_stream(of, a->out, a->force, &err)))
		die_err(&err);
	return f;
}

void model_close_out(FILE *f, struct outfile *of, const struct model_args *a)
{
	struct dl_err err = DL_ERR_INIT;

	if (f == stdout) {
		if (fflush(f))
			die("stdout: write error");
		return;
	}
	if (outfile_close_stream(of, f, 0, &err))
		die_err(&err);
}

void model_torques(const struct imu_desc *d, const struct imodel *m, const char *torques_path,
		   double complex *torque, char *source, size_t n)
{
	struct dl_err err = DL_ERR_INIT;
	struct torque_set ts;

	if (!torques_path) {
		if (dcp_amplitude_torques(m, 60, torque, &err))
			die("%s: %s", d->path, err.msg);
		snprintf(source, n,
			 "assumed: each gyro driven for 60 arcsec peak dither in %s (no --torques: "
			 "give the identified ones of `ditherlab model torque`)",
			 d->path);
		return;
	}
	if (torques_load(&ts, torques_path, d->n_gyros, &err))
		die_err(&err);
	memcpy(torque, ts.torque_Nm, sizeof(ts.torque_Nm[0]) * (size_t)d->n_gyros);
	snprintf(source, n, "%s (identified)", torques_path);
}

void model_peaks_of(const struct imodel *m, double pk[IMU_MAX_GYROS][IMU_MAX_GYROS], double *f,
		    const char *path)
{
	struct dl_err err = DL_ERR_INIT;

	if (dcp_peaks(m, pk, f, &err))
		die("%s: %s", path, err.msg);
}

void model_measure(const struct imu_desc *d, const char *path, const char *reference, bool quiet,
		   struct tqid_meas *out)
{
	struct dl_err err = DL_ERR_INIT;
	struct ods_set s;
	int rc;

	memset(&s, 0, sizeof s);
	if (ods_file_probe(path)) {
		if (reference)
			warn("%s: an ODS file keeps the reference it was made with; --reference "
			     "applies to runs",
			     path);
		rc = ods_file_read(path, &s, &err);
	} else {
		struct ods_options o;
		ods_options_defaults(&o);
		if (reference)
			dl_strlcpy(o.reference, reference, sizeof o.reference);
		rc = ods_compute(path, &o, &s, cli_progress(quiet), &err);
	}
	if (!rc)
		rc = tqid_from_ods(d, &s, path, out, &err);
	ods_set_release(&s);
	if (rc)
		die("%s", err.msg);
}

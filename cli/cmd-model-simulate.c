/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cmd-model-simulate.c - `ditherlab model simulate IMU --channels TABLE
 * -o RUN.h5`: a synthetic run of the accelerations the IMU model predicts
 * at the channel table's points (sim/imusim.h), and/or the same as a
 * synth scenario.
 */
#include "modelcli.h"
#include "runinfo.h"
#include "progline.h"
#include "../report/modeltab.h"
#include "../sim/imusim.h"
#include "../formats/provenance.h"
#include "../formats/torques.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* "gN:VALUE" (the N-th gyro of the IMU file) or "VALUE" (every gyro)
 * into per-gyro values. */
static void per_gyro(const struct imu_desc *d, const char *opt, const char *spec, double *vals,
		     bool *set)
{
	const char *colon = strchr(spec, ':');
	double v = cli_double(SUB, opt, colon ? colon + 1 : spec);
	char g[32];
	int k;

	if (!(v >= 0))
		usage_error(SUB, "%s: value must be >= 0 (0 switches a gyro's dither off)", opt);
	if (!colon) {
		for (k = 0; k < d->n_gyros; k++)
			vals[k] = v, set[k] = true;
		return;
	}
	snprintf(g, sizeof g, "%.*s", (int)(colon - spec < 31 ? colon - spec : 31), spec);
	k = cli_gyro(SUB, opt, g, d->n_gyros, true);
	for (int i = 0; i < d->n_gyros; i++)
		if (k < 0 || i == k)
			vals[i] = v, set[i] = true;
}

/* The identified complex torques of every gyro, or exit naming the file. */
static void drive_identified(const struct imu_desc *d, const char *path, struct imsim_drive *drv,
			     char sha[65])
{
	struct torque_set ts;
	struct dl_err err = DL_ERR_INIT;

	if (torques_load(&ts, path, d->n_gyros, &err))
		die_err(&err);
	for (int g = 0; g < d->n_gyros; g++) {
		drv->torque_Nm[g] = cabs(ts.torque_Nm[g]);
		drv->torque_phase_rad[g] = carg(ts.torque_Nm[g]);
		drv->torque_given[g] = true;
	}
	memcpy(sha, ts.sha256, 65);
}

static void warn_note(void *user, const char *msg)
{
	(void)user;
	warn("%s", msg);
}

static struct sim_args {
	const char *channels, *scenario_out, *torques;
	const char *amp[IMU_MAX_GYROS * 2], *torque[IMU_MAX_GYROS * 2];
	int n_amp, n_torque;
	double duration, noise;
	int64_t seed;
	struct rf_run_info info;
} sim = { .duration = 60, .noise = -1, .seed = 1 };

/* --dither-amplitude, --dither-torque: kept, applied once the IMU is read */
static void add_drive(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct sim_args *sa = value;
	bool amp = !strcmp(opt, "--dither-amplitude");
	int *n = amp ? &sa->n_amp : &sa->n_torque;

	if (*n == IMU_MAX_GYROS * 2)
		usage_error(cmd, "too many %s", opt);
	(amp ? sa->amp : sa->torque)[(*n)++] = arg;
}

const struct po_opt model_simulate_opts[] = {
	PO_STRING_OPT(0, "channels", &sim.channels, "FILE",
		      "channel table: where the accelerometers are (required)"),
	PO_CALL_OPT(0, "dither-amplitude", &sim, "[gN:]ARCSEC", add_drive,
		    "peak dither amplitude of gyro gN, or of every\n"
		    "gyro (repeatable; default 60 arcsec each)"),
	PO_CALL_OPT(0, "dither-torque", &sim, "[gN:]NM", add_drive,
		    "peak drive torque instead (N m); 0 switches a\n"
		    "gyro's dither off (so does an amplitude of 0)"),
	PO_STRING_OPT(0, "torques", &sim.torques, "FILE",
		      "the complex torques `model torque` identified\n"
		      "(JSON), for every gyro, instead of the above"),
	PO_STRING_OPT(0, "scenario-out", &sim.scenario_out, "FILE",
		      "also (or instead of -o) write the tones as a synth\n"
		      "scenario: `ditherlab synth --channels TABLE\n"
		      "--scenario FILE` gives the same data"),
	PO_POSITIVE(0, "duration", &sim.duration, "S", "run length in seconds (default 60)"),
	PO_DOUBLE_ANY(0, "noise", &sim.noise, "RMS", "white noise, m/s^2 RMS (as for synth)"),
	PO_I64_OPT(0, "seed", &sim.seed, "N", 0, INFINITY, "random seed (default 1)"),
	RUNINFO_OPTIONS(sim.info),
	PO_INCLUDE_TABLE(model_common_opts),
	PO_END_OF_TABLE
};

/* The IMU file is argv[0]. */
static void parse_sim_args(struct model_args *a, struct sim_args *sa, int argc, char **argv)
{
	cli_run_info_init(&sa->info);
	if (model_parse(model_simulate_opts, argc, argv) != 1)
		usage_error(SUB, "simulate needs one IMU file");
	if (!a->out && !sa->scenario_out)
		usage_error(SUB, "simulate needs -o RUN.h5 (or --scenario-out FILE)");
	if (!sa->channels)
		usage_error(SUB, "simulate needs --channels TABLE (where the accelerometers are)");
	if (sa->torques && (sa->n_amp || sa->n_torque))
		usage_error(SUB,
			    "--torques gives every gyro's drive: no --dither-amplitude or "
			    "--dither-torque with it");
}

int model_sub_simulate(struct model_args *a, int argc, char **argv)
{
	struct sim_args sa;
	struct imu_desc d;
	struct chantab *t = dl_calloc(1, sizeof(*t));
	struct synth_scenario *sc = dl_calloc(1, sizeof(*sc));
	struct imsim_drive drv;
	struct imsim_report rep;
	struct synth_write_opts wo = { 0 };
	struct provenance prov = { 0 };
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;
	struct synth *s;
	bool set[IMU_MAX_GYROS] = { false };
	char *config, torques_sha[65] = "";

	parse_sim_args(a, &sim, argc, argv);
	sa = sim;
	cli_input(sa.channels);
	cli_input(sa.torques);
	model_claim(a, 1, argv, OF_FILE);
	cli_output(sa.scenario_out, a->force, OF_STREAM);
	model_load(&d, argv[0]);
	if (cht_load(t, sa.channels, &err) < 0)
		die_err(&err);
	imsim_drive_defaults(&drv);
	for (int i = 0; i < sa.n_amp; i++)
		per_gyro(&d, "--dither-amplitude", sa.amp[i], drv.amplitude_arcsec, set);
	for (int i = 0; i < sa.n_torque; i++)
		per_gyro(&d, "--dither-torque", sa.torque[i], drv.torque_Nm, drv.torque_given);
	if (sa.torques)
		drive_identified(&d, sa.torques, &drv, torques_sha);
	imsim_check_gyros(&d, t, warn_note, NULL);
	m = model_build(&d, a);
	scenario_defaults(sc);
	sc->duration_s = sa.duration;
	sc->seed = (uint64_t)sa.seed;
	if (sa.noise >= 0)
		sc->noise_rms = sa.noise;
	if (imsim_tones(m, t, &drv, sc, &rep, &err))
		die("%s: %s", d.path, err.msg);
	s = synth_create(sc, t, &err);
	if (!s)
		die_err(&err);
	if (sa.scenario_out) {
		char header[4096];
		imsim_scenario_header(header, sizeof(header), &d, t);
		if (imsim_write_scenario(sc, t, sa.scenario_out, header, a->force, &err))
			die_err(&err);
	}
	prov.command_line = cli_command_line();
	prov.source_kind = "model";
	prov_add_source(&prov, d.path, d.sha256);
	if (sa.torques)
		prov_add_source(&prov, sa.torques, torques_sha);
	prov.config_text = config = imsim_config_text(&d, t);
	wo.rf_flags = a->force ? RF_CREATE_FORCE : 0;
	wo.progress = cli_progress(a->quiet);
	if (a->out && synth_write_run(s, a->out, &sa.info, &prov, &wo, &err) < 0)
		die_err(&err);
	modeltab_simulate_summary(stdout, &d, &rep);
	if (a->out)
		printf("wrote %s: %lld rows x %d channels at %g S/s\n", a->out,
		       (long long)synth_total_rows(s), t->n_channels, synth_sample_rate(s));
	if (sa.scenario_out)
		printf("wrote %s: %d tones\n", sa.scenario_out, sc->n_tones);
	synth_destroy(s);
	free(config);
	imodel_destroy(m);
	imu_release(&d);
	cht_release(t);
	free(t);
	free(sc);
	return EXIT_OK;
}

/*
 * cmd-model-simulate.c - `ditherlab model simulate IMU --channels TABLE
 * -o RUN.h5`: a synthetic run of the accelerations the IMU model predicts
 * at the channel table's points (sim/imusim.h), and/or the same as a
 * synth scenario.
 */
#include "modelcli.h"
#include "runinfo.h"
#include "../report/modeltab.h"
#include "../sim/imusim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* "G:VALUE" or "VALUE" (every gyro) into per-gyro values. */
static void per_gyro(const struct imu_desc *d, const char *opt, const char *spec,
		     double *vals, bool *set)
{
	const char *colon = strchr(spec, ':');
	double v = cli_double(SUB, opt, colon ? colon + 1 : spec);

	if (!(v >= 0))
		usage_error(SUB, "%s: value must be >= 0 (0 switches a gyro's dither off)", opt);
	for (int g = 0; g < d->n_gyros; g++)
		if (!colon || (strlen(d->gyro[g].name) == (size_t)(colon - spec) &&
			       !strncmp(d->gyro[g].name, spec, (size_t)(colon - spec)))) {
			vals[g] = v;
			set[g] = true;
			if (colon)
				return;
		}
	if (colon)
		usage_error(SUB, "%s: the IMU file has no gyro '%.*s'", opt, (int)(colon - spec), spec);
}

static void warn_note(void *user, const char *msg)
{
	(void)user;
	warn("%s", msg);
}

struct sim_args {
	const char *channels, *scenario_out;
	const char *amp[IMU_MAX_GYROS * 2], *torque[IMU_MAX_GYROS * 2];
	int n_amp, n_torque;
	double duration, noise;
	long long seed;
	struct rf_run_info info;
};

static void parse_sim_args(struct model_args *a, struct sim_args *sa, int argc, char **argv)
{
	static const struct option own[] = {
		{ "channels", required_argument, NULL, O_CHANNELS },
		{ "dither-amplitude", required_argument, NULL, O_AMP },
		{ "dither-torque", required_argument, NULL, O_TORQUE },
		{ "duration", required_argument, NULL, O_DURATION },
		{ "noise", required_argument, NULL, O_NOISE },
		{ "seed", required_argument, NULL, O_SEED },
		{ "scenario-out", required_argument, NULL, O_SCEN },
		CLI_RUN_INFO_OPTIONS,
	};
	struct option opts[32];
	int c;

	model_make_opts(opts, own, (int)(sizeof(own) / sizeof(own[0])));
	sa->duration = 60, sa->noise = -1, sa->seed = 1;
	cli_run_info_init(&sa->info);
	while ((c = getopt_long(argc, argv, "o:q", opts, NULL)) != -1) {
		if (model_common_opt(a, c) || cli_run_info_option(SUB, c, optarg, &sa->info))
			continue;
		switch (c) {
		case O_CHANNELS: sa->channels = optarg; break;
		case O_AMP:
			if (sa->n_amp == IMU_MAX_GYROS * 2)
				usage_error(SUB, "too many --dither-amplitude");
			sa->amp[sa->n_amp++] = optarg;
			break;
		case O_TORQUE:
			if (sa->n_torque == IMU_MAX_GYROS * 2)
				usage_error(SUB, "too many --dither-torque");
			sa->torque[sa->n_torque++] = optarg;
			break;
		case O_DURATION: sa->duration = cli_double(SUB, "--duration", optarg); break;
		case O_NOISE: sa->noise = cli_double(SUB, "--noise", optarg); break;
		case O_SEED: sa->seed = cli_int(SUB, "--seed", optarg); break;
		case O_SCEN: sa->scenario_out = optarg; break;
		default: usage_error(SUB, "simulate: unknown option");
		}
	}
	if (optind != argc - 1)
		usage_error(SUB, "simulate needs one IMU file");
	if (!a->out && !sa->scenario_out)
		usage_error(SUB, "simulate needs -o RUN.h5 (or --scenario-out FILE)");
	if (!sa->channels)
		usage_error(SUB, "simulate needs --channels TABLE (where the accelerometers are)");
	if (!(sa->duration > 0) || sa->seed < 0)
		usage_error(SUB, "--duration must be > 0 and --seed >= 0");
}

int model_sub_simulate(struct model_args *a, int argc, char **argv)
{
	struct sim_args sa = { 0 };
	struct imu_desc d;
	struct chantab *t = dl_calloc(1, sizeof(*t));
	struct synth_scenario *sc = dl_calloc(1, sizeof(*sc));
	struct imsim_drive drv;
	struct imsim_report rep;
	struct synth_write_opts wo = { 0 };
	struct rf_provenance prov = { 0 };
	struct dl_err err = DL_ERR_INIT;
	struct imodel *m;
	struct synth *s;
	bool set[IMU_MAX_GYROS] = { false };
	char *config;

	parse_sim_args(a, &sa, argc, argv);
	cli_input(sa.channels);
	model_claim(a, argc, argv, OF_FILE);
	cli_output(sa.scenario_out, a->force, OF_STREAM);
	model_load(&d, argv[optind]);
	if (cht_load(t, sa.channels, &err) < 0)
		die_err(&err);
	imsim_drive_defaults(&drv);
	for (int i = 0; i < sa.n_amp; i++)
		per_gyro(&d, "--dither-amplitude", sa.amp[i], drv.amplitude_arcsec, set);
	for (int i = 0; i < sa.n_torque; i++)
		per_gyro(&d, "--dither-torque", sa.torque[i], drv.torque_Nm, drv.torque_given);
	imsim_check_gyros(&d, t, warn_note, NULL);
	m = model_build(&d, a);
	synth_scenario_defaults(sc);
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
	prov.source_file = d.path;
	prov.source_sha256 = d.sha256;
	prov.config_text = config = imsim_config_text(&d, t);
	wo.rf_flags = a->force ? RF_CREATE_FORCE : 0;
	wo.quiet = a->quiet;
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


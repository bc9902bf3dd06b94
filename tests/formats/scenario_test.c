/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * scenario_test.c - the scenario reader (formats/scenario.h): the --tone
 * and --gap specs, a scenario file's keys on top of the defaults, and
 * errors that name the file's line.
 */
#include "../test.h"
#include "../../formats/scenario.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Two triaxial points and one gyro. */
static int table(struct chantab *t)
{
	static const char text[] =
		"[daq]\nsample_rate_Hz = 1000\nrlg_rate_Hz = 1\nfull_scale_V = 1.0\n"
		"sensitivity_mV_per_g = 10.0\n[point 1]\nposition_mm = 0, 0, 0\n"
		"[point 2]\nposition_mm = 1, 0, 0\n"
		"[gyro 1]\naxis = z\ndither_Hz = 600\nscale_arcsec_per_count = 0.001\n";
	struct dl_err err = DL_ERR_INIT;

	memset(t, 0, sizeof(*t));
	return cht_parse(t, text, strlen(text), "t.channels", &err);
}

/* Writes text to the scratch scenario file; returns its path. */
static const char *scenario_file(const char *text)
{
	const char *path = test_path("t.scenario");
	FILE *f = fopen(path, "w");

	fputs(text, f);
	fclose(f);
	return path;
}

TEST(bad_specs)
{
	struct chantab t;
	struct synth_tone tone;
	struct synth_gap gap;
	struct dl_err err = DL_ERR_INIT;

	ASSERT(table(&t) == 0);
	ASSERT(scenario_parse_tone(&tone, &t, "9x:100:1", &err) < 0);
	ASSERT(strstr(err.msg, "no channel '9x'"));
	ASSERT(scenario_parse_tone(&tone, &t, "1x:abc:1", &err) < 0);
	ASSERT(scenario_parse_tone(&tone, &t, "1x:100", &err) < 0);
	ASSERT(scenario_parse_gap(&gap, &t, "3:1:1", &err) < 0);
	ASSERT(scenario_parse_gap(&gap, &t, "g2:1:1", &err) < 0);
	ASSERT(scenario_parse_gap(&gap, &t, "1:1:0", &err) < 0);
	cht_release(&t);
}

TEST(specs)
{
	struct chantab t;
	struct synth_tone tone;
	struct synth_gap gap;
	struct dl_err err = DL_ERR_INIT;

	ASSERT(table(&t) == 0);
	ASSERT_MSG(scenario_parse_tone(&tone, &t, "2y:123.5:0.75:90:0.1:0.02", &err) == 0, "%s",
		   err.msg);
	ASSERT_INT(tone.channel, 4);
	ASSERT_NEAR(tone.freq_Hz, 123.5, 0);
	ASSERT_NEAR(tone.amplitude, 0.75, 0);
	ASSERT_NEAR(tone.phase_rad, M_PI / 2, 1e-15);
	ASSERT_INT(tone.n_harmonics, 2);
	ASSERT_NEAR(tone.harmonic[1], 0.02, 0);
	ASSERT(scenario_parse_tone(&tone, &t, "all:10:1", &err) == 0 && tone.channel == -1);
	ASSERT(scenario_parse_gap(&gap, &t, "g1:10:5", &err) == 0);
	ASSERT_INT(gap.group, RF_GROUP_GYRO_BASE);
	ASSERT(scenario_parse_gap(&gap, &t, "2:0:0.5", &err) == 0 && gap.group == 2);
	cht_release(&t);
}

TEST(file_on_top_of_defaults)
{
	struct chantab t;
	struct synth_scenario *sc = calloc(1, sizeof(*sc));
	struct dl_err err = DL_ERR_INIT;
	const char *path;

	ASSERT(table(&t) == 0);
	scenario_defaults(sc);
	ASSERT_NEAR(sc->gyro[1].bias_deg_h, 0.11, 0);
	path = scenario_file(
		"[run]\nduration_s = 5\nseed = 7\n\n[tone a]\nchannel = 1z\n"
		"freq_Hz = 50\namplitude = 2\nharmonics = 0.5, 0.25\n\n"
		"[gyro 1]\narw_deg_rt_h = 0.01\n\n[gap g]\ngroup = g1\nstart_s = 1\nlength_s = 2\n");
	ASSERT_MSG(scenario_load(sc, &t, path, &err) == 0, "%s", err.msg);
	ASSERT_NEAR(sc->duration_s, 5, 0);
	ASSERT(sc->seed == 7);
	ASSERT_INT(sc->n_tones, 1);
	ASSERT_INT(sc->tone[0].channel, 2);
	ASSERT_INT(sc->tone[0].line, 7);
	ASSERT_INT(sc->tone[0].n_harmonics, 2);
	ASSERT_NEAR(sc->gyro[0].arw_deg_rt_h, 0.01, 0);
	ASSERT_NEAR(sc->gyro[0].bias_deg_h, 0.075, 0);
	ASSERT_INT(sc->n_gaps, 1);
	ASSERT_INT(sc->gap[0].group, RF_GROUP_GYRO_BASE);
	ASSERT_NEAR(sc->gap[0].length_s, 2, 0);
	free(sc);
	cht_release(&t);
}

TEST(file_errors_name_lines)
{
	struct chantab t;
	struct synth_scenario *sc = calloc(1, sizeof(*sc));
	struct dl_err err = DL_ERR_INIT;
	const char *path;

	ASSERT(table(&t) == 0);
	scenario_defaults(sc);
	path = scenario_file("[run]\nduration_s = 1\n\n[tone x]\namplitude = 1\n");
	ASSERT(scenario_load(sc, &t, path, &err) < 0);
	ASSERT_MSG(strstr(err.msg, "t.scenario:4: [tone x] has no freq_Hz"), "%s", err.msg);
	scenario_defaults(sc);
	path = scenario_file("[run]\nlatitude_deg = 91\n");
	ASSERT(scenario_load(sc, &t, path, &err) < 0);
	ASSERT_MSG(strstr(err.msg, "t.scenario:2: [run] latitude_deg = 91 is out of range"), "%s",
		   err.msg);
	scenario_defaults(sc);
	path = scenario_file("[bogus]\nx = 1\n");
	ASSERT(scenario_load(sc, &t, path, &err) < 0);
	ASSERT_MSG(strstr(err.msg, "unknown section [bogus]"), "%s", err.msg);
	free(sc);
	cht_release(&t);
}

/* The gyro error terms: the file's keys and --gyro's short names reach
 * the same fields; a sign only where a term has one. */
TEST(gyro_terms_by_key_and_by_short_name)
{
	struct chantab t;
	struct synth_scenario *sc = calloc(1, sizeof(*sc));
	struct dl_err err = DL_ERR_INIT;
	const char *path;

	ASSERT(table(&t) == 0);
	scenario_defaults(sc);
	path = scenario_file(
		"[gyro 1]\nbias_deg_h = -0.5\narw_deg_rt_h = 0.01\n"
		"bias_instability_deg_h = 0.002\nrrw_deg_h_rt_h = 0.003\n"
		"ramp_deg_h_h = -0.004\nquantization_arcsec = 0.005\n");
	ASSERT_MSG(scenario_load(sc, &t, path, &err) == 0, "%s", err.msg);
	ASSERT(sc->gyro[0].bias_deg_h == -0.5 && sc->gyro[0].arw_deg_rt_h == 0.01);
	ASSERT(sc->gyro[0].bias_instability_deg_h == 0.002 && sc->gyro[0].rrw_deg_h_rt_h == 0.003);
	ASSERT(sc->gyro[0].ramp_deg_h_h == -0.004 && sc->gyro[0].quantization_arcsec == 0.005);
	scenario_defaults(sc);
	ASSERT_MSG(scenario_parse_gyro(
			   sc, 1, "g1:bias=-0.5,arw=0.01,bi=0.002,rrw=0.003,ramp=-0.004,q=0.005",
			   &err) == 0,
		   "%s", err.msg);
	ASSERT(sc->gyro[0].bias_deg_h == -0.5 && sc->gyro[0].arw_deg_rt_h == 0.01);
	ASSERT(sc->gyro[0].bias_instability_deg_h == 0.002 && sc->gyro[0].rrw_deg_h_rt_h == 0.003);
	ASSERT(sc->gyro[0].ramp_deg_h_h == -0.004 && sc->gyro[0].quantization_arcsec == 0.005);
	ASSERT(scenario_parse_gyro(sc, 3, "ALL:arw=0.2", &err) == 0);
	ASSERT(sc->gyro[0].arw_deg_rt_h == 0.2 && sc->gyro[2].arw_deg_rt_h == 0.2);
	free(sc);
	cht_release(&t);
}

TEST(gyro_spec_errors)
{
	struct synth_scenario *sc = calloc(1, sizeof(*sc));
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	const char *path;

	scenario_defaults(sc);
	ASSERT_INT(scenario_parse_gyro(sc, 3, "arw=1", &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "expected G:TERM=VALUE"), "%s", err.msg);
	ASSERT_INT(scenario_parse_gyro(sc, 3, "g4:arw=1", &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "no gyro 'g4' (there are 3)"), "%s", err.msg);
	ASSERT_INT(scenario_parse_gyro(sc, 3, "x:arw=1", &err), DL_EINVAL);
	/* a bare number was the old spelling: the one selector is gN */
	ASSERT_INT(scenario_parse_gyro(sc, 3, "1:arw=1", &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "'1' is not a gyro: name it g1"), "%s", err.msg);
	ASSERT_INT(scenario_parse_gyro(sc, 3, "g1:arw", &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "'arw' is not TERM=VALUE"), "%s", err.msg);
	ASSERT_INT(scenario_parse_gyro(sc, 3, "g1:arw=abc", &err), DL_EINVAL);
	ASSERT_INT(scenario_parse_gyro(sc, 3, "g1:noise=1", &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "unknown term 'noise' (bias, arw, bi, rrw, ramp, q)"), "%s",
		   err.msg);
	ASSERT_INT(scenario_parse_gyro(sc, 3, "g1:arw=-1", &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, "arw must not be negative"), "%s", err.msg);
	/* the file refuses the same */
	ASSERT(table(&t) == 0);
	path = scenario_file("[gyro 1]\nrrw_deg_h_rt_h = -1\n");
	ASSERT(scenario_load(sc, &t, path, &err) < 0);
	ASSERT_MSG(
		strstr(err.msg,
		       "t.scenario:2: [gyro 1] rrw_deg_h_rt_h = -1: unknown key or value out of range"),
		"%s", err.msg);
	path = scenario_file("[gyro 1]\narw = 1\n");
	ASSERT(scenario_load(sc, &t, path, &err) < 0);
	free(sc);
	cht_release(&t);
}

TEST(config_text_holds_both_inputs)
{
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	const char *path;
	char *s;

	ASSERT(table(&t) == 0);
	s = scenario_config_text("t.channels", &t, NULL, &err);
	ASSERT(s && !strncmp(s, "; channel table t.channels\n[daq]\n", 33));
	ASSERT(!strstr(s, "; scenario"));
	free(s);
	path = scenario_file("[run]\nseed = 3\n");
	s = scenario_config_text("t.channels", &t, path, &err);
	ASSERT(s && strstr(s, "scale_arcsec_per_count = 0.001\n\n; scenario "));
	ASSERT(strstr(s, "t.scenario\n[run]\nseed = 3\n"));
	free(s);
	ASSERT(!scenario_config_text("t.channels", &t, test_path("none.scenario"), &err));
	ASSERT(err.code < 0);
	cht_release(&t);
}

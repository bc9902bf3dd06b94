/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * peaks_test.c - the paper's Table 9 from a synthetic before/after pair.
 *
 * Two run files are written through the run-file writer with the paper's
 * channel table (testdata/paper-imu.channels): on every measuring axis the
 * coupled component (x 570.37, y 490.13, z 669.81 Hz - off-bin) has the
 * amplitude of Table 9's "before" or "after" column, plus the two
 * same-direction components and a little noise.  The spectra are computed
 * from the files (streamed, two threads) and the coupled-peak table must
 * give back Table 9: amplitudes to 3 decimals, reduction ratios to 0.1
 * percentage point, and its summary (24 attenuated, 20 by more than 50%,
 * 93.4% at most).
 *
 * One printed ratio of Table 9 does not follow from its own amplitudes:
 * point 1 Z-axis, 0.846 -> 0.338 m/s^2 is a 60.0 % reduction, the paper
 * prints 54.1 % (which 0.846 -> 0.388 would give; a misprint in one of the
 * two).  The test checks every ratio against (before - after) / before of
 * the printed amplitudes, and the printed ratio for the other 23 rows; the
 * summary is the same either way (60.0 and 54.1 are both above 50 %).
 */
#include "../test.h"
#include "../../analyze/peaks.h"
#include "../../analyze/specrun.h"
#include "../../formats/provenance.h"
#include "../../common/rng.h"

#include <stdlib.h>

/* Table 9, point 1 X,Y,Z ... point 8 X,Y,Z. */
static const double before9[24] = { 1.976, 0.623, 0.846, 0.201, 0.305, 0.704, 0.631, 0.754,
				    0.451, 0.655, 0.189, 0.594, 0.571, 5.631, 0.455, 0.268,
				    0.539, 0.318, 1.034, 0.463, 2.069, 1.455, 0.433, 1.839 };
static const double after9[24] = { 0.208, 0.041, 0.338, 0.175, 0.104, 0.326, 0.354, 0.223,
				   0.139, 0.318, 0.047, 0.240, 0.168, 2.702, 0.254, 0.058,
				   0.140, 0.208, 0.166, 0.101, 0.649, 0.176, 0.111, 0.507 };
static const double ratio9[24] = { 89.5, 93.4, 54.1, 12.9, 65.9, 53.7, 43.9, 70.4,
				   69.2, 51.5, 75.1, 59.6, 70.6, 52.0, 44.2, 78.4,
				   74.0, 34.6, 83.9, 78.2, 68.6, 87.9, 74.4, 72.4 };

/* Actual dither frequencies of gyros 1..3 (490, 570, 670 nominal). */
static const double dither[3] = { 490.13, 570.37, 669.81 };

static double tone_freq(const struct chantab *t, int ch, int g)
{
	(void)t;
	(void)ch;
	return dither[g];
}

/* Writes a 30 s run whose coupled amplitudes are amp[24]. */
static int write_run(const char *path, const struct chantab *t, const double *amp, uint64_t seed)
{
	struct rf_run_info info = { .temperature_C = NAN };
	struct provenance prov = { .command_line = "peaks_test", .source_kind = "synth" };
	struct dl_err err = DL_ERR_INIT;
	struct rf_writer *w = rf_create(path, t, &info, &prov, RF_CREATE_FORCE, &err);
	size_t rows = 30 * 2048, B = 2048, nc = (size_t)t->n_channels;
	int32_t *buf = malloc(B * nc * sizeof(int32_t));
	struct rng r;

	if (!w)
		return -1;
	rng_seed(&r, seed);
	for (size_t r0 = 0; r0 < rows; r0 += B) {
		for (size_t i = 0; i < B; i++) {
			double time = (double)(r0 + i) / 2048.0;
			for (size_t c = 0; c < nc; c++) {
				const struct cht_channel *ch = &t->ch[c];
				int cg = cht_gyro_on_axis(t, ch->axis);
				double v = 1e-4 * rng_gauss(&r);
				for (int g = 0; g < t->n_gyros; g++) {
					double a = g == cg ? amp[c] : 0.8 + 0.1 * g;
					v += a * sin(2 * M_PI * tone_freq(t, (int)c, g) * time +
						     0.1 * (double)c + g);
				}
				buf[i * nc + c] = (int32_t)lrint((v - ch->offset) / ch->conversion);
			}
		}
		if (rf_append_accel(w, buf, B, &err))
			return -1;
	}
	free(buf);
	return rf_close(w, &err);
}

static int spectra_of(const char *path, struct specfile *s)
{
	struct dl_err err = DL_ERR_INIT;
	struct rf_reader *r = rf_open(path, 0, &err);
	struct specrun_opts o;
	int rc;

	if (!r)
		return -1;
	specrun_opts_defaults(&o);
	o.block_rows = 10000; /* not a multiple of the hop: tests streaming */
	rc = specrun_compute(r, path, &o, s, NULL, &err);
	if (rc)
		printf("# %s\n", err.msg);
	rf_close_reader(r);
	return rc;
}

TEST(table9_from_synthetic_before_after_pair)
{
	char path[4096];
	struct chantab t;
	struct dl_err err = DL_ERR_INIT;
	struct specfile b, a;
	struct pk_options o;
	struct pk_table tab;
	double worst_a = 0, worst_r = 0;

	memset(&t, 0, sizeof(t));
	snprintf(path, sizeof(path), "%s/testdata/paper-imu.channels", test_srcdir());
	ASSERT(cht_load(&t, path, &err) == 0);
	ASSERT_INT(t.n_channels, 24);
	ASSERT(write_run(test_path("before.h5"), &t, before9, 1) == 0);
	ASSERT(write_run(test_path("after.h5"), &t, after9, 2) == 0);
	ASSERT(spectra_of(test_path("before.h5"), &b) == 0);
	ASSERT(spectra_of(test_path("after.h5"), &a) == 0);
	pk_options_defaults(&o);
	ASSERT(pk_table_build(&b, &a, &o, &tab, &err) == 0);
	ASSERT_INT(tab.n_coupled, 24);
	ASSERT_INT(tab.n_rows, 72);
	for (int i = 0; i < 24; i++) {
		const struct pk_row *r = &tab.rows[i];
		char axis = "xyz"[i % 3];
		double nominal = axis == 'x' ? 570 : axis == 'y' ? 490 : 670;
		ASSERT(r->coupled && r->point == i / 3 + 1 && r->axis == axis);
		ASSERT_NEAR(r->nominal_Hz, nominal, 0);
		ASSERT_NEAR(r->before.freq_Hz,
			    dither[nominal == 490   ? 0
				   : nominal == 570 ? 1
						    : 2],
			    0.02);
		ASSERT_NEAR(round(r->before.amplitude * 1000), before9[i] * 1000, 1e-6);
		ASSERT_NEAR(round(r->after.amplitude * 1000), after9[i] * 1000, 1e-6);
		ASSERT_NEAR(round(r->reduction * 1000) / 10,
			    round(1000 * (1 - after9[i] / before9[i])) / 10, 1e-9);
		if (i != 2) /* point 1 Z: see the note at the top */
			ASSERT_NEAR(round(r->reduction * 1000) / 10, ratio9[i], 1e-9);
		worst_a = fmax(worst_a, fabs(r->before.amplitude / before9[i] - 1));
		worst_a = fmax(worst_a, fabs(r->after.amplitude / after9[i] - 1));
		worst_r = fmax(worst_r,
			       fabs(100 * r->reduction - 100 * (1 - after9[i] / before9[i])));
	}
	printf("# worst amplitude error %.2e relative, worst ratio error %.2e percentage points\n",
	       worst_a, worst_r);
	/* same-direction rows: the 0.8 / 0.9 / 1.0 m/s^2 components */
	for (int i = 24; i < 72; i++) {
		const struct pk_row *r = &tab.rows[i];
		int g = r->nominal_Hz == 490 ? 0 : r->nominal_Hz == 570 ? 1 : 2;
		ASSERT(!r->coupled);
		ASSERT_NEAR(r->before.amplitude, 0.8 + 0.1 * g, 1e-4);
	}
	ASSERT_INT(tab.n_attenuated, 24);
	ASSERT_INT(tab.n_over_half, 20);
	ASSERT_NEAR(round(tab.max_reduction * 1000) / 10, 93.4, 1e-9);
	ASSERT_INT(tab.rows[tab.max_row].point, 1);
	ASSERT(tab.rows[tab.max_row].axis == 'y');
	ASSERT_INT(b.ch[0].n_averages, 29);
	{
		FILE *f = fopen(test_path("t9.md"), "w");
		char buf[65536];
		size_t n;
		ASSERT(pk_table_write(f, &tab, PK_FMT_MD, NULL) == 0);
		fclose(f);
		f = fopen(test_path("t9.md"), "r");
		n = fread(buf, 1, sizeof(buf) - 1, f);
		fclose(f);
		buf[n] = 0;
		ASSERT(strstr(buf, "| 1 | Y-axis | 490 | 490.13 | 0.623 | 0.041 | 93.4% |"));
		ASSERT(strstr(buf, "| 4 | Z-axis | 670 | 669.81 | 0.594 | 0.240 | 59.6% |"));
		ASSERT(strstr(buf, "| 5 | Y-axis | 490 | 490.13 | 5.631 | 2.702 | 52.0% |"));
		ASSERT(strstr(
			buf,
			"24 of 24 groups attenuated; 20 of 24 attenuated by more than 50%; largest attenuation 93.4% (point 1 Y-axis"));
	}
	pk_table_release(&tab);
	spf_release(&b);
	spf_release(&a);
	cht_release(&t);
}

TEST(spectrum_file_round_trip)
{
	struct specfile s, r;
	struct dl_err err = DL_ERR_INIT;

	spf_init(&s, 2, 5, true);
	s.sample_rate_Hz = 2048;
	s.resolution_Hz = 0.5;
	s.segment_length = 4096;
	dl_strlcpy(s.window, "flattop", sizeof(s.window));
	s.n_gyros = 1;
	s.gyro[0] = (struct spf_gyro){ "g1", 'y', 490 };
	for (int c = 0; c < 2; c++) {
		s.ch[c] = (struct spf_channel){ c + 3, 2, "xy"[c], "", 17, 1 };
		snprintf(s.ch[c].name, sizeof(s.ch[c].name), "2%c", "xy"[c]);
		for (int k = 0; k < 5; k++)
			s.peak[c * 5 + k] = c + k * 0.25;
	}
	dl_strlcpy(s.command_line, "test cmd", sizeof(s.command_line));
	ASSERT(spf_write(test_path("s.h5"), &s, false, &err) == 0);
	ASSERT(spf_write(test_path("s.h5"), &s, false, &err) == DL_EEXIST);
	ASSERT(spf_probe(test_path("s.h5")));
	ASSERT(spf_read(test_path("s.h5"), &r, &err) == 0);
	ASSERT_INT(r.n_channels, 2);
	ASSERT_INT(r.n_lines, 5);
	ASSERT_STR(r.window, "flattop");
	ASSERT_STR(r.ch[1].name, "2y");
	ASSERT(r.ch[1].axis == 'y' && r.ch[1].index == 4);
	ASSERT_INT(r.ch[1].n_averages, 17);
	ASSERT(r.asd != NULL);
	ASSERT_NEAR(r.peak[9], 2.0, 0);
	ASSERT_NEAR(r.gyro[0].dither_Hz, 490, 0);
	ASSERT_STR(r.command_line, "test cmd");
	spf_release(&r);
	spf_release(&s);
	/* a run file or garbage is refused with the file named */
	FILE *f = fopen(test_path("junk.h5"), "w");
	fputs("not hdf5", f);
	fclose(f);
	ASSERT(!spf_probe(test_path("junk.h5")));
	ASSERT(spf_read(test_path("junk.h5"), &r, &err) == DL_EINVAL);
	ASSERT(strstr(err.msg, "junk.h5"));
	spf_release(&r);
}

TEST(coupled_override_and_bad_spec)
{
	struct pk_options o;
	struct dl_err err = DL_ERR_INIT;

	pk_options_defaults(&o);
	ASSERT(pk_parse_coupled(&o, "x=571,z=672.5", &err) == 0);
	ASSERT_NEAR(o.coupled_Hz[0], 571, 0);
	ASSERT_NEAR(o.coupled_Hz[1], 0, 0);
	ASSERT_NEAR(o.coupled_Hz[2], 672.5, 0);
	ASSERT(pk_parse_coupled(&o, "q=5", &err) == DL_EINVAL);
	ASSERT(pk_parse_coupled(&o, "x=abc", &err) == DL_EINVAL);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runtext.c - a run file described for a person (report/runtext.h), as
 * `ditherlab info` prints it.
 */
#include "runtext.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void print_duration(FILE *f, double s)
{
	int h = (int)(s / 3600), m = (int)(fmod(s, 3600) / 60);
	if (h)
		fprintf(f, "%dh%02dm%06.3fs", h, m, fmod(s, 60));
	else if (m)
		fprintf(f, "%dm%06.3fs", m, fmod(s, 60));
	else
		fprintf(f, "%.3fs", s);
}

/* A file not closed cleanly: still being written, or left by a writer
 * that died, and then what to do with it. */
static void print_open_state(FILE *f, const struct rf_meta *m, const char *path)
{
	int pid = m->closed_cleanly ? 0 : rf_writer_pid(path);
	if (m->closed_cleanly)
		fputc('\n', f);
	else if (pid)
		fprintf(f, "  ** not closed: still writing (process %d) **\n", pid);
	else
		fprintf(f,
			"  ** not closed: its writer crashed or was killed **\n"
			"  after a crash: ditherlab reads and validates it as it is (all up to\n"
			"              its last flush); before other HDF5 tools open it, run\n"
			"              h5clear -s --increment=0 %s\n",
			path);
}

/* A log whose last line has no newline was cut (its writer was killed):
 * that line is counted malformed when the log is imported. */
static void print_log_end(FILE *f, const char *what, const char *log)
{
	FILE *lf = log[0] ? fopen(log, "rb") : NULL;
	int c = EOF;
	if (lf && fseek(lf, -1, SEEK_END) == 0)
		c = fgetc(lf);
	if (lf)
		fclose(lf);
	if (c != EOF && c != '\n')
		fprintf(f,
			"  %-11s %s ends mid-line: its last line was cut (writer killed); an\n"
			"              import counts that line as malformed\n",
			what, log);
}

static void print_header(FILE *f, const struct rf_meta *m, const char *path)
{
	const struct rf_run_info *ri = &m->run;

	fprintf(f, "%s: ditherlab run file v%d (written by ditherlab %s)", path, m->format_version,
		m->ditherlab_version);
	print_open_state(f, m, path);
	if (ri->label[0] || ri->imu_serial[0] || ri->test_number[0])
		fprintf(f, "  run:        label '%s', IMU %s, test %s\n", ri->label,
			ri->imu_serial[0] ? ri->imu_serial : "-",
			ri->test_number[0] ? ri->test_number : "-");
	if (ri->operator_name[0] || ri->location[0] || !isnan(ri->temperature_C)) {
		fprintf(f, "  by:         %s at %s", ri->operator_name[0] ? ri->operator_name : "-",
			ri->location[0] ? ri->location : "-");
		if (!isnan(ri->temperature_C))
			fprintf(f, ", %.1f degC", ri->temperature_C);
		fputc('\n', f);
	}
	if (ri->description[0])
		fprintf(f, "  notes:      %s\n", ri->description);
	fprintf(f, "  start:      %s\n", m->start_iso);
	fprintf(f, "  duration:   ");
	print_duration(f, (double)m->n_rows / m->sample_rate_Hz);
	fprintf(f, " (%lld samples per channel at %g S/s)\n", (long long)m->n_rows,
		m->sample_rate_Hz);
	fprintf(f, "  source:     %s%s%s\n", m->source_kind, m->source_file[0] ? " " : "",
		m->source_file);
	if (m->raw_log[0])
		fprintf(f, "  raw log:    %s\n", m->raw_log);
	print_log_end(f, "raw log:", m->raw_log);
	if (!strcmp(m->source_kind, "candump"))
		print_log_end(f, "source:", m->source_file);
}

static void print_channels(FILE *f, const struct chantab *t, bool all)
{
	fprintf(f, "  channels:   %d accelerometer (%d triaxial points), %d gyros\n", t->n_channels,
		t->n_points, t->n_gyros);
	for (int g = 0; g < t->n_gyros; g++)
		fprintf(f, "    gyro %d:   axis %c, dither %g Hz, %g arcsec/count, serial %s\n",
			g + 1, t->gyro[g].axis, t->gyro[g].dither_Hz,
			t->gyro[g].scale_arcsec_per_count,
			t->gyro[g].serial[0] ? t->gyro[g].serial : "-");
	if (!all)
		return;
	fprintf(f, "    %-4s %-5s %-4s %-10s %-10s %-14s %-20s %s\n", "ch", "name", "sign", "mV/g",
		"FS (V)", "m/s^2/count", "position (mm)", "signal");
	for (int i = 0; i < t->n_channels; i++) {
		const struct cht_channel *c = &t->ch[i];
		fprintf(f, "    %-4d %-5s %+-4d %-10g %-10g %-14.6e %6.1f %6.1f %6.1f  %s\n", i + 1,
			c->name, c->sign, c->sensitivity_mV_per_g, c->full_scale_V, c->conversion,
			c->position_mm[0], c->position_mm[1], c->position_mm[2], c->signal);
	}
}

static void print_completeness(FILE *f, struct rf_reader *r, const struct chantab *t)
{
	double worst = 1.0;
	int worst_group = 0;

	for (int p = 1; p <= t->n_points; p++) {
		double c = rf_completeness(r, p);
		if (c < worst) {
			worst = c;
			worst_group = p;
		}
	}
	fprintf(f, "  complete:   accelerometers %.4f%%", 100 * worst);
	if (worst_group)
		fprintf(f, " (worst: point %d)", worst_group);
	if (t->n_gyros) {
		fprintf(f, ", gyros");
		for (int g = 0; g < t->n_gyros; g++)
			fprintf(f, " %.4f%%", 100 * rf_completeness(r, RF_GROUP_GYRO_BASE + g));
	}
	fputc('\n', f);
}

/* events listed; the rest are counted (a file may hold millions) */
#define INFO_MAX_EVENTS 50

static int print_gaps(FILE *f, struct rf_reader *r, const struct rf_meta *m, struct dl_err *err)
{
	const struct rf_gap *gaps;
	int ng = rf_gaps(r, &gaps, err);
	char name[32];

	if (ng < 0)
		return ng;
	fprintf(f, "  gyro data:  %lld seconds", (long long)m->n_rlg_seconds);
	if (m->n_rlg_seconds)
		fprintf(f, " (DAQ seconds %lld..%lld)", (long long)m->rlg_first_second,
			(long long)(m->rlg_first_second + m->n_rlg_seconds - 1));
	fprintf(f, "\n  gaps:       %d\n", ng);
	for (int i = 0; i < ng && i < 20; i++) {
		bool gyro = gaps[i].group >= RF_GROUP_GYRO_BASE;
		double rate = gyro ? m->rlg_rate_Hz : m->sample_rate_Hz;
		rf_group_name(gaps[i].group, name, sizeof(name));
		fprintf(f, "    %-9s %lld %s missing from %.3f s (index %lld)\n", name,
			(long long)gaps[i].count, gyro ? "seconds" : "samples",
			(double)gaps[i].first / rate, (long long)gaps[i].first);
	}
	if (ng > 20)
		fprintf(f, "    ... %d more\n", ng - 20);
	return 0;
}

static int print_quality(FILE *f, struct rf_reader *r, const struct rf_meta *m, struct dl_err *err)
{
	const struct rf_event *ev;
	const struct rf_reject *rej;
	uint64_t fc[RF_FRAMES_NCAUSES], total = 0;
	int64_t ne;
	int nr, rc;

	if ((rc = print_gaps(f, r, m, err)) || (rc = rf_frame_counts(r, fc, err)))
		return rc;
	for (int c = 0; c < RF_FRAMES_NCAUSES; c++)
		total += fc[c];
	if (total) {
		fprintf(f, "  frames:    ");
		for (int c = 0; c < RF_FRAMES_NCAUSES; c++)
			if (fc[c])
				fprintf(f, " %s %llu", rf_frame_cause_names[c],
					(unsigned long long)fc[c]);
		fputc('\n', f);
	}
	if ((nr = rf_rejects(r, &rej, err)) < 0)
		return nr;
	for (int i = 0; i < nr; i++)
		fprintf(f, "    rejected record %lld (%s): %s\n", (long long)rej[i].record,
			rej[i].cause, rej[i].text);
	if ((ne = rf_events(r, INFO_MAX_EVENTS, &ev, err)) < 0)
		return (int)ne;
	fprintf(f, "  events:     %lld\n", (long long)ne);
	for (int64_t i = 0; i < ne && i < INFO_MAX_EVENTS; i++)
		fprintf(f, "    %10.3f s  %-10s %s\n", ev[i].time_s, ev[i].kind, ev[i].text);
	if (ne > INFO_MAX_EVENTS)
		fprintf(f, "    ... %lld more\n", (long long)(ne - INFO_MAX_EVENTS));
	return 0;
}

int runtext_print(FILE *f, struct rf_reader *r, const char *path, bool all_channels,
		  struct dl_err *err)
{
	int rc;

	print_header(f, rf_meta(r), path);
	print_channels(f, rf_chantab(r), all_channels);
	print_completeness(f, r, rf_chantab(r));
	rc = print_quality(f, r, rf_meta(r), err);
	if (!rc && ferror(f)) {
		err->msg[0] = 0; /* the stream's error, for its owner to name */
		rc = DL_EIO;
	}
	return rc;
}

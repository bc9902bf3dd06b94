/*
 * cmd-info.c - `ditherlab info RUN.h5`: the human summary of a run file:
 * what, when, how long, which channels, how complete, what went wrong.
 */
#include "cli.h"
#include "commands.h"
#include "parseopt.h"
#include "../formats/runfile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool list_channels;

static const struct po_opt options[] = {
	PO_HEAD("options:"),
	PO_FLAG_OPT(0, "list-channels", &list_channels,
		    "list every channel with its conversion"),
	PO_RENAMED_OPT("channels", "--list-channels (--channels is the channel-table file)"),
	PO_END_OF_TABLE
};

const struct cmd_help cmd_info_help = {
	"usage: ditherlab info [--list-channels] RUN.h5...\n",
	"Summarises a run file: metadata, duration, rates, channels and gyros,\n"
	"completeness per channel group, gaps, frame counts, events and where\n"
	"the data came from.\n",
	options,
	"example:\n"
	"    ditherlab info before.h5\n",
	NULL,   /* no sub-commands */
};

static void print_duration(double s)
{
	int h = (int)(s / 3600), m = (int)(fmod(s, 3600) / 60);
	if (h)
		printf("%dh%02dm%06.3fs", h, m, fmod(s, 60));
	else if (m)
		printf("%dm%06.3fs", m, fmod(s, 60));
	else
		printf("%.3fs", s);
}

/* A file not closed cleanly: still being written, or left by a writer
 * that died, and then what to do with it. */
static void print_open_state(const struct rf_meta *m, const char *path)
{
	int pid = m->closed_cleanly ? 0 : rf_writer_pid(path);
	if (m->closed_cleanly)
		printf("\n");
	else if (pid)
		printf("  ** not closed: still writing (process %d) **\n", pid);
	else
		printf("  ** not closed: its writer crashed or was killed **\n"
		       "  after a crash: ditherlab reads and validates it as it is (all up to\n"
		       "              its last flush); before other HDF5 tools open it, run\n"
		       "              h5clear -s --increment=0 %s\n", path);
}

/* A log whose last line has no newline was cut (its writer was killed):
 * that line is counted malformed when the log is imported. */
static void print_log_end(const char *what, const char *log)
{
	FILE *f = log[0] ? fopen(log, "rb") : NULL;
	int c = EOF;
	if (f && fseek(f, -1, SEEK_END) == 0)
		c = fgetc(f);
	if (f)
		fclose(f);
	if (c != EOF && c != '\n')
		printf("  %-11s %s ends mid-line: its last line was cut (writer killed); an\n"
		       "              import counts that line as malformed\n", what, log);
}

static void print_header(const struct rf_meta *m, const char *path)
{
	const struct rf_run_info *ri = &m->run;

	printf("%s: ditherlab run file v%d (written by ditherlab %s)", path,
	       m->format_version, m->ditherlab_version);
	print_open_state(m, path);
	if (ri->label[0] || ri->imu_serial[0] || ri->test_number[0])
		printf("  run:        label '%s', IMU %s, test %s\n", ri->label,
		       ri->imu_serial[0] ? ri->imu_serial : "-", ri->test_number[0] ? ri->test_number : "-");
	if (ri->operator_name[0] || ri->location[0] || !isnan(ri->temperature_C)) {
		printf("  by:         %s at %s", ri->operator_name[0] ? ri->operator_name : "-",
		       ri->location[0] ? ri->location : "-");
		if (!isnan(ri->temperature_C))
			printf(", %.1f degC", ri->temperature_C);
		printf("\n");
	}
	if (ri->description[0])
		printf("  notes:      %s\n", ri->description);
	printf("  start:      %s\n", m->start_iso);
	printf("  duration:   ");
	print_duration((double)m->n_rows / m->sample_rate_Hz);
	printf(" (%lld samples per channel at %g S/s)\n", (long long)m->n_rows, m->sample_rate_Hz);
	printf("  source:     %s%s%s\n", m->source_kind, m->source_file[0] ? " " : "", m->source_file);
	if (m->raw_log[0])
		printf("  raw log:    %s\n", m->raw_log);
	print_log_end("raw log:", m->raw_log);
	if (!strcmp(m->source_kind, "candump"))
		print_log_end("source:", m->source_file);
}

static void print_channels(const struct chantab *t, bool all)
{
	printf("  channels:   %d accelerometer (%d triaxial points), %d gyros\n",
	       t->n_channels, t->n_points, t->n_gyros);
	for (int g = 0; g < t->n_gyros; g++)
		printf("    gyro %d:   axis %c, dither %g Hz, %g arcsec/count, serial %s\n", g + 1,
		       t->gyro[g].axis, t->gyro[g].dither_Hz, t->gyro[g].scale_arcsec_per_count,
		       t->gyro[g].serial[0] ? t->gyro[g].serial : "-");
	if (!all)
		return;
	printf("    %-4s %-5s %-4s %-10s %-10s %-14s %-20s %s\n", "ch", "name", "sign", "mV/g",
	       "FS (V)", "m/s^2/count", "position (mm)", "signal");
	for (int i = 0; i < t->n_channels; i++) {
		const struct cht_channel *c = &t->ch[i];
		printf("    %-4d %-5s %+-4d %-10g %-10g %-14.6e %6.1f %6.1f %6.1f  %s\n", i + 1, c->name,
		       c->sign, c->sensitivity_mV_per_g, c->full_scale_V, c->conversion,
		       c->position_mm[0], c->position_mm[1], c->position_mm[2], c->signal);
	}
}

static void print_completeness(struct rf_reader *r, const struct chantab *t)
{
	double worst = 1.0;
	int worst_group = 0;

	for (int p = 1; p <= t->n_points; p++) {
		double f = rf_completeness(r, p);
		if (f < worst) {
			worst = f;
			worst_group = p;
		}
	}
	printf("  complete:   accelerometers %.4f%%", 100 * worst);
	if (worst_group)
		printf(" (worst: point %d)", worst_group);
	if (t->n_gyros) {
		printf(", gyros");
		for (int g = 0; g < t->n_gyros; g++)
			printf(" %.4f%%", 100 * rf_completeness(r, RF_GROUP_GYRO_BASE + g));
	}
	printf("\n");
}

/* events listed; the rest are counted (a file may hold millions) */
#define INFO_MAX_EVENTS 50

static void print_gaps(struct rf_reader *r, const struct rf_meta *m)
{
	struct dl_err err = DL_ERR_INIT;
	const struct rf_gap *gaps;
	int ng = rf_gaps(r, &gaps, &err);
	char name[32];

	if (ng < 0)
		die_err(&err);
	printf("  gyro data:  %lld seconds", (long long)m->n_rlg_seconds);
	if (m->n_rlg_seconds)
		printf(" (DAQ seconds %lld..%lld)", (long long)m->rlg_first_second,
		       (long long)(m->rlg_first_second + m->n_rlg_seconds - 1));
	printf("\n  gaps:       %d\n", ng);
	for (int i = 0; i < ng && i < 20; i++) {
		bool gyro = gaps[i].group >= RF_GROUP_GYRO_BASE;
		double rate = gyro ? m->rlg_rate_Hz : m->sample_rate_Hz;
		rf_group_name(gaps[i].group, name, sizeof(name));
		printf("    %-9s %lld %s missing from %.3f s (index %lld)\n", name,
		       (long long)gaps[i].count, gyro ? "seconds" : "samples",
		       (double)gaps[i].first / rate, (long long)gaps[i].first);
	}
	if (ng > 20)
		printf("    ... %d more\n", ng - 20);
}

static void print_quality(struct rf_reader *r, const struct rf_meta *m)
{
	struct dl_err err = DL_ERR_INIT;
	const struct rf_event *ev;
	const struct rf_reject *rej;
	uint64_t fc[RF_FRAMES_NCAUSES], total = 0;
	int64_t ne;
	int nr;

	print_gaps(r, m);
	if (rf_frame_counts(r, fc, &err))
		die_err(&err);
	for (int c = 0; c < RF_FRAMES_NCAUSES; c++)
		total += fc[c];
	if (total) {
		printf("  frames:    ");
		for (int c = 0; c < RF_FRAMES_NCAUSES; c++)
			if (fc[c])
				printf(" %s %llu", rf_frame_cause_names[c], (unsigned long long)fc[c]);
		printf("\n");
	}
	if ((nr = rf_rejects(r, &rej, &err)) < 0)
		die_err(&err);
	for (int i = 0; i < nr; i++)
		printf("    rejected record %lld (%s): %s\n", (long long)rej[i].record, rej[i].cause, rej[i].text);
	if ((ne = rf_events(r, INFO_MAX_EVENTS, &ev, &err)) < 0)
		die_err(&err);
	printf("  events:     %lld\n", (long long)ne);
	for (int64_t i = 0; i < ne && i < INFO_MAX_EVENTS; i++)
		printf("    %10.3f s  %-10s %s\n", ev[i].time_s, ev[i].kind, ev[i].text);
	if (ne > INFO_MAX_EVENTS)
		printf("    ... %lld more\n", (long long)(ne - INFO_MAX_EVENTS));
}

int cmd_info(int argc, char **argv)
{
	int n = po_parse("info", options, argc, argv);
	bool all = list_channels;

	if (!n)
		usage_error("info", "no run file given");
	for (int i = 0; i < n; i++) {
		struct dl_err err = DL_ERR_INIT;
		struct rf_reader *r = rf_open(argv[i], 0, &err);
		cli_warn_temps(argv[i]);
		if (!r)
			die_err(&err);
		if (i > 0)
			printf("\n");
		print_header(rf_meta(r), argv[i]);
		print_channels(rf_chantab(r), all);
		print_completeness(r, rf_chantab(r));
		print_quality(r, rf_meta(r));
		rf_close_reader(r);
	}
	return EXIT_OK;
}

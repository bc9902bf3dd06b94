/*
 * specopts.c - shared spectrum options and input loading (specopts.h).
 */
#include "specopts.h"
#include "cli.h"
#include "progline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void specopts_init(struct specopts *s)
{
	memset(s, 0, sizeof(*s));
	specrun_opts_defaults(&s->run);
}

bool specopts_handle(struct specopts *s, const char *cmd, int c,
		     const char *arg)
{
	struct spec_config *cfg = &s->run.cfg;
	struct dl_err err = DL_ERR_INIT;

	switch (c) {
	case SO_RESOLUTION: cfg->resolution_Hz = cli_double(cmd, "--resolution", arg); break;
	case SO_FMAX:
		cfg->fmax_Hz = cli_double(cmd, "--fmax", arg);
		s->fmax_given = true;
		break;
	case SO_OVERLAP: cfg->overlap = cli_double(cmd, "--overlap", arg); break;
	case SO_EXP_AVERAGES: cfg->exp_averages = (int)cli_int(cmd, "--exp-averages", arg); break;
	case SO_FROM: s->run.from_s = cli_double(cmd, "--from", arg); break;
	case SO_TO: s->run.to_s = cli_double(cmd, "--to", arg); break;
	case SO_CHANNELS: s->channels = arg; break;
	case SO_THREADS: s->run.n_threads = (int)cli_int(cmd, "--threads", arg); break;
	case SO_NO_WISDOM: s->no_wisdom = true; break;
	case SO_QUIET: s->quiet = true; break;
	case SO_PLAIN_READS: s->run.plain_reads = true; break;
	case SO_WINDOW:
		if (win_parse(arg, &cfg->window, &err))
			usage_error(cmd, "--window: %s", err.msg);
		break;
	case SO_AVERAGE:
		if (spec_average_parse(arg, &cfg->average, &err))
			usage_error(cmd, "--average: %s", err.msg);
		break;
	case SO_DETREND:
		if (spec_detrend_parse(arg, &cfg->detrend, &err))
			usage_error(cmd, "--detrend: %s", err.msg);
		break;
	default:
		return false;
	}
	if (c == SO_THREADS && (s->run.n_threads < 1 || s->run.n_threads > 8))
		usage_error(cmd, "--threads must be 1..8");
	return true;
}

/* Adds channel `i` unless already listed. */
static void add_channel(struct specrun_opts *o, int i)
{
	for (int k = 0; k < o->n_channels; k++)
		if (o->channels[k] == i)
			return;
	o->channels[o->n_channels++] = i;
}

static void parse_channels(const char *cmd, const char *list,
			   const struct chantab *t, struct specrun_opts *o)
{
	char buf[2048], *fields[CHT_MAX_CHANNELS];
	int n;

	dl_strlcpy(buf, list, sizeof(buf));
	n = cli_split(buf, ',', fields, CHT_MAX_CHANNELS);
	o->n_channels = 0;
	for (int i = 0; i < n; i++) {
		char *end;
		long p = strtol(fields[i], &end, 10);
		int c = cht_find_channel(t, fields[i]);
		if (c >= 0) {
			add_channel(o, c);
		} else if (*end == 0 && end != fields[i] && p >= 1 && p <= t->n_points) {
			for (int k = 0; k < t->n_channels; k++)
				if (t->ch[k].point == p)
					add_channel(o, k);
		} else {
			usage_error(cmd, "--channels: no channel '%s' in the run (names look like 1x, points 1..%d)",
				    fields[i], t->n_points);
		}
	}
}

/* Options a run cannot honour are said, not cut silently: --to past its
 * end, --fmax above its Nyquist frequency (0 = "up to Nyquist"). */
static void warn_beyond_run(const struct specopts *s, const char *path,
			    const struct rf_meta *m)
{
	double fs = m->sample_rate_Hz;
	if (s->run.to_s > 0 && llround(s->run.to_s * fs) > m->n_rows)
		warn("%s: --to %g s is past the end of the run (%.3f s); the spectra end there",
		     path, s->run.to_s, (double)m->n_rows / fs);
	if (s->fmax_given && s->run.cfg.fmax_Hz > fs / 2)
		warn("%s: --fmax %g Hz is above the Nyquist frequency %g Hz (%g S/s); the spectra end there",
		     path, s->run.cfg.fmax_Hz, fs / 2, fs);
}

void specopts_load(struct specopts *s, const char *cmd, const char *path,
		   struct specfile *out)
{
	struct dl_err err = DL_ERR_INIT;
	struct rf_reader *r;
	struct specrun_opts o = s->run;
	const char *wis = s->no_wisdom ? NULL : spec_default_wisdom_path();

	if (spf_probe(path)) {
		if (spf_read(path, out, &err))
			die_err(&err);
		return;
	}
	if (!(r = rf_open(path, 0, &err)))
		die("%s", err.msg);
	warn_beyond_run(s, path, rf_meta(r));
	if (s->channels)
		parse_channels(cmd, s->channels, rf_chantab(r), &o);
	o.cfg.wisdom_path = wis && *wis ? wis : NULL;
	o.cfg.measure = o.cfg.wisdom_path != NULL;
	if (specrun_compute(r, path, &o, out, cli_progress(s->quiet), &err)) {
		rf_close_reader(r);
		die("%s", err.msg);
	}
	rf_close_reader(r);
	dl_strlcpy(out->command_line, cli_command_line(), sizeof(out->command_line));
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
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

void specopts_coupled(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct dl_err err = DL_ERR_INIT;

	if (pk_parse_coupled(value, arg, &err))
		usage_error(cmd, "%s: %s", opt, err.msg);
}

/* "A:B", "A:" (to the end), ":B" (from the start) */
void specopts_span(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct specrun_opts *r = value;
	char buf[256], *f[3];

	dl_strlcpy(buf, arg, sizeof buf);
	if (cli_split(buf, ':', f, 3) != 2)
		usage_error(cmd, "%s must be START:END in seconds", opt);
	r->from_s = *f[0] ? cli_double(cmd, opt, f[0]) : 0;
	r->to_s = *f[1] ? cli_double(cmd, opt, f[1]) : 0;
	if (r->from_s < 0 || (*f[1] && !(r->to_s > r->from_s)))
		usage_error(cmd, "%s: need 0 <= START < END", opt);
}

void specopts_fmax(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct specopts *s = value;

	s->run.cfg.fmax_Hz = cli_double(cmd, opt, arg);
	s->fmax_given = true;
}

void specopts_window(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct dl_err err = DL_ERR_INIT;

	if (win_parse(arg, value, &err))
		usage_error(cmd, "%s: %s", opt, err.msg);
}

void specopts_average(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct dl_err err = DL_ERR_INIT;

	if (spec_average_parse(arg, value, &err))
		usage_error(cmd, "%s: %s", opt, err.msg);
}

void specopts_detrend(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct dl_err err = DL_ERR_INIT;

	if (spec_detrend_parse(arg, value, &err))
		usage_error(cmd, "%s: %s", opt, err.msg);
}

static void parse_channels(const char *cmd, const char *list, const struct chantab *t,
			   struct specrun_opts *o)
{
	struct dl_err err = DL_ERR_INIT;
	int n = cht_select(t, list, o->channels, &err);

	if (n < 0)
		usage_error(cmd, "--select: %s", err.msg);
	o->n_channels = n;
}

void specopts_select(const char *cmd, const char *list, const struct chantab *t,
		     struct specrun_opts *o)
{
	parse_channels(cmd, list, t, o);
}

/* Options a run cannot honour are said, not cut silently: --span past its
 * end, --fmax above its Nyquist frequency (0 = "up to Nyquist"). */
static void warn_beyond_run(const struct specopts *s, const char *path, const struct rf_meta *m)
{
	double fs = m->sample_rate_Hz;
	if (s->run.to_s > 0 && llround(s->run.to_s * fs) > m->n_rows)
		warn("%s: --span end %g s is past the end of the run (%.3f s); the spectra end there",
		     path, s->run.to_s, (double)m->n_rows / fs);
	if (s->fmax_given && s->run.cfg.fmax_Hz > fs / 2)
		warn("%s: --fmax %g Hz is above the Nyquist frequency %g Hz (%g S/s); the spectra end there",
		     path, s->run.cfg.fmax_Hz, fs / 2, fs);
}

void specopts_load(struct specopts *s, const char *cmd, const char *path, struct specfile *out)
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
	if (s->select)
		parse_channels(cmd, s->select, rf_chantab(r), &o);
	o.cfg.wisdom_path = wis && *wis ? wis : NULL;
	o.cfg.measure = o.cfg.wisdom_path != NULL;
	if (specrun_compute(r, path, &o, out, cli_progress(s->quiet), &err)) {
		rf_close_reader(r);
		die("%s", err.msg);
	}
	rf_close_reader(r);
	dl_strlcpy(out->command_line, cli_command_line(), sizeof(out->command_line));
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * specopts.h - the spectrum options shared by `ditherlab spectrum` and
 * `ditherlab peaks` (which computes spectra when given run files), and
 * loading either kind of input.
 */
#ifndef DL_SPECOPTS_H
#define DL_SPECOPTS_H

#include <stdbool.h>
#include "../analyze/peaks.h"
#include "../analyze/specrun.h"
#include "parseopt.h"

/* The spectral options as entries of an option table (parseopt.h), for
 * a struct specopts `s` of static storage.  -q/--quiet is the output
 * group's (cli.h), stored in s.quiet. */
#define SPECOPTS_OPTIONS(s) \
	PO_POSITIVE(0, "resolution", &(s).run.cfg.resolution_Hz, "HZ", \
		    "line spacing (default 0.5); segment = fs / HZ samples"), \
		PO_CALL_OPT(0, "fmax", &(s), "HZ", specopts_fmax, \
			    "highest line kept (default 800; 0 = Nyquist)"), \
		PO_CALL_OPT(0, "window", &(s).run.cfg.window, "W", specopts_window, \
			    "hann (default), flattop, hamming, blackman-harris, rect\n" \
			    "(any case; flat-top, rectangular, boxcar too)"), \
		PO_DOUBLE_ANY(0, "overlap", &(s).run.cfg.overlap, "F", \
			      "segment overlap fraction (default 0.5)"), \
		PO_CALL_OPT(0, "average", &(s).run.cfg.average, "A", specopts_average, \
			    "rms (default), peak-hold, exponential"), \
		PO_INT_ANY(0, "exp-averages", &(s).run.cfg.exp_averages, "N", \
			   "time constant of exponential averaging (default 8)"), \
		PO_CALL_OPT(0, "detrend", &(s).run.cfg.detrend, "D", specopts_detrend, \
			    "none, mean (default), linear"), \
		PO_CALL_OPT(0, "span", &(s).run, "A:B", specopts_span, \
			    "analyse only the run from A to B seconds (A: or :B\n" \
			    "for one end only)"), \
		PO_RENAMED_OPT("from", \
			       "--span A:B (the span analysed, s; --from is acquire's " \
			       "input file)"), \
		PO_RENAMED_OPT("to", "--span A:B (the span analysed, s)"), \
		PO_STRING_OPT(0, "select", &(s).select, "LIST", \
			      "channels: names (1x,3z), point numbers (2 = 2x,2y,2z)"), \
		PO_RENAMED_OPT("channels", \
			       "--select (the channels to analyse; --channels " \
			       "is the channel-table file)"), \
		PO_INT_OPT(0, "threads", &(s).run.n_threads, "N", 1, 8, \
			   "worker threads besides the reading one (default 2)"), \
		PO_FLAG_OPT(0, "no-wisdom", &(s).no_wisdom, "do not load or save FFTW wisdom"), \
		PO_FLAG_OPT(0, "plain-reads", &(s).run.plain_reads, \
			    "inflate on the reading thread only (slower; for checks)")

/* The peak-table options of `peaks` and `report` (Table 9), for a
 * struct pk_options `po`. */
#define PEAKOPTS_OPTIONS(po) \
	PO_POSITIVE(0, "search", &(po).search_Hz, "HZ", \
		    "half width of the search band (default 5)"), \
		PO_CALL_OPT(0, "coupled", &(po), "SPEC", specopts_coupled, \
			    "coupled frequency per axis, e.g. x=570,y=490,z=670\n" \
			    "(default: from the channel table's gyros)")

po_call_fn specopts_coupled, specopts_span, specopts_fmax, specopts_window, specopts_average,
	specopts_detrend;

struct specopts {
	struct specrun_opts run;
	const char *select; /* --select text, applied per input */
	bool quiet;
	bool no_wisdom;
	bool fmax_given; /* --fmax given (checked against the run) */
};

void specopts_init(struct specopts *s);

/* Applies a --select list (names, point numbers) against the run's
 * channel table to o.  A name not in the table is a usage error. */
void specopts_select(const char *cmd, const char *list, const struct chantab *t,
		     struct specrun_opts *o);

/* Loads `path`: a spectrum file as it is, a run file through Welch with
 * the options.  Exits with a one-line error on failure. */
void specopts_load(struct specopts *s, const char *cmd, const char *path, struct specfile *out);

#endif

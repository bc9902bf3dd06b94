/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyroin.h - the gyro-series input options that `ditherlab allan` and
 * `ditherlab accuracy` share: --rate, --units, --scale, --column, --gyro,
 * and loading (with --gyro selection) that dies with a clear message;
 * and the gyro statistics options they share with `report`.
 */
#ifndef DL_GYROIN_H
#define DL_GYROIN_H

#include <stdbool.h>
#include "../analyze/gyroseries.h"
#include "../formats/runfile.h"
#include "parseopt.h"

struct gyroin {
	struct gyroseries_opts so;
	int gyro[16]; /* --gyro: 0-based indices, in the order given */
	int n_gyro;   /* 0: all */
};

/* The gyro input options, for a struct gyroin `g`. */
#define GYROIN_OPTIONS(g) \
	PO_CALL_OPT(0, "gyro", &(g), "LIST", gyroin_select, \
		    "only these gyros: g1,g3 (the first and third; default all)"), \
		PO_POSITIVE(0, "rate", &(g).so.rate_Hz, "HZ", \
			    "sample rate of a text/.npy series (default 1)"), \
		PO_CALL_OPT(0, "units", &(g).so.units, "U", gyroin_units, \
			    "deg/h (default), deg/s, arcsec (angle per sample),\n" \
			    "counts (needs --scale)"), \
		PO_CALL_OPT(0, "scale", &(g).so.scale, "S", gyroin_scale, \
			    "arcsec per count for counts; a factor otherwise"), \
		PO_STRING_OPT(0, "column", &(g).so.column, "C", \
			      "text input: the column by header name or number")

/* The gyro statistics settings that accuracy, allan and report share.
 * The accuracy window was --window in accuracy and allan: that name is
 * the spectral window's now. */
#define GYROIN_ACCURACY_WINDOW(v) \
	PO_POSITIVE(0, "accuracy-window", v, "S", \
		    "accuracy window: length of the averaged means, s\n(default 100)"), \
		PO_RENAMED_OPT("window", "--accuracy-window (the averaging window, s)")
#define GYROIN_CONFIDENCE(v) \
	PO_DOUBLE_OPEN(0, "confidence", v, "C", 0, 1, PO_MIN_OPEN | PO_MAX_OPEN, \
		       "two-sided confidence of the intervals (default\n" \
		       "1 sigma, erf(1/sqrt 2) = 0.682689492)")
#define GYROIN_THRESHOLD(v) \
	PO_DOUBLE_OPT(0, "threshold", v, "T", 0, INFINITY, \
		      "Table 10 trend threshold, deg/h (default 1e-4)")

po_call_fn gyroin_select, gyroin_units, gyroin_scale;

/* -f was --format in accuracy and allan and is --force now: with -f given,
 * an input named md, csv or json that does not exist is that old use, and
 * a usage error says so. */
void gyroin_check_old_f(const char *cmd, char **inputs, int n, bool force);

/* Loads `path` and keeps the --gyro selection; dies on bad input. */
void gyroin_load(const struct gyroin *g, const char *path, struct gyro_series **s, int *n);

/* The run metadata of `path` when it is a run file (label, test number,
 * ...); false for other inputs.  Never fails the command. */
bool gyroin_run_info(const char *path, struct rf_run_info *out);

#endif

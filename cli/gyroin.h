/*
 * gyroin.h - the gyro-series input options that `ditherlab allan` and
 * `ditherlab accuracy` share: --rate, --units, --scale, --column, --gyro,
 * and loading (with --gyro selection) that dies with a clear message.
 */
#ifndef DL_GYROIN_H
#define DL_GYROIN_H

#include <stdbool.h>
#include "../analyze/gyroseries.h"
#include "../formats/runfile.h"

struct gyroin {
	struct gyroseries_opts so;
	const char *gyro;   /* 1-based number or name; NULL: all */
};

#define GYROIN_LONGOPTS                               \
	{ "rate", required_argument, NULL, 'R' },     \
	{ "units", required_argument, NULL, 'U' },    \
	{ "scale", required_argument, NULL, 'S' },    \
	{ "column", required_argument, NULL, 'C' },   \
	{ "gyro", required_argument, NULL, 'g' }
#define GYROIN_SHORTOPTS "R:U:S:C:g:"

#define GYROIN_USAGE                                                          \
	"  --gyro N|NAME    only this gyro (1-based, or its name: g1, a column)\n" \
	"  --rate HZ        sample rate of a text/.npy series (default 1)\n"      \
	"  --units U        deg/h (default), deg/s, arcsec (angle per sample),\n" \
	"                   counts (needs --scale)\n"                            \
	"  --scale S        arcsec per count for counts; a factor otherwise\n"   \
	"  --column C       text input: the column by header name or number\n"

/* Handles a shared option; false if `opt` is not one of them. */
bool gyroin_option(struct gyroin *g, const char *cmd, int opt, const char *arg);

/* Loads `path` and keeps the --gyro selection; dies on bad input. */
void gyroin_load(const struct gyroin *g, const char *path,
		 struct gyro_series **s, int *n);

/* The run metadata of `path` when it is a run file (label, test number,
 * ...); false for other inputs.  Never fails the command. */
bool gyroin_run_info(const char *path, struct rf_run_info *out);

#endif

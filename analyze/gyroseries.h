/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyroseries.h - gyro rate series from the files engineers bring: run
 * files (HDF5, formats/runfile.h), plain text / CSV (one value per line,
 * or columns with an optional header), and NumPy .npy arrays.
 *
 * Every series comes out as a rate in deg/h, one value per tau0 seconds,
 * NAN for a missing sample.  Gaps stay gaps: nothing is zero-filled or
 * interpolated.  Conversions for text and .npy input (1 arcsec/s = 1 deg/h):
 *   deg/h   value
 *   deg/s   value x 3600
 *   arcsec  angle increment per sample: value x rate_Hz
 *   counts  value x scale (arcsec per count) x rate_Hz
 * and every value is further multiplied by `scale` for deg/h, deg/s and
 * arcsec when a scale is given.  Missing values in text: "nan", "NA", "-"
 * or an empty field of a multi-column file.
 */
#ifndef DL_GYROSERIES_H
#define DL_GYROSERIES_H

#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"

enum gs_units { GS_DEG_H, GS_DEG_S, GS_ARCSEC, GS_COUNTS };

/* Parses "deg/h", "deg/s", "arcsec", "counts"; -1 if unknown. */
int gyroseries_units_parse(const char *text);

struct gyroseries_opts {
	double rate_Hz;     /* text/.npy sample rate (0: 1 Hz) */
	int units;          /* enum gs_units (text/.npy) */
	double scale;       /* 0: none (an error for counts) */
	const char *column; /* text: a header name or 1-based number; NULL all */
};

struct gyro_series {
	char name[64];     /* "g1" (run file), header name, or "col2" */
	char source[1024]; /* file it came from */
	double tau0;       /* s */
	size_t n;
	double *rate; /* deg/h, NAN = missing */
	size_t n_missing;
	double dither_Hz; /* run files: nominal dither (0 unknown) */
	char axis;        /* run files: sensitive axis (0 unknown) */
};

/*
 * Reads all gyros of `path` (or the selected column).  On success *out is
 * an array of *n_out series, released with gyroseries_destroy.  Returns 0 /
 * on error a DL_E* code with "FILE:LINE: problem" in err.
 */
int gyroseries_load(const char *path, const struct gyroseries_opts *opts, struct gyro_series **out,
		    int *n_out, struct dl_err *err);

/* Same from text in memory (`name` is used in messages). */
int gyroseries_parse_text(const char *text, size_t len, const char *name,
			  const struct gyroseries_opts *opts, struct gyro_series **out, int *n_out,
			  struct dl_err *err);

/* Same from the bytes of a .npy file in memory. */
int gyroseries_parse_npy(const unsigned char *buf, size_t len, const char *name,
			 const struct gyroseries_opts *opts, struct gyro_series **out, int *n_out,
			 struct dl_err *err);

/* Whether `path` starts with HDF5's signature (at 0, 512, 1024, ...). */
bool gyroseries_is_hdf5(const char *path);

/* Frees n series and the array.  Accepts NULL. */
void gyroseries_destroy(struct gyro_series *s, int n);

#endif

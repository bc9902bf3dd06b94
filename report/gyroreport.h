/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyroreport.h - the gyro side of the report as result tables: Allan
 * points with EDF and intervals, the five-term noise coefficients (slope
 * reading and fit), the Table 6-style per-gyro summary, per-run accuracy
 * rows and Table 10.  Shared by `ditherlab allan` and `ditherlab
 * accuracy`; numbers are kept at full precision (the HDF5 output) and
 * printed with 7 significant digits (Table 10: 4 decimals in e-format).
 */
#ifndef DL_GYROREPORT_H
#define DL_GYROREPORT_H

#include "../analyze/allan.h"
#include "../analyze/accuracy.h"
#include "../analyze/noiseid.h"
#include "restab.h"

/* The confidence level as text: the 1-sigma default (0 or erf(1/sqrt 2))
 * as "68.26895 % (1 sigma, erf(1/sqrt 2))", any other to 10 digits. */
void gyroreport_confidence_text(double confidence, char *buf, size_t n);

/* Noise name of a power-law exponent: "white PM (quantization)", ... */
const char *gyroreport_alpha_name(int alpha);

/* One deviation curve of one gyro. */
struct restab *gyroreport_allan_table(const char *input, const char *gyro, enum allan_dev dev,
				      const struct allan_point *p, size_t n,
				      const struct allan_info *info, double confidence);

/*
 * The five-term model of one series: OADEV at octave taus (2 threads),
 * then slope reading and NNLS fit.  Returns 0 / on error a DL_E* code.
 */
int gyroreport_noise(const struct allan *a, int threads, struct noise_model *slopes,
		     struct noise_model *fit, struct dl_err *err);

/* Coefficients of one gyro by both methods. */
struct restab *gyroreport_noise_table(const char *input, const char *gyro,
				      const struct noise_model *slopes,
				      const struct noise_model *fit);

/* Table 6-style summary: one row per gyro, added with _summary_row. */
struct restab *gyroreport_summary_create(void);
void gyroreport_summary_row(struct restab *t, const char *input, const char *gyro,
			    const struct noise_model *fit, const struct accuracy_result *acc);

/* Per-run accuracy table: one row per (input, gyro), span rows marked;
 * confidence 0 is the 1-sigma default. */
struct restab *gyroreport_accuracy_create(double confidence);
void gyroreport_accuracy_row(struct restab *t, const char *input, const char *gyro,
			     const char *span, const struct accuracy_result *r);

/*
 * Which gyro of one run compares with which gyro of another.  Gyros pair
 * by sensitive axis when every gyro of both runs has one (distinct within
 * each run), else by name; position alone never pairs them, so two
 * channel tables with the gyros' axes and dither frequencies swapped
 * compare y with y.  perm[i] is the index in `other` of ref[i]'s partner.
 * Returns 0 / DL_EINVAL naming both runs and describing their gyros.
 */
struct gyro_id {
	const char *name;
	char axis;        /* 'x'.., 0 unknown */
	double dither_Hz; /* 0 unknown */
};
int gyroreport_pair_gyros(const char *ref_path, const struct gyro_id *ref, int nref,
			  const char *other_path, const struct gyro_id *other, int nother,
			  int *perm, struct dl_err *err);

/* Table 10's gyro column: the name, or "before / after" names when the
 * paired gyros are named differently. */
void gyroreport_pair_name(char *out, size_t n, const char *before, const char *after);

/* One gyro of one run as Table 10 compares it: who it is (to pair it
 * with the other run's) and its full-run accuracy. */
struct t10_gyro {
	char name[64];
	char axis;        /* 'x'.., 0 unknown */
	double dither_Hz; /* 0 unknown */
	double accuracy;  /* deg/h */
};

/*
 * Table 10's entries of one before/after pair of runs: the after run's
 * gyros paired with the before run's (gyroreport_pair_gyros), one entry
 * per before gyro in its order, named with gyroreport_pair_name and
 * labelled test.  Appended to *e (grown with realloc; free it), *ne
 * counts them.  Used by `ditherlab accuracy` and the report alike.
 * Returns 0 / DL_EINVAL naming both runs when the gyros do not pair.
 */
struct t10_entry;
int gyroreport_t10_pair(const char *before_path, const struct t10_gyro *b, int nb,
			const char *after_path, const struct t10_gyro *a, int na, const char *test,
			struct t10_entry **e, int *ne, struct dl_err *err);

/* Table 10: one entry per (test, gyro); makes the table (test, gyro,
 * before, after, change, trend) and its summary (per gyro: means and trend
 * counts; a note with the totals). */
struct t10_entry {
	char test[72];        /* the runs' test number, or the pair's position */
	char gyro[136];       /* gyroreport_pair_name */
	double before, after; /* accuracy, deg/h */
};
void gyroreport_table10(const struct t10_entry *e, int n, double threshold, struct restab **table,
			struct restab **summary);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * modeltab.h - the IMU model's results as text, tables and files: the
 * modes report (text, or modes / mode shapes / dither modes / decoupling
 * as result tables in md, csv or json), the FRF sweep as CSV or JSON,
 * Table 3 (isolator positions before and after the optimizer), Table 4
 * (coupled response peaks, in the paper's column order: dcp_peak_columns)
 * as text or JSON, and the summaries of `model optimize` and `model
 * simulate`.  Every number comes from model/ (and sim/imusim); these
 * functions only lay it out, so that `ditherlab model` parses its options
 * and calls them.
 *
 * Writers to a stream return 0 / DL_EIO when the stream has a write
 * error; the caller owns the stream (and its temporary file).
 */
#ifndef DL_MODELTAB_H
#define DL_MODELTAB_H

#include <complex.h>
#include <stdbool.h>
#include <stdio.h>
#include "../common/dl.h"
#include "../formats/imu.h"
#include "../model/imumodel.h"
#include "../model/decouple.h"
#include "../sim/imusim.h"
#include "restab.h"

/* The damping in words: "paper (one factor on the whole K, Eq. 15)" or
 * "per element (...)". */
const char *modeltab_damping_text(const struct imodel *m);

/* The modes report as text: frequencies, kinetic-energy distribution,
 * mode shapes, dither modes, then the elastic centre and the residuals
 * of Eqs. 24/25 (3 decimals). */
int modeltab_modes_text(FILE *f, const struct imu_desc *d, const struct imodel *m,
			const struct imodel_modes *md, const struct imodel_decoupling *dc);

/* The same as four result tables (modes, mode shapes, dither modes,
 * decoupling) in fmt, every number with 17 significant digits. */
int modeltab_modes_tables(FILE *f, enum restab_format fmt, const struct imu_desc *d,
			  const struct imodel *m, const struct imodel_modes *md,
			  const struct imodel_decoupling *dc, const char *command_line);

/* An FRF sweep's frequency grid: n lines fmin + l * step, labelled with
 * the fewest decimals that write fmin and step back (so --fmin 493.8203
 * --step 1e-4 labels 493.8203, 493.8204, not 493.82 twice). */
struct modeltab_grid {
	double fmin, step;
	int n;
	int decimals;
};

/* The grid fmin..fmax (inclusive, to a billionth of a step) by step. */
void modeltab_grid_init(struct modeltab_grid *g, double fmin, double fmax, double step);

/* Line l's frequency as labelled (trailing zeros dropped). */
const char *modeltab_grid_label(const struct modeltab_grid *g, int l, char *buf, size_t n);

/* The FRFs H[(line * ngyros + g) * nr + r] (imr_sweep; nr = IMR_TABLE2 +
 * imr_n_accel(d)) as CSV (dB and phase columns per excitation and
 * response, '#' provenance lines) or as one JSON object. */
int modeltab_frf_csv(FILE *f, const struct imu_desc *d, const struct imodel *m,
		     const struct modeltab_grid *g, const double complex *H,
		     const char *command_line);
int modeltab_frf_json(FILE *f, const struct imu_desc *d, const struct imodel *m,
		      const struct modeltab_grid *g, const double complex *H,
		      const char *command_line);

/* Table 3: the isolator positions of o (mm), '*' where they differ from d's. */
int modeltab_table3(FILE *f, const struct imu_desc *d, const struct imu_desc *o);

/* Table 4 as text, columns in the paper's order: the header (with the dB
 * reference), a row of peaks pk (dcp_peaks) under a label, the change
 * b - a, and the in-system dither resonances the peaks are read at. */
/* The isolator stiffnesses and trim masses o changed from d, as tables
 * (nothing when none changed).  Returns 0 / DL_EIO. */
int modeltab_design_extra(FILE *f, const struct imu_desc *d, const struct imu_desc *o);

int modeltab_table4_header(FILE *f, const struct imodel *m);
int modeltab_table4_row(FILE *f, const struct imodel *m, const char *label,
			double pk[IMU_MAX_GYROS][IMU_MAX_GYROS]);
int modeltab_table4_change(FILE *f, const struct imodel *m, double a[IMU_MAX_GYROS][IMU_MAX_GYROS],
			   double b[IMU_MAX_GYROS][IMU_MAX_GYROS]);
int modeltab_resonances(FILE *f, const struct imodel *m, const double *f_Hz);

/* Table 4 of several builds as one JSON object: _begin (provenance,
 * damping and unit of the first build), one _file per build (peaks,
 * resonances, direct peaks and the Eq. 28 objective F with beta1 = beta2
 * = 1; last: the final one), _end. */
struct provenance;
int modeltab_peaks_json_begin(FILE *f, const struct imodel *m, const struct provenance *prov);
int modeltab_peaks_json_file(FILE *f, const struct imu_desc *d, const struct imodel *m,
			     double pk[IMU_MAX_GYROS][IMU_MAX_GYROS], const double *f_Hz,
			     double objective, bool last);
int modeltab_peaks_json_end(FILE *f);

/* `model optimize`: the header of the optimized IMU description (what it
 * was made from and how), and the summary of the run (objective before
 * and after, evaluations, NLopt's results) for nv free variables. */
void modeltab_optimize_header(char *buf, size_t n, const struct imu_desc *d,
			      const struct dcp_options *o, const struct dcp_result *res,
			      const char *command_line);
int modeltab_optimize_summary(FILE *f, const struct dcp_options *o, const struct dcp_result *res,
			      int nv);

/* `model simulate`: per gyro its in-system frequency and drive (or "dither
 * off"). */
int modeltab_simulate_summary(FILE *f, const struct imu_desc *d, const struct imsim_report *rep);

#endif

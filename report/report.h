/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * report.h - the before/after comparison report: two IMU builds tested,
 * several runs each, gathered into one result structure and rendered as
 * one self-contained HTML page (inline CSS and SVG, no scripts, no
 * network) that a lab can hand on.
 *
 * Gather, then render.  report_gather() opens every run file, reads its
 * metadata and data-quality records, and decides what each run can show:
 *   - dither spectra, when its accelerometer rate is high enough for the
 *     gyros' dither frequencies and it holds at least one whole segment;
 *     before and after runs pair by test number, in the order given when
 *     a run carries none (rpt_pair_runs; Table 9, spectra overlays);
 *   - gyro statistics, when it holds at least two whole accuracy windows
 *     of RLG data; runs pair the same way and gyros by sensitive axis
 *     (gyroreport_pair_gyros; Table 10), and each has its Allan curves and noise
 *     coefficients (Table 6 summary).
 * A run that cannot show one of them gets a note saying why.  With the two
 * IMU descriptions the model's Table 4, its coupled FRFs (Figure 7) and
 * the accelerations it predicts at the measured channels are added.
 * report_write_html() renders the page through common/outfile.h.
 *
 * Every number in the report comes from the same library calls as the
 * single-purpose commands (`ditherlab peaks`, `accuracy`, `allan`,
 * `model peaks`), so the report and those tables agree digit for digit.
 */
#ifndef DL_REPORT_H
#define DL_REPORT_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"

struct dl_progress; /* common/progress.h */
struct rpt_ident;   /* reportident.h */
#include "../formats/runfile.h"
#include "../formats/specfile.h"
#include "../formats/imu.h"
#include "../analyze/accuracy.h"
#include "gyroreport.h"
#include "../analyze/allan.h"
#include "../analyze/noiseid.h"
#include "../analyze/peaks.h"
#include "restab.h"
#include "../analyze/specrun.h"

#define RPT_MAX_GAPS_SHOWN 12
#define RPT_MAX_EVENTS_SHOWN 20
#define RPT_NOTE 320

enum rpt_side { RPT_BEFORE = 0, RPT_AFTER = 1 };

/* The gyro verdict (see gyro_verdict in report.c for the rule). */
enum rpt_verdict { RPT_BETTER, RPT_WORSE, RPT_SAME, RPT_MIXED };
const char *rpt_verdict_name(enum rpt_verdict v);

struct rpt_options {
	const char *title;                  /* NULL: a default from the IMU serial */
	struct specrun_opts spec;           /* spectra (window, resolution, ...) */
	struct pk_options peaks;            /* Table 9 search band, coupled override */
	double accuracy_window_s;           /* 0: 100 */
	double threshold;                   /* Table 10 trend threshold, deg/h */
	double confidence;                  /* Allan/accuracy intervals; 0: 1 sigma */
	const char *imu[2];                 /* IMU description files, or NULL */
	const char *command_line;           /* recorded in the provenance section */
	const char *created_utc;            /* "" or NULL: now (or SOURCE_DATE_EPOCH) */
	const struct dl_progress *progress; /* NULL: no reports */
	bool no_gyro;                       /* leave the gyro statistics out */
	/* the recommendation: a design `model optimize` wrote from imu[0]
	 * (NULL: no section), predicted with these torques (NULL: assumed) */
	const char *design, *torques;
};

/* Defaults: Hann, 0.5 Hz, search 5 Hz, 100 s windows, threshold 1e-4. */
void rpt_options_defaults(struct rpt_options *o);

/* One gyro of one run: accuracy, Allan curve (OADEV, octave taus, with
 * intervals) and the five-term noise fit. */
struct rpt_gyro {
	char name[64];
	char axis;
	double dither_Hz;
	struct accuracy_result acc;
	struct allan_info info;
	struct allan_point *pts;
	size_t n_pts;
	struct noise_model slopes, fit;
};

struct rpt_run {
	char path[1024];
	char sha256[65];
	enum rpt_side side;
	struct rf_meta meta;
	int n_points, n_gyros;
	double duration_s;
	double complete[CHT_MAX_CHANNELS / 3 + 1 + CHT_MAX_GYROS]; /* points 1.., gyros */
	int n_gaps;
	struct rf_gap gaps[RPT_MAX_GAPS_SHOWN];
	int64_t gap_samples, gap_seconds; /* accelerometer / gyro totals */
	uint64_t frames[RF_FRAMES_NCAUSES];
	int n_events;
	struct rf_event events[RPT_MAX_EVENTS_SHOWN]; /* the first ones */
	/* dither spectra */
	bool vib;
	char vib_note[RPT_NOTE];
	struct specfile spec;
	/* gyro statistics */
	bool gyro;
	char gyro_note[RPT_NOTE];
	int n_g;
	struct rpt_gyro *g;
};

/* One before/after pair of vibration runs: its Table 9. */
struct rpt_vib {
	int before, after; /* run indices */
	struct pk_table table;
	int n_detected; /* coupled rows whose tone stands out */
	bool *detected; /* per table row: > 10 dB over the floor */
};

/* The model of one IMU build. */
struct rpt_model {
	char path[1024];
	char sha256[65];
	int n_gyros;
	char gyro_name[IMU_MAX_GYROS][IMU_NAME_LEN];
	char gyro_axis[IMU_MAX_GYROS];                /* 'x'.. or 0 if skewed */
	double f_Hz[IMU_MAX_GYROS];                   /* in-system dither resonances */
	double peak_dB[IMU_MAX_GYROS][IMU_MAX_GYROS]; /* Table 4 */
	char peak_name[IMU_MAX_GYROS][IMU_MAX_GYROS][24];
	int n_cols;                                /* Table 4's columns (i, j), the */
	int col[IMU_MAX_GYROS * IMU_MAX_GYROS][2]; /* paper's order: dcp_peak_columns */
	/* coupled FRF |C_ij| in dB (rad per N m) on a grid */
	int n_lines;
	double *freq_Hz;
	double *frf_dB; /* [(line * g + i) * g + j] */
	/* predicted peak acceleration of each channel of the first vibration
	 * run's channel table at each gyro's dither (60 arcsec peak) */
	int n_channels;
	double *pred; /* [channel * n_gyros + g] */
	double drive_arcsec;
	/* the torques identified from this build's vibration run (first
	 * pair), the model fitted to it, what they predict (reportident.h) */
	struct rpt_ident *ident;
};

struct report {
	struct rpt_options opt;
	char title[256];
	char created_utc[40];
	int n_runs;
	struct rpt_run *run;
	int n_vib;
	struct rpt_vib *vib;
	/* Table 10 and the gyro summaries */
	int n_t10_pairs;
	int *gyro_run[2];        /* run indices of each gyro pair, before / after */
	char pair_warning[2400]; /* pairs made in order though runs carry test numbers */
	int n_t10;
	struct t10_entry *t10;
	struct restab *acc_tab, *t10_tab, *t10_sum, *summary;
	/* the model */
	bool model;
	struct rpt_model m[2];
	struct rpt_rec *rec; /* the recommendation (report/reportrec.c), or NULL */
	/* verdict counts */
	int coupled_total, coupled_attenuated, coupled_over_half;
	double coupled_max;
	int t10_trend[3];
	/* gyro verdict: per gyro, the trend of its mean accuracy over the tests */
	int gyro_trend[3];
	enum rpt_verdict gyro_verdict;
};

/* The recommendation section (report/reportrec.c): gathered when
 * opt.design is set (0 / a DL_E* code), rendered, released. */
struct rpt_rec;
int rpt_rec_gather(struct report *r, struct dl_err *err);
void rpt_rec_html(FILE *f, const struct report *r);
void rpt_rec_release(struct report *r);

/*
 * Gathers everything for the report of the before runs and after runs.
 * Each run must be a readable run file; bad input fails with the file's
 * name in err.  Returns 0 / on error a DL_E* code; release the report with
 * report_release in every case.
 */
int report_gather(struct report *r, const struct rpt_options *o, const char *const *before,
		  int n_before, const char *const *after, int n_after, struct dl_err *err);

void report_release(struct report *r); /* accepts a zeroed report */

/*
 * Pairing before runs with after runs (Table 9, Table 10, accuracy
 * --before/--after): by test number when every run of both sides carries
 * one, none twice on a side; in the order given otherwise.  perm[i] is
 * the after run paired with before run i.  Returns 1 when paired by test
 * number, 0 by order, RPT_PAIRED_IN_ORDER_TESTS_DIFFER by order because
 * the two sides share no test number (numbered on across the builds: the
 * caller warns), or DL_EINVAL when only some match (a before test with no
 * after run of that number: named in err).
 */
#define RPT_PAIRED_IN_ORDER_TESTS_DIFFER 2
struct rpt_run_id {
	const char *path;
	const char *test; /* "" or NULL: none */
};
int rpt_pair_runs(const struct rpt_run_id *before, int nb, const struct rpt_run_id *after, int na,
		  int *perm, struct dl_err *err);

/* Table 10's test column for pair i made the way `how` (rpt_pair_runs)
 * says: the test number, "before / after" numbers, or the position. */
void rpt_test_label(char *out, size_t n, int how, int i, const char *before, const char *after);

/*
 * The pairing both Table 9 and Table 10 use, in one place: rpt_pair_runs
 * of n before and n after runs, then (test not NULL) each pair's Table 10
 * label into test[i], and in `warning` (wn bytes; "" when there is none)
 * the sentence to give when runs that carry test numbers were paired in
 * the order given.  Returns what rpt_pair_runs does.
 */
int rpt_pair_tests(const struct rpt_run_id *before, const struct rpt_run_id *after, int n,
		   int *perm, char (*test)[72], char *warning, size_t wn, struct dl_err *err);

/* The word of a run's label that contradicts its side ("after" on a
 * before run, "before" on an after run), or NULL. */
const char *rpt_label_contradicts(const char *label, enum rpt_side side);

/* The warning for a run given on one side whose label names the other
 * ("FILE: given as an after run, but its label is 'before'") into buf;
 * false, buf untouched, when the label does not contradict the side. */
bool rpt_label_warning(char *buf, size_t n, const char *path, const char *label,
		       enum rpt_side side);

/*
 * Writes the report as one HTML page to path (a temporary name renamed
 * into place; DL_EEXIST when path exists and !force).  Returns 0 / on
 * error a DL_E* code.
 */
int report_write_html(const struct report *r, const char *path, bool force, struct dl_err *err);

/* The page to an open stream (for tests).  Returns 0 / DL_EIO. */
int report_render_html(FILE *f, const struct report *r);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monpriv.h - the inside of struct mon, shared by the monitor's files
 * (monstate.c follows the file, monjson.c renders the answers, monref.c
 * loads the reference levels).  Not for use outside monitor/.
 */
#ifndef DL_MONPRIV_H
#define DL_MONPRIV_H

#include "monitor.h"
#include "../analyze/spectrum.h"
#include "../formats/runfile.h"

#define MON_CLIP_HI 8388607 /* a 24-bit ADC at full scale */
#define MON_CLIP_LO -8388608
#define MON_GYRO_SECONDS 120 /* gyro rate history served by /api/gyros */
#define MON_BATCH 256        /* gap/event records read per call */
#define MON_LAST_RECORDS 20  /* latest gap/event records served */
/* Largest spectral ring (segments x lines x channels, doubles): 64 Mi
 * values = 512 MB would be a mistake of options, not a monitor. */
#define MON_MAX_RING_VALUES (8.0 * 1024 * 1024)

#define MON_SEARCH_HZ 5.0 /* half band searched around a dither frequency */

/* Health thresholds (documented in formats/monitor-api.md). */
#define MON_FLAT_COUNTS 2    /* peak-to-peak at most this: a stuck sensor */
#define MON_DC_FRACTION 0.01 /* |mean| above this part of full scale */

/* Statistics of raw counts over a bin of rows. */
struct mon_hstat {
	int64_t n;       /* samples received */
	int64_t missing; /* RF_MISSING samples */
	int64_t zeros;   /* samples reading exactly 0 */
	int64_t clipped; /* at either full-scale count */
	double mean, m2; /* of the received counts (Welford / Chan) */
	int32_t min, max;
};

void mon_hstat_merge(struct mon_hstat *a, const struct mon_hstat *b);

/* One monitored channel: its segments' power spectra. */
struct mon_chan {
	int index;      /* in the channel table */
	double *seg;    /* n_segs x lines, SPEC_Q_POWER per segment */
	bool *seg_ok;   /* segment had no missing sample */
	double *expavg; /* exponential average of the ok segments */
	int64_t n_exp;
};

struct mon {
	char path[4096];
	char read_error[256]; /* the last mon_update's failure, "" after a success */
	struct mon_opts opts;
	struct rf_reader *r;
	struct rf_meta meta;
	const struct chantab *tab;
	int64_t usable_rows, usable_seconds; /* what the last flush vouched for */
	uint64_t generation;
	int64_t data_ns; /* when data last came in */

	/* Welch */
	struct spec_plan *plan;
	struct spec_acc *acc;
	size_t seg_len, hop, lines;
	int n_segs; /* segments kept: those of one span */
	int64_t span_rows;
	int64_t seg_next; /* index of the next segment to complete */
	int64_t consumed; /* rows taken in */
	int64_t origin;   /* first row taken in since the last restart */
	int32_t *hist;    /* last seg_len rows, ring by row % seg_len */
	int32_t *gather;  /* one channel's segment in order */
	int32_t *block;   /* rows read at once */
	size_t block_rows;
	int n_sel;
	struct mon_chan sel[CHT_MAX_CHANNELS];

	/* health bins: n_hbins x n_channels, bin k of the run from origin */
	struct mon_hstat *hbins;
	int n_hbins;
	int64_t bin_rows;
	int64_t hbin_next; /* bin being filled */
	int64_t hbin_fill; /* rows in it */

	/* gyros */
	int64_t rlg_consumed;
	int32_t *rlg_counts;
	uint8_t *rlg_valid;
	double *rate; /* MON_GYRO_SECONDS x n_gyros ring, deg/h, NAN = missing */

	/* records */
	int64_t n_gaps, n_events;
	int64_t gap_missing[CHT_MAX_POINTS + CHT_MAX_GYROS];
	struct rf_gap last_gaps[MON_LAST_RECORDS];
	struct rf_event last_events[MON_LAST_RECORDS];
	uint64_t frames[RF_FRAMES_NCAUSES];
	double complete[CHT_MAX_POINTS + CHT_MAX_GYROS]; /* points, then gyros */

	/* writer */
	int writer_pid;
	int64_t writer_checked_ns;

	/* reference levels or limits, by channel index of this run (NAN: none) */
	bool have_reference;
	char reference[1024];
	const char *reference_kind; /* "run", "spectrum", "limits"; "" */
	double ref_level[CHT_MAX_CHANNELS];
	double limit[CHT_MAX_CHANNELS];
};

/* Loads the coupled levels of a reference run or spectrum file, or the
 * limits of a level-limits table (monref.c).  Returns 0 / on error a
 * DL_E* code. */
int mon_reference_load(struct mon *m, const char *path, struct dl_err *err);

/* The span the spectra cover now: segments [*j0, m->seg_next).  Returns
 * how many segments that is (0 before the first completes). */
int mon_span_segments(const struct mon *m, int64_t *j0);

/* The block-averaged power spectrum of monitored channel k over the span
 * into out (m->lines values); returns the segments averaged (0: none, out
 * untouched) and counts the skipped ones. */
int mon_span_power(const struct mon *m, int k, double *out, int *skipped);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tables.h - the campaign tables: the paper's Table 9 and Table 10 across
 * every before/after pair of a campaign, per IMU build, and the HTML
 * campaign report whose first page they are.
 *
 * They are made from the per-pair tables the campaign's tasks wrote
 * (`peaks --format csv`, `accuracy --format csv`, read back through
 * formats/tablecsv), so every number in them is one a reader finds in a
 * pair's table, or a mean, standard deviation (N-1), minimum or maximum
 * of those: the reduction ratios as the pair tables print them (0.1 %).
 */
#ifndef DL_CAMP_TABLES_H
#define DL_CAMP_TABLES_H

#include <stdio.h>
#include "../common/dl.h"
#include "../report/restab.h"

struct provenance;

/* One pair's inputs: the paths of its task outputs (NULL: none). */
struct ctab_pair {
	const char *name, *imu_serial, *test;
	const char *peaks_csv, *accuracy_csv, *report_html;
};

#define CTAB_MAX_AXES 64
#define CTAB_MAX_GYROS 16

struct ctab {
	/* Table 9 across pairs, per pair, Table 10 per gyro, per test, per
	 * IMU build; NULL when the campaign has no such analysis */
	struct restab *t9, *t9_pairs, *t10, *t10_tests, *builds;
	int nverdict;
	char verdict[8][512]; /* the summary sentences, first page */
	/* chart data: per measuring axis and per gyro */
	int naxes;
	char axis[CTAB_MAX_AXES][16];
	double ax_mean[CTAB_MAX_AXES], ax_min[CTAB_MAX_AXES], ax_max[CTAB_MAX_AXES];
	int ngyros;
	char gyro[CTAB_MAX_GYROS][16];
	double g_mean[CTAB_MAX_GYROS], g_lo[CTAB_MAX_GYROS], g_hi[CTAB_MAX_GYROS];
	double confidence;
};

/* Builds the tables from n pairs (an unreadable or malformed pair table
 * is an error naming the file and line).  Release with ctab_release in
 * every case. */
int ctab_build(struct ctab *t, const struct ctab_pair *pairs, int n, double confidence,
	       struct dl_err *err);
void ctab_release(struct ctab *t);

/* The tables as md, csv or json (restab_print).  Returns 0 / -1. */
int ctab_write(FILE *f, enum restab_format fmt, const struct ctab *t,
	       const struct provenance *prov);

/*
 * The HTML campaign report: its first page the verdict, the combined
 * tables and the charts of the reduction ratio per measuring axis (mean
 * with min..max bars) and of the mean change of accuracy per gyro (with
 * its interval); then one line per pair linking the pair's own report
 * page and tables (links relative to `base`, the report's directory).
 * Returns 0 / -1.
 */
int ctab_write_html(FILE *f, const struct ctab *t, const char *title, const struct ctab_pair *pairs,
		    int n, const char *base, const struct provenance *prov);

#endif

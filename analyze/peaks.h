/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * peaks.h - amplitude-accurate sinusoid estimates from autospectra, and
 * the coupled-vibration peak tables of the paper (Tables 8 and 9).
 *
 * Estimator.  A sinusoid of peak amplitude A at k0 + delta bins shows in
 * the peak-amplitude spectrum of a window w as A |W(nu)| / S1 on the line nu
 * bins away (W the window's kernel, win_kernel()).  pk_estimate() takes the
 * largest line k in a search band and its larger neighbour k+s, solves
 *     |W(1 - delta)| / |W(delta)| = amp[k+s] / amp[k]
 * for delta in [0, 0.5] (bisection; the ratio is monotonic on a main lobe)
 * and reports f = (k + s delta) df and A = amp[k] S1 / |W(delta)|.  For
 * Hann this is Grandke's formula; for every window it is exact for a lone
 * sinusoid (no parabolic fit on dB).  It needs the magnitude at two lines,
 * which RMS (power) averaging preserves for stationary tones.
 *
 * Table.  For each channel (point, axis a) the components are the gyro
 * dither frequencies: the coupled one (gyro whose sensitive axis is a -
 * the paper's Table 8: x->570, y->490, z->670 Hz for the paper's IMU) and
 * the same-direction ones (the other gyros).  The coupled frequency per
 * axis may be overridden.  Each component is searched within +-search_Hz
 * of its nominal frequency; before/after tables give
 *     reduction ratio = (before - after) / before.
 */
#ifndef DL_PEAKS_H
#define DL_PEAKS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include "../common/dl.h"
#include "../formats/specfile.h"
#include "window.h"

struct pk_estimate {
	double freq_Hz;       /* interpolated peak frequency */
	double amplitude;     /* peak amplitude, spectrum unit */
	double amplitude_rms; /* amplitude / sqrt(2) */
	size_t line;          /* largest line in the band */
	double delta_bins;    /* signed offset of the tone from that line */
};

/*
 * Estimates the sinusoid in lines with frequency [f_lo, f_hi] of `amp`
 * (a peak-amplitude spectrum with line spacing df from an n-point DFT with
 * window t).  Returns 0 / DL_EINVAL when the band holds no line or the
 * largest line is at the edge of the spectrum (detail in err).
 */
int pk_estimate(const double *amp, size_t lines, double df, enum win_type t, size_t n, double f_lo,
		double f_hi, struct pk_estimate *e, struct dl_err *err);

/* ------------------------------------------------------------ tables */

struct pk_options {
	double search_Hz;     /* half width of the search band (default 5) */
	double coupled_Hz[3]; /* override per axis x,y,z; 0 = from gyros */
};

void pk_options_defaults(struct pk_options *o);

/* Parses "x=570,y=490,z=670" (any subset) into o->coupled_Hz.  Returns 0 /
 * DL_EINVAL. */
int pk_parse_coupled(struct pk_options *o, const char *spec, struct dl_err *err);

struct pk_row {
	int channel; /* index in the spectrum file */
	int point;
	char axis;
	char name[16];
	double nominal_Hz;
	bool coupled; /* coupled (Table 9) or same-direction */
	struct pk_estimate before;
	struct pk_estimate after; /* only for two-spectrum tables */
	double reduction;         /* (before - after) / before */
};

struct pk_table {
	bool compare; /* before/after table */
	int n_rows;
	struct pk_row *rows; /* coupled rows first, in channel order */
	int n_coupled;
	/* summary of coupled rows (compare only) */
	int n_attenuated; /* reduction > 0 */
	int n_over_half;  /* reduction > 0.5 */
	double max_reduction;
	int max_row;
	/* settings, for the record */
	double search_Hz;
	char window[SPF_STR];
	int64_t min_averages;
	double resolution_Hz;
	char before_file[1024];
	char after_file[1024];
};

/*
 * Builds the table of `before` (and, if after is not NULL, the comparison
 * with `after`, which must have the same channels by name).  Component
 * frequencies come from before's gyro table unless overridden in o.
 * Returns 0 / on error a DL_E* code with detail in err; release the table
 * with pk_table_release in every case.
 */
/*
 * Refuses a spectrum a table cannot be read from: a channel with no
 * averaged segment (a run or span shorter than one segment, or every
 * segment touching a gap: its spectrum is all zeros) or with an amplitude
 * that is NaN, infinite or negative.  `name` heads the message.  Returns
 * 0 / DL_EINVAL.  pk_table_build calls it on both inputs.
 */
int pk_check_spectrum(const struct specfile *s, const char *name, struct dl_err *err);

int pk_table_build(const struct specfile *before, const struct specfile *after,
		   const struct pk_options *o, struct pk_table *t, struct dl_err *err);
void pk_table_release(struct pk_table *t); /* accepts a zeroed table */

enum pk_format { PK_FMT_MD = 0, PK_FMT_CSV, PK_FMT_JSON, PK_FMT_HTML };

/* Decimals for a before/after pair of amplitudes: 3 (the paper's), more
 * (up to 9) while the two would print alike though their reduction ratio
 * shows in percent ("0.005 -> 0.005" beside "-6.4 %"). */
int pk_amp_decimals(double before, double after, double reduction);

int pk_format_parse(const char *s, enum pk_format *f, struct dl_err *err);

/*
 * Writes the table.  Comparison tables are laid out and rounded as the
 * paper's Table 9 (amplitudes to 3 decimals in m/s^2, more when needed
 * to show the change (pk_amp_decimals), reduction ratio in
 * percent to 1 decimal, coupled components first, then the
 * same-direction components), followed by the summary.  `prov` is
 * written as a comment line in its text form (prov_text) in md, csv and
 * html, as the "provenance" object in json (NULL: no line, an empty
 * object).  Returns 0 / DL_EIO.
 */
struct provenance;
int pk_table_write(FILE *f, const struct pk_table *t, enum pk_format fmt,
		   const struct provenance *prov);

/*
 * The body of the HTML format without the page around it, for embedding
 * in a larger document (the report): the settings paragraph, the coupled
 * table with its summary and the same-direction table, headings at level
 * hlevel (1..6).  The tables get ids "<id>-coupled" and "<id>-same", their
 * header cells data-col names (the CSV columns).  When a comparison's
 * same-direction table shows 0.0 % on every row, it is folded into a
 * <details> under a one-line summary (a reader sees one line, a script
 * still finds every row).  Returns 0 / DL_EIO.
 */
int pk_table_write_html_fragment(FILE *f, const struct pk_table *t, int hlevel, const char *id);

#endif

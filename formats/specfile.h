/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * specfile.h - the spectrum result file: Welch autospectra of the channels
 * of one run, with the settings that produced them and provenance.
 *
 * One HDF5 file per spectrum; the schema (format "ditherlab-spectrum",
 * version 2) is documented in formats/spectrum-file.md, which is the
 * contract for outside readers (h5py, MATLAB).  struct specfile is the
 * in-memory form: analyze/specrun.h fills it from a run file, spf_write
 * stores it, spf_read loads it back (for `ditherlab peaks` on spectrum
 * files), spf_write_csv exports it as a table.  The prefix is spf_, not
 * sf_, which is libsndfile's (the program links both).
 *
 * Arrays are [n_channels][n_lines], row-major, channel index slowest.
 * Amplitudes are in the channel unit ("m/s^2"), PSD in unit^2/Hz.
 */
#ifndef DL_SPECFILE_H
#define DL_SPECFILE_H

#include <hdf5.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "../common/dl.h"
#include "chantab.h"

#define SPF_FORMAT_NAME "ditherlab-spectrum"
#define SPF_FORMAT_VERSION 2 /* 2: provenance in /provenance; 1 (root attributes) is read too */
#define SPF_STR 32
#define SPF_MAX_SEGMENT (1 << 26) /* longest segment, samples (the spectrum command's) */

struct spf_channel {
	int index;          /* channel index in the run file */
	int point;          /* measuring point, 1-based */
	char axis;          /* 'x', 'y', 'z' */
	char name[16];      /* "1x" */
	int64_t n_averages; /* segments averaged */
	int64_t n_skipped;  /* segments skipped because of gaps */
};

struct spf_gyro {
	char name[16];
	char axis; /* sensitive axis */
	double dither_Hz;
};

struct specfile {
	/* settings */
	double sample_rate_Hz;
	double resolution_Hz;
	double fmax_Hz; /* frequency of the last line */
	double overlap;
	char window[SPF_STR];
	char averaging[SPF_STR];
	char detrend[SPF_STR];
	int exp_averages;
	int64_t segment_length;
	int64_t hop;
	double enbw_Hz;
	double nenbw_bins;
	double coherent_gain;
	double window_sum;    /* S1 */
	double window_sum_sq; /* S2 */
	double time_from_s;   /* span of the run analysed */
	double time_to_s;
	char unit[SPF_STR]; /* "m/s^2" */
	/* data */
	size_t n_lines;
	int n_channels;
	int n_gyros;
	double *freq_Hz;        /* n_lines */
	double *peak;           /* peak amplitude */
	double *rms;            /* RMS amplitude */
	double *psd;            /* unit^2/Hz */
	double *asd;            /* unit/sqrt(Hz), or NULL when not stored */
	struct spf_channel *ch; /* n_channels */
	struct spf_gyro gyro[CHT_MAX_GYROS];
	/* provenance */
	char ditherlab_version[SPF_STR];
	char created_utc[40];
	char command_line[1024];
	char source_file[1024];
	char source_sha256[72];
	char run_label[SPF_STR];
	char imu_serial[SPF_STR];
};

/* Allocates the arrays for n_channels x n_lines (asd only if with_asd) and
 * zeroes the rest of *s.  Cannot fail (aborts when out of memory). */
void spf_init(struct specfile *s, int n_channels, size_t n_lines, bool with_asd);

/* Frees the arrays.  Accepts a zeroed struct.  Cannot fail. */
void spf_release(struct specfile *s);

/* Writes s to path (temporary name, renamed when complete).  Fails with
 * DL_EEXIST if path exists and !force.  Returns 0 / on error a DL_E* code. */
int spf_write(const char *path, const struct specfile *s, bool force, struct dl_err *err);

/* Reads a spectrum file.  On error returns DL_EINVAL/DL_EIO with
 * "FILE: problem" in err; s must be released with spf_release in every
 * case.  Returns 0 / on error a DL_E* code. */
int spf_read(const char *path, struct specfile *s, struct dl_err *err);

/* spf_read through a file-access property list (HDF5's core driver with a
 * file image, for the fuzz target).  Same contract as spf_read. */
int spf_read_fapl(const char *path, hid_t fapl, struct specfile *s, struct dl_err *err);

/* True if path is an HDF5 file whose root says format=ditherlab-spectrum.
 * Cannot fail. */
bool spf_probe(const char *path);

/* CSV: a header line "frequency_Hz,<name> <quantity> (<unit>),...", then one
 * row per line.  quantity is "peak", "rms", "psd" or "asd".  Returns 0 / on
 * error a DL_E* code. */
int spf_write_csv(const char *path, const struct specfile *s, const char *quantity, bool force,
		  struct dl_err *err);

/* UFF export: datasets 151 and 164, then one dataset 58 per channel
 * (response node = point, direction +1/2/3 for x/y/z, even abscissa from
 * 0 Hz).  quantity "peak" or "rms" writes function type 12 (spectrum),
 * "psd" type 9 (PSD), ordinate acceleration; ID lines record the
 * quantity, window, ENBW, overlap, averages and source.  binary selects
 * 58b.  Returns 0 / on error a DL_E* code. */
int spf_write_uff(const char *path, const struct specfile *s, const char *quantity, bool binary,
		  bool force, struct dl_err *err);

/* The array for "peak" / "rms" / "psd" / "asd" and its unit, or NULL. */
const double *spf_quantity(const struct specfile *s, const char *quantity, const char **unit);

#endif

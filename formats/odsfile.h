/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * odsfile.h - operating deflection shapes (ODS): per gyro dither
 * frequency, the complex response of every accelerometer channel, and the
 * HDF5 file that stores them (format "ditherlab-ods", formats/ods-file.md).
 *
 * struct ods_set is the one in-memory form every issue-14 tool shares:
 * analyze/ods.h fills it from a run (`ditherlab ods`), ods_file_write
 * stores it, ods_file_read loads it back (for `model torque` and `model
 * fit` given ODS.h5 instead of a run).  It lives in formats/ so that the
 * model layer, which may not include analyze/, can read it.
 *
 * Phase convention: the measured acceleration of a channel is
 *     a(t) = Re(resp e^{i 2 pi f t})      (m/s^2)
 * with resp its complex peak amplitude, the phase taken relative to the
 * gyro's reference channel (whose resp is real and positive).  Only
 * relative phases are measured: the absolute phase of a dither is that of
 * a free-running oscillator.
 */
#ifndef DL_ODSFILE_H
#define DL_ODSFILE_H

#include <complex.h>
#include <hdf5.h>
#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"
#include "chantab.h"

#define ODS_FORMAT_NAME "ditherlab-ods"
#define ODS_FORMAT_VERSION 1
#define ODS_MAX_GYROS CHT_MAX_GYROS
#define ODS_MAX_LINES CHT_MAX_CHANNELS /* channels per gyro */

/* One channel's response at one gyro's frequency. */
struct ods_line {
	char channel[8];     /* "1x" */
	int point;           /* 1-based measuring point */
	char axis;           /* 'x', 'y', 'z' */
	double complex resp; /* m/s^2 peak; phase relative to the gyro's reference */
	double coherence;    /* with the reference channel, 0..1 */
};

/* One gyro's shape. */
struct ods_gyro {
	char name[8];        /* "g1" */
	char axis;           /* the gyro's sensitive (dither) axis, from the channel table */
	double f_nominal_Hz; /* the channel table's dither frequency */
	double f_Hz;         /* the frequency found (largest channel's estimate) */
	int reference;       /* index into line[] of the phase reference */
	int nline;
	struct ods_line *line;    /* nline, in the run's channel order */
	int64_t segments_used;    /* segments free of gaps in every channel */
	int64_t segments_skipped; /* segments touching a gap */
};

struct ods_set {
	int ngyro;
	struct ods_gyro gyro[ODS_MAX_GYROS];
	char run_path[1024]; /* the run analysed, as given */
	char run_sha256[65]; /* its SHA-256 (hex) */
	char run_label[32];  /* the run's label and IMU serial */
	char imu_serial[32];
	char options[512]; /* the settings, as text: "window=hann resolution_Hz=0.5 ..." */
	double sample_rate_Hz;
	double resolution_Hz;
	char window[32];
	int64_t segment_length;
	double time_from_s, time_to_s; /* span of the run analysed */
	/* filled by ods_file_read from the file's /provenance */
	char ditherlab_version[32];
	char created_utc[40];
	char command_line[1024];
};

/* Allocates gyro g's nline lines (zeroed).  Cannot fail. */
void ods_gyro_alloc(struct ods_gyro *g, int nline);

/* Frees the lines; accepts a zeroed set.  Cannot fail. */
void ods_set_release(struct ods_set *s);

/* Index of the line of `channel` ("3y") in g, or -1. */
int ods_find_line(const struct ods_gyro *g, const char *channel);

/*
 * Writes s to path (temporary name, renamed when complete).  `command_line`
 * is recorded in /provenance (NULL: none); the source is s->run_path with
 * s->run_sha256.  DL_EEXIST when path exists and !force.  Returns 0 / on
 * error a DL_E* code with detail in err.
 */
int ods_file_write(const char *path, const struct ods_set *s, bool force, const char *command_line,
		   struct dl_err *err);

/*
 * Reads an ODS file, checking the type, rank and extent of every object
 * and the consistency of the tables (reference in range, coherence in
 * 0..1, finite responses).  On error DL_EINVAL with "FILE: problem"; *out
 * must be released with ods_set_release in every case.
 */
int ods_file_read(const char *path, struct ods_set *out, struct dl_err *err);

/* ods_file_read through a file-access list (a core-driver image, for the
 * fuzz target).  Same contract. */
int ods_file_read_fapl(const char *path, hid_t fapl, struct ods_set *out, struct dl_err *err);

/* True if path is an HDF5 file whose root says format=ditherlab-ods.
 * Cannot fail. */
bool ods_file_probe(const char *path);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * chantab.h - the channel table: which accelerometer axis and which gyro
 * each recorded signal is, and how its raw counts become physical units.
 *
 * The file is INI (parsed by libinih); its syntax is documented in
 * formats/channel-table.md and an example matching the paper's test is
 * testdata/paper-imu.channels.  Accelerometer channels are ordered
 * point 1 x,y,z, point 2 x,y,z, ... (index = 3*(point-1) + axis).
 */
#ifndef DL_CHANTAB_H
#define DL_CHANTAB_H

#include <stdint.h>
#include "../common/dl.h"

#define CHT_MAX_RATE_HZ 1e6 /* highest sample rate a table (and a run) may have */
#define CHT_MAX_POINTS 64
#define CHT_MAX_CHANNELS (3 * CHT_MAX_POINTS)
#define CHT_MAX_GYROS 16
#define CHT_NAME_LEN 32
#define CHT_SIGNAL_LEN 64

#define STANDARD_GRAVITY 9.80665 /* m/s^2 per g */

/* One accelerometer channel. */
struct cht_channel {
	int index; /* 0-based position in the sample rows */
	int point; /* 1-based measuring point */
	char axis; /* 'x', 'y' or 'z' */
	int sign;  /* +1 or -1: sensor axis vs IMU axis */
	double sensitivity_mV_per_g;
	double full_scale_V;   /* ADC input that reads 2^23 counts */
	double position_mm[3]; /* point position in the IMU frame */
	char serial[CHT_NAME_LEN];
	char signal[CHT_SIGNAL_LEN]; /* DBC signal name (default ACC<p>_<X>) */
	int audio_channel;           /* 1-based channel in an audio file */
	char name[16];               /* "1x" */
	double conversion;           /* m/s^2 per count, sign included */
	double offset;               /* m/s^2 added after conversion */
};

/* One ring laser gyro. */
struct cht_gyro {
	int index;        /* 0-based */
	char axis;        /* sensitive (dither) axis 'x','y','z' */
	double dither_Hz; /* nominal dither frequency */
	double scale_arcsec_per_count;
	char serial[CHT_NAME_LEN];
	char signal[CHT_SIGNAL_LEN];
	char name[16]; /* "g1" */
};

struct chantab {
	double sample_rate_Hz; /* accelerometer rate */
	double rlg_rate_Hz;    /* gyro data rate, normally 1 */
	int n_points;
	int n_channels; /* 3 * n_points */
	int n_gyros;
	struct cht_channel ch[CHT_MAX_CHANNELS];
	struct cht_gyro gyro[CHT_MAX_GYROS];
	char *text; /* the file as read, for provenance */
	char path[1024];
};

/*
 * Reads a channel table file.  On error returns a DL_E* code with
 * "FILE:LINE: problem" in err.  The table must be released with
 * cht_release() in every case.
 */
int cht_load(struct chantab *t, const char *path, struct dl_err *err);

/* Same from a memory buffer; `name` is used in messages. */
int cht_parse(struct chantab *t, const char *text, size_t len, const char *name,
	      struct dl_err *err);

/* Frees what cht_load allocated.  Accepts a zeroed table.  Cannot fail. */
void cht_release(struct chantab *t);

/*
 * Parses a channel selection "1x,3z,2" (names, or point numbers for all
 * three axes of a point; duplicates kept once, in the order given) into
 * idx[0..].  Returns how many channels (>= 1), or DL_EINVAL naming the
 * first unknown entry.  Cannot overrun: idx holds CHT_MAX_CHANNELS.
 */
int cht_select(const struct chantab *t, const char *list, int idx[CHT_MAX_CHANNELS],
	       struct dl_err *err);

/* Index of a channel named like "3y" (point 3, axis y), or -1. */
int cht_find_channel(const struct chantab *t, const char *name);

/* Index of the gyro whose sensitive axis is `axis`, or -1. */
int cht_gyro_on_axis(const struct chantab *t, char axis);

/* The highest audio_channel of the table: the channels an audio file
 * recorded with it must have (0 if none is mapped). */
int cht_audio_channels(const struct chantab *t);

/* Conversion factor m/s^2 per count for the given parameters (24-bit ADC,
 * full scale = 2^23 counts).  Cannot fail. */
double cht_conversion(double full_scale_V, double sensitivity_mV_per_g, int sign);

#endif

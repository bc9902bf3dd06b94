/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * import.h - offline acquisition: a recorded candump log or multichannel
 * audio file in, a run file out, through the same decoder and assembler a
 * live capture uses.
 *
 * Nothing is silently lost: every line or frame is stored or counted by
 * cause (formats/runfile.h, enum rf_frame_cause), the first malformed
 * lines and the first example of every other rejection are kept in the run
 * file, gaps are recorded per channel group, and the run file states its
 * completeness.  The output is written under a temporary name and renamed
 * into place only when complete; an existing file is kept unless `force`.
 * With `strict`, the first thing that would be a warning is an error.
 */
#ifndef DL_IMPORT_H
#define DL_IMPORT_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"

struct dl_progress; /* common/progress.h */
#include "../formats/chantab.h"
#include "../formats/dbc.h"
#include "../formats/runfile.h"
#include "assemble.h"

/* The default protocol, the text of formats/ditherlab.dbc compiled in. */
extern const char import_default_dbc[];

struct import_opts {
	const char *source; /* candump log or audio file */
	const char *output; /* run file */
	const struct chantab *t;
	const struct dbc *db;      /* candump and candump side files */
	const char *dbc_name;      /* for provenance: path or "built-in" */
	const char *rlg_file;      /* audio: candump log or CSV of seconds */
	double audio_full_scale_V; /* audio: volts at digital full scale;
				      * 0 = each channel's full_scale_V */
	struct rf_run_info info;
	const char *command_line;
	const char *raw_log; /* capture: its --log, absolute, or NULL */
	struct asm_opts asm_opts;
	bool force, strict;
	bool quiet;                         /* the command's --quiet (its summary); not read here */
	const struct dl_progress *progress; /* NULL: no reports */
	bool dry_run;                       /* candump: decode, assemble and count;
				      * write no run file */
	bool live;                          /* a live capture: the run file is written
				      * in place with SWMR, readable as it grows */
};

struct import_stats {
	uint64_t lines; /* log lines read (candump) */
	uint64_t frames[RF_FRAMES_NCAUSES];
	int64_t rows, seconds; /* accelerometer rows, RLG seconds written */
	int64_t gaps, missing; /* gap records, missing samples (points) */
	int64_t gyro_gaps, missing_seconds;
	uint32_t status_bits; /* OR of the DAQ status words stored */
	bool no_rlg;          /* the source had no RLG data */
	int extra_channels;   /* audio channels not in the table */
	int64_t truncated;    /* audio sample frames the header promised but the file lacks */
	int64_t nan_samples;  /* audio: NaN samples (their point's rows are gaps) */
	int64_t clipped;      /* audio: samples beyond the 24-bit range, clipped */
	char clip_text[RF_STR_TEXT]; /* ... what /quality/rejects says about them */
	double table_rate_Hz;        /* audio: the channel table's rate and the */
	double file_rate_Hz;         /* file's, set when they differ */
	const char *first_bad_file;  /* the file of first_bad_line (a side file) */
	int64_t first_bad_line;      /* first malformed line, or 0 */
	char first_bad[256];         /* its message */
};

/* Imports a candump log.  Returns 0 / on error a DL_E* code with
 * "FILE:LINE: ..." in err (no output file is left behind). */
int import_candump(const struct import_opts *o, struct import_stats *st, struct dl_err *err);

/*
 * Imports an audio file (anything libsndfile reads: WAV, RF64, W64, FLAC,
 * ...; integer or float samples).  File channel i is the channel with
 * audio_channel i (1-based); counts = sample * full_scale / channel
 * full_scale_V * 2^23, so a 24-bit file with the default full scale keeps
 * its integer samples exactly.  RLG data come from o->rlg_file, or are
 * absent (then the run says so: an event and zero gyro completeness).
 * Returns 0 / on error a DL_E* code.
 */
int import_audio(const struct import_opts *o, struct import_stats *st, struct dl_err *err);

/* True if the file name looks like an audio file (.wav .rf64 .w64 .flac
 * .aif .aiff .caf .ogg); otherwise it is taken for a candump log. */
bool import_is_audio(const char *path);

#endif

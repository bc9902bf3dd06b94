/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * specrun.h - spectra of a whole run file, streamed: the glue between the
 * Welch engine (spectrum.h), the run-file reader (formats/runfile.h) and
 * the spectrum result file (formats/specfile.h).
 *
 * specrun_compute() reads the run in blocks of rows, so memory is a few
 * blocks plus one segment per channel whatever the run's length.  When
 * the run file has the standard chunk layout (formats/rfchunks.h) the
 * reading thread only fetches compressed chunks; n_threads workers and the
 * reading thread then inflate them and feed the channels (in groups),
 * taking work items from a shared counter, while the next block is read.
 * Otherwise rf_read_counts() inflates on the reading thread and the
 * workers share the channels.  Both paths give identical results.
 */
#ifndef DL_SPECRUN_H
#define DL_SPECRUN_H

#include <stdbool.h>
#include "../common/progress.h"
#include "../formats/runfile.h"
#include "../formats/specfile.h"
#include "spectrum.h"

/*
 * Fills the settings and the spectra of s (allocated by the caller with
 * spf_init for n channels and spec_plan_lines(p) lines) from a plan and n
 * accumulators, channel i from acc[i].  Channel and provenance fields are
 * left alone.  Cannot fail.
 */
void specrun_collect(struct specfile *s, const struct spec_plan *p, struct spec_acc *const *acc,
		     int n);

struct specrun_opts {
	struct spec_config cfg; /* sample_rate_Hz is taken from the run */
	double from_s;          /* start of the span, seconds (>= 0) */
	double to_s;            /* end of the span; <= 0: end of the run */
	int n_channels;         /* 0: all channels */
	int channels[CHT_MAX_CHANNELS];
	bool with_asd;
	int n_threads;     /* worker threads besides the reading one; 0 means 2 */
	size_t block_rows; /* rows per read; 0: 65536 */
	bool plain_reads;  /* always rf_read_counts (no parallel inflate) */
};

void specrun_opts_defaults(struct specrun_opts *o);

/*
 * Computes the spectra of the selected channels over [from_s, to_s) of
 * the open run `r` into *out (allocated here; release with spf_release in
 * every case).  Provenance fields are filled from the run (source file
 * name from `path`; command line by the caller).  Reports "spectrum PATH"
 * through progress (NULL: no reports).  Returns 0 / on error a DL_E* code
 * with detail in err.
 */
int specrun_compute(struct rf_reader *r, const char *path, const struct specrun_opts *o,
		    struct specfile *out, const struct dl_progress *progress, struct dl_err *err);

#endif

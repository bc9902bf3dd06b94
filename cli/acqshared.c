/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * acqshared.c - what `acquire` and `capture` share, so both read the
 * protocol and report a run the same way: the DBC (a lab's file or the
 * built-in one), and the closing summary on stderr, one warning line per
 * kind of loss or rejection (with counts), then what was written.
 */
#include "acqshared.h"
#include "cli.h"

#include <stdio.h>
#include <string.h>

struct dbc *acq_load_dbc(const char *path)
{
	struct dl_err err = DL_ERR_INIT;
	struct dbc *db = path ? dbc_load(path, &err)
			      : dbc_parse(import_default_dbc, strlen(import_default_dbc),
					  "formats/ditherlab.dbc (built in)", &err);
	if (!db)
		die_err(&err);
	return db;
}


void acq_print_summary(const struct import_opts *o, const struct import_stats *st)
{
	const char *const what[RF_FRAMES_NCAUSES] = {
		NULL,
		"duplicate frames dropped",
		"late frames dropped",
		"frames with IDs not in use ignored",
		"malformed lines/frames rejected",
		"CAN error frames",
		o->live ? "frames dropped by the kernel (socket queue overrun)"
			: "frames dropped before the log (DROPCOUNT)",
	};
	/* an audio file's frames are the RLG side file's */
	const char *frames_file = o->rlg_file && import_is_audio(o->source) ? o->rlg_file
									    : o->source;
	for (int c = 1; c < RF_FRAMES_NCAUSES; c++)
		if (st->frames[c])
			warn("%s: %llu %s", frames_file, (unsigned long long)st->frames[c],
			     what[c]);
	if (st->first_bad_line)
		warn("%s:%lld: first malformed: %s",
		     st->first_bad_file ? st->first_bad_file : o->source,
		     (long long)st->first_bad_line, st->first_bad);
	if (st->file_rate_Hz)
		warn("%s: the file's sample rate %g S/s is not the channel table's %g S/s (%s); the run has the file's rate",
		     o->source, st->file_rate_Hz, st->table_rate_Hz, o->t->path);
	if (st->nan_samples)
		warn("%s: %lld NaN samples (no value): their points' rows are gaps", o->source,
		     (long long)st->nan_samples);
	if (st->clipped)
		warn("%s: %s (recorded in /quality/rejects)", o->source, st->clip_text);
	if (st->gaps)
		warn("%s: %lld gap(s), %lld samples missing (%s)", o->source, (long long)st->gaps,
		     (long long)st->missing,
		     o->dry_run ? "dry run: no run file written" : "recorded in the run file");
	if (st->gyro_gaps)
		warn("%s: %lld RLG gap(s), %lld seconds missing", o->source,
		     (long long)st->gyro_gaps, (long long)st->missing_seconds);
	if (st->status_bits)
		warn("%s: DAQ status bits 0x%X were set (overload or fault; see formats/can-protocol.md)",
		     o->source, st->status_bits);
	if (st->extra_channels)
		warn("%s: %d audio channel(s) not in the channel table ignored", o->source,
		     st->extra_channels);
	if (st->truncated)
		warn("%s: file is truncated: %lld sample frames the header announces are missing",
		     o->source, (long long)st->truncated);
	if (st->no_rlg)
		warn("%s: no RLG data (use --rlg FILE); the run file records it as absent",
		     o->source);
	if (o->quiet)
		return;
	if (o->dry_run)
		fprintf(stderr, "ditherlab: dry run, nothing written: ");
	else
		fprintf(stderr, "ditherlab: wrote %s: ", o->output);
	fprintf(stderr, "%lld rows x %d channels, %lld RLG seconds", (long long)st->rows,
		o->t->n_channels, (long long)st->seconds);
	if (st->lines)
		fprintf(stderr, ", %llu frames stored from %llu %s",
			(unsigned long long)st->frames[RF_FRAMES_STORED],
			(unsigned long long)st->lines, o->live ? "frames received" : "lines");
	fprintf(stderr, "\n");
}

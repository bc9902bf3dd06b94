/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * capture.h - the live capture: SocketCAN frames in, a run file out,
 * through the same decoder and assembler as a candump import.
 *
 * The run file is created once the first sample blocks show the run's
 * first sample (its time is the run's start) and written in place with
 * SWMR: `ditherlab info`, h5py or a spectrum can read it while it grows.
 * Twice a second the complete rows of the reorder window are written and
 * flushed, so a crash or a pulled plug loses less than a second (more,
 * up to the window, only behind a block that has not arrived).  Alongside, every frame received can go to a raw
 * candump log (--log), so even a misconfigured channel table or DBC loses
 * nothing: the log re-imports with `ditherlab acquire --from`.
 *
 * Kernel drops (socket queue overruns), CAN error frames, unknown IDs,
 * duplicates and gaps are counted exactly as an import counts them; link
 * changes are recorded as events.  The capture ends at `duration_s`, or
 * when *stop becomes non-zero (the CLI's SIGINT/SIGTERM handler), and
 * then closes the file cleanly.
 */
#ifndef DL_CAPTURE_H
#define DL_CAPTURE_H

#include <signal.h>
#include "import.h"

struct capture_opts {
	const char *const *ifaces; /* SocketCAN interfaces, e.g. "can0" */
	int n_ifaces;
	const char *raw_log; /* candump log of every frame, or NULL */
	int rcvbuf;          /* socket receive buffer, bytes; 0 = 8 MiB */
	double duration_s;   /* 0: until *stop */
	double wait_s;       /* give up if no sample block comes in
				      * this long (0: wait for ever) */
	volatile sig_atomic_t *stop;
	/* called about once a second with the counts so far (rows, seconds,
	 * gaps and frames by cause in st), e.g. for a status line; may be NULL */
	void (*status)(void *ctx, const struct import_stats *st, double elapsed_s);
	void *status_ctx;
	struct import_opts io; /* output, table, DBC, metadata, window,
				      * force, strict, quiet (source is set here) */
};

/*
 * Captures until the duration is reached or *stop is set.  Returns 0 /
 * on error a DL_E* code with a one-line reason (SocketCAN missing, no
 * such interface, run file exists, no sample block within wait_s, a
 * write error).  A run file already begun is closed cleanly even then,
 * with what was captured.
 */
int capture_run(struct capture_opts *o, struct import_stats *st, struct dl_err *err);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * outfile.h - every output file of ditherlab goes through here, so that
 * one mechanism keeps these promises for every command:
 *
 *   - a crash, a full disk, a signal or a bad input never leaves a
 *     half-written file under the final name: a writer asks
 *     outfile_begin() for a temporary name next to the target (same
 *     directory, so rename(2) is atomic), creates it exclusively
 *     (O_CREAT|O_EXCL|O_NOFOLLOW, or H5F_ACC_EXCL: a symlink planted at
 *     that name is never followed), and calls outfile_commit() at the end
 *     or outfile_abort() on failure;
 *   - an input is never destroyed: an output that is the same file as a
 *     declared input (device and inode, after symlinks) is refused, with
 *     --force or not;
 *   - a device, a FIFO or "-" (stdout) is written directly by writers that
 *     stream, and refused by the others; nothing is ever renamed over one;
 *   - a command checks all its outputs before any work (outfile_claim) and,
 *     with outfile_defer_commits(), renames them into place only when all
 *     of them are complete (outfile_commit_all); a failed command leaves
 *     none of them under a final name;
 *   - temporary files are registered process-wide and removed at exit and
 *     on SIGINT/SIGTERM/SIGHUP/SIGQUIT/SIGPIPE by an async-signal-safe
 *     handler (outfile_install_cleanup).
 *
 * A live SWMR run file is made under a temporary name too and renamed
 * with outfile_commit_now() as soon as readers may follow it.  Outputs
 * written under their final name from the start (the capture's raw log)
 * use outfile_inplace_open(): a symlink there is refused, an existing
 * file removed only with force, and the name created exclusively.  The
 * CLI refuses a symlink at either kind (OF_INPLACE).
 *
 * The registry is not thread-safe: outputs are begun and committed from
 * one thread (worker threads only fill buffers).
 */
#ifndef DL_OUTFILE_H
#define DL_OUTFILE_H

#include <stdbool.h>
#include <stdio.h>
#include "dl.h"

/* How an output is written (outfile_claim, outfile_begin_stream). */
enum {
	OF_FILE = 0,    /* a regular file, temporary name then rename */
	OF_STREAM = 1,  /* sequential writer: a device, FIFO or "-" is written directly */
	OF_INPLACE = 2, /* written under its final name (no symlink, regular file) */
};

struct outfile {
	char final_path[4096];
	char tmp_path[4096]; /* the name to create (final_path when direct) */
	bool active;         /* begun, not yet committed or aborted */
	bool direct;         /* a device, FIFO or stdout: no temporary file */
	int slot;            /* index in the process-wide registry */
};

/* Declares an input of this command: no output may be the same file.
 * A path that does not exist is ignored (opening it will fail later). */
void outfile_add_input(const char *path);

/*
 * Checks an output before any work: refuses an input, a second claim of
 * the same file, an existing file without force, a symlink when in place,
 * and a non-regular file unless OF_STREAM and it is a character device
 * or FIFO.  Returns 0 / DL_EEXIST / DL_EUSAGE (with a one-line reason).
 */
int outfile_claim(const char *path, bool force, unsigned how, struct dl_err *err);

/*
 * Prepares to write `path` (the checks of outfile_claim again).  On
 * success of->tmp_path is a fresh name that does not exist: create it with
 * outfile_fopen()/outfile_open_fd(), or H5Fcreate(..., H5F_ACC_EXCL).
 * Non-regular targets are refused; outfile_begin_stream() writes a
 * character device, FIFO or "-" directly (of->direct).
 */
int outfile_begin(struct outfile *of, const char *path, bool force, struct dl_err *err);
int outfile_begin_stream(struct outfile *of, const char *path, bool force, struct dl_err *err);

/* Creates of->tmp_path exclusively (O_CREAT|O_EXCL|O_NOFOLLOW), or opens
 * the device / duplicates stdout when direct.  NULL / -1 with errno. */
FILE *outfile_fopen(struct outfile *of);
int outfile_open_fd(struct outfile *of);

/*
 * The whole sequence for a writer that streams through stdio, the way
 * every text, CSV, UFF, candump and HTML output is written:
 *
 *     FILE *f = outfile_open_stream(&of, path, force, err);
 *     if (!f) return err->code;
 *     rc = ... fprintf(f, ...) ...;
 *     return outfile_close_stream(&of, f, rc, err);
 *
 * outfile_open_stream is outfile_begin_stream + outfile_fopen: NULL with
 * err set ("PATH: cannot create: REASON") and nothing left behind.
 * outfile_close_stream flushes and closes f, then commits when rc is 0 and
 * every write succeeded, else removes the temporary file.  It returns rc
 * (err is the caller's), DL_EIO ("PATH: write failed: REASON") or the
 * commit's code.
 */
FILE *outfile_open_stream(struct outfile *of, const char *path, bool force, struct dl_err *err);
int outfile_close_stream(struct outfile *of, FILE *f, int rc, struct dl_err *err);

/* fsyncs the temporary file and renames it into place (never over a file
 * that appeared meanwhile unless force).  With outfile_defer_commits() in
 * effect the rename waits for outfile_commit_all().  Returns 0 / on error
 * a DL_E* code (and the temporary file is removed). */
int outfile_commit(struct outfile *of, struct dl_err *err);

/* outfile_commit, renamed at once even when commits are deferred: for a
 * file that readers follow while it is written (a live SWMR run). */
int outfile_commit_now(struct outfile *of, struct dl_err *err);

/* Removes the temporary file, if any.  Safe to call twice.  Cannot fail. */
void outfile_abort(struct outfile *of);

/* With on, outfile_commit() only completes a file and outfile_commit_all()
 * renames every completed one: for commands with several outputs. */
void outfile_defer_commits(bool on);
int outfile_commit_all(struct dl_err *err);

/* Removes every registered temporary file (async-signal-safe), and
 * installs that at exit and on the terminating signals. */
void outfile_cleanup(void);
void outfile_install_cleanup(void);

/* For an in-place output: refuses a symlink or non-regular file, an
 * existing file without force, an input; with force removes the old file.
 * The caller then creates `path` exclusively (O_EXCL / H5F_ACC_EXCL). */
int outfile_inplace_prepare(const char *path, bool force, struct dl_err *err);

/* outfile_inplace_prepare + open(O_CREAT|O_EXCL|O_NOFOLLOW): an fd, or -1
 * with err set. */
int outfile_inplace_open(const char *path, bool force, struct dl_err *err);

/* Calls fn for every temporary file of an interrupted or running write
 * beside `path` (PATH.tmp-PID-...), with the writer's pid and whether
 * that process is still running.  Returns how many there were. */
int outfile_find_temps(const char *path,
		       void (*fn)(const char *tmp, long pid, bool running, void *ctx), void *ctx);

#endif

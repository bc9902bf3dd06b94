/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * workers.h - a process-wide pool of worker threads for parallel loops.
 *
 * Creating and joining threads for every parallel step costs ~30-50 us on
 * the lab's virtual machines, and on a shared machine a new thread may
 * wait milliseconds for a core: a caller that joins it waits that long
 * even when it did all the work itself.  The pool's threads are started
 * once and sleep between jobs, and a job ends as soon as the work is done:
 * threads that wake too late do not take part and are not waited for.
 * Every parallel loop of the library runs here (allan, the spectrum's
 * decode and feed phases); only formats/chunkpack.c keeps threads of its
 * own, because it compresses in the background while its caller goes on,
 * which a loop that returns when done cannot do.
 */
#ifndef DL_WORKERS_H
#define DL_WORKERS_H

/*
 * Runs fn(arg) on the calling thread and on up to threads - 1 pool
 * threads, and returns when every call that started has returned.  The
 * calls must share the work through arg (e.g. an atomic counter of
 * items), so that one of them returning means no item is left to start:
 * a pool thread that wakes after the caller's own call returned does not
 * call fn.  threads <= 1, or a call while another job runs (from fn
 * itself, or from another thread), runs fn(arg) on the caller alone.
 */
void workers_run(void (*fn)(void *arg), void *arg, int threads);

#endif

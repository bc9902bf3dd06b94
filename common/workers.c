/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * workers.c - the worker pool (see workers.h).  One job at a time: a
 * generation counter wakes the sleeping threads, `want` limits how many
 * of them join, `open` closes the job when the caller's share is done and
 * `active` counts the threads still inside fn.
 *
 * After a job a worker watches the counter for SPIN_S before it sleeps:
 * parallel steps usually come in series with short serial work between
 * them, and a sleeping thread takes 10-30 us to wake on an idle machine
 * (milliseconds on a busy one), longer than many of the steps.
 *
 * Not OpenMP (libgomp): a parallel region ends only when every thread of
 * the team has arrived, which is the wait for a late thread that
 * workers.h sets out to avoid.
 */
#include "workers.h"

#include "progress.h"

#include <pthread.h>

#define WORKERS_MAX 15
#define SPIN_S 50e-6

static pthread_mutex_t run_lock = PTHREAD_MUTEX_INITIALIZER; /* one job */
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;     /* the state below */
static pthread_cond_t wake = PTHREAD_COND_INITIALIZER, done = PTHREAD_COND_INITIALIZER;
static int started;
static unsigned long generation; /* changed under lock, read atomically */
static struct {
	void (*fn)(void *);
	void *arg;
	int want, active;
	int open;
} job;

/* waits, unlocked, up to SPIN_S for the generation to move on from seen */
static void spin(unsigned long seen)
{
	double t0 = dl_monotonic();

	while (__atomic_load_n(&generation, __ATOMIC_ACQUIRE) == seen &&
	       dl_monotonic() - t0 < SPIN_S) {
#if defined(__x86_64__) || defined(__i386__)
		__builtin_ia32_pause();
#endif
	}
}

static void *worker(void *unused)
{
	unsigned long seen = 0;

	(void)unused;
	pthread_mutex_lock(&lock);
	for (;;) {
		void (*fn)(void *);
		void *arg;

		if (generation == seen) {
			pthread_mutex_unlock(&lock);
			spin(seen);
			pthread_mutex_lock(&lock);
		}
		while (generation == seen)
			pthread_cond_wait(&wake, &lock);
		seen = generation;
		if (!job.open || job.want == 0)
			continue;
		job.want--;
		job.active++;
		fn = job.fn;
		arg = job.arg;
		pthread_mutex_unlock(&lock);
		fn(arg);
		pthread_mutex_lock(&lock);
		if (--job.active == 0)
			pthread_cond_signal(&done);
	}
	return NULL;
}

void workers_run(void (*fn)(void *arg), void *arg, int threads)
{
	if (threads > WORKERS_MAX + 1)
		threads = WORKERS_MAX + 1;
	if (threads <= 1 || pthread_mutex_trylock(&run_lock)) {
		fn(arg);
		return;
	}
	pthread_mutex_lock(&lock);
	while (started < threads - 1) {
		pthread_t t;

		if (pthread_create(&t, NULL, worker, NULL))
			break; /* fewer helpers; the caller still does all that is left */
		pthread_detach(t);
		started++;
	}
	job.fn = fn;
	job.arg = arg;
	job.want = threads - 1;
	job.open = 1;
	__atomic_store_n(&generation, generation + 1, __ATOMIC_RELEASE);
	pthread_cond_broadcast(&wake);
	pthread_mutex_unlock(&lock);
	fn(arg);
	pthread_mutex_lock(&lock);
	job.open = 0;
	while (job.active)
		pthread_cond_wait(&done, &lock);
	pthread_mutex_unlock(&lock);
	pthread_mutex_unlock(&run_lock);
}

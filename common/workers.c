/*
 * workers.c - the worker pool (see workers.h).  One job at a time: a
 * generation counter wakes the sleeping threads, `want` limits how many
 * of them join, `open` closes the job when the caller's share is done and
 * `active` counts the threads still inside fn.
 */
#include "workers.h"

#include <pthread.h>

#define WORKERS_MAX 15

static pthread_mutex_t run_lock = PTHREAD_MUTEX_INITIALIZER;  /* one job */
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;      /* the state below */
static pthread_cond_t wake = PTHREAD_COND_INITIALIZER, done = PTHREAD_COND_INITIALIZER;
static int started;
static unsigned long generation;
static struct {
	void (*fn)(void *);
	void *arg;
	int want, active;
	int open;
} job;

static void *worker(void *unused)
{
	unsigned long seen = 0;

	(void)unused;
	pthread_mutex_lock(&lock);
	for (;;) {
		void (*fn)(void *);
		void *arg;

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
			break;  /* fewer helpers; the caller still does all that is left */
		pthread_detach(t);
		started++;
	}
	job.fn = fn;
	job.arg = arg;
	job.want = threads - 1;
	job.open = 1;
	generation++;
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

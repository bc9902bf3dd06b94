/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * workers_test.c - the worker pool: every item of a job is done exactly
 * once whatever the thread count, a pool thread really takes part, a call from
 * inside a job and calls from two threads at once run (on the caller)
 * instead of deadlocking, and jobs in a row reuse the pool.
 */
#include "../test.h"
#include "../../common/workers.h"

#include <pthread.h>
#include <stdlib.h>
#include <time.h>

#define ITEMS 4000

struct job {
	size_t next; /* atomic */
	int hits[ITEMS];
	pthread_t who[ITEMS];
	int nested; /* items that start a job of their own */
};

static void slow_item(void)
{
	volatile double s = 0;

	for (int i = 0; i < 300; i++)
		s += i;
}

static void job_fn(void *arg)
{
	struct job *j = arg;
	size_t i;

	while ((i = __atomic_fetch_add(&j->next, 1, __ATOMIC_RELAXED)) < ITEMS) {
		if (j->nested && i % 1000 == 0) {
			struct job *inner = calloc(1, sizeof *inner);

			workers_run(job_fn, inner, 2); /* runs here, on this thread */
			for (int k = 0; k < ITEMS; k++)
				if (inner->hits[k] != 1 ||
				    !pthread_equal(inner->who[k], pthread_self()))
					__atomic_fetch_add(&j->hits[i], 100, __ATOMIC_RELAXED);
			free(inner);
		}
		slow_item();
		j->who[i] = pthread_self();
		__atomic_fetch_add(&j->hits[i], 1, __ATOMIC_RELAXED);
	}
}

/* items done exactly once; returns how many threads did some */
static int check_job(const struct job *j, int *bad)
{
	pthread_t seen[32];
	int ns = 0;

	*bad = 0;
	for (int i = 0; i < ITEMS; i++) {
		int k = 0;

		if (j->hits[i] != 1)
			++*bad;
		while (k < ns && !pthread_equal(seen[k], j->who[i]))
			k++;
		if (k == ns && ns < 32)
			seen[ns++] = j->who[i];
	}
	return ns;
}

TEST(every_item_once_on_any_thread_count)
{
	static const int threads[] = { 1, 2, 4, 0, -3, 40 };

	for (size_t t = 0; t < sizeof threads / sizeof threads[0]; t++)
		for (int rep = 0; rep < 5; rep++) {
			struct job *j = calloc(1, sizeof *j);
			int bad, ns;

			workers_run(job_fn, j, threads[t]);
			ns = check_job(j, &bad);
			ASSERT_MSG(bad == 0, "%d threads: %d items not done exactly once",
				   threads[t], bad);
			if (threads[t] <= 1)
				ASSERT_INT(ns, 1);
			free(j);
		}
}

static int entered;

/* waits (at most 5 s) until a second thread has come in */
static void meet_fn(void *arg)
{
	struct timespec t0, t;

	(void)arg;
	__atomic_fetch_add(&entered, 1, __ATOMIC_SEQ_CST);
	clock_gettime(CLOCK_MONOTONIC, &t0);
	do
		clock_gettime(CLOCK_MONOTONIC, &t);
	while (__atomic_load_n(&entered, __ATOMIC_SEQ_CST) < 2 && t.tv_sec - t0.tv_sec < 5);
}

TEST(a_pool_thread_takes_part)
{
	for (int rep = 0; rep < 3; rep++) {
		entered = 0;
		workers_run(meet_fn, NULL, 2);
		ASSERT_INT(entered, 2);
	}
}

TEST(a_call_inside_a_job_runs_on_its_caller)
{
	struct job *j = calloc(1, sizeof *j);
	int bad;

	j->nested = 1;
	workers_run(job_fn, j, 2);
	check_job(j, &bad);
	ASSERT_INT(bad, 0);
	free(j);
}

static void *caller(void *arg)
{
	workers_run(job_fn, arg, 2);
	return NULL;
}

TEST(two_callers_at_once)
{
	struct job *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
	pthread_t t;
	int bad_a, bad_b;

	ASSERT(pthread_create(&t, NULL, caller, a) == 0);
	caller(b);
	pthread_join(t, NULL);
	check_job(a, &bad_a);
	check_job(b, &bad_b);
	ASSERT_INT(bad_a, 0);
	ASSERT_INT(bad_b, 0);
	free(a);
	free(b);
}

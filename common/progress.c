/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * progress.c - the monotonic clock the library times itself with (the
 * progress interface itself is inline in progress.h).
 */
#include "progress.h"

#include <time.h>

double dl_monotonic(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dl.c - error detail, allocation and time helpers shared by every module.
 */
#include "dl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

int dl_fail(struct dl_err *err, int code, const char *fmt, ...)
{
	if (err) {
		va_list ap;
		va_start(ap, fmt);
		vsnprintf(err->msg, sizeof(err->msg), fmt, ap);
		va_end(ap);
		err->code = code;
	}
	return code;
}

const char *dl_strerror(int code)
{
	switch (code) {
	case DL_OK: return "success";
	case DL_EINVAL: return "invalid input";
	case DL_EIO: return "input/output error";
	case DL_ENOMEM: return "out of memory";
	case DL_EEXIST: return "file exists";
	case DL_EUSAGE: return "usage error";
	}
	return "unknown error";
}

static void out_of_memory(size_t n)
{
	fprintf(stderr, "ditherlab: fatal: out of memory allocating %zu bytes\n", n);
	abort();
}

void *dl_malloc(size_t n)
{
	void *p = malloc(n ? n : 1);
	if (!p)
		out_of_memory(n);
	return p;
}

void *dl_malloc_huge(size_t n)
{
	const size_t huge = 2u << 20;
	void *p = NULL;

	if (n < (8u << 20))
		return dl_malloc(n);
	if (posix_memalign(&p, huge, n))
		out_of_memory(n);
	madvise(p, n, MADV_HUGEPAGE);
	return p;
}

void *dl_calloc(size_t n, size_t size)
{
	void *p = calloc(n ? n : 1, size ? size : 1);
	if (!p)
		out_of_memory(n * size);
	return p;
}

void *dl_realloc(void *p, size_t n)
{
	void *q = realloc(p, n ? n : 1);
	if (!q)
		out_of_memory(n);
	return q;
}

char *dl_strdup(const char *s)
{
	size_t n = strlen(s) + 1;
	char *p = dl_malloc(n);
	memcpy(p, s, n);
	return p;
}

bool dl_strlcpy(char *dst, const char *src, size_t n)
{
	size_t len = strlen(src);
	if (n == 0)
		return len == 0;
	if (len >= n) {
		memcpy(dst, src, n - 1);
		dst[n - 1] = '\0';
		return false;
	}
	memcpy(dst, src, len + 1);
	return true;
}

bool dl_time_from_s(double s, int64_t *ns)
{
	if (!(s >= 0 && s <= (double)DL_TIME_MAX_S)) /* NaN fails too */
		return false;
	*ns = (int64_t)llround(s * 1e9);
	return true;
}

void dl_utc_format(int64_t unix_ns, char iso[40])
{
	time_t s = (time_t)(unix_ns / 1000000000);
	long frac = (long)(unix_ns % 1000000000);
	struct tm tm;
	char date[32];

	if (frac < 0) {
		frac += 1000000000;
		s -= 1;
	}
	gmtime_r(&s, &tm);
	strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%S", &tm);
	if (frac)
		snprintf(iso, 40, "%.20s.%09ldZ", date, frac);
	else
		snprintf(iso, 40, "%.20sZ", date);
}

int64_t dl_realtime_ns(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_REALTIME, &ts);
	return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

void dl_utc_now(char iso[32], int64_t *unix_ns)
{
	char buf[40];
	int64_t ns = dl_realtime_ns();
	dl_utc_format(ns / 1000000000 * 1000000000, buf);
	if (iso)
		dl_strlcpy(iso, buf, 32);
	if (unix_ns)
		*unix_ns = ns;
}

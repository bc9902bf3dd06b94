/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dl.h - what every ditherlab module shares: the version, error codes and
 * the error-detail buffer that library calls fill in.
 *
 * Library functions never print and never exit.  An action returns 0 or a
 * negative DL_E* code; the human-readable detail (file, line, what is wrong)
 * goes into a caller-owned struct dl_err, so two handles in two threads
 * never race on a global errno-like variable (cf. libsndfile's sf_errno).
 * Only code under cli/ turns these into messages and exit codes.  Long
 * work reports how far it has got through the struct dl_progress its
 * caller passes (common/progress.h); cli/progline.c draws the line.
 *
 * Lifecycle names, one meaning each across the library:
 *   X_create / X_destroy  an object in memory the library allocates
 *                         (restab_create, allan_create, synth_create);
 *                         destroy accepts NULL.  Constructors that parse
 *                         say so (dbc_load, dbc_parse) but still pair
 *                         with X_destroy.
 *   X_open / X_close      a handle on a file, socket or device: open an
 *                         existing one (rf_open, cd_open), create a new
 *                         file (rf_create, uff_create, like H5Fcreate);
 *                         close ends either and may fail when writing.
 *   X_init / X_release    a caller-owned struct whose members the library
 *                         allocates (spf_init, cht_release, imu_release).
 *   X_begin / X_end       an operation spanning several calls on a
 *                         caller's struct (outfile_begin ... commit/abort,
 *                         imp_begin ... imp_end, svgplot_begin ... end).
 */
#ifndef DL_H
#define DL_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>

#define DITHERLAB_VERSION "0.1.0"

enum dl_status {
	DL_OK = 0,
	DL_EINVAL = -1, /* bad input: malformed file, value out of range */
	DL_EIO = -2,    /* the operating system or a library failed */
	DL_ENOMEM = -3, /* allocation failed */
	DL_EEXIST = -4, /* output exists and overwriting was not asked for */
	DL_EUSAGE = -5, /* the caller asked for something meaningless */
};

/* Detail of the last failure of a call.  DL_ERR_INIT makes an empty one. */
struct dl_err {
	int code;
	char msg[1024];
};
#define DL_ERR_INIT \
	{ \
		0, "" \
	}

/* Compiles a function once per listed instruction set and picks the best
 * at load time (GCC's function multi-versioning); a macro so that it
 * stands on its own line above the function, where clang-format keeps it. */
#define DL_TARGET_CLONES(...) __attribute__((target_clones(__VA_ARGS__)))

/* Empties err without writing all of msg, as DL_ERR_INIT would: for an
 * error slot declared once per line or frame in a parsing loop. */
static inline void dl_err_reset(struct dl_err *err)
{
	err->code = 0;
	err->msg[0] = 0;
}

/*
 * Record a failure: formats msg printf-style into err (if err is not NULL)
 * and returns code, so callers can write `return dl_fail(err, DL_EINVAL, ...)`.
 */
int dl_fail(struct dl_err *err, int code, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* A short name for a DL_E* code.  Cannot fail. */
const char *dl_strerror(int code);

/* Allocation that never returns NULL for a non-zero size: on failure the
 * process cannot do anything useful, so it aborts with a message. */
void *dl_malloc(size_t n);
void *dl_calloc(size_t n, size_t size);
void *dl_realloc(void *p, size_t n);
/* dl_malloc for large arrays (freed with free()): from 8 MiB up, aligned
 * to 2 MiB and advised to transparent huge pages, so that filling it
 * takes one page fault per 2 MiB instead of per 4 KiB (on the lab's
 * virtual machines a fault costs ~10 us: 80 MB of 4 KiB pages ~0.2 s). */
void *dl_malloc_huge(size_t n);
char *dl_strdup(const char *s);

/* Copy src into dst of size n, always NUL-terminated, truncating.  Returns
 * true if nothing was cut. */
bool dl_strlcpy(char *dst, const char *src, size_t n);

/* Now, in nanoseconds since 1970 (CLOCK_REALTIME, the clock of kernel
 * receive timestamps).  Cannot fail. */
int64_t dl_realtime_ns(void);

/* Current UTC time as ISO 8601 with seconds ("2026-12-14T19:39:27Z") and as
 * Unix nanoseconds. */
void dl_utc_now(char iso[32], int64_t *unix_ns);

/* The span of times ditherlab accepts on input (log time stamps, start
 * times, scenario epochs): 1970-01-01 up to 2200-01-01 UTC.  Anything
 * later would be a typo, and a time plus a run's length then stays far
 * from the int64 nanosecond limit (2262). */
#define DL_TIME_MAX_S 7258118400LL /* 2200-01-01T00:00:00Z */

/* Seconds since 1970 to ns if s is finite and in [0, DL_TIME_MAX_S];
 * false (and *ns untouched) otherwise. */
bool dl_time_from_s(double s, int64_t *ns);

/* ISO 8601 text for a Unix-ns time. */
void dl_utc_format(int64_t unix_ns, char iso[40]);

#endif

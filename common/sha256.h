/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * sha256.h - SHA-256 for provenance: every output records the digest of
 * the inputs it came from, so a report can be traced to the exact
 * recording.  Streaming API (init, update any number of times, final) over
 * OpenSSL's libcrypto, which uses the CPU's SHA instructions: hashing a
 * multi-gigabyte log as it is imported costs well under a second.
 */
#ifndef DL_SHA256_H
#define DL_SHA256_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "dl.h"

struct sha256 {
	void *ctx; /* SHA256_CTX */
};

/* Starts a digest.  Cannot fail (aborts if libcrypto cannot allocate). */
void sha256_init(struct sha256 *s);
void sha256_update(struct sha256 *s, const void *data, size_t n);
/* Writes the digest as 64 lowercase hex digits plus NUL and frees the
 * context; init again to reuse. */
void sha256_final_hex(struct sha256 *s, char hex[65]);
/* Frees an unfinished digest.  Accepts a finished or zeroed one. */
void sha256_discard(struct sha256 *s);

/* Digest of a whole file.  Returns 0 / on error DL_EIO with detail. */
int sha256_file(const char *path, char hex[65], struct dl_err *err);

/* The same, reporting "sha256 PATH" through progress (common/progress.h;
 * NULL: no reports): a multi-gigabyte run takes seconds. */
struct dl_progress;
int sha256_file_progress(const char *path, char hex[65], const struct dl_progress *progress,
			 struct dl_err *err);

#endif

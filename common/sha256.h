/*
 * sha256.h - SHA-256 (FIPS 180-4) for provenance: every output records the
 * digest of the inputs it came from, so a report can be traced to the exact
 * recording.  Streaming API: init, update any number of times, final.
 */
#ifndef DL_SHA256_H
#define DL_SHA256_H

#include <stddef.h>
#include <stdint.h>
#include "dl.h"

struct sha256 {
	uint32_t h[8];
	uint64_t nbytes;
	uint8_t buf[64];
	size_t nbuf;
};

void sha256_init(struct sha256 *s);
void sha256_update(struct sha256 *s, const void *data, size_t n);
/* Writes the digest as 64 lowercase hex digits plus NUL. */
void sha256_final_hex(struct sha256 *s, char hex[65]);

/* Digest of a whole file.  Returns 0 / on error DL_EIO with detail. */
int sha256_file(const char *path, char hex[65], struct dl_err *err);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * sha256.c - SHA-256 through libcrypto (see sha256.h).
 *
 * The low-level SHA256_* calls, not EVP: in OpenSSL 3 the first EVP
 * digest initialises the library context and its default provider
 * (name tables, ~5 ms of CPU), which every small command paid before its
 * first line of work.  SHA256_Update runs the same assembly as EVP (SHA
 * instructions where the CPU has them), so large files hash as fast.
 * OpenSSL 3 marks these calls deprecated, not removed.
 */
#define OPENSSL_SUPPRESS_DEPRECATED
#include "sha256.h"
#include "progress.h"

#include <errno.h>
#include <openssl/sha.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void sha256_init(struct sha256 *s)
{
	SHA256_CTX *c = malloc(sizeof(*c));

	if (!c || SHA256_Init(c) != 1) {
		fprintf(stderr, "ditherlab: fatal: libcrypto cannot start a SHA-256 digest\n");
		abort();
	}
	s->ctx = c;
}

void sha256_update(struct sha256 *s, const void *data, size_t n)
{
	if (s->ctx && n)
		SHA256_Update(s->ctx, data, n);
}

void sha256_final_hex(struct sha256 *s, char hex[65])
{
	static const char digits[] = "0123456789abcdef";
	unsigned char md[SHA256_DIGEST_LENGTH];

	hex[0] = '\0';
	if (!s->ctx)
		return;
	SHA256_Final(md, s->ctx);
	for (int i = 0; i < SHA256_DIGEST_LENGTH; i++) {
		hex[2 * i] = digits[md[i] >> 4];
		hex[2 * i + 1] = digits[md[i] & 15];
	}
	hex[64] = '\0';
	sha256_discard(s);
}

void sha256_discard(struct sha256 *s)
{
	free(s->ctx);
	s->ctx = NULL;
}

int sha256_file(const char *path, char hex[65], struct dl_err *err)
{
	return sha256_file_progress(path, hex, NULL, err);
}

int sha256_file_progress(const char *path, char hex[65], const struct dl_progress *progress,
			 struct dl_err *err)
{
	struct sha256 s;
	struct stat st;
	char buf[1 << 16], label[4200];
	size_t n;
	uint64_t done = 0;
	FILE *f = fopen(path, "rb");

	if (!f)
		return dl_fail(err, DL_EIO, "%s: cannot open: %s", path, strerror(errno));
	snprintf(label, sizeof(label), "sha256 %s", path);
	dl_progress_begin(progress, label, fstat(fileno(f), &st) == 0 ? (uint64_t)st.st_size : 0);
	sha256_init(&s);
	while ((n = fread(buf, 1, sizeof(buf), f)) > 0) {
		sha256_update(&s, buf, n);
		dl_progress_update(progress, done += n);
	}
	dl_progress_end(progress);
	if (ferror(f)) {
		fclose(f);
		sha256_discard(&s);
		return dl_fail(err, DL_EIO, "%s: read error", path);
	}
	fclose(f);
	sha256_final_hex(&s, hex);
	return 0;
}

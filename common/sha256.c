/*
 * sha256.c - SHA-256 through libcrypto's EVP interface (see sha256.h).
 */
#include "sha256.h"

#include <errno.h>
#include <openssl/evp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sha256_init(struct sha256 *s)
{
	EVP_MD_CTX *c = EVP_MD_CTX_new();
	if (!c || EVP_DigestInit_ex(c, EVP_sha256(), NULL) != 1) {
		fprintf(stderr, "ditherlab: fatal: libcrypto cannot start a SHA-256 digest\n");
		abort();
	}
	s->ctx = c;
}

void sha256_update(struct sha256 *s, const void *data, size_t n)
{
	if (s->ctx && n)
		EVP_DigestUpdate(s->ctx, data, n);
}

void sha256_final_hex(struct sha256 *s, char hex[65])
{
	unsigned char md[EVP_MAX_MD_SIZE];
	unsigned int n = 0;

	hex[0] = '\0';
	if (!s->ctx)
		return;
	EVP_DigestFinal_ex(s->ctx, md, &n);
	for (unsigned int i = 0; i < n && i < 32; i++)
		snprintf(hex + 2 * i, 3, "%02x", md[i]);
	sha256_discard(s);
}

void sha256_discard(struct sha256 *s)
{
	if (s->ctx)
		EVP_MD_CTX_free(s->ctx);
	s->ctx = NULL;
}

int sha256_file(const char *path, char hex[65], struct dl_err *err)
{
	struct sha256 s;
	char buf[1 << 16];
	size_t n;
	FILE *f = fopen(path, "rb");

	if (!f)
		return dl_fail(err, DL_EIO, "%s: cannot open: %s", path, strerror(errno));
	sha256_init(&s);
	while ((n = fread(buf, 1, sizeof(buf), f)) > 0)
		sha256_update(&s, buf, n);
	if (ferror(f)) {
		fclose(f);
		sha256_discard(&s);
		return dl_fail(err, DL_EIO, "%s: read error", path);
	}
	fclose(f);
	sha256_final_hex(&s, hex);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * sha256_test.c - SHA-256 against the FIPS 180-4 example digests.
 */
#include "../test.h"
#include "../../common/sha256.h"

#include <stdio.h>

static void digest(const char *text, size_t repeat, char hex[65])
{
	struct sha256 s;
	sha256_init(&s);
	for (size_t i = 0; i < repeat; i++)
		sha256_update(&s, text, strlen(text));
	sha256_final_hex(&s, hex);
}

TEST(fips_180_examples)
{
	char hex[65];
	digest("abc", 1, hex);
	ASSERT_STR(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
	digest("", 1, hex);
	ASSERT_STR(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
	digest("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 1, hex);
	ASSERT_STR(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
	digest("a", 1000000, hex);
	ASSERT_STR(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(file_digest)
{
	char hex[65];
	struct dl_err err = DL_ERR_INIT;
	FILE *f = fopen(test_path("abc"), "w");
	fputs("abc", f);
	fclose(f);
	ASSERT(sha256_file(test_path("abc"), hex, &err) == 0);
	ASSERT_STR(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
	ASSERT(sha256_file(test_path("none"), hex, &err) == DL_EIO);
}

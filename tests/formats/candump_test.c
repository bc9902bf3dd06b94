/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * candump_test.c - the candump line parser on every syntax can-utils'
 * lib.h documents (the examples are from there), the writer's output
 * matching candump -L byte for byte, and the buffered reader on long,
 * blank, CRLF and truncated lines.
 */
#include "../test.h"
#include "../../formats/candump.h"

#include <stdio.h>

static int parse(const char *s, struct cd_frame *f, struct dl_err *err)
{
	uint64_t d = 0;
	return cd_parse_line(s, strlen(s), f, &d, err);
}

TEST(classic_and_extended)
{
	struct cd_frame f;
	struct dl_err err = DL_ERR_INIT;
	ASSERT_INT(parse("(1436509052.249713) vcan0 123#DEADBEEF", &f, &err), CD_FRAME);
	ASSERT(f.ts_sec == 1436509052 && f.ts_nsec == 249713000 && !f.ts_ns_digits);
	ASSERT(!strcmp(f.iface, "vcan0") && f.id == 0x123 && !f.extended && !f.fd);
	ASSERT(f.len == 4 && f.data[0] == 0xde && f.data[3] == 0xef);
	ASSERT_INT(parse("(1.123456789)  can10  12345678#11.22.33 T", &f, &err), CD_FRAME);
	ASSERT(f.extended && f.id == 0x12345678 && f.len == 3 && f.data[2] == 0x33 && f.dir == 'T');
	ASSERT(f.ts_nsec == 123456789 && f.ts_ns_digits);
	ASSERT_INT(parse("(000.000001) can0 00000123#\r", &f, &err), CD_FRAME);
	ASSERT(f.extended && f.id == 0x123 && f.len == 0);
	ASSERT_INT(parse("(1.000001) can0 123#R", &f, &err), CD_FRAME);
	ASSERT(f.rtr && f.len == 0);
	ASSERT_INT(parse("(1.000001) can0 123#r7", &f, &err), CD_FRAME);
	ASSERT(f.rtr && f.len == 7);
	ASSERT_INT(parse("(1.000001) can0 123#R8_9", &f, &err), CD_FRAME);
	ASSERT(f.rtr && f.len == 8 && f.raw_dlc == 9);
	ASSERT_INT(parse("(1.000001) can0 123#1122334455667788_E R", &f, &err), CD_FRAME);
	ASSERT(f.len == 8 && f.raw_dlc == 14 && f.dir == 'R');
	ASSERT_INT(parse("(1.000001) can0 20000080#0000000000000000", &f, &err), CD_FRAME);
	ASSERT(f.error && !f.extended && f.id == 0x80 && f.len == 8);
}

TEST(fd_flags_old_and_new)
{
	struct cd_frame f;
	struct dl_err err = DL_ERR_INIT;
	ASSERT_INT(parse("(1.000001) can0 123##1112233", &f, &err), CD_FRAME);
	ASSERT(f.fd && f.flags == CD_BRS && f.len == 3 && f.data[0] == 0x11);
	ASSERT_INT(parse("(1.000001) can0 123##3", &f, &err), CD_FRAME);
	ASSERT(f.fd && f.flags == 3 && f.len == 0);
	ASSERT_INT(parse("(1.000001) can0 123##5112233", &f, &err), CD_FRAME);
	ASSERT(f.fd && (f.flags & 3) == CD_BRS && (f.flags & CD_FDF));
	char line[200] = "(1.000001) can0 1FFFFFFF##0";
	for (int i = 0; i < 64; i++)
		sprintf(line + strlen(line), "%02X", i);
	ASSERT_INT(parse(line, &f, &err), CD_FRAME);
	ASSERT(f.len == 64 && f.data[63] == 63 && f.extended);
}

/* Long payloads take a 32-digit block path: every digit value in both
 * cases, a bad digit inside a block, and separators and suffixes right
 * after one, against a byte-by-byte reference. */
TEST(long_payloads_every_digit)
{
	static const char digits[] = "0123456789abcdefABCDEF";
	struct cd_frame f;
	struct dl_err err = DL_ERR_INIT;
	char line[300];
	uint8_t want[64];
	for (int rot = 0; rot < 22; rot++) {
		int k = sprintf(line, "(1.000001) can0 123##1");
		for (int i = 0; i < 128; i++) {
			char c = digits[(i * 7 + rot) % 22];
			int v = c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10;
			line[k++] = c;
			want[i / 2] = i % 2 ? (uint8_t)(want[i / 2] | v) : (uint8_t)(v << 4);
		}
		line[k] = 0;
		ASSERT_INT(parse(line, &f, &err), CD_FRAME);
		ASSERT(f.len == 64 && !memcmp(f.data, want, 64));
	}
	/* a non-digit at every place of the first two blocks */
	for (int pos = 0; pos < 64; pos++) {
		int k = sprintf(line, "(1.000001) can0 123##1");
		for (int i = 0; i < 128; i++)
			line[k + i] = i == pos ? (pos % 3 ? 'g' : '/') : 'F';
		line[k + 128] = 0;
		ASSERT_INT(parse(line, &f, &err), DL_EINVAL);
		ASSERT(strstr(err.msg, "bad payload byte") != NULL);
	}
	ASSERT_INT(
		parse("(1.000001) can0 123##10011223344556677.8899AABBCCDDEEFF0011223344556677 T",
		      &f, &err),
		CD_FRAME);
	ASSERT(f.len == 24 && f.data[7] == 0x77 && f.data[8] == 0x88 && f.data[23] == 0x77 &&
	       f.dir == 'T');
	ASSERT_INT(parse("(1.000001) can0 123##100112233445566778899AABBCCDDEEFF", &f, &err),
		   CD_FRAME);
	ASSERT(f.len == 16 && f.data[15] == 0xFF);
}

static void bad(const char *s, const char *want)
{
	struct cd_frame f;
	struct dl_err err = DL_ERR_INIT;
	int rc = parse(s, &f, &err);
	if (rc != DL_EINVAL)
		test_fail_here(__FILE__, __LINE__, "accepted '%s'", s);
	else if (!strstr(err.msg, want))
		test_fail_here(__FILE__, __LINE__, "'%s': error '%s' lacks '%s'", s, err.msg, want);
}

TEST(malformed_lines)
{
	bad("1.000001 can0 123#11", "does not start with '('");
	bad("(1.0001) can0 123#11", "4 decimal places");
	bad("(1.000001) can0 1234#11", "4 hex digits");
	bad("(1.000001) can0 800#11", "above 7FF");
	bad("(1.000001) can0 123#112", "bad payload byte");
	bad("(1.000001) can0 123#112233445566778899", "longer than 8");
	bad("(1.000001) can0 123##8", "flags after '##'");
	bad("(1.000001) can0 123##1112233445566778899", "not a valid FD length");
	bad("(1.000001) can0 123#11_9", "raw DLC");
	bad("(1.000001) can0", "no frame");
	bad("(1.000001) can0 123#11 X", "unexpected text");
	bad("(1.000001) can0 123", "no '#'");
	bad("(1.000001) can0 C0000000#", "flag bits");
	struct cd_frame f;
	uint64_t d = 0;
	struct dl_err err = DL_ERR_INIT;
	const char *dc = "DROPCOUNT: dropped 17 CAN frames on 'can0' socket (total drops 40)";
	ASSERT_INT(cd_parse_line(dc, strlen(dc), &f, &d, &err), CD_DROPCOUNT);
	ASSERT_INT(d, 17);
	ASSERT_INT(cd_parse_line("  \r", 3, &f, &d, &err), CD_BLANK);
}

TEST(writer_matches_candump)
{
	const char *lines[] = {
		"(1436509052.249713) vcan0 123#DEADBEEF\n",
		"(0000000001.000001) can1 12345678#\n",
		"(0000000001.000001) can1 123#R7\n",
		"(0000000001.000001) can1 123#R\n",
		"(0000000001.123456789) can1 123##50011\n",
		"(0000000001.000001) can1 20000080#0000000000000000\n",
		"(0000000001.000001) can1 7FF#1122334455667788_F T\n",
	};
	for (size_t i = 0; i < sizeof(lines) / sizeof(lines[0]); i++) {
		struct cd_frame f;
		struct dl_err err = DL_ERR_INIT;
		uint64_t d;
		ASSERT_MSG(cd_parse_line(lines[i], strlen(lines[i]) - 1, &f, &d, &err) == CD_FRAME,
			   "%s: %s", lines[i], err.msg);
		char out[CD_MAX_LINE];
		size_t n = cd_format_line(out, sizeof(out), &f);
		const char *want = lines[i];
		/* candump pads seconds to 10 digits */
		ASSERT_MSG(n == strlen(want) && !strcmp(out, want), "got %s want %s", out, want);
	}
}

TEST(reader_lines)
{
	const char *p = test_path("r.log");
	FILE *fp = fopen(p, "wb");
	ASSERT(fp);
	fputs("(1.000001) can0 123#11\r\n\n", fp);
	fputs("DROPCOUNT: dropped 3 CAN frames on 'can0' socket (total drops 3)\n", fp);
	for (int i = 0; i < 600; i++)
		fputc('A', fp);
	fputs("\n(1.000002) can0 124#22\ngarbage\n(1.000003) can0 125#3", fp);
	fclose(fp);
	struct dl_err err = DL_ERR_INIT;
	struct cd_reader *r = cd_open(p, &err);
	ASSERT(r);
	struct cd_frame f;
	uint64_t d = 0;
	ASSERT_INT(cd_next(r, &f, &d, &err), CD_FRAME);
	ASSERT(f.id == 0x123 && cd_line(r) == 1);
	ASSERT_INT(cd_next(r, &f, &d, &err), CD_DROPCOUNT);
	ASSERT(d == 3 && cd_line(r) == 3);
	ASSERT_INT(cd_next(r, &f, &d, &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, ":4: line is longer"), "%s", err.msg);
	ASSERT_INT(cd_next(r, &f, &d, &err), CD_FRAME);
	ASSERT(f.id == 0x124 && cd_line(r) == 5);
	ASSERT_INT(cd_next(r, &f, &d, &err), DL_EINVAL);
	ASSERT(cd_line(r) == 6 && !strcmp(cd_line_text(r), "garbage"));
	ASSERT_INT(cd_next(r, &f, &d, &err), DL_EINVAL);
	ASSERT_MSG(strstr(err.msg, ":7: bad payload byte") && strstr(err.msg, "truncated"), "%s",
		   err.msg);
	ASSERT_INT(cd_next(r, &f, &d, &err), 0);
	cd_close(r);
}

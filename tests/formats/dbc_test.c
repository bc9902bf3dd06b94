/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dbc_test.c - the DBC reader against hand-checked layouts: both byte
 * orders (the Motorola example of cantools' motohawk.dbc, whose encoding
 * c0 06 e0 .. is published in the cantools README), signedness, float
 * signals, multiplexing, FD attributes, skipped sections, and errors that
 * name the line.  ditherlab.dbc itself is checked against canmatrix in
 * t020-dbc-canmatrix.sh.
 */
#include "../test.h"
#include "../../formats/dbc.h"

#include <stdio.h>
#include <stdlib.h>

static const char motohawk[] =
	"VERSION \"1.0\"\n"
	"NS_ :\n\tNS_DESC_\n\tCM_\n\tBA_DEF_\n\n"
	"BS_:\n\nBU_: PCM1 FOO\n"
	"BO_ 496 ExampleMessage: 8 PCM1\n"
	" SG_ Enable : 7|1@0+ (1,0) [0|0] \"-\" Vector__XXX\n"
	" SG_ AverageRadius : 6|6@0+ (0.1,0) [0|5] \"m\" Vector__XXX\n"
	" SG_ Temperature : 0|12@0- (0.01,250) [229.52|270.47] \"degK\" PCM1,FOO\n"
	"\n"
	"CM_ \"A network\ncomment over two lines\";\n"
	"CM_ SG_ 496 Temperature \"Temperature with a really long and complicated comment that probably require many many lines in a decently wide terminal\";\n"
	"VAL_ 496 Enable 0 \"Disabled\" 1 \"Enabled\" ;\n"
	"EV_ Foo: 0 [0|1] \"\" 0 1 DUMMY_NODE_VECTOR0 Vector__XXX;\n";

TEST(motorola_motohawk)
{
	struct dl_err err = DL_ERR_INIT;
	struct dbc *db = dbc_parse(motohawk, sizeof(motohawk) - 1, "m.dbc", &err);
	ASSERT_MSG(db, "%s", err.msg);
	ASSERT_INT(dbc_n_messages(db), 1);
	const struct dbc_message *m = dbc_find_message(db, 496, false);
	ASSERT(m && m->size == 8 && !m->fd && !m->extended);
	const struct dbc_signal *t = dbc_message_signal(m, "Temperature");
	const struct dbc_signal *r = dbc_message_signal(m, "AverageRadius");
	const struct dbc_signal *e = dbc_message_signal(m, "Enable");
	ASSERT(t && r && e);
	ASSERT(t->big_endian && t->is_signed && !strcmp(t->unit, "degK"));
	ASSERT(!strcmp(t->receivers, "PCM1,FOO"));
	ASSERT_NEAR(t->min, 229.52, 1e-12);
	ASSERT(t->comment && strstr(t->comment, "complicated"));
	ASSERT(!strcmp(dbc_comment(db), "A network\ncomment over two lines"));
	const uint8_t d[8] = { 0xc0, 0x06, 0xe0, 0, 0, 0, 0, 0 };
	ASSERT_NEAR(dbc_raw_to_phys(t, dbc_get_raw(t, d)), 250.55, 1e-9);
	ASSERT_NEAR(dbc_raw_to_phys(r, dbc_get_raw(r, d)), 3.2, 1e-9);
	ASSERT_INT(dbc_get_raw(e, d), 1);
	ASSERT(!strcmp(dbc_value_text(e, 1), "Enabled"));
	uint8_t w[8] = { 0 };
	dbc_set_raw(e, w, 1);
	dbc_set_raw(r, w, 32);
	dbc_set_raw(t, w, 55);
	ASSERT(!memcmp(w, d, 8));
	/* negative: -1 over 12 bits is all ones */
	dbc_set_raw(t, w, (uint64_t)-1);
	ASSERT_INT(dbc_raw_to_int(t, dbc_get_raw(t, w)), -1);
	ASSERT_INT(w[0], 0xc1);
	ASSERT_INT(w[1], 0xff);
	ASSERT_INT(w[2], 0xe0);
	dbc_destroy(db);
}

static const char fdmux[] =
	"BO_ 2147484672 Big: 64 DAQ\n" /* extended 0x400 */
	" SG_ Mux M : 0|8@1+ (1,0) [0|0] \"\" Vector__XXX\n"
	" SG_ A m1 : 8|24@1- (0.5,-1) [0|0] \"\" Vector__XXX\n"
	" SG_ B m2 : 8|32@1- (1,0) [0|0] \"\" Vector__XXX\n"
	" SG_ F : 400|32@1- (1,0) [0|0] \"\" Vector__XXX\n"
	" SG_ W : 443|64@0+ (1,0) [0|0] \"\" Vector__XXX\n"
	"BO_ 17 Small: 8 DAQ\n"
	" SG_ S : 0|8@1+ (1,0) [0|0] \"\" Vector__XXX\n"
	"BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"r\",\"r\",\"r\",\"r\",\"r\",\"r\",\"r\",\"r\",\"r\",\"r\",\"r\",\"r\",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\n"
	"BA_DEF_ SG_ \"Role\" STRING ;\n"
	"BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n"
	"BA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN\";\n"
	"BA_DEF_DEF_ \"GenMsgCycleTime\" 100;\n"
	"BA_ \"VFrameFormat\" BO_ 17 14;\n"
	"BA_ \"Role\" SG_ 2147484672 Mux \"switch\";\n"
	"SIG_VALTYPE_ 2147484672 F : 1;\n"
	"VAL_TABLE_ Tbl 1 \"one\" 0 \"zero\" ;\n"
	"BO_TX_BU_ 17 : DAQ,FOO;\n";

TEST(fd_extended_mux_float)
{
	struct dl_err err = DL_ERR_INIT;
	struct dbc *db = dbc_parse(fdmux, sizeof(fdmux) - 1, "f.dbc", &err);
	ASSERT_MSG(db, "%s", err.msg);
	const struct dbc_message *m = dbc_find_message(db, 0x400, true);
	ASSERT(m && m->fd && m->size == 64);
	ASSERT(!dbc_find_message(db, 0x400, false));
	const struct dbc_message *s = dbc_find_message(db, 17, false);
	ASSERT(s && s->fd); /* from VFrameFormat = 14 */
	ASSERT(!strcmp(dbc_attr(db, "VFrameFormat", DBC_OBJ_MSG, s, NULL), "StandardCAN_FD"));
	ASSERT(!strcmp(dbc_attr(db, "VFrameFormat", DBC_OBJ_MSG, m, NULL), "StandardCAN"));
	ASSERT(!strcmp(dbc_attr(db, "GenMsgCycleTime", DBC_OBJ_MSG, m, NULL), "100"));
	const struct dbc_signal *mux = dbc_message_signal(m, "Mux");
	const struct dbc_signal *a = dbc_message_signal(m, "A");
	const struct dbc_signal *b = dbc_message_signal(m, "B");
	const struct dbc_signal *f = dbc_message_signal(m, "F");
	const struct dbc_signal *wd = dbc_message_signal(m, "W");
	ASSERT(!strcmp(dbc_attr(db, "Role", DBC_OBJ_SIG, m, mux), "switch"));
	ASSERT(!dbc_attr(db, "Role", DBC_OBJ_SIG, m, a));
	ASSERT(mux->mux_switch && a->mux_value == 1 && b->mux_value == 2);
	uint8_t d[64] = { 0 };
	dbc_set_raw(mux, d, 1);
	dbc_set_raw(a, d, (uint64_t)-8388608);
	ASSERT_INT(d[1], 0x00);
	ASSERT_INT(d[3], 0x80);
	ASSERT(dbc_signal_present(m, a, d) && !dbc_signal_present(m, b, d));
	ASSERT_NEAR(dbc_raw_to_phys(a, dbc_get_raw(a, d)), -8388608 * 0.5 - 1, 0);
	float fv = -1.25f;
	uint32_t u;
	memcpy(&u, &fv, 4);
	dbc_set_raw(f, d, u);
	ASSERT_NEAR(dbc_raw_to_phys(f, dbc_get_raw(f, d)), -1.25, 0);
	ASSERT_INT(d[50], u & 0xff);
	/* a 64-bit Motorola signal spanning 9 bytes (MSB at bit 443) */
	dbc_set_raw(wd, d, UINT64_C(0x8123456789ABCDEF));
	ASSERT(dbc_get_raw(wd, d) == UINT64_C(0x8123456789ABCDEF));
	ASSERT_INT(dbc_raw_to_phys(f, dbc_get_raw(f, d)) == -1.25, 1);
	dbc_destroy(db);
}

static void expect_error(const char *text, const char *want)
{
	struct dl_err err = DL_ERR_INIT;
	struct dbc *db = dbc_parse(text, strlen(text), "bad.dbc", &err);
	if (db)
		test_fail_here(__FILE__, __LINE__, "accepted: %s", text);
	else if (!strstr(err.msg, want))
		test_fail_here(__FILE__, __LINE__, "error '%s' lacks '%s'", err.msg, want);
	dbc_destroy(db);
}

TEST(errors_name_the_line)
{
	expect_error("BO_ 1 M: 8 X\n SG_ S : 60|8@1+ (1,0) [0|0] \"\" X\n",
		     "bad.dbc:2: SG_ S: Intel bits 60|8 run past");
	expect_error("BO_ 1 M: 8 X\n\n SG_ S : 0|8@1+ (1,0 [0|0] \"\" X\n",
		     "bad.dbc:3: SG_: expected ')'");
	expect_error(
		"BO_ 1 M: 8 X\n SG_ S : 3|8@0+ (1,0) [0|0] \"\" X\n SG_ T : 16|4@1+ (1,0) [0|0] \"\" X\n BO_ 2 N: 9 X\n",
		"bad.dbc:4: BO_ N: 9 bytes is not a CAN FD payload length");
	expect_error("BO_ 1 M: 8 X\nCM_ SG_ 1 Nope \"x\";\n",
		     "bad.dbc:2: CM_ SG_ refers to signal Nope");
	expect_error("BO_ 1 M: 8 X\nBO_ 1 N: 8 X\n", "bad.dbc:2: BO_ N: ID 1 is defined twice");
	expect_error("BO_ 4096 M: 8 X\n", "standard ID 0x1000 is above 0x7FF");
	expect_error("CM_ \"unterminated\n\n", "bad.dbc:1: string is not terminated");
	expect_error("SG_ S : 0|8@1+ (1,0) [0|0] \"\" X\n", "bad.dbc:1: SG_ outside a message");
	expect_error("BO_ 1 M: 8 X\n SG_ S m1 : 0|8@1+ (1,0) [0|0] \"\" X\n", "no M signal");
	expect_error("BO_ 1 M: 8 X\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" X\nSIG_VALTYPE_ 1 S : 1;\n",
		     "bad.dbc:2: SG_ S: float signal is 8 bits");
	expect_error("BO_ 1 M: 8 X\n SG_ S : 0|8@2+ (1,0) [0|0] \"\" X\n",
		     "bad.dbc:2: SG_ byte order: 2 is out of range");
	expect_error("BO_ 1 M: 8 X\n 123\n", "bad.dbc:2: expected a DBC keyword");
	/* found by dbc_fuzz: a value description far past int64 was UB */
	expect_error(
		"BO_ 1 M: 8 X\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" X\nVAL_ 1 S\n 7.7e34 \"big\" ;\n",
		"bad.dbc:4: VAL_: value 7.7e+34 is not a 64-bit integer");
	expect_error("BO_ 1 M: 8 X\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" X\nVAL_ 1 S 1.5 \"half\" ;\n",
		     "VAL_: value 1.5 is not a 64-bit integer");
}

static void expect_ok(const char *text)
{
	struct dl_err err = DL_ERR_INIT;
	struct dbc *db = dbc_parse(text, strlen(text), "good.dbc", &err);
	if (!db)
		test_fail_here(__FILE__, __LINE__, "refused (%s): %s", err.msg, text);
	dbc_destroy(db);
}

TEST(overlaps_and_duplicate_names)
{
	/* a channel laid over the sample index would carry index bits */
	expect_error(
		"BO_ 256 A: 8 X\n SG_ IDX : 0|32@1+ (1,0) [0|0] \"\" X\n"
		" SG_ CH : 24|16@1- (1,0) [0|0] \"\" X\n",
		"bad.dbc:3: SG_ CH overlaps SG_ IDX in message A (bit 24)");
	/* Motorola 7|8 is byte 0, as Intel 0|8 */
	expect_error(
		"BO_ 1 M: 8 X\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" X\n SG_ T : 7|8@0+ (1,0) [0|0] \"\" X\n",
		"bad.dbc:3: SG_ T overlaps SG_ S in message M");
	expect_ok(
		"BO_ 1 M: 8 X\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" X\n SG_ T : 15|8@0+ (1,0) [0|0] \"\" X\n");
	/* multiplexed: the same bits for different switch values, not for one */
	const char *mux =
		"BO_ 1 M: 8 X\n SG_ SW M : 0|8@1+ (1,0) [0|0] \"\" X\n"
		" SG_ A m1 : 8|16@1+ (1,0) [0|0] \"\" X\n SG_ B m2 : 8|16@1+ (1,0) [0|0] \"\" X\n";
	expect_ok(mux);
	char buf[512];
	snprintf(buf, sizeof(buf), "%s SG_ C m1 : 20|8@1+ (1,0) [0|0] \"\" X\n", mux);
	expect_error(buf, "bad.dbc:5: SG_ C overlaps SG_ A in message M (bit 20)");
	snprintf(buf, sizeof(buf), "%s SG_ D m7 : 4|8@1+ (1,0) [0|0] \"\" X\n", mux);
	expect_error(buf, "bad.dbc:5: SG_ D overlaps SG_ SW in message M (bit 4)");
	expect_error("BO_ 1 M: 8 X\nBO_ 2 M: 8 X\n",
		     "bad.dbc:2: BO_ M: message name is defined twice (also ID 1 at line 1)");
}

TEST(ditherlab_dbc)
{
	char path[1024];
	snprintf(path, sizeof(path), "%s/formats/ditherlab.dbc", test_srcdir());
	struct dl_err err = DL_ERR_INIT;
	struct dbc *db = dbc_load(path, &err);
	ASSERT_MSG(db, "%s", err.msg);
	ASSERT_INT(dbc_n_messages(db), 11);
	const struct dbc_message *m;
	const struct dbc_signal *s = dbc_find_signal(db, "ACC3_Z_5", &m);
	ASSERT(s && m->id == 0x102 && m->fd && m->size == 64);
	ASSERT_INT(s->start, 48 + 24 * 17);
	ASSERT(!strcmp(dbc_attr(db, "DitherlabRole", DBC_OBJ_SIG, m,
				dbc_message_signal(m, "ACC3_SAMPLE_INDEX")),
		       "sample_index"));
	s = dbc_find_signal(db, "RLG2_ANGLE", &m);
	ASSERT(s && m->id == 0x81 && !m->fd && m->size == 8 && s->is_signed);
	dbc_destroy(db);
}

/* acquire/default_dbc.c is formats/ditherlab.dbc compiled in. */
#include "../../acquire/import.h"
TEST(default_dbc_matches_file)
{
	char path[1024];
	snprintf(path, sizeof(path), "%s/formats/ditherlab.dbc", test_srcdir());
	FILE *f = fopen(path, "rb");
	ASSERT(f);
	static char buf[1 << 17];
	size_t n = fread(buf, 1, sizeof(buf) - 1, f);
	fclose(f);
	buf[n] = 0;
	ASSERT_MSG(!strcmp(buf, import_default_dbc),
		   "acquire/default_dbc.c is stale: regenerate it from formats/ditherlab.dbc");
}

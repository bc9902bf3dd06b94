/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dbctext_test.c - a DBC and a candump log through it as text
 * (report/dbctext.h): every signal field as parsed, frames decoded to
 * physical units, "unknown" and "short" frames, a refused log line passed
 * to the warning callback, a missing log an error, a full disk DL_EIO.
 * canmatrix cross-checks the dump in tests/acquire/t020-dbc-canmatrix.sh.
 */
#include "../test.h"
#include "../../report/dbctext.h"

#include <stdlib.h>

static const char dbc_text[] =
	"VERSION \"\"\n\n"
	"BO_ 256 M1: 2 Vector__XXX\n"
	" SG_ a : 0|8@1+ (0.5,1) [0|128.5] \"m\" Vector__XXX\n"
	" SG_ b : 8|8@1- (1,0) [-128|127] \"\" Vector__XXX\n";

static struct dbc *small_dbc(void)
{
	struct dl_err err = DL_ERR_INIT;
	struct dbc *db = dbc_parse(dbc_text, sizeof dbc_text - 1, "small.dbc", &err);

	if (!db)
		fprintf(stderr, "# %s\n", err.msg);
	return db;
}

static int nwarn;
static void count_warning(void *user, const char *msg)
{
	(void)user;
	(void)msg;
	nwarn++;
}

TEST(dump_lists_every_field)
{
	struct dbc *db = small_dbc();
	char *buf = NULL;
	size_t len = 0;
	FILE *f;

	ASSERT(db);
	f = open_memstream(&buf, &len);
	ASSERT_INT(dbctext_dump(f, db), 0);
	fclose(f);
	ASSERT_MSG(strstr(buf, "message M1 id=0x100 extended=0 fd=0 size=2\n"), "%s", buf);
	ASSERT_MSG(strstr(buf,
			  "  signal a start=0 length=8 order=intel signed=0 float=0 factor=0.5 "
			  "offset=1 min=0 max=128.5 unit=\"m\" mux=-1\n"),
		   "%s", buf);
	ASSERT(strstr(buf, "  signal b start=8 length=8 order=intel signed=1 "));
	free(buf);
	dbc_destroy(db);
}

TEST(log_frames_decoded_to_physical_units)
{
	const char *log = test_path("small.log");
	struct dbc *db = small_dbc();
	struct dl_err err = DL_ERR_INIT;
	char *buf = NULL;
	size_t len = 0;
	FILE *f = fopen(log, "w");

	ASSERT(db && f);
	fputs("(1.000000) can0 100#04FE\n" /* a = 4 * 0.5 + 1 = 3, b = -2 */
	      "(1.100000) can0 200#00\n"   /* not in the DBC */
	      "(1.200000) can0 100#04\n"   /* shorter than M1 */
	      "garbage\n",
	      f);
	fclose(f);
	f = open_memstream(&buf, &len);
	nwarn = 0;
	ASSERT_INT(dbctext_decode_log(f, db, log, count_warning, NULL, &err), 0);
	fclose(f);
	ASSERT_MSG(!strcmp(buf, "1 M1 a=3 b=-2\n2 unknown\n3 M1 short\n"), "%s", buf);
	ASSERT_INT(nwarn, 1);
	free(buf);
	f = fopen("/dev/null", "w");
	ASSERT(dbctext_decode_log(f, db, test_path("none.log"), count_warning, NULL, &err) < 0);
	fclose(f);
	f = fopen("/dev/full", "w");
	setvbuf(f, NULL, _IONBF, 0);
	ASSERT_INT(dbctext_dump(f, db), DL_EIO);
	fclose(f);
	dbc_destroy(db);
}

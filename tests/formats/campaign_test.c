/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * campaign_test.c - the campaign file reader (formats/campaign.c) and the
 * reader of our CSV tables (formats/tablecsv.c): what a good file gives,
 * and the one-line FILE:LINE message every kind of bad one gets.
 */
#include "../test.h"
#include "../../formats/campaign.h"
#include "../../formats/tablecsv.h"

#include <stdlib.h>
#include <string.h>

static struct campaign c;

/* Parses text; returns the message ("" when it parsed). */
static const char *parse(const char *text)
{
	static struct dl_err err;

	dl_err_reset(&err);
	camp_release(&c);
	if (camp_parse(&c, text, strlen(text), "c.ini", "/data", &err) == 0)
		return "";
	return err.msg;
}

TEST(a_whole_campaign_file)
{
	const char *text =
		"; a campaign\n"
		"[campaign]\n"
		"name = Campaign 7\n"
		"catalog = lab.db\n"
		"output = out\n"
		"runs = runs/*.h5 more/*.h5\n"
		"runs = catalog: imu=IMU-1 since=2026-12-01\n"
		"before-label = pre\n"
		"after-label = post\n"
		"confidence = 0.9\n"
		"[spectrum]\n"
		"[peaks]\n"
		"window = flattop\n"
		"search = 4\n"
		"[allan]\n"
		"no-ci =\n";

	ASSERT_STR(parse(text), "");
	ASSERT_STR(c.name, "Campaign 7");
	ASSERT_STR(c.catalog, "lab.db");
	ASSERT_INT(c.nglobs, 1);
	ASSERT_STR(c.glob[0], "runs/*.h5 more/*.h5");
	ASSERT_INT(c.glob_line[0], 6);
	ASSERT(c.query && !strcmp(c.q_imu, "IMU-1") && !strcmp(c.q_since, "2026-12-01"));
	ASSERT_STR(c.before_label, "pre");
	ASSERT(c.confidence == 0.9);
	ASSERT(c.an[CAMP_SPECTRUM].enabled && c.an[CAMP_SPECTRUM].nopts == 0);
	ASSERT(c.an[CAMP_PEAKS].enabled && c.an[CAMP_PEAKS].nopts == 2);
	ASSERT_STR(c.an[CAMP_PEAKS].opt[1].key, "search");
	ASSERT_STR(c.an[CAMP_PEAKS].opt[1].value, "4");
	ASSERT_INT(c.an[CAMP_PEAKS].opt[1].line, 14);
	ASSERT(c.an[CAMP_ALLAN].enabled && !c.an[CAMP_ACCURACY].enabled);
	ASSERT_STR(c.dir, "/data");
}

TEST(explicit_pairs)
{
	ASSERT_STR(parse("[campaign]\ncatalog = a.db\noutput = o\npairs = explicit\n"
			 "[pair t-1]\nbefore = b.h5\nafter = a.h5\n[accuracy]\n"),
		   "");
	ASSERT_INT(c.npairs, 1);
	ASSERT_STR(c.pairs[0].name, "t-1");
	ASSERT_INT(c.pairs[0].before_line, 6);
	ASSERT_STR(c.pairs[0].after, "a.h5");
}

TEST(bad_files_name_their_line)
{
	static const struct {
		const char *text, *msg;
	} bad[] = {
		{ "[campaign]\ncatalog = a.db\noutput = o\nruns = r/*.h5\n[odss]\n",
		  "c.ini:5: unknown analysis [odss] (known: spectrum, allan, ods, peaks, accuracy, "
		  "report; also [campaign] and [pair NAME])" },
		{ "[campaign]\ncatalog = a.db\noutput = o\nruns = r/*.h5\n",
		  "c.ini:1: no analysis: add a section [spectrum], [allan], [ods], [peaks], "
		  "[accuracy] or [report]" },
		{ "[campaign]\noutput = o\nruns = r/*.h5\n[peaks]\n",
		  "c.ini:1: [campaign] needs catalog = FILE.db" },
		{ "[campaign]\ncatalog = a.db\ncatalog = b.db\n", "c.ini:3: catalog given twice" },
		{ "[campaign]\ncatalog = a.db\noutput = o\nruns = r\nconfidence = 1.5\n[peaks]\n",
		  "c.ini:5: confidence: '1.5' must be a number in (0, 1)" },
		{ "[campaign]\ncatalog = a.db\noutput = o\npairs = sometimes\n",
		  "c.ini:4: pairs: 'sometimes' must be by-serial-test or explicit" },
		{ "[campaign]\ncatalog = a.db\noutput = o\nruns = catalog: serial=7\n",
		  "c.ini:4: runs: unknown catalog query key 'serial' (imu, label, test, since)" },
		{ "[campaign]\ncatalog = a.db\noutput = o\nruns = r\n[peaks]\nwindow = a\nwindow = b\n",
		  "c.ini:7: peaks: option 'window' given twice (also line 6)" },
		{ "[campaign]\ncatalog = a.db\noutput = o\nruns = r\n[peaks]\n--window = a\n",
		  "c.ini:6: peaks: '--window' is not an option name (write it without '--')" },
		{ "[campaign]\ncatalog = a.db\noutput = o\npairs = explicit\n[pair a/b]\n",
		  "c.ini:5: pair name 'a/b': use letters, digits, '.', '_' and '-' (it names output "
		  "files)" },
		{ "[campaign]\ncatalog = a.db\noutput = o\npairs = explicit\n[pair p]\nbefore = b.h5\n"
		  "[peaks]\n",
		  "c.ini:5: [pair p] needs both before = RUN and after = RUN" },
		{ "[campaign]\ncatalog = a.db\noutput = o\nruns = r\n[pair p]\nbefore = b\nafter = a\n"
		  "[peaks]\n",
		  "c.ini:5: [pair p] needs pairs = explicit in [campaign]" },
		{ "[peaks]\n", "c.ini:1: no [campaign] section" },
		{ "[campaign]\ncatalog = a.db\nowner = me\n",
		  "c.ini:3: unknown key 'owner' in [campaign] (name, catalog, output, runs, pairs, "
		  "before-label, after-label, confidence)" },
	};

	for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++)
		ASSERT_STR(parse(bad[i].text), bad[i].msg);
	camp_release(&c);
}

TEST(csv_tables_read_back)
{
	const char *text =
		"# Gyro accuracy\n# a note\ninput,gyro,x\n\"a,b.h5\",g1,1.5\n"
		"\"say \"\"hi\"\"\",g2,\r\n\n# Second\nk,v\n1,2\n";
	static const char *const want[] = { "k", "v", NULL };
	struct tcsv t;
	struct dl_err err = DL_ERR_INIT;
	int idx[2];
	const struct tcsv_table *x;

	ASSERT(tcsv_parse(&t, text, strlen(text), "t.csv", &err) == 0);
	ASSERT_INT(t.ntab, 2);
	ASSERT_STR(t.tab[0].title, "Gyro accuracy");
	ASSERT_INT(t.tab[0].nrow, 2);
	ASSERT_STR(tcsv_cell(&t.tab[0], 0, 0), "a,b.h5");
	ASSERT_STR(tcsv_cell(&t.tab[0], 1, 0), "say \"hi\"");
	ASSERT_STR(tcsv_cell(&t.tab[0], 1, 2), "");
	x = tcsv_find(&t, want, idx);
	ASSERT(x == &t.tab[1] && idx[0] == 0 && idx[1] == 1);
	ASSERT_STR(tcsv_cell(x, 0, 1), "2");
	tcsv_release(&t);
}

TEST(bad_csv_names_its_line)
{
	static const struct {
		const char *text, *msg;
	} bad[] = {
		{ "a,b\n1,2\n3\n", "t.csv:3: 1 cells, the header (line 1) has 2" },
		{ "a,b\n\"1,2\n", "t.csv:2: quoted cell never closed" },
		{ "a,b\n\"1\"x,2\n", "t.csv:2: text after a closing quote" },
		{ "a,b\n1\"2,3\n", "t.csv:2: a quote inside an unquoted cell" },
	};

	for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		struct tcsv t;
		struct dl_err err = DL_ERR_INIT;

		ASSERT(tcsv_parse(&t, bad[i].text, strlen(bad[i].text), "t.csv", &err) ==
		       DL_EINVAL);
		ASSERT_STR(err.msg, bad[i].msg);
		tcsv_release(&t);
	}
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * campaign.h - the campaign file (formats/campaign.md): which runs make a
 * test campaign, how they pair into before/after tests, and which
 * analyses run with which options.  INI through formats/inifile, every
 * value kept with its line so that a later check (a glob that matches
 * nothing, an option the analysis does not take) names FILE:LINE.
 *
 * The parser knows the analyses by name and nothing of their options:
 * cli/ checks those against each command's option table.
 */
#ifndef DL_CAMPAIGN_H
#define DL_CAMPAIGN_H

#include <stdbool.h>
#include "../common/dl.h"

/* The analyses, in the order tasks are planned. */
enum camp_kind {
	CAMP_SPECTRUM,
	CAMP_ALLAN,
	CAMP_ODS,
	CAMP_PEAKS,
	CAMP_ACCURACY,
	CAMP_REPORT,
	CAMP_NKINDS
};

/* "spectrum", ...; and whether the analysis takes a before/after pair
 * (else one run). */
const char *camp_kind_name(enum camp_kind k);
bool camp_kind_per_pair(enum camp_kind k);

#define CAMP_MAX_OPTS 32
#define CAMP_MAX_GLOBS 64
#define CAMP_MAX_PAIRS 1024
#define CAMP_VALUE 1024

struct camp_opt {
	char key[64];           /* the command's long option name */
	char value[CAMP_VALUE]; /* as written; "" for a flag */
	int line;
	bool flag; /* set by the caller: the option takes no value */
};

struct camp_analysis {
	bool enabled; /* its section is in the file */
	int line;     /* of the section header */
	int nopts;
	struct camp_opt opt[CAMP_MAX_OPTS];
};

struct camp_pair_spec {
	char name[64];
	char before[CAMP_VALUE], after[CAMP_VALUE];
	int line, before_line, after_line;
};

enum camp_pairing { CAMP_PAIR_AUTO, CAMP_PAIR_EXPLICIT };

struct campaign {
	char path[4096]; /* the file as given */
	char dir[4096];  /* its directory: relative paths start here */
	char name[128];
	char catalog[CAMP_VALUE];
	char output[CAMP_VALUE];
	int nglobs;
	char glob[CAMP_MAX_GLOBS][CAMP_VALUE];
	int glob_line[CAMP_MAX_GLOBS];
	/* runs = catalog query: key=value words (imu, label, test, since) */
	bool query;
	int query_line;
	char q_imu[64], q_label[64], q_test[64], q_since[64];
	enum camp_pairing pairing;
	int pairing_line;
	char before_label[32], after_label[32];
	double confidence; /* of the campaign's Table 10 interval */
	int npairs;
	struct camp_pair_spec *pairs;
	struct camp_analysis an[CAMP_NKINDS];
};

/* Reads a campaign file.  Returns 0 / DL_EINVAL with "FILE:LINE: ..." or
 * DL_EIO.  Release with camp_release in every case. */
int camp_load(struct campaign *c, const char *path, struct dl_err *err);
/* The same from text (name for messages, dir for relative paths). */
int camp_parse(struct campaign *c, const char *text, size_t len, const char *name, const char *dir,
	       struct dl_err *err);
void camp_release(struct campaign *c);

#endif

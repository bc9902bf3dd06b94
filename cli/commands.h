/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * commands.h - every subcommand's entry point and help (its synopsis,
 * option table and examples).  Add a line here and a row in the table of
 * cli/ditherlab.c.
 */
#ifndef DL_COMMANDS_H
#define DL_COMMANDS_H

#include "parseopt.h"

#define DECLARE_CMD(name) \
	int cmd_##name(int argc, char **argv); \
	extern const struct cmd_help cmd_##name##_help


DECLARE_CMD(model);
DECLARE_CMD(report);
DECLARE_CMD(allan);
DECLARE_CMD(accuracy);

DECLARE_CMD(synth);
DECLARE_CMD(info);
DECLARE_CMD(validate);
DECLARE_CMD(spectrum);
DECLARE_CMD(peaks);
DECLARE_CMD(ods);
DECLARE_CMD(acquire);
DECLARE_CMD(capture);
DECLARE_CMD(monitor);

/* campaigns: the run catalog and batch reprocessing */
DECLARE_CMD(catalog);
DECLARE_CMD(campaign);

#endif

/*
 * runinfo.h - the run-metadata options shared by every command that writes
 * a run file (synth, acquire, model simulate):
 *   --imu-serial S --label L --operator NAME --test-number N --location L
 *   --temperature C --description TEXT --start-time ISO8601|UNIX_S
 * Append CLI_RUN_INFO_OPTIONS to a getopt_long option table and pass each
 * option code to cli_run_info_option().
 */
#ifndef DL_CLI_RUNINFO_H
#define DL_CLI_RUNINFO_H

#include <getopt.h>
#include <stdbool.h>
#include "../formats/runfile.h"

enum {
	OPT_RI_IMU_SERIAL = 0x1000,
	OPT_RI_LABEL,
	OPT_RI_OPERATOR,
	OPT_RI_TEST_NUMBER,
	OPT_RI_LOCATION,
	OPT_RI_TEMPERATURE,
	OPT_RI_DESCRIPTION,
	OPT_RI_START_TIME,
};

#define CLI_RUN_INFO_OPTIONS                                               \
	{ "imu-serial", required_argument, NULL, OPT_RI_IMU_SERIAL },      \
	{ "label", required_argument, NULL, OPT_RI_LABEL },                \
	{ "operator", required_argument, NULL, OPT_RI_OPERATOR },          \
	{ "test-number", required_argument, NULL, OPT_RI_TEST_NUMBER },    \
	{ "location", required_argument, NULL, OPT_RI_LOCATION },          \
	{ "temperature", required_argument, NULL, OPT_RI_TEMPERATURE },    \
	{ "description", required_argument, NULL, OPT_RI_DESCRIPTION },    \
	{ "start-time", required_argument, NULL, OPT_RI_START_TIME }

#define CLI_RUN_INFO_USAGE                                                    \
	"run metadata (stored under /run):\n"                                 \
	"    --imu-serial S  --label before|after|...  --operator NAME\n"     \
	"    --test-number N  --location TEXT  --temperature DEG_C\n"         \
	"    --description TEXT  --start-time 2026-12-14T09:30:00Z|UNIX_S\n"

/* Empty metadata (temperature NAN, start time 0 = command's default). */
void cli_run_info_init(struct rf_run_info *ri);

/* Handles option `opt` if it is one of the above; returns false if not.
 * A bad value is a usage error (exit 2) naming `cmd`. */
bool cli_run_info_option(const char *cmd, int opt, const char *arg,
			 struct rf_run_info *ri);

#endif

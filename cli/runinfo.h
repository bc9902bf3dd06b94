/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runinfo.h - the run-metadata options shared by every command that writes
 * a run file (synth, acquire, model simulate):
 *   --imu-serial S --label L --operator NAME --test-number N --location L
 *   --temperature C --description TEXT --start-time ISO8601|UNIX_S
 * Spread RUNINFO_OPTIONS(info) into a command's option table.
 */
#ifndef DL_CLI_RUNINFO_H
#define DL_CLI_RUNINFO_H

#include <stdbool.h>
#include "../formats/runfile.h"
#include "parseopt.h"

/* The run-metadata options as entries of an option table (parseopt.h),
 * for a struct rf_run_info `ri` of static storage. */
#define RUNINFO_OPTIONS(ri) \
	PO_HEAD("run metadata (stored under /run):"), \
		PO_CALL_OPT(0, "imu-serial", &(ri), "S", cli_run_info_string, \
			    "IMU serial number"), \
		PO_CALL_OPT(0, "label", &(ri), "L", cli_run_info_string, "before, after, ..."), \
		PO_CALL_OPT(0, "operator", &(ri), "NAME", cli_run_info_string, \
			    "who ran the test"), \
		PO_CALL_OPT(0, "test-number", &(ri), "N", cli_run_info_string, \
			    "pairs before and after runs"), \
		PO_CALL_OPT(0, "location", &(ri), "TEXT", cli_run_info_string, "where"), \
		PO_DOUBLE_ANY(0, "temperature", &(ri).temperature_C, "DEG_C", \
			      "ambient temperature"), \
		PO_CALL_OPT(0, "description", &(ri), "TEXT", cli_run_info_string, "free text"), \
		PO_CALL_OPT(0, "start-time", &(ri), "T", cli_run_info_time, \
			    "2026-12-14T09:30:00Z or Unix seconds")

po_call_fn cli_run_info_string, cli_run_info_time;

/* Empty metadata (temperature NAN, start time 0 = command's default). */
void cli_run_info_init(struct rf_run_info *ri);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runinfo.c - parsing of the shared run-metadata options (see runinfo.h).
 */
#include "runinfo.h"
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void cli_run_info_init(struct rf_run_info *ri)
{
	memset(ri, 0, sizeof(*ri));
	ri->temperature_C = NAN;
}

static void set_string(const char *cmd, const char *opt, char *dst, size_t n, const char *arg)
{
	if (!dl_strlcpy(dst, arg, n))
		usage_error(cmd, "%s: '%s' is longer than %zu characters", opt, arg, n - 1);
}

/* "2026-12-14T09:30:00Z" (UTC) or seconds since 1970. */
static int64_t parse_time(const char *cmd, const char *arg)
{
	struct tm tm;
	char *end;
	double s;

	int64_t ns;

	memset(&tm, 0, sizeof(tm));
	end = strptime(arg, "%Y-%m-%dT%H:%M:%S", &tm);
	if (end && (*end == 'Z' || *end == '\0') && (!*end || !end[1]))
		s = (double)timegm(&tm);
	else if ((s = strtod(arg, &end)), end == arg || *end)
		usage_error(cmd,
			    "--start-time: '%s' is neither YYYY-MM-DDTHH:MM:SSZ nor Unix seconds",
			    arg);
	if (!dl_time_from_s(s, &ns))
		usage_error(cmd,
			    "--start-time: '%s' is outside 1970-01-01 .. 2200-01-01 (0 .. %lld s)",
			    arg, DL_TIME_MAX_S);
	return ns;
}

void cli_run_info_string(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct rf_run_info *ri = value;
	const char *name = opt + 2;

	if (!strcmp(name, "imu-serial"))
		set_string(cmd, opt, ri->imu_serial, sizeof(ri->imu_serial), arg);
	else if (!strcmp(name, "label"))
		set_string(cmd, opt, ri->label, sizeof(ri->label), arg);
	else if (!strcmp(name, "operator"))
		set_string(cmd, opt, ri->operator_name, sizeof(ri->operator_name), arg);
	else if (!strcmp(name, "test-number"))
		set_string(cmd, opt, ri->test_number, sizeof(ri->test_number), arg);
	else if (!strcmp(name, "location"))
		set_string(cmd, opt, ri->location, sizeof(ri->location), arg);
	else
		set_string(cmd, opt, ri->description, sizeof(ri->description), arg);
}

void cli_run_info_time(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct rf_run_info *ri = value;

	(void)opt;
	ri->start_unix_ns = parse_time(cmd, arg);
	ri->start_given = true;
}

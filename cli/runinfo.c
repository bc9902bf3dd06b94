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

static void set_string(const char *cmd, const char *opt, char *dst,
		       size_t n, const char *arg)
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
		usage_error(cmd, "--start-time: '%s' is neither YYYY-MM-DDTHH:MM:SSZ nor Unix seconds", arg);
	if (!dl_time_from_s(s, &ns))
		usage_error(cmd, "--start-time: '%s' is outside 1970-01-01 .. 2200-01-01 (0 .. %lld s)",
			    arg, DL_TIME_MAX_S);
	return ns;
}

bool cli_run_info_option(const char *cmd, int opt, const char *arg,
			 struct rf_run_info *ri)
{
	switch (opt) {
	case OPT_RI_IMU_SERIAL:
		set_string(cmd, "--imu-serial", ri->imu_serial, sizeof(ri->imu_serial), arg);
		return true;
	case OPT_RI_LABEL:
		set_string(cmd, "--label", ri->label, sizeof(ri->label), arg);
		return true;
	case OPT_RI_OPERATOR:
		set_string(cmd, "--operator", ri->operator_name, sizeof(ri->operator_name), arg);
		return true;
	case OPT_RI_TEST_NUMBER:
		set_string(cmd, "--test-number", ri->test_number, sizeof(ri->test_number), arg);
		return true;
	case OPT_RI_LOCATION:
		set_string(cmd, "--location", ri->location, sizeof(ri->location), arg);
		return true;
	case OPT_RI_DESCRIPTION:
		set_string(cmd, "--description", ri->description, sizeof(ri->description), arg);
		return true;
	case OPT_RI_TEMPERATURE:
		ri->temperature_C = cli_double(cmd, "--temperature", arg);
		return true;
	case OPT_RI_START_TIME:
		ri->start_unix_ns = parse_time(cmd, arg);
		ri->start_given = true;
		return true;
	}
	return false;
}

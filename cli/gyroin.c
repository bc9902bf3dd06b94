/*
 * gyroin.c - shared gyro input options and loading.  See gyroin.h.
 */
#include "gyroin.h"
#include "cli.h"

#include <stdlib.h>
#include <string.h>

bool gyroin_option(struct gyroin *g, const char *cmd, int opt, const char *arg)
{
	switch (opt) {
	case 'R':
		g->so.rate_Hz = cli_double(cmd, "--rate", arg);
		if (!(g->so.rate_Hz > 0))
			usage_error(cmd, "--rate must be positive");
		return true;
	case 'U':
		if ((g->so.units = gyroseries_units_parse(arg)) < 0)
			usage_error(cmd, "--units must be deg/h, deg/s, arcsec or counts");
		return true;
	case 'S':
		g->so.scale = cli_double(cmd, "--scale", arg);
		if (g->so.scale == 0)
			usage_error(cmd, "--scale must not be zero");
		return true;
	case 'C':
		g->so.column = arg;
		return true;
	case 'g':
		g->gyro = arg;
		return true;
	}
	return false;
}

void gyroin_load(const struct gyroin *g, const char *path,
		 struct gyro_series **s, int *n)
{
	struct dl_err err = DL_ERR_INIT;
	char *end;
	long k;

	if (gyroseries_load(path, &g->so, s, n, &err))
		die_err(&err);
	if (!g->gyro)
		return;
	k = strtol(g->gyro, &end, 10);
	if (!*end && k >= 1 && k <= *n) {
		k--;
	} else {
		for (k = 0; k < *n && strcmp((*s)[k].name, g->gyro); k++)
			;
		if (k == *n) {
			gyroseries_destroy(*s, *n);
			die("%s: no gyro '%s' (it has %d)", path, g->gyro, *n);
		}
	}
	if (k) {
		struct gyro_series t = (*s)[0];
		(*s)[0] = (*s)[k];
		(*s)[k] = t;
	}
	for (int i = 1; i < *n; i++)
		free((*s)[i].rate);
	*n = 1;
}

bool gyroin_run_info(const char *path, struct rf_run_info *out)
{
	struct dl_err err = DL_ERR_INIT;
	struct rf_reader *r;

	memset(out, 0, sizeof *out);
	if (!gyroseries_is_hdf5(path) || !(r = rf_open(path, 0, &err)))
		return false;
	*out = rf_meta(r)->run;
	rf_close_reader(r);
	return true;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * gyroin.c - shared gyro input options and loading.  See gyroin.h.
 */
#include "gyroin.h"
#include "cli.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

void gyroin_select(const char *cmd, const char *opt, const char *arg, void *value)
{
	struct gyroin *g = value;
	char buf[256], *f[16];
	int n;

	dl_strlcpy(buf, arg, sizeof buf);
	n = cli_split(buf, ',', f, 16);
	g->n_gyro = 0;
	for (int i = 0; i < n; i++)
		g->gyro[g->n_gyro++] = cli_gyro(cmd, opt, f[i], -1, false);
}

void gyroin_units(const char *cmd, const char *opt, const char *arg, void *value)
{
	if ((*(int *)value = gyroseries_units_parse(arg)) < 0)
		usage_error(cmd, "%s must be deg/h, deg/s, arcsec or counts", opt);
}

void gyroin_scale(const char *cmd, const char *opt, const char *arg, void *value)
{
	if ((*(double *)value = cli_double(cmd, opt, arg)) == 0)
		usage_error(cmd, "%s must not be zero", opt);
}

void gyroin_check_old_f(const char *cmd, char **inputs, int n, bool force)
{
	for (int i = 0; force && i < n; i++)
		if ((!strcasecmp(inputs[i], "md") || !strcasecmp(inputs[i], "csv") ||
		     !strcasecmp(inputs[i], "json")) &&
		    access(inputs[i], F_OK))
			usage_error(cmd, "-f is --force now; the table format is --format %s",
				    inputs[i]);
}

void gyroin_load(const struct gyroin *g, const char *path, struct gyro_series **s, int *n)
{
	struct dl_err err = DL_ERR_INIT;
	struct gyro_series *all;
	int na;

	if (gyroseries_load(path, &g->so, &all, &na, &err))
		die_err(&err);
	if (!g->n_gyro) {
		*s = all;
		*n = na;
		return;
	}
	for (int i = 0; i < g->n_gyro; i++)
		if (g->gyro[i] >= na) {
			gyroseries_destroy(all, na);
			die("%s: no gyro 'g%d' (it has %d)", path, g->gyro[i] + 1, na);
		}
	/* the selected ones first, in the order given; the rest freed */
	*s = dl_calloc(g->n_gyro, sizeof **s);
	for (int i = 0; i < g->n_gyro; i++) {
		struct gyro_series *a = &all[g->gyro[i]];
		const double *was = NULL;

		for (int j = 0; j < i; j++) /* named twice: a copy */
			if (g->gyro[j] == g->gyro[i])
				was = (*s)[j].rate;
		(*s)[i] = *a;
		a->rate = NULL; /* moved, not copied: the series may be large */
		if (was) {
			(*s)[i].rate = dl_malloc((a->n ? a->n : 1) * sizeof *was);
			memcpy((*s)[i].rate, was, a->n * sizeof *was);
		}
	}
	*n = g->n_gyro;
	gyroseries_destroy(all, na);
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

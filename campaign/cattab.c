/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * cattab.c - the catalog's runs and results as tables (cattab.h).
 */
#include "cattab.h"
#include "../formats/provenance.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void cattab_cell(struct cattab_row *r, const char *fmt, ...)
{
	char cell[8192];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(cell, sizeof cell, fmt, ap);
	va_end(ap);
	for (char *s = cell; *s; s++)
		if (*s == '\t' || *s == '\n')
			*s = ' ';
	if (r->len < sizeof r->buf)
		r->len += (size_t)snprintf(r->buf + r->len, sizeof r->buf - r->len, "%s%s",
					   r->n ? "\t" : "", cell);
	r->n++;
}

void cattab_add(struct restab *t, struct cattab_row *r)
{
	restab_row(t, "%s", r->buf);
	r->len = 0;
	r->n = 0;
	r->buf[0] = 0;
}

/* The union of the channel groups of the listed runs, in order of first
 * appearance (P1.., then G1..): one column each. */
struct lister {
	struct cat_run *runs;
	int n;
	char groups[CAT_MAX_GROUPS * 2][16];
	int ngroups;
};

static int collect(const struct cat_run *r, void *ctx)
{
	struct lister *l = ctx;

	l->runs = dl_realloc(l->runs, (size_t)(l->n + 1) * sizeof *l->runs);
	l->runs[l->n++] = *r;
	for (int g = 0; g < r->n_groups; g++) {
		int k;

		for (k = 0; k < l->ngroups; k++)
			if (!strcmp(l->groups[k], r->group[g]))
				break;
		if (k == l->ngroups && l->ngroups < CAT_MAX_GROUPS * 2)
			dl_strlcpy(l->groups[l->ngroups++], r->group[g], 16);
	}
	return 0;
}

static const char *const run_cols[] = {
	"path",     "sha256",    "size",       "imu_serial",     "label",       "test",
	"operator", "start_utc", "duration_s", "sample_rate_Hz", "rlg_rate_Hz", "channels",
	"gyros",    "gyro_axes", "gaps",       "closed_cleanly", "writing",     "indexed_utc",
};
#define NRUNCOLS ((int)(sizeof run_cols / sizeof run_cols[0]))

int cattab_list(FILE *f, struct cat_db *db, const struct cat_filter *flt, enum restab_format fmt,
		const char *command_line, struct dl_err *err)
{
	struct lister l = { 0 };
	const char *cols[NRUNCOLS + CAT_MAX_GROUPS * 2];
	struct restab *t;
	struct cattab_row row = { .len = 0 };
	struct provenance prov = { .command_line = command_line, .source_kind = "catalog" };
	int n = cat_list_runs(db, flt, collect, &l, err), rc = 0;

	if (n < 0)
		return n;
	for (int c = 0; c < NRUNCOLS; c++)
		cols[c] = run_cols[c];
	for (int g = 0; g < l.ngroups; g++)
		cols[NRUNCOLS + g] = l.groups[g];
	t = restab_create("Runs", NRUNCOLS + l.ngroups, cols);
	restab_note(t,
		    "completeness per channel group (P: measuring point, G: gyro) as a fraction");
	for (int i = 0; i < l.n; i++) {
		const struct cat_run *r = &l.runs[i];

		cattab_cell(&row, "%s", r->path);
		cattab_cell(&row, "%s", r->sha256);
		cattab_cell(&row, "%lld", (long long)r->size);
		cattab_cell(&row, "%s", r->imu_serial);
		cattab_cell(&row, "%s", r->label);
		cattab_cell(&row, "%s", r->test_number);
		cattab_cell(&row, "%s", r->operator_name);
		cattab_cell(&row, "%s", r->start_utc);
		cattab_cell(&row, "%.17g", r->duration_s);
		cattab_cell(&row, "%.17g", r->sample_rate_Hz);
		cattab_cell(&row, "%.17g", r->rlg_rate_Hz);
		cattab_cell(&row, "%d", r->n_channels);
		cattab_cell(&row, "%d", r->n_gyros);
		cattab_cell(&row, "%s", r->gyros);
		cattab_cell(&row, "%d", r->n_gaps);
		cattab_cell(&row, "%s", r->closed_cleanly ? "yes" : "no");
		cattab_cell(&row, "%s", r->writing ? "yes" : "no");
		cattab_cell(&row, "%s", r->indexed_utc);
		for (int g = 0; g < l.ngroups; g++) {
			int k;

			for (k = 0; k < r->n_groups; k++)
				if (!strcmp(r->group[k], l.groups[g]))
					break;
			if (k < r->n_groups)
				cattab_cell(&row, "%.17g", r->completeness[k]);
			else
				cattab_cell(&row, "%s", "");
		}
		cattab_add(t, &row);
	}
	if (restab_print(f, fmt, &t, 1, &prov))
		rc = dl_fail(err, DL_EIO, "cannot write the list");
	restab_destroy(t);
	free(l.runs);
	return rc ? rc : n;
}

struct shower {
	FILE *f;
	const char *sha;
	int n;
};

static int show_result(const struct cat_result *r, void *ctx)
{
	struct shower *s = ctx;

	for (int i = 0; i < r->n_inputs; i++)
		if (!strcmp(r->inputs[i].sha256, s->sha)) {
			fprintf(s->f, "  %s  %-10s exit %d  %.2f s  %s  %s\n", r->started_utc,
				r->task, r->exit_status, r->wall_s, r->output,
				r->exit_status ? r->error : r->output_sha256);
			s->n++;
			break;
		}
	return 0;
}

int cattab_show(FILE *f, struct cat_db *db, const char *key, struct dl_err *err)
{
	struct cat_run r;
	struct shower s = { f, r.sha256, 0 };
	int found = cat_find_run(db, key, &r, err), n;

	if (found <= 0)
		return found;
	fprintf(f,
		"path            %s\nsha256          %s\nsize            %lld bytes\n"
		"imu serial      %s\nlabel           %s\ntest number     %s\noperator        %s\n"
		"start           %s\nduration        %.3f s\nrates           %g S/s, RLG %g S/s\n"
		"channels        %d\ngyros           %d (%s)\ngaps            %d\n"
		"closed cleanly  %s%s\nindexed         %s\ncompleteness   ",
		r.path, r.sha256, (long long)r.size, r.imu_serial, r.label, r.test_number,
		r.operator_name, r.start_utc, r.duration_s, r.sample_rate_Hz, r.rlg_rate_Hz,
		r.n_channels, r.n_gyros, r.gyros, r.n_gaps, r.closed_cleanly ? "yes" : "no",
		r.writing ? " (a writer had it open: indexed as it was)" : "", r.indexed_utc);
	for (int g = 0; g < r.n_groups; g++)
		fprintf(f, " %s %.4f", r.group[g], r.completeness[g]);
	fprintf(f, "\nresults made from it:\n");
	if ((n = cat_list_results(db, NULL, show_result, &s, err)) < 0)
		return n;
	if (!s.n)
		fprintf(f, "  none\n");
	return ferror(f) ? dl_fail(err, DL_EIO, "cannot write") : 1;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * finish.c - the campaign tables as the last step of a campaign
 * (plan.h): gathered from the pair results the catalog holds as current,
 * written through common/outfile, and recorded in the catalog with a key
 * over the pair outputs' SHA-256s, so that an unchanged campaign does not
 * even rewrite them.  This is what the Slurm dependent job runs
 * (`campaign --finish`).
 */
#include "plan.h"
#include "tables.h"
#include "../common/outfile.h"
#include "../common/progress.h"
#include "../common/sha256.h"
#include "../formats/provenance.h"

#include <stdlib.h>
#include <string.h>

static const char *const fin_ext[CAMP_FINISH_OUTPUTS] = { "md", "csv", "json", "html" };

/* The task of `kind` for pair i, or NULL when there is none. */
static const struct camp_task *pair_task(const struct camp_plan *p, enum camp_kind kind, int i)
{
	for (int k = 0; k < p->ntasks; k++)
		if (p->tasks[k].kind == kind && p->tasks[k].pair == i)
			return &p->tasks[k];
	return NULL;
}

/* The current output of a pair's task and its SHA-256, else NULL. */
static const char *current(struct cat_db *db, const struct camp_task *t, char sha[65],
			   struct dl_err *err)
{
	struct cat_result r = { 0 };
	const char *out = NULL;

	sha[0] = 0;
	if (t && t->state == CAMP_UPTODATE &&
	    cat_result_by_key(db, t->key, t->output, &r, err) > 0) {
		dl_strlcpy(sha, r.output_sha256, 65);
		out = t->output;
	}
	cat_result_release(&r);
	return out;
}

/* The pairs' inputs to the tables, with the finish key over them. */
static struct ctab_pair *gather(struct camp_plan *p, struct cat_db *db, struct camp_finish *fin,
				struct cat_result *rec, struct dl_err *err)
{
	struct ctab_pair *v = dl_calloc((size_t)(p->npairs + 1), sizeof *v);
	struct sha256 key;
	char conf[64];
	size_t len = 0;

	sha256_init(&key);
	sha256_update(&key, "ditherlab " DITHERLAB_VERSION " campaign",
		      sizeof("ditherlab " DITHERLAB_VERSION " campaign"));
	snprintf(conf, sizeof conf, "%.17g", p->cf->confidence);
	sha256_update(&key, conf, strlen(conf) + 1);
	sha256_update(&key, p->cf->name, strlen(p->cf->name) + 1);
	fin->missing = 0;
	fin->missing_text[0] = 0;
	for (int i = 0; i < p->npairs; i++) {
		const struct camp_run *b = &p->runs[p->pairs[i].before];
		static const enum camp_kind kinds[3] = { CAMP_PEAKS, CAMP_ACCURACY, CAMP_REPORT };
		const char **slot[3] = { &v[i].peaks_csv, &v[i].accuracy_csv, &v[i].report_html };

		v[i].name = p->pairs[i].name;
		v[i].imu_serial = b->cat.imu_serial;
		v[i].test = b->cat.test_number;
		sha256_update(&key, v[i].name, strlen(v[i].name) + 1);
		for (int k = 0; k < 3; k++) {
			const struct camp_task *t = pair_task(p, kinds[k], i);
			char sha[65];

			*slot[k] = current(db, t, sha, err);
			if (err->code) {
				free(v);
				sha256_discard(&key);
				return NULL;
			}
			sha256_update(&key, sha[0] ? sha : "-", sha[0] ? 65 : 2);
			if (*slot[k] && rec)
				cat_result_add_input(rec, *slot[k], sha);
			if (t && !*slot[k] && k < 2) {
				fin->missing++;
				if (len < sizeof fin->missing_text - 200)
					len += (size_t)snprintf(fin->missing_text + len,
								sizeof fin->missing_text - len,
								"%s%s", len ? ", " : "", t->id);
			}
		}
	}
	sha256_final_hex(&key, fin->key);
	return v;
}

static bool intact(const struct cat_result *r)
{
	int64_t size, mtime, ino;
	struct dl_err e = DL_ERR_INIT;

	return cat_stat(r->output, &size, &mtime, &ino, &e) == 0 && size == r->output_size &&
	       mtime == r->output_mtime_ns;
}

int camp_finish_check(struct camp_plan *p, struct cat_db *db, struct camp_finish *fin,
		      struct dl_err *err)
{
	struct cat_result r = { 0 };
	struct ctab_pair *v;
	int found = 0;

	memset(fin, 0, sizeof *fin);
	fin->applicable = p->cf->an[CAMP_PEAKS].enabled || p->cf->an[CAMP_ACCURACY].enabled;
	if (!fin->applicable) {
		fin->state = CAMP_UPTODATE;
		dl_strlcpy(fin->reason, "no [peaks] or [accuracy] analysis: no campaign tables",
			   sizeof fin->reason);
		return 0;
	}
	for (int k = 0; k < CAMP_FINISH_OUTPUTS; k++)
		snprintf(fin->output[k], sizeof fin->output[k], "%.4000s/campaign.%s", p->outdir,
			 fin_ext[k]);
	if (!(v = gather(p, db, fin, NULL, err)))
		return err->code;
	free(v);
	fin->state = CAMP_UPTODATE;
	dl_strlcpy(fin->reason, "up to date", sizeof fin->reason);
	for (int k = 0; k < CAMP_FINISH_OUTPUTS && fin->state == CAMP_UPTODATE; k++) {
		if ((found = cat_result_by_key(db, fin->key, fin->output[k], &r, err)) < 0)
			break;
		if (!found || !intact(&r)) {
			fin->state = CAMP_TODO;
			dl_strlcpy(fin->reason,
				   found ? "output missing or changed since it was made"
					 : "new, or a pair result changed",
				   sizeof fin->reason);
		}
	}
	cat_result_release(&r);
	return found < 0 ? found : 0;
}

/* Writes output k of the tables. */
static int write_one(int k, const char *path, const struct ctab *t, const struct camp_plan *p,
		     const struct ctab_pair *v, const struct provenance *prov, struct dl_err *err)
{
	static const enum restab_format fmts[3] = { RESTAB_MD, RESTAB_CSV, RESTAB_JSON };
	struct outfile of;
	FILE *f = outfile_open_stream(&of, path, true, err);
	int rc;

	if (!f)
		return err->code;
	rc = k < 3 ? ctab_write(f, fmts[k], t, prov)
		   : ctab_write_html(f, t, p->cf->name[0] ? p->cf->name : p->campaign_path, v,
				     p->npairs, p->outdir, prov);
	if ((rc = outfile_close_stream(&of, f, rc ? DL_EIO : 0, err)))
		return rc == DL_EIO && !err->code ? dl_fail(err, DL_EIO, "%s: write failed", path)
						  : rc;
	/* the catalog records it now, so it goes into place now */
	return outfile_commit_all(err);
}

int camp_finish_run(struct camp_plan *p, struct cat_db *db, struct camp_finish *fin,
		    const char *command_line, struct dl_err *err)
{
	struct cat_result rec = { 0 };
	struct ctab t;
	struct provenance prov = { .command_line = command_line, .source_kind = "campaign" };
	struct ctab_pair *v;
	char started[32];
	double t0 = dl_monotonic();
	int rc = 0;

	if (!fin->applicable)
		return 0;
	dl_utc_now(started, &(int64_t){ 0 });
	if (!(v = gather(p, db, fin, &rec, err)))
		return err->code;
	for (int i = 0; i < rec.n_inputs; i++)
		prov_add_source(&prov, rec.inputs[i].path, rec.inputs[i].sha256);
	if ((rc = ctab_build(&t, v, p->npairs, p->cf->confidence, err)))
		goto out;
	for (int k = 0; k < CAMP_FINISH_OUTPUTS && !rc; k++)
		rc = write_one(k, fin->output[k], &t, p, v, &prov, err);
	for (int k = 0; k < CAMP_FINISH_OUTPUTS && !rc; k++) {
		int64_t ino;

		snprintf(rec.task, sizeof rec.task, "campaign/%s", fin_ext[k]);
		snprintf(rec.kind, sizeof rec.kind, "campaign-%s", fin_ext[k]);
		dl_strlcpy(rec.campaign, p->campaign_path, sizeof rec.campaign);
		snprintf(rec.options, sizeof rec.options, "confidence=%g", p->cf->confidence);
		dl_strlcpy(rec.key, fin->key, sizeof rec.key);
		dl_strlcpy(rec.output, fin->output[k], sizeof rec.output);
		dl_strlcpy(rec.version, DITHERLAB_VERSION, sizeof rec.version);
		dl_strlcpy(rec.started_utc, started, sizeof rec.started_utc);
		rec.wall_s = dl_monotonic() - t0;
		if (!(rc = cat_stat(fin->output[k], &rec.output_size, &rec.output_mtime_ns, &ino,
				    err)) &&
		    !(rc = sha256_file(fin->output[k], rec.output_sha256, err)))
			rc = cat_add_result(db, &rec, err);
	}
	ctab_release(&t);
out:
	free(v);
	cat_result_release(&rec);
	return rc;
}

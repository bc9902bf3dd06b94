/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * plan.c - a campaign file and the catalog made into a list of tasks
 * (plan.h): which runs, which pairs, which commands, and which of them
 * are up to date.
 */
#include "plan.h"
#include "../common/sha256.h"

#include <ctype.h>
#include <errno.h>
#include <glob.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void camp_resolve(const struct campaign *cf, const char *path, char *out, size_t n)
{
	if (path[0] == '/' || !cf->dir[0] || !strcmp(cf->dir, "."))
		snprintf(out, n, "%s", path);
	else
		snprintf(out, n, "%s/%s", cf->dir, path);
}

/* Prefixes err's message with the campaign file and line (a copy first:
 * dl_fail formats into err->msg). */
static int camp_at_line(const struct campaign *cf, int line, struct dl_err *err)
{
	char why[sizeof err->msg];

	dl_strlcpy(why, err->msg, sizeof why);
	return dl_fail(err, err->code, "%s:%d: %s", cf->path, line, why);
}

/* Letters, digits and . _ - of s (others as '_'), for file names. */
static void sanitize(char *dst, size_t n, const char *s)
{
	size_t i = 0;

	for (; *s && i + 1 < n; s++)
		dst[i++] = isalnum((unsigned char)*s) || strchr("._-", *s) ? *s : '_';
	dst[i] = 0;
	if (!i || dst[0] == '.')
		dl_strlcpy(dst, "run", n);
}

/* Adds the run at path (indexing it); duplicates of a path already in
 * the campaign are dropped.  `where`/line name the campaign line. */
static int add_run(struct camp_plan *p, struct cat_db *db, const char *path, int line,
		   struct dl_err *err)
{
	enum cat_add_outcome how;
	struct camp_run r;
	char real[PATH_MAX];

	memset(&r, 0, sizeof r);
	if (!realpath(path, real))
		return dl_fail(err, DL_EINVAL, "%s:%d: %s: %s", p->cf->path, line, path,
			       strerror(errno));
	for (int i = 0; i < p->nruns; i++)
		if (!strcmp(p->runs[i].path, real))
			return i;
	if (cat_add_run(db, real, &how, &r.cat, err))
		return camp_at_line(p->cf, line, err);
	dl_strlcpy(r.path, real, sizeof r.path);
	p->runs = dl_realloc(p->runs, (size_t)(p->nruns + 1) * sizeof r);
	p->runs[p->nruns] = r;
	return p->nruns++;
}

struct paths {
	char **v;
	int n;
};

static int collect_path(const struct cat_run *r, void *ctx)
{
	struct paths *ps = ctx;

	ps->v = dl_realloc(ps->v, (size_t)(ps->n + 1) * sizeof *ps->v);
	ps->v[ps->n++] = dl_strdup(r->path);
	return 0;
}

static int select_runs(struct camp_plan *p, struct cat_db *db, struct dl_err *err)
{
	const struct campaign *cf = p->cf;
	char pat[8192];
	int rc;

	for (int g = 0; g < cf->nglobs; g++) {
		char buf[CAMP_VALUE], *save = NULL, *w;

		dl_strlcpy(buf, cf->glob[g], sizeof buf);
		for (w = strtok_r(buf, " \t", &save); w; w = strtok_r(NULL, " \t", &save)) {
			glob_t gl;
			int n = 0;

			camp_resolve(cf, w, pat, sizeof pat);
			if (glob(pat, GLOB_ERR, NULL, &gl) == 0) {
				for (size_t i = 0; i < gl.gl_pathc; i++) {
					struct stat st;

					if (stat(gl.gl_pathv[i], &st) || !S_ISREG(st.st_mode))
						continue;
					n++;
					if ((rc = add_run(p, db, gl.gl_pathv[i], cf->glob_line[g],
							  err)) < 0) {
						globfree(&gl);
						return rc;
					}
				}
				globfree(&gl);
			}
			if (!n)
				return dl_fail(err, DL_EINVAL, "%s:%d: runs: '%s' matches no file",
					       cf->path, cf->glob_line[g], w);
		}
	}
	if (cf->query) {
		struct cat_filter f = { cf->q_imu, cf->q_label, cf->q_test, cf->q_since };
		struct paths ps = { NULL, 0 };

		/* listed first, indexed after: no write under an open read */
		rc = cat_list_runs(db, &f, collect_path, &ps, err);
		if (rc == 0)
			rc = dl_fail(err, DL_EINVAL,
				     "%s:%d: runs: the catalog query matches no run in %s",
				     cf->path, cf->query_line, p->catalog_path);
		for (int i = 0; rc > 0 && i < ps.n; i++)
			if ((rc = add_run(p, db, ps.v[i], cf->query_line, err)) >= 0)
				rc = 1;
		for (int i = 0; i < ps.n; i++)
			free(ps.v[i]);
		free(ps.v);
		if (rc < 0)
			return rc;
	}
	return 0;
}

/* "x,y,z": the sensitive axes of a run's gyros, from the catalog's
 * "g1:x:570,g2:y:490,..." */
static void gyro_axes(const struct cat_run *r, char *out, size_t n)
{
	size_t k = 0;

	for (const char *s = r->gyros; *s && k + 3 < n;) {
		const char *c = strchr(s, ':');
		if (!c)
			break;
		if (k)
			out[k++] = ',';
		k += (size_t)snprintf(out + k, n - k, "%.*s:%c", (int)(c - s), s, c[1]);
		s = strchr(c, ',');
		if (!s)
			break;
		s++;
	}
	out[k] = 0;
}

static int check_pair(struct camp_plan *p, const struct camp_pair *pr, int line, struct dl_err *err)
{
	const struct camp_run *b = &p->runs[pr->before], *a = &p->runs[pr->after];
	char gb[256], ga[256];

	gyro_axes(&b->cat, gb, sizeof gb);
	gyro_axes(&a->cat, ga, sizeof ga);
	if (b->cat.n_gyros != a->cat.n_gyros || strcmp(gb, ga))
		return dl_fail(err, DL_EINVAL,
			       "%s:%d: pair %s: the gyro sets differ: %s has %d (%s), %s has %d "
			       "(%s)",
			       p->cf->path, line, pr->name, b->path, b->cat.n_gyros,
			       gb[0] ? gb : "none", a->path, a->cat.n_gyros, ga[0] ? ga : "none");
	if (pr->before == pr->after)
		return dl_fail(err, DL_EINVAL, "%s:%d: pair %s: before and after are the same run",
			       p->cf->path, line, pr->name);
	return 0;
}

static void add_pair(struct camp_plan *p, const char *name, int before, int after)
{
	struct camp_pair *pr;

	p->pairs = dl_realloc(p->pairs, (size_t)(p->npairs + 1) * sizeof *pr);
	pr = &p->pairs[p->npairs++];
	memset(pr, 0, sizeof *pr);
	sanitize(pr->name, sizeof pr->name, name);
	pr->before = before;
	pr->after = after;
}

static int cmp_pair(const void *x, const void *y)
{
	return strcmp(((const struct camp_pair *)x)->name, ((const struct camp_pair *)y)->name);
}

/* Pairs by IMU serial and test number: one before and one after run
 * each; every run must find its partner. */
static int pair_auto(struct camp_plan *p, struct dl_err *err)
{
	const struct campaign *cf = p->cf;
	int line = cf->pairing_line ? cf->pairing_line : 1;

	for (int i = 0; i < p->nruns; i++) {
		const struct cat_run *r = &p->runs[i].cat;
		bool before = !strcmp(r->label, cf->before_label);

		if (!before && strcmp(r->label, cf->after_label))
			return dl_fail(err, DL_EINVAL,
				       "%s:%d: %s: label '%s' is neither '%s' nor '%s': cannot "
				       "pair it (pairs = explicit, or select other runs)",
				       cf->path, line, p->runs[i].path, r->label, cf->before_label,
				       cf->after_label);
		if (!r->imu_serial[0] || !r->test_number[0])
			return dl_fail(err, DL_EINVAL,
				       "%s:%d: %s: no %s in the run file: cannot pair by serial "
				       "and test (pairs = explicit)",
				       cf->path, line, p->runs[i].path,
				       r->imu_serial[0] ? "test number" : "IMU serial");
	}
	for (int i = 0; i < p->nruns; i++) {
		const struct cat_run *r = &p->runs[i].cat;
		int partner = -1;
		char name[128];

		if (strcmp(r->label, cf->before_label))
			continue;
		for (int j = 0; j < p->nruns; j++) {
			const struct cat_run *o = &p->runs[j].cat;

			if (j == i || strcmp(o->imu_serial, r->imu_serial) ||
			    strcmp(o->test_number, r->test_number))
				continue;
			if (!strcmp(o->label, cf->before_label))
				return dl_fail(
					err, DL_EINVAL,
					"%s:%d: two before runs of IMU %s test %s: %s and %s",
					cf->path, line, r->imu_serial, r->test_number,
					p->runs[i].path, p->runs[j].path);
			if (partner >= 0)
				return dl_fail(err, DL_EINVAL,
					       "%s:%d: two after runs of IMU %s test %s: %s and %s",
					       cf->path, line, r->imu_serial, r->test_number,
					       p->runs[partner].path, p->runs[j].path);
			partner = j;
		}
		if (partner < 0)
			return dl_fail(err, DL_EINVAL, "%s:%d: %s (IMU %s test %s) has no %s run",
				       cf->path, line, p->runs[i].path, r->imu_serial,
				       r->test_number, cf->after_label);
		snprintf(name, sizeof name, "%s-t%s", r->imu_serial, r->test_number);
		add_pair(p, name, i, partner);
	}
	for (int j = 0; j < p->nruns; j++) {
		bool used = false;

		for (int k = 0; k < p->npairs; k++)
			used |= p->pairs[k].after == j || p->pairs[k].before == j;
		if (!used)
			return dl_fail(err, DL_EINVAL, "%s:%d: %s (IMU %s test %s) has no %s run",
				       cf->path, line, p->runs[j].path, p->runs[j].cat.imu_serial,
				       p->runs[j].cat.test_number, cf->before_label);
	}
	qsort(p->pairs, (size_t)p->npairs, sizeof *p->pairs, cmp_pair);
	for (int k = 0; k < p->npairs; k++)
		if (check_pair(p, &p->pairs[k], line, err))
			return err->code;
	return 0;
}

static int pair_explicit(struct camp_plan *p, struct cat_db *db, struct dl_err *err)
{
	const struct campaign *cf = p->cf;

	for (int i = 0; i < cf->npairs; i++) {
		const struct camp_pair_spec *ps = &cf->pairs[i];
		char path[8192];
		int b, a;

		camp_resolve(cf, ps->before, path, sizeof path);
		if ((b = add_run(p, db, path, ps->before_line, err)) < 0)
			return b;
		camp_resolve(cf, ps->after, path, sizeof path);
		if ((a = add_run(p, db, path, ps->after_line, err)) < 0)
			return a;
		add_pair(p, ps->name, b, a);
		if (check_pair(p, &p->pairs[p->npairs - 1], ps->line, err))
			return err->code;
	}
	qsort(p->pairs, (size_t)p->npairs, sizeof *p->pairs, cmp_pair);
	return 0;
}

static int cmp_run(const void *x, const void *y)
{
	return strcmp(((const struct camp_run *)x)->path, ((const struct camp_run *)y)->path);
}

/* Output names: the run's file name without .h5, made unique. */
static void name_runs(struct camp_plan *p)
{
	for (int i = 0; i < p->nruns; i++) {
		struct camp_run *r = &p->runs[i];
		const char *base = strrchr(r->path, '/');
		char stem[96];
		size_t n;

		dl_strlcpy(stem, base ? base + 1 : r->path, sizeof stem);
		n = strlen(stem);
		if (n > 3 && !strcmp(stem + n - 3, ".h5"))
			stem[n - 3] = 0;
		sanitize(r->stem, sizeof r->stem, stem);
	}
	for (int i = 0; i < p->nruns; i++)
		for (int j = i + 1; j < p->nruns; j++)
			if (!strcmp(p->runs[i].stem, p->runs[j].stem)) {
				char s[160];

				snprintf(s, sizeof s, "%.80s-%.8s", p->runs[j].stem,
					 p->runs[j].cat.sha256);
				dl_strlcpy(p->runs[j].stem, s, sizeof p->runs[j].stem);
			}
}

static void arg(struct camp_task *t, const char *s)
{
	if (t->argc < CAMP_MAX_ARGS - 1)
		t->argv[t->argc++] = dl_strdup(s);
	t->argv[t->argc] = NULL;
}

static void add_input(struct camp_task *t, const char *path, const char *sha)
{
	if (t->n_inputs == CAMP_MAX_INPUTS)
		return; /* add_options refuses more */
	dl_strlcpy(t->input_path[t->n_inputs], path, sizeof t->input_path[0]);
	dl_strlcpy(t->input_sha256[t->n_inputs++], sha, 65);
}

/* The analysis options onto argv and into t->options; a value naming an
 * existing file goes as its absolute path and is hashed as an input.
 * keytext gets the options with such files as their digests. */
static int add_options(const struct camp_plan *p, struct camp_task *t,
		       const struct camp_analysis *a, struct sha256 *key, struct dl_err *err)
{
	size_t len = 0;

	t->options[0] = 0;
	for (int i = 0; i < a->nopts; i++) {
		const struct camp_opt *o = &a->opt[i];
		char opt[80], path[8192], real[PATH_MAX], sha[65];
		struct stat st;
		const char *v = o->value;

		snprintf(opt, sizeof opt, "--%s", o->key);
		arg(t, opt);
		sha256_update(key, opt, strlen(opt) + 1);
		len += (size_t)snprintf(t->options + len, sizeof t->options - len, "%s%s",
					len ? " " : "", opt);
		if (o->flag || len >= sizeof t->options)
			continue;
		camp_resolve(p->cf, v, path, sizeof path);
		if (v[0] && stat(path, &st) == 0 && S_ISREG(st.st_mode) && realpath(path, real)) {
			if (t->n_inputs == CAMP_MAX_INPUTS)
				return dl_fail(err, DL_EINVAL, "%s:%d: more than %d input files",
					       p->cf->path, o->line, CAMP_MAX_INPUTS - 2);
			if (sha256_file(real, sha, err))
				return camp_at_line(p->cf, o->line, err);
			add_input(t, real, sha);
			v = real;
			sha256_update(key, sha, 65);
		} else {
			sha256_update(key, v, strlen(v) + 1);
		}
		arg(t, v);
		len += (size_t)snprintf(t->options + len, sizeof t->options - len, " %s", v);
	}
	if (len >= sizeof t->options)
		return dl_fail(err, DL_EINVAL, "%s:%d: [%s] options longer than %zu characters",
			       p->cf->path, a->line, camp_kind_name(t->kind),
			       sizeof t->options - 1);
	return 0;
}

static const char *const kind_ext[CAMP_NKINDS] = { "h5", "csv", "h5", "csv", "csv", "html" };

static int plan_task(struct camp_plan *p, enum camp_kind k, int run, int pair, struct dl_err *err)
{
	const struct camp_analysis *a = &p->cf->an[k];
	struct camp_task *t;
	const struct camp_run *b, *af = NULL;
	struct sha256 key, oh;
	char opthash[65], dir[4096 + 64], name[160];
	int rc;

	p->tasks = dl_realloc(p->tasks, (size_t)(p->ntasks + 1) * sizeof *t);
	t = &p->tasks[p->ntasks];
	memset(t, 0, sizeof *t);
	t->index = p->ntasks++;
	t->kind = k;
	t->run = run;
	t->pair = pair;
	b = pair >= 0 ? &p->runs[p->pairs[pair].before] : &p->runs[run];
	if (pair >= 0)
		af = &p->runs[p->pairs[pair].after];
	dl_strlcpy(name, pair >= 0 ? p->pairs[pair].name : b->stem, sizeof name);
	snprintf(t->id, sizeof t->id, "%s/%.120s", camp_kind_name(k), name);
	arg(t, camp_kind_name(k));
	add_input(t, b->path, b->cat.sha256);
	if (af)
		add_input(t, af->path, af->cat.sha256);
	/* the inputs first: the per-run commands take the run before options */
	if (k == CAMP_SPECTRUM || k == CAMP_ALLAN || k == CAMP_ODS)
		arg(t, b->path);
	if (k == CAMP_PEAKS) {
		arg(t, b->path);
		arg(t, af->path);
	}
	sha256_init(&key);
	sha256_update(&key, "ditherlab " DITHERLAB_VERSION, sizeof("ditherlab " DITHERLAB_VERSION));
	sha256_update(&key, camp_kind_name(k), strlen(camp_kind_name(k)) + 1);
	if ((rc = add_options(p, t, a, &key, err))) {
		sha256_discard(&key);
		return rc;
	}
	if (k == CAMP_ACCURACY || k == CAMP_REPORT) {
		arg(t, "--before");
		arg(t, b->path);
		arg(t, "--after");
		arg(t, af->path);
	}
	if (k == CAMP_ALLAN || k == CAMP_PEAKS || k == CAMP_ACCURACY) {
		arg(t, "--format");
		arg(t, "csv");
	}
	arg(t, "--quiet");
	t->to_stdout = k == CAMP_ALLAN || k == CAMP_ACCURACY;
	for (int i = 0; i < t->n_inputs; i++)
		sha256_update(&key, t->input_sha256[i], 65);
	sha256_final_hex(&key, t->key);
	/* different options, different file: switching back finds the old one */
	sha256_init(&oh);
	sha256_update(&oh, t->options, strlen(t->options));
	sha256_final_hex(&oh, opthash);
	snprintf(dir, sizeof dir, "%s/%s", p->outdir, camp_kind_name(k));
	if ((t->options[0] ? snprintf(t->output, sizeof t->output, "%s/%s-%.8s.%s", dir, name,
				      opthash, kind_ext[k])
			   : snprintf(t->output, sizeof t->output, "%s/%s.%s", dir, name,
				      kind_ext[k])) >= (int)sizeof t->output)
		return dl_fail(err, DL_EINVAL, "%s: output path too long", dir);
	if (!t->to_stdout) {
		arg(t, "--force"); /* the catalog, not the file's presence, decides */
		arg(t, "--output");
		arg(t, t->output);
	}
	return 0;
}

int camp_plan_build(struct camp_plan *p, const struct campaign *cf, struct cat_db *db,
		    struct dl_err *err)
{
	struct sha256 d;
	int rc;

	memset(p, 0, sizeof *p);
	p->cf = cf;
	if (!realpath(cf->path, p->campaign_path))
		dl_strlcpy(p->campaign_path, cf->path, sizeof p->campaign_path);
	camp_resolve(cf, cf->catalog, p->catalog_path, sizeof p->catalog_path);
	camp_resolve(cf, cf->output, p->outdir, sizeof p->outdir);
	if ((rc = select_runs(p, db, err)))
		return rc;
	if ((rc = cf->pairing == CAMP_PAIR_EXPLICIT ? pair_explicit(p, db, err) : 0))
		return rc;
	/* sorted by path: the order (and so every task number) does not
	 * depend on the order of globs or of the directory */
	if (cf->pairing == CAMP_PAIR_AUTO) {
		qsort(p->runs, (size_t)p->nruns, sizeof *p->runs, cmp_run);
		if ((rc = pair_auto(p, err)))
			return rc;
	}
	if (!p->nruns)
		return dl_fail(err, DL_EINVAL, "%s: no runs", cf->path);
	name_runs(p);
	for (int k = 0; k < CAMP_NKINDS; k++) {
		if (!cf->an[k].enabled)
			continue;
		if (camp_kind_per_pair(k)) {
			for (int i = 0; i < p->npairs; i++)
				if ((rc = plan_task(p, k, -1, i, err)))
					return rc;
		} else {
			for (int i = 0; i < p->nruns; i++)
				if ((rc = plan_task(p, k, i, -1, err)))
					return rc;
		}
	}
	sha256_init(&d);
	for (int i = 0; i < p->ntasks; i++) {
		sha256_update(&d, p->tasks[i].id, strlen(p->tasks[i].id) + 1);
		sha256_update(&d, p->tasks[i].key, 65);
	}
	sha256_final_hex(&d, p->digest);
	return 0;
}

void camp_plan_release(struct camp_plan *p)
{
	for (int i = 0; i < p->ntasks; i++)
		for (int a = 0; a < p->tasks[i].argc; a++)
			free(p->tasks[i].argv[a]);
	free(p->tasks);
	free(p->runs);
	free(p->pairs);
	memset(p, 0, sizeof *p);
}

/* Why a task whose key has no valid result runs, from its last result. */
static void explain(struct camp_task *t, const struct cat_result *last, bool have_last)
{
	if (!have_last) {
		dl_strlcpy(t->reason, "new", sizeof t->reason);
		return;
	}
	if (last->exit_status) {
		snprintf(t->reason, sizeof t->reason, "failed last time (exit %d: %s)",
			 last->exit_status, last->error[0] ? last->error : "no message");
		return;
	}
	if (strcmp(last->version, DITHERLAB_VERSION)) {
		snprintf(t->reason, sizeof t->reason, "made by ditherlab %s", last->version);
		return;
	}
	if (strcmp(last->options, t->options)) {
		snprintf(t->reason, sizeof t->reason, "options changed (were '%.400s')",
			 last->options);
		return;
	}
	for (int i = 0; i < t->n_inputs; i++)
		if (i >= last->n_inputs || strcmp(last->inputs[i].sha256, t->input_sha256[i])) {
			snprintf(t->reason, sizeof t->reason, "input changed: %s",
				 t->input_path[i]);
			return;
		}
	dl_strlcpy(t->reason, "output missing or changed since it was made", sizeof t->reason);
}

/* A recorded output still as it was: same size and time, or re-hashed
 * to the same digest. */
static bool output_intact(const struct cat_result *r)
{
	int64_t size, mtime, ino;
	char sha[65];
	struct dl_err e = DL_ERR_INIT;

	if (cat_stat(r->output, &size, &mtime, &ino, &e))
		return false;
	if (size == r->output_size && mtime == r->output_mtime_ns)
		return true;
	return sha256_file(r->output, sha, &e) == 0 && !strcmp(sha, r->output_sha256);
}

int camp_plan_check(struct camp_plan *p, struct cat_db *db, struct dl_err *err)
{
	struct cat_result *r = dl_calloc(1, sizeof *r), *last = dl_calloc(1, sizeof *last);
	int todo = 0, rc = 0;

	for (int i = 0; i < p->ntasks; i++) {
		struct camp_task *t = &p->tasks[i];
		int found = cat_result_by_key(db, t->key, t->output, r, err), have;

		if (found < 0) {
			rc = found;
			break;
		}
		if (found && output_intact(r)) {
			t->state = CAMP_UPTODATE;
			dl_strlcpy(t->reason, "up to date", sizeof t->reason);
			continue;
		}
		if ((have = cat_last_result(db, t->id, last, err)) < 0) {
			rc = have;
			break;
		}
		t->state = CAMP_TODO;
		explain(t, last, have);
		todo++;
	}
	cat_result_release(r);
	cat_result_release(last);
	free(r);
	free(last);
	return rc ? rc : todo;
}

int camp_plan_write(FILE *f, const struct camp_plan *p)
{
	fprintf(f,
		"# ditherlab campaign plan\n# campaign\t%s\n# catalog\t%s\n# digest\t%s\n"
		"# tasks\t%d\n# index\tid\tstate\toutput\tcommand\n",
		p->campaign_path, p->catalog_path, p->digest, p->ntasks);
	for (int i = 0; i < p->ntasks; i++) {
		const struct camp_task *t = &p->tasks[i];

		fprintf(f, "%d\t%s\t%s\t%s\tditherlab", t->index, t->id,
			t->state == CAMP_UPTODATE ? "up-to-date" : "todo", t->output);
		for (int a = 0; a < t->argc; a++)
			fprintf(f, " %s", t->argv[a]);
		fputc('\n', f);
	}
	return ferror(f) ? -1 : 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * slurm.c - a campaign's tasks as a Slurm job array and a dependent
 * finish job (slurm.h says why it is shaped this way).
 *
 * The submission is plain files plus sbatch, no libslurm: Debian's
 * slurm-client is what every cluster's login node has, its command line
 * is Slurm's stable interface across versions, and a site's own sbatch
 * wrapper (job submit filters, default accounts) then applies to us as
 * to any user.  sbatch runs through posix_spawnp with its output read
 * back (--parsable prints the job id); its error line becomes ours.
 */
#include "slurm.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "../common/outfile.h"

extern char **environ;

/* --slurm-opt keys: the sbatch option each one becomes, and the
 * characters its value may hold (a value with a space, quote or comma
 * would be split or misread on the way to sbatch, so it is refused) */
static const struct {
	const char *key, *allowed;
} opt_keys[] = {
	{ "partition", "A-Za-z0-9_.-" }, { "time", "0-9:-" },
	{ "mem", "0-9KMGTkmgt" },        { "account", "A-Za-z0-9_.-" },
	{ "qos", "A-Za-z0-9_.-" },       { "constraint", "A-Za-z0-9_.&|!*()[]:-" },
	{ "cpus-per-task", "0-9" },
};

/* c is in a set written as ranges and characters, "A-Za-z0-9_.-"
 * (a '-' last is itself) */
static bool in_set(char c, const char *set)
{
	for (const char *s = set; *s; s++) {
		if (s[1] == '-' && s[2]) {
			if (c >= s[0] && c <= s[2])
				return true;
			s += 2;
		} else if (c == *s) {
			return true;
		}
	}
	return false;
}

static int add_item(struct cslurm_opts *o, const char *item, size_t len, struct dl_err *err)
{
	char buf[150];
	if (len == 0)
		return dl_fail(err, DL_EINVAL, "--slurm-opt: an empty item (KEY=VALUE,...)");
	if (len >= sizeof buf)
		return dl_fail(err, DL_EINVAL, "--slurm-opt: item '%.40s...' too long", item);
	memcpy(buf, item, len);
	buf[len] = 0;
	char *eq = strchr(buf, '=');
	if (!eq || eq == buf || !eq[1])
		return dl_fail(err, DL_EINVAL, "--slurm-opt: '%s' is not KEY=VALUE", buf);
	*eq = 0;
	const char *key = buf, *val = eq + 1;
	if (!strcmp(key, "max-running")) {
		char *end;
		errno = 0;
		long k = strtol(val, &end, 10);
		if (*end || errno || k < 1 || k > 100000)
			return dl_fail(err, DL_EINVAL,
				       "--slurm-opt: max-running=%s is not a count of 1 or more",
				       val);
		o->max_running = (int)k;
		return 0;
	}
	for (size_t i = 0; i < sizeof opt_keys / sizeof opt_keys[0]; i++) {
		if (strcmp(key, opt_keys[i].key))
			continue;
		for (const char *c = val; *c; c++)
			if (!in_set(*c, opt_keys[i].allowed))
				return dl_fail(err, DL_EINVAL,
					       "--slurm-opt: %s=%s: '%c' is not allowed in a %s",
					       key, val, *c, key);
		if (o->n == CSLURM_MAX_ARGS)
			return dl_fail(err, DL_EINVAL, "--slurm-opt: more than %d options",
				       CSLURM_MAX_ARGS);
		/* a key given twice: the later one counts, as with sbatch */
		int slot = o->n;
		size_t kl = strlen(key);
		for (int j = 0; j < o->n; j++)
			if (!strncmp(o->arg[j] + 2, key, kl) && o->arg[j][2 + kl] == '=')
				slot = j;
		snprintf(o->arg[slot], sizeof o->arg[slot], "--%s=%s", key, val);
		if (slot == o->n)
			o->n++;
		return 0;
	}
	return dl_fail(err, DL_EINVAL,
		       "--slurm-opt: unknown key '%s' (partition, time, mem, account, qos, "
		       "constraint, cpus-per-task, max-running)",
		       key);
}

int cslurm_opts_add(struct cslurm_opts *o, const char *spec, struct dl_err *err)
{
	const char *s = spec;
	for (;;) {
		const char *comma = strchr(s, ',');
		size_t len = comma ? (size_t)(comma - s) : strlen(s);
		int rc = add_item(o, s, len, err);
		if (rc)
			return rc;
		if (!comma)
			return 0;
		s = comma + 1;
	}
}

/* Runs argv (a program on PATH) with stdout and stderr into out
 * (NUL-terminated, cut at cap).  Returns its exit status, or -1 with err
 * set when it could not run or was killed. */
static int run_capture(char *const argv[], char *out, size_t cap, struct dl_err *err)
{
	int fd[2];
	if (pipe(fd))
		return dl_fail(err, DL_EIO, "pipe: %s", strerror(errno)), -1;
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addclose(&fa, fd[0]);
	posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
	posix_spawn_file_actions_adddup2(&fa, fd[1], 2);
	posix_spawn_file_actions_addclose(&fa, fd[1]);
	pid_t pid;
	int rc = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
	posix_spawn_file_actions_destroy(&fa);
	close(fd[1]);
	if (rc) {
		close(fd[0]);
		if (rc == ENOENT)
			dl_fail(err, DL_EIO,
				"%s not found on PATH: --slurm submits with Slurm's client "
				"(Debian: slurm-client)",
				argv[0]);
		else
			dl_fail(err, DL_EIO, "%s: cannot run: %s", argv[0], strerror(rc));
		return -1;
	}
	size_t n = 0;
	for (;;) {
		char tmp[4096];
		ssize_t r = read(fd[0], tmp, sizeof tmp);
		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			break;
		size_t k = (size_t)r < cap - 1 - n ? (size_t)r : cap - 1 - n;
		memcpy(out + n, tmp, k);
		n += k;
	}
	out[n] = 0;
	close(fd[0]);
	int st;
	while (waitpid(pid, &st, 0) < 0)
		if (errno != EINTR)
			return dl_fail(err, DL_EIO, "%s: wait: %s", argv[0], strerror(errno)), -1;
	if (!WIFEXITED(st))
		return dl_fail(err, DL_EIO, "%s was killed by signal %d", argv[0], WTERMSIG(st)),
		     -1;
	return WEXITSTATUS(st);
}

/* The line of out that says why a command failed: its first "error"
 * line, else its first non-empty one. */
static void why_line(const char *out, char *buf, size_t cap)
{
	const char *pick = NULL;
	for (const char *l = out; *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : l + strlen(l)) {
		if (*l == '\n')
			continue;
		size_t len = strcspn(l, "\n");
		if (!pick)
			pick = l;
		if (memmem(l, len, "error", 5)) {
			pick = l;
			break;
		}
	}
	if (!pick) {
		snprintf(buf, cap, "no output");
		return;
	}
	size_t len = strcspn(pick, "\n");
	snprintf(buf, cap, "%.*s", (int)(len < 300 ? len : 300), pick);
}

/* The job id sbatch --parsable printed ("1234" or "1234;cluster"), the
 * last line that is one: warnings may come before it. */
static bool parse_jobid(const char *out, char id[32])
{
	bool found = false;
	for (const char *l = out; *l;) {
		size_t len = strcspn(l, "\n");
		size_t d = 0;
		while (d < len && isdigit((unsigned char)l[d]))
			d++;
		if (d > 0 && d < 31 && (d == len || l[d] == ';')) {
			memcpy(id, l, d);
			id[d] = 0;
			found = true;
		}
		l += len;
		if (*l)
			l++;
	}
	return found;
}

/* The site's MaxArraySize: arrays hold indices 0 .. MaxArraySize-1.
 * Slurm's default when scontrol cannot say. */
static int max_array_size(void)
{
	char out[65536];
	struct dl_err e = DL_ERR_INIT;
	char *argv[] = { "scontrol", "show", "config", NULL };
	if (run_capture(argv, out, sizeof out, &e) != 0)
		return 1001;
	const char *l = strstr(out, "MaxArraySize");
	if (!l)
		return 1001;
	l += strcspn(l, "=\n");
	if (*l != '=')
		return 1001;
	long v = strtol(l + 1, NULL, 10);
	return v >= 1 && v <= 4000001 ? (int)v : 1001;
}

/* Writes s in single quotes for sh (a ' as '\''). */
static void sh_quote(FILE *f, const char *s)
{
	fputc('\'', f);
	for (; *s; s++)
		if (*s == '\'')
			fputs("'\\''", f);
		else
			fputc(*s, f);
	fputc('\'', f);
}

static int mkdir_p(char *path, struct dl_err *err)
{
	for (char *p = path + 1;; p++) {
		if (*p != '/' && *p)
			continue;
		char c = *p;
		*p = 0;
		int rc = mkdir(path, 0777);
		int e = errno;
		*p = c;
		if (rc && e != EEXIST)
			return dl_fail(err, DL_EIO, "%.*s: cannot create: %s", (int)(p - path),
				       path, strerror(e));
		if (!c)
			return 0;
	}
}

/* What the scripts need to name: all absolute, so an element runs the
 * same thing from any node's working directory. */
struct names {
	char campaign[PATH_MAX], program[PATH_MAX], cwd[PATH_MAX], jobname[64];
};

/* Ends a file of the submission: renamed into place now, whether or not
 * the command defers its outputs to its end (cli/ditherlab.c does), as
 * sbatch reads it before this process ends. */
static int close_now(struct outfile *of, FILE *f, int rc, struct dl_err *err)
{
	bool bad = ferror(f) != 0;
	int e = errno;
	if (fclose(f)) {
		bad = true;
		e = errno;
	}
	if (rc || bad) {
		outfile_abort(of);
		return rc ? rc
			  : dl_fail(err, DL_EIO, "%s: write failed: %s", of->final_path,
				    strerror(e));
	}
	return outfile_commit_now(of, err);
}

/* A new file of the submission, DIR/FILE (a fresh directory: nothing
 * to overwrite). */
static FILE *open_in(struct outfile *of, const char *dir, const char *file, struct dl_err *err)
{
	char path[4200];
	snprintf(path, sizeof path, "%s/%s", dir, file);
	return outfile_open_stream(of, path, false, err);
}

static int write_tasks(const char *dir, const struct cslurm_plan *p, struct dl_err *err)
{
	struct outfile of;
	FILE *f = open_in(&of, dir, "tasks.list", err);
	if (!f)
		return err->code;
	for (int i = 0; i < p->n_tasks; i++)
		fprintf(f, "%s\n", p->task[i]);
	return close_now(&of, f, 0, err);
}

static int write_script(const char *dir, const char *file, const struct names *nm,
			const char *stamp, bool element, struct dl_err *err)
{
	struct outfile of;
	FILE *f = open_in(&of, dir, file, err);
	if (!f)
		return err->code;
	fprintf(f, "#!/bin/sh\n# Written by `ditherlab campaign --slurm` at %s for\n# ", stamp);
	sh_quote(f, nm->campaign);
	if (element) {
		fputs(".\n# Array element I of the part submitted with offset K (this\n"
		      "# script's argument) runs the task on line K + I + 1 of tasks.list:\n"
		      "# the list is frozen at submission, so what a queued element runs\n"
		      "# never changes.\nset -eu\n",
		      f);
		fputs("offset=${1:?the offset of this array part in tasks.list}\n"
		      "line=$((offset + SLURM_ARRAY_TASK_ID + 1))\n",
		      f);
		fputs("list=", f);
		sh_quote(f, dir);
		fputs("/tasks.list\n"
		      "task=$(sed -n \"${line}p\" \"$list\")\n"
		      "if [ -z \"$task\" ]; then\n"
		      "\techo \"campaign --slurm: no task on line $line of $list\" >&2\n"
		      "\texit 2\nfi\n",
		      f);
	} else {
		fputs(".\n# The finish job: the campaign tables and report from the catalog's\n"
		      "# rows, after every array element succeeded (afterok), or alone\n"
		      "# when only the tables were out of date.\nset -eu\n",
		      f);
	}
	/* both run this campaign with the same ditherlab, by absolute path */
	fputs("exec ", f);
	sh_quote(f, nm->program);
	fputs(" campaign ", f);
	sh_quote(f, nm->campaign);
	fputs(element ? " --task \"$task\"\n" : " --finish\n", f);
	return close_now(&of, f, 0, err);
}

/* sbatch ARGS...: the job id in id, or DL_EIO with sbatch's reason. */
static int sbatch(char **argv, char id[32], struct dl_err *err)
{
	char out[16384];
	int st = run_capture(argv, out, sizeof out, err);
	if (st < 0)
		return err->code;
	if (st != 0) {
		char why[320];
		why_line(out, why, sizeof why);
		return dl_fail(err, DL_EIO, "sbatch refused the job (exit %d): %s", st, why);
	}
	if (!parse_jobid(out, id)) {
		char why[320];
		why_line(out, why, sizeof why);
		return dl_fail(err, DL_EIO, "sbatch printed no job id: %s", why);
	}
	return 0;
}

/* sbatch --parsable HEAD... OPTS... SCRIPT [ARG]: the options of
 * --slurm-opt go to every job, but cpus-per-task only to the elements
 * (the tables job is one process). */
static int sbatch_job(const char *const *head, int nhead, const struct cslurm_opts *o, bool element,
		      const char *script, const char *arg, char id[32], struct dl_err *err)
{
	if (nhead > 8)
		return dl_fail(err, DL_EUSAGE, "sbatch_job: %d leading options", nhead);
	/* sbatch, --parsable; head; the options; script, arg, NULL */
	char *argv[2 + 8 + CSLURM_MAX_ARGS + 3];
	int k = 0;
	argv[k++] = "sbatch";
	argv[k++] = "--parsable";
	for (int i = 0; i < nhead; i++)
		argv[k++] = (char *)head[i];
	for (int i = 0; i < o->n; i++)
		if (element || strncmp(o->arg[i], "--cpus-per-task=", 16))
			argv[k++] = (char *)o->arg[i];
	argv[k++] = (char *)script;
	if (arg)
		argv[k++] = (char *)arg;
	argv[k] = NULL;
	return sbatch(argv, id, err);
}

/* Undoes a failed submission: cancels what it had queued already and
 * removes its directory (made by this call, holding only its own files,
 * no logs yet since no job ran), so a failure leaves nothing behind. */
static void cancel(const struct cslurm_jobs *j)
{
	static const char *const files[] = { "plan.tsv", "tasks.list", "task.sbatch",
					     "finish.sbatch" };
	char path[4200];
	for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
		snprintf(path, sizeof path, "%s/%s", j->dir, files[i]);
		unlink(path);
	}
	rmdir(j->dir);
	for (int i = 0; i < j->n_arrays; i++) {
		char out[4096];
		struct dl_err e = DL_ERR_INIT;
		char *argv[] = { "scancel", (char *)j->array_id[i], NULL };
		run_capture(argv, out, sizeof out, &e);
	}
}

static int resolve(const struct cslurm_plan *p, struct names *nm, struct dl_err *err)
{
	if (!realpath(p->campaign, nm->campaign))
		return dl_fail(err, DL_EINVAL, "%s: %s", p->campaign, strerror(errno));
	const char *prog = p->program ? p->program : "/proc/self/exe";
	if (!realpath(prog, nm->program))
		return dl_fail(err, DL_EIO, "%s: cannot resolve the program the jobs run: %s", prog,
			       strerror(errno));
	if (!getcwd(nm->cwd, sizeof nm->cwd))
		return dl_fail(err, DL_EIO, "getcwd: %s", strerror(errno));
	/* a job name sacct and squeue show without quoting */
	const char *n = p->name && *p->name ? p->name : "campaign";
	size_t k = 0;
	k += (size_t)snprintf(nm->jobname, sizeof nm->jobname, "dl-");
	for (; *n && k < sizeof nm->jobname - 8; n++)
		nm->jobname[k++] = isalnum((unsigned char)*n) || strchr("_.-", *n) ? *n : '_';
	nm->jobname[k] = 0;
	for (int i = 0; i < p->n_tasks; i++)
		if (!p->task[i][0] || strpbrk(p->task[i], "\n\r"))
			return dl_fail(err, DL_EUSAGE, "task %d has an empty or multi-line ID", i);
	return 0;
}

/* The whole plan as campaign writes it, beside the task list: the
 * record of what was submitted and why each task needed work. */
static int write_plan(const char *dir, const struct camp_plan *cp, struct dl_err *err)
{
	struct outfile of;
	FILE *f = open_in(&of, dir, "plan.tsv", err);
	if (!f)
		return err->code;
	int rc = camp_plan_write(f, cp) ? dl_fail(err, DL_EIO, "%s: write failed", of.final_path)
					: 0;
	return close_now(&of, f, rc, err);
}

static int submit(const struct cslurm_plan *p, const struct camp_plan *record,
		  const struct cslurm_opts *o, struct cslurm_jobs *j, struct dl_err *err)
{
	memset(j, 0, sizeof *j);
	if (p->n_tasks < 0 || (p->n_tasks == 0 && !p->tables))
		return dl_fail(err, DL_EUSAGE, "nothing to submit");
	struct names nm;
	int rc = resolve(p, &nm, err);
	if (rc)
		return rc;
	j->max_array_size = max_array_size();
	int parts = (p->n_tasks + j->max_array_size - 1) / j->max_array_size;
	if (parts > CSLURM_MAX_ARRAYS)
		return dl_fail(err, DL_EUSAGE,
			       "%d tasks need %d arrays of at most %d (MaxArraySize): more than %d",
			       p->n_tasks, parts, j->max_array_size, CSLURM_MAX_ARRAYS);

	/* OUTDIR/slurm/<UTC stamp>-<pid>: one directory per submission */
	char iso[32];
	int64_t now_ns;
	dl_utc_now(iso, &now_ns);
	char stamp[32];
	size_t s = 0;
	for (const char *c = iso; *c && s < sizeof stamp - 1; c++)
		if (*c != '-' && *c != ':')
			stamp[s++] = *c;
	stamp[s] = 0;
	char dir[4096];
	if (snprintf(dir, sizeof dir, "%s/slurm/%s-%ld", p->outdir, stamp, (long)getpid()) >=
	    (int)sizeof dir - 64)
		return dl_fail(err, DL_EINVAL, "%s: output directory name too long", p->outdir);
	if ((rc = mkdir_p(dir, err)))
		return rc;
	if (!realpath(dir, j->dir))
		return dl_fail(err, DL_EIO, "%s: %s", dir, strerror(errno));
	if ((record && (rc = write_plan(j->dir, record, err))) ||
	    (rc = write_tasks(j->dir, p, err)) ||
	    (p->n_tasks && (rc = write_script(j->dir, "task.sbatch", &nm, iso, true, err))) ||
	    (p->tables && (rc = write_script(j->dir, "finish.sbatch", &nm, iso, false, err)))) {
		cancel(j);
		return rc;
	}

	char a_name[96], a_chdir[PATH_MAX + 16], a_out[4200 + 32], a_array[64], a_dep[32 * 70];
	char script[4200], offset[16];
	snprintf(a_name, sizeof a_name, "--job-name=%s", nm.jobname);
	snprintf(a_chdir, sizeof a_chdir, "--chdir=%s", nm.cwd);
	snprintf(script, sizeof script, "%s/task.sbatch", j->dir);
	snprintf(a_out, sizeof a_out, "--output=%s/task-%%A_%%a.log", j->dir);
	for (int part = 0; part < parts; part++) {
		int off = part * j->max_array_size;
		int n = p->n_tasks - off < j->max_array_size ? p->n_tasks - off : j->max_array_size;
		if (o->max_running > 0)
			snprintf(a_array, sizeof a_array, "--array=0-%d%%%d", n - 1,
				 o->max_running);
		else
			snprintf(a_array, sizeof a_array, "--array=0-%d", n - 1);
		snprintf(offset, sizeof offset, "%d", off);
		const char *head[] = { a_name, a_chdir, a_out, a_array };
		if ((rc = sbatch_job(head, 4, o, true, script, offset, j->array_id[part], err))) {
			cancel(j);
			return rc;
		}
		j->array_size[part] = n;
		j->n_arrays++;
	}

	if (!p->tables)
		return 0;
	/* the finish job: afterok on every array, and cancelled (not left
	 * pending for ever) when an element fails */
	size_t d = (size_t)snprintf(a_dep, sizeof a_dep, "--dependency=afterok");
	for (int i = 0; i < j->n_arrays; i++)
		d += (size_t)snprintf(a_dep + d, sizeof a_dep - d, ":%s", j->array_id[i]);
	snprintf(a_name, sizeof a_name, "--job-name=%s-finish", nm.jobname);
	snprintf(script, sizeof script, "%s/finish.sbatch", j->dir);
	snprintf(a_out, sizeof a_out, "--output=%s/finish-%%j.log", j->dir);
	const char *head[] = { a_name, a_chdir, a_out, a_dep, "--kill-on-invalid-dep=yes" };
	if ((rc = sbatch_job(head, j->n_arrays ? 5 : 3, o, false, script, NULL, j->finish_id,
			     err))) {
		cancel(j);
		return rc;
	}
	return 0;
}

int cslurm_submit(const struct cslurm_plan *p, const struct cslurm_opts *o, struct cslurm_jobs *j,
		  struct dl_err *err)
{
	return submit(p, NULL, o, j, err);
}

int cslurm_submit_plan(const struct camp_plan *p, bool tables, const struct cslurm_opts *o,
		       struct cslurm_jobs *j, struct dl_err *err)
{
	int n = 0;
	for (int i = 0; i < p->ntasks; i++)
		n += p->tasks[i].state == CAMP_TODO;
	/* the IDs --task takes: the tasks' indices in the plan, which every
	 * process reading the same campaign and catalog makes alike */
	char(*ids)[16] = dl_malloc((size_t)(n ? n : 1) * sizeof *ids);
	const char **task = dl_malloc((size_t)(n ? n : 1) * sizeof *task);
	int k = 0;
	for (int i = 0; i < p->ntasks; i++)
		if (p->tasks[i].state == CAMP_TODO) {
			snprintf(ids[k], sizeof ids[k], "%d", p->tasks[i].index);
			task[k] = ids[k];
			k++;
		}
	struct cslurm_plan sp = {
		.campaign = p->campaign_path,
		.outdir = p->outdir,
		.name = p->cf ? p->cf->name : NULL,
		.task = task,
		.n_tasks = n,
		.tables = tables,
	};
	int rc = submit(&sp, p, o, j, err);
	free(task);
	free(ids);
	return rc;
}

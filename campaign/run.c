/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * run.c - running a campaign's tasks as child processes (plan.h).
 *
 * Each task is `ditherlab SUBCOMMAND ...` in a process of its own: a task
 * that crashes, runs out of memory or is killed costs that task only, and
 * its failure is a result row like a success.  The child's stderr goes
 * to OUTDIR/logs/ID.log (its last line is the error recorded); a command
 * that prints its tables has its stdout written to a temporary file
 * beside the output, renamed into place only when the command succeeded
 * (common/outfile); the others write their output themselves the same
 * way.  Children die with the runner (PR_SET_PDEATHSIG), so a runner
 * killed with SIGKILL leaves at most temporary files, which the next run
 * removes before it redoes the task.
 */
#include "plan.h"
#include "../common/outfile.h"
#include "../common/progress.h"
#include "../common/sha256.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* mkdir -p of the directory part of path */
static int make_dirs(const char *path, struct dl_err *err)
{
	char buf[4096];

	dl_strlcpy(buf, path, sizeof buf);
	for (char *s = buf + 1; *s; s++) {
		if (*s != '/')
			continue;
		*s = 0;
		if (mkdir(buf, 0777) && errno != EEXIST)
			return dl_fail(err, DL_EIO, "%s: cannot create: %s", buf, strerror(errno));
		*s = '/';
	}
	return 0;
}

/* Temporary files of an earlier attempt that was killed: never renamed,
 * removed before the task is redone. */
static void remove_stale(const char *tmp, long pid, bool running, void *ctx)
{
	(void)pid;
	(void)ctx;
	if (!running)
		unlink(tmp);
}

struct slot {
	pid_t pid; /* 0: free */
	int task;
	struct outfile of; /* the captured stdout, when to_stdout */
	bool capture;
	double t0;
	char started[32];
	char log[4400];
};

/* The last non-empty line of the task's log, without "ditherlab: error: ". */
static void last_error(const char *log, char *out, size_t n)
{
	char line[1024], last[1024] = "";
	FILE *f = fopen(log, "r");

	if (f) {
		while (fgets(line, sizeof line, f)) {
			line[strcspn(line, "\r\n")] = 0;
			if (line[0])
				dl_strlcpy(last, line, sizeof last);
		}
		fclose(f);
	}
	const char *s = strstr(last, "error: ");
	dl_strlcpy(out, s ? s + 7 : last, n);
}

/* Starts task t in slot s.  Returns 0 / DL_E* (the runner cannot fork). */
static int start(struct camp_plan *p, struct slot *s, int ti, const char *exe, struct dl_err *err)
{
	struct camp_task *t = &p->tasks[ti];
	sigset_t all, old;
	char *av[CAMP_MAX_ARGS + 2];
	int outfd = -1, logfd;
	pid_t pid;

	s->task = ti;
	s->capture = t->to_stdout;
	snprintf(s->log, sizeof s->log, "%s/logs/%s.log", p->outdir, t->id);
	if (make_dirs(t->output, err) || make_dirs(s->log, err))
		return err->code;
	outfile_find_temps(t->output, remove_stale, NULL);
	if (s->capture) {
		if (outfile_begin(&s->of, t->output, true, err))
			return err->code;
		if ((outfd = outfile_open_fd(&s->of)) < 0) {
			outfile_abort(&s->of);
			return dl_fail(err, DL_EIO, "%s: cannot create: %s", s->of.tmp_path,
				       strerror(errno));
		}
	}
	logfd = open(s->log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
	if (logfd < 0) {
		if (outfd >= 0)
			close(outfd);
		if (s->capture)
			outfile_abort(&s->of);
		return dl_fail(err, DL_EIO, "%s: cannot create: %s", s->log, strerror(errno));
	}
	dl_utc_now(s->started, &(int64_t){ 0 });
	s->t0 = dl_monotonic();
	/* no signal between fork and exec may run our cleanup handler in
	 * the child: it would remove the runner's temporary files */
	sigfillset(&all);
	sigprocmask(SIG_BLOCK, &all, &old);
	pid = fork();
	if (pid == 0) {
		static const int sigs[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE };
		int devnull = open("/dev/null", O_RDWR);

		for (unsigned i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
			signal(sigs[i], SIG_DFL);
		prctl(PR_SET_PDEATHSIG, SIGTERM);
		sigprocmask(SIG_SETMASK, &old, NULL);
		if (getppid() == 1)
			_exit(128 + SIGTERM); /* the runner is already gone */
		dup2(devnull, 0);
		dup2(outfd >= 0 ? outfd : logfd, 1);
		dup2(logfd, 2);
		av[0] = "ditherlab";
		memcpy(av + 1, t->argv, (size_t)(t->argc + 1) * sizeof *av);
		execv(exe, av);
		_exit(127);
	}
	sigprocmask(SIG_SETMASK, &old, NULL);
	if (outfd >= 0)
		close(outfd);
	close(logfd);
	if (pid < 0) {
		if (s->capture)
			outfile_abort(&s->of);
		return dl_fail(err, DL_EIO, "cannot start a task: %s", strerror(errno));
	}
	s->pid = pid;
	return 0;
}

/* The result of the task in slot s, which ended with wait status ws:
 * its output committed and hashed, the row written. */
static int finish(struct camp_plan *p, struct cat_db *db, struct slot *s, int ws,
		  struct cat_result *r, struct dl_err *err)
{
	struct camp_task *t = &p->tasks[s->task];
	struct dl_err e = DL_ERR_INIT;
	int64_t ino;

	cat_result_release(r);
	memset(r, 0, sizeof *r);
	dl_strlcpy(r->task, t->id, sizeof r->task);
	dl_strlcpy(r->campaign, p->campaign_path, sizeof r->campaign);
	dl_strlcpy(r->kind, camp_kind_name(t->kind), sizeof r->kind);
	dl_strlcpy(r->options, t->options, sizeof r->options);
	dl_strlcpy(r->key, t->key, sizeof r->key);
	dl_strlcpy(r->output, t->output, sizeof r->output);
	dl_strlcpy(r->version, DITHERLAB_VERSION, sizeof r->version);
	dl_strlcpy(r->started_utc, s->started, sizeof r->started_utc);
	for (int i = 0; i < t->n_inputs; i++)
		cat_result_add_input(r, t->input_path[i], t->input_sha256[i]);
	r->wall_s = dl_monotonic() - s->t0;
	if (WIFEXITED(ws))
		r->exit_status = WEXITSTATUS(ws);
	else
		r->exit_status = 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
	if (r->exit_status == 0 && s->capture && outfile_commit_now(&s->of, &e))
		r->exit_status = 1;
	if (r->exit_status == 0 &&
	    (cat_stat(t->output, &r->output_size, &r->output_mtime_ns, &ino, &e) ||
	     sha256_file(t->output, r->output_sha256, &e)))
		r->exit_status = 1;
	if (r->exit_status) {
		if (s->capture)
			outfile_abort(&s->of);
		if (e.code)
			dl_strlcpy(r->error, e.msg, sizeof r->error);
		else if (WIFSIGNALED(ws))
			snprintf(r->error, sizeof r->error, "killed by signal %d (%s)",
				 WTERMSIG(ws), strsignal(WTERMSIG(ws)));
		else
			last_error(s->log, r->error, sizeof r->error);
		if (!r->error[0])
			snprintf(r->error, sizeof r->error, "exit status %d, no message in %s",
				 r->exit_status, s->log);
	}
	s->pid = 0;
	return cat_add_result(db, r, err);
}

int camp_plan_run(struct camp_plan *p, struct cat_db *db, const char *exe, int jobs, int only,
		  const struct camp_events *ev, struct dl_err *err)
{
	struct slot *slots;
	struct cat_result *r = dl_calloc(1, sizeof *r);
	int next = 0, running = 0, failed = 0, rc = 0;

	if (jobs < 1)
		jobs = 1;
	slots = dl_calloc((size_t)jobs, sizeof *slots);
	for (;;) {
		/* fill free slots with the next tasks to run */
		while (!rc && running < jobs && next < p->ntasks) {
			int ti = next++;
			struct slot *s = NULL;

			if (only >= 0 ? ti != only : p->tasks[ti].state != CAMP_TODO)
				continue;
			for (int k = 0; k < jobs && !s; k++)
				if (!slots[k].pid)
					s = &slots[k];
			if ((rc = start(p, s, ti, exe, err)))
				break;
			running++;
			if (ev && ev->started)
				ev->started(ev->user, &p->tasks[ti], running);
		}
		if (!running)
			break;
		int ws;
		pid_t pid = waitpid(-1, &ws, 0);

		if (pid < 0) {
			if (errno == EINTR)
				continue;
			rc = dl_fail(err, DL_EIO, "waiting for tasks: %s", strerror(errno));
			break;
		}
		for (int k = 0; k < jobs; k++) {
			struct slot *s = &slots[k];
			struct dl_err e = DL_ERR_INIT;

			if (s->pid != pid)
				continue;
			running--;
			if (finish(p, db, s, ws, r, &e) && !rc)
				rc = dl_fail(err, e.code, "%s", e.msg);
			if (r->exit_status)
				failed++;
			if (ev && ev->finished)
				ev->finished(ev->user, &p->tasks[s->task], r);
		}
	}
	/* the catalog failed: the tasks still running are not recorded */
	for (int k = 0; k < jobs; k++)
		if (slots[k].pid) {
			kill(slots[k].pid, SIGTERM);
			waitpid(slots[k].pid, NULL, 0);
			if (slots[k].capture)
				outfile_abort(&slots[k].of);
		}
	free(slots);
	cat_result_release(r);
	free(r);
	return rc ? rc : failed;
}

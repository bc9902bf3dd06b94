/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * outfile_test.c - the output-file guarantees of common/outfile.h, checked
 * on the file system: what exists, with what content and type, after each
 * attack or failure (issue 12 "never destroy what you were given", issue
 * 10 leftovers and partial commits).
 */
#include "../test.h"
#include "../../common/outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static void put(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");
	fputs(text, f);
	fclose(f);
}

/* The file's first line, "" if there is none. */
static const char *get(const char *path)
{
	static char buf[256];
	FILE *f = fopen(path, "r");

	buf[0] = '\0';
	if (f) {
		if (!fgets(buf, sizeof(buf), f))
			buf[0] = '\0';
		fclose(f);
	}
	return buf;
}

static bool exists(const char *path)
{
	struct stat st;
	return lstat(path, &st) == 0;
}

/* Files in the scratch directory whose name starts with `prefix`. */
static int count_prefix(const char *prefix)
{
	char cmd[512];
	FILE *p;
	int n = 0;

	snprintf(cmd, sizeof(cmd), "ls -a '%s' | grep -c '^%s'", test_tmpdir(), prefix);
	p = popen(cmd, "r");
	if (p && fscanf(p, "%d", &n) != 1)
		n = -1;
	if (p)
		pclose(p);
	return n;
}

TEST(temp_name_symlink_is_never_followed)
{
	struct outfile of;
	struct dl_err err = DL_ERR_INIT;
	const char *victim = test_path("victim"), *out = test_path("race.csv");

	put(victim, "precious\n");
	ASSERT(outfile_begin_stream(&of, out, false, &err) == 0);
	/* an attacker who guessed the temporary name plants a link there */
	ASSERT(symlink(victim, of.tmp_path) == 0);
	errno = 0;
	ASSERT(outfile_fopen(&of) == NULL);
	ASSERT_INT(errno, EEXIST);
	ASSERT_STR(get(victim), "precious\n");
	/* the HDF5 writers create with H5F_ACC_EXCL: refused the same way */
	H5E_BEGIN_TRY
	{
		ASSERT(H5Fcreate(of.tmp_path, H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT) < 0);
	}
	H5E_END_TRY;
	ASSERT_STR(get(victim), "precious\n");
	unlink(of.tmp_path);
	outfile_abort(&of);
}

TEST(temp_names_are_not_predictable)
{
	struct outfile a, b;
	struct dl_err err = DL_ERR_INIT;
	char old[4200];

	snprintf(old, sizeof(old), "%s.tmp-%ld", test_path("p.csv"), (long)getpid());
	ASSERT(outfile_begin(&a, test_path("p.csv"), false, &err) == 0);
	ASSERT(outfile_begin(&b, test_path("q.csv"), false, &err) == 0);
	ASSERT(strcmp(a.tmp_path, old) != 0); /* the old PATH.tmp-PID */
	ASSERT(strlen(a.tmp_path) == strlen(old) + 9);
	outfile_abort(&a);
	outfile_abort(&b);
}

TEST(an_input_is_never_an_output)
{
	struct outfile of;
	struct dl_err err = DL_ERR_INIT;
	const char *in = test_path("in.h5"), *hard = test_path("hard.h5"),
		   *soft = test_path("soft.h5");

	put(in, "raw run\n");
	ASSERT(link(in, hard) == 0);
	ASSERT(symlink(in, soft) == 0);
	outfile_add_input(in);
	ASSERT_INT(outfile_claim(in, true, OF_FILE, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "input") != NULL);
	ASSERT_INT(outfile_begin(&of, in, true, &err), DL_EINVAL);
	ASSERT_INT(outfile_begin_stream(&of, hard, true, &err), DL_EINVAL);
	ASSERT_INT(outfile_begin(&of, soft, true, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "in.h5") != NULL);
	ASSERT_STR(get(in), "raw run\n");
}

TEST(one_file_is_not_two_outputs)
{
	struct dl_err err = DL_ERR_INIT;
	char other[4200];

	ASSERT(outfile_claim(test_path("twice.h5"), false, OF_FILE, &err) == 0);
	snprintf(other, sizeof(other), "%s/./twice.h5", test_tmpdir());
	ASSERT_INT(outfile_claim(other, false, OF_STREAM, &err), DL_EINVAL);
}

TEST(existing_output_needs_force)
{
	struct outfile of;
	struct dl_err err = DL_ERR_INIT;
	const char *out = test_path("old.csv");
	FILE *f;

	put(out, "old\n");
	ASSERT_INT(outfile_claim(out, false, OF_FILE, &err), DL_EEXIST);
	ASSERT(outfile_begin(&of, out, true, &err) == 0);
	ASSERT((f = outfile_fopen(&of)) != NULL);
	fputs("new\n", f);
	fclose(f);
	ASSERT_STR(get(out), "old\n"); /* not before the commit */
	ASSERT(outfile_commit(&of, &err) == 0);
	ASSERT_STR(get(out), "new\n");
	ASSERT_INT(count_prefix("old.csv.tmp-"), 0);
}

TEST(no_replace_of_a_file_that_appeared_meanwhile)
{
	struct outfile of;
	struct dl_err err = DL_ERR_INIT;
	const char *out = test_path("late.csv");
	FILE *f;

	ASSERT(outfile_begin(&of, out, false, &err) == 0);
	ASSERT((f = outfile_fopen(&of)) != NULL);
	fputs("ours\n", f);
	fclose(f);
	put(out, "theirs\n");
	ASSERT(outfile_commit(&of, &err) != 0);
	ASSERT_STR(get(out), "theirs\n");
	ASSERT_INT(count_prefix("late.csv.tmp-"), 0);
}

TEST(devices_are_written_not_replaced)
{
	struct outfile of;
	struct dl_err err = DL_ERR_INIT;
	struct stat st;
	FILE *f;

	ASSERT(outfile_begin_stream(&of, "/dev/null", true, &err) == 0);
	ASSERT(of.direct);
	ASSERT((f = outfile_fopen(&of)) != NULL);
	fputs("text\n", f);
	ASSERT(fclose(f) == 0);
	ASSERT(outfile_commit(&of, &err) == 0);
	ASSERT(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode));
	/* a writer that needs a file (HDF5, audio) is refused a device */
	ASSERT_INT(outfile_begin(&of, "/dev/null", true, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "character device") != NULL);
	ASSERT_INT(outfile_claim(test_tmpdir(), true, OF_STREAM, &err), DL_EINVAL);
	ASSERT(outfile_claim("-", false, OF_STREAM, &err) == 0);
	ASSERT_INT(outfile_claim("-", false, OF_FILE, &err), DL_EUSAGE);
}

TEST(fifo_is_written_directly)
{
	struct outfile of;
	struct dl_err err = DL_ERR_INIT;
	const char *fifo = test_path("fifo");
	struct stat st;
	char buf[64] = "";
	pid_t pid;
	int fd, status;
	FILE *f;

	ASSERT(mkfifo(fifo, 0600) == 0);
	pid = fork();
	if (pid == 0) { /* the reader: copies what comes to fifo.got */
		fd = open(fifo, O_RDONLY);
		ssize_t n = read(fd, buf, sizeof(buf) - 1);
		put(test_path("fifo.got"), n > 0 ? buf : "");
		_exit(0);
	}
	ASSERT(outfile_begin_stream(&of, fifo, false, &err) == 0);
	ASSERT((f = outfile_fopen(&of)) != NULL);
	fputs("through the pipe\n", f);
	fclose(f);
	ASSERT(outfile_commit(&of, &err) == 0);
	waitpid(pid, &status, 0);
	ASSERT(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
	ASSERT_STR(get(test_path("fifo.got")), "through the pipe\n");
}

TEST(deferred_commits_all_or_nothing)
{
	struct outfile a, b;
	struct dl_err err = DL_ERR_INIT;
	FILE *f;

	outfile_defer_commits(true);
	for (int round = 0; round < 2; round++) {
		ASSERT(outfile_begin(&a, test_path("d1.h5"), false, &err) == 0);
		ASSERT((f = outfile_fopen(&a)) != NULL);
		fclose(f);
		ASSERT(outfile_commit(&a, &err) == 0);
		ASSERT(!exists(test_path("d1.h5"))); /* waits for the others */
		ASSERT(outfile_begin(&b, test_path("d2.csv"), false, &err) == 0);
		ASSERT((f = outfile_fopen(&b)) != NULL);
		fclose(f);
		if (round == 0) {
			/* the second output failed: the command ends, nothing stays */
			outfile_abort(&b);
			outfile_cleanup();
			ASSERT(!exists(test_path("d1.h5")) && !exists(test_path("d2.csv")));
			ASSERT_INT(count_prefix("d[12]"), 0);
		} else {
			ASSERT(outfile_commit(&b, &err) == 0);
			ASSERT(outfile_commit_all(&err) == 0);
			ASSERT(exists(test_path("d1.h5")) && exists(test_path("d2.csv")));
			ASSERT_INT(count_prefix("d[12].*tmp"), 0);
		}
	}
	outfile_defer_commits(false);
}

/* A child begins an output, writes to it and is killed by `sig`. */
static void killed_while_writing(int sig, const char *name)
{
	struct dl_err err = DL_ERR_INIT;
	struct outfile of;
	char prefix[128];
	int status;
	pid_t pid = fork();

	if (pid == 0) {
		/* as a foreground command: a background job inherits SIGINT ignored,
		 * which outfile_install_cleanup rightly leaves ignored */
		signal(sig, SIG_DFL);
		outfile_install_cleanup();
		if (outfile_begin(&of, test_path(name), false, &err) == 0) {
			FILE *f = outfile_fopen(&of);
			fputs("half", f);
			fflush(f);
			kill(getpid(), sig);
		}
		_exit(3);
	}
	ASSERT(waitpid(pid, &status, 0) == pid);
	ASSERT_MSG(WIFSIGNALED(status) && WTERMSIG(status) == sig, "status %#x", status);
	snprintf(prefix, sizeof(prefix), "%s", name);
	ASSERT_INT(count_prefix(prefix), 0);
}

TEST(signals_remove_temporary_files)
{
	killed_while_writing(SIGTERM, "sigterm.h5");
	killed_while_writing(SIGINT, "sigint.h5");
	killed_while_writing(SIGHUP, "sighup.h5");
}

TEST(in_place_outputs_refuse_symlinks)
{
	struct dl_err err = DL_ERR_INIT;
	const char *target = test_path("target.h5"), *dang = test_path("dangling.h5");
	const char *link_ = test_path("live.h5"), *plain = test_path("plain.log");
	int fd;

	ASSERT(symlink(target, dang) == 0);
	ASSERT_INT(outfile_inplace_prepare(dang, true, &err), DL_EINVAL);
	ASSERT(strstr(err.msg, "symbolic link") != NULL);
	ASSERT(!exists(target)); /* nothing created through it */
	put(target, "someone's file\n");
	ASSERT(symlink(target, link_) == 0);
	ASSERT(outfile_inplace_open(link_, true, &err) < 0);
	ASSERT_STR(get(target), "someone's file\n");
	ASSERT_INT(outfile_claim(link_, true, OF_INPLACE, &err), DL_EINVAL);
	put(plain, "old log\n");
	ASSERT(outfile_inplace_open(plain, false, &err) < 0);
	ASSERT_INT(err.code, DL_EEXIST);
	ASSERT((fd = outfile_inplace_open(plain, true, &err)) >= 0);
	close(fd);
	ASSERT_STR(get(plain), "");
}

struct seen {
	int n, running;
	char last[4200];
};

static void note(const char *tmp, long pid, bool running, void *ctx)
{
	struct seen *s = ctx;
	s->n++;
	s->running += running;
	snprintf(s->last, sizeof(s->last), "%s", tmp);
	(void)pid;
}

TEST(temporary_files_beside_a_run_are_found)
{
	char name[4200];
	struct seen s = { 0 };
	pid_t dead = fork();

	if (dead == 0)
		_exit(0);
	waitpid(dead, NULL, 0); /* a pid that is surely gone */
	snprintf(name, sizeof(name), "%s.tmp-%ld-0badf00d", test_path("run.h5"), (long)dead);
	put(name, "");
	put(test_path("run.h5"), "");
	put(test_path("run.h5.tmp-notapid"), "");
	put(test_path("run.h5x.tmp-1-00000000"), "");
	ASSERT_INT(outfile_find_temps(test_path("run.h5"), note, &s), 1);
	ASSERT_INT(s.running, 0);
	ASSERT_STR(s.last, name);
	snprintf(name, sizeof(name), "%s.tmp-%ld-00000001", test_path("run.h5"), (long)getpid());
	put(name, "");
	memset(&s, 0, sizeof(s));
	ASSERT_INT(outfile_find_temps(test_path("run.h5"), note, &s), 2);
	ASSERT_INT(s.running, 1);
}

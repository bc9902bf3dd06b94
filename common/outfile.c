/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * outfile.c - safe output files (see outfile.h for the promises).
 *
 * Three process-wide tables: the declared inputs (device, inode), the
 * claimed outputs (so a command cannot name one file twice), and the
 * registry of temporary files that the exit and signal cleanup removes.
 * The registry is a static array of fixed-size paths whose `state` is
 * set only after the path is complete, so the signal handler can read it
 * at any moment and only calls unlink(2).
 */
#include "outfile.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

enum { SLOT_FREE, SLOT_ACTIVE, SLOT_READY };

#define MAX_SLOTS 32
#define MAX_INPUTS 256
#define MAX_CLAIMS 32

struct slot {
	volatile sig_atomic_t state;
	bool force;
	char tmp[4096];
	char final[4096];
};

static struct slot slots[MAX_SLOTS];
static struct {
	dev_t dev;
	ino_t ino;
	char path[256];
} inputs[MAX_INPUTS];
static int n_inputs;
static char claims[MAX_CLAIMS][PATH_MAX + 256];
static int n_claims;
static bool deferred;

void outfile_add_input(const char *path)
{
	struct stat st;

	if (!path || n_inputs == MAX_INPUTS || stat(path, &st) != 0)
		return;
	inputs[n_inputs].dev = st.st_dev;
	inputs[n_inputs].ino = st.st_ino;
	dl_strlcpy(inputs[n_inputs].path, path, sizeof(inputs[0].path));
	n_inputs++;
}

/* The declared input that `st` is, or NULL. */
static const char *input_named(const struct stat *st)
{
	for (int i = 0; i < n_inputs; i++)
		if (inputs[i].dev == st->st_dev && inputs[i].ino == st->st_ino)
			return inputs[i].path;
	return NULL;
}

static const char *kind_of(mode_t m)
{
	return S_ISDIR(m)  ? "a directory"
	     : S_ISCHR(m)  ? "a character device"
	     : S_ISBLK(m)  ? "a block device"
	     : S_ISFIFO(m) ? "a FIFO"
	     : S_ISSOCK(m) ? "a socket"
	     : S_ISLNK(m)  ? "a symbolic link"
			   : "not a regular file";
}

/*
 * What may be done with `path` as an output: 0 and *direct when it is
 * written as it is (a device, FIFO or "-" for OF_STREAM), 0 when a new
 * file goes there, else a refusal.
 */
static int check_target(const char *path, bool force, unsigned how, bool *direct,
			struct dl_err *err)
{
	struct stat lst, st;
	const char *in;

	*direct = false;
	if (!strcmp(path, "-")) {
		if (how & OF_STREAM) {
			*direct = true;
			return 0;
		}
		return dl_fail(err, DL_EUSAGE,
			       "-: this output cannot go to standard output (it needs a file)");
	}
	if (lstat(path, &lst) != 0)
		return errno == ENOENT ? 0 : dl_fail(err, DL_EIO, "%s: %s", path, strerror(errno));
	if (S_ISLNK(lst.st_mode) && (how & OF_INPLACE))
		return dl_fail(err, DL_EINVAL,
			       "%s: is a symbolic link; an output written in place "
			       "must not be one (give the link's target)",
			       path);
	if (S_ISLNK(lst.st_mode) && stat(path, &st) != 0)
		st = lst; /* dangling: the link itself would be replaced */
	else if (!S_ISLNK(lst.st_mode))
		st = lst;
	if ((in = input_named(&st)) && !strcmp(in, path))
		return dl_fail(err, DL_EINVAL,
			       "%s: is an input of this command; refusing to "
			       "overwrite an input (even with --force)",
			       path);
	if (in)
		return dl_fail(err, DL_EINVAL,
			       "%s: is the same file as the input %s; refusing to "
			       "overwrite an input (even with --force)",
			       path, in);
	if ((how & OF_STREAM) && !(how & OF_INPLACE) &&
	    (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
		*direct = true;
		return 0;
	}
	if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
		return dl_fail(err, DL_EINVAL, "%s: is %s; this output must be a regular file",
			       path, kind_of(st.st_mode));
	if (!force)
		return dl_fail(err, DL_EEXIST, "%s: file exists (use --force to overwrite)", path);
	return 0;
}

/* "dir-resolved/base": one spelling per file, existing or not. */
static void identity(const char *path, char *out, size_t n)
{
	char a[4096], b[4096], real[PATH_MAX];

	dl_strlcpy(a, path, sizeof(a));
	dl_strlcpy(b, path, sizeof(b));
	if (realpath(dirname(a), real))
		snprintf(out, n, "%s/%s", real, basename(b));
	else
		snprintf(out, n, "%s", path);
}

int outfile_claim(const char *path, bool force, unsigned how, struct dl_err *err)
{
	char id[sizeof(claims[0])];
	bool direct;
	int rc;

	if ((rc = check_target(path, force, how, &direct, err)))
		return rc;
	if (direct)
		return 0;
	identity(path, id, sizeof(id));
	for (int i = 0; i < n_claims; i++)
		if (!strcmp(claims[i], id))
			return dl_fail(err, DL_EINVAL, "%s: named as two outputs of one command",
				       path);
	if (n_claims < MAX_CLAIMS)
		dl_strlcpy(claims[n_claims++], id, sizeof(claims[0]));
	return 0;
}

/* A free registry slot, or -1. */
static int take_slot(void)
{
	for (int i = 0; i < MAX_SLOTS; i++)
		if (slots[i].state == SLOT_FREE)
			return i;
	return -1;
}

/* PATH.tmp-PID-XXXXXXXX: random, so it cannot be guessed and planted. */
static int fresh_name(const char *path, char *out, size_t n, struct dl_err *err)
{
	for (int tries = 0; tries < 16; tries++) {
		unsigned int r = 0;
		struct stat st;
		if (getrandom(&r, sizeof(r), 0) != (ssize_t)sizeof(r))
			r ^= (unsigned int)rand();
		if (snprintf(out, n, "%s.tmp-%ld-%08x", path, (long)getpid(), r) >= (int)n)
			return dl_fail(err, DL_EUSAGE, "%s: path too long", path);
		if (lstat(out, &st) != 0 && errno == ENOENT)
			return 0;
	}
	return dl_fail(err, DL_EIO, "%s: no free temporary name", path);
}

static int begin(struct outfile *of, const char *path, bool force, unsigned how, struct dl_err *err)
{
	struct slot *s;
	int rc;

	memset(of, 0, sizeof(*of));
	of->slot = -1;
	if (!dl_strlcpy(of->final_path, path, sizeof(of->final_path)))
		return dl_fail(err, DL_EUSAGE, "%s: path too long", path);
	if ((rc = check_target(path, force, how, &of->direct, err)))
		return rc;
	if (of->direct) {
		dl_strlcpy(of->tmp_path, path, sizeof(of->tmp_path));
		of->active = true;
		return 0;
	}
	if ((rc = fresh_name(path, of->tmp_path, sizeof(of->tmp_path), err)))
		return rc;
	if ((of->slot = take_slot()) < 0)
		return dl_fail(err, DL_EIO, "%s: too many outputs at once", path);
	s = &slots[of->slot];
	memcpy(s->tmp, of->tmp_path, sizeof(s->tmp));
	memcpy(s->final, of->final_path, sizeof(s->final));
	s->force = force;
	atomic_signal_fence(memory_order_seq_cst);
	s->state = SLOT_ACTIVE;
	of->active = true;
	return 0;
}

int outfile_begin(struct outfile *of, const char *path, bool force, struct dl_err *err)
{
	return begin(of, path, force, OF_FILE, err);
}

int outfile_begin_stream(struct outfile *of, const char *path, bool force, struct dl_err *err)
{
	return begin(of, path, force, OF_STREAM, err);
}

int outfile_open_fd(struct outfile *of)
{
	struct stat st;
	int fd;

	if (!of->direct)
		return open(of->tmp_path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
			    0666);
	if (!strcmp(of->final_path, "-"))
		return fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 0);
	/* no O_CREAT, no O_TRUNC: a device or FIFO as it is */
	fd = open(of->final_path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
	if (fd >= 0 && (fstat(fd, &st) || !(S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)))) {
		close(fd);
		errno = EEXIST; /* replaced by a file since the check */
		return -1;
	}
	return fd;
}

FILE *outfile_fopen(struct outfile *of)
{
	int fd = outfile_open_fd(of);
	FILE *f;

	if (fd < 0)
		return NULL;
	if (!(f = fdopen(fd, "w")))
		close(fd);
	return f;
}

FILE *outfile_open_stream(struct outfile *of, const char *path, bool force, struct dl_err *err)
{
	FILE *f;

	if (outfile_begin_stream(of, path, force, err))
		return NULL;
	if (!(f = outfile_fopen(of))) {
		dl_fail(err, DL_EIO, "%s: cannot create: %s", path, strerror(errno));
		outfile_abort(of);
	}
	return f;
}

int outfile_close_stream(struct outfile *of, FILE *f, int rc, struct dl_err *err)
{
	int bad = fflush(f) != 0 || ferror(f);
	int e = errno;

	if (fclose(f) != 0 && !bad) {
		bad = 1;
		e = errno;
	}
	if (!rc && bad)
		rc = dl_fail(err, DL_EIO, "%s: write failed: %s", of->final_path,
			     e ? strerror(e) : "I/O error");
	if (rc) {
		outfile_abort(of);
		return rc;
	}
	return outfile_commit(of, err);
}

static void release(struct outfile *of)
{
	if (of->slot >= 0)
		slots[of->slot].state = SLOT_FREE;
	of->slot = -1;
	of->active = false;
}

/* Renames slot `s` into place: without force never over a file that
 * appeared after the check (RENAME_NOREPLACE where the filesystem has it). */
static int rename_slot(struct slot *s)
{
	if (!s->force && renameat2(AT_FDCWD, s->tmp, AT_FDCWD, s->final, RENAME_NOREPLACE) == 0)
		return 0;
	if (!s->force && errno != EINVAL && errno != ENOSYS)
		return -1;
	return rename(s->tmp, s->final);
}

static int commit(struct outfile *of, bool defer, struct dl_err *err)
{
	struct slot *s;
	int fd, e;

	if (!of->active)
		return dl_fail(err, DL_EUSAGE, "outfile_commit without begin");
	if (of->direct) {
		of->active = false;
		return 0;
	}
	s = &slots[of->slot];
	fd = open(of->tmp_path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
	if (fd < 0 || fsync(fd) != 0) {
		e = errno;
		if (fd >= 0)
			close(fd);
		outfile_abort(of);
		return dl_fail(err, DL_EIO, "%s: cannot sync: %s", of->final_path, strerror(e));
	}
	close(fd);
	if (defer) {
		s->state = SLOT_READY; /* outfile_commit_all renames it */
		of->slot = -1;
		of->active = false;
		return 0;
	}
	if (rename_slot(s) != 0) {
		e = errno;
		outfile_abort(of);
		return dl_fail(err, e == EEXIST ? DL_EEXIST : DL_EIO,
			       "%s: cannot rename into place: %s", of->final_path, strerror(e));
	}
	release(of);
	return 0;
}

int outfile_commit(struct outfile *of, struct dl_err *err)
{
	return commit(of, deferred, err);
}

int outfile_commit_now(struct outfile *of, struct dl_err *err)
{
	return commit(of, false, err);
}

void outfile_abort(struct outfile *of)
{
	if (of->active && !of->direct)
		unlink(of->tmp_path);
	release(of);
}

void outfile_defer_commits(bool on)
{
	deferred = on;
}

int outfile_commit_all(struct dl_err *err)
{
	for (int i = 0; i < MAX_SLOTS; i++) {
		struct slot *s = &slots[i];
		if (s->state != SLOT_READY)
			continue;
		if (rename_slot(s) != 0) {
			int e = errno;
			outfile_cleanup();
			return dl_fail(err, DL_EIO, "%s: cannot rename into place: %s", s->final,
				       strerror(e));
		}
		s->state = SLOT_FREE;
	}
	return 0;
}

void outfile_cleanup(void)
{
	for (int i = 0; i < MAX_SLOTS; i++)
		if (slots[i].state != SLOT_FREE) {
			unlink(slots[i].tmp);
			slots[i].state = SLOT_FREE;
		}
}

static void on_signal(int sig)
{
	int saved = errno;

	outfile_cleanup();
	/* die of the signal as if there were no handler */
	signal(sig, SIG_DFL);
	raise(sig);
	errno = saved;
}

void outfile_install_cleanup(void)
{
	static const int sigs[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE };
	struct sigaction sa = { .sa_handler = on_signal };

	sigemptyset(&sa.sa_mask);
	for (size_t i = 0; i < sizeof(sigs) / sizeof(sigs[0]); i++)
		sigaddset(&sa.sa_mask, sigs[i]);
	for (size_t i = 0; i < sizeof(sigs) / sizeof(sigs[0]); i++) {
		struct sigaction old;
		/* keep an ignored signal ignored (nohup, a shell's background job) */
		if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
			continue;
		sigaction(sigs[i], &sa, NULL);
	}
	atexit(outfile_cleanup);
}

int outfile_inplace_prepare(const char *path, bool force, struct dl_err *err)
{
	bool direct;
	int rc = check_target(path, force, OF_INPLACE, &direct, err);

	if (rc)
		return rc;
	if (unlink(path) != 0 && errno != ENOENT)
		return dl_fail(err, DL_EIO, "%s: cannot replace: %s", path, strerror(errno));
	return 0;
}

int outfile_inplace_open(const char *path, bool force, struct dl_err *err)
{
	int fd;

	if (outfile_inplace_prepare(path, force, err))
		return -1;
	fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
	if (fd < 0)
		dl_fail(err, errno == EEXIST ? DL_EEXIST : DL_EIO, "cannot create '%s': %s", path,
			strerror(errno));
	return fd;
}

int outfile_find_temps(const char *path,
		       void (*fn)(const char *tmp, long pid, bool running, void *ctx), void *ctx)
{
	char a[4096], b[4096], prefix[4200], full[8400];
	const char *dir, *base;
	struct dirent *e;
	DIR *d;
	int n = 0;

	dl_strlcpy(a, path, sizeof(a));
	dl_strlcpy(b, path, sizeof(b));
	dir = dirname(a);
	base = basename(b);
	snprintf(prefix, sizeof(prefix), "%s.tmp-", base);
	if (!(d = opendir(dir)))
		return 0;
	while ((e = readdir(d))) {
		char *end;
		long pid;
		if (strncmp(e->d_name, prefix, strlen(prefix)))
			continue;
		pid = strtol(e->d_name + strlen(prefix), &end, 10);
		if (end == e->d_name + strlen(prefix) || pid <= 0)
			continue;
		snprintf(full, sizeof(full), "%s%s%s", strchr(path, '/') ? dir : "",
			 strchr(path, '/') ? "/" : "", e->d_name);
		fn(full, pid, kill((pid_t)pid, 0) == 0 || errno == EPERM, ctx);
		n++;
	}
	closedir(d);
	return n;
}

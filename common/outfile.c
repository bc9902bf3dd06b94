/*
 * outfile.c - temporary-name-then-rename output files (see outfile.h).
 */
#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int outfile_begin(struct outfile *of, const char *path, bool force,
		  struct dl_err *err)
{
	struct stat st;

	memset(of, 0, sizeof(*of));
	if (!dl_strlcpy(of->final_path, path, sizeof(of->final_path)))
		return dl_fail(err, DL_EUSAGE, "%s: path too long", path);
	if (!force && stat(path, &st) == 0)
		return dl_fail(err, DL_EEXIST,
			       "%s: file exists (use --force to overwrite)", path);
	/* Same directory as the target, so the final rename is atomic. */
	if (snprintf(of->tmp_path, sizeof(of->tmp_path), "%s.tmp-%ld", path,
		     (long)getpid()) >= (int)sizeof(of->tmp_path))
		return dl_fail(err, DL_EUSAGE, "%s: path too long", path);
	unlink(of->tmp_path);
	of->active = true;
	return 0;
}

int outfile_commit(struct outfile *of, struct dl_err *err)
{
	int fd;

	if (!of->active)
		return dl_fail(err, DL_EUSAGE, "outfile_commit without begin");
	fd = open(of->tmp_path, O_RDONLY);
	if (fd < 0 || fsync(fd) != 0) {
		int e = errno;
		if (fd >= 0)
			close(fd);
		outfile_abort(of);
		return dl_fail(err, DL_EIO, "%s: cannot sync: %s",
			       of->final_path, strerror(e));
	}
	close(fd);
	if (rename(of->tmp_path, of->final_path) != 0) {
		int e = errno;
		outfile_abort(of);
		return dl_fail(err, DL_EIO, "%s: cannot rename into place: %s",
			       of->final_path, strerror(e));
	}
	of->active = false;
	return 0;
}

void outfile_abort(struct outfile *of)
{
	if (of->active)
		unlink(of->tmp_path);
	of->active = false;
}

/*
 * outfile.h - write an output file under a temporary name, rename it into
 * place only when it is complete.
 *
 * This is how ditherlab keeps its promise that a crash, a full disk or a
 * bad input never leaves a half-written file under the final name: every
 * writer asks outfile_begin() for a temporary path next to the target
 * (same directory, so rename(2) is atomic), writes there, and calls
 * outfile_commit() at the end or outfile_abort() on any failure.
 */
#ifndef DL_OUTFILE_H
#define DL_OUTFILE_H

#include <stdbool.h>
#include "dl.h"

struct outfile {
	char final_path[4096];
	char tmp_path[4096];
	bool active;
};

/*
 * Prepare to write `path`.  Fails with DL_EEXIST when the path exists and
 * `force` is false.  On success of->tmp_path is the name to write to (a
 * file that does not exist yet).  Returns 0 / on error a DL_E* code.
 */
int outfile_begin(struct outfile *of, const char *path, bool force,
		  struct dl_err *err);

/* fsync and rename the temporary file to the final name.  Returns 0 / on
 * error a DL_E* code (and the temporary file is removed). */
int outfile_commit(struct outfile *of, struct dl_err *err);

/* Remove the temporary file, if any.  Safe to call twice.  Cannot fail. */
void outfile_abort(struct outfile *of);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * levlimits.h - the level-limits table (formats/level-limits.md): the
 * highest coupled dither level each measuring axis may show, which
 * `ditherlab monitor --reference TABLE` draws beside the live levels and
 * flags when exceeded.  A text file of "WHO LIMIT" lines, WHO a channel
 * (1x), a point (3), an axis (z) or all; later lines override earlier.
 */
#ifndef DL_LEVLIMITS_H
#define DL_LEVLIMITS_H

#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"
#include "chantab.h"

#define LIM_MAX_BYTES (1 << 20) /* a limits table is a few lines */

/* Parses `text` (len bytes; `name` heads messages) against the channels
 * of `t` into limit[channel] (m/s^2 peak; NAN where no line applies).
 * Returns the number of channels with a limit (>= 1), or DL_EINVAL with
 * "NAME:LINE: problem" in err. */
int lim_parse(const char *text, size_t len, const char *name, const struct chantab *t,
	      double limit[CHT_MAX_CHANNELS], struct dl_err *err);

/* lim_parse on the file at `path`.  Same returns; DL_EIO when it cannot
 * be read. */
int lim_load(const char *path, const struct chantab *t, double limit[CHT_MAX_CHANNELS],
	     struct dl_err *err);

/* Whether `path` looks like a limits table rather than an HDF5 file (its
 * first bytes are not the HDF5 signature).  Cannot fail: an unreadable
 * file is "not a table" and its reader says why. */
bool lim_probe(const char *path);

#endif

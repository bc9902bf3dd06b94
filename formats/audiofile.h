/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * audiofile.h - what is checked in a multichannel audio file's header
 * before anything is sized from it.  libsndfile parses the containers
 * (WAV, RF64, W64, CAF, AIFF, FLAC, ...); these checks bound what a
 * damaged or hostile header claims: the sample rate, a frame count the
 * file's bytes can hold, a run no longer than the time format holds, and
 * the frames a header announces but the file lacks (libsndfile silently
 * shortens such files).  The importer is acquire/audio.c.
 */
#ifndef DL_AUDIOFILE_H
#define DL_AUDIOFILE_H

#include <sndfile.h>
#include <stdint.h>
#include "../common/dl.h"

/* Bounds the sizes of the header fi of the file at `path`: a rate within
 * the channel table's limit, at least one frame, no more frames than the
 * file's bytes hold (uncompressed containers), a run of at most
 * DL_TIME_MAX_S.  Returns 0 / DL_EINVAL with detail. */
int audiofile_check_header(const char *path, const SF_INFO *fi, struct dl_err *err);

/* Sample frames the header of sf announces but the file lacks, from
 * libsndfile's log ("data : N (should be M)"); 1 when it says so but the
 * size of a frame is unknown, 0 when nothing is missing. */
int64_t audiofile_truncated_frames(SNDFILE *sf, const SF_INFO *fi);

#endif

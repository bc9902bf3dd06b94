/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * fuzzutil.h - what the fuzz targets that read files share: an HDF5 file
 * image opened through the core driver (no disk), and for parsers that
 * take a path, a scratch file per process in memory-backed /dev/shm (or
 * $TMPDIR) rewritten for every input; a small channel table; the audio
 * import as the audio and RLG side-file targets run it.
 */
#ifndef DL_FUZZUTIL_H
#define DL_FUZZUTIL_H

#include "../../acquire/import.h"
#include "../../formats/chantab.h"

#include <hdf5.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A file-access list that opens `data` as an HDF5 file image (HDF5 copies
 * it); close with H5Pclose. */
static inline hid_t fuzz_image_fapl(const uint8_t *data, size_t size)
{
	hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);

	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
	H5Pset_fapl_core(fapl, 1 << 16, 0);
	if (size)
		H5Pset_file_image(fapl, (void *)data, size);
	return fapl;
}

/* Path of this process's scratch file `name` (e.g. "in.csv"). */
static inline const char *fuzz_path(const char *name, char *buf, size_t n)
{
	const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR");

	snprintf(buf, n, "%s/dlfuzz-%ld-%s", dir ? dir : "/tmp", (long)getpid(), name);
	return buf;
}

/* Writes data to scratch file `name`; returns its path in buf, or NULL. */
static inline const char *fuzz_file(const char *name, const void *data, size_t size, char *buf,
				    size_t n)
{
	FILE *f = fopen(fuzz_path(name, buf, n), "wb");

	if (!f)
		return NULL;
	if (size && fwrite(data, 1, size, f) != size) {
		fclose(f);
		return NULL;
	}
	return fclose(f) ? NULL : buf;
}

/* A small valid channel table: one triaxial point and one gyro. */
static const char fuzz_chantab[] =
	"[daq]\nsample_rate_Hz = 256\nrlg_rate_Hz = 1\nfull_scale_V = 1.0\n"
	"sensitivity_mV_per_g = 10.0\n[point 1]\nposition_mm = 0, 0, 0\n"
	"[gyro 1]\naxis = z\ndither_Hz = 490\nscale_arcsec_per_count = 0.001\n";

/* That table, parsed once. */
static inline struct chantab *fuzz_table(void)
{
	static struct chantab *t;
	struct dl_err err = DL_ERR_INIT;

	if (!t) {
		t = calloc(1, sizeof(*t));
		if (cht_parse(t, fuzz_chantab, strlen(fuzz_chantab), "fuzz.channels", &err))
			abort();
	}
	return t;
}

/* Imports audio file `source` (with RLG side file `rlg`, or NULL) with
 * that table into a scratch run file, removed after. */
static inline void fuzz_import_audio(const char *source, const char *rlg)
{
	struct import_opts o = { 0 };
	struct import_stats st = { 0 };
	struct dl_err err = DL_ERR_INIT;
	char out[256];

	o.source = source;
	o.rlg_file = rlg;
	o.output = fuzz_path("out.h5", out, sizeof(out));
	o.t = fuzz_table();
	o.force = o.quiet = true;
	import_audio(&o, &st, &err);
	unlink(out);
}

#endif

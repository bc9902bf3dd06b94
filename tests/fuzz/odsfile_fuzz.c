/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * odsfile_fuzz.c - libFuzzer target for the ODS-file reader
 * (formats/odsfile.c, what `model torque` and `model fit` read): the input
 * is an HDF5 file image opened through the core driver.  A file that reads
 * is written back to a scratch file and read again, which must succeed
 * with the same shapes.  Seed: a small ODS file of a two-point run.
 */
#include "../../formats/odsfile.h"
#include "fuzzutil.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	hid_t fapl = fuzz_image_fapl(data, size);
	struct dl_err err = DL_ERR_INIT;
	struct ods_set s, back;
	char out[256];

	memset(&back, 0, sizeof(back));
	if (ods_file_read_fapl("fuzz.h5", fapl, &s, &err) == 0) {
		fuzz_path("out.h5", out, sizeof(out));
		if (ods_file_write(out, &s, true, "fuzz", &err) ||
		    ods_file_read(out, &back, &err) || back.ngyro != s.ngyro)
			abort(); /* what the reader accepts, the writer must keep */
		for (int g = 0; g < s.ngyro; g++)
			if (back.gyro[g].nline != s.gyro[g].nline ||
			    back.gyro[g].reference != s.gyro[g].reference)
				abort();
		unlink(out);
	}
	ods_set_release(&s);
	ods_set_release(&back);
	H5Pclose(fapl);
	return 0;
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * specfile_fuzz.c - libFuzzer target for the spectrum-file reader
 * (formats/specfile.c, what `peaks` and `report` read): the input is an
 * HDF5 file image opened through the core driver.  A file that reads is
 * exported as CSV to a scratch file too.  Seeds: a small spectrum file and
 * crafted copies (tests/formats/crafted_h5.py).
 */
#include "../../formats/specfile.h"
#include "fuzzutil.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	hid_t fapl = fuzz_image_fapl(data, size);
	struct dl_err err = DL_ERR_INIT;
	struct specfile s;
	char out[256];

	if (spf_read_fapl("fuzz.h5", fapl, &s, &err) == 0 &&
	    s.n_lines * (size_t)s.n_channels < 100000) {
		const char *unit;
		spf_quantity(&s, "psd", &unit);
		spf_write_csv(fuzz_path("out.csv", out, sizeof(out)), &s, "peak", true, &err);
		unlink(out);
	}
	spf_release(&s);
	H5Pclose(fapl);
	return 0;
}

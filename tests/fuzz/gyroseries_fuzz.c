/*
 * gyroseries_fuzz.c - libFuzzer target for the text/CSV and .npy gyro
 * series parsers (outside input).  Whatever comes back is run through the
 * Allan and accuracy code too, so NAN/odd lengths reach them.
 */
#include "../../analyze/gyroseries.h"
#include "../../analyze/allan.h"
#include "../../analyze/accuracy.h"

#include <stdint.h>
#include <stdlib.h>

static void exercise(struct gyro_series *s, int n)
{
	for (int i = 0; i < n; i++) {
		struct dl_err err = DL_ERR_INIT;
		struct allan *a = allan_create(s[i].rate, s[i].n, s[i].tau0, &err);
		struct accuracy_result r;
		struct accuracy_opts o = { .window_s = 2 * s[i].tau0 };

		if (a) {
			size_t m[64], nm = allan_taus(ALLAN_TAUS_OCTAVE, a, m, 64), np;
			struct allan_point p[64];

			if (nm > 64)
				nm = 64;
			allan_compute(a, ALLAN_TOTDEV, m, nm, NULL, p, &np, &err);
			allan_compute(a, ALLAN_OHDEV, m, nm, NULL, p, &np, &err);
			allan_destroy(a);
		}
		accuracy_compute(s[i].rate, s[i].n, s[i].tau0, &o, &r, &err);
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct gyro_series *s;
	int n;
	struct dl_err err = DL_ERR_INIT;
	struct gyroseries_opts o = { .rate_Hz = 1 };

	if (gyroseries_parse_text((const char *)data, size, "fuzz", &o, &s, &n, &err) == 0) {
		exercise(s, n);
		gyroseries_destroy(s, n);
	}
	if (gyroseries_parse_npy(data, size, "fuzz", &o, &s, &n, &err) == 0) {
		exercise(s, n);
		gyroseries_destroy(s, n);
	}
	return 0;
}

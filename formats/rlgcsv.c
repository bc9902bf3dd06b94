/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * rlgcsv.c - parser of the RLG side file (formats/rlgcsv.h).  Lines are
 * read with fgets into a fixed buffer; numbers with strtoll, each checked
 * against the field's end and the int32 range, so no field of a damaged
 * file reaches the caller unchecked.
 */
#include "rlgcsv.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

bool rlgcsv_named(const char *path)
{
	size_t n = strlen(path);
	return n > 4 && !strcasecmp(path + n - 4, ".csv");
}

int rlgcsv_read(const char *path, int n_gyros, rlgcsv_fn fn, void *user, struct dl_err *err)
{
	FILE *f = fopen(path, "r");
	char line[4096];
	int64_t ln = 0, rows = 0;
	int rc = 0;
	if (!f)
		return dl_fail(err, DL_EIO, "cannot open '%s': %s", path, strerror(errno));
	while (!rc && fgets(line, sizeof(line), f)) {
		ln++;
		line[strcspn(line, "\r\n")] = 0;
		if (!line[0] || line[0] == '#')
			continue;
		if (ln == 1 || !strncmp(line, "second", 6)) {
			int fields = 1;
			for (char *p = line; *p; p++)
				fields += *p == ',';
			if (strncmp(line, "second", 6) || fields != 1 + n_gyros)
				rc = dl_fail(err, DL_EINVAL,
					     "%s:%lld: header must be 'second' and %d gyro columns",
					     path, (long long)ln, n_gyros);
			continue;
		}
		char *p = line, *end;
		long long sec = strtoll(p, &end, 10);
		if (end == p || *end != ',' || sec < 0) {
			rc = dl_fail(err, DL_EINVAL, "%s:%lld: expected 'SECOND,COUNTS,...'", path,
				     (long long)ln);
			break;
		}
		rows++;
		p = end + 1;
		for (int g = 0; g < n_gyros && !rc; g++) {
			if (*p == ',' || !*p) { /* missing */
				p += *p == ',';
				continue;
			}
			long long v = strtoll(p, &end, 10);
			if (end == p || (*end && *end != ',') || v < INT32_MIN || v > INT32_MAX) {
				rc = dl_fail(err, DL_EINVAL, "%s:%lld: gyro %d: bad count", path,
					     (long long)ln, g + 1);
				break;
			}
			rc = fn(user, sec, g, (int32_t)v, ln, line, err);
			p = *end ? end + 1 : end;
		}
	}
	fclose(f);
	if (!rc && !rows)
		rc = dl_fail(err, DL_EINVAL,
			     "%s: no RLG data: %lld line(s), no 'SECOND,COUNTS,...' row", path,
			     (long long)ln);
	return rc;
}

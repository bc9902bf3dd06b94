/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * torques.c - reader of identified dither torques (formats/torques.h,
 * formats/torques.md).  libjansson parses; this file checks the shape
 * and names every problem with the record it is in.
 */
#include "torques.h"
#include "inifile.h"
#include "../common/sha256.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One record {"gyro": "gN", "torque_Nm": [re, im], ...}. */
static int take_record(struct torque_set *ts, json_t *r, int k, bool seen[], const char *name,
		       struct dl_err *err)
{
	json_t *g = json_object_get(r, "gyro"), *t = json_object_get(r, "torque_Nm");
	const char *gs;
	char *end;
	long n;

	if (!json_is_object(r))
		return dl_fail(err, DL_EINVAL, "%s: record %d: not an object", name, k);
	if (!json_is_string(g))
		return dl_fail(err, DL_EINVAL, "%s: record %d: no \"gyro\" name (\"g1\" ...)", name,
			       k);
	gs = json_string_value(g);
	n = gs[0] == 'g' ? strtol(gs + 1, &end, 10) : 0;
	if (gs[0] != 'g' || end == gs + 1 || *end || n < 1)
		return dl_fail(err, DL_EINVAL, "%s: record %d: '%s' is not a gyro name (gN)", name,
			       k, gs);
	if (n > ts->n_gyros)
		return dl_fail(err, DL_EINVAL,
			       "%s: record %d: gyro '%s' is not in the IMU file (it has %d gyros)",
			       name, k, gs, ts->n_gyros);
	if (seen[n - 1])
		return dl_fail(err, DL_EINVAL, "%s: record %d: gyro '%s' given twice", name, k, gs);
	if (!json_is_array(t) || json_array_size(t) != 2 || !json_is_number(json_array_get(t, 0)) ||
	    !json_is_number(json_array_get(t, 1)))
		return dl_fail(err, DL_EINVAL,
			       "%s: record %d (%s): \"torque_Nm\" must be [re, im] in N m", name, k,
			       gs);
	double re = json_number_value(json_array_get(t, 0));
	double im = json_number_value(json_array_get(t, 1));
	if (!isfinite(re) || !isfinite(im) || fabs(re) > 1e6 || fabs(im) > 1e6)
		return dl_fail(err, DL_EINVAL,
			       "%s: record %d (%s): torque %g%+gi N m is not sensible", name, k, gs,
			       re, im);
	seen[n - 1] = true;
	ts->torque_Nm[n - 1] = re + I * im;
	return 0;
}

static int take_array(struct torque_set *ts, json_t *a, int *k, bool seen[], const char *name,
		      struct dl_err *err)
{
	for (size_t i = 0; i < json_array_size(a); i++) {
		int rc = take_record(ts, json_array_get(a, i), ++*k, seen, name, err);
		if (rc)
			return rc;
	}
	return 0;
}

/* One top-level value: an array of records, {"torques"|"gyros": [...]},
 * or a record. */
static int take_value(struct torque_set *ts, json_t *v, int *k, bool seen[], const char *name,
		      struct dl_err *err)
{
	json_t *inner;

	if (json_is_array(v))
		return take_array(ts, v, k, seen, name, err);
	if (json_is_object(v) && !json_object_get(v, "gyro")) {
		inner = json_object_get(v, "torques");
		if (!inner)
			inner = json_object_get(v, "gyros");
		if (!json_is_array(inner))
			return dl_fail(err, DL_EINVAL,
				       "%s: expected gyro records (an array, or one under "
				       "\"torques\"), as `ditherlab model torque` writes",
				       name);
		return take_array(ts, inner, k, seen, name, err);
	}
	return take_record(ts, v, ++*k, seen, name, err);
}

int torques_parse(struct torque_set *ts, const char *text, size_t len, const char *name,
		  int n_gyros, struct dl_err *err)
{
	bool seen[IMU_MAX_GYROS] = { false };
	size_t off = 0;
	int k = 0, rc = 0;

	memset(ts, 0, sizeof(*ts));
	dl_strlcpy(ts->path, name, sizeof(ts->path));
	ts->n_gyros = n_gyros;
	if (n_gyros < 1 || n_gyros > IMU_MAX_GYROS)
		return dl_fail(err, DL_EINVAL, "%s: the IMU file has no gyros to give torques to",
			       name);
	while (!rc) {
		json_error_t je;
		json_t *v;
		while (off < len && text[off] && strchr(" \t\r\n", text[off]))
			off++;
		if (off >= len)
			break;
		v = json_loadb(text + off, len - off,
			       JSON_DISABLE_EOF_CHECK | JSON_REJECT_DUPLICATES, &je);
		if (!v)
			return dl_fail(err, DL_EINVAL, "%s: not JSON: %s (near byte %zu)", name,
				       je.text, off + (size_t)je.position);
		off += (size_t)je.position;
		rc = take_value(ts, v, &k, seen, name, err);
		json_decref(v);
	}
	if (rc)
		return rc;
	for (int g = 0; g < n_gyros; g++)
		if (!seen[g])
			return dl_fail(
				err, DL_EINVAL,
				"%s: no torque for gyro g%d (the IMU file has %d gyros; give "
				"every one, 0 for a gyro that does not dither)",
				name, g + 1, n_gyros);
	{
		struct sha256 h;
		sha256_init(&h);
		sha256_update(&h, text, len);
		sha256_final_hex(&h, ts->sha256);
	}
	return 0;
}

int torques_load(struct torque_set *ts, const char *path, int n_gyros, struct dl_err *err)
{
	char *buf;
	size_t n;
	int rc = inifile_slurp(path, &buf, &n, err);

	if (rc)
		return rc;
	rc = torques_parse(ts, buf, n, path, n_gyros, err);
	free(buf);
	return rc;
}

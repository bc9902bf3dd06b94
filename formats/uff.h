/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * uff.h - Universal File Format writer: header datasets 151 and 164 and
 * dataset 58 ("function at nodal DOF"), ASCII or binary (58b), so modal
 * and vibration software (pyuff, MATLAB readuff, Simcenter, ME'scope) can
 * read ditherlab's spectra and FRFs.
 *
 * Usage:
 *     struct uff_writer *w = uff_create(path, UFF_BINARY, &hdr, force, &err);
 *     struct uff58 r;
 *     uff58_init(&r);                  // defaults: real, even abscissa
 *     r.func_type = UFF_FT_FRF;        // fill DOF, axes, data ...
 *     uff58_write(w, &r, &err);        // one dataset per function
 *     uff_close(w, &err);              // renames the file into place
 * A failed call leaves the writer usable only for uff_abort().
 *
 * Layout written (every ASCII line at most 80 columns, Fortran formats):
 *   151: model name, description, application (80A1 each); date, time,
 *        version 1, version 2, file type 0 (2(10A1),3I10); date/time saved;
 *        program; date/time written.
 *   164: units code 1 "SI", temperature mode 2 (I10,20A1,I10); length, force,
 *        temperature factors 1.0 (3D25.17); temperature offset 273.15 (D25.17).
 *   58:  "    58" (ASCII) or "    58b" + byte order 1 (little endian), float
 *        format 2 (IEEE 754), 11 ASCII lines, payload bytes, 0 0 0 0
 *        (I6,I6,I12,I12,I6,I6,I12,I12);
 *        R1-R5 ID lines (80A1): id[0..4];
 *        R6 (I5,I10,I5,I10,1X,10A1,I10,I4,1X,10A1,I10,I4): function type,
 *           function id, version, load case, response entity/node/direction,
 *           reference entity/node/direction;
 *        R7 (3I10,3E13.5): ordinate data type (4 real double, 6 complex
 *           double), number of points, spacing (1 even, 0 uneven), abscissa
 *           minimum, increment, z value;
 *        R8-R11 (I10,3I5,2(1X,20A1)): abscissa, ordinate numerator, ordinate
 *           denominator, z axis: specific data type, length/force/temperature
 *           exponents, axis label, units label;
 *        R12 data: even real 4E20.12; even complex 4E20.12 as re,im pairs;
 *           uneven real 2(E13.5,E20.12) as x,y; uneven complex
 *           (E13.5,2E20.12) as x,re,im; binary: the same values as
 *           little-endian IEEE doubles, n_bytes = values * 8, followed
 *           directly (no newline) by "    -1".
 * Values with magnitude below 1e-99 are written as 0 so that every E20.12
 * field keeps a two-digit exponent.
 */
#ifndef DL_UFF_H
#define DL_UFF_H

#include <stdbool.h>
#include <stddef.h>
#include "../common/dl.h"

enum uff_encoding { UFF_ASCII = 0, UFF_BINARY = 1 };

/* Function types (record 6 field 1). */
enum {
	UFF_FT_GENERAL = 0,
	UFF_FT_TIME = 1,
	UFF_FT_AUTOSPECTRUM = 2,
	UFF_FT_CROSS_SPECTRUM = 3,
	UFF_FT_FRF = 4,
	UFF_FT_TRANSMISSIBILITY = 5,
	UFF_FT_COHERENCE = 6,
	UFF_FT_PSD = 9,
	UFF_FT_SPECTRUM = 12,
};

/* Specific data types (records 8-11 field 1). */
enum {
	UFF_SDT_UNKNOWN = 0,
	UFF_SDT_GENERAL = 1,
	UFF_SDT_DISPLACEMENT = 8,
	UFF_SDT_VELOCITY = 11,
	UFF_SDT_ACCELERATION = 12,
	UFF_SDT_FORCE = 13,
	UFF_SDT_TIME = 17,
	UFF_SDT_FREQUENCY = 18,
};

/* Direction codes: +-1/2/3 translation X/Y/Z, +-4/5/6 rotation, 0 scalar. */

/* Header of the file (dataset 151).  NULL strings write "NONE". */
struct uff_header {
	const char *model_name;
	const char *description;
	const char *application; /* creating application, e.g. "ditherlab 0.1.0" */
};

/* One axis description (records 8-11). */
struct uff58_axis {
	int data_type; /* UFF_SDT_* */
	int length_exp, force_exp, temp_exp;
	const char *label; /* at most 20 characters are written */
	const char *units;
};

/* One function (dataset 58). */
struct uff58 {
	const char *id[5]; /* ID lines 1-5 (NULL: "NONE") */
	int func_type;     /* UFF_FT_* */
	int func_id, version, load_case;
	const char *rsp_entity; /* 10 characters, NULL: "NONE" */
	int rsp_node, rsp_dir;
	const char *ref_entity;
	int ref_node, ref_dir;
	bool complex_data; /* ordinate type 6 (re, im) instead of 4 */
	size_t n;          /* number of points */
	double x_min, dx;  /* even abscissa */
	const double *x;   /* uneven abscissa (n values), or NULL: even */
	double z_value;
	struct uff58_axis abscissa, ordinate, denominator, z_axis;
	const double *re; /* n ordinate values (real part) */
	const double *im; /* n imaginary parts when complex_data */
};

/* Sets r to an empty real, evenly spaced function with NONE labels and
 * data type 0 on every axis.  Cannot fail. */
void uff58_init(struct uff58 *r);

struct uff_writer;

/* Creates the file (temporary name until uff_close) and writes datasets
 * 151 and 164 (SI units).  Returns NULL with detail in err (DL_EEXIST when
 * the file exists and !force). */
struct uff_writer *uff_create(const char *path, enum uff_encoding enc, const struct uff_header *h,
			      bool force, struct dl_err *err);

/* Writes one dataset 58.  Returns 0 / DL_EINVAL (bad field: n < 1, data
 * NULL, uneven abscissa without x, even abscissa with dx <= 0) or DL_EIO. */
int uff58_write(struct uff_writer *w, const struct uff58 *r, struct dl_err *err);

/* Flushes, closes and renames the file into place; frees w in every case.
 * Returns 0 / on error a DL_E* code (the file is then removed). */
int uff_close(struct uff_writer *w, struct dl_err *err);

/* Closes and removes the partial file.  Accepts NULL.  Cannot fail. */
void uff_abort(struct uff_writer *w);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * odstab.h - the operating deflection shapes of `ditherlab ods` as a
 * table: Markdown (one table per gyro), CSV (one row per gyro and
 * channel) or JSON (one record per gyro and channel, with the keys of
 * issue 14: gyro, freq_Hz, channel, point, axis, amp, phase_deg,
 * coherence).
 */
#ifndef DL_ODSTAB_H
#define DL_ODSTAB_H

#include <stdio.h>
#include "../formats/odsfile.h"

enum ods_format { ODS_FMT_MD = 0, ODS_FMT_CSV, ODS_FMT_JSON };

struct provenance;

/* Writes the shapes of s.  `prov` goes in as the "provenance" object in
 * JSON, as a comment line (prov_text) in md and csv; NULL: none.
 * Returns 0 / DL_EIO. */
int ods_table_write(FILE *f, const struct ods_set *s, enum ods_format fmt,
		    const struct provenance *prov);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile_schema.c - the HDF5 compound types of run-file schema v1.
 */
#include "runfile_schema.h"
#include "h5attr.h"

#include <stdio.h>
#include <string.h>

const char *const rf_frame_cause_names[RF_FRAMES_NCAUSES] = {
	[RF_FRAMES_STORED] = "stored",       [RF_FRAMES_DUPLICATE] = "duplicate",
	[RF_FRAMES_LATE] = "late",           [RF_FRAMES_UNKNOWN_ID] = "unknown_id",
	[RF_FRAMES_MALFORMED] = "malformed", [RF_FRAMES_ERROR] = "error_frame",
	[RF_FRAMES_DROPPED] = "dropped",
};

/* Element type and rank of every dataset of the schema (runfile.md). */
static const struct {
	const char *path;
	struct h5d_want want;
} datasets[] = {
	{ RFP_COUNTS, { H5T_INTEGER, 4, -1, 2 } },     { RFP_CONVERSION, { H5T_FLOAT, 8, 0, 1 } },
	{ RFP_OFFSET, { H5T_FLOAT, 8, 0, 1 } },        { RFP_CHANNELS, { H5T_COMPOUND, 0, 0, 1 } },
	{ RFP_RLG_COUNTS, { H5T_INTEGER, 4, -1, 2 } }, { RFP_RLG_VALID, { H5T_INTEGER, 1, 1, 2 } },
	{ RFP_RLG_SECOND, { H5T_INTEGER, 8, -1, 1 } }, { RFP_GYROS, { H5T_COMPOUND, 0, 0, 1 } },
	{ RFP_GAPS, { H5T_COMPOUND, 0, 0, 1 } },       { RFP_FRAMES, { H5T_COMPOUND, 0, 0, 1 } },
	{ RFP_REJECTS, { H5T_COMPOUND, 0, 0, 1 } },    { RFP_COMPLETE, { H5T_COMPOUND, 0, 0, 1 } },
	{ RFP_STATUS, { H5T_COMPOUND, 0, 0, 0 } },     { RFP_EVENTS, { H5T_COMPOUND, 0, 0, 1 } },
};

const struct rfs_attr rfs_meta_attrs[] = {
	{ RFP_RUN, "imu_serial", true },
	{ RFP_RUN, "label", true },
	{ RFP_RUN, "operator", true },
	{ RFP_RUN, "test_number", true },
	{ RFP_RUN, "location", true },
	{ RFP_RUN, "description", true },
	{ RFP_RUN, "temperature_C", false },
	{ RFP_RUN, "start_time_utc", true },
	{ RFP_RUN, "start_time_unix_ns", false },
	{ RFP_PROV, "ditherlab_version", true },
	{ RFP_PROV, "created_utc", true },
	{ RFP_PROV, "command_line", true },
	{ RFP_PROV, "source_kind", true },
	{ RFP_PROV, "source_file", true },
	{ RFP_PROV, "source_sha256", true },
	{ NULL, NULL, false },
};

const struct h5d_want *rfs_want(const char *path)
{
	static const struct h5d_want none = { H5T_NO_CLASS, 0, 0, -1 };

	for (size_t i = 0; i < sizeof(datasets) / sizeof(datasets[0]); i++)
		if (!strcmp(datasets[i].path, path))
			return &datasets[i].want;
	return &none;
}

#define COMPOUND(st, m) h5t_compound(sizeof(st), m, sizeof(m) / sizeof(m[0]))

static const struct h5t_member channel_members[] = {
	{ "index", HOFFSET(struct rfs_channel, index), H5T_M_I32, 0 },
	{ "name", HOFFSET(struct rfs_channel, name), H5T_M_STR, 16 },
	{ "point", HOFFSET(struct rfs_channel, point), H5T_M_I32, 0 },
	{ "axis", HOFFSET(struct rfs_channel, axis), H5T_M_STR, 2 },
	{ "sign", HOFFSET(struct rfs_channel, sign), H5T_M_I32, 0 },
	{ "sensitivity_mV_per_g", HOFFSET(struct rfs_channel, sensitivity_mV_per_g), H5T_M_F64, 0 },
	{ "full_scale_V", HOFFSET(struct rfs_channel, full_scale_V), H5T_M_F64, 0 },
	{ "position_mm", HOFFSET(struct rfs_channel, position_mm), H5T_M_V3, 0 },
	{ "serial", HOFFSET(struct rfs_channel, serial), H5T_M_STR, 32 },
	{ "signal", HOFFSET(struct rfs_channel, signal), H5T_M_STR, 64 },
	{ "audio_channel", HOFFSET(struct rfs_channel, audio_channel), H5T_M_I32, 0 },
	{ "conversion", HOFFSET(struct rfs_channel, conversion), H5T_M_F64, 0 },
	{ "offset", HOFFSET(struct rfs_channel, offset), H5T_M_F64, 0 },
};

hid_t rfs_channel_type(void)
{
	return COMPOUND(struct rfs_channel, channel_members);
}

static const struct h5t_member gyro_members[] = {
	{ "index", HOFFSET(struct rfs_gyro, index), H5T_M_I32, 0 },
	{ "name", HOFFSET(struct rfs_gyro, name), H5T_M_STR, 16 },
	{ "axis", HOFFSET(struct rfs_gyro, axis), H5T_M_STR, 2 },
	{ "dither_Hz", HOFFSET(struct rfs_gyro, dither_Hz), H5T_M_F64, 0 },
	{ "scale_arcsec_per_count", HOFFSET(struct rfs_gyro, scale_arcsec_per_count), H5T_M_F64,
	  0 },
	{ "serial", HOFFSET(struct rfs_gyro, serial), H5T_M_STR, 32 },
	{ "signal", HOFFSET(struct rfs_gyro, signal), H5T_M_STR, 64 },
};

hid_t rfs_gyro_type(void)
{
	return COMPOUND(struct rfs_gyro, gyro_members);
}

static const struct h5t_member gap_members[] = {
	{ "group", HOFFSET(struct rf_gap, group), H5T_M_I32, 0 },
	{ "first", HOFFSET(struct rf_gap, first), H5T_M_I64, 0 },
	{ "count", HOFFSET(struct rf_gap, count), H5T_M_I64, 0 },
};

hid_t rfs_gap_type(void)
{
	return COMPOUND(struct rf_gap, gap_members);
}

static const struct h5t_member event_members[] = {
	{ "time_s", HOFFSET(struct rf_event, time_s), H5T_M_F64, 0 },
	{ "kind", HOFFSET(struct rf_event, kind), H5T_M_STR, RF_STR_SHORT },
	{ "text", HOFFSET(struct rf_event, text), H5T_M_STR, RF_STR_TEXT },
};

hid_t rfs_event_type(void)
{
	return COMPOUND(struct rf_event, event_members);
}

static const struct h5t_member reject_members[] = {
	{ "record", HOFFSET(struct rf_reject, record), H5T_M_I64, 0 },
	{ "cause", HOFFSET(struct rf_reject, cause), H5T_M_STR, RF_STR_SHORT },
	{ "text", HOFFSET(struct rf_reject, text), H5T_M_STR, RF_STR_TEXT },
};

hid_t rfs_reject_type(void)
{
	return COMPOUND(struct rf_reject, reject_members);
}

static const struct h5t_member frames_members[] = {
	{ "cause", HOFFSET(struct rfs_frames, cause), H5T_M_STR, RF_STR_SHORT },
	{ "count", HOFFSET(struct rfs_frames, count), H5T_M_U64, 0 },
};

hid_t rfs_frames_type(void)
{
	return COMPOUND(struct rfs_frames, frames_members);
}

static const struct h5t_member complete_members[] = {
	{ "group", HOFFSET(struct rfs_complete, group), H5T_M_I32, 0 },
	{ "name", HOFFSET(struct rfs_complete, name), H5T_M_STR, 16 },
	{ "expected", HOFFSET(struct rfs_complete, expected), H5T_M_I64, 0 },
	{ "received", HOFFSET(struct rfs_complete, received), H5T_M_I64, 0 },
	{ "fraction", HOFFSET(struct rfs_complete, fraction), H5T_M_F64, 0 },
};

hid_t rfs_complete_type(void)
{
	return COMPOUND(struct rfs_complete, complete_members);
}

static const struct h5t_member status_members[] = {
	{ "closed_cleanly", HOFFSET(struct rfs_status, closed_cleanly), H5T_M_U8, 0 },
	{ "accel_rows", HOFFSET(struct rfs_status, accel_rows), H5T_M_I64, 0 },
	{ "rlg_seconds", HOFFSET(struct rfs_status, rlg_seconds), H5T_M_I64, 0 },
	{ "expected_rows", HOFFSET(struct rfs_status, expected_rows), H5T_M_I64, 0 },
	{ "expected_rlg_seconds", HOFFSET(struct rfs_status, expected_rlg_seconds), H5T_M_I64, 0 },
	{ "last_flush_unix_ns", HOFFSET(struct rfs_status, last_flush_unix_ns), H5T_M_I64, 0 },
};

hid_t rfs_status_type(void)
{
	return COMPOUND(struct rfs_status, status_members);
}

void rfs_quiet_hdf5(void)
{
	static int done;
	if (!done) {
		/* before the library starts: no exit hook closing files left
		 * open, which crashes libhdf5 1.10 on a file whose flush failed
		 * (every file is closed by its owner; rf_abort leaves that one) */
		H5dont_atexit();
		H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
		done = 1;
	}
}

void rf_group_name(int32_t group, char *buf, size_t n)
{
	if (group >= RF_GROUP_GYRO_BASE)
		snprintf(buf, n, "gyro %d", group - RF_GROUP_GYRO_BASE + 1);
	else
		snprintf(buf, n, "point %d", group);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * runfile_schema.h - private to formats/runfile_*.c: the names, record
 * layouts and HDF5 types of run-file schema v1, shared by the writer, the
 * reader and the validator so the three cannot drift apart.
 * formats/runfile.md is the public description of the same schema.
 */
#ifndef DL_RUNFILE_SCHEMA_H
#define DL_RUNFILE_SCHEMA_H

#include <hdf5.h>
#include "runfile.h"
#include "h5attr.h"

/* Object paths. */
#define RFP_RUN "/run"
#define RFP_ACCEL "/accel"
#define RFP_COUNTS "/accel/counts"
#define RFP_CONVERSION "/accel/conversion"
#define RFP_OFFSET "/accel/offset"
#define RFP_CHANNELS "/accel/channels"
#define RFP_RLG "/rlg"
#define RFP_RLG_COUNTS "/rlg/counts"
#define RFP_RLG_VALID "/rlg/valid"
#define RFP_RLG_SECOND "/rlg/second_index"
#define RFP_GYROS "/rlg/gyros"
#define RFP_QUALITY "/quality"
#define RFP_GAPS "/quality/gaps"
#define RFP_FRAMES "/quality/frame_counts"
#define RFP_REJECTS "/quality/rejects"
#define RFP_COMPLETE "/quality/completeness"
#define RFP_STATUS "/quality/status"
#define RFP_EVENTS "/events"
#define RFP_PROV "/provenance"
#define RFP_CONFIG "/provenance/config_text"

/* packs accelerometer data as tightly as 3-4 for 30% less CPU (runfile.md) */
#define RF_DEFLATE_LEVEL 2

/* One row of /accel/channels. */
struct rfs_channel {
	int32_t index;
	char name[16];
	int32_t point;
	char axis[2];
	int32_t sign;
	double sensitivity_mV_per_g;
	double full_scale_V;
	double position_mm[3];
	char serial[32];
	char signal[64];
	int32_t audio_channel;
	double conversion;
	double offset;
};

/* One row of /rlg/gyros. */
struct rfs_gyro {
	int32_t index;
	char name[16];
	char axis[2];
	double dither_Hz;
	double scale_arcsec_per_count;
	char serial[32];
	char signal[64];
};

struct rfs_frames {
	char cause[RF_STR_SHORT];
	uint64_t count;
};

struct rfs_complete {
	int32_t group;
	char name[16];
	int64_t expected;
	int64_t received;
	double fraction;
};

/* The single row of /quality/status, rewritten at every flush. */
struct rfs_status {
	uint8_t closed_cleanly;
	int64_t accel_rows;
	int64_t rlg_seconds;
	int64_t expected_rows;
	int64_t expected_rlg_seconds;
	int64_t last_flush_unix_ns;
};

/* The element type and rank a dataset of the schema must have (reader and
 * validator check the same); an unknown path matches nothing. */
const struct h5d_want *rfs_want(const char *path);

/* The metadata attributes of /run and /provenance (runfile.md): each a
 * single string or number when present.  Ends with a NULL group. */
struct rfs_attr {
	const char *group;
	const char *name;
	bool is_string;
};
extern const struct rfs_attr rfs_meta_attrs[];

/* Memory (= file) compound types.  Each returns a new type id to close
 * with H5Tclose. */
hid_t rfs_channel_type(void);
hid_t rfs_gyro_type(void);
hid_t rfs_gap_type(void);
hid_t rfs_event_type(void);
hid_t rfs_reject_type(void);
hid_t rfs_frames_type(void);
hid_t rfs_complete_type(void);
hid_t rfs_status_type(void);

/* rf_open and rf_validate through a file-access property list: HDF5's
 * core driver with a file image lets the fuzz targets read files from
 * memory.  Same contracts as rf_open and rf_validate. */
struct rf_reader *rfs_open_fapl(const char *path, unsigned flags, hid_t fapl, struct dl_err *err);
int rfs_validate_fapl(const char *path, hid_t fapl, void (*report)(const char *problem, void *ctx),
		      void *ctx, struct dl_err *err);

/* Silence the HDF5 error stack printer once per process: failures reach
 * the user through struct dl_err instead. */
void rfs_quiet_hdf5(void);

/* Name of a channel group ("point 3", "gyro 2"). */
void rf_group_name(int32_t group, char *buf, size_t n);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * dbc.h - a runtime reader for Vector CANdb++ DBC files, and bit-exact
 * signal extraction/insertion for the frames they describe.
 *
 * A lab describes its DAQ front end in a DBC file (formats/ditherlab.dbc is
 * ours, formats/can-protocol.md documents it), so the DBC is read at run
 * time rather than compiled in.  What real files contain is understood:
 * BO_ (standard and extended IDs, payloads up to 64 bytes), SG_ in both byte
 * orders (@1 Intel, @0 Motorola with its sawtooth start bit), signed and
 * unsigned, factor/offset, min/max, unit, receivers; VAL_, CM_, BA_DEF_,
 * BA_DEF_DEF_, BA_ (VFrameFormat marks FD frames), SIG_VALTYPE_ (float
 * signals), multiplexing (M, mN, mNM, SG_MUL_VAL_).  Other sections (NS_,
 * BS_, BU_, VAL_TABLE_, EV_, BO_TX_BU_, SIG_GROUP_, ...) are skipped.
 * Errors say "FILE:LINE: what is wrong".
 *
 * The database is read-only after dbc_parse(); lookups and the get/set
 * functions can be used from several threads.
 */
#ifndef DL_DBC_H
#define DL_DBC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <endian.h>
#include "../common/dl.h"

#define DBC_NAME_LEN 64
#define DBC_MAX_PAYLOAD 64

enum dbc_valtype { DBC_INT = 0, DBC_FLOAT32 = 1, DBC_FLOAT64 = 2 };

/* Object kinds that comments and attributes attach to. */
enum dbc_obj { DBC_OBJ_NET, DBC_OBJ_NODE, DBC_OBJ_MSG, DBC_OBJ_SIG, DBC_OBJ_ENV };

struct dbc_value_desc {
	int64_t value;
	char *text;
};

struct dbc_mux_range {
	uint64_t lo, hi;
};

struct dbc_signal {
	char name[DBC_NAME_LEN];
	int start;       /* start bit as written in the file */
	int length;      /* 1..64 bits */
	bool big_endian; /* @0 Motorola; start is the MSB (sawtooth) */
	bool is_signed;  /* '-': two's complement over length bits */
	enum dbc_valtype valtype;
	double factor, offset; /* physical = raw * factor + offset */
	double min, max;       /* both 0: no range given */
	char unit[32];
	char *receivers;                    /* comma-separated, as in the file */
	char *comment;                      /* CM_ SG_, or NULL */
	bool mux_switch;                    /* M (or mNM): this signal is a multiplexer */
	int64_t mux_value;                  /* mN: present when the switch equals N; -1 */
	char mux_switch_name[DBC_NAME_LEN]; /* SG_MUL_VAL_ switch, or "" */
	int n_mux_ranges;                   /* SG_MUL_VAL_ ranges (extended multiplexing) */
	struct dbc_mux_range *mux_ranges;
	int n_values; /* VAL_ descriptions */
	struct dbc_value_desc *values;
	int line; /* where it was defined */
	/* precomputed by the reader */
	int first_byte, n_bytes; /* payload bytes the signal touches */
	int shift;               /* right shift after loading those bytes */
	bool load8;              /* 8 bytes from first_byte lie in the message */
};

struct dbc_message {
	uint32_t id;   /* CAN ID without flags */
	bool extended; /* 29-bit ID (bit 31 set in the file) */
	bool fd;       /* CAN FD (VFrameFormat, or size > 8) */
	int size;      /* payload bytes, 0..64 */
	char name[DBC_NAME_LEN];
	char transmitter[DBC_NAME_LEN];
	char *comment;
	int n_signals;
	struct dbc_signal *sig;
	int mux_switch; /* index of the (first) M signal, or -1 */
	int line;
};

struct dbc;

/*
 * Parses DBC text of `len` bytes; `name` (the file name) is used in
 * messages.  Returns a database, or NULL with "NAME:LINE: problem" in err.
 */
struct dbc *dbc_parse(const char *text, size_t len, const char *name, struct dl_err *err);

/* Reads and parses a DBC file.  NULL with detail in err on failure. */
struct dbc *dbc_load(const char *path, struct dl_err *err);

/* Frees a database.  Accepts NULL.  Cannot fail. */
void dbc_destroy(struct dbc *db);

/* Messages, in file order. */
int dbc_n_messages(const struct dbc *db);
const struct dbc_message *dbc_message(const struct dbc *db, int i);

/* The message with this ID, or NULL. */
const struct dbc_message *dbc_find_message(const struct dbc *db, uint32_t id, bool extended);

/* The signal called `name` in any message (first match in file order), or
 * NULL; *msg (if not NULL) is set to its message. */
const struct dbc_signal *dbc_find_signal(const struct dbc *db, const char *name,
					 const struct dbc_message **msg);

/* The signal called `name` in message m, or NULL. */
const struct dbc_signal *dbc_message_signal(const struct dbc_message *m, const char *name);

/*
 * Value of attribute `attr` for an object: the BA_ value if one is given,
 * else the BA_DEF_DEF_ default, else NULL.  ENUM values are returned as
 * their label.  kind says which object: DBC_OBJ_NET (m, s NULL),
 * DBC_OBJ_MSG (m), DBC_OBJ_SIG (m and s).  The string lives as long as db.
 */
const char *dbc_attr(const struct dbc *db, const char *attr, enum dbc_obj kind,
		     const struct dbc_message *m, const struct dbc_signal *s);

/* Network comment (CM_ "...";), or NULL. */
const char *dbc_comment(const struct dbc *db);

/* Raw bits of signal s in a payload of at least the message size (bit
 * pattern, not sign-extended).  Cannot fail. */
uint64_t dbc_get_raw(const struct dbc_signal *s, const uint8_t *data);

/* The raw bits as a signed integer (sign-extended when the signal is
 * signed).  Cannot fail. */
int64_t dbc_raw_to_int(const struct dbc_signal *s, uint64_t raw);

/*
 * A signal compiled for reading at a high rate (each sample of a stream
 * of accelerometer frames): an Intel signal that lies within 8 loadable
 * bytes becomes one unaligned load and two shifts, instead of the general
 * byte walk of dbc_get_raw.  Others keep the general path.  The value is
 * that of dbc_raw_to_int(s, dbc_get_raw(s, data)) in every case.
 */
struct dbc_fast_signal {
	const struct dbc_signal *s;
	uint8_t byte;     /* first payload byte loaded */
	uint8_t lsh, rsh; /* value = (load << lsh) >> rsh */
	bool is_signed;
	bool fast; /* false: dbc_get_raw and dbc_raw_to_int */
};

void dbc_fast_signal_init(struct dbc_fast_signal *fs, const struct dbc_signal *s);

static inline int64_t dbc_fast_get_int(const struct dbc_fast_signal *fs, const uint8_t *data)
{
	uint64_t v;
	if (!fs->fast)
		return dbc_raw_to_int(fs->s, dbc_get_raw(fs->s, data));
	memcpy(&v, data + fs->byte, sizeof(v));
	v = le64toh(v) << fs->lsh;
	return fs->is_signed ? (int64_t)v >> fs->rsh : (int64_t)(v >> fs->rsh);
}

/* Physical value: raw*factor+offset, or the float value for float
 * signals.  Cannot fail. */
double dbc_raw_to_phys(const struct dbc_signal *s, uint64_t raw);

/* Writes the low `length` bits of raw into the payload, leaving the other
 * bits alone.  Cannot fail. */
void dbc_set_raw(const struct dbc_signal *s, uint8_t *data, uint64_t raw);

/* True if signal s is present in this payload (not multiplexed, or its
 * multiplexer has a matching value).  Cannot fail. */
bool dbc_signal_present(const struct dbc_message *m, const struct dbc_signal *s,
			const uint8_t *data);

/* VAL_ text for a raw value, or NULL.  Cannot fail. */
const char *dbc_value_text(const struct dbc_signal *s, int64_t value);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * candump.h - the can-utils log format (candump -l / -L, canplayer input):
 * a line parser, a buffered file reader, and the matching line writer.
 *
 * Line syntax (can-utils lib.c, candump.c):
 *     (<sec>.<6 or 9 digits>) <iface> <frame>[ R| T]
 * with <frame> one of
 *     123#DEADBEEF            classic, 3-digit ID = 11-bit
 *     12345678#11.22          8-digit ID = 29-bit ('.' separators allowed)
 *     123#R  123#R7  123#R8_9 remote request, optional length and raw DLC
 *     123#1122334455667788_E  8 bytes with a raw DLC of 9..F
 *     20000080#0000000000000000  error frame (CAN_ERR_FLAG in the ID)
 *     123##1112233            CAN FD: one flags nibble then 0..64 bytes;
 *                             old can-utils write ##0..##3, new ones OR in
 *                             FDF (##4..##7); both are accepted
 * Also accepted: several interfaces and the padding candump puts between
 * them, DROPCOUNT lines from candump -d (reported as drops), blank lines,
 * CRLF line ends.  The parser works on the bytes of one line, without
 * scanf, so a reader parses millions of lines per second.
 */
#ifndef DL_CANDUMP_H
#define DL_CANDUMP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "../common/dl.h"

#define CD_MAX_LINE 512 /* longer lines are malformed */
#define CD_IFNAME_LEN 16

/* FD flags, as in <linux/can.h>. */
#define CD_BRS 0x01
#define CD_ESI 0x02
#define CD_FDF 0x04

struct cd_frame {
	int64_t ts_sec;    /* timestamp, seconds part */
	int32_t ts_nsec;   /* nanoseconds (6-digit logs: multiple of 1000) */
	bool ts_ns_digits; /* the log had 9 fractional digits */
	char iface[CD_IFNAME_LEN];
	uint32_t id; /* without flags */
	bool extended;
	bool fd;
	bool rtr;
	bool error;      /* CAN_ERR_FLAG: id holds the error class */
	uint8_t flags;   /* FD flags as written (BRS, ESI, FDF) */
	uint8_t len;     /* payload bytes */
	uint8_t raw_dlc; /* len8_dlc 9..15, or 0 */
	char dir;        /* 'R', 'T' (candump -x) or 0 */
	uint8_t data[64];
};

enum cd_kind {
	CD_FRAME = 1,     /* a frame, in *f */
	CD_BLANK = 2,     /* empty line */
	CD_DROPCOUNT = 3, /* candump -d drop report; *dropped set */
};

/*
 * Parses one line (without its '\n'; a trailing '\r' is ignored).  Returns
 * a cd_kind, or DL_EINVAL with the reason (no file or line) in err.
 */
int cd_parse_line(const char *line, size_t len, struct cd_frame *f, uint64_t *dropped,
		  struct dl_err *err);

/*
 * Formats a frame as a log line with a '\n', the way candump -L writes it
 * (6 fractional digits unless ts_ns_digits, uppercase hex, FD flags as in
 * f->flags).  Returns the length written (< n), or 0 if n is too small.
 */
size_t cd_format_line(char *buf, size_t n, const struct cd_frame *f);

/* ------------------------------------------------------------ reader */

struct cd_reader;

/* Opens a log for reading ("-" = stdin).  NULL with detail in err. */
struct cd_reader *cd_open(const char *path, struct dl_err *err);

/* Closes a reader.  Accepts NULL.  Cannot fail. */
void cd_close(struct cd_reader *r);

/*
 * The next record: returns CD_FRAME or CD_DROPCOUNT (blank lines are
 * skipped), 0 at end of file, DL_EINVAL for a malformed line (err says
 * "FILE:LINE: why"; reading can go on with the next line), DL_EIO for a
 * read error.  A last line without '\n' is parsed like any other; if it is
 * malformed the message says it is truncated.
 */
int cd_next(struct cd_reader *r, struct cd_frame *f, uint64_t *dropped, struct dl_err *err);

/* Line number of the record cd_next returned last (1-based). */
int64_t cd_line(const struct cd_reader *r);

/* The text of that line (NUL-terminated, at most CD_MAX_LINE bytes, CR
 * removed), for reject records; valid until the next cd_next.  Copied out
 * of the read buffer on the first call only, so clean lines cost nothing. */
const char *cd_line_text(struct cd_reader *r);

/* The reason of the last DL_EINVAL from cd_next, without file and line. */
const char *cd_error_reason(const struct cd_reader *r);

/* Bytes consumed so far and the file size (0 if unknown), for progress. */
uint64_t cd_bytes_read(const struct cd_reader *r);
uint64_t cd_file_size(const struct cd_reader *r);

/* Once cd_next has returned 0 (end of file): the SHA-256 of every byte
 * read, as 64 hex digits.  Returns false (and "") before the end, or if
 * called twice. */
bool cd_digest(struct cd_reader *r, char hex[65]);

#endif

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * socketcan.h - frames from live SocketCAN interfaces, the way candump
 * receives them, as the same struct cd_frame a candump log yields.
 *
 * One CAN_RAW socket per interface with CAN FD frames enabled, every error
 * class delivered as an error frame, a large receive buffer (frames are
 * charged a whole skb each; the default holds only a few hundred),
 * kernel receive timestamps (SO_TIMESTAMPNS) and the socket's drop counter
 * (SO_RXQ_OVFL), read in batches with recvmmsg.  Nothing here decides what
 * a frame means: the capture loop decodes them like an import does.
 *
 * A link that goes down (ENETDOWN) keeps its socket, which resumes when
 * the link is back; an interface that disappears (ENODEV: USB unplugged,
 * module unloaded) is reopened by name once it exists again.  Both are
 * reported, with the time, so the capture can record them as events.
 *
 *   cansrc_open -> cansrc_read ... -> cansrc_close
 */
#ifndef DL_SOCKETCAN_H
#define DL_SOCKETCAN_H

#include <stdint.h>
#include "../common/dl.h"
#include "../formats/candump.h"

#define CANSRC_MAX_IFACES 8

struct cansrc;

/* What happened on the interfaces during one cansrc_read besides frames. */
struct cansrc_news {
	uint64_t dropped; /* frames the kernel dropped (socket queue full) */
	int n_notes;      /* link changes, in order */
	struct {
		int64_t unix_ns;
		char text[96]; /* "can0: link down", "can0: interface is back", ... */
	} note[CANSRC_MAX_IFACES * 2];
};

/*
 * Opens and binds a socket on each of the n named interfaces.  rcvbuf is
 * the receive buffer asked for in bytes (0: 8 MiB; SO_RCVBUFFORCE where
 * permitted, else SO_RCVBUF up to net.core.rmem_max).  Returns NULL with
 * a one-line reason in err: SocketCAN missing from the kernel, no such
 * interface, no CAN FD support, permission.
 */
struct cansrc *cansrc_open(const char *const *ifaces, int n, int rcvbuf, struct dl_err *err);

/*
 * Waits up to timeout_ms for frames and returns up to max of them in f
 * (timestamps from the kernel, iface set), 0 if none came, or a DL_E*
 * code for a failure that ends the capture.  news is cleared and filled.
 */
int cansrc_read(struct cansrc *s, struct cd_frame *f, int max, int timeout_ms,
		struct cansrc_news *news, struct dl_err *err);

/* Clears news and counts the drops no frame has reported yet (at the end
 * of a capture, after the last read).  Cannot fail. */
void cansrc_sync_drops(struct cansrc *s, struct cansrc_news *news);

/* The receive buffer the kernel granted on the first interface (bytes). */
int cansrc_rcvbuf(const struct cansrc *s);

/* Closes every socket.  Accepts NULL. */
void cansrc_close(struct cansrc *s);

#endif

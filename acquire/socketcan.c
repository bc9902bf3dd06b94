/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * socketcan.c - live SocketCAN frames (see socketcan.h).
 *
 * The socket set-up follows candump.c (can-utils), which labs trust: FD
 * frames on, all error classes, SO_RCVBUFFORCE, receive timestamps and
 * the drop counter.  Unlike candump it reads a batch per wake-up
 * (recvmmsg), since a 24-channel stream is thousands of frames a second.
 */
#include "socketcan.h"
#include "../common/progress.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/sock_diag.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#define BATCH 64
#define DEFAULT_RCVBUF (8 << 20)
#define RETRY_S 1.0 /* how often a vanished interface is looked for */

struct iface {
	char name[IFNAMSIZ];
	int fd;         /* -1 while the interface is gone */
	uint32_t drops; /* last SO_RXQ_OVFL value (it is cumulative) */
	bool down;      /* ENETDOWN seen, no frame since */
};

union ctl {
	char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
	struct cmsghdr align;
};

struct cansrc {
	struct iface ifc[CANSRC_MAX_IFACES];
	int n;
	int rcvbuf_asked, rcvbuf_got;
	double next_retry;
	struct mmsghdr msg[BATCH];
	struct iovec iov[BATCH];
	struct canfd_frame frame[BATCH];
	union ctl ctl[BATCH];
};

static void note(struct cansrc_news *nw, const char *ifname, const char *what)
{
	if (nw->n_notes >= (int)(sizeof(nw->note) / sizeof(nw->note[0])))
		return;
	nw->note[nw->n_notes].unix_ns = dl_realtime_ns();
	snprintf(nw->note[nw->n_notes].text, sizeof(nw->note[0].text), "%s: %s", ifname, what);
	nw->n_notes++;
}

static int sock_fail(int fd, struct dl_err *err, const char *fmt, const char *name)
{
	int e = errno;
	if (fd >= 0)
		close(fd);
	return dl_fail(err, DL_EIO, fmt, name, strerror(e));
}

/* Opens, configures and binds ic's socket.  Returns 0 / on error DL_EIO
 * with the reason. */
static int open_iface(struct cansrc *s, struct iface *ic, struct dl_err *err)
{
	int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW), on = 1;
	if (fd < 0 && errno == EAFNOSUPPORT)
		return sock_fail(fd, err,
				 "%s: SocketCAN is not available in this kernel "
				 "(socket(AF_CAN): %s); load it with 'modprobe can-raw'",
				 ic->name);
	if (fd < 0)
		return sock_fail(fd, err, "%s: cannot open a CAN socket: %s", ic->name);
	unsigned idx = if_nametoindex(ic->name);
	if (!idx)
		return sock_fail(fd, err, "%s: no such network interface (%s; see 'ip link show')",
				 ic->name);
	if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) < 0)
		return sock_fail(fd, err,
				 "%s: this kernel's CAN_RAW cannot receive CAN FD frames (%s)",
				 ic->name);
	can_err_mask_t mask = CAN_ERR_MASK;
	if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) < 0)
		return sock_fail(fd, err, "%s: cannot ask for error frames: %s", ic->name);
	int want = s->rcvbuf_asked;
	if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &want, sizeof(want)) < 0)
		(void)setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &want, sizeof(want));
	socklen_t len = sizeof(s->rcvbuf_got);
	if (getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &s->rcvbuf_got, &len) < 0)
		s->rcvbuf_got = 0;
	if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) < 0 ||
	    setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) < 0)
		return sock_fail(fd, err, "%s: cannot enable timestamps and drop counts: %s",
				 ic->name);
	struct sockaddr_can addr = { .can_family = AF_CAN, .can_ifindex = (int)idx };
	if (bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0) {
		if (errno == ENODEV)
			return sock_fail(fd, err, "%s: not a CAN interface (%s)", ic->name);
		return sock_fail(fd, err, "%s: cannot bind: %s", ic->name);
	}
	ic->fd = fd;
	ic->drops = 0;
	ic->down = false;
	return 0;
}

struct cansrc *cansrc_open(const char *const *ifaces, int n, int rcvbuf, struct dl_err *err)
{
	if (n < 1 || n > CANSRC_MAX_IFACES) {
		dl_fail(err, DL_EUSAGE, "between 1 and %d CAN interfaces, not %d",
			CANSRC_MAX_IFACES, n);
		return NULL;
	}
	struct cansrc *s = dl_calloc(1, sizeof(*s));
	s->rcvbuf_asked = rcvbuf > 0 ? rcvbuf : DEFAULT_RCVBUF;
	for (int i = 0; i < n; i++) {
		struct iface *ic = &s->ifc[s->n++];
		ic->fd = -1;
		if (strlen(ifaces[i]) >= sizeof(ic->name)) {
			dl_fail(err, DL_EUSAGE, "%s: interface name longer than %d characters",
				ifaces[i], (int)sizeof(ic->name) - 1);
			cansrc_close(s);
			return NULL;
		}
		strcpy(ic->name, ifaces[i]);
		if (open_iface(s, ic, err)) {
			cansrc_close(s);
			return NULL;
		}
	}
	return s;
}

int cansrc_rcvbuf(const struct cansrc *s)
{
	return s->rcvbuf_got;
}

void cansrc_close(struct cansrc *s)
{
	if (!s)
		return;
	for (int i = 0; i < s->n; i++)
		if (s->ifc[i].fd >= 0)
			close(s->ifc[i].fd);
	free(s);
}

/* A received kernel frame as a log frame. */
static void to_frame(const struct canfd_frame *cf, ssize_t nbytes, const char *ifname,
		     struct cd_frame *f)
{
	memset(f, 0, offsetof(struct cd_frame, data));
	snprintf(f->iface, sizeof(f->iface), "%s", ifname);
	f->ts_ns_digits = true;
	f->error = (cf->can_id & CAN_ERR_FLAG) != 0;
	f->extended = !f->error && (cf->can_id & CAN_EFF_FLAG);
	f->rtr = !f->error && (cf->can_id & CAN_RTR_FLAG);
	f->id = f->error ? cf->can_id & CAN_ERR_MASK
			 : cf->can_id & (f->extended ? CAN_EFF_MASK : CAN_SFF_MASK);
	if (nbytes == CANFD_MTU) {
		f->fd = true;
		f->flags = cf->flags & (CANFD_BRS | CANFD_ESI);
		f->len = cf->len > CANFD_MAX_DLEN ? CANFD_MAX_DLEN : cf->len;
	} else {
		const struct can_frame *cc = (const struct can_frame *)cf;
		f->len = cc->len > CAN_MAX_DLEN ? CAN_MAX_DLEN : cc->len;
		if (f->len == CAN_MAX_DLEN && cc->len8_dlc > CAN_MAX_DLEN &&
		    cc->len8_dlc <= CAN_MAX_RAW_DLC)
			f->raw_dlc = cc->len8_dlc;
	}
	if (!f->rtr)
		memcpy(f->data, cf->data, f->len);
}

/* The socket's drop counter (sk_drops, cumulative) read as d: frames
 * still queued carry older values, so only an increase counts. */
static void take_drops(struct iface *ic, uint32_t d, struct cansrc_news *nw)
{
	if ((int32_t)(d - ic->drops) > 0) {
		nw->dropped += d - ic->drops;
		ic->drops = d;
	}
}

/* Drops after the last frame queued reach no frame's SO_RXQ_OVFL, so the
 * counter is also read directly (SO_MEMINFO, the same sk_drops). */
static void poll_drops(struct cansrc *s, struct cansrc_news *nw)
{
	for (int i = 0; i < s->n; i++) {
		uint32_t mem[SK_MEMINFO_VARS];
		socklen_t len = sizeof(mem);
		if (s->ifc[i].fd >= 0 &&
		    getsockopt(s->ifc[i].fd, SOL_SOCKET, SO_MEMINFO, mem, &len) == 0 &&
		    len > SK_MEMINFO_DROPS * sizeof(uint32_t))
			take_drops(&s->ifc[i], mem[SK_MEMINFO_DROPS], nw);
	}
}

/* Timestamp and drop count from one message's control data. */
static void read_cmsgs(struct msghdr *mh, struct cd_frame *f, struct iface *ic,
		       struct cansrc_news *nw)
{
	bool stamped = false;
	for (struct cmsghdr *c = CMSG_FIRSTHDR(mh); c; c = CMSG_NXTHDR(mh, c)) {
		if (c->cmsg_level != SOL_SOCKET)
			continue;
		if (c->cmsg_type == SO_TIMESTAMPNS) {
			struct timespec ts;
			memcpy(&ts, CMSG_DATA(c), sizeof(ts));
			f->ts_sec = ts.tv_sec;
			f->ts_nsec = (int32_t)ts.tv_nsec;
			stamped = true;
		} else if (c->cmsg_type == SO_RXQ_OVFL) {
			uint32_t d;
			memcpy(&d, CMSG_DATA(c), sizeof(d));
			take_drops(ic, d, nw);
		}
	}
	if (!stamped) {
		int64_t t = dl_realtime_ns();
		f->ts_sec = t / 1000000000LL;
		f->ts_nsec = (int32_t)(t % 1000000000LL);
	}
}

/* Interfaces that vanished are looked for again, once a second. */
static void reopen_gone(struct cansrc *s, struct cansrc_news *nw)
{
	double t = dl_monotonic();
	if (t < s->next_retry)
		return;
	s->next_retry = t + RETRY_S;
	for (int i = 0; i < s->n; i++) {
		struct dl_err e = DL_ERR_INIT;
		if (s->ifc[i].fd < 0 && open_iface(s, &s->ifc[i], &e) == 0)
			note(nw, s->ifc[i].name, "interface is back, capture resumed");
	}
}

/* Reads one batch from ic.  Returns frames stored, or a DL_E* code. */
static int read_batch(struct cansrc *s, struct iface *ic, struct cd_frame *f, int max,
		      struct cansrc_news *nw, struct dl_err *err)
{
	int want = max < BATCH ? max : BATCH;
	for (int i = 0; i < want; i++) {
		s->iov[i] = (struct iovec){ &s->frame[i], sizeof(s->frame[i]) };
		s->msg[i].msg_hdr = (struct msghdr){
			.msg_iov = &s->iov[i],
			.msg_iovlen = 1,
			.msg_control = s->ctl[i].buf,
			.msg_controllen = sizeof(s->ctl[i].buf),
		};
	}
	int got = recvmmsg(ic->fd, s->msg, (unsigned)want, MSG_DONTWAIT, NULL);
	if (got < 0) {
		if (errno == EAGAIN || errno == EINTR)
			return 0;
		if (errno == ENETDOWN) {
			if (!ic->down)
				note(nw, ic->name, "link down (frames resume when it is up)");
			ic->down = true;
			return 0;
		}
		if (errno == ENODEV) {
			note(nw, ic->name, "interface gone; waiting for it to return");
			close(ic->fd);
			ic->fd = -1;
			return 0;
		}
		return dl_fail(err, DL_EIO, "%s: receive failed: %s", ic->name, strerror(errno));
	}
	if (got > 0 && ic->down) {
		note(nw, ic->name, "link up, frames again");
		ic->down = false;
	}
	int n = 0;
	for (int i = 0; i < got; i++) {
		ssize_t nb = s->msg[i].msg_len;
		if (nb != CAN_MTU && nb != CANFD_MTU)
			continue; /* CAN XL is not enabled; nothing else is a frame */
		to_frame(&s->frame[i], nb, ic->name, &f[n]);
		read_cmsgs(&s->msg[i].msg_hdr, &f[n], ic, nw);
		n++;
	}
	return n;
}

int cansrc_read(struct cansrc *s, struct cd_frame *f, int max, int timeout_ms,
		struct cansrc_news *news, struct dl_err *err)
{
	struct pollfd pfd[CANSRC_MAX_IFACES];
	int np = 0, n = 0;
	news->dropped = 0;
	news->n_notes = 0;
	reopen_gone(s, news);
	for (int i = 0; i < s->n; i++)
		if (s->ifc[i].fd >= 0)
			pfd[np++] = (struct pollfd){ .fd = s->ifc[i].fd, .events = POLLIN };
	if (poll(pfd, (nfds_t)np, timeout_ms) < 0) {
		if (errno == EINTR)
			return 0;
		return dl_fail(err, DL_EIO, "poll on CAN sockets failed: %s", strerror(errno));
	}
	for (int i = 0, k = 0; i < s->n && n < max; i++) {
		struct iface *ic = &s->ifc[i];
		if (ic->fd < 0 || pfd[k++].revents == 0)
			continue;
		int got = read_batch(s, ic, f + n, max - n, news, err);
		if (got < 0)
			return got;
		n += got;
	}
	if (n == 0) /* the queue is empty: every drop so far is counted now */
		poll_drops(s, news);
	return n;
}

void cansrc_sync_drops(struct cansrc *s, struct cansrc_news *news)
{
	news->dropped = 0;
	news->n_notes = 0;
	poll_drops(s, news);
}

/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monserver.c - the monitor's HTTP server (monserver.h) on libmicrohttpd.
 *
 * Why libmicrohttpd: it is GNU's maintained embeddable HTTP/1.1 server in
 * C, packaged by Debian (libmicrohttpd-dev 0.9.75, security-supported),
 * and it already does what a server facing a lab network must do right
 * and we would otherwise write and fuzz ourselves: request parsing and
 * percent-decoding, limits on connections, header memory (an over-long
 * header is answered 431) and idle time, HEAD, chunked streaming
 * responses.  A small event loop of our own (or mongoose, not in Debian;
 * libevent's evhttp, less strict on limits) would mean owning an HTTP
 * parser.
 *
 * Threads: one per connection (MHD_USE_THREAD_PER_CONNECTION), at most
 * MON_MAX_CONNECTIONS, so a Server-Sent Events stream can simply wait on a
 * condition variable for the next update; requests are answered from
 * memory under the mutex that also covers mon_update, which only the
 * caller's thread runs (HDF5 is not built thread-safe here).
 *
 * Loading: Debian's libmicrohttpd is built with HTTPS, so linking it
 * would load GnuTLS and its libraries into every ditherlab command at
 * start; it is opened with dlopen when a server starts, and called
 * through the table `mhd` below (the functions' own types, so the
 * compiler still checks every call).
 *
 * Only our routes are served: "/" (the page), the API of
 * formats/monitor-api.md; nothing maps a request to a file.  Paths with
 * "..", control or non-ASCII bytes get 400, other paths 404, methods
 * other than GET and HEAD 405, a request body 400.
 */
#include "monserver.h"
#include "monpriv.h"

#include <arpa/inet.h>
#include <ctype.h>
#include <dlfcn.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#define MHD_SONAME "libmicrohttpd.so.12" /* the ABI of Debian 12's 0.9.75 */

/* The libmicrohttpd functions used, loaded once. */
static struct {
	__typeof__(MHD_start_daemon) *start_daemon;
	__typeof__(MHD_stop_daemon) *stop_daemon;
	__typeof__(MHD_get_daemon_info) *get_daemon_info;
	__typeof__(MHD_create_response_from_buffer) *create_response_from_buffer;
	__typeof__(MHD_create_response_from_callback) *create_response_from_callback;
	__typeof__(MHD_add_response_header) *add_response_header;
	__typeof__(MHD_queue_response) *queue_response;
	__typeof__(MHD_destroy_response) *destroy_response;
	__typeof__(MHD_lookup_connection_value) *lookup_connection_value;
} mhd;

/* Opens libmicrohttpd and fills `mhd` (once; the handle is never closed,
 * the library is needed until exit).  Returns 0 / DL_EIO. */
static int load_mhd(struct dl_err *err)
{
	static void *lib;
	static const struct {
		const char *name;
		size_t off;
	} fns[] = {
#define FN(f) { "MHD_" #f, offsetof(__typeof__(mhd), f) }
		FN(start_daemon),
		FN(stop_daemon),
		FN(get_daemon_info),
		FN(create_response_from_buffer),
		FN(create_response_from_callback),
		FN(add_response_header),
		FN(queue_response),
		FN(destroy_response),
		FN(lookup_connection_value),
#undef FN
	};

	if (lib)
		return 0;
	if (!(lib = dlopen(MHD_SONAME, RTLD_NOW | RTLD_LOCAL)))
		return dl_fail(err, DL_EIO, "cannot load %s (install libmicrohttpd12): %s",
			       MHD_SONAME, dlerror());
	for (size_t i = 0; i < sizeof(fns) / sizeof(fns[0]); i++) {
		void *f = dlsym(lib, fns[i].name);
		if (!f) {
			dlclose(lib);
			lib = NULL;
			return dl_fail(err, DL_EIO, "%s has no %s: not the libmicrohttpd expected",
				       MHD_SONAME, fns[i].name);
		}
		memcpy((char *)&mhd + fns[i].off, &f, sizeof(f));
	}
	return 0;
}

struct mon_server {
	struct MHD_Daemon *d;
	struct mon *m;
	pthread_mutex_t lock;
	pthread_cond_t cond; /* a new event, or stopping */
	char *event;         /* the current status event, "id:...data:...\n\n" */
	size_t event_len;
	uint64_t event_seq;
	int64_t pushed_ns;
	int streams;
	bool stopping;
	int port;
};

/* One /api/events client. */
struct stream {
	struct mon_server *s;
	uint64_t seq; /* last event sent */
	char *buf;    /* what is left to send of it */
	size_t len, off;
};

int mon_parse_listen(const char *text, struct sockaddr_storage *sa, struct dl_err *err)
{
	char host[64];
	const char *colon = strrchr(text, ':'), *port = colon ? colon + 1 : text;
	size_t hl = colon ? (size_t)(colon - text) : 0;
	long p = 0;

	memset(sa, 0, sizeof(*sa));
	if (!*port || strlen(port) > 5)
		return dl_fail(err, DL_EINVAL,
			       "--listen '%.80s': expected HOST:PORT, e.g. 127.0.0.1:8080", text);
	for (const char *c = port; *c; c++) {
		if (!isdigit((unsigned char)*c))
			return dl_fail(err, DL_EINVAL,
				       "--listen '%.80s': port '%s' is not a number", text, port);
		p = p * 10 + (*c - '0');
	}
	if (p > 65535)
		return dl_fail(err, DL_EINVAL, "--listen '%.80s': port %ld is above 65535", text,
			       p);
	if (hl >= sizeof(host))
		return dl_fail(err, DL_EINVAL, "--listen '%.80s': host too long", text);
	memcpy(host, text, hl);
	host[hl] = 0;
	if (!colon || !strcmp(host, "localhost"))
		strcpy(host, "127.0.0.1"); /* a bare port: loopback, the safe default */
	if (host[0] == '[' && hl >= 2 && host[hl - 1] == ']') {
		struct sockaddr_in6 *s6 = (struct sockaddr_in6 *)sa;
		host[hl - 1] = 0;
		if (inet_pton(AF_INET6, host + 1, &s6->sin6_addr) != 1)
			return dl_fail(err, DL_EINVAL,
				       "--listen '%.80s': '%s' is not an IPv6 address", text,
				       host + 1);
		s6->sin6_family = AF_INET6;
		s6->sin6_port = htons((uint16_t)p);
		return 0;
	}
	struct sockaddr_in *s4 = (struct sockaddr_in *)sa;
	if (inet_pton(AF_INET, host, &s4->sin_addr) != 1)
		return dl_fail(
			err, DL_EINVAL,
			"--listen '%.80s': '%s' is not an IPv4 address (or [IPv6], localhost)",
			text, host);
	s4->sin_family = AF_INET;
	s4->sin_port = htons((uint16_t)p);
	return 0;
}

static enum MHD_Result send_reply(struct MHD_Connection *c, int status, const char *type,
				  void *body, size_t len, enum MHD_ResponseMemoryMode mode)
{
	struct MHD_Response *r = mhd.create_response_from_buffer(len, body, mode);
	enum MHD_Result rc;

	if (!r)
		return MHD_NO;
	mhd.add_response_header(r, "Content-Type", type);
	mhd.add_response_header(r, "Cache-Control", "no-store");
	mhd.add_response_header(r, "X-Content-Type-Options", "nosniff");
	/* The page is self-contained: nothing from elsewhere may load. */
	mhd.add_response_header(r, "Content-Security-Policy",
				"default-src 'none'; script-src 'unsafe-inline'; "
				"style-src 'unsafe-inline'; img-src data:; connect-src 'self'");
	rc = mhd.queue_response(c, (unsigned)status, r);
	mhd.destroy_response(r);
	return rc;
}

static enum MHD_Result send_error(struct MHD_Connection *c, int status, const char *msg)
{
	char buf[512];
	int n = snprintf(buf, sizeof(buf), "{\"error\":\"%s\"}\n", msg);

	return send_reply(c, status, "application/json", buf, (size_t)n, MHD_RESPMEM_MUST_COPY);
}

/* Formats the current event for a stream (under the lock). */
static void stream_take(struct stream *st)
{
	struct mon_server *s = st->s;

	free(st->buf);
	st->buf = dl_malloc(s->event_len);
	memcpy(st->buf, s->event, s->event_len);
	st->len = s->event_len;
	st->off = 0;
	st->seq = s->event_seq;
}

static ssize_t stream_read(void *cls, uint64_t pos, char *buf, size_t max)
{
	static const char keepalive[] = ": keepalive\n\n";
	struct stream *st = cls;
	struct mon_server *s = st->s;
	struct timespec until;

	if (st->off == st->len) {
		pthread_mutex_lock(&s->lock);
		clock_gettime(CLOCK_REALTIME, &until);
		until.tv_sec += 2;
		while (!s->stopping && s->event_seq == st->seq)
			if (pthread_cond_timedwait(&s->cond, &s->lock, &until))
				break;
		if (s->stopping) {
			pthread_mutex_unlock(&s->lock);
			return MHD_CONTENT_READER_END_OF_STREAM;
		}
		if (s->event_seq != st->seq) {
			stream_take(st);
		} else { /* no tick for 2 s: the reading loop is busy */
			free(st->buf);
			st->buf = dl_strdup(keepalive);
			st->len = sizeof(keepalive) - 1;
			st->off = 0;
		}
		pthread_mutex_unlock(&s->lock);
	}
	size_t n = st->len - st->off < max ? st->len - st->off : max;
	memcpy(buf, st->buf + st->off, n);
	st->off += n;
	return (ssize_t)n;
}

static void stream_free(void *cls)
{
	struct stream *st = cls;

	pthread_mutex_lock(&st->s->lock);
	st->s->streams--;
	pthread_mutex_unlock(&st->s->lock);
	free(st->buf);
	free(st);
}

static enum MHD_Result events(struct mon_server *s, struct MHD_Connection *c)
{
	struct stream *st;
	struct MHD_Response *r;
	enum MHD_Result rc;

	pthread_mutex_lock(&s->lock);
	if (s->streams >= MON_MAX_STREAMS || s->stopping) {
		pthread_mutex_unlock(&s->lock);
		return send_error(c, 503, "too many event streams open");
	}
	s->streams++;
	st = dl_calloc(1, sizeof(*st));
	st->s = s;
	stream_take(st); /* a new client gets the current status at once */
	pthread_mutex_unlock(&s->lock);
	r = mhd.create_response_from_callback(MHD_SIZE_UNKNOWN, 4096, stream_read, st, stream_free);
	if (!r) {
		stream_free(st);
		return MHD_NO;
	}
	mhd.add_response_header(r, "Content-Type", "text/event-stream");
	mhd.add_response_header(r, "Cache-Control", "no-store");
	mhd.add_response_header(r, "X-Content-Type-Options", "nosniff");
	rc = mhd.queue_response(c, MHD_HTTP_OK, r);
	mhd.destroy_response(r);
	return rc;
}

static const char *get_arg(void *ctx, const char *name)
{
	return mhd.lookup_connection_value(ctx, MHD_GET_ARGUMENT_KIND, name);
}

/* A path we could ever serve: printable ASCII, no "..", not too long. */
static bool path_ok(const char *url)
{
	if (url[0] != '/' || strlen(url) > 256 || strstr(url, ".."))
		return false;
	for (const unsigned char *p = (const unsigned char *)url; *p; p++)
		if (*p < 0x21 || *p > 0x7e || *p == '\\')
			return false;
	return true;
}

static enum MHD_Result handle(void *cls, struct MHD_Connection *c, const char *url,
			      const char *method, const char *version, const char *upload,
			      size_t *upload_size, void **req)
{
	static int seen; /* marks a request whose headers were seen */
	struct mon_server *s = cls;
	struct mon_reply rep;

	if (strcmp(method, "GET") && strcmp(method, "HEAD"))
		return send_error(c, 405, "only GET and HEAD are served");
	if (!*req) { /* headers only so far: wait for the (empty) body */
		*req = &seen;
		return MHD_YES;
	}
	if (*upload_size)
		return send_error(c, 400, "a GET has no body here");
	if (!path_ok(url))
		return send_error(c, 400, "bad path");
	if (!strcmp(url, "/") || !strcmp(url, "/index.html")) {
		const char *page;
		size_t len;
		monitor_page(&page, &len);
		return send_reply(c, 200, "text/html; charset=utf-8", (void *)page, len,
				  MHD_RESPMEM_PERSISTENT);
	}
	if (!strcmp(url, "/api/events"))
		return events(s, c);
	pthread_mutex_lock(&s->lock);
	bool found = mon_route(s->m, url, get_arg, c, &rep);
	pthread_mutex_unlock(&s->lock);
	if (!found)
		return send_error(c, 404,
				  "no such page: the monitor serves /, /api/status, /api/spectrum, "
				  "/api/levels, /api/health, /api/gyros and /api/events");
	return send_reply(c, rep.status, rep.content_type, rep.body, rep.len,
			  MHD_RESPMEM_MUST_FREE);
}

/* The status as one event (under the lock): its JSON on one data line. */
static void make_event(struct mon_server *s)
{
	size_t len;
	char *json = mon_status_json(s->m, &len);

	while (len && json[len - 1] == '\n')
		json[--len] = 0;
	free(s->event);
	s->event_seq++;
	s->event_len = (size_t)snprintf(NULL, 0, "id: %llu\nevent: status\ndata: %s\n\n",
					(unsigned long long)s->event_seq, json);
	s->event = dl_malloc(s->event_len + 1);
	snprintf(s->event, s->event_len + 1, "id: %llu\nevent: status\ndata: %s\n\n",
		 (unsigned long long)s->event_seq, json);
	free(json);
	s->pushed_ns = dl_realtime_ns();
	pthread_cond_broadcast(&s->cond);
}

int mon_server_tick(struct mon_server *s, struct dl_err *err)
{
	pthread_mutex_lock(&s->lock);
	int rc = mon_update(s->m, err);
	if (rc > 0 || dl_realtime_ns() - s->pushed_ns >= 1000000000)
		make_event(s);
	pthread_mutex_unlock(&s->lock);
	return rc;
}

struct mon_server *mon_server_open(struct mon *m, const char *listen, struct dl_err *err)
{
	struct sockaddr_storage sa;
	struct mon_server *s;
	const union MHD_DaemonInfo *info;

	if (mon_parse_listen(listen, &sa, err) || load_mhd(err))
		return NULL;
	s = dl_calloc(1, sizeof(*s));
	s->m = m;
	pthread_mutex_init(&s->lock, NULL);
	pthread_cond_init(&s->cond, NULL);
	make_event(s);
	unsigned flags = MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD |
			 MHD_USE_POLL | (sa.ss_family == AF_INET6 ? MHD_USE_IPv6 : 0);
	s->d = mhd.start_daemon(flags, 0, NULL, NULL, handle, s, MHD_OPTION_SOCK_ADDR,
				(struct sockaddr *)&sa, MHD_OPTION_CONNECTION_LIMIT,
				(unsigned)MON_MAX_CONNECTIONS, MHD_OPTION_CONNECTION_TIMEOUT,
				(unsigned)MON_CONNECTION_TIMEOUT_S,
				MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)MON_CONNECTION_MEMORY,
				MHD_OPTION_THREAD_STACK_SIZE, (size_t)(256 * 1024), MHD_OPTION_END);
	if (!s->d) {
		dl_fail(err, DL_EIO,
			"--listen %s: cannot listen there (address in use or not this machine's)",
			listen);
		mon_server_close(s);
		return NULL;
	}
	info = mhd.get_daemon_info(s->d, MHD_DAEMON_INFO_BIND_PORT);
	s->port = info ? info->port : 0;
	return s;
}

int mon_server_port(const struct mon_server *s)
{
	return s->port;
}

void mon_server_close(struct mon_server *s)
{
	if (!s)
		return;
	pthread_mutex_lock(&s->lock);
	s->stopping = true;
	pthread_cond_broadcast(&s->cond);
	pthread_mutex_unlock(&s->lock);
	if (s->d)
		mhd.stop_daemon(s->d);
	pthread_cond_destroy(&s->cond);
	pthread_mutex_destroy(&s->lock);
	free(s->event);
	free(s);
}
